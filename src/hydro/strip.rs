//! Strip geometry: one strip per hull node, its section and tributary length, and the element
//! shape-function integrals that distribute the inertia terms over the hull.

use super::config::MassDistribution;
use crate::error::InvalidField;
use std::f64::consts::PI;

/// The hull as the hydrodynamic model needs it: plain data from the hull module.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HullSections {
    /// Undeformed x position of every hull node, m, strictly increasing (node j owns global DOF
    /// 6j..6j+6).
    pub node_x_m: Vec<f64>,
    /// Outer diameter of the hull at every node, m (> 0).
    pub diameter_m: Vec<f64>,
    /// Depth of the hull axis below the free surface, m (> half the largest diameter: the hull
    /// must be submerged).
    pub axis_depth_m: f64,
}

/// One beam element between two consecutive strip nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Element {
    /// First node.
    pub first: usize,
    /// Second node (first + 1).
    pub second: usize,
    /// Length, m.
    pub length: f64,
}

/// The strips derived from [`HullSections`].
#[derive(Debug, Clone, PartialEq)]
pub struct StripGeometry {
    /// Undeformed node x, m.
    pub node_x: Vec<f64>,
    /// Diameter D, m.
    pub diameter: Vec<f64>,
    /// Section area πD²/4, m².
    pub area: Vec<f64>,
    /// Tributary length ℓ (half of each adjacent element), m.
    pub tributary_length: Vec<f64>,
    /// Axis depth h below the free surface, m.
    pub axis_depth: f64,
    /// Elements between consecutive nodes.
    pub elements: Vec<Element>,
}

impl StripGeometry {
    /// Checks the sections and derives the strips. Refuses fewer than two nodes, non-increasing
    /// x, a diameter ≤ 0, and a hull that is not fully below the free surface.
    pub fn new(hull: &HullSections) -> Result<Self, InvalidField> {
        let n = hull.node_x_m.len();
        if n < 2 {
            return Err(InvalidField::new(
                "node_x_m",
                format!("{n} nodes"),
                "at least two hull nodes are needed for tributary lengths",
            ));
        }
        if hull.diameter_m.len() != n {
            return Err(InvalidField::new(
                "diameter_m",
                format!("{} values", hull.diameter_m.len()),
                format!("one diameter per hull node is needed ({n} nodes)"),
            ));
        }
        for (j, &x) in hull.node_x_m.iter().enumerate() {
            if !x.is_finite() {
                return Err(InvalidField::new(
                    format!("node_x_m[{j}]"),
                    x,
                    "must be finite",
                ));
            }
        }
        for j in 1..n {
            if hull.node_x_m[j] <= hull.node_x_m[j - 1] {
                return Err(InvalidField::new(
                    format!("node_x_m[{j}]"),
                    hull.node_x_m[j],
                    "node positions must increase strictly",
                ));
            }
        }
        for (j, &d) in hull.diameter_m.iter().enumerate() {
            if !(d.is_finite() && d > 0.0) {
                return Err(InvalidField::new(
                    format!("diameter_m[{j}]"),
                    d,
                    "the diameter must be a finite number > 0",
                ));
            }
        }
        let h = hull.axis_depth_m;
        let d_max = hull.diameter_m.iter().cloned().fold(0.0, f64::max);
        if !(h.is_finite() && h > 0.5 * d_max) {
            return Err(InvalidField::new(
                "axis_depth_m",
                h,
                format!(
                    "the hull must be fully submerged: the axis depth must exceed half the \
                     largest diameter ({} m); the top of the hull would be at or above the free \
                     surface",
                    0.5 * d_max
                ),
            ));
        }
        let elements: Vec<Element> = (0..n - 1)
            .map(|i| Element {
                first: i,
                second: i + 1,
                length: hull.node_x_m[i + 1] - hull.node_x_m[i],
            })
            .collect();
        let mut tributary = vec![0.0; n];
        for e in &elements {
            tributary[e.first] += 0.5 * e.length;
            tributary[e.second] += 0.5 * e.length;
        }
        Ok(Self {
            node_x: hull.node_x_m.clone(),
            diameter: hull.diameter_m.clone(),
            area: hull.diameter_m.iter().map(|d| 0.25 * PI * d * d).collect(),
            tributary_length: tributary,
            axis_depth: h,
            elements,
        })
    }

    /// Number of strips (hull nodes).
    pub fn len(&self) -> usize {
        self.node_x.len()
    }

    /// Always false (at least two strips).
    pub fn is_empty(&self) -> bool {
        self.node_x.is_empty()
    }

    /// Hull length (first to last node), m.
    pub fn hull_length(&self) -> f64 {
        self.node_x[self.len() - 1] - self.node_x[0]
    }

    /// Largest diameter, m.
    pub fn max_diameter(&self) -> f64 {
        self.diameter.iter().cloned().fold(0.0, f64::max)
    }

    /// Displaced volume Σ Aℓ, m³.
    pub fn displaced_volume(&self) -> f64 {
        self.area
            .iter()
            .zip(&self.tributary_length)
            .map(|(a, l)| a * l)
            .sum()
    }
}

/// Shape-function integrals of one element for a quantity with per-length coefficient c_i at
/// the first node and c_j at the second (kg/m for masses).
///
/// Bending, on the element vector (d₁, s₁, d₂, s₂) of a normal translation d and its slope
/// s = dd/dx: `mass` is the matrix of ∫ c Nᵀ N dx and `load` (4 × 2) maps nodal values of a
/// distributed field, interpolated linearly between the nodes, to ∫ c Nᵀ q dx. Axial, on
/// (u₁, u₂): `axial` serves as both (linear shape functions). Consistent: c is the element mean,
/// N the Hermite cubics; lumped: each node takes c_node·L/2 on its translation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementIntegrals {
    /// Bending mass matrix, kg (translations) and kg·m, kg·m² (slopes).
    pub mass: [[f64; 4]; 4],
    /// Bending load matrix, kg (translation rows) and kg·m (slope rows).
    pub load: [[f64; 2]; 4],
    /// Axial mass / load matrix, kg.
    pub axial: [[f64; 2]; 2],
}

impl ElementIntegrals {
    /// The integrals for `distribution`, element `length` (m) and end coefficients (kg/m).
    pub fn new(distribution: MassDistribution, length: f64, c_first: f64, c_second: f64) -> Self {
        let l = length;
        match distribution {
            MassDistribution::Consistent => {
                let c = 0.5 * (c_first + c_second);
                let m = c * l / 420.0;
                let mass = [
                    [156.0 * m, 22.0 * l * m, 54.0 * m, -13.0 * l * m],
                    [
                        22.0 * l * m,
                        4.0 * l * l * m,
                        13.0 * l * m,
                        -3.0 * l * l * m,
                    ],
                    [54.0 * m, 13.0 * l * m, 156.0 * m, -22.0 * l * m],
                    [
                        -13.0 * l * m,
                        -3.0 * l * l * m,
                        -22.0 * l * m,
                        4.0 * l * l * m,
                    ],
                ];
                let q = c * l;
                let load = [
                    [7.0 / 20.0 * q, 3.0 / 20.0 * q],
                    [l / 20.0 * q, l / 30.0 * q],
                    [3.0 / 20.0 * q, 7.0 / 20.0 * q],
                    [-l / 30.0 * q, -l / 20.0 * q],
                ];
                let axial = [[q / 3.0, q / 6.0], [q / 6.0, q / 3.0]];
                Self { mass, load, axial }
            }
            MassDistribution::Lumped => {
                let (mi, mj) = (0.5 * c_first * l, 0.5 * c_second * l);
                let mut mass = [[0.0; 4]; 4];
                mass[0][0] = mi;
                mass[2][2] = mj;
                let mut load = [[0.0; 2]; 4];
                load[0][0] = mi;
                load[2][1] = mj;
                let axial = [[mi, 0.0], [0.0, mj]];
                Self { mass, load, axial }
            }
        }
    }
}
