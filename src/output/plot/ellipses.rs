//! The design galloping ellipses of one span in the plane across the line:
//! each rule's ellipse around the conductor's static position where the
//! rule stands (mid-span; Toye's double loop at a quarter span), the chord
//! above mid-span for scale, and the ground line when the case has one.

use super::draw::{
    beside_legend, bounds, caption, clip, draw_line, e2s, entries, equal_axes, frame, render,
    DrawResult, Entry, Figure, Frame, Line, Stroke, LEGEND_WIDTH, SIZE,
};
use crate::design::ellipses::Ellipse;
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One rule's ellipse and the static conductor position it stands at.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedEllipse {
    pub label: String,
    pub ellipse: Ellipse,
    /// m, (y, z) of the conductor's static position at the rule's station.
    pub at: [f64; 2],
}

/// One span's design ellipses, m (y downwind +, z up +).
#[derive(Debug, Clone, PartialEq)]
pub struct EllipsesPlot {
    pub title: String,
    /// 1-based.
    pub span: usize,
    pub ellipses: Vec<PlacedEllipse>,
    /// m, (y, z) of the chord at mid-span.
    pub chord: [f64; 2],
    /// m, the ground's height at mid-span, if the case has a ground.
    pub ground_z: Option<f64>,
}

/// Points round each outline an ellipse is drawn with.
const OUTLINE_POINTS: usize = 180;
/// The ground line's colour (brown) and the chord's mark (grey).
const GROUND: RGBColor = RGBColor(120, 80, 40);
const CHORD: RGBColor = RGBColor(150, 150, 150);

impl EllipsesPlot {
    /// The outline of every ellipse (both of a mirrored pair), labelled
    /// once.
    fn lines(&self) -> Vec<Line> {
        let mut lines = Vec::new();
        for (i, e) in self.ellipses.iter().enumerate() {
            let signs: &[f64] = if e.ellipse.mirrored {
                &[1.0, -1.0]
            } else {
                &[1.0]
            };
            for (k, &sign) in signs.iter().enumerate() {
                lines.push(Line {
                    label: if k == 0 {
                        e.label.clone()
                    } else {
                        String::new()
                    },
                    points: e.ellipse.outline(e.at, sign, OUTLINE_POINTS),
                    stroke: Stroke::nth(i),
                });
            }
        }
        lines
    }
}

impl Figure for EllipsesPlot {
    fn size(&self) -> (u32, u32) {
        (SIZE.0 + LEGEND_WIDTH, SIZE.1)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e2s)?;
        let lines = self.lines();
        let mut legend = entries(&lines);
        legend.push(Entry::dot("static position", BLACK));
        legend.push(Entry::dot("chord at mid-span", CHORD));
        if self.ground_z.is_some() {
            legend.push(Entry::line("ground", Stroke::solid(GROUND, 3)));
        }
        let area = beside_legend(root, &legend)?;
        let title = caption(
            &self.title,
            &format!("design galloping ellipses, span {}", self.span),
        );
        let all = lines.iter().flat_map(|l| l.points.iter().copied());
        let marks = self
            .ellipses
            .iter()
            .map(|e| (e.at[0], e.at[1]))
            .chain([(self.chord[0], self.chord[1])]);
        let pts: Vec<(f64, f64)> = all
            .chain(marks)
            .chain(self.ground_z.map(|z| (self.chord[0], z)))
            .collect();
        let y = bounds(pts.iter().map(|p| p.0));
        let z = bounds(pts.iter().map(|p| p.1));
        let (yr, zr) = equal_axes(&area, &title, y, z)?;
        let f = Frame {
            title: &title,
            x_desc: "across the line y [m] (downwind +)",
            y_desc: "height z [m]",
            x: yr,
            y: zr,
        };
        let mut c = frame(&area, &f, &[])?;
        for l in &lines {
            for run in clip(&l.points, yr, zr) {
                draw_line(&mut c, &run, l.stroke)?;
            }
        }
        if let Some(gz) = self.ground_z {
            draw_line(&mut c, &[(yr.0, gz), (yr.1, gz)], Stroke::solid(GROUND, 3))?;
        }
        let dot = |p: [f64; 2], col: RGBColor| Circle::new((p[0], p[1]), 5, col.filled());
        c.draw_series(self.ellipses.iter().map(|e| dot(e.at, BLACK)))
            .map_err(e2s)?;
        c.draw_series([dot(self.chord, CHORD)]).map_err(e2s)?;
        Ok(())
    }
}

/// Draws an [`EllipsesPlot`] to `path` (PNG or SVG by its extension),
/// under a hidden name renamed into place.
///
/// # Errors
/// [`crate::Error::Output`] naming the file if it cannot be drawn.
pub fn ellipses(path: &Path, plot: &EllipsesPlot) -> Result<()> {
    render(path, plot)
}
