//! The bubble calculator: similitude values and the simulated history in brief, as a
//! serialisable report and as a readable table.

use super::calibration::{Calibration, CalibrationTarget};
use super::config::BubbleConfig;
use super::error::BubbleError;
use super::history::{RetentionOf, StopRule, Termination};
use super::setup::PreparedBubble;

/// Similitude values, as reported.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SimilitudeReport {
    /// First bubble period, s.
    pub period_s: f64,
    /// Maximum radius of the first pulse, m.
    pub max_radius_m: f64,
}

/// A radius extremum, as reported.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ExtremumReport {
    /// Time after detonation, s.
    pub t_s: f64,
    /// Radius, m.
    pub radius_m: f64,
    /// Centre depth, m.
    pub depth_m: f64,
}

/// Where the bubble vented (or otherwise stopped acting).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct VentReport {
    /// Time after detonation, s.
    pub t_s: f64,
    /// Centre depth, m.
    pub depth_m: f64,
    /// Radius, m.
    pub radius_m: f64,
}

/// The bubble calculator's result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BubbleReport {
    /// Charge name.
    pub charge: String,
    /// Charge mass, kg.
    pub mass_kg: f64,
    /// Charge depth, m.
    pub depth_m: f64,
    /// Similitude first period and maximum radius.
    pub similitude: SimilitudeReport,
    /// Radius maxima.
    pub maxima: Vec<ExtremumReport>,
    /// Radius minima.
    pub minima: Vec<ExtremumReport>,
    /// Rise of the centre over each pulse (detonation or previous minimum to this minimum), m.
    pub migration_per_pulse_m: Vec<f64>,
    /// Duration of each pulse (between successive minima, the first from detonation), s.
    pub periods_s: Vec<f64>,
    /// Energy radiated at each minimum, J.
    pub energy_radiated_per_pulse_j: Vec<f64>,
    /// Where the bubble vented, if it did.
    pub vented: Option<VentReport>,
    /// Why the simulated history ends, in words.
    pub stopped: String,
    /// The calibration of the gas constant.
    pub calibration: Calibration,
    /// Initial bubble (gas) energy per kg of charge, J/kg.
    pub bubble_energy_j_per_kg: f64,
    /// Model settings used.
    pub gas_gamma: f64,
    /// Drag coefficient used.
    pub drag_coefficient: f64,
    /// Energy retention per pulse used (dimensionless).
    pub energy_retention: f64,
    /// Which energy the retention applies to.
    pub energy_retention_of: RetentionOf,
    /// Water depth used, m (none: deep water).
    pub water_depth_m: Option<f64>,
}

/// Runs the bubble calculator: calibrates the model of `config` and integrates it through
/// `pulses` minima (or until it vents).
pub fn bubble_report(config: &BubbleConfig, pulses: usize) -> Result<BubbleReport, BubbleError> {
    let prepared = PreparedBubble::new(config, None)?;
    let t0 = config.detonation_time_s;
    let stop = StopRule {
        end_time_s: t0 + 20.0 * prepared.similitude.period_s * (pulses.max(1) as f64),
        after_minima: Some(pulses.max(1)),
        after_maxima: None,
    };
    let history = prepared.integrate(stop)?;
    let extremum = |t: f64, radius_m: f64, depth_m: f64| ExtremumReport {
        t_s: t - t0,
        radius_m,
        depth_m,
    };
    let maxima = history
        .maxima()
        .iter()
        .map(|m| extremum(m.time_s, m.radius_m, m.depth_m))
        .collect();
    let minima: Vec<ExtremumReport> = history
        .minima()
        .iter()
        .map(|m| extremum(m.time_s, m.radius_m, m.depth_m))
        .collect();
    let mut previous_depth = config.depth_m;
    let mut previous_time = 0.0;
    let mut migration = Vec::new();
    let mut periods = Vec::new();
    for m in &minima {
        migration.push(previous_depth - m.depth_m);
        periods.push(m.t_s - previous_time);
        previous_depth = m.depth_m;
        previous_time = m.t_s;
    }
    let vented = match history.termination() {
        Termination::Vented {
            time_s,
            depth_m,
            radius_m,
        } => Some(VentReport {
            t_s: time_s - t0,
            depth_m,
            radius_m,
        }),
        _ => None,
    };
    Ok(BubbleReport {
        charge: prepared.charge.name.clone(),
        mass_kg: config.mass_kg,
        depth_m: config.depth_m,
        similitude: SimilitudeReport {
            period_s: prepared.similitude.period_s,
            max_radius_m: prepared.similitude.max_radius_m,
        },
        maxima,
        minima,
        migration_per_pulse_m: migration,
        periods_s: periods,
        energy_radiated_per_pulse_j: history
            .minima()
            .iter()
            .map(|m| m.energy_removed_j)
            .collect(),
        vented,
        stopped: history.termination().message(),
        calibration: prepared.calibration,
        bubble_energy_j_per_kg: prepared.calibration.initial_gas_energy_j / config.mass_kg,
        gas_gamma: config.gas_gamma,
        drag_coefficient: config.drag_coefficient,
        energy_retention: config.energy_retention,
        energy_retention_of: config.energy_retention_of,
        water_depth_m: config.water_depth_m,
    })
}

/// The report as a readable text table.
pub fn render_text(report: &BubbleReport) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let target = match report.calibration.target {
        CalibrationTarget::Period => "first period",
        CalibrationTarget::Radius => "maximum radius",
    };
    let _ = writeln!(
        s,
        "Explosion bubble: {} kg {} at {} m depth ({})",
        report.mass_kg,
        report.charge,
        report.depth_m,
        report
            .water_depth_m
            .map_or("no sea bed".to_string(), |h| format!("sea bed at {h} m")),
    );
    let _ = writeln!(
        s,
        "Similitude:  first period {:.4} s, maximum radius {:.3} m",
        report.similitude.period_s, report.similitude.max_radius_m
    );
    let _ = writeln!(
        s,
        "Model:       incompressible migrating bubble (Hicks), gas γ = {}, drag C_D = {}, \
         {:.0} % of the {} energy kept per pulse",
        report.gas_gamma,
        report.drag_coefficient,
        100.0 * report.energy_retention,
        match report.energy_retention_of {
            RetentionOf::Total => "total",
            RetentionOf::Gas => "gas",
        }
    );
    let _ = writeln!(
        s,
        "Calibrated:  to the {target}{} ({} model runs); bubble energy {:.3} MJ/kg",
        if report.calibration.free_field {
            " in the free field (here the bubble does not complete its first pulse)"
        } else {
            ""
        },
        report.calibration.evaluations,
        report.bubble_energy_j_per_kg / 1e6
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "pulse |  max t (s)  max a (m)  depth (m) |  min t (s)  min a (m)  depth (m) | period (s)  rise (m)"
    );
    let _ = writeln!(
        s,
        "------+-----------------------------------+-----------------------------------+--------------------"
    );
    let rows = report.maxima.len().max(report.minima.len());
    let cell = |e: Option<&ExtremumReport>| {
        e.map_or(format!("{:>33}", "—"), |e| {
            format!("{:>10.4} {:>10.3} {:>10.3}", e.t_s, e.radius_m, e.depth_m)
        })
    };
    for i in 0..rows {
        let tail = match (report.periods_s.get(i), report.migration_per_pulse_m.get(i)) {
            (Some(p), Some(r)) => format!("{p:>10.4} {r:>9.3}"),
            _ => String::new(),
        };
        let _ = writeln!(
            s,
            "{:>5} | {} | {} | {}",
            i + 1,
            cell(report.maxima.get(i)),
            cell(report.minima.get(i)),
            tail
        );
    }
    let _ = writeln!(s);
    if let Some(v) = report.vented {
        let _ = writeln!(
            s,
            "VENTED at {:.4} s (centre depth {:.3} m, radius {:.3} m): the bubble loads stop there.",
            v.t_s, v.depth_m, v.radius_m
        );
    }
    let _ = writeln!(s, "History: {}.", report.stopped);
    s
}
