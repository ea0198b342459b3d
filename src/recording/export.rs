//! Export: an archived run (its `run.mcap`) as one wide table for pandas, polars or DuckDB —
//! one row per recorded step, one named column per component of every step-rate channel,
//! the unit in the column name (`state.displacement.node03.w [m]`) and, in Parquet, also in
//! the field metadata (`unit`, `topic`). The channel plan and the values come from the file
//! alone, through [`super::replay::RecordedPlan`]. Per-iteration channels (`/newton/iteration`,
//! `/newton/residual`) have no place in a per-step table and are left out. The file is streamed
//! ([`super::mcap_read`]) and the table written a batch of rows at a time, so memory does not
//! grow with the run.

use super::mcap_read::{MessageFile, RecordingHead};
use super::message::{unique, Wire};
use super::output_guard::OutputFile;
use super::plan::{ChannelPlan, Rate};
use super::replay::{RecordedPlan, RunMetadata};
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
    #[error("{}: no {MCAP_FILE} here (give a case folder or its run.mcap){cases}", path.display())]
    NoRecording {
        /// The path given.
        path: PathBuf,
        /// For a folder of case folders: which cases it holds, to give one of (else empty).
        cases: String,
    },
    /// The MCAP file could not be read or decoded.
    #[error("{}", named(path, source))]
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

/// `source` with the file's path in front, unless it names the file already.
fn named(path: &Path, source: &RecordingError) -> String {
    let text = source.to_string();
    let shown = path.display().to_string();
    if text.contains(&shown) {
        text
    } else {
        format!("{shown}: {text}")
    }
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
}

/// One row of the wide table: a recorded step.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportRow {
    /// The recorded step.
    pub step: i64,
    /// Simulation time, s (the log time of the step's first message).
    pub time_s: f64,
    /// One value per column; `None` where the channel has no message at that step.
    pub values: Vec<Option<f64>>,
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
            cases: cases_hint(run),
        })
    }
}

/// For a folder that holds case folders (a study's run folder, `run-0001/`): which cases it
/// holds, to give one of. Empty otherwise.
fn cases_hint(path: &Path) -> String {
    let Ok(entries) = std::fs::read_dir(path) else {
        return String::new();
    };
    let mut cases: Vec<String> = entries
        .flatten()
        .filter(|e| e.path().join(MCAP_FILE).is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    cases.sort();
    match cases.first() {
        None => String::new(),
        Some(first) => format!(
            "; this folder holds the case(s) {}: give one, as `{}`",
            cases.join(", "),
            path.join(first).display()
        ),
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

/// The wide table's rows, read one recorded step at a time from a stream of messages (a
/// step's messages are consecutive in a recording; the per-iteration channels are skipped).
pub struct RowReader<M> {
    messages: M,
    recorded: RecordedPlan,
    columns: Vec<ExportColumn>,
    first_column: HashMap<usize, usize>,
    current: Option<ExportRow>,
}

impl<M: Iterator<Item = Result<mcap::Message<'static>, RecordingError>>> RowReader<M> {
    /// Rows of the recording with head `head` and messages `messages`.
    pub fn new(head: &RecordingHead, messages: M) -> Result<Self, RecordingError> {
        let meta = RunMetadata::from_records(&head.metadata)?;
        let recorded = RecordedPlan::from_head(head, &meta)?;
        let (columns, first_column) = build_columns(&recorded.plan);
        Ok(Self {
            messages,
            recorded,
            columns,
            first_column,
            current: None,
        })
    }

    /// The columns, `step` and `time [s]` not included.
    pub fn columns(&self) -> &[ExportColumn] {
        &self.columns
    }

    /// The next row, `None` after the last.
    pub fn next_row(&mut self) -> Result<Option<ExportRow>, RecordingError> {
        for message in self.messages.by_ref() {
            let message = message?;
            let Some(&c) = self.recorded.channel_of_id.get(&message.channel.id) else {
                continue;
            };
            let Some(&first) = self.first_column.get(&c) else {
                continue; // a per-iteration channel
            };
            let Some((_, values)) = self.recorded.decode(&message)? else {
                continue;
            };
            let index = self.recorded.index(c, &message, &values, 0);
            let mut done = None;
            match &self.current {
                Some(row) if row.step == index.step => {}
                Some(row) if index.step < row.step => {
                    return Err(RecordingError::Decode {
                        topic: message.channel.topic.clone(),
                        reason: format!(
                            "a message of step {} after step {}: the file's messages are not \
                             in step order",
                            index.step, row.step
                        ),
                    });
                }
                _ => {
                    done = self.current.replace(ExportRow {
                        step: index.step,
                        time_s: index.time_s,
                        values: vec![None; self.columns.len()],
                    });
                }
            }
            if let Some(row) = self.current.as_mut() {
                for (k, v) in values.into_iter().enumerate() {
                    if let Some(cell) = row.values.get_mut(first + k) {
                        *cell = Some(v);
                    }
                }
            }
            if done.is_some() {
                return Ok(done);
            }
        }
        Ok(self.current.take())
    }
}

/// Batches per Parquet row group: a row group of about 16 MiB of values. The writer holds a
/// row group's encoded pages until it is complete: with 8 batches (64 MiB) an export of
/// 2 × 10⁵ rows of 260 columns peaked at 242 MB RSS, with 2 at 87 MB, for a file 0.7 % larger.
const ROW_GROUP_BATCHES: usize = 2;

/// Rows per Arrow batch for `columns` columns: about 8 MiB of values, at least 64 rows.
fn default_rows_per_batch(columns: usize) -> usize {
    ((8 << 20) / (8 * columns.max(1))).max(64)
}

/// Exports the run `run` (a case folder or its `run.mcap`) as `format` to `out` (default:
/// `run.parquet` or `run.csv` next to the MCAP file). The file is written atomically
/// (a temporary file, then rename). The recording is streamed: memory holds one batch of
/// rows (about 8 MiB of values), whatever the run's length.
pub fn export(
    run: &Path,
    format: ExportFormat,
    out: Option<&Path>,
) -> Result<ExportStatistics, ExportError> {
    export_in_batches(run, format, out, None)
}

/// [`export`] with `rows_per_batch` rows per Arrow batch (default: about 8 MiB of values);
/// a Parquet row group holds up to two batches.
pub fn export_in_batches(
    run: &Path,
    format: ExportFormat,
    out: Option<&Path>,
    rows_per_batch: Option<usize>,
) -> Result<ExportStatistics, ExportError> {
    let mcap = mcap_path(run)?;
    let read_error = |source| ExportError::Read {
        path: mcap.clone(),
        source,
    };
    let head = RecordingHead::from_file(&mcap).map_err(read_error)?;
    let messages = MessageFile::open_showing(&mcap, Some("export")).map_err(read_error)?;
    // a file of no run, said so with its name, before the rows are set up
    super::replay::RunMetadata::of_archive(&head, &mcap).map_err(read_error)?;
    let mut rows = RowReader::new(&head, messages).map_err(read_error)?;
    let rows_per_batch = rows_per_batch
        .unwrap_or_else(|| default_rows_per_batch(rows.columns().len()))
        .max(1);
    let path = match out {
        Some(p) => p.to_path_buf(),
        None => mcap.with_extension(format.extension()),
    };
    // written beside the target and moved into place, or in place for a pipe or a device
    // (run as root, renaming over `--out /dev/full` turned the device into a regular file)
    let output = OutputFile::new("--out", &path).map_err(|e| ExportError::Write {
        path: path.clone(),
        reason: match e {
            RecordingError::InvalidSetting(field) => field.reason,
            other => other.to_string(),
        },
    })?;
    let written = match format {
        ExportFormat::Parquet => write_parquet(&mut rows, rows_per_batch, output.path()),
        ExportFormat::Csv => write_csv(&mut rows, output.path()),
    };
    let written = written.and_then(|count| {
        output
            .commit()
            .map(|()| count)
            .map_err(|e| WriteFailure::Output(e.to_string()))
    });
    match written {
        Ok(count) => Ok(ExportStatistics {
            path,
            rows: count,
            columns: rows.columns().len() + 2,
        }),
        Err(failure) => Err(match failure {
            WriteFailure::Input(source) => ExportError::Read { path: mcap, source },
            WriteFailure::Output(reason) => ExportError::Write { path, reason },
        }),
    }
}

/// Why writing an export stopped: the recording could not be read on, or the output not
/// written.
enum WriteFailure {
    Input(RecordingError),
    Output(String),
}

impl From<RecordingError> for WriteFailure {
    fn from(e: RecordingError) -> Self {
        WriteFailure::Input(e)
    }
}

fn field_with_unit(name: &str, kind: DataType, unit: &str, topic: &str) -> Field {
    let mut metadata = HashMap::from([("unit".to_string(), unit.to_string())]);
    if !topic.is_empty() {
        metadata.insert("topic".to_string(), topic.to_string());
    }
    Field::new(name, kind, true).with_metadata(metadata)
}

/// The rows of one Arrow batch, column by column.
fn batch_of(
    schema: &Arc<Schema>,
    columns: &[ExportColumn],
    batch: &[ExportRow],
) -> Result<RecordBatch, String> {
    let mut arrays: Vec<ArrayRef> = vec![
        Arc::new(Int64Array::from_iter_values(batch.iter().map(|r| r.step))),
        Arc::new(Float64Array::from_iter_values(
            batch.iter().map(|r| r.time_s),
        )),
    ];
    for (k, c) in columns.iter().enumerate() {
        let cells = batch.iter().map(|r| r.values[k]);
        let array: ArrayRef = if c.integer {
            Arc::new(Int64Array::from_iter(cells.map(|v| v.map(|x| x as i64))))
        } else {
            Arc::new(Float64Array::from_iter(cells))
        };
        arrays.push(array);
    }
    RecordBatch::try_new(schema.clone(), arrays).map_err(|e| e.to_string())
}

/// Writes the rows as Parquet (zstd, no dictionaries), `rows_per_batch` rows per batch, row
/// groups of up to [`ROW_GROUP_BATCHES`] batches; returns the row count.
fn write_parquet<M>(
    rows: &mut RowReader<M>,
    rows_per_batch: usize,
    path: &Path,
) -> Result<usize, WriteFailure>
where
    M: Iterator<Item = Result<mcap::Message<'static>, RecordingError>>,
{
    let out = |e: &dyn std::fmt::Display| WriteFailure::Output(e.to_string());
    let mut fields = vec![
        field_with_unit("step", DataType::Int64, "", ""),
        field_with_unit("time [s]", DataType::Float64, "s", ""),
    ];
    for c in rows.columns() {
        let kind = if c.integer {
            DataType::Int64
        } else {
            DataType::Float64
        };
        fields.push(field_with_unit(&c.name, kind, &c.unit, &c.topic));
    }
    let schema = Arc::new(Schema::new(fields));
    let props = parquet::file::properties::WriterProperties::builder()
        .set_compression(parquet::basic::Compression::ZSTD(
            parquet::basic::ZstdLevel::default(),
        ))
        .set_max_row_group_row_count(Some(rows_per_batch.saturating_mul(ROW_GROUP_BATCHES)))
        // a float column's dictionary holds every distinct value up to 1 MiB per column
        // before it falls back to plain encoding: 260 columns took 90 MB more at 2 × 10⁵ rows
        // than at 2 × 10⁴, for a file no smaller
        .set_dictionary_enabled(false)
        .build();
    let file = std::fs::File::create(path)
        .map_err(|e| WriteFailure::Output(format!("cannot create {}: {e}", path.display())))?;
    let mut writer = parquet::arrow::ArrowWriter::try_new(file, schema.clone(), Some(props))
        .map_err(|e| out(&e))?;
    let mut batch: Vec<ExportRow> = Vec::with_capacity(rows_per_batch);
    let mut count = 0;
    loop {
        let row = rows.next_row()?;
        let end = row.is_none();
        if let Some(row) = row {
            batch.push(row);
        }
        if !batch.is_empty() && (end || batch.len() == rows_per_batch) {
            let arrow = batch_of(&schema, rows.columns(), &batch).map_err(|e| out(&e))?;
            writer.write(&arrow).map_err(|e| out(&e))?;
            count += batch.len();
            batch.clear();
        }
        if end {
            break;
        }
    }
    let file = writer.into_inner().map_err(|e| out(&e))?;
    sync_if_regular(&file).map_err(|e| out(&e))?;
    Ok(count)
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes the rows as CSV: a header row, then one row per step; floats in the shortest form
/// that reads back to the same bits, integers and flags as integers, an empty cell where a
/// channel has no message at that step. Returns the row count.
fn write_csv<M>(rows: &mut RowReader<M>, path: &Path) -> Result<usize, WriteFailure>
where
    M: Iterator<Item = Result<mcap::Message<'static>, RecordingError>>,
{
    let file = std::fs::File::create(path)
        .map_err(|e| WriteFailure::Output(format!("cannot create {}: {e}", path.display())))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e: std::io::Error| WriteFailure::Output(e.to_string());
    let mut header = vec!["step".to_string(), "time [s]".to_string()];
    header.extend(rows.columns().iter().map(|c| csv_field(&c.name)));
    writeln!(w, "{}", header.join(",")).map_err(io)?;
    let integer: Vec<bool> = rows.columns().iter().map(|c| c.integer).collect();
    let mut line = String::new();
    let mut count = 0;
    while let Some(row) = rows.next_row()? {
        use std::fmt::Write as _;
        line.clear();
        write!(line, "{},{:?}", row.step, row.time_s).ok();
        for (cell, &is_integer) in row.values.iter().zip(&integer) {
            line.push(',');
            match *cell {
                Some(v) if is_integer => write!(line, "{}", v as i64).ok(),
                Some(v) => write!(line, "{v:?}").ok(),
                None => None,
            };
        }
        line.push('\n');
        w.write_all(line.as_bytes()).map_err(io)?;
        count += 1;
    }
    let file = w.into_inner().map_err(|e| io(e.into_error()))?;
    sync_if_regular(&file).map_err(io)?;
    Ok(count)
}

/// Syncs `file` to disk when it is a regular file (a pipe or a terminal cannot be synced).
fn sync_if_regular(file: &std::fs::File) -> std::io::Result<()> {
    if file.metadata()?.is_file() {
        file.sync_all()
    } else {
        Ok(())
    }
}
