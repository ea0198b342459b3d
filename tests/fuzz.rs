//! The bounded fuzz run of `cargo test` (issue 12): a few hundred mutated configs through
//! validation, set-up and a short simulation, and hostile command lines through the real
//! binary. `WHIPSIM_FUZZ_CASES` raises the case count; `just fuzz` runs the long campaign
//! (`examples/fuzz.rs`). The harness and its invariant: `tests/fuzz_harness/mod.rs`.

mod fuzz_harness;
use fuzz_harness as fuzz;

use fuzz::{run_text, Outcome, Tally, SEEDS};
use std::path::Path;
use std::process::Command;

#[test]
fn the_seeds_are_valid_and_run_to_a_finite_end() {
    for (seed, _) in SEEDS {
        assert_eq!(run_text(seed), Ok(Outcome::Completed), "{seed}");
    }
}

#[test]
fn mutated_configs_never_panic_hang_or_complete_with_nan() {
    let cases = std::env::var("WHIPSIM_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(400);
    let tally = Tally::default();
    let started = std::time::Instant::now();
    let result = fuzz::fuzz(cases, 12, &tally);
    println!(
        "{} in {:.1} s",
        tally.line(),
        started.elapsed().as_secs_f64()
    );
    if let Err(violation) = result {
        panic!("violation: {violation}");
    }
    // the mutations reach every stage: some refused, some run to the end
    let get = |a: &std::sync::atomic::AtomicU64| a.load(std::sync::atomic::Ordering::Relaxed);
    assert!(
        get(&tally.refused) > 0 && get(&tally.completed) > 0,
        "{}",
        tally.line()
    );
}

/// Files under `dir`, recursively (relative paths).
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap_or(&p).display().to_string());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn hostile_command_lines_end_with_a_status_and_no_panic() {
    let exe = env!("CARGO_BIN_EXE_whipsim");
    let root = std::env::temp_dir().join(format!("whipsim-cli-fuzz-{}", std::process::id()));
    let work = root.join("work");
    std::fs::create_dir_all(&work).expect("temp dir");
    let config = work.join("c.toml");
    std::fs::write(&config, fuzz::DRY).expect("config");
    std::fs::write(work.join("bad.toml"), b"name = \"\xff\xfe\"\n").expect("non-UTF-8");
    let before_parent = files(&root);
    let c = config.display().to_string();
    let cases: Vec<Vec<&str>> = vec![
        vec!["run", "--config", &c],
        vec!["run", "--config", &c, "--json"],
        vec!["run", "--config", "missing.toml"],
        vec!["run", "--config", "bad.toml"],
        vec!["run", "--config", "/dev/null"],
        vec!["run", "--config", "/"],
        vec!["modes", "--config", &c, "--count", "0"],
        vec!["modes", "--config", &c, "--count", "18446744073709551615"],
        vec!["modes", "--config", &c, "--count", "-1"],
        vec!["bubble", "--mass", "nan", "--depth", "50"],
        vec!["bubble", "--mass", "-1", "--depth", "50"],
        vec!["bubble", "--mass", "1e300", "--depth", "1e300"],
        vec!["bubble", "--mass", "100", "--depth", "50", "--pulses", "0"],
        vec![
            "bubble", "--mass", "100", "--depth", "50", "--charge", "C-4",
        ],
        vec![
            "bubble",
            "--mass",
            "100",
            "--depth",
            "50",
            "--water-depth",
            "-5",
        ],
        vec!["config", "--config", &c],
        vec!["replay", "missing.mcap", "--rrd", "out.rrd"],
        vec!["compare", "a.mcap", "b.mcap", "--rrd", "x.rrd"],
        vec!["--no-such-flag"],
        vec!["run", "--config"],
        vec![],
    ];
    for args in &cases {
        let out = Command::new(exe)
            .args(args)
            .current_dir(&work)
            .output()
            .expect("the binary starts");
        let stderr = String::from_utf8_lossy(&out.stderr);
        println!(
            "{args:?} → {:?}: {}",
            out.status.code(),
            stderr.lines().last().unwrap_or("")
        );
        assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
        let code = out.status.code();
        assert!(
            matches!(code, Some(0..=2)),
            "{args:?} ended with {:?} (a signal?): {stderr}",
            out.status
        );
    }
    // nothing written outside the working folder
    let after: Vec<String> = files(&root)
        .into_iter()
        .filter(|f| !f.starts_with("work"))
        .collect();
    let before: Vec<String> = before_parent
        .into_iter()
        .filter(|f| !f.starts_with("work"))
        .collect();
    assert_eq!(after, before);
    let _ = std::fs::remove_dir_all(&root);
}
