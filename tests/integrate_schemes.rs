//! RK4 and Newmark/HHT on a model whose exact solution is known: a taut
//! string of linear elements with consistent mass (plus a rank-one stiffness
//! term, to exercise the Woodbury path), set vibrating in one of its discrete
//! modes. A discrete mode φ with K φ = ω² M φ evolves exactly as
//! q(t) = φ cos ω t, so every error below is the scheme's own.
//!
//! References: orders of accuracy and the energy conservation of the
//! average-acceleration rule (Newmark 1959; Hughes, *The Finite Element
//! Method*, 2000, §9.1); HHT-α (Hilber, Hughes & Taylor 1977).

use faer::sparse::SymbolicSparseColMat;
use faer::Mat;
use gallop::error::IntegrateError;
use gallop::integrate::newmark::{Newmark, NewmarkParams};
use gallop::integrate::rk4::Rk4;
use gallop::integrate::stability::rk4_step_limit;
use gallop::integrate::{Forcing, FreeVibration, State, Structure};
use gallop::linalg::ColumnBlocks;
use nalgebra::{DMatrix, DVector};

const TENSION: f64 = 25_000.0; // N
const MASS: f64 = 2.375; // kg/m
const LENGTH: f64 = 300.0; // m

/// Taut string with `elements` elements (interior nodes only), damping
/// `c_mass · M`, and a rank-one term k u uᵀ with u = (1, …, 1)/√n.
fn string(elements: usize, c_mass: f64, k_rank: f64) -> (Structure, DMatrix<f64>, DMatrix<f64>) {
    let n = elements - 1;
    let h = LENGTH / elements as f64;
    let (ke, me) = (TENSION / h, MASS * h / 6.0);
    let mut tri = sprs::TriMat::new((n, n));
    let mut k = DMatrix::zeros(n, n);
    let mut m = DMatrix::zeros(n, n);
    for e in 0..elements {
        let nodes = [e.checked_sub(1), (e < n).then_some(e)];
        for (a, i) in nodes.iter().enumerate() {
            for (b, j) in nodes.iter().enumerate() {
                if let (Some(i), Some(j)) = (i, j) {
                    let sign = if a == b { 1.0 } else { -1.0 };
                    k[(*i, *j)] += sign * ke;
                    m[(*i, *j)] += me * if a == b { 2.0 } else { 1.0 };
                    tri.add_triplet(*i, *j, 0.0);
                }
            }
        }
    }
    let csc: sprs::CsMat<f64> = tri.to_csc();
    let (col_ptr, row_idx, _) = csc.into_raw_storage();
    let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
    let values = |dense: &DMatrix<f64>| -> Vec<f64> {
        let mut v = Vec::new();
        for j in 0..n {
            for &i in pattern.row_idx_of_col_raw(j) {
                v.push(dense[(i, j)]);
            }
        }
        v
    };
    let u_entry = (k_rank / n as f64).sqrt();
    let lowrank = ColumnBlocks::from_dense(Mat::from_fn(n, 1, |_, _| u_entry).as_ref());
    let mut k_full = k.clone();
    k_full.add_scalar_mut(k_rank / n as f64);
    let (mass, damping, stiffness) = (values(&m), values(&(m.clone() * c_mass)), values(&k));
    let structure = Structure::new(pattern, mass, damping, stiffness, lowrank);
    (structure, k_full, m)
}

/// The discrete eigenpairs (ω² ascending, M-normalised vectors).
fn modes(k: &DMatrix<f64>, m: &DMatrix<f64>) -> (Vec<f64>, DMatrix<f64>) {
    let l = m.clone().cholesky().unwrap().l();
    let l_inv = l.clone().try_inverse().unwrap();
    let a = &l_inv * k * l_inv.transpose();
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let vectors = l_inv.transpose() * &eig.eigenvectors;
    let sorted = DMatrix::from_fn(k.nrows(), order.len(), |i, c| vectors[(i, order[c])]);
    (order.iter().map(|&i| eig.eigenvalues[i]).collect(), sorted)
}

fn start(phi: &DVector<f64>) -> State {
    let mut s = State::at_rest(phi.len());
    s.q.copy_from_slice(phi.as_slice());
    s
}

/// Max-norm error at time `t_end` against φ cos ωt. Taken a quarter period
/// off a whole number of periods, where the phase error shows at first order
/// (at whole periods sin ωt = 0 and only the amplitude error would show).
fn error_at<S>(mut step: S, phi: &DVector<f64>, omega: f64, dt: f64, t_end: f64) -> f64
where
    S: FnMut(&mut State) -> Result<(), IntegrateError>,
{
    let mut state = start(phi);
    let steps = (t_end / dt).round() as usize;
    for _ in 0..steps {
        step(&mut state).unwrap();
    }
    let c = (omega * state.t).cos();
    state
        .q
        .iter()
        .zip(phi.iter())
        .map(|(q, p)| (q - p * c).abs())
        .fold(0.0, f64::max)
}

/// Observed order log2(e_h / e_{h/2}) of every halving within `tolerance` of
/// `expected`.
fn assert_order(errors: &[f64], expected: f64, tolerance: f64) {
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!(
            (order - expected).abs() < tolerance,
            "observed order {order} from {errors:?}"
        );
    }
}

#[test]
fn rk4_is_fourth_order() {
    let (s, k, m) = string(20, 0.0, 4.0e3);
    let (w2, v) = modes(&k, &m);
    let (omega, phi) = (w2[0].sqrt(), v.column(0).into_owned());
    let period = 2.0 * std::f64::consts::PI / omega;
    let errors: Vec<f64> = [40.0, 80.0, 160.0]
        .iter()
        .map(|per| {
            let dt = period / per;
            let mut rk = Rk4::new(s.clone(), dt).unwrap();
            error_at(
                |st| rk.step(st, &mut FreeVibration),
                &phi,
                omega,
                dt,
                3.25 * period,
            )
        })
        .collect();
    assert_order(&errors, 4.0, 0.15);
}

#[test]
fn newmark_average_acceleration_is_second_order() {
    let (s, k, m) = string(20, 0.0, 4.0e3);
    let (w2, v) = modes(&k, &m);
    let (omega, phi) = (w2[1].sqrt(), v.column(1).into_owned());
    let period = 2.0 * std::f64::consts::PI / omega;
    let errors: Vec<f64> = [40.0, 80.0, 160.0]
        .iter()
        .map(|per| {
            let dt = period / per;
            let mut nm = Newmark::new(s.clone(), NewmarkParams::AVERAGE_ACCELERATION, dt).unwrap();
            error_at(
                |st| nm.step(st, &mut FreeVibration),
                &phi,
                omega,
                dt,
                3.25 * period,
            )
        })
        .collect();
    assert_order(&errors, 2.0, 0.1);
}

#[test]
fn average_acceleration_keeps_the_energy_over_1000_periods() {
    // Undamped, a mix of the first three modes; the trapezoidal rule
    // conserves ½vᵀMv + ½qᵀKq exactly for linear systems (round-off only).
    let (s, k, m) = string(30, 0.0, 1.0e4);
    let (w2, v) = modes(&k, &m);
    let phi = v.column(0) + 0.3 * v.column(1) + 0.1 * v.column(2);
    let period = 2.0 * std::f64::consts::PI / w2[0].sqrt();
    let dt = period / 50.0;
    let mut nm = Newmark::new(s.clone(), NewmarkParams::AVERAGE_ACCELERATION, dt).unwrap();
    let mut state = start(&phi.into_owned());
    let e0 = s.energy(&state.q, &state.v);
    let mut worst: f64 = 0.0;
    for _ in 0..50_000 {
        nm.step(&mut state, &mut FreeVibration).unwrap();
        worst = worst.max((s.energy(&state.q, &state.v) - e0).abs() / e0);
    }
    assert!(worst < 1e-9, "energy drift {worst}");
}

#[test]
fn free_vibration_frequency_is_the_modal_one() {
    let (s, k, m) = string(20, 0.0, 4.0e3);
    let (w2, v) = modes(&k, &m);
    let (omega, phi) = (w2[0].sqrt(), v.column(0).into_owned());
    let period = 2.0 * std::f64::consts::PI / omega;
    let dt = period / 200.0;
    let mut rk = Rk4::new(s, dt).unwrap();
    let mut state = start(&phi);
    let mid = phi.iamax(); // the centre node may sit on a node of the mode
    let mut crossings = Vec::new();
    let mut previous = state.q[mid];
    while state.t < 20.0 * period {
        rk.step(&mut state, &mut FreeVibration).unwrap();
        if previous < 0.0 && state.q[mid] >= 0.0 {
            let frac = previous / (previous - state.q[mid]);
            crossings.push(state.t - dt + frac * dt);
        }
        previous = state.q[mid];
    }
    let measured = (crossings.len() - 1) as f64 / (crossings.last().unwrap() - crossings[0]);
    let expected = omega / (2.0 * std::f64::consts::PI);
    assert!(
        ((measured - expected) / expected).abs() < 1e-5,
        "{measured} Hz vs {expected} Hz"
    );
}

#[test]
fn rk4_refuses_a_step_above_its_stability_limit() {
    // The limit from the exact highest frequency (dense eigen, no damping):
    // |λ dt| ≤ 2√2 on the imaginary axis.
    let (s, k, m) = string(40, 0.0, 4.0e3);
    let (w2, _) = modes(&k, &m);
    let omega_max = w2.last().unwrap().sqrt();
    let exact = rk4_step_limit(omega_max, 0.0);
    assert!((exact * omega_max - 2.0 * std::f64::consts::SQRT_2).abs() < 1e-6);
    match Rk4::new(s.clone(), 1.01 * exact) {
        Err(IntegrateError::TimeStepTooLarge {
            limit,
            omega_max: est,
            ..
        }) => {
            assert!(
                limit < exact && limit > 0.85 * exact,
                "limit {limit} vs exact {exact}"
            );
            assert!(
                (est - omega_max).abs() < 0.02 * omega_max,
                "ω_max {est} vs {omega_max}"
            );
        }
        other => panic!("expected a refusal, got {other:?}"),
    }
    // Just inside the accepted limit, many steps stay bounded.
    let accepted = match Rk4::new(s.clone(), 1.01 * exact) {
        Err(IntegrateError::TimeStepTooLarge { limit, .. }) => limit,
        _ => unreachable!(),
    };
    let mut rk = Rk4::new(s, accepted).unwrap();
    let mut state = State::at_rest(w2.len());
    state
        .q
        .iter_mut()
        .enumerate()
        .for_each(|(i, q)| *q = if i % 2 == 0 { 1e-3 } else { -1e-3 });
    for _ in 0..20_000 {
        rk.step(&mut state, &mut FreeVibration).unwrap();
    }
    assert!(state.q.iter().all(|q| q.abs() < 1e-2));
}

#[test]
fn hht_damps_the_highest_modes_and_spares_the_lowest() {
    let (s, k, m) = string(30, 0.0, 0.0);
    let (w2, v) = modes(&k, &m);
    let (low, high) = (
        v.column(0).into_owned(),
        v.column(w2.len() - 1).into_owned(),
    );
    let dt = 2.0 * std::f64::consts::PI / w2[0].sqrt() / 40.0;
    let decay = |phi: &DVector<f64>| {
        let mut nm = Newmark::new(s.clone(), NewmarkParams::hht(0.1), dt).unwrap();
        let mut state = start(phi);
        let e0 = s.energy(&state.q, &state.v);
        for _ in 0..400 {
            nm.step(&mut state, &mut FreeVibration).unwrap();
        }
        s.energy(&state.q, &state.v) / e0
    };
    let (kept, left) = (decay(&low), decay(&high));
    assert!(kept > 0.95, "lowest mode kept {kept} of its energy");
    assert!(left < 1e-6, "highest mode kept {left} of its energy");
}

/// Velocity-proportional load −c v applied through the load interface.
struct ViscousLoad {
    mass: Structure,
    c: f64,
}

impl Forcing for ViscousLoad {
    fn force(&mut self, _: f64, _: &[f64], v: &[f64], f: &mut [f64]) {
        gallop::linalg::shared_pattern_mul(self.mass.pattern(), &[(self.mass.mass(), v)], f);
        f.iter_mut().for_each(|x| *x *= -self.c);
    }
}

#[test]
fn state_dependent_load_is_iterated_to_the_implicit_solution() {
    // −c M v as a load must give what the same term in C gives, to the
    // iteration tolerance: the fixed point reproduces the implicit scheme.
    let c = 0.05;
    let (plain, k, m) = string(20, 0.0, 4.0e3);
    let (damped, _, _) = string(20, c, 4.0e3);
    let (w2, v) = modes(&k, &m);
    let phi = v.column(0).into_owned();
    let dt = 2.0 * std::f64::consts::PI / w2[0].sqrt() / 60.0;
    let mut a = Newmark::new(plain.clone(), NewmarkParams::AVERAGE_ACCELERATION, dt).unwrap();
    let mut b = Newmark::new(damped, NewmarkParams::AVERAGE_ACCELERATION, dt).unwrap();
    let (mut sa, mut sb) = (start(&phi), start(&phi));
    let mut load = ViscousLoad { mass: plain, c };
    for _ in 0..600 {
        a.step(&mut sa, &mut load).unwrap();
        b.step(&mut sb, &mut FreeVibration).unwrap();
    }
    let scale = sb.q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff =
        sa.q.iter()
            .zip(&sb.q)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(diff < 1e-8 * scale, "difference {diff} of {scale}");
    // And the amplitude decays as e^{-ct/2}.
    let expected = (-0.5 * c * sb.t).exp();
    let measured = (phi.dot(&(&m * DVector::from_column_slice(&sb.q))))
        .hypot(phi.dot(&(&m * DVector::from_column_slice(&sb.v))) / w2[0].sqrt());
    assert!(
        (measured - expected).abs() < 2e-3 * expected,
        "{measured} vs {expected}"
    );
}

/// A load that turns NaN at its third call: each scheme stops with
/// [`IntegrateError::Diverged`] at that step, instead of stepping on.
struct PoisonedLoad {
    calls: usize,
}

impl Forcing for PoisonedLoad {
    fn force(&mut self, _: f64, _: &[f64], _: &[f64], f: &mut [f64]) {
        self.calls += 1;
        let value = if self.calls >= 3 { f64::NAN } else { 0.0 };
        f.fill(value);
    }
}

#[test]
fn a_non_finite_state_stops_every_scheme() {
    use gallop::integrate::newmark::LoadCoupling;
    let (structure, k, m) = string(20, 0.0, 0.0);
    let (_, phi) = modes(&k, &m);
    let phi: DVector<f64> = phi.column(0).into();
    let diverged = |result: &Result<(), IntegrateError>| {
        matches!(result, Err(IntegrateError::Diverged { .. }))
    };
    let mut rk4 = Rk4::new(structure.clone(), 1e-3).unwrap();
    let (mut state, mut load) = (start(&phi), PoisonedLoad { calls: 0 });
    // RK4 calls the load four times a step: NaN in the first step's third stage.
    assert!(diverged(&rk4.step(&mut state, &mut load)));
    for coupling in [LoadCoupling::Explicit, LoadCoupling::default()] {
        let mut newmark =
            Newmark::new(structure.clone(), NewmarkParams::AVERAGE_ACCELERATION, 1e-2).unwrap();
        newmark.load = coupling;
        let (mut state, mut load) = (start(&phi), PoisonedLoad { calls: 0 });
        let mut steps = 0;
        let stopped = loop {
            steps += 1;
            let result = newmark.step(&mut state, &mut load);
            if result.is_err() || steps == 10 {
                break result;
            }
        };
        assert!(diverged(&stopped), "{coupling:?}: {stopped:?}");
        assert!(steps <= 2, "{coupling:?}: stopped only at step {steps}");
    }
}
