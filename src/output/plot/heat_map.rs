//! A quantity over two swept parameters, one coloured cell per grid point
//! with its value written in it.

use super::draw::{caption, e2s, render, DrawResult, Figure, FONT, SIZE};
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// A quantity over two swept parameters: one cell per grid point, coloured
/// on a blue-to-yellow scale with a colour bar and its value written in it;
/// cells without a value (a failed case, no onset in the scan) are grey,
/// marked "–" and counted in the caption.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HeatMap {
    /// The case's title.
    pub title: String,
    /// What the colours show, with its unit.
    pub quantity: String,
    /// Axis labels with units.
    pub x_label: String,
    pub y_label: String,
    /// Grid values, ascending.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    /// Row-major over y then x: `values[iy * x.len() + ix]`.
    pub values: Vec<Option<f64>>,
}

/// A perceptually ordered blue → green → yellow scale, t in [0, 1].
fn scale_colour(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (68.0, 1.0, 84.0),
        (59.0, 82.0, 139.0),
        (33.0, 145.0, 140.0),
        (94.0, 201.0, 98.0),
        (253.0, 231.0, 37.0),
    ];
    let x = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Black text on the light end of the scale, white on the dark end.
fn text_colour(fill: RGBColor) -> RGBColor {
    let RGBColor(r, g, b) = fill;
    let luminance = 0.299 * f64::from(r) + 0.587 * f64::from(g) + 0.114 * f64::from(b);
    if luminance > 140.0 {
        BLACK
    } else {
        WHITE
    }
}

/// Decimals that write the largest magnitude `largest` with three
/// significant digits; every cell of a map gets as many, so that a value
/// far below the largest reads as the zero it nearly is.
pub fn cell_decimals(largest: f64) -> usize {
    if largest > 0.0 && largest.is_finite() {
        (2 - largest.log10().floor() as i32).clamp(0, 6) as usize
    } else {
        0
    }
}

impl HeatMap {
    /// The least and largest value, `(0, 1)` without one.
    fn range(&self) -> (f64, f64) {
        let (lo, hi) = (self.values.iter().flatten().filter(|v| v.is_finite()))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        if lo.is_finite() {
            (lo, hi.max(lo + 1e-300))
        } else {
            (0.0, 1.0)
        }
    }
}

impl Figure for HeatMap {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e2s)?;
        if self.x.is_empty()
            || self.y.is_empty()
            || self.values.len() != self.x.len() * self.y.len()
        {
            return Err("the heat map's grid and values disagree".into());
        }
        let (lo, hi) = self.range();
        let missing = self.values.iter().filter(|v| v.is_none()).count();
        let mut what = self.quantity.clone();
        if missing > 0 {
            what += &format!(" (–: {missing} without a value)");
        }
        let (main, bar) = root.split_horizontally(SIZE.0 - 170);
        // Cells drawn on their indices, one unit each (a grid need not be
        // evenly spaced), and labelled with the grid values.
        let (nx, ny) = (self.x.len(), self.y.len());
        // Grid values as the user wrote them (f64's shortest form).
        let on_grid = |v: &[f64], i: f64| {
            let k = i.round();
            if (i - k).abs() < 1e-9 && k >= 0.0 && (k as usize) < v.len() {
                v[k as usize].to_string()
            } else {
                String::new()
            }
        };
        let decimals = cell_decimals(lo.abs().max(hi.abs()));
        let fixed = move |v: f64| format!("{v:.decimals$}");
        let mut c = ChartBuilder::on(&main)
            .caption(caption(&self.title, &what), (FONT, 19))
            .margin(16)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(-0.5..nx as f64 - 0.5, -0.5..ny as f64 - 0.5)
            .map_err(e2s)?;
        c.configure_mesh()
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .x_labels(nx.min(12))
            .y_labels(ny.min(12))
            .x_label_formatter(&|i| on_grid(&self.x, *i))
            .y_label_formatter(&|i| on_grid(&self.y, *i))
            .label_style((FONT, 15))
            .axis_desc_style((FONT, 17))
            .disable_mesh()
            .draw()
            .map_err(e2s)?;
        let fills: Vec<RGBColor> = (self.values.iter())
            .map(|v| match v {
                Some(v) => scale_colour((v - lo) / (hi - lo)),
                None => RGBColor(190, 190, 190),
            })
            .collect();
        c.draw_series(fills.iter().enumerate().map(|(k, fill)| {
            let (ix, iy) = (k % nx, k / nx);
            let (x, y) = (ix as f64, iy as f64);
            Rectangle::new([(x - 0.5, y - 0.5), (x + 0.5, y + 0.5)], fill.filled())
        }))
        .map_err(e2s)?;
        // Values in the cells, when a cell is wide enough for them.
        let (cell_w, cell_h) = {
            let (w, h) = c.plotting_area().dim_in_pixel();
            (w / nx as u32, h / ny as u32)
        };
        let size = (cell_h / 3).clamp(9, 18);
        if cell_w >= 4 * size {
            c.draw_series(
                self.values
                    .iter()
                    .zip(&fills)
                    .enumerate()
                    .map(|(k, (v, fill))| {
                        let (ix, iy) = (k % nx, k / nx);
                        let text = v.map_or("–".to_string(), fixed);
                        let style = (FONT, size)
                            .into_font()
                            .color(&text_colour(*fill))
                            .pos(Pos::new(HPos::Center, VPos::Center));
                        Text::new(text, (ix as f64, iy as f64), style)
                    }),
            )
            .map_err(e2s)?;
        }
        let mut b = ChartBuilder::on(&bar)
            .margin_top(60)
            .margin_bottom(66)
            .margin_right(16)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, lo..hi)
            .map_err(e2s)?;
        b.configure_mesh()
            .disable_x_axis()
            .disable_mesh()
            .y_label_formatter(&|v| fixed(*v))
            .label_style((FONT, 14))
            .draw()
            .map_err(e2s)?;
        const STEPS: usize = 100;
        b.draw_series((0..STEPS).map(|i| {
            let (a, z) = (i as f64 / STEPS as f64, (i + 1) as f64 / STEPS as f64);
            Rectangle::new(
                [(0.0, lo + a * (hi - lo)), (1.0, lo + z * (hi - lo))],
                scale_colour(0.5 * (a + z)).filled(),
            )
        }))
        .map_err(e2s)?;
        Ok(())
    }
}

/// Draws a [`HeatMap`].
///
/// # Errors
///
/// As [`super::orbit`].
pub fn heat_map(path: &Path, plot: &HeatMap) -> Result<()> {
    render(path, plot)
}
