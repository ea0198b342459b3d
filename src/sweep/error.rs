//! Errors of a sweep: every refusal names the point and the field.

/// Something a sweep cannot do.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The sweep file itself is wrong (a field of `[sweep]`, `[base]` or a `[[parameter]]`).
    #[error("sweep file: `{field}` = {value}: {reason}")]
    Invalid {
        /// Dotted field of the sweep file (`parameter[2].linear.count`).
        field: String,
        /// The offending value, as text.
        value: String,
        /// Why it is refused.
        reason: String,
    },
    /// A point's config is refused (unknown path, value out of range, …).
    #[error("point {point} ({settings}): {reason}")]
    Point {
        /// The point id (`p0003`).
        point: String,
        /// The parameters the point sets, `path = value, …`.
        settings: String,
        /// The refusal, naming the config field.
        reason: String,
    },
    /// The sweep file cannot be parsed.
    #[error("cannot parse sweep file {source_name}: {}", crate::error::clip_long_lines(.message))]
    Parse {
        /// File name.
        source_name: String,
        /// The parser's message.
        message: String,
    },
    /// An input file (the sweep file, the study or config it names) cannot be read.
    #[error("cannot read {path}: {message}")]
    Unreadable {
        /// The path.
        path: String,
        /// The system's message.
        message: String,
    },
    /// A file or folder cannot be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The system's message.
        message: String,
    },
    /// The base study or run config is wrong.
    #[error("base: {0}")]
    Base(#[from] crate::error::ConfigError),
}

impl SweepError {
    /// An invalid-field error of the sweep file.
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        SweepError::Invalid {
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, e: impl std::fmt::Display) -> Self {
        SweepError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}
