//! The nonlinear chain's statics against the elastic catenary of `gallop
//! static`: the same equilibrium by another path. The exact elastic
//! catenary (Irvine, *Cable Structures*, MIT Press 1981, §2.2) is what
//! `statics::solve` gives; a chain of n straight tension-only bars with the
//! load lumped at its nodes approaches it as h² = (l₀/n)².

use gallop::model::Section;
use gallop::nonlinear::{self, Chain};
use gallop::statics;

const CASE: &str = include_str!("../meshes/single-span-300m.toml");

/// (sag error, horizontal-tension error) of the n-element chain: m at
/// mid-span, and N relative to the catenary's horizontal tension.
fn errors(n: usize) -> (f64, f64) {
    let section = Section::from_toml(CASE, "single span").unwrap();
    let state = statics::solve(&section).unwrap();
    let span = &state.spans[0];
    let chain = Chain::new(span, n, section.conductor.ea);
    let u = nonlinear::equilibrium(&chain).unwrap();
    let mid = chain.position(&u, n / 2);
    let exact = span.point(0.5 * span.catenary.unstretched_length);
    // The horizontal tension component is the same in every bar.
    let (a, b) = (chain.position(&u, 0), chain.position(&u, 1));
    let l = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
    let (t, _) = chain.tension(&u, 0);
    let h = t * (b[0] - a[0]) / l;
    (
        (mid[2] - exact.z).abs(),
        (h - span.catenary.horizontal).abs(),
    )
}

/// Goal: at 100 and 200 elements the chain's mid-span height and horizontal
/// tension match the catenary's within a discretisation error that falls by
/// 4 (h²) when h halves.
#[test]
fn statics_match_the_elastic_catenary_as_h_squared() {
    let (sag_100, h_100) = errors(100);
    let (sag_200, h_200) = errors(200);
    eprintln!("100 elements: sag {sag_100:.3e} m, H {h_100:.3e} N");
    eprintln!("200 elements: sag {sag_200:.3e} m, H {h_200:.3e} N");
    // Measured: 2.37e-4 m and 1.03 N (3.7e-5 of H = 28.02 kN) at 100,
    // 5.93e-5 m and 0.258 N at 200.
    assert!(
        sag_100 < 1e-3 && h_100 < 1e-4 * 28020.0,
        "{sag_100} m, {h_100} N"
    );
    for (coarse, fine) in [(sag_100, sag_200), (h_100, h_200)] {
        let order = (coarse / fine).log2();
        assert!((order - 2.0).abs() < 0.1, "order {order}");
    }
}
