//! The per-mode energy ledger on real study cases: for every force component the work booked
//! per mode (plus the devices' own DOF) sums to the ledger's work of that component within
//! 1e-9 relative (P = f·v = Σᵢ (φᵢᵀ f) q̇ᵢ is exact for the complete mass-normalised basis), and a
//! mode that is alone in the motion takes all the work of a damping that does not couple modes.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use whipsim::modal_energy::ModeGroup;
use whipsim::study::{run_case, CaseOutcome, RunOptions, StudyFile};

fn options() -> RunOptions {
    RunOptions {
        recording: None,
        progress: false,
        plots: false,
        jobs: 1,
        ..RunOptions::default()
    }
}

fn check_sums(label: &str, outcome: &CaseOutcome) -> usize {
    let s = &outcome.summary;
    let given = s.work_input_j + s.initial_mechanical_j;
    let mut checked = 0;
    for (split, booked) in s
        .modal_energy
        .components
        .iter()
        .zip(&outcome.report.energy.components)
    {
        assert_eq!(split.name, booked.name, "{label}");
        let per_mode: f64 =
            split.per_mode_j.iter().sum::<f64>() + split.per_group_j[&ModeGroup::Devices];
        let per_group: f64 = split.per_group_j.values().sum();
        let w = booked.absorbed_work_j;
        let scale = w.abs().max(1e-9 * given);
        let error = (per_group - w).abs() / scale;
        println!(
            "{label} {}: ledger {w:.6e} J, modal sum {per_group:.6e} J, relative error {error:.1e}, whipping share {:?}",
            split.name, split.whipping_fraction
        );
        assert!(error < 1e-9, "{label} {}: {per_group} vs {w}", split.name);
        assert!((per_mode - per_group).abs() <= 1e-12 * scale.max(per_group.abs()));
        checked += 1;
    }
    checked
}

/// Every case of the bubble, absorber and sloshing studies (wet basis, devices) and the dry
/// study (dry basis), cut to their first 0.3 s.
#[test]
fn modal_split_sums_to_each_mechanisms_work_on_study_cases() {
    let stop = Arc::new(AtomicBool::new(false));
    let mut checked = 0;
    for study in [
        "bubble_pulse",
        "internal_absorber",
        "sloshing",
        "dry_whipping",
    ] {
        let path = format!("{}/studies/{study}.toml", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("study file");
        let file = StudyFile::from_toml(&text, &path).expect("parses");
        for mut case in file.cases().expect("cases") {
            case.config.solver.duration_s = 0.3;
            let outcome = run_case(study, "none", &file.study, &case, &options(), stop.clone())
                .unwrap_or_else(|e| panic!("{study}/{}: {e}", case.name));
            assert_eq!(outcome.summary.status, "completed");
            let basis = &outcome.summary.modal_energy.basis;
            assert_eq!(
                basis,
                if study == "dry_whipping" {
                    "dry"
                } else {
                    "wet"
                }
            );
            checked += check_sums(&format!("{study}/{}", case.name), &outcome);
        }
    }
    assert!(checked > 40, "{checked}");
}

const DRY_MODAL: &str = r#"
[study]
name = "modal_split_check"
[base]
damping = [{ kind = "modal", zeta = 0.02 }]
[base.hull]
preset = "default_submarine"
[base.solver]
dt_s = 5.0e-4
duration_s = 1.0
[base.initial]
mode = "vertical_2node"
displacement_m = 0.02
"#;

/// A dry hull released in its 2-node vertical mode with modal damping (diagonal in the dry
/// modes): the damping's work is all in `vertical_2node`, to round-off.
#[test]
fn modal_damping_of_a_single_mode_books_all_work_to_that_mode() {
    let file = StudyFile::from_toml(DRY_MODAL, "test").expect("parses");
    let case = &file.cases().expect("cases")[0];
    let stop = Arc::new(AtomicBool::new(false));
    let outcome = run_case("test", "none", &file.study, case, &options(), stop).expect("runs");
    check_sums("dry modal", &outcome);
    let split = &outcome.summary.modal_energy;
    let damping = split
        .components
        .iter()
        .find(|c| c.name == "modal_damping/viscous")
        .expect("the modal damping component");
    let index = split
        .modes
        .iter()
        .position(|m| m.name == "vertical_2node")
        .expect("the 2-node mode");
    let share = damping.per_mode_j[index] / damping.total_j;
    println!(
        "vertical_2node share of the modal damping's work: {share:.12} of {:.6e} J",
        damping.total_j
    );
    assert!(damping.total_j > 0.0);
    assert!((share - 1.0).abs() < 1e-9, "{share}");
    assert!((damping.whipping_fraction.expect("non-zero") - 1.0).abs() < 1e-9);
    let whip = outcome.summary.whipping_dissipated_percent["modal_damping/viscous"];
    let all = outcome.summary.dissipated_percent["modal_damping/viscous"];
    assert!((whip / all - 1.0).abs() < 1e-9, "{whip} vs {all}");
}

/// The axial hydrodynamic loads drive the axial DOF of a straight hull, decoupled from bending
/// but for the strips sampling the bubble flow at their axially displaced positions (a 5e-5
/// effect here). Switching them off (`[hydro] axial_loads = false`) must therefore leave the
/// whipping part of every mechanism unchanged to that level — a leak of axial work into the
/// whipping split would be of the order of the axial work itself (comparable to the whipping
/// energy) — while the axial work vanishes.
#[test]
fn axial_loads_off_leaves_the_whipping_split_unchanged() {
    let path = format!("{}/studies/bubble_pulse.toml", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("study file");
    let file = StudyFile::from_toml(&text, &path).expect("parses");
    let mut case = file
        .cases()
        .expect("cases")
        .into_iter()
        .find(|c| c.name == "hull_modal")
        .expect("the hull_modal case");
    case.config.solver.duration_s = 0.6;
    let stop = Arc::new(AtomicBool::new(false));
    let run = |case: &whipsim::study::Case| {
        run_case(
            "bubble_pulse",
            "none",
            &file.study,
            case,
            &options(),
            stop.clone(),
        )
        .expect("runs")
    };
    let with_axial = run(&case);
    if let Some(h) = case.config.hydro.as_mut() {
        h.axial_loads = false;
    }
    let without = run(&case);
    let whip = |o: &CaseOutcome, name: &str| {
        let c = o
            .summary
            .modal_energy
            .components
            .iter()
            .find(|c| c.name == name)
            .expect("component");
        let w: f64 = c
            .per_group_j
            .iter()
            .filter(|(g, _)| g.is_whipping())
            .map(|(_, v)| v)
            .sum();
        (w, c.per_group_j[&ModeGroup::Axial])
    };
    for name in [
        "modal_damping/viscous",
        "hydro/froude_krylov",
        "hydro/added_mass",
    ] {
        let (w_on, axial_on) = whip(&with_axial, name);
        let (w_off, axial_off) = whip(&without, name);
        println!("{name}: whipping {w_on:.6e} J → {w_off:.6e} J, axial {axial_on:.4e} J → {axial_off:.4e} J");
        assert!(
            (w_on - w_off).abs() <= 1e-3 * w_on.abs().max(1.0),
            "{name}: {w_on} vs {w_off}"
        );
        if name != "modal_damping/viscous" {
            assert_eq!(axial_off, 0.0, "{name}");
        }
    }
    let (_, axial_input) = whip(&with_axial, "hydro/froude_krylov");
    assert!(
        axial_input.abs() > 1e3,
        "the axial FK work is real: {axial_input}"
    );
}
