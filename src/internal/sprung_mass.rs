//! A discrete sprung mass (thesis §2.3.1, §3.3.2.1): a piece of equipment or a deck on its
//! mounts, `m_d ẍ_d + c_d (ẋ_d − ẋ_p) + k_d (x_d − x_p) = 0`, with `x_p` the motion of its
//! attachment point along its direction. The hull receives the spring and dashpot reaction (and
//! its moment about the beam axis). Any number of them may be added, each its own model.

use super::{
    require_non_negative, require_positive, Attachment, InternalDevice, InvalidField, Oscillator,
};
use std::f64::consts::PI;

/// A validated sprung mass.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SprungMass {
    /// Device name (unique in the system).
    pub name: String,
    /// Mass `m_d`, kg.
    pub mass_kg: f64,
    /// Mount stiffness `k_d`, N/m.
    pub stiffness_n_per_m: f64,
    /// Mount dashpot `c_d`, N·s/m.
    pub damping_n_s_per_m: f64,
    /// Where it sits.
    pub attachment: Attachment,
}

impl SprungMass {
    /// A sprung mass from its mass (kg), stiffness (N/m) and dashpot coefficient (N·s/m).
    /// Refused: mass or stiffness not positive, dashpot negative.
    pub fn new(
        name: impl Into<String>,
        attachment: Attachment,
        mass_kg: f64,
        stiffness_n_per_m: f64,
        damping_n_s_per_m: f64,
    ) -> Result<Self, InvalidField> {
        let name = name.into();
        require_positive("mass_kg", mass_kg)?;
        require_positive("stiffness_n_per_m", stiffness_n_per_m)?;
        require_non_negative("damping_n_s_per_m", damping_n_s_per_m)?;
        Ok(Self {
            name,
            mass_kg,
            stiffness_n_per_m,
            damping_n_s_per_m,
            attachment,
        })
    }

    /// A sprung mass from its mass (kg), fixed-base natural frequency (Hz) and damping ratio
    /// (dimensionless, `c_d / (2 m_d ω_d)`): `k_d = m_d ω_d²`, `c_d = 2 ζ m_d ω_d`.
    /// Refused: mass or frequency not positive, damping ratio negative.
    pub fn from_frequency(
        name: impl Into<String>,
        attachment: Attachment,
        mass_kg: f64,
        frequency_hz: f64,
        damping_ratio: f64,
    ) -> Result<Self, InvalidField> {
        let name = name.into();
        require_positive("mass_kg", mass_kg)?;
        require_positive("frequency_hz", frequency_hz)?;
        require_non_negative("damping_ratio", damping_ratio)?;
        let omega = 2.0 * PI * frequency_hz;
        Self::new(
            name,
            attachment,
            mass_kg,
            mass_kg * omega * omega,
            2.0 * damping_ratio * mass_kg * omega,
        )
    }

    /// Fixed-base natural frequency `√(k_d/m_d)/(2π)`, Hz.
    pub fn frequency_hz(&self) -> f64 {
        (self.stiffness_n_per_m / self.mass_kg).sqrt() / (2.0 * PI)
    }

    /// Damping ratio `c_d / (2 √(k_d m_d))`, dimensionless.
    pub fn damping_ratio(&self) -> f64 {
        self.damping_n_s_per_m / (2.0 * (self.stiffness_n_per_m * self.mass_kg).sqrt())
    }

    /// The force model: one own DOF named `x` (the mass' absolute displacement along its
    /// direction, m), so the system calls it `<name>/x`.
    pub fn device(&self) -> Result<InternalDevice, InvalidField> {
        InternalDevice::new(
            self.name.clone(),
            vec![Oscillator {
                label: "x".into(),
                mass_kg: self.mass_kg,
                stiffness_n_per_m: self.stiffness_n_per_m,
                damping_n_s_per_m: self.damping_n_s_per_m,
                attachment: self.attachment.clone(),
            }],
            Vec::new(),
            vec![format!(
                "sprung mass {:.6} kg, f = {:.6} Hz, ζ = {:.4} on its mount",
                self.mass_kg,
                self.frequency_hz(),
                self.damping_ratio()
            )],
        )
    }
}
