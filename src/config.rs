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
use crate::error::{
    require_in_range, require_non_negative, require_positive, ConfigError, InvalidField,
};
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

    /// Number of steps: ⌈duration/Δt⌉ (the last one shortened by [`SolverConfig::time_grid`]
    /// so that it lands on the duration).
    pub fn steps(&self) -> usize {
        let n = (self.duration_s / self.dt_s - 1e-9).ceil();
        if n.is_finite() && n >= 1.0 {
            n.min(usize::MAX as f64) as usize
        } else {
            0
        }
    }

    /// The time grid the run uses: [`SolverConfig::steps`] equal steps ending exactly at
    /// `duration_s`. When `dt_s` does not divide the duration the step is shortened to
    /// `duration_s / steps` (never lengthened, so accuracy and stability only improve) and
    /// `adjusted` says so.
    pub fn time_grid(&self) -> TimeGrid {
        let steps = self.steps().max(1);
        let dt_s = self.duration_s / steps as f64;
        TimeGrid {
            steps,
            dt_s,
            adjusted: (dt_s - self.dt_s).abs() > 1e-9 * self.dt_s,
        }
    }

    /// Checks the values against their ranges (see [`crate::preflight::ranges`]).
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
        if self.gamma > 1.0 {
            return Err(InvalidField::new(
                "solver.gamma",
                self.gamma,
                "must lie in [½, 1]: γ > 1 damps every mode numerically beyond use \
                 (½ keeps energy; the HHT/Wilson range stays below 1)",
            ));
        }
        require_in_range("solver.beta", self.beta, 1e-6, 1.0, "")?;
        if self.dt_s < 1e-9 {
            return Err(InvalidField::new(
                "solver.dt_s",
                self.dt_s,
                "must be at least 1e-9 s",
            ));
        }
        if self.duration_s > crate::preflight::ranges::MAX_TIME_S {
            return Err(InvalidField::new(
                "solver.duration_s",
                self.duration_s,
                format!(
                    "more than {:e} s (and {} steps of Δt = {} s is more than 5e7)",
                    crate::preflight::ranges::MAX_TIME_S,
                    self.steps(),
                    self.dt_s
                ),
            ));
        }
        if self.dt_s > self.duration_s {
            return Err(InvalidField::new(
                "solver.dt_s",
                crate::error::number(self.dt_s),
                format!(
                    "must not exceed solver.duration_s = {} s: one step would run past the \
                     end and skip everything in between",
                    self.duration_s
                ),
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
        // both are relative: at 1 a residual as large as the forces, or an increment as large
        // as the step's motion, passes the test, and every step "converges" at its predictor
        for (path, value, of) in [
            (
                "solver.newton.residual_tolerance",
                n.residual_tolerance,
                "the residual over the force scale",
            ),
            (
                "solver.newton.increment_tolerance",
                n.increment_tolerance,
                "the increment over the step's motion",
            ),
        ] {
            if value >= 1.0 {
                return Err(InvalidField::new(
                    path,
                    crate::error::number(value),
                    format!(
                        "must be below 1 ({of}, default 1e-9 / 1e-8): at {} an unconverged \
                         step passes",
                        crate::error::number(value)
                    ),
                ));
            }
        }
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
        if n.max_iterations > crate::preflight::ranges::MAX_NEWTON_ITERATIONS {
            return Err(InvalidField::new(
                "solver.newton.max_iterations",
                n.max_iterations,
                format!(
                    "at most {}: a step not converged by then will not be, and the flight \
                     recorder keeps every iteration's residual and increment vectors",
                    crate::preflight::ranges::MAX_NEWTON_ITERATIONS
                ),
            ));
        }
        if n.max_backtracks > crate::preflight::ranges::MAX_BACKTRACKS {
            return Err(InvalidField::new(
                "solver.newton.max_backtracks",
                n.max_backtracks,
                format!(
                    "at most {}: 2^-{} of a step is below the resolution of f64",
                    crate::preflight::ranges::MAX_BACKTRACKS,
                    crate::preflight::ranges::MAX_BACKTRACKS
                ),
            ));
        }
        require_non_negative(
            "solver.newton.reference_displacement_m",
            n.reference_displacement_m,
        )?;
        if n.max_reuse_iterations > n.max_iterations {
            return Err(InvalidField::new(
                "solver.newton.max_reuse_iterations",
                n.max_reuse_iterations,
                format!(
                    "must be at most max_iterations ({}): no step takes more solves",
                    n.max_iterations
                ),
            ));
        }
        if !(1..=1000).contains(&n.flight_recorder_steps) {
            return Err(InvalidField::new(
                "solver.newton.flight_recorder_steps",
                n.flight_recorder_steps,
                "must be 1 … 1000 (steps of residual vectors kept for a failure)",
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

/// The steps a run takes: `steps` steps of `dt_s` (s), the last ending at the duration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeGrid {
    /// Number of steps.
    pub steps: usize,
    /// The step, s (`duration_s / steps`).
    pub dt_s: f64,
    /// Whether `dt_s` differs from the configured step (which did not divide the duration).
    pub adjusted: bool,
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

/// Largest config, study or sweep file read, bytes (16 MiB): the shipped ones are a few kB; a
/// larger file is a mistake (a data file, a device such as `/dev/zero` that never ends).
pub const MAX_CONFIG_BYTES: u64 = 16 << 20;

/// Reads a config file as text: a read error names the path, text that is not UTF-8 names
/// the byte offset of the first invalid byte, a file past [`MAX_CONFIG_BYTES`] is refused
/// after reading no more than that.
pub fn read_text(path: &std::path::Path) -> Result<String, ConfigError> {
    read_bounded(path, MAX_CONFIG_BYTES).map_err(|message| ConfigError::Io {
        path: path.display().to_string(),
        message,
    })
}

/// Reads `path` as UTF-8 text of at most `limit` bytes; the error is the reason in words
/// (without the path).
pub fn read_bounded(path: &std::path::Path, limit: u64) -> Result<String, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(limit + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    if bytes.len() as u64 > limit {
        return Err(format!(
            "larger than {} MiB: not a whipsim text file (give the TOML or CSV file itself)",
            limit >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        // a file saved as "Unicode" by a Windows editor starts with a UTF-16 byte-order mark
        if bytes.starts_with(&[0xff, 0xfe]) || bytes.starts_with(&[0xfe, 0xff]) {
            return "not UTF-8 text: a UTF-16 file (it starts with a UTF-16 byte-order mark): \
                    save it as UTF-8"
                .to_string();
        }
        let at = e.utf8_error().valid_up_to();
        let line = 1 + bytes[..at].iter().filter(|&&b| b == b'\n').count();
        format!(
            "not UTF-8 text: invalid byte 0x{:02x} at byte offset {at} (line {line})",
            bytes[at]
        )
    })
}

fn default_name() -> String {
    "run".into()
}

impl RunConfig {
    /// Parses a TOML text; `source_name` is used in messages.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ConfigError> {
        toml::from_str(text).map_err(|e| {
            // `whipsim config` of a study lists every case one after the other: not one config
            let listed = text.matches("\n# ===== study ").count()
                + usize::from(text.starts_with("# ===== study "));
            let hint = if listed > 1 {
                format!(
                    "\n(this is `whipsim config`'s listing of {listed} cases: keep one case, from \
                     its `# ===== study` line to the next, or run the study file itself)"
                )
            } else {
                String::new()
            };
            ConfigError::Parse {
                source_name: source_name.to_string(),
                message: format!("{e}{hint}"),
            }
        })
    }

    /// Reads and parses a file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ConfigError> {
        let text = read_text(path)?;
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
            after_the_end(
                &format!("impulse[{i}].start_s"),
                p.start_s,
                self.solver.duration_s,
            )?;
        }
        if let Some(b) = &self.bubble {
            crate::error::require_finite("bubble.detonation_time_s", b.detonation_time_s)?;
            after_the_end(
                "bubble.detonation_time_s",
                b.detonation_time_s,
                self.solver.duration_s,
            )?;
        }
        if self.name.chars().count() > 100 {
            return Err(InvalidField::new(
                "name",
                format!("{} characters", self.name.chars().count()),
                "at most 100 characters (it names the recordings folder)",
            ));
        }
        crate::preflight::ranges::check_hull(self)?;
        crate::preflight::ranges::check_loads(self)?;
        Ok(())
    }
}

/// Refuses a load that starts at `start_s` ≥ the run's `duration_s` (s): it would never act, and
/// the run would finish with every response at zero.
fn after_the_end(path: &str, start_s: f64, duration_s: f64) -> Result<(), InvalidField> {
    if start_s >= duration_s {
        return Err(InvalidField::new(
            path,
            crate::error::number(start_s),
            format!(
                "the load starts at or after the run's end (solver.duration_s = {} s), so it \
                 would never act",
                crate::error::number(duration_s)
            ),
        ));
    }
    Ok(())
}
