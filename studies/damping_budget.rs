//! Study binary `damping_budget`: every configuration of the other studies side by side — the
//! equivalent 2-node damping, the energy each mechanism dissipates in % of the input, the peak
//! bending moment amidships. `--help` lists the options.

fn main() -> std::process::ExitCode {
    whipsim::exit::main(|| {
        whipsim::study::budget_main(
            include_str!("damping_budget.toml"),
            &[
                ("dry_whipping", include_str!("dry_whipping.toml")),
                ("wet_whipping", include_str!("wet_whipping.toml")),
                ("bubble_pulse", include_str!("bubble_pulse.toml")),
                ("internal_absorber", include_str!("internal_absorber.toml")),
                ("sloshing", include_str!("sloshing.toml")),
            ],
        )
    })
}
