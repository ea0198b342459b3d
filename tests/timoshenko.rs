//! The default hull element against the analytic free–free Timoshenko beam (shear deformation
//! and rotary inertia): the frequency equation solved here by root finding on the 4 × 4
//! determinant of the homogeneous solution with the four free-end conditions (the form of
//! Huang 1961, J. Appl. Mech. 28, 579–584; also Traill-Nash & Collar 1953, Q. J. Mech. Appl.
//! Math. 6, 186–222), the convergence of the element with the mesh, and the size of what the
//! shear-only beam (no rotary inertia) misses.

// index loops read like the matrix algebra they implement
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;
use whipsim::hull::{BeamTheory, Hull, HullConfig, MassFormulation, UniformHull};
use whipsim::modal::ModeKind;
use whipsim::scenario::dry_modes;

/// A uniform thin steel tube R = 3.5 m, t = 35 mm (the `uniform_beam` study's section),
/// neutrally buoyant with its mass on the ring: i_p = m R², bending rotary inertia
/// i_r = i_p/2 (the default), κA = A/2.
#[derive(Debug, Clone, Copy)]
struct Tube {
    length_m: f64,
}

const E: f64 = 210.0e9;
const G: f64 = 80.8e9;
const AREA: f64 = 0.7697;
const I: f64 = 4.714;
const MASS: f64 = 39447.0;
const POLAR: f64 = 483225.75;

impl Tube {
    fn hull(&self, elements: usize, mass: MassFormulation) -> Hull {
        HullConfig {
            uniform: Some(UniformHull {
                length_m: self.length_m,
                elements,
                youngs_modulus_pa: E,
                shear_modulus_pa: G,
                area_m2: AREA,
                second_moment_y_m4: I,
                second_moment_z_m4: I,
                torsion_constant_m4: 2.0 * I,
                shear_area_y_m2: None,
                shear_area_z_m2: None,
                mass_per_length_kg_per_m: MASS,
                polar_inertia_per_length_kg_m: POLAR,
                rotary_inertia_y_per_length_kg_m: None,
                rotary_inertia_z_per_length_kg_m: None,
                outer_diameter_m: 7.0,
            }),
            beam_theory: BeamTheory::Timoshenko,
            mass,
            ..Default::default()
        }
        .build()
        .expect("the tube is valid")
    }

    /// FE vertical bending frequencies (2-, 3-, …-node), Hz.
    fn fe_vertical(&self, elements: usize, mass: MassFormulation, count: usize) -> Vec<f64> {
        let modes = dry_modes(&self.hull(elements, mass)).expect("modes");
        (0..count)
            .map(|n| {
                modes
                    .find(ModeKind::Vertical, n)
                    .unwrap_or_else(|| panic!("no vertical mode {n}"))
                    .frequency_hz
            })
            .collect()
    }

    /// The analytic free–free Timoshenko frequencies, Hz.
    fn analytic(&self, count: usize) -> Vec<f64> {
        timoshenko_free_free(
            E * I,
            G * AREA / 2.0,
            MASS,
            POLAR / 2.0,
            self.length_m,
            count,
        )
        .iter()
        .map(|w| w / (2.0 * PI))
        .collect()
    }
}

/// The free-end determinant of the uniform Timoshenko beam at ω (rad/s).
///
/// EI ψ'' + κGA (w' − ψ) + i_r ω² ψ = 0, κGA (w'' − ψ') + m ω² w = 0; with w ∝ e^{λx} the
/// characteristic equation is κGA·EI λ⁴ + ω²(κGA i_r + m EI) λ² + m ω² (i_r ω² − κGA) = 0,
/// roots λ² = α² > 0 and λ² = −β² < 0 below the cut-off ω_c = √(κGA/i_r), both negative
/// above it. Below: the homogeneous solution
/// w = C₁ cosh αx + C₂ sinh αx + C₃ cos βx + C₄ sin βx with ψ' = w'' + k w,
/// k = m ω²/κGA, and the free ends ψ' = 0 (no moment), w' − ψ = 0 (no shear) at x = 0, L.
fn free_end_determinant(ei: f64, kga: f64, m: f64, i_r: f64, l: f64, omega: f64) -> f64 {
    let w2 = omega * omega;
    let a4 = kga * ei;
    let a2 = w2 * (kga * i_r + m * ei);
    let a0 = m * w2 * (i_r * w2 - kga);
    let root = (a2 * a2 - 4.0 * a4 * a0).sqrt();
    let k = m * w2 / kga;
    // the two roots λ² = s: s > 0 gives cosh/sinh(αx), α = √s; s < 0 gives cos/sin(βx),
    // β = √−s (both roots are negative above the cut-off). For w = cosh αx, ψ = (s+k)/α sinh αx
    // and for w = cos βx, ψ = (k−β²)/β sin βx, so the moment EIψ' ∝ (s+k)·(cosh | cos) and
    // the shear κGA(w' − ψ) ∝ −k/α sinh | −k/β sin (and the same for the odd functions)
    let roots = [(-a2 + root) / (2.0 * a4), (-a2 - root) / (2.0 * a4)];
    let moment = |x: f64| {
        let mut row = [0.0; 4];
        for (r, &s) in roots.iter().enumerate() {
            let (even, odd) = if s > 0.0 {
                let a = s.sqrt();
                ((a * x).cosh(), (a * x).sinh())
            } else {
                let b = (-s).sqrt();
                ((b * x).cos(), (b * x).sin())
            };
            row[2 * r] = (s + k) * even;
            row[2 * r + 1] = (s + k) * odd;
        }
        row
    };
    let shear = |x: f64| {
        let mut row = [0.0; 4];
        for (r, &s) in roots.iter().enumerate() {
            if s > 0.0 {
                let a = s.sqrt();
                row[2 * r] = -k / a * (a * x).sinh();
                row[2 * r + 1] = -k / a * (a * x).cosh();
            } else {
                let b = (-s).sqrt();
                row[2 * r] = -k / b * (b * x).sin();
                row[2 * r + 1] = k / b * (b * x).cos();
            }
        }
        row
    };
    let mut a = [moment(0.0), shear(0.0), moment(l), shear(l)];
    // row scaling keeps the sign and makes the rows comparable
    for row in a.iter_mut() {
        let s = row.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        row.iter_mut().for_each(|v| *v /= s);
    }
    determinant(a)
}

/// Determinant of a 4 × 4 matrix by Gaussian elimination with partial pivoting.
fn determinant(mut a: [[f64; 4]; 4]) -> f64 {
    let mut det = 1.0;
    for c in 0..4 {
        let p = (c..4)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .expect("rows");
        if p != c {
            a.swap(p, c);
            det = -det;
        }
        det *= a[c][c];
        if a[c][c] == 0.0 {
            return 0.0;
        }
        for r in c + 1..4 {
            let f = a[r][c] / a[c][c];
            for j in c..4 {
                a[r][j] -= f * a[c][j];
            }
        }
    }
    det
}

/// The first `count` flexible free–free Timoshenko frequencies, rad/s: scan the determinant
/// for sign changes from a small fraction of the Euler–Bernoulli 2-node frequency, then bisect
/// to machine precision. Below and above the cut-off frequency √(κGA/i_r).
fn timoshenko_free_free(ei: f64, kga: f64, m: f64, i_r: f64, l: f64, count: usize) -> Vec<f64> {
    let omega_eb = 22.3733 * (ei / (m * l.powi(4))).sqrt();
    let cutoff = (kga / i_r).sqrt();
    let f = |w: f64| free_end_determinant(ei, kga, m, i_r, l, w);
    let step = omega_eb / 400.0;
    let mut roots = Vec::new();
    let mut lo = 0.05 * omega_eb;
    let mut f_lo = f(lo);
    while roots.len() < count {
        let hi = lo + step;
        let f_hi = f(hi);
        // at the cut-off one root λ² passes through zero and the determinant through a pole:
        // no frequency is taken from the interval around it
        let near_cutoff = (lo - 0.01 * cutoff..hi + 0.01 * cutoff).contains(&cutoff);
        if f_lo.signum() != f_hi.signum() && !near_cutoff {
            let (mut a, mut b, mut fa) = (lo, hi, f_lo);
            for _ in 0..200 {
                let c = 0.5 * (a + b);
                let fc = f(c);
                if fc.signum() == fa.signum() {
                    a = c;
                    fa = fc;
                } else {
                    b = c;
                }
                if b - a < 1e-15 * b {
                    break;
                }
            }
            roots.push(0.5 * (a + b));
        }
        lo = hi;
        f_lo = f_hi;
    }
    roots
}

/// The root finder itself: with shear and rotary inertia made negligible (κGA → ∞, i_r → 0)
/// the roots are the Euler–Bernoulli (β_nL)² = 22.3733, 61.6728, 120.9034 (physics.md §2).
#[test]
fn frequency_equation_recovers_euler_bernoulli() {
    let (l, ei, m) = (70.0f64, E * I, MASS);
    let roots = timoshenko_free_free(ei, 1e8 * G * AREA, m, 1e-8, l, 3);
    for (root, beta_l_squared) in roots.iter().zip([22.3733, 61.6728, 120.9034]) {
        let measured = root / (ei / (m * l.powi(4))).sqrt();
        println!("(βL)²: {measured:.5} vs {beta_l_squared}");
        assert!((measured / beta_l_squared - 1.0).abs() < 2e-6);
    }
}

/// The default element (Timoshenko stiffness, consistent mass with rotary inertia) on 19
/// elements against the analytic Timoshenko beam: close and from above (Rayleigh–Ritz); the
/// shear-only beam (consistent translational mass) is measurably high, most for the short beam.
#[test]
fn default_element_matches_the_analytic_timoshenko_beam() {
    for (length, tolerance) in [(70.0, 6e-3), (20.0, 7e-3)] {
        let tube = Tube { length_m: length };
        let exact = tube.analytic(3);
        let full = tube.fe_vertical(19, MassFormulation::Consistent, 3);
        let shear_only = tube.fe_vertical(19, MassFormulation::ConsistentTranslational, 3);
        for n in 0..3 {
            let error = full[n] / exact[n] - 1.0;
            let shear_only_error = shear_only[n] / exact[n] - 1.0;
            println!(
                "L = {length} m, {}-node: analytic {:.5} Hz, FE {:.5} Hz ({:+.2e}), shear-only {:.5} Hz ({:+.2} %)",
                n + 2,
                exact[n],
                full[n],
                error,
                shear_only[n],
                100.0 * shear_only_error
            );
            assert!(
                error > 0.0 && error < tolerance,
                "{length} m, mode {n}: {error}"
            );
            assert!(
                shear_only_error > 0.01,
                "{length} m, mode {n}: {shear_only_error}"
            );
        }
    }
}

/// Mesh convergence: the frequency error falls monotonically and from above (Rayleigh–Ritz),
/// at the observed order 2 of this element: its shear strain γ = w' − θ is constant in each
/// element (the interdependent interpolation makes it so), an O(h) strain error and so an O(h²)
/// eigenvalue error — not the O(h⁴) of the Hermitian Euler–Bernoulli element, whose curvature
/// is linear. The order is measured on the long and the short beam.
#[test]
fn default_element_converges_at_second_order() {
    for length in [70.0, 20.0] {
        let tube = Tube { length_m: length };
        let exact = tube.analytic(2);
        for n in 0..2 {
            let errors: Vec<f64> = [5, 10, 20, 40]
                .iter()
                .map(|&e| tube.fe_vertical(e, MassFormulation::Consistent, 2)[n] / exact[n] - 1.0)
                .collect();
            let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
            println!(
                "L = {length} m, {}-node: errors {:?} for 5, 10, 20, 40 elements, orders {orders:.2?}",
                n + 2,
                errors.iter().map(|e| format!("{e:.3e}")).collect::<Vec<_>>()
            );
            assert!(errors.iter().all(|&e| e > 0.0), "{errors:?}");
            let last = orders[orders.len() - 1];
            assert!(
                (last - 2.0).abs() < 0.15,
                "{length} m, mode {n}: order {last}"
            );
        }
    }
}
