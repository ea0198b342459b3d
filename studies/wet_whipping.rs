//! Study binary `wet_whipping`: runs every case of `studies/wet_whipping.toml`, records each to
//! `recordings/wet_whipping/<run-id>/<case>/` and prints the energy and damping table.
//! `--help` lists the options (`--record`, `--case`, `--jobs`, `--config`, …).

fn main() -> anyhow::Result<()> {
    whipsim::study::study_main("wet_whipping")
}
