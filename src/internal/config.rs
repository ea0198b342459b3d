//! The internal devices of a run as written in a configuration file (`[internal]` section),
//! and how they are built against the hull they sit in.
//!
//! ```toml
//! [[internal.sprung_masses]]
//! name = "engine"
//! node = 7
//! direction = [0.0, 0.0, 1.0]   # default: vertical
//! arm_m = [0.0, 0.0, -1.2]      # default: on the beam axis
//! mass_kg = 20000.0
//! frequency_hz = 8.0            # or stiffness_n_per_m
//! damping_ratio = 0.05          # or damping_n_s_per_m; default 0
//!
//! [[internal.modal_structures]]
//! name = "deck"
//! node = 10
//! total_mass_kg = 50000.0
//! modes = [{ frequency_hz = 12.0, damping_ratio = 0.02, effective_mass_kg = 30000.0 }]
//!
//! [[internal.absorbers]]
//! name = "absorber"
//! node = 0
//! mass_kg = 5000.0
//! mode = 1                      # the hull mode (1-based, as supplied by the eigen-solve)
//!
//! [[internal.tanks]]
//! name = "trim_tank"
//! node = 12
//! bottom_centre_arm_m = [0.0, 0.0, -2.0]
//! length_m = 4.0
//! breadth_m = 3.0
//! height_m = 2.0
//! liquid_depth_m = 1.2
//! truncation = "whipping_frequency"   # default; or { mode_count = 3 } or { at_or_below_hz = 2.0 }
//! ```

use super::{
    require_non_negative, Attachment, FixedBaseMode, InternalDevice, InvalidField,
    ModalSubstructure, RectangularTank, SloshingTank, SloshingTruncation, SprungMass, TankMount,
    TunedAbsorberDesign,
};
use crate::dof::DOFS_PER_NODE;
use crate::error::require_damping_ratio;

/// All internal devices of a run.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InternalConfig {
    /// Discrete sprung masses. Default none.
    #[serde(default)]
    pub sprung_masses: Vec<SprungMassConfig>,
    /// Modal internal structures. Default none.
    #[serde(default)]
    pub modal_structures: Vec<ModalStructureConfig>,
    /// Den Hartog absorbers tuned to a hull mode. Default none.
    #[serde(default)]
    pub absorbers: Vec<AbsorberConfig>,
    /// Sloshing tanks. Default none.
    #[serde(default)]
    pub tanks: Vec<TankConfig>,
}

fn default_direction() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

/// One sprung mass.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SprungMassConfig {
    /// Device name (unique).
    pub name: String,
    /// Hull node it sits on.
    pub node: usize,
    /// Direction of its mount, hull axes (normalised). Default `[0, 0, 1]` (vertical).
    #[serde(default = "default_direction")]
    pub direction: [f64; 3],
    /// Arm from the beam axis to the attachment point, m (x along the axis, y, z across);
    /// the point must lie inside the hull: within the section radius, between the ends.
    /// Default `[0, 0, 0]`.
    #[serde(default)]
    pub arm_m: [f64; 3],
    /// Mass, kg.
    pub mass_kg: f64,
    /// Fixed-base natural frequency, Hz (give this or `stiffness_n_per_m`).
    #[serde(default)]
    pub frequency_hz: Option<f64>,
    /// Mount stiffness, N/m (give this or `frequency_hz`).
    #[serde(default)]
    pub stiffness_n_per_m: Option<f64>,
    /// Damping ratio on a fixed base, dimensionless (or `damping_n_s_per_m`). Default 0.
    #[serde(default)]
    pub damping_ratio: Option<f64>,
    /// Mount dashpot, N·s/m (or `damping_ratio`). Default 0.
    #[serde(default)]
    pub damping_n_s_per_m: Option<f64>,
}

/// One modal internal structure.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModalStructureConfig {
    /// Device name (unique).
    pub name: String,
    /// Hull node it sits on.
    pub node: usize,
    /// Direction of base motion the modes respond to. Default `[0, 0, 1]` (vertical).
    #[serde(default = "default_direction")]
    pub direction: [f64; 3],
    /// Arm from the beam axis to the base, m; inside the hull (see the sprung mass's).
    /// Default `[0, 0, 0]`.
    #[serde(default)]
    pub arm_m: [f64; 3],
    /// Total mass of the structure, kg.
    pub total_mass_kg: f64,
    /// Its fixed-base modes (frequency Hz, damping ratio default 0.02, effective mass kg).
    pub modes: Vec<FixedBaseMode>,
}

/// One tuned absorber.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbsorberConfig {
    /// Device name (unique).
    pub name: String,
    /// Hull node it sits on.
    pub node: usize,
    /// Direction of its mount. Default `[0, 0, 1]` (vertical).
    #[serde(default = "default_direction")]
    pub direction: [f64; 3],
    /// Arm from the beam axis, m; inside the hull (see the sprung mass's). Default `[0, 0, 0]`.
    #[serde(default)]
    pub arm_m: [f64; 3],
    /// Absorber mass, kg.
    pub mass_kg: f64,
    /// The hull mode it is tuned to: 1-based index into the modes the hull supplies.
    pub mode: usize,
    /// Frequency ratio `ω_d/Ω` instead of Den Hartog's `1/(1+μ)` (detuning studies).
    /// Default: Den Hartog's.
    #[serde(default)]
    pub frequency_ratio: Option<f64>,
    /// Damping `c/(2 m_d Ω)` instead of Den Hartog's `√(3μ/(8(1+μ)³))`. Default: Den Hartog's.
    #[serde(default)]
    pub den_hartog_damping_ratio: Option<f64>,
}

/// Which sloshing modes a tank keeps.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TruncationConfig {
    /// The modes at or below the hull's fundamental whipping frequency (thesis). The default.
    #[default]
    WhippingFrequency,
    /// The modes at or below this frequency, Hz.
    AtOrBelowHz(f64),
    /// The first N modes per axis.
    ModeCount(usize),
}

fn default_sloshing_damping() -> f64 {
    super::DEFAULT_SLOSHING_DAMPING_RATIO
}

fn default_density() -> f64 {
    super::tank::default_density()
}

/// One sloshing tank.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TankConfig {
    /// Device name (unique).
    pub name: String,
    /// Hull node it sits on.
    pub node: usize,
    /// Arm from the beam axis to the centre of the tank's inside bottom, m: every corner of the
    /// tank inside the hull section and between the hull's ends.
    pub bottom_centre_arm_m: [f64; 3],
    /// Angle of the length axis from the hull's x axis towards y, rad. Default 0.
    #[serde(default)]
    pub heading_rad: f64,
    /// Inside length `a`, m.
    pub length_m: f64,
    /// Inside breadth `b`, m.
    pub breadth_m: f64,
    /// Inside height, m.
    pub height_m: f64,
    /// Liquid depth `h`, m: below the inside height (a full tank has no free surface).
    pub liquid_depth_m: f64,
    /// Liquid density, kg/m³. Default 1000.
    #[serde(default = "default_density")]
    pub liquid_density_kg_m3: f64,
    /// Modal damping ratio of the sloshing modes. Default 0.005.
    #[serde(default = "default_sloshing_damping")]
    pub damping_ratio: f64,
    /// Mode truncation. Default `whipping_frequency`.
    #[serde(default)]
    pub truncation: TruncationConfig,
}

/// A hull mode as the eigen-solve supplies it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HullModeSample {
    /// Natural frequency, Hz.
    pub frequency_hz: f64,
    /// Mass-normalised shape over the hull DOF (`6 × node count` entries, `φᵀ M φ = 1`), 1/√kg.
    pub shape: Vec<f64>,
}

/// What the devices need to know of the hull they are built into.
#[derive(Debug, Clone, Copy)]
pub struct HullContext<'a> {
    /// Number of hull nodes.
    pub node_count: usize,
    /// Inside radius of the pressure hull at each node, m (`node_count` entries).
    pub section_radius_m: &'a [f64],
    /// Position of each node along the hull axis, m (`node_count` entries; empty: the axial
    /// extent of devices is not checked).
    pub node_x_m: &'a [f64],
    /// Fundamental whipping frequency, Hz (needed by tanks with the default truncation).
    pub whipping_frequency_hz: Option<f64>,
    /// Hull modes, for absorbers (index 0 is `mode = 1`).
    pub modes: &'a [HullModeSample],
}

/// Slack of the inside-the-hull checks, relative to the section radius or the hull length:
/// a point written at the rounded radius or end position is inside.
const ENVELOPE_SLACK: f64 = 1e-9;

impl HullContext<'_> {
    /// Refuses points (arms from hull node `node`, m: x along the axis, y, z across) that lie
    /// outside the hull: farther from the axis than the section radius at the node, or beyond
    /// the hull's ends along x. An internal device sits inside the pressure hull; one placed
    /// 100 m below its node ran, as a lever 30 times the hull's radius. `field` and `value`
    /// name the refused field and its value as written, `what` the point in the message. Unchecked when the context gives no
    /// section radius or node positions for the node.
    pub fn check_inside<const N: usize>(
        &self,
        field: &str,
        value: [f64; 3],
        node: usize,
        points: [[f64; 3]; N],
        what: &str,
    ) -> Result<(), InvalidField> {
        for p in points {
            if let Some(&radius) = self.section_radius_m.get(node) {
                let from_axis = p[1].hypot(p[2]);
                if from_axis > radius * (1.0 + ENVELOPE_SLACK) {
                    return Err(InvalidField::new(
                        field,
                        super::format_vector(value),
                        format!(
                            "{what} (y, z) = ({:.3}, {:.3}) m is {from_axis:.3} m from the hull axis, \
                             outside the section radius {radius} m at node {node}: an internal \
                             device sits inside the hull",
                            p[1], p[2]
                        ),
                    ));
                }
            }
            if let (Some(&x_node), Some(&first), Some(&last)) = (
                self.node_x_m.get(node),
                self.node_x_m.first(),
                self.node_x_m.last(),
            ) {
                let x = x_node + p[0];
                let slack = ENVELOPE_SLACK * (last - first).abs();
                if x < first - slack || x > last + slack {
                    return Err(InvalidField::new(
                        field,
                        super::format_vector(value),
                        format!(
                            "{what} at x = {x:.3} m lies beyond the hull's ends (x = {first} … \
                             {last} m)"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

impl InternalConfig {
    /// Builds every device against `hull`, in the order sprung masses, modal structures,
    /// absorbers, tanks. Each is a [`crate::force::ForceModel`] to add to the system (boxed).
    /// Errors name the field by its path inside `[internal]` (`sprung_masses[0].mass_kg`);
    /// prefix it with `.within("internal")` for the run config.
    pub fn build(&self, hull: &HullContext) -> Result<Vec<InternalDevice>, InvalidField> {
        let mut devices: Vec<(String, InternalDevice)> = Vec::new();
        let mut add = |path: String, device: Result<InternalDevice, InvalidField>| {
            device
                .map(|d| devices.push((path.clone(), d)))
                .map_err(|e| e.within(path))
        };
        for (i, c) in self.sprung_masses.iter().enumerate() {
            add(format!("sprung_masses[{i}]"), c.build(hull))?;
        }
        for (i, c) in self.modal_structures.iter().enumerate() {
            add(format!("modal_structures[{i}]"), c.build(hull))?;
        }
        for (i, c) in self.absorbers.iter().enumerate() {
            add(format!("absorbers[{i}]"), c.build(hull))?;
        }
        for (i, c) in self.tanks.iter().enumerate() {
            add(format!("tanks[{i}]"), c.build(hull))?;
        }
        for (i, (path, d)) in devices.iter().enumerate() {
            use crate::force::ForceModel;
            if devices[..i].iter().any(|(_, p)| p.name() == d.name()) {
                return Err(InvalidField::new(
                    format!("{path}.name"),
                    d.name(),
                    "two internal devices have this name; names must be unique",
                ));
            }
        }
        Ok(devices.into_iter().map(|(_, d)| d).collect())
    }
}

fn point(
    node: usize,
    hull: &HullContext,
    direction: [f64; 3],
    arm_m: [f64; 3],
) -> Result<Attachment, InvalidField> {
    let attachment = Attachment::hull_point(node, hull.node_count, direction, arm_m)?;
    hull.check_inside("arm_m", arm_m, node, [arm_m], "the attachment point")?;
    Ok(attachment)
}

/// What a refused mount damping ratio adds: the way to give a mount damped past critical.
const OVERDAMPED_MOUNT: &str = "; an overdamped mount is given as `damping_n_s_per_m`";

impl SprungMassConfig {
    /// The device. Refused: both or neither of `frequency_hz` / `stiffness_n_per_m`, both
    /// damping fields, and whatever [`SprungMass`] and [`Attachment::hull_point`] refuse.
    pub fn build(&self, hull: &HullContext) -> Result<InternalDevice, InvalidField> {
        let name = self.name.as_str();
        let at = point(self.node, hull, self.direction, self.arm_m)?;
        if self.damping_ratio.is_some() && self.damping_n_s_per_m.is_some() {
            return Err(InvalidField::new(
                "damping_ratio",
                format!("{:?}", self.damping_ratio),
                "give either damping_ratio or damping_n_s_per_m, not both",
            ));
        }
        let mass = match (self.frequency_hz, self.stiffness_n_per_m) {
            (Some(f), None) => {
                let zeta = match (self.damping_ratio, self.damping_n_s_per_m) {
                    (Some(z), _) => require_damping_ratio("damping_ratio", z, OVERDAMPED_MOUNT)?,
                    (None, Some(c)) => {
                        require_non_negative("damping_n_s_per_m", c)?;
                        c / (2.0 * self.mass_kg * 2.0 * std::f64::consts::PI * f)
                    }
                    (None, None) => 0.0,
                };
                SprungMass::from_frequency(name, at, self.mass_kg, f, zeta)?
            }
            (None, Some(k)) => {
                let c = match (self.damping_ratio, self.damping_n_s_per_m) {
                    (Some(z), _) => {
                        require_damping_ratio("damping_ratio", z, OVERDAMPED_MOUNT)?;
                        2.0 * z * (k * self.mass_kg).abs().sqrt()
                    }
                    (None, Some(c)) => c,
                    (None, None) => 0.0,
                };
                SprungMass::new(name, at, self.mass_kg, k, c)?
            }
            (f, k) => {
                return Err(InvalidField::new(
                    "frequency_hz",
                    format!("{f:?} (stiffness_n_per_m {k:?})"),
                    "give exactly one of frequency_hz and stiffness_n_per_m",
                ))
            }
        };
        mass.device()
    }
}

impl ModalStructureConfig {
    /// The device.
    pub fn build(&self, hull: &HullContext) -> Result<InternalDevice, InvalidField> {
        let at = point(self.node, hull, self.direction, self.arm_m)?;
        ModalSubstructure::new(
            self.name.as_str(),
            at,
            self.total_mass_kg,
            self.modes.clone(),
        )?
        .device()
    }
}

impl AbsorberConfig {
    /// The device: Den Hartog's tuning for the modal mass `1/φ_p²` of hull mode `mode` at the
    /// attachment (`φ_p` the mass-normalised shape projected on the attachment row).
    /// Refused: a mode the hull did not supply, a shape of the wrong length, an attachment at a
    /// node of the mode, non-positive overrides.
    pub fn build(&self, hull: &HullContext) -> Result<InternalDevice, InvalidField> {
        let name = self.name.as_str();
        let at = point(self.node, hull, self.direction, self.arm_m)?;
        let mode = self
            .mode
            .checked_sub(1)
            .and_then(|i| hull.modes.get(i))
            .ok_or_else(|| {
                InvalidField::new(
                    "mode",
                    self.mode,
                    format!(
                        "the hull supplies {} modes (1 .. {})",
                        hull.modes.len(),
                        hull.modes.len()
                    ),
                )
            })?;
        if mode.shape.len() < hull.node_count * DOFS_PER_NODE {
            return Err(InvalidField::new(
                "mode",
                self.mode,
                format!(
                    "its shape has {} entries, the hull has {} DOF",
                    mode.shape.len(),
                    hull.node_count * DOFS_PER_NODE
                ),
            ));
        }
        let phi = at.project(&mode.shape);
        // the design names its own inputs; here they are `mass_kg` and the attachment `node`
        let mut design = TunedAbsorberDesign::for_mode_shape(self.mass_kg, mode.frequency_hz, phi)
            .map_err(|e| match e.path.as_str() {
                "absorber_mass_kg" => e.at("mass_kg"),
                "mode_shape_value" => e.at("node"),
                _ => e,
            })?;
        let big_omega = 2.0 * std::f64::consts::PI * design.primary_frequency_hz;
        if let Some(f) = self.frequency_ratio {
            super::require_positive("frequency_ratio", f)?;
            design.frequency_ratio = f;
            design.absorber_frequency_hz = f * design.primary_frequency_hz;
            design.stiffness_n_per_m = self.mass_kg * (f * big_omega).powi(2);
        }
        if let Some(z) = self.den_hartog_damping_ratio {
            require_damping_ratio("den_hartog_damping_ratio", z, "")?;
            design.den_hartog_damping_ratio = z;
            design.damping_n_s_per_m = 2.0 * z * self.mass_kg * big_omega;
        }
        design.absorber_damping_ratio = design.den_hartog_damping_ratio / design.frequency_ratio;
        let note = format!(
            "tuned absorber on hull mode {} ({:.4} Hz, modal mass {:.3} kg at the \
             attachment): μ = {:.5}, f = {:.5}, c/(2 m_d Ω) = {:.5} (Den Hartog optimum \
             f = {:.5}, {:.5}), absorber {:.4} Hz",
            self.mode,
            design.primary_frequency_hz,
            design.primary_modal_mass_kg,
            design.mass_ratio,
            design.frequency_ratio,
            design.den_hartog_damping_ratio,
            1.0 / (1.0 + design.mass_ratio),
            (3.0 * design.mass_ratio / (8.0 * (1.0 + design.mass_ratio).powi(3))).sqrt(),
            design.absorber_frequency_hz
        );
        Ok(design
            .sprung_mass(name, at)?
            .device()?
            .with_notes(vec![note]))
    }
}

impl TankConfig {
    /// The device. Refused: default truncation without a whipping frequency, a node without a
    /// section radius, and whatever [`SloshingTank`] refuses.
    pub fn build(&self, hull: &HullContext) -> Result<InternalDevice, InvalidField> {
        let name = self.name.as_str();
        let truncation = match self.truncation {
            TruncationConfig::WhippingFrequency => match hull.whipping_frequency_hz {
                Some(f) => SloshingTruncation::AtOrBelowFrequency { frequency_hz: f },
                None => {
                    return Err(InvalidField::new(
                        "truncation",
                        "whipping_frequency",
                        "the hull's fundamental whipping frequency is not known here; give \
                         { at_or_below_hz = … } or { mode_count = … }",
                    ))
                }
            },
            TruncationConfig::AtOrBelowHz(f) => {
                SloshingTruncation::AtOrBelowFrequency { frequency_hz: f }
            }
            TruncationConfig::ModeCount(n) => SloshingTruncation::ModeCount { modes: n },
        };
        let geometry = RectangularTank {
            length_m: self.length_m,
            breadth_m: self.breadth_m,
            height_m: self.height_m,
            liquid_depth_m: self.liquid_depth_m,
            liquid_density_kg_m3: self.liquid_density_kg_m3,
        };
        let tank = SloshingTank::new(name, geometry, self.damping_ratio, truncation)?;
        if self.node >= hull.node_count {
            return Err(InvalidField::new(
                "node",
                self.node,
                format!("the hull has {} nodes; no such node", hull.node_count),
            ));
        }
        let radius = hull
            .section_radius_m
            .get(self.node)
            .copied()
            .ok_or_else(|| {
                InvalidField::new(
                    "node",
                    self.node,
                    "no section radius is known for this node",
                )
            })?;
        let device = tank.on_hull(&TankMount {
            node: self.node,
            hull_node_count: hull.node_count,
            bottom_centre_arm_m: self.bottom_centre_arm_m,
            heading_rad: self.heading_rad,
            section_radius_m: radius,
        })?;
        // across the axis `on_hull` has checked it; along it, here
        hull.check_inside(
            "bottom_centre_arm_m",
            self.bottom_centre_arm_m,
            self.node,
            geometry.corners(self.bottom_centre_arm_m, self.heading_rad),
            "a corner of the tank",
        )?;
        Ok(device)
    }
}
