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
