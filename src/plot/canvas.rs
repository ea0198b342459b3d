//! Where a figure is drawn: an SVG document or a PNG image, chosen by the file extension,
//! through the same drawing code (plotters' SVG and bitmap backends).

use super::error::PlotError;
use super::style;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// A figure that can draw itself on any plotters backend.
pub(crate) trait Figure {
    /// Image size in px.
    fn size_px(&self) -> (u32, u32);
    /// Checks the inputs before anything is drawn.
    fn validate(&self) -> Result<(), PlotError>;
    /// Draws on `root` (already cleared to white).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

/// The figure as an SVG document.
pub(crate) fn to_svg(figure: &impl Figure) -> Result<String, PlotError> {
    figure.validate()?;
    super::font::ensure_registered()?;
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, figure.size_px()).into_drawing_area();
        root.fill(&WHITE).map_err(PlotError::draw)?;
        figure.draw(&root)?;
        root.present().map_err(PlotError::draw)?;
    }
    Ok(text)
}

/// Writes the figure as SVG (`.svg`) or PNG (`.png`), by the extension of `path`.
pub(crate) fn write(figure: &impl Figure, path: &Path) -> Result<(), PlotError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => super::error::write_file(path, &to_svg(figure)?),
        Some("png") => {
            figure.validate()?;
            super::font::ensure_registered()?;
            super::error::write_atomically(path, |temporary| {
                let root = BitMapBackend::new(temporary, figure.size_px()).into_drawing_area();
                root.fill(&WHITE).map_err(PlotError::draw)?;
                figure.draw(&root)?;
                root.present().map_err(|e| PlotError::Io {
                    path: path.display().to_string(),
                    message: e.to_string(),
                })
            })
        }
        _ => Err(PlotError::invalid(
            "path",
            path.display(),
            "the extension must be .svg or .png",
        )),
    }
}

/// Draws a legend (colour swatch and name per entry, `None` colour: a bold header) in `area`,
/// from its top left; the area is a column of its own, so the legend never covers data.
pub(crate) fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(Option<RGBColor>, String, style::LineStyle)],
    top_px: i32,
) -> Result<(), PlotError> {
    let font = (style::FONT, style::LEGEND_SIZE)
        .into_font()
        .color(&style::TEXT);
    let line_height = (style::LEGEND_SIZE * 1.6) as i32;
    for (k, (colour, name, line)) in entries.iter().enumerate() {
        let y = top_px + k as i32 * line_height;
        match colour {
            Some(c) => {
                let stroke = c.stroke_width(3);
                match line {
                    style::LineStyle::Solid => {
                        area.draw(&PathElement::new(vec![(6, y), (30, y)], stroke))
                            .map_err(PlotError::draw)?;
                    }
                    style::LineStyle::Dashed | style::LineStyle::Dotted => {
                        for x in [6, 16, 26] {
                            area.draw(&PathElement::new(vec![(x, y), (x + 5, y)], stroke))
                                .map_err(PlotError::draw)?;
                        }
                    }
                }
                area.draw(&Text::new(
                    name.clone(),
                    (38, y - (style::LEGEND_SIZE * 0.55) as i32),
                    font.clone(),
                ))
                .map_err(PlotError::draw)?;
            }
            None => {
                area.draw(&Text::new(
                    name.clone(),
                    (6, y - (style::LEGEND_SIZE * 0.55) as i32),
                    font.clone(),
                ))
                .map_err(PlotError::draw)?;
            }
        }
    }
    Ok(())
}

/// The width a legend column needs for `names`, px (an estimate from the font size: DejaVu
/// Sans averages 0.6 em per character).
pub(crate) fn legend_width(names: &[&str]) -> u32 {
    let longest = names.iter().map(|n| n.chars().count()).max().unwrap_or(0);
    (48.0 + longest as f64 * style::LEGEND_SIZE * 0.62).ceil() as u32
}

/// A tick label: plain for 0.001 ≤ |v| < 10⁵, else in e-notation; trailing zeros dropped.
pub(crate) fn tick_label(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let text = format!("{v:.2e}");
        // 2.50e6 → 2.5e6
        return match text.split_once('e') {
            Some((m, e)) => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            None => text,
        };
    }
    let text = format!("{v:.4}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    text.to_string()
}
