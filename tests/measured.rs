//! Measured gauge records: the CSV format round trip, refusals with line and reason, the
//! shipped SYNTHETIC example against its generator, and the per-period error figures against
//! analytic values (a scaled copy, a time-shifted sinusoid).

use std::f64::consts::PI;
use whipsim::identification::{identify_damping, DecaySettings};
use whipsim::measured::{
    compare_periods, synthetic_example, MeasuredError, MeasuredRecord, Quantity, SyntheticWhipping,
    TWO_NODE_BETA_L,
};

const EXAMPLE: &str = "studies/data/synthetic_gauges.csv";

fn example_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(EXAMPLE)
}

#[test]
fn shipped_example_matches_its_generator() {
    let generated = synthetic_example();
    let text = generated.to_csv_string_rounded(6);
    if std::env::var_os("WHIPSIM_REGENERATE_DATA").is_some() {
        std::fs::write(example_path(), &text).unwrap();
    }
    let shipped = MeasuredRecord::read(example_path()).unwrap();
    assert_eq!(shipped.comments, generated.comments);
    assert!(
        shipped.comments[0].contains("SYNTHETIC") && shipped.comments[0].contains("NOT TEST DATA")
    );
    assert_eq!(shipped.times_s, generated.times_s);
    assert_eq!(shipped.gauges.len(), generated.gauges.len());
    for (s, g) in shipped.gauges.iter().zip(&generated.gauges) {
        assert_eq!((&s.name, s.x_m, s.quantity), (&g.name, g.x_m, g.quantity));
        let peak = g.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (a, b) in s.values.iter().zip(&g.values) {
            // six significant digits
            assert!(
                (a - b).abs() <= 5e-6 * b.abs() + 1e-12 * peak,
                "{}: {a} vs {b}",
                g.name
            );
        }
    }
    // the file is the rounded text exactly, but for the last digit of a platform's libm
    let on_disk = std::fs::read_to_string(example_path()).unwrap();
    assert_eq!(on_disk.lines().count(), text.lines().count());
    println!(
        "{EXAMPLE}: {} rows × {} gauges, {} bytes",
        shipped.times_s.len(),
        shipped.gauges.len(),
        on_disk.len()
    );
}

#[test]
fn synthetic_example_has_the_2_node_physics_it_claims() {
    let model = SyntheticWhipping::default();
    // free ends: φ''(0) = φ''(L) = 0; nodes of the first free–free mode at 0.2242 L
    let (phi0, curvature0) = model.mode_shape(0.0);
    assert!((phi0 - 1.0).abs() < 1e-12 && curvature0.abs() < 1e-12);
    assert!(model.mode_shape(70.0).1.abs() < 1e-9);
    let node = 0.224_159_5 * 70.0;
    assert!(model.mode_shape(node).0.abs() < 1e-5);
    assert!(TWO_NODE_BETA_L.cos() * TWO_NODE_BETA_L.cosh() - 1.0 < 1e-9);
    // ends and midship move in opposition
    assert!(model.mode_shape(35.0).0 < 0.0);

    let record = synthetic_example();
    let velocity = record.gauge("midship_velocity").unwrap();
    assert_eq!(velocity.quantity, Quantity::VerticalVelocity);
    assert_eq!(velocity.x_m, 35.0);
    // the damping identification recovers ζ = 2 % and 3.0 Hz from the noisy gauge, after the kick
    for name in [
        "midship_velocity",
        "bow_acceleration",
        "midship_moment",
        "stern_velocity",
    ] {
        let gauge = record.gauge(name).unwrap();
        let estimate = identify_damping(
            &record.times_s,
            &gauge.values,
            &DecaySettings::starting_at(model.onset_time_s),
        )
        .unwrap();
        println!(
            "synthetic {name}: ζ = {:.5} (log-dec) {:.5} (envelope), f_n = {:.4} Hz, {} peaks",
            estimate.log_decrement.damping_ratio,
            estimate.envelope.damping_ratio,
            estimate.natural_frequency_hz,
            estimate.window.peaks_used
        );
        assert!((estimate.envelope.damping_ratio - 0.02).abs() < 2e-3);
        assert!((estimate.natural_frequency_hz / 3.0 - 1.0).abs() < 2e-3);
    }
    // velocity is the derivative of displacement: check against a central difference
    let h = 1e-6;
    for &t in &[0.5, 1.3, 2.7] {
        let d = (model.clean_value(Quantity::VerticalDisplacement, 68.0, t + h)
            - model.clean_value(Quantity::VerticalDisplacement, 68.0, t - h))
            / (2.0 * h);
        let v = model.clean_value(Quantity::VerticalVelocity, 68.0, t);
        assert!((d - v).abs() < 1e-6 * v.abs().max(1e-3), "{d} vs {v}");
        let dv = (model.clean_value(Quantity::VerticalVelocity, 68.0, t + h)
            - model.clean_value(Quantity::VerticalVelocity, 68.0, t - h))
            / (2.0 * h);
        let a = model.clean_value(Quantity::VerticalAcceleration, 68.0, t);
        assert!((dv - a).abs() < 1e-5 * a.abs().max(1e-2), "{dv} vs {a}");
    }
}

#[test]
fn csv_round_trip_is_exact() {
    let record = synthetic_example();
    let text = record.to_csv_string();
    let back = MeasuredRecord::parse(&text, "round trip").unwrap();
    assert_eq!(back, record);
    record.validate().unwrap();
    // CRLF and a byte-order mark are accepted
    let crlf = format!("\u{feff}{}", text.replace('\n', "\r\n"));
    assert_eq!(MeasuredRecord::parse(&crlf, "crlf").unwrap(), record);
}

#[test]
fn columns_may_come_in_any_order() {
    let text = "\
# gauge: a, x_m=1.5, quantity=vertical_velocity_m_per_s
# gauge: b, x_m = 60, quantity = vertical_bending_moment_nm
time_s, b, a

0.0, 10, 1
# a comment among the data
0.1, 20, 2
";
    let record = MeasuredRecord::parse(text, "order").unwrap();
    assert_eq!(record.gauge("a").unwrap().values, [1.0, 2.0]);
    assert_eq!(record.gauge("b").unwrap().values, [10.0, 20.0]);
    assert_eq!(record.gauge("b").unwrap().x_m, 60.0);
    assert_eq!(record.times_s, [0.0, 0.1]);
    assert!(record.comments.is_empty());
}

#[test]
fn bad_files_are_refused_with_line_and_reason() {
    let good_header = "# gauge: v, x_m=35, quantity=vertical_velocity_m_per_s\ntime_s,v\n";
    let cases: Vec<(String, usize, &str)> = vec![
        (
            "# gauge: v, quantity=vertical_velocity_m_per_s\ntime_s,v\n0,1\n1,2\n".into(),
            1,
            "missing x_m",
        ),
        (
            "# gauge: v, x_m=3\ntime_s,v\n0,1\n1,2\n".into(),
            1,
            "missing quantity",
        ),
        (
            "# gauge: v, x_m=3, quantity=speed\ntime_s,v\n0,1\n1,2\n".into(),
            1,
            "unknown quantity `speed`; known: vertical_displacement_m",
        ),
        (
            "# gauge: v, x_m=-2, quantity=vertical_velocity_m_per_s\ntime_s,v\n0,1\n1,2\n".into(),
            1,
            "must be ≥ 0 (measured from the stern)",
        ),
        (
            "# gauge: v, x_m=abc, quantity=vertical_velocity_m_per_s\n".into(),
            1,
            "`abc` is not a number",
        ),
        // a spreadsheet export with `;` between the columns (decimal commas)
        (
            "# gauge: v, x_m=35, quantity=vertical_velocity_m_per_s\ntime_s;v\n0;1,5\n".into(),
            2,
            "the columns are separated by `;`: the format is comma-separated, with a decimal point",
        ),
        (
            "# gauge: v, x_m=35, quantity=vertical_velocity_m_per_s\ntime_s\tv\n0\t1.5\n".into(),
            2,
            "the columns are separated by tabs",
        ),
        (
            "# gauge: v, x_m=3, quantity=vertical_velocity_m_per_s, gain=2\n".into(),
            1,
            "unknown key `gain`",
        ),
        (
            "# gauge: v w, x_m=3, quantity=vertical_velocity_m_per_s\n".into(),
            1,
            "contains ` `",
        ),
        (
            "# gauge: v, x_m=35, quantity=vertical_velocity_m_per_s\n# gauge: v, x_m=3, quantity=vertical_velocity_m_per_s\n".into(),
            2,
            "declared twice (first on line 1)",
        ),
        (
            "# gauge: v, x_m=35, quantity=vertical_velocity_m_per_s\ntime,v\n0,1\n".into(),
            2,
            "must start with `time_s`",
        ),
        (
            "# gauge: v, x_m=35, quantity=vertical_velocity_m_per_s\ntime_s,v,w\n0,1,2\n".into(),
            2,
            "column `w` is not a declared gauge",
        ),
        (
            "# gauge: v, x_m=35, quantity=vertical_velocity_m_per_s\n# gauge: w, x_m=3, quantity=vertical_velocity_m_per_s\ntime_s,v\n".into(),
            3,
            "declared gauge `w` (line 2) has no column",
        ),
        (format!("{good_header}0,1\n0.1,2,3\n"), 4, "3 fields, expected 2"),
        (format!("{good_header}0,1\n0.1,x\n"), 4, "column `v`: `x` is not a number"),
        (format!("{good_header}0,1\n0.1,NaN\n"), 4, "not a finite number"),
        (format!("{good_header}0,1\n0.1,\n"), 4, "empty field"),
        (format!("{good_header}0,1\n0,2\n"), 4, "times must increase strictly"),
        (
            format!("{good_header}0,1\n# gauge: w, x_m=3, quantity=vertical_velocity_m_per_s\n"),
            4,
            "gauge declaration after the column row",
        ),
        (format!("{good_header}0,1\n"), 0, "1 data rows, need at least two"),
        ("time_s,v\n0,1\n".into(), 1, "before any gauge declaration"),
        ("# just a comment\n".into(), 0, "no gauge declared"),
    ];
    for (text, line, reason) in cases {
        let err = MeasuredRecord::parse(&text, "bad.csv").unwrap_err();
        let message = err.to_string();
        match &err {
            MeasuredError::Format {
                line: l,
                reason: r,
                source_name,
            } => {
                assert_eq!(*l, line, "{message}");
                assert!(r.contains(reason), "expected {reason:?} in {message:?}");
                assert_eq!(source_name, "bad.csv");
                assert!(message.starts_with(&format!("bad.csv:{line}: ")));
            }
            other => panic!("unexpected {other}"),
        }
    }
    let missing = MeasuredRecord::read("/nonexistent/gauges.csv").unwrap_err();
    assert!(matches!(missing, MeasuredError::Io { .. }), "{missing}");
}

fn sampled(times: &[f64], f: impl Fn(f64) -> f64) -> Vec<f64> {
    times.iter().map(|&t| f(t)).collect()
}

#[test]
fn a_scaled_copy_has_the_scale_as_its_error() {
    let measured_t: Vec<f64> = (0..=800).map(|i| i as f64 / 200.0).collect();
    let signal = |t: f64| (-0.4 * t).exp() * (2.0 * PI * 3.0 * t).sin();
    let measured = sampled(&measured_t, signal);
    let sim_t: Vec<f64> = (0..=8000).map(|i| i as f64 / 2000.0).collect();
    let simulated = sampled(&sim_t, |t| 1.1 * signal(t));
    let periods = [0.0, 1.0, 2.0, 3.0];
    let figures = compare_periods(&measured_t, &measured, &sim_t, &simulated, &periods).unwrap();
    assert_eq!(figures.len(), 3);
    for p in &figures {
        println!("scaled copy, period {}: {p:?}", p.period);
        assert!(
            (p.peak_error_percent - 10.0).abs() < 0.01,
            "{}",
            p.peak_error_percent
        );
        // the run is linearly interpolated onto the gauge times: error (ωΔt)²/8 ≈ 1e-4
        assert!(
            (p.rms_error_percent - 10.0).abs() < 0.02,
            "{}",
            p.rms_error_percent
        );
        assert!((p.correlation.unwrap() - 1.0).abs() < 1e-6);
        assert!(p.peak_lag_s.abs() < 2e-4, "{}", p.peak_lag_s);
        assert_eq!(p.samples, 200);
    }
}

#[test]
fn a_time_shift_gives_the_analytic_error_correlation_and_lag() {
    // steady sinusoid over whole periods: RMS(sin(ωt − ωτ) − sin ωt)/RMS(sin ωt) = 2|sin(ωτ/2)|,
    // correlation cos(ωτ), lag τ
    let (f, tau) = (3.0, 0.012);
    let omega = 2.0 * PI * f;
    let measured_t: Vec<f64> = (0..=1200).map(|i| i as f64 / 400.0).collect();
    let measured = sampled(&measured_t, |t| 2.0 * (omega * t).sin());
    let sim_t: Vec<f64> = (0..=30000).map(|i| i as f64 / 10000.0).collect();
    let simulated = sampled(&sim_t, |t| 2.0 * (omega * (t - tau)).sin());
    let periods = [0.0, 1.0, 2.0];
    let figures = compare_periods(&measured_t, &measured, &sim_t, &simulated, &periods).unwrap();
    let rms_expected = 200.0 * (omega * tau / 2.0).sin().abs();
    for p in &figures {
        println!(
            "time shift {tau} s, period {}: RMS error {:.4} % (exact {rms_expected:.4}), \
             r = {:.6} (exact {:.6}), lag {:.5} s, peak error {:.4} %",
            p.period,
            p.rms_error_percent,
            p.correlation.unwrap(),
            (omega * tau).cos(),
            p.peak_lag_s,
            p.peak_error_percent
        );
        assert!((p.rms_error_percent / rms_expected - 1.0).abs() < 1e-3);
        assert!((p.correlation.unwrap() - (omega * tau).cos()).abs() < 1e-4);
        assert!((p.peak_lag_s - tau).abs() < 1e-4, "{}", p.peak_lag_s);
        // interpolated crests of the coarse gauge: peak error ~0
        assert!(
            p.peak_error_percent.abs() < 0.05,
            "{}",
            p.peak_error_percent
        );
    }
}

#[test]
fn the_synthetic_record_against_its_noise_free_response() {
    // the "run" is the noise-free response: the RMS error is the noise, σ = 1 % of the peak
    let model = SyntheticWhipping::default();
    let record = synthetic_example();
    let sim_t: Vec<f64> = (0..=8000).map(|i| i as f64 * 5e-4).collect();
    let sim = sampled(&sim_t, |t| {
        model.clean_value(Quantity::VerticalBendingMoment, 35.0, t)
    });
    let periods = [0.25, 1.25, 2.25, 3.25];
    let figures = record
        .compare("midship_moment", &sim_t, &sim, &periods)
        .unwrap();
    let gauge = record.gauge("midship_moment").unwrap();
    let peak = gauge.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for p in &figures {
        // RMS(noise)/RMS(signal) with RMS(signal) = envelope/√2 over the window
        let mid = 0.5 * (p.start_time_s + p.end_time_s) - model.onset_time_s;
        let envelope = (-0.02 * 2.0 * PI * 3.0 * mid).exp();
        let expected = 0.01 / (envelope / 2f64.sqrt()) * 100.0;
        println!(
            "synthetic vs clean, period {}: RMS error {:.3} % (≈ {expected:.3}), r = {:.5}, \
             peak error {:+.3} %, lag {:+.2} ms",
            p.period,
            p.rms_error_percent,
            p.correlation.unwrap(),
            p.peak_error_percent,
            p.peak_lag_s * 1e3
        );
        assert!((p.rms_error_percent / expected - 1.0).abs() < 0.15);
        assert!(p.correlation.unwrap() > 0.99);
        // the noise (1 % of the first peak, 1.5–2.5 % of later ones) moves the measured peak
        assert!(p.peak_error_percent.abs() < 3.0);
        // at 200 Hz a 3 Hz crest stays within 2σ (2 % of the amplitude) of its top for
        // ±√(4σ/A)/ω ≈ ±10.6 ms, so the noise can move the measured peak that far
        assert!(p.peak_lag_s.abs() < 12e-3);
        assert!(p.measured_peak.abs() <= 1.05 * peak);
    }
    let err = record
        .compare("keel", &sim_t, &sim, &periods)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("no such gauge") && err.contains("midship_moment"),
        "{err}"
    );
}

#[test]
fn bad_comparison_input_is_refused() {
    let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
    let y = sampled(&t, |t| (10.0 * t).sin());
    let e = compare_periods(&t, &y, &t, &y, &[0.0])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("period_boundaries_s") && e.contains("at least two"),
        "{e}"
    );
    let e = compare_periods(&t, &y, &t, &y, &[0.0, 0.5, 0.4])
        .unwrap_err()
        .to_string();
    assert!(e.contains("period_boundaries_s[2]"), "{e}");
    let e = compare_periods(&t, &y, &t[..50], &y[..50], &[0.0, 0.5, 0.9])
        .unwrap_err()
        .to_string();
    assert!(e.contains("holds 0 measured samples within the run"), "{e}");
    let e = compare_periods(&t, &y[..10], &t, &y, &[0.0, 0.5])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("measured_values") && e.contains("as many samples"),
        "{e}"
    );
    let zero = vec![0.0; t.len()];
    let e = compare_periods(&t, &zero, &t, &y, &[0.0, 0.5])
        .unwrap_err()
        .to_string();
    assert!(e.contains("zero throughout"), "{e}");
    // a constant run has no correlation
    let flat = vec![1.0; t.len()];
    let figures = compare_periods(&t, &y, &t, &flat, &[0.0, 0.5]).unwrap();
    assert_eq!(figures[0].correlation, None);
}
