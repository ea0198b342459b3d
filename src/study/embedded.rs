//! The shipped study files, compiled in: every study binary and `whipsim` run them without
//! the source tree (a file `--config` names is read instead).

use super::driver::Embedded;

/// Every shipped study file and the synthetic gauge record.
pub const EMBEDDED: Embedded<'static> = Embedded {
    studies: &[
        (
            "dry_whipping",
            include_str!("../../studies/dry_whipping.toml"),
        ),
        (
            "wet_whipping",
            include_str!("../../studies/wet_whipping.toml"),
        ),
        (
            "bubble_pulse",
            include_str!("../../studies/bubble_pulse.toml"),
        ),
        (
            "internal_absorber",
            include_str!("../../studies/internal_absorber.toml"),
        ),
        ("sloshing", include_str!("../../studies/sloshing.toml")),
        (
            "damping_budget",
            include_str!("../../studies/damping_budget.toml"),
        ),
        (
            "measured_comparison",
            include_str!("../../studies/measured_comparison.toml"),
        ),
        (
            "uniform_beam",
            include_str!("../../studies/uniform_beam.toml"),
        ),
    ],
    gauges_csv: include_str!("../../studies/data/synthetic_gauges.csv"),
};
