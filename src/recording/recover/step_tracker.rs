//! The last whole step of a salvaged MCAP file ([`StepTracker`]).

/// Which recorded step is the last whole one in a salvaged file. A recording writes each
/// step's messages together, all with the step's simulated time as log time, its last one on
/// the same channel every step. So a step is complete once a message of a later time follows
/// it, and the file's final step is complete if its last message is on the channel that ended
/// the step before it; otherwise the crash cut it short (the open chunk held the rest).
#[derive(Debug, Default)]
pub(super) struct StepTracker {
    /// (log time, `/energy` sequence if seen, messages, channel of the last message).
    current: Option<(u64, Option<u64>, u64, u16)>,
    /// The last step known complete: (log time, `/energy` sequence if seen, last channel).
    complete: Option<(u64, Option<u64>, u16)>,
}

impl StepTracker {
    /// One message, in file order; `energy`: whether it is on `/energy` (its sequence is the
    /// step).
    pub(super) fn message(&mut self, log_time: u64, channel: u16, sequence: u32, energy: bool) {
        let step = energy.then_some(u64::from(sequence));
        match &mut self.current {
            Some((time, current_step, count, last)) if log_time <= *time => {
                *count += 1;
                *last = channel;
                if step.is_some() {
                    *current_step = step;
                }
            }
            _ => {
                if let Some((time, step, _, last)) = self.current {
                    self.complete = Some((time, step, last));
                }
                self.current = Some((log_time, step, 1, channel));
            }
        }
    }

    /// (the last complete step's log time and step, messages after it).
    pub(super) fn finish(&self) -> (Option<(u64, Option<u64>)>, u64) {
        match (self.current, self.complete) {
            (None, _) => (None, 0),
            (Some((time, step, _, last)), Some((_, _, ended))) if last == ended => {
                (Some((time, step)), 0)
            }
            (Some((time, step, _, _)), None) => (Some((time, step)), 0),
            (Some((_, _, count, _)), Some((time, step, _))) => (Some((time, step)), count),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::StepTracker;

    /// Steps of three channels (1, 2 = `/energy`, 3), step k at time 10k, the last `kept` of
    /// the last step's messages kept.
    fn tracker(steps: u32, kept_of_last: usize) -> StepTracker {
        let mut t = StepTracker::default();
        for step in 0..steps {
            let channels: &[u16] = if step + 1 == steps {
                &[1, 2, 3][..kept_of_last]
            } else {
                &[1, 2, 3]
            };
            for &c in channels {
                t.message(u64::from(step) * 10, c, step, c == 2);
            }
        }
        t
    }

    #[test]
    fn a_file_ending_at_a_step_end_has_no_unfinished_step() {
        assert_eq!(tracker(5, 3).finish(), (Some((40, Some(4))), 0));
        assert_eq!(tracker(1, 3).finish(), (Some((0, Some(0))), 0));
    }

    #[test]
    fn a_step_cut_short_is_not_counted_whole_whether_or_not_its_energy_was_kept() {
        // cut after channel 1: the energy of step 4 was lost
        assert_eq!(tracker(5, 1).finish(), (Some((30, Some(3))), 1));
        // cut after the energy: step 4's energy is there, the step is still not whole
        assert_eq!(tracker(5, 2).finish(), (Some((30, Some(3))), 2));
    }

    #[test]
    fn per_iteration_messages_of_a_step_share_its_time() {
        // a step's Newton iterations (channel 9, any count) before its per-step channels
        let mut t = StepTracker::default();
        for (step, iterations) in [(0u32, 3), (1, 5), (2, 2)] {
            for i in 0..iterations {
                t.message(u64::from(step), 9, 100 * step + i, false);
            }
            for c in [1u16, 2, 3] {
                t.message(u64::from(step), c, step, c == 2);
            }
        }
        assert_eq!(t.finish(), (Some((2, Some(2))), 0));
        t.message(3, 9, 300, false);
        assert_eq!(t.finish(), (Some((2, Some(2))), 1));
    }

    #[test]
    fn nothing_read_is_no_step() {
        assert_eq!(StepTracker::default().finish(), (None, 0));
    }
}
