//! `whipsim sweep` as a user runs it: the points' numbers are the same alone, in a parallel
//! sweep and after a rerun; completed points are skipped; a failing point is recorded with its
//! reason while the others run; bad paths and values are refused before anything runs, naming
//! the point and the field; the table comes out as CSV and Parquet.

use std::path::{Path, PathBuf};
use std::process::Command;

const BASE: &str = r#"
name = "sweep_base"
[hull]
preset = "default_submarine"
[environment]
hull_axis_depth_m = 50.0
[solver]
dt_s = 5.0e-4
duration_s = 2.0
[hydro]
added_mass = { model = "constant", coefficient = 1.0 }
drag = { model = "off" }
[bubble]
charge = "TNT"
mass_kg = 100.0
depth_m = 70.0
x_m = 35.0
load_pulses = 1
"#;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whipsim-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("base.toml"), BASE).unwrap();
    dir
}

fn whipsim(args: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_whipsim"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn write_sweep(dir: &Path, name: &str, parameters: &str) -> PathBuf {
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(
        &path,
        format!(
            "[sweep]\nname = \"{name}\"\nrecord = \"none\"\n[base]\nconfig = \"base.toml\"\n{parameters}"
        ),
    )
    .unwrap();
    path
}

/// The table without the columns that describe the run rather than the point (wall times,
/// runner).
fn numbers(csv: &str) -> Vec<Vec<String>> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let keep: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| !matches!(**h, "wall_time_s" | "stepping_time_s" | "runner"))
        .map(|(i, _)| i)
        .collect();
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            keep.iter().map(|&i| cells[i].to_string()).collect()
        })
        .collect()
}

const GRID: &str = r#"
[[parameter]]
path = "undex.standoff_below_keel_m"
values = [15.0, 30.0]
[[parameter]]
path = "damping"
values = [[], [{ kind = "modal", zeta = 0.02 }]]
labels = ["none", "modal_2pct"]
"#;

#[test]
fn points_give_the_same_numbers_alone_in_parallel_and_after_a_rerun() {
    let dir = scratch("determinism");
    let sweep = write_sweep(&dir, "grid", GRID);
    let s = sweep.to_str().unwrap();
    let all = whipsim(
        &["sweep", s, "--out", "par", "--jobs", "2", "--quiet"],
        &dir,
    );
    assert!(
        all.status.success(),
        "{}",
        String::from_utf8_lossy(&all.stderr)
    );
    let table = std::fs::read_to_string(dir.join("par/grid/table.csv")).unwrap();
    assert!(
        table.starts_with("point,undex.standoff_below_keel_m,damping,status,"),
        "{table}"
    );
    let rows = numbers(&table);
    assert_eq!(rows.len(), 4);
    assert!(rows.iter().all(|r| r[3] == "completed"), "{table}");
    // each point alone, in its own process, in reverse order
    for p in (0..4).rev() {
        let one = whipsim(
            &["sweep", s, "--out", "alone", "--point", &p.to_string()],
            &dir,
        );
        assert!(
            one.status.success(),
            "{}",
            String::from_utf8_lossy(&one.stderr)
        );
    }
    let collect = whipsim(&["sweep", s, "--out", "alone", "--collect"], &dir);
    assert!(collect.status.success());
    let alone = std::fs::read_to_string(dir.join("alone/grid/table.csv")).unwrap();
    assert_eq!(numbers(&alone), rows, "alone:\n{alone}\nparallel:\n{table}");
    // stand-off sets the charge depth: axis 50 m + radius + stand-off
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let keel: f64 = rows[0][col("standoff_below_keel_m")].parse().unwrap();
    assert!((keel - 15.0).abs() < 1e-9);
    let m_near: f64 = rows[0][col("peak_midship_moment_nm")].parse().unwrap();
    let m_far: f64 = rows[2][col("peak_midship_moment_nm")].parse().unwrap();
    assert!(m_near > m_far && m_far > 0.0, "{m_near} {m_far}");
    // the damped points identify about the ζ they were given (2 % modal, plus radiation)
    let zeta: f64 = rows[1][col("zeta_2node")].parse().unwrap_or(f64::NAN);
    assert!(zeta > 0.01 && zeta < 0.05, "ζ = {zeta}");
    // the whipping share (vertical and lateral bending modes) of each mechanism's dissipation:
    // modal damping on the wet flexible modes takes part of its energy from the whipping
    // modes the bubble drives, the rest from the axial and torsion modes; the whipping part
    // is positive, never exceeds the total, and the columns agree with each other
    let number = |r: &Vec<String>, name: &str| -> f64 { r[col(name)].parse().unwrap() };
    let damped = &rows[1];
    let total = number(damped, "dissipated_j/modal_damping/viscous");
    let whip = number(damped, "whipping_dissipated_j/modal_damping/viscous");
    println!("modal damping: {whip} J of {total} J from the whipping modes");
    assert!(whip > 0.0 && whip <= total, "{whip} of {total} J");
    let whip_percent = number(damped, "whipping_dissipated_percent/modal_damping/viscous");
    let percent = number(damped, "dissipated_percent/modal_damping/viscous");
    assert!((whip_percent / percent - whip / total).abs() < 1e-9);
    let share = number(damped, "whipping_share_of_dissipation");
    let all = number(damped, "dissipated_j_total");
    let all_whip = number(damped, "whipping_dissipated_j_total");
    assert!((share - all_whip / all).abs() < 1e-12 && share > 0.0 && share <= 1.0);
    // the same columns in the Parquet table, by name
    let pq = std::fs::File::open(dir.join("par/grid/table.parquet")).unwrap();
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(pq)
        .unwrap()
        .build()
        .unwrap();
    let batch = reader.into_iter().next().unwrap().unwrap();
    let column = batch
        .column_by_name("whipping_dissipated_j/modal_damping/viscous")
        .expect("the whipping column in the Parquet table");
    let values = column
        .as_any()
        .downcast_ref::<arrow_array::Float64Array>()
        .unwrap();
    assert!(
        (values.value(1) / whip - 1.0).abs() < 1e-9,
        "{} {whip}",
        values.value(1)
    );
    // a rerun skips every completed point
    let again = whipsim(&["sweep", s, "--out", "par", "--quiet"], &dir);
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(
        err.contains("0 completed, 0 not completed, 4 already done"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failing_point_is_recorded_and_the_others_run() {
    let dir = scratch("failing");
    let sweep = write_sweep(
        &dir,
        "fail",
        "[[parameter]]\npath = \"initial\"\nvalues = [{ mode = \"vertical_2node\", displacement_m = 0.01 }, { mode = \"vertical_40node\", displacement_m = 0.01 }]\nlabels = [\"two_node\", \"no_such_mode\"]\n",
    );
    let out = whipsim(
        &["sweep", sweep.to_str().unwrap(), "--out", "o", "--quiet"],
        &dir,
    );
    assert!(!out.status.success(), "a failed point must fail the run");
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("1 point(s) did not complete"), "{err}");
    let table = std::fs::read_to_string(dir.join("o/fail/table.csv")).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[1].starts_with("p0000,two_node,completed,"), "{table}");
    assert!(
        lines[2].starts_with("p0001,no_such_mode,failed,"),
        "{table}"
    );
    assert!(
        lines[2].contains("initial.mode"),
        "the reason names the field: {table}"
    );
    let pq = dir.join("o/fail/table.parquet");
    assert!(std::fs::metadata(&pq).unwrap().len() > 100);
    // rerunning retries only the failed point
    let again = whipsim(
        &["sweep", sweep.to_str().unwrap(), "--out", "o", "--quiet"],
        &dir,
    );
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(
        err.contains("0 completed, 1 not completed, 1 already done"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_paths_and_values_are_refused_before_anything_runs() {
    let dir = scratch("refused");
    let cases = [
        (
            "[[parameter]]\npath = \"bubble.mas_kg\"\nvalues = [1.0]\n",
            // named by the key and the parameter that set it, not by a line of the point's
            // merged text (which used to be quoted: `TOML parse error at line 34`)
            vec![
                "point p0000",
                "bubble.mas_kg = 1",
                "`bubble.mas_kg` (set by parameter[0] `bubble.mas_kg`): unknown field `mas_kg`",
            ],
        ),
        (
            "[[parameter]]\npath = \"bubble.mass_kg\"\nvalues = [10.0, -5.0]\n",
            vec!["point p0001", "bubble.mass_kg = -5", "`bubble.mass_kg` = -5"],
        ),
        (
            "[[parameter]]\npath = \"damping[0].zeta\"\nvalues = [0.01]\n",
            vec!["point p0000", "damping[0].zeta = 0.01", "`damping` has 0 entries in the base config"],
        ),
        (
            "[[parameter]]\npath = \"undex.standoff_m\"\nvalues = [1.0]\n",
            vec!["parameter[0].path", "undex.standoff_below_keel_m"],
        ),
        (
            "[[parameter]]\npath = \"hydro.drag.model\"\nvalues = [\"off\", \"quadratic_typo\"]\n",
            vec!["point p0001", "quadratic_typo"],
        ),
        (
            "[[parameter]]\npath = \"bubble.mass_kg\"\nlinear = { start = 1.0, stop = 2.0, count = 0 }\n",
            vec!["parameter[0].linear.count"],
        ),
    ];
    for (k, (params, expected)) in cases.iter().enumerate() {
        let sweep = write_sweep(&dir, &format!("bad{k}"), params);
        let out = whipsim(&["sweep", sweep.to_str().unwrap(), "--out", "o"], &dir);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "case {k} accepted");
        assert!(
            !err.contains("line "),
            "case {k}: a merged line is quoted: {err}"
        );
        for e in expected {
            assert!(err.contains(e), "case {k}: `{e}` not in: {err}");
        }
        assert!(
            !dir.join("o").join(format!("bad{k}")).exists(),
            "case {k}: nothing may be written before the sweep is valid"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn latin_hypercube_and_slurm_script() {
    let dir = scratch("lhs");
    let sweep = dir.join("lhs.toml");
    std::fs::write(
        &sweep,
        "[sweep]\nname = \"lhs\"\ndesign = \"latin_hypercube\"\nsamples = 5\nseed = 3\n[base]\nconfig = \"base.toml\"\n\
         [[parameter]]\npath = \"bubble.mass_kg\"\ninterval = { min = 10.0, max = 1000.0, log = true }\n\
         [[parameter]]\npath = \"undex.horizontal_offset_m\"\ninterval = { min = 0.0, max = 30.0 }\n",
    )
    .unwrap();
    let s = sweep.to_str().unwrap();
    let a = whipsim(&["sweep", s, "--check"], &dir);
    let b = whipsim(&["sweep", s, "--check"], &dir);
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(a.stdout, b.stdout);
    let text = String::from_utf8_lossy(&a.stdout);
    assert_eq!(
        text.lines()
            .filter(|l| l.trim_start().starts_with('p'))
            .count(),
        5,
        "{text}"
    );
    let dry = whipsim(
        &[
            "sweep",
            s,
            "--out",
            "o",
            "--slurm",
            "--dry-run",
            "--max-parallel",
            "2",
            "--chunk-size",
            "2",
            "--time",
            "00:05:00",
        ],
        &dir,
    );
    assert!(
        dry.status.success(),
        "{}",
        String::from_utf8_lossy(&dry.stderr)
    );
    let script = std::fs::read_to_string(dir.join("o/lhs/slurm/sweep.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --array=0-2%2\n"), "{script}");
    assert!(
        script.contains("--chunk \"$SLURM_ARRAY_TASK_ID\" --chunk-size 2"),
        "{script}"
    );
    assert!(script.contains("#SBATCH --time=00:05:00\n"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Locks left by runners that are gone are taken over; a live runner's lock is honoured. The
/// locks are written as a runner writes them (`results/<point>.lock`: host and process id).
/// Before, a lock whose process id belonged to a zombie (a `kill -9`ed runner in a container
/// whose init does not reap), to a process started later (a reused id), or that named no
/// process (killed between creating the file and writing it) held its point forever.
#[test]
fn stale_point_locks_are_taken_over_and_live_ones_honoured() {
    let dir = scratch("locks");
    let sweep = write_sweep(
        &dir,
        "locks",
        "[[parameter]]\npath = \"damping\"\nvalues = [[], [{ kind = \"modal\", zeta = 0.01 }], [{ kind = \"modal\", zeta = 0.02 }], [{ kind = \"modal\", zeta = 0.03 }]]\nlabels = [\"none\", \"one\", \"two\", \"three\"]\n",
    );
    let results = dir.join("o/locks/results");
    std::fs::create_dir_all(&results).unwrap();
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname")
        .unwrap()
        .trim()
        .to_string();
    let lock = |point: &str, text: &str, age_s: u64| {
        let path = results.join(format!("{point}.lock"));
        std::fs::write(&path, text).unwrap();
        let file = std::fs::File::options().write(true).open(&path).unwrap();
        let when = std::time::SystemTime::now() - std::time::Duration::from_secs(age_s);
        file.set_modified(when).unwrap();
    };
    // p0000: a zombie's lock (a child killed, not reaped until the end of the test)
    let mut zombie = Command::new("sleep").arg("60").spawn().unwrap();
    zombie.kill().unwrap();
    lock("p0000", &format!("{host} {}", zombie.id()), 0);
    // p0001: this test's own id, in a lock written a day before the test started (reused)
    lock("p0001", &format!("{host} {}", std::process::id()), 86_400);
    // p0002: a lock that names no runner, a minute old
    lock("p0002", "", 60);
    // p0003: a live runner's lock (this test's process, written now): honoured
    lock("p0003", &format!("{host} {}", std::process::id()), 0);
    let out = whipsim(
        &["sweep", sweep.to_str().unwrap(), "--out", "o", "--quiet"],
        &dir,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("3 completed, 0 not completed, 0 already done, 1 held by another runner"),
        "{err}"
    );
    for point in ["p0000", "p0001", "p0002"] {
        assert!(results.join(format!("{point}.json")).exists(), "{point}");
        assert!(!results.join(format!("{point}.lock")).exists(), "{point}");
    }
    assert!(results.join("p0003.lock").exists() && !results.join("p0003.json").exists());
    zombie.wait().unwrap();
    std::fs::remove_dir_all(&dir).ok();
}
