//! The explicit inverse of a factored tangent, kept by the blocks of DOF it couples, for a
//! modified Newton that reuses one tangent for many solves (see
//! [`super::banded::BandedTangent`]): a solve is then a matrix–vector product per block.

use super::lanes::matvec4;

/// `J⁻¹` split into the blocks of DOF it couples: DOF i and j share a block when
/// `J⁻¹[i, j]` or `J⁻¹[j, i]` is not exactly zero (connected components), so the product
/// skips only exact zeros. A hull whose planes decouple (bending in y, in z with the axial
/// motion, torsion) gives three blocks holding 5 600 of the 14 400 entries.
#[derive(Debug, Clone)]
pub(super) struct BlockInverse {
    pub(super) blocks: Vec<InverseBlock>,
    /// Scratch: one block's right-hand side and product.
    gathered: Vec<f64>,
    product: Vec<f64>,
}

/// One block of [`BlockInverse`].
#[derive(Debug, Clone)]
pub(super) struct InverseBlock {
    /// Global DOF, ascending.
    pub(super) dofs: Vec<usize>,
    /// `J⁻¹` restricted to `dofs`, row-major.
    values: Vec<f64>,
}

impl BlockInverse {
    /// The blocks of the row-major `n × n` inverse.
    pub(super) fn new(inverse: &[f64], n: usize) -> Self {
        // union–find over the non-zero entries
        let mut parent: Vec<usize> = (0..n).collect();
        fn root(parent: &mut [usize], mut i: usize) -> usize {
            while parent[i] != i {
                parent[i] = parent[parent[i]];
                i = parent[i];
            }
            i
        }
        for i in 0..n {
            for j in 0..n {
                if inverse[i * n + j] != 0.0 {
                    let (a, b) = (root(&mut parent, i), root(&mut parent, j));
                    if a != b {
                        parent[a.max(b)] = a.min(b);
                    }
                }
            }
        }
        let mut blocks: Vec<InverseBlock> = Vec::new();
        let mut block_of_root = vec![usize::MAX; n];
        for i in 0..n {
            let r = root(&mut parent, i);
            if block_of_root[r] == usize::MAX {
                block_of_root[r] = blocks.len();
                blocks.push(InverseBlock {
                    dofs: Vec::new(),
                    values: Vec::new(),
                });
            }
            blocks[block_of_root[r]].dofs.push(i);
        }
        for b in &mut blocks {
            for &i in &b.dofs {
                b.values.extend(b.dofs.iter().map(|&j| inverse[i * n + j]));
            }
        }
        let largest = blocks.iter().map(|b| b.dofs.len()).max().unwrap_or(0);
        Self {
            blocks,
            gathered: Vec::with_capacity(largest),
            product: Vec::with_capacity(largest),
        }
    }

    /// `x = J⁻¹ b` in place, block by block (each row a `dot4` over its block's columns).
    pub(super) fn apply(&mut self, rhs: &mut [f64]) {
        let (gathered, product) = (&mut self.gathered, &mut self.product);
        for b in &self.blocks {
            let m = b.dofs.len();
            gathered.clear();
            gathered.extend(b.dofs.iter().map(|&i| rhs[i]));
            product.clear();
            product.resize(m, 0.0);
            matvec4(&b.values, gathered, product);
            for (&i, &x) in b.dofs.iter().zip(product.iter()) {
                rhs[i] = x;
            }
        }
    }

    /// Entries kept.
    #[cfg(test)]
    pub(super) fn stored(&self) -> usize {
        self.blocks.iter().map(|b| b.values.len()).sum()
    }
}
