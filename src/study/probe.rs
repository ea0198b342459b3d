//! The study's reductions: a recording sink that collects the histories a study reports on
//! (modal coordinates, bending moment amidships and its envelope, motion and loads at the
//! gauge stations, bubble radius, energy per mechanism) from the channel plan's values, so
//! nothing is computed twice.
//!
//! Memory is bounded, independent of the simulated time: every series holds at most
//! [`MAX_HISTORY_SAMPLES`] samples. A run with more steps keeps every 2nd, then every 4th, …
//! step ([`Histories::stride_steps`]): when the series are full, every other sample is dropped
//! and the stride doubles. Every shipped study is far below the bound, so its samples (and the
//! damping identified from them) are those of every step. Peaks and envelopes are tracked at
//! every step whatever the stride, so they are exact.

use crate::hull::Hull;
use crate::recording::plan::BUBBLE_RADIUS;
use crate::recording::{
    Channel, ChannelKey, ChannelPlan, Emphasis, RecordingError, RunDescription, Sink,
    StateQuantity, TimeIndex,
};
use std::sync::{Arc, Mutex};

/// The motion and the internal loads at one hull station, every step (for gauges).
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct StationHistory {
    /// Node index.
    pub node: usize,
    /// Its position, m.
    pub x_m: f64,
    /// w, m.
    pub vertical_displacement_m: Vec<f64>,
    /// ẇ, m/s.
    pub vertical_velocity_m_per_s: Vec<f64>,
    /// ẅ, m/s².
    pub vertical_acceleration_m_per_s2: Vec<f64>,
    /// Vertical bending moment, N·m.
    pub vertical_bending_moment_nm: Vec<f64>,
    /// Vertical shear, N.
    pub vertical_shear_force_n: Vec<f64>,
    /// v, m.
    pub lateral_displacement_m: Vec<f64>,
    /// v̇, m/s.
    pub lateral_velocity_m_per_s: Vec<f64>,
    /// v̈, m/s².
    pub lateral_acceleration_m_per_s2: Vec<f64>,
    /// Lateral bending moment, N·m.
    pub lateral_bending_moment_nm: Vec<f64>,
    /// Lateral shear, N.
    pub lateral_shear_force_n: Vec<f64>,
}

/// Most samples a history series holds (see the [module documentation](self)): 2¹⁵, which
/// is 16 s simulated at Δt = 0.5 ms before any sample is dropped; about 10 MB for a dry hull's
/// ~40 series.
pub const MAX_HISTORY_SAMPLES: usize = 1 << 15;

/// The histories of one run.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Histories {
    /// Steps between two samples: 1 (every step) until a run exceeds [`MAX_HISTORY_SAMPLES`]
    /// steps, then 2, 4, …
    pub stride_steps: usize,
    /// Time, s.
    pub time_s: Vec<f64>,
    /// Modal coordinates, √kg·m, in the order of the projections.
    pub modal: Vec<Vec<f64>>,
    /// Names of the modal coordinates.
    pub modal_names: Vec<String>,
    /// Where "midship" is: x = L/2 from the first station, m.
    pub midship_x_m: f64,
    /// Vertical bending moment at x = L/2 (linear between the two stations around it), N·m.
    pub midship_vertical_moment_nm: Vec<f64>,
    /// Lateral bending moment at x = L/2 (linear between the two stations around it), N·m.
    pub midship_lateral_moment_nm: Vec<f64>,
    /// Station positions, m.
    pub station_x_m: Vec<f64>,
    /// Envelope of |vertical bending moment| per station, N·m.
    pub vertical_moment_envelope_nm: Vec<f64>,
    /// Envelope of |lateral bending moment| per station, N·m.
    pub lateral_moment_envelope_nm: Vec<f64>,
    /// Nodes whose vertical velocity is followed.
    pub velocity_nodes: Vec<usize>,
    /// Vertical velocity at those nodes, m/s (`[node][step]`).
    pub vertical_velocity_m_per_s: Vec<Vec<f64>>,
    /// Full histories at the velocity stations.
    pub stations: Vec<StationHistory>,
    /// Bubble radius, m (empty without a bubble).
    pub bubble_radius_m: Vec<f64>,
    /// Energy series names (`model/component`, dissipative or hysteretic ones, and `input`).
    pub energy_names: Vec<String>,
    /// Cumulative energy per series, J (`[series][step]`).
    pub energy_j: Vec<Vec<f64>>,
    /// Peak |vertical bending moment| amidships over every step, N·m.
    pub peak_midship_vertical_moment_nm: f64,
    /// Peak |lateral bending moment| amidships over every step, N·m.
    pub peak_midship_lateral_moment_nm: f64,
    /// Peak |vertical velocity| at each of `velocity_nodes` over every step, m/s.
    pub peak_vertical_velocity_m_per_s: Vec<f64>,
}

/// Keeps the samples at even indices.
fn keep_even(v: &mut Vec<f64>) {
    let mut i = 0usize;
    v.retain(|_| {
        let keep = i.is_multiple_of(2);
        i += 1;
        keep
    });
}

impl Histories {
    /// Every series indexed by sample (not the envelopes and peaks).
    fn series_mut(&mut self) -> Vec<&mut Vec<f64>> {
        let mut all: Vec<&mut Vec<f64>> = vec![
            &mut self.time_s,
            &mut self.midship_vertical_moment_nm,
            &mut self.midship_lateral_moment_nm,
            &mut self.bubble_radius_m,
        ];
        all.extend(self.modal.iter_mut());
        all.extend(self.vertical_velocity_m_per_s.iter_mut());
        all.extend(self.energy_j.iter_mut());
        for s in &mut self.stations {
            all.extend([
                &mut s.vertical_displacement_m,
                &mut s.vertical_velocity_m_per_s,
                &mut s.vertical_acceleration_m_per_s2,
                &mut s.vertical_bending_moment_nm,
                &mut s.vertical_shear_force_n,
                &mut s.lateral_displacement_m,
                &mut s.lateral_velocity_m_per_s,
                &mut s.lateral_acceleration_m_per_s2,
                &mut s.lateral_bending_moment_nm,
                &mut s.lateral_shear_force_n,
            ]);
        }
        all
    }

    /// Drops every other sample and doubles the stride.
    fn halve(&mut self) {
        for series in self.series_mut() {
            keep_even(series);
            series.shrink_to(MAX_HISTORY_SAMPLES);
        }
        self.stride_steps *= 2;
    }
}

/// Where the probe finds its values in the channel plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    Ignored,
    Modal,
    Sections,
    State(StateQuantity),
    Bubble,
    Energy,
}

/// Reduces a run to [`Histories`]: a recording sink that takes the plan's modal coordinates,
/// section loads (computed once per step by the recorder), state, bubble and energy channels
/// at every step. Share [`StudyProbe::histories`] before handing the probe to the recorder.
pub struct StudyProbe {
    /// The stations around x = L/2 and the weight of the second: M = (1 − w) M_a + w M_b.
    midship: (usize, usize, f64),
    nodes: usize,
    stations: usize,
    sources: Vec<Source>,
    dissipated: Vec<usize>,
    histories: Arc<Mutex<Histories>>,
    /// Steps seen so far (step 0 included).
    steps_seen: usize,
    /// Whether the current step's values are kept (every `stride_steps`-th step).
    sampling: bool,
    /// Most samples per series before the stride doubles.
    capacity: usize,
}

impl StudyProbe {
    /// A probe on `hull` following the modes `modal_names` (the recording context's modal
    /// coordinates, in order) and the vertical velocity at `velocity_nodes`.
    pub fn new(hull: &Hull, modal_names: Vec<String>, velocity_nodes: Vec<usize>) -> Self {
        let n = hull.node_count();
        let mut histories = Histories {
            stride_steps: 1,
            peak_vertical_velocity_m_per_s: vec![0.0; velocity_nodes.len()],
            modal: vec![Vec::new(); modal_names.len()],
            modal_names,
            station_x_m: hull.node_x(),
            vertical_moment_envelope_nm: vec![0.0; n],
            lateral_moment_envelope_nm: vec![0.0; n],
            vertical_velocity_m_per_s: vec![Vec::new(); velocity_nodes.len()],
            stations: velocity_nodes
                .iter()
                .map(|&node| StationHistory {
                    node,
                    x_m: hull.node_x()[node],
                    ..Default::default()
                })
                .collect(),
            velocity_nodes,
            ..Default::default()
        };
        let midship = midship_interpolation(&hull.node_x());
        histories.midship_x_m = hull.node_x()[0] + 0.5 * hull.length();
        Self {
            midship,
            nodes: n,
            stations: 0,
            sources: Vec::new(),
            dissipated: Vec::new(),
            histories: Arc::new(Mutex::new(histories)),
            steps_seen: 0,
            sampling: true,
            capacity: MAX_HISTORY_SAMPLES,
        }
    }

    /// The same probe holding at most `capacity` (≥ 2, even) samples per series.
    pub fn with_capacity(mut self, capacity: usize) -> Self {
        self.capacity = capacity.max(2) & !1;
        self
    }

    /// The histories, filled as the run goes.
    pub fn histories(&self) -> Arc<Mutex<Histories>> {
        self.histories.clone()
    }
}

/// The section-load quantity index of the vertical and lateral shear and bending moment.
const VERTICAL_SHEAR: usize = 1;
const LATERAL_SHEAR: usize = 2;
const VERTICAL_MOMENT: usize = 4;
const LATERAL_MOMENT: usize = 5;

impl Sink for StudyProbe {
    fn wants(&self, channel: &Channel, _step: usize, _emphasis: Emphasis) -> bool {
        matches!(
            channel.key,
            ChannelKey::ModalCoordinates
                | ChannelKey::SectionLoads
                | ChannelKey::State { .. }
                | ChannelKey::Bubble
                | ChannelKey::Energy
        )
    }

    fn start(&mut self, plan: &ChannelPlan, _run: &RunDescription) -> Result<(), RecordingError> {
        let mut h = self.histories.lock().unwrap_or_else(|p| p.into_inner());
        self.sources = plan
            .channels
            .iter()
            .map(|c| match c.key {
                ChannelKey::ModalCoordinates => Source::Modal,
                ChannelKey::SectionLoads => {
                    self.stations = c.groups[0].labels.len();
                    Source::Sections
                }
                ChannelKey::State { quantity } if plan.nodes == self.nodes => {
                    Source::State(quantity)
                }
                ChannelKey::Bubble => Source::Bubble,
                ChannelKey::Energy => {
                    // every dissipating mechanism: the dissipative components and the
                    // hysteresis of potential ones, except the hull's own strain energy
                    if let Some(g) = c.groups.iter().find(|g| g.path == "energy/dissipated") {
                        for (k, label) in g.labels.iter().enumerate() {
                            if !label.starts_with("hull/") {
                                self.dissipated.push(g.start + k);
                                h.energy_names.push(label.clone());
                            }
                        }
                    }
                    h.energy_names.push("input".into());
                    Source::Energy
                }
                _ => Source::Ignored,
            })
            .collect();
        h.energy_j = vec![Vec::new(); h.energy_names.len()];
        Ok(())
    }

    fn write(
        &mut self,
        channel: usize,
        index: &TimeIndex,
        values: &[f64],
    ) -> Result<(), RecordingError> {
        let mut guard = self.histories.lock().unwrap_or_else(|p| p.into_inner());
        let h = &mut *guard;
        let at = |k: usize| values.get(k).copied().unwrap_or(f64::NAN);
        // peaks and envelopes at every step, samples at every stride-th step
        let sampling = self.sampling;
        match self
            .sources
            .get(channel)
            .copied()
            .unwrap_or(Source::Ignored)
        {
            Source::Ignored => {}
            Source::Modal if !sampling => {}
            Source::Modal => {
                for (k, q) in h.modal.iter_mut().enumerate() {
                    q.push(at(2 * k));
                }
            }
            Source::Sections => {
                let s = self.stations;
                let load = |q: usize, i: usize| at(q * s + i);
                let (a, b, w) = self.midship;
                if b < s {
                    let vertical =
                        (1.0 - w) * load(VERTICAL_MOMENT, a) + w * load(VERTICAL_MOMENT, b);
                    let lateral = (1.0 - w) * load(LATERAL_MOMENT, a) + w * load(LATERAL_MOMENT, b);
                    h.peak_midship_vertical_moment_nm =
                        h.peak_midship_vertical_moment_nm.max(vertical.abs());
                    h.peak_midship_lateral_moment_nm =
                        h.peak_midship_lateral_moment_nm.max(lateral.abs());
                    if sampling {
                        h.midship_vertical_moment_nm.push(vertical);
                        h.midship_lateral_moment_nm.push(lateral);
                    }
                }
                for i in 0..s.min(h.vertical_moment_envelope_nm.len()) {
                    h.vertical_moment_envelope_nm[i] =
                        h.vertical_moment_envelope_nm[i].max(load(VERTICAL_MOMENT, i).abs());
                    h.lateral_moment_envelope_nm[i] =
                        h.lateral_moment_envelope_nm[i].max(load(LATERAL_MOMENT, i).abs());
                }
                if !sampling {
                    return Ok(());
                }
                for station in &mut h.stations {
                    let i = station.node;
                    station
                        .vertical_bending_moment_nm
                        .push(load(VERTICAL_MOMENT, i));
                    station.vertical_shear_force_n.push(load(VERTICAL_SHEAR, i));
                    station
                        .lateral_bending_moment_nm
                        .push(load(LATERAL_MOMENT, i));
                    station.lateral_shear_force_n.push(load(LATERAL_SHEAR, i));
                }
            }
            Source::State(quantity) => {
                // nodal vectors: u of every node, then v, then w, …
                let n = self.nodes;
                for (k, station) in h.stations.iter_mut().enumerate() {
                    let (v, w) = (at(n + station.node), at(2 * n + station.node));
                    if quantity == StateQuantity::Velocity {
                        if let Some(peak) = h.peak_vertical_velocity_m_per_s.get_mut(k) {
                            *peak = peak.max(w.abs());
                        }
                    }
                    if !sampling {
                        continue;
                    }
                    match quantity {
                        StateQuantity::Displacement => {
                            station.vertical_displacement_m.push(w);
                            station.lateral_displacement_m.push(v);
                        }
                        StateQuantity::Velocity => {
                            station.vertical_velocity_m_per_s.push(w);
                            station.lateral_velocity_m_per_s.push(v);
                            h.vertical_velocity_m_per_s[k].push(w);
                        }
                        StateQuantity::Acceleration => {
                            station.vertical_acceleration_m_per_s2.push(w);
                            station.lateral_acceleration_m_per_s2.push(v);
                        }
                    }
                }
            }
            Source::Bubble | Source::Energy if !sampling => {}
            Source::Bubble => h.bubble_radius_m.push(at(BUBBLE_RADIUS)),
            Source::Energy => {
                h.time_s.push(index.time_s);
                for (series, &k) in self.dissipated.iter().enumerate() {
                    h.energy_j[series].push(at(k));
                }
                if let Some(last) = h.energy_j.last_mut() {
                    last.push(at(2)); // work input
                }
            }
        }
        Ok(())
    }

    fn end_step(&mut self, _index: &TimeIndex) -> Result<(), RecordingError> {
        let mut h = self.histories.lock().unwrap_or_else(|p| p.into_inner());
        self.steps_seen += 1;
        if h.time_s.len() >= self.capacity {
            h.halve();
        }
        self.sampling = self.steps_seen.is_multiple_of(h.stride_steps.max(1));
        Ok(())
    }
}

/// The stations `(a, b)` around x = L/2 of stations at `x` (ascending) and the weight `w` of
/// `b` in a linear interpolation.
fn midship_interpolation(x: &[f64]) -> (usize, usize, f64) {
    let (Some(first), Some(last)) = (x.first(), x.last()) else {
        return (0, 0, 0.0);
    };
    let mid = 0.5 * (first + last);
    for i in 1..x.len() {
        if x[i] >= mid {
            let span = x[i] - x[i - 1];
            let w = if span > 0.0 {
                (mid - x[i - 1]) / span
            } else {
                0.0
            };
            return (i - 1, i, w.clamp(0.0, 1.0));
        }
    }
    (x.len() - 1, x.len() - 1, 0.0)
}

#[cfg(test)]
mod midship_tests {
    use super::midship_interpolation;

    #[test]
    fn midship_is_interpolated_at_half_length() {
        // 0, 10, 30, 40: L/2 = 20 lies halfway between 10 and 30
        assert_eq!(midship_interpolation(&[0.0, 10.0, 30.0, 40.0]), (1, 2, 0.5));
        // on a station: its own value
        let (a, b, w) = midship_interpolation(&[0.0, 10.0, 20.0]);
        assert_eq!((1.0 - w) * [0.0, 1.0, 2.0][a] + w * [0.0, 1.0, 2.0][b], 1.0);
        // offset hull: 5 … 65, mid 35 between 33.16 and 36.5
        let (a, b, w) = midship_interpolation(&[5.0, 33.16, 36.5, 65.0]);
        assert_eq!((a, b), (1, 2));
        assert!((33.16 + w * (36.5 - 33.16) - 35.0).abs() < 1e-12);
    }
}
