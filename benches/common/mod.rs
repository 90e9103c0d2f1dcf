//! The benches' line sections: `spans` spans of 100 elements (250–350 m,
//! suspension strings 3 m / 80 kg between dead-ends), iced, in a 15 m/s wind
//! with the illustrative coefficient table; the sizes of issue 8 (1, 10, 100,
//! 1000 spans). tests/modal_long_section.rs uses the bare variant.

// Each bench (and that test) includes this module and uses a part of it.
#![allow(dead_code)]

pub mod cpu_time;

use gallop::model::Section;

/// Span counts over which cost per DOF should stay flat.
pub const SPAN_COUNTS: [usize; 4] = [1, 10, 100, 1000];

/// The section of `spans` spans, iced and in wind, 100 elements per span.
pub fn line_section(spans: usize) -> Section {
    section(
        spans,
        "[ice]\nmass_per_length = 0.55\ndiameter = 0.045\nangle_deg = 10.0\n\
         [tension]\nhorizontal = 25000.0\n[mesh]\nelements_per_span = 100\n\
         [aero]\ntable = \"aero/illustrative-galloping.toml\"\n[wind]\nspeed = 15.0\n\
         [solver]\nscheme = \"newmark\"\ndt = 0.02\nduration = 1.0\n",
    )
}

/// [`line_section`] with the twist DOF (issue 21, stride-3 chains
/// `[v, w, ϑ]`): GJ = 350 N·m²/rad and the ice's mass centre `eccentricity`
/// (m) off the axis, 30° below +y; off the axis, the twist couples with both
/// translations.
pub fn torsion_line_section(spans: usize, eccentricity: f64) -> Section {
    section(
        spans,
        &format!(
            "torsional_stiffness = 350.0\n\
         [ice]\nmass_per_length = 0.55\ndiameter = 0.045\nangle_deg = 10.0\n\
         eccentricity = {eccentricity}\neccentricity_angle_deg = -30.0\n\
         [tension]\nhorizontal = 25000.0\n[mesh]\nelements_per_span = 100\n\
         [aero]\ntable = \"aero/illustrative-galloping.toml\"\n[wind]\nspeed = 15.0\n\
         [solver]\nscheme = \"newmark\"\ndt = 0.02\nduration = 1.0\n"
        ),
    )
}

/// The same supports, bare and windless, at `elements` per span.
pub fn bare_line_section(spans: usize, elements: usize) -> Section {
    section(
        spans,
        &format!("[tension]\nhorizontal = 25000.0\n[mesh]\nelements_per_span = {elements}\n"),
    )
}

/// The conductor (`tables` may begin with further `[conductor]` keys),
/// `tables`, and `spans` spans of 250–350 m between
/// dead-ends with 3 m / 80 kg suspension strings.
fn section(spans: usize, tables: &str) -> Section {
    let mut text = String::from(
        "title = \"bench\"\n[conductor]\ndiameter = 0.03556\nmass_per_length = 2.375\nea = 1.0e8\n",
    );
    text += tables;
    let mut x = 0.0;
    for i in 0..=spans {
        if i == 0 || i == spans {
            text += &format!("[[support]]\nx = {x}\nz = 30.0\nkind = \"dead-end\"\n");
        } else {
            text += &format!(
                "[[support]]\nx = {x}\nz = 33.0\nkind = \"suspension\"\ninsulator_length = 3.0\ninsulator_mass = 80.0\n"
            );
        }
        x += 250.0 + 100.0 * ((i as f64) * 1.3).cos().abs();
    }
    Section::from_toml(&text, "meshes/bench.toml").expect("bench case")
}
