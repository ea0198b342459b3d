//! Files that survive anything, tried with real processes, signals and files: names refused
//! before any folder exists, concurrent copies of one study each in their own run, `kill -9`
//! mid-run then `whipsim recover`, SIGTERM and SIGINT (closed files, no recovery needed), and a write error (a real file-size limit) that stops the run
//! with a message naming the file and the OS error.

use std::collections::BTreeMap;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
use whipsim::recording::cdr::decode_string;
use whipsim::recording::{schema, RunDirectory};
use whipsim::study::StudyFile;

const WHIPSIM: &str = env!("CARGO_BIN_EXE_whipsim");
const STUDY_BINARY: &str = env!("CARGO_BIN_EXE_dry_whipping");

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whipsim-durable-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A small study: the default submarine in vacuum released from a 2-node deflection, `cases`
/// cases, `duration_s` simulated.
fn study_text(name: &str, duration_s: f64, cases: &[&str]) -> String {
    let mut text = format!(
        r#"
[study]
name = "{name}"
description = "durability test"
[base]
[base.hull]
preset = "default_submarine"
[base.solver]
dt_s = 5.0e-4
duration_s = {duration_s}
[base.initial]
mode = "vertical_2node"
displacement_m = 0.02
"#
    );
    for (i, case) in cases.iter().enumerate() {
        text.push_str(&format!(
            "[[case]]\nname = \"{case}\"\nset = {{ damping = [{{ kind = \"modal\", zeta = {} }}] }}\n",
            0.01 * (i + 1) as f64
        ));
    }
    text
}

fn write_study(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("study.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// Every entry under `dir`, recursively (relative paths).
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Reads an MCAP file with the standard reader: summary, every message. Returns the messages
/// per topic (sequence, data) and the message count of the statistics.
/// Messages per topic: (sequence, CDR payload).
type Topics = BTreeMap<String, Vec<(u32, Vec<u8>)>>;

fn read_mcap(path: &Path) -> (Topics, u64) {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .unwrap_or_else(|e| panic!("{}: summary: {e}", path.display()))
        .unwrap_or_else(|| panic!("{}: no summary section", path.display()));
    let mut by_topic = Topics::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap_or_else(|e| panic!("{}: a message does not read: {e}", path.display()));
        by_topic
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.sequence, m.data.into_owned()));
    }
    let count = summary.stats.expect("statistics").message_count;
    (by_topic, count)
}

/// The JSON of the last `/run/end` message.
fn run_end(by_topic: &Topics) -> serde_json::Value {
    let last = by_topic[schema::RUN_END_TOPIC].last().expect("/run/end");
    serde_json::from_str(&decode_string(&last.1).unwrap()).unwrap()
}

/// Decodes a `.rrd` with the Rerun crate's decoder: (messages, footer present).
fn read_rrd(path: &Path) -> (u64, bool) {
    use rerun::external::re_log_encoding::DecoderApp;
    let file = std::fs::File::open(path).unwrap();
    let mut decoder = DecoderApp::decode_lazy(BufReader::new(file));
    let mut messages = 0;
    for m in decoder.by_ref() {
        let _message =
            m.unwrap_or_else(|e| panic!("{}: a message does not decode: {e}", path.display()));
        messages += 1;
    }
    let bytes = std::fs::read(path).unwrap();
    let footer = bytes.len() > 12 && &bytes[bytes.len() - 12..bytes.len() - 4] == b"RRF2FOOT";
    let manifests = decoder.rrd_manifests().is_ok_and(|m| !m.is_empty());
    (messages, footer && manifests)
}

/// Checks one finished case folder: both files read completely and the run completed.
fn assert_case_complete(dir: &Path) {
    let (topics, count) = read_mcap(&dir.join("run.mcap"));
    assert!(count > 0, "{}: no message", dir.display());
    assert_eq!(run_end(&topics)["status"], "completed", "{}", dir.display());
    let (messages, footer) = read_rrd(&dir.join("run.rrd"));
    assert!(messages > 0 && footer, "{}: rrd incomplete", dir.display());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap())
            .unwrap_or_else(|e| panic!("{}: summary.json: {e}", dir.display()));
    assert_eq!(summary["end"]["status"], "completed");
    assert_eq!(summary["case"]["status"], "completed");
}

#[test]
fn bad_names_are_refused_naming_the_field_before_any_folder_exists() {
    let long_case = "c".repeat(101);
    let long_study = "s".repeat(300);
    let cases: [(String, Vec<String>, &str); 6] = [
        ("../x".into(), vec!["a".into()], "study.name"),
        ("/tmp/absolute".into(), vec!["a".into()], "study.name"),
        ("a/b".into(), vec!["a".into()], "study.name"),
        (long_study, vec!["a".into()], "study.name"),
        ("ok".into(), vec![long_case], "case[0].name"),
        (
            "ok".into(),
            vec!["a".into(), "../up".into()],
            "case[1].name",
        ),
    ];
    for (study, case_names, field) in cases {
        let refs: Vec<&str> = case_names.iter().map(String::as_str).collect();
        let text = study_text(&study, 0.01, &refs);
        // the library refuses it when the file is read or its cases resolved
        let error = StudyFile::from_toml(&text, "test")
            .and_then(|f| f.cases().map(|_| ()))
            .expect_err("refused");
        assert!(
            error.to_string().contains(field),
            "{study:?}/{case_names:?}: {error} should name {field}"
        );
        // and the binary creates nothing, anywhere
        let dir = temp_dir("names");
        let file = write_study(&dir, &text);
        let out = dir.join("out");
        let output = Command::new(STUDY_BINARY)
            .arg("--config")
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .arg("--no-plots")
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(!output.status.success());
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(field), "stderr names {field}: {stderr}");
        assert!(!out.exists(), "{study:?}: created {}", out.display());
        assert_eq!(tree(&dir), vec![PathBuf::from("study.toml")]);
        assert!(!Path::new("/tmp/absolute").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn run_ids_are_allocated_exclusively_by_concurrent_threads() {
    let root = temp_dir("ids");
    std::fs::create_dir_all(root.join("s").join("run-0007")).unwrap();
    let ids: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..16)
            .map(|_| scope.spawn(|| RunDirectory::next_run_id(&root, "s").unwrap()))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut sorted = ids.clone();
    sorted.sort();
    sorted.dedup();
    assert_eq!(sorted.len(), 16, "every thread its own id: {ids:?}");
    // ids continue after the highest one present; each folder exists
    assert_eq!(sorted[0], "run-0008");
    assert_eq!(sorted[15], "run-0023");
    for id in &sorted {
        assert!(root.join("s").join(id).is_dir());
    }
    // a case folder is created exclusively: never reused
    RunDirectory::create(&root.join("s"), "run-0008", "case").unwrap();
    let again = RunDirectory::create(&root.join("s"), "run-0008", "case").unwrap_err();
    assert!(again.to_string().contains("never reused"), "{again}");
    std::fs::remove_dir_all(&root).unwrap();
}

fn concurrent_copies(copies: usize, record: &str) {
    let dir = temp_dir(&format!("concurrent{copies}{record}"));
    let cases = ["alpha", "beta"];
    let file = write_study(&dir, &study_text("race", 0.05, &cases));
    let out = dir.join("recordings");
    let children: Vec<_> = (0..copies)
        .map(|_| {
            Command::new(STUDY_BINARY)
                .arg("--config")
                .arg(&file)
                .arg("--out")
                .arg(&out)
                .arg("--no-plots")
                .arg("--jobs")
                .arg("2")
                .arg("--record")
                .arg(record)
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for child in children {
        let output = child.wait_with_output().unwrap();
        assert!(
            output.status.success(),
            "a copy failed: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let mut runs: Vec<PathBuf> = std::fs::read_dir(out.join("race"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    runs.sort();
    assert_eq!(runs.len(), copies, "one run per copy: {runs:?}");
    for run in &runs {
        for case in cases {
            if record == "none" {
                assert!(!run.join(case).exists(), "nothing recorded at `none`");
            } else {
                assert_case_complete(&run.join(case));
            }
        }
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap())
                .unwrap();
        assert_eq!(summary["cases"].as_array().unwrap().len(), cases.len());
        assert_eq!(summary["errors"].as_array().unwrap().len(), 0);
        assert_eq!(
            summary["run_id"],
            run.file_name().unwrap().to_str().unwrap()
        );
    }
    // no temporary file is left behind
    assert!(tree(&out)
        .iter()
        .all(|p| !p.to_string_lossy().contains(".tmp-")));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn two_concurrent_copies_of_a_study_each_get_their_own_run() {
    concurrent_copies(2, "steps");
}

#[test]
fn eight_concurrent_copies_of_a_study_each_get_their_own_run() {
    concurrent_copies(8, "steps");
}

/// Unrecorded runs too: each copy's summary in a run folder of its own (they once all wrote
/// `unrecorded/summary.json`, the last one winning).
#[test]
fn four_concurrent_unrecorded_copies_each_keep_their_summary() {
    concurrent_copies(4, "none");
}

/// Waits until `path` holds at least `bytes` bytes (or the child ends).
fn wait_for_size(child: &mut std::process::Child, path: &Path, bytes: u64) {
    let start = Instant::now();
    loop {
        let size = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
        if size >= bytes {
            return;
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!(
                "the run ended ({status}) before {} reached {bytes} bytes",
                path.display()
            );
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "{} stayed at {size} bytes",
            path.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Messages the `mcap` crate's lenient stream reader (no end magic required) reads from a
/// damaged file before it stops: what any reader could get without recovery. It also reads the
/// beginning of a last chunk cut off by the kill (its zstd frame decompresses as far as it
/// goes, and nothing checks the chunk's CRC), which recovery does not keep.
fn lenient_message_count(path: &Path) -> u64 {
    lenient_count_of(&std::fs::read(path).unwrap())
}

/// The lenient count of the file's whole top-level records only: every record whose stated
/// length fits in the file (found by walking the opcode and length fields from the magic, not
/// by the reader under test), so a cut-off last chunk counts for nothing. What recovery keeps.
fn whole_chunks_message_count(path: &Path) -> u64 {
    let bytes = std::fs::read(path).unwrap();
    let mut end = 8; // the magic
    while let Some(header) = bytes.get(end..end + 9) {
        let length = u64::from_le_bytes(header[1..9].try_into().unwrap());
        let Some(next) = (end as u64 + 9).checked_add(length) else {
            break;
        };
        if next > bytes.len() as u64 {
            break;
        }
        end = next as usize;
    }
    lenient_count_of(&bytes[..end])
}

/// `whipsim recover PATH`, run to its end.
fn recover(path: &Path) -> std::process::Output {
    Command::new(WHIPSIM)
        .arg("recover")
        .arg(path)
        .output()
        .unwrap()
}

fn lenient_count_of(bytes: &[u8]) -> u64 {
    let options = mcap::read::Options::IgnoreEndMagic.into();
    let Ok(stream) = mcap::MessageStream::new_with_options(bytes, options) else {
        return 0;
    };
    stream.take_while(|m| m.is_ok()).count() as u64
}

/// Starts the study binary on a 400 s study `name` with one case `long` (long enough that a
/// signal comes mid-run); returns the child and the case folder.
fn start_long_study(dir: &Path, name: &str, stderr: Stdio) -> (std::process::Child, PathBuf) {
    let file = write_study(dir, &study_text(name, 400.0, &["long"]));
    let out = dir.join("recordings");
    let child = Command::new(STUDY_BINARY)
        .arg("--config")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .arg("--no-plots")
        .stdout(Stdio::null())
        .stderr(stderr)
        .spawn()
        .unwrap();
    (child, out.join(name).join("run-0001").join("long"))
}

#[test]
fn after_kill_9_recover_makes_both_files_whole_up_to_the_last_chunk() {
    let dir = temp_dir("kill");
    let (mut child, case) = start_long_study(&dir, "killed", Stdio::null());
    let out = dir.join("recordings");
    // an MCAP chunk or more (4 MiB each before compression) and Rerun blocks on disk
    wait_for_size(&mut child, &case.join("run.mcap"), 1_500_000);
    wait_for_size(&mut child, &case.join("run.rrd"), 3_000_000);
    child.kill().unwrap(); // SIGKILL
    let status = child.wait().unwrap();
    assert!(!status.success());

    let mcap_path = case.join("run.mcap");
    let rrd_path = case.join("run.rrd");
    let before = std::fs::read(&mcap_path).unwrap();
    assert!(
        !matches!(mcap::Summary::read(&before), Ok(Some(_))),
        "a killed writer leaves no summary (else this test proves nothing)"
    );
    let lenient = lenient_message_count(&mcap_path);
    let whole = whole_chunks_message_count(&mcap_path);
    assert!(
        whole > 0 && whole <= lenient,
        "{whole} in whole chunks, {lenient} lenient"
    );
    let (rrd_messages_before, rrd_footer_before) = read_rrd(&rrd_path);
    assert!(!rrd_footer_before, "a killed writer leaves no .rrd footer");
    assert!(!case.join("summary.json").exists());

    let output = recover(&out.join("killed").join("run-0001"));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "recover: {stdout}{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(stdout.matches("repaired").count(), 2, "{stdout}");

    // the standard readers open both files
    let (topics, count) = read_mcap(&mcap_path);
    let end = run_end(&topics);
    assert_eq!(end["status"], "recovered");
    // every message of every whole chunk is kept (+ the end record); the lenient reader may
    // have read more from a cut-off last chunk (unchecked: its CRC is not on disk), never
    // fewer than what is kept
    assert_eq!(
        count,
        whole + 1,
        "{count} messages after, {whole} in whole chunks before ({lenient} lenient)"
    );
    // the steps are there without a gap, from step 0 to the last one recovered
    let energy: Vec<u32> = topics[schema::ENERGY_TOPIC].iter().map(|m| m.0).collect();
    assert!(energy.len() > 100, "{} steps", energy.len());
    assert!(energy.iter().enumerate().all(|(i, &s)| s as usize == i));
    // the step recover names is the last whole one: every per-step topic has it, and the
    // step after it, if any of it was kept, lacks at least one (the crash cut it short)
    let last_complete = end["steps"].as_u64().unwrap() as u32;
    let step_topics: Vec<&String> = topics
        .iter()
        .filter(|(t, m)| t.as_str() != schema::RUN_END_TOPIC && m.len().abs_diff(energy.len()) <= 1)
        .map(|(t, _)| t)
        .collect();
    assert!(step_topics.len() > 5, "{step_topics:?}");
    let has = |t: &String, step: u32| topics[t].iter().rev().any(|m| m.0 == step);
    for t in &step_topics {
        assert!(
            has(t, last_complete),
            "{t}: no message of step {last_complete}"
        );
    }
    let cut = step_topics
        .iter()
        .filter(|t| has(t, last_complete + 1))
        .count();
    assert!(
        cut < step_topics.len(),
        "step {} is whole, yet recover stops at {last_complete}",
        last_complete + 1
    );
    assert!(
        stdout.contains(&format!("every step up to step {last_complete} ")),
        "{stdout}"
    );
    assert_eq!(
        cut > 0,
        stdout.contains("of the next, cut short"),
        "{cut} topics of step {} kept: {stdout}",
        last_complete + 1
    );
    let last_energy = *energy.last().unwrap();
    assert!(last_energy == last_complete || last_energy == last_complete + 1);
    let (rrd_messages, rrd_footer) = read_rrd(&rrd_path);
    assert!(rrd_footer, "the repaired .rrd ends with its footer");
    assert_eq!(
        rrd_messages, rrd_messages_before,
        "every readable message kept"
    );
    // the originals are kept; the case folder says what happened
    assert!(case.join("run.mcap.damaged").exists() && case.join("run.rrd.damaged").exists());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(case.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["end"]["status"], "recovered");
    assert_eq!(summary["end"]["steps"], u64::from(last_complete));

    // a second recovery finds both files complete and leaves them alone: it only reads them
    // (it used to re-encode the whole .rrd into a temporary copy beside it and throw the copy
    // away, which failed in a folder the user cannot write to); the folder's entries untouched
    let folder_written = || std::fs::metadata(&case).unwrap().modified().unwrap();
    let before = folder_written();
    std::thread::sleep(std::time::Duration::from_millis(50));
    let again = recover(&case);
    let stdout = String::from_utf8_lossy(&again.stdout);
    assert!(again.status.success());
    assert_eq!(stdout.matches("complete").count(), 2, "{stdout}");
    assert_eq!(
        folder_written(),
        before,
        "a file was created or removed in the case folder: {stdout}"
    );
    if let Ok(keep) = std::env::var("WHIPSIM_TEST_KEEP") {
        let keep = PathBuf::from(keep);
        std::fs::create_dir_all(&keep).unwrap();
        for f in ["run.mcap", "run.rrd", "run.mcap.damaged", "run.rrd.damaged"] {
            std::fs::copy(case.join(f), keep.join(format!("killed-{f}"))).unwrap();
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A run killed in its first moments leaves an empty `run.mcap` (the MCAP writer had not
/// flushed yet; the `.rrd` had); a run folder can also hold a stray file named `.mcap` that is
/// not a recording. Recovery repairs every other file all the same, turns the empty archive
/// into one the standard reader opens (its `/run/end` says it was recovered), leaves the
/// stray file as it is, names it, and exits with status 1.
#[test]
fn recover_repairs_every_file_it_can_an_empty_archive_included_and_names_the_one_it_cannot() {
    let dir = temp_dir("partial");
    let file = write_study(&dir, &study_text("partial", 0.05, &["early", "late"]));
    let out = dir.join("recordings");
    let status = Command::new(STUDY_BINARY)
        .arg("--config")
        .arg(&file)
        .arg("--out")
        .arg(&out)
        .args(["--no-plots", "--record", "summary"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let run = out.join("partial").join("run-0001");
    // the state `kill -9` leaves: `early` killed before its MCAP writer wrote anything, `late`
    // in the middle of both files (neither closed)
    let early = run.join("early");
    let late = run.join("late");
    std::fs::write(early.join("run.mcap"), b"").unwrap();
    for (path, keep) in [
        (late.join("run.mcap"), 0.6),
        (late.join("run.rrd"), 0.6),
        (early.join("run.rrd"), 0.6),
    ] {
        let bytes = std::fs::read(&path).unwrap();
        std::fs::write(&path, &bytes[..(keep * bytes.len() as f64) as usize]).unwrap();
    }
    for case in [&early, &late] {
        std::fs::remove_file(case.join("summary.json")).unwrap();
    }
    let stray = run.join("notes.mcap");
    std::fs::write(&stray, "not a recording\n").unwrap();

    let output = recover(&run);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stdout}{stderr}");
    assert_eq!(stdout.matches("repaired").count(), 4, "{stdout}");
    assert!(
        stdout.contains("failed") && stdout.contains("notes.mcap") && stderr.contains("1 of 5"),
        "the file not recovered is named: {stdout}{stderr}"
    );
    assert_eq!(std::fs::read(&stray).unwrap(), b"not a recording\n");
    assert!(!run.join("notes.mcap.damaged").exists());
    let (topics, count) = read_mcap(&early.join("run.mcap"));
    assert_eq!(count, 1, "the empty archive holds the end record only");
    assert_eq!(run_end(&topics)["status"], "recovered");
    let (topics, _) = read_mcap(&late.join("run.mcap"));
    assert_eq!(run_end(&topics)["status"], "recovered");
    for case in [&early, &late] {
        let (messages, footer) = read_rrd(&case.join("run.rrd"));
        assert!(messages > 0 && footer, "{}", case.display());
        assert!(case.join("summary.json").exists(), "{}", case.display());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// SIGTERM is what `kill` and Slurm (at a job's time limit, or `scancel`) send; SIGINT is
/// Ctrl-C. Either stops the run after the current step with both files closed: the standard
/// readers open them without `whipsim recover`.
fn a_signal_stops_the_run_with_closed_files(signal: i32, name: &str) {
    let dir = temp_dir(name);
    let (mut child, case) = start_long_study(&dir, name, Stdio::piped());
    wait_for_size(&mut child, &case.join("run.mcap"), 1_500_000);
    // SAFETY: kill(2) on the pid of a child this test spawned and has not yet reaped
    let sent = unsafe { libc::kill(child.id() as libc::pid_t, signal) };
    assert_eq!(sent, 0, "kill({signal})");
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(1),
        "a case that did not complete: {stderr}"
    );
    assert!(
        stderr.contains("case long interrupted after step") && stderr.contains("files are closed"),
        "one line says where and what is kept: {stderr}"
    );
    let (topics, count) = read_mcap(&case.join("run.mcap"));
    let end = run_end(&topics);
    assert_eq!(end["status"], "interrupted", "{end}");
    let energy = topics[schema::ENERGY_TOPIC].len() as u64;
    assert!(
        energy > 100 && count > energy,
        "{energy} steps, {count} messages"
    );
    let (messages, footer) = read_rrd(&case.join("run.rrd"));
    assert!(footer && messages > 0, "the .rrd is closed with its footer");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(case.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["end"]["status"], "interrupted");
    assert!(
        !case.join("run.mcap.damaged").exists(),
        "nothing needed recovery"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigterm_stops_the_run_after_the_current_step_with_both_files_closed() {
    a_signal_stops_the_run_with_closed_files(libc::SIGTERM, "sigterm");
}

#[test]
fn sigint_stops_the_run_after_the_current_step_with_both_files_closed() {
    a_signal_stops_the_run_with_closed_files(libc::SIGINT, "sigint");
}

#[test]
fn a_write_error_stops_the_run_naming_the_file_and_the_os_error() {
    let dir = temp_dir("fsize");
    let file = write_study(&dir, &study_text("limited", 400.0, &["long"]));
    let out = dir.join("recordings");
    // a real write error on a real file: the file-size limit (RLIMIT_FSIZE, 8 MiB) makes a
    // write past it fail with EFBIG; SIGXFSZ is ignored so the process sees the error
    let script = format!(
        "trap '' XFSZ; ulimit -f 8192; exec '{STUDY_BINARY}' --config '{}' --out '{}' --no-plots",
        file.display(),
        out.display()
    );
    let started = Instant::now();
    let output = Command::new("bash")
        .arg("-c")
        .arg(&script)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{stderr}");
    // it stopped at once: far short of 400 s simulated (800 000 steps)
    assert!(started.elapsed() < Duration::from_secs(300));
    assert!(
        stderr.contains("os error 27"),
        "the OS error is named: {stderr}"
    );
    assert!(
        stderr.contains("run.mcap") || stderr.contains("run.rrd"),
        "the file is named: {stderr}"
    );
    assert!(
        stderr.contains("stopped after step"),
        "how far it got: {stderr}"
    );
    assert!(!stderr.contains("failed to start"), "{stderr}");
    let case = out.join("limited").join("run-0001").join("long");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(case.join("summary.json")).unwrap()).unwrap();
    assert_ne!(summary["case"]["status"], "completed");
    // what was written is recoverable
    let output = recover(&case);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (topics, _) = read_mcap(&case.join("run.mcap"));
    assert!(topics[schema::ENERGY_TOPIC].len() > 100);
    let (messages, footer) = read_rrd(&case.join("run.rrd"));
    assert!(messages > 0 && footer);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A real full disk: a 4 MiB tmpfs. Needs root (it mounts one), so it is run by hand:
/// `cargo test --release --test recording_durable -- --ignored`.
#[test]
#[ignore = "needs root: mounts a 4 MiB tmpfs"]
fn a_full_disk_stops_the_run_naming_the_file_and_the_os_error() {
    full_disk("4m");
}

/// A disk that fills before the MCAP writer's configured chunk (4 MiB of messages) could be
/// written once: its first chunks are smaller (256 KiB, doubling), so whole steps are still
/// on disk to recover (before, none: the first chunk never reached the disk).
#[test]
#[ignore = "needs root: mounts a 1 MiB tmpfs"]
fn a_full_disk_smaller_than_one_mcap_chunk_still_leaves_whole_steps() {
    full_disk("1m");
}

/// The run on a tmpfs of `size` until the disk is full, then recovery in place (refused) and
/// of a copy (every whole step back).
fn full_disk(size: &str) {
    let dir = temp_dir(&format!("full-{size}"));
    let file = write_study(&dir, &study_text("full", 400.0, &["long"]));
    let disk = dir.join("disk");
    std::fs::create_dir_all(&disk).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
        .arg(&disk)
        .status()
        .unwrap();
    assert!(mounted.success(), "mount -t tmpfs failed (not root?)");
    let output = Command::new(STUDY_BINARY)
        .arg("--config")
        .arg(&file)
        .arg("--out")
        .arg(&disk)
        .arg("--no-plots")
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    let case = disk.join("full").join("run-0001").join("long");
    let copy = dir.join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    for f in ["run.mcap", "run.rrd", "config.toml"] {
        std::fs::copy(case.join(f), copy.join(f)).unwrap();
    }
    let summary = std::fs::read_to_string(case.join("summary.json")).ok();
    // recovery in place on the still-full disk cannot write its repaired copies: it says so,
    // with the OS error and what to do, and leaves the files as they were, no temporary behind
    let sizes = |dir: &Path| -> Vec<(String, u64)> {
        let mut v: Vec<(String, u64)> = std::fs::read_dir(dir)
            .unwrap()
            .flatten()
            .map(|e| {
                (
                    e.file_name().to_string_lossy().into_owned(),
                    e.metadata().unwrap().len(),
                )
            })
            .collect();
        v.sort();
        v
    };
    let before = sizes(&case);
    let in_place = recover(&case);
    let said = String::from_utf8_lossy(&in_place.stdout).into_owned()
        + &String::from_utf8_lossy(&in_place.stderr);
    assert!(!in_place.status.success(), "{said}");
    assert!(
        said.contains("No space left on device (os error 28)") && said.contains("free about"),
        "{said}"
    );
    assert_eq!(sizes(&case), before, "left as it was: {said}");
    let unmounted = Command::new("umount").arg(&disk).status().unwrap();
    assert!(unmounted.success());
    assert!(!output.status.success());
    assert!(stderr.contains("os error 28"), "{stderr}");
    assert!(
        stderr.contains("run.mcap") || stderr.contains("run.rrd"),
        "{stderr}"
    );
    assert!(stderr.contains("stopped after step"), "{stderr}");
    assert!(!stderr.contains("failed to start"), "{stderr}");
    // a summary that could be written is whole JSON, never empty
    if let Some(text) = summary {
        serde_json::from_str::<serde_json::Value>(&text).expect("summary.json is whole");
    }
    let output = recover(&copy);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (topics, _) = read_mcap(&copy.join("run.mcap"));
    assert!(topics[schema::ENERGY_TOPIC].len() > 100);
    let (messages, footer) = read_rrd(&copy.join("run.rrd"));
    assert!(messages > 0 && footer);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `whipsim recover` on a run that is still going leaves its files alone: it used to "repair"
/// the open `.mcap` by renaming it, and the run went on writing into the renamed original
/// (`run.mcap.damaged`, complete at the end) while `run.mcap` stopped where the run was then.
/// `export` says that the run is still writing the file instead of calling it cut off. Once
/// the run has closed its files (SIGTERM), both find them complete.
#[test]
fn recover_and_export_leave_a_file_that_is_still_being_written_alone() {
    let dir = temp_dir("live");
    let (mut child, case) = start_long_study(&dir, "live", Stdio::null());
    wait_for_size(&mut child, &case.join("run.mcap"), 1_500_000);
    wait_for_size(&mut child, &case.join("run.rrd"), 1_000_000);
    let live = recover(&case);
    let stdout = String::from_utf8_lossy(&live.stdout);
    assert_eq!(live.status.code(), Some(1), "{stdout}");
    assert_eq!(stdout.matches("in use").count(), 2, "{stdout}");
    assert!(!case.join("run.mcap.damaged").exists() && !case.join("run.rrd.damaged").exists());
    let export = Command::new(WHIPSIM)
        .args(["export", "--format", "csv", "--out"])
        .arg(dir.join("live.csv"))
        .arg(&case)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&export.stderr);
    assert!(!export.status.success(), "{stderr}");
    assert!(stderr.contains("still writing"), "{stderr}");
    assert!(child.try_wait().unwrap().is_none(), "the run went on");
    // SAFETY: kill(2) on the pid of a child this test spawned and has not yet reaped
    assert_eq!(
        unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGTERM) },
        0
    );
    child.wait().unwrap();
    let again = recover(&case);
    let stdout = String::from_utf8_lossy(&again.stdout);
    assert!(again.status.success(), "{stdout}");
    assert_eq!(stdout.matches("complete").count(), 2, "{stdout}");
    let (topics, _) = read_mcap(&case.join("run.mcap"));
    assert_eq!(run_end(&topics)["status"], "interrupted");
    std::fs::remove_dir_all(&dir).unwrap();
}
