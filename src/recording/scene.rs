//! The experiment's static surroundings for the 3-D view: free surface, sea bed, charge, hull
//! section radii and the internal devices' attachment points. Plain data (serde), stored in the
//! run metadata (`scene`), so a replay draws the same scene.
//!
//! World frame everywhere: x forward along the hull, y to port, z up, z = 0 at the free
//! surface (the frame of the bubble channel and of [`crate::config::Environment`]).

/// An internal device drawn at its attachment point.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SceneDevice {
    /// Device name (`crew_deck`, `tank_fwd`).
    pub name: String,
    /// `sprung_mass`, `modal_structure`, `absorber` or `tank`.
    pub kind: String,
    /// Hull node it is attached to.
    pub node: usize,
    /// Arm from the node's undeformed axis point to the attachment point, m (world frame).
    pub arm_m: [f64; 3],
}

/// The explosion charge.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SceneCharge {
    /// Position at detonation, m (world frame).
    pub position_m: [f64; 3],
    /// `100 kg TNT`.
    pub label: String,
}

/// What the 3-D view draws besides the hull's own state.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scene {
    /// Depth of the undeformed hull axis below the free surface, m; `None`: the hull is in
    /// vacuum (no free surface drawn).
    #[serde(default)]
    pub hull_axis_depth_m: Option<f64>,
    /// Water depth (rigid sea bed at z = −water depth), m; `None`: deep water.
    #[serde(default)]
    pub water_depth_m: Option<f64>,
    /// The charge, when there is a bubble.
    #[serde(default)]
    pub charge: Option<SceneCharge>,
    /// Outer radius of the hull at each node, m (the tube's radius); empty: drawn as a line.
    #[serde(default)]
    pub hull_radius_m: Vec<f64>,
    /// Internal devices.
    #[serde(default)]
    pub devices: Vec<SceneDevice>,
}

impl Scene {
    /// The scene of a run configuration (`config`), for a hull with these node radii, m.
    pub fn of_config(config: &crate::config::RunConfig, hull_radius_m: Vec<f64>) -> Self {
        let charge = config.bubble.as_ref().map(|b| SceneCharge {
            position_m: [b.x_m, b.y_m, -b.depth_m],
            label: format!(
                "charge: {} kg {} at {} m depth",
                b.mass_kg, b.charge, b.depth_m
            ),
        });
        let mut devices = Vec::new();
        if let Some(internal) = &config.internal {
            let device = |name: &str, kind: &str, node: usize, arm_m: [f64; 3]| SceneDevice {
                name: name.to_string(),
                kind: kind.to_string(),
                node,
                arm_m,
            };
            for d in &internal.sprung_masses {
                devices.push(device(&d.name, "sprung_mass", d.node, d.arm_m));
            }
            for d in &internal.modal_structures {
                devices.push(device(&d.name, "modal_structure", d.node, d.arm_m));
            }
            for d in &internal.absorbers {
                devices.push(device(&d.name, "absorber", d.node, d.arm_m));
            }
            for d in &internal.tanks {
                devices.push(device(&d.name, "tank", d.node, d.bottom_centre_arm_m));
            }
        }
        Self {
            hull_axis_depth_m: config.environment.as_ref().map(|e| e.hull_axis_depth_m),
            water_depth_m: config.bubble.as_ref().and_then(|b| b.water_depth_m),
            charge,
            hull_radius_m,
            devices,
        }
    }
}
