//! Monitored points: the displacement of a node from the static state,
//! horizontal (global y, downwind positive) and vertical (global z, up
//! positive), in m, with a case with torsion its twist ϑ (rad, about +x),
//! and their recorded history: all of it, or a window of the latest
//! samples so that a long run's memory stays flat.
//!
//! The twist's metrics ([`TwistMetrics`]) are taken over the cycles the
//! orbit metrics analyse: its peak-to-peak, and its phase lag behind the
//! vertical displacement at the orbit's frequency f, from the two signals'
//! least-squares harmonics at f over those cycles.

use crate::mesh::{DofKind, Mesh};
use crate::orbit::OrbitMetrics;
use serde::Serialize;

type Vec3 = [f64; 3];

/// A node whose displacement is recorded.
#[derive(Debug, Clone)]
pub struct Monitor {
    /// Name in reports and files (`span 2 mid-span`, or the case's label).
    pub label: String,
    /// 0-based span.
    pub span: usize,
    /// Global node.
    pub node: usize,
    /// m, static position (x, y, z).
    pub position: Vec3,
    /// The node's DOFs with their global directions.
    dofs: Vec<(usize, Vec3)>,
    /// s.
    pub time: Vec<f64>,
    /// m, global y displacement at each recorded time.
    pub horizontal: Vec<f64>,
    /// m, global z displacement at each recorded time.
    pub vertical: Vec<f64>,
    /// The node's twist DOF (a case with torsion).
    twist_dof: Option<usize>,
    /// rad, twist at each recorded time; empty without a twist DOF.
    pub twist: Vec<f64>,
    /// Samples kept at least (the latest), `None`: all.
    window: Option<usize>,
}

impl Monitor {
    /// The mid-span node of span `span` (the node nearest to the middle of
    /// the span's node range).
    pub fn midspan(mesh: &Mesh, span: usize) -> Self {
        let nodes = &mesh.spans[span].nodes;
        let node = nodes.start + (nodes.end - nodes.start - 1) / 2;
        Self::at(mesh, span, node).with_label(format!("span {} mid-span", span + 1))
    }

    /// The node of span `span` nearest to the fraction `position` (0 … 1)
    /// of the span's length along the line (x) from its left support.
    ///
    /// # Panics
    /// If `span` is not a span of the mesh.
    pub fn at_position(mesh: &Mesh, span: usize, position: f64) -> Self {
        let nodes = mesh.spans[span].nodes.clone();
        let (left, right) = (mesh.nodes[nodes.start].x, mesh.nodes[nodes.end - 1].x);
        let target = left + position * (right - left);
        let node = nodes
            .min_by(|&a, &b| {
                let d = |k: usize| (mesh.nodes[k].x - target).abs();
                d(a).total_cmp(&d(b))
            })
            .expect("a span has nodes");
        Self::at(mesh, span, node)
    }

    /// Renames the monitor.
    pub fn with_label(mut self, label: impl Into<String>) -> Self {
        self.label = label.into();
        self
    }

    /// Monitor of `node` in `span`.
    pub fn at(mesh: &Mesh, span: usize, node: usize) -> Self {
        let n = &mesh.nodes[node];
        Self {
            label: format!("node {node}"),
            span,
            node,
            position: [n.x, n.y, n.z],
            dofs: node_dofs(mesh, node),
            time: Vec::new(),
            horizontal: Vec::new(),
            vertical: Vec::new(),
            twist_dof: mesh.dofs.dof(node, DofKind::Twist),
            twist: Vec::new(),
            window: None,
        }
    }

    /// The orbit metrics of the latest samples: the whole history, or with a
    /// window exactly its last `samples` (whatever was dropped so far), so
    /// the metrics do not depend on when the oldest half was last dropped.
    pub fn metrics(&self, cycles: usize) -> Option<crate::orbit::OrbitMetrics> {
        let from = self.window.map_or(0, |w| self.time.len().saturating_sub(w));
        crate::orbit::orbit_metrics(
            &self.time[from..],
            &self.horizontal[from..],
            &self.vertical[from..],
            cycles,
        )
    }

    /// The twist's metrics over the cycles of `orbit` (this monitor's
    /// [`Self::metrics`]), or, when the node does not oscillate across the
    /// line, over the twist's own last `cycles` cycles (found as the orbit
    /// metrics find an orbit's, the twist taken as a one-dimensional
    /// orbit; no phase then). `None` without a twist DOF, or when neither
    /// oscillates.
    pub fn twist_metrics(
        &self,
        orbit: Option<&OrbitMetrics>,
        cycles: usize,
    ) -> Option<TwistMetrics> {
        self.twist_dof?;
        let from = self.window.map_or(0, |w| self.time.len().saturating_sub(w));
        let (t, twist) = (&self.time[from..], &self.twist[from..]);
        let [start, end] = match orbit {
            Some(o) => o.window,
            None => {
                let still = vec![0.0; t.len()];
                crate::orbit::orbit_metrics(t, twist, &still, cycles)?.window
            }
        };
        // The samples within [start, end] (times increase).
        let span = t.partition_point(|&x| x < start)..t.partition_point(|&x| x <= end);
        if span.is_empty() {
            return None;
        }
        let phase_deg = orbit.and_then(|o| {
            let vertical = &self.vertical[from..][span.clone()];
            lag_deg(&t[span.clone()], vertical, &twist[span.clone()], o)
        });
        Some(TwistMetrics {
            twist_peak_to_peak: crate::orbit::peak_to_peak(&twist[span]),
            twist_phase_deg: phase_deg,
        })
    }

    /// Keeps at least the latest `samples` samples (and at most twice as
    /// many) instead of the whole history.
    pub fn with_window(mut self, samples: usize) -> Self {
        self.window = Some(samples.max(1));
        self
    }

    /// m, global displacement (x, y, z) of the node for DOF vector `q`.
    pub fn displacement(&self, q: &[f64]) -> Vec3 {
        let mut d = [0.0; 3];
        for (i, dir) in &self.dofs {
            for c in 0..3 {
                d[c] += q[*i] * dir[c];
            }
        }
        d
    }

    /// Records the state at time `t`.
    pub fn record(&mut self, t: f64, q: &[f64]) {
        let d = self.displacement(q);
        if let Some(i) = self.twist_dof {
            self.twist.push(q[i]);
        }
        self.push(t, d);
    }

    /// Records the node's displacement `d` (m, global x, y, z) at time `t`,
    /// given directly rather than through the DOFs (the nonlinear chains,
    /// whose nodes also move along the line).
    ///
    /// # Panics
    /// If the node has a twist DOF: its twist would go unrecorded.
    pub fn record_displacement(&mut self, t: f64, d: Vec3) {
        assert!(self.twist_dof.is_none(), "a monitor with a twist DOF");
        self.push(t, d);
    }

    /// Appends `d`'s horizontal and vertical parts at `t` (after the twist,
    /// if any), dropping the oldest samples beyond the window.
    fn push(&mut self, t: f64, d: Vec3) {
        self.time.push(t);
        self.horizontal.push(d[1]);
        self.vertical.push(d[2]);
        if let Some(old) = excess(self.time.len(), self.window) {
            for v in [&mut self.time, &mut self.horizontal, &mut self.vertical] {
                v.drain(..old);
            }
            if self.twist_dof.is_some() {
                self.twist.drain(..old);
            }
        }
    }
}

/// A monitor's twist over the cycles of its orbit (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwistMetrics {
    /// rad, max − min of the twist over those cycles.
    pub twist_peak_to_peak: f64,
    /// degrees, in (−180, 180]: how far the twist's component at the
    /// orbit's frequency f lags behind the vertical displacement's, a
    /// twist ϑ₀ cos(2πft − φ) under a vertical z₀ cos(2πft) lagging by φ
    /// (it peaks φ/(360 f) s later), each component the least-squares
    /// harmonic at f over those cycles. `None` when the vertical's
    /// amplitude at f is not above [`PHASE_RESOLUTION`] of the orbit's
    /// major axis (a motion across the line that is all sway), or the
    /// twist's is nil.
    pub twist_phase_deg: Option<f64>,
}

/// The smallest vertical amplitude at the orbit's frequency, as a fraction
/// of the orbit's major axis, against which a twist's phase is reported:
/// below it the vertical signal is round-off of a horizontal orbit.
pub const PHASE_RESOLUTION: f64 = 1e-6;

/// The lag (degrees, (−180, 180]) of `twist` behind `vertical`, both
/// sampled at times `t` over the cycles of `orbit`, at its frequency f:
/// each signal fitted by least squares with a cos ωt + b sin ωt + c
/// (ω = 2πf; exact for a harmonic whatever the window's ends), which is
/// A cos(ωt − φ) with φ = atan2(b, a); the lag is φ_twist − φ_vertical.
fn lag_deg(t: &[f64], vertical: &[f64], twist: &[f64], orbit: &OrbitMetrics) -> Option<f64> {
    let omega = std::f64::consts::TAU * orbit.frequency;
    let basis = |t: f64| {
        let (sin, cos) = (omega * t).sin_cos();
        nalgebra::Vector3::new(cos, sin, 1.0)
    };
    let normal: nalgebra::Matrix3<f64> = t.iter().map(|&t| basis(t) * basis(t).transpose()).sum();
    let lu = normal.lu();
    let harmonic = |s: &[f64]| {
        let rhs: nalgebra::Vector3<f64> = t.iter().zip(s).map(|(&t, &x)| basis(t) * x).sum();
        let c = lu.solve(&rhs)?;
        Some((c[0].hypot(c[1]), c[1].atan2(c[0])))
    };
    let ((z, phase_z), (theta, phase_theta)) = (harmonic(vertical)?, harmonic(twist)?);
    if !(z > PHASE_RESOLUTION * orbit.ellipse.major && theta > 0.0) {
        return None;
    }
    let lag = (phase_theta - phase_z).to_degrees();
    Some(if lag > 180.0 {
        lag - 360.0
    } else if lag <= -180.0 {
        lag + 360.0
    } else {
        lag
    })
}

/// The DOFs of `node` with the global direction (x, y, z) each moves it
/// along: its displacement is Σ q_d direction_d.
pub(crate) fn node_dofs(mesh: &Mesh, node: usize) -> Vec<(usize, Vec3)> {
    mesh.dofs.with_directions(node).collect()
}

/// How many of the oldest of `len` samples to drop for a `window` of the
/// latest: the oldest half at twice the window, which keeps the cost per
/// sample constant and the storage allocated once.
pub(crate) fn excess(len: usize, window: Option<usize>) -> Option<usize> {
    window.filter(|&w| len >= 2 * w).map(|w| len - w)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tilted elliptical orbit z = cos ωt, y = 0.3 cos(ωt + 1) sampled 40
    /// times a period, and a twist 0.05 cos(ωt − φ): the lag is φ, whatever
    /// the twist's amplitude and the samples' phase.
    #[test]
    fn the_lag_is_the_twist_phase_behind_the_vertical() {
        let f = 0.4;
        let omega = std::f64::consts::TAU * f;
        let t: Vec<f64> = (0..2000).map(|k| 0.013 + k as f64 / (40.0 * f)).collect();
        let y: Vec<f64> = t.iter().map(|t| 0.3 * (omega * t + 1.0).cos()).collect();
        let z: Vec<f64> = t.iter().map(|t| (omega * t).cos()).collect();
        let orbit = crate::orbit::orbit_metrics(&t, &y, &z, 5).expect("an orbit");
        let cycles: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= orbit.window[0] && t[k] <= orbit.window[1])
            .collect();
        let (a, b) = (cycles[0], cycles[cycles.len() - 1] + 1);
        for phi in [-170.0f64, -30.0, 0.0, 45.0, 120.0, 179.0] {
            let twist: Vec<f64> = (t.iter())
                .map(|t| 0.05 * (omega * t - phi.to_radians()).cos())
                .collect();
            let lag = lag_deg(&t[a..b], &z[a..b], &twist[a..b], &orbit).expect("a phase");
            assert!((lag - phi).abs() < 1e-2, "{lag} against {phi}");
        }
        // A horizontal orbit has no vertical phase reference.
        let flat = vec![0.0; t.len()];
        let sway = crate::orbit::orbit_metrics(&t, &y, &flat, 5).expect("an orbit");
        assert_eq!(lag_deg(&t[a..b], &flat[a..b], &y[a..b], &sway), None);
    }
}
