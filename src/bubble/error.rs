//! Errors of the bubble model.

use super::integrator::IntegrationError;
use crate::error::InvalidField;

/// Anything that stops a bubble from being set up or integrated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BubbleError {
    /// Invalid input, with the field, the value and the reason.
    #[error(transparent)]
    Config(#[from] InvalidField),
    /// The ODE integrator failed.
    #[error("bubble integration failed: {0}")]
    Integration(#[from] IntegrationError),
    /// The total-energy loss at a minimum asks for more energy than the gas holds.
    #[error(
        "at the bubble minimum at t = {time_s} s, keeping {retention} of the total energy means removing {removed_j:.4e} J, but the gas holds only {gas_j:.4e} J (the rest is kinetic and hydrostatic); raise energy_retention or use energy_retention_of = \"gas\""
    )]
    RetentionExceedsGas {
        /// Time of the minimum, s.
        time_s: f64,
        /// The retention factor η.
        retention: f64,
        /// Energy the loss would remove, J.
        removed_j: f64,
        /// Gas internal energy at the minimum, J.
        gas_j: f64,
    },
    /// The gas constant could not be calibrated.
    #[error("cannot calibrate the bubble to the similitude {target}: {reason}")]
    Calibration {
        /// `period` or `radius`.
        target: String,
        /// Why.
        reason: String,
    },
}
