//! The batched flow sampling of the strip model gives exactly (bit for bit) the samples of one
//! call per point: the bubble's state is interpolated once per time instead of once per point.

use whipsim::flow::IncidentFlow;
use whipsim::scenario::Scenario;
use whipsim::study::StudyFile;

#[test]
fn bubble_flow_sample_many_equals_sample_point_by_point() {
    let study = StudyFile::from_toml(
        include_str!("../studies/bubble_pulse.toml"),
        "studies/bubble_pulse.toml",
    )
    .unwrap();
    let case = study.cases().unwrap().into_iter().next().unwrap();
    let scenario = Scenario::build(case.config).unwrap();
    let flow = scenario.bubble.clone().expect("the case has a bubble");
    let points: Vec<[f64; 3]> = (0..25)
        .map(|i| {
            let f = i as f64;
            [2.0 * f - 3.0, 0.3 * (f - 12.0), -50.0 + 0.2 * f]
        })
        .collect();
    let mut out = Vec::new();
    let mut compared = 0;
    for t in [0.0, 0.013, 0.2, 0.39, 0.41, 0.8, 1.7, 2.9] {
        flow.sample_many(&points, t, &mut out);
        assert_eq!(out.len(), points.len());
        for (p, batched) in points.iter().zip(&out) {
            let one = flow.sample(*p, t);
            assert_eq!(
                format!("{one:?}"),
                format!("{batched:?}"),
                "t = {t}, point {p:?}"
            );
            if one.velocity.iter().any(|v| *v != 0.0) {
                compared += 1;
            }
        }
    }
    assert!(
        compared > 100,
        "the flow must act at most of these points: {compared}"
    );
}
