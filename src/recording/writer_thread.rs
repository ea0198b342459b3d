//! A sink on a writer thread of its own: the recorder's thread only copies each message's
//! values into a reusable batch buffer; the wrapped sink (the Rerun sink: columns, Arrow
//! arrays, the 3-D scene, chunk encoding) runs on the writer thread. The queue between them
//! is bounded ([`QUEUE_BATCHES`] batches of about [`BATCH_VALUES`] values): when the writer
//! falls behind, the recorder waits (back-pressure), so memory stays bounded.
//!
//! A failure on the writer thread (a write error naming the file and the OS error) is kept and
//! returned by the next call on the recorder's side — at the latest one batch later — so the
//! run stops at once; the wrapped sink is still finished (whatever it wrote stays readable).

use super::plan::{Channel, ChannelPlan};
use super::settings::RecordingSettings;
use super::sink::{Emphasis, EndRecord, RunDescription, Sink, TimeIndex};
use super::RecordingError;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// Values per batch handed to the writer thread (512 KiB).
pub const BATCH_VALUES: usize = 1 << 16;
/// Batches queued between the recorder and the writer thread.
pub const QUEUE_BATCHES: usize = 4;

enum Op {
    Write {
        channel: usize,
        index: TimeIndex,
        start: usize,
        len: usize,
    },
    EndStep(TimeIndex),
    End(EndRecord),
}

#[derive(Default)]
struct Batch {
    ops: Vec<Op>,
    values: Vec<f64>,
}

type Inner = Box<dyn Sink + Send>;

/// The first failure on the writer thread.
#[derive(Default)]
struct Failure {
    raised: AtomicBool,
    error: Mutex<Option<String>>,
}

impl Failure {
    fn raise(&self, e: &RecordingError) {
        let mut slot = self.error.lock().unwrap_or_else(|p| p.into_inner());
        if slot.is_none() {
            *slot = Some(match e {
                RecordingError::Rerun(text) => text.clone(),
                other => other.to_string(),
            });
        }
        self.raised.store(true, Ordering::Release);
    }

    fn check(&self) -> Result<(), RecordingError> {
        if !self.raised.load(Ordering::Acquire) {
            return Ok(());
        }
        let text = self
            .error
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone()
            .unwrap_or_default();
        Err(RecordingError::Rerun(text))
    }
}

/// Runs a sink on a writer thread (see the module docs).
pub struct ThreadedSink {
    name: String,
    settings: RecordingSettings,
    /// The sink until the run starts (it is started on the caller's thread, then moved).
    idle: Option<Inner>,
    sender: Option<SyncSender<Batch>>,
    spare: Option<Receiver<Batch>>,
    batch: Batch,
    failure: Arc<Failure>,
    worker: Option<JoinHandle<Result<(), RecordingError>>>,
    finished: bool,
}

impl ThreadedSink {
    /// Wraps `inner`, which takes the steps and levels of `settings` (its `wants` is answered
    /// here from them); `name` names the thread.
    pub fn new(name: &str, inner: Inner, settings: RecordingSettings) -> Self {
        Self {
            name: name.to_string(),
            settings,
            idle: Some(inner),
            sender: None,
            spare: None,
            batch: Batch::default(),
            failure: Arc::new(Failure::default()),
            worker: None,
            finished: false,
        }
    }

    fn spawn(&mut self, mut inner: Inner) -> Result<(), RecordingError> {
        let (sender, receiver) = sync_channel::<Batch>(QUEUE_BATCHES);
        let (spare_sender, spare_receiver) = sync_channel::<Batch>(QUEUE_BATCHES + 2);
        let failure = self.failure.clone();
        let handle = std::thread::Builder::new()
            .name(self.name.clone())
            .spawn(move || {
                let mut first: Option<RecordingError> = None;
                for mut batch in receiver {
                    if first.is_none() {
                        if let Err(e) = apply(inner.as_mut(), &mut batch) {
                            failure.raise(&e);
                            first = Some(e);
                        }
                    }
                    batch.ops.clear();
                    batch.values.clear();
                    let _ = spare_sender.try_send(batch);
                }
                // the queue closed: the sink closes its file (after a failure too: what was
                // written gets its footer)
                let finished = inner.finish();
                match first {
                    Some(e) => Err(e),
                    None => finished,
                }
            })
            .map_err(|e| {
                RecordingError::Rerun(format!("cannot start the writer thread {}: {e}", self.name))
            })?;
        self.sender = Some(sender);
        self.spare = Some(spare_receiver);
        self.worker = Some(handle);
        Ok(())
    }

    fn send_batch(&mut self) -> Result<(), RecordingError> {
        self.failure.check()?;
        if self.batch.ops.is_empty() {
            return Ok(());
        }
        let Some(sender) = &self.sender else {
            return Err(RecordingError::Rerun(format!(
                "{}: already closed",
                self.name
            )));
        };
        let next = self
            .spare
            .as_ref()
            .and_then(|r| r.try_recv().ok())
            .unwrap_or_else(|| Batch {
                ops: Vec::with_capacity(self.batch.ops.capacity()),
                values: Vec::with_capacity(BATCH_VALUES + BATCH_VALUES / 4),
            });
        let batch = std::mem::replace(&mut self.batch, next);
        if sender.send(batch).is_err() {
            // the thread ended: its error says why
            self.failure.check()?;
            return Err(RecordingError::Rerun(format!(
                "{}: the writer thread stopped",
                self.name
            )));
        }
        Ok(())
    }

    fn close(&mut self) -> Result<(), RecordingError> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        if let Some(mut inner) = self.idle.take() {
            // never started: nothing was queued
            return inner.finish();
        }
        let sent = self.send_batch();
        self.sender = None; // closes the queue
        let joined = match self.worker.take() {
            Some(worker) => worker.join().unwrap_or_else(|_| {
                Err(RecordingError::Rerun(format!(
                    "{}: the writer thread panicked",
                    self.name
                )))
            }),
            None => Ok(()),
        };
        joined.and(sent)
    }
}

fn apply(inner: &mut dyn Sink, batch: &mut Batch) -> Result<(), RecordingError> {
    for op in batch.ops.drain(..) {
        match op {
            Op::Write {
                channel,
                index,
                start,
                len,
            } => inner.write(channel, &index, &batch.values[start..start + len])?,
            Op::EndStep(index) => inner.end_step(&index)?,
            Op::End(record) => inner.end(&record)?,
        }
    }
    Ok(())
}

impl Sink for ThreadedSink {
    fn wants(&self, channel: &Channel, step: usize, emphasis: Emphasis) -> bool {
        emphasis.records(channel, &self.settings, step)
    }

    fn start(&mut self, plan: &ChannelPlan, run: &RunDescription) -> Result<(), RecordingError> {
        let Some(mut inner) = self.idle.take() else {
            return Ok(());
        };
        if let Err(e) = inner.start(plan, run) {
            let _ = inner.finish();
            self.finished = true;
            return Err(e);
        }
        self.spawn(inner)
    }

    fn write(
        &mut self,
        channel: usize,
        index: &TimeIndex,
        values: &[f64],
    ) -> Result<(), RecordingError> {
        let start = self.batch.values.len();
        self.batch.values.extend_from_slice(values);
        self.batch.ops.push(Op::Write {
            channel,
            index: *index,
            start,
            len: values.len(),
        });
        Ok(())
    }

    fn end_step(&mut self, index: &TimeIndex) -> Result<(), RecordingError> {
        self.batch.ops.push(Op::EndStep(*index));
        if self.batch.values.len() >= BATCH_VALUES {
            self.send_batch()?;
        }
        Ok(())
    }

    fn end(&mut self, record: &EndRecord) -> Result<(), RecordingError> {
        self.batch.ops.push(Op::End(record.clone()));
        Ok(())
    }

    fn finish(&mut self) -> Result<(), RecordingError> {
        self.close()
    }
}

impl Drop for ThreadedSink {
    fn drop(&mut self) {
        let _ = self.close();
    }
}
