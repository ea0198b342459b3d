//! Reading an MCAP recording from its file in bounded memory: `whipsim replay`, `export` and
//! `compare` hold at most a chunk of the file (4 MiB of messages at the writer's settings) and
//! what they build from it, never the whole file (a 10⁶-step `full` recording is several GB).
//!
//! Two passes over the file. The *head* — the metadata records and the channels, which the
//! channel plan is rebuilt from — comes from the summary section at the file's end when it
//! is there and lists every channel (every file a run closed, and every file `whipsim recover`
//! rewrote), else from a streaming scan of every record (a file cut off by a crash). The
//! messages are then streamed in file order by the `mcap` crate's reader.
//!
//! The same functions read a file already in memory ([`RecordingHead::from_bytes`]), which
//! the tests use.

use super::RecordingError;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mcap::records::Record;
use mcap::sans_io::{LinearReadEvent, LinearReader, SummaryReadEvent, SummaryReader};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, IsTerminal, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// The read buffer of the message stream, bytes.
const READ_BUFFER_BYTES: usize = 1 << 20;

/// One channel record of a recording.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelRecord {
    /// The channel id of the file.
    pub id: u16,
    /// The topic (`/state/displacement`).
    pub topic: String,
    /// The channel's metadata (the plan's channel as JSON under `whipsim.channel`).
    pub metadata: BTreeMap<String, String>,
}

/// What a recording says before its messages: its metadata records by name and its channels
/// in the order the file declared them (ascending id: the writer numbers channels as it
/// declares them).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordingHead {
    /// Every metadata record, by name (`whipsim`, `run_end`).
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// Every channel, by ascending id.
    pub channels: Vec<ChannelRecord>,
}

/// What a file still open in its writer is told (see [`super::write_lock`]).
const STILL_WRITTEN: &str = "a running process is still writing this file (the run is not \
     over; its summary section is written when it closes): export, replay and compare read a \
     closed file. Let the run end, or stop it with Ctrl-C, which closes its files";

/// What a reader error says, with the file; a file that ends inside a record (a run killed or
/// stopped by a full disk before it closed its files) gets the way out.
fn mcap_error(path: &Path, e: impl std::fmt::Display) -> RecordingError {
    let text = e.to_string();
    let hint = if super::write_lock::is_being_written(path) {
        format!(" ({STILL_WRITTEN})")
    } else if text.contains("ended in the middle of a record") {
        " (the file is cut off: a run that was killed or ran out of disk before closing it; \
         `whipsim recover` on its folder rewrites it readable up to its last whole chunk)"
            .to_string()
    } else {
        String::new()
    };
    RecordingError::Unreadable(format!("{}: {text}{hint}", path.display()))
}

/// Refuses a file that does not start with the MCAP magic, or is shorter than it (an empty
/// file, a text file named `.mcap`): said plainly, not as the reader's seek error
/// (`Invalid argument (os error 22)` for a 6-byte file) or its bad magic number.
fn require_mcap_magic(path: &Path) -> Result<(), RecordingError> {
    let mut head = Vec::with_capacity(mcap::MAGIC.len());
    File::open(path)
        .and_then(|f| f.take(mcap::MAGIC.len() as u64).read_to_end(&mut head))
        .map_err(|e| io_error(path, e))?;
    if head[..] == mcap::MAGIC[..] {
        return Ok(());
    }
    let why = if head.starts_with(b"RRF2") {
        "it is a Rerun recording (.rrd): open it with `rerun <file>`; replay, export and \
         compare read the run's archive, the run.mcap beside it"
            .to_string()
    } else if head.is_empty() {
        "the file is empty".to_string()
    } else if mcap::MAGIC.starts_with(&head) {
        format!("the file ends after {} bytes", head.len())
    } else {
        "it does not start with the MCAP magic".to_string()
    };
    let hint = if super::write_lock::is_being_written(path) {
        format!(" ({STILL_WRITTEN})")
    } else {
        String::new()
    };
    Err(RecordingError::Unreadable(format!(
        "{}: not an MCAP file: {why}{hint}",
        path.display()
    )))
}

fn io_error(path: &Path, source: std::io::Error) -> RecordingError {
    RecordingError::Io {
        path: path.to_path_buf(),
        source,
    }
}

impl RecordingHead {
    fn take(&mut self, record: Record<'_>) {
        match record {
            Record::Metadata(m) => {
                self.metadata.insert(m.name, m.metadata);
            }
            Record::Channel(c) if !self.channels.iter().any(|k| k.id == c.id) => {
                self.channels.push(ChannelRecord {
                    id: c.id,
                    topic: c.topic,
                    metadata: c.metadata,
                });
            }
            _ => {}
        }
    }

    fn sorted(mut self) -> Self {
        self.channels.sort_by_key(|c| c.id);
        self
    }

    /// The head of a recording in memory, by a linear scan of every record (a file without a
    /// summary section is read too).
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, RecordingError> {
        let path = Path::new("<memory>");
        let mut head = Self::default();
        for record in mcap::read::LinearReader::new(bytes).map_err(|e| mcap_error(path, e))? {
            head.take(record.map_err(|e| mcap_error(path, e))?);
        }
        Ok(head.sorted())
    }

    /// The head of the recording `path`: from its summary section when that lists every
    /// channel and metadata record, else by streaming every record of the file.
    pub fn from_file(path: &Path) -> Result<Self, RecordingError> {
        require_mcap_magic(path)?;
        match Self::from_summary(path)? {
            Some(head) => Ok(head),
            // no summary yet: the writer may still be at work (a file is read once closed)
            None if super::write_lock::is_being_written(path) => Err(RecordingError::Unreadable(
                format!("{}: {STILL_WRITTEN}", path.display()),
            )),
            None => Self::from_scan(path),
        }
    }

    /// The head from the summary section, or `None` when the file has none (or one without
    /// channels, or one that does not read: the scan then decides).
    pub fn from_summary(path: &Path) -> Result<Option<Self>, RecordingError> {
        let Some(summary) = read_summary(path)? else {
            return Ok(None);
        };
        if summary.channels.is_empty() {
            return Ok(None);
        }
        let mut file = File::open(path).map_err(|e| io_error(path, e))?;
        let file_bytes = file.metadata().map_err(|e| io_error(path, e))?.len();
        let mut head = Self::default();
        for channel in summary.channels.values() {
            head.channels.push(ChannelRecord {
                id: channel.id,
                topic: channel.topic.clone(),
                metadata: channel.metadata.clone(),
            });
        }
        for index in &summary.metadata_indexes {
            // an index pointing past the end (a damaged summary) sends the reading to the scan
            if index.offset.saturating_add(index.length) > file_bytes {
                return Ok(None);
            }
            let length = usize::try_from(index.length).map_err(|e| mcap_error(path, e))?;
            let mut record = vec![0u8; length];
            file.seek(SeekFrom::Start(index.offset))
                .and_then(|_| file.read_exact(&mut record))
                .map_err(|e| io_error(path, e))?;
            // a record: opcode (1 byte), body length (8 bytes), body
            if record.len() < 9 {
                return Ok(None);
            }
            let Ok(parsed) = mcap::parse_record(record[0], &record[9..]) else {
                return Ok(None);
            };
            head.take(parsed);
        }
        Ok(Some(head.sorted()))
    }

    /// The head by streaming every record of the file (chunks decompressed one at a time).
    pub fn from_scan(path: &Path) -> Result<Self, RecordingError> {
        let mut file = BufReader::with_capacity(
            READ_BUFFER_BYTES,
            File::open(path).map_err(|e| io_error(path, e))?,
        );
        let mut reader = LinearReader::new();
        let mut head = Self::default();
        while let Some(event) = reader.next_event() {
            match event.map_err(|e| mcap_error(path, e))? {
                LinearReadEvent::ReadRequest(need) => {
                    let n = file
                        .read(reader.insert(need))
                        .map_err(|e| io_error(path, e))?;
                    reader.notify_read(n);
                }
                LinearReadEvent::Record { opcode, data } => {
                    head.take(mcap::parse_record(opcode, data).map_err(|e| mcap_error(path, e))?);
                }
            }
        }
        Ok(head.sorted())
    }
}

/// The summary section of the MCAP file `path` (read from its end: the footer, then the
/// summary's records), or `None` when the file has none or it does not read (a file cut off
/// by a crash). Only the I/O error of opening or reading the file is an error.
pub fn read_summary(path: &Path) -> Result<Option<mcap::Summary>, RecordingError> {
    let mut file = File::open(path).map_err(|e| io_error(path, e))?;
    let mut reader = SummaryReader::new();
    while let Some(event) = reader.next_event() {
        let Ok(event) = event else {
            return Ok(None);
        };
        match event {
            SummaryReadEvent::ReadRequest(need) => {
                let n = file
                    .read(reader.insert(need))
                    .map_err(|e| io_error(path, e))?;
                reader.notify_read(n);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let at = file.seek(to).map_err(|e| io_error(path, e))?;
                reader.notify_seeked(at);
            }
        }
    }
    Ok(reader.finish())
}

/// A file read through a progress bar: its bytes, on stderr when that is a terminal (a
/// 10⁶-step archive takes tens of seconds to replay), never drawn otherwise.
struct CountedFile {
    file: File,
    bar: ProgressBar,
}

impl Read for CountedFile {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.file.read(buf)?;
        self.bar.inc(n as u64);
        Ok(n)
    }
}

fn progress_bar(file: &File, label: Option<&str>) -> ProgressBar {
    let target = match label {
        Some(_) if std::io::stderr().is_terminal() => ProgressDrawTarget::stderr_with_hz(10),
        _ => ProgressDrawTarget::hidden(),
    };
    let length = file.metadata().map(|m| m.len()).unwrap_or(0);
    let bar = ProgressBar::with_draw_target(Some(length), target);
    if let Ok(style) = ProgressStyle::with_template(
        "{msg} {bar:30} {binary_bytes}/{binary_total_bytes}  {binary_bytes_per_sec}  eta {eta}",
    ) {
        bar.set_style(style);
    }
    bar.set_message(label.unwrap_or("").to_string());
    bar
}

/// The messages of a recording, in file order, read from the file a buffer at a time.
pub struct MessageFile {
    path: PathBuf,
    bar: ProgressBar,
    reader: mcap::io::MessageReader<BufReader<CountedFile>>,
}

impl MessageFile {
    /// Opens `path` for streaming its messages (no progress shown).
    pub fn open(path: &Path) -> Result<Self, RecordingError> {
        Self::open_showing(path, None)
    }

    /// Opens `path` for streaming its messages; with `label`, the bytes read are shown on
    /// stderr as a bar named so, when stderr is a terminal.
    pub fn open_showing(path: &Path, label: Option<&str>) -> Result<Self, RecordingError> {
        let file = File::open(path).map_err(|e| io_error(path, e))?;
        let bar = progress_bar(&file, label);
        let counted = CountedFile {
            file,
            bar: bar.clone(),
        };
        Ok(Self {
            path: path.to_path_buf(),
            bar,
            reader: mcap::io::MessageReader::new(BufReader::with_capacity(
                READ_BUFFER_BYTES,
                counted,
            )),
        })
    }
}

impl Drop for MessageFile {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}

impl Iterator for MessageFile {
    type Item = Result<mcap::Message<'static>, RecordingError>;

    fn next(&mut self) -> Option<Self::Item> {
        self.reader
            .next()
            .map(|m| m.map_err(|e| mcap_error(&self.path, e)))
    }
}

/// The messages of a recording in memory, as owned messages (the form [`MessageFile`] gives).
pub fn messages_of_bytes(
    bytes: &[u8],
) -> Result<impl Iterator<Item = Result<mcap::Message<'static>, RecordingError>> + '_, RecordingError>
{
    let path = Path::new("<memory>");
    let stream = mcap::MessageStream::new(bytes).map_err(|e| mcap_error(path, e))?;
    Ok(stream.map(move |m| {
        m.map(|m| mcap::Message {
            channel: m.channel,
            sequence: m.sequence,
            log_time: m.log_time,
            publish_time: m.publish_time,
            data: std::borrow::Cow::Owned(m.data.into_owned()),
        })
        .map_err(|e| mcap_error(path, e))
    }))
}
