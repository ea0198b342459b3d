//! Exit statuses of a study with a case refused for bad input (here a hull too large for the
//! machine, found by the cost estimate): the study exits with status 2 before any case runs
//! or any folder is created, and the refusal names the case and the field as written in the
//! file. A plain run config's refused field is named by its own path (not a study's `base.…`).

use std::path::PathBuf;
use std::process::Command;

const STUDY: &str = concat!(
    r#"
[study]
name = "exit_probe"
description = "one good case, one refused before anything runs"

[base]
name = "base"
[base.hull]
beam_theory = "euler_bernoulli"
[base.hull.uniform]
length_m = 70.0
elements = 6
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
name = "good"

[[case]]
name = "too_large"
"#,
    r#"set = { hull = { beam_theory = "euler_bernoulli", uniform = { length_m = 70.0, elements = 100000, youngs_modulus_pa = 210.0e9, shear_modulus_pa = 80.8e9, area_m2 = 0.7697, second_moment_y_m4 = 4.714, second_moment_z_m4 = 4.714, torsion_constant_m4 = 9.428, mass_per_length_kg_per_m = 39447.0, polar_inertia_per_length_kg_m = 483225.75, outer_diameter_m = 7.0 } } }
"#
);

fn work_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whipsim-exit-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// `whipsim run --config study.toml --record summary --jobs 1` in `dir`: status and stderr.
fn run_study_toml(dir: &std::path::Path) -> (Option<i32>, String) {
    whipsim_in(
        dir,
        &[
            "run",
            "--config",
            "study.toml",
            "--record",
            "summary",
            "--jobs",
            "1",
        ],
    )
}

/// `whipsim run --config beam.toml --record LEVEL --no-plots` in `dir`, which must succeed.
fn record_beam(dir: &std::path::Path, level: &str) -> String {
    let (status, stderr) = whipsim_in(
        dir,
        &[
            "run",
            "--config",
            "beam.toml",
            "--record",
            level,
            "--no-plots",
        ],
    );
    assert_eq!(status, Some(0), "{stderr}");
    stderr
}

/// `whipsim ARGS` in `dir`: its exit status and standard error.
fn whipsim_in(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_whipsim"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("whipsim starts");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_case_refused_for_bad_input_stops_the_study_before_anything_runs_or_is_written() {
    let dir = work_dir("bad-input");
    std::fs::write(dir.join("study.toml"), STUDY).expect("write study");
    let (status, stderr) = run_study_toml(&dir);
    assert_eq!(status, Some(2), "stderr: {stderr}");
    assert!(
        stderr.contains("case `too_large`") && stderr.contains("case[1].set.hull"),
        "the refusal names the case and the field: {stderr}"
    );
    assert!(!stderr.contains("panicked") && !stderr.contains("Stack backtrace"));
    // the good case did not run either: bad input is refused before the run folder exists
    assert!(
        !dir.join("recordings").exists(),
        "nothing is written for a refused study: {:?}",
        std::fs::read_dir(dir.join("recordings")).map(|d| d.count())
    );
    assert!(!stderr.contains("completed"), "no case ran: {stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_plain_run_config_with_a_bad_section_is_refused_by_its_own_field_path_and_writes_nothing() {
    let dir = work_dir("bad-section");
    let config = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/uniform_beam.toml"
    ))
    .expect("uniform_beam.toml")
    .replace("youngs_modulus_pa = 210.0e9", "youngs_modulus_pa = -1.0");
    std::fs::write(dir.join("beam.toml"), config).expect("write config");
    let (status, stderr) = whipsim_in(&dir, &["run", "--config", "beam.toml", "--record", "steps"]);
    assert_eq!(status, Some(2), "stderr: {stderr}");
    assert!(
        stderr.contains("`hull.uniform.youngs_modulus_pa` = -1")
            && stderr.contains("must be greater than zero")
            && !stderr.contains("base."),
        "the field as written in the file: {stderr}"
    );
    assert!(
        !dir.join("recordings").exists(),
        "no folder for a refused run"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_binary_states_its_exit_statuses_in_its_help() {
    for exe in [
        env!("CARGO_BIN_EXE_whipsim"),
        env!("CARGO_BIN_EXE_bubble_pulse"),
        env!("CARGO_BIN_EXE_damping_budget"),
        env!("CARGO_BIN_EXE_dry_whipping"),
        env!("CARGO_BIN_EXE_wet_whipping"),
        env!("CARGO_BIN_EXE_internal_absorber"),
        env!("CARGO_BIN_EXE_sloshing"),
        env!("CARGO_BIN_EXE_measured_comparison"),
    ] {
        let out = Command::new(exe).arg("--help").output().expect("starts");
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{exe} --help");
        assert!(
            help.contains("Exit status: 0 success; 1 a run that failed")
                && help.contains("2 bad input"),
            "{exe} --help does not state the exit statuses:\n{help}"
        );
    }
}

#[test]
fn command_line_values_out_of_range_are_bad_input_and_name_the_option() {
    let dir = work_dir("bad-options");
    for (args, names) in [
        (vec!["--every", "0"], "--every"),
        (vec!["--jobs", "0"], "--jobs"),
        (vec!["--case", "all", "--case", "typo"], "`--case` = typo"),
        // the layout and the viewer were checked only once a case had started (the run
        // folder existed, `--layout` exited 1 as a run failure); port 1 has no listener
        (vec!["--layout", "nope"], "`--layout` = nope"),
        // the main job takes 6000 steps: a trace past them recorded nothing, silently
        (
            vec!["--trace-steps", "7000..7010"],
            "past the end: the longest case takes 6000 steps",
        ),
        (vec!["--connect", "127.0.0.1:1"], "not a viewer URL"),
        (
            vec!["--connect", "rerun+http://127.0.0.1:1/proxy"],
            "no Rerun viewer listens at 127.0.0.1:1",
        ),
    ] {
        let command: Vec<&str> = ["run"]
            .into_iter()
            .chain(args.iter().copied())
            .chain(["--record", "summary"])
            .collect();
        let (status, stderr) = whipsim_in(&dir, &command);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(names),
            "{args:?} names the option: {stderr}"
        );
        assert!(!dir.join("recordings").exists(), "{args:?} wrote nothing");
    }
    // a recording's option with `--record none` did nothing, silently: the trace asked for was
    // not written, the viewer asked for never opened
    for (option, value) in [
        ("--trace-steps", Some("0..=5")),
        ("--every", Some("5")),
        ("--connect", Some("default")),
        ("--spawn", None),
        ("--layout", Some("newton")),
    ] {
        let args: Vec<&str> = ["run", "--record", "none", option]
            .into_iter()
            .chain(value)
            .collect();
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(&format!(
                "`{option}` = given: shapes a recording, and `--record none` records nothing"
            )),
            "{args:?}: {stderr}"
        );
        assert!(!dir.join("recordings").exists(), "{args:?} wrote nothing");
    }
    // `--spawn` with no viewer on PATH: refused before any folder (a study made its run folder
    // and failed every case with Rerun's own message)
    let empty_path = dir.join("no-viewer-here");
    std::fs::create_dir_all(&empty_path).expect("folder");
    let out = Command::new(env!("CARGO_BIN_EXE_whipsim"))
        .args(["run", "--spawn", "--record", "summary"])
        .env("PATH", &empty_path)
        .current_dir(&dir)
        .output()
        .expect("whipsim starts");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("`--spawn` = rerun: no `rerun` viewer executable on PATH"),
        "{stderr}"
    );
    assert!(!dir.join("recordings").exists(), "--spawn wrote nothing");
    // a file that cannot be read is bad input for every command that reads one
    for args in [
        vec!["config", "--config", "missing.toml"],
        vec!["bubble", "--config", "missing.toml"],
        vec!["modes", "--config", "missing.toml"],
        vec!["sweep", "missing.toml", "--check"],
        vec!["run", "--config", "/dev/zero"],
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(args[args.len() - 1].trim_start_matches("--"))
                || stderr.contains("missing.toml"),
            "{args:?} names the file: {stderr}"
        );
    }
    // the bubble calculator's words were a run failure (exit 1)
    for (args, option) in [
        (vec!["--model", "foo"], "`--model` = foo"),
        (vec!["--calibrate", "x"], "`--calibrate` = x"),
        (vec!["--retention-of", "x"], "`--retention-of` = x"),
    ] {
        let command: Vec<&str> = ["bubble", "--mass", "100", "--depth", "50"]
            .into_iter()
            .chain(args.iter().copied())
            .collect();
        let (status, stderr) = whipsim_in(&dir, &command);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(option), "{args:?}: {stderr}");
    }
    // a negative mass reaches the check that names it (clap took `-1` for an option), and a
    // config without a charge is bad input (it was exit 1)
    let beam = concat!(env!("CARGO_MANIFEST_DIR"), "/studies/uniform_beam.toml");
    for (args, says) in [
        (
            vec!["bubble", "--mass", "-1", "--depth", "50"],
            "`mass_kg` = -1: must be greater than zero",
        ),
        (vec!["bubble", "--config", beam], "has no [bubble] section"),
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
    // a sweep file given to `run` or `config`, a study file or run config given to `sweep`:
    // each is named for what it is, with the command that runs it (the parser said "unknown
    // field `sweep`" / "`study`" and no more)
    let studies = concat!(env!("CARGO_MANIFEST_DIR"), "/studies");
    let sweep_file = format!("{studies}/sweeps/standoff_depth.toml");
    let study_file = format!("{studies}/bubble_pulse.toml");
    let config_file = format!("{studies}/uniform_beam.toml");
    for (args, says) in [
        (
            vec!["run", "--config", &sweep_file, "--record", "none"],
            "is a sweep file ([sweep] and [[parameter]]): run it with `whipsim sweep",
        ),
        (vec!["config", "--config", &sweep_file], "is a sweep file"),
        (
            vec!["modes", "--config", &sweep_file],
            "is a sweep file: give its base",
        ),
        (
            vec!["sweep", &study_file, "--check"],
            "this is a study file: run it with `whipsim run --config",
        ),
        (
            vec!["sweep", &config_file, "--check"],
            "if this is a run config, run it with `whipsim run --config",
        ),
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
    assert!(!dir.join("recordings").exists());
    // `whipsim config`'s listing of a study's cases, saved and run as one config
    let listing = Command::new(env!("CARGO_BIN_EXE_whipsim"))
        .arg("config")
        .output()
        .expect("whipsim config");
    std::fs::write(dir.join("listing.toml"), &listing.stdout).expect("write");
    let (status, stderr) = whipsim_in(&dir, &["run", "--config", "listing.toml"]);
    assert_eq!(status, Some(2), "{stderr}");
    assert!(
        stderr.contains("this is `whipsim config`'s listing of 6 cases: keep one case"),
        "{stderr}"
    );
    // a sweep whose base names a run config as its study, or a study as its config
    for (base, says) in [
        (
            format!("study = \"{config_file}\""),
            "is not a study file (no [study] and [base] tables): a run config is given as `config = …`",
        ),
        (
            format!("config = \"{study_file}\""),
            "is a study file ([study], [base], [[case]]): give it as `study = …`",
        ),
    ] {
        std::fs::write(
            dir.join("mixed.toml"),
            format!(
                "[sweep]\nname = \"mixed\"\n[base]\n{base}\n[[parameter]]\npath = \"solver.dt_s\"\n\
                 name = \"dt\"\nvalues = [1.0e-3]\n"
            ),
        )
        .expect("write");
        let (status, stderr) = whipsim_in(&dir, &["sweep", "mixed.toml", "--check"]);
        assert_eq!(status, Some(2), "{base}: {stderr}");
        assert!(stderr.contains(says), "{base}: {stderr}");
    }
    // a sweep's point or chunk out of range (a Slurm array task given a wrong index) was a
    // run failure (exit 1)
    let sweep = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/sweeps/standoff_depth.toml"
    );
    for (args, option) in [
        (vec!["--point", "99999"], "`--point` = 99999"),
        (vec!["--chunk", "99999"], "`--chunk` = 99999"),
        (
            vec!["--chunk", "0", "--chunk-size", "0"],
            "`--chunk-size` = 0",
        ),
    ] {
        let command: Vec<&str> = ["sweep", sweep, "--out", "sweeps"]
            .into_iter()
            .chain(args.iter().copied())
            .collect();
        let (status, stderr) = whipsim_in(&dir, &command);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(option), "{args:?}: {stderr}");
    }
    let (status, stderr) = whipsim_in(
        &dir,
        &["run", "--record", "summary", "--out", "/proc/whipsim-nope"],
    );
    assert_eq!(status, Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot create the run folder under /proc/whipsim-nope")
            && stderr.matches("os error").count() == 1,
        "the folder and the OS error, once: {stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `replay`, `export` and `compare` create their output file: given the archive they read (or
/// another run's archive) as the output, they used to overwrite it with the .rrd or the
/// table. They refuse it now as bad input, naming the option, and the archive stays as it was.
#[test]
fn replay_export_and_compare_refuse_to_write_over_an_archive() {
    let dir = work_dir("overwrite");
    let config = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/uniform_beam.toml"
    ))
    .expect("uniform_beam.toml")
    .replace("duration_s = 2.0", "duration_s = 0.005");
    std::fs::write(dir.join("beam.toml"), config).expect("write config");
    for _ in 0..2 {
        record_beam(&dir, "summary");
    }
    let case = "recordings/uniform_beam/run-0001/run";
    let archive = dir.join(case).join("run.mcap");
    let other = "recordings/uniform_beam/run-0002/run/run.mcap";
    let before = std::fs::read(&archive).expect("run.mcap");
    let mcap = format!("{case}/run.mcap");
    for (args, option) in [
        (vec!["replay", "--rrd", &mcap, &mcap], "`--rrd`"),
        (vec!["replay", "--rrd", other, &mcap], "`--rrd`"),
        (
            vec!["export", "--format", "csv", case, "--out", &mcap],
            "`--out`",
        ),
        (vec!["compare", case, case, "--rrd", &mcap], "`--rrd`"),
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains(option) && stderr.contains("would destroy"),
            "{args:?}: {stderr}"
        );
        assert_eq!(
            std::fs::read(&archive).expect("run.mcap"),
            before,
            "{args:?} left the archive as it was"
        );
    }
    // the format from --out's extension, and a mismatch refused (`--out table.csv --format
    // parquet` wrote a Parquet file named .csv)
    let (status, stderr) = whipsim_in(
        &dir,
        &["export", case, "--format", "parquet", "--out", "table.csv"],
    );
    assert_eq!(status, Some(2), "{stderr}");
    assert!(
        stderr.contains("`--out` = table.csv: its extension names csv but --format is parquet"),
        "{stderr}"
    );
    assert!(!dir.join("table.csv").exists());
    let (status, stderr) = whipsim_in(&dir, &["export", case, "--out", "table.csv"]);
    assert_eq!(status, Some(0), "{stderr}");
    let table = std::fs::read_to_string(dir.join("table.csv")).expect("a CSV table");
    assert!(table.starts_with("step,time [s],"), "{}", &table[..50]);
    let (status, stderr) = whipsim_in(&dir, &["export", case]);
    assert_eq!(status, Some(2), "{stderr}");
    assert!(
        stderr.contains("give --format parquet or --format csv"),
        "{stderr}"
    );
    // an output named for another kind of file (`replay --rrd new.mcap` wrote a Rerun
    // recording named .mcap)
    for (args, says) in [
        (
            vec!["replay", case, "--rrd", "new.mcap"],
            "`--rrd` = new.mcap: names a .mcap file, but this command writes a Rerun recording",
        ),
        (
            vec!["compare", case, case, "--rrd", "new.MCAP"],
            "names a .mcap file",
        ),
        (
            vec!["export", case, "--format", "csv", "--out", "table.rrd"],
            "`--out` = table.rrd: names a .rrd file, but this command writes a table",
        ),
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
    assert!(!dir.join("new.mcap").exists() && !dir.join("table.rrd").exists());
    // a new output file is written as before
    let (status, stderr) = whipsim_in(&dir, &["replay", "--rrd", "replayed.rrd", &mcap]);
    assert_eq!(status, Some(0), "{stderr}");
    assert!(dir.join("replayed.rrd").exists());
    // and from the case folder, as export and compare take it (it was "Is a directory")
    let (status, stderr) = whipsim_in(&dir, &["replay", "--rrd", "from_folder.rrd", case]);
    assert_eq!(status, Some(0), "{stderr}");
    assert_eq!(
        std::fs::metadata(dir.join("from_folder.rrd"))
            .map(|m| m.len() > 0)
            .ok(),
        Some(true)
    );
    // the overlay to stdout (`--rrd /dev/stdout | rerun -`): the stream is the .rrd alone, the
    // table goes to stderr (it was printed after the .rrd, into the stream)
    let streamed = dir.join("streamed.rrd");
    let out = Command::new(env!("CARGO_BIN_EXE_whipsim"))
        .args(["compare", case, other, "--rrd", "/dev/stdout"])
        .current_dir(&dir)
        .stdout(std::fs::File::create(&streamed).expect("stdout file"))
        .output()
        .expect("whipsim starts");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("overlay: /dev/stdout"), "{stderr}");
    // stdout was a regular file: the .rrd was renamed over the `/dev/stdout` link, which as
    // root replaced the link with a file
    assert!(
        std::fs::symlink_metadata("/dev/stdout").is_ok_and(|m| !m.file_type().is_file()),
        "/dev/stdout was replaced by a file"
    );
    let bytes = std::fs::read(&streamed).expect("the streamed .rrd");
    assert!(bytes.starts_with(b"RRF2"), "not an .rrd");
    assert!(
        bytes.ends_with(b"RRF2FOOT\x01\0\0\0"),
        "the stream does not end with the .rrd's footer: {:?}",
        String::from_utf8_lossy(&bytes[bytes.len().saturating_sub(200)..])
    );
    // a folder without a recording is named as such
    let (status, stderr) = whipsim_in(&dir, &["replay", "--rrd", "none.rrd", "recordings"]);
    assert_ne!(status, Some(0));
    assert!(!stderr.contains("Is a directory"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `studies/uniform_beam.toml` shortened, with `edit` applied: (old, new) replacements and
/// text appended.
fn beam_config(replace: &[(&str, &str)], append: &str) -> String {
    let mut text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/uniform_beam.toml"
    ))
    .expect("uniform_beam.toml")
    .replace("duration_s = 2.0", "duration_s = 0.005");
    for (old, new) in replace {
        assert!(text.contains(old), "{old}");
        text = text.replacen(old, new, 1);
    }
    text + append
}

/// A run that nothing loads or displaces ran to its end with every response zero and said
/// nothing on the terminal (the set-up's warnings went to `summary.json` alone): the warning
/// is said now, and a warning-free run says none.
#[test]
fn a_run_without_any_load_is_warned_about_on_the_terminal() {
    let dir = work_dir("no-load");
    let unloaded = beam_config(
        &[(
            "[[impulse]]\nnode = 19\ndof = \"w\"\npeak_force_n = 1.0e6\nduration_s = 0.01",
            "",
        )],
        "",
    );
    for (text, warned) in [(unloaded, true), (beam_config(&[], ""), false)] {
        std::fs::write(dir.join("beam.toml"), text).expect("write config");
        let stderr = record_beam(&dir, "none");
        assert_eq!(
            stderr.contains("warning: nothing loads or displaces the hull"),
            warned,
            "{stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Refusals that need the hull (an impulse's node, a damping entry, the water's and the
/// bubble's fields) or the full set-up (an internal device) used to come after the run folder
/// was created: `recordings/<name>/run-NNNN/summary.json` was left holding only the error,
/// with an empty table on the terminal, and a plain run config's field was named `base.…`.
/// Now each is refused with the field as written in the file, exit status 2, and nothing is
/// created.
#[test]
fn refusals_that_need_the_hull_or_the_set_up_leave_no_folder_and_name_the_field_as_written() {
    let water = "[environment]\nhull_axis_depth_m = 50.0\n[hydro]\ndensity_kg_m3 = 1025.0\n";
    let bubble = "[bubble]\ncharge = \"TNT\"\nmass_kg = 100.0\ndepth_m = 75.0\nx_m = 35.0\n";
    let cases: Vec<(String, &str)> = vec![
        (
            beam_config(&[("node = 19", "node = 20")], ""),
            "`impulse[0].node` = 20",
        ),
        (
            beam_config(
                &[(
                    "name = \"uniform_beam\"",
                    "name = \"uniform_beam\"\ndamping = [{ kind = \"modal\", zeta = nan }]",
                )],
                "",
            ),
            "`damping[0].zeta` = NaN",
        ),
        (
            beam_config(
                &[],
                &water.replace("density_kg_m3 = 1025.0", "density_kg_m3 = 0.0"),
            ),
            "`hydro.density_kg_m3` = 0",
        ),
        (
            beam_config(
                &[],
                &format!("{water}{}", bubble.replace("mass_kg = 100.0", "mass_kg = -1.0")),
            ),
            "`bubble.mass_kg` = -1",
        ),
        (
            beam_config(
                &[],
                "[[internal.sprung_masses]]\nname = \"engine\"\nnode = 300\nmass_kg = 2.0e4\nfrequency_hz = 8.0\n",
            ),
            "`internal.sprung_masses[0].node` = 300",
        ),
    ];
    for (config, field) in &cases {
        let dir = work_dir("hull-refusals");
        std::fs::write(dir.join("beam.toml"), config).expect("write config");
        for record in ["steps", "none"] {
            let out = Command::new(env!("CARGO_BIN_EXE_whipsim"))
                .args(["run", "--config", "beam.toml", "--record", record])
                .current_dir(&dir)
                .output()
                .expect("whipsim starts");
            let stderr = String::from_utf8_lossy(&out.stderr);
            let stdout = String::from_utf8_lossy(&out.stdout);
            assert_eq!(out.status.code(), Some(2), "{field}: {stderr}");
            assert!(
                stderr.contains(field) && !stderr.contains("base."),
                "{field} as written in the file: {stderr}"
            );
            assert!(
                !stdout.contains("ζ 2-node") && !stdout.contains("summary:"),
                "{field}: no table, no summary for a run that did not start: {stdout}"
            );
            assert!(
                !dir.join("recordings").exists(),
                "{field} --record {record}: nothing created: {:?}",
                std::fs::read_dir(dir.join("recordings").join("uniform_beam"))
                    .map(|d| d.flatten().map(|e| e.path()).collect::<Vec<_>>())
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

/// In a study, a case whose bubble is refused stops the study before its other cases run.
#[test]
fn a_study_case_with_a_refused_bubble_stops_the_study_before_any_case_runs() {
    let dir = work_dir("bubble-case");
    let base = beam_config(&[], "");
    let study = format!(
        "[study]\nname = \"bubble_probe\"\n[base]\n{}\n[base.environment]\nhull_axis_depth_m = 50.0\n[base.hydro]\ndensity_kg_m3 = 1025.0\n[[case]]\nname = \"dry\"\n[[case]]\nname = \"charge_in_hull\"\nset = {{ bubble = {{ charge = \"TNT\", mass_kg = 100.0, depth_m = 50.0, x_m = 35.0 }} }}\n",
        base.replace("name = \"uniform_beam\"\n", "")
            .replace("[hull", "[base.hull")
            .replace("[solver]", "[base.solver]")
            .replace("[[impulse]]", "[[base.impulse]]")
    );
    std::fs::write(dir.join("study.toml"), study).expect("write study");
    let (status, stderr) = run_study_toml(&dir);
    assert_eq!(status, Some(2), "{stderr}");
    assert!(
        stderr.contains("case `charge_in_hull`")
            && stderr.contains("case[1].set.bubble")
            && stderr.contains("inside or touching the hull"),
        "{stderr}"
    );
    assert!(!stderr.contains("completed"), "no case ran: {stderr}");
    assert!(!dir.join("recordings").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A measured comparison whose `measured_csv` does not read used to compare the run with the
/// embedded synthetic gauges, silently, and exit 0; it is refused now, naming the field.
#[test]
fn a_measured_comparison_with_a_missing_gauge_file_is_refused_not_run_on_the_synthetic_record() {
    let dir = work_dir("gauges");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/measured_comparison.toml"
    ))
    .expect("measured_comparison.toml")
    .replace("studies/data/synthetic_gauges.csv", "gauges_typo.csv");
    std::fs::write(dir.join("comparison.toml"), text).expect("write");
    let (status, stderr) = whipsim_in(
        &dir,
        &["run", "--config", "comparison.toml", "--record", "none"],
    );
    assert_eq!(status, Some(2), "{stderr}");
    assert!(
        stderr.contains("`measured_csv` = gauges_typo.csv") && stderr.contains("os error 2"),
        "{stderr}"
    );
    assert!(!dir.join("recordings").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// A measured comparison given `--case`, or naming a study or case that does not exist, is bad
/// input, named by its field (each ended with exit status 1, as a failed run).
#[test]
fn a_measured_comparison_with_a_wrong_case_or_study_is_bad_input() {
    let dir = work_dir("comparison-refusals");
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/measured_comparison.toml"
    ))
    .expect("measured_comparison.toml");
    for (name, text, extra, says) in [
        (
            "case.toml",
            shipped.replace("case = \"all\"", "case = \"nope\""),
            None,
            "`case` = nope: study `bubble_pulse` has no such case (it has: no_damping",
        ),
        (
            "study.toml",
            shipped.replace("study = \"bubble_pulse\"", "study = \"nope\""),
            None,
            "`study` = nope: no study `nope`",
        ),
        (
            "given.toml",
            shipped.clone(),
            Some("all"),
            "`--case` = all: the comparison runs the case its file names (`case = \"all\"`",
        ),
    ] {
        std::fs::write(dir.join(name), text).expect("write");
        let mut args = vec!["run", "--config", name, "--record", "none"];
        if let Some(case) = extra {
            args.extend(["--case", case]);
        }
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{name}: {stderr}");
        assert!(stderr.contains(says), "{name}: {stderr}");
        assert!(!dir.join("recordings").exists(), "{name}: a run was made");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A measured gauge record that breaks its format, or names a gauge off the hull, is bad input:
/// exit status 2 and nothing run or written. A malformed file ended with status 1, as if a
/// run had failed; a gauge at x = 500 m on the 70 m hull was compared, silently, with the bow
/// node's response.
#[test]
fn a_measured_record_that_is_malformed_or_off_the_hull_is_bad_input() {
    let dir = work_dir("measured");
    let shipped = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/data/synthetic_gauges.csv"
    ))
    .expect("synthetic_gauges.csv");
    let malformed = shipped.replacen("\n0.005,", "\n0.005,nan,", 1);
    let off_hull = shipped.replace("x_m=68", "x_m=500");
    assert_ne!(malformed, shipped);
    assert_ne!(off_hull, shipped);
    for (name, text, expected) in [
        (
            "malformed.csv",
            malformed,
            "malformed.csv:15: 7 fields, expected 6",
        ),
        (
            "off_hull.csv",
            off_hull,
            "`gauges[2].x_m` = 500: gauge `bow_acceleration` of off_hull.csv lies off the hull",
        ),
    ] {
        std::fs::write(dir.join(name), text).expect("write");
        let out = Command::new(env!("CARGO_BIN_EXE_measured_comparison"))
            .args(["--measured", name, "--record", "none", "--no-plots"])
            .current_dir(&dir)
            .output()
            .expect("starts");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(stderr.contains(expected), "{name}: {stderr}");
        assert!(!dir.join("recordings").exists(), "{name}: a run was made");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The figures of a study, written when the disk fills (here the file-size limit,
/// RLIMIT_FSIZE, set between the size of `summary.json` and that of the largest figure, so the
/// summary is written and a figure is not): a PNG used to be left truncated under its final
/// name, and the study said `warning: plots not written` and exited 0. Now no figure is left
/// half-written, and the study exits 1 naming the file and the OS error.
#[test]
fn a_figure_that_cannot_be_written_fails_the_study_and_leaves_no_truncated_file() {
    let dir = work_dir("figures");
    std::fs::write(dir.join("beam.toml"), beam_config(&[], "")).expect("write config");
    let (status, stderr) = whipsim_in(
        &dir,
        &[
            "run",
            "--config",
            "beam.toml",
            "--record",
            "none",
            "--out",
            "free",
        ],
    );
    assert_eq!(status, Some(0), "{stderr}");
    let size = |p: &std::path::Path| std::fs::metadata(p).expect("written").len();
    let run = |root: &str| dir.join(root).join("uniform_beam").join("run-0001");
    let summary = size(&run("free").join("summary.json"));
    let largest = std::fs::read_dir(run("free").join("figures"))
        .expect("figures")
        .flatten()
        .map(|e| size(&e.path()))
        .max()
        .expect("a figure");
    let limit_kib = (summary + largest) / 2 / 1024;
    assert!(
        summary < limit_kib * 1024 && limit_kib * 1024 < largest,
        "summary {summary} B, largest figure {largest} B: no limit between them"
    );
    let script = format!(
        "trap '' XFSZ; ulimit -f {limit_kib}; exec '{}' run --config beam.toml --record none --out full",
        env!("CARGO_BIN_EXE_whipsim")
    );
    let out = Command::new("bash")
        .arg("-c")
        .arg(&script)
        .current_dir(&dir)
        .output()
        .expect("bash starts");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("the figures could not be written")
            && stderr.contains("os error 27")
            && stderr.contains("figures/"),
        "the file and the OS error: {stderr}"
    );
    assert!(run("full").join("summary.json").exists());
    for entry in std::fs::read_dir(run("full").join("figures"))
        .expect("figures")
        .flatten()
    {
        let path = entry.path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&path).expect("readable");
        assert!(!name.starts_with('.'), "a temporary file is left: {name}");
        let whole = match path.extension().and_then(|e| e.to_str()) {
            Some("png") => bytes.ends_with(b"IEND\xaeB`\x82"),
            Some("svg") => String::from_utf8_lossy(&bytes)
                .trim_end()
                .ends_with("</svg>"),
            _ => false,
        };
        assert!(whole, "{name} is truncated ({} bytes)", bytes.len());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A damping budget that lists a study that does not exist used to run the studies before it
/// (their folders and recordings written) and then fail with exit 1; it is refused before
/// anything runs, naming the entry.
#[test]
fn a_budget_with_an_unknown_study_is_refused_before_any_study_runs() {
    let dir = work_dir("budget");
    std::fs::write(
        dir.join("budget.toml"),
        "name = \"budget_probe\"\nstudies = [\"dry_whipping\", \"no_such_study\"]\n",
    )
    .expect("write budget");
    let (status, stderr) = whipsim_in(&dir, &["run", "--config", "budget.toml", "--jobs", "1"]);
    assert_eq!(status, Some(2), "{stderr}");
    assert!(
        stderr.contains("`studies[1]` = no_such_study") && !stderr.contains("completed"),
        "{stderr}"
    );
    assert!(!dir.join("recordings").exists(), "nothing ran");
    let _ = std::fs::remove_dir_all(&dir);
}

/// An archive that cannot be read (cut off by a crash) is bad input to `replay`, `export` and
/// `compare` alike: exit status 2, the message pointing to `recover`. Before, `export` said 2
/// and `replay` and `compare` 1 for the same file.
#[test]
fn an_unreadable_archive_is_bad_input_to_replay_export_and_compare() {
    let dir = work_dir("cut");
    std::fs::write(dir.join("beam.toml"), beam_config(&[], "")).expect("write config");
    record_beam(&dir, "steps");
    let case = "recordings/uniform_beam/run-0001/run";
    let archive = dir.join(case).join("run.mcap");
    let bytes = std::fs::read(&archive).expect("run.mcap");
    std::fs::write(&archive, &bytes[..bytes.len() / 2]).expect("cut");
    for args in [
        vec!["replay", "--rrd", "out.rrd", case],
        vec!["export", "--format", "csv", "--out", "out.csv", case],
        vec!["compare", case, case, "--rrd", "out.rrd"],
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains("whipsim recover"), "{args:?}: {stderr}");
    }
    // a case killed before its writer wrote anything, recovered: an archive of no run, said so
    std::fs::create_dir_all(dir.join("empty_case")).expect("folder");
    std::fs::write(dir.join("empty_case/run.mcap"), b"").expect("empty file");
    let (status, stderr) = whipsim_in(&dir, &["recover", "empty_case"]);
    assert_eq!(status, Some(0), "{stderr}");
    for args in [
        vec!["replay", "--rrd", "out.rrd", "empty_case"],
        vec![
            "export",
            "--format",
            "csv",
            "--out",
            "out.csv",
            "empty_case",
        ],
        vec!["compare", "empty_case", "empty_case", "--rrd", "out.rrd"],
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("empty_case/run.mcap: holds no run: its writer was stopped before it wrote anything"),
            "{args:?}: {stderr}"
        );
    }
    // a study's run folder instead of one of its case folders: the cases it holds are named
    let run = "recordings/uniform_beam/run-0001";
    for args in [
        vec!["replay", "--rrd", "out.rrd", run],
        vec!["export", "--format", "csv", "--out", "out.csv", run],
        vec!["compare", run, case, "--rrd", "out.rrd"],
    ] {
        let (status, stderr) = whipsim_in(&dir, &args);
        assert_eq!(status, Some(2), "{args:?}: {stderr}");
        assert!(
            stderr.contains("this folder holds the case(s) run: give one, as `recordings/uniform_beam/run-0001/run`"),
            "{args:?}: {stderr}"
        );
    }
    // files that are no whipsim archive at all, each said so in words: a text file of 6 bytes
    // (it was `Invalid argument (os error 22)`, exit 1 from replay and 2 from export), an empty
    // file, random bytes, and a valid MCAP file of no whipsim run (what `recover` makes of an
    // empty file: replay said "not a whipsim recording" with exit 1 and without the file)
    let empty_mcap = {
        let mut bytes = Vec::new();
        let mut writer = mcap::Writer::new(std::io::Cursor::new(&mut bytes)).expect("writer");
        writer.finish().expect("finish");
        drop(writer);
        bytes
    };
    for (name, bytes, says) in [
        (
            "text.mcap",
            b"hello\n".to_vec(),
            "not an MCAP file: it does not start with the MCAP magic",
        ),
        (
            "empty.mcap",
            Vec::new(),
            "not an MCAP file: the file is empty",
        ),
        (
            "short.mcap",
            mcap::MAGIC[..5].to_vec(),
            "not an MCAP file: the file ends after 5 bytes",
        ),
        ("foreign.mcap", empty_mcap, "not a whipsim recording"),
        (
            "run.rrd",
            b"RRF2\0\0\0\0rest of a Rerun recording".to_vec(),
            "it is a Rerun recording (.rrd): open it with `rerun <file>`",
        ),
    ] {
        std::fs::write(dir.join(name), bytes).expect("write");
        for args in [
            vec!["replay", "--rrd", "out.rrd", name],
            vec!["export", "--format", "csv", "--out", "out.csv", name],
            vec!["compare", name, name, "--rrd", "out.rrd"],
        ] {
            let (status, stderr) = whipsim_in(&dir, &args);
            assert_eq!(status, Some(2), "{args:?}: {stderr}");
            assert!(
                stderr.contains(name) && stderr.contains(says),
                "{args:?}: {stderr}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
