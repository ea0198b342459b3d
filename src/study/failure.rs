//! Failures told plainly: what a study prints, tabulates and keeps when a case does not
//! complete — one terminal line per case (case, step, time, the reason in words, the worst DOF
//! and its residual, a hint, and the files holding the flight recorder's vectors), the table
//! cell "failed at step N (t = …)" in place of stale peaks, and `flight_recorder.json` beside
//! the case's recordings.

use crate::solver::{RunReport, StepFailure};
use std::path::{Path, PathBuf};

/// What to try when Newton did not converge in a run of `config`: a smaller Δt (with the
/// run's), a larger regularisation of each Coulomb friction entry, full Newton unless the run
/// used it.
pub fn not_converged_hint(config: &crate::config::RunConfig) -> String {
    let mut tries = vec![format!(
        "a smaller Δt (solver.dt_s, {} s here)",
        crate::error::number(config.solver.dt_s)
    )];
    for (i, d) in config.damping.iter().enumerate() {
        if let crate::damping::DampingConfig::Coulomb { regularisation, .. } = d {
            tries.push(format!(
                "a larger friction regularisation (damping[{i}].regularisation, {regularisation:e} \
                 here)"
            ));
        }
    }
    if config.solver.newton.method != crate::solver::NewtonMethod::Full {
        tries.push("full Newton (solver.newton.method = \"full\")".to_string());
    }
    let last = tries.pop().unwrap_or_default();
    if tries.is_empty() {
        format!("try {last}")
    } else {
        format!("try {}, or {last}", tries.join(", "))
    }
}

/// Why a case did not complete, in the words of the summary (`summary.json`, `case.failure`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaseFailure {
    /// `failed`, `interrupted` or `observer_failed`.
    pub status: String,
    /// The step that failed (1-based), or the last accepted one when interrupted.
    pub step: usize,
    /// Its time, s.
    pub time_s: f64,
    /// The reason in words (`Newton did not converge in 25 iterations`).
    pub reason: String,
    /// The DOF with the largest |residual| at the last iterate (`node09/theta_y`).
    pub worst_dof: Option<String>,
    /// Its residual, N (N·m for a rotation).
    pub worst_residual: Option<f64>,
    /// What to try, where one is known.
    pub hint: Option<String>,
    /// The file with the flight recorder's residual and increment vectors, if written.
    pub flight_recorder: Option<String>,
}

impl CaseFailure {
    /// The failure of the run of `config` that did not complete (`None` for a completed
    /// run); the hint is the solver's, fitted to the config: a Newton iteration that did not
    /// converge is told to try a smaller Δt (with the run's), full Newton unless the run used
    /// it, and a larger regularisation of each Coulomb friction entry the run has (it named
    /// friction in every run before, with or without friction).
    pub fn of_run(report: &RunReport, config: &crate::config::RunConfig) -> Option<Self> {
        let mut failure = Self::from_report(report)?;
        let not_converged = report
            .failure
            .as_ref()
            .is_some_and(|f| matches!(f.reason, crate::solver::FailureReason::NotConverged(_)));
        if not_converged {
            failure.hint = Some(not_converged_hint(config));
        }
        Some(failure)
    }

    /// The failure of a run that did not complete (`None` for a completed run), with the
    /// solver's own hint.
    pub fn from_report(report: &RunReport) -> Option<Self> {
        if report.status == "completed" {
            return None;
        }
        if let Some(f) = &report.failure {
            return Some(Self {
                status: report.status.clone(),
                step: f.step,
                time_s: f.time,
                reason: f.reason.to_string(),
                worst_dof: f.worst_dof.as_ref().map(|w| w.name.clone()),
                worst_residual: f.worst_dof.as_ref().map(|w| w.residual),
                hint: f.reason.hint().map(str::to_string),
                flight_recorder: None,
            });
        }
        // interrupted, or an observer (a recording) failed: no failing step
        let reason = if report.status == "interrupted" {
            // the table cell already says where: the reason says by what, and what is kept
            "stopped by an interrupt (Ctrl-C, SIGTERM or SIGHUP); every step up to it is \
             recorded and the files are closed"
                .to_string()
        } else {
            report.message.clone()
        };
        Some(Self {
            status: report.status.clone(),
            step: report.steps,
            time_s: report.final_time_s,
            reason,
            worst_dof: None,
            worst_residual: None,
            hint: None,
            flight_recorder: None,
        })
    }

    /// The table cell: `failed at step 12 (t = 0.006 s)`.
    pub fn table_cell(&self) -> String {
        match self.status.as_str() {
            "interrupted" => format!(
                "interrupted after step {} (t = {} s)",
                self.step,
                seconds(self.time_s)
            ),
            "failed" => format!(
                "failed at step {} (t = {} s)",
                self.step,
                seconds(self.time_s)
            ),
            other => format!(
                "{other} at step {} (t = {} s)",
                self.step,
                seconds(self.time_s)
            ),
        }
    }

    /// The one terminal line for case `name`.
    pub fn line(&self, name: &str) -> String {
        let mut line = format!("case {name} {}: {}", self.table_cell(), self.reason);
        if let (Some(dof), Some(r)) = (&self.worst_dof, self.worst_residual) {
            if r.is_finite() && r != 0.0 {
                line.push_str(&format!(
                    "; worst DOF {dof}, residual {r:.3e} {}",
                    crate::dof::force_unit_of(dof)
                ));
            }
        }
        if let Some(hint) = &self.hint {
            line.push_str(&format!("; {hint}"));
        }
        if let Some(path) = &self.flight_recorder {
            line.push_str(&format!("; flight recorder: {path}"));
            // the case's Rerun recording holds the same vectors and opens on them
            let rrd = Path::new(path).with_file_name("run.rrd");
            if rrd.is_file() {
                line.push_str(&format!(
                    " (in the viewer: rerun {}, tab Flight recorder)",
                    rrd.display()
                ));
            }
        }
        line
    }
}

/// Seconds with as many digits as a step needs (0.0005, 0.25, 1.5).
fn seconds(t: f64) -> String {
    let text = format!("{t:.6}");
    let text = text.trim_end_matches('0');
    text.strip_suffix('.').unwrap_or(text).to_string()
}

/// Writes the flight recorder of `failure` to `<dir>/flight_recorder.json`: the DOF names,
/// the failing step's iteration log, and for each of the last K steps (the failing one last)
/// every iteration's residual vector (N, N·m) and increment vector (m, rad).
pub fn write_flight_record(
    dir: &Path,
    failure: &StepFailure,
    dof_names: &[String],
) -> std::io::Result<PathBuf> {
    let path = dir.join("flight_recorder.json");
    let value = serde_json::json!({
        "step": failure.step,
        "time_s": failure.time,
        "reason": failure.reason.to_string(),
        "worst_dof": failure.worst_dof,
        "norms": "residual_norm is ‖R‖∞ (N or N·m); relative_residual is ‖R‖∞ / max(F, F₀); increment_norm is ‖δx‖∞ (m or rad)",
        "iterations": failure.iterations,
        "dof_names": dof_names,
        "steps": failure.flight_record,
    });
    let text = serde_json::to_string(&value).map_err(std::io::Error::other)?;
    std::fs::write(&path, text)?;
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn failure() -> CaseFailure {
        CaseFailure {
            status: "failed".into(),
            step: 12,
            time_s: 0.006,
            reason: "Newton did not converge in 25 iterations".into(),
            worst_dof: Some("node09/theta_y".into()),
            worst_residual: Some(-1.25e5),
            hint: Some("try a smaller Δt".into()),
            flight_recorder: Some("recordings/s/run-0001/c/flight_recorder.json".into()),
        }
    }

    #[test]
    fn one_line_with_everything_a_user_needs() {
        let line = failure().line("coulomb");
        assert_eq!(
            line,
            "case coulomb failed at step 12 (t = 0.006 s): Newton did not converge in 25 iterations; worst DOF node09/theta_y, residual -1.250e5 N·m; try a smaller Δt; flight recorder: recordings/s/run-0001/c/flight_recorder.json"
        );
        assert!(!line.contains('\n'));
        assert_eq!(failure().table_cell(), "failed at step 12 (t = 0.006 s)");
    }

    #[test]
    fn the_line_names_the_recording_that_opens_on_the_flight_recorder() {
        let dir = std::env::temp_dir().join(format!("whipsim-failure-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let json = dir.join("flight_recorder.json");
        let mut f = failure();
        f.flight_recorder = Some(json.display().to_string());
        assert!(!f.line("c").contains("in the viewer"), "no run.rrd yet");
        std::fs::write(dir.join("run.rrd"), b"").unwrap();
        let line = f.line("c");
        assert!(
            line.ends_with(&format!(
                "flight recorder: {} (in the viewer: rerun {}, tab Flight recorder)",
                json.display(),
                dir.join("run.rrd").display()
            )),
            "{line}"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn units_and_times() {
        assert_eq!(crate::dof::force_unit_of("node03/w"), "N");
        assert_eq!(crate::dof::force_unit_of("node03/theta_x"), "N·m");
        assert_eq!(crate::dof::force_unit_of("absorber/x"), "N");
        assert_eq!(seconds(0.0005), "0.0005");
        assert_eq!(seconds(1.5), "1.5");
        assert_eq!(seconds(2.0), "2");
    }
}

#[cfg(test)]
mod hint_tests {
    use super::not_converged_hint;
    use crate::config::RunConfig;

    fn config(extra: &str) -> RunConfig {
        let text = format!(
            "name = \"h\"\n{extra}\n[hull]\npreset = \"default_submarine\"\n[solver]\ndt_s = 5.0e-4\n\
             duration_s = 0.01\n"
        );
        RunConfig::from_toml(&text, "hint.toml").expect("parses")
    }

    #[test]
    fn the_hint_names_what_the_run_has() {
        // no friction: nothing about a regularisation (every hint named one before)
        assert_eq!(
            not_converged_hint(&config("")),
            "try a smaller Δt (solver.dt_s, 0.0005 s here), or full Newton \
             (solver.newton.method = \"full\")"
        );
        let friction = "damping = [{ kind = \"modal\", zeta = 0.01 }, { kind = \"coulomb\", \
                        regularisation = 1.0e-9, joints = [{ element = 8, motion = \"vertical\", \
                        friction = 5.0e7 }] }]";
        assert_eq!(
            not_converged_hint(&config(friction)),
            "try a smaller Δt (solver.dt_s, 0.0005 s here), a larger friction regularisation \
             (damping[1].regularisation, 1e-9 here), or full Newton (solver.newton.method = \
             \"full\")"
        );
        // a run with full Newton already is not told to use it
        let mut full = config("");
        full.solver.newton.method = crate::solver::NewtonMethod::Full;
        assert_eq!(
            not_converged_hint(&full),
            "try a smaller Δt (solver.dt_s, 0.0005 s here)"
        );
    }
}
