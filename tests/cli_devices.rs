//! `[[point_mass]]`, `[[damper]]` and `support.y` in a case: good entries
//! run, bad ones get a one-line message naming the entry's key
//! (`point_mass[k].position`, counted from 1), exit 2 and no panic.

mod cli_common;

use cli_common::{rejects, run_static};

const GOOD: &str = include_str!("../meshes/three-span-section.toml");

fn with(extra: &str) -> String {
    format!("{GOOD}\n{extra}\n")
}

const MARKER: &str = "[[point_mass]]\nspan = 2\nposition = 0.33\nmass = 12.0\n";
const DASHPOT: &str =
    "[[damper]]\nspan = 1\nposition = 0.05\nc_in_plane = 800.0\nc_out_of_plane = 0.0\n";

#[test]
fn the_issue_s_example_devices_are_accepted() {
    let (status, stderr) = run_static(&with(&format!("{MARKER}{DASHPOT}")));
    assert_eq!(status, 0, "{stderr}");
}

#[test]
fn a_point_mass_outside_its_span_is_refused() {
    for position in ["0.0", "1.0", "-0.2", "1.5", "nan"] {
        let text = with(&MARKER.replace("0.33", position));
        rejects(
            &text,
            2,
            &["point_mass[1].position", "strictly between 0 and 1"],
        );
    }
}

#[test]
fn a_point_mass_must_weigh_something() {
    for mass in ["0.0", "-3.0", "inf"] {
        let text = with(&MARKER.replace("12.0", mass));
        rejects(&text, 2, &["point_mass[1].mass", "positive"]);
    }
}

#[test]
fn a_device_on_a_missing_span_names_the_span_numbering() {
    for span in ["0", "4"] {
        let text =
            with(&format!("{MARKER}{MARKER}").replacen("span = 2", &format!("span = {span}"), 2));
        rejects(&text, 2, &["point_mass[1].span", "numbered 1 to 3"]);
        let text = with(&DASHPOT.replace("span = 1", &format!("span = {span}")));
        rejects(&text, 2, &["damper[1].span", "numbered 1 to 3"]);
    }
    // The second entry is named by its own index.
    let text = with(&format!(
        "{MARKER}{}",
        MARKER.replace("span = 2", "span = 9")
    ));
    rejects(&text, 2, &["point_mass[2].span"]);
}

#[test]
fn a_damper_needs_a_coefficient_and_no_negative_one() {
    let idle = DASHPOT.replace("800.0", "0.0");
    rejects(&with(&idle), 2, &["damper[1].c_in_plane", "both zero"]);
    let idle = "[[damper]]\nspan = 1\nposition = 0.05\n";
    rejects(&with(idle), 2, &["damper[1].c_in_plane", "both zero"]);
    let negative = DASHPOT.replace("c_out_of_plane = 0.0", "c_out_of_plane = -1.0");
    rejects(
        &with(&negative),
        2,
        &["damper[1].c_out_of_plane", "not negative"],
    );
    rejects(
        &with(&DASHPOT.replace("0.05", "1.0")),
        2,
        &["damper[1].position"],
    );
    // One coefficient alone is a damper.
    let out_of_plane = "[[damper]]\nspan = 3\nposition = 0.9\nc_out_of_plane = 50.0\n";
    let (status, stderr) = run_static(&with(out_of_plane));
    assert_eq!(status, 0, "{stderr}");
}

#[test]
fn unknown_or_mistyped_device_keys_name_the_key() {
    rejects(
        &with(&MARKER.replace("mass = 12.0", "mass = 12.0\nweight = 3.0")),
        2,
        &["point_mass[1]", "weight"],
    );
    rejects(
        &with(&DASHPOT.replace("c_in_plane = 800.0", "c_in_plane = \"high\"")),
        2,
        &["damper[1].c_in_plane"],
    );
    rejects(
        &with(&MARKER.replace("mass = 12.0\n", "")),
        2,
        &["missing field `mass`"],
    );
}

#[test]
fn supports_of_one_line_share_their_y() {
    // Every support moved to y = 4 m: valid.
    let shifted = GOOD.replace("\nz = ", "\ny = 4.0\nz = ");
    let (status, stderr) = run_static(&shifted);
    assert_eq!(status, 0, "{stderr}");
    // Only the third: refused, naming it.
    let mut count = 0;
    let one = GOOD
        .split_inclusive('\n')
        .map(|line| {
            if line.starts_with("z = ") {
                count += 1;
                if count == 3 {
                    return format!("y = 1.5\n{line}");
                }
            }
            line.to_string()
        })
        .collect::<String>();
    rejects(&one, 2, &["support[3].y", "same y"]);
    rejects(
        &GOOD.replacen("\nz = ", "\ny = inf\nz = ", 1),
        2,
        &["support[1].y"],
    );
}
