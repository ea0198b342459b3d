//! Proportional damping anchored at a wet or a dry mode: `mode = "wet:vertical_2node"`.
//!
//! C = β K is diagonal in the wet modes as well as in the dry ones (both diagonalise K), so a
//! wet mode i decays at exactly ζᵢ = β ωᵢ,wet / 2: anchored at the wet 2-node mode with ζ the
//! wet 2-node mode decays at ζ; anchored at the dry one it decays at ζ f_wet/f_dry. Both are
//! checked by identifying the decay of a hull in water released in its 2-node shape.

use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use whipsim::config::RunConfig;
use whipsim::damping::{AnchorMode, ModeBasis};
use whipsim::scenario::Scenario;
use whipsim::study::{run_case, RunOptions, StudyFile};

fn study(anchor: &str) -> String {
    format!(
        r#"
[study]
name = "anchor_check"
[base]
damping = [{{ kind = "stiffness_proportional", zeta = 0.015, mode = "{anchor}" }}]
[base.hull]
preset = "default_submarine"
[base.environment]
hull_axis_depth_m = 50.0
[base.hydro]
added_mass = {{ model = "constant", coefficient = 1.0 }}
drag = {{ model = "off" }}
[base.solver]
dt_s = 5.0e-4
duration_s = 3.0
[base.initial]
mode = "vertical_2node"
displacement_m = 0.02
"#
    )
}

fn identified_zeta(anchor: &str) -> (f64, f64, Vec<String>) {
    let file = StudyFile::from_toml(&study(anchor), "test").expect("parses");
    let case = &file.cases().expect("cases")[0];
    let options = RunOptions {
        recording: None,
        progress: false,
        plots: false,
        jobs: 1,
        ..RunOptions::default()
    };
    let stop = Arc::new(AtomicBool::new(false));
    let outcome = run_case("test", "none", &file.study, case, &options, stop).expect("runs");
    let id = &outcome.summary.identification[0];
    assert_eq!(id.mode, "vertical_2node");
    (
        id.zeta_envelope.expect("identified"),
        id.eigen_frequency_hz,
        outcome.summary.notes.clone(),
    )
}

#[test]
fn wet_and_dry_anchors_give_the_predicted_wet_damping() {
    let (wet_zeta, f_wet, notes) = identified_zeta("wet:vertical_2node");
    let (dry_zeta, _, dry_notes) = identified_zeta("vertical_2node");
    let config = RunConfig::from_toml(
        "[hull]\npreset = \"default_submarine\"\n[solver]\ndt_s = 5e-4\nduration_s = 0.1\n",
        "dry",
    )
    .expect("parses");
    let f_dry = Scenario::build(config)
        .expect("builds")
        .dry_modes
        .find(whipsim::modal::ModeKind::Vertical, 0)
        .expect("2-node")
        .frequency_hz;
    let expected_dry_anchor = 0.015 * f_wet / f_dry;
    println!(
        "wet anchor: ζ_wet {:.4} % (expected 1.5 %); dry anchor: ζ_wet {:.4} % (expected {:.4} % = 1.5 % × {f_wet:.4}/{f_dry:.4} Hz)",
        100.0 * wet_zeta,
        100.0 * dry_zeta,
        100.0 * expected_dry_anchor
    );
    assert!((wet_zeta - 0.015).abs() < 3e-4, "{wet_zeta}");
    assert!((dry_zeta - expected_dry_anchor).abs() < 3e-4, "{dry_zeta}");
    // the notes give the resolved β and the ζ at the dry and wet frequencies
    for n in notes
        .iter()
        .chain(&dry_notes)
        .filter(|n| n.contains("resolved"))
    {
        println!("note: {n}");
    }
    let note = notes
        .iter()
        .find(|n| n.contains("wet:vertical_2node resolved to β"))
        .expect("the resolved β is noted");
    assert!(note.contains("wet 2.4953 Hz: ζ = 1.5000 %"), "{note}");
    let beta = 2.0 * 0.015 / (2.0 * std::f64::consts::PI * f_wet);
    assert!(note.contains(&format!("β = {beta:.6e} s")), "{note}");
    assert!(dry_notes
        .iter()
        .any(|n| n.contains("vertical_2node resolved to β")
            && n.contains("dry 3.5057 Hz: ζ = 1.5000 %")));
}

#[test]
fn anchor_names_parse_and_bad_ones_are_refused_by_field() {
    let wet: AnchorMode = "wet:lateral_3node".parse().expect("parses");
    assert_eq!(wet.basis, ModeBasis::Wet);
    assert_eq!(wet.to_string(), "wet:lateral_3node");
    let dry: AnchorMode = "dry:vertical_2node".parse().expect("parses");
    assert_eq!(dry.basis, ModeBasis::Dry);
    assert_eq!(dry.to_string(), "vertical_2node");
    let e = "moist:vertical_2node".parse::<AnchorMode>().unwrap_err();
    assert!(e.contains("moist"), "{e}");
    // a wet anchor on a dry hull names the field and the reason
    let dry_hull = r#"
[hull]
preset = "default_submarine"
[[damping]]
kind = "rayleigh"
zeta = 0.01
mode_b = "wet:vertical_3node"
[solver]
dt_s = 5e-4
duration_s = 0.1
"#;
    let config = RunConfig::from_toml(dry_hull, "dry").expect("parses");
    let e = Scenario::build(config).err().expect("refused").to_string();
    println!("{e}");
    assert!(e.contains("damping[0].mode_b"), "{e}");
    assert!(e.contains("wet anchor needs the water"), "{e}");
}
