//! The embedded default submarine: a generic conventional (diesel–electric) submarine hull.
//!
//! Where the numbers come from:
//! - **Dimensions**: 70 m length overall, 7.0 m pressure-hull diameter — the size class of
//!   conventional submarines such as the Collins class (77.4 m × 7.8 m), the Type 214
//!   (65 m × 6.3 m) or the Sōryū class (84 m × 9.1 m) (public figures, Jane's Fighting Ships).
//!   Stations follow the ship-design convention of equal intervals: 20 stations, 19 elements of
//!   70/19 m.
//! - **Form**: a parallel middle body from 20 m to 60 m (from the stern), an elliptical bow over
//!   the forward 10 m and a parabolic tail cone over the aft 20 m — the classic body-of-revolution
//!   "Albacore"/Series 58 family layout (Gertler 1950, DTMB report C-297). The ends are truncated
//!   at 1.0 m (bow: sonar dome) and 0.8 m (stern: propeller hub) radius so that no station has a
//!   zero section.
//! - **Structure**: the pressure hull is a ring-stiffened steel cylinder (HY-80: E = 207 GPa,
//!   ν = 0.3, G = E/(2(1+ν)) = 79.6 GPa). Its longitudinal bending stiffness is that of a thin
//!   tube of *equivalent* thickness t_eq = 22 mm: A = 2πRt, I = πR³t, J = 2πR³t, shear area κA
//!   with κ = ½ (thin tube). Ring frames add little to longitudinal bending stiffness, and a
//!   35 mm shell is only partly effective (openings, hatches, shear lag, and the free-flooding
//!   light structure around the tapered ends), so t_eq ≈ 0.63 × 35 mm. **t_eq is the one tuned
//!   number**: it is chosen so that the dry 2-node vertical frequency lands in the 3–4 Hz range
//!   asked of the default (typical submarines 2–5 Hz, physics.md §2). In the bow and tail cones
//!   the same equivalent shell follows the envelope radius.
//! - **Mass**: neutrally buoyant and trimmed: the mass per length equals the displaced seawater
//!   per length, ρ π R(x)² with ρ = 1025 kg/m³ — so the total mass equals the displacement
//!   (≈ 2 400 t) and the centre of mass lies under the centre of buoyancy. Polar mass inertia
//!   per length m R²/2 (mass spread over the section like a solid cylinder), so the bending
//!   rotary inertia per length is m R²/4 (the default, half the polar inertia).
//! - **Check**: the dry 2-node vertical frequency comes out at 3.506 Hz (Timoshenko, consistent
//!   mass with rotary inertia; 3.552 Hz for the shear-only beam without rotary inertia, the
//!   default before issue 10), wet (C_a = 1) 2.495 Hz. A test pins it to the 3–4 Hz band.

use super::station::Station;

/// Seawater density used for neutral buoyancy, kg/m³.
pub const SEAWATER_DENSITY: f64 = 1025.0;
/// Length overall, m.
pub const LENGTH_M: f64 = 70.0;
/// Pressure-hull (and envelope) radius of the parallel middle body, m.
pub const RADIUS_M: f64 = 3.5;
/// Equivalent shell thickness, m.
pub const EQUIVALENT_THICKNESS_M: f64 = 0.022;
/// Young's modulus of HY-80, Pa.
pub const YOUNGS_MODULUS_PA: f64 = 207e9;
/// Poisson's ratio of steel.
pub const POISSON_RATIO: f64 = 0.3;
/// Number of stations.
pub const STATIONS: usize = 20;

/// Envelope radius at `x` (m from the stern), m.
pub fn radius_at(x: f64) -> f64 {
    let tail = 20.0;
    let bow = 10.0;
    let stern_tip = 0.8;
    let bow_tip = 1.0;
    if x < tail {
        let s = (tail - x) / tail; // 1 at the stern, 0 at the start of the parallel body
        stern_tip + (RADIUS_M - stern_tip) * (1.0 - s * s)
    } else if x > LENGTH_M - bow {
        let s = (x - (LENGTH_M - bow)) / bow; // 0 .. 1 at the bow
        (RADIUS_M * (1.0 - s * s).max(0.0).sqrt()).max(bow_tip)
    } else {
        RADIUS_M
    }
}

/// The default submarine's stations.
pub fn stations() -> Vec<Station> {
    let g = YOUNGS_MODULUS_PA / (2.0 * (1.0 + POISSON_RATIO));
    let t = EQUIVALENT_THICKNESS_M;
    (0..STATIONS)
        .map(|i| {
            let x = LENGTH_M * i as f64 / (STATIONS - 1) as f64;
            let r = radius_at(x);
            let area = 2.0 * std::f64::consts::PI * r * t;
            let i_bend = std::f64::consts::PI * r.powi(3) * t;
            let m = SEAWATER_DENSITY * std::f64::consts::PI * r * r;
            Station {
                x_m: x,
                youngs_modulus_pa: YOUNGS_MODULUS_PA,
                shear_modulus_pa: g,
                area_m2: area,
                second_moment_y_m4: i_bend,
                second_moment_z_m4: i_bend,
                torsion_constant_m4: 2.0 * i_bend,
                shear_area_y_m2: Some(0.5 * area),
                shear_area_z_m2: Some(0.5 * area),
                mass_per_length_kg_per_m: m,
                polar_inertia_per_length_kg_m: m * r * r / 2.0,
                // m R²/4 about each diameter (solid cylinder): half the polar inertia
                rotary_inertia_y_per_length_kg_m: None,
                rotary_inertia_z_per_length_kg_m: None,
                outer_diameter_m: 2.0 * r,
            }
        })
        .collect()
}
