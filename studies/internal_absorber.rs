//! Study binary `internal_absorber`: runs every case of `studies/internal_absorber.toml`, records each to
//! `recordings/internal_absorber/<run-id>/<case>/` and prints the energy and damping table.
//! `--help` lists the options (`--record`, `--case`, `--jobs`, `--config`, …).

fn main() -> anyhow::Result<()> {
    whipsim::study::study_main("internal_absorber")
}
