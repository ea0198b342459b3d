//! Checks made before a run starts, beyond the per-field ranges: whether the Newmark
//! parameters are stable for the model's highest frequency, how the time grid meets the
//! duration, and what the model will cost (DOF, band, memory, time) against a size limit.
//!
//! The valid ranges of the run config's numeric fields are listed in [`ranges`].

mod cost;
pub mod ranges;
mod stability;

pub use cost::{CostEstimate, SizeLimit};
pub use stability::{check_newmark, NewmarkStability};
