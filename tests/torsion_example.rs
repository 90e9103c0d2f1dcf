//! The worked example of issue 21 (docs/torsion.md, "Worked example"): the
//! LGJ-400/50 span after Duan et al. (2026), as the YQY_BB repository
//! transcribes it, on its measured 10 m/s, 12 mm table read linearly.
//! `meshes/lgj400-duan-200m.toml` (2-DOF) does not gallop;
//! `meshes/lgj400-duan-200m-twist.toml` (the same span with GJ = 101 N·m²
//! and I = 2.68e-4 kg·m²/m) gallops in its first torsional mode.
//!
//! The references, written here from the equations and sharing no code
//! with the finite-element model:
//! - the static twist: GJ ϑ″ = ½ρU²D² C_M(α₀ − ϑ), ϑ(0) = ϑ(L) = 0
//!   (docs/torsion.md § Statics, e = 0), by central differences on 400
//!   intervals, Newton, and continuation in the wind from still air;
//! - the twist-only section model of the first half-wave: per unit length
//!   I ϑ̈ + c ϑ̇ + k ϑ = 0 projected on sin(πx/L) at that static twist, with
//!   c = 2ζ I ω + ½ρU D² R C_M′(α(x)) (the R·ϑ̇ term of the relative wind)
//!   and k = GJ (π/L)² − ½ρU²D² C_M′(α(x)): its onset is where the
//!   projected c vanishes (torsional galloping; C_M′ < 0 past the C_M peak
//!   at 45°).

use faer::sparse::{SparseColMat, Triplet};
use gallop::mesh::{DofKind, Family};
use gallop::model::Section;
use gallop::stability::{reduced, Reduced, Stability, StabilityOptions};
use gallop::statics;
use std::f64::consts::PI;
use std::path::Path;

const TWO_DOF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/meshes/lgj400-duan-200m.toml");
const THREE_DOF: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/meshes/lgj400-duan-200m-twist.toml"
);
const TABLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/meshes/aero/yqy-single-10ms-12mm.toml"
);

/// Duan et al. Table 7 via the transcription (the case files' headers).
const GJ: f64 = 101.0;
const POLAR_INERTIA: f64 = 2.68e-4;
const DIAMETER: f64 = 0.0276;
const RHO: f64 = 1.225;
const ALPHA0_DEG: f64 = 40.0;
const ZETA: f64 = 0.0005;
/// Intervals of the reference's difference grid.
const GRID: usize = 400;

/// The table's rows, read linearly with the 0° row closing the period.
struct Table {
    /// rad, ascending, 2π appended.
    angle: Vec<f64>,
    cd: Vec<f64>,
    cl: Vec<f64>,
    cm: Vec<f64>,
}

impl Table {
    fn read() -> Self {
        let text = std::fs::read_to_string(TABLE).expect("table");
        let doc: toml::Table = text.parse().expect("toml");
        let column = |key: &str| -> Vec<f64> {
            let mut v: Vec<f64> = doc[key]
                .as_array()
                .expect(key)
                .iter()
                .map(|x| x.as_float().expect("number"))
                .collect();
            v.push(if key == "angle_deg" { 360.0 } else { v[0] });
            v
        };
        Self {
            angle: column("angle_deg").iter().map(|a| a.to_radians()).collect(),
            cd: column("cd"),
            cl: column("cl"),
            cm: column("cm"),
        }
    }

    /// The interval holding `alpha` (rad; right-continuous at rows) and the
    /// position in it.
    fn locate(&self, alpha: f64) -> (usize, f64) {
        let a = alpha.rem_euclid(2.0 * PI);
        let i = self.angle.partition_point(|&x| x <= a) - 1;
        let i = i.min(self.angle.len() - 2);
        (i, a - self.angle[i])
    }

    /// (value, slope per rad) of `curve` at `alpha`, linear in each interval.
    fn eval(&self, curve: &[f64], alpha: f64) -> (f64, f64) {
        let (i, d) = self.locate(alpha);
        let slope = (curve[i + 1] - curve[i]) / (self.angle[i + 1] - self.angle[i]);
        (curve[i] + slope * d, slope)
    }
}

/// rad, the reference static twist at GRID + 1 equally spaced points of a
/// span of length `length` (m) at wind `wind` (m/s), by continuation from
/// still air in steps of 0.25 m/s.
fn reference_twist(table: &Table, length: f64, wind: f64) -> Vec<f64> {
    let h = length / GRID as f64;
    let alpha0 = ALPHA0_DEG.to_radians();
    let mut twist = vec![0.0; GRID + 1];
    let steps = (wind / 0.25).ceil() as usize;
    for s in 1..=steps {
        let u = wind * s as f64 / steps as f64;
        let q = 0.5 * RHO * u * u * DIAMETER * DIAMETER;
        for _ in 0..100 {
            // Residual r_i = GJ (ϑ_(i+1) − 2ϑ_i + ϑ_(i−1))/h² − q C_M(α₀ − ϑ_i)
            // on the interior points; its Jacobian is tridiagonal.
            let m = GRID - 1;
            let (mut diag, mut rhs) = (vec![0.0; m], vec![0.0; m]);
            let off = GJ / (h * h);
            for i in 0..m {
                let t = &twist[i..i + 3];
                let (cm, slope) = table.eval(&table.cm, alpha0 - t[1]);
                rhs[i] = -(GJ * (t[2] - 2.0 * t[1] + t[0]) / (h * h) - q * cm);
                diag[i] = -2.0 * off + q * slope;
            }
            for i in 1..m {
                let f = off / diag[i - 1];
                diag[i] -= f * off;
                rhs[i] -= f * rhs[i - 1];
            }
            rhs[m - 1] /= diag[m - 1];
            for i in (0..m - 1).rev() {
                rhs[i] = (rhs[i] - off * rhs[i + 1]) / diag[i];
            }
            // The equilibrium is stable: −Jacobian positive definite.
            assert!(diag.iter().all(|&d| d < 0.0), "reference branch unstable");
            let largest = rhs.iter().fold(0.0f64, |a, d| a.max(d.abs()));
            for (x, d) in twist[1..GRID].iter_mut().zip(&rhs) {
                *x += d;
            }
            if largest < 1e-13 {
                break;
            }
        }
    }
    twist
}

/// 1/s, the growth rate −c/(2I) of the twist-only section model at wind
/// `wind` (m/s), and the projected C_M′ (per rad).
fn section_growth(table: &Table, length: f64, wind: f64) -> (f64, f64) {
    let twist = reference_twist(table, length, wind);
    let h = length / GRID as f64;
    let alpha0 = ALPHA0_DEG.to_radians();
    // ∫ C_M′ sin² / ∫ sin², trapezoid rule.
    let (mut num, mut den) = (0.0, 0.0);
    for (i, t) in twist.iter().enumerate() {
        let w = if i == 0 || i == GRID { 0.5 } else { 1.0 };
        let s2 = (PI * i as f64 * h / length).sin().powi(2);
        num += w * s2 * table.eval(&table.cm, alpha0 - t).1;
        den += w * s2;
    }
    let slope = num / den;
    let omega = PI / length * (GJ / POLAR_INERTIA).sqrt();
    let radius = 0.5 * DIAMETER;
    let c = 2.0 * ZETA * POLAR_INERTIA * omega
        + 0.5 * RHO * wind * DIAMETER * DIAMETER * radius * slope;
    (-c / (2.0 * POLAR_INERTIA), slope)
}

/// The root in [lo, hi] of an increasing `f`, to 1e-6.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    assert!(f(lo) < 0.0 && f(hi) > 0.0, "not bracketed: {lo} {hi}");
    while hi - lo > 1e-6 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn section(path: &str) -> Section {
    Section::from_file(Path::new(path)).expect("shipped case")
}

fn with_wind(mut s: Section, wind: f64) -> Section {
    s.wind.as_mut().expect("wind").speed = wind;
    s
}

/// The span's unstretched length (m), the length the twist's equation
/// lives on (docs/torsion.md § Statics).
fn unstretched(s: &Section) -> f64 {
    statics::reference_lengths(s).expect("lengths")[0]
}

/// At 18 m/s Newton from the untwisted state lands on an unstable
/// equilibrium (ϑ_mid = +1.61 rad, α_mid = −52°, against the mean moment
/// C_M > 0 that pushes the twist negative); the static twist must be the
/// stable one the wind reaches from still air: against the reference at
/// every grid point shared with the mesh, to 1e-3 rad (the two
/// discretisations' O(h²) differ by ~1e-4).
#[test]
fn the_static_twist_is_the_stable_branch_reached_from_still_air() {
    let table = Table::read();
    for wind in [10.0, 18.0] {
        let s = with_wind(section(THREE_DOF), wind);
        let state = statics::solve(&s).expect("statics");
        let reference = reference_twist(&table, unstretched(&s), wind);
        let ne = s.elements_per_span;
        let mut worst: f64 = 0.0;
        for (k, t) in state.twist.iter().enumerate() {
            let i = k * GRID / ne;
            assert_eq!(i * ne, k * GRID);
            worst = worst.max((t - reference[i]).abs());
        }
        let mid = state.twist[ne / 2];
        println!(
            "U = {wind} m/s: twist mid {mid:.6} rad (reference {:.6}), largest difference {worst:.2e} rad",
            reference[GRID / 2]
        );
        assert!(mid < -1.0, "{mid}");
        assert!(worst < 1e-3, "{worst}");
    }
}

/// The 2-DOF case: Den Hartog-stable at 40° on both sides of the row
/// (C_D + C_L′ > 0 on each one-sided slope of the linear table), and the
/// FE scan finds no onset on any of its 20 lowest modes from 2 to 20 m/s.
#[test]
fn the_two_dof_case_does_not_gallop() {
    let table = Table::read();
    let a = ALPHA0_DEG.to_radians();
    let h = 1e-9;
    for alpha in [a - h, a] {
        let (cd, _) = table.eval(&table.cd, alpha);
        let (_, cl_slope) = table.eval(&table.cl, alpha);
        assert!(cd + cl_slope > 1.0, "{cd} {cl_slope}");
    }
    let speeds: Vec<f64> = (2..=20).map(f64::from).collect();
    let scan = Stability::prepare(section(TWO_DOF), 2.0, StabilityOptions::default())
        .expect("prepare")
        .scan(&speeds)
        .expect("scan");
    for b in &scan.branches {
        assert_eq!(b.onset_speed, None, "mode {}", b.mode.index);
        assert!(b.min_damping_ratio > 0.0);
    }
}

/// `a` with only its twist–twist entries (`twist[i]`: DOF i is a twist).
fn twist_block(a: &SparseColMat<usize, f64>, twist: &[bool]) -> SparseColMat<usize, f64> {
    let d = a.to_dense();
    let triplets: Vec<_> = (0..d.ncols())
        .flat_map(|j| (0..d.nrows()).map(move |i| (i, j)))
        .filter(|&(i, j)| twist[i] && twist[j] && d[(i, j)] != 0.0)
        .map(|(i, j)| Triplet::new(i, j, d[(i, j)]))
        .collect();
    SparseColMat::try_new_from_triplets(d.nrows(), d.ncols(), &triplets).expect("triplets")
}

/// The 3-DOF case gallops in its first torsional mode. With the
/// aerodynamic damping and stiffness cut to their twist–twist blocks the
/// FE scan's growth rate is the section model's: its onset within 0.2 % of
/// the section model's. The whole coupled model goes unstable earlier (the
/// twist's moment from the translations' velocities and the force from the
/// twist couple the first torsional mode, 9.65 rad/s, with the in- and
/// out-of-plane fifth modes at 10.19 rad/s): that onset is the FE model's
/// own figure, pinned here between the speed at which the static angle of
/// attack at mid-span passes the C_M peak (45°; below it C_M′ > 0 along
/// the whole span damps the twist) and the twist-only onset, and checked
/// to be a complex root (galloping, not divergence).
#[test]
fn the_three_dof_case_gallops_in_torsion() {
    let table = Table::read();
    let s = section(THREE_DOF);
    let length = unstretched(&s);
    let section_onset = bisect(2.0, 3.0, |u| section_growth(&table, length, u).0);
    let stability = Stability::prepare(s, 2.0, StabilityOptions::default()).expect("prepare");
    let twist_only_growth = |u: f64| {
        let lin = stability.linearised_at(u).expect("linearised");
        let n = lin.model.dof_count();
        let mut twist = vec![false; n];
        for (_, d) in lin.model.mesh.dofs.of_kind(DofKind::Twist) {
            twist[d] = true;
        }
        let basis = stability.basis_at(&lin.model).expect("basis");
        let c = twist_block(&lin.damping, &twist);
        let k = twist_block(lin.stiffness.as_ref().expect("K_a"), &twist);
        let r = Reduced::new(&lin.model, c.as_ref(), basis.as_ref())
            .with_aero_stiffness(k.as_ref(), basis.as_ref());
        let families = |eta: faer::MatRef<'_, f64>| vec![0; eta.ncols()];
        let spectrum = reduced::solve(&r, stability.structural, &families, u).expect("solve");
        // The first torsional mode's root (9.6–10 rad/s from 2 to 3 m/s).
        spectrum
            .eigenvalues
            .iter()
            .filter(|l| (9.3..10.05).contains(&l.im))
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let fe_twist_only = bisect(2.0, 3.0, twist_only_growth);
    // Where α_mid = α₀ − ϑ_mid reaches 45°.
    let peak = bisect(1.0, 3.5, |u| {
        let t = reference_twist(&table, length, u);
        ALPHA0_DEG - t[GRID / 2].to_degrees() - 45.0
    });
    let speeds: Vec<f64> = (0..=8).map(|i| 2.0 + 0.25 * f64::from(i)).collect();
    let scan = stability.scan(&speeds).expect("scan");
    let torsional = scan
        .branches
        .iter()
        .find(|b| b.mode.family == Family::Torsional)
        .expect("a torsional mode");
    let onset = torsional.onset_speed.expect("the torsional mode gallops");
    let above = stability.spectrum(onset + 0.05).expect("spectrum");
    let root = above
        .eigenvalues
        .iter()
        .copied()
        .filter(|l| l.re > 0.0)
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .expect("a growing root");
    println!(
        "section model {section_onset:.4} m/s, FE twist-only {fe_twist_only:.4} m/s, \
         alpha_mid = 45 deg at {peak:.4} m/s, FE onset {onset:.4} m/s (mode {}, {:.4} rad/s), \
         root at {:.2} m/s: {:.3e} + {:.4}i",
        torsional.mode.index,
        torsional.mode.omega,
        onset + 0.05,
        root.re,
        root.im
    );
    assert!((fe_twist_only / section_onset - 1.0).abs() < 2e-3);
    assert!(peak < onset && onset < fe_twist_only, "{peak} {onset}");
    assert!(root.im > 9.0, "{root:?}");
    for b in scan
        .branches
        .iter()
        .filter(|b| b.mode.family != Family::Torsional)
    {
        assert_eq!(b.onset_speed, None, "mode {}", b.mode.index);
    }
}
