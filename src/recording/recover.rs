//! Repairing recordings after a crash (`kill -9`, power loss, a full disk): `whipsim recover`.
//!
//! A writer that is killed leaves an MCAP file whose last chunk is incomplete and that has no
//! summary section or footer (the standard readers refuse it), and a `.rrd` without its stream
//! footer (`rerun rrd verify` refuses it). Recovery reads each file from the start as far as it
//! is whole and writes it again, closed properly:
//!
//! - MCAP: every record up to the last complete chunk (chunk CRCs checked before any of its
//!   messages is taken), schemas and channels with their ids, attachments and metadata; then a
//!   final `/run/end` record and `run_end` metadata saying the run was recovered, and the
//!   summary, indexes and footer. The reading is schema-agnostic (messages are copied as bytes).
//! - `.rrd`: every message the decoder reads, encoded again with the stream footer.
//!
//! The damaged original is kept beside the repaired file as `<name>.damaged`; a file that is
//! already complete is left alone. A case folder without `summary.json` gets one that says the
//! run was recovered.

use super::cdr;
use super::mcap_read::{read_summary, MessageFile};
use super::schema;
use super::RecordingError;
use mcap::records::{MessageHeader, Metadata, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

mod rrd;
mod step_tracker;

pub use rrd::recover_rrd;
use step_tracker::StepTracker;

/// What recovery did to one file.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RecoveryAction {
    /// The file was complete: left alone.
    AlreadyComplete,
    /// The file was rewritten from its readable part; the original is kept at `damaged`.
    Repaired {
        /// The damaged original, kept.
        damaged: PathBuf,
        /// Why the reading stopped (the first unreadable record, or the end of the file).
        stopped: String,
    },
    /// The file could not be recovered (not a recording at all, nothing readable in it, or
    /// the repaired copy could not be written): left as it was. Only in a folder's list: the
    /// other files are recovered all the same.
    Unrecoverable {
        /// Why, with the file and the OS error where there is one.
        reason: String,
    },
    /// Another process holds the file's lock (see [`super::write_lock`]): the run's writer,
    /// still at work, or a second `recover` of the same file. Left alone: a repair would rename
    /// it under the writer, which would go on writing into the renamed original while the
    /// repaired copy stopped short (or, under a second `recover`, rename its repair over the
    /// kept original).
    InUse,
}

/// One file recovery looked at.
#[derive(Debug, Clone, serde::Serialize)]
pub struct RecoveredFile {
    /// The file (repaired in place).
    pub path: PathBuf,
    /// What was done.
    pub action: RecoveryAction,
    /// Messages in the file now (MCAP messages, or Rerun log messages).
    pub messages: u64,
    /// Size before, bytes.
    pub bytes_before: u64,
    /// Size after, bytes.
    pub bytes_after: u64,
    /// MCAP only: the last step whose messages are all in the file (its `/energy`
    /// sequence), if any.
    pub last_step: Option<u64>,
    /// MCAP only: the simulated time of that step, s.
    pub last_time_s: Option<f64>,
    /// MCAP only: messages kept after that step, of a step the crash cut short (its first
    /// channels written, the rest lost with the open chunk); 0 when the file ends at a step's
    /// end. An export shows that step as a last row with empty cells.
    pub unfinished_step_messages: u64,
}

impl RecoveredFile {
    /// What was done to `path` when no step is known (an `.rrd`, a file left alone, a file
    /// that could not be recovered).
    fn without_steps(
        path: &Path,
        action: RecoveryAction,
        messages: u64,
        bytes_before: u64,
        bytes_after: u64,
    ) -> Self {
        Self {
            path: path.to_path_buf(),
            action,
            messages,
            bytes_before,
            bytes_after,
            last_step: None,
            last_time_s: None,
            unfinished_step_messages: 0,
        }
    }

    /// A complete file of `messages` messages and `bytes` bytes, left as it is.
    fn already_complete(path: &Path, messages: u64, bytes: u64) -> Self {
        Self::without_steps(
            path,
            RecoveryAction::AlreadyComplete,
            messages,
            bytes,
            bytes,
        )
    }
}

/// Longest record (or decompressed chunk) the salvage reads, bytes, unless the file is longer.
const RECORD_LENGTH_LIMIT: usize = 1 << 30;

fn io_error(path: &Path, source: std::io::Error) -> RecordingError {
    RecordingError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn mcap_error(path: &Path, e: impl std::fmt::Display) -> RecordingError {
    RecordingError::Mcap(format!("{}: {e}", path.display()))
}

/// A write error of the repaired copy, with the OS error the `mcap` crate keeps among its
/// error's sources ("I/O error from writing, or reading a compression stream" said nothing).
fn write_error(temporary: &Path, e: &mcap::McapError) -> RecordingError {
    mcap_error(temporary, super::mcap_sink::error_chain(e))
}

/// Why `e` stopped the recovery of a file, with what to do where the repaired copy, written
/// beside the file, could not be: a full disk (free about the file's size), or a folder this
/// user cannot write to (a colleague's run, a read-only archive: copy the run folder first).
fn unrecoverable_reason(e: &RecordingError) -> String {
    let reason = e.to_string();
    let kind = match e {
        RecordingError::Io { source, .. } => Some(source.kind()),
        _ => None,
    };
    if reason.contains("os error 28") || kind == Some(std::io::ErrorKind::StorageFull) {
        format!(
            "{reason} — the disk is full: recovery writes the repaired copy beside the file \
             before replacing it, so free about the file's size on that disk and run recover \
             again (the file was left as it was)"
        )
    } else if matches!(
        kind,
        Some(std::io::ErrorKind::PermissionDenied | std::io::ErrorKind::ReadOnlyFilesystem)
    ) {
        format!(
            "{reason} — recovery writes the repaired copy beside the file, and this folder \
             cannot be written to: copy the run's folder somewhere writable and recover the \
             copy (the file was left as it was)"
        )
    } else {
        reason
    }
}

/// Recovers `path`: a `.mcap` or `.rrd` file, or a folder (a run or a case folder, or a whole
/// study), in which every `.mcap` and `.rrd` file is recovered. Returns what was done, file by
/// file.
pub fn recover(path: &Path) -> Result<Vec<RecoveredFile>, RecordingError> {
    let meta = std::fs::metadata(path).map_err(|e| io_error(path, e))?;
    if meta.is_file() {
        return Ok(vec![recover_file(path)?]);
    }
    let mut files = Vec::new();
    collect_recordings(path, 0, &mut files)?;
    files.sort();
    if files.is_empty() {
        return Err(RecordingError::InvalidSetting(
            crate::error::InvalidField::new(
                "RUN_DIR",
                path.display().to_string(),
                "holds no .mcap or .rrd file",
            ),
        ));
    }
    // one file that cannot be recovered (a case killed before its first write, a stray file
    // that is not a recording, a full disk) does not keep the others from being recovered
    let done: Vec<RecoveredFile> = files
        .iter()
        .map(|file| {
            recover_file(file).unwrap_or_else(|e| {
                let action = RecoveryAction::Unrecoverable {
                    reason: unrecoverable_reason(&e),
                };
                let bytes = file_size(file);
                RecoveredFile::without_steps(file, action, 0, bytes, bytes)
            })
        })
        .collect();
    write_missing_summaries(&done)?;
    Ok(done)
}

fn recover_file(path: &Path) -> Result<RecoveredFile, RecordingError> {
    // held until the repair is swapped in: a running writer, or a second `recover` of the
    // same file, makes it `InUse`
    let held = super::write_lock::hold(path);
    if matches!(held, super::write_lock::Hold::InUse) {
        let bytes = file_size(path);
        return Ok(RecoveredFile::without_steps(
            path,
            RecoveryAction::InUse,
            0,
            bytes,
            bytes,
        ));
    }
    let _held = held;
    match path.extension().and_then(|e| e.to_str()) {
        Some("mcap") => recover_mcap(path),
        Some("rrd") => recover_rrd(path),
        _ => Err(RecordingError::InvalidSetting(
            crate::error::InvalidField::new(
                "RUN_DIR",
                path.display().to_string(),
                "not a .mcap or .rrd file",
            ),
        )),
    }
}

/// The folders of a study are at most `<study>/<run>/<case>` deep.
const MAX_DEPTH: usize = 4;

fn collect_recordings(
    dir: &Path,
    depth: usize,
    out: &mut Vec<PathBuf>,
) -> Result<(), RecordingError> {
    for entry in std::fs::read_dir(dir).map_err(|e| io_error(dir, e))? {
        let entry = entry.map_err(|e| io_error(dir, e))?;
        let path = entry.path();
        let kind = entry.file_type().map_err(|e| io_error(&path, e))?;
        if kind.is_dir() && depth < MAX_DEPTH {
            collect_recordings(&path, depth + 1, out)?;
        } else if kind.is_file()
            && matches!(
                path.extension().and_then(|e| e.to_str()),
                Some("mcap" | "rrd")
            )
        {
            out.push(path);
        }
    }
    Ok(())
}

/// `<dir>/.<name>.recovering-<pid>`: the repaired file while it is written.
fn temporary_beside(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.recovering-{}", std::process::id()))
}

/// Keeps the original as `<name>.damaged` and moves the repaired file into its place.
fn swap_in(path: &Path, repaired: &Path) -> Result<PathBuf, RecordingError> {
    let mut damaged = path.as_os_str().to_owned();
    damaged.push(".damaged");
    let damaged = PathBuf::from(damaged);
    std::fs::rename(path, &damaged).map_err(|e| io_error(path, e))?;
    std::fs::rename(repaired, path).map_err(|e| io_error(path, e))?;
    Ok(damaged)
}

fn file_size(path: &Path) -> u64 {
    std::fs::metadata(path).map(|m| m.len()).unwrap_or(0)
}

/// The file's message count when the standard reader opens the whole file (summary present,
/// every message readable), streamed; `None` when it does not.
fn complete_mcap_messages(path: &Path) -> Result<Option<u64>, RecordingError> {
    let Some(summary) = read_summary(path)? else {
        return Ok(None);
    };
    let mut messages = MessageFile::open(path)?;
    if messages.all(|m| m.is_ok()) {
        Ok(Some(summary.stats.map_or(0, |s| s.message_count)))
    } else {
        Ok(None)
    }
}

/// What the salvage of an MCAP file found.
struct McapSalvage {
    messages: u64,
    stopped: String,
    /// The last step complete in the file (its `/energy` sequence), see [`StepTracker`].
    last_step: Option<u64>,
    /// Its log time, ns.
    last_step_time_ns: Option<u64>,
    /// Messages kept after it (an unfinished step's).
    unfinished_step_messages: u64,
    /// The latest log time of any message kept, ns.
    last_time_ns: Option<u64>,
    run_end_channel: Option<u16>,
}

// The first eight bytes of every MCAP file (the `mcap` crate's).
use mcap::MAGIC as MCAP_MAGIC;

/// Bytes of the smallest complete MCAP file: magic (8), a header with empty profile and
/// library (1 + 8 + 4 + 4), a footer (1 + 8 + 8 + 8 + 4), magic (8).
const MIN_MCAP_BYTES: u64 = 8 + 17 + 29 + 8;

/// Whether the file starts as an MCAP file does: its first bytes (all of them, if fewer than
/// eight: an empty file is a writer killed before its first write) are the MCAP magic's.
fn starts_like_mcap(path: &Path) -> Result<bool, RecordingError> {
    use std::io::Read;
    let mut head = Vec::with_capacity(MCAP_MAGIC.len());
    File::open(path)
        .and_then(|f| f.take(MCAP_MAGIC.len() as u64).read_to_end(&mut head))
        .map_err(|e| io_error(path, e))?;
    Ok(head[..] == MCAP_MAGIC[..head.len()])
}

/// Recovers one MCAP file (see the [module documentation](self)). A file that does not start
/// as an MCAP file does (a stray file named `.mcap`, a `.rrd` renamed) is refused and left
/// alone; an empty one (a writer killed before its first write) becomes an MCAP file without
/// messages whose `/run/end` says so.
pub fn recover_mcap(path: &Path) -> Result<RecoveredFile, RecordingError> {
    let bytes_before = std::fs::metadata(path)
        .map_err(|e| io_error(path, e))?
        .len();
    if !starts_like_mcap(path)? {
        return Err(mcap_error(
            path,
            "not an MCAP file (it does not start with the MCAP magic): left as it is",
        ));
    }
    // the smallest whole MCAP file: magic, header, footer, magic (a shorter one, such as the
    // empty file of a writer killed before its first write, has no summary to look for)
    let complete = if bytes_before >= MIN_MCAP_BYTES {
        complete_mcap_messages(path)?
    } else {
        None
    };
    if let Some(messages) = complete {
        return Ok(RecoveredFile::already_complete(
            path,
            messages,
            bytes_before,
        ));
    }
    let temporary = temporary_beside(path);
    let result = salvage_mcap(path, bytes_before, &temporary);
    let salvage = match result {
        Ok(s) => s,
        Err(e) => {
            let _ = std::fs::remove_file(&temporary);
            return Err(e);
        }
    };
    let damaged = swap_in(path, &temporary)?;
    Ok(RecoveredFile {
        path: path.to_path_buf(),
        action: RecoveryAction::Repaired {
            damaged,
            stopped: salvage.stopped,
        },
        messages: salvage.messages,
        bytes_before,
        bytes_after: file_size(path),
        last_step: salvage.last_step,
        last_time_s: salvage.last_step_time_ns.map(|t| t as f64 * 1e-9),
        unfinished_step_messages: salvage.unfinished_step_messages,
    })
}

/// Reads the damaged file `path` (`source_bytes` long) a buffer at a time and writes what is
/// whole of it to `temporary`.
fn salvage_mcap(
    path: &Path,
    source_bytes: u64,
    temporary: &Path,
) -> Result<McapSalvage, RecordingError> {
    let mut source =
        BufReader::with_capacity(1 << 20, File::open(path).map_err(|e| io_error(path, e))?);
    let source_len = usize::try_from(source_bytes).unwrap_or(usize::MAX);
    let mut consumed = 0usize;
    let file = File::create(temporary).map_err(|e| io_error(temporary, e))?;
    let mut writer: Option<mcap::Writer<BufWriter<File>>> = None;
    let mut file = Some(file);
    let mut open = |profile: &str,
                    library: &str,
                    writer: &mut Option<mcap::Writer<BufWriter<File>>>|
     -> Result<(), RecordingError> {
        if writer.is_some() {
            return Ok(());
        }
        let Some(f) = file.take() else {
            return Ok(());
        };
        let w = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile(profile)
            .library(if library.is_empty() {
                format!("whipsim {} (recovered)", env!("CARGO_PKG_VERSION"))
            } else {
                format!(
                    "{library}; recovered by whipsim {}",
                    env!("CARGO_PKG_VERSION")
                )
            })
            .create(BufWriter::with_capacity(1 << 20, f))
            .map_err(|e| write_error(temporary, &e))?;
        *writer = Some(w);
        Ok(())
    };
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_skip_end_magic(true)
            // the limit also bounds a chunk's decompressed size, which can exceed the size of
            // a damaged file that holds one chunk (4 MiB chunks compress about 3x); a garbage
            // length (the u64::MAX a killed writer leaves) is refused either way
            .with_record_length_limit(source_len.max(RECORD_LENGTH_LIMIT))
            .with_validate_chunk_crcs(true)
            .with_prevalidate_chunk_crcs(true),
    );
    let mut salvage = McapSalvage {
        messages: 0,
        stopped: "the end of the file".into(),
        last_step: None,
        last_step_time_ns: None,
        unfinished_step_messages: 0,
        last_time_ns: None,
        run_end_channel: None,
    };
    let mut energy_channel: Option<u16> = None;
    let mut steps = StepTracker::default();
    let out = |e: mcap::McapError| write_error(temporary, &e);
    loop {
        let event = match reader.next_event() {
            None => break,
            Some(Err(e)) => {
                salvage.stopped = format!("an unreadable record: {e}");
                break;
            }
            Some(Ok(event)) => event,
        };
        match event {
            LinearReadEvent::ReadRequest(need) => {
                // never more room than the file has left (a garbage length asks for GBs)
                let want = need.min(source_len - consumed);
                let n = source
                    .read(reader.insert(want))
                    .map_err(|e| io_error(path, e))?;
                reader.notify_read(n);
                consumed += n;
            }
            LinearReadEvent::Record { data, opcode } => {
                let record = match mcap::parse_record(opcode, data) {
                    Ok(r) => r,
                    Err(e) => {
                        salvage.stopped = format!("an unreadable record: {e}");
                        break;
                    }
                };
                match record {
                    Record::Header(h) => open(&h.profile, &h.library, &mut writer)?,
                    Record::Schema { header, data } => {
                        open("", "", &mut writer)?;
                        if let Some(w) = writer.as_mut() {
                            w.add_schema_with_id(header.id, &header.name, &header.encoding, &data)
                                .map_err(out)?;
                        }
                    }
                    Record::Channel(c) => {
                        open("", "", &mut writer)?;
                        if let Some(w) = writer.as_mut() {
                            w.add_channel_with_id(
                                c.id,
                                c.schema_id,
                                &c.topic,
                                &c.message_encoding,
                                &c.metadata,
                            )
                            .map_err(out)?;
                        }
                        if c.topic == schema::RUN_END_TOPIC {
                            salvage.run_end_channel = Some(c.id);
                        }
                        if c.topic == schema::ENERGY_TOPIC {
                            energy_channel = Some(c.id);
                        }
                    }
                    Record::Message { header, data } => {
                        open("", "", &mut writer)?;
                        if let Some(w) = writer.as_mut() {
                            w.write_to_known_channel(&header, &data).map_err(out)?;
                        }
                        salvage.messages += 1;
                        salvage.last_time_ns = Some(
                            salvage
                                .last_time_ns
                                .map_or(header.log_time, |t| t.max(header.log_time)),
                        );
                        // the end record of a run killed while it closed its files is no
                        // step's
                        if Some(header.channel_id) != salvage.run_end_channel {
                            steps.message(
                                header.log_time,
                                header.channel_id,
                                header.sequence,
                                Some(header.channel_id) == energy_channel,
                            );
                        }
                    }
                    Record::Attachment { header, data, .. } => {
                        open("", "", &mut writer)?;
                        if let Some(w) = writer.as_mut() {
                            w.attach(&mcap::Attachment {
                                log_time: header.log_time,
                                create_time: header.create_time,
                                name: header.name.clone(),
                                media_type: header.media_type.clone(),
                                data,
                            })
                            .map_err(out)?;
                        }
                    }
                    Record::Metadata(m) => {
                        open("", "", &mut writer)?;
                        if let Some(w) = writer.as_mut() {
                            w.write_metadata(&m).map_err(out)?;
                        }
                    }
                    Record::DataEnd(_) => {
                        salvage.stopped = "the end of the data section".into();
                        break;
                    }
                    // indexes and summary records are rebuilt by the writer
                    _ => {}
                }
            }
        }
    }
    open("", "", &mut writer)?;
    let Some(mut writer) = writer else {
        return Err(mcap_error(path, "nothing readable"));
    };
    if source_len < MCAP_MAGIC.len() {
        salvage.stopped = if source_len == 0 {
            "the end of an empty file: the writer was stopped before it wrote anything".into()
        } else {
            "the end of the file, inside the MCAP magic".into()
        };
    }
    let (last, unfinished) = steps.finish();
    if let Some((time, step)) = last {
        salvage.last_step_time_ns = Some(time);
        salvage.last_step = step;
    }
    salvage.unfinished_step_messages = unfinished;
    write_recovery_end(&mut writer, &salvage, source_len, temporary)?;
    writer.finish().map_err(out)?;
    let mut inner = writer.into_inner();
    inner.flush().map_err(|e| io_error(temporary, e))?;
    inner
        .get_ref()
        .sync_all()
        .map_err(|e| io_error(temporary, e))?;
    Ok(salvage)
}

/// The record of how the run ended: a `/run/end` message (its channel declared if the file
/// has none yet) and `run_end` metadata, as the recorder writes them.
fn write_recovery_end<W: std::io::Write + std::io::Seek>(
    writer: &mut mcap::Writer<W>,
    salvage: &McapSalvage,
    source_bytes: usize,
    temporary: &Path,
) -> Result<(), RecordingError> {
    let steps = salvage.last_step.unwrap_or(0);
    let time_s = salvage.last_step_time_ns.unwrap_or(0) as f64 * 1e-9;
    let unfinished = match salvage.unfinished_step_messages {
        0 => String::new(),
        n => format!(", then {n} message(s) of the step after it, which the crash cut short"),
    };
    let description = format!(
        "recovered by `whipsim recover`: the writer stopped without closing the file (killed, \
         crashed or out of disk); {} messages up to the last complete chunk were kept: every \
         step up to step {steps}, t = {time_s:.6} s{unfinished}; the reading stopped at {}",
        salvage.messages, salvage.stopped
    );
    let out = |e: mcap::McapError| write_error(temporary, &e);
    // the recorder declares `/run/end` with its first (= last) message: a killed run has none
    let run_end_channel = match salvage.run_end_channel {
        Some(channel) => channel,
        None => {
            let schema_id = writer
                .add_schema(
                    schema::RUN_END_SCHEMA_NAME,
                    schema::SCHEMA_ENCODING,
                    schema::RUN_END_DEFINITION.as_bytes(),
                )
                .map_err(out)?;
            let mut metadata = BTreeMap::new();
            metadata.insert(
                "description".to_string(),
                schema::RUN_END_DESCRIPTION.to_string(),
            );
            writer
                .add_channel(
                    schema_id,
                    schema::RUN_END_TOPIC,
                    schema::MESSAGE_ENCODING,
                    &metadata,
                )
                .map_err(out)?
        }
    };
    {
        let channel = run_end_channel;
        let json = serde_json::json!({
            "status": "recovered",
            "description": description,
            "steps": steps,
            "time_s": time_s,
        })
        .to_string();
        let log_time = salvage.last_time_ns.unwrap_or(0);
        writer
            .write_to_known_channel(
                &MessageHeader {
                    channel_id: channel,
                    sequence: steps.min(u32::MAX as u64) as u32,
                    log_time,
                    publish_time: log_time,
                },
                &cdr::encode_string(&json),
            )
            .map_err(out)?;
    }
    let mut entries = BTreeMap::new();
    entries.insert("status".to_string(), "recovered".to_string());
    entries.insert("description".to_string(), description);
    entries.insert("steps".to_string(), steps.to_string());
    entries.insert("time_s".to_string(), format!("{time_s:e}"));
    entries.insert("source_bytes".to_string(), source_bytes.to_string());
    writer
        .write_metadata(&Metadata {
            name: schema::RUN_END_METADATA.to_string(),
            metadata: entries,
        })
        .map_err(out)
}

/// A case folder whose run was killed has no `summary.json`: write one saying so (the
/// recorder writes it when it closes the files).
fn write_missing_summaries(done: &[RecoveredFile]) -> Result<(), RecordingError> {
    let mut folders: BTreeMap<PathBuf, Vec<&RecoveredFile>> = BTreeMap::new();
    for f in done {
        if let Some(dir) = f.path.parent() {
            folders.entry(dir.to_path_buf()).or_default().push(f);
        }
    }
    for (dir, files) in folders {
        let summary = dir.join("summary.json");
        let repaired = files
            .iter()
            .any(|f| matches!(f.action, RecoveryAction::Repaired { .. }));
        if summary.exists() || !repaired {
            continue;
        }
        let mcap = files.iter().find(|f| f.last_step.is_some());
        let value = serde_json::json!({
            "end": {
                "status": "recovered",
                "description": "the run did not close its files (killed, crashed or out of disk); \
                                `whipsim recover` repaired them up to the last complete chunk",
                "steps": mcap.and_then(|f| f.last_step),
                "time_s": mcap.and_then(|f| f.last_time_s),
            },
            "recovery": files,
        });
        super::run_dir::write_json_atomically(&summary, &value)?;
    }
    Ok(())
}

#[cfg(test)]
mod reason_tests {
    use super::{unrecoverable_reason, RecordingError};
    use std::io::{Error, ErrorKind};

    fn io(kind: ErrorKind) -> RecordingError {
        RecordingError::Io {
            path: "run/.run.mcap.recovering-1".into(),
            source: Error::from(kind),
        }
    }

    #[test]
    fn a_write_beside_the_file_that_fails_says_what_to_do() {
        assert!(unrecoverable_reason(&io(ErrorKind::StorageFull)).contains("the disk is full"));
        for kind in [ErrorKind::PermissionDenied, ErrorKind::ReadOnlyFilesystem] {
            assert!(
                unrecoverable_reason(&io(kind))
                    .contains("copy the run's folder somewhere writable and recover the copy"),
                "{kind:?}"
            );
        }
        // anything else is told as it is
        let other = io(ErrorKind::InvalidData);
        assert_eq!(unrecoverable_reason(&other), other.to_string());
    }
}
