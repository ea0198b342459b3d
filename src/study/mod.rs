//! The studies of the thesis' chapter 4: a study file (a base config and its cases), a runner
//! that runs the cases in parallel with recording, the study's own probe (modal coordinates,
//! bending moments, velocities, energy per mechanism), damping identification of the 2-node mode,
//! the printed table, `summary.json` and static figures.

pub mod budget;
pub mod cli;
pub mod comparison;
pub mod config;
pub mod driver;
mod embedded;
pub mod failure;
pub mod figures;
pub mod probe;
pub mod refusal;
pub mod runner;
mod whipping;

pub use cli::{run_args, study_main, StudyArgs};
pub use config::{Case, CaseSpec, StudyFile, StudyHeader};
pub use driver::{run_file, Embedded, FileKind, RecordChoice, RunArgs};
pub use embedded::EMBEDDED;
pub use probe::{Histories, StationHistory, StudyProbe};
pub use runner::{run_case, run_study, CaseError, CaseOutcome, CaseSummary, RunOptions};
