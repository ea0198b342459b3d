//! The channel plan: every channel a run records, built once at the start from the system, the
//! energy ledger's components and the run context. Each channel has a typed key, a topic, its
//! own message definition (field names, units, labels: written once, in the MCAP schema and
//! channel metadata) and display groups (one Rerun entity each, one series per label; the same
//! groups name the compared and exported columns). Sinks loop over the plan; nothing is routed
//! by name.
//!
//! The plan is plain data (serde), stored with each MCAP channel, so a replay rebuilds the
//! same entities from the file alone. `sampler::Sampler` computes the values.

use super::context::RecordingContext;
use super::message::{identifier, type_identifier, unique, Field, MessageDef, Part, Wire};
use super::plan_channels::{
    bubble_channel, energy_channel, flight_recorder_channel, modal_channel, modal_power_channel,
    newton_channel, section_channel,
};
use super::settings::RecordingLevel;
use crate::diagnostics::unit_of_name;
use crate::dof::DOFS_PER_NODE;
use crate::force::EnergyRole;
use crate::system::System;

/// Which of x, v, a a state channel carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StateQuantity {
    /// Displacement x, m or rad.
    Displacement,
    /// Velocity v, m/s or rad/s.
    Velocity,
    /// Acceleration a, m/s² or rad/s².
    Acceleration,
}

impl StateQuantity {
    /// Every quantity, in recording order.
    pub const ALL: [StateQuantity; 3] = [
        StateQuantity::Displacement,
        StateQuantity::Velocity,
        StateQuantity::Acceleration,
    ];

    /// `displacement`, `velocity`, `acceleration`.
    pub fn name(self) -> &'static str {
        match self {
            StateQuantity::Displacement => "displacement",
            StateQuantity::Velocity => "velocity",
            StateQuantity::Acceleration => "acceleration",
        }
    }

    /// Units on translational and rotational DOF.
    pub fn units(self) -> (&'static str, &'static str) {
        match self {
            StateQuantity::Displacement => ("m", "rad"),
            StateQuantity::Velocity => ("m/s", "rad/s"),
            StateQuantity::Acceleration => ("m/s^2", "rad/s^2"),
        }
    }
}

/// What a channel carries.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ChannelKey {
    /// x, v or a of every DOF.
    State {
        /// Which.
        quantity: StateQuantity,
    },
    /// The resisting force of every component of one model, on every DOF.
    Forces {
        /// Model index in the system.
        model: usize,
        /// Model name.
        name: String,
        /// Parts (components) with the load role: their force drawn as load arrows.
        load_parts: Vec<usize>,
    },
    /// The energy ledger.
    Energy,
    /// The explosion bubble (fields in the order of [`BUBBLE_FIELDS`]).
    Bubble,
    /// The diagnostic scalars of one model.
    Diagnostics {
        /// Model index.
        model: usize,
        /// Model name.
        name: String,
    },
    /// Modal coordinates q, q̇ of the recorded modes.
    ModalCoordinates,
    /// The power of every force component per mode kind ([`MODAL_POWER_KINDS`]) and into
    /// each followed mode (the per-mode ledger's step power).
    ModalPower,
    /// Section loads along the hull.
    SectionLoads,
    /// Newton iterations per accepted step.
    NewtonStep,
    /// One Newton iteration.
    NewtonIteration,
    /// The residual vector of one Newton iteration.
    Residual,
    /// The flight recorder's residual and increment vectors of the last steps' iterations,
    /// written only when a run fails (fields in the order of [`FLIGHT_RECORDER_HEADER`], then
    /// the residual and the increment in the plan's DOF order).
    FlightRecorder,
}

/// The leading fields of a flight-recorder message: (name, type, unit).
pub const FLIGHT_RECORDER_HEADER: [(&str, Wire, &str); 3] = [
    ("step", Wire::Uint64, ""),
    ("iteration", Wire::Uint32, ""),
    ("time", Wire::Float64, "s"),
];

/// How often a channel gets a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rate {
    /// Once per recorded step.
    Step,
    /// Once per Newton iteration (on the global iteration timeline).
    Iteration,
}

/// A display group: contiguous values of a message shown together (one Rerun entity, one
/// series per label, in one unit).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Group {
    /// Path (`state/displacement/w`, `energy/totals`).
    pub path: String,
    /// Offset of the first value in the flat message.
    pub start: usize,
    /// One label per value.
    pub labels: Vec<String>,
    /// Unit of every value of the group.
    pub unit: String,
}

/// One channel.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Channel {
    /// What it carries.
    pub key: ChannelKey,
    /// MCAP topic.
    pub topic: String,
    /// Its message definition.
    pub message: MessageDef,
    /// Message rate.
    pub rate: Rate,
    /// The lowest recording level that records it.
    pub level: RecordingLevel,
    /// Display groups.
    pub groups: Vec<Group>,
}

impl Channel {
    /// Whether a step (or iteration) recorded at `level` records this channel.
    pub fn recorded_at(&self, level: RecordingLevel) -> bool {
        rank(level) >= rank(self.level)
    }
}

fn rank(level: RecordingLevel) -> u8 {
    match level {
        RecordingLevel::Summary => 0,
        RecordingLevel::Steps => 1,
        RecordingLevel::Full => 2,
    }
}

/// The bubble's fields, in message order: (name, unit). The centre is `centre_m[0..3]` at
/// offsets [`BUBBLE_CENTRE`], the radius at [`BUBBLE_RADIUS`].
pub const BUBBLE_FIELDS: [(&str, &str); 7] = [
    ("centre_x_m", "m"),
    ("centre_y_m", "m"),
    ("centre_z_m", "m"),
    ("radius_m", "m"),
    ("radius_rate_m_s", "m/s"),
    ("migration_velocity_m_s", "m/s"),
    ("gas_pressure_pa", "Pa"),
];
/// Offset of the bubble centre x (y, z follow) in a bubble message.
pub const BUBBLE_CENTRE: usize = 0;
/// Offset of the bubble radius in a bubble message.
pub const BUBBLE_RADIUS: usize = 3;

/// The mode kinds of a modal-power message, in field order (then the followed modes): the
/// groups of [`crate::modal_energy::ModeGroup::ALL`].
pub const MODAL_POWER_KINDS: [&str; 6] = [
    "vertical", "lateral", "torsion", "axial", "rigid", "devices",
];

/// The six DOF kinds of a hull node, in DOF order, and whether each is a rotation.
pub const NODE_DOF_KINDS: [(&str, bool); DOFS_PER_NODE] = [
    ("u", false),
    ("v", false),
    ("w", false),
    ("theta_x", true),
    ("theta_y", true),
    ("theta_z", true),
];

/// Every channel of a run, and the DOF layout the nodal messages use.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChannelPlan {
    /// The channels.
    pub channels: Vec<Channel>,
    /// Hull nodes (node `n` owns global DOF `6n..6n+6`).
    pub nodes: usize,
    /// Global DOF index of each value of a nodal vector: u of every node, then v, …, θz,
    /// then the device DOF in global order.
    pub dof_order: Vec<usize>,
}

/// The labels of hull nodes: `node00`, `node01`, …
fn node_labels(nodes: usize) -> Vec<String> {
    (0..nodes).map(|n| format!("node{n:02}")).collect()
}

struct NodalLayout<'a> {
    nodes: usize,
    dof_names: &'a [String],
}

impl NodalLayout<'_> {
    fn fields(&self, translation: &str, rotation: &str) -> Vec<Field> {
        let mut fields: Vec<Field> = NODE_DOF_KINDS
            .iter()
            .filter(|_| self.nodes > 0)
            .map(|(kind, rotational)| {
                let unit = if *rotational { rotation } else { translation };
                Field::array(*kind, unit, node_labels(self.nodes))
            })
            .collect();
        let devices = &self.dof_names[self.nodes * DOFS_PER_NODE..];
        if !devices.is_empty() {
            fields.push(Field::array(
                "devices",
                format!("{translation}|{rotation}"),
                devices.to_vec(),
            ));
        }
        fields
    }

    /// Groups of a nodal vector at `start` under `root`: one per DOF kind, one per device.
    fn groups(&self, root: &str, start: usize, translation: &str, rotation: &str) -> Vec<Group> {
        let mut groups = Vec::new();
        let mut at = start;
        if self.nodes > 0 {
            for (kind, rotational) in NODE_DOF_KINDS {
                groups.push(Group {
                    path: format!("{root}/{kind}"),
                    start: at,
                    labels: node_labels(self.nodes),
                    unit: if rotational { rotation } else { translation }.into(),
                });
                at += self.nodes;
            }
        }
        // device DOF `<device>/<dof>` are contiguous per device: one group each
        let devices = &self.dof_names[self.nodes * DOFS_PER_NODE..];
        let mut i = 0;
        while i < devices.len() {
            let (device, _) = devices[i].split_once('/').unwrap_or(("devices", ""));
            let mut labels = Vec::new();
            let first = i;
            while i < devices.len()
                && devices[i].split_once('/').map_or("devices", |d| d.0) == device
            {
                labels.push(
                    devices[i]
                        .split_once('/')
                        .map_or(devices[i].as_str(), |d| d.1)
                        .to_string(),
                );
                i += 1;
            }
            groups.push(Group {
                path: format!("{root}/{}", identifier(device)),
                start: at + first,
                labels,
                unit: format!("{translation}|{rotation}"),
            });
        }
        groups
    }
}

impl ChannelPlan {
    /// The plan of a run of `system` described by `context`.
    pub fn build(system: &System, context: &RecordingContext) -> Self {
        let n = system.dimension();
        let nodes = context.node_positions_m.len();
        let mut dof_order = Vec::with_capacity(n);
        for k in 0..DOFS_PER_NODE {
            dof_order.extend((0..nodes).map(|node| node * DOFS_PER_NODE + k));
        }
        dof_order.extend(nodes * DOFS_PER_NODE..n);
        let layout = NodalLayout {
            nodes,
            dof_names: system.dof_names(),
        };
        let mut channels = Vec::new();
        for q in StateQuantity::ALL {
            let (t, r) = q.units();
            let type_name = format!("Nodal{}", type_identifier(q.name()));
            channels.push(Channel {
                key: ChannelKey::State { quantity: q },
                topic: format!("/state/{}", q.name()),
                message: MessageDef {
                    type_name,
                    doc: format!(
                        "The {} of every DOF: one array per hull DOF kind (index = node), then the device DOF (labels in the channel metadata).",
                        q.name()
                    ),
                    parts: layout.fields(t, r).into_iter().map(Part::field).collect(),
                },
                rate: Rate::Step,
                level: RecordingLevel::Steps,
                groups: layout.groups(&format!("state/{}", q.name()), 0, t, r),
            });
        }
        for (m, info) in system.models().iter().enumerate() {
            if info.components.is_empty() {
                continue;
            }
            let names = unique(
                info.components
                    .iter()
                    .map(|c| identifier(&c.name))
                    .collect(),
            );
            let per = n;
            let mut parts = Vec::new();
            let mut groups = Vec::new();
            for (c, part_name) in names.iter().enumerate() {
                parts.push(Part::nested(
                    part_name,
                    "NodalForce",
                    layout.fields("N", "N m"),
                ));
                groups.extend(layout.groups(
                    &format!(
                        "forces/{}/{}",
                        identifier(&info.name),
                        identifier(&info.components[c].name)
                    ),
                    c * per,
                    "N",
                    "N m",
                ));
            }
            let load_parts = info
                .components
                .iter()
                .enumerate()
                .filter(|(_, c)| c.role == EnergyRole::Load)
                .map(|(i, _)| i)
                .collect();
            channels.push(Channel {
                key: ChannelKey::Forces {
                    model: m,
                    name: info.name.clone(),
                    load_parts,
                },
                topic: format!("/forces/{}", identifier(&info.name)),
                message: MessageDef {
                    type_name: format!("{}Forces", type_identifier(&info.name)),
                    doc: format!(
                        "Resisting force of each component of model `{}` on every DOF (see src/force/mod.rs for the sign: a load enters with a minus sign).",
                        info.name
                    ),
                    parts,
                },
                rate: Rate::Step,
                level: RecordingLevel::Steps,
                groups,
            });
        }
        channels.push(energy_channel(system));
        if system.bubble().is_some() {
            channels.push(bubble_channel());
        }
        for (m, info) in system.models().iter().enumerate() {
            if info.scalar_names.is_empty() {
                continue;
            }
            let names = unique(info.scalar_names.iter().map(|s| identifier(s)).collect());
            let model = identifier(&info.name);
            channels.push(Channel {
                key: ChannelKey::Diagnostics {
                    model: m,
                    name: info.name.clone(),
                },
                topic: format!("/diagnostics/{model}"),
                message: MessageDef {
                    type_name: format!("{}Diagnostics", type_identifier(&info.name)),
                    doc: format!(
                        "Diagnostic scalars of model `{}` at each accepted step.",
                        info.name
                    ),
                    parts: names
                        .iter()
                        .zip(&info.scalar_names)
                        .map(|(f, s)| Part::field(Field::scalar(f, unit_of_name(s))))
                        .collect(),
                },
                rate: Rate::Step,
                level: RecordingLevel::Summary,
                groups: names
                    .iter()
                    .zip(&info.scalar_names)
                    .enumerate()
                    .map(|(i, (f, s))| Group {
                        path: format!("diagnostics/{model}/{f}"),
                        start: i,
                        labels: vec![f.clone()],
                        unit: unit_of_name(s).into(),
                    })
                    .collect(),
            });
        }
        if !context.modal_coordinates.is_empty() {
            channels.push(modal_channel(context));
        }
        if let Some(feed) = &context.modal_power {
            channels.push(modal_power_channel(system, feed));
        }
        if let Some(f) = &context.section_loads {
            let stations: Vec<f64> = f(&vec![0.0; n]).iter().map(|l| l.x_m).collect();
            if !stations.is_empty() {
                channels.push(section_channel(&stations));
            }
        }
        channels.push(Channel {
            key: ChannelKey::NewtonStep,
            topic: "/newton/step".into(),
            message: MessageDef {
                type_name: "NewtonStep".into(),
                doc:
                    "Newton solves the accepted step took; the last message of each recorded step."
                        .into(),
                parts: vec![Part::field(Field::typed("iterations", Wire::Uint32, ""))],
            },
            rate: Rate::Step,
            level: RecordingLevel::Summary,
            groups: vec![Group {
                path: "newton/iterations_per_step".into(),
                start: 0,
                labels: vec!["iterations".into()],
                unit: String::new(),
            }],
        });
        channels.push(newton_channel());
        channels.push(Channel {
            key: ChannelKey::Residual,
            topic: "/newton/residual".into(),
            message: MessageDef {
                type_name: "NodalResidual".into(),
                doc: "The residual vector R = sum of the resisting forces before the iteration's solve (level full, or traced steps).".into(),
                parts: layout.fields("N", "N m").into_iter().map(Part::field).collect(),
            },
            rate: Rate::Iteration,
            level: RecordingLevel::Full,
            groups: layout.groups("newton/residual", 0, "N", "N m"),
        });
        channels.push(flight_recorder_channel(&dof_order, system.dof_names()));
        Self {
            channels,
            nodes,
            dof_order,
        }
    }

    /// The index of the first channel whose key satisfies `f`.
    pub fn find(&self, f: impl Fn(&ChannelKey) -> bool) -> Option<usize> {
        self.channels.iter().position(|c| f(&c.key))
    }
}

/// The per-component terms of the energy ledger, in message order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnergyTerm {
    /// Dissipated (dissipative components, hysteresis of potential ones), J.
    Dissipated,
    /// Work put in (load components), J.
    Input,
    /// Stored (kinetic and potential components), J.
    Stored,
    /// Work absorbed from the structure `∫ r·dx` (every component), J.
    AbsorbedWork,
}

impl EnergyTerm {
    /// Every term, in message order.
    pub const ALL: [EnergyTerm; 4] = [
        EnergyTerm::Dissipated,
        EnergyTerm::Input,
        EnergyTerm::Stored,
        EnergyTerm::AbsorbedWork,
    ];

    /// Whether a component of `role` has this term.
    pub fn applies(self, role: EnergyRole) -> bool {
        match self {
            EnergyTerm::Dissipated => {
                matches!(role, EnergyRole::Dissipative | EnergyRole::Potential)
            }
            EnergyTerm::Input => role == EnergyRole::Load,
            EnergyTerm::Stored => matches!(role, EnergyRole::Kinetic | EnergyRole::Potential),
            EnergyTerm::AbsorbedWork => true,
        }
    }

    /// The nested member's name (`/energy.dissipated_by.<model>_<component>`, J).
    pub(super) fn field(self) -> &'static str {
        match self {
            EnergyTerm::Dissipated => "dissipated_by",
            EnergyTerm::Input => "input_by",
            EnergyTerm::Stored => "stored_by",
            EnergyTerm::AbsorbedWork => "absorbed_work_by",
        }
    }

    pub(super) fn type_name(self) -> &'static str {
        match self {
            EnergyTerm::Dissipated => "DissipatedEnergy",
            EnergyTerm::Input => "InputEnergy",
            EnergyTerm::Stored => "StoredEnergy",
            EnergyTerm::AbsorbedWork => "AbsorbedWork",
        }
    }

    pub(super) fn group(self) -> &'static str {
        match self {
            EnergyTerm::Dissipated => "dissipated",
            EnergyTerm::Input => "input",
            EnergyTerm::Stored => "stored",
            EnergyTerm::AbsorbedWork => "absorbed_work",
        }
    }
}

/// The fields of a Newton iteration message, in order: (name, type, unit, group).
pub const NEWTON_FIELDS: [(&str, Wire, &str, Option<&str>); 11] = [
    ("step", Wire::Uint64, "", None),
    ("iteration", Wire::Uint32, "", Some("newton/iteration")),
    ("global_iteration", Wire::Uint64, "", None),
    (
        "residual_norm_inf",
        Wire::Float64,
        "N|N m",
        Some("newton/residual_norm"),
    ),
    (
        "relative_residual",
        Wire::Float64,
        "1",
        Some("newton/relative_residual"),
    ),
    (
        "increment_norm_inf",
        Wire::Float64,
        "m|rad",
        Some("newton/increment_norm"),
    ),
    (
        "tangent_rebuilt",
        Wire::Bool,
        "",
        Some("newton/tangent_rebuilt"),
    ),
    ("criterion", Wire::Uint8, "", Some("newton/criterion")),
    (
        "line_search_backtracks",
        Wire::Uint32,
        "",
        Some("newton/line_search_backtracks"),
    ),
    ("worst_dof", Wire::Uint32, "", None),
    (
        "worst_residual",
        Wire::Float64,
        "N|N m",
        Some("newton/worst_residual"),
    ),
];
