//! The result files of `gallop run` ([`Files`]): the HDF5 writer and the
//! CSV files, fed every sample of a linear or nonlinear run.

use crate::error::{Error, Result};
use crate::nonlinear::run::{Sample, SampleSink};
use crate::output::csv::{column_prefix, CsvSink, TensionExtremes};
use crate::output::model_data::{results_header, NodalMap};
use crate::output::{MonitorInfo, ParamValue, ResultWriter, Step, TransientSetup};
use crate::transient::{Sink, Transient};
use serde::Serialize;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// Streams samples to the HDF5 writer and CSV files (the linear run's
/// [`Sink`], the nonlinear run's [`SampleSink`]).
pub(super) struct Files {
    h5: Option<ResultWriter>,
    csv: Option<CsvSink>,
    map: NodalMap,
    monitor_nodes: Vec<usize>,
    displacement: Vec<[f64; 3]>,
    velocity: Vec<[f64; 3]>,
    /// rad, per node; empty without torsion.
    twist: Vec<f64>,
    monitors: Vec<[f64; 3]>,
    /// N, the support reactions of the coming sample.
    reactions: Vec<[f64; 3]>,
    /// Set by Ctrl-C.
    interrupted: &'static AtomicBool,
}

impl Files {
    /// The result file at `out` (if any) and the CSV files of `--csv` (if
    /// given), with the nodal buffers of `transient`'s mesh; the result
    /// file records each element's tension with `element_tension`.
    pub(super) fn open(
        transient: &Transient,
        case: &Path,
        (csv, out): (Option<&Path>, Option<&Path>),
        element_tension: bool,
    ) -> Result<Self> {
        let mesh = &transient.model.mesh;
        let monitor_points = transient.monitors();
        let monitor_nodes: Vec<usize> = monitor_points.iter().map(|m| m.node).collect();
        let supports = transient.section.supports.len();
        let h5 = match out {
            Some(path) => {
                let header = results_header(
                    &transient.section,
                    case,
                    &transient.state,
                    &transient.model,
                    &transient.modes,
                );
                let setup = TransientSetup {
                    monitors: monitor_points
                        .iter()
                        .map(|m| MonitorInfo {
                            label: m.label.clone(),
                            node: m.node,
                            span: m.span,
                        })
                        .collect(),
                    supports,
                    metrics_after: 0.0,
                    element_tension,
                };
                Some(ResultWriter::create(path, &header, &setup)?)
            }
            None => None,
        };
        let map = NodalMap::new(mesh);
        let prefixes: Vec<String> = monitor_points
            .iter()
            .enumerate()
            .map(|(k, m)| column_prefix(&m.label, m.span, k < mesh.spans.len()))
            .collect();
        let csv = csv
            .map(|dir| {
                let columns = (map.has_twist(), element_tension);
                CsvSink::create(dir, mesh.spans.len(), &prefixes, columns)
            })
            .transpose()?;
        let nodes = map.len();
        let twist_nodes = if map.has_twist() { nodes } else { 0 };
        Ok(Self {
            h5,
            csv,
            map,
            monitors: vec![[0.0; 3]; monitor_nodes.len()],
            monitor_nodes,
            displacement: vec![[0.0; 3]; nodes],
            velocity: vec![[0.0; 3]; nodes],
            twist: vec![0.0; twist_nodes],
            reactions: vec![[0.0; 3]; supports],
            interrupted: super::interrupt::stop_flag(),
        })
    }

    /// Closes the CSV files and the result file: finished with `summary`
    /// (stored as `/transient/summary`) and its `(steps, max_tension N,
    /// time s)` as attributes of `/transient`, or marked incomplete with
    /// `failure`. Returns whether the result file was finished.
    pub(super) fn close<S: Serialize>(
        mut self,
        summary: Option<(&S, [f64; 3])>,
        failure: Option<&str>,
    ) -> Result<bool> {
        if let Some(csv) = self.csv.take() {
            csv.close(failure.is_none())?;
        }
        let Some(mut writer) = self.h5.take() else {
            return Ok(false);
        };
        summary.map(|(s, _)| writer.set_summary(s)).transpose()?;
        match (failure, summary) {
            (None, Some((_, [steps, max_tension, time]))) => {
                let attrs = vec![
                    ("steps".to_string(), ParamValue::Integer(steps as i64)),
                    ("max_tension".to_string(), ParamValue::Number(max_tension)),
                    ("time".to_string(), ParamValue::Number(time)),
                ];
                writer.finish(&attrs)?;
                Ok(true)
            }
            (reason, _) => {
                writer.mark_incomplete(reason.unwrap_or("the run stopped"))?;
                Ok(false)
            }
        }
    }

    /// Writes the sample at `t` held in the nodal buffers (and
    /// `reactions`), with the spans' added tension `h` (N) and, in files
    /// that record them, the elements' `tension` (N) and each span's
    /// tension `extremes`.
    fn write(
        &mut self,
        t: f64,
        (h, extremes): (&[f64], &[TensionExtremes]),
        tension: &[f64],
    ) -> Result<()> {
        if let Some(csv) = &mut self.csv {
            let nodes = &self.monitor_nodes;
            let spans = (h, extremes);
            csv.sample(
                t,
                &self.displacement,
                &self.twist,
                spans,
                &self.reactions,
                nodes,
            )?;
        }
        if let Some(writer) = &mut self.h5 {
            for (m, &node) in self.monitors.iter_mut().zip(&self.monitor_nodes) {
                *m = self.displacement[node];
            }
            writer.append_step(&Step {
                t,
                displacement: &self.displacement,
                velocity: &self.velocity,
                span_added_tension: h,
                monitors: &self.monitors,
                support_reaction: &self.reactions,
                twist: &self.twist,
                tension,
            })?;
        }
        Ok(())
    }
}

impl Sink for Files {
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], h: &[f64]) -> Result<()> {
        if self.interrupted.load(Ordering::Relaxed) {
            return Err(Error::Interrupted(String::new()));
        }
        if self.csv.is_none() && self.h5.is_none() {
            return Ok(());
        }
        self.map.nodal_into(q, &mut self.displacement);
        self.map.twist_into(q, &mut self.twist);
        if self.h5.is_some() {
            self.map.nodal_into(v, &mut self.velocity);
        }
        self.write(t, (h, &[]), &[])
    }

    fn reactions(&mut self, _t: f64, reactions: &[[f64; 3]]) -> Result<()> {
        self.reactions.copy_from_slice(reactions);
        Ok(())
    }
}

impl SampleSink for Files {
    fn sample(&mut self, s: &Sample) -> Result<()> {
        if self.csv.is_none() && self.h5.is_none() {
            return Ok(());
        }
        self.displacement.copy_from_slice(s.displacement);
        self.velocity.copy_from_slice(s.velocity);
        self.reactions.copy_from_slice(s.reactions);
        let tension = if self.h5.is_some() { s.tension } else { &[] };
        self.write(s.t, (s.added_tension, s.extremes), tension)
    }
}

/// The result files and the caller's own sink, fed the same samples.
pub(super) struct Both<'a> {
    pub(super) files: &'a mut Files,
    pub(super) extra: &'a mut dyn Sink,
}

impl Sink for Both<'_> {
    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], h: &[f64]) -> Result<()> {
        Sink::sample(self.files, t, q, v, h)?;
        self.extra.sample(t, q, v, h)
    }

    fn reactions(&mut self, t: f64, reactions: &[[f64; 3]]) -> Result<()> {
        self.files.reactions(t, reactions)?;
        self.extra.reactions(t, reactions)
    }
}
