//! The observer seam: what a recorder, a progress bar or a test sees of a run.
//!
//! The integrator never calls observers; the [`crate::solver::Analysis`] loop does, after each
//! Newton iteration (replayed from the step's iteration log) and after each accepted step, in the
//! style of OpenSees recorders at step and iteration level and argmin observers. Every method has
//! a no-op default, so an observer implements only what it needs.

use crate::energy::EnergySnapshot;
use crate::solver::{Criterion, StepFailure};
use crate::system::System;

/// An error raised by an observer (a recording that cannot be written). Ends the run.
#[derive(Debug, thiserror::Error)]
#[error("observer `{observer}`: {message}")]
pub struct ObserverError {
    /// Which observer.
    pub observer: String,
    /// What went wrong.
    pub message: String,
}

/// What an observer learns when the run starts.
pub struct RunStart<'a> {
    /// The system (DOF names, models, component specs, scalar names).
    pub system: &'a System,
    /// Time step, s.
    pub dt: f64,
    /// Number of steps planned.
    pub planned_steps: usize,
    /// Start time, s.
    pub start_time: f64,
    /// Initial state (step 0).
    pub initial: StepEvent<'a>,
}

/// One Newton iteration (after its line-search halvings, if any).
///
/// Every norm is the ∞-norm (largest |entry|) over all DOF. Forces are in N (N·m on rotational
/// DOF), increments in m (rad).
#[derive(Debug, Clone, Copy)]
pub struct IterationEvent<'a> {
    /// Step being solved (1-based; step 0 is the initial state).
    pub step: usize,
    /// Time at the end of that step, s.
    pub time: f64,
    /// Iteration index within the step (0 = the predictor; k = after the k-th solve).
    pub iteration: usize,
    /// Iteration counter running continuously across steps (monotonic).
    pub global_iteration: u64,
    /// ‖R‖∞ at this iterate, N (or N·m).
    pub residual_norm_inf: f64,
    /// ‖R‖∞ / F, dimensionless, where the force scale F is the largest |entry| of any single
    /// force component at this iterate (inertia, stiffness, damping, loads, …), so that a
    /// residual small next to the forces in play counts as small.
    pub relative_residual: f64,
    /// ‖δx‖∞ of the displacement increment this iteration applied (after line-search
    /// halvings), m (or rad); 0 at the predictor.
    pub increment_norm_inf: f64,
    /// Whether the tangent was rebuilt and factored for this iteration's solve.
    pub tangent_rebuilt: bool,
    /// What the convergence test decided at this iterate (`continue` unless it is the last).
    pub criterion: Criterion,
    /// Line-search halvings of this iteration's increment (each one residual evaluation).
    pub line_search_backtracks: usize,
    /// The DOF with the largest |residual| (global index).
    pub worst_dof: usize,
    /// Its name (`node07/w`, `absorber/x`).
    pub worst_dof_name: &'a str,
    /// The residual at that DOF (signed), N (or N·m); |worst_residual| = residual_norm_inf.
    pub worst_residual: f64,
    /// The residual vector, when the observer asked for it for this step.
    pub residual: Option<&'a [f64]>,
}

/// One accepted step (or the initial state, step 0).
#[derive(Clone, Copy)]
pub struct StepEvent<'a> {
    /// Step index (0 = initial state).
    pub step: usize,
    /// Time, s.
    pub time: f64,
    /// Displacements, m or rad.
    pub x: &'a [f64],
    /// Velocities, m/s or rad/s.
    pub v: &'a [f64],
    /// Accelerations, m/s² or rad/s².
    pub a: &'a [f64],
    /// Newton iterations the step took (solves).
    pub iterations: usize,
    /// The system, for component forces and model scalars.
    pub system: &'a System,
    /// The energy ledger.
    pub energy: &'a EnergySnapshot,
}

/// How a run ended.
#[derive(Debug, Clone)]
pub enum RunEnd {
    /// Every planned step was taken.
    Completed {
        /// Steps taken.
        steps: usize,
        /// Final time, s.
        time: f64,
    },
    /// A step failed (Newton divergence, a non-finite value, a model or linear-solver error).
    /// The failure carries the flight recorder's residual and increment vectors of the last
    /// steps, the failing one last.
    Failed(Box<StepFailure>),
    /// The stop flag was raised (Ctrl-C).
    Interrupted {
        /// Last accepted step.
        step: usize,
        /// Its time, s.
        time: f64,
    },
    /// An observer failed.
    ObserverFailed {
        /// Its message.
        message: String,
    },
}

impl RunEnd {
    /// A one-line description for the last record of a recording.
    pub fn describe(&self) -> String {
        match self {
            RunEnd::Completed { steps, time } => {
                format!("completed: {steps} steps, t = {time:.6} s")
            }
            RunEnd::Failed(f) => format!("failed: {f}"),
            RunEnd::Interrupted { step, time } => {
                format!("interrupted at step {step}, t = {time:.6} s")
            }
            RunEnd::ObserverFailed { message } => format!("observer failed: {message}"),
        }
    }

    /// A short machine-readable status: `completed`, `failed`, `interrupted`, `observer_failed`.
    pub fn status(&self) -> &'static str {
        match self {
            RunEnd::Completed { .. } => "completed",
            RunEnd::Failed(_) => "failed",
            RunEnd::Interrupted { .. } => "interrupted",
            RunEnd::ObserverFailed { .. } => "observer_failed",
        }
    }
}

/// Receives the events of a run. Every method has a no-op default.
pub trait Observer {
    /// Whether the full residual vector of the iterations of `step` is wanted (costs a copy).
    fn wants_residuals(&self, _step: usize) -> bool {
        false
    }
    /// Called once before the first step, with the initial state.
    fn on_start(&mut self, _start: &RunStart) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Called for every Newton iteration of an accepted (or failed) step, in order.
    fn on_iteration(&mut self, _event: &IterationEvent) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Called after every accepted step.
    fn on_step(&mut self, _event: &StepEvent) -> Result<(), ObserverError> {
        Ok(())
    }
    /// Called once at the end, however the run ended; the place to flush and close files.
    fn on_end(&mut self, _end: &RunEnd, _last: &StepEvent) -> Result<(), ObserverError> {
        Ok(())
    }
}

/// An observer that does nothing.
#[derive(Debug, Default, Clone, Copy)]
pub struct NoObserver;

impl Observer for NoObserver {}

/// Several observers, called in order.
#[derive(Default)]
pub struct Observers<'o> {
    list: Vec<&'o mut dyn Observer>,
}

impl<'o> Observers<'o> {
    /// No observers.
    pub fn new() -> Self {
        Self { list: Vec::new() }
    }
    /// Adds one.
    pub fn with(mut self, observer: &'o mut dyn Observer) -> Self {
        self.list.push(observer);
        self
    }
}

impl Observer for Observers<'_> {
    fn wants_residuals(&self, step: usize) -> bool {
        self.list.iter().any(|o| o.wants_residuals(step))
    }
    fn on_start(&mut self, start: &RunStart) -> Result<(), ObserverError> {
        self.list.iter_mut().try_for_each(|o| o.on_start(start))
    }
    fn on_iteration(&mut self, event: &IterationEvent) -> Result<(), ObserverError> {
        self.list.iter_mut().try_for_each(|o| o.on_iteration(event))
    }
    fn on_step(&mut self, event: &StepEvent) -> Result<(), ObserverError> {
        self.list.iter_mut().try_for_each(|o| o.on_step(event))
    }
    fn on_end(&mut self, end: &RunEnd, last: &StepEvent) -> Result<(), ObserverError> {
        // every observer gets its end call even if an earlier one fails
        let mut first_error = None;
        for o in self.list.iter_mut() {
            if let Err(e) = o.on_end(end, last) {
                first_error.get_or_insert(e);
            }
        }
        first_error.map_or(Ok(()), Err)
    }
}
