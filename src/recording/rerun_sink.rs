//! The Rerun sink: each display group of the plan is one multi-series scalar entity (one series
//! per label), buffered for a block of steps and sent as columns (`send_columns`), so memory
//! stays bounded and logging stays cheap; an entity starts with its first row that is not all
//! exact zeros (a component that never acts on a DOF kind makes no entity; the MCAP file keeps
//! every value); plus the 3-D scene ([`super::rerun_scene`]) drawn from the typed state, force,
//! section-load and bubble channels.

use super::blueprint::{send_default_layout, LayoutContent};
use super::plan::{
    ChannelKey, ChannelPlan, Rate, StateQuantity, BUBBLE_CENTRE, BUBBLE_FIELDS, BUBBLE_RADIUS,
};
use super::rerun_entity::{
    all_zero, non_decreasing, send_sorted_columns, EntityColumn, FIRST_CHUNK_BYTES,
};
use super::rerun_mechanisms::{log_mechanism_colours, MechanismVisibility};
use super::rerun_newton::{
    log10_of, log10_offsets, norms_markdown, residual_tolerance, NewtonViews, TOLERANCE_PATH,
};
use super::rerun_scene::SceneDrawer;
use super::rerun_sections::SectionBars;
use super::rerun_stream::{rerun_error, ITERATION_TIMELINE, STEP_TIMELINE, TIME_TIMELINE};
use super::rrd_file::RrdFileHandle;
use super::settings::RecordingSettings;
use super::sink::{Emphasis, EndRecord, RunDescription, Sink, TimeIndex};
use super::RecordingError;
use rerun::archetypes::{Scalars, SeriesLines, TextDocument};
use rerun::external::arrow::array::{ArrayRef, Float64Array};
use rerun::{RecordingStream, SerializedComponentBatch, TimeColumn};
use std::sync::Arc;

/// Longest wait for the `.rrd` file writer to write what is queued when a recording closes.
mod flush;
use flush::TAIL_FRACTION;

const FILE_FLUSH_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

/// What a channel's values feed in the 3-D view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Drawing {
    None,
    Displacement,
    Loads,
    Bubble,
    Sections,
}

/// The bubble channel's gas pressure group (its entity path ends so), Pa.
const GAS_PRESSURE_PATH: &str = "bubble/gas_pressure_pa";
/// Its log10, the series the layout plots.
pub(crate) const LOG10_GAS_PRESSURE_PATH: &str = "bubble/log10_gas_pressure";

/// Writes a plan's channels into one Rerun recording stream, under a path prefix.
pub struct RerunSink {
    rec: RecordingStream,
    settings: Option<RecordingSettings>,
    prefix: String,
    label_prefix: String,
    /// Series colours (RGBA), cycled over each entity's series; empty: the viewer's own.
    series_colours: Vec<u32>,
    block_steps: usize,
    rows_in_block: usize,
    entities: Vec<EntityColumn>,
    /// Per plan channel: (entity, first value, values) of each group.
    targets: Vec<Vec<(usize, usize, usize)>>,
    drawing: Vec<Drawing>,
    /// Per channel: the parts with the load role (forces), their stride.
    load_parts: Vec<Vec<usize>>,
    part_stride: usize,
    nodes: usize,
    /// Offset of the vertical moment in a section-loads message, and the station count.
    moment_offset: usize,
    stations: usize,
    scene: Option<SceneDrawer>,
    sections: Option<SectionBars>,
    /// The Newton iteration channel and its tolerance line (entity, log10 value).
    newton_channel: Option<usize>,
    tolerance_line: Option<(usize, f64)>,
    /// Series plotted as log10 (Rerun 0.36 has no log axis), each (channel, entity, value
    /// offset): the Newton norms, and the bubble's gas pressure, which spans four decades
    /// between a maximum and a collapse.
    log10_targets: Vec<(usize, usize, usize)>,
    /// Per-step Newton summary and the flight recorder's views.
    newton_views: Option<NewtonViews>,
    /// The dissipated energy per mechanism at the last step (hides those that took nothing).
    mechanisms: Option<MechanismVisibility>,
    /// The layout sent at the start (sent again, opened on the flight recorder, if the run
    /// fails).
    layout: Option<LayoutContent>,
    last_index: Option<TimeIndex>,
    send_blueprint: bool,
    /// Streams live to a viewer too: flush with a timeout so a viewer that is not there (or
    /// went away) never holds the run.
    live: bool,
    last_flush: std::time::Instant,
    /// The step at which everything is sent once before the end (see [`TAIL_FRACTION`]).
    tail_flush_step: Option<i64>,
    /// Bytes of values and times buffered in `entities`.
    buffered_bytes: usize,
    /// The `.rrd` file sink of the stream, whose write errors are checked at every block.
    file: Option<RrdFileHandle>,
    finished: bool,
}

impl RerunSink {
    /// A sink into `rec` under `prefix` (`""` or `compare/a/`), sending columns every
    /// `block_steps` steps. `settings`: the recording's (which steps and levels it takes);
    /// `None` takes every message it is given (a replay).
    pub fn new(
        rec: RecordingStream,
        prefix: &str,
        block_steps: usize,
        settings: Option<RecordingSettings>,
    ) -> Self {
        let live = settings
            .as_ref()
            .is_some_and(|s| s.connect.is_some() || s.spawn);
        Self {
            rec,
            settings,
            prefix: prefix.to_string(),
            label_prefix: String::new(),
            series_colours: Vec::new(),
            block_steps: block_steps.max(1),
            rows_in_block: 0,
            entities: Vec::new(),
            targets: Vec::new(),
            drawing: Vec::new(),
            load_parts: Vec::new(),
            part_stride: 0,
            nodes: 0,
            moment_offset: 0,
            stations: 0,
            scene: None,
            sections: None,
            newton_channel: None,
            log10_targets: Vec::new(),
            tolerance_line: None,
            newton_views: None,
            mechanisms: None,
            layout: None,
            last_index: None,
            send_blueprint: true,
            live,
            last_flush: std::time::Instant::now(),
            tail_flush_step: None,
            buffered_bytes: 0,
            file: None,
            finished: false,
        }
    }

    /// Checks the stream's `.rrd` file for write errors at every block, and closes it (footer)
    /// when the sink finishes.
    pub fn with_file(mut self, file: RrdFileHandle) -> Self {
        self.file = Some(file);
        self
    }

    fn close_file(&self) -> Result<(), RecordingError> {
        self.file.as_ref().map_or(Ok(()), RrdFileHandle::finish)
    }

    /// Prefixes every series name (`"a "` and `"b "` when two runs share plots).
    pub fn with_label_prefix(mut self, label_prefix: &str) -> Self {
        self.label_prefix = label_prefix.to_string();
        self
    }

    /// Colours the series of every plot from `palette` (RGBA, cycled), so that two runs
    /// overlaid in one plot are told apart by colour family.
    pub fn with_series_colours(mut self, palette: &[u32]) -> Self {
        self.series_colours = palette.to_vec();
        self
    }

    /// Sends no default layout (the caller sends its own).
    pub fn without_blueprint(mut self) -> Self {
        self.send_blueprint = false;
        self
    }

    /// The stream.
    pub fn stream(&self) -> &RecordingStream {
        &self.rec
    }

    fn path(&self, p: &str) -> String {
        format!("{}{p}", self.prefix)
    }

    /// Static markdown text at `run/<name>`.
    pub fn text(&self, name: &str, markdown: &str) -> Result<(), RecordingError> {
        self.rec
            .log_static(
                self.path(&format!("run/{name}")),
                &TextDocument::from_markdown(markdown),
            )
            .map_err(|e| rerun_error("text", e))
    }
}

impl Sink for RerunSink {
    fn wants(&self, channel: &super::plan::Channel, step: usize, emphasis: Emphasis) -> bool {
        match &self.settings {
            Some(s) => emphasis.records(channel, s, step),
            None => true,
        }
    }

    fn start(&mut self, plan: &ChannelPlan, run: &RunDescription) -> Result<(), RecordingError> {
        self.tail_flush_step = run
            .metadata
            .get("planned_steps")
            .and_then(|n| n.parse::<i64>().ok())
            .filter(|&n| n >= 2 * TAIL_FRACTION)
            .map(|n| n - n / TAIL_FRACTION);
        self.nodes = plan.nodes;
        self.part_stride = plan.dof_order.len();
        let drawn = self.nodes > 0 && run.node_positions_m.len() == self.nodes;
        let mut stations_x_m = Vec::new();
        let tolerance = run
            .metadata
            .get("resolved_config")
            .and_then(|c| residual_tolerance(c));
        for (index, channel) in plan.channels.iter().enumerate() {
            let per_iteration = channel.rate == Rate::Iteration;
            if channel.key == ChannelKey::NewtonIteration {
                self.newton_channel = Some(index);
                let mut derived: Vec<(String, String, usize)> = log10_offsets()
                    .into_iter()
                    .filter_map(|(offset, field, path)| {
                        offset.map(|o| (path.to_string(), format!("log10 {field}"), o))
                    })
                    .collect();
                if let Some(t) = tolerance {
                    derived.push((
                        TOLERANCE_PATH.to_string(),
                        format!("log10 residual_tolerance = {:.2}", t.log10()),
                        usize::MAX,
                    ));
                }
                for (path, label, offset) in derived {
                    self.entities.push(EntityColumn::new(
                        self.path(&path),
                        vec![label],
                        true,
                        true,
                    ));
                    let entity = self.entities.len() - 1;
                    match tolerance.filter(|_| offset == usize::MAX) {
                        Some(t) => self.tolerance_line = Some((entity, t.log10())),
                        None => self.log10_targets.push((index, entity, offset)),
                    }
                }
            }
            let mut targets = Vec::new();
            for g in &channel.groups {
                self.entities.push(EntityColumn::new(
                    self.path(&g.path),
                    g.labels.clone(),
                    false,
                    per_iteration,
                ));
                targets.push((self.entities.len() - 1, g.start, g.labels.len()));
            }
            self.targets.push(targets);
            if channel.key == ChannelKey::Bubble {
                if let Some(g) = channel
                    .groups
                    .iter()
                    .find(|g| g.path.ends_with(GAS_PRESSURE_PATH))
                {
                    self.entities.push(EntityColumn::new(
                        self.path(LOG10_GAS_PRESSURE_PATH),
                        vec!["log10 gas pressure (Pa)".to_string()],
                        true,
                        per_iteration,
                    ));
                    self.log10_targets
                        .push((index, self.entities.len() - 1, g.start));
                }
            }
            let (drawing, loads) = match &channel.key {
                ChannelKey::State {
                    quantity: StateQuantity::Displacement,
                } if drawn => (Drawing::Displacement, Vec::new()),
                ChannelKey::Forces { load_parts, .. } if drawn && !load_parts.is_empty() => {
                    (Drawing::Loads, load_parts.clone())
                }
                ChannelKey::Bubble => (Drawing::Bubble, Vec::new()),
                ChannelKey::SectionLoads if drawn => {
                    stations_x_m = section_stations_m(channel);
                    self.stations = stations_x_m.len();
                    self.sections = Some(SectionBars::new(
                        &self.prefix,
                        channel,
                        stations_x_m.clone(),
                    ));
                    self.moment_offset = channel
                        .groups
                        .iter()
                        .find(|g| g.path.ends_with("vertical_moment_nm"))
                        .map_or(usize::MAX, |g| g.start);
                    (Drawing::Sections, Vec::new())
                }
                _ => (Drawing::None, Vec::new()),
            };
            self.drawing.push(drawing);
            self.load_parts.push(loads);
        }
        self.text("info", &run.info_markdown)?;
        self.text("config", &run.config_markdown)?;
        self.text("newton", &norms_markdown(tolerance))?;
        if let Some(bars) = &self.sections {
            bars.log_static(&self.rec)?;
        }
        let scene = SceneDrawer::new(&self.prefix, run, stations_x_m);
        scene.log_static(&self.rec)?;
        let camera = scene.camera();
        self.scene = Some(scene);
        if self.series_colours.is_empty() {
            log_mechanism_colours(&self.rec, &self.prefix, plan)?;
            self.mechanisms = MechanismVisibility::of_plan(plan);
        }
        self.newton_views = NewtonViews::new(&self.prefix, plan, run, tolerance);
        if let Some(views) = &self.newton_views {
            views.log_static(&self.rec)?;
        }
        if self.send_blueprint {
            let content = LayoutContent {
                camera: Some(camera),
                ..LayoutContent::of_run(plan, run, drawn)
            };
            send_default_layout(&self.rec, &self.prefix, &content)?;
            self.layout = Some(content);
        }
        // the recording's start (store info, layout, static scene, texts) on disk before the
        // first step: a run that dies early (a full disk, `kill -9`) still leaves an `.rrd`
        // that `whipsim recover` can rebuild, whichever writer hit the error first. A write
        // error here is kept by the file and stops the run at its first check, as any other
        if self.file.is_some() && !self.live {
            let _ = self.rec.flush_with_timeout(FILE_FLUSH_TIMEOUT);
        }
        Ok(())
    }

    fn write(
        &mut self,
        channel: usize,
        index: &TimeIndex,
        values: &[f64],
    ) -> Result<(), RecordingError> {
        for &(entity, start, len) in &self.targets[channel] {
            let e = &mut self.entities[entity];
            let v = values.get(start..start + len);
            if !e.started {
                if v.is_some_and(all_zero) {
                    continue;
                }
                e.started = true;
            }
            match v {
                Some(v) => e.values.extend_from_slice(v),
                None => e.values.extend(std::iter::repeat_n(f64::NAN, len)),
            }
            self.buffered_bytes += e.push_index(index);
        }
        let tolerance = self
            .tolerance_line
            .filter(|_| Some(channel) == self.newton_channel);
        let lines = self
            .log10_targets
            .iter()
            .filter(|&&(c, _, _)| c == channel)
            .map(|&(_, e, o)| (e, log10_of(values.get(o).copied().unwrap_or(f64::NAN))))
            .chain(tolerance);
        for (entity, value) in lines {
            let e = &mut self.entities[entity];
            e.values.push(value);
            self.buffered_bytes += e.push_index(index);
        }
        if let Some(views) = &mut self.newton_views {
            views.write(channel, index, values);
        }
        if let Some(m) = &mut self.mechanisms {
            m.note(channel, values);
        }
        let Some(scene) = &mut self.scene else {
            return Ok(());
        };
        if let Some(iteration) = index.iteration {
            scene.note_iteration(iteration);
        }
        match self.drawing[channel] {
            Drawing::None => {}
            Drawing::Displacement => scene.set_displacement(triples(self.nodes, values, 0)),
            Drawing::Loads => {
                let mut loads = vec![[0.0; 3]; self.nodes];
                for &part in &self.load_parts[channel] {
                    let force = triples(self.nodes, values, part * self.part_stride);
                    for (l, f) in loads.iter_mut().zip(force) {
                        // the applied load is minus the resisting force
                        for k in 0..3 {
                            l[k] -= f[k];
                        }
                    }
                }
                scene.add_loads(loads);
            }
            Drawing::Sections => {
                if let Some(m) = values.get(self.moment_offset..self.moment_offset + self.stations)
                {
                    scene.set_moment(m.to_vec());
                }
                if let Some(bars) = &mut self.sections {
                    bars.write(index, values);
                }
            }
            Drawing::Bubble => {
                let at = |k: usize| values.get(k).copied().unwrap_or(f64::NAN);
                let centre = [
                    at(BUBBLE_CENTRE),
                    at(BUBBLE_CENTRE + 1),
                    at(BUBBLE_CENTRE + 2),
                ];
                let active = values
                    .get(BUBBLE_FIELDS.len() + 1)
                    .is_none_or(|a| *a != 0.0);
                scene.set_bubble(centre, at(BUBBLE_RADIUS), active);
            }
        }
        Ok(())
    }

    fn end_step(&mut self, index: &TimeIndex) -> Result<(), RecordingError> {
        // a write error (a full disk) stops the run at once, naming the file and the OS error
        if let Some(file) = &self.file {
            file.check()?;
        }
        if let Some(scene) = &mut self.scene {
            scene.end_step(index);
        }
        if let Some(views) = &mut self.newton_views {
            views.end_step();
        }
        self.last_index = Some(*index);
        if self.tail_flush_step.is_some_and(|at| index.step >= at) {
            self.tail_flush_step = None;
            return self.flush();
        }
        self.maybe_flush()
    }

    fn end(&mut self, end: &EndRecord) -> Result<(), RecordingError> {
        let md = format!(
            "# Run {}\n\n{}\n\nlast step {}, t = {} s\n",
            end.status, end.description, end.steps, end.time_s
        );
        if end.status == "failed" {
            if let Some(layout) = self.layout.take() {
                let failed = LayoutContent {
                    failed: true,
                    ..layout
                };
                send_default_layout(&self.rec, &self.prefix, &failed)?;
            }
        }
        self.text("end", &md)
    }

    fn finish(&mut self) -> Result<(), RecordingError> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        if let (Some(bars), Some(index)) = (&mut self.sections, &self.last_index) {
            bars.last_step(index);
        }
        self.flush()?;
        if let Some(m) = &self.mechanisms {
            m.log(&self.rec, &self.prefix)?;
        }
        if let Some(views) = &mut self.newton_views {
            views.finish(&self.rec)?;
        }
        if let Some(scene) = &mut self.scene {
            scene.finish(&self.rec)?;
        }
        if self.live {
            // the file sink flushes at once; a viewer that does not answer is given up on
            if let Err(e) = self
                .rec
                .flush_with_timeout(std::time::Duration::from_secs(5))
            {
                eprintln!("warning: the live Rerun viewer did not take the whole stream ({e}); the .rrd file is complete");
                self.rec.disconnect();
            }
            return self.close_file();
        }
        // bounded: after a write error (a full disk) Rerun's file writer thread is gone and a
        // flush queued behind the failed write is never answered; an unbounded wait would hang
        if let Some(file) = &self.file {
            // the stream's file is ours: its own error (file and OS error) says more than the
            // stream's flush
            file.check()?;
            let flushed = self.rec.flush_with_timeout(FILE_FLUSH_TIMEOUT);
            file.check()?;
            flushed.map_err(|e| rerun_error("flush", e))?;
            return self.close_file();
        }
        self.rec
            .flush_with_timeout(FILE_FLUSH_TIMEOUT)
            .map_err(|e| {
                rerun_error(
                    "flush",
                    format!(
                        "{e} (the file writer did not finish within {} s: did a write fail, a \
                         full disk?)",
                        FILE_FLUSH_TIMEOUT.as_secs()
                    ),
                )
            })
    }
}

/// Takes the contents of `v`, leaving an empty vector. Not one with room for as many: room
/// reserved for every entity is memory that [`BLOCK_BYTES`] does not count (it held ≈ 2× the
/// counted bytes: a long run's peak RSS −26…−36 MB without it, heaptrack); only an entity
/// that reached its own chunk size reserves its next one ([`EntityColumn::reserve_next_chunk`]).
fn renew<T>(v: &mut Vec<T>) -> Vec<T> {
    std::mem::take(v)
}

/// The (u, v, w) of each of `nodes` hull nodes from a nodal message at `offset`.
fn triples(nodes: usize, values: &[f64], offset: usize) -> Vec<[f64; 3]> {
    (0..nodes)
        .map(|node| {
            [0, 1, 2].map(|k| {
                values
                    .get(offset + k * nodes + node)
                    .copied()
                    .unwrap_or(0.0)
            })
        })
        .collect()
}

/// Station positions of a section-loads channel, m, from its labels (`s03@x=11.05m`).
fn section_stations_m(channel: &super::plan::Channel) -> Vec<f64> {
    channel.groups.first().map_or(Vec::new(), |g| {
        g.labels
            .iter()
            .filter_map(|l| {
                l.split_once("@x=")
                    .and_then(|(_, x)| x.strip_suffix('m'))
                    .and_then(|x| x.parse().ok())
            })
            .collect()
    })
}
