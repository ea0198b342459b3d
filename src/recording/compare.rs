//! Compare two recordings: per channel group (one physical vector, a Rerun entity), the peak
//! and RMS difference over the steps both recorded, and one `.rrd` holding both runs under
//! `compare/a/…` and `compare/b/…`.
//!
//! Step-level channels are compared by step index (the per-iteration Newton records are not
//! compared: the two runs may iterate differently; their iteration counts per step are).

use super::mcap_read::{MessageFile, RecordingHead};
use super::plan::{ChannelKey, Rate};
use super::replay::{self, RecordedPlan, RunMetadata};
use super::rerun_sink::RerunSink;
use super::rerun_stream::{open_rrd, TIME_TIMELINE};
use super::sink::Sink;
use super::RecordingError;
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// The difference of one channel group.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct GroupDifference {
    /// The group (entity path, e.g. `state/displacement/w`).
    pub group: String,
    /// Channels of the group present in both runs.
    pub channels: usize,
    /// Largest |a| over the group and the common steps (the scale of the differences).
    pub peak_a: f64,
    /// Largest |a − b|.
    pub peak_difference: f64,
    /// RMS of a − b over every channel and common step.
    pub rms_difference: f64,
    /// The channel and step of the largest difference.
    pub worst: Option<(String, i64)>,
}

/// The result of a comparison.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// `study/run` of run a.
    pub a: String,
    /// `study/run` of run b.
    pub b: String,
    /// Steps recorded in a, in b and in both.
    pub steps: (usize, usize, usize),
    /// Largest |t_a − t_b| over the common steps, s.
    pub max_time_offset_s: f64,
    /// Per group, sorted by name.
    pub groups: Vec<GroupDifference>,
    /// Channels only in a (`group:label`).
    pub only_in_a: Vec<String>,
    /// Channels only in b.
    pub only_in_b: Vec<String>,
}

impl Comparison {
    /// A markdown table of the differences.
    pub fn table(&self) -> String {
        let mut out = format!(
            "# a = {} vs b = {}\n\nsteps: {} in a, {} in b, {} compared; largest time offset {:.3e} s\n\n\
             | channel group | channels | peak abs a | peak abs(a−b) | RMS(a−b) | worst channel @ step |\n\
             |---|---:|---:|---:|---:|---|\n",
            self.a, self.b, self.steps.0, self.steps.1, self.steps.2, self.max_time_offset_s
        );
        for g in &self.groups {
            let worst = g
                .worst
                .as_ref()
                .map(|(c, s)| format!("{c} @ {s}"))
                .unwrap_or_default();
            out.push_str(&format!(
                "| {} | {} | {:.4e} | {:.4e} | {:.4e} | {} |\n",
                g.group, g.channels, g.peak_a, g.peak_difference, g.rms_difference, worst
            ));
        }
        for (which, channels) in [("a", &self.only_in_a), ("b", &self.only_in_b)] {
            if !channels.is_empty() {
                out.push_str(&format!("\nonly in {which}: {}", channel_summary(channels)));
            }
        }
        out
    }
}

/// Most groups listed by [`channel_summary`]; the rest are counted.
const LISTED_GROUPS: usize = 24;
/// Most labels shown per group by [`channel_summary`].
const SHOWN_LABELS: usize = 3;

/// Channels (`group:label`) in a few lines: counted per group of their first two path
/// components (`forces/tank_fwd`, `state/displacement`), each with its first labels. Two runs
/// of different studies differ by thousands of channels, which were one line of 100 kB.
fn channel_summary(channels: &[String]) -> String {
    let mut groups: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for channel in channels {
        let (group, label) = channel.split_once(':').unwrap_or((channel.as_str(), ""));
        let parts: Vec<&str> = group.splitn(3, '/').collect();
        let prefix = parts[..parts.len().min(2)].join("/");
        // what follows the prefix, with the label unless the path already ends with it
        let rest = parts.get(2).copied().unwrap_or("");
        let shown = match (rest.is_empty(), label.is_empty() || rest.ends_with(label)) {
            (true, _) => label.to_string(),
            (false, true) => rest.to_string(),
            (false, false) => format!("{rest}:{label}"),
        };
        groups.entry(prefix).or_default().push(shown);
    }
    let mut out = format!(
        "{} channel(s) in {} group(s)\n",
        channels.len(),
        groups.len()
    );
    for (group, labels) in groups.iter().take(LISTED_GROUPS) {
        let mut shown: Vec<&str> = labels
            .iter()
            .take(SHOWN_LABELS)
            .map(String::as_str)
            .collect();
        if labels.len() > SHOWN_LABELS {
            shown.push("…");
        }
        out.push_str(&format!(
            "- {group}: {} ({})\n",
            labels.len(),
            shown.join(", ")
        ));
    }
    if groups.len() > LISTED_GROUPS {
        out.push_str(&format!(
            "- … and {} more group(s)\n",
            groups.len() - LISTED_GROUPS
        ));
    }
    out
}

/// Every `(group, label)` of the step-rate channels of both runs, numbered once: a step's
/// values are then a vector over these keys instead of a map of strings.
#[derive(Default)]
struct Keys {
    of: HashMap<(String, String), usize>,
    /// Per key: its group's number and its label.
    key_group: Vec<usize>,
    key_label: Vec<String>,
    /// Group paths by number.
    groups: Vec<String>,
    group_of: HashMap<String, usize>,
}

impl Keys {
    fn key(&mut self, group: &str, label: &str) -> usize {
        if let Some(&k) = self.of.get(&(group.to_string(), label.to_string())) {
            return k;
        }
        let g = match self.group_of.get(group) {
            Some(&g) => g,
            None => {
                self.groups.push(group.to_string());
                self.group_of
                    .insert(group.to_string(), self.groups.len() - 1);
                self.groups.len() - 1
            }
        };
        let k = self.key_group.len();
        self.of.insert((group.to_string(), label.to_string()), k);
        self.key_group.push(g);
        self.key_label.push(label.to_string());
        k
    }

    /// Per channel of `plan`: (value offset, key) of every label of its groups; empty for
    /// per-iteration channels.
    fn targets(&mut self, plan: &RecordedPlan) -> Vec<Vec<(usize, usize)>> {
        plan.plan
            .channels
            .iter()
            .map(|channel| {
                if channel.rate != Rate::Step {
                    return Vec::new();
                }
                let mut out = Vec::new();
                for g in &channel.groups {
                    for (k, label) in g.labels.iter().enumerate() {
                        out.push((g.start + k, self.key(&g.path, label)));
                    }
                }
                out
            })
            .collect()
    }

    fn name(&self, key: usize) -> String {
        format!(
            "{}:{}",
            self.groups[self.key_group[key]], self.key_label[key]
        )
    }
}

/// The step-level values of one recorded step, by key ([`Keys`]); `present[k]`: whether the
/// step has a value for key k.
struct StepBundle {
    step: i64,
    time_s: f64,
    values: Vec<f64>,
    present: Vec<bool>,
}

/// Reads a recording step by step (a step ends with its `/newton/step` message), streaming
/// its file.
struct StepReader {
    stream: MessageFile,
    recorded: RecordedPlan,
    /// Per plan channel: (value offset, key).
    targets: Vec<Vec<(usize, usize)>>,
    keys: usize,
    current: Option<StepBundle>,
}

impl StepReader {
    fn new(
        path: &Path,
        label: Option<&str>,
        recorded: RecordedPlan,
        targets: Vec<Vec<(usize, usize)>>,
    ) -> Result<Self, RecordingError> {
        Ok(Self {
            stream: MessageFile::open_showing(path, label)?,
            recorded,
            targets,
            keys: 0,
            current: None,
        })
    }

    fn next_step(&mut self) -> Result<Option<StepBundle>, RecordingError> {
        for message in self.stream.by_ref() {
            let message = message?;
            let Some((c, values)) = self.recorded.decode(&message)? else {
                continue;
            };
            let channel = &self.recorded.plan.channels[c];
            if channel.rate != Rate::Step {
                continue;
            }
            let keys = self.keys;
            let bundle = self.current.get_or_insert_with(|| StepBundle {
                step: message.sequence as i64,
                time_s: message.log_time as f64 * 1e-9,
                values: vec![0.0; keys],
                present: vec![false; keys],
            });
            for &(offset, key) in &self.targets[c] {
                if let Some(&v) = values.get(offset) {
                    bundle.values[key] = v;
                    bundle.present[key] = true;
                }
            }
            if channel.key == ChannelKey::NewtonStep {
                return Ok(self.current.take());
            }
        }
        Ok(self.current.take())
    }
}

#[derive(Default)]
struct Accumulator {
    peak_a: f64,
    peak_difference: f64,
    sum_squares: f64,
    count: u64,
    /// The key and step of the largest difference.
    worst: Option<(usize, i64)>,
}

/// Compares recordings `a` and `b` (MCAP files); with `rrd`, writes both into one `.rrd`
/// under `compare/a/` and `compare/b/` with the table at `compare/table`.
pub fn compare(a: &Path, b: &Path, rrd: Option<&Path>) -> Result<Comparison, RecordingError> {
    let head_a = RecordingHead::from_file(a)?;
    let head_b = RecordingHead::from_file(b)?;
    let meta_a = RunMetadata::of_archive(&head_a, a)?;
    let meta_b = RunMetadata::of_archive(&head_b, b)?;
    let (plan_a, plan_b) = (
        RecordedPlan::from_head(&head_a, &meta_a)?,
        RecordedPlan::from_head(&head_b, &meta_b)?,
    );
    let mut keys = Keys::default();
    let (targets_a, targets_b) = (keys.targets(&plan_a), keys.targets(&plan_b));
    let key_count = keys.key_group.len();
    // a's bytes show the comparison's progress (b is read in step with it)
    let mut reader_a = StepReader::new(a, Some("compare"), plan_a, targets_a)?;
    let mut reader_b = StepReader::new(b, None, plan_b, targets_b)?;
    reader_a.keys = key_count;
    reader_b.keys = key_count;
    let mut accumulators: Vec<Accumulator> = (0..keys.groups.len())
        .map(|_| Accumulator::default())
        .collect();
    // per key: seen in both runs at a common step, only in a, only in b
    let mut in_both = vec![false; key_count];
    let mut only_a = vec![false; key_count];
    let mut only_b = vec![false; key_count];
    let (mut count_a, mut count_b, mut common) = (0usize, 0usize, 0usize);
    let mut max_offset = 0.0f64;
    let mut next_a = reader_a.next_step()?;
    let mut next_b = reader_b.next_step()?;
    count_a += next_a.is_some() as usize;
    count_b += next_b.is_some() as usize;
    while let (Some(sa), Some(sb)) = (&next_a, &next_b) {
        if sa.step < sb.step {
            next_a = reader_a.next_step()?;
            count_a += next_a.is_some() as usize;
            continue;
        }
        if sb.step < sa.step {
            next_b = reader_b.next_step()?;
            count_b += next_b.is_some() as usize;
            continue;
        }
        common += 1;
        max_offset = max_offset.max((sa.time_s - sb.time_s).abs());
        for key in 0..key_count {
            match (sa.present[key], sb.present[key]) {
                (true, true) => {
                    let (va, vb) = (sa.values[key], sb.values[key]);
                    let acc = &mut accumulators[keys.key_group[key]];
                    let d = va - vb;
                    acc.peak_a = acc.peak_a.max(va.abs());
                    if d.abs() > acc.peak_difference || (d.is_nan() && acc.worst.is_none()) {
                        acc.peak_difference = d.abs();
                        acc.worst = Some((key, sa.step));
                    }
                    acc.sum_squares += d * d;
                    acc.count += 1;
                    in_both[key] = true;
                }
                (true, false) => only_a[key] = true,
                (false, true) => only_b[key] = true,
                (false, false) => {}
            }
        }
        next_a = reader_a.next_step()?;
        count_a += next_a.is_some() as usize;
        next_b = reader_b.next_step()?;
        count_b += next_b.is_some() as usize;
    }
    while next_a.is_some() {
        next_a = reader_a.next_step()?;
        count_a += next_a.is_some() as usize;
    }
    while next_b.is_some() {
        next_b = reader_b.next_step()?;
        count_b += next_b.is_some() as usize;
    }
    // the comparison's progress bar goes before the overlay's replays draw theirs
    drop((reader_a, reader_b));
    let mut groups: BTreeMap<String, GroupDifference> = BTreeMap::new();
    for (g, acc) in accumulators.into_iter().enumerate() {
        let channels = (0..key_count)
            .filter(|&k| keys.key_group[k] == g && in_both[k])
            .count();
        if channels == 0 {
            continue; // no value compared (only in one run)
        }
        groups.insert(
            keys.groups[g].clone(),
            GroupDifference {
                group: keys.groups[g].clone(),
                channels,
                peak_a: acc.peak_a,
                peak_difference: acc.peak_difference,
                rms_difference: if acc.count > 0 {
                    (acc.sum_squares / acc.count as f64).sqrt()
                } else {
                    0.0
                },
                worst: acc.worst.map(|(k, step)| (keys.key_label[k].clone(), step)),
            },
        );
    }
    let names = |flags: &[bool]| -> Vec<String> {
        let set: std::collections::BTreeSet<String> = (0..key_count)
            .filter(|&k| flags[k])
            .map(|k| keys.name(k))
            .collect();
        set.into_iter().collect()
    };
    let comparison = Comparison {
        a: meta_a.name.clone(),
        b: meta_b.name.clone(),
        steps: (count_a, count_b, common),
        max_time_offset_s: max_offset,
        groups: groups.into_values().collect(),
        only_in_a: names(&only_a),
        only_in_b: names(&only_b),
    };
    if let Some(path) = rrd {
        let id = format!("compare/{}-vs-{}", meta_a.name, meta_b.name);
        let rec = open_rrd(path, &id, &id)?;
        rec.log_static(
            "compare/table",
            &rerun::archetypes::TextDocument::from_markdown(comparison.table()),
        )
        .map_err(|e| RecordingError::Rerun(e.to_string()))?;
        for (prefix, label, path, head, palette) in [
            ("compare/a/", "a ", a, &head_a, &RUN_A_COLOURS),
            ("compare/b/", "b ", b, &head_b, &RUN_B_COLOURS),
        ] {
            let mut sink = RerunSink::new(
                rec.clone(),
                prefix,
                super::settings::DEFAULT_BLOCK_STEPS,
                None,
            )
            .with_label_prefix(label)
            .with_series_colours(palette)
            .without_blueprint();
            let shown = format!("overlay {}", label.trim());
            replay::replay_into(
                head,
                MessageFile::open_showing(path, Some(&shown))?,
                &mut sink,
            )?;
            sink.finish()?;
        }
        let modal: Vec<String> = comparison
            .groups
            .iter()
            .map(|g| g.group.clone())
            .filter(|g| g.starts_with("hull/modal/") && g.ends_with("/q"))
            .collect();
        super::blueprint_builder::send_layout(&rec, &compare_layout(&modal), TIME_TIMELINE)?;
        rec.flush_blocking()
            .map_err(|e| RecordingError::Rerun(e.to_string()))?;
    }
    Ok(comparison)
}

/// Run a's series: blues (RGBA), in the order of a plot's series.
pub const RUN_A_COLOURS: [u32; 4] = [0x1F77_B4FF, 0x0B3D_91FF, 0x6BAE_D6FF, 0x3182_BDFF];
/// Run b's series: oranges and reds (RGBA).
pub const RUN_B_COLOURS: [u32; 4] = [0xFF7F_0EFF, 0xD627_28FF, 0xFDAE_6BFF, 0xA636_03FF];

/// A layout for comparisons: a and b overlaid in each plot (a in blues, b in oranges), both
/// scenes in 3-D, the difference table. `modal`: the modal coordinate groups
/// (`hull/modal/<mode>/q`) the runs share (a view query names whole entities or subtrees,
/// no wildcard inside a path).
fn compare_layout(modal: &[String]) -> super::blueprint_builder::Node {
    use super::blueprint_builder::{Node, ViewSpec};
    let both = |s: &str| [format!("+ /compare/a/{s}"), format!("+ /compare/b/{s}")];
    let plot = |name: &str, s: &str| Node::View(ViewSpec::time_series(name).with_contents(both(s)));
    let rising =
        |name: &str, s: &str| Node::View(ViewSpec::rising_series(name).with_contents(both(s)));
    let plots = vec![
        Node::View(
            ViewSpec::time_series("Modal coordinates q (kg^½ m), a (blue) and b (orange)")
                .with_contents(modal.iter().flat_map(|m| both(m))),
        ),
        rising("Energy totals (J), a and b", "energy/totals"),
        rising("Dissipated by mechanism (J), a and b", "energy/dissipated"),
        plot(
            "log10 relative Newton residual, a and b",
            "newton/log10/relative_residual",
        ),
    ];
    let left = vec![
        Node::View(ViewSpec::text("Differences").with_origin("/compare/table")),
        Node::View(
            ViewSpec::spatial_3d("Scenes a and b")
                .with_origin("/")
                .with_contents(both("scene/**")),
        ),
    ];
    Node::horizontal(
        vec![Node::tabs(left), Node::grid(plots, 1)],
        vec![0.45, 0.55],
    )
}

#[cfg(test)]
mod tests {
    use super::super::blueprint_builder::Node;

    fn queries(node: &Node, out: &mut Vec<String>) {
        match node {
            Node::View(v) => out.extend(v.contents().iter().cloned()),
            Node::Container { children, .. } => children.iter().for_each(|c| queries(c, out)),
        }
    }

    #[test]
    fn the_compare_layout_names_whole_entities() {
        let modal = vec!["hull/modal/vertical_2node/q".to_string()];
        let mut q = Vec::new();
        queries(&super::compare_layout(&modal), &mut q);
        assert!(q.contains(&"+ /compare/a/hull/modal/vertical_2node/q".to_string()));
        assert!(q.contains(&"+ /compare/b/hull/modal/vertical_2node/q".to_string()));
        // a `*` inside a path matches nothing in Rerun's queries (only a trailing `/**`)
        for query in &q {
            let body = query.trim_end_matches("/**");
            assert!(!body.contains('*'), "{query}");
        }
    }
}

#[cfg(test)]
mod summary_tests {
    use super::channel_summary;

    #[test]
    fn thousands_of_channels_only_in_one_run_are_counted_per_group_in_a_few_lines() {
        let mut channels = Vec::new();
        for tank in ["tank_aft", "tank_fwd"] {
            for mode in 1..=300 {
                channels.push(format!("forces/{tank}/spring/w:node{mode:03}"));
                channels.push(format!(
                    "diagnostics/{tank}/mode{mode}_force_n:mode{mode}_force_n"
                ));
            }
        }
        channels.push("bubble/centre:x".to_string());
        let shown = channel_summary(&channels);
        assert!(shown.len() < 2_000, "{} bytes:\n{shown}", shown.len());
        let lines: Vec<&str> = shown.lines().collect();
        assert_eq!(lines[0], "1201 channel(s) in 5 group(s)");
        assert_eq!(lines[1], "- bubble/centre: 1 (x)");
        assert_eq!(
            lines[2],
            "- diagnostics/tank_aft: 300 (mode1_force_n, mode2_force_n, mode3_force_n, …)"
        );
        assert_eq!(
            lines[4],
            "- forces/tank_aft: 300 (spring/w:node001, spring/w:node002, spring/w:node003, …)"
        );
        // past the listed groups, a count
        let many: Vec<String> = (0..100).map(|g| format!("group{g:03}/x:y")).collect();
        let shown = channel_summary(&many);
        assert!(shown.ends_with("- … and 76 more group(s)\n"), "{shown}");
    }
}
