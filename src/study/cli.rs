//! The command line every study binary and `whipsim run` share, the printed table and the
//! study summary.

use super::config::StudyFile;
use super::driver::{run_file, RecordChoice, RunArgs};
use super::embedded::EMBEDDED;
use super::runner::{run_study, study_dir, write_json, CaseError, CaseOutcome, RunOptions};
use crate::preflight::SizeLimit;
use clap::Parser;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Options of a study binary and of `whipsim run`.
#[derive(Parser, Debug, Clone)]
#[command(
    version,
    about = "Runs a whipsim study: every case, recorded, with its energy and damping table.",
    after_help = crate::exit::STATUS_HELP
)]
pub struct StudyArgs {
    /// The file to run (TOML): a study, a plain run config (run as a one-case study), the
    /// damping budget or a measured comparison. Default: the binary's embedded study.
    #[arg(long, short)]
    pub config: Option<PathBuf>,
    /// The shared run options.
    #[command(flatten)]
    pub run: RunArgs,
    /// Measured comparison only: the measured gauge CSV (default: the file named in its TOML).
    #[arg(long)]
    pub measured: Option<PathBuf>,
}

impl StudyArgs {
    /// The default options (the main job as `whipsim` runs it).
    pub fn defaults() -> Self {
        Self::parse_from(["whipsim"])
    }
}

/// Mechanisms worth a column: dissipating at least 0.05 % of the input in some case.
pub fn mechanisms(outcomes: &[&CaseOutcome]) -> Vec<String> {
    let mut set = BTreeSet::new();
    for o in outcomes {
        for (k, v) in &o.summary.dissipated_percent {
            if v.abs() >= 0.05 {
                set.insert(k.clone());
            }
        }
    }
    set.into_iter().collect()
}

/// The study's table as text: one row per case.
pub fn table(outcomes: &[&CaseOutcome]) -> String {
    let width = outcomes
        .iter()
        .map(|o| o.summary.name.chars().count())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut out = String::new();
    let header = format!(
        "{:<width$} {:>9} {:>9} {:>9} {:>11} {:>9} {:>10} {:>8} {:>8}  {}",
        "case",
        "ζ 2-node",
        "ζ logdec",
        "ζ lat",
        "energy kJ",
        "balance",
        "M_mid MN·m",
        "dissip %",
        "whip %",
        "dissipated, % of the energy given (of it from whipping modes)"
    );
    out.push_str(&header);
    out.push('\n');
    out.push_str(&"-".repeat(header.chars().count().max(100)));
    out.push('\n');
    let zeta = |z: Option<f64>| {
        z.map_or("—".to_string(), |z| {
            format!("{:.3} %", without_negative_zero(100.0 * z, 3))
        })
    };
    for o in outcomes {
        let s = &o.summary;
        if let Some(f) = &s.failure {
            // no peaks or ratios from a run that did not finish
            out.push_str(&format!("{:<width$} {}\n", s.name, f.table_cell()));
            continue;
        }
        let find = |mode: &str| s.identification.iter().find(|i| i.mode == mode);
        let mut parts: Vec<(&String, f64)> = s
            .dissipated_percent
            .iter()
            .filter(|(_, v)| v.abs() >= 0.05)
            .map(|(k, v)| (k, *v))
            .collect();
        parts.sort_by(|a, b| b.1.total_cmp(&a.1));
        let dissipated = if parts.is_empty() {
            "none".to_string()
        } else {
            parts
                .iter()
                .map(|(k, v)| {
                    let whip = s.whipping_dissipated_percent.get(*k).copied();
                    format!(
                        "{} {:.2} ({})",
                        shorten(k),
                        v,
                        whip.map_or("—".into(), |w| format!("{w:.2}"))
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        let total: f64 = s.dissipated_percent.values().sum();
        let whipping: f64 = s.whipping_dissipated_percent.values().sum();
        let mut row = format!(
            "{:<width$} {:>9} {:>9} {:>9} {:>11.2} {:>9.1e} {:>10.3} {:>8.2} {:>8.2}  {}",
            s.name,
            zeta(s.zeta_2node),
            zeta(find("vertical_2node").and_then(|i| i.zeta_log_decrement)),
            zeta(find("lateral_2node").and_then(|i| i.zeta_envelope)),
            (s.work_input_j + s.initial_mechanical_j) / 1e3,
            s.balance_error_relative,
            s.peak_bending_moment_nm / 1e6,
            without_negative_zero(total, 2),
            without_negative_zero(whipping, 2),
            dissipated
        );
        if s.status != "completed" {
            row.push_str(&format!("  [{}]", s.status));
        }
        out.push_str(&row);
        out.push('\n');
    }
    out.push_str(
        "ζ: equivalent damping ratio of the (wet) 2-node mode from its free decay (envelope fit; log decrement beside it; ζ lat: lateral 2-node).\n\
         energy: work done by the loads + initial mechanical energy. balance: ledger balance error over that energy.\n\
         M_mid: peak vertical bending moment at x = L/2 (linear between the two stations around it).\n\
         dissip %: all mechanisms' dissipation in % of that energy; whip %: the part of it taken from the hull's whipping \
         (vertical and lateral bending) modes, the rest from axial, torsion and rigid motion and the devices' own DOF.\n",
    );
    out
}

fn shorten(name: &str) -> String {
    let s = name
        .replace("_damping", "")
        .replace("/viscous", "")
        .replace("coulomb_friction/friction", "coulomb")
        .replace("hysteretic/material", "hysteretic");
    s.strip_suffix("/damper").map(str::to_string).unwrap_or(s)
}

/// The `table` rows of the summary.
pub fn table_json(outcomes: &[&CaseOutcome]) -> serde_json::Value {
    serde_json::Value::Array(
        outcomes
            .iter()
            .map(|o| {
                let s = &o.summary;
                serde_json::json!({
                    "name": s.name,
                    "status": s.status,
                    "failure": s.failure,
                    "zeta_2node": s.zeta_2node,
                    "dissipated_percent": s.dissipated_percent,
                    "whipping_dissipated_percent": s.whipping_dissipated_percent,
                    "balance_error_relative": s.balance_error_relative,
                    "peak_bending_moment_nm": s.peak_bending_moment_nm,
                })
            })
            .collect(),
    )
}

/// Entry point of a study binary: runs `--config FILE`, else the embedded study `name`.
pub fn study_main(name: &str) -> anyhow::Result<()> {
    let args = StudyArgs::parse();
    run_args(&args, name)
}

/// Runs `args.config`, else the embedded study `name`.
pub fn run_args(args: &StudyArgs, name: &str) -> anyhow::Result<()> {
    match &args.config {
        Some(path) => {
            let text = crate::config::read_text(path)?;
            run_file(
                args,
                &text,
                &path.display().to_string(),
                Some(path),
                &EMBEDDED,
            )
        }
        None => {
            let (text, source) = EMBEDDED.study(name, None)?;
            run_file(args, &text, &source, None, &EMBEDDED)
        }
    }
}

/// Runs every case of a study and prints its table; writes the study's `summary.json` and
/// figures.
pub fn run_study_file(args: &StudyArgs, file: &StudyFile) -> anyhow::Result<()> {
    let run = &args.run;
    let mut options = RunOptions {
        recording: run.recording(RecordChoice::Steps)?,
        root: run.out.clone(),
        plots: !run.no_plots,
        size_limit: SizeLimit::new(run.allow_large),
        only: run.cases.clone(),
        ..RunOptions::default()
    };
    if let Some(j) = run.jobs {
        options.jobs = j.max(1);
    }
    let stop = Arc::new(AtomicBool::new(false));
    crate::recording::install_interrupt_handler(stop.clone()).ok();
    eprintln!(
        "study {}: {}",
        file.study.name,
        file.study.description.lines().next().unwrap_or("")
    );
    let (run_id, outcomes) = run_study(file, &options, stop)?;
    if super::runner::all_refused(&outcomes) {
        // no case ran: no table, no summary, no figures (and no folder, see run_study)
        let errors: Vec<CaseError> = outcomes
            .iter()
            .filter_map(|o| o.as_ref().err().cloned())
            .collect();
        exit_if_failed(&[], &errors);
    }
    let ok: Vec<&CaseOutcome> = outcomes.iter().filter_map(|o| o.as_ref().ok()).collect();
    let errors: Vec<CaseError> = outcomes
        .iter()
        .filter_map(|o| o.as_ref().err().cloned())
        .collect();
    let dir = study_dir(&options, &file.study.name, &run_id);
    let summary = serde_json::json!({
        "study": file.study.name,
        "description": file.study.description,
        "run_id": run_id,
        "table": table_json(&ok),
        "cases": ok.iter().map(|o| &o.summary).collect::<Vec<_>>(),
        "errors": errors,
    });
    // written before anything is printed, reported after the table: the cases ran either way
    let written = write_json(&dir.join("summary.json"), &summary);
    // figures that cannot be written to disk (a full disk) fail the study like its summary;
    // a figure the data does not allow is a warning
    let mut figures_not_written = None;
    if options.plots && written.is_ok() {
        match super::figures::write_figures(&dir, &file.study.name, &ok) {
            Ok(_) => {}
            Err(e @ crate::plot::PlotError::Io { .. }) => figures_not_written = Some(e),
            Err(e) => eprintln!("warning: plots not written: {e}"),
        }
    }
    if run.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!("{}", table(&ok));
        for o in &ok {
            for w in &o.summary.warnings {
                eprintln!("  {:<24} warning: {w}", o.summary.name);
            }
            println!(
                "  {:<24} {} — {} Newton solves, {:.2} s",
                o.summary.name,
                o.summary.message,
                o.summary.newton_iterations,
                o.summary.wall_time_s
            );
            for id in &o.summary.identification {
                if let (Some(a), Some(b)) = (id.window_start_s, id.window_end_s) {
                    println!(
                        "  {:<24} {:<15} ζ {:.3} % (log dec {:.3} %), f_d {:.3} Hz (eigen {:.3} Hz), window {:.3}–{:.3} s, {} peaks",
                        o.summary.name,
                        id.mode,
                        without_negative_zero(100.0 * id.zeta_envelope.unwrap_or(f64::NAN), 3),
                        without_negative_zero(
                            100.0 * id.zeta_log_decrement.unwrap_or(f64::NAN),
                            3
                        ),
                        id.damped_frequency_hz.unwrap_or(f64::NAN),
                        id.eigen_frequency_hz,
                        a,
                        b,
                        id.peaks_used.unwrap_or(0)
                    );
                }
            }
            if let Some(d) = &o.summary.recording_dir {
                println!(
                    "  {:<24} recorded to {d}/ (run.rrd, run.mcap)",
                    o.summary.name
                );
            }
        }
        if written.is_ok() {
            println!("summary: {}", dir.join("summary.json").display());
        }
    }
    if let Err(e) = written {
        report_failures(&ok, &errors);
        anyhow::bail!(
            "the study summary could not be written: {e}; the cases ran (table above{}), \
             their folders are under {}",
            if errors.is_empty() {
                ""
            } else {
                ", errors above"
            },
            dir.display()
        );
    }
    exit_if_failed(&ok, &errors);
    if let Some(e) = figures_not_written {
        anyhow::bail!(
            "the figures could not be written: {e}; the cases ran and their summary is in {}",
            dir.join("summary.json").display()
        );
    }
    Ok(())
}

/// Prints one line per case that failed to start or did not complete and ends the program
/// (no backtrace: a failed case is a result, not a crash) with status 2 when a case was
/// refused for bad input, else 1.
pub(crate) fn exit_if_failed(ok: &[&CaseOutcome], errors: &[CaseError]) {
    let failed = report_failures(ok, errors);
    if errors.is_empty() && failed == 0 {
        return;
    }
    eprintln!(
        "error: {} of {} case(s) did not complete",
        errors.len() + failed,
        errors.len() + ok.len()
    );
    use std::io::Write;
    std::io::stdout().flush().ok();
    let status = if errors.iter().any(|e| e.bad_input) {
        crate::exit::BAD_INPUT
    } else {
        crate::exit::RUN_FAILED
    };
    std::process::exit(i32::from(status));
}

/// Prints one line per case that failed to start, did not complete, or ran but whose summary
/// could not be written; returns how many cases ran and did not end well.
pub(crate) fn report_failures(ok: &[&CaseOutcome], errors: &[CaseError]) -> usize {
    for e in errors {
        eprintln!("error: {e}");
    }
    let mut failed = 0;
    for o in ok {
        if let Some(f) = &o.summary.failure {
            eprintln!("error: {}", f.line(&o.summary.name));
            failed += 1;
        } else if o.summary.status != "completed" {
            // the run completed but its summary is not on disk (`summary_not_written`)
            eprintln!(
                "error: case {} {}: {}",
                o.summary.name, o.summary.status, o.summary.message
            );
            failed += 1;
        }
    }
    failed
}

/// `value`, or +0 where it would print as a negative zero with `decimals` decimals: an undamped
/// run's identified ζ of −1e-8 (round-off) reads "0.000 %", not "-0.000 %". NaN stays NaN.
fn without_negative_zero(value: f64, decimals: i32) -> f64 {
    if (value * 10f64.powi(decimals)).round() == 0.0 {
        0.0
    } else {
        value
    }
}

#[cfg(test)]
mod number_tests {
    use super::without_negative_zero;

    #[test]
    fn a_value_that_rounds_to_zero_prints_without_a_sign() {
        assert_eq!(format!("{:.3}", without_negative_zero(-1.0e-6, 3)), "0.000");
        assert_eq!(format!("{:.3}", without_negative_zero(-0.0, 3)), "0.000");
        assert_eq!(format!("{:.2}", without_negative_zero(-0.004, 2)), "0.00");
        // what does not round to zero keeps its sign and its digits
        assert_eq!(
            format!("{:.3}", without_negative_zero(-0.0006, 3)),
            "-0.001"
        );
        assert_eq!(format!("{:.2}", without_negative_zero(86.2, 2)), "86.20");
        assert!(without_negative_zero(f64::NAN, 3).is_nan());
    }
}
