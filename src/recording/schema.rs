//! The MCAP conventions of a whipsim recording (the topic table is in `docs/recording.md`).
//!
//! Every channel but `/run/end` carries one of this project's own ROS 2 messages
//! (`whipsim_msgs/msg/…`, schema encoding `ros2msg`, message encoding `cdr`), defined by the
//! run's [`super::plan::ChannelPlan`]: fixed-length arrays per DOF kind and named fields, with
//! units as schema comments; the channel metadata `whipsim.channel` holds the plan's channel
//! (key, fields, units, labels, display groups) as JSON, once. Log time and publish time are
//! the simulation time in ns; the message `sequence` is the step index (per-iteration topics:
//! the global Newton iteration). A channel is declared with its first message.
//!
//! Metadata records: `whipsim` (crate version, git revision, study, run id, time step, models,
//! hull node positions, recording settings, resolved configuration) and `run_end` (how the run
//! ended). Attachment: the configuration file.

/// Topic of the final record (`std_msgs/msg/String`, JSON `{status, description, steps,
/// time_s}`).
pub const RUN_END_TOPIC: &str = "/run/end";
/// Schema name of `/run/end`.
pub const RUN_END_SCHEMA_NAME: &str = "std_msgs/msg/String";
/// Schema (`ros2msg`) of `/run/end`.
pub const RUN_END_DEFINITION: &str = "string data\n";
/// Channel description of `/run/end`.
pub const RUN_END_DESCRIPTION: &str =
    "JSON {status, description, steps, time_s}: how the run ended (the last message)";

/// Topic of the energy ledger, one message per recorded step (its `sequence` is the step).
pub const ENERGY_TOPIC: &str = "/energy";

/// Channel metadata key holding the plan's channel as JSON.
pub const CHANNEL_METADATA: &str = "whipsim.channel";

/// Metadata record with the run description.
pub const RUN_METADATA: &str = "whipsim";
/// Metadata record with the way the run ended.
pub const RUN_END_METADATA: &str = "run_end";

/// The schema encoding of every channel.
pub const SCHEMA_ENCODING: &str = "ros2msg";
/// The message encoding of every channel.
pub const MESSAGE_ENCODING: &str = "cdr";
