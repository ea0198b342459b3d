//! Recording tests: a short run is recorded to MCAP and `.rrd` and read back (the MCAP with the
//! `mcap` crate and the CDR decoder) and compared value by value with what the solver itself
//! produced; failed, interrupted and panicking runs leave complete files whose last record says
//! why the run stopped.

mod recording_rig;

use recording_rig as rig;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use whipsim::recording::cdr::decode_string;
use whipsim::recording::compare::compare;
use whipsim::recording::mcap_read::{messages_of_bytes, MessageFile, RecordingHead};
use whipsim::recording::replay::{read_metadata, replay, RecordedPlan, RunMetadata};
use whipsim::recording::{
    install_interrupt_handler, schema, Channel, ChannelPlan, ProgressObserver, Recorder,
    RecordingError, RecordingLevel, RecordingSettings, RunDirectory, StepRange,
};
use whipsim::solver::{
    IterationEvent, NewtonSettings, Observer, ObserverError, Observers, StepEvent,
};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("whipsim-recording-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// One Newton iteration as the solver reported it: step, global iteration, residual norm,
/// increment norm, residual vector.
type CapturedIteration = (usize, u64, f64, f64, Option<Vec<f64>>);

/// What the solver produced, captured by a plain observer.
#[derive(Default)]
struct Capture {
    steps: Vec<CapturedStep>,
    iterations: Vec<CapturedIteration>,
    stop_after: Option<(usize, Arc<AtomicBool>)>,
}

struct CapturedStep {
    step: usize,
    time: f64,
    x: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    forces: Vec<Vec<Vec<f64>>>,
    kinetic: f64,
    dissipated: f64,
    /// Dissipated by `hull_damping/viscous`, J.
    viscous: f64,
}

impl Capture {
    fn take(&mut self, e: &StepEvent) {
        self.steps.push(CapturedStep {
            step: e.step,
            time: e.time,
            x: e.x.to_vec(),
            v: e.v.to_vec(),
            a: e.a.to_vec(),
            forces: e.system.component_forces().to_vec(),
            kinetic: e.energy.kinetic_j,
            dissipated: e.energy.dissipated_j,
            viscous: e
                .energy
                .components
                .iter()
                .find(|c| c.name == "hull_damping/viscous")
                .map_or(f64::NAN, |c| c.dissipated_j),
        });
    }
}

impl Observer for Capture {
    fn on_start(&mut self, s: &whipsim::solver::RunStart) -> Result<(), ObserverError> {
        self.take(&s.initial);
        Ok(())
    }
    fn on_iteration(&mut self, e: &IterationEvent) -> Result<(), ObserverError> {
        self.iterations.push((
            e.step,
            e.global_iteration,
            e.residual_norm_inf,
            e.increment_norm_inf,
            e.residual.map(<[f64]>::to_vec),
        ));
        Ok(())
    }
    fn on_step(&mut self, e: &StepEvent) -> Result<(), ObserverError> {
        self.take(e);
        if let Some((k, flag)) = &self.stop_after {
            if e.step >= *k {
                flag.store(true, Ordering::Relaxed);
            }
        }
        Ok(())
    }
}

/// A recording read back with the `mcap` crate's reader and decoded by the plan stored in
/// its channels.
struct Messages {
    /// Per topic: (sequence, log time, flat values).
    by_topic: BTreeMap<String, Vec<(u32, u64, Vec<f64>)>>,
    channels: BTreeMap<String, Channel>,
    plan: ChannelPlan,
    counts: BTreeMap<String, u64>,
    summary: mcap::Summary,
    end: Vec<String>,
}

fn read_mcap(path: &Path) -> Messages {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes)
        .expect("summary readable")
        .expect("the file has a summary section");
    // a run refused at its start has no run metadata and no planned channel
    let recorded = RunMetadata::from_records(&read_metadata(&bytes).unwrap())
        .ok()
        .map(|meta| RecordedPlan::read(&bytes, &meta).unwrap());
    let mut by_topic: BTreeMap<String, Vec<(u32, u64, Vec<f64>)>> = BTreeMap::new();
    let mut end = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.expect("every message reads");
        if m.channel.topic == schema::RUN_END_TOPIC {
            end.push(decode_string(&m.data).unwrap());
            continue;
        }
        let recorded = recorded.as_ref().expect("run metadata before any message");
        let (_, values) = recorded.decode(&m).unwrap().expect("a planned channel");
        by_topic
            .entry(m.channel.topic.clone())
            .or_default()
            .push((m.sequence, m.log_time, values));
    }
    let stats = summary.stats.clone().expect("statistics");
    let counts = stats
        .channel_message_counts
        .iter()
        .map(|(id, n)| (summary.channels[id].topic.clone(), *n))
        .collect();
    let plan = recorded.map_or(
        ChannelPlan {
            channels: Vec::new(),
            nodes: 0,
            dof_order: Vec::new(),
        },
        |r| r.plan,
    );
    let channels = plan
        .channels
        .iter()
        .map(|c| (c.topic.clone(), c.clone()))
        .collect();
    Messages {
        by_topic,
        channels,
        plan,
        counts,
        summary,
        end,
    }
}

/// The offset of field `field` of part `part` (`""`: a top-level field) in a channel's flat
/// messages.
fn offset(channel: &Channel, part: &str, field: &str) -> usize {
    let mut at = 0;
    for p in &channel.message.parts {
        for f in &p.fields {
            let hit = if part.is_empty() {
                p.nested.is_none() && f.name == field
            } else {
                p.name == part && f.name == field
            };
            if hit {
                return at;
            }
            at += f.count();
        }
    }
    panic!("{}: no field {part}.{field}", channel.topic)
}

/// A nodal vector (plan order) back on the global DOF numbering.
fn global(plan: &ChannelPlan, values: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; plan.dof_order.len()];
    for (k, &i) in plan.dof_order.iter().enumerate() {
        out[i] = values[k];
    }
    out
}

fn last_record(m: &Messages) -> serde_json::Value {
    serde_json::from_str(m.end.last().expect("a /run/end message")).unwrap()
}

/// The `.rrd` starts with the stream header and ends with the stream footer
/// (`RRF2` `FOOT`, one entry): the stream was closed cleanly.
fn assert_rrd_complete(path: &Path) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.len() > 1000,
        "{} is {} bytes",
        path.display(),
        bytes.len()
    );
    assert_eq!(&bytes[..4], b"RRF2", "stream header");
    let tail = &bytes[bytes.len() - 12..];
    assert_eq!(&tail[..8], b"RRF2FOOT", "stream footer");
    assert_eq!(u32::from_le_bytes(tail[8..12].try_into().unwrap()), 1);
}

/// With `WHIPSIM_TEST_KEEP=<dir>`, copies a test's files there (to look at them with the
/// official tools).
fn keep(dir: &Path, name: &str) {
    let Ok(keep) = std::env::var("WHIPSIM_TEST_KEEP") else {
        return;
    };
    let keep = PathBuf::from(keep);
    std::fs::create_dir_all(&keep).unwrap();
    for ext in ["rrd", "mcap"] {
        let from = dir.join(format!("run.{ext}"));
        if from.exists() {
            std::fs::copy(from, keep.join(format!("{name}.{ext}"))).unwrap();
        }
    }
}

fn record(
    name: &str,
    options: &rig::RigOptions,
    settings: RecordingSettings,
    steps: usize,
    stop_after: Option<usize>,
) -> (PathBuf, Capture, whipsim::solver::RunReport) {
    let dir = temp_dir(name);
    let mut analysis = rig::analysis(options);
    let n = analysis.system.dimension();
    let context = rig::context("tests", name, options, n);
    let mut recorder = Recorder::to_files(
        settings,
        context,
        Some(&dir.join("run.rrd")),
        Some(&dir.join("run.mcap")),
    )
    .unwrap();
    let mut capture = Capture {
        stop_after: stop_after.map(|k| (k, analysis.stop_flag())),
        ..Default::default()
    };
    let mut progress = ProgressObserver::hidden();
    let report = {
        let mut observers = Observers::new()
            .with(&mut recorder)
            .with(&mut capture)
            .with(&mut progress);
        analysis.run(steps, &mut observers)
    };
    keep(&dir, name);
    (dir, capture, report)
}

#[test]
fn round_trip_every_value_equals_the_solvers_own() {
    let options = rig::RigOptions::default();
    let steps = 40;
    let (dir, capture, report) = record(
        "roundtrip",
        &options,
        RecordingSettings::with_level(RecordingLevel::Full),
        steps,
        None,
    );
    assert_eq!(report.status, "completed");
    let m = read_mcap(&dir.join("run.mcap"));
    let system = rig::system(&options);
    let dof_names = system.dof_names().to_vec();
    let n = dof_names.len();
    assert_eq!(n, 3 * 6 + 1);

    // topics and counts
    let per_step = steps as u64 + 1;
    for topic in [
        "/state/displacement",
        "/state/velocity",
        "/state/acceleration",
        "/forces/hull",
        "/forces/hull_damping",
        "/forces/bubble_load",
        "/forces/absorber",
        "/energy",
        "/bubble",
        "/hull/modal",
        "/hull/section_loads",
        "/newton/step",
    ] {
        assert_eq!(m.counts.get(topic), Some(&per_step), "{topic}");
    }
    let iterations = capture.iterations.len() as u64;
    assert!(iterations >= 2 * steps as u64);
    assert_eq!(m.counts["/newton/iteration"], iterations);
    assert_eq!(m.counts["/newton/residual"], iterations);
    assert_eq!(m.counts[schema::RUN_END_TOPIC], 1);
    let stats = m.summary.stats.clone().unwrap();
    assert_eq!(stats.attachment_count, 1);
    assert!(m
        .summary
        .chunk_indexes
        .iter()
        .all(|c| c.compression == "zstd"));
    for (id, schema_) in &m.summary.schemas {
        assert_eq!(schema_.encoding, "ros2msg", "schema {id}");
        assert!(
            schema_.name.starts_with("whipsim_msgs/msg/") || schema_.name == "std_msgs/msg/String",
            "{}",
            schema_.name
        );
    }
    for c in m.summary.channels.values() {
        assert_eq!(c.message_encoding, "cdr");
    }
    // the schemas are self-describing: fixed-length arrays per DOF kind, units as comments,
    // nested definitions after the separator
    let schema_of = |topic: &str| {
        let c = m
            .summary
            .channels
            .values()
            .find(|c| c.topic == topic)
            .unwrap();
        let s = c.schema.as_ref().unwrap();
        String::from_utf8(s.data.to_vec()).unwrap()
    };
    let text = schema_of("/state/displacement");
    assert!(text.contains("float64[3] w  # m\n"), "{text}");
    assert!(text.contains("float64[3] theta_y  # rad\n"), "{text}");
    assert!(text.contains("float64[1] devices"), "{text}");
    let text = schema_of("/forces/hull");
    assert!(text.contains("whipsim_msgs/NodalForce elastic\n"), "{text}");
    assert!(
        text.contains("MSG: whipsim_msgs/NodalForce\nfloat64[3] u  # N\n"),
        "{text}"
    );

    // state: bit-identical x, v, a; log time = simulation time; sequence = step
    for (topic, pick) in [
        ("/state/displacement", 0),
        ("/state/velocity", 1),
        ("/state/acceleration", 2),
    ] {
        for (message, expected) in m.by_topic[topic].iter().zip(&capture.steps) {
            assert_eq!(message.0 as usize, expected.step);
            assert_eq!(message.1, (expected.time * 1e9).round() as u64);
            let want = [&expected.x, &expected.v, &expected.a][pick];
            assert_eq!(&global(&m.plan, &message.2), want, "{topic}");
        }
    }
    // forces: every component of every model, bit-identical, at fixed length
    for (model_index, model) in system.models().iter().enumerate() {
        let topic = format!("/forces/{}", model.name);
        let Some(messages) = m.by_topic.get(&topic) else {
            assert!(model.components.is_empty());
            continue;
        };
        for (message, expected) in messages.iter().zip(&capture.steps) {
            assert_eq!(message.2.len(), model.components.len() * n);
            for (c, component) in message.2.chunks(n).enumerate() {
                assert_eq!(
                    global(&m.plan, component),
                    expected.forces[model_index][c],
                    "{} step {}",
                    model.name,
                    expected.step
                );
            }
        }
    }
    // energy: one named field per term
    let energy = &m.channels["/energy"];
    let (kinetic, dissipated) = (
        offset(energy, "", "kinetic_j"),
        offset(energy, "", "dissipated_j"),
    );
    let viscous = offset(energy, "dissipated_by", "hull_damping_viscous");
    for (message, expected) in m.by_topic["/energy"].iter().zip(&capture.steps) {
        assert_eq!(message.2[kinetic], expected.kinetic);
        assert_eq!(message.2[dissipated], expected.dissipated);
        assert_eq!(message.2[viscous], expected.viscous);
    }
    // hull: modal coordinate q = (Mφ)·x and section loads from the context's function
    let mode = rig::two_node_mode(options.nodes, n);
    let loads = rig::section_loads(options.nodes);
    let modal = &m.channels["/hull/modal"];
    let (q, q_dot) = (
        offset(modal, "two_node_vertical", "q"),
        offset(modal, "two_node_vertical", "q_dot"),
    );
    for (message, expected) in m.by_topic["/hull/modal"].iter().zip(&capture.steps) {
        assert_eq!(message.2[q], mode.project(&expected.x));
        assert_eq!(message.2[q_dot], mode.project(&expected.v));
    }
    let sections = &m.channels["/hull/section_loads"];
    let (shear, moment) = (
        offset(sections, "", "vertical_shear_n"),
        offset(sections, "", "vertical_moment_nm"),
    );
    for (message, expected) in m.by_topic["/hull/section_loads"].iter().zip(&capture.steps) {
        let l = loads(&expected.x);
        assert_eq!(message.2[shear + 1], l[1].vertical_shear_n);
        assert_eq!(message.2[moment], l[0].vertical_moment_nm);
    }
    assert!(sections.groups[0].labels[0] == "s00@x=5.00m");
    // the bubble: typed fields, its centre and radius
    let bubble = &m.channels["/bubble"];
    let (radius, centre_z) = (
        offset(bubble, "", "radius_m"),
        offset(bubble, "", "centre_z_m"),
    );
    for (message, expected) in m.by_topic["/bubble"].iter().zip(&capture.steps) {
        assert_eq!(message.2[radius], rig::RigBubble::radius(expected.time));
        assert_eq!(message.2[centre_z], -20.0 + expected.time);
    }
    // Newton iterations: norms and residual vectors on the global iteration counter
    let newton = &m.channels["/newton/iteration"];
    let (step, residual_norm, increment_norm) = (
        offset(newton, "", "step"),
        offset(newton, "", "residual_norm_inf"),
        offset(newton, "", "increment_norm_inf"),
    );
    for (message, captured) in m.by_topic["/newton/iteration"]
        .iter()
        .zip(&capture.iterations)
    {
        assert_eq!(message.0 as u64, captured.1);
        assert_eq!(message.2[step], captured.0 as f64);
        assert_eq!(message.2[residual_norm], captured.2);
        assert_eq!(message.2[increment_norm], captured.3);
    }
    for (message, captured) in m.by_topic["/newton/residual"]
        .iter()
        .zip(&capture.iterations)
    {
        assert_eq!(Some(global(&m.plan, &message.2)), captured.4);
    }
    // metadata and the final record
    let bytes = std::fs::read(dir.join("run.mcap")).unwrap();
    let meta = read_metadata(&bytes).unwrap();
    let run = &meta[schema::RUN_METADATA];
    assert_eq!(run["crate_version"], env!("CARGO_PKG_VERSION"));
    assert!(!run["git_revision"].is_empty());
    assert!(run["resolved_config"].contains("[rig]"));
    assert_eq!(meta[schema::RUN_END_METADATA]["status"], "completed");
    // the head read from the summary section equals the one a scan of every record finds,
    // in the file and in memory; the streamed messages are the in-memory reader's
    let mcap_path = dir.join("run.mcap");
    let head = RecordingHead::from_bytes(&bytes).unwrap();
    assert_eq!(head.metadata, meta);
    assert_eq!(
        head.channels.len(),
        m.channels.len() + 1,
        "every planned channel, /run/end"
    );
    assert!(head.channels.windows(2).all(|w| w[0].id < w[1].id));
    let from_summary = RecordingHead::from_summary(&mcap_path).unwrap();
    assert_eq!(from_summary.as_ref(), Some(&head));
    assert_eq!(RecordingHead::from_scan(&mcap_path).unwrap(), head);
    let streamed: Vec<_> = MessageFile::open(&mcap_path)
        .unwrap()
        .map(|m| m.unwrap())
        .collect();
    let in_memory: Vec<_> = messages_of_bytes(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .collect();
    assert_eq!(streamed.len(), in_memory.len());
    assert!(streamed
        .iter()
        .zip(&in_memory)
        .all(|(a, b)| a.channel.id == b.channel.id
            && a.sequence == b.sequence
            && a.log_time == b.log_time
            && a.data == b.data));
    // a copy cut in its middle has no summary: the head then comes from the scan, which
    // reports the cut with the file's name
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    assert_eq!(RecordingHead::from_summary(&cut).unwrap(), None);
    let err = RecordingHead::from_file(&cut).unwrap_err().to_string();
    assert!(err.contains("cut.mcap"), "{err}");
    let end = last_record(&m);
    assert_eq!(end["status"], "completed");
    assert_eq!(end["steps"], steps);
    assert_rrd_complete(&dir.join("run.rrd"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_diverging_run_leaves_complete_files_up_to_the_failure() {
    let options = rig::RigOptions {
        fault_after_s: Some(0.0125),
        ..Default::default()
    };
    let (dir, capture, report) = record(
        "diverging",
        &options,
        RecordingSettings::with_level(RecordingLevel::Summary),
        100,
        None,
    );
    assert_eq!(report.status, "failed");
    let last_ok = capture.steps.last().unwrap().step;
    assert_eq!(last_ok, 12, "steps at t ≤ 0.0125 s succeed");
    let m = read_mcap(&dir.join("run.mcap"));
    assert_eq!(m.counts["/energy"], last_ok as u64 + 1);
    let end = last_record(&m);
    assert_eq!(end["status"], "failed");
    assert_eq!(end["steps"], last_ok);
    let description = end["description"].as_str().unwrap();
    assert!(
        description.contains("step 13") && description.contains("non-finite"),
        "{description}"
    );
    // the failed step's iterations are kept even at level summary
    let channel = &m.channels["/newton/iteration"];
    let (step, norm) = (
        offset(channel, "", "step"),
        offset(channel, "", "residual_norm_inf"),
    );
    let failed: Vec<&Vec<f64>> = m.by_topic["/newton/iteration"]
        .iter()
        .map(|n| &n.2)
        .filter(|v| v[step] == 13.0)
        .collect();
    assert!(!failed.is_empty());
    assert!(failed.last().unwrap()[norm].is_infinite());
    assert_rrd_complete(&dir.join("run.rrd"));

    // no Newton iteration allowed: the first step fails
    let options = rig::RigOptions {
        newton: NewtonSettings {
            max_iterations: 0,
            ..Default::default()
        },
        ..Default::default()
    };
    let (dir2, _, report) = record(
        "zero-iterations",
        &options,
        RecordingSettings::default(),
        10,
        None,
    );
    assert_eq!(report.status, "failed");
    let m = read_mcap(&dir2.join("run.mcap"));
    assert_eq!(m.counts["/state/displacement"], 1);
    let end = last_record(&m);
    assert!(end["description"]
        .as_str()
        .unwrap()
        .contains("did not converge in 0"));
    assert_rrd_complete(&dir2.join("run.rrd"));
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir2);
}

#[test]
fn an_interrupted_run_says_so_and_keeps_every_step() {
    let options = rig::RigOptions::default();
    let (dir, capture, report) = record(
        "interrupted",
        &options,
        RecordingSettings::default(),
        1000,
        Some(7),
    );
    assert_eq!(report.status, "interrupted");
    assert_eq!(capture.steps.last().unwrap().step, 7);
    let m = read_mcap(&dir.join("run.mcap"));
    assert_eq!(m.counts["/state/displacement"], 8);
    let end = last_record(&m);
    assert_eq!(end["status"], "interrupted");
    assert_eq!(end["steps"], 7);
    assert_rrd_complete(&dir.join("run.rrd"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_panicking_run_still_closes_both_files() {
    let options = rig::RigOptions {
        fault_after_s: Some(0.0045),
        panic: true,
        ..Default::default()
    };
    let dir = temp_dir("panic");
    let (rrd, mcap_path) = (dir.join("run.rrd"), dir.join("run.mcap"));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let mut analysis = rig::analysis(&options);
        let n = analysis.system.dimension();
        let mut recorder = Recorder::to_files(
            RecordingSettings::default(),
            rig::context("tests", "panic", &options, n),
            Some(&rrd),
            Some(&mcap_path),
        )
        .unwrap();
        analysis.run(100, &mut recorder)
    }));
    assert!(result.is_err(), "the fault model panics");
    keep(&dir, "panic");
    let m = read_mcap(&mcap_path);
    assert_eq!(
        m.counts["/state/displacement"], 5,
        "steps 0..=4 before the panic"
    );
    let end = last_record(&m);
    assert_eq!(end["status"], "panicked");
    assert_eq!(end["steps"], 4);
    assert_rrd_complete(&rrd);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn decimation_and_trace_select_steps_and_residuals() {
    let options = rig::RigOptions::default();
    let settings = RecordingSettings {
        every: 5,
        trace: Some(StepRange { start: 7, end: 9 }),
        ..Default::default()
    };
    let (dir, capture, _) = record("decimated", &options, settings, 23, None);
    let m = read_mcap(&dir.join("run.mcap"));
    let steps: Vec<u32> = m.by_topic["/state/displacement"]
        .iter()
        .map(|s| s.0)
        .collect();
    assert_eq!(steps, vec![0, 5, 7, 8, 10, 15, 20, 23]);
    // residual vectors only for the traced steps, norms for every recorded step
    let traced = capture
        .iterations
        .iter()
        .filter(|i| (7..9).contains(&i.0))
        .count() as u64;
    assert_eq!(m.counts["/newton/residual"], traced);
    let recorded_steps = [5, 7, 8, 10, 15, 20];
    let norms = capture
        .iterations
        .iter()
        .filter(|i| recorded_steps.contains(&i.0))
        .count() as u64;
    assert_eq!(m.counts["/newton/iteration"], norms);
    // the last step, added at the end, carries its own iteration count
    let last = &m.by_topic["/newton/step"].last().unwrap().2;
    let expected = capture.iterations.iter().filter(|i| i.0 == 23).count() - 1;
    assert_eq!(last, &vec![expected as f64]);

    // level summary: no per-DOF topics, and no channel without a message

    let (dir2, _, _) = record(
        "summary",
        &options,
        RecordingSettings::with_level(RecordingLevel::Summary),
        10,
        None,
    );
    let m = read_mcap(&dir2.join("run.mcap"));
    assert!(!m.counts.keys().any(|t| t.starts_with("/state")));
    assert!(!m.counts.keys().any(|t| t.starts_with("/forces/")));
    assert!(!m.counts.contains_key("/newton/iteration"));
    assert_eq!(m.summary.channels.len(), m.counts.len());
    assert!(m.counts.values().all(|&c| c > 0));
    assert_eq!(m.counts["/energy"], 11);
    assert_eq!(m.counts["/hull/modal"], 11);
    assert_eq!(m.counts["/hull/section_loads"], 11);
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&dir2);
}

#[test]
fn run_directory_replay_and_compare() {
    let root = temp_dir("rundir");
    let mut paths = Vec::new();
    for (run, damping) in [("a", 50.0), ("b", 500.0)] {
        let options = rig::RigOptions {
            damping,
            ..Default::default()
        };
        let dir = RunDirectory::create(&root, "study", run).unwrap();
        let mut analysis = rig::analysis(&options);
        let n = analysis.system.dimension();
        let mut recorder = Recorder::in_directory(
            RecordingSettings::default(),
            rig::context("study", run, &options, n),
            &dir,
        )
        .unwrap();
        let report = analysis.run(30, &mut recorder);
        dir.add_report(&report).unwrap();
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.summary()).unwrap()).unwrap();
        assert_eq!(summary["end"]["status"], "completed");
        assert_eq!(summary["report"]["steps"], 30);
        assert_eq!(summary["recording"]["statistics"]["steps_recorded"], 31);
        assert!(std::fs::read_to_string(dir.config())
            .unwrap()
            .contains("damping"));
        assert_rrd_complete(&dir.rrd());
        paths.push(dir.mcap());
    }
    assert!(
        RunDirectory::create(&root, "study", "a").is_err(),
        "never overwrite a run"
    );
    assert!(RunDirectory::create(&root, "../x", "a").is_err());

    let replayed = root.join("replay.rrd");
    let stats = replay(&paths[0], &replayed).unwrap();
    assert_eq!(stats.steps, 31);
    assert_rrd_complete(&replayed);

    let same = compare(&paths[0], &paths[0], None).unwrap();
    assert_eq!(same.steps, (31, 31, 31));
    assert!(same.groups.iter().all(|g| g.peak_difference == 0.0));
    let both = root.join("compare.rrd");
    let different = compare(&paths[0], &paths[1], Some(&both)).unwrap();
    let w = different
        .groups
        .iter()
        .find(|g| g.group == "state/displacement/w")
        .unwrap();
    assert!(
        w.peak_difference > 0.0 && w.rms_difference > 0.0 && w.rms_difference <= w.peak_difference
    );
    let dissipated = different
        .groups
        .iter()
        .find(|g| g.group == "energy/dissipated")
        .unwrap();
    assert!(dissipated.peak_difference > 0.0);
    // identical inputs: the load is the same in both runs
    let load = different
        .groups
        .iter()
        .find(|g| g.group == "forces/bubble_load/pressure/w")
        .unwrap();
    assert_eq!(load.peak_difference, 0.0);
    assert!(different.table().contains("state/displacement/w"));
    assert_rrd_complete(&both);
    if let Ok(keep) = std::env::var("WHIPSIM_TEST_KEEP") {
        // for looking at the files with the official tools
        let keep = PathBuf::from(keep);
        std::fs::create_dir_all(&keep).unwrap();
        for (from, to) in [
            (paths[0].clone(), "a.mcap"),
            (paths[1].clone(), "b.mcap"),
            (replayed.clone(), "replay.rrd"),
            (both.clone(), "compare.rrd"),
        ] {
            std::fs::copy(from, keep.join(to)).unwrap();
        }
        std::fs::write(keep.join("compare.md"), different.table()).unwrap();
    }
    let _ = std::fs::remove_dir_all(&root);
}

#[test]
fn the_interrupt_handler_installs_once_per_process() {
    let flag = Arc::new(AtomicBool::new(false));
    install_interrupt_handler(flag.clone()).unwrap();
    assert!(matches!(
        install_interrupt_handler(flag.clone()),
        Err(RecordingError::Interrupt(_))
    ));
    assert!(
        !flag.load(Ordering::Relaxed),
        "installing does not stop the run"
    );
}

#[test]
fn invalid_settings_and_contexts_are_refused() {
    let options = rig::RigOptions::default();
    let dir = temp_dir("invalid");
    let bad = RecordingSettings {
        every: 0,
        ..Default::default()
    };
    let n = rig::system(&options).dimension();
    let err = Recorder::to_files(bad, rig::context("t", "r", &options, n), None, None)
        .err()
        .unwrap();
    assert!(err.to_string().contains("recording.every"), "{err}");
    // a mode that is not mass-normalised is refused at the start of the run
    let mut context = rig::context("t", "r", &options, n);
    context.modal_coordinates[0]
        .mass_times_shape
        .iter_mut()
        .for_each(|v| *v *= 2.0);
    let mut recorder = Recorder::to_files(
        RecordingSettings::default(),
        context,
        None,
        Some(&dir.join("run.mcap")),
    )
    .unwrap();
    let report = rig::analysis(&options).run(5, &mut recorder);
    assert_eq!(report.status, "observer_failed");
    assert!(
        report.message.contains("not mass-normalised"),
        "{}",
        report.message
    );
    // the file is still closed, with the reason
    let m = read_mcap(&dir.join("run.mcap"));
    assert_eq!(last_record(&m)["status"], "observer_failed");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A real write error in the `.rrd` (`/dev/full`: every write fails with ENOSPC) stops the run
/// as soon as the file's first block is written, with a message naming the file and the OS
/// error; the MCAP file of the same run is finished and readable up to there.
#[test]
fn an_rrd_write_error_stops_the_run_at_once_naming_the_file() {
    let full = Path::new("/dev/full");
    if !full.exists() {
        eprintln!("skipped: no /dev/full on this system");
        return;
    }
    let dir = temp_dir("rrd-full");
    let options = rig::RigOptions {
        nodes: 20,
        dt: 2e-4,
        ..Default::default()
    };
    let mut analysis = rig::analysis(&options);
    let n = analysis.system.dimension();
    let context = rig::context("tests", "rrd-full", &options, n);
    let mcap = dir.join("run.mcap");
    let mut recorder = Recorder::to_files(
        RecordingSettings::default(),
        context,
        Some(full),
        Some(&mcap),
    )
    .unwrap();
    let steps = 200_000;
    let report = analysis.run(steps, &mut recorder);
    drop(recorder);
    assert_eq!(report.status, "observer_failed", "{}", report.message);
    assert!(
        report.message.contains("/dev/full") && report.message.contains("os error 28"),
        "the file and the OS error are named: {}",
        report.message
    );
    // at once: the first blocks of ~6000 steps fill the write buffer; the run stops within a
    // few blocks, not at its end
    assert!(
        report.steps < 40_000,
        "stopped at step {} of {steps}",
        report.steps
    );
    // the MCAP file is finished and holds every step up to the stop (step 0 included)
    let m = read_mcap(&mcap);
    assert!(report.steps > 0);
    assert!(
        m.counts["/energy"] > report.steps as u64,
        "{:?} energy messages, stopped at step {}",
        m.counts.get("/energy"),
        report.steps
    );
    let _ = std::fs::remove_dir_all(&dir);
}
