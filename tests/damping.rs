//! Acceptance tests of the hull damping mechanisms: the damping ratio each gives, measured by
//! the logarithmic decrement of a free decay of a dry mode of the default submarine
//! (stiffness-proportional, modal, Rayleigh at both anchors, hysteretic at its reference
//! frequency), Rayleigh's rigid-body dashpot, Coulomb friction's linear amplitude decay
//! 4F/k per cycle and its energy booking, and every model's exact tangents.

mod common;

use common::{bind_alone, random, tangent_error, Trace};
use std::f64::consts::PI;
use std::sync::Arc;
use whipsim::damping::{
    CoulombFriction, DampingConfig, FrictionJoint, JointMotion, ModalDamping, ModeRef,
    RayleighDamping, StiffnessProportionalDamping, RIGID_BODY_WARNING,
};
use whipsim::force::point::{GroundSpring, PointMass};
use whipsim::force::ForceModel;
use whipsim::hull::{Hull, HullConfig, HullStructure};
use whipsim::modal::{ModalAnalysis, Mode, ModeKind};
use whipsim::scenario::{dry_modes, peak_translation};
use whipsim::solver::{Analysis, NewmarkParameters, NewtonSettings};
use whipsim::system::SystemBuilder;

fn default_hull() -> (Arc<Hull>, ModalAnalysis) {
    let hull = Arc::new(
        HullConfig::default_submarine()
            .build()
            .expect("default hull"),
    );
    let modes = dry_modes(&hull).expect("dry modes");
    (hull, modes)
}

const VERTICAL_3NODE: ModeRef = ModeRef {
    kind: ModeKind::Vertical,
    order: 1,
};

/// Positive peaks of a sampled signal, each refined by the parabola through the three samples
/// around it: (sample position, value).
fn peaks(q: &[f64]) -> Vec<(f64, f64)> {
    (1..q.len() - 1)
        .filter(|&i| q[i] > 0.0 && q[i] >= q[i - 1] && q[i] > q[i + 1])
        .map(|i| {
            let (a, b, c) = (q[i - 1], q[i], q[i + 1]);
            let denominator = a - 2.0 * b + c;
            let offset = 0.5 * (a - c) / denominator;
            (i as f64 + offset, b - 0.25 * (a - c) * offset)
        })
        .collect()
}

/// Releases the hull (structure + `damping`) from a 2 cm deflection in `mode`, at rest, with
/// ωΔt = 0.05, and measures the damping ratio of the modal coordinate q = φᵀMx by the
/// logarithmic decrement over `cycles` cycles: δ = ln(q₀/q_N)/N, ζ = δ/√(4π² + δ²).
fn measured_zeta(
    hull: &Arc<Hull>,
    mode: &Mode,
    damping: Box<dyn ForceModel>,
    cycles: usize,
) -> f64 {
    let n = hull.dof_count();
    let system = SystemBuilder::new(hull.dof_names())
        .add(Box::new(HullStructure::new(hull.clone())))
        .add(damping)
        .build()
        .expect("system");
    let omega = mode.angular_frequency;
    let dt = 0.05 / omega;
    let steps = ((cycles as f64 + 0.6) * 2.0 * PI / 0.05).ceil() as usize;
    let peak = peak_translation(&mode.shape, mode.kind);
    let x0: Vec<f64> = mode.shape.iter().map(|p| 0.02 * p / peak).collect();
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        NewtonSettings::default(),
        dt,
        x0.clone(),
        vec![0.0; n],
    )
    .expect("initial state");
    let mut trace = Trace::default();
    let report = analysis.run(steps, &mut trace);
    assert_eq!(report.status, "completed", "{}", report.message);
    let mut m_phi = vec![0.0; n];
    hull.mass().multiply_into(&mode.shape, &mut m_phi);
    let modal = |x: &[f64]| m_phi.iter().zip(x).map(|(a, b)| a * b).sum::<f64>();
    let mut q = vec![modal(&x0)];
    q.extend(trace.x.iter().map(|x| modal(x)));
    // the start is a peak (released at rest); the refined peaks follow one per cycle
    let mut p = vec![(0.0, q[0])];
    p.extend(peaks(&q));
    assert!(p.len() > cycles, "{} peaks", p.len());
    let delta = (p[0].1 / p[cycles].1).ln() / cycles as f64;
    let zeta = delta / (4.0 * PI * PI + delta * delta).sqrt();
    // the ledger balances and books the decayed energy as dissipated
    let energy = report.energy;
    assert!(
        energy.balance_error_relative < 1e-9,
        "balance {:e}",
        energy.balance_error_relative
    );
    assert!(energy.dissipated_j > 0.0);
    zeta
}

/// The damping ratio Newmark's average acceleration (the trapezoidal rule) gives a viscous
/// mode of ratio `zeta` at ωΔt = `omega_dt`: the step multiplier λ = (1 + sΔt/2)/(1 − sΔt/2),
/// s = ω(−ζ + i√(1−ζ²)), read back as ζ̄ = −ln|λ| / |ln λ|. At ωΔt = 0.05 and ζ = 2 % it is
/// 0.0199917: the measured decrements must land on it, not just near 2 %.
fn newmark_zeta(zeta: f64, omega_dt: f64) -> f64 {
    let (re, im) = (-zeta * omega_dt, (1.0 - zeta * zeta).sqrt() * omega_dt);
    // λ = (1 + s/2) / (1 − s/2) with s = re + i im
    let (nr, ni) = (1.0 + re / 2.0, im / 2.0);
    let (dr, di) = (1.0 - re / 2.0, -im / 2.0);
    let d2 = dr * dr + di * di;
    let (lr, li) = ((nr * dr + ni * di) / d2, (ni * dr - nr * di) / d2);
    let log_modulus = (lr * lr + li * li).sqrt().ln();
    let argument = li.atan2(lr);
    -log_modulus / (log_modulus * log_modulus + argument * argument).sqrt()
}

/// Checks a measured ratio against its target (±0.05 % absolute, the acceptance band) and
/// against Newmark's discrete value for that target (±2e-6).
fn check_zeta(label: &str, measured: f64, target: f64) {
    let discrete = newmark_zeta(target, 0.05);
    println!(
        "{label}: ζ = {measured:.7} (target {target:.7}, Newmark at ωΔt = 0.05: {discrete:.7})"
    );
    assert!(
        (measured - target).abs() < 5e-4,
        "{label}: {measured} vs {target}"
    );
    assert!(
        (measured - discrete).abs() < 2e-6,
        "{label}: {measured} vs {discrete}"
    );
}

fn build(config: DampingConfig, hull: &Arc<Hull>, modes: &ModalAnalysis) -> Box<dyn ForceModel> {
    config
        .build("damping[0]", hull, modes, None)
        .expect("the damping config builds")
}

/// Stiffness-proportional damping aimed at ζ = 2 % on the 2-node mode gives it (log
/// decrement), and ζ ∝ frequency elsewhere: ζ₃ = 2 % · f₃/f₂ on the 3-node mode.
#[test]
fn stiffness_proportional_damping_gives_its_target_ratio() {
    let (hull, modes) = default_hull();
    let two = modes.find(ModeKind::Vertical, 0).expect("2-node");
    let three = modes.find(ModeKind::Vertical, 1).expect("3-node");
    let config = DampingConfig::StiffnessProportional {
        beta_s: None,
        zeta: Some(0.02),
        mode: ModeRef::VERTICAL_2NODE.into(),
    };
    let z2 = measured_zeta(&hull, two, build(config.clone(), &hull, &modes), 6);
    let z3 = measured_zeta(&hull, three, build(config, &hull, &modes), 6);
    let z3_expected = 0.02 * three.frequency_hz / two.frequency_hz;
    check_zeta("stiffness-proportional, 2-node", z2, 0.02);
    check_zeta("stiffness-proportional, 3-node", z3, z3_expected);
}

/// Modal damping ζ = 2 % on every flexible mode: the 2- and 3-node modes decay at 2 %.
#[test]
fn modal_damping_gives_its_target_ratio() {
    let (hull, modes) = default_hull();
    let config = DampingConfig::Modal {
        zeta: 0.02,
        max_frequency_hz: 100.0,
    };
    for order in 0..2 {
        let mode = modes.find(ModeKind::Vertical, order).expect("mode");
        let z = measured_zeta(&hull, mode, build(config.clone(), &hull, &modes), 6);
        check_zeta(&format!("modal, {}-node", order + 2), z, 0.02);
    }
}

/// Rayleigh damping anchored on the 2- and 3-node modes gives ζ = 2 % at both anchors, carries
/// the rigid-body warning, and indeed damps a rigid heave: v(t) = v₀ e^(−αt).
#[test]
fn rayleigh_damping_gives_its_ratio_at_both_anchors_and_damps_rigid_heave() {
    let (hull, modes) = default_hull();
    let config = DampingConfig::Rayleigh {
        zeta: 0.02,
        mode_a: ModeRef::VERTICAL_2NODE.into(),
        mode_b: VERTICAL_3NODE.into(),
    };
    let model = build(config.clone(), &hull, &modes);
    let notes = model.notes();
    println!("notes: {notes:?}");
    assert!(notes.iter().any(|n| n == RIGID_BODY_WARNING), "{notes:?}");
    for order in 0..2 {
        let mode = modes.find(ModeKind::Vertical, order).expect("mode");
        let z = measured_zeta(&hull, mode, build(config.clone(), &hull, &modes), 6);
        check_zeta(&format!("Rayleigh, {}-node", order + 2), z, 0.02);
    }
    // the rigid heave decays through the αM term
    let f2 = modes
        .find(ModeKind::Vertical, 0)
        .expect("2-node")
        .frequency_hz;
    let f3 = modes
        .find(ModeKind::Vertical, 1)
        .expect("3-node")
        .frequency_hz;
    let rayleigh = RayleighDamping::from_two_frequencies(hull.clone(), 0.02, f2, f3);
    let alpha = rayleigh.alpha_per_s;
    let n = hull.dof_count();
    let system = SystemBuilder::new(hull.dof_names())
        .add(Box::new(HullStructure::new(hull.clone())))
        .add(Box::new(rayleigh))
        .build()
        .expect("system");
    let heave = hull.rigid_body_vectors()[2].clone();
    let v0: Vec<f64> = heave.iter().map(|h| 0.1 * h).collect();
    let (dt, steps) = (1e-3, 2000);
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        NewtonSettings::default(),
        dt,
        vec![0.0; n],
        v0,
    )
    .expect("initial state");
    let mut trace = Trace::default();
    analysis.run(steps, &mut trace);
    let w = whipsim::dof::hull_dof(hull.midship_node(), whipsim::dof::NodeDof::W);
    let t = trace.t[steps - 1];
    let rate = -(trace.v[steps - 1][w] / 0.1).ln() / t;
    println!("rigid heave: decay rate {rate:.6} 1/s, α = {alpha:.6} 1/s");
    assert!((rate / alpha - 1.0).abs() < 1e-4, "{rate} vs {alpha}");
}

/// Hysteretic damping with loss factor η = 0.04 at its default reference frequency (the dry
/// 2-node frequency) gives ζ = η/2 = 2 % there.
#[test]
fn hysteretic_damping_gives_half_its_loss_factor_at_the_reference_frequency() {
    let (hull, modes) = default_hull();
    let config = DampingConfig::Hysteretic {
        loss_factor: 0.04,
        reference_frequency_hz: None,
    };
    let model = build(config, &hull, &modes);
    println!("notes: {:?}", model.notes());
    let mode = modes.find(ModeKind::Vertical, 0).expect("2-node");
    let z = measured_zeta(&hull, mode, model, 6);
    check_zeta("hysteretic η = 0.04, 2-node", z, 0.02);
}

// ------------------------------------------------------------------ Coulomb friction

/// Coulomb friction on an SDOF rig: a mass m on a spring k, joined to a (practically
/// immovable, 10⁹ kg) ground node by an axial friction joint of force F, released from X₀.
/// Classical result (Den Hartog): the amplitude falls linearly by 2F/k per half cycle, 4F/k per
/// cycle, at the undamped period, and the motion stops once |x| ≤ F/k. The friction's booked
/// dissipation equals F times the relative path travelled and closes the ledger.
#[test]
fn coulomb_friction_gives_linear_amplitude_decay_and_books_its_energy() {
    let (m, k, friction, x0): (f64, f64, f64, f64) = (1000.0, 1.0e6, 1000.0, 0.05);
    let omega = (k / m).sqrt();
    let regularisation = 1e-4; // m/s, against a peak velocity ωX₀ = 1.6 m/s
    let names: Vec<String> = (0..12).map(|i| format!("dof{i}")).collect();
    let mut builder = SystemBuilder::new(names);
    for i in 0..12 {
        let mass = match i {
            0 => 1e9,
            6 => m,
            _ => 1.0,
        };
        builder.push(Box::new(PointMass::new(format!("mass{i}"), i, mass)));
    }
    builder.push(Box::new(GroundSpring::new("spring", 6, k)));
    builder.push(Box::new(CoulombFriction::new(
        &[FrictionJoint {
            element: 0,
            motion: JointMotion::Axial,
            friction,
        }],
        regularisation,
    )));
    let system = builder.build().expect("rig");
    let dt = 2.0 * PI / omega / 400.0;
    let steps = 400 * 14;
    let mut initial = vec![0.0; 12];
    initial[6] = x0;
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        NewtonSettings::default(),
        dt,
        initial,
        vec![0.0; 12],
    )
    .expect("initial state");
    let mut trace = Trace::default();
    let report = analysis.run(steps, &mut trace);
    assert_eq!(report.status, "completed", "{}", report.message);
    // extremes of x between velocity reversals
    let mut x = vec![x0];
    x.extend(trace.x.iter().map(|s| s[6]));
    let extremes: Vec<f64> = (1..x.len() - 1)
        .filter(|&i| (x[i] - x[i - 1]) * (x[i + 1] - x[i]) < 0.0 && x[i].abs() > friction / k)
        .map(|i| x[i].abs())
        .collect();
    let mut amplitudes = vec![x0];
    amplitudes.extend(&extremes);
    let half_cycles = 20;
    assert!(amplitudes.len() > half_cycles, "{amplitudes:?}");
    let drop_per_cycle = 2.0 * (amplitudes[0] - amplitudes[half_cycles]) / half_cycles as f64;
    let expected = 4.0 * friction / k;
    println!(
        "amplitudes {:?} m; drop per cycle {drop_per_cycle:.6e} m, 4F/k = {expected:.6e} m",
        &amplitudes[..6]
    );
    assert!(
        (drop_per_cycle / expected - 1.0).abs() < 5e-3,
        "{drop_per_cycle}"
    );
    // each half-cycle drop is the same (linear, not exponential, decay)
    for w in amplitudes[..half_cycles].windows(2) {
        let drop = w[0] - w[1];
        assert!((drop / (0.5 * expected) - 1.0).abs() < 2e-2, "{drop}");
    }
    // the motion ends stuck within the dead band |x| ≤ F/k, at rest
    let last = trace.x.len() - 1;
    assert!(
        trace.x[last][6].abs() <= 1.01 * friction / k,
        "{}",
        trace.x[last][6]
    );
    assert!(trace.v[last][6].abs() < 1e-3, "{}", trace.v[last][6]);
    // energy: the friction component books F × path, the ledger closes
    let path: f64 = x.windows(2).map(|w| (w[1] - w[0]).abs()).sum();
    let friction_entry = report
        .energy
        .components
        .iter()
        .find(|c| c.name == "coulomb_friction/friction")
        .expect("friction component");
    let initial_energy = 0.5 * k * x0 * x0;
    println!(
        "friction dissipated {:.6} J, F × path {:.6} J, initial energy {initial_energy:.6} J, balance error {:.2e} J",
        friction_entry.dissipated_j,
        friction * path,
        report.energy.balance_error_j
    );
    assert!((friction_entry.dissipated_j / (friction * path) - 1.0).abs() < 1e-3);
    assert!(report.energy.balance_error_relative < 1e-9);
    assert!(
        (report.energy.dissipated_j
            - (initial_energy - report.energy.kinetic_j - report.energy.potential_j))
            .abs()
            < 1e-9 * initial_energy
    );
    // dissipation never runs backwards: friction always opposes the relative motion
    for w in trace.dissipated.windows(2) {
        assert!(w[1] >= w[0] - 1e-12 * initial_energy, "{w:?}");
    }
}

// ------------------------------------------------------------------ exact tangents

/// ∂r/∂x, ∂r/∂v, ∂r/∂a of every damping model against central differences of `evaluate`, on
/// the default hull at a random state (Coulomb joints at relative rates of the order of ε,
/// where the sech² tangent matters).
#[test]
fn damping_tangents_match_central_differences() {
    let (hull, modes) = default_hull();
    let n = hull.dof_count();
    let mut seed = 5u64;
    let x: Vec<f64> = (0..n).map(|_| 1e-2 * random(&mut seed)).collect();
    let v: Vec<f64> = (0..n).map(|_| 2e-2 * random(&mut seed)).collect();
    let a: Vec<f64> = (0..n).map(|_| random(&mut seed)).collect();
    let f2 = modes
        .find(ModeKind::Vertical, 0)
        .expect("2-node")
        .frequency_hz;
    let f3 = modes
        .find(ModeKind::Vertical, 1)
        .expect("3-node")
        .frequency_hz;
    let joints: Vec<FrictionJoint> = [
        JointMotion::Vertical,
        JointMotion::Lateral,
        JointMotion::Torsion,
        JointMotion::Axial,
    ]
    .iter()
    .enumerate()
    .map(|(i, &motion)| FrictionJoint {
        element: 3 + 4 * i,
        motion,
        friction: 1e5,
    })
    .collect();
    let mut models: Vec<(&str, Box<dyn ForceModel>)> = vec![
        (
            "stiffness-proportional",
            Box::new(StiffnessProportionalDamping::for_target(
                hull.clone(),
                0.02,
                f2,
            )),
        ),
        (
            "hysteretic",
            Box::new(StiffnessProportionalDamping::hysteretic(
                hull.clone(),
                0.04,
                f2,
            )),
        ),
        (
            "Rayleigh",
            Box::new(RayleighDamping::from_two_frequencies(
                hull.clone(),
                0.02,
                f2,
                f3,
            )),
        ),
        (
            "modal",
            Box::new(ModalDamping::new(&hull, &modes.modes, 100.0, |_| 0.02)),
        ),
        ("Coulomb", Box::new(CoulombFriction::new(&joints, 1e-2))),
    ];
    for (label, model) in models.iter_mut() {
        bind_alone(model.as_mut(), n);
        let error = tangent_error(model.as_mut(), 0.0, &x, &v, &a, [1e-6, 1e-7, 1e-3]);
        println!("{label}: relative tangent error {error:.2e}");
        assert!(error < 1e-7, "{label}: {error:e}");
    }
}
