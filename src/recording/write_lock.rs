//! The mark that a recording file is being written: the writer holds an advisory lock
//! (`flock`, exclusive) on its `.mcap` and `.rrd` from creation until the file is closed. The
//! kernel drops the lock when the process ends, however it ends (a `kill -9` included), so a
//! file whose lock is free and whose end is missing was left by a writer that is gone, and a
//! file whose lock is held is still being written: `whipsim recover` leaves it alone (a repair
//! then would rename the file under the running writer, which would go on writing into the
//! renamed original while the "repaired" copy stopped where the run was), and `export`,
//! `replay` and `compare` say that the run is still going rather than that it was cut off.
//!
//! Advisory locks bind only programs that ask for them; a file system without `flock` (some
//! network mounts) makes both calls no-ops: writing goes on unmarked, and a file is never
//! reported as being written.

use std::fs::File;
use std::path::Path;

/// Marks `file` (just created for writing) as being written, for as long as it stays open.
/// Best effort: a file system that refuses the lock leaves the file unmarked.
pub(crate) fn mark_being_written(file: &File) {
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        // SAFETY: flock takes a file descriptor this `File` owns and keeps open; it has no
        // memory-safety preconditions. The result is deliberately ignored (best effort).
        let _ = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
    }
    #[cfg(not(unix))]
    let _ = file;
}

/// Takes the mark on the existing file at `path` for the caller (`whipsim recover`, while it
/// repairs the file): `Some(handle)`, held until the handle is dropped, or `None` when another
/// process holds it (the run's writer, or a second `recover` of the same file). A file that
/// cannot be opened, or a file system without `flock`, gives an unlocked handle or `None` for
/// a missing file the caller then reports as it would have.
pub(crate) fn hold(path: &Path) -> Option<File> {
    let file = File::open(path).ok()?;
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        // SAFETY: as above; the lock goes with `file`.
        let result = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        if result != 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::WouldBlock {
            return None;
        }
    }
    Some(file)
}

/// Whether a running process holds the mark of [`mark_being_written`] on the file at `path`
/// (false when the file cannot be opened, or the file system has no `flock`).
pub fn is_being_written(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        let Ok(file) = File::open(path) else {
            return false;
        };
        // SAFETY: as above; the shared lock, if taken, goes with `file` at the end of scope.
        let result = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_SH | libc::LOCK_NB) };
        result != 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::WouldBlock
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_is_being_written_while_its_writer_keeps_it_open_and_not_after() {
        let dir = std::env::temp_dir().join(format!("whipsim-write-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("run.mcap");
        let file = File::create(&path).unwrap();
        assert!(!is_being_written(&path), "not marked yet");
        mark_being_written(&file);
        assert!(is_being_written(&path));
        assert!(
            is_being_written(&path),
            "the check itself leaves the mark alone"
        );
        assert!(hold(&path).is_none(), "a second holder is refused");
        drop(file);
        assert!(!is_being_written(&path), "closed: the mark is gone");
        let held = hold(&path).expect("free again");
        assert!(is_being_written(&path) && hold(&path).is_none());
        drop(held);
        assert!(!is_being_written(&dir.join("missing.mcap")));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
