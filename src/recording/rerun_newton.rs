//! Newton convergence for the Rerun viewer: log10 channels of the iteration norms on the
//! `newton_iteration` timeline (Rerun 0.36 has no logarithmic axis), the residual tolerance as
//! a reference line on the same scale, and a note saying which norms these are.
//!
//! Entities (one series each, per iteration):
//! - `newton/log10/residual_norm_inf`: log10 ‖R‖∞, R in N (translations) and N·m (rotations);
//! - `newton/log10/relative_residual`: log10 (‖R‖∞ / force scale), the quantity the residual
//!   test compares with `solver.newton.residual_tolerance`;
//! - `newton/log10/increment_norm_inf`: log10 ‖δx‖∞ of the increment the iteration applied,
//!   m or rad (missing at the predictor, which applies none);
//! - `newton/log10/residual_tolerance`: log10 of `solver.newton.residual_tolerance`.

use super::plan::NEWTON_FIELDS;

/// The log10 series: (message field, entity path).
pub const LOG10_SERIES: [(&str, &str); 3] = [
    ("residual_norm_inf", "newton/log10/residual_norm_inf"),
    ("relative_residual", "newton/log10/relative_residual"),
    ("increment_norm_inf", "newton/log10/increment_norm_inf"),
];

/// Entity of the residual tolerance line.
pub const TOLERANCE_PATH: &str = "newton/log10/residual_tolerance";

/// Offsets of the [`LOG10_SERIES`] fields in a Newton iteration message (`None` when the
/// message lacks one).
pub fn log10_offsets() -> Vec<(Option<usize>, &'static str, &'static str)> {
    LOG10_SERIES
        .iter()
        .map(|(field, path)| {
            (
                NEWTON_FIELDS.iter().position(|f| f.0 == *field),
                *field,
                *path,
            )
        })
        .collect()
}

/// log10 of a norm; NaN (a gap in the plot) for 0, negative or non-finite values.
pub fn log10_of(v: f64) -> f64 {
    if v > 0.0 && v.is_finite() {
        v.log10()
    } else {
        f64::NAN
    }
}

/// The residual tolerance from a resolved run configuration (TOML), dimensionless.
pub fn residual_tolerance(resolved_config_toml: &str) -> Option<f64> {
    let value: toml::Value = toml::from_str(resolved_config_toml).ok()?;
    value
        .get("solver")?
        .get("newton")?
        .get("residual_tolerance")?
        .as_float()
        .filter(|t| *t > 0.0)
}

/// The markdown note on the norms, for `run/newton`.
pub fn norms_markdown(tolerance: Option<f64>) -> String {
    format!(
        "# Newton convergence\n\n\
         Select the **`newton_iteration`** timeline (one tick per iteration, continuous across \
         steps) in the time panel; `step` and `sim_time` are logged too.\n\n\
         - `newton/log10/residual_norm_inf`: log10 of the **∞-norm** of the residual R (the sum of \
         the resisting forces of every model, src/force/mod.rs) before the iteration's solve; \
         N on translational and N·m on rotational DOF.\n\
         - `newton/log10/relative_residual`: log10 of ‖R‖∞ divided by the **force scale**, the \
         largest absolute entry of any model component's force vector in that iteration (N or \
         N·m). The residual test is relative_residual ≤ residual_tolerance{}.\n\
         - `newton/log10/increment_norm_inf`: log10 of the ∞-norm of the displacement increment \
         δx the iteration applied, m or rad (none at the predictor). The increment test compares \
         it with increment_tolerance × max(‖x₁ − x₀‖∞, increment floor).\n\
         - `newton/iterations_per_step` (on `step`): Newton solves per accepted step; \
         `newton/iteration`: the index within its step (0 = predictor).\n",
        tolerance.map_or(String::new(), |t| format!(
            " = {t:e} (drawn as `newton/log10/residual_tolerance` = {:.2})",
            t.log10()
        ))
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log10_gaps_and_tolerance() {
        assert_eq!(log10_of(1e-8), -8.0);
        assert!(log10_of(0.0).is_nan() && log10_of(f64::INFINITY).is_nan());
        let toml = "[solver]\ndt_s = 1e-4\n[solver.newton]\nresidual_tolerance = 1e-9\n";
        assert_eq!(residual_tolerance(toml), Some(1e-9));
        assert_eq!(residual_tolerance("x = 1"), None);
        assert!(log10_offsets().iter().all(|(o, _, _)| o.is_some()));
    }
}
