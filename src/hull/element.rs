//! The 3-D beam element (Przemieniecki): 2 nodes × 6 DOF, Euler–Bernoulli or Timoshenko
//! bending, consistent or lumped mass. Local axes coincide with the global ones (straight hull
//! along x), so no transformation is needed.
//!
//! The default consistent mass is that of the interdependent-interpolation element of
//! Friedman & Kosmatka (1993, "An improved two-node Timoshenko beam finite element",
//! Computers & Structures 47(3), 473–481): its shape functions solve the static homogeneous
//! Timoshenko equations exactly, so they depend on Φ = 12EI/(κGAL²), and the mass integrates
//! both the translational inertia ∫ m N_wᵀN_w and the bending rotary inertia ∫ i_r N_θᵀN_θ.
//! Φ = 0 gives the Hermitian-cubic mass plus the Rayleigh-beam rotary matrix (Przemieniecki
//! 1968, §11.5).
//!
//! Local DOF order: `[u₁ v₁ w₁ θx₁ θy₁ θz₁ u₂ v₂ w₂ θx₂ θy₂ θz₂]`. Bending in x–y uses
//! (v, θz) with θz = dv/dx; bending in x–z uses (w, θy) with θy = −dw/dx, so the coupling
//! terms change sign there.

use super::station::Station;

/// Bending theory.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BeamTheory {
    /// No shear deformation.
    EulerBernoulli,
    /// Shear deformation through Φ = 12EI/(G A_s L²) with A_s the effective shear area (κA).
    /// Default: recommended for hulls, whose shear flexibility lowers the higher modes.
    #[default]
    Timoshenko,
}

/// Mass matrix formulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MassFormulation {
    /// Consistent mass of the interdependent-interpolation element (Friedman & Kosmatka 1993):
    /// translational and bending rotary inertia, both with the Φ-dependent shape functions of
    /// the chosen theory. Default: with Timoshenko stiffness this is the full Timoshenko beam
    /// (shear deformation and rotary inertia).
    #[default]
    Consistent,
    /// Hermitian-cubic translational mass only, no rotary inertia in bending, whatever the
    /// theory: the shear-only Timoshenko beam (the default before issue 10), or the pure
    /// Euler–Bernoulli beam.
    ConsistentTranslational,
    /// mL/2 per node on u, v, w; i_p L/2 on θx; the sections' rotary inertia i_y L/2 on θy and
    /// i_z L/2 on θz, so the matrix stays definite.
    Lumped,
}

/// Number of DOF of one element.
pub const ELEMENT_DOFS: usize = 12;

/// One beam element's stiffness and mass, row-major 12 × 12.
#[derive(Debug, Clone)]
pub struct BeamElement {
    /// Length, m.
    pub length: f64,
    /// Section properties (mean of the end stations).
    pub section: Station,
    /// Stiffness matrix, N/m, N, N·m (row-major).
    pub stiffness: [f64; ELEMENT_DOFS * ELEMENT_DOFS],
    /// Mass matrix, kg, kg·m, kg·m² (row-major).
    pub mass: [f64; ELEMENT_DOFS * ELEMENT_DOFS],
}

fn put(m: &mut [f64; 144], i: usize, j: usize, value: f64) {
    m[i * 12 + j] = value;
    m[j * 12 + i] = value;
}

/// The consistent bending mass of the interdependent-interpolation Timoshenko element
/// (Friedman & Kosmatka 1993, eq. 22–23), DOF (w₁, θ₁, w₂, θ₂) with θ = dw/dx in the
/// Euler–Bernoulli limit: translational part m L/(1+Φ)² × (…) plus rotary part
/// i_r/((1+Φ)² L) × (…). `m` kg/m, `i_r` kg·m²/m, `l` m; Φ = 12EI/(κGAL²).
pub fn bending_mass(m: f64, i_r: f64, l: f64, phi: f64) -> [[f64; 4]; 4] {
    let p = phi;
    let p2 = phi * phi;
    let d = (1.0 + p) * (1.0 + p);
    let t = m * l / d;
    let t11 = t * (13.0 / 35.0 + 7.0 * p / 10.0 + p2 / 3.0);
    let t12 = t * l * (11.0 / 210.0 + 11.0 * p / 120.0 + p2 / 24.0);
    let t13 = t * (9.0 / 70.0 + 3.0 * p / 10.0 + p2 / 6.0);
    let t14 = -t * l * (13.0 / 420.0 + 3.0 * p / 40.0 + p2 / 24.0);
    let t22 = t * l * l * (1.0 / 105.0 + p / 60.0 + p2 / 120.0);
    let t24 = -t * l * l * (1.0 / 140.0 + p / 60.0 + p2 / 120.0);
    let r = i_r / (d * l);
    let r11 = r * 6.0 / 5.0;
    let r12 = r * l * (1.0 / 10.0 - p / 2.0);
    let r22 = r * l * l * (2.0 / 15.0 + p / 6.0 + p2 / 3.0);
    let r24 = r * l * l * (-1.0 / 30.0 - p / 6.0 + p2 / 6.0);
    let m11 = t11 + r11;
    let m12 = t12 + r12;
    let m13 = t13 - r11;
    let m14 = t14 + r12;
    let m22 = t22 + r22;
    let m23 = -t14 - r12;
    let m24 = t24 + r24;
    [
        [m11, m12, m13, m14],
        [m12, m22, m23, m24],
        [m13, m23, m11, -m12],
        [m14, m24, -m12, m22],
    ]
}

impl BeamElement {
    /// Builds the element between two stations.
    pub fn new(a: &Station, b: &Station, theory: BeamTheory, mass: MassFormulation) -> Self {
        let length = b.x_m - a.x_m;
        let s = Station::mean(a, b);
        let l = length;
        let mut k = [0.0; 144];
        // axial and torsion
        let ea = s.youngs_modulus_pa * s.area_m2 / l;
        put(&mut k, 0, 0, ea);
        put(&mut k, 6, 6, ea);
        put(&mut k, 0, 6, -ea);
        let gj = s.shear_modulus_pa * s.torsion_constant_m4 / l;
        put(&mut k, 3, 3, gj);
        put(&mut k, 9, 9, gj);
        put(&mut k, 3, 9, -gj);
        let (phi_y, phi_z) = match theory {
            BeamTheory::EulerBernoulli => (0.0, 0.0),
            BeamTheory::Timoshenko => (
                12.0 * s.youngs_modulus_pa * s.second_moment_z_m4
                    / (s.shear_modulus_pa * s.shear_area_y() * l * l),
                12.0 * s.youngs_modulus_pa * s.second_moment_y_m4
                    / (s.shear_modulus_pa * s.shear_area_z() * l * l),
            ),
        };
        // x–y bending: (v, θz) = local (1, 5, 7, 11)
        let c = s.youngs_modulus_pa * s.second_moment_z_m4 / (l * l * l * (1.0 + phi_y));
        put(&mut k, 1, 1, 12.0 * c);
        put(&mut k, 1, 5, 6.0 * l * c);
        put(&mut k, 1, 7, -12.0 * c);
        put(&mut k, 1, 11, 6.0 * l * c);
        put(&mut k, 5, 5, (4.0 + phi_y) * l * l * c);
        put(&mut k, 5, 7, -6.0 * l * c);
        put(&mut k, 5, 11, (2.0 - phi_y) * l * l * c);
        put(&mut k, 7, 7, 12.0 * c);
        put(&mut k, 7, 11, -6.0 * l * c);
        put(&mut k, 11, 11, (4.0 + phi_y) * l * l * c);
        // x–z bending: (w, θy) = local (2, 4, 8, 10), coupling terms negated
        let c = s.youngs_modulus_pa * s.second_moment_y_m4 / (l * l * l * (1.0 + phi_z));
        put(&mut k, 2, 2, 12.0 * c);
        put(&mut k, 2, 4, -6.0 * l * c);
        put(&mut k, 2, 8, -12.0 * c);
        put(&mut k, 2, 10, -6.0 * l * c);
        put(&mut k, 4, 4, (4.0 + phi_z) * l * l * c);
        put(&mut k, 4, 8, 6.0 * l * c);
        put(&mut k, 4, 10, (2.0 - phi_z) * l * l * c);
        put(&mut k, 8, 8, 12.0 * c);
        put(&mut k, 8, 10, 6.0 * l * c);
        put(&mut k, 10, 10, (4.0 + phi_z) * l * l * c);

        let mut m = [0.0; 144];
        let ml = s.mass_per_length_kg_per_m * l;
        let ipl = s.polar_inertia_per_length_kg_m * l;
        let (iy, iz) = (s.rotary_inertia_y(), s.rotary_inertia_z());
        match mass {
            MassFormulation::Consistent | MassFormulation::ConsistentTranslational => {
                put(&mut m, 0, 0, ml / 3.0);
                put(&mut m, 6, 6, ml / 3.0);
                put(&mut m, 0, 6, ml / 6.0);
                put(&mut m, 3, 3, ipl / 3.0);
                put(&mut m, 9, 9, ipl / 3.0);
                put(&mut m, 3, 9, ipl / 6.0);
                let (planes, rotary) = if mass == MassFormulation::Consistent {
                    ([phi_y, phi_z], [iz, iy])
                } else {
                    ([0.0, 0.0], [0.0, 0.0])
                };
                // x–y: (v, θz) = local (1, 5, 7, 11); x–z: (w, θy) = local (2, 4, 8, 10) with
                // the translation–rotation couplings negated (θy = −dw/dx)
                for (plane, (dofs, sign)) in [([1, 5, 7, 11], 1.0), ([2, 4, 8, 10], -1.0)]
                    .into_iter()
                    .enumerate()
                {
                    let block =
                        bending_mass(s.mass_per_length_kg_per_m, rotary[plane], l, planes[plane]);
                    for a in 0..4 {
                        for b in a..4 {
                            let coupling = if (a % 2) != (b % 2) { sign } else { 1.0 };
                            put(&mut m, dofs[a], dofs[b], coupling * block[a][b]);
                        }
                    }
                }
            }
            MassFormulation::Lumped => {
                for node in [0, 6] {
                    for d in 0..3 {
                        put(&mut m, node + d, node + d, ml / 2.0);
                    }
                    put(&mut m, node + 3, node + 3, ipl / 2.0);
                    put(&mut m, node + 4, node + 4, iy * l / 2.0);
                    put(&mut m, node + 5, node + 5, iz * l / 2.0);
                }
            }
        }
        Self {
            length,
            section: s,
            stiffness: k,
            mass: m,
        }
    }

    /// Element end forces `f = K u` (forces the nodes exert on the element), in local order.
    pub fn end_forces(&self, u: &[f64; ELEMENT_DOFS]) -> [f64; ELEMENT_DOFS] {
        let mut f = [0.0; ELEMENT_DOFS];
        for (i, fi) in f.iter_mut().enumerate() {
            *fi = (0..ELEMENT_DOFS)
                .map(|j| self.stiffness[i * 12 + j] * u[j])
                .sum();
        }
        f
    }
}

#[cfg(test)]
// index loops read like the matrix algebra they implement
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    fn station(x: f64) -> Station {
        Station {
            x_m: x,
            youngs_modulus_pa: 210e9,
            shear_modulus_pa: 80.8e9,
            area_m2: 0.7697,
            second_moment_y_m4: 4.714,
            second_moment_z_m4: 4.714,
            torsion_constant_m4: 9.428,
            shear_area_y_m2: None,
            shear_area_z_m2: None,
            mass_per_length_kg_per_m: 39447.0,
            polar_inertia_per_length_kg_m: 39447.0 * 3.5 * 3.5,
            rotary_inertia_y_per_length_kg_m: None,
            rotary_inertia_z_per_length_kg_m: Some(0.3 * 39447.0 * 3.5 * 3.5),
            outer_diameter_m: 7.0,
        }
    }

    /// Friedman & Kosmatka's interdependent shape functions (their eq. 14–15), ξ = x/L:
    /// (N_w, N_θ) for the DOF (w₁, θ₁, w₂, θ₂), and dN_w/dx, dN_θ/dx.
    fn shape(xi: f64, l: f64, p: f64) -> [[f64; 4]; 4] {
        let c = 1.0 / (1.0 + p);
        let nw = [
            c * (2.0 * xi.powi(3) - 3.0 * xi * xi - p * xi + 1.0 + p),
            c * l * (xi.powi(3) - (2.0 + p / 2.0) * xi * xi + (1.0 + p / 2.0) * xi),
            c * (-2.0 * xi.powi(3) + 3.0 * xi * xi + p * xi),
            c * l * (xi.powi(3) - (1.0 - p / 2.0) * xi * xi - p / 2.0 * xi),
        ];
        let dnw = [
            c / l * (6.0 * xi * xi - 6.0 * xi - p),
            c * (3.0 * xi * xi - (4.0 + p) * xi + 1.0 + p / 2.0),
            c / l * (-6.0 * xi * xi + 6.0 * xi + p),
            c * (3.0 * xi * xi - (2.0 - p) * xi - p / 2.0),
        ];
        let nt = [
            6.0 * c / l * (xi * xi - xi),
            c * (3.0 * xi * xi - (4.0 + p) * xi + 1.0 + p),
            -6.0 * c / l * (xi * xi - xi),
            c * (3.0 * xi * xi - (2.0 - p) * xi),
        ];
        let dnt = [
            6.0 * c / (l * l) * (2.0 * xi - 1.0),
            c / l * (6.0 * xi - 4.0 - p),
            -6.0 * c / (l * l) * (2.0 * xi - 1.0),
            c / l * (6.0 * xi - 2.0 + p),
        ];
        [nw, dnw, nt, dnt]
    }

    /// The closed-form mass is ∫ (m N_wᵀN_w + i_r N_θᵀN_θ) dx of the interdependent shape
    /// functions (5-point Gauss, exact for these degree-6 integrands), and the same shape
    /// functions reproduce the exact Timoshenko stiffness ∫ (EI N_θ'ᵀN_θ' + κGA γᵀγ) dx,
    /// γ = N_w' − N_θ, which checks the shape functions themselves.
    #[test]
    fn closed_form_mass_and_stiffness_match_quadrature_of_the_shape_functions() {
        let gauss = [
            (0.0, 128.0 / 225.0),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        let (m, i_r, l, ei) = (39447.0, 241612.875, 3.6842, 210e9 * 4.714);
        for kga in [f64::INFINITY, 80.8e9 * 0.38, 80.8e9 * 0.01] {
            let p = if kga.is_finite() {
                12.0 * ei / (kga * l * l)
            } else {
                0.0
            };
            let mut mq = [[0.0; 4]; 4];
            let mut kq = [[0.0; 4]; 4];
            for (g, w) in gauss {
                let xi = 0.5 * (g + 1.0);
                let [nw, dnw, nt, dnt] = shape(xi, l, p);
                for a in 0..4 {
                    for b in 0..4 {
                        mq[a][b] += 0.5 * l * w * (m * nw[a] * nw[b] + i_r * nt[a] * nt[b]);
                        let shear = if kga.is_finite() {
                            kga * (dnw[a] - nt[a]) * (dnw[b] - nt[b])
                        } else {
                            0.0
                        };
                        kq[a][b] += 0.5 * l * w * (ei * dnt[a] * dnt[b] + shear);
                    }
                }
            }
            let closed = bending_mass(m, i_r, l, p);
            let c = ei / (l * l * l * (1.0 + p));
            let k = [
                [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
                [
                    6.0 * l * c,
                    (4.0 + p) * l * l * c,
                    -6.0 * l * c,
                    (2.0 - p) * l * l * c,
                ],
                [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
                [
                    6.0 * l * c,
                    (2.0 - p) * l * l * c,
                    -6.0 * l * c,
                    (4.0 + p) * l * l * c,
                ],
            ];
            for a in 0..4 {
                for b in 0..4 {
                    let scale_m = closed[a][a].abs().max(closed[b][b].abs());
                    assert!(
                        (closed[a][b] - mq[a][b]).abs() < 1e-12 * scale_m,
                        "Φ = {p}: M[{a}][{b}] {} vs {}",
                        closed[a][b],
                        mq[a][b]
                    );
                    let scale_k = k[a][a].abs().max(k[b][b].abs());
                    assert!(
                        (k[a][b] - kq[a][b]).abs() < 1e-9 * scale_k,
                        "Φ = {p}: K[{a}][{b}] {} vs {}",
                        k[a][b],
                        kq[a][b]
                    );
                }
            }
        }
    }

    /// A rigid rotation about y or z through the element's aft end carries the kinetic energy
    /// of the translating mass ∫ m x² dx = mL³/3 plus the rotary inertia i_r L, exactly.
    #[test]
    fn rigid_rotation_carries_the_rotary_inertia() {
        let e = BeamElement::new(
            &station(0.0),
            &station(3.6842),
            BeamTheory::Timoshenko,
            MassFormulation::Consistent,
        );
        let l = e.length;
        let m = 39447.0;
        let about_z = [0., 0., 0., 0., 0., 1., 0., l, 0., 0., 0., 1.];
        let about_y = [0., 0., 0., 0., 1., 0., 0., 0., -l, 0., 1., 0.];
        for (u, i_r) in [
            (about_z, e.section.rotary_inertia_z()),
            (about_y, e.section.rotary_inertia_y()),
        ] {
            let energy: f64 = (0..12)
                .flat_map(|i| (0..12).map(move |j| (i, j)))
                .map(|(i, j)| u[i] * e.mass[i * 12 + j] * u[j])
                .sum();
            let expected = m * l.powi(3) / 3.0 + i_r * l;
            assert!(
                (energy - expected).abs() < 1e-12 * expected,
                "{energy} vs {expected}"
            );
        }
    }

    #[test]
    fn rigid_motions_produce_no_elastic_force_and_mass_is_exact() {
        for theory in [BeamTheory::EulerBernoulli, BeamTheory::Timoshenko] {
            for mass in [
                MassFormulation::Consistent,
                MassFormulation::ConsistentTranslational,
                MassFormulation::Lumped,
            ] {
                let e = BeamElement::new(&station(0.0), &station(3.6842), theory, mass);
                let l = e.length;
                // rigid translations, a rigid rotation about z (v = θ x, θz = θ) and about y
                // (w = −θ x, θy = θ)
                let rigid: [[f64; 12]; 4] = [
                    [1., 0., 0., 0., 0., 0., 1., 0., 0., 0., 0., 0.],
                    [0., 0., 1., 0., 0., 0., 0., 0., 1., 0., 0., 0.],
                    [0., 0., 0., 0., 0., 1., 0., l, 0., 0., 0., 1.],
                    [0., 0., 0., 0., 1., 0., 0., 0., -l, 0., 1., 0.],
                ];
                for r in &rigid {
                    let f = e.end_forces(r);
                    let max = f.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    assert!(max < 1e-3, "{theory:?} {mass:?}: {f:?}");
                }
                // total translational mass = mL
                let total: f64 = (0..12)
                    .flat_map(|i| (0..12).map(move |j| (i, j)))
                    .filter(|(i, j)| i % 6 == 2 && j % 6 == 2)
                    .map(|(i, j)| e.mass[i * 12 + j])
                    .sum();
                let expected = 39447.0 * l;
                assert!((total - expected).abs() < 1e-9 * expected);
            }
        }
    }
}
