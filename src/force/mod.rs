//! The force-model seam: every physical mechanism (hull elasticity and inertia, each damping
//! mechanism, each hydrodynamic term, each internal device) is a [`ForceModel`].
//!
//! # The one sign convention
//!
//! Every model returns its **resisting** force `r(x, v, a, t)` on the global degrees of freedom,
//! and the equations of motion are `R = Σ_models r = 0` (thesis eq. 3-3/3-4). So a linear spring
//! gives `∂r/∂x = +K`, a mass gives `∂r/∂a = +M`, a dashpot `∂r/∂v = +C`, and a load that *drives*
//! the structure (the bubble flow, an impulse) enters with a **minus** sign: `r = −F(t)`.
//! Work done on the structure by a component over a step is therefore `−∫ r·dx`; the energy a
//! component *absorbs* from the structure is `+∫ r·dx`. This is the only place the convention is
//! written; everything else refers here.
//!
//! Units: forces in N on translational DOF and N·m on rotational DOF; displacements in m and rad,
//! velocities in m/s and rad/s, accelerations in m/s² and rad/s², time in s.

pub mod point;

use crate::dof::SparsityPattern;
use crate::linalg::TangentSink;

/// A trial state of the whole system, on the global DOF numbering.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics<'a> {
    /// Time, s.
    pub time: f64,
    /// Displacements, m or rad.
    pub x: &'a [f64],
    /// Velocities, m/s or rad/s.
    pub v: &'a [f64],
    /// Accelerations, m/s² or rad/s².
    pub a: &'a [f64],
}

/// The integrator's factors that turn the three partial Jacobians into one tangent
/// (Project Chrono style): `J = kx ∂r/∂x + kv ∂r/∂v + ka ∂r/∂a`.
/// For Newmark, `kx = 1`, `kv = γ/(βΔt)` (1/s), `ka = 1/(βΔt²)` (1/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TangentFactors {
    /// Factor on ∂r/∂x (dimensionless).
    pub kx: f64,
    /// Factor on ∂r/∂v, 1/s.
    pub kv: f64,
    /// Factor on ∂r/∂a, 1/s².
    pub ka: f64,
}

/// How a force component takes part in the energy ledger.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EnergyRole {
    /// Stores kinetic energy (an inertia term `M a`); its stored energy is `½ vᵀ M v`.
    Kinetic,
    /// Stores potential (strain) energy; its stored energy is a state function of `x`.
    Potential,
    /// Takes energy out of the structure (dampers, friction, drag, radiation): the absorbed
    /// work `+∫ r·dx` is booked as dissipated.
    Dissipative,
    /// Drives the structure (explosion bubble flow, prescribed loads): `−∫ r·dx` is booked as
    /// work input.
    Load,
}

/// Static description of one named force component of a model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ComponentSpec {
    /// Name of the component inside its model (`"elastic"`, `"inertia"`, `"drag"`, …).
    pub name: String,
    /// Its role in the energy ledger.
    pub role: EnergyRole,
}

impl ComponentSpec {
    /// A component spec.
    pub fn new(name: impl Into<String>, role: EnergyRole) -> Self {
        Self {
            name: name.into(),
            role,
        }
    }
}

/// Where a model's own degrees of freedom start in the global numbering.
#[derive(Debug, Clone, Copy)]
pub struct DofBinding {
    /// Index of the model's first own DOF in the global vectors (meaningless if it has none).
    pub first_own_dof: usize,
    /// Total number of global DOF.
    pub total_dofs: usize,
}

/// An error raised by a force model while evaluating.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The model met a state where it is not defined (for example a strip inside the bubble).
    #[error("model `{model}`: {reason}")]
    Invalid {
        /// The model's name.
        model: String,
        /// What went wrong.
        reason: String,
    },
}

/// A force model: one physical mechanism, with analytic partial Jacobians.
///
/// The solver calls, for each trial state of a Newton iteration, [`ForceModel::evaluate`] (and
/// [`ForceModel::add_tangent`] when it rebuilds the tangent); it calls [`ForceModel::commit`]
/// only when the step is accepted, so a model with history (friction, plasticity, a bubble
/// pulse counter) must keep its trial state separate from its committed state.
pub trait ForceModel: Send {
    /// A short name that says which device or mechanism this is (`"hull"`, `"modal_damping"`,
    /// `"tank_fwd"`). Unique within a system.
    fn name(&self) -> &str;

    /// Names of the degrees of freedom this model adds to the system (internal masses, tank
    /// sloshing modes); empty for models that act on hull DOF only.
    fn own_dof_names(&self) -> Vec<String> {
        Vec::new()
    }

    /// Told once, before anything is evaluated, where its own DOF are.
    fn bind(&mut self, _binding: DofBinding) {}

    /// Declares every pair of DOF whose tangent entry this model may write through
    /// [`TangentSink::add`] (low-rank terms need no declaration).
    fn declare_sparsity(&self, pattern: &mut SparsityPattern);

    /// The named components, in the order [`ForceModel::evaluate`] fills them.
    fn components(&self) -> Vec<ComponentSpec>;

    /// Evaluates the resisting force of every component at the trial state. `out[k]` (global
    /// length, already zeroed) receives component `k`.
    fn evaluate(&mut self, state: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError>;

    /// Adds `kx ∂r/∂x + kv ∂r/∂v + ka ∂r/∂a` at the trial state into the tangent.
    fn add_tangent(
        &mut self,
        state: &Kinematics,
        factors: TangentFactors,
        tangent: &mut dyn TangentSink,
    ) -> Result<(), ModelError>;

    /// Stored energy of component `component` at `state`, J: kinetic `½vᵀMv` for
    /// [`EnergyRole::Kinetic`], the potential for [`EnergyRole::Potential`], 0 for the others.
    fn stored_energy(&self, _state: &Kinematics, _component: usize) -> f64 {
        0.0
    }

    /// Accepts `state` as the converged state of the step: commit history variables.
    fn commit(&mut self, _state: &Kinematics) {}

    /// The model's diagnostics (named scalars recorded beside its forces), if it has any.
    fn diagnostics(&self) -> Option<&dyn crate::diagnostics::Diagnostics> {
        None
    }

    /// Notes the model wants the user to see (a truncation used, a regime warning).
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
}
