//! Figures of a sweep: the response (peak midship bending moment, and ζ of the 2-node mode)
//! versus each numeric parameter, one line per combination of the others; and, when two
//! parameters are numeric, a 2-D map of the peak moment over them (one per combination of the
//! remaining parameters).

use super::plan::SweepPlan;
use super::table::{ColumnValues, Table};
use crate::plot::{LinePlot, PlotError};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Responses plotted: table column, axis label, scale to the plotted unit.
const RESPONSES: [(&str, &str, f64); 3] = [
    ("peak_midship_moment_nm", "peak midship moment (MN·m)", 1e-6),
    (
        "peak_hull_moment_nm",
        "peak moment along the hull (MN·m)",
        1e-6,
    ),
    ("zeta_2node", "ζ wet 2-node (%)", 100.0),
];

fn floats<'a>(t: &'a Table, name: &str) -> Option<&'a Vec<Option<f64>>> {
    match t.column(name) {
        Some(ColumnValues::Float(v)) => Some(v),
        _ => None,
    }
}

/// Numeric parameters with more than one value: (index, name).
fn numeric_parameters(plan: &SweepPlan, t: &Table) -> Vec<(usize, String)> {
    plan.parameters
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            floats(t, &p.name).is_some_and(|v| {
                let mut d: Vec<f64> = v.iter().flatten().copied().collect();
                d.sort_by(f64::total_cmp);
                d.dedup();
                d.len() > 1
            })
        })
        .map(|(k, p)| (k, p.name.clone()))
        .collect()
}

/// Key of a row: the labels of every parameter but `except`.
fn group_key(plan: &SweepPlan, row: usize, except: &[usize]) -> String {
    plan.parameters
        .iter()
        .enumerate()
        .filter(|(k, _)| !except.contains(k))
        .map(|(k, p)| format!("{} = {}", p.name, plan.points[row].settings[k].1))
        .collect::<Vec<_>>()
        .join(", ")
}

fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}

/// Writes the figures into `dir`; returns the files.
pub fn write_figures(plan: &SweepPlan, t: &Table, dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir)
        .map_err(|e| PlotError::invalid("figures", dir.display(), e.to_string()))?;
    let mut written = Vec::new();
    let numeric = numeric_parameters(plan, t);
    for (k, name) in &numeric {
        let xs = floats(t, name).cloned().unwrap_or_default();
        for (column, label, scale) in RESPONSES {
            let Some(ys) = floats(t, column) else {
                continue;
            };
            let mut groups: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
            for row in 0..t.rows() {
                if let (Some(x), Some(y)) = (xs[row], ys[row]) {
                    groups
                        .entry(group_key(plan, row, &[*k]))
                        .or_default()
                        .push((x, y * scale));
                }
            }
            if groups.is_empty() || groups.len() > 16 {
                continue;
            }
            let mut plot = LinePlot::new(format!("{}: {label} vs {name}", plan.file.sweep.name))
                .x_label(name.clone())
                .y_label(label);
            for (g, mut pts) in groups {
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let (px, py): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
                let g = if g.is_empty() { column.to_string() } else { g };
                plot = plot.series(g, &px, &py);
            }
            let path = dir.join(format!("{}_vs_{}.svg", file_stem(column), file_stem(name)));
            plot.write_svg(&path)?;
            written.push(path);
        }
    }
    if numeric.len() >= 2 {
        let (ka, a) = &numeric[0];
        let (kb, b) = &numeric[1];
        let xa = floats(t, a).cloned().unwrap_or_default();
        let xb = floats(t, b).cloned().unwrap_or_default();
        if let Some(ys) = floats(t, "peak_midship_moment_nm") {
            let mut groups: BTreeMap<String, Vec<(f64, f64, Option<f64>)>> = BTreeMap::new();
            for row in 0..t.rows() {
                if let (Some(x), Some(y)) = (xa[row], xb[row]) {
                    groups
                        .entry(group_key(plan, row, &[*ka, *kb]))
                        .or_default()
                        .push((x, y, ys[row].map(|v| v * 1e-6)));
                }
            }
            for (g, cells) in &groups {
                let title = if g.is_empty() {
                    format!("{}: peak midship moment (MN·m)", plan.file.sweep.name)
                } else {
                    format!("{}: peak midship moment (MN·m), {g}", plan.file.sweep.name)
                };
                let svg = heat_map(&title, a, b, cells);
                let suffix = if g.is_empty() {
                    String::new()
                } else {
                    format!("_{}", file_stem(&g.replace(" = ", "_")))
                };
                let path = dir.join(format!("map_{}_{}{suffix}.svg", file_stem(a), file_stem(b)));
                std::fs::write(&path, svg)
                    .map_err(|e| PlotError::invalid("figures", path.display(), e.to_string()))?;
                written.push(path);
            }
        }
    }
    Ok(written)
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Viridis-like ramp (five anchors of matplotlib's viridis, linear between), `u` in [0, 1].
fn colour(u: f64) -> String {
    const ANCHORS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let s = u.clamp(0.0, 1.0) * 4.0;
    let i = (s.floor() as usize).min(3);
    let f = s - i as f64;
    let (a, b) = (ANCHORS[i], ANCHORS[i + 1]);
    let mix = |x: f64, y: f64| (x + f * (y - x)).round() as u8;
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// A heat map: one cell per (x, y) grid value, coloured by the value, printed in the cell.
pub fn heat_map(
    title: &str,
    x_name: &str,
    y_name: &str,
    cells: &[(f64, f64, Option<f64>)],
) -> String {
    let mut xs: Vec<f64> = cells.iter().map(|c| c.0).collect();
    let mut ys: Vec<f64> = cells.iter().map(|c| c.1).collect();
    for v in [&mut xs, &mut ys] {
        v.sort_by(f64::total_cmp);
        v.dedup();
    }
    let values: Vec<f64> = cells.iter().filter_map(|c| c.2).collect();
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    // values spanning more than a decade are coloured on a log scale
    let log = lo > 0.0 && hi / lo > 10.0;
    let shade = |v: f64| {
        if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
            0.5
        } else if log {
            (v.ln() - lo.ln()) / (hi.ln() - lo.ln())
        } else {
            (v - lo) / (hi - lo)
        }
    };
    let (cw, ch) = (
        (560.0 / xs.len() as f64).clamp(40.0, 120.0),
        (360.0 / ys.len() as f64).clamp(28.0, 80.0),
    );
    let (left, top) = (90.0, 50.0);
    let width =
        (left + cw * xs.len() as f64 + 30.0).max(left + 7.6 * title.chars().count() as f64 + 20.0);
    let height = top + ch * ys.len() as f64 + 76.0;
    let mut s = String::new();
    let _ = write!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" \
         font-family=\"DejaVu Sans, Verdana, Arial, sans-serif\" font-size=\"12\">\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\
         <text x=\"{left}\" y=\"24\" font-size=\"14\">{}</text>",
        escape(title)
    );
    for &(x, y, v) in cells {
        let (Some(i), Some(j)) = (
            xs.iter().position(|&a| a == x),
            ys.iter().position(|&b| b == y),
        ) else {
            continue;
        };
        let px = left + cw * i as f64;
        // the largest y at the top
        let py = top + ch * (ys.len() - 1 - j) as f64;
        let (fill, text) = match v {
            Some(v) => (colour(shade(v)), format!("{v:.4}")),
            None => ("#dddddd".to_string(), "—".to_string()),
        };
        let ink = if v.is_some_and(|v| shade(v) > 0.6) {
            "black"
        } else {
            "white"
        };
        let _ = write!(
            s,
            "<rect x=\"{px:.1}\" y=\"{py:.1}\" width=\"{cw:.1}\" height=\"{ch:.1}\" fill=\"{fill}\" stroke=\"white\"/>\
             <text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\" fill=\"{ink}\">{text}</text>",
            px + cw / 2.0,
            py + ch / 2.0 + 4.0
        );
    }
    for (i, x) in xs.iter().enumerate() {
        let _ = write!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{x}</text>",
            left + cw * (i as f64 + 0.5),
            top + ch * ys.len() as f64 + 16.0
        );
    }
    for (j, y) in ys.iter().enumerate() {
        let _ = write!(
            s,
            "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{y}</text>",
            left - 6.0,
            top + ch * (ys.len() - 1 - j) as f64 + ch / 2.0 + 4.0
        );
    }
    let _ = writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\
         <text transform=\"translate(16 {:.1}) rotate(-90)\" text-anchor=\"middle\">{}</text></svg>",
        left + cw * xs.len() as f64 / 2.0,
        top + ch * ys.len() as f64 + 40.0,
        escape(x_name),
        top + ch * ys.len() as f64 / 2.0,
        escape(y_name)
    );
    let note = if log {
        "colour: log scale"
    } else {
        "colour: linear scale"
    };
    s.insert_str(
        s.len() - "</svg>\n".len(),
        &format!(
            "<text x=\"{left}\" y=\"{:.1}\" fill=\"#555\">{note}</text>",
            top + ch * ys.len() as f64 + 62.0
        ),
    );
    s
}
