//! Internal structures and sloshing liquids (thesis §2.3, §3.3.2): dynamic systems inside the
//! hull that ride on its motion and take whipping energy out of it.
//!
//! - [`Attachment`]: how a device's support moves with the hull (a linear row over global DOF:
//!   a point at an offset arm from the beam axis, along a direction; or any single DOF).
//! - [`InternalDevice`]: the [`ForceModel`](crate::force::ForceModel) every device becomes:
//!   oscillators on their own DOF coupled to the support by springs and dampers, plus masses
//!   carried rigidly.
//! - [`SprungMass`]: one discrete sprung mass, `m ẍ_d + c(ẋ_d − ẋ_p) + k(x_d − x_p) = 0`.
//! - [`ModalSubstructure`]: an internal structure given by its fixed-base modes; the residual
//!   mass rides rigidly.
//! - [`TunedAbsorberDesign`]: Den Hartog's optimal tuning of an absorber on a hull mode.
//! - [`RectangularTank`] and [`SloshingTank`]: the Graham–Rodriguez / Abramson mechanical
//!   equivalent of liquid sloshing in a rectangular tank.
//! - [`InternalConfig`]: the devices of a run as read from a configuration file.
//!
//! Device DOF are *absolute* displacements (m) of the device masses along their direction,
//! measured from static equilibrium (gravity preload and static sag are not modelled: the
//! dynamics are linear about equilibrium).

mod absorber;
mod attachment;
mod config;
mod device;
mod modal_substructure;
mod sloshing;
mod sprung_mass;
mod tank;

pub use absorber::TunedAbsorberDesign;
pub use attachment::Attachment;
pub use config::{
    AbsorberConfig, HullContext, HullModeSample, InternalConfig, ModalStructureConfig,
    SprungMassConfig, TankConfig, TruncationConfig,
};
pub use device::{CarriedMass, InternalDevice, Oscillator};
pub use modal_substructure::{FixedBaseMode, ModalSubstructure};
pub use sloshing::{
    sloshing_mode, SloshingMode, SloshingTank, SloshingTruncation, TankAxis, TankMount,
    DEFAULT_SLOSHING_DAMPING_RATIO, MAX_SLOSHING_MODES, STANDARD_GRAVITY,
};
pub use sprung_mass::SprungMass;
pub use tank::RectangularTank;

pub(crate) use crate::error::{
    require_finite, require_non_negative, require_positive, InvalidField,
};

/// Formats a 3-vector for error messages.
pub(crate) fn format_vector(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}
