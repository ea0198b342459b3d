//! Line plots: one or more panels stacked over a shared x axis, each with its series and y
//! axis, and the legend in a column of its own to the right (it never covers data).

use super::canvas::{self, Figure};
use super::downsample::{finite_runs, min_max_per_column};
use super::error::PlotError;
use super::style::{self, LineStyle};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;

/// A line plot, built step by step and written as SVG or PNG.
///
/// ```no_run
/// # use whipsim::plot::LinePlot;
/// # let (t, q, r) = (vec![0.0, 1.0], vec![0.0, 1.0], vec![1.0, 2.0]);
/// LinePlot::new("2-node vertical whipping")
///     .x_label("time (s)")
///     .y_label("q₂ (√kg·m)")
///     .series("q₂", &t, &q)
///     .panel("bubble radius (m)")
///     .series("radius", &t, &r)
///     .write("whipping.png")?;
/// # Ok::<(), whipsim::plot::PlotError>(())
/// ```
///
/// The x axis ends at the data (or at [`x_range`](Self::x_range)). Non-finite values leave a
/// gap in their line. A series of more than four points per pixel column with increasing x is
/// reduced to the first, lowest, highest and last point of each column, which draws the same
/// picture.
#[derive(Debug, Clone)]
pub struct LinePlot {
    title: Option<String>,
    x_label: String,
    width_px: u32,
    height_px: Option<u32>,
    x_range: Option<(f64, f64)>,
    panels: Vec<Panel>,
    markers: Vec<Marker>,
}

#[derive(Debug, Clone)]
struct Panel {
    y_label: String,
    y_range: Option<(f64, f64)>,
    series: Vec<Series>,
}

#[derive(Debug, Clone)]
struct Series {
    name: String,
    xs: Vec<f64>,
    ys: Vec<f64>,
    style: LineStyle,
    colour: Option<RGBColor>,
}

#[derive(Debug, Clone)]
struct Marker {
    x: f64,
    label: String,
}

/// Panel height by default, px.
const DEFAULT_PANEL_HEIGHT: u32 = 340;

impl LinePlot {
    /// A plot with a title and one empty panel; 1000 px wide, 340 px per panel plus margins.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: Some(title.into()),
            x_label: String::new(),
            width_px: 1000,
            height_px: None,
            x_range: None,
            panels: vec![Panel {
                y_label: String::new(),
                y_range: None,
                series: Vec::new(),
            }],
            markers: Vec::new(),
        }
    }

    /// Leaves the title out (a figure for a report, whose caption says what it is).
    pub fn without_title(mut self) -> Self {
        self.title = None;
        self
    }

    /// The label of the shared x axis, with its unit (`"time (s)"`).
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = label.into();
        self
    }

    /// The y-axis label of the current (last added) panel, with its unit.
    pub fn y_label(mut self, label: impl Into<String>) -> Self {
        self.current().y_label = label.into();
        self
    }

    /// Adds a solid series to the current panel in the next palette colour; `xs` and `ys`
    /// must have the same length (checked when the plot is drawn).
    pub fn series(self, name: impl Into<String>, xs: &[f64], ys: &[f64]) -> Self {
        self.push(name.into(), xs, ys, LineStyle::Solid, None)
    }

    /// Adds a series drawn in `style` to the current panel.
    pub fn styled_series(
        self,
        name: impl Into<String>,
        xs: &[f64],
        ys: &[f64],
        style: LineStyle,
    ) -> Self {
        self.push(name.into(), xs, ys, style, None)
    }

    /// Adds a solid series in a given colour (a mechanism's, from
    /// [`mechanism_colour`](super::mechanism_colour)).
    pub fn coloured_series(
        self,
        name: impl Into<String>,
        xs: &[f64],
        ys: &[f64],
        colour: RGBColor,
    ) -> Self {
        self.push(name.into(), xs, ys, LineStyle::Solid, Some(colour))
    }

    fn push(
        mut self,
        name: String,
        xs: &[f64],
        ys: &[f64],
        style: LineStyle,
        colour: Option<RGBColor>,
    ) -> Self {
        self.current().series.push(Series {
            name,
            xs: xs.to_vec(),
            ys: ys.to_vec(),
            style,
            colour,
        });
        self
    }

    /// Starts a new panel below the others, sharing the x axis, with its y-axis label;
    /// following [`series`](Self::series) calls go to it.
    pub fn panel(mut self, y_label: impl Into<String>) -> Self {
        self.panels.push(Panel {
            y_label: y_label.into(),
            y_range: None,
            series: Vec::new(),
        });
        self
    }

    /// Fixes the x range (data units) instead of fitting it to the data.
    pub fn x_range(mut self, min: f64, max: f64) -> Self {
        self.x_range = Some((min, max));
        self
    }

    /// Fixes the y range (data units) of the current panel.
    pub fn y_range(mut self, min: f64, max: f64) -> Self {
        self.current().y_range = Some((min, max));
        self
    }

    /// A dashed vertical line at `x` (data units) across every panel, labelled at the top
    /// (a bubble period, the start of a fit window).
    pub fn vertical_marker(mut self, x: f64, label: impl Into<String>) -> Self {
        self.markers.push(Marker {
            x,
            label: label.into(),
        });
        self
    }

    /// Image size in px. Default width 1000; default height 340 per panel plus margins.
    pub fn size(mut self, width_px: u32, height_px: u32) -> Self {
        self.width_px = width_px;
        self.height_px = Some(height_px);
        self
    }

    fn current(&mut self) -> &mut Panel {
        let last = self.panels.len() - 1;
        &mut self.panels[last]
    }

    /// Writes the plot as SVG (`.svg`) or PNG (`.png`), by the extension of `path`.
    pub fn write(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        canvas::write(self, path.as_ref())
    }

    /// Writes the plot as an SVG file (whatever the extension).
    pub fn write_svg(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        super::error::write_file(path.as_ref(), &self.to_svg()?)
    }

    /// The plot as an SVG document.
    pub fn to_svg(&self) -> Result<String, PlotError> {
        canvas::to_svg(self)
    }

    /// The x range drawn: the given one, or exactly the data's.
    pub fn drawn_x_range(&self) -> (f64, f64) {
        if let Some(r) = self.x_range {
            return r;
        }
        let (lo, hi) = self
            .panels
            .iter()
            .flat_map(|p| &p.series)
            .flat_map(|s| s.xs.iter().zip(&s.ys))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (x, _)| {
                (lo.min(*x), hi.max(*x))
            });
        widen(lo, hi)
    }

    fn y_range_of(&self, panel: &Panel, (x0, x1): (f64, f64)) -> (f64, f64) {
        if let Some(r) = panel.y_range {
            return r;
        }
        let (lo, hi) = panel
            .series
            .iter()
            .flat_map(|s| s.xs.iter().zip(&s.ys))
            .filter(|(x, y)| x.is_finite() && y.is_finite() && **x >= x0 && **x <= x1)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (_, y)| {
                (lo.min(*y), hi.max(*y))
            });
        let (lo, hi) = widen(lo, hi);
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    }
}

/// A non-empty range: an empty or one-point extent widened around its value.
fn widen(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi > lo {
        return (lo, hi);
    }
    let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
    (lo - half, hi + half)
}

impl Figure for LinePlot {
    fn size_px(&self) -> (u32, u32) {
        let n = self.panels.len() as u32;
        let top = if self.title.is_some() { 40 } else { 10 };
        (
            self.width_px,
            self.height_px
                .unwrap_or(top + 20 + n * DEFAULT_PANEL_HEIGHT),
        )
    }

    fn validate(&self) -> Result<(), PlotError> {
        for panel in &self.panels {
            for s in &panel.series {
                if s.xs.len() != s.ys.len() {
                    return Err(PlotError::invalid(
                        format!("series \"{}\" ys", s.name),
                        s.ys.len(),
                        format!("has {} values for {} x values", s.ys.len(), s.xs.len()),
                    ));
                }
            }
        }
        for (name, range) in std::iter::once(("x_range", self.x_range))
            .chain(self.panels.iter().map(|p| ("y_range", p.y_range)))
        {
            if let Some((a, b)) = range {
                if !(a.is_finite() && b.is_finite() && b > a) {
                    return Err(PlotError::invalid(
                        name,
                        format!("{a}..{b}"),
                        "must be finite with max > min",
                    ));
                }
            }
        }
        let (w, h) = self.size_px();
        let per_panel = h as f64 / self.panels.len() as f64;
        if w < 300 || per_panel < 80.0 {
            return Err(PlotError::invalid(
                "size",
                format!("{w}×{h} px"),
                "need at least 300 px of width and 80 px per panel",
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
        let names: Vec<&str> = self
            .panels
            .iter()
            .flat_map(|p| p.series.iter().map(|s| s.name.as_str()))
            .chain(self.panels.iter().map(|p| p.y_label.as_str()))
            .collect();
        let legend_px = if self.panels.iter().all(|p| p.series.is_empty()) {
            20
        } else {
            canvas::legend_width(&names).min(self.width_px / 3)
        };
        let (plots, legend) = body.split_horizontally(self.width_px - legend_px);
        let (x0, x1) = self.drawn_x_range();
        let areas = plots.split_evenly((self.panels.len(), 1));
        let mut legend_entries = Vec::new();
        let last = self.panels.len() - 1;
        for (index, (panel, area)) in self.panels.iter().zip(&areas).enumerate() {
            let (y0, y1) = self.y_range_of(panel, (x0, x1));
            let mut chart = ChartBuilder::on(area)
                .margin_top(if index == 0 && !self.markers.is_empty() {
                    18
                } else {
                    6
                })
                .margin_right(16)
                .margin_left(12)
                .x_label_area_size(if index == last { 48 } else { 26 })
                .y_label_area_size(92)
                .build_cartesian_2d(x0..x1, y0..y1)
                .map_err(PlotError::draw)?;
            let tick_font = (style::FONT, style::TICK_SIZE)
                .into_font()
                .color(&style::TEXT);
            let label_font = (style::FONT, style::LABEL_SIZE)
                .into_font()
                .color(&style::TEXT);
            chart
                .configure_mesh()
                .x_labels(9)
                .y_labels(6)
                .x_label_formatter(&|v| canvas::tick_label(*v))
                .y_label_formatter(&|v| canvas::tick_label(*v))
                .x_desc(if index == last {
                    self.x_label.as_str()
                } else {
                    ""
                })
                .y_desc(panel.y_label.as_str())
                .label_style(tick_font)
                .axis_desc_style(label_font)
                .bold_line_style(style::GRID)
                .light_line_style(TRANSPARENT)
                .draw()
                .map_err(PlotError::draw)?;
            if y0 < 0.0 && y1 > 0.0 {
                chart
                    .draw_series(LineSeries::new(
                        [(x0, 0.0), (x1, 0.0)],
                        style::MARKER.mix(0.5),
                    ))
                    .map_err(PlotError::draw)?;
            }
            for marker in &self.markers {
                if marker.x < x0 || marker.x > x1 {
                    continue;
                }
                chart
                    .draw_series(DashedLineSeries::new(
                        [(marker.x, y0), (marker.x, y1)],
                        5,
                        4,
                        style::MARKER.stroke_width(1),
                    ))
                    .map_err(PlotError::draw)?;
                if index == 0 && !marker.label.is_empty() {
                    let (px, py) = chart.backend_coord(&(marker.x, y1));
                    root.draw(&Text::new(
                        marker.label.clone(),
                        (px - 4, py - 16),
                        (style::FONT, 11.0).into_font().color(&style::MARKER),
                    ))
                    .map_err(PlotError::draw)?;
                }
            }
            if self.panels.len() > 1 && !panel.series.is_empty() {
                legend_entries.push((None, panel.y_label.clone(), LineStyle::Solid));
            }
            let columns = (self.width_px as usize).max(100);
            for (k, s) in panel.series.iter().enumerate() {
                let colour = s.colour.unwrap_or_else(|| style::colour(k));
                let stroke = colour.stroke_width(2);
                for run in finite_runs(&s.xs, &s.ys) {
                    let points = min_max_per_column(&run, x0, x1, columns);
                    match s.style {
                        LineStyle::Solid => chart
                            .draw_series(LineSeries::new(points, stroke))
                            .map(|_| ()),
                        LineStyle::Dashed => chart
                            .draw_series(DashedLineSeries::new(points, 8, 5, stroke))
                            .map(|_| ()),
                        LineStyle::Dotted => chart
                            .draw_series(DashedLineSeries::new(points, 2, 4, stroke))
                            .map(|_| ()),
                    }
                    .map_err(PlotError::draw)?;
                }
                legend_entries.push((Some(colour), s.name.clone(), s.style));
            }
        }
        canvas::draw_legend(&legend, &legend_entries, 22)
    }
}
