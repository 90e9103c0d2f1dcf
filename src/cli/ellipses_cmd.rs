//! `gallop ellipses`: the design galloping ellipses of every span and
//! phase, from the static state alone.

use crate::design::{self, ellipses, ellipses::Method};
use crate::error::{Error, OutputError, Result};
use crate::model::Section;
use crate::output::plot::{EllipsesPlot, PlacedEllipse};
use crate::statics::{self, SpanState};
use serde::Serialize;
use std::path::PathBuf;

/// Options of `gallop ellipses`.
#[derive(Debug, clap::Args)]
pub struct EllipsesArgs {
    /// Case file (TOML), see docs/case-format.md.
    case: PathBuf,
    /// The rule: cigre | aeso | rea | toye | all (see docs/ellipses.md).
    #[arg(long, default_value = "all")]
    method: String,
    /// Print JSON (SI units, metres) instead of a table.
    #[arg(long)]
    json: bool,
    /// Write one plot per span, DIR/ellipses-span-J.png: the ellipses
    /// around the conductor's static position in the plane across the line.
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
}

/// One ellipse of the report, m and degrees.
#[derive(Debug, Serialize)]
struct EllipseRow {
    /// 1-based.
    span: usize,
    phase: String,
    method: &'static str,
    amplitude: f64,
    major: f64,
    minor: f64,
    offset: f64,
    /// degrees from vertical, positive with the upper end downwind (+y).
    tilt_deg: f64,
    /// The rule draws it tilted by +tilt_deg and −tilt_deg.
    mirrored: bool,
    /// Fraction of the span (along x from its left support) where it stands.
    station: f64,
    /// m, (y, z) of the conductor's static position there.
    conductor_y: f64,
    conductor_z: f64,
    /// m, (y, z) of the ellipse's centre (for the +tilt_deg one).
    centre_y: f64,
    centre_z: f64,
}

/// What the rules took of one span and phase.
#[derive(Debug, Serialize)]
struct SpanRow {
    span: usize,
    phase: String,
    length: f64,
    sag: f64,
    diameter: f64,
    swing_deg: f64,
}

#[derive(Debug, Serialize)]
struct EllipsesReport {
    title: String,
    spans: Vec<SpanRow>,
    ellipses: Vec<EllipseRow>,
}

/// m, (y, z) of the conductor at fraction `p` of the span along x.
fn position(span: &SpanState, p: f64) -> [f64; 2] {
    let s = span.catenary.coordinate_at(p * span.length());
    let q = span.point(s);
    [q.y, q.z]
}

/// The report and one plot per span.
fn build(
    section: &Section,
    state: &statics::StaticState,
    methods: &[Method],
) -> (EllipsesReport, Vec<EllipsesPlot>) {
    let mut spans = Vec::new();
    let mut rows = Vec::new();
    let mut plots = Vec::new();
    for phase in design::phases(section, state) {
        for (j, span) in phase.state.spans.iter().enumerate() {
            let data = ellipses::SpanData {
                sag: span.sag(),
                diameter: phase.section.conductor.diameter,
                length: span.length(),
                swing: span.swing_angle(),
            };
            spans.push(SpanRow {
                span: j + 1,
                phase: phase.name.to_string(),
                length: data.length,
                sag: data.sag,
                diameter: data.diameter,
                swing_deg: data.swing.to_degrees(),
            });
            let mut placed = Vec::new();
            for &m in methods {
                let e = ellipses::ellipse(m, &data);
                let at = position(span, m.station());
                let c = e.centre(1.0);
                rows.push(EllipseRow {
                    span: j + 1,
                    phase: phase.name.to_string(),
                    method: m.name(),
                    amplitude: e.amplitude,
                    major: e.major,
                    minor: e.minor,
                    offset: e.offset,
                    tilt_deg: e.tilt.to_degrees(),
                    mirrored: e.mirrored,
                    station: m.station(),
                    conductor_y: at[0],
                    conductor_z: at[1],
                    centre_y: at[0] + c[0],
                    centre_z: at[1] + c[1],
                });
                let label = if m == Method::Toye {
                    format!("TOYE (at {} of the span)", m.station())
                } else {
                    m.name().to_uppercase()
                };
                placed.push(PlacedEllipse {
                    label,
                    ellipse: e,
                    at,
                });
            }
            let mid = 0.5 * (span.left[0] + span.right[0]);
            let chord = [
                0.5 * (span.left[1] + span.right[1]),
                0.5 * (span.left[2] + span.right[2]),
            ];
            plots.push(EllipsesPlot {
                title: section.title.clone(),
                span: j + 1,
                ellipses: placed,
                chord,
                ground_z: section.ground.as_ref().map(|g| g.height_at(mid)),
            });
        }
    }
    let report = EllipsesReport {
        title: section.title.clone(),
        spans,
        ellipses: rows,
    };
    (report, plots)
}

fn print_table(r: &EllipsesReport) {
    println!("{}", r.title);
    println!(
        "{:>4} {:>9} {:>8} {:>9} {:>10}  phase",
        "span", "l [m]", "sag [m]", "D [m]", "swing [deg]"
    );
    for s in &r.spans {
        println!(
            "{:>4} {:>9.3} {:>8.3} {:>9.5} {:>10.2}   {}",
            s.span, s.length, s.sag, s.diameter, s.swing_deg, s.phase
        );
    }
    println!();
    println!(
        "{:>4} {:>6} {:>7} {:>8} {:>8} {:>8} {:>9} {:>8}",
        "span", "method", "station", "A [m]", "major", "minor", "offset B", "tilt"
    );
    for e in &r.ellipses {
        let tilt = if e.mirrored {
            format!("±{:.2}", e.tilt_deg)
        } else {
            format!("{:.2}", e.tilt_deg)
        };
        println!(
            "{:>4} {:>6} {:>7.2} {:>8.3} {:>8.3} {:>8.3} {:>9.3} {:>8}",
            e.span, e.method, e.station, e.amplitude, e.major, e.minor, e.offset, tilt
        );
    }
    println!(
        "(m; major vertical before tilt, B = how far it reaches below the static position, \
         tilt in degrees, + = upper end downwind; one phase: no phase-to-phase overlap to check)"
    );
}

/// Runs `gallop ellipses`.
pub fn run(args: EllipsesArgs) -> Result<()> {
    let methods =
        Method::select(&args.method).map_err(|e| Error::Usage(format!("--method: {e}")))?;
    let section = Section::from_file(&args.case)?;
    if let Some(dir) = &args.plot {
        crate::output::check_output_dir(dir, "--plot")?;
    }
    let state =
        statics::solve(&section).map_err(|e| crate::validity::plausibility::hint(e, &section))?;
    super::warn_implausible(&section, Some(&state));
    let (report, plots) = build(&section, &state, &methods);
    if let Some(dir) = &args.plot {
        for p in &plots {
            let path = dir.join(format!("ellipses-span-{}.png", p.span));
            crate::output::plot::ellipses(&path, p)?;
        }
    }
    if args.json {
        let text = serde_json::to_string_pretty(&report).map_err(OutputError::from)?;
        println!("{text}");
    } else {
        print_table(&report);
    }
    Ok(())
}
