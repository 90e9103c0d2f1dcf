//! faer's run-time dispatched AVX kernels can return with the upper halves
//! of the vector registers dirty (seen after `self_adjoint_eigen` of a
//! 40 × 40 matrix, faer 0.24, Intel Xeon). This crate is compiled for
//! baseline x86-64 (SSE2), and on such cores every SSE instruction then
//! carries a false dependency on the dirty state: a Newmark step of the
//! one-span bench ran 2.8× slower after `Rk4::new` until the next
//! `vzeroupper`. The hot loops run in [`wide`]: compiled for AVX2 where the
//! CPU has it, which no dirty state slows, and after [`clear_upper_state`]
//! otherwise. With AVX2 the 10-span products C v + K q take 25 % less
//! time than in the baseline's two lanes, the solves 11–13 %, the load 8 %,
//! a whole step 8–10 % (`benches/README.md`); the binary still runs on
//! any x86-64.

/// Clears the upper halves of the vector registers (`vzeroupper`) where the
/// CPU has AVX; a no-op elsewhere. Costs about a cycle.
#[inline]
pub fn clear_upper_state() {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: AVX is present (checked at run time); no value of this
        // SSE-only code lives in the upper halves.
        unsafe { std::arch::x86_64::_mm256_zeroupper() }
    }
}

/// Runs `f` compiled for AVX2 where the CPU has it (four lanes where the
/// baseline has two; the same operations in the same order, so the same
/// results), and as compiled otherwise after [`clear_upper_state`]. `f`
/// must be an `#[inline(always)]` closure, so that it is compiled into the
/// AVX2 copy, loops and all, and so must be what it calls. The copy's
/// VEX-encoded code carries no penalty for a dirty upper state, and the
/// compiler clears it before every call out of the copy.
#[inline(always)]
pub fn wide<R>(f: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        #[target_feature(enable = "avx2")]
        fn avx2<R>(f: impl FnOnce() -> R) -> R {
            f()
        }
        // SAFETY: AVX2 is present (checked at run time).
        return unsafe { avx2(f) };
    }
    clear_upper_state();
    f()
}

#[cfg(test)]
mod tests {
    use super::wide;
    use crate::linalg::packed::PackedProduct;
    use crate::linalg::profile::{ProfileLdlt, ProfileShape};
    use faer::sparse::SymbolicSparseColMat;

    #[test]
    fn the_avx2_copy_computes_the_same_bits_as_the_baseline() {
        // Two interleaved chains of 60 nodes and a clamp-like last row: the
        // packed product (stencil runs) and the profile solve (chain blocks,
        // two-part rows), once through `wide` (the AVX2 copy where the CPU
        // has it) and once as compiled for the baseline.
        let n = 121;
        let last = n - 1;
        let value = |i: usize, j: usize| -> f64 {
            let (a, b) = (i.min(j), i.max(j));
            match b - a {
                0 if b == last => 40.0,
                0 => 4.0 + 0.01 * (a % 7) as f64,
                _ if b == last && (a < 2 || a + 3 > last) => 0.6,
                2 if b != last => -1.0 - 0.02 * (a % 5) as f64,
                _ => 0.0,
            }
        };
        let mut col_ptr = vec![0];
        let mut rows = Vec::new();
        let mut values = Vec::new();
        for j in 0..n {
            for i in 0..n {
                if value(i, j) != 0.0 {
                    rows.push(i);
                    values.push(value(i, j));
                }
            }
            col_ptr.push(rows.len());
        }
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, rows);
        let scaled: Vec<f64> = values.iter().map(|v| 0.3 * v).collect();
        let packed = PackedProduct::new(&pattern, Some(2), [&values, &scaled]);
        let first: Vec<usize> = (0..n)
            .map(|i| if i == last { 0 } else { i.saturating_sub(2) })
            .collect();
        let shape = std::sync::Arc::new(ProfileShape::new(first.clone()));
        let mut profile = ProfileLdlt::new(shape, Some(2));
        for (i, &f) in first.iter().enumerate() {
            for j in f..=i {
                let s = profile.slot(i, j);
                profile.values_mut()[s] = value(i, j);
            }
        }
        assert_eq!(profile.factorize(), Some(0));
        let x: Vec<f64> = (0..n).map(|i| (0.37 * i as f64).sin()).collect();
        let z: Vec<f64> = (0..n).map(|i| (0.11 * i as f64).cos()).collect();
        let baseline = product_then_solve(&packed, &profile, [&x, &z]);
        let dispatched = wide(
            #[inline(always)]
            || product_then_solve(&packed, &profile, [&x, &z]),
        );
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&baseline), bits(&dispatched));
        assert!(baseline.iter().all(|v| v.is_finite() && *v != 0.0));
    }

    /// (L D Lᵀ)⁻¹ (A x + B z), inlined into its caller's compilation.
    #[inline(always)]
    fn product_then_solve(
        packed: &PackedProduct<2>,
        profile: &ProfileLdlt,
        x: [&[f64]; 2],
    ) -> Vec<f64> {
        let mut y = vec![0.0; x[0].len()];
        packed.mul(x, &mut y);
        profile.solve_in_place(&mut y);
        y
    }
}
