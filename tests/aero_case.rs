//! The `[aero]` and `[wind]` case tables: parsing, validation messages and
//! the shipped coefficient files of `meshes/aero/`.
//!
//! Goal: every class of bad input is refused with a `CaseError` naming the
//! key (1-based entries), and good input reaches `Section` intact.

use gallop::aero::{AeroTable, Curve};
use gallop::error::CaseError;
use gallop::model::Section;
use std::path::{Path, PathBuf};

const BASE: &str = r#"
title = "aero case"
[conductor]
diameter = 0.03556
mass_per_length = 2.375
ea = 6.0e7
[[support]]
x = 0.0
z = 30.0
kind = "dead-end"
[[support]]
x = 142.0
z = 30.0
kind = "dead-end"
[tension]
horizontal = 20000.0
"#;

fn parse(extra: &str) -> Result<Section, CaseError> {
    Section::from_toml(&format!("{BASE}{extra}"), "case.toml")
}

/// The key named by an `Invalid` error (panics with the error otherwise).
fn invalid_key(extra: &str) -> String {
    match parse(extra) {
        Err(CaseError::Invalid { key, reason, path }) => {
            assert_eq!(path, "case.toml");
            assert!(!reason.is_empty());
            key
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
}

fn meshes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes")
}

#[test]
fn inline_table_and_wind_reach_the_section() {
    let s = parse(
        r#"
[aero]
angle_deg = [0.0, 10.0, 20.0]
cd = [1.0, 1.1, 1.2]
cl = [0.0, -0.3, -0.5]
cm = [0.0, 0.01, 0.02]
[wind]
speed = 8.0
incidence_deg = 30.0
"#,
    )
    .unwrap();
    let aero = s.aero.unwrap();
    let (cl, _) = aero.lift().eval(10f64.to_radians());
    assert!((cl + 0.3).abs() < 1e-14);
    let (cm, _) = aero.moment().eval(20f64.to_radians());
    assert!((cm - 0.02).abs() < 1e-14);
    let wind = s.wind.unwrap();
    assert_eq!(wind.speed, 8.0);
    assert!((wind.incidence - 30f64.to_radians()).abs() < 1e-15);
    assert_eq!(wind.air_density, 1.25); // default: thesis Table 3.1
}

#[test]
fn constants_integers_and_defaults() {
    let s = parse("[aero]\ncd = 1\ncl = 0.65\n[wind]\nspeed = 5\n").unwrap();
    let aero = s.aero.unwrap();
    assert_eq!(aero.drag(), &Curve::Constant(1.0));
    assert_eq!(aero.lift(), &Curve::Constant(0.65));
    assert_eq!(aero.moment(), &Curve::Constant(0.0));
    let wind = s.wind.unwrap();
    assert_eq!((wind.speed, wind.incidence), (5.0, 0.0));
    // Both tables are optional.
    let s = parse("").unwrap();
    assert!(s.aero.is_none() && s.wind.is_none());
}

#[test]
fn each_bad_table_names_its_key() {
    let cases = [
        // unequal lengths
        (
            "[aero]\nangle_deg = [0.0, 10.0, 20.0]\ncd = [1.0, 1.1]\ncl = [0.0, 0.1, 0.2]",
            "aero.cd",
        ),
        (
            "[aero]\nangle_deg = [0.0, 10.0, 20.0]\ncd = 1.0\ncl = [0.0, 0.1, 0.2, 0.3]",
            "aero.cl",
        ),
        // non-finite values
        (
            "[aero]\nangle_deg = [0.0, 10.0, 20.0]\ncd = [1.0, nan, 1.2]\ncl = 0.0",
            "aero.cd[2]",
        ),
        (
            "[aero]\nangle_deg = [0.0, 10.0, 20.0]\ncd = 1.0\ncl = 0.0\ncm = [0.0, 0.0, inf]",
            "aero.cm[3]",
        ),
        (
            "[aero]\nangle_deg = [0.0, inf, 20.0]\ncd = 1.0\ncl = 0.0",
            "aero.angle_deg[2]",
        ),
        ("[aero]\ncd = 1.0\ncl = nan", "aero.cl"),
        // angles not strictly increasing
        (
            "[aero]\nangle_deg = [0.0, 10.0, 10.0]\ncd = 1.0\ncl = [0.0, 0.1, 0.2]",
            "aero.angle_deg[3]",
        ),
        (
            "[aero]\nangle_deg = [0.0, -10.0, 20.0]\ncd = 1.0\ncl = [0.0, 0.1, 0.2]",
            "aero.angle_deg[2]",
        ),
        // spanning a full period
        (
            "[aero]\nangle_deg = [-180.0, 0.0, 180.0]\ncd = 1.0\ncl = [0.0, 0.1, 0.0]",
            "aero.angle_deg",
        ),
        (
            "[aero]\nangle_deg = [0.0, 100.0, 400.0]\ncd = 1.0\ncl = [0.0, 0.1, 0.0]",
            "aero.angle_deg",
        ),
        // too few points for the spline
        (
            "[aero]\nangle_deg = [0.0, 10.0]\ncd = [1.0, 1.1]\ncl = [0.0, 0.1]",
            "aero.angle_deg",
        ),
        // negative drag
        (
            "[aero]\nangle_deg = [0.0, 10.0, 20.0]\ncd = [-0.1, 1.0, 1.0]\ncl = 0.0",
            "aero.cd[1]",
        ),
        ("[aero]\ncd = -1.0\ncl = 0.0", "aero.cd"),
        // a list without angles, a missing coefficient, file and inline at once
        ("[aero]\ncd = [1.0, 1.0, 1.0]\ncl = 0.0", "aero.cd"),
        ("[aero]\ncd = 1.0", "aero.cl"),
        ("[aero]\ncl = 1.0", "aero.cd"),
        (
            "[aero]\ntable = \"aero/thesis-bare.toml\"\ncd = 1.0",
            "aero.table",
        ),
        // wind
        ("[wind]\nspeed = -1.0", "wind.speed"),
        ("[wind]\nspeed = nan", "wind.speed"),
        (
            "[wind]\nspeed = 5.0\nair_density = -1.25",
            "wind.air_density",
        ),
        ("[wind]\nspeed = 5.0\nair_density = 0.0", "wind.air_density"),
        (
            "[wind]\nspeed = 5.0\nincidence_deg = 90.0",
            "wind.incidence_deg",
        ),
        (
            "[wind]\nspeed = 5.0\nincidence_deg = -95.0",
            "wind.incidence_deg",
        ),
    ];
    for (extra, key) in cases {
        assert_eq!(invalid_key(extra), key, "for:\n{extra}");
    }
}

#[test]
fn messages_say_what_is_wrong() {
    let message = parse("[aero]\nangle_deg = [0.0, 10.0, 20.0]\ncd = [1.0, 1.1]\ncl = 0.0")
        .unwrap_err()
        .to_string();
    assert_eq!(
        message,
        "case.toml: key `aero.cd`: has 2 values but angle_deg has 3"
    );
    let message = parse("[aero]\nangle_deg = [-180.0, 0.0, 180.0]\ncd = 1.0\ncl = [0.0, 0.1, 0.0]")
        .unwrap_err()
        .to_string();
    assert!(message.contains("periodic over 360 deg"), "{message}");
}

#[test]
fn unknown_keys_and_wrong_types_are_parse_errors() {
    for (extra, needle) in [
        ("[aero]\ncd = 1.0\ncl = 0.0\nclift = 1.0", "clift"),
        ("[wind]\nspeed = 5.0\nbeta_deg = 3.0", "beta_deg"),
        (
            "[aero]\ncd = \"one\"\ncl = 0.0",
            "a number or a list of numbers",
        ),
        ("[wind]\nincidence_deg = 3.0", "speed"),
    ] {
        match parse(extra) {
            Err(CaseError::Parse { message, .. }) => assert!(message.contains(needle), "{message}"),
            other => panic!("expected a parse error for {extra}, got {other:?}"),
        }
    }
}

#[test]
fn table_files_resolve_beside_the_case_file() {
    let label = meshes().join("some-case.toml");
    let text = format!("{BASE}[aero]\ntable = \"aero/thesis-bare.toml\"\n");
    let s = Section::from_toml(&text, &label.display().to_string()).unwrap();
    let aero = s.aero.unwrap();
    assert_eq!(aero.drag(), &Curve::Constant(1.0));
    assert_eq!(aero.lift(), &Curve::Constant(0.65));
    // A missing file is an error of the case's `aero.table` naming the
    // resolved path.
    let text = format!("{BASE}[aero]\ntable = \"aero/no-such-table.toml\"\n");
    match Section::from_toml(&text, &label.display().to_string()) {
        Err(CaseError::Invalid { path, key, reason }) => {
            assert!(path.ends_with("meshes/some-case.toml"), "{path}");
            assert_eq!(key, "aero.table");
            assert!(
                reason.contains("meshes/aero/no-such-table.toml"),
                "{reason}"
            )
        }
        other => panic!("expected an invalid aero.table, got {other:?}"),
    }
}

#[test]
fn table_files_are_validated_under_their_own_name() {
    let dir = std::env::temp_dir().join(format!("gallop-aero-case-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.toml");
    std::fs::write(
        &bad,
        "angle_deg = [0.0, 10.0, 20.0]\ncd = [1.0, -1.0, 1.0]\ncl = 0.0\n",
    )
    .unwrap();
    match AeroTable::from_file(&bad) {
        Err(CaseError::Invalid { path, key, .. }) => {
            assert_eq!(key, "cd[2]");
            assert!(path.ends_with("bad.toml"));
        }
        other => panic!("expected an Invalid error, got {other:?}"),
    }
    let nested = dir.join("nested.toml");
    std::fs::write(&nested, "table = \"bad.toml\"\n").unwrap();
    match AeroTable::from_file(&nested) {
        Err(CaseError::Invalid { key, .. }) => assert_eq!(key, "table"),
        other => panic!("expected an Invalid error, got {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn shipped_tables_hold_the_published_values() {
    // Seed thesis, section 2.5 (bare) and section 4.5.2 (iced, θ = 90°).
    for (file, cd, cl) in [
        ("thesis-bare.toml", 1.0, 0.65),
        ("thesis-iced-90.toml", 1.95, 0.45),
    ] {
        let c = AeroTable::from_file(&meshes().join("aero").join(file)).unwrap();
        assert_eq!(c.drag(), &Curve::Constant(cd), "{file}");
        assert_eq!(c.lift(), &Curve::Constant(cl), "{file}");
        assert_eq!(c.moment(), &Curve::Constant(0.0), "{file}");
    }
}

#[test]
fn inline_columns_take_the_interpolation_key() {
    let s = parse(
        "[aero]\nangle_deg = [0.0, 10.0, 20.0]\ncd = [1.0, 1.1, 1.2]\ncl = [0.0, -0.3, -0.5]\n\
         interpolation = \"linear\"\n[wind]\nspeed = 8.0\n",
    )
    .unwrap();
    let aero = s.aero.unwrap();
    assert!(matches!(aero.lift(), Curve::Linear(_)));
    // Halfway between the 0° and 10° rows, on the straight line; the
    // constant column stays constant.
    let (cl, slope) = aero.lift().eval(5f64.to_radians());
    assert!((cl + 0.15).abs() < 1e-14);
    assert!((slope - -0.3 / 10f64.to_radians()).abs() < 1e-12);
    assert_eq!(aero.moment(), &Curve::Constant(0.0));
}
