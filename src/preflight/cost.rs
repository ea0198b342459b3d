//! What a model will cost before it is built: DOF, band width, memory and time, from the
//! config alone, and the limit a run must stay under.
//!
//! The set-up is dominated by the dense eigen-solves of the dry (and, with `[hydro]`, the wet)
//! modes: several dense n × n matrices (n = 6 × nodes) at once, and a time that grows about as
//! n⁴ with this eigen-solver. The constants were measured on the project machine (2 shared
//! cores; uniform hull, `whipsim modes`): 100 elements (n = 606) 1.2 s and 17 MB, 200 elements
//! 21 s and 48 MB, 400 elements 288 s and 172 MB; a step of the banded solver costs about
//! 0.45 µs per DOF (50 elements, 2000 steps, 0.27 s). They are estimates, good to a factor of
//! about two.

use crate::config::RunConfig;
use crate::dof::DOFS_PER_NODE;
use crate::error::InvalidField;
use std::fmt;

/// Dense n × n matrices alive at once during a modal solve (measured: 3.7 at n = 2406).
const DENSE_MATRICES: f64 = 4.0;
/// Seconds of one modal solve at the reference size.
const MODAL_SECONDS_AT_REFERENCE: f64 = 1.2;
/// The reference size, DOF.
const MODAL_REFERENCE_DOFS: f64 = 606.0;
/// Growth exponent of the modal solve time with n (measured 3.8–4.1).
const MODAL_EXPONENT: f64 = 4.0;
/// Seconds per DOF of one step (banded solver, half-band 11), s.
const STEP_SECONDS_PER_DOF: f64 = 4.5e-7;
/// Half-bandwidth of the hull's banded tangent (two nodes of six DOF).
const HULL_HALF_BANDWIDTH: usize = 2 * DOFS_PER_NODE - 1;

/// The estimated cost of a run.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CostEstimate {
    /// Hull nodes.
    pub nodes: usize,
    /// Hull degrees of freedom (6 per node; internal devices add a few).
    pub dofs: usize,
    /// Half-bandwidth of the tangent, DOF.
    pub half_bandwidth: usize,
    /// Peak memory of the set-up (dense modal matrices), bytes.
    pub bytes: f64,
    /// Dense eigen-solves at set-up (dry, and wet with `[hydro]`).
    pub modal_solves: usize,
    /// Set-up time, s.
    pub setup_s: f64,
    /// Time per step, s.
    pub step_s: f64,
    /// Planned steps.
    pub steps: usize,
}

impl CostEstimate {
    /// The estimate for `config` (its hull description and solver), without building it.
    /// Refuses a hull whose node count cannot even be represented (`elements` near `usize::MAX`).
    pub fn of(config: &RunConfig) -> Result<Self, InvalidField> {
        let hull = &config.hull;
        let nodes = if let Some(u) = &hull.uniform {
            u.elements.checked_add(1).ok_or_else(|| {
                InvalidField::new("hull.uniform.elements", u.elements, "too many elements")
            })?
        } else if let Some(s) = &hull.stations {
            s.len()
        } else {
            crate::hull::default_submarine::stations().len()
        };
        let dofs = nodes.saturating_mul(DOFS_PER_NODE);
        let n = dofs as f64;
        let modal_solves = if config.hydro.is_some() { 2 } else { 1 };
        Ok(Self {
            nodes,
            dofs,
            half_bandwidth: HULL_HALF_BANDWIDTH,
            bytes: DENSE_MATRICES * n * n * 8.0,
            modal_solves,
            setup_s: modal_solves as f64
                * MODAL_SECONDS_AT_REFERENCE
                * (n / MODAL_REFERENCE_DOFS).powf(MODAL_EXPONENT),
            step_s: STEP_SECONDS_PER_DOF * n,
            steps: config.solver.steps(),
        })
    }

    /// Set-up plus every step, s.
    pub fn total_s(&self) -> f64 {
        self.setup_s + self.step_s * self.steps as f64
    }

    /// Whether the run is worth announcing before it starts (over 10 s or 1 GB).
    pub fn is_large(&self) -> bool {
        self.total_s() > 10.0 || self.bytes > 1e9
    }
}

impl fmt::Display for CostEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} nodes, {} DOF, half-band {}; set-up ≈ {} memory and ≈ {} ({} dense \
             eigen-solve{}); ≈ {} per step × {} steps ≈ {} in all",
            self.nodes,
            self.dofs,
            self.half_bandwidth,
            bytes_text(self.bytes),
            seconds_text(self.setup_s),
            self.modal_solves,
            if self.modal_solves == 1 { "" } else { "s" },
            seconds_text(self.step_s),
            self.steps,
            seconds_text(self.total_s())
        )
    }
}

/// The largest run accepted without asking.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizeLimit {
    /// Set-up memory, bytes.
    pub max_bytes: f64,
    /// Set-up time (the modal solves), s.
    pub max_setup_s: f64,
    /// Set-up and steps together, s.
    pub max_total_s: f64,
}

impl SizeLimit {
    /// Without `--allow-large`: 2 GB, 2 min of set-up, 2 h in all.
    pub const DEFAULT: SizeLimit = SizeLimit {
        max_bytes: 2e9,
        max_setup_s: 120.0,
        max_total_s: 7200.0,
    };
    /// With `--allow-large`: 16 GB (of the machine's 24), 12 h of set-up, 7 days in all.
    pub const LARGE: SizeLimit = SizeLimit {
        max_bytes: 16e9,
        max_setup_s: 43_200.0,
        max_total_s: 604_800.0,
    };

    /// The limit for `allow_large`.
    pub fn new(allow_large: bool) -> Self {
        if allow_large {
            Self::LARGE
        } else {
            Self::DEFAULT
        }
    }

    /// Refuses `estimate` past this limit (field `hull`, the estimate in the reason).
    pub fn check(&self, estimate: &CostEstimate) -> Result<(), InvalidField> {
        let over = if estimate.bytes > self.max_bytes {
            Some(format!("memory over {}", bytes_text(self.max_bytes)))
        } else if estimate.setup_s > self.max_setup_s {
            Some(format!("set-up over {}", seconds_text(self.max_setup_s)))
        } else if estimate.total_s() > self.max_total_s {
            Some(format!("run time over {}", seconds_text(self.max_total_s)))
        } else {
            None
        };
        match over {
            None => Ok(()),
            Some(what) => Err(InvalidField::new(
                "hull",
                format!("{} nodes", estimate.nodes),
                format!(
                    "the model is too large ({what}): {estimate}{}",
                    if *self == Self::DEFAULT {
                        "; pass --allow-large to raise the limit"
                    } else {
                        ""
                    }
                ),
            )),
        }
    }
}

fn bytes_text(b: f64) -> String {
    if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", b / 1e6)
    }
}

fn seconds_text(s: f64) -> String {
    if !s.is_finite() {
        "forever".to_string()
    } else if s >= 86_400.0 {
        format!("{:.1} days", s / 86_400.0)
    } else if s >= 3600.0 {
        format!("{:.1} h", s / 3600.0)
    } else if s >= 1.0 {
        format!("{s:.1} s")
    } else {
        format!("{:.2} ms", s * 1e3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(elements: usize) -> RunConfig {
        let text = format!(
            "[hull.uniform]\nlength_m = 70.0\nelements = {elements}\nyoungs_modulus_pa = 2.1e11\n\
             shear_modulus_pa = 8.08e10\narea_m2 = 0.77\nsecond_moment_y_m4 = 4.7\n\
             second_moment_z_m4 = 4.7\ntorsion_constant_m4 = 9.4\n\
             mass_per_length_kg_per_m = 39447.0\npolar_inertia_per_length_kg_m = 4.8e5\n\
             outer_diameter_m = 7.0\n"
        );
        RunConfig::from_toml(&text, "t").unwrap()
    }

    #[test]
    fn estimates_and_limits() {
        let small = CostEstimate::of(&uniform(100)).unwrap();
        assert_eq!(small.dofs, 606);
        assert!((small.setup_s - 1.2).abs() < 1e-9);
        assert!(SizeLimit::DEFAULT.check(&small).is_ok());
        // the cases: 10 000 elements wanted one 28.8 GB matrix; 1000 hang
        for elements in [1000, 3000, 10_000, i64::MAX as usize] {
            let e = CostEstimate::of(&uniform(elements)).unwrap();
            let refused = SizeLimit::DEFAULT.check(&e).unwrap_err();
            assert!(refused.reason.contains("--allow-large"), "{refused}");
        }
        let huge = CostEstimate::of(&uniform(10_000)).unwrap();
        assert!(SizeLimit::LARGE.check(&huge).is_err());
        let mut overflow = uniform(6);
        if let Some(u) = overflow.hull.uniform.as_mut() {
            u.elements = usize::MAX;
        }
        assert!(CostEstimate::of(&overflow).is_err());
    }
}
