//! Static figures for reports, without the viewer, drawn with the `plotters` crate as SVG or
//! PNG (by the file extension).
//!
//! - [`LinePlot`]: series against a shared x axis, in one or more stacked panels (modal
//!   coordinate and bubble radius against time, bending moment amidships, cumulative energy
//!   dissipated per mechanism), with dashed vertical markers.
//! - [`BarChart`]: one horizontal bar per configuration, one segment per mechanism, stacked
//!   or side by side (the damping budget: energy dissipated per mechanism, % of input).
//!
//! Axes end at the data. Legends have a column of their own, right of the plot, so they never
//! cover data; category labels are written in full. Titles are optional. Each damping
//! mechanism has one colour in every figure ([`mechanism_colour`]). Text is DejaVu Sans,
//! embedded (see `assets/fonts/`), so PNGs need no system font library. Long series are
//! reduced per pixel column to their first, lowest, highest and last points, so a
//! 100 000-point series draws the same line in a file of a few tens of kB.

mod bar;
mod canvas;
mod downsample;
mod error;
mod font;
mod line;
mod style;
#[cfg(test)]
mod tests;

pub use bar::BarChart;
pub use error::PlotError;
pub use line::LinePlot;
pub use style::{colour, mechanism_colour, LineStyle, MechanismColours, PALETTE};
