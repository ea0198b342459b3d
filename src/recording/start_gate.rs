//! The start gate: "the `.rrd`'s start is on disk".
//!
//! The Rerun sink starts on its writer thread (layout, static scene, texts, then a flush to
//! the file: ≈ 20–25 ms of hand-offs between Rerun's threads that the solver no longer waits
//! for). The MCAP writer waits at this gate before it writes its first chunk, so that a run on
//! a nearly full disk cannot fill it with MCAP data before the `.rrd` holds anything: the
//! `.rrd` then always has its start, and `whipsim recover` can rebuild it. The first chunk
//! holds 4 MiB of messages, a few hundred steps of the main job, by which time the Rerun start
//! has long finished: the wait is normally none.

use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// Longest wait at the gate: a start that takes longer (a stalled disk) no longer holds the
/// MCAP file back.
pub(super) const START_GATE_TIMEOUT: Duration = Duration::from_secs(30);

/// A one-way gate, opened once by the Rerun writer thread.
#[derive(Debug, Clone, Default)]
pub(super) struct StartGate(Arc<(Mutex<bool>, Condvar)>);

impl StartGate {
    /// Opens the gate (idempotent).
    pub(super) fn open(&self) {
        let (open, changed) = &*self.0;
        *open.lock().unwrap_or_else(|p| p.into_inner()) = true;
        changed.notify_all();
    }

    /// Waits until the gate is open, at most `timeout`; whether it is open.
    pub(super) fn wait(&self, timeout: Duration) -> bool {
        let (open, changed) = &*self.0;
        let guard = open.lock().unwrap_or_else(|p| p.into_inner());
        let (guard, _) = changed
            .wait_timeout_while(guard, timeout, |open| !*open)
            .unwrap_or_else(|p| p.into_inner());
        *guard
    }
}

/// Opens its gate when dropped: the Rerun writer thread holds one, so the gate opens however
/// the thread ends (a start error, a panic).
pub(super) struct OpenOnDrop(pub(super) StartGate);

impl Drop for OpenOnDrop {
    fn drop(&mut self) {
        self.0.open();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_gate_holds_until_opened_and_times_out_closed() {
        let gate = StartGate::default();
        assert!(
            !gate.wait(Duration::from_millis(10)),
            "closed: the wait times out"
        );
        let opener = gate.clone();
        let thread = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(20));
            drop(OpenOnDrop(opener));
        });
        assert!(
            gate.wait(Duration::from_secs(10)),
            "opened by the other thread"
        );
        thread.join().expect("the opener");
        assert!(gate.wait(Duration::ZERO), "stays open");
    }
}
