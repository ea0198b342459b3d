//! Replay: an MCAP recording back into a Rerun `.rrd` with the same entities as a live
//! recording: the channel plan is rebuilt from the channels' metadata, so nothing but the file
//! is needed (a run recorded with `rerun = false` can still be looked at, and two runs can be
//! set side by side, see [`super::compare`]). This is the Rerun path for an archived run:
//! Rerun's own MCAP import shows these messages as struct columns, not as plots.

use super::mcap_read::{MessageFile, RecordingHead};
use super::message::Layout;
use super::plan::{Channel, ChannelKey, ChannelPlan, Rate};
use super::rerun_sink::RerunSink;
use super::rerun_stream::open_rrd;
use super::sink::{RunDescription, Sink, TimeIndex};
use super::{cdr, schema, RecordingError};
use crate::dof::DOFS_PER_NODE;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// Every metadata record of an MCAP file in memory, by name (found by a linear scan, so a
/// file without a summary section is read too).
pub fn read_metadata(
    bytes: &[u8],
) -> Result<BTreeMap<String, BTreeMap<String, String>>, RecordingError> {
    Ok(RecordingHead::from_bytes(bytes)?.metadata)
}

/// What the run metadata says (the parts a replay needs).
#[derive(Debug, Clone, Default)]
pub struct RunMetadata {
    /// `study/run_id`.
    pub name: String,
    /// Global DOF count.
    pub dof_count: usize,
    /// Hull node positions, m.
    pub node_positions_m: Vec<[f64; 3]>,
    /// Drawing factor.
    pub deformation_scale: f64,
    /// The resolved configuration.
    pub resolved_config: String,
    /// The 3-D surroundings (default when the recording predates them).
    pub scene: super::scene::Scene,
    /// Every entry.
    pub entries: BTreeMap<String, String>,
}

impl RunMetadata {
    /// The run metadata of the archive `path` (with head `head`): an archive without it is not
    /// a whipsim recording, which the error says with the file's name.
    pub fn of_archive(head: &RecordingHead, path: &Path) -> Result<Self, RecordingError> {
        let only_run_end = !head.metadata.contains_key(schema::RUN_METADATA)
            && !head.channels.is_empty()
            && head
                .channels
                .iter()
                .all(|c| c.topic == schema::RUN_END_TOPIC);
        if only_run_end {
            // what `whipsim recover` makes of a case killed before its writer wrote anything
            return Err(RecordingError::Unreadable(format!(
                "{}: holds no run: its writer was stopped before it wrote anything (the file \
                 holds only the `{}` record that `whipsim recover` adds)",
                path.display(),
                schema::RUN_END_TOPIC
            )));
        }
        Self::from_records(&head.metadata)
            .map_err(|e| RecordingError::Unreadable(format!("{}: {e}", path.display())))
    }

    /// Parses the `whipsim` metadata record.
    pub fn from_records(
        records: &BTreeMap<String, BTreeMap<String, String>>,
    ) -> Result<Self, RecordingError> {
        let m = records
            .get(schema::RUN_METADATA)
            .ok_or_else(|| RecordingError::Decode {
                topic: "metadata".into(),
                reason: format!(
                    "no `{}` metadata record: not a whipsim recording",
                    schema::RUN_METADATA
                ),
            })?;
        let get = |k: &str| m.get(k).map(String::as_str).unwrap_or("");
        let node_positions_m: Vec<[f64; 3]> = serde_json::from_str(get("node_positions_m"))
            .map_err(|e| RecordingError::Decode {
                topic: "metadata".into(),
                reason: format!("node_positions_m: {e}"),
            })?;
        Ok(Self {
            name: format!("{}/{}", get("study"), get("run_id")),
            dof_count: get("dof_count").parse().unwrap_or(0),
            node_positions_m,
            deformation_scale: get("deformation_scale").parse().unwrap_or(100.0),
            resolved_config: get("resolved_config").to_string(),
            scene: serde_json::from_str(get("scene")).unwrap_or_default(),
            entries: m.clone(),
        })
    }
}

/// The channel plan of a recording, rebuilt from its channel records.
#[derive(Debug, Clone)]
pub struct RecordedPlan {
    /// The plan (channels in the order the file declares them).
    pub plan: ChannelPlan,
    /// Plan index of each MCAP channel id.
    pub channel_of_id: HashMap<u16, usize>,
    layouts: Vec<Layout>,
}

impl RecordedPlan {
    /// Reads the channel records of `bytes` (a linear scan: a file without a summary is read
    /// too).
    pub fn read(bytes: &[u8], meta: &RunMetadata) -> Result<Self, RecordingError> {
        Self::from_head(&RecordingHead::from_bytes(bytes)?, meta)
    }

    /// The plan of a recording from its head (its channels with their plan metadata; channels
    /// without it, such as `/run/end`, are not planned).
    pub fn from_head(head: &RecordingHead, meta: &RunMetadata) -> Result<Self, RecordingError> {
        let mut channels: Vec<Channel> = Vec::new();
        let mut channel_of_id = HashMap::new();
        for c in &head.channels {
            let Some(json) = c.metadata.get(schema::CHANNEL_METADATA) else {
                continue;
            };
            let channel: Channel =
                serde_json::from_str(json).map_err(|e| RecordingError::Decode {
                    topic: c.topic.clone(),
                    reason: format!("channel metadata: {e}"),
                })?;
            if let std::collections::hash_map::Entry::Vacant(v) = channel_of_id.entry(c.id) {
                v.insert(channels.len());
                channels.push(channel);
            }
        }
        let nodes = meta.node_positions_m.len();
        let n = meta.dof_count.max(nodes * DOFS_PER_NODE);
        let mut dof_order = Vec::with_capacity(n);
        for k in 0..DOFS_PER_NODE {
            dof_order.extend((0..nodes).map(|node| node * DOFS_PER_NODE + k));
        }
        dof_order.extend(nodes * DOFS_PER_NODE..n);
        let layouts = channels.iter().map(|c| c.message.layout()).collect();
        Ok(Self {
            plan: ChannelPlan {
                channels,
                nodes,
                dof_order,
            },
            channel_of_id,
            layouts,
        })
    }

    /// Decodes a message of a planned channel: (plan index, flat values); `None` for other
    /// channels (`/run/end`).
    pub fn decode(
        &self,
        message: &mcap::Message,
    ) -> Result<Option<(usize, Vec<f64>)>, RecordingError> {
        let Some(&c) = self.channel_of_id.get(&message.channel.id) else {
            return Ok(None);
        };
        let values = self.layouts[c]
            .decode(&message.data)
            .map_err(|e| RecordingError::Decode {
                topic: message.channel.topic.clone(),
                reason: e.to_string(),
            })?;
        Ok(Some((c, values)))
    }

    /// Where a message sits on the timelines (per-iteration messages: the step is their
    /// first field, or the last Newton step seen).
    pub fn index(&self, c: usize, message: &mcap::Message, values: &[f64], step: i64) -> TimeIndex {
        let time_s = message.log_time as f64 * 1e-9;
        match self.plan.channels[c].rate {
            Rate::Step => TimeIndex {
                step: message.sequence as i64,
                time_s,
                iteration: None,
            },
            Rate::Iteration => TimeIndex {
                step: match self.plan.channels[c].key {
                    ChannelKey::NewtonIteration | ChannelKey::FlightRecorder => {
                        values.first().map_or(step, |&s| s as i64)
                    }
                    _ => step,
                },
                time_s,
                iteration: Some(message.sequence as i64),
            },
        }
    }
}

/// Counts of a replay.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct ReplayStatistics {
    /// Messages read.
    pub messages: u64,
    /// Steps written.
    pub steps: u64,
}

impl std::fmt::Display for ReplayStatistics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} steps from {} messages", self.steps, self.messages)
    }
}

/// Replays an MCAP recording — its head and its messages in file order — into `sink`.
pub(crate) fn replay_into(
    head: &RecordingHead,
    messages: impl Iterator<Item = Result<mcap::Message<'static>, RecordingError>>,
    sink: &mut RerunSink,
) -> Result<ReplayStatistics, RecordingError> {
    let meta = RunMetadata::from_records(&head.metadata)?;
    let recorded = RecordedPlan::from_head(head, &meta)?;
    let mut info = format!("# {} (replayed from MCAP)\n\n| | |\n|---|---|\n", meta.name);
    for (k, v) in &meta.entries {
        if !matches!(
            k.as_str(),
            "resolved_config" | "dof_names" | "node_positions_m" | "models" | "scene"
        ) {
            info.push_str(&format!("| {k} | {v} |\n"));
        }
    }
    let modes = recorded
        .plan
        .channels
        .iter()
        .flat_map(|c| &c.groups)
        .filter_map(|g| {
            g.path
                .strip_prefix("hull/modal/")
                .and_then(|p| p.strip_suffix("/q"))
                .map(str::to_string)
        })
        .collect();
    let description = RunDescription {
        name: meta.name.clone(),
        metadata: meta.entries.clone(),
        info_markdown: info,
        config_markdown: format!(
            "# Resolved configuration\n\n```toml\n{}\n```\n",
            meta.resolved_config
        ),
        config_file: None,
        node_positions_m: meta.node_positions_m.clone(),
        deformation_scale: meta.deformation_scale,
        force_arrow_scale_m_per_n: None,
        modes,
        scene: meta.scene.clone(),
    };
    sink.start(&recorded.plan, &description)?;
    let mut stats = ReplayStatistics::default();
    let mut newton_step = 0i64;
    for message in messages {
        let message = message?;
        stats.messages += 1;
        if message.channel.topic == schema::RUN_END_TOPIC {
            let text = cdr::decode_string(&message.data).map_err(|e| RecordingError::Decode {
                topic: schema::RUN_END_TOPIC.into(),
                reason: e.to_string(),
            })?;
            sink.text("end", &format!("# Run end\n\n```json\n{text}\n```\n"))?;
            continue;
        }
        let Some((c, values)) = recorded.decode(&message)? else {
            continue;
        };
        let index = recorded.index(c, &message, &values, newton_step);
        sink.write(c, &index, &values)?;
        match recorded.plan.channels[c].key {
            ChannelKey::NewtonIteration => newton_step = index.step,
            ChannelKey::NewtonStep => {
                // the last message of a recorded step
                sink.end_step(&index)?;
                stats.steps += 1;
            }
            _ => {}
        }
    }
    Ok(stats)
}

/// Replays the MCAP file `mcap_path` into a new `.rrd` file `rrd_path`, streaming the file
/// (see [`super::mcap_read`]).
pub fn replay(mcap_path: &Path, rrd_path: &Path) -> Result<ReplayStatistics, RecordingError> {
    let head = RecordingHead::from_file(mcap_path)?;
    let meta = RunMetadata::of_archive(&head, mcap_path)?;
    let rec = open_rrd(rrd_path, &format!("{}/replay", meta.name), &meta.name)?;
    let mut sink = RerunSink::new(rec, "", super::settings::DEFAULT_BLOCK_STEPS, None);
    let messages = MessageFile::open_showing(mcap_path, Some("replay"))?;
    let stats = replay_into(&head, messages, &mut sink)?;
    sink.finish()?;
    Ok(stats)
}
