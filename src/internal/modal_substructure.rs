//! An internal structure given by its fixed-base modes (thesis §2.3.1, "modal superposition"):
//! each mode `n` (frequency `f_n`, damping ratio `ζ_n`, effective modal mass `m_n` for base
//! motion along the attachment direction) is an oscillator on the support motion; the residual
//! mass `m_tot − Σ m_n` rides rigidly with the support.
//!
//! With every mode included this is exact for a linear, classically damped structure: the base
//! reaction of a structure with mass matrix `M`, mass-normalised modes `φ_n` and participation
//! `Γ_n = φ_nᵀ M ι` is that of oscillators of masses `m_n = Γ_n²` (`Σ_n Γ_n² = ιᵀ M ι = m_tot`).
//! One substructure acts along one direction; a structure with modes along several directions
//! is several substructures, each carrying its own residual mass only along its direction.

use super::{require_positive, Attachment, CarriedMass, InternalDevice, InvalidField, Oscillator};
use std::f64::consts::PI;

/// One fixed-base mode of an internal structure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FixedBaseMode {
    /// Natural frequency on a fixed base, Hz (> 0).
    pub frequency_hz: f64,
    /// Modal damping ratio, dimensionless (≥ 0). Default 0.02 in configurations.
    #[serde(default = "default_modal_damping")]
    pub damping_ratio: f64,
    /// Effective modal mass for base motion along the attachment direction, kg (> 0).
    pub effective_mass_kg: f64,
}

pub(crate) fn default_modal_damping() -> f64 {
    0.02
}

/// A validated modal internal structure.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModalSubstructure {
    /// Device name.
    pub name: String,
    /// Total mass of the structure, kg.
    pub total_mass_kg: f64,
    /// Its fixed-base modes.
    pub modes: Vec<FixedBaseMode>,
    /// Where it sits.
    pub attachment: Attachment,
}

/// Relative slack allowed when comparing Σ m_n with m_tot (round-off of a modal analysis).
const MASS_SUM_SLACK: f64 = 1e-9;

impl ModalSubstructure {
    /// A structure of total mass `total_mass_kg` (kg) with fixed-base `modes`.
    ///
    /// Refused: no mode, a frequency or effective mass not positive, a negative damping ratio,
    /// total mass not positive, or Σ m_n > m_tot (the effective masses of a structure cannot
    /// exceed its mass).
    pub fn new(
        name: impl Into<String>,
        attachment: Attachment,
        total_mass_kg: f64,
        modes: Vec<FixedBaseMode>,
    ) -> Result<Self, InvalidField> {
        let name = name.into();
        require_positive("total_mass_kg", total_mass_kg)?;
        if modes.is_empty() {
            return Err(InvalidField::new(
                "modes",
                "[]",
                "a modal substructure needs at least one mode (a rigid mass is a point mass)",
            ));
        }
        for (i, m) in modes.iter().enumerate() {
            require_positive(&format!("modes[{i}].frequency_hz"), m.frequency_hz)?;
            crate::error::require_damping_ratio(
                &format!("modes[{i}].damping_ratio"),
                m.damping_ratio,
                "",
            )?;
            require_positive(
                &format!("modes[{i}].effective_mass_kg"),
                m.effective_mass_kg,
            )?;
        }
        let sum: f64 = modes.iter().map(|m| m.effective_mass_kg).sum();
        if sum > total_mass_kg * (1.0 + MASS_SUM_SLACK) {
            return Err(InvalidField::new(
                "modes[].effective_mass_kg",
                format!("Σ = {sum} kg"),
                format!(
                    "the effective modal masses exceed the total mass {total_mass_kg} kg; \
                     effective masses of fixed-base modes sum to at most the total mass"
                ),
            ));
        }
        Ok(Self {
            name,
            total_mass_kg,
            modes,
            attachment,
        })
    }

    /// The mass riding rigidly with the support, `m_tot − Σ m_n` (≥ 0), kg.
    pub fn residual_mass_kg(&self) -> f64 {
        let sum: f64 = self.modes.iter().map(|m| m.effective_mass_kg).sum();
        (self.total_mass_kg - sum).max(0.0)
    }

    /// The force model: own DOF `mode1 … modeN` (absolute displacement of each modal mass along
    /// the direction, m) and, if the residual mass is not negligible, a carried mass `residual`.
    pub fn device(&self) -> Result<InternalDevice, InvalidField> {
        let oscillators = self
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let omega = 2.0 * PI * m.frequency_hz;
                Oscillator {
                    label: format!("mode{}", i + 1),
                    mass_kg: m.effective_mass_kg,
                    stiffness_n_per_m: m.effective_mass_kg * omega * omega,
                    damping_n_s_per_m: 2.0 * m.damping_ratio * m.effective_mass_kg * omega,
                    attachment: self.attachment.clone(),
                }
            })
            .collect();
        let residual = self.residual_mass_kg();
        let carried = if residual > MASS_SUM_SLACK * self.total_mass_kg {
            vec![CarriedMass {
                label: "residual".into(),
                mass_kg: residual,
                attachment: self.attachment.clone(),
            }]
        } else {
            Vec::new()
        };
        let modes = self
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| {
                format!(
                    "mode{} {:.4} Hz ζ {:.4} m {:.6} kg",
                    i + 1,
                    m.frequency_hz,
                    m.damping_ratio,
                    m.effective_mass_kg
                )
            })
            .collect::<Vec<_>>()
            .join("; ");
        InternalDevice::new(
            self.name.clone(),
            oscillators,
            carried,
            vec![format!(
                "modal substructure {:.6} kg: {modes}; residual {:.6} kg ({:.2} %) rides rigidly",
                self.total_mass_kg,
                residual,
                100.0 * residual / self.total_mass_kg
            )],
        )
    }
}
