//! `gallop stability`: damping of every mode against the mean wind speed,
//! onset speeds, the Den Hartog chart and, over a range of ice angles, the
//! stability map.

use crate::error::OutputError;
use crate::error::{Error, Result};
use crate::mesh::Family;
use crate::model::line::Line;
use crate::model::Section;
use crate::output::model_data::{mesh_data, modes_data, static_series};
use crate::output::{self, CaseInfo, DenHartogData, ResultsHeader};
use crate::stability::{self, den_hartog_chart, Scan, Stability, StabilityOptions};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Points of the Den Hartog chart: every degree.
const CHART_SAMPLES: usize = 360;
/// Most points a range may have.
const MAX_POINTS: usize = 100_000;

/// Options of `gallop stability`.
#[derive(Debug, clap::Args)]
pub struct StabilityArgs {
    /// Case file (TOML) with [aero] and [wind] tables.
    case: PathBuf,
    /// Mean wind speeds START:STOP:STEP in m/s, e.g. 0:30:0.5.
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    wind: String,
    /// Ice angles START:STOP:STEP in degrees for the stability map, e.g.
    /// 0:180:5 (needs an [ice] table).
    #[arg(long, value_name = "START:STOP:STEP", allow_hyphen_values = true)]
    theta: Option<String>,
    /// Modes followed and reported.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    modes: u32,
    /// Undamped modes in the projection basis (at least --modes).
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    basis: u32,
    /// Print JSON (SI units, angles in degrees) instead of tables.
    #[arg(long)]
    json: bool,
    /// HDF5 result file: mesh, statics, modes, damping ratios, Den Hartog.
    #[arg(long, value_name = "FILE.h5")]
    out: Option<PathBuf>,
    /// Write the stability, Den Hartog and modes plots into this directory
    /// (without --out, from a temporary results file there, removed after).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
}

/// `START:STOP:STEP` as the list start, start + step, … ≤ stop.
///
/// # Errors
/// [`Error::Usage`] naming `option` for anything but three finite numbers
/// with start ≤ stop and a positive step, or too many points.
pub fn parse_range(text: &str, option: &str) -> Result<Vec<f64>> {
    let bad = |why: &str| Error::Usage(format!("{option} {text:?}: {why}"));
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(bad("expected START:STOP:STEP, e.g. 0:30:0.5"));
    }
    let mut v = [0.0; 3];
    for (x, p) in v.iter_mut().zip(&parts) {
        *x = p
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| bad(&format!("{p:?} is not a finite number")))?;
    }
    let [start, stop, step] = v;
    if step <= 0.0 {
        return Err(bad("the step must be positive"));
    }
    if start > stop {
        return Err(bad("the start is above the stop"));
    }
    let count = ((stop - start) / step * (1.0 + 1e-12)).floor() + 1.0;
    if count > MAX_POINTS as f64 {
        return Err(bad(&format!("more than {MAX_POINTS} points")));
    }
    let values: Vec<f64> = (0..count as usize)
        .map(|i| start + step * i as f64)
        .collect();
    if values.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad("the step is too small to separate the values"));
    }
    Ok(values)
}

#[derive(Debug, Serialize)]
pub struct ModeReport {
    index: usize,
    /// rad/s, undamped, at the first wind speed.
    omega: f64,
    family: Family,
    symmetry: crate::modal::Symmetry,
    /// 1-based dominant span.
    span: usize,
    structural_damping_ratio: f64,
    /// m/s; null when stable over the whole range.
    onset_speed: Option<f64>,
    min_damping_ratio: f64,
    /// m/s, 1-DOF Den Hartog onset of the dominant span (in-plane modes).
    closed_form_onset: Option<f64>,
    /// A line of several wires: the wire holding the largest share of the
    /// reference mode's kinetic energy (`span` is counted on the wire
    /// holding the dominant span).
    #[serde(skip_serializing_if = "Option::is_none")]
    phase: Option<String>,
    /// A line of several wires: per wire, in the case's order, the fraction
    /// of the reference mode's kinetic energy φᵀMφ it carries (sum 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    participation: Option<Vec<f64>>,
}

#[derive(Debug, Serialize)]
pub struct ChartPoint {
    angle_deg: f64,
    coefficient: f64,
}

#[derive(Debug, Serialize)]
pub struct MapOnset {
    index: usize,
    onset_speed: Option<f64>,
    min_damping_ratio: f64,
}

#[derive(Debug, Serialize)]
pub struct MapPoint {
    theta_deg: f64,
    modes: Vec<MapOnset>,
}

/// What `gallop stability --json` prints.
#[derive(Debug, Serialize)]
pub struct Report {
    title: String,
    /// Ice angle of the case, degrees.
    theta_deg: f64,
    /// Mean angle of attack θ + β of the iced spans, degrees.
    mean_angle_deg: f64,
    /// m/s, the speeds scanned: those asked up to `twist_divergence_speed`.
    wind_speeds: Vec<f64>,
    /// m/s, the first speed asked at which the static twist has no
    /// equilibrium (static torsional divergence); the scan ends before it.
    #[serde(skip_serializing_if = "Option::is_none")]
    twist_divergence_speed: Option<f64>,
    modes: Vec<ModeReport>,
    den_hartog: Vec<ChartPoint>,
    /// Ranges of α (degrees) where dC_L/dα + C_D < 0.
    unstable_ranges_deg: Vec<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    map: Option<Vec<MapPoint>>,
    /// The static state at every scanned speed and onset checked against
    /// the linear model's range (docs/validity.md).
    validity: crate::validity::ScanValidity,
}

/// The map's onsets, one point per scanned ice angle.
fn map_points(scans: &[Scan]) -> Vec<MapPoint> {
    (scans.iter())
        .map(|s| MapPoint {
            theta_deg: s.ice_angle.to_degrees(),
            modes: (s.branches.iter())
                .map(|b| MapOnset {
                    index: b.mode.index,
                    onset_speed: b.onset_speed,
                    min_damping_ratio: b.min_damping_ratio,
                })
                .collect(),
        })
        .collect()
}

fn mode_reports(scan: &Scan) -> Vec<ModeReport> {
    scan.branches
        .iter()
        .map(|b| ModeReport {
            index: b.mode.index,
            omega: b.mode.omega,
            family: b.mode.family,
            symmetry: b.mode.symmetry,
            span: b.mode.span + 1,
            structural_damping_ratio: b.structural_damping_ratio,
            onset_speed: b.onset_speed,
            min_damping_ratio: b.min_damping_ratio,
            closed_form_onset: b.closed_form_onset,
            phase: None,
            participation: None,
        })
        .collect()
}

fn speed(u: Option<f64>) -> String {
    u.map_or("-".into(), |u| format!("{u:.2}"))
}

/// One line: whether every scanned static state and every onset lies in
/// the linear model's range (docs/validity.md); the warnings on stderr say
/// where it does not.
fn print_validity(v: &crate::validity::ScanValidity) {
    if v.valid {
        println!(
            "validity: no suspension string in compression at any scanned speed (docs/validity.md)"
        );
        return;
    }
    let lifted = v.speeds.iter().filter(|s| !s.uplift.is_empty()).count();
    let onsets: Vec<String> = (v.invalid_onsets.iter())
        .map(|o| format!("mode {} at {:.2} m/s", o.mode, o.onset_speed))
        .collect();
    println!(
        "validity: a suspension string in compression at {lifted} of {} speeds{}; the linear \
         model about those states does not hold (docs/validity.md)",
        v.speeds.len(),
        if onsets.is_empty() {
            String::new()
        } else {
            format!(", onsets outside its range: {}", onsets.join(", "))
        }
    );
}

/// The onsets table; `wires` (a line's wire names) adds the phase and
/// participation columns.
fn print_modes(modes: &[ModeReport], wires: &[&str]) {
    print!(
        "{:>4} {:>13} {:>13} {:>4} {:>10} {:>10} {:>12} {:>12}",
        "mode",
        "omega [rad/s]",
        "family",
        "span",
        "zeta_s",
        "min zeta",
        "onset [m/s]",
        "1-DOF [m/s]"
    );
    if !wires.is_empty() {
        print!(" {:>8}", "phase");
        wires.iter().for_each(|w| print!(" {w:>8}"));
    }
    println!();
    for m in modes {
        print!(
            "{:>4} {:>13.5} {:>13} {:>4} {:>10.5} {:>10.5} {:>12} {:>12}",
            m.index,
            m.omega,
            m.family.name(),
            m.span,
            m.structural_damping_ratio,
            m.min_damping_ratio,
            speed(m.onset_speed),
            speed(m.closed_form_onset)
        );
        if let (Some(phase), Some(shares)) = (&m.phase, &m.participation) {
            print!(" {phase:>8}");
            shares.iter().for_each(|s| print!(" {s:>8.4}"));
        }
        println!();
    }
}

/// The angles of attack where the Den Hartog criterion is negative.
fn print_den_hartog(unstable_ranges_deg: &[[f64; 2]]) {
    if unstable_ranges_deg.is_empty() {
        println!("Den Hartog: dC_L/dα + C_D ≥ 0 at every angle of attack");
    } else {
        let ranges: Vec<String> = (unstable_ranges_deg.iter())
            .map(|[a, b]| format!("{a:.1}°..{b:.1}°"))
            .collect();
        println!(
            "Den Hartog: dC_L/dα + C_D < 0 for α in {}",
            ranges.join(", ")
        );
    }
}

fn print_tables(r: &Report) {
    println!("{}", r.title);
    println!(
        "wind {}..{} m/s ({} speeds), ice angle {:.1}°, mean angle of attack {:.1}°",
        r.wind_speeds[0],
        r.wind_speeds[r.wind_speeds.len() - 1],
        r.wind_speeds.len(),
        r.theta_deg,
        r.mean_angle_deg
    );
    if let Some(u) = r.twist_divergence_speed {
        println!(
            "static torsional divergence at {u} m/s: the static twist has no equilibrium there \
             (docs/torsion.md, Which equilibrium), so the scan ends at the speed before it"
        );
    }
    print_modes(&r.modes, &[]);
    print_den_hartog(&r.unstable_ranges_deg);
    print_validity(&r.validity);
    if let Some(map) = &r.map {
        print_map(map);
    }
}

/// The lowest onset at every ice angle of the map.
fn print_map(map: &[MapPoint]) {
    println!("{:>9} {:>12} {:>5}", "theta [°]", "onset [m/s]", "mode");
    for p in map {
        let lowest = p
            .modes
            .iter()
            .filter_map(|m| m.onset_speed.map(|u| (u, m.index)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        match lowest {
            Some((u, k)) => println!("{:>9.1} {:>12.2} {:>5}", p.theta_deg, u, k),
            None => println!("{:>9.1} {:>12} {:>5}", p.theta_deg, "-", "-"),
        }
    }
}

fn write_file(
    path: &Path,
    case: &Path,
    a: &Stability,
    scan: &Scan,
    dh: DenHartogData,
) -> Result<()> {
    let header = ResultsHeader {
        case: CaseInfo {
            title: a.section.title.clone(),
            source: case.display().to_string(),
            text: a.section.source.clone(),
            parameters: Vec::new(),
        },
        mesh: mesh_data(&a.model.mesh),
        statics: static_series(&a.state),
        modes: Some(modes_data(&a.model, &a.basis)),
        stability: Some(scan.data()),
        den_hartog: Some(dh),
    };
    output::write_results(path, &header).map(|_| ())
}

/// A stability scan as `gallop stability` computes it: the report, the
/// analysis (state, model, basis) and the scan with every branch's damping
/// curve.
#[derive(Debug)]
pub struct Computed {
    pub report: Report,
    pub analysis: Stability,
    pub scan: Scan,
    pub chart: crate::stability::DenHartogChart,
}

/// The stability of `section` over `speeds` (m/s, ascending, not negative),
/// `modes` modes followed on a basis of `basis`; with `thetas_deg`, the
/// onsets over those ice angles too (the map).
///
/// # Errors
/// A case without `[aero]`, `[wind]` (or `[ice]` for the map); the
/// statics' or the eigensolvers' error; [`OutputError::NonFiniteMode`].
pub fn compute(
    section: &Section,
    speeds: &[f64],
    thetas_deg: Option<&[f64]>,
    modes: usize,
    basis: usize,
) -> Result<Computed> {
    let options = StabilityOptions {
        modes,
        basis,
        ..StabilityOptions::default()
    };
    // The map first: a case without [ice] fails before any other work.
    let map = thetas_deg
        .map(|t| {
            let angles: Vec<f64> = t.iter().map(|d| d.to_radians()).collect();
            stability::stability_map(section, speeds, &angles, options)
        })
        .transpose()?;
    let hint = |e: Error| crate::validity::plausibility::hint(e, section);
    let analysis = Stability::prepare(section.clone(), speeds[0], options).map_err(hint)?;
    super::warn_implausible(&analysis.section, Some(&analysis.state));
    let scan = analysis.scan(speeds)?;
    let validity = crate::validity::scan_validity(&analysis.section, &scan)?;
    let section = &analysis.section;
    let coefficients = section.aero.as_ref().expect("checked by prepare");
    let chart = den_hartog_chart(coefficients, CHART_SAMPLES);
    let incidence = section.wind.as_ref().map_or(0.0, |w| w.incidence);
    let report = Report {
        title: section.title.clone(),
        theta_deg: scan.ice_angle.to_degrees(),
        mean_angle_deg: (scan.ice_angle + incidence).to_degrees(),
        wind_speeds: scan.speeds.clone(),
        twist_divergence_speed: scan.twist_divergence_speed,
        modes: mode_reports(&scan),
        den_hartog: chart
            .alpha
            .iter()
            .zip(&chart.coefficient)
            .map(|(a, c)| ChartPoint {
                angle_deg: a.to_degrees(),
                coefficient: *c,
            })
            .collect(),
        unstable_ranges_deg: chart
            .unstable
            .iter()
            .map(|r| [r.start.to_degrees(), r.end.to_degrees()])
            .collect(),
        map: map.as_deref().map(map_points),
        validity,
    };
    if let Some(bad) = report
        .modes
        .iter()
        .find(|m| !(m.omega.is_finite() && m.min_damping_ratio.is_finite()))
    {
        return Err(OutputError::NonFiniteMode { index: bad.index }.into());
    }
    Ok(Computed {
        report,
        analysis,
        scan,
        chart,
    })
}

/// Runs `gallop stability`.
pub fn run(args: StabilityArgs) -> Result<()> {
    let speeds = parse_range(&args.wind, "--wind")?;
    if speeds[0] < 0.0 {
        return Err(Error::Usage(format!(
            "--wind {:?}: wind speeds must not be negative",
            args.wind
        )));
    }
    let thetas = args
        .theta
        .as_deref()
        .map(|t| parse_range(t, "--theta"))
        .transpose()?;
    if args.basis < args.modes {
        return Err(Error::Usage(format!(
            "--basis {} is smaller than --modes {}",
            args.basis, args.modes
        )));
    }
    let line = Line::from_file(&args.case)?;
    if line.multi {
        return run_line(&args, &line, &speeds, thetas.as_deref());
    }
    let section = line.wires.into_iter().next().expect("one wire").section;
    super::resources::check(&section, super::resources::Work::Setup)?;
    let out = super::output_paths(args.out.clone(), args.plot.as_deref(), &args.case)?;
    let Computed {
        report,
        analysis,
        scan,
        chart,
    } = compute(
        &section,
        &speeds,
        thetas.as_deref(),
        args.modes as usize,
        args.basis as usize,
    )?;
    if let Some(path) = &out {
        let dh = DenHartogData {
            alpha: chart.alpha.clone(),
            criterion: chart.coefficient.clone(),
        };
        write_file(path, &args.case, &analysis, &scan, dh)?;
    }
    for line in &report.validity.warnings {
        eprintln!("gallop: warning: {line}");
    }
    if args.json {
        let text = serde_json::to_string_pretty(&report).map_err(OutputError::from)?;
        println!("{text}");
    } else {
        print_tables(&report);
    }
    if let (Some(dir), Some(path)) = (&args.plot, &out) {
        for p in output::plot::standard_set(path, dir)? {
            if !args.json {
                println!("wrote {}", p.display());
            }
        }
    }
    super::remove_plot_source(out.as_deref(), args.plot.as_deref())?;
    Ok(())
}

/// What `gallop stability --json` prints for a line of several wires
/// (`[[phase]]`): the onsets of the whole line's modes, each with its
/// share per wire, and the validity of every wire's static states.
#[derive(Debug, Serialize)]
pub struct LineReport {
    title: String,
    /// The wires' names, in the case's order (the order of
    /// `participation`).
    phases: Vec<String>,
    /// Ice angle of the first wire, degrees.
    theta_deg: f64,
    /// Mean angle of attack θ + β of its iced spans, degrees.
    mean_angle_deg: f64,
    wind_speeds: Vec<f64>,
    /// m/s, the first speed whose statics have no equilibrium (static
    /// torsional divergence); the scan ends at the speed before it.
    twist_divergence_speed: Option<f64>,
    modes: Vec<ModeReport>,
    /// Ranges of α (degrees) where dC_L/dα + C_D < 0, of the first wire's
    /// table (the line shares `[aero]`).
    unstable_ranges_deg: Vec<[f64; 2]>,
    /// Per wire, its static states checked against the linear model's
    /// range at every scanned speed and onset.
    validity: Vec<WireValidity>,
    /// With `--theta`: the onsets at every ice angle, every iced wire's
    /// ice at that angle.
    #[serde(skip_serializing_if = "Option::is_none")]
    map: Option<Vec<MapPoint>>,
}

/// One wire's [`crate::validity::ScanValidity`].
#[derive(Debug, Serialize)]
pub struct WireValidity {
    phase: String,
    #[serde(flatten)]
    validity: crate::validity::ScanValidity,
}

/// A line's stability scan as `gallop stability` computes it.
#[derive(Debug)]
pub struct LineComputed {
    pub report: LineReport,
    pub analysis: Stability,
    pub scan: Scan,
}

/// The stability of the whole `line` (its wires joined by its interphase
/// spacers) over `speeds` (m/s, ascending, not negative): `modes` modes
/// followed on a basis of `basis`, each with its share per wire; with
/// `thetas_deg`, the onsets over those ice angles too (the map).
///
/// # Errors
/// As [`compute`], for any wire.
pub fn compute_line(
    line: &Line,
    speeds: &[f64],
    thetas_deg: Option<&[f64]>,
    modes: usize,
    basis: usize,
) -> Result<LineComputed> {
    if line.bundle.is_some() && thetas_deg.is_some() {
        // The map re-solves each ice angle wire by wire.
        return Err(Error::Usage(
            "--theta: not yet for a bundle as subconductors (conductor.bundle.model = \
             \"subconductors\"); the scan at the case's ice angle takes it"
                .into(),
        ));
    }
    for w in &line.wires {
        super::resources::check(&w.section, super::resources::Work::Setup)?;
    }
    let options = StabilityOptions {
        modes,
        basis,
        ..StabilityOptions::default()
    };
    let sections: Vec<Section> = line.wires.iter().map(|w| w.section.clone()).collect();
    // The map first: a line without ice fails before any other work.
    let map = thetas_deg
        .map(|t| {
            let angles: Vec<f64> = t.iter().map(|d| d.to_radians()).collect();
            stability::stability_map_line(&sections, &line.spacers, speeds, &angles, options)
        })
        .transpose()?;
    let analysis = Stability::prepare_joined(
        &sections,
        &line.spacers,
        line.bundle.as_ref(),
        speeds[0],
        options,
    )?;
    let wires = analysis.line.as_ref().expect("a line's analysis");
    for (section, state) in wires.sections.iter().zip(&wires.states) {
        super::warn_implausible(section, Some(state));
    }
    let scan = analysis.scan(speeds)?;
    let validity = (line.wires.iter())
        .map(|w| {
            crate::validity::scan_validity(&w.section, &scan).map(|validity| WireValidity {
                phase: w.name.clone(),
                validity,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let mesh = &analysis.model.mesh;
    let mut reports = mode_reports(&scan);
    for (k, m) in reports.iter_mut().enumerate() {
        let shares = analysis.model.line_shares(analysis.basis.shapes.col(k));
        let phase = (0..shares.len())
            .max_by(|&a, &b| shares[a].total_cmp(&shares[b]))
            .expect("a wire");
        let span = scan.branches[k].mode.span;
        m.span = span - mesh.line(mesh.line_of_span(span)).spans.start + 1;
        m.phase = Some(line.wires[phase].name.clone());
        m.participation = Some(shares);
    }
    let section = &analysis.section;
    let coefficients = section.aero.as_ref().expect("checked by prepare");
    let chart = den_hartog_chart(coefficients, CHART_SAMPLES);
    let incidence = section.wind.as_ref().map_or(0.0, |w| w.incidence);
    let report = LineReport {
        title: line.title.clone(),
        phases: line.wires.iter().map(|w| w.name.clone()).collect(),
        theta_deg: scan.ice_angle.to_degrees(),
        mean_angle_deg: (scan.ice_angle + incidence).to_degrees(),
        wind_speeds: speeds.to_vec(),
        twist_divergence_speed: scan.twist_divergence_speed,
        modes: reports,
        unstable_ranges_deg: (chart.unstable.iter())
            .map(|r| [r.start.to_degrees(), r.end.to_degrees()])
            .collect(),
        validity,
        map: map.as_deref().map(map_points),
    };
    if let Some(bad) =
        (report.modes.iter()).find(|m| !(m.omega.is_finite() && m.min_damping_ratio.is_finite()))
    {
        return Err(OutputError::NonFiniteMode { index: bad.index }.into());
    }
    Ok(LineComputed {
        report,
        analysis,
        scan,
    })
}

/// `gallop stability` on a line of several wires: the table or `--json`,
/// with the map over `thetas` (degrees); `--out` and `--plot` are refused
/// (not yet).
fn run_line(
    args: &StabilityArgs,
    line: &Line,
    speeds: &[f64],
    thetas: Option<&[f64]>,
) -> Result<()> {
    for (option, given) in [
        ("--out", args.out.is_some()),
        ("--plot", args.plot.is_some()),
    ] {
        if given {
            return Err(Error::Usage(format!(
                "{option}: not yet for a line of several wires ([[phase]]); the table and \
                 --json give its onsets"
            )));
        }
    }
    let LineComputed {
        report, analysis, ..
    } = compute_line(
        line,
        speeds,
        thetas,
        args.modes as usize,
        args.basis as usize,
    )?;
    for v in &report.validity {
        for warning in &v.validity.warnings {
            eprintln!("gallop: warning: phase `{}`: {warning}", v.phase);
        }
    }
    if args.json {
        let text = serde_json::to_string_pretty(&report).map_err(OutputError::from)?;
        println!("{text}");
        return Ok(());
    }
    let names: Vec<&str> = report.phases.iter().map(String::as_str).collect();
    let (joints, joined) = super::line_joints(line);
    println!(
        "{} ({} wires, {joints}, {} DOFs)",
        report.title,
        names.len(),
        analysis.model.dof_count()
    );
    println!(
        "wind {}..{} m/s ({} speeds), ice angle {:.1}°, mean angle of attack {:.1}°",
        speeds[0],
        speeds[speeds.len() - 1],
        speeds.len(),
        report.theta_deg,
        report.mean_angle_deg
    );
    if let Some(u) = report.twist_divergence_speed {
        println!(
            "static torsional divergence at {u} m/s: the statics have no equilibrium there \
             (docs/torsion.md, Which equilibrium; docs/bundles.md, Onsets of the two \
             formulations), so the scan ends at the speed before it"
        );
    }
    print_modes(&report.modes, &names);
    print_den_hartog(&report.unstable_ranges_deg);
    for v in &report.validity {
        print!("phase {}: ", v.phase);
        print_validity(&v.validity);
    }
    if let Some(map) = &report.map {
        print_map(map);
    }
    println!(
        "phase columns: each wire's share of the reference mode's kinetic energy; the wires \
         are coupled by {joined} only (the towers are rigid)"
    );
    Ok(())
}
