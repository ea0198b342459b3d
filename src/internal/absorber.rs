//! Den Hartog's optimally tuned vibration absorber (J. P. Den Hartog, *Mechanical Vibrations*,
//! 4th ed., 1956, §3.3) on one hull mode.
//!
//! An absorber of mass `m_d` on a primary of (modal) mass `M` and natural frequency `Ω`:
//! mass ratio `μ = m_d / M`, optimal frequency ratio `f = ω_d / Ω = 1/(1+μ)` (which makes the two
//! fixed points P, Q of the primary's frequency response equally high, `|X|/x_st = √(1 + 2/μ)`),
//! optimal damping `c/c_c = √(3μ / (8(1+μ)³))` with Den Hartog's critical damping
//! `c_c = 2 m_d Ω` taken with the *primary's* frequency (so the absorber's own damping ratio,
//! `c / (2 m_d ω_d)`, is `(1+μ)` times that).
//!
//! On a hull, `M` is the modal mass of the target mode at the attachment: with the mode shape
//! mass-normalised (`φᵀ M φ = 1`) and `φ_p = c·φ` its value at the attachment point along the
//! absorber's direction, the modal mass there is `1/φ_p²`.

use super::{require_positive, Attachment, InvalidField, SprungMass};
use std::f64::consts::PI;

/// An absorber design: the tuning and the resulting mount properties.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TunedAbsorberDesign {
    /// Absorber mass `m_d`, kg.
    pub absorber_mass_kg: f64,
    /// Modal mass of the target mode at the attachment `M`, kg.
    pub primary_modal_mass_kg: f64,
    /// Target mode's natural frequency `Ω/(2π)`, Hz.
    pub primary_frequency_hz: f64,
    /// Mass ratio `μ = m_d / M`, dimensionless.
    pub mass_ratio: f64,
    /// Optimal frequency ratio `f = 1/(1+μ)`, dimensionless.
    pub frequency_ratio: f64,
    /// Den Hartog's optimal damping `c / (2 m_d Ω) = √(3μ/(8(1+μ)³))`, dimensionless.
    pub den_hartog_damping_ratio: f64,
    /// Absorber natural frequency `f Ω / (2π)`, Hz.
    pub absorber_frequency_hz: f64,
    /// The absorber's own damping ratio `c / (2 m_d ω_d)`, dimensionless.
    pub absorber_damping_ratio: f64,
    /// Mount stiffness `m_d ω_d²`, N/m.
    pub stiffness_n_per_m: f64,
    /// Mount dashpot `2 (c/c_c) m_d Ω`, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Height of the fixed points P and Q of the primary's response over its static
    /// deflection, `√(1 + 2/μ)`, dimensionless.
    pub fixed_point_amplification: f64,
}

impl TunedAbsorberDesign {
    /// The optimal absorber of mass `absorber_mass_kg` (kg) on a primary of modal mass
    /// `primary_modal_mass_kg` (kg) and frequency `primary_frequency_hz` (Hz).
    /// Refused: any of them not positive.
    pub fn for_modal_mass(
        absorber_mass_kg: f64,
        primary_modal_mass_kg: f64,
        primary_frequency_hz: f64,
    ) -> Result<Self, InvalidField> {
        require_positive("absorber_mass_kg", absorber_mass_kg)?;
        require_positive("primary_modal_mass_kg", primary_modal_mass_kg)?;
        require_positive("primary_frequency_hz", primary_frequency_hz)?;
        let mu = absorber_mass_kg / primary_modal_mass_kg;
        let f = 1.0 / (1.0 + mu);
        let zeta = (3.0 * mu / (8.0 * (1.0 + mu).powi(3))).sqrt();
        let big_omega = 2.0 * PI * primary_frequency_hz;
        let omega_d = f * big_omega;
        Ok(Self {
            absorber_mass_kg,
            primary_modal_mass_kg,
            primary_frequency_hz,
            mass_ratio: mu,
            frequency_ratio: f,
            den_hartog_damping_ratio: zeta,
            absorber_frequency_hz: f * primary_frequency_hz,
            absorber_damping_ratio: zeta * (1.0 + mu),
            stiffness_n_per_m: absorber_mass_kg * omega_d * omega_d,
            damping_n_s_per_m: 2.0 * zeta * absorber_mass_kg * big_omega,
            fixed_point_amplification: (1.0 + 2.0 / mu).sqrt(),
        })
    }

    /// The optimal absorber on a hull mode of frequency `mode_frequency_hz` (Hz) whose
    /// mass-normalised shape has the value `mode_shape_value` at the attachment along the
    /// absorber's direction (1/√kg): modal mass `1/φ²`. Refused: a zero or non-finite shape value.
    pub fn for_mode_shape(
        absorber_mass_kg: f64,
        mode_frequency_hz: f64,
        mode_shape_value: f64,
    ) -> Result<Self, InvalidField> {
        if !mode_shape_value.is_finite() || mode_shape_value == 0.0 {
            return Err(InvalidField::new(
                "mode_shape_value",
                mode_shape_value,
                "the mode does not move the attachment (a node of the mode): no absorber can \
                 be tuned to it there",
            ));
        }
        Self::for_modal_mass(
            absorber_mass_kg,
            1.0 / (mode_shape_value * mode_shape_value),
            mode_frequency_hz,
        )
    }

    /// The sprung mass with this tuning at `attachment`.
    pub fn sprung_mass(
        &self,
        name: impl Into<String>,
        attachment: Attachment,
    ) -> Result<SprungMass, InvalidField> {
        SprungMass::new(
            name,
            attachment,
            self.absorber_mass_kg,
            self.stiffness_n_per_m,
            self.damping_n_s_per_m,
        )
    }

    /// The steady-state amplitude of an *undamped* primary (mass `M`, frequency `Ω`) carrying
    /// this absorber with dashpot `damping_n_s_per_m`, under a harmonic force of frequency
    /// `forcing_frequency_hz`, over the static deflection `F₀/(M Ω²)` (Den Hartog eq. 3.21):
    /// `|X|/x_st = |f² − g² + 2iζg| / |(1 − g²)(f² − g²) − μf²g² + 2iζg(1 − g² − μg²)|`,
    /// `g = ω/Ω`, `ζ = c/(2 m_d Ω)`. Dimensionless.
    pub fn primary_amplification(&self, damping_n_s_per_m: f64, forcing_frequency_hz: f64) -> f64 {
        let g = forcing_frequency_hz / self.primary_frequency_hz;
        let f = self.frequency_ratio;
        let mu = self.mass_ratio;
        let zeta = damping_n_s_per_m
            / (2.0 * self.absorber_mass_kg * 2.0 * PI * self.primary_frequency_hz);
        let (g2, f2) = (g * g, f * f);
        let num = ((f2 - g2).powi(2) + (2.0 * zeta * g).powi(2)).sqrt();
        let den_re = (1.0 - g2) * (f2 - g2) - mu * f2 * g2;
        let den_im = 2.0 * zeta * g * (1.0 - g2 - mu * g2);
        num / (den_re * den_re + den_im * den_im).sqrt()
    }

    /// Forcing frequencies of the fixed points P and Q with the optimal frequency ratio,
    /// `g² = (1 ∓ √(μ/(2+μ)))/(1+μ)`, Hz.
    pub fn fixed_point_frequencies_hz(&self) -> [f64; 2] {
        let mu = self.mass_ratio;
        let s = (mu / (2.0 + mu)).sqrt();
        [
            self.primary_frequency_hz * ((1.0 - s) / (1.0 + mu)).sqrt(),
            self.primary_frequency_hz * ((1.0 + s) / (1.0 + mu)).sqrt(),
        ]
    }
}
