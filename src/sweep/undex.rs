//! The parameters UNDEX users think in, and the factors reported per point.
//!
//! Derived parameters (set instead of absolute charge coordinates):
//! - `undex.standoff_below_keel_m`: vertical distance from the keel (the bottom of the largest
//!   section, `hull_axis_depth_m + r_max`) down to the charge, m; sets `bubble.depth_m`.
//! - `undex.horizontal_offset_m`: athwartships distance of the charge from the hull's centre
//!   plane, m; sets `bubble.y_m`.
//!
//! Factors, with W the TNT-equivalent charge mass (bubble equivalence, kg) and R the slant
//! stand-off from the charge to the nearest point of the hull envelope (a cylinder of the
//! largest section radius around the axis segment), m:
//! - hull shock factor `HSF = √W / R` [Keil 1961, "The response of ships to underwater
//!   explosions", Trans. SNAME 69; Reid 1996, DSTO-GD-0109 eq. 3],
//! - keel shock factor `KSF = √W (1 + sin θ) / (2R)`, θ the angle of the line from the charge
//!   to the hull axis below the horizontal (θ = 90° directly below) [Keil 1961; Reid 1996
//!   eq. 2]; both in kg^½/m (multiply by 0.45257 for the imperial lb^½/ft values),
//! - the first bubble period `T₁ = K₅ W^(1/3)/(D + 10.06)^(5/6)` by similitude
//!   ([`crate::bubble::similitude`]) and its ratio to the wet 2-node period,
//!   `T₁ · f₂` (whipping is strongest near 1: Hicks 1986, "Explosion induced hull whipping",
//!   in *Advances in Marine Structures*, Elsevier). This ratio is what the table calls the
//!   whipping factor; there is no single published "whipping factor" formula.

use crate::config::RunConfig;

/// Derived parameter: stand-off below the keel, m.
pub const STANDOFF_BELOW_KEEL: &str = "undex.standoff_below_keel_m";
/// Derived parameter: horizontal offset from the centre plane, m.
pub const HORIZONTAL_OFFSET: &str = "undex.horizontal_offset_m";
/// Shock-factor conversion from kg^½/m to lb^½/ft: √(1/0.45359237) · 0.3048.
pub const SHOCK_FACTOR_SI_TO_IMPERIAL: f64 = 0.452_566_175_959_407_9;

/// Is `path` a derived parameter?
pub fn is_derived(path: &str) -> bool {
    path == STANDOFF_BELOW_KEEL || path == HORIZONTAL_OFFSET
}

/// The hull envelope of a config (axis depth and largest section radius, m), if it has an
/// `[environment]`.
pub fn envelope_of(config: &RunConfig) -> Result<Option<crate::bubble::HullEnvelope>, String> {
    let Some(env) = &config.environment else {
        return Ok(None);
    };
    let hull = config.hull.build().map_err(|e| e.to_string())?;
    Ok(Some(crate::scenario::hull_envelope(
        &hull,
        env.hull_axis_depth_m,
    )))
}

/// The charge depth (m) for a stand-off below the keel (m).
pub fn depth_for_standoff(envelope: &crate::bubble::HullEnvelope, standoff_m: f64) -> f64 {
    envelope.axis_depth_m + envelope.radius_m + standoff_m
}

/// The UNDEX numbers of one point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UndexFactors {
    /// TNT-equivalent charge mass (bubble period equivalence), kg.
    pub tnt_equivalent_mass_kg: f64,
    /// Charge depth below the free surface, m.
    pub charge_depth_m: f64,
    /// Vertical distance from the keel down to the charge, m (negative: above the keel).
    pub standoff_below_keel_m: f64,
    /// Slant distance from the charge to the hull envelope, m.
    pub slant_standoff_m: f64,
    /// Angle of the charge–axis line below the horizontal, degrees.
    pub attack_angle_deg: f64,
    /// Hull shock factor √W/R, kg^½/m.
    pub hull_shock_factor: f64,
    /// Keel shock factor √W(1+sin θ)/(2R), kg^½/m.
    pub keel_shock_factor: f64,
    /// First bubble period by similitude, s.
    pub bubble_period_s: f64,
    /// Maximum bubble radius of the first pulse by similitude, m.
    pub bubble_max_radius_m: f64,
}

/// The factors of a config with a bubble and an environment (None otherwise).
pub fn factors(config: &RunConfig) -> Result<Option<UndexFactors>, String> {
    let (Some(bubble), Some(envelope)) = (&config.bubble, envelope_of(config)?) else {
        return Ok(None);
    };
    let charge = bubble.resolve_charge().map_err(|e| e.to_string())?;
    let w = charge.tnt_equivalent_mass_kg(bubble.mass_kg);
    let position = bubble.charge_position_m();
    let to_axis = envelope.distance_to_axis_m(position);
    let slant = to_axis - envelope.radius_m;
    let below_axis = bubble.depth_m - envelope.axis_depth_m;
    let sin_theta = if to_axis > 0.0 {
        below_axis / to_axis
    } else {
        1.0
    };
    let similitude = charge.similitude.evaluate(bubble.mass_kg, bubble.depth_m);
    Ok(Some(UndexFactors {
        tnt_equivalent_mass_kg: w,
        charge_depth_m: bubble.depth_m,
        standoff_below_keel_m: below_axis - envelope.radius_m,
        slant_standoff_m: slant,
        attack_angle_deg: sin_theta.clamp(-1.0, 1.0).asin().to_degrees(),
        hull_shock_factor: w.sqrt() / slant,
        keel_shock_factor: w.sqrt() * (1.0 + sin_theta) / (2.0 * slant),
        bubble_period_s: similitude.period_s,
        bubble_max_radius_m: similitude.max_radius_m,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config(depth: f64, y: f64) -> RunConfig {
        RunConfig::from_toml(
            &format!(
                "[hull]\npreset = \"default_submarine\"\n[environment]\nhull_axis_depth_m = 50.0\n\
                 [hydro]\n[bubble]\ncharge = \"TNT\"\nmass_kg = 100.0\ndepth_m = {depth}\nx_m = 35.0\ny_m = {y}\n"
            ),
            "test",
        )
        .unwrap()
    }

    #[test]
    fn shock_factors_follow_keil() {
        let env = envelope_of(&config(80.0, 0.0)).unwrap().unwrap();
        let depth = depth_for_standoff(&env, 20.0);
        let f = factors(&config(depth, 0.0)).unwrap().unwrap();
        // directly below: R = stand-off, θ = 90°, KSF = HSF = √W/R
        assert!((f.slant_standoff_m - 20.0).abs() < 1e-12);
        assert!((f.standoff_below_keel_m - 20.0).abs() < 1e-12);
        assert!((f.attack_angle_deg - 90.0).abs() < 1e-9);
        assert!((f.hull_shock_factor - 10.0 / 20.0).abs() < 1e-12);
        assert!((f.keel_shock_factor - f.hull_shock_factor).abs() < 1e-12);
        // beside the axis, level with it: θ = 0, KSF = HSF/2
        let g = factors(&config(50.0, env.radius_m + 20.0))
            .unwrap()
            .unwrap();
        assert!((g.slant_standoff_m - 20.0).abs() < 1e-12);
        assert!(g.attack_angle_deg.abs() < 1e-9);
        assert!((g.keel_shock_factor - 0.5 * g.hull_shock_factor).abs() < 1e-12);
        // similitude period: 2.064 · 100^(1/3) / (depth + 10.06)^(5/6)
        let t = 2.064 * 100f64.cbrt() / (depth + 10.06f64).powf(5.0 / 6.0);
        assert!((f.bubble_period_s - t).abs() < 1e-12);
        // the imperial conversion constant
        let c = (1.0 / crate::bubble::similitude::KG_PER_LB).sqrt()
            * crate::bubble::similitude::M_PER_FT;
        assert!((c - SHOCK_FACTOR_SI_TO_IMPERIAL).abs() < 1e-7);
    }
}
