//! sin and cos of the twist in arithmetic that vectorises: the twist path
//! of the aerodynamic load turns every node's relative wind by −ϑ, and the
//! library's `sin_cos` is a scalar call that cost the 3-DOF step 8 % of its
//! time (`benches/README.md`, issue 21). The twist is not small in general,
//! so this is not a small-angle series: the angle is reduced to r ∈
//! [−π/4, π/4] around the nearest multiple k·π/2 (Cody and Waite's split of
//! π/2, exact for |k| < 2²⁰), then sin r and cos r are their Taylor series
//! through r¹⁷ and r¹⁶, whose truncation error at |r| = π/4 (8·10⁻²⁰ and
//! 2·10⁻¹⁸) is far below half an ulp; k mod 4 picks the quadrant. Measured
//! against the library in the tests: within 2 ulp of the larger of the
//! result and 1 over |x| ≤ 100 rad. sin 0 = 0 and cos 0 = 1 exactly, so an
//! untwisted node reads exactly its untwisted wind.

use std::f64::consts::{FRAC_2_PI, FRAC_PI_2};

/// 1.5·2⁵²: adding it rounds a double of magnitude below 2⁵¹ to an
/// integer, which the sum's low bits then hold.
const ROUND: f64 = 6755399441055744.0;

/// π/2 as three parts: the first 32 significant bits of the double π/2
/// (so k times it is exact), the rest of that double, and the double's own
/// rounding error π/2 − `FRAC_PI_2`.
const PIO2_HIGH: f64 = f64::from_bits(FRAC_PI_2.to_bits() & !((1 << 21) - 1));
const PIO2_MIDDLE: f64 = FRAC_PI_2 - PIO2_HIGH;
const PIO2_LOW: f64 = 6.123233995736766e-17;

/// sin r = r + r³ Σ SIN[j] r²ʲ: the Taylor coefficients −1/3!, 1/5!, …, 1/17!.
const SIN: [f64; 8] = [
    -1.0 / 6.0,
    1.0 / 120.0,
    -1.0 / 5040.0,
    1.0 / 362880.0,
    -1.0 / 39916800.0,
    1.0 / 6227020800.0,
    -1.0 / 1307674368000.0,
    1.0 / 355687428096000.0,
];

/// cos r = 1 + r² Σ COS[j] r²ʲ: −1/2!, 1/4!, …, 1/16!.
const COS: [f64; 8] = [
    -0.5,
    1.0 / 24.0,
    -1.0 / 720.0,
    1.0 / 40320.0,
    -1.0 / 3628800.0,
    1.0 / 479001600.0,
    -1.0 / 87178291200.0,
    1.0 / 20922789888000.0,
];

/// Σ c[j] zʲ by Horner's rule.
#[inline(always)]
fn horner(c: &[f64; 8], z: f64) -> f64 {
    c.iter().rev().fold(0.0, |sum, &cj| sum * z + cj)
}

/// (sin x, cos x) for |x| < 2²⁰ rad (a twist of a few turns at most);
/// NaN in, NaN out.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let rounded = x * FRAC_2_PI + ROUND;
    let k = rounded - ROUND;
    let quadrant = rounded.to_bits().wrapping_sub(ROUND.to_bits());
    let r = ((x - k * PIO2_HIGH) - k * PIO2_MIDDLE) - k * PIO2_LOW;
    let z = r * r;
    let sin = r + r * z * horner(&SIN, z);
    let cos = 1.0 + z * horner(&COS, z);
    // x = r + k·π/2: the quadrant k mod 4 swaps and signs the pair.
    let (s, c) = if quadrant & 1 == 0 {
        (sin, cos)
    } else {
        (cos, sin)
    };
    (
        if quadrant & 2 == 0 { s } else { -s },
        if quadrant.wrapping_add(1) & 2 == 0 {
            c
        } else {
            -c
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference: the standard library's correctly rounded-or-nearly sin
    /// and cos (glibc's, within 1 ulp).
    #[test]
    fn sin_cos_matches_the_library_to_two_ulp() {
        let ulp = f64::EPSILON;
        let mut worst = 0.0f64;
        for k in -200_000..=200_000 {
            let x = k as f64 * 5e-4 + 1e-7 * (k as f64).sin();
            let (s, c) = sin_cos(x);
            let (rs, rc) = x.sin_cos();
            for (got, want) in [(s, rs), (c, rc)] {
                worst = worst.max((got - want).abs() / want.abs().max(1.0));
            }
        }
        assert!(worst <= 2.0 * ulp, "worst error {:.2} ulp", worst / ulp);
    }

    #[test]
    fn zero_and_the_quadrant_corners_are_exact() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(-0.0);
        assert!(s == 0.0 && c == 1.0);
        // At the doubles nearest ±π/2 and π the small one of the pair is
        // the double's own offset from the true angle (6.1e-17, 1.2e-16):
        // the third part of π/2 recovers it.
        for x in [FRAC_PI_2, -FRAC_PI_2, std::f64::consts::PI] {
            let ((s, c), (rs, rc)) = (sin_cos(x), x.sin_cos());
            assert!((s - rs).abs() < 1e-30 && (c - rc).abs() < 1e-30, "{x}");
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }
}
