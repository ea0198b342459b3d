//! The Rerun side of a recording: named vectors become multi-series scalar entities (one per
//! physical vector), buffered per entity for a block of steps and sent as columns
//! (`send_columns`), so memory stays bounded and logging stays cheap; plus the 3-D view of the
//! deformed hull, its load arrows and the bubble sphere.
//!
//! Timelines: `sim_time` (duration), `step` (sequence) and, for per-iteration data,
//! `newton_iteration` (sequence, continuous across steps). No wall-clock `log_time`.

use super::channels::{rerun_target, Field};
use super::RecordingError;
use crate::error::InvalidField;
use rerun::archetypes::{
    Arrows3D, Ellipsoids3D, LineStrips3D, Scalars, SeriesLines, TextDocument, ViewCoordinates,
};
use rerun::components::Radius;
use rerun::external::arrow::array::{ArrayRef, Float64Array};
use rerun::{RecordingStream, RecordingStreamBuilder, SerializedComponentBatch, TimeColumn};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

/// The Rerun application id of every whipsim recording (blueprints must match it).
pub const APPLICATION_ID: &str = "whipsim";

/// Longest wait for the `.rrd` file writer to write what is queued when a recording closes.
const FILE_FLUSH_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(60);

/// Timeline of simulation time.
pub const TIME_TIMELINE: &str = "sim_time";
/// Timeline of step indices.
pub const STEP_TIMELINE: &str = "step";
/// Timeline of the global Newton iteration counter.
pub const ITERATION_TIMELINE: &str = "newton_iteration";

fn rerun_error(context: &str, e: impl std::fmt::Display) -> RecordingError {
    RecordingError::Rerun(format!("{context}: {e}"))
}

/// Where a row sits on the timelines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeIndex {
    /// Step index.
    pub step: i64,
    /// Simulation time, s.
    pub time_s: f64,
    /// Global Newton iteration, for per-iteration rows.
    pub iteration: Option<i64>,
}

/// Opens a `.rrd` file stream with a deterministic recording id and wall-clock time off (the
/// layout is sent once the content is known, see [`default_blueprint`]).
pub fn open_rrd(
    path: &Path,
    recording_id: &str,
    name: &str,
) -> Result<RecordingStream, RecordingError> {
    let rec = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(recording_id)
        .save(path)
        .map_err(|e| rerun_error(&format!("cannot write {}", path.display()), e))?;
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    rec.send_recording_name(name)
        .map_err(|e| rerun_error("recording name", e))?;
    Ok(rec)
}

/// Opens a `.rrd` file stream that is also streamed live to a viewer: at `connect` (a gRPC URL,
/// empty for the default one) or to a viewer spawned from PATH (`spawn`). Both sinks get every
/// message (Rerun's tee); the file stays the archive if the viewer goes away.
pub fn open_rrd_live(
    path: &Path,
    recording_id: &str,
    name: &str,
    connect: Option<&str>,
    spawn: bool,
) -> Result<RecordingStream, RecordingError> {
    if connect.is_none() && !spawn {
        return open_rrd(path, recording_id, name);
    }
    if spawn {
        rerun::spawn(&rerun::SpawnOptions::default())
            .map_err(|e| rerun_error("cannot spawn a Rerun viewer (is `rerun` on PATH?)", e))?;
    }
    if let Some(url) = connect {
        let url = if url.is_empty() {
            rerun::DEFAULT_CONNECT_URL
        } else {
            url
        };
        viewer_listening(url)?;
    }
    let grpc = match connect.filter(|u| !u.is_empty()) {
        Some(url) => {
            let uri: rerun::external::re_uri::ProxyUri = url
                .parse()
                .map_err(|e| rerun_error(&format!("viewer URL `{url}`"), e))?;
            rerun::sink::GrpcSink::new(uri)
        }
        None => rerun::sink::GrpcSink::default(),
    };
    let file = rerun::sink::FileSink::new(path)
        .map_err(|e| rerun_error(&format!("cannot write {}", path.display()), e))?;
    let rec = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(recording_id)
        .set_sinks((grpc, file))
        .map_err(|e| rerun_error("live stream", e))?;
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    rec.send_recording_name(name)
        .map_err(|e| rerun_error("recording name", e))?;
    Ok(rec)
}

/// Checks that something listens at the viewer URL's host and port, so that a run never blocks
/// on a viewer that is not there (the gRPC sink would wait for it when the stream closes).
fn viewer_listening(url: &str) -> Result<(), RecordingError> {
    use std::net::ToSocketAddrs;
    let authority = url
        .split("://")
        .nth(1)
        .and_then(|rest| rest.split('/').next())
        .unwrap_or("");
    let refuse = |reason: String| {
        RecordingError::InvalidSetting(InvalidField::new("recording.connect", url, reason))
    };
    let addresses: Vec<std::net::SocketAddr> = authority
        .to_socket_addrs()
        .map_err(|e| refuse(format!("cannot resolve `{authority}`: {e}")))?
        .collect();
    for address in &addresses {
        if std::net::TcpStream::connect_timeout(address, std::time::Duration::from_secs(2)).is_ok()
        {
            return Ok(());
        }
    }
    Err(refuse(format!(
        "no Rerun viewer listens at {authority}: start one (`rerun`) or use --spawn"
    )))
}

/// What the default layout shows.
#[derive(Debug, Clone, Default)]
pub struct LayoutContent {
    /// A hull or a bubble to draw in 3-D.
    pub with_3d: bool,
    /// Recorded modal coordinates (names); `None`: show whatever is under `hull/modal`.
    pub modes: Option<Vec<String>>,
    /// A bubble radius.
    pub with_bubble: bool,
    /// Section loads.
    pub with_sections: bool,
}

/// The default layout: the deformed hull and the bubble in 3-D beside the run description;
/// a grid of plots: the 2-node modal coordinate, the bubble radius, the Newton residual norm,
/// the energy ledger, the energy dissipated by each mechanism and the vertical bending moment
/// along the hull. `prefix` is the entity path prefix of the recording (`""`, `compare/a/`).
pub fn default_blueprint(prefix: &str, content: &LayoutContent) -> rerun::blueprint::Blueprint {
    use rerun::blueprint::components::PanelState;
    use rerun::blueprint::{
        Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel, Spatial3DView,
        Tabs, TextDocumentView, TimePanel, TimeSeriesView,
    };
    let p = |s: &str| format!("/{prefix}{s}");
    let mut plots: Vec<ContainerLike> = Vec::new();
    match &content.modes {
        Some(modes) if !modes.is_empty() => plots.push(
            TimeSeriesView::new(format!("Modal coordinate {} (kg^½ m)", modes.join(", ")))
                .with_contents(
                    modes
                        .iter()
                        .map(|m| format!("+ {}", p(&format!("hull/modal/{m}/q")))),
                )
                .into(),
        ),
        Some(_) => {}
        None => plots.push(
            TimeSeriesView::new("Modal coordinates")
                .with_contents([format!("+ {}/**", p("hull/modal"))])
                .into(),
        ),
    }
    if content.with_bubble {
        plots.push(
            TimeSeriesView::new("Bubble radius (m)")
                .with_contents([
                    format!("+ {}", p("bubble/bubble_radius_m")),
                    format!("+ {}", p("bubble/radius_m")),
                ])
                .into(),
        );
    }
    plots.push(
        TimeSeriesView::new("Newton residual norm (N)")
            .with_contents([format!("+ {}", p("newton/residual_norm"))])
            .into(),
    );
    plots.push(
        TimeSeriesView::new("Energy ledger (J)")
            .with_contents([format!("+ {}", p("energy/totals"))])
            .into(),
    );
    plots.push(
        TimeSeriesView::new("Dissipated by mechanism (J)")
            .with_contents([format!("+ {}", p("energy/dissipated"))])
            .into(),
    );
    if content.with_sections {
        plots.push(
            TimeSeriesView::new("Vertical bending moment (N m)")
                .with_contents([format!("+ {}", p("hull/section/vertical_moment_nm"))])
                .into(),
        );
    }
    let mut left: Vec<ContainerLike> = Vec::new();
    if content.with_3d {
        left.push(
            Spatial3DView::new("Deformed hull")
                .with_origin("/")
                .with_contents([
                    format!("+ {}/**", p("hull")),
                    format!("+ {}", p("bubble/sphere")),
                ])
                .into(),
        );
    }
    left.push(
        TextDocumentView::new("Run")
            .with_origin(p("run"))
            .with_contents(["+ $origin/**"])
            .into(),
    );
    Blueprint::new(
        Horizontal::new([
            Tabs::new(left).into(),
            Grid::new(plots).with_grid_columns(2).into(),
        ])
        .with_column_shares([0.4, 0.6]),
    )
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
    .with_time_panel(
        TimePanel::new()
            .with_timeline(TIME_TIMELINE)
            .with_state(PanelState::Collapsed),
    )
}

#[derive(Debug)]
struct EntityColumn {
    path: String,
    labels: Vec<String>,
    slot_of_label: HashMap<String, usize>,
    logged_labels: usize,
    per_iteration: bool,
    steps: Vec<i64>,
    times: Vec<f64>,
    iterations: Vec<i64>,
    values: Vec<f64>,
    lengths: Vec<usize>,
}

#[derive(Debug)]
struct Mapping {
    version: u64,
    /// Per entity touched: for each of its slots the index of the source value.
    targets: Vec<(usize, Vec<Option<usize>>)>,
}

/// Geometry for the 3-D view.
#[derive(Debug, Clone)]
pub struct HullGeometry {
    /// Undeformed node positions, m.
    pub node_positions_m: Vec<[f64; 3]>,
    /// Displacement factor for the drawing.
    pub deformation_scale: f64,
    /// Arrow length per newton, m/N; `None`: largest arrow = a tenth of the hull length.
    pub force_arrow_scale_m_per_n: Option<f64>,
}

impl HullGeometry {
    fn length(&self) -> f64 {
        let xs = self.node_positions_m.iter().map(|p| p[0]);
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        if hi > lo {
            hi - lo
        } else {
            1.0
        }
    }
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

/// Writes named vectors and the 3-D view into one recording stream, under a path prefix.
pub struct RerunWriter {
    rec: RecordingStream,
    prefix: String,
    label_prefix: String,
    block_steps: usize,
    rows_in_block: usize,
    entities: Vec<EntityColumn>,
    entity_of_path: HashMap<String, usize>,
    topics: Vec<String>,
    mappings: Vec<[Option<Mapping>; 4]>,
    hull: Option<HullGeometry>,
    shapes: ShapeColumns,
    /// Streams live to a viewer too: flush with a timeout so a viewer that is not there (or
    /// went away) never holds the run.
    live: bool,
}

fn field_slot(field: Field) -> usize {
    match field {
        Field::Position => 0,
        Field::Velocity => 1,
        Field::Effort => 2,
        Field::Data => 3,
    }
}

impl RerunWriter {
    /// A writer into `rec` under `prefix` (`""` or `compare/a/`), sending columns every
    /// `block_steps` steps.
    pub fn new(rec: RecordingStream, prefix: &str, block_steps: usize) -> Self {
        Self {
            rec,
            prefix: prefix.to_string(),
            label_prefix: String::new(),
            block_steps: block_steps.max(1),
            rows_in_block: 0,
            entities: Vec::new(),
            entity_of_path: HashMap::new(),
            topics: Vec::new(),
            mappings: Vec::new(),
            hull: None,
            shapes: ShapeColumns::default(),
            live: false,
        }
    }

    /// Marks the stream as also going to a live viewer.
    pub fn with_live_viewer(mut self, live: bool) -> Self {
        self.live = live;
        self
    }

    /// Prefixes every series name (`"a "` and `"b "` when two runs share plots).
    pub fn with_label_prefix(mut self, label_prefix: &str) -> Self {
        self.label_prefix = label_prefix.to_string();
        self
    }

    /// The stream.
    pub fn stream(&self) -> &RecordingStream {
        &self.rec
    }

    fn path(&self, p: &str) -> String {
        format!("{}{p}", self.prefix)
    }

    /// Registers a topic; the id is used by [`RerunWriter::push`].
    pub fn topic(&mut self, topic: &str) -> usize {
        if let Some(i) = self.topics.iter().position(|t| t == topic) {
            return i;
        }
        self.topics.push(topic.to_string());
        self.mappings.push([None, None, None, None]);
        self.topics.len() - 1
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

    /// Sets the hull geometry: logs the undeformed hull and the axes.
    pub fn set_hull(&mut self, hull: HullGeometry) -> Result<(), RecordingError> {
        let err = |e| rerun_error("hull", e);
        self.rec
            .log_static(self.path(""), &ViewCoordinates::RIGHT_HAND_Z_UP())
            .map_err(err)?;
        if !hull.node_positions_m.is_empty() {
            let strip: Vec<[f32; 3]> = hull.node_positions_m.iter().map(to_f32).collect();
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
            .map_err(err)?;
        self.hull = Some(hull);
        Ok(())
    }

    /// Appends one row of a named vector: `values[i]` is channel `names[i]`; `version` must
    /// change whenever `names` does.
    pub fn push(
        &mut self,
        topic: usize,
        field: Field,
        version: u64,
        names: &[String],
        values: &[f64],
        index: &TimeIndex,
    ) {
        let slot = field_slot(field);
        let stale = match &self.mappings[topic][slot] {
            Some(m) => m.version != version,
            None => true,
        };
        if stale {
            let mapping = self.build_mapping(topic, field, version, names);
            self.mappings[topic][slot] = Some(mapping);
        }
        let Some(mapping) = &self.mappings[topic][slot] else {
            return;
        };
        for (entity, sources) in &mapping.targets {
            let e = &mut self.entities[*entity];
            e.values.reserve(sources.len());
            for s in sources {
                e.values.push(match *s {
                    Some(i) if i < values.len() => values[i],
                    _ => f64::NAN,
                });
            }
            e.lengths.push(sources.len());
            e.steps.push(index.step);
            e.times.push(index.time_s);
            if e.per_iteration {
                e.iterations.push(index.iteration.unwrap_or(0));
            }
        }
    }

    fn build_mapping(
        &mut self,
        topic: usize,
        field: Field,
        version: u64,
        names: &[String],
    ) -> Mapping {
        let topic_name = self.topics[topic].clone();
        let mut per_entity: Vec<(usize, Vec<(usize, usize)>)> = Vec::new();
        for (i, name) in names.iter().enumerate() {
            let Some((path, label)) = rerun_target(&topic_name, field, name) else {
                continue;
            };
            let full = self.path(&path);
            let entity = match self.entity_of_path.get(&full) {
                Some(&e) => e,
                None => {
                    self.entities.push(EntityColumn {
                        path: full.clone(),
                        labels: Vec::new(),
                        slot_of_label: HashMap::new(),
                        logged_labels: 0,
                        per_iteration: topic_name == super::schema::NEWTON_TOPIC
                            || topic_name == super::schema::RESIDUAL_TOPIC,
                        steps: Vec::new(),
                        times: Vec::new(),
                        iterations: Vec::new(),
                        values: Vec::new(),
                        lengths: Vec::new(),
                    });
                    self.entity_of_path.insert(full, self.entities.len() - 1);
                    self.entities.len() - 1
                }
            };
            let e = &mut self.entities[entity];
            let slot = match e.slot_of_label.get(&label) {
                Some(&s) => s,
                None => {
                    e.labels.push(label.clone());
                    e.slot_of_label.insert(label, e.labels.len() - 1);
                    e.labels.len() - 1
                }
            };
            match per_entity.iter_mut().find(|(k, _)| *k == entity) {
                Some((_, list)) => list.push((slot, i)),
                None => per_entity.push((entity, vec![(slot, i)])),
            }
        }
        let targets = per_entity
            .into_iter()
            .map(|(entity, list)| {
                let mut sources = vec![None; self.entities[entity].labels.len()];
                for (slot, i) in list {
                    sources[slot] = Some(i);
                }
                (entity, sources)
            })
            .collect();
        Mapping { version, targets }
    }

    /// Appends the deformed hull for one step: `displacement(node)` gives the translations
    /// (u, v, w) of a node, m; `load(node)` the load force on it, N (arrows), if any.
    pub fn push_hull(
        &mut self,
        index: &TimeIndex,
        displacement: impl Fn(usize) -> [f64; 3],
        load: Option<&dyn Fn(usize) -> [f64; 3]>,
    ) {
        let Some(hull) = &self.hull else {
            return;
        };
        if hull.node_positions_m.is_empty() {
            return;
        }
        let s = hull.deformation_scale;
        let positions: Vec<[f32; 3]> = hull
            .node_positions_m
            .iter()
            .enumerate()
            .map(|(n, p)| {
                let d = displacement(n);
                to_f32(&[p[0] + s * d[0], p[1] + s * d[1], p[2] + s * d[2]])
            })
            .collect();
        if let Some(load) = load {
            let forces: Vec<[f64; 3]> = (0..positions.len()).map(load).collect();
            let largest = forces
                .iter()
                .map(|f| (f[0] * f[0] + f[1] * f[1] + f[2] * f[2]).sqrt())
                .fold(0.0f64, f64::max);
            let scale = match hull.force_arrow_scale_m_per_n {
                Some(k) => k,
                None if largest > 0.0 => 0.1 * hull.length() / largest,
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

    /// Appends the bubble sphere for one step (centre, m; radius, m).
    pub fn push_sphere(&mut self, index: &TimeIndex, centre: [f64; 3], radius: f64) {
        self.shapes.sphere_centres.push(to_f32(&centre));
        self.shapes.sphere_radii.push(radius as f32);
        self.shapes.sphere_steps.push(index.step);
        self.shapes.sphere_times.push(index.time_s);
    }

    /// Ends a step row; sends the block when it is full.
    pub fn end_step(&mut self) -> Result<(), RecordingError> {
        self.rows_in_block += 1;
        if self.rows_in_block >= self.block_steps {
            self.flush()?;
        }
        Ok(())
    }

    /// Sends everything buffered.
    pub fn flush(&mut self) -> Result<(), RecordingError> {
        self.rows_in_block = 0;
        for e in &mut self.entities {
            if e.labels.len() > e.logged_labels {
                self.rec
                    .log_static(
                        e.path.as_str(),
                        &SeriesLines::new().with_names(
                            e.labels.iter().map(|l| format!("{}{l}", self.label_prefix)),
                        ),
                    )
                    .map_err(|err| rerun_error("series names", err))?;
                e.logged_labels = e.labels.len();
            }
            if e.lengths.is_empty() {
                continue;
            }
            // the next block has the same size: keep the capacities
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
            let lengths = renew(&mut e.lengths);
            // straight into an Arrow array: no per-value conversion
            let values = Float64Array::from(renew(&mut e.values));
            let column = SerializedComponentBatch::new(
                Arc::new(values) as ArrayRef,
                Scalars::descriptor_scalars(),
            )
            .partitioned(lengths)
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

    /// Sends what is buffered and waits until the stream has written it.
    pub fn finish(&mut self) -> Result<(), RecordingError> {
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
        // bounded: after a write error (a full disk) Rerun's file writer thread is gone and a
        // flush queued behind the failed write is never answered; an unbounded wait would hang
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
