//! Parameter sweeps: a sweep file names a base (a run config, or a study file and one of its
//! cases) and parameters by config path; every point runs as one case through the study
//! runner, locally on all cores or as a Slurm job array, and `--collect` gathers one table
//! (CSV and Parquet) and its figures. See [`mod@file`] for the format and [`store`] for the folder.

pub mod cli;
pub mod collect;
pub mod design;
pub mod error;
pub mod exec;
pub mod figures;
pub mod file;
pub mod levels;
pub mod parquet_file;
pub mod path;
pub mod plan;
pub mod slurm;
pub mod store;
pub mod table;
pub mod undex;

pub use cli::{sweep_main, SweepArgs};
pub use error::SweepError;
pub use file::SweepFile;
pub use plan::{Point, SweepPlan};
pub use store::{PointResult, SweepDir};
