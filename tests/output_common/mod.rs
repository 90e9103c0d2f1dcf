//! A synthetic transient shared by the output tests: a three-span line whose
//! nodes move on known ellipses, so every value read back can be predicted.

#![allow(dead_code)] // each test binary uses a different part of it

use gallop::output::{
    CaseInfo, DenHartogData, DofMap, MeshData, ModesData, MonitorInfo, ParamValue, ResultsHeader,
    Series, StabilityData, TransientSetup,
};
use std::f64::consts::PI;

pub const SPANS: [f64; 3] = [280.0, 350.0, 240.0];
pub const ELEMENTS_PER_SPAN: usize = 20;
/// rad/s, circular frequency of the synthetic motion.
pub const OMEGA: f64 = 2.0;
/// s, output interval.
pub const DT: f64 = 0.05;

pub fn header() -> ResultsHeader {
    header_with(ELEMENTS_PER_SPAN)
}

/// The synthetic line with `per_span` elements in each span.
pub fn header_with(per_span: usize) -> ResultsHeader {
    let mut nodes = vec![[0.0, 0.0, 30.0]];
    let mut node_span = vec![0];
    let mut elements = Vec::new();
    let mut element_span = Vec::new();
    let mut x0 = 0.0;
    for (s, l) in SPANS.iter().enumerate() {
        for k in 1..=per_span {
            let xi = k as f64 / per_span as f64;
            let sag = 4.0 * 8.0 * xi * (1.0 - xi);
            nodes.push([x0 + xi * l, 0.0, 30.0 - sag]);
            node_span.push(s);
            elements.push([nodes.len() - 2, nodes.len() - 1]);
            element_span.push(s);
        }
        x0 += l;
    }
    let n = nodes.len();
    let equations = (0..n)
        .map(|i| {
            if i == 0 || i == n - 1 {
                vec![-1, -1]
            } else {
                vec![2 * (i as i64 - 1), 2 * (i as i64 - 1) + 1]
            }
        })
        .collect();
    let shapes = (1..=3)
        .map(|k| {
            nodes
                .iter()
                .map(|p| {
                    let a = (k as f64 * PI * p[0] / x0).sin();
                    [
                        0.0,
                        if k == 2 { a } else { 0.0 },
                        if k == 2 { 0.0 } else { a },
                    ]
                })
                .collect()
        })
        .collect();
    ResultsHeader {
        case: CaseInfo {
            title: "Synthetic three-span line".to_string(),
            source: "synthetic.toml".to_string(),
            text: "title = \"Synthetic three-span line\"\n[conductor]\ndiameter = 0.03\n"
                .to_string(),
            parameters: vec![
                ("conductor.diameter".to_string(), ParamValue::Number(0.03)),
                (
                    "mesh.elements_per_span".to_string(),
                    ParamValue::Integer(20),
                ),
                ("ice.present".to_string(), ParamValue::Flag(true)),
                (
                    "integrator".to_string(),
                    ParamValue::Text("newmark".to_string()),
                ),
            ],
        },
        mesh: MeshData {
            nodes,
            elements,
            node_span,
            element_span,
            dofs: DofMap {
                names: vec!["v".to_string(), "w".to_string()],
                equations,
            },
        },
        statics: vec![
            Series::new(
                "horizontal_tension",
                "N",
                "static horizontal tension of each span",
                vec![25_000.0, 25_100.0, 24_900.0],
            ),
            Series::new("sag", "m", "mid-span sag of each span", vec![8.0, 8.1, 7.9]),
        ],
        modes: Some(ModesData {
            omega: vec![1.1, 1.9, 2.7],
            family: vec![
                "in-plane symmetric".to_string(),
                "out-of-plane".to_string(),
                "in-plane antisymmetric".to_string(),
            ],
            shapes,
            twist: Vec::new(),
        }),
        stability: Some(StabilityData {
            wind_speed: (0..=10).map(|j| 2.0 * j as f64).collect(),
            labels: vec!["mode 1".to_string(), "mode 2".to_string()],
            damping_ratio: vec![
                (0..=10).map(|j| 0.01 - 0.0015 * j as f64).collect(),
                (0..=10).map(|j| 0.008 + 0.0002 * j as f64).collect(),
            ],
        }),
        den_hartog: Some(DenHartogData {
            alpha: (0..=36)
                .map(|j| (j as f64 * 10.0 - 180.0).to_radians())
                .collect(),
            criterion: (0..=36)
                .map(|j| 1.2 + 2.0 * (3.0 * (j as f64 * 10.0 - 180.0).to_radians()).cos())
                .collect(),
        }),
    }
}

/// Monitors at the middle node of each span.
pub fn setup() -> TransientSetup {
    setup_with(ELEMENTS_PER_SPAN)
}

/// Monitors at the middle node of each span of [`header_with`]`(per_span)`.
pub fn setup_with(per_span: usize) -> TransientSetup {
    TransientSetup {
        monitors: (0..SPANS.len())
            .map(|s| MonitorInfo {
                label: format!("mid-span {}", s + 1),
                node: s * per_span + per_span / 2,
                span: s,
            })
            .collect(),
        supports: 0,
        metrics_after: 0.0,
        element_tension: false,
    }
}

/// Time of output step `i`.
pub fn time(i: usize) -> f64 {
    i as f64 * DT
}

/// Displacement, velocity, span tensions and monitor displacements.
pub type StepData = (Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<f64>, Vec<[f64; 3]>);

/// Displacement, velocity, span tensions and monitor displacements at `t`:
/// each node moves on an ellipse of semi-axes 0.5 m (y) and 2 m (z) scaled by
/// sin(πx/L).
pub fn step(h: &ResultsHeader, t: f64) -> StepData {
    let length: f64 = SPANS.iter().sum();
    let (s, c) = (OMEGA * t).sin_cos();
    let u: Vec<[f64; 3]> = h
        .mesh
        .nodes
        .iter()
        .map(|p| {
            let a = (PI * p[0] / length).sin();
            [0.0, 0.5 * a * s, 2.0 * a * c]
        })
        .collect();
    let v: Vec<[f64; 3]> = h
        .mesh
        .nodes
        .iter()
        .map(|p| {
            let a = (PI * p[0] / length).sin();
            [0.0, 0.5 * a * OMEGA * c, -2.0 * a * OMEGA * s]
        })
        .collect();
    let th = (0..SPANS.len())
        .map(|k| 25_000.0 + 1000.0 * (k as f64 + 1.0) * s)
        .collect();
    let per_span = h.mesh.elements.len() / SPANS.len();
    let m = setup_with(per_span)
        .monitors
        .iter()
        .map(|mi| u[mi.node])
        .collect();
    (u, v, th, m)
}
