//! The flight recorder: a bounded ring buffer of the last K steps' Newton iterations, with the
//! full residual and increment vectors. It is always on (a copy of two vectors per iteration),
//! so when a step fails its iterations — and those of the steps before it — can be inspected
//! without a rerun: the failure carries a [`FlightRecord`] to the observers.

/// One Newton iteration, in full.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IterationTrace {
    /// Index within the step (0 = the predictor).
    pub iteration: usize,
    /// The residual vector R at the iterate, N or N·m per DOF.
    pub residual: Vec<f64>,
    /// The displacement increment δx that produced the iterate (zeros at the predictor), m or
    /// rad per DOF; after line-search halvings, the increment actually applied.
    pub increment: Vec<f64>,
}

/// One step's iterations.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StepTrace {
    /// The step (1-based).
    pub step: usize,
    /// Its end time, s.
    pub time: f64,
    /// Whether the step was accepted (false for the failing step).
    pub accepted: bool,
    /// Its iterations, in order.
    pub iterations: Vec<IterationTrace>,
}

/// What the flight recorder held when a step failed: the steps oldest first, the failing
/// step last.
pub type FlightRecord = Vec<StepTrace>;

/// The ring buffer. Buffers are recycled, so a long run allocates only while its
/// iteration counts grow.
#[derive(Debug, Clone)]
pub struct FlightRecorder {
    capacity: usize,
    steps: std::collections::VecDeque<StepTrace>,
    spare: Vec<IterationTrace>,
}

impl FlightRecorder {
    /// A recorder of the last `capacity` steps (at least 1).
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity: capacity.max(1),
            steps: std::collections::VecDeque::with_capacity(capacity.max(1)),
            spare: Vec::new(),
        }
    }

    /// Steps kept.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Opens a new step, dropping the oldest when full (and any unfinished step: a retried
    /// step replaces it).
    pub fn begin_step(&mut self, step: usize, time: f64) {
        if self.steps.back().is_some_and(|s| !s.accepted) {
            if let Some(old) = self.steps.pop_back() {
                self.spare.extend(old.iterations);
            }
        }
        let mut recycled = if self.steps.len() >= self.capacity {
            self.steps.pop_front()
        } else {
            None
        };
        let iterations = match recycled.as_mut() {
            Some(old) => {
                self.spare.append(&mut old.iterations);
                std::mem::take(&mut old.iterations)
            }
            None => Vec::new(),
        };
        self.steps.push_back(StepTrace {
            step,
            time,
            accepted: false,
            iterations,
        });
    }

    /// Records one iteration of the open step.
    pub fn record(&mut self, iteration: usize, residual: &[f64], increment: &[f64]) {
        let mut trace = self.spare.pop().unwrap_or_else(|| IterationTrace {
            iteration,
            residual: Vec::new(),
            increment: Vec::new(),
        });
        trace.iteration = iteration;
        trace.residual.clear();
        trace.residual.extend_from_slice(residual);
        trace.increment.clear();
        trace.increment.extend_from_slice(increment);
        if let Some(step) = self.steps.back_mut() {
            step.iterations.push(trace);
        }
    }

    /// Marks the open step accepted.
    pub fn accept(&mut self) {
        if let Some(step) = self.steps.back_mut() {
            step.accepted = true;
        }
    }

    /// A copy of what is held, oldest step first.
    pub fn snapshot(&self) -> FlightRecord {
        self.steps.iter().cloned().collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_the_last_k_steps_and_the_open_one_last() {
        let mut f = FlightRecorder::new(3);
        for step in 1..=5 {
            f.begin_step(step, step as f64 * 0.1);
            for k in 0..step {
                f.record(k, &[step as f64, k as f64], &[0.5 * k as f64, 0.0]);
            }
            if step < 5 {
                f.accept();
            }
        }
        let held = f.snapshot();
        assert_eq!(
            held.iter().map(|s| s.step).collect::<Vec<_>>(),
            vec![3, 4, 5]
        );
        assert!(held[0].accepted && held[1].accepted && !held[2].accepted);
        assert_eq!(held[2].iterations.len(), 5);
        assert_eq!(held[2].iterations[4].residual, vec![5.0, 4.0]);
        assert_eq!(held[2].iterations[4].increment, vec![2.0, 0.0]);
        // recycled buffers carry nothing over
        assert_eq!(held[0].iterations.len(), 3);
        assert_eq!(held[0].iterations[0].residual, vec![3.0, 0.0]);
    }

    #[test]
    fn a_retried_step_replaces_its_failed_attempt() {
        let mut f = FlightRecorder::new(2);
        f.begin_step(1, 0.1);
        f.record(0, &[1.0], &[0.0]);
        f.accept();
        f.begin_step(2, 0.2);
        f.record(0, &[9.0], &[0.0]);
        f.begin_step(2, 0.15);
        f.record(0, &[3.0], &[0.0]);
        let held = f.snapshot();
        assert_eq!(held.len(), 2);
        assert_eq!(held[1].time, 0.15);
        assert_eq!(held[1].iterations[0].residual, vec![3.0]);
    }
}
