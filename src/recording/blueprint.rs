//! The default Rerun layout of a recording.

use super::rerun_stream::TIME_TIMELINE;

/// What the default layout shows.
#[derive(Debug, Clone, Default)]
pub struct LayoutContent {
    /// A hull or a bubble to draw in 3-D.
    pub with_3d: bool,
    /// Recorded modal coordinates (names); `None`: show whatever is under `hull/modal`.
    pub modes: Option<Vec<String>>,
    /// A bubble radius.
    pub with_bubble: bool,
    /// Section loads.
    pub with_sections: bool,
}

/// The default layout: the deformed hull and the bubble in 3-D beside the run description;
/// a grid of plots: the 2-node modal coordinate, the bubble radius, the Newton residual norm,
/// the energy ledger, the energy dissipated by each mechanism and the vertical bending moment
/// along the hull. `prefix` is the entity path prefix of the recording (`""`, `compare/a/`).
pub fn default_blueprint(prefix: &str, content: &LayoutContent) -> rerun::blueprint::Blueprint {
    use rerun::blueprint::components::PanelState;
    use rerun::blueprint::{
        Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel, Spatial3DView,
        Tabs, TextDocumentView, TimePanel, TimeSeriesView,
    };
    let p = |s: &str| format!("/{prefix}{s}");
    let mut plots: Vec<ContainerLike> = Vec::new();
    match &content.modes {
        Some(modes) if !modes.is_empty() => plots.push(
            TimeSeriesView::new(format!("Modal coordinate {} (kg^½ m)", modes.join(", ")))
                .with_contents(
                    modes
                        .iter()
                        .map(|m| format!("+ {}", p(&format!("hull/modal/{m}/q")))),
                )
                .into(),
        ),
        Some(_) => {}
        None => plots.push(
            TimeSeriesView::new("Modal coordinates")
                .with_contents([format!("+ {}/**", p("hull/modal"))])
                .into(),
        ),
    }
    if content.with_bubble {
        plots.push(
            TimeSeriesView::new("Bubble radius (m)")
                .with_contents([format!("+ {}", p("bubble/radius_m"))])
                .into(),
        );
    }
    plots.push(
        TimeSeriesView::new("Newton residual norm (N)")
            .with_contents([format!("+ {}", p("newton/residual_norm"))])
            .into(),
    );
    plots.push(
        TimeSeriesView::new("Energy ledger (J)")
            .with_contents([format!("+ {}", p("energy/totals"))])
            .into(),
    );
    plots.push(
        TimeSeriesView::new("Dissipated by mechanism (J)")
            .with_contents([format!("+ {}", p("energy/dissipated"))])
            .into(),
    );
    if content.with_sections {
        plots.push(
            TimeSeriesView::new("Vertical bending moment (N m)")
                .with_contents([format!("+ {}", p("hull/section/vertical_moment_nm"))])
                .into(),
        );
    }
    let mut left: Vec<ContainerLike> = Vec::new();
    if content.with_3d {
        left.push(
            Spatial3DView::new("Deformed hull")
                .with_origin("/")
                .with_contents([
                    format!("+ {}/**", p("hull")),
                    format!("+ {}", p("bubble/sphere")),
                ])
                .into(),
        );
    }
    left.push(
        TextDocumentView::new("Run")
            .with_origin(p("run"))
            .with_contents(["+ $origin/**"])
            .into(),
    );
    Blueprint::new(
        Horizontal::new([
            Tabs::new(left).into(),
            Grid::new(plots).with_grid_columns(2).into(),
        ])
        .with_column_shares([0.4, 0.6]),
    )
    .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
    .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
    .with_time_panel(
        TimePanel::new()
            .with_timeline(TIME_TIMELINE)
            .with_state(PanelState::Collapsed),
    )
}
