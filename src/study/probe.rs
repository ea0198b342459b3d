//! The study's own observer: collects the histories a study reports on (modal coordinates,
//! bending moment amidships and its envelope, vertical velocities, bubble radius, energy per
//! mechanism). Memory: a few doubles per step.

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

/// The histories of one run.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Histories {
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
}

/// Collects [`Histories`] during a run.
pub struct StudyProbe {
    hull: Arc<Hull>,
    projections: Vec<ModalProjection>,
    /// The stations around x = L/2 and the weight of the second: M = (1 − w) M_a + w M_b.
    midship: (usize, usize, f64),
    bubble_scalar: Option<(usize, usize)>,
    energy_components: Vec<usize>,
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
        let mut histories = Histories {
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
        let midship = midship_interpolation(&hull.node_x());
        histories.midship_x_m = hull.node_x()[0] + 0.5 * hull.length();
        Self {
            midship,
            hull,
            projections,
            bubble_scalar: None,
            energy_components: Vec::new(),
            histories,
        }
    }

    fn record(&mut self, e: &StepEvent) {
        let h = &mut self.histories;
        h.time_s.push(e.time);
        for (k, p) in self.projections.iter().enumerate() {
            h.modal[k].push(p.project(e.x));
        }
        let loads = self.hull.section_loads(e.x);
        let (a, b, w) = self.midship;
        h.midship_vertical_moment_nm
            .push((1.0 - w) * loads[a].vertical_moment_nm + w * loads[b].vertical_moment_nm);
        h.midship_lateral_moment_nm
            .push((1.0 - w) * loads[a].lateral_moment_nm + w * loads[b].lateral_moment_nm);
        for (i, l) in loads.iter().enumerate() {
            h.vertical_moment_envelope_nm[i] =
                h.vertical_moment_envelope_nm[i].max(l.vertical_moment_nm.abs());
            h.lateral_moment_envelope_nm[i] =
                h.lateral_moment_envelope_nm[i].max(l.lateral_moment_nm.abs());
        }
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
