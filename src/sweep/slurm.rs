//! Slurm job arrays: an sbatch script whose tasks each run one point (or a chunk of points)
//! with `whipsim sweep SWEEP.toml --point $SLURM_ARRAY_TASK_ID`, throttled to K at once with
//! `%K`, submitted with `sbatch` (or only written). The tasks write into the sweep folder,
//! which must be on a file system the nodes share; a task skips points already completed, so
//! the array (or any task of it) can be resubmitted safely. Only tasks with work left are in
//! the array.

use super::error::SweepError;
use std::path::{Path, PathBuf};

/// Options of `--slurm`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SlurmOptions {
    /// `--partition`.
    pub partition: Option<String>,
    /// `--time` (Slurm's formats: `MM`, `HH:MM:SS`, `D-HH`, …) per array task.
    pub time: Option<String>,
    /// Array tasks running at once (`%K`). None: no throttle.
    pub max_parallel: Option<usize>,
    /// Points per array task (≥ 1). Default 1.
    pub chunk_size: usize,
    /// `--account`.
    pub account: Option<String>,
    /// `--mem` per task (e.g. `2G`).
    pub mem: Option<String>,
    /// Further `#SBATCH` lines, verbatim (`--qos=short`).
    pub extra: Vec<String>,
}

/// Quotes `s` for a POSIX shell.
pub fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

/// Slurm's array syntax for sorted task ids: `0-3,7,9-10`.
pub fn array_spec(tasks: &[usize]) -> String {
    let mut parts = Vec::new();
    let mut k = 0;
    while k < tasks.len() {
        let start = tasks[k];
        let mut end = start;
        while k + 1 < tasks.len() && tasks[k + 1] == end + 1 {
            k += 1;
            end = tasks[k];
        }
        parts.push(if start == end {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        k += 1;
    }
    parts.join(",")
}

/// What the script needs to know.
#[derive(Debug, Clone)]
pub struct ArrayJob {
    /// The sweep's name.
    pub name: String,
    /// The whipsim executable, absolute.
    pub executable: PathBuf,
    /// The sweep file, absolute.
    pub sweep_file: PathBuf,
    /// The `--out` root, absolute.
    pub out: PathBuf,
    /// The sweep folder, absolute (logs go to its `slurm/`).
    pub sweep_dir: PathBuf,
    /// Array task ids with work left.
    pub tasks: Vec<usize>,
    /// Number of points in the sweep.
    pub points: usize,
}

/// The sbatch script.
pub fn script(job: &ArrayJob, options: &SlurmOptions) -> Result<String, SweepError> {
    if job.tasks.is_empty() {
        return Err(SweepError::invalid(
            "--slurm",
            &job.name,
            "every point is already completed: nothing to submit (see --collect)",
        ));
    }
    if options.chunk_size == 0 {
        return Err(SweepError::invalid(
            "--chunk-size",
            0,
            "at least 1 point per task",
        ));
    }
    if options.max_parallel == Some(0) {
        return Err(SweepError::invalid(
            "--max-parallel",
            0,
            "at least 1 task at once",
        ));
    }
    for (flag, value) in [
        ("--partition", &options.partition),
        ("--time", &options.time),
        ("--account", &options.account),
        ("--mem", &options.mem),
    ] {
        if let Some(v) = value {
            if v.is_empty() || v.contains(|c: char| c.is_whitespace() || c == '\'' || c == '"') {
                return Err(SweepError::invalid(flag, v, "no spaces or quotes"));
            }
        }
    }
    let logs = job.sweep_dir.join("slurm");
    // the folder goes into `#SBATCH --output="…"` and a comment line: sbatch splits an unquoted
    // directive at spaces ("Invalid directive found in batch script: with" for a folder `dir
    // with space`), reads `%` as a file-name pattern, and a control character (a newline) would
    // end the comment and start a shell line
    let logs_text = logs.display().to_string();
    if logs_text.contains(|c: char| c == '"' || c == '%' || c.is_control()) {
        return Err(SweepError::invalid(
            "--out",
            job.sweep_dir.display(),
            "the sweep folder's path holds a `\"`, a `%` or a control character, which a Slurm \
             job script cannot carry (`%` is a file-name pattern to Slurm): choose another --out",
        ));
    }
    let mut s = String::new();
    s.push_str("#!/bin/bash\n");
    s.push_str(&format!(
        "# whipsim sweep `{}`: {} point(s), {} per array task; written by `whipsim sweep --slurm`.\n\
         # Each task runs its points into {} (a file system shared by all nodes);\n\
         # completed points are skipped, so resubmitting is safe.\n",
        job.name,
        job.points,
        options.chunk_size,
        job.sweep_dir.display()
    ));
    s.push_str(&format!("#SBATCH --job-name=whipsim-{}\n", job.name));
    let throttle = options
        .max_parallel
        .map(|k| format!("%{k}"))
        .unwrap_or_default();
    s.push_str(&format!(
        "#SBATCH --array={}{throttle}\n",
        array_spec(&job.tasks)
    ));
    s.push_str("#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n");
    s.push_str(&format!("#SBATCH --output=\"{logs_text}/%A_%a.out\"\n"));
    if let Some(p) = &options.partition {
        s.push_str(&format!("#SBATCH --partition={p}\n"));
    }
    if let Some(t) = &options.time {
        s.push_str(&format!("#SBATCH --time={t}\n"));
    }
    if let Some(a) = &options.account {
        s.push_str(&format!("#SBATCH --account={a}\n"));
    }
    if let Some(m) = &options.mem {
        s.push_str(&format!("#SBATCH --mem={m}\n"));
    }
    for e in &options.extra {
        if e.contains('\n') {
            return Err(SweepError::invalid("--sbatch", e, "one option per line"));
        }
        s.push_str(&format!("#SBATCH {e}\n"));
    }
    s.push_str("set -euo pipefail\n");
    let selector = if options.chunk_size == 1 {
        "--point \"$SLURM_ARRAY_TASK_ID\"".to_string()
    } else {
        format!(
            "--chunk \"$SLURM_ARRAY_TASK_ID\" --chunk-size {}",
            options.chunk_size
        )
    };
    s.push_str(&format!(
        "exec {} sweep {} --out {} {selector}\n",
        shell_quote(&job.executable.display().to_string()),
        shell_quote(&job.sweep_file.display().to_string()),
        shell_quote(&job.out.display().to_string()),
    ));
    Ok(s)
}

/// Writes the script to `<sweep>/slurm/sweep.sbatch` (and creates the log folder).
pub fn write_script(sweep_dir: &Path, text: &str) -> Result<PathBuf, SweepError> {
    let dir = sweep_dir.join("slurm");
    std::fs::create_dir_all(&dir).map_err(|e| SweepError::io(&dir, e))?;
    let path = dir.join("sweep.sbatch");
    std::fs::write(&path, text).map_err(|e| SweepError::io(&path, e))?;
    Ok(path)
}

/// Submits a script with `sbatch --parsable`; returns the job id.
pub fn submit(script: &Path) -> Result<String, SweepError> {
    let out = std::process::Command::new("sbatch")
        .arg("--parsable")
        .arg(script)
        .output()
        .map_err(|e| {
            SweepError::io(
                Path::new("sbatch"),
                format!("{e} (is Slurm installed and on PATH? `--dry-run` only writes the script)"),
            )
        })?;
    if !out.status.success() {
        return Err(SweepError::io(
            Path::new("sbatch"),
            format!(
                "{}: {}",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        ));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    Ok(text.trim().split(';').next().unwrap_or("").to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_spec_compresses_runs() {
        assert_eq!(array_spec(&[0, 1, 2, 3, 7, 9, 10]), "0-3,7,9-10");
        assert_eq!(array_spec(&[5]), "5");
        assert_eq!(shell_quote("a'b"), "'a'\\''b'");
    }

    #[test]
    fn script_throttles_and_runs_points() {
        let job = ArrayJob {
            name: "s".into(),
            executable: "/opt/whip sim".into(),
            sweep_file: "/w/s.toml".into(),
            out: "/w/out".into(),
            sweep_dir: "/w/out/s".into(),
            tasks: vec![0, 1, 2, 5],
            points: 6,
        };
        let opts = SlurmOptions {
            max_parallel: Some(2),
            chunk_size: 1,
            partition: Some("debug".into()),
            time: Some("00:10:00".into()),
            ..Default::default()
        };
        let s = script(&job, &opts).unwrap();
        assert!(s.contains("#SBATCH --array=0-2,5%2\n"), "{s}");
        assert!(s.contains("#SBATCH --partition=debug\n#SBATCH --time=00:10:00\n"));
        assert!(s.contains(
            "exec '/opt/whip sim' sweep '/w/s.toml' --out '/w/out' --point \"$SLURM_ARRAY_TASK_ID\"\n"
        ));
        let chunked = script(
            &job,
            &SlurmOptions {
                chunk_size: 3,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(chunked.contains("--chunk \"$SLURM_ARRAY_TASK_ID\" --chunk-size 3"));
        assert!(chunked.contains("#SBATCH --array=0-2,5\n"), "{chunked}");
        let bad = SlurmOptions {
            partition: Some("a b".into()),
            chunk_size: 1,
            ..Default::default()
        };
        assert!(script(&job, &bad).is_err());
        // the log folder quoted in its directive (a space split it); a `%`, a `"` or a newline
        // in the folder refused, naming --out
        let spaced = ArrayJob {
            sweep_dir: "/w/my out/s".into(),
            ..job.clone()
        };
        let s = script(&spaced, &opts).unwrap();
        assert!(
            s.contains("#SBATCH --output=\"/w/my out/s/slurm/%A_%a.out\"\n"),
            "{s}"
        );
        for bad in ["/w/100%/s", "/w/a\"b/s", "/w/a\nrm -rf x/s"] {
            let e = script(
                &ArrayJob {
                    sweep_dir: bad.into(),
                    ..job.clone()
                },
                &opts,
            )
            .unwrap_err()
            .to_string();
            assert!(
                e.contains("`--out`") && e.contains("cannot carry"),
                "{bad}: {e}"
            );
        }
    }
}
