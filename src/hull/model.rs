//! The assembled free–free hull beam: one element per station interval, 6 DOF per node.

use super::element::{BeamElement, BeamTheory, MassFormulation, ELEMENT_DOFS};
use super::station::Station;
use crate::dof::{hull_dof, NodeDof, DOFS_PER_NODE};
use crate::error::ConfigError;
use crate::linalg::SymmetricBandMatrix;

/// Shortest element accepted, as a fraction of the hull's length: shorter ones make the
/// stiffness ill-conditioned past what Newton converges on (measured: 1e-6 m in a 70 m hull runs,
/// 1e-9 m fails at step 2) and are never meant.
const SHORTEST_ELEMENT_FRACTION: f64 = 1e-6;
/// Internal loads at one hull station, from the elastic element end forces.
///
/// Sign: the resultant the forward part of the hull exerts on the aft part across the section
/// (positive along +x, +y, +z and right-handed about them).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct SectionLoads {
    /// Station position, m.
    pub x_m: f64,
    /// Axial force, N.
    pub axial_n: f64,
    /// Vertical shear force (along z), N.
    pub vertical_shear_n: f64,
    /// Lateral shear force (along y), N.
    pub lateral_shear_n: f64,
    /// Torque about x, N·m.
    pub torque_nm: f64,
    /// Vertical bending moment (about y, bending in the x–z plane), N·m.
    pub vertical_moment_nm: f64,
    /// Lateral bending moment (about z, bending in the x–y plane), N·m.
    pub lateral_moment_nm: f64,
}

impl SectionLoads {
    /// The recorded quantities with their names, in order.
    pub const QUANTITIES: [&'static str; 6] = [
        "axial_n",
        "vertical_shear_n",
        "lateral_shear_n",
        "torque_nm",
        "vertical_moment_nm",
        "lateral_moment_nm",
    ];

    /// The values of [`SectionLoads::QUANTITIES`], in order.
    pub fn values(&self) -> [f64; 6] {
        [
            self.axial_n,
            self.vertical_shear_n,
            self.lateral_shear_n,
            self.torque_nm,
            self.vertical_moment_nm,
            self.lateral_moment_nm,
        ]
    }
}

/// The hull beam.
#[derive(Debug, Clone)]
pub struct Hull {
    stations: Vec<Station>,
    elements: Vec<BeamElement>,
    theory: BeamTheory,
    mass_formulation: MassFormulation,
    stiffness: SymmetricBandMatrix,
    mass: SymmetricBandMatrix,
}

impl Hull {
    /// Builds the hull from at least two stations ordered by increasing x.
    pub fn new(
        stations: Vec<Station>,
        theory: BeamTheory,
        mass_formulation: MassFormulation,
    ) -> Result<Self, ConfigError> {
        if stations.len() < 2 {
            return Err(ConfigError::invalid(
                "hull.stations",
                format!("{} station(s)", stations.len()),
                "a beam needs at least two stations",
            ));
        }
        for (i, s) in stations.iter().enumerate() {
            s.validate(&format!("hull.stations[{i}]"))?;
        }
        for i in 1..stations.len() {
            let length = stations[i].x_m - stations[i - 1].x_m;
            if length.is_nan() || length <= 0.0 {
                return Err(ConfigError::invalid(
                    format!("hull.stations[{i}].x_m"),
                    stations[i].x_m,
                    format!(
                        "stations must be ordered by increasing x: element length {length} m is not positive"
                    ),
                ));
            }
        }
        // an element of a millionth of the hull's length is a station written twice or a typo
        // (a 1e-9 m element in a 70 m hull made step 2 fail to converge, with no word of why)
        let overall = stations[stations.len() - 1].x_m - stations[0].x_m;
        for i in 1..stations.len() {
            let length = stations[i].x_m - stations[i - 1].x_m;
            if length < SHORTEST_ELEMENT_FRACTION * overall {
                return Err(ConfigError::invalid(
                    format!("hull.stations[{i}].x_m"),
                    stations[i].x_m,
                    format!(
                        "element {} (stations {} to {i}) is {length:e} m long, under {:e} of the \
                         hull's {overall} m: a station written twice, or a typo?",
                        i - 1,
                        i - 1,
                        SHORTEST_ELEMENT_FRACTION
                    ),
                ));
            }
        }
        let elements: Vec<BeamElement> = stations
            .windows(2)
            .map(|w| BeamElement::new(&w[0], &w[1], theory, mass_formulation))
            .collect();
        let n = stations.len() * DOFS_PER_NODE;
        let band = 2 * DOFS_PER_NODE - 1;
        let mut stiffness = SymmetricBandMatrix::zeros(n, band);
        let mut mass = SymmetricBandMatrix::zeros(n, band);
        for (e, element) in elements.iter().enumerate() {
            let base = e * DOFS_PER_NODE;
            for i in 0..ELEMENT_DOFS {
                for j in i..ELEMENT_DOFS {
                    let (gi, gj) = (base + i, base + j);
                    if gi == gj || i < j {
                        stiffness.add_symmetric(gi, gj, element.stiffness[i * 12 + j]);
                        mass.add_symmetric(gi, gj, element.mass[i * 12 + j]);
                    }
                }
            }
        }
        Ok(Self {
            stations,
            elements,
            theory,
            mass_formulation,
            stiffness,
            mass,
        })
    }

    /// The stations.
    pub fn stations(&self) -> &[Station] {
        &self.stations
    }

    /// The elements.
    pub fn elements(&self) -> &[BeamElement] {
        &self.elements
    }

    /// Bending theory used.
    pub fn theory(&self) -> BeamTheory {
        self.theory
    }

    /// Mass formulation used.
    pub fn mass_formulation(&self) -> MassFormulation {
        self.mass_formulation
    }

    /// Number of nodes (= stations).
    pub fn node_count(&self) -> usize {
        self.stations.len()
    }

    /// Number of hull DOF (6 per node).
    pub fn dof_count(&self) -> usize {
        self.stations.len() * DOFS_PER_NODE
    }

    /// Node positions along the axis, m.
    pub fn node_x(&self) -> Vec<f64> {
        self.stations.iter().map(|s| s.x_m).collect()
    }

    /// Outer diameter at each node, m.
    pub fn node_diameters(&self) -> Vec<f64> {
        self.stations.iter().map(|s| s.outer_diameter_m).collect()
    }

    /// Length overall, m.
    pub fn length(&self) -> f64 {
        self.stations[self.stations.len() - 1].x_m - self.stations[0].x_m
    }

    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.elements
            .iter()
            .map(|e| e.section.mass_per_length_kg_per_m * e.length)
            .sum()
    }

    /// Displaced volume of the hull envelope (circular sections of the outer diameter), m³.
    pub fn displaced_volume(&self) -> f64 {
        let area = |s: &Station| std::f64::consts::PI * s.outer_diameter_m.powi(2) / 4.0;
        self.stations
            .windows(2)
            .map(|w| 0.5 * (area(&w[0]) + area(&w[1])) * (w[1].x_m - w[0].x_m))
            .sum()
    }

    /// Longitudinal centre of mass, m.
    pub fn centre_of_mass_x(&self) -> f64 {
        let m = self.total_mass();
        self.elements
            .iter()
            .map(|e| e.section.mass_per_length_kg_per_m * e.length * e.section.x_m)
            .sum::<f64>()
            / m
    }

    /// The global stiffness matrix, banded.
    pub fn stiffness(&self) -> &SymmetricBandMatrix {
        &self.stiffness
    }

    /// The global mass matrix, banded.
    pub fn mass(&self) -> &SymmetricBandMatrix {
        &self.mass
    }

    /// DOF names: `node00/u`, …, `node19/theta_z`.
    pub fn dof_names(&self) -> Vec<String> {
        (0..self.node_count())
            .flat_map(|n| {
                NodeDof::ALL
                    .iter()
                    .map(move |d| format!("node{n:02}/{}", d.label()))
            })
            .collect()
    }

    /// The node nearest to position `x_m`.
    pub fn nearest_node(&self, x_m: f64) -> usize {
        let mut best = 0;
        for (i, s) in self.stations.iter().enumerate() {
            if (s.x_m - x_m).abs() < (self.stations[best].x_m - x_m).abs() {
                best = i;
            }
        }
        best
    }

    /// The node nearest amidships (mid-length).
    pub fn midship_node(&self) -> usize {
        self.nearest_node(self.stations[0].x_m + 0.5 * self.length())
    }

    /// Internal loads at every station for the displacement vector `x` (global; only the hull
    /// DOF are read). Interior stations average the two adjacent elements' values.
    pub fn section_loads(&self, x: &[f64]) -> Vec<SectionLoads> {
        let n = self.node_count();
        let mut sums = vec![[0.0f64; 6]; n];
        let mut counts = vec![0usize; n];
        for (e, element) in self.elements.iter().enumerate() {
            let mut u = [0.0; ELEMENT_DOFS];
            for (i, ui) in u.iter_mut().enumerate() {
                *ui = x[e * DOFS_PER_NODE + i];
            }
            let f = element.end_forces(&u);
            // at the aft node the element is the forward part: the forward part acts on the aft
            // part with −f₁; at the forward node the element is the aft part: it receives +f₂.
            for d in 0..6 {
                sums[e][d] += -f[d];
                sums[e + 1][d] += f[6 + d];
            }
            counts[e] += 1;
            counts[e + 1] += 1;
        }
        (0..n)
            .map(|i| {
                let c = counts[i].max(1) as f64;
                let s = sums[i];
                SectionLoads {
                    x_m: self.stations[i].x_m,
                    axial_n: s[0] / c,
                    lateral_shear_n: s[1] / c,
                    vertical_shear_n: s[2] / c,
                    torque_nm: s[3] / c,
                    vertical_moment_nm: s[4] / c,
                    lateral_moment_nm: s[5] / c,
                }
            })
            .collect()
    }

    /// The six rigid-body motions as global displacement vectors (unit translation along x, y,
    /// z; unit rotation about x, y, z through the origin), for checks and projections.
    pub fn rigid_body_vectors(&self) -> [Vec<f64>; 6] {
        let n = self.dof_count();
        let mut out: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; n]);
        for (node, s) in self.stations.iter().enumerate() {
            let x = s.x_m;
            out[0][hull_dof(node, NodeDof::U)] = 1.0;
            out[1][hull_dof(node, NodeDof::V)] = 1.0;
            out[2][hull_dof(node, NodeDof::W)] = 1.0;
            out[3][hull_dof(node, NodeDof::ThetaX)] = 1.0;
            // rotation about y: w = −θ x, θy = θ
            out[4][hull_dof(node, NodeDof::W)] = -x;
            out[4][hull_dof(node, NodeDof::ThetaY)] = 1.0;
            // rotation about z: v = θ x, θz = θ
            out[5][hull_dof(node, NodeDof::V)] = x;
            out[5][hull_dof(node, NodeDof::ThetaZ)] = 1.0;
        }
        out
    }
}
