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

/// Writes `text` to `path`.
pub(crate) fn write_file(path: &std::path::Path, text: &str) -> Result<(), PlotError> {
    std::fs::write(path, text).map_err(|e| PlotError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}
