//! The study probe's memory is bounded: past its capacity it keeps every 2nd, 4th, … step, and
//! what it keeps are exactly the samples of those steps; peaks and envelopes stay those of every
//! step.

use whipsim::config::RunConfig;
use whipsim::modal::ModeKind;
use whipsim::recording::{ModalCoordinate, Recorder, RecordingContext, RecordingSettings};
use whipsim::scenario::Scenario;
use whipsim::study::{Histories, StudyProbe};

const DRY: &str = r#"
name = "probe_memory"
damping = [{ kind = "modal", zeta = 0.02 }]
[hull]
preset = "default_submarine"
[solver]
dt_s = 5.0e-4
duration_s = 1.0
[initial]
mode = "vertical_2node"
displacement_m = 0.02
"#;

/// Runs the dry case with a probe of `capacity` samples (default when `None`), fed by an
/// unrecorded recorder as in a study run at `--record none`.
fn run(capacity: Option<usize>) -> (Histories, usize) {
    let config = RunConfig::from_toml(DRY, "test").unwrap();
    let steps = config.solver.steps();
    let scenario = Scenario::build(config).unwrap();
    let total = scenario.system.dimension();
    let mass = scenario.hull.mass().to_dense();
    let mode = scenario
        .dry_modes
        .find(ModeKind::Vertical, 0)
        .unwrap()
        .clone();
    let coordinate = ModalCoordinate::from_mode("vertical_2node", &mode, &mass, total);
    let hull = scenario.hull.clone();
    let nodes = vec![0, hull.midship_node(), hull.node_count() - 1];
    let (mut analysis, hull, _, _) = scenario.into_analysis().unwrap();
    let mut probe = StudyProbe::new(&hull, vec![coordinate.name.clone()], nodes);
    if let Some(c) = capacity {
        probe = probe.with_capacity(c);
    }
    let histories = probe.histories();
    let section_hull = hull.clone();
    let context = RecordingContext::new("probe_memory", "test")
        .with_hull(hull.node_x().iter().map(|&x| [x, 0.0, 0.0]).collect())
        .with_section_loads(Box::new(move |x: &[f64]| section_hull.section_loads(x)))
        .with_modal_coordinate(coordinate);
    let mut recorder = Recorder::to_files(RecordingSettings::default(), context, None, None)
        .unwrap()
        .without_summary()
        .with_sink(Box::new(probe));
    let report = analysis.run(steps, &mut recorder);
    assert_eq!(report.status, "completed");
    drop(recorder);
    let histories = std::mem::take(&mut *histories.lock().unwrap());
    (histories, steps)
}

#[test]
fn a_bounded_probe_keeps_exact_samples_of_every_stride_th_step_and_exact_peaks() {
    let (full, steps) = run(None);
    assert_eq!(full.stride_steps, 1);
    assert_eq!(full.time_s.len(), steps + 1, "below the bound: every step");
    let (small, _) = run(Some(256));
    // 2001 samples into at most 256: stride 8 or 16
    assert!(small.time_s.len() <= 256, "{}", small.time_s.len());
    assert!(small.stride_steps.is_power_of_two() && small.stride_steps >= 8);
    let stride = small.stride_steps;
    assert_eq!(small.time_s.len(), steps / stride + 1);
    let sampled = |v: &[f64]| -> Vec<f64> { v.iter().step_by(stride).copied().collect() };
    // bit-identical samples of the kept steps, in every series
    assert_eq!(small.time_s, sampled(&full.time_s));
    assert_eq!(small.modal[0], sampled(&full.modal[0]));
    assert_eq!(
        small.midship_vertical_moment_nm,
        sampled(&full.midship_vertical_moment_nm)
    );
    for (a, b) in small.stations.iter().zip(&full.stations) {
        assert_eq!(
            a.vertical_velocity_m_per_s,
            sampled(&b.vertical_velocity_m_per_s)
        );
        assert_eq!(a.lateral_shear_force_n, sampled(&b.lateral_shear_force_n));
    }
    for (a, b) in small.energy_j.iter().zip(&full.energy_j) {
        assert_eq!(*a, sampled(b));
    }
    // peaks and envelopes over every step, whatever was kept
    let peak = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert_eq!(
        full.peak_midship_vertical_moment_nm,
        peak(&full.midship_vertical_moment_nm)
    );
    assert!(full.peak_midship_vertical_moment_nm > 0.0);
    assert_eq!(
        small.peak_midship_vertical_moment_nm,
        full.peak_midship_vertical_moment_nm
    );
    assert_eq!(
        small.peak_midship_lateral_moment_nm,
        full.peak_midship_lateral_moment_nm
    );
    assert_eq!(
        small.peak_vertical_velocity_m_per_s,
        full.peak_vertical_velocity_m_per_s
    );
    for (k, v) in full.vertical_velocity_m_per_s.iter().enumerate() {
        assert_eq!(full.peak_vertical_velocity_m_per_s[k], peak(v));
    }
    assert_eq!(
        small.vertical_moment_envelope_nm,
        full.vertical_moment_envelope_nm
    );
}
