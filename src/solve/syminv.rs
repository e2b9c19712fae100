//! The inverse of the complex symmetric cell matrix `B = Sᴴ·Â·S` by a pivoted `L·D·Lᵀ`
//! factorisation (method.md §3, "Symmetric factorisation").
//!
//! `B` is complex symmetric (`Bᵀ = B`, not Hermitian: see [`super::cellmat`]), so its inverse
//! `C = B⁻¹` is too and only its lower triangle is needed. With the symmetric permutation `P`
//! chosen below, `P·B·Pᵀ = L·D·Lᵀ` (`L` unit lower triangular, `D` diagonal, transposes without
//! conjugation), and `P·C·Pᵀ = V·D⁻¹·Vᵀ` with `V = L⁻ᵀ`. The three steps (the factorisation,
//! `V`, the lower half of `V·D⁻¹·Vᵀ`) cost `N³/6` complex multiply-adds each, `N³/2` in all
//! against `N³` for an LU factorisation and the full inverse from it. Every step is a column
//! update (`y += Σ_q t_q·x_q`, four contiguous columns at a time, over whole chunks of
//! [`CHUNK`] rows: the extra rows hold zeros or lie in the unused triangle) on split real and
//! imaginary arrays, which the compiler vectorises; the loops are compiled for the widest vector
//! instructions the processor has (chosen at run time, as in [`super::cellmat`]). On the cells
//! of RPFS at 40 km/h (`N = 60`) the three steps take 44 µs a point against 61 µs for LU and
//! the inverse from it (method.md §3).
//!
//! **Stability.** A symmetric factorisation without pivoting has no stability guarantee for a
//! complex symmetric matrix. Each step therefore takes the remaining diagonal entry of largest
//! modulus as its pivot (swapping row and column symmetrically), and the factorisation measures
//! its element growth `ρ = max_i (|L|·|D|·|L|ᵀ)_ii / max_ij |B_ij|`: the computed factors are
//! the exact factors of `B + ΔB` with `|ΔB_ij| ≤ γ_N·(|L|·|D|·|L|ᵀ)_ij ≤ γ_N·ρ·max|B|` (the
//! off-diagonal entries of `|L|·|D|·|L|ᵀ` are bounded by its diagonal by Cauchy–Schwarz), so a
//! small `ρ` means a backward error as small as that of a stable factorisation. A zero or
//! non-finite pivot, or `ρ >` [`GROWTH_LIMIT`], makes [`SymmetricInverse::invert`] decline; the
//! caller then inverts the cell by LU with partial pivoting instead. The cells of the presets
//! are dominated by their diagonal `1/k_f + Λ_k`, and `ρ` stays close to 1 on them.

use faer::Mat;
use num_complex::Complex64 as c64;

use super::simd::simd_variants;

/// Largest element growth `ρ` (module documentation) accepted from the diagonally pivoted
/// factorisation: a backward error at most this many times that of a stable factorisation,
/// about 10⁻¹³ of the largest entry for `N = 60`.
pub(crate) const GROWTH_LIMIT: f64 = 64.0;

/// Width of the whole-chunk column updates: every update runs over rows rounded out to
/// multiples of `CHUNK` (no scalar remainder loops), on columns padded to a multiple of it; the
/// extra rows either hold zeros (adding nothing) or lie in the unused triangle.
const CHUNK: usize = 8;

/// Why [`SymmetricInverse::invert`] declined (the caller falls back to LU).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Declined {
    /// A pivot is zero, NaN or infinite.
    Pivot,
    /// The element growth exceeds [`GROWTH_LIMIT`].
    Growth(f64),
}

/// The buffers of the factorisation and inverse of one `N × N` matrix, reused from point to
/// point.
pub(crate) struct SymmetricInverse {
    n: usize,
    /// Column stride: `N` rounded up to a multiple of [`CHUNK`] (the padding rows stay zero).
    np: usize,
    /// Column-major `N` columns of `np` rows, lower triangle used: `B` (permuted in place), then
    /// `L` (strictly below the diagonal), then `P·C·Pᵀ`.
    ar: Vec<f64>,
    ai: Vec<f64>,
    /// Column-major, upper triangle used (zeros below it): `V = L⁻ᵀ`.
    vr: Vec<f64>,
    vi: Vec<f64>,
    /// The pivots `D` and their inverses.
    pivots: Vec<c64>,
    d: Vec<c64>,
    /// `perm[k]`: the row of `B` at position `k` (set by [`Self::load`], then by the pivoting);
    /// `pos` its inverse.
    perm: Vec<usize>,
    pos: Vec<usize>,
    /// `(|L|·|D|·|L|ᵀ)_ii` accumulated, in the permuted order.
    growth: Vec<f64>,
    /// The reduced diagonal during the factorisation.
    diag: Vec<c64>,
    /// The multipliers `−d_q·L_kq` of the current step, real and imaginary interleaved.
    xr: Vec<f64>,
    /// `max |B_ij|` of the loaded matrix.
    largest: f64,
    /// The element growth `ρ` of the last factorisation.
    #[cfg_attr(not(test), allow(dead_code))]
    rho: f64,
}

/// `n` rounded up to a multiple of [`CHUNK`].
fn round_up(n: usize) -> usize {
    n.div_ceil(CHUNK) * CHUNK
}

/// `n` rounded down to a multiple of [`CHUNK`].
fn round_down(n: usize) -> usize {
    n / CHUNK * CHUNK
}

impl SymmetricInverse {
    pub(crate) fn new(n: usize) -> Self {
        let np = round_up(n);
        SymmetricInverse {
            n,
            np,
            ar: vec![0.0; np * n],
            ai: vec![0.0; np * n],
            vr: vec![0.0; np * n],
            vi: vec![0.0; np * n],
            pivots: vec![c64::new(0.0, 0.0); n],
            d: vec![c64::new(0.0, 0.0); n],
            perm: (0..n).collect(),
            pos: (0..n).collect(),
            growth: vec![0.0; n],
            diag: vec![c64::new(0.0, 0.0); n],
            xr: vec![0.0; 2 * n],
            largest: 0.0,
            rho: 0.0,
        }
    }

    /// Bytes of the buffers for an `n × n` matrix (the memory model of [`super::cost`]): four
    /// split `np × n` arrays, three complex and four real vectors of `n` (the multipliers
    /// `2n`), in [`Self::BUFFERS`] allocations.
    pub(crate) fn bytes(n: usize) -> f64 {
        let (n, np) = (n as f64, round_up(n) as f64);
        4.0 * 8.0 * np * n + 3.0 * 16.0 * n + 3.0 * 8.0 * n + 16.0 * n
    }

    /// The allocations of [`Self::bytes`].
    pub(crate) const BUFFERS: usize = 11;

    /// Loads `B = Sᴴ·R̂·S + diag(shift)` with `s` the phases `s_k = e^{iπk/N}` of
    /// [`super::cellmat::symmetrising_phases`] (`s̄_i·s_j = s̄_{i−j}` for `i ≥ j`): the mean of
    /// the two halves of `Sᴴ·R̂·S`, stored in the order of decreasing modulus of the diagonal.
    /// Returns the largest difference of the two halves relative to the largest entry of `R̂`
    /// (the symmetry that the factorisation relies on: the diagonal shift is symmetric by
    /// itself).
    ///
    /// The order is the one the diagonal pivoting would choose if the elimination left the
    /// diagonal's order unchanged, which it nearly does on a diagonally dominant cell, so the
    /// factorisation rarely swaps. It chooses the same pivots in any storage order (the largest
    /// remaining modulus, unless two are exactly equal) and computes every entry by the same
    /// operations, so the order changes no result.
    pub(crate) fn load(&mut self, r_hat: &Mat<c64>, shift: &[c64], s: &[c64]) -> f64 {
        let (n, np) = (self.n, self.np);
        for (k, v) in self.diag.iter_mut().enumerate() {
            *v = r_hat.col_as_slice(k)[k] + shift[k];
        }
        let diag = &self.diag;
        self.perm.sort_unstable_by(|&a, &b| {
            diag[b]
                .norm_sqr()
                .total_cmp(&diag[a].norm_sqr())
                .then(a.cmp(&b))
        });
        // The lower half of B into a; the scales: the largest entry of the lower half (the two
        // halves agree to the asymmetry measured).
        let (mut lr, mut asym, mut lb) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..n {
            let b = self.perm[j];
            let v = r_hat.col_as_slice(b)[b];
            lr = lr.max(v.norm_sqr());
            lb = lb.max(self.diag[b].norm_sqr());
            let (br, bi) = (
                &mut self.ar[j * np..(j + 1) * np],
                &mut self.ai[j * np..(j + 1) * np],
            );
            // The rows of the upper triangle that the chunked updates touch (left from the
            // last point, unused).
            br[round_down(j)..j].fill(0.0);
            bi[round_down(j)..j].fill(0.0);
            (br[j], bi[j]) = (self.diag[b].re, self.diag[b].im);
            let (mut col_lr, mut col_asym) = (0.0f64, 0.0f64);
            for ((yr, yi), &a) in br[j + 1..n]
                .iter_mut()
                .zip(bi[j + 1..n].iter_mut())
                .zip(&self.perm[j + 1..n])
            {
                let (hi, lo) = if a > b { (a, b) } else { (b, a) };
                let p = s[hi - lo];
                let lower = r_hat.col_as_slice(lo)[hi] * p.conj();
                let upper = r_hat.col_as_slice(hi)[lo] * p;
                col_lr = col_lr.max(lower.norm_sqr());
                col_asym = col_asym.max((lower - upper).norm_sqr());
                (*yr, *yi) = (0.5 * (lower.re + upper.re), 0.5 * (lower.im + upper.im));
            }
            lr = lr.max(col_lr);
            asym = asym.max(col_asym);
        }
        lb = lb.max(lr);
        let top = |m: f64| m.sqrt();
        self.largest = top(lb);
        top(asym) / top(lr).max(f64::MIN_POSITIVE)
    }

    /// Factors the loaded matrix and forms the lower half of its inverse, or declines (the
    /// matrix is left undefined).
    pub(crate) fn invert(&mut self) -> Result<(), Declined> {
        invert_any(self)
    }

    /// The element growth `ρ` of the last factorisation (module documentation).
    #[cfg(test)]
    pub(crate) fn growth(&self) -> f64 {
        self.rho
    }

    /// `C_ij = (B⁻¹)_ij` after a successful [`Self::invert`].
    pub(crate) fn entry(&self, i: usize, j: usize) -> c64 {
        let (p, q) = (self.pos[i], self.pos[j]);
        let at = p.min(q) * self.np + p.max(q);
        c64::new(self.ar[at], self.ai[at])
    }
}

simd_variants! {
    /// [`invert_kernel`] in the widest vector instructions the processor has, using fused
    /// multiply–adds there ([`super::simd`]); the baseline without them.
    fn invert_any(m: &mut SymmetricInverse) -> Result<(), Declined>
        => invert_kernel::<true>, fallback invert_kernel::<false>;
}

/// The factorisation, `V` and `P·C·Pᵀ` (module documentation), inlined into each variant.
#[inline(always)]
fn invert_kernel<const FMA: bool>(m: &mut SymmetricInverse) -> Result<(), Declined> {
    factor::<FMA>(m)?;
    lower_inverse_transposed::<FMA>(m);
    inverse_lower_half::<FMA>(m);
    Ok(())
}

/// Columns per grouped update: `y += Σ_q x_q·t_q` for up to `GROUP` columns `x_q` loads and
/// stores `y` once.
const GROUP: usize = 4;

/// `y += Σ_q x_q·t_q` over whole [`CHUNK`]s for the `x_q` of `xs` (`y`, `x_q` split into real
/// and imaginary parts, all of the same length, a multiple of `CHUNK`), with fused
/// multiply-adds if `FMA`.
#[inline(always)]
fn axpy<const FMA: bool, const Q: usize>(
    yr: &mut [f64],
    yi: &mut [f64],
    xs: [(&[f64], &[f64]); Q],
    t: [c64; Q],
) {
    let madd = |a: f64, b: f64, c: f64| if FMA { a.mul_add(b, c) } else { a * b + c };
    let (yr, yi) = (yr.as_chunks_mut::<CHUNK>().0, yi.as_chunks_mut::<CHUNK>().0);
    let xs = xs.map(|(r, i)| (r.as_chunks::<CHUNK>().0, i.as_chunks::<CHUNK>().0));
    for (c, (yr, yi)) in yr.iter_mut().zip(yi.iter_mut()).enumerate() {
        // All loads before the stores (the compiler cannot tell that the arrays are disjoint).
        let (mut ar, mut ai) = (*yr, *yi);
        for q in 0..Q {
            let (br, bi) = (xs[q].0[c], xs[q].1[c]);
            let t = t[q];
            for l in 0..CHUNK {
                ar[l] = madd(-bi[l], t.im, madd(br[l], t.re, ar[l]));
                ai[l] = madd(bi[l], t.re, madd(br[l], t.im, ai[l]));
            }
        }
        (*yr, *yi) = (ar, ai);
    }
}

/// `y += Σ_{q ∈ qs} x(q)·t(q)` in groups of [`GROUP`] columns, `x(q)` the real and imaginary
/// parts over the rows `rows(q_last)` of the group (`y` covering the same rows: `rows` gives
/// the end, a multiple of [`CHUNK`], for the group's last column).
#[inline(always)]
fn grouped_axpy<'a, const FMA: bool>(
    yr: &mut [f64],
    yi: &mut [f64],
    qs: std::ops::Range<usize>,
    x: impl Fn(usize, usize) -> (&'a [f64], &'a [f64]),
    t: impl Fn(usize) -> c64,
    len: impl Fn(usize) -> usize,
) {
    let mut q = qs.start;
    while q + GROUP <= qs.end {
        let l = len(q + GROUP - 1);
        axpy::<FMA, GROUP>(
            &mut yr[..l],
            &mut yi[..l],
            std::array::from_fn(|g| x(q + g, l)),
            std::array::from_fn(|g| t(q + g)),
        );
        q += GROUP;
    }
    while q < qs.end {
        let l = len(q);
        axpy::<FMA, 1>(&mut yr[..l], &mut yi[..l], [x(q, l)], [t(q)]);
        q += 1;
    }
}

/// `P·B·Pᵀ = L·D·Lᵀ` in place with diagonal pivoting, and the growth check. Left-looking:
/// column `k` of the reduced matrix is `B_{:,k} − Σ_{q<k} L_{:,q}·(d_q·L_kq)` (one grouped
/// update), and the reduced diagonal, which chooses the pivots, is kept up to date at `O(N)`
/// a step.
#[inline(always)]
fn factor<const FMA: bool>(m: &mut SymmetricInverse) -> Result<(), Declined> {
    let (n, np) = (m.n, m.np);
    m.growth.fill(0.0);
    let (ar, ai) = (&mut m.ar, &mut m.ai);
    // The reduced diagonal.
    let diag = &mut m.diag;
    for (k, v) in diag.iter_mut().enumerate() {
        *v = c64::new(ar[k * np + k], ai[k * np + k]);
    }
    for k in 0..n {
        // The remaining diagonal entry of largest modulus.
        let mut p = k;
        let mut best = -1.0;
        for (i, v) in diag.iter().enumerate().skip(k) {
            let v = v.norm_sqr();
            if v > best {
                (p, best) = (i, v);
            }
        }
        if p != k {
            swap_symmetric(ar, n, np, k, p);
            swap_symmetric(ai, n, np, k, p);
            m.perm.swap(k, p);
            m.growth.swap(k, p);
            diag.swap(k, p);
        }
        // Column k of the reduced matrix (rows from k rounded down: those above k are the
        // unused upper triangle).
        let r0 = round_down(k);
        {
            let (done_r, col_r) = ar.split_at_mut(k * np);
            let (done_i, col_i) = ai.split_at_mut(k * np);
            let (done_r, done_i) = (&*done_r, &*done_i);
            let w = &mut m.xr;
            // w_q = −d_q·L_kq.
            for q in 0..k {
                let l = c64::new(done_r[q * np + k], done_i[q * np + k]);
                let w_q = -(l * m.pivots[q]);
                (w[2 * q], w[2 * q + 1]) = (w_q.re, w_q.im);
            }
            let w = &*w;
            grouped_axpy::<FMA>(
                &mut col_r[r0..np],
                &mut col_i[r0..np],
                0..k,
                |q, l| {
                    (
                        &done_r[q * np + r0..q * np + r0 + l],
                        &done_i[q * np + r0..q * np + r0 + l],
                    )
                },
                |q| c64::new(w[2 * q], w[2 * q + 1]),
                |_| np - r0,
            );
        }
        let col = k * np;
        let d = c64::new(ar[col + k], ai[col + k]);
        let d_abs = d.norm_sqr().sqrt();
        if !(d_abs.is_finite() && d_abs > 0.0) {
            return Err(Declined::Pivot);
        }
        let (dinv, d_abs_inv) = (d.inv(), 1.0 / d_abs);
        m.d[k] = dinv;
        m.pivots[k] = d;
        m.growth[k] += d_abs;
        for i in k + 1..n {
            let x = c64::new(ar[col + i], ai[col + i]);
            m.growth[i] += x.norm_sqr() * d_abs_inv;
            let l = x * dinv;
            diag[i] -= l * x;
            (ar[col + i], ai[col + i]) = (l.re, l.im);
        }
    }
    for (k, &p) in m.perm.iter().enumerate() {
        m.pos[p] = k;
    }
    let rho = m.growth.iter().fold(0.0f64, |a, &g| a.max(g)) / m.largest.max(f64::MIN_POSITIVE);
    m.rho = rho;
    if rho.is_nan() || rho > GROWTH_LIMIT {
        return Err(Declined::Growth(rho));
    }
    Ok(())
}

/// Swaps rows and columns `k < p` of the symmetric matrix whose lower triangle is stored in
/// `a` (column-major, stride `np`), including the rows of the factored columns `j < k`.
#[inline(always)]
fn swap_symmetric(a: &mut [f64], n: usize, np: usize, k: usize, p: usize) {
    for j in 0..k {
        a.swap(j * np + k, j * np + p);
    }
    a.swap(k * np + k, p * np + p);
    for i in k + 1..p {
        a.swap(k * np + i, i * np + p);
    }
    for i in p + 1..n {
        a.swap(k * np + i, p * np + i);
    }
}

/// `V = L⁻ᵀ` (upper triangular, unit diagonal, zeros below): column `i` of `V` is row `i` of
/// `L⁻¹`, `V_{:,i} = e_i − Σ_{k<i} L_ik·V_{:,k}` (from `L·L⁻¹ = I`), each `V_{:,k}` nonzero in
/// rows `0..=k` only (the update runs over those rounded up: the rows below are zeros).
#[inline(always)]
fn lower_inverse_transposed<const FMA: bool>(m: &mut SymmetricInverse) {
    let (n, np) = (m.n, m.np);
    let (vr, vi) = (&mut m.vr, &mut m.vi);
    let (ar, ai) = (&m.ar, &m.ai);
    for i in 0..n {
        let (done_r, col_r) = vr.split_at_mut(i * np);
        let (done_i, col_i) = vi.split_at_mut(i * np);
        let (done_r, done_i) = (&*done_r, &*done_i);
        let (col_r, col_i) = (&mut col_r[..np], &mut col_i[..np]);
        col_r.fill(0.0);
        col_i.fill(0.0);
        col_r[i] = 1.0;
        grouped_axpy::<FMA>(
            col_r,
            col_i,
            0..i,
            |k, l| (&done_r[k * np..k * np + l], &done_i[k * np..k * np + l]),
            |k| -c64::new(ar[k * np + i], ai[k * np + i]),
            |k| round_up(k + 1),
        );
    }
}

/// The lower half of `P·C·Pᵀ = V·D⁻¹·Vᵀ` into `ar`, `ai` (overwriting `L`): column `j`, rows
/// `i ≥ j`, is `Σ_{k ≥ j} (V_jk/d_k)·V_{j..=k, k}` (over rows rounded out to whole chunks:
/// those below `k` are zeros of `V`, those above `j` land in the unused upper triangle).
#[inline(always)]
fn inverse_lower_half<const FMA: bool>(m: &mut SymmetricInverse) {
    let (n, np) = (m.n, m.np);
    let (vr, vi, d) = (&m.vr, &m.vi, &m.d);
    for j in 0..n {
        let r0 = round_down(j);
        let col_r = &mut m.ar[j * np + r0..(j + 1) * np];
        let col_i = &mut m.ai[j * np + r0..(j + 1) * np];
        col_r.fill(0.0);
        col_i.fill(0.0);
        grouped_axpy::<FMA>(
            col_r,
            col_i,
            j..n,
            |k, l| {
                (
                    &vr[k * np + r0..k * np + r0 + l],
                    &vi[k * np + r0..k * np + r0 + l],
                )
            },
            |k| c64::new(vr[k * np + j], vi[k * np + j]) * d[k],
            |k| round_up(k + 1) - r0,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::DenseSolveCore;

    const ZERO: c64 = c64::new(0.0, 0.0);

    /// A deterministic pseudo-random number in [−1, 1).
    fn noise(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// Loads the complex symmetric `b` (with phases `s = 1`, so `B = R̂`) and inverts it by the
    /// factorisation, returning the full inverse, or the reason it declined.
    fn invert(b: &Mat<c64>) -> Result<Mat<c64>, Declined> {
        let n = b.nrows();
        let mut m = SymmetricInverse::new(n);
        let ones = vec![c64::new(1.0, 0.0); n];
        let asym = m.load(b, &vec![ZERO; n], &ones);
        assert!(asym <= 1e-15, "{asym}");
        m.invert()?;
        Ok(Mat::from_fn(n, n, |i, j| m.entry(i, j)))
    }

    fn faer_inverse(b: &Mat<c64>) -> Mat<c64> {
        b.partial_piv_lu().inverse()
    }

    fn largest(m: &Mat<c64>) -> f64 {
        let mut l = 0.0f64;
        for j in 0..m.ncols() {
            for i in 0..m.nrows() {
                l = l.max(m[(i, j)].norm());
            }
        }
        l
    }

    /// Random well-conditioned complex symmetric matrices (a dominant diagonal of random phase
    /// and modulus over two orders, random off-diagonal entries) of every size 1…64: `C·B = I`
    /// and `C` equals the LU inverse, both to 10⁻¹² of the largest entry.
    #[test]
    fn inverts_random_symmetric_matrices() {
        let mut state = 7u64;
        for n in 1..=64 {
            let mut b = Mat::<c64>::zeros(n, n);
            for j in 0..n {
                for i in j..n {
                    let v = if i == j {
                        let r = 10f64.powf(noise(&mut state)) * (1.0 + 0.3 * n as f64);
                        c64::from_polar(r, std::f64::consts::PI * noise(&mut state))
                    } else {
                        c64::new(noise(&mut state), noise(&mut state))
                    };
                    b[(i, j)] = v;
                    b[(j, i)] = v;
                }
            }
            let c = invert(&b).unwrap_or_else(|e| panic!("n {n}: declined {e:?}"));
            let reference = faer_inverse(&b);
            let scale = largest(&reference);
            let cb = &c * &b;
            for j in 0..n {
                for i in 0..n {
                    let id = if i == j { 1.0 } else { 0.0 };
                    let e = (cb[(i, j)] - id).norm();
                    assert!(e <= 1e-12, "n {n}: (C·B − I)_{i}{j} = {e:.1e}");
                    let e = (c[(i, j)] - reference[(i, j)]).norm() / scale;
                    assert!(e <= 1e-12, "n {n}: C − LU inverse at {i},{j}: {e:.1e}");
                }
            }
        }
    }

    /// Zero diagonals (`[[0, 1], [1, 0]]` blocks) leave no usable diagonal pivot, and a tiny
    /// diagonal under large off-diagonal entries grows the factors beyond the limit: the
    /// factorisation declines both.
    #[test]
    fn declines_without_a_usable_diagonal() {
        let n = 6;
        let swap = Mat::<c64>::from_fn(n, n, |i, j| {
            if i / 2 == j / 2 && i != j {
                c64::new(1.0, 0.5)
            } else {
                ZERO
            }
        });
        assert_eq!(invert(&swap).err(), Some(Declined::Pivot));
        let tiny = Mat::<c64>::from_fn(n, n, |i, j| {
            if i == j {
                c64::new(1e-6 * (1.0 + i as f64), 1e-7)
            } else {
                c64::new(1.0 / (1.0 + (i + j) as f64), 0.2)
            }
        });
        assert!(matches!(invert(&tiny), Err(Declined::Growth(g)) if g > GROWTH_LIMIT));
    }

    /// Loading measures the asymmetry of `Sᴴ·R̂·S` relative to the largest entry of `R̂`,
    /// applies the phases, `B_ij = s̄_i·R̂_ij·s_j`, and stores `B` in the order of decreasing
    /// modulus of its diagonal.
    #[test]
    fn load_applies_the_phases_and_measures_the_asymmetry() {
        let n = 7;
        let s = super::super::cellmat::symmetrising_phases(n);
        let c = Mat::<c64>::from_fn(n, n, |i, j| {
            c64::new((i + j) as f64 + 1.0, (i * j) as f64 * 0.1)
        });
        // R̂ = S·C·Sᴴ with C symmetric.
        let r = Mat::<c64>::from_fn(n, n, |i, j| s[i] * c[(i, j)] * s[j].conj());
        let shift: Vec<c64> = (0..n).map(|k| c64::new(k as f64, 1.0)).collect();
        let mut m = SymmetricInverse::new(n);
        assert!(m.load(&r, &shift, &s) <= 1e-15);
        let b = |i: usize, j: usize| c[(i, j)] + if i == j { shift[i] } else { ZERO };
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&p, &q| b(q, q).norm().total_cmp(&b(p, p).norm()));
        assert_eq!(m.perm, order);
        for j in 0..n {
            for i in j..n {
                let expect = b(order[i], order[j]);
                let got = c64::new(m.ar[j * m.np + i], m.ai[j * m.np + i]);
                assert!((got - expect).norm() <= 1e-13 * expect.norm(), "{i},{j}");
            }
        }
        let mut skew = r.clone();
        skew[(5, 1)] *= 1.1;
        let a = m.load(&skew, &shift, &s);
        assert!(a > 0.01 && a < 0.1, "{a}");
    }
}
