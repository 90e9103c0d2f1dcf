//! The reduced segment checked against the finite-element span it came
//! from, in the linear regime.

use super::super::segment::simulate_segment_with;
use super::super::ThesisError;
use super::{dot, equilibrium, reduce_span, usage, ReducedSpan};
use crate::error::Result;
use crate::model::solver::{InitialKind, Scheme, Solver};
use crate::model::Section;
use crate::orbit::{orbit_metrics, OrbitMetrics};
use crate::transient::{Discard, Transient};
use serde::Serialize;

/// The reduced model's orbit against the finite-element mid-span orbit, both
/// in global (y, z) axes and measured by [`orbit_metrics`] over all full
/// cycles of the record.
#[derive(Debug, Clone, Serialize)]
pub struct LinearCheck {
    pub reduced: ReducedSpan,
    /// m, initial mid-span displacement (y', z') of both runs.
    pub start: [f64; 2],
    pub fe: OrbitMetrics,
    pub segment: OrbitMetrics,
    /// 1/s, the reduced model's linearised growth rate (largest real part).
    pub segment_linear_growth_rate_1_s: f64,
}

/// Runs the finite-element span from its vertical fundamental at `amplitude`
/// (m, largest DOF; `[initial] kind = "mode"`) with Newmark's average
/// acceleration at step `dt_s`, and the reduced segment from the same
/// mid-span displacement with RK4 at the same step, for `duration_s`.
///
/// # Errors
/// As [`reduce_span`]; integration failures of either run; [`Error::Usage`] if
/// either record holds fewer than two full cycles.
pub fn check_linear(
    section: &Section,
    span: usize,
    amplitude: f64,
    duration_s: f64,
    dt_s: f64,
) -> Result<LinearCheck> {
    let reduced = reduce_span(section, span)?;
    let mut fe_section = section.clone();
    fe_section.solver = Some(Solver {
        scheme: Scheme::Newmark {
            gamma: 0.5,
            beta: 0.25,
        },
        dt: Some(dt_s),
        duration: duration_s,
        output_every: 1,
        divergence_limit: None,
        load: crate::integrate::newmark::LoadCoupling::default(),
        initial: InitialKind::Mode,
        initial_amplitude: amplitude,
        initial_mode: reduced.vertical.mode - 1,
        geometry: crate::model::solver::Geometry::Linear,
        initial_velocity: Default::default(),
    });
    let mut transient = Transient::prepare(fe_section)?;
    let q0 = transient.initial_displacement();
    let outcome = transient.run(&mut Discard, |_| {})?;
    if let Some(e) = outcome.failure {
        return Err(e.into());
    }
    let monitor = &outcome.monitors[span];
    let d0 = monitor.displacement(&q0);
    let [ey, ez] = reduced.axes;
    let start = [dot(d0, ey), dot(d0, ez)];
    let case = reduced.segment_case(duration_s, dt_s, start);
    let run = simulate_segment_with(&case.params, &case.aero).map_err(ThesisError::into_error)?;
    let offset = equilibrium(&case.params, &case.aero);
    // Segment (X, Y) about its equilibrium to global (y, z).
    let (mut t, mut y, mut z) = (Vec::new(), Vec::new(), Vec::new());
    for s in &run.samples {
        let (a, b) = (s.x_m - offset[0], -(s.y_m - offset[1]));
        t.push(s.t_s);
        y.push(a * ey[1] + b * ez[1]);
        z.push(a * ey[2] + b * ez[2]);
    }
    let all = usize::MAX;
    let short = || usage("the record holds fewer than two full cycles: run longer".into());
    let fe = orbit_metrics(&monitor.time, &monitor.horizontal, &monitor.vertical, all)
        .ok_or_else(short)?;
    let segment = orbit_metrics(&t, &y, &z, all).ok_or_else(short)?;
    Ok(LinearCheck {
        reduced,
        start,
        fe,
        segment,
        segment_linear_growth_rate_1_s: run.linear_growth_rate_1_s,
    })
}
