//! The sweep on a real Slurm cluster: a small job array is submitted with
//! `whipsim sweep --slurm`, its tasks run the points, and the collected table has exactly the
//! numbers of a local run of the same sweep. Needs a running cluster (`scripts/slurm-local-up`
//! brings up a one-node one as root), so it is ignored by default:
//!
//! ```sh
//! sudo scripts/slurm-local-up
//! cargo test --release --test sweep_slurm -- --ignored
//! ```
//!
//! The sweep folder is under the system's temporary directory: on a one-node cluster it is
//! shared by construction; on a real cluster set `WHIPSIM_SLURM_TEST_DIR` to a shared folder.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const BASE: &str = r#"
[hull]
preset = "default_submarine"
[environment]
hull_axis_depth_m = 50.0
[solver]
dt_s = 5.0e-4
duration_s = 2.0
[hydro]
drag = { model = "oscillatory", reference_period_s = 0.4 }
[bubble]
charge = "TNT"
mass_kg = 100.0
depth_m = 70.0
x_m = 35.0
load_pulses = 1
"#;

const SWEEP: &str = r#"
[sweep]
name = "slurm_check"
record = "summary"
[base]
config = "base.toml"
[[parameter]]
path = "undex.standoff_below_keel_m"
values = [15.0, 30.0]
[[parameter]]
path = "damping"
values = [[], [{ kind = "modal", zeta = 0.01 }]]
labels = ["none", "modal_1pct"]
[[parameter]]
path = "undex.horizontal_offset_m"
values = [0.0, 10.0]
"#;

fn whipsim(args: &[&str], dir: &Path) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_whipsim"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "whipsim {args:?}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// The table without the columns that describe the run (wall times, runner).
fn numbers(csv: &str) -> Vec<Vec<String>> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = (0..header.len())
        .filter(|&i| !matches!(header[i], "wall_time_s" | "stepping_time_s" | "runner"))
        .collect();
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            keep.iter().map(|&i| cells[i].to_string()).collect()
        })
        .collect()
}

#[test]
#[ignore = "needs a Slurm cluster: sudo scripts/slurm-local-up, then -- --ignored"]
fn slurm_array_gives_the_numbers_of_a_local_run() {
    let root = std::env::var_os("WHIPSIM_SLURM_TEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(std::env::temp_dir);
    // a space and a quote in the path: sbatch split the unquoted `#SBATCH --output=` at the
    // space and refused the script ("Invalid directive found in batch script")
    let dir = root.join(format!("whipsim slurm 'check' {}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("base.toml"), BASE).unwrap();
    std::fs::write(dir.join("sweep.toml"), SWEEP).unwrap();

    let local = whipsim(&["sweep", "sweep.toml", "--out", "local", "--quiet"], &dir);
    assert!(String::from_utf8_lossy(&local.stderr).contains("8 completed"));
    let local_table = std::fs::read_to_string(dir.join("local/slurm_check/table.csv")).unwrap();

    // two points per task, at most two tasks at once
    let submit = whipsim(
        &[
            "sweep",
            "sweep.toml",
            "--out",
            "cluster",
            "--slurm",
            "--chunk-size",
            "2",
            "--max-parallel",
            "2",
            "--time",
            "00:10:00",
        ],
        &dir,
    );
    let text = String::from_utf8_lossy(&submit.stdout);
    let job = text
        .lines()
        .find_map(|l| l.strip_prefix("submitted job "))
        .and_then(|l| l.split(';').next())
        .map(|l| l.trim().to_string())
        .unwrap_or_else(|| panic!("no job id in: {text}"));
    let job = job
        .trim_end_matches(|c: char| !c.is_ascii_digit())
        .to_string();
    let start = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-j", &job, "-o", "%i %T"])
            .output()
            .unwrap();
        let listing = String::from_utf8_lossy(&q.stdout).to_string();
        if listing.trim().is_empty() {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "job {job} still queued after 10 min: {listing}"
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    let logs: Vec<String> = std::fs::read_dir(dir.join("cluster/slurm_check/slurm"))
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.path().extension().is_some_and(|x| x == "out"))
        .map(|e| std::fs::read_to_string(e.path()).unwrap_or_default())
        .collect();
    assert_eq!(logs.len(), 4, "one log per array task: {logs:?}");
    whipsim(
        &["sweep", "sweep.toml", "--out", "cluster", "--collect"],
        &dir,
    );
    let cluster_table = std::fs::read_to_string(dir.join("cluster/slurm_check/table.csv")).unwrap();
    assert!(
        cluster_table.contains("slurm "),
        "runs recorded as Slurm tasks: {cluster_table}"
    );
    let (a, b) = (numbers(&local_table), numbers(&cluster_table));
    assert_eq!(a.len(), 8);
    assert!(a.iter().all(|r| r[4] == "completed"), "{local_table}");
    assert_eq!(a, b, "local:\n{local_table}\ncluster:\n{cluster_table}");
    // resubmitting finds nothing left to do
    let again = Command::new(env!("CARGO_BIN_EXE_whipsim"))
        .args(["sweep", "sweep.toml", "--out", "cluster", "--slurm"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("every point is already completed"));
    std::fs::remove_dir_all(&dir).ok();
}
