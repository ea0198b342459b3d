//! Stiffness-proportional viscous damping `r = β_R K v`, and the hysteretic (material) damping
//! it represents at a reference frequency.

use crate::dof::SparsityPattern;
use crate::force::{ComponentSpec, EnergyRole, ForceModel, Kinematics, ModelError, TangentFactors};
use crate::hull::Hull;
use crate::linalg::TangentSink;
use std::sync::Arc;

/// `r = β_R K v` on the hull DOF: damping ratio ζ(ω) = β_R ω / 2, growing with frequency as ship
/// hull damping does. Also the time-domain form of hysteretic material damping with loss factor
/// η at reference frequency ω_r: `c = η k / ω_r`, i.e. β_R = η/ω_r, so ζ = η/2 at ω_r.
#[derive(Debug, Clone)]
pub struct StiffnessProportionalDamping {
    name: String,
    component: String,
    hull: Arc<Hull>,
    /// β_R, s.
    pub beta_s: f64,
    notes: Vec<String>,
}

impl StiffnessProportionalDamping {
    /// `r = β_R K v` with β_R in s.
    pub fn new(hull: Arc<Hull>, beta_s: f64) -> Self {
        Self {
            name: "stiffness_damping".into(),
            component: "viscous".into(),
            hull,
            beta_s,
            notes: vec![format!("β_R = {beta_s:.4e} s")],
        }
    }

    /// β_R giving damping ratio `zeta` at `frequency_hz`: β_R = 2ζ/ω.
    pub fn for_target(hull: Arc<Hull>, zeta: f64, frequency_hz: f64) -> Self {
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        let mut d = Self::new(hull, 2.0 * zeta / omega);
        d.notes.push(format!(
            "ζ = {zeta} at {frequency_hz:.4} Hz (ζ ∝ frequency elsewhere)"
        ));
        d
    }

    /// Hysteretic material damping: loss factor `loss_factor` (η) represented by the equivalent
    /// viscous term at `reference_frequency_hz` (ω_r = 2π f_r): β_R = η/ω_r.
    pub fn hysteretic(hull: Arc<Hull>, loss_factor: f64, reference_frequency_hz: f64) -> Self {
        let omega = 2.0 * std::f64::consts::PI * reference_frequency_hz;
        Self {
            name: "hysteretic".into(),
            component: "material".into(),
            hull,
            beta_s: loss_factor / omega,
            notes: vec![format!(
                "loss factor η = {loss_factor} at f_r = {reference_frequency_hz:.4} Hz: c = ηK/ω_r, ζ = η/2 = {:.4} at f_r, ∝ f elsewhere",
                loss_factor / 2.0
            )],
        }
    }

    /// Renames the model (to keep several in one system apart).
    pub fn named(mut self, name: impl Into<String>) -> Self {
        self.name = name.into();
        self
    }
}

impl StiffnessProportionalDamping {
    /// Adds notes (the run's notes list them).
    pub fn with_notes(mut self, notes: Vec<String>) -> Self {
        self.notes.extend(notes);
        self
    }
}

impl ForceModel for StiffnessProportionalDamping {
    fn name(&self) -> &str {
        &self.name
    }
    fn declare_sparsity(&self, pattern: &mut SparsityPattern) {
        self.hull
            .stiffness()
            .for_each_entry(|i, j, _| pattern.couple(i, j));
    }
    fn components(&self) -> Vec<ComponentSpec> {
        vec![ComponentSpec::new(
            self.component.clone(),
            EnergyRole::Dissipative,
        )]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        let n = self.hull.dof_count();
        self.hull
            .stiffness()
            .multiply_into(&s.v[..n], &mut out[0][..n]);
        out[0][..n].iter_mut().for_each(|x| *x *= self.beta_s);
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        let c = f.kv * self.beta_s;
        if c != 0.0 {
            self.hull
                .stiffness()
                .for_each_entry(|i, j, value| t.add(i, j, c * value));
        }
        Ok(())
    }
    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }
}
