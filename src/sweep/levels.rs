//! A parameter's values: an explicit list, a linear or a logarithmic range, or a continuous
//! interval (Latin hypercube only).

use super::error::SweepError;
use super::file::{Interval, ParameterSpec};

/// The values a parameter takes.
#[derive(Debug, Clone, PartialEq)]
pub enum Levels {
    /// A finite list: the values and their labels in the table.
    Discrete(Vec<(toml::Value, String)>),
    /// A continuous interval.
    Continuous(Interval),
}

impl Levels {
    /// Number of discrete values (None for an interval).
    pub fn len(&self) -> Option<usize> {
        match self {
            Levels::Discrete(v) => Some(v.len()),
            Levels::Continuous(_) => None,
        }
    }

    /// Always false: a parameter has at least one value (checked when it is built).
    pub fn is_empty(&self) -> bool {
        self.len() == Some(0)
    }
}

/// A short label of a TOML value: numbers and strings as they are, anything else as inline
/// TOML.
pub fn label_of(value: &toml::Value) -> String {
    match value {
        toml::Value::String(s) => s.clone(),
        toml::Value::Float(f) => format_number(*f),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        other => other.to_string(),
    }
}

/// Shortest round-trip text of a number.
pub fn format_number(x: f64) -> String {
    format!("{x}")
}

fn range_values(
    field: &str,
    start: f64,
    stop: f64,
    count: usize,
    log: bool,
) -> Result<Vec<f64>, SweepError> {
    if count == 0 {
        return Err(SweepError::invalid(
            format!("{field}.count"),
            0,
            "at least one value",
        ));
    }
    if !start.is_finite() || !stop.is_finite() {
        return Err(SweepError::invalid(
            field,
            format!("{start}..{stop}"),
            "bounds must be finite numbers",
        ));
    }
    if log && (start <= 0.0 || stop <= 0.0) {
        return Err(SweepError::invalid(
            field,
            format!("{start}..{stop}"),
            "a logarithmic range needs start > 0 and stop > 0",
        ));
    }
    if count == 1 {
        return Ok(vec![start]);
    }
    let last = (count - 1) as f64;
    Ok((0..count)
        .map(|i| {
            let f = i as f64 / last;
            if i == count - 1 {
                stop
            } else if log {
                (start.ln() + f * (stop.ln() - start.ln())).exp()
            } else {
                start + f * (stop - start)
            }
        })
        .collect())
}

/// The levels of `spec` (`index` is its position in the file, for messages).
pub fn levels_of(index: usize, spec: &ParameterSpec) -> Result<Levels, SweepError> {
    let field = format!("parameter[{index}]");
    let given = [
        spec.values.is_some(),
        spec.linear.is_some(),
        spec.log.is_some(),
        spec.interval.is_some(),
    ]
    .iter()
    .filter(|b| **b)
    .count();
    if given != 1 {
        return Err(SweepError::invalid(
            &field,
            &spec.path,
            "give exactly one of `values`, `linear`, `log`, `interval`",
        ));
    }
    if spec.labels.is_some() && spec.values.is_none() {
        return Err(SweepError::invalid(
            format!("{field}.labels"),
            "given",
            "labels go with `values`",
        ));
    }
    if let Some(values) = &spec.values {
        if values.is_empty() {
            return Err(SweepError::invalid(
                format!("{field}.values"),
                "[]",
                "at least one value",
            ));
        }
        let labels: Vec<String> = match &spec.labels {
            Some(l) if l.len() != values.len() => {
                return Err(SweepError::invalid(
                    format!("{field}.labels"),
                    l.len(),
                    format!("{} values need {} labels", values.len(), values.len()),
                ))
            }
            Some(l) => l.clone(),
            None => values.iter().map(label_of).collect(),
        };
        let mut seen = std::collections::HashSet::new();
        for l in &labels {
            if !seen.insert(l.clone()) {
                return Err(SweepError::invalid(
                    format!("{field}.labels"),
                    l,
                    "two values have this label (give distinct `labels`)",
                ));
            }
        }
        return Ok(Levels::Discrete(
            values.iter().cloned().zip(labels).collect(),
        ));
    }
    let (range, log, name) = match (&spec.linear, &spec.log) {
        (Some(r), _) => (*r, false, "linear"),
        (_, Some(r)) => (*r, true, "log"),
        _ => {
            let interval = spec.interval.unwrap_or(Interval {
                min: 0.0,
                max: 0.0,
                log: false,
            });
            let f = format!("{field}.interval");
            if !(interval.min.is_finite() && interval.max.is_finite())
                || interval.min >= interval.max
            {
                return Err(SweepError::invalid(
                    f,
                    format!("{}..{}", interval.min, interval.max),
                    "needs finite min < max",
                ));
            }
            if interval.log && interval.min <= 0.0 {
                return Err(SweepError::invalid(
                    f,
                    interval.min,
                    "a logarithmic interval needs min > 0",
                ));
            }
            return Ok(Levels::Continuous(interval));
        }
    };
    let values = range_values(
        &format!("{field}.{name}"),
        range.start,
        range.stop,
        range.count,
        log,
    )?;
    Ok(Levels::Discrete(
        values
            .into_iter()
            .map(|v| (toml::Value::Float(v), format_number(v)))
            .collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_hit_their_ends_and_spacing() {
        let v = range_values("p", 10.0, 40.0, 4, false).unwrap();
        assert_eq!(v, vec![10.0, 20.0, 30.0, 40.0]);
        let l = range_values("p", 1.0, 1000.0, 4, true).unwrap();
        assert_eq!(l[0], 1.0);
        assert_eq!(l[3], 1000.0);
        assert!((l[1] - 10.0).abs() < 1e-12 && (l[2] - 100.0).abs() < 1e-10);
        assert!(range_values("p", 0.0, 1.0, 3, true).is_err());
        assert!(range_values("p", 0.0, 1.0, 0, false).is_err());
    }
}
