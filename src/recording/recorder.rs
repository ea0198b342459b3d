//! The recorder: an [`Observer`] that builds the run's [`ChannelPlan`] at the start and then,
//! at each step and Newton iteration, computes each channel's values once and hands them to
//! every sink that takes them (MCAP, Rerun, in-memory, a study's reductions); it closes every
//! sink however the run ends.

use super::context::RecordingContext;
use super::description::describe_run;
use super::mcap_sink::{McapSink, McapStatistics};
use super::plan::{ChannelKey, ChannelPlan, Rate};
use super::rerun_sink::RerunSink;
use super::rerun_stream::open_rrd_live;
use super::run_dir::RunDirectory;
use super::sampler::{IterationRecord, Sampler};
use super::settings::RecordingSettings;
use super::sink::{Emphasis, EndRecord, Sink, TimeIndex};
use super::writer_thread::ThreadedSink;
use super::RecordingError;
use crate::solver::{IterationEvent, Observer, ObserverError, RunEnd, RunStart, StepEvent};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Step attempts whose first global iteration the recorder keeps (more than any flight
/// recorder's depth with retries).
const STEP_STARTS_KEPT: usize = 1024;

/// What a recording holds, for the summary.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct RecordingStatistics {
    /// Steps recorded (including step 0).
    pub steps_recorded: u64,
    /// Newton iterations recorded.
    pub iterations_recorded: u64,
    /// The `.rrd` file and its size, bytes.
    pub rrd: Option<(PathBuf, u64)>,
    /// The MCAP file.
    pub mcap: Option<McapStatistics>,
    /// Wall time from the start to the end of the run, s.
    pub wall_time_s: f64,
}

/// Lets glibc's allocator keep freed memory for reuse instead of handing it back to the
/// kernel: blocks up to 32 MiB come from the heap (not from a fresh `mmap` each time; the
/// default threshold adapts, and the writers' larger buffers kept landing above it) and a heap
/// is trimmed only past 256 MiB free. The writers' threads (the Rerun encoder's Arrow and LZ4
/// buffers most) allocate and free such buffers all run long; with the defaults each one was
/// mapped and faulted in again. Minor page faults, `--record steps`: the main job 34 500 →
/// 15 500, peak RSS 67 → 70 MB; the memory benchmark's beam at 10⁶ steps 138 000 → 31 000,
/// peak 132 → 134 MB, its growth from 10⁵ steps no larger (docs/recording.md, *Fourth pass*;
/// 1 MiB / 16 MiB doubled the beam's faults). Once per process; nothing to do on other C
/// libraries.
fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            // SAFETY: mallopt only sets allocator parameters (under the allocator's own lock);
            // it has no memory-safety preconditions. A refused value leaves the default.
            unsafe {
                libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
                libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
            }
        });
    }
}

/// The sinks of a recording.
#[derive(Default)]
struct Sinks {
    rerun: Option<ThreadedSink>,
    mcap: Option<McapSink>,
    extra: Vec<Box<dyn Sink + Send>>,
}

impl Sinks {
    fn all(&mut self) -> impl Iterator<Item = &mut dyn Sink> {
        self.rerun
            .iter_mut()
            .map(|s| s as &mut dyn Sink)
            .chain(self.mcap.iter_mut().map(|s| s as &mut dyn Sink))
            .chain(self.extra.iter_mut().map(|s| s.as_mut() as &mut dyn Sink))
    }

    fn any(&self, f: impl Fn(&dyn Sink) -> bool) -> bool {
        self.rerun.as_ref().is_some_and(|s| f(s))
            || self.mcap.as_ref().is_some_and(|s| f(s))
            || self.extra.iter().any(|s| f(s.as_ref()))
    }
}

/// Records a run. Build it, pass it to [`crate::solver::Analysis::run`] (alone or in
/// [`crate::solver::Observers`]); the files are complete when the run returns, and also when
/// the run panics (the recorder closes them when dropped).
pub struct Recorder {
    settings: RecordingSettings,
    context: RecordingContext,
    run_dir: Option<RunDirectory>,
    write_summary: bool,
    rrd_path: Option<PathBuf>,
    sinks: Sinks,
    plan: Option<ChannelPlan>,
    sampler: Option<Sampler>,
    stats: RecordingStatistics,
    started: Instant,
    last_recorded_step: Option<usize>,
    last_seen: (usize, f64, usize),
    pending: Vec<IterationRecord>,
    pending_recorded: bool,
    /// (step, global iteration of its predictor) of the latest attempts, newest last: places
    /// the flight recorder's iterations on the global iteration timeline.
    step_starts: std::collections::VecDeque<(usize, u64)>,
    scratch: Vec<f64>,
    took: Vec<bool>,
    finished: bool,
    end: Option<EndRecord>,
}

impl Recorder {
    /// Records into a run directory (`run.rrd`, `run.mcap`, `config.toml`, `summary.json`),
    /// per `settings.rerun` and `settings.mcap`.
    pub fn in_directory(
        settings: RecordingSettings,
        context: RecordingContext,
        directory: &RunDirectory,
    ) -> Result<Self, RecordingError> {
        directory.write_config(&context.resolved_config_toml)?;
        let rrd = settings.rerun.then(|| directory.rrd());
        let mcap = settings.mcap.then(|| directory.mcap());
        let mut recorder = Self::to_files(settings, context, rrd.as_deref(), mcap.as_deref())?;
        recorder.run_dir = Some(directory.clone());
        Ok(recorder)
    }

    /// Records into the given files (either may be `None`: with neither, only the sinks
    /// added by [`Recorder::with_sink`] get the values).
    pub fn to_files(
        settings: RecordingSettings,
        context: RecordingContext,
        rrd: Option<&Path>,
        mcap: Option<&Path>,
    ) -> Result<Self, RecordingError> {
        settings.validate()?;
        super::run_dir::check_name("study", &context.study)?;
        super::run_dir::check_name("run_id", &context.run_id)?;
        if rrd.is_some() || mcap.is_some() {
            keep_freed_memory();
        }
        let mut sinks = Sinks::default();
        if let Some(path) = rrd {
            let id = format!("{}/{}", context.study, context.run_id);
            let (rec, file) =
                open_rrd_live(path, &id, &id, settings.connect.as_deref(), settings.spawn)?;
            let sink = RerunSink::new(rec, "", settings.block_steps, Some(settings.clone()))
                .with_file(file);
            // the Rerun sink's work (columns, Arrow arrays, the 3-D scene) runs on its own
            // thread: the solver's thread only copies the values
            sinks.rerun = Some(ThreadedSink::new(
                "whipsim-rerun",
                Box::new(sink),
                settings.clone(),
            ));
        }
        if let Some(path) = mcap {
            sinks.mcap = Some(McapSink::create(path, settings.clone())?);
        }
        Ok(Self {
            settings,
            context,
            run_dir: None,
            write_summary: true,
            rrd_path: rrd.map(Path::to_path_buf),
            sinks,
            plan: None,
            sampler: None,
            stats: RecordingStatistics::default(),
            started: Instant::now(),
            last_recorded_step: None,
            last_seen: (0, 0.0, 0),
            pending: Vec::new(),
            pending_recorded: false,
            step_starts: std::collections::VecDeque::new(),
            scratch: Vec::new(),
            took: Vec::new(),
            finished: false,
            end: None,
        })
    }

    /// Adds a sink (an in-memory one, a study's reductions).
    pub fn with_sink(mut self, sink: Box<dyn Sink + Send>) -> Self {
        self.sinks.extra.push(sink);
        self
    }

    /// Leaves `summary.json` to the caller ([`Recorder::summary_json`] gives the recording's
    /// part), so the file is written once.
    pub fn without_summary(mut self) -> Self {
        self.write_summary = false;
        self
    }

    /// What has been recorded (complete after the run).
    pub fn statistics(&self) -> &RecordingStatistics {
        &self.stats
    }

    /// The final record, once the run has ended.
    pub fn end_record(&self) -> Option<&EndRecord> {
        self.end.as_ref()
    }

    /// The channel plan, once the run has started.
    pub fn plan(&self) -> Option<&ChannelPlan> {
        self.plan.as_ref()
    }

    /// Takes the sinks added with [`Recorder::with_sink`] back (after the run).
    pub fn take_sinks(&mut self) -> Vec<Box<dyn Sink + Send>> {
        std::mem::take(&mut self.sinks.extra)
    }

    /// The recording's part of `summary.json`.
    pub fn summary_json(&self) -> serde_json::Value {
        serde_json::json!({
            "study": self.context.study,
            "run_id": self.context.run_id,
            "crate_version": env!("CARGO_PKG_VERSION"),
            "git_revision": self.context.resolved_git_revision(),
            "end": self.end,
            "recording": {
                "settings": self.settings,
                "statistics": self.stats,
            },
        })
    }

    fn start(&mut self, start: &RunStart) -> Result<(), RecordingError> {
        self.context.validate(start.system.dimension())?;
        let plan = ChannelPlan::build(start.system, &self.context);
        let sampler = Sampler::new(
            &plan,
            self.context.section_loads.take(),
            self.context.modal_coordinates.clone(),
        )
        .with_modal_power(self.context.modal_power.clone());
        let description = describe_run(&self.settings, &self.context, start);
        for sink in self.sinks.all() {
            sink.start(&plan, &description)?;
        }
        self.plan = Some(plan);
        self.sampler = Some(sampler);
        Ok(())
    }

    fn record_step(&mut self, event: &StepEvent, emphasis: Emphasis) -> Result<(), RecordingError> {
        let (Some(plan), Some(sampler)) = (self.plan.as_ref(), self.sampler.as_ref()) else {
            return Ok(());
        };
        let index = TimeIndex {
            step: event.step as i64,
            time_s: event.time,
            iteration: None,
        };
        let sinks = &mut self.sinks;
        let took = &mut self.took;
        took.clear();
        took.extend(sinks.all().map(|_| false));
        for (c, channel) in plan.channels.iter().enumerate() {
            if channel.rate != Rate::Step || !sinks.any(|s| s.wants(channel, event.step, emphasis))
            {
                continue;
            }
            sampler.step_values(&channel.key, event, &mut self.scratch)?;
            for (k, sink) in sinks.all().enumerate() {
                if sink.wants(channel, event.step, emphasis) {
                    sink.write(c, &index, &self.scratch)?;
                    took[k] = true;
                }
            }
        }
        let mut any = false;
        for (sink, &took) in sinks.all().zip(took.iter()) {
            if took {
                sink.end_step(&index)?;
                any = true;
            }
        }
        if any {
            self.last_recorded_step = Some(event.step);
            self.stats.steps_recorded += 1;
        }
        Ok(())
    }

    /// Records one iteration; whether any sink took its norms.
    fn record_iteration(
        &mut self,
        it: &IterationRecord,
        residual: Option<&[f64]>,
        emphasis: Emphasis,
    ) -> Result<bool, RecordingError> {
        let (Some(plan), Some(sampler)) = (self.plan.as_ref(), self.sampler.as_ref()) else {
            return Ok(false);
        };
        let index = TimeIndex {
            step: it.step as i64,
            time_s: it.time,
            iteration: Some(it.global_iteration as i64),
        };
        let mut norms = false;
        for (c, channel) in plan.channels.iter().enumerate() {
            if channel.rate != Rate::Iteration
                || !self.sinks.any(|s| s.wants(channel, it.step, emphasis))
                || !sampler.iteration_values(&channel.key, it, residual, &mut self.scratch)
            {
                continue;
            }
            for sink in self.sinks.all() {
                if sink.wants(channel, it.step, emphasis) {
                    sink.write(c, &index, &self.scratch)?;
                }
            }
            norms |= channel.key == ChannelKey::NewtonIteration;
        }
        if norms {
            self.stats.iterations_recorded += 1;
        }
        Ok(norms)
    }

    /// Writes the flight recorder's iterations of a failed run (every sink that takes the
    /// failing steps).
    fn record_flight(
        &mut self,
        record: &crate::solver::FlightRecord,
    ) -> Result<(), RecordingError> {
        let (Some(plan), Some(sampler)) = (self.plan.as_ref(), self.sampler.as_ref()) else {
            return Ok(());
        };
        let Some(c) = plan.find(|k| *k == ChannelKey::FlightRecorder) else {
            return Ok(());
        };
        let channel = &plan.channels[c];
        for step in record {
            if !self
                .sinks
                .any(|s| s.wants(channel, step.step, Emphasis::FailedStep))
            {
                continue;
            }
            let first = self
                .step_starts
                .iter()
                .rev()
                .find(|(s, _)| *s == step.step)
                .map(|&(_, g)| g);
            for it in &step.iterations {
                let index = TimeIndex {
                    step: step.step as i64,
                    time_s: step.time,
                    iteration: first.map(|g| (g + it.iteration as u64) as i64),
                };
                sampler.flight_values(step.step, step.time, it, &mut self.scratch);
                for sink in self.sinks.all() {
                    if sink.wants(channel, step.step, Emphasis::FailedStep) {
                        sink.write(c, &index, &self.scratch)?;
                    }
                }
            }
        }
        Ok(())
    }

    /// Writes the final record, finishes every sink and writes the summary. Idempotent.
    fn close(&mut self, end: EndRecord) -> Result<(), RecordingError> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        let mut first_error = None;
        for sink in self.sinks.all() {
            if let Err(e) = sink.end(&end) {
                first_error.get_or_insert(e);
            }
        }
        self.end = Some(end);
        if let Some(r) = self.sinks.rerun.as_mut() {
            if let Err(e) = r.finish() {
                // the error names the file
                let named = match (&self.rrd_path, &e) {
                    (Some(path), RecordingError::Rerun(text))
                        if !text.contains(&path.display().to_string()) =>
                    {
                        RecordingError::Rerun(format!("{}: {text}", path.display()))
                    }
                    _ => e,
                };
                first_error.get_or_insert(named);
            }
        }
        for sink in self.sinks.all() {
            if let Err(e) = sink.finish() {
                first_error.get_or_insert(e);
            }
        }
        // the last handle: the stream writes its footer
        self.sinks.rerun = None;
        if let Some(path) = &self.rrd_path {
            let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
            self.stats.rrd = Some((path.clone(), bytes));
        }
        self.stats.mcap = self
            .sinks
            .mcap
            .as_ref()
            .and_then(|m| m.statistics().cloned());
        self.stats.wall_time_s = self.started.elapsed().as_secs_f64();
        if let (Some(dir), true) = (&self.run_dir, self.write_summary) {
            if let Err(e) = dir.write_summary(&self.summary_json()) {
                first_error.get_or_insert(e);
            }
        }
        first_error.map_or(Ok(()), Err)
    }

    fn observer_error(e: RecordingError) -> ObserverError {
        ObserverError {
            observer: "recording".into(),
            message: e.to_string(),
        }
    }
}

impl Observer for Recorder {
    fn wants_residuals(&self, step: usize) -> bool {
        let Some(plan) = &self.plan else {
            return false;
        };
        plan.channels
            .iter()
            .filter(|c| c.key == ChannelKey::Residual)
            .any(|c| self.sinks.any(|s| s.wants(c, step, Emphasis::Regular)))
    }

    fn on_start(&mut self, start: &RunStart) -> Result<(), ObserverError> {
        self.started = Instant::now();
        let result = (|| {
            self.start(start)?;
            let initial = start.initial;
            self.last_seen = (initial.step, initial.time, 0);
            self.record_step(&initial, Emphasis::LastStep)
        })();
        result.map_err(Self::observer_error)
    }

    fn on_iteration(&mut self, event: &IterationEvent) -> Result<(), ObserverError> {
        if self.pending.first().is_some_and(|p| p.step != event.step) {
            self.pending.clear();
            self.pending_recorded = false;
        }
        if event.iteration == 0 {
            if self.step_starts.len() >= STEP_STARTS_KEPT {
                self.step_starts.pop_front();
            }
            self.step_starts
                .push_back((event.step, event.global_iteration));
        }
        let it = IterationRecord::from(event);
        let result = self.record_iteration(&it, event.residual, Emphasis::Regular);
        self.pending.push(it);
        match result {
            Ok(took) => {
                self.pending_recorded |= took;
                Ok(())
            }
            Err(e) => Err(Self::observer_error(e)),
        }
    }

    fn on_step(&mut self, event: &StepEvent) -> Result<(), ObserverError> {
        self.last_seen = (event.step, event.time, event.iterations);
        self.record_step(event, Emphasis::Regular)
            .map_err(Self::observer_error)
    }

    fn on_end(&mut self, end: &RunEnd, last: &StepEvent) -> Result<(), ObserverError> {
        let mut first_error: Option<RecordingError> = None;
        if self.plan.is_some() {
            if self.last_recorded_step != Some(last.step) {
                let mut event = *last;
                if self.last_seen.0 == last.step {
                    event.iterations = self.last_seen.2;
                }
                if let Err(e) = self.record_step(&event, Emphasis::LastStep) {
                    first_error.get_or_insert(e);
                }
            }
            if let RunEnd::Failed(failure) = end {
                let failed_step_pending =
                    self.pending.first().is_some_and(|p| p.step == failure.step);
                if failed_step_pending && !self.pending_recorded {
                    let pending = std::mem::take(&mut self.pending);
                    for it in &pending {
                        if let Err(e) = self.record_iteration(it, None, Emphasis::FailedStep) {
                            first_error.get_or_insert(e);
                            break;
                        }
                    }
                }
                if first_error.is_none() {
                    if let Err(e) = self.record_flight(&failure.flight_record) {
                        first_error.get_or_insert(e);
                    }
                }
            }
        }
        let record = EndRecord {
            status: end.status().to_string(),
            description: end.describe(),
            steps: last.step,
            time_s: last.time,
        };
        if let Err(e) = self.close(record) {
            first_error.get_or_insert(e);
        }
        first_error.map_or(Ok(()), |e| Err(Self::observer_error(e)))
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        if self.finished {
            return;
        }
        let (status, description) = if std::thread::panicking() {
            (
                "panicked",
                "the run panicked; the recording holds every step before",
            )
        } else {
            ("abandoned", "the recorder was dropped before the run ended")
        };
        let record = EndRecord {
            status: status.to_string(),
            description: format!(
                "{description} (last step {}, t = {:.6} s)",
                self.last_seen.0, self.last_seen.1
            ),
            steps: self.last_seen.0,
            time_s: self.last_seen.1,
        };
        let _ = self.close(record);
    }
}
