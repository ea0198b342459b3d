//! The damping budget: every case of every listed study side by side in one table.

use super::cli::{table, table_json, StudyArgs};
use super::config::StudyFile;
use super::driver::{Embedded, RecordChoice};
use super::runner::{run_study, study_dir, write_json, CaseOutcome, RunOptions};
use crate::preflight::SizeLimit;
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// `damping_budget.toml`: which studies go into the budget.
#[derive(Debug, Clone, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct BudgetFile {
    name: String,
    #[serde(default)]
    description: String,
    studies: Vec<String>,
}

/// Runs every case of every study the budget file `text` lists (each read beside `path`
/// when there, else the embedded one) and prints one table. Default `--record summary`.
pub fn budget_run(
    args: &StudyArgs,
    text: &str,
    path: Option<&Path>,
    embedded: &Embedded,
) -> anyhow::Result<()> {
    let budget: BudgetFile =
        toml::from_str(text).map_err(|e| crate::error::ConfigError::Parse {
            source_name: path.map_or("the damping budget file".into(), |p| {
                p.display().to_string()
            }),
            message: e.to_string(),
        })?;
    // before any folder exists
    super::config::check_folder_name("name", &budget.name)?;
    let run = &args.run;
    if !run.cases.is_empty() {
        return Err(crate::error::InvalidField::new(
            "--case",
            run.cases.join(", "),
            "the damping budget runs every case of its studies; run one study for single cases",
        )
        .into());
    }
    let mut options = RunOptions {
        recording: run.recording(RecordChoice::Summary)?,
        root: run.out.clone(),
        plots: !run.no_plots,
        size_limit: SizeLimit::new(run.allow_large),
        only: Vec::new(),
        ..RunOptions::default()
    };
    if let Some(j) = run.jobs {
        options.jobs = j.max(1);
    }
    if let Some(settings) = options.recording.as_mut() {
        // the viewer opens each case on its mechanisms
        settings
            .layout
            .get_or_insert_with(|| "damping_budget".into());
    }
    let stop = Arc::new(AtomicBool::new(false));
    crate::recording::install_interrupt_handler(stop.clone()).ok();
    // every study found and every case checked before the first one runs: a study that does
    // not exist, or a refused case in the last one, used to be found after the others ran
    let mut files = Vec::new();
    for (i, name) in budget.studies.iter().enumerate() {
        let (text, source) = embedded.study(name, path).map_err(|e| {
            crate::error::InvalidField::new(format!("studies[{i}]"), name, e.to_string())
        })?;
        let file = StudyFile::from_toml(&text, &source)?;
        let cases = file.cases()?;
        super::refusal::check_cases(&cases, &options)
            .map_err(|e| e.context(format!("study `{name}`")))?;
        files.push((name, source, file, cases.len()));
    }
    let mut all: Vec<CaseOutcome> = Vec::new();
    let mut errors = Vec::new();
    for (name, source, file, count) in &files {
        eprintln!("study {name} ({source}): {count} case(s)");
        let (_, outcomes) = run_study(file, &options, stop.clone())?;
        for o in outcomes {
            match o {
                Ok(mut o) => {
                    o.summary.name = format!("{name}/{}", o.summary.name);
                    all.push(o);
                }
                Err(e) => errors.push(e.within(name)),
            }
        }
    }
    let refs: Vec<&CaseOutcome> = all.iter().collect();
    // a run folder of its own, recorded or not (concurrent runs never share one)
    let run_id = crate::recording::RunDirectory::next_run_id(&options.root, &budget.name)?;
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
    if run.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        println!("{}", table(&refs));
        println!("summary: {}", dir.join("summary.json").display());
    }
    super::cli::exit_if_failed(&refs, &errors);
    Ok(())
}
