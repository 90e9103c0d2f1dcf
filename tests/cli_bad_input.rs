//! Every class of bad input gets a one-line message naming the key or the
//! span, a non-zero exit, and no panic.

use std::process::Command;

mod cli_common;

use cli_common::{rejects, run_static as run};

const GOOD: &str = include_str!("../meshes/three-span-section.toml");

#[test]
fn the_good_case_runs() {
    let (status, stderr) = run(GOOD);
    assert_eq!(status, 0, "{stderr}");
}

#[test]
fn missing_key() {
    rejects(&GOOD.replace("ea = 1.0e8", ""), 2, &["missing field `ea`"]);
}

/// 1-based line of the first line of GOOD that starts with `start`.
fn line_of(start: &str) -> usize {
    GOOD.lines().position(|l| l.starts_with(start)).unwrap() + 1
}

#[test]
fn misspelt_key() {
    let at = format!(".toml:{}:1", line_of("mass_per_length = 2.375"));
    rejects(
        &GOOD.replace("mass_per_length = 2.375", "mass_per_lenght = 2.375"),
        2,
        &["case.toml", &at, "unknown field `mass_per_lenght`"],
    );
}

#[test]
fn unknown_table() {
    rejects(
        &format!("{GOOD}\n[towers]\nheight = 3.0\n"),
        2,
        &["unknown field `towers`"],
    );
}

#[test]
fn wrong_type() {
    let at = format!(".toml:{}:12", line_of("diameter = 0.03556"));
    rejects(
        &GOOD.replace("diameter = 0.03556", "diameter = \"thick\""),
        2,
        &[&at, "invalid type", "key `conductor.diameter`"],
    );
}

/// Type errors name the key path as the value checks do (entries counted
/// from 1), in case files and in the files they read.
#[test]
fn wrong_types_name_the_key_path() {
    let at = format!(".toml:{}:6", line_of("ea = 1.0e8"));
    rejects(
        &GOOD.replace("ea = 1.0e8", "ea = \"stiff\""),
        2,
        &[
            &at,
            "key `conductor.ea`: invalid type: string \"stiff\", expected f64",
        ],
    );
    rejects(
        &GOOD.replacen("insulator_length = 3.0", "insulator_length = \"long\"", 1),
        2,
        &["key `support[2].insulator_length`", "invalid type"],
    );
    rejects(
        &GOOD.replace("spans = [2]", "spans = [2.5]"),
        2,
        &["key `ice.spans[1]`", "invalid type"],
    );
    rejects(
        &GOOD.replace("ea = 1.0e8", ""),
        2,
        &["key `conductor`: missing field `ea`"],
    );
}

#[test]
fn a_coefficient_table_of_the_wrong_type_names_its_key() {
    let dir = std::env::temp_dir().join(format!("gallop-bad-aero-{}", std::process::id()));
    let path = cli_common::write_case(&dir, GOOD);
    let table = dir.join("aero/illustrative-galloping.toml");
    let text = std::fs::read_to_string(&table).unwrap();
    let edited = text.replacen("cd = [0.9,", "cd = [\"wet\",", 1);
    assert_ne!(edited, text);
    std::fs::write(&table, edited).unwrap();
    let (code, _, stderr) = cli_common::gallop(&["static", path.to_str().unwrap()]);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("illustrative-galloping.toml:"), "{stderr}");
    assert!(
        stderr.contains("key `cd[1]`: invalid type: string \"wet\""),
        "{stderr}"
    );
}

/// The one exit-status rule (README, "Commands"): 2 for input to fix
/// before anything is computed, 1 for work that failed; 130 for Ctrl-C is
/// tested in `tests/cli_interrupt.rs`.
#[test]
fn every_command_follows_one_exit_status_rule() {
    let dir = std::env::temp_dir().join(format!("gallop-exit-{}", std::process::id()));
    let case = cli_common::write_case(&dir, GOOD);
    let case = case.to_str().unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, "").unwrap();
    let file = file.to_str().unwrap();
    let bad: [(&[&str], &str); 12] = [
        (
            &["plot", case, "--what", "orbit", "--out", "o.jpg"],
            ".png or .svg",
        ),
        (
            &[
                "plot",
                "/nonexistent/r.h5",
                "--what",
                "orbit",
                "--out",
                "o.png",
            ],
            "no such result file",
        ),
        (
            &["plot", case, "--what", "orbits", "--out", "o.png"],
            "orbits",
        ),
        (
            &["sweep", case, "--wind", "5:6:1", "--out", "x.txt"],
            ".csv or .h5",
        ),
        (&["merge", "a.csv", "--out", "x.txt"], ".csv or .h5"),
        (
            &["modes", case, "--out", "/nonexistent/dir/m.h5"],
            "/nonexistent/dir/m.h5",
        ),
        (&["modes", case, "--count", "0"], "--count"),
        (&["run", case, "--csv", file], "is a file"),
        (
            &["stability", case, "--wind", "0:30", "--quiet"],
            "unexpected argument",
        ),
        (&["stability", case, "--wind", "0:30"], "START:STOP:STEP"),
        (
            &["assemble", case, "--out", "/nonexistent/dir"],
            "does not exist",
        ),
        (&["frobnicate"], "unrecognized subcommand"),
    ];
    for (args, needle) in bad {
        let (code, _, stderr) = cli_common::gallop(args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    // A solve that fails on a valid case: 1.
    let failing = GOOD.replace("horizontal = 25000.0", "sag = 1.0e-7");
    let failing = cli_common::write_case(&dir.join("failing"), &failing);
    for command in ["static", "modes", "run"] {
        let (code, _, stderr) = cli_common::gallop(&[command, failing.to_str().unwrap()]);
        assert_eq!(code, 1, "{command}: {stderr}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn non_positive_value() {
    rejects(
        &GOOD.replace("mass_per_length = 2.375", "mass_per_length = -2.375"),
        2,
        &["conductor.mass_per_length", "positive"],
    );
    rejects(
        &GOOD.replace("horizontal = 25000.0", "horizontal = 0.0"),
        2,
        &["tension.horizontal"],
    );
    rejects(
        &GOOD.replacen("insulator_length = 3.0", "insulator_length = -1.0", 1),
        2,
        &["support[2].insulator_length"],
    );
}

#[test]
fn non_finite_value() {
    rejects(
        &GOOD.replace("ea = 1.0e8", "ea = inf"),
        2,
        &["conductor.ea", "finite"],
    );
    rejects(
        &GOOD.replace("x = 280.0", "x = nan"),
        2,
        &["support[2].x", "finite"],
    );
}

#[test]
fn supports_out_of_order() {
    rejects(
        &GOOD.replace("x = 630.0", "x = 250.0"),
        2,
        &["support[3].x", "increasing x"],
    );
}

#[test]
fn fewer_than_two_supports() {
    let one = GOOD
        .split("[[support]]")
        .take(2)
        .collect::<Vec<_>>()
        .join("[[support]]");
    let one = one + "[tension]\nhorizontal = 25000.0\n";
    rejects(&one, 2, &["at least two supports"]);
}

#[test]
fn dead_ends_not_at_both_ends() {
    let text = GOOD.replacen(
        "z = 28.0\nkind = \"dead-end\"",
        "z = 28.0\nkind = \"suspension\"\ninsulator_length = 3.0\ninsulator_mass = 80.0",
        1,
    );
    rejects(&text, 2, &["support[4].kind", "dead-ends"]);
}

#[test]
fn suspension_without_its_string() {
    rejects(
        &GOOD.replacen("insulator_mass = 80.0       # kg\n", "", 1),
        2,
        &["support[2].insulator_mass", "missing"],
    );
}

#[test]
fn string_drag_area_negative_or_on_a_dead_end() {
    rejects(
        &GOOD.replacen(
            "insulator_mass = 80.0       # kg\n",
            "insulator_mass = 80.0\ninsulator_drag_area = -0.5\n",
            1,
        ),
        2,
        &["support[2].insulator_drag_area", "negative"],
    );
    rejects(
        &GOOD.replacen(
            "z = 30.0\nkind = \"dead-end\"",
            "z = 30.0\nkind = \"dead-end\"\ninsulator_drag_area = 0.5",
            1,
        ),
        2,
        &["support[1].insulator_drag_area", "dead-end"],
    );
}

#[test]
fn tension_keys_not_exactly_one() {
    rejects(
        &GOOD.replace("horizontal = 25000.0", "horizontal = 25000.0\nsag = 9.0"),
        2,
        &["tension", "exactly one"],
    );
}

#[test]
fn unstretched_length_shorter_than_the_chord() {
    // 340 m against a chord of 350.02 m: 2.9 % of stretch to reach it. A
    // length at most the chord by less than 2 % is a taut span
    // (tests/statics_taut.rs).
    rejects(
        &GOOD.replace(
            "horizontal = 25000.0",
            "unstretched_length = [281.0, 340.0, 241.0]",
        ),
        2,
        &["tension.unstretched_length[2]", "chord"],
    );
}

#[test]
fn wrong_number_of_unstretched_lengths() {
    rejects(
        &GOOD.replace(
            "horizontal = 25000.0",
            "unstretched_length = [281.0, 352.0]",
        ),
        2,
        &["tension.unstretched_length", "3 spans, 2 lengths"],
    );
}

#[test]
fn ice_on_a_span_that_does_not_exist() {
    rejects(
        &GOOD.replace("spans = [2]", "spans = [4]"),
        2,
        &["ice.spans", "span 4"],
    );
}

#[test]
fn tension_beyond_what_a_conductor_survives() {
    // A solve that converges to a physically impossible state is refused.
    rejects(
        &GOOD.replace("horizontal = 25000.0", "horizontal = 5.0e6"),
        1,
        &["span 1", "strains the conductor", "conductor.ea"],
    );
}

#[test]
fn sag_that_no_tension_gives() {
    rejects(
        &GOOD.replace("horizontal = 25000.0", "sag = 1.0e-7"),
        1,
        &["span 1", "sag"],
    );
    rejects(
        &GOOD.replace("horizontal = 25000.0", "sag = 300.0"),
        2,
        &["tension.sag", "not below the first span"],
    );
}

/// `[[monitor]]` keys, numbered from 1 in the order of the file.
#[test]
fn monitors_out_of_range() {
    let with =
        |m: &str| format!("{GOOD}\n[[monitor]]\nspan = 1\nposition = 0.5\n\n[[monitor]]\n{m}\n");
    rejects(
        &with("span = 4\nposition = 0.25"),
        2,
        &["monitor[2].span", "span 4", "1 to 3"],
    );
    rejects(
        &with("span = 2\nposition = 1.5"),
        2,
        &["monitor[2].position", "from 0 to 1", "1.5"],
    );
    rejects(
        &with("span = 2\nposition = -0.1"),
        2,
        &["monitor[2].position"],
    );
    rejects(
        &with("span = 2\nposition = 0.5\nlabel = \"span 1 at 0.5\""),
        2,
        &["monitor[2].label", "monitor[1]"],
    );
    rejects(
        &with("span = 2\nposition = 0.5\nlable = \"x\""),
        2,
        &["case.toml", "unknown field `lable`"],
    );
    rejects(&with("span = 2"), 2, &["missing field `position`"]);
}

#[test]
fn load_tolerance_out_of_range_or_on_rk4() {
    let with =
        |line: &str| GOOD.replace("output_every = 5\n", &format!("output_every = 5\n{line}\n"));
    for bad in ["0.0", "-1e-8", "0.01", "nan"] {
        rejects(
            &with(&format!("load_tolerance = {bad}")),
            2,
            &["solver.load_tolerance", "at most 1e-3"],
        );
    }
    let rk4 = with("load_tolerance = 1e-8").replace("scheme = \"newmark\"", "scheme = \"rk4\"");
    rejects(
        &rk4,
        2,
        &["solver.load_tolerance", "applies only to scheme"],
    );
    let (status, stderr) = run(&with("load_tolerance = 1e-8"));
    assert_eq!(status, 0, "{stderr}");
}

#[test]
fn aero_load_misnamed_misplaced_or_with_a_tolerance() {
    let with =
        |line: &str| GOOD.replace("output_every = 5\n", &format!("output_every = 5\n{line}\n"));
    rejects(
        &with("aero_load = \"semi\""),
        2,
        &["unknown variant `semi`", "implicit", "explicit"],
    );
    let rk4 = with("aero_load = \"explicit\"").replace("scheme = \"newmark\"", "scheme = \"rk4\"");
    rejects(&rk4, 2, &["solver.aero_load", "applies only to scheme"]);
    rejects(
        &with("aero_load = \"explicit\"\nload_tolerance = 1e-8"),
        2,
        &["solver.load_tolerance", "aero_load = \"implicit"],
    );
    let (status, stderr) = run(&with("aero_load = \"explicit\""));
    assert_eq!(status, 0, "{stderr}");
}

#[test]
fn mesh_mass_must_be_averaged_or_lumped() {
    let with = |value: &str| GOOD.replace("[mesh]\n", &format!("[mesh]\nmass = {value}\n"));
    rejects(
        &with("\"heavy\""),
        2,
        &[
            "case.toml:49:8",
            "unknown variant `heavy`",
            "averaged",
            "lumped",
        ],
    );
    let (status, stderr) = run(&with("\"lumped\""));
    assert_eq!(status, 0, "{stderr}");
}

#[test]
fn missing_file() {
    let out = Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(["static", "/nonexistent/case.toml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("/nonexistent/case.toml"), "{stderr}");
}

#[test]
fn a_duration_that_is_not_a_whole_number_of_steps() {
    rejects(
        &GOOD.replace("duration = 300.0", "duration = 300.01"),
        2,
        &[
            "solver.duration",
            "whole number of steps",
            "300 s or 300.02 s",
        ],
    );
}

#[test]
fn a_step_that_makes_too_many_steps() {
    rejects(
        &GOOD.replace("dt = 0.02 ", "dt = 1e-8 "),
        2,
        &["solver.dt", "3.000e10 steps", "at most"],
    );
}

#[test]
fn an_empty_output_file_name() {
    rejects(
        &format!("{GOOD}\n[output]\nfile = \"\"\n"),
        2,
        &["output.file"],
    );
}

#[test]
fn a_coefficient_table_that_is_not_there() {
    rejects(
        &GOOD.replace("aero/illustrative-galloping.toml", "aero/absent.toml"),
        2,
        &["aero.table", "absent.toml", "coefficient table"],
    );
}

#[test]
fn an_axial_stiffness_beyond_any_conductor() {
    rejects(
        &GOOD.replace("ea = 1.0e8", "ea = 1.0e14"),
        2,
        &["conductor.ea", "1e12"],
    );
}

#[test]
fn ice_spans_empty_or_repeated() {
    rejects(
        &GOOD.replace("spans = [2]", "spans = []"),
        2,
        &["ice.spans", "names no span"],
    );
    rejects(
        &GOOD.replace("spans = [2]", "spans = [2, 2]"),
        2,
        &["ice.spans", "span 2 is listed twice"],
    );
}

#[test]
fn more_elements_than_a_section_may_have() {
    rejects(
        &GOOD.replace("elements_per_span = 100", "elements_per_span = 400000"),
        2,
        &["mesh.elements_per_span", "1200000", "at most 1000000"],
    );
}

/// A mesh whose estimated memory exceeds the budget is refused before
/// anything is built (exit 2, naming the element count); the budget is set
/// by GALLOP_MEMORY_GB so that the test allocates nothing large.
#[test]
fn a_mesh_beyond_the_memory_budget_is_refused_before_it_is_built() {
    let dir = std::env::temp_dir().join(format!("gallop-memory-{}", std::process::id()));
    let text = GOOD.replace("elements_per_span = 100", "elements_per_span = 300000");
    let case = cli_common::write_case(&dir, &text);
    for command in [&["modes"][..], &["run"], &["stability", "--wind", "0:20:1"]] {
        let started = std::time::Instant::now();
        let out = Command::new(env!("CARGO_BIN_EXE_gallop"))
            .args(&command[..1])
            .arg(&case)
            .args(&command[1..])
            .env("GALLOP_MEMORY_GB", "1.5")
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{command:?}: {stderr}");
        assert!(
            stderr.contains("900000 elements (300000 per span"),
            "{stderr}"
        );
        assert!(
            stderr.contains("more than the 1.5 GB available"),
            "{stderr}"
        );
        // Refused from the estimate: building 900,000 elements takes minutes.
        assert!(
            started.elapsed().as_secs() < 10,
            "{command:?} built the model"
        );
    }
    let out = Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(["modes", "--count", "1"])
        .arg(&case)
        .env("GALLOP_MEMORY_GB", "lots")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A value that looks like a unit slip or an impossible geometry is named
/// with its key: as the likely cause in the message of a solve that fails,
/// or as a one-line warning when the case still solves.
#[test]
fn implausible_values_are_named_as_warnings_or_likely_causes() {
    let cases = [
        // 28.02 N for a 2.375 kg/m conductor over 350 m (8.2 kN): kN as N.
        (
            GOOD.replace("horizontal = 25000.0", "horizontal = 28.02"),
            "key `tension.horizontal`: 28.02 N is below the weight of the longest span",
        ),
        (
            GOOD.replace("mass_per_length = 2.375", "mass_per_length = 1628.0"),
            "key `conductor.mass_per_length`: 1628 kg/m is beyond any conductor",
        ),
        (
            GOOD.replace("diameter = 0.03556", "diameter = 28.14")
                .replace("diameter = 0.045", "diameter = 28.2"),
            "key `conductor.diameter`: 28.14 m is beyond any conductor",
        ),
        (
            GOOD.replace("speed = 15.0", "speed = 90.0"),
            "key `wind.speed`: 90 m/s is above any design wind",
        ),
        (
            GOOD.replacen("z = 30.0", "z = -1.0", 1),
            "key `support[1].z`: the conductor clamp hangs at z = -1 m, below the ground",
        ),
        (
            GOOD.replacen("insulator_length = 3.0", "insulator_length = 20.0", 1),
            "key `support[2].insulator_length`: the 20 m string is longer than the sag",
        ),
    ];
    for (text, finding) in cases {
        let (code, stderr) = run(&text);
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert_eq!(stderr.matches(finding).count(), 1, "exit {code}: {stderr}");
        let line = stderr.lines().find(|l| l.contains(finding)).unwrap();
        if code == 0 {
            assert!(line.starts_with("gallop: warning: key `"), "{line}");
        } else {
            assert_eq!(code, 1, "{stderr}");
            assert!(
                line.contains(&format!("; likely cause: {finding}")),
                "{line}"
            );
        }
    }
    let (code, stderr) = run(&GOOD.replace("horizontal = 25000.0", "horizontal = 28.02"));
    assert_eq!(code, 1, "the kN slip fails the solve: {stderr}");
    let (code, stderr) = run(GOOD);
    assert_eq!(code, 0);
    assert!(!stderr.contains("warning"), "{stderr}");
}

/// An `[initial]` table without the `[solver]` it belongs to was ignored
/// without a word (a bad amplitude passed `gallop static` silently); it is
/// refused, naming it.
#[test]
fn initial_without_solver() {
    let without_solver = &GOOD[..GOOD.find("[solver]").unwrap()];
    rejects(
        &format!("{without_solver}\n[initial]\nkind = \"velocity\"\namplitude = 1.0\n"),
        2,
        &["initial", "[solver]"],
    );
}
