//! # whipsim
//!
//! The whipping response of a submerged submarine to an underwater explosion bubble, and how
//! much of the whipping energy each damping mechanism takes away (after J. W. Stettler, MIT 1995).
//!
//! The pieces, each behind one seam:
//! - [`hull`]: the free–free 3-D finite element beam hull (stations, elements, assembly);
//! - [`modal`]: dry and wet modes, classified;
//! - [`damping`]: hull damping mechanisms (proportional, Rayleigh, modal, hysteretic, Coulomb);
//! - [`force`]: the force-model seam and its one sign convention;
//! - [`system`]: hull DOF plus device DOF, all models coupled;
//! - [`diagnostics`]: what models and the bubble publish beside their forces (for recording);
//! - [`solver`]: Newmark with Newton–Raphson, the analysis loop and the observer seam;
//! - [`energy`]: the energy ledger; [`modal_energy`]: its split into the hull's modes;
//! - [`linalg`]: banded and dense tangents;
//! - [`identification`]: damping ratio and frequency of a mode from its free decay;
//! - [`measured`]: measured gauge records (CSV) and their comparison with a run;
//! - [`plot`]: static SVG line plots and bar charts for reports;
//! - [`bubble`]: charges, similitude, the migrating explosion bubble and its incident flow;
//! - [`flow`]: the incident-flow seam (world frame, z = 0 at the free surface);
//! - [`hydro`]: the Morison strip model (added mass, Froude–Krylov, drag, radiation);
//! - [`internal`]: sprung masses, modal sub-structures, absorbers, sloshing tanks;
//! - [`config`], [`scenario`]: the run config and what it builds;
//! - [`recording`]: Rerun and MCAP recordings on the observer seam (the only module naming them);
//! - [`study`]: the thesis' chapter-4 studies, their tables, summaries and figures.
//!
//! SI units throughout: m, kg, s, N, Pa, rad, J.

pub mod bubble;
pub mod config;
pub mod damping;
pub mod diagnostics;
pub mod dof;
pub mod energy;
pub mod error;
pub mod exit;
pub mod finite;
pub mod flow;
pub mod force;
pub mod hull;
pub mod hydro;
pub mod identification;
pub mod internal;
pub mod linalg;
pub mod measured;
pub mod modal;
pub mod modal_energy;
pub mod plot;
pub mod preflight;
pub mod process_liveness;
pub mod recording;
pub mod scenario;
pub mod solver;
pub mod study;
pub mod sweep;
pub mod system;
