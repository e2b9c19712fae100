//! The inverse of the complex symmetric cell matrix `B = Sᴴ·Â·S` by a pivoted `L·D·Lᵀ`
//! factorisation (method.md §3, "Half storage by symmetry").
//!
//! `B` is complex symmetric (`Bᵀ = B`, not Hermitian: see [`super::cellmat`]), so its inverse
//! `C = B⁻¹` is too and only its lower triangle is needed. With the symmetric permutation `P`
//! chosen below, `P·B·Pᵀ = L·D·Lᵀ` (`L` unit lower triangular, `D` diagonal, transposes without
//! conjugation), and `P·C·Pᵀ = V·D⁻¹·Vᵀ` with `V = L⁻ᵀ`. The three steps (the factorisation,
//! `V`, the lower half of `V·D⁻¹·Vᵀ`) cost `N³/6` complex multiply-adds each, `N³/2` in all
//! against `N³` for an LU factorisation and the full inverse from it. Every step is a column
//! update (`y += t·x` over contiguous columns) on split real and imaginary arrays, which the
//! compiler vectorises; the loops are compiled for the widest vector instructions the processor
//! has (chosen at run time, as in [`super::cellmat`]).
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

use faer::MatRef;
use num_complex::Complex64 as c64;

/// Largest element growth `ρ` (module documentation) accepted from the diagonally pivoted
/// factorisation: a backward error at most this many times that of a stable factorisation,
/// about 10⁻¹³ of the largest entry for `N = 60`.
pub(crate) const GROWTH_LIMIT: f64 = 64.0;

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
    /// Column-major `N × N`, lower triangle used: `B` (permuted in place), then `L` (strictly
    /// below the diagonal), then `P·C·Pᵀ`.
    ar: Vec<f64>,
    ai: Vec<f64>,
    /// Column-major `N × N`, upper triangle used: `V = L⁻ᵀ`.
    vr: Vec<f64>,
    vi: Vec<f64>,
    /// The pivots `D`.
    d: Vec<c64>,
    /// `perm[k]`: the row of `B` at position `k`; `pos` its inverse.
    perm: Vec<usize>,
    pos: Vec<usize>,
    /// `(|L|·|D|·|L|ᵀ)_ii` accumulated, in the permuted order.
    growth: Vec<f64>,
    /// The pivot column of the current step.
    xr: Vec<f64>,
    xi: Vec<f64>,
    /// `max |B_ij|` of the loaded matrix.
    largest: f64,
    /// The element growth `ρ` of the last factorisation.
    #[cfg_attr(not(test), allow(dead_code))]
    rho: f64,
}

impl SymmetricInverse {
    pub(crate) fn new(n: usize) -> Self {
        SymmetricInverse {
            n,
            ar: vec![0.0; n * n],
            ai: vec![0.0; n * n],
            vr: vec![0.0; n * n],
            vi: vec![0.0; n * n],
            d: vec![c64::new(0.0, 0.0); n],
            perm: (0..n).collect(),
            pos: (0..n).collect(),
            growth: vec![0.0; n],
            xr: vec![0.0; n],
            xi: vec![0.0; n],
            largest: 0.0,
            rho: 0.0,
        }
    }

    /// Loads `B = Sᴴ·R̂·S + diag(shift)` with `s` the phases `s_k = e^{iπk/N}` of
    /// [`super::cellmat::symmetrising_phases`] (`s̄_i·s_j = s̄_{i−j}` for `i ≥ j`): the mean of
    /// the two halves of `Sᴴ·R̂·S`. Returns the largest difference of the two halves relative to
    /// the largest entry of `R̂` (the symmetry that the factorisation relies on: the diagonal
    /// shift is symmetric by itself).
    pub(crate) fn load(&mut self, r_hat: MatRef<c64>, shift: &[c64], s: &[c64]) -> f64 {
        let n = self.n;
        let (mut largest_r, mut asym, mut largest_b) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..n {
            let v = r_hat[(j, j)];
            largest_r = largest_r.max(v.norm_sqr());
            let v = v + shift[j];
            largest_b = largest_b.max(v.norm_sqr());
            self.ar[j * n + j] = v.re;
            self.ai[j * n + j] = v.im;
            for i in j + 1..n {
                let p = s[i - j];
                let (lower, upper) = (r_hat[(i, j)] * p.conj(), r_hat[(j, i)] * p);
                largest_r = largest_r.max(lower.norm_sqr()).max(upper.norm_sqr());
                asym = asym.max((lower - upper).norm_sqr());
                let v = 0.5 * (lower + upper);
                largest_b = largest_b.max(v.norm_sqr());
                self.ar[j * n + i] = v.re;
                self.ai[j * n + i] = v.im;
            }
        }
        self.largest = largest_b.sqrt();
        asym.sqrt() / largest_r.sqrt().max(f64::MIN_POSITIVE)
    }

    /// Factors the loaded matrix and forms the lower half of its inverse, or declines (the
    /// matrix is left undefined).
    pub(crate) fn invert(&mut self) -> Result<(), Declined> {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the processor has AVX-512F, the only feature the function enables.
                return unsafe { invert_avx512(self) };
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the processor has AVX2 and FMA, the features the function enables.
                return unsafe { invert_avx2(self) };
            }
        }
        invert_kernel(self)
    }

    /// The element growth `ρ` of the last factorisation (module documentation).
    #[cfg(test)]
    pub(crate) fn growth(&self) -> f64 {
        self.rho
    }

    /// `C_ij = (B⁻¹)_ij` after a successful [`Self::invert`].
    pub(crate) fn entry(&self, i: usize, j: usize) -> c64 {
        let (p, q) = (self.pos[i], self.pos[j]);
        let at = p.min(q) * self.n + p.max(q);
        c64::new(self.ar[at], self.ai[at])
    }
}

/// One instruction-set variant of [`invert_kernel`]: the same code compiled with `$features`.
macro_rules! invert_variant {
    ($name:ident, $features:literal) => {
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = $features)]
        unsafe fn $name(m: &mut SymmetricInverse) -> Result<(), Declined> {
            invert_kernel(m)
        }
    };
}
invert_variant!(invert_avx512, "avx512f,avx2,fma");
invert_variant!(invert_avx2, "avx2,fma");

/// The factorisation, `V` and `P·C·Pᵀ` (module documentation), inlined into each variant.
#[inline(always)]
fn invert_kernel(m: &mut SymmetricInverse) -> Result<(), Declined> {
    factor(m)?;
    lower_inverse_transposed(m);
    inverse_lower_half(m);
    Ok(())
}

/// `P·B·Pᵀ = L·D·Lᵀ` in place with diagonal pivoting, and the growth check.
#[inline(always)]
fn factor(m: &mut SymmetricInverse) -> Result<(), Declined> {
    let n = m.n;
    for (k, (p, q)) in m.perm.iter_mut().zip(m.pos.iter_mut()).enumerate() {
        (*p, *q) = (k, k);
    }
    m.growth.fill(0.0);
    let (ar, ai) = (&mut m.ar, &mut m.ai);
    for k in 0..n {
        // The remaining diagonal entry of largest modulus.
        let mut p = k;
        let mut best = -1.0;
        for i in k..n {
            let v = ar[i * n + i] * ar[i * n + i] + ai[i * n + i] * ai[i * n + i];
            if v > best {
                (p, best) = (i, v);
            }
        }
        if p != k {
            swap_symmetric(ar, n, k, p);
            swap_symmetric(ai, n, k, p);
            m.perm.swap(k, p);
            m.growth.swap(k, p);
        }
        let d = c64::new(ar[k * n + k], ai[k * n + k]);
        let d_abs = d.norm();
        if !(d_abs.is_finite() && d_abs > 0.0) {
            return Err(Declined::Pivot);
        }
        m.d[k] = d;
        m.growth[k] += d_abs;
        let dinv = d.inv();
        let len = n - k - 1;
        let (xr, xi) = (&mut m.xr[..len], &mut m.xi[..len]);
        xr.copy_from_slice(&ar[k * n + k + 1..(k + 1) * n]);
        xi.copy_from_slice(&ai[k * n + k + 1..(k + 1) * n]);
        for (g, (x, y)) in m.growth[k + 1..].iter_mut().zip(xr.iter().zip(xi.iter())) {
            *g += (x * x + y * y) / d_abs;
        }
        // a_ij −= x_i·l_j for k < j ≤ i, l_j = x_j/d.
        for (c, j) in (k + 1..n).enumerate() {
            let (lr, li) = (
                xr[c] * dinv.re - xi[c] * dinv.im,
                xr[c] * dinv.im + xi[c] * dinv.re,
            );
            let col_r = &mut ar[j * n + j..(j + 1) * n];
            let col_i = &mut ai[j * n + j..(j + 1) * n];
            for (((yr, yi), &x), &z) in col_r
                .iter_mut()
                .zip(col_i.iter_mut())
                .zip(&xr[c..])
                .zip(&xi[c..])
            {
                *yr -= x * lr - z * li;
                *yi -= x * li + z * lr;
            }
        }
        // Column k of L.
        for (((yr, yi), &x), &z) in ar[k * n + k + 1..(k + 1) * n]
            .iter_mut()
            .zip(ai[k * n + k + 1..(k + 1) * n].iter_mut())
            .zip(xr.iter())
            .zip(xi.iter())
        {
            *yr = x * dinv.re - z * dinv.im;
            *yi = x * dinv.im + z * dinv.re;
        }
    }
    for (k, &p) in m.perm.iter().enumerate() {
        m.pos[p] = k;
    }
    let rho = m.growth.iter().fold(0.0f64, |a, &g| a.max(g)) / m.largest.max(f64::MIN_POSITIVE);
    m.rho = rho;
    if !(rho <= GROWTH_LIMIT) {
        return Err(Declined::Growth(rho));
    }
    Ok(())
}

/// Swaps rows and columns `k < p` of the symmetric matrix whose lower triangle is stored in
/// `a` (column-major, `n × n`), including the rows of the factored columns `j < k`.
#[inline(always)]
fn swap_symmetric(a: &mut [f64], n: usize, k: usize, p: usize) {
    for j in 0..k {
        a.swap(j * n + k, j * n + p);
    }
    a.swap(k * n + k, p * n + p);
    for i in k + 1..p {
        a.swap(k * n + i, i * n + p);
    }
    for i in p + 1..n {
        a.swap(k * n + i, p * n + i);
    }
}

/// `V = L⁻ᵀ` (upper triangular, unit diagonal): column `i` of `V` is row `i` of `L⁻¹`,
/// `V_{:,i} = e_i − Σ_{k<i} L_ik·V_{:,k}` (from `L·L⁻¹ = I`), each `V_{:,k}` nonzero in rows
/// `0..=k` only.
#[inline(always)]
fn lower_inverse_transposed(m: &mut SymmetricInverse) {
    let n = m.n;
    let (vr, vi) = (&mut m.vr, &mut m.vi);
    for i in 0..n {
        let (done_r, col_r) = vr.split_at_mut(i * n);
        let (done_i, col_i) = vi.split_at_mut(i * n);
        let (col_r, col_i) = (&mut col_r[..n], &mut col_i[..n]);
        col_r[..i].fill(0.0);
        col_i[..i].fill(0.0);
        col_r[i] = 1.0;
        col_i[i] = 0.0;
        for k in 0..i {
            let (tr, ti) = (m.ar[k * n + i], m.ai[k * n + i]);
            let (xr, xi) = (&done_r[k * n..k * n + k + 1], &done_i[k * n..k * n + k + 1]);
            for (((yr, yi), &x), &z) in col_r[..=k]
                .iter_mut()
                .zip(col_i[..=k].iter_mut())
                .zip(xr)
                .zip(xi)
            {
                *yr -= x * tr - z * ti;
                *yi -= x * ti + z * tr;
            }
        }
    }
}

/// The lower half of `P·C·Pᵀ = V·D⁻¹·Vᵀ` into `ar`, `ai` (overwriting `L`): column `j`, rows
/// `i ≥ j`, is `Σ_{k ≥ j} (V_jk/d_k)·V_{j..=k, k}`.
#[inline(always)]
fn inverse_lower_half(m: &mut SymmetricInverse) {
    let n = m.n;
    let (vr, vi) = (&m.vr, &m.vi);
    for j in 0..n {
        let col_r = &mut m.ar[j * n + j..(j + 1) * n];
        let col_i = &mut m.ai[j * n + j..(j + 1) * n];
        col_r.fill(0.0);
        col_i.fill(0.0);
        for k in j..n {
            let t = c64::new(vr[k * n + j], vi[k * n + j]) / m.d[k];
            let (xr, xi) = (&vr[k * n + j..=k * n + k], &vi[k * n + j..=k * n + k]);
            for (((yr, yi), &x), &z) in col_r.iter_mut().zip(col_i.iter_mut()).zip(xr).zip(xi) {
                *yr += x * t.re - z * t.im;
                *yi += x * t.im + z * t.re;
            }
        }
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
        let asym = m.load(b.as_ref(), &vec![ZERO; n], &ones);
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

    /// Loading measures the asymmetry of `Sᴴ·R̂·S` relative to the largest entry of `R̂`, and
    /// applies the phases: `B_ij = s̄_i·R̂_ij·s_j`.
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
        assert!(m.load(r.as_ref(), &shift, &s) <= 1e-15);
        for j in 0..n {
            for i in j..n {
                let expect = c[(i, j)] + if i == j { shift[i] } else { ZERO };
                let got = c64::new(m.ar[j * n + i], m.ai[j * n + i]);
                assert!((got - expect).norm() <= 1e-13 * expect.norm(), "{i},{j}");
            }
        }
        let mut skew = r.clone();
        skew[(5, 1)] *= 1.1;
        let a = m.load(skew.as_ref(), &shift, &s);
        assert!(a > 0.01 && a < 0.1, "{a}");
    }
}
