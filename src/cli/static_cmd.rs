//! `gallop static`: the sag-tension table of a section.

use crate::error::OutputError;
use crate::error::Result;
use crate::model::{Section, SupportKind};
use crate::statics::{self, SpanEnd, StaticState};
use serde::Serialize;
use std::path::Path;

/// One span of the report; all values SI (N, m).
#[derive(Debug, Serialize)]
struct SpanReport {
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
}

/// One support of the report.
#[derive(Debug, Serialize)]
struct SupportReport {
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

#[derive(Debug, Serialize)]
struct StaticReport {
    title: String,
    spans: Vec<SpanReport>,
    supports: Vec<SupportReport>,
    iterations: usize,
}

fn report(section: &Section, state: &StaticState) -> StaticReport {
    let iced = |j: usize| section.ice.as_ref().is_some_and(|ice| ice.iced[j]);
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
             weight only, without the mean aerodynamic moment)"
        );
    }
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

/// Runs `gallop static`.
pub fn run(case: &Path, json: bool) -> Result<()> {
    let section = Section::from_file(case)?;
    let state =
        statics::solve(&section).map_err(|e| crate::validity::plausibility::hint(e, &section))?;
    super::warn_implausible(&section, Some(&state));
    let r = report(&section, &state);
    for s in &r.spans {
        if let (Some(ratio), Some(strength)) =
            (s.max_tension_ratio, section.conductor.rated_strength)
        {
            if ratio > 1.0 {
                eprintln!(
                    "gallop: warning: span {}: the maximum tension {:.1} N exceeds the rated strength {strength} N",
                    s.index, s.max_tension
                );
            }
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
