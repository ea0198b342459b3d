//! Tests of the figure writers: axes end at the data, SVG and PNG both come out (PNG with the
//! embedded font, of the promised size), legends and labels appear in full, mechanisms keep
//! their colours, bad input is refused.

use super::*;

fn decay(t: &[f64], amplitude: f64, zeta: f64, f: f64) -> Vec<f64> {
    let w = 2.0 * std::f64::consts::PI * f;
    t.iter()
        .map(|&t| amplitude * (-zeta * w * t).exp() * (w * t).cos())
        .collect()
}

/// A figure file in the temporary folder, removed when dropped (every run of the tests left a
/// folder of figures behind).
struct Scratch(std::path::PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

fn out(name: &str) -> Scratch {
    Scratch(std::env::temp_dir().join(format!("whipsim-plot-tests-{}-{name}", std::process::id())))
}

fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG");
    let be = |i: usize| u32::from_be_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    (be(16), be(20))
}

#[test]
fn the_x_axis_ends_at_the_data_and_both_formats_are_written() {
    let t: Vec<f64> = (0..=6000).map(|i| i as f64 * 5e-4).collect();
    let plot = LinePlot::new("dry_whipping: vertical 2-node modal coordinate")
        .x_label("time (s)")
        .y_label("q = φᵀMx (√kg·m)")
        .series("undamped", &t, &decay(&t, 30.0, 0.0, 2.5))
        .series("stiffness_proportional", &t, &decay(&t, 30.0, 0.015, 2.5));
    assert_eq!(plot.drawn_x_range(), (0.0, 3.0));
    let svg = plot.to_svg().expect("draws");
    assert!(svg.starts_with("<svg") || svg.contains("<svg"));
    for text in [
        "stiffness_proportional",
        "time (s)",
        "√kg·m",
        "vertical 2-node",
    ] {
        assert!(svg.contains(text), "{text} missing");
    }
    // no tick past the end of the data
    assert!(!svg.contains(">3.2<") && !svg.contains(">3.5<"));
    // 6001 points are reduced per pixel column
    assert!(svg.len() < 200_000, "{} bytes", svg.len());
    let png = out("modal.png");
    plot.write(&png).expect("PNG written");
    let bytes = std::fs::read(&png.0).expect("readable");
    assert_eq!(png_size(&bytes), (1000, 400));
    assert!(bytes.len() > 10_000);
    plot.write(out("modal.svg")).expect("SVG written");
    assert!(plot.write(out("modal.pdf")).is_err());
}

#[test]
fn titles_are_optional_and_panels_share_the_axis() {
    let t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
    let plot = LinePlot::new("a title")
        .without_title()
        .series("q", &t, &decay(&t, 1.0, 0.02, 2.0))
        .panel("radius (m)")
        .styled_series("bubble", &t, &t, LineStyle::Dashed)
        .vertical_marker(0.4, "T₁");
    let svg = plot.to_svg().expect("draws");
    assert!(!svg.contains("a title"));
    assert!(svg.contains("T₁") && svg.contains("radius (m)"));
    plot.write(out("panels.png")).expect("PNG");
}

#[test]
fn bars_name_every_category_in_full() {
    let names = [
        "dry_whipping/stiffness_proportional",
        "wet_whipping/hull_modal_and_drag",
        "coulomb (failed at step 1 (t = 0.0005 s))",
    ];
    let chart = BarChart::new("budget")
        .value_label("% of the energy given to the hull")
        .categories(&names)
        .coloured_series(
            "modal_damping/viscous",
            &[10.0, 20.0, f64::NAN],
            mechanism_colour("modal_damping/viscous"),
        )
        .coloured_series(
            "hydro/drag",
            &[0.0, 30.0, f64::NAN],
            mechanism_colour("hydro/drag"),
        )
        .stacked();
    assert_eq!(chart.drawn_value_range(), (0.0, 51.0));
    let svg = chart.to_svg().expect("draws");
    for n in names {
        assert!(svg.contains(n), "{n} missing");
    }
    chart.write(out("budget.png")).expect("PNG");
}

#[test]
fn each_mechanism_has_one_distinct_colour() {
    let mechanisms = [
        "modal_damping/viscous",
        "rayleigh_damping/mass_proportional",
        "rayleigh_damping/stiffness_proportional",
        "stiffness_damping/viscous",
        "hysteretic/material",
        "coulomb_friction/friction",
        "hydro/drag",
        "hydro/radiation",
        "absorber/damper",
        "tank/sloshing",
    ];
    let colours: Vec<_> = mechanisms.iter().map(|m| mechanism_colour(m)).collect();
    for i in 0..colours.len() {
        for j in 0..i {
            assert_ne!(
                colours[i], colours[j],
                "{} and {}",
                mechanisms[i], mechanisms[j]
            );
        }
    }
    assert_eq!(
        mechanism_colour("hydro/drag"),
        mechanism_colour("hydro/drag")
    );
    assert_eq!(mechanism_colour("new/thing"), mechanism_colour("new/thing"));
}

#[test]
fn bad_input_is_refused() {
    let err = LinePlot::new("x")
        .series("q", &[0.0, 1.0], &[1.0])
        .to_svg()
        .expect_err("length mismatch");
    assert!(err.to_string().contains("series \"q\""), "{err}");
    assert!(LinePlot::new("x").x_range(1.0, 0.0).to_svg().is_err());
    assert!(LinePlot::new("x").size(100, 100).to_svg().is_err());
    assert!(BarChart::new("x")
        .categories(&["a", "b"])
        .series("s", &[1.0])
        .to_svg()
        .is_err());
    // an empty plot still draws
    assert!(LinePlot::new("empty").to_svg().is_ok());
    // gaps: non-finite values break the line, they do not fail it
    assert!(LinePlot::new("gaps")
        .series("q", &[0.0, 1.0, 2.0], &[1.0, f64::NAN, 2.0])
        .to_svg()
        .is_ok());
}

#[test]
fn tick_labels_are_short() {
    use super::canvas::tick_label;
    assert_eq!(tick_label(0.0), "0");
    assert_eq!(tick_label(2.5), "2.5");
    assert_eq!(tick_label(3.0), "3");
    assert_eq!(tick_label(2.5e7), "2.5e7");
    assert_eq!(tick_label(-1e-5), "-1e-5");
}
