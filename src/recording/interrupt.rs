//! Interrupts: Ctrl-C (SIGINT), SIGTERM (`kill`, Slurm at a job's time limit or `scancel`) and
//! SIGHUP (a closed terminal). The first asks the run to stop after the current step, so every
//! recording is closed cleanly (MCAP summary and `.rrd` footer written, `summary.json` saying
//! `interrupted`); a second exits at once (status 130) and leaves files for `whipsim recover`.

use super::RecordingError;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Installs the process's handler of SIGINT, SIGTERM and SIGHUP, setting `flag` (pass
/// [`crate::solver::Analysis::stop_flag`]). Can be installed once per process.
pub fn install_interrupt_handler(flag: Arc<AtomicBool>) -> Result<(), RecordingError> {
    ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            // second press: the user insists; the files being written are left unclosed
            eprintln!(
                "\ninterrupt: aborted; the recordings being written are not closed: \
                 `whipsim recover <run folder>` repairs them"
            );
            std::process::exit(130);
        }
        eprintln!(
            "\ninterrupt: stopping after the current step, recordings closed (a second interrupt aborts)"
        );
    })
    .map_err(|e| RecordingError::Interrupt(e.to_string()))
}
