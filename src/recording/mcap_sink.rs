//! The MCAP side of a recording: ROS 2 CDR messages (see [`super::schema`]) encoded and
//! written by a background thread, so CDR encoding and chunk compression (zstd) overlap the
//! solver; the recorder only copies the values. The queue between them is bounded, so memory
//! stays bounded; the file is finished (summary, indexes, footer) however the run ends.

use super::cdr::{Float64MultiArray, JointStateEncoder, MultiArrayDimension, Stamp};
use super::schema::{self, MessageType};
use super::RecordingError;
use mcap::records::{MessageHeader, Metadata};
use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// Batches queued between the recorder and the writer thread.
const QUEUE_LENGTH: usize = 16;
/// Messages per batch handed to the writer thread (fewer thread wake-ups).
const BATCH_MESSAGES: usize = 512;
/// Values per batch handed to the writer thread.
const BATCH_VALUES: usize = 1 << 17;
/// zstd level: the fastest (the data are repeated channel names and floats; level 3 costs
/// about twice the time for a few per cent of size; LZ4 through the `mcap` crate, with its
/// frame checksum, measured no cheaper and 35 % larger).
const ZSTD_LEVEL: u32 = 1;
/// Value buffers handed back by the writer thread for reuse.
const SPARE_BUFFERS: usize = 4096;

/// Simulation time, s → MCAP log time, ns (negative times clamp to 0).
pub fn time_to_nanos(time_s: f64) -> u64 {
    if time_s.is_finite() && time_s > 0.0 {
        (time_s * 1e9).round() as u64
    } else {
        0
    }
}

struct Header {
    channel: ChannelId,
    sequence: u32,
    log_time: u64,
}

enum Command {
    /// An encoded message.
    Encoded(Header, Vec<u8>),
    /// A `JointState`: `values` holds position, velocity and effort, of the given lengths;
    /// `names` is set when the channel's names changed.
    Joint {
        header: Header,
        names: Option<Arc<Vec<String>>>,
        names_version: u64,
        values: Vec<f64>,
        lengths: [usize; 3],
    },
    /// A `Float64MultiArray` with the given layout.
    Array(Header, Arc<Vec<MultiArrayDimension>>, Vec<f64>),
    Metadata(Metadata),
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

type McapWriter = mcap::Writer<BufWriter<File>>;

/// A channel of the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ChannelId {
    mcap: u16,
    local: usize,
}

/// Writes an MCAP file.
pub struct McapSink {
    path: PathBuf,
    setup: Option<McapWriter>,
    sender: Option<SyncSender<Vec<Command>>>,
    batch: Vec<Command>,
    batch_values: usize,
    spare: Option<Receiver<Vec<f64>>>,
    worker: Option<JoinHandle<Result<u64, String>>>,
    /// The writer thread's first error (the OS error of a failed write), set at once.
    failure: Arc<Mutex<Option<String>>>,
    schemas: HashMap<MessageType, u16>,
    /// Per channel: the names version last sent.
    sent_versions: Vec<Option<u64>>,
}

/// An error and its sources, `outer: inner: …` (the MCAP crate's I/O error hides the OS error
/// in its source).
fn error_chain(e: &dyn std::error::Error) -> String {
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

/// The writer thread's state.
struct Worker {
    writer: McapWriter,
    encoders: Vec<JointStateEncoder>,
    names: Vec<Arc<Vec<String>>>,
    buffer: Vec<u8>,
    spare: SyncSender<Vec<f64>>,
    written: u64,
}

impl Worker {
    fn write(&mut self, header: &Header, data: &[u8]) -> Result<(), mcap::McapError> {
        self.writer.write_to_known_channel(
            &MessageHeader {
                channel_id: header.channel.mcap,
                sequence: header.sequence,
                log_time: header.log_time,
                publish_time: header.log_time,
            },
            data,
        )?;
        self.written += 1;
        Ok(())
    }

    fn handle(&mut self, command: Command) -> Result<(), mcap::McapError> {
        match command {
            Command::Encoded(header, data) => self.write(&header, &data),
            Command::Joint {
                header,
                names,
                names_version,
                values,
                lengths,
            } => {
                let local = header.channel.local;
                if self.encoders.len() <= local {
                    self.encoders
                        .resize_with(local + 1, || JointStateEncoder::new("world"));
                    self.names.resize_with(local + 1, || Arc::new(Vec::new()));
                }
                if let Some(n) = names {
                    self.names[local] = n;
                }
                let (p, rest) = values.split_at(lengths[0].min(values.len()));
                let (v, e) = rest.split_at(lengths[1].min(rest.len()));
                let buffer = std::mem::take(&mut self.buffer);
                let data = self.encoders[local].encode_into(
                    buffer,
                    Stamp::from_nanos(header.log_time),
                    names_version,
                    &self.names[local],
                    p,
                    v,
                    &e[..lengths[2].min(e.len())],
                );
                let result = self.write(&header, &data);
                self.buffer = data;
                let _ = self.spare.try_send(values);
                result
            }
            Command::Array(header, dim, values) => {
                let buffer = std::mem::take(&mut self.buffer);
                let data = Float64MultiArray::encode_parts_into(buffer, &dim, 0, &values);
                let result = self.write(&header, &data);
                self.buffer = data;
                let _ = self.spare.try_send(values);
                result
            }
            Command::Metadata(m) => self.writer.write_metadata(&m),
        }
    }
}

impl McapSink {
    /// Creates the file (compressed chunks of 1 MiB, CRCs, indexes and statistics on).
    pub fn create(path: &Path) -> Result<Self, RecordingError> {
        let file = File::create(path).map_err(|e| RecordingError::Io {
            path: path.to_path_buf(),
            source: e,
        })?;
        let writer = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .compression_level(ZSTD_LEVEL)
            .compression_threads(0)
            .profile("ros2")
            .library(format!("whipsim {}", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::with_capacity(1 << 20, file))
            .map_err(|e| mcap_error(path, error_chain(&e)))?;
        Ok(Self {
            path: path.to_path_buf(),
            setup: Some(writer),
            sender: None,
            batch: Vec::with_capacity(BATCH_MESSAGES),
            batch_values: 0,
            spare: None,
            worker: None,
            failure: Arc::new(Mutex::new(None)),
            schemas: HashMap::new(),
            sent_versions: Vec::new(),
        })
    }

    fn writer(&mut self) -> Result<&mut McapWriter, RecordingError> {
        self.setup.as_mut().ok_or_else(|| {
            RecordingError::Mcap("channels and attachments must be added before writing".into())
        })
    }

    /// Adds a channel of `kind` on `topic` (before the first message), with extra channel
    /// metadata.
    pub fn add_channel(
        &mut self,
        topic: &str,
        kind: MessageType,
        extra: &[(&str, String)],
    ) -> Result<ChannelId, RecordingError> {
        let path = self.path.clone();
        let schema_id = match self.schemas.get(&kind) {
            Some(&id) => id,
            None => {
                let id = self
                    .writer()?
                    .add_schema(
                        kind.name(),
                        schema::SCHEMA_ENCODING,
                        kind.definition().as_bytes(),
                    )
                    .map_err(|e| mcap_error(&path, error_chain(&e)))?;
                self.schemas.insert(kind, id);
                id
            }
        };
        let mut metadata = BTreeMap::new();
        metadata.insert(
            "description".to_string(),
            schema::channel_description(topic).to_string(),
        );
        for (k, v) in extra {
            metadata.insert(k.to_string(), v.clone());
        }
        let id = self
            .writer()?
            .add_channel(schema_id, topic, schema::MESSAGE_ENCODING, &metadata)
            .map_err(|e| mcap_error(&path, error_chain(&e)))?;
        self.sent_versions.push(None);
        Ok(ChannelId {
            mcap: id,
            local: self.sent_versions.len() - 1,
        })
    }

    /// Writes a metadata record (any time).
    pub fn metadata(
        &mut self,
        name: &str,
        entries: BTreeMap<String, String>,
    ) -> Result<(), RecordingError> {
        let record = Metadata {
            name: name.to_string(),
            metadata: entries,
        };
        if let (Some(w), true) = (self.setup.as_mut(), self.batch.is_empty()) {
            let path = self.path.clone();
            return w
                .write_metadata(&record)
                .map_err(|e| mcap_error(&path, error_chain(&e)));
        }
        self.send(Command::Metadata(record), 0)
    }

    /// Attaches a file (before the first message).
    pub fn attach(
        &mut self,
        name: &str,
        media_type: &str,
        data: &[u8],
    ) -> Result<(), RecordingError> {
        let path = self.path.clone();
        let attachment = mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: name.to_string(),
            media_type: media_type.to_string(),
            data: std::borrow::Cow::Borrowed(data),
        };
        self.writer()?
            .attach(&attachment)
            .map_err(|e| mcap_error(&path, error_chain(&e)))
    }

    fn start(&mut self) -> Result<(), RecordingError> {
        let Some(writer) = self.setup.take() else {
            return Ok(());
        };
        let (sender, receiver) = sync_channel::<Vec<Command>>(QUEUE_LENGTH);
        let (spare_sender, spare_receiver) = sync_channel::<Vec<f64>>(SPARE_BUFFERS);
        let failure = self.failure.clone();
        let mut worker = Worker {
            writer,
            encoders: Vec::new(),
            names: Vec::new(),
            buffer: Vec::new(),
            spare: spare_sender,
            written: 0,
        };
        let handle = std::thread::Builder::new()
            .name("whipsim-mcap".into())
            .spawn(move || {
                let mut first_error: Option<String> = None;
                for command in receiver.into_iter().flatten() {
                    if first_error.is_some() {
                        continue; // drain so the recorder never blocks
                    }
                    if let Err(e) = worker.handle(command) {
                        let text = error_chain(&e);
                        *failure.lock().unwrap_or_else(|p| p.into_inner()) = Some(text.clone());
                        first_error = Some(text);
                    }
                }
                // the queue closed: finish the file
                let finished = worker
                    .writer
                    .finish()
                    .map(|_| ())
                    .map_err(|e| error_chain(&e));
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

    fn send(&mut self, command: Command, values: usize) -> Result<(), RecordingError> {
        self.batch_values += values;
        self.batch.push(command);
        if self.batch.len() >= BATCH_MESSAGES || self.batch_values >= BATCH_VALUES {
            self.send_batch()?;
        }
        Ok(())
    }

    fn send_batch(&mut self) -> Result<(), RecordingError> {
        if self.batch.is_empty() {
            return Ok(());
        }
        if self.sender.is_none() {
            self.start()?;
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
        let batch = std::mem::replace(&mut self.batch, Vec::with_capacity(BATCH_MESSAGES));
        self.batch_values = 0;
        sender.send(batch).map_err(|_| {
            RecordingError::Mcap(format!(
                "{}: the writer thread stopped",
                self.path.display()
            ))
        })
    }

    fn values_buffer(&mut self, len: usize) -> Vec<f64> {
        let mut v = self
            .spare
            .as_ref()
            .and_then(|r| r.try_recv().ok())
            .unwrap_or_default();
        v.clear();
        v.reserve(len);
        v
    }

    fn header(channel: ChannelId, sequence: u64, time_s: f64) -> Header {
        Header {
            channel,
            sequence: sequence.min(u32::MAX as u64) as u32,
            log_time: time_to_nanos(time_s),
        }
    }

    /// Writes an encoded message.
    pub fn write(
        &mut self,
        channel: ChannelId,
        sequence: u64,
        time_s: f64,
        data: Vec<u8>,
    ) -> Result<(), RecordingError> {
        let len = data.len() / 8;
        self.send(
            Command::Encoded(Self::header(channel, sequence, time_s), data),
            len,
        )
    }

    /// Writes a `std_msgs/msg/Float64MultiArray` with layout `dim`.
    pub fn array(
        &mut self,
        channel: ChannelId,
        sequence: u64,
        time_s: f64,
        dim: &Arc<Vec<MultiArrayDimension>>,
        data: &[f64],
    ) -> Result<(), RecordingError> {
        let mut values = self.values_buffer(data.len());
        values.extend_from_slice(data);
        self.send(
            Command::Array(Self::header(channel, sequence, time_s), dim.clone(), values),
            data.len(),
        )
    }

    /// Writes a `JointState` (stamp = simulation time). `names_version` must change whenever
    /// `names` does.
    #[allow(clippy::too_many_arguments)]
    pub fn joint_state(
        &mut self,
        channel: ChannelId,
        sequence: u64,
        time_s: f64,
        names_version: u64,
        names: &[String],
        position: &[f64],
        velocity: &[f64],
        effort: &[f64],
    ) -> Result<(), RecordingError> {
        let names = if self.sent_versions[channel.local] != Some(names_version) {
            self.sent_versions[channel.local] = Some(names_version);
            Some(Arc::new(names.to_vec()))
        } else {
            None
        };
        let total = position.len() + velocity.len() + effort.len();
        let mut values = self.values_buffer(total);
        values.extend_from_slice(position);
        values.extend_from_slice(velocity);
        values.extend_from_slice(effort);
        self.send(
            Command::Joint {
                header: Self::header(channel, sequence, time_s),
                names,
                names_version,
                values,
                lengths: [position.len(), velocity.len(), effort.len()],
            },
            total,
        )
    }

    /// Finishes the file: summary, indexes, statistics, footer.
    pub fn finish(&mut self) -> Result<McapStatistics, RecordingError> {
        let sent = self.send_batch();
        if self.sender.is_none() && self.worker.is_none() {
            if let Some(mut w) = self.setup.take() {
                // nothing was written: finish from here
                w.finish()
                    .map_err(|e| mcap_error(&self.path, error_chain(&e)))?;
            }
        }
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
        Ok(McapStatistics {
            path: self.path.clone(),
            messages: written,
            bytes,
        })
    }
}

impl Drop for McapSink {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}
