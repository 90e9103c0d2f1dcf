//! Orbits in the plane across the line: each monitor's settled orbit with
//! the ellipse fitted to it, its start-up faded, its static position and the
//! chord above it for scale; and the thesis's orbits in its own axes.

use super::draw::{
    caption, clip, draw_line, e2s, entries, equal_axes, frame, points, render, Dash, DrawResult,
    Entry, Figure, Frame, Line, Stroke, FONT,
};
use crate::error::Result;
use crate::orbit::orbit_metrics;
use crate::output::TransientRecord;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// The colours of the orbits and of the chord.
const ORBIT: RGBColor = RGBColor(0, 114, 178);
const CHORD: RGBColor = RGBColor(213, 94, 0);

/// The ellipse fitted to an orbit's settled window (the one the run's
/// metrics report), m and degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FittedEllipse {
    /// m, (y, z) of its centre: the mean of the window.
    pub centre: [f64; 2],
    /// m, half the full major and minor axes of the metrics.
    pub semi_axes: [f64; 2],
    /// degrees, the major axis from +y toward +z.
    pub tilt_deg: f64,
}

impl FittedEllipse {
    /// `n` points round the ellipse, the first repeated at the end.
    pub fn outline(&self, n: usize) -> Vec<(f64, f64)> {
        let (s, c) = self.tilt_deg.to_radians().sin_cos();
        let [a, b] = self.semi_axes;
        (0..=n)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / n as f64;
                let (u, v) = (a * t.cos(), b * t.sin());
                (
                    self.centre[0] + u * c - v * s,
                    self.centre[1] + u * s + v * c,
                )
            })
            .collect()
    }
}

/// One monitor's orbit prepared for drawing: horizontal displacement y
/// (downwind +) and vertical z (up +) from the static state, m.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OrbitView {
    pub label: String,
    /// m, (y, z) before the settled window: the start-up, drawn faded.
    pub start_up: Vec<(f64, f64)>,
    /// m, (y, z) over the settled window (every sample when there is none).
    pub settled: Vec<(f64, f64)>,
    /// s, first and last time of the settled window: the last
    /// `cycles` full cycles, as [`orbit_metrics`] takes them; `None` for a
    /// record of fewer than two cycles.
    pub window: Option<[f64; 2]>,
    pub ellipse: Option<FittedEllipse>,
    /// Whether the orbit still grows over the window, and its growth rate
    /// σ (1/s), as the run reports them.
    pub state: Option<(crate::orbit::OrbitState, f64)>,
    /// m, (y, z) of the span's chord at the monitor's x, from its static
    /// position: the sag in the plane across the line.
    pub chord: Option<[f64; 2]>,
}

impl OrbitView {
    /// The orbit sampled at times `t` (s) with displacements `y`, `z` (m),
    /// split at the window of its last `cycles` full cycles.
    ///
    /// # Panics
    /// If the slices differ in length or `cycles` is zero.
    pub fn new(label: &str, t: &[f64], y: &[f64], z: &[f64], cycles: usize) -> Self {
        let metrics = orbit_metrics(t, y, z, cycles);
        let window = metrics.map(|m| m.window);
        let inside = |k: usize| window.is_none_or(|[a, b]| t[k] >= a && t[k] <= b);
        let before = |k: usize| window.is_some_and(|[a, _]| t[k] < a);
        let pick = |keep: &dyn Fn(usize) -> bool| -> Vec<(f64, f64)> {
            (0..t.len())
                .filter(|&k| keep(k) && y[k].is_finite() && z[k].is_finite())
                .map(|k| (y[k], z[k]))
                .collect()
        };
        let settled = pick(&inside);
        let n = settled.len().max(1) as f64;
        let centre = settled
            .iter()
            .fold([0.0, 0.0], |c, p| [c[0] + p.0 / n, c[1] + p.1 / n]);
        OrbitView {
            label: label.to_string(),
            start_up: pick(&before),
            ellipse: metrics.map(|m| FittedEllipse {
                centre,
                semi_axes: [0.5 * m.ellipse.major, 0.5 * m.ellipse.minor],
                tilt_deg: m.ellipse.tilt_deg,
            }),
            state: metrics.map(|m| (m.state, m.growth_rate)),
            settled,
            window,
            chord: None,
        }
    }
}

/// m, (y, z) of span `span`'s chord at the x of `node`, from the node's
/// static position, on the static mesh `nodes` whose `node_span` gives
/// each node's span (a tower node belongs to the span on its left).
/// `None` when the span's supports cannot be found.
pub fn chord_offset(
    nodes: &[[f64; 3]],
    node_span: &[usize],
    node: usize,
    span: usize,
) -> Option<[f64; 2]> {
    let last_of = |s: usize| node_span.iter().rposition(|&k| k == s);
    let left = if span == 0 { 0 } else { last_of(span - 1)? };
    let right = last_of(span)?;
    let (a, b, p) = (nodes.get(left)?, nodes.get(right)?, nodes.get(node)?);
    let length = b[0] - a[0];
    if length <= 0.0 {
        return None;
    }
    let f = (p[0] - a[0]) / length;
    let at = |c: usize| a[c] + f * (b[c] - a[c]) - p[c];
    Some([at(1), at(2)])
}

/// The orbit of each monitor in the plane across the line, one panel each,
/// all on one scale with a metre as long on both axes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OrbitPlot {
    pub title: String,
    pub views: Vec<OrbitView>,
}

impl OrbitPlot {
    /// Panels side by side in a row, at most this many.
    const COLUMNS: usize = 3;
    /// px, a panel's size, and the height of the notes under its chart.
    const PANEL: (u32, u32) = (420, 780);
    const NOTES: u32 = 90;
    /// A chord farther than this many orbit extents is marked, not drawn to
    /// scale (the orbit would shrink to a dot).
    const CHORD_REACH: f64 = 4.0;

    /// The orbits of a transient's monitors, of span `span` (0-based) only
    /// when given, split at the run's settled window of `cycles` cycles;
    /// with the chords when `node_span` (the file's `/mesh/node_span`) is
    /// given.
    pub fn from_record(
        r: &TransientRecord,
        node_span: &[usize],
        span: Option<usize>,
        cycles: usize,
    ) -> Self {
        OrbitPlot {
            title: r.title.clone(),
            views: r
                .monitors
                .iter()
                .filter(|m| span.is_none_or(|s| m.span == s))
                .map(|m| {
                    let [_, y, z] = &m.displacement;
                    let mut view = OrbitView::new(&m.label, &r.time, y, z, cycles);
                    view.chord = chord_offset(&r.mesh_nodes, node_span, m.node, m.span);
                    view
                })
                .collect(),
        }
    }

    fn grid(&self) -> (usize, usize) {
        let n = self.views.len().max(1);
        let columns = n.min(Self::COLUMNS);
        (n.div_ceil(columns), columns)
    }

    /// m, the (y, z) extents every panel shares: the settled orbits, the
    /// static positions and the chords within reach; and whether the chord
    /// is drawn to scale.
    fn extents(&self) -> ((f64, f64), (f64, f64), bool) {
        let orbit: Vec<(f64, f64)> = self
            .views
            .iter()
            .flat_map(|v| v.settled.iter().copied())
            .chain([(0.0, 0.0)])
            .collect();
        let span = |c: fn(&(f64, f64)) -> f64| {
            orbit
                .iter()
                .map(c)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                })
        };
        let (mut y, mut z) = (span(|p| p.0), span(|p| p.1));
        let reach = Self::CHORD_REACH * (y.1 - y.0).max(z.1 - z.0);
        let chords: Vec<[f64; 2]> = self.views.iter().filter_map(|v| v.chord).collect();
        let to_scale = !chords.is_empty() && chords.iter().all(|c| c[0].hypot(c[1]) <= reach);
        if to_scale {
            for c in &chords {
                y = (y.0.min(c[0]), y.1.max(c[0]));
                z = (z.0.min(c[1]), z.1.max(c[1]));
            }
        }
        let pad = |(a, b): (f64, f64)| {
            let p = 0.08 * (b - a).max(1e-3);
            (a - p, b + p)
        };
        (pad(y), pad(z), to_scale)
    }
}

impl Figure for OrbitPlot {
    fn size(&self) -> (u32, u32) {
        let (rows, columns) = self.grid();
        (
            Self::PANEL.0 * columns as u32 + super::draw::LEGEND_WIDTH,
            Self::PANEL.1 * rows as u32 + 50,
        )
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e2s)?;
        let root = root
            .titled(
                &caption(&self.title, "orbits across the line, looking along +x"),
                (FONT, 22),
            )
            .map_err(e2s)?;
        let (w, _) = root.dim_in_pixel();
        let (panels, strip) = root.split_horizontally(w - super::draw::LEGEND_WIDTH);
        let (y, z, to_scale) = self.extents();
        let (rows, columns) = self.grid();
        let areas: Vec<_> = (panels.split_evenly((rows, columns)).iter())
            .map(|a| a.split_vertically(Self::PANEL.1 - Self::NOTES))
            .collect();
        // One scale for all: the equal-axes ranges of the first panel.
        let (yr, zr) = match areas.first() {
            Some((a, _)) => equal_axes(a, "", y, z)?,
            None => (y, z),
        };
        for (area, view) in areas.iter().zip(&self.views) {
            draw_view(area, view, (yr, zr), to_scale)?;
        }
        let legend = [
            Entry::line(
                "start-up (before the window)",
                Stroke::solid(ORBIT, 1).faded(0.7),
            ),
            Entry::line("last cycles (the metrics' window)", Stroke::solid(ORBIT, 2)),
            Entry::line("fitted ellipse", Stroke::solid(BLACK, 2).dashed(Dash::Long)),
            Entry::dot("static position", BLACK),
            Entry::dot("chord (sag for scale)", CHORD),
        ];
        super::draw::legend(&strip, &legend)
    }
}

/// Draws one monitor's chart on the shared ranges and its notes below.
fn draw_view<DB: DrawingBackend>(
    (area, below): &(DrawingArea<DB, Shift>, DrawingArea<DB, Shift>),
    v: &OrbitView,
    (yr, zr): super::draw::Ranges,
    to_scale: bool,
) -> DrawResult {
    let title = match v.window {
        Some([a, b]) => format!("{}, t = {a:.1} .. {b:.1} s", v.label),
        None => format!("{}, under two cycles: no fit", v.label),
    };
    let f = Frame {
        title: &title,
        x_desc: "horizontal displacement y [m] (downwind +)",
        y_desc: "vertical displacement z [m] (up +)",
        x: yr,
        y: zr,
    };
    let mut c = frame(area, &f, &[])?;
    let own = ORBIT;
    for run in clip(&v.start_up, yr, zr) {
        draw_line(&mut c, &run, Stroke::solid(own, 1).faded(0.7))?;
    }
    draw_line(&mut c, &v.settled, Stroke::solid(own, 2))?;
    if let Some(e) = &v.ellipse {
        draw_line(
            &mut c,
            &e.outline(120),
            Stroke::solid(BLACK, 2).dashed(Dash::Long),
        )?;
    }
    c.draw_series([Circle::new((0.0, 0.0), 5, BLACK.filled())])
        .map_err(e2s)?;
    let font = (FONT, 15).into_font();
    let mut notes = Vec::new();
    if let Some(e) = &v.ellipse {
        let (ys, zs): (Vec<f64>, Vec<f64>) = v.settled.iter().copied().unzip();
        let p2p = |s: &[f64]| crate::orbit::peak_to_peak(s);
        notes.push(format!(
            "p-p {:.2} m vertical, {:.2} m horizontal",
            p2p(&zs),
            p2p(&ys)
        ));
        notes.push(format!(
            "ellipse {:.2} × {:.2} m, tilt {:.0}°",
            2.0 * e.semi_axes[0],
            2.0 * e.semi_axes[1],
            e.tilt_deg
        ));
    }
    if let Some((state, sigma)) = v.state {
        notes.push(format!("{} (growth rate {sigma:.2e} 1/s)", state.name()));
    }
    if let Some(ch) = v.chord {
        let sag = ch[0].hypot(ch[1]);
        notes.push(format!("sag {sag:.2} m (static to chord)"));
        if to_scale {
            let sag_line = [(0.0, 0.0), (ch[0], ch[1])];
            draw_line(
                &mut c,
                &sag_line,
                Stroke::solid(CHORD, 1).dashed(Dash::Short),
            )?;
            c.draw_series([Circle::new((ch[0], ch[1]), 5, CHORD.filled())])
                .map_err(e2s)?;
        } else {
            notes.push("chord off the frame, above".to_string());
        }
    }
    for (i, n) in notes.iter().enumerate() {
        below
            .draw(&Text::new(
                n.clone(),
                (90, 4 + 20 * i as i32),
                font.clone().color(&BLACK),
            ))
            .map_err(e2s)?;
    }
    Ok(())
}

/// Draws an [`OrbitPlot`].
///
/// # Errors
///
/// [`crate::Error::Output`] naming the path if the extension is not `.png`
/// or `.svg` or the file cannot be written.
pub fn orbit(path: &Path, plot: &OrbitPlot) -> Result<()> {
    render(path, plot)
}

/// Orbits in the seed thesis's axes: X downwind and Y down (sag positive),
/// drawn as the thesis's figures do, Y increasing up the page.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ThesisOrbitPlot {
    pub title: String,
    /// (label, X in m, Y in m) of each curve.
    pub curves: Vec<(String, Vec<f64>, Vec<f64>)>,
}

impl Figure for ThesisOrbitPlot {
    fn size(&self) -> (u32, u32) {
        (900, 900)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        root.fill(&WHITE).map_err(e2s)?;
        let lines: Vec<Line> = (self.curves.iter().enumerate())
            .map(|(i, (label, x, y))| Line {
                label: label.clone(),
                points: points(x, y),
                stroke: Stroke::nth(i),
            })
            .collect();
        let area = super::draw::beside_legend(root, &entries(&lines))?;
        let title = caption(&self.title, "orbit, thesis axes");
        let all = || lines.iter().flat_map(|l| l.points.iter().copied());
        let xs = super::draw::bounds(all().map(|p| p.0));
        let ys = super::draw::bounds(all().map(|p| p.1));
        let (xr, yr) = equal_axes(&area, &title, xs, ys)?;
        let f = Frame {
            title: &title,
            x_desc: "X [m] (downwind +)",
            y_desc: "Y [m] (down +)",
            x: xr,
            y: yr,
        };
        super::draw::chart(&area, &f, &lines, &[]).map(drop)
    }
}

/// Draws a [`ThesisOrbitPlot`].
///
/// # Errors
///
/// As [`orbit`].
pub fn thesis_orbit(path: &Path, plot: &ThesisOrbitPlot) -> Result<()> {
    render(path, plot)
}
