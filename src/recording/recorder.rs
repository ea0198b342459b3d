//! The recorder: an [`Observer`] that writes every recorded step, Newton iteration and force
//! component to a Rerun `.rrd` file and an MCAP file, and closes both however the run ends.

use super::cdr;
use super::cdr::MultiArrayDimension;
use super::channels::{self, Field, ModelForceChannels};
use super::context::{RecordingContext, SectionLoads};
use super::mcap_sink::{ChannelId, McapSink, McapStatistics};
use super::rerun_sink::{self, HullGeometry, RerunWriter, TimeIndex};
use super::run_dir::RunDirectory;
use super::schema::{self, MessageType};
use super::settings::{RecordingLevel, RecordingSettings};
use super::RecordingError;
use crate::dof::DOFS_PER_NODE;
use crate::force::EnergyRole;
use crate::solver::{IterationEvent, Observer, ObserverError, RunEnd, RunStart, StepEvent};
use crate::system::System;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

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

/// How the run ended, as the recorder writes it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct EndRecord {
    /// `completed`, `failed`, `interrupted`, `observer_failed`, `panicked` or `abandoned`.
    pub status: String,
    /// One line.
    pub description: String,
    /// Last accepted step.
    pub steps: usize,
    /// Its time, s.
    pub time_s: f64,
}

#[derive(Debug, Clone, Copy)]
struct Topic {
    mcap: Option<ChannelId>,
    rerun: usize,
}

struct ScalarChannels {
    sources: Vec<(usize, usize)>,
    names: Vec<String>,
    topic: Topic,
}

/// What the recorder learnt of the system at the start.
struct Layout {
    dof_names: Vec<String>,
    state: Option<Topic>,
    forces: Vec<(ModelForceChannels, Topic)>,
    energy_names: Vec<String>,
    energy: Topic,
    bubble: Option<ScalarChannels>,
    sphere: Option<[usize; 4]>,
    scalars: Option<ScalarChannels>,
    hull_names: Vec<String>,
    hull: Option<Topic>,
    section_names: Vec<String>,
    section_dims: Arc<Vec<MultiArrayDimension>>,
    sections: Option<Topic>,
    stations: usize,
    newton_names: Vec<String>,
    newton: Option<Topic>,
    newton_step_names: Vec<String>,
    newton_step: Topic,
    residual: Option<Topic>,
    residual_dims: Arc<Vec<MultiArrayDimension>>,
    load_components: Vec<(usize, usize)>,
    nodes: usize,
}

struct PendingIteration {
    step: usize,
    time: f64,
    iteration: usize,
    global_iteration: u64,
    residual_norm: f64,
    relative_residual: f64,
    increment_norm: f64,
    tangent_rebuilt: bool,
}

#[derive(Default)]
struct Sinks {
    rerun: Option<RerunWriter>,
    mcap: Option<McapSink>,
}

impl Sinks {
    #[allow(clippy::too_many_arguments)]
    fn array(
        &mut self,
        topic: Topic,
        sequence: u64,
        index: &TimeIndex,
        dims: &Arc<Vec<MultiArrayDimension>>,
        names: &[String],
        values: &[f64],
    ) -> Result<(), RecordingError> {
        if let (Some(m), Some(ch)) = (self.mcap.as_mut(), topic.mcap) {
            m.array(ch, sequence, index.time_s, dims, values)?;
        }
        if let Some(r) = self.rerun.as_mut() {
            r.push(topic.rerun, Field::Data, 0, names, values, index);
        }
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn joint(
        &mut self,
        topic: Topic,
        sequence: u64,
        index: &TimeIndex,
        version: u64,
        names: &[String],
        position: &[f64],
        velocity: &[f64],
        effort: &[f64],
    ) -> Result<(), RecordingError> {
        if let (Some(m), Some(ch)) = (self.mcap.as_mut(), topic.mcap) {
            m.joint_state(
                ch,
                sequence,
                index.time_s,
                version,
                names,
                position,
                velocity,
                effort,
            )?;
        }
        if let Some(r) = self.rerun.as_mut() {
            for (field, values) in [
                (Field::Position, position),
                (Field::Velocity, velocity),
                (Field::Effort, effort),
            ] {
                if !values.is_empty() {
                    r.push(topic.rerun, field, version, names, values, index);
                }
            }
        }
        Ok(())
    }
}

/// Records a run to `.rrd` and MCAP. Build it, pass it to [`crate::solver::Analysis::run`]
/// (alone or in [`crate::solver::Observers`]); the files are complete when the run returns,
/// and also when the run panics (the recorder closes them when dropped).
pub struct Recorder {
    settings: RecordingSettings,
    context: RecordingContext,
    run_dir: Option<RunDirectory>,
    rrd_path: Option<PathBuf>,
    sinks: Sinks,
    layout: Option<Layout>,
    stats: RecordingStatistics,
    started: Instant,
    last_recorded_step: Option<usize>,
    last_seen: (usize, f64, usize),
    pending: Vec<PendingIteration>,
    pending_recorded: bool,
    scratch: Vec<f64>,
    finished: bool,
    end: Option<EndRecord>,
    /// The `/run/end` channel, added first so that even a run refused at its start ends with
    /// its final record.
    run_end: Option<ChannelId>,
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

    /// Records into the given files (either may be `None`).
    pub fn to_files(
        settings: RecordingSettings,
        context: RecordingContext,
        rrd: Option<&Path>,
        mcap: Option<&Path>,
    ) -> Result<Self, RecordingError> {
        settings.validate()?;
        super::run_dir::check_name("study", &context.study)?;
        super::run_dir::check_name("run_id", &context.run_id)?;
        let mut sinks = Sinks::default();
        if let Some(path) = rrd {
            let id = format!("{}/{}", context.study, context.run_id);
            let rec = rerun_sink::open_rrd_live(
                path,
                &id,
                &id,
                settings.connect.as_deref(),
                settings.spawn,
            )?;
            sinks.rerun = Some(
                RerunWriter::new(rec, "", settings.block_steps)
                    .with_live_viewer(settings.connect.is_some() || settings.spawn),
            );
        }
        let mut run_end = None;
        if let Some(path) = mcap {
            let mut sink = McapSink::create(path)?;
            run_end = Some(sink.add_channel(schema::RUN_END_TOPIC, MessageType::String, &[])?);
            sinks.mcap = Some(sink);
        }
        Ok(Self {
            settings,
            context,
            run_dir: None,
            rrd_path: rrd.map(Path::to_path_buf),
            sinks,
            layout: None,
            stats: RecordingStatistics::default(),
            started: Instant::now(),
            last_recorded_step: None,
            last_seen: (0, 0.0, 0),
            pending: Vec::new(),
            pending_recorded: false,
            scratch: Vec::new(),
            finished: false,
            end: None,
            run_end,
        })
    }

    /// What has been recorded (complete after the run).
    pub fn statistics(&self) -> &RecordingStatistics {
        &self.stats
    }

    /// The final record, once the run has ended.
    pub fn end_record(&self) -> Option<&EndRecord> {
        self.end.as_ref()
    }

    fn build_layout(&mut self, start: &RunStart) -> Result<Layout, RecordingError> {
        let system = start.system;
        let n = system.dimension();
        self.context.validate(n)?;
        let level = self.settings.level;
        let per_dof = level != RecordingLevel::Summary || self.settings.trace.is_some();
        let residuals = level == RecordingLevel::Full || self.settings.trace.is_some();
        let sinks = &mut self.sinks;
        let mut topic = |name: &str,
                         kind: MessageType,
                         extra: &[(&str, String)]|
         -> Result<Topic, RecordingError> {
            let mcap = match sinks.mcap.as_mut() {
                Some(m) => Some(m.add_channel(name, kind, extra)?),
                None => None,
            };
            let rerun = sinks.rerun.as_mut().map_or(0, |r| r.topic(name));
            Ok(Topic { mcap, rerun })
        };
        let state = per_dof
            .then(|| topic(schema::STATE_TOPIC, MessageType::JointState, &[]))
            .transpose()?;
        let mut forces = Vec::new();
        if per_dof {
            for m in 0..system.models().len() {
                if system.models()[m].components.is_empty() {
                    continue;
                }
                let channels = ModelForceChannels::new(system, m);
                let t = topic(&channels.topic, MessageType::JointState, &[])?;
                forces.push((channels, t));
            }
        }
        let energy = topic(schema::ENERGY_TOPIC, MessageType::JointState, &[])?;
        let mut bubble_sources = Vec::new();
        let mut scalar_sources = Vec::new();
        for (m, info) in system.models().iter().enumerate() {
            for (s, name) in info.scalar_names.iter().enumerate() {
                if channels::is_bubble_scalar(&info.name, name) {
                    bubble_sources.push((m, s, name.clone()));
                } else {
                    scalar_sources.push((m, s, format!("{}/{name}", info.name)));
                }
            }
        }
        let bubble = if bubble_sources.is_empty() {
            None
        } else {
            Some(ScalarChannels {
                sources: bubble_sources.iter().map(|(m, s, _)| (*m, *s)).collect(),
                names: bubble_sources.into_iter().map(|(_, _, n)| n).collect(),
                topic: topic(schema::BUBBLE_TOPIC, MessageType::JointState, &[])?,
            })
        };
        let sphere = bubble.as_ref().and_then(|b| {
            let find = |k: &str| b.names.iter().position(|n| n == k);
            let c = channels::BUBBLE_SPHERE_SCALARS;
            Some([find(c[0])?, find(c[1])?, find(c[2])?, find(c[3])?])
        });
        let scalars = if scalar_sources.is_empty() {
            None
        } else {
            Some(ScalarChannels {
                sources: scalar_sources.iter().map(|(m, s, _)| (*m, *s)).collect(),
                names: scalar_sources.into_iter().map(|(_, _, n)| n).collect(),
                topic: topic(schema::SCALARS_TOPIC, MessageType::JointState, &[])?,
            })
        };
        let mut hull_names = Vec::new();
        for mode in &self.context.modal_coordinates {
            hull_names.push(format!("modal/{}/q", mode.name));
            hull_names.push(format!("modal/{}/q_dot", mode.name));
        }
        let hull = (!hull_names.is_empty())
            .then(|| topic(schema::HULL_TOPIC, MessageType::JointState, &[]))
            .transpose()?;
        let mut stations = 0;
        let mut section_names = Vec::new();
        let mut stations_x = Vec::new();
        if let Some(f) = &self.context.section_loads {
            let loads = f(start.initial.x);
            stations = loads.len();
            stations_x = loads.iter().map(|l| l.x_m).collect();
            for quantity in SectionLoads::QUANTITIES {
                for (i, l) in loads.iter().enumerate() {
                    section_names.push(format!("{quantity}/s{i:02}@x={:.2}m", l.x_m));
                }
            }
        }
        let quantities = SectionLoads::QUANTITIES.len() as u32;
        let section_dims = Arc::new(vec![
            MultiArrayDimension {
                label: "quantity".into(),
                size: quantities,
                stride: quantities * stations as u32,
            },
            MultiArrayDimension {
                label: "station".into(),
                size: stations as u32,
                stride: stations as u32,
            },
        ]);
        let sections = (stations > 0)
            .then(|| {
                topic(
                    schema::SECTION_LOADS_TOPIC,
                    MessageType::Float64MultiArray,
                    &[
                        ("names", serde_json::json!(section_names).to_string()),
                        (
                            "quantities",
                            serde_json::json!(SectionLoads::QUANTITIES).to_string(),
                        ),
                        ("stations_x_m", serde_json::json!(stations_x).to_string()),
                    ],
                )
            })
            .transpose()?;
        // always present: at level summary it holds the iterations of a failed step
        let newton = Some(topic(schema::NEWTON_TOPIC, MessageType::JointState, &[])?);
        let newton_step = topic(schema::NEWTON_STEP_TOPIC, MessageType::JointState, &[])?;
        let residual = residuals
            .then(|| topic(schema::RESIDUAL_TOPIC, MessageType::Float64MultiArray, &[]))
            .transpose()?;
        let load_components = system
            .models()
            .iter()
            .enumerate()
            .flat_map(|(m, info)| {
                info.components
                    .iter()
                    .enumerate()
                    .filter(|(_, c)| c.role == EnergyRole::Load)
                    .map(move |(c, _)| (m, c))
            })
            .collect();
        Ok(Layout {
            dof_names: system.dof_names().to_vec(),
            state,
            forces,
            energy_names: channels::energy_names(system),
            energy,
            bubble,
            sphere,
            scalars,
            hull_names,
            hull,
            section_names,
            section_dims,
            sections,
            stations,
            newton_names: schema::NEWTON_FIELDS
                .iter()
                .map(|s| s.to_string())
                .collect(),
            newton,
            newton_step_names: vec!["iterations".to_string()],
            newton_step,
            residual,
            residual_dims: Arc::new(vec![MultiArrayDimension {
                label: "dof".into(),
                size: n as u32,
                stride: n as u32,
            }]),
            load_components,
            nodes: self.context.node_positions_m.len(),
        })
    }

    fn describe_run(&self, start: &RunStart) -> (BTreeMap<String, String>, String, String) {
        let system = start.system;
        let git = self.context.resolved_git_revision();
        let json = |v: serde_json::Value| v.to_string();
        let mut meta = BTreeMap::new();
        meta.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
        meta.insert("git_revision".into(), git.clone());
        meta.insert("study".into(), self.context.study.clone());
        meta.insert("run_id".into(), self.context.run_id.clone());
        meta.insert("dt_s".into(), format!("{:e}", start.dt));
        meta.insert("planned_steps".into(), start.planned_steps.to_string());
        meta.insert("start_time_s".into(), format!("{:e}", start.start_time));
        meta.insert("dof_count".into(), system.dimension().to_string());
        meta.insert(
            "dof_names".into(),
            json(serde_json::json!(system.dof_names())),
        );
        meta.insert(
            "models".into(),
            serde_json::to_string(system.models()).unwrap_or_default(),
        );
        meta.insert(
            "node_positions_m".into(),
            json(serde_json::json!(self.context.node_positions_m)),
        );
        meta.insert(
            "recording_settings".into(),
            serde_json::to_string(&self.settings).unwrap_or_default(),
        );
        meta.insert(
            "deformation_scale".into(),
            self.settings.deformation_scale.to_string(),
        );
        meta.insert(
            "resolved_config".into(),
            self.context.resolved_config_toml.clone(),
        );

        let mut info = format!(
            "# {} / {}\n\n| | |\n|---|---|\n| whipsim | {} |\n| git revision | `{git}` |\n\
             | time step | {:e} s |\n| planned steps | {} |\n| DOF | {} |\n| recording | level `{}`, every {} step(s){} |\n\
             | deformation scale (3-D view) | ×{} |\n",
            self.context.study,
            self.context.run_id,
            env!("CARGO_PKG_VERSION"),
            start.dt,
            start.planned_steps,
            system.dimension(),
            self.settings.level,
            self.settings.every,
            self.settings
                .trace
                .map(|t| format!(", steps {t} traced at level full"))
                .unwrap_or_default(),
            self.settings.deformation_scale,
        );
        info.push_str(
            "\n## Models\n\n| model | components (role) | own DOF | scalars |\n|---|---|---|---|\n",
        );
        for m in system.models() {
            let components: Vec<String> = m
                .components
                .iter()
                .map(|c| format!("{} ({:?})", c.name, c.role).to_lowercase())
                .collect();
            info.push_str(&format!(
                "| {} | {} | {} | {} |\n",
                m.name,
                components.join(", "),
                m.own_dofs.len(),
                m.scalar_names.join(", ")
            ));
        }
        let notes = system.notes();
        if !notes.is_empty() {
            info.push_str("\n## Notes\n\n");
            for n in notes {
                info.push_str(&format!("- {n}\n"));
            }
        }
        let config = format!(
            "# Resolved configuration\n\n```toml\n{}\n```\n",
            self.context.resolved_config_toml
        );
        (meta, info, config)
    }

    fn write_start(&mut self, start: &RunStart) -> Result<(), RecordingError> {
        let (meta, info, config) = self.describe_run(start);
        let layout = self.layout.as_ref();
        let content = rerun_sink::LayoutContent {
            with_3d: !self.context.node_positions_m.is_empty()
                || layout.is_some_and(|l| l.sphere.is_some()),
            modes: Some(
                self.context
                    .modal_coordinates
                    .iter()
                    .map(|m| m.name.clone())
                    .collect(),
            ),
            with_bubble: layout.is_some_and(|l| l.bubble.is_some()),
            with_sections: layout.is_some_and(|l| l.sections.is_some()),
        };
        if let Some(m) = self.sinks.mcap.as_mut() {
            m.metadata(schema::RUN_METADATA, meta)?;
            let (name, bytes) = match &self.context.config_file {
                Some((name, bytes)) => (name.clone(), bytes.clone()),
                None => (
                    "config.toml".to_string(),
                    self.context.resolved_config_toml.as_bytes().to_vec(),
                ),
            };
            m.attach(&name, "application/toml", &bytes)?;
        }
        if let Some(r) = self.sinks.rerun.as_mut() {
            r.text("info", &info)?;
            r.text("config", &config)?;
            r.set_hull(HullGeometry {
                node_positions_m: self.context.node_positions_m.clone(),
                deformation_scale: self.settings.deformation_scale,
                force_arrow_scale_m_per_n: self.settings.force_arrow_scale_m_per_n,
            })?;
            rerun_sink::default_blueprint("", &content)
                .send(r.stream(), rerun::blueprint::BlueprintActivation::default())
                .map_err(|e| RecordingError::Rerun(format!("blueprint: {e}")))?;
        }
        Ok(())
    }

    fn record_step(
        &mut self,
        event: &StepEvent,
        level: RecordingLevel,
    ) -> Result<(), RecordingError> {
        let Some(layout) = self.layout.as_mut() else {
            return Ok(());
        };
        let sinks = &mut self.sinks;
        let scratch = &mut self.scratch;
        let system: &System = event.system;
        let index = TimeIndex {
            step: event.step as i64,
            time_s: event.time,
            iteration: None,
        };
        let seq = event.step as u64;
        let per_dof = level != RecordingLevel::Summary;
        if per_dof {
            if let Some(t) = layout.state {
                sinks.joint(
                    t,
                    seq,
                    &index,
                    0,
                    &layout.dof_names,
                    event.x,
                    event.v,
                    event.a,
                )?;
            }
            let forces = system.component_forces();
            for (channels, t) in layout.forces.iter_mut() {
                let model_forces = &forces[channels.model];
                channels.update(model_forces, &layout.dof_names);
                channels.values(model_forces, scratch);
                sinks.joint(
                    *t,
                    seq,
                    &index,
                    channels.version,
                    &channels.names,
                    &[],
                    &[],
                    scratch,
                )?;
            }
        }
        channels::energy_values(system, event.energy, scratch);
        sinks.joint(
            layout.energy,
            seq,
            &index,
            0,
            &layout.energy_names,
            scratch,
            &[],
            &[],
        )?;
        let need_scalars = layout.bubble.is_some() || layout.scalars.is_some();
        let scalar_values = if need_scalars {
            system.scalar_values()
        } else {
            Vec::new()
        };
        let gather = |c: &ScalarChannels, out: &mut Vec<f64>| {
            out.clear();
            out.extend(
                c.sources
                    .iter()
                    .map(|&(m, s)| scalar_values[m].get(s).copied().unwrap_or(f64::NAN)),
            );
        };
        if let Some(b) = &layout.bubble {
            gather(b, scratch);
            sinks.joint(b.topic, seq, &index, 0, &b.names, scratch, &[], &[])?;
            if let (Some(s), Some(r)) = (layout.sphere, sinks.rerun.as_mut()) {
                r.push_sphere(
                    &index,
                    [scratch[s[0]], scratch[s[1]], scratch[s[2]]],
                    scratch[s[3]],
                );
            }
        }
        if let Some(c) = &layout.scalars {
            gather(c, scratch);
            sinks.joint(c.topic, seq, &index, 0, &c.names, scratch, &[], &[])?;
        }
        if let Some(t) = layout.hull {
            scratch.clear();
            for mode in &self.context.modal_coordinates {
                scratch.push(mode.project(event.x));
                scratch.push(mode.project(event.v));
            }
            sinks.joint(t, seq, &index, 0, &layout.hull_names, scratch, &[], &[])?;
        }
        if let (Some(t), Some(f)) = (layout.sections, &self.context.section_loads) {
            let loads = f(event.x);
            if loads.len() != layout.stations {
                return Err(RecordingError::InvalidContext {
                    field: "section_loads",
                    reason: format!(
                        "returned {} stations at step {}, {} at the start",
                        loads.len(),
                        event.step,
                        layout.stations
                    ),
                });
            }
            scratch.clear();
            for q in 0..SectionLoads::QUANTITIES.len() {
                scratch.extend(loads.iter().map(|l| l.values()[q]));
            }
            sinks.array(
                t,
                seq,
                &index,
                &layout.section_dims,
                &layout.section_names,
                scratch,
            )?;
        }
        sinks.joint(
            layout.newton_step,
            seq,
            &index,
            0,
            &layout.newton_step_names,
            &[event.iterations as f64],
            &[],
            &[],
        )?;
        if let Some(r) = sinks.rerun.as_mut() {
            if per_dof && layout.nodes > 0 {
                let x = event.x;
                let forces = system.component_forces();
                let loads = &layout.load_components;
                let load = |node: usize| {
                    let mut f = [0.0; 3];
                    for &(m, c) in loads {
                        for (k, fk) in f.iter_mut().enumerate() {
                            // the applied load is minus the resisting force
                            *fk -= forces[m][c][node * DOFS_PER_NODE + k];
                        }
                    }
                    f
                };
                let load_ref: Option<&dyn Fn(usize) -> [f64; 3]> =
                    (!loads.is_empty()).then_some(&load as &dyn Fn(usize) -> [f64; 3]);
                r.push_hull(
                    &index,
                    |node| {
                        let b = node * DOFS_PER_NODE;
                        [x[b], x[b + 1], x[b + 2]]
                    },
                    load_ref,
                );
            }
            r.end_step()?;
        }
        self.last_recorded_step = Some(event.step);
        self.stats.steps_recorded += 1;
        Ok(())
    }

    fn record_iteration(
        &mut self,
        it: &PendingIteration,
        residual: Option<&[f64]>,
    ) -> Result<(), RecordingError> {
        let Some(layout) = self.layout.as_ref() else {
            return Ok(());
        };
        let index = TimeIndex {
            step: it.step as i64,
            time_s: it.time,
            iteration: Some(it.global_iteration as i64),
        };
        if let Some(t) = layout.newton {
            let values = [
                it.step as f64,
                it.iteration as f64,
                it.global_iteration as f64,
                it.residual_norm,
                it.relative_residual,
                it.increment_norm,
                if it.tangent_rebuilt { 1.0 } else { 0.0 },
            ];
            self.sinks.joint(
                t,
                it.global_iteration,
                &index,
                0,
                &layout.newton_names,
                &values,
                &[],
                &[],
            )?;
        }
        if let (Some(t), Some(r)) = (layout.residual, residual) {
            self.sinks.array(
                t,
                it.global_iteration,
                &index,
                &layout.residual_dims,
                &layout.dof_names,
                r,
            )?;
        }
        self.stats.iterations_recorded += 1;
        Ok(())
    }

    fn write_end(&mut self, end: EndRecord) -> Result<(), RecordingError> {
        let json = serde_json::to_string(&end).unwrap_or_default();
        let mut first_error = None;
        if let Some(m) = self.sinks.mcap.as_mut() {
            if let Some(ch) = self.run_end {
                if let Err(e) = m.write(ch, end.steps as u64, end.time_s, cdr::encode_string(&json))
                {
                    first_error.get_or_insert(e);
                }
            }
            let mut entries = BTreeMap::new();
            entries.insert("status".to_string(), end.status.clone());
            entries.insert("description".to_string(), end.description.clone());
            entries.insert("steps".to_string(), end.steps.to_string());
            entries.insert("time_s".to_string(), format!("{:e}", end.time_s));
            if let Err(e) = m.metadata(schema::RUN_END_METADATA, entries) {
                first_error.get_or_insert(e);
            }
        }
        if let Some(r) = self.sinks.rerun.as_mut() {
            let md = format!(
                "# Run {}\n\n{}\n\nlast step {}, t = {} s\n",
                end.status, end.description, end.steps, end.time_s
            );
            if let Err(e) = r.text("end", &md) {
                first_error.get_or_insert(e);
            }
        }
        self.end = Some(end);
        first_error.map_or(Ok(()), Err)
    }

    /// Flushes and closes both files and writes the summary. Idempotent.
    fn close(&mut self) -> Result<(), RecordingError> {
        if self.finished {
            return Ok(());
        }
        self.finished = true;
        let mut first_error = None;
        if let Some(mut r) = self.sinks.rerun.take() {
            if let Err(e) = r.finish() {
                let named = match &self.rrd_path {
                    Some(path) => RecordingError::Rerun(format!("{}: {e}", path.display())),
                    None => e,
                };
                first_error.get_or_insert(named);
            }
            drop(r); // the last handle: the stream writes its footer
        }
        if let Some(path) = &self.rrd_path {
            let bytes = std::fs::metadata(path).map(|m| m.len()).unwrap_or(0);
            self.stats.rrd = Some((path.clone(), bytes));
        }
        if let Some(mut m) = self.sinks.mcap.take() {
            match m.finish() {
                Ok(s) => self.stats.mcap = Some(s),
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
        self.stats.wall_time_s = self.started.elapsed().as_secs_f64();
        if let Some(dir) = &self.run_dir {
            let summary = serde_json::json!({
                "study": self.context.study,
                "run_id": self.context.run_id,
                "crate_version": env!("CARGO_PKG_VERSION"),
                "git_revision": self.context.resolved_git_revision(),
                "end": self.end,
                "recording": {
                    "settings": self.settings,
                    "statistics": self.stats,
                },
            });
            if let Err(e) = dir.write_summary(&summary) {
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
        self.settings.level_of(step) == Some(RecordingLevel::Full)
    }

    fn on_start(&mut self, start: &RunStart) -> Result<(), ObserverError> {
        self.started = Instant::now();
        let result = (|| {
            let layout = self.build_layout(start)?;
            self.layout = Some(layout);
            self.write_start(start)?;
            let initial = start.initial;
            self.last_seen = (initial.step, initial.time, 0);
            let level = self
                .settings
                .level_of(initial.step)
                .unwrap_or(self.settings.level);
            self.record_step(&initial, level)
        })();
        result.map_err(Self::observer_error)
    }

    fn on_iteration(&mut self, event: &IterationEvent) -> Result<(), ObserverError> {
        if self.pending.first().is_some_and(|p| p.step != event.step) {
            self.pending.clear();
        }
        let it = PendingIteration {
            step: event.step,
            time: event.time,
            iteration: event.iteration,
            global_iteration: event.global_iteration,
            residual_norm: event.residual_norm,
            relative_residual: event.relative_residual,
            increment_norm: event.increment_norm,
            tangent_rebuilt: event.tangent_rebuilt,
        };
        let record = matches!(
            self.settings.level_of(event.step),
            Some(RecordingLevel::Steps | RecordingLevel::Full)
        );
        self.pending_recorded = record;
        let result = if record {
            self.record_iteration(&it, event.residual)
        } else {
            Ok(())
        };
        self.pending.push(it);
        result.map_err(Self::observer_error)
    }

    fn on_step(&mut self, event: &StepEvent) -> Result<(), ObserverError> {
        self.last_seen = (event.step, event.time, event.iterations);
        match self.settings.level_of(event.step) {
            Some(level) => self.record_step(event, level).map_err(Self::observer_error),
            None => Ok(()),
        }
    }

    fn on_end(&mut self, end: &RunEnd, last: &StepEvent) -> Result<(), ObserverError> {
        let mut first_error: Option<RecordingError> = None;
        if self.layout.is_some() {
            if self.last_recorded_step != Some(last.step) {
                let mut event = *last;
                if self.last_seen.0 == last.step {
                    event.iterations = self.last_seen.2;
                }
                if let Err(e) = self.record_step(&event, self.settings.level) {
                    first_error.get_or_insert(e);
                }
            }
            if let RunEnd::Failed(failure) = end {
                let failed_step_pending =
                    self.pending.first().is_some_and(|p| p.step == failure.step);
                if failed_step_pending && !self.pending_recorded {
                    let pending = std::mem::take(&mut self.pending);
                    for it in &pending {
                        if let Err(e) = self.record_iteration(it, None) {
                            first_error.get_or_insert(e);
                            break;
                        }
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
        if let Err(e) = self.write_end(record) {
            first_error.get_or_insert(e);
        }
        if let Err(e) = self.close() {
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
        let _ = self.write_end(record);
        let _ = self.close();
    }
}
