//! A study file: a base run config and the cases that change it.
//!
//! ```toml
//! [study]
//! name = "dry_whipping"
//! description = "…"
//!
//! [base]            # a complete run config (see crate::config::RunConfig)
//! [base.hull]
//! preset = "default_submarine"
//!
//! [[case]]
//! name = "modal_2pct"
//! description = "modal damping ζ = 2 %"
//! [case.set]        # merged into the base: tables merge key by key, everything else replaces
//! damping = [{ kind = "modal", zeta = 0.02 }]
//! ```

use crate::config::RunConfig;
use crate::error::{ConfigError, InvalidField};
use crate::scenario::SetupError;

/// `[study]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyHeader {
    /// Study name (recordings go to `recordings/<name>/`).
    pub name: String,
    /// What the study asks.
    #[serde(default)]
    pub description: String,
    /// Time from which the modal coordinates are treated as free decay for damping
    /// identification, s. Default: after the last bubble minimum (bubble cases) or after the
    /// last impulse ends, else from the start.
    #[serde(default)]
    pub identification_start_s: Option<f64>,
    /// Hull stations (x, m) at which vertical velocity is reported. Default: stern, amidships,
    /// bow.
    #[serde(default)]
    pub velocity_stations_m: Option<Vec<f64>>,
}

/// One `[[case]]`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Case name (letters, digits, `_`, `-`).
    pub name: String,
    /// What the case changes.
    #[serde(default)]
    pub description: String,
    /// Overrides merged into the base config.
    #[serde(default)]
    pub set: Option<toml::Table>,
}

/// A whole study file.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// The header.
    pub study: StudyHeader,
    /// The base config.
    pub base: toml::Table,
    /// The cases (none: the base alone, as case `base`).
    #[serde(default)]
    pub case: Vec<CaseSpec>,
    /// The file was a plain run config (run as this one-case study): its fields are named
    /// as written there (`bubble.mass_kg`), not as a study's `base.…`.
    #[serde(skip)]
    pub plain_config: bool,
}

/// One resolved case.
#[derive(Debug, Clone)]
pub struct Case {
    /// Its name.
    pub name: String,
    /// Its description.
    pub description: String,
    /// The merged config.
    pub config: RunConfig,
    /// Its index in the study's `[[case]]` list.
    pub index: usize,
    /// Its overrides (`[case.set]`), to tell where a refused field was written.
    pub set: Option<toml::Table>,
    /// The case is a plain run config ([`StudyFile::plain_config`]): a refused field keeps
    /// its own path.
    pub plain_config: bool,
}

impl Case {
    /// `field` (a path in this case's merged config) placed where it was written:
    /// `case[i].set.…` or `base.…`.
    pub fn locate(&self, field: InvalidField) -> InvalidField {
        if self.plain_config {
            return field;
        }
        let origin = field_origin(self.index, self.set.as_ref(), &field.path);
        field.within(origin)
    }

    /// A setup error with its refused field (if any) located by [`Case::locate`].
    pub fn locate_setup_error(&self, error: SetupError) -> SetupError {
        match error {
            SetupError::Config(ConfigError::Invalid(f)) => SetupError::from(self.locate(f)),
            other => other,
        }
    }
}

/// Longest study or case name, characters (each becomes a folder name).
pub const MAX_NAME_CHARS: usize = 100;

/// Refuses a name that is not a plain folder name: 1–[`MAX_NAME_CHARS`] letters, digits, `.`,
/// `_` or `-`, not starting with `.` (so no separator, no `..`, no absolute path).
pub fn check_folder_name(field: &str, name: &str) -> Result<(), ConfigError> {
    let count = name.chars().count();
    if count == 0 {
        return Err(ConfigError::invalid(field, "\"\"", "must not be empty"));
    }
    if count > MAX_NAME_CHARS {
        let shown: String = name.chars().take(40).collect();
        return Err(ConfigError::invalid(
            field,
            format!("\"{shown}…\" ({count} characters)"),
            format!("at most {MAX_NAME_CHARS} characters (it becomes a folder name)"),
        ));
    }
    if name.contains('/') || name.contains('\\') || name.starts_with('.') {
        return Err(ConfigError::invalid(
            field,
            format!("{name:?}"),
            "must be a plain folder name: no `/` or `\\`, not starting with `.` (no `..`, no absolute path)",
        ));
    }
    if !name
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
    {
        return Err(ConfigError::invalid(
            field,
            format!("{name:?}"),
            "use letters, digits, `.`, `_` and `-` only (it becomes a folder name)",
        ));
    }
    Ok(())
}

/// Deep-merges `overrides` into `base`: tables merge key by key, other values replace.
pub fn merge(base: &mut toml::Table, overrides: &toml::Table) {
    for (key, value) in overrides {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}

impl StudyFile {
    /// Parses a study file and checks its name (it becomes a folder name).
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, ConfigError> {
        let file: Self = toml::from_str(text).map_err(|e| ConfigError::Parse {
            source_name: source_name.to_string(),
            message: e.to_string(),
        })?;
        check_folder_name("study.name", &file.study.name)?;
        if let Some(t) = file.study.identification_start_s {
            crate::error::require_non_negative("study.identification_start_s", t)?;
        }
        for (i, &x) in file.study.velocity_stations_m.iter().flatten().enumerate() {
            crate::error::require_in_range(
                &format!("study.velocity_stations_m[{i}]"),
                x,
                -1e4,
                1e4,
                "m",
            )?;
        }
        Ok(file)
    }

    /// Resolves every case into a run config (validated as a config).
    pub fn cases(&self) -> Result<Vec<Case>, ConfigError> {
        let specs: Vec<CaseSpec> = if self.case.is_empty() {
            vec![CaseSpec {
                name: "base".into(),
                description: String::new(),
                set: None,
            }]
        } else {
            self.case.clone()
        };
        // the study name was checked by `from_toml` (check_folder_name)
        let mut names = std::collections::HashSet::new();
        specs
            .iter()
            .enumerate()
            .map(|(i, spec)| {
                check_folder_name(&format!("case[{i}].name"), &spec.name)?;
                // the recording is named `<study>-<case>`
                let recording_name =
                    self.study.name.chars().count() + 1 + spec.name.chars().count();
                if recording_name > MAX_NAME_CHARS {
                    return Err(ConfigError::invalid(
                        format!("case[{i}].name"),
                        &spec.name,
                        format!(
                            "with study.name it names the recording `<study>-<case>` of \
                             {recording_name} characters, at most {MAX_NAME_CHARS}: shorten either"
                        ),
                    ));
                }
                if !names.insert(spec.name.clone()) {
                    return Err(ConfigError::invalid(
                        format!("case[{i}].name"),
                        &spec.name,
                        "two cases have this name",
                    ));
                }
                let mut table = self.base.clone();
                if let Some(set) = &spec.set {
                    merge(&mut table, set);
                }
                table.insert("name".into(), toml::Value::String(spec.name.clone()));
                let text = toml::to_string(&table).map_err(|e| ConfigError::Parse {
                    source_name: format!("case `{}`", spec.name),
                    message: e.to_string(),
                })?;
                // the merged text is ours, not the user's: a parse error is told by the
                // field's path where it was written (`base.solver`, `case[1].set.damping`),
                // not by a line of the merged document
                let config: RunConfig = toml::from_str(&text).map_err(|e| {
                    let at = e
                        .span()
                        .and_then(|span| key_path_at(&text, span.start))
                        .map(|path| {
                            let origin = field_origin(i, spec.set.as_ref(), &path);
                            format!("`{}`: ", crate::error::join_path(&origin, &path))
                        })
                        .unwrap_or_default();
                    ConfigError::Parse {
                        source_name: format!("case `{}`", spec.name),
                        message: format!("{at}{}", e.message().trim_end()),
                    }
                })?;
                let case = Case {
                    name: spec.name.clone(),
                    description: spec.description.clone(),
                    config,
                    index: i,
                    set: spec.set.clone(),
                    plain_config: self.plain_config,
                };
                case.config
                    .validate()
                    .map_err(|e| ConfigError::from(case.locate(e)))?;
                Ok(case)
            })
            .collect()
    }
}

/// Where the field at `path` (of a merged case config) was written: `case[i].set` when case `i`'s
/// overrides give it (or replace an array or value on its path), else `base`.
pub fn field_origin(case_index: usize, set: Option<&toml::Table>, path: &str) -> String {
    let in_set = set.is_some_and(|table| path_in_table(table, path));
    if in_set {
        format!("case[{case_index}].set")
    } else {
        "base".to_string()
    }
}

/// The dotted path (`hydro.drag`, `damping[1]`, `solver.dt_s`) of what stands at byte
/// `offset` of a TOML document written by `toml::to_string` (one `key = value` per line, a
/// `[table]` or `[[array]]` header before its keys): the header above it, and the key of the
/// line when it is a `key = value` line.
pub(crate) fn key_path_at(text: &str, offset: usize) -> Option<String> {
    let offset = offset.min(text.len());
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[offset..].find('\n').map_or(text.len(), |i| offset + i);
    let line = text[line_start..line_end].trim();
    // the table the line belongs to, with the index of an array of tables
    let header = |h: &str| -> Option<String> {
        if let Some(name) = h.strip_prefix("[[").and_then(|r| r.strip_suffix("]]")) {
            let name = name.trim();
            let before = text[..line_start.min(text.len())]
                .lines()
                .filter(|l| {
                    l.trim()
                        .strip_prefix("[[")
                        .and_then(|r| r.strip_suffix("]]"))
                        .map(str::trim)
                        == Some(name)
                })
                .count();
            Some(format!("{name}[{before}]"))
        } else {
            h.strip_prefix('[')
                .and_then(|r| r.strip_suffix(']'))
                .map(|n| n.trim().to_string())
        }
    };
    if line.starts_with('[') {
        return header(line);
    }
    let key = line.split('=').next()?.trim().trim_matches('"');
    if key.is_empty() {
        return None;
    }
    let table = text[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('['))
        .and_then(|h| {
            // the index of the array entry this key is in: the headers up to and with it
            let start = text[..line_start].rfind(h).unwrap_or(0);
            key_path_at(text, start)
        });
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

/// Whether `table` gives the value at `path` (`damping[0].zeta`): every key on the way is
/// present, until a non-table value (which replaced the base's wholesale) or the end.
fn path_in_table(table: &toml::Table, path: &str) -> bool {
    let mut current = table;
    for segment in path.split('.') {
        // a refusal of several fields together (`bubble.(x_m, y_m, depth_m)`): given here if
        // any of them is
        if let Some(group) = segment.strip_prefix('(').and_then(|g| g.strip_suffix(')')) {
            return group.split(',').any(|k| current.contains_key(k.trim()));
        }
        let key = segment.split('[').next().unwrap_or(segment);
        match current.get(key) {
            None => return false,
            Some(toml::Value::Table(inner)) => current = inner,
            Some(_) => return true,
        }
    }
    true
}
