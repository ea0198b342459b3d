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
    /// The gas constant could not be calibrated.
    #[error("cannot calibrate the bubble to the similitude {target}: {reason}")]
    Calibration {
        /// `period` or `radius`.
        target: String,
        /// Why.
        reason: String,
    },
}
