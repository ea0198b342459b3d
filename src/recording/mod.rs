//! Recording: every state variable, Newton residual and force component of a run, to a Rerun
//! `.rrd` file and an MCAP file (and to in-memory sinks), through the solver's observer seam.
//!
//! - [`ChannelPlan`]: every channel of a run with a typed [`ChannelKey`], its own message
//!   definition (field names, units, labels) and display groups, built once at the start from
//!   the system, the ledger's components and the [`RecordingContext`].
//! - [`Sink`]: the one seam of MCAP ([`McapSink`]), Rerun ([`RerunSink`]), the in-memory
//!   [`MemorySink`] and a study's reductions; each loops over the plan.
//! - [`Recorder`]: the [`crate::solver::Observer`] that computes each channel's values once per
//!   step and hands them to every sink that takes them ([`RecordingSettings`]: level
//!   `full | steps | summary`, decimation, a traced step range).
//! - MCAP: this project's own ROS 2 messages (`whipsim_msgs/msg/…`, CDR), see [`schema`] and
//!   `docs/recording.md`; Rerun: one entity per display group, timelines `sim_time`, `step`,
//!   `newton_iteration`, a default layout.
//! - Durable: a failed, interrupted or panicking run leaves files the official readers open,
//!   ending with a record of how the run ended. [`install_interrupt_handler`] wires Ctrl-C to
//!   [`crate::solver::Analysis::stop_flag`].
//! - [`recover`] repairs the files of a run that did not close them (`kill -9`, full disk).
//! - [`replay`] turns an MCAP file back into a `.rrd`; [`compare`] sets two runs side by side;
//!   [`export`] writes one as a wide Parquet or CSV table.
//!
//! Only this module names `rerun`, `mcap` and `indicatif`.

mod blueprint;
mod blueprint_builder;
mod blueprint_newton;
pub mod cdr;
pub mod compare;
mod context;
mod description;
pub mod export;
mod interrupt;
mod layout_content;
mod mcap_file;
pub mod mcap_read;
mod mcap_sink;
mod memory_sink;
pub mod message;
mod output_guard;
pub mod plan;
mod plan_channels;
mod progress;
mod recorder;
pub mod recover;
pub mod replay;
mod rerun_entity;
mod rerun_mechanisms;
mod rerun_newton;
mod rerun_scene;
mod rerun_sections;
mod rerun_sink;
mod rerun_stream;
mod rrd_file;
mod run_dir;
mod sampler;
mod scene;
pub mod schema;
mod series;
mod settings;
mod sink;
pub mod write_lock;
mod writer_thread;

pub use blueprint::{default_layout, newton_layout, send_default_layout, LayoutContent};
pub use blueprint_builder::{send_layout, Node, ViewSpec};
pub use context::{
    ModalCoordinate, ModalPowerFeed, RecordingContext, SectionLoads, SectionLoadsFn,
};
pub use interrupt::install_interrupt_handler;
pub use mcap_sink::{time_to_nanos, McapSink, McapStatistics};
pub use memory_sink::{ChannelHistory, MemorySink};
pub use output_guard::{check_output_file, OutputFile};
pub use plan::{Channel, ChannelKey, ChannelPlan, Group, Rate, StateQuantity};
pub use progress::ProgressObserver;
pub use recorder::{Recorder, RecordingStatistics};
pub use rerun_sink::RerunSink;
pub use rerun_stream::{APPLICATION_ID, ITERATION_TIMELINE, STEP_TIMELINE, TIME_TIMELINE};
pub use run_dir::{check_name, write_atomically, write_json_atomically, RunDirectory};
pub use sampler::IterationRecord;
pub use scene::{Scene, SceneCharge, SceneDevice};
pub use series::{write_series_rrd, Series};
pub use settings::{RecordingLevel, RecordingSettings, StepRange};
pub use sink::{Emphasis, EndRecord, RunDescription, Sink, TimeIndex};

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
    /// An MCAP archive given to read (`replay`, `export`, `compare`) cannot be read: cut off
    /// by a crash, still being written, or not a whipsim archive. Bad input: the archive, not
    /// the command, is at fault.
    #[error("mcap: {0}")]
    Unreadable(String),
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
