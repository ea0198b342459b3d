//! Liquid sloshing in a rectangular tank (thesis §2.3.2, eq. 2-44 … 2-46): the mechanical
//! equivalent of linear potential flow [Graham & Rodriguez 1952; Abramson, NASA SP-106, 1966].
//!
//! Along a tank axis of span `a` (the length for motion along the length axis, the breadth for
//! motion along the breadth axis), liquid depth `h`, liquid mass `M_l`, `k_n = (2n−1)π/a`:
//!
//! ```text
//! ω_n² = g k_n tanh(k_n h)
//! m_n  = M_l · 8 tanh(k_n h) / ((2n−1)³ π³ h/a)
//! H_n  = h [1 − tanh(k_n h/2)/(k_n h)]       height of m_n above the tank bottom (wall pressure)
//! m_0  = M_l − Σ_{n≤N} m_n                     rigidly attached (thesis eq. 2-46)
//! k_n  = m_n ω_n²,   c_n = 2 ζ_n m_n ω_n
//! ```
//!
//! Each kept mode is an oscillator on the tank's motion along that axis, at height `H_n`, so the
//! hull also receives the moment of the reaction about its axis. The rigid part `m_0` rides at
//! the height `H_0` that keeps the centre of mass of the equivalent system at the liquid's,
//! `m_0 H_0 + Σ m_n H_n = M_l h/2` (Abramson's centre-of-mass condition) (ours: the choice of
//! this condition with wall-pressure heights). Vertical motion does not excite linear sloshing:
//! vertically the whole liquid rides rigidly at its centroid. The liquid's rigid-body rotary
//! inertia is not modelled.
//!
//! Truncation: by default the modes with `ω_n` at or below the fundamental whipping frequency
//! (thesis) (the frequency is an argument), or a given number of modes per axis; at most
//! [`MAX_SLOSHING_MODES`] per axis. The truncation used is reported in the device's notes.

use super::{
    require_non_negative, require_positive, Attachment, CarriedMass, InternalDevice, InvalidField,
    Oscillator, RectangularTank,
};
use std::f64::consts::PI;

/// Gravitational acceleration used by default, m/s² (physics.md: g = 9.81).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Default modal damping ratio of the sloshing modes of an unbaffled tank, dimensionless
/// (0.5 %; physics.md quotes 0.1–1 %).
pub const DEFAULT_SLOSHING_DAMPING_RATIO: f64 = 0.005;

/// Most sloshing modes kept per tank axis.
pub const MAX_SLOSHING_MODES: usize = 50;

/// One sloshing mode of the mechanical equivalent along one tank axis.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SloshingMode {
    /// Mode order `n` (1, 2, …).
    pub order: usize,
    /// Wavenumber `k_n = (2n−1)π/a`, 1/m.
    pub wavenumber_per_m: f64,
    /// Natural frequency `ω_n = √(g k_n tanh(k_n h))`, rad/s.
    pub angular_frequency_rad_s: f64,
    /// Natural frequency `ω_n / 2π`, Hz.
    pub frequency_hz: f64,
    /// Sloshing mass `m_n`, kg.
    pub mass_kg: f64,
    /// `m_n / M_l`, dimensionless (a function of `h/a` alone).
    pub mass_fraction: f64,
    /// Height `H_n` of `m_n` above the tank bottom, m.
    pub height_m: f64,
}

/// Mode `order` (≥ 1) of a liquid of depth `depth_m` (m) and mass `liquid_mass_kg` (kg) in a
/// tank of span `span_m` (m) along the motion, under gravity `gravity_m_s2` (m/s²). Inputs are
/// taken as valid (positive); [`SloshingTank`] validates them.
pub fn sloshing_mode(
    span_m: f64,
    depth_m: f64,
    liquid_mass_kg: f64,
    order: usize,
    gravity_m_s2: f64,
) -> SloshingMode {
    let odd = (2 * order - 1) as f64;
    let k = odd * PI / span_m;
    let kh = k * depth_m;
    let t = kh.tanh();
    let omega = (gravity_m_s2 * k * t).sqrt();
    let fraction = 8.0 * t / (odd.powi(3) * PI.powi(3) * depth_m / span_m);
    SloshingMode {
        order,
        wavenumber_per_m: k,
        angular_frequency_rad_s: omega,
        frequency_hz: omega / (2.0 * PI),
        mass_kg: fraction * liquid_mass_kg,
        mass_fraction: fraction,
        height_m: depth_m * (1.0 - (0.5 * kh).tanh() / kh),
    }
}

/// A horizontal axis of the tank.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TankAxis {
    /// Along the tank's length `a`.
    Length,
    /// Along the tank's breadth `b`.
    Breadth,
}

impl TankAxis {
    /// `"length"` or `"breadth"`.
    pub fn label(self) -> &'static str {
        match self {
            TankAxis::Length => "length",
            TankAxis::Breadth => "breadth",
        }
    }
}

/// Which sloshing modes are kept (per axis).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum SloshingTruncation {
    /// The modes with `f_n` at or below this frequency, Hz: pass the fundamental whipping
    /// frequency of the hull (thesis).
    AtOrBelowFrequency {
        /// Frequency limit, Hz (> 0).
        frequency_hz: f64,
    },
    /// The first `modes` modes (0: the liquid rides rigidly).
    ModeCount {
        /// Number of modes per axis (≤ [`MAX_SLOSHING_MODES`]).
        modes: usize,
    },
}

/// Where a tank sits in the hull.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TankMount {
    /// Hull node carrying the tank.
    pub node: usize,
    /// Number of hull nodes (to refuse a node that does not exist).
    pub hull_node_count: usize,
    /// Arm from the beam axis at the node to the centre of the tank's inside bottom, m (hull
    /// axes: x forward, y port, z up).
    pub bottom_centre_arm_m: [f64; 3],
    /// Angle of the tank's length axis from the hull's x axis towards y (about z), rad.
    /// 0: length along the hull (axial), breadth athwartships (lateral).
    pub heading_rad: f64,
    /// Inside radius of the pressure-hull section at the node, m (the tank must fit inside).
    pub section_radius_m: f64,
}

/// A validated sloshing tank: geometry, liquid, damping and the kept modes along both axes.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SloshingTank {
    /// Device name.
    pub name: String,
    /// Geometry and liquid.
    pub tank: RectangularTank,
    /// Modal damping ratio `ζ_n` of every sloshing mode, dimensionless. Default
    /// [`DEFAULT_SLOSHING_DAMPING_RATIO`].
    pub damping_ratio: f64,
    /// The truncation rule.
    pub truncation: SloshingTruncation,
    /// Gravitational acceleration, m/s². Default [`STANDARD_GRAVITY`].
    pub gravity_m_s2: f64,
    length_modes: Vec<SloshingMode>,
    breadth_modes: Vec<SloshingMode>,
    capped: [bool; 2],
}

impl SloshingTank {
    /// A tank under standard gravity. Refused: invalid geometry or density, liquid deeper than
    /// the tank, a negative damping ratio (or ≥ 1), a non-positive truncation frequency, more
    /// than [`MAX_SLOSHING_MODES`] modes.
    pub fn new(
        name: impl Into<String>,
        tank: RectangularTank,
        damping_ratio: f64,
        truncation: SloshingTruncation,
    ) -> Result<Self, InvalidField> {
        Self::with_gravity(name, tank, damping_ratio, truncation, STANDARD_GRAVITY)
    }

    /// A tank under gravity `gravity_m_s2` (m/s², > 0).
    pub fn with_gravity(
        name: impl Into<String>,
        tank: RectangularTank,
        damping_ratio: f64,
        truncation: SloshingTruncation,
        gravity_m_s2: f64,
    ) -> Result<Self, InvalidField> {
        let name = name.into();
        tank.validate()?;
        require_non_negative("damping_ratio", damping_ratio)?;
        if damping_ratio >= 1.0 {
            return Err(InvalidField::new(
                "damping_ratio",
                damping_ratio,
                "sloshing damping of an unbaffled tank is 0.1–1 %; a ratio ≥ 1 is not a \
                 damping ratio of an oscillating mode",
            ));
        }
        require_positive("gravity_m_s2", gravity_m_s2)?;
        match truncation {
            SloshingTruncation::AtOrBelowFrequency { frequency_hz } => {
                require_positive("truncation.frequency_hz", frequency_hz)?;
            }
            SloshingTruncation::ModeCount { modes } => {
                if modes > MAX_SLOSHING_MODES {
                    return Err(InvalidField::new(
                        "truncation.modes",
                        modes,
                        format!("at most {MAX_SLOSHING_MODES} sloshing modes per axis"),
                    ));
                }
            }
        }
        let mut out = Self {
            name,
            tank,
            damping_ratio,
            truncation,
            gravity_m_s2,
            length_modes: Vec::new(),
            breadth_modes: Vec::new(),
            capped: [false; 2],
        };
        for axis in [TankAxis::Length, TankAxis::Breadth] {
            let (modes, capped) = out.select(axis);
            match axis {
                TankAxis::Length => out.length_modes = modes,
                TankAxis::Breadth => out.breadth_modes = modes,
            }
            out.capped[axis as usize] = capped;
        }
        Ok(out)
    }

    fn select(&self, axis: TankAxis) -> (Vec<SloshingMode>, bool) {
        let mode = |n| {
            sloshing_mode(
                self.span_m(axis),
                self.tank.liquid_depth_m,
                self.liquid_mass_kg(),
                n,
                self.gravity_m_s2,
            )
        };
        match self.truncation {
            SloshingTruncation::ModeCount { modes } => ((1..=modes).map(mode).collect(), false),
            SloshingTruncation::AtOrBelowFrequency { frequency_hz } => {
                // ω_n grows with n, so the kept modes are the first ones
                let mut kept = Vec::new();
                for n in 1..=MAX_SLOSHING_MODES {
                    let m = mode(n);
                    if m.frequency_hz > frequency_hz {
                        return (kept, false);
                    }
                    kept.push(m);
                }
                let capped = mode(MAX_SLOSHING_MODES + 1).frequency_hz <= frequency_hz;
                (kept, capped)
            }
        }
    }

    /// Liquid mass `ρ a b h`, kg.
    pub fn liquid_mass_kg(&self) -> f64 {
        self.tank.liquid_mass_kg()
    }

    /// Span of the tank along `axis` (length `a` or breadth `b`), m.
    pub fn span_m(&self, axis: TankAxis) -> f64 {
        match axis {
            TankAxis::Length => self.tank.length_m,
            TankAxis::Breadth => self.tank.breadth_m,
        }
    }

    /// The kept sloshing modes along `axis`.
    pub fn modes(&self, axis: TankAxis) -> &[SloshingMode] {
        match axis {
            TankAxis::Length => &self.length_modes,
            TankAxis::Breadth => &self.breadth_modes,
        }
    }

    /// Rigidly attached liquid mass for motion along `axis`, `m_0 = M_l − Σ m_n`, kg.
    pub fn rigid_mass_kg(&self, axis: TankAxis) -> f64 {
        self.liquid_mass_kg() - self.modes(axis).iter().map(|m| m.mass_kg).sum::<f64>()
    }

    /// Height of the rigid mass above the tank bottom for motion along `axis`,
    /// `H_0 = (M_l h/2 − Σ m_n H_n)/m_0`, m.
    pub fn rigid_height_m(&self, axis: TankAxis) -> f64 {
        let m0 = self.rigid_mass_kg(axis);
        let first_moment: f64 = self
            .modes(axis)
            .iter()
            .map(|m| m.mass_kg * m.height_m)
            .sum();
        (self.liquid_mass_kg() * 0.5 * self.tank.liquid_depth_m - first_moment) / m0
    }

    /// What the truncation kept, per axis, for the user.
    pub fn notes(&self) -> Vec<String> {
        let rule = match self.truncation {
            SloshingTruncation::AtOrBelowFrequency { frequency_hz } => {
                format!("modes at or below {frequency_hz:.4} Hz (fundamental whipping frequency)")
            }
            SloshingTruncation::ModeCount { modes } => format!("first {modes} modes (user count)"),
        };
        let mut notes = vec![format!(
            "sloshing tank {:.4} × {:.4} m, liquid {:.4} m deep, {:.3} kg; truncation: {rule}; \
             ζ = {:.4}",
            self.tank.length_m,
            self.tank.breadth_m,
            self.tank.liquid_depth_m,
            self.liquid_mass_kg(),
            self.damping_ratio
        )];
        for axis in [TankAxis::Length, TankAxis::Breadth] {
            let modes = self.modes(axis);
            let list = modes
                .iter()
                .map(|m| {
                    format!(
                        "n={} f={:.4} Hz m={:.4} kg ({:.2} %) H={:.4} m",
                        m.order,
                        m.frequency_hz,
                        m.mass_kg,
                        100.0 * m.mass_fraction,
                        m.height_m
                    )
                })
                .collect::<Vec<_>>()
                .join("; ");
            let first = sloshing_mode(
                self.span_m(axis),
                self.tank.liquid_depth_m,
                self.liquid_mass_kg(),
                1,
                self.gravity_m_s2,
            );
            let kept = if modes.is_empty() {
                format!(
                    "no mode kept (f1 = {:.4} Hz): the liquid rides rigidly",
                    first.frequency_hz
                )
            } else {
                format!("{} mode(s) kept: {list}", modes.len())
            };
            let cap = if self.capped[axis as usize] {
                format!(" (capped at {MAX_SLOSHING_MODES} modes)")
            } else {
                String::new()
            };
            let m0 = self.rigid_mass_kg(axis);
            notes.push(format!(
                "along {} (span {:.4} m, h/span {:.4}): {kept}{cap}; rigid {:.4} kg ({:.2} %) at \
                 H0 = {:.4} m",
                axis.label(),
                self.span_m(axis),
                self.tank.liquid_depth_m / self.span_m(axis),
                m0,
                100.0 * m0 / self.liquid_mass_kg(),
                self.rigid_height_m(axis)
            ));
        }
        notes.push(format!(
            "vertical: the whole liquid ({:.3} kg) rides rigidly (no linear sloshing)",
            self.liquid_mass_kg()
        ));
        notes
    }

    fn axis_parts(
        &self,
        axis: TankAxis,
        attachment_at_height: &dyn Fn(f64) -> Result<Attachment, InvalidField>,
        oscillators: &mut Vec<Oscillator>,
        carried: &mut Vec<CarriedMass>,
    ) -> Result<(), InvalidField> {
        for m in self.modes(axis) {
            let omega = m.angular_frequency_rad_s;
            oscillators.push(Oscillator {
                label: format!("{}_mode{}", axis.label(), m.order),
                mass_kg: m.mass_kg,
                stiffness_n_per_m: m.mass_kg * omega * omega,
                damping_n_s_per_m: 2.0 * self.damping_ratio * m.mass_kg * omega,
                attachment: attachment_at_height(m.height_m)?,
            });
        }
        let m0 = self.rigid_mass_kg(axis);
        if m0 > 1e-12 * self.liquid_mass_kg() {
            carried.push(CarriedMass {
                label: format!("rigid_{}", axis.label()),
                mass_kg: m0,
                attachment: attachment_at_height(self.rigid_height_m(axis))?,
            });
        }
        Ok(())
    }

    /// The force model of the tank at a hull node: sloshing along both horizontal tank axes
    /// (own DOF `length_mode1 …`, `breadth_mode1 …`: absolute displacement of each sloshing mass
    /// along its axis, m), rigid liquid along both axes and vertically, each at its height.
    ///
    /// Refused: a node that does not exist, a tank that does not fit inside the hull section.
    pub fn on_hull(&self, mount: &TankMount) -> Result<InternalDevice, InvalidField> {
        let name = self.name.as_str();
        Attachment::hull_point(mount.node, mount.hull_node_count, [0.0, 0.0, 1.0], [0.0; 3])?;
        self.tank.check_fits_section(
            mount.bottom_centre_arm_m,
            mount.heading_rad,
            mount.section_radius_m,
        )?;
        let (s, c) = mount.heading_rad.sin_cos();
        let directions = [[c, s, 0.0], [-s, c, 0.0]];
        let arm = |height: f64| {
            let r = mount.bottom_centre_arm_m;
            [r[0], r[1], r[2] + height]
        };
        let mut oscillators = Vec::new();
        let mut carried = Vec::new();
        for (axis, e) in [TankAxis::Length, TankAxis::Breadth]
            .into_iter()
            .zip(directions)
        {
            let at = |height: f64| {
                Attachment::hull_point(mount.node, mount.hull_node_count, e, arm(height))
            };
            self.axis_parts(axis, &at, &mut oscillators, &mut carried)?;
        }
        carried.push(CarriedMass {
            label: "rigid_vertical".into(),
            mass_kg: self.liquid_mass_kg(),
            attachment: Attachment::hull_point(
                mount.node,
                mount.hull_node_count,
                [0.0, 0.0, 1.0],
                arm(0.5 * self.tank.liquid_depth_m),
            )?,
        });
        let mut notes = self.notes();
        notes.push(format!(
            "at hull node {}, bottom centre at {:?} m, length axis at {:.4} rad from x",
            mount.node, mount.bottom_centre_arm_m, mount.heading_rad
        ));
        InternalDevice::new(name, oscillators, carried, notes)
    }

    /// The force model of the tank moving along one global DOF `dof` in the direction of its
    /// `axis` (a rigid-body test rig): the sloshing modes and the rigid liquid along that axis
    /// only, no arms.
    pub fn on_dof(&self, dof: usize, axis: TankAxis) -> Result<InternalDevice, InvalidField> {
        let mut oscillators = Vec::new();
        let mut carried = Vec::new();
        let at = |_height: f64| Ok(Attachment::dof(dof));
        self.axis_parts(axis, &at, &mut oscillators, &mut carried)?;
        let mut notes = self.notes();
        notes.push(format!("on DOF {dof} along its {} axis only", axis.label()));
        InternalDevice::new(self.name.as_str(), oscillators, carried, notes)
    }
}
