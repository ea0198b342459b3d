//! The whipping share of each mechanism's dissipation: how much of the energy a damping
//! mechanism took away was drawn from the hull's whipping (vertical and lateral bending) modes,
//! the number behind the tables' `whip %` column.

use crate::modal_energy::ModalEnergySplit;
use std::collections::BTreeMap;

/// The part of each mechanism's dissipation (J) drawn from the hull's whipping modes.
///
/// A hull-only component (damping, hydro) draws it from the modes it works on: its dissipation
/// times the whipping share of its work on the hull's DOF. A device (a model with DOF of its
/// own) draws energy from the hull through all its components together — the spring may
/// carry the whipping energy across that the damper then dissipates — so every component of it
/// gets the whipping share of the whole device's work on the hull's DOF.
pub(super) fn whipping_dissipation(
    split: &ModalEnergySplit,
    dissipated_j: &BTreeMap<String, f64>,
) -> BTreeMap<String, f64> {
    use crate::modal_energy::ModeGroup;
    let model_of = |name: &str| name.split('/').next().unwrap_or("").to_string();
    // per model: (whipping work on the hull, all work on the hull, has own DOF)
    let mut models: BTreeMap<String, (f64, f64, bool)> = BTreeMap::new();
    for c in &split.components {
        let entry = models.entry(model_of(&c.name)).or_default();
        let devices = c.per_group_j[&ModeGroup::Devices];
        let whipping: f64 = c
            .per_group_j
            .iter()
            .filter(|(g, _)| g.is_whipping())
            .map(|(_, v)| v)
            .sum();
        entry.0 += whipping;
        entry.1 += c.total_j - devices;
        entry.2 |= devices != 0.0;
    }
    split
        .components
        .iter()
        .filter_map(|c| {
            let dissipated = *dissipated_j.get(&c.name)?;
            let (whip, hull, device) = models[&model_of(&c.name)];
            let fraction = if device {
                if hull != 0.0 {
                    whip / hull
                } else {
                    0.0
                }
            } else {
                c.whipping_fraction.unwrap_or(0.0)
            };
            Some((c.name.clone(), fraction * dissipated))
        })
        .collect()
}
