//! The Morison strip model's side of the force-model seam ([`ForceModel`]): its components,
//! the evaluation of the forces at a state, the tangent's ∂/∂x, ∂/∂v, ∂/∂a blocks times the
//! integrator's factors, and the commit of its regime and history at the end of a step. The
//! strip kinematics and coefficients it uses are the parent module's.

use super::*;

impl ForceModel for HydroModel {
    fn name(&self) -> &str {
        &self.name
    }

    fn declare_sparsity(&self, pattern: &mut SparsityPattern) {
        for e in &self.geometry.elements {
            let dofs: Vec<usize> = (0..DOFS_PER_NODE)
                .map(|k| e.first * DOFS_PER_NODE + k)
                .chain((0..DOFS_PER_NODE).map(|k| e.second * DOFS_PER_NODE + k))
                .collect();
            pattern.couple_all(&dofs);
        }
    }

    fn components(&self) -> Vec<ComponentSpec> {
        vec![
            ComponentSpec::new("added_mass", EnergyRole::Kinetic),
            ComponentSpec::new("froude_krylov", EnergyRole::Load),
            ComponentSpec::new("diffraction", EnergyRole::Load),
            ComponentSpec::new("drag", EnergyRole::Dissipative),
            ComponentSpec::new("axial_friction", EnergyRole::Dissipative),
            ComponentSpec::new("radiation", EnergyRole::Dissipative),
        ]
    }

    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        self.sample(s, false)?;
        let ca = self.added_mass_coefficient;
        let kx = self.axial_added_mass_fraction;
        let (fk, fk_axial) = (self.froude_krylov, self.axial_froude_krylov);
        // the three inertia components, borrowed once (ADDED_MASS, FROUDE_KRYLOV, DIFFRACTION
        // are 0, 1, 2)
        let [added_mass, froude_krylov, diffraction, ..] = out else {
            return Err(ModelError::Invalid {
                model: self.name.clone(),
                reason: format!("{} component buffers given, 6 needed", out.len()),
            });
        };
        for (e, integrals) in self.geometry.elements.iter().zip(&self.integrals) {
            let fluid = [
                self.strips[e.first].acceleration,
                self.strips[e.second].acceleration,
            ];
            for (d, slope, sign) in BENDING {
                let (dofs, signs) = bending_dofs(e.first, e.second, d, slope, sign);
                // signs are ±1, so m·(s·a) is (m·s)·a bit for bit
                let sa: [f64; 4] = std::array::from_fn(|c| signs[c] * s.a[dofs[c]]);
                let (u0, u1) = (fluid[0][d], fluid[1][d]);
                for r in 0..4 {
                    let m = &integrals.mass[r];
                    let inertia = ((m[0] * sa[0] + m[1] * sa[1]) + m[2] * sa[2]) + m[3] * sa[3];
                    let l = &integrals.load[r];
                    let load = l[0] * u0 + l[1] * u1;
                    let dof = dofs[r];
                    added_mass[dof] += ca * signs[r] * inertia;
                    froude_krylov[dof] -= fk * signs[r] * load;
                    diffraction[dof] -= ca * signs[r] * load;
                }
            }
            let axial = [
                hull_dof(e.first, NodeDof::U),
                hull_dof(e.second, NodeDof::U),
            ];
            let (a0, a1) = (s.a[axial[0]], s.a[axial[1]]);
            let (u0, u1) = (fluid[0][0], fluid[1][0]);
            for (&dof, m) in axial.iter().zip(&integrals.axial) {
                let inertia = m[0] * a0 + m[1] * a1;
                let load = m[0] * u0 + m[1] * u1;
                added_mass[dof] += kx * inertia;
                froude_krylov[dof] -= fk_axial * load;
                diffraction[dof] -= kx * load;
            }
        }
        for i in 0..self.geometry.len() {
            let (force, _) = self.drag(i);
            out[DRAG][hull_dof(i, NodeDof::V)] -= force[0];
            out[DRAG][hull_dof(i, NodeDof::W)] -= force[1];
            let (friction, _) = self.friction(i);
            out[AXIAL_FRICTION][hull_dof(i, NodeDof::U)] -= friction;
            let b = self.radiation_damping[i] * self.geometry.tributary_length[i];
            if b != 0.0 {
                for dof in [NodeDof::V, NodeDof::W] {
                    out[RADIATION][hull_dof(i, dof)] += b * s.v[hull_dof(i, dof)];
                }
            }
        }
        Ok(())
    }

    fn add_tangent(
        &mut self,
        s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        if f.ka != 0.0 {
            self.add_added_mass(t, f.ka);
        }
        if f.kx == 0.0 && f.kv == 0.0 {
            return Ok(());
        }
        self.sample(s, f.kx != 0.0)?;
        let ca = self.added_mass_coefficient;
        let kx_axial = self.axial_added_mass_fraction;
        if f.kx != 0.0 {
            // incident-flow loads move with the strips: −(FK + C_a) P G, FK = 1 (or 0: off)
            let fk = self.froude_krylov;
            let fk_axial = self.axial_froude_krylov;
            for (e, integrals) in self.geometry.elements.iter().zip(&self.integrals) {
                let ends = [e.first, e.second];
                for (d, slope, sign) in BENDING {
                    let (dofs, signs) = bending_dofs(e.first, e.second, d, slope, sign);
                    for r in 0..4 {
                        for (c, &node) in ends.iter().enumerate() {
                            let p = integrals.load[r][c];
                            if p == 0.0 {
                                continue;
                            }
                            let g = &self.strips[node].acceleration_gradient[d];
                            for (k, &gk) in g.iter().enumerate() {
                                if gk != 0.0 {
                                    t.add(
                                        dofs[r],
                                        node * DOFS_PER_NODE + k,
                                        -f.kx * (fk + ca) * signs[r] * p * gk,
                                    );
                                }
                            }
                        }
                    }
                }
                let axial = [
                    hull_dof(e.first, NodeDof::U),
                    hull_dof(e.second, NodeDof::U),
                ];
                for (&row, coefficients) in axial.iter().zip(&integrals.axial) {
                    for (&node, &p) in ends.iter().zip(coefficients) {
                        if p == 0.0 {
                            continue;
                        }
                        let g = &self.strips[node].acceleration_gradient[0];
                        for (k, &gk) in g.iter().enumerate() {
                            if gk != 0.0 {
                                t.add(
                                    row,
                                    node * DOFS_PER_NODE + k,
                                    -f.kx * (fk_axial + kx_axial) * p * gk,
                                );
                            }
                        }
                    }
                }
            }
        }
        for i in 0..self.geometry.len() {
            let base = i * DOFS_PER_NODE;
            let grad = self.strips[i].sample.velocity_gradient;
            // drag: r_N = −f(w_N), w = u(p) − ẋ  ⇒  ∂r/∂ẋ = +J, ∂r/∂p = −J ∇u_N
            let (_, jac) = self.drag(i);
            for (n, jac_row) in jac.iter().enumerate() {
                for (m, &j) in jac_row.iter().enumerate() {
                    if j != 0.0 {
                        t.add(base + 1 + n, base + 1 + m, f.kv * j);
                    }
                }
                if f.kx != 0.0 {
                    for (k, (g_y, g_z)) in grad[1].iter().zip(&grad[2]).enumerate() {
                        let value = jac_row[0] * g_y + jac_row[1] * g_z;
                        if value != 0.0 {
                            t.add(base + 1 + n, base + k, -f.kx * value);
                        }
                    }
                }
            }
            let (_, df) = self.friction(i);
            if df != 0.0 {
                t.add(base, base, f.kv * df);
                if f.kx != 0.0 {
                    for (k, &g) in grad[0].iter().enumerate() {
                        if g != 0.0 {
                            t.add(base, base + k, -f.kx * df * g);
                        }
                    }
                }
            }
            let b = self.radiation_damping[i] * self.geometry.tributary_length[i];
            if b != 0.0 {
                t.add(base + 1, base + 1, f.kv * b);
                t.add(base + 2, base + 2, f.kv * b);
            }
        }
        Ok(())
    }

    fn stored_energy(&self, s: &Kinematics, component: usize) -> f64 {
        if component != ADDED_MASS {
            return 0.0;
        }
        0.5 * self.added_mass_form.value(s.v)
    }

    fn commit(&mut self, s: &Kinematics) {
        // a state the solver accepted was evaluated, so sampling succeeds; if it did not, the
        // regime keeps its previous figures
        // (the solver commits the state it evaluated last: its strips are reused)
        if self.sampled_at(s) || self.sample(s, false).is_ok() {
            let speeds: Vec<f64> = (0..self.geometry.len())
                .map(|i| self.normal_speed(i))
                .collect();
            self.tracker.accept(s.time, &speeds);
        }
    }

    fn diagnostics(&self) -> Option<&dyn crate::diagnostics::Diagnostics> {
        Some(self)
    }

    fn notes(&self) -> Vec<String> {
        self.notes.clone()
    }
}
