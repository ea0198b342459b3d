//! Hull stations: the section properties the beam is built from.

use crate::error::{require_finite, require_non_negative, require_positive, ConfigError};

/// Section properties at one hull station. Element properties are the mean of the element's two
/// end stations.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Position along the hull axis, m, increasing forward (stern to bow).
    pub x_m: f64,
    /// Young's modulus E, Pa.
    pub youngs_modulus_pa: f64,
    /// Shear modulus G, Pa.
    pub shear_modulus_pa: f64,
    /// Cross-section (structural) area A, m².
    pub area_m2: f64,
    /// Second moment of area about y, I_y (vertical bending), m⁴.
    pub second_moment_y_m4: f64,
    /// Second moment of area about z, I_z (lateral bending), m⁴.
    pub second_moment_z_m4: f64,
    /// Torsion constant J, m⁴.
    pub torsion_constant_m4: f64,
    /// Effective shear area for shear along y (κA), m² (Timoshenko only). Default A/2 (thin tube).
    #[serde(default)]
    pub shear_area_y_m2: Option<f64>,
    /// Effective shear area for shear along z (κA), m² (Timoshenko only). Default A/2 (thin tube).
    #[serde(default)]
    pub shear_area_z_m2: Option<f64>,
    /// Mass per unit length including outfit, ballast and entrained water, kg/m.
    pub mass_per_length_kg_per_m: f64,
    /// Polar mass moment of inertia per unit length about the axis, kg·m²/m.
    pub polar_inertia_per_length_kg_m: f64,
    /// Rotary mass inertia per unit length of the section about y (the rotation θy of vertical
    /// bending), kg·m²/m. Default half the polar inertia, exact for any axisymmetric mass
    /// distribution (i_y + i_z = i_p, i_y = i_z). Zero removes rotary inertia from that plane.
    #[serde(default)]
    pub rotary_inertia_y_per_length_kg_m: Option<f64>,
    /// Rotary mass inertia per unit length about z (the rotation θz of lateral bending),
    /// kg·m²/m. Default half the polar inertia.
    #[serde(default)]
    pub rotary_inertia_z_per_length_kg_m: Option<f64>,
    /// Outer (hydrodynamic) diameter of the hull envelope, m.
    pub outer_diameter_m: f64,
}

impl Station {
    /// Effective shear area along y, m².
    pub fn shear_area_y(&self) -> f64 {
        self.shear_area_y_m2.unwrap_or(0.5 * self.area_m2)
    }

    /// Effective shear area along z, m².
    pub fn shear_area_z(&self) -> f64 {
        self.shear_area_z_m2.unwrap_or(0.5 * self.area_m2)
    }

    /// Rotary inertia per length about y (vertical bending), kg·m²/m.
    pub fn rotary_inertia_y(&self) -> f64 {
        self.rotary_inertia_y_per_length_kg_m
            .unwrap_or(0.5 * self.polar_inertia_per_length_kg_m)
    }

    /// Rotary inertia per length about z (lateral bending), kg·m²/m.
    pub fn rotary_inertia_z(&self) -> f64 {
        self.rotary_inertia_z_per_length_kg_m
            .unwrap_or(0.5 * self.polar_inertia_per_length_kg_m)
    }

    /// Checks every property; `field` is the station's path (`hull.stations[3]`).
    pub fn validate(&self, field: &str) -> Result<(), ConfigError> {
        require_finite(&format!("{field}.x_m"), self.x_m)?;
        let positive = [
            ("youngs_modulus_pa", self.youngs_modulus_pa),
            ("shear_modulus_pa", self.shear_modulus_pa),
            ("area_m2", self.area_m2),
            ("second_moment_y_m4", self.second_moment_y_m4),
            ("second_moment_z_m4", self.second_moment_z_m4),
            ("torsion_constant_m4", self.torsion_constant_m4),
            ("mass_per_length_kg_per_m", self.mass_per_length_kg_per_m),
            (
                "polar_inertia_per_length_kg_m",
                self.polar_inertia_per_length_kg_m,
            ),
            ("outer_diameter_m", self.outer_diameter_m),
        ];
        for (name, value) in positive {
            require_positive(&format!("{field}.{name}"), value)?;
        }
        if let Some(a) = self.shear_area_y_m2 {
            require_positive(&format!("{field}.shear_area_y_m2"), a)?;
        }
        if let Some(a) = self.shear_area_z_m2 {
            require_positive(&format!("{field}.shear_area_z_m2"), a)?;
        }
        for (name, value) in [
            (
                "rotary_inertia_y_per_length_kg_m",
                self.rotary_inertia_y_per_length_kg_m,
            ),
            (
                "rotary_inertia_z_per_length_kg_m",
                self.rotary_inertia_z_per_length_kg_m,
            ),
        ] {
            if let Some(i) = value {
                require_non_negative(&format!("{field}.{name}"), i)?;
            }
        }
        Ok(())
    }

    /// The mean of two stations (element properties), at the mid position.
    pub fn mean(a: &Station, b: &Station) -> Station {
        let m = |p: f64, q: f64| 0.5 * (p + q);
        Station {
            x_m: m(a.x_m, b.x_m),
            youngs_modulus_pa: m(a.youngs_modulus_pa, b.youngs_modulus_pa),
            shear_modulus_pa: m(a.shear_modulus_pa, b.shear_modulus_pa),
            area_m2: m(a.area_m2, b.area_m2),
            second_moment_y_m4: m(a.second_moment_y_m4, b.second_moment_y_m4),
            second_moment_z_m4: m(a.second_moment_z_m4, b.second_moment_z_m4),
            torsion_constant_m4: m(a.torsion_constant_m4, b.torsion_constant_m4),
            shear_area_y_m2: Some(m(a.shear_area_y(), b.shear_area_y())),
            shear_area_z_m2: Some(m(a.shear_area_z(), b.shear_area_z())),
            mass_per_length_kg_per_m: m(a.mass_per_length_kg_per_m, b.mass_per_length_kg_per_m),
            polar_inertia_per_length_kg_m: m(
                a.polar_inertia_per_length_kg_m,
                b.polar_inertia_per_length_kg_m,
            ),
            rotary_inertia_y_per_length_kg_m: Some(m(a.rotary_inertia_y(), b.rotary_inertia_y())),
            rotary_inertia_z_per_length_kg_m: Some(m(a.rotary_inertia_z(), b.rotary_inertia_z())),
            outer_diameter_m: m(a.outer_diameter_m, b.outer_diameter_m),
        }
    }
}
