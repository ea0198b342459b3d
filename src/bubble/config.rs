//! The bubble's input (serde, unknown fields refused) and its validation: every refusal names
//! the field, the value and the reason.
//!
//! ```toml
//! charge = "TNT"          # TNT, TNT-Cole, HBX-1, PETN, Pentolite, or a name from [[charges]]
//! mass_kg = 100.0
//! depth_m = 50.0          # charge depth below the free surface
//! x_m = 0.0               # horizontal position of the charge (world frame)
//! y_m = 20.0
//! water_depth_m = 120.0   # optional rigid sea bed; none = deep water
//! calibrate = "period"    # or "radius"
//! energy_retention = 0.4  # fraction η of the bubble's energy kept at each minimum (collapse)
//! energy_retention_of = "total"  # η of the total energy T + V P_∞ + E_g (images included),
//!                         # taken from the gas; or "gas": the gas energy alone × η
//! model = "hicks"         # or "geers_hunter": the wave-effects bubble (TNT only), which
//!                         # ignores energy_retention*, calibrate and gas_gamma (notes say so)
//! sound_speed_m_s = 1500.0  # water sound speed for geers_hunter
//! ```
//!
//! With `"total"` the total energy after each minimum is η × the total before. The loss is
//! taken from the gas (radius, centre and momenta are continuous); a bubble that reaches its
//! minimum with most of its energy in migration (little drag, `drag_coefficient` ≲ 0.5) can
//! hold less gas energy than the loss asks for, which is refused
//! ([`super::BubbleError::RetentionExceedsGas`]); `"gas"` always applies and keeps slightly more
//! than η of the total (0.407–0.410 for η = 0.4, 50 kg TNT at 100 m, C_D = 2.25).

use super::calibration::CalibrationTarget;
use super::charge::Charge;
use super::dynamics::Water;
use super::flow::FlowOptions;
use super::history::{BubbleHistory, RetentionOf};
use super::similitude::SimilitudeConstants;
use crate::error::{require_finite as finite, require_positive as positive, InvalidField};

/// Which bubble model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BubbleModelKind {
    /// The incompressible migrating bubble of Hicks' type ([`super::dynamics`]).
    #[default]
    Hicks,
    /// The Geers–Hunter (2002) integrated wave-effects bubble ([`super::geers_hunter`]): a
    /// shock phase to 7 t_c, then the oscillation phase with the wave effects of the compressible
    /// liquid and of the internal gas; the energy loss per pulse emerges from the waves they
    /// radiate (`energy_retention`, `energy_retention_of`,
    /// `calibrate` and `gas_gamma` do not apply: the charge constants fix the gas).
    GeersHunter,
}

impl std::str::FromStr for BubbleModelKind {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.trim().to_ascii_lowercase().as_str() {
            "hicks" => Ok(Self::Hicks),
            "geers_hunter" | "geers-hunter" => Ok(Self::GeersHunter),
            other => Err(format!(
                "`{other}` is not a bubble model (hicks, geers_hunter)"
            )),
        }
    }
}

/// A user-defined charge: its density and either its two similitude constants or its bubble
/// TNT equivalence.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChargeDefinition {
    /// Name used in `charge`.
    pub name: String,
    /// Charge density, kg/m³.
    pub density_kg_m3: f64,
    /// K₅, s·m^(5/6)·kg^(−1/3) (with `radius_constant`).
    #[serde(default)]
    pub period_constant: Option<f64>,
    /// K₆, m^(4/3)·kg^(−1/3) (with `period_constant`).
    #[serde(default)]
    pub radius_constant: Option<f64>,
    /// Bubble energy per kg relative to TNT (instead of the two constants).
    #[serde(default)]
    pub tnt_equivalence: Option<f64>,
}

/// The hull's envelope for the placement checks: a cylinder of `radius_m` about an axis
/// along x at y = 0, depth `axis_depth_m`, from `x_min_m` to `x_max_m`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullEnvelope {
    /// Depth of the hull axis below the free surface, m.
    pub axis_depth_m: f64,
    /// Largest hull radius, m.
    pub radius_m: f64,
    /// Aft end of the axis, m.
    pub x_min_m: f64,
    /// Forward end of the axis, m.
    pub x_max_m: f64,
}

impl HullEnvelope {
    /// Distance from `point` (world frame, m) to the hull axis segment, m.
    pub fn distance_to_axis_m(&self, point: [f64; 3]) -> f64 {
        let x = point[0].clamp(self.x_min_m, self.x_max_m);
        let dx = point[0] - x;
        let dz = point[2] + self.axis_depth_m;
        (dx * dx + point[1] * point[1] + dz * dz).sqrt()
    }
}

fn default_charge() -> String {
    "TNT".into()
}
fn default_true() -> bool {
    true
}
fn default_sound_speed() -> f64 {
    super::geers_hunter::DEFAULT_SOUND_SPEED_M_S
}

pub(crate) fn default_gamma() -> f64 {
    1.25
}
fn default_drag() -> f64 {
    2.25
}
fn default_retention() -> f64 {
    DEFAULT_ENERGY_RETENTION
}
fn default_rtol() -> f64 {
    1e-9
}

/// Default fraction of the bubble's energy kept at each minimum: 0.4, so that the second
/// period is about 0.4^(1/3) ≈ 0.74 of the first (Rayleigh–Willis T ∝ E^(1/3)), inside the 0.7–0.8
/// reported for the second period [physics reference §7, *verify*; the number is ours].
pub const DEFAULT_ENERGY_RETENTION: f64 = 0.4;

/// The bubble's input.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BubbleConfig {
    /// Charge name, case-insensitive: a library charge (TNT, TNT-Cole, HBX-1, PETN,
    /// Pentolite) or one defined in `charges`. Default "TNT".
    #[serde(default = "default_charge")]
    pub charge: String,
    /// Charge mass, kg, up to 1e6.
    pub mass_kg: f64,
    /// Charge depth below the free surface, m, up to 1.2e4.
    pub depth_m: f64,
    /// Charge position along x (forward), m. Default 0.
    #[serde(default)]
    pub x_m: f64,
    /// Charge position along y (port), m. Default 0.
    #[serde(default)]
    pub y_m: f64,
    /// Detonation time in the run's clock, s. Default 0.
    #[serde(default)]
    pub detonation_time_s: f64,
    /// Water depth (a rigid sea bed with its image), m. Default none: deep water.
    #[serde(default)]
    pub water_depth_m: Option<f64>,
    /// Represent the free surface by its image (ε = −1). Default true.
    #[serde(default = "default_true")]
    pub free_surface_image: bool,
    /// Bubble model. Default `hicks`.
    #[serde(default)]
    pub model: BubbleModelKind,
    /// Sound speed of the water c, m/s, for the wave effects of `model = "geers_hunter"`
    /// (unused by `hicks`). Default 1500.
    #[serde(default = "default_sound_speed")]
    pub sound_speed_m_s: f64,
    /// Ratio of specific heats of the detonation products. Default 1.25.
    #[serde(default = "default_gamma")]
    pub gas_gamma: f64,
    /// Migration drag coefficient on π a² (Hicks convention). Default 2.25.
    #[serde(default = "default_drag")]
    pub drag_coefficient: f64,
    /// Fraction η of the bubble's energy kept at each bubble minimum (a collapse), in (0, 1].
    /// Default 0.4.
    #[serde(default = "default_retention")]
    pub energy_retention: f64,
    /// Which energy η applies to: `total` (gas + hydrostatic + kinetic, images included:
    /// the total energy after the minimum is η × the total before) or `gas` (the gas internal
    /// energy alone is multiplied by η, the convention before issue 10). Default `total`.
    #[serde(default)]
    pub energy_retention_of: RetentionOf,
    /// Calibrate the gas constant to the similitude `period` or `radius`. Default `period`.
    #[serde(default)]
    pub calibrate: CalibrationTarget,
    /// Initial bubble radius, m. Default: the charge radius.
    #[serde(default)]
    pub initial_radius_m: Option<f64>,
    /// Number of bubble pulses (minima) whose loads act on the hull: the flow stops at the
    /// bubble maximum that follows the last of them (where the radius rate, and with it the
    /// source flow, is zero), and the hull then decays freely. Default: no limit (the bubble
    /// acts until the run ends or it vents). Multi-pulse models are trusted for about three.
    #[serde(default)]
    pub load_pulses: Option<usize>,
    /// Relative tolerance of the bubble integrator. Default 1e-9.
    #[serde(default = "default_rtol")]
    pub relative_tolerance: f64,
    /// Water properties. Default seawater (1025 kg/m³, 9.81 m/s², 101 325 Pa).
    #[serde(default)]
    pub water: Water,
    /// Flow options.
    #[serde(default)]
    pub flow: FlowOptions,
    /// User-defined charges.
    #[serde(default)]
    pub charges: Vec<ChargeDefinition>,
}

impl BubbleConfig {
    /// A configuration with all defaults for `charge`, `mass_kg` (kg) at `depth_m` (m).
    pub fn new(charge: impl Into<String>, mass_kg: f64, depth_m: f64) -> Self {
        Self {
            charge: charge.into(),
            mass_kg,
            depth_m,
            x_m: 0.0,
            y_m: 0.0,
            detonation_time_s: 0.0,
            water_depth_m: None,
            free_surface_image: true,
            model: BubbleModelKind::Hicks,
            sound_speed_m_s: default_sound_speed(),
            gas_gamma: default_gamma(),
            drag_coefficient: default_drag(),
            energy_retention: DEFAULT_ENERGY_RETENTION,
            energy_retention_of: RetentionOf::Total,
            calibrate: CalibrationTarget::Period,
            initial_radius_m: None,
            relative_tolerance: default_rtol(),
            load_pulses: None,
            water: Water::default(),
            flow: FlowOptions::default(),
            charges: Vec::new(),
        }
    }

    /// The charge position, world frame, m.
    pub fn charge_position_m(&self) -> [f64; 3] {
        [self.x_m, self.y_m, -self.depth_m]
    }

    /// The charge named by `charge`: user definitions first, then the library.
    pub fn resolve_charge(&self) -> Result<Charge, InvalidField> {
        let key = |s: &str| -> String {
            s.chars()
                .filter(|c| c.is_alphanumeric())
                .flat_map(char::to_lowercase)
                .collect()
        };
        for (i, def) in self.charges.iter().enumerate() {
            if key(&def.name) == key(&self.charge) {
                return charge_from_definition(i, def);
            }
        }
        Charge::by_name(&self.charge).ok_or_else(|| {
            let mut names = Charge::library_names();
            names.extend(self.charges.iter().map(|c| c.name.clone()));
            InvalidField::new(
                "charge",
                &self.charge,
                format!("unknown charge; known: {}", names.join(", ")),
            )
        })
    }

    /// Checks every field; `hull` (if given) is checked against the free surface, the sea bed
    /// and the charge. Returns the first problem found.
    pub fn validate(&self, hull: Option<&HullEnvelope>) -> Result<(), InvalidField> {
        positive("mass_kg", self.mass_kg)?;
        positive("depth_m", self.depth_m)?;
        finite("x_m", self.x_m)?;
        finite("y_m", self.y_m)?;
        // ours: far past any charge tested under water (1 t TNT is a large one) and the
        // deepest sea (11 km); past them the similitude is extrapolated beyond meaning and a
        // typo was refused by a field the user did not write (`initial_radius_m`). A charge
        // far away along x or y is allowed: its load vanishes, which the tests use
        let range = crate::error::require_in_range;
        range("mass_kg", self.mass_kg, 0.0, 1e6, "kg")?;
        range("depth_m", self.depth_m, 0.0, 1.2e4, "m")?;
        finite("detonation_time_s", self.detonation_time_s)?;
        positive("water.density_kg_m3", self.water.density_kg_m3)?;
        positive(
            "water.atmospheric_pressure_pa",
            self.water.atmospheric_pressure_pa,
        )?;
        let g = self.water.gravity_m_s2;
        if !(g.is_finite() && g >= 0.0) {
            return Err(InvalidField::new(
                "water.gravity_m_s2",
                g,
                "must be finite and not negative",
            ));
        }
        for (i, def) in self.charges.iter().enumerate() {
            charge_from_definition(i, def)?;
        }
        let charge = self.resolve_charge()?;
        positive("sound_speed_m_s", self.sound_speed_m_s)?;
        let gamma = self.gas_gamma;
        if !(gamma.is_finite() && gamma > 1.0 && gamma <= 5.0 / 3.0) {
            return Err(InvalidField::new(
                "gas_gamma",
                gamma,
                "the ratio of specific heats must lie in (1, 5/3]",
            ));
        }
        let cd = self.drag_coefficient;
        if !(cd.is_finite() && cd >= 0.0) {
            return Err(InvalidField::new(
                "drag_coefficient",
                cd,
                "must be finite and not negative",
            ));
        }
        let eta = self.energy_retention;
        if !(eta.is_finite() && eta > 0.0 && eta <= 1.0) {
            return Err(InvalidField::new(
                "energy_retention",
                eta,
                "the fraction of energy kept per pulse must lie in (0, 1]",
            ));
        }
        let rtol = self.relative_tolerance;
        if !(rtol.is_finite() && (1e-13..=1e-3).contains(&rtol)) {
            return Err(InvalidField::new(
                "relative_tolerance",
                rtol,
                "must lie in [1e-13, 1e-3]",
            ));
        }
        let a0 = self.initial_radius(&charge);
        if let Some(r) = self.initial_radius_m {
            positive("initial_radius_m", r)?;
        }
        let similitude = charge.similitude.evaluate(self.mass_kg, self.depth_m);
        if a0 >= 0.5 * similitude.max_radius_m {
            return Err(InvalidField::new(
                "initial_radius_m",
                a0,
                format!(
                    "the initial radius must be well below the similitude maximum radius {:.3} m",
                    similitude.max_radius_m
                ),
            ));
        }
        if a0 >= self.depth_m {
            return Err(InvalidField::new(
                "depth_m",
                self.depth_m,
                format!("the charge (initial bubble radius {a0:.3} m) is not under water"),
            ));
        }
        if let Some(h) = self.water_depth_m {
            positive("water_depth_m", h)?;
            if self.depth_m + a0 >= h {
                return Err(InvalidField::new(
                    "depth_m",
                    self.depth_m,
                    format!("the charge (radius {a0:.3} m) is at or below the sea bed at {h} m"),
                ));
            }
        }
        if let Some(hull) = hull {
            self.validate_hull(hull, a0)?;
        }
        Ok(())
    }

    fn validate_hull(&self, hull: &HullEnvelope, charge_radius: f64) -> Result<(), InvalidField> {
        positive("hull.radius_m", hull.radius_m)?;
        finite("hull.axis_depth_m", hull.axis_depth_m)?;
        if !(hull.x_min_m.is_finite() && hull.x_max_m.is_finite() && hull.x_max_m > hull.x_min_m) {
            return Err(InvalidField::new(
                "hull.x_max_m",
                hull.x_max_m,
                format!("the hull must extend forward of x_min_m = {}", hull.x_min_m),
            ));
        }
        if hull.axis_depth_m - hull.radius_m <= 0.0 {
            return Err(InvalidField::new(
                "hull.axis_depth_m",
                hull.axis_depth_m,
                format!(
                    "the hull (radius {} m) reaches above the free surface; the flow model \
                     needs a submerged hull",
                    hull.radius_m
                ),
            ));
        }
        if let Some(h) = self.water_depth_m {
            if hull.axis_depth_m + hull.radius_m >= h {
                return Err(InvalidField::new(
                    "hull.axis_depth_m",
                    hull.axis_depth_m,
                    format!("the hull reaches the sea bed at {h} m"),
                ));
            }
        }
        let p = self.charge_position_m();
        let distance = hull.distance_to_axis_m(p);
        if distance <= hull.radius_m + charge_radius {
            return Err(InvalidField::new(
                "(x_m, y_m, depth_m)",
                format!("({}, {}, {})", self.x_m, self.y_m, self.depth_m),
                format!(
                    "the charge (radius {charge_radius:.3} m) is inside or touching the hull: \
                     {distance:.3} m from the hull axis, hull radius {} m",
                    hull.radius_m
                ),
            ));
        }
        Ok(())
    }

    /// The initial bubble radius: `initial_radius_m` or the charge radius, m.
    pub fn initial_radius(&self, charge: &Charge) -> f64 {
        self.initial_radius_m
            .unwrap_or_else(|| charge.charge_radius_m(self.mass_kg))
    }
}

fn charge_from_definition(i: usize, def: &ChargeDefinition) -> Result<Charge, InvalidField> {
    let field = |f: &str| format!("charges[{i}].{f}");
    positive(&field("density_kg_m3"), def.density_kg_m3)?;
    match (
        def.period_constant,
        def.radius_constant,
        def.tnt_equivalence,
    ) {
        (Some(k5), Some(k6), None) => {
            positive(&field("period_constant"), k5)?;
            positive(&field("radius_constant"), k6)?;
            Ok(Charge::user_defined(
                def.name.clone(),
                def.density_kg_m3,
                SimilitudeConstants {
                    period_constant: k5,
                    radius_constant: k6,
                },
            ))
        }
        (None, None, Some(f)) => {
            positive(&field("tnt_equivalence"), f)?;
            Ok(Charge::from_tnt_equivalence(
                def.name.clone(),
                def.density_kg_m3,
                f,
            ))
        }
        _ => Err(InvalidField::new(
            field("name"),
            &def.name,
            "give either both period_constant and radius_constant, or tnt_equivalence",
        )),
    }
}

/// Resolution of a bubble minimum by a structural time step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TimeStepFinding {
    /// Pulse number (1 for the first minimum).
    pub pulse: usize,
    /// Time of the minimum, s.
    pub minimum_time_s: f64,
    /// Minimum radius, m.
    pub minimum_radius_m: f64,
    /// Duration of the radius dip below twice the minimum radius, s.
    pub pulse_width_s: f64,
    /// The structural time step checked, s.
    pub time_step_s: f64,
    /// Structural steps across the pulse width.
    pub steps_per_pulse: f64,
    /// A step giving [`RECOMMENDED_STEPS_PER_PULSE`] steps across the narrowest pulse, s.
    pub recommended_time_step_s: f64,
}

impl std::fmt::Display for TimeStepFinding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "bubble minimum {} at {:.4} s (radius {:.3} m) lasts {:.3e} s below twice its \
             radius: a step of {:.3e} s gives {:.1} steps across it; use at most {:.3e} s",
            self.pulse,
            self.minimum_time_s,
            self.minimum_radius_m,
            self.pulse_width_s,
            self.time_step_s,
            self.steps_per_pulse,
            self.recommended_time_step_s
        )
    }
}

/// Fewer structural steps than this across a bubble minimum: refused.
pub const MINIMUM_STEPS_PER_PULSE: f64 = 2.0;
/// Fewer than this: a warning [ours: the pulse is a smooth bump; ten points follow its shape].
pub const RECOMMENDED_STEPS_PER_PULSE: f64 = 10.0;

/// Checks a structural time step `time_step_s` (s) against the minima of `history`: an error
/// (field `time_step_s`) when the narrowest bubble minimum gets fewer than
/// [`MINIMUM_STEPS_PER_PULSE`] steps (the pulse load would be missed or aliased), a warning
/// when it gets fewer than [`RECOMMENDED_STEPS_PER_PULSE`], nothing otherwise.
pub fn check_time_step(
    history: &BubbleHistory,
    time_step_s: f64,
) -> Result<Option<TimeStepFinding>, InvalidField> {
    positive("time_step_s", time_step_s)?;
    let narrowest = history
        .minima()
        .iter()
        .enumerate()
        .filter_map(|(i, m)| m.pulse_width_s.map(|w| (i, m, w)))
        .min_by(|a, b| a.2.total_cmp(&b.2));
    let Some((i, m, width)) = narrowest else {
        return Ok(None);
    };
    let finding = TimeStepFinding {
        pulse: i + 1,
        minimum_time_s: m.time_s,
        minimum_radius_m: m.radius_m,
        pulse_width_s: width,
        time_step_s,
        steps_per_pulse: width / time_step_s,
        recommended_time_step_s: width / RECOMMENDED_STEPS_PER_PULSE,
    };
    if finding.steps_per_pulse < MINIMUM_STEPS_PER_PULSE {
        Err(InvalidField::new(
            "time_step_s",
            time_step_s,
            format!("too coarse to resolve the bubble: {finding}"),
        ))
    } else if finding.steps_per_pulse < RECOMMENDED_STEPS_PER_PULSE {
        Ok(Some(finding))
    } else {
        Ok(None)
    }
}

/// The closest approach of the bubble surface to the hull envelope over the history, as
/// `(time s, clearance m)`, checked at every integration step and extremum; a clearance ≤ 0
/// means the bubble reaches the hull, where the incident-flow model no longer holds.
pub fn hull_clearance(history: &BubbleHistory, hull: &HullEnvelope) -> Option<(f64, f64)> {
    let mut times: Vec<f64> = history.maxima().iter().map(|m| m.time_s).collect();
    let (t0, t1) = (history.start_time_s(), history.end_time_s());
    let n = (history.step_count() * 2).max(200);
    times.extend((0..=n).map(|k| t0 + (t1 - t0) * k as f64 / n as f64));
    times
        .into_iter()
        .filter_map(|t| {
            history.state(t).map(|s| {
                (
                    t,
                    hull.distance_to_axis_m(s.centre_m) - hull.radius_m - s.radius_m,
                )
            })
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
}
