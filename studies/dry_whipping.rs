//! Study binary `dry_whipping`: runs every case of `studies/dry_whipping.toml`, records each to
//! `recordings/dry_whipping/<run-id>/<case>/` and prints the energy and damping table.
//! `--help` lists the options (`--record`, `--case`, `--jobs`, `--config`, …).

fn main() -> anyhow::Result<()> {
    whipsim::study::study_main("dry_whipping")
}
