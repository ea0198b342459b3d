//! The default Rerun layout of a recording: the 3-D experiment beside tabs of plots. The
//! first tab is the study's own (chosen by the study name the run metadata carries: the
//! sloshing tanks in `sloshing`, the absorber's motion in `internal_absorber`, …), then the
//! general tabs (response, section loads, devices, Newton convergence, flight recorder). A run
//! that fails gets a second blueprint at its end that opens the flight recorder on the
//! `newton_iteration` timeline.

use super::blueprint_builder::{send_layout_with_id, Node, ViewSpec};
pub use super::blueprint_newton::{flight_recorder_layout, newton_layout};
pub use super::layout_content::LayoutContent;
use super::rerun_sink::LOG10_GAS_PRESSURE_PATH;
use super::rerun_stream::{ITERATION_TIMELINE, TIME_TIMELINE};
use super::RecordingError;

/// The layout name (`recording.layout`, `--layout`) that opens on the Newton tab, on the
/// `newton_iteration` timeline.
pub const NEWTON_LAYOUT: &str = "newton";

/// The layout names `recording.layout` accepts.
pub const LAYOUT_NAMES: [&str; 9] = [
    "dry_whipping",
    "wet_whipping",
    "bubble_pulse",
    "measured_comparison",
    "internal_absorber",
    "sloshing",
    "damping_budget",
    "generic",
    NEWTON_LAYOUT,
];

/// The study-specific first tab of a layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StudyLayout {
    /// `dry_whipping`: the hull damping mechanisms in vacuum.
    DryWhipping,
    /// `wet_whipping`: added mass, drag and radiation.
    WetWhipping,
    /// `bubble_pulse`: the bubble (Hicks or Geers–Hunter) and the whipping it drives.
    BubblePulse,
    /// `internal_absorber`: rafts, modal deck and absorber motion.
    InternalAbsorber,
    /// `sloshing`: the tanks' sloshing modes and the lateral response.
    Sloshing,
    /// A case run for the damping budget: the mechanisms and their share of the energy.
    DampingBudget,
    /// Any other run: no study tab.
    #[default]
    Generic,
}

impl StudyLayout {
    /// The layout of a study name (`sloshing`, `bubble_pulse`, …), also as a study's case
    /// recording names it (`sloshing-keel_tanks`).
    pub fn of_study(study: &str) -> Self {
        let name = LAYOUT_NAMES[..7]
            .iter()
            .find(|s| {
                study
                    .strip_prefix(**s)
                    .is_some_and(|rest| rest.is_empty() || rest.starts_with('-'))
            })
            .copied()
            .unwrap_or(study);
        match name {
            "dry_whipping" => Self::DryWhipping,
            "wet_whipping" => Self::WetWhipping,
            "bubble_pulse" | "measured_comparison" => Self::BubblePulse,
            "internal_absorber" => Self::InternalAbsorber,
            "sloshing" => Self::Sloshing,
            "damping_budget" => Self::DampingBudget,
            _ => Self::Generic,
        }
    }
}

/// A tank's sloshing directions in its diagnostics (`<direction>_mode1_…`), the words for
/// them and their colours in the sloshing tab.
pub const TANK_MODE_COLOURS: [(&str, &str, &str); 2] =
    [("breadth", "across", "blue"), ("length", "along", "orange")];
pub(super) const TANK_MODE_RGBA: [u32; 2] = [0x1F77_B4FF, 0xFF7F_0EFF];

/// The ledger's terms (`energy/totals`, in field order), their colours and the colours' names
/// for the plot title (the ledger plot has no legend: its four curves fill every corner).
pub const LEDGER_COLOURS: [(&str, u32, &str); 4] = [
    ("kinetic", 0xD627_28FF, "red"),
    ("potential", 0x9467_BDFF, "purple"),
    ("input", 0x2020_20FF, "black"),
    ("dissipated", 0x8C8C_8CFF, "grey"),
];

/// Most diagnostic scalars of one model drawn as views of their own (the hydro model has 5:
/// speed, Rn, KC, C_d and the attached fraction).
const FIELD_VIEWS: usize = 6;

/// Most series of a view that get a legend: a longer legend would cover the plot (the names
/// remain on hover).
const LEGEND_SERIES: usize = 8;

/// A diagnostic scalar's name in words with its unit: `relative_speed_max_m_s` →
/// `relative speed max (m/s)`.
fn field_title(field: &str) -> String {
    let unit = crate::diagnostics::unit_of_name(field);
    let suffix = match unit {
        "m/s^2" => "_m_s2",
        "m/s" => "_m_s",
        "N m" => "_nm",
        "Pa" => "_pa",
        "rad" => "_rad",
        "m" => "_m",
        "N" => "_n",
        "J" => "_j",
        "s" => "_s",
        _ => "",
    };
    let words = field
        .strip_suffix(suffix)
        .unwrap_or(field)
        .replace('_', " ");
    let unit = if unit == "1" { "–" } else { unit };
    format!("{words} ({unit})")
}

/// Views named in one place, so the study tabs and the general tabs say the same.
struct Views<'a> {
    prefix: &'a str,
    content: &'a LayoutContent,
}

impl Views<'_> {
    fn p(&self, s: &str) -> String {
        format!("/{}{s}", self.prefix)
    }

    fn series(&self, name: &str, paths: &[String]) -> Node {
        Node::View(
            ViewSpec::time_series(name).with_contents(paths.iter().map(|q| format!("+ {q}"))),
        )
    }

    /// A plot of one scalar (its name in the title, no legend).
    fn single(&self, name: &str, path: String) -> Node {
        Node::View(
            ViewSpec::time_series(name)
                .with_contents([format!("+ {path}")])
                .without_legend(),
        )
    }

    fn rising(&self, name: &str, paths: &[String]) -> Node {
        Node::View(
            ViewSpec::rising_series(name).with_contents(paths.iter().map(|q| format!("+ {q}"))),
        )
    }

    /// The modal coordinates whose names pass `keep` (all when `None` were recorded).
    fn modes(&self, keep: impl Fn(&str) -> bool, title: &str) -> Option<Node> {
        match &self.content.modes {
            Some(modes) => {
                let paths: Vec<String> = modes
                    .iter()
                    .filter(|m| keep(m))
                    .map(|m| self.p(&format!("hull/modal/{m}/q")))
                    .collect();
                (!paths.is_empty()).then(|| self.series(title, &paths))
            }
            None => Some(self.series(title, &[format!("{}/**", self.p("hull/modal"))])),
        }
    }

    fn dissipated(&self) -> Node {
        self.rising(
            "Dissipated by mechanism (J)",
            &[self.p("energy/dissipated")],
        )
    }

    /// The energy ledger: without a legend, the colours named in the title (the compare
    /// recording, with its own colours, keeps the legend).
    fn ledger(&self) -> Node {
        self.ledger_titled("Energy")
    }

    fn ledger_titled(&self, title: &str) -> Node {
        if !self.prefix.is_empty() {
            return self.rising(&format!("{title} (J)"), &[self.p("energy/totals")]);
        }
        let names: Vec<String> = LEDGER_COLOURS
            .iter()
            .map(|(term, _, colour)| format!("{term} {colour}"))
            .collect();
        Node::View(
            ViewSpec::time_series(format!("{title} (J): {}", names.join(", ")))
                .with_contents([format!("+ {}", self.p("energy/totals"))])
                .without_legend(),
        )
    }

    fn balance(&self) -> Node {
        self.single("Energy balance error (J)", self.p("energy/balance_error"))
    }

    fn moment_now(&self, title: &str) -> Option<Node> {
        self.content.with_sections.then(|| {
            Node::View(
                ViewSpec::bar_chart(title)
                    .with_contents([format!("+ {}", self.p("hull/section_now/vertical_moment"))])
                    .without_legend(),
            )
        })
    }

    fn moment_envelope(&self) -> Option<Node> {
        self.content.with_sections.then(|| {
            Node::View(
                ViewSpec::bar_chart("M(x) envelope so far: max red, min blue (N m)")
                    .with_contents([
                        format!("+ {}", self.p("hull/section_envelope/vertical_moment_max")),
                        format!("+ {}", self.p("hull/section_envelope/vertical_moment_min")),
                    ])
                    .without_legend(),
            )
        })
    }

    fn bubble_title(&self, what: &str) -> String {
        match &self.content.bubble_model {
            Some(m) => format!("Bubble {what} ({m} model)"),
            None => format!("Bubble {what}"),
        }
    }

    /// `view` with its legend hidden when it would list more than [`LEGEND_SERIES`] series.
    fn legend_for(view: ViewSpec, series: usize) -> Node {
        Node::View(if series > LEGEND_SERIES {
            view.without_legend()
        } else {
            view
        })
    }

    fn device_motion(&self, devices: &[String], what: &str) -> Vec<Node> {
        devices
            .iter()
            .map(|d| {
                let dofs = self
                    .content
                    .device_dofs
                    .iter()
                    .find(|(n, _)| n == d)
                    .map_or(0, |(_, k)| *k);
                let title = if dofs > LEGEND_SERIES {
                    format!("{d}: {what}, {dofs} DOF (names on hover)")
                } else {
                    format!("{d}: {what}")
                };
                Self::legend_for(
                    ViewSpec::time_series(title).with_contents([format!(
                        "+ {}",
                        self.p(&format!("state/displacement/{d}"))
                    )]),
                    dofs,
                )
            })
            .collect()
    }

    fn diagnostics(&self, models: &[String]) -> Vec<Node> {
        models
            .iter()
            .map(|m| {
                let fields = self.fields_of(m).len();
                let title = if fields > LEGEND_SERIES {
                    format!("{m}: diagnostics, {fields} scalars (names on hover)")
                } else {
                    format!("{m}: diagnostics")
                };
                Self::legend_for(
                    ViewSpec::time_series(title)
                        .with_contents([format!("+ {}/**", self.p(&format!("diagnostics/{m}")))]),
                    fields,
                )
            })
            .collect()
    }

    /// One view per diagnostic scalar of `models` (their magnitudes differ: KC against Rn; a
    /// `…_fraction` joins the view of the scalar before it, as the attached fraction joins
    /// C_d); one view for a model of more than [`FIELD_VIEWS`] scalars.
    fn diagnostic_views(&self, models: &[String]) -> Vec<Node> {
        self.content
            .diagnostic_fields
            .iter()
            .filter(|(m, _)| models.contains(m))
            .flat_map(|(m, fields)| {
                if fields.len() > FIELD_VIEWS {
                    return self.diagnostics(std::slice::from_ref(m));
                }
                let mut groups: Vec<Vec<&String>> = Vec::new();
                for f in fields {
                    match groups.last_mut() {
                        Some(g) if f.ends_with("_fraction") => g.push(f),
                        _ => groups.push(vec![f]),
                    }
                }
                groups
                    .into_iter()
                    .map(move |g| {
                        let title: Vec<String> = g.iter().map(|f| field_title(f)).collect();
                        let view =
                            ViewSpec::time_series(format!("{m}: {}", title.join(", ")))
                                .with_contents(g.iter().map(|f| {
                                    format!("+ {}", self.p(&format!("diagnostics/{m}/{f}")))
                                }));
                        Node::View(if g.len() == 1 {
                            view.without_legend()
                        } else {
                            view
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// The fields of `model`'s diagnostics.
    fn fields_of(&self, model: &str) -> &[String] {
        self.content
            .diagnostic_fields
            .iter()
            .find(|(m, _)| m == model)
            .map_or(&[], |(_, f)| f.as_slice())
    }

    /// A tank's first sloshing mode across (breadth) and along (length) the tank: its
    /// relative displacement, and its spring force on the hull, two views of two series in
    /// the colours of [`TANK_MODE_COLOURS`] named in the title (no legend over the curves).
    fn tank_views(&self, tank: &str) -> Vec<Node> {
        let fields = self.fields_of(tank);
        let pick = |quantity: &str| -> Vec<String> {
            TANK_MODE_COLOURS
                .iter()
                .map(|(direction, _, _)| format!("{direction}_mode1_{quantity}"))
                .filter(|n| fields.iter().any(|f| f == n))
                .map(|n| self.p(&format!("diagnostics/{tank}/{n}")))
                .collect()
        };
        let displacement = pick("relative_displacement_m");
        if displacement.len() != TANK_MODE_COLOURS.len() {
            return self.device_motion(&[tank.to_string()], "sloshing modes (m)");
        }
        let colours: Vec<String> = TANK_MODE_COLOURS
            .iter()
            .map(|(_, words, colour)| format!("{words} {colour}"))
            .collect();
        let colours = colours.join(", ");
        let view = |title: String, paths: Vec<String>| {
            Node::View(
                ViewSpec::time_series(title)
                    .with_contents(paths.into_iter().map(|q| format!("+ {q}")))
                    .without_legend(),
            )
        };
        vec![
            view(
                format!("{tank} mode 1 displacement (m): {colours}"),
                displacement,
            ),
            view(
                format!("{tank} mode 1 spring force (N): {colours}"),
                pick("spring_force_n"),
            ),
        ]
    }

    /// The study's own tab, if it has one: its views in a grid of two columns, the energy
    /// dissipated by mechanism below them across the tab.
    fn study_tab(&self) -> Option<Node> {
        let c = self.content;
        let vertical = |m: &str| m.starts_with("vertical");
        let lateral = |m: &str| m.starts_with("lateral");
        let mut views: Vec<Node> = Vec::new();
        let title = match c.study {
            StudyLayout::Generic => return None,
            StudyLayout::DryWhipping => {
                views.extend(self.modes(vertical, "Vertical modes q (kg^½ m): the decay"));
                views.extend(self.moment_now("M(x) now (N m)"));
                views.extend(self.diagnostics(&c.diagnostics));
                "Hull damping"
            }
            StudyLayout::WetWhipping => {
                views.extend(self.modes(vertical, "Vertical modes q (kg^½ m), wet"));
                views.extend(self.diagnostic_views(&c.diagnostics));
                "Hydrodynamics"
            }
            StudyLayout::BubblePulse => {
                if c.bubble_models.len() >= 2 {
                    let names: Vec<&str> =
                        c.bubble_models.iter().map(|(_, n)| n.as_str()).collect();
                    let models = names.join(" and ");
                    for (quantity, what) in [
                        ("radius_m", "radius (m)"),
                        ("centre_depth_m", "centre depth (m): migration"),
                        ("energy_mj", "energy T + V·P∞ + E_g (MJ)"),
                    ] {
                        views.push(
                            self.series(
                                &format!("Bubble {what}: {models}"),
                                &c.bubble_models
                                    .iter()
                                    .map(|(slug, _)| {
                                        self.p(&format!("bubble_models/{slug}/{quantity}"))
                                    })
                                    .collect::<Vec<_>>(),
                            ),
                        );
                    }
                } else if c.with_bubble {
                    views.push(
                        self.single(&self.bubble_title("radius (m)"), self.p("bubble/radius_m")),
                    );
                    views.push(self.series(
                        &self.bubble_title("centre (m): migration"),
                        &[self.p("bubble/centre")],
                    ));
                }
                views.extend(self.modes(vertical, "Vertical modes q (kg^½ m)"));
                views.extend(self.moment_envelope());
                if c.with_bubble && views.len() % 2 == 1 {
                    views.push(self.single(
                        &self.bubble_title("gas pressure, log10 (Pa)"),
                        self.p(LOG10_GAS_PRESSURE_PATH),
                    ));
                }
                "Bubble and whipping"
            }
            StudyLayout::InternalAbsorber => {
                let devices = c.devices_of(&["absorber", "sprung_mass", "modal_structure"]);
                views.extend(self.device_motion(&devices, "motion (m | rad)"));
                views.extend(self.diagnostic_views(&c.diagnostics_of(&devices)));
                views.extend(self.modes(vertical, "Vertical modes q (kg^½ m)"));
                "Absorber and devices"
            }
            StudyLayout::Sloshing => {
                let tanks = c.devices_of(&["tank"]);
                for t in &tanks {
                    views.extend(self.tank_views(t));
                }
                views.extend(self.modes(lateral, "Lateral modes q (kg^½ m)"));
                views.extend(self.modes(vertical, "Vertical modes q (kg^½ m)"));
                "Sloshing tanks"
            }
            StudyLayout::DampingBudget => {
                views.push(self.ledger_titled("Energy given and kept"));
                views.extend(self.modes(|_| true, "Modal coordinates q (kg^½ m)"));
                views.push(self.balance());
                views.extend(self.moment_envelope());
                "Damping budget"
            }
        };
        // no empty cell in the grid
        if views.len() % 2 == 1 && c.study != StudyLayout::DampingBudget {
            views.push(self.ledger());
        }
        // the study's question (what each mechanism takes away) on a row of its own, wide
        // and tall enough that its legend leaves the curves free
        Some(
            Node::vertical(
                vec![Node::grid(views, 2), self.dissipated()],
                vec![0.64, 0.36],
            )
            .named(title),
        )
    }
}

/// The default layout. `prefix` is the entity path prefix of the recording (`""`,
/// `compare/a/`).
///
/// Left: the 3-D experiment (tabbed with the run description). Right, in tabs:
/// - the study's own tab (see `StudyLayout`);
/// - **Response**: the modal coordinates (one series per mode), the bubble radius, the vertical
///   bending moment M(x) along the hull at the current time, the energy ledger, the energy
///   dissipated per mechanism and the balance error on its own panel;
/// - **Section loads**: M(x), V(x) and their envelopes, and the moment at each station over time;
/// - **Devices** (when there are any): device displacements and model diagnostics;
/// - **Newton**: log10 of the norms with the tolerance, solves per step by deciding criterion,
///   line-search halvings, the per-step log with the worst DOF;
/// - **Flight recorder**: a failed run's residual and increment vectors.
pub fn default_layout(prefix: &str, content: &LayoutContent) -> Node {
    layout_on_tab(prefix, content, None).0
}

/// The default layout opened on right-hand tab `tab` (`None`: the study's choice), and the
/// titles of the right-hand tabs.
pub fn layout_on_tab(
    prefix: &str,
    content: &LayoutContent,
    tab: Option<usize>,
) -> (Node, Vec<String>) {
    let v = Views { prefix, content };
    let p = |s: &str| v.p(s);
    let mut response: Vec<Node> = Vec::new();
    response.extend(v.modes(|_| true, "Modal coordinates q (kg^½ m)"));
    if content.with_bubble {
        response.push(v.single(&v.bubble_title("radius (m)"), p("bubble/radius_m")));
        response.push(v.single(
            &v.bubble_title("gas pressure, log10 (Pa)"),
            p(LOG10_GAS_PRESSURE_PATH),
        ));
    }
    response.extend(v.moment_now("Vertical bending moment M(x) now (N m)"));
    response.push(v.ledger());
    response.push(v.balance());
    // as in the study tabs: what each mechanism takes away on a wide row of its own (its
    // legend leaves the curves free), and no empty cell in the grid above it
    let bottom = match response.len() % 2 {
        1 => {
            let last = response.pop().expect("the balance view");
            Node::horizontal(vec![v.dissipated(), last], vec![0.5, 0.5])
        }
        _ => v.dissipated(),
    };
    let mut tabs = Vec::new();
    tabs.extend(v.study_tab());
    tabs.push(
        Node::vertical(vec![Node::grid(response, 2), bottom], vec![0.64, 0.36]).named("Response"),
    );
    if content.with_sections {
        tabs.push(
            Node::grid(
                vec![
                    Node::View(
                        ViewSpec::bar_chart("M(x) now (N m)")
                            .with_contents([format!("+ {}", p("hull/section_now/vertical_moment"))])
                            .without_legend(),
                    ),
                    Node::View(
                        ViewSpec::bar_chart("V(x) now (N)")
                            .with_contents([format!("+ {}", p("hull/section_now/vertical_shear"))])
                            .without_legend(),
                    ),
                    v.moment_envelope().expect("sections"),
                    Node::View(
                        ViewSpec::bar_chart("V(x) envelope so far: max red, min blue (N)")
                            .with_contents([
                                format!("+ {}", p("hull/section_envelope/vertical_shear_max")),
                                format!("+ {}", p("hull/section_envelope/vertical_shear_min")),
                            ])
                            .without_legend(),
                    ),
                    v.series(
                        "Vertical bending moment at each station (N m)",
                        &[p("hull/section/vertical_moment_nm")],
                    ),
                    v.series(
                        "Vertical shear at each station (N)",
                        &[p("hull/section/vertical_shear_n")],
                    ),
                ],
                2,
            )
            .named("Section loads"),
        );
    }
    if !content.devices.is_empty() || !content.diagnostics.is_empty() {
        let mut views = v.device_motion(&content.devices, "displacement (m | rad)");
        views.extend(v.diagnostics(&content.diagnostics));
        tabs.push(Node::grid(views, 2).named("Devices"));
    }
    tabs.push(newton_layout(prefix, content.max_iterations));
    tabs.push(flight_recorder_layout(prefix));
    let titles = tabs
        .iter()
        .map(|t| match t {
            Node::Container { name, .. } => name.clone().unwrap_or_default(),
            Node::View(v) => v.name().to_string(),
        })
        .collect();
    let active = if let Some(t) = tab.filter(|t| *t < tabs.len()) {
        t
    } else if content.failed {
        tabs.len() - 1
    } else if content.open_newton {
        tabs.len() - 2
    } else {
        0
    };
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
    let root = Node::horizontal(
        vec![Node::tabs(left), Node::tabs(tabs).with_active(active)],
        vec![0.42, 0.58],
    );
    (root, titles)
}

/// Sends the default layout of `content` to `rec`: on the `newton_iteration` timeline with
/// the flight recorder open when `content.failed` (a second blueprint, sent at the end of a
/// failed run, replaces the first).
pub fn send_default_layout(
    rec: &rerun::RecordingStream,
    prefix: &str,
    content: &LayoutContent,
) -> Result<(), RecordingError> {
    let timeline = if content.failed || content.open_newton {
        ITERATION_TIMELINE
    } else {
        TIME_TIMELINE
    };
    let id_base = if content.failed { 1 << 32 } else { 0 };
    // a reviewer's choice of the tab to open on (screenshots of every tab)
    let tab = std::env::var(OPEN_TAB_ENV)
        .ok()
        .and_then(|t| t.trim().parse::<usize>().ok());
    let (root, titles) = layout_on_tab(prefix, content, tab);
    let timeline = match tab {
        Some(t) if t < titles.len() => tab_timeline(t, titles.len()),
        _ => timeline,
    };
    send_layout_with_id(rec, &root, timeline, id_base)
}

/// Environment variable: the index of the right-hand tab the recorded layout opens on (0: the
/// study's tab; the Newton and flight-recorder tabs, the last two, on `newton_iteration`), so
/// that `rrd-screenshot` shows any tab. Unset or out of range: the study's choice.
pub const OPEN_TAB_ENV: &str = "WHIPSIM_OPEN_TAB";

/// The timeline a tab is read on: the last two (Newton, flight recorder) on
/// `newton_iteration`, the others on `sim_time`.
fn tab_timeline(tab: usize, tabs: usize) -> &'static str {
    if tab + 2 >= tabs {
        ITERATION_TIMELINE
    } else {
        TIME_TIMELINE
    }
}

#[cfg(test)]
#[path = "blueprint_tests.rs"]
mod tests;
