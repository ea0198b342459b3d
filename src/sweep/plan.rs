//! From a sweep file to its points: the base config, each point's settings applied to it, and
//! every point's config parsed and validated before anything runs. A refusal names the point,
//! its settings and the field.

use super::design::{grid, latin_hypercube, Choice};
use super::error::SweepError;
use super::file::{DesignKind, SweepFile};
use super::levels::{levels_of, Levels};
use super::path::ConfigPath;
use super::undex;
use crate::config::RunConfig;
use crate::recording::RecordingLevel;
use crate::study::{StudyFile, StudyHeader};
use std::path::{Path, PathBuf};

/// One parameter of the sweep.
#[derive(Debug, Clone)]
pub struct Parameter {
    /// Column name.
    pub name: String,
    /// The path as written (a config path or a derived `undex.…` parameter).
    pub path: String,
    /// The parsed config path (None for a derived parameter).
    pub config_path: Option<ConfigPath>,
    /// Its values.
    pub levels: Levels,
}

/// One point: a stable id, the values it sets and its validated config.
#[derive(Debug, Clone)]
pub struct Point {
    /// Stable id: `p` and the point's index in the design, zero-padded (`p0007`).
    pub id: String,
    /// Index in the design (0-based).
    pub index: usize,
    /// The value of each parameter (in parameter order) and its label.
    pub settings: Vec<Choice>,
    /// The resolved, validated config.
    pub config: RunConfig,
    /// FNV-1a hash of the resolved config text: a stored result with another hash was run
    /// with another config.
    pub fingerprint: String,
}

impl Point {
    /// `name = label, …` for messages.
    pub fn describe(&self, parameters: &[Parameter]) -> String {
        parameters
            .iter()
            .zip(&self.settings)
            .map(|(p, (_, label))| format!("{} = {label}", p.name))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A resolved sweep.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The file.
    pub file: SweepFile,
    /// Where it was read from.
    pub source: PathBuf,
    /// The study header the points run under (identification start, velocity stations).
    pub header: StudyHeader,
    /// The parameters.
    pub parameters: Vec<Parameter>,
    /// The points.
    pub points: Vec<Point>,
    /// Recording level of every point (None: no recording).
    pub record: Option<RecordingLevel>,
}

/// FNV-1a 64-bit hash, as 16 hex digits.
pub fn fnv1a(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn parse_record(level: &str) -> Result<Option<RecordingLevel>, SweepError> {
    Ok(Some(match level {
        "none" => return Ok(None),
        "full" => RecordingLevel::Full,
        "steps" => RecordingLevel::Steps,
        "summary" => RecordingLevel::Summary,
        other => {
            return Err(SweepError::invalid(
                "sweep.record",
                other,
                "use full, steps, summary or none",
            ))
        }
    }))
}

fn read(path: &Path) -> Result<String, SweepError> {
    crate::config::read_bounded(path, crate::config::MAX_CONFIG_BYTES).map_err(|e| {
        SweepError::Unreadable {
            path: path.display().to_string(),
            message: e,
        }
    })
}

/// The base config and the study header of a sweep file in folder `dir`.
fn base_of(file: &SweepFile, dir: &Path) -> Result<(RunConfig, StudyHeader), SweepError> {
    let mut header = StudyHeader {
        name: file.sweep.name.clone(),
        description: file.sweep.description.clone(),
        identification_start_s: None,
        velocity_stations_m: None,
    };
    match (&file.base.config, &file.base.study) {
        (Some(config), None) => {
            if file.base.case.is_some() {
                return Err(SweepError::invalid(
                    "base.case",
                    file.base.case.as_deref().unwrap_or(""),
                    "a case goes with `base.study`, not `base.config`",
                ));
            }
            let path = dir.join(config);
            let text = read(&path)?;
            if crate::study::FileKind::of(&text) == crate::study::FileKind::Study {
                return Err(SweepError::invalid(
                    "base.config",
                    config,
                    "is a study file ([study], [base], [[case]]): give it as `study = …` (with \
                     `case = …` to choose a case)",
                ));
            }
            let cfg = RunConfig::from_toml(&text, &path.display().to_string())?;
            Ok((cfg, header))
        }
        (None, Some(study)) => {
            let path = dir.join(study);
            let text = read(&path)?;
            if crate::study::FileKind::of(&text) != crate::study::FileKind::Study {
                return Err(SweepError::invalid(
                    "base.study",
                    study,
                    "is not a study file (no [study] and [base] tables): a run config is given \
                     as `config = …`",
                ));
            }
            let study = StudyFile::from_toml(&text, &path.display().to_string())?;
            let cases = study.cases()?;
            let case = match &file.base.case {
                Some(name) => cases.into_iter().find(|c| &c.name == name).ok_or_else(|| {
                    SweepError::invalid(
                        "base.case",
                        name,
                        format!(
                            "{} has no such case (it has: {})",
                            path.display(),
                            study
                                .cases()
                                .map(|c| c
                                    .iter()
                                    .map(|c| c.name.clone())
                                    .collect::<Vec<_>>()
                                    .join(", "))
                                .unwrap_or_default()
                        ),
                    )
                })?,
                None => cases.into_iter().next().ok_or_else(|| {
                    SweepError::invalid("base.study", path.display(), "the study has no case")
                })?,
            };
            header.identification_start_s = study.study.identification_start_s;
            header.velocity_stations_m = study.study.velocity_stations_m.clone();
            Ok((case.config, header))
        }
        _ => Err(SweepError::invalid(
            "base",
            "",
            "give exactly one of `config` (a run config) or `study` (a study file, with `case`)",
        )),
    }
}

/// Checks a point's config as far as can be done without building the analysis.
pub fn validate_config(config: &RunConfig) -> Result<(), String> {
    config.validate().map_err(|e| e.to_string())?;
    let hull = config.hull.build().map_err(|e| e.to_string())?;
    for (i, d) in config.damping.iter().enumerate() {
        d.validate(&format!("damping[{i}]"), &hull)
            .map_err(|e| e.to_string())?;
    }
    if let Some(h) = &config.hydro {
        h.validate().map_err(|e| e.within("hydro").to_string())?;
    }
    if let Some(b) = &config.bubble {
        let envelope = undex::envelope_of(config)?;
        b.validate(envelope.as_ref())
            .map_err(|e| e.within("bubble").to_string())?;
    }
    Ok(())
}

fn to_table(config: &RunConfig) -> Result<toml::Table, SweepError> {
    match toml::Value::try_from(config) {
        Ok(toml::Value::Table(t)) => Ok(t),
        Ok(_) => Err(SweepError::invalid("base", "", "not a table")),
        Err(e) => Err(SweepError::invalid("base", "", e.to_string())),
    }
}

/// Builds one point's config from the base table.
fn point_config(
    base: &toml::Table,
    name: &str,
    parameters: &[Parameter],
    settings: &[Choice],
) -> Result<RunConfig, String> {
    let mut table = base.clone();
    for (p, (value, _)) in parameters.iter().zip(settings) {
        if let Some(path) = &p.config_path {
            path.set(&mut table, value.clone())
                .map_err(|e| format!("`{}`: {e}", p.path))?;
        }
    }
    table.insert("name".into(), toml::Value::String(name.to_string()));
    let parse = |t: &toml::Table| -> Result<RunConfig, String> {
        let text = toml::to_string(t).map_err(|e| e.to_string())?;
        // the text is the point's merged config, not a file of the user's: the refusal names
        // the key's path (and the parameter that set it), not a line of that text
        toml::from_str(&text).map_err(|e: toml::de::Error| {
            let at = e
                .span()
                .and_then(|span| crate::study::config::key_path_at(&text, span.start));
            let by = at.as_deref().and_then(|key| {
                parameters
                    .iter()
                    .enumerate()
                    .find(|(_, p)| p.path == key || key.starts_with(&format!("{}.", p.path)))
            });
            match (at, by) {
                (Some(key), Some((i, p))) => format!(
                    "`{key}` (set by parameter[{i}] `{}`): {}",
                    p.path,
                    e.message().trim_end()
                ),
                (Some(key), None) => format!("`{key}`: {}", e.message().trim_end()),
                _ => format!("the point's config: {}", e.message().trim_end()),
            }
        })
    };
    let mut config = parse(&table)?;
    let derived: Vec<(&Parameter, f64)> = parameters
        .iter()
        .zip(settings)
        .filter(|(p, _)| p.config_path.is_none())
        .map(|(p, (v, _))| {
            let x = v
                .as_float()
                .or_else(|| v.as_integer().map(|i| i as f64))
                .ok_or_else(|| format!("`{}` = {v}: must be a number, m", p.path))?;
            Ok((p, x))
        })
        .collect::<Result<_, String>>()?;
    if !derived.is_empty() {
        if config.bubble.is_none() {
            return Err(format!(
                "`{}` places the charge, but the config has no [bubble]",
                derived[0].0.path
            ));
        }
        let envelope = undex::envelope_of(&config)?.ok_or_else(|| {
            format!(
                "`{}` needs [environment] hull_axis_depth_m",
                derived[0].0.path
            )
        })?;
        let bubble = table
            .get_mut("bubble")
            .and_then(|b| b.as_table_mut())
            .ok_or("the config has no [bubble] table")?;
        for (p, x) in derived {
            if !x.is_finite() {
                return Err(format!("`{}` = {x}: must be a finite number, m", p.path));
            }
            if p.path == undex::STANDOFF_BELOW_KEEL {
                bubble.insert(
                    "depth_m".into(),
                    toml::Value::Float(undex::depth_for_standoff(&envelope, x)),
                );
            } else {
                bubble.insert("y_m".into(), toml::Value::Float(x));
            }
        }
        config = parse(&table)?;
    }
    validate_config(&config)?;
    Ok(config)
}

impl SweepPlan {
    /// Reads `path` and resolves every point.
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        let file = SweepFile::from_file(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Self::resolve(file, path.to_path_buf(), dir)
    }

    /// Resolves `file` (read from `source`; relative paths from `dir`).
    pub fn resolve(file: SweepFile, source: PathBuf, dir: &Path) -> Result<Self, SweepError> {
        crate::recording::check_name("sweep.name", &file.sweep.name)
            .map_err(|e| SweepError::invalid("sweep.name", &file.sweep.name, e.to_string()))?;
        let record = parse_record(&file.sweep.record)?;
        if file.parameter.is_empty() {
            return Err(SweepError::invalid(
                "parameter",
                "[]",
                "a sweep needs at least one [[parameter]]",
            ));
        }
        let mut parameters = Vec::new();
        let mut names = std::collections::HashSet::new();
        for (i, spec) in file.parameter.iter().enumerate() {
            let config_path = if undex::is_derived(&spec.path) {
                None
            } else if spec.path.starts_with("undex.") {
                return Err(SweepError::invalid(
                    format!("parameter[{i}].path"),
                    &spec.path,
                    format!(
                        "unknown derived parameter; known: {}, {}",
                        undex::STANDOFF_BELOW_KEEL,
                        undex::HORIZONTAL_OFFSET
                    ),
                ));
            } else {
                let p = ConfigPath::parse(&format!("parameter[{i}].path"), &spec.path)?;
                if p.segments.first() == Some(&super::path::Segment::Key("name".into())) {
                    return Err(SweepError::invalid(
                        format!("parameter[{i}].path"),
                        &spec.path,
                        "the name is the point id",
                    ));
                }
                Some(p)
            };
            let name = spec.name.clone().unwrap_or_else(|| spec.path.clone());
            if !names.insert(name.clone()) {
                return Err(SweepError::invalid(
                    format!("parameter[{i}].name"),
                    name,
                    "two parameters have this name (or path)",
                ));
            }
            parameters.push(Parameter {
                name,
                path: spec.path.clone(),
                config_path,
                levels: levels_of(i, spec)?,
            });
        }
        let levels: Vec<Levels> = parameters.iter().map(|p| p.levels.clone()).collect();
        let designs = match file.sweep.design {
            DesignKind::Grid => {
                if file.sweep.samples.is_some() || file.sweep.seed.is_some() {
                    return Err(SweepError::invalid(
                        "sweep.samples",
                        "given",
                        "`samples` and `seed` go with design = \"latin_hypercube\"",
                    ));
                }
                grid(&levels)?
            }
            DesignKind::LatinHypercube => {
                let samples = file.sweep.samples.ok_or_else(|| {
                    SweepError::invalid(
                        "sweep.samples",
                        "missing",
                        "a Latin hypercube needs `samples`",
                    )
                })?;
                latin_hypercube(&levels, samples, file.sweep.seed.unwrap_or(1))?
            }
        };
        let (base_config, header) = base_of(&file, dir)?;
        let base = to_table(&base_config)?;
        let width = designs.len().saturating_sub(1).to_string().len().max(4);
        let mut points = Vec::with_capacity(designs.len());
        for (index, settings) in designs.into_iter().enumerate() {
            let id = format!("p{index:0width$}");
            let config = point_config(&base, &id, &parameters, &settings).map_err(|reason| {
                SweepError::Point {
                    point: id.clone(),
                    settings: parameters
                        .iter()
                        .zip(&settings)
                        .map(|(p, (_, l))| format!("{} = {l}", p.name))
                        .collect::<Vec<_>>()
                        .join(", "),
                    reason,
                }
            })?;
            let fingerprint = fnv1a(&config.to_toml());
            points.push(Point {
                id,
                index,
                settings,
                config,
                fingerprint,
            });
        }
        Ok(Self {
            file,
            source,
            header,
            parameters,
            points,
            record,
        })
    }
}
