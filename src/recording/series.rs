//! Loose time series to a `.rrd` file: a measured record set beside a run, or any other set of
//! histories that is not a solver run. Each series is one entity on the `sim_time` timeline,
//! sent as columns; the text is logged static.

use super::rerun_stream::{open_rrd, TIME_TIMELINE};
use super::RecordingError;
use rerun::archetypes::{Scalars, SeriesLines, TextDocument};
use rerun::TimeColumn;
use std::path::Path;

/// One time series.
#[derive(Debug, Clone)]
pub struct Series {
    /// Entity path (`measured/midship_velocity`).
    pub entity: String,
    /// Legend name.
    pub name: String,
    /// Times, s.
    pub times_s: Vec<f64>,
    /// Values (in the unit the name says).
    pub values: Vec<f64>,
}

fn failure(what: &str, e: impl std::fmt::Display) -> RecordingError {
    RecordingError::Rerun(format!("{what}: {e}"))
}

/// Writes `series` and a markdown `description` to `path` (a complete, footed `.rrd`).
pub fn write_series_rrd(
    path: &Path,
    recording_id: &str,
    description: &str,
    series: &[Series],
) -> Result<(), RecordingError> {
    let rec = open_rrd(path, recording_id, recording_id)?;
    rec.log_static("description", &TextDocument::from_markdown(description))
        .map_err(|e| failure("description", e))?;
    for s in series {
        if s.times_s.len() != s.values.len() {
            return Err(RecordingError::InvalidContext {
                field: "series",
                reason: format!(
                    "{}: {} times and {} values",
                    s.entity,
                    s.times_s.len(),
                    s.values.len()
                ),
            });
        }
        rec.log_static(
            s.entity.as_str(),
            &SeriesLines::new().with_names([s.name.as_str()]),
        )
        .map_err(|e| failure(&s.entity, e))?;
        let columns = Scalars::new(s.values.iter().copied())
            .columns_of_unit_batches()
            .map_err(|e| failure(&s.entity, e))?;
        rec.send_columns(
            s.entity.as_str(),
            [TimeColumn::new_duration_secs(
                TIME_TIMELINE,
                s.times_s.iter().copied(),
            )],
            columns,
        )
        .map_err(|e| failure(&s.entity, e))?;
    }
    rec.flush_blocking().map_err(|e| failure("flush", e))?;
    drop(rec);
    Ok(())
}
