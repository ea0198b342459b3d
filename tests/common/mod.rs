//! Helpers shared by the core acceptance tests (`tests/solver.rs`, `tests/hull.rs`,
//! `tests/damping.rs`, `tests/config.rs`): a recording observer, the finite-difference check of
//! analytic tangents, and the uniform validation beam.

// each test crate uses a different subset of the helpers
#![allow(dead_code)]

use whipsim::force::{DofBinding, ForceModel, Kinematics, TangentFactors};
use whipsim::hull::{BeamTheory, Hull, HullConfig, MassFormulation, UniformHull};
use whipsim::linalg::DenseTangent;
use whipsim::solver::{IterationEvent, Observer, ObserverError, StepEvent};

/// A reproducible pseudo-random number in [−½, ½) (64-bit LCG).
pub fn random(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
}

/// Records every accepted step (time, x, v, a, ledger totals) and every Newton iteration.
#[derive(Default)]
pub struct Trace {
    pub t: Vec<f64>,
    pub x: Vec<Vec<f64>>,
    pub v: Vec<Vec<f64>>,
    pub a: Vec<Vec<f64>>,
    pub kinetic: Vec<f64>,
    pub potential: Vec<f64>,
    pub dissipated: Vec<f64>,
    pub balance_error: Vec<f64>,
    /// (step, iteration, residual norm, tangent rebuilt)
    pub iterations: Vec<(usize, usize, f64, bool)>,
}

impl Observer for Trace {
    fn on_iteration(&mut self, e: &IterationEvent) -> Result<(), ObserverError> {
        self.iterations
            .push((e.step, e.iteration, e.residual_norm, e.tangent_rebuilt));
        Ok(())
    }
    fn on_step(&mut self, e: &StepEvent) -> Result<(), ObserverError> {
        self.t.push(e.time);
        self.x.push(e.x.to_vec());
        self.v.push(e.v.to_vec());
        self.a.push(e.a.to_vec());
        self.kinetic.push(e.energy.kinetic_j);
        self.potential.push(e.energy.potential_j);
        self.dissipated.push(e.energy.dissipated_j);
        self.balance_error.push(e.energy.balance_error_j);
        Ok(())
    }
}

/// The sum over components of a model's resisting force at a state.
pub fn total_force(model: &mut dyn ForceModel, state: &Kinematics, n: usize) -> Vec<f64> {
    let mut out = vec![vec![0.0; n]; model.components().len()];
    model
        .evaluate(state, &mut out)
        .expect("the model evaluates at the test state");
    let mut total = vec![0.0; n];
    for component in &out {
        for (t, f) in total.iter_mut().zip(component) {
            *t += f;
        }
    }
    total
}

/// Compares each analytic partial Jacobian (∂r/∂x, ∂r/∂v, ∂r/∂a: `add_tangent` into a
/// [`DenseTangent`] with factors (1,0,0), (0,1,0), (0,0,1)) with central differences of
/// `evaluate` at the state (`x`, `v`, `a`, `time`). `steps` are the difference steps for x, v and
/// a. Returns the largest error over the largest entry of the three Jacobians.
pub fn tangent_error(
    model: &mut dyn ForceModel,
    time: f64,
    x: &[f64],
    v: &[f64],
    a: &[f64],
    steps: [f64; 3],
) -> f64 {
    let n = x.len();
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
    let mut worst = 0.0f64;
    let mut largest = 0.0f64;
    for (which, f) in factors.iter().enumerate() {
        let state = Kinematics { time, x, v, a };
        let mut analytic = DenseTangent::new(n);
        model
            .add_tangent(&state, *f, &mut analytic)
            .expect("the model has a tangent at the test state");
        let h = steps[which];
        for j in 0..n {
            let mut plus = [x.to_vec(), v.to_vec(), a.to_vec()];
            let mut minus = [x.to_vec(), v.to_vec(), a.to_vec()];
            plus[which][j] += h;
            minus[which][j] -= h;
            let sp = Kinematics {
                time,
                x: &plus[0],
                v: &plus[1],
                a: &plus[2],
            };
            let rp = total_force(model, &sp, n);
            let sm = Kinematics {
                time,
                x: &minus[0],
                v: &minus[1],
                a: &minus[2],
            };
            let rm = total_force(model, &sm, n);
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                let exact = analytic.matrix()[(i, j)];
                worst = worst.max((fd - exact).abs());
                largest = largest.max(exact.abs()).max(fd.abs());
            }
        }
    }
    if largest > 0.0 {
        worst / largest
    } else {
        worst
    }
}

/// Binds a stand-alone model to a system of `n` DOF with no own DOF.
pub fn bind_alone(model: &mut dyn ForceModel, n: usize) {
    model.bind(DofBinding {
        first_own_dof: n,
        total_dofs: n,
    });
}

/// The uniform validation beam of `studies/uniform_beam.toml` (thin steel tube R = 3.5 m,
/// t = 35 mm, L = 70 m) with `elements` equal elements and the given shear areas.
pub fn uniform_beam(
    elements: usize,
    theory: BeamTheory,
    mass: MassFormulation,
    shear_area_m2: Option<f64>,
) -> Hull {
    uniform_beam_with_polar_inertia(elements, theory, mass, shear_area_m2, 483225.75)
}

/// [`uniform_beam`] with polar mass inertia per length `polar_inertia` (kg·m²/m; the tube's is
/// m R² = 483 225.75). The lumped mass matrix puts half of it on each bending rotation, so a
/// small value removes rotary inertia from the lumped beam.
pub fn uniform_beam_with_polar_inertia(
    elements: usize,
    theory: BeamTheory,
    mass: MassFormulation,
    shear_area_m2: Option<f64>,
    polar_inertia: f64,
) -> Hull {
    HullConfig {
        uniform: Some(UniformHull {
            length_m: 70.0,
            elements,
            youngs_modulus_pa: 210.0e9,
            shear_modulus_pa: 80.8e9,
            area_m2: 0.7697,
            second_moment_y_m4: 4.714,
            second_moment_z_m4: 4.714,
            torsion_constant_m4: 9.428,
            shear_area_y_m2: shear_area_m2,
            shear_area_z_m2: shear_area_m2,
            mass_per_length_kg_per_m: 39447.0,
            polar_inertia_per_length_kg_m: polar_inertia,
            rotary_inertia_y_per_length_kg_m: None,
            rotary_inertia_z_per_length_kg_m: None,
            outer_diameter_m: 7.0,
        }),
        beam_theory: theory,
        mass,
        ..Default::default()
    }
    .build()
    .expect("the uniform beam is valid")
}

/// ω_n of the free–free uniform Euler–Bernoulli beam of [`uniform_beam`]:
/// (β_nL)² √(EI/(mL⁴)), rad/s.
pub fn uniform_beam_omega(beta_l_squared: f64) -> f64 {
    let (e, i, m, l) = (210.0e9, 4.714, 39447.0, 70.0f64);
    beta_l_squared * (e * i / (m * l.powi(4))).sqrt()
}
