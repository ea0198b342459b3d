//! From a validated configuration to a calibrated bubble ready to integrate.

use super::calibration::{calibrate, Calibration};
use super::charge::Charge;
use super::config::{BubbleConfig, HullEnvelope};
use super::dynamics::{Boundary, BubbleDynamics};
use super::error::BubbleError;
use super::flow::BubbleFlow;
use super::history::{BubbleHistory, BubbleModel, InitialState, StopRule};
use super::similitude::Similitude;

/// A calibrated bubble: the charge, its similitude values and the model that meets one of them.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PreparedBubble {
    /// The charge.
    pub charge: Charge,
    /// Charge mass, kg.
    pub mass_kg: f64,
    /// Charge depth, m.
    pub depth_m: f64,
    /// Similitude first period and maximum radius.
    pub similitude: Similitude,
    /// The calibrated model.
    pub model: BubbleModel,
    /// How it was calibrated.
    pub calibration: Calibration,
}

impl PreparedBubble {
    /// Validates `config` (and the hull placement if `hull` is given), then calibrates.
    pub fn new(config: &BubbleConfig, hull: Option<&HullEnvelope>) -> Result<Self, BubbleError> {
        config.validate(hull)?;
        let charge = config.resolve_charge()?;
        let similitude = charge.similitude.evaluate(config.mass_kg, config.depth_m);
        let mut boundaries = Vec::new();
        if config.free_surface_image {
            boundaries.push(Boundary::free_surface());
        }
        if let Some(h) = config.water_depth_m {
            boundaries.push(Boundary::sea_bed(h));
        }
        let template = BubbleModel {
            dynamics: BubbleDynamics {
                water: config.water,
                gas_gamma: config.gas_gamma,
                gas_constant: 0.0,
                drag_coefficient: config.drag_coefficient,
                boundaries,
            },
            initial: InitialState {
                radius_m: config.initial_radius(&charge),
                radius_rate_m_s: 0.0,
                centre_m: config.charge_position_m(),
                vertical_velocity_m_s: 0.0,
            },
            detonation_time_s: config.detonation_time_s,
            energy_retention: config.energy_retention,
            energy_retention_of: config.energy_retention_of,
            relative_tolerance: config.relative_tolerance,
            vents_at_surface: true,
        };
        let (model, calibration) = calibrate(&template, config.calibrate, similitude)?;
        Ok(Self {
            charge,
            mass_kg: config.mass_kg,
            depth_m: config.depth_m,
            similitude,
            model,
            calibration,
        })
    }

    /// Integrates the bubble until `stop`.
    pub fn integrate(&self, stop: StopRule) -> Result<BubbleHistory, BubbleError> {
        BubbleHistory::integrate(&self.model, stop)
    }

    /// The incident flow over a run ending at `end_time_s` (s, run clock).
    pub fn flow(
        &self,
        end_time_s: f64,
        options: super::flow::FlowOptions,
    ) -> Result<BubbleFlow, BubbleError> {
        self.flow_for_pulses(end_time_s, None, options)
    }

    /// The incident flow over a run ending at `end_time_s`, stopped at the maximum after the
    /// `pulses`-th minimum when `pulses` is given.
    pub fn flow_for_pulses(
        &self,
        end_time_s: f64,
        pulses: Option<usize>,
        options: super::flow::FlowOptions,
    ) -> Result<BubbleFlow, BubbleError> {
        let mut stop = StopRule::until(end_time_s);
        stop.after_maxima = pulses.map(|n| n + 1);
        Ok(BubbleFlow::new(self.integrate(stop)?, options))
    }
}
