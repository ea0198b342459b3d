//! Newton convergence for the Rerun viewer: log10 channels of the iteration norms on the
//! `newton_iteration` timeline (Rerun 0.36 has no logarithmic axis), the residual tolerance as
//! a reference line on the same scale, a note saying which norms these are, a per-step summary
//! of every Newton solve, and the flight recorder's vectors of a failed run.
//!
//! Entities (one series each, per iteration):
//! - `newton/log10/residual_norm_inf`: log10 ‖R‖∞, R in N (translations) and N·m (rotations);
//! - `newton/log10/relative_residual`: log10 (‖R‖∞ / force scale), the quantity the residual
//!   test compares with `solver.newton.residual_tolerance`;
//! - `newton/log10/increment_norm_inf`: log10 ‖δx‖∞ of the increment the iteration applied,
//!   m or rad (missing at the predictor, which applies none);
//! - `newton/log10/residual_tolerance`: log10 of `solver.newton.residual_tolerance`.
//!
//! Per step, at the step's last iteration on `newton_iteration` (also on `step` and `sim_time`),
//! written by [`NewtonViews`] from the Newton iteration channel (so only at the levels that
//! record iterations):
//! - `newton/step/iterations`: the solves the step took (0: the predictor was accepted);
//! - `newton/step/decided_by/<criterion>`: the same count, one point series per criterion that
//!   ended the step (`residual`, `increment`, `both`, `absolute_floor`, `diverged`, and
//!   `not_converged` for a step whose last recorded iteration still said "continue");
//! - `newton/step/line_search_backtracks`: the line-search halvings of the step, summed;
//! - `newton/step_log`: a text log line per step: the criterion in words, the iterations, the
//!   last relative residual against the tolerance, the worst DOF by name (node, component) and
//!   its residual, the backtracks; level WARN for a step with backtracks, ERROR for one that
//!   did not converge.
//!
//! After a failure, from the flight-recorder channel (written whatever the level):
//! - `newton/flight_recorder/residual_bars`, `…/increment_bars`: bar charts over the DOF (plan
//!   order: u, v, w, θx, θy, θz of every node, then the devices' DOF) of each kept iteration,
//!   on `newton_iteration` (the failing iteration last);
//! - `newton/flight_recorder/worst_dofs`: the residual of the DOF that are worst at the failing
//!   iteration, one named series each, over the kept iterations;
//! - `newton/flight_recorder/summary`: a text document: the failing step, the iterations kept
//!   per step, the worst DOF of the failing iteration with residual and increment, and which
//!   bars are which DOF.

use super::plan::{ChannelKey, ChannelPlan, NEWTON_FIELDS};
use super::rerun_stream::{rerun_error, ITERATION_TIMELINE, STEP_TIMELINE, TIME_TIMELINE};
use super::sink::{RunDescription, TimeIndex};
use super::RecordingError;
use rerun::archetypes::{BarChart, Scalars, SeriesLines, SeriesPoints, TextDocument, TextLog};
use rerun::components::{MarkerShape, TensorData, TextLogLevel};
use rerun::{RecordingStream, TimeColumn};

mod flight;
use flight::FlightIteration;

/// The log10 series: (message field, entity path).
pub const LOG10_SERIES: [(&str, &str); 3] = [
    ("residual_norm_inf", "newton/log10/residual_norm_inf"),
    ("relative_residual", "newton/log10/relative_residual"),
    ("increment_norm_inf", "newton/log10/increment_norm_inf"),
];

/// Entity of the residual tolerance line.
pub const TOLERANCE_PATH: &str = "newton/log10/residual_tolerance";

/// Offsets of the [`LOG10_SERIES`] fields in a Newton iteration message (`None` when the
/// message lacks one).
pub fn log10_offsets() -> Vec<(Option<usize>, &'static str, &'static str)> {
    LOG10_SERIES
        .iter()
        .map(|(field, path)| {
            (
                NEWTON_FIELDS.iter().position(|f| f.0 == *field),
                *field,
                *path,
            )
        })
        .collect()
}

/// log10 of a norm; NaN (a gap in the plot) for 0, negative or non-finite values.
pub fn log10_of(v: f64) -> f64 {
    if v > 0.0 && v.is_finite() {
        v.log10()
    } else {
        f64::NAN
    }
}

/// The residual tolerance from a resolved run configuration (TOML), dimensionless.
pub fn residual_tolerance(resolved_config_toml: &str) -> Option<f64> {
    let value: toml::Value = toml::from_str(resolved_config_toml).ok()?;
    value
        .get("solver")?
        .get("newton")?
        .get("residual_tolerance")?
        .as_float()
        .filter(|t| *t > 0.0)
}

/// The markdown note on the norms, for `run/newton`.
pub fn norms_markdown(tolerance: Option<f64>) -> String {
    format!(
        "# Newton convergence\n\n\
         Select the **`newton_iteration`** timeline (one tick per iteration, continuous across \
         steps) in the time panel; `step` and `sim_time` are logged too.\n\n\
         - `newton/log10/residual_norm_inf`: log10 of the **∞-norm** of the residual R (the sum of \
         the resisting forces of every model, src/force/mod.rs) before the iteration's solve; \
         N on translational and N·m on rotational DOF.\n\
         - `newton/log10/relative_residual`: log10 of ‖R‖∞ divided by the **force scale**, the \
         largest absolute entry of any model component's force vector in that iteration (N or \
         N·m). The residual test is relative_residual ≤ residual_tolerance{}.\n\
         - `newton/log10/increment_norm_inf`: log10 of the ∞-norm of the displacement increment \
         δx the iteration applied, m or rad (none at the predictor). The increment test compares \
         it with increment_tolerance × max(‖x₁ − x₀‖∞, increment floor).\n\
         - `newton/iterations_per_step` (on `step`): Newton solves per accepted step; \
         `newton/iteration`: the index within its step (0 = predictor).\n",
        tolerance.map_or(String::new(), |t| format!(
            " = {t:e} (drawn as `newton/log10/residual_tolerance` = {:.2})",
            t.log10()
        ))
    )
}

/// The criteria a step can end with: (message code, entity name, words, colour RGBA).
const DECISIONS: [(u8, &str, &str, u32); 6] = [
    (1, "residual", "converged by the residual test", 0x2CA0_2CFF),
    (
        2,
        "increment",
        "converged by the increment test",
        0x1F77_B4FF,
    ),
    (3, "both", "converged by both tests", 0x17BE_CFFF),
    (
        4,
        "absolute_floor",
        "converged at the force floor F₀",
        0x9467_BDFF,
    ),
    (5, "diverged", "diverged", 0xD627_28FF),
    (
        0,
        "not_converged",
        "not converged at its last recorded iteration",
        0xFF7F_0EFF,
    ),
];

/// The iterations of the step being solved, as far as they have come.
#[derive(Debug, Clone, Copy)]
struct StepSoFar {
    step: i64,
    time_s: f64,
    global_iteration: i64,
    iteration: u32,
    backtracks: f64,
    criterion: u8,
    relative_residual: f64,
    worst_dof: Option<usize>,
    worst_residual: f64,
}

/// Rows of one per-step series.
#[derive(Debug, Default)]
struct Rows {
    steps: Vec<i64>,
    times: Vec<f64>,
    iterations: Vec<i64>,
    values: Vec<f64>,
}

impl Rows {
    fn push(&mut self, at: &StepSoFar, value: f64) {
        self.steps.push(at.step);
        self.times.push(at.time_s);
        self.iterations.push(at.global_iteration);
        self.values.push(value);
    }

    fn indexes(&mut self) -> [TimeColumn; 3] {
        [
            TimeColumn::new_sequence(STEP_TIMELINE, std::mem::take(&mut self.steps)),
            TimeColumn::new_duration_secs(TIME_TIMELINE, std::mem::take(&mut self.times)),
            TimeColumn::new_sequence(ITERATION_TIMELINE, std::mem::take(&mut self.iterations)),
        ]
    }
}

/// Offsets of the Newton iteration message's fields.
#[derive(Debug, Clone, Copy)]
struct Offsets {
    iteration: usize,
    relative_residual: usize,
    criterion: usize,
    backtracks: usize,
    worst_dof: usize,
    worst_residual: usize,
}

impl Offsets {
    fn find() -> Option<Self> {
        let at = |name: &str| NEWTON_FIELDS.iter().position(|f| f.0 == name);
        Some(Self {
            iteration: at("iteration")?,
            relative_residual: at("relative_residual")?,
            criterion: at("criterion")?,
            backtracks: at("line_search_backtracks")?,
            worst_dof: at("worst_dof")?,
            worst_residual: at("worst_residual")?,
        })
    }
}

/// The per-step Newton summary and the flight-recorder views of a Rerun recording (see the
/// module documentation for the entities). Fed with the messages of the Newton iteration,
/// Newton step and flight-recorder channels; cheap per step (a few numbers and one line of
/// text), nothing per iteration beyond the last iteration's values.
#[derive(Debug)]
pub struct NewtonViews {
    prefix: String,
    offsets: Offsets,
    newton_channel: usize,
    flight_channel: Option<usize>,
    /// DOF names by global index (run metadata `dof_names`).
    dof_names: Vec<String>,
    /// DOF names in the plan's DOF order (the flight recorder's vector order).
    flight_labels: Vec<String>,
    tolerance: Option<f64>,
    current: Option<StepSoFar>,
    solves: Rows,
    backtracks: Rows,
    decided: Vec<Rows>,
    decided_started: Vec<bool>,
    log_rows: Rows,
    log_text: Vec<String>,
    log_levels: Vec<&'static str>,
    flight: Vec<FlightIteration>,
    flight_written: bool,
}

impl NewtonViews {
    /// The views of a run with this plan; `None` when the plan has no Newton iteration channel.
    pub fn new(
        prefix: &str,
        plan: &ChannelPlan,
        run: &RunDescription,
        tolerance: Option<f64>,
    ) -> Option<Self> {
        let newton_channel = plan.find(|k| *k == ChannelKey::NewtonIteration)?;
        let flight_channel = plan.find(|k| *k == ChannelKey::FlightRecorder);
        let flight_labels = flight_channel
            .and_then(|c| plan.channels[c].groups.first())
            .map(|g| g.labels.clone())
            .unwrap_or_default();
        let dof_names = run
            .metadata
            .get("dof_names")
            .and_then(|d| serde_json::from_str::<Vec<String>>(d).ok())
            .unwrap_or_default();
        Some(Self {
            prefix: prefix.to_string(),
            offsets: Offsets::find()?,
            newton_channel,
            flight_channel,
            dof_names,
            flight_labels,
            tolerance,
            current: None,
            solves: Rows::default(),
            backtracks: Rows::default(),
            decided: DECISIONS.iter().map(|_| Rows::default()).collect(),
            decided_started: vec![false; DECISIONS.len()],
            log_rows: Rows::default(),
            log_text: Vec::new(),
            log_levels: Vec::new(),
            flight: Vec::new(),
            flight_written: false,
        })
    }

    fn path(&self, p: &str) -> String {
        format!("{}newton/{p}", self.prefix)
    }

    /// Series names and colours (the log10 norms in distinct colours, the tolerance in red).
    pub fn log_static(&self, rec: &RecordingStream) -> Result<(), RecordingError> {
        for (path, colour, width) in [
            (LOG10_SERIES[0].1, 0x7B3F_B0FFu32, 1.0f32),
            (LOG10_SERIES[1].1, 0x1F77_B4FF, 1.0),
            (LOG10_SERIES[2].1, 0x2CA0_2CFF, 1.0),
            (TOLERANCE_PATH, 0xD627_28FF, 2.0),
        ] {
            rec.log_static(
                format!("{}{path}", self.prefix),
                &SeriesLines::update_fields()
                    .with_colors([colour])
                    .with_widths([width]),
            )
            .map_err(err)?;
        }
        fn err(e: impl std::fmt::Display) -> RecordingError {
            rerun_error("newton views", e)
        }
        rec.log_static(
            self.path("step/iterations"),
            &SeriesLines::new()
                .with_names(["solves in the step"])
                .with_colors([0x9090_90FFu32])
                .with_widths([1.0f32]),
        )
        .map_err(err)?;
        rec.log_static(
            self.path("step/line_search_backtracks"),
            &SeriesLines::new()
                .with_names(["line-search halvings in the step"])
                .with_colors([0xE377_C2FFu32]),
        )
        .map_err(err)?;
        Ok(())
    }

    /// One message of plan channel `channel`.
    pub fn write(&mut self, channel: usize, index: &TimeIndex, values: &[f64]) {
        if channel == self.newton_channel {
            self.iteration(index, values);
        } else if Some(channel) == self.flight_channel {
            self.flight_iteration(index, values);
        }
    }

    /// The step whose iterations came so far has ended (accepted, or the run ended).
    pub fn end_step(&mut self) {
        self.close_step();
    }

    fn iteration(&mut self, index: &TimeIndex, values: &[f64]) {
        let o = self.offsets;
        let at = |k: usize| values.get(k).copied().unwrap_or(f64::NAN);
        let iteration = at(o.iteration).max(0.0) as u32;
        if self
            .current
            .is_some_and(|c| c.step != index.step || iteration == 0)
        {
            self.close_step();
        }
        let backtracks = at(o.backtracks);
        let before = self.current.map_or(0.0, |c| c.backtracks);
        let worst = at(o.worst_dof);
        self.current = Some(StepSoFar {
            step: index.step,
            time_s: index.time_s,
            global_iteration: index.iteration.unwrap_or(0),
            iteration,
            backtracks: before
                + if backtracks.is_finite() {
                    backtracks
                } else {
                    0.0
                },
            criterion: at(o.criterion).max(0.0) as u8,
            relative_residual: at(o.relative_residual),
            worst_dof: (worst.is_finite() && worst >= 0.0).then_some(worst as usize),
            worst_residual: at(o.worst_residual),
        });
    }

    fn close_step(&mut self) {
        let Some(c) = self.current.take() else {
            return;
        };
        let solves = f64::from(c.iteration);
        self.solves.push(&c, solves);
        self.backtracks.push(&c, c.backtracks);
        let d = DECISIONS
            .iter()
            .position(|(code, ..)| *code == c.criterion)
            .unwrap_or(DECISIONS.len() - 1);
        self.decided[d].push(&c, solves);
        let dof = c
            .worst_dof
            .map(|k| self.dof_name(k))
            .unwrap_or_else(|| "?".into());
        let converged = (1..=4).contains(&c.criterion);
        let mut line = format!(
            "step {} (t = {:.6} s): {} after {} solve{}; worst DOF {dof}, R = {:.3e} {}; ‖R‖∞/F = {:.2e}{}",
            c.step,
            c.time_s,
            DECISIONS[d].2,
            c.iteration,
            if c.iteration == 1 { "" } else { "s" },
            c.worst_residual,
            crate::dof::force_unit_of(&dof),
            c.relative_residual,
            self.tolerance
                .map(|t| format!(" (tolerance {t:.0e})"))
                .unwrap_or_default(),
        );
        if c.backtracks > 0.0 {
            line.push_str(&format!("; {} line-search halvings", c.backtracks));
        }
        self.log_rows.push(&c, 0.0);
        self.log_text.push(line);
        self.log_levels.push(if !converged {
            TextLogLevel::ERROR
        } else if c.backtracks > 0.0 {
            TextLogLevel::WARN
        } else {
            TextLogLevel::INFO
        });
    }

    fn dof_name(&self, global: usize) -> String {
        self.dof_names
            .get(global)
            .cloned()
            .unwrap_or_else(|| format!("dof{global}"))
    }

    fn flight_iteration(&mut self, index: &TimeIndex, values: &[f64]) {
        let header = super::plan::FLIGHT_RECORDER_HEADER.len();
        let n = self.flight_labels.len();
        let (Some(residual), Some(increment)) = (
            values.get(header..header + n),
            values.get(header + n..header + 2 * n),
        ) else {
            return;
        };
        self.flight.push(FlightIteration {
            step: index.step,
            time_s: index.time_s,
            global_iteration: index.iteration.unwrap_or(0),
            iteration: values.get(1).copied().unwrap_or(0.0).max(0.0) as u32,
            residual: residual.to_vec(),
            increment: increment.to_vec(),
        });
    }

    /// Bytes buffered, estimated: per step its rows (32 bytes each) and its log line.
    pub fn buffered_bytes(&self) -> usize {
        self.log_text.len() * (4 * 32 + 24 + 200)
    }

    /// Sends what is buffered.
    pub fn flush(&mut self, rec: &RecordingStream) -> Result<(), RecordingError> {
        fn err(e: impl std::fmt::Display) -> RecordingError {
            rerun_error("newton views", e)
        }
        if !self.solves.steps.is_empty() {
            let values = std::mem::take(&mut self.solves.values);
            rec.send_columns(
                self.path("step/iterations"),
                self.solves.indexes(),
                Scalars::new(values)
                    .columns_of_unit_batches()
                    .map_err(err)?,
            )
            .map_err(err)?;
            let values = std::mem::take(&mut self.backtracks.values);
            rec.send_columns(
                self.path("step/line_search_backtracks"),
                self.backtracks.indexes(),
                Scalars::new(values)
                    .columns_of_unit_batches()
                    .map_err(err)?,
            )
            .map_err(err)?;
        }
        for (d, (_, name, words, colour)) in DECISIONS.iter().enumerate() {
            if self.decided[d].steps.is_empty() {
                continue;
            }
            let path = self.path(&format!("step/decided_by/{name}"));
            if !self.decided_started[d] {
                self.decided_started[d] = true;
                rec.log_static(
                    path.as_str(),
                    &SeriesPoints::new()
                        .with_names([*words])
                        .with_colors([*colour])
                        .with_markers([if *name == "diverged" || *name == "not_converged" {
                            MarkerShape::Cross
                        } else {
                            MarkerShape::Circle
                        }])
                        .with_marker_sizes([3.0f32]),
                )
                .map_err(err)?;
            }
            let values = std::mem::take(&mut self.decided[d].values);
            rec.send_columns(
                path.as_str(),
                self.decided[d].indexes(),
                Scalars::new(values)
                    .columns_of_unit_batches()
                    .map_err(err)?,
            )
            .map_err(err)?;
        }
        if !self.log_text.is_empty() {
            let texts = std::mem::take(&mut self.log_text);
            let levels = std::mem::take(&mut self.log_levels);
            self.log_rows.values.clear();
            rec.send_columns(
                self.path("step_log"),
                self.log_rows.indexes(),
                TextLog::update_fields()
                    .with_many_text(texts)
                    .with_many_level(levels)
                    .columns_of_unit_batches()
                    .map_err(err)?,
            )
            .map_err(err)?;
        }
        Ok(())
    }

    /// The run has ended: closes the last step, writes the flight recorder's views (when the
    /// run failed) and sends everything.
    pub fn finish(&mut self, rec: &RecordingStream) -> Result<(), RecordingError> {
        self.close_step();
        self.flush(rec)?;
        if !self.flight.is_empty() && !self.flight_written {
            self.flight_written = true;
            self.write_flight(rec)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::flight::{dof_blocks, worst_entries};
    use super::*;

    #[test]
    fn log10_gaps_and_tolerance() {
        assert_eq!(log10_of(1e-8), -8.0);
        assert!(log10_of(0.0).is_nan() && log10_of(f64::INFINITY).is_nan());
        let toml = "[solver]\ndt_s = 1e-4\n[solver.newton]\nresidual_tolerance = 1e-9\n";
        assert_eq!(residual_tolerance(toml), Some(1e-9));
        assert_eq!(residual_tolerance("x = 1"), None);
        assert!(log10_offsets().iter().all(|(o, _, _)| o.is_some()));
        assert!(Offsets::find().is_some());
    }

    #[test]
    fn worst_entries_and_blocks() {
        assert_eq!(worst_entries(&[1.0, -5.0, f64::NAN, 2.0], 3), vec![2, 1, 3]);
        let labels: Vec<String> = ["node00/u", "node01/u", "node00/w", "absorber/x"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let blocks = dof_blocks(&labels);
        assert!(
            blocks.contains("bars 0–1: `u` of node00/u … node01/u"),
            "{blocks}"
        );
        assert!(blocks.contains("bars 3–3: `x`"), "{blocks}");
        assert_eq!(crate::dof::force_unit_of("node01/theta_y"), "N·m");
    }
}
