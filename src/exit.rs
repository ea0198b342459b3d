//! How the binaries end: exit status 0 on success, 2 for bad input (a refused field, a config
//! that does not parse or cannot be read, a bad command line), 1 for a run that failed (a
//! diverged step, a case that did not complete, a recording that could not be written); a
//! closed stdout (`whipsim run … | head`) ends the program quietly by SIGPIPE, status 141 in
//! the shell, never a panic.

use crate::error::{ConfigError, InvalidField};
use std::process::ExitCode;

/// The exit statuses, as `--help` of `whipsim` and of every study binary states them.
pub const STATUS_HELP: &str = "Exit status: 0 success; 1 a run that failed (a diverged step, a \
     case that did not complete, an unwritable recording); 2 bad input (a refused field, a \
     config that cannot be read or parsed, a measured gauge record that breaks its format, a \
     bad command line, a case refused at set-up, an archive that cannot be read). A \
     closed stdout (`whipsim run … | head`) ends quietly (status 141 from SIGPIPE).";

/// Exit status of a run that failed.
pub const RUN_FAILED: u8 = 1;
/// Exit status of bad input.
pub const BAD_INPUT: u8 = 2;

/// The exit status for `error`: [`BAD_INPUT`] when its chain holds a refused field or an
/// unreadable config (or a refused sweep file or point, a measured gauge record that does not
/// read or follow its format, or an archive that `replay`, `export` or `compare` cannot read),
/// else [`RUN_FAILED`].
pub fn status_of(error: &anyhow::Error) -> u8 {
    let bad_input = error.chain().any(|cause| {
        cause.is::<InvalidField>()
            || cause.is::<ConfigError>()
            || matches!(
                cause.downcast_ref::<crate::scenario::SetupError>(),
                Some(crate::scenario::SetupError::Config(_))
            )
            || matches!(
                cause.downcast_ref::<crate::bubble::BubbleError>(),
                Some(crate::bubble::BubbleError::Config(_))
            )
            || matches!(
                cause.downcast_ref::<crate::recording::RecordingError>(),
                Some(
                    crate::recording::RecordingError::InvalidSetting(_)
                        | crate::recording::RecordingError::Unreadable(_)
                        | crate::recording::RecordingError::Decode { .. }
                )
            )
            || matches!(
                cause.downcast_ref::<crate::sweep::SweepError>(),
                Some(
                    crate::sweep::SweepError::Invalid { .. }
                        | crate::sweep::SweepError::Point { .. }
                        | crate::sweep::SweepError::Parse { .. }
                        | crate::sweep::SweepError::Unreadable { .. }
                        | crate::sweep::SweepError::Base(_)
                )
            )
            || matches!(
                cause.downcast_ref::<crate::measured::MeasuredError>(),
                Some(
                    crate::measured::MeasuredError::Format { .. }
                        | crate::measured::MeasuredError::Io { .. }
                )
            )
            || matches!(
                cause.downcast_ref::<crate::recording::export::ExportError>(),
                Some(
                    crate::recording::export::ExportError::NoRecording { .. }
                        | crate::recording::export::ExportError::Read { .. }
                )
            )
    });
    if bad_input {
        BAD_INPUT
    } else {
        RUN_FAILED
    }
}

/// `error` and its causes on one line, `outer: inner: …`, each cause written once: a cause
/// whose text already ends the line so far (an error that prints its source, such as
/// `file: No such file or directory (os error 2)`) is not repeated.
pub fn one_line(error: &anyhow::Error) -> String {
    let mut line = error.to_string();
    for cause in error.chain().skip(1) {
        let text = cause.to_string();
        if !line.ends_with(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
    }
    line
}

/// Restores the default action of SIGPIPE (Rust ignores it, so that a write to a closed pipe
/// returns an error — which `println!` turns into a panic). With the default a closed stdout
/// ends the process quietly, as `head` expects. Sockets are not affected: Rust writes to them
/// with `MSG_NOSIGNAL`.
pub fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to SIG_DFL at start-up, before any thread is
    // spawned, has no preconditions.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

/// Runs a binary's body: SIGPIPE restored, an error printed with its causes on one line and
/// mapped to its exit status.
pub fn main(body: impl FnOnce() -> anyhow::Result<()>) -> ExitCode {
    restore_sigpipe();
    match body() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", one_line(&e));
            ExitCode::from(status_of(&e))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::one_line;

    #[test]
    fn a_cause_already_in_the_message_is_written_once_and_the_others_in_order() {
        let os = std::io::Error::from_raw_os_error(2);
        let repeated = crate::recording::RecordingError::Io {
            path: "/proc/nope/study".into(),
            source: os,
        };
        let error = anyhow::Error::new(repeated).context("study bubble_pulse");
        let line = one_line(&error);
        assert_eq!(line.matches("os error 2").count(), 1, "{line}");
        assert!(
            line.starts_with("study bubble_pulse: /proc/nope/study: "),
            "{line}"
        );
        let chained = anyhow::anyhow!("inner").context("middle").context("outer");
        assert_eq!(one_line(&chained), "outer: middle: inner");
    }
}
