//! The solver's settings: Newmark parameters and the Newton–Raphson settings of `[solver]`
//! and `[solver.newton]`. Every field documents its unit and default.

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
    /// Residual test: ‖R‖∞ ≤ residual_tolerance × max(F, F₀), F the force scale of the
    /// iterate (the largest |entry| of any force component, inertia included: N or N·m), F₀
    /// the model's force floor (see `reference_displacement_m`).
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
    /// Reference displacement of the absolute force floor. The residual test compares ‖R‖∞
    /// with `residual_tolerance × max(F, F₀)`, where F is the force scale of the iterate and
    /// `F₀ = k_min × reference_displacement_m` a force scale of the model: k_min is the
    /// smallest positive diagonal entry of the effective tangent `K + γ/(βΔt) C + M/(βΔt²)` at
    /// the initial state (N/m or N·m/rad), so F₀ is the force it takes to move the softest DOF
    /// by this much. When every force vanishes (a charge a million kilometres away, a load of
    /// 1e-30 N) the test then asks for a residual small next to F₀, not next to round-off of
    /// nothing, and a step converges in one solve. m (rad for rotations), default 1e-6 (1 µm,
    /// well under whipping amplitudes of mm to cm). Zero disables the floor.
    #[serde(default = "default_reference_displacement")]
    pub reference_displacement_m: f64,
    /// Most Newton solves per step before the step is declared diverged. Default 25.
    #[serde(default = "default_max_iterations")]
    pub max_iterations: usize,
    /// Modified Newton rebuilds the tangent at the first iteration of a step that follows a
    /// step which needed more than this many solves (the old tangent has gone stale). 0
    /// rebuilds at every step; at most `max_iterations`. Default 4.
    #[serde(default = "default_max_reuse_iterations")]
    pub max_reuse_iterations: usize,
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
    /// Flight recorder: the residual and increment vectors of every iteration of the last
    /// this-many steps are kept in a ring buffer and handed to the observers when a step fails
    /// (the failing step is the newest), so a failure can be inspected without a rerun.
    /// 1 … 1000, default 3.
    #[serde(default = "default_flight_recorder_steps")]
    pub flight_recorder_steps: usize,
}

fn default_reference_displacement() -> f64 {
    1e-6
}
fn default_max_reuse_iterations() -> usize {
    4
}
fn default_flight_recorder_steps() -> usize {
    3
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
            reference_displacement_m: default_reference_displacement(),
            max_reuse_iterations: default_max_reuse_iterations(),
            flight_recorder_steps: default_flight_recorder_steps(),
            max_iterations: default_max_iterations(),
            slow_ratio: default_slow_ratio(),
            finite_difference_step: default_fd_step(),
            line_search: default_line_search(),
            max_backtracks: default_max_backtracks(),
        }
    }
}
