//! The per-pulse energy retention, stated: with `energy_retention_of = "total"` (the default)
//! the bubble's total energy T + V P_∞ + E_g (images included) after each minimum is η times
//! the total before, to the integrator's tolerance; with `"gas"` the gas energy alone is scaled,
//! which keeps more than η of the total (the gas holds only part of it).

use whipsim::bubble::{BubbleConfig, BubbleError, PreparedBubble, RetentionOf, StopRule};

/// Total energy (J) just before and just after each minimum of a history integrated through
/// `pulses` minima, the drag work added back so that the sum is conserved between minima.
fn energies_around_minima(config: &BubbleConfig, pulses: usize) -> Vec<(f64, f64, f64)> {
    let bubble = PreparedBubble::new(config, None).expect("valid bubble");
    let stop = StopRule {
        end_time_s: 50.0 * bubble.similitude.period_s,
        after_minima: Some(pulses + 1),
        after_maxima: None,
    };
    let history = bubble.integrate(stop).expect("integrates");
    assert!(
        history.minima().len() > pulses,
        "{:?}",
        history.termination()
    );
    let delta = 1e-9 * bubble.similitude.period_s;
    history.minima()[..pulses]
        .iter()
        .map(|m| {
            let energy = |t: f64| {
                let e = history.state(t).expect("inside the history").energy;
                (e.mechanical_j(), e.drag_work_j)
            };
            let (before, drag_before) = energy(m.time_s - delta);
            let (after, drag_after) = energy(m.time_s + delta);
            // the drag work over the 2δ around the minimum (tiny) is booked to "before"
            (
                before - (drag_after - drag_before),
                after,
                m.energy_removed_j,
            )
        })
        .collect()
}

#[test]
fn total_energy_after_each_minimum_is_eta_times_before() {
    for (charge, mass, depth, drag) in [
        ("TNT", 50.0, 100.0, 2.25),
        ("TNT", 50.0, 100.0, 1.0),
        ("HBX-1", 200.0, 60.0, 2.25),
    ] {
        for eta in [0.4, 0.7] {
            let mut config = BubbleConfig::new(charge, mass, depth);
            config.drag_coefficient = drag;
            config.energy_retention = eta;
            assert_eq!(
                config.energy_retention_of,
                RetentionOf::Total,
                "the default"
            );
            for (k, (before, after, removed)) in
                energies_around_minima(&config, 3).into_iter().enumerate()
            {
                let ratio = after / before;
                println!(
                    "{mass} kg {charge} at {depth} m, C_D = {drag}, η = {eta}: minimum {}: total {before:.6e} J → {after:.6e} J, ratio {ratio:.9}",
                    k + 1
                );
                assert!((ratio - eta).abs() < 1e-7, "minimum {k}: {ratio}");
                assert!(((before - after) / removed - 1.0).abs() < 1e-6);
            }
        }
    }
}

/// Without migration drag the bubble reaches its first minimum with most of its energy in
/// the liquid's kinetic energy of migration (the impulse (2π/3)ρa³U is nearly conserved, so
/// T ∝ 1/a³): keeping 40 % of the total would take more than the gas holds. That is refused by
/// name rather than silently clipped.
#[test]
fn a_total_loss_larger_than_the_gas_energy_is_refused() {
    let mut config = BubbleConfig::new("TNT", 50.0, 100.0);
    config.drag_coefficient = 0.0;
    let bubble = PreparedBubble::new(&config, None).expect("valid bubble");
    let stop = StopRule {
        end_time_s: 50.0 * bubble.similitude.period_s,
        after_minima: Some(2),
        after_maxima: None,
    };
    match bubble.integrate(stop) {
        Err(BubbleError::RetentionExceedsGas {
            removed_j, gas_j, ..
        }) => {
            println!("C_D = 0: removing {removed_j:.4e} J of a gas energy {gas_j:.4e} J refused");
            assert!(removed_j > gas_j);
        }
        other => panic!("expected RetentionExceedsGas, got {other:?}"),
    }
    // the gas convention still runs it
    config.energy_retention_of = RetentionOf::Gas;
    let bubble = PreparedBubble::new(&config, None).expect("valid bubble");
    assert!(bubble.integrate(stop).is_ok());
}

/// The gas convention keeps more of the total than η: the removed energy (1 − η) E_g is less
/// than (1 − η) E_total. Measured here, not assumed: the ratio lies in (η, 1).
#[test]
fn gas_retention_keeps_more_than_eta_of_the_total() {
    let mut config = BubbleConfig::new("TNT", 50.0, 100.0);
    config.energy_retention_of = RetentionOf::Gas;
    let eta = config.energy_retention;
    for (k, (before, after, _)) in energies_around_minima(&config, 3).into_iter().enumerate() {
        let ratio = after / before;
        println!(
            "gas convention, η = {eta}: minimum {}: total kept {ratio:.5}",
            k + 1
        );
        assert!(ratio > eta && ratio < 1.0, "minimum {k}: {ratio}");
    }
}
