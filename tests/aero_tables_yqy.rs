//! The YQY_BB coefficient tables of `meshes/aero/yqy-*.toml` and
//! `[aero] interpolation`.
//!
//! Reference: the source's own Den Hartog screening of the same tables,
//! printed in github.com/jiwangxia/YQY_BB, `docs/04_气动与舞动/气动模型与理论对照.md`
//! (commit 765f65eb0e73cd34655f805af1246a7de7189255; "YQY.exe
//! --verify-galloping-stability": 10 m/s 12 mm, "alpha_start=165 alpha_end=180
//! min_H=-1.26473" and "alpha_start=185 alpha_end=195 min_H=-1.26473"; 10 m/s
//! 18 mm, "35°～40°, 110°～127.293°, 150°～155°, 180°～185°, 205°～210°,
//! 232.707°～250°, 320°～325°"), and `docs/04_气动与舞动/气动数据与稳定性判据.md`
//! section 4 there: H = C_D + dC_L/dα per 5° segment, C_D linear in the
//! segment, zeros by linear interpolation. That is gallop's `interpolation =
//! "linear"`.
//!
//! Angles: gallop's angle of attack α is the source's, same origin and sense
//! (docs/torsion.md, "Coefficient tables from YQY_BB"), so a source angle a°
//! is gallop's α = a°. `unstable_ranges` starts its ranges in [−180°, 180°);
//! they are wrapped into the source's [0°, 360°) below, nothing else.

use gallop::aero::{
    den_hartog_coefficient, unstable_ranges, AeroTable, Coefficients, Curve, Interpolation,
};
use gallop::error::CaseError;
use gallop::model::Section;
use std::path::{Path, PathBuf};

fn meshes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes")
}

/// The shipped `meshes/lgj400-duan-200m.toml` with its `[aero]` block
/// replaced: `file` of `meshes/aero/`, read as `interpolation` says.
fn case_text(file: &str, interpolation: Option<&str>) -> String {
    let duan = std::fs::read_to_string(meshes().join("lgj400-duan-200m.toml")).unwrap();
    let (aero, wind) = (duan.find("[aero]").unwrap(), duan.find("[wind]").unwrap());
    let line = interpolation.map_or(String::new(), |i| format!("interpolation = \"{i}\"\n"));
    format!(
        "{}[aero]\ntable = \"aero/{file}\"\n{line}\n{}",
        &duan[..aero],
        &duan[wind..]
    )
}

/// The coefficients of a shipped table as a case loads them: gallop's own
/// path (case file → `[aero] table` → `Coefficients`).
fn load(file: &str, interpolation: Option<&str>) -> Result<Coefficients, CaseError> {
    let label = meshes().join("yqy-case.toml");
    let section = Section::from_toml(&case_text(file, interpolation), &label.to_string_lossy())?;
    Ok(section.aero.expect("the case has [aero]"))
}

/// Unstable ranges (H < 0) in the source's degrees, sorted.
fn ranges_deg(c: &Coefficients) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = unstable_ranges(c, 3600)
        .iter()
        .map(|r| {
            let start = r.start.to_degrees().rem_euclid(360.0);
            (start, start + (r.end - r.start).to_degrees())
        })
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

fn assert_ranges(got: &[(f64, f64)], want: &[(f64, f64)], tolerance_deg: f64) {
    assert_eq!(got.len(), want.len(), "ranges {got:?}, want {want:?}");
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g.0 - w.0).abs() < tolerance_deg && (g.1 - w.1).abs() < tolerance_deg,
            "range {g:?}, want {w:?} (all: {got:?})"
        );
    }
}

/// The least H over [start, end] (degrees): H is linear between knots, so
/// its infimum is a one-sided limit at a knot or a range end.
fn least_h(c: &Coefficients, knots: &[f64], (start, end): (f64, f64)) -> f64 {
    let eps = 1e-9; // rad, inside the range on each side of a knot
    let mut points = vec![start.to_radians() + eps, end.to_radians() - eps];
    for k in knots.iter().map(|k| k.to_degrees()) {
        for shift in [0.0, 360.0] {
            let a = k + shift;
            if a > start && a < end {
                points.extend([a.to_radians() - eps, a.to_radians() + eps]);
            }
        }
    }
    points
        .into_iter()
        .map(|a| den_hartog_coefficient(c, a))
        .fold(f64::INFINITY, f64::min)
}

fn knots(c: &Coefficients) -> Vec<f64> {
    c.lift().table().expect("a tabulated lift").0.to_vec()
}

#[test]
fn single_10ms_12mm_linear_matches_the_source_screening() {
    let c = load("yqy-single-10ms-12mm.toml", Some("linear")).unwrap();
    let got = ranges_deg(&c);
    // The source prints whole degrees here: its ends are knots.
    assert_ranges(&got, &[(165.0, 180.0), (185.0, 195.0)], 1e-6);
    // The source prints min_H = -1.26473 on both lines: the least H of the
    // profile, reached at 165°+ (the segment 165°–170°). The mirrored
    // 190°–195° segment reaches -1.26461, not -1.26473, because the file's
    // 180°–360° rows are rounded to 4 decimals at this commit.
    let k = knots(&c);
    let first = least_h(&c, &k, got[0]);
    let second = least_h(&c, &k, got[1]);
    assert!(
        (first - -1.26473).abs() < 5e-6,
        "least H in 165–180: {first}"
    );
    assert!(
        (second - -1.26461).abs() < 5e-6,
        "least H in 185–195: {second}"
    );
}

#[test]
fn single_10ms_18mm_linear_matches_the_source_screening() {
    let c = load("yqy-single-10ms-18mm.toml", Some("linear")).unwrap();
    // The source prints 3 decimals where an end falls inside a segment.
    assert_ranges(
        &ranges_deg(&c),
        &[
            (35.0, 40.0),
            (110.0, 127.293),
            (150.0, 155.0),
            (180.0, 185.0),
            (205.0, 210.0),
            (232.707, 250.0),
            (320.0, 325.0),
        ],
        5e-4,
    );
}

#[test]
fn the_spline_reads_the_same_table_differently() {
    // The default stays the periodic spline, and on these 5° tables it
    // does not reproduce the source's screening: the choice matters.
    let spline = load("yqy-single-10ms-12mm.toml", None).unwrap();
    assert_eq!(spline.interpolation(), Interpolation::Spline);
    assert!(matches!(spline.lift(), Curve::Spline(_)));
    let explicit = load("yqy-single-10ms-12mm.toml", Some("spline")).unwrap();
    assert_eq!(spline, explicit);
    assert_ne!(
        ranges_deg(&spline).len(),
        0,
        "the spline finds unstable angles too"
    );
    let linear = load("yqy-single-10ms-12mm.toml", Some("linear")).unwrap();
    assert_ne!(ranges_deg(&spline), ranges_deg(&linear));
}

#[test]
fn linear_interpolation_is_the_secant_with_the_right_hand_slope_on_a_knot() {
    let c = load("yqy-single-10ms-12mm.toml", Some("linear")).unwrap();
    let (x, cl) = c.lift().table().unwrap();
    let (_, cd) = c.drag().table().unwrap();
    let h = 5f64.to_radians();
    for i in [0, 9, 33, 71] {
        let j = (i + 1) % x.len();
        let slope = (cl[j] - cl[i]) / h;
        // On the knot: its value and the slope of the interval it starts.
        let (v, s) = c.lift().eval(x[i]);
        assert!(
            (v - cl[i]).abs() < 1e-12 && (s - slope).abs() < 1e-9,
            "knot {i}"
        );
        // Mid-interval: the mean of the ends.
        let (v, _) = c.drag().eval(x[i] + 0.5 * h);
        assert!((v - 0.5 * (cd[i] + cd[j])).abs() < 1e-12, "interval {i}");
    }
    // 355°–360° closes onto the 0° row (the source's 360° row is dropped).
    let (v, _) = c.lift().eval(357.5f64.to_radians());
    assert!((v - 0.5 * (cl[71] + cl[0])).abs() < 1e-12);
}

#[test]
fn shipped_yqy_files_load_and_name_their_source() {
    let files = [
        (
            "yqy-single-10ms-12mm.toml",
            "261d695cd4f4b373e813496db2584d0b51d2d3f9",
        ),
        (
            "yqy-single-10ms-18mm.toml",
            "8003732c3934b59970313c2f5f1db2131c50586b",
        ),
        (
            "yqy-quad-10ms-12mm-p1.toml",
            "261d695cd4f4b373e813496db2584d0b51d2d3f9",
        ),
        (
            "yqy-quad-10ms-12mm-p2.toml",
            "261d695cd4f4b373e813496db2584d0b51d2d3f9",
        ),
        (
            "yqy-quad-10ms-12mm-p3.toml",
            "261d695cd4f4b373e813496db2584d0b51d2d3f9",
        ),
        (
            "yqy-quad-10ms-12mm-p4.toml",
            "261d695cd4f4b373e813496db2584d0b51d2d3f9",
        ),
    ];
    for (file, commit) in files {
        let path = meshes().join("aero").join(file);
        let text = std::fs::read_to_string(&path).unwrap();
        for needle in [
            "github.com/jiwangxia/YQY_BB",
            commit,
            "without a citation",
            "Seam",
            "yqy_convert.py",
        ] {
            assert!(text.contains(needle), "{file} header lacks {needle:?}");
        }
        let c = AeroTable::from_file_with(&path, Interpolation::Linear).unwrap();
        assert_eq!(knots(&c).len(), 72, "{file}: 0..355 deg in 5 deg steps");
    }
}

#[test]
fn bad_interpolation_names_the_key() {
    let err = load("yqy-single-10ms-12mm.toml", Some("cubic")).unwrap_err();
    let text = err.to_string();
    assert!(text.contains("aero.interpolation"), "{text}");
    assert!(text.contains("spline") && text.contains("linear"), "{text}");
    // A table file does not choose its interpolation; the case does.
    let dir = std::env::temp_dir().join(format!("gallop-yqy-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("t.toml");
    std::fs::write(
        &file,
        "angle_deg = [0.0, 90.0, 180.0]\ncd = 1.0\ncl = [0.0, 1.0, 0.0]\ninterpolation = \"linear\"\n",
    )
    .unwrap();
    match AeroTable::from_file(&file) {
        Err(CaseError::Invalid { key, .. }) => assert_eq!(key, "interpolation"),
        other => panic!("expected an Invalid error, got {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_interpolation_exits_2_from_the_cli() {
    let dir = std::env::temp_dir().join(format!("gallop-yqy-cli-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("aero")).unwrap();
    std::fs::copy(
        meshes().join("aero/yqy-single-10ms-12mm.toml"),
        dir.join("aero/yqy-single-10ms-12mm.toml"),
    )
    .unwrap();
    let case = dir.join("case.toml");
    std::fs::write(&case, case_text("yqy-single-10ms-12mm.toml", Some("cubic"))).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gallop"))
        .arg("static")
        .arg(&case)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("aero.interpolation"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Largest |table − exact| of C_D and C_L over 200,000 wind directions, and
/// the same away from the knots (more than one table cell, 0.25°, off).
fn resampling_errors(c: &Coefficients, ice_angle: f64) -> (f64, f64) {
    use gallop::aero::direction::DirectionTable;
    use std::f64::consts::{PI, TAU};
    let table = DirectionTable::new(c, ice_angle);
    let knots = knots(c);
    let (mut worst, mut off_knots): (f64, f64) = (0.0, 0.0);
    for k in 0..200_000 {
        let phi = -PI + TAU * k as f64 / 200_000.0 + 1e-7;
        let (ry, rz) = (7.0 * phi.cos(), 7.0 * phi.sin());
        let (cd, cl) = table.drag_lift(ry, rz);
        let alpha = ice_angle + rz.atan2(ry);
        let e = c.exact(alpha);
        let error = (cd - e.cd).abs().max((cl - e.cl).abs());
        worst = worst.max(error);
        let near = knots.iter().any(|&x| {
            let d = (alpha - x).rem_euclid(TAU);
            d.min(TAU - d) < 0.25f64.to_radians()
        });
        if !near {
            off_knots = off_knots.max(error);
        }
    }
    (worst, off_knots)
}

#[test]
fn the_force_kernels_resampling_of_a_linear_table_is_measured() {
    // The force kernel reads C_D, C_L from cubic cells 0.11°–0.22° wide
    // (src/aero/direction.rs). A kink of the linear table inside a cell is
    // rounded off over that cell: the error is about the slope jump times
    // an eighth of the cell, 8 per rad × 3.8e-3 rad / 8 ≈ 3.8e-3 at the 18 mm
    // table's sharpest kink (40°). Measured: 3.81e-3 worst, 2.3e-11 more
    // than 0.25° from every knot (the curvature of the direction map only).
    let c = load("yqy-single-10ms-18mm.toml", Some("linear")).unwrap();
    let (worst, off_knots) = resampling_errors(&c, 0.3);
    assert!(worst < 4e-3, "resampling error at the kinks {worst:e}");
    assert!(
        off_knots < 1e-10,
        "resampling error off the kinks {off_knots:e}"
    );
}

#[test]
fn the_duan_case_reads_the_12mm_table_linearly_at_40_degrees() {
    // meshes/lgj400-duan-200m.toml: alpha0 = 40° (Duan et al. 2026, Table 7,
    // via YQY_BB's source_audit.json). That file's
    // "small_velocity_vertical_damping_check" of the same table at 40°:
    // CD_plus_slope_left = 2.38544902066318, CD_plus_slope_right =
    // 1.2728795740781487 (one-sided, per rad). On the knot gallop takes the
    // right-hand slope.
    let path = meshes().join("lgj400-duan-200m.toml");
    let section = Section::from_file(&path).unwrap();
    let c = section.aero.as_ref().unwrap();
    assert_eq!(c.interpolation(), Interpolation::Linear);
    let ice = section.ice.as_ref().unwrap();
    assert!((ice.angle.to_degrees() - 40.0).abs() < 1e-12);
    // The table's reference length is the bare diameter (no [ice] diameter).
    assert_eq!(ice.diameter, section.conductor.diameter);
    let alpha = 40f64.to_radians();
    let right = den_hartog_coefficient(c, alpha);
    let left = den_hartog_coefficient(c, alpha - 1e-9);
    assert!((right - 1.2728795740781487).abs() < 1e-8, "{right}");
    assert!((left - 2.38544902066318).abs() < 1e-7, "{left}");
}

#[test]
fn a_reduced_segment_case_keeps_the_linear_interpolation() {
    use gallop::thesis::reduce::{reduce_span, SegmentCase};
    let section = Section::from_file(&meshes().join("lgj400-duan-200m.toml")).unwrap();
    let case = reduce_span(&section, 0)
        .unwrap()
        .segment_case(2.0, 0.01, [0.0, 0.01]);
    let text = case.to_toml();
    assert!(text.contains("interpolation = \"linear\""), "{text}");
    let dir = std::env::temp_dir().join(format!("gallop-yqy-reduce-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("segment.toml");
    std::fs::write(&path, text).unwrap();
    let back = SegmentCase::from_file(&path, 2.0, 0.01).unwrap();
    let (old, new) = (&case.aero.coefficients, &back.aero.coefficients);
    assert_eq!(new.interpolation(), Interpolation::Linear);
    for (a, b) in [
        (old.drag(), new.drag()),
        (old.lift(), new.lift()),
        (old.moment(), new.moment()),
    ] {
        let ((xa, ya), (xb, yb)) = (a.table().unwrap(), b.table().unwrap());
        assert_eq!(ya, yb);
        // The writer lists the angles in degrees: back to radians within
        // round-off, not to the bit.
        assert!(xa.iter().zip(xb).all(|(p, q)| (p - q).abs() < 1e-14));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn quad_subconductors_p1_and_p4_match_the_source_screening() {
    // The source's table for 10 m/s, 12 mm (气动数据与稳定性判据.md, section 6,
    // 2 decimals): P1 160–175, 185–200; P4 39.51–45, 50–58.85, 75–85,
    // 170–175, 180–190. Its P2 and P3 ends 301.15 and 316.55 are not
    // reproduced (301.138 and 316.526 here, from the same rows at this
    // commit): that table comes from an earlier data version, as its text
    // says. See docs/torsion.md.
    let p1 = load("yqy-quad-10ms-12mm-p1.toml", Some("linear")).unwrap();
    assert_ranges(&ranges_deg(&p1), &[(160.0, 175.0), (185.0, 200.0)], 5e-3);
    let p4 = load("yqy-quad-10ms-12mm-p4.toml", Some("linear")).unwrap();
    assert_ranges(
        &ranges_deg(&p4),
        &[
            (39.51, 45.0),
            (50.0, 58.85),
            (75.0, 85.0),
            (170.0, 175.0),
            (180.0, 190.0),
        ],
        5e-3,
    );
}
