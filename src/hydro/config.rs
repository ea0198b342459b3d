//! Configuration of the hydrodynamic model, with validation (field, value, reason).

use crate::error::{
    require_non_negative as non_negative, require_positive as positive, InvalidField,
};
use serde::{Deserialize, Serialize};

/// How the inertia terms (added mass, Froude–Krylov, diffraction) are distributed over the hull.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MassDistribution {
    /// Beam (Hermite) shape functions over each element, like the hull's consistent mass:
    /// couples translations and bending slopes. The default.
    #[default]
    Consistent,
    /// Tributary lumping at the strip nodes, translations only.
    Lumped,
}

/// Normal (sway and heave) added-mass coefficient C_a.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum AddedMassConfig {
    /// A constant C_a (dimensionless, ≥ 0); 1 for a circular section in potential flow.
    Constant {
        /// C_a, dimensionless. Default 1.
        #[serde(default = "one")]
        coefficient: f64,
    },
    /// The sectional C_a times Lewis' 3-D reduction J₂(L/B) of the 2-node mode
    /// ([`super::coefficients::lewis_j_factor`]), L the hull length (first to last node) and B the
    /// largest diameter; L/B must lie in 5…15.
    Lewis3d {
        /// Sectional (2-D) C_a, dimensionless. Default 1.
        #[serde(default = "one")]
        sectional_coefficient: f64,
    },
}

impl Default for AddedMassConfig {
    fn default() -> Self {
        AddedMassConfig::Constant { coefficient: 1.0 }
    }
}

/// Normal drag law.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum DragConfig {
    /// No normal drag.
    Off,
    /// Quadratic drag with a constant C_d (dimensionless, ≥ 0).
    Constant {
        /// C_d, dimensionless. Default 1 (separated flow about a circular cylinder, physics.md
        /// §6 range 0.6–1.2).
        #[serde(default = "one")]
        coefficient: f64,
    },
    /// C_d from KC and Rn of the relative motion (thesis eq. 2-63), per strip: KC from the largest
    /// normal relative speed over the last `reference_period_s` of accepted steps (U_m) and the
    /// reference period T; attached regime ([`super::coefficients::flow_regime`]): Stokes–Wang,
    /// applied as its equivalent linear damping; separated: DNV `C_DS ψ(KC)`, quadratic. The
    /// coefficient is updated when a step is accepted and frozen during the Newton iterations
    /// of the next step (so the tangent is exact for the step).
    Oscillatory {
        /// Period of the relative motion T, s (the 2-node whipping period). Required.
        reference_period_s: f64,
        /// Steady-flow drag coefficient C_DS, dimensionless. Default 0.65 (smooth, DNV).
        #[serde(default = "default_steady_drag")]
        steady_drag_coefficient: f64,
        /// Attached below this KC, dimensionless. Default 1 (thesis, after Anaturk 1991).
        #[serde(default = "one")]
        attached_max_kc: f64,
        /// Attached below this β = D²/(νT), dimensionless. Default 1e4 (thesis: 10³–10⁴).
        #[serde(default = "default_attached_max_beta")]
        attached_max_beta: f64,
    },
}

impl Default for DragConfig {
    fn default() -> Self {
        DragConfig::Constant { coefficient: 1.0 }
    }
}

/// Wave radiation damping ([`super::radiation`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "model", rename_all = "snake_case", deny_unknown_fields)]
pub enum RadiationConfig {
    /// No radiation damping (a deeply submerged hull). The default; the model's notes say so.
    #[default]
    Off,
    /// Ogilvie's submerged-cylinder damping `B(ω_r)` per unit length at the strip's mean depth.
    SubmergedCylinder {
        /// Reference angular frequency ω_r, rad/s (> 0): the 2-node whipping frequency.
        reference_angular_frequency_rad_s: f64,
    },
}

/// The hydrodynamic model's settings. Units in the field names; defaults in the doc comments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HydroConfig {
    /// Model name in the system and the ledger. Default `"hydro"`.
    #[serde(default = "default_name")]
    pub name: String,
    /// Water density ρ, kg/m³. Default 1025 (seawater).
    #[serde(default = "default_density")]
    pub density_kg_m3: f64,
    /// Kinematic viscosity ν, m²/s. Default 1.19e-6 (seawater, 15 °C).
    #[serde(default = "default_viscosity")]
    pub kinematic_viscosity_m2_s: f64,
    /// Gravity g, m/s² (radiation wavenumber). Default 9.81.
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    /// Normal added-mass coefficient. Default constant 1.
    #[serde(default)]
    pub added_mass: AddedMassConfig,
    /// Normal drag law. Default constant C_d = 1.
    #[serde(default)]
    pub drag: DragConfig,
    /// Axial added mass as a fraction k₁ of the displaced mass per length, dimensionless (≥ 0).
    /// Default (absent): Lamb's prolate-spheroid k₁ at the hull's L/D_max
    /// ([`super::coefficients::lamb_axial_added_mass`]; 0.021 at L/D = 10).
    #[serde(default)]
    pub axial_added_mass_fraction: Option<f64>,
    /// Skin-friction coefficient C_f of the axial friction, dimensionless (≥ 0; 0 switches it
    /// off). Default (absent): the ITTC-1957 line at Rn = U_ref L/ν, L the hull length and U_ref
    /// [`HydroConfig::skin_friction_reference_speed_m_s`].
    #[serde(default)]
    pub skin_friction_coefficient: Option<f64>,
    /// Reference speed U_ref of the default skin-friction coefficient, m/s. Default 1.
    #[serde(default = "one")]
    pub skin_friction_reference_speed_m_s: f64,
    /// Regularisation speed ε of the quadratic drag and friction, m/s (> 0): |w| is replaced by
    /// √(|w|² + ε²), so the tangent stays non-zero at zero relative velocity. The force error is
    /// below ε²/(2|w|²) relative. Default 1e-4.
    #[serde(default = "default_regularisation")]
    pub drag_regularisation_speed_m_s: f64,
    /// Wave radiation damping. Default off.
    #[serde(default)]
    pub radiation: RadiationConfig,
    /// Include the convective acceleration (u·∇)u of the incident flow in the Froude–Krylov and
    /// diffraction forces. Default false (the distant-flow approximation drops it).
    #[serde(default)]
    pub convective_acceleration: bool,
    /// Distribution of the inertia terms. Default consistent.
    #[serde(default)]
    pub mass_distribution: MassDistribution,
    /// Include the Froude–Krylov force (the incident-flow pressure gradient, ρA u̇) on the
    /// strips, normal and axial. Default true; false keeps diffraction (C_a ρA u̇) and added mass.
    #[serde(default = "default_true")]
    pub froude_krylov: bool,
    /// Include every axial hydrodynamic load: axial Froude–Krylov, axial added mass and
    /// diffraction, and skin friction. Default true; false leaves the hull's axial motion to the
    /// structure (its axial work otherwise appears in the damping budget as energy of the axial
    /// modes, see the per-mode ledger).
    #[serde(default = "default_true")]
    pub axial_loads: bool,
}

fn default_true() -> bool {
    true
}

fn one() -> f64 {
    1.0
}
fn default_steady_drag() -> f64 {
    0.65
}
fn default_attached_max_beta() -> f64 {
    1.0e4
}
fn default_name() -> String {
    "hydro".to_string()
}
fn default_density() -> f64 {
    1025.0
}
fn default_viscosity() -> f64 {
    1.19e-6
}
fn default_gravity() -> f64 {
    9.81
}
fn default_regularisation() -> f64 {
    1.0e-4
}

impl Default for HydroConfig {
    fn default() -> Self {
        Self {
            name: default_name(),
            density_kg_m3: default_density(),
            kinematic_viscosity_m2_s: default_viscosity(),
            gravity_m_s2: default_gravity(),
            added_mass: AddedMassConfig::default(),
            drag: DragConfig::default(),
            axial_added_mass_fraction: None,
            skin_friction_coefficient: None,
            skin_friction_reference_speed_m_s: 1.0,
            drag_regularisation_speed_m_s: default_regularisation(),
            radiation: RadiationConfig::default(),
            convective_acceleration: false,
            mass_distribution: MassDistribution::default(),
            froude_krylov: true,
            axial_loads: true,
        }
    }
}

impl HydroConfig {
    /// Checks every field; the first offence is reported with its field, value and reason.
    pub fn validate(&self) -> Result<(), InvalidField> {
        if self.name.trim().is_empty() {
            return Err(InvalidField::new("name", "\"\"", "must not be empty"));
        }
        // the upper bounds are ours, a hundred times past water and past the coefficients of
        // any section (potential-flow C_a of a circle 1, C_d of bluff bodies about 1): a value
        // past them is a typo (1e200 ran to the end with 4.7e202 kJ given to the hull)
        let range = crate::error::require_in_range;
        positive("density_kg_m3", self.density_kg_m3)?;
        range("density_kg_m3", self.density_kg_m3, 1.0, 1e5, "kg/m³")?;
        positive("kinematic_viscosity_m2_s", self.kinematic_viscosity_m2_s)?;
        range(
            "kinematic_viscosity_m2_s",
            self.kinematic_viscosity_m2_s,
            0.0,
            1.0,
            "m²/s",
        )?;
        positive("gravity_m_s2", self.gravity_m_s2)?;
        range("gravity_m_s2", self.gravity_m_s2, 0.0, 1e3, "m/s²")?;
        match self.added_mass {
            AddedMassConfig::Constant { coefficient } => {
                non_negative("added_mass.coefficient", coefficient)?;
                range("added_mass.coefficient", coefficient, 0.0, 100.0, "")?;
            }
            AddedMassConfig::Lewis3d {
                sectional_coefficient,
            } => {
                non_negative("added_mass.sectional_coefficient", sectional_coefficient)?;
                range(
                    "added_mass.sectional_coefficient",
                    sectional_coefficient,
                    0.0,
                    100.0,
                    "",
                )?;
            }
        }
        match self.drag {
            DragConfig::Off => {}
            DragConfig::Constant { coefficient } => {
                non_negative("drag.coefficient", coefficient)?;
                range("drag.coefficient", coefficient, 0.0, 100.0, "")?;
            }
            DragConfig::Oscillatory {
                reference_period_s,
                steady_drag_coefficient,
                attached_max_kc,
                attached_max_beta,
            } => {
                positive("drag.reference_period_s", reference_period_s)?;
                positive("drag.steady_drag_coefficient", steady_drag_coefficient)?;
                non_negative("drag.attached_max_kc", attached_max_kc)?;
                non_negative("drag.attached_max_beta", attached_max_beta)?;
            }
        }
        if let Some(k) = self.axial_added_mass_fraction {
            non_negative("axial_added_mass_fraction", k)?;
        }
        if let Some(c) = self.skin_friction_coefficient {
            non_negative("skin_friction_coefficient", c)?;
        }
        positive(
            "skin_friction_reference_speed_m_s",
            self.skin_friction_reference_speed_m_s,
        )?;
        positive(
            "drag_regularisation_speed_m_s",
            self.drag_regularisation_speed_m_s,
        )?;
        if let RadiationConfig::SubmergedCylinder {
            reference_angular_frequency_rad_s,
        } = self.radiation
        {
            positive(
                "radiation.reference_angular_frequency_rad_s",
                reference_angular_frequency_rad_s,
            )?;
        }
        Ok(())
    }
}
