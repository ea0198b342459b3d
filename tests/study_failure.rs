//! A study case that fails is told plainly: its summary carries the failing step, the reason,
//! the worst DOF and a hint; the table shows "failed at step N" instead of stale peaks; and
//! `flight_recorder.json` beside its recordings holds the failing step's residual and
//! increment vectors, with no trace settings.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use whipsim::recording::RecordingSettings;
use whipsim::study::cli::table;
use whipsim::study::{run_study, RunOptions, StudyFile};

const STUDY: &str = concat!(
    r#"
[study]
name = "friction_failure"
description = "strong Coulomb friction with a tiny regularisation next to a reference"

"#,
    include_str!("fixtures/sticky_friction.toml"),
    r#"
[[case]]
name = "reference"
description = "no damping"
set = { damping = [] }
"#
);

#[test]
fn a_failing_case_is_told_in_one_line_with_its_flight_record() {
    let root = std::env::temp_dir().join(format!("whipsim-study-failure-{}", std::process::id()));
    let file = StudyFile::from_toml(STUDY, "friction_failure").expect("the study parses");
    let options = RunOptions {
        recording: Some(RecordingSettings::default()),
        root: root.clone(),
        jobs: 1,
        progress: false,
        plots: false,
        only: Vec::new(),
        ..RunOptions::default()
    };
    let (_, outcomes) =
        run_study(&file, &options, Arc::new(AtomicBool::new(false))).expect("the study runs");
    let outcomes: Vec<_> = outcomes
        .into_iter()
        .map(|o| o.expect("both cases start"))
        .collect();
    let case = |name: &str| {
        &outcomes
            .iter()
            .find(|o| o.summary.name == name)
            .expect("the case ran")
            .summary
    };
    let (reference, sticky) = (case("reference"), case("sticky"));
    assert_eq!(reference.status, "completed");
    assert!(reference.failure.is_none());
    assert_eq!(sticky.status, "failed");
    let failure = sticky.failure.as_ref().expect("the failure is summarised");
    let line = failure.line(&sticky.name);
    println!("{line}");
    assert_eq!(failure.step, 1);
    assert!((failure.time_s - 5e-4).abs() < 1e-15);
    assert!(failure.reason.contains("did not converge"), "{line}");
    assert!(failure
        .worst_dof
        .as_deref()
        .is_some_and(|d| d.starts_with("node")));
    assert!(failure.worst_residual.is_some_and(|r| r.abs() > 1.0));
    assert!(failure
        .hint
        .as_deref()
        .is_some_and(|h| h.contains("damping[0].regularisation, 1e-9 here")));
    assert!(!line.contains('\n'));
    assert!(line.starts_with("case sticky failed at step 1 (t = 0.0005 s): "));

    // the table: no peaks for the failed case
    let refs: Vec<_> = outcomes.iter().collect();
    let text = table(&refs);
    println!("{text}");
    let row = text
        .lines()
        .find(|l| l.starts_with("sticky"))
        .expect("a row for the failed case");
    assert!(row.contains("failed at step 1 (t = 0.0005 s)"), "{row}");
    assert!(!row.contains("MN"), "{row}");
    let moment = format!("{:.3}", reference.peak_bending_moment_nm / 1e6);
    assert!(!row.contains(&moment), "{row}");

    // the flight recorder beside the recordings: the failing step's vectors, in full
    let path = failure
        .flight_recorder
        .as_ref()
        .expect("the flight recorder is written");
    assert!(line.contains(path.as_str()));
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).expect("readable")).expect("JSON");
    let n = record["dof_names"].as_array().expect("DOF names").len();
    assert_eq!(n, 120);
    let steps = record["steps"].as_array().expect("steps");
    let last = steps.last().expect("the failing step");
    assert_eq!(last["step"], 1);
    assert_eq!(last["accepted"], false);
    let iterations = last["iterations"].as_array().expect("iterations");
    // the predictor and the 25 iterates of the default limit
    assert_eq!(iterations.len(), 26);
    for it in iterations {
        assert_eq!(it["residual"].as_array().map(Vec::len), Some(n));
        assert_eq!(it["increment"].as_array().map(Vec::len), Some(n));
    }
    // its residual vectors agree with the logged norms
    let logged = record["iterations"].as_array().expect("the iteration log");
    for (it, log) in iterations.iter().zip(logged) {
        let norm = it["residual"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|v| v.as_f64())
            .fold(0.0f64, |m, r| m.max(r.abs()));
        assert_eq!(Some(norm), log["residual_norm"].as_f64());
    }
    std::fs::remove_dir_all(&root).ok();
}

/// A case that fails to start on a write error tells the OS error once: on a full disk the
/// line was `…/config.toml: No space left on device (os error 28): No space left on device
/// (os error 28)`.
#[test]
fn a_case_error_tells_each_cause_once() {
    let os = std::io::Error::from_raw_os_error(28);
    let error = anyhow::Error::new(whipsim::recording::RecordingError::Io {
        path: "/mnt/full/study/run-0001/case/config.toml".into(),
        source: os,
    })
    .context("case `all`");
    let message = whipsim::study::CaseError::of(&error).message;
    assert_eq!(message.matches("os error 28").count(), 1, "{message}");
    assert!(message.starts_with("case `all`: /mnt/full/"), "{message}");
}

/// The study header's numbers are checked with its name: a NaN or negative start of the
/// identification window and a station off any hull used to be taken as they were.
#[test]
fn the_study_headers_numbers_are_refused_naming_the_field() {
    for (line, field) in [
        (
            "identification_start_s = nan",
            "study.identification_start_s",
        ),
        (
            "identification_start_s = -5.0",
            "study.identification_start_s",
        ),
        (
            "velocity_stations_m = [10.0, nan]",
            "study.velocity_stations_m[1]",
        ),
        (
            "velocity_stations_m = [1e300]",
            "study.velocity_stations_m[0]",
        ),
    ] {
        let text = STUDY.replace(
            "name = \"friction_failure\"\n",
            &format!("name = \"friction_failure\"\n{line}\n"),
        );
        let e = StudyFile::from_toml(&text, "header.toml").expect_err(line);
        assert!(e.to_string().contains(&format!("`{field}`")), "{line}: {e}");
    }
}
