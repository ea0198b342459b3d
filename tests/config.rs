//! Acceptance tests of the run config: the shipped studies parse and build, the resolved config
//! round-trips through TOML, and bad input (non-positive or non-finite lengths, masses,
//! stiffnesses, an unknown field, fewer than two stations, a bad time step, …) is refused with
//! the field, the value and the reason — never a panic.

use std::panic::{catch_unwind, AssertUnwindSafe};
use whipsim::config::RunConfig;
use whipsim::scenario::Scenario;

/// A valid run on a uniform hull; the tests below break one line at a time.
const BASE: &str = concat!(
    r#"
name = "base"

[hull]
beam_theory = "euler_bernoulli"

"#,
    include_str!("fixtures/uniform_hull.toml"),
    r#"
[[damping]]
kind = "modal"
zeta = 0.02

[[damping]]
kind = "coulomb"
joints = [{ element = 2, motion = "vertical", friction = 1.0e5 }]

[initial]
mode = "vertical_2node"
displacement_m = 0.01

[[impulse]]
node = 3
dof = "w"
peak_force_n = 1.0e5
duration_s = 0.002
"#
);

/// Builds the scenario from `text`; returns the error message, or `None` if it builds.
/// A panic fails the test with the offending text.
fn outcome(text: &str) -> Option<String> {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let config = RunConfig::from_toml(text, "test.toml").map_err(|e| e.to_string())?;
        Scenario::build(config)
            .map(|_| ())
            .map_err(|e| e.to_string())
    }));
    match result {
        Ok(Ok(())) => None,
        Ok(Err(message)) => Some(message),
        Err(_) => panic!("the config panicked instead of being refused:\n{text}"),
    }
}

/// `BASE` with the line starting with `key =` (first occurrence after `section`) replaced.
fn with_line(section: &str, key: &str, replacement: &str) -> String {
    let mut in_section = section.is_empty();
    let mut done = false;
    BASE.lines()
        .map(|line| {
            if line.trim_start().starts_with('[') {
                in_section = line.trim() == section;
            }
            if in_section && !done && line.trim_start().starts_with(&format!("{key} =")) {
                done = true;
                replacement.to_string()
            } else {
                line.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn assert_refused(text: &str, needles: &[&str]) -> String {
    let message = outcome(text).unwrap_or_else(|| panic!("accepted:\n{text}"));
    for needle in needles {
        assert!(
            message.contains(needle),
            "the message does not name `{needle}`: {message}"
        );
    }
    message
}

#[test]
fn the_base_config_and_the_shipped_studies_build() {
    assert_eq!(outcome(BASE), None);
    let path = format!("{}/studies/uniform_beam.toml", env!("CARGO_MANIFEST_DIR"));
    let config = RunConfig::from_file(std::path::Path::new(&path)).expect("the config parses");
    let again = RunConfig::from_toml(&config.to_toml(), "resolved").expect("round trip");
    assert_eq!(again, config);
    Scenario::build(config).expect("the validation case builds");
    // every case of every shipped study resolves, round-trips and builds
    for study in [
        "dry_whipping",
        "wet_whipping",
        "bubble_pulse",
        "internal_absorber",
        "sloshing",
    ] {
        let path = format!("{}/studies/{study}.toml", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).expect("the study file is there");
        let file = whipsim::study::StudyFile::from_toml(&text, &path).expect("the study parses");
        let cases = file.cases().expect("the cases resolve");
        assert!(!cases.is_empty(), "{study}");
        for case in cases {
            let again =
                RunConfig::from_toml(&case.config.to_toml(), "resolved").expect("round trip");
            assert_eq!(again, case.config, "{study}/{}", case.name);
            if let Err(e) = Scenario::build(case.config) {
                panic!("{study}/{} does not build: {e}", case.name);
            }
        }
    }
}

/// Newton tolerances are relative: one of 1 or more lets every step "converge" at its
/// predictor, so it is refused, naming the field; just below 1 is accepted.
#[test]
fn newton_tolerances_of_one_or_more_are_refused() {
    for key in ["residual_tolerance", "increment_tolerance"] {
        let section = format!("\n[solver.newton]\n{key} = ");
        for value in ["1.0", "1e300"] {
            let text = format!("{BASE}{section}{value}\n");
            assert_refused(&text, &[&format!("solver.newton.{key}"), "must be below 1"]);
        }
        assert_eq!(
            outcome(&format!("{BASE}{section}0.5\n")),
            None,
            "{key} = 0.5"
        );
    }
}

/// Non-positive and non-finite lengths, masses and stiffnesses are refused, naming the field,
/// the value and the reason.
#[test]
fn non_positive_and_non_finite_properties_are_refused() {
    let s = "[hull.uniform]";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            with_line(s, "length_m", "length_m = -70.0"),
            vec!["hull.uniform.length_m", "-70", "greater than zero"],
        ),
        (
            with_line(s, "length_m", "length_m = 0.0"),
            vec!["hull.uniform.length_m", "= 0", "greater than zero"],
        ),
        (
            with_line(
                s,
                "mass_per_length_kg_per_m",
                "mass_per_length_kg_per_m = 0.0",
            ),
            vec!["hull.uniform.mass_per_length_kg_per_m", "greater than zero"],
        ),
        (
            with_line(
                s,
                "mass_per_length_kg_per_m",
                "mass_per_length_kg_per_m = -1.0",
            ),
            vec![
                "hull.uniform.mass_per_length_kg_per_m",
                "-1",
                "greater than zero",
            ],
        ),
        (
            with_line(s, "youngs_modulus_pa", "youngs_modulus_pa = -210.0e9"),
            vec![
                "hull.uniform.youngs_modulus_pa",
                "-210000000000",
                "greater than zero",
            ],
        ),
        (
            with_line(s, "second_moment_y_m4", "second_moment_y_m4 = 0.0"),
            vec!["hull.uniform.second_moment_y_m4", "greater than zero"],
        ),
        (
            with_line(s, "second_moment_z_m4", "second_moment_z_m4 = nan"),
            vec!["hull.uniform.second_moment_z_m4", "NaN", "finite"],
        ),
        (
            with_line(s, "youngs_modulus_pa", "youngs_modulus_pa = inf"),
            vec!["hull.uniform.youngs_modulus_pa", "inf", "finite"],
        ),
        (
            with_line(s, "length_m", "length_m = -inf"),
            vec!["hull.uniform.length_m", "-inf", "finite"],
        ),
        (
            with_line(s, "elements", "elements = 0"),
            vec!["hull.uniform.elements", "= 0", "at least one element"],
        ),
        (
            format!("{BASE}\n").replace(
                "outer_diameter_m = 7.0",
                "outer_diameter_m = 7.0\nshear_area_y_m2 = 0.0",
            ),
            vec!["hull.uniform.shear_area_y_m2", "greater than zero"],
        ),
    ];
    for (text, needles) in &cases {
        let message = assert_refused(text, needles);
        println!("refused: {message}");
    }
}

/// Unknown fields, wrong types and unknown variants are parse errors that name the field.
#[test]
fn unknown_fields_and_wrong_types_are_refused() {
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            with_line("[hull.uniform]", "length_m", "lenght_m = 70.0"),
            vec!["lenght_m", "unknown field"],
        ),
        (
            format!("{BASE}\ncolour = \"red\"\n")
                .replace("name = \"base\"", "name = \"base\"\ncolour = \"red\""),
            vec!["colour", "unknown field"],
        ),
        (
            with_line("[solver]", "dt_s", "dt_s = \"fast\""),
            vec!["dt_s", "test.toml"],
        ),
        (
            with_line("[hull.uniform]", "elements", "elements = -3"),
            vec!["elements", "test.toml"],
        ),
        (
            BASE.replace("kind = \"modal\"", "kind = \"magic\""),
            vec!["magic", "unknown variant"],
        ),
        (
            BASE.replace("mode = \"vertical_2node\"", "mode = \"vertical_1node\""),
            vec!["vertical_1node", "not a mode name"],
        ),
    ];
    for (text, needles) in &cases {
        let message = assert_refused(text, needles);
        println!("refused: {message}");
    }
}

/// Station lists: fewer than two stations, stations out of order or 1 nm apart, a bad property
/// of one station, more than one hull description, none.
#[test]
fn bad_station_lists_are_refused() {
    let station = |x: &str, mass: &str| {
        format!(
            "[[hull.stations]]\nx_m = {x}\nyoungs_modulus_pa = 2.1e11\nshear_modulus_pa = 8.08e10\narea_m2 = 0.77\nsecond_moment_y_m4 = 4.7\nsecond_moment_z_m4 = 4.7\ntorsion_constant_m4 = 9.4\nmass_per_length_kg_per_m = {mass}\npolar_inertia_per_length_kg_m = 4.8e5\nouter_diameter_m = 7.0\n"
        )
    };
    let header = "[solver]\ndt_s = 1.0e-3\nduration_s = 0.01\n\n[hull]\n";
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            format!("{header}{}", station("0.0", "39447.0")),
            vec!["hull.stations", "1 station", "at least two stations"],
        ),
        (
            format!("{header}stations = []\n"),
            vec!["hull.stations", "0 station", "at least two stations"],
        ),
        (
            format!(
                "{header}{}{}{}",
                station("0.0", "39447.0"),
                station("10.0", "39447.0"),
                station("5.0", "39447.0")
            ),
            vec!["hull.stations[2].x_m", "5", "increasing x"],
        ),
        // a station 1 nm from the one before it (a 70 m hull failed to converge at step 2)
        (
            format!(
                "{header}{}{}{}",
                station("0.0", "39447.0"),
                station("1.0e-9", "39447.0"),
                station("70.0", "39447.0")
            ),
            vec![
                "hull.stations[1].x_m",
                "element 0 (stations 0 to 1) is 1e-9 m long",
                "written twice, or a typo",
            ],
        ),
        (
            format!(
                "{header}{}{}",
                station("0.0", "39447.0"),
                station("10.0", "-1.0")
            ),
            vec![
                "hull.stations[1].mass_per_length_kg_per_m",
                "-1",
                "greater than zero",
            ],
        ),
        (
            format!(
                "{header}{}{}",
                station("0.0", "39447.0"),
                station("nan", "1.0")
            ),
            vec!["hull.stations[1].x_m", "NaN", "finite"],
        ),
        (
            BASE.replace("[hull]\n", "[hull]\npreset = \"default_submarine\"\n"),
            vec!["hull", "2 descriptions", "exactly one"],
        ),
        (
            format!("{header}beam_theory = \"timoshenko\"\n"),
            vec!["hull", "0 descriptions", "exactly one"],
        ),
    ];
    for (text, needles) in &cases {
        let message = assert_refused(text, needles);
        println!("refused: {message}");
    }
}

/// Solver, damping, initial-condition and load values outside their ranges.
#[test]
fn bad_solver_damping_and_load_values_are_refused() {
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            with_line("[solver]", "dt_s", "dt_s = 0.0"),
            vec!["solver.dt_s", "= 0", "greater than zero"],
        ),
        (
            with_line("[solver]", "dt_s", "dt_s = -1.0e-3"),
            vec!["solver.dt_s", "-0.001", "greater than zero"],
        ),
        // a huge number is written as 1e300, not three hundred digits
        (
            with_line("[solver]", "dt_s", "dt_s = 1e300"),
            vec!["`solver.dt_s` = 1e300: must not exceed"],
        ),
        (
            with_line("[solver]", "dt_s", "dt_s = nan"),
            vec!["solver.dt_s", "NaN", "finite"],
        ),
        (
            with_line("[solver]", "duration_s", "duration_s = -1.0"),
            vec!["solver.duration_s", "-1", "greater than zero"],
        ),
        (
            with_line("[solver]", "duration_s", "duration_s = 1.0e9"),
            vec!["solver.duration_s", "1000000000", "more than 5e7"],
        ),
        (
            BASE.replace("duration_s = 0.01", "duration_s = 0.01\ngamma = 0.4"),
            vec!["solver.gamma", "0.4", "γ < ½"],
        ),
        (
            BASE.replace(
                "duration_s = 0.01",
                "duration_s = 0.01\n[solver.newton]\nmax_iterations = 0",
            ),
            vec!["solver.newton.max_iterations", "= 0", "at least one"],
        ),
        // 100 000 iterations of a diverging step took 7 s and 2 GB (the flight recorder keeps
        // every iteration's vectors); a million would have exhausted the memory
        (
            BASE.replace(
                "duration_s = 0.01",
                "duration_s = 0.01\n[solver.newton]\nmax_iterations = 100000",
            ),
            vec!["solver.newton.max_iterations", "= 100000", "at most 1000"],
        ),
        (
            BASE.replace(
                "duration_s = 0.01",
                "duration_s = 0.01\n[solver.newton]\nmax_backtracks = 1000000",
            ),
            vec!["solver.newton.max_backtracks", "= 1000000", "at most 60"],
        ),
        // 200 000 impulses (a 13.6 MB file) took 55 s and 7.7 GB before (BASE has one)
        (
            format!(
                "{BASE}{}",
                "[[impulse]]\nnode = 3\ndof = \"w\"\npeak_force_n = 1.0\nduration_s = 0.01\n"
                    .repeat(1000)
            ),
            vec!["`impulse`", "1001 impulses", "at most 1000"],
        ),
        (
            BASE.replace("zeta = 0.02", "zeta = -0.02"),
            vec!["damping[0].zeta", "-0.02", "negative"],
        ),
        (
            BASE.replace("zeta = 0.02", "zeta = 0.02\nmax_frequency_hz = 0.0"),
            vec!["damping[0].max_frequency_hz", "= 0", "greater than zero"],
        ),
        (
            BASE.replace("element = 2,", "element = 40,"),
            vec!["damping[1].joints[0].element", "40", "elements 0..5"],
        ),
        (
            BASE.replace("friction = 1.0e5", "friction = -1.0e5"),
            vec![
                "damping[1].joints[0].friction",
                "-100000",
                "greater than zero",
            ],
        ),
        (
            BASE.replace("joints = [", "regularisation = 0.0\njoints = ["),
            vec!["damping[1].regularisation", "= 0", "greater than zero"],
        ),
        (
            with_line("[initial]", "displacement_m", "displacement_m = inf"),
            vec!["initial.displacement_m", "inf", "finite"],
        ),
        (
            with_line("[[impulse]]", "node", "node = 99"),
            vec!["impulse[0].node", "99", "nodes 0..6"],
        ),
        (
            with_line("[[impulse]]", "duration_s", "duration_s = 0.0"),
            vec!["impulse[0].duration_s", "= 0", "greater than zero"],
        ),
        (
            with_line("[[impulse]]", "peak_force_n", "peak_force_n = nan"),
            vec!["impulse[0].peak_force_n", "NaN", "finite"],
        ),
    ];
    for (text, needles) in &cases {
        let message = assert_refused(text, needles);
        println!("refused: {message}");
    }
}

/// A file past the size limit (here 17 MiB) and a device that never ends (`/dev/zero`, which
/// used to be read until memory ran out) are refused after reading at most the limit, naming
/// the file; a directory and a missing file name the OS error.
#[test]
fn oversized_endless_and_missing_files_are_refused_naming_the_file() {
    use whipsim::config::{read_text, MAX_CONFIG_BYTES};
    let dir = std::env::temp_dir().join(format!("whipsim-read-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let big = dir.join("big.toml");
    let mut text = BASE.to_string();
    text.push('#');
    text.push_str(&"x".repeat(MAX_CONFIG_BYTES as usize));
    std::fs::write(&big, &text).unwrap();
    let small = dir.join("small.toml");
    std::fs::write(&small, BASE).unwrap();
    assert_eq!(read_text(&small).expect("a small file reads"), BASE);
    // text not in UTF-8: a UTF-16 file ("Unicode" in a Windows editor) is named as one; other
    // bytes by their offset and line
    let utf16 = dir.join("utf16.toml");
    let mut bytes = vec![0xff, 0xfe];
    bytes.extend(BASE.encode_utf16().flat_map(u16::to_le_bytes));
    std::fs::write(&utf16, bytes).unwrap();
    let latin1 = dir.join("latin1.toml");
    std::fs::write(&latin1, b"name = \"caf\xe9\"\n").unwrap();
    for (path, reason) in [
        (big.as_path(), "larger than 16 MiB"),
        (std::path::Path::new("/dev/zero"), "larger than 16 MiB"),
        (dir.as_path(), "os error 21"),
        (dir.join("missing.toml").as_path(), "os error 2"),
        (
            utf16.as_path(),
            "not UTF-8 text: a UTF-16 file (it starts with a UTF-16 byte-order mark): save it as UTF-8",
        ),
        (
            latin1.as_path(),
            "not UTF-8 text: invalid byte 0xe9 at byte offset 11 (line 1)",
        ),
    ] {
        let e = read_text(path).expect_err("refused").to_string();
        assert!(
            e.contains(&path.display().to_string()) && e.contains(reason),
            "{}: {e}",
            path.display()
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
