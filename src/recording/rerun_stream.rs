//! The Rerun recording stream: a `.rrd` file with a deterministic recording id and no
//! wall-clock timeline, optionally teed live to a viewer; the timelines every whipsim
//! recording uses.
//!
//! Timelines: `sim_time` (duration), `step` (sequence) and, for per-iteration data,
//! `newton_iteration` (sequence, continuous across steps).

use super::rrd_file::{RrdFileHandle, RrdFileSink};
use super::RecordingError;
use crate::error::InvalidField;
use rerun::{RecordingStream, RecordingStreamBuilder};
use std::path::Path;

/// The Rerun application id of every whipsim recording (blueprints must match it).
pub const APPLICATION_ID: &str = "whipsim";

/// Timeline of simulation time.
pub const TIME_TIMELINE: &str = "sim_time";
/// Timeline of step indices.
pub const STEP_TIMELINE: &str = "step";
/// Timeline of the global Newton iteration counter.
pub const ITERATION_TIMELINE: &str = "newton_iteration";

pub(crate) fn rerun_error(context: &str, e: impl std::fmt::Display) -> RecordingError {
    RecordingError::Rerun(format!("{context}: {e}"))
}

/// Opens a `.rrd` file stream with a deterministic recording id and wall-clock time off (the
/// layout is sent once the content is known, see [`super::send_default_layout`]).
pub fn open_rrd(
    path: &Path,
    recording_id: &str,
    name: &str,
) -> Result<RecordingStream, RecordingError> {
    let rec = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(recording_id)
        .save(path)
        .map_err(|e| rerun_error(&format!("cannot write {}", path.display()), e))?;
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    rec.send_recording_name(name)
        .map_err(|e| rerun_error("recording name", e))?;
    Ok(rec)
}

/// Bytes Rerun's batcher queues (in and out) may hold before the sender waits.
const RERUN_BYTES_IN_FLIGHT: u64 = 8 << 20;

/// Opens the `.rrd` file stream of a recording: written by [`RrdFileSink`] (its write errors
/// are kept for the recorder to check at every block, see [`RrdFileHandle`]), and also
/// streamed live to a viewer at `connect` (a gRPC URL, empty for the default one) or to a
/// viewer spawned from PATH (`spawn`). Both sinks get every message (Rerun's tee); the file
/// stays the archive if the viewer goes away.
pub fn open_rrd_live(
    path: &Path,
    recording_id: &str,
    name: &str,
    connect: Option<&str>,
    spawn: bool,
) -> Result<(RecordingStream, RrdFileHandle), RecordingError> {
    let mut sinks: Vec<Box<dyn rerun::sink::LogSink>> = Vec::new();
    if spawn {
        rerun::spawn(&rerun::SpawnOptions::default())
            .map_err(|e| rerun_error("cannot spawn a Rerun viewer (is `rerun` on PATH?)", e))?;
    }
    if let Some(url) = connect {
        let url = if url.is_empty() {
            rerun::DEFAULT_CONNECT_URL
        } else {
            url
        };
        viewer_listening(url)?;
    }
    if connect.is_some() || spawn {
        let grpc = match connect.filter(|u| !u.is_empty()) {
            Some(url) => {
                let uri: rerun::external::re_uri::ProxyUri = url
                    .parse()
                    .map_err(|e| rerun_error(&format!("viewer URL `{url}`"), e))?;
                rerun::sink::GrpcSink::new(uri)
            }
            None => rerun::sink::GrpcSink::default(),
        };
        sinks.push(Box::new(grpc));
    }
    let (file, handle) = RrdFileSink::create(path)?;
    sinks.push(Box::new(file));
    let rec = RecordingStreamBuilder::new(APPLICATION_ID)
        .recording_id(recording_id)
        // Rerun's own queues hold 100 MiB by default: when the encoder is slower than the
        // run, they fill over the run (the memory that grew with run length); a small bound
        // makes the back-pressure reach the recorder's bounded queue instead
        .batcher_config(rerun::log::ChunkBatcherConfig {
            max_bytes_in_flight: RERUN_BYTES_IN_FLIGHT,
            ..rerun::log::ChunkBatcherConfig::DEFAULT
        })
        .set_sinks(sinks)
        .map_err(|e| rerun_error(&format!("cannot write {}", path.display()), e))?;
    rec.set_log_time_enabled(false);
    rec.set_log_tick_enabled(false);
    rec.send_recording_name(name)
        .map_err(|e| rerun_error("recording name", e))?;
    Ok((rec, handle))
}

/// Checks that something listens at the viewer URL's host and port, so that a run never blocks
/// on a viewer that is not there (the gRPC sink would wait for it when the stream closes).
pub(crate) fn viewer_listening(url: &str) -> Result<(), RecordingError> {
    use std::net::ToSocketAddrs;
    let refuse = |reason: String| {
        RecordingError::InvalidSetting(InvalidField::new("recording.connect", url, reason))
    };
    let Some(authority) = url
        .split_once("://")
        .map(|(_, rest)| rest.split('/').next().unwrap_or(""))
        .filter(|a| !a.is_empty())
    else {
        return Err(refuse(format!(
            "not a viewer URL: give `default` or one like {}",
            rerun::DEFAULT_CONNECT_URL
        )));
    };
    let addresses: Vec<std::net::SocketAddr> = authority
        .to_socket_addrs()
        .map_err(|e| refuse(format!("cannot resolve `{authority}`: {e}")))?
        .collect();
    for address in &addresses {
        if std::net::TcpStream::connect_timeout(address, std::time::Duration::from_secs(2)).is_ok()
        {
            return Ok(());
        }
    }
    Err(refuse(format!(
        "no Rerun viewer listens at {authority}: start one (`rerun`) or use --spawn"
    )))
}
