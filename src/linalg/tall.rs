//! Products of a tall basis (n × m, n in the thousands) with a few columns
//! (n × k, k the Lanczos block): Aᵀ W and W − A C. A general matrix product
//! packs the whole of A into its own layout on every call, which for k = 2
//! costs more than the arithmetic; these read each column of A once, in
//! place, for all k columns of W together.

use super::wide;
use faer::reborrow::*;
use faer::{ColRef, MatMut, MatRef};

/// Lanes of the partial sums: 8 independent accumulators, which the
/// compiler keeps in two AVX2 (four SSE2) registers without reordering any
/// addition, so every build computes the same bits.
const LANES: usize = 8;

/// Rows per pass of [`sub_mul`]: a block of every column of W (k · 2 KiB)
/// stays in the L1 cache while the columns of A stream past it.
const ROW_BLOCK: usize = 256;

/// The contiguous storage of a column.
fn slice(col: ColRef<'_, f64>) -> &[f64] {
    col.try_as_col_major()
        .expect("faer stores matrix columns contiguously")
        .as_slice()
}

/// out = Aᵀ W (m × k).
///
/// # Panics
/// If the shapes do not match.
pub fn transpose_mul(a: MatRef<'_, f64>, w: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
    assert!(a.nrows() == w.nrows() && out.nrows() == a.ncols() && out.ncols() == w.ncols());
    let k = w.ncols();
    wide(
        #[inline(always)]
        || {
            for i in 0..a.ncols() {
                let ai = slice(a.col(i));
                for c in (0..k).step_by(2) {
                    let x = slice(w.col(c));
                    let y = slice(w.col((c + 1).min(k - 1)));
                    let [dx, dy] = dot2(ai, x, y);
                    out[(i, c)] = dx;
                    if c + 1 < k {
                        out[(i, c + 1)] = dy;
                    }
                }
            }
        },
    );
}

/// W −= A C (A n × m, C m × k).
///
/// # Panics
/// If the shapes do not match.
pub fn sub_mul(mut w: MatMut<'_, f64>, a: MatRef<'_, f64>, c: MatRef<'_, f64>) {
    assert!(a.nrows() == w.nrows() && c.nrows() == a.ncols() && c.ncols() == w.ncols());
    let (n, m) = (w.nrows(), a.ncols());
    wide(
        #[inline(always)]
        || {
            for start in (0..n).step_by(ROW_BLOCK) {
                let len = ROW_BLOCK.min(n - start);
                let rows = |i: usize| &slice(a.col(i))[start..start + len];
                for j in 0..w.ncols() {
                    let wj = w
                        .rb_mut()
                        .col_mut(j)
                        .subrows_mut(start, len)
                        .try_as_col_major_mut()
                        .expect("faer stores matrix columns contiguously")
                        .as_slice_mut();
                    // Four columns of A per pass: W's block is loaded and
                    // stored once for four products.
                    let mut i = 0;
                    while i + 4 <= m {
                        let f = [c[(i, j)], c[(i + 1, j)], c[(i + 2, j)], c[(i + 3, j)]];
                        let (a0, a1, a2, a3) = (rows(i), rows(i + 1), rows(i + 2), rows(i + 3));
                        for r in 0..len {
                            wj[r] -= (f[0] * a0[r] + f[1] * a1[r]) + (f[2] * a2[r] + f[3] * a3[r]);
                        }
                        i += 4;
                    }
                    for i in i..m {
                        let (f, ai) = (c[(i, j)], rows(i));
                        for (x, y) in wj.iter_mut().zip(ai) {
                            *x -= f * y;
                        }
                    }
                }
            }
        },
    );
}

/// aᵀb, in [`LANES`] partial sums added in a fixed order.
pub fn dot(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    wide(
        #[inline(always)]
        || {
            let mut s = [0.0; LANES];
            let whole = a.len() - a.len() % LANES;
            for (ac, bc) in a[..whole]
                .chunks_exact(LANES)
                .zip(b[..whole].chunks_exact(LANES))
            {
                for l in 0..LANES {
                    s[l] += ac[l] * bc[l];
                }
            }
            for r in whole..a.len() {
                s[r - whole] += a[r] * b[r];
            }
            sum_lanes(s)
        },
    )
}

/// (aᵀx, aᵀy), each in [`LANES`] partial sums added in a fixed order.
#[inline(always)]
fn dot2(a: &[f64], x: &[f64], y: &[f64]) -> [f64; 2] {
    let n = a.len();
    assert!(x.len() == n && y.len() == n);
    let mut sx = [0.0; LANES];
    let mut sy = [0.0; LANES];
    let whole = n - n % LANES;
    for ((ac, xc), yc) in a[..whole]
        .chunks_exact(LANES)
        .zip(x[..whole].chunks_exact(LANES))
        .zip(y[..whole].chunks_exact(LANES))
    {
        for l in 0..LANES {
            sx[l] += ac[l] * xc[l];
            sy[l] += ac[l] * yc[l];
        }
    }
    for r in whole..n {
        sx[r - whole] += a[r] * x[r];
        sy[r - whole] += a[r] * y[r];
    }
    [sum_lanes(sx), sum_lanes(sy)]
}

/// The lanes added pairwise.
#[inline(always)]
fn sum_lanes(s: [f64; LANES]) -> f64 {
    ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7]))
}

#[cfg(test)]
mod tests {
    use super::{sub_mul, transpose_mul};
    use faer::Mat;

    #[test]
    fn both_products_match_faers_general_product() {
        // Odd sizes: a partial lane block, a partial row block, an odd k.
        let (n, m) = (1_003, 7);
        let a = Mat::<f64>::from_fn(n, m, |i, j| ((i * 31 + j * 17) % 97) as f64 / 97.0 - 0.4);
        for k in [1, 2, 3] {
            let w = Mat::<f64>::from_fn(n, k, |i, j| ((i * 7 + j * 5) % 41) as f64 / 41.0 - 0.5);
            let mut out = Mat::<f64>::zeros(m, k);
            transpose_mul(a.as_ref(), w.as_ref(), out.as_mut());
            let expected = a.transpose() * &w;
            assert!((&out - &expected).norm_max() < 1e-12 * expected.norm_max());

            let c = Mat::<f64>::from_fn(m, k, |i, j| (i as f64 - j as f64) * 0.3);
            let mut x = w.clone();
            sub_mul(x.as_mut(), a.as_ref(), c.as_ref());
            let expected = &w - &a * &c;
            assert!((&x - &expected).norm_max() < 1e-12 * expected.norm_max());
        }
        let (a0, w0) = (
            a.col(0).try_as_col_major().unwrap(),
            a.col(1).try_as_col_major().unwrap(),
        );
        let expected: f64 = (0..n).map(|i| a[(i, 0)] * a[(i, 1)]).sum();
        assert!(
            (super::dot(a0.as_slice(), w0.as_slice()) - expected).abs() < 1e-12 * expected.abs()
        );
    }
}
