//! A column table (numbers and texts, missing values allowed) and its CSV form.

use std::fmt::Write as _;

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnValues {
    /// Floating-point numbers (unit in the column name).
    Float(Vec<Option<f64>>),
    /// Whole numbers.
    Integer(Vec<Option<i64>>),
    /// Texts.
    Text(Vec<Option<String>>),
}

/// One column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Name (snake case, unit suffix: `_nm` N·m, `_j` J, `_s` s, `_m` m, `_hz` Hz).
    pub name: String,
    /// Values, one per row.
    pub values: ColumnValues,
}

/// A table: columns of equal length.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// The columns.
    pub columns: Vec<Column>,
}

fn csv_text(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Table {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| match &c.values {
            ColumnValues::Float(v) => v.len(),
            ColumnValues::Integer(v) => v.len(),
            ColumnValues::Text(v) => v.len(),
        })
    }

    /// Adds a column.
    pub fn push(&mut self, name: impl Into<String>, values: ColumnValues) {
        self.columns.push(Column {
            name: name.into(),
            values,
        });
    }

    /// A column by name.
    pub fn column(&self, name: &str) -> Option<&ColumnValues> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| &c.values)
    }

    /// CSV (RFC 4180), a header line then one line per row; missing values empty, numbers in
    /// their shortest exact form (they read back to the same f64).
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<String> = self.columns.iter().map(|c| csv_text(&c.name)).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for r in 0..self.rows() {
            for (k, c) in self.columns.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                match &c.values {
                    ColumnValues::Float(v) => {
                        if let Some(x) = v[r] {
                            let _ = write!(out, "{x:?}");
                        }
                    }
                    ColumnValues::Integer(v) => {
                        if let Some(x) = v[r] {
                            let _ = write!(out, "{x}");
                        }
                    }
                    ColumnValues::Text(v) => {
                        if let Some(x) = &v[r] {
                            out.push_str(&csv_text(x));
                        }
                    }
                }
            }
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_and_round_trips_numbers() {
        let mut t = Table::default();
        t.push("x_m", ColumnValues::Float(vec![Some(0.1 + 0.2), None]));
        t.push(
            "why",
            ColumnValues::Text(vec![Some("a, \"b\"".into()), None]),
        );
        let csv = t.to_csv();
        assert_eq!(csv, "x_m,why\n0.30000000000000004,\"a, \"\"b\"\"\"\n,\n");
        let x: f64 = "0.30000000000000004".parse().unwrap();
        assert_eq!(x, 0.1 + 0.2);
    }
}
