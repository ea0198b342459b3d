//! Bar charts: one horizontal bar (or group of bars) per category (a configuration), one
//! segment (or bar) per series (a mechanism), stacked or side by side. Categories run down the
//! y axis, so long case names are written in full, never clipped; the legend has a column of
//! its own.

use super::canvas::{self, Figure};
use super::error::PlotError;
use super::style::{self, LineStyle};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;

/// A bar chart, built step by step and written as SVG or PNG.
///
/// ```no_run
/// # use whipsim::plot::{mechanism_colour, BarChart};
/// BarChart::new("Damping budget")
///     .value_label("energy dissipated (% of input)")
///     .categories(&["bare hull", "+ drag", "+ absorber"])
///     .coloured_series("hull", &[60.0, 41.0, 30.0], mechanism_colour("hull/modal"))
///     .series("drag", &[0.0, 25.0, 20.0])
///     .series("absorber", &[0.0, 0.0, 28.0])
///     .stacked()
///     .write("budget.png")?;
/// # Ok::<(), whipsim::plot::PlotError>(())
/// ```
#[derive(Debug, Clone)]
pub struct BarChart {
    title: Option<String>,
    value_label: String,
    categories: Vec<String>,
    series: Vec<(String, Vec<f64>, Option<RGBColor>)>,
    stacked: bool,
    value_range: Option<(f64, f64)>,
    width_px: u32,
}

/// Height of one category row, px.
const ROW_PX: u32 = 34;

impl BarChart {
    /// An empty chart with a title; 1000 px wide, 34 px per category, bars side by side.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: Some(title.into()),
            value_label: String::new(),
            categories: Vec::new(),
            series: Vec::new(),
            stacked: false,
            value_range: None,
            width_px: 1000,
        }
    }

    /// Leaves the title out.
    pub fn without_title(mut self) -> Self {
        self.title = None;
        self
    }

    /// The label of the value axis, with its unit (`"energy dissipated (% of input)"`).
    pub fn value_label(mut self, label: impl Into<String>) -> Self {
        self.value_label = label.into();
        self
    }

    /// The category names (one bar, or group of bars, each).
    pub fn categories<S: AsRef<str>>(mut self, names: &[S]) -> Self {
        self.categories = names.iter().map(|s| s.as_ref().to_string()).collect();
        self
    }

    /// A series in the next palette colour: one value per category, in the unit of the value
    /// axis (checked when drawn). Non-finite values draw no bar; zeros no segment.
    pub fn series(mut self, name: impl Into<String>, values: &[f64]) -> Self {
        self.series.push((name.into(), values.to_vec(), None));
        self
    }

    /// A series in a given colour (a mechanism's, from
    /// [`mechanism_colour`](super::mechanism_colour)).
    pub fn coloured_series(
        mut self,
        name: impl Into<String>,
        values: &[f64],
        colour: RGBColor,
    ) -> Self {
        self.series
            .push((name.into(), values.to_vec(), Some(colour)));
        self
    }

    /// Stacks the series of each category into one bar (positive values to the right,
    /// negative ones to the left of zero) instead of placing them side by side.
    pub fn stacked(mut self) -> Self {
        self.stacked = true;
        self
    }

    /// Fixes the value range instead of fitting it to the bars and zero.
    pub fn value_range(mut self, min: f64, max: f64) -> Self {
        self.value_range = Some((min, max));
        self
    }

    /// Image width in px (the height follows from the categories). Default 1000.
    pub fn width(mut self, width_px: u32) -> Self {
        self.width_px = width_px;
        self
    }

    /// Writes the chart as SVG (`.svg`) or PNG (`.png`), by the extension of `path`.
    pub fn write(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        canvas::write(self, path.as_ref())
    }

    /// The chart as an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        canvas::to_svg(self)
    }

    fn colour(&self, k: usize) -> RGBColor {
        self.series[k].2.unwrap_or_else(|| style::colour(k))
    }

    /// The value range drawn: the given one, or zero and the bars' ends.
    pub fn drawn_value_range(&self) -> (f64, f64) {
        if let Some(r) = self.value_range {
            return r;
        }
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        for c in 0..self.categories.len() {
            let values = self
                .series
                .iter()
                .map(|s| s.1.get(c).copied().unwrap_or(0.0))
                .filter(|v| v.is_finite());
            if self.stacked {
                let (neg, pos) =
                    values.fold(
                        (0.0, 0.0),
                        |(n, p), v| {
                            if v < 0.0 {
                                (n + v, p)
                            } else {
                                (n, p + v)
                            }
                        },
                    );
                lo = lo.min(neg);
                hi = hi.max(pos);
            } else {
                for v in values {
                    lo = lo.min(v);
                    hi = hi.max(v);
                }
            }
        }
        if hi <= lo {
            hi = lo + 1.0;
        }
        (lo, hi + 0.02 * (hi - lo))
    }
}

impl Figure for BarChart {
    fn size_px(&self) -> (u32, u32) {
        let top = if self.title.is_some() { 44 } else { 14 };
        let rows = (self.categories.len() as u32).max(1);
        let legend_rows = self.series.len() as u32 * 21 + 30;
        (
            self.width_px,
            (top + 70 + rows * ROW_PX).max(legend_rows + top),
        )
    }

    fn validate(&self) -> Result<(), PlotError> {
        for (name, values, _) in &self.series {
            if values.len() != self.categories.len() {
                return Err(PlotError::invalid(
                    format!("series \"{name}\" values"),
                    values.len(),
                    format!(
                        "has {} values for {} categories",
                        values.len(),
                        self.categories.len()
                    ),
                ));
            }
        }
        if let Some((a, b)) = self.value_range {
            if !(a.is_finite() && b.is_finite() && b > a) {
                return Err(PlotError::invalid(
                    "value_range",
                    format!("{a}..{b}"),
                    "must be finite with max > min",
                ));
            }
        }
        if self.width_px < 300 {
            return Err(PlotError::invalid(
                "width",
                self.width_px,
                "need at least 300 px",
            ));
        }
        Ok(())
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError> {
        let body = match &self.title {
            Some(t) => root
                .titled(
                    t,
                    (style::FONT, style::TITLE_SIZE)
                        .into_font()
                        .color(&style::TEXT),
                )
                .map_err(PlotError::draw)?,
            None => root.margin(10, 0, 0, 0),
        };
        let names: Vec<&str> = self.series.iter().map(|s| s.0.as_str()).collect();
        let legend_px = canvas::legend_width(&names).min(self.width_px / 3);
        let (plot, legend) = body.split_horizontally(self.width_px - legend_px);
        let longest = self
            .categories
            .iter()
            .map(|c| c.chars().count())
            .max()
            .unwrap_or(1);
        let label_px = (24.0 + longest as f64 * style::TICK_SIZE * 0.62).ceil() as u32;
        let (v0, v1) = self.drawn_value_range();
        let n = self.categories.len().max(1);
        let mut chart = ChartBuilder::on(&plot)
            .margin_right(20)
            .margin_left(12)
            .margin_top(8)
            .x_label_area_size(50)
            .y_label_area_size(label_px.min(self.width_px / 2))
            .build_cartesian_2d(v0..v1, -0.5..(n as f64 - 0.5))
            .map_err(PlotError::draw)?;
        let categories = self.categories.clone();
        let category_label = move |y: &f64| -> String {
            let k = y.round();
            if (y - k).abs() > 1e-6 || k < 0.0 {
                return String::new();
            }
            // the first category at the top
            categories
                .len()
                .checked_sub(1 + k as usize)
                .and_then(|i| categories.get(i))
                .cloned()
                .unwrap_or_default()
        };
        chart
            .configure_mesh()
            .x_labels(8)
            .y_labels(n * 2 + 1)
            .x_label_formatter(&|v| canvas::tick_label(*v))
            .y_label_formatter(&category_label)
            .x_desc(self.value_label.as_str())
            .label_style(
                (style::FONT, style::TICK_SIZE)
                    .into_font()
                    .color(&style::TEXT),
            )
            .axis_desc_style(
                (style::FONT, style::LABEL_SIZE)
                    .into_font()
                    .color(&style::TEXT),
            )
            .bold_line_style(style::GRID)
            .light_line_style(TRANSPARENT)
            .disable_y_mesh()
            .draw()
            .map_err(PlotError::draw)?;
        let series_count = self.series.len().max(1) as f64;
        for c in 0..self.categories.len() {
            let row = (n - 1 - c) as f64;
            let (mut pos, mut neg) = (0.0, 0.0);
            for (k, (_, values, _)) in self.series.iter().enumerate() {
                let v = values[c];
                if !v.is_finite() || v == 0.0 {
                    continue;
                }
                let (from, to, y0, y1) = if self.stacked {
                    let from = if v > 0.0 { pos } else { neg };
                    if v > 0.0 {
                        pos += v;
                    } else {
                        neg += v;
                    }
                    (from, from + v, row - 0.35, row + 0.35)
                } else {
                    let h = 0.8 / series_count;
                    let y0 = row - 0.4 + k as f64 * h;
                    (0.0, v, y0, y0 + h * 0.9)
                };
                chart
                    .draw_series(std::iter::once(Rectangle::new(
                        [(from, y0), (to, y1)],
                        self.colour(k).filled(),
                    )))
                    .map_err(PlotError::draw)?;
            }
        }
        let entries: Vec<(Option<RGBColor>, String, LineStyle)> = self
            .series
            .iter()
            .enumerate()
            .map(|(k, s)| (Some(self.colour(k)), s.0.clone(), LineStyle::Solid))
            .collect();
        canvas::draw_legend(&legend, &entries, 22)
    }
}
