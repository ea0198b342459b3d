//! Study binary `damping_budget`: every configuration of the other studies side by side — the
//! equivalent 2-node damping, the energy each mechanism dissipates in % of the input, the peak
//! bending moment amidships. `--help` lists the options.

fn main() -> anyhow::Result<()> {
    whipsim::study::study_main("damping_budget")
}
