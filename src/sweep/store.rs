//! The sweep's folder on disk: one result file per point, written atomically (temporary file
//! and rename), so a killed run, a rerun or another array task never sees half a result; and a
//! lock per running point so two runners never run the same point at once.
//!
//! ```text
//! <out>/<sweep>/
//!   results/<point>.json    status, reason, metrics, factors, timings of each point
//!   results/<point>.lock    while the point runs (host and process id)
//!   points/<point>/         the point's recordings (level `summary` or above)
//!   slurm/                  the sbatch script and the tasks' logs
//!   table.csv, table.parquet, figures/   written by --collect
//! ```
//!
//! On a cluster the folder must be on a file system every node shares (NFS, Lustre, GPFS…):
//! the tasks write their results there and `--collect` reads them.

use super::error::SweepError;
use super::undex::UndexFactors;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The numbers a point reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointMetrics {
    /// Peak |vertical bending moment| amidships, N·m.
    pub peak_midship_moment_nm: f64,
    /// Peak |vertical bending moment| anywhere along the hull, N·m.
    pub peak_hull_moment_nm: f64,
    /// Station of that peak, m.
    pub peak_hull_moment_x_m: f64,
    /// Equivalent ζ of the (wet, in water) vertical 2-node mode from its free decay
    /// (envelope fit), dimensionless; None when it could not be identified.
    pub zeta_2node: Option<f64>,
    /// The same from the logarithmic decrement.
    pub zeta_2node_log_decrement: Option<f64>,
    /// Why ζ was not identified.
    pub zeta_2node_error: Option<String>,
    /// Natural frequency of the (wet) vertical 2-node mode, Hz.
    pub frequency_2node_hz: Option<f64>,
    /// Work done on the structure by the loads, J.
    pub work_input_j: f64,
    /// Energy dissipated per mechanism (`model/component`), J.
    pub dissipated_j: BTreeMap<String, f64>,
    /// The same in % of the energy given (work input + initial mechanical energy).
    pub dissipated_percent: BTreeMap<String, f64>,
    /// The part of each mechanism's dissipation drawn from the hull's whipping modes
    /// (vertical and lateral bending; the per-mode ledger, src/modal_energy.rs), J. Empty in
    /// results stored before it existed.
    #[serde(default)]
    pub whipping_dissipated_j: BTreeMap<String, f64>,
    /// The same in % of the energy given.
    #[serde(default)]
    pub whipping_dissipated_percent: BTreeMap<String, f64>,
    /// Ledger balance error over the energy given, dimensionless.
    pub balance_error_relative: f64,
    /// Steps taken.
    pub steps: usize,
    /// Newton solves.
    pub newton_iterations: u64,
}

/// Where a point's time went, s.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointTimings {
    /// The whole point: setup (hull, eigen-solves, bubble integration), stepping,
    /// identification and writing its result, s.
    pub total_s: f64,
    /// The stepping loop alone, s.
    pub stepping_s: f64,
}

/// One point's stored result.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PointResult {
    /// Point id.
    pub id: String,
    /// Index in the design.
    pub index: usize,
    /// Hash of the config it ran with.
    pub fingerprint: String,
    /// Parameter name → label of the value it took.
    pub settings: BTreeMap<String, String>,
    /// `completed`, `failed` (could not be set up or panicked), `diverged`, `interrupted`, …
    pub status: String,
    /// Why it did not complete (the solver's message or the setup error).
    pub reason: Option<String>,
    /// The numbers (None when the run could not start).
    pub metrics: Option<PointMetrics>,
    /// UNDEX factors (None without a bubble).
    pub factors: Option<UndexFactors>,
    /// Timings.
    pub timings: PointTimings,
    /// Where it ran: `local` or `slurm <job>_<task>`, and the host.
    pub runner: String,
}

/// The folder of one sweep.
#[derive(Debug, Clone)]
pub struct SweepDir {
    /// `<out>/<sweep>`.
    pub path: PathBuf,
}

fn hostname() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .or_else(|_| std::env::var("HOSTNAME"))
        .unwrap_or_else(|_| "unknown-host".into())
}

/// The runner's description: `local@host` or `slurm <job>_<task>@host`.
pub fn runner_name() -> String {
    match (
        std::env::var("SLURM_ARRAY_JOB_ID"),
        std::env::var("SLURM_ARRAY_TASK_ID"),
    ) {
        (Ok(job), Ok(task)) => format!("slurm {job}_{task}@{}", hostname()),
        _ => format!("local@{}", hostname()),
    }
}

/// Holds a point's lock file; removed on drop.
#[derive(Debug)]
pub struct PointLock {
    path: PathBuf,
}

impl Drop for PointLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

impl SweepDir {
    /// The folder of sweep `name` under `out`, created with its `results/`.
    pub fn create(out: &Path, name: &str) -> Result<Self, SweepError> {
        let path = out.join(name);
        let results = path.join("results");
        std::fs::create_dir_all(&results).map_err(|e| SweepError::io(&results, e))?;
        Ok(Self { path })
    }

    /// The folder without creating it.
    pub fn at(out: &Path, name: &str) -> Self {
        Self {
            path: out.join(name),
        }
    }

    /// `results/<id>.json`.
    pub fn result_path(&self, id: &str) -> PathBuf {
        self.path.join("results").join(format!("{id}.json"))
    }

    /// `points/<id>/`: the point's recordings.
    pub fn recording_path(&self, id: &str) -> PathBuf {
        self.path.join("points").join(id)
    }

    /// The stored result of a point, if there is a readable one.
    pub fn read(&self, id: &str) -> Option<PointResult> {
        let text = std::fs::read_to_string(self.result_path(id)).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// Writes a point's result atomically.
    pub fn write(&self, result: &PointResult) -> Result<(), SweepError> {
        let path = self.result_path(&result.id);
        let tmp = path.with_extension(format!("json.tmp{}", std::process::id()));
        let text = serde_json::to_string_pretty(result)
            .map_err(|e| SweepError::io(&path, e.to_string()))?;
        std::fs::write(&tmp, text).map_err(|e| SweepError::io(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| SweepError::io(&path, e))
    }

    /// Takes the lock of point `id`; None when another live runner holds it. A lock left by a
    /// runner of this host that is gone (kill -9, a zombie, a reused process id, a name never
    /// written) is taken over ([`crate::process_liveness`]).
    pub fn lock(&self, id: &str) -> Result<Option<PointLock>, SweepError> {
        let path = self.path.join("results").join(format!("{id}.lock"));
        let me = format!("{} {}", hostname(), std::process::id());
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    use std::io::Write;
                    f.write_all(me.as_bytes())
                        .map_err(|e| SweepError::io(&path, e))?;
                    return Ok(Some(PointLock { path }));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = std::fs::read_to_string(&path).unwrap_or_default();
                    let mut parts = holder.split_whitespace();
                    let (host, pid) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
                    let written = std::fs::metadata(&path).and_then(|m| m.modified()).ok();
                    // a lock naming no host yet is this host's (a runner killed between
                    // creating the file and writing its name)
                    let here = host.is_empty() || host == hostname();
                    let stale =
                        here && !crate::process_liveness::holds(pid, written, SystemTime::now());
                    if !stale {
                        return Ok(None);
                    }
                    let _ = std::fs::remove_file(&path);
                }
                Err(e) => return Err(SweepError::io(&path, e)),
            }
        }
        Ok(None)
    }
}
