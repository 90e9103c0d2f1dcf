//! The columns a sweep table may hold: name (with its unit as suffix), kind,
//! unit and meaning. Readers of a table look columns up here, so a CSV file
//! needs no type line and merging CSV into HDF5 restores the units.

/// The type of a column's values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A whole number always present (the case index): an integer dataset
    /// in HDF5.
    Int,
    /// A real number, empty (CSV) or NaN (HDF5) when missing.
    Num,
    /// A whole number that may be missing (a span, a mode, a step count):
    /// written as an integer in CSV, held as a [`Kind::Num`] value (float64
    /// in HDF5, NaN when missing).
    Count,
    Text,
}

/// A known column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ColumnInfo {
    pub name: &'static str,
    pub kind: Kind,
    pub units: &'static str,
    pub description: &'static str,
}

const fn info(
    name: &'static str,
    kind: Kind,
    units: &'static str,
    description: &'static str,
) -> ColumnInfo {
    ColumnInfo {
        name,
        kind,
        units,
        description,
    }
}

/// Leading columns of every table (the swept axes follow `case`).
pub const CASE: ColumnInfo = info(
    "case",
    Kind::Int,
    "1",
    "0-based index of the case in the whole grid (the last axis varies fastest)",
);
pub const STATUS: ColumnInfo = info(
    "status",
    Kind::Text,
    "-",
    "ok; failed; interrupted (Ctrl-C stopped the case or it never started); or invalid: and the validity guards tripped, joined by + (docs/validity.md)",
);
pub const REASON: ColumnInfo = info(
    "reason",
    Kind::Text,
    "-",
    "why a failed case failed (empty when ok)",
);

/// Results of `--analysis run`: the mid-span orbit of the span with the
/// largest vertical peak-to-peak amplitude, over the last cycles.
pub const RUN: [ColumnInfo; 24] = [
    info(
        "span",
        Kind::Count,
        "1",
        "1-based span whose mid-span orbit is reported (the largest vertical peak-to-peak)",
    ),
    info(
        "vertical_peak_to_peak_m",
        Kind::Num,
        "m",
        "vertical (z, up) peak-to-peak displacement at mid-span over the last cycles",
    ),
    info(
        "horizontal_peak_to_peak_m",
        Kind::Num,
        "m",
        "horizontal (y, downwind) peak-to-peak displacement at mid-span over the last cycles",
    ),
    info(
        "frequency_hz",
        Kind::Num,
        "Hz",
        "dominant frequency of the orbit",
    ),
    info(
        "ellipse_major_m",
        Kind::Num,
        "m",
        "full major axis of the fitted ellipse",
    ),
    info(
        "ellipse_minor_m",
        Kind::Num,
        "m",
        "full minor axis of the fitted ellipse",
    ),
    info(
        "ellipse_tilt_deg",
        Kind::Num,
        "deg",
        "major axis from horizontal (+y) toward up (+z)",
    ),
    info(
        "sense",
        Kind::Text,
        "-",
        "clockwise or counterclockwise, looking along +x",
    ),
    info(
        "state",
        Kind::Text,
        "-",
        "settled, growing, decaying or modulated, from the envelope over the last 30 cycles (docs/output.md; empty: no oscillation to measure)",
    ),
    info(
        "growth_rate_1_s",
        Kind::Num,
        "1/s",
        "least-squares rate of the amplitude envelope over the last 30 cycles (positive grows)",
    ),
    info(
        "settled",
        Kind::Text,
        "-",
        "true when the state is settled (less than 1 % amplitude change over the last 30 cycles and 0.1 % per cycle)",
    ),
    info(
        "envelope_span",
        Kind::Count,
        "1",
        "1-based span whose envelope is reported (the largest vertical peak-to-peak of any node)",
    ),
    info(
        "envelope_vertical_peak_to_peak_m",
        Kind::Num,
        "m",
        "largest vertical peak-to-peak of any node of that span over the last window",
    ),
    info(
        "envelope_loops",
        Kind::Count,
        "1",
        "loops of that span's vertical envelope (runs of nodes above half its largest)",
    ),
    info(
        "max_tension_n",
        Kind::Num,
        "N",
        "largest end tension reached in any span",
    ),
    info("steps", Kind::Count, "1", "time steps integrated"),
    info("time_s", Kind::Num, "s", "simulated time reached"),
    VALIDITY,
    info(
        "peak_to_peak_over_sag",
        Kind::Num,
        "1",
        "largest vertical peak-to-peak of any span's envelope over that span's sag",
    ),
    info(
        "min_tension_n",
        Kind::Num,
        "N",
        "least total tension of any element over the run (at or below 0: slack)",
    ),
    info(
        "slack",
        Kind::Count,
        "1",
        "element-steps of any span at or below zero tension (at the output samples)",
    ),
    info(
        "starts",
        Kind::Num,
        "1",
        "starts run from different initial shapes (--starts; empty: the case's own only)",
    ),
    info(
        "worst_start",
        Kind::Num,
        "1",
        "1-based start the row reports: the largest envelope peak-to-peak (empty without --starts)",
    ),
    info(
        "sensitive",
        Kind::Text,
        "-",
        "true when the starts disagree by more than 20 % in amplitude or in their loops (empty without --starts)",
    ),
];

/// Where a case left the linear model's range (docs/validity.md).
const VALIDITY: ColumnInfo = info(
    "validity",
    Kind::Text,
    "-",
    "per tripped guard its first place and time (empty: within the linear model's range)",
);

/// Results of `--analysis stability` over the scanned wind speeds.
pub const STABILITY: [ColumnInfo; 7] = [
    info(
        "onset_speed_m_s",
        Kind::Num,
        "m/s",
        "lowest galloping onset speed of any followed mode (empty: stable over the scan)",
    ),
    info(
        "onset_mode",
        Kind::Count,
        "1",
        "1-based mode (by undamped frequency) that gallops first",
    ),
    info(
        "onset_family",
        Kind::Text,
        "-",
        "in-plane or out-of-plane, of the mode that gallops first",
    ),
    info(
        "closed_form_onset_m_s",
        Kind::Num,
        "m/s",
        "1-DOF Den Hartog onset of that mode's dominant span (in-plane modes)",
    ),
    info(
        "min_damping_ratio",
        Kind::Num,
        "1",
        "smallest total damping ratio of any followed mode over the scan",
    ),
    info(
        "min_damping_mode",
        Kind::Count,
        "1",
        "1-based mode with that smallest damping ratio",
    ),
    VALIDITY,
];

/// The axis columns, in the units of the command line.
const AXES: [ColumnInfo; 8] = [
    info(
        "wind_speed_m_s",
        Kind::Num,
        "m/s",
        "mean wind speed U normal to the line",
    ),
    info(
        "ice_angle_deg",
        Kind::Num,
        "deg",
        "ice angle θ relative to the wind",
    ),
    info(
        "incidence_deg",
        Kind::Num,
        "deg",
        "wind incidence β to the horizontal (positive: from below)",
    ),
    info(
        "damping_ratio",
        Kind::Num,
        "1",
        "structural damping ratio of every mode",
    ),
    info(
        "ice_thickness_m",
        Kind::Num,
        "m",
        "equivalent radial ice thickness",
    ),
    info(
        "pendulum_mass_kg",
        Kind::Num,
        "kg",
        "mass of the first detuning pendulum",
    ),
    info(
        "pendulum_position",
        Kind::Num,
        "1",
        "position of the first detuning pendulum, fraction of its span",
    ),
    info(
        "pendulum_count",
        Kind::Num,
        "1",
        "detuning pendulums like the first, evenly spaced along its span",
    ),
];

/// The column named `name`, if it is one a sweep writes.
pub fn column(name: &str) -> Option<ColumnInfo> {
    [CASE, STATUS, REASON]
        .iter()
        .chain(&AXES)
        .chain(&RUN)
        .chain(&STABILITY)
        .find(|c| c.name == name)
        .copied()
}
