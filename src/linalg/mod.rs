//! Linear algebra for the Newton tangent: where models write their Jacobians
//! ([`TangentSink`]) and how the solver factors them ([`LinearSystem`]).
//!
//! Two implementations: [`BandedTangent`] (a reverse Cuthill–McKee reordering, a banded Cholesky
//! when the band is symmetric positive definite, else a banded LU with
//! partial pivoting, and the Sherman–Morrison–Woodbury identity for symmetric low-rank terms such
//! as modal damping) and [`DenseTangent`] (a dense LU, the reference and the thesis' method).

mod banded;
mod block_inverse;
mod dense;
pub mod lanes;
mod symmetric_band;
mod symmetric_form;

pub use banded::BandedTangent;
pub use dense::DenseTangent;
pub use symmetric_band::SymmetricBandMatrix;
pub use symmetric_form::SymmetricForm;

/// Where a force model adds its tangent contributions, on the global DOF numbering.
pub trait TangentSink {
    /// Adds `value` to entry (`row`, `col`). The pair must have been declared in the model's
    /// sparsity pattern; an undeclared entry is reported when the tangent is factored.
    fn add(&mut self, row: usize, col: usize, value: f64);

    /// Adds the symmetric rank-one term `coefficient · u uᵀ` (u of global length). Used for
    /// modal damping, whose matrix is full but of low rank.
    fn add_symmetric_rank_one(&mut self, u: &[f64], coefficient: f64);

    /// Adds a dense block: `values` is row-major `dofs.len() × dofs.len()`, scaled by `scale`.
    fn add_block(&mut self, dofs: &[usize], values: &[f64], scale: f64) {
        let n = dofs.len();
        for (r, &i) in dofs.iter().enumerate() {
            for (c, &j) in dofs.iter().enumerate() {
                let value = values[r * n + c];
                if value != 0.0 {
                    self.add(i, j, scale * value);
                }
            }
        }
    }
}

/// Failure of the linear solve.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
pub enum LinearError {
    /// A zero (or non-finite) pivot: the tangent is singular.
    #[error("the tangent is singular: pivot {pivot:e} at elimination step {index}")]
    Singular {
        /// Elimination step (in the solver's internal ordering).
        index: usize,
        /// The offending pivot value.
        pivot: f64,
    },
    /// A model wrote an entry it had not declared in its sparsity pattern.
    #[error("tangent entry ({row}, {col}) is outside the declared sparsity pattern")]
    OutsidePattern {
        /// Global row.
        row: usize,
        /// Global column.
        col: usize,
    },
    /// The tangent holds a NaN or infinity.
    #[error("the tangent holds a non-finite entry")]
    NonFinite,
}

/// A tangent that can be cleared, assembled into, factored and solved with.
pub trait LinearSystem: TangentSink + Send {
    /// Number of unknowns.
    fn dimension(&self) -> usize;
    /// Sets every entry (and every low-rank term) to zero.
    fn clear(&mut self);
    /// Factors the assembled matrix.
    fn factor(&mut self) -> Result<(), LinearError>;
    /// Solves `J x = rhs` in place with the last factorization.
    fn solve_in_place(&self, rhs: &mut [f64]);
    /// A short description (`"banded LU, half-bandwidth 11"`).
    fn describe(&self) -> String;
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::dof::SparsityPattern;

    /// A uniform pseudo-random number in [−½, ½) from a 64-bit LCG (the linear-algebra tests'
    /// matrices).
    pub(crate) fn random(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    }

    #[test]
    fn banded_and_dense_agree_on_a_nonsymmetric_band_with_low_rank_terms() {
        let n = 30;
        let mut pattern = SparsityPattern::new(n);
        for i in 0..n {
            for j in i..(i + 4).min(n) {
                pattern.couple(i, j);
            }
        }
        // a device DOF far away in the natural numbering
        pattern.couple(0, n - 1);
        let mut banded = BandedTangent::new(&pattern);
        let mut dense = DenseTangent::new(n);
        let mut seed = 7u64;
        for sink in [&mut banded as &mut dyn TangentSink, &mut dense] {
            let mut s = seed;
            for i in 0..n {
                for j in i.saturating_sub(3)..(i + 4).min(n) {
                    let value = random(&mut s) + if i == j { 4.0 } else { 0.0 };
                    sink.add(i, j, value);
                }
            }
            sink.add(0, n - 1, 0.7);
            sink.add(n - 1, 0, -0.3);
            let u: Vec<f64> = (0..n).map(|_| random(&mut s)).collect();
            sink.add_symmetric_rank_one(&u, 2.5);
            let w: Vec<f64> = (0..n).map(|_| random(&mut s)).collect();
            sink.add_symmetric_rank_one(&w, 0.5);
        }
        seed += 1;
        banded.factor().expect("banded factor");
        dense.factor().expect("dense factor");
        let rhs: Vec<f64> = (0..n).map(|_| random(&mut seed)).collect();
        let mut xb = rhs.clone();
        let mut xd = rhs.clone();
        banded.solve_in_place(&mut xb);
        dense.solve_in_place(&mut xd);
        for i in 0..n {
            assert!((xb[i] - xd[i]).abs() < 1e-10, "{i}: {} vs {}", xb[i], xd[i]);
        }
        // the natural order has band n − 1 because of the corner entry; RCM brings it near 2×3
        assert!(banded.half_bandwidth() <= 7, "{}", banded.describe());
    }

    #[test]
    fn outside_pattern_is_reported() {
        let pattern = SparsityPattern::new(5);
        let mut banded = BandedTangent::new(&pattern);
        for i in 0..5 {
            banded.add(i, i, 1.0);
        }
        banded.add(0, 4, 1.0);
        assert_eq!(
            banded.factor(),
            Err(LinearError::OutsidePattern { row: 0, col: 4 })
        );
    }

    #[test]
    fn singular_is_reported() {
        let pattern = SparsityPattern::new(3);
        let mut banded = BandedTangent::new(&pattern);
        banded.add(0, 0, 1.0);
        banded.add(2, 2, 1.0);
        assert!(matches!(banded.factor(), Err(LinearError::Singular { .. })));
    }
}
