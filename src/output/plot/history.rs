//! Histories against time: one panel per quantity (vertical and horizontal
//! displacement of the monitors, the spans' added tension), a few series
//! each.

use super::draw::{
    bounds, caption, end_to_end, points, render, stacked, DrawResult, Figure, Line, Panel, Stroke,
    TALL,
};
use crate::error::Result;
use crate::output::TransientRecord;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The added tension of each span in a record, N: the dynamic addition h to
/// the static horizontal tension (`/transient/span_tension_h`). The one
/// place that names the field, should the file's name for it change.
pub const ADDED_TENSION: fn(&TransientRecord) -> &[Vec<f64>] = |r| &r.span_tension_h;

/// One quantity against time.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HistoryPanel {
    /// What the panel shows, e.g. `vertical displacement at the monitors`.
    pub quantity: String,
    /// The y axis with its unit.
    pub axis: String,
    /// (label, values at each time).
    pub series: Vec<(String, Vec<f64>)>,
    /// Series of this quantity left out (the panel keeps the largest).
    pub left_out: usize,
}

/// Quantities against time, one panel each.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HistoryPlot {
    pub title: String,
    /// s.
    pub time: Vec<f64>,
    pub panels: Vec<HistoryPanel>,
}

impl HistoryPlot {
    /// Series in a panel at most: more hide each other.
    pub const MOST_SERIES: usize = 4;

    /// The monitors' vertical and horizontal displacement and the spans'
    /// added tension, of span `span` (0-based) only when given; each panel
    /// keeps the [`Self::MOST_SERIES`] series of the largest peak-to-peak.
    pub fn from_record(r: &TransientRecord, span: Option<usize>) -> Self {
        let keep = |s: usize| span.is_none_or(|k| k == s);
        let monitors: Vec<_> = r.monitors.iter().filter(|m| keep(m.span)).collect();
        let component = |c: usize| -> Vec<(String, Vec<f64>)> {
            (monitors.iter())
                .map(|m| (m.label.clone(), m.displacement[c].clone()))
                .collect()
        };
        let tension = (ADDED_TENSION(r).iter().enumerate())
            .filter(|(s, _)| keep(*s))
            .map(|(s, h)| (format!("span {}", s + 1), h.clone()))
            .collect();
        HistoryPlot {
            title: r.title.clone(),
            time: r.time.clone(),
            panels: vec![
                HistoryPanel::largest(
                    "vertical displacement",
                    "vertical displacement z [m] (up +)",
                    component(2),
                ),
                HistoryPanel::largest(
                    "horizontal displacement",
                    "horizontal displacement y [m] (downwind +)",
                    component(1),
                ),
                HistoryPanel::largest(
                    "added tension h (over the static H)",
                    "added tension h [N]",
                    tension,
                ),
            ],
        }
    }
}

impl HistoryPanel {
    /// The panel of the [`HistoryPlot::MOST_SERIES`] `series` of the largest
    /// peak-to-peak, in their order.
    pub fn largest(quantity: &str, axis: &str, series: Vec<(String, Vec<f64>)>) -> Self {
        let range = |v: &[f64]| value_range(v.iter().copied());
        let mut order: Vec<usize> = (0..series.len()).collect();
        order.sort_by(|&a, &b| range(&series[b].1).total_cmp(&range(&series[a].1)));
        order.truncate(HistoryPlot::MOST_SERIES);
        order.sort_unstable();
        let left_out = series.len() - order.len();
        let mut kept: Vec<Option<(String, Vec<f64>)>> = series.into_iter().map(Some).collect();
        HistoryPanel {
            quantity: quantity.to_string(),
            axis: axis.to_string(),
            series: order.iter().filter_map(|&k| kept[k].take()).collect(),
            left_out,
        }
    }
}

impl HistoryPanel {
    /// Samples above which a series is drawn solid and thin: a dash
    /// pattern on a signal that turns within a dash only breaks it up.
    const DENSE: usize = 1500;

    /// The lines of the panel, each in its own colour (and dash while
    /// sparse).
    fn lines(&self, time: &[f64]) -> Vec<Line> {
        (self.series.iter().enumerate())
            .map(|(i, (label, v))| {
                let points = points(time, v);
                let stroke = if points.len() > Self::DENSE {
                    Stroke::solid(Stroke::nth(i).colour, 1)
                } else {
                    Stroke::nth(i)
                };
                Line {
                    label: label.clone(),
                    points,
                    stroke,
                }
            })
            .collect()
    }
}

/// Largest minus least finite value, 0 without one.
fn value_range(values: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    (hi - lo).max(0.0)
}

/// The range of a line's values.
fn spread(l: &Line) -> f64 {
    value_range(l.points.iter().map(|p| p.1))
}

impl Figure for HistoryPlot {
    fn size(&self) -> (u32, u32) {
        (
            TALL.0 + super::draw::LEGEND_WIDTH,
            300 * self.panels.len().max(1) as u32,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let t = end_to_end(&self.time);
        let panels: Vec<Panel> = (self.panels.iter())
            .map(|p| {
                let mut what = p.quantity.clone();
                if p.left_out > 0 {
                    what += &format!(
                        " ({} of {}, the largest)",
                        p.series.len(),
                        p.series.len() + p.left_out
                    );
                }
                let mut panel = Panel::new(
                    caption(&self.title, &what),
                    ("time t [s]", &p.axis),
                    (t, bounds(p.series.iter().flat_map(|s| s.1.iter().copied()))),
                    p.lines(&self.time),
                );
                // The largest first, under the others; the legend in order.
                panel.lines.sort_by(|a, b| spread(b).total_cmp(&spread(a)));
                panel
            })
            .collect();
        stacked(root, &panels)
    }
}

/// Draws a [`HistoryPlot`].
///
/// # Errors
///
/// As [`super::orbit`].
pub fn history(path: &Path, plot: &HistoryPlot) -> Result<()> {
    render(path, plot)
}
