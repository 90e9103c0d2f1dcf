//! Heat maps of a sweep table: the steady vertical and horizontal amplitude
//! at mid-span and the largest vertical one along the spans (`run`), or the
//! onset speed (`stability`), over the first two swept parameters that take
//! several values.

use super::grid::Axis;
use super::table::{Cell, Table};
use crate::output::plot::HeatMap;

/// What a map shows and how several cases on one cell combine.
struct Quantity {
    column: &'static str,
    label: &'static str,
    /// Of the cases that differ only in further swept parameters, keep the
    /// largest (amplitudes) or the smallest (onset speeds).
    largest: bool,
}

const RUN_MAPS: [Quantity; 3] = [
    Quantity {
        column: "vertical_peak_to_peak_m",
        label: "vertical peak-to-peak amplitude [m]",
        largest: true,
    },
    Quantity {
        column: "horizontal_peak_to_peak_m",
        label: "horizontal peak-to-peak amplitude [m]",
        largest: true,
    },
    Quantity {
        column: "envelope_vertical_peak_to_peak_m",
        label: "largest vertical peak-to-peak along the spans [m]",
        largest: true,
    },
];

const STABILITY_MAPS: [Quantity; 1] = [Quantity {
    column: "onset_speed_m_s",
    label: "galloping onset speed [m/s]",
    largest: false,
}];

/// The maps of `table` with their file stems, titled `title` (the case's
/// title); none when fewer than two swept parameters take more than one
/// value.
pub fn heat_maps(table: &Table, title: &str) -> Vec<(String, HeatMap)> {
    let swept: Vec<(Axis, Vec<f64>)> = table
        .columns
        .iter()
        .filter_map(|c| Axis::from_column(c))
        .map(|a| (a, distinct(&numbers(table, a.column()))))
        .filter(|(_, v)| v.len() > 1)
        .collect();
    let [(ax, xs), (ay, ys), rest @ ..] = swept.as_slice() else {
        return Vec::new();
    };
    let quantities: &[Quantity] = if table.identity.analysis == "stability" {
        &STABILITY_MAPS
    } else {
        &RUN_MAPS
    };
    let x_of = numbers(table, ax.column());
    let y_of = numbers(table, ay.column());
    quantities
        .iter()
        .map(|q| {
            let z = numbers(table, q.column);
            let mut values: Vec<Option<f64>> = vec![None; xs.len() * ys.len()];
            for ((x, y), z) in x_of.iter().zip(&y_of).zip(&z) {
                let (Some(x), Some(y), Some(z)) = (x, y, z) else {
                    continue;
                };
                let ix = xs.iter().position(|v| v == x).expect("distinct values");
                let iy = ys.iter().position(|v| v == y).expect("distinct values");
                let cell = &mut values[iy * xs.len() + ix];
                *cell = Some(match *cell {
                    Some(old) if q.largest => old.max(*z),
                    Some(old) => old.min(*z),
                    None => *z,
                });
            }
            let mut quantity = q.label.to_string();
            if !rest.is_empty() {
                let others: Vec<&str> = rest.iter().map(|(a, _)| a.column()).collect();
                quantity += &format!(
                    ", {} over {}",
                    if q.largest { "largest" } else { "lowest" },
                    others.join(", ")
                );
            }
            let map = HeatMap {
                title: title.to_string(),
                quantity,
                x_label: ax.label().into(),
                y_label: ay.label().into(),
                x: xs.clone(),
                y: ys.clone(),
                values,
            };
            (
                format!("{}-over-{}-{}", q.column, ax.column(), ay.column()),
                map,
            )
        })
        .collect()
}

fn numbers(table: &Table, column: &str) -> Vec<Option<f64>> {
    table.column(column).map_or_else(Vec::new, |cells| {
        cells
            .into_iter()
            .map(|c| match c {
                Cell::Num(x) => *x,
                Cell::Int(i) => Some(*i as f64),
                Cell::Text(_) => None,
            })
            .collect()
    })
}

fn distinct(values: &[Option<f64>]) -> Vec<f64> {
    let mut v: Vec<f64> = values.iter().flatten().copied().collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}
