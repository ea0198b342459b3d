//! Tests of the hydrodynamic strip model: tangents against finite differences, coefficients
//! against published values and hand calculations, the Morison inertia force, a free rigid body
//! following the flow, drag and radiation energy against analytic figures, refused input.

use std::f64::consts::PI;
use std::sync::Arc;

use whipsim::dof::{hull_dof, NodeDof, SparsityPattern};
use whipsim::flow::{FlowSample, IncidentFlow, StillWater, UniformOscillatingFlow};
use whipsim::force::point::{GroundSpring, PointMass};
use whipsim::force::{ForceModel, Kinematics, TangentFactors};
use whipsim::hydro::coefficients::{
    flow_regime, ittc57_friction, lamb_axial_added_mass, lewis_j_factor, separated_drag,
    stokes_wang_damping, stokes_wang_drag, stokes_wang_inertia, wake_amplification, FlowRegime,
    LEWIS_J2_TABLE,
};
use whipsim::hydro::radiation::submerged_cylinder_damping;
use whipsim::hydro::regime::DragLaw;
use whipsim::hydro::strip::ElementIntegrals;
use whipsim::hydro::{
    AddedMassConfig, DragConfig, HullSections, HydroConfig, HydroModel, MassDistribution,
    RadiationConfig,
};
use whipsim::linalg::DenseTangent;
use whipsim::solver::{
    Analysis, NewmarkParameters, NewtonSettings, Observer, ObserverError, StepEvent,
};
use whipsim::system::SystemBuilder;

const RHO: f64 = 1025.0;

/// A non-uniform, time-dependent test flow with exact gradients:
/// `u(p, t) = a sin(ωt + k·p) + S p cos(ωt)`.
#[derive(Debug, Clone, Copy)]
struct ShearWaveFlow {
    a: [f64; 3],
    k: [f64; 3],
    s: [[f64; 3]; 3],
    omega: f64,
}

impl ShearWaveFlow {
    fn example() -> Self {
        Self {
            a: [0.3, 0.8, -0.6],
            k: [0.21, -0.35, 0.27],
            s: [
                [0.05, -0.11, 0.07],
                [0.13, 0.04, -0.09],
                [-0.06, 0.12, 0.08],
            ],
            omega: 2.3,
        }
    }
}

impl IncidentFlow for ShearWaveFlow {
    fn sample(&self, p: [f64; 3], t: f64) -> FlowSample {
        let phase = self.omega * t + (0..3).map(|j| self.k[j] * p[j]).sum::<f64>();
        let (sp, cp) = phase.sin_cos();
        let (st, ct) = (self.omega * t).sin_cos();
        let mut out = FlowSample::default();
        for i in 0..3 {
            let sp_i: f64 = (0..3).map(|j| self.s[i][j] * p[j]).sum();
            out.velocity[i] = self.a[i] * sp + sp_i * ct;
            out.local_acceleration[i] = self.a[i] * self.omega * cp - sp_i * self.omega * st;
            for j in 0..3 {
                out.velocity_gradient[i][j] = self.a[i] * self.k[j] * cp + self.s[i][j] * ct;
                out.acceleration_gradient[i][j] =
                    -self.a[i] * self.omega * self.k[j] * sp - self.s[i][j] * self.omega * st;
            }
        }
        for i in 0..3 {
            out.convective_acceleration[i] = (0..3)
                .map(|j| out.velocity[j] * out.velocity_gradient[i][j])
                .sum();
        }
        out
    }
}

fn hull(n: usize, length: f64, depth: f64) -> HullSections {
    HullSections {
        node_x_m: (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect(),
        diameter_m: (0..n).map(|i| 1.0 + 0.3 * (i as f64 * 1.7).sin()).collect(),
        axis_depth_m: depth,
    }
}

fn uniform_hull(n: usize, length: f64, diameter: f64, depth: f64) -> HullSections {
    HullSections {
        node_x_m: (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect(),
        diameter_m: vec![diameter; n],
        axis_depth_m: depth,
    }
}

fn residual(model: &mut HydroModel, t: f64, x: &[f64], v: &[f64], a: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut out = vec![vec![0.0; n]; model.components().len()];
    model
        .evaluate(&Kinematics { time: t, x, v, a }, &mut out)
        .expect("evaluate");
    (0..n).map(|i| out.iter().map(|c| c[i]).sum()).collect()
}

/// Compares the analytic ∂r/∂x, ∂r/∂v, ∂r/∂a with central differences of `evaluate`; returns the
/// worst error relative to the largest entry of each matrix.
fn tangent_errors(model: &mut HydroModel, t: f64, x: &[f64], v: &[f64], a: &[f64]) -> [f64; 3] {
    let n = x.len();
    let mut pattern = SparsityPattern::new(n);
    model.declare_sparsity(&mut pattern);
    let factors = [
        TangentFactors {
            kx: 1.0,
            kv: 0.0,
            ka: 0.0,
        },
        TangentFactors {
            kx: 0.0,
            kv: 1.0,
            ka: 0.0,
        },
        TangentFactors {
            kx: 0.0,
            kv: 0.0,
            ka: 1.0,
        },
    ];
    let steps = [1e-6, 1e-7, 1e-4];
    let mut errors = [0.0; 3];
    for which in 0..3 {
        let mut tangent = DenseTangent::new(n);
        model
            .add_tangent(
                &Kinematics { time: t, x, v, a },
                factors[which],
                &mut tangent,
            )
            .expect("tangent");
        let analytic = tangent.matrix().clone();
        let h = steps[which];
        let mut scale = 0.0f64;
        let mut worst = 0.0f64;
        for j in 0..n {
            let (mut xp, mut vp, mut ap) = (x.to_vec(), v.to_vec(), a.to_vec());
            let (mut xm, mut vm, mut am) = (x.to_vec(), v.to_vec(), a.to_vec());
            match which {
                0 => {
                    xp[j] += h;
                    xm[j] -= h;
                }
                1 => {
                    vp[j] += h;
                    vm[j] -= h;
                }
                _ => {
                    ap[j] += h;
                    am[j] -= h;
                }
            }
            let rp = residual(model, t, &xp, &vp, &ap);
            let rm = residual(model, t, &xm, &vm, &am);
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                let an = analytic[(i, j)];
                scale = scale.max(fd.abs()).max(an.abs());
                worst = worst.max((fd - an).abs());
                if an != 0.0 || fd.abs() > 1e-9 * scale.max(1.0) {
                    assert!(
                        pattern.neighbours(i).contains(&j),
                        "entry ({i}, {j}) written but not declared"
                    );
                }
            }
        }
        assert!(
            scale > 0.0,
            "matrix {which} is identically zero: test cannot fail"
        );
        errors[which] = worst / scale;
    }
    errors
}

fn test_state(n_nodes: usize, seed: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = 6 * n_nodes;
    let x = (0..n)
        .map(|i| 0.02 * ((i as f64 + seed) * 0.37).sin())
        .collect();
    let v = (0..n)
        .map(|i| 0.4 * ((i as f64 + seed) * 0.71).cos())
        .collect();
    let a = (0..n)
        .map(|i| 1.3 * ((i as f64 + seed) * 0.53).sin())
        .collect();
    (x, v, a)
}

fn model_with(
    config: HydroConfig,
    sections: &HullSections,
    flow: Arc<dyn IncidentFlow>,
) -> HydroModel {
    HydroModel::new(&config, sections, flow).expect("valid model")
}

#[test]
fn tangents_match_finite_differences_in_a_non_uniform_flow() {
    let flow: Arc<dyn IncidentFlow> = Arc::new(ShearWaveFlow::example());
    let sections = hull(5, 12.0, 8.0);
    // the Froude–Krylov and axial-load switches too: off, their terms leave residual and tangent
    let switches = [(true, true), (false, true), (true, false)];
    for distribution in [MassDistribution::Consistent, MassDistribution::Lumped] {
        for (convective, (froude_krylov, axial_loads)) in [false, true]
            .into_iter()
            .flat_map(|c| switches.map(|s| (c, s)))
        {
            let config = HydroConfig {
                mass_distribution: distribution,
                convective_acceleration: convective,
                skin_friction_coefficient: Some(0.004),
                radiation: RadiationConfig::SubmergedCylinder {
                    reference_angular_frequency_rad_s: 1.2,
                },
                froude_krylov,
                axial_loads,
                ..Default::default()
            };
            let mut model = model_with(config, &sections, flow.clone());
            let (x, v, a) = test_state(5, 1.0);
            if !axial_loads {
                let r = residual(&mut model, 0.7, &x, &v, &a);
                for node in 0..5 {
                    assert_eq!(
                        r[hull_dof(node, NodeDof::U)],
                        0.0,
                        "axial load at node {node}"
                    );
                }
            }
            let errors = tangent_errors(&mut model, 0.7, &x, &v, &a);
            println!(
                "{distribution:?} convective={convective} FK={froude_krylov} axial={axial_loads}: ∂x {:.2e} ∂v {:.2e} ∂a {:.2e}",
                errors[0], errors[1], errors[2]
            );
            let limit = if convective { 1e-5 } else { 1e-6 };
            assert!(errors[0] < limit, "∂r/∂x: {:.3e}", errors[0]);
            assert!(errors[1] < 1e-6, "∂r/∂v: {:.3e}", errors[1]);
            assert!(errors[2] < 1e-9, "∂r/∂a: {:.3e}", errors[2]);
        }
    }
}

#[test]
fn tangents_match_finite_differences_at_zero_relative_velocity() {
    let flow = ShearWaveFlow::example();
    let sections = hull(4, 9.0, 6.0);
    let config = HydroConfig {
        skin_friction_coefficient: Some(0.004),
        ..Default::default()
    };
    let mut model = model_with(config, &sections, Arc::new(flow));
    let (x, mut v, a) = test_state(4, 2.0);
    let t = 0.4;
    // the hull moves exactly with the fluid at every strip: w = 0
    for i in 0..4 {
        let p = [
            sections.node_x_m[i] + x[6 * i],
            x[6 * i + 1],
            -sections.axis_depth_m + x[6 * i + 2],
        ];
        let u = flow.sample(p, t).velocity;
        v[6 * i..6 * i + 3].copy_from_slice(&u);
    }
    let errors = tangent_errors(&mut model, t, &x, &v, &a);
    println!(
        "w = 0: ∂x {:.2e} ∂v {:.2e} ∂a {:.2e}",
        errors[0], errors[1], errors[2]
    );
    assert!(
        errors[0] < 1e-6 && errors[1] < 1e-5 && errors[2] < 1e-9,
        "{errors:?}"
    );
    // the regularised drag tangent is q·ε on the diagonal, not zero
    let mut tangent = DenseTangent::new(24);
    model
        .add_tangent(
            &Kinematics {
                time: t,
                x: &x,
                v: &v,
                a: &a,
            },
            TangentFactors {
                kx: 0.0,
                kv: 1.0,
                ka: 0.0,
            },
            &mut tangent,
        )
        .expect("tangent");
    let q = 0.5 * RHO * sections.diameter_m[1] * 1.0 * 3.0;
    let expected = q * 1e-4;
    let got = tangent.matrix()[(hull_dof(1, NodeDof::V), hull_dof(1, NodeDof::V))];
    assert!(
        (got - expected).abs() < 1e-9 * expected,
        "{got} vs {expected}"
    );
}

#[test]
fn tangents_match_finite_differences_with_the_kc_rn_drag_law() {
    let flow: Arc<dyn IncidentFlow> = Arc::new(ShearWaveFlow::example());
    // small strips, long period: β = D²/(νT) ≈ 2000 → attached below KC = 1
    let mut sections = uniform_hull(4, 2.0, 0.1, 3.0);
    sections.diameter_m[2] = 0.12;
    for (amplitude_speed, expected_attached) in [(0.001, true), (1.0, false)] {
        let config = HydroConfig {
            drag: DragConfig::Oscillatory {
                reference_period_s: 4.0,
                steady_drag_coefficient: 0.65,
                attached_max_kc: 1.0,
                attached_max_beta: 1e4,
            },
            ..Default::default()
        };
        let mut model = model_with(config, &sections, flow.clone());
        // commit a state whose relative speed sets the regime
        let n = 24;
        let x = vec![0.0; n];
        let mut v = vec![0.0; n];
        let a = vec![0.0; n];
        for i in 0..4 {
            let p = [sections.node_x_m[i], 0.0, -3.0];
            let u = flow.sample(p, 0.0).velocity;
            v[6 * i + 1] = u[1] - amplitude_speed;
            v[6 * i + 2] = u[2];
        }
        model.commit(&Kinematics {
            time: 0.0,
            x: &x,
            v: &v,
            a: &a,
        });
        let attached = matches!(model.regimes()[0].law, DragLaw::Linear { .. });
        assert_eq!(attached, expected_attached, "{:?}", model.regimes()[0]);
        let (x, v, a) = test_state(4, 3.0);
        let errors = tangent_errors(&mut model, 0.3, &x, &v, &a);
        println!(
            "attached={attached}: ∂x {:.2e} ∂v {:.2e} ∂a {:.2e}",
            errors[0], errors[1], errors[2]
        );
        assert!(
            errors[0] < 1e-6 && errors[1] < 1e-6 && errors[2] < 1e-9,
            "{errors:?}"
        );
    }
}

#[test]
fn stokes_wang_matches_a_hand_computed_point() {
    // β = 1000, KC = 0.5: πβ = 3141.593, (πβ)^-½ = 0.0178412, (πβ)^-1 = 3.18310e-4,
    // ¼(πβ)^-3/2 = 1.41977e-6: bracket 0.0181581; 3π³/(2·0.5) = 93.0188 → C_d = 1.68905
    let cd = stokes_wang_drag(0.5, 1000.0);
    assert!((cd - 1.68905).abs() < 2e-5, "C_d = {cd}");
    // C_m = 2 + 4·0.0178412 + 5.679e-6 = 2.07137
    let cm = stokes_wang_inertia(1000.0);
    assert!((cm - 2.07137).abs() < 1e-5, "C_m = {cm}");
    // the equivalent linear damping reproduces C_d through the Morison fit C_d = 3πc/(4ρDU_m)
    let (d, period, um) = (0.2, 2.0, 0.05);
    let beta = d * d / (1.19e-6 * period);
    let kc = um * period / d;
    let c = stokes_wang_damping(RHO, d, period, beta);
    let cd_fit = 3.0 * PI * c / (4.0 * RHO * d * um);
    assert!((cd_fit / stokes_wang_drag(kc, beta) - 1.0).abs() < 1e-12);
}

#[test]
fn separated_drag_follows_dnv_and_the_regime_switch_is_where_documented() {
    // C_DS = 0.65: C_π = 1.5 − 0.024(12/0.65 − 10) = 1.296923
    let c_pi = 1.5 - 0.024 * (12.0 / 0.65 - 10.0);
    assert!((wake_amplification(12.0, 0.65) - c_pi).abs() < 1e-12);
    assert!((separated_drag(5.0, 0.65) - 0.388).abs() < 1e-9);
    assert!((separated_drag(0.5, 0.65) - 0.518).abs() < 1e-9);
    assert!((separated_drag(1.5, 0.65) - 0.65 * (c_pi - 1.0)).abs() < 1e-12);
    // continuous at the DNV branch points
    for kc in [0.75, 2.0, 12.0] {
        let below = wake_amplification(kc - 1e-9, 0.65);
        let above = wake_amplification(kc + 1e-9, 0.65);
        assert!((below - above).abs() < 1e-6, "ψ jumps at KC = {kc}");
    }
    // the boundary: attached iff KC < 1 and β < 1e4
    assert_eq!(flow_regime(0.99, 9999.0, 1.0, 1e4), FlowRegime::Attached);
    assert_eq!(flow_regime(1.0, 9999.0, 1.0, 1e4), FlowRegime::Separated);
    assert_eq!(flow_regime(0.1, 1.0e4, 1.0, 1e4), FlowRegime::Separated);
}

#[test]
fn regime_tracker_switches_from_attached_to_separated_with_the_relative_amplitude() {
    // D = 0.1 m, T = 4 s: β = 0.01/(1.19e-6·4) = 2100.8
    let sections = uniform_hull(2, 1.0, 0.1, 2.0);
    let config = HydroConfig {
        drag: DragConfig::Oscillatory {
            reference_period_s: 4.0,
            steady_drag_coefficient: 0.65,
            attached_max_kc: 1.0,
            attached_max_beta: 1e4,
        },
        ..Default::default()
    };
    let mut model = model_with(config, &sections, Arc::new(StillWater));
    let x = vec![0.0; 12];
    let a = vec![0.0; 12];
    // U_m = 0.02 m/s → KC = 0.8: attached, Stokes–Wang
    let mut v = vec![0.0; 12];
    v[1] = 0.02;
    v[7] = 0.02;
    model.commit(&Kinematics {
        time: 0.0,
        x: &x,
        v: &v,
        a: &a,
    });
    let r = model.regimes()[0];
    assert_eq!(r.regime, Some(FlowRegime::Attached));
    assert!((r.keulegan_carpenter - 0.8).abs() < 1e-12);
    assert!((r.beta - 0.01 / (1.19e-6 * 4.0)).abs() < 1e-6);
    assert!((r.drag_coefficient - stokes_wang_drag(0.8, r.beta)).abs() < 1e-12);
    // the recorded channels: speed, Rn, KC, C_d at the largest KC, attached fraction
    let names = model.scalar_names();
    let mut values = Vec::new();
    model.scalar_values(&mut values);
    assert_eq!(names.len(), values.len());
    assert_eq!(names[2], "keulegan_carpenter_max");
    assert!((values[0] - 0.02).abs() < 1e-15);
    assert!((values[1] - 0.02 * 0.1 / 1.19e-6).abs() < 1e-9);
    assert!((values[2] - 0.8).abs() < 1e-12 && values[4] == 1.0);
    // U_m = 0.05 m/s → KC = 2: separated, DNV C_d = 0.65(C_π − 1)
    v[1] = 0.05;
    model.commit(&Kinematics {
        time: 0.5,
        x: &x,
        v: &v,
        a: &a,
    });
    let r = model.regimes()[0];
    assert_eq!(r.regime, Some(FlowRegime::Separated));
    assert!((r.drag_coefficient - separated_drag(2.0, 0.65)).abs() < 1e-12);
    // the amplitude is the window maximum: a slower instant within the period keeps KC = 2
    v[1] = 0.0;
    model.commit(&Kinematics {
        time: 1.0,
        x: &x,
        v: &v,
        a: &a,
    });
    assert!((model.regimes()[0].keulegan_carpenter - 2.0).abs() < 1e-12);
    // … and it is forgotten after one period
    model.commit(&Kinematics {
        time: 5.0,
        x: &x,
        v: &v,
        a: &a,
    });
    assert_eq!(model.regimes()[0].keulegan_carpenter, 0.0);
    assert_eq!(model.regimes()[0].regime, Some(FlowRegime::Attached));
}

#[test]
fn lewis_j_factor_reproduces_the_table_and_interpolates() {
    for &(ratio, j) in LEWIS_J2_TABLE.iter() {
        assert!((lewis_j_factor(ratio).expect("in table") - j).abs() < 1e-12);
    }
    assert!((lewis_j_factor(10.5).expect("in table") - 0.865).abs() < 1e-12);
    assert!((lewis_j_factor(5.25).expect("in table") - 0.713).abs() < 1e-12);
    assert!(lewis_j_factor(4.9).is_err());
    assert!(lewis_j_factor(15.1).is_err());
    // in the model: L = 70 m, B = 7 m → C_a = 0.858
    let sections = uniform_hull(11, 70.0, 7.0, 30.0);
    let config = HydroConfig {
        added_mass: AddedMassConfig::Lewis3d {
            sectional_coefficient: 1.0,
        },
        ..Default::default()
    };
    let model = model_with(config, &sections, Arc::new(StillWater));
    assert!((model.added_mass_coefficient() - 0.858).abs() < 1e-12);
}

#[test]
fn axial_added_mass_and_friction_defaults_match_published_values() {
    // Lamb's k₁ for prolate spheroids (Lamb §373; e.g. Newman, Marine Hydrodynamics, fig. 4.8)
    for (ratio, k1) in [(5.0, 0.059), (8.0, 0.029), (10.0, 0.021)] {
        let got = lamb_axial_added_mass(ratio);
        assert!((got - k1).abs() < 0.0006, "L/D = {ratio}: {got}");
    }
    // ITTC-57 at Rn = 1e7: 0.075/25 = 0.003
    assert!((ittc57_friction(1e7) - 0.003).abs() < 1e-15);
    let sections = uniform_hull(11, 70.0, 7.0, 30.0);
    let model = model_with(HydroConfig::default(), &sections, Arc::new(StillWater));
    assert!((model.axial_added_mass_fraction() - lamb_axial_added_mass(10.0)).abs() < 1e-15);
    let rn: f64 = 70.0 / 1.19e-6;
    assert!((model.skin_friction_coefficient() - 0.075 / (rn.log10() - 2.0).powi(2)).abs() < 1e-15);
}

#[test]
fn fixed_strip_in_uniform_oscillating_flow_feels_morison_inertia_with_cm_2() {
    let omega = 1.7;
    let u0 = 0.8;
    let flow = UniformOscillatingFlow {
        amplitude: u0,
        angular_frequency: omega,
        direction: [0.0, 0.6, 0.8],
        density: RHO,
    };
    let (length, d) = (20.0, 1.5);
    let area = PI * d * d / 4.0;
    let t = 0.3;
    let du = u0 * omega * (omega * t).cos();
    for distribution in [MassDistribution::Consistent, MassDistribution::Lumped] {
        let sections = uniform_hull(5, length, d, 10.0);
        let config = HydroConfig {
            mass_distribution: distribution,
            drag: DragConfig::Off,
            ..Default::default()
        };
        let mut model = model_with(config, &sections, Arc::new(flow));
        let zero = vec![0.0; 30];
        let mut out = vec![vec![0.0; 30]; 6];
        model
            .evaluate(
                &Kinematics {
                    time: t,
                    x: &zero,
                    v: &zero,
                    a: &zero,
                },
                &mut out,
            )
            .expect("evaluate");
        for (dir, dof, e) in [(1, NodeDof::V, 0.6), (2, NodeDof::W, 0.8)] {
            let total: f64 = (0..5)
                .map(|i| out[1][hull_dof(i, dof)] + out[2][hull_dof(i, dof)])
                .sum();
            // resisting force = −ρA(1 + C_a) u̇ L, C_a = 1: C_m = 2
            let expected = -RHO * area * 2.0 * du * e * length;
            assert!(
                (total / expected - 1.0).abs() < 1e-12,
                "{distribution:?} dir {dir}: {total} vs {expected}"
            );
            if distribution == MassDistribution::Lumped {
                // per strip: ρA(1+C_a)u̇ ℓ
                let r = out[1][hull_dof(2, dof)] + out[2][hull_dof(2, dof)];
                let per_length = -r / 5.0;
                assert!((per_length / (RHO * area * 2.0 * du * e) - 1.0).abs() < 1e-12);
            }
        }
        // the Froude–Krylov part alone is ρA u̇ (the incident pressure gradient)
        let fk: f64 = (0..5).map(|i| out[1][hull_dof(i, NodeDof::V)]).sum();
        assert!((fk / (-RHO * area * du * 0.6 * length) - 1.0).abs() < 1e-12);
    }
}

/// Records the velocity and displacement of one DOF at every accepted step.
struct Probe {
    dof: usize,
    time: Vec<f64>,
    x: Vec<f64>,
    v: Vec<f64>,
}

impl Observer for Probe {
    fn on_step(&mut self, e: &StepEvent) -> Result<(), ObserverError> {
        self.time.push(e.time);
        self.x.push(e.x[self.dof]);
        self.v.push(e.v[self.dof]);
        Ok(())
    }
}

/// The mass of a one-element body in the x–y plane on (v₀, θz₀, v₁, θz₁), mass per length `m`
/// (kg/m) distributed like the hydrodynamic inertia (consistent or lumped).
struct BodyMass {
    dofs: [usize; 4],
    matrix: [[f64; 4]; 4],
}

impl BodyMass {
    fn new(distribution: MassDistribution, length: f64, m: f64) -> Self {
        let integrals = ElementIntegrals::new(distribution, length, m, m);
        Self {
            dofs: [
                hull_dof(0, NodeDof::V),
                hull_dof(0, NodeDof::ThetaZ),
                hull_dof(1, NodeDof::V),
                hull_dof(1, NodeDof::ThetaZ),
            ],
            matrix: integrals.mass,
        }
    }
}

impl ForceModel for BodyMass {
    fn name(&self) -> &str {
        "body"
    }
    fn declare_sparsity(&self, pattern: &mut SparsityPattern) {
        pattern.couple_all(&self.dofs);
    }
    fn components(&self) -> Vec<whipsim::force::ComponentSpec> {
        vec![whipsim::force::ComponentSpec::new(
            "inertia",
            whipsim::force::EnergyRole::Kinetic,
        )]
    }
    fn evaluate(
        &mut self,
        s: &Kinematics,
        out: &mut [Vec<f64>],
    ) -> Result<(), whipsim::force::ModelError> {
        for r in 0..4 {
            out[0][self.dofs[r]] = (0..4).map(|c| self.matrix[r][c] * s.a[self.dofs[c]]).sum();
        }
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn whipsim::linalg::TangentSink,
    ) -> Result<(), whipsim::force::ModelError> {
        let flat: Vec<f64> = self.matrix.iter().flatten().copied().collect();
        t.add_block(&self.dofs, &flat, f.ka);
        Ok(())
    }
    fn stored_energy(&self, s: &Kinematics, _c: usize) -> f64 {
        let mut e = 0.0;
        for r in 0..4 {
            for c in 0..4 {
                e += 0.5 * s.v[self.dofs[r]] * self.matrix[r][c] * s.v[self.dofs[c]];
            }
        }
        e
    }
}

fn dof_names(nodes: usize) -> Vec<String> {
    (0..nodes)
        .flat_map(|n| {
            NodeDof::ALL
                .iter()
                .map(move |d| format!("node{n}/{}", d.label()))
        })
        .collect()
}

#[test]
fn free_rigid_cylinder_follows_uniform_flow_with_the_added_mass_amplitude_ratio() {
    let (length, d, omega, u0) = (10.0, 1.0, 2.0 * PI * 0.5, 0.3);
    let area = PI * d * d / 4.0;
    let flow = UniformOscillatingFlow {
        amplitude: u0,
        angular_frequency: omega,
        direction: [0.0, 1.0, 0.0],
        density: RHO,
    };
    for distribution in [MassDistribution::Consistent, MassDistribution::Lumped] {
        for mass_ratio in [1.0, 2.0, 0.5] {
            let sections = uniform_hull(2, length, d, 10.0);
            let config = HydroConfig {
                mass_distribution: distribution,
                drag: DragConfig::Off,
                ..Default::default()
            };
            let hydro = model_with(config, &sections, Arc::new(flow));
            let mut builder = SystemBuilder::new(dof_names(2)).add(Box::new(hydro));
            // the body: m = mass_ratio·ρA per length in the x–y plane, distributed like the
            // strips' inertia (so a rigid translation loads no rotation)
            builder.push(Box::new(BodyMass::new(
                distribution,
                length,
                mass_ratio * RHO * area,
            )));
            for node in 0..2 {
                // every other DOF held (the lateral translation is free; θz carries no load)
                for dof in [
                    NodeDof::U,
                    NodeDof::W,
                    NodeDof::ThetaX,
                    NodeDof::ThetaY,
                    NodeDof::ThetaZ,
                ] {
                    let k = hull_dof(node, dof);
                    builder.push(Box::new(PointMass::new(format!("m{k}"), k, 1.0)));
                    builder.push(Box::new(GroundSpring::new(format!("k{k}"), k, 1e12)));
                }
            }
            let system = builder.build().expect("system");
            let period = 2.0 * PI / omega;
            let steps = 800;
            let dt = 2.0 * period / steps as f64;
            let mut analysis = Analysis::new(
                system,
                NewmarkParameters::default(),
                NewtonSettings::default(),
                dt,
                vec![0.0; 12],
                vec![0.0; 12],
            )
            .expect("analysis");
            let mut probe = Probe {
                dof: hull_dof(0, NodeDof::V),
                time: vec![],
                x: vec![],
                v: vec![],
            };
            let report = analysis.run(steps, &mut probe);
            assert_eq!(report.status, "completed", "{}", report.message);
            let expected_ratio = (1.0 + 1.0) / (mass_ratio + 1.0);
            // the body velocity is ratio × fluid velocity at every step (both start at rest)
            let worst = probe
                .time
                .iter()
                .zip(&probe.v)
                .map(|(t, v)| (v - expected_ratio * u0 * (omega * t).sin()).abs())
                .fold(0.0, f64::max);
            // displacement amplitude ratio over the run: fluid ξ = (U₀/ω)(1 − cos ωt)
            let body = probe.x.iter().cloned().fold(0.0, f64::max);
            let fluid = probe
                .time
                .iter()
                .map(|t| u0 / omega * (1.0 - (omega * t).cos()))
                .fold(0.0, f64::max);
            println!(
                "{distribution:?} m/ρA = {mass_ratio}: amplitude ratio {:.6} (expected {expected_ratio:.6}), max |v − ratio·u| {worst:.2e} m/s",
                body / fluid
            );
            // trapezoidal velocity update: error ≈ (ωΔt)²/12 · U₀ = 6e-6 m/s here
            assert!(worst < 5e-5 * u0, "velocity error {worst}");
            assert!((body / fluid / expected_ratio - 1.0).abs() < 1e-3);
        }
    }
}

/// A two-node cylinder on lateral springs in still water (see [`DecayRig`]); returns the analysis
/// after `cycles` periods and the period.
/// The free-decay rig: a cylinder of `length`, `diameter` (m) at `depth` (m) on springs tuned to
/// `omega` (rad/s), released from `x0` (m).
#[derive(Debug, Clone, Copy)]
struct DecayRig {
    length: f64,
    diameter: f64,
    depth: f64,
    omega: f64,
    x0: f64,
}

fn decay_run(
    config: HydroConfig,
    rig: DecayRig,
    cycles: f64,
    steps_per_cycle: usize,
) -> (Analysis, f64) {
    let DecayRig {
        length,
        diameter: d,
        depth,
        omega,
        x0,
    } = rig;
    let area = PI * d * d / 4.0;
    let sections = uniform_hull(2, length, d, depth);
    let hydro = model_with(config, &sections, Arc::new(StillWater));
    let ca = hydro.added_mass_coefficient();
    let mut builder = SystemBuilder::new(dof_names(2)).add(Box::new(hydro));
    for node in 0..2 {
        let v = hull_dof(node, NodeDof::V);
        let m = RHO * area * length / 2.0;
        builder.push(Box::new(PointMass::new(format!("body{node}"), v, m)));
        builder.push(Box::new(GroundSpring::new(
            format!("spring{node}"),
            v,
            (m + ca * m) * omega * omega,
        )));
        for dof in [
            NodeDof::U,
            NodeDof::W,
            NodeDof::ThetaX,
            NodeDof::ThetaY,
            NodeDof::ThetaZ,
        ] {
            let k = hull_dof(node, dof);
            builder.push(Box::new(PointMass::new(format!("m{k}"), k, 1.0)));
            builder.push(Box::new(GroundSpring::new(format!("k{k}"), k, 1e12)));
        }
    }
    let system = builder.build().expect("system");
    let period = 2.0 * PI / omega;
    let dt = period / steps_per_cycle as f64;
    let mut x = vec![0.0; 12];
    x[hull_dof(0, NodeDof::V)] = x0;
    x[hull_dof(1, NodeDof::V)] = x0;
    let newton = NewtonSettings {
        residual_tolerance: 1e-11,
        ..Default::default()
    };
    let mut analysis = Analysis::new(
        system,
        NewmarkParameters::default(),
        newton,
        dt,
        x,
        vec![0.0; 12],
    )
    .expect("analysis");
    let steps = (cycles * steps_per_cycle as f64).round() as usize;
    let report = analysis.run(steps, &mut whipsim::solver::NoObserver);
    assert_eq!(report.status, "completed", "{}", report.message);
    (analysis, period)
}

fn component(analysis: &Analysis, name: &str) -> whipsim::energy::ComponentEnergy {
    analysis
        .ledger
        .snapshot()
        .components
        .iter()
        .find(|c| c.name == name)
        .cloned()
        .unwrap_or_else(|| panic!("no component {name}"))
}

#[test]
fn drag_dissipates_the_equivalent_linearisation_energy_per_cycle() {
    // ½ρDC_d L ∫|ẋ|³ dt over a cycle of amplitude X = (4/3) ρ D C_d L ω² X³
    let (length, d, omega, x0, cd) = (10.0, 1.0, 2.0 * PI * 0.5, 0.005, 1.0);
    let config = HydroConfig {
        drag: DragConfig::Constant { coefficient: cd },
        ..Default::default()
    };
    let (analysis, _) = decay_run(
        config,
        DecayRig {
            length,
            diameter: d,
            depth: 10.0,
            omega,
            x0,
        },
        1.0,
        2000,
    );
    let snapshot = analysis.ledger.snapshot();
    let mech0 = snapshot.initial_mechanical_j;
    let mech1 = snapshot.kinetic_j + snapshot.potential_j;
    // amplitude from the mechanical energy ½ K X², K = Σ springs
    let area = PI * d * d / 4.0;
    let stiffness = 2.0 * RHO * area * length * omega * omega;
    let x1 = (2.0 * mech1 / stiffness).sqrt();
    let drag = component(&analysis, "hydro/drag");
    let expected =
        4.0 / 3.0 * RHO * d * cd * length * omega * omega * 0.5 * (x0.powi(3) + x1.powi(3));
    println!(
        "drag: booked {:.6e} J, equivalent linearisation {:.6e} J (ratio {:.5}); decay X {x0} → {x1:.6} m; balance error {:.2e} J",
        drag.dissipated_j,
        expected,
        drag.dissipated_j / expected,
        snapshot.balance_error_j
    );
    assert!((drag.dissipated_j / expected - 1.0).abs() < 0.01);
    // the ledger books it as dissipated by hydro/drag and balances
    assert!((mech0 - mech1 - drag.dissipated_j).abs() < 1e-6 * mech0);
    assert!(snapshot.balance_error_j.abs() < 1e-6 * mech0);
    assert!(component(&analysis, "hydro/radiation").dissipated_j.abs() < 1e-15);
    // the added mass is kinetic energy: ½ M_a v² is part of the kinetic total
    let added = component(&analysis, "hydro/added_mass");
    assert!(added.stored_j > 0.0);
}

#[test]
fn radiation_damping_matches_the_formula_vanishes_with_depth_and_is_booked() {
    // hand value: ρ = 1025, D = 2 m (a = 1), h = 3 m, ω = 2 rad/s, K = 4/9.81:
    // B = 4π²·1025·2·K²·e^(−2Kh) = 1165.20 N·s/m²
    let b = submerged_cylinder_damping(RHO, 2.0, 3.0, 2.0, 9.81);
    assert!((b - 1165.2025).abs() < 1e-3, "B = {b}");
    // Haskind (2-D, deep water): B = ω|X|²/(ρg²) with the Morison (C_m = 2) exciting force
    // per unit wave amplitude, X = 2ρπa²·ω²e^(−Kh): the model's own inertia coefficient
    let k = 4.0 / 9.81;
    let x = 2.0 * RHO * PI * 1.0 * 4.0 * (-k * 3.0f64).exp();
    let haskind = 2.0 * x * x / (RHO * 9.81 * 9.81);
    assert!((b / haskind - 1.0).abs() < 1e-12);
    // depth: e^(−2Kh)
    let deep = submerged_cylinder_damping(RHO, 2.0, 60.0, 2.0, 9.81);
    assert!(deep < 1e-20 * b, "B at 60 m = {deep}");

    // in the model: r = B ℓ ẋ on v and w
    let sections = uniform_hull(3, 8.0, 2.0, 3.0);
    let config = HydroConfig {
        drag: DragConfig::Off,
        radiation: RadiationConfig::SubmergedCylinder {
            reference_angular_frequency_rad_s: 2.0,
        },
        ..Default::default()
    };
    let mut model = model_with(config, &sections, Arc::new(StillWater));
    let zero = vec![0.0; 18];
    let mut v = vec![0.0; 18];
    v[hull_dof(1, NodeDof::W)] = 0.1;
    let mut out = vec![vec![0.0; 18]; 6];
    model
        .evaluate(
            &Kinematics {
                time: 0.0,
                x: &zero,
                v: &v,
                a: &zero,
            },
            &mut out,
        )
        .expect("evaluate");
    assert!((out[5][hull_dof(1, NodeDof::W)] - b * 4.0 * 0.1).abs() < 1e-9);

    // a free decay at ω = ω_r: energy decays as e^(−2ζωt), ζ = B/(2(m + m_a)ω)
    let config = HydroConfig {
        drag: DragConfig::Off,
        radiation: RadiationConfig::SubmergedCylinder {
            reference_angular_frequency_rad_s: 2.0,
        },
        ..Default::default()
    };
    let (analysis, period) = decay_run(
        config,
        DecayRig {
            length: 10.0,
            diameter: 2.0,
            depth: 3.0,
            omega: 2.0,
            x0: 0.01,
        },
        1.0,
        2000,
    );
    let s = analysis.ledger.snapshot();
    let zeta = b / (2.0 * 2.0 * RHO * PI * 2.0);
    let expected = s.initial_mechanical_j * (-2.0 * zeta * 2.0 * period).exp();
    let got = s.kinetic_j + s.potential_j;
    let rad = component(&analysis, "hydro/radiation");
    println!(
        "radiation: ζ = {zeta:.5}; energy after one cycle {got:.6e} J vs e^(−2ζωT) {expected:.6e} J (ratio {:.5}); booked {:.6e} J",
        got / expected,
        rad.dissipated_j
    );
    assert!((got / expected - 1.0).abs() < 5e-3);
    assert!(
        (s.initial_mechanical_j - got - rad.dissipated_j).abs() < 1e-6 * s.initial_mechanical_j
    );
}

#[test]
fn added_mass_matrix_equals_the_consistent_beam_mass_for_a_uniform_hull() {
    // C_a = 1, uniform: M_a = (ρA L_e/420)[156, 22L, 54, −13L; …] in x–y, 22L, 13L negated in x–z
    let (n, length, d) = (6, 25.0, 2.0);
    let sections = uniform_hull(n, length, d, 10.0);
    let model = model_with(HydroConfig::default(), &sections, Arc::new(StillWater));
    let m = model.added_mass_matrix(6 * n).expect("matrix");
    let le = length / (n - 1) as f64;
    let mu = RHO * PI * d * d / 4.0 * le / 420.0;
    let v = |i| hull_dof(i, NodeDof::V);
    let w = |i| hull_dof(i, NodeDof::W);
    let tz = |i| hull_dof(i, NodeDof::ThetaZ);
    let ty = |i| hull_dof(i, NodeDof::ThetaY);
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9 * b.abs().max(1.0);
    assert!(close(m[(v(2), v(2))], 2.0 * 156.0 * mu));
    assert!(close(m[(v(2), v(3))], 54.0 * mu));
    assert!(close(m[(v(2), tz(3))], -13.0 * le * mu));
    assert!(close(m[(v(0), tz(0))], 22.0 * le * mu));
    assert!(close(m[(tz(2), tz(2))], 2.0 * 4.0 * le * le * mu));
    assert!(close(m[(w(0), ty(0))], -22.0 * le * mu));
    assert!(close(m[(w(2), ty(3))], 13.0 * le * mu));
    assert!(close(m[(ty(2), ty(3))], -3.0 * le * le * mu));
    assert!(close(m[(w(4), w(4))], 2.0 * 156.0 * mu));
    assert!((&m - m.transpose()).abs().max() < 1e-9);
    // total lateral added mass ρAC_aL (rigid translation), as for the lumped variant
    let lumped = model_with(
        HydroConfig {
            mass_distribution: MassDistribution::Lumped,
            ..Default::default()
        },
        &sections,
        Arc::new(StillWater),
    );
    let ml = lumped.added_mass_matrix(6 * n).expect("matrix");
    let ones: Vec<f64> = (0..6 * n)
        .map(|k| if k % 6 == 1 { 1.0 } else { 0.0 })
        .collect();
    let ones = nalgebra::DVector::from_vec(ones);
    let total = RHO * PI * d * d / 4.0 * length;
    assert!(close((ones.transpose() * &m * &ones)[(0, 0)], total));
    assert!(close((ones.transpose() * &ml * &ones)[(0, 0)], total));
    assert!(close(ml[(v(0), v(0))], total / (2.0 * (n - 1) as f64)));
    // stored kinetic energy = ½ vᵀ M_a v
    let (x, vel, a) = test_state(n, 4.0);
    let vv = nalgebra::DVector::from_vec(vel.clone());
    let e = 0.5 * (vv.transpose() * &m * &vv)[(0, 0)];
    let stored = model.stored_energy(
        &Kinematics {
            time: 0.0,
            x: &x,
            v: &vel,
            a: &a,
        },
        0,
    );
    assert!(close(stored, e));
}

#[test]
fn bad_input_is_refused_with_field_value_and_reason() {
    let sections = uniform_hull(3, 10.0, 1.0, 5.0);
    let make =
        |config: HydroConfig, s: &HullSections| HydroModel::new(&config, s, Arc::new(StillWater));
    let err = make(
        HydroConfig {
            density_kg_m3: -1025.0,
            ..Default::default()
        },
        &sections,
    )
    .err()
    .expect("refused");
    assert_eq!(err.path, "density_kg_m3");
    assert_eq!(err.value, "-1025");
    println!("{err}");
    let err = make(
        HydroConfig {
            added_mass: AddedMassConfig::Constant { coefficient: -0.1 },
            ..Default::default()
        },
        &sections,
    )
    .err()
    .expect("refused");
    assert_eq!(err.path, "added_mass.coefficient");
    let mut bad = sections.clone();
    bad.diameter_m[1] = 0.0;
    let err = make(HydroConfig::default(), &bad).err().expect("refused");
    assert_eq!(err.path, "diameter_m[1]");
    let mut bad = sections.clone();
    bad.axis_depth_m = 0.4; // top of a 1 m hull above z = 0
    let err = make(HydroConfig::default(), &bad).err().expect("refused");
    assert_eq!(err.path, "axis_depth_m");
    println!("{err}");
    let mut bad = sections.clone();
    bad.axis_depth_m = -3.0;
    assert!(make(HydroConfig::default(), &bad).is_err());
    let mut bad = sections.clone();
    bad.node_x_m[2] = 1.0;
    assert_eq!(
        make(HydroConfig::default(), &bad)
            .err()
            .expect("refused")
            .path,
        "node_x_m[2]"
    );
    let err = make(
        HydroConfig {
            drag_regularisation_speed_m_s: 0.0,
            ..Default::default()
        },
        &sections,
    )
    .err()
    .expect("refused");
    assert_eq!(err.path, "drag_regularisation_speed_m_s");
    let err = make(
        HydroConfig {
            radiation: RadiationConfig::SubmergedCylinder {
                reference_angular_frequency_rad_s: -1.0,
            },
            ..Default::default()
        },
        &sections,
    )
    .err()
    .expect("refused");
    assert_eq!(err.path, "radiation.reference_angular_frequency_rad_s");
    // L/B outside the Lewis table
    let err = make(
        HydroConfig {
            added_mass: AddedMassConfig::Lewis3d {
                sectional_coefficient: 1.0,
            },
            ..Default::default()
        },
        &uniform_hull(3, 30.0, 1.0, 5.0),
    )
    .err()
    .expect("refused");
    assert_eq!(err.path, "added_mass");
    // unknown fields are refused by the deserializer
    let bad_json = r#"{"density_kg_m3": 1025.0, "densty": 1.0}"#;
    assert!(serde_json::from_str::<HydroConfig>(bad_json).is_err());
    let bad_json = r#"{"drag": {"model": "constant", "coefficient": 1.0, "cd": 2}}"#;
    assert!(serde_json::from_str::<HydroConfig>(bad_json).is_err());
    let good: HydroConfig = serde_json::from_str(
        r#"{"drag": {"model": "oscillatory", "reference_period_s": 0.4},
            "radiation": {"model": "submerged_cylinder", "reference_angular_frequency_rad_s": 15.0},
            "mass_distribution": "lumped"}"#,
    )
    .expect("valid json");
    assert_eq!(good.name, "hydro");
    assert!(
        matches!(good.drag, DragConfig::Oscillatory { steady_drag_coefficient, .. } if steady_drag_coefficient == 0.65)
    );
    // a hull that leaves the water during a run is refused by evaluate
    let mut model = make(HydroConfig::default(), &sections).expect("valid");
    let mut x = vec![0.0; 18];
    x[hull_dof(1, NodeDof::W)] = 4.6;
    let zero = vec![0.0; 18];
    let mut out = vec![vec![0.0; 18]; 6];
    assert!(model
        .evaluate(
            &Kinematics {
                time: 0.0,
                x: &x,
                v: &zero,
                a: &zero
            },
            &mut out
        )
        .is_err());
}

/// Free–free Euler–Bernoulli beam in the x–z plane on (w, θy) per node (physics.md §2
/// matrices), consistent mass; returns (K, M) on 2n DOF.
fn beam_xz(
    n: usize,
    length: f64,
    ei: f64,
    m: f64,
) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
    let le = length / (n - 1) as f64;
    let l = le;
    // (w, θy) = (w, −dw/dx): the (w, s = dw/dx) matrices with the s rows/columns negated
    let k_xy = [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
    ];
    let m_xy = [
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
    ];
    let sign = [1.0, -1.0, 1.0, -1.0];
    let mut k = nalgebra::DMatrix::zeros(2 * n, 2 * n);
    let mut mm = nalgebra::DMatrix::zeros(2 * n, 2 * n);
    for e in 0..n - 1 {
        let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
        for r in 0..4 {
            for c in 0..4 {
                k[(dofs[r], dofs[c])] += ei / l.powi(3) * sign[r] * sign[c] * k_xy[r][c];
                mm[(dofs[r], dofs[c])] += m * l / 420.0 * sign[r] * sign[c] * m_xy[r][c];
            }
        }
    }
    (k, mm)
}

/// Sorted natural frequencies (Hz) of K φ = ω² M φ, M symmetric positive definite.
fn frequencies(k: &nalgebra::DMatrix<f64>, m: &nalgebra::DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().expect("M positive definite").l();
    let l_inv = l.clone().try_inverse().expect("invertible");
    let a = &l_inv * k * l_inv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let mut w2: Vec<f64> = a.symmetric_eigen().eigenvalues.iter().copied().collect();
    w2.sort_by(|x, y| x.total_cmp(y));
    w2.iter().map(|x| x.max(0.0).sqrt() / (2.0 * PI)).collect()
}

#[test]
fn wet_bending_frequencies_of_a_uniform_hull_are_dry_over_root_two() {
    // physics.md §2: neutrally buoyant steel cylinder L = 70 m, R = 3.5 m, t = 35 mm, 19 elements
    let (n, length, radius, t): (usize, f64, f64, f64) = (20, 70.0, 3.5, 0.035);
    let ei = 210e9 * PI / 4.0 * (radius.powi(4) - (radius - t).powi(4));
    let m = RHO * PI * radius * radius;
    let (k, m_dry) = beam_xz(n, length, ei, m);
    let dry = frequencies(&k, &m_dry);
    // two rigid-body modes, then the bending modes against (β_n L)² √(EI/(mL⁴))
    assert!(dry[0] < 1e-3 && dry[1] < 1e-3, "{:?}", &dry[..2]);
    for (mode, beta_l) in [4.730041f64, 7.853205, 10.995608].iter().enumerate() {
        let analytic = beta_l * beta_l * (ei / (m * length.powi(4))).sqrt() / (2.0 * PI);
        assert!((dry[2 + mode] / analytic - 1.0).abs() < 1e-3, "mode {mode}");
    }
    let sections = uniform_hull(n, length, 2.0 * radius, 30.0);
    let pick: Vec<usize> = (0..n)
        .flat_map(|j| [hull_dof(j, NodeDof::W), hull_dof(j, NodeDof::ThetaY)])
        .collect();
    for distribution in [MassDistribution::Consistent, MassDistribution::Lumped] {
        let model = model_with(
            HydroConfig {
                mass_distribution: distribution,
                ..Default::default()
            },
            &sections,
            Arc::new(StillWater),
        );
        let full = model.added_mass_matrix(6 * n).expect("matrix");
        let added = nalgebra::DMatrix::from_fn(2 * n, 2 * n, |r, c| full[(pick[r], pick[c])]);
        let wet = frequencies(&k, &(&m_dry + &added));
        let ratios: Vec<f64> = (2..6).map(|i| wet[i] / dry[i] * 2f64.sqrt()).collect();
        println!(
            "{distribution:?}: dry f = {:.4} {:.4} {:.4} Hz, wet f = {:.4} {:.4} {:.4} Hz, √2·wet/dry − 1 = {:?}",
            dry[2], dry[3], dry[4], wet[2], wet[3], wet[4],
            ratios.iter().map(|r| format!("{:.2e}", r - 1.0)).collect::<Vec<_>>()
        );
        match distribution {
            MassDistribution::Consistent => {
                assert!(ratios.iter().all(|r| (r - 1.0).abs() < 1e-9), "{ratios:?}")
            }
            MassDistribution::Lumped => {
                assert!((ratios[0] - 1.0).abs() < 5e-3, "{ratios:?}")
            }
        }
    }
}
