//! The MCAP sink: one channel per plan channel, each with its own `ros2msg` schema
//! ([`super::message`]) and the plan's description of it (fields, units, labels, display
//! groups) as channel metadata, written once. A channel is declared with its first message, so
//! the file declares no channel that carries none.
//!
//! CDR encoding and chunk compression (zstd) run on a background thread, so they overlap the
//! solver; the recorder only copies the values. The queue between them is bounded (memory
//! stays bounded); the file is finished (summary, indexes, footer) however the run ends.

use super::cdr;
use super::mcap_file::McapFile;
use super::message::Layout;
use super::plan::{Channel, ChannelPlan};
use super::settings::RecordingSettings;
use super::sink::{Emphasis, EndRecord, RunDescription, Sink, TimeIndex};
use super::{schema, RecordingError};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// Batches queued between the recorder and the writer thread.
const QUEUE_LENGTH: usize = 4;
/// Messages per batch handed to the writer thread (fewer thread wake-ups).
const BATCH_MESSAGES: usize = 4096;
/// Values per batch handed to the writer thread (512 KiB).
const BATCH_VALUES: usize = 1 << 16;
/// zstd level: -5, a fast level (literals stored raw, and a match search that skips ahead
/// faster than at -1 where nothing matches, as in the float mantissas). On the main job at
/// `--record steps` the writer thread's zstd work was 0.78 G instructions against 1.40 G at -1
/// (streamed, through the `mcap` crate), for a file 3.4 % larger; compressed in one shot per
/// chunk ([`McapFile`]) it is 0.50 G (docs/recording.md, *Size and cost*).
const ZSTD_LEVEL: i32 = -5;
/// Uncompressed chunk size, bytes: 4 MiB (about 300 steps of the main job). Fewer chunks
/// than 1 MiB hold a smaller chunk index in memory until the summary is written, for the same
/// compression; a crash loses at most the last chunk. The first chunks are smaller (256 KiB,
/// doubling: [`McapFile`]), so a run that dies early still leaves whole chunks.
const CHUNK_BYTES: usize = 4 << 20;

/// Simulation time, s → MCAP log time, ns (negative times clamp to 0).
pub fn time_to_nanos(time_s: f64) -> u64 {
    if time_s.is_finite() && time_s > 0.0 {
        (time_s * 1e9).round() as u64
    } else {
        0
    }
}

/// What the finished file holds.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct McapStatistics {
    /// The file.
    pub path: PathBuf,
    /// Messages written.
    pub messages: u64,
    /// File size, bytes.
    pub bytes: u64,
}

/// How one channel is declared and encoded.
struct ChannelSpec {
    topic: String,
    schema_name: String,
    definition: String,
    metadata: BTreeMap<String, String>,
    layout: Layout,
}

impl ChannelSpec {
    fn of(channel: &Channel) -> Self {
        let mut metadata = BTreeMap::new();
        metadata.insert(
            schema::CHANNEL_METADATA.to_string(),
            serde_json::to_string(channel).unwrap_or_default(),
        );
        metadata.insert("description".to_string(), channel.message.doc.clone());
        Self {
            topic: channel.topic.clone(),
            schema_name: channel.message.schema_name(),
            definition: channel.message.definition(),
            metadata,
            layout: channel.message.layout(),
        }
    }

    fn run_end() -> Self {
        let mut metadata = BTreeMap::new();
        metadata.insert(
            "description".to_string(),
            schema::RUN_END_DESCRIPTION.to_string(),
        );
        Self {
            topic: schema::RUN_END_TOPIC.to_string(),
            schema_name: schema::RUN_END_SCHEMA_NAME.to_string(),
            definition: schema::RUN_END_DEFINITION.to_string(),
            metadata,
            layout: Layout::default(),
        }
    }
}

enum Command {
    /// Flat values of channel `channel`: `values[start..start + len]` of the batch.
    Values {
        channel: usize,
        sequence: u32,
        log_time: u64,
        start: usize,
        len: usize,
    },
    /// An encoded message.
    Encoded {
        channel: usize,
        sequence: u32,
        log_time: u64,
        data: Vec<u8>,
    },
    Metadata {
        name: String,
        entries: BTreeMap<String, String>,
    },
}

type McapWriter = McapFile<BufWriter<File>>;

/// Messages handed to the writer thread at once; the values of all its messages in one
/// buffer (the recorder's side only copies into it; batches are reused).
#[derive(Default)]
struct Batch {
    commands: Vec<Command>,
    values: Vec<f64>,
}

/// The writer thread's state.
struct Worker {
    writer: McapWriter,
    specs: Vec<ChannelSpec>,
    ids: Vec<Option<u16>>,
    written: u64,
}

impl Worker {
    fn channel_id(&mut self, channel: usize) -> std::io::Result<u16> {
        if let Some(id) = self.ids[channel] {
            return Ok(id);
        }
        let spec = &self.specs[channel];
        let schema = self.writer.add_schema(
            &spec.schema_name,
            schema::SCHEMA_ENCODING,
            spec.definition.as_bytes(),
        )?;
        let id = self.writer.add_channel(
            schema,
            &spec.topic,
            schema::MESSAGE_ENCODING,
            &spec.metadata,
        )?;
        self.ids[channel] = Some(id);
        Ok(id)
    }

    fn handle(&mut self, command: Command, values: &[f64]) -> std::io::Result<()> {
        match command {
            Command::Values {
                channel,
                sequence,
                log_time,
                start,
                len,
            } => {
                let channel_id = self.channel_id(channel)?;
                let layout = &self.specs[channel].layout;
                // the CDR payload is encoded straight into the chunk
                self.writer
                    .write_message(channel_id, sequence, log_time, |buffer| {
                        layout.encode_append(buffer, &values[start..start + len])
                    })?;
            }
            Command::Encoded {
                channel,
                sequence,
                log_time,
                data,
            } => {
                let channel_id = self.channel_id(channel)?;
                self.writer
                    .write_message(channel_id, sequence, log_time, |buffer| {
                        buffer.extend_from_slice(&data)
                    })?;
            }
            Command::Metadata { name, entries } => {
                return self.writer.write_metadata(&name, &entries);
            }
        }
        self.written += 1;
        Ok(())
    }
}

/// Writes an MCAP file.
pub struct McapSink {
    path: PathBuf,
    settings: RecordingSettings,
    setup: Option<McapWriter>,
    sender: Option<SyncSender<Batch>>,
    batch: Batch,
    spare: Option<Receiver<Batch>>,
    worker: Option<JoinHandle<Result<u64, String>>>,
    /// The writer thread's first error (the OS error of a failed write, with the file's path
    /// added by the caller), set at once so the run stops at the next batch.
    failure: Arc<Mutex<Option<String>>>,
    /// Index of the `/run/end` channel (after the plan's).
    run_end: usize,
    statistics: Option<McapStatistics>,
}

/// An error and its sources, `outer: inner: …` (the MCAP crate's I/O error hides the OS error
/// in its source).
pub(super) fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

fn mcap_error(path: &Path, e: impl std::fmt::Display) -> RecordingError {
    RecordingError::Mcap(format!("{}: {e}", path.display()))
}

impl McapSink {
    /// Creates the file (zstd chunks, CRCs, indexes and statistics on) for a recording with
    /// `settings` (which decide the steps and levels it takes).
    pub fn create(path: &Path, settings: RecordingSettings) -> Result<Self, RecordingError> {
        let file = File::create(path).map_err(|e| RecordingError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        super::write_lock::mark_being_written(&file);
        let writer = McapFile::new(
            BufWriter::with_capacity(1 << 16, file),
            "ros2",
            &format!("whipsim {}", env!("CARGO_PKG_VERSION")),
            ZSTD_LEVEL,
            CHUNK_BYTES,
        )
        .map_err(|e| mcap_error(path, error_chain(&e)))?;
        Ok(Self {
            path: path.to_path_buf(),
            settings,
            setup: Some(writer),
            sender: None,
            batch: Batch::default(),
            spare: None,
            worker: None,
            failure: Arc::new(Mutex::new(None)),
            run_end: 0,
            statistics: None,
        })
    }

    /// The file's statistics once finished.
    pub fn statistics(&self) -> Option<&McapStatistics> {
        self.statistics.as_ref()
    }

    fn start_worker(&mut self, specs: Vec<ChannelSpec>) -> Result<(), RecordingError> {
        let Some(writer) = self.setup.take() else {
            return Ok(());
        };
        self.run_end = specs.len();
        let mut specs = specs;
        specs.push(ChannelSpec::run_end());
        let (sender, receiver) = sync_channel::<Batch>(QUEUE_LENGTH);
        let (spare_sender, spare_receiver) = sync_channel::<Batch>(QUEUE_LENGTH + 2);
        let failure = self.failure.clone();
        let mut worker = Worker {
            writer,
            ids: vec![None; specs.len()],
            specs,
            written: 0,
        };
        let handle = std::thread::Builder::new()
            .name("whipsim-mcap".into())
            .spawn(move || {
                let mut first_error: Option<String> = None;
                for mut batch in receiver {
                    // after an error, drain so the recorder never blocks
                    for command in batch.commands.drain(..) {
                        if first_error.is_some() {
                            break;
                        }
                        if let Err(e) = worker.handle(command, &batch.values) {
                            let text = error_chain(&e);
                            *failure.lock().unwrap_or_else(|p| p.into_inner()) = Some(text.clone());
                            first_error = Some(text);
                        }
                    }
                    batch.commands.clear();
                    batch.values.clear();
                    let _ = spare_sender.try_send(batch);
                }
                // the queue closed: finish the file
                let finished = if first_error.is_some() {
                    Ok(()) // the file is left for `whipsim recover`
                } else {
                    worker.writer.finish().map_err(|e| error_chain(&e))
                };
                let flushed = worker
                    .writer
                    .into_inner()
                    .into_inner()
                    .map(drop)
                    .map_err(|e| e.to_string());
                match (first_error, finished, flushed) {
                    (Some(e), _, _) | (None, Err(e), _) | (None, Ok(()), Err(e)) => Err(e),
                    (None, Ok(()), Ok(())) => Ok(worker.written),
                }
            })
            .map_err(|e| RecordingError::Mcap(format!("cannot start the writer thread: {e}")))?;
        self.sender = Some(sender);
        self.spare = Some(spare_receiver);
        self.worker = Some(handle);
        Ok(())
    }

    fn send(&mut self, command: Command) -> Result<(), RecordingError> {
        self.batch.commands.push(command);
        if self.batch.commands.len() >= BATCH_MESSAGES || self.batch.values.len() >= BATCH_VALUES {
            self.send_batch()?;
        }
        Ok(())
    }

    fn send_batch(&mut self) -> Result<(), RecordingError> {
        if self.batch.commands.is_empty() {
            return Ok(());
        }
        let failure = self
            .failure
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone();
        if let Some(e) = failure {
            return Err(mcap_error(&self.path, e));
        }
        let sender = self.sender.as_ref().ok_or_else(|| {
            RecordingError::Mcap(format!("{}: already closed", self.path.display()))
        })?;
        let next = self
            .spare
            .as_ref()
            .and_then(|r| r.try_recv().ok())
            .unwrap_or_else(|| Batch {
                commands: Vec::with_capacity(BATCH_MESSAGES),
                values: Vec::with_capacity(BATCH_VALUES + BATCH_VALUES / 4),
            });
        let batch = std::mem::replace(&mut self.batch, next);
        sender.send(batch).map_err(|_| {
            RecordingError::Mcap(format!(
                "{}: the writer thread stopped",
                self.path.display()
            ))
        })
    }

    fn metadata(
        &mut self,
        name: &str,
        entries: BTreeMap<String, String>,
    ) -> Result<(), RecordingError> {
        if let Some(w) = self.setup.as_mut() {
            let path = self.path.clone();
            return w
                .write_metadata(name, &entries)
                .map_err(|e| mcap_error(&path, error_chain(&e)));
        }
        self.send(Command::Metadata {
            name: name.to_string(),
            entries,
        })
    }

    /// Finishes the file: summary, indexes, statistics, footer.
    fn close(&mut self) -> Result<McapStatistics, RecordingError> {
        if let Some(s) = &self.statistics {
            return Ok(s.clone());
        }
        if self.setup.is_some() {
            // nothing was ever started: the worker finishes the empty file
            self.start_worker(Vec::new())?;
        }
        let sent = self.send_batch();
        self.sender = None; // closes the queue
        let written = match self.worker.take() {
            Some(worker) => match worker.join() {
                Ok(Ok(n)) => n,
                Ok(Err(e)) => return Err(mcap_error(&self.path, e)),
                Err(_) => return Err(mcap_error(&self.path, "the writer thread panicked")),
            },
            None => 0,
        };
        sent?;
        let bytes = std::fs::metadata(&self.path).map(|m| m.len()).unwrap_or(0);
        let statistics = McapStatistics {
            path: self.path.clone(),
            messages: written,
            bytes,
        };
        self.statistics = Some(statistics.clone());
        Ok(statistics)
    }
}

impl Sink for McapSink {
    fn wants(&self, channel: &Channel, step: usize, emphasis: Emphasis) -> bool {
        emphasis.records(channel, &self.settings, step)
    }

    fn start(&mut self, plan: &ChannelPlan, run: &RunDescription) -> Result<(), RecordingError> {
        self.metadata(schema::RUN_METADATA, run.metadata.clone())?;
        let path = self.path.clone();
        if let (Some(w), Some((name, bytes))) = (self.setup.as_mut(), &run.config_file) {
            w.attach(0, 0, name, "application/toml", bytes)
                .map_err(|e| mcap_error(&path, error_chain(&e)))?;
        }
        self.start_worker(plan.channels.iter().map(ChannelSpec::of).collect())
    }

    fn write(
        &mut self,
        channel: usize,
        index: &TimeIndex,
        values: &[f64],
    ) -> Result<(), RecordingError> {
        let start = self.batch.values.len();
        self.batch.values.extend_from_slice(values);
        let sequence = index
            .iteration
            .unwrap_or(index.step)
            .clamp(0, u32::MAX as i64) as u32;
        self.send(Command::Values {
            channel,
            sequence,
            log_time: time_to_nanos(index.time_s),
            start,
            len: values.len(),
        })
    }

    fn end(&mut self, record: &EndRecord) -> Result<(), RecordingError> {
        if self.setup.is_some() {
            self.start_worker(Vec::new())?;
        }
        let json = serde_json::to_string(record).unwrap_or_default();
        let run_end = self.run_end;
        let written = self.send(Command::Encoded {
            channel: run_end,
            sequence: record.steps.min(u32::MAX as usize) as u32,
            log_time: time_to_nanos(record.time_s),
            data: cdr::encode_string(&json),
        });
        let mut entries = BTreeMap::new();
        entries.insert("status".to_string(), record.status.clone());
        entries.insert("description".to_string(), record.description.clone());
        entries.insert("steps".to_string(), record.steps.to_string());
        entries.insert("time_s".to_string(), format!("{:e}", record.time_s));
        let metadata = self.metadata(schema::RUN_END_METADATA, entries);
        written.and(metadata)
    }

    fn finish(&mut self) -> Result<(), RecordingError> {
        self.close().map(drop)
    }
}

impl Drop for McapSink {
    fn drop(&mut self) {
        let _ = self.close();
    }
}
