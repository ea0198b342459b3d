//! Runs the cases of a study (in parallel), with recording, and condenses each into the numbers
//! the study reports: energy per mechanism, equivalent damping of the 2-node mode, peak
//! whipping bending moment.

use super::config::{Case, StudyFile, StudyHeader};
use super::probe::{Histories, StudyProbe};
pub use super::refusal::{all_refused, CaseError};
use crate::damping::ModeRef;
use crate::force::EnergyRole;
use crate::identification::{identify_damping, DecaySettings};
use crate::modal::ModeKind;
use crate::modal_energy::{ModalEnergyLedger, ModalEnergySplit, ModalPower};
use crate::preflight::SizeLimit;
use crate::recording::{
    ModalCoordinate, ModalPowerFeed, ProgressObserver, Recorder, RecordingContext,
    RecordingSettings, RunDirectory,
};
use crate::scenario::{Scenario, SetupError};
use crate::solver::{Observer, ObserverError, Observers, RunReport, RunStart, StepEvent};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

/// How to run a study.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Recording settings; `None` records nothing (summary and plots only).
    pub recording: Option<RecordingSettings>,
    /// Root of the recordings tree (`recordings/`).
    pub root: PathBuf,
    /// Cases run at once. Default: the machine's cores.
    pub jobs: usize,
    /// Show a progress bar (single case at a time, terminal only).
    pub progress: bool,
    /// Write the static plots.
    pub plots: bool,
    /// Run only the cases with these names (empty: all).
    pub only: Vec<String>,
    /// The largest model accepted (by its cost estimate). Default [`SizeLimit::DEFAULT`];
    /// `--allow-large` raises it.
    pub size_limit: SizeLimit,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            recording: Some(RecordingSettings::default()),
            root: PathBuf::from("recordings"),
            jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
            progress: true,
            plots: true,
            only: Vec::new(),
            size_limit: SizeLimit::DEFAULT,
        }
    }
}

/// A damping identification of one mode.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ModeIdentification {
    /// The mode (`vertical_2node`, …).
    pub mode: String,
    /// Its natural frequency from the eigen-solve (wet when in water), Hz.
    pub eigen_frequency_hz: f64,
    /// Equivalent damping ratio from the fitted exponential envelope.
    pub zeta_envelope: Option<f64>,
    /// Equivalent damping ratio from the logarithmic decrement.
    pub zeta_log_decrement: Option<f64>,
    /// Identified damped frequency, Hz.
    pub damped_frequency_hz: Option<f64>,
    /// Fitting window start, s.
    pub window_start_s: Option<f64>,
    /// Fitting window end, s.
    pub window_end_s: Option<f64>,
    /// Peaks used.
    pub peaks_used: Option<usize>,
    /// Why it failed, if it did.
    pub error: Option<String>,
}

/// What one case reports.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CaseSummary {
    /// Case name.
    pub name: String,
    /// What it changes.
    pub description: String,
    /// `completed`, `failed`, `interrupted`, …
    pub status: String,
    /// How the run ended.
    pub message: String,
    /// Steps taken.
    pub steps: usize,
    /// Newton solves.
    pub newton_iterations: u64,
    /// Tangent factorizations.
    pub factorizations: u64,
    /// Wall time of the stepping loop, s.
    pub wall_time_s: f64,
    /// Simulated time, s.
    pub simulated_time_s: f64,
    /// Equivalent ζ of the vertical 2-node mode (envelope fit), if identified.
    pub zeta_2node: Option<f64>,
    /// Identifications: vertical 2-node, vertical 3-node, lateral 2-node.
    pub identification: Vec<ModeIdentification>,
    /// Work done on the structure by the loads, J.
    pub work_input_j: f64,
    /// Mechanical energy at the start, J.
    pub initial_mechanical_j: f64,
    /// Energy dissipated by each mechanism (`model/component`), J.
    pub dissipated_j: BTreeMap<String, f64>,
    /// The same in % of the energy given to the structure (work input + initial energy).
    pub dissipated_percent: BTreeMap<String, f64>,
    /// The part of each mechanism's dissipation taken from the whipping (vertical and lateral
    /// bending) modes of the hull, in % of the energy given: its dissipation times the whipping
    /// share of its work on the hull's DOF (for a hull-only dissipative component exactly its
    /// work in those modes); a device's components share the whipping share of the energy the
    /// whole device draws from the hull.
    pub whipping_dissipated_percent: BTreeMap<String, f64>,
    /// Every component's absorbed work split into the hull's modes (wet when there is water)
    /// and their kinds, and the devices' own DOF (see [`crate::modal_energy`]).
    pub modal_energy: ModalEnergySplit,
    /// Kinetic energy at the end, J.
    pub final_kinetic_j: f64,
    /// Potential energy at the end, J.
    pub final_potential_j: f64,
    /// Ledger balance error over the energy given, dimensionless.
    pub balance_error_relative: f64,
    /// Peak |vertical bending moment| amidships, N·m.
    pub peak_bending_moment_nm: f64,
    /// Peak |lateral bending moment| amidships, N·m.
    pub peak_lateral_bending_moment_nm: f64,
    /// Largest |vertical bending moment| anywhere, N·m, and its station x, m.
    pub peak_envelope_moment_nm: (f64, f64),
    /// Peak |vertical velocity| at the velocity stations: (x m, m/s).
    pub peak_vertical_velocity_m_per_s: Vec<(f64, f64)>,
    /// Warnings and model notes.
    pub notes: Vec<String>,
    /// The set-up's warnings alone (Δt adjusted to the duration, a bubble minimum too sharp for
    /// Δt, loads that stop early, nothing that loads the hull): also in `notes`, and said on the
    /// terminal.
    pub warnings: Vec<String>,
    /// Where the recordings are.
    pub recording_dir: Option<String>,
    /// Why the case did not complete (`None` when it did).
    pub failure: Option<super::failure::CaseFailure>,
}

/// One finished case.
pub struct CaseOutcome {
    /// Its summary.
    pub summary: CaseSummary,
    /// Its histories.
    pub histories: Histories,
    /// The solver's report.
    pub report: RunReport,
}

/// Modes to identify: vertical 2-node, vertical 3-node, lateral 2-node.
const IDENTIFIED: [ModeRef; 3] = [
    ModeRef {
        kind: ModeKind::Vertical,
        order: 0,
    },
    ModeRef {
        kind: ModeKind::Vertical,
        order: 1,
    },
    ModeRef {
        kind: ModeKind::Lateral,
        order: 0,
    },
];

fn identification_start(header: &StudyHeader, scenario: &Scenario) -> f64 {
    if let Some(t) = header.identification_start_s {
        return t;
    }
    let mut start: f64 = 0.0;
    if let Some(flow) = &scenario.bubble {
        // the loads stop where the history ends (after its last pulse), else after the last
        // minimum
        let end = flow.history().end_time_s();
        if end < scenario.config.solver.duration_s {
            start = start.max(end);
        } else if let Some(last) = flow.history().minima().last() {
            start = start.max(last.time_s);
        }
    }
    for p in &scenario.config.impulse {
        start = start.max(p.start_s + p.duration_s);
    }
    start
}

/// The per-mode ledger as an observer that also hands each step's modal power to the
/// recording (`/modal_power`, [`ModalPowerFeed`]).
struct PublishingLedger<'a> {
    ledger: &'a mut ModalEnergyLedger,
    power: Arc<Mutex<ModalPower>>,
}

impl Observer for PublishingLedger<'_> {
    fn on_start(&mut self, start: &RunStart) -> Result<(), ObserverError> {
        self.ledger.on_start(start)?;
        *self.power.lock().unwrap_or_else(|p| p.into_inner()) = ModalPower::default();
        Ok(())
    }

    fn on_step(&mut self, event: &StepEvent) -> Result<(), ObserverError> {
        self.ledger.on_step(event)?;
        self.power
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone_from(self.ledger.power());
        Ok(())
    }
}

/// Runs one case.
pub fn run_case(
    study: &str,
    run_id: &str,
    header: &StudyHeader,
    case: &Case,
    options: &RunOptions,
    stop: Arc<AtomicBool>,
) -> Result<CaseOutcome, anyhow::Error> {
    let config = case.config.clone();
    // the hull axis sits at its depth in the world frame of the bubble (z = 0 at the surface)
    let axis_depth_m = config
        .environment
        .as_ref()
        .map_or(0.0, |e| e.hull_axis_depth_m);
    let resolved = config.to_toml();
    let steps = config.solver.steps();
    let scenario = Scenario::build_with(config, options.size_limit)
        .map_err(|e: SetupError| case.locate_setup_error(e))
        .map_err(|e: SetupError| anyhow::Error::new(e).context(format!("case `{}`", case.name)))?;
    let hull = scenario.hull.clone();
    let mut scene = crate::recording::Scene::of_config(
        &scenario.config,
        hull.node_diameters().iter().map(|d| 0.5 * d).collect(),
    );
    if options.recording.is_some() {
        // the two-model comparison is drawn only in a recording: not integrated for nothing
        scene = scene.with_bubble_models(&scenario.config);
    }
    let total = scenario.system.dimension();
    let (modes, mass) = match (&scenario.wet_modes, &scenario.wet_mass) {
        (Some(m), Some(w)) => (m.clone(), w.clone()),
        _ => (scenario.dry_modes.clone(), hull.mass().to_dense()),
    };
    let basis = if scenario.wet_modes.is_some() {
        "wet"
    } else {
        "dry"
    };
    let mut modal_ledger = ModalEnergyLedger::new(basis, &modes, &mass);
    let projections: Vec<ModalCoordinate> = IDENTIFIED
        .iter()
        .filter_map(|r| {
            r.find(&modes)
                .map(|m| ModalCoordinate::from_mode(&r.to_string(), m, &mass, total))
        })
        .collect();
    let stations = header.velocity_stations_m.clone().unwrap_or_else(|| {
        vec![
            hull.node_x()[0],
            hull.node_x()[hull.node_count() / 2],
            hull.length() + hull.node_x()[0],
        ]
    });
    let velocity_nodes: Vec<usize> = stations.iter().map(|&x| hull.nearest_node(x)).collect();
    let id_start = identification_start(header, &scenario);
    let warnings = scenario.warnings.clone();
    let mut notes = warnings.clone();
    notes.extend(scenario.system.notes());
    let dof_names = scenario.system.dof_names().to_vec();
    let (mut analysis, hull, _dry, _config) = scenario
        .into_analysis()
        .map_err(|e| anyhow::Error::new(e).context(format!("case `{}`", case.name)))?;
    analysis.set_stop_flag(stop);

    let probe = StudyProbe::new(
        &hull,
        projections.iter().map(|p| p.name.clone()).collect(),
        velocity_nodes.clone(),
    );
    let histories = probe.histories();
    let section_hull = hull.clone();
    let context = RecordingContext::new(format!("{study}-{}", case.name), run_id.to_string())
        .with_config(resolved.clone())
        .with_hull(
            hull.node_x()
                .iter()
                .map(|&x| [x, 0.0, -axis_depth_m])
                .collect(),
        )
        .with_scene(scene)
        .with_section_loads(Box::new(move |x: &[f64]| section_hull.section_loads(x)));
    let context = projections
        .iter()
        .fold(context, |c, p| c.with_modal_coordinate(p.clone()));
    let modal_power = ModalPowerFeed::new(
        modal_ledger.modes(),
        &projections
            .iter()
            .map(|p| p.name.clone())
            .collect::<Vec<_>>(),
    );
    let context = context.with_modal_power(modal_power.clone());
    let mut recording_dir = None;
    let mut case_dir: Option<RunDirectory> = None;
    let recorder = match &options.recording {
        Some(settings) => {
            let dir = RunDirectory::create(&options.root.join(study), run_id, &case.name)?;
            recording_dir = Some(dir.path.display().to_string());
            let recorder = Recorder::in_directory(settings.clone(), context, &dir)?;
            case_dir = Some(dir);
            recorder
        }
        None => Recorder::to_files(RecordingSettings::default(), context, None, None)?,
    };
    let mut recorder = recorder.without_summary().with_sink(Box::new(probe));
    let mut progress = if options.progress {
        ProgressObserver::new()
    } else {
        ProgressObserver::hidden()
    };
    let report = {
        // the per-mode ledger books each step before the recorder samples its power
        let mut publishing = PublishingLedger {
            ledger: &mut modal_ledger,
            power: modal_power.power.clone(),
        };
        let mut observers = Observers::new()
            .with(&mut publishing)
            .with(&mut recorder as &mut dyn Observer)
            .with(&mut progress);
        analysis.run(steps, &mut observers)
    };
    let recording_summary = recorder.summary_json();
    drop(recorder);

    let histories = std::mem::take(&mut *histories.lock().unwrap_or_else(|p| p.into_inner()));
    let identification: Vec<ModeIdentification> = projections
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let settings = DecaySettings::starting_at(id_start);
            let result = identify_damping(&histories.time_s, &histories.modal[k], &settings)
                .map_err(|e| e.to_string())
                .and_then(|est| {
                    // a coordinate that rings at another frequency is not this mode's decay
                    // (an unexcited mode shows only leakage and round-off)
                    let f = est.damped_frequency_hz;
                    if (f - p.frequency_hz).abs() > 0.25 * p.frequency_hz {
                        Err(format!(
                            "not excited: the coordinate oscillates at {f:.3} Hz, not at the mode's {:.3} Hz",
                            p.frequency_hz
                        ))
                    } else {
                        Ok(est)
                    }
                });
            match result {
                Ok(est) => ModeIdentification {
                    mode: p.name.clone(),
                    eigen_frequency_hz: p.frequency_hz,
                    zeta_envelope: Some(est.envelope.damping_ratio),
                    zeta_log_decrement: Some(est.log_decrement.damping_ratio),
                    damped_frequency_hz: Some(est.damped_frequency_hz),
                    window_start_s: Some(est.window.start_time_s),
                    window_end_s: Some(est.window.end_time_s),
                    peaks_used: Some(est.peaks.len()),
                    error: None,
                },
                Err(e) => ModeIdentification {
                    mode: p.name.clone(),
                    eigen_frequency_hz: p.frequency_hz,
                    zeta_envelope: None,
                    zeta_log_decrement: None,
                    damped_frequency_hz: None,
                    window_start_s: None,
                    window_end_s: None,
                    peaks_used: None,
                    error: Some(e),
                },
            }
        })
        .collect();
    let mut message = report.message.clone();
    // how far the run got, and that what was written is kept
    let mut how_far = None;
    if report.status != "completed" && report.status != "interrupted" {
        let mut text = format!(
            "the run stopped after step {} of {steps} (t = {:.6} s of {:.6} s)",
            report.steps, report.final_time_s, case.config.solver.duration_s
        );
        if let Some(dir) = &recording_dir {
            text.push_str(&format!(
                "; the recording up to there is kept: `whipsim recover {dir}` repairs it if it \
                 was not closed"
            ));
        }
        message.push_str(&format!(" — {text}"));
        how_far = Some(text);
    }
    let e = &report.energy;
    let given = e.work_input_j + e.initial_mechanical_j;
    let mut dissipated_j = BTreeMap::new();
    for c in &e.components {
        let keep = match c.role {
            Some(EnergyRole::Dissipative) => true,
            Some(EnergyRole::Potential) => !c.name.starts_with("hull/"),
            _ => false,
        };
        if keep {
            dissipated_j.insert(c.name.clone(), c.dissipated_j);
        }
    }
    let percent = |v: f64| if given > 0.0 { 100.0 * v / given } else { 0.0 };
    let dissipated_percent = dissipated_j
        .iter()
        .map(|(k, v)| (k.clone(), percent(*v)))
        .collect();
    let modal_energy = modal_ledger.split();
    let whipping_dissipated_percent =
        super::whipping::whipping_dissipation(&modal_energy, &dissipated_j)
            .into_iter()
            .map(|(k, v)| (k, percent(v)))
            .collect();
    let (env_max, env_x) = histories
        .vertical_moment_envelope_nm
        .iter()
        .zip(&histories.station_x_m)
        .fold(
            (0.0f64, 0.0f64),
            |(m, mx), (&v, &x)| if v > m { (v, x) } else { (m, mx) },
        );
    let mut summary = CaseSummary {
        name: case.name.clone(),
        description: case.description.clone(),
        status: report.status.clone(),
        message,
        steps: report.steps,
        newton_iterations: report.counters.iterations,
        factorizations: report.counters.factorizations,
        wall_time_s: report.wall_time_s,
        simulated_time_s: report.final_time_s,
        zeta_2node: identification.first().and_then(|i| i.zeta_envelope),
        identification,
        work_input_j: e.work_input_j,
        initial_mechanical_j: e.initial_mechanical_j,
        dissipated_j,
        dissipated_percent,
        whipping_dissipated_percent,
        modal_energy,
        final_kinetic_j: e.kinetic_j,
        final_potential_j: e.potential_j,
        balance_error_relative: e.balance_error_relative,
        peak_bending_moment_nm: histories.peak_midship_vertical_moment_nm,
        peak_lateral_bending_moment_nm: histories.peak_midship_lateral_moment_nm,
        peak_envelope_moment_nm: (env_max, env_x),
        peak_vertical_velocity_m_per_s: histories
            .velocity_nodes
            .iter()
            .zip(&histories.peak_vertical_velocity_m_per_s)
            .map(|(&n, &v)| (hull.node_x()[n], v))
            .collect(),
        notes,
        warnings,
        recording_dir,
        failure: super::failure::CaseFailure::of_run(&report, &case.config),
    };
    if let (Some(cf), Some(text), None) = (summary.failure.as_mut(), how_far, &report.failure) {
        // no failing step (a recording failed): the terminal line says how far the run got
        if cf.hint.is_none() {
            cf.hint = Some(text);
        }
    }
    if let (Some(dir), Some(f), Some(cf)) = (&case_dir, &report.failure, summary.failure.as_mut()) {
        match super::failure::write_flight_record(&dir.path, f, &dof_names) {
            Ok(path) => cf.flight_recorder = Some(path.display().to_string()),
            Err(e) => summary
                .notes
                .push(format!("flight recorder not written: {e}")),
        }
    }
    // a case is never `completed` with a non-finite number in its summary
    if summary.status == "completed" {
        if let Some(bad) = crate::finite::first_non_finite(&summary) {
            summary.status = "failed".into();
            summary.message = format!("failed: a non-finite value in the case summary: {bad}");
        }
    }
    if let Some(dir) = &case_dir {
        // one summary.json: the recording's part, the case and the solver's report
        let mut value = recording_summary;
        value["case"] = serde_json::to_value(&summary)?;
        value["report"] = serde_json::to_value(&report)?;
        // the case ran: a summary that cannot be written (full disk) is reported with the case,
        // not as a case that failed to start
        if let Err(e) = dir.write_summary(&value) {
            let note = format!("the case summary could not be written: {e}");
            summary.message.push_str(&format!(" ({note})"));
            summary.notes.push(note);
            if summary.status == "completed" {
                summary.status = "summary_not_written".into();
            }
        }
    }
    Ok(CaseOutcome {
        summary,
        histories,
        report,
    })
}

/// Runs every case of `file`, `options.jobs` at a time. Returns the outcomes in case order
/// (failed setups as errors).
pub fn run_study(
    file: &StudyFile,
    options: &RunOptions,
    stop: Arc<AtomicBool>,
) -> Result<(String, Vec<Result<CaseOutcome, CaseError>>), anyhow::Error> {
    let all = file.cases()?;
    // a `--case` name the study does not have is refused (not silently skipped)
    if let Some(unknown) = options
        .only
        .iter()
        .find(|name| !all.iter().any(|c| &c.name == *name))
    {
        return Err(crate::error::InvalidField::new(
            "--case",
            unknown,
            format!(
                "study `{}` has no such case (it has: {})",
                file.study.name,
                all.iter()
                    .map(|c| c.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )
        .into());
    }
    let cases: Vec<Case> = all
        .into_iter()
        .filter(|c| options.only.is_empty() || options.only.contains(&c.name))
        .collect();
    if cases.is_empty() {
        anyhow::bail!("the study `{}` has no case", file.study.name);
    }
    // bad input in any case is refused before the run folder exists (nothing is left behind)
    super::refusal::check_cases(&cases, options)?;
    let study = file.study.name.clone();
    // the folders this run creates, removed again if every case is refused at set-up
    let created: Vec<PathBuf> = [options.root.clone(), options.root.join(&study)]
        .into_iter()
        .filter(|p| !p.exists())
        .collect();
    // names were checked when the file was read and the cases resolved (above); this creates
    // the run folder exclusively, so concurrent runs never share one — unrecorded runs too
    // (`--record none`: their summary and figures; two copies once shared `unrecorded/`)
    let run_id = RunDirectory::next_run_id(&options.root, &study).map_err(|e| {
        anyhow::Error::new(e).context(format!(
            "cannot create the run folder under {}",
            options.root.display()
        ))
    })?;
    let jobs = options.jobs.clamp(1, cases.len());
    let mut case_options = options.clone();
    case_options.progress = options.progress && jobs == 1;
    let next = Mutex::new(0usize);
    let results: Vec<Mutex<Option<Result<CaseOutcome, CaseError>>>> =
        cases.iter().map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| loop {
                let i = {
                    let mut n = next.lock().unwrap_or_else(|p| p.into_inner());
                    let i = *n;
                    *n += 1;
                    i
                };
                if i >= cases.len() {
                    break;
                }
                let outcome = run_case(
                    &study,
                    &run_id,
                    &file.study,
                    &cases[i],
                    &case_options,
                    stop.clone(),
                )
                .map_err(|e| CaseError::of(&e));
                if jobs > 1 {
                    match &outcome {
                        // a case that did not complete is told once, at the end, in one line
                        Ok(o) if o.summary.failure.is_some() => {}
                        Ok(o) => eprintln!(
                            "  case {:<24} {} ({} steps, {:.1} s)",
                            o.summary.name,
                            o.summary.status,
                            o.summary.steps,
                            o.summary.wall_time_s
                        ),
                        Err(_) => {}
                    }
                }
                *results[i].lock().unwrap_or_else(|p| p.into_inner()) = Some(outcome);
            });
        }
    });
    let outcomes = results
        .into_iter()
        .map(|m| {
            m.into_inner()
                .unwrap_or_else(|p| p.into_inner())
                .unwrap_or_else(|| {
                    Err(CaseError {
                        message: "not run".into(),
                        bad_input: false,
                    })
                })
        })
        .collect::<Vec<_>>();
    if all_refused(&outcomes) {
        // bad input that only the full set-up finds (a mode named by a device or a damping
        // anchor, an internal device's field): nothing ran, so nothing is left behind — the
        // run folder holds nothing yet (a case folder is created once its set-up passed)
        let _ = std::fs::remove_dir(options.root.join(&study).join(&run_id));
        for dir in created.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
    Ok((run_id, outcomes))
}

/// The folder a study run writes its own summary and plots to: its run folder, recorded or not.
pub fn study_dir(options: &RunOptions, study: &str, run_id: &str) -> PathBuf {
    options.root.join(study).join(run_id)
}

/// Writes `value` as pretty JSON to `path`, atomically (a temporary file renamed over it: never
/// an empty or half-written file); the error names the file and the OS error.
pub fn write_json(
    path: &Path,
    value: &serde_json::Value,
) -> Result<(), crate::recording::RecordingError> {
    crate::recording::write_json_atomically(path, value)
}
