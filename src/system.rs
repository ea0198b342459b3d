//! The coupled system: hull DOF plus the DOF of every device, and the force models acting on
//! them, evaluated together (thesis eq. 3-13: M hull DOF + N device DOF solved as one set).

use crate::diagnostics::BubbleSource;
use crate::dof::SparsityPattern;
use crate::force::{ComponentSpec, DofBinding, ForceModel, Kinematics, ModelError, TangentFactors};
use crate::linalg::TangentSink;
use std::sync::Arc;

/// Static description of one model in a built system.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ModelInfo {
    /// The model's name.
    pub name: String,
    /// Its components, in evaluation order.
    pub components: Vec<ComponentSpec>,
    /// The global indices of its own DOF.
    pub own_dofs: std::ops::Range<usize>,
    /// The names of its diagnostic scalars (names carry units, see
    /// [`crate::diagnostics::unit_of_name`]).
    pub scalar_names: Vec<String>,
}

/// Collects DOF and models, then binds them into a [`System`].
pub struct SystemBuilder {
    dof_names: Vec<String>,
    models: Vec<Box<dyn ForceModel>>,
    bubble: Option<Arc<dyn BubbleSource>>,
}

impl SystemBuilder {
    /// Starts with the given primary (hull) DOF names.
    pub fn new(dof_names: Vec<String>) -> Self {
        Self {
            dof_names,
            models: Vec::new(),
            bubble: None,
        }
    }

    /// Sets the explosion bubble whose state is recorded with the run (it applies no force
    /// itself: its flow acts through the hydrodynamic model).
    pub fn with_bubble(mut self, bubble: Arc<dyn BubbleSource>) -> Self {
        self.bubble = Some(bubble);
        self
    }

    /// Sets the bubble in place.
    pub fn set_bubble(&mut self, bubble: Arc<dyn BubbleSource>) {
        self.bubble = Some(bubble);
    }

    /// Adds a model; its own DOF are numbered after every DOF added so far.
    #[allow(clippy::should_implement_trait)]
    pub fn add(mut self, model: Box<dyn ForceModel>) -> Self {
        self.push(model);
        self
    }

    /// Adds a model in place.
    pub fn push(&mut self, model: Box<dyn ForceModel>) {
        self.models.push(model);
    }

    /// The name of the `k`-th model pushed.
    pub fn model_name(&self, k: usize) -> &str {
        self.models[k].name()
    }

    /// The first model whose name an earlier model already has: (the earlier one's index, its
    /// index), in push order; `None` when every name is unique ([`SystemBuilder::build`]
    /// refuses a repeated name).
    pub fn repeated_name(&self) -> Option<(usize, usize)> {
        let mut seen = std::collections::HashMap::new();
        for (k, model) in self.models.iter().enumerate() {
            if let Some(&first) = seen.get(model.name()) {
                return Some((first, k));
            }
            seen.insert(model.name(), k);
        }
        None
    }

    /// Numbers every model's own DOF, binds the models and collects the sparsity pattern.
    pub fn build(mut self) -> Result<System, ModelError> {
        let mut first = Vec::with_capacity(self.models.len());
        for model in &self.models {
            first.push(self.dof_names.len());
            for name in model.own_dof_names() {
                self.dof_names.push(format!("{}/{}", model.name(), name));
            }
        }
        let total = self.dof_names.len();
        let mut names = std::collections::HashSet::new();
        let mut info = Vec::with_capacity(self.models.len());
        for (model, &first_own_dof) in self.models.iter_mut().zip(&first) {
            if !names.insert(model.name().to_string()) {
                return Err(ModelError::Invalid {
                    model: model.name().to_string(),
                    reason: "two models have this name; names must be unique".into(),
                });
            }
            let own = model.own_dof_names().len();
            model.bind(DofBinding {
                first_own_dof,
                total_dofs: total,
            });
            info.push(ModelInfo {
                name: model.name().to_string(),
                components: model.components(),
                own_dofs: first_own_dof..first_own_dof + own,
                scalar_names: model
                    .diagnostics()
                    .map(|d| d.scalar_names())
                    .unwrap_or_default(),
            });
        }
        let mut pattern = SparsityPattern::new(total);
        for model in &self.models {
            model.declare_sparsity(&mut pattern);
        }
        let components = info
            .iter()
            .map(|m| vec![vec![0.0; total]; m.components.len()])
            .collect();
        Ok(System {
            dof_names: self.dof_names,
            models: self.models,
            info,
            pattern,
            components,
            bubble: self.bubble,
        })
    }
}

/// All DOF and all force models of a run.
pub struct System {
    dof_names: Vec<String>,
    models: Vec<Box<dyn ForceModel>>,
    info: Vec<ModelInfo>,
    pattern: SparsityPattern,
    /// `components[model][component][dof]`: resisting force of the last evaluation, N or N·m.
    components: Vec<Vec<Vec<f64>>>,
    bubble: Option<Arc<dyn BubbleSource>>,
}

impl System {
    /// The explosion bubble recorded with the run, if any.
    pub fn bubble(&self) -> Option<&dyn BubbleSource> {
        self.bubble.as_deref()
    }

    /// The diagnostic scalars of model `model` at its last committed state, into `out`
    /// (cleared first).
    pub fn model_scalars(&self, model: usize, out: &mut Vec<f64>) {
        out.clear();
        if let Some(d) = self.models[model].diagnostics() {
            d.scalar_values(out);
        }
    }

    /// Number of global DOF.
    pub fn dimension(&self) -> usize {
        self.dof_names.len()
    }

    /// Names of every global DOF (`node03/w`, `absorber/x`, …).
    pub fn dof_names(&self) -> &[String] {
        &self.dof_names
    }

    /// Static description of every model.
    pub fn models(&self) -> &[ModelInfo] {
        &self.info
    }

    /// The combined sparsity pattern.
    pub fn pattern(&self) -> &SparsityPattern {
        &self.pattern
    }

    /// Direct access to one model (for its notes and scalars).
    pub fn model(&self, index: usize) -> &dyn ForceModel {
        self.models[index].as_ref()
    }

    /// Component forces of the last evaluation: `[model][component][dof]`.
    pub fn component_forces(&self) -> &[Vec<Vec<f64>>] {
        &self.components
    }

    /// Evaluates every model and writes the total residual `R = Σ r` into `residual`. Returns
    /// the force scale (largest |component entry|) used for relative convergence tests.
    pub fn evaluate(
        &mut self,
        state: &Kinematics,
        residual: &mut [f64],
    ) -> Result<f64, ModelError> {
        residual.iter_mut().for_each(|r| *r = 0.0);
        // the largest |entry| in four lanes (indices mod 4): `if a > m` keeps m for a NaN, as
        // f64::max does, and the maximum does not depend on the order
        let mut lanes = [0.0f64; 4];
        for (model, buffers) in self.models.iter_mut().zip(self.components.iter_mut()) {
            for b in buffers.iter_mut() {
                b.fill(0.0);
            }
            model.evaluate(state, buffers)?;
            for b in buffers.iter() {
                let n = residual.len().min(b.len());
                let mut r4 = residual[..n].chunks_exact_mut(4);
                let mut b4 = b[..n].chunks_exact(4);
                for (r, f) in (&mut r4).zip(&mut b4) {
                    for l in 0..4 {
                        r[l] += f[l];
                        let a = f[l].abs();
                        if a > lanes[l] {
                            lanes[l] = a;
                        }
                    }
                }
                for (r, &f) in r4.into_remainder().iter_mut().zip(b4.remainder()) {
                    *r += f;
                    let a = f.abs();
                    if a > lanes[0] {
                        lanes[0] = a;
                    }
                }
            }
        }
        Ok(lanes.into_iter().fold(0.0, f64::max))
    }

    /// Evaluates the residual only, into `residual`, without touching the component buffers
    /// (used by finite-difference Jacobians).
    pub fn residual_only(
        &mut self,
        state: &Kinematics,
        residual: &mut [f64],
        scratch: &mut [Vec<Vec<f64>>],
    ) -> Result<(), ModelError> {
        residual.iter_mut().for_each(|r| *r = 0.0);
        for (model, buffers) in self.models.iter_mut().zip(scratch.iter_mut()) {
            for b in buffers.iter_mut() {
                b.iter_mut().for_each(|x| *x = 0.0);
            }
            model.evaluate(state, buffers)?;
            for b in buffers.iter() {
                for (r, &f) in residual.iter_mut().zip(b) {
                    *r += f;
                }
            }
        }
        Ok(())
    }

    /// Scratch buffers of the shape of [`System::component_forces`].
    pub fn component_scratch(&self) -> Vec<Vec<Vec<f64>>> {
        self.components.clone()
    }

    /// Adds every model's tangent.
    pub fn add_tangent(
        &mut self,
        state: &Kinematics,
        factors: TangentFactors,
        tangent: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        for model in &mut self.models {
            model.add_tangent(state, factors, tangent)?;
        }
        Ok(())
    }

    /// Commits every model at the converged state.
    pub fn commit(&mut self, state: &Kinematics) {
        for model in &mut self.models {
            model.commit(state);
        }
    }

    /// Stored energy of every component at `state`: `[model][component]`, J.
    pub fn stored_energies(&self, state: &Kinematics) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        self.stored_energies_into(state, &mut out);
        out
    }

    /// [`stored_energies`](Self::stored_energies) into `out`, reusing its allocation.
    pub fn stored_energies_into(&self, state: &Kinematics, out: &mut Vec<Vec<f64>>) {
        out.resize_with(self.models.len(), Vec::new);
        for ((model, info), energies) in self.models.iter().zip(&self.info).zip(out.iter_mut()) {
            energies.clear();
            energies.extend((0..info.components.len()).map(|c| model.stored_energy(state, c)));
        }
    }

    /// Scalar channel values of every model: `[model][channel]`.
    pub fn scalar_values(&self) -> Vec<Vec<f64>> {
        self.models
            .iter()
            .map(|m| {
                let mut out = Vec::new();
                if let Some(d) = m.diagnostics() {
                    d.scalar_values(&mut out);
                }
                out
            })
            .collect()
    }

    /// Notes of every model, prefixed with the model name.
    pub fn notes(&self) -> Vec<String> {
        self.models
            .iter()
            .flat_map(|m| {
                let name = m.name().to_string();
                m.notes().into_iter().map(move |n| format!("{name}: {n}"))
            })
            .collect()
    }
}
