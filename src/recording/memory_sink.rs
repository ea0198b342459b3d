//! The in-memory sink: the messages of chosen channels, every step, as flat rows (for tests and
//! for reductions that need whole histories). Memory grows with the steps kept: choose the
//! channels.

use super::plan::{Channel, ChannelKey, ChannelPlan};
use super::sink::{Emphasis, EndRecord, RunDescription, Sink, TimeIndex};
use super::RecordingError;

/// The messages of one channel.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ChannelHistory {
    /// Step (or, per iteration, the step of the iteration) of each message.
    pub steps: Vec<i64>,
    /// Global iteration of each message (per-iteration channels).
    pub iterations: Vec<i64>,
    /// Simulation time of each message, s.
    pub times_s: Vec<f64>,
    /// The flat values, one row per message.
    pub values: Vec<f64>,
    /// Values per message.
    pub width: usize,
}

impl ChannelHistory {
    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.width..(i + 1) * self.width]
    }

    /// Column `k` (value `k` of every message).
    pub fn column(&self, k: usize) -> Vec<f64> {
        self.values
            .iter()
            .skip(k)
            .step_by(self.width.max(1))
            .copied()
            .collect()
    }

    /// Messages kept.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether none was kept.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }
}

/// Keeps every message of the channels its filter accepts, at every step.
pub struct MemorySink {
    filter: Box<dyn Fn(&ChannelKey) -> bool + Send>,
    plan: Option<ChannelPlan>,
    histories: Vec<Option<ChannelHistory>>,
    end: Option<EndRecord>,
    steps_ended: usize,
}

impl MemorySink {
    /// Keeps the channels `filter` accepts.
    pub fn new(filter: impl Fn(&ChannelKey) -> bool + Send + 'static) -> Self {
        Self {
            filter: Box::new(filter),
            plan: None,
            histories: Vec::new(),
            end: None,
            steps_ended: 0,
        }
    }

    /// Keeps every channel.
    pub fn everything() -> Self {
        Self::new(|_| true)
    }

    /// The plan it was given.
    pub fn plan(&self) -> Option<&ChannelPlan> {
        self.plan.as_ref()
    }

    /// The history of the first channel whose key satisfies `f`.
    pub fn history(&self, f: impl Fn(&ChannelKey) -> bool) -> Option<&ChannelHistory> {
        let plan = self.plan.as_ref()?;
        let i = plan.find(f)?;
        self.histories.get(i)?.as_ref()
    }

    /// The final record, once the run has ended.
    pub fn end_record(&self) -> Option<&EndRecord> {
        self.end.as_ref()
    }

    /// Steps ended (recorded steps).
    pub fn steps_ended(&self) -> usize {
        self.steps_ended
    }
}

impl Sink for MemorySink {
    fn wants(&self, channel: &Channel, _step: usize, _emphasis: Emphasis) -> bool {
        (self.filter)(&channel.key)
    }

    fn start(&mut self, plan: &ChannelPlan, _run: &RunDescription) -> Result<(), RecordingError> {
        self.histories = plan
            .channels
            .iter()
            .map(|c| {
                (self.filter)(&c.key).then(|| ChannelHistory {
                    width: c.message.count(),
                    ..Default::default()
                })
            })
            .collect();
        self.plan = Some(plan.clone());
        Ok(())
    }

    fn write(
        &mut self,
        channel: usize,
        index: &TimeIndex,
        values: &[f64],
    ) -> Result<(), RecordingError> {
        if let Some(Some(h)) = self.histories.get_mut(channel) {
            h.steps.push(index.step);
            h.times_s.push(index.time_s);
            if let Some(i) = index.iteration {
                h.iterations.push(i);
            }
            h.values.extend_from_slice(values);
            h.values.resize(h.steps.len() * h.width, f64::NAN);
        }
        Ok(())
    }

    fn end_step(&mut self, _index: &TimeIndex) -> Result<(), RecordingError> {
        self.steps_ended += 1;
        Ok(())
    }

    fn end(&mut self, record: &EndRecord) -> Result<(), RecordingError> {
        self.end = Some(record.clone());
        Ok(())
    }
}
