//! The 2-DOF conductor segment of thesis eq. 2.36–2.37 and 3.1–3.7, integrated
//! by fixed-step RK4 (sec. 3.2).
//!
//! Goals: the RK4 solution agrees with an independent integration (Kutta's
//! 3/8 rule, 64 times finer, right-hand side written out here from the
//! equations) and converges at order 4; still-air free vibration keeps the
//! Table 3.2 frequencies; the structural damping ratio of eq. 3.6–3.7 comes
//! back from the decay; the RK4 step limit is enforced.
//! Axes: outputs in the thesis's X (downwind), Y (down).

use gallop::error::{Error, IntegrateError};
use gallop::thesis::forces::QuasiSteadyCoefficients;
use gallop::thesis::segment::{
    irvine_lambda_sq, simulate_segment, simulate_segment_with, string_omega_rad_s,
    tension_for_sag_ratio, ForceModel, OrbitSample, SegmentParams, RK4_STABILITY_LIMIT,
};
use gallop::thesis::ThesisError;
use std::f64::consts::PI;

/// Right-hand side in thesis axes, state [X, Y, Ẋ, Ẏ], written from eq. 3.6–3.7
/// with the forces of eq. 2.61/2.63 (thesis) or the full relative wind.
fn rhs(p: &SegmentParams, s: [f64; 4]) -> [f64; 4] {
    let m = p.conductor_mass_kg_m + p.ice_density_kg_m3 * p.ice_area_m2;
    let (u, b) = (p.wind_speed_m_s, p.beta_deg.to_radians());
    let (vx, vy) = (s[2], s[3]);
    let k = 0.5 * p.rho_air_kg_m3 * p.diameter_m;
    let (cd, cl) = (p.c_d, p.c_l);
    let (fx, fy) = match p.force_model {
        ForceModel::ThesisLinearised => {
            let (uox, uoy) = (u * b.cos(), u * b.sin());
            let fx = k
                * (u * u * (cd - cl * uoy / uox)
                    + vy * (2.0 * uoy * cd - u * u * cl / uox - 2.0 * uoy * uoy * cl / uox)
                    + 2.0 * vx * (-cd * uox + cl * uoy)
                    + 2.0 * vx * vy * cl);
            let fy = k
                * (u * u * (cd * uoy / uox + cl)
                    + vy * (u * u * cd / uox + 2.0 * uoy * uoy * cd / uox + 2.0 * uoy * cl)
                    - 2.0 * vx * (cd * uoy + cl * uox)
                    - 2.0 * vx * vy * cd);
            (fx, fy)
        }
        ForceModel::RelativeVelocity => {
            // Relative wind in (downwind, up); the section moves with (Ẋ, -Ẏ).
            let ur = [u * b.cos() - vx, u * b.sin() + vy];
            let sp = ur[0].hypot(ur[1]);
            let fz_up = k * sp * (cd * ur[1] + cl * ur[0]);
            (k * sp * (cd * ur[0] - cl * ur[1]), -fz_up)
        }
    };
    let wz = p.omega_y_rad_s * (1.0 + 8.0 * p.lambda_sq / PI.powi(4)).sqrt();
    let wx = p.omega_x_rad_s;
    let z = p.damping_ratio;
    [
        vx,
        vy,
        fx / m - 2.0 * z * wx * vx - wx * wx * s[0],
        fy / m - 2.0 * z * wz * vy - wz * wz * s[1],
    ]
}

/// Kutta's 3/8 rule, `sub` steps per output sample of the run it checks.
fn reference(p: &SegmentParams, sub: usize) -> Vec<[f64; 3]> {
    let h = p.dt_s / sub as f64;
    let n = (p.duration_s / p.dt_s).round() as usize;
    let mut s = p.initial_thesis_axes;
    let mut out = vec![[0.0, s[0], s[1]]];
    let add = |a: [f64; 4], terms: &[(f64, [f64; 4])]| {
        let mut r = a;
        for (c, k) in terms {
            for i in 0..4 {
                r[i] += h * c * k[i];
            }
        }
        r
    };
    for step in 1..=n {
        for _ in 0..sub {
            let k1 = rhs(p, s);
            let k2 = rhs(p, add(s, &[(1.0 / 3.0, k1)]));
            let k3 = rhs(p, add(s, &[(-1.0 / 3.0, k1), (1.0, k2)]));
            let k4 = rhs(p, add(s, &[(1.0, k1), (-1.0, k2), (1.0, k3)]));
            s = add(
                s,
                &[
                    (1.0 / 8.0, k1),
                    (3.0 / 8.0, k2),
                    (3.0 / 8.0, k3),
                    (1.0 / 8.0, k4),
                ],
            );
        }
        out.push([step as f64 * p.dt_s, s[0], s[1]]);
    }
    out
}

fn max_error(run: &[OrbitSample], reference: &[[f64; 3]], stride: usize) -> f64 {
    run.iter()
        .enumerate()
        .map(|(i, s)| {
            let r = reference[i * stride];
            assert!((s.t_s - r[0]).abs() < 1e-9);
            (s.x_m - r[1]).hypot(s.y_m - r[2])
        })
        .fold(0.0, f64::max)
}

fn windy(model: ForceModel) -> SegmentParams {
    SegmentParams {
        wind_speed_m_s: 6.4,
        beta_deg: 30.0,
        damping_ratio: 0.01,
        duration_s: 2.0,
        force_model: model,
        ..SegmentParams::iced_theta90()
    }
}

#[test]
fn eq_3_6_3_7_rk4_agrees_with_a_finer_independent_integration() {
    for model in [ForceModel::ThesisLinearised, ForceModel::RelativeVelocity] {
        let p = windy(model);
        let run = simulate_segment(&p).unwrap();
        println!("{run}");
        let reference = reference(&p, 64);
        let scale = run
            .samples
            .iter()
            .map(|s| s.x_m.hypot(s.y_m))
            .fold(0.0, f64::max);
        assert!(scale > 1e-5, "{model:?}: the wind must move the segment");
        let err = max_error(&run.samples, &reference, 1);
        // RK4's phase error, (omega dt)^5 / 120 per step, accumulated over the run.
        let wdt = 39.35 * p.dt_s;
        let bound = wdt.powi(4) * 39.35 * p.duration_s / 120.0 * scale;
        println!("{model:?}: max error {err:e} m, RK4 phase-error estimate {bound:e} m");
        assert!(err < bound, "{model:?}: error {err:e} for bound {bound:e}");
    }
}

#[test]
fn eq_3_6_3_7_rk4_observed_order_is_four() {
    for model in [ForceModel::ThesisLinearised, ForceModel::RelativeVelocity] {
        let coarse = 8e-3;
        let reference = reference(
            &SegmentParams {
                dt_s: coarse / 4.0,
                ..windy(model)
            },
            64,
        );
        let errors: Vec<f64> = [1usize, 2, 4]
            .iter()
            .map(|&halvings| {
                let p = SegmentParams {
                    dt_s: coarse / halvings as f64,
                    sample_every: halvings,
                    ..windy(model)
                };
                let run = simulate_segment(&p).unwrap();
                max_error(&run.samples, &reference, 4)
            })
            .collect();
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            println!(
                "{model:?}: errors {:e} -> {:e}, observed order {order:.3}",
                w[0], w[1]
            );
            assert!((3.8..4.2).contains(&order), "{model:?}: order {order}");
        }
    }
}

/// Zero crossings of `f` (linear interpolation), from the second on.
fn mean_period(samples: &[OrbitSample], f: impl Fn(&OrbitSample) -> f64) -> f64 {
    let mut crossings = Vec::new();
    for w in samples.windows(2) {
        let (a, b) = (f(&w[0]), f(&w[1]));
        if a < 0.0 && b >= 0.0 {
            crossings.push(w[0].t_s + (w[1].t_s - w[0].t_s) * a / (a - b));
        }
    }
    let n = crossings.len() - 1;
    (crossings[n] - crossings[0]) / n as f64
}

#[test]
fn table_3_2_undamped_still_air_free_vibration_keeps_its_frequency() {
    for model in [ForceModel::ThesisLinearised, ForceModel::RelativeVelocity] {
        let base = SegmentParams {
            wind_speed_m_s: 0.0,
            duration_s: 10.0,
            force_model: model,
            ..SegmentParams::default()
        };
        let px = SegmentParams {
            initial_thesis_axes: [1e-3, 0.0, 0.0, 0.0],
            ..base
        };
        let rx = simulate_segment(&px).unwrap();
        let wx = 2.0 * PI / mean_period(&rx.samples, |s| s.x_m);
        assert!((wx / 39.35 - 1.0).abs() < 1e-5, "{model:?}: omega_x {wx}");
        if model == ForceModel::ThesisLinearised {
            // No force at all without wind and vertical motion: a pure line.
            assert!(rx.metrics.major_axis_deg.abs() < 1e-6);
            assert!(rx.metrics.axis_ratio < 1e-6);
            assert!((rx.metrics.peak_to_peak_x_m - 2e-3).abs() < 2e-7);
        }

        let py = SegmentParams {
            initial_thesis_axes: [0.0, 1e-3, 0.0, 0.0],
            ..base
        };
        let ry = simulate_segment(&py).unwrap();
        let wy = 2.0 * PI / mean_period(&ry.samples, |s| s.y_m);
        assert!((wy / 39.19 - 1.0).abs() < 1e-5, "{model:?}: omega_y {wy}");
        if model == ForceModel::ThesisLinearised {
            assert!((ry.metrics.major_axis_deg - 90.0).abs() < 1e-6);
        }
    }
    // The linear thesis model at zero wind is exactly harmonic: compare with cos.
    let p = SegmentParams {
        wind_speed_m_s: 0.0,
        duration_s: 10.0,
        initial_thesis_axes: [1e-3, 0.0, 0.0, 0.0],
        ..SegmentParams::default()
    };
    let run = simulate_segment(&p).unwrap();
    let err = run
        .samples
        .iter()
        .map(|s| (s.x_m - 1e-3 * (39.35 * s.t_s).cos()).abs())
        .fold(0.0, f64::max);
    assert!(err < 1e-3 * 1e-5, "error {err:e}");
}

#[test]
fn irvine_sag_coupling_raises_the_vertical_frequency() {
    // One-mode Galerkin projection of h(t): omega_z^2 = omega_y^2 (1 + 8 lambda^2 / pi^4).
    let lambda_sq = 4.0 * PI * PI;
    let p = SegmentParams {
        wind_speed_m_s: 0.0,
        duration_s: 10.0,
        lambda_sq,
        initial_thesis_axes: [0.0, 1e-3, 0.0, 0.0],
        ..SegmentParams::default()
    };
    let run = simulate_segment(&p).unwrap();
    let expected = 39.19 * (1.0 + 32.0 / (PI * PI)).sqrt();
    assert!((run.omega_z_rad_s / expected - 1.0).abs() < 1e-12);
    let w = 2.0 * PI / mean_period(&run.samples, |s| s.y_m);
    assert!((w / expected - 1.0).abs() < 1e-5, "{w}");
}

#[test]
fn eq_3_6_3_7_structural_damping_ratio_is_recovered_from_the_decay() {
    for model in [ForceModel::ThesisLinearised, ForceModel::RelativeVelocity] {
        let zeta = 0.02;
        let p = SegmentParams {
            wind_speed_m_s: 0.0,
            damping_ratio: zeta,
            duration_s: 3.0,
            force_model: model,
            initial_thesis_axes: [0.0, 1e-3, 0.0, 0.0],
            ..SegmentParams::default()
        };
        let run = simulate_segment(&p).unwrap();
        // Peaks of Y by parabolic interpolation through three samples.
        let peaks: Vec<f64> = run
            .samples
            .windows(3)
            .filter(|w| w[1].y_m > w[0].y_m && w[1].y_m >= w[2].y_m)
            .map(|w| {
                let (a, b, c) = (w[0].y_m, w[1].y_m, w[2].y_m);
                b + (a - c).powi(2) / (8.0 * (2.0 * b - a - c))
            })
            .collect();
        let n = peaks.len() - 1;
        assert!(n >= 10);
        let delta = (peaks[0] / peaks[n]).ln() / n as f64;
        let measured = delta / (4.0 * PI * PI + delta * delta).sqrt();
        assert!(
            (measured / zeta - 1.0).abs() < 5e-3,
            "{model:?}: zeta {measured}"
        );
    }
}

#[test]
fn rk4_step_above_the_stability_limit_is_refused_with_the_limit() {
    let p = SegmentParams {
        wind_speed_m_s: 0.0,
        dt_s: 0.1,
        ..SegmentParams::default()
    };
    let err = simulate_segment(&p).unwrap_err();
    let ThesisError::StepTooLarge { limit_s, .. } = err else {
        panic!("{err}");
    };
    // Undamped still air: |lambda| = omega_x, the larger frequency.
    assert!((limit_s - RK4_STABILITY_LIMIT / 39.35).abs() < 1e-9 * limit_s);
    assert!(err.to_string().contains("dt <= 0.0718"), "{err}");
    let ok = SegmentParams {
        dt_s: 0.99 * limit_s,
        duration_s: 1.0,
        ..p
    };
    assert!(simulate_segment(&ok).is_ok());
}

#[test]
fn invalid_segment_parameters_are_refused() {
    let bad_mass = SegmentParams {
        conductor_mass_kg_m: -2.0,
        ..SegmentParams::default()
    };
    let err = simulate_segment(&bad_mass).unwrap_err();
    assert!(err.to_string().contains("conductor_mass_kg_m"), "{err}");
    let vertical_wind = SegmentParams {
        beta_deg: 90.0,
        ..SegmentParams::default()
    };
    let err = simulate_segment(&vertical_wind).unwrap_err();
    assert!(err.to_string().contains("beta_deg"), "{err}");
    // The full forces have no such singularity.
    let vertical_full = SegmentParams {
        force_model: ForceModel::RelativeVelocity,
        ..vertical_wind
    };
    assert!(simulate_segment(&vertical_full).is_ok());
    // Past vertical the wind would come from downwind: refused by name in
    // either model, not wrapped round.
    for beta_deg in [90.5, -91.0, 1000.0] {
        for force_model in [ForceModel::ThesisLinearised, ForceModel::RelativeVelocity] {
            let p = SegmentParams {
                beta_deg,
                force_model,
                ..SegmentParams::default()
            };
            let err = simulate_segment(&p).unwrap_err();
            assert!(err.to_string().contains("beta_deg"), "{err}");
        }
    }
    for p in [
        SegmentParams {
            dt_s: 0.0,
            ..SegmentParams::default()
        },
        SegmentParams {
            damping_ratio: 1.5,
            ..SegmentParams::default()
        },
        SegmentParams {
            sample_every: 0,
            ..SegmentParams::default()
        },
        SegmentParams {
            duration_s: f64::INFINITY,
            ..SegmentParams::default()
        },
    ] {
        assert!(matches!(
            simulate_segment(&p),
            Err(ThesisError::Invalid { .. })
        ));
    }
}

#[test]
fn eq_2_37_thesis_forces_make_the_bare_conductor_gallop_full_forces_do_not() {
    // Sec. 2.5: bare conductor, C_D = 1, C_L = 0.65, U = 5 m/s, no structural damping.
    // The step response decays in X before Y's growth dominates: run 60 s.
    let thesis = simulate_segment(&SegmentParams {
        duration_s: 60.0,
        ..SegmentParams::default()
    })
    .unwrap();
    let full = simulate_segment(&SegmentParams {
        duration_s: 60.0,
        force_model: ForceModel::RelativeVelocity,
        ..SegmentParams::default()
    })
    .unwrap();
    println!("{thesis}\n{full}");
    // Thesis: the drag's vertical term +1/2 rho D U C_D Ẏ is negative damping.
    let c = thesis.aero_damping_thesis_axes;
    assert!((c[1][1] + 0.5 * 1.25 * 0.03556 * 5.0).abs() < 1e-9);
    assert!(thesis.linear_growth_rate_1_s > 0.0);
    assert!(thesis.metrics.growth_rate_1_s > 0.0);
    // Full forces: drag damps both directions.
    let c = full.aero_damping_thesis_axes;
    assert!((c[1][1] - 0.5 * 1.25 * 0.03556 * 5.0).abs() < 1e-7);
    assert!(full.linear_growth_rate_1_s < 0.0);
    assert!(full.metrics.growth_rate_1_s < 0.0);
    // Eq. 5.2 flips the vertical row of eq. 2.70; the flipped row is exactly
    // the first-order expansion of the full forces (the horizontal rows agree).
    let (a, b) = (
        thesis.aero_damping_thesis_axes,
        full.aero_damping_thesis_axes,
    );
    for j in 0..2 {
        assert!((b[0][j] - a[0][j]).abs() < 1e-7, "X row, column {j}");
        assert!((b[1][j] + a[1][j]).abs() < 1e-7, "Y row, column {j}");
    }
    // Both push the conductor downwind; the thesis's lift points down (+Y),
    // the full model's up.
    assert!(thesis.metrics.mean_x_m > 0.0 && full.metrics.mean_x_m > 0.0);
    assert!(thesis.metrics.mean_y_m > 0.0 && full.metrics.mean_y_m < 0.0);
}

#[test]
fn den_hartog_eq_2_4_growth_changes_sign_at_cd_plus_dcl_dalpha_zero() {
    let (u, m, c_d) = (10.0, 2.375, 1.0);
    let k = 0.5 * 1.25 * 0.03556;
    // Start X at the mean drag deflection so that only Y moves.
    let x0 = k * u * u * c_d / (m * 39.35f64.powi(2));
    let p = SegmentParams {
        wind_speed_m_s: u,
        duration_s: 30.0,
        initial_thesis_axes: [x0, 1e-3, 0.0, 0.0],
        ..SegmentParams::default()
    };
    for dcl in [-1.1, -0.9] {
        let aero = QuasiSteadyCoefficients::new(1.25, 0.03556, c_d, 0.0, 0.0, dcl, 0.0).unwrap();
        let run = simulate_segment_with(&p, &aero).unwrap();
        let expected = -k * u * (c_d + dcl) / (2.0 * m);
        let g = run.metrics.growth_rate_1_s;
        println!("dC_L/dalpha = {dcl}: growth {g:e} 1/s, linear theory {expected:e}");
        assert_eq!(g > 0.0, c_d + dcl < 0.0);
        assert!((g / expected - 1.0).abs() < 0.05, "{g} vs {expected}");
    }
}

#[test]
fn guide_item_4_a_142_m_span_with_sag_l_over_8_is_far_below_39_rad_s() {
    let (m, g, l) = (2.375, 9.80665, 142.0);
    let h = tension_for_sag_ratio(m, g, l, 1.0 / 8.0);
    let w1 = string_omega_rad_s(1, l, h, m);
    assert!(w1 < 1.0, "{w1}");
    assert!((h - m * g * l * l / (8.0 * l / 8.0)).abs() < 1e-9 * h);
}

#[test]
fn guide_item_1_irvine_lambda_sq_is_dimensionless_unlike_eq_2_48() {
    let (m, g, l, h, ea) = (2.375, 9.80665, 142.0, 20e3, 50e6);
    let lam = irvine_lambda_sq(m, g, l, h, ea);
    let le = l * (1.0 + 8.0 * (m * g * l / (8.0 * h)).powi(2));
    assert!((lam - (m * g * l / h).powi(2) * l * ea / (h * le)).abs() < 1e-12 * lam);
    // Scaling every force (m g, H, EA) by s leaves lambda^2 unchanged ...
    let s = 3.0;
    let scaled = irvine_lambda_sq(s * m, g, l, s * h, s * ea);
    assert!((scaled / lam - 1.0).abs() < 1e-12);
    // ... whereas eq. 2.48, (m g l / T)^2 EA l / L_e, scales with s.
    let eq_2_48 = |m: f64, h: f64, ea: f64| (m * g * l / h).powi(2) * ea * l / le;
    assert!((eq_2_48(s * m, s * h, s * ea) / eq_2_48(m, h, ea) - s).abs() < 1e-12);
}

/// A state that overflows stops the run with the core's divergence error
/// (the time of the step that overflowed), which the command line reports
/// as a failed run (exit 1), not as bad input. The thesis's ẊẎ force term
/// (eq. 2.62–2.63) at Ẋ = Ẏ = 1e150 m/s gives forces near 1e298 N/m, so
/// the first step's stages overflow.
#[test]
fn an_overflowing_state_is_the_core_divergence_error() {
    let p = SegmentParams {
        initial_thesis_axes: [0.0, 0.0, 1e150, 1e150],
        duration_s: 0.01,
        ..SegmentParams::default()
    };
    let err = simulate_segment(&p).unwrap_err();
    let ThesisError::Integrate(IntegrateError::Diverged { t, .. }) = &err else {
        panic!("{err}");
    };
    assert!(*t > 0.0 && *t <= p.duration_s, "t = {t}");
    assert!(matches!(err.into_error(), Error::Integrate(_)));
    let invalid = simulate_segment(&SegmentParams {
        dt_s: -1.0,
        ..SegmentParams::default()
    })
    .unwrap_err();
    assert!(matches!(invalid.into_error(), Error::Thesis(_)));
}
