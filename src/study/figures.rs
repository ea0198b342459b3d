//! Static figures of a study (SVG), for a report without the viewer: the 2-node modal
//! coordinate, the bubble radius, the bending moment amidships, the energy dissipated per
//! mechanism over time, and the budget bar chart.

use super::runner::CaseOutcome;
use crate::plot::{BarChart, LinePlot, PlotError};
use std::path::{Path, PathBuf};

/// Writes the figures of a study into `<dir>/figures/`; returns the files written.
pub fn write_figures(
    dir: &Path,
    study: &str,
    outcomes: &[&CaseOutcome],
) -> Result<Vec<PathBuf>, PlotError> {
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures)
        .map_err(|e| PlotError::invalid("figures", figures.display(), e.to_string()))?;
    let mut written = Vec::new();
    if outcomes.is_empty() {
        return Ok(written);
    }
    // 2-node modal coordinate, every case overlaid
    let mut plot = LinePlot::new(format!("{study}: vertical 2-node modal coordinate"))
        .x_label("time (s)")
        .y_label("q₂ = φᵀMx (√kg·m)");
    for o in outcomes {
        if let Some(k) = o
            .histories
            .modal_names
            .iter()
            .position(|n| n == "vertical_2node")
        {
            plot = plot.series(
                o.summary.name.clone(),
                &o.histories.time_s,
                &o.histories.modal[k],
            );
        }
    }
    let path = figures.join("modal_2node.svg");
    plot.write_svg(&path)?;
    written.push(path);

    // lateral 2-node, where it moves
    let lateral: Vec<&&CaseOutcome> = outcomes
        .iter()
        .filter(|o| {
            o.histories
                .modal_names
                .iter()
                .position(|n| n == "lateral_2node")
                .is_some_and(|k| o.histories.modal[k].iter().any(|q| q.abs() > 1e-9))
        })
        .collect();
    if !lateral.is_empty() {
        let mut plot = LinePlot::new(format!("{study}: lateral 2-node modal coordinate"))
            .x_label("time (s)")
            .y_label("q (√kg·m)");
        for o in lateral {
            if let Some(k) = o
                .histories
                .modal_names
                .iter()
                .position(|n| n == "lateral_2node")
            {
                plot = plot.series(
                    o.summary.name.clone(),
                    &o.histories.time_s,
                    &o.histories.modal[k],
                );
            }
        }
        let path = figures.join("modal_lateral_2node.svg");
        plot.write_svg(&path)?;
        written.push(path);
    }

    // bending moment amidships
    let mut plot = LinePlot::new(format!("{study}: vertical bending moment amidships"))
        .x_label("time (s)")
        .y_label("M (MN·m)");
    for o in outcomes {
        let m: Vec<f64> = o
            .histories
            .midship_vertical_moment_nm
            .iter()
            .map(|v| v / 1e6)
            .collect();
        plot = plot.series(o.summary.name.clone(), &o.histories.time_s, &m);
    }
    let path = figures.join("bending_moment_midship.svg");
    plot.write_svg(&path)?;
    written.push(path);

    // bubble radius (once: the cases share a charge or differ little)
    let with_bubble: Vec<&&CaseOutcome> = outcomes
        .iter()
        .filter(|o| !o.histories.bubble_radius_m.is_empty())
        .collect();
    if !with_bubble.is_empty() {
        let mut plot = LinePlot::new(format!("{study}: bubble radius"))
            .x_label("time (s)")
            .y_label("radius (m)");
        let mut seen: Vec<Vec<f64>> = Vec::new();
        for o in with_bubble {
            if seen.iter().any(|s| s == &o.histories.bubble_radius_m) {
                continue;
            }
            seen.push(o.histories.bubble_radius_m.clone());
            plot = plot.series(
                o.summary.name.clone(),
                &o.histories.time_s,
                &o.histories.bubble_radius_m,
            );
        }
        let path = figures.join("bubble_radius.svg");
        plot.write_svg(&path)?;
        written.push(path);
    }

    // energy dissipated per mechanism, one figure per case that dissipates
    for o in outcomes {
        let h = &o.histories;
        let dissipating: Vec<usize> = (0..h.energy_names.len().saturating_sub(1))
            .filter(|&k| h.energy_j[k].last().is_some_and(|e| e.abs() > 1e-9))
            .collect();
        if dissipating.is_empty() {
            continue;
        }
        let mut plot = LinePlot::new(format!(
            "{}: energy dissipated per mechanism",
            o.summary.name
        ))
        .x_label("time (s)")
        .y_label("energy (kJ)");
        for k in dissipating {
            let e: Vec<f64> = h.energy_j[k].iter().map(|v| v / 1e3).collect();
            plot = plot.series(h.energy_names[k].clone(), &h.time_s, &e);
        }
        let file = format!("energy_{}.svg", o.summary.name.replace('/', "_"));
        let path = figures.join(file);
        plot.write_svg(&path)?;
        written.push(path);
    }

    // the budget: % of the input dissipated by each mechanism, per case
    let mechanisms = super::cli::mechanisms(outcomes);
    if !mechanisms.is_empty() {
        let names: Vec<String> = outcomes.iter().map(|o| o.summary.name.clone()).collect();
        let mut chart = BarChart::new(format!("{study}: energy dissipated by each mechanism"))
            .y_label("% of the energy given to the hull")
            .categories(&names)
            .stacked();
        for m in &mechanisms {
            let values: Vec<f64> = outcomes
                .iter()
                .map(|o| {
                    o.summary
                        .dissipated_percent
                        .get(m)
                        .copied()
                        .unwrap_or(0.0)
                        .max(0.0)
                })
                .collect();
            chart = chart.series(m.clone(), &values);
        }
        let width = (160.0 + 70.0 * names.len() as f64).max(800.0);
        let path = figures.join("damping_budget.svg");
        chart.size(width, 560.0).write_svg(&path)?;
        written.push(path);
        // the whipping share: all dissipation beside the part taken from the vertical and
        // lateral bending modes (the rest is axial, torsion, rigid motion and devices' DOF)
        let total: Vec<f64> = outcomes
            .iter()
            .map(|o| o.summary.dissipated_percent.values().sum::<f64>().max(0.0))
            .collect();
        let whipping: Vec<f64> = outcomes
            .iter()
            .map(|o| {
                o.summary
                    .whipping_dissipated_percent
                    .values()
                    .sum::<f64>()
                    .max(0.0)
            })
            .collect();
        let chart = BarChart::new(format!(
            "{study}: energy dissipated, all modes and whipping (vertical + lateral bending) modes"
        ))
        .y_label("% of the energy given to the hull")
        .categories(&names)
        .series("all modes", &total)
        .series("whipping modes", &whipping);
        let path = figures.join("damping_budget_whipping.svg");
        chart.size(width, 560.0).write_svg(&path)?;
        written.push(path);
    }
    Ok(written)
}
