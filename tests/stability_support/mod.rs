//! Cases shared by the stability tests: a 300 m level span of ACSR Drake
//! (1.628 kg/m, D = 28.14 mm, EA = 32.8 MN) at 28 kN with 0.5 kg/m of ice of
//! 40 mm aerodynamic diameter, as in `tests/transient_galloping.rs`.

#![allow(dead_code)]

/// kg/m³.
pub const RHO: f64 = 1.25;
/// m, iced aerodynamic diameter.
pub const DIAMETER: f64 = 0.040;

/// The case text: coefficients `aero` given inline, `elements` per span,
/// structural damping ratio `damping`, mean wind `wind` (m/s), ice angle
/// `theta_deg`, and a Newmark solver for transients.
pub fn level_span(aero: &str, elements: usize, damping: f64, wind: f64, duration: f64) -> String {
    format!(
        "title = \"stability test span\"\n\
         [conductor]\ndiameter = 0.02814\nmass_per_length = 1.628\nea = 3.28e7\n\
         [ice]\nmass_per_length = 0.5\ndiameter = {DIAMETER}\nangle_deg = 0.0\n\
         [[support]]\nx = 0.0\nz = 30.0\nkind = \"dead-end\"\n\
         [[support]]\nx = 300.0\nz = 30.0\nkind = \"dead-end\"\n\
         [tension]\nhorizontal = 28020.0\n[mesh]\nelements_per_span = {elements}\n\
         [damping]\nratio = {damping}\n\
         [aero]\n{aero}\n[wind]\nspeed = {wind}\nair_density = {RHO}\n\
         [solver]\nscheme = \"newmark\"\ndt = 0.01\nduration = {duration}\noutput_every = 1\n"
    )
}

/// A table every 5° with C_D = `drag` and C_L = `slope` · sin α: at α = 0,
/// dC_L/dα = `slope`, dC_D/dα = 0, and dC_L/dα + C_D = slope + drag.
pub fn sine_lift(drag: f64, slope: f64) -> String {
    let angles: Vec<f64> = (0..72).map(|k| 5.0 * k as f64).collect();
    let list = |f: &dyn Fn(f64) -> f64| {
        angles
            .iter()
            .map(|a| format!("{:.12}", f(a.to_radians())))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "angle_deg = [{}]\ncd = [{}]\ncl = [{}]",
        list(&|a| a.to_degrees()),
        list(&|_| drag),
        list(&|a| slope * a.sin())
    )
}

/// The 2n eigenvalues of the full first-order system of (M, C, K).
pub fn full_eigenvalues(
    m: &faer::Mat<f64>,
    c: &faer::Mat<f64>,
    k: &faer::Mat<f64>,
) -> Vec<faer::c64> {
    let n = m.nrows();
    use faer::linalg::solvers::Solve;
    let lu = m.partial_piv_lu();
    let minv_k = lu.solve(k);
    let minv_c = lu.solve(c);
    let mut a = faer::Mat::<f64>::zeros(2 * n, 2 * n);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        for j in 0..n {
            a[(n + i, j)] = -minv_k[(i, j)];
            a[(n + i, n + j)] = -minv_c[(i, j)];
        }
    }
    a.eigenvalues().unwrap()
}

/// Least-squares slope of y against x.
pub fn slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}
