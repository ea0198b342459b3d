//! The sweep file: a base (a run config, or a study file and one of its cases) and the
//! parameters that vary, by config path.
//!
//! ```toml
//! [sweep]
//! name = "standoff_depth"
//! description = "stand-off × depth for the default submarine"
//! record = "none"          # full | steps | summary | none (default summary)
//! design = "grid"          # grid (every combination) or latin_hypercube
//! # samples = 20; seed = 7 # latin_hypercube only
//!
//! [base]
//! study = "../bubble_pulse.toml"   # relative to this file; or `config = "run.toml"`
//! case = "no_damping"
//!
//! [[parameter]]
//! path = "undex.standoff_below_keel_m"     # derived: sets bubble.depth_m
//! linear = { start = 10.0, stop = 40.0, count = 4 }
//!
//! [[parameter]]
//! path = "environment.hull_axis_depth_m"
//! values = [50.0, 100.0]
//!
//! [[parameter]]
//! path = "damping"
//! values = [[], [{ kind = "modal", zeta = 0.01 }]]
//! labels = ["none", "modal_1pct"]
//! ```

use super::error::SweepError;

/// `[sweep]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepHeader {
    /// Sweep name (its folder is `<out>/<name>/`): letters, digits, `.`, `_`, `-`.
    pub name: String,
    /// What the sweep asks.
    #[serde(default)]
    pub description: String,
    /// Recording level of every point: `full`, `steps`, `summary` or `none`. Default `summary`.
    #[serde(default = "default_record")]
    pub record: String,
    /// How the points are chosen. Default `grid`.
    #[serde(default)]
    pub design: DesignKind,
    /// Number of points of a Latin hypercube.
    #[serde(default)]
    pub samples: Option<usize>,
    /// Seed of a Latin hypercube (same seed, same points). Default 1.
    #[serde(default)]
    pub seed: Option<u64>,
}

fn default_record() -> String {
    "summary".into()
}

/// How the points are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignKind {
    /// Every combination of the parameters' values (the first parameter varies slowest).
    #[default]
    Grid,
    /// A Latin hypercube of `samples` points drawn with `seed`.
    LatinHypercube,
}

/// `[base]`: a run config, or a study file and one of its cases.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// A run config (TOML), relative to the sweep file.
    #[serde(default)]
    pub config: Option<String>,
    /// A study file, relative to the sweep file.
    #[serde(default)]
    pub study: Option<String>,
    /// The study's case (default: its first).
    #[serde(default)]
    pub case: Option<String>,
}

/// A linear range: `count` values from `start` to `stop` inclusive.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearRange {
    /// First value (in the parameter's unit).
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (≥ 1; 1 gives `start`).
    pub count: usize,
}

/// A continuous interval for a Latin hypercube.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Interval {
    /// Lower bound (in the parameter's unit).
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// Sample uniformly in log(value) (both bounds > 0). Default false.
    #[serde(default)]
    pub log: bool,
}

/// One `[[parameter]]`: a config path and its values (exactly one of `values`, `linear`, `log`,
/// `interval`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// Config path (`bubble.mass_kg`, `damping[0].zeta`, `hydro.drag.model`), or a derived
    /// UNDEX parameter (`undex.standoff_below_keel_m`, `undex.horizontal_offset_m`).
    pub path: String,
    /// Column name in the table. Default: the path.
    #[serde(default)]
    pub name: Option<String>,
    /// Explicit values (any TOML value the path accepts).
    #[serde(default)]
    pub values: Option<Vec<toml::Value>>,
    /// Labels of `values` in the table (needed for tables and lists, optional otherwise).
    #[serde(default)]
    pub labels: Option<Vec<String>>,
    /// Evenly spaced values.
    #[serde(default)]
    pub linear: Option<LinearRange>,
    /// Geometrically spaced values (start, stop > 0).
    #[serde(default)]
    pub log: Option<LinearRange>,
    /// A continuous interval (Latin hypercube only).
    #[serde(default)]
    pub interval: Option<Interval>,
}

/// A whole sweep file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// The header.
    pub sweep: SweepHeader,
    /// The base.
    pub base: BaseSpec,
    /// The parameters (at least one).
    #[serde(default)]
    pub parameter: Vec<ParameterSpec>,
}

impl SweepFile {
    /// Parses a sweep file; `source_name` is used in messages.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, SweepError> {
        toml::from_str(text).map_err(|e| {
            // a study or a run config given to `sweep`: say what it is and what runs it
            let hint = match text.parse::<toml::Table>() {
                Ok(t) if !t.contains_key("sweep") && t.contains_key("study") => format!(
                    "\n(this is a study file: run it with `whipsim run --config {source_name}`; a \
                     sweep file has [sweep], [base] study = … and [[parameter]]s)"
                ),
                Ok(t) if !t.contains_key("sweep") => format!(
                    "\n(no [sweep] table: if this is a run config, run it with `whipsim run \
                     --config {source_name}`)"
                ),
                _ => String::new(),
            };
            SweepError::Parse {
                source_name: source_name.to_string(),
                message: format!("{e}{hint}"),
            }
        })
    }

    /// Reads and parses a file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, SweepError> {
        let text =
            crate::config::read_bounded(path, crate::config::MAX_CONFIG_BYTES).map_err(|e| {
                SweepError::Unreadable {
                    path: path.display().to_string(),
                    message: e,
                }
            })?;
        Self::from_toml(&text, &path.display().to_string())
    }
}
