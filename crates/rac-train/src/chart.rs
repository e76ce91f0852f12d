//! Line charts with plotters (PNG, or SVG when the path ends in `.svg`): titled panels, labelled
//! axes, legends, optional log axes, optional shaded bands (mean +- std).

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::prelude::*;

/// One curve of a panel.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
    pub dashed: bool,
    /// A shaded band `(x, low, high)` in the curve's colour (empty: none).
    pub band: Vec<(f64, f64, f64)>,
}

/// One chart: a title, axis labels, log axes if asked, and its curves.
pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_log: bool,
    pub y_log: bool,
    pub series: Vec<Series>,
}

/// Draws `panels` on a grid of `cols` columns into a PNG at `path`, under a figure `title`.
/// Log axes are drawn as linear axes over `log10` of the data, labelled `1e<k>`.
pub fn draw(path: &Path, title: &str, panels: &[Panel], cols: usize) -> Result<()> {
    let cols = cols.max(1).min(panels.len().max(1));
    let rows = panels.len().div_ceil(cols);
    let size = (520 * cols as u32, 400 * rows as u32 + 40);
    if path.extension().is_some_and(|e| e == "svg") {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw_on(root, path, title, panels, (rows, cols))
    } else {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        draw_on(root, path, title, panels, (rows, cols))
    }
}

fn draw_on<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    path: &Path,
    title: &str,
    panels: &[Panel],
    (rows, cols): (usize, usize),
) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("plotting {}: {e}", path.display());
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 26))
        .map_err(|e| err(&e))?;
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(areas) {
        draw_panel(panel, &area).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

fn transform(v: f64, log: bool) -> Option<f64> {
    match log {
        true if v > 0.0 => Some(v.log10()),
        true => None,
        false if v.is_finite() => Some(v),
        false => None,
    }
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9);
    (lo - pad, hi + pad)
}

fn draw_panel<'a, DB: DrawingBackend + 'a>(
    panel: &Panel,
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let curves: Vec<Vec<(f64, f64)>> = panel
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter_map(|&(x, y)| {
                    Some((transform(x, panel.x_log)?, transform(y, panel.y_log)?))
                })
                .collect()
        })
        .collect();
    let bands: Vec<Vec<(f64, f64, f64)>> = panel
        .series
        .iter()
        .map(|s| {
            s.band
                .iter()
                .filter_map(|&(x, lo, hi)| {
                    Some((
                        transform(x, panel.x_log)?,
                        transform(lo, panel.y_log)?,
                        transform(hi, panel.y_log)?,
                    ))
                })
                .collect()
        })
        .collect();
    let band_points = bands
        .iter()
        .flatten()
        .flat_map(|&(x, lo, hi)| [(x, lo), (x, hi)]);
    let all = || curves.iter().flatten().copied().chain(band_points.clone());
    let (x0, x1) = bounds(all().map(|p| p.0));
    let (y0, y1) = bounds(all().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let fmt = |log: bool| {
        move |v: &f64| {
            if log {
                format!("1e{v:.1}")
            } else {
                tick(*v)
            }
        }
    };
    chart
        .configure_mesh()
        .x_desc(&panel.x_label)
        .y_desc(&panel.y_label)
        .x_label_formatter(&fmt(panel.x_log))
        .y_label_formatter(&fmt(panel.y_log))
        .draw()?;
    for (i, band) in bands.iter().enumerate().filter(|(_, b)| !b.is_empty()) {
        let outline: Vec<(f64, f64)> = band
            .iter()
            .map(|&(x, _, hi)| (x, hi))
            .chain(band.iter().rev().map(|&(x, lo, _)| (x, lo)))
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            outline,
            Palette99::pick(i).mix(0.2).filled(),
        )))?;
    }
    for (i, (series, points)) in panel.series.iter().zip(curves).enumerate() {
        let color = Palette99::pick(i).to_rgba();
        let style = ShapeStyle::from(color).stroke_width(2);
        let drawn = if series.dashed {
            chart.draw_series(DashedLineSeries::new(points, 6, 4, style))?
        } else {
            chart.draw_series(LineSeries::new(points, style))?
        };
        drawn
            .label(series.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .draw()?;
    Ok(())
}

/// A short tick label: `20k` for 20000, `250` for 250.0, `0.25` for 0.25.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a >= 1e4 {
        let k = format!("{:.1}", v / 1000.0);
        format!("{}k", k.trim_end_matches(".0"))
    } else if a >= 10.0 || a == 0.0 {
        format!("{v:.0}")
    } else if a >= 0.1 {
        format!("{v:.2}")
    } else {
        format!("{v:.3}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn tick_labels_are_short() {
        let t: Vec<String> = [20000.0, 12500.0, 250.0, 0.0, 0.25, 0.012, -1500.0]
            .iter()
            .map(|&v| super::tick(v))
            .collect();
        assert_eq!(t, ["20k", "12.5k", "250", "0", "0.25", "0.012", "-1500"]);
    }
}
