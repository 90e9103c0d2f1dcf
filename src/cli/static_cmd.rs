//! `gallop static`: the sag-tension table of a section.

use crate::design::line::LineClearance;
use crate::error::OutputError;
use crate::error::Result;
use crate::load::bundle_statics::{self, SpacerLoad};
use crate::model::line::{Line, WireKind};
use crate::model::{Section, SupportKind};
use crate::statics::{self, SpanEnd, StaticState};
use serde::Serialize;
use std::path::Path;

/// One span of the report; all values SI (N, m).
#[derive(Debug, Serialize)]
pub struct SpanReport {
    index: usize,
    length: f64,
    iced: bool,
    mass_per_length: f64,
    /// N/m of unstretched length, magnitude of weight plus mean wind force.
    load_per_length: f64,
    horizontal_tension: f64,
    vertical_left: f64,
    vertical_right: f64,
    /// m, from the chord at mid-chord to the conductor, along the load in
    /// the span's plane (vertical without wind).
    sag: f64,
    max_tension: f64,
    max_tension_at: SpanEnd,
    max_tension_ratio: Option<f64>,
    unstretched_length: f64,
    stretched_length: f64,
    lambda_sq: f64,
    /// degrees, tilt of the span's plane from vertical by the mean wind
    /// (positive downwind); `sag` is measured in that plane.
    swing_angle_deg: f64,
    /// rad, static twist at mid-span (torsion on only).
    #[serde(skip_serializing_if = "Option::is_none")]
    twist_mid: Option<f64>,
    /// rad, the span's largest static twist, signed (torsion on only).
    #[serde(skip_serializing_if = "Option::is_none")]
    twist_max: Option<f64>,
    /// degrees, the static angle of attack at mid-span θ + β − ϑ_mid (θ the
    /// ice angle, β the wind's incidence, ϑ_mid `twist_mid`, 0 without
    /// torsion; docs/aerodynamics.md), with `[aero]` and `[wind]` only.
    #[serde(skip_serializing_if = "Option::is_none")]
    alpha_mid_deg: Option<f64>,
    /// The least static clearance to the ground, with a `[ground]` table.
    #[serde(skip_serializing_if = "Option::is_none")]
    ground_clearance: Option<ClearanceReport>,
}

/// A span's least static clearance to the ground, m.
#[derive(Debug, Serialize)]
struct ClearanceReport {
    /// m, conductor to ground (negative below it).
    distance: f64,
    /// m, global (x, y, z) of the conductor's closest point.
    x: f64,
    y: f64,
    z: f64,
    /// m, the ground's height below that point.
    ground_z: f64,
    /// m, `[clearance] phase_to_ground`, if given.
    required: Option<f64>,
    /// distance ≥ required, if required is given.
    pass: Option<bool>,
}

fn clearance_report(section: &Section, span: &statics::SpanState) -> Option<ClearanceReport> {
    let ground = section.ground.as_ref()?;
    let c = crate::design::clearance::ground_clearance(span, ground);
    let required = section.clearance.phase_to_ground;
    Some(ClearanceReport {
        distance: c.distance,
        x: c.at[0],
        y: c.at[1],
        z: c.at[2],
        ground_z: c.ground_z,
        required,
        pass: required.map(|r| c.distance >= r),
    })
}

/// One support of the report.
#[derive(Debug, Serialize)]
pub struct SupportReport {
    index: usize,
    kind: &'static str,
    x: f64,
    y: f64,
    z: f64,
    clamp_x: f64,
    clamp_y: f64,
    clamp_z: f64,
    swing: f64,
    swing_transverse: f64,
}

/// What `gallop static --json` prints.
#[derive(Debug, Serialize)]
pub struct StaticReport {
    title: String,
    spans: Vec<SpanReport>,
    supports: Vec<SupportReport>,
    iterations: usize,
}

/// The report of `section`'s static state `state`.
pub fn report(section: &Section, state: &StaticState) -> StaticReport {
    let iced = |j: usize| section.ice.as_ref().is_some_and(|ice| ice.iced[j]);
    let aero = crate::aero::span_aerodynamics(section);
    let spans = state
        .spans
        .iter()
        .enumerate()
        .map(|(j, s)| {
            let c = &s.catenary;
            let (max_tension, max_tension_at) = s.max_tension();
            let twist = state.span_twist(j, section.elements_per_span);
            SpanReport {
                index: j + 1,
                length: s.length(),
                iced: iced(j),
                mass_per_length: s.mass_per_length,
                load_per_length: s.load[0].hypot(s.load[1]),
                horizontal_tension: c.horizontal,
                vertical_left: c.vertical_left,
                vertical_right: c.vertical_right(),
                sag: c.midspan_sag(),
                max_tension,
                max_tension_at,
                max_tension_ratio: section.conductor.rated_strength.map(|r| max_tension / r),
                unstretched_length: c.unstretched_length,
                stretched_length: c.stretched_length(),
                lambda_sq: c.lambda_sq(),
                swing_angle_deg: s.swing_angle().to_degrees(),
                twist_mid: twist.map(|t| t[0]),
                twist_max: twist.map(|t| t[1]),
                alpha_mid_deg: aero.as_ref().zip(section.wind.as_ref()).map(|(a, wind)| {
                    let twist_mid = twist.map_or(0.0, |t| t[0]);
                    (a[j].static_angle(wind) - twist_mid).to_degrees()
                }),
                ground_clearance: clearance_report(section, s),
            }
        })
        .collect();
    let supports = section
        .supports
        .iter()
        .zip(&state.supports)
        .enumerate()
        .map(|(i, (s, st))| SupportReport {
            index: i + 1,
            kind: match s.kind {
                SupportKind::DeadEnd => "dead-end",
                SupportKind::Suspension { .. } => "suspension",
            },
            x: s.x,
            y: s.y,
            z: s.z,
            clamp_x: st.clamp[0],
            clamp_y: st.clamp[1],
            clamp_z: st.clamp[2],
            swing: st.swing,
            swing_transverse: st.swing_transverse,
        })
        .collect();
    StaticReport {
        title: section.title.clone(),
        spans,
        supports,
        iterations: state.iterations,
    }
}

fn print_table(r: &StaticReport) {
    println!("{}", r.title);
    println!(
        "{:>4} {:>9} {:>4} {:>11} {:>11} {:>11} {:>8} {:>11} {:>5} {:>6} {:>10} {:>10} {:>9} {:>10}",
        "span",
        "l [m]",
        "ice",
        "H [N]",
        "V_left [N]",
        "V_right [N]",
        "sag [m]",
        "T_max [N]",
        "at",
        "T/RTS",
        "L0 [m]",
        "L [m]",
        "lambda^2",
        "tilt [deg]"
    );
    for s in &r.spans {
        let ratio = s
            .max_tension_ratio
            .map_or_else(|| "-".to_string(), |x| format!("{:.3}", x));
        let at = match s.max_tension_at {
            SpanEnd::Left => "left",
            SpanEnd::Right => "right",
        };
        println!(
            "{:>4} {:>9.3} {:>4} {:>11.1} {:>11.1} {:>11.1} {:>8.3} {:>11.1} {:>5} {:>6} {:>10.4} {:>10.4} {:>9.2} {:>10.2}",
            s.index,
            s.length,
            if s.iced { "yes" } else { "no" },
            s.horizontal_tension,
            s.vertical_left,
            s.vertical_right,
            s.sag,
            s.max_tension,
            at,
            ratio,
            s.unstretched_length,
            s.stretched_length,
            s.lambda_sq,
            s.swing_angle_deg
        );
    }
    if r.spans.iter().any(|s| s.swing_angle_deg != 0.0) {
        println!(
            "(sag: from the chord at mid-chord along the load, in the span's plane, which \
             the mean wind tilts from vertical by `tilt`; its vertical part is sag cos(tilt))"
        );
    }
    if r.spans.iter().any(|s| s.alpha_mid_deg.is_some()) {
        println!();
        println!("{:>4} {:>15}", "span", "alpha mid [deg]");
        for s in &r.spans {
            println!("{:>4} {:>15.3}", s.index, s.alpha_mid_deg.unwrap_or(0.0));
        }
        println!(
            "(static angle of attack at mid-span, theta + beta - twist_mid: the ice angle plus \
             the wind's incidence, less the static twist with torsion)"
        );
    }
    if r.spans.iter().any(|s| s.twist_mid.is_some()) {
        println!();
        println!(
            "{:>4} {:>15} {:>15} {:>15} {:>15}",
            "span", "twist mid [rad]", "twist max [rad]", "mid [deg]", "max [deg]"
        );
        for s in &r.spans {
            let (mid, max) = (s.twist_mid.unwrap_or(0.0), s.twist_max.unwrap_or(0.0));
            println!(
                "{:>4} {:>15.6} {:>15.6} {:>15.3} {:>15.3}",
                s.index,
                mid,
                max,
                mid.to_degrees(),
                max.to_degrees()
            );
        }
        println!(
            "(twist: about +x, counter-clockwise looking from +x; under the eccentric ice's \
             weight and, with wind, the mean aerodynamic moment)"
        );
    }
    print_clearances(r);
    println!();
    println!(
        "{:>7} {:>10} {:>9} {:>8} {:>11} {:>11} {:>11} {:>10} {:>10}",
        "support",
        "kind",
        "x [m]",
        "z [m]",
        "clamp x [m]",
        "clamp y [m]",
        "clamp z [m]",
        "swing [m]",
        "across [m]"
    );
    for s in &r.supports {
        println!(
            "{:>7} {:>10} {:>9.3} {:>8.3} {:>11.4} {:>11.4} {:>11.4} {:>10.4} {:>10.4}",
            s.index, s.kind, s.x, s.z, s.clamp_x, s.clamp_y, s.clamp_z, s.swing, s.swing_transverse
        );
    }
}

/// The ground-clearance table, when the case has a `[ground]`.
fn print_clearances(r: &StaticReport) {
    if r.spans.iter().all(|s| s.ground_clearance.is_none()) {
        return;
    }
    println!();
    println!(
        "{:>4} {:>13} {:>9} {:>9} {:>12} {:>9} {:>6}",
        "span", "clearance [m]", "x [m]", "z [m]", "ground z [m]", "need [m]", "check"
    );
    for s in &r.spans {
        let Some(c) = &s.ground_clearance else {
            continue;
        };
        let (need, check) = super::clearance_verdict(c.required, c.pass);
        println!(
            "{:>4} {:>13.3} {:>9.3} {:>9.3} {:>12.3} {:>9} {:>6}",
            s.index, c.distance, c.x, c.z, c.ground_z, need, check
        );
    }
    println!(
        "(static clearance: least distance from the conductor to the ground, in the (x, z) plane)"
    );
}

/// The static state of `section`, a failure carrying the implausible
/// values that likely caused it.
///
/// # Errors
/// The solve's error, hinted.
pub fn solve(section: &Section) -> Result<StaticState> {
    statics::solve(section).map_err(|e| crate::validity::plausibility::hint(e, section))
}

/// The static states of every wire of `line`, in order; a failure names
/// the wire on stderr.
///
/// # Errors
/// The first wire's solve that fails, hinted.
pub fn solve_line(line: &Line) -> Result<Vec<StaticState>> {
    solve_joined(line).map(|(states, _)| states)
}

/// [`solve_line`] with, for a bundle as subconductors, its spacers' loads
/// (solved with the wires joined: [`crate::load::bundle_statics`]).
///
/// # Errors
/// As [`solve_line`].
pub fn solve_joined(line: &Line) -> Result<(Vec<StaticState>, Option<Vec<SpacerLoad>>)> {
    if line.bundle.is_some() {
        let solved = bundle_statics::solve(line)
            .map_err(|e| crate::validity::plausibility::hint(e, &line.wires[0].section))?;
        for (w, state) in line.wires.iter().zip(&solved.states) {
            super::warn_implausible(&w.section, Some(state));
        }
        return Ok((solved.states, Some(solved.spacers)));
    }
    let states = line
        .wires
        .iter()
        .map(|w| {
            let state = solve(&w.section);
            if state.is_err() && line.multi {
                eprintln!("gallop: the statics of wire `{}` failed:", w.name);
            }
            let state = state?;
            super::warn_implausible(&w.section, Some(&state));
            Ok(state)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok((states, None))
}

/// One wire of a multi-wire line's report.
#[derive(Debug, Serialize)]
pub struct WireReport {
    pub name: String,
    pub kind: WireKind,
    #[serde(flatten)]
    pub statics: StaticReport,
}

/// What `gallop static --json` prints for a case with `[[phase]]` tables.
#[derive(Debug, Serialize)]
pub struct LineReport {
    pub title: String,
    pub phases: Vec<WireReport>,
    /// Every span's least clearance between phases, phase to shield wire
    /// and phase to ground (docs/phases.md).
    pub clearances: Vec<LineClearance>,
    /// A bundle as subconductors: the load in every spacer link
    /// (docs/bundles.md § Spacer loads); absent for a line of phases.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spacers: Option<Vec<SpacerLoad>>,
}

fn warn_strength(section: &Section, r: &StaticReport, wire: &str) {
    for s in &r.spans {
        if let (Some(ratio), Some(strength)) =
            (s.max_tension_ratio, section.conductor.rated_strength)
        {
            if ratio > 1.0 {
                eprintln!(
                    "gallop: warning: {wire}span {}: the maximum tension {:.1} N exceeds the rated strength {strength} N",
                    s.index, s.max_tension
                );
            }
        }
    }
}

/// Runs `gallop static`.
pub fn run(case: &Path, json: bool) -> Result<()> {
    let line = Line::from_file(case)?;
    if line.multi {
        return run_line(&line, json);
    }
    let section = &line.wires[0].section;
    let state = solve(section)?;
    super::warn_implausible(section, Some(&state));
    let r = report(section, &state);
    warn_strength(section, &r, "");
    for s in &r.spans {
        if let Some(c) = s
            .ground_clearance
            .as_ref()
            .filter(|c| c.pass == Some(false))
        {
            eprintln!(
                "gallop: warning: span {}: the static clearance to the ground {:.3} m at x = {:.3} m \
                 is below the required {:.3} m ([clearance] phase_to_ground)",
                s.index,
                c.distance,
                c.x,
                c.required.unwrap_or_default()
            );
        }
    }
    if json {
        let text = serde_json::to_string_pretty(&r).map_err(OutputError::from)?;
        println!("{text}");
    } else {
        print_table(&r);
    }
    Ok(())
}

/// `gallop static` of a line of several wires: each wire's table, then the
/// clearances.
fn run_line(line: &Line, json: bool) -> Result<()> {
    let (states, spacers) = solve_joined(line)?;
    let r = report_line(line, &states, spacers);
    for (w, wire) in r.phases.iter().zip(&line.wires) {
        warn_strength(&wire.section, &w.statics, &format!("wire `{}`: ", w.name));
    }
    for c in r.clearances.iter().filter(|c| c.pass == Some(false)) {
        eprintln!(
            "gallop: warning: span {}: the static clearance {} to {} is {:.3} m at x = {:.3} m, \
             below the required {:.3} m ([clearance] {})",
            c.span,
            c.from,
            c.to,
            c.distance,
            c.from_at[0],
            c.required.unwrap_or_default(),
            c.check.name()
        );
    }
    if json {
        let text = serde_json::to_string_pretty(&r).map_err(OutputError::from)?;
        println!("{text}");
    } else {
        print_line(&r);
    }
    Ok(())
}

/// The report of a line of several wires at its static `states` (one per
/// wire, in order) and, for a bundle as subconductors, its `spacers`' loads,
/// as [`solve_joined`] gives them: each wire's report and the clearances.
pub fn report_line(
    line: &Line,
    states: &[StaticState],
    spacers: Option<Vec<SpacerLoad>>,
) -> LineReport {
    let phases = crate::design::phases(line, states);
    let clearances =
        crate::design::line::static_clearances(&phases, line.ground.as_ref(), &line.clearance);
    let wires = (phases.iter())
        .map(|p| WireReport {
            name: p.name.to_string(),
            kind: p.kind,
            statics: report(p.section, p.state),
        })
        .collect();
    LineReport {
        title: line.title.clone(),
        phases: wires,
        clearances,
        spacers,
    }
}

fn print_line(r: &LineReport) {
    for w in &r.phases {
        let kind = match w.kind {
            WireKind::Phase => "phase",
            WireKind::Shield => "shield wire",
        };
        println!("== {kind} {} ==", w.name);
        print_table(&w.statics);
        println!();
    }
    println!("{}: static clearances", r.title);
    println!(
        "{:>15} {:>8} {:>8} {:>4} {:>13} {:>9} {:>9} {:>9} {:>9} {:>9} {:>6}",
        "check",
        "from",
        "to",
        "span",
        "distance [m]",
        "x [m]",
        "y [m]",
        "z [m]",
        "to z [m]",
        "need [m]",
        "check"
    );
    for c in &r.clearances {
        let (need, check) = super::clearance_verdict(c.required, c.pass);
        println!(
            "{:>15} {:>8} {:>8} {:>4} {:>13.3} {:>9.3} {:>9.3} {:>9.3} {:>9.3} {:>9} {:>6}",
            c.check.name(),
            c.from,
            c.to,
            c.span,
            c.distance,
            c.from_at[0],
            c.from_at[1],
            c.from_at[2],
            c.to_at[2],
            need,
            check
        );
    }
    println!(
        "(least 3-D distance between the two wires' static profiles in the span, not only at \
         equal x; x, y, z: the first wire's closest point; to the ground: in the (x, z) plane)"
    );
    if let Some(spacers) = &r.spacers {
        print_spacers(spacers);
    }
}

fn print_spacers(spacers: &[SpacerLoad]) {
    println!();
    println!("spacer loads (each link's pull on its first subconductor's clamp)");
    println!(
        "{:>6} {:>4} {:>9} {:>7} {:>14} {:>18} {:>14}",
        "spacer", "span", "x [m]", "link", "in-plane [N]", "out-of-plane [N]", "moment [N m]"
    );
    for s in spacers {
        println!(
            "{:>6} {:>4} {:>9.3} {:>7} {:>14.3} {:>18.3} {:>14.4}",
            s.spacer,
            s.span,
            s.x,
            format!("{}-{}", s.between[0], s.between[1]),
            s.in_plane,
            s.out_of_plane,
            s.moment
        );
    }
    println!(
        "(in-plane: along the span plane's normal to the chord, up; out-of-plane: along the \
         plane's normal, downwind without swing; the second subconductor takes the opposite \
         force; moment about +x on the second subconductor's twist)"
    );
}
