//! What a study refuses before it runs anything, and how a case that did not start is told:
//! the checks of every case before the run folder exists, and the error of a case refused at
//! set-up (bad input, exit status 2) or failed to start.

use super::config::Case;
use super::runner::{CaseOutcome, RunOptions};
use crate::scenario::{Scenario, SetupError};

/// Refuses, before the run folder exists, what would make a case or the whole run pointless:
/// a `--trace-steps` range past every case, and each case's bad input that needs no more
/// than the hull ([`Scenario::precheck`]), named where it was written.
pub fn check_cases(cases: &[Case], options: &RunOptions) -> anyhow::Result<()> {
    // a trace of steps no case reaches would record nothing, silently
    if let Some(trace) = options.recording.as_ref().and_then(|r| r.trace) {
        let longest = cases
            .iter()
            .map(|c| c.config.solver.time_grid().steps)
            .max()
            .unwrap_or(0);
        if trace.start > longest {
            return Err(crate::error::InvalidField::new(
                "--trace-steps",
                trace,
                format!("past the end: the longest case takes {longest} steps"),
            )
            .into());
        }
    }
    for case in cases {
        Scenario::precheck(&case.config, options.size_limit)
            .map_err(|e: SetupError| case.locate_setup_error(e))
            .map_err(|e: SetupError| {
                anyhow::Error::new(e).context(format!("case `{}`", case.name))
            })?;
    }
    Ok(())
}

/// Whether every case was refused at set-up for bad input (none ran): the study writes no
/// summary, figures or folder then, and exits with status 2.
pub fn all_refused(outcomes: &[Result<CaseOutcome, CaseError>]) -> bool {
    !outcomes.is_empty() && outcomes.iter().all(|o| matches!(o, Err(e) if e.bad_input))
}

/// A case that did not start (its setup was refused or failed), in words, and whether the
/// reason was bad input (exit status 2) rather than a failure of the run (exit status 1).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(into = "String")]
pub struct CaseError {
    /// The reason with its causes, on one line.
    pub message: String,
    /// The reason is bad input: a refused field or a config that does not parse.
    pub bad_input: bool,
}

impl CaseError {
    /// The error of `error`, classified as [`crate::exit::status_of`] classifies it.
    pub fn of(error: &anyhow::Error) -> Self {
        CaseError {
            // each cause once (`file: No space left on device (os error 28)`, not twice)
            message: crate::exit::one_line(error),
            bad_input: crate::exit::status_of(error) == crate::exit::BAD_INPUT,
        }
    }

    /// The same error with `context` in front of its message.
    pub fn within(self, context: &str) -> Self {
        CaseError {
            message: format!("{context}: {}", self.message),
            ..self
        }
    }
}

impl std::fmt::Display for CaseError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl From<CaseError> for String {
    fn from(e: CaseError) -> String {
        e.message
    }
}
