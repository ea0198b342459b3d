//! A measured record: the gauges and their time histories, read from and written to the
//! gauge CSV format (see the [module documentation](super)).

use super::error::MeasuredError;
use super::quantity::Quantity;
use std::fmt::Write as _;

/// The first line written by [`MeasuredRecord::to_csv_string`] (optional when reading).
pub const FORMAT_LINE: &str = "# whipsim measured gauges, format 1";

/// One gauge: where it sits on the hull, what it measures, and its history.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Gauge {
    /// Column name: letters, digits, `_`, `-`, `.`; unique in the record; not `time_s`.
    pub name: String,
    /// Position along the hull, measured from the stern, m (≥ 0).
    pub x_m: f64,
    /// What it measures (and so its unit).
    pub quantity: Quantity,
    /// The samples, one per record time, in the quantity's SI unit.
    pub values: Vec<f64>,
}

/// A set of gauges sampled at common times.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct MeasuredRecord {
    /// Free comment lines of the header, without the leading `#` and one space.
    pub comments: Vec<String>,
    /// Sample times, s, strictly increasing.
    pub times_s: Vec<f64>,
    /// The gauges, in column order.
    pub gauges: Vec<Gauge>,
}

/// Prefix of a gauge declaration line.
const GAUGE_PREFIX: &str = "# gauge:";
/// Name of the time column.
const TIME_COLUMN: &str = "time_s";

impl MeasuredRecord {
    /// Reads a gauge CSV file.
    pub fn read(path: impl AsRef<std::path::Path>) -> Result<Self, MeasuredError> {
        let path = path.as_ref();
        // a gauge record may be long, but not endless (`/dev/zero`)
        let text =
            crate::config::read_bounded(path, 1 << 30).map_err(|message| MeasuredError::Io {
                path: path.display().to_string(),
                message,
            })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Parses gauge CSV text; `source_name` names it in errors.
    pub fn parse(text: &str, source_name: &str) -> Result<Self, MeasuredError> {
        let fail = |line: usize, reason: String| MeasuredError::Format {
            source_name: source_name.to_string(),
            line,
            reason,
        };
        let mut comments = Vec::new();
        let mut declared: Vec<(String, f64, Quantity, usize)> = Vec::new();
        // gauge index of each data column, once the column row is read
        let mut columns: Option<Vec<usize>> = None;
        let mut times = Vec::new();
        let mut values: Vec<Vec<f64>> = Vec::new();
        for (index, raw_line) in text.lines().enumerate() {
            let line_number = index + 1;
            let line = raw_line.strip_suffix('\r').unwrap_or(raw_line);
            let line = if index == 0 {
                line.strip_prefix('\u{feff}').unwrap_or(line)
            } else {
                line
            };
            if line.trim().is_empty() {
                continue;
            }
            if let Some(after_hash) = line.strip_prefix('#') {
                if let Some(declaration) = line.strip_prefix(GAUGE_PREFIX) {
                    if columns.is_some() {
                        return Err(fail(
                            line_number,
                            "gauge declaration after the column row; declare every gauge \
                             before the `time_s,...` row"
                                .into(),
                        ));
                    }
                    let (name, x_m, quantity) =
                        parse_declaration(declaration).map_err(|r| fail(line_number, r))?;
                    if let Some(previous) = declared.iter().find(|d| d.0 == name) {
                        return Err(fail(
                            line_number,
                            format!(
                                "gauge `{name}` is declared twice (first on line {})",
                                previous.3
                            ),
                        ));
                    }
                    declared.push((name, x_m, quantity, line_number));
                } else if columns.is_none() && line.trim() != FORMAT_LINE {
                    let comment = after_hash.strip_prefix(' ').unwrap_or(after_hash);
                    comments.push(comment.to_string());
                }
                continue;
            }
            match &columns {
                None => {
                    columns =
                        Some(parse_column_row(line, &declared).map_err(|r| fail(line_number, r))?);
                    values = vec![Vec::new(); declared.len()];
                }
                Some(order) => {
                    let fields: Vec<&str> = line.split(',').map(str::trim).collect();
                    if fields.len() != order.len() + 1 {
                        return Err(fail(
                            line_number,
                            format!(
                                "{} fields, expected {} (time_s and {} gauges)",
                                fields.len(),
                                order.len() + 1,
                                order.len()
                            ),
                        ));
                    }
                    let time = parse_number(fields[0])
                        .map_err(|r| fail(line_number, format!("column `time_s`: {r}")))?;
                    if let Some(&previous) = times.last() {
                        if time <= previous {
                            return Err(fail(
                                line_number,
                                format!(
                                    "time_s = {time} is not after the previous row's {previous}: \
                                     times must increase strictly"
                                ),
                            ));
                        }
                    }
                    times.push(time);
                    for (field, &gauge) in fields[1..].iter().zip(order) {
                        let value = parse_number(field).map_err(|r| {
                            fail(line_number, format!("column `{}`: {r}", declared[gauge].0))
                        })?;
                        values[gauge].push(value);
                    }
                }
            }
        }
        if declared.is_empty() {
            return Err(fail(
                0,
                "no gauge declared: expected `# gauge: <name>, x_m=<m>, quantity=<quantity>` \
                 lines before the column row"
                    .into(),
            ));
        }
        if columns.is_none() {
            return Err(fail(0, "no column row (`time_s,<gauge>,...`) found".into()));
        }
        if times.len() < 2 {
            return Err(fail(
                0,
                format!("{} data rows, need at least two", times.len()),
            ));
        }
        let gauges = declared
            .into_iter()
            .zip(values)
            .map(|((name, x_m, quantity, _), values)| Gauge {
                name,
                x_m,
                quantity,
                values,
            })
            .collect();
        Ok(Self {
            comments,
            times_s: times,
            gauges,
        })
    }

    /// The gauge called `name`, if any.
    pub fn gauge(&self, name: &str) -> Option<&Gauge> {
        self.gauges.iter().find(|g| g.name == name)
    }

    /// Checks the record as the reader would: names, positions, lengths, finite values,
    /// increasing times.
    pub fn validate(&self) -> Result<(), MeasuredError> {
        if self.gauges.is_empty() {
            return Err(MeasuredError::invalid(
                "gauges",
                "[]",
                "need at least one gauge",
            ));
        }
        if self.times_s.len() < 2 {
            return Err(MeasuredError::invalid(
                "times_s",
                format!("{} samples", self.times_s.len()),
                "need at least two samples",
            ));
        }
        for (i, &t) in self.times_s.iter().enumerate() {
            if !t.is_finite() {
                return Err(MeasuredError::invalid(
                    format!("times_s[{i}]"),
                    t,
                    "must be finite",
                ));
            }
            if i > 0 && t <= self.times_s[i - 1] {
                return Err(MeasuredError::invalid(
                    format!("times_s[{i}]"),
                    t,
                    format!("must be after times_s[{}] = {}", i - 1, self.times_s[i - 1]),
                ));
            }
        }
        for (g, gauge) in self.gauges.iter().enumerate() {
            check_name(&gauge.name)
                .map_err(|r| MeasuredError::invalid(format!("gauges[{g}].name"), &gauge.name, r))?;
            if self.gauges[..g]
                .iter()
                .any(|other| other.name == gauge.name)
            {
                return Err(MeasuredError::invalid(
                    format!("gauges[{g}].name"),
                    &gauge.name,
                    "is used by an earlier gauge",
                ));
            }
            if !(gauge.x_m.is_finite() && gauge.x_m >= 0.0) {
                return Err(MeasuredError::invalid(
                    format!("gauges[{g}].x_m"),
                    gauge.x_m,
                    "must be finite and ≥ 0 (measured from the stern)",
                ));
            }
            if gauge.values.len() != self.times_s.len() {
                return Err(MeasuredError::invalid(
                    format!("gauges[{g}].values"),
                    format!("{} samples", gauge.values.len()),
                    format!("must have one per time ({})", self.times_s.len()),
                ));
            }
            if let Some(i) = gauge.values.iter().position(|v| !v.is_finite()) {
                return Err(MeasuredError::invalid(
                    format!("gauges[{g}].values[{i}]"),
                    gauge.values[i],
                    "must be finite",
                ));
            }
        }
        Ok(())
    }

    /// The record in the gauge CSV format, every number in its shortest exact form.
    pub fn to_csv_string(&self) -> String {
        self.write_csv(None)
    }

    /// The record in the gauge CSV format with the values rounded to `significant_digits`
    /// (times keep their shortest exact form).
    pub fn to_csv_string_rounded(&self, significant_digits: usize) -> String {
        self.write_csv(Some(significant_digits.clamp(1, 17)))
    }

    /// Writes [`to_csv_string`](Self::to_csv_string) to `path`.
    pub fn write(&self, path: impl AsRef<std::path::Path>) -> Result<(), MeasuredError> {
        let path = path.as_ref();
        std::fs::write(path, self.to_csv_string()).map_err(|e| MeasuredError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }

    fn write_csv(&self, significant_digits: Option<usize>) -> String {
        let mut out = String::new();
        out.push_str(FORMAT_LINE);
        out.push('\n');
        for comment in &self.comments {
            let _ = writeln!(out, "# {comment}");
        }
        for gauge in &self.gauges {
            let _ = writeln!(
                out,
                "{GAUGE_PREFIX} {}, x_m={}, quantity={}",
                gauge.name, gauge.x_m, gauge.quantity
            );
        }
        out.push_str(TIME_COLUMN);
        for gauge in &self.gauges {
            out.push(',');
            out.push_str(&gauge.name);
        }
        out.push('\n');
        for (row, time) in self.times_s.iter().enumerate() {
            let _ = write!(out, "{time}");
            for gauge in &self.gauges {
                let value = gauge.values.get(row).copied().unwrap_or(f64::NAN);
                match significant_digits {
                    Some(digits) => {
                        let _ = write!(out, ",{value:.prec$e}", prec = digits - 1);
                    }
                    None => {
                        let _ = write!(out, ",{value}");
                    }
                }
            }
            out.push('\n');
        }
        out
    }
}

/// `<name>, x_m=<number>, quantity=<quantity>` → (name, x, quantity).
fn parse_declaration(declaration: &str) -> Result<(String, f64, Quantity), String> {
    let mut parts = declaration.split(',').map(str::trim);
    let name = parts.next().unwrap_or("").to_string();
    check_name(&name)?;
    let mut x_m = None;
    let mut quantity = None;
    for part in parts {
        let Some((key, value)) = part.split_once('=') else {
            return Err(format!(
                "gauge `{name}`: `{part}` is not `key=value` (expected x_m=<m>, quantity=<quantity>)"
            ));
        };
        let (key, value) = (key.trim(), value.trim());
        match key {
            "x_m" => {
                if x_m.is_some() {
                    return Err(format!("gauge `{name}`: x_m given twice"));
                }
                let x = parse_number(value).map_err(|r| format!("gauge `{name}`: x_m: {r}"))?;
                if x < 0.0 {
                    return Err(format!(
                        "gauge `{name}`: x_m = {x}: must be ≥ 0 (measured from the stern)"
                    ));
                }
                x_m = Some(x);
            }
            "quantity" => {
                if quantity.is_some() {
                    return Err(format!("gauge `{name}`: quantity given twice"));
                }
                quantity = Some(Quantity::from_name(value).ok_or_else(|| {
                    let known: Vec<&str> = Quantity::ALL.iter().map(|q| q.as_str()).collect();
                    format!(
                        "gauge `{name}`: unknown quantity `{value}`; known: {}",
                        known.join(", ")
                    )
                })?);
            }
            other => {
                return Err(format!(
                    "gauge `{name}`: unknown key `{other}` (expected x_m, quantity)"
                ))
            }
        }
    }
    let x_m = x_m.ok_or_else(|| format!("gauge `{name}`: missing x_m=<m from the stern>"))?;
    let quantity =
        quantity.ok_or_else(|| format!("gauge `{name}`: missing quantity=<quantity>"))?;
    Ok((name, x_m, quantity))
}

/// A gauge name: non-empty, letters, digits, `_`, `-`, `.`, not `time_s`.
fn check_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err(
            "gauge declaration without a name (expected `# gauge: <name>, x_m=..., quantity=...`)"
                .into(),
        );
    }
    if let Some(bad) = name
        .chars()
        .find(|c| !(c.is_alphanumeric() || matches!(c, '_' | '-' | '.')))
    {
        return Err(format!(
            "gauge name `{name}` contains `{bad}`: use letters, digits, `_`, `-` or `.`"
        ));
    }
    if name == TIME_COLUMN {
        return Err(format!(
            "`{TIME_COLUMN}` is the time column, not a gauge name"
        ));
    }
    Ok(())
}

/// The column row: `time_s` then every declared gauge exactly once. Returns, per data column,
/// the index of its gauge.
fn parse_column_row(
    line: &str,
    declared: &[(String, f64, Quantity, usize)],
) -> Result<Vec<usize>, String> {
    if declared.is_empty() {
        return Err(format!(
            "column row `{line}` before any gauge declaration; declare each gauge with \
             `# gauge: <name>, x_m=<m>, quantity=<quantity>` first"
        ));
    }
    let fields: Vec<&str> = line.split(',').map(str::trim).collect();
    if fields[0] != TIME_COLUMN {
        // a spreadsheet's export in a locale with decimal commas separates by `;` (or tabs)
        let separator = [';', '\t']
            .into_iter()
            .find(|&c| fields.len() == 1 && line.contains(c));
        let hint = match separator {
            Some(c) => format!(
                " (the columns are separated by {}: the format is comma-separated, with a \
                 decimal point)",
                if c == ';' { "`;`" } else { "tabs" }
            ),
            None => String::new(),
        };
        return Err(format!(
            "the column row must start with `{TIME_COLUMN}`, found `{}`{hint}",
            fields[0]
        ));
    }
    let mut order = Vec::with_capacity(fields.len() - 1);
    for field in &fields[1..] {
        let Some(gauge) = declared.iter().position(|d| d.0 == *field) else {
            return Err(format!("column `{field}` is not a declared gauge"));
        };
        if order.contains(&gauge) {
            return Err(format!("column `{field}` appears twice"));
        }
        order.push(gauge);
    }
    if let Some(missing) = declared
        .iter()
        .enumerate()
        .find(|(i, _)| !order.contains(i))
    {
        return Err(format!(
            "declared gauge `{}` (line {}) has no column",
            missing.1 .0, missing.1 .3
        ));
    }
    Ok(order)
}

/// A finite number.
fn parse_number(text: &str) -> Result<f64, String> {
    if text.is_empty() {
        return Err("empty field (missing values are not allowed)".into());
    }
    let value: f64 = text
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))?;
    if !value.is_finite() {
        return Err(format!("`{text}` is not a finite number"));
    }
    Ok(value)
}
