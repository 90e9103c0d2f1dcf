//! The stability scan (damping ratio of each mode against wind speed, with
//! each unstable mode's onset marked) and the Den Hartog chart.

use super::draw::{
    beside_legend, bounds, caption, chart, draw_line, e2s, end_to_end, frame, points, render, Dash,
    DrawResult, Entry, Figure, Frame, Line, Stroke, FONT, SIZE, TALL,
};
use crate::aero::negative_intervals;
use crate::error::Result;
use crate::output::{DenHartogData, StabilityData};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// Where a mode of a stored scan loses its damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Onset {
    /// Index of the mode in [`StabilityData::labels`].
    pub mode: usize,
    /// m/s, where its damping ratio first crosses zero downward, on the
    /// straight line between the two scanned speeds about it (the first
    /// speed when it starts negative). `gallop stability` refines the onset
    /// it prints further; the two agree to within one scan step.
    pub speed: f64,
    /// m/s, where it is damped again, if within the scan.
    pub until: Option<f64>,
}

/// Damping ratio of each mode against mean wind speed.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StabilityPlot {
    pub title: String,
    pub data: StabilityData,
}

impl StabilityPlot {
    /// The onset of each mode whose damping ratio turns negative in the
    /// scan, in mode order.
    pub fn onsets(&self) -> Vec<Onset> {
        let u = &self.data.wind_speed;
        let last = u.last().copied().unwrap_or(f64::NAN);
        (self.data.damping_ratio.iter().enumerate())
            .filter_map(|(mode, z)| {
                let first = *negative_intervals(u, z).first()?;
                Some(Onset {
                    mode,
                    speed: first.0,
                    until: (first.1 < last).then_some(first.1),
                })
            })
            .collect()
    }

    /// The half-height of the zoomed panel about ζ = 0: twice the largest
    /// |ζ| at the first scanned speed (the structural damping), or `None`
    /// when the whole range is within four times that (no zoom needed).
    pub fn zoom(&self) -> Option<f64> {
        let z = &self.data.damping_ratio;
        let start = z
            .iter()
            .filter_map(|m| m.first().copied())
            .filter(|v| v.is_finite())
            .fold(0.0, |a: f64, v| a.max(v.abs()));
        let (lo, hi) = bounds(z.iter().flatten().copied().chain([0.0]));
        let half = 2.0 * start;
        (half > 0.0 && hi - lo > 4.0 * 2.0 * half).then_some(half)
    }
}

/// The grey of the modes that stay damped.
const STABLE: RGBColor = RGBColor(170, 170, 170);

impl Figure for StabilityPlot {
    fn size(&self) -> (u32, u32) {
        let h = if self.zoom().is_some() {
            TALL.1
        } else {
            SIZE.1
        };
        (SIZE.0 + super::draw::LEGEND_WIDTH + 60, h)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e2s)?;
        let d = &self.data;
        let onsets = self.onsets();
        let unstable = |k: usize| onsets.iter().position(|o| o.mode == k);
        let lines: Vec<Line> = (d.damping_ratio.iter().enumerate())
            .map(|(k, z)| Line {
                label: String::new(),
                points: points(&d.wind_speed, z),
                stroke: match unstable(k) {
                    Some(i) => Stroke::nth(i),
                    None => Stroke::solid(STABLE, 1),
                },
            })
            .collect();
        // Stable modes under the unstable ones.
        let order: Vec<&Line> = (lines.iter().enumerate())
            .filter(|(k, _)| unstable(*k).is_none())
            .chain(
                lines
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| unstable(*k).is_some()),
            )
            .map(|(_, l)| l)
            .collect();
        let mut legend: Vec<Entry> = (onsets.iter().enumerate())
            .map(|(i, o)| {
                let until = o.until.map_or(String::new(), |u| format!(" to {u:.2}"));
                Entry::line(
                    format!("{}: {:.2}{until} m/s", d.labels[o.mode], o.speed),
                    Stroke::nth(i),
                )
            })
            .collect();
        let stable = d.damping_ratio.len() - onsets.len();
        if stable > 0 {
            legend.push(Entry::line(
                format!(
                    "{stable} mode{} always damped",
                    if stable == 1 { "" } else { "s" }
                ),
                Stroke::solid(STABLE, 1),
            ));
        }
        if !onsets.is_empty() {
            legend.push(Entry::dot("onset (ζ = 0)", BLACK));
        }
        let area = beside_legend(root, &legend)?;
        let u = end_to_end(&d.wind_speed);
        let full = bounds(d.damping_ratio.iter().flatten().copied().chain([0.0]));
        let what = if onsets.is_empty() {
            format!("damping ratio; no mode gallops up to {:.1} m/s", u.1)
        } else {
            "damping ratio (negative: the mode gallops)".to_string()
        };
        let title = caption(&self.title, &what);
        let panels = match self.zoom() {
            Some(h) => {
                let (top, bottom) = area.split_vertically(area.dim_in_pixel().1 / 2);
                vec![
                    (top, title, full),
                    (bottom, format!("near ζ = 0, zoomed to ±{h:.3}"), (-h, h)),
                ]
            }
            None => vec![(area, title, full)],
        };
        for (a, t, y) in &panels {
            let f = Frame {
                title: t,
                x_desc: "mean wind speed U [m/s]",
                y_desc: "damping ratio ζ [1]",
                x: u,
                y: *y,
            };
            let mut c = frame(a, &f, &[])?;
            for l in &order {
                for run in super::draw::clip(&l.points, u, *y) {
                    draw_line(&mut c, &run, l.stroke)?;
                }
            }
            mark_onsets(&mut c, &onsets, *y)?;
        }
        Ok(())
    }
}

/// A dotted vertical line, a dot on ζ = 0 and the speed at each onset,
/// the labels stepped down so that close onsets stay legible.
fn mark_onsets<DB: DrawingBackend>(
    c: &mut super::draw::Chart<DB>,
    onsets: &[Onset],
    y: (f64, f64),
) -> DrawResult {
    for (i, o) in onsets.iter().enumerate() {
        let stroke = Stroke::nth(i).dashed(Dash::Dotted);
        draw_line(
            c,
            &[(o.speed, y.0), (o.speed, y.1)],
            Stroke { width: 1, ..stroke },
        )?;
        c.draw_series([Circle::new((o.speed, 0.0), 5, BLACK.filled())])
            .map_err(e2s)?;
        let font = (FONT, 14).into_font().color(&Stroke::nth(i).colour);
        c.draw_series([EmptyElement::at((o.speed, y.1))
            + Text::new(format!("{:.2}", o.speed), (4, 4 + 17 * i as i32), font)])
            .map_err(e2s)?;
    }
    Ok(())
}

/// Draws a [`StabilityPlot`].
///
/// # Errors
///
/// As [`super::orbit`].
pub fn stability(path: &Path, plot: &StabilityPlot) -> Result<()> {
    render(path, plot)
}

/// The Den Hartog criterion dC_L/dα + C_D against the angle of attack, with
/// the ranges where it is negative (galloping possible) shaded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DenHartogPlot {
    pub title: String,
    pub data: DenHartogData,
}

impl DenHartogPlot {
    /// Intervals of α (degrees) where the criterion is negative, ends
    /// placed where the interpolated criterion crosses zero.
    pub fn unstable_ranges_deg(&self) -> Vec<(f64, f64)> {
        let a: Vec<f64> = self.data.alpha.iter().map(|x| x.to_degrees()).collect();
        negative_intervals(&a, &self.data.criterion)
    }
}

impl Figure for DenHartogPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e2s)?;
        let a: Vec<f64> = self.data.alpha.iter().map(|x| x.to_degrees()).collect();
        let yr = bounds(self.data.criterion.iter().copied().chain([0.0]));
        let lines = [Line {
            label: String::new(),
            points: points(&a, &self.data.criterion),
            stroke: Stroke::nth(0),
        }];
        let ranges = self.unstable_ranges_deg();
        let f = Frame {
            title: &caption(
                &self.title,
                "Den Hartog criterion (shaded: negative, galloping possible)",
            ),
            x_desc: "angle of attack α [°]",
            y_desc: "dC_L/dα + C_D [1/rad]",
            x: end_to_end(&a),
            y: yr,
        };
        let mut c = chart(root, &f, &lines, &ranges)?;
        // Each shaded range's ends at its top, inside the frame: from its
        // left edge in the left half, from its right edge in the right half.
        let middle = 0.5 * (f.x.0 + f.x.1);
        let font = (FONT, 14).into_font().color(&BLACK);
        c.draw_series(ranges.iter().map(|&(s, e)| {
            let text = format!("{s:.1}..{e:.1}°");
            if 0.5 * (s + e) < middle {
                EmptyElement::at((s, yr.1)) + Text::new(text, (3, 4), font.clone())
            } else {
                let right = font.clone().pos(Pos::new(HPos::Right, VPos::Top));
                EmptyElement::at((e, yr.1)) + Text::new(text, (-3, 4), right)
            }
        }))
        .map(drop)
        .map_err(e2s)
    }
}

/// Draws a [`DenHartogPlot`].
///
/// # Errors
///
/// As [`super::orbit`].
pub fn den_hartog(path: &Path, plot: &DenHartogPlot) -> Result<()> {
    render(path, plot)
}
