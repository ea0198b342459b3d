//! Runs points: each one as a case through the study runner ([`crate::study::run_case`]), in
//! parallel on the local cores with a progress bar, skipping points already completed with the
//! same config, and storing every outcome — a failed point with its reason — without stopping
//! the others. A point runs on one thread; the numbers do not depend on how many run beside it.

use super::plan::{Point, SweepPlan};
use super::store::{runner_name, PointMetrics, PointResult, PointTimings, SweepDir};
use crate::recording::RecordingSettings;
use crate::study::{run_case, Case, RunOptions};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// What a run of points did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RunTally {
    /// Points run now that completed.
    pub completed: usize,
    /// Points run now that did not complete (failed, diverged, interrupted).
    pub failed: usize,
    /// Points skipped: already completed with the same config.
    pub skipped: usize,
    /// Points skipped: another runner holds their lock.
    pub busy: usize,
}

/// Is the stored result of `point` a completed run of its current config?
pub fn is_done(dir: &SweepDir, point: &Point) -> bool {
    dir.read(&point.id)
        .is_some_and(|r| r.status == "completed" && r.fingerprint == point.fingerprint)
}

fn settings_map(plan: &SweepPlan, point: &Point) -> BTreeMap<String, String> {
    plan.parameters
        .iter()
        .zip(&point.settings)
        .map(|(p, (_, l))| (p.name.clone(), l.clone()))
        .collect()
}

/// Runs one point (no skipping, no lock) and returns its result (not yet stored).
pub fn run_point(
    plan: &SweepPlan,
    dir: &SweepDir,
    point: &Point,
    stop: Arc<AtomicBool>,
) -> PointResult {
    let start = Instant::now();
    let factors = super::undex::factors(&point.config).ok().flatten();
    let mut result = PointResult {
        id: point.id.clone(),
        index: point.index,
        fingerprint: point.fingerprint.clone(),
        settings: settings_map(plan, point),
        status: "failed".into(),
        reason: None,
        metrics: None,
        factors,
        timings: PointTimings {
            total_s: 0.0,
            stepping_s: 0.0,
        },
        runner: runner_name(),
    };
    let recordings = dir.recording_path(&point.id);
    if recordings.exists() {
        // a previous, unfinished or outdated run of this point
        if let Err(e) = std::fs::remove_dir_all(&recordings) {
            result.reason = Some(format!("cannot clear {}: {e}", recordings.display()));
            return result;
        }
    }
    let options = RunOptions {
        recording: plan.record.map(RecordingSettings::with_level),
        root: dir.path.clone(),
        jobs: 1,
        progress: false,
        plots: false,
        only: Vec::new(),
        size_limit: crate::preflight::SizeLimit::DEFAULT,
    };
    let case = Case {
        name: point.id.clone(),
        description: point.describe(&plan.parameters),
        config: point.config.clone(),
        index: point.index,
        set: None,
        plain_config: false,
    };
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_case("points", &point.id, &plan.header, &case, &options, stop)
    }));
    match outcome {
        Ok(Ok(o)) => {
            let s = &o.summary;
            let two_node = s.identification.first();
            result.status = s.status.clone();
            if s.status != "completed" {
                result.reason = Some(s.message.clone());
            }
            result.timings.stepping_s = s.wall_time_s;
            result.metrics = Some(PointMetrics {
                peak_midship_moment_nm: s.peak_bending_moment_nm,
                peak_hull_moment_nm: s.peak_envelope_moment_nm.0,
                peak_hull_moment_x_m: s.peak_envelope_moment_nm.1,
                zeta_2node: s.zeta_2node,
                zeta_2node_log_decrement: two_node.and_then(|i| i.zeta_log_decrement),
                zeta_2node_error: two_node.and_then(|i| i.error.clone()),
                frequency_2node_hz: two_node.map(|i| i.eigen_frequency_hz),
                work_input_j: s.work_input_j,
                dissipated_j: s.dissipated_j.clone(),
                dissipated_percent: s.dissipated_percent.clone(),
                // the case summary books the whipping part in % of the energy given
                whipping_dissipated_j: s
                    .whipping_dissipated_percent
                    .iter()
                    .map(|(k, p)| {
                        (
                            k.clone(),
                            p / 100.0 * (s.work_input_j + s.initial_mechanical_j),
                        )
                    })
                    .collect(),
                whipping_dissipated_percent: s.whipping_dissipated_percent.clone(),
                balance_error_relative: s.balance_error_relative,
                steps: s.steps,
                newton_iterations: s.newton_iterations,
            });
        }
        Ok(Err(e)) => result.reason = Some(crate::exit::one_line(&e)),
        Err(panic) => {
            let what = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            result.reason = Some(format!("panicked: {what}"));
        }
    }
    result.timings.total_s = start.elapsed().as_secs_f64();
    result
}

/// Runs the points at `indices` (all when None), `jobs` at a time, skipping completed ones.
/// `on_done` is told of each finished point (for a progress display).
pub fn run_points(
    plan: &SweepPlan,
    dir: &SweepDir,
    indices: &[usize],
    jobs: usize,
    stop: Arc<AtomicBool>,
    on_done: &(dyn Fn(&PointResult) + Sync),
) -> Result<RunTally, super::error::SweepError> {
    let tally = Mutex::new(RunTally::default());
    let todo: Vec<&Point> = indices
        .iter()
        .filter_map(|&i| plan.points.get(i))
        .filter(|p| {
            let done = is_done(dir, p);
            if done {
                tally.lock().unwrap_or_else(|e| e.into_inner()).skipped += 1;
            }
            !done
        })
        .collect();
    let next = Mutex::new(0usize);
    let first_error: Mutex<Option<super::error::SweepError>> = Mutex::new(None);
    let jobs = jobs.clamp(1, todo.len().max(1));
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| loop {
                if stop.load(Ordering::Relaxed) {
                    break;
                }
                let k = {
                    let mut n = next.lock().unwrap_or_else(|e| e.into_inner());
                    *n += 1;
                    *n - 1
                };
                let Some(point) = todo.get(k) else { break };
                let lock = match dir.lock(&point.id) {
                    Ok(Some(l)) => l,
                    Ok(None) => {
                        tally.lock().unwrap_or_else(|e| e.into_inner()).busy += 1;
                        continue;
                    }
                    Err(e) => {
                        first_error
                            .lock()
                            .unwrap_or_else(|p| p.into_inner())
                            .get_or_insert(e);
                        break;
                    }
                };
                let result = run_point(plan, dir, point, stop.clone());
                let stored = dir.write(&result);
                drop(lock);
                if let Err(e) = stored {
                    first_error
                        .lock()
                        .unwrap_or_else(|p| p.into_inner())
                        .get_or_insert(e);
                    break;
                }
                {
                    let mut t = tally.lock().unwrap_or_else(|e| e.into_inner());
                    if result.status == "completed" {
                        t.completed += 1;
                    } else {
                        t.failed += 1;
                    }
                }
                on_done(&result);
            });
        }
    });
    if let Some(e) = first_error.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    Ok(tally.into_inner().unwrap_or_else(|e| e.into_inner()))
}
