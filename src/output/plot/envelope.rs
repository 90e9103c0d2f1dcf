//! The envelope of a transient along the line: the room the conductor takes,
//! for clearances.

use super::draw::{
    bounds, caption, colour, points, render, stacked, Dash, DrawResult, Figure, Line, Panel,
    Stroke, TALL,
};
use crate::error::Result;
use crate::orbit::Extremes;
use crate::output::{read_field_steps, TransientRecord};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The envelope of a transient along the line: the smallest and largest
/// displacement of every node over the steps of a result file, vertical
/// (z, up +) and horizontal (y, downwind +), in two panels.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnvelopePlot {
    pub title: String,
    /// m, static x of each node.
    pub x: Vec<f64>,
    /// m, per node, [smallest, largest] horizontal displacement.
    pub y: Vec<[f64; 2]>,
    /// m, per node, [smallest, largest] vertical displacement.
    pub z: Vec<[f64; 2]>,
    /// s, first and last time of the steps read.
    pub time: [f64; 2],
}

impl EnvelopePlot {
    /// Values of the field read at a time (8 M, 64 MB; the reader holds
    /// them twice), so that memory stays flat however long the run.
    const CHUNK_VALUES: usize = 1 << 23;

    /// The envelope of the displacement field of `h5`, whose transient
    /// `record` was read from it.
    ///
    /// # Errors
    ///
    /// [`crate::Error::Output`] naming the file if its field cannot be read.
    pub fn from_file(h5: &Path, record: &TransientRecord) -> Result<Self> {
        let nodes = record.mesh_nodes.len();
        let mut extremes = vec![Extremes::EMPTY; nodes];
        let chunk = (Self::CHUNK_VALUES / (3 * nodes.max(1))).max(1);
        for start in (0..record.time.len()).step_by(chunk) {
            for step in read_field_steps(h5, "displacement", start, chunk)? {
                for (e, d) in extremes.iter_mut().zip(&step) {
                    e.add([d[1], d[2]]);
                }
            }
        }
        let first = record.time.first().copied().unwrap_or(0.0);
        Ok(Self {
            title: record.title.clone(),
            x: record.mesh_nodes.iter().map(|p| p[0]).collect(),
            y: extremes.iter().map(|e| [e.min[0], e.max[0]]).collect(),
            z: extremes.iter().map(|e| [e.min[1], e.max[1]]).collect(),
            time: [first, record.time.last().copied().unwrap_or(first)],
        })
    }
}

impl Figure for EnvelopePlot {
    fn size(&self) -> (u32, u32) {
        (TALL.0 + super::draw::LEGEND_WIDTH, TALL.1)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        let xr = bounds(self.x.iter().copied());
        let [t0, t1] = self.time;
        let views = [
            (
                "vertical",
                "vertical displacement z [m] (up +)",
                &self.z,
                ["up", "down"],
            ),
            (
                "horizontal",
                "horizontal displacement y [m] (downwind +)",
                &self.y,
                ["downwind", "upwind"],
            ),
        ];
        let panels: Vec<Panel> = (views.into_iter())
            .map(|(what, unit, ranges, names)| {
                let side = |i: usize| ranges.iter().map(|r| r[i]).collect::<Vec<f64>>();
                Panel::new(
                    caption(
                        &self.title,
                        &format!("{what} envelope, t = {t0:.2} .. {t1:.2} s"),
                    ),
                    ("position along the line x [m]", unit),
                    (xr, bounds(ranges.iter().flatten().copied().chain([0.0]))),
                    [(1, 0), (0, 1)]
                        .into_iter()
                        .map(|(i, k)| Line {
                            label: format!("{} ({})", ["smallest", "largest"][i], names[k]),
                            points: points(&self.x, &side(i)),
                            stroke: Stroke::solid(colour(k), 2)
                                .dashed([Dash::Solid, Dash::Long][k]),
                        })
                        .collect(),
                )
            })
            .collect();
        stacked(root, &panels)
    }
}

/// Draws an [`EnvelopePlot`].
///
/// # Errors
///
/// As [`super::orbit`].
pub fn envelope(path: &Path, plot: &EnvelopePlot) -> Result<()> {
    render(path, plot)
}
