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
//! reported as being written. Both calls are non-blocking (`LOCK_NB`); on NFSv3, where the
//! client forwards `flock` to the server's lock daemon, an unreachable daemon could still
//! delay them (not seen here: this project's cluster test runs on a local disk).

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

/// What [`hold`] found.
#[derive(Debug)]
pub(crate) enum Hold {
    /// The mark is the caller's until this is dropped (or the file system has no `flock`:
    /// nothing is marked); the handle is kept only for its lock.
    Held {
        /// The open file the lock belongs to.
        _file: File,
    },
    /// Another process holds it: the run's writer, or a second `whipsim recover`.
    InUse,
    /// The file could not be opened (it is missing, or not readable): the caller goes on and
    /// reports what it finds.
    Unopened,
}

/// Takes the mark on the existing file at `path` for the caller (`whipsim recover`, while it
/// repairs the file).
pub(crate) fn hold(path: &Path) -> Hold {
    let Ok(file) = File::open(path) else {
        return Hold::Unopened;
    };
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        // SAFETY: as above; the lock goes with `file`.
        let result = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) };
        if result != 0 && std::io::Error::last_os_error().kind() == std::io::ErrorKind::WouldBlock {
            return Hold::InUse;
        }
    }
    Hold::Held { _file: file }
}

/// Whether a running process holds, on the file at `path`, the mark a writer takes on its
/// open file (module docs); false when the file cannot be opened, or the file system has no
/// `flock`.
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
        assert!(
            matches!(hold(&path), Hold::InUse),
            "a second holder is refused"
        );
        drop(file);
        assert!(!is_being_written(&path), "closed: the mark is gone");
        let held = hold(&path);
        assert!(matches!(held, Hold::Held { .. }), "free again");
        assert!(is_being_written(&path) && matches!(hold(&path), Hold::InUse));
        drop(held);
        assert!(matches!(hold(&dir.join("missing.mcap")), Hold::Unopened));
        assert!(!is_being_written(&dir.join("missing.mcap")));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
