//! The Geers–Hunter integrated wave-effects bubble (Geers & Hunter, JASA 111(4), 2002; Geers &
//! Park 2005), the second bubble model (`[bubble] model = "geers_hunter"`).
//!
//! Two phases, both with an acoustic (compressible) liquid of sound speed c and the adiabatic
//! gas `P_g = K_c (V_c/V)^γ = K_c (R_c/a)^(3γ)` of the charge constants (no calibration, no
//! retention factor: the energy the bubble loses is what its waves radiate).
//!
//! **Shock phase**, `0 ≤ t ≤ 7 t_c`. The charge radius `R_c = (3m/(4πρ_c))^(1/3)` and the shock
//! decay constant at the charge surface `t_c = k m^(1/3) (m^(1/3)/R_c)^(−B)` (Cole's θ with the
//! charge constants k, B). The liquid is linear acoustic and the interface moves little
//! compared with its radius, so the interface obeys the exact relation between the pressure
//! and the velocity of an outgoing spherical wave on a sphere of radius a (the first-order
//! doubly asymptotic approximation DAA₁ of a sphere, which Geers & Hunter use for this phase):
//!
//! ```text
//! ȧ = (P_g − P_∞)/(ρc) + (1/(ρa)) ∫₀ᵗ (P_g − P_∞) dt       (outgoing wave φ = f(t − r/c)/r)
//! ```
//!
//! At `7 t_c` the radius and its rate hand over to the oscillation phase. The energy the shock
//! wave carries away is the acoustic flux `∫ 4πa² (P_g − P_∞)²/(ρc) dt`.
//!
//! Caveat (stated, measured): Geers & Hunter close this phase differently, with a
//! "hyperacoustic" relation between the bubble's volume acceleration and the far-field
//! pressure profile (their abstract; the closed form `p_c (R_c/L)^(1+A) [0.8251 e^(−1.338τ) +
//! 0.1749 e^(−0.1805τ)]`). That relation was not available here in full, so this phase uses
//! the DAA₁ interface relation above; it hands over a ≈ 2.97 R_c and ȧ ≈ 246 m/s for every
//! charge mass (similitude-consistent), and the resulting first period and maximum radius meet
//! TNT similitude within 2.4 % (tests/bubble_geers_hunter.rs). The gas pressure at 7 t_c is
//! 0.014 K_c against 0.0495 of the closed-form profile at the charge surface, and the energy
//! handed over is not the gas energy less the radiated flux (see [`ShockPhase::end_energy_j`]):
//! the shock phase is the least certain part of this model.
//!
//! **Oscillation phase**, `t > 7 t_c`. The radial equation with the wave effects (the
//! Keller–Herring form to which the Geers–Hunter DAA radial equation of the oscillation phase
//! reduces for a spherical bubble; Geers & Hunter 2002 §III, Geers & Park 2005 eq. for the
//! "wave-effects" model; Riley, DRDC Atlantic TM 2010-237, model of Geers–Hunter):
//!
//! ```text
//! (1 − ζ) a ä + (3/2)(1 − ζ/3) ȧ² = (1 + ζ)(P_g − P_∞ + ρw²/4)/ρ + a Ṗ_g/(ρc),   ζ = ȧ/c
//! ```
//!
//! With `c → ∞` it is the incompressible Rayleigh–Plesset/Hicks equation of
//! [`super::dynamics`]. The migration, buoyancy, drag and the images of the free surface and
//! the sea bed are the Hicks model's ([`BubbleDynamics`] with `sound_speed_m_s = Some(c)`: the
//! wave terms enter as [`BubbleDynamics::radiation_force`]), so the history, the events and
//! the incident flow are the same code for both models.
//!
//! Charge constants (TNT; Geers & Hunter 2002 Table I as quoted in physics reference §7a, and
//! Cole 1948): K = 52.4 MPa, A = 0.13, k = 0.084 ms, B = 0.23, ρ_c = 1600 kg/m³,
//! K_c = 1045 MPa, γ = 1.30. Only TNT is built in; the other charges are refused by name.

use std::f64::consts::PI;

use super::charge::Charge;
use super::config::BubbleConfig;
use super::dynamics::{volume, Boundary, BubbleDynamics, Water};
use super::error::BubbleError;
use super::history::{BubbleHistory, BubbleModel, InitialState, RetentionOf};
use super::integrator::{DormandPrince, OdeSystem, Tolerances};
use crate::error::InvalidField;

/// The shock phase lasts this many shock decay constants t_c (Geers & Hunter 2002).
pub const SHOCK_PHASE_DECAY_CONSTANTS: f64 = 7.0;

/// Default sound speed of sea water, m/s.
pub const DEFAULT_SOUND_SPEED_M_S: f64 = 1500.0;

/// The charge constants of the Geers–Hunter model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GeersHunterConstants {
    /// Charge density ρ_c, kg/m³.
    pub charge_density_kg_m3: f64,
    /// Shock peak-pressure constant K, Pa (P_max = K (m^(1/3)/R)^(1+A)).
    pub peak_pressure_constant_pa: f64,
    /// Peak-pressure exponent A (dimensionless).
    pub peak_pressure_exponent: f64,
    /// Shock decay-constant factor k, s/kg^(1/3) (θ = k m^(1/3) (m^(1/3)/R)^(−B)).
    pub decay_constant_s: f64,
    /// Decay-constant exponent B (dimensionless).
    pub decay_exponent: f64,
    /// Gas pressure constant K_c, Pa (P_g = K_c (V_c/V)^γ).
    pub gas_pressure_constant_pa: f64,
    /// Ratio of specific heats γ of the detonation products (dimensionless).
    pub gas_gamma: f64,
}

impl GeersHunterConstants {
    /// TNT (Geers & Hunter 2002 Table I; physics reference §7a).
    pub fn tnt() -> Self {
        Self {
            charge_density_kg_m3: 1600.0,
            peak_pressure_constant_pa: 52.4e6,
            peak_pressure_exponent: 0.13,
            decay_constant_s: 0.084e-3,
            decay_exponent: 0.23,
            gas_pressure_constant_pa: 1045e6,
            gas_gamma: 1.30,
        }
    }

    /// The constants of a library charge, None when not built in (only TNT is).
    pub fn for_charge(charge: &Charge) -> Option<Self> {
        charge.name.eq_ignore_ascii_case("tnt").then(Self::tnt)
    }

    /// Charge radius R_c = (3m/(4πρ_c))^(1/3), m, of `mass_kg` (kg).
    pub fn charge_radius_m(&self, mass_kg: f64) -> f64 {
        (3.0 * mass_kg / (4.0 * PI * self.charge_density_kg_m3)).cbrt()
    }

    /// Shock decay constant at the charge surface t_c = k m^(1/3) (m^(1/3)/R_c)^(−B), s.
    pub fn decay_time_s(&self, mass_kg: f64) -> f64 {
        let w = mass_kg.cbrt();
        self.decay_constant_s * w * (w / self.charge_radius_m(mass_kg)).powf(-self.decay_exponent)
    }

    /// The published closed form of the shock-phase pressure at the charge surface relative to
    /// its peak, `0.8251 e^(−1.338 t/t_c) + 0.1749 e^(−0.1805 t/t_c)` (Geers & Hunter 2002,
    /// as in physics reference §7a at L = R_c), dimensionless.
    pub fn closed_form_pressure_ratio(t_over_tc: f64) -> f64 {
        0.8251 * (-1.338 * t_over_tc).exp() + 0.1749 * (-0.1805 * t_over_tc).exp()
    }
}

/// The result of the shock phase.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ShockPhase {
    /// Charge radius R_c, m.
    pub charge_radius_m: f64,
    /// Shock decay constant t_c, s.
    pub decay_time_s: f64,
    /// Duration 7 t_c, s.
    pub duration_s: f64,
    /// Radius at the end of the phase, m.
    pub end_radius_m: f64,
    /// Radius rate at the end of the phase, m/s.
    pub end_radius_rate_m_s: f64,
    /// Gas pressure at the end relative to K_c (dimensionless).
    pub end_gas_pressure_ratio: f64,
    /// Gas internal energy of the charge K_c V_c/(γ−1), J.
    pub initial_gas_energy_j: f64,
    /// Energy `E_g + T + V P_∞` at the end of the phase with the incompressible measure
    /// T = 2πρa³ȧ² that the oscillation phase starts from, J. It exceeds `E_g(R_c) + V_c P_∞ −
    /// radiated_j` by about 40 % (TNT, measured: 2.35 against 1.65 MJ/kg): the interface
    /// relation is that of a sphere of fixed radius, while the radius triples over the phase
    /// (see the module docs).
    pub end_energy_j: f64,
    /// Acoustic energy radiated by the shock wave, `∫ 4πa² (P_g − P_∞)²/(ρc) dt`, J.
    pub radiated_j: f64,
}

struct ShockSystem {
    rho: f64,
    c: f64,
    p_inf: f64,
    gas_constant: f64,
    three_gamma: f64,
}

impl ShockSystem {
    fn excess(&self, a: f64) -> f64 {
        self.gas_constant * a.powf(-self.three_gamma) - self.p_inf
    }
}

impl OdeSystem<3> for ShockSystem {
    // y = [a, ∫(P_g − P_∞) dt, radiated energy]; the radiated power is the resistive part of
    // the interface relation, 4πa² (P_g − P_∞)²/(ρc) (the acoustic energy flux of the wave).
    fn rhs(&self, _t: f64, y: &[f64; 3]) -> [f64; 3] {
        let p = self.excess(y[0]);
        [
            p / (self.rho * self.c) + y[1] / (self.rho * y[0]),
            p,
            4.0 * PI * y[0] * y[0] * p * p / (self.rho * self.c),
        ]
    }
}

/// Integrates the shock phase of `mass_kg` (kg) of a charge with `constants` at hydrostatic
/// pressure `p_inf_pa` (Pa) in water of density `rho` (kg/m³) and sound speed `c` (m/s).
pub fn shock_phase(
    constants: &GeersHunterConstants,
    mass_kg: f64,
    rho: f64,
    c: f64,
    p_inf_pa: f64,
) -> Result<ShockPhase, BubbleError> {
    let r_c = constants.charge_radius_m(mass_kg);
    let t_c = constants.decay_time_s(mass_kg);
    let gamma = constants.gas_gamma;
    let system = ShockSystem {
        rho,
        c,
        p_inf: p_inf_pa,
        gas_constant: constants.gas_pressure_constant_pa * r_c.powf(3.0 * gamma),
        three_gamma: 3.0 * gamma,
    };
    let duration = SHOCK_PHASE_DECAY_CONSTANTS * t_c;
    let impulse_scale = constants.gas_pressure_constant_pa * t_c;
    let tolerances = Tolerances {
        relative: 1e-11,
        absolute: [
            1e-11 * r_c,
            1e-11 * impulse_scale,
            1e-11 * constants.gas_pressure_constant_pa * volume(r_c),
        ],
        max_step: t_c / 20.0,
        max_steps: 1_000_000,
    };
    let mut solver = DormandPrince::new(&system, 0.0, [r_c, 0.0, 0.0], tolerances)?;
    while solver.time() < duration {
        solver.step(&system, duration)?;
    }
    let [a, impulse, radiated] = solver.state();
    let a_dot = system.rhs(duration, &[a, impulse, radiated])[0];
    let gas_energy =
        |radius: f64| (system.excess(radius) + p_inf_pa) * volume(radius) / (gamma - 1.0);
    let end = gas_energy(a) + volume(a) * p_inf_pa + 2.0 * PI * rho * a.powi(3) * a_dot * a_dot;
    Ok(ShockPhase {
        charge_radius_m: r_c,
        decay_time_s: t_c,
        duration_s: duration,
        end_radius_m: a,
        end_radius_rate_m_s: a_dot,
        end_gas_pressure_ratio: (r_c / a).powf(3.0 * gamma),
        initial_gas_energy_j: gas_energy(r_c),
        end_energy_j: end,
        radiated_j: radiated,
    })
}

/// The Geers–Hunter model of `config` for `charge`: the shock phase, then the oscillation
/// phase as a [`BubbleModel`] starting at detonation + 7 t_c with the shock phase's radius and
/// rate, the charge's K_c and γ, the sound speed `config.sound_speed_m_s`, no retention loss.
/// `config.gas_gamma`, `energy_retention` and `calibrate` do not apply (the charge constants
/// fix the gas, the radiation the loss).
pub fn geers_hunter_model(
    config: &BubbleConfig,
    charge: &Charge,
    boundaries: Vec<Boundary>,
) -> Result<(BubbleModel, ShockPhase), BubbleError> {
    let constants = GeersHunterConstants::for_charge(charge).ok_or_else(|| {
        InvalidField::new(
            "charge",
            &charge.name,
            "the geers_hunter bubble model has charge constants (K_c, γ, k, B) for TNT only; \
             use model = \"hicks\" for this charge",
        )
    })?;
    let water: Water = config.water;
    let c = config.sound_speed_m_s;
    let centre = config.charge_position_m();
    let p_inf = water.hydrostatic_pressure_pa(centre[2]);
    let shock = shock_phase(&constants, config.mass_kg, water.density_kg_m3, c, p_inf)?;
    let r_c = shock.charge_radius_m;
    let dynamics = BubbleDynamics {
        water,
        gas_gamma: constants.gas_gamma,
        gas_constant: constants.gas_pressure_constant_pa * r_c.powf(3.0 * constants.gas_gamma),
        drag_coefficient: config.drag_coefficient,
        boundaries,
        sound_speed_m_s: Some(c),
    };
    let model = BubbleModel {
        dynamics,
        initial: InitialState {
            radius_m: shock.end_radius_m,
            radius_rate_m_s: shock.end_radius_rate_m_s,
            centre_m: centre,
            vertical_velocity_m_s: 0.0,
        },
        detonation_time_s: config.detonation_time_s + shock.duration_s,
        energy_retention: 1.0,
        energy_retention_of: RetentionOf::Total,
        relative_tolerance: config.relative_tolerance,
        vents_at_surface: true,
    };
    Ok((model, shock))
}

/// The energy each pulse radiates, J: for the k-th minimum, the drop of `T + V P_∞ + E_g`
/// from the maximum before it to the maximum after it, less the drag work done meanwhile
/// (the loss that emerges from the wave terms; all zero for the Hicks model without
/// retention loss). Pulses without a following maximum in the history are left out.
pub fn radiated_per_pulse_j(history: &BubbleHistory) -> Vec<f64> {
    let maxima = history.maxima();
    let energy = |t: f64| {
        history
            .state(t)
            .map(|s| (s.energy.mechanical_j(), s.energy.drag_work_j))
    };
    maxima
        .windows(2)
        .filter_map(|w| {
            let (e0, d0) = energy(w[0].time_s)?;
            let (e1, d1) = energy(w[1].time_s)?;
            Some(e0 - e1 - (d1 - d0))
        })
        .collect()
}

/// The energy radiated from the start of the oscillation phase to the first maximum, J.
pub fn radiated_first_expansion_j(history: &BubbleHistory) -> Option<f64> {
    let first = history.maxima().first()?;
    let s0 = history.state(history.start_time_s())?;
    let s1 = history.state(first.time_s)?;
    Some(
        s0.energy.mechanical_j()
            - s1.energy.mechanical_j()
            - (s1.energy.drag_work_j - s0.energy.drag_work_j),
    )
}
