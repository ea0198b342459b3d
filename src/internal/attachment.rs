//! Where a device sits: the motion of its support as a linear row over global DOF.
//!
//! A point at offset arm `r` from the beam axis at hull node `j`, moving with the node as a rigid
//! section (small rotations), has the displacement `x_p = u_j + θ_j × r`. Its component along a
//! unit direction `e` is `x_p·e = e·u_j + θ_j·(r × e)`: a coefficient row `c = [e, r × e]` over the
//! node's six DOF (u, v, w, θx, θy, θz). A reaction `F` along `e` acts on the hull as the
//! generalized force `c F` (the force and its moment about the beam axis); this is the transpose
//! of the same row, so the coupling is energy-consistent by construction.
//!
//! An attachment is a list of (global DOF, coefficient) pairs, so a device can also sit on any
//! single DOF (a rigid-body test DOF of [`crate::force::point`], or another device's DOF).

use super::{format_vector, require_finite, InvalidField};
use crate::dof::{hull_dof, NodeDof, DOFS_PER_NODE};

/// The support motion of a device along its direction: `x_p = Σ c_i x_i` over global DOF `i`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Attachment {
    /// (global DOF, coefficient) pairs, each DOF once, no zero coefficients. The coefficient is
    /// dimensionless on a translation and in m/rad on a rotation (an arm).
    terms: Vec<(usize, f64)>,
}

impl Attachment {
    /// A support that moves exactly with global DOF `dof` (coefficient 1).
    pub fn dof(dof: usize) -> Self {
        Self {
            terms: vec![(dof, 1.0)],
        }
    }

    /// A support given by explicit (global DOF, coefficient) pairs. Repeated DOF are summed and
    /// zero coefficients dropped. Refused: a non-finite coefficient, or no non-zero coefficient.
    pub fn from_terms(terms: impl IntoIterator<Item = (usize, f64)>) -> Result<Self, InvalidField> {
        let mut merged: Vec<(usize, f64)> = Vec::new();
        for (dof, coefficient) in terms {
            require_finite(&format!("coefficient of DOF {dof}"), coefficient)?;
            match merged.iter_mut().find(|(d, _)| *d == dof) {
                Some((_, c)) => *c += coefficient,
                None => merged.push((dof, coefficient)),
            }
        }
        merged.retain(|&(_, c)| c != 0.0);
        if merged.is_empty() {
            return Err(InvalidField::new(
                "terms",
                "[]",
                "an attachment needs at least one non-zero coefficient",
            ));
        }
        merged.sort_by_key(|&(d, _)| d);
        Ok(Self { terms: merged })
    }

    /// A point of hull node `node` (of `hull_node_count` nodes) at offset `arm_m` (m, from the
    /// beam axis, hull axes: x forward, y port, z up) moving along `direction` (any non-zero
    /// vector; it is normalised). Coefficients `[e, r × e]` on the node's DOF `6j .. 6j+6`.
    ///
    /// Refused: a node that does not exist, a zero or non-finite direction, a non-finite arm.
    pub fn hull_point(
        node: usize,
        hull_node_count: usize,
        direction: [f64; 3],
        arm_m: [f64; 3],
    ) -> Result<Self, InvalidField> {
        if node >= hull_node_count {
            return Err(InvalidField::new(
                "node",
                node,
                format!(
                    "the hull has {hull_node_count} nodes (0 .. {}); no such node",
                    hull_node_count.saturating_sub(1)
                ),
            ));
        }
        let norm = (direction[0].powi(2) + direction[1].powi(2) + direction[2].powi(2)).sqrt();
        if !norm.is_finite() || norm == 0.0 {
            return Err(InvalidField::new(
                "direction",
                format_vector(direction),
                "must be a finite, non-zero vector",
            ));
        }
        if arm_m.iter().any(|c| !c.is_finite()) {
            return Err(InvalidField::new(
                "arm_m",
                format_vector(arm_m),
                "must be finite",
            ));
        }
        let e = direction.map(|c| c / norm);
        let r = arm_m;
        let moment_arm = [
            r[1] * e[2] - r[2] * e[1],
            r[2] * e[0] - r[0] * e[2],
            r[0] * e[1] - r[1] * e[0],
        ];
        let row = [
            e[0],
            e[1],
            e[2],
            moment_arm[0],
            moment_arm[1],
            moment_arm[2],
        ];
        debug_assert_eq!(row.len(), DOFS_PER_NODE);
        Self::from_terms(
            NodeDof::ALL
                .iter()
                .zip(row)
                .map(|(&d, c)| (hull_dof(node, d), c)),
        )
        .map_err(|_| {
            InvalidField::new(
                "direction",
                format_vector(direction),
                "gives no motion at the node",
            )
        })
    }

    /// The (global DOF, coefficient) pairs, sorted by DOF.
    pub fn terms(&self) -> &[(usize, f64)] {
        &self.terms
    }

    /// The global DOF the support moves with, sorted.
    pub fn dofs(&self) -> Vec<usize> {
        self.terms.iter().map(|&(d, _)| d).collect()
    }

    /// The largest global DOF index used.
    pub fn max_dof(&self) -> usize {
        self.terms.iter().map(|&(d, _)| d).max().unwrap_or(0)
    }

    /// `Σ c_i values[i]`: the support displacement (m), velocity (m/s) or acceleration (m/s²)
    /// along the direction, from the global displacement, velocity or acceleration vector.
    pub fn project(&self, values: &[f64]) -> f64 {
        self.terms.iter().map(|&(d, c)| c * values[d]).sum()
    }

    /// Adds `c_i · force` into `out[i]`: a force along the direction (N) as generalized forces
    /// on the global DOF (N on translations, N·m on rotations).
    pub fn spread(&self, force: f64, out: &mut [f64]) {
        for &(d, c) in &self.terms {
            out[d] += c * force;
        }
    }
}
