//! Peak memory against simulated time: the same study run as a user runs it (the study binary,
//! a real process) for 10⁵ and 10⁶ steps at each recording level, its peak resident set size
//! (`VmHWM` from `/proc/<pid>/status`, polled every 20 ms; Linux) side by side, and the growth
//! between the two lengths (target: < 10 MB).
//!
//! `cargo bench --bench memory`. Environment: `WHIPSIM_MEMORY_STEPS` (default `100000,1000000`),
//! `WHIPSIM_MEMORY_REPEATS` (runs per length, interleaved, default 3; the growth is reported
//! per repeat with its median),
//! `WHIPSIM_MEMORY_LEVELS` (default `none,summary,steps,full`), `WHIPSIM_MEMORY_ELEMENTS` (beam
//! elements of the uniform hull, default 4 = 30 DOF: at 10⁶ steps the `full` files are already
//! gigabytes), `WHIPSIM_MEMORY_DIR` (scratch folder, default the system temp folder; each run's
//! files are deleted after it).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const STUDY_BINARY: &str = env!("CARGO_BIN_EXE_dry_whipping");
const DT_S: f64 = 5.0e-4;

fn list(name: &str, default: &str) -> Vec<String> {
    std::env::var(name)
        .unwrap_or_else(|_| default.to_string())
        .split(',')
        .map(|s| s.trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

/// A uniform free–free steel beam (the shape of `studies/uniform_beam.toml`) released from a
/// 2-node deflection with 1 % modal damping, `steps` steps of 0.5 ms.
fn study(elements: usize, steps: usize) -> String {
    format!(
        r#"
[study]
name = "memory"
description = "peak memory against simulated time"
[base]
damping = [{{ kind = "modal", zeta = 0.01 }}]
[base.hull]
beam_theory = "euler_bernoulli"
mass = "consistent"
[base.hull.uniform]
length_m = 70.0
elements = {elements}
youngs_modulus_pa = 210.0e9
shear_modulus_pa = 80.8e9
area_m2 = 0.7697
second_moment_y_m4 = 4.714
second_moment_z_m4 = 4.714
torsion_constant_m4 = 9.428
mass_per_length_kg_per_m = 39447.0
polar_inertia_per_length_kg_m = 483225.75
outer_diameter_m = 7.0
[base.solver]
dt_s = {DT_S:e}
duration_s = {duration:e}
[base.initial]
mode = "vertical_2node"
displacement_m = 0.02
"#,
        duration = steps as f64 * DT_S
    )
}

/// Peak resident set size so far of a live process, kB.
fn peak_rss_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
}

/// Runs the study at `level`; returns (peak RSS MB, wall s, bytes written).
fn measure(scratch: &Path, elements: usize, steps: usize, level: &str) -> (f64, f64, u64) {
    let dir = scratch.join(format!("memory-{level}-{steps}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let file = dir.join("study.toml");
    std::fs::write(&file, study(elements, steps)).expect("study file");
    let started = Instant::now();
    let mut child = Command::new(STUDY_BINARY)
        .arg("--config")
        .arg(&file)
        .arg("--out")
        .arg(dir.join("recordings"))
        .arg("--no-plots")
        .arg("--record")
        .arg(level)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the study binary starts");
    let mut peak = 0;
    loop {
        if let Some(kb) = peak_rss_kb(child.id()) {
            peak = peak.max(kb);
        }
        if child.try_wait().expect("wait").is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let wall = started.elapsed().as_secs_f64();
    let output = child.wait_with_output().expect("output");
    if !output.status.success() {
        eprintln!(
            "warning: {level} {steps}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let bytes = folder_bytes(&dir.join("recordings"));
    let _ = std::fs::remove_dir_all(&dir);
    (peak as f64 / 1024.0, wall, bytes)
}

fn folder_bytes(dir: &Path) -> u64 {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    entries
        .filter_map(|e| e.ok())
        .map(|e| {
            let p = e.path();
            if p.is_dir() {
                folder_bytes(&p)
            } else {
                e.metadata().map(|m| m.len()).unwrap_or(0)
            }
        })
        .sum()
}

fn main() {
    let steps: Vec<usize> = list("WHIPSIM_MEMORY_STEPS", "100000,1000000")
        .iter()
        .filter_map(|s| s.parse().ok())
        .collect();
    let levels = list("WHIPSIM_MEMORY_LEVELS", "none,summary,steps,full");
    let elements: usize = std::env::var("WHIPSIM_MEMORY_ELEMENTS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(4);
    let scratch = std::env::var("WHIPSIM_MEMORY_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|_| std::env::temp_dir());
    println!(
        "peak RSS of `dry_whipping` on a uniform beam of {elements} elements ({} DOF), Δt = {DT_S} s",
        6 * (elements + 1)
    );
    let repeats: usize = std::env::var("WHIPSIM_MEMORY_REPEATS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3)
        .max(1);
    println!(
        "each length run {repeats} times, interleaved (WHIPSIM_MEMORY_REPEATS): the peak of a run \
         is the largest of a fluctuating quantity (queues, chunks in flight), so one run says little"
    );
    println!(
        "{:<8} {:>9} {:>12} {:>9} {:>12}",
        "level", "steps", "peak RSS MB", "wall s", "files MB"
    );
    for level in &levels {
        // peaks[length][repeat]
        let mut peaks: Vec<Vec<f64>> = vec![Vec::new(); steps.len()];
        for _ in 0..repeats {
            for (k, &n) in steps.iter().enumerate() {
                let (rss, wall, bytes) = measure(&scratch, elements, n, level);
                println!(
                    "{level:<8} {n:>9} {rss:>12.1} {wall:>9.1} {:>12.1}",
                    bytes as f64 / 1e6
                );
                peaks[k].push(rss);
            }
        }
        if steps.len() > 1 {
            let (first, last) = (&peaks[0], &peaks[steps.len() - 1]);
            let mut growth: Vec<f64> = first.iter().zip(last).map(|(a, b)| b - a).collect();
            growth.sort_by(f64::total_cmp);
            println!(
                "{level:<8} growth from {} to {} steps, per repeat: median {:+.1} MB (min {:+.1}, max {:+.1}); \
                 median peaks {:.1} -> {:.1} MB (target: growth < 10 MB)",
                steps[0],
                steps[steps.len() - 1],
                median(&growth),
                growth[0],
                growth[growth.len() - 1],
                median(first),
                median(last),
            );
        }
    }
}

/// The median of `values` (the mean of the middle two for an even count).
fn median(values: &[f64]) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
