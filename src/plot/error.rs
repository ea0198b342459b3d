//! Errors of the plot writers.

/// Why a plot could not be drawn or written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// An input has a value that is not allowed.
    #[error("invalid plot input: `{field}` = {value}: {reason}")]
    Invalid {
        /// What is wrong (`series "q2" ys`, `size.width_px`).
        field: String,
        /// The offending value, as text.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// The drawing library failed.
    #[error("cannot draw plot: {0}")]
    Draw(String),
    /// The file cannot be written.
    #[error("cannot write plot {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The system's message.
        message: String,
    },
}

impl PlotError {
    /// An invalid-input error.
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        PlotError::Invalid {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }
}

impl PlotError {
    /// A drawing failure.
    pub fn draw(message: impl std::fmt::Display) -> Self {
        PlotError::Draw(message.to_string())
    }
}

/// Writes `text` to `path` atomically ([`write_atomically`]).
pub(crate) fn write_file(path: &std::path::Path, text: &str) -> Result<(), PlotError> {
    write_atomically(path, |temporary| {
        std::fs::write(temporary, text).map_err(|e| PlotError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    })
}

/// Has `write` write the file to a temporary name beside `path` (same extension, which the
/// PNG encoder goes by) and renames it into place: a write that fails (a full disk) leaves no
/// truncated figure under the final name, and the temporary file is removed.
pub(crate) fn write_atomically(
    path: &std::path::Path,
    write: impl FnOnce(&std::path::Path) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let extension = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    let temporary =
        path.with_file_name(format!(".{name}.partial-{}{extension}", std::process::id()));
    let result = write(&temporary).and_then(|()| {
        std::fs::rename(&temporary, path).map_err(|e| PlotError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    result
}
