//! Support reactions (`transient::SupportReactions`): the force of the
//! conductor system on each support, global x, y, z, N.
//!
//! References: Irvine, *Cable Structures* (1981) §1.4 for the static end
//! forces of the elastic catenary; Newton's second law for the whole system
//! (conductor and strings) for the dynamic balance; the mirror symmetry of
//! a level span's symmetric modes for the free vibration.

use gallop::assemble::LinearModel;
use gallop::assemble::ModalTerm;
use gallop::error::Error;
use gallop::integrate::newmark::{Newmark, NewmarkParams};
use gallop::integrate::{FreeVibration, State};
use gallop::linalg::shared_pattern_mul;
use gallop::load::AeroLoad;
use gallop::mesh::{Family, Mesh};
use gallop::modal::{self, ModalOptions, Symmetry};
use gallop::model::{MassKind, Section, SupportKind};
use gallop::output::model_data::NodalMap;
use gallop::statics;
use gallop::transient::{Accelerations, Sink, SupportReactions, Transient};
use std::path::Path;

type Vec3 = [f64; 3];

fn section(path: &str) -> Section {
    Section::from_file(Path::new(path)).unwrap()
}

fn sum(v: &[Vec3]) -> Vec3 {
    v.iter()
        .fold([0.0; 3], |s, r| [s[0] + r[0], s[1] + r[1], s[2] + r[2]])
}

fn norm(v: Vec3) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// kg, conductor, ice and strings of a section at a static state.
fn total_mass(section: &Section, state: &statics::StaticState) -> f64 {
    let spans: f64 = (0..section.span_count())
        .map(|j| section.mass_per_length(j, true) * state.spans[j].catenary.unstretched_length)
        .sum();
    let strings: f64 = section
        .supports
        .iter()
        .map(|s| match s.kind {
            SupportKind::Suspension { mass, .. } => mass,
            SupportKind::DeadEnd => 0.0,
        })
        .sum();
    spans + strings
}

/// Reference: static equilibrium of the whole section in wind, with the
/// strings' own drag (`insulator_drag_area`). Goal: the reactions carry the
/// spans' distributed loads (weight and mean drag) times their unstretched
/// lengths, the strings' weights and the strings' drag ½ ρ C_D A U², to 1e-9.
#[test]
fn static_reactions_carry_the_wind_on_conductors_and_strings() {
    let mut s = section("meshes/three-span-section.toml");
    for support in &mut s.supports {
        if let SupportKind::Suspension { drag_area, .. } = &mut support.kind {
            *drag_area = 0.8;
        }
    }
    let state = statics::solve(&s).unwrap();
    let model = LinearModel::new(&s, &state);
    let r = SupportReactions::new(&s, &state, &model);
    let loads = statics::span_loads(&s);
    let lengths: Vec<f64> = state
        .spans
        .iter()
        .map(|sp| sp.catenary.unstretched_length)
        .collect();
    let strings = (0..s.supports.len()).map(|i| s.string_drag(i));
    let string_drag: f64 = strings.map(|d| d[1]).sum();
    let wind = s.wind.unwrap();
    let each = 0.5 * wind.air_density * 0.8 * wind.speed * wind.speed;
    assert!((string_drag - 2.0 * each).abs() < 1e-12 * each);
    let expected_y: f64 = loads
        .iter()
        .zip(&lengths)
        .map(|(q, l)| q[0] * l)
        .sum::<f64>()
        + string_drag;
    let total = sum(&r.statics);
    assert!(
        ((total[1] - expected_y) / expected_y).abs() < 1e-9,
        "sum of R_y {} N, expected {expected_y} N",
        total[1]
    );
    let string_weight: f64 = s
        .supports
        .iter()
        .map(|sp| match sp.kind {
            SupportKind::Suspension { mass, .. } => mass * s.gravity,
            SupportKind::DeadEnd => 0.0,
        })
        .sum();
    let expected_z: f64 = loads
        .iter()
        .zip(&lengths)
        .map(|(q, l)| q[1] * l)
        .sum::<f64>()
        - string_weight;
    assert!(((total[2] - expected_z) / expected_z).abs() < 1e-9);
}

/// Reference: static equilibrium of the whole section. Goal: the vertical
/// reactions of the three-span section (ice on span 2, strings swung, no
/// wind) carry the whole weight of conductor, ice and strings, and the
/// horizontal ones cancel, to 1e-9.
#[test]
fn static_reactions_carry_the_whole_weight() {
    let mut s = section("meshes/three-span-section.toml");
    s.wind = None;
    let state = statics::solve(&s).unwrap();
    let model = LinearModel::new(&s, &state);
    let r = SupportReactions::new(&s, &state, &model);
    let weight = total_mass(&s, &state) * s.gravity;
    let total = sum(&r.statics);
    assert!(
        ((-total[2] - weight) / weight).abs() < 1e-9,
        "sum of R_z {} N, weight {weight} N",
        total[2]
    );
    let h = state.spans[0].catenary.horizontal;
    assert!(
        total[0].abs() < 1e-9 * h && total[1].abs() < 1e-9 * h,
        "{total:?}"
    );
    // Strings: each carries its own weight on top of the conductor's pull.
    assert_eq!(
        r.kinds,
        ["dead-end", "suspension", "suspension", "dead-end"]
    );
}

/// Reference: Irvine §1.4, a level elastic catenary between dead-ends: each
/// end carries half the weight, the horizontal pulls are ±H. Goal: 1e-9.
#[test]
fn a_level_dead_end_span_carries_half_its_weight_at_each_end() {
    let s = section("meshes/single-span-300m.toml");
    let state = statics::solve(&s).unwrap();
    let model = LinearModel::new(&s, &state);
    let r = SupportReactions::new(&s, &state, &model);
    let cat = &state.spans[0].catenary;
    let (h, half) = (cat.horizontal, 0.5 * total_mass(&s, &state) * s.gravity);
    let [left, right] = [r.statics[0], r.statics[1]];
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(h);
    assert!(
        close(left[0], h) && close(right[0], -h),
        "{left:?} {right:?}"
    );
    assert!(
        close(left[2], -half) && close(right[2], -half),
        "{left:?} {right:?}"
    );
    assert!(left[1] == 0.0 && right[1] == 0.0);
}

/// Per sample: Σ R, the dynamic aerodynamic force and the momentum of the
/// conductor and of the strings, each from its own definition (not from the
/// reaction code), and the conductor's momentum of the damping's velocity
/// field u = α v + Φ diag(c) Φᵀ M v (its mass-proportional parts, a force
/// to ground: M u).
struct Balance {
    mesh: Mesh,
    map: NodalMap,
    load: AeroLoad,
    /// M (CSC values on `pattern`), the damping's α and modal term.
    pattern: faer::sparse::SymbolicSparseColMat<usize>,
    mass: Vec<f64>,
    alpha: f64,
    modal: Option<ModalTerm>,
    ground: Vec<Vec3>,
    /// Clamp node and mass (kg) of every string.
    strings: Vec<(usize, f64)>,
    velocity: Vec<Vec3>,
    reactions: Vec3,
    sum_r: Vec<Vec3>,
    aero: Vec<Vec3>,
    conductor: Vec<Vec3>,
    string_momentum: Vec<Vec3>,
}

fn add(a: &mut Vec3, s: f64, b: Vec3) {
    for c in 0..3 {
        a[c] += s * b[c];
    }
}

impl Sink for Balance {
    fn reactions(&mut self, _: f64, r: &[Vec3]) -> Result<(), Error> {
        self.reactions = sum(r);
        Ok(())
    }

    fn sample(&mut self, _: f64, _: &[f64], v: &[f64], _: &[f64]) -> Result<(), Error> {
        let mut u: Vec<f64> = v.iter().map(|x| self.alpha * x).collect();
        if let Some(term) = &self.modal {
            let mut mv = vec![0.0; v.len()];
            shared_pattern_mul(&self.pattern, &[(&self.mass, v)], &mut mv);
            for (i, c) in term.coefficients.iter().enumerate() {
                let phi = term.shapes.col(i);
                let rate: f64 = (0..v.len()).map(|d| phi[d] * mv[d]).sum();
                for (d, x) in u.iter_mut().enumerate() {
                    *x += c * rate * phi[d];
                }
            }
        }
        self.map.nodal_into(&u, &mut self.velocity);
        let ground = self.conductor_momentum(&u);
        self.ground.push(ground);
        self.map.nodal_into(v, &mut self.velocity);
        let (mut f, mut ps) = ([0.0; 3], [0.0; 3]);
        // The aerodynamic force densities are linear along each element, in
        // the frame (e_y, e_n) of the element's span.
        let density = |span: usize, k: usize| {
            let [fy, fz] = self.load.density(span, k, v);
            let (ey, en) = (
                self.mesh.spans[span].out_of_plane,
                self.mesh.spans[span].in_plane,
            );
            [0, 1, 2].map(|c| fy * ey[c] + fz * en[c])
        };
        for e in &self.mesh.cables {
            let [a, b] = e.nodes;
            let (na, nb) = (&self.mesh.nodes[a], &self.mesh.nodes[b]);
            let l = norm([nb.x - na.x, nb.y - na.y, nb.z - na.z]);
            add(&mut f, 0.5 * l, density(e.span, a));
            add(&mut f, 0.5 * l, density(e.span, b));
        }
        let p = self.conductor_momentum(v);
        // A rigid string's centre moves half as fast as its clamp.
        for &(node, mass) in &self.strings {
            add(&mut ps, 0.5 * mass, self.velocity[node]);
        }
        self.sum_r.push(self.reactions);
        self.aero.push(f);
        self.conductor.push(p);
        self.string_momentum.push(ps);
        Ok(())
    }
}

impl Balance {
    /// ∫ m x ds of the conductor for a velocity-like DOF field `x` (the
    /// nodal map of `x` must be in `self.velocity`): of the components
    /// normal to the chord (e_n, e_y) linear between nodes, and of the
    /// chord-wise component linear between the span's ends (the stretching
    /// is uniform along the chord): m L0 (x*_a + x*_b)/2 along e_c per span.
    fn conductor_momentum(&self, x: &[f64]) -> Vec3 {
        let mut p = [0.0; 3];
        for e in &self.mesh.cables {
            let span = &self.mesh.spans[e.span];
            let transverse = |k: usize| {
                let u = self.velocity[k];
                let dot = |d: Vec3| u[0] * d[0] + u[1] * d[1] + u[2] * d[2];
                let (n, y) = (dot(span.in_plane), dot(span.out_of_plane));
                [0, 1, 2].map(|c| n * span.in_plane[c] + y * span.out_of_plane[c])
            };
            let [a, b] = e.nodes;
            add(&mut p, 0.5 * e.cable.mass, transverse(a));
            add(&mut p, 0.5 * e.cable.mass, transverse(b));
        }
        for span in &self.mesh.spans {
            let chordwise = |end: &[(Option<usize>, f64); 2]| -> f64 {
                end.iter().filter_map(|(d, c)| d.map(|d| c * x[d])).sum()
            };
            let mean = 0.5 * (chordwise(&span.ends[0]) + chordwise(&span.ends[1]));
            add(&mut p, span.mass * mean, span.chord);
        }
        p
    }
}

/// Reference: Newton's second law for the whole system (conductor, ice,
/// strings): Σ_supports R = W + F_aero − dP/dt − P_c(u), R the force on the
/// supports, W the weight, F_aero the mean plus the dynamic aerodynamic
/// force, P the momentum of conductor and strings, P_c(u) the conductor's
/// momentum of the damping's velocity field u = α v + Φ diag(c) Φᵀ M v: the
/// mass-proportional parts of the damping (α M and the modal term M Φ
/// diag(c) Φᵀ M), a force to ground, not through the supports; the strings'
/// share of C acts on their rotation. The stiffness-proportional part β K,
/// span term included, is internal and reaches the supports.
///
/// Goal: the galloping three-span section (Newmark average acceleration,
/// every step sampled, started from a 0.5 m half-sine) balances at every
/// step to 1e-10 of the range of Σ R (41.5 kN). dP/dt is taken over each step with the
/// scheme's own kinematics, v₁ − v₀ = (a₀ + a₁) dt/2, so the balance is
/// compared at the step's midpoint, (B₀ + B₁)/2. What is left is the
/// Newmark load iteration's tolerance. Measured: 8.0e-7 N, 1.9e-11 of the
/// range with the modal damping (3.8e-8 N, 9.1e-13, with Rayleigh; 3.5e-4 N
/// when a clamp's force density was taken in the next
/// span's frame for both its elements, a chord-wise share the transverse
/// DOFs of the left span could not carry); leaving out the conductor's
/// longitudinal momentum leaves 1.1 kN (2.6e-2), and, measured before that
/// inertia entered the model, the strings' inertia or the ground damping
/// α P_c 1.4e-2 or 6e-4.
/// (A central difference of P leaves its O(ω² dt²) error instead: 3e-2
/// here, the half-sine start exciting high modes.)
/// The lumped mass (`mesh.mass = "lumped"`) balances the same way: every
/// row of either mass matrix sums to the same share of the element's (and
/// the span's) mass, so the momentum above is the model's 1ᵀ M v for both.
#[test]
fn reactions_balance_weight_wind_and_inertia_in_a_galloping_run() {
    for mass in [MassKind::Averaged, MassKind::Lumped] {
        balance(mass);
    }
}

fn balance(mass: MassKind) {
    let mut s = section("meshes/three-span-section.toml");
    s.mass = mass;
    if let Some(solver) = s.solver.as_mut() {
        solver.duration = 40.0;
        solver.output_every = 1;
        solver.initial_amplitude = 0.5;
    }
    let mut t = Transient::prepare(s).unwrap();
    let strings = t
        .section
        .supports
        .iter()
        .enumerate()
        .filter_map(|(i, s)| match s.kind {
            SupportKind::Suspension { mass, .. } => Some((i * t.section.elements_per_span, mass)),
            SupportKind::DeadEnd => None,
        })
        .collect();
    let mesh = t.model.mesh.clone();
    let mut sink = Balance {
        map: NodalMap::new(&mesh),
        velocity: vec![[0.0; 3]; mesh.nodes.len()],
        load: AeroLoad::new(&t.section, &t.state, &mesh).expect("the case has wind"),
        strings,
        mesh,
        pattern: t.model.pattern.symbolic().clone(),
        mass: t.model.mass.val().to_vec(),
        alpha: t.model.structural_damping.rayleigh.alpha,
        modal: t.model.structural_damping.modal.clone(),
        ground: Vec::new(),
        reactions: [0.0; 3],
        sum_r: Vec::new(),
        aero: Vec::new(),
        conductor: Vec::new(),
        string_momentum: Vec::new(),
    };
    let outcome = t.run(&mut sink, |_| ()).unwrap();
    assert!(outcome.failure.is_none());
    // The static part: the spans' distributed loads (weight and mean wind,
    // per unstretched length) and the strings' weight.
    let mut statics = [0.0; 3];
    for (j, load) in statics::span_loads(&t.section).iter().enumerate() {
        let l0 = t.state.spans[j].catenary.unstretched_length;
        statics[1] += load[0] * l0;
        statics[2] += load[1] * l0;
    }
    for &(_, mass) in &sink.strings {
        statics[2] -= mass * t.section.gravity;
    }
    let static_sum = sum(&SupportReactions::new(&t.section, &t.state, &t.model).statics);
    for c in 0..3 {
        assert!(
            (static_sum[c] - statics[c]).abs() < 1e-9 * norm(statics),
            "static {static_sum:?} vs loads {statics:?}"
        );
    }
    // The modal model's term is there to be balanced.
    assert!(sink.modal.is_some());
    let dt = t.dt;
    let balance = |k: usize| -> Vec3 {
        let (r, f, g) = (sink.sum_r[k], sink.aero[k], sink.ground[k]);
        [0, 1, 2].map(|c| r[c] - statics[c] - f[c] + g[c])
    };
    let momentum = |k: usize| {
        let (p, s) = (sink.conductor[k], sink.string_momentum[k]);
        [0, 1, 2].map(|c| p[c] + s[c])
    };
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for r in &sink.sum_r {
        for c in 0..3 {
            lo[c] = lo[c].min(r[c]);
            hi[c] = hi[c].max(r[c]);
        }
    }
    let range = (0..3).map(|c| hi[c] - lo[c]).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for k in 1..sink.sum_r.len() {
        let (b0, b1) = (balance(k - 1), balance(k));
        let (p0, p1) = (momentum(k - 1), momentum(k));
        for c in 0..3 {
            let residual = 0.5 * (b0[c] + b1[c]) + (p1[c] - p0[c]) / dt;
            worst = worst.max(residual.abs());
        }
    }
    println!(
        "{mass:?} balance: worst residual {worst:.3e} N over a range of {range:.1} N ({:.2e})",
        worst / range
    );
    assert!(range > 1000.0, "the run must load the supports: {range} N");
    assert!(
        worst < 1e-10 * range,
        "{mass:?}: residual {worst} N, range {range} N"
    );
}

/// Reference: a level span between dead-ends is mirror symmetric, so in a
/// symmetric in-plane mode (Irvine & Caughey 1974) both ends carry the same
/// vertical dynamic reaction, which oscillates at the mode's frequency.
///
/// Goal: free vibration (no wind, no damping, Newmark average acceleration,
/// 0.01 s) started in the first symmetric in-plane mode of the 300 m Drake
/// span: |R_z,left − R_z,right| below 1e-8 of the amplitude at every step;
/// the zero crossings give ω within 1e-3 (Newmark's period error is
/// (ω dt)²/12, 2e-5 here).
#[test]
fn a_symmetric_mode_loads_both_ends_alike_at_its_frequency() {
    let s = section("meshes/single-span-300m.toml");
    let state = statics::solve(&s).unwrap();
    let model = LinearModel::new(&s, &state);
    let modes = modal::solve(&model, &ModalOptions::new(6)).unwrap();
    let index = modes
        .modes
        .iter()
        .position(|m| m.family == Family::InPlane && m.symmetry == Symmetry::Symmetric)
        .unwrap();
    let omega = modes.modes[index].omega;
    let n = model.dof_count();
    let shape = modes.shapes.col(index);
    let largest = (0..n).map(|i| shape[i].abs()).fold(0.0, f64::max);
    let mut state0 = State::at_rest(n);
    for i in 0..n {
        state0.q[i] = 0.1 * shape[i] / largest;
    }
    let reactions = SupportReactions::new(&s, &state, &model);
    let mut accelerations = Accelerations::new(model.structure()).unwrap();
    let dt = 0.01;
    let mut newmark =
        Newmark::new(model.structure(), NewmarkParams::AVERAGE_ACCELERATION, dt).unwrap();
    let span = &model.mesh.spans[0];
    let scale = span.ea / span.effective_length;
    let lowrank = &model.lowrank;
    let loads = [[0.0; 3]; 2];
    let mut out = [[0.0; 3]; 2];
    let (mut time, mut left, mut right) = (Vec::new(), Vec::new(), Vec::new());
    let periods = 5.0;
    let steps = (periods * std::f64::consts::TAU / omega / dt).ceil() as usize;
    let mut st = state0;
    for step in 0..=steps {
        if step > 0 {
            newmark.step(&mut st, &mut FreeVibration).unwrap();
        }
        let h = [scale.sqrt() * (0..n).map(|i| lowrank[(i, 0)] * st.q[i]).sum::<f64>()];
        let a = accelerations.solve(&mut FreeVibration, st.t, &st.q, &st.v);
        reactions.dynamic_into(&st.q, &st.v, a, &h, &loads, &mut out);
        time.push(st.t);
        left.push(out[0][2]);
        right.push(out[1][2]);
    }
    let amplitude = left.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let asymmetry = left
        .iter()
        .zip(&right)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    println!("amplitude {amplitude:.3} N, asymmetry {asymmetry:.3e} N");
    assert!(amplitude > 1.0, "{amplitude}");
    assert!(
        asymmetry < 1e-8 * amplitude,
        "{asymmetry} N of {amplitude} N"
    );
    // Zero crossings of the left reaction, interpolated linearly.
    let crossings: Vec<f64> = (1..left.len())
        .filter(|&k| left[k - 1].signum() != left[k].signum())
        .map(|k| {
            let (a, b) = (left[k - 1], left[k]);
            time[k - 1] + dt * a / (a - b)
        })
        .collect();
    assert!(crossings.len() >= 8, "{} crossings", crossings.len());
    let half_periods = (crossings.len() - 1) as f64;
    let measured = std::f64::consts::PI * half_periods / (crossings.last().unwrap() - crossings[0]);
    println!("omega measured {measured:.6} rad/s, mode {omega:.6} rad/s");
    assert!(((measured - omega) / omega).abs() < 1e-3);
}
