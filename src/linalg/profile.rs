//! LDLᵀ without pivoting of a symmetric matrix stored by its lower profile
//! (envelope): row i keeps columns `first[i] ..= i`. Fill stays inside the
//! profile, so the structure is fixed before the numbers; rows are stored
//! contiguously, so the factorisation and the solves are dot products and
//! axpys on slices. Row i costs O(Σ_j overlap(row i, row j)): a long row
//! over short ones (a span's border over its chain) stays linear.
//!
//! No pivoting: the caller's matrix must be strongly factorisable (SPD, or
//! quasi-definite in any order, Vanderbei 1995); an indefinite matrix that
//! happens to factorise gives its inertia (Sylvester).

use std::ops::Range;
use std::sync::Arc;

/// The symbolic part of a profile: row i keeps columns `first[i] ..= i`,
/// stored at `offset[i]..offset[i + 1]`, its diagonal last.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ProfileShape {
    first: Vec<usize>,
    offset: Vec<usize>,
}

impl ProfileShape {
    /// Row i from column `first[i]`.
    ///
    /// # Panics
    /// If `first[i] > i`.
    pub fn new(first: Vec<usize>) -> Self {
        assert!(first.len() < u32::MAX as usize);
        let mut offset = Vec::with_capacity(first.len() + 1);
        offset.push(0);
        for (i, &f) in first.iter().enumerate() {
            assert!(f <= i, "row {i} starts at column {f}");
            offset.push(offset[i] + i - f + 1);
        }
        Self { first, offset }
    }

    /// Size of the matrix.
    pub fn len(&self) -> usize {
        self.first.len()
    }

    /// Whether the matrix is empty.
    pub fn is_empty(&self) -> bool {
        self.first.is_empty()
    }

    /// Stored entries.
    pub fn entries(&self) -> usize {
        self.offset[self.first.len()]
    }

    /// Position of entry (i, j), j ≤ i inside the profile, in the values.
    pub fn slot(&self, i: usize, j: usize) -> usize {
        debug_assert!(
            self.first[i] <= j && j <= i,
            "({i}, {j}) outside the profile"
        );
        self.offset[i] + j - self.first[i]
    }
}

/// The profile factors L (unit lower) and D, in place of the matrix, on a
/// shared [`ProfileShape`].
#[derive(Debug, Clone)]
pub struct ProfileLdlt {
    shape: Arc<ProfileShape>,
    /// The stride of the chains whose rows are solved as recurrences, one
    /// of [`CHAIN_STRIDES`]; 0: no chains.
    chain_stride: usize,
    values: Vec<f64>,
    /// 1 / D[i] after [`Self::factorize`]: the solve multiplies.
    inverse_pivots: Vec<f64>,
    /// Per row, the part of L the solves use, after [`Self::factorize`].
    solve_rows: Vec<SolveRow>,
    /// The rows in order as runs, after [`Self::factorize`].
    runs: Vec<Run>,
    /// The one entry l_i of every chain row, in row order.
    chain: Vec<f64>,
    /// The entries of every band row in columns i − [`BAND`] .. i, in row
    /// order (zeros where the row has none).
    band: Vec<[f64; BAND]>,
    /// Per chain row, the factor by which the chain's value before the row's
    /// block of [`chain_block`] rows enters the row in the forward
    /// substitution: −l_i in the block's first s rows (s the chain stride),
    /// −l_i times the factor of row i − s after them. Blocks are counted
    /// from the run's first row.
    forward_carry: Vec<f64>,
    /// The same for the backward substitution, whose blocks are counted
    /// from the run's last row down: row i takes the value of row i + s
    /// with −l_(i+s) (the entry of row i + s), and so on up the block.
    backward_carry: Vec<f64>,
    /// Whether the solve records belong to the stored factor.
    solvable: bool,
}

/// The rows of s interleaved chains (the DOF families of a span's
/// interior: two translations, and the twist with torsion) each have one
/// entry, at column i − s: a linear recurrence x_i −= l_i x_(i−s) the
/// solve runs with every chain's last value in registers, without reading
/// a row record. The strides the solve is compiled for.
const CHAIN_STRIDES: [usize; 2] = [2, 3];

/// With three DOFs per node all coupled (the twist with eccentric ice,
/// issue 21), a row inside a span reaches the previous node's DOFs and its
/// own node's earlier ones: at most `BAND` = 2s − 1 columns before the
/// diagonal at the stride s = 3. Such *band rows* are solved from a
/// fixed-width copy of their entries, without a row record or a loop over
/// parts; the term of the row just before is taken last, so that each row
/// waits on one multiply and subtract.
const BAND: usize = 5;
/// The chain stride at which rows are solved as band rows.
const BAND_STRIDE: usize = 3;

/// Consecutive rows of one kind.
#[derive(Debug, Clone)]
struct Run {
    rows: std::ops::Range<usize>,
    kind: RunKind,
}

/// How a run's rows are solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RunKind {
    /// Chain rows, their entries at `chain[at..]`.
    Chain(usize),
    /// Band rows, their entries at `band[at..]`.
    Band(usize),
    /// Rows solved through their [`SolveRow`]s.
    Rows,
}

/// Below this, relative to √|a_ii|, an entry's share |l_ij| √|d_j| of row
/// i of the factor is skipped by the solves (ε²). The fill of a suspension
/// clamp's row along the chain of the next span decays geometrically (by
/// about a quarter per node for the mass matrix), and its tail is far
/// below round-off long before the span ends: skipping it perturbs A by
/// at most len · ε² · g √(a_ii a_kk), where g bounds |l_kj| √|d_j| / √|a_kk|
/// (1 for an SPD matrix; the growth of the factorisation otherwise, as for
/// the shifted matrices of the modal solves), about 10¹⁴ times less than
/// the factorisation's own rounding; and it takes most of those rows'
/// entries out of the solves (`benches/README.md`, issue 4).
const NEGLIGIBLE: f64 = f64::EPSILON * f64::EPSILON;

/// The entries of row i of L that the solves use: at most two runs of
/// columns, outside which its stored entries are exact zeros or negligible
/// ([`NEGLIGIBLE`]). A zero entry next to the diagonal would chain every
/// row to the one before it, where the rows of two uncoupled DOF families
/// (in-plane and out-of-plane chains) can run side by side; a clamp's row
/// is significant at both ends of the span it waits for and negligible in
/// between.
#[derive(Debug, Clone, Copy, Default)]
struct SolveRow {
    parts: [Part; 2],
}

/// Entries of a row in columns `lo..lo + len`, at `values[start..]`. 32-bit
/// fields keep the row records of a long chain in few cache lines.
#[derive(Debug, Clone, Copy, Default)]
struct Part {
    start: u32,
    lo: u32,
    len: u32,
}

impl ProfileLdlt {
    /// Zeros on `shape`. Rows whose significant part is one entry at
    /// `chain_stride` before the diagonal are solved as chains when the
    /// stride is one of [`CHAIN_STRIDES`]; any other stride takes the
    /// general rows.
    pub fn new(shape: Arc<ProfileShape>, chain_stride: Option<usize>) -> Self {
        let n = shape.len();
        Self {
            values: vec![0.0; shape.entries()],
            chain_stride: chain_stride
                .filter(|s| CHAIN_STRIDES.contains(s))
                .unwrap_or(0),
            inverse_pivots: vec![0.0; n],
            solve_rows: vec![SolveRow::default(); n],
            runs: Vec::new(),
            chain: Vec::new(),
            band: Vec::new(),
            forward_carry: Vec::new(),
            backward_carry: Vec::new(),
            solvable: false,
            shape,
        }
    }

    /// Size of the matrix.
    pub fn len(&self) -> usize {
        self.shape.len()
    }

    /// Whether the matrix is empty.
    pub fn is_empty(&self) -> bool {
        self.shape.is_empty()
    }

    /// Position of entry (i, j), j ≤ i inside the profile, in [`Self::values_mut`].
    pub fn slot(&self, i: usize, j: usize) -> usize {
        self.shape.slot(i, j)
    }

    /// The stored lower profile, to be filled before [`Self::factorize`].
    pub fn values_mut(&mut self) -> &mut [f64] {
        &mut self.values
    }

    /// Overwrites the stored matrix with L and D. Returns the number of
    /// negative pivots, or `None` at a zero or non-finite pivot.
    pub fn factorize(&mut self) -> Option<usize> {
        let negative = self.eliminate(true)?;
        self.find_chains();
        self.solvable = true;
        Some(negative)
    }

    /// [`Self::factorize`] for the inertia alone (a Sturm count): the rows'
    /// solve records are not made, and the factor cannot solve until the
    /// next [`Self::factorize`].
    pub fn factorize_inertia(&mut self) -> Option<usize> {
        self.solvable = false;
        self.eliminate(false)
    }

    /// The elimination of [`Self::factorize`], with the solve records of
    /// the rows if `record`.
    fn eliminate(&mut self, record: bool) -> Option<usize> {
        let mut negative = 0;
        let ProfileShape { first, offset } = &*self.shape;
        for i in 0..self.len() {
            let f = first[i];
            let (done, rest) = self.values.split_at_mut(offset[i]);
            let row = &mut rest[..=i - f];
            // t_j = L[i][j] D[j], from the rows above: row j's entries from
            // column max(f, first[j]) to j − 1 end just before its diagonal.
            for j in f..i {
                let end = offset[j + 1] - 1;
                let overlap = j - f.max(first[j]);
                row[j - f] -= ordered_dot(&row[j - f - overlap..j - f], &done[end - overlap..end]);
            }
            let diagonal = row[i - f];
            let mut d = diagonal;
            for (j, t) in (f..i).zip(row.iter_mut()) {
                let l = *t / done[offset[j + 1] - 1];
                d -= *t * l;
                *t = l;
            }
            if d == 0.0 || !d.is_finite() {
                return None;
            }
            negative += usize::from(d < 0.0);
            row[i - f] = d;
            self.inverse_pivots[i] = 1.0 / d;
            if !record {
                continue;
            }
            let negligible = NEGLIGIBLE * diagonal.abs().sqrt();
            let pivot = |j: usize| done[offset[f + j + 1] - 1].abs();
            let significant = |j: usize| row[j].abs() * pivot(j).sqrt() > negligible;
            let parts = significant_parts(i - f, significant).map(|r| {
                let start = offset[i] + r.start;
                assert!(start < u32::MAX as usize, "profile too large");
                Part {
                    start: start as u32,
                    lo: (f + r.start) as u32,
                    len: r.len() as u32,
                }
            });
            self.solve_rows[i] = SolveRow { parts };
        }
        Some(negative)
    }

    /// Splits the rows into runs of chain rows and of other rows, with the
    /// carry factors of the chain rows. Which rows are chains is numeric:
    /// a row whose significant part ([`NEGLIGIBLE`]) is one entry at
    /// the chain stride before the diagonal. One pass over the rows, in
    /// the buffers of the previous factorisation.
    fn find_chains(&mut self) {
        self.runs.clear();
        self.chain.clear();
        self.band.clear();
        for (i, row) in self.solve_rows.iter().enumerate() {
            let [part, rest] = row.parts;
            let is_chain = self.chain_stride > 0
                && rest.len == 0
                && part.len == 1
                && part.lo as usize + self.chain_stride == i;
            let is_band = !is_chain
                && self.chain_stride == BAND_STRIDE
                && i >= BAND
                && rest.len == 0
                && (part.len == 0 || part.lo as usize + BAND >= i);
            let kind = match (is_chain, is_band) {
                (true, _) => RunKind::Chain(self.chain.len()),
                (false, true) => RunKind::Band(self.band.len()),
                (false, false) => RunKind::Rows,
            };
            let same =
                |a: RunKind, b: RunKind| std::mem::discriminant(&a) == std::mem::discriminant(&b);
            match self.runs.last_mut() {
                Some(run) if same(run.kind, kind) => run.rows.end = i + 1,
                _ => self.runs.push(Run {
                    rows: i..i + 1,
                    kind,
                }),
            }
            if is_chain {
                self.chain.push(self.values[part.start as usize]);
            }
            if is_band {
                let mut entries = [0.0; BAND];
                let columns = part.lo as usize..(part.lo + part.len) as usize;
                for (c, &l) in columns.zip(&self.values[part.start as usize..]) {
                    entries[c + BAND - i] = l;
                }
                self.band.push(entries);
            }
        }
        let (stride, block) = (self.chain_stride, chain_block(self.chain_stride));
        self.forward_carry.resize(self.chain.len(), 0.0);
        self.backward_carry.resize(self.chain.len(), 0.0);
        for run in &self.runs {
            let RunKind::Chain(at) = run.kind else {
                continue;
            };
            let len = run.rows.len();
            let l = &self.chain[at..at + len];
            let forward = &mut self.forward_carry[at..at + len];
            for k in 0..len {
                forward[k] = if k % block < stride {
                    -l[k]
                } else {
                    -l[k] * forward[k - stride]
                };
            }
            let backward = &mut self.backward_carry[at..at + len];
            for k in (0..len).rev() {
                backward[k] = if (len - 1 - k) % block < stride {
                    -l[k]
                } else {
                    -l[k] * backward[k + stride]
                };
            }
        }
    }

    /// Overwrites `x` with (L D Lᵀ)⁻¹ x.
    #[inline(always)]
    pub fn solve_in_place(&self, x: &mut [f64]) {
        assert_eq!(x.len(), self.len());
        assert!(self.solvable, "solve with a factor of the inertia alone");
        for run in &self.runs {
            match run.kind {
                RunKind::Chain(at) => self.forward_chain(at, run.rows.clone(), x),
                RunKind::Band(at) => self.forward_band(at, run.rows.clone(), x),
                RunKind::Rows => {
                    for i in run.rows.clone() {
                        let (head, tail) = x.split_at_mut(i);
                        for part in &self.solve_rows[i].parts {
                            tail[0] -= dot(self.entries(part), &head[part.columns()]);
                        }
                    }
                }
            }
        }
        for (x, inverse) in x.iter_mut().zip(&self.inverse_pivots) {
            *x *= inverse;
        }
        for run in self.runs.iter().rev() {
            match run.kind {
                RunKind::Chain(at) => self.backward_chain(at, run.rows.clone(), x),
                RunKind::Band(at) => self.backward_band(at, run.rows.clone(), x),
                RunKind::Rows => {
                    for i in run.rows.clone().rev() {
                        let (head, tail) = x.split_at_mut(i);
                        let xi = tail[0];
                        for part in &self.solve_rows[i].parts {
                            let (l, y) = (self.entries(part), &mut head[part.columns()]);
                            y.iter_mut().zip(l).for_each(|(y, l)| *y -= l * xi);
                        }
                    }
                }
            }
        }
    }

    /// The entries and carry factors (`forward_carry` or `backward_carry`)
    /// of the chain rows `rows` from `at`, and `x` from [`Self::chain_stride`]
    /// rows before them.
    #[inline(always)]
    fn chain_run<'a>(
        &'a self,
        at: usize,
        rows: std::ops::Range<usize>,
        carry: &'a [f64],
        x: &'a mut [f64],
    ) -> (&'a [f64], &'a [f64], &'a mut [f64]) {
        let len = rows.len();
        (
            &self.chain[at..at + len],
            &carry[at..at + len],
            &mut x[rows.start - self.chain_stride..rows.end],
        )
    }

    /// x_i −= l_i x_(i−s) over the chain rows `rows` (s the chain stride).
    #[inline(always)]
    fn forward_chain(&self, at: usize, rows: std::ops::Range<usize>, x: &mut [f64]) {
        let (l, carry, x) = self.chain_run(at, rows, &self.forward_carry, x);
        match self.chain_stride {
            2 => forward_chain::<2, { 4 * 2 }>(l, carry, x),
            _ => forward_chain::<3, { 4 * 3 }>(l, carry, x),
        }
    }

    /// x_(i−s) −= l_i x_i over the chain rows `rows`, last row first.
    #[inline(always)]
    fn backward_chain(&self, at: usize, rows: std::ops::Range<usize>, x: &mut [f64]) {
        let (l, carry, x) = self.chain_run(at, rows, &self.backward_carry, x);
        match self.chain_stride {
            2 => backward_chain::<2, { 4 * 2 }>(l, carry, x),
            _ => backward_chain::<3, { 4 * 3 }>(l, carry, x),
        }
    }

    /// x_i −= Σ_d l_id x_(i−d) over the band rows `rows`, first row first.
    #[inline(always)]
    fn forward_band(&self, at: usize, rows: std::ops::Range<usize>, x: &mut [f64]) {
        let band = &self.band[at..at + rows.len()];
        for (i, l) in rows.zip(band) {
            let before: &[f64; BAND] = x[i - BAND..i].try_into().expect("BAND values");
            // The row just before last: the others do not wait on it.
            let older: f64 = (0..BAND - 1).map(|d| l[d] * before[d]).sum();
            x[i] = (x[i] - older) - l[BAND - 1] * before[BAND - 1];
        }
    }

    /// x_(i−d) −= l_id x_i over the band rows `rows`, last row first.
    #[inline(always)]
    fn backward_band(&self, at: usize, rows: std::ops::Range<usize>, x: &mut [f64]) {
        let band = &self.band[at..at + rows.len()];
        for (i, l) in rows.zip(band).rev() {
            let (head, tail) = x.split_at_mut(i);
            let xi = tail[0];
            let before: &mut [f64; BAND] = (&mut head[i - BAND..]).try_into().expect("BAND values");
            // The row just before first: the next row waits on it.
            before[BAND - 1] -= l[BAND - 1] * xi;
            for d in 0..BAND - 1 {
                before[d] -= l[d] * xi;
            }
        }
    }

    /// The entries of L of a part of a row.
    #[inline(always)]
    fn entries(&self, part: &Part) -> &[f64] {
        let start = part.start as usize;
        &self.values[start..start + part.len as usize]
    }
}

/// Rows per block of the chain substitutions for chains of stride `s`:
/// four rows of each of the s interleaved chains. Within a block each
/// chain is first solved as if its value before the block were zero (the
/// local solution x₀); that value y then enters every row at once,
/// x = x₀ + carry · y. Only the last
/// step carries a block's result to the next, so each chain waits on one
/// multiply-add per four of its rows instead of one per row, and the local
/// solutions of successive blocks overlap (`benches/README.md`, issue 4).
fn chain_block(s: usize) -> usize {
    4 * s
}

/// x_i −= l_i x_(i−S) over chain rows with entries `l` and carry factors
/// `carry`, `x` starting S rows before them: in blocks of B rows from the
/// first (local solution, then the carry of the S values before).
#[inline(always)]
fn forward_chain<const S: usize, const B: usize>(l: &[f64], carry: &[f64], x: &mut [f64]) {
    let mut before: [f64; S] = x[..S].try_into().expect("S values");
    let mut blocks = x[S..].chunks_exact_mut(B);
    let (lb, cb) = (l.chunks_exact(B), carry.chunks_exact(B));
    let l_rest = lb.remainder();
    for ((x, l), c) in (&mut blocks).zip(lb).zip(cb) {
        // In a local array, so that the block stays in registers.
        let mut s: [f64; B] = x.try_into().expect("a block");
        for k in S..B {
            s[k] -= l[k] * s[k - S];
        }
        for k in 0..B {
            s[k] += c[k] * before[k % S];
        }
        x.copy_from_slice(&s);
        before = s[B - S..].try_into().expect("S values");
    }
    let rest = blocks.into_remainder();
    for (k, (xi, l)) in rest.iter_mut().zip(l_rest).enumerate() {
        *xi -= l * before[k % S];
        before[k % S] = *xi;
    }
}

/// x_(i−S) −= l_i x_i over chain rows with entries `l` and carry factors
/// `carry`, `x` starting S rows before them: last row first, in blocks of
/// B rows from the last.
#[inline(always)]
fn backward_chain<const S: usize, const B: usize>(l: &[f64], carry: &[f64], x: &mut [f64]) {
    let len = l.len();
    let mut after: [f64; S] = x[len..len + S].try_into().expect("S values");
    let mut blocks = x[..len].rchunks_exact_mut(B);
    let (lb, cb) = (l.rchunks_exact(B), carry.rchunks_exact(B));
    let l_rest = lb.remainder();
    for ((x, l), c) in (&mut blocks).zip(lb).zip(cb) {
        let mut s: [f64; B] = x.try_into().expect("a block");
        for k in (0..B - S).rev() {
            s[k] -= l[k] * s[k + S];
        }
        for k in 0..B {
            s[k] += c[k] * after[k % S];
        }
        x.copy_from_slice(&s);
        after = s[..S].try_into().expect("S values");
    }
    // The rows below the whole blocks: row k takes x[k + S], which is
    // `after[j]` for k + S = rest.len() + j, and then row k − S's turn,
    // where row k leaves its own value: j cycles modulo S.
    let rest = blocks.into_remainder();
    let above = rest.len();
    for (k, (xi, l)) in rest.iter_mut().zip(l_rest).enumerate().rev() {
        let j = (k + S - above % S) % S;
        *xi -= l * after[j];
        after[j] = *xi;
    }
}

/// The positions in `0..len` of a row's significant entries (at which
/// `significant` holds) as two runs, from the first to the last of them with
/// the longest run of other entries between taken out, if it is at least
/// [`MIN_GAP`] long; the second run is empty otherwise, and both are if no
/// entry is significant.
fn significant_parts(len: usize, significant: impl Fn(usize) -> bool) -> [Range<usize>; 2] {
    let Some(lo) = (0..len).find(|&j| significant(j)) else {
        return [0..0, 0..0];
    };
    let hi = (0..len).rfind(|&j| significant(j)).map_or(lo, |j| j + 1);
    let (mut gap, mut run) = (hi..hi, None);
    for j in lo..hi {
        match (significant(j), run) {
            (false, None) => run = Some(j),
            (true, Some(from)) => {
                if j - from > gap.len() {
                    gap = from..j;
                }
                run = None;
            }
            _ => {}
        }
    }
    if gap.len() >= MIN_GAP {
        [lo..gap.start, gap.end..hi]
    } else {
        [lo..hi, hi..hi]
    }
}

/// Negligible entries a row's parts skip at least: a shorter gap costs
/// less to multiply than to step over.
const MIN_GAP: usize = 8;

impl Part {
    /// The columns of the entries.
    #[inline(always)]
    fn columns(&self) -> std::ops::Range<usize> {
        self.lo as usize..(self.lo + self.len) as usize
    }
}

/// Σ a_k b_k in index order from −0.0, the sum `Iterator::sum` forms: the
/// factorisation keeps the bits of that sum without its iterator's cost per
/// call (most of its dot products have one or two terms).
#[inline(always)]
fn ordered_dot(a: &[f64], b: &[f64]) -> f64 {
    let b = &b[..a.len()];
    let mut sum = -0.0;
    for k in 0..a.len() {
        sum += a[k] * b[k];
    }
    sum
}

/// Σ aᵢ bᵢ over the common length, in four independent partial sums: a
/// clamp's row spans a whole span, and one running sum would wait on every
/// addition in turn.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut sum = [0.0; 4];
    let (blocks, rest) = (a.chunks_exact(4), b.chunks_exact(4));
    let (a_rest, b_rest) = (blocks.remainder(), rest.remainder());
    for (x, y) in blocks.zip(rest) {
        for k in 0..4 {
            sum[k] += x[k] * y[k];
        }
    }
    let tail: f64 = a_rest.iter().zip(b_rest).map(|(x, y)| x * y).sum();
    (sum[0] + sum[1]) + (sum[2] + sum[3]) + tail
}

#[cfg(test)]
mod tests {
    use super::{ProfileLdlt, ProfileShape, RunKind, BAND, BAND_STRIDE, CHAIN_STRIDES};
    use nalgebra::{DMatrix, DVector};
    use std::sync::Arc;

    /// The profile of `dense` with row i from column `first[i]`, unfactorised,
    /// with chains of `stride`.
    fn profile_of(dense: &DMatrix<f64>, first: Vec<usize>, stride: usize) -> ProfileLdlt {
        let shape = Arc::new(ProfileShape::new(first.clone()));
        let mut p = ProfileLdlt::new(shape, Some(stride));
        for (i, &f) in first.iter().enumerate() {
            for j in f..=i {
                let s = p.slot(i, j);
                p.values_mut()[s] = dense[(i, j)];
            }
        }
        p
    }

    /// max |A x − b| for the solve of `b` with the factorised `p` of A.
    fn residual(p: &ProfileLdlt, dense: &DMatrix<f64>, b: &[f64]) -> f64 {
        let mut x = b.to_vec();
        p.solve_in_place(&mut x);
        (dense * DVector::from_column_slice(&x) - DVector::from_column_slice(b)).amax()
    }

    #[test]
    fn an_indefinite_arrow_matrix_solves_and_counts_its_negative_pivots() {
        // Tridiagonal 2 on the diagonal, -1 beside it, and a last row over
        // every column with diagonal -3: eigenvalues of both signs.
        let n = 6;
        let dense = DMatrix::from_fn(n, n, |i, j| match (i, j) {
            (5, 5) => -3.0,
            (5, _) | (_, 5) => 0.5,
            _ if i == j => 2.0,
            _ if i.abs_diff(j) == 1 => -1.0,
            _ => 0.0,
        });
        let first: Vec<usize> = (0..n)
            .map(|i| if i == 5 { 0 } else { i.saturating_sub(1) })
            .collect();
        let mut inertia_only = profile_of(&dense, first.clone(), 2);
        let mut p = profile_of(&dense, first, 2);
        let negative = p.factorize().unwrap();
        assert_eq!(inertia_only.factorize_inertia(), Some(negative));
        let eig = dense.clone().symmetric_eigen();
        assert_eq!(
            negative,
            eig.eigenvalues.iter().filter(|&&e| e < 0.0).count()
        );
        let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let r = residual(&p, &dense, &b);
        assert!(r < 1e-13, "residual {r}");
    }

    #[test]
    fn interleaved_chains_solve_as_chain_runs() {
        // s interleaved tridiagonal chains (DOF i couples to i ± s only: two
        // translations per node, or three DOFs with the twist) and a last
        // row over every column: the chain rows take the register
        // recurrence, in blocks of 4s and the rest one by one, the last row
        // its row record. Chains of 2 to 27 rows cover no block, one and
        // more, with every remainder.
        for stride in CHAIN_STRIDES {
            for n in 5..31 {
                let arrow = n - 1;
                let dense = DMatrix::from_fn(n, n, |i, j| match (i, j) {
                    _ if i == arrow && j == arrow => 30.0,
                    _ if i == arrow || j == arrow => 0.25 + 0.1 * ((i + j) % 7) as f64,
                    _ if i == j => 4.0 + 0.1 * (i % 5) as f64,
                    _ if i.abs_diff(j) == stride => -1.0 - 0.05 * ((i + j) % 9) as f64,
                    _ => 0.0,
                });
                let first: Vec<usize> = (0..n)
                    .map(|i| {
                        if i == arrow {
                            0
                        } else {
                            i.saturating_sub(stride)
                        }
                    })
                    .collect();
                let mut p = profile_of(&dense, first.clone(), stride);
                assert_eq!(p.factorize(), Some(0));
                let rows = arrow.saturating_sub(stride);
                assert_eq!(p.chain.len(), rows, "rows {stride}..{arrow} are chain rows");
                let b: Vec<f64> = (0..n).map(|i| (1.0 + i as f64).sin()).collect();
                let r = residual(&p, &dense, &b);
                assert!(r < 1e-14, "stride {stride}, n = {n}: residual {r}");
                // A stride the solve is not compiled for takes the general rows.
                let mut general = profile_of(&dense, first, 4);
                assert_eq!(general.factorize(), Some(0));
                assert!(general.chain.is_empty(), "no chain rows at stride 4");
                let r = residual(&general, &dense, &b);
                assert!(r < 1e-14, "n = {n}, general rows: residual {r}");
            }
        }
    }

    #[test]
    fn a_clamp_row_skips_its_negligible_fill_and_still_solves_to_round_off() {
        // Two interleaved chains of 100 nodes (DOFs 0..200) and a last row,
        // like a clamp eliminated after its span, coupled to both ends of
        // the chains. Its fill decays by 2 − √3 per node away from the
        // first node: below ε² after about 55 nodes, so the solves skip a
        // gap between the two ends. With −1.99 off the diagonal the fill
        // decays by 0.905 per node, and every entry is kept.
        let n = 201;
        let arrow = n - 1;
        let matrix = |off: f64| {
            DMatrix::from_fn(n, n, |i, j| match (i.min(j), i.max(j)) {
                (a, b) if a == b && b == arrow => 50.0,
                (a, b) if a == b => 4.0,
                (a, b) if b == arrow && (a < 2 || a >= arrow - 2) => 0.7,
                (a, b) if b - a == 2 && b < arrow => off,
                _ => 0.0,
            })
        };
        for (off, skips) in [(-1.0, true), (-1.99, false)] {
            let dense = matrix(off);
            let first: Vec<usize> = (0..n)
                .map(|i| if i == arrow { 0 } else { i.saturating_sub(2) })
                .collect();
            let mut p = profile_of(&dense, first, 2);
            assert_eq!(p.factorize(), Some(0));
            let [head, tail] = p.solve_rows[arrow].parts;
            let kept = (head.len + tail.len) as usize;
            if skips {
                assert_eq!(head.lo, 0, "the significant fill starts at the first node");
                assert_eq!((tail.lo + tail.len) as usize, arrow, "and ends at the last");
                assert!(kept < 140, "{kept} of {arrow} entries kept");
            } else {
                assert_eq!(kept, arrow, "slow decay: every entry is significant");
            }
            let b: Vec<f64> = (0..n).map(|i| (0.3 + i as f64).cos()).collect();
            let r = residual(&p, &dense, &b);
            assert!(r < 1e-14, "off {off}: residual {r}");
        }
    }

    #[test]
    fn coupled_node_blocks_solve_as_band_runs() {
        // Three DOFs per node, each coupled with every DOF of its own and
        // the neighbouring nodes (the twist's first moment with eccentric
        // ice), diagonally dominant, and a last row over every column: the
        // rows from BAND on are band rows, the last its row record.
        for nodes in [3, 4, 9, 40] {
            let n = 3 * nodes + 1;
            let arrow = n - 1;
            let dense = DMatrix::from_fn(n, n, |i, j| match (i.min(j), i.max(j)) {
                (a, b) if a == b && b == arrow => 60.0,
                (_, b) if b == arrow => 0.2 + 0.05 * ((i + j) % 3) as f64,
                (a, b) if a == b => 9.0 + 0.1 * (a % 4) as f64,
                (a, b) if (a / 3).abs_diff(b / 3) <= 1 => -0.6 - 0.07 * ((a * b) % 5) as f64,
                _ => 0.0,
            });
            let first: Vec<usize> = (0..n)
                .map(|i| {
                    if i == arrow {
                        0
                    } else {
                        (i / 3).saturating_sub(1) * 3
                    }
                })
                .collect();
            let mut p = profile_of(&dense, first, BAND_STRIDE);
            assert_eq!(p.factorize(), Some(0));
            let band_rows: usize = (p.runs.iter())
                .filter(|r| matches!(r.kind, RunKind::Band(_)))
                .map(|r| r.rows.len())
                .sum();
            assert_eq!(band_rows, arrow - BAND, "{nodes} nodes");
            let b: Vec<f64> = (0..n).map(|i| (0.4 + i as f64).sin()).collect();
            let r = residual(&p, &dense, &b);
            assert!(r < 1e-14, "{nodes} nodes: residual {r}");
        }
    }
}
