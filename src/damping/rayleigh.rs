//! Rayleigh damping `C = αM + β_R K`, anchored on two frequencies of an actual eigen-solve.

use crate::dof::SparsityPattern;
use crate::force::{ComponentSpec, EnergyRole, ForceModel, Kinematics, ModelError, TangentFactors};
use crate::hull::Hull;
use crate::linalg::TangentSink;
use std::sync::Arc;

/// The warning every Rayleigh model carries: on a free–free hull the mass term is a dashpot to
/// ground.
pub const RIGID_BODY_WARNING: &str = "WARNING: the αM term of Rayleigh damping is a dashpot to ground: on a free–free hull it damps rigid-body heave, sway and pitch, which is not physical; prefer stiffness-proportional or modal damping";

/// `r = (αM + β_R K) v` on the hull DOF.
#[derive(Debug, Clone)]
pub struct RayleighDamping {
    hull: Arc<Hull>,
    /// α, 1/s.
    pub alpha_per_s: f64,
    /// β_R, s.
    pub beta_s: f64,
    scratch: Vec<f64>,
    notes: Vec<String>,
}

impl RayleighDamping {
    /// Damping ratio `zeta` at both `f1_hz` and `f2_hz`: α = 2ζω₁ω₂/(ω₁+ω₂), β_R = 2ζ/(ω₁+ω₂).
    pub fn from_two_frequencies(hull: Arc<Hull>, zeta: f64, f1_hz: f64, f2_hz: f64) -> Self {
        let w1 = 2.0 * std::f64::consts::PI * f1_hz;
        let w2 = 2.0 * std::f64::consts::PI * f2_hz;
        let alpha = 2.0 * zeta * w1 * w2 / (w1 + w2);
        let beta = 2.0 * zeta / (w1 + w2);
        let n = hull.dof_count();
        Self {
            hull,
            alpha_per_s: alpha,
            beta_s: beta,
            scratch: vec![0.0; n],
            notes: vec![
                format!("ζ = {zeta} at {f1_hz:.4} Hz and {f2_hz:.4} Hz: α = {alpha:.4e} 1/s, β_R = {beta:.4e} s"),
                RIGID_BODY_WARNING.to_string(),
            ],
        }
    }
}

impl RayleighDamping {
    /// Adds notes (the run's notes list them).
    pub fn with_notes(mut self, notes: Vec<String>) -> Self {
        self.notes.extend(notes);
        self
    }
}

impl ForceModel for RayleighDamping {
    fn name(&self) -> &str {
        "rayleigh_damping"
    }
    fn declare_sparsity(&self, pattern: &mut SparsityPattern) {
        self.hull
            .stiffness()
            .for_each_entry(|i, j, _| pattern.couple(i, j));
        self.hull
            .mass()
            .for_each_entry(|i, j, _| pattern.couple(i, j));
    }
    fn components(&self) -> Vec<ComponentSpec> {
        vec![
            ComponentSpec::new("mass_proportional", EnergyRole::Dissipative),
            ComponentSpec::new("stiffness_proportional", EnergyRole::Dissipative),
        ]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        let n = self.hull.dof_count();
        self.hull.mass().multiply_into(&s.v[..n], &mut self.scratch);
        for (o, m) in out[0][..n].iter_mut().zip(&self.scratch) {
            *o = self.alpha_per_s * m;
        }
        self.hull
            .stiffness()
            .multiply_into(&s.v[..n], &mut self.scratch);
        for (o, k) in out[1][..n].iter_mut().zip(&self.scratch) {
            *o = self.beta_s * k;
        }
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        if f.kv != 0.0 {
            let (a, b) = (f.kv * self.alpha_per_s, f.kv * self.beta_s);
            self.hull
                .mass()
                .for_each_entry(|i, j, value| t.add(i, j, a * value));
            self.hull
                .stiffness()
                .for_each_entry(|i, j, value| t.add(i, j, b * value));
        }
        Ok(())
    }
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }
}
