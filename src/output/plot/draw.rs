//! The drawing helpers every figure shares: the file backend, the font, the
//! palette and line styles, a chart of lines, and a legend kept outside the
//! curves.

use super::super::output_error;
use crate::error::Result;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::{register_font, FontStyle};
use std::path::Path;
use std::sync::OnceLock;

pub(super) const FONT: &str = "sans-serif";
/// px, a figure of one chart.
pub(super) const SIZE: (u32, u32) = (1000, 700);
/// px, a figure of stacked charts.
pub(super) const TALL: (u32, u32) = (1000, 900);
/// px, width of the legend strip right of a chart.
pub(super) const LEGEND_WIDTH: u32 = 260;

pub(super) type DrawResult = std::result::Result<(), String>;

/// A chart with f64 axes.
pub(super) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

pub(super) fn e2s<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Registers the embedded font once per process.
fn ensure_font() -> std::result::Result<(), String> {
    static REGISTERED: OnceLock<std::result::Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            register_font(FONT, FontStyle::Normal, dejavu::sans::regular())
                .map_err(|_| "the embedded DejaVu font does not load".to_string())
        })
        .clone()
}

/// A figure that can draw itself on any plotters backend.
pub(super) trait Figure {
    fn size(&self) -> (u32, u32) {
        SIZE
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult;
}

/// Draws `fig` to `path`, PNG or SVG by extension.
pub(super) fn render(path: &Path, fig: &impl Figure) -> Result<()> {
    ensure_font().map_err(|e| output_error(path, e))?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    let size = fig.size();
    // Drawn under a hidden name with the same extension (the backend picks
    // the format by it) and renamed into place: a failure (a full disk)
    // leaves no truncated plot under the final name.
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let tmp = path.with_file_name(format!(".{name}.partial.{ext}"));
    let drawn = match ext.as_str() {
        "png" => {
            let root = BitMapBackend::new(&tmp, size).into_drawing_area();
            fig.draw(&root).and_then(|()| root.present().map_err(e2s))
        }
        "svg" => {
            let root = SVGBackend::new(&tmp, size).into_drawing_area();
            fig.draw(&root).and_then(|()| root.present().map_err(e2s))
        }
        _ => return Err(output_error(path, "plot files must end in .png or .svg")),
    };
    drawn
        .and_then(|()| std::fs::rename(&tmp, path).map_err(|e| e.to_string()))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            output_error(path, format!("cannot draw: {e}"))
        })
}

/// Least and largest finite value, widened by 5 % (or to ±1 around a
/// constant), so every line stays inside the frame.
pub(super) fn bounds(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let pad = 0.1 * lo.abs().max(1e-3);
        return (lo - pad, hi + pad);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

/// First and last finite value of `x` (a time or position axis drawn end to
/// end), or [`bounds`] of it when they do not make a range.
pub(super) fn end_to_end(x: &[f64]) -> (f64, f64) {
    let first = x.iter().copied().find(|v| v.is_finite());
    let last = x.iter().copied().rev().find(|v| v.is_finite());
    match (first, last) {
        (Some(a), Some(b)) if b > a => (a, b),
        _ => bounds(x.iter().copied()),
    }
}

/// The `i`-th colour of a palette that stays apart in print and for
/// red-green colour blindness (Okabe & Ito 2008, with black last).
pub(super) fn colour(i: usize) -> RGBColor {
    const COLOURS: [RGBColor; 7] = [
        RGBColor(0, 114, 178),
        RGBColor(213, 94, 0),
        RGBColor(0, 158, 115),
        RGBColor(204, 121, 167),
        RGBColor(230, 159, 0),
        RGBColor(86, 180, 233),
        RGBColor(0, 0, 0),
    ];
    COLOURS[i % COLOURS.len()]
}

/// The stroke of a line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Dash {
    Solid,
    Long,
    Short,
    Dotted,
}

impl Dash {
    /// The `i`-th style: series told apart by colour are told apart by
    /// their stroke too, in grey print.
    pub(super) fn nth(i: usize) -> Dash {
        [Dash::Solid, Dash::Long, Dash::Short, Dash::Dotted][i % 4]
    }

    /// px, (dash, gap); `None` for a solid line.
    fn pattern(self) -> Option<(i32, i32)> {
        match self {
            Dash::Solid => None,
            Dash::Long => Some((12, 6)),
            Dash::Short => Some((5, 4)),
            Dash::Dotted => Some((2, 4)),
        }
    }
}

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Stroke {
    pub colour: RGBColor,
    /// 0: opaque, up to 1: invisible.
    pub fade: f64,
    pub dash: Dash,
    /// px.
    pub width: u32,
}

impl Stroke {
    /// The `i`-th series' stroke: its own colour and dash, 2 px.
    pub(super) fn nth(i: usize) -> Self {
        Stroke {
            colour: colour(i),
            fade: 0.0,
            dash: Dash::nth(i),
            width: 2,
        }
    }

    /// A solid stroke of `colour`, `width` px.
    pub(super) fn solid(colour: RGBColor, width: u32) -> Self {
        Stroke {
            colour,
            fade: 0.0,
            dash: Dash::Solid,
            width,
        }
    }

    pub(super) fn dashed(self, dash: Dash) -> Self {
        Stroke { dash, ..self }
    }

    pub(super) fn faded(self, fade: f64) -> Self {
        Stroke { fade, ..self }
    }

    fn style(self) -> ShapeStyle {
        self.colour.mix(1.0 - self.fade).stroke_width(self.width)
    }
}

/// One line of a chart; labelled lines appear in the legend.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Line {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub stroke: Stroke,
}

/// The finite (x, y) pairs of two series.
pub(super) fn points(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(&a, &b)| (a, b))
        .collect()
}

/// The runs of consecutive `points` inside the box `x` × `y`: a line cut
/// where it leaves the frame (plotters does not clip).
pub(super) fn clip(points: &[(f64, f64)], x: (f64, f64), y: (f64, f64)) -> Vec<Vec<(f64, f64)>> {
    let inside = |p: &(f64, f64)| p.0 >= x.0 && p.0 <= x.1 && p.1 >= y.0 && p.1 <= y.1;
    points
        .split(|p| !inside(p))
        .filter(|run| run.len() > 1)
        .map(<[(f64, f64)]>::to_vec)
        .collect()
}

/// `title: what`, or `what` alone without a title.
pub(super) fn caption(title: &str, what: &str) -> String {
    if title.is_empty() {
        what.to_string()
    } else {
        format!("{title}: {what}")
    }
}

/// Draws `points` with `stroke` on `c`.
pub(super) fn draw_line<DB: DrawingBackend>(
    c: &mut Chart<DB>,
    points: &[(f64, f64)],
    stroke: Stroke,
) -> DrawResult {
    let style = stroke.style();
    match stroke.dash.pattern() {
        None => c
            .draw_series(LineSeries::new(points.iter().copied(), style))
            .map(drop),
        Some((dash, gap)) => c
            .draw_series(DashedLineSeries::new(
                points.iter().copied(),
                dash,
                gap,
                style,
            ))
            .map(drop),
    }
    .map_err(e2s)
}

/// The frame of a chart: title, axis descriptions and ranges.
pub(super) struct Frame<'a> {
    pub title: &'a str,
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    pub x: (f64, f64),
    pub y: (f64, f64),
}

/// Builds the chart of `frame` on `area` with its mesh, a zero line when 0
/// lies inside the y range, and the shaded x intervals.
pub(super) fn frame<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    f: &Frame,
    shaded: &[(f64, f64)],
) -> std::result::Result<Chart<'a, DB>, String> {
    let mut c = ChartBuilder::on(area)
        .caption(f.title, (FONT, 20))
        .margin(14)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(f.x.0..f.x.1, f.y.0..f.y.1)
        .map_err(e2s)?;
    c.configure_mesh()
        .x_desc(f.x_desc)
        .y_desc(f.y_desc)
        .label_style((FONT, 15))
        .axis_desc_style((FONT, 17))
        .light_line_style(RGBColor(238, 238, 238))
        .bold_line_style(RGBColor(215, 215, 215))
        .draw()
        .map_err(e2s)?;
    let shade = RGBColor(213, 94, 0).mix(0.15).filled();
    c.draw_series(
        shaded
            .iter()
            .map(|&(a, b)| Rectangle::new([(a, f.y.0), (b, f.y.1)], shade)),
    )
    .map_err(e2s)?;
    if f.y.0 < 0.0 && f.y.1 > 0.0 {
        c.draw_series(LineSeries::new(
            [(f.x.0, 0.0), (f.x.1, 0.0)],
            BLACK.mix(0.7),
        ))
        .map_err(e2s)?;
    }
    Ok(c)
}

/// Draws a chart of `lines` on `area` (see [`frame`]).
pub(super) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    f: &Frame,
    lines: &[Line],
    shaded: &[(f64, f64)],
) -> std::result::Result<Chart<'a, DB>, String> {
    let mut c = frame(area, f, shaded)?;
    for l in lines {
        draw_line(&mut c, &l.points, l.stroke)?;
    }
    Ok(c)
}

/// One row of a legend.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Entry {
    pub label: String,
    pub stroke: Stroke,
    /// A dot instead of a line sample (a marker).
    pub dot: bool,
}

impl Entry {
    pub(super) fn line(label: impl Into<String>, stroke: Stroke) -> Self {
        Entry {
            label: label.into(),
            stroke,
            dot: false,
        }
    }

    pub(super) fn dot(label: impl Into<String>, colour: RGBColor) -> Self {
        Entry {
            label: label.into(),
            stroke: Stroke::solid(colour, 2),
            dot: true,
        }
    }
}

/// The legend entries of the labelled `lines`.
pub(super) fn entries(lines: &[Line]) -> Vec<Entry> {
    lines
        .iter()
        .filter(|l| !l.label.is_empty())
        .map(|l| Entry::line(l.label.clone(), l.stroke))
        .collect()
}

/// Splits `area` into a chart area and a strip of [`LEGEND_WIDTH`] on its
/// right, where it draws `entries` top down (a legend never hides a curve);
/// no strip without entries.
pub(super) fn beside_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> std::result::Result<DrawingArea<DB, Shift>, String> {
    if entries.is_empty() {
        return Ok(area.clone());
    }
    let (w, _) = area.dim_in_pixel();
    let (chart, strip) = area.split_horizontally(w.saturating_sub(LEGEND_WIDTH));
    legend(&strip, entries)?;
    Ok(chart)
}

/// Draws `entries` top down on `strip`, 60 px below its top (level with a
/// chart's plotting area).
pub(super) fn legend<DB: DrawingBackend>(
    strip: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> DrawResult {
    const ROW: i32 = 24;
    let font = (FONT, 15).into_font();
    for (k, e) in entries.iter().enumerate() {
        let y = 60 + ROW * k as i32;
        let style = Stroke {
            width: e.stroke.width.max(2),
            ..e.stroke
        }
        .style();
        if e.dot {
            strip
                .draw(&Circle::new((16, y), 5, style.filled()))
                .map_err(e2s)?;
        } else {
            let sample = vec![(2, y), (32, y)];
            match e.stroke.dash.pattern() {
                None => strip.draw(&PathElement::new(sample, style)),
                Some((dash, gap)) => strip.draw(&DashedPathElement::new(sample, dash, gap, style)),
            }
            .map_err(e2s)?;
        }
        strip
            .draw(&Text::new(
                e.label.clone(),
                (40, y - 8),
                font.clone().color(&BLACK),
            ))
            .map_err(e2s)?;
    }
    Ok(())
}

/// One chart of a stacked figure.
pub(super) struct Panel {
    pub title: String,
    pub x_desc: String,
    pub y_desc: String,
    pub x: (f64, f64),
    pub y: (f64, f64),
    /// Drawn in this order, the last on top.
    pub lines: Vec<Line>,
    /// Beside the chart, top down.
    pub legend: Vec<Entry>,
}

impl Panel {
    /// A panel whose legend lists its labelled `lines` in their order.
    pub(super) fn new(title: String, desc: (&str, &str), ranges: Ranges, lines: Vec<Line>) -> Self {
        Panel {
            title,
            x_desc: desc.0.to_string(),
            y_desc: desc.1.to_string(),
            x: ranges.0,
            y: ranges.1,
            legend: entries(&lines),
            lines,
        }
    }
}

/// Draws `panels` top to bottom on a white `root`, each with its legend on
/// its right.
pub(super) fn stacked<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    panels: &[Panel],
) -> DrawResult {
    root.fill(&WHITE).map_err(e2s)?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    for (area, p) in areas.iter().zip(panels) {
        let inner = beside_legend(area, &p.legend)?;
        let f = Frame {
            title: &p.title,
            x_desc: &p.x_desc,
            y_desc: &p.y_desc,
            x: p.x,
            y: p.y,
        };
        chart(&inner, &f, &p.lines, &[])?;
    }
    Ok(())
}

/// The x and y ranges of a chart.
pub(super) type Ranges = ((f64, f64), (f64, f64));

/// Ranges around `(x, y)` extents that make a metre as long on both axes of
/// a chart built on `area` with [`frame`]'s layout and `title`.
pub(super) fn equal_axes<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    x: (f64, f64),
    y: (f64, f64),
) -> std::result::Result<Ranges, String> {
    // The plotting area's pixels do not depend on the ranges: measure them
    // on a throw-away build (its caption is painted over), then widen one
    // range.
    let (w, h) = {
        let c = ChartBuilder::on(area)
            .caption(title, (FONT, 20))
            .margin(14)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(e2s)?;
        let (w, h) = c.plotting_area().dim_in_pixel();
        (f64::from(w.max(1)), f64::from(h.max(1)))
    };
    area.fill(&WHITE).map_err(e2s)?;
    let scale = ((x.1 - x.0) / w).max((y.1 - y.0) / h);
    let (cx, cy) = (0.5 * (x.0 + x.1), 0.5 * (y.0 + y.1));
    Ok((
        (cx - 0.5 * scale * w, cx + 0.5 * scale * w),
        (cy - 0.5 * scale * h, cy + 0.5 * scale * h),
    ))
}
