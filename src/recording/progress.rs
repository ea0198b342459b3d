//! A progress bar on stderr: steps, simulated time, steps per second and the Newton iterations
//! of the last step. Quiet when stderr is not a terminal.

use crate::solver::{Observer, ObserverError, RunEnd, RunStart, StepEvent};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Shows a run's progress.
pub struct ProgressObserver {
    bar: ProgressBar,
    last_message: Instant,
}

impl Default for ProgressObserver {
    fn default() -> Self {
        Self::new()
    }
}

impl ProgressObserver {
    /// A bar on stderr, hidden when stderr is not a terminal.
    pub fn new() -> Self {
        let target = if std::io::stderr().is_terminal() {
            ProgressDrawTarget::stderr_with_hz(10)
        } else {
            ProgressDrawTarget::hidden()
        };
        Self::with_target(target)
    }

    /// A bar that never draws (tests, benchmarks).
    pub fn hidden() -> Self {
        Self::with_target(ProgressDrawTarget::hidden())
    }

    fn with_target(target: ProgressDrawTarget) -> Self {
        let bar = ProgressBar::with_draw_target(Some(0), target);
        if let Ok(style) =
            ProgressStyle::with_template("{bar:30} {pos}/{len} steps  {msg}  {per_sec}  eta {eta}")
        {
            bar.set_style(style);
        }
        Self {
            bar,
            last_message: Instant::now(),
        }
    }

    /// Whether the bar draws.
    pub fn is_hidden(&self) -> bool {
        self.bar.is_hidden()
    }
}

impl Observer for ProgressObserver {
    fn on_start(&mut self, start: &RunStart) -> Result<(), ObserverError> {
        self.bar.set_length(start.planned_steps as u64);
        self.bar.set_position(0);
        self.bar.reset_elapsed();
        Ok(())
    }

    fn on_step(&mut self, event: &StepEvent) -> Result<(), ObserverError> {
        self.bar.set_position(event.step as u64);
        if !self.bar.is_hidden() && self.last_message.elapsed() >= Duration::from_millis(100) {
            self.last_message = Instant::now();
            self.bar.set_message(format!(
                "t = {:.4} s  Newton {}",
                event.time, event.iterations
            ));
        }
        Ok(())
    }

    fn on_end(&mut self, end: &RunEnd, _last: &StepEvent) -> Result<(), ObserverError> {
        match end {
            // the study prints the failure as one line of its own
            RunEnd::Failed(_) => self.bar.finish_and_clear(),
            _ => self.bar.abandon_with_message(end.describe()),
        }
        Ok(())
    }
}
