//! Structural damping of the linear model,
//!
//! C = α M + β (K_sparse + U Uᵀ) + W Wᵀ,  W = M Φ diag(√c),
//!
//! Φ (n × N) the lowest N modes, M-orthonormal. Every term is classical
//! (it maps each mode φ_j of K φ = ω² M φ onto M φ_j), so C is diagonal in
//! the modes and mode j decays at ζ_j = φ_jᵀ C φ_j / (2 ω_j) exactly:
//!
//! - [`Damping::modal`] (the default, `model = "modal"`): α = 0,
//!   β = 2ζ/ω_N and c_j = 2ζω_j − βω_j² ≥ 0 for j ≤ N, so ζ_j = ζ for every
//!   one of the lowest N modes and ζ_j = ζ ω_j / ω_N above them (growing
//!   with the frequency like a stiffness-proportional damping, so that the
//!   fastest modes stay damped; the RK4 limit is that of β K). β multiplies
//!   the whole of K, the span terms U Uᵀ included: an in-plane symmetric
//!   mode, whose stretching is in U Uᵀ, gets the same βω² as any other.
//!   With a ratio per mode (the torsional modes' `damping.torsion_ratio`),
//!   β = min_j 2ζ_j/ω_j, so that no c_j is negative.
//! - [`Damping::rayleigh`] (`model = "rayleigh"`): α, β matched at two
//!   frequencies, ζ(ω) = α/(2ω) + βω/2 for every mode, no W.
//!
//! Units: α 1/s, β s, c 1/s, W in kg·(1/s)^½ per kg^½ (C in N·s/m). C is
//! kept as its parts (the sparse αM + βK_sparse on the pattern of M and K,
//! the scalar β on U Uᵀ, the dense n × N block W): never an n × n matrix.

use super::LinearModel;
use crate::linalg::{shared_pattern_quadratics, symmetric_mul};
use faer::linalg::matmul::matmul;
use faer::{Accum, ColRef, Mat, MatRef, Par};

/// The Rayleigh part C = α M + β K (K = K_sparse + U Uᵀ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rayleigh {
    /// 1/s.
    pub alpha: f64,
    /// s.
    pub beta: f64,
}

impl Rayleigh {
    /// No damping.
    pub const ZERO: Self = Self {
        alpha: 0.0,
        beta: 0.0,
    };

    /// The coefficients that give damping ratio `ratio` at the two circular
    /// frequencies `omega_a` ≤ `omega_b` (rad/s): a mode of frequency ω
    /// gets ζ(ω) = α/(2ω) + βω/2, below `ratio` between the anchors and
    /// above it outside.
    ///
    /// # Panics
    /// If a frequency is not positive and finite or `omega_b < omega_a`.
    pub fn matched(ratio: f64, omega_a: f64, omega_b: f64) -> Self {
        assert!(omega_a > 0.0 && omega_a.is_finite() && omega_b >= omega_a && omega_b.is_finite());
        let s = omega_a + omega_b;
        Self {
            alpha: 2.0 * ratio * omega_a * omega_b / s,
            beta: 2.0 * ratio / s,
        }
    }

    /// Damping ratio this gives a mode of circular frequency `omega` (rad/s).
    pub fn ratio_at(&self, omega: f64) -> f64 {
        0.5 * (self.alpha / omega + self.beta * omega)
    }
}

/// The modal term W Wᵀ = M Φ diag(c) Φᵀ M on the lowest modes.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTerm {
    /// n × r, the M-orthonormal shapes Φ of the corrected modes.
    pub shapes: Mat<f64>,
    /// 1/s, c_j per shape.
    pub coefficients: Vec<f64>,
    /// n × r, W = M Φ diag(√c).
    pub factor: Mat<f64>,
}

/// The structural damping of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Damping {
    pub rayleigh: Rayleigh,
    /// N, the modes damped at the ratio by [`Self::modal`] (0 for Rayleigh).
    pub modes: usize,
    /// `None` without a modal term (Rayleigh, or no damping).
    pub modal: Option<ModalTerm>,
}

impl Default for Damping {
    fn default() -> Self {
        Self::rayleigh(Rayleigh::ZERO)
    }
}

impl Damping {
    /// C = α M + β K.
    pub fn rayleigh(rayleigh: Rayleigh) -> Self {
        Self {
            rayleigh,
            modes: 0,
            modal: None,
        }
    }

    /// Ratio `ratios[j]` on each of the `omegas.len()` modes `shapes`
    /// (n × N at least, M-orthonormal on `model`, ascending circular
    /// frequencies `omegas` in rad/s), β ω/2 above them (module
    /// documentation). β = min_j 2ζ_j/ω_j keeps every c_j ≥ 0: with one
    /// ratio ζ it is 2ζ/ω_N, and the modes above get ζ ω/ω_N.
    ///
    /// # Panics
    /// If `omegas` is empty, not ascending or not positive, `ratios` is not
    /// as long, or `shapes` has fewer columns.
    pub fn modal(
        model: &LinearModel,
        shapes: MatRef<'_, f64>,
        omegas: &[f64],
        ratios: &[f64],
    ) -> Self {
        let count = omegas.len();
        assert!(count >= 1 && shapes.ncols() >= count && ratios.len() == count);
        assert!(omegas[0] > 0.0 && omegas.windows(2).all(|w| w[0] <= w[1]));
        let beta = (0..count)
            .map(|j| 2.0 * ratios[j] / omegas[j])
            .fold(f64::INFINITY, f64::min);
        let rayleigh = Rayleigh { alpha: 0.0, beta };
        let correction = |j: usize| 2.0 * ratios[j] * omegas[j] - beta * omegas[j] * omegas[j];
        // The N-th mode needs no correction (c_N = 0), nor any of its copies.
        let kept: Vec<usize> = (0..count).filter(|&j| correction(j) > 0.0).collect();
        if kept.is_empty() {
            return Self {
                modes: count,
                ..Self::rayleigh(rayleigh)
            };
        }
        let n = shapes.nrows();
        let mut phi = Mat::<f64>::zeros(n, kept.len());
        for (k, &j) in kept.iter().enumerate() {
            phi.col_mut(k).copy_from(shapes.col(j));
        }
        let coefficients: Vec<f64> = kept.iter().map(|&j| correction(j)).collect();
        let mut factor = Mat::<f64>::zeros(n, kept.len());
        for (k, c) in coefficients.iter().enumerate() {
            let shape = phi.col(k).try_as_col_major().expect("contiguous columns");
            let out = factor.col_mut(k).try_as_col_major_mut();
            let out = out.expect("contiguous columns").as_slice_mut();
            symmetric_mul(model.mass.as_ref(), shape.as_slice(), out);
            out.iter_mut().for_each(|x| *x *= c.sqrt());
        }
        Self {
            rayleigh,
            modes: count,
            modal: Some(ModalTerm {
                shapes: phi,
                coefficients,
                factor,
            }),
        }
    }

    /// Rank of the modal term (0 without one).
    pub fn modal_rank(&self) -> usize {
        self.modal.as_ref().map_or(0, |m| m.coefficients.len())
    }

    /// φᵀ C φ / (2 ω φᵀ M φ) for a shape `phi` of circular frequency
    /// `omega` (rad/s) on `model`: the damping ratio of a mode.
    pub fn ratio_of(&self, model: &LinearModel, phi: ColRef<'_, f64>, omega: f64) -> f64 {
        let x = phi
            .try_as_col_major()
            .expect("a mode shape is a contiguous column")
            .as_slice();
        // M and K are stored on the model's pattern: one pass for both.
        let pattern = model.pattern.symbolic();
        let values = [model.mass.val(), model.stiffness.val()];
        let [mass, stiffness] =
            shared_pattern_quadratics(pattern.col_ptr(), pattern.row_idx(), values, x);
        let stiffness = stiffness + model.lowrank.tr_mul_dense(phi.as_mat()).squared_norm_l2();
        let modal = self.modal.as_ref().map_or(0.0, |m| {
            // One thread: faer's default would start a thread pool for
            // this small product (each entry is the same dot product).
            let mut product = Mat::<f64>::zeros(m.factor.ncols(), 1);
            let factor = m.factor.transpose();
            matmul(
                product.as_mut(),
                Accum::Replace,
                factor,
                phi.as_mat(),
                1.0,
                Par::Seq,
            );
            product.squared_norm_l2()
        });
        let Rayleigh { alpha, beta } = self.rayleigh;
        (alpha * mass + beta * stiffness + modal) / (2.0 * omega * mass)
    }
}

#[cfg(test)]
mod tests {
    use super::Rayleigh;

    #[test]
    fn rayleigh_matches_the_ratio_at_both_anchors_and_less_between() {
        let r = Rayleigh::matched(0.005, 0.8, 4.0);
        assert!((r.ratio_at(0.8) - 0.005).abs() < 1e-15);
        assert!((r.ratio_at(4.0) - 0.005).abs() < 1e-15);
        assert!(r.ratio_at(2.0) < 0.005 && r.ratio_at(8.0) > 0.005);
        let single = Rayleigh::matched(0.02, 3.0, 3.0);
        assert!((single.ratio_at(3.0) - 0.02).abs() < 1e-15);
    }
}
