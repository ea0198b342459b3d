//! Hull damping mechanisms (thesis §2.2), each a force model with its analytic tangent:
//! stiffness-proportional, Rayleigh, modal (flexible modes only), hysteretic material damping
//! (by a loss factor at a reference frequency) and Coulomb dry friction at structural joints.

pub mod config;
mod coulomb;
mod modal;
mod proportional;
mod rayleigh;

pub use config::{AnchorMode, DampingConfig, ModeBasis, ModeRef};
pub use coulomb::{CoulombFriction, FrictionJoint, JointMotion};
pub use modal::ModalDamping;
pub use proportional::StiffnessProportionalDamping;
pub use rayleigh::{RayleighDamping, RIGID_BODY_WARNING};
