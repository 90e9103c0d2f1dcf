//! [`ResultWriter`]: the transient streamed to the results file a chunk of
//! steps at a time, and the chunk size of its per-step fields.

use super::atomic::incomplete_path;
use super::header::{add_header, validate_header};
use super::{
    as_i64, as_u64, check_finite, describe, f64_dataset, i64_dataset, invalid, meshio, param_attr,
    string_dataset, summary, vstr, write_atomically, write_sidecar, WrittenFiles, CHUNK_VALUES,
    DEFLATE_LEVEL, ELEMENT_ADDED_TENSION, MAX_CHUNK_VALUES, SPAN_ADDED_TENSION, TENSION, TWIST,
};
use crate::error::OutputError;
use crate::error::Result;
use crate::orbit::Extremes;
use crate::output::xdmf;
use crate::output::{output_error, ParamValue, ResultsHeader, TransientSetup};
use hdf5_pure::{
    AttrValue, File, FileAccessProperties, FileBuilder, GroupBuilder, MaxExtent, SyncPolicy,
};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Values per chunk of a rank-1 per-step field with `row` values per step,
/// written `chunk_steps` steps at a time: those steps whole when they fit in
/// [`MAX_CHUNK_VALUES`]. A wider step (`chunk_steps` is then 1) is split into
/// `k` equal chunks of at most [`CHUNK_VALUES`], `k` a divisor of `row` between
/// the fewest chunks `k0` and `2 k0`, so that every step starts a chunk; a
/// `row` without such a divisor gets chunks of `⌈row / k0⌉`, and each step's
/// append then re-encodes the partial chunk it starts in.
pub fn chunk_values(row: usize, chunk_steps: usize) -> usize {
    let whole = (row * chunk_steps).max(1);
    if whole <= MAX_CHUNK_VALUES {
        return whole;
    }
    let k0 = row.div_ceil(CHUNK_VALUES);
    (k0..=2 * k0)
        .find(|&k| row.is_multiple_of(k))
        .map_or(row.div_ceil(k0), |k| row / k)
}

/// Buffers of the steps not yet in the file.
#[derive(Debug, Default)]
struct Pending {
    time: Vec<f64>,
    displacement: Vec<f64>,
    velocity: Vec<f64>,
    span_added_tension: Vec<f64>,
    element_added_tension: Vec<f64>,
    monitors: Vec<f64>,
    support_reaction: Vec<f64>,
    twist: Vec<f64>,
    tension: Vec<f64>,
}

impl Pending {
    fn clear(&mut self) {
        self.time.clear();
        self.displacement.clear();
        self.velocity.clear();
        self.span_added_tension.clear();
        self.element_added_tension.clear();
        self.monitors.clear();
        self.support_reaction.clear();
        self.twist.clear();
        self.tension.clear();
    }
}

/// One output step of a transient ([`ResultWriter::append_step`]).
#[derive(Debug, Clone, Copy)]
pub struct Step<'a> {
    /// s.
    pub t: f64,
    /// m, per node (x, y, z), from the static state.
    pub displacement: &'a [[f64; 3]],
    /// m/s, per node.
    pub velocity: &'a [[f64; 3]],
    /// N, per span, the added chord tension h* (not the total).
    pub span_added_tension: &'a [f64],
    /// m, per monitor of the [`TransientSetup`], its displacement.
    pub monitors: &'a [[f64; 3]],
    /// N, per support of the setup, global (x, y, z).
    pub support_reaction: &'a [[f64; 3]],
    /// rad, per node, its twist ϑ about +x (0 at a node without a twist
    /// DOF); one per node in a file whose mesh has twist DOFs (its DOF map
    /// names `twist`), empty otherwise.
    pub twist: &'a [f64],
    /// N, per element, its tension: in a file whose setup asks for it
    /// ([`TransientSetup::element_tension`]), empty otherwise.
    pub tension: &'a [f64],
}

/// Streams a transient to an HDF5 file as the run goes; see the module docs
/// for the layout and the rules on incomplete files.
///
/// ```no_run
/// # use gallop::output::{ResultWriter, ResultsHeader, TransientSetup};
/// # fn demo(header: &ResultsHeader, u: &[[f64; 3]], v: &[[f64; 3]]) -> gallop::Result<()> {
/// let mut w = ResultWriter::create("results.h5".as_ref(), header, &TransientSetup::default())?;
/// w.append(0.0, u, v, &[25_000.0], &[], &[])?;
/// w.finish(&[])?;
/// # Ok(()) }
/// ```
#[derive(Debug)]
pub struct ResultWriter {
    path: PathBuf,
    file: Option<File>,
    nodes: usize,
    spans: usize,
    element_span: Vec<usize>,
    monitors: usize,
    supports: usize,
    /// The mesh has twist DOFs: the file has `/transient/twist`.
    twist: bool,
    /// The file has `/transient/tension`.
    tension: bool,
    chunk_steps: usize,
    pending: Pending,
    steps_written: usize,
    last_written: f64,
    last_appended: f64,
    metrics_after: f64,
    /// Running extremes of each monitor's motion.
    orbits: Vec<Extremes>,
    /// The run's summary and its JSON text, for `/transient/summary`.
    summary: Option<(serde_json::Value, String)>,
}

impl ResultWriter {
    /// Writes the header (`/case`, `/mesh`, `/static`, optional `/modes` …)
    /// and empty `/transient` datasets to `path` (through `path.tmp` and a
    /// rename), then opens it for appending. The file says `complete = 0`
    /// from here until [`finish`](Self::finish).
    ///
    /// # Errors
    ///
    /// [`Error::Output`] naming the path if the header is inconsistent, a
    /// monitor names a node beyond the mesh, or the file cannot be written.
    pub fn create(path: &Path, header: &ResultsHeader, setup: &TransientSetup) -> Result<Self> {
        validate_header(path, header)?;
        let n = header.mesh.nodes.len();
        let e = header.mesh.elements.len();
        let spans = header.mesh.span_count();
        let m = setup.monitors.len();
        if n == 0 {
            return Err(invalid(path, "the mesh has no nodes".to_string()));
        }
        if let Some(bad) = setup.monitors.iter().find(|mi| mi.node >= n) {
            return Err(invalid(
                path,
                format!("monitor `{}` follows node {} of {n}", bad.label, bad.node),
            ));
        }
        if !setup.metrics_after.is_finite() {
            return Err(invalid(path, "metrics_after is not finite".to_string()));
        }
        // Whole steps per chunk, sized by the widest field.
        let widest = [3 * n, 3 * m, e, spans, 3 * setup.supports]
            .into_iter()
            .max()
            .unwrap_or(1);
        let chunk_steps = (CHUNK_VALUES / widest.max(1)).max(1);
        let twist = has_twist(header);
        let mut b = FileBuilder::new();
        add_header(&mut b, header, false);
        b.set_attr("complete", AttrValue::U8(0));
        b.set_attr("status", vstr("running"));
        b.set_attr("steps_written", AttrValue::U64(0));
        // 0 with no step written; NaN would read as a result.
        b.set_attr("last_time", AttrValue::F64(0.0));
        add_transient(&mut b, chunk_steps, [n, e, spans], twist, setup);
        write_atomically(b, path)?;
        // A sidecar or meshio series left by an earlier run would describe
        // other steps.
        let series = meshio::series_path(path);
        for old in [
            xdmf::sidecar_path(path),
            xdmf::sidecar_path(&series),
            series,
        ] {
            match std::fs::remove_file(&old) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                    return Err(output_error(
                        path,
                        format!("cannot remove the old {}: {e}", old.display()),
                    ))
                }
                _ => {}
            }
        }
        let file = File::open_rw_with_options(
            path,
            FileAccessProperties::new().with_sync_policy(SyncPolicy::OnClose),
        )
        .map_err(|e| output_error(path, format!("cannot reopen for appending: {e}")))?;
        Ok(ResultWriter {
            path: path.to_path_buf(),
            file: Some(file),
            nodes: n,
            spans,
            element_span: header.mesh.element_span.clone(),
            monitors: m,
            supports: setup.supports,
            twist,
            tension: setup.element_tension,
            chunk_steps,
            pending: Pending::default(),
            steps_written: 0,
            last_written: f64::NAN,
            last_appended: f64::NEG_INFINITY,
            metrics_after: setup.metrics_after,
            orbits: vec![Extremes::EMPTY; m],
            summary: None,
        })
    }

    /// Keeps `summary` (any `Serialize` value: `gallop run` gives the summary
    /// `--json` prints) to be stored under `/transient/summary` when the file
    /// is closed ([`finish`](Self::finish), [`mark_incomplete`](Self::mark_incomplete)
    /// or a drop), in the commit that sets `complete`: its JSON text as the
    /// attribute `json`, and its members as groups and attributes (the
    /// mapping is in docs/output.md). A second call replaces the first.
    ///
    /// # Errors
    ///
    /// [`Error::Output`] if the value does not serialise to JSON.
    pub fn set_summary<S: Serialize + ?Sized>(&mut self, summary: &S) -> Result<()> {
        let fail = |e: serde_json::Error| output_error(&self.path, format!("the summary: {e}"));
        let text = serde_json::to_string_pretty(summary).map_err(fail)?;
        let value = serde_json::to_value(summary).map_err(fail)?;
        self.summary = Some((value, text));
        Ok(())
    }

    /// Output steps buffered a chunk at a time (the writer's memory is this
    /// many steps of every field, whatever the run length).
    pub fn chunk_steps(&self) -> usize {
        self.chunk_steps
    }

    /// Records one output step. `displacement` and `velocity` (m, m/s) are
    /// relative to the static state, one entry per node; `span_tension_h`
    /// (N, the added chord tension h*, not the total) has one entry per span; `monitors` (m) one displacement per
    /// monitor of the [`TransientSetup`]; `support_reaction` (N, global
    /// (x, y, z)) one per support of the setup (none for a setup without
    /// supports). A file with twist DOFs takes [`Self::append_step`].
    ///
    /// # Errors
    ///
    /// As [`Self::append_step`] (without the twist).
    pub fn append(
        &mut self,
        t: f64,
        displacement: &[[f64; 3]],
        velocity: &[[f64; 3]],
        span_tension_h: &[f64],
        monitors: &[[f64; 3]],
        support_reaction: &[[f64; 3]],
    ) -> Result<()> {
        self.append_step(&Step {
            t,
            displacement,
            velocity,
            span_added_tension: span_tension_h,
            monitors,
            support_reaction,
            twist: &[],
            tension: &[],
        })
    }

    /// Records one output step ([`Step`] gives each field's length).
    ///
    /// # Errors
    ///
    /// [`Error::Output`] if a length is wrong, a value is not finite (the
    /// step is then not recorded, so the file stays clean for
    /// [`mark_incomplete`](Self::mark_incomplete)), time does not increase, or
    /// the file cannot be written.
    pub fn append_step(&mut self, step: &Step) -> Result<()> {
        let Step {
            t,
            displacement,
            velocity,
            span_added_tension: span_tension_h,
            monitors,
            support_reaction,
            twist,
            tension,
        } = *step;
        let path = self.path.clone();
        let lengths = [
            ("displacement", displacement.len(), self.nodes),
            ("velocity", velocity.len(), self.nodes),
            ("span_tension_h", span_tension_h.len(), self.spans),
            ("monitors", monitors.len(), self.monitors),
            ("support_reaction", support_reaction.len(), self.supports),
            (
                "twist",
                twist.len(),
                if self.twist { self.nodes } else { 0 },
            ),
            (
                "tension",
                tension.len(),
                if self.tension {
                    self.element_span.len()
                } else {
                    0
                },
            ),
        ];
        for (what, got, want) in lengths {
            if got != want {
                return Err(invalid(
                    &path,
                    format!("at t = {t} s: {got} values of {what}, expected {want}"),
                ));
            }
        }
        if !t.is_finite() || t <= self.last_appended {
            return Err(invalid(
                &path,
                format!("time {t} s does not follow {} s", self.last_appended),
            ));
        }
        let at = |what: &str| format!("{what} at t = {t} s");
        check_finite(
            &path,
            &at("displacement"),
            displacement.iter().flatten().copied(),
        )?;
        check_finite(&path, &at("velocity"), velocity.iter().flatten().copied())?;
        check_finite(&path, &at("span_tension_h"), span_tension_h.iter().copied())?;
        check_finite(&path, &at("monitors"), monitors.iter().flatten().copied())?;
        check_finite(
            &path,
            &at("support_reaction"),
            support_reaction.iter().flatten().copied(),
        )?;
        check_finite(&path, &at("twist"), twist.iter().copied())?;
        check_finite(&path, &at("tension"), tension.iter().copied())?;
        if self.file.is_none() {
            return Err(output_error(&path, "the writer is already closed"));
        }
        let p = &mut self.pending;
        p.time.push(t);
        p.displacement.extend(displacement.iter().flatten());
        p.velocity.extend(velocity.iter().flatten());
        p.span_added_tension.extend_from_slice(span_tension_h);
        p.element_added_tension.extend(
            self.element_span
                .iter()
                .map(|&s| span_tension_h.get(s).copied().unwrap_or(f64::NAN)),
        );
        p.monitors.extend(monitors.iter().flatten());
        p.support_reaction.extend(support_reaction.iter().flatten());
        p.twist.extend_from_slice(twist);
        p.tension.extend_from_slice(tension);
        if t >= self.metrics_after {
            for (o, d) in self.orbits.iter_mut().zip(monitors) {
                o.add([d[1], d[2]]);
            }
        }
        self.last_appended = t;
        if self.pending.time.len() >= self.chunk_steps {
            self.flush()?;
        }
        Ok(())
    }

    /// Appends the buffered steps to the file and updates `last_time` and
    /// `steps_written`.
    fn flush(&mut self) -> Result<()> {
        let Some(file) = &self.file else {
            return Ok(());
        };
        if self.pending.time.is_empty() {
            return Ok(());
        }
        let path = &self.path;
        let p = &self.pending;
        let mut fields: Vec<(&str, &[f64])> = vec![
            ("transient/displacement", &p.displacement),
            ("transient/velocity", &p.velocity),
            (SPAN_ADDED_TENSION, &p.span_added_tension),
            (ELEMENT_ADDED_TENSION, &p.element_added_tension),
        ];
        if self.monitors > 0 {
            fields.push(("transient/monitors/displacement", &p.monitors));
        }
        if self.supports > 0 {
            fields.push(("transient/support_reaction", &p.support_reaction));
        }
        if self.twist {
            fields.push((TWIST, &p.twist));
        }
        if self.tension {
            fields.push((TENSION, &p.tension));
        }
        // `time` last: its length is the number of complete steps.
        fields.push(("transient/time", &p.time));
        for (name, data) in fields {
            if data.is_empty() {
                continue;
            }
            let mut ds = file
                .dataset(name)
                .map_err(|e| output_error(path, format!("{name}: {e}")))?;
            ds.append(data)
                .map_err(|e| output_error(path, format!("cannot append to {name}: {e}")))?;
        }
        if self.monitors > 0 {
            write_orbits(file, path, &self.orbits)?;
        }
        self.steps_written += p.time.len();
        self.last_written = p.time.last().copied().unwrap_or(self.last_written);
        let root = file.root();
        let set = |name: &str, v: AttrValue| {
            root.set_attr(name, v)
                .map_err(|e| output_error(path, format!("attribute {name}: {e}")))
        };
        set("last_time", AttrValue::F64(self.last_written))?;
        set("steps_written", AttrValue::U64(as_u64(self.steps_written)))?;
        file.commit()
            .map_err(|e| output_error(path, format!("cannot commit: {e}")))?;
        self.pending.clear();
        Ok(())
    }

    /// Flushes, writes the orbit metrics and the final attributes, closes
    /// the file and writes the XDMF sidecar.
    fn close(
        &mut self,
        complete: bool,
        status: &str,
        summary: &[(String, ParamValue)],
    ) -> Result<WrittenFiles> {
        let flushed = self.flush();
        let Some(file) = self.file.take() else {
            return Err(output_error(&self.path, "the writer is already closed"));
        };
        let path = self.path.clone();
        let result = (|| {
            flushed?;
            let root = file.root();
            let set = |name: &str, v: AttrValue| {
                root.set_attr(name, v)
                    .map_err(|e| output_error(&path, format!("attribute {name}: {e}")))
            };
            set("complete", AttrValue::U8(u8::from(complete)))?;
            set("status", vstr(status))?;
            set("last_time", AttrValue::F64(self.last_written))?;
            set("steps_written", AttrValue::U64(as_u64(self.steps_written)))?;
            let g = file
                .group("transient")
                .map_err(|e| output_error(&path, format!("/transient: {e}")))?;
            for (key, value) in summary {
                g.set_attr(key, param_attr(value))
                    .map_err(|e| output_error(&path, format!("attribute {key}: {e}")))?;
            }
            if let Some((value, text)) = &self.summary {
                let fail =
                    |e: hdf5_pure::Error| output_error(&path, format!("/transient/summary: {e}"));
                let s = g.create_group("summary").map_err(fail)?;
                s.set_attr("json", vstr(text)).map_err(fail)?;
                match value {
                    serde_json::Value::Object(members) => members
                        .iter()
                        .try_for_each(|(k, v)| summary::stage(&s, k, v))
                        .map_err(fail)?,
                    other => summary::stage(&s, "value", other).map_err(fail)?,
                }
            }
            file.commit()
                .map_err(|e| output_error(&path, format!("cannot commit: {e}")))?;
            file.close()
                .map_err(|e| output_error(&path, format!("cannot close: {e}")))
        })();
        if let Err(e) = result {
            // A file whose status could not be written (a full disk) would
            // still say "running": moved off its name, it cannot pass for a
            // run in progress, nor for a finished one.
            let moved = incomplete_path(&path);
            return Err(match std::fs::rename(&path, &moved) {
                Ok(()) => OutputError::LeftAs {
                    error: Box::new(e),
                    moved,
                }
                .into(),
                Err(_) => e,
            });
        }
        let (xdmf, steps) = write_sidecar(&path)?;
        Ok(WrittenFiles {
            hdf5: path,
            xdmf,
            steps,
        })
    }

    /// Completes the run: flushes, stores the orbit metrics (extremes and
    /// peak-to-peak amplitudes of each monitor after `metrics_after`) and
    /// `summary` (as attributes of `/transient`; a richer summary goes to
    /// `/transient/summary` through [`set_summary`](Self::set_summary)),
    /// sets `complete = 1` and
    /// writes the XDMF sidecar.
    ///
    /// # Errors
    ///
    /// [`Error::Output`] naming the path if the file cannot be written.
    pub fn finish(mut self, summary: &[(String, ParamValue)]) -> Result<WrittenFiles> {
        self.close(true, "finished", summary)
    }

    /// Ends a run that failed or was interrupted: flushes what was recorded,
    /// keeps `complete = 0`, sets `status = "incomplete: <reason>"` and
    /// `last_time` to the last step written, and writes the XDMF sidecar
    /// for the steps written.
    ///
    /// # Errors
    ///
    /// [`Error::Output`] naming the path if the file cannot be written.
    pub fn mark_incomplete(mut self, reason: &str) -> Result<WrittenFiles> {
        self.close(false, &format!("incomplete: {reason}"), &[])
    }
}

impl Drop for ResultWriter {
    /// A writer dropped without [`finish`](ResultWriter::finish) (an early
    /// return on an error, a panic) marks its file incomplete; the error of
    /// that last write has nowhere to go and is dropped.
    fn drop(&mut self) {
        if self.file.is_some() {
            let _ = self.close(
                false,
                "incomplete: the run ended without finishing its output",
                &[],
            );
        }
    }
}

/// Writes the monitors' orbit extremes over the steps recorded so far, so
/// that a file cut short (a killed run) holds the extremes of the steps it
/// holds rather than placeholders.
fn write_orbits(file: &File, path: &Path, orbits: &[Extremes]) -> Result<()> {
    // NaN, the file's missing value, for a monitor without a sample yet.
    let finite = |x: f64| if x.is_finite() { x } else { f64::NAN };
    let each = |value: &dyn Fn(&Extremes) -> f64| orbits.iter().map(|o| finite(value(o))).collect();
    let metrics: [(&str, Vec<f64>); 6] = [
        ("y_min", each(&|o| o.min[0])),
        ("y_max", each(&|o| o.max[0])),
        ("z_min", each(&|o| o.min[1])),
        ("z_max", each(&|o| o.max[1])),
        ("y_peak_to_peak", each(&|o| o.max[0] - o.min[0])),
        ("z_peak_to_peak", each(&|o| o.max[1] - o.min[1])),
    ];
    for (name, values) in metrics {
        let full = format!("transient/monitors/orbit/{name}");
        let mut ds = file
            .dataset(&full)
            .map_err(|e| output_error(path, format!("{full}: {e}")))?;
        ds.write(&values)
            .map_err(|e| output_error(path, format!("cannot write {full}: {e}")))?;
    }
    Ok(())
}

/// The last component of a dataset path.
fn leaf(path: &str) -> &str {
    path.rsplit('/').next().unwrap_or(path)
}

fn appendable(
    g: &mut GroupBuilder,
    name: &str,
    row_shape: &[usize],
    chunk_steps: usize,
    units: &str,
    description: &str,
) {
    let row: usize = row_shape.iter().product();
    let ds = g.create_dataset(name);
    ds.with_f64_data(&[])
        .with_shape(&[0])
        .with_maxshape(&[MaxExtent::Unlimited])
        .with_chunks(&[as_u64(chunk_values(row, chunk_steps))])
        .with_shuffle()
        .with_deflate(DEFLATE_LEVEL);
    describe(ds, units, description);
    let shape: Vec<i64> = row_shape.iter().map(|&s| s as i64).collect();
    ds.set_attr("row_shape", AttrValue::I64Array(shape));
}

/// Whether the header's mesh has twist DOFs (its DOF map names `twist`).
fn has_twist(header: &ResultsHeader) -> bool {
    let twist = crate::mesh::DofKind::Twist.name();
    header.mesh.dofs.names.iter().any(|name| name == twist)
}

/// The empty `/transient` datasets for a mesh of `[nodes, elements, spans]`,
/// `/transient/twist` among them if `twist`.
fn add_transient(
    b: &mut FileBuilder,
    chunk_steps: usize,
    [n, e, spans]: [usize; 3],
    twist: bool,
    setup: &TransientSetup,
) {
    let monitors = &setup.monitors;
    let mut g = b.create_group("transient");
    appendable(
        &mut g,
        "time",
        &[],
        chunk_steps,
        "s",
        "time of each output step",
    );
    appendable(
        &mut g,
        "displacement",
        &[n, 3],
        chunk_steps,
        "m",
        "node displacement from the static state, [step × node × (x, y, z)] flattened row-major",
    );
    appendable(
        &mut g,
        "velocity",
        &[n, 3],
        chunk_steps,
        "m/s",
        "node velocity, [step × node × (x, y, z)] flattened row-major",
    );
    appendable(
        &mut g,
        leaf(SPAN_ADDED_TENSION),
        &[spans],
        chunk_steps,
        "N",
        "h*, the tension the motion adds to the static tension of each span (chord \
         component, uniform along the span; the static tension is under /static), \
         [step × span] flattened row-major",
    );
    appendable(
        &mut g,
        leaf(ELEMENT_ADDED_TENSION),
        &[e],
        chunk_steps,
        "N",
        "h* of the span of each element (as span_added_tension, one value per element \
         for ParaView), [step × element] flattened row-major",
    );
    if setup.supports > 0 {
        appendable(
            &mut g,
            "support_reaction",
            &[setup.supports, 3],
            chunk_steps,
            "N",
            "force of the conductor system on each support (static plus dynamic), \
             [step × support × (x, y, z)] flattened row-major, supports in case order",
        );
    }
    if setup.element_tension {
        appendable(
            &mut g,
            leaf(TENSION),
            &[e],
            chunk_steps,
            "N",
            "tension of each element from its current length (the nonlinear geometry: \
             tension-only, 0 when slack), [step × element] flattened row-major",
        );
    }
    if twist {
        appendable(
            &mut g,
            leaf(TWIST),
            &[n],
            chunk_steps,
            "rad",
            "twist of each node about +x from the static state (counter-clockwise looking \
             from +x towards the origin: +y turns towards +z; 0 at a node without a twist \
             DOF), [step × node] flattened row-major",
        );
    }
    if !monitors.is_empty() {
        let m = monitors.len();
        let mut mg = g.create_group("monitors");
        let labels: Vec<String> = monitors.iter().map(|mi| mi.label.clone()).collect();
        string_dataset(&mut mg, "label", &labels, "label of each monitor");
        let nodes: Vec<usize> = monitors.iter().map(|mi| mi.node).collect();
        let spans: Vec<usize> = monitors.iter().map(|mi| mi.span).collect();
        i64_dataset(
            &mut mg,
            "node",
            &as_i64(&nodes),
            &[m],
            "0-based node of each monitor",
        );
        i64_dataset(
            &mut mg,
            "span",
            &as_i64(&spans),
            &[m],
            "0-based span of each monitor",
        );
        appendable(
            &mut mg,
            "displacement",
            &[m, 3],
            chunk_steps,
            "m",
            "monitor displacement from the static state, [step × monitor × (x, y, z)] flattened row-major",
        );
        let mut og = mg.create_group("orbit");
        let nan = vec![f64::NAN; m];
        for (name, what) in [
            ("y_min", "least horizontal displacement"),
            ("y_max", "largest horizontal displacement"),
            ("z_min", "least vertical displacement"),
            ("z_max", "largest vertical displacement"),
            ("y_peak_to_peak", "horizontal peak-to-peak amplitude"),
            ("z_peak_to_peak", "vertical peak-to-peak amplitude"),
        ] {
            f64_dataset(
                &mut og,
                name,
                &nan,
                &[m],
                "m",
                &format!(
                    "{what} of each monitor after `metrics_after`, over the steps written \
                     (NaN before the first steps after it are)"
                ),
            );
        }
        mg.add_group(og.finish());
        g.add_group(mg.finish());
    }
    b.add_group(g.finish());
}
