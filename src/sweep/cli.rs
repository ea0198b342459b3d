//! `whipsim sweep SWEEP.toml`: run the points locally (all cores, progress bar, resumable),
//! one point or a chunk (what a Slurm array task runs), write and submit a Slurm array, or
//! collect the table.

use super::collect::{gather, table};
use super::exec::{is_done, run_points};
use super::plan::SweepPlan;
use super::slurm::{self, ArrayJob, SlurmOptions};
use super::store::{PointResult, SweepDir};
use crate::error::InvalidField;
use anyhow::Context;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// Options of `whipsim sweep`.
#[derive(clap::Args, Debug, Clone)]
pub struct SweepArgs {
    /// The sweep file (TOML): a `[sweep]` header, a `[base]` and `[[parameter]]`s.
    pub sweep: PathBuf,
    /// Root folder: the sweep's folder is `<out>/<sweep name>/`.
    #[arg(long, default_value = "recordings/sweeps")]
    pub out: PathBuf,
    /// Points run at once locally (default: the machine's cores).
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Run only this point (its index, 0-based: what a Slurm array task runs).
    #[arg(long, conflicts_with_all = ["chunk", "collect", "slurm"])]
    pub point: Option<usize>,
    /// Run only chunk N: points N·C … N·C + C − 1, C = --chunk-size.
    #[arg(long, conflicts_with_all = ["collect"])]
    pub chunk: Option<usize>,
    /// Points per chunk (with --chunk, and per array task with --slurm). Default 1.
    #[arg(long, default_value_t = 1)]
    pub chunk_size: usize,
    /// Write the table (table.csv, table.parquet) and figures from the stored results.
    #[arg(long)]
    pub collect: bool,
    /// Only check the sweep (every point's config) and list the points.
    #[arg(long)]
    pub check: bool,
    /// Write an sbatch job-array script and submit it.
    #[arg(long, conflicts_with_all = ["collect", "check"])]
    pub slurm: bool,
    /// With --slurm: write the script, do not submit it.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
    /// With --slurm: the partition.
    #[arg(long, requires = "slurm")]
    pub partition: Option<String>,
    /// With --slurm: time limit per array task (`HH:MM:SS`, `D-HH`, …).
    #[arg(long, requires = "slurm")]
    pub time: Option<String>,
    /// With --slurm: array tasks running at once (`%K`).
    #[arg(long, requires = "slurm")]
    pub max_parallel: Option<usize>,
    /// With --slurm: the account.
    #[arg(long, requires = "slurm")]
    pub account: Option<String>,
    /// With --slurm: memory per task (`2G`).
    #[arg(long, requires = "slurm")]
    pub mem: Option<String>,
    /// With --slurm: a further sbatch option, verbatim (repeatable), e.g. `--sbatch=--qos=short`.
    #[arg(long = "sbatch", requires = "slurm")]
    pub sbatch: Vec<String>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

fn absolute(p: &Path) -> anyhow::Result<PathBuf> {
    std::path::absolute(p).with_context(|| format!("cannot resolve {}", p.display()))
}

fn print_table_summary(results: &[Option<PointResult>]) -> (usize, usize, usize) {
    let done = results
        .iter()
        .flatten()
        .filter(|r| r.status == "completed")
        .count();
    let not_run = results.iter().filter(|r| r.is_none()).count();
    (done, results.len() - done - not_run, not_run)
}

/// Writes the table and the figures; returns the files written.
pub fn collect(plan: &SweepPlan, dir: &SweepDir) -> anyhow::Result<Vec<PathBuf>> {
    let results = gather(plan, dir);
    let t = table(plan, &results);
    let mut written = Vec::new();
    let csv = dir.path.join("table.csv");
    std::fs::write(&csv, t.to_csv()).with_context(|| format!("cannot write {}", csv.display()))?;
    written.push(csv);
    let parquet = dir.path.join("table.parquet");
    super::parquet_file::write(&t, &parquet)?;
    written.push(parquet);
    match super::figures::write_figures(plan, &t, &dir.path.join("figures")) {
        Ok(files) => written.extend(files),
        Err(e) => eprintln!("warning: figures not written: {e}"),
    }
    Ok(written)
}

/// Runs `whipsim sweep`.
pub fn sweep_main(args: &SweepArgs) -> anyhow::Result<()> {
    let plan = SweepPlan::load(&args.sweep)?;
    let n = plan.points.len();
    if args.check {
        println!(
            "sweep {}: {} point(s), {} parameter(s), recording `{}`",
            plan.file.sweep.name,
            n,
            plan.parameters.len(),
            plan.file.sweep.record
        );
        for p in &plan.points {
            println!("  {}  {}", p.id, p.describe(&plan.parameters));
        }
        return Ok(());
    }
    let dir = SweepDir::create(&args.out, &plan.file.sweep.name)?;
    if args.collect {
        let files = collect(&plan, &dir)?;
        let (done, failed, not_run) = print_table_summary(&gather(&plan, &dir));
        println!(
            "sweep {}: {n} point(s): {done} completed, {failed} not completed, {not_run} not run",
            plan.file.sweep.name
        );
        for f in files {
            println!("wrote {}", f.display());
        }
        return Ok(());
    }
    if args.chunk_size == 0 {
        // bad command-line values are bad input (exit status 2), named by their option
        return Err(InvalidField::new("--chunk-size", 0, "at least 1 point per chunk").into());
    }
    if args.slurm {
        let pending: Vec<usize> = (0..n)
            .filter(|&i| !is_done(&dir, &plan.points[i]))
            .map(|i| i / args.chunk_size)
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect();
        let job = ArrayJob {
            name: plan.file.sweep.name.clone(),
            executable: std::env::current_exe().context("cannot find the whipsim executable")?,
            sweep_file: absolute(&args.sweep)?,
            out: absolute(&args.out)?,
            sweep_dir: absolute(&dir.path)?,
            tasks: pending,
            points: n,
        };
        let options = SlurmOptions {
            partition: args.partition.clone(),
            time: args.time.clone(),
            max_parallel: args.max_parallel,
            chunk_size: args.chunk_size,
            account: args.account.clone(),
            mem: args.mem.clone(),
            extra: args.sbatch.clone(),
        };
        let text = slurm::script(&job, &options)?;
        let path = slurm::write_script(&job.sweep_dir, &text)?;
        println!(
            "wrote {} ({} array task(s) for {} point(s) left of {n})",
            path.display(),
            job.tasks.len(),
            (0..n).filter(|&i| !is_done(&dir, &plan.points[i])).count()
        );
        if args.dry_run {
            println!("not submitted (--dry-run): sbatch {}", path.display());
        } else {
            let id = slurm::submit(&path)?;
            println!(
                "submitted job {id}; when it is done: whipsim sweep {} --out {} --collect",
                args.sweep.display(),
                args.out.display()
            );
        }
        return Ok(());
    }
    let indices: Vec<usize> = match (args.point, args.chunk) {
        (Some(p), _) => {
            if p >= n {
                return Err(InvalidField::new(
                    "--point",
                    p,
                    format!("the sweep has points 0..{}", n - 1),
                )
                .into());
            }
            vec![p]
        }
        (None, Some(c)) => {
            let start = c.saturating_mul(args.chunk_size);
            if start >= n {
                return Err(InvalidField::new(
                    "--chunk",
                    c,
                    format!(
                        "with --chunk-size {} the sweep has chunks 0..{}",
                        args.chunk_size,
                        (n - 1) / args.chunk_size
                    ),
                )
                .into());
            }
            (start..(start + args.chunk_size).min(n)).collect()
        }
        (None, None) => (0..n).collect(),
    };
    let whole = args.point.is_none() && args.chunk.is_none();
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |c| c.get()))
        .max(1);
    let stop = Arc::new(AtomicBool::new(false));
    crate::recording::install_interrupt_handler(stop.clone()).ok();
    let todo = indices
        .iter()
        .filter(|&&i| !is_done(&dir, &plan.points[i]))
        .count();
    let bar = if args.quiet || !whole {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(todo as u64)
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} points  {elapsed_precise} (eta {eta})  {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    if whole {
        eprintln!(
            "sweep {}: {n} point(s), {} to run, {jobs} at a time, into {}",
            plan.file.sweep.name,
            todo,
            dir.path.display()
        );
    }
    let tally = run_points(&plan, &dir, &indices, jobs, stop, &|r: &PointResult| {
        if r.status != "completed" {
            bar.println(format!(
                "  point {} {}: {}",
                r.id,
                r.status,
                r.reason.as_deref().unwrap_or("")
            ));
        } else if !whole {
            eprintln!("  point {} completed in {:.2} s", r.id, r.timings.total_s);
        }
        bar.set_message(format!("{} {}", r.id, r.status));
        bar.inc(1);
    })?;
    bar.finish_and_clear();
    eprintln!(
        "sweep {}: {} completed, {} not completed, {} already done, {} held by another runner",
        plan.file.sweep.name, tally.completed, tally.failed, tally.skipped, tally.busy
    );
    if whole {
        for f in collect(&plan, &dir)? {
            println!("wrote {}", f.display());
        }
    }
    if tally.failed > 0 {
        anyhow::bail!(
            "{} point(s) did not complete (their reasons are in the table's `reason` column)",
            tally.failed
        );
    }
    Ok(())
}
