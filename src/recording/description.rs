//! What a recording says about its run: the metadata record, the markdown description, the
//! resolved configuration.

use super::context::RecordingContext;
use super::settings::RecordingSettings;
use super::sink::RunDescription;
use crate::solver::RunStart;
use std::collections::BTreeMap;

/// The description of a run for the sinks.
pub fn describe_run(
    settings: &RecordingSettings,
    context: &RecordingContext,
    start: &RunStart,
) -> RunDescription {
    let system = start.system;
    let git = context.resolved_git_revision();
    let json = |v: serde_json::Value| v.to_string();
    let mut meta = BTreeMap::new();
    meta.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
    meta.insert("git_revision".into(), git.clone());
    meta.insert("study".into(), context.study.clone());
    meta.insert("run_id".into(), context.run_id.clone());
    meta.insert("dt_s".into(), format!("{:e}", start.dt));
    meta.insert("planned_steps".into(), start.planned_steps.to_string());
    meta.insert("start_time_s".into(), format!("{:e}", start.start_time));
    meta.insert("dof_count".into(), system.dimension().to_string());
    meta.insert(
        "dof_names".into(),
        json(serde_json::json!(system.dof_names())),
    );
    meta.insert(
        "models".into(),
        serde_json::to_string(system.models()).unwrap_or_default(),
    );
    meta.insert(
        "node_positions_m".into(),
        json(serde_json::json!(context.node_positions_m)),
    );
    meta.insert(
        "recording_settings".into(),
        serde_json::to_string(&settings).unwrap_or_default(),
    );
    meta.insert(
        "deformation_scale".into(),
        settings.deformation_scale.to_string(),
    );
    meta.insert(
        "resolved_config".into(),
        context.resolved_config_toml.clone(),
    );

    let mut info = format!(
        "# {} / {}\n\n| | |\n|---|---|\n| whipsim | {} |\n| git revision | `{git}` |\n\
         | time step | {:e} s |\n| planned steps | {} |\n| DOF | {} |\n| recording | level `{}`, every {} step(s){} |\n\
         | deformation scale (3-D view) | ×{} |\n",
        context.study,
        context.run_id,
        env!("CARGO_PKG_VERSION"),
        start.dt,
        start.planned_steps,
        system.dimension(),
        settings.level,
        settings.every,
        settings
            .trace
            .map(|t| format!(", steps {t} traced at level full"))
            .unwrap_or_default(),
        settings.deformation_scale,
    );
    info.push_str(
        "\n## Models\n\n| model | components (role) | own DOF | scalars |\n|---|---|---|---|\n",
    );
    for m in system.models() {
        let components: Vec<String> = m
            .components
            .iter()
            .map(|c| format!("{} ({:?})", c.name, c.role).to_lowercase())
            .collect();
        info.push_str(&format!(
            "| {} | {} | {} | {} |\n",
            m.name,
            components.join(", "),
            m.own_dofs.len(),
            m.scalar_names.join(", ")
        ));
    }
    let notes = system.notes();
    if !notes.is_empty() {
        info.push_str("\n## Notes\n\n");
        for n in notes {
            info.push_str(&format!("- {n}\n"));
        }
    }
    let config = format!(
        "# Resolved configuration\n\n```toml\n{}\n```\n",
        context.resolved_config_toml
    );
    RunDescription {
        name: format!("{}/{}", context.study, context.run_id),
        metadata: meta,
        info_markdown: info,
        config_markdown: config,
        config_file: Some(match &context.config_file {
            Some(file) => file.clone(),
            None => (
                "config.toml".to_string(),
                context.resolved_config_toml.as_bytes().to_vec(),
            ),
        }),
        node_positions_m: context.node_positions_m.clone(),
        deformation_scale: settings.deformation_scale,
        force_arrow_scale_m_per_n: settings.force_arrow_scale_m_per_n,
        modes: context
            .modal_coordinates
            .iter()
            .map(|m| m.name.clone())
            .collect(),
    }
}
