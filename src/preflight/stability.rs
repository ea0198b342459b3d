//! Newmark stability (Hughes, *The Finite Element Method*, §9.1; Chopra, *Dynamics of
//! Structures*, §5.4).
//!
//! For linear undamped systems the Newmark family is unconditionally stable when
//! `2β ≥ γ ≥ ½`; with `γ ≥ ½` and `2β < γ` it is stable only while
//! `Δt·ω_max ≤ Ω_crit = 1/√(γ/2 − β)` (physical damping raises the limit slightly, so the
//! undamped one is the safe bound). `β ≥ (γ + ½)²/4` adds the best high-frequency dissipation
//! of the unconditionally stable set. γ < ½ lets energy grow and is refused by the field ranges.

use crate::error::InvalidField;

/// How a pair (γ, β) is stable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewmarkStability {
    /// `2β ≥ γ ≥ ½`: any Δt.
    Unconditional,
    /// `γ ≥ ½`, `2β < γ`: while `Δt·ω_max ≤ omega_dt_critical`.
    Conditional {
        /// Ω_crit = 1/√(γ/2 − β), dimensionless (rad).
        omega_dt_critical: f64,
    },
}

impl NewmarkStability {
    /// The stability of Newmark (γ, β) (both dimensionless; γ ≥ ½ assumed).
    pub fn of(gamma: f64, beta: f64) -> Self {
        if 2.0 * beta >= gamma {
            NewmarkStability::Unconditional
        } else {
            NewmarkStability::Conditional {
                omega_dt_critical: 1.0 / (0.5 * gamma - beta).sqrt(),
            }
        }
    }
}

/// Checks (γ, β) with step `dt` (s) against the model's highest circular frequency
/// `omega_max` (rad/s). Unconditionally stable: `Ok(None)`. Conditionally stable within the
/// limit: `Ok(Some(note))` naming the limit. Past it: refused at `solver.dt_s`, with the limit.
pub fn check_newmark(
    gamma: f64,
    beta: f64,
    dt: f64,
    omega_max: f64,
) -> Result<Option<String>, InvalidField> {
    let NewmarkStability::Conditional { omega_dt_critical } = NewmarkStability::of(gamma, beta)
    else {
        return Ok(None);
    };
    let limit = if omega_max > 0.0 {
        omega_dt_critical / omega_max
    } else {
        f64::INFINITY
    };
    let text = format!(
        "Newmark γ = {gamma}, β = {beta} has 2β < γ: stable only while Δt·ω_max ≤ \
         Ω_crit = 1/√(γ/2 − β) = {omega_dt_critical:.4}; the model's highest frequency \
         ω_max = {omega_max:.4e} rad/s ({:.4e} Hz) allows Δt ≤ {limit:.4e} s \
         (2β ≥ γ is stable for any Δt)",
        omega_max / (2.0 * std::f64::consts::PI)
    );
    if dt * omega_max > omega_dt_critical {
        Err(InvalidField::new(
            "solver.dt_s",
            dt,
            format!("unstable: {text}"),
        ))
    } else {
        Ok(Some(format!("conditionally stable: {text}; Δt = {dt} s")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_textbook_limits() {
        // average acceleration and Fox–Goodwin/linear acceleration
        assert_eq!(
            NewmarkStability::of(0.5, 0.25),
            NewmarkStability::Unconditional
        );
        assert_eq!(
            NewmarkStability::of(0.6, 0.3025),
            NewmarkStability::Unconditional
        );
        // linear acceleration: Ω_crit = √12 = 3.464; central difference (β → 0): 2
        let NewmarkStability::Conditional { omega_dt_critical } =
            NewmarkStability::of(0.5, 1.0 / 6.0)
        else {
            panic!("conditional");
        };
        assert!((omega_dt_critical - 12f64.sqrt()).abs() < 1e-12);
        let NewmarkStability::Conditional { omega_dt_critical } = NewmarkStability::of(0.5, 1e-300)
        else {
            panic!("conditional");
        };
        assert!((omega_dt_critical - 2.0).abs() < 1e-12);
        assert!(check_newmark(0.5, 1.0 / 6.0, 1.0, 3.0).unwrap().is_some());
        let e = check_newmark(0.5, 1.0 / 6.0, 1.0, 3.5).unwrap_err();
        assert_eq!(e.path, "solver.dt_s");
        assert!(e.reason.contains("Ω_crit"), "{e}");
    }
}
