//! One error type for refused fields: every module's refusal reaches the user with the field's
//! full path in the file (`bubble.mass_kg`, `internal.sprung_masses[0].mass_kg`,
//! `case[2].set.damping[0].zeta`), its value and the reason.

use whipsim::config::RunConfig;
use whipsim::scenario::{Scenario, SetupError};
use whipsim::study::StudyFile;

/// A small wet hull with a charge below it and one sprung mass inside.
const WET: &str = concat!(
    r#"
name = "wet"
[hull]
beam_theory = "euler_bernoulli"
"#,
    include_str!("fixtures/uniform_hull.toml"),
    r#"[environment]
hull_axis_depth_m = 50.0
[hydro]
density_kg_m3 = 1025.0
[bubble]
charge = "TNT"
mass_kg = 100.0
depth_m = 75.0
x_m = 35.0
[[internal.sprung_masses]]
name = "engine"
node = 3
mass_kg = 20000.0
frequency_hz = 8.0
"#
);

/// The refusal of `text` (a panic or a successful build fails the test).
fn refusal(text: &str) -> (String, Option<String>) {
    let config = RunConfig::from_toml(text, "test.toml").expect("parses");
    match Scenario::build(config) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => {
            let path = match &e {
                SetupError::Config(c) => c.invalid_field().map(|f| f.path.clone()),
                _ => None,
            };
            println!("refused: {e}");
            (e.to_string(), path)
        }
    }
}

#[test]
fn the_wet_base_builds() {
    let config = RunConfig::from_toml(WET, "test.toml").expect("parses");
    Scenario::build(config).expect("builds");
}

#[test]
fn every_module_names_the_full_path() {
    let cases = [
        ("mass_kg = 100.0", "mass_kg = -1.0", "bubble.mass_kg", "-1"),
        (
            "density_kg_m3 = 1025.0",
            "density_kg_m3 = -1.0",
            "hydro.density_kg_m3",
            "-1",
        ),
        (
            "mass_kg = 20000.0",
            "mass_kg = -5.0",
            "internal.sprung_masses[0].mass_kg",
            "-5",
        ),
        (
            "frequency_hz = 8.0",
            "frequency_hz = 8.0\nstiffness_n_per_m = 1.0",
            "internal.sprung_masses[0].frequency_hz",
            "Some(8.0)",
        ),
        // the hull envelope the bubble is checked against comes from [environment]
        (
            "hull_axis_depth_m = 50.0",
            "hull_axis_depth_m = 3.0",
            "environment.hull_axis_depth_m",
            "3",
        ),
        // a structural step far too coarse for the bubble minimum is the solver's dt
        (
            "dt_s = 1.0e-3\nduration_s = 0.01",
            "dt_s = 0.05\nduration_s = 1.0",
            "solver.dt_s",
            "0.05",
        ),
        // values past any charge, sea or water: a typo, not a run (1e200 as the added-mass
        // coefficient ran to the end; 1e7 m deep was refused by `bubble.initial_radius_m`)
        (
            "mass_kg = 100.0",
            "mass_kg = 1.0e12",
            "bubble.mass_kg",
            "1000000000000",
        ),
        (
            "depth_m = 75.0",
            "depth_m = 1.0e7",
            "bubble.depth_m",
            "10000000",
        ),
        (
            "density_kg_m3 = 1025.0",
            "density_kg_m3 = 1.0e9",
            "hydro.density_kg_m3",
            "1000000000",
        ),
        (
            "density_kg_m3 = 1025.0",
            "density_kg_m3 = 1025.0\nadded_mass = { model = \"constant\", coefficient = 1.0e200 }",
            "hydro.added_mass.coefficient",
            "1e200",
        ),
        // a percentage written where the fraction belongs: ζ = 1.5 meant 1.5 % and ran, as
        // 150 % of critical, to the end (so did η = 5 and a mount's ζ = 2)
        (
            "name = \"wet\"",
            "name = \"wet\"\ndamping = [{ kind = \"modal\", zeta = 1.5 }]",
            "damping[0].zeta",
            "1.5",
        ),
        (
            "name = \"wet\"",
            "name = \"wet\"\ndamping = [{ kind = \"rayleigh\", zeta = 1.0 }]",
            "damping[0].zeta",
            "1",
        ),
        (
            "name = \"wet\"",
            "name = \"wet\"\ndamping = [{ kind = \"hysteretic\", loss_factor = 5.0 }]",
            "damping[0].loss_factor",
            "5",
        ),
        (
            "frequency_hz = 8.0",
            "frequency_hz = 8.0\ndamping_ratio = 2.0",
            "internal.sprung_masses[0].damping_ratio",
            "2",
        ),
        // a load that starts after the run's end (10 ms) never acts: the run finished with
        // every response at zero
        (
            "x_m = 35.0",
            "x_m = 35.0\ndetonation_time_s = 0.5",
            "bubble.detonation_time_s",
            "0.5",
        ),
        (
            "frequency_hz = 8.0",
            "frequency_hz = 8.0\n[[impulse]]\nnode = 3\ndof = \"w\"\npeak_force_n = 1.0e6\n\
             duration_s = 0.001\nstart_s = 0.01",
            "impulse[0].start_s",
            "0.01",
        ),
        // a device outside the hull: 100 m below its node, or a tank longer than the hull (both
        // ran); a full tank, sloshed against its roof
        (
            "mass_kg = 20000.0",
            "mass_kg = 20000.0\narm_m = [0.0, 0.0, -100.0]",
            "internal.sprung_masses[0].arm_m",
            "[0, 0, -100]",
        ),
        (
            "frequency_hz = 8.0",
            concat!(
                "frequency_hz = 8.0\n[[internal.tanks]]\nname = \"t\"\nnode = 3\n",
                "bottom_centre_arm_m = [0.0, 0.0, -2.5]\nlength_m = 200.0\nbreadth_m = 3.0\n",
                "height_m = 3.0\nliquid_depth_m = 1.5"
            ),
            "internal.tanks[0].bottom_centre_arm_m",
            "[0, 0, -2.5]",
        ),
        (
            "frequency_hz = 8.0",
            concat!(
                "frequency_hz = 8.0\n[[internal.tanks]]\nname = \"t\"\nnode = 3\n",
                "bottom_centre_arm_m = [0.0, 0.0, -2.5]\nlength_m = 4.0\nbreadth_m = 3.0\n",
                "height_m = 3.0\nliquid_depth_m = 3.0"
            ),
            "internal.tanks[0].liquid_depth_m",
            "3",
        ),
        // a model name given twice: a device named after the hull or the hydro model, two
        // damping entries of one kind (exit status 1, "model `hull`: two models have this
        // name", no field named)
        (
            "name = \"engine\"",
            "name = \"hull\"",
            "internal.sprung_masses[0].name",
            "`hull`",
        ),
        (
            "name = \"engine\"",
            "name = \"hydro\"",
            "internal.sprung_masses[0].name",
            "`hydro`",
        ),
        (
            "name = \"wet\"",
            "name = \"wet\"\ndamping = [{ kind = \"modal\", zeta = 0.01 }, { kind = \"modal\", zeta = 0.02 }]",
            "damping[1]",
            "`modal_damping`",
        ),
        // a tank, the last kind of device, named after the hull: the path is the tank's, found
        // by the order the models are pushed in
        (
            "frequency_hz = 8.0",
            concat!(
                "frequency_hz = 8.0\n[[internal.tanks]]\nname = \"hull\"\nnode = 3\n",
                "bottom_centre_arm_m = [0.0, 0.0, -2.5]\nlength_m = 4.0\nbreadth_m = 3.0\n",
                "height_m = 3.0\nliquid_depth_m = 1.5"
            ),
            "internal.tanks[0].name",
            "`hull`",
        ),
        // a charge 1 m below the axis of a 7 m hull is inside it
        (
            "depth_m = 75.0",
            "depth_m = 51.0",
            "bubble.(x_m, y_m, depth_m)",
            "(35, 0, 51)",
        ),
    ];
    for (from, to, path, value) in cases {
        let text = WET.replace(from, to);
        let (message, found) = refusal(&text);
        assert_eq!(found.as_deref(), Some(path), "{message}");
        assert!(
            message.contains(&format!("`{path}` = {value}")),
            "the message does not name `{path}` = {value}: {message}"
        );
    }
}

/// A device stiffer than the hull under a conditionally stable Newmark scheme: the stability
/// check saw the hull's modes only, so a 10 kHz mount with Fox–Goodwin (β = 1/12, Δt·ω = 63 against
/// Ω_crit = 2.45) ran; it is refused at `solver.dt_s`, naming the device.
#[test]
fn a_device_stiffer_than_the_step_allows_is_refused_naming_it() {
    let text = WET
        .replace(
            "duration_s = 0.01",
            "duration_s = 0.01\nbeta = 0.0833333333",
        )
        .replace("frequency_hz = 8.0", "frequency_hz = 1.0e4");
    let (message, path) = refusal(&text);
    assert_eq!(path.as_deref(), Some("solver.dt_s"), "{message}");
    assert!(
        message.contains("unstable")
            && message.contains("(ω_max of device `engine` on a fixed base)"),
        "{message}"
    );
    // a soft mount under the same scheme is the hull's case: it builds
    let soft = WET.replace(
        "duration_s = 0.01",
        "duration_s = 0.01\nbeta = 0.0833333333",
    );
    let config = RunConfig::from_toml(&soft, "soft.toml").expect("parses");
    if let Err(e) = Scenario::build(config) {
        panic!("a soft mount under the same scheme is refused: {e}");
    }
}

const STUDY: &str = r#"
[study]
name = "paths"
[base]
[base.hull.uniform]
length_m = 70.0
elements = 4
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
dt_s = 1.0e-3
duration_s = 0.01
[[case]]
name = "a"
[[case]]
name = "b"
set = { solver = { dt_s = 2.0e-3 } }
[[case]]
name = "c"
set = { damping = [{ kind = "modal", zeta = -0.1 }] }
"#;

#[test]
fn a_study_case_names_where_the_field_was_written() {
    let file = StudyFile::from_toml(STUDY, "paths.toml").expect("parses");
    let cases = file.cases().expect("the cases resolve");
    // the damping is checked against the built hull: when the case is set up
    let case = &cases[2];
    let e = Scenario::build(case.config.clone())
        .map_err(|e| case.locate_setup_error(e))
        .err()
        .expect("case c is refused");
    println!("refused: {e}");
    let field = match &e {
        SetupError::Config(c) => c.invalid_field().expect("an invalid field").clone(),
        other => panic!("not a config error: {other}"),
    };
    assert_eq!(field.path, "case[2].set.damping[0].zeta");
    assert_eq!(field.value, "-0.1");
    assert!(e
        .to_string()
        .contains("`case[2].set.damping[0].zeta` = -0.1"));
    // case b's own dt is named in its set
    let refused_dt = STUDY.replace("dt_s = 2.0e-3", "dt_s = 0.0");
    let e = StudyFile::from_toml(&refused_dt, "paths.toml")
        .expect("parses")
        .cases()
        .expect_err("case b is refused");
    assert_eq!(
        e.invalid_field().map(|f| f.path.as_str()),
        Some("case[1].set.solver.dt_s")
    );
    // a bad value in the base is named there
    let bad_base = STUDY
        .replace("dt_s = 1.0e-3", "dt_s = -1.0e-3")
        .replace("zeta = -0.1", "zeta = 0.1")
        .replace("set = { solver = { dt_s = 2.0e-3 } }", "");
    let e = StudyFile::from_toml(&bad_base, "paths.toml")
        .expect("parses")
        .cases()
        .expect_err("the base is refused");
    assert_eq!(
        e.invalid_field().map(|f| f.path.as_str()),
        Some("base.solver.dt_s")
    );
}

/// A typo or a wrong type in `[base]` or a case's `set` is found when the case's merged config
/// is parsed; the message used to quote a line and column of that merged document (`line 23
/// | [solvr]`), which is not the user's file. It names the key's path where it was written.
#[test]
fn a_study_parse_error_names_the_path_where_it_was_written_not_a_merged_line() {
    for (from, to, path) in [
        ("[base.solver]", "[base.solvr]", "`base.solvr`"),
        ("dt_s = 1.0e-3", "dts = 1.0e-3", "`base.solver.dts`"),
        ("dt_s = 1.0e-3", "dt_s = \"fast\"", "`base.solver.dt_s`"),
        (
            "set = { solver = { dt_s = 2.0e-3 } }",
            "set = { solver = { dt_s = 2.0e-3, gama = 0.5 } }",
            "`case[1].set.solver.gama`",
        ),
        ("zeta = -0.1 }", "zetta = 0.1 }", "`case[2].set.damping[0]`"),
        (
            "set = { damping = [{ kind = \"modal\", zeta = -0.1 }] }",
            "set = { damping = \"modal\" }",
            "`case[2].set.damping`",
        ),
    ] {
        assert!(STUDY.contains(from), "{from}");
        let text = STUDY.replacen(from, to, 1);
        let e = StudyFile::from_toml(&text, "paths.toml")
            .expect("the study file parses")
            .cases()
            .expect_err(to)
            .to_string();
        assert!(e.contains(path), "{to}: {path} not named: {e}");
        assert!(!e.contains("line "), "{to}: a merged line is quoted: {e}");
    }
}
