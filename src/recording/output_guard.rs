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

#[cfg(test)]
mod tests {
    use super::check_output_file;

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
}
