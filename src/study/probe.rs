//! The study's own observer: collects the histories a study reports on (modal coordinates,
//! bending moment amidships and its envelope, vertical velocities, bubble radius, energy per
//! mechanism).
//!
//! Memory is bounded, independent of the simulated time: every series holds at most
//! [`MAX_HISTORY_SAMPLES`] samples. A run with more steps keeps every 2nd, then every 4th, …
//! step ([`Histories::stride_steps`]): when the series are full, every other sample is dropped
//! and the stride doubles. Every shipped study is far below the bound, so its samples (and the
//! damping identified from them) are those of every step. Peaks and envelopes are tracked at
//! every step whatever the stride, so they are exact.

use crate::dof::{hull_dof, NodeDof};
use crate::force::EnergyRole;
use crate::hull::Hull;
use crate::modal::Mode;
use crate::solver::{Observer, ObserverError, StepEvent};
use std::sync::Arc;

/// A modal coordinate to follow: q = φᵀ M x.
#[derive(Debug, Clone)]
pub struct ModalProjection {
    /// `vertical_2node`, …
    pub name: String,
    /// Its natural frequency, Hz.
    pub frequency_hz: f64,
    /// φ over the global DOF (zero on device DOF), 1/√kg.
    pub shape: Vec<f64>,
    /// M φ over the global DOF.
    pub mass_times_shape: Vec<f64>,
}

impl ModalProjection {
    /// From a mass-normalised mode of the (dry or wet) mass matrix `mass` (hull DOF).
    pub fn new(name: &str, mode: &Mode, mass: &nalgebra::DMatrix<f64>, total_dofs: usize) -> Self {
        let n = mass.nrows();
        let phi = nalgebra::DVector::from_column_slice(&mode.shape[..n]);
        let m_phi = mass * phi;
        let mut v = vec![0.0; total_dofs];
        v[..n].copy_from_slice(m_phi.as_slice());
        let mut shape = vec![0.0; total_dofs];
        shape[..n].copy_from_slice(&mode.shape[..n]);
        Self {
            name: name.into(),
            frequency_hz: mode.frequency_hz,
            shape,
            mass_times_shape: v,
        }
    }

    fn project(&self, x: &[f64]) -> f64 {
        self.mass_times_shape
            .iter()
            .zip(x)
            .map(|(a, b)| a * b)
            .sum()
    }
}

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
    /// Vertical bending moment at the midship station, N·m.
    pub midship_vertical_moment_nm: Vec<f64>,
    /// Lateral bending moment at the midship station, N·m.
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

/// Collects [`Histories`] during a run.
pub struct StudyProbe {
    hull: Arc<Hull>,
    projections: Vec<ModalProjection>,
    midship: usize,
    bubble_scalar: Option<(usize, usize)>,
    energy_components: Vec<usize>,
    /// Steps seen so far (step 0 included).
    steps_seen: usize,
    /// Most samples per series before the stride doubles.
    capacity: usize,
    /// The histories so far.
    pub histories: Histories,
}

impl StudyProbe {
    /// A probe on `hull` following `projections` and the vertical velocity at `velocity_nodes`.
    pub fn new(
        hull: Arc<Hull>,
        projections: Vec<ModalProjection>,
        velocity_nodes: Vec<usize>,
    ) -> Self {
        let n = hull.node_count();
        let histories = Histories {
            stride_steps: 1,
            peak_vertical_velocity_m_per_s: vec![0.0; velocity_nodes.len()],
            modal: vec![Vec::new(); projections.len()],
            modal_names: projections.iter().map(|p| p.name.clone()).collect(),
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
        Self {
            midship: hull.midship_node(),
            hull,
            projections,
            bubble_scalar: None,
            energy_components: Vec::new(),
            steps_seen: 0,
            capacity: MAX_HISTORY_SAMPLES,
            histories,
        }
    }

    /// The same probe holding at most `capacity` (≥ 2, even) samples per series.
    pub fn with_capacity(mut self, capacity: usize) -> Self {
        self.capacity = capacity.max(2) & !1;
        self
    }

    fn record(&mut self, e: &StepEvent) {
        let h = &mut self.histories;
        let loads = self.hull.section_loads(e.x);
        // at every step: the peaks and envelopes
        let midship = &loads[self.midship];
        h.peak_midship_vertical_moment_nm = h
            .peak_midship_vertical_moment_nm
            .max(midship.vertical_moment_nm.abs());
        h.peak_midship_lateral_moment_nm = h
            .peak_midship_lateral_moment_nm
            .max(midship.lateral_moment_nm.abs());
        for (i, l) in loads.iter().enumerate() {
            h.vertical_moment_envelope_nm[i] =
                h.vertical_moment_envelope_nm[i].max(l.vertical_moment_nm.abs());
            h.lateral_moment_envelope_nm[i] =
                h.lateral_moment_envelope_nm[i].max(l.lateral_moment_nm.abs());
        }
        for (k, &node) in h.velocity_nodes.iter().enumerate() {
            let w = hull_dof(node, NodeDof::W);
            h.peak_vertical_velocity_m_per_s[k] =
                h.peak_vertical_velocity_m_per_s[k].max(e.v[w].abs());
        }
        // every stride-th step: the samples
        let step = self.steps_seen;
        self.steps_seen += 1;
        if !step.is_multiple_of(h.stride_steps) {
            return;
        }
        h.time_s.push(e.time);
        for (k, p) in self.projections.iter().enumerate() {
            h.modal[k].push(p.project(e.x));
        }
        h.midship_vertical_moment_nm
            .push(loads[self.midship].vertical_moment_nm);
        h.midship_lateral_moment_nm
            .push(loads[self.midship].lateral_moment_nm);
        for (k, &node) in h.velocity_nodes.iter().enumerate() {
            let (w, v) = (hull_dof(node, NodeDof::W), hull_dof(node, NodeDof::V));
            h.vertical_velocity_m_per_s[k].push(e.v[w]);
            let s = &mut h.stations[k];
            s.vertical_displacement_m.push(e.x[w]);
            s.vertical_velocity_m_per_s.push(e.v[w]);
            s.vertical_acceleration_m_per_s2.push(e.a[w]);
            s.vertical_bending_moment_nm
                .push(loads[node].vertical_moment_nm);
            s.vertical_shear_force_n.push(loads[node].vertical_shear_n);
            s.lateral_displacement_m.push(e.x[v]);
            s.lateral_velocity_m_per_s.push(e.v[v]);
            s.lateral_acceleration_m_per_s2.push(e.a[v]);
            s.lateral_bending_moment_nm
                .push(loads[node].lateral_moment_nm);
            s.lateral_shear_force_n.push(loads[node].lateral_shear_n);
        }
        if let Some((m, s)) = self.bubble_scalar {
            let values = e.system.scalar_values();
            h.bubble_radius_m
                .push(values.get(m).and_then(|v| v.get(s)).copied().unwrap_or(0.0));
        }
        for (series, &c) in self.energy_components.iter().enumerate() {
            h.energy_j[series].push(e.energy.components[c].dissipated_j);
        }
        let input = e.energy.work_input_j;
        if let Some(last) = h.energy_j.last_mut() {
            last.push(input);
        }
        if h.time_s.len() >= self.capacity {
            h.halve();
        }
    }
}

impl Observer for StudyProbe {
    fn on_start(&mut self, start: &crate::solver::RunStart) -> Result<(), ObserverError> {
        let models = start.system.models();
        self.bubble_scalar = models.iter().enumerate().find_map(|(m, info)| {
            info.scalar_names
                .iter()
                .position(|n| n == "bubble_radius_m")
                .map(|s| (m, s))
        });
        let mut k = 0;
        for info in models {
            for c in &info.components {
                let dissipating = matches!(c.role, EnergyRole::Dissipative)
                    || (c.role == EnergyRole::Potential && info.name != "hull");
                if dissipating {
                    self.energy_components.push(k);
                    self.histories
                        .energy_names
                        .push(format!("{}/{}", info.name, c.name));
                }
                k += 1;
            }
        }
        self.histories.energy_names.push("input".into());
        self.histories.energy_j = vec![Vec::new(); self.histories.energy_names.len()];
        self.record(&start.initial);
        Ok(())
    }

    fn on_step(&mut self, e: &StepEvent) -> Result<(), ObserverError> {
        self.record(e);
        Ok(())
    }
}
