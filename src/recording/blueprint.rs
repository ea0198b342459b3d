//! The default Rerun layout of a recording: the 3-D experiment beside tabs of plots, chosen by
//! what the run recorded (bubble, section loads, devices, modes).

use super::blueprint_builder::{send_layout, Node, ViewSpec};
use super::rerun_stream::TIME_TIMELINE;
use super::RecordingError;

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
    /// The 3-D camera: eye position and look target, m.
    pub camera: Option<([f64; 3], [f64; 3])>,
    /// Internal devices (their state groups `state/<quantity>/<device>`).
    pub devices: Vec<String>,
    /// Models with diagnostic scalars (`diagnostics/<model>/**`).
    pub diagnostics: Vec<String>,
}

/// The default layout. `prefix` is the entity path prefix of the recording (`""`,
/// `compare/a/`).
///
/// Left: the 3-D experiment (tabbed with the run description). Right, in tabs:
/// - **Response**: the modal coordinates (one series per mode), the bubble radius, the vertical
///   bending moment M(x) and shear V(x) along the hull at the current time, the energy ledger,
///   the energy dissipated per mechanism and the balance error on its own panel;
/// - **Section loads**: M(x), V(x) and their envelopes, and the moment at each station over time;
/// - **Devices** (when there are any): device displacements and model diagnostics;
/// - **Newton**: log10 of the norms with the tolerance, iterations per step.
pub fn default_layout(prefix: &str, content: &LayoutContent) -> Node {
    let p = |s: &str| format!("/{prefix}{s}");
    let series = |name: &str, paths: &[String]| {
        ViewSpec::time_series(name).with_contents(paths.iter().map(|q| format!("+ {q}")))
    };
    let rising = |name: &str, paths: &[String]| {
        ViewSpec::rising_series(name).with_contents(paths.iter().map(|q| format!("+ {q}")))
    };
    let mut response: Vec<Node> = Vec::new();
    match &content.modes {
        Some(modes) if !modes.is_empty() => {
            let paths: Vec<String> = modes
                .iter()
                .map(|m| p(&format!("hull/modal/{m}/q")))
                .collect();
            response.push(Node::View(series("Modal coordinates q (kg^½ m)", &paths)));
        }
        Some(_) => {}
        None => response.push(Node::View(series(
            "Modal coordinates q (kg^½ m)",
            &[format!("{}/*/q", p("hull/modal"))],
        ))),
    }
    if content.with_bubble {
        response.push(Node::View(series(
            "Bubble radius (m)",
            &[p("bubble/radius_m")],
        )));
    }
    if content.with_sections {
        response.push(Node::View(
            ViewSpec::bar_chart("Vertical bending moment M(x) now (N m)")
                .with_contents([format!("+ {}", p("hull/section_now/vertical_moment"))]),
        ));
    }
    response.push(Node::View(rising(
        "Energy ledger (J)",
        &[p("energy/totals")],
    )));
    response.push(Node::View(rising(
        "Dissipated by mechanism (J)",
        &[p("energy/dissipated")],
    )));
    response.push(Node::View(series(
        "Energy balance error (J)",
        &[p("energy/balance_error")],
    )));
    let mut tabs = vec![Node::grid(response, 2).named("Response")];
    if content.with_sections {
        tabs.push(
            Node::grid(
                vec![
                    Node::View(
                        ViewSpec::bar_chart("M(x) now (N m)").with_contents([format!(
                            "+ {}",
                            p("hull/section_now/vertical_moment")
                        )]),
                    ),
                    Node::View(
                        ViewSpec::bar_chart("V(x) now (N)")
                            .with_contents([format!("+ {}", p("hull/section_now/vertical_shear"))]),
                    ),
                    Node::View(
                        ViewSpec::bar_chart("M(x) envelope: max, min (N m)").with_contents([
                            format!("+ {}", p("hull/section_envelope/vertical_moment_max")),
                            format!("+ {}", p("hull/section_envelope/vertical_moment_min")),
                        ]),
                    ),
                    Node::View(
                        ViewSpec::bar_chart("V(x) envelope: max, min (N)").with_contents([
                            format!("+ {}", p("hull/section_envelope/vertical_shear_max")),
                            format!("+ {}", p("hull/section_envelope/vertical_shear_min")),
                        ]),
                    ),
                    Node::View(series(
                        "Vertical bending moment at each station (N m)",
                        &[p("hull/section/vertical_moment_nm")],
                    )),
                    Node::View(series(
                        "Vertical shear at each station (N)",
                        &[p("hull/section/vertical_shear_n")],
                    )),
                ],
                2,
            )
            .named("Section loads"),
        );
    }
    if !content.devices.is_empty() || !content.diagnostics.is_empty() {
        let mut views: Vec<Node> = content
            .devices
            .iter()
            .map(|d| {
                Node::View(series(
                    &format!("{d}: displacement (m | rad)"),
                    &[p(&format!("state/displacement/{d}"))],
                ))
            })
            .collect();
        views.extend(content.diagnostics.iter().map(|m| {
            Node::View(series(
                &format!("{m}: diagnostics"),
                &[format!("{}/**", p(&format!("diagnostics/{m}")))],
            ))
        }));
        tabs.push(Node::grid(views, 2).named("Devices"));
    }
    tabs.push(newton_layout(prefix));
    let mut left = Vec::new();
    if content.with_3d {
        let mut view = ViewSpec::spatial_3d("Experiment (3-D)")
            .with_origin(p("scene"))
            .with_contents(["+ $origin/**"]);
        if let Some((eye, target)) = content.camera {
            view = view.with_eye(eye, target);
        }
        left.push(Node::View(view));
    }
    left.push(Node::View(
        ViewSpec::text("Run")
            .with_origin(p("run"))
            .with_contents(["+ $origin/**"]),
    ));
    Node::horizontal(vec![Node::tabs(left), Node::tabs(tabs)], vec![0.42, 0.58])
}

/// The convergence tab: log10 of the iteration norms on the `newton_iteration` timeline with
/// the residual tolerance as a reference line, and the iterations per step.
pub fn newton_layout(prefix: &str) -> Node {
    let p = |s: &str| format!("+ /{prefix}{s}");
    Node::grid(
        vec![
            Node::View(
                ViewSpec::time_series("log10 relative residual ‖R‖∞ / force scale, tolerance")
                    .with_contents([
                        p("newton/log10/relative_residual"),
                        p("newton/log10/residual_tolerance"),
                    ]),
            ),
            Node::View(
                ViewSpec::time_series("log10 ‖R‖∞ (N | N m) and log10 ‖δx‖∞ (m | rad)")
                    .with_contents([
                        p("newton/log10/residual_norm_inf"),
                        p("newton/log10/increment_norm_inf"),
                    ]),
            ),
            Node::View(
                ViewSpec::time_series("Newton iterations per step")
                    .with_contents([p("newton/iterations_per_step")]),
            ),
            Node::View(
                ViewSpec::time_series("Iteration index within its step")
                    .with_contents([p("newton/iteration")]),
            ),
        ],
        2,
    )
    .named("Newton (newton_iteration timeline)")
}

/// Sends the default layout of `content` to `rec`.
pub fn send_default_layout(
    rec: &rerun::RecordingStream,
    prefix: &str,
    content: &LayoutContent,
) -> Result<(), RecordingError> {
    send_layout(rec, &default_layout(prefix, content), TIME_TIMELINE)
}
