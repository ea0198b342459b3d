//! From a run config to a ready-to-run analysis: the hull, its dry modes, the coupled system
//! with every configured force model, and the initial state.

use crate::config::RunConfig;
use crate::dof::hull_dof;
use crate::error::{ConfigError, InvalidField};
use crate::flow::{IncidentFlow, StillWater};
use crate::force::point::PrescribedLoad;
use crate::hull::{Hull, HullStructure};
use crate::modal::{ModalAnalysis, ModeKind};
use crate::preflight::{check_newmark, CostEstimate, SizeLimit};
use crate::solver::{Analysis, StepFailure};
use crate::system::{System, SystemBuilder};
use std::sync::Arc;

/// An error while setting a run up.
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// The config is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The eigen-solve failed.
    #[error("modal analysis: {0}")]
    Modal(#[from] crate::modal::ModalError),
    /// A model refused to be set up.
    #[error("model: {0}")]
    Model(#[from] crate::force::ModelError),
    /// The initial state cannot be solved (singular mass matrix, …).
    #[error("initial state: {0}")]
    Initial(#[from] StepFailure),
    /// The bubble failed to set up or integrate (its refused fields are [`SetupError::Config`]).
    #[error("bubble: {0}")]
    Bubble(crate::bubble::BubbleError),
}

impl From<InvalidField> for SetupError {
    fn from(e: InvalidField) -> Self {
        SetupError::Config(e.into())
    }
}

/// A bubble error with its refused field placed in the run config: the bubble's own fields
/// under `bubble.`, the hull envelope it was checked against at the fields it comes from
/// (`environment.hull_axis_depth_m`, the hull geometry), the structural step at `solver.dt_s`.
fn bubble_error(e: crate::bubble::BubbleError) -> SetupError {
    match e {
        crate::bubble::BubbleError::Config(f) => {
            let path = match f.path.as_str() {
                "hull.axis_depth_m" => "environment.hull_axis_depth_m".to_string(),
                "time_step_s" => "solver.dt_s".to_string(),
                p if p.starts_with("hull.") => "hull".to_string(),
                p => crate::error::join_path("bubble", p),
            };
            f.at(path).into()
        }
        other => SetupError::Bubble(other),
    }
}

/// Everything a run needs, built from its config.
pub struct Scenario {
    /// The resolved config.
    pub config: RunConfig,
    /// The hull.
    pub hull: Arc<Hull>,
    /// Its dry modes.
    pub dry_modes: ModalAnalysis,
    /// Its wet modes (with the hydrodynamic added mass), when `[hydro]` is configured.
    pub wet_modes: Option<ModalAnalysis>,
    /// The wet mass matrix M + M_added over the hull DOF, kg, when `[hydro]` is configured.
    pub wet_mass: Option<nalgebra::DMatrix<f64>>,
    /// The bubble's history, when `[bubble]` is configured.
    pub bubble: Option<Arc<crate::bubble::BubbleFlow>>,
    /// Warnings found while setting up (Δt against the bubble minima, …).
    pub warnings: Vec<String>,
    /// The system.
    pub system: System,
    /// Initial displacements, m / rad.
    pub x0: Vec<f64>,
    /// Initial velocities, m/s, rad/s.
    pub v0: Vec<f64>,
}

impl Scenario {
    /// Checks, without building the model, what a run refuses before its first heavy step:
    /// the config's ranges, the cost estimate against `limit`, and the hull's sections (a
    /// hull is cheap to build; its modes, the water and the bubble are not). A study calls it
    /// for every case before it creates the run folder, so bad input leaves nothing behind.
    pub fn precheck(config: &RunConfig, limit: SizeLimit) -> Result<(), SetupError> {
        config.validate()?;
        limit.check(&CostEstimate::of(config)?)?;
        let hull = config.hull.build()?;
        Self::check_against_hull(config, &hull)
    }

    /// The checks that need the built hull but not its modes, the water's added mass or the
    /// bubble's history: each damping entry (joints on the hull's elements), the impulses'
    /// nodes, the `[hydro]` fields, and the `[bubble]` fields with the charge placed against
    /// the hull and the free surface. What only the full set-up can tell (a mode a device or a
    /// damping anchor names, the internal devices, the bubble's integration) is checked by
    /// [`Scenario::build_with`].
    pub fn check_against_hull(config: &RunConfig, hull: &Hull) -> Result<(), SetupError> {
        for (i, d) in config.damping.iter().enumerate() {
            d.validate(&format!("damping[{i}]"), hull)?;
        }
        check_impulse_nodes(config, hull)?;
        if let Some(hydro) = &config.hydro {
            hydro.validate().map_err(|e| e.within("hydro"))?;
        }
        if let (Some(b), Some(env)) = (&config.bubble, &config.environment) {
            b.validate(Some(&hull_envelope(hull, env.hull_axis_depth_m)))
                .map_err(|e| bubble_error(e.into()))?;
        }
        Ok(())
    }

    /// Builds the scenario within the default size limit ([`SizeLimit::DEFAULT`]).
    pub fn build(config: RunConfig) -> Result<Self, SetupError> {
        Self::build_with(config, SizeLimit::DEFAULT)
    }

    /// Builds the scenario; a model whose estimated cost ([`CostEstimate`]) exceeds `limit`
    /// is refused before anything is allocated. The time step is shortened when it does not
    /// divide the duration ([`crate::config::SolverConfig::time_grid`], with a warning), and
    /// the Newmark parameters are checked against the hull's highest frequency.
    pub fn build_with(mut config: RunConfig, limit: SizeLimit) -> Result<Self, SetupError> {
        config.validate()?;
        let estimate = CostEstimate::of(&config)?;
        limit.check(&estimate)?;
        let mut warnings = Vec::new();
        if config.bubble.is_none() && config.impulse.is_empty() && config.initial.is_none() {
            warnings.push(
                "nothing loads or displaces the hull (no [bubble], no [[impulse]], no [initial]): \
                 every response of this run stays at zero"
                    .to_string(),
            );
        }
        let grid = config.solver.time_grid();
        if grid.adjusted {
            warnings.push(format!(
                "solver.dt_s = {} s does not divide solver.duration_s = {} s: the run takes {} \
                 steps of {} s so that the last one lands on {} s",
                config.solver.dt_s,
                config.solver.duration_s,
                grid.steps,
                grid.dt_s,
                config.solver.duration_s
            ));
            config.solver.dt_s = grid.dt_s;
        }
        let hull = Arc::new(config.hull.build()?);
        let dry_modes = dry_modes(&hull)?;
        let omega_max = dry_modes.modes.iter().fold(0.0f64, |m, mode| {
            m.max(2.0 * std::f64::consts::PI * mode.frequency_hz)
        });
        let solver = &config.solver;
        if let Some(note) = check_newmark(solver.gamma, solver.beta, solver.dt_s, omega_max)? {
            warnings.push(format!("{note} (ω_max of the dry hull modes)"));
        }
        let mut builder = SystemBuilder::new(hull.dof_names());
        builder.push(Box::new(HullStructure::new(hull.clone())));
        // the water's models are built first (damping may be anchored at a wet mode) and pushed
        // after the damping, in the system order hull, damping, hydro, bubble probe
        let mut water_models: Vec<Box<dyn crate::force::ForceModel>> = Vec::new();
        let mut wet_modes = None;
        let mut bubble_flow = None;
        let mut wet_mass_matrix = None;
        if let (Some(hydro), Some(env)) = (&config.hydro, &config.environment) {
            let sections = crate::hydro::HullSections {
                node_x_m: hull.node_x(),
                diameter_m: hull.node_diameters(),
                axis_depth_m: env.hull_axis_depth_m,
            };
            let flow: Arc<dyn IncidentFlow> = match &config.bubble {
                Some(b) => {
                    let envelope = hull_envelope(&hull, env.hull_axis_depth_m);
                    let prepared = crate::bubble::PreparedBubble::new(b, Some(&envelope))
                        .map_err(bubble_error)?;
                    let flow = Arc::new(
                        prepared
                            .flow_for_pulses(config.solver.duration_s, b.load_pulses, b.flow)
                            .map_err(bubble_error)?,
                    );
                    match crate::bubble::check_time_step(flow.history(), config.solver.dt_s) {
                        Ok(Some(finding)) => warnings.push(finding.to_string()),
                        Ok(None) => {}
                        Err(e) => return Err(bubble_error(e.into())),
                    }
                    let termination = flow.history().termination();
                    if termination.stops_loads_early() {
                        warnings.push(termination.message());
                    }
                    bubble_flow = Some(flow.clone());
                    flow
                }
                None => Arc::new(StillWater),
            };
            let model = crate::hydro::HydroModel::new(hydro, &sections, flow.clone())
                .map_err(|e| e.within("hydro"))?;
            let added = model
                .added_mass_matrix(hull.dof_count())
                .map_err(|e| e.within("hydro"))?;
            let wet_mass = hull.mass().to_dense() + added;
            wet_modes = Some(ModalAnalysis::solve(
                &hull.stiffness().to_dense(),
                &wet_mass,
            )?);
            wet_mass_matrix = Some(wet_mass);
            water_models.push(Box::new(model));
            if let Some(b) = &bubble_flow {
                builder.set_bubble(b.clone());
            }
        }
        for (i, d) in config.damping.iter().enumerate() {
            builder.push(d.build(
                &format!("damping[{i}]"),
                &hull,
                &dry_modes,
                wet_modes.as_ref(),
            )?);
        }
        for model in water_models {
            builder.push(model);
        }
        if let Some(internal) = &config.internal {
            let radii: Vec<f64> = hull.node_diameters().iter().map(|d| d / 2.0).collect();
            let reference = wet_modes.as_ref().unwrap_or(&dry_modes);
            let whipping = reference.flexible().next().map(|m| m.frequency_hz);
            // devices are tuned to the modes the hull actually has: wet ones in water
            let samples: Vec<crate::internal::HullModeSample> = reference
                .modes
                .iter()
                .map(|m| crate::internal::HullModeSample {
                    frequency_hz: m.frequency_hz,
                    shape: m.shape.clone(),
                })
                .collect();
            let node_x = hull.node_x();
            let context = crate::internal::HullContext {
                node_count: hull.node_count(),
                section_radius_m: &radii,
                node_x_m: &node_x,
                whipping_frequency_hz: whipping,
                modes: &samples,
            };
            let devices = internal.build(&context).map_err(|e| e.within("internal"))?;
            // a device stiffer than the hull's highest mode raises the model's ω_max: the
            // Newmark check above saw the hull only (a 10 kHz mount under a conditionally
            // stable scheme blew up at its first steps instead of being refused)
            if let Some(stiffest) = devices.iter().max_by(|a, b| {
                a.highest_angular_frequency_rad_s()
                    .total_cmp(&b.highest_angular_frequency_rad_s())
            }) {
                let omega = stiffest.highest_angular_frequency_rad_s();
                if omega > omega_max {
                    let within = |mut f: InvalidField| {
                        f.reason = format!(
                            "{} (ω_max of device `{}` on a fixed base)",
                            f.reason,
                            crate::force::ForceModel::name(stiffest)
                        );
                        f
                    };
                    if let Some(note) = check_newmark(solver.gamma, solver.beta, solver.dt_s, omega)
                        .map_err(within)?
                    {
                        warnings.push(format!(
                            "{note} (ω_max of device `{}` on a fixed base)",
                            crate::force::ForceModel::name(stiffest)
                        ));
                    }
                }
            }
            for device in devices {
                builder.push(Box::new(device));
            }
        }
        check_impulse_nodes(&config, &hull)?;
        for (i, p) in config.impulse.iter().enumerate() {
            let dof = hull_dof(p.node, p.dof);
            let (start, duration, peak) = (p.start_s, p.duration_s, p.peak_force_n);
            builder.push(Box::new(PrescribedLoad::new(
                format!("impulse{i}"),
                dof,
                move |t| {
                    let s = t - start;
                    if (0.0..=duration).contains(&s) {
                        peak * (std::f64::consts::PI * s / duration).sin()
                    } else {
                        0.0
                    }
                },
            )));
        }
        if let Some((first, second)) = builder.repeated_name() {
            let paths = model_paths(&config);
            let path = |k: usize| {
                paths
                    .get(k)
                    .cloned()
                    .unwrap_or_else(|| format!("model {k}"))
            };
            return Err(SetupError::Config(ConfigError::invalid(
                path(second),
                format!("`{}`", builder.model_name(second)),
                format!(
                    "{} has this model name already: model names must be unique (a device may \
                     not be named after the hull, `hydro.name` or a damping model, and each \
                     damping kind is given once)",
                    path(first)
                ),
            )));
        }
        let system = builder.build()?;
        let n = system.dimension();
        let mut x0 = vec![0.0; n];
        let mut v0 = vec![0.0; n];
        if let Some(init) = &config.initial {
            let mode = init.mode.find(&dry_modes).ok_or_else(|| {
                ConfigError::invalid(
                    "initial.mode",
                    init.mode,
                    "the dry eigen-solve has no such mode",
                )
            })?;
            let peak = peak_translation(&mode.shape, mode.kind);
            for (i, &phi) in mode.shape.iter().enumerate() {
                x0[i] = init.displacement_m * phi / peak;
                v0[i] = init.velocity_m_per_s * phi / peak;
            }
        }
        Ok(Self {
            config,
            hull,
            dry_modes,
            wet_modes,
            wet_mass: wet_mass_matrix,
            bubble: bubble_flow,
            warnings,
            system,
            x0,
            v0,
        })
    }

    /// Sets up the analysis (solves the initial acceleration).
    pub fn into_analysis(
        self,
    ) -> Result<(Analysis, Arc<Hull>, ModalAnalysis, RunConfig), SetupError> {
        let solver = &self.config.solver;
        let analysis = Analysis::new(
            self.system,
            solver.newmark(),
            solver.newton,
            solver.dt_s,
            self.x0,
            self.v0,
        )?;
        Ok((analysis, self.hull, self.dry_modes, self.config))
    }
}

/// Where in the run config each model of the system comes from, in the order
/// [`Scenario::build_with`] pushes them: the hull, each damping entry, the hydrodynamic model,
/// the internal devices (sprung masses, modal structures, absorbers, tanks), the impulses.
fn model_paths(config: &RunConfig) -> Vec<String> {
    let mut paths = vec!["the hull".to_string()];
    paths.extend((0..config.damping.len()).map(|i| format!("damping[{i}]")));
    if config.hydro.is_some() && config.environment.is_some() {
        paths.push("hydro.name".to_string());
    }
    if let Some(internal) = &config.internal {
        for (kind, count) in [
            ("sprung_masses", internal.sprung_masses.len()),
            ("modal_structures", internal.modal_structures.len()),
            ("absorbers", internal.absorbers.len()),
            ("tanks", internal.tanks.len()),
        ] {
            paths.extend((0..count).map(|i| format!("internal.{kind}[{i}].name")));
        }
    }
    paths.extend((0..config.impulse.len()).map(|i| format!("impulse[{i}]")));
    paths
}

/// The hull as the bubble sees it: its axis depth, largest radius and length along x.
pub(crate) fn hull_envelope(hull: &Hull, axis_depth_m: f64) -> crate::bubble::HullEnvelope {
    let xs = hull.node_x();
    crate::bubble::HullEnvelope {
        axis_depth_m,
        radius_m: hull
            .node_diameters()
            .iter()
            .fold(0.0f64, |m, d| m.max(d / 2.0)),
        x_min_m: xs[0],
        x_max_m: xs[xs.len() - 1],
    }
}

/// Every impulse acts on a node of the hull.
fn check_impulse_nodes(config: &RunConfig, hull: &Hull) -> Result<(), ConfigError> {
    for (i, p) in config.impulse.iter().enumerate() {
        if p.node >= hull.node_count() {
            return Err(ConfigError::invalid(
                format!("impulse[{i}].node"),
                p.node,
                format!("the hull has nodes 0..{}", hull.node_count() - 1),
            ));
        }
    }
    Ok(())
}

/// The dry modes of a hull.
pub fn dry_modes(hull: &Hull) -> Result<ModalAnalysis, crate::modal::ModalError> {
    ModalAnalysis::solve(&hull.stiffness().to_dense(), &hull.mass().to_dense())
}

/// Largest translation of a mode shape in the DOF that characterise its kind (w for vertical,
/// v for lateral, u for axial; θx for torsion), used to scale initial deflections.
pub fn peak_translation(shape: &[f64], kind: ModeKind) -> f64 {
    let offset = match kind {
        ModeKind::Vertical => 2,
        ModeKind::Lateral => 1,
        ModeKind::Axial | ModeKind::Rigid => 0,
        ModeKind::Torsion => 3,
    };
    let peak = shape
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 6 == offset)
        .fold(0.0f64, |m, (_, v)| m.max(v.abs()));
    if peak > 0.0 {
        peak
    } else {
        1.0
    }
}
