//! What a recording keeps: level, decimation and a traced step range.

use super::RecordingError;
use crate::error::InvalidField;
use std::fmt;
use std::str::FromStr;

/// How much is recorded for each recorded step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordingLevel {
    /// Everything of `steps`, plus the residual vector of every Newton iteration.
    Full,
    /// State x, v, a of every DOF, every force component per DOF, the deformed hull, model
    /// scalars, energy, section loads, modal coordinates and the norms of every Newton iteration.
    #[default]
    Steps,
    /// Energy ledger, model scalars (bubble), modal coordinates, section loads and Newton
    /// iterations per step; no per-DOF vectors.
    Summary,
}

impl RecordingLevel {
    /// `full`, `steps` or `summary`.
    pub fn as_str(self) -> &'static str {
        match self {
            RecordingLevel::Full => "full",
            RecordingLevel::Steps => "steps",
            RecordingLevel::Summary => "summary",
        }
    }
}

impl fmt::Display for RecordingLevel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for RecordingLevel {
    type Err = RecordingError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "full" => Ok(RecordingLevel::Full),
            "steps" => Ok(RecordingLevel::Steps),
            "summary" => Ok(RecordingLevel::Summary),
            other => Err(RecordingError::InvalidSetting(InvalidField::new(
                "recording.level",
                other,
                "expected one of full, steps, summary",
            ))),
        }
    }
}

/// A half-open range of step indices `start..end` recorded at level `full` (every step, every
/// residual vector), whatever the level and the decimation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StepRange {
    /// First traced step.
    pub start: usize,
    /// One past the last traced step.
    pub end: usize,
}

impl StepRange {
    /// Whether `step` is traced.
    pub fn contains(&self, step: usize) -> bool {
        (self.start..self.end).contains(&step)
    }
}

impl fmt::Display for StepRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

impl FromStr for StepRange {
    type Err = RecordingError;
    /// Parses `A..B` (half-open: A up to B − 1, as Rust's ranges) or `A..=B` (B included).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let invalid = |reason: &str| {
            RecordingError::InvalidSetting(InvalidField::new("recording.trace", s, reason))
        };
        let (a, b) = s
            .split_once("..")
            .ok_or_else(|| invalid("expected A..B (steps A to B − 1) or A..=B (steps A to B)"))?;
        let start = a
            .trim()
            .parse()
            .map_err(|_| invalid("A is not a step index"))?;
        let (b, inclusive) = match b.strip_prefix('=') {
            Some(b) => (b, true),
            None => (b, false),
        };
        let last: usize = b
            .trim()
            .parse()
            .map_err(|_| invalid("B is not a step index"))?;
        let end = if inclusive {
            last.checked_add(1)
                .ok_or_else(|| invalid("B is too large"))?
        } else {
            last
        };
        let range = StepRange { start, end };
        range.validate()?;
        Ok(range)
    }
}

impl StepRange {
    fn validate(&self) -> Result<(), RecordingError> {
        if self.end <= self.start {
            return Err(RecordingError::InvalidSetting(InvalidField::new(
                "recording.trace",
                self,
                "the range is empty: B must exceed A",
            )));
        }
        Ok(())
    }
}

fn default_every() -> usize {
    1
}
fn default_true() -> bool {
    true
}
fn default_deformation_scale() -> f64 {
    100.0
}
/// The default of [`RecordingSettings::block_steps`], also what a replay or a comparison of
/// archived runs sends its `.rrd` with.
pub(crate) const DEFAULT_BLOCK_STEPS: usize = 1_000_000;
fn default_block_steps() -> usize {
    DEFAULT_BLOCK_STEPS
}

/// Recording settings (the `[recording]` table of a run configuration).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordingSettings {
    /// What is recorded per recorded step. Default `steps`.
    #[serde(default)]
    pub level: RecordingLevel,
    /// Record every N-th step (step 0 and the last step always). Default 1.
    #[serde(default = "default_every")]
    pub every: usize,
    /// Steps recorded at level `full` regardless of `level` and `every`. Default none.
    #[serde(default)]
    pub trace: Option<StepRange>,
    /// Write a Rerun `.rrd` file. Default true.
    #[serde(default = "default_true")]
    pub rerun: bool,
    /// Write an MCAP file. Default true.
    #[serde(default = "default_true")]
    pub mcap: bool,
    /// Factor on the hull displacements in the 3-D view of the deformed hull, dimensionless.
    /// Default 100 (whipping displacements are centimetres on a hull of tens of metres).
    #[serde(default = "default_deformation_scale")]
    pub deformation_scale: f64,
    /// Length of the force arrows in the 3-D view per newton, m/N. Default none: each step's
    /// largest arrow is drawn at a tenth of the hull length (the magnitudes are in `forces/`).
    #[serde(default)]
    pub force_arrow_scale_m_per_n: Option<f64>,
    /// Steps after which everything buffered for Rerun is sent, whatever its size. An entity's
    /// rows are sent alone when they hold 4 MiB, the largest entities when all buffers hold
    /// 24 MiB (few, large chunks: the `.rrd` footer's index, held until the file closes, grows
    /// per chunk), everything at least every 10 s of wall time (what a crash can lose of the
    /// `.rrd`), and everything, streaming live, every 250 ms. Default 1 000 000 (was 20 000: a
    /// chunk per entity every 20 000 steps made half of a long run's chunks).
    #[serde(default = "default_block_steps")]
    pub block_steps: usize,
    /// Also stream the Rerun recording live to a viewer at this gRPC URL (`""`: the default
    /// `rerun+http://127.0.0.1:9876/proxy`), beside the `.rrd` file. Default: no live stream.
    #[serde(default)]
    pub connect: Option<String>,
    /// Also spawn a Rerun viewer (the `rerun` executable on PATH) and stream to it live, beside
    /// the `.rrd` file. Default false.
    #[serde(default)]
    pub spawn: bool,
    /// The viewer layout: a study's (`sloshing`, `internal_absorber`, `damping_budget`, …: its
    /// first tab), or `newton` (the run's study layout, opened on the Newton tab on the
    /// `newton_iteration` timeline). Default: the run's own study.
    #[serde(default)]
    pub layout: Option<String>,
}

impl Default for RecordingSettings {
    fn default() -> Self {
        Self {
            level: RecordingLevel::default(),
            every: default_every(),
            trace: None,
            rerun: true,
            mcap: true,
            deformation_scale: default_deformation_scale(),
            force_arrow_scale_m_per_n: None,
            block_steps: default_block_steps(),
            connect: None,
            spawn: false,
            layout: None,
        }
    }
}

impl RecordingSettings {
    /// Settings at `level`, everything else default.
    pub fn with_level(level: RecordingLevel) -> Self {
        Self {
            level,
            ..Self::default()
        }
    }

    /// Refuses settings that cannot be honoured.
    pub fn validate(&self) -> Result<(), RecordingError> {
        if self.every == 0 {
            return Err(RecordingError::InvalidSetting(InvalidField::new(
                "recording.every",
                "0",
                "decimation must be at least 1 (every step)",
            )));
        }
        if self.block_steps == 0 {
            return Err(RecordingError::InvalidSetting(InvalidField::new(
                "recording.block_steps",
                "0",
                "a block holds at least one step",
            )));
        }
        if !(self.deformation_scale.is_finite() && self.deformation_scale > 0.0) {
            return Err(RecordingError::InvalidSetting(InvalidField::new(
                "recording.deformation_scale",
                self.deformation_scale,
                "must be finite and positive",
            )));
        }
        if let Some(layout) = &self.layout {
            let known = super::blueprint::LAYOUT_NAMES;
            if !known.contains(&layout.as_str()) {
                return Err(RecordingError::InvalidSetting(InvalidField::new(
                    "recording.layout",
                    layout,
                    format!("not a layout; one of {}", known.join(", ")),
                )));
            }
        }
        if let Some(s) = self.force_arrow_scale_m_per_n {
            if !(s.is_finite() && s > 0.0) {
                return Err(RecordingError::InvalidSetting(InvalidField::new(
                    "recording.force_arrow_scale_m_per_n",
                    s,
                    "must be finite and positive",
                )));
            }
        }
        if let Some(t) = &self.trace {
            t.validate()?;
        }
        Ok(())
    }

    /// Checks that a viewer listens at [`RecordingSettings::connect`] (if set; empty is the
    /// default URL), before any run starts: a run does not block on a missing viewer, and a
    /// study does not create its run folder for a stream that cannot be opened.
    pub fn check_viewer(&self) -> Result<(), RecordingError> {
        if self.spawn && !on_path("rerun") {
            // a study ran on, made its run folder and failed every case with Rerun's message
            return Err(RecordingError::InvalidSetting(InvalidField::new(
                "--spawn",
                "rerun",
                "no `rerun` viewer executable on PATH: install the one of this version \
                 (`pip3 install rerun-sdk==0.36.3`, or `cargo binstall rerun-cli@0.36.3`), or \
                 record without --spawn and open the run's .rrd later",
            )));
        }
        match self.connect.as_deref() {
            None => Ok(()),
            Some("") => super::rerun_stream::viewer_listening(rerun::DEFAULT_CONNECT_URL),
            Some(url) => super::rerun_stream::viewer_listening(url),
        }
    }

    /// Whether `step` is traced at level `full`.
    pub fn traced(&self, step: usize) -> bool {
        self.trace.is_some_and(|t| t.contains(step))
    }

    /// The level a step is recorded at, or `None` when decimation skips it (step 0 is always
    /// recorded; the last step is added at the end of the run).
    pub fn level_of(&self, step: usize) -> Option<RecordingLevel> {
        if self.traced(step) {
            Some(RecordingLevel::Full)
        } else if step.is_multiple_of(self.every) {
            Some(self.level)
        } else {
            None
        }
    }
}

/// Whether an executable file `name` is in a folder of `PATH`.
fn on_path(name: &str) -> bool {
    use std::os::unix::fs::PermissionsExt;
    std::env::var_os("PATH").is_some_and(|path| {
        std::env::split_paths(&path).any(|dir| {
            std::fs::metadata(dir.join(name))
                .is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_refuses() {
        assert_eq!(
            "full".parse::<RecordingLevel>().unwrap(),
            RecordingLevel::Full
        );
        assert!("everything".parse::<RecordingLevel>().is_err());
        assert_eq!(
            "10..20".parse::<StepRange>().unwrap(),
            StepRange { start: 10, end: 20 }
        );
        assert!("20..10".parse::<StepRange>().is_err());
        // A..=B includes B; A..B stops before it
        let inclusive: StepRange = "10..=20".parse().unwrap();
        assert!(inclusive.contains(20) && !inclusive.contains(21) && inclusive.contains(10));
        let half_open: StepRange = "10..20".parse().unwrap();
        assert!(half_open.contains(19) && !half_open.contains(20));
        assert!("5..=5".parse::<StepRange>().unwrap().contains(5));
        assert!("10-20".parse::<StepRange>().is_err());
        let s: RecordingSettings =
            toml::from_str("level = \"summary\"\nevery = 5\ntrace = { start = 3, end = 6 }")
                .unwrap();
        assert_eq!(s.level_of(10), Some(RecordingLevel::Summary));
        assert_eq!(s.level_of(11), None);
        assert_eq!(s.level_of(4), Some(RecordingLevel::Full));
        assert!(RecordingSettings {
            every: 0,
            ..Default::default()
        }
        .validate()
        .is_err());
    }
}
