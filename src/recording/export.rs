//! Export: an archived run (its `run.mcap`) as one wide table for pandas, polars or DuckDB —
//! one row per recorded step, one named column per component of every step-rate channel,
//! the unit in the column name (`state.displacement.node03.w [m]`) and, in Parquet, also in
//! the field metadata (`unit`, `topic`). The channel plan and the values come from the file
//! alone, through [`super::replay::RecordedPlan`]. Per-iteration channels (`/newton/iteration`,
//! `/newton/residual`) have no place in a per-step table and are left out.

use super::message::{unique, Wire};
use super::plan::{ChannelPlan, Rate};
use super::replay::{read_file, read_metadata, RecordedPlan, RunMetadata};
use super::RecordingError;
use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema};
use std::collections::HashMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The name of a run's MCAP file in its case folder.
pub const MCAP_FILE: &str = "run.mcap";

/// The file format of an export.
#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// Apache Parquet (zstd), units also in the field metadata.
    Parquet,
    /// Comma-separated values with a header row, shortest round-trip floats.
    Csv,
}

impl ExportFormat {
    /// The file extension (`parquet`, `csv`).
    pub fn extension(self) -> &'static str {
        match self {
            ExportFormat::Parquet => "parquet",
            ExportFormat::Csv => "csv",
        }
    }
}

/// An error of an export; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ExportError {
    /// The run folder has no `run.mcap`.
    #[error("{}: no {MCAP_FILE} here (give a case folder or its run.mcap)", path.display())]
    NoRecording {
        /// The path given.
        path: PathBuf,
    },
    /// The MCAP file could not be read or decoded.
    #[error("{}: {source}", path.display())]
    Read {
        /// The MCAP file.
        path: PathBuf,
        /// The cause.
        source: RecordingError,
    },
    /// The output file could not be written.
    #[error("{}: {reason}", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// What went wrong.
        reason: String,
    },
}

/// One column of the wide table.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportColumn {
    /// Column name, unit included (`state.displacement.node03.w [m]`).
    pub name: String,
    /// Unit (`m`, `N m`, `1`; empty for counts and flags).
    pub unit: String,
    /// MCAP topic it comes from.
    pub topic: String,
    /// Whether the values are integers or flags on the wire (written as Int64 in Parquet).
    pub integer: bool,
    /// Values, one per row; `None` where the channel has no message at that step.
    pub values: Vec<Option<f64>>,
}

/// A run as a wide table: `step`, `time [s]`, then every channel component.
#[derive(Debug, Clone, Default)]
pub struct WideTable {
    /// The recorded step of each row.
    pub steps: Vec<i64>,
    /// Simulation time of each row, s (the log time of the step's first message).
    pub time_s: Vec<f64>,
    /// Channel columns, in the file's channel order, then field order.
    pub columns: Vec<ExportColumn>,
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportStatistics {
    /// The file written.
    pub path: PathBuf,
    /// Rows (recorded steps).
    pub rows: usize,
    /// Columns, `step` and `time [s]` included.
    pub columns: usize,
}

/// The MCAP file of `run`: `run` itself when it is a file, else `run/run.mcap`.
pub fn mcap_path(run: &Path) -> Result<PathBuf, ExportError> {
    let path = if run.is_dir() {
        run.join(MCAP_FILE)
    } else {
        run.to_path_buf()
    };
    if path.is_file() {
        Ok(path)
    } else {
        Err(ExportError::NoRecording {
            path: run.to_path_buf(),
        })
    }
}

/// Column names and layout of every step-rate channel: (plan index, first column, count).
fn build_columns(plan: &ChannelPlan) -> (Vec<ExportColumn>, HashMap<usize, usize>) {
    let mut columns = Vec::new();
    let mut first_column = HashMap::new();
    for (c, channel) in plan.channels.iter().enumerate() {
        if channel.rate != Rate::Step {
            continue;
        }
        first_column.insert(c, columns.len());
        let topic_base = channel.topic.trim_start_matches('/').replace('/', ".");
        for part in &channel.message.parts {
            let part_base = match part.nested {
                Some(_) => format!("{topic_base}.{}", part.name),
                None => topic_base.clone(),
            };
            for field in &part.fields {
                let names: Vec<String> = match field.len {
                    None => vec![format!("{part_base}.{}", field.name)],
                    Some(n) => (0..n)
                        .map(|k| {
                            let label = field
                                .labels
                                .get(k)
                                .cloned()
                                .unwrap_or_else(|| k.to_string());
                            format!("{part_base}.{label}.{}", field.name)
                        })
                        .collect(),
                };
                for base in names {
                    let name = if field.unit.is_empty() {
                        base
                    } else {
                        format!("{base} [{}]", field.unit)
                    };
                    columns.push(ExportColumn {
                        name,
                        unit: field.unit.clone(),
                        topic: channel.topic.clone(),
                        integer: field.wire != Wire::Float64,
                        values: Vec::new(),
                    });
                }
            }
        }
    }
    let names = unique(columns.iter().map(|c| c.name.clone()).collect());
    for (column, name) in columns.iter_mut().zip(names) {
        column.name = name;
    }
    (columns, first_column)
}

/// Reads the MCAP recording `bytes` into a wide table.
pub fn wide_table(bytes: &[u8]) -> Result<WideTable, RecordingError> {
    let meta = RunMetadata::from_records(&read_metadata(bytes)?)?;
    let recorded = RecordedPlan::read(bytes, &meta)?;
    let (columns, first_column) = build_columns(&recorded.plan);
    let mut table = WideTable {
        columns,
        ..WideTable::default()
    };
    let mut row_of_step: HashMap<i64, usize> = HashMap::new();
    for message in
        mcap::MessageStream::new(bytes).map_err(|e| RecordingError::Mcap(e.to_string()))?
    {
        let message = message.map_err(|e| RecordingError::Mcap(e.to_string()))?;
        let Some(&c) = recorded.channel_of_id.get(&message.channel.id) else {
            continue;
        };
        let Some(&first) = first_column.get(&c) else {
            continue; // a per-iteration channel
        };
        let Some((_, values)) = recorded.decode(&message)? else {
            continue;
        };
        let index = recorded.index(c, &message, &values, 0);
        let row = *row_of_step.entry(index.step).or_insert_with(|| {
            table.steps.push(index.step);
            table.time_s.push(index.time_s);
            for column in &mut table.columns {
                column.values.push(None);
            }
            table.steps.len() - 1
        });
        for (k, v) in values.into_iter().enumerate() {
            if let Some(column) = table.columns.get_mut(first + k) {
                column.values[row] = Some(v);
            }
        }
    }
    Ok(table)
}

/// Exports the run `run` (a case folder or its `run.mcap`) as `format` to `out` (default:
/// `run.parquet` or `run.csv` next to the MCAP file). The file is written atomically
/// (a temporary file, then rename).
pub fn export(
    run: &Path,
    format: ExportFormat,
    out: Option<&Path>,
) -> Result<ExportStatistics, ExportError> {
    let mcap = mcap_path(run)?;
    let read_error = |source| ExportError::Read {
        path: mcap.clone(),
        source,
    };
    let bytes = read_file(&mcap).map_err(read_error)?;
    let table = wide_table(&bytes).map_err(read_error)?;
    let path = match out {
        Some(p) => p.to_path_buf(),
        None => mcap.with_extension(format.extension()),
    };
    let tmp = path.with_extension(format!("{}.tmp{}", format.extension(), std::process::id()));
    let written = match format {
        ExportFormat::Parquet => write_parquet(&table, &tmp),
        ExportFormat::Csv => write_csv(&table, &tmp),
    }
    .and_then(|()| std::fs::rename(&tmp, &path).map_err(|e| e.to_string()));
    if let Err(reason) = written {
        std::fs::remove_file(&tmp).ok();
        return Err(ExportError::Write { path, reason });
    }
    Ok(ExportStatistics {
        path,
        rows: table.steps.len(),
        columns: table.columns.len() + 2,
    })
}

fn field_with_unit(name: &str, kind: DataType, unit: &str, topic: &str) -> Field {
    let mut metadata = HashMap::from([("unit".to_string(), unit.to_string())]);
    if !topic.is_empty() {
        metadata.insert("topic".to_string(), topic.to_string());
    }
    Field::new(name, kind, true).with_metadata(metadata)
}

/// Writes `table` as Parquet (zstd, one row group), as `crate::sweep` writes its table.
fn write_parquet(table: &WideTable, path: &Path) -> Result<(), String> {
    let mut fields = vec![
        field_with_unit("step", DataType::Int64, "", ""),
        field_with_unit("time [s]", DataType::Float64, "s", ""),
    ];
    let mut arrays: Vec<ArrayRef> = vec![
        Arc::new(Int64Array::from(table.steps.clone())),
        Arc::new(Float64Array::from(table.time_s.clone())),
    ];
    for c in &table.columns {
        let (kind, array): (DataType, ArrayRef) = if c.integer {
            (
                DataType::Int64,
                Arc::new(Int64Array::from(
                    c.values
                        .iter()
                        .map(|v| v.map(|x| x as i64))
                        .collect::<Vec<_>>(),
                )),
            )
        } else {
            (
                DataType::Float64,
                Arc::new(Float64Array::from(c.values.clone())),
            )
        };
        fields.push(field_with_unit(&c.name, kind, &c.unit, &c.topic));
        arrays.push(array);
    }
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| e.to_string())?;
    let props = parquet::file::properties::WriterProperties::builder()
        .set_compression(parquet::basic::Compression::ZSTD(
            parquet::basic::ZstdLevel::default(),
        ))
        .build();
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut writer = parquet::arrow::ArrowWriter::try_new(file, schema, Some(props))
        .map_err(|e| e.to_string())?;
    writer.write(&batch).map_err(|e| e.to_string())?;
    let file = writer.into_inner().map_err(|e| e.to_string())?;
    file.sync_all().map_err(|e| e.to_string())
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes `table` as CSV: a header row, then one row per step; floats in the shortest form
/// that reads back to the same bits, integers and flags as integers, an empty cell where a
/// channel has no message at that step.
fn write_csv(table: &WideTable, path: &Path) -> Result<(), String> {
    let file = std::fs::File::create(path)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| e.to_string();
    let mut header = vec!["step".to_string(), "time [s]".to_string()];
    header.extend(table.columns.iter().map(|c| csv_field(&c.name)));
    writeln!(w, "{}", header.join(",")).map_err(io)?;
    let mut line = String::new();
    for (row, (step, time)) in table.steps.iter().zip(&table.time_s).enumerate() {
        use std::fmt::Write as _;
        line.clear();
        write!(line, "{step},{time:?}").ok();
        for c in &table.columns {
            line.push(',');
            match c.values[row] {
                Some(v) if c.integer => write!(line, "{}", v as i64).ok(),
                Some(v) => write!(line, "{v:?}").ok(),
                None => None,
            };
        }
        line.push('\n');
        w.write_all(line.as_bytes()).map_err(io)?;
    }
    let file = w.into_inner().map_err(|e| e.to_string())?;
    file.sync_all().map_err(io)
}
