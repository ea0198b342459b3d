//! The `whipsim` command line.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use std::path::PathBuf;
use whipsim::config::RunConfig;
use whipsim::modal::ModalAnalysis;
use whipsim::scenario::Scenario;
use whipsim::study::StudyFile;

/// The embedded default job (run by `whipsim` with no arguments): the bubble-pulse study.
const DEFAULT_STUDY: &str = include_str!("../studies/bubble_pulse.toml");

/// whipsim — the whipping response of a submerged submarine to an underwater explosion, and how
/// much of the whipping energy each damping mechanism takes away.
///
/// With no command, runs the main job on the embedded default submarine.
#[derive(Parser, Debug)]
#[command(
    version,
    about,
    long_about = None,
    after_help = whipsim::exit::STATUS_HELP
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Runs any whipsim file, recorded: a run config (as a one-case study), a study (every
    /// case), the damping budget or a measured comparison — with the options every study
    /// binary has. Without `--config`, the main job (the embedded bubble-pulse study).
    Run(whipsim::study::StudyArgs),
    /// Prints the natural frequencies and mode kinds of a hull (dry, and wet when a
    /// hydrodynamic model is configured).
    Modes {
        /// Run config (TOML). Without it, the embedded default submarine.
        #[arg(long, short)]
        config: Option<PathBuf>,
        /// Print `{"dry": [{"hz", "kind"}, …], "wet": [...]}` instead of a table.
        #[arg(long)]
        json: bool,
        /// Number of modes to list (all by default).
        #[arg(long)]
        count: Option<usize>,
        /// Raise the model size limit (2 GB, 2 min of set-up) to 16 GB and 12 h.
        #[arg(long)]
        allow_large: bool,
    },
    /// Bubble calculator: similitude period and radius of a charge, and the simulated bubble
    /// history in brief (each maximum and minimum, migration per pulse, venting).
    ///
    /// At each bubble minimum (a collapse) the bubble keeps the fraction `--retention` of its
    /// energy: with `--retention-of total` (the default) of its total energy (gas, hydrostatic
    /// and liquid kinetic, images included), so that the total after the minimum is η × the
    /// total before, the loss taken from the gas; with `--retention-of gas` of its gas
    /// internal energy alone (the convention before issue 10, which keeps slightly more than η
    /// of the total). A bubble with little drag reaches its minimum with most of its energy in
    /// migration; when the gas holds less than the total loss asks for, `total` is refused
    /// with the numbers and `gas` still applies.
    ///
    /// With `--config FILE` the bubble is that run config's `[bubble]` section (or a study
    /// file's `[base.bubble]`); `--charge`,
    /// `--mass`, `--depth`, `--water-depth`, `--retention`, `--retention-of` and `--calibrate`
    /// override its fields when given.
    #[command(allow_negative_numbers = true)]
    Bubble {
        /// Run config (TOML) whose `[bubble]` section to use, or a study file (`[base.bubble]`).
        #[arg(long, short)]
        config: Option<PathBuf>,
        /// Charge name: TNT, HBX-1, PETN, Pentolite. Default TNT.
        #[arg(long)]
        charge: Option<String>,
        /// Charge mass, kg (required without --config).
        #[arg(long)]
        mass: Option<f64>,
        /// Charge depth below the free surface, m (required without --config).
        #[arg(long)]
        depth: Option<f64>,
        /// Bubble model: hicks, geers_hunter, or both (the two side by side). Default: the
        /// config's, or hicks.
        #[arg(long)]
        model: Option<String>,
        /// Calibrate the gas to the similitude `period` or `radius`. Default period.
        #[arg(long)]
        calibrate: Option<String>,
        /// Fraction η of the bubble energy kept at each minimum, in (0, 1]. Default 0.4.
        #[arg(long)]
        retention: Option<f64>,
        /// Which energy η applies to: `total` (default) or `gas`.
        #[arg(long)]
        retention_of: Option<String>,
        /// Water depth (a rigid sea bed), m. Default: deep water.
        #[arg(long)]
        water_depth: Option<f64>,
        /// Number of bubble pulses (minima) to simulate.
        #[arg(long, default_value_t = 3)]
        pulses: usize,
        /// Print JSON: {"similitude": {"period_s", "max_radius_m"}, "maxima": [...], "minima": [...]}.
        #[arg(long)]
        json: bool,
    },
    /// Rebuilds a Rerun recording (.rrd) from an archived MCAP run: the Rerun path for an
    /// archive (Rerun's own MCAP import shows whipsim's messages as struct columns, not plots).
    Replay {
        /// The run: a case folder (`recordings/<study>/<run-id>/<case>`) or its run.mcap.
        mcap: PathBuf,
        /// The .rrd to write.
        #[arg(long)]
        rrd: PathBuf,
    },
    /// Exports an archived run as one wide table (pandas, polars, DuckDB): one row per
    /// recorded step (`step`, `time [s]`), one column per component of every step-rate channel,
    /// named topic.part.label.field with the unit (`state.displacement.node03.w [m]`; Parquet
    /// also has `unit` and `topic` in each field's metadata). Per-iteration channels
    /// (`/newton/iteration`, `/newton/residual`) are left out: replay or read the MCAP for them.
    Export {
        /// The case folder holding run.mcap (`recordings/<study>/<run-id>/<case>`), or the
        /// run.mcap itself.
        run_dir: PathBuf,
        /// Output format. Default: the one `--out`'s extension names (`.parquet`, `.csv`);
        /// required without it.
        #[arg(long, value_enum)]
        format: Option<whipsim::recording::export::ExportFormat>,
        /// The file to write. Default: run.parquet or run.csv next to run.mcap. An extension
        /// that names the other format than `--format` is refused.
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Compares two archived runs: a table of peak and RMS differences per channel group, and
    /// one .rrd with both runs under compare/a/… and compare/b/… for overlay in the viewer.
    Compare {
        /// First run: a case folder or its run.mcap.
        a: PathBuf,
        /// Second run: a case folder or its run.mcap.
        b: PathBuf,
        /// The overlay .rrd to write. Default: compare.rrd in the working directory.
        #[arg(long, default_value = "compare.rrd")]
        rrd: PathBuf,
    },
    /// Runs a parameter sweep: every point locally (all cores, resumable), one point or chunk
    /// (what a Slurm array task runs), a Slurm job array (`--slurm`), or the table (`--collect`).
    Sweep(whipsim::sweep::SweepArgs),
    /// Repairs the recordings of a run that did not close them (killed with `kill -9`, crashed,
    /// power loss, out of disk): every `.mcap` and `.rrd` under PATH (a run folder, a case
    /// folder, a study folder or one file) is rewritten from its readable part, up to the last
    /// complete chunk, so that the standard readers open it (MCAP summary and `rerun rrd verify`
    /// included). The damaged originals are kept as `<file>.damaged`; complete files are left
    /// alone, and so are files a running process still writes (`in use`, exit status 1).
    Recover {
        /// A run folder (`recordings/<study>/<run-id>`), a case folder, or one file.
        path: PathBuf,
        /// Print what was done as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Prints the resolved config (every default filled in) of a run config, or of every case
    /// of a study file (default: the embedded main job's cases).
    Config {
        /// Run config or study file (TOML).
        #[arg(long, short)]
        config: Option<PathBuf>,
    },
}

/// Reads a run config, or the first case of a study file; any other kind of whipsim file is
/// refused, named for what it is.
fn load(config: &Option<PathBuf>) -> Result<RunConfig> {
    let (text, name) = match config {
        Some(path) => (
            whipsim::config::read_text(path)?,
            path.display().to_string(),
        ),
        None => (DEFAULT_STUDY.to_string(), "<embedded default>".to_string()),
    };
    use whipsim::study::FileKind;
    let what = match FileKind::of(&text) {
        FileKind::RunConfig => return Ok(RunConfig::from_toml(&text, &name)?),
        FileKind::Study => {
            let study = StudyFile::from_toml(&text, &name)?;
            let case = study
                .cases()?
                .into_iter()
                .next()
                .ok_or_else(|| anyhow::anyhow!("{name}: the study has no case"))?;
            return Ok(case.config);
        }
        FileKind::Sweep => "a sweep file: give its base (`[base] study` or `config`)",
        FileKind::Budget => "the damping budget, a list of studies: give one of them",
        FileKind::Comparison => "a measured comparison: give the study it names",
    };
    Err(bad_option("--config", &name, format!("is {what}")))
}

fn modes_json(modal: &ModalAnalysis, count: Option<usize>) -> serde_json::Value {
    let list: Vec<serde_json::Value> = modal
        .modes
        .iter()
        .take(count.unwrap_or(usize::MAX))
        .map(|m| serde_json::json!({"hz": m.frequency_hz, "kind": m.kind.label()}))
        .collect();
    serde_json::Value::Array(list)
}

fn modes(
    config: &Option<PathBuf>,
    json: bool,
    count: Option<usize>,
    allow_large: bool,
) -> Result<()> {
    let cfg = load(config)?;
    let scenario = build(cfg, allow_large)?;
    let dry = &scenario.dry_modes;
    if json {
        let mut out = serde_json::json!({ "dry": modes_json(dry, count) });
        if let Some(wet) = &scenario.wet_modes {
            out["wet"] = modes_json(wet, count);
        }
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    let hull = &scenario.hull;
    println!(
        "hull: {} stations, {:.2} m, {:.1} t, {:?} beam, {:?} mass",
        hull.node_count(),
        hull.length(),
        hull.total_mass() / 1000.0,
        hull.theory(),
        hull.mass_formulation()
    );
    let wet = scenario.wet_modes.as_ref();
    println!(
        "{:>4}  {:>10}  {:>10}  {:<10} {:>6}",
        "mode",
        "dry Hz",
        if wet.is_some() { "wet Hz" } else { "" },
        "kind",
        "order"
    );
    for (i, m) in dry
        .modes
        .iter()
        .take(count.unwrap_or(usize::MAX))
        .enumerate()
    {
        let order = match (m.kind, m.order_in_kind) {
            (whipsim::modal::ModeKind::Vertical | whipsim::modal::ModeKind::Lateral, Some(o)) => {
                format!("{}-node", o + 2)
            }
            (_, Some(o)) => format!("{}", o + 1),
            (_, None) => "-".into(),
        };
        // the wet mode of the same kind and order (mode order can change when wet)
        let wet_hz = wet
            .and_then(|w| match m.order_in_kind {
                Some(o) => w.find(m.kind, o).map(|x| format!("{:.4}", x.frequency_hz)),
                None => Some(format!("{:.4}", 0.0)),
            })
            .unwrap_or_default();
        println!(
            "{:>4}  {:>10.4}  {:>10}  {:<10} {:>6}",
            i + 1,
            m.frequency_hz,
            wet_hz,
            m.kind.label(),
            order
        );
    }
    Ok(())
}

fn recover(path: &std::path::Path, json: bool) -> Result<()> {
    use whipsim::recording::recover::RecoveryAction;
    let files = whipsim::recording::recover::recover(path)
        .with_context(|| format!("recovering {}", path.display()))?;
    let failed = files
        .iter()
        .filter(|f| {
            matches!(
                f.action,
                RecoveryAction::Unrecoverable { .. } | RecoveryAction::InUse
            )
        })
        .count();
    let outcome = || {
        if failed == 0 {
            Ok(())
        } else {
            Err(anyhow::anyhow!(
                "{failed} of {} file(s) under {} could not be recovered or are still being \
                 written (left as they were; see above)",
                files.len(),
                path.display()
            ))
        }
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&files)?);
        return outcome();
    }
    for f in &files {
        match &f.action {
            RecoveryAction::AlreadyComplete => {
                println!("complete  {} ({} messages)", f.path.display(), f.messages)
            }
            RecoveryAction::Repaired { damaged, stopped } => {
                let unfinished = match f.unfinished_step_messages {
                    0 => String::new(),
                    n => format!(" and {n} message(s) of the next, cut short"),
                };
                let reach = match (f.last_step, f.last_time_s) {
                    (Some(step), Some(t)) => {
                        format!(", every step up to step {step} (t = {t:.6} s){unfinished}")
                    }
                    _ => String::new(),
                };
                println!(
                    "repaired  {} ({} messages{reach}; {} → {} bytes; reading stopped at {stopped}); original kept as {}",
                    f.path.display(),
                    f.messages,
                    f.bytes_before,
                    f.bytes_after,
                    damaged.display()
                );
            }
            RecoveryAction::Unrecoverable { reason } => {
                println!("failed    {}: {reason}", f.path.display())
            }
            RecoveryAction::InUse => println!(
                "in use    {}: another process holds it: the run, still writing it, or a \
                 second `whipsim recover` (left alone: let the run end, or stop it with Ctrl-C, \
                 which closes its files; recover only what a killed run left)",
                f.path.display()
            ),
        }
    }
    outcome()
}

/// Builds a scenario within the size limit, announcing a large model's cost first.
fn build(cfg: RunConfig, allow_large: bool) -> Result<Scenario> {
    if let Ok(estimate) = whipsim::preflight::CostEstimate::of(&cfg) {
        if estimate.is_large() {
            eprintln!("note: a large model: {estimate}");
        }
    }
    let limit = whipsim::preflight::SizeLimit::new(allow_large);
    Scenario::build_with(cfg, limit).context("setting the run up")
}

fn main() -> std::process::ExitCode {
    whipsim::exit::main(|| dispatch(Cli::parse()))
}

fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        None => {
            // the main job: the bubble-pulse study on the embedded default submarine
            whipsim::study::run_args(&whipsim::study::StudyArgs::defaults(), "bubble_pulse")
        }
        Some(Command::Run(args)) => whipsim::study::run_args(&args, "bubble_pulse"),
        Some(Command::Modes {
            config,
            json,
            count,
            allow_large,
        }) => modes(&config, json, count, allow_large),
        Some(Command::Bubble {
            config,
            charge,
            mass,
            depth,
            model,
            calibrate,
            retention,
            retention_of,
            water_depth,
            pulses,
            json,
        }) => {
            let mut cfg = match &config {
                Some(path) => bubble_section(path)?,
                None => {
                    let (Some(mass), Some(depth)) = (mass, depth) else {
                        return Err(bad_option(
                            "--mass, --depth",
                            "missing",
                            "give --mass and --depth, or --config FILE with a [bubble] section",
                        ));
                    };
                    whipsim::bubble::BubbleConfig::new("TNT", mass, depth)
                }
            };
            if let Some(charge) = charge {
                cfg.charge = charge;
            }
            if let Some(mass) = mass {
                cfg.mass_kg = mass;
            }
            if let Some(depth) = depth {
                cfg.depth_m = depth;
            }
            let both = model.as_deref() == Some("both");
            if let Some(model) = model.filter(|m| m != "both") {
                cfg.model = model
                    .parse()
                    .map_err(|e: String| bad_option("--model", &model, e))?;
            }
            if let Some(calibrate) = calibrate {
                cfg.calibrate = match calibrate.as_str() {
                    "period" => whipsim::bubble::CalibrationTarget::Period,
                    "radius" => whipsim::bubble::CalibrationTarget::Radius,
                    other => {
                        return Err(bad_option("--calibrate", other, "use `period` or `radius`"))
                    }
                };
            }
            if let Some(eta) = retention {
                cfg.energy_retention = eta;
            }
            if let Some(of) = retention_of {
                cfg.energy_retention_of = match of.as_str() {
                    "total" => whipsim::bubble::RetentionOf::Total,
                    "gas" => whipsim::bubble::RetentionOf::Gas,
                    other => {
                        return Err(bad_option("--retention-of", other, "use `total` or `gas`"))
                    }
                };
            }
            if water_depth.is_some() {
                cfg.water_depth_m = water_depth;
            }
            if both {
                let mut reports = Vec::new();
                for kind in [
                    whipsim::bubble::BubbleModelKind::Hicks,
                    whipsim::bubble::BubbleModelKind::GeersHunter,
                ] {
                    let cfg = whipsim::bubble::BubbleConfig {
                        model: kind,
                        ..cfg.clone()
                    };
                    reports.push(whipsim::bubble::bubble_report(&cfg, pulses)?);
                }
                if json {
                    println!("{}", serde_json::to_string_pretty(&reports)?);
                } else {
                    for r in &reports {
                        print!("{}", whipsim::bubble::render_text(r));
                        println!();
                    }
                    print!("{}", whipsim::bubble::render_comparison(&reports));
                }
                return Ok(());
            }
            let report = whipsim::bubble::bubble_report(&cfg, pulses)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&report)?);
            } else {
                print!("{}", whipsim::bubble::render_text(&report));
            }
            Ok(())
        }
        Some(Command::Replay { mcap, rrd }) => {
            // a case folder stands for its run.mcap, as for export and compare
            let mcap = whipsim::recording::export::mcap_path(&mcap)?;
            whipsim::recording::check_output_file("--rrd", &rrd, &[&mcap])?;
            refuse_extension("--rrd", &rrd, &["mcap"], "a Rerun recording (.rrd)")?;
            // written beside the target and moved into place once whole
            let output = whipsim::recording::OutputFile::new("--rrd", &rrd)?;
            let stats = whipsim::recording::replay::replay(&mcap, output.path())?;
            output.commit()?;
            // on stderr: the .rrd itself may be going to stdout (`--rrd /dev/stdout | rerun -`)
            eprintln!("wrote {} ({stats})", rrd.display());
            Ok(())
        }
        Some(Command::Export {
            run_dir,
            format,
            out,
        }) => {
            let format = export_format(format, out.as_deref())?;
            if let (Some(out), Ok(input)) = (&out, whipsim::recording::export::mcap_path(&run_dir))
            {
                whipsim::recording::check_output_file("--out", out, &[&input])?;
            }
            if let Some(out) = &out {
                refuse_extension("--out", out, &["mcap", "rrd"], "a table (.parquet or .csv)")?;
            }
            let stats = whipsim::recording::export::export(&run_dir, format, out.as_deref())?;
            // on stderr: the table itself may be going to stdout (`--out /dev/stdout`)
            eprintln!(
                "wrote {} ({} rows, {} columns)",
                stats.path.display(),
                stats.rows,
                stats.columns
            );
            Ok(())
        }
        Some(Command::Compare { a, b, rrd }) => {
            // a case folder stands for its run.mcap, as for export and replay
            let a = whipsim::recording::export::mcap_path(&a)?;
            let b = whipsim::recording::export::mcap_path(&b)?;
            whipsim::recording::check_output_file("--rrd", &rrd, &[&a, &b])?;
            refuse_extension("--rrd", &rrd, &["mcap"], "a Rerun recording (.rrd)")?;
            let output = whipsim::recording::OutputFile::new("--rrd", &rrd)?;
            let comparison = whipsim::recording::compare::compare(&a, &b, Some(output.path()))?;
            output.commit()?;
            if is_stdout(&rrd) {
                // the overlay went to stdout (`--rrd /dev/stdout | rerun -`): the table must not
                // follow it into the stream
                eprint!("{}", comparison.table());
                eprintln!("overlay: {}", rrd.display());
            } else {
                print!("{}", comparison.table());
                println!("overlay: {}", rrd.display());
            }
            Ok(())
        }
        Some(Command::Sweep(args)) => whipsim::sweep::sweep_main(&args),
        Some(Command::Recover { path, json }) => recover(&path, json),
        Some(Command::Config { config }) => {
            let (text, name) = match &config {
                Some(path) => (
                    whipsim::config::read_text(path)?,
                    path.display().to_string(),
                ),
                None => (DEFAULT_STUDY.to_string(), "<embedded default>".to_string()),
            };
            print!(
                "{}",
                whipsim::study::driver::resolved_configs(&text, &name)?
            );
            Ok(())
        }
    }
}

/// Refuses an output file named with an extension of `wrong` (case-insensitive): the command
/// writes `what` (`replay --rrd run.mcap` wrote a Rerun recording named `.mcap`, which every
/// MCAP reader then refused).
fn refuse_extension(
    option: &str,
    path: &std::path::Path,
    wrong: &[&str],
    what: &str,
) -> Result<()> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match extension {
        Some(e) if wrong.contains(&e.as_str()) => Err(bad_option(
            option,
            &path.display().to_string(),
            format!("names a .{e} file, but this command writes {what}: give a name to match"),
        )),
        _ => Ok(()),
    }
}

/// The export format: `--format`, or the one `--out`'s extension names. A `--out` of one
/// format's extension with `--format` the other (`--out table.csv --format parquet` wrote a
/// Parquet file named `.csv`) is refused, and so is a call that names neither.
fn export_format(
    format: Option<whipsim::recording::export::ExportFormat>,
    out: Option<&std::path::Path>,
) -> Result<whipsim::recording::export::ExportFormat> {
    use whipsim::recording::export::ExportFormat;
    let by_extension = out
        .and_then(|p| p.extension())
        .and_then(|e| e.to_str())
        .and_then(|e| match e.to_ascii_lowercase().as_str() {
            "csv" => Some(ExportFormat::Csv),
            "parquet" | "pq" => Some(ExportFormat::Parquet),
            _ => None,
        });
    match (format, by_extension) {
        (Some(f), Some(e)) if f != e => Err(bad_option(
            "--out",
            &out.map(|p| p.display().to_string()).unwrap_or_default(),
            format!(
                "its extension names {} but --format is {}: give one or the other, or both alike",
                e.extension(),
                f.extension()
            ),
        )),
        (Some(f), _) => Ok(f),
        (None, Some(e)) => Ok(e),
        (None, None) => Err(bad_option(
            "--format",
            "missing",
            "give --format parquet or --format csv (or an --out ending in .parquet or .csv)",
        )),
    }
}

/// Whether `path` is this process's standard output (`/dev/stdout`, `/proc/self/fd/1`, or the
/// pipe or file stdout is): the same device and inode.
fn is_stdout(path: &std::path::Path) -> bool {
    use std::os::fd::AsFd;
    use std::os::unix::fs::MetadataExt;
    let Ok(target) = std::fs::metadata(path) else {
        return false;
    };
    let Ok(stdout) = std::io::stdout().as_fd().try_clone_to_owned() else {
        return false;
    };
    std::fs::File::from(stdout)
        .metadata()
        .is_ok_and(|m| m.dev() == target.dev() && m.ino() == target.ino())
}

/// A command-line value refused: bad input (exit status 2), named by its option.
fn bad_option(option: &str, value: &str, reason: impl Into<String>) -> anyhow::Error {
    whipsim::error::InvalidField::new(option, value, reason).into()
}

/// The `[bubble]` table of a run config, or the `[base.bubble]` table of a study file.
fn bubble_section(path: &std::path::Path) -> anyhow::Result<whipsim::bubble::BubbleConfig> {
    use serde::Deserialize;
    let text = whipsim::config::read_text(path)?;
    let table: toml::Table =
        toml::from_str(&text).map_err(|e| whipsim::error::ConfigError::Parse {
            source_name: path.display().to_string(),
            message: e.to_string(),
        })?;
    let (field, value) = match (
        table.get("bubble"),
        table.get("base").and_then(|b| b.get("bubble")),
    ) {
        (Some(v), _) => ("bubble", v.clone()),
        (None, Some(v)) => ("base.bubble", v.clone()),
        (None, None) => {
            return Err(bad_option(
                "--config",
                &path.display().to_string(),
                "has no [bubble] section (nor a study's [base.bubble]): give a config with a \
                 charge, or --mass and --depth",
            ))
        }
    };
    whipsim::bubble::BubbleConfig::deserialize(value).map_err(|e| {
        whipsim::error::ConfigError::Parse {
            source_name: path.display().to_string(),
            message: format!("[{field}]: {e}"),
        }
        .into()
    })
}
