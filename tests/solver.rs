//! Acceptance tests of the Newmark–Newton solver: Chopra's tabulated SDOF examples (linear and
//! elasto-plastic, full and modified Newton), the exact tangents of the point models, Newton's
//! quadratic convergence, frozen solver counters, linear-solver and Jacobian equivalence, and a
//! step that fails.

// index loops read like the tables they compare
#![allow(clippy::needless_range_loop)]

mod common;

use common::{tangent_error, Trace};
use std::sync::Arc;
use whipsim::damping::{CoulombFriction, FrictionJoint, JointMotion, ModalDamping};
use whipsim::dof::SparsityPattern;
use whipsim::force::point::{
    ElastoPlasticSpring, GroundDashpot, GroundSpring, PointMass, PrescribedLoad,
};
use whipsim::force::{
    ComponentSpec, EnergyRole, ForceModel, Kinematics, ModelError, TangentFactors,
};
use whipsim::hull::{Hull, HullConfig, HullStructure};
use whipsim::linalg::TangentSink;
use whipsim::modal::{ModalAnalysis, ModeKind};
use whipsim::scenario::{dry_modes, peak_translation};
use whipsim::solver::{
    Analysis, JacobianSource, LinearSolverKind, NewmarkParameters, NewtonMethod, NewtonSettings,
    Observer, ObserverError, RunEnd, StepEvent,
};
use whipsim::system::SystemBuilder;

// ------------------------------------------------------------------ Chopra, examples 5.3 – 5.6

/// Chopra's SDOF (kip, in, s): m = 0.2533 kip·s²/in, k = 10 kips/in, c = 0.1592 kip·s/in
/// (ζ = 5 %), p(t) = 10 sin(πt/0.6) kips for t ≤ 0.6 s, at rest at t = 0, Δt = 0.1 s.
const MASS: f64 = 0.2533;
const STIFFNESS: f64 = 10.0;
const DAMPING: f64 = 0.1592;
const YIELD_FORCE: f64 = 7.5;

fn chopra_run(
    yield_force: Option<f64>,
    beta: f64,
    method: NewtonMethod,
    steps: usize,
) -> (Trace, whipsim::solver::RunReport) {
    let spring: Box<dyn whipsim::force::ForceModel> = match yield_force {
        None => Box::new(GroundSpring::new("spring", 0, STIFFNESS)),
        Some(fy) => Box::new(ElastoPlasticSpring::new("spring", 0, STIFFNESS, fy)),
    };
    let system = SystemBuilder::new(vec!["u".into()])
        .add(Box::new(PointMass::new("mass", 0, MASS)))
        .add(Box::new(GroundDashpot::new("dashpot", 0, DAMPING)))
        .add(spring)
        .add(Box::new(PrescribedLoad::half_sine("load", 0, 10.0, 0.6)))
        .build()
        .expect("the SDOF system builds");
    let newton = NewtonSettings {
        method,
        ..Default::default()
    };
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters { gamma: 0.5, beta },
        newton,
        0.1,
        vec![0.0],
        vec![0.0],
    )
    .expect("the initial state solves");
    let mut trace = Trace::default();
    let report = analysis.run(steps, &mut trace);
    (trace, report)
}

/// Chopra, *Dynamics of Structures*, 4th ed. (2012), Tables E5.3 (average acceleration) and
/// E5.4 (linear acceleration, β = 1/6): u (in), u̇ (in/s), ü (in/s²) at t = 0.1 … 1.0 s.
/// The values are the hand-calculation tables as OpenSees transcribes them in its verification
/// script `EXAMPLES/verification/NewmarkIntegrator.tcl` (OpenSees/OpenSees), which checks only
/// u. Its velocity rows carry transcription typos, corrected here: E5.3 u̇(0.4) 4.4260 → 4.7260
/// (as xara's port of the same script, peer-open-source/xara, has it) and u̇(0.7) −6.8192 →
/// −6.8182; E5.4 u̇(0.5) 2.1802 → 2.1082. Each correction is what the table's own
/// accelerations give through u̇₁ = u̇₀ + Δt(ü₀ + ü₁)/2; `chopra_tables_obey_newmark` checks
/// every entry that way, independently of the solver.
const TABLE_E5_3: [[f64; 10]; 3] = [
    [
        0.0437, 0.2326, 0.6121, 1.0825, 1.4309, 1.4231, 0.9622, 0.1908, -0.6044, -1.1442,
    ],
    [
        0.8733, 2.9057, 4.6833, 4.7260, 2.2421, -2.3996, -6.8182, -8.6092, -7.2932, -3.5026,
    ],
    [
        17.4666, 23.1801, 12.3719, -11.5175, -38.1611, -54.6722, -33.6997, -2.1211, 28.4423,
        47.3701,
    ],
];
const TABLE_E5_4: [[f64; 10]; 3] = [
    [
        0.0300, 0.2193, 0.6166, 1.1130, 1.4782, 1.4625, 0.9514, 0.1273, -0.6954, -1.2208,
    ],
    [
        0.8995, 2.9819, 4.7716, 4.7419, 2.1082, -2.6911, -7.1468, -8.7758, -7.1539, -3.0508,
    ],
    [
        17.9904, 23.6566, 12.1372, -12.7305, -39.9425, -56.0447, -33.0689, 0.4892, 31.9491, 50.1114,
    ],
];

/// Chopra, 4th ed., Examples 5.5 (Newton–Raphson) and 5.6 (modified Newton–Raphson): the same
/// SDOF with an elastic–perfectly-plastic spring, f_y = 7.5 kips (u_y = 0.75 in), average
/// acceleration. Same source as above (OpenSees transcribes t = 0.1 … 1.0 s but checks only
/// the first nine steps). Row 0: Newton, row 1: modified Newton. Corrected typos (by the same
/// Newmark relations): u̇(0.8) −2.960 → −2.9690 and u(1.0) 1.415 / 1.414 → 1.1415 / 1.1414.
/// The modified-Newton row was iterated to a looser tolerance (OpenSees' NormDispIncr 1e-4 in
/// on its increments; ü moves by 1/(βΔt²) = 400 s⁻² times the displacement error), so its
/// last digits differ from the converged Newton row: it is compared to 1e-4 in, 2e-4 in/s and
/// 1e-3 in/s².
const TABLE_E5_5_U: [[f64; 10]; 2] = [
    [
        0.0437, 0.2326, 0.6121, 1.1143, 1.6214, 1.9891, 2.0951, 1.9240, 1.5602, 1.1415,
    ],
    [
        0.0437, 0.2326, 0.6121, 1.1143, 1.6214, 1.9891, 2.0951, 1.9240, 1.5602, 1.1414,
    ],
];
const TABLE_E5_5_V: [[f64; 10]; 2] = [
    [
        0.8733, 2.9057, 4.6833, 5.3624, 4.7792, 2.5742, -0.4534, -2.9690, -4.3075, -4.0668,
    ],
    [
        0.8733, 2.9057, 4.6833, 5.3623, 4.7791, 2.5741, -0.4534, -2.9690, -4.3076, -4.0668,
    ],
];
const TABLE_E5_5_A: [[f64; 10]; 2] = [
    [
        17.4666, 23.1801, 12.3719, 1.2103, -12.8735, -31.2270, -29.3242, -20.9876, -5.7830, 10.5962,
    ],
    [
        17.4666, 23.1801, 12.3719, 1.2095, -12.8734, -31.2270, -29.3242, -20.9879, -5.7824, 10.5969,
    ],
];

fn compare(label: &str, trace: &Trace, table: [&[f64; 10]; 3], tolerances: [f64; 3]) -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    for step in 0..10 {
        let got = [trace.x[step][0], trace.v[step][0], trace.a[step][0]];
        println!(
            "{label} t = {:.1}: u {:+.5} ({:+.4})  v {:+.5} ({:+.4})  a {:+.5} ({:+.4})",
            trace.t[step], got[0], table[0][step], got[1], table[1][step], got[2], table[2][step]
        );
        for q in 0..3 {
            worst[q] = worst[q].max((got[q] - table[q][step]).abs());
        }
    }
    for q in 0..3 {
        assert!(
            worst[q] <= tolerances[q],
            "{label}: quantity {q} differs from the table by {:.2e} > {:.1e}",
            worst[q],
            tolerances[q]
        );
    }
    worst
}

/// The transcribed tables are self-consistent: each row obeys the Newmark relations
/// u₁ = u₀ + Δt u̇₀ + Δt²[(½ − β)ü₀ + βü₁] and u̇₁ = u̇₀ + Δt(ü₀ + ü₁)/2 from rest to the
/// printed rounding (this is what located the typos).
#[test]
fn chopra_tables_obey_newmark() {
    let dt = 0.1;
    let rows: [(&str, [&[f64; 10]; 3], f64); 4] = [
        (
            "E5.3",
            [&TABLE_E5_3[0], &TABLE_E5_3[1], &TABLE_E5_3[2]],
            0.25,
        ),
        (
            "E5.4",
            [&TABLE_E5_4[0], &TABLE_E5_4[1], &TABLE_E5_4[2]],
            1.0 / 6.0,
        ),
        (
            "E5.5",
            [&TABLE_E5_5_U[0], &TABLE_E5_5_V[0], &TABLE_E5_5_A[0]],
            0.25,
        ),
        (
            "E5.6",
            [&TABLE_E5_5_U[1], &TABLE_E5_5_V[1], &TABLE_E5_5_A[1]],
            0.25,
        ),
    ];
    for (label, [u, v, a], beta) in rows {
        let (mut u0, mut v0, mut a0) = (0.0, 0.0, 0.0);
        for i in 0..10 {
            let u1 = u0 + dt * v0 + dt * dt * ((0.5 - beta) * a0 + beta * a[i]);
            let v1 = v0 + 0.5 * dt * (a0 + a[i]);
            assert!((u1 - u[i]).abs() < 2e-4, "{label} u[{i}]: {} vs {u1}", u[i]);
            assert!((v1 - v[i]).abs() < 2e-4, "{label} v[{i}]: {} vs {v1}", v[i]);
            (u0, v0, a0) = (u[i], v[i], a[i]);
        }
    }
}

#[test]
fn chopra_linear_sdof_average_and_linear_acceleration() {
    for (label, beta, table) in [
        ("E5.3 average acceleration", 0.25, &TABLE_E5_3),
        ("E5.4 linear acceleration", 1.0 / 6.0, &TABLE_E5_4),
    ] {
        let (trace, report) = chopra_run(None, beta, NewtonMethod::Full, 10);
        assert_eq!(report.status, "completed", "{}", report.message);
        // the ledger (algorithmic kinetic energy for β ≠ ¼) balances for γ = ½
        println!(
            "{label}: ledger balance error {:.2e} of input {:.4} kip·in",
            report.energy.balance_error_relative, report.energy.work_input_j
        );
        assert!(report.energy.balance_error_relative < 1e-12);
        let worst = compare(
            label,
            &trace,
            [&table[0], &table[1], &table[2]],
            [1e-4, 1e-4, 1e-4],
        );
        println!(
            "{label}: worst |Δu| {:.1e}, |Δv| {:.1e}, |Δa| {:.1e}",
            worst[0], worst[1], worst[2]
        );
    }
}

#[test]
fn chopra_elastoplastic_sdof_newton_and_modified_newton() {
    for (row, method) in [NewtonMethod::Full, NewtonMethod::Modified]
        .iter()
        .enumerate()
    {
        let (trace, report) = chopra_run(Some(YIELD_FORCE), 0.25, *method, 10);
        assert_eq!(report.status, "completed", "{}", report.message);
        let label = format!("E5.5/5.6 {method:?}");
        let tolerances = [[1e-4, 1e-4, 1e-4], [1e-4, 2e-4, 1e-3]][row];
        let worst = compare(
            &label,
            &trace,
            [&TABLE_E5_5_U[row], &TABLE_E5_5_V[row], &TABLE_E5_5_A[row]],
            tolerances,
        );
        println!(
            "{label}: worst |Δu| {:.1e}, |Δv| {:.1e}, |Δa| {:.1e}; counters {:?}",
            worst[0], worst[1], worst[2], report.counters
        );
    }
}

/// For general γ, β the displacements of an undamped linear SDOF obey Newmark's three-term
/// recurrence (1 + βΩ²) x₍ₙ₊₁₎ − (2 − (½ − 2β + γ)Ω²) xₙ + (1 + (½ + β − γ)Ω²) x₍ₙ₋₁₎ = 0,
/// Ω = ωΔt, whose spectral radius is √d, d = (1 + (½ + β − γ)Ω²)/(1 + βΩ²): 1 for γ = ½
/// (no numerical damping), < 1 for γ > ½ (physics.md §1). The solver's sequence must satisfy
/// the recurrence to round-off, and the ledger's balance error then measures the numerical
/// dissipation.
#[test]
fn newmark_recurrence_and_numerical_damping_for_general_parameters() {
    let (omega, omega_dt) = (2.0 * std::f64::consts::PI, 0.3);
    let dt = omega_dt / omega;
    for (gamma, beta) in [(0.5, 0.25), (0.5, 1.0 / 6.0), (0.6, 0.3025), (0.7, 0.36)] {
        let system = SystemBuilder::new(vec!["x".into()])
            .add(Box::new(PointMass::new("mass", 0, 1.0)))
            .add(Box::new(GroundSpring::new("spring", 0, omega * omega)))
            .build()
            .expect("the SDOF system builds");
        let mut analysis = Analysis::new(
            system,
            NewmarkParameters { gamma, beta },
            NewtonSettings::default(),
            dt,
            vec![1.0],
            vec![0.0],
        )
        .expect("the initial state solves");
        let mut trace = Trace::default();
        let steps = 200;
        let report = analysis.run(steps, &mut trace);
        assert_eq!(report.status, "completed", "{}", report.message);
        let o2 = omega_dt * omega_dt;
        let lead = 1.0 + beta * o2;
        let t = (2.0 - (0.5 - 2.0 * beta + gamma) * o2) / lead;
        let d = (1.0 + (0.5 + beta - gamma) * o2) / lead;
        let mut x = vec![1.0];
        x.extend(trace.x.iter().map(|s| s[0]));
        let worst = x
            .windows(3)
            .map(|w| (w[2] - t * w[1] + d * w[0]).abs())
            .fold(0.0f64, f64::max);
        // the invariant I = xₙ² − t xₙx₍ₙ₋₁₎ + d x₍ₙ₋₁₎² shrinks by d per step
        let invariant = |n: usize| x[n] * x[n] - t * x[n] * x[n - 1] + d * x[n - 1] * x[n - 1];
        let measured_d = (invariant(steps) / invariant(1)).powf(1.0 / (steps - 1) as f64);
        let energy = &report.energy;
        let lost = energy.initial_mechanical_j - energy.kinetic_j - energy.potential_j;
        println!(
            "γ = {gamma}, β = {beta:.4}: recurrence residual {worst:.1e}, spectral radius √d = {:.6} (measured {:.6}), energy lost {lost:.4e} J, ledger balance {:.4e} J",
            d.sqrt(),
            measured_d.sqrt(),
            energy.balance_error_j
        );
        assert!(worst < 1e-12, "{worst:e}");
        assert!((measured_d - d).abs() < 1e-12, "{measured_d} vs {d}");
        if gamma == 0.5 {
            assert!((d - 1.0).abs() < 1e-15);
            assert!(
                energy.balance_error_relative < 1e-12,
                "{:e}",
                energy.balance_error_relative
            );
        } else {
            assert!(d < 1.0);
            assert!(lost > 0.0);
            assert!(
                (energy.balance_error_j + lost).abs() < 1e-12,
                "the ledger books the loss"
            );
        }
    }
}

// ------------------------------------------------------------------ a hardening spring rig

/// A cubic hardening spring to ground built from the [`ForceModel`] trait in the test:
/// `r = k x + k₃ x³`, `∂r/∂x = k + 3k₃x²`.
struct HardeningSpring {
    dof: usize,
    k: f64,
    k3: f64,
}

impl ForceModel for HardeningSpring {
    fn name(&self) -> &str {
        "hardening_spring"
    }
    fn declare_sparsity(&self, _pattern: &mut SparsityPattern) {}
    fn components(&self) -> Vec<ComponentSpec> {
        vec![ComponentSpec::new("elastic", EnergyRole::Potential)]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        let x = s.x[self.dof];
        out[0][self.dof] = self.k * x + self.k3 * x * x * x;
        Ok(())
    }
    fn add_tangent(
        &mut self,
        s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        let x = s.x[self.dof];
        t.add(self.dof, self.dof, f.kx * (self.k + 3.0 * self.k3 * x * x));
        Ok(())
    }
    fn stored_energy(&self, s: &Kinematics, _c: usize) -> f64 {
        let x = s.x[self.dof];
        0.5 * self.k * x * x + 0.25 * self.k3 * x.powi(4)
    }
}

fn hardening_run(newton: NewtonSettings, steps: usize) -> (Trace, whipsim::solver::RunReport) {
    let system = SystemBuilder::new(vec!["x".into()])
        .add(Box::new(PointMass::new("mass", 0, 1.0)))
        .add(Box::new(HardeningSpring {
            dof: 0,
            k: 1.0,
            k3: 100.0,
        }))
        .add(Box::new(PrescribedLoad::new("load", 0, |_| 100.0)))
        .build()
        .expect("the rig builds");
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        newton,
        0.1,
        vec![0.0],
        vec![0.0],
    )
    .expect("the initial state solves");
    let mut trace = Trace::default();
    let report = analysis.run(steps, &mut trace);
    (trace, report)
}

/// Captures how a run ended.
#[derive(Default)]
struct EndCapture {
    end: Option<RunEnd>,
}

impl Observer for EndCapture {
    fn on_end(&mut self, end: &RunEnd, _last: &StepEvent) -> Result<(), ObserverError> {
        self.end = Some(end.clone());
        Ok(())
    }
}

fn hull_system(
    hull: &Arc<Hull>,
    modes: &ModalAnalysis,
    joints: &[FrictionJoint],
    regularisation: f64,
) -> whipsim::system::System {
    let mut builder = SystemBuilder::new(hull.dof_names());
    builder.push(Box::new(HullStructure::new(hull.clone())));
    builder.push(Box::new(ModalDamping::new(
        hull,
        &modes.modes,
        100.0,
        |_| 0.02,
    )));
    if !joints.is_empty() {
        builder.push(Box::new(CoulombFriction::new(joints, regularisation)));
    }
    builder.build().expect("the hull system builds")
}

/// The default submarine released from a 2 cm vertical 2-node deflection, with modal damping
/// (2 % on every flexible mode ≤ 100 Hz: rank-one terms, the Woodbury path of the banded
/// solver) and optionally Coulomb joints; Δt = 0.5 ms.
fn hull_run(
    newton: NewtonSettings,
    joints: &[FrictionJoint],
    steps: usize,
) -> (Trace, whipsim::solver::RunReport) {
    let hull = Arc::new(
        HullConfig::default_submarine()
            .build()
            .expect("default hull"),
    );
    let modes = dry_modes(&hull).expect("dry modes");
    let system = hull_system(&hull, &modes, joints, 1e-4);
    let mode = modes.find(ModeKind::Vertical, 0).expect("2-node mode");
    let peak = peak_translation(&mode.shape, mode.kind);
    let x0: Vec<f64> = mode.shape.iter().map(|p| 0.02 * p / peak).collect();
    let v0 = vec![0.0; x0.len()];
    let mut analysis = Analysis::new(system, NewmarkParameters::default(), newton, 5e-4, x0, v0)
        .expect("the initial state solves");
    let mut trace = Trace::default();
    let report = analysis.run(steps, &mut trace);
    (trace, report)
}

fn max_difference(a: &Trace, b: &Trace) -> (f64, f64) {
    let mut diff = 0.0f64;
    let mut scale = 0.0f64;
    for (xa, xb) in a.x.iter().zip(&b.x) {
        for (p, q) in xa.iter().zip(xb) {
            diff = diff.max((p - q).abs());
            scale = scale.max(p.abs());
        }
    }
    (diff, scale)
}

/// Four Coulomb joints resisting vertical bending amidships and at the quarter points.
const JOINTS: [FrictionJoint; 4] = [
    FrictionJoint {
        element: 5,
        motion: JointMotion::Vertical,
        friction: 1.0e6,
    },
    FrictionJoint {
        element: 9,
        motion: JointMotion::Vertical,
        friction: 1.0e6,
    },
    FrictionJoint {
        element: 13,
        motion: JointMotion::Vertical,
        friction: 1.0e6,
    },
    FrictionJoint {
        element: 9,
        motion: JointMotion::Torsion,
        friction: 1.0e5,
    },
];

// ------------------------------------------------------------------ exact tangents

#[test]
fn point_model_tangents_match_central_differences() {
    let n = 3;
    let x = [0.3, -0.2, 0.05];
    let v = [1.5, -0.7, 0.2];
    let a = [-4.0, 2.5, 9.0];
    let steps = [1e-6, 1e-6, 1e-6];
    let mut models: Vec<(&str, Box<dyn ForceModel>)> = vec![
        ("point mass", Box::new(PointMass::new("m", 1, 2.5))),
        ("ground spring", Box::new(GroundSpring::new("k", 0, 3.0e4))),
        ("ground dashpot", Box::new(GroundDashpot::new("c", 2, 40.0))),
        (
            "elasto-plastic, elastic branch",
            Box::new(ElastoPlasticSpring::new("ep", 0, 10.0, 7.5)),
        ),
        (
            "elasto-plastic, plastic branch",
            Box::new(ElastoPlasticSpring::new("ep", 1, 100.0, 7.5)),
        ),
        (
            "prescribed load",
            Box::new(PrescribedLoad::half_sine("p", 1, 10.0, 0.6)),
        ),
        (
            "hardening spring",
            Box::new(HardeningSpring {
                dof: 2,
                k: 10.0,
                k3: 400.0,
            }),
        ),
    ];
    for (label, model) in models.iter_mut() {
        let error = tangent_error(model.as_mut(), 0.2, &x, &v, &a, steps);
        println!("{label}: relative tangent error {error:.2e}");
        assert!(error < 1e-8, "{label}: {error:e}");
    }
    assert_eq!(n, x.len());
}

// ------------------------------------------------------------------ Newton

/// Full Newton on the hardening spring: in every step the residual norms square (the order
/// estimate ln(r₍ₖ₊₁₎/rₖ)/ln(rₖ/r₍ₖ₋₁₎) of the last three iterates above round-off is 2).
#[test]
fn full_newton_converges_quadratically() {
    let (trace, report) = hardening_run(
        NewtonSettings {
            method: NewtonMethod::Full,
            ..Default::default()
        },
        10,
    );
    assert_eq!(report.status, "completed", "{}", report.message);
    let mut orders = Vec::new();
    for step in 1..=10 {
        let r: Vec<f64> = trace
            .iterations
            .iter()
            .filter(|i| i.0 == step)
            .map(|i| i.2)
            .filter(|&r| r > 1e-10)
            .collect();
        if r.len() >= 4 {
            let k = r.len() - 1;
            let order = (r[k] / r[k - 1]).ln() / (r[k - 1] / r[k - 2]).ln();
            let constant = r[k] / (r[k - 1] * r[k - 1]);
            let previous = r[k - 1] / (r[k - 2] * r[k - 2]);
            println!(
                "step {step}: residuals {r:?}, order {order:.3}, r_k+1/r_k² {constant:.3e} (before {previous:.3e})"
            );
            orders.push(order);
            assert!((1.8..=2.3).contains(&order), "step {step}: order {order}");
            assert!(
                constant / previous < 3.0 && previous / constant < 3.0,
                "step {step}: C {previous:e} → {constant:e}"
            );
        }
    }
    assert!(
        orders.len() >= 5,
        "too few steps with four iterates: {orders:?}"
    );
}

/// Regression counters (diffsol/russell style): the exact work of fixed short runs. A change
/// of these numbers means the Newton logic changed; check the change is intended, then update.
///
/// - Chopra E5.5 (elasto-plastic, 10 steps): full Newton 19 solves, 19 factorizations,
///   29 residual evaluations; modified Newton 33 solves, 3 factorizations, 43 evaluations.
///   (Were 18/18/28 and 30/3/40 before the banded LU solved with reciprocal pivots: on the
///   elastic steps of this 1-DOF case the residual after the first solve used to be exactly
///   zero, which ends the step without the confirming second solve; it is now 1 ulp off.)
///   (A linear step takes 2 solves: the first lands on the solution, the second shows the
///   increment is below tolerance.)
/// - Hardening spring (10 steps, Δt = 0.1 s): full 42 / 42 / 52, modified 74 / 12 / 84.
/// - Default submarine with modal damping and four Coulomb joints (200 steps): full
///   442 / 442 / 642, modified 849 / 33 / 1049. (Were 472 / 472 / 672 and 570 / 54 / 770
///   with the shear-only beam before the default hull gained rotary inertia, issue 10.)
#[test]
fn frozen_solver_counters() {
    let counters = |r: &whipsim::solver::RunReport| {
        (
            r.counters.steps,
            r.counters.iterations,
            r.counters.factorizations,
            r.counters.residual_evaluations,
        )
    };
    let (_, full) = chopra_run(Some(YIELD_FORCE), 0.25, NewtonMethod::Full, 10);
    let (_, modified) = chopra_run(Some(YIELD_FORCE), 0.25, NewtonMethod::Modified, 10);
    println!(
        "Chopra E5.5: full {:?}, modified {:?}",
        counters(&full),
        counters(&modified)
    );
    assert_eq!(counters(&full), (10, 19, 19, 29));
    assert_eq!(counters(&modified), (10, 33, 3, 43));
    let (_, full) = hardening_run(
        NewtonSettings {
            method: NewtonMethod::Full,
            ..Default::default()
        },
        10,
    );
    let (_, modified) = hardening_run(NewtonSettings::default(), 10);
    println!(
        "hardening: full {:?}, modified {:?}",
        counters(&full),
        counters(&modified)
    );
    assert_eq!(counters(&full), (10, 42, 42, 52));
    assert_eq!(counters(&modified), (10, 74, 12, 84));
    let (_, full) = hull_run(
        NewtonSettings {
            method: NewtonMethod::Full,
            ..Default::default()
        },
        &JOINTS,
        200,
    );
    let (_, modified) = hull_run(NewtonSettings::default(), &JOINTS, 200);
    println!(
        "hull + joints: full {:?}, modified {:?}",
        counters(&full),
        counters(&modified)
    );
    assert_eq!(counters(&full), (200, 442, 442, 642));
    assert_eq!(counters(&modified), (200, 849, 33, 1049));
}

/// Modified Newton reaches the same answer as full Newton with far fewer factorizations
/// (default hull, modal damping, Coulomb joints: a nonlinear, non-smooth case).
#[test]
fn modified_newton_matches_full_newton_with_fewer_factorizations() {
    let (full, full_report) = hull_run(
        NewtonSettings {
            method: NewtonMethod::Full,
            ..Default::default()
        },
        &JOINTS,
        200,
    );
    let (modified, modified_report) = hull_run(NewtonSettings::default(), &JOINTS, 200);
    assert_eq!(full_report.status, "completed");
    assert_eq!(modified_report.status, "completed");
    let (diff, scale) = max_difference(&full, &modified);
    println!(
        "full vs modified: max |Δx| {diff:.3e} of {scale:.3e}; factorizations {} vs {}",
        full_report.counters.factorizations, modified_report.counters.factorizations
    );
    assert!(diff <= 1e-7 * scale, "{diff:e} vs {scale:e}");
    assert!(
        4 * modified_report.counters.factorizations < full_report.counters.factorizations,
        "{:?} vs {:?}",
        modified_report.counters,
        full_report.counters
    );
}

/// The banded LU (reverse Cuthill–McKee, Woodbury for the rank-one modal damping terms) and
/// the dense LU give the same trajectory on the default hull with modal damping.
#[test]
fn banded_and_dense_solvers_agree_on_the_default_hull_with_modal_damping() {
    let run = |linear_solver| {
        hull_run(
            NewtonSettings {
                linear_solver,
                ..Default::default()
            },
            &[],
            200,
        )
    };
    let (banded, banded_report) = run(LinearSolverKind::Banded);
    let (dense, dense_report) = run(LinearSolverKind::Dense);
    println!(
        "{}\n{}",
        banded_report.linear_solver, dense_report.linear_solver
    );
    assert!(banded_report.linear_solver.contains("low-rank"));
    assert!(!banded_report.linear_solver.contains(" 0 low-rank"));
    assert!(dense_report.linear_solver.starts_with("dense"));
    let (diff, scale) = max_difference(&banded, &dense);
    println!("banded vs dense: max |Δx| {diff:.3e} of {scale:.3e}");
    assert!(diff <= 1e-10 * scale, "{diff:e} vs {scale:e}");
}

/// Finite-difference Jacobians (the thesis' method) give the same trajectory as the analytic
/// ones, on the nonlinear hull with Coulomb joints.
#[test]
fn finite_difference_jacobians_match_analytic_ones() {
    let settings = |jacobian| NewtonSettings {
        method: NewtonMethod::Full,
        jacobian,
        ..Default::default()
    };
    let (analytic, analytic_report) = hull_run(settings(JacobianSource::Analytic), &JOINTS, 60);
    let (fd, fd_report) = hull_run(settings(JacobianSource::FiniteDifference), &JOINTS, 60);
    assert_eq!(fd_report.status, "completed", "{}", fd_report.message);
    let (diff, scale) = max_difference(&analytic, &fd);
    println!(
        "analytic vs finite-difference: max |Δx| {diff:.3e} of {scale:.3e}; solves {} vs {}",
        analytic_report.counters.iterations, fd_report.counters.iterations
    );
    assert!(diff <= 1e-7 * scale, "{diff:e} vs {scale:e}");
    // the finite-difference tangent really was used: one residual per DOF per factorization
    assert!(fd_report.linear_solver.starts_with("dense"));
    assert!(
        fd_report.counters.residual_evaluations >= 120 * fd_report.counters.factorizations,
        "{:?}",
        fd_report.counters
    );
}

// ------------------------------------------------------------------ failure

/// A step that cannot converge within the iteration limit returns a failure with the step, its
/// time and the residual history; the run report says `failed`.
#[test]
fn a_step_that_does_not_converge_is_reported_with_its_history() {
    let system = SystemBuilder::new(vec!["x".into()])
        .add(Box::new(PointMass::new("mass", 0, 1.0)))
        .add(Box::new(HardeningSpring {
            dof: 0,
            k: 1.0,
            k3: 100.0,
        }))
        .add(Box::new(PrescribedLoad::new("load", 0, |_| 100.0)))
        .build()
        .expect("the rig builds");
    let newton = NewtonSettings {
        method: NewtonMethod::Full,
        max_iterations: 2,
        ..Default::default()
    };
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        newton,
        0.1,
        vec![0.0],
        vec![0.0],
    )
    .expect("the initial state solves");
    let mut capture = EndCapture::default();
    let report = analysis.run(10, &mut capture);
    println!("{}: {}", report.status, report.message);
    assert_eq!(report.status, "failed");
    assert_eq!(report.steps, 0, "no step was accepted");
    assert!(report.message.contains("step 1"), "{}", report.message);
    assert!(
        report.message.contains("residual history"),
        "{}",
        report.message
    );
    let Some(RunEnd::Failed(failure)) = capture.end else {
        panic!("the observer did not see a failure: {:?}", capture.end);
    };
    assert_eq!(failure.step, 1);
    assert!((failure.time - 0.1).abs() < 1e-15, "{}", failure.time);
    assert!(matches!(
        failure.reason,
        whipsim::solver::FailureReason::NotConverged(2)
    ));
    // the predictor and the two iterates, with the residual still far from converged
    let norms: Vec<f64> = failure.iterations.iter().map(|r| r.residual_norm).collect();
    println!("residual history {norms:?}");
    assert_eq!(norms.len(), 3);
    assert!(norms[2] > 1e-6 && norms[2] < norms[0], "{norms:?}");
    // the accepted state is untouched
    assert_eq!(analysis.integrator.x, vec![0.0]);
    assert_eq!(analysis.integrator.time, 0.0);
}
