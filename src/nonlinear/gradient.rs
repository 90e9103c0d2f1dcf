//! The discrete gradient of one bar's strain energy (Gonzalez, J. Nonlinear
//! Sci. 6, 1996; Simo & Tarnow, ZAMP 43, 1992): the stress that makes a step's
//! internal work equal the change of strain energy exactly.
//!
//! The bar's energy per unstretched length is ψ = ½ EA max(λ − 1, 0)², the
//! tension-only law of [`super::Chain`] (λ = l/L₀ the stretch), written in the
//! Green strain E = (λ² − 1)/2. Between the stretches λ₀ and λ₁ of a step's
//! ends, the algorithmic second Piola–Kirchhoff stress resultant is
//! S = (ψ(E₁) − ψ(E₀)) / (E₁ − E₀), and the bar's force on its right node is (S/L₀)·d_mid with d_mid the
//! midpoint of the bar vectors d₀ and d₁. Then force·(d₁ − d₀) =
//! S (l₁² − l₀²)/(2L₀) = L₀ (ψ₁ − ψ₀): the step's work is the energy change.

/// N: the algorithmic stress S between the stretches `stretch0` (λ₀) and
/// `stretch1` (λ₁) of a bar of axial stiffness `ea` (N), and ∂S/∂λ₁.
///
/// Written without the difference quotient where it would cancel: both taut,
/// S = EA (ε₀ + ε₁)/(λ₀ + λ₁) with ε = λ − 1, which is also its limit
/// ψ′(E) = EA ε/λ when λ₀ = λ₁; both slack, S = 0. Across the slack
/// boundary λ₀ ≠ λ₁, so the quotient is well defined (and bounded by EA).
pub fn stress(stretch0: f64, stretch1: f64, ea: f64) -> (f64, f64) {
    let (strain0, strain1) = (stretch0 - 1.0, stretch1 - 1.0);
    match (strain0 > 0.0, strain1 > 0.0) {
        (false, false) => (0.0, 0.0),
        (true, true) => {
            let sum = stretch0 + stretch1;
            (ea * (strain0 + strain1) / sum, 2.0 * ea / (sum * sum))
        }
        _ => {
            let (taut0, taut1) = (strain0.max(0.0), strain1.max(0.0));
            let jump = taut1 * taut1 - taut0 * taut0;
            let gap = stretch1 * stretch1 - stretch0 * stretch0;
            let slope = 2.0 * (taut1 * gap - jump * stretch1) / (gap * gap);
            (ea * jump / gap, ea * slope)
        }
    }
}
