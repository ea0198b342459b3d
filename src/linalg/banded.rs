//! Banded Cholesky (LU with partial pivoting when the tangent is not symmetric positive definite),
//! on a reverse Cuthill–McKee ordering, plus symmetric low-rank terms through the
//! Sherman–Morrison–Woodbury identity.
//!
//! A tangent whose band is exactly symmetric is first factored by Cholesky (`B = Uᵀ U`, half the
//! band, no pivoting, about a quarter of the LU's work); if that meets a non-positive pivot the
//! LU takes over on the untouched matrix, so indefinite tangents (softening springs, a negative
//! stiffness) still factor. The LU tracks, row by row, how far right the upper factor reaches:
//! without row interchanges U keeps the assembled half-bandwidth and the elimination and the
//! back substitution touch only that, half of the `2 · band` that partial pivoting may fill in
//! the worst case. The skipped entries are exact zeros, so the result is the same as the
//! full-width loops'.

use super::block_inverse::BlockInverse;
use super::{LinearError, LinearSystem, TangentSink};
use crate::dof::SparsityPattern;
use nalgebra::{DMatrix, DMatrixView, DVectorView, DVectorViewMut};
use std::cell::{Cell, RefCell};

/// The Newton tangent stored as a band (after reordering) plus a list of rank-one terms.
#[derive(Debug, Clone)]
pub struct BandedTangent {
    n: usize,
    /// `position[global] = internal index`.
    position: Vec<usize>,
    /// `order[internal] = global`.
    order: Vec<usize>,
    /// Whether `order` is the natural numbering (no permutation in the solves).
    identity_order: bool,
    /// Half-bandwidth of the assembled matrix (kl = ku = band).
    band: usize,
    /// Row-band storage: row i holds columns `i − band ..= i + 2·band` (room for pivoting fill).
    rows: Vec<f64>,
    width: usize,
    /// Multipliers of L: `lower[k·band + (i − k − 1)]`.
    lower: Vec<f64>,
    pivots: Vec<usize>,
    /// `reach[i]`: one past the last column of row i that may be non-zero (internal ordering);
    /// after factoring, the extent of row i of U.
    reach: Vec<usize>,
    /// Low-rank vectors `u_c` in the internal ordering, column-major `n × k`.
    low_rank_u: Vec<f64>,
    /// Their coefficients `C = diag(c)`.
    low_rank_c: Vec<f64>,
    /// Woodbury data (internal ordering, row-major `n × k`): `Y = U_B⁻ᵀ U` after a Cholesky,
    /// `Z = B⁻¹ U` after an LU; and the LU of `S = I + C YᵀY` or `I + C Uᵀ Z`.
    woodbury_z: Vec<f64>,
    woodbury_s: Option<nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>>,
    outside: Option<(usize, usize)>,
    /// Cholesky factor `B = Uᵀ U`: row i holds `U[i, i ..= i + band]` at `cholesky[i·(band + 1) + (j − i)]`
    /// (zeros past the last column).
    cholesky: Vec<f64>,
    /// Which factorization the last `factor` produced.
    method: Factorization,
    /// Internal positions of the DOF of the block being added.
    block_positions: Vec<usize>,
    /// Solve scratch: the right-hand side in the internal ordering, and `k` Woodbury weights.
    scratch: RefCell<(Vec<f64>, Vec<f64>)>,
    /// Solves with the current factorization so far.
    solves: Cell<usize>,
    /// Whether a dense `n × n` product costs fewer operations than a solve with the factor
    /// (many low-rank terms on a narrow band), set by `factor`.
    dense_pays: bool,
    /// The explicit inverse `J⁻¹` by its blocks, built from the factorization once it has
    /// served `n` solves and `dense_pays`: a modified Newton that keeps one tangent for a
    /// whole run then solves by matrix–vector products.
    inverse: RefCell<Option<BlockInverse>>,
}

/// Largest dimension for which an explicit inverse is kept (n² values: 8 MB at 1000).
const DENSE_INVERSE_MAX_DIMENSION: usize = 1000;

/// The factorization held by a [`BandedTangent`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Factorization {
    /// `B = Uᵀ U` (symmetric positive definite band).
    Cholesky,
    /// `P B = L U` with partial pivoting.
    Lu,
}

impl BandedTangent {
    /// A tangent for the given sparsity pattern (reordered by reverse Cuthill–McKee).
    pub fn new(pattern: &SparsityPattern) -> Self {
        let n = pattern.len();
        let order = pattern.reverse_cuthill_mckee();
        let natural: Vec<usize> = (0..n).collect();
        // keep the natural order when RCM does not narrow the band
        let order = if pattern.bandwidth(&order) < pattern.bandwidth(&natural) {
            order
        } else {
            natural
        };
        let band = pattern.bandwidth(&order);
        let mut position = vec![0; n];
        for (internal, &global) in order.iter().enumerate() {
            position[global] = internal;
        }
        let width = 3 * band + 1;
        let identity_order = order.iter().enumerate().all(|(i, &g)| i == g);
        Self {
            n,
            position,
            order,
            identity_order,
            band,
            rows: vec![0.0; n * width],
            width,
            lower: vec![0.0; n * band.max(1)],
            pivots: vec![0; n],
            reach: (0..n).map(|i| (i + band + 1).min(n)).collect(),
            low_rank_u: Vec::new(),
            low_rank_c: Vec::new(),
            woodbury_z: Vec::new(),
            woodbury_s: None,
            outside: None,
            cholesky: vec![0.0; n * (band + 1)],
            method: Factorization::Lu,
            block_positions: Vec::new(),
            scratch: RefCell::new((vec![0.0; n], Vec::new())),
            solves: Cell::new(0),
            dense_pays: false,
            inverse: RefCell::new(None),
        }
    }

    /// Multiply–adds of one solve with the current factorization (band sweeps plus the
    /// Woodbury correction).
    fn solve_operations(&self) -> usize {
        let n = self.n;
        let k = self.low_rank_c.len();
        let band = match self.method {
            Factorization::Cholesky => 2 * n * self.band,
            Factorization::Lu => n * self.band + (0..n).map(|i| self.reach[i] - i).sum::<usize>(),
        };
        let woodbury = if k > 0 { 2 * n * k + k * k } else { 0 };
        band + woodbury
    }

    /// `J⁻¹` column by column from the factorization, row-major.
    fn explicit_inverse(&self) -> Vec<f64> {
        let n = self.n;
        let mut inverse = vec![0.0; n * n];
        let mut column = vec![0.0; n];
        for j in 0..n {
            column.fill(0.0);
            column[j] = 1.0;
            self.factored_solve(&mut column);
            for (i, &x) in column.iter().enumerate() {
                inverse[i * n + j] = x;
            }
        }
        inverse
    }

    /// Half-bandwidth after reordering.
    pub fn half_bandwidth(&self) -> usize {
        self.band
    }

    #[inline]
    fn slot(&self, i: usize, j: usize) -> usize {
        // j − i + band in 0 ..= 3·band
        i * self.width + (j + self.band - i)
    }

    /// Index in `rows` of column 0 of row `i` (may be "negative" in spirit: only columns
    /// `i − band ..` are stored, so callers add a column index ≥ i − band).
    #[inline]
    fn row_base(&self, i: usize) -> usize {
        i * self.width + self.band - i
    }

    /// Solves with the current factor, one right-hand side (internal ordering).
    fn band_solve(&self, b: &mut [f64]) {
        match self.method {
            Factorization::Cholesky => self.cholesky_solve(b),
            Factorization::Lu => self.lu_solve(b),
        }
    }

    /// `Uᵀ y = b` by rows of U (column updates), then `U x = y` by rows (dot products).
    fn cholesky_solve(&self, b: &mut [f64]) {
        self.cholesky_forward(b);
        self.cholesky_backward(b);
    }

    /// `Uᵀ y = b` in place.
    fn cholesky_forward(&self, b: &mut [f64]) {
        let w = self.band + 1;
        for (i, row) in self.cholesky.chunks_exact(w).enumerate() {
            let (head, tail) = b.split_at_mut(i + 1);
            let yi = head[i] / row[0];
            head[i] = yi;
            for (bj, &u) in tail.iter_mut().zip(&row[1..]) {
                *bj -= u * yi;
            }
        }
    }

    /// `U x = y` in place. Each row's sum runs from the farthest column to the nearest, so it
    /// can start before the previous row's x is known (the rows' dependency chains overlap).
    fn cholesky_backward(&self, b: &mut [f64]) {
        let w = self.band + 1;
        for (i, row) in self.cholesky.chunks_exact(w).enumerate().rev() {
            let (head, tail) = b.split_at_mut(i + 1);
            let mut sum = head[i];
            for (&u, &xj) in row[1..].iter().zip(tail.iter()).rev() {
                sum -= u * xj;
            }
            head[i] = sum / row[0];
        }
    }

    /// [`BandedTangent::cholesky_forward`] on `k` right-hand sides stored row-major.
    fn cholesky_forward_many(&self, z: &mut [f64], k: usize) {
        let w = self.band + 1;
        for (i, row) in self.cholesky.chunks_exact(w).enumerate() {
            let (head, tail) = z.split_at_mut((i + 1) * k);
            let zi = &mut head[i * k..];
            let diagonal = row[0];
            for x in zi.iter_mut() {
                *x /= diagonal;
            }
            for (zj, &u) in tail.chunks_exact_mut(k).zip(&row[1..]) {
                for (x, &y) in zj.iter_mut().zip(zi.iter()) {
                    *x -= u * y;
                }
            }
        }
    }

    /// Forward elimination and back substitution with the LU factor.
    fn lu_solve(&self, b: &mut [f64]) {
        let n = self.n;
        let band = self.band;
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
            }
            let bk = b[k];
            if bk != 0.0 {
                let end = (k + band + 1).min(n);
                let multipliers = &self.lower[k * band..k * band + (end - k - 1)];
                for (bi, l) in b[k + 1..end].iter_mut().zip(multipliers) {
                    *bi -= l * bk;
                }
            }
        }
        for i in (0..n).rev() {
            let base = self.row_base(i);
            let end = self.reach[i];
            let (head, tail) = b.split_at_mut(i + 1);
            let mut sum = head[i];
            // farthest column first: the rows' dependency chains overlap (see cholesky_backward)
            for (u, bj) in self.rows[base + i + 1..base + end]
                .iter()
                .zip(&tail[..end - i - 1])
                .rev()
            {
                sum -= u * bj;
            }
            head[i] = sum / self.rows[base + i];
        }
    }

    /// [`BandedTangent::lu_solve`] on `k` right-hand sides at once, stored row-major
    /// (`z[i·k + c]`): the same operations per column, vectorised across columns.
    fn lu_solve_many(&self, z: &mut [f64], k: usize) {
        let n = self.n;
        let band = self.band;
        for step in 0..n {
            let p = self.pivots[step];
            if p != step {
                for c in 0..k {
                    z.swap(step * k + c, p * k + c);
                }
            }
            let end = (step + band + 1).min(n);
            let (head, tail) = z.split_at_mut((step + 1) * k);
            let zk = &head[step * k..];
            for (offset, &l) in self.lower[step * band..step * band + (end - step - 1)]
                .iter()
                .enumerate()
            {
                let zi = &mut tail[offset * k..(offset + 1) * k];
                for (x, &y) in zi.iter_mut().zip(zk) {
                    // the single-column solve skips b_k = 0; l · 0 = 0 changes nothing
                    *x -= l * y;
                }
            }
        }
        for i in (0..n).rev() {
            let base = self.row_base(i);
            let end = self.reach[i];
            let (head, tail) = z.split_at_mut((i + 1) * k);
            let zi = &mut head[i * k..];
            for (offset, &u) in self.rows[base + i + 1..base + end].iter().enumerate() {
                let zj = &tail[offset * k..(offset + 1) * k];
                for (x, &y) in zi.iter_mut().zip(zj) {
                    *x -= u * y;
                }
            }
            let diagonal = self.rows[base + i];
            for x in zi.iter_mut() {
                *x /= diagonal;
            }
        }
    }

    /// Solves `J x = rhs` in place with the factorization (band sweeps and Woodbury).
    fn factored_solve(&self, rhs: &mut [f64]) {
        let n = self.n;
        let mut scratch = self.scratch.borrow_mut();
        let (b, w) = &mut *scratch;
        if self.identity_order {
            b.copy_from_slice(&rhs[..n]);
        } else {
            for (bi, &g) in b.iter_mut().zip(&self.order) {
                *bi = rhs[g];
            }
        }
        match (&self.woodbury_s, self.method) {
            (None, _) => self.band_solve(b),
            (Some(lu), method) => {
                // Cholesky: x = U_B⁻¹ (y − Y S⁻¹ C Yᵀ y), y = U_B⁻ᵀ b;
                // LU: x = y − Z S⁻¹ C Uᵀ y, y = B⁻¹ b
                let k = self.low_rank_c.len();
                let vectors = match method {
                    Factorization::Cholesky => {
                        self.cholesky_forward(b);
                        &self.woodbury_z
                    }
                    Factorization::Lu => {
                        self.lu_solve(b);
                        &self.low_rank_u
                    }
                };
                w.clear();
                w.resize(k, 0.0);
                let mut weights = DVectorViewMut::from_slice(w, k);
                let y = DVectorView::from_slice(&b[..], n);
                if method == Factorization::Cholesky {
                    // Yᵀ y with Y row-major: Yᵀ is the column-major k × n view
                    weights.gemv(1.0, &DMatrixView::from_slice(vectors, k, n), &y, 0.0);
                } else {
                    weights.gemv_tr(1.0, &DMatrixView::from_slice(vectors, n, k), &y, 0.0);
                }
                for (x, c) in weights.iter_mut().zip(&self.low_rank_c) {
                    *x *= c;
                }
                if lu.solve_mut(&mut weights) {
                    let zt = DMatrixView::from_slice(&self.woodbury_z, k, n);
                    let mut y = DVectorViewMut::from_slice(b, n);
                    y.gemv_tr(-1.0, &zt, &weights, 1.0);
                }
                if method == Factorization::Cholesky {
                    self.cholesky_backward(b);
                }
            }
        }
        if self.identity_order {
            rhs[..n].copy_from_slice(b);
        } else {
            for (&bi, &g) in b.iter().zip(&self.order) {
                rhs[g] = bi;
            }
        }
    }

    /// The largest |entry| of the assembled band, or `NonFinite`.
    fn scan(&self) -> Result<f64, LinearError> {
        let mut scale = 0.0f64;
        let mut finite = true;
        for i in 0..self.n {
            let base = self.row_base(i);
            let first = i.saturating_sub(self.band);
            let end = (i + self.band + 1).min(self.n);
            for &x in &self.rows[base + first..base + end] {
                let a = x.abs();
                finite &= a <= f64::MAX;
                scale = scale.max(a);
            }
        }
        if finite {
            Ok(scale)
        } else {
            Err(LinearError::NonFinite)
        }
    }

    /// `B = Uᵀ U` into `cholesky`, from the upper band of `rows` (left untouched). False when
    /// the band is not exactly symmetric (a NaN makes it so) or a pivot is not positive (B is
    /// not positive definite; an infinity ends here too). Right-looking: row k of U updates the
    /// rows below it with contiguous row operations.
    fn factor_cholesky(&mut self) -> bool {
        let n = self.n;
        let band = self.band;
        let w = band + 1;
        let mut symmetric = true;
        for i in 0..n {
            let base = self.row_base(i);
            let end = (i + band + 1).min(n);
            let row = &mut self.cholesky[i * w..(i + 1) * w];
            // a_ij (row i, contiguous) against a_ji (column i: one row further, one slot left)
            let mut transposed = base + i;
            for (u, &a) in row.iter_mut().zip(&self.rows[base + i..base + end]) {
                symmetric &= a == self.rows[transposed];
                *u = a;
                transposed += self.width - 1;
            }
            row[end - i..].fill(0.0);
        }
        if !symmetric {
            return false;
        }
        for k in 0..n {
            let (done, rest) = self.cholesky.split_at_mut((k + 1) * w);
            let row_k = &mut done[k * w..];
            let d = row_k[0];
            if !(d > 0.0 && d.is_finite()) {
                return false;
            }
            let diagonal = d.sqrt();
            row_k[0] = diagonal;
            // one division per row, multiplications for its entries
            let inverse = 1.0 / diagonal;
            for u in row_k[1..].iter_mut() {
                *u *= inverse;
            }
            // a_ij −= u_ki u_kj for k < i ≤ j ≤ k + band: row i, columns i ..= k + band
            let below = band.min(n - k - 1);
            let row_k = &row_k[..];
            for ((offset, &uki), row_i) in row_k[1..=below]
                .iter()
                .enumerate()
                .zip(rest.chunks_exact_mut(w))
            {
                if uki != 0.0 {
                    for (a, &ukj) in row_i.iter_mut().zip(&row_k[offset + 1..]) {
                        *a -= uki * ukj;
                    }
                }
            }
        }
        true
    }

    fn factor_lu(&mut self, scale: f64) -> Result<(), LinearError> {
        let n = self.n;
        let band = self.band;
        for (i, r) in self.reach.iter_mut().enumerate() {
            *r = (i + band + 1).min(n);
        }
        for k in 0..n {
            let last_row = (k + band).min(n - 1);
            let mut p = k;
            let mut best = self.rows[self.slot(k, k)].abs();
            for i in (k + 1)..=last_row {
                let value = self.rows[self.slot(i, k)].abs();
                if value > best {
                    best = value;
                    p = i;
                }
            }
            if best <= scale * 1e-300 || best == 0.0 {
                return Err(LinearError::Singular {
                    index: k,
                    pivot: best,
                });
            }
            self.pivots[k] = p;
            if p != k {
                let last_col = self.reach[k].max(self.reach[p]);
                for j in k..last_col {
                    let a = self.slot(k, j);
                    let b = self.slot(p, j);
                    self.rows.swap(a, b);
                }
                self.reach.swap(k, p);
            }
            let row_k = self.row_base(k);
            let end_k = self.reach[k];
            let pivot = self.rows[row_k + k];
            for i in (k + 1)..=last_row {
                let sik = self.slot(i, k);
                let multiplier = self.rows[sik] / pivot;
                self.rows[sik] = 0.0;
                self.lower[k * band + (i - k - 1)] = multiplier;
                if multiplier != 0.0 {
                    // row k lies before row i in `rows` (k < i): split there; within row i,
                    // column j sits at offset j + band − i
                    let (upper, lower) = self.rows.split_at_mut(i * self.width);
                    let source = &upper[row_k + k + 1..row_k + end_k];
                    let target = &mut lower[k + 1 + band - i..end_k + band - i];
                    for (t, &s) in target.iter_mut().zip(source) {
                        *t -= multiplier * s;
                    }
                    self.reach[i] = self.reach[i].max(end_k);
                }
            }
        }
        Ok(())
    }

    /// The Woodbury data for `B + U C Uᵀ`. With `B = Uᵀ_B U_B` (Cholesky) it keeps
    /// `Y = U_B⁻ᵀ U` (one forward sweep) and `S = I + C YᵀY`; with the LU, `Z = B⁻¹ U` and
    /// `S = I + C Uᵀ Z`. Row-major `n × k` either way.
    fn factor_woodbury(&mut self) -> Result<(), LinearError> {
        let n = self.n;
        let k = self.low_rank_c.len();
        let mut z = std::mem::take(&mut self.woodbury_z);
        z.clear();
        z.resize(n * k, 0.0);
        for c in 0..k {
            for (i, &u) in self.low_rank_u[c * n..(c + 1) * n].iter().enumerate() {
                z[i * k + c] = u;
            }
        }
        // the column-major k × n view of z is its transpose
        let product = match self.method {
            Factorization::Cholesky => {
                self.cholesky_forward_many(&mut z, k);
                let yt = DMatrixView::from_slice(&z, k, n);
                yt * yt.transpose()
            }
            Factorization::Lu => {
                self.lu_solve_many(&mut z, k);
                let u = DMatrixView::from_slice(&self.low_rank_u, n, k);
                let zt = DMatrixView::from_slice(&z, k, n);
                // (Zᵀ U)ᵀ = Uᵀ Z
                (zt * u).transpose()
            }
        };
        let coefficients = &self.low_rank_c;
        let s = DMatrix::<f64>::from_fn(k, k, |r, c| {
            let identity = if r == c { 1.0 } else { 0.0 };
            identity + coefficients[r] * product[(r, c)]
        });
        self.woodbury_z = z;
        let lu = s.lu();
        if !lu.is_invertible() {
            return Err(LinearError::Singular {
                index: n,
                pivot: 0.0,
            });
        }
        self.woodbury_s = Some(lu);
        Ok(())
    }
}

impl TangentSink for BandedTangent {
    #[inline]
    fn add(&mut self, row: usize, col: usize, value: f64) {
        let i = self.position[row];
        let j = self.position[col];
        if i.abs_diff(j) > self.band {
            if self.outside.is_none() {
                self.outside = Some((row, col));
            }
            return;
        }
        let s = self.slot(i, j);
        self.rows[s] += value;
    }

    fn add_symmetric_rank_one(&mut self, u: &[f64], coefficient: f64) {
        if coefficient != 0.0 {
            let n = self.n;
            let start = self.low_rank_u.len();
            self.low_rank_u.resize(start + n, 0.0);
            let column = &mut self.low_rank_u[start..];
            for (&value, &internal) in u.iter().zip(&self.position) {
                column[internal] = value;
            }
            self.low_rank_c.push(coefficient);
        }
    }

    fn add_block(&mut self, dofs: &[usize], values: &[f64], scale: f64) {
        let m = dofs.len();
        let mut positions = std::mem::take(&mut self.block_positions);
        positions.clear();
        positions.extend(dofs.iter().map(|&g| self.position[g]));
        for ((&i, &row), row_values) in positions.iter().zip(dofs).zip(values.chunks_exact(m)) {
            let base = self.row_base(i);
            for ((&j, &col), &value) in positions.iter().zip(dofs).zip(row_values) {
                if value == 0.0 {
                    continue;
                }
                if i.abs_diff(j) > self.band {
                    if self.outside.is_none() {
                        self.outside = Some((row, col));
                    }
                    continue;
                }
                self.rows[base + j] += scale * value;
            }
        }
        self.block_positions = positions;
    }
}

impl LinearSystem for BandedTangent {
    fn dimension(&self) -> usize {
        self.n
    }

    fn clear(&mut self) {
        if self.method == Factorization::Cholesky {
            // the Cholesky left `rows` as assembled: only the band holds non-zeros
            for i in 0..self.n {
                let base = self.row_base(i);
                let first = i.saturating_sub(self.band);
                let end = (i + self.band + 1).min(self.n);
                self.rows[base + first..base + end].fill(0.0);
            }
        } else {
            self.rows.fill(0.0);
        }
        self.low_rank_u.clear();
        self.low_rank_c.clear();
        self.outside = None;
        self.woodbury_s = None;
        self.solves.set(0);
        *self.inverse.get_mut() = None;
    }

    fn factor(&mut self) -> Result<(), LinearError> {
        self.dense_pays = false;
        *self.inverse.get_mut() = None;
        if let Some((row, col)) = self.outside {
            return Err(LinearError::OutsidePattern { row, col });
        }
        // Cholesky when the band is exactly symmetric positive definite; a NaN makes it
        // unsymmetric and an infinity makes a pivot fail, so the LU path and its scan report
        // non-finite entries.
        if self.factor_cholesky() {
            self.method = Factorization::Cholesky;
        } else {
            self.method = Factorization::Lu;
            let scale = self.scan()?;
            self.factor_lu(scale)?;
        }
        if !self.low_rank_c.is_empty() {
            self.factor_woodbury()?;
        }
        self.solves.set(0);
        *self.inverse.get_mut() = None;
        self.dense_pays =
            self.n <= DENSE_INVERSE_MAX_DIMENSION && self.n * self.n < self.solve_operations();
        Ok(())
    }

    fn solve_in_place(&self, rhs: &mut [f64]) {
        let solves = self.solves.get() + 1;
        self.solves.set(solves);
        if !(self.dense_pays && solves > self.n) {
            self.factored_solve(rhs);
            return;
        }
        let mut inverse = self.inverse.borrow_mut();
        let inverse =
            inverse.get_or_insert_with(|| BlockInverse::new(&self.explicit_inverse(), self.n));
        inverse.apply(&mut rhs[..self.n]);
    }

    fn describe(&self) -> String {
        let method = match self.method {
            Factorization::Cholesky => "Cholesky",
            Factorization::Lu => "LU with partial pivoting",
        };
        format!(
            "banded {method} (Cholesky for a symmetric positive definite band, LU with partial pivoting otherwise), {} unknowns, half-bandwidth {} (reverse Cuthill–McKee), {} low-rank terms",
            self.n,
            self.band,
            self.low_rank_c.len()
        )
    }
}

#[cfg(test)]
#[path = "banded_tests.rs"]
mod tests;
