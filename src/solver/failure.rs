//! The iteration log of a step and the failure of a step: why, where (the worst DOF), with the
//! residual history and the flight recorder's vectors.

use super::convergence::Criterion;
use super::flight_recorder::FlightRecord;
use crate::force::ModelError;
use crate::linalg::LinearError;

/// One Newton iteration of a step, as logged by the integrator. Norms are ∞-norms over all DOF.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IterationRecord {
    /// Index within the step (0 = residual at the predictor).
    pub iteration: usize,
    /// ‖R‖∞ at this iterate, N or N·m.
    pub residual_norm: f64,
    /// ‖R‖∞ over the force scale F (largest |entry| of any force component at this iterate),
    /// dimensionless.
    pub relative_residual: f64,
    /// ‖δx‖∞ of the increment that produced this iterate (0 for the predictor), m or rad;
    /// after line-search halvings, of the increment actually applied.
    pub increment_norm: f64,
    /// Whether the tangent was rebuilt for the solve that produced this iterate.
    pub tangent_rebuilt: bool,
    /// What the convergence test decided at this iterate.
    pub criterion: Criterion,
    /// Line-search halvings of the increment before this iterate was accepted as the
    /// iteration's result (each costs one residual evaluation).
    pub line_search_backtracks: usize,
    /// The DOF with the largest |residual| (global index).
    pub worst_dof: usize,
    /// The residual at that DOF (signed), N or N·m.
    pub worst_residual: f64,
    /// The residual vector, when requested.
    #[serde(skip)]
    pub residual: Option<Vec<f64>>,
}

/// Which quantity became NaN or infinite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NonFiniteQuantity {
    /// The residual (a force).
    Residual,
    /// A displacement.
    Displacement,
    /// A velocity.
    Velocity,
    /// An acceleration.
    Acceleration,
    /// A Newton increment (the linear solve).
    Increment,
    /// An entry of the tangent.
    Tangent,
    /// A term of the energy ledger.
    Energy,
}

impl std::fmt::Display for NonFiniteQuantity {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            NonFiniteQuantity::Residual => "residual force",
            NonFiniteQuantity::Displacement => "displacement",
            NonFiniteQuantity::Velocity => "velocity",
            NonFiniteQuantity::Acceleration => "acceleration",
            NonFiniteQuantity::Increment => "Newton increment",
            NonFiniteQuantity::Tangent => "tangent",
            NonFiniteQuantity::Energy => "energy ledger",
        })
    }
}

/// Why a step failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum FailureReason {
    /// Newton did not meet the tolerances within the iteration limit.
    #[error("Newton did not converge in {0} iterations")]
    NotConverged(usize),
    /// A value became NaN or infinite; `at` names the DOF (or the ledger term) where known.
    #[error("the {quantity} became non-finite{}", at.as_ref().map(|a| format!(" at {a}")).unwrap_or_default())]
    NonFinite {
        /// Which quantity.
        quantity: NonFiniteQuantity,
        /// Where (a DOF name or a ledger term), if known.
        at: Option<String>,
    },
    /// The linear solve failed.
    #[error("linear solve: {0}")]
    Linear(#[from] LinearError),
    /// A model refused the state.
    #[error("{0}")]
    Model(String),
}

impl FailureReason {
    /// A hint for the user, where one is known.
    pub fn hint(&self) -> Option<&'static str> {
        match self {
            FailureReason::NotConverged(_) => Some(
                "try a smaller Δt (solver.dt_s), or full Newton (solver.newton.method = \"full\")",
            ),
            FailureReason::NonFinite { .. } => Some(
                "the integration blew up: try a smaller Δt, or Newmark γ = ½, β = ¼ (unconditionally stable)",
            ),
            FailureReason::Linear(_) => Some(
                "the tangent is singular: check for an unsupported DOF or a zero mass, or try solver.newton.method = \"full\"",
            ),
            FailureReason::Model(_) => None,
        }
    }
}

impl From<ModelError> for FailureReason {
    fn from(e: ModelError) -> Self {
        FailureReason::Model(e.to_string())
    }
}

/// The DOF with the largest |residual| at a failing step's last iterate.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct WorstDof {
    /// Global index.
    pub index: usize,
    /// Name (`node07/w`, `absorber/x`).
    pub name: String,
    /// The residual there (signed), N or N·m.
    pub residual: f64,
}

/// A step that did not converge: step, time, the reason, the worst DOF, the residual history
/// of its iterations and the flight recorder's vectors.
#[derive(Debug, Clone, thiserror::Error)]
pub struct StepFailure {
    /// The failed step (1-based).
    pub step: usize,
    /// Its end time, s.
    pub time: f64,
    /// Why.
    pub reason: FailureReason,
    /// Every iteration tried.
    pub iterations: Vec<IterationRecord>,
    /// The worst DOF of the last iterate.
    pub worst_dof: Option<Box<WorstDof>>,
    /// The last steps' residual and increment vectors, the failing step last (empty for the
    /// initial state).
    pub flight_record: FlightRecord,
}

impl std::fmt::Display for StepFailure {
    /// `step 12 (t = 0.006000 s) failed: <reason>; worst DOF node07/w, residual 3.2e4;
    /// residual history [a → b → … (n more) → y → z]` — at most six norms, one short line.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "step {} (t = {:.6} s) failed: {}",
            self.step, self.time, self.reason
        )?;
        if let Some(w) = &self.worst_dof {
            if w.residual.is_finite() && w.residual != 0.0 {
                write!(f, "; worst DOF {}, residual {:.3e}", w.name, w.residual)?;
            }
        }
        let norms: Vec<String> = self
            .iterations
            .iter()
            .map(|r| format!("{:.3e}", r.residual_norm))
            .collect();
        let history = if norms.len() > 6 {
            format!(
                "{} → … ({} more) → {}",
                norms[..2].join(" → "),
                norms.len() - 6,
                norms[norms.len() - 4..].join(" → ")
            )
        } else {
            norms.join(" → ")
        };
        write!(f, "; residual history [{history}]")
    }
}

impl StepFailure {
    /// A failure of `step` at `time` after `iterations`; `dof_names` name the worst DOF.
    pub fn new(
        step: usize,
        time: f64,
        reason: FailureReason,
        iterations: Vec<IterationRecord>,
        dof_names: &[String],
        flight_record: FlightRecord,
    ) -> Self {
        let worst_dof = iterations.last().map(|r| {
            Box::new(WorstDof {
                index: r.worst_dof,
                name: dof_names
                    .get(r.worst_dof)
                    .cloned()
                    .unwrap_or_else(|| format!("dof {}", r.worst_dof)),
                residual: r.worst_residual,
            })
        });
        Self {
            step,
            time,
            reason,
            iterations,
            worst_dof,
            flight_record,
        }
    }

    /// The last iterate's residual ∞-norm, N or N·m (NaN if none was evaluated).
    pub fn last_residual_norm(&self) -> f64 {
        self.iterations.last().map_or(f64::NAN, |r| r.residual_norm)
    }
}
