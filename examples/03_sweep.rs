//! # Example 03: a parametric sweep from the library
//!
//! Run: `cargo run --release --example 03_sweep`
//!
//! What it shows: what `gallop sweep` does, through the library. The shipped
//! three-span section (shortened to 30 elements per span and 60 s of
//! Newmark steps) over a grid of wind speeds and ice angles, each case an
//! independent run on a rayon pool of 1 and then 2 threads: the two tables
//! are the same to the last bit; after 60 s the mid-span amplitude grows
//! with the wind at θ = 0° and the initial perturbation decays at 30°; the
//! table is written as CSV and the heat maps drawn (into the system's temp
//! folder). Builds on example 02 (growth of the orbit) and on the sweep
//! module (`docs/sweeps.md`).

use gallop::output::plot::heat_map;
use gallop::sweep::{heat_maps, Analysis, Axis, Cell, Grid, Shard, Sweep};
use std::sync::atomic::AtomicBool;

fn main() -> Result<(), gallop::Error> {
    let case = std::path::Path::new("meshes/three-span-section.toml");
    let mut section = gallop::model::Section::from_file(case)?;
    let title = section.title.clone();
    section.elements_per_span = 30;
    if let Some(solver) = section.solver.as_mut() {
        solver.duration = 60.0;
    }
    let grid = Grid::new(vec![
        (Axis::WindSpeed, vec![4.0, 8.0, 12.0, 16.0]),
        (Axis::IceAngle, vec![0.0, 15.0, 30.0]),
    ]);
    let sweep = Sweep::new(
        section,
        grid,
        Analysis::Run,
        "meshes/three-span-section.toml",
    )?;
    // Each case on one thread: the rows do not depend on the pool.
    faer::set_global_parallelism(faer::Par::Seq);
    let stop = AtomicBool::new(false);
    let mut tables = Vec::new();
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(gallop::error::OutputError::from)?;
        let start = std::time::Instant::now();
        let table = pool.install(|| sweep.run(Shard::ALL, || {}, &stop));
        println!(
            "{} cases on {threads} thread(s) in {:.2} s",
            table.rows.len(),
            start.elapsed().as_secs_f64()
        );
        tables.push(table);
    }
    assert_eq!(
        tables[0], tables[1],
        "the table depends on the thread count"
    );
    let table = &tables[1];
    let value = |row: &[Cell], name: &str| {
        let j = table
            .columns
            .iter()
            .position(|c| c == name)
            .expect("column");
        match &row[j] {
            Cell::Num(Some(x)) => format!("{x:.3}"),
            Cell::Text(s) => s.clone(),
            _ => "-".into(),
        }
    };
    println!(
        "{:>6} {:>7} {:>10} {:>9}",
        "U m/s", "theta", "vert p-p", "state"
    );
    for row in &table.rows {
        println!(
            "{:>6} {:>7} {:>10} {:>9}",
            value(row, "wind_speed_m_s"),
            value(row, "ice_angle_deg"),
            value(row, "vertical_peak_to_peak_m"),
            value(row, "state")
        );
    }
    let dir = std::env::temp_dir().join("gallop-example-03");
    std::fs::create_dir_all(&dir).map_err(|source| gallop::error::OutputError::Io {
        path: dir.clone(),
        action: "create",
        source,
    })?;
    table.write(&dir.join("sweep.csv"))?;
    for (stem, map) in heat_maps(table, &title) {
        let path = dir.join(format!("{stem}.png"));
        heat_map(&path, &map)?;
        println!("wrote {}", path.display());
    }
    Ok(())
}
