//! The twist path's section load (issue 21, § Speed): the kernel reads C_D,
//! C_L and C_M from the direction tables at the relative wind turned by −ϑ
//! with its own vectorised sin/cos, without atan2. Checked here against the
//! quasi-steady load written out independently from its definition
//! (docs/torsion.md, `gallop::aero::forces`): relative wind at the point R
//! upwind, α = θ + atan2(U_rz, U_ry) − ϑ, F = ½ρD|U_r|(C_D U_r + C_L U_r⊥),
//! M_x = −½ρD²|U_r|² C_M(α), with the exact interpolants and the standard
//! library's trigonometry; the difference is the tables' resampling error
//! (measured below 2e-8 for a rough table in `tests/aero_spline.rs`), at any
//! twist, small or not.

use gallop::aero::coefficients::ColumnValues;
use gallop::aero::forces::SectionMotion;
use gallop::aero::{Coefficients, QuasiSteady, Wind};

const RHO: f64 = 1.225;
const DIAMETER: f64 = 0.04;

/// An irregular table (knots unevenly spaced, C_M swinging by 0.3 over
/// 25°): the resampling is at its worst where the spline's third
/// derivative jumps.
fn rough_table() -> Coefficients {
    let deg = [
        -170.0, -120.0, -95.0, -40.0, -10.0, 0.0, 15.0, 35.0, 80.0, 140.0, 175.0,
    ];
    let y = [0.2, -0.4, 0.9, 1.3, 0.1, -0.2, -0.6, 0.3, 0.8, -0.5, 0.05];
    let cd: Vec<f64> = y.iter().map(|v| 1.0 + 0.5 * v).collect();
    let cm: Vec<f64> = y.iter().rev().map(|v| 0.2 * v).collect();
    Coefficients::from_columns(
        Some(&deg),
        ColumnValues::Table(&cd),
        ColumnValues::Table(&y),
        ColumnValues::Table(&cm),
    )
    .unwrap()
}

fn section(incidence_deg: f64, ice_angle: f64) -> QuasiSteady {
    let wind = Wind {
        speed: 12.0,
        incidence: incidence_deg.to_radians(),
        air_density: RHO,
    };
    QuasiSteady::new(rough_table(), &wind, DIAMETER, ice_angle)
}

/// The load from its definition, exact curves, library trigonometry.
fn reference(
    c: &Coefficients,
    (speed, incidence, ice_angle): (f64, f64, f64),
    [vy, vz, twist, rate, radius]: [f64; 5],
) -> [f64; 3] {
    let (wy, wz) = (speed * incidence.cos(), speed * incidence.sin());
    // The point R upwind moves at (ẏ, ż) + R ϑ̇ (sin β, −cos β).
    let ry = wy - (vy + radius * rate * incidence.sin());
    let rz = wz - (vz - radius * rate * incidence.cos());
    let alpha = ice_angle + rz.atan2(ry) - twist;
    let s = c.exact(alpha);
    let (cm, _) = c.moment().eval(alpha);
    let q = 0.5 * RHO * DIAMETER;
    let u = (ry * ry + rz * rz).sqrt();
    [
        q * u * (s.cd * ry - s.cl * rz),
        q * u * (s.cd * rz + s.cl * ry),
        -q * DIAMETER * u * u * cm,
    ]
}

/// Motions over every direction of the relative wind and twists up to
/// ±3.5 rad (two turns of the table's cells).
fn motions() -> Vec<[f64; 5]> {
    (0..4000)
        .map(|k| {
            let x = k as f64;
            [
                9.0 * (0.37 * x).sin(),
                9.0 * (0.23 * x).cos(),
                3.5 * (0.011 * x).sin(),
                4.0 * (0.71 * x).cos(),
                0.03,
            ]
        })
        .collect()
}

#[test]
fn section_load_is_the_quasi_steady_load_to_the_resampling_error() {
    let (incidence, ice_angle) = (7.0, 0.4);
    let aero = section(incidence, ice_angle);
    let c = rough_table();
    let mut worst = [0.0f64; 3];
    for m in motions() {
        let got = aero.section_load(m[0], m[1], m[2], m[3], m[4]);
        let want = reference(&c, (12.0, incidence.to_radians(), ice_angle), m);
        // Relative to the load scale ½ρD|U_r|² (·D for the moment).
        let ry = 12.0 * incidence.to_radians().cos() - m[0];
        let rz = 12.0 * incidence.to_radians().sin() - m[1];
        let scale = 0.5 * RHO * DIAMETER * (ry * ry + rz * rz).max(1.0);
        for k in 0..3 {
            let unit = if k == 2 { scale * DIAMETER } else { scale };
            worst[k] = worst[k].max((got[k] - want[k]).abs() / unit);
        }
    }
    for (k, w) in worst.into_iter().enumerate() {
        assert!(w < 5e-8, "component {k}: {w:e} of the load scale");
    }
}

#[test]
fn the_block_kernel_is_section_load_node_by_node() {
    let aero = section(-4.0, 1.1);
    let m = motions();
    let column = |k: usize| m.iter().map(|x| x[k]).collect::<Vec<f64>>();
    let (vy, vz, twist, rate) = (column(0), column(1), column(2), column(3));
    let minus: Vec<[f64; 3]> = (0..m.len())
        .map(|i| [0.1 * i as f64, -0.2, 0.003 * i as f64])
        .collect();
    let n = m.len();
    let (mut fy, mut fz, mut mx) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let motion = SectionMotion {
        vel_y: &vy,
        vel_z: &vz,
        twist: &twist,
        twist_rate: &rate,
    };
    aero.section_loads_into(0.03, motion, &minus, [&mut fy, &mut fz, &mut mx]);
    for i in 0..n {
        let one = aero.section_load(vy[i], vz[i], twist[i], rate[i], 0.03);
        let want = [
            one[0] - minus[i][0],
            one[1] - minus[i][1],
            one[2] - minus[i][2],
        ];
        assert_eq!([fy[i], fz[i], mx[i]], want, "node {i}");
    }
}

#[test]
fn an_untwisted_section_gets_the_2dof_force_bit_for_bit() {
    let aero = section(3.0, -0.7);
    for m in motions() {
        let [fy, fz, _] = aero.section_load(m[0], m[1], 0.0, 0.0, 0.03);
        assert_eq!([fy, fz], aero.force(m[0], m[1]));
    }
}
