//! The Geers–Hunter bubble (src/bubble/geers_hunter.rs) against published numbers and limits:
//! TNT similitude (physics reference §7, Swisdak's constants) for the first period and radius,
//! the incompressible limit c → ∞ (the Hicks/Rayleigh–Plesset equations, energy conserved),
//! radiation losses, and finite differences of the kinematics the Morison strips consume.

use whipsim::bubble::geers_hunter::{radiated_per_pulse_j, GeersHunterConstants};
use whipsim::bubble::{
    BubbleConfig, BubbleHistory, BubbleModel, BubbleModelKind, PreparedBubble, StopRule,
};
use whipsim::flow::IncidentFlow;

fn gh(mass: f64, depth: f64) -> BubbleConfig {
    let mut c = BubbleConfig::new("TNT", mass, depth);
    c.model = BubbleModelKind::GeersHunter;
    c
}

fn minima(model: &BubbleModel, n: usize) -> BubbleHistory {
    let stop = StopRule {
        end_time_s: model.detonation_time_s + 20.0,
        after_minima: Some(n),
        after_maxima: None,
    };
    BubbleHistory::integrate(model, stop).unwrap()
}

#[test]
fn charge_radius_and_decay_constant_are_coles() {
    // physics reference §7a check values (derived from Cole's θ at the charge surface).
    let k = GeersHunterConstants::tnt();
    assert!((k.charge_radius_m(1.0) / 0.05304 - 1.0).abs() < 2e-4);
    assert!((k.decay_time_s(1.0) / 42.8e-6 - 1.0).abs() < 2e-3);
}

#[test]
fn first_period_and_radius_meet_tnt_similitude_within_a_few_percent() {
    // Geers & Hunter (2002) report agreement with measured first periods and radii within a
    // few per cent; the model here is not calibrated, the charge constants fix the gas.
    for (m, d) in [(1.0, 10.0), (100.0, 50.0), (490.0, 75.0), (50.0, 100.0)] {
        let p = PreparedBubble::new(&gh(m, d), None).unwrap();
        let h = minima(&p.model, 1);
        let period = h.minima()[0].time_s;
        let radius = h.maxima()[0].radius_m;
        let e_t = period / p.similitude.period_s - 1.0;
        let e_a = radius / p.similitude.max_radius_m - 1.0;
        assert!(
            e_t.abs() < 0.03 && e_a.abs() < 0.03,
            "{m} kg {d} m: {e_t} {e_a}"
        );
    }
}

#[test]
fn incompressible_limit_is_the_hicks_model_and_conserves_energy() {
    let mut config = gh(100.0, 50.0);
    config.drag_coefficient = 0.0;
    config.sound_speed_m_s = 1e12;
    let p = PreparedBubble::new(&config, None).unwrap();
    let mut hicks = p.model.clone();
    hicks.dynamics.sound_speed_m_s = None;
    let (a, b) = (minima(&p.model, 3), minima(&hicks, 3));
    for (x, y) in a.minima().iter().zip(b.minima()) {
        assert!((x.time_s - y.time_s).abs() < 1e-9 * y.time_s, "{x:?} {y:?}");
    }
    let e0 = a.state(a.start_time_s()).unwrap().energy.mechanical_j();
    for t in [0.1, 0.3, 0.5, a.end_time_s()] {
        let e = a.state(t).unwrap().energy.mechanical_j();
        assert!((e / e0 - 1.0).abs() < 1e-7, "t {t}: {e} vs {e0}");
    }
}

#[test]
fn radiation_takes_energy_at_every_collapse_and_sets_the_second_period() {
    for (m, d) in [(1.0, 10.0), (100.0, 50.0), (490.0, 75.0)] {
        let config = gh(m, d);
        let p = PreparedBubble::new(&config, None).unwrap();
        let h = minima(&p.model, 3);
        let losses = radiated_per_pulse_j(&h);
        assert_eq!(losses.len(), 2);
        let e0 = h.state(h.maxima()[0].time_s).unwrap().energy.mechanical_j();
        // Measured: the first collapse radiates about 24 % of the energy at the first maximum,
        // the second less: no retention factor imposes it.
        println!("{m} kg: radiated {losses:?} J of {e0} J at the first maximum");
        assert!(
            losses[0] > 0.15 * e0 && losses[0] < 0.4 * e0,
            "{losses:?} {e0}"
        );
        assert!(losses[1] > 0.0 && losses[1] < losses[0]);
        let t: Vec<f64> = h.minima().iter().map(|x| x.time_s).collect();
        let ratio = (t[1] - t[0]) / t[0];
        // Measured 0.84-0.86 (see /work/notes/issue-10-geers.md for the comparison).
        assert!(ratio > 0.78 && ratio < 0.92, "{m} kg: T2/T1 {ratio}");
    }
}

#[test]
fn kinematics_and_flow_match_finite_differences() {
    let config = gh(100.0, 50.0);
    let p = PreparedBubble::new(&config, None).unwrap();
    let flow = p.flow(1.0, config.flow).unwrap();
    let h = flow.history();
    let t_min = h.minima()[0].time_s;
    for t in [0.05, 0.2, t_min - 2e-3, t_min + 3e-3, 0.45] {
        let dt = 1e-6 * h.time_scale_s();
        let (s0, s1, s) = (
            h.state(t - dt).unwrap(),
            h.state(t + dt).unwrap(),
            h.state(t).unwrap(),
        );
        let fd_a = (s1.radius_rate_m_s - s0.radius_rate_m_s) / (2.0 * dt);
        let fd_w = (s1.migration_velocity_m_s - s0.migration_velocity_m_s) / (2.0 * dt);
        let scale = s.radius_acceleration_m_s2.abs().max(1.0);
        assert!(
            (fd_a - s.radius_acceleration_m_s2).abs() < 1e-5 * scale,
            "t {t}: {fd_a} {s:?}"
        );
        let scale = s.migration_acceleration_m_s2.abs().max(1.0);
        assert!(
            (fd_w - s.migration_acceleration_m_s2).abs() < 1e-5 * scale,
            "t {t}"
        );
        // The flow at a hull point: ∂u/∂t at the fixed point and ∇u by finite differences.
        let x = [3.0, 20.0, -45.0];
        let f = flow.sample(x, t);
        let (f0, f1) = (flow.sample(x, t - dt), flow.sample(x, t + dt));
        for i in 0..3 {
            let fd = (f1.velocity[i] - f0.velocity[i]) / (2.0 * dt);
            let sc = f.local_acceleration[i].abs().max(1e-3);
            assert!(
                (fd - f.local_acceleration[i]).abs() < 1e-4 * sc,
                "t {t} du/dt {i}"
            );
            for j in 0..3 {
                let hx = 1e-5;
                let mut xp = x;
                let mut xm = x;
                xp[j] += hx;
                xm[j] -= hx;
                let fd =
                    (flow.sample(xp, t).velocity[i] - flow.sample(xm, t).velocity[i]) / (2.0 * hx);
                let sc = f.velocity_gradient[i][j].abs().max(1e-4);
                assert!(
                    (fd - f.velocity_gradient[i][j]).abs() < 1e-5 * sc,
                    "grad {i}{j}"
                );
            }
        }
    }
    // Before the oscillation phase (shock phase, first 7 t_c) the flow is zero.
    assert!(!flow.is_active(0.5 * p.shock.unwrap().duration_s));
}

#[test]
fn other_charges_are_refused_by_name() {
    let mut config = BubbleConfig::new("HBX-1", 100.0, 50.0);
    config.model = BubbleModelKind::GeersHunter;
    let e = PreparedBubble::new(&config, None).unwrap_err().to_string();
    assert!(e.contains("charge") && e.contains("TNT only"), "{e}");
}

#[test]
fn the_calculator_reports_both_models_side_by_side() {
    let mut config = gh(100.0, 50.0);
    let g = whipsim::bubble::bubble_report(&config, 3).unwrap();
    config.model = BubbleModelKind::Hicks;
    let h = whipsim::bubble::bubble_report(&config, 3).unwrap();
    assert_eq!(g.periods_s.len(), 3);
    assert_eq!(g.energy_radiated_per_pulse_j.len(), 3);
    assert!(g.shock.is_some() && h.shock.is_none());
    assert!(g.notes.iter().any(|n| n.contains("not applied")));
    let table = whipsim::bubble::render_comparison(&[h.clone(), g.clone()]);
    assert!(table.contains("geers_hunter") && table.contains("hicks"));
    // the Hicks first period is calibrated to similitude, G–H's within 3 % of it
    assert!((g.periods_s[0] / h.periods_s[0] - 1.0).abs() < 0.03);
}
