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

/// Most run ids tried after the highest one present before giving up (each attempt is one
/// `mkdir`; only concurrent runs make an attempt fail).
const MAX_ALLOCATION_ATTEMPTS: u64 = 100_000;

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
    /// Creates `<root>/<study>/<run_id>/` for one run (or one case of a study run). The last
    /// folder is created exclusively: an existing one is refused, never reused, so two runs
    /// never write into the same folder. The names are checked before anything is created.
    pub fn create(root: &Path, study: &str, run_id: &str) -> Result<Self, RecordingError> {
        check_name("study", study)?;
        check_name("run_id", run_id)?;
        let parent = root.join(study);
        std::fs::create_dir_all(&parent).map_err(|e| RecordingError::Io {
            path: parent.clone(),
            source: e,
        })?;
        let path = parent.join(run_id);
        match std::fs::create_dir(&path) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                return Err(RecordingError::InvalidSetting(
                    crate::error::InvalidField::new(
                        "run_id",
                        run_id.to_string(),
                        format!(
                            "{} already exists (a run folder is never reused)",
                            path.display()
                        ),
                    ),
                ));
            }
            Err(e) => return Err(RecordingError::Io { path, source: e }),
        }
        Ok(Self {
            study: study.to_string(),
            run_id: run_id.to_string(),
            path,
        })
    }

    /// Allocates the next run id `run-0001`, `run-0002`, … under `<root>/<study>/` and creates
    /// its folder, atomically: the folder is created exclusively (`mkdir`, which fails on an
    /// existing path), and on a collision with a concurrent run the next id is tried. So any
    /// number of processes started at once each get their own run; an existing run folder is
    /// never reused. Ids continue after the highest one present. The study name is checked
    /// before any folder is created.
    pub fn next_run_id(root: &Path, study: &str) -> Result<String, RecordingError> {
        check_name("study", study)?;
        let dir = root.join(study);
        std::fs::create_dir_all(&dir).map_err(|e| RecordingError::Io {
            path: dir.clone(),
            source: e,
        })?;
        let highest = std::fs::read_dir(&dir)
            .map_err(|e| RecordingError::Io {
                path: dir.clone(),
                source: e,
            })?
            .filter_map(|entry| entry.ok())
            .filter_map(|entry| {
                let name = entry.file_name();
                let digits = name.to_str()?.strip_prefix("run-")?;
                (digits.len() >= 4 && digits.bytes().all(|b| b.is_ascii_digit()))
                    .then(|| digits.parse::<u64>().ok())
                    .flatten()
            })
            .max()
            .unwrap_or(0);
        for i in highest + 1..highest + 1 + MAX_ALLOCATION_ATTEMPTS {
            let id = format!("run-{i:04}");
            let path = dir.join(&id);
            match std::fs::create_dir(&path) {
                Ok(()) => return Ok(id),
                // taken by a concurrent run since the scan: try the next one
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => return Err(RecordingError::Io { path, source: e }),
            }
        }
        Err(RecordingError::InvalidSetting(
            crate::error::InvalidField::new(
                "study",
                study.to_string(),
                format!(
                    "no free run id after {MAX_ALLOCATION_ATTEMPTS} attempts in {}",
                    dir.display()
                ),
            ),
        ))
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

    /// Writes the resolved configuration, atomically (a full disk left 0-byte `config.toml`
    /// files in the cases that started after it filled).
    pub fn write_config(&self, toml_text: &str) -> Result<(), RecordingError> {
        write_atomically(&self.config(), toml_text.as_bytes())
    }

    /// Writes `summary.json` atomically (a temporary file renamed over it): a reader sees the
    /// old or the new summary, never an empty or half-written one.
    pub fn write_summary(&self, summary: &serde_json::Value) -> Result<(), RecordingError> {
        write_json_atomically(&self.summary(), summary)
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

/// Writes `value` as pretty JSON to `path` atomically, see [`write_atomically`].
pub fn write_json_atomically(path: &Path, value: &serde_json::Value) -> Result<(), RecordingError> {
    let text =
        serde_json::to_string_pretty(value).map_err(|e| RecordingError::Summary(e.to_string()))?;
    write_atomically(path, text.as_bytes())
}

/// Writes `bytes` to `path` atomically: into a temporary file beside it (`.<name>.tmp-<pid>-<n>`),
/// synced to disk, then renamed over `path`. On any error the temporary file is removed and
/// `path` keeps its old content (or stays absent); the error names `path` and the OS error.
/// Creates the parent folder if needed.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), RecordingError> {
    use std::io::Write;
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let io = |source: std::io::Error| RecordingError::Io {
        path: path.to_path_buf(),
        source,
    };
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(|e| RecordingError::Io {
        path: parent.clone(),
        source: e,
    })?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "file".into());
    let temporary = parent.join(format!(
        ".{name}.tmp-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let written = (|| {
        let mut file = std::fs::File::create(&temporary)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temporary, path)
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&temporary);
        return Err(io(e));
    }
    Ok(())
}
