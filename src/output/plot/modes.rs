//! Mode shapes along the line, in-plane and out-of-plane.

use super::draw::{
    bounds, caption, points, render, stacked, DrawResult, Figure, Line, Panel, Stroke, TALL,
};
use crate::error::Result;
use crate::output::ModesRecord;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One mode shape along the line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModeCurve {
    /// e.g. `mode 1, 0.213 Hz (out-of-plane)`.
    pub label: String,
    /// Out-of-plane (horizontal, y) component at each node.
    pub y: Vec<f64>,
    /// In-plane (vertical, z) component at each node.
    pub z: Vec<f64>,
}

/// Picks one component of a mode shape.
type Component = fn(&ModeCurve) -> &[f64];

/// Mode shapes against x: the in-plane (vertical) and the out-of-plane
/// (horizontal) views.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModesPlot {
    pub title: String,
    /// m, x of each node.
    pub x: Vec<f64>,
    pub modes: Vec<ModeCurve>,
    /// Unit of the shape components (`m`, or `1` for normalised shapes).
    pub units: String,
}

impl ModesPlot {
    /// Modes drawn from a record: more lines than this on one chart are
    /// unreadable (20 modes of a run file hid each other and their legend).
    pub const MOST_MODES: usize = 8;

    /// The lowest [`Self::MOST_MODES`] modes of a modes record, labelled
    /// with frequency and family.
    pub fn from_record(r: &ModesRecord) -> Self {
        let md = &r.modes;
        ModesPlot {
            title: r.title.clone(),
            x: r.nodes.iter().map(|p| p[0]).collect(),
            modes: md
                .omega
                .iter()
                .zip(&md.family)
                .zip(&md.shapes)
                .take(Self::MOST_MODES)
                .enumerate()
                .map(|(k, ((w, family), shape))| ModeCurve {
                    label: format!(
                        "mode {}, {:.4} Hz ({family})",
                        k + 1,
                        w / std::f64::consts::TAU
                    ),
                    y: shape.iter().map(|p| p[1]).collect(),
                    z: shape.iter().map(|p| p[2]).collect(),
                })
                .collect(),
            units: "m".to_string(),
        }
    }
}

impl Figure for ModesPlot {
    fn size(&self) -> (u32, u32) {
        (TALL.0 + super::draw::LEGEND_WIDTH, TALL.1)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let xr = super::draw::end_to_end(&self.x);
        let views: [(&str, String, Component); 2] = [
            (
                "mode shapes, in-plane (vertical)",
                format!("vertical component z [{}]", self.units),
                |m| &m.z[..],
            ),
            (
                "mode shapes, out-of-plane (horizontal)",
                format!("horizontal component y [{}]", self.units),
                |m| &m.y[..],
            ),
        ];
        let panels: Vec<Panel> = (views.iter())
            .map(|(what, unit, component)| {
                Panel::new(
                    caption(&self.title, what),
                    ("position along the line x [m]", unit),
                    (
                        xr,
                        bounds(self.modes.iter().flat_map(|m| component(m).iter().copied())),
                    ),
                    (self.modes.iter().enumerate())
                        .map(|(i, m)| Line {
                            label: m.label.clone(),
                            points: points(&self.x, component(m)),
                            stroke: Stroke::nth(i),
                        })
                        .collect(),
                )
            })
            .collect();
        stacked(root, &panels)
    }
}

/// Draws a [`ModesPlot`].
///
/// # Errors
///
/// As [`super::orbit`].
pub fn modes(path: &Path, plot: &ModesPlot) -> Result<()> {
    render(path, plot)
}
