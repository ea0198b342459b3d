//! A rectangular liquid tank: its inside geometry, the liquid in it, and whether it fits inside
//! the pressure-hull section where it is placed.

use super::{format_vector, require_finite, require_positive, InvalidField};

/// Inside geometry of a rectangular tank and its liquid.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectangularTank {
    /// Inside length `a` along the tank's first horizontal axis, m (> 0).
    pub length_m: f64,
    /// Inside breadth `b` along the tank's second horizontal axis, m (> 0).
    pub breadth_m: f64,
    /// Inside height, m (> 0, ≥ the liquid depth).
    pub height_m: f64,
    /// Liquid depth `h` at rest, m (> 0).
    pub liquid_depth_m: f64,
    /// Liquid density, kg/m³ (> 0). Default 1000 (fresh water) in configurations.
    #[serde(default = "default_density")]
    pub liquid_density_kg_m3: f64,
}

pub(crate) fn default_density() -> f64 {
    1000.0
}

impl RectangularTank {
    /// Refuses non-positive or non-finite dimensions and density, and liquid deeper than the
    /// tank; errors name the field of the tank.
    pub fn validate(&self) -> Result<(), InvalidField> {
        require_positive("length_m", self.length_m)?;
        require_positive("breadth_m", self.breadth_m)?;
        require_positive("height_m", self.height_m)?;
        require_positive("liquid_depth_m", self.liquid_depth_m)?;
        require_positive("liquid_density_kg_m3", self.liquid_density_kg_m3)?;
        if self.liquid_depth_m > self.height_m {
            return Err(InvalidField::new(
                "liquid_depth_m",
                self.liquid_depth_m,
                format!(
                    "the liquid is deeper than the tank (inside height {} m)",
                    self.height_m
                ),
            ));
        }
        // the sloshing modes are those of a free surface: a full tank has none (its liquid
        // moves with the hull), and the model would slosh it against its own roof
        if self.liquid_depth_m == self.height_m {
            return Err(InvalidField::new(
                "liquid_depth_m",
                self.liquid_depth_m,
                format!(
                    "the liquid fills the tank (inside height {} m): a full tank has no free \
                     surface and does not slosh; give a depth below the height, or the \
                     liquid's mass as a rigid mass on the hull",
                    self.height_m
                ),
            ));
        }
        Ok(())
    }

    /// Liquid mass `M_l = ρ a b h`, kg.
    pub fn liquid_mass_kg(&self) -> f64 {
        self.liquid_density_kg_m3 * self.length_m * self.breadth_m * self.liquid_depth_m
    }

    /// The eight inside corners of the tank, placed with the centre of its bottom at
    /// `bottom_centre_arm_m` (m, from the beam axis, hull axes) and its length axis at
    /// `heading_rad` from the hull's x axis towards y (rotation about z).
    pub fn corners(&self, bottom_centre_arm_m: [f64; 3], heading_rad: f64) -> [[f64; 3]; 8] {
        let (s, c) = heading_rad.sin_cos();
        let along = [c, s, 0.0];
        let across = [-s, c, 0.0];
        let mut out = [[0.0; 3]; 8];
        let mut k = 0;
        for i in [-0.5, 0.5] {
            for j in [-0.5, 0.5] {
                for up in [0.0, self.height_m] {
                    for d in 0..3 {
                        out[k][d] = bottom_centre_arm_m[d]
                            + i * self.length_m * along[d]
                            + j * self.breadth_m * across[d];
                    }
                    out[k][2] += up;
                    k += 1;
                }
            }
        }
        out
    }

    /// Refuses a placement whose inside corners are not all within the circular hull section of
    /// radius `section_radius_m` (m) about the beam axis (the `y`–`z` plane; the axial extent is
    /// not checked).
    pub fn check_fits_section(
        &self,
        bottom_centre_arm_m: [f64; 3],
        heading_rad: f64,
        section_radius_m: f64,
    ) -> Result<(), InvalidField> {
        require_positive("section_radius_m", section_radius_m)?;
        require_finite("heading_rad", heading_rad)?;
        if bottom_centre_arm_m.iter().any(|c| !c.is_finite()) {
            return Err(InvalidField::new(
                "bottom_centre_arm_m",
                format_vector(bottom_centre_arm_m),
                "must be finite",
            ));
        }
        let worst = self
            .corners(bottom_centre_arm_m, heading_rad)
            .into_iter()
            .map(|p| (p, p[1].hypot(p[2])))
            .fold(
                ([0.0; 3], 0.0f64),
                |acc, x| if x.1 > acc.1 { x } else { acc },
            );
        if worst.1 > section_radius_m {
            return Err(InvalidField::new(
                "bottom_centre_arm_m",
                format_vector(bottom_centre_arm_m),
                format!(
                    "the tank does not fit inside the hull section: its corner at (y, z) = \
                     ({:.4}, {:.4}) m is {:.4} m from the axis, outside the section radius \
                     {section_radius_m} m",
                    worst.0[1], worst.0[2], worst.1
                ),
            ));
        }
        Ok(())
    }
}
