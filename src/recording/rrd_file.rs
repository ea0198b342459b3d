//! The `.rrd` file sink of a recording stream: Rerun's own encoder (the same stream header,
//! LZ4-compressed Arrow chunks and footer as the SDK's `FileSink`), but it keeps the first write
//! error — the file and the OS error — where the recorder reads it at every block, so a full
//! disk stops the run at once instead of being seen only when the file closes (the SDK's
//! `FileSink` logs the error on its own thread and drops every later message).
//!
//! Messages are encoded on the stream's forwarding thread (never on the solver's), and a
//! write blocks that thread: back-pressure instead of an unbounded queue.

use super::RecordingError;
use rerun::external::re_log_encoding::{CrateVersion, EncodeError, Encoder, EncodingOptions};
use rerun::external::re_log_types::LogMsg;
use rerun::sink::{LogSink, SinkFlushError};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::Duration;

/// Write buffer in front of the file, bytes (a write error is seen when it is written out).
const WRITE_BUFFER_BYTES: usize = 256 << 10;

struct State {
    /// `None` once finished.
    encoder: Option<Encoder<BufWriter<File>>>,
    /// The first error, `<file>: <what failed>: <OS error>`.
    failure: Option<String>,
    messages: u64,
}

/// What the recorder keeps of the file sink: its error state, and the close that writes the
/// footer.
#[derive(Clone)]
pub struct RrdFileHandle {
    path: PathBuf,
    state: Arc<Mutex<State>>,
}

/// The [`LogSink`] given to the recording stream.
pub struct RrdFileSink {
    handle: RrdFileHandle,
}

fn describe(e: &EncodeError) -> String {
    // the encoder's write error holds the OS error as its source
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        let s_text = s.to_string();
        if !text.contains(&s_text) {
            text.push_str(": ");
            text.push_str(&s_text);
        }
        source = s.source();
    }
    text
}

impl RrdFileHandle {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The first write error, naming the file and the OS error.
    pub fn check(&self) -> Result<(), RecordingError> {
        match &self.lock().failure {
            Some(text) => Err(RecordingError::Rerun(text.clone())),
            None => Ok(()),
        }
    }

    /// Messages written so far.
    pub fn messages(&self) -> u64 {
        self.lock().messages
    }

    /// Writes the footer and flushes the file (later messages are dropped). Idempotent; the
    /// first error of the file's life is returned.
    pub fn finish(&self) -> Result<(), RecordingError> {
        let mut guard = self.lock();
        let state = &mut *guard;
        if let Some(mut encoder) = state.encoder.take() {
            if state.failure.is_none() {
                let closed = encoder
                    .finish()
                    .and_then(|()| encoder.flush_blocking())
                    .map_err(|e| format!("{}: {}", self.path.display(), describe(&e)));
                if let Err(text) = closed {
                    state.failure = Some(text);
                }
            }
        }
        match &state.failure {
            Some(text) => Err(RecordingError::Rerun(text.clone())),
            None => Ok(()),
        }
    }
}

impl RrdFileSink {
    /// Creates (truncates) the file and writes the stream header.
    pub fn create(path: &Path) -> Result<(Self, RrdFileHandle), RecordingError> {
        let io = |source| RecordingError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = File::create(path).map_err(io)?;
        super::write_lock::mark_being_written(&file);
        let encoder = Encoder::new_eager(
            CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            BufWriter::with_capacity(WRITE_BUFFER_BYTES, file),
        )
        .map_err(|e| RecordingError::Rerun(format!("{}: {}", path.display(), describe(&e))))?;
        let handle = RrdFileHandle {
            path: path.to_path_buf(),
            state: Arc::new(Mutex::new(State {
                encoder: Some(encoder),
                failure: None,
                messages: 0,
            })),
        };
        Ok((
            Self {
                handle: handle.clone(),
            },
            handle,
        ))
    }
}

impl LogSink for RrdFileSink {
    fn send(&self, msg: LogMsg) {
        let mut guard = self.handle.lock();
        let state = &mut *guard;
        if state.failure.is_some() {
            return;
        }
        let Some(encoder) = state.encoder.as_mut() else {
            return;
        };
        match encoder.append(&msg) {
            Ok(_) => state.messages += 1,
            Err(e) => {
                state.failure = Some(format!("{}: {}", self.handle.path.display(), describe(&e)))
            }
        }
    }

    fn flush_blocking(&self, _timeout: Duration) -> Result<(), SinkFlushError> {
        let mut guard = self.handle.lock();
        let state = &mut *guard;
        if let Some(encoder) = state.encoder.as_mut() {
            if state.failure.is_none() {
                if let Err(e) = encoder.flush_blocking() {
                    state.failure =
                        Some(format!("{}: {}", self.handle.path.display(), describe(&e)));
                }
            }
        }
        match &state.failure {
            Some(text) => Err(SinkFlushError::failed(text.clone())),
            None => Ok(()),
        }
    }

    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

impl Drop for RrdFileSink {
    fn drop(&mut self) {
        // the stream is gone: whatever reached the sink gets its footer
        let _ = self.handle.finish();
    }
}
