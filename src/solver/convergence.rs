//! The convergence test of a Newton iteration: pluggable and tri-state (converged, continue,
//! diverged), in the style of OpenSees' `ConvergenceTest` objects.
//!
//! The integrator hands the test an [`IterationStatus`] after each residual evaluation; the
//! test answers with a [`Verdict`]. [`NormTest`] is the default, built from
//! [`NewtonSettings`]. Every norm is the ∞-norm (largest |entry|) over all DOF.

use super::settings::NewtonSettings;

/// Which rule decided an iteration (the `criterion` of an iteration event).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Criterion {
    /// Not converged: another solve follows.
    Continue,
    /// The relative residual test alone (the increment test is disabled).
    Residual,
    /// The increment test alone (the residual test is disabled).
    Increment,
    /// Both the relative residual and the increment test passed.
    Both,
    /// The residual test passed only thanks to the model's force floor F₀ (the forces in play
    /// are smaller than F₀: the load vanishes), with the increment test; or the residual is
    /// exactly zero.
    AbsoluteFloor,
    /// The iteration diverged (non-finite values or the iteration limit).
    Diverged,
}

impl Criterion {
    /// The name used in recordings: `continue`, `residual`, `increment`, `both`,
    /// `absolute_floor`, `diverged`.
    pub fn label(self) -> &'static str {
        match self {
            Criterion::Continue => "continue",
            Criterion::Residual => "residual",
            Criterion::Increment => "increment",
            Criterion::Both => "both",
            Criterion::AbsoluteFloor => "absolute_floor",
            Criterion::Diverged => "diverged",
        }
    }

    /// A stable numeric code for numeric channels: 0 continue, 1 residual, 2 increment,
    /// 3 both, 4 absolute floor, −1 diverged.
    pub fn code(self) -> f64 {
        match self {
            Criterion::Continue => 0.0,
            Criterion::Residual => 1.0,
            Criterion::Increment => 2.0,
            Criterion::Both => 3.0,
            Criterion::AbsoluteFloor => 4.0,
            Criterion::Diverged => -1.0,
        }
    }
}

/// Why a convergence test declared divergence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Divergence {
    /// The residual norm is NaN or infinite.
    NonFiniteResidual,
    /// The iteration limit was reached without convergence (the solves taken).
    IterationLimit(usize),
}

/// The answer of a convergence test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Verdict {
    /// Accept the iterate; the criterion that decided.
    Converged(Criterion),
    /// Solve again.
    Continue,
    /// Give up on the step.
    Diverged(Divergence),
}

impl Verdict {
    /// The criterion an iteration event reports for this verdict.
    pub fn criterion(self) -> Criterion {
        match self {
            Verdict::Converged(c) => c,
            Verdict::Continue => Criterion::Continue,
            Verdict::Diverged(_) => Criterion::Diverged,
        }
    }
}

/// What a convergence test sees of one iterate.
#[derive(Debug, Clone, Copy)]
pub struct IterationStatus {
    /// Solves taken in this step so far (0 at the predictor).
    pub solves: usize,
    /// ‖R‖∞ at the iterate, N or N·m.
    pub residual_norm_inf: f64,
    /// The force scale F of the iterate: largest |entry| of any force component, N or N·m.
    pub force_scale: f64,
    /// ‖δx‖∞ of the increment that produced the iterate (0 at the predictor), m or rad.
    pub increment_norm_inf: f64,
    /// ‖x₁ − x₀‖∞ of the step so far, m or rad.
    pub step_displacement_inf: f64,
    /// The model's force floor `F₀ = k_min × reference_displacement_m`, N or N·m (0: none).
    pub force_floor: f64,
}

/// A convergence test: decides after each residual evaluation whether the step has converged,
/// needs another solve, or has diverged. It may keep state across a step (`start_step` resets
/// it).
pub trait ConvergenceTest: Send {
    /// Called at the predictor of every step.
    fn start_step(&mut self) {}
    /// Judges one iterate.
    fn check(&mut self, status: &IterationStatus) -> Verdict;
}

/// The default test: converged when the residual is exactly zero, or when both enabled tests
/// pass —
/// - residual: `‖R‖∞ ≤ residual_tolerance × max(F, F₀)` (F the force scale of the iterate,
///   F₀ the model's force floor);
/// - increment: `‖δx‖∞ ≤ increment_tolerance × max(‖x₁ − x₀‖∞, increment_floor_m)`, after at
///   least one solve;
///
/// diverged when ‖R‖∞ is not finite or when `max_iterations` solves did not converge.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormTest {
    /// Relative residual tolerance (0 disables), dimensionless.
    pub residual_tolerance: f64,
    /// Relative increment tolerance (0 disables), dimensionless.
    pub increment_tolerance: f64,
    /// Absolute displacement scale of the increment test, m.
    pub increment_floor_m: f64,
    /// Most solves per step.
    pub max_iterations: usize,
}

impl NormTest {
    /// The test of `settings`.
    pub fn new(settings: &NewtonSettings) -> Self {
        Self {
            residual_tolerance: settings.residual_tolerance,
            increment_tolerance: settings.increment_tolerance,
            increment_floor_m: settings.increment_floor_m,
            max_iterations: settings.max_iterations,
        }
    }
}

impl ConvergenceTest for NormTest {
    fn check(&mut self, s: &IterationStatus) -> Verdict {
        let norm = s.residual_norm_inf;
        if !norm.is_finite() {
            return Verdict::Diverged(Divergence::NonFiniteResidual);
        }
        if norm == 0.0 {
            return Verdict::Converged(Criterion::AbsoluteFloor);
        }
        let residual_on = self.residual_tolerance > 0.0;
        let increment_on = self.increment_tolerance > 0.0;
        let relative_ok = norm <= self.residual_tolerance * s.force_scale;
        let floor_ok = norm <= self.residual_tolerance * s.force_floor;
        let residual_ok = !residual_on || relative_ok || floor_ok;
        let reference = s.step_displacement_inf.max(self.increment_floor_m);
        let increment_ok = !increment_on
            || (s.solves > 0 && s.increment_norm_inf <= self.increment_tolerance * reference);
        if residual_ok && increment_ok {
            let criterion = match (residual_on, increment_on) {
                (true, _) if !relative_ok => Criterion::AbsoluteFloor,
                (true, true) => Criterion::Both,
                (true, false) => Criterion::Residual,
                _ => Criterion::Increment,
            };
            return Verdict::Converged(criterion);
        }
        if s.solves >= self.max_iterations {
            return Verdict::Diverged(Divergence::IterationLimit(s.solves));
        }
        Verdict::Continue
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn test() -> NormTest {
        NormTest::new(&NewtonSettings::default())
    }

    fn status(solves: usize, residual: f64, increment: f64) -> IterationStatus {
        IterationStatus {
            solves,
            residual_norm_inf: residual,
            force_scale: 1e6,
            increment_norm_inf: increment,
            step_displacement_inf: 1e-3,
            force_floor: 1.0,
        }
    }

    #[test]
    fn both_tests_must_pass_after_a_solve() {
        let mut t = test();
        // residual 1e-4 N ≤ 1e-9 × 1e6 N = 1e-3 N, increment 1e-12 m ≤ 1e-8 × 1e-3 m
        assert_eq!(
            t.check(&status(1, 1e-4, 1e-12)),
            Verdict::Converged(Criterion::Both)
        );
        // residual too large
        assert_eq!(t.check(&status(1, 1e-2, 1e-12)), Verdict::Continue);
        // increment too large
        assert_eq!(t.check(&status(1, 1e-4, 1e-10)), Verdict::Continue);
        // the predictor never passes the increment test
        assert_eq!(t.check(&status(0, 1e-4, 0.0)), Verdict::Continue);
    }

    #[test]
    fn the_force_floor_decides_when_the_forces_vanish() {
        let mut t = test();
        // a 1e-30 N residual with a force scale of 1e-30 N: relatively large, absolutely nil
        let s = IterationStatus {
            force_scale: 1e-30,
            ..status(1, 1e-30, 1e-40)
        };
        assert_eq!(t.check(&s), Verdict::Converged(Criterion::AbsoluteFloor));
        // the increment test still applies: the predictor is not accepted
        let predictor = IterationStatus {
            solves: 0,
            increment_norm_inf: 0.0,
            ..s
        };
        assert_eq!(t.check(&predictor), Verdict::Continue);
        // without a floor the same iterate is not converged
        let s = IterationStatus {
            force_floor: 0.0,
            ..s
        };
        assert_eq!(t.check(&s), Verdict::Continue);
        // an exact zero converges at once, even without a floor
        let s = IterationStatus {
            residual_norm_inf: 0.0,
            ..predictor
        };
        assert_eq!(t.check(&s), Verdict::Converged(Criterion::AbsoluteFloor));
    }

    #[test]
    fn disabled_tests_name_the_criterion_that_decided() {
        let mut residual_only = NormTest {
            increment_tolerance: 0.0,
            ..test()
        };
        assert_eq!(
            residual_only.check(&status(0, 1e-4, 0.0)),
            Verdict::Converged(Criterion::Residual)
        );
        let mut increment_only = NormTest {
            residual_tolerance: 0.0,
            ..test()
        };
        assert_eq!(
            increment_only.check(&status(2, 10.0, 1e-12)),
            Verdict::Converged(Criterion::Increment)
        );
    }

    #[test]
    fn non_finite_residuals_and_the_iteration_limit_diverge() {
        let mut t = test();
        for bad in [f64::NAN, f64::INFINITY] {
            assert_eq!(
                t.check(&status(1, bad, 1e-12)),
                Verdict::Diverged(Divergence::NonFiniteResidual)
            );
        }
        assert_eq!(
            t.check(&status(25, 1.0, 1.0)),
            Verdict::Diverged(Divergence::IterationLimit(25))
        );
        assert_eq!(t.check(&status(24, 1.0, 1.0)), Verdict::Continue);
        // convergence at the limit still counts
        assert_eq!(
            t.check(&status(25, 1e-4, 1e-12)),
            Verdict::Converged(Criterion::Both)
        );
        assert_eq!(Verdict::Continue.criterion(), Criterion::Continue);
        assert_eq!(
            Verdict::Diverged(Divergence::IterationLimit(3)).criterion(),
            Criterion::Diverged
        );
    }
}
