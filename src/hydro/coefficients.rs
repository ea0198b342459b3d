//! Hydrodynamic coefficients of a circular hull section: added mass, drag (as functions of the
//! Keulegan–Carpenter number KC and the Reynolds number Rn, thesis eq. 2-60, 2-63), axial added
//! mass and skin friction.
//!
//! Flow parameters [thesis §2.4]: `Rn = U_m D/ν`, `KC = U_m T/D`, `β = Rn/KC = D²/(νT)`, with
//! U_m the amplitude of the relative velocity, T the period of the relative motion, D the
//! diameter and ν the kinematic viscosity.
//!
//! # Drag regimes and their boundary
//!
//! - **Attached** flow, smooth cylinder: the Stokes–Wang laminar boundary-layer result (Wang 1968,
//!   confirmed by Sarpkaya 1986 below the onset of instability), [`stokes_wang_drag`]. The
//!   boundary is the one the thesis quotes from Anaturk (1991): the boundary layer of a smooth
//!   cylinder stays attached for **KC < 1 and β below 10³–10⁴**; this crate takes the defaults
//!   `KC < 1`, `β < 10⁴` ([`crate::hydro::DragConfig`] makes both adjustable).
//! - **Separated** flow: the DNV-RP-C205 (2010, §6.7.2) design fit for a cylinder in
//!   oscillatory flow, `C_d = C_DS ψ(KC)`, with C_DS the steady-flow drag coefficient
//!   (0.65 for a smooth cylinder at post-critical Rn, DNV; Roshko 1961 measured 0.7 above
//!   Rn = 3.5·10⁶) and the wake amplification factor ψ(KC) of [`wake_amplification`]
//!   (*verify* against the original). Beyond KC = 12, where DNV gives only a graph tending to the
//!   steady-flow value, ψ is held at its KC = 12 value \[ours\]; hull whipping never comes near
//!   KC = 12 (it would need relative amplitudes of about 2D).
//!
//! The Stokes–Wang drag force is linear in the velocity (C_d ∝ 1/KC), so in the attached regime
//! the model applies it as the equivalent linear damping per unit length
//! `c = 2π² ρ D² g(β)/T` ([`stokes_wang_damping`]), whose Fourier-averaged (Morison-fit) drag
//! coefficient is exactly the Stokes–Wang C_d at every amplitude; it is finite at KC = 0.

use crate::error::InvalidField;
use std::f64::consts::PI;

/// The bracket `g(β) = (πβ)^−½ + (πβ)^−1 − ¼(πβ)^−3/2` of the Stokes–Wang drag, dimensionless.
pub fn stokes_wang_bracket(beta: f64) -> f64 {
    let pb = PI * beta;
    pb.powf(-0.5) + 1.0 / pb - 0.25 * pb.powf(-1.5)
}

/// Stokes–Wang drag coefficient of a smooth circular cylinder in attached oscillatory flow
/// (Wang 1968; Sarpkaya 1986): `C_d = (3π³/(2 KC)) g(β)`, dimensionless.
/// `kc` (> 0) and `beta` (> 0) are dimensionless.
pub fn stokes_wang_drag(kc: f64, beta: f64) -> f64 {
    3.0 * PI.powi(3) / (2.0 * kc) * stokes_wang_bracket(beta)
}

/// Stokes–Wang inertia coefficient `C_m = 2 + 4(πβ)^−½ + (πβ)^−3/2`, dimensionless. Reported
/// only: the model keeps its added-mass coefficient constant so the mass matrix does not change
/// with the flow history.
pub fn stokes_wang_inertia(beta: f64) -> f64 {
    let pb = PI * beta;
    2.0 + 4.0 * pb.powf(-0.5) + pb.powf(-1.5)
}

/// The linear damping per unit length equivalent to the Stokes–Wang drag,
/// `c = 2π² ρ D² g(β)/T`, N·s/m² (`density` kg/m³, `diameter` m, `period` s): the linear force
/// `c·w` has the Morison-fit drag coefficient `C_d = 3πc/(4ρDU_m)` = [`stokes_wang_drag`].
pub fn stokes_wang_damping(density: f64, diameter: f64, period: f64, beta: f64) -> f64 {
    2.0 * PI * PI * density * diameter * diameter * stokes_wang_bracket(beta) / period
}

/// DNV-RP-C205 wake amplification factor ψ(KC) for a cylinder in oscillatory flow, with
/// `C_π = 1.50 − 0.024 (12/C_DS − 10)`:
///
/// ```text
/// ψ = C_π − 1 − 2 (KC − 0.75)     KC ≤ 0.75
/// ψ = C_π − 1                      0.75 < KC < 2
/// ψ = C_π + 0.10 (KC − 12)         2 ≤ KC < 12
/// ψ = C_π                          KC ≥ 12   [ours: held at the KC = 12 value]
/// ```
///
/// `kc` ≥ 0 and `steady_drag` (C_DS > 0) dimensionless.
pub fn wake_amplification(kc: f64, steady_drag: f64) -> f64 {
    let c_pi = 1.50 - 0.024 * (12.0 / steady_drag - 10.0);
    if kc <= 0.75 {
        c_pi - 1.0 - 2.0 * (kc - 0.75)
    } else if kc < 2.0 {
        c_pi - 1.0
    } else if kc < 12.0 {
        c_pi + 0.10 * (kc - 12.0)
    } else {
        c_pi
    }
}

/// Separated-flow drag coefficient `C_d = C_DS ψ(KC)` (DNV-RP-C205 §6.7.2), dimensionless.
pub fn separated_drag(kc: f64, steady_drag: f64) -> f64 {
    steady_drag * wake_amplification(kc, steady_drag)
}

/// The flow regime of a strip.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FlowRegime {
    /// Attached laminar boundary layer: Stokes–Wang.
    Attached,
    /// Separated flow: DNV wake-amplified drag.
    Separated,
}

/// The regime at `kc`, `beta`: attached when `kc < attached_max_kc` **and**
/// `beta < attached_max_beta` (thesis §2.4.2 after Anaturk 1991), separated otherwise.
pub fn flow_regime(kc: f64, beta: f64, attached_max_kc: f64, attached_max_beta: f64) -> FlowRegime {
    if kc < attached_max_kc && beta < attached_max_beta {
        FlowRegime::Attached
    } else {
        FlowRegime::Separated
    }
}

/// The Lewis 3-D added-mass reduction factor for the 2-node vertical mode against the hull's
/// length-to-beam ratio (physics.md §6, *verify*): L/B 5…15.
pub const LEWIS_J2_TABLE: [(f64, f64); 11] = [
    (5.0, 0.700),
    (6.0, 0.752),
    (7.0, 0.787),
    (8.0, 0.818),
    (9.0, 0.840),
    (10.0, 0.858),
    (11.0, 0.872),
    (12.0, 0.887),
    (13.0, 0.900),
    (14.0, 0.910),
    (15.0, 0.919),
];

/// J₂(L/B) linearly interpolated in [`LEWIS_J2_TABLE`], dimensionless. Refuses an L/B outside
/// the table (5…15) rather than extrapolating.
pub fn lewis_j_factor(length_over_beam: f64) -> Result<f64, InvalidField> {
    let (lo, hi) = (
        LEWIS_J2_TABLE[0].0,
        LEWIS_J2_TABLE[LEWIS_J2_TABLE.len() - 1].0,
    );
    if !(lo..=hi).contains(&length_over_beam) {
        return Err(InvalidField::new(
            "length_over_beam",
            length_over_beam,
            format!("the Lewis J-factor table covers L/B = {lo}…{hi} only"),
        ));
    }
    for pair in LEWIS_J2_TABLE.windows(2) {
        let ((x0, y0), (x1, y1)) = (pair[0], pair[1]);
        if length_over_beam <= x1 {
            return Ok(y0 + (y1 - y0) * (length_over_beam - x0) / (x1 - x0));
        }
    }
    Ok(LEWIS_J2_TABLE[LEWIS_J2_TABLE.len() - 1].1)
}

/// Lamb's longitudinal added-mass coefficient k₁ of a prolate spheroid of length-to-diameter
/// ratio `length_over_diameter` (> 1), dimensionless (Lamb, *Hydrodynamics* §373):
/// `e = √(1 − (D/L)²)`, `α₀ = (2(1−e²)/e³)(½ ln((1+e)/(1−e)) − e)`, `k₁ = α₀/(2 − α₀)`.
/// L/D = 5, 8, 10 give 0.059, 0.029, 0.021. Used as the axial added mass per unit length
/// `k₁ ρA` of a hull of that slenderness.
pub fn lamb_axial_added_mass(length_over_diameter: f64) -> f64 {
    let e = (1.0 - (1.0 / length_over_diameter).powi(2)).sqrt();
    let alpha0 = 2.0 * (1.0 - e * e) / e.powi(3) * (0.5 * ((1.0 + e) / (1.0 - e)).ln() - e);
    alpha0 / (2.0 - alpha0)
}

/// ITTC-1957 model–ship correlation line `C_f = 0.075/(log₁₀ Rn − 2)²`, dimensionless, for a
/// Reynolds number `reynolds` (> 100) based on the hull length.
pub fn ittc57_friction(reynolds: f64) -> f64 {
    0.075 / (reynolds.log10() - 2.0).powi(2)
}
