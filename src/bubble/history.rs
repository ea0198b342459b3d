//! The bubble's time history: integrated once over the run on its own adaptive grid, then
//! sampled at any time by the integrator's dense output.
//!
//! The integration stops at each bubble minimum (located to round-off by the dense output),
//! where the empirical per-pulse energy loss is applied (by default the bubble's total energy
//! T + V P_∞ + E_g is multiplied by the retention factor, or its gas energy alone with
//! [`RetentionOf::Gas`]: the pulse radiates the rest; only at collapses, see
//! [`COLLAPSE_RADIUS_RATIO`]), and restarts from there with the new gas constant. It ends at the requested end time, or when the bubble vents at the free surface,
//! touches the sea bed or collapses without gas; the flow is zero from then on.

use super::dynamics::{
    BoundaryKind, BubbleDynamics, BubbleEnergy, BubbleStateVector, CENTRE_Z, RADIUS, STATE_LEN,
};
use super::error::BubbleError;
use super::integrator::{locate_sign_change, DenseStep, DormandPrince, OdeSystem, Tolerances};
use super::similitude::RAYLEIGH_COLLAPSE_FACTOR;

/// How far past a requested end time (relative to the end time, or to the bubble's time
/// scale when that is larger) a sample still reads the end state: a structural clock
/// `t += Δt` passes `n Δt` by about n ulp (1e-10 relative after 10⁶ steps).
pub const END_TIME_SLACK: f64 = 1e-9;

/// A minimum is a collapse, and loses energy, when the preceding maximum radius is at least this
/// many times the minimum radius \[ours\]. The empirical per-pulse loss describes the pressure
/// pulse radiated by a violent collapse; a gently oscillating, spent bubble radiates next to
/// nothing, and taking the same fraction of its gas energy at every shallow dip would shrink it
/// to nothing within a few dips.
pub const COLLAPSE_RADIUS_RATIO: f64 = 2.0;

/// The bubble's state at the start of the integration (detonation).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct InitialState {
    /// Initial radius a₀, m (by default the charge radius).
    pub radius_m: f64,
    /// Initial radial velocity ȧ₀, m/s. Default 0.
    pub radius_rate_m_s: f64,
    /// Initial centre (x, y, z), m, world frame (z < 0 under water).
    pub centre_m: [f64; 3],
    /// Initial migration velocity w₀ (upward positive), m/s. Default 0.
    pub vertical_velocity_m_s: f64,
}

/// Everything needed to integrate a bubble history.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BubbleModel {
    /// The equations of motion of the first pulse (with the calibrated gas constant).
    pub dynamics: BubbleDynamics,
    /// The state at detonation.
    pub initial: InitialState,
    /// Time of detonation in the run's clock, s. Default 0.
    pub detonation_time_s: f64,
    /// Fraction of the energy named by `energy_retention_of` kept at each bubble minimum
    /// (dimensionless, in (0, 1]); 1 switches the loss off.
    pub energy_retention: f64,
    /// Which energy `energy_retention` applies to. Default [`RetentionOf::Total`].
    pub energy_retention_of: RetentionOf,
    /// Relative tolerance of the adaptive integrator (dimensionless). Default 1e-9.
    pub relative_tolerance: f64,
    /// Whether the bubble vents when its top reaches z = 0 (true for any real case; false for
    /// free-field calibration runs and unbounded test cases).
    pub vents_at_surface: bool,
}

/// Which of the bubble's energies the per-pulse retention factor η scales at a minimum. The
/// loss is taken from the gas in both cases (the radius, the centre and the momenta are
/// continuous through the minimum), only its size differs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RetentionOf {
    /// The bubble's total energy T + V P_∞ + E_g (liquid kinetic energy with the images,
    /// hydrostatic work including the gravity potential of the migration, gas internal energy)
    /// after the minimum is η times the total before: "the bubble keeps a fraction η of its
    /// energy per pulse". Default.
    #[default]
    Total,
    /// The gas internal energy E_g is multiplied by η (the convention before issue 10; a
    /// stated η then keeps a slightly smaller fraction of the total energy).
    Gas,
}

/// When to stop integrating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRule {
    /// End time in the run's clock, s.
    pub end_time_s: f64,
    /// Stop at this many minima (None: do not stop on minima).
    pub after_minima: Option<usize>,
    /// Stop at this many maxima (None: do not stop on maxima).
    pub after_maxima: Option<usize>,
}

impl StopRule {
    /// Integrate until `end_time_s`.
    pub fn until(end_time_s: f64) -> Self {
        Self {
            end_time_s,
            after_minima: None,
            after_maxima: None,
        }
    }
}

/// A maximum of the bubble radius.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Maximum {
    /// Time, s (run clock).
    pub time_s: f64,
    /// Radius, m.
    pub radius_m: f64,
    /// Centre depth below the free surface, m.
    pub depth_m: f64,
}

/// A minimum of the bubble radius (the end of a pulse).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Minimum {
    /// Time, s (run clock).
    pub time_s: f64,
    /// Radius, m.
    pub radius_m: f64,
    /// Centre depth below the free surface, m.
    pub depth_m: f64,
    /// Migration velocity at the minimum (upward positive), m/s.
    pub migration_velocity_m_s: f64,
    /// Gas internal energy just before the pulse loss, J.
    pub gas_energy_j: f64,
    /// Energy removed by the pulse loss (radiated), J; 0 at a gentle dip that is no collapse.
    pub energy_removed_j: f64,
    /// Duration of the dip of the radius below twice the minimum radius, s (twice the one side
    /// available at the end of the history; None when the radius never reaches twice the
    /// minimum, a gentle dip).
    pub pulse_width_s: Option<f64>,
}

/// Why the history ends.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "reason", rename_all = "snake_case")]
pub enum Termination {
    /// The requested end time was reached.
    EndTime {
        /// Time, s.
        time_s: f64,
    },
    /// The requested number of minima or maxima was reached.
    EventLimit {
        /// Time, s.
        time_s: f64,
    },
    /// The bubble's top reached the free surface: it vents and its loads stop.
    Vented {
        /// Time, s.
        time_s: f64,
        /// Centre depth, m.
        depth_m: f64,
        /// Radius, m.
        radius_m: f64,
    },
    /// The bubble's bottom reached the sea bed: outside the model, its loads stop.
    BedContact {
        /// Time, s.
        time_s: f64,
        /// Centre depth, m.
        depth_m: f64,
        /// Radius, m.
        radius_m: f64,
    },
    /// The radius fell below a thousandth of the bubble's energy radius (an empty or nearly
    /// empty cavity collapsing): the loads stop.
    Collapsed {
        /// Time, s.
        time_s: f64,
        /// Radius, m.
        radius_m: f64,
    },
}

impl Termination {
    /// Time at which the history ends, s.
    pub fn time_s(&self) -> f64 {
        match *self {
            Self::EndTime { time_s }
            | Self::EventLimit { time_s }
            | Self::Vented { time_s, .. }
            | Self::BedContact { time_s, .. }
            | Self::Collapsed { time_s, .. } => time_s,
        }
    }

    /// Whether the bubble stopped for physical reasons before the requested end.
    pub fn stops_loads_early(&self) -> bool {
        matches!(
            self,
            Self::Vented { .. } | Self::BedContact { .. } | Self::Collapsed { .. }
        )
    }

    /// A sentence for the user.
    pub fn message(&self) -> String {
        match *self {
            Self::EndTime { time_s } => format!("bubble integrated to the end time {time_s:.4} s"),
            Self::EventLimit { time_s } => {
                format!("bubble integrated to the requested pulse at {time_s:.4} s")
            }
            Self::Vented {
                time_s,
                depth_m,
                radius_m,
            } => format!(
                "the bubble reaches the free surface and vents at t = {time_s:.4} s (centre \
                 depth {depth_m:.3} m, radius {radius_m:.3} m): its loads stop there"
            ),
            Self::BedContact {
                time_s,
                depth_m,
                radius_m,
            } => format!(
                "the bubble touches the sea bed at t = {time_s:.4} s (centre depth {depth_m:.3} \
                 m, radius {radius_m:.3} m): a bubble on the bed is outside this model, its \
                 loads stop there"
            ),
            Self::Collapsed { time_s, radius_m } => format!(
                "the bubble collapses without gas cushion at t = {time_s:.4} s (radius \
                 {radius_m:.3e} m): its loads stop there"
            ),
        }
    }
}

/// The bubble's kinematic state at one time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BubbleState {
    /// Time, s (run clock).
    pub time_s: f64,
    /// Radius a, m.
    pub radius_m: f64,
    /// Radial velocity ȧ, m/s.
    pub radius_rate_m_s: f64,
    /// Radial acceleration ä, m/s².
    pub radius_acceleration_m_s2: f64,
    /// Centre (x, y, z), m.
    pub centre_m: [f64; 3],
    /// Migration velocity w = ż (upward positive), m/s.
    pub migration_velocity_m_s: f64,
    /// Migration acceleration ẇ, m/s².
    pub migration_acceleration_m_s2: f64,
    /// Gas pressure, Pa.
    pub gas_pressure_pa: f64,
    /// Energy split, J.
    pub energy: BubbleEnergy,
    /// Number of minima passed (0 during the first pulse).
    pub pulse: usize,
}

#[derive(Debug, Clone, PartialEq)]
struct Segment {
    first_step: usize,
    dynamics: BubbleDynamics,
}

/// The integrated bubble history.
#[derive(Debug, Clone, PartialEq)]
pub struct BubbleHistory {
    steps: Vec<DenseStep<STATE_LEN>>,
    segments: Vec<Segment>,
    centre_xy: [f64; 2],
    start_time_s: f64,
    maxima: Vec<Maximum>,
    minima: Vec<Minimum>,
    termination: Termination,
    length_scale_m: f64,
    time_scale_s: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    Maximum,
    Minimum,
    Vent,
    Bed,
    Collapse,
}

impl BubbleHistory {
    /// Integrates `model` from detonation until `stop`.
    pub fn integrate(model: &BubbleModel, stop: StopRule) -> Result<Self, BubbleError> {
        let dynamics = model.dynamics.clone();
        let init = model.initial;
        let y0 = dynamics.state_from_velocities(
            init.radius_m,
            init.centre_m[2],
            init.radius_rate_m_s,
            init.vertical_velocity_m_s,
            0.0,
        );
        // Scales from the initial energy: the radius of a cavity with that energy against the
        // initial hydrostatic pressure, and its Rayleigh–Willis period.
        let water = dynamics.water;
        let p0 = water.hydrostatic_pressure_pa(init.centre_m[2]);
        let energy = dynamics.energy(&y0).mechanical_j();
        let length = (3.0 * energy / (4.0 * std::f64::consts::PI * p0))
            .cbrt()
            .max(init.radius_m);
        let time = 2.0 * RAYLEIGH_COLLAPSE_FACTOR * length * (water.density_kg_m3 / p0).sqrt();
        let rho = water.density_kg_m3;
        let rtol = model.relative_tolerance;
        let radial_momentum = 4.0 * std::f64::consts::PI * rho * length.powi(4) / time;
        let tolerances = Tolerances {
            relative: rtol,
            absolute: [
                rtol * length,
                rtol * length,
                rtol * radial_momentum,
                rtol * radial_momentum / 6.0,
                rtol * energy,
            ],
            max_step: time / 50.0,
            max_steps: 2_000_000,
        };
        let collapse_radius = 1e-3 * length;
        let bed = dynamics
            .boundaries
            .iter()
            .filter(|b| b.kind == BoundaryKind::RigidBed)
            .map(|b| b.z_m)
            .fold(f64::NEG_INFINITY, f64::max);

        let mut history = Self {
            steps: Vec::new(),
            segments: vec![Segment {
                first_step: 0,
                dynamics: dynamics.clone(),
            }],
            centre_xy: [init.centre_m[0], init.centre_m[1]],
            start_time_s: model.detonation_time_s,
            maxima: Vec::new(),
            minima: Vec::new(),
            termination: Termination::EndTime {
                time_s: stop.end_time_s,
            },
            length_scale_m: length,
            time_scale_s: time,
        };
        if stop.end_time_s <= model.detonation_time_s {
            history.termination = Termination::EndTime {
                time_s: model.detonation_time_s,
            };
            return Ok(history);
        }

        let mut current = dynamics;
        let mut solver = DormandPrince::new(&current, model.detonation_time_s, y0, tolerances)?;
        let events = |d: &BubbleDynamics, y: &BubbleStateVector| -> [f64; 4] {
            let (a_dot, _) = d.velocities(y);
            [
                a_dot,
                if model.vents_at_surface {
                    y[CENTRE_Z] + y[RADIUS]
                } else {
                    f64::NEG_INFINITY
                },
                y[CENTRE_Z] - y[RADIUS] - bed,
                y[RADIUS] - collapse_radius,
            ]
        };
        loop {
            if solver.time() >= stop.end_time_s {
                history.termination = Termination::EndTime {
                    time_s: stop.end_time_s,
                };
                break;
            }
            let step = solver.step(&current, stop.end_time_s)?;
            history.steps.push(step);
            let g0 = events(&current, &step.start());
            let g1 = events(&current, &solver.state());
            let tol = 1e-14 * (step.t1().abs() + step.h);
            let find = |k: usize| {
                locate_sign_change(
                    |t| events(&current, &step.eval(t))[k],
                    step.t0,
                    step.t1(),
                    tol,
                )
            };
            let mut found: Vec<(f64, Event)> = Vec::new();
            if g0[0] > 0.0 && g1[0] <= 0.0 {
                found.push((find(0), Event::Maximum));
            }
            if g0[0] < 0.0 && g1[0] >= 0.0 {
                found.push((find(0), Event::Minimum));
            }
            if g1[1] >= 0.0 {
                found.push((find(1), Event::Vent));
            }
            if g1[2] <= 0.0 {
                found.push((find(2), Event::Bed));
            }
            if g1[3] <= 0.0 {
                found.push((find(3), Event::Collapse));
            }
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut restart = None;
            let mut finished = false;
            for (t, event) in found {
                let y = step.eval(t);
                let (a, depth) = (y[RADIUS], -y[CENTRE_Z]);
                match event {
                    Event::Maximum => {
                        history.maxima.push(Maximum {
                            time_s: t,
                            radius_m: a,
                            depth_m: depth,
                        });
                        if stop.after_maxima == Some(history.maxima.len()) {
                            history.termination = Termination::EventLimit { time_s: t };
                            finished = true;
                            break;
                        }
                    }
                    Event::Minimum => {
                        let (_, w) = current.velocities(&y);
                        let gas = current.gas_energy_j(a);
                        let previous_max = history.maxima.last().map_or(0.0, |m| m.radius_m);
                        let eta = model.energy_retention;
                        let removed = if previous_max < COLLAPSE_RADIUS_RATIO * a {
                            0.0
                        } else {
                            match model.energy_retention_of {
                                RetentionOf::Gas => (1.0 - eta) * gas,
                                RetentionOf::Total => {
                                    (1.0 - eta) * current.energy(&y).mechanical_j()
                                }
                            }
                        };
                        if removed >= gas {
                            return Err(BubbleError::RetentionExceedsGas {
                                time_s: t,
                                retention: eta,
                                removed_j: removed,
                                gas_j: gas,
                            });
                        }
                        // the gas energy is linear in the gas constant at a fixed radius
                        let retention = if gas > 0.0 { 1.0 - removed / gas } else { 1.0 };
                        history.minima.push(Minimum {
                            time_s: t,
                            radius_m: a,
                            depth_m: depth,
                            migration_velocity_m_s: w,
                            gas_energy_j: gas,
                            energy_removed_j: removed,
                            pulse_width_s: None,
                        });
                        if stop.after_minima == Some(history.minima.len()) {
                            history.termination = Termination::EventLimit { time_s: t };
                            finished = true;
                        } else {
                            restart = Some((t, y, retention));
                        }
                        break;
                    }
                    Event::Vent => {
                        history.termination = Termination::Vented {
                            time_s: t,
                            depth_m: depth,
                            radius_m: a,
                        };
                        finished = true;
                        break;
                    }
                    Event::Bed => {
                        history.termination = Termination::BedContact {
                            time_s: t,
                            depth_m: depth,
                            radius_m: a,
                        };
                        finished = true;
                        break;
                    }
                    Event::Collapse => {
                        history.termination = Termination::Collapsed {
                            time_s: t,
                            radius_m: a,
                        };
                        finished = true;
                        break;
                    }
                }
            }
            if finished {
                break;
            }
            if let Some((t, y, retention)) = restart {
                current = BubbleDynamics {
                    gas_constant: current.gas_constant * retention,
                    ..current
                };
                solver.restart(&current, t, y)?;
                history.segments.push(Segment {
                    first_step: history.steps.len(),
                    dynamics: current.clone(),
                });
            }
        }
        history.measure_pulse_widths();
        Ok(history)
    }

    fn measure_pulse_widths(&mut self) {
        let end = self.end_time_s();
        for i in 0..self.minima.len() {
            let m = self.minima[i];
            let before = self
                .maxima
                .iter()
                .rev()
                .find(|x| x.time_s < m.time_s)
                .map_or(self.start_time_s, |x| x.time_s);
            let after = self
                .maxima
                .iter()
                .find(|x| x.time_s > m.time_s)
                .map_or(end, |x| x.time_s);
            let level = 2.0 * m.radius_m;
            let lo = self.radius_crossing(before, m.time_s, level);
            let hi = self.radius_crossing(m.time_s, after, level);
            // A minimum at the end of the history has only its falling side: the dip is nearly
            // symmetric about the minimum, so twice that side stands for the width.
            self.minima[i].pulse_width_s = match (lo, hi) {
                (Some(l), Some(h)) => Some(h - l),
                (Some(l), None) => Some(2.0 * (m.time_s - l)),
                (None, Some(h)) => Some(2.0 * (h - m.time_s)),
                (None, None) => None,
            };
        }
    }

    /// Where the radius crosses `level` between `from` and `to` (monotonic radius assumed).
    fn radius_crossing(&self, from: f64, to: f64, level: f64) -> Option<f64> {
        let radius = |t: f64| self.raw(t).map(|(_, y)| y[RADIUS] - level);
        let (ga, gb) = (radius(from)?, radius(to)?);
        if ga == 0.0 {
            return Some(from);
        }
        if ga.signum() == gb.signum() {
            return None;
        }
        // The bracket spans many steps: bisect on step boundaries first, then inside one.
        let mut knots: Vec<f64> = self
            .steps
            .iter()
            .map(|s| s.t0)
            .filter(|&t| t > from && t < to)
            .collect();
        knots.insert(0, from);
        knots.push(to);
        let (mut i, mut j) = (0, knots.len() - 1);
        while j - i > 1 {
            let k = (i + j) / 2;
            if radius(knots[k])?.signum() == ga.signum() {
                i = k;
            } else {
                j = k;
            }
        }
        let tol = 1e-13 * (knots[j].abs() + self.time_scale_s);
        Some(locate_sign_change(
            |t| radius(t).unwrap_or(0.0),
            knots[i],
            knots[j],
            tol,
        ))
    }

    /// `t` on the history's clock: a time past the requested end time by no more than the
    /// round-off of a structural clock that adds its step to itself ([`END_TIME_SLACK`] of the
    /// end time) is the end time; None outside the history.
    fn clock(&self, t: f64) -> Option<f64> {
        let end = self.end_time_s();
        if self.steps.is_empty() || t < self.start_time_s {
            return None;
        }
        if t <= end {
            return Some(t);
        }
        let slack = END_TIME_SLACK * end.abs().max(self.time_scale_s);
        (matches!(self.termination, Termination::EndTime { .. }) && t - end <= slack).then_some(end)
    }

    fn raw(&self, t: f64) -> Option<(usize, BubbleStateVector)> {
        let t = self.clock(t)?;
        let idx = self.steps.partition_point(|s| s.t0 <= t).saturating_sub(1);
        Some((idx, self.steps[idx].eval(t)))
    }

    fn segment_of(&self, step: usize) -> &Segment {
        let k = self
            .segments
            .partition_point(|s| s.first_step <= step)
            .saturating_sub(1);
        &self.segments[k]
    }

    /// The bubble's state at time `t` (s, run clock); None before detonation and after the
    /// history's end (vented, bed contact, collapse, or end time).
    pub fn state(&self, t: f64) -> Option<BubbleState> {
        let (idx, y) = self.raw(t)?;
        let segment = self.segment_of(idx);
        let d = &segment.dynamics;
        let (a_dot, w) = d.velocities(&y);
        let (a_ddot, w_dot) = d.accelerations(&y);
        let pulse = self.minima.iter().filter(|m| m.time_s <= t).count();
        Some(BubbleState {
            time_s: t,
            radius_m: y[RADIUS],
            radius_rate_m_s: a_dot,
            radius_acceleration_m_s2: a_ddot,
            centre_m: [self.centre_xy[0], self.centre_xy[1], y[CENTRE_Z]],
            migration_velocity_m_s: w,
            migration_acceleration_m_s2: w_dot,
            gas_pressure_pa: d.gas_pressure_pa(y[RADIUS]),
            energy: d.energy(&y),
            pulse,
        })
    }

    /// The raw state vector `[a, z, p_a, p_z, W_drag]` at `t` (see
    /// [`super::dynamics`]), or None outside the history.
    pub fn state_vector(&self, t: f64) -> Option<BubbleStateVector> {
        self.raw(t).map(|(_, y)| y)
    }

    /// Whether the bubble acts at `t`: after detonation and before the history's end.
    pub fn is_active(&self, t: f64) -> bool {
        self.clock(t).is_some()
    }

    /// Time of detonation, s.
    pub fn start_time_s(&self) -> f64 {
        self.start_time_s
    }

    /// Time the history ends, s.
    pub fn end_time_s(&self) -> f64 {
        self.termination.time_s()
    }

    /// Radius maxima in time order.
    pub fn maxima(&self) -> &[Maximum] {
        &self.maxima
    }

    /// Radius minima in time order.
    pub fn minima(&self) -> &[Minimum] {
        &self.minima
    }

    /// Why the history ends.
    pub fn termination(&self) -> Termination {
        self.termination
    }

    /// The bubble equations of the first pulse (its gas constant is the calibrated one).
    pub fn dynamics(&self) -> &BubbleDynamics {
        &self.segments[0].dynamics
    }

    /// Number of accepted integration steps.
    pub fn step_count(&self) -> usize {
        self.steps.len()
    }

    /// The energy radius used for tolerances (radius of a cavity holding the initial energy
    /// against the initial hydrostatic pressure), m.
    pub fn length_scale_m(&self) -> f64 {
        self.length_scale_m
    }

    /// Rayleigh–Willis period of that cavity, s.
    pub fn time_scale_s(&self) -> f64 {
        self.time_scale_s
    }

    /// The state derivative `ẏ` at `t` (for tests of the interpolation), or None outside.
    pub fn state_derivative(&self, t: f64) -> Option<BubbleStateVector> {
        let (idx, y) = self.raw(t)?;
        Some(self.segment_of(idx).dynamics.rhs(t, &y))
    }

    /// Total of the energy removed at the minima so far, J.
    pub fn radiated_energy_j(&self, t: f64) -> f64 {
        self.minima
            .iter()
            .filter(|m| m.time_s <= t)
            .map(|m| m.energy_removed_j)
            .sum()
    }
}
