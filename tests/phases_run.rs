//! `gallop run` on a line of several wires (issue 23): the whole line's
//! transient, its reactions and its clearances over time.
//!
//! References (derived here):
//! - a line of one phase is the section: the same mesh, numbering, load
//!   and arithmetic, so its run must be the section's bit for bit;
//! - Newton's second law for the whole line (every wire and the spacers'
//!   masses): the supports carry what the wires' momentum P does not
//!   absorb, Σ R − Σ R_static = F − dP/dt − α P, F the aerodynamic load's
//!   departure from the mean wind (the statics carry the mean) and α P
//!   the mass-proportional Rayleigh damping's force to ground, as for one
//!   conductor in `tests/transient_free_vibration.rs`;
//! - the clearances the run reports are the least, over the output
//!   samples, of the distance from every node of one wire to the other
//!   wire's polyline (and of every phase node's height above a level
//!   ground), recomputed here by brute force over every element.
//!
//! The wire: the 300 m level span of `tests/stability_support` with a table
//! whose dC_L/dα + C_D = −2 at α = 0 (it gallops), 40 elements.

mod cli_common;
mod stability_support;

use gallop::error::Error;
use gallop::load::Forcing;
use gallop::model::line::Line;
use gallop::model::Section;
use gallop::output::model_data::NodalMap;
use gallop::statics::{self, StaticState};
use gallop::transient::{Sink, Transient};
use stability_support::{level_span, sine_lift};

type Vec3 = [f64; 3];

const ELEMENTS: usize = 40;
/// m/s, above the onset of the lowest vertical mode.
const WIND: f64 = 6.0;

/// The wire's case text, a single conductor, run for `duration` s.
fn wire_text(duration: f64) -> String {
    level_span(&sine_lift(1.0, -3.0), ELEMENTS, 0.005, WIND, duration)
}

/// The same wire as a line whose `[[phase]]` tables put it at each (y, z)
/// of `at` (m, the same at both towers), each phase table followed by its
/// entry of `own`, and `extra` appended.
fn line_text(duration: f64, at: &[(f64, f64)], own: &[&str], extra: &str) -> String {
    let text = wire_text(duration).replace("z = 30.0\n", "");
    let phases: String = (at.iter().enumerate())
        .map(|(k, (y, z))| {
            format!(
                "[[phase]]\nname = \"{}\"\nattachment = [[{y}, {z}], [{y}, {z}]]\n{}\n",
                (b'A' + k as u8) as char,
                own.get(k).copied().unwrap_or("")
            )
        })
        .collect();
    format!("{text}{phases}{extra}")
}

fn line_run(text: &str) -> Transient {
    let line = Line::from_toml(text, "test line").expect("a valid line");
    let states: Vec<StaticState> = (line.wires.iter())
        .map(|w| statics::solve(&w.section).expect("statics"))
        .collect();
    Transient::prepare_line(&line, states).expect("prepared")
}

/// Every sample's displacements and velocities.
#[derive(Default)]
struct History {
    q: Vec<Vec<f64>>,
    v: Vec<Vec<f64>>,
    reactions: Vec<Vec<Vec3>>,
}

impl Sink for History {
    fn reactions(&mut self, _: f64, r: &[Vec3]) -> Result<(), Error> {
        self.reactions.push(r.to_vec());
        Ok(())
    }

    fn sample(&mut self, _: f64, q: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        self.q.push(q.to_vec());
        self.v.push(v.to_vec());
        Ok(())
    }
}

/// Goal: a line of one phase runs as its section, bit for bit: every
/// sample's displacements, velocities and reactions, the orbit metrics,
/// the tensions.
#[test]
fn a_one_phase_line_runs_as_its_section() {
    let section = Section::from_toml(&wire_text(20.0), "test wire").expect("a valid case");
    let mut alone = Transient::prepare(section).expect("prepared");
    let mut line = line_run(&line_text(20.0, &[(0.0, 30.0)], &[], ""));
    assert!(!alone.loads.is_empty(), "a galloping run");
    let (mut a, mut b) = (History::default(), History::default());
    let oa = alone.run(&mut a, |_| ()).expect("ran");
    let ob = line.run(&mut b, |_| ()).expect("ran");
    assert!(oa.failure.is_none() && ob.failure.is_none());
    assert_eq!(a.q, b.q);
    assert_eq!(a.v, b.v);
    assert_eq!(a.reactions, b.reactions);
    assert_eq!(oa.max_tension, ob.max_tension);
    assert_eq!(oa.min_tension_per_span(), ob.min_tension_per_span());
    let (ma, mb) = (oa.summaries(), ob.summaries());
    let metrics = |m: &gallop::transient::MonitorSummary| {
        let o = m.metrics.as_ref().expect("it oscillates");
        [
            o.vertical_peak_to_peak,
            o.horizontal_peak_to_peak,
            o.frequency,
        ]
    };
    assert_eq!(metrics(&ma[0]), metrics(&mb[0]));
    let grown = metrics(&ma[0])[0];
    println!("vertical peak-to-peak {grown:.4} m at mid-span");
    assert!(grown > 0.01, "it gallops ({grown} m)");
    assert!(
        ob.clearances.is_empty(),
        "one phase, no ground: nothing to clear"
    );
}

/// Per sample, Σ R over every wire's supports, the line's momentum and the
/// aerodynamic load's resultant.
struct Balance {
    map: NodalMap,
    /// The cables' end nodes and masses (kg).
    elements: Vec<([usize; 2], f64)>,
    /// The spacers' end nodes and masses (kg), half at each end.
    spacers: Vec<([usize; 2], f64)>,
    /// Per DOF, its global direction.
    directions: Vec<Vec3>,
    supports: Vec<usize>,
    loads: gallop::load::Loads,
    force: Vec<f64>,
    velocity: Vec<Vec3>,
    reactions: Vec3,
    sum_r: Vec<Vec3>,
    momentum: Vec<Vec3>,
    aero: Vec<Vec3>,
}

impl Sink for Balance {
    fn reactions(&mut self, _: f64, r: &[Vec3]) -> Result<(), Error> {
        self.reactions = [0, 1, 2].map(|c| r.iter().map(|x| x[c]).sum());
        Ok(())
    }

    fn sample(&mut self, t: f64, q: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        self.map.nodal_into(v, &mut self.velocity);
        // ∫ m v ds for velocities linear between nodes: every row of the
        // element mass matrix sums to half the element's mass.
        let mut p = [0.0; 3];
        for &([a, b], mass) in self.elements.iter().chain(&self.spacers) {
            for (c, pc) in p.iter_mut().enumerate() {
                *pc += 0.5 * mass * (self.velocity[a][c] + self.velocity[b][c]);
            }
        }
        self.loads.force(t, q, v, &mut self.force);
        let mut f = [0.0; 3];
        for (x, d) in self.force.iter().zip(&self.directions) {
            for c in 0..3 {
                f[c] += x * d[c];
            }
        }
        // The supports' own share of the load (a dead-end has no DOF).
        for &k in &self.supports {
            self.loads.add_nodal_load(k, &mut f);
        }
        self.sum_r.push(self.reactions);
        self.momentum.push(p);
        self.aero.push(f);
        Ok(())
    }
}

/// Goal: under galloping, the whole line's reactions balance its momentum
/// and the aerodynamic load, Σ R − Σ R_static = F − dP/dt − α P, at every
/// step (trapezoidal over the step, Newmark's own kinematics), to 1e-9 of
/// the swing of Σ R (measured: 1.0e-10): the load is iterated to `load_tolerance` = 1e-12 and
/// the rigid rod is a penalty (its force is internal, it cancels).
/// Two phases of different tension (so they move apart), one above the
/// other, joined at mid-span by a rigid rod of 15 kg.
#[test]
fn line_reactions_balance_momentum_under_galloping() {
    let text = line_text(
        30.0,
        &[(0.0, 30.0), (0.0, 27.0)],
        &["", "[phase.tension]\nhorizontal = 24000.0"],
        "[[interphase_spacer]]\nphases = [\"A\", \"B\"]\nspan = 1\nposition = 0.5\n\
         stiffness = \"rigid\"\nmass = 15.0\n",
    )
    .replace(
        "ratio = 0.005",
        "ratio = 0.005\nmodel = \"rayleigh\"\nanchors_hz = [0.2, 2.0]",
    )
    .replace(
        "output_every = 1",
        "output_every = 1\nload_tolerance = 1e-12",
    );
    let mut t = line_run(&text);
    assert!(t.model.structural_damping.modal.is_none());
    let mesh = t.model.mesh.clone();
    let mid = |w: usize| mesh.spans[mesh.line_span(w, 0)].nodes.start + ELEMENTS / 2;
    assert!(
        (mesh.nodes[mid(0)].x - 150.0).abs() < 1e-9,
        "the rod sits on a node"
    );
    let mut directions = vec![[0.0; 3]; mesh.dofs.len()];
    for k in 0..mesh.nodes.len() {
        for (d, dir) in mesh.dofs.with_directions(k) {
            directions[d] = dir;
        }
    }
    let supports = (0..2)
        .flat_map(|w| {
            let s = &mesh.spans[mesh.line_span(w, 0)].nodes;
            [s.start, s.end - 1]
        })
        .collect();
    let mut sink = Balance {
        map: NodalMap::new(&mesh),
        elements: mesh
            .cables
            .iter()
            .map(|e| (e.nodes, e.cable.mass))
            .collect(),
        spacers: vec![([mid(0), mid(1)], 15.0)],
        directions,
        supports,
        loads: t.loads.clone(),
        force: vec![0.0; mesh.dofs.len()],
        velocity: vec![[0.0; 3]; mesh.nodes.len()],
        reactions: [0.0; 3],
        sum_r: Vec::new(),
        momentum: Vec::new(),
        aero: Vec::new(),
    };
    let outcome = t.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let statics: Vec3 = [0, 1, 2].map(|c| {
        (outcome.reactions.iter())
            .map(|r| r.static_reaction[c])
            .sum()
    });
    let alpha = t.model.structural_damping.rayleigh.alpha;
    let (dt, r, p, f) = (t.dt, &sink.sum_r, &sink.momentum, &sink.aero);
    let range = (0..3)
        .map(|c| {
            let (lo, hi) = r.iter().fold((f64::MAX, f64::MIN), |(lo, hi), x| {
                (lo.min(x[c]), hi.max(x[c]))
            });
            hi - lo
        })
        .fold(0.0, f64::max);
    let aero = (f.iter()).fold(0.0f64, |m, x| m.max(x[1].abs()).max(x[2].abs()));
    println!("Σ R swings {range:.3e} N; the aerodynamic resultant reaches {aero:.3e} N");
    assert!(range > 100.0, "the reactions swing ({range} N)");
    assert!(aero > 10.0, "the wind loads the motion ({aero} N)");
    let mut worst: f64 = 0.0;
    for k in 1..r.len() {
        for c in 0..3 {
            let b = |i: usize| r[i][c] - statics[c] + alpha * p[i][c] - f[i][c];
            let rate = (p[k][c] - p[k - 1][c]) / dt;
            worst = worst.max((0.5 * (b(k) + b(k - 1)) + rate).abs());
        }
    }
    println!("worst imbalance {worst:.3e} N of a swing of {range:.3e} N");
    assert!(worst < 1e-9 * range);
}

/// The point of segment a–b nearest to `p`, and the distance.
fn to_segment(p: Vec3, a: Vec3, b: Vec3) -> f64 {
    let d: Vec3 = [0, 1, 2].map(|c| b[c] - a[c]);
    let along: f64 = (0..3).map(|c| (p[c] - a[c]) * d[c]).sum::<f64>();
    let t = (along / (0..3).map(|c| d[c] * d[c]).sum::<f64>()).clamp(0.0, 1.0);
    (0..3)
        .map(|c| (p[c] - a[c] - t * d[c]).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Goal: the run's clearances are the least over its samples, recomputed
/// here by brute force (every node of A to every element of B; every node
/// of a phase above the level ground), with the sample's time; the
/// pass/fail follows `[clearance]`. Two phases of different tension, B
/// 1.5 m across and 1 m above A at the towers: B sags 2.3 m more, so the
/// two cross in height inside the span, and they gallop at different
/// frequencies, so their least distance changes over the run; the ground
/// at z = 20 m.
#[test]
fn run_clearances_are_the_least_over_the_samples() {
    let text = line_text(
        60.0,
        &[(0.0, 30.0), (1.5, 31.0)],
        &["", "[phase.tension]\nhorizontal = 22000.0"],
        "[ground]\nheight = 20.0\n[clearance]\nphase_to_phase = 1.0\nphase_to_ground = 15.0\n",
    );
    let mut t = line_run(&text);
    let mesh = t.model.mesh.clone();
    let mut history = History::default();
    let outcome = t.run(&mut history, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    let sample_time = t.dt * t.solver.output_every as f64;
    let map = NodalMap::new(&mesh);
    let mut u = vec![[0.0; 3]; mesh.nodes.len()];
    let nodes = |w: usize| mesh.spans[mesh.line_span(w, 0)].nodes.clone();
    let (mut pair, mut ground) = ((f64::INFINITY, 0.0), [(f64::INFINITY, 0.0); 2]);
    let mut start = f64::INFINITY;
    for (s, q) in history.q.iter().enumerate() {
        map.nodal_into(q, &mut u);
        let at = |k: usize| {
            let n = &mesh.nodes[k];
            [n.x + u[k][0], n.y + u[k][1], n.z + u[k][2]]
        };
        let time = s as f64 * sample_time;
        let b: Vec<usize> = nodes(1).collect();
        for k in nodes(0) {
            for e in b.windows(2) {
                let d = to_segment(at(k), at(e[0]), at(e[1]));
                if d < pair.0 {
                    pair = (d, time);
                }
                if s == 0 {
                    start = start.min(d);
                }
            }
        }
        for (w, g) in ground.iter_mut().enumerate() {
            for k in nodes(w) {
                if at(k)[2] - 20.0 < g.0 {
                    *g = (at(k)[2] - 20.0, time);
                }
            }
        }
    }
    let rows = &outcome.clearances;
    assert_eq!(rows.len(), 3, "A–B, A to ground, B to ground");
    let (ab, ga, gb) = (&rows[0], &rows[1], &rows[2]);
    println!(
        "A–B {:.6} m at {:.2} s (brute force {:.6} m at {:.2} s); ground {:.4} / {:.4} m",
        ab.least.distance, ab.time, pair.0, pair.1, ga.least.distance, gb.least.distance
    );
    println!("A–B at the start {start:.6} m");
    assert!(
        pair.0 < start - 1e-3 && pair.1 > 0.0,
        "the phases come closer than at the start ({} m)",
        pair.0
    );
    assert!((ab.least.distance - pair.0).abs() < 1e-9);
    assert!((ab.time - pair.1).abs() < 1e-9);
    for (row, (d, time)) in [ga, gb].into_iter().zip(ground) {
        assert!((row.least.distance - d).abs() < 1e-9);
        assert!((row.time - time).abs() < 1e-9);
    }
    assert_eq!(ab.least.pass, Some(ab.least.distance >= 1.0));
    assert_eq!(ga.least.pass, Some(ga.least.distance >= 15.0));
    assert_eq!(ab.least.to, "B");
    assert_eq!(ga.least.to, "ground");
}

/// Goal: `gallop run` on a line prints every wire's orbits and the
/// clearances, `--json` gives `phases` and `clearances`; the nonlinear
/// geometry and the result files are refused, naming the key or option.
#[test]
fn cli_runs_a_line_and_refuses_what_it_cannot_do_yet() {
    let dir = std::env::temp_dir().join(format!("gallop-line-run-{}", std::process::id()));
    let text = line_text(
        5.0,
        &[(0.0, 30.0), (0.0, 27.0)],
        &[],
        "[ground]\nheight = 0.0\n[clearance]\nphase_to_phase = 2.0\n",
    );
    let case = cli_common::write_case(&dir, &text);
    let case = case.to_str().unwrap();
    let (code, out, err) = cli_common::gallop(&["run", case, "--quiet"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("clearances over the run"), "{out}");
    assert!(
        out.contains("phase_to_phase        A        B    1"),
        "{out}"
    );
    let (code, out, err) = cli_common::gallop(&["run", case, "--json"]);
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(json["phases"].as_array().unwrap().len(), 2);
    assert_eq!(json["phases"][1]["name"], "B");
    assert_eq!(json["phases"][1]["monitors"][0]["span"], 1);
    let c = &json["clearances"][0];
    assert_eq!(c["check"], "phase_to_phase");
    assert!(c["distance"].as_f64().unwrap() > 2.0 && c["pass"] == true);
    assert!(c["time"].as_f64().is_some());
    let (code, _, err) = cli_common::gallop(&["run", case, "--out", "x.h5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--out"), "{err}");
    let nonlinear = text.replace("[solver]\n", "[solver]\ngeometry = \"nonlinear\"\n");
    let case = cli_common::write_case(&dir.join("nonlinear"), &nonlinear);
    let (code, _, err) = cli_common::gallop(&["run", case.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("solver.geometry"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
