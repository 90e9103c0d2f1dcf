//! Plots render to PNG and SVG with real content, from plain data and from
//! a results file read back.

mod output_common;
use output_common as common;

use gallop::output::plot::{
    self, chord_offset, DenHartogPlot, EnvelopePlot, HistoryPanel, HistoryPlot, ModesPlot,
    OrbitPlot, OrbitView, StabilityPlot,
};
use gallop::output::{read_modes, read_transient, write_results, ResultWriter};
use std::path::{Path, PathBuf};

fn out(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("output_plot");
    std::fs::create_dir_all(&dir).expect("test directory");
    dir.join(name)
}

/// Width and height from the PNG header.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).expect("png");
    assert_eq!(
        &bytes[..8],
        b"\x89PNG\r\n\x1a\n",
        "{} is not a PNG",
        path.display()
    );
    assert_eq!(&bytes[12..16], b"IHDR");
    let w = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let h = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    (w, h)
}

/// Decodes the PNG and counts its distinct colours.
fn png_colours(path: &Path) -> usize {
    let img = image::open(path).expect("decode").to_rgb8();
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    colours.len()
}

fn check_png(path: &Path, size: (u32, u32)) {
    assert_eq!(png_size(path), size);
    let n = png_colours(path);
    assert!(n > 20, "{}: only {n} colours", path.display());
}

fn check_svg(path: &Path, labels: &[&str]) {
    let text = std::fs::read_to_string(path).expect("svg");
    assert!(text.starts_with("<svg"), "{}", path.display());
    for l in labels {
        assert!(text.contains(l), "{} lacks {l:?}", path.display());
    }
    assert!(text.matches("<polyline").count() + text.matches("<path").count() >= 2);
}

fn transient_file() -> PathBuf {
    transient_file_named("plots.h5")
}

fn transient_file_named(name: &str) -> PathBuf {
    let path = out(name);
    let h = common::header();
    let mut w = ResultWriter::create(&path, &h, &common::setup()).expect("create");
    for i in 0..300 {
        let t = common::time(i);
        let (u, v, th, m) = common::step(&h, t);
        w.append(t, &u, &v, &th, &m, &[]).expect("append");
    }
    w.finish(&[]).expect("finish");
    path
}

#[test]
fn orbit_and_history_from_a_results_file() {
    let r = read_transient(&transient_file()).expect("read");
    let h = common::header();
    let orbit = OrbitPlot::from_record(&r, &h.mesh.node_span, None, 5);
    assert_eq!(orbit.views.len(), 3);
    plot::orbit(&out("orbit.png"), &orbit).expect("png");
    check_png(&out("orbit.png"), (1520, 830));
    plot::orbit(&out("orbit.svg"), &orbit).expect("svg");
    check_svg(
        &out("orbit.svg"),
        &[
            "horizontal displacement y [m]",
            "vertical displacement z [m]",
            "Synthetic three-span line",
            "mid-span 2",
            "fitted ellipse",
            "sag 8.00 m",
        ],
    );
    let history = HistoryPlot::from_record(&r, None);
    let counts: Vec<usize> = history.panels.iter().map(|p| p.series.len()).collect();
    assert_eq!(counts, [3, 3, 3]);
    plot::history(&out("history.png"), &history).expect("png");
    check_png(&out("history.png"), (1260, 900));
    plot::history(&out("history.svg"), &history).expect("svg");
    check_svg(
        &out("history.svg"),
        &[
            "time t [s]",
            "vertical displacement z [m]",
            "horizontal displacement y [m]",
            "added tension h [N]",
            "span 3",
        ],
    );
}

/// A harmonic orbit y + i z = c + R(φ)(a cos ωt + i b sin ωt): the fitted
/// ellipse has semi-axes a and b, tilt φ and centre c (the covariance of a
/// harmonic orbit, `gallop::orbit`), its outline lies on that ellipse, and
/// the window is the last 5 full cycles from the upward crossings of the
/// major-axis signal, a cos ωt = 0 rising: ωt = 3π/2 + 2πk.
#[test]
fn the_orbit_view_fits_the_ellipse_of_its_last_cycles() {
    let (a, b, phi, c) = (2.0, 0.5, 30f64.to_radians(), [0.3, -0.2]);
    let omega = 2.0;
    let dt = 0.005;
    let period = std::f64::consts::TAU / omega;
    let t: Vec<f64> = (0..=(20.3 * period / dt) as usize)
        .map(|k| k as f64 * dt)
        .collect();
    let (y, z): (Vec<f64>, Vec<f64>) = t
        .iter()
        .map(|&t| {
            let (u, v) = (a * (omega * t).cos(), b * (omega * t).sin());
            (
                c[0] + u * phi.cos() - v * phi.sin(),
                c[1] + u * phi.sin() + v * phi.cos(),
            )
        })
        .unzip();
    let view = OrbitView::new("synthetic", &t, &y, &z, 5);
    let e = view.ellipse.expect("an ellipse");
    assert!((e.semi_axes[0] - a).abs() < 0.01 * a, "{e:?}");
    assert!((e.semi_axes[1] - b).abs() < 0.01 * b, "{e:?}");
    assert!((e.tilt_deg - 30.0).abs() < 0.1, "{e:?}");
    assert!(
        (e.centre[0] - c[0]).abs() < 0.01 && (e.centre[1] - c[1]).abs() < 0.01,
        "{e:?}"
    );
    let (s, co) = e.tilt_deg.to_radians().sin_cos();
    for (py, pz) in e.outline(36) {
        let (dy, dz) = (py - e.centre[0], pz - e.centre[1]);
        let (along, across) = (dy * co + dz * s, -dy * s + dz * co);
        let r = (along / e.semi_axes[0]).powi(2) + (across / e.semi_axes[1]).powi(2);
        assert!((r - 1.0).abs() < 1e-9, "{r}");
    }
    // Rising crossings before the end at 20.3 periods: the last at k = 19
    // (a cos ωt rises through 0 at ωt = 3π/2 + 2πk).
    let crossing = |k: f64| (1.5 * std::f64::consts::PI + std::f64::consts::TAU * k) / omega;
    let [start, end] = view.window.expect("a window");
    // Crossings of the signal less its mean over the record's second half,
    // which is not whole cycles: within two samples.
    assert!((start - crossing(14.0)).abs() < 2.0 * dt, "{start}");
    assert!((end - crossing(19.0)).abs() < 2.0 * dt, "{end}");
    let before = t.iter().filter(|&&s| s < start).count();
    assert_eq!(view.start_up.len(), before);
    assert_eq!(
        view.settled.len(),
        t.iter().filter(|&&s| s >= start && s <= end).count()
    );
    assert_eq!(view.settled[0], (y[before], z[before]));
    // Under two cycles: no window, everything is "settled", nothing fitted.
    let short = OrbitView::new("short", &t[..300], &y[..300], &z[..300], 5);
    assert_eq!(
        (short.window, short.ellipse, short.settled.len()),
        (None, None, 300)
    );
}

/// The chord of the synthetic line (supports at z = 30 m, parabolic sag of
/// 8 m, `output_common::header`) is 8 m straight above every mid-span node.
#[test]
fn the_chord_is_the_sag_above_the_monitor() {
    let h = common::header();
    let (nodes, spans) = (&h.mesh.nodes, &h.mesh.node_span);
    for m in common::setup().monitors {
        let c = chord_offset(nodes, spans, m.node, m.span).expect("a chord");
        assert!(
            c[0].abs() < 1e-12 && (c[1] - 8.0).abs() < 1e-9,
            "{m:?}: {c:?}"
        );
    }
    // A quarter span in: sag 4·8·¼·¾ = 6 m.
    let quarter = common::ELEMENTS_PER_SPAN + common::ELEMENTS_PER_SPAN / 4;
    let c = chord_offset(nodes, spans, quarter, 1).expect("a chord");
    assert!((c[1] - 6.0).abs() < 1e-9, "{c:?}");
    assert_eq!(chord_offset(nodes, &[], 10, 0), None);
}

/// A panel keeps the MOST_SERIES series of the largest peak-to-peak, in
/// their order, and counts the others.
#[test]
fn a_history_panel_keeps_its_largest_series() {
    let series: Vec<(String, Vec<f64>)> = (0..7)
        .map(|k| {
            (
                format!("s{k}"),
                vec![0.0, [3.0, 1.0, 7.0, 2.0, 9.0, 0.5, 4.0][k]],
            )
        })
        .collect();
    let p = HistoryPanel::largest("q", "q [m]", series);
    let kept: Vec<&str> = p.series.iter().map(|s| s.0.as_str()).collect();
    assert_eq!(kept, ["s0", "s2", "s4", "s6"]);
    assert_eq!(p.left_out, 3);
    assert_eq!(HistoryPlot::MOST_SERIES, 4);
}

/// Goal: the envelope of a results file is each node's smallest and largest
/// displacement over its steps, to the bit the extremes of the synthetic field written
/// (`output_common::step`); both panels are drawn.
#[test]
fn the_envelope_of_a_results_file() {
    let path = transient_file_named("plots_envelope.h5");
    let r = read_transient(&path).expect("read");
    let envelope = EnvelopePlot::from_file(&path, &r).expect("envelope");
    let h = common::header();
    let steps: Vec<_> = (0..300)
        .map(|i| common::step(&h, common::time(i)).0)
        .collect();
    assert_eq!(envelope.x.len(), h.mesh.nodes.len());
    for (k, (y, z)) in envelope.y.iter().zip(&envelope.z).enumerate() {
        for (range, c) in [(y, 1), (z, 2)] {
            let values = steps.iter().map(|u| u[k][c]);
            let lo = values.clone().fold(f64::INFINITY, f64::min);
            let hi = values.fold(f64::NEG_INFINITY, f64::max);
            assert_eq!(*range, [lo, hi], "node {k}, component {c}");
        }
    }
    assert_eq!(envelope.time, [0.0, common::time(299)]);
    plot::envelope(&out("envelope.svg"), &envelope).expect("svg");
    check_svg(
        &out("envelope.svg"),
        &[
            "vertical envelope",
            "horizontal envelope",
            "position along the line x [m]",
            "vertical displacement z [m]",
            "largest",
            "smallest",
        ],
    );
}

#[test]
fn modes_stability_den_hartog() {
    let path = out("plots_modes.h5");
    let h = common::header();
    write_results(&path, &h).expect("write");
    let r = read_modes(&path).expect("read");
    let modes = ModesPlot::from_record(&r);
    assert_eq!(modes.modes.len(), 3);
    // A record of 20 modes draws its lowest MOST_MODES, in order.
    let mut many = r.clone();
    let m = &mut many.modes;
    m.omega = (1..=20).map(f64::from).collect();
    m.family = vec![m.family[0].clone(); 20];
    m.shapes = vec![m.shapes[0].clone(); 20];
    let lowest = ModesPlot::from_record(&many);
    assert_eq!(lowest.modes.len(), ModesPlot::MOST_MODES);
    assert!(
        lowest.modes[7].label.starts_with("mode 8, "),
        "{}",
        lowest.modes[7].label
    );
    plot::modes(&out("modes.png"), &modes).expect("png");
    check_png(&out("modes.png"), (1260, 900));
    plot::modes(&out("modes.svg"), &modes).expect("svg");
    check_svg(
        &out("modes.svg"),
        &[
            "position along the line x [m]",
            "in-plane",
            "out-of-plane",
            "mode 2",
        ],
    );

    let st = StabilityPlot {
        title: h.case.title.clone(),
        data: h.stability.clone().unwrap(),
    };
    // Mode 1: ζ = 0.01 − 0.0015 j at U = 2j m/s is zero at U = 40/3 m/s;
    // mode 2 stays damped. Both start at 0.01 or less and end within
    // ±0.005: no zoom.
    let onsets = st.onsets();
    assert_eq!(onsets.len(), 1, "{onsets:?}");
    assert_eq!(onsets[0].mode, 0);
    assert!((onsets[0].speed - 40.0 / 3.0).abs() < 1e-12, "{onsets:?}");
    assert_eq!(onsets[0].until, None);
    assert_eq!(st.zoom(), None);
    plot::stability(&out("stability.png"), &st).expect("png");
    check_png(&out("stability.png"), (1320, 700));
    plot::stability(&out("stability.svg"), &st).expect("svg");
    check_svg(
        &out("stability.svg"),
        &[
            "mean wind speed U [m/s]",
            "damping ratio",
            "mode 1: 13.33 m/s",
            "onset",
        ],
    );

    let dh = DenHartogPlot {
        title: h.case.title.clone(),
        data: h.den_hartog.clone().unwrap(),
    };
    // 1.2 + 2 cos 3α < 0 where cos 3α < -0.6: |3α| in (126.9°, 233.1°) mod 360°.
    let ranges = dh.unstable_ranges_deg();
    assert_eq!(ranges.len(), 4, "{ranges:?}");
    let first = ranges.iter().find(|r| r.0 > 0.0).expect("a range above 0°");
    assert!(
        (first.0 - 42.29).abs() < 1.5 && (first.1 - 77.71).abs() < 1.5,
        "{first:?}"
    );
    plot::den_hartog(&out("den_hartog.png"), &dh).expect("png");
    check_png(&out("den_hartog.png"), (1000, 700));
    plot::den_hartog(&out("den_hartog.svg"), &dh).expect("svg");
    // Each shaded range is labelled with its ends.
    let label = format!("{:.1}..{:.1}°", first.0, first.1);
    check_svg(
        &out("den_hartog.svg"),
        &["angle of attack", "dC_L/dα + C_D", "Den Hartog", &label],
    );
}

#[test]
fn bad_extension_and_directory_are_errors() {
    let p = OrbitPlot {
        title: "t".into(),
        views: vec![OrbitView::new(
            "a",
            &[0.0, 1.0],
            &[0.0, 1.0],
            &[0.0, 1.0],
            5,
        )],
    };
    let e = plot::orbit(&out("orbit.jpg"), &p).unwrap_err();
    assert!(e.to_string().contains("orbit.jpg"), "{e}");
    assert!(plot::orbit(Path::new("/nonexistent-gallop-dir/o.png"), &p).is_err());
    // Empty data draws an empty frame rather than panicking.
    plot::orbit(&out("empty.svg"), &OrbitPlot::default()).expect("empty plot");
}

#[test]
fn plots_from_files_and_the_standard_set() {
    let h5 = transient_file_named("plots_set.h5");
    let one = out("orbit_span2.svg");
    plot::from_file(&h5, "orbit".parse().unwrap(), Some(1), &one).expect("orbit");
    let text = std::fs::read_to_string(&one).unwrap();
    assert!(text.contains("mid-span 2") && !text.contains("mid-span 1"));
    let dir = out("standard");
    let _ = std::fs::remove_dir_all(&dir);
    let written = plot::standard_set(&h5, &dir).expect("set");
    let names: Vec<_> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    // The synthetic header carries modes, a stability scan and Den Hartog data too.
    assert_eq!(
        names,
        [
            "orbit.png",
            "history.png",
            "envelope.png",
            "modes.png",
            "stability.png",
            "den-hartog.png"
        ]
    );
    for p in &written {
        assert!(png_colours(p) > 20, "{}", p.display());
    }
    let modes_only = out("plots_set_modes.h5");
    let mut h = common::header();
    h.stability = None;
    h.den_hartog = None;
    write_results(&modes_only, &h).expect("write");
    let e =
        plot::from_file(&modes_only, "orbit".parse().unwrap(), None, &out("x.png")).unwrap_err();
    assert!(e.to_string().contains("no transient"), "{e}");
    assert!("spectrum".parse::<plot::What>().is_err());
    // One span asked of a whole-line plot, or a span the file lacks: typed
    // errors for the CLI to phrase.
    let e = plot::from_file(&h5, plot::What::Envelope, Some(0), &out("e.png")).unwrap_err();
    assert!(
        matches!(e, plot::PlotError::WholeLineOnly { what: "envelope" }),
        "{e}"
    );
    let e = plot::from_file(&h5, plot::What::History, Some(3), &out("h.png")).unwrap_err();
    assert!(
        matches!(
            e,
            plot::PlotError::NoSuchSpan {
                span: 3,
                spans: 3,
                ..
            }
        ),
        "{e}"
    );
}

/// The onsets the stability plot marks are the scan's: the same modes, each
/// within one scan step of the onset the scan refines (the shipped case
/// over 0..8 m/s by 0.5 m/s: modes 7, 11 and 15 of the README's table, from
/// 2.32, 4.28 and 5.71 m/s).
#[test]
fn the_stability_plot_marks_the_scans_onsets() {
    use gallop::stability::{Stability, StabilityOptions};
    let case = Path::new("meshes/three-span-section.toml");
    let section = gallop::model::Section::from_file(case).expect("case");
    let step = 0.5;
    let speeds: Vec<f64> = (0..=16).map(|j| step * j as f64).collect();
    let analysis = Stability::prepare(section, 0.0, StabilityOptions::default()).expect("prepare");
    let scan = analysis.scan(&speeds).expect("scan");
    let plot = StabilityPlot {
        title: String::new(),
        data: scan.data(),
    };
    let marked: Vec<(usize, f64)> = plot.onsets().iter().map(|o| (o.mode, o.speed)).collect();
    let refined: Vec<(usize, f64)> = (scan.branches.iter().enumerate())
        .filter_map(|(k, b)| b.onset_speed.map(|u| (k, u)))
        .collect();
    assert_eq!(
        marked.iter().map(|m| m.0).collect::<Vec<_>>(),
        refined.iter().map(|r| r.0).collect::<Vec<_>>(),
        "{marked:?} vs {refined:?}"
    );
    assert_eq!(refined.len(), 3, "{refined:?}");
    for ((_, m), (_, r)) in marked.iter().zip(&refined) {
        assert!((m - r).abs() < step, "marked {m} m/s, refined {r} m/s");
    }
    plot::stability(&out("stability_scan.svg"), &plot).expect("svg");
    // Each marked onset's legend entry: the mode and its speed (m/s).
    let legend: Vec<String> = (marked.iter())
        .map(|&(k, u)| format!("{}: {u:.2}", plot.data.labels[k]))
        .collect();
    let legend: Vec<&str> = legend.iter().map(String::as_str).collect();
    check_svg(&out("stability_scan.svg"), &legend);
}

/// A sweep's heat map is titled with the case's title, puts each case in its
/// cell, and writes the values in the cells with the decimals that give the
/// largest 3 significant digits ("–" where there is none).
#[test]
fn heat_maps_carry_the_case_title_and_their_values() {
    use gallop::sweep::{heat_maps, Cell, Identity, Table};
    let columns = ["wind_speed_m_s", "ice_angle_deg", "vertical_peak_to_peak_m"];
    let rows = [
        (6.0, 0.0, Some(0.433)),
        (8.0, 0.0, Some(2.11)),
        (6.0, 10.0, None),
        (8.0, 10.0, Some(11.1)),
    ];
    let table = Table {
        identity: Identity {
            analysis: "run".into(),
            case: "meshes/x.toml (text 0123456789abcdef)".into(),
            grid: "wind_speed_m_s=6:8:2; ice_angle_deg=0:10:10".into(),
            cases: 4,
        },
        shard: None,
        columns: columns.iter().map(|c| c.to_string()).collect(),
        rows: rows
            .iter()
            .map(|&(u, t, z)| vec![Cell::Num(Some(u)), Cell::Num(Some(t)), Cell::Num(z)])
            .collect(),
    };
    let maps = heat_maps(&table, "Bersfort line");
    let (stem, map) = maps.first().expect("a map");
    assert_eq!(
        stem,
        "vertical_peak_to_peak_m-over-wind_speed_m_s-ice_angle_deg"
    );
    assert_eq!(map.title, "Bersfort line");
    assert_eq!(
        (map.x.as_slice(), map.y.as_slice()),
        (&[6.0, 8.0][..], &[0.0, 10.0][..])
    );
    assert_eq!(map.values, [Some(0.433), Some(2.11), None, Some(11.1)]);
    assert_eq!(
        [11.1, 0.5, 150.0, 0.0].map(plot::cell_decimals),
        [1, 3, 0, 0]
    );
    plot::heat_map(&out("heat_map.svg"), map).expect("svg");
    let text = std::fs::read_to_string(out("heat_map.svg")).expect("svg");
    // The SVG backend writes each text on a line of its own.
    for cell in [
        "\n0.4\n",
        "\n2.1\n",
        "\n11.1\n",
        "\n–\n",
        "Bersfort line: vertical",
    ] {
        assert!(text.contains(cell), "no {cell}");
    }
    assert!(!text.contains("0123456789abcdef"));
}

/// `gallop run --help` names every plot `--plot` draws and says the results
/// behind them are temporary without `--out`.
#[test]
fn run_help_lists_the_plots_and_the_temporary_file() {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_gallop"))
        .args(["run", "--help"])
        .output()
        .expect("gallop runs");
    let text = String::from_utf8_lossy(&o.stdout);
    for word in [
        "orbit.png",
        "history.png",
        "envelope.png",
        "modes.png",
        "temporary",
    ] {
        assert!(text.contains(word), "no {word}: {text}");
    }
}
