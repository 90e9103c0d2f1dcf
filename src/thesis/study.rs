//! The parametric study of the thesis's chapter 3, run with the thesis's
//! segment (both force models) and with the finite-element span.
//!
//! Grid ([`StudyGrid::chapter_3`]): wind speed U ∈ {5, 6.4, 9.5, 15} m/s,
//! ice angle θ ∈ {0, 25, 90}°, wind incidence β ∈ {0, 30}°, structural
//! damping ζ ∈ {0, 0.01, 0.05, 0.1}, orbits after 5, 15 and 25 s, for the
//! bare coefficients of sec. 2.5 (C_D = 1, C_L = 0.65, no ice) and the iced
//! ones of sec. 4.5.2 (C_D = 1.95, C_L = 0.45, 58 mm² of ice). Both sets are
//! constants, as the thesis gives them: θ then changes nothing in any model
//! (the coefficients do not depend on the angle of attack), which the summary
//! shows.
//!
//! Models ([`StudyModel`]):
//! - the segment with the thesis's linearised forces (eq. 2.61, 2.63, 3.6–3.7)
//!   and with full relative-velocity forces, Table 3.2's frequencies, started
//!   at rest at the still-air equilibrium so that the mean wind acts as a step
//!   load (as in the thesis), RK4 at 1 ms;
//! - the finite-element span `meshes/thesis-bersfort-142m.toml` (full
//!   forces, modal damping: ζ in every computed mode), whose fundamentals
//!   are 0.8 and 2.3 rad/s, far below Table 3.2's 39 rad/s (reading-guide item 4): it starts from the
//!   mean-wind static state displaced along its vertical fundamental (the
//!   mode [`super::reduce`] picks) by [`FE_PERTURBATION_M`], Newmark at
//!   [`FE_DT_S`], and its mid-span orbit is reported about the still-air
//!   equilibrium, like the segment's.
//!
//! Outputs, in the thesis's axes X (downwind) and Y (down): per cell and model
//! an orbit plot (PNG and SVG) with the three durations in three colours, and
//! `summary.csv` with one row per cell, model and duration ([`StudyRow`]).

use super::segment::{simulate_segment, ForceModel, SegmentParams};
use super::ThesisError;
use crate::aero::{Coefficients, Wind};
use crate::error::OutputError;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::model::solver::{InitialKind, Scheme, Solver};
use crate::model::Section;
use crate::orbit::orbit_metrics;
use crate::output::plot::{thesis_orbit, ThesisOrbitPlot};
use crate::statics;
use crate::transient::{Discard, Monitor, Transient};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// m, largest DOF of the finite-element span's initial mode shape.
pub const FE_PERTURBATION_M: f64 = 0.01;
/// s, Newmark step of the finite-element runs (about 1/130 of the vertical
/// fundamental's period).
pub const FE_DT_S: f64 = 0.02;
/// s, RK4 step of the segment runs (the thesis's setting).
pub const SEGMENT_DT_S: f64 = 1e-3;
/// Segment samples kept: every n-th step (1 ms steps, 16 per 0.16 s period).
const SEGMENT_SAMPLE_EVERY: usize = 10;
/// kg/m³, Table 3.1.
const AIR_DENSITY: f64 = 1.25;

/// Which model a row belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StudyModel {
    /// Segment, force model (a).
    SegmentThesis,
    /// Segment, force model (b).
    SegmentFull,
    /// The finite-element span (full forces).
    FiniteElement,
}

impl StudyModel {
    /// Name in file names and the summary: `segment-thesis` (linearised
    /// forces), `segment-full` (relative-velocity forces), `fe-span`.
    pub fn name(self) -> &'static str {
        match self {
            StudyModel::SegmentThesis => "segment-thesis",
            StudyModel::SegmentFull => "segment-full",
            StudyModel::FiniteElement => "fe-span",
        }
    }
}

/// The thesis's two constant coefficient sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CoefficientSet {
    /// Sec. 2.5: C_D = 1, C_L = 0.65, no ice.
    Bare,
    /// Sec. 4.5.2: C_D = 1.95, C_L = 0.45, 58 mm² of ice (Table 3.1).
    Iced,
}

impl CoefficientSet {
    pub fn name(self) -> &'static str {
        match self {
            CoefficientSet::Bare => "bare",
            CoefficientSet::Iced => "iced",
        }
    }

    /// (C_D, C_L).
    pub fn values(self) -> (f64, f64) {
        match self {
            CoefficientSet::Bare => (1.0, 0.65),
            CoefficientSet::Iced => (1.95, 0.45),
        }
    }
}

/// The grid of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyGrid {
    /// m/s.
    pub wind_m_s: Vec<f64>,
    pub theta_deg: Vec<f64>,
    pub beta_deg: Vec<f64>,
    pub damping_ratio: Vec<f64>,
    /// s, increasing; the runs last the longest.
    pub durations_s: Vec<f64>,
    pub coefficients: Vec<CoefficientSet>,
    pub models: Vec<StudyModel>,
}

impl StudyGrid {
    /// The thesis's chapter 3 grid, both coefficient sets, all three models.
    pub fn chapter_3() -> Self {
        Self {
            wind_m_s: vec![5.0, 6.4, 9.5, 15.0],
            theta_deg: vec![0.0, 25.0, 90.0],
            beta_deg: vec![0.0, 30.0],
            damping_ratio: vec![0.0, 0.01, 0.05, 0.1],
            durations_s: vec![5.0, 15.0, 25.0],
            coefficients: vec![CoefficientSet::Bare, CoefficientSet::Iced],
            models: vec![
                StudyModel::SegmentThesis,
                StudyModel::SegmentFull,
                StudyModel::FiniteElement,
            ],
        }
    }

    fn validate(&self) -> Result<()> {
        let bad = |what: &str| Err(Error::Usage(format!("study grid: {what}")));
        let lists = [
            &self.wind_m_s,
            &self.theta_deg,
            &self.beta_deg,
            &self.damping_ratio,
            &self.durations_s,
        ];
        if lists.iter().any(|l| l.is_empty())
            || self.coefficients.is_empty()
            || self.models.is_empty()
        {
            return bad("every list needs at least one value");
        }
        if lists.iter().any(|l| l.iter().any(|v| !v.is_finite())) {
            return bad("values must be finite");
        }
        if self.durations_s.windows(2).any(|w| w[1] <= w[0]) || self.durations_s[0] <= 0.0 {
            return bad("durations must be positive and increasing");
        }
        Ok(())
    }
}

/// One cell of the grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Cell {
    pub coefficients: CoefficientSet,
    pub wind_m_s: f64,
    pub theta_deg: f64,
    pub beta_deg: f64,
    pub damping_ratio: f64,
}

impl Cell {
    fn stem(&self, model: StudyModel) -> String {
        format!(
            "{}_{}_U{}_theta{}_beta{}_zeta{}",
            model.name(),
            self.coefficients.name(),
            self.wind_m_s,
            self.theta_deg,
            self.beta_deg,
            self.damping_ratio
        )
    }
}

/// One row of `summary.csv`: a cell, a model and the orbit up to a duration,
/// in thesis axes (X downwind, Y down), about the still-air equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    pub model: StudyModel,
    #[serde(flatten)]
    pub cell: Cell,
    /// s, the orbit runs from 0 to this time.
    pub duration_s: f64,
    /// m, max − min of X and of Y over the whole record.
    pub range_x_m: f64,
    pub range_y_m: f64,
    /// m, centre of the record's bounding box.
    pub centre_x_m: f64,
    pub centre_y_m: f64,
    /// Quadrants (I: X > 0, Y > 0; II: X < 0, Y > 0; III; IV) holding at
    /// least a tenth of the samples, e.g. "I+IV".
    pub quadrants: String,
    /// Over the last five full cycles ([`crate::orbit`]); `None` when the
    /// record holds fewer than two.
    pub cycles: Option<usize>,
    /// m, peak-to-peak of X and Y over those cycles.
    pub peak_to_peak_x_m: Option<f64>,
    pub peak_to_peak_y_m: Option<f64>,
    /// deg, major axis from +X towards +Y (down), in (−90, 90].
    pub major_axis_deg: Option<f64>,
    /// Minor over major axis.
    pub axis_ratio: Option<f64>,
    /// Hz.
    pub frequency_hz: Option<f64>,
    /// 1/s, amplitude ∝ e^{σt} over those cycles.
    pub growth_rate_1_s: Option<f64>,
    /// 1/s, the segment's largest real part of the eigenvalues linearised
    /// about the mean-wind equilibrium (positive: it gallops); `None` for the
    /// finite-element span.
    pub linear_growth_rate_1_s: Option<f64>,
}

/// What a study wrote.
#[derive(Debug, Clone, Serialize)]
pub struct StudyReport {
    pub rows: Vec<StudyRow>,
    pub summary_csv: PathBuf,
    pub plots: Vec<PathBuf>,
    /// s, wall-clock time.
    pub elapsed_s: f64,
}

/// Cycles the orbit metrics take (the transient's choice).
const CYCLES: usize = crate::transient::METRIC_CYCLES;

/// A time series in thesis axes about the still-air equilibrium.
struct Series {
    t: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    /// 1/s, the segment's linearised growth rate; `None` for the FE span.
    linear_growth: Option<f64>,
}

fn segment_series(cell: &Cell, model: StudyModel, duration: f64) -> Result<Series> {
    let mut p = match cell.coefficients {
        CoefficientSet::Bare => SegmentParams::default(),
        CoefficientSet::Iced => SegmentParams::iced_theta90(),
    };
    let (c_d, c_l) = cell.coefficients.values();
    p.c_d = c_d;
    p.c_l = c_l;
    p.wind_speed_m_s = cell.wind_m_s;
    p.theta_deg = cell.theta_deg;
    p.beta_deg = cell.beta_deg;
    p.damping_ratio = cell.damping_ratio;
    p.duration_s = duration;
    p.dt_s = SEGMENT_DT_S;
    p.sample_every = SEGMENT_SAMPLE_EVERY;
    p.force_model = match model {
        StudyModel::SegmentThesis => ForceModel::ThesisLinearised,
        _ => ForceModel::RelativeVelocity,
    };
    let run = simulate_segment(&p).map_err(ThesisError::into_error)?;
    Ok(Series {
        t: run.samples.iter().map(|s| s.t_s).collect(),
        x: run.samples.iter().map(|s| s.x_m).collect(),
        y: run.samples.iter().map(|s| s.y_m).collect(),
        linear_growth: Some(run.linear_growth_rate_1_s),
    })
}

/// The finite-element span of `cell` from the shipped case `base` (read
/// without `[aero]`, `[wind]`, `[solver]`).
fn fe_section(base: &Section, cell: &Cell, duration: f64) -> Result<Section> {
    let mut s = base.clone();
    let (c_d, c_l) = cell.coefficients.values();
    s.aero = Some(Coefficients::constant(c_d, c_l, 0.0).map_err(|e| Error::Usage(e.to_string()))?);
    s.wind = Some(Wind {
        speed: cell.wind_m_s,
        incidence: cell.beta_deg.to_radians(),
        air_density: AIR_DENSITY,
    });
    s.damping_ratio = cell.damping_ratio;
    match cell.coefficients {
        CoefficientSet::Bare => s.ice = None,
        CoefficientSet::Iced => {
            let ice = s.ice.as_mut().expect("run_study checks the [ice] first");
            ice.angle = cell.theta_deg.to_radians();
        }
    }
    s.solver = Some(Solver {
        scheme: Scheme::Newmark {
            gamma: 0.5,
            beta: 0.25,
        },
        dt: Some(FE_DT_S),
        duration,
        output_every: 1,
        divergence_limit: None,
        load: crate::integrate::newmark::LoadCoupling::default(),
        initial: InitialKind::Mode,
        initial_amplitude: FE_PERTURBATION_M,
        initial_mode: 0,
        geometry: crate::model::solver::Geometry::Linear,
        initial_velocity: Default::default(),
    });
    let vertical = super::reduce::reduce_span(&s, 0)?.vertical.mode;
    if let Some(solver) = s.solver.as_mut() {
        solver.initial_mode = vertical - 1;
    }
    Ok(s)
}

/// m, mid-span static position (y, z) of span 1 of `section` in still air.
fn still_air_midspan(section: &Section) -> Result<[f64; 2]> {
    let mut s = section.clone();
    s.wind = None;
    s.aero = None;
    let state = statics::solve(&s)?;
    let mesh = Mesh::new(&s, &state);
    let n = &mesh.nodes[Monitor::midspan(&mesh, 0).node];
    Ok([n.y, n.z])
}

fn fe_series(base: &Section, cell: &Cell, duration: f64) -> Result<Series> {
    let section = fe_section(base, cell, duration)?;
    let still = still_air_midspan(&section)?;
    let mut transient = Transient::prepare(section)?;
    let outcome = transient.run(&mut Discard, |_| {})?;
    if let Some(e) = outcome.failure {
        return Err(e.into());
    }
    let m = &outcome.monitors[0];
    // Static position under wind, minus still air, plus the motion; thesis
    // axes X = y, Y = −z.
    let (dy, dz) = (m.position[1] - still[0], m.position[2] - still[1]);
    Ok(Series {
        t: m.time.clone(),
        x: m.horizontal.iter().map(|v| dy + v).collect(),
        y: m.vertical.iter().map(|v| -(dz + v)).collect(),
        linear_growth: None,
    })
}

fn quadrants(x: &[f64], y: &[f64]) -> String {
    let mut count = [0usize; 4];
    for (a, b) in x.iter().zip(y) {
        let q = match (*a >= 0.0, *b >= 0.0) {
            (true, true) => 0,
            (false, true) => 1,
            (false, false) => 2,
            (true, false) => 3,
        };
        count[q] += 1;
    }
    let names = ["I", "II", "III", "IV"];
    let n = x.len().max(1);
    let kept: Vec<&str> = (0..4)
        .filter(|&q| 10 * count[q] >= n)
        .map(|q| names[q])
        .collect();
    kept.join("+")
}

fn row(model: StudyModel, cell: &Cell, duration: f64, s: &Series) -> StudyRow {
    let end = s.t.partition_point(|&t| t <= duration + 1e-9);
    let (t, x, y) = (&s.t[..end], &s.x[..end], &s.y[..end]);
    let range = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (hi - lo, 0.5 * (hi + lo))
    };
    let ((rx, cx), (ry, cy)) = (range(x), range(y));
    // orbit_metrics works in (horizontal, up): z = −Y.
    let up: Vec<f64> = y.iter().map(|v| -v).collect();
    let m = orbit_metrics(t, x, &up, CYCLES);
    StudyRow {
        model,
        cell: *cell,
        duration_s: duration,
        range_x_m: rx,
        range_y_m: ry,
        centre_x_m: cx,
        centre_y_m: cy,
        quadrants: quadrants(x, y),
        cycles: m.map(|m| m.cycles),
        peak_to_peak_x_m: m.map(|m| m.horizontal_peak_to_peak),
        peak_to_peak_y_m: m.map(|m| m.vertical_peak_to_peak),
        // Towards +Y (down) is towards −z.
        major_axis_deg: m.map(|m| {
            let a = -m.ellipse.tilt_deg;
            if a <= -90.0 {
                a + 180.0
            } else {
                a
            }
        }),
        axis_ratio: m.map(|m| {
            if m.ellipse.major > 0.0 {
                m.ellipse.minor / m.ellipse.major
            } else {
                0.0
            }
        }),
        frequency_hz: m.map(|m| m.frequency),
        growth_rate_1_s: m.map(|m| m.growth_rate),
        linear_growth_rate_1_s: s.linear_growth,
    }
}

fn plot(
    dir: &Path,
    model: StudyModel,
    cell: &Cell,
    durations: &[f64],
    s: &Series,
) -> Result<Vec<PathBuf>> {
    let mut curves = Vec::new();
    let mut from = 0.0;
    for &d in durations {
        let (a, b) = (
            s.t.partition_point(|&t| t < from - 1e-9),
            s.t.partition_point(|&t| t <= d + 1e-9),
        );
        curves.push((
            format!("{from} to {d} s"),
            s.x[a..b].to_vec(),
            s.y[a..b].to_vec(),
        ));
        from = d;
    }
    let title = format!(
        "{} {}: U {} m/s, theta {}, beta {} deg, zeta {}",
        model.name(),
        cell.coefficients.name(),
        cell.wind_m_s,
        cell.theta_deg,
        cell.beta_deg,
        cell.damping_ratio
    );
    let figure = ThesisOrbitPlot { title, curves };
    let stem = cell.stem(model);
    ["png", "svg"]
        .iter()
        .map(|ext| {
            let path = dir.join(format!("{stem}.{ext}"));
            thesis_orbit(&path, &figure).map(|()| path)
        })
        .collect()
}

fn csv(rows: &[StudyRow]) -> String {
    let mut s = String::from(
        "model,coefficients,wind_m_s,theta_deg,beta_deg,damping_ratio,duration_s,\
         range_x_m,range_y_m,centre_x_m,centre_y_m,quadrants,cycles,peak_to_peak_x_m,\
         peak_to_peak_y_m,major_axis_deg,axis_ratio,frequency_hz,growth_rate_1_s,\
         linear_growth_rate_1_s\n",
    );
    let opt = |v: Option<f64>| v.map_or(String::new(), |v| format!("{v:.6e}"));
    for r in rows {
        let c = &r.cell;
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{},{},{},{},{},{},{}",
            r.model.name(),
            c.coefficients.name(),
            c.wind_m_s,
            c.theta_deg,
            c.beta_deg,
            c.damping_ratio,
            r.duration_s,
            r.range_x_m,
            r.range_y_m,
            r.centre_x_m,
            r.centre_y_m,
            r.quadrants,
            r.cycles.map_or(String::new(), |c| c.to_string()),
            opt(r.peak_to_peak_x_m),
            opt(r.peak_to_peak_y_m),
            opt(r.major_axis_deg),
            opt(r.axis_ratio),
            opt(r.frequency_hz),
            opt(r.growth_rate_1_s),
            opt(r.linear_growth_rate_1_s),
        );
    }
    s
}

/// Runs `grid` in parallel (rayon over cells and models), with the
/// finite-element span read from `fe_case`, and writes `summary.csv` and the
/// plots (under `plots/`) into the existing or new directory `out`.
///
/// # Errors
/// [`Error::Usage`] for an empty or non-finite grid; [`Error::Output`] if a
/// file cannot be written; any failure of a run (segment, statics, modes,
/// integration), naming nothing more than the run's own error.
pub fn run_study(grid: &StudyGrid, fe_case: &Path, out: &Path) -> Result<StudyReport> {
    let start = std::time::Instant::now();
    grid.validate()?;
    let base = Section::from_file(fe_case)?;
    // Checked before any case runs, not when the first iced case does.
    if grid.coefficients.contains(&CoefficientSet::Iced) && base.ice.is_none() {
        return Err(Error::Usage(format!(
            "{}: the iced study needs the case's [ice]",
            base.label
        )));
    }
    let plots_dir = out.join("plots");
    std::fs::create_dir_all(&plots_dir).map_err(|source| OutputError::Io {
        path: plots_dir.clone(),
        action: "create",
        source,
    })?;
    let mut jobs = Vec::new();
    for &coefficients in &grid.coefficients {
        for &wind_m_s in &grid.wind_m_s {
            for &theta_deg in &grid.theta_deg {
                for &beta_deg in &grid.beta_deg {
                    for &damping_ratio in &grid.damping_ratio {
                        let cell = Cell {
                            coefficients,
                            wind_m_s,
                            theta_deg,
                            beta_deg,
                            damping_ratio,
                        };
                        for &model in &grid.models {
                            jobs.push((cell, model));
                        }
                    }
                }
            }
        }
    }
    let longest = *grid.durations_s.last().expect("validated");
    let results: Vec<Result<(Vec<StudyRow>, Vec<PathBuf>)>> = jobs
        .par_iter()
        .map(|(cell, model)| {
            let series = match model {
                StudyModel::FiniteElement => fe_series(&base, cell, longest)?,
                _ => segment_series(cell, *model, longest)?,
            };
            let rows = grid
                .durations_s
                .iter()
                .map(|&d| row(*model, cell, d, &series))
                .collect();
            let files = plot(&plots_dir, *model, cell, &grid.durations_s, &series)?;
            Ok((rows, files))
        })
        .collect();
    let mut rows = Vec::new();
    let mut plots = Vec::new();
    for r in results {
        let (r, p) = r?;
        rows.extend(r);
        plots.extend(p);
    }
    let summary_csv = out.join("summary.csv");
    crate::output::write_text(&summary_csv, &csv(&rows))?;
    Ok(StudyReport {
        rows,
        summary_csv,
        plots,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}
