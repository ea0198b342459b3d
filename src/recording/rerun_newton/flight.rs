//! The flight recorder's views in the `.rrd` (only a run that failed has them): each kept
//! iteration's residual and increment as bars over every DOF, the worst DOF's residual over
//! the kept iterations, and a markdown summary of the failing step.

use super::*;

/// Worst DOF of a failing iteration drawn as their own series.
const WORST_SERIES: usize = 6;
/// Worst DOF of a failing iteration listed in the summary.
const WORST_LISTED: usize = 10;

/// One iteration of the flight recorder.
#[derive(Debug, Clone)]
pub(super) struct FlightIteration {
    pub(super) step: i64,
    pub(super) time_s: f64,
    pub(super) global_iteration: i64,
    pub(super) iteration: u32,
    pub(super) residual: Vec<f64>,
    pub(super) increment: Vec<f64>,
}

impl NewtonViews {
    pub(super) fn write_flight(&self, rec: &RecordingStream) -> Result<(), RecordingError> {
        fn err(e: impl std::fmt::Display) -> RecordingError {
            rerun_error("flight recorder views", e)
        }
        let n = self.flight_labels.len();
        let tensor = |v: &[f64]| TensorData::from(rerun::datatypes::TensorData::from(v.to_vec()));
        let abscissa = tensor(&(0..n).map(|k| k as f64).collect::<Vec<_>>());
        let indexes = || {
            [
                TimeColumn::new_sequence(
                    STEP_TIMELINE,
                    self.flight.iter().map(|f| f.step).collect::<Vec<_>>(),
                ),
                TimeColumn::new_duration_secs(
                    TIME_TIMELINE,
                    self.flight.iter().map(|f| f.time_s).collect::<Vec<_>>(),
                ),
                TimeColumn::new_sequence(
                    ITERATION_TIMELINE,
                    self.flight
                        .iter()
                        .map(|f| f.global_iteration)
                        .collect::<Vec<_>>(),
                ),
            ]
        };
        for (name, colour, pick) in [
            (
                "residual_bars",
                0xD627_28FFu32,
                (|f: &FlightIteration| f.residual.as_slice()) as fn(&FlightIteration) -> &[f64],
            ),
            ("increment_bars", 0x1F77_B4FFu32, |f: &FlightIteration| {
                f.increment.as_slice()
            }),
        ] {
            let path = self.path(&format!("flight_recorder/{name}"));
            rec.log_static(
                path.as_str(),
                &BarChart::update_fields()
                    .with_abscissa(abscissa.clone())
                    .with_color(colour),
            )
            .map_err(err)?;
            let frames: Vec<TensorData> = self.flight.iter().map(|f| tensor(pick(f))).collect();
            rec.send_columns(
                path.as_str(),
                indexes(),
                BarChart::update_fields()
                    .with_many_values(frames)
                    .columns_of_unit_batches()
                    .map_err(err)?,
            )
            .map_err(err)?;
        }
        let Some(last) = self.flight.last() else {
            return Ok(());
        };
        let worst = worst_entries(&last.residual, WORST_LISTED);
        let series: Vec<usize> = worst.iter().take(WORST_SERIES).copied().collect();
        let path = self.path("flight_recorder/worst_dofs");
        rec.log_static(
            path.as_str(),
            &SeriesLines::new().with_names(series.iter().map(|&k| {
                let name = self.flight_labels[k].clone();
                let unit = crate::dof::force_unit_of(&name);
                format!("{name} ({unit})")
            })),
        )
        .map_err(err)?;
        let values: Vec<f64> = self
            .flight
            .iter()
            .flat_map(|f| series.iter().map(move |&k| f.residual[k]))
            .collect();
        let column = rerun::SerializedComponentBatch::new(
            std::sync::Arc::new(rerun::external::arrow::array::Float64Array::from(values))
                as rerun::external::arrow::array::ArrayRef,
            Scalars::descriptor_scalars(),
        )
        .partitioned(vec![series.len(); self.flight.len()])
        .map_err(|e| rerun_error("flight recorder views", e))?;
        rec.send_columns(path.as_str(), indexes(), [column])
            .map_err(err)?;
        rec.log_static(
            self.path("flight_recorder/summary"),
            &TextDocument::from_markdown(self.flight_markdown(&worst)),
        )
        .map_err(err)?;
        Ok(())
    }

    /// The flight recorder in words: kept steps, the failing iteration's worst DOF, the bars.
    fn flight_markdown(&self, worst: &[usize]) -> String {
        let Some(last) = self.flight.last() else {
            return String::new();
        };
        let mut md = format!(
            "# Flight recorder: step {} failed (t = {:.6} s)\n\n\
             The solver kept the residual R and increment δx of every iteration of the last \
             steps; they are written only because the run failed. Select the \
             **`newton_iteration`** timeline: at its end the bars show the failing iteration \
             (iteration {} of step {}, global iteration {}); step back to see earlier ones.\n\n\
             | step | t (s) | iterations kept | global iterations |\n|---|---|---|---|\n",
            last.step, last.time_s, last.iteration, last.step, last.global_iteration
        );
        let mut k = 0;
        while k < self.flight.len() {
            let s = self.flight[k].step;
            let run = self.flight[k..].iter().take_while(|f| f.step == s).count();
            md.push_str(&format!(
                "| {s} | {:.6} | {run} | {}–{} |\n",
                self.flight[k].time_s,
                self.flight[k].global_iteration,
                self.flight[k + run - 1].global_iteration
            ));
            k += run;
        }
        md.push_str(
            "\n## Worst DOF at the failing iteration\n\n| bar | DOF | R | δx |\n|---|---|---|---|\n",
        );
        for &k in worst {
            let name = &self.flight_labels[k];
            let (fu, du) = if crate::dof::force_unit_of(name) == "N·m" {
                ("N·m", "rad")
            } else {
                ("N", "m")
            };
            md.push_str(&format!(
                "| {k} | {name} | {:.4e} {fu} | {:.4e} {du} |\n",
                last.residual[k], last.increment[k]
            ));
        }
        md.push_str("\n## Which bar is which DOF\n\n");
        md.push_str(&dof_blocks(&self.flight_labels));
        md
    }
}

/// Indices of the `count` largest |values| (finite first, then non-finite), largest first.
pub(super) fn worst_entries(values: &[f64], count: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    let key = |v: f64| {
        if v.is_finite() {
            v.abs()
        } else {
            f64::INFINITY
        }
    };
    order.sort_by(|&a, &b| key(values[b]).total_cmp(&key(values[a])));
    order.truncate(count);
    order
}

/// The bar ranges of each DOF component (`0–19: u of node00–node19`), from the labels.
pub(super) fn dof_blocks(labels: &[String]) -> String {
    let component = |l: &str| {
        l.rsplit_once('/')
            .map_or(l.to_string(), |(_, c)| c.to_string())
    };
    let mut out = String::new();
    let mut k = 0;
    while k < labels.len() {
        let c = component(&labels[k]);
        let run = labels[k..].iter().take_while(|l| component(l) == c).count();
        out.push_str(&format!(
            "- bars {k}–{}: `{c}` of {} … {}\n",
            k + run - 1,
            labels[k],
            labels[k + run - 1]
        ));
        k += run;
    }
    out
}
