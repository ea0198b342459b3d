//! The recovery of a `.rrd` file: every readable Rerun message re-encoded into a new file
//! that ends with its footer.

use super::*;
use rerun::external::re_log_encoding::{CrateVersion, DecoderApp, Encoder, EncodingOptions};
use std::io::{BufReader, BufWriter};

/// Whether the `.rrd` file `path` is complete (every message readable, and the footer there),
/// read without writing anything, and how many messages it holds.
fn read_whole(path: &Path) -> Result<(u64, bool), RecordingError> {
    let source = File::open(path).map_err(|e| io_error(path, e))?;
    let mut decoder = DecoderApp::decode_lazy(BufReader::with_capacity(1 << 20, source));
    let mut messages = 0u64;
    for message in decoder.by_ref() {
        if message.is_err() {
            return Ok((messages, false));
        }
        messages += 1;
    }
    Ok((
        messages,
        decoder.rrd_manifests().is_ok_and(|m| !m.is_empty()),
    ))
}

/// Recovers one `.rrd` file (see the [module documentation](super)). A complete file is only
/// read: it used to be re-encoded into a temporary copy and the copy thrown away, which wrote
/// the whole file again and failed in a folder the user cannot write to.
pub fn recover_rrd(path: &Path) -> Result<RecoveredFile, RecordingError> {
    let bytes_before = file_size(path);
    let (messages, complete) = read_whole(path)?;
    if complete {
        return Ok(RecoveredFile::already_complete(
            path,
            messages,
            bytes_before,
        ));
    }
    // cut short: every readable message re-encoded into a new file that ends with a footer (the
    // file cannot change meanwhile: its writer's lock is taken before this)
    let source = File::open(path).map_err(|e| io_error(path, e))?;
    let temporary = temporary_beside(path);
    let result = (|| {
        let target = File::create(&temporary).map_err(|e| io_error(&temporary, e))?;
        let mut encoder = Encoder::new_eager(
            CrateVersion::LOCAL,
            EncodingOptions::PROTOBUF_COMPRESSED,
            BufWriter::with_capacity(1 << 20, target),
        )
        .map_err(|e| RecordingError::Rerun(format!("{}: {e}", temporary.display())))?;
        let mut decoder = DecoderApp::decode_lazy(BufReader::with_capacity(1 << 20, source));
        let mut messages = 0u64;
        let mut stopped = "the end of the file".to_string();
        for message in decoder.by_ref() {
            match message {
                Ok(message) => {
                    encoder.append(&message).map_err(|e| {
                        RecordingError::Rerun(format!("{}: {e}", temporary.display()))
                    })?;
                    messages += 1;
                }
                Err(e) => {
                    stopped = format!("an unreadable message: {e}");
                    break;
                }
            }
        }
        encoder
            .finish()
            .map_err(|e| RecordingError::Rerun(format!("{}: {e}", temporary.display())))?;
        let inner = encoder
            .into_inner()
            .map_err(|e| RecordingError::Rerun(format!("{}: {e}", temporary.display())))?;
        let file = inner
            .into_inner()
            .map_err(|e| io_error(&temporary, e.into_error()))?;
        file.sync_all().map_err(|e| io_error(&temporary, e))?;
        Ok::<_, RecordingError>((messages, stopped))
    })();
    let (messages, stopped) = match result {
        Ok(r) => r,
        Err(e) => {
            let _ = std::fs::remove_file(&temporary);
            return Err(e);
        }
    };
    if messages == 0 {
        let _ = std::fs::remove_file(&temporary);
        return Err(RecordingError::Rerun(format!(
            "{}: no readable Rerun message ({stopped})",
            path.display()
        )));
    }
    let damaged = swap_in(path, &temporary)?;
    Ok(RecoveredFile::without_steps(
        path,
        RecoveryAction::Repaired { damaged, stopped },
        messages,
        bytes_before,
        file_size(path),
    ))
}
