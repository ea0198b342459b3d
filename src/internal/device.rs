//! The force model every internal device becomes: oscillators on their own DOF, each tied to
//! its support by a spring and a dashpot, plus masses that ride rigidly with their support.
//!
//! For oscillator `n` with own DOF `z_n` (absolute displacement of its mass along its direction,
//! m) and support row `c_n` (see [`Attachment`]), `x_p = c_n·x`:
//!
//! ```text
//! inertia:  r[z_n] = m_n a[z_n]
//! spring:   r[z_n] = k_n (z_n − x_p),        r[hull] = −c_n k_n (z_n − x_p)
//! damper:   r[z_n] = d_n (ż_n − ẋ_p),        r[hull] = −c_n d_n (ż_n − ẋ_p)
//! carried:  r[hull] = c_k m_k (c_k·a)         (each rigidly carried mass k)
//! ```
//!
//! (resisting forces, sign convention of [`crate::force`]). The components are booked by the
//! energy ledger as inertia → kinetic, spring → potential, damper → dissipative, carried mass →
//! kinetic. The tangent is exact: `ka m_n` on `(z_n, z_n)`, `(kx k_n + kv d_n) [1, −c_n]ᵀ[1, −c_n]`
//! on `{z_n} ∪ support`, `ka m_k c_k c_kᵀ` on the support of each carried mass.

use super::{require_non_negative, require_positive, Attachment, InvalidField};
use crate::dof::SparsityPattern;
use crate::force::{
    ComponentSpec, DofBinding, EnergyRole, ForceModel, Kinematics, ModelError, TangentFactors,
};
use crate::linalg::TangentSink;

/// One mass on a spring and a dashpot to its support; it owns one DOF.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Oscillator {
    /// Label, also the name of its DOF inside the device (`"x"`, `"mode2"`, `"length_mode1"`).
    pub label: String,
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    /// Spring stiffness to the support, N/m (> 0).
    pub stiffness_n_per_m: f64,
    /// Dashpot coefficient to the support, N·s/m (≥ 0).
    pub damping_n_s_per_m: f64,
    /// How its support moves.
    pub attachment: Attachment,
}

impl Oscillator {
    /// Natural frequency on a fixed support, `√(k/m)`, rad/s.
    pub fn angular_frequency_rad_s(&self) -> f64 {
        (self.stiffness_n_per_m / self.mass_kg).sqrt()
    }

    /// Damping ratio on a fixed support, `d / (2 √(k m))`, dimensionless.
    pub fn damping_ratio(&self) -> f64 {
        self.damping_n_s_per_m / (2.0 * (self.stiffness_n_per_m * self.mass_kg).sqrt())
    }
}

/// A mass that moves rigidly with its support along the support's direction (no own DOF).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CarriedMass {
    /// Label (`"residual"`, `"rigid_length"`, `"rigid_vertical"`).
    pub label: String,
    /// Mass, kg (> 0).
    pub mass_kg: f64,
    /// How it moves.
    pub attachment: Attachment,
}

/// An internal device as a [`ForceModel`]: oscillators plus rigidly carried masses.
#[derive(Debug, Clone)]
pub struct InternalDevice {
    name: String,
    oscillators: Vec<Oscillator>,
    carried: Vec<CarriedMass>,
    notes: Vec<String>,
    first_own_dof: usize,
    bound: bool,
    binding_error: Option<String>,
    committed_scalars: Vec<f64>,
}

const INERTIA: usize = 0;
const SPRING: usize = 1;
const DAMPER: usize = 2;
const CARRIED: usize = 3;

impl InternalDevice {
    /// The highest fixed-support natural frequency of its oscillators, rad/s (0 for a device of
    /// carried masses only). On the hull the coupled frequency is higher still (a mass on a
    /// spring on a free mass: ω² = k (1/m + 1/M)), so this is a lower bound of what the device
    /// adds to the model's highest frequency.
    pub fn highest_angular_frequency_rad_s(&self) -> f64 {
        self.oscillators
            .iter()
            .map(Oscillator::angular_frequency_rad_s)
            .fold(0.0, f64::max)
    }

    /// A device named `name` (unique in the system; it prefixes its DOF names) from its
    /// oscillators and carried masses, with `notes` for the user.
    ///
    /// Refused: an empty name, no oscillator and no carried mass, a mass or stiffness that is not
    /// positive, a negative dashpot coefficient, two oscillators with the same label.
    pub fn new(
        name: impl Into<String>,
        oscillators: Vec<Oscillator>,
        carried: Vec<CarriedMass>,
        notes: Vec<String>,
    ) -> Result<Self, InvalidField> {
        let name = name.into();
        if name.trim().is_empty() {
            return Err(InvalidField::new(
                "name",
                "\"\"",
                "a device needs a name (it prefixes its DOF and records)",
            ));
        }
        if oscillators.is_empty() && carried.is_empty() {
            return Err(InvalidField::new(
                "oscillators",
                "[]",
                "a device needs at least one oscillator or carried mass",
            ));
        }
        for (i, o) in oscillators.iter().enumerate() {
            require_positive(&format!("oscillators[{i}].mass_kg"), o.mass_kg)?;
            require_positive(
                &format!("oscillators[{i}].stiffness_n_per_m"),
                o.stiffness_n_per_m,
            )?;
            require_non_negative(
                &format!("oscillators[{i}].damping_n_s_per_m"),
                o.damping_n_s_per_m,
            )?;
            if oscillators[..i].iter().any(|p| p.label == o.label) {
                return Err(InvalidField::new(
                    format!("oscillators[{i}].label"),
                    &o.label,
                    "two oscillators of one device have this label",
                ));
            }
        }
        for (i, c) in carried.iter().enumerate() {
            require_positive(&format!("carried[{i}].mass_kg"), c.mass_kg)?;
        }
        let scalars = 3 * oscillators.len();
        Ok(Self {
            name,
            oscillators,
            carried,
            notes,
            first_own_dof: 0,
            bound: false,
            binding_error: None,
            committed_scalars: vec![0.0; scalars],
        })
    }

    /// The same device with `notes` in place of its notes.
    pub fn with_notes(mut self, notes: Vec<String>) -> Self {
        self.notes = notes;
        self
    }

    /// The oscillators, in the order of the device's own DOF.
    pub fn oscillators(&self) -> &[Oscillator] {
        &self.oscillators
    }

    /// The rigidly carried masses.
    pub fn carried_masses(&self) -> &[CarriedMass] {
        &self.carried
    }

    /// Total mass of the device, kg.
    pub fn total_mass_kg(&self) -> f64 {
        self.oscillators.iter().map(|o| o.mass_kg).sum::<f64>()
            + self.carried.iter().map(|c| c.mass_kg).sum::<f64>()
    }

    /// Global index of the own DOF of oscillator `index` (valid after binding).
    pub fn own_dof(&self, index: usize) -> usize {
        self.first_own_dof + index
    }

    fn check(&self) -> Result<(), ModelError> {
        if !self.bound {
            return Err(ModelError::Invalid {
                model: self.name.clone(),
                reason: "evaluated before its DOF were bound".into(),
            });
        }
        if let Some(reason) = &self.binding_error {
            return Err(ModelError::Invalid {
                model: self.name.clone(),
                reason: reason.clone(),
            });
        }
        Ok(())
    }

    /// Spring stretch (m) and dashpot rate (m/s) of oscillator `n` at `s`.
    fn relative(&self, n: usize, s: &Kinematics) -> (f64, f64) {
        let o = &self.oscillators[n];
        let z = self.own_dof(n);
        (
            s.x[z] - o.attachment.project(s.x),
            s.v[z] - o.attachment.project(s.v),
        )
    }

    fn attachments(&self) -> impl Iterator<Item = &Attachment> {
        self.oscillators
            .iter()
            .map(|o| &o.attachment)
            .chain(self.carried.iter().map(|c| &c.attachment))
    }
}

impl ForceModel for InternalDevice {
    fn name(&self) -> &str {
        &self.name
    }

    fn own_dof_names(&self) -> Vec<String> {
        self.oscillators.iter().map(|o| o.label.clone()).collect()
    }

    fn bind(&mut self, binding: DofBinding) {
        self.first_own_dof = binding.first_own_dof;
        self.bound = true;
        let own = binding.first_own_dof..binding.first_own_dof + self.oscillators.len();
        let error = self
            .attachments()
            .flat_map(|a| a.dofs())
            .find(|d| *d >= binding.total_dofs || own.contains(d))
            .map(|d| {
                if d >= binding.total_dofs {
                    format!(
                        "attached to DOF {d}, but the system has {} DOF",
                        binding.total_dofs
                    )
                } else {
                    format!("attached to its own DOF {d}")
                }
            });
        self.binding_error = error;
    }

    fn declare_sparsity(&self, pattern: &mut SparsityPattern) {
        if !self.bound || self.binding_error.is_some() {
            return;
        }
        for (n, o) in self.oscillators.iter().enumerate() {
            let mut dofs = o.attachment.dofs();
            dofs.push(self.own_dof(n));
            pattern.couple_all(&dofs);
        }
        for c in &self.carried {
            pattern.couple_all(&c.attachment.dofs());
        }
    }

    fn components(&self) -> Vec<ComponentSpec> {
        let mut specs = vec![
            ComponentSpec::new("inertia", EnergyRole::Kinetic),
            ComponentSpec::new("spring", EnergyRole::Potential),
            ComponentSpec::new("damper", EnergyRole::Dissipative),
        ];
        if !self.carried.is_empty() {
            specs.push(ComponentSpec::new("carried_mass", EnergyRole::Kinetic));
        }
        specs
    }

    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        self.check()?;
        for (n, o) in self.oscillators.iter().enumerate() {
            let z = self.own_dof(n);
            let (stretch, rate) = self.relative(n, s);
            out[INERTIA][z] += o.mass_kg * s.a[z];
            let spring = o.stiffness_n_per_m * stretch;
            out[SPRING][z] += spring;
            o.attachment.spread(-spring, &mut out[SPRING]);
            let damper = o.damping_n_s_per_m * rate;
            out[DAMPER][z] += damper;
            o.attachment.spread(-damper, &mut out[DAMPER]);
        }
        for c in &self.carried {
            let inertia = c.mass_kg * c.attachment.project(s.a);
            c.attachment.spread(inertia, &mut out[CARRIED]);
        }
        Ok(())
    }

    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        self.check()?;
        for (n, o) in self.oscillators.iter().enumerate() {
            let z = self.own_dof(n);
            let coupling = f.kx * o.stiffness_n_per_m + f.kv * o.damping_n_s_per_m;
            t.add(z, z, f.ka * o.mass_kg + coupling);
            if coupling != 0.0 {
                for &(i, ci) in o.attachment.terms() {
                    t.add(z, i, -coupling * ci);
                    t.add(i, z, -coupling * ci);
                    for &(j, cj) in o.attachment.terms() {
                        t.add(i, j, coupling * ci * cj);
                    }
                }
            }
        }
        if f.ka != 0.0 {
            for c in &self.carried {
                let m = f.ka * c.mass_kg;
                for &(i, ci) in c.attachment.terms() {
                    for &(j, cj) in c.attachment.terms() {
                        t.add(i, j, m * ci * cj);
                    }
                }
            }
        }
        Ok(())
    }

    fn stored_energy(&self, s: &Kinematics, component: usize) -> f64 {
        if self.check().is_err() {
            return 0.0;
        }
        match component {
            INERTIA => self
                .oscillators
                .iter()
                .enumerate()
                .map(|(n, o)| 0.5 * o.mass_kg * s.v[self.own_dof(n)].powi(2))
                .sum(),
            SPRING => (0..self.oscillators.len())
                .map(|n| {
                    0.5 * self.oscillators[n].stiffness_n_per_m * self.relative(n, s).0.powi(2)
                })
                .sum(),
            CARRIED => self
                .carried
                .iter()
                .map(|c| 0.5 * c.mass_kg * c.attachment.project(s.v).powi(2))
                .sum(),
            _ => 0.0,
        }
    }

    fn commit(&mut self, s: &Kinematics) {
        if self.check().is_err() {
            return;
        }
        for n in 0..self.oscillators.len() {
            let (stretch, rate) = self.relative(n, s);
            let o = &self.oscillators[n];
            self.committed_scalars[3 * n] = stretch;
            self.committed_scalars[3 * n + 1] = o.stiffness_n_per_m * stretch;
            self.committed_scalars[3 * n + 2] = o.damping_n_s_per_m * rate;
        }
    }

    fn diagnostics(&self) -> Option<&dyn crate::diagnostics::Diagnostics> {
        Some(self)
    }

    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }
}

impl crate::diagnostics::Diagnostics for InternalDevice {
    /// Per oscillator: `<label>/relative_displacement_m` (spring stretch `z − x_p`),
    /// `<label>/spring_force_n`, `<label>/damper_force_n` (forces on the mass' support side,
    /// positive when they pull the support along the direction).
    fn scalar_names(&self) -> Vec<String> {
        self.oscillators
            .iter()
            .flat_map(|o| {
                [
                    format!("{}/relative_displacement_m", o.label),
                    format!("{}/spring_force_n", o.label),
                    format!("{}/damper_force_n", o.label),
                ]
            })
            .collect()
    }

    fn scalar_values(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&self.committed_scalars);
    }
}
