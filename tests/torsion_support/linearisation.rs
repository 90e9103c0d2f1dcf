//! The check shared by the twist loads' linearisation tests: the central
//! difference (f(x + εd) − f(x − εd)) / 2ε of a load along a smooth
//! direction d, against −(C_a or K_a) d from its velocity and displacement
//! Jacobians.

use gallop::assemble::LinearModel;
use gallop::load::Forcing;
use gallop::mesh::DofKind;
use gallop::stability::{forcing_damping, forcing_stiffness};

/// Per Jacobian (`"velocity"`, then `"displacement"`), the largest error and
/// the largest term of J d, on the translation rows and on the twist rows:
/// `[(name, [(error, scale) on translations, (error, scale) on twists])]`.
pub fn errors(model: &LinearModel, load: &mut dyn Forcing) -> [(&'static str, [(f64, f64); 2]); 2] {
    let n = model.dof_count();
    let zero = vec![0.0; n];
    let direction: Vec<f64> = (0..n).map(|i| 0.01 * (0.37 * i as f64).sin()).collect();
    let scaled = |e: f64| direction.iter().map(|x| e * x).collect::<Vec<_>>();
    let eps = 1e-4;
    let (mut plus, mut minus) = (vec![0.0; n], vec![0.0; n]);
    let matrices = [
        ("velocity", forcing_damping(model, load), false),
        (
            "displacement",
            forcing_stiffness(model, load).expect("K_a with the twist"),
            true,
        ),
    ];
    matrices.map(|(name, matrix, moves_q)| {
        let (p, m) = (scaled(eps), scaled(-eps));
        if moves_q {
            load.force(0.0, &p, &zero, &mut plus);
            load.force(0.0, &m, &zero, &mut minus);
        } else {
            load.force(0.0, &zero, &p, &mut plus);
            load.force(0.0, &zero, &m, &mut minus);
        }
        let dense = matrix.to_dense();
        let mut worst = [(0.0f64, 0.0f64); 2];
        for i in 0..n {
            let linear: f64 = -(0..n).map(|j| dense[(i, j)] * direction[j]).sum::<f64>();
            let difference = (plus[i] - minus[i]) / (2.0 * eps);
            let rows = &mut worst[usize::from(model.mesh.dofs.kind(i) == DofKind::Twist)];
            rows.0 = rows.0.max((difference - linear).abs());
            rows.1 = rows.1.max(linear.abs());
        }
        (name, worst)
    })
}

/// Whether the load at rest is zero on every twist DOF (its mean removed).
pub fn zero_twist_load_at_rest(model: &LinearModel, load: &mut dyn Forcing) -> bool {
    let n = model.dof_count();
    let zero = vec![0.0; n];
    let mut f = vec![0.0; n];
    load.force(0.0, &zero, &zero, &mut f);
    (0..n)
        .filter(|&i| model.mesh.dofs.kind(i) == DofKind::Twist)
        .all(|i| f[i] == 0.0)
}
