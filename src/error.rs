//! Errors of the library: bad input names the field (by its full path), the value and the
//! reason.
//!
//! [`InvalidField`] is the one error for a refused value, used by every module. A module
//! names its fields relative to its own input (`mass_kg`, `charges[0].density_kg_m3`), and the
//! caller that knows where that input sits in the file prefixes the path with
//! [`InvalidField::within`]: `.within("bubble")` gives `bubble.mass_kg`, `.within("case[2].set")`
//! then gives `case[2].set.bubble.mass_kg`.

/// A field whose value is refused: its full path, the value and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid `{path}` = {value}: {reason}")]
pub struct InvalidField {
    /// Dotted path of the field (`hull.stations[3].area_m2`, `bubble.mass_kg`).
    pub path: String,
    /// The offending value, as text.
    pub value: String,
    /// Why it is refused (and, where there is one, the valid range).
    pub reason: String,
}

impl InvalidField {
    /// An error for the field at `path` holding `value`.
    pub fn new(
        path: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        Self {
            path: path.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    /// The same error with its path placed under `prefix`: `bubble` + `mass_kg` →
    /// `bubble.mass_kg`, `damping` + `[0].zeta` → `damping[0].zeta`. An empty prefix or an
    /// empty path leaves the other unchanged.
    pub fn within(mut self, prefix: impl AsRef<str>) -> Self {
        let prefix = prefix.as_ref();
        self.path = join_path(prefix, &self.path);
        self
    }

    /// The same error attributed to another field (`path` replaces the old one).
    pub fn at(mut self, path: impl Into<String>) -> Self {
        self.path = path.into();
        self
    }
}

/// `prefix` and `path` joined by a dot (none before an index `[…]`).
pub fn join_path(prefix: &str, path: &str) -> String {
    if prefix.is_empty() {
        path.to_string()
    } else if path.is_empty() {
        prefix.to_string()
    } else if path.starts_with('[') {
        format!("{prefix}{path}")
    } else {
        format!("{prefix}.{path}")
    }
}

/// Longest line of a parser's message as shown, characters.
const SHOWN_LINE_CHARS: usize = 200;

/// `text` with every line longer than 200 characters cut there and marked (`… (N more
/// characters)`): a parser's message quotes the offending line of the file, and a file of one
/// 200 000-character line filled the terminal. The caret under the quoted line stays aligned
/// (both are cut at the same column); the message's line and column say where the rest is.
pub fn clip_long_lines(text: &str) -> String {
    text.lines()
        .map(|line| {
            let count = line.chars().count();
            if count <= SHOWN_LINE_CHARS {
                line.to_string()
            } else {
                let kept: String = line.chars().take(SHOWN_LINE_CHARS).collect();
                format!("{kept}… ({} more characters)", count - SHOWN_LINE_CHARS)
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// A configuration that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// A field has a value that is not allowed.
    #[error("invalid config: `{}` = {}: {}", .0.path, .0.value, .0.reason)]
    Invalid(InvalidField),
    /// The file is not valid TOML for this schema (unknown field, wrong type, …).
    #[error("cannot parse config {source_name}: {}", clip_long_lines(.message))]
    Parse {
        /// File name or `<embedded default>`.
        source_name: String,
        /// The parser's message (names the field and the line).
        message: String,
    },
    /// The file cannot be read.
    #[error("cannot read config {path}: {message}")]
    Io {
        /// The path.
        path: String,
        /// The system's message.
        message: String,
    },
}

// not `#[from]`: that would make the field the error's source, and a cause chain would print
// the same refusal twice
impl From<InvalidField> for ConfigError {
    fn from(e: InvalidField) -> Self {
        ConfigError::Invalid(e)
    }
}

impl ConfigError {
    /// An invalid-field error.
    pub fn invalid(
        path: impl Into<String>,
        value: impl std::fmt::Display,
        reason: impl Into<String>,
    ) -> Self {
        ConfigError::Invalid(InvalidField::new(path, value, reason))
    }

    /// The refused field, if this is an invalid-field error.
    pub fn invalid_field(&self) -> Option<&InvalidField> {
        match self {
            ConfigError::Invalid(f) => Some(f),
            _ => None,
        }
    }

    /// An invalid-field error placed under `prefix` ([`InvalidField::within`]); other errors
    /// unchanged.
    pub fn within(self, prefix: impl AsRef<str>) -> Self {
        match self {
            ConfigError::Invalid(f) => ConfigError::Invalid(f.within(prefix)),
            other => other,
        }
    }
}

/// Checks that `value` is finite and > 0; returns it.
pub fn require_positive(path: &str, value: f64) -> Result<f64, InvalidField> {
    require_finite(path, value)?;
    if value <= 0.0 {
        return Err(InvalidField::new(
            path,
            number(value),
            "must be greater than zero",
        ));
    }
    Ok(value)
}

/// Checks that `value` is finite and ≥ 0; returns it.
pub fn require_non_negative(path: &str, value: f64) -> Result<f64, InvalidField> {
    require_finite(path, value)?;
    if value < 0.0 {
        return Err(InvalidField::new(
            path,
            number(value),
            "must not be negative",
        ));
    }
    Ok(value)
}

/// Checks that `value` is a damping ratio of an oscillating mode: finite, ≥ 0 and < 1
/// (a fraction of critical damping: 0.015 is 1.5 %); returns it. A ratio of 1 or more damps
/// the mode critically or beyond, so it no longer vibrates: in a config that is nearly always a
/// percentage written where the fraction belongs (1.5 for 1.5 %). `alternative` is appended to
/// the reason (how to model a heavily damped part where there is a way), or empty.
pub fn require_damping_ratio(
    path: &str,
    value: f64,
    alternative: &str,
) -> Result<f64, InvalidField> {
    require_non_negative(path, value)?;
    if value >= 1.0 {
        return Err(InvalidField::new(
            path,
            number(value),
            format!(
                "a damping ratio is a fraction of critical (0.015 = 1.5 %), so it must be below \
                 1: {} is {} % of critical, a mode that no longer vibrates{alternative}",
                number(value),
                number(100.0 * value)
            ),
        ));
    }
    Ok(value)
}

/// A refused number as written in messages: as Rust prints it, but in exponent form past
/// 1e16 and below 1e-16 (`1e300`, not three hundred digits).
pub fn number(value: f64) -> String {
    let magnitude = value.abs();
    if magnitude.is_finite() && (magnitude >= 1e16 || (magnitude > 0.0 && magnitude < 1e-16)) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// Checks that `value` is finite; returns it.
pub fn require_finite(path: &str, value: f64) -> Result<f64, InvalidField> {
    if !value.is_finite() {
        return Err(InvalidField::new(
            path,
            number(value),
            "must be a finite number",
        ));
    }
    Ok(value)
}

/// Checks that `value` is finite and lies in `[min, max]`; returns it. `unit` is written after
/// the bounds in the message (`"s"`, `""` for a pure number).
pub fn require_in_range(
    path: &str,
    value: f64,
    min: f64,
    max: f64,
    unit: &str,
) -> Result<f64, InvalidField> {
    require_finite(path, value)?;
    if !(min..=max).contains(&value) {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        return Err(InvalidField::new(
            path,
            number(value),
            format!("must lie in [{min:e}, {max:e}]{unit}"),
        ));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn within_prefixes_the_path() {
        let e = InvalidField::new("mass_kg", -1.0, "must be greater than zero");
        assert_eq!(e.clone().within("bubble").path, "bubble.mass_kg");
        assert_eq!(
            InvalidField::new("[0].zeta", 1, "r").within("damping").path,
            "damping[0].zeta"
        );
        assert_eq!(
            e.clone().within("bubble").within("case[2].set").path,
            "case[2].set.bubble.mass_kg"
        );
        assert_eq!(e.clone().within("").path, "mass_kg");
        assert_eq!(
            e.within("bubble").to_string(),
            "invalid `bubble.mass_kg` = -1: must be greater than zero"
        );
        let c = ConfigError::from(InvalidField::new("zeta", -0.1, "must not be negative"))
            .within("damping[0]");
        assert_eq!(c.invalid_field().unwrap().path, "damping[0].zeta");
        assert!(c
            .to_string()
            .starts_with("invalid config: `damping[0].zeta` = -0.1"));
    }

    #[test]
    fn the_checks_name_the_path_value_and_reason() {
        assert_eq!(require_positive("a", 2.0), Ok(2.0));
        let e = require_positive("a", 0.0).unwrap_err();
        assert_eq!((e.path.as_str(), e.value.as_str()), ("a", "0"));
        assert!(require_positive("a", f64::NAN)
            .unwrap_err()
            .reason
            .contains("finite"));
        assert!(require_non_negative("a", -1.0).is_err());
        assert_eq!(require_non_negative("a", 0.0), Ok(0.0));
        assert!(require_finite("a", f64::INFINITY).is_err());
        let e = require_in_range("g", 3.0, 0.5, 1.0, "").unwrap_err();
        assert_eq!(e.reason, "must lie in [5e-1, 1e0]");
    }
}

#[cfg(test)]
mod clip_tests {
    use super::clip_long_lines;

    #[test]
    fn a_long_quoted_line_is_cut_and_short_ones_are_kept() {
        let long = format!("1 | a = {}", "[".repeat(100_000));
        let caret = format!("  | {}^", " ".repeat(84));
        let message = format!(
            "TOML parse error at line 1, column 84\n{long}\n{caret}\nrecursion limit exceeded"
        );
        let shown = clip_long_lines(&message);
        let lines: Vec<&str> = shown.lines().collect();
        assert_eq!(lines.len(), 4);
        assert_eq!(lines[0], "TOML parse error at line 1, column 84");
        assert!(lines[1].starts_with("1 | a = [[["), "{}", lines[1]);
        assert!(
            lines[1].ends_with("… (99808 more characters)"),
            "{}",
            lines[1]
        );
        assert_eq!(
            lines[1].chars().count(),
            200 + "… (99808 more characters)".chars().count()
        );
        assert_eq!(lines[2], caret, "the caret line is short and kept whole");
        assert_eq!(lines[3], "recursion limit exceeded");
    }
}
