//! `gallop ellipses`: the design galloping ellipses of every span and
//! phase, from the static state alone.

use crate::design::{self, ellipses, ellipses::Method};
use crate::error::{Error, OutputError, Result};
use crate::model::line::Line;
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

/// Two wires' ellipses of one rule in one span, side by side.
#[derive(Debug, Serialize)]
struct OverlapRow {
    span: usize,
    method: &'static str,
    /// The two wires' names, in the line's order.
    phases: [String; 2],
    /// The ellipses share area (for AESO: either tilt of either).
    overlap: bool,
    /// m, the least distance between the two outlines; 0 when they overlap.
    gap: f64,
}

#[derive(Debug, Serialize)]
struct EllipsesReport {
    title: String,
    spans: Vec<SpanRow>,
    ellipses: Vec<EllipseRow>,
    /// Every pair of wires of a multi-wire line, per span and rule.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    overlaps: Vec<OverlapRow>,
}

/// m, (y, z) of the conductor at fraction `p` of the span along x.
fn position(span: &SpanState, p: f64) -> [f64; 2] {
    let s = span.catenary.coordinate_at(p * span.length());
    let q = span.point(s);
    [q.y, q.z]
}

/// The report and one plot per span, every wire's ellipses in it.
fn build(
    line: &Line,
    states: &[statics::StaticState],
    methods: &[Method],
) -> (EllipsesReport, Vec<EllipsesPlot>) {
    let phases = design::phases(line, states);
    let mut spans = Vec::new();
    let mut rows = Vec::new();
    let mut overlaps = Vec::new();
    let mut plots = Vec::new();
    for j in 0..phases[0].state.spans.len() {
        let mut placed = Vec::new();
        // Per wire, this span's ellipse of each rule (in `methods` order).
        let mut by_wire: Vec<Vec<ellipses::Placed>> = Vec::new();
        for phase in &phases {
            let span = &phase.state.spans[j];
            let data = ellipses::SpanData {
                sag: span.sag(),
                diameter: phase.section.conductor.diameter,
                bundle: phase.section.bundle.is_some(),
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
            let mut own = Vec::new();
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
                let rule = if m == Method::Toye {
                    format!("TOYE (at {} of the span)", m.station())
                } else {
                    m.name().to_uppercase()
                };
                let label = if line.multi {
                    format!("{} {rule}", phase.name)
                } else {
                    rule
                };
                placed.push(PlacedEllipse {
                    label,
                    ellipse: e,
                    at,
                });
                own.push(ellipses::Placed { ellipse: e, at });
            }
            by_wire.push(own);
        }
        for (a, pa) in phases.iter().enumerate() {
            for (b, pb) in phases.iter().enumerate().skip(a + 1) {
                for (k, &m) in methods.iter().enumerate() {
                    let sep = ellipses::separation(&by_wire[a][k], &by_wire[b][k]);
                    overlaps.push(OverlapRow {
                        span: j + 1,
                        method: m.name(),
                        phases: [pa.name.to_string(), pb.name.to_string()],
                        overlap: sep.overlap,
                        gap: sep.gap,
                    });
                }
            }
        }
        let span = &phases[0].state.spans[j];
        let mid = 0.5 * (span.left[0] + span.right[0]);
        let chord = [
            0.5 * (span.left[1] + span.right[1]),
            0.5 * (span.left[2] + span.right[2]),
        ];
        plots.push(EllipsesPlot {
            title: line.title.clone(),
            span: j + 1,
            ellipses: placed,
            chord,
            ground_z: line.ground.as_ref().map(|g| g.height_at(mid)),
        });
    }
    let report = EllipsesReport {
        title: line.title.clone(),
        spans,
        ellipses: rows,
        overlaps,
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
        "{:>4} {:>6} {:>7} {:>8} {:>8} {:>8} {:>9} {:>8}{}",
        "span",
        "method",
        "station",
        "A [m]",
        "major",
        "minor",
        "offset B",
        "tilt",
        if r.overlaps.is_empty() { "" } else { "  phase" }
    );
    for e in &r.ellipses {
        let tilt = if e.mirrored {
            format!("±{:.2}", e.tilt_deg)
        } else {
            format!("{:.2}", e.tilt_deg)
        };
        let phase = if r.overlaps.is_empty() {
            String::new()
        } else {
            format!("   {}", e.phase)
        };
        println!(
            "{:>4} {:>6} {:>7.2} {:>8.3} {:>8.3} {:>8.3} {:>9.3} {:>8}{phase}",
            e.span, e.method, e.station, e.amplitude, e.major, e.minor, e.offset, tilt
        );
    }
    if r.overlaps.is_empty() {
        println!(
            "(m; major vertical before tilt, B = how far it reaches below the static position, \
             tilt in degrees, + = upper end downwind; one phase: no phase-to-phase overlap to check)"
        );
        return;
    }
    println!(
        "(m; major vertical before tilt, B = how far it reaches below the static position, \
         tilt in degrees, + = upper end downwind)"
    );
    println!();
    println!(
        "{:>4} {:>6} {:>17} {:>9} {:>8}",
        "span", "method", "phases", "gap [m]", "check"
    );
    for o in &r.overlaps {
        println!(
            "{:>4} {:>6} {:>17} {:>9.3} {:>8}",
            o.span,
            o.method,
            format!("{} / {}", o.phases[0], o.phases[1]),
            o.gap,
            if o.overlap { "OVERLAP" } else { "clear" }
        );
    }
    println!(
        "(every pair of wires, the same rule on both; gap: the least distance between the two \
         outlines, both tilts of AESO's)"
    );
}

/// Runs `gallop ellipses`.
pub fn run(args: EllipsesArgs) -> Result<()> {
    let methods =
        Method::select(&args.method).map_err(|e| Error::Usage(format!("--method: {e}")))?;
    let line = Line::from_file(&args.case)?;
    if line.bundle.is_some() {
        // Its wires are one bundle's subconductors, not phases.
        return Err(crate::error::CaseError::Invalid {
            path: args.case.display().to_string(),
            key: "conductor.bundle.model".into(),
            reason: "\"subconductors\": `gallop ellipses` takes the equivalent bundle only \
                     for now (model = \"equivalent\")"
                .into(),
        }
        .into());
    }
    if let Some(dir) = &args.plot {
        crate::output::check_output_dir(dir, "--plot")?;
    }
    let states = super::static_cmd::solve_line(&line)?;
    let (report, plots) = build(&line, &states, &methods);
    for o in report.overlaps.iter().filter(|o| o.overlap) {
        eprintln!(
            "gallop: warning: span {}: the {} ellipses of {} and {} overlap",
            o.span, o.method, o.phases[0], o.phases[1]
        );
    }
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
