//! Line charts with plotters (PNG, or SVG when the path ends in `.svg`): titled panels, labelled
//! axes, a legend beside each panel (never over its curves), optional log axes, optional shaded
//! bands (mean +- std). A curve of one point (a run that stopped after its first evaluation) is
//! drawn as a dot.

use std::path::Path;

use anyhow::{anyhow, Result};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One curve of a panel.
pub struct Series {
    /// Legend name. Its part before any ` (` picks the colour, the same in every panel of a
    /// figure: `cos (3 seeds)` and `cos (5 seeds)` are one colour ([`colour_key`]).
    pub name: String,
    /// The points `(x, y)`.
    pub points: Vec<(f64, f64)>,
    /// Drawn dashed.
    pub dashed: bool,
    /// A shaded band `(x, low, high)` in the curve's colour (empty: none).
    pub band: Vec<(f64, f64, f64)>,
}

/// One chart: a title, axis labels, log axes if asked, and its curves.
pub struct Panel {
    /// Panel title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Logarithmic x axis.
    pub x_log: bool,
    /// Logarithmic y axis.
    pub y_log: bool,
    /// The curves.
    pub series: Vec<Series>,
}

/// Width in pixels of a panel's plot, and of the legend column to its right.
const PLOT_W: u32 = 520;
const LEGEND_W: u32 = 230;

/// Draws `panels` on a grid of `cols` columns into a PNG at `path`, under a figure `title`.
/// Log axes are drawn as linear axes over `log10` of the data, labelled with the values. A
/// curve's colour follows its name, so the same name has the same colour in every panel.
pub fn draw(path: &Path, title: &str, panels: &[Panel], cols: usize) -> Result<()> {
    let cols = cols.max(1).min(panels.len().max(1));
    let rows = panels.len().div_ceil(cols);
    let size = ((PLOT_W + LEGEND_W) * cols as u32, 400 * rows as u32 + 40);
    if path.extension().is_some_and(|e| e == "svg") {
        let root = SVGBackend::new(path, size).into_drawing_area();
        draw_on(root, path, title, panels, (rows, cols))
    } else {
        let mut pixels = vec![0u8; 3 * size.0 as usize * size.1 as usize];
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        draw_on(root, path, title, panels, (rows, cols))?;
        write_png(path, size, &pixels)
    }
}

/// `pixels` (8-bit RGB, row-major, `width x height`) as a PNG at `path`, with adaptive filters
/// and high compression: the figures are committed, and plotters' own PNG encoder writes them
/// about 2.5 times as large.
fn write_png(path: &Path, (width, height): (u32, u32), pixels: &[u8]) -> Result<()> {
    let err = |e: &dyn std::fmt::Display| anyhow!("writing {}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::High);
    encoder.set_filter(png::Filter::Adaptive);
    let mut writer = encoder.write_header().map_err(|e| err(&e))?;
    writer.write_image_data(pixels).map_err(|e| err(&e))?;
    writer.finish().map_err(|e| err(&e))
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
    let names = series_names(panels);
    let color = |name: &str| {
        let key = colour_key(name);
        names.iter().position(|n| *n == key).unwrap_or(0)
    };
    let areas = root.split_evenly((rows, cols));
    for (panel, area) in panels.iter().zip(areas) {
        let (plot, legend) = area.split_horizontally(PLOT_W);
        draw_panel(panel, &plot, &color).map_err(|e| err(&e))?;
        draw_legend(&panel.series, &legend, &color).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// Every curve name in `panels`, once, in order of first appearance: a name's index is its
/// colour in every panel.
/// The colour keys of a figure's curves ([`colour_key`]), in order of first appearance: a
/// curve's colour is its key's index.
fn series_names(panels: &[Panel]) -> Vec<&str> {
    let mut names: Vec<&str> = Vec::new();
    for s in panels.iter().flat_map(|p| &p.series) {
        if !names.contains(&colour_key(&s.name)) {
            names.push(colour_key(&s.name));
        }
    }
    names
}

/// What picks a curve's colour: its name up to the first ` (` (a seed count or a note in
/// brackets does not change it).
pub fn colour_key(name: &str) -> &str {
    name.split(" (").next().unwrap_or(name)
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

/// The largest font size, 18 px down to 10, at which `title` fits the width of `area` (a
/// longer title is drawn at 10 px).
fn caption_size<DB: DrawingBackend>(
    title: &str,
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> u32 {
    let width = area.dim_in_pixel().0;
    (10..=18)
        .rev()
        .find(|&px| {
            let font = ("sans-serif", px).into_text_style(area);
            area.estimate_text_size(title, &font)
                .is_ok_and(|(w, _)| w + 20 <= width)
        })
        .unwrap_or(10)
}

/// A panel's curves and bands in plot coordinates (log axes as log10), points that cannot be
/// drawn (a log of a value <= 0, a non-finite one) left out.
#[allow(clippy::type_complexity)]
fn plot_points(panel: &Panel) -> (Vec<Vec<(f64, f64)>>, Vec<Vec<(f64, f64, f64)>>) {
    let (xl, yl) = (panel.x_log, panel.y_log);
    let curves = panel
        .series
        .iter()
        .map(|s| {
            s.points
                .iter()
                .filter_map(|&(x, y)| Some((transform(x, xl)?, transform(y, yl)?)))
                .collect()
        })
        .collect();
    let bands = panel
        .series
        .iter()
        .map(|s| {
            s.band
                .iter()
                .filter_map(|&(x, lo, hi)| {
                    Some((transform(x, xl)?, transform(lo, yl)?, transform(hi, yl)?))
                })
                .collect()
        })
        .collect();
    (curves, bands)
}

fn draw_panel<'a, DB: DrawingBackend + 'a>(
    panel: &Panel,
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    color_of: &dyn Fn(&str) -> usize,
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let (curves, bands) = plot_points(panel);
    let band_points = bands
        .iter()
        .flatten()
        .flat_map(|&(x, lo, hi)| [(x, lo), (x, hi)]);
    let all = || curves.iter().flatten().copied().chain(band_points.clone());
    let (x0, x1) = bounds(all().map(|p| p.0));
    let (y0, y1) = bounds(all().map(|p| p.1));
    let mut chart = ChartBuilder::on(area)
        .caption(
            &panel.title,
            ("sans-serif", caption_size(&panel.title, area)),
        )
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let fmt = |log: bool| {
        move |v: &f64| {
            if log {
                log_tick(*v)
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
        .x_labels(label_count(panel.x_log, x0, x1))
        .y_labels(label_count(panel.y_log, y0, y1))
        .draw()?;
    for (series, band) in panel
        .series
        .iter()
        .zip(&bands)
        .filter(|(_, b)| !b.is_empty())
    {
        let outline: Vec<(f64, f64)> = band
            .iter()
            .map(|&(x, _, hi)| (x, hi))
            .chain(band.iter().rev().map(|&(x, lo, _)| (x, lo)))
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            outline,
            Palette99::pick(color_of(&series.name)).mix(0.2).filled(),
        )))?;
    }
    for (series, points) in panel.series.iter().zip(curves) {
        let color = Palette99::pick(color_of(&series.name)).to_rgba();
        let style = ShapeStyle::from(color).stroke_width(2);
        if let [point] = points[..] {
            chart.draw_series(std::iter::once(Circle::new(point, 4, color.filled())))?;
        } else if series.dashed {
            chart.draw_series(DashedLineSeries::new(points, 6, 4, style))?;
        } else {
            chart.draw_series(LineSeries::new(points, style))?;
        }
    }
    Ok(())
}

/// The legend of a panel, in its own column: a line in each curve's colour (dashed if the
/// curve is) and its name, one row per curve, from the top.
fn draw_legend<'a, DB: DrawingBackend + 'a>(
    series: &[Series],
    area: &'a DrawingArea<DB, plotters::coord::Shift>,
    color_of: &dyn Fn(&str) -> usize,
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    const TOP: i32 = 40;
    const ROW: i32 = 18;
    for (i, s) in series.iter().enumerate() {
        let y = TOP + ROW * i as i32;
        let style = ShapeStyle::from(Palette99::pick(color_of(&s.name)).to_rgba()).stroke_width(2);
        if s.dashed {
            area.draw(&PathElement::new(vec![(4, y), (10, y)], style))?;
            area.draw(&PathElement::new(vec![(16, y), (22, y)], style))?;
        } else {
            area.draw(&PathElement::new(vec![(4, y), (22, y)], style))?;
        }
        let font = ("sans-serif", 12).into_font().color(&BLACK);
        let font = font.pos(Pos::new(HPos::Left, VPos::Center));
        area.draw(&Text::new(s.name.clone(), (28, y), font))?;
    }
    Ok(())
}

/// How many ticks an axis asks for: on a log axis about one per decade (0.01, 0.1, 1, not
/// 0.0158, 0.0251, ...), else plotters' default of 10.
fn label_count(log: bool, lo: f64, hi: f64) -> usize {
    match log {
        true => ((hi - lo).floor() as usize + 1).max(2),
        false => 10,
    }
}

/// A tick of a log axis at `log10(x) = v`, written as `x` with 3 significant digits (0.01,
/// 0.0158, 1, 25.1).
fn log_tick(v: f64) -> String {
    let x = 10f64.powf(v);
    let decimals = (2 - x.log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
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
    use plotters::prelude::*;

    #[test]
    fn a_panel_title_shrinks_to_fit_its_plot() {
        let mut pixels = vec![0u8; 520 * 100 * 3];
        let area = BitMapBackend::with_buffer(&mut pixels, (520, 100)).into_drawing_area();
        let width = |title: &str, px: u32| {
            let style = ("sans-serif", px).into_text_style(&area);
            area.estimate_text_size(title, &style).unwrap().0
        };
        assert_eq!(super::caption_size("Hopper-v5", &area), 18);
        let long = "MinAtar/Breakout (mean over seeds; shaded: 95% bootstrap CI of the mean)";
        assert!(width(long, 18) > 520, "the long title overflows at 18 px");
        let px = super::caption_size(long, &area);
        assert!(px < 18 && width(long, px) + 20 <= 520, "{px} px");
    }

    /// The PNG the figures are written as decodes to the pixels drawn (lossless, 8-bit RGB).
    #[test]
    fn a_written_png_holds_exactly_the_drawn_pixels() {
        let (w, h) = (64u32, 48u32);
        let pixels: Vec<u8> = (0..w * h * 3).map(|i| (i * 7 % 251) as u8).collect();
        let dir = crate::scratch::Scratch::new("chart-png");
        let path = dir.join("t.png");
        super::write_png(&path, (w, h), &pixels).unwrap();
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let mut reader = decoder.read_info().unwrap();
        let mut back = vec![0u8; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut back).unwrap();
        assert_eq!((info.width, info.height), (w, h));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(&back[..info.buffer_size()], &pixels[..]);
    }

    #[test]
    fn tick_labels_are_short() {
        let t: Vec<String> = [20000.0, 12500.0, 250.0, 0.0, 0.25, 0.012, -1500.0]
            .iter()
            .map(|&v| super::tick(v))
            .collect();
        assert_eq!(t, ["20k", "12.5k", "250", "0", "0.25", "0.012", "-1500"]);
    }

    #[test]
    fn a_name_keeps_its_colour_across_panels() {
        let series = |name: &str| super::Series {
            name: name.into(),
            points: vec![],
            dashed: false,
            band: vec![],
        };
        let panel = |names: &[&str]| super::Panel {
            title: String::new(),
            x_label: String::new(),
            y_label: String::new(),
            x_log: false,
            y_log: false,
            series: names.iter().map(|n| series(n)).collect(),
        };
        // HalfCheetah has no exp curve, Hopper has, and their seed counts differ: shannon is
        // colour 1 in both.
        let panels = [
            panel(&["cos (3 seeds)", "shannon (3 seeds)", "tsallis (3 seeds)"]),
            panel(&[
                "cos (5 seeds)",
                "exp (5 seeds)",
                "shannon (4 seeds)",
                "tsallis",
            ]),
            panel(&["tsallis bound (Thm 5)"]),
        ];
        assert_eq!(
            super::series_names(&panels),
            ["cos", "shannon", "tsallis", "exp", "tsallis bound"]
        );
    }

    #[test]
    fn log_ticks_are_the_values_not_their_exponents() {
        let t: Vec<String> = [-2.0, -1.8, -1.0, 0.0, 0.4, 1.4]
            .iter()
            .map(|&v| super::log_tick(v))
            .collect();
        assert_eq!(t, ["0.01", "0.0158", "0.1", "1", "2.51", "25.1"]);
        // lambda 0.01..1 with 5% padding: a tick per decade.
        assert_eq!(super::label_count(true, -2.1, 0.1), 3);
        assert_eq!(super::label_count(false, -2.1, 0.1), 10);
    }
}
