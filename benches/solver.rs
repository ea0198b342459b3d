//! Solver benchmarks: `cargo bench --bench solver [-- CASE ...] [-- reps=N]`.
//!
//! A small in-process harness (no criterion): every variant of a case runs side by side,
//! interleaved (the order rotates each repetition), several repetitions; the report gives the
//! median time per step, the spread, and the ratios to the fastest variant. The machine is shared
//! and noisy, so medians of interleaved repetitions are what to quote.
//!
//! Cases (default: `dry opensees`):
//! - `dry`: the embedded default submarine in vacuum with modal damping (ζ = 2 %), a half-sine
//!   impulse on the midship node in w; banded tangent with analytic Jacobians (modified and full
//!   Newton) against a dense tangent with finite-difference Jacobians (the thesis' method), plus
//!   dense + analytic to separate the two effects. Checks that every variant gives the same
//!   displacement history.
//! - `dry-stiffness`: the same with stiffness-proportional damping (ζ = 2 % at the 2-node mode)
//!   instead of modal damping (no low-rank terms).
//! - `opensees`: the free–free uniform beam of `studies/uniform_beam.toml` (19 Euler–Bernoulli
//!   elements, consistent mass, undamped), Δt = 1e-4 s, 20 000 steps, a half-sine impulse on
//!   node 9 in w. Prints µs/step and writes `<target>/whipsim-bench/uniform_beam_whipsim.csv`
//!   (displacement history) and `uniform_beam_modes.csv` (dry frequencies) for
//!   `benches/opensees_uniform_beam.py` to compare with OpenSees.

use std::path::PathBuf;
use std::time::Instant;
use whipsim::config::{ImpulseLoad, RunConfig};
use whipsim::damping::{DampingConfig, ModeRef};
use whipsim::dof::{hull_dof, NodeDof};
use whipsim::hull::HullConfig;
use whipsim::scenario::Scenario;
use whipsim::solver::{
    Analysis, JacobianSource, LinearSolverKind, NewtonMethod, NewtonSettings, Observer,
    ObserverError, StepEvent,
};

/// One way of solving the same run.
#[derive(Clone, Copy)]
struct Variant {
    label: &'static str,
    method: NewtonMethod,
    jacobian: JacobianSource,
    linear_solver: LinearSolverKind,
}

impl Variant {
    fn newton(&self) -> NewtonSettings {
        NewtonSettings {
            method: self.method,
            jacobian: self.jacobian,
            linear_solver: self.linear_solver,
            ..NewtonSettings::default()
        }
    }
}

const BANDED_MODIFIED: Variant = Variant {
    label: "banded+analytic, modified Newton",
    method: NewtonMethod::Modified,
    jacobian: JacobianSource::Analytic,
    linear_solver: LinearSolverKind::Banded,
};
const BANDED_FULL: Variant = Variant {
    label: "banded+analytic, full Newton",
    method: NewtonMethod::Full,
    jacobian: JacobianSource::Analytic,
    linear_solver: LinearSolverKind::Banded,
};
const DENSE_ANALYTIC_FULL: Variant = Variant {
    label: "dense+analytic, full Newton",
    method: NewtonMethod::Full,
    jacobian: JacobianSource::Analytic,
    linear_solver: LinearSolverKind::Dense,
};
const DENSE_FD_MODIFIED: Variant = Variant {
    label: "dense+finite-diff, modified Newton (thesis)",
    method: NewtonMethod::Modified,
    jacobian: JacobianSource::FiniteDifference,
    linear_solver: LinearSolverKind::Dense,
};
const DENSE_FD_FULL: Variant = Variant {
    label: "dense+finite-diff, full Newton",
    method: NewtonMethod::Full,
    jacobian: JacobianSource::FiniteDifference,
    linear_solver: LinearSolverKind::Dense,
};

/// Copies the displacements of every accepted step into one flat, preallocated buffer.
struct History {
    dofs: usize,
    x: Vec<f64>,
    time: Vec<f64>,
}

impl History {
    fn new(dofs: usize, steps: usize) -> Self {
        Self {
            dofs,
            x: Vec::with_capacity(dofs * steps),
            time: Vec::with_capacity(steps),
        }
    }
    fn steps(&self) -> usize {
        self.time.len()
    }
    fn at(&self, step: usize, dof: usize) -> f64 {
        self.x[step * self.dofs + dof]
    }
}

impl Observer for History {
    fn on_step(&mut self, event: &StepEvent) -> Result<(), ObserverError> {
        self.x.extend_from_slice(&event.x[..self.dofs]);
        self.time.push(event.time);
        Ok(())
    }
}

/// What one timed run gives.
struct Sample {
    seconds_per_step: f64,
    history: History,
    iterations_per_step: f64,
    factorizations: u64,
    residual_evaluations: u64,
    linear_solver: String,
}

fn analysis_for(config: &RunConfig, newton: NewtonSettings) -> Analysis {
    let mut config = config.clone();
    config.solver.newton = newton;
    let scenario = match Scenario::build(config) {
        Ok(s) => s,
        Err(e) => fail(&format!("the benchmark case does not set up: {e}")),
    };
    match scenario.into_analysis() {
        Ok((analysis, ..)) => analysis,
        Err(e) => fail(&format!("the benchmark case does not start: {e}")),
    }
}

fn fail(message: &str) -> ! {
    eprintln!("bench solver: {message}");
    std::process::exit(1)
}

/// Runs `steps` steps of the analysis loop (energy ledger included, observer copying x).
fn run_analysis(config: &RunConfig, variant: Variant, steps: usize) -> Sample {
    let mut analysis = analysis_for(config, variant.newton());
    let dofs = analysis.system.dimension();
    let mut history = History::new(dofs, steps);
    let started = Instant::now();
    let report = analysis.run(steps, &mut history);
    let elapsed = started.elapsed().as_secs_f64();
    if report.status != "completed" {
        fail(&format!("{}: {}", variant.label, report.message));
    }
    let c = report.counters;
    Sample {
        seconds_per_step: elapsed / steps as f64,
        history,
        iterations_per_step: c.iterations as f64 / c.steps as f64,
        factorizations: c.factorizations,
        residual_evaluations: c.residual_evaluations,
        linear_solver: report.linear_solver,
    }
}

/// Runs `steps` bare integrator steps (no energy ledger, no observer): what OpenSees'
/// `analyze` does.
fn run_integrator(config: &RunConfig, variant: Variant, steps: usize) -> Sample {
    let mut analysis = analysis_for(config, variant.newton());
    let dofs = analysis.system.dimension();
    let Analysis {
        system, integrator, ..
    } = &mut analysis;
    let started = Instant::now();
    for step in 1..=steps {
        if let Err(e) = integrator.step(system, step, false) {
            fail(&format!("{}: {e}", variant.label));
        }
    }
    let elapsed = started.elapsed().as_secs_f64();
    let c = integrator.counters;
    let mut history = History::new(dofs, 1);
    history.x.extend_from_slice(&integrator.x[..dofs]);
    history.time.push(integrator.time);
    Sample {
        seconds_per_step: elapsed / steps as f64,
        history,
        iterations_per_step: c.iterations as f64 / c.steps as f64,
        factorizations: c.factorizations,
        residual_evaluations: c.residual_evaluations,
        linear_solver: integrator.linear_solver(),
    }
}

fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

/// Per variant: all timings, and the sample of the first repetition (for the checks).
struct Measured {
    variant: Variant,
    seconds_per_step: Vec<f64>,
    first: Option<Sample>,
}

/// Runs every variant `reps` times, interleaved, the order rotating each repetition.
fn measure(
    variants: &[Variant],
    reps: usize,
    mut run: impl FnMut(Variant) -> Sample,
) -> Vec<Measured> {
    let mut out: Vec<Measured> = variants
        .iter()
        .map(|&variant| Measured {
            variant,
            seconds_per_step: Vec::with_capacity(reps),
            first: None,
        })
        .collect();
    // one untimed warm-up of each variant (page faults, caches, CPU frequency)
    for &v in variants {
        let _ = run(v);
    }
    for rep in 0..reps {
        for k in 0..variants.len() {
            let index = (k + rep) % variants.len();
            let sample = run(variants[index]);
            let m = &mut out[index];
            m.seconds_per_step.push(sample.seconds_per_step);
            if m.first.is_none() {
                m.first = Some(sample);
            }
        }
    }
    out
}

/// Prints the timing table; ratios are to the first variant.
fn report_timings(title: &str, measured: &mut [Measured]) -> Vec<f64> {
    println!("\n{title}");
    println!(
        "  {:<46} {:>11} {:>11} {:>11} {:>10} {:>9} {:>7}",
        "variant", "median µs", "min µs", "max µs", "steps/s", "× first", "it/step"
    );
    let medians: Vec<f64> = measured
        .iter_mut()
        .map(|m| median(&mut m.seconds_per_step.clone()))
        .collect();
    let reference = medians[0];
    for (m, &med) in measured.iter().zip(&medians) {
        let min = m
            .seconds_per_step
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min);
        let max = m.seconds_per_step.iter().copied().fold(0.0, f64::max);
        let its = m.first.as_ref().map_or(0.0, |s| s.iterations_per_step);
        println!(
            "  {:<46} {:>11.2} {:>11.2} {:>11.2} {:>10.0} {:>9.2} {:>7.2}",
            m.variant.label,
            med * 1e6,
            min * 1e6,
            max * 1e6,
            1.0 / med,
            med / reference,
            its
        );
    }
    for m in measured.iter() {
        if let Some(s) = &m.first {
            println!(
                "  {:<46} factorizations {:>6}, residual evaluations {:>8}; {}",
                m.variant.label, s.factorizations, s.residual_evaluations, s.linear_solver
            );
        }
    }
    medians
}

/// Largest |Δx| between two histories over every step and DOF, and the largest |x|.
fn max_difference(a: &History, b: &History) -> (f64, f64) {
    let mut diff = 0.0f64;
    let mut peak = 0.0f64;
    for (p, q) in a.x.iter().zip(&b.x) {
        diff = diff.max((p - q).abs());
        peak = peak.max(p.abs());
    }
    (diff, peak)
}

fn report_agreement(measured: &[Measured]) {
    let Some(reference) = measured[0].first.as_ref() else {
        return;
    };
    println!(
        "  displacement agreement with `{}` over {} steps × {} DOF:",
        measured[0].variant.label,
        reference.history.steps(),
        reference.history.dofs
    );
    for m in &measured[1..] {
        if let Some(s) = &m.first {
            let (diff, peak) = max_difference(&reference.history, &s.history);
            println!(
                "    {:<44} max |Δx| = {:.3e} m or rad (peak |x| {:.3e}, relative {:.1e})",
                m.variant.label,
                diff,
                peak,
                diff / peak
            );
        }
    }
}

fn reps_from_args(args: &[String], default: usize) -> usize {
    args.iter()
        .find_map(|a| a.strip_prefix("reps=").and_then(|n| n.parse().ok()))
        .filter(|&n: &usize| n > 0)
        .unwrap_or(default)
}

/// The dry default hull with `damping` and a half-sine impulse on the midship node in w.
fn dry_case(damping: DampingConfig) -> RunConfig {
    // from text, so that config fields added later keep their defaults
    let text = "name = \"bench_dry\"\n[hull]\npreset = \"default_submarine\"\n";
    let mut config = match RunConfig::from_toml(text, "bench dry case") {
        Ok(c) => c,
        Err(e) => fail(&e.to_string()),
    };
    config.damping = vec![damping];
    let hull = match config.hull.build() {
        Ok(h) => h,
        Err(e) => fail(&format!("default hull: {e}")),
    };
    config.solver.dt_s = 5e-4;
    config.impulse.push(ImpulseLoad {
        node: hull.midship_node(),
        dof: NodeDof::W,
        peak_force_n: 1.0e6,
        duration_s: 0.02,
        start_s: 0.0,
    });
    config
}

fn bench_dry(title: &str, config: &RunConfig, steps: usize, reps: usize) {
    let variants = [
        BANDED_MODIFIED,
        BANDED_FULL,
        DENSE_ANALYTIC_FULL,
        DENSE_FD_MODIFIED,
        DENSE_FD_FULL,
    ];
    let mut measured = measure(&variants, reps, |v| run_analysis(config, v, steps));
    let title = format!(
        "{title}: {steps} steps of Δt = {} s, {reps} interleaved repetitions (Analysis::run, energy ledger on)",
        config.solver.dt_s
    );
    let medians = report_timings(&title, &mut measured);
    report_agreement(&measured);
    println!("  ratios (dense+finite-diff over banded+analytic, medians):");
    println!(
        "    modified Newton: {:.1}×   full Newton: {:.1}×   thesis (dense+FD modified) over banded full: {:.1}×   dense+FD full over banded modified: {:.1}×",
        medians[3] / medians[0],
        medians[4] / medians[1],
        medians[3] / medians[1],
        medians[4] / medians[0]
    );
}

/// `<target>` of the running bench binary (`<target>/release/deps/solver-…`).
fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap_or_default();
    exe.ancestors()
        .nth(3)
        .map(PathBuf::from)
        .filter(|p| p.join("release").is_dir())
        .unwrap_or_else(|| PathBuf::from("target"))
}

/// Node whose history is exported (w at every one of them, θy at the loaded node).
const EXPORT_NODES: [usize; 5] = [0, 5, 9, 14, 19];
/// The loaded node of the OpenSees comparison.
const LOADED_NODE: usize = 9;

fn uniform_beam_case() -> RunConfig {
    let text = include_str!("../studies/uniform_beam.toml");
    let mut config = match RunConfig::from_toml(text, "studies/uniform_beam.toml") {
        Ok(c) => c,
        Err(e) => fail(&e.to_string()),
    };
    config.impulse.push(ImpulseLoad {
        node: LOADED_NODE,
        dof: NodeDof::W,
        peak_force_n: 1.0e6,
        duration_s: 0.01,
        start_s: 0.0,
    });
    config
}

fn bench_opensees(reps: usize) {
    let config = uniform_beam_case();
    let steps = 20_000;
    let variants = [BANDED_MODIFIED, BANDED_FULL];
    let mut bare = measure(&variants, reps, |v| run_integrator(&config, v, steps));
    report_timings(
        &format!(
            "opensees case (uniform beam, whipsim side): {steps} steps of Δt = {} s, {reps} repetitions, bare Newmark::step loop (as OpenSees `analyze`)",
            config.solver.dt_s
        ),
        &mut bare,
    );
    let mut full = measure(&variants, reps, |v| run_analysis(&config, v, steps));
    report_timings(
        "  the same through Analysis::run (energy ledger on, observer copying x)",
        &mut full,
    );
    report_agreement(&full);
    // export the full-Newton history (what OpenSees' Newton does) and the dry frequencies
    let Some(sample) = full[1].first.as_ref() else {
        return;
    };
    let dir = target_dir().join("whipsim-bench");
    if let Err(e) = std::fs::create_dir_all(&dir) {
        fail(&format!("cannot create {}: {e}", dir.display()));
    }
    let mut csv = String::from("time_s");
    for node in EXPORT_NODES {
        csv.push_str(&format!(",node{node:02}_w_m"));
    }
    csv.push_str(&format!(",node{LOADED_NODE:02}_theta_y_rad\n"));
    let h = &sample.history;
    for step in 0..h.steps() {
        csv.push_str(&format!("{:.10e}", h.time[step]));
        for node in EXPORT_NODES {
            csv.push_str(&format!(",{:.17e}", h.at(step, hull_dof(node, NodeDof::W))));
        }
        csv.push_str(&format!(
            ",{:.17e}\n",
            h.at(step, hull_dof(LOADED_NODE, NodeDof::ThetaY))
        ));
    }
    let history_path = dir.join("uniform_beam_whipsim.csv");
    if let Err(e) = std::fs::write(&history_path, csv) {
        fail(&format!("cannot write {}: {e}", history_path.display()));
    }
    let scenario = match Scenario::build(config.clone()) {
        Ok(s) => s,
        Err(e) => fail(&e.to_string()),
    };
    let mut modes = String::from("index,frequency_hz,kind,order_in_kind\n");
    for (i, m) in scenario.dry_modes.modes.iter().enumerate() {
        modes.push_str(&format!(
            "{i},{:.12e},{},{}\n",
            m.frequency_hz,
            m.kind.label(),
            m.order_in_kind.map_or(String::new(), |o| o.to_string())
        ));
    }
    let modes_path = dir.join("uniform_beam_modes.csv");
    if let Err(e) = std::fs::write(&modes_path, modes) {
        fail(&format!("cannot write {}: {e}", modes_path.display()));
    }
    let bending: Vec<String> = scenario
        .dry_modes
        .flexible()
        .filter(|m| m.kind == whipsim::modal::ModeKind::Vertical)
        .take(3)
        .map(|m| format!("{:.4}", m.frequency_hz))
        .collect();
    println!(
        "  dry vertical bending frequencies (Hz): {} (analytic Euler–Bernoulli: 3.64, 10.04, 19.68)",
        bending.join(", ")
    );
    println!(
        "  wrote {} and {}; run `python3 benches/opensees_uniform_beam.py` to compare with OpenSees",
        history_path.display(),
        modes_path.display()
    );
}

/// Median over `reps` of the mean time of `inner` calls of `f`, s.
fn time_kernel(reps: usize, inner: usize, mut f: impl FnMut()) -> f64 {
    for _ in 0..inner {
        f();
    }
    let mut samples: Vec<f64> = (0..reps)
        .map(|_| {
            let started = Instant::now();
            for _ in 0..inner {
                f();
            }
            started.elapsed().as_secs_f64() / inner as f64
        })
        .collect();
    median(&mut samples)
}

/// The pieces of one Newton iteration on the dry default hull, timed one by one.
fn bench_kernels(reps: usize) {
    use std::hint::black_box;
    use whipsim::linalg::{BandedTangent, DenseTangent, LinearSystem};
    let reps = reps.max(5);
    println!("\nkernels on the dry default hull (120 DOF), median of {reps} × many calls:");
    for (label, damping) in [
        (
            "stiffness-proportional damping",
            DampingConfig::StiffnessProportional {
                beta_s: None,
                zeta: Some(0.02),
                mode: ModeRef::VERTICAL_2NODE.into(),
            },
        ),
        (
            "modal damping (low-rank terms)",
            DampingConfig::Modal {
                zeta: 0.02,
                max_frequency_hz: 100.0,
            },
        ),
    ] {
        let mut analysis = analysis_for(&dry_case(damping), NewtonSettings::default());
        let factors = analysis.integrator.factors();
        let n = analysis.system.dimension();
        let x: Vec<f64> = (0..n).map(|i| 1e-3 * ((i as f64) * 0.37).sin()).collect();
        let v: Vec<f64> = (0..n).map(|i| 1e-2 * ((i as f64) * 0.11).cos()).collect();
        let a: Vec<f64> = (0..n).map(|i| 1e-1 * ((i as f64) * 0.23).sin()).collect();
        let state = whipsim::force::Kinematics {
            time: 1e-3,
            x: &x,
            v: &v,
            a: &a,
        };
        let system = &mut analysis.system;
        let mut residual = vec![0.0; n];
        let hull = match HullConfig::default_submarine().build() {
            Ok(h) => h,
            Err(e) => fail(&e.to_string()),
        };
        let mut product = vec![0.0; n];
        let t_product = time_kernel(reps, 20_000, || {
            hull.stiffness().multiply_into(black_box(&x), &mut product);
            black_box(&product);
        });
        let t_evaluate = time_kernel(reps, 5_000, || {
            let _ = black_box(system.evaluate(&state, &mut residual));
        });
        let mut banded = BandedTangent::new(system.pattern());
        let t_assemble = time_kernel(reps, 2_000, || {
            banded.clear();
            let _ = system.add_tangent(&state, factors, &mut banded);
        });
        let t_assemble_factor = time_kernel(reps, 1_000, || {
            banded.clear();
            let _ = system.add_tangent(&state, factors, &mut banded);
            let _ = black_box(banded.factor());
        });
        let mut rhs = residual.clone();
        let t_solve = time_kernel(reps, 5_000, || {
            rhs.copy_from_slice(&residual);
            banded.solve_in_place(&mut rhs);
            black_box(&rhs);
        });
        let mut dense = DenseTangent::new(n);
        let t_dense_assemble_factor = time_kernel(reps, 200, || {
            dense.clear();
            let _ = system.add_tangent(&state, factors, &mut dense);
            let _ = black_box(dense.factor());
        });
        let t_dense_solve = time_kernel(reps, 2_000, || {
            rhs.copy_from_slice(&residual);
            dense.solve_in_place(&mut rhs);
            black_box(&rhs);
        });
        println!("  {label}: {}", banded.describe());
        println!(
            "    K·x (band product)           {:8.2} µs\n    System::evaluate             {:8.2} µs\n    banded: clear + assemble      {:8.2} µs\n    banded: factor               {:8.2} µs\n    banded: solve                {:8.2} µs\n    dense: assemble + factor     {:8.2} µs\n    dense: solve                 {:8.2} µs",
            t_product * 1e6,
            t_evaluate * 1e6,
            t_assemble * 1e6,
            (t_assemble_factor - t_assemble) * 1e6,
            t_solve * 1e6,
            t_dense_assemble_factor * 1e6,
            t_dense_solve * 1e6,
        );
    }
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let cases: Vec<&str> = args
        .iter()
        .map(String::as_str)
        .filter(|a| !a.contains('='))
        .collect();
    let cases = if cases.is_empty() {
        vec!["dry", "opensees"]
    } else {
        cases
    };
    let reps = reps_from_args(&args, 5);
    for case in cases {
        match case {
            "dry" => bench_dry(
                "dry default hull, modal damping ζ = 2 % (≤ 100 Hz), half-sine impulse 1 MN × 20 ms on the midship node in w",
                &dry_case(DampingConfig::Modal {
                    zeta: 0.02,
                    max_frequency_hz: 100.0,
                }),
                2000,
                reps,
            ),
            "dry-stiffness" => bench_dry(
                "dry default hull, stiffness-proportional damping ζ = 2 % at the 2-node mode, same impulse",
                &dry_case(DampingConfig::StiffnessProportional {
                    beta_s: None,
                    zeta: Some(0.02),
                    mode: ModeRef::VERTICAL_2NODE.into(),
                }),
                2000,
                reps,
            ),
            "opensees" => bench_opensees(reps),
            "kernels" => bench_kernels(reps),
            "opensees-time" => {
                // one bare run of each variant of the OpenSees case, machine-readable, for the
                // Python script to interleave with its OpenSees runs
                let config = uniform_beam_case();
                for variant in [BANDED_MODIFIED, BANDED_FULL] {
                    let s = run_integrator(&config, variant, 20_000);
                    println!(
                        "whipsim-timing,{},{:.4}",
                        variant.label.replace(',', ""),
                        s.seconds_per_step * 1e6
                    );
                }
            }
            "profile-modified" | "profile-full" | "profile-modified-modal" | "profile-full-modal" => {
                // one long bare run of one variant, for `perf record` / callgrind: the uniform
                // beam, or the dry default hull with modal damping (`-modal`)
                let variant = if case.starts_with("profile-full") {
                    BANDED_FULL
                } else {
                    BANDED_MODIFIED
                };
                let config = if case.ends_with("-modal") {
                    dry_case(DampingConfig::Modal {
                        zeta: 0.02,
                        max_frequency_hz: 100.0,
                    })
                } else {
                    uniform_beam_case()
                };
                let steps = args
                    .iter()
                    .find_map(|a| a.strip_prefix("steps=").and_then(|n| n.parse().ok()))
                    .unwrap_or(20_000);
                let s = run_integrator(&config, variant, steps);
                println!("{}: {:.2} µs/step", variant.label, s.seconds_per_step * 1e6);
            }
            other => fail(&format!(
                "unknown case `{other}`: use dry, dry-stiffness, opensees, opensees-time, kernels, profile-modified, profile-full, profile-modified-modal, profile-full-modal (and reps=N, steps=N)"
            )),
        }
    }
}
