//! Study binary `measured_comparison`: reads a measured gauge CSV (time and one column per
//! gauge, with the gauge's hull position and quantity in the header), runs the bubble-pulse
//! case beside it and reports error figures per bubble period, in a table, `summary.json`, SVG
//! figures and a `.rrd` overlay. `--help` lists the options; `--measured FILE` reads your own.

fn main() -> anyhow::Result<()> {
    whipsim::study::study_main("measured_comparison")
}
