//! `gallop run --starts K` in the nonlinear geometry: the linear path's
//! starts ([`Transient::starts`]: the half sine, then the linear model's
//! modes, each mapped onto the chains as any start is), each run on the
//! chains and summarised as the linear path summarises its own
//! ([`StartSummary`]), so the comparison and the worst start are the same.

use super::run::{run_into, MonitorExtremes, Sample, SampleSink};
use crate::error::Error;
use crate::transient::starts::StartRun;
use crate::transient::{Envelope, MonitorSummary, Start, StartSummary, Transient};
use rayon::prelude::*;
use std::sync::atomic::AtomicBool;

/// Keeps what a start's summary needs from its samples: the span envelopes
/// and the largest element tension, up to a failure too.
struct StartSink {
    envelope: Envelope,
    /// N.
    max_tension: f64,
}

impl SampleSink for StartSink {
    fn sample(&mut self, s: &Sample) -> Result<(), Error> {
        self.envelope.record_nodes(s.t, s.displacement);
        self.max_tension = (s.extremes.iter()).fold(self.max_tension, |m, x| m.max(x.max));
        Ok(())
    }
}

/// Runs every start of `starts` of `transient` in the nonlinear geometry,
/// in parallel on rayon's pool, calling `done` after each; `stop` ends
/// them early (each then stopped as "interrupted").
///
/// # Errors
/// What stops a start before it steps, the same for every start (the
/// case's refusals, the statics); a start whose step fails (Newton, a bar
/// strained past the limit) is summarised with its failure instead.
pub fn run_starts(
    transient: &Transient,
    starts: &[Start],
    stop: &AtomicBool,
    done: impl Fn() + Sync,
) -> Result<Vec<StartSummary>, Error> {
    let one = |(index, &start): (usize, &Start)| {
        let run = transient.from_start(start);
        let summary = summarise(&run, stop).map(|r| StartSummary::of(transient, index, start, r));
        done();
        summary
    };
    starts.par_iter().enumerate().map(one).collect()
}

/// The run of `transient` (one start) on its chains, for its summary.
fn summarise(transient: &Transient, stop: &AtomicBool) -> Result<StartRun, Error> {
    let mesh = &transient.model.mesh;
    let left_supports = transient.section.supports[..mesh.spans.len()].iter();
    let mut sink = StartSink {
        envelope: Envelope::new(
            mesh,
            left_supports.map(|s| s.x).collect(),
            transient.solver.duration - transient.envelope_window(),
        ),
        max_tension: 0.0,
    };
    let (failure, monitors) = match run_into(transient, stop, &mut sink) {
        Ok(o) if o.steps < transient.steps() => (Some("interrupted".into()), Vec::new()),
        Ok(o) => (None, o.monitors.iter().map(summary).collect()),
        Err(Error::Integrate(e)) => (Some(e.to_string()), Vec::new()),
        Err(e) => return Err(e),
    };
    Ok(StartRun {
        failure,
        envelopes: sink.envelope.spans(),
        monitors,
        max_tension: sink.max_tension,
    })
}

/// A monitor of the nonlinear run as the linear run's summary (no twist).
fn summary(m: &MonitorExtremes) -> MonitorSummary {
    MonitorSummary {
        label: m.label.clone(),
        span: m.span,
        position: m.position,
        metrics: m.metrics,
        twist: None,
    }
}
