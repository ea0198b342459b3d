//! Internal structures and sloshing liquids: check values, time-domain steady states against
//! analytic frequency responses, energy conservation and dissipation, exact tangents, refusals.

// index loops read like the matrix algebra they implement
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use whipsim::dof::SparsityPattern;
use whipsim::force::point::{GroundDashpot, GroundSpring, PointMass, PrescribedLoad};
use whipsim::force::{DofBinding, ForceModel, Kinematics, TangentFactors};
use whipsim::internal::{
    sloshing_mode, Attachment, FixedBaseMode, HullContext, HullModeSample, InternalConfig,
    InternalDevice, ModalSubstructure, RectangularTank, SloshingTank, SloshingTruncation,
    SprungMass, TankAxis, TankMount, TunedAbsorberDesign,
};
use whipsim::linalg::DenseTangent;
use whipsim::solver::{
    Analysis, NewmarkParameters, NewtonSettings, Observer, ObserverError, StepEvent,
};
use whipsim::system::SystemBuilder;

// ---------------------------------------------------------------- helpers

fn random(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
}

/// Records time, displacements and velocities of every accepted step.
#[derive(Default)]
struct Trace {
    t: Vec<f64>,
    x: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
}

impl Observer for Trace {
    fn on_step(&mut self, e: &StepEvent) -> Result<(), ObserverError> {
        self.t.push(e.time);
        self.x.push(e.x.to_vec());
        self.v.push(e.v.to_vec());
        Ok(())
    }
}

/// Least-squares fit `y ≈ A sin ωt + B cos ωt + C` over samples; returns the complex amplitude
/// (A, B) as (real = B, imag = −A) of `Re[Y e^{iωt}]`, i.e. `y = |Y| cos(ωt + arg Y)`.
fn fit_harmonic(t: &[f64], y: &[f64], omega: f64) -> (f64, f64) {
    let mut n = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for (&ti, &yi) in t.iter().zip(y) {
        let b = [(omega * ti).sin(), (omega * ti).cos(), 1.0];
        for i in 0..3 {
            for j in 0..3 {
                n[i][j] += b[i] * b[j];
            }
            r[i] += b[i] * yi;
        }
    }
    // Gaussian elimination on the 3 × 3 normal equations
    for k in 0..3 {
        for i in k + 1..3 {
            let f = n[i][k] / n[k][k];
            for j in k..3 {
                n[i][j] -= f * n[k][j];
            }
            r[i] -= f * r[k];
        }
    }
    let mut s = [0.0; 3];
    for k in (0..3).rev() {
        let mut acc = r[k];
        for j in k + 1..3 {
            acc -= n[k][j] * s[j];
        }
        s[k] = acc / n[k][k];
    }
    (s[1], -s[0])
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct C {
    re: f64,
    im: f64,
}
impl C {
    fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }
    fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }
    fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }
}
impl std::ops::Add for C {
    type Output = C;
    fn add(self, o: C) -> C {
        C::new(self.re + o.re, self.im + o.im)
    }
}
impl std::ops::Sub for C {
    type Output = C;
    fn sub(self, o: C) -> C {
        C::new(self.re - o.re, self.im - o.im)
    }
}
impl std::ops::Mul for C {
    type Output = C;
    fn mul(self, o: C) -> C {
        C::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}
impl std::ops::Div for C {
    type Output = C;
    fn div(self, o: C) -> C {
        let d = o.re * o.re + o.im * o.im;
        C::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
}

fn run(
    builder: SystemBuilder,
    dt: f64,
    steps: usize,
    x0: Option<Vec<f64>>,
) -> (Analysis, Trace, whipsim::solver::RunReport) {
    let system = builder.build().expect("system builds");
    let n = system.dimension();
    let x0 = x0.unwrap_or_else(|| vec![0.0; n]);
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        NewtonSettings::default(),
        dt,
        x0,
        vec![0.0; n],
    )
    .expect("analysis starts");
    let mut trace = Trace::default();
    let report = analysis.run(steps, &mut trace);
    assert_eq!(report.status, "completed", "{}", report.message);
    (analysis, trace, report)
}

/// Finite-difference check of ∂r/∂x, ∂r/∂v, ∂r/∂a and of the declared sparsity, for a model
/// bound with its own DOF after `primary` DOF.
fn check_tangents(model: &mut dyn ForceModel, primary: usize, seed: u64) {
    let own = model.own_dof_names().len();
    let n = primary + own;
    model.bind(DofBinding {
        first_own_dof: primary,
        total_dofs: n,
    });
    let mut pattern = SparsityPattern::new(n);
    model.declare_sparsity(&mut pattern);
    let components = model.components().len();
    let mut s = seed;
    let x: Vec<f64> = (0..n).map(|_| random(&mut s)).collect();
    let v: Vec<f64> = (0..n).map(|_| random(&mut s)).collect();
    let a: Vec<f64> = (0..n).map(|_| random(&mut s)).collect();
    let residual = |x: &[f64], v: &[f64], a: &[f64], model: &mut dyn ForceModel| {
        let mut out = vec![vec![0.0; n]; components];
        model
            .evaluate(&Kinematics { time: 0.3, x, v, a }, &mut out)
            .expect("evaluates");
        (0..n)
            .map(|i| out.iter().map(|c| c[i]).sum())
            .collect::<Vec<f64>>()
    };
    for which in 0..3 {
        let factors = TangentFactors {
            kx: (which == 0) as u8 as f64,
            kv: (which == 1) as u8 as f64,
            ka: (which == 2) as u8 as f64,
        };
        let mut tangent = DenseTangent::new(n);
        model
            .add_tangent(
                &Kinematics {
                    time: 0.3,
                    x: &x,
                    v: &v,
                    a: &a,
                },
                factors,
                &mut tangent,
            )
            .expect("tangent");
        let analytic = tangent.matrix().clone();
        let scale = analytic.iter().fold(0.0f64, |m, e| m.max(e.abs())).max(1.0);
        for j in 0..n {
            let h = 1e-6;
            let (mut p, mut m) = (
                [x.clone(), v.clone(), a.clone()],
                [x.clone(), v.clone(), a.clone()],
            );
            p[which][j] += h;
            m[which][j] -= h;
            let rp = residual(&p[0], &p[1], &p[2], model);
            let rm = residual(&m[0], &m[1], &m[2], model);
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                let an = analytic[(i, j)];
                assert!(
                    (fd - an).abs() <= 1e-7 * scale,
                    "{}: d r[{i}] / d {}[{j}]: analytic {an}, finite difference {fd}",
                    model.name(),
                    ["x", "v", "a"][which]
                );
                if an != 0.0 {
                    assert!(
                        pattern.neighbours(i).contains(&j),
                        "{}: entry ({i}, {j}) not declared",
                        model.name()
                    );
                }
            }
        }
    }
}

fn water_tank(a: f64, b: f64, h: f64) -> RectangularTank {
    RectangularTank {
        length_m: a,
        breadth_m: b,
        height_m: h * 1.5,
        liquid_depth_m: h,
        liquid_density_kg_m3: 1000.0,
    }
}

// ---------------------------------------------------------------- sloshing check values

#[test]
fn sloshing_check_values_of_physics_reference() {
    let tank = SloshingTank::new(
        "tank",
        water_tank(1.0, 0.5, 0.5),
        0.005,
        SloshingTruncation::ModeCount { modes: 3 },
    )
    .unwrap();
    let m = tank.modes(TankAxis::Length);
    let expect = |got: f64, want: f64, tol: f64, what: &str| {
        assert!((got - want).abs() <= tol, "{what}: {got} vs {want}");
    };
    expect(m[0].frequency_hz, 0.8462, 5e-5, "f1");
    expect(m[0].mass_fraction, 0.4733, 5e-5, "m1/M");
    expect(m[0].height_m, 0.2913, 5e-5, "H1");
    expect(m[1].frequency_hz, 1.5302, 5e-5, "f2");
    expect(m[1].mass_fraction, 0.0191, 5e-5, "m2/M");
    expect(m[2].frequency_hz, 1.9757, 5e-5, "f3");
    expect(m[2].mass_fraction, 0.0041, 5e-5, "m3/M");
    let big = sloshing_mode(5.0, 3.0, 1.0, 1, 9.81);
    expect(big.frequency_hz, 0.386, 5e-4, "a = 5 m, h = 3 m: f1");
    expect(big.mass_fraction, 0.411, 5e-4, "a = 5 m, h = 3 m: m1/M");
    // masses in kg and the rigid remainder
    let ml = tank.liquid_mass_kg();
    assert!((ml - 250.0).abs() < 1e-9);
    let sum: f64 = m.iter().map(|x| x.mass_kg).sum();
    assert!((tank.rigid_mass_kg(TankAxis::Length) - (ml - sum)).abs() < 1e-9);
    // the breadth axis uses b: same as a tank of length 0.5 m
    let b1 = tank.modes(TankAxis::Breadth)[0];
    let same = sloshing_mode(0.5, 0.5, ml, 1, 9.81);
    assert!((b1.frequency_hz - same.frequency_hz).abs() < 1e-12);
    assert!((b1.mass_kg - same.mass_kg).abs() < 1e-12);
    println!(
        "a=1,h=0.5: f1 {:.5} Hz m1/M {:.5} H1 {:.5} m; f2 {:.5} m2/M {:.5}; f3 {:.5} m3/M {:.5}; \
         a=5,h=3: f1 {:.4} m1/M {:.4}",
        m[0].frequency_hz,
        m[0].mass_fraction,
        m[0].height_m,
        m[1].frequency_hz,
        m[1].mass_fraction,
        m[2].frequency_hz,
        m[2].mass_fraction,
        big.frequency_hz,
        big.mass_fraction
    );
}

#[test]
fn sloshing_mass_fraction_depends_on_depth_ratio_only_and_sums_to_the_liquid_when_shallow() {
    for n in 1..=5 {
        let small = sloshing_mode(1.0, 0.3, 10.0, n, 9.81);
        let large = sloshing_mode(7.0, 2.1, 5000.0, n, 3.0);
        assert!(
            (small.mass_fraction - large.mass_fraction).abs() < 1e-14,
            "mode {n}: {} vs {}",
            small.mass_fraction,
            large.mass_fraction
        );
        // the height scales with the depth
        assert!((large.height_m / 2.1 - small.height_m / 0.3).abs() < 1e-14);
    }
    // Σ_{n ≤ 50} m_n/M as h/a → 0; the tail beyond 50 modes of the shallow limit
    // 8/(π²(2n−1)²) is below 8/(π² · 2 · 99) = 0.0041
    let mut previous_missing = 1.0;
    for ratio in [1.0, 0.3, 0.1, 0.01, 1e-4] {
        let sum: f64 = (1..=50)
            .map(|n| sloshing_mode(1.0, ratio, 1.0, n, 9.81).mass_fraction)
            .sum();
        let missing = 1.0 - sum;
        println!("h/a = {ratio}: Σ m_n/M (50 modes) = {sum:.6}");
        assert!(missing > 0.0 && missing < previous_missing);
        previous_missing = missing;
    }
    assert!(previous_missing < 0.0042, "missing {previous_missing}");
}

#[test]
fn truncation_at_the_whipping_frequency_is_reported() {
    // length 1 m: f1 = 0.846, f2 = 1.530 Hz; breadth 0.5 m: f1 = 1.247 Hz
    let at_1hz = SloshingTank::new(
        "tank_fwd",
        water_tank(1.0, 0.5, 0.5),
        0.005,
        SloshingTruncation::AtOrBelowFrequency { frequency_hz: 1.0 },
    )
    .unwrap();
    assert_eq!(at_1hz.modes(TankAxis::Length).len(), 1);
    assert_eq!(at_1hz.modes(TankAxis::Breadth).len(), 0);
    let notes = at_1hz.notes().join("\n");
    assert!(notes.contains("1 mode(s) kept"), "{notes}");
    assert!(notes.contains("no mode kept"), "{notes}");
    assert!(notes.contains("at or below 1.0000 Hz"), "{notes}");
    // exactly at f1: kept ("at or below")
    let f1 = sloshing_mode(1.0, 0.5, 1.0, 1, 9.81).frequency_hz;
    let at_f1 = SloshingTank::new(
        "t",
        water_tank(1.0, 0.5, 0.5),
        0.005,
        SloshingTruncation::AtOrBelowFrequency { frequency_hz: f1 },
    )
    .unwrap();
    assert_eq!(at_f1.modes(TankAxis::Length).len(), 1);
    let at_2hz = SloshingTank::new(
        "t",
        water_tank(1.0, 0.5, 0.5),
        0.005,
        SloshingTruncation::AtOrBelowFrequency { frequency_hz: 2.0 },
    )
    .unwrap();
    assert_eq!(at_2hz.modes(TankAxis::Length).len(), 3);
    assert_eq!(at_2hz.modes(TankAxis::Breadth).len(), 1);
    // the device carries the notes, DOF names say which tank axis and mode
    let device = at_2hz
        .on_hull(&TankMount {
            node: 1,
            hull_node_count: 3,
            bottom_centre_arm_m: [0.0, 0.0, -1.0],
            heading_rad: 0.0,
            section_radius_m: 3.0,
        })
        .unwrap();
    assert_eq!(
        device.own_dof_names(),
        [
            "length_mode1",
            "length_mode2",
            "length_mode3",
            "breadth_mode1"
        ]
    );
    assert!(device.notes().iter().any(|n| n.contains("3 mode(s) kept")));
}

// ---------------------------------------------------------------- absorber

#[test]
fn den_hartog_design_values() {
    let d = TunedAbsorberDesign::for_modal_mass(100.0, 1000.0, 2.0).unwrap();
    assert!((d.mass_ratio - 0.1).abs() < 1e-15);
    assert!((d.frequency_ratio - 1.0 / 1.1).abs() < 1e-15);
    assert!((d.den_hartog_damping_ratio - (0.3f64 / (8.0 * 1.331)).sqrt()).abs() < 1e-15);
    assert!((d.fixed_point_amplification - 21f64.sqrt()).abs() < 1e-14);
    assert!((d.absorber_frequency_hz - 2.0 / 1.1).abs() < 1e-14);
    let omega_d = 2.0 * PI * 2.0 / 1.1;
    assert!((d.stiffness_n_per_m - 100.0 * omega_d * omega_d).abs() < 1e-9);
    assert!(
        (d.damping_n_s_per_m - 2.0 * d.den_hartog_damping_ratio * 100.0 * 2.0 * PI * 2.0).abs()
            < 1e-9
    );
    // the mode-shape route: a mass-normalised shape value φ = 1/√M gives modal mass M
    let e = TunedAbsorberDesign::for_mode_shape(100.0, 2.0, 1.0 / 1000f64.sqrt()).unwrap();
    assert!((e.primary_modal_mass_kg - 1000.0).abs() < 1e-9);
    assert!((e.mass_ratio - 0.1).abs() < 1e-12);
    // the library's frequency response passes through the fixed points for any damping
    for c in [
        0.1 * d.damping_n_s_per_m,
        d.damping_n_s_per_m,
        10.0 * d.damping_n_s_per_m,
    ] {
        for f in d.fixed_point_frequencies_hz() {
            let amp = d.primary_amplification(c, f);
            assert!((amp - 21f64.sqrt()).abs() < 1e-9, "{amp}");
        }
    }
    println!(
        "μ = 0.1: f_opt = {:.6}, ζ_opt = {:.6}, fixed points {:?} Hz at {:.6}",
        d.frequency_ratio,
        d.den_hartog_damping_ratio,
        d.fixed_point_frequencies_hz(),
        d.fixed_point_amplification
    );
}

/// Primary mass `M` on spring `K` (1 Hz) with an absorber on its DOF, under `F₀ sin ωt`.
/// Returns the time-domain steady-state amplitude of the primary over `F₀/K`.
fn absorber_rig_amplitude(
    design: &TunedAbsorberDesign,
    absorber_damping: f64,
    forcing_hz: f64,
) -> (f64, f64) {
    let (mass, stiffness, force) = (design.primary_modal_mass_kg, stiffness_of(design), 50.0);
    let absorber = SprungMass::new(
        "absorber",
        Attachment::dof(0),
        design.absorber_mass_kg,
        design.stiffness_n_per_m,
        absorber_damping,
    )
    .unwrap();
    let omega = 2.0 * PI * forcing_hz;
    let builder = SystemBuilder::new(vec!["primary".into()])
        .add(Box::new(PointMass::new("primary_mass", 0, mass)))
        .add(Box::new(GroundSpring::new("primary_spring", 0, stiffness)))
        .add(Box::new(PrescribedLoad::new("load", 0, move |t| {
            force * (omega * t).sin()
        })))
        .add(Box::new(absorber.device().unwrap()));
    let period = 1.0 / forcing_hz;
    let dt = period / 200.0;
    let periods = 120;
    let (_, trace, _) = run(builder, dt, periods * 200, None);
    let window = 20 * 200;
    let start = trace.t.len() - window;
    let x: Vec<f64> = trace.x[start..].iter().map(|x| x[0]).collect();
    let (re, im) = fit_harmonic(&trace.t[start..], &x, omega);
    let amp = re.hypot(im) / (force / stiffness);
    // the same fit one window earlier: how settled the steady state is
    let x: Vec<f64> = trace.x[start - window..start]
        .iter()
        .map(|x| x[0])
        .collect();
    let (re0, im0) = fit_harmonic(&trace.t[start - window..start], &x, omega);
    let earlier = re0.hypot(im0) / (force / stiffness);
    (amp, earlier)
}

fn stiffness_of(design: &TunedAbsorberDesign) -> f64 {
    let omega = 2.0 * PI * design.primary_frequency_hz;
    design.primary_modal_mass_kg * omega * omega
}

/// The 2-DOF frequency response, solved here by hand: `|X| K / F₀`.
fn absorber_analytic(design: &TunedAbsorberDesign, c: f64, forcing_hz: f64) -> f64 {
    let w = 2.0 * PI * forcing_hz;
    let (mp, kp) = (design.primary_modal_mass_kg, stiffness_of(design));
    let (m, k) = (design.absorber_mass_kg, design.stiffness_n_per_m);
    let mount = C::new(k, w * c);
    let a11 = C::new(kp - w * w * mp, 0.0) + mount;
    let a22 = mount - C::new(w * w * m, 0.0);
    let det = a11 * a22 - mount * mount;
    (a22 / det).abs() * kp
}

#[test]
fn absorber_fixed_points_in_the_time_domain() {
    let design = TunedAbsorberDesign::for_modal_mass(100.0, 1000.0, 1.0).unwrap();
    let fixed = design.fixed_point_amplification;
    let omega = 2.0 * PI;
    // two dampings far apart (Den Hartog c/(2 m_d Ω) = 0.1 and 0.4): same height at P and Q
    for zeta in [0.1, 0.4] {
        let c = 2.0 * zeta * design.absorber_mass_kg * omega;
        for f in design.fixed_point_frequencies_hz() {
            let (amp, earlier) = absorber_rig_amplitude(&design, c, f);
            println!(
                "ζ = {zeta}: at {f:.5} Hz |X|/x_st = {amp:.5} (fixed point {fixed:.5}, analytic \
                 {:.5}, one window earlier {earlier:.5})",
                absorber_analytic(&design, c, f)
            );
            assert!((amp - fixed).abs() < 3e-3 * fixed, "{amp} vs {fixed}");
        }
        // and the whole response away from the fixed points follows the analytic one
        for f in [0.7, 0.95, 1.3] {
            let (amp, _) = absorber_rig_amplitude(&design, c, f);
            let exact = absorber_analytic(&design, c, f);
            let library = design.primary_amplification(c, f);
            println!("ζ = {zeta}: at {f} Hz |X|/x_st = {amp:.5}, analytic {exact:.5}");
            assert!((amp - exact).abs() < 3e-3 * exact, "{amp} vs {exact}");
            assert!((library - exact).abs() < 1e-9 * exact);
        }
    }
}

#[test]
fn absorber_optimal_tuning_gives_two_equal_peaks() {
    let design = TunedAbsorberDesign::for_modal_mass(100.0, 1000.0, 1.0).unwrap();
    let c = design.damping_n_s_per_m;
    // locate the two peaks of the analytic response
    let scan: Vec<(f64, f64)> = (0..6000)
        .map(|i| {
            let f = 0.6 + i as f64 * 1e-4;
            (f, absorber_analytic(&design, c, f))
        })
        .collect();
    let peaks: Vec<(f64, f64)> = scan
        .windows(3)
        .filter(|w| w[1].1 > w[0].1 && w[1].1 > w[2].1)
        .map(|w| w[1])
        .collect();
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    let measured: Vec<f64> = peaks
        .iter()
        .map(|&(f, exact)| {
            let (amp, _) = absorber_rig_amplitude(&design, c, f);
            println!("optimal: peak at {f:.4} Hz |X|/x_st = {amp:.5} (analytic {exact:.5})");
            assert!((amp - exact).abs() < 2e-3 * exact);
            amp
        })
        .collect();
    let difference = (measured[0] - measured[1]).abs() / measured[0].max(measured[1]);
    println!(
        "optimal: peaks differ by {:.3} %, fixed points {:.5}",
        100.0 * difference,
        design.fixed_point_amplification
    );
    assert!(difference < 3e-3, "{difference}");
    // both peaks just above the fixed-point height
    for m in measured {
        assert!(
            m > design.fixed_point_amplification * 0.998
                && m < design.fixed_point_amplification * 1.01
        );
    }
    // a damping 1.1× the optimum (the absorber's own damping ratio taken for Den Hartog's)
    // no longer gives equal peaks: the tuning is what makes them equal
    let off = 1.1 * c;
    let off_peaks: Vec<f64> = (0..6000)
        .map(|i| absorber_analytic(&design, off, 0.6 + i as f64 * 1e-4))
        .collect::<Vec<_>>()
        .windows(3)
        .filter(|w| w[1] > w[0] && w[1] > w[2])
        .map(|w| w[1])
        .collect();
    assert_eq!(off_peaks.len(), 2);
    assert!((off_peaks[0] - off_peaks[1]).abs() / off_peaks[0] > 5e-3);
}

// ---------------------------------------------------------------- tank on a rigid body

#[test]
fn tank_on_a_rigid_body_follows_the_mechanical_equivalent_steady_state() {
    let tank = SloshingTank::new(
        "tank",
        water_tank(1.0, 0.5, 0.5),
        0.02,
        SloshingTruncation::ModeCount { modes: 3 },
    )
    .unwrap();
    let body_mass = 250.0;
    let total = body_mass + tank.liquid_mass_kg();
    let stiffness = total * (2.0 * PI * 1.1f64).powi(2);
    let dashpot = 2.0 * 0.02 * (stiffness * total).sqrt();
    let force = 100.0;
    let modes = tank.modes(TankAxis::Length).to_vec();
    let m0 = tank.rigid_mass_kg(TankAxis::Length);
    let zeta = tank.damping_ratio;
    for forcing_hz in [0.6, 0.8, 1.0, 1.3] {
        let w = 2.0 * PI * forcing_hz;
        let device = tank.on_dof(0, TankAxis::Length).unwrap();
        let builder = SystemBuilder::new(vec!["body".into()])
            .add(Box::new(PointMass::new("body_mass", 0, body_mass)))
            .add(Box::new(GroundSpring::new("body_spring", 0, stiffness)))
            .add(Box::new(GroundDashpot::new("body_dashpot", 0, dashpot)))
            .add(Box::new(PrescribedLoad::new("load", 0, move |t| {
                force * (w * t).sin()
            })))
            .add(Box::new(device));
        let dt = 0.005;
        let steps = (110.0 / dt) as usize;
        let (_, trace, _) = run(builder, dt, steps, None);
        // analytic: body dynamic stiffness with each sloshing mass condensed
        let mut d = C::new(stiffness - w * w * (body_mass + m0), w * dashpot);
        let mut mounts = Vec::new();
        for m in &modes {
            let mount = C::new(
                m.mass_kg * m.angular_frequency_rad_s.powi(2),
                w * 2.0 * zeta * m.mass_kg * m.angular_frequency_rad_s,
            );
            let free = mount - C::new(w * w * m.mass_kg, 0.0);
            d = d + mount * C::new(-w * w * m.mass_kg, 0.0) / free;
            mounts.push((mount, free));
        }
        // load F₀ sin ωt = Re[−i F₀ e^{iωt}]
        let x = C::new(0.0, -force) / d;
        let window = (10.0 / dt) as usize;
        let start = trace.t.len() - window;
        let fit = |dof: usize| {
            let y: Vec<f64> = trace.x[start..].iter().map(|x| x[dof]).collect();
            let (re, im) = fit_harmonic(&trace.t[start..], &y, w);
            C::new(re, im)
        };
        let got = fit(0);
        println!(
            "{forcing_hz} Hz: body |X| = {:.6e} m (analytic {:.6e}), phase {:.5} ({:.5}) rad",
            got.abs(),
            x.abs(),
            got.arg(),
            x.arg()
        );
        assert!((got.abs() - x.abs()).abs() < 3e-3 * x.abs());
        assert!((got - x).abs() < 5e-3 * x.abs());
        for (n, (mount, free)) in mounts.iter().enumerate() {
            let z = *mount * x / *free;
            let got = fit(1 + n);
            println!(
                "    mode {}: |z| = {:.6e} m (analytic {:.6e})",
                n + 1,
                got.abs(),
                z.abs()
            );
            assert!(
                (got - z).abs() < 5e-3 * z.abs(),
                "mode {}: {got:?} vs {z:?}",
                n + 1
            );
        }
    }
}

// ---------------------------------------------------------------- modal substructure

#[test]
fn complete_modal_substructure_reproduces_the_explicit_two_mass_structure() {
    // a two-mass chain on the primary: k1 from the primary to m1, k2 from m1 to m2,
    // stiffness-proportional dashpots c = α k (classical damping: ζ_n = α ω_n / 2)
    let (m1, m2, k1, k2, alpha): (f64, f64, f64, f64, f64) = (200.0, 100.0, 4.0e5, 1.5e5, 2.0e-3);
    // fixed-base modes: m1 m2 λ² − (m1 k2 + m2 (k1 + k2)) λ + k1 k2 = 0
    let (qa, qb, qc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    let mut modes = Vec::new();
    for lambda in [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)] {
        let phi = [k2, k1 + k2 - lambda * m1];
        let gamma = m1 * phi[0] + m2 * phi[1];
        let norm = m1 * phi[0] * phi[0] + m2 * phi[1] * phi[1];
        let omega = lambda.sqrt();
        modes.push(FixedBaseMode {
            frequency_hz: omega / (2.0 * PI),
            damping_ratio: alpha * omega / 2.0,
            effective_mass_kg: gamma * gamma / norm,
        });
    }
    let sum: f64 = modes.iter().map(|m| m.effective_mass_kg).sum();
    assert!((sum - (m1 + m2)).abs() < 1e-9 * (m1 + m2), "Σ m_n = {sum}");
    let primary = |builder: SystemBuilder| {
        builder
            .add(Box::new(PointMass::new("primary_mass", 0, 1000.0)))
            .add(Box::new(GroundSpring::new("primary_spring", 0, 4.0e6)))
            .add(Box::new(PrescribedLoad::half_sine("pulse", 0, 2.0e4, 0.02)))
    };
    let lower = SprungMass::new("lower", Attachment::dof(0), m1, k1, alpha * k1).unwrap();
    // the upper mass sits on the lower mass' own DOF (global DOF 1)
    let upper = SprungMass::new("upper", Attachment::dof(1), m2, k2, alpha * k2).unwrap();
    let explicit = primary(SystemBuilder::new(vec!["primary".into()]))
        .add(Box::new(lower.device().unwrap()))
        .add(Box::new(upper.device().unwrap()));
    let modal = ModalSubstructure::new("structure", Attachment::dof(0), m1 + m2, modes).unwrap();
    let device = modal.device().unwrap();
    assert!(device.carried_masses().is_empty(), "complete: no residual");
    let reduced = primary(SystemBuilder::new(vec!["primary".into()])).add(Box::new(device));
    let dt = 2e-4;
    let (a, ta, ra) = run(explicit, dt, 3000, None);
    let (b, tb, rb) = run(reduced, dt, 3000, None);
    let peak = ta.x.iter().fold(0.0f64, |m, x| m.max(x[0].abs()));
    let worst =
        ta.x.iter()
            .zip(&tb.x)
            .fold(0.0f64, |m, (x, y)| m.max((x[0] - y[0]).abs()));
    println!(
        "explicit vs modal: peak primary {peak:.6e} m, largest difference {worst:.3e} m; \
         dissipated {:.9e} J vs {:.9e} J",
        ra.energy.dissipated_j, rb.energy.dissipated_j
    );
    assert!(worst < 1e-8 * peak);
    assert!(
        (ra.energy.dissipated_j - rb.energy.dissipated_j).abs() < 1e-7 * ra.energy.dissipated_j
    );
    assert!(ra.energy.dissipated_j > 0.0);
    drop((a, b));
}

#[test]
fn modal_substructure_residual_mass_rides_rigidly() {
    let s = ModalSubstructure::new(
        "deck",
        Attachment::dof(0),
        1000.0,
        vec![FixedBaseMode {
            frequency_hz: 10.0,
            damping_ratio: 0.02,
            effective_mass_kg: 600.0,
        }],
    )
    .unwrap();
    assert!((s.residual_mass_kg() - 400.0).abs() < 1e-12);
    let mut d = s.device().unwrap();
    d.bind(DofBinding {
        first_own_dof: 1,
        total_dofs: 2,
    });
    let mut mass = DenseTangent::new(2);
    let x = [0.0; 2];
    d.add_tangent(
        &Kinematics {
            time: 0.0,
            x: &x,
            v: &x,
            a: &x,
        },
        TangentFactors {
            kx: 0.0,
            kv: 0.0,
            ka: 1.0,
        },
        &mut mass,
    )
    .unwrap();
    assert_eq!(mass.matrix()[(0, 0)], 400.0);
    assert_eq!(mass.matrix()[(1, 1)], 600.0);
    let k = 600.0 * (2.0 * PI * 10.0f64).powi(2);
    let mut stiff = DenseTangent::new(2);
    d.add_tangent(
        &Kinematics {
            time: 0.0,
            x: &x,
            v: &x,
            a: &x,
        },
        TangentFactors {
            kx: 1.0,
            kv: 0.0,
            ka: 0.0,
        },
        &mut stiff,
    )
    .unwrap();
    assert!((stiff.matrix()[(0, 1)] + k).abs() < 1e-9 * k);
}

// ---------------------------------------------------------------- tangents

#[test]
fn every_tangent_matches_finite_differences() {
    let nodes = 3;
    let primary = nodes * 6;
    let arm = [0.3, -0.7, 1.1];
    let at = Attachment::hull_point(1, nodes, [0.2, 1.0, -0.5], arm).unwrap();
    let mut sprung = SprungMass::from_frequency("sprung", at.clone(), 120.0, 7.0, 0.05)
        .unwrap()
        .device()
        .unwrap();
    check_tangents(&mut sprung, primary, 1);
    let mut modal = ModalSubstructure::new(
        "modal",
        Attachment::hull_point(2, nodes, [1.0, 0.0, 0.0], [0.0, 0.9, -0.4]).unwrap(),
        900.0,
        vec![
            FixedBaseMode {
                frequency_hz: 5.0,
                damping_ratio: 0.03,
                effective_mass_kg: 500.0,
            },
            FixedBaseMode {
                frequency_hz: 17.0,
                damping_ratio: 0.01,
                effective_mass_kg: 200.0,
            },
        ],
    )
    .unwrap()
    .device()
    .unwrap();
    check_tangents(&mut modal, primary, 2);
    let tank = SloshingTank::new(
        "tank",
        water_tank(1.2, 0.8, 0.6),
        0.01,
        SloshingTruncation::ModeCount { modes: 2 },
    )
    .unwrap();
    let mut on_hull = tank
        .on_hull(&TankMount {
            node: 0,
            hull_node_count: nodes,
            bottom_centre_arm_m: [0.4, 0.5, -1.5],
            heading_rad: 0.4,
            section_radius_m: 3.0,
        })
        .unwrap();
    assert_eq!(on_hull.own_dof_names().len(), 4);
    check_tangents(&mut on_hull, primary, 3);
    let mut on_dof = tank.on_dof(4, TankAxis::Breadth).unwrap();
    check_tangents(&mut on_dof, primary, 4);
    let mut mixed = SprungMass::new(
        "mixed",
        Attachment::from_terms([(2, 0.5), (7, -1.5), (2, 0.25)]).unwrap(),
        3.0,
        40.0,
        0.7,
    )
    .unwrap()
    .device()
    .unwrap();
    check_tangents(&mut mixed, primary, 5);
}

#[test]
fn a_rigid_tank_is_a_point_mass_at_the_liquid_centroid() {
    // no sloshing mode kept: the liquid rides rigidly; its mass matrix on the node's six DOF is
    // that of a point mass M at r (x_p = u + θ × r): M [[I, −[r]×], [[r]×, −[r]×²]]
    let tank = SloshingTank::new(
        "tank",
        water_tank(1.2, 0.8, 0.6),
        0.01,
        SloshingTruncation::ModeCount { modes: 0 },
    )
    .unwrap();
    let bottom = [0.4, 0.5, -1.5];
    let mut d = tank
        .on_hull(&TankMount {
            node: 0,
            hull_node_count: 1,
            bottom_centre_arm_m: bottom,
            heading_rad: 0.7,
            section_radius_m: 3.0,
        })
        .unwrap();
    assert!(d.own_dof_names().is_empty());
    d.bind(DofBinding {
        first_own_dof: 6,
        total_dofs: 6,
    });
    let zero = [0.0; 6];
    let mut t = DenseTangent::new(6);
    d.add_tangent(
        &Kinematics {
            time: 0.0,
            x: &zero,
            v: &zero,
            a: &zero,
        },
        TangentFactors {
            kx: 0.0,
            kv: 0.0,
            ka: 1.0,
        },
        &mut t,
    )
    .unwrap();
    let m = tank.liquid_mass_kg();
    let r = [bottom[0], bottom[1], bottom[2] + 0.3];
    let skew = [[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]];
    let mut expected = [[0.0; 6]; 6];
    for i in 0..3 {
        expected[i][i] = m;
        for j in 0..3 {
            expected[i][3 + j] = -m * skew[i][j];
            expected[3 + i][j] = m * skew[i][j];
            let mut s2 = 0.0;
            for k in 0..3 {
                s2 += skew[i][k] * skew[k][j];
            }
            expected[3 + i][3 + j] = -m * s2;
        }
    }
    for i in 0..6 {
        for j in 0..6 {
            assert!(
                (t.matrix()[(i, j)] - expected[i][j]).abs() < 1e-9 * m,
                "({i}, {j}): {} vs {}",
                t.matrix()[(i, j)],
                expected[i][j]
            );
        }
    }
    assert!((tank.rigid_height_m(TankAxis::Length) - 0.3).abs() < 1e-12);
}

// ---------------------------------------------------------------- energy

/// Per device: its name and, per oscillator, (own global DOF, dashpot N·s/m).
type Dashpots = Vec<(String, Vec<(usize, f64)>)>;

/// A spring–mass primary with a sprung mass, a modal substructure and a tank on its DOF.
fn primary_with_devices(damping_scale: f64) -> (SystemBuilder, Dashpots) {
    let sprung = SprungMass::from_frequency(
        "sprung",
        Attachment::dof(0),
        80.0,
        1.3,
        0.05 * damping_scale,
    )
    .unwrap();
    let modal = ModalSubstructure::new(
        "modal",
        Attachment::dof(0),
        300.0,
        vec![
            FixedBaseMode {
                frequency_hz: 0.9,
                damping_ratio: 0.04 * damping_scale,
                effective_mass_kg: 150.0,
            },
            FixedBaseMode {
                frequency_hz: 2.6,
                damping_ratio: 0.02 * damping_scale,
                effective_mass_kg: 80.0,
            },
        ],
    )
    .unwrap();
    let tank = SloshingTank::new(
        "tank",
        water_tank(1.0, 0.5, 0.5),
        0.03 * damping_scale,
        SloshingTruncation::ModeCount { modes: 2 },
    )
    .unwrap();
    let devices = [
        sprung.device().unwrap(),
        modal.device().unwrap(),
        tank.on_dof(0, TankAxis::Length).unwrap(),
    ];
    // per device: (own DOF global index, dashpot) for the dissipation check
    let mut dashpots = Vec::new();
    let mut next = 1;
    let mut builder = SystemBuilder::new(vec!["primary".into()])
        .add(Box::new(PointMass::new("primary_mass", 0, 500.0)))
        .add(Box::new(GroundSpring::new(
            "primary_spring",
            0,
            500.0 * (2.0 * PI * 1.1f64).powi(2),
        )));
    for d in devices {
        let list: Vec<(usize, f64)> = d
            .oscillators()
            .iter()
            .enumerate()
            .map(|(k, o)| (next + k, o.damping_n_s_per_m))
            .collect();
        next += list.len();
        dashpots.push((d.name().to_string(), list));
        builder = builder.add(Box::new(d));
    }
    (builder, dashpots)
}

#[test]
fn undamped_devices_conserve_energy() {
    let (builder, _) = primary_with_devices(0.0);
    let mut x0 = vec![0.0; 6];
    x0[0] = 0.02;
    let (_, _, report) = run(builder, 0.01, 3000, Some(x0));
    let e = &report.energy;
    let total = e.kinetic_j + e.potential_j;
    println!(
        "undamped: initial {:.12e} J, final {:.12e} J, balance error {:.3e} (relative {:.3e})",
        e.initial_mechanical_j, total, e.balance_error_j, e.balance_error_relative
    );
    assert!(e.initial_mechanical_j > 0.0);
    assert!(e.balance_error_relative < 1e-10);
    assert!((total - e.initial_mechanical_j).abs() < 1e-10 * e.initial_mechanical_j);
    assert!(e.dissipated_j.abs() < 1e-10 * e.initial_mechanical_j);
}

#[test]
fn undamped_devices_with_offset_arms_on_a_rigid_section_conserve_energy() {
    // one hull node as a rigid body (masses and inertias on springs to ground), devices at arms
    let mut builder = SystemBuilder::new((0..6).map(|i| format!("node0/{i}")).collect());
    for i in 0..6 {
        let m = if i < 3 { 2000.0 } else { 900.0 };
        builder = builder
            .add(Box::new(PointMass::new(format!("mass{i}"), i, m)))
            .add(Box::new(GroundSpring::new(
                format!("spring{i}"),
                i,
                m * (2.0 * PI * (1.0 + 0.13 * i as f64)).powi(2),
            )));
    }
    let tank = SloshingTank::new(
        "tank",
        water_tank(1.2, 0.8, 0.6),
        0.0,
        SloshingTruncation::ModeCount { modes: 2 },
    )
    .unwrap();
    builder = builder
        .add(Box::new(
            tank.on_hull(&TankMount {
                node: 0,
                hull_node_count: 1,
                bottom_centre_arm_m: [0.4, 0.5, -1.5],
                heading_rad: 0.4,
                section_radius_m: 3.0,
            })
            .unwrap(),
        ))
        .add(Box::new(
            SprungMass::from_frequency(
                "sprung",
                Attachment::hull_point(0, 1, [0.3, -0.2, 1.0], [0.2, -1.1, 0.6]).unwrap(),
                150.0,
                1.7,
                0.0,
            )
            .unwrap()
            .device()
            .unwrap(),
        ));
    let system = builder.build().unwrap();
    let n = system.dimension();
    assert_eq!(n, 6 + 4 + 1);
    let mut x0 = vec![0.0; n];
    x0[1] = 0.01;
    x0[3] = 0.004;
    x0[5] = -0.003;
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        NewtonSettings::default(),
        0.01,
        x0,
        vec![0.0; n],
    )
    .unwrap();
    let report = analysis.run(2000, &mut whipsim::solver::NoObserver);
    assert_eq!(report.status, "completed");
    let e = &report.energy;
    println!(
        "rigid section with arms: initial {:.9e} J, balance error {:.3e} (relative {:.3e})",
        e.initial_mechanical_j, e.balance_error_j, e.balance_error_relative
    );
    assert!(e.balance_error_relative < 1e-10);
    // energy went into the devices and came back: their kinetic energy was not zero
    assert!(e.components.iter().any(|c| c.name == "tank/inertia"));
}

#[test]
fn dissipation_booked_to_each_device_equals_the_mechanical_energy_lost() {
    let (builder, dashpots) = primary_with_devices(1.0);
    let mut x0 = vec![0.0; 6];
    x0[0] = 0.02;
    let dt = 0.005;
    let (_, trace, report) = run(builder, dt, 8000, Some(x0));
    let e = &report.energy;
    let mechanical = e.kinetic_j + e.potential_j;
    let lost = e.initial_mechanical_j - mechanical;
    let booked: f64 = e
        .components
        .iter()
        .filter(|c| c.name.ends_with("/damper"))
        .map(|c| c.dissipated_j)
        .sum();
    println!(
        "damped: mechanical energy {:.9e} → {:.9e} J, lost {:.9e} J, booked to dampers {:.9e} J",
        e.initial_mechanical_j, mechanical, lost, booked
    );
    assert!(
        lost > 0.5 * e.initial_mechanical_j,
        "most of the energy is gone"
    );
    assert!((booked - lost).abs() < 1e-9 * e.initial_mechanical_j);
    assert!((e.dissipated_j - booked).abs() < 1e-12 * e.initial_mechanical_j);
    // per device, from the trajectory's velocities alone (not the ledger's forces): the dashpot
    // work c w Δx_rel over each step; for Newmark with γ = ½, Δx = Δt (v₀ + v₁)/2 exactly, so
    // the step's work is c Δt ((w₀ + w₁)/2)²; the trapezoid of the power c w² differs from it
    // only by O((ωΔt)²)
    for (name, list) in &dashpots {
        let relative = |v: &[f64]| -> Vec<f64> { list.iter().map(|&(z, _)| v[z] - v[0]).collect() };
        let mut previous = vec![0.0; list.len()]; // starts at rest
        let (mut discrete, mut trapezoid) = (0.0, 0.0);
        for v in &trace.v {
            let w = relative(v);
            for (k, &(_, c)) in list.iter().enumerate() {
                discrete += c * dt * (0.5 * (w[k] + previous[k])).powi(2);
                trapezoid += c * dt * 0.5 * (w[k] * w[k] + previous[k] * previous[k]);
            }
            previous = w;
        }
        let ledger = e
            .components
            .iter()
            .find(|c| c.name == format!("{name}/damper"))
            .unwrap()
            .dissipated_j;
        println!(
            "    {name}: booked {ledger:.9e} J, Σ c Δt w̄² = {discrete:.9e} J, ∫ c w² dt \
             (trapezoid) = {trapezoid:.6e} J"
        );
        assert!(ledger > 0.0);
        assert!((ledger - discrete).abs() < 1e-9 * ledger);
        assert!((ledger - trapezoid).abs() < 3e-3 * ledger);
    }
}

// ---------------------------------------------------------------- records

#[test]
fn scalars_and_dof_names_say_which_device() {
    let device = SprungMass::from_frequency("engine", Attachment::dof(0), 10.0, 2.0, 0.1)
        .unwrap()
        .device()
        .unwrap();
    let builder = SystemBuilder::new(vec!["primary".into()])
        .add(Box::new(PointMass::new("m", 0, 100.0)))
        .add(Box::new(GroundSpring::new("k", 0, 1.0e4)))
        .add(Box::new(device));
    let (analysis, trace, _) = run(builder, 0.01, 50, Some(vec![0.01, 0.0]));
    let system = &analysis.system;
    assert_eq!(system.dof_names(), ["primary", "engine/x"]);
    let info = &system.models()[2];
    assert_eq!(
        info.scalar_names,
        [
            "x/relative_displacement_m",
            "x/spring_force_n",
            "x/damper_force_n"
        ]
    );
    let names: Vec<&str> = info.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["inertia", "spring", "damper"]);
    let scalars = &system.scalar_values()[2];
    let last = trace.x.last().unwrap();
    let stretch = last[1] - last[0];
    assert!((scalars[0] - stretch).abs() < 1e-15);
    let k = 10.0 * (2.0 * PI * 2.0f64).powi(2);
    assert!((scalars[1] - k * stretch).abs() < 1e-12 * k);
    assert!(system
        .notes()
        .iter()
        .any(|n| n.starts_with("engine: sprung mass")));
}

// ---------------------------------------------------------------- refusals

fn field_of<T: std::fmt::Debug>(r: Result<T, whipsim::error::InvalidField>) -> String {
    let e = r.expect_err("refused");
    let message = e.to_string();
    assert!(message.contains('='), "{message}");
    e.path
}

#[test]
fn bad_input_is_refused_with_field_value_and_reason() {
    let ok = water_tank(1.0, 0.5, 0.5);
    let trunc = SloshingTruncation::ModeCount { modes: 1 };
    let mount = TankMount {
        node: 1,
        hull_node_count: 3,
        bottom_centre_arm_m: [0.0, 0.0, -0.8],
        heading_rad: 0.0,
        section_radius_m: 1.5,
    };
    let good = SloshingTank::new("t", ok, 0.005, trunc).unwrap();
    assert!(good.on_hull(&mount).is_ok());
    // does not fit inside the section
    let wide = SloshingTank::new("t", water_tank(1.0, 2.6, 0.5), 0.005, trunc).unwrap();
    let e = wide.on_hull(&mount).unwrap_err();
    assert_eq!(e.path, "bottom_centre_arm_m");
    assert!(e.to_string().contains("does not fit"), "{e}");
    // turned by 90°, the 1 m length is athwartships and the 0.5 m breadth along: a tank of
    // 2.6 m breadth along x fits again
    assert!(wide
        .on_hull(&TankMount {
            heading_rad: PI / 2.0,
            ..mount
        })
        .is_ok());
    let low = TankMount {
        bottom_centre_arm_m: [0.0, 0.0, -1.49],
        ..mount
    };
    assert_eq!(good.on_hull(&low).unwrap_err().path, "bottom_centre_arm_m");
    // liquid deeper than the tank
    let deep = RectangularTank {
        liquid_depth_m: 1.0,
        height_m: 0.8,
        ..ok
    };
    let e = SloshingTank::new("t", deep, 0.005, trunc).unwrap_err();
    assert_eq!(e.path, "liquid_depth_m");
    assert!(e.to_string().contains("deeper than the tank"), "{e}");
    // zero or negative mass and dimensions
    for (tank, field) in [
        (
            RectangularTank {
                liquid_density_kg_m3: 0.0,
                ..ok
            },
            "liquid_density_kg_m3",
        ),
        (
            RectangularTank {
                length_m: -1.0,
                ..ok
            },
            "length_m",
        ),
        (
            RectangularTank {
                breadth_m: 0.0,
                ..ok
            },
            "breadth_m",
        ),
        (
            RectangularTank {
                liquid_depth_m: 0.0,
                ..ok
            },
            "liquid_depth_m",
        ),
        (
            RectangularTank {
                height_m: f64::NAN,
                ..ok
            },
            "height_m",
        ),
    ] {
        assert_eq!(field_of(SloshingTank::new("t", tank, 0.005, trunc)), field);
    }
    assert_eq!(
        field_of(SloshingTank::new("t", ok, -0.01, trunc)),
        "damping_ratio"
    );
    assert_eq!(
        field_of(SloshingTank::new(
            "t",
            ok,
            0.005,
            SloshingTruncation::AtOrBelowFrequency { frequency_hz: 0.0 }
        )),
        "truncation.frequency_hz"
    );
    // a node that does not exist
    let e = good.on_hull(&TankMount { node: 3, ..mount }).unwrap_err();
    assert_eq!(e.path, "node");
    assert_eq!(
        field_of(Attachment::hull_point(5, 3, [0.0, 0.0, 1.0], [0.0; 3])),
        "node"
    );
    assert_eq!(
        field_of(Attachment::hull_point(0, 3, [0.0; 3], [0.0; 3])),
        "direction"
    );
    // sprung masses and modal substructures
    assert_eq!(
        field_of(SprungMass::new("s", Attachment::dof(0), -1.0, 1.0, 0.0)),
        "mass_kg"
    );
    assert_eq!(
        field_of(SprungMass::new("s", Attachment::dof(0), 1.0, 0.0, 0.0)),
        "stiffness_n_per_m"
    );
    assert_eq!(
        field_of(SprungMass::new("s", Attachment::dof(0), 1.0, 1.0, -2.0)),
        "damping_n_s_per_m"
    );
    let mode = |m: f64| FixedBaseMode {
        frequency_hz: 5.0,
        damping_ratio: 0.02,
        effective_mass_kg: m,
    };
    let e = ModalSubstructure::new(
        "deck",
        Attachment::dof(0),
        100.0,
        vec![mode(70.0), mode(40.0)],
    )
    .unwrap_err();
    assert_eq!(e.path, "modes[].effective_mass_kg");
    assert!(e.to_string().contains("exceed the total mass"), "{e}");
    assert!(ModalSubstructure::new(
        "deck",
        Attachment::dof(0),
        110.0,
        vec![mode(70.0), mode(40.0)]
    )
    .is_ok());
    // absorbers
    assert_eq!(
        field_of(TunedAbsorberDesign::for_mode_shape(10.0, 2.0, 0.0)),
        "mode_shape_value"
    );
    assert_eq!(
        field_of(TunedAbsorberDesign::for_modal_mass(0.0, 2.0, 1.0)),
        "absorber_mass_kg"
    );
    // a device attached beyond the system is refused when the analysis starts
    let stray = SprungMass::new("stray", Attachment::dof(9), 1.0, 1.0, 0.0).unwrap();
    let system = SystemBuilder::new(vec!["p".into()])
        .add(Box::new(PointMass::new("m", 0, 1.0)))
        .add(Box::new(stray.device().unwrap()))
        .build()
        .unwrap();
    let started = Analysis::new(
        system,
        NewmarkParameters::default(),
        NewtonSettings::default(),
        0.01,
        vec![0.0; 2],
        vec![0.0; 2],
    );
    let message = started.err().expect("refused").to_string();
    assert!(
        message.contains("stray") && message.contains("DOF 9"),
        "{message}"
    );
}

// ---------------------------------------------------------------- configuration

#[test]
fn configuration_builds_every_device_kind() {
    let text = r#"
        [[sprung_masses]]
        name = "engine"
        node = 1
        arm_m = [0.0, 0.0, -1.0]
        mass_kg = 2000.0
        frequency_hz = 8.0
        damping_ratio = 0.05

        [[modal_structures]]
        name = "deck"
        node = 2
        direction = [0.0, 1.0, 0.0]
        total_mass_kg = 5000.0
        modes = [{ frequency_hz = 12.0, effective_mass_kg = 3000.0 }]

        [[absorbers]]
        name = "absorber"
        node = 0
        mass_kg = 50.0
        mode = 1

        [[tanks]]
        name = "trim_tank"
        node = 1
        bottom_centre_arm_m = [0.0, 0.0, -2.0]
        length_m = 4.0
        breadth_m = 3.0
        height_m = 2.0
        liquid_depth_m = 1.2
    "#;
    let config: InternalConfig = toml::from_str(text).unwrap();
    // a mass-normalised vertical mode of a 3-node hull: w at node 0 is 0.01 /√kg
    let mut shape = vec![0.0; 18];
    shape[2] = 0.01;
    shape[8] = -0.004;
    shape[14] = 0.01;
    let modes = [HullModeSample {
        frequency_hz: 2.5,
        shape,
    }];
    let hull = HullContext {
        node_count: 3,
        section_radius_m: &[3.5, 3.5, 3.5],
        node_x_m: &[0.0, 35.0, 70.0],
        whipping_frequency_hz: Some(2.5),
        modes: &modes,
    };
    let devices = config.build(&hull).unwrap();
    let names: Vec<&str> = devices.iter().map(|d| d.name()).collect();
    assert_eq!(names, ["engine", "deck", "absorber", "trim_tank"]);
    let absorber: &InternalDevice = &devices[2];
    let o = &absorber.oscillators()[0];
    // modal mass 1/φ² = 10 000 kg, μ = 0.005
    let design = TunedAbsorberDesign::for_modal_mass(50.0, 1.0e4, 2.5).unwrap();
    assert!((o.stiffness_n_per_m - design.stiffness_n_per_m).abs() < 1e-9 * o.stiffness_n_per_m);
    assert!((o.damping_n_s_per_m - design.damping_n_s_per_m).abs() < 1e-9 * o.damping_n_s_per_m);
    // the tank kept the modes at or below 2.5 Hz along both axes
    let tank = &devices[3];
    assert!(tank
        .notes()
        .iter()
        .any(|n| n.contains("at or below 2.5000 Hz")));
    assert!(!tank.own_dof_names().is_empty());
    // without a whipping frequency the default truncation cannot be applied
    let e = config
        .build(&HullContext {
            whipping_frequency_hz: None,
            ..hull
        })
        .unwrap_err();
    assert_eq!(e.path, "tanks[0].truncation");
    // an absorber on a mode the hull did not supply
    let e = config
        .build(&HullContext { modes: &[], ..hull })
        .unwrap_err();
    assert_eq!(e.path, "absorbers[0].mode");
    // unknown fields are refused by the parser
    assert!(
        toml::from_str::<InternalConfig>("[[tanks]]\nname = \"t\"\nnode = 0\nlenght_m = 1.0")
            .is_err()
    );
}
