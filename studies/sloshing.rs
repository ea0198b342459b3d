//! Study binary `sloshing`: runs every case of `studies/sloshing.toml`, records each to
//! `recordings/sloshing/<run-id>/<case>/` and prints the energy and damping table.
//! `--help` lists the options (`--record`, `--case`, `--jobs`, `--config`, …).

fn main() -> anyhow::Result<()> {
    whipsim::study::study_main("sloshing")
}
