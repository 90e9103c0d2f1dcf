//! Values that validate but look wrong: a unit slip (a tension in kN, a mass
//! in kg/km, a diameter in mm) or a geometry no line has (a clamp below the
//! ground, a wind above any design storm, a string longer than the sag).
//! Returned as findings naming the key; the CLI prints them as warnings and
//! adds them to the message of a solve that fails.

use crate::error::{Error, IntegrateError};
use crate::model::{Section, SupportKind, TensionTarget};
use crate::statics::StaticState;

/// m/s: above the 3-second gusts of the strongest design codes' maps.
pub const MAX_PLAUSIBLE_WIND: f64 = 60.0;

/// One implausible value.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// The key path, as in error messages (`conductor.mass_per_length`).
    pub key: String,
    /// What looks wrong and the likely cause.
    pub text: String,
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "key `{}`: {}", self.key, self.text)
    }
}

fn finding(key: impl Into<String>, text: String) -> Finding {
    Finding {
        key: key.into(),
        text,
    }
}

/// The findings of `section` alone, before any solve: likely unit slips,
/// clamps below z = 0, a wind above [`MAX_PLAUSIBLE_WIND`].
pub fn check(section: &Section) -> Vec<Finding> {
    let mut found = Vec::new();
    let c = &section.conductor;
    // Bare conductors: 0.1 to 10 kg/m, 5 to 60 mm, EA 10⁶ to 10⁹ N.
    if c.mass_per_length > 100.0 {
        found.push(finding(
            "conductor.mass_per_length",
            format!(
                "{} kg/m is beyond any conductor (0.1 to 10 kg/m); was it given in kg/km \
                 ({} kg/m)?",
                c.mass_per_length,
                c.mass_per_length / 1000.0
            ),
        ));
    }
    if c.diameter > 0.5 {
        found.push(finding(
            "conductor.diameter",
            format!(
                "{} m is beyond any conductor (5 to 60 mm); was it given in mm ({} m)?",
                c.diameter,
                c.diameter / 1000.0
            ),
        ));
    }
    if c.ea < 1e5 {
        found.push(finding(
            "conductor.ea",
            format!(
                "{} N is far below any conductor (10⁶ to 10⁹ N); was it given in kN or MN?",
                c.ea
            ),
        ));
    }
    // With the mass itself implausible, the tension is judged by it wrongly.
    let mass_slip = !found.is_empty();
    if let (TensionTarget::Horizontal(h), false) = (&section.tension, mass_slip) {
        let h = *h;
        let weight = section.gravity * c.mass_per_length;
        let longest = section
            .supports
            .windows(2)
            .map(|p| p[1].x - p[0].x)
            .fold(0.0, f64::max);
        // The parabola's sag w l² / (8 H) beyond the span itself.
        if weight * longest > 8.0 * h {
            found.push(finding(
                "tension.horizontal",
                format!(
                    "{h} N is below the weight of the longest span ({:.1} kN over {longest} m), \
                     so it would sag more than its length; was it given in kN ({} N)?",
                    weight * longest / 1000.0,
                    h * 1000.0
                ),
            ));
        }
    }
    for (i, s) in section.supports.iter().enumerate() {
        let z = s.clamp_height_at_rest();
        if z < 0.0 {
            let key = match s.kind {
                SupportKind::DeadEnd => format!("support[{}].z", i + 1),
                SupportKind::Suspension { .. } => format!("support[{}].insulator_length", i + 1),
            };
            found.push(finding(
                key,
                format!("the conductor clamp hangs at z = {z} m, below the ground (z = 0)"),
            ));
        }
    }
    if let Some(w) = section
        .wind
        .as_ref()
        .filter(|w| w.speed > MAX_PLAUSIBLE_WIND)
    {
        found.push(finding(
            "wind.speed",
            format!(
                "{} m/s is above any design wind ({MAX_PLAUSIBLE_WIND} m/s); was it given in \
                 km/h ({:.2} m/s)?",
                w.speed,
                w.speed / 3.6
            ),
        ));
    }
    found
}

/// The findings that need the static state: a suspension string longer
/// than the sag of both its spans.
pub fn check_statics(section: &Section, state: &StaticState) -> Vec<Finding> {
    let spans = &state.spans;
    let mut found = Vec::new();
    for (i, s) in section.supports.iter().enumerate() {
        let SupportKind::Suspension { length, .. } = s.kind else {
            continue;
        };
        let sag = |j: usize| spans.get(j).map_or(0.0, |span| span.sag());
        let largest = sag(i.wrapping_sub(1)).max(sag(i));
        if length > largest {
            found.push(finding(
                format!("support[{}].insulator_length", i + 1),
                format!(
                    "the {length} m string is longer than the sag of both its spans \
                     ({largest:.3} m at most); a string is a fraction of the sag"
                ),
            ));
        }
    }
    if let Some(reached) = state.twist_branch_end {
        found.push(finding(
            if section.wind.is_some() {
                "wind.speed"
            } else {
                "ice.eccentricity"
            },
            format!(
                "the static twist is past static torsional divergence: its stable equilibrium \
                 ends at {:.1} % of the load, so the state used is the unstable one Newton \
                 reaches from the untwisted state; modes and runs about it are not a line at \
                 rest (docs/torsion.md, Which equilibrium)",
                100.0 * reached
            ),
        ));
    }
    found
}

/// `error` with the findings of `section` as its likely cause, when it is a
/// failed solve (no convergence, a divergence, an impossible state) and
/// there are findings; otherwise `error` as it is.
pub fn hint(error: Error, section: &Section) -> Error {
    let solve = matches!(
        error,
        Error::Solve(_)
            | Error::Integrate(
                IntegrateError::Diverged { .. }
                    | IntegrateError::NoConvergence { .. }
                    | IntegrateError::Solve(_)
            )
    );
    let found = check(section);
    if !solve || found.is_empty() {
        return error;
    }
    let hint = found
        .iter()
        .map(Finding::to_string)
        .collect::<Vec<_>>()
        .join("; ");
    Error::Hinted {
        error: Box::new(error),
        hint,
    }
}
