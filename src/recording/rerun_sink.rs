//! The Rerun sink: each display group of the plan is one multi-series scalar entity (one series
//! per label), buffered for a block of steps and sent as columns (`send_columns`), so memory
//! stays bounded and logging stays cheap; an entity starts with its first row that is not all
//! exact zeros (a component that never acts on a DOF kind makes no entity; the MCAP file keeps
//! every value); plus the 3-D view of the deformed hull, its load
//! arrows and the bubble sphere, drawn from the typed state, force and bubble channels.

use super::blueprint::{default_blueprint, LayoutContent};
use super::plan::{ChannelKey, ChannelPlan, Rate, StateQuantity, BUBBLE_CENTRE, BUBBLE_RADIUS};
use super::rerun_stream::{rerun_error, ITERATION_TIMELINE, STEP_TIMELINE, TIME_TIMELINE};
use super::settings::RecordingSettings;
use super::sink::{Emphasis, EndRecord, RunDescription, Sink, TimeIndex};
use super::RecordingError;
use rerun::archetypes::{
    Arrows3D, Ellipsoids3D, LineStrips3D, Scalars, SeriesLines, TextDocument, ViewCoordinates,
};
use rerun::components::Radius;
use rerun::external::arrow::array::{ArrayRef, Float64Array};
use rerun::{RecordingStream, SerializedComponentBatch, TimeColumn};
use std::sync::Arc;

#[derive(Debug)]
struct EntityColumn {
    path: String,
    labels: Vec<String>,
    labels_logged: bool,
    /// Whether a value has been non-zero yet: leading rows of exact zeros are not logged (a
    /// force component that never acts on a DOF kind makes no entity).
    started: bool,
    per_iteration: bool,
    steps: Vec<i64>,
    times: Vec<f64>,
    iterations: Vec<i64>,
    values: Vec<f64>,
}

/// What a channel's values feed in the 3-D view.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Drawing {
    None,
    Displacement,
    Loads,
    Bubble,
}

#[derive(Debug, Default)]
struct ShapeColumns {
    steps: Vec<i64>,
    times: Vec<f64>,
    points: Vec<Vec<[f32; 3]>>,
    arrow_origins: Vec<[f32; 3]>,
    arrow_vectors: Vec<[f32; 3]>,
    arrow_lengths: Vec<usize>,
    arrow_steps: Vec<i64>,
    arrow_times: Vec<f64>,
    sphere_steps: Vec<i64>,
    sphere_times: Vec<f64>,
    sphere_centres: Vec<[f32; 3]>,
    sphere_radii: Vec<f32>,
}

/// The per-step state of the 3-D drawing.
#[derive(Debug, Default)]
struct Frame {
    displacement: Option<Vec<[f64; 3]>>,
    loads: Option<Vec<[f64; 3]>>,
}

/// Writes a plan's channels into one Rerun recording stream, under a path prefix.
pub struct RerunSink {
    rec: RecordingStream,
    settings: Option<RecordingSettings>,
    prefix: String,
    label_prefix: String,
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
    node_positions_m: Vec<[f64; 3]>,
    deformation_scale: f64,
    force_arrow_scale_m_per_n: Option<f64>,
    hull_length_m: f64,
    frame: Frame,
    shapes: ShapeColumns,
    send_blueprint: bool,
    /// Streams live to a viewer too: flush with a timeout so a viewer that is not there (or
    /// went away) never holds the run.
    live: bool,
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
            block_steps: block_steps.max(1),
            rows_in_block: 0,
            entities: Vec::new(),
            targets: Vec::new(),
            drawing: Vec::new(),
            load_parts: Vec::new(),
            part_stride: 0,
            nodes: 0,
            node_positions_m: Vec::new(),
            deformation_scale: 1.0,
            force_arrow_scale_m_per_n: None,
            hull_length_m: 1.0,
            frame: Frame::default(),
            shapes: ShapeColumns::default(),
            send_blueprint: true,
            live,
            finished: false,
        }
    }

    /// Prefixes every series name (`"a "` and `"b "` when two runs share plots).
    pub fn with_label_prefix(mut self, label_prefix: &str) -> Self {
        self.label_prefix = label_prefix.to_string();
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

    fn log_geometry(&self) -> Result<(), RecordingError> {
        let err = |e| rerun_error("hull", e);
        self.rec
            .log_static(self.path(""), &ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(err)?;
        if !self.node_positions_m.is_empty() {
            let strip: Vec<[f32; 3]> = self.node_positions_m.iter().map(to_f32).collect();
            self.rec
                .log_static(
                    self.path("hull/undeformed"),
                    &LineStrips3D::new([strip])
                        .with_colors([0x8080_80FFu32])
                        .with_radii([Radius::new_ui_points(1.0)]),
                )
                .map_err(err)?;
            self.rec
                .log_static(
                    self.path("hull/deformed"),
                    &LineStrips3D::update_fields()
                        .with_colors([0x2060_E0FFu32])
                        .with_radii([Radius::new_ui_points(3.0)]),
                )
                .map_err(err)?;
            self.rec
                .log_static(
                    self.path("hull/loads"),
                    &Arrows3D::update_fields()
                        .with_colors([0xE040_20FFu32])
                        .with_radii([Radius::new_ui_points(1.5)]),
                )
                .map_err(err)?;
        }
        self.rec
            .log_static(
                self.path("bubble/sphere"),
                &Ellipsoids3D::update_fields()
                    .with_colors([0x40A0_FF60u32])
                    .with_fill_mode(rerun::components::FillMode::Solid),
            )
            .map_err(err)
    }

    fn triples(&self, values: &[f64], offset: usize) -> Vec<[f64; 3]> {
        let n = self.nodes;
        (0..n)
            .map(|node| {
                [
                    values.get(offset + node).copied().unwrap_or(0.0),
                    values.get(offset + n + node).copied().unwrap_or(0.0),
                    values.get(offset + 2 * n + node).copied().unwrap_or(0.0),
                ]
            })
            .collect()
    }

    fn push_frame(&mut self, index: &TimeIndex) {
        let Some(displacement) = self.frame.displacement.take() else {
            self.frame.loads = None;
            return;
        };
        let s = self.deformation_scale;
        let positions: Vec<[f32; 3]> = self
            .node_positions_m
            .iter()
            .zip(&displacement)
            .map(|(p, d)| to_f32(&[p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]]))
            .collect();
        if let Some(forces) = self.frame.loads.take() {
            let largest = forces
                .iter()
                .map(|f| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt())
                .fold(0.0f64, f64::max);
            let scale = match self.force_arrow_scale_m_per_n {
                Some(k) => k,
                None if largest > 0.0 => 0.1 * self.hull_length_m / largest,
                None => 0.0,
            };
            for (p, f) in positions.iter().zip(&forces) {
                self.shapes.arrow_origins.push(*p);
                self.shapes
                    .arrow_vectors
                    .push(to_f32(&[scale * f[0], scale * f[1], scale * f[2]]));
            }
            self.shapes.arrow_lengths.push(positions.len());
            self.shapes.arrow_steps.push(index.step);
            self.shapes.arrow_times.push(index.time_s);
        }
        self.shapes.points.push(positions);
        self.shapes.steps.push(index.step);
        self.shapes.times.push(index.time_s);
    }

    /// Sends everything buffered.
    pub fn flush(&mut self) -> Result<(), RecordingError> {
        self.rows_in_block = 0;
        for e in &mut self.entities {
            if !e.labels_logged && !e.steps.is_empty() {
                self.rec
                    .log_static(
                        e.path.as_str(),
                        &SeriesLines::new().with_names(
                            e.labels.iter().map(|l| format!("{}{l}", self.label_prefix)),
                        ),
                    )
                    .map_err(|err| rerun_error("series names", err))?;
                e.labels_logged = true;
            }
            if e.steps.is_empty() {
                continue;
            }
            let rows = e.steps.len();
            let mut indexes = vec![
                TimeColumn::new_sequence(STEP_TIMELINE, renew(&mut e.steps)),
                TimeColumn::new_duration_secs(TIME_TIMELINE, renew(&mut e.times)),
            ];
            if e.per_iteration {
                indexes.push(TimeColumn::new_sequence(
                    ITERATION_TIMELINE,
                    renew(&mut e.iterations),
                ));
            }
            // straight into an Arrow array: no per-value conversion
            let values = Float64Array::from(renew(&mut e.values));
            let column = SerializedComponentBatch::new(
                Arc::new(values) as ArrayRef,
                Scalars::descriptor_scalars(),
            )
            .partitioned(vec![e.labels.len(); rows])
            .map_err(|err| rerun_error("scalars", err))?;
            self.rec
                .send_columns(e.path.as_str(), indexes, [column])
                .map_err(|err| rerun_error(&e.path, err))?;
        }
        let sh = std::mem::take(&mut self.shapes);
        if !sh.points.is_empty() {
            let columns = LineStrips3D::new(sh.points)
                .columns_of_unit_batches()
                .map_err(|e| rerun_error("hull", e))?;
            self.rec
                .send_columns(
                    self.path("hull/deformed"),
                    step_time_columns(sh.steps, sh.times),
                    columns,
                )
                .map_err(|e| rerun_error("hull", e))?;
        }
        if !sh.arrow_lengths.is_empty() {
            let columns = Arrows3D::from_vectors(sh.arrow_vectors)
                .with_origins(sh.arrow_origins)
                .columns(sh.arrow_lengths)
                .map_err(|e| rerun_error("arrows", e))?;
            self.rec
                .send_columns(
                    self.path("hull/loads"),
                    step_time_columns(sh.arrow_steps, sh.arrow_times),
                    columns,
                )
                .map_err(|e| rerun_error("arrows", e))?;
        }
        if !sh.sphere_radii.is_empty() {
            let columns = Ellipsoids3D::from_centers_and_radii(sh.sphere_centres, sh.sphere_radii)
                .columns_of_unit_batches()
                .map_err(|e| rerun_error("bubble", e))?;
            self.rec
                .send_columns(
                    self.path("bubble/sphere"),
                    step_time_columns(sh.sphere_steps, sh.sphere_times),
                    columns,
                )
                .map_err(|e| rerun_error("bubble", e))?;
        }
        Ok(())
    }
}

impl Sink for RerunSink {
    fn wants(&self, channel: &super::plan::Channel, step: usize, emphasis: Emphasis) -> bool {
        match &self.settings {
            Some(s) => emphasis
                .level(s, step)
                .is_some_and(|l| channel.recorded_at(l)),
            None => true,
        }
    }

    fn start(&mut self, plan: &ChannelPlan, run: &RunDescription) -> Result<(), RecordingError> {
        self.nodes = plan.nodes;
        self.part_stride = plan.dof_order.len();
        self.node_positions_m = run.node_positions_m.clone();
        self.deformation_scale = run.deformation_scale;
        self.force_arrow_scale_m_per_n = run.force_arrow_scale_m_per_n;
        let xs = self.node_positions_m.iter().map(|p| p[0]);
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        self.hull_length_m = if hi > lo { hi - lo } else { 1.0 };
        let drawn = self.nodes > 0 && self.node_positions_m.len() == self.nodes;
        for channel in &plan.channels {
            let per_iteration = channel.rate == Rate::Iteration;
            let mut targets = Vec::new();
            for g in &channel.groups {
                self.entities.push(EntityColumn {
                    path: self.path(&g.path),
                    labels: g.labels.clone(),
                    labels_logged: false,
                    started: false,
                    per_iteration,
                    steps: Vec::new(),
                    times: Vec::new(),
                    iterations: Vec::new(),
                    values: Vec::new(),
                });
                targets.push((self.entities.len() - 1, g.start, g.labels.len()));
            }
            self.targets.push(targets);
            let (drawing, loads) = match &channel.key {
                ChannelKey::State {
                    quantity: StateQuantity::Displacement,
                } if drawn => (Drawing::Displacement, Vec::new()),
                ChannelKey::Forces { load_parts, .. } if drawn && !load_parts.is_empty() => {
                    (Drawing::Loads, load_parts.clone())
                }
                ChannelKey::Bubble => (Drawing::Bubble, Vec::new()),
                _ => (Drawing::None, Vec::new()),
            };
            self.drawing.push(drawing);
            self.load_parts.push(loads);
        }
        self.text("info", &run.info_markdown)?;
        self.text("config", &run.config_markdown)?;
        self.log_geometry()?;
        if self.send_blueprint {
            let content = LayoutContent {
                with_3d: drawn || plan.find(|k| *k == ChannelKey::Bubble).is_some(),
                modes: Some(run.modes.clone()),
                with_bubble: plan.find(|k| *k == ChannelKey::Bubble).is_some(),
                with_sections: plan.find(|k| *k == ChannelKey::SectionLoads).is_some(),
            };
            default_blueprint(&self.prefix, &content)
                .send(&self.rec, rerun::blueprint::BlueprintActivation::default())
                .map_err(|e| rerun_error("blueprint", e))?;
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
                if v.is_some_and(|v| v.iter().all(|&x| x == 0.0)) {
                    continue;
                }
                e.started = true;
            }
            match v {
                Some(v) => e.values.extend_from_slice(v),
                None => e.values.extend(std::iter::repeat_n(f64::NAN, len)),
            }
            e.steps.push(index.step);
            e.times.push(index.time_s);
            if e.per_iteration {
                e.iterations.push(index.iteration.unwrap_or(0));
            }
        }
        match self.drawing[channel] {
            Drawing::None => {}
            Drawing::Displacement => self.frame.displacement = Some(self.triples(values, 0)),
            Drawing::Loads => {
                let mut loads = self
                    .frame
                    .loads
                    .take()
                    .unwrap_or_else(|| vec![[0.0; 3]; self.nodes]);
                for &part in &self.load_parts[channel] {
                    let force = self.triples(values, part * self.part_stride);
                    for (l, f) in loads.iter_mut().zip(force) {
                        // the applied load is minus the resisting force
                        for k in 0..3 {
                            l[k] -= f[k];
                        }
                    }
                }
                self.frame.loads = Some(loads);
            }
            Drawing::Bubble => {
                let at = |k: usize| values.get(k).copied().unwrap_or(f64::NAN);
                self.shapes.sphere_centres.push(to_f32(&[
                    at(BUBBLE_CENTRE),
                    at(BUBBLE_CENTRE + 1),
                    at(BUBBLE_CENTRE + 2),
                ]));
                self.shapes.sphere_radii.push(at(BUBBLE_RADIUS) as f32);
                self.shapes.sphere_steps.push(index.step);
                self.shapes.sphere_times.push(index.time_s);
            }
        }
        Ok(())
    }

    fn end_step(&mut self, index: &TimeIndex) -> Result<(), RecordingError> {
        self.push_frame(index);
        self.rows_in_block += 1;
        if self.rows_in_block >= self.block_steps {
            self.flush()?;
        }
        Ok(())
    }

    fn end(&mut self, end: &EndRecord) -> Result<(), RecordingError> {
        let md = format!(
            "# Run {}\n\n{}\n\nlast step {}, t = {} s\n",
            end.status, end.description, end.steps, end.time_s
        );
        self.text("end", &md)
    }

    fn finish(&mut self) -> Result<(), RecordingError> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        self.flush()?;
        if self.live {
            // the file sink flushes at once; a viewer that does not answer is given up on
            if let Err(e) = self
                .rec
                .flush_with_timeout(std::time::Duration::from_secs(5))
            {
                eprintln!("warning: the live Rerun viewer did not take the whole stream ({e}); the .rrd file is complete");
                self.rec.disconnect();
            }
            return Ok(());
        }
        self.rec
            .flush_blocking()
            .map_err(|e| rerun_error("flush", e))
    }
}

/// Takes the contents of `v`, leaving an empty vector of the same capacity.
fn renew<T>(v: &mut Vec<T>) -> Vec<T> {
    let capacity = v.len();
    std::mem::replace(v, Vec::with_capacity(capacity))
}

fn to_f32(p: &[f64; 3]) -> [f32; 3] {
    [p[0] as f32, p[1] as f32, p[2] as f32]
}

fn step_time_columns(steps: Vec<i64>, times: Vec<f64>) -> Vec<TimeColumn> {
    vec![
        TimeColumn::new_sequence(STEP_TIMELINE, steps),
        TimeColumn::new_duration_secs(TIME_TIMELINE, times),
    ]
}
