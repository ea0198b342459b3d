//! The command line every study binary shares, the printed table and the study summary.

use super::config::StudyFile;
use super::runner::{run_study, study_dir, write_json, CaseOutcome, RunOptions};
use crate::recording::{RecordingLevel, RecordingSettings, StepRange};
use clap::Parser;
use std::collections::BTreeSet;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Options of a study binary.
#[derive(Parser, Debug, Clone)]
#[command(
    version,
    about = "Runs a whipsim study: every case, recorded, with its energy and damping table."
)]
pub struct StudyArgs {
    /// Study file (TOML) to run instead of the study's embedded one.
    #[arg(long, short)]
    pub config: Option<PathBuf>,
    /// Recording level: `full` (every iteration's residual vector too), `steps`, `summary`,
    /// or `none` (no .rrd/.mcap, only the summary and plots). Default `steps` for a study,
    /// `summary` for the damping budget.
    #[arg(long)]
    pub record: Option<String>,
    /// Record every N-th step.
    #[arg(long, default_value_t = 1)]
    pub every: usize,
    /// Full Newton iteration traces for steps A..B only (e.g. `100..120`).
    #[arg(long)]
    pub trace_steps: Option<String>,
    /// Root folder of the recordings.
    #[arg(long, default_value = "recordings")]
    pub out: PathBuf,
    /// Cases run at once (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only this case (repeatable).
    #[arg(long = "case")]
    pub cases: Vec<String>,
    /// Skip the static plots.
    #[arg(long)]
    pub no_plots: bool,
    /// Print the study summary as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Also stream live to a Rerun viewer at this gRPC URL (give `default` for
    /// rerun+http://127.0.0.1:9876/proxy), beside the .rrd files.
    #[arg(long)]
    pub connect: Option<String>,
    /// Also spawn a Rerun viewer (`rerun` on PATH, e.g. from `pip install rerun-sdk==0.36.3`)
    /// and stream to it live.
    #[arg(long)]
    pub spawn: bool,
    /// measured_comparison only: the measured gauge CSV (default: the file named in its TOML).
    #[arg(long)]
    pub measured: Option<PathBuf>,
}

fn recording_settings(
    args: &StudyArgs,
    default_level: &str,
) -> anyhow::Result<Option<RecordingSettings>> {
    let level = match args.record.as_deref().unwrap_or(default_level) {
        "none" => return Ok(None),
        "full" => RecordingLevel::Full,
        "steps" => RecordingLevel::Steps,
        "summary" => RecordingLevel::Summary,
        other => anyhow::bail!("--record `{other}`: use full, steps, summary or none"),
    };
    let mut settings = RecordingSettings::with_level(level);
    if args.every == 0 {
        anyhow::bail!("--every 0: record at least every step (1) or every N-th");
    }
    settings.every = args.every;
    settings.connect = args.connect.as_ref().map(|u| {
        if u == "default" {
            String::new()
        } else {
            u.clone()
        }
    });
    settings.spawn = args.spawn;
    if let Some(range) = &args.trace_steps {
        let parsed: StepRange = range
            .parse()
            .map_err(|e| anyhow::anyhow!("--trace-steps `{range}`: {e}"))?;
        settings.trace = Some(parsed);
    }
    settings
        .validate()
        .map_err(|e| anyhow::anyhow!("recording settings: {e}"))?;
    Ok(Some(settings))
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
    let zeta = |z: Option<f64>| z.map_or("—".to_string(), |z| format!("{:.3} %", 100.0 * z));
    for o in outcomes {
        let s = &o.summary;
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
            total,
            whipping,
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
         M_mid: peak vertical bending moment amidships.\n\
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

/// Entry point of a study binary: `embedded` is the study file compiled in.
pub fn study_main(embedded: &str, source_name: &str) -> anyhow::Result<()> {
    let args = StudyArgs::parse();
    run_from_args(&args, embedded, source_name)
}

/// Runs a study from parsed arguments.
pub fn run_from_args(args: &StudyArgs, embedded: &str, source_name: &str) -> anyhow::Result<()> {
    let file = match &args.config {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?;
            StudyFile::from_toml(&text, &path.display().to_string())?
        }
        None => StudyFile::from_toml(embedded, source_name)?,
    };
    let mut options = RunOptions {
        recording: recording_settings(args, "steps")?,
        root: args.out.clone(),
        plots: !args.no_plots,
        only: args.cases.clone(),
        ..RunOptions::default()
    };
    if let Some(j) = args.jobs {
        options.jobs = j.max(1);
    }
    let stop = Arc::new(AtomicBool::new(false));
    crate::recording::install_interrupt_handler(stop.clone()).ok();
    eprintln!(
        "study {}: {}",
        file.study.name,
        file.study.description.lines().next().unwrap_or("")
    );
    let (run_id, outcomes) = run_study(&file, &options, stop)?;
    let ok: Vec<&CaseOutcome> = outcomes.iter().filter_map(|o| o.as_ref().ok()).collect();
    let errors: Vec<&String> = outcomes.iter().filter_map(|o| o.as_ref().err()).collect();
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
    if options.plots && written.is_ok() {
        if let Err(e) = super::figures::write_figures(&dir, &file.study.name, &ok) {
            eprintln!("warning: plots not written: {e}");
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!("{}", table(&ok));
        for o in &ok {
            for id in &o.summary.identification {
                if let (Some(a), Some(b)) = (id.window_start_s, id.window_end_s) {
                    println!(
                        "  {:<24} {:<15} ζ {:.3} % (log dec {:.3} %), f_d {:.3} Hz (eigen {:.3} Hz), window {:.3}–{:.3} s, {} peaks",
                        o.summary.name,
                        id.mode,
                        100.0 * id.zeta_envelope.unwrap_or(f64::NAN),
                        100.0 * id.zeta_log_decrement.unwrap_or(f64::NAN),
                        id.damped_frequency_hz.unwrap_or(f64::NAN),
                        id.eigen_frequency_hz,
                        a,
                        b,
                        id.peaks_used.unwrap_or(0)
                    );
                }
            }
        }
        if written.is_ok() {
            println!("summary: {}", dir.join("summary.json").display());
        }
    }
    for e in &errors {
        eprintln!("error: {e}");
    }
    for o in ok.iter().filter(|o| o.summary.status != "completed") {
        eprintln!(
            "case {} {}: {}",
            o.summary.name, o.summary.status, o.summary.message
        );
    }
    if let Err(e) = written {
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
    let failed: Vec<&str> = ok
        .iter()
        .filter(|o| o.summary.status != "completed")
        .map(|o| o.summary.name.as_str())
        .collect();
    if !errors.is_empty() || !failed.is_empty() {
        anyhow::bail!(
            "{} case(s) did not complete: {}",
            errors.len() + failed.len(),
            failed.join(", ")
        );
    }
    Ok(())
}

/// `damping_budget.toml`: which studies go into the budget.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct BudgetFile {
    name: String,
    #[serde(default)]
    description: String,
    studies: Vec<String>,
}

/// Entry point of the `damping_budget` binary: runs every case of every listed study and
/// prints one table. `studies` maps study names to their embedded files.
pub fn budget_main(embedded: &str, studies: &[(&str, &str)]) -> anyhow::Result<()> {
    let args = StudyArgs::parse();
    let text = match &args.config {
        Some(path) => std::fs::read_to_string(path)
            .map_err(|e| anyhow::anyhow!("cannot read {}: {e}", path.display()))?,
        None => embedded.to_string(),
    };
    let budget: BudgetFile =
        toml::from_str(&text).map_err(|e| anyhow::anyhow!("damping budget file: {e}"))?;
    super::config::check_folder_name("name", &budget.name)?;
    let mut options = RunOptions {
        recording: recording_settings(&args, "summary")?,
        root: args.out.clone(),
        plots: !args.no_plots,
        only: Vec::new(),
        ..RunOptions::default()
    };
    if let Some(j) = args.jobs {
        options.jobs = j.max(1);
    }
    let stop = Arc::new(AtomicBool::new(false));
    crate::recording::install_interrupt_handler(stop.clone()).ok();
    let mut all: Vec<CaseOutcome> = Vec::new();
    let mut errors = Vec::new();
    for name in &budget.studies {
        let Some((_, text)) = studies.iter().find(|(n, _)| n == name) else {
            anyhow::bail!(
                "damping budget: no study `{name}` (known: {})",
                studies
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        };
        let file = StudyFile::from_toml(text, &format!("studies/{name}.toml"))?;
        eprintln!("study {name}: {} case(s)", file.cases()?.len());
        let (_, outcomes) = run_study(&file, &options, stop.clone())?;
        for o in outcomes {
            match o {
                Ok(mut o) => {
                    o.summary.name = format!("{name}/{}", o.summary.name);
                    all.push(o);
                }
                Err(e) => errors.push(format!("{name}: {e}")),
            }
        }
    }
    let refs: Vec<&CaseOutcome> = all.iter().collect();
    let run_id = if options.recording.is_some() {
        crate::recording::RunDirectory::next_run_id(&options.root, &budget.name)?
    } else {
        "unrecorded".into()
    };
    let dir = study_dir(&options, &budget.name, &run_id);
    let summary = serde_json::json!({
        "study": budget.name,
        "description": budget.description,
        "run_id": run_id,
        "table": table_json(&refs),
        "cases": refs.iter().map(|o| &o.summary).collect::<Vec<_>>(),
        "errors": errors,
    });
    write_json(&dir.join("summary.json"), &summary)?;
    if options.plots {
        if let Err(e) = super::figures::write_figures(&dir, &budget.name, &refs) {
            eprintln!("warning: plots not written: {e}");
        }
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!("{}", table(&refs));
        println!("summary: {}", dir.join("summary.json").display());
    }
    for e in &errors {
        eprintln!("error: {e}");
    }
    if !errors.is_empty() {
        anyhow::bail!("{} case(s) failed to run", errors.len());
    }
    Ok(())
}
