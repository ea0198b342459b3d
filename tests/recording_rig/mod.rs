//! A small hull-like test rig for the recording tests and benchmark: `nodes` nodes of 6 DOF
//! joined by springs (a chain per DOF kind), a diagonal mass, viscous damping, a distributed
//! half-sine load on the vertical DOF, an absorber with its own DOF and a bubble source
//! (no force). Optional faults: a NaN force after a time, a panic after a time.
#![allow(dead_code)]

use whipsim::diagnostics::{BubbleSample, BubbleSource};
use whipsim::dof::{hull_dof, NodeDof, SparsityPattern, DOFS_PER_NODE};
use whipsim::force::{
    ComponentSpec, DofBinding, EnergyRole, ForceModel, Kinematics, ModelError, TangentFactors,
};
use whipsim::linalg::TangentSink;
use whipsim::recording::{ModalCoordinate, RecordingContext, SectionLoads};
use whipsim::solver::{Analysis, NewmarkParameters, NewtonSettings};
use whipsim::system::{System, SystemBuilder};

/// The chain: inertia m per DOF, springs k between consecutive nodes, weak ground springs k0.
pub struct Chain {
    pub nodes: usize,
    pub mass: f64,
    pub stiffness: f64,
    pub ground: f64,
}

impl Chain {
    fn pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.nodes.saturating_sub(1)).flat_map(|n| {
            (0..DOFS_PER_NODE).map(move |k| (n * DOFS_PER_NODE + k, (n + 1) * DOFS_PER_NODE + k))
        })
    }
    fn n(&self) -> usize {
        self.nodes * DOFS_PER_NODE
    }
}

impl ForceModel for Chain {
    fn name(&self) -> &str {
        "hull"
    }
    fn declare_sparsity(&self, pattern: &mut SparsityPattern) {
        for (i, j) in self.pairs() {
            pattern.couple(i, j);
        }
    }
    fn components(&self) -> Vec<ComponentSpec> {
        vec![
            ComponentSpec::new("inertia", EnergyRole::Kinetic),
            ComponentSpec::new("elastic", EnergyRole::Potential),
        ]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        let n = self.n();
        for (r, a) in out[0][..n].iter_mut().zip(s.a) {
            *r = self.mass * a;
        }
        for (r, x) in out[1][..n].iter_mut().zip(s.x) {
            *r = self.ground * x;
        }
        for (i, j) in self.pairs() {
            let f = self.stiffness * (s.x[i] - s.x[j]);
            out[1][i] += f;
            out[1][j] -= f;
        }
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        for i in 0..self.n() {
            t.add(i, i, f.ka * self.mass + f.kx * self.ground);
        }
        for (i, j) in self.pairs() {
            let k = f.kx * self.stiffness;
            t.add(i, i, k);
            t.add(j, j, k);
            t.add(i, j, -k);
            t.add(j, i, -k);
        }
        Ok(())
    }
    fn stored_energy(&self, s: &Kinematics, c: usize) -> f64 {
        if c == 0 {
            (0..self.n())
                .map(|i| 0.5 * self.mass * s.v[i] * s.v[i])
                .sum()
        } else {
            let ground: f64 = (0..self.n())
                .map(|i| 0.5 * self.ground * s.x[i] * s.x[i])
                .sum();
            let springs: f64 = self
                .pairs()
                .map(|(i, j)| 0.5 * self.stiffness * (s.x[i] - s.x[j]).powi(2))
                .sum();
            ground + springs
        }
    }
}

/// Viscous damping c on every hull DOF.
pub struct Damping {
    pub n: usize,
    pub coefficient: f64,
}

impl ForceModel for Damping {
    fn name(&self) -> &str {
        "hull_damping"
    }
    fn declare_sparsity(&self, _p: &mut SparsityPattern) {}
    fn components(&self) -> Vec<ComponentSpec> {
        vec![ComponentSpec::new("viscous", EnergyRole::Dissipative)]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        for (r, v) in out[0][..self.n].iter_mut().zip(s.v) {
            *r = self.coefficient * v;
        }
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        for i in 0..self.n {
            t.add(i, i, f.kv * self.coefficient);
        }
        Ok(())
    }
}

/// A half-sine load F₀ sin(πt/t_d) on every vertical DOF, weighted by node (r = −F).
pub struct HalfSineLoad {
    pub nodes: usize,
    pub amplitude: f64,
    pub duration: f64,
}

impl ForceModel for HalfSineLoad {
    fn name(&self) -> &str {
        "bubble_load"
    }
    fn declare_sparsity(&self, _p: &mut SparsityPattern) {}
    fn components(&self) -> Vec<ComponentSpec> {
        vec![ComponentSpec::new("pressure", EnergyRole::Load)]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        let t = s.time;
        let f = if (0.0..=self.duration).contains(&t) {
            self.amplitude * (std::f64::consts::PI * t / self.duration).sin()
        } else {
            0.0
        };
        for n in 0..self.nodes {
            let weight = 1.0 + n as f64 / self.nodes.max(1) as f64;
            out[0][hull_dof(n, NodeDof::W)] = -f * weight;
        }
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        _f: TangentFactors,
        _t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        Ok(())
    }
}

/// A sprung mass with its own DOF `x`, attached to hull DOF `attach`.
pub struct Absorber {
    pub attach: usize,
    pub mass: f64,
    pub stiffness: f64,
    own: usize,
}

impl Absorber {
    pub fn new(attach: usize, mass: f64, stiffness: f64) -> Self {
        Self {
            attach,
            mass,
            stiffness,
            own: 0,
        }
    }
}

impl ForceModel for Absorber {
    fn name(&self) -> &str {
        "absorber"
    }
    fn own_dof_names(&self) -> Vec<String> {
        vec!["x".into()]
    }
    fn bind(&mut self, b: DofBinding) {
        self.own = b.first_own_dof;
    }
    fn declare_sparsity(&self, p: &mut SparsityPattern) {
        p.couple(self.own, self.attach);
    }
    fn components(&self) -> Vec<ComponentSpec> {
        vec![
            ComponentSpec::new("inertia", EnergyRole::Kinetic),
            ComponentSpec::new("spring", EnergyRole::Potential),
        ]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        out[0][self.own] = self.mass * s.a[self.own];
        let f = self.stiffness * (s.x[self.own] - s.x[self.attach]);
        out[1][self.own] = f;
        out[1][self.attach] = -f;
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        f: TangentFactors,
        t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        let k = f.kx * self.stiffness;
        t.add(self.own, self.own, f.ka * self.mass + k);
        t.add(self.attach, self.attach, k);
        t.add(self.own, self.attach, -k);
        t.add(self.attach, self.own, -k);
        Ok(())
    }
    fn stored_energy(&self, s: &Kinematics, c: usize) -> f64 {
        if c == 0 {
            0.5 * self.mass * s.v[self.own].powi(2)
        } else {
            0.5 * self.stiffness * (s.x[self.own] - s.x[self.attach]).powi(2)
        }
    }
}

/// A bubble (no force): radius and centre follow the time.
pub struct RigBubble;

impl RigBubble {
    pub fn radius(t: f64) -> f64 {
        1.0 + 0.5 * (20.0 * t).sin()
    }
}

impl BubbleSource for RigBubble {
    fn bubble_sample(&self, t: f64) -> BubbleSample {
        BubbleSample {
            active: true,
            centre_m: [5.0, 0.0, -20.0 + t],
            radius_m: Self::radius(t),
            radius_rate_m_s: 10.0 * (20.0 * t).cos(),
            migration_velocity_m_s: 1.0,
            gas_pressure_pa: 1.0e5,
            pulse: 1,
        }
    }
}

/// Goes wrong after `after_s`: an infinite force (the solver's non-finite check catches it;
/// a NaN slips through its max-norm, see the report), or a panic.
pub struct Fault {
    pub after_s: f64,
    pub panic: bool,
}

impl ForceModel for Fault {
    fn name(&self) -> &str {
        "fault"
    }
    fn declare_sparsity(&self, _p: &mut SparsityPattern) {}
    fn components(&self) -> Vec<ComponentSpec> {
        vec![ComponentSpec::new("blow_up", EnergyRole::Dissipative)]
    }
    fn evaluate(&mut self, s: &Kinematics, out: &mut [Vec<f64>]) -> Result<(), ModelError> {
        if s.time > self.after_s {
            if self.panic {
                panic!("fault model panics at t = {}", s.time);
            }
            out[0][0] = f64::INFINITY;
        }
        Ok(())
    }
    fn add_tangent(
        &mut self,
        _s: &Kinematics,
        _f: TangentFactors,
        _t: &mut dyn TangentSink,
    ) -> Result<(), ModelError> {
        Ok(())
    }
}

/// Rig options.
#[derive(Debug, Clone, Copy)]
pub struct RigOptions {
    pub nodes: usize,
    pub damping: f64,
    pub fault_after_s: Option<f64>,
    pub panic: bool,
    pub dt: f64,
    pub newton: NewtonSettings,
}

impl Default for RigOptions {
    fn default() -> Self {
        Self {
            nodes: 3,
            damping: 50.0,
            fault_after_s: None,
            panic: false,
            dt: 1e-3,
            newton: NewtonSettings::default(),
        }
    }
}

pub const MASS: f64 = 100.0;
pub const STIFFNESS: f64 = 4.0e6;
pub const NODE_SPACING: f64 = 10.0;

pub fn dof_names(nodes: usize) -> Vec<String> {
    (0..nodes)
        .flat_map(|n| {
            NodeDof::ALL
                .iter()
                .map(move |d| format!("node{n:02}/{}", d.label()))
        })
        .collect()
}

pub fn system(o: &RigOptions) -> System {
    let n = o.nodes * DOFS_PER_NODE;
    let mut b = SystemBuilder::new(dof_names(o.nodes))
        .add(Box::new(Chain {
            nodes: o.nodes,
            mass: MASS,
            stiffness: STIFFNESS,
            ground: 1.0e4,
        }))
        .add(Box::new(Damping {
            n,
            coefficient: o.damping,
        }))
        .add(Box::new(HalfSineLoad {
            nodes: o.nodes,
            amplitude: 1.0e4,
            duration: 0.01,
        }))
        .add(Box::new(Absorber::new(
            hull_dof(o.nodes - 1, NodeDof::W),
            10.0,
            2.0e5,
        )))
        .with_bubble(std::sync::Arc::new(RigBubble));
    if let Some(after_s) = o.fault_after_s {
        b = b.add(Box::new(Fault {
            after_s,
            panic: o.panic,
        }));
    }
    match b.build() {
        Ok(s) => s,
        Err(e) => panic!("rig: {e}"),
    }
}

pub fn analysis(o: &RigOptions) -> Analysis {
    let system = system(o);
    let n = system.dimension();
    match Analysis::new(
        system,
        NewmarkParameters::default(),
        o.newton,
        o.dt,
        vec![0.0; n],
        vec![0.0; n],
    ) {
        Ok(a) => a,
        Err(e) => panic!("rig: {e}"),
    }
}

/// Section loads of the chain: shear and moment-like loads between consecutive nodes.
pub fn section_loads(nodes: usize) -> impl Fn(&[f64]) -> Vec<SectionLoads> + Send {
    move |x: &[f64]| {
        (0..nodes.saturating_sub(1))
            .map(|s| {
                let d = |k: NodeDof| STIFFNESS * (x[hull_dof(s, k)] - x[hull_dof(s + 1, k)]);
                SectionLoads {
                    x_m: (s as f64 + 0.5) * NODE_SPACING,
                    axial_n: d(NodeDof::U),
                    vertical_shear_n: d(NodeDof::W),
                    lateral_shear_n: d(NodeDof::V),
                    torque_nm: d(NodeDof::ThetaX),
                    vertical_moment_nm: d(NodeDof::ThetaY),
                    lateral_moment_nm: d(NodeDof::ThetaZ),
                }
            })
            .collect()
    }
}

/// The "2-node" coordinate of the rig: w of the end nodes in antiphase, mass-normalised for
/// the diagonal mass.
pub fn two_node_mode(nodes: usize, dimension: usize) -> ModalCoordinate {
    let mut shape = vec![0.0; dimension];
    let a = 1.0 / (2.0 * MASS).sqrt();
    shape[hull_dof(0, NodeDof::W)] = a;
    shape[hull_dof(nodes - 1, NodeDof::W)] = -a;
    let mass_times_shape = shape.iter().map(|p| MASS * p).collect();
    ModalCoordinate {
        name: "two_node_vertical".into(),
        frequency_hz: 0.0,
        shape,
        mass_times_shape,
    }
}

pub fn context(study: &str, run: &str, o: &RigOptions, dimension: usize) -> RecordingContext {
    RecordingContext::new(study, run)
        .with_config(format!(
            "[rig]\nnodes = {}\ndamping = {}\ndt = {}\n",
            o.nodes, o.damping, o.dt
        ))
        .with_hull(
            (0..o.nodes)
                .map(|n| [n as f64 * NODE_SPACING, 0.0, -30.0])
                .collect(),
        )
        .with_section_loads(Box::new(section_loads(o.nodes)))
        .with_modal_coordinate(two_node_mode(o.nodes, dimension))
}
