//! The load and internal-force interfaces (issue 18, item 4):
//! - `Loads` applies its forcings in turn: its force, its linearisation and
//!   its loads at the supports are the sums of its parts' (exact
//!   superposition of generalised forces), an empty list is free vibration;
//! - RK4 and Newmark/HHT evaluate C v + K q through `InternalForce`: a
//!   wrapper that counts its calls and delegates to the linear structure
//!   steps to the same states bit for bit, with the calls each scheme makes
//!   per step.

use gallop::assemble::LinearModel;
use gallop::integrate::newmark::{Newmark, NewmarkParams};
use gallop::integrate::rk4::Rk4;
use gallop::integrate::{InternalForce, State, Structure, Tangent};
use gallop::load::{AeroLoad, Forcing, Loads};
use gallop::model::Section;
use gallop::stability::forcing_damping;
use gallop::statics::{self, StaticState};
use gallop::transient::half_sine;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

const THREE_SPANS: &str = include_str!("../meshes/three-span-section.toml");

/// The shipped three-span case at 20 elements per span, its statics, model
/// and aerodynamic load.
fn three_spans() -> (Section, StaticState, LinearModel, AeroLoad) {
    let text = THREE_SPANS.replace("elements_per_span = 100", "elements_per_span = 20");
    let section = Section::from_toml(&text, "meshes/three-span-section.toml").unwrap();
    let state = statics::solve(&section).unwrap();
    let model = LinearModel::new(&section, &state);
    let load = AeroLoad::new(&section, &state, &model.mesh).expect("the case has wind");
    (section, state, model, load)
}

/// A dashpot to ground on one DOF: f = −c v there, added in place.
#[derive(Debug, Clone)]
struct Dashpot {
    dof: usize,
    /// N·s/m.
    c: f64,
}

impl Forcing for Dashpot {
    fn force(&mut self, _: f64, _: &[f64], v: &[f64], f: &mut [f64]) {
        f.fill(0.0);
        f[self.dof] = -self.c * v[self.dof];
    }

    fn add_force(&mut self, _: f64, _: &[f64], v: &[f64], f: &mut [f64], _: &mut [f64]) {
        f[self.dof] -= self.c * v[self.dof];
    }

    fn velocity_jacobian(&self, entry: &mut dyn FnMut(usize, usize, f64)) {
        entry(self.dof, self.dof, -self.c);
    }
}

/// A smooth velocity field of a few cm/s on every DOF.
fn velocities(n: usize) -> Vec<f64> {
    (0..n).map(|i| 0.03 * (0.37 * i as f64).sin()).collect()
}

#[test]
fn loads_add_up_their_parts_force_linearisation_and_support_loads() {
    let (_, _, model, aero) = three_spans();
    let n = model.dof_count();
    let dashpot = Dashpot {
        dof: n / 2,
        c: 800.0,
    };
    // The aerodynamic load twice (its add goes through the default
    // add_force and the scratch) and the dashpot (in place).
    let mut loads = Loads::new(n);
    loads.push(aero.clone());
    loads.push(dashpot.clone());
    loads.push(aero.clone());
    assert_eq!(loads.len(), 3);
    let (q, v) = (vec![0.0; n], velocities(n));
    let (mut total, mut single) = (vec![f64::NAN; n], vec![0.0; n]);
    loads.force(0.0, &q, &v, &mut total);
    let mut aero_only = aero.clone();
    aero_only.force(0.0, &q, &v, &mut single);
    let scale = single.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 0.0, "the wind loads the moving line");
    for i in 0..n {
        let dashpot_part = if i == dashpot.dof {
            -dashpot.c * v[i]
        } else {
            0.0
        };
        let expected = 2.0 * single[i] + dashpot_part;
        assert!(
            (total[i] - expected).abs() <= 1e-12 * scale,
            "DOF {i}: {} against {expected}",
            total[i]
        );
    }
    // The linearisation: C of the list = 2 C_a + the dashpot's c.
    let (c_list, c_aero) = (
        forcing_damping(&model, &loads),
        forcing_damping(&model, &aero),
    );
    let (c_list, c_aero) = (c_list.to_dense(), c_aero.to_dense());
    for i in 0..n {
        for j in 0..n {
            let dashpot_part = if i == dashpot.dof && i == j {
                dashpot.c
            } else {
                0.0
            };
            let expected = 2.0 * c_aero[(i, j)] + dashpot_part;
            assert!(
                (c_list[(i, j)] - expected).abs() <= 1e-9 * dashpot.c,
                "C[{i}, {j}]: {} against {expected}",
                c_list[(i, j)]
            );
        }
    }
    // The share the supports carry directly: twice the aerodynamic one
    // (the dashpot loads no support node).
    for span in &model.mesh.spans {
        for k in [span.nodes.start, span.nodes.end - 1] {
            let mut load = [0.0; 3];
            loads.add_nodal_load(k, &mut load);
            let own = aero_only.nodal_load(k);
            assert!(own.iter().any(|x| *x != 0.0), "node {k} carries wind load");
            for c in 0..3 {
                assert!((load[c] - 2.0 * own[c]).abs() <= 1e-12 * own[c].abs().max(1.0));
            }
        }
    }
}

#[test]
fn an_empty_list_is_free_vibration() {
    let n = 12;
    let mut loads = Loads::new(n);
    assert!(loads.is_empty() && !loads.depends_on_state());
    let mut f = vec![f64::NAN; n];
    loads.force(0.0, &velocities(n), &velocities(n), &mut f);
    assert!(f.iter().all(|x| *x == 0.0));
    let mut entries = 0;
    loads.velocity_jacobian(&mut |_, _, _| entries += 1);
    assert_eq!(entries, 0);
}

/// The linear structure's internal force, counting the evaluations.
#[derive(Debug)]
struct Counted {
    structure: Arc<Structure>,
    calls: AtomicUsize,
}

impl InternalForce for Counted {
    fn scratch_len(&self) -> usize {
        self.structure.scratch_len()
    }

    fn internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.structure.internal_force(q, v, scratch, out);
    }

    fn sub_internal_force(&self, q: &[f64], v: &[f64], scratch: &mut [f64], out: &mut [f64]) {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.structure.sub_internal_force(q, v, scratch, out);
    }

    fn tangent(&self, q: &[f64]) -> Tangent<'_> {
        InternalForce::tangent(&*self.structure, q)
    }
}

fn counted(structure: &Arc<Structure>) -> Arc<Counted> {
    Arc::new(Counted {
        structure: structure.clone(),
        calls: AtomicUsize::new(0),
    })
}

/// One step of a scheme under the aerodynamic load.
type Step<'a> = Box<dyn FnMut(&mut State, &mut AeroLoad) + 'a>;

#[test]
fn the_schemes_step_through_the_internal_force_interface() {
    let (_, _, model, aero) = three_spans();
    let structure = Arc::new(model.structure());
    let mut start = State::at_rest(model.dof_count());
    start.q = half_sine(&model.mesh, 0.05);
    let steps = 25;
    let hht = NewmarkParams::hht(0.1);
    let newmark = NewmarkParams::AVERAGE_ACCELERATION;
    let counters = [(); 3].map(|_| counted(&structure));
    let mut rk4 = Rk4::new(structure.clone(), 1e-3).unwrap();
    let mut rk4_wrapped =
        Rk4::with_internal_force(structure.clone(), counters[0].clone(), 1e-3).unwrap();
    let implicit = |params, internal: &Arc<Counted>| {
        let plain = Newmark::new(structure.clone(), params, 0.02).unwrap();
        let wrapped =
            Newmark::with_internal_force(structure.clone(), internal.clone(), params, 0.02);
        (plain, wrapped.unwrap())
    };
    let (mut hht_plain, mut hht_wrapped) = implicit(hht, &counters[1]);
    let (mut nm_plain, mut nm_wrapped) = implicit(newmark, &counters[2]);
    // Internal-force calls per run: RK4 one per stage slope, four per step;
    // HHT the initial acceleration, then the new state's force once per step
    // for the α-weighted history; plain Newmark only the first.
    let cases: [(&str, Step, Step, usize); 3] = [
        (
            "RK4",
            Box::new(|s, l| rk4.step(s, l).unwrap()),
            Box::new(|s, l| rk4_wrapped.step(s, l).unwrap()),
            4 * steps,
        ),
        (
            "HHT",
            Box::new(|s, l| hht_plain.step(s, l).unwrap()),
            Box::new(|s, l| hht_wrapped.step(s, l).unwrap()),
            1 + steps,
        ),
        (
            "Newmark",
            Box::new(|s, l| nm_plain.step(s, l).unwrap()),
            Box::new(|s, l| nm_wrapped.step(s, l).unwrap()),
            1,
        ),
    ];
    for ((name, mut plain, mut wrapped, calls), internal) in cases.into_iter().zip(&counters) {
        let (mut a, mut b) = (start.clone(), start.clone());
        let (mut load_a, mut load_b) = (aero.clone(), aero.clone());
        for _ in 0..steps {
            plain(&mut a, &mut load_a);
            wrapped(&mut b, &mut load_b);
        }
        assert_eq!(a, b, "{name} through the interface");
        assert_eq!(internal.calls.load(Ordering::Relaxed), calls, "{name}");
    }
}
