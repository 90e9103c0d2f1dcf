//! The frequency equation of a taut string (length l, tension H, mass m per
//! length) carrying at a fraction a of its length a point mass μ m l and a
//! spring κ H / l to ground: with ξ = k l and ω = k √(H/m), the free
//! vibrations satisfy cot(ξa) + cot(ξ(1 − a)) = μξ − κ/ξ (the slope jump at
//! the point balances its inertia and its spring; Rayleigh, *Theory of
//! Sound* §135, for the mass). Solved by bisection between the poles.

use std::f64::consts::PI;

/// The lowest `count` roots ξ of cot(ξ a) + cot(ξ (1 − a)) = μ ξ − κ/ξ,
/// `a` a fraction of the length; a pole of both cotangents (sin ξa =
/// sin ξb = 0, a mode with a node at the point) is a root too.
pub fn roots(mu: f64, kappa: f64, a: f64, count: usize) -> Vec<f64> {
    let b = 1.0 - a;
    let f = |x: f64| 1.0 / (x * a).tan() + 1.0 / (x * b).tan() - mu * x + kappa / x;
    let mut poles: Vec<f64> = (1..=2 * count)
        .flat_map(|n| [n as f64 * PI / a, n as f64 * PI / b])
        .collect();
    poles.sort_by(f64::total_cmp);
    poles.dedup_by(|p, q| (*p - *q).abs() < 1e-9 * *q);
    let mut found = Vec::new();
    let mut low = 0.0;
    for &pole in &poles {
        let (mut x0, mut x1) = (low + 1e-12 * pole, pole * (1.0 - 1e-12));
        for _ in 0..200 {
            let mid = 0.5 * (x0 + x1);
            if f(mid) > 0.0 {
                x0 = mid;
            } else {
                x1 = mid;
            }
        }
        found.push(0.5 * (x0 + x1));
        let whole = |x: f64| (x / PI - (x / PI).round()).abs() < 1e-9;
        if whole(pole * a) && whole(pole * b) {
            found.push(pole);
        }
        low = pole;
    }
    found.sort_by(f64::total_cmp);
    found.truncate(count);
    found
}
