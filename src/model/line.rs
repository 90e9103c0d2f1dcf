//! A line of several wires on the same towers (issue 23): phases and shield
//! wires, each a [`Section`] of its own on the towers of `[[support]]`.
//!
//! A case with `[[phase]]` tables describes the towers once (`[[support]]`
//! gives x, the kind and the strings) and each wire's attachment points
//! (y, z) per tower in its `[[phase]]`; a wire takes the shared
//! `[conductor]`, `[ice]`, `[tension]`, aero, wind and solver unless its
//! table overrides them. The wires are independent except through the
//! interphase spacers ([`super::interphase`]); the towers are rigid. A case
//! without `[[phase]]` is a line of one phase named by the case's title.

use super::case::{self, CaseFile, ConductorTable, IceTable, TensionTable};
use super::clearance::{Clearance, Ground};
use super::interphase::{self, InterphaseSpacer};
use super::Section;
use crate::error::CaseError;
use serde::Deserialize;
use std::path::Path;

/// What a wire is for: the clearance rules differ.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WireKind {
    /// A phase conductor.
    #[default]
    Phase,
    /// A shield (ground) wire above the phases.
    Shield,
}

/// One `[[phase]]`: a phase conductor or a shield wire on the line's towers.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseTable {
    /// The wire's name in reports (`A`, `B`, `C`, `shield`); unique.
    pub name: String,
    /// `"phase"` (the default) or `"shield"`.
    #[serde(default)]
    pub kind: WireKind,
    /// m, one (y, z) per `[[support]]`, in order: the attachment point
    /// (dead-end) or the string's hinge (suspension), y across the line
    /// (+ downwind), z up. The same y at every tower.
    pub attachment: Vec<[f64; 2]>,
    /// The wire's own conductor; the shared `[conductor]` when absent.
    pub conductor: Option<ConductorTable>,
    /// The wire's own ice; the shared `[ice]` when absent.
    pub ice: Option<IceTable>,
    /// The wire's own `[tension]`; the shared one when absent.
    pub tension: Option<TensionTable>,
    /// m, the wire's suspension string length at every suspension tower;
    /// each support's `insulator_length` when absent.
    pub insulator_length: Option<f64>,
    /// kg, the wire's suspension string mass at every suspension tower;
    /// each support's `insulator_mass` when absent.
    pub insulator_mass: Option<f64>,
}

/// One wire of a line and its validated section.
#[derive(Debug, Clone)]
pub struct Wire {
    pub name: String,
    pub kind: WireKind,
    pub section: Section,
}

/// A validated line: every wire on the same towers.
#[derive(Debug, Clone)]
pub struct Line {
    pub title: String,
    pub wires: Vec<Wire>,
    /// The ground under the line (`[ground]`), shared by the wires (whose
    /// sections do not carry it in a multi-wire line).
    pub ground: Option<Ground>,
    /// Required clearances (`[clearance]`).
    pub clearance: Clearance,
    /// The rods between phases (`[[interphase_spacer]]`; none in a
    /// single-conductor case).
    pub spacers: Vec<InterphaseSpacer>,
    /// The case has `[[phase]]` tables (a single-conductor case has none
    /// and its reports keep their one-section shape), or is a bundle
    /// modelled as its subconductors.
    pub multi: bool,
    /// A bundle as its subconductors (issue 24): the wires are its
    /// subconductors, joined by these spacers ([`super::subconductors`]).
    pub bundle: Option<super::subconductors::SubconductorBundle>,
}

fn invalid(label: &str, key: impl Into<String>, reason: impl Into<String>) -> CaseError {
    CaseError::Invalid {
        path: label.to_string(),
        key: key.into(),
        reason: reason.into(),
    }
}

impl Line {
    /// Reads, parses and validates a case file, with or without `[[phase]]`.
    ///
    /// # Errors
    /// [`CaseError`] naming the file and the key (`phase[2].tension.sag`).
    pub fn from_file(path: &Path) -> Result<Self, CaseError> {
        let (text, label) = case::read_text(path)?;
        Self::from_toml(&text, &label)
    }

    /// Parses and validates case text; `label` names it in messages.
    ///
    /// # Errors
    /// [`CaseError`] naming the key.
    pub fn from_toml(text: &str, label: &str) -> Result<Self, CaseError> {
        let case: CaseFile = case::parse_toml(text, label)?;
        if case.phases.is_empty() && super::subconductors::wanted(&case) {
            return super::subconductors::line(case, text, label);
        }
        if case.phases.is_empty() {
            let section = Section::from_case(case, text, label)?;
            let c = section.clearance;
            for (key, given) in [
                ("clearance.phase_to_phase", c.phase_to_phase.is_some()),
                ("clearance.phase_to_shield", c.phase_to_shield.is_some()),
            ] {
                if given {
                    return Err(invalid(
                        label,
                        key,
                        "a single-conductor case has no other wire: describe the line's \
                         wires in [[phase]] tables (docs/phases.md)",
                    ));
                }
            }
            return Ok(Self {
                title: section.title.clone(),
                ground: section.ground.clone(),
                clearance: c,
                wires: vec![Wire {
                    name: section.title.clone(),
                    kind: WireKind::Phase,
                    section,
                }],
                spacers: Vec::new(),
                multi: false,
                bundle: None,
            });
        }
        shared_keys(&case, label)?;
        let mut wires: Vec<Wire> = Vec::with_capacity(case.phases.len());
        let (mut ground, mut clearance) = (None, Clearance::default());
        for (k, p) in case.phases.iter().enumerate() {
            let at = |name: &str| format!("phase[{}].{name}", k + 1);
            let name = p.name.trim();
            if name.is_empty() {
                return Err(invalid(label, at("name"), "must not be empty"));
            }
            if let Some(i) = wires.iter().position(|w| w.name == name) {
                return Err(invalid(
                    label,
                    at("name"),
                    format!("`{name}` is already the name of phase[{}]", i + 1),
                ));
            }
            if p.attachment.len() != case.supports.len() {
                return Err(invalid(
                    label,
                    at("attachment"),
                    format!(
                        "needs one [y, z] per support: {} supports, {} points",
                        case.supports.len(),
                        p.attachment.len()
                    ),
                ));
            }
            let mut section = Section::from_case(wire_case(&case, p), text, label)
                .map_err(|e| in_phase(e, k, p))?;
            // The line holds the ground and the clearances (the same in
            // every wire's case), once.
            ground = section.ground.take();
            clearance = std::mem::take(&mut section.clearance);
            wires.push(Wire {
                name: name.to_string(),
                kind: p.kind,
                section,
            });
        }
        if wires.iter().all(|w| w.kind == WireKind::Shield) {
            return Err(invalid(
                label,
                "phase",
                "every wire is a shield wire: a line needs at least one phase (kind = \"phase\")",
            ));
        }
        let phases = wires.iter().filter(|w| w.kind == WireKind::Phase).count();
        let shields = wires.len() - phases;
        if clearance.phase_to_phase.is_some() && phases < 2 {
            return Err(invalid(
                label,
                "clearance.phase_to_phase",
                format!("the line has {phases} phase; a phase-to-phase clearance needs two"),
            ));
        }
        if clearance.phase_to_shield.is_some() && shields == 0 {
            return Err(invalid(
                label,
                "clearance.phase_to_shield",
                "the line has no shield wire (a [[phase]] with kind = \"shield\")",
            ));
        }
        let names: Vec<&str> = wires.iter().map(|w| w.name.as_str()).collect();
        let shield: Vec<bool> = wires.iter().map(|w| w.kind == WireKind::Shield).collect();
        let span_count = case.supports.len().saturating_sub(1);
        let spacers =
            interphase::validate(&case.interphase_spacers, &names, &shield, span_count, label)?;
        Ok(Self {
            title: case.title,
            wires,
            ground,
            clearance,
            spacers,
            multi: true,
            bundle: None,
        })
    }
}

/// Refuses the keys of a multi-wire case that name no wire: the supports'
/// own (y, z) and the devices and monitors placed on "the" span.
fn shared_keys(case: &CaseFile, label: &str) -> Result<(), CaseError> {
    for (i, s) in case.supports.iter().enumerate() {
        for (name, given) in [("y", s.y.is_some()), ("z", s.z.is_some())] {
            if given {
                return Err(invalid(
                    label,
                    format!("support[{}].{name}", i + 1),
                    "a case with [[phase]] tables gives each wire's (y, z) at this support in \
                     its `attachment`; remove the key",
                ));
            }
        }
    }
    for (key, given) in case.device_keys() {
        if given {
            return Err(invalid(
                label,
                key,
                "not yet in a case with [[phase]] tables (it would have to name its phase)",
            ));
        }
    }
    Ok(())
}

/// The single-wire case of phase `p`: the shared tables with the phase's
/// overrides and attachment points.
fn wire_case(case: &CaseFile, p: &PhaseTable) -> CaseFile {
    let mut c = case.clone();
    c.phases.clear();
    c.interphase_spacers.clear();
    if let Some(t) = &p.conductor {
        c.conductor = t.clone();
    }
    if let Some(t) = &p.ice {
        c.ice = Some(t.clone());
    }
    if let Some(t) = &p.tension {
        c.tension = t.clone();
    }
    for (s, &[y, z]) in c.supports.iter_mut().zip(&p.attachment) {
        s.y = Some(y);
        s.z = Some(z);
        if s.kind == case::SupportKindName::Suspension {
            s.insulator_length = p.insulator_length.or(s.insulator_length);
            s.insulator_mass = p.insulator_mass.or(s.insulator_mass);
        }
    }
    c
}

/// `e`, raised while validating phase `k`'s section, with its key named as
/// the phase's table gives it: `conductor.ea` → `phase[2].conductor.ea`
/// when the phase overrides `[conductor]`, `support[3].z` →
/// `phase[2].attachment[3]`.
fn in_phase(e: CaseError, k: usize, p: &PhaseTable) -> CaseError {
    let phase = format!("phase[{}]", k + 1);
    let rename = |key: &str| -> Option<String> {
        let overridden = [
            ("conductor", p.conductor.is_some()),
            ("ice", p.ice.is_some()),
            ("tension", p.tension.is_some()),
        ];
        for (table, own) in overridden {
            if own && (key == table || key.starts_with(&format!("{table}."))) {
                return Some(format!("{phase}.{key}"));
            }
        }
        let (support, field) = key.strip_prefix("support")?.split_once("].")?;
        match field {
            "y" | "z" => Some(format!("{phase}.attachment{support}]")),
            "insulator_length" if p.insulator_length.is_some() => {
                Some(format!("{phase}.insulator_length"))
            }
            "insulator_mass" if p.insulator_mass.is_some() => {
                Some(format!("{phase}.insulator_mass"))
            }
            _ => None,
        }
    };
    match e {
        CaseError::Invalid { path, key, reason } => {
            let reason = format!("phase `{}`: {reason}", p.name.trim());
            CaseError::Invalid {
                key: rename(&key).unwrap_or(key),
                path,
                reason,
            }
        }
        other => other,
    }
}
