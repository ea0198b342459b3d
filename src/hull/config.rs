//! The hull section of a run config (TOML).
//!
//! Exactly one of `preset`, `uniform` or `stations` describes the hull:
//!
//! ```toml
//! [hull]
//! preset = "default_submarine"        # the embedded default
//! beam_theory = "timoshenko"          # or "euler_bernoulli"
//! mass = "consistent"                 # or "consistent_translational", "lumped"
//! ```

use super::default_submarine;
use super::element::{BeamTheory, MassFormulation};
use super::model::Hull;
use super::station::Station;
use crate::error::{require_positive, ConfigError};

/// Named embedded hulls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HullPreset {
    /// The embedded default submarine (see [`default_submarine`]).
    DefaultSubmarine,
}

/// A uniform hull given by one set of properties and a number of equal elements.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniformHull {
    /// Length, m.
    pub length_m: f64,
    /// Number of equal elements (stations = elements + 1). Default 19.
    #[serde(default = "default_elements")]
    pub elements: usize,
    /// Young's modulus, Pa.
    pub youngs_modulus_pa: f64,
    /// Shear modulus, Pa.
    pub shear_modulus_pa: f64,
    /// Area, m².
    pub area_m2: f64,
    /// I_y, m⁴.
    pub second_moment_y_m4: f64,
    /// I_z, m⁴.
    pub second_moment_z_m4: f64,
    /// J, m⁴.
    pub torsion_constant_m4: f64,
    /// κA along y, m² (default A/2).
    #[serde(default)]
    pub shear_area_y_m2: Option<f64>,
    /// κA along z, m² (default A/2).
    #[serde(default)]
    pub shear_area_z_m2: Option<f64>,
    /// Mass per length, kg/m.
    pub mass_per_length_kg_per_m: f64,
    /// Polar mass inertia per length, kg·m²/m.
    pub polar_inertia_per_length_kg_m: f64,
    /// Rotary inertia per length about y (vertical bending), kg·m²/m (default i_p/2).
    #[serde(default)]
    pub rotary_inertia_y_per_length_kg_m: Option<f64>,
    /// Rotary inertia per length about z (lateral bending), kg·m²/m (default i_p/2).
    #[serde(default)]
    pub rotary_inertia_z_per_length_kg_m: Option<f64>,
    /// Outer diameter, m.
    pub outer_diameter_m: f64,
}

fn default_elements() -> usize {
    19
}

/// The `[hull]` table.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullConfig {
    /// An embedded hull.
    #[serde(default)]
    pub preset: Option<HullPreset>,
    /// A uniform hull.
    #[serde(default)]
    pub uniform: Option<UniformHull>,
    /// Stations, stern to bow.
    #[serde(default)]
    pub stations: Option<Vec<Station>>,
    /// Bending theory. Default `timoshenko`.
    #[serde(default)]
    pub beam_theory: BeamTheory,
    /// Mass matrix. Default `consistent` (with the sections' rotary inertia in bending).
    #[serde(default)]
    pub mass: MassFormulation,
}

impl HullConfig {
    /// The embedded default submarine.
    pub fn default_submarine() -> Self {
        Self {
            preset: Some(HullPreset::DefaultSubmarine),
            ..Default::default()
        }
    }

    /// The stations this config describes.
    pub fn resolve_stations(&self) -> Result<Vec<Station>, ConfigError> {
        let given = [
            self.preset.is_some(),
            self.uniform.is_some(),
            self.stations.is_some(),
        ]
        .iter()
        .filter(|&&b| b)
        .count();
        if given != 1 {
            return Err(ConfigError::invalid(
                "hull",
                format!("{given} descriptions"),
                "give exactly one of `preset`, `uniform` or `stations`",
            ));
        }
        if let Some(HullPreset::DefaultSubmarine) = self.preset {
            return Ok(default_submarine::stations());
        }
        if let Some(u) = &self.uniform {
            require_positive("hull.uniform.length_m", u.length_m)?;
            if u.elements < 1 {
                return Err(ConfigError::invalid(
                    "hull.uniform.elements",
                    u.elements,
                    "a beam needs at least one element (two stations)",
                ));
            }
            let stations: Vec<Station> = (0..=u.elements)
                .map(|i| Station {
                    x_m: u.length_m * i as f64 / u.elements as f64,
                    youngs_modulus_pa: u.youngs_modulus_pa,
                    shear_modulus_pa: u.shear_modulus_pa,
                    area_m2: u.area_m2,
                    second_moment_y_m4: u.second_moment_y_m4,
                    second_moment_z_m4: u.second_moment_z_m4,
                    torsion_constant_m4: u.torsion_constant_m4,
                    shear_area_y_m2: u.shear_area_y_m2,
                    shear_area_z_m2: u.shear_area_z_m2,
                    mass_per_length_kg_per_m: u.mass_per_length_kg_per_m,
                    polar_inertia_per_length_kg_m: u.polar_inertia_per_length_kg_m,
                    rotary_inertia_y_per_length_kg_m: u.rotary_inertia_y_per_length_kg_m,
                    rotary_inertia_z_per_length_kg_m: u.rotary_inertia_z_per_length_kg_m,
                    outer_diameter_m: u.outer_diameter_m,
                })
                .collect();
            // the properties are the uniform table's: name its fields in errors
            stations[0].validate("hull.uniform")?;
            return Ok(stations);
        }
        Ok(self.stations.clone().unwrap_or_default())
    }

    /// Builds the hull.
    pub fn build(&self) -> Result<Hull, ConfigError> {
        let stations = self.resolve_stations()?;
        Hull::new(stations, self.beam_theory, self.mass)
    }
}
