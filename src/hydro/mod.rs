//! External fluid forces on the hull: the relative-velocity Morison strip model (thesis §2.4,
//! eq. 2-62) and wave radiation damping (thesis §2.4.1), as one [`crate::force::ForceModel`].
//!
//! # The model
//!
//! One strip per hull node, of tributary length ℓ (half of each adjacent element), diameter D
//! and section area A = πD²/4. Its axis sits at the world position
//! `(x_node + u, v, −axis_depth + w)`: the strips follow the displaced hull, so the flow is
//! sampled where the hull is. By the cross-flow principle the normal forces act in the plane
//! normal to the (undeformed, small-rotation) hull axis, the world y–z plane; per unit length,
//! with u the incident flow velocity, u̇ its acceleration and ẋ, ẍ the strip's motion,
//!
//! ```text
//! f_N = ρA u̇  +  ρA C_a u̇  −  ρA C_a ẍ  +  ½ ρ D C_d (u − ẋ)_N |(u − ẋ)_N|       (thesis eq. 2-62)
//!       Froude–Krylov  diffraction  added mass   drag
//! ```
//!
//! and along the axis a small axial added mass `k₁ ρA` (Lamb's prolate-spheroid coefficient by
//! default, [`coefficients::lamb_axial_added_mass`]), its matching diffraction `k₁ ρA u̇_x`, the
//! Froude–Krylov `ρA u̇_x`, and skin friction `½ ρ πD C_f (u − ẋ)_x |(u − ẋ)_x|`.
//!
//! Following the sign convention of [`crate::force`], the model returns the *resisting* force
//! r = −f, split into six named components for the energy ledger:
//!
//! | component | role | resisting force |
//! |---|---|---|
//! | `added_mass` | kinetic, stores ½ vᵀ M_a v | `+M_a a` (only in ∂r/∂a: never a lagged force) |
//! | `froude_krylov` | load | `−ρA u̇` |
//! | `diffraction` | load | `−ρA C_a u̇` (axial: `−k₁ρA u̇_x`) |
//! | `drag` | dissipative | `−½ρDC_d w_N |w_N|`, w = u − ẋ |
//! | `axial_friction` | dissipative | `−½ρπDC_f w_x |w_x|` |
//! | `radiation` | dissipative | `+B(ω_r) ẋ_N` (zero unless enabled) |
//!
//! The body's own mass belongs to the hull model; this model adds only the fluid's. The
//! Froude–Krylov term is the incident pressure-gradient force; with `m = ρA` (neutral buoyancy)
//! and C_a the same in diffraction and added mass, a free rigid strip follows the fluid exactly.
//!
//! # Distribution of the inertia terms
//!
//! Added mass, Froude–Krylov and diffraction are distributed over the hull elements in one of
//! two ways ([`config::MassDistribution`]):
//! - `consistent` (default): the added mass per length is distributed with the beam's cubic
//!   (Hermite) shape functions, exactly like the hull's consistent mass matrix (coupling
//!   translations and bending slopes), and the incident-flow loads are the consistent load vector
//!   of the fluid acceleration interpolated linearly between the strips. A uniform hull with
//!   `C_a = 1` and consistent hull mass then has a wet mass matrix exactly twice the dry one in
//!   bending, so wet frequencies are exactly `1/√2` of the dry ones. A rigid translation loads
//!   the consistent load vector and the added-mass matrix identically, so a neutrally buoyant
//!   rigid body still follows a uniform flow.
//! - `lumped`: ρA C_a ℓ on the node's translations only (the strip model in its plainest form).
//!
//! Drag, skin friction and radiation always act at the strip nodes with their tributary length.
//!
//! # Tangents
//!
//! All analytic: ∂r/∂a is the added-mass matrix; ∂r/∂v comes from the drag, friction and
//! radiation laws (the drag speed regularised as `|w| → √(|w|² + ε²)`,
//! [`config::HydroConfig::drag_regularisation_speed_m_s`]); ∂r/∂x comes from the flow's velocity
//! and acceleration gradients, because the strips move with the hull. The one exception is the
//! optional convective acceleration (u·∇)u, whose position gradient needs second derivatives of
//! the flow that [`crate::flow::FlowSample`] does not carry: it is differenced from flow samples
//! at ±h (h = 10⁻⁴ D) about the strip.
//!
//! Coefficients: [`coefficients`] (C_a constant or with the 3-D J-factor, C_d constant or from
//! KC and Rn with the regime boundary documented there); radiation: [`radiation`].

pub mod coefficients;
pub mod config;
pub mod morison;
pub mod radiation;
pub mod regime;
pub mod strip;

pub use config::{AddedMassConfig, DragConfig, HydroConfig, MassDistribution, RadiationConfig};
pub use morison::HydroModel;
pub use strip::{HullSections, StripGeometry};
