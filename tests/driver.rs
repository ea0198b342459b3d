//! The one driver: every shipped TOML is recognised and resolves under `whipsim run`, a plain
//! run config becomes a one-case study, `whipsim config` lists every case of a study, and the
//! shared options parse as documented.

use clap::Parser;
use whipsim::recording::RecordingLevel;
use whipsim::study::driver::{resolved_configs, run_config_study};
use whipsim::study::{FileKind, RecordChoice, StudyArgs, EMBEDDED};

fn shipped() -> Vec<(String, String)> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/studies");
    let mut files: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| {
            (
                p.file_stem().unwrap().to_string_lossy().to_string(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    files.sort();
    files
}

#[test]
fn every_shipped_toml_is_recognised_and_resolves() {
    let files = shipped();
    assert!(files.len() >= 8, "{files:?}");
    for (name, text) in &files {
        let kind = FileKind::of(text);
        let expected = match name.as_str() {
            "damping_budget" => FileKind::Budget,
            "measured_comparison" => FileKind::Comparison,
            "uniform_beam" => FileKind::RunConfig,
            _ => FileKind::Study,
        };
        assert_eq!(kind, expected, "{name}");
        // the binaries and `whipsim run` without the source tree use the same text
        let (embedded, _) = EMBEDDED.study(name, None).unwrap();
        assert_eq!(&embedded, text, "{name} embedded");
        match kind {
            FileKind::Study => {
                let listing = resolved_configs(text, name).unwrap();
                let cases = whipsim::study::StudyFile::from_toml(text, name)
                    .unwrap()
                    .cases()
                    .unwrap();
                assert_eq!(listing.matches("# ===== study").count(), cases.len());
                for case in &cases {
                    assert!(
                        listing.contains(&format!("/ case {}:", case.name)),
                        "{name}"
                    );
                }
            }
            FileKind::RunConfig => {
                let study = run_config_study(text, name).unwrap();
                let cases = study.cases().unwrap();
                assert_eq!(cases.len(), 1);
                assert_eq!(cases[0].name, "run");
                assert_eq!(study.study.name, "uniform_beam");
                // the README's run example has a load
                assert!(
                    !cases[0].config.impulse.is_empty(),
                    "uniform_beam has a load"
                );
            }
            FileKind::Budget => {
                let t: toml::Table = text.parse().unwrap();
                for s in t["studies"].as_array().unwrap() {
                    let (study, _) = EMBEDDED.study(s.as_str().unwrap(), None).unwrap();
                    assert_eq!(FileKind::of(&study), FileKind::Study);
                }
                let e = resolved_configs(text, name).unwrap_err();
                assert!(e.to_string().contains("list of studies"), "{e}");
                assert_eq!(whipsim::exit::status_of(&e), whipsim::exit::BAD_INPUT);
            }
            FileKind::Comparison => {
                let t: toml::Table = text.parse().unwrap();
                let (study, _) = EMBEDDED.study(t["study"].as_str().unwrap(), None).unwrap();
                assert_eq!(FileKind::of(&study), FileKind::Study);
                // named for what it is (it was called "a list of studies", with exit status 1)
                let e = resolved_configs(text, name).unwrap_err();
                assert!(e.to_string().contains("is a measured comparison"), "{e}");
                assert_eq!(whipsim::exit::status_of(&e), whipsim::exit::BAD_INPUT);
            }
            FileKind::Sweep => unreachable!("{name}: the sweeps are in studies/sweeps/"),
        }
    }
    // the shipped sweep is a sweep, which `whipsim run` and `config` refuse with the command
    // that runs it
    let sweep = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/studies/sweeps/standoff_depth.toml"
    ))
    .unwrap();
    assert_eq!(FileKind::of(&sweep), FileKind::Sweep);
    assert!(resolved_configs(&sweep, "standoff_depth.toml")
        .unwrap_err()
        .to_string()
        .contains("run it with `whipsim sweep standoff_depth.toml`"));
}

#[test]
fn the_shared_options_parse_as_documented() {
    let args = StudyArgs::try_parse_from([
        "whipsim",
        "--record",
        "summary",
        "--every",
        "5",
        "--trace-steps",
        "10..20",
        "--case",
        "all",
        "--case",
        "drag",
        "--jobs",
        "2",
        "--out",
        "/tmp/x",
    ])
    .unwrap();
    assert_eq!(args.run.record, Some(RecordChoice::Summary));
    assert_eq!(args.run.cases, ["all", "drag"]);
    let settings = args.run.recording(RecordChoice::Steps).unwrap().unwrap();
    assert_eq!(settings.level, RecordingLevel::Summary);
    assert_eq!(settings.every, 5);
    assert_eq!(settings.trace.map(|t| (t.start, t.end)), Some((10, 20)));
    // the default level is the caller's; `none` records nothing
    let plain = StudyArgs::try_parse_from(["whipsim"]).unwrap();
    let level = plain
        .run
        .recording(RecordChoice::Summary)
        .unwrap()
        .unwrap()
        .level;
    assert_eq!(level, RecordingLevel::Summary);
    let none = StudyArgs::try_parse_from(["whipsim", "--record", "none"]).unwrap();
    assert!(none.run.recording(RecordChoice::Steps).unwrap().is_none());
    // refused with the accepted values / the field named
    let bad = StudyArgs::try_parse_from(["whipsim", "--record", "everything"])
        .unwrap_err()
        .to_string();
    assert!(bad.contains("full") && bad.contains("summary"), "{bad}");
    let bad = StudyArgs::try_parse_from(["whipsim", "--trace-steps", "20..10"])
        .unwrap_err()
        .to_string();
    assert!(bad.contains("recording.trace"), "{bad}");
    for option in ["--every", "--jobs"] {
        let zero = StudyArgs::try_parse_from(["whipsim", option, "0"])
            .unwrap_err()
            .to_string();
        assert!(
            zero.contains(option) && zero.contains("at least 1"),
            "{zero}"
        );
    }
}
