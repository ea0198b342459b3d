//! Newmark time integration with Newton–Raphson iterations at each step (thesis §3.2,
//! eq. 3-6, 3-7, 3-14 … 3-21).
//!
//! Per step: predict (constant acceleration), then iterate
//! `J δx = −R`, `J = ∂R/∂x + γ/(βΔt) ∂R/∂v + 1/(βΔt²) ∂R/∂a`,
//! `x += δx, v += γ/(βΔt) δx, a += δx/(βΔt²)` until the residual and the increment are within
//! tolerance; then the models commit. The step never writes anything outside its own state, so a
//! failed step leaves the last accepted state untouched (OpenSees' revert).

use crate::force::{Kinematics, ModelError, TangentFactors};
use crate::linalg::{BandedTangent, DenseTangent, LinearError, LinearSystem};
use crate::system::System;

/// Newmark parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NewmarkParameters {
    /// γ, dimensionless. Default ½ (no numerical damping); > ½ adds numerical damping.
    #[serde(default = "default_gamma")]
    pub gamma: f64,
    /// β, dimensionless. Default ¼ (average acceleration); 1/6 is linear acceleration.
    #[serde(default = "default_beta")]
    pub beta: f64,
}

fn default_gamma() -> f64 {
    0.5
}
fn default_beta() -> f64 {
    0.25
}

impl Default for NewmarkParameters {
    fn default() -> Self {
        Self {
            gamma: 0.5,
            beta: 0.25,
        }
    }
}

/// How the Newton iteration treats its tangent.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NewtonMethod {
    /// Rebuild and factor the tangent at every iteration.
    Full,
    /// Keep the last factored tangent (across steps too) and rebuild it only when convergence
    /// slows: when `‖R_k‖ > slow_ratio · ‖R_{k−1}‖`, at a step's first iteration after a step
    /// that needed more than `max_reuse_iterations`, or when Δt changes. The thesis' "modified
    /// Newton–Raphson".
    Modified,
}

/// Where the tangent's Jacobians come from.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JacobianSource {
    /// Each model's analytic ∂r/∂x, ∂r/∂v, ∂r/∂a.
    Analytic,
    /// Forward differences of the whole residual along each DOF, with v and a moved
    /// consistently with the Newmark relations (the thesis' method). Always dense.
    FiniteDifference,
}

/// Which factorization the tangent uses.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearSolverKind {
    /// Banded LU on a reverse Cuthill–McKee ordering, Woodbury for low-rank terms.
    Banded,
    /// Dense LU.
    Dense,
}

/// Newton–Raphson settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NewtonSettings {
    /// Full or modified Newton. Default `modified`.
    #[serde(default = "default_method")]
    pub method: NewtonMethod,
    /// Analytic or finite-difference Jacobians. Default `analytic`.
    #[serde(default = "default_jacobian")]
    pub jacobian: JacobianSource,
    /// Banded or dense factorization. Default `banded`.
    #[serde(default = "default_linear")]
    pub linear_solver: LinearSolverKind,
    /// Residual test: ‖R‖∞ ≤ residual_tolerance × (largest component force entry).
    /// Dimensionless, default 1e-9. Zero disables the test.
    #[serde(default = "default_residual_tolerance")]
    pub residual_tolerance: f64,
    /// Increment test: ‖δx‖∞ ≤ increment_tolerance × max(‖x₁ − x₀‖∞, increment_floor_m).
    /// Dimensionless, default 1e-8. Zero disables the test.
    #[serde(default = "default_increment_tolerance")]
    pub increment_tolerance: f64,
    /// Displacement scale below which increments are measured absolutely, m. Default 1e-12.
    #[serde(default = "default_increment_floor")]
    pub increment_floor_m: f64,
    /// Most Newton solves per step before the step is declared diverged. Default 25.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Modified Newton rebuilds the tangent when the residual shrinks by less than this
    /// factor in one iteration. Dimensionless, default 0.25.
    #[serde(default = "default_slow_ratio")]
    pub slow_ratio: f64,
    /// Relative perturbation for finite-difference Jacobians, dimensionless. Default 1e-7.
    #[serde(default = "default_fd_step")]
    pub finite_difference_step: f64,
    /// Backtracking line search: when a Newton step makes the residual grow, take half of it
    /// back (up to `max_backtracks` times) before the next solve. It stops the two-cycle that
    /// sharp nonlinearities (regularised dry friction near stick) can lock Newton into.
    /// Default true.
    #[serde(default = "default_line_search")]
    pub line_search: bool,
    /// Most halvings of one Newton step. Default 8.
    #[serde(default = "default_max_backtracks")]
    pub max_backtracks: usize,
}

fn default_line_search() -> bool {
    true
}
fn default_max_backtracks() -> usize {
    8
}

fn default_method() -> NewtonMethod {
    NewtonMethod::Modified
}
fn default_jacobian() -> JacobianSource {
    JacobianSource::Analytic
}
fn default_linear() -> LinearSolverKind {
    LinearSolverKind::Banded
}
fn default_residual_tolerance() -> f64 {
    1e-9
}
fn default_increment_tolerance() -> f64 {
    1e-8
}
fn default_increment_floor() -> f64 {
    1e-12
}
fn default_max_iterations() -> usize {
    25
}
fn default_slow_ratio() -> f64 {
    0.25
}
fn default_fd_step() -> f64 {
    1e-7
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            method: default_method(),
            jacobian: default_jacobian(),
            linear_solver: default_linear(),
            residual_tolerance: default_residual_tolerance(),
            increment_tolerance: default_increment_tolerance(),
            increment_floor_m: default_increment_floor(),
            max_iterations: default_max_iterations(),
            slow_ratio: default_slow_ratio(),
            finite_difference_step: default_fd_step(),
            line_search: default_line_search(),
            max_backtracks: default_max_backtracks(),
        }
    }
}

/// One Newton iteration of a step, as logged by the integrator.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct IterationRecord {
    /// Index within the step (0 = residual at the predictor).
    pub iteration: usize,
    /// ∞-norm of the residual at this iterate, N or N·m.
    pub residual_norm: f64,
    /// Residual over the force scale, dimensionless.
    pub relative_residual: f64,
    /// ∞-norm of the increment that produced this iterate (0 for the predictor), m or rad.
    pub increment_norm: f64,
    /// Whether the tangent was rebuilt for the solve that produced this iterate.
    pub tangent_rebuilt: bool,
    /// The residual vector, when requested.
    #[serde(skip)]
    pub residual: Option<Vec<f64>>,
}

/// Why a step failed.
#[derive(Debug, Clone, thiserror::Error)]
pub enum FailureReason {
    /// Newton did not meet the tolerances within the iteration limit.
    #[error("Newton did not converge in {0} iterations")]
    NotConverged(usize),
    /// The residual or the state became NaN or infinite.
    #[error("the residual became non-finite")]
    NonFinite,
    /// The linear solve failed.
    #[error("linear solve: {0}")]
    Linear(#[from] LinearError),
    /// A model refused the state.
    #[error("{0}")]
    Model(String),
}

/// A step that did not converge: step, time and the residual history of its iterations.
#[derive(Debug, Clone, thiserror::Error)]
#[error("step {step} (t = {time:.6} s) failed: {reason}; residual history {history}")]
pub struct StepFailure {
    /// The failed step (1-based).
    pub step: usize,
    /// Its end time, s.
    pub time: f64,
    /// Why.
    pub reason: FailureReason,
    /// Every iteration tried.
    pub iterations: Vec<IterationRecord>,
    /// The residual norms, formatted (for the message).
    history: String,
}

impl StepFailure {
    pub(crate) fn new(
        step: usize,
        time: f64,
        reason: FailureReason,
        iterations: Vec<IterationRecord>,
    ) -> Self {
        let history = iterations
            .iter()
            .map(|r| format!("{:.3e}", r.residual_norm))
            .collect::<Vec<_>>()
            .join(" → ");
        Self {
            step,
            time,
            reason,
            iterations,
            history: format!("[{history}]"),
        }
    }
}

impl From<ModelError> for FailureReason {
    fn from(e: ModelError) -> Self {
        FailureReason::Model(e.to_string())
    }
}

/// Solver counters, for benchmarks and frozen-counter tests.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct SolverCounters {
    /// Accepted steps.
    pub steps: u64,
    /// Newton solves.
    pub iterations: u64,
    /// Residual evaluations (including those of finite-difference Jacobians).
    pub residual_evaluations: u64,
    /// Tangent assemblies + factorizations.
    pub factorizations: u64,
}

/// The Newmark–Newton integrator and its state.
pub struct Newmark {
    /// Newmark parameters.
    pub parameters: NewmarkParameters,
    /// Newton settings.
    pub newton: NewtonSettings,
    /// Time step, s.
    dt: f64,
    /// Time, s.
    pub time: f64,
    /// Accepted state.
    pub x: Vec<f64>,
    /// Accepted velocities.
    pub v: Vec<f64>,
    /// Accepted accelerations.
    pub a: Vec<f64>,
    trial_x: Vec<f64>,
    trial_v: Vec<f64>,
    trial_a: Vec<f64>,
    residual: Vec<f64>,
    increment: Vec<f64>,
    tangent: Box<dyn LinearSystem>,
    tangent_valid: bool,
    last_step_iterations: usize,
    scratch: Vec<Vec<Vec<f64>>>,
    fd_residual: Vec<f64>,
    /// Counters since construction.
    pub counters: SolverCounters,
}

impl Newmark {
    /// An integrator for `system`, starting from `x0`, `v0` at `time`; the initial acceleration
    /// is solved from `∂R/∂a · a₀ = −R(x₀, v₀, 0, t₀)` (R linear in a for every model here).
    pub fn new(
        system: &mut System,
        parameters: NewmarkParameters,
        newton: NewtonSettings,
        dt: f64,
        time: f64,
        x0: Vec<f64>,
        v0: Vec<f64>,
    ) -> Result<Self, StepFailure> {
        let n = system.dimension();
        let tangent: Box<dyn LinearSystem> = match (newton.linear_solver, newton.jacobian) {
            (LinearSolverKind::Banded, JacobianSource::Analytic) => {
                Box::new(BandedTangent::new(system.pattern()))
            }
            _ => Box::new(DenseTangent::new(n)),
        };
        let mut integrator = Self {
            parameters,
            newton,
            dt,
            time,
            trial_x: x0.clone(),
            trial_v: v0.clone(),
            trial_a: vec![0.0; n],
            x: x0,
            v: v0,
            a: vec![0.0; n],
            residual: vec![0.0; n],
            increment: vec![0.0; n],
            tangent,
            tangent_valid: false,
            last_step_iterations: 0,
            scratch: system.component_scratch(),
            fd_residual: vec![0.0; n],
            counters: SolverCounters::default(),
        };
        integrator.initial_acceleration(system)?;
        Ok(integrator)
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Changes the time step (forces a tangent rebuild).
    pub fn set_dt(&mut self, dt: f64) {
        if dt != self.dt {
            self.dt = dt;
            self.tangent_valid = false;
        }
    }

    /// The integrator's tangent factors for the current Δt.
    pub fn factors(&self) -> TangentFactors {
        let NewmarkParameters { gamma, beta } = self.parameters;
        TangentFactors {
            kx: 1.0,
            kv: gamma / (beta * self.dt),
            ka: 1.0 / (beta * self.dt * self.dt),
        }
    }

    /// A description of the linear solver in use.
    pub fn linear_solver(&self) -> String {
        self.tangent.describe()
    }

    fn initial_acceleration(&mut self, system: &mut System) -> Result<(), StepFailure> {
        let fail = |reason: FailureReason| StepFailure::new(0, self.time, reason, Vec::new());
        let zero = vec![0.0; self.x.len()];
        let state = Kinematics {
            time: self.time,
            x: &self.x,
            v: &self.v,
            a: &zero,
        };
        system
            .evaluate(&state, &mut self.residual)
            .map_err(|e| fail(e.into()))?;
        let mut mass = DenseTangent::new(self.x.len());
        let mass_only = TangentFactors {
            kx: 0.0,
            kv: 0.0,
            ka: 1.0,
        };
        system
            .add_tangent(&state, mass_only, &mut mass)
            .map_err(|e| fail(e.into()))?;
        mass.factor().map_err(|e| fail(e.into()))?;
        let mut a0: Vec<f64> = self.residual.iter().map(|r| -r).collect();
        mass.solve_in_place(&mut a0);
        if a0.iter().any(|x| !x.is_finite()) {
            return Err(fail(FailureReason::NonFinite));
        }
        self.a = a0;
        // leave the component buffers at the initial state, with its accelerations
        let state = Kinematics {
            time: self.time,
            x: &self.x,
            v: &self.v,
            a: &self.a,
        };
        system
            .evaluate(&state, &mut self.residual)
            .map_err(|e| fail(e.into()))?;
        system.commit(&state);
        Ok(())
    }

    /// The accepted state as [`Kinematics`].
    pub fn state(&self) -> Kinematics<'_> {
        Kinematics {
            time: self.time,
            x: &self.x,
            v: &self.v,
            a: &self.a,
        }
    }

    fn rebuild_tangent(&mut self, system: &mut System, time: f64) -> Result<(), FailureReason> {
        let factors = self.factors();
        self.tangent.clear();
        match self.newton.jacobian {
            JacobianSource::Analytic => {
                let state = Kinematics {
                    time,
                    x: &self.trial_x,
                    v: &self.trial_v,
                    a: &self.trial_a,
                };
                system.add_tangent(&state, factors, self.tangent.as_mut())?;
            }
            JacobianSource::FiniteDifference => {
                // J e_j ≈ [R(x + h e_j, v + kv h e_j, a + ka h e_j) − R] / h
                let n = self.x.len();
                let base = self.residual.clone();
                for j in 0..n {
                    let h = self.newton.finite_difference_step * self.trial_x[j].abs().max(1e-3);
                    let (xj, vj, aj) = (self.trial_x[j], self.trial_v[j], self.trial_a[j]);
                    self.trial_x[j] = xj + h;
                    self.trial_v[j] = vj + factors.kv * h;
                    self.trial_a[j] = aj + factors.ka * h;
                    let state = Kinematics {
                        time,
                        x: &self.trial_x,
                        v: &self.trial_v,
                        a: &self.trial_a,
                    };
                    let result =
                        system.residual_only(&state, &mut self.fd_residual, &mut self.scratch);
                    self.counters.residual_evaluations += 1;
                    self.trial_x[j] = xj;
                    self.trial_v[j] = vj;
                    self.trial_a[j] = aj;
                    result?;
                    for (i, (r, r0)) in self.fd_residual.iter().zip(&base).enumerate() {
                        let d = (r - r0) / h;
                        if d != 0.0 {
                            self.tangent.add(i, j, d);
                        }
                    }
                }
            }
        }
        self.tangent.factor()?;
        self.counters.factorizations += 1;
        self.tangent_valid = true;
        Ok(())
    }

    /// Takes one step. On success the models are committed and the new state accepted; the
    /// iteration log is returned. On failure the accepted state is unchanged.
    pub fn step(
        &mut self,
        system: &mut System,
        step_index: usize,
        keep_residuals: bool,
    ) -> Result<Vec<IterationRecord>, StepFailure> {
        let dt = self.dt;
        let NewmarkParameters { gamma, beta } = self.parameters;
        let t1 = self.time + dt;
        let n = self.x.len();
        // predictor: constant acceleration
        for i in 0..n {
            let a1 = self.a[i];
            self.trial_a[i] = a1;
            self.trial_x[i] =
                self.x[i] + dt * self.v[i] + dt * dt * ((0.5 - beta) * self.a[i] + beta * a1);
            self.trial_v[i] = self.v[i] + dt * ((1.0 - gamma) * self.a[i] + gamma * a1);
        }
        let factors = self.factors();
        let mut log: Vec<IterationRecord> = Vec::with_capacity(4);
        let modified = self.newton.method == NewtonMethod::Modified;
        if !modified || self.last_step_iterations > 4 {
            self.tangent_valid = false;
        }
        let mut rebuilt_for_this = false;
        let mut increment_norm = 0.0;
        let mut previous_norm = f64::INFINITY;
        let mut solves = 0usize;
        let mut backtracks = 0usize;
        loop {
            let state = Kinematics {
                time: t1,
                x: &self.trial_x,
                v: &self.trial_v,
                a: &self.trial_a,
            };
            let scale = match system.evaluate(&state, &mut self.residual) {
                Ok(s) => s,
                Err(e) => return Err(StepFailure::new(step_index, t1, e.into(), log)),
            };
            self.counters.residual_evaluations += 1;
            // f64::max ignores NaN: a NaN anywhere makes the norm NaN so the step fails
            let norm = self.residual.iter().fold(0.0f64, |m, r| {
                if r.is_nan() {
                    f64::NAN
                } else {
                    m.max(r.abs())
                }
            });
            let relative = if scale > 0.0 { norm / scale } else { norm };
            log.push(IterationRecord {
                iteration: solves,
                residual_norm: norm,
                relative_residual: relative,
                increment_norm,
                tangent_rebuilt: rebuilt_for_this,
                residual: keep_residuals.then(|| self.residual.clone()),
            });
            if !norm.is_finite() {
                return Err(StepFailure::new(
                    step_index,
                    t1,
                    FailureReason::NonFinite,
                    log,
                ));
            }
            let residual_ok = self.newton.residual_tolerance <= 0.0
                || norm <= self.newton.residual_tolerance * scale;
            let step_size = (0..n)
                .map(|i| (self.trial_x[i] - self.x[i]).abs())
                .fold(0.0f64, f64::max)
                .max(self.newton.increment_floor_m);
            let increment_ok = self.newton.increment_tolerance <= 0.0
                || (solves > 0 && increment_norm <= self.newton.increment_tolerance * step_size)
                || norm == 0.0;
            if residual_ok && increment_ok {
                break;
            }
            if self.newton.line_search
                && solves > 0
                && norm > previous_norm
                && backtracks < self.newton.max_backtracks
            {
                // the full step made the residual grow: take half of it back and look again
                for i in 0..n {
                    let d = 0.5 * self.increment[i];
                    self.increment[i] = d;
                    self.trial_x[i] -= d;
                    self.trial_v[i] -= factors.kv * d;
                    self.trial_a[i] -= factors.ka * d;
                }
                increment_norm *= 0.5;
                backtracks += 1;
                rebuilt_for_this = false;
                continue;
            }
            backtracks = 0;
            if solves >= self.newton.max_iterations {
                return Err(StepFailure::new(
                    step_index,
                    t1,
                    FailureReason::NotConverged(solves),
                    log,
                ));
            }
            let slow = norm > self.newton.slow_ratio * previous_norm;
            rebuilt_for_this = false;
            if !self.tangent_valid || !modified || (slow && solves > 0) {
                if let Err(reason) = self.rebuild_tangent(system, t1) {
                    return Err(StepFailure::new(step_index, t1, reason, log));
                }
                rebuilt_for_this = true;
            }
            previous_norm = norm;
            for i in 0..n {
                self.increment[i] = -self.residual[i];
            }
            self.tangent.solve_in_place(&mut self.increment);
            solves += 1;
            self.counters.iterations += 1;
            increment_norm = 0.0;
            for i in 0..n {
                let d = self.increment[i];
                increment_norm = if d.is_nan() {
                    f64::NAN
                } else {
                    increment_norm.max(d.abs())
                };
                self.trial_x[i] += d;
                self.trial_v[i] += factors.kv * d;
                self.trial_a[i] += factors.ka * d;
            }
            if !increment_norm.is_finite() {
                return Err(StepFailure::new(
                    step_index,
                    t1,
                    FailureReason::NonFinite,
                    log,
                ));
            }
        }
        // accept
        std::mem::swap(&mut self.x, &mut self.trial_x);
        std::mem::swap(&mut self.v, &mut self.trial_v);
        std::mem::swap(&mut self.a, &mut self.trial_a);
        self.time = t1;
        let state = Kinematics {
            time: t1,
            x: &self.x,
            v: &self.v,
            a: &self.a,
        };
        system.commit(&state);
        self.last_step_iterations = solves;
        self.counters.steps += 1;
        Ok(log)
    }
}
