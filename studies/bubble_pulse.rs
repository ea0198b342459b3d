//! Study binary `bubble_pulse`: runs every case of `studies/bubble_pulse.toml`, records each to
//! `recordings/bubble_pulse/<run-id>/<case>/` and prints the energy and damping table.
//! `--help` lists the options (`--record`, `--case`, `--jobs`, `--config`, …).

fn main() -> anyhow::Result<()> {
    whipsim::study::study_main("bubble_pulse")
}
