//! The run directory: `recordings/<study>/<run-id>/` with `run.rrd`, `run.mcap`, the resolved
//! configuration `config.toml` and `summary.json`.

use super::RecordingError;
use crate::error::InvalidField;
use std::path::{Path, PathBuf};

/// Refuses names that are not a plain directory name (letters, digits, `.`, `_`, `-`; not
/// starting with `.`; at most 100 characters).
pub fn check_name(field: &'static str, value: &str) -> Result<(), RecordingError> {
    let ok_chars = value
        .chars()
        .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'));
    if value.is_empty() || value.len() > 100 || value.starts_with('.') || !ok_chars {
        return Err(RecordingError::InvalidSetting(InvalidField::new(
            field,
            value,
            "must be 1–100 letters, digits, `.`, `_` or `-`, not starting with `.`",
        )));
    }
    Ok(())
}

/// One run's directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunDirectory {
    /// Study name.
    pub study: String,
    /// Run id.
    pub run_id: String,
    /// `<root>/<study>/<run-id>`.
    pub path: PathBuf,
}

impl RunDirectory {
    /// Creates `<root>/<study>/<run_id>/` (refuses an existing, non-empty one, so a run never
    /// overwrites another).
    pub fn create(root: &Path, study: &str, run_id: &str) -> Result<Self, RecordingError> {
        check_name("study", study)?;
        check_name("run_id", run_id)?;
        let path = root.join(study).join(run_id);
        if path.exists() {
            let empty = std::fs::read_dir(&path)
                .map(|mut d| d.next().is_none())
                .unwrap_or(false);
            if !empty {
                return Err(RecordingError::InvalidSetting(InvalidField::new(
                    "run_id",
                    run_id,
                    format!("{} already holds a run", path.display()),
                )));
            }
        }
        std::fs::create_dir_all(&path).map_err(|e| RecordingError::Io {
            path: path.clone(),
            source: e,
        })?;
        Ok(Self {
            study: study.to_string(),
            run_id: run_id.to_string(),
            path,
        })
    }

    /// The first free id `run-0001`, `run-0002`, … under `<root>/<study>/`.
    pub fn next_run_id(root: &Path, study: &str) -> Result<String, RecordingError> {
        check_name("study", study)?;
        let dir = root.join(study);
        (1..=9999)
            .map(|i| format!("run-{i:04}"))
            .find(|id| !dir.join(id).exists())
            .ok_or_else(|| {
                RecordingError::InvalidSetting(InvalidField::new(
                    "study",
                    study,
                    "holds 9999 runs; choose a run id",
                ))
            })
    }

    /// `run.rrd`.
    pub fn rrd(&self) -> PathBuf {
        self.path.join("run.rrd")
    }

    /// `run.mcap`.
    pub fn mcap(&self) -> PathBuf {
        self.path.join("run.mcap")
    }

    /// `config.toml`.
    pub fn config(&self) -> PathBuf {
        self.path.join("config.toml")
    }

    /// `summary.json`.
    pub fn summary(&self) -> PathBuf {
        self.path.join("summary.json")
    }

    /// Writes the resolved configuration.
    pub fn write_config(&self, toml_text: &str) -> Result<(), RecordingError> {
        write(&self.config(), toml_text.as_bytes())
    }

    /// Writes `summary.json`.
    pub fn write_summary(&self, summary: &serde_json::Value) -> Result<(), RecordingError> {
        let text = serde_json::to_string_pretty(summary)
            .map_err(|e| RecordingError::Summary(e.to_string()))?;
        write(&self.summary(), text.as_bytes())
    }

    /// Adds the solver's report to `summary.json` under `"report"` (after the run).
    pub fn add_report(&self, report: &crate::solver::RunReport) -> Result<(), RecordingError> {
        let mut summary = std::fs::read_to_string(self.summary())
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .filter(|v| v.is_object())
            .unwrap_or_else(|| serde_json::json!({}));
        let report =
            serde_json::to_value(report).map_err(|e| RecordingError::Summary(e.to_string()))?;
        summary["report"] = report;
        self.write_summary(&summary)
    }
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), RecordingError> {
    std::fs::write(path, bytes).map_err(|e| RecordingError::Io {
        path: path.to_path_buf(),
        source: e,
    })
}
