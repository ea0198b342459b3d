//! The `[[damping]]` entries of a run config.
//!
//! ```toml
//! [[damping]]
//! kind = "modal"
//! zeta = 0.02
//!
//! [[damping]]
//! kind = "stiffness_proportional"
//! zeta = 0.015
//! mode = "wet:vertical_2node"   # anchor at the wet hull's 2-node mode (default: dry)
//!
//! [[damping]]
//! kind = "coulomb"
//! regularisation = 1e-4
//! joints = [{ element = 9, motion = "vertical", friction = 2.0e5 }]
//! ```

use super::{
    CoulombFriction, FrictionJoint, ModalDamping, RayleighDamping, StiffnessProportionalDamping,
};
use crate::error::{require_damping_ratio, require_non_negative, require_positive, ConfigError};
use crate::force::ForceModel;
use crate::hull::Hull;
use crate::modal::{ModalAnalysis, Mode, ModeKind};
use std::sync::Arc;

/// A reference to a mode of the dry eigen-solve: `vertical_2node`, `lateral_3node`,
/// `torsion_1`, `axial_1` (bending modes are counted by nodes, 2-node first; the others from 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ModeRef {
    /// Kind of mode.
    pub kind: ModeKind,
    /// Order within the kind, 0 = first flexible mode of that kind.
    pub order: usize,
}

impl ModeRef {
    /// The vertical 2-node mode.
    pub const VERTICAL_2NODE: ModeRef = ModeRef {
        kind: ModeKind::Vertical,
        order: 0,
    };

    /// Finds the mode in an analysis.
    pub fn find<'a>(&self, modal: &'a ModalAnalysis) -> Option<&'a Mode> {
        modal.find(self.kind, self.order)
    }
}

impl std::str::FromStr for ModeRef {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!("`{s}` is not a mode name: use vertical_2node, vertical_3node, lateral_2node, torsion_1, axial_1, …")
        };
        let (kind, rest) = s.split_once('_').ok_or_else(bad)?;
        let kind = match kind {
            "vertical" => ModeKind::Vertical,
            "lateral" => ModeKind::Lateral,
            "torsion" => ModeKind::Torsion,
            "axial" => ModeKind::Axial,
            _ => return Err(bad()),
        };
        let order = match kind {
            ModeKind::Vertical | ModeKind::Lateral => {
                let n: usize = rest
                    .strip_suffix("node")
                    .and_then(|n| n.parse().ok())
                    .ok_or_else(bad)?;
                n.checked_sub(2).ok_or_else(bad)?
            }
            _ => {
                let n: usize = rest.parse().map_err(|_| bad())?;
                n.checked_sub(1).ok_or_else(bad)?
            }
        };
        Ok(ModeRef { kind, order })
    }
}

impl std::fmt::Display for ModeRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.kind {
            ModeKind::Vertical | ModeKind::Lateral => {
                write!(f, "{}_{}node", self.kind.label(), self.order + 2)
            }
            _ => write!(f, "{}_{}", self.kind.label(), self.order + 1),
        }
    }
}

impl serde::Serialize for ModeRef {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> serde::Deserialize<'de> for ModeRef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// Which eigen-solve an anchor mode is taken from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModeBasis {
    /// The dry hull (no added mass). Default, and the only basis without `[hydro]`.
    #[default]
    Dry,
    /// The wet hull (with the hydrodynamic added mass): the frequency the hull whips at in
    /// water.
    Wet,
}

/// An anchor mode of a proportional damping: `vertical_2node` or `dry:vertical_2node` (dry),
/// `wet:vertical_2node` (wet).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AnchorMode {
    /// Dry or wet.
    pub basis: ModeBasis,
    /// The mode.
    pub mode: ModeRef,
}

impl From<ModeRef> for AnchorMode {
    fn from(mode: ModeRef) -> Self {
        Self {
            basis: ModeBasis::Dry,
            mode,
        }
    }
}

impl std::str::FromStr for AnchorMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (basis, name) = match s.split_once(':') {
            Some(("wet", name)) => (ModeBasis::Wet, name),
            Some(("dry", name)) => (ModeBasis::Dry, name),
            Some((other, _)) => {
                return Err(format!(
                    "`{other}:` is not a mode basis: write `wet:{{mode}}` or `dry:{{mode}}`"
                ))
            }
            None => (ModeBasis::Dry, s),
        };
        Ok(Self {
            basis,
            mode: name.parse()?,
        })
    }
}

impl std::fmt::Display for AnchorMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.basis {
            ModeBasis::Dry => write!(f, "{}", self.mode),
            ModeBasis::Wet => write!(f, "wet:{}", self.mode),
        }
    }
}

impl serde::Serialize for AnchorMode {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> serde::Deserialize<'de> for AnchorMode {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

fn default_vertical_2node() -> AnchorMode {
    ModeRef::VERTICAL_2NODE.into()
}
fn default_vertical_3node() -> AnchorMode {
    ModeRef {
        kind: ModeKind::Vertical,
        order: 1,
    }
    .into()
}
fn default_max_modal_frequency() -> f64 {
    100.0
}
fn default_regularisation() -> f64 {
    1e-4
}

/// One hull damping mechanism.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum DampingConfig {
    /// `C = β_R K`: give `beta_s` (s), or `zeta` at `mode` (default vertical_2node).
    StiffnessProportional {
        /// β_R, s.
        #[serde(default)]
        beta_s: Option<f64>,
        /// Target damping ratio at `mode`, a fraction of critical in [0, 1) (0.015 = 1.5 %).
        #[serde(default)]
        zeta: Option<f64>,
        /// Mode at which `zeta` holds: `vertical_2node` (dry) or `wet:vertical_2node` (the wet
        /// hull's). Default `vertical_2node` (dry).
        #[serde(default = "default_vertical_2node")]
        mode: AnchorMode,
    },
    /// `C = αM + β_R K` with ratio `zeta` at two modes (defaults vertical 2- and 3-node).
    Rayleigh {
        /// Damping ratio at both anchor modes, a fraction of critical in [0, 1).
        zeta: f64,
        /// First anchor (`wet:` prefix for the wet hull's mode). Default `vertical_2node` (dry).
        #[serde(default = "default_vertical_2node")]
        mode_a: AnchorMode,
        /// Second anchor. Default `vertical_3node` (dry).
        #[serde(default = "default_vertical_3node")]
        mode_b: AnchorMode,
    },
    /// Modal damping of the flexible modes up to `max_frequency_hz` (default 100 Hz).
    Modal {
        /// Damping ratio of every damped mode, a fraction of critical in [0, 1).
        zeta: f64,
        /// Highest damped frequency, Hz. Default 100.
        #[serde(default = "default_max_modal_frequency")]
        max_frequency_hz: f64,
    },
    /// Hysteretic material damping: loss factor η at a reference frequency (default: the dry
    /// vertical 2-node frequency).
    Hysteretic {
        /// Loss factor η, dimensionless, in [0, 2) (ζ = η/2 at the reference frequency).
        loss_factor: f64,
        /// Reference frequency, Hz. Default: the dry vertical 2-node frequency.
        #[serde(default)]
        reference_frequency_hz: Option<f64>,
    },
    /// Coulomb dry friction at structural joints.
    Coulomb {
        /// The joints.
        joints: Vec<FrictionJoint>,
        /// Regularisation width ε, rad/s (m/s for axial joints). Default 1e-4.
        #[serde(default = "default_regularisation")]
        regularisation: f64,
    },
}

impl DampingConfig {
    /// Short label of the mechanism.
    pub fn label(&self) -> &'static str {
        match self {
            DampingConfig::StiffnessProportional { .. } => "stiffness_proportional",
            DampingConfig::Rayleigh { .. } => "rayleigh",
            DampingConfig::Modal { .. } => "modal",
            DampingConfig::Hysteretic { .. } => "hysteretic",
            DampingConfig::Coulomb { .. } => "coulomb",
        }
    }

    /// Checks the values; `field` is the entry's path (`damping[0]`).
    pub fn validate(&self, field: &str, hull: &Hull) -> Result<(), ConfigError> {
        match self {
            DampingConfig::StiffnessProportional { beta_s, zeta, .. } => match (beta_s, zeta) {
                (Some(b), None) => {
                    require_non_negative(&format!("{field}.beta_s"), *b)?;
                }
                (None, Some(z)) => {
                    require_damping_ratio(&format!("{field}.zeta"), *z, "")?;
                }
                _ => {
                    return Err(ConfigError::invalid(
                        field,
                        "stiffness_proportional",
                        "give exactly one of `beta_s` or `zeta`",
                    ))
                }
            },
            DampingConfig::Rayleigh {
                zeta,
                mode_a,
                mode_b,
            } => {
                require_damping_ratio(&format!("{field}.zeta"), *zeta, "")?;
                if mode_a == mode_b {
                    return Err(ConfigError::invalid(
                        format!("{field}.mode_b"),
                        mode_b,
                        "the two anchor modes must differ",
                    ));
                }
            }
            DampingConfig::Modal {
                zeta,
                max_frequency_hz,
            } => {
                require_damping_ratio(&format!("{field}.zeta"), *zeta, "")?;
                require_positive(&format!("{field}.max_frequency_hz"), *max_frequency_hz)?;
            }
            DampingConfig::Hysteretic {
                loss_factor,
                reference_frequency_hz,
            } => {
                require_non_negative(&format!("{field}.loss_factor"), *loss_factor)?;
                // η = 2ζ at the reference frequency: η ≥ 2 is a critically damped 2-node mode
                if *loss_factor >= 2.0 {
                    return Err(ConfigError::invalid(
                        format!("{field}.loss_factor"),
                        crate::error::number(*loss_factor),
                        format!(
                            "a loss factor is a fraction (0.03 = 3 %) and η = 2ζ at the reference \
                             frequency, so it must be below 2: {} is ζ = {} % of critical, a mode \
                             that no longer vibrates",
                            crate::error::number(*loss_factor),
                            crate::error::number(50.0 * loss_factor)
                        ),
                    ));
                }
                if let Some(f) = reference_frequency_hz {
                    require_positive(&format!("{field}.reference_frequency_hz"), *f)?;
                }
            }
            DampingConfig::Coulomb {
                joints,
                regularisation,
            } => {
                require_positive(&format!("{field}.regularisation"), *regularisation)?;
                for (i, j) in joints.iter().enumerate() {
                    if j.element >= hull.elements().len() {
                        return Err(ConfigError::invalid(
                            format!("{field}.joints[{i}].element"),
                            j.element,
                            format!(
                                "the hull has elements 0..{}",
                                hull.elements().len().saturating_sub(1)
                            ),
                        ));
                    }
                    require_positive(&format!("{field}.joints[{i}].friction"), j.friction)?;
                }
            }
        }
        Ok(())
    }

    /// Builds the force model: anchors from the `dry` modes or, named `wet:…`, from the `wet`
    /// ones (None without water). Proportional models note the resolved coefficients and the ζ
    /// they give at the anchors' dry and wet frequencies.
    pub fn build(
        &self,
        field: &str,
        hull: &Arc<Hull>,
        dry: &ModalAnalysis,
        wet: Option<&ModalAnalysis>,
    ) -> Result<Box<dyn ForceModel>, ConfigError> {
        self.validate(field, hull)?;
        let find = |name: &str, r: &AnchorMode| {
            let modal = match r.basis {
                ModeBasis::Dry => dry,
                ModeBasis::Wet => wet.ok_or_else(|| {
                    ConfigError::invalid(
                        format!("{field}.{name}"),
                        r,
                        "a wet anchor needs the water: give [hydro] and [environment]",
                    )
                })?,
            };
            r.mode.find(modal).map(|m| m.frequency_hz).ok_or_else(|| {
                ConfigError::invalid(
                    format!("{field}.{name}"),
                    r,
                    format!(
                        "the {} eigen-solve has no such mode",
                        match r.basis {
                            ModeBasis::Dry => "dry",
                            ModeBasis::Wet => "wet",
                        }
                    ),
                )
            })
        };
        // ζ(f) of C = αM + βK at the anchors' dry and wet frequencies, for the notes
        let zeta_notes = |alpha: f64, beta: f64, anchors: &[&AnchorMode]| -> Vec<String> {
            let zeta = |f: f64| {
                let w = 2.0 * std::f64::consts::PI * f;
                alpha / (2.0 * w) + beta * w / 2.0
            };
            anchors
                .iter()
                .map(|a| {
                    let at = |modal: Option<&ModalAnalysis>, label: &str| {
                        modal
                            .and_then(|m| a.mode.find(m))
                            .map(|m| {
                                format!(
                                    "{label} {:.4} Hz: ζ = {:.4} %",
                                    m.frequency_hz,
                                    100.0 * zeta(m.frequency_hz)
                                )
                            })
                            .unwrap_or_else(|| format!("{label}: no water"))
                    };
                    format!(
                        "{field}: {a} resolved to β = {beta:.6e} s{}; {}, {}",
                        if alpha != 0.0 {
                            format!(", α = {alpha:.6e} 1/s")
                        } else {
                            String::new()
                        },
                        at(Some(dry), "dry"),
                        at(wet, "wet")
                    )
                })
                .collect()
        };
        Ok(match self {
            DampingConfig::StiffnessProportional { beta_s, zeta, mode } => match (beta_s, zeta) {
                (Some(b), _) => Box::new(StiffnessProportionalDamping::new(hull.clone(), *b)),
                (None, Some(z)) => {
                    let model = StiffnessProportionalDamping::for_target(
                        hull.clone(),
                        *z,
                        find("mode", mode)?,
                    );
                    let notes = zeta_notes(0.0, model.beta_s, &[mode]);
                    Box::new(model.with_notes(notes))
                }
                (None, None) => unreachable_config(field)?,
            },
            DampingConfig::Rayleigh {
                zeta,
                mode_a,
                mode_b,
            } => {
                let model = RayleighDamping::from_two_frequencies(
                    hull.clone(),
                    *zeta,
                    find("mode_a", mode_a)?,
                    find("mode_b", mode_b)?,
                );
                let notes = zeta_notes(model.alpha_per_s, model.beta_s, &[mode_a, mode_b]);
                Box::new(model.with_notes(notes))
            }
            DampingConfig::Modal {
                zeta,
                max_frequency_hz,
            } => Box::new(ModalDamping::new(
                hull,
                &dry.modes,
                *max_frequency_hz,
                |_| *zeta,
            )),
            DampingConfig::Hysteretic {
                loss_factor,
                reference_frequency_hz,
            } => {
                let f = match reference_frequency_hz {
                    Some(f) => *f,
                    None => find(
                        "reference_frequency_hz",
                        &AnchorMode::from(ModeRef::VERTICAL_2NODE),
                    )?,
                };
                Box::new(StiffnessProportionalDamping::hysteretic(
                    hull.clone(),
                    *loss_factor,
                    f,
                ))
            }
            DampingConfig::Coulomb {
                joints,
                regularisation,
            } => Box::new(CoulombFriction::new(joints, *regularisation)),
        })
    }
}

fn unreachable_config(field: &str) -> Result<Box<dyn ForceModel>, ConfigError> {
    Err(ConfigError::invalid(
        field,
        "stiffness_proportional",
        "give exactly one of `beta_s` or `zeta`",
    ))
}
