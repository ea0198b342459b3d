//! Whether the process named in a file still owns it, on this host: a sweep point's lock
//! (`results/<point>.lock`: host and process id; a lock of a runner on another host is always
//! honoured, its host may be a cluster node this one cannot see), and a command's temporary
//! output (`.<name>.partial-<pid>`, [`crate::recording::OutputFile`]). A file is no longer
//! owned when its process is gone:
//!
//! - no process has its id;
//! - the process is a zombie (killed and not yet reaped: in a container without an init that
//!   reaps, a `kill -9`ed runner stays one for as long as its parent lives, and its points were
//!   skipped as "held by another runner");
//! - the process started after the file was last written: the id was reused by another
//!   program;
//! - the file names no process (the runner was killed between creating the file and writing
//!   its name) and was written more than [`UNNAMED_LOCK_GRACE`] ago.

use std::path::Path;
use std::time::{Duration, SystemTime};

/// How long a lock file that names no runner is honoured: a live runner writes its name
/// right after it creates the file.
pub const UNNAMED_LOCK_GRACE: Duration = Duration::from_secs(10);

/// Slack between a lock file's modification time and a process's start time, s: both are
/// clock readings (the start time to the kernel's clock tick), so a runner that created its
/// lock in its first moments must not look as if it started after it.
const START_SLACK_S: f64 = 2.0;

/// Whether the lock held by `pid` (as written in the lock file, this host), whose file was
/// last written at `written`, is still held. `now`: the current time.
pub fn holds(pid: &str, written: Option<SystemTime>, now: SystemTime) -> bool {
    if pid.is_empty() {
        let age = written.and_then(|w| now.duration_since(w).ok());
        return age.is_none_or(|a| a < UNNAMED_LOCK_GRACE);
    }
    let Ok(pid) = pid.parse::<u32>() else {
        return false; // not a process id: nothing of ours wrote it
    };
    let Ok(stat) = std::fs::read_to_string(Path::new("/proc").join(pid.to_string()).join("stat"))
    else {
        return false; // no such process
    };
    let Some(process) = ProcessStat::parse(&stat) else {
        return true; // unreadable: honour the lock
    };
    if process.state == 'Z' || process.state == 'X' {
        return false;
    }
    match (written, process_start(process.start_ticks)) {
        (Some(written), Some(started)) => match started.duration_since(written) {
            Ok(after) => after.as_secs_f64() <= START_SLACK_S,
            Err(_) => true, // started before the lock was written
        },
        _ => true,
    }
}

/// The fields of `/proc/<pid>/stat` used here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProcessStat {
    /// Its state (`R`, `S`, `D`, `Z` zombie, `X` dead, …).
    pub state: char,
    /// Its start time after boot, clock ticks (field 22).
    pub start_ticks: u64,
}

impl ProcessStat {
    /// Parses the text of `/proc/<pid>/stat`: `pid (comm) state ppid …`, where the command
    /// name may hold spaces and parentheses (so the fields are counted after the last `)`).
    pub fn parse(stat: &str) -> Option<Self> {
        let rest = &stat[stat.rfind(')')? + 1..];
        let fields: Vec<&str> = rest.split_whitespace().collect();
        // after the command: state is field 3 of the line, the start time field 22
        let state = fields.first()?.chars().next()?;
        let start_ticks = fields.get(22 - 3)?.parse().ok()?;
        Some(Self { state, start_ticks })
    }
}

/// The wall-clock time a process started `start_ticks` clock ticks after boot.
fn process_start(start_ticks: u64) -> Option<SystemTime> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let boot_s: u64 = stat
        .lines()
        .find_map(|l| l.strip_prefix("btime "))?
        .trim()
        .parse()
        .ok()?;
    // SAFETY: sysconf has no memory-safety preconditions.
    let ticks_per_s = unsafe { libc::sysconf(libc::_SC_CLK_TCK) };
    if ticks_per_s <= 0 {
        return None;
    }
    let after_boot = Duration::from_secs_f64(start_ticks as f64 / ticks_per_s as f64);
    Some(SystemTime::UNIX_EPOCH + Duration::from_secs(boot_s) + after_boot)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stat_line_is_read_after_the_command_name_whatever_it_holds() {
        let line = "4242 (a (weird) name) Z 1 4242 4242 0 -1 4194560 100 0 0 0 1 2 0 0 20 0 1 0 \
                    987654 1000 10 18446744073709551615";
        assert_eq!(
            ProcessStat::parse(line),
            Some(ProcessStat {
                state: 'Z',
                start_ticks: 987_654
            })
        );
        assert_eq!(ProcessStat::parse("4242 (cut off"), None);
        assert_eq!(ProcessStat::parse("4242 (short) S 1 2"), None);
    }

    #[test]
    fn this_process_holds_a_lock_it_wrote_and_not_one_written_before_it_started() {
        let me = std::process::id().to_string();
        let now = SystemTime::now();
        assert!(holds(&me, Some(now), now));
        // a lock written a day before this process started: the id was reused
        let long_ago = now - Duration::from_secs(86_400);
        assert!(!holds(&me, Some(long_ago), now));
    }

    #[test]
    fn a_gone_or_zombie_runner_holds_nothing() {
        let now = SystemTime::now();
        // a zombie: a child killed and not reaped yet
        let mut child = std::process::Command::new("sleep")
            .arg("30")
            .spawn()
            .unwrap();
        let pid = child.id().to_string();
        assert!(holds(&pid, Some(now), now), "alive");
        // SAFETY: kill(2) on a child of this test that it has not reaped
        assert_eq!(
            unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGKILL) },
            0
        );
        let deadline = std::time::Instant::now() + Duration::from_secs(10);
        while holds(&pid, Some(now), now) {
            assert!(
                std::time::Instant::now() < deadline,
                "still holds after SIGKILL"
            );
            std::thread::sleep(Duration::from_millis(10));
        }
        child.wait().unwrap();
        assert!(!holds(&pid, Some(now), now), "reaped");
        assert!(!holds("not-a-pid", Some(now), now));
    }

    #[test]
    fn a_lock_naming_no_runner_is_honoured_only_briefly() {
        let now = SystemTime::now();
        assert!(holds("", Some(now - Duration::from_secs(1)), now));
        assert!(!holds("", Some(now - Duration::from_secs(60)), now));
    }
}
