//! The one driver of every run: `whipsim run`, every study binary and `whipsim` itself share
//! these options and go through [`run_file`], whatever the file is — a study (`[study]` and
//! cases), a plain run config (recorded as a one-case study), the damping budget (`studies =
//! [...]`) or a measured comparison (`measured_csv = ...`).

use super::config::{CaseSpec, StudyFile, StudyHeader};
use crate::config::RunConfig;
use crate::recording::{RecordingLevel, RecordingSettings, StepRange};
use std::path::{Path, PathBuf};

/// What a run records.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum RecordChoice {
    /// Everything of `steps`, plus the residual vector of every Newton iteration.
    Full,
    /// Every state variable and force component per step, and the Newton norms.
    Steps,
    /// Energy, bubble, modal coordinates, section loads and Newton counts per step.
    Summary,
    /// No `.rrd`/`.mcap` (the study's summary and figures only).
    None,
}

fn parse_range(s: &str) -> Result<StepRange, String> {
    s.parse()
        .map_err(|e: crate::recording::RecordingError| e.to_string())
}

fn parse_at_least_one(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("{e}: a whole number ≥ 1")),
    }
}

/// The options of every run.
#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// What is recorded (default `steps`; `summary` for the damping budget).
    #[arg(long, value_enum)]
    pub record: Option<RecordChoice>,
    /// Record every N-th step, N ≥ 1 (step 0 and the last step always).
    #[arg(long, default_value_t = 1, value_parser = parse_at_least_one)]
    pub every: usize,
    /// Full Newton iteration traces (residual vectors) for steps A..B only, e.g. `100..120`.
    #[arg(long, value_parser = parse_range)]
    pub trace_steps: Option<StepRange>,
    /// Root folder of the recordings.
    #[arg(long, default_value = "recordings")]
    pub out: PathBuf,
    /// Cases run at once, ≥ 1 (default: the machine's cores).
    #[arg(long, value_parser = parse_at_least_one)]
    pub jobs: Option<usize>,
    /// Run only this case (repeatable).
    #[arg(long = "case")]
    pub cases: Vec<String>,
    /// Skip the static plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print the summary as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also stream live to a Rerun viewer at this gRPC URL (`default`:
    /// rerun+http://127.0.0.1:9876/proxy), beside the .rrd files.
    #[arg(long)]
    pub connect: Option<String>,
    /// Also spawn a Rerun viewer (`rerun` on PATH, e.g. from `pip install rerun-sdk==0.36.3`)
    /// and stream to it live.
    #[arg(long)]
    pub spawn: bool,
    /// Accept a model past the default size limit (2 GB, 2 min of set-up, 2 h in all, by the
    /// cost estimate printed before a large run), up to the hard limit (16 GB, 7 days).
    #[arg(long)]
    pub allow_large: bool,
    /// The Rerun layout: a study's (`sloshing`, `damping_budget`, …) or `newton` (open on the
    /// Newton tab, on the newton_iteration timeline). Default: the run's study.
    #[arg(long)]
    pub layout: Option<String>,
}

impl RunArgs {
    /// The recording settings, `None` for `--record none`.
    pub fn recording(&self, default: RecordChoice) -> anyhow::Result<Option<RecordingSettings>> {
        let level = match self.record.unwrap_or(default) {
            RecordChoice::None => {
                // an option of the recording with nothing recorded did nothing, silently (a
                // trace asked for was not written; a viewer asked for was never opened)
                let given = [
                    ("--trace-steps", self.trace_steps.is_some()),
                    ("--every", self.every != 1),
                    ("--connect", self.connect.is_some()),
                    ("--spawn", self.spawn),
                    ("--layout", self.layout.is_some()),
                ];
                if let Some((option, _)) = given.iter().find(|(_, given)| *given) {
                    return Err(crate::error::InvalidField::new(
                        *option,
                        "given",
                        "shapes a recording, and `--record none` records nothing: give \
                         `--record steps` (or `full`, `summary`), or leave the option out",
                    )
                    .into());
                }
                return Ok(None);
            }
            RecordChoice::Full => RecordingLevel::Full,
            RecordChoice::Steps => RecordingLevel::Steps,
            RecordChoice::Summary => RecordingLevel::Summary,
        };
        let settings = RecordingSettings {
            level,
            every: self.every,
            trace: self.trace_steps,
            connect: self.connect.as_ref().map(|u| {
                if u == "default" {
                    String::new()
                } else {
                    u.clone()
                }
            }),
            spawn: self.spawn,
            layout: self.layout.clone(),
            ..RecordingSettings::default()
        };
        // a refused setting is bad input (exit status 2) named by its option
        settings
            .validate()
            .and_then(|()| settings.check_viewer())
            .map_err(|e| match e {
                crate::recording::RecordingError::InvalidSetting(f) => {
                    let option = match f.path.as_str() {
                        "recording.layout" => "--layout".to_string(),
                        "recording.connect" => "--connect".to_string(),
                        "recording.every" => "--every".to_string(),
                        "recording.trace" => "--trace-steps".to_string(),
                        other => other.to_string(),
                    };
                    anyhow::Error::new(f.at(option))
                }
                other => anyhow::Error::new(other).context("recording settings"),
            })?;
        Ok(Some(settings))
    }
}

/// The files compiled into a binary: the study files by name and the shipped gauge CSV.
#[derive(Debug, Clone, Copy)]
pub struct Embedded<'a> {
    /// `(study name, TOML)`.
    pub studies: &'a [(&'a str, &'a str)],
    /// The synthetic gauge record of the measured comparison.
    pub gauges_csv: &'a str,
}

impl Embedded<'_> {
    /// The study `name`: the file `<name>.toml` beside `beside` if there is one, else the
    /// embedded one.
    pub fn study(&self, name: &str, beside: Option<&Path>) -> anyhow::Result<(String, String)> {
        if let Some(dir) = beside.and_then(Path::parent) {
            let path = dir.join(format!("{name}.toml"));
            if let Ok(text) = std::fs::read_to_string(&path) {
                return Ok((text, path.display().to_string()));
            }
        }
        self.studies
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, t)| (t.to_string(), format!("studies/{n}.toml")))
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "no study `{name}` (known: {})",
                    self.studies
                        .iter()
                        .map(|(n, _)| *n)
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
    }
}

/// What kind of file a TOML text is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A study: `[study]`, `[base]`, `[[case]]`.
    Study,
    /// The damping budget: `studies = [...]`.
    Budget,
    /// A measured comparison: `measured_csv = ...`.
    Comparison,
    /// A parameter sweep: `[sweep]`, `[[parameter]]` (run by `whipsim sweep`, not `run`).
    Sweep,
    /// A plain run config.
    RunConfig,
}

impl FileKind {
    /// Tells the kind from the top-level keys; an unparsable text is a run config (whose
    /// parser then names the error).
    pub fn of(text: &str) -> Self {
        match text.parse::<toml::Table>() {
            Ok(t) if t.contains_key("study") && t.contains_key("base") => FileKind::Study,
            Ok(t) if t.contains_key("studies") => FileKind::Budget,
            Ok(t) if t.contains_key("measured_csv") => FileKind::Comparison,
            Ok(t) if t.contains_key("sweep") && t.contains_key("parameter") => FileKind::Sweep,
            _ => FileKind::RunConfig,
        }
    }
}

/// A plain run config as a study of one case named `run` (recorded to
/// `<out>/<config name>/<run-id>/run/`).
pub fn run_config_study(text: &str, source_name: &str) -> anyhow::Result<StudyFile> {
    let config = RunConfig::from_toml(text, source_name)?;
    config.validate()?;
    // the hull's sections, checked here so that a refused field is named as written in this
    // file (`hull.uniform.…`), not as a study's `base.…`; the study checks every case again
    let hull = config.hull.build()?;
    // what the study checks of each case before its run folder exists, here too: a refusal
    // names the field of this file, and nothing is created for it
    crate::scenario::Scenario::check_against_hull(&config, &hull)?;
    // the config's name names the study folder: checked before any folder exists
    super::config::check_folder_name("name", &config.name)?;
    let mut base: toml::Table = text
        .parse()
        .map_err(|e| anyhow::anyhow!("{source_name}: {e}"))?;
    base.remove("name");
    Ok(StudyFile {
        study: StudyHeader {
            name: config.name.clone(),
            description: format!("run config {source_name}"),
            identification_start_s: None,
            velocity_stations_m: None,
        },
        base,
        case: vec![CaseSpec {
            name: "run".into(),
            description: format!("{source_name} as given"),
            set: None,
        }],
        plain_config: true,
    })
}

/// Runs any whipsim TOML file with the shared options.
pub fn run_file(
    args: &super::StudyArgs,
    text: &str,
    source_name: &str,
    path: Option<&Path>,
    embedded: &Embedded,
) -> anyhow::Result<()> {
    match FileKind::of(text) {
        FileKind::Study => {
            let file = StudyFile::from_toml(text, source_name)?;
            super::cli::run_study_file(args, &file)
        }
        FileKind::RunConfig => {
            super::cli::run_study_file(args, &run_config_study(text, source_name)?)
        }
        FileKind::Budget => super::budget::budget_run(args, text, path, embedded),
        FileKind::Comparison => super::comparison::comparison_run(args, text, path, embedded),
        FileKind::Sweep => Err(sweep_file_refused(source_name)),
    }
}

/// A sweep file given where a run config or study was expected: bad input, with the command
/// that runs it (the parser said "unknown field `sweep`" at its first line).
fn sweep_file_refused(source_name: &str) -> anyhow::Error {
    crate::error::InvalidField::new(
        "--config",
        source_name,
        format!(
            "is a sweep file ([sweep] and [[parameter]]): run it with `whipsim sweep \
             {source_name}`, or check it with `whipsim sweep {source_name} --check`"
        ),
    )
    .into()
}

/// Every resolved case of a file, as TOML (`whipsim config`): a study's cases one after the
/// other under `# case <name>` headings, or the one resolved run config.
pub fn resolved_configs(text: &str, source_name: &str) -> anyhow::Result<String> {
    match FileKind::of(text) {
        FileKind::Study => {
            let file = StudyFile::from_toml(text, source_name)?;
            let mut out = String::new();
            for case in file.cases()? {
                out.push_str(&format!(
                    "# ===== study {} / case {}: {}\n{}\n",
                    file.study.name,
                    case.name,
                    case.description,
                    case.config.to_toml()
                ));
            }
            Ok(out)
        }
        FileKind::RunConfig => {
            let config = RunConfig::from_toml(text, source_name)?;
            config.validate()?;
            Ok(config.to_toml())
        }
        FileKind::Sweep => Err(sweep_file_refused(source_name)),
        FileKind::Budget => Err(crate::error::InvalidField::new(
            "--config",
            source_name,
            "is the damping budget, a list of studies, not a run config: `whipsim config \
             --config studies/<study>.toml` prints a study's cases",
        )
        .into()),
        FileKind::Comparison => Err(crate::error::InvalidField::new(
            "--config",
            source_name,
            "is a measured comparison, not a run config: `whipsim config --config` the study it \
             names prints that study's cases",
        )
        .into()),
    }
}
