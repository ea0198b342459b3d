//! The one coupled time-domain solver: Newmark with Newton–Raphson at each step, the analysis
//! loop that drives it, the pluggable convergence test, the flight recorder, and the observer
//! seam.

mod analysis;
pub mod convergence;
mod failure;
pub mod flight_recorder;
mod newmark;
pub mod observer;
mod settings;

pub use analysis::{Analysis, RunReport};
pub use convergence::{ConvergenceTest, Criterion, Divergence, IterationStatus, NormTest, Verdict};
pub use failure::{FailureReason, IterationRecord, NonFiniteQuantity, StepFailure, WorstDof};
pub use flight_recorder::{FlightRecord, FlightRecorder, IterationTrace, StepTrace};
pub use newmark::{Evaluation, Newmark, SolverCounters};
pub use observer::{
    IterationEvent, NoObserver, Observer, ObserverError, Observers, RunEnd, RunStart, StepEvent,
};
pub use settings::{
    JacobianSource, LinearSolverKind, NewmarkParameters, NewtonMethod, NewtonSettings,
};
