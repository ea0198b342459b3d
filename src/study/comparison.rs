//! The `measured_comparison` study: a measured time history (gauge CSV, see
//! [`crate::measured`]) set beside a run — per gauge and per bubble period, the peak error, the
//! RMS error, the correlation and the lag — in a table, in `summary.json`, in a `.rrd` with
//! `measured/…` and `simulated/…` series for overlay in the viewer, and in SVG figures.
//! The thesis compared its model with the "Red Snapper" tests this way; that data is not public.

use super::cli::StudyArgs;
use super::config::StudyFile;
use super::driver::{Embedded, RecordChoice};
use super::probe::StationHistory;
use super::runner::{run_case, write_json, RunOptions};
use crate::error::{ConfigError, InvalidField};
use crate::measured::{compare_periods, MeasuredRecord, Quantity};
use crate::plot::LinePlot;
use crate::recording::{write_series_rrd, RunDirectory, Series};
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// The gauge record the shipped `studies/measured_comparison.toml` names (compiled in).
const SHIPPED_GAUGES: &str = "studies/data/synthetic_gauges.csv";

/// `measured_comparison.toml`.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ComparisonFile {
    name: String,
    #[serde(default)]
    description: String,
    /// The gauge CSV, relative to the working directory.
    measured_csv: String,
    /// The study whose case is run.
    study: String,
    /// The case of that study.
    case: String,
}

fn simulated(station: &StationHistory, quantity: Quantity) -> Option<&[f64]> {
    Some(match quantity {
        Quantity::VerticalDisplacement => &station.vertical_displacement_m,
        Quantity::VerticalVelocity => &station.vertical_velocity_m_per_s,
        Quantity::VerticalAcceleration => &station.vertical_acceleration_m_per_s2,
        Quantity::VerticalBendingMoment => &station.vertical_bending_moment_nm,
        Quantity::VerticalShearForce => &station.vertical_shear_force_n,
        Quantity::LateralDisplacement => &station.lateral_displacement_m,
        Quantity::LateralVelocity => &station.lateral_velocity_m_per_s,
        Quantity::LateralAcceleration => &station.lateral_acceleration_m_per_s2,
        Quantity::LateralBendingMoment => &station.lateral_bending_moment_nm,
        Quantity::LateralShearForce => &station.lateral_shear_force_n,
        Quantity::LongitudinalStrain => return None,
    })
}

/// Runs the measured comparison file `text` (its study read beside `path` when there, else
/// the embedded one; the gauge CSV from `--measured`, the file it names, or the shipped
/// synthetic one).
pub fn comparison_run(
    args: &StudyArgs,
    text: &str,
    path: Option<&Path>,
    embedded: &Embedded,
) -> anyhow::Result<()> {
    let source_name = path.map_or("the comparison file".to_string(), |p| {
        p.display().to_string()
    });
    let spec: ComparisonFile = toml::from_str(text).map_err(|e| ConfigError::Parse {
        source_name: source_name.clone(),
        message: e.to_string(),
    })?;
    // bad input, all three (they ended with exit status 1, as a failed run): a `--case`, a study
    // that is not there, a case the study does not have
    if !args.run.cases.is_empty() {
        return Err(InvalidField::new(
            "--case",
            args.run.cases.join(", "),
            format!(
                "the comparison runs the case its file names (`case = \"{}\"` in {source_name}): \
                 change it there to compare another",
                spec.case
            ),
        )
        .into());
    }
    let record = match &args.measured {
        Some(path) => MeasuredRecord::read(path)?,
        // the shipped record is compiled in (a binary run outside the repository has no
        // studies/ folder); any other file must be there: a path that does not read is an
        // error, never silently the synthetic gauges
        None if spec.measured_csv == SHIPPED_GAUGES && !Path::new(&spec.measured_csv).is_file() => {
            MeasuredRecord::parse(embedded.gauges_csv, &spec.measured_csv)?
        }
        None => MeasuredRecord::read(&spec.measured_csv).map_err(|e| {
            anyhow::Error::new(crate::error::InvalidField::new(
                "measured_csv",
                &spec.measured_csv,
                format!("the measured gauge record cannot be read: {e}"),
            ))
        })?,
    };
    let (study_text, study_source) = embedded
        .study(&spec.study, path)
        .map_err(|e| InvalidField::new("study", &spec.study, e.to_string()))?;
    let mut file = StudyFile::from_toml(&study_text, &study_source)?;
    let cases = file.cases()?;
    let names: Vec<String> = cases.iter().map(|c| c.name.clone()).collect();
    let case = cases
        .into_iter()
        .find(|c| c.name == spec.case)
        .ok_or_else(|| {
            InvalidField::new(
                "case",
                &spec.case,
                format!(
                    "study `{}` has no such case (it has: {})",
                    spec.study,
                    names.join(", ")
                ),
            )
        })?;
    // a gauge off the hull would be compared with the nearest end node's response, silently
    let hull = case.config.hull.build()?;
    let stern_x_m = hull.node_x()[0];
    let bow_x_m = stern_x_m + hull.length();
    // slack for a gauge written at a rounded end position, m
    let slack_m = 1e-6 * hull.length();
    for (i, gauge) in record.gauges.iter().enumerate() {
        if !(stern_x_m - slack_m..=bow_x_m + slack_m).contains(&gauge.x_m) {
            return Err(crate::error::InvalidField::new(
                format!("gauges[{i}].x_m"),
                crate::error::number(gauge.x_m),
                format!(
                    "gauge `{}` of {} lies off the hull of case `{}`: its nodes run from x = {} \
                     m (stern) to {} m (bow)",
                    gauge.name,
                    args.measured
                        .as_ref()
                        .map_or(spec.measured_csv.clone(), |p| p.display().to_string()),
                    spec.case,
                    crate::error::number(stern_x_m),
                    crate::error::number(bow_x_m)
                ),
            )
            .into());
        }
    }
    let stations: Vec<f64> = record.gauges.iter().map(|g| g.x_m).collect();
    file.study.velocity_stations_m = Some(stations);
    let options = RunOptions {
        recording: args.run.recording(RecordChoice::Steps)?,
        root: args.run.out.clone(),
        progress: true,
        size_limit: crate::preflight::SizeLimit::new(args.run.allow_large),
        ..RunOptions::default()
    };
    // a run folder of its own, recorded or not (concurrent runs never share one)
    let run_id = RunDirectory::next_run_id(&options.root, &spec.name)?;
    let stop = Arc::new(AtomicBool::new(false));
    crate::recording::install_interrupt_handler(stop.clone()).ok();
    eprintln!("{}: {}", spec.name, spec.description);
    let synthetic = record
        .comments
        .iter()
        .any(|c| c.to_ascii_uppercase().contains("SYNTHETIC"));
    if synthetic {
        eprintln!("note: the measured file says it is SYNTHETIC — not data from any real trial");
    }
    let outcome = run_case(&spec.name, &run_id, &file.study, &case, &options, stop)?;
    let h = &outcome.histories;
    // period windows: the start, each bubble minimum, the end of the run
    let mut boundaries = vec![h.time_s.first().copied().unwrap_or(0.0)];
    let scenario_minima: Vec<f64> = {
        let built = crate::scenario::Scenario::build(case.config.clone())?;
        built
            .bubble
            .as_ref()
            .map(|b| b.history().minima().iter().map(|m| m.time_s).collect())
            .unwrap_or_default()
    };
    boundaries.extend(scenario_minima);
    boundaries.push(h.time_s.last().copied().unwrap_or(0.0));
    boundaries.dedup_by(|a, b| (*a - *b).abs() < 1e-9);

    let dir = super::runner::study_dir(&options, &spec.name, &run_id);
    std::fs::create_dir_all(dir.join("figures"))?;
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut table = format!(
        "{:<20} {:<32} {:>6} {:>15} {:>10} {:>9} {:>11} {:>9}\n",
        "gauge",
        "quantity",
        "period",
        "window s",
        "peak err %",
        "RMS err %",
        "correlation",
        "lag ms"
    );
    for gauge in &record.gauges {
        let station = h.stations.iter().min_by(|a, b| {
            (a.x_m - gauge.x_m)
                .abs()
                .total_cmp(&(b.x_m - gauge.x_m).abs())
        });
        let Some(station) = station else { continue };
        let Some(values) = simulated(station, gauge.quantity) else {
            table.push_str(&format!(
                "{:<20} {:<32} the run does not compute {}\n",
                gauge.name,
                gauge.quantity.as_str(),
                gauge.quantity.as_str()
            ));
            continue;
        };
        series.push(Series {
            entity: format!("measured/{}", gauge.name),
            name: format!("{} measured ({})", gauge.name, gauge.quantity.unit()),
            times_s: record.times_s.clone(),
            values: gauge.values.clone(),
        });
        series.push(Series {
            entity: format!("simulated/{}", gauge.name),
            name: format!(
                "{} simulated at x = {:.2} m ({})",
                gauge.name,
                station.x_m,
                gauge.quantity.unit()
            ),
            times_s: h.time_s.clone(),
            values: values.to_vec(),
        });
        LinePlot::new(format!("{}: measured and simulated", gauge.name))
            .x_label("time (s)")
            .y_label(gauge.quantity.axis_label())
            .series("measured", &record.times_s, &gauge.values)
            .series(
                format!("simulated (x = {:.2} m)", station.x_m),
                &h.time_s,
                values,
            )
            .write_svg(dir.join("figures").join(format!("{}.svg", gauge.name)))?;
        match compare_periods(
            &record.times_s,
            &gauge.values,
            &h.time_s,
            values,
            &boundaries,
        ) {
            Ok(periods) => {
                for p in &periods {
                    table.push_str(&format!(
                        "{:<20} {:<32} {:>6} {:>7.3}–{:<7.3} {:>10.1} {:>9.1} {:>11} {:>9.1}\n",
                        gauge.name,
                        gauge.quantity.as_str(),
                        p.period + 1,
                        p.start_time_s,
                        p.end_time_s,
                        p.peak_error_percent,
                        p.rms_error_percent,
                        p.correlation.map_or("—".into(), |c| format!("{c:.3}")),
                        1e3 * p.peak_lag_s
                    ));
                }
                rows.push(serde_json::json!({
                    "gauge": gauge.name,
                    "x_m": gauge.x_m,
                    "simulated_x_m": station.x_m,
                    "quantity": gauge.quantity.as_str(),
                    "periods": periods,
                }));
            }
            Err(e) => {
                table.push_str(&format!(
                    "{:<20} {:<32} not compared: {e}\n",
                    gauge.name,
                    gauge.quantity.as_str()
                ));
                rows.push(serde_json::json!({"gauge": gauge.name, "error": e.to_string()}));
            }
        }
    }
    let description = format!(
        "# {}\n\n{}\n\nMeasured file: `{}`{}\n\nRun: study `{}`, case `{}`. Series: `measured/<gauge>` \
         and `simulated/<gauge>` (the simulated one at the hull station nearest the gauge).\n\n```\n{table}```\n",
        spec.name,
        spec.description,
        spec.measured_csv,
        if synthetic { " — **SYNTHETIC example, not trial data**" } else { "" },
        spec.study,
        spec.case
    );
    let rrd = dir.join("comparison.rrd");
    write_series_rrd(
        &rrd,
        &format!("{}/{run_id}", spec.name),
        &description,
        &series,
    )?;
    let summary = serde_json::json!({
        "study": spec.name,
        "measured_csv": spec.measured_csv,
        "synthetic": synthetic,
        "run": outcome.summary,
        "period_boundaries_s": boundaries,
        "gauges": rows,
    });
    write_json(&dir.join("summary.json"), &summary)?;
    if args.run.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        print!("{table}");
        println!(
            "periods: {:?} s",
            boundaries
                .iter()
                .map(|b| (b * 1e4).round() / 1e4)
                .collect::<Vec<_>>()
        );
        println!("overlay: {}", rrd.display());
        println!("summary: {}", dir.join("summary.json").display());
    }
    Ok(())
}
