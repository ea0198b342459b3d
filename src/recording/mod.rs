//! Recording: every state variable, Newton residual and force component of a run, to a Rerun
//! `.rrd` file and an MCAP file, through the solver's observer seam.
//!
//! - [`Recorder`] is the [`crate::solver::Observer`] that writes both files; it is given
//!   [`RecordingSettings`] (level `full | steps | summary`, decimation, a traced step range) and
//!   a [`RecordingContext`] (study, run id, resolved configuration, hull geometry, section loads,
//!   modal coordinates).
//! - Rerun: entity roots `state/`, `forces/`, `newton/`, `energy/`, `bubble/`, `hull/`, `run/`;
//!   timelines `sim_time`, `step`, `newton_iteration`; one entity per physical vector
//!   ([`channels`]); columns sent in blocks; a default layout.
//! - MCAP: ROS 2 CDR topics documented in [`schema`]; metadata, the configuration attached,
//!   zstd chunks, log time = simulation time.
//! - Durable: a failed, interrupted or panicking run leaves files the official readers open,
//!   ending with a record of how the run ended. [`install_interrupt_handler`] wires Ctrl-C to
//!   [`crate::solver::Analysis::stop_flag`].
//! - [`recover`] repairs the files of a run that did not close them (`kill -9`, full disk).
//! - [`replay`] turns an MCAP file back into a `.rrd`; [`compare`] sets two runs side by side.
//!
//! Only this module names `rerun`, `mcap` and `indicatif`.

pub mod cdr;
pub mod channels;
pub mod compare;
mod context;
mod interrupt;
mod mcap_sink;
mod progress;
mod recorder;
pub mod recover;
pub mod replay;
mod rerun_sink;
mod run_dir;
pub mod schema;
mod series;
mod settings;

pub use context::{ModalCoordinate, RecordingContext, SectionLoads, SectionLoadsFn};
pub use interrupt::install_interrupt_handler;
pub use mcap_sink::{time_to_nanos, McapStatistics};
pub use progress::ProgressObserver;
pub use recorder::{EndRecord, Recorder, RecordingStatistics};
pub use rerun_sink::{
    default_blueprint, LayoutContent, APPLICATION_ID, ITERATION_TIMELINE, STEP_TIMELINE,
    TIME_TIMELINE,
};
pub use run_dir::{check_name, write_atomically, write_json_atomically, RunDirectory};
pub use series::{write_series_rrd, Series};
pub use settings::{RecordingLevel, RecordingSettings, StepRange};

use std::path::PathBuf;

/// An error of the recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// A setting is refused: its path, its value and why.
    #[error(transparent)]
    InvalidSetting(#[from] crate::error::InvalidField),
    /// The recording context does not fit the system.
    #[error("recording context, {field}: {reason}")]
    InvalidContext {
        /// The field.
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// A file could not be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The Rerun stream failed.
    #[error("rerun: {0}")]
    Rerun(String),
    /// The MCAP file failed.
    #[error("mcap: {0}")]
    Mcap(String),
    /// A message could not be decoded.
    #[error("{topic}: {reason}")]
    Decode {
        /// The topic.
        topic: String,
        /// What is wrong.
        reason: String,
    },
    /// The summary could not be written.
    #[error("summary: {0}")]
    Summary(String),
    /// The Ctrl-C handler could not be installed.
    #[error("interrupt handler: {0}")]
    Interrupt(String),
}
