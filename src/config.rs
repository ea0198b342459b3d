//! The run config: one TOML file describing the hull, its damping, the loads and the solver.
//! Unknown fields are rejected; every value is checked before anything runs, and a bad one is
//! reported with its field, its value and the reason.
//!
//! ```toml
//! name = "dry_whipping"
//! [hull]
//! preset = "default_submarine"
//! [solver]
//! dt_s = 5e-4
//! duration_s = 2.0
//! [[damping]]
//! kind = "modal"
//! zeta = 0.02
//! [initial]
//! mode = "vertical_2node"
//! displacement_m = 0.01
//! ```

use crate::damping::{DampingConfig, ModeRef};
use crate::dof::NodeDof;
use crate::error::{require_non_negative, require_positive, ConfigError, InvalidField};
use crate::hull::HullConfig;
use crate::solver::{NewmarkParameters, NewtonSettings};

/// `[solver]`: time stepping and Newton settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolverConfig {
    /// Time step Δt, s. Default 5e-4.
    #[serde(default = "default_dt")]
    pub dt_s: f64,
    /// Simulated duration, s. Default 2.
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Newmark γ. Default ½.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// Newmark β. Default ¼.
    #[serde(default = "default_beta")]
    pub beta: f64,
    /// Newton–Raphson settings (`[solver.newton]`).
    #[serde(default)]
    pub newton: NewtonSettings,
}

fn default_dt() -> f64 {
    5e-4
}
fn default_duration() -> f64 {
    2.0
}
fn default_gamma() -> f64 {
    0.5
}
fn default_beta() -> f64 {
    0.25
}

impl Default for SolverConfig {
    fn default() -> Self {
        Self {
            dt_s: default_dt(),
            duration_s: default_duration(),
            gamma: default_gamma(),
            beta: default_beta(),
            newton: NewtonSettings::default(),
        }
    }
}

impl SolverConfig {
    /// Newmark parameters.
    pub fn newmark(&self) -> NewmarkParameters {
        NewmarkParameters {
            gamma: self.gamma,
            beta: self.beta,
        }
    }

    /// Number of steps: ⌈duration/Δt⌉.
    pub fn steps(&self) -> usize {
        (self.duration_s / self.dt_s - 1e-9).ceil().max(0.0) as usize
    }

    /// Checks the values.
    pub fn validate(&self) -> Result<(), InvalidField> {
        require_positive("solver.dt_s", self.dt_s)?;
        require_positive("solver.duration_s", self.duration_s)?;
        require_positive("solver.gamma", self.gamma)?;
        require_positive("solver.beta", self.beta)?;
        if self.gamma < 0.5 {
            return Err(InvalidField::new(
                "solver.gamma",
                self.gamma,
                "γ < ½ adds negative numerical damping (energy grows); use γ ≥ ½",
            ));
        }
        if self.steps() > 50_000_000 {
            return Err(InvalidField::new(
                "solver.duration_s",
                self.duration_s,
                format!(
                    "{} steps of Δt = {} s is more than 5e7",
                    self.steps(),
                    self.dt_s
                ),
            ));
        }
        let n = &self.newton;
        require_non_negative("solver.newton.residual_tolerance", n.residual_tolerance)?;
        require_non_negative("solver.newton.increment_tolerance", n.increment_tolerance)?;
        require_positive("solver.newton.increment_floor_m", n.increment_floor_m)?;
        require_positive("solver.newton.slow_ratio", n.slow_ratio)?;
        require_positive(
            "solver.newton.finite_difference_step",
            n.finite_difference_step,
        )?;
        if n.max_iterations == 0 {
            return Err(InvalidField::new(
                "solver.newton.max_iterations",
                0,
                "at least one Newton iteration is needed",
            ));
        }
        if n.residual_tolerance == 0.0 && n.increment_tolerance == 0.0 {
            return Err(InvalidField::new(
                "solver.newton.residual_tolerance",
                0,
                "with both tolerances zero no step can converge",
            ));
        }
        Ok(())
    }
}

/// `[initial]`: start the hull whipping in one of its dry modes.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InitialCondition {
    /// The mode (`vertical_2node`, …).
    pub mode: ModeRef,
    /// Peak translational displacement of the deflected shape, m. Default 0.
    #[serde(default)]
    pub displacement_m: f64,
    /// Peak translational velocity of the initial velocity field (same shape), m/s. Default 0.
    #[serde(default)]
    pub velocity_m_per_s: f64,
}

/// `[[impulse]]`: a half-sine force pulse on one hull DOF.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpulseLoad {
    /// Hull node index.
    pub node: usize,
    /// DOF of the node (`w` vertical, `v` lateral, …).
    pub dof: NodeDof,
    /// Peak force, N (N·m on rotations).
    pub peak_force_n: f64,
    /// Pulse duration, s.
    pub duration_s: f64,
    /// Start time, s. Default 0.
    #[serde(default)]
    pub start_s: f64,
}

/// A whole run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunConfig {
    /// Name of the study or run (used for the recordings folder). Default `run`.
    #[serde(default = "default_name")]
    pub name: String,
    /// The hull.
    pub hull: HullConfig,
    /// Time stepping.
    #[serde(default)]
    pub solver: SolverConfig,
    /// Hull damping mechanisms.
    #[serde(default)]
    pub damping: Vec<DampingConfig>,
    /// Initial modal deflection/velocity.
    #[serde(default)]
    pub initial: Option<InitialCondition>,
    /// Force pulses.
    #[serde(default)]
    pub impulse: Vec<ImpulseLoad>,
    /// Where the hull is in the sea (needed with `[hydro]` or `[bubble]`).
    #[serde(default)]
    pub environment: Option<Environment>,
    /// External fluid forces (Morison strips, radiation). Absent: the hull is in vacuum.
    #[serde(default)]
    pub hydro: Option<crate::hydro::HydroConfig>,
    /// The explosion charge and its bubble. Needs `[hydro]` (the bubble acts through the fluid).
    #[serde(default)]
    pub bubble: Option<crate::bubble::BubbleConfig>,
    /// Internal masses, modal sub-structures, absorbers and sloshing tanks.
    #[serde(default)]
    pub internal: Option<crate::internal::InternalConfig>,
}

/// `[environment]`: the hull's place in the sea.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Environment {
    /// Depth of the undeformed hull axis below the free surface, m (the world frame has z = 0 at
    /// the free surface, z up, x along the hull from its aft station).
    pub hull_axis_depth_m: f64,
}

fn default_name() -> String {
    "run".into()
}

impl RunConfig {
    /// Parses a TOML text; `source_name` is used in messages.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ConfigError> {
        toml::from_str(text).map_err(|e| ConfigError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })
    }

    /// Reads and parses a file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// The resolved config as TOML (defaults filled in).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_else(|e| format!("# cannot serialise: {e}"))
    }

    /// Checks everything that does not need the built hull.
    pub fn validate(&self) -> Result<(), InvalidField> {
        self.solver.validate()?;
        if let Some(env) = &self.environment {
            require_positive("environment.hull_axis_depth_m", env.hull_axis_depth_m)?;
        }
        if (self.hydro.is_some() || self.bubble.is_some()) && self.environment.is_none() {
            return Err(InvalidField::new(
                "environment",
                "missing",
                "[hydro] and [bubble] need [environment] hull_axis_depth_m",
            ));
        }
        if self.bubble.is_some() && self.hydro.is_none() {
            return Err(InvalidField::new(
                "hydro",
                "missing",
                "a [bubble] loads the hull only through the fluid: add [hydro]",
            ));
        }
        if let Some(init) = &self.initial {
            crate::error::require_finite("initial.displacement_m", init.displacement_m)?;
            crate::error::require_finite("initial.velocity_m_per_s", init.velocity_m_per_s)?;
        }
        for (i, p) in self.impulse.iter().enumerate() {
            crate::error::require_finite(&format!("impulse[{i}].peak_force_n"), p.peak_force_n)?;
            require_positive(&format!("impulse[{i}].duration_s"), p.duration_s)?;
            require_non_negative(&format!("impulse[{i}].start_s"), p.start_s)?;
        }
        Ok(())
    }
}
