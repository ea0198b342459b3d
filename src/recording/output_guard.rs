//! The output file of `whipsim replay`, `export` and `compare`, checked before anything is
//! written: those commands create (truncate) their output, so `--rrd run.mcap` or
//! `--out run.mcap` used to overwrite the very archive they read, or another run's archive.

use super::RecordingError;
use crate::error::InvalidField;
use std::io::Read;
use std::path::Path;

// The first eight bytes of every MCAP file (the `mcap` crate's).
use mcap::MAGIC as MCAP_MAGIC;

/// Whether `a` and `b` name the same existing file (also through a symbolic or hard link).
fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(a), std::fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
            (Ok(x), Ok(y)) => x == y,
            _ => false,
        }
    }
}

/// Whether `path` is an existing regular file that starts with the MCAP magic. Nothing else
/// is opened: reading a pipe or a terminal (`--out /dev/stdout`) waited for data that only
/// this process would write, and the command hung before it wrote anything.
fn is_mcap_archive(path: &Path) -> bool {
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        return false;
    }
    let Ok(mut file) = std::fs::File::open(path) else {
        return false;
    };
    let mut head = [0u8; 8];
    file.read_exact(&mut head).is_ok() && head[..] == *MCAP_MAGIC
}

/// Refuses `output` (given by the command-line option `option`) when it is one of `inputs`
/// or an existing MCAP archive, before the command opens it for writing. The error is bad
/// input (exit status 2) and names the option.
pub fn check_output_file(
    option: &str,
    output: &Path,
    inputs: &[&Path],
) -> Result<(), RecordingError> {
    let refuse = |reason: String| {
        RecordingError::InvalidSetting(InvalidField::new(
            option,
            output.display().to_string(),
            reason,
        ))
    };
    if let Some(input) = inputs.iter().find(|input| same_file(output, input)) {
        return Err(refuse(format!(
            "is the input {}: writing the output there would destroy the recording it reads; \
             choose another file",
            input.display()
        )));
    }
    if is_mcap_archive(output) {
        return Err(refuse(
            "is an existing MCAP archive: writing the output there would destroy it; choose \
             another file"
                .into(),
        ));
    }
    Ok(())
}

/// An output file written whole or not at all. A regular file (or none yet) is written as a
/// temporary file beside it, `.<name>.partial-<pid>`, and moved into place by
/// [`OutputFile::commit`]: a failed or interrupted command never leaves half a table or half
/// a `.rrd` under the name. A pipe, a FIFO or a device (`/dev/stdout`) is written in place:
/// renaming over it would replace it. Dropped without a commit, the temporary file is removed.
#[derive(Debug)]
pub struct OutputFile {
    target: std::path::PathBuf,
    temporary: Option<std::path::PathBuf>,
}

impl OutputFile {
    /// The output `target`, given by the command-line option `option`; a folder is refused
    /// (bad input, naming the option).
    pub fn new(option: &str, target: &Path) -> Result<Self, RecordingError> {
        // through a link to where it points (`/dev/stdout` → `/proc/self/fd/1` → the file
        // stdout was redirected to): renaming over the link would replace the link itself
        // (as root, `--rrd /dev/stdout > file` turned `/dev/stdout` into a regular file). A
        // link that resolves to no path (a pipe's `pipe:[…]`, a dangling link) is written
        // through in place
        let is_link = std::fs::symlink_metadata(target).is_ok_and(|m| m.file_type().is_symlink());
        let resolved;
        let target = if is_link {
            match std::fs::canonicalize(target) {
                Ok(path) => {
                    resolved = path;
                    resolved.as_path()
                }
                Err(_) => {
                    return Ok(Self {
                        target: target.to_path_buf(),
                        temporary: None,
                    })
                }
            }
        } else {
            target
        };
        let kind = std::fs::metadata(target).ok().map(|m| m.file_type());
        if kind.is_some_and(|k| k.is_dir()) {
            return Err(RecordingError::InvalidSetting(InvalidField::new(
                option,
                target.display().to_string(),
                "is a folder: give the file to write",
            )));
        }
        let temporary = kind.is_none_or(|k| k.is_file()).then(|| {
            let name = target
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            remove_stale_partials(target, &name);
            target.with_file_name(format!(".{name}.partial-{}", std::process::id()))
        });
        Ok(Self {
            target: target.to_path_buf(),
            temporary,
        })
    }

    /// Where the command writes.
    pub fn path(&self) -> &Path {
        self.temporary.as_deref().unwrap_or(&self.target)
    }

    /// Moves the written file into place (nothing to do for a pipe or a device).
    pub fn commit(mut self) -> Result<(), RecordingError> {
        match self.temporary.take() {
            Some(temporary) => std::fs::rename(&temporary, &self.target).map_err(|source| {
                let _ = std::fs::remove_file(&temporary);
                RecordingError::Io {
                    path: self.target.clone(),
                    source,
                }
            }),
            None => Ok(()),
        }
    }
}

/// Removes the temporary files `.<name>.partial-<pid>` beside `target` that a command killed
/// while it wrote (`kill -9`, power loss) left behind: those whose process is gone
/// ([`crate::process_liveness::holds`]). A partial file of a command still writing is left
/// alone, and so is anything the folder does not let this process read or remove.
fn remove_stale_partials(target: &Path, name: &str) {
    let folder = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let Ok(entries) = std::fs::read_dir(folder) else {
        return;
    };
    let prefix = format!(".{name}.partial-");
    let now = std::time::SystemTime::now();
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(pid) = file_name.to_str().and_then(|n| n.strip_prefix(&prefix)) else {
            continue;
        };
        if pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
            continue; // not one of ours
        }
        let written = entry.metadata().ok().and_then(|m| m.modified().ok());
        let regular = entry.file_type().is_ok_and(|t| t.is_file());
        if regular && !crate::process_liveness::holds(pid, written, now) {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

impl Drop for OutputFile {
    fn drop(&mut self) {
        if let Some(temporary) = &self.temporary {
            let _ = std::fs::remove_file(temporary);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{check_output_file, OutputFile};

    #[test]
    fn the_input_itself_a_link_to_it_and_another_archive_are_refused_and_a_new_file_is_not() {
        let dir = std::env::temp_dir().join(format!("whipsim-guard-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        let input = dir.join("run.mcap");
        std::fs::write(&input, b"\x89MCAP0\r\n...").expect("input");
        let other = dir.join("other.mcap");
        std::fs::write(&other, b"\x89MCAP0\r\n...").expect("other");
        let link = dir.join("link.rrd");
        std::fs::hard_link(&input, &link).expect("hard link");
        let text = dir.join("old.csv");
        std::fs::write(&text, "step\n").expect("csv");
        for refused in [&input, &link, &other] {
            let e = check_output_file("--rrd", refused, &[&input]).expect_err("refused");
            assert!(e.to_string().contains("`--rrd`"), "{e}");
        }
        check_output_file("--out", &text, &[&input]).expect("an old table may be replaced");
        check_output_file("--out", &dir.join("new.rrd"), &[&input]).expect("a new file");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn an_output_file_appears_whole_at_its_commit_and_a_pipe_or_device_is_written_in_place() {
        let dir = std::env::temp_dir().join(format!("whipsim-output-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let target = dir.join("out.rrd");
        std::fs::write(&target, b"old").unwrap();
        // written beside it; the old file stays until the commit
        let output = OutputFile::new("--rrd", &target).unwrap();
        assert_ne!(output.path(), target.as_path());
        assert_eq!(output.path().parent(), target.parent());
        std::fs::write(output.path(), b"new").unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"old");
        output.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        // dropped without a commit (a command that failed): nothing is left, the target as it was
        let output = OutputFile::new("--rrd", &target).unwrap();
        let partial = output.path().to_path_buf();
        std::fs::write(&partial, b"half").unwrap();
        drop(output);
        assert!(!partial.exists());
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "only the target"
        );
        // a partial file of a command killed while it wrote is removed by the next command to
        // write the target; one of a command still writing is not
        let killed = dir.join(".out.rrd.partial-999999999");
        std::fs::write(&killed, b"half of a killed run's table").unwrap();
        let live = dir.join(format!(".out.rrd.partial-{}", std::process::id()));
        let unrelated = dir.join(".out.rrd.partial-notes");
        std::fs::write(&unrelated, b"not ours").unwrap();
        let output = OutputFile::new("--rrd", &target).unwrap();
        assert!(
            !killed.exists(),
            "a dead writer's partial file is left behind"
        );
        assert_eq!(output.path(), live.as_path());
        std::fs::write(output.path(), b"in progress").unwrap();
        let second = OutputFile::new("--rrd", &target).unwrap();
        assert!(live.exists(), "a live writer's partial file was removed");
        assert!(unrelated.exists());
        drop(second);
        drop(output);
        std::fs::remove_file(&unrelated).unwrap();
        // through a link: the file it points to is replaced, the link stays a link
        let link = dir.join("link.rrd");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        let output = OutputFile::new("--rrd", &link).unwrap();
        assert_eq!(output.path().parent(), target.parent());
        std::fs::write(output.path(), b"through the link").unwrap();
        output.commit().unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&target).unwrap(), b"through the link");
        std::fs::remove_file(&link).unwrap();
        // a device is written in place; a folder is refused
        let device = std::path::Path::new("/dev/null");
        assert_eq!(OutputFile::new("--out", device).unwrap().path(), device);
        let refused = OutputFile::new("--out", &dir).unwrap_err().to_string();
        assert!(
            refused.contains("--out") && refused.contains("is a folder"),
            "{refused}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
