//! The relative-velocity Morison strip model as a [`ForceModel`] (see [`crate::hydro`] for the
//! equations, the components and the sign convention).

use super::coefficients::{ittc57_friction, lamb_axial_added_mass, lewis_j_factor};
use super::config::{AddedMassConfig, DragConfig, HydroConfig, MassDistribution, RadiationConfig};
use super::radiation::{depth_attenuation, submerged_cylinder_damping};
use super::regime::{DragLaw, RegimeTracker, StripRegime};
use super::strip::{ElementIntegrals, HullSections, StripGeometry};
use crate::dof::{hull_dof, NodeDof, SparsityPattern, DOFS_PER_NODE};
use crate::error::InvalidField;
use crate::flow::{FlowContent, FlowSample, IncidentFlow};
use crate::force::{ComponentSpec, EnergyRole, ForceModel, Kinematics, ModelError, TangentFactors};
use crate::linalg::{SymmetricForm, TangentSink};
use nalgebra::DMatrix;
use std::sync::Arc;

mod force;

/// Component indices, in [`ForceModel::components`] order.
const ADDED_MASS: usize = 0;
const FROUDE_KRYLOV: usize = 1;
const DIFFRACTION: usize = 2;
const DRAG: usize = 3;
const AXIAL_FRICTION: usize = 4;
const RADIATION: usize = 5;
// `evaluate` borrows the first three buffers by position
const _: () = assert!(ADDED_MASS == 0 && FROUDE_KRYLOV == 1 && DIFFRACTION == 2);

/// The two bending planes: (normal translation, its slope DOF, sign of the slope DOF relative to
/// d(translation)/dx). θz = dv/dx, θy = −dw/dx.
const BENDING: [(usize, NodeDof, f64); 2] = [(1, NodeDof::ThetaZ, 1.0), (2, NodeDof::ThetaY, -1.0)];

/// Relative step of the flow-sample differences for the convective-acceleration gradient, in
/// units of the strip diameter.
const CONVECTIVE_GRADIENT_STEP: f64 = 1e-4;

/// Flow and kinematics of one strip at a trial state.
#[derive(Debug, Clone, Copy, Default)]
struct StripState {
    /// The incident flow at the strip axis (its gradients and pressure only when sampled for
    /// the tangent, zero otherwise: see [`FlowContent`]).
    sample: FlowSample,
    /// Fluid acceleration used by the inertia forces (local + optional convective), m/s².
    acceleration: [f64; 3],
    /// Its gradient with respect to the strip position, 1/s² (when sampled for the tangent).
    acceleration_gradient: [[f64; 3]; 3],
    /// Relative velocity u − ẋ, m/s.
    relative_velocity: [f64; 3],
}

/// External fluid forces on the hull: Morison strips plus optional radiation damping.
pub struct HydroModel {
    name: String,
    geometry: StripGeometry,
    flow: Arc<dyn IncidentFlow>,
    density: f64,
    added_mass_coefficient: f64,
    axial_added_mass_fraction: f64,
    skin_friction_coefficient: f64,
    /// Froude–Krylov factor on the normal loads: 1 on, 0 off (`froude_krylov`).
    froude_krylov: f64,
    /// Froude–Krylov factor on the axial load: 0 when FK or the axial loads are off.
    axial_froude_krylov: f64,
    regularisation: f64,
    convective: bool,
    distribution: MassDistribution,
    /// Radiation damping per unit length of every strip, N·s/m².
    radiation_damping: Vec<f64>,
    /// Element integrals with the displaced mass per length ρA as coefficient.
    integrals: Vec<ElementIntegrals>,
    tracker: RegimeTracker,
    strips: Vec<StripState>,
    /// Scratch: the points the flow is sampled at (strips, then the convective-gradient
    /// offsets), m.
    sample_points: Vec<[f64; 3]>,
    /// Scratch: the flow samples at `sample_points`.
    samples: Vec<crate::flow::FlowSample>,
    /// The state `strips` was sampled at: time (s), hull displacements and velocities over
    /// the strips' DOF. The commit of the state the solver evaluated last reuses it.
    sampled_time: f64,
    sampled_x: Vec<f64>,
    sampled_v: Vec<f64>,
    /// The added-mass matrix's upper triangle, for its kinetic energy `½ vᵀ M_a v`.
    added_mass_form: SymmetricForm,
    notes: Vec<String>,
}

impl HydroModel {
    /// Builds the model from its `config`, the `hull` sections and the incident `flow`. Refuses
    /// invalid settings and geometry with the field, the value and the reason.
    pub fn new(
        config: &HydroConfig,
        hull: &HullSections,
        flow: Arc<dyn IncidentFlow>,
    ) -> Result<Self, InvalidField> {
        config.validate()?;
        let geometry = StripGeometry::new(hull)?;
        let rho = config.density_kg_m3;
        let length = geometry.hull_length();
        let d_max = geometry.max_diameter();
        let mut notes = Vec::new();

        let added_mass_coefficient = match config.added_mass {
            AddedMassConfig::Constant { coefficient } => coefficient,
            AddedMassConfig::Lewis3d {
                sectional_coefficient,
            } => {
                let ratio = length / d_max;
                let j = lewis_j_factor(ratio).map_err(|e| {
                    InvalidField::new(
                        "added_mass",
                        format!("lewis3d at L/B = {ratio:.3}"),
                        e.reason,
                    )
                })?;
                notes.push(format!(
                    "added mass: C_a = {sectional_coefficient} × J₂({ratio:.2}) = {:.4}",
                    sectional_coefficient * j
                ));
                sectional_coefficient * j
            }
        };

        let axial_added_mass_fraction = match config.axial_added_mass_fraction {
            _ if !config.axial_loads => 0.0,
            Some(k) => k,
            None => {
                let ratio = length / d_max;
                if ratio <= 1.0 {
                    return Err(InvalidField::new(
                        "axial_added_mass_fraction",
                        "default (Lamb spheroid)",
                        format!(
                            "the default needs a hull longer than its diameter (L/D = {ratio}); \
                             give the fraction explicitly"
                        ),
                    ));
                }
                let k = lamb_axial_added_mass(ratio);
                notes.push(format!(
                    "axial added mass: k₁ = {k:.4} (Lamb prolate spheroid, L/D = {ratio:.2})"
                ));
                k
            }
        };

        let skin_friction_coefficient = match config.skin_friction_coefficient {
            _ if !config.axial_loads => 0.0,
            Some(c) => c,
            None => {
                let reynolds = config.skin_friction_reference_speed_m_s * length
                    / config.kinematic_viscosity_m2_s;
                if reynolds <= 1.0e3 {
                    return Err(InvalidField::new(
                        "skin_friction_reference_speed_m_s",
                        config.skin_friction_reference_speed_m_s,
                        format!(
                            "the ITTC-1957 line needs a hull Reynolds number above 1e3 (got \
                             {reynolds:.3e}); give skin_friction_coefficient explicitly"
                        ),
                    ));
                }
                let cf = ittc57_friction(reynolds);
                notes.push(format!(
                    "skin friction: C_f = {cf:.5} (ITTC-1957 at Rn = {reynolds:.3e})"
                ));
                cf
            }
        };

        let radiation_damping = match config.radiation {
            RadiationConfig::Off => {
                notes.push(
                    "wave radiation damping is off (deeply submerged hull assumed)".to_string(),
                );
                vec![0.0; geometry.len()]
            }
            RadiationConfig::SubmergedCylinder {
                reference_angular_frequency_rad_s: omega,
            } => {
                let attenuation =
                    depth_attenuation(geometry.axis_depth, omega, config.gravity_m_s2);
                notes.push(format!(
                    "wave radiation damping at ω_r = {omega} rad/s, axis depth {} m: \
                     e^(−2Kh) = {attenuation:.3e}",
                    geometry.axis_depth
                ));
                geometry
                    .diameter
                    .iter()
                    .map(|&d| {
                        submerged_cylinder_damping(
                            rho,
                            d,
                            geometry.axis_depth,
                            omega,
                            config.gravity_m_s2,
                        )
                    })
                    .collect()
            }
        };

        if config.convective_acceleration {
            notes.push(
                "convective acceleration included; its position gradient is differenced from \
                 flow samples"
                    .to_string(),
            );
        }
        if let DragConfig::Oscillatory { .. } = config.drag {
            notes.push(
                "drag coefficient from KC and Rn of the relative motion, updated at accepted \
                 steps (Stokes–Wang attached, DNV-RP-C205 separated)"
                    .to_string(),
            );
        }

        let integrals = geometry
            .elements
            .iter()
            .map(|e| {
                ElementIntegrals::new(
                    config.mass_distribution,
                    e.length,
                    rho * geometry.area[e.first],
                    rho * geometry.area[e.second],
                )
            })
            .collect();
        let tracker = RegimeTracker::new(
            config.drag,
            rho,
            config.kinematic_viscosity_m2_s,
            &geometry.diameter,
        );
        if !config.axial_loads {
            notes.push(
                "axial loads off: no axial Froude–Krylov, added mass, diffraction or skin friction"
                    .to_string(),
            );
        }
        if !config.froude_krylov {
            notes.push("Froude–Krylov force off (diffraction and added mass kept)".to_string());
        }
        let froude_krylov = if config.froude_krylov { 1.0 } else { 0.0 };
        let axial_froude_krylov = if config.axial_loads {
            froude_krylov
        } else {
            0.0
        };
        let n = geometry.len();
        let mut model = Self {
            name: config.name.clone(),
            geometry,
            flow,
            density: rho,
            added_mass_coefficient,
            axial_added_mass_fraction,
            skin_friction_coefficient,
            froude_krylov,
            axial_froude_krylov,
            regularisation: config.drag_regularisation_speed_m_s,
            convective: config.convective_acceleration,
            distribution: config.mass_distribution,
            radiation_damping,
            integrals,
            tracker,
            strips: vec![StripState::default(); n],
            sample_points: Vec::with_capacity(7 * n),
            samples: Vec::with_capacity(7 * n),
            sampled_time: f64::NAN,
            sampled_x: Vec::with_capacity(DOFS_PER_NODE * n),
            sampled_v: Vec::with_capacity(DOFS_PER_NODE * n),
            added_mass_form: SymmetricForm::default(),
            notes,
        };
        let mut entries = Vec::new();
        model.for_each_added_mass(|r, c, m| entries.push((r, c, m)));
        model.added_mass_form = SymmetricForm::from_entries(DOFS_PER_NODE * n, entries);
        Ok(model)
    }

    /// The strips.
    pub fn geometry(&self) -> &StripGeometry {
        &self.geometry
    }

    /// The normal added-mass coefficient in use (with the J-factor if selected), dimensionless.
    pub fn added_mass_coefficient(&self) -> f64 {
        self.added_mass_coefficient
    }

    /// The axial added-mass fraction k₁ in use, dimensionless.
    pub fn axial_added_mass_fraction(&self) -> f64 {
        self.axial_added_mass_fraction
    }

    /// The skin-friction coefficient C_f in use, dimensionless.
    pub fn skin_friction_coefficient(&self) -> f64 {
        self.skin_friction_coefficient
    }

    /// Radiation damping per unit length of strip `i`, N·s/m² (0 when off).
    pub fn radiation_damping(&self, i: usize) -> f64 {
        self.radiation_damping[i]
    }

    /// The inertia distribution in use.
    pub fn mass_distribution(&self) -> MassDistribution {
        self.distribution
    }

    /// The regime figures of every strip at the last accepted step.
    pub fn regimes(&self) -> &[StripRegime] {
        self.tracker.strips()
    }

    /// Calls `entry(row, col, value)` for every entry of the added-mass matrix (kg, kg·m,
    /// kg·m²), element by element (entries repeat where elements share a node: sum them).
    fn for_each_added_mass(&self, mut entry: impl FnMut(usize, usize, f64)) {
        let ca = self.added_mass_coefficient;
        let kx = self.axial_added_mass_fraction;
        for (e, integrals) in self.geometry.elements.iter().zip(&self.integrals) {
            for (d, slope, sign) in BENDING {
                let (dofs, signs) = bending_dofs(e.first, e.second, d, slope, sign);
                for r in 0..4 {
                    for c in 0..4 {
                        let m = integrals.mass[r][c];
                        if m != 0.0 {
                            entry(dofs[r], dofs[c], ca * signs[r] * signs[c] * m);
                        }
                    }
                }
            }
            let axial = [
                hull_dof(e.first, NodeDof::U),
                hull_dof(e.second, NodeDof::U),
            ];
            for r in 0..2 {
                for c in 0..2 {
                    let m = integrals.axial[r][c];
                    if m != 0.0 {
                        entry(axial[r], axial[c], kx * m);
                    }
                }
            }
        }
    }

    /// The added-mass matrix M_a on `n_dofs` global DOF (≥ 6 × strips), kg / kg·m / kg·m²: add
    /// it to the hull mass matrix for wet modes. It is exactly ∂r/∂a of this model.
    pub fn added_mass_matrix(&self, n_dofs: usize) -> Result<DMatrix<f64>, InvalidField> {
        let needed = DOFS_PER_NODE * self.geometry.len();
        if n_dofs < needed {
            return Err(InvalidField::new(
                "n_dofs",
                n_dofs,
                format!(
                    "the hull has {} nodes, needing {needed} DOF",
                    self.geometry.len()
                ),
            ));
        }
        let mut m = DMatrix::zeros(n_dofs, n_dofs);
        self.for_each_added_mass(|r, c, v| m[(r, c)] += v);
        Ok(m)
    }

    /// Adds `scale · M_a` into `sink` (for assembling a wet mass matrix in any tangent type).
    pub fn add_added_mass(&self, sink: &mut dyn TangentSink, scale: f64) {
        self.for_each_added_mass(|r, c, v| sink.add(r, c, scale * v));
    }

    fn check_dimension(&self, s: &Kinematics) -> Result<(), ModelError> {
        let needed = DOFS_PER_NODE * self.geometry.len();
        if s.x.len() < needed || s.v.len() < needed || s.a.len() < needed {
            return Err(ModelError::Invalid {
                model: self.name.clone(),
                reason: format!(
                    "the state has {} DOF, the {} hull strips need {needed}",
                    s.x.len(),
                    self.geometry.len()
                ),
            });
        }
        Ok(())
    }

    /// World position of strip `i`'s axis at displacements `x`, m.
    fn position(&self, i: usize, x: &[f64]) -> [f64; 3] {
        [
            self.geometry.node_x[i] + x[hull_dof(i, NodeDof::U)],
            x[hull_dof(i, NodeDof::V)],
            -self.geometry.axis_depth + x[hull_dof(i, NodeDof::W)],
        ]
    }

    /// Samples the flow at every strip of state `s` (with the acceleration gradient when
    /// `gradients`), after checking that every section is still under water.
    fn sample(&mut self, s: &Kinematics, gradients: bool) -> Result<(), ModelError> {
        self.sampled_time = f64::NAN;
        self.check_dimension(s)?;
        let n = self.geometry.len();
        let mut points = std::mem::take(&mut self.sample_points);
        points.clear();
        for i in 0..n {
            let p = self.position(i, s.x);
            let top = p[2] + 0.5 * self.geometry.diameter[i];
            if !top.is_finite() || top >= 0.0 {
                self.sample_points = points;
                return Err(ModelError::Invalid {
                    model: self.name.clone(),
                    reason: format!(
                        "strip {i} has left the water (top of section at z = {top:.4} m); the \
                         strip model needs fully submerged sections"
                    ),
                });
            }
            points.push(p);
        }
        let convective_gradients = self.convective && gradients;
        if convective_gradients {
            // central differences of the convective acceleration: ±h along x, y, z per strip
            for i in 0..n {
                let p = points[i];
                let h = CONVECTIVE_GRADIENT_STEP * self.geometry.diameter[i];
                for k in 0..3 {
                    let (mut plus, mut minus) = (p, p);
                    plus[k] += h;
                    minus[k] -= h;
                    points.push(plus);
                    points.push(minus);
                }
            }
        }
        let mut samples = std::mem::take(&mut self.samples);
        // the loads of a trial state need the velocity and the acceleration (with its
        // convective part when on); the gradients only the tangent, which asks for them
        let content = if gradients {
            FlowContent::Full
        } else if self.convective {
            FlowContent::Convective
        } else {
            FlowContent::Kinematic
        };
        self.flow
            .sample_many_content(&points, s.time, content, &mut samples);
        for i in 0..n {
            let sample = samples[i];
            let mut acceleration = sample.local_acceleration;
            let mut gradient = sample.acceleration_gradient;
            if self.convective {
                for (a, c) in acceleration.iter_mut().zip(sample.convective_acceleration) {
                    *a += c;
                }
                if convective_gradients {
                    let h = CONVECTIVE_GRADIENT_STEP * self.geometry.diameter[i];
                    for k in 0..3 {
                        let at = n + 6 * i + 2 * k;
                        let cp = samples[at].convective_acceleration;
                        let cm = samples[at + 1].convective_acceleration;
                        for (row, (p_m, m_m)) in gradient.iter_mut().zip(cp.iter().zip(&cm)) {
                            row[k] += (p_m - m_m) / (2.0 * h);
                        }
                    }
                }
            }
            let first = hull_dof(i, NodeDof::U);
            let mut relative = sample.velocity;
            for (w, v) in relative.iter_mut().zip(&s.v[first..first + 3]) {
                *w -= v;
            }
            self.strips[i] = StripState {
                sample,
                acceleration,
                acceleration_gradient: gradient,
                relative_velocity: relative,
            };
        }
        self.sample_points = points;
        self.samples = samples;
        let m = DOFS_PER_NODE * n;
        self.sampled_time = s.time;
        self.sampled_x.clear();
        self.sampled_x.extend_from_slice(&s.x[..m]);
        self.sampled_v.clear();
        self.sampled_v.extend_from_slice(&s.v[..m]);
        Ok(())
    }

    /// Whether `strips` holds the flow and relative velocities of state `s` (the last
    /// sampling was at exactly this time, displacements and velocities).
    fn sampled_at(&self, s: &Kinematics) -> bool {
        let m = self.sampled_x.len();
        self.sampled_time == s.time
            && s.x.len() >= m
            && s.v.len() >= m
            && self.sampled_x[..] == s.x[..m]
            && self.sampled_v[..] == s.v[..m]
    }

    /// Normal drag of strip `i` as a nodal force (N, on y and z) and its Jacobian ∂f/∂w
    /// (N·s/m, 2 × 2) with respect to the normal components of the relative velocity.
    fn drag(&self, i: usize) -> ([f64; 2], [[f64; 2]; 2]) {
        let w = [
            self.strips[i].relative_velocity[1],
            self.strips[i].relative_velocity[2],
        ];
        let length = self.geometry.tributary_length[i];
        match self.tracker.strip(i).law {
            DragLaw::Off => ([0.0; 2], [[0.0; 2]; 2]),
            DragLaw::Linear { damping } => {
                let c = damping * length;
                ([c * w[0], c * w[1]], [[c, 0.0], [0.0, c]])
            }
            DragLaw::Quadratic { coefficient } => {
                let q = 0.5 * self.density * self.geometry.diameter[i] * coefficient * length;
                let speed = (w[0] * w[0] + w[1] * w[1] + self.regularisation.powi(2)).sqrt();
                let force = [q * speed * w[0], q * speed * w[1]];
                let mut jacobian = [[0.0; 2]; 2];
                for (n, row) in jacobian.iter_mut().enumerate() {
                    for (m, entry) in row.iter_mut().enumerate() {
                        let identity = if n == m { speed } else { 0.0 };
                        *entry = q * (identity + w[n] * w[m] / speed);
                    }
                }
                (force, jacobian)
            }
        }
    }

    /// Axial skin friction of strip `i` (nodal force, N) and ∂f/∂w_x (N·s/m).
    fn friction(&self, i: usize) -> (f64, f64) {
        let w = self.strips[i].relative_velocity[0];
        let q = 0.5
            * self.density
            * std::f64::consts::PI
            * self.geometry.diameter[i]
            * self.skin_friction_coefficient
            * self.geometry.tributary_length[i];
        let speed = (w * w + self.regularisation.powi(2)).sqrt();
        (q * speed * w, q * (speed + w * w / speed))
    }

    fn normal_speed(&self, i: usize) -> f64 {
        let w = &self.strips[i].relative_velocity;
        (w[1] * w[1] + w[2] * w[2]).sqrt()
    }
}

/// Global DOF and signs of the bending vector (d₁, s₁, d₂, s₂) of element (i, j) in plane `d`.
fn bending_dofs(i: usize, j: usize, d: usize, slope: NodeDof, sign: f64) -> ([usize; 4], [f64; 4]) {
    (
        [
            i * DOFS_PER_NODE + d,
            hull_dof(i, slope),
            j * DOFS_PER_NODE + d,
            hull_dof(j, slope),
        ],
        [1.0, sign, 1.0, sign],
    )
}

impl crate::diagnostics::Diagnostics for HydroModel {
    fn scalar_names(&self) -> Vec<String> {
        let mut names = vec![
            "relative_speed_max_m_s".to_string(),
            "reynolds_max".to_string(),
        ];
        if self.tracker.is_oscillatory() {
            names.extend([
                "keulegan_carpenter_max".to_string(),
                "drag_coefficient_at_kc_max".to_string(),
                "attached_fraction".to_string(),
            ]);
        }
        names
    }

    fn scalar_values(&self, out: &mut Vec<f64>) {
        let strips = self.tracker.strips();
        let speed = strips.iter().map(|r| r.speed_m_s).fold(0.0, f64::max);
        let reynolds = strips.iter().map(|r| r.reynolds).fold(0.0, f64::max);
        out.push(speed);
        out.push(reynolds);
        if self.tracker.is_oscillatory() {
            let worst = strips
                .iter()
                .max_by(|a, b| a.keulegan_carpenter.total_cmp(&b.keulegan_carpenter));
            out.push(worst.map_or(0.0, |r| r.keulegan_carpenter));
            out.push(worst.map_or(0.0, |r| r.drag_coefficient));
            let attached = strips
                .iter()
                .filter(|r| r.regime == Some(super::coefficients::FlowRegime::Attached))
                .count();
            out.push(attached as f64 / strips.len().max(1) as f64);
        }
    }
}
