//! Newton solves that fit one span's elastic catenary to its end points.

use super::catenary::Catenary;
use crate::error::SolveError;

/// Tolerance on the end-point mismatch, relative to the chord; Newton
/// takes one more step after meeting it, which brings the mismatch to
/// round-off.
const TOLERANCE: f64 = 1e-13;
const MAX_ITERATIONS: usize = 100;

/// Geometry and load of one span, without its tension state.
#[derive(Debug, Clone, Copy)]
pub struct SpanGeometry {
    /// m, horizontal distance between the attachment points (> 0).
    pub dx: f64,
    /// m, height of the right attachment above the left one.
    pub dz: f64,
    /// N/m of unstretched length.
    pub weight_per_length: f64,
    /// N.
    pub ea: f64,
}

impl SpanGeometry {
    /// m, chord length.
    pub fn chord(&self) -> f64 {
        self.dx.hypot(self.dz)
    }

    /// Flat-sag parabola estimate (N, N) of (H, V_left) for a mid-span sag `sag` (m).
    fn parabola(&self, sag: f64) -> (f64, f64) {
        let h = self.weight_per_length * self.dx * self.dx / (8.0 * sag);
        (h, self.parabola_vertical(h))
    }

    /// Left reaction (N) of the flat-sag parabola at horizontal tension `h` (N).
    fn parabola_vertical(&self, h: f64) -> f64 {
        0.5 * self.weight_per_length * self.dx - h * self.dz / self.dx
    }

    fn catenary(&self, horizontal: f64, vertical_left: f64, unstretched_length: f64) -> Catenary {
        Catenary {
            horizontal,
            vertical_left,
            unstretched_length,
            weight_per_length: self.weight_per_length,
            ea: self.ea,
        }
    }

    /// Newton on two of the catenary's parameters (H, V, L0), indexed by
    /// `unknowns` into [`Catenary::end_offset`]'s Jacobian, until the right
    /// end meets its attachment (one more step after [`TOLERANCE`]).
    /// `catenary` builds the catenary of the unknowns, `limit` scales a step
    /// (to keep the iterate physical); a non-finite or rejected iterate stops.
    /// Returns the catenary or the last relative residual.
    fn newton(
        &self,
        mut x: [f64; 2],
        unknowns: [usize; 2],
        catenary: impl Fn([f64; 2]) -> Catenary,
        limit: impl Fn([f64; 2], [f64; 2]) -> Option<f64>,
    ) -> Result<Catenary, f64> {
        let mut residual = f64::INFINITY;
        let mut converged = false;
        for _ in 0..MAX_ITERATIONS {
            let end = catenary(x).end_offset();
            let (rx, rz) = (end.dx - self.dx, end.dz - self.dz);
            residual = rx.hypot(rz) / self.chord();
            if converged {
                return Ok(catenary(x));
            }
            converged = residual <= TOLERANCE;
            let [i, j] = unknowns;
            let (a, b, c, d) = (end.ddx[i], end.ddx[j], end.ddz[i], end.ddz[j]);
            let det = a * d - b * c;
            let step = [(d * rx - b * rz) / det, (a * rz - c * rx) / det];
            let Some(scale) = limit(x, step) else { break };
            x = [x[0] - scale * step[0], x[1] - scale * step[1]];
            if !(x[0].is_finite() && x[1].is_finite()) {
                break;
            }
        }
        Err(residual)
    }

    /// The catenary of unstretched length `l0` (m) between the end points:
    /// Newton on (H, V). `guess` is a previous (H, V) to start from.
    ///
    /// # Errors
    /// [`SolveError::NoConvergence`] if Newton stalls.
    pub fn with_length(
        &self,
        l0: f64,
        guess: Option<(f64, f64)>,
        what: &str,
    ) -> Result<Catenary, SolveError> {
        let (h, v) = guess.unwrap_or_else(|| self.length_guess(l0));
        // Keep H positive: never cut it by more than a factor of ten per step.
        let keep_positive = |x: [f64; 2], step: [f64; 2]| {
            Some(if x[0] - step[0] < 0.1 * x[0] {
                0.9 * x[0] / step[0]
            } else {
                1.0
            })
        };
        self.newton(
            [h, v],
            [0, 1],
            |x| self.catenary(x[0], x[1], l0),
            keep_positive,
        )
        .map_err(|residual| SolveError::NoConvergence {
            what: format!("catenary of {what}"),
            iterations: MAX_ITERATIONS,
            residual,
        })
    }

    /// Starting (H, V) for a given unstretched length: the larger of the
    /// flat-sag tension and the elastic tension of a taut chord.
    fn length_guess(&self, l0: f64) -> (f64, f64) {
        let chord = self.chord();
        let slack = (l0 - chord).max(1e-6 * chord);
        let sag = (3.0 * chord * slack / 8.0).sqrt();
        let (h_sag, _) = self.parabola(sag);
        let h_taut = self.ea * (chord - l0).max(0.0) / l0 * self.dx / chord;
        let h = h_sag.max(h_taut);
        (h, self.parabola_vertical(h))
    }

    /// The catenary with horizontal tension `h` (N) between the end points:
    /// Newton on (V, L0).
    ///
    /// # Errors
    /// [`SolveError::NoConvergence`] if Newton stalls.
    pub fn with_horizontal_tension(&self, h: f64, what: &str) -> Result<Catenary, SolveError> {
        let sag = self.weight_per_length * self.dx * self.dx / (8.0 * h);
        let chord = self.chord();
        let l0 = (chord + 8.0 * sag * sag / (3.0 * chord)) / (1.0 + h / self.ea);
        let v = self.parabola_vertical(h);
        // A step that would leave L0 not positive is rejected.
        let positive_length = |x: [f64; 2], step: [f64; 2]| (x[1] - step[1] > 0.0).then_some(1.0);
        self.newton(
            [v, l0],
            [1, 2],
            |x| self.catenary(h, x[0], x[1]),
            positive_length,
        )
        .map_err(|residual| SolveError::NoConvergence {
            what: format!("catenary of {what} at H = {h} N"),
            iterations: MAX_ITERATIONS,
            residual,
        })
    }

    /// The catenary whose mid-span sag is `sag` (m): secant on H, each
    /// iterate a [`Self::with_horizontal_tension`] solve.
    ///
    /// # Errors
    /// [`SolveError::NoConvergence`] if the secant iteration stalls.
    pub fn with_sag(&self, sag: f64, what: &str) -> Result<Catenary, SolveError> {
        let mismatch = |h: f64| -> Result<(Catenary, f64), SolveError> {
            let cat =
                self.with_horizontal_tension(h, what)
                    .map_err(|e| SolveError::NoSagTension {
                        what: what.to_owned(),
                        sag,
                        cause: Some(Box::new(e)),
                    })?;
            Ok((cat, cat.midspan_sag() - sag))
        };
        let (mut h0, _) = self.parabola(sag);
        let (_, mut f0) = mismatch(h0)?;
        // Sag is nearly inversely proportional to H: a good second point.
        let mut h1 = h0 * (f0 + sag) / sag;
        let mut residual = f64::INFINITY;
        for _ in 0..MAX_ITERATIONS {
            let (cat, f1) = mismatch(h1)?;
            residual = f1.abs() / sag;
            if residual <= 1e-12 {
                return Ok(cat);
            }
            let h2 = h1 - f1 * (h1 - h0) / (f1 - f0);
            if !h2.is_finite() {
                return Err(SolveError::NoSagTension {
                    what: what.to_owned(),
                    sag,
                    cause: None,
                });
            }
            (h0, f0, h1) = (h1, f1, h2.max(0.1 * h1));
        }
        Err(SolveError::NoConvergence {
            what: format!("sag of {what}"),
            iterations: MAX_ITERATIONS,
            residual,
        })
    }
}
