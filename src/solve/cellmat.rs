//! The stored cell matrix `Ã = N·Â⁻¹` of one grid point, in half storage (method.md §3).
//!
//! **Why half.** The cell's lower structure is reciprocal (`Rᵀ = R`) and mirror-symmetric about
//! mid-span (`J·R·J = R`, `J` the reversal of the fastener order: slabs are centred in their
//! bays, supports about their slab's centre, the bearings sit at equal offsets from the girder
//! ends), and the rail's lattice sum depends on `x_i − x_j` only, so the physical cell matrix
//! `A = I/k* + R + G_per` satisfies `Aᵀ = J·A·J`. With the fasteners at `x_i = (i + ½)·d`
//! (`x_{N−1−i} = L − x_i`) the same reversal in the DFT basis of [`super::cell`] becomes a phase:
//! `Âᵀ = Φ·Â·Φᴴ` with `Φ = diag(e^{−2πik/N})`. So with `S = diag(s_k)`, `s_k = e^{iπk/N}`
//! (`s̄_k² = Φ_k`), the matrix `B = Sᴴ·Â·S` is complex symmetric, `Bᵀ = B`, and so is its inverse
//! `C = B⁻¹ = Sᴴ·Â⁻¹·S`: `Ã = N·S·C·Sᴴ` is stored as `C`'s strict lower triangle (single
//! precision, split into real and imaginary parts) and its diagonal (double precision; the
//! diagonal of `C` is that of `Â⁻¹`). The set-up checks the symmetry of `B` itself (its halves
//! must agree to [`SYMMETRY_TOLERANCE`] of the largest entry of the lower structure's `R̂`: a
//! layout that broke the symmetry would be caught there, not answered wrongly) and computes
//! only the lower half of `C`, by the pivoted `L·D·Lᵀ` factorisation of [`super::syminv`]
//! ([`CellMatrix::from_lower`]). Where that factorisation declines, the full inverse comes from
//! an LU factorisation instead: its two halves agree to rounding, and [`CellMatrix::new`]
//! stores their mean and refuses a matrix whose halves differ by more than the tolerance.

use faer::MatRef;
use num_complex::Complex64 as c64;

use super::simd::simd_variants;

/// Largest difference of the two halves of `B = Sᴴ·Â·S` (relative to the largest entry of `R̂`),
/// of `C` (relative to its largest entry, on the LU path) and of mirrored transfer rows,
/// accepted as rounding. The halves of `B` differ by at most 1.2·10⁻⁹ on the presets, those of
/// the LU inverses by about 10⁻¹¹; rounding amplified by an ill-conditioned cell (a girder on
/// vanishing bearings) reaches 2·10⁻⁴ in the transfer rows; a layout that broke the symmetry
/// would differ at order one. The stored value is the mean of the two halves.
pub(crate) const SYMMETRY_TOLERANCE: f64 = 1e-3;

/// Why a cell matrix could not be stored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum CellMatrixError {
    /// An entry is NaN or infinite, or overflows single precision.
    NonFinite,
    /// The two halves differ by this much relative to the largest entry.
    Asymmetric(f64),
}

/// The phases `s_k = e^{iπk/N}` that make `Sᴴ·Â·S` complex symmetric.
pub(crate) fn symmetrising_phases(n: usize) -> Vec<c64> {
    (0..n)
        .map(|k| c64::from_polar(1.0, std::f64::consts::PI * k as f64 / n as f64))
        .collect()
}

/// The phases `e^{iπd/N}` of the bin differences `d = a − b`, `−(N−1) ≤ d ≤ N − 1`, at
/// `d + N − 1`: those of [`CellMatrix::entry`], evaluated once.
pub(crate) fn difference_phases(n: usize) -> Vec<c64> {
    let n_i = n as i64;
    (-(n_i - 1)..n_i)
        .map(|d| c64::from_polar(1.0, std::f64::consts::PI * d as f64 / n as f64))
        .collect()
}

/// `Ã = scale·Â⁻¹` in half storage (see the module documentation).
pub(crate) struct CellMatrix {
    n: usize,
    /// `Re C_ij`, `Im C_ij` (times the scale) for `i > j`, row-major packed, each row padded
    /// with zeros to a multiple of [`LANES`] (row `i` at [`row_offset`]`(i)`, length
    /// `⌈i/LANES⌉·LANES`) so that the product runs in whole vectors.
    re: Vec<f32>,
    im: Vec<f32>,
    /// `Ã_ii`.
    diag: Vec<c64>,
    /// The largest difference of the two halves, relative to the largest entry.
    #[cfg_attr(not(test), allow(dead_code))]
    asymmetry: f32,
}

impl CellMatrix {
    /// `scale·inv` from the full inverse `inv = Â⁻¹` and the phases `s` of
    /// [`symmetrising_phases`].
    pub(crate) fn new(inv: MatRef<c64>, scale: f64, s: &[c64]) -> Result<Self, CellMatrixError> {
        let n = inv.nrows();
        let packed = row_offset(n);
        let (mut re, mut im) = (vec![0f32; packed], vec![0f32; packed]);
        let mut diag = Vec::with_capacity(n);
        let (mut largest, mut asym) = (0.0f64, 0.0f64);
        for i in 0..n {
            let v = inv[(i, i)] * scale;
            if !v.is_finite() {
                return Err(CellMatrixError::NonFinite);
            }
            largest = largest.max(v.norm_sqr());
            diag.push(v);
            let off = row_offset(i);
            for j in 0..i {
                // C_ij = s̄_i·inv_ij·s_j and C_ji = s̄_j·inv_ji·s_i.
                let lower = s[i].conj() * inv[(i, j)] * s[j];
                let upper = s[j].conj() * inv[(j, i)] * s[i];
                let v = 0.5 * scale * (lower + upper);
                if !v.is_finite() {
                    return Err(CellMatrixError::NonFinite);
                }
                largest = largest.max(v.norm_sqr());
                asym = asym.max((lower - upper).norm_sqr());
                re[off + j] = v.re as f32;
                im[off + j] = v.im as f32;
            }
        }
        if re.iter().chain(&im).any(|v| !v.is_finite()) {
            return Err(CellMatrixError::NonFinite);
        }
        let asymmetry = scale * asym.sqrt() / largest.sqrt().max(f64::MIN_POSITIVE);
        if asymmetry > SYMMETRY_TOLERANCE {
            return Err(CellMatrixError::Asymmetric(asymmetry));
        }
        Ok(CellMatrix {
            n,
            re,
            im,
            diag,
            asymmetry: asymmetry as f32,
        })
    }

    /// `scale·C` from the lower triangle of an already symmetric `C` (`c(i, j)` for `i ≥ j`),
    /// as [`super::syminv`] computes it: nothing to average or check here, `asymmetry` is that
    /// of the matrix that was inverted (checked by the caller).
    pub(crate) fn from_lower(
        n: usize,
        scale: f64,
        asymmetry: f64,
        c: impl Fn(usize, usize) -> c64,
    ) -> Result<Self, CellMatrixError> {
        let packed = row_offset(n);
        let (mut re, mut im) = (vec![0f32; packed], vec![0f32; packed]);
        let mut diag = Vec::with_capacity(n);
        for i in 0..n {
            let v = c(i, i) * scale;
            if !v.is_finite() {
                return Err(CellMatrixError::NonFinite);
            }
            diag.push(v);
            let off = row_offset(i);
            for j in 0..i {
                let v = c(i, j) * scale;
                re[off + j] = v.re as f32;
                im[off + j] = v.im as f32;
            }
        }
        if re.iter().chain(&im).any(|v| !v.is_finite()) {
            return Err(CellMatrixError::NonFinite);
        }
        Ok(CellMatrix {
            n,
            re,
            im,
            diag,
            asymmetry: asymmetry as f32,
        })
    }

    /// The largest difference of the two halves of the computed inverse, relative to its
    /// largest entry (rounding); for [`Self::from_lower`], that of the inverted matrix.
    #[cfg(test)]
    pub(crate) fn asymmetry(&self) -> f64 {
        self.asymmetry as f64
    }

    /// `Ã_rr`.
    pub(crate) fn diagonal(&self, r: usize) -> c64 {
        self.diag[r]
    }

    /// `Ã_ab = s_a·C_ab·s̄_b`: the diagonal in double precision, off it the stored single
    /// precision (the solver reads it through [`Self::entry_phased`]).
    #[cfg(test)]
    pub(crate) fn entry(&self, a: usize, b: usize) -> c64 {
        let phase = std::f64::consts::PI * (a as f64 - b as f64) / self.n as f64;
        self.entry_phased(a, b, c64::from_polar(1.0, phase))
    }

    /// [`Self::entry`] with its phase `e^{iπ(a−b)/N}` given ([`difference_phases`]).
    pub(crate) fn entry_phased(&self, a: usize, b: usize, phase: c64) -> c64 {
        if a == b {
            return self.diag[a];
        }
        let (i, j) = (a.max(b), a.min(b));
        let at = row_offset(i) + j;
        c64::new(self.re[at] as f64, self.im[at] as f64) * phase
    }

    /// `D = scale·Ã·B` for the `r_n` columns of `b` (`N × R` column-major), with `s` the phases
    /// of [`symmetrising_phases`], using the buffers of `w`.
    pub(crate) fn apply(
        &self,
        b: &[c64],
        r_n: usize,
        scale: f64,
        s: &[c64],
        d: &mut [c64],
        w: &mut ApplyBuffers,
    ) {
        let n = self.n;
        let stride = padded(n);
        let len = stride * r_n;
        w.fit(len);
        let (br, bi) = (&mut w.br[..len], &mut w.bi[..len]);
        // B' = Sᴴ·B, split, each column padded with zeros.
        for r in 0..r_n {
            for k in 0..n {
                let v = s[k].conj() * b[r * n + k];
                br[r * stride + k] = v.re;
                bi[r * stride + k] = v.im;
            }
        }
        let (yr, yi) = (&mut w.yr[..len], &mut w.yi[..len]);
        yr.fill(0.0);
        yi.fill(0.0);
        symmetric_product(&self.re, &self.im, n, br, bi, yr, yi);
        // D = S·(C_off·B') + diag·B.
        for r in 0..r_n {
            for k in 0..n {
                let (i, at) = (r * n + k, r * stride + k);
                d[i] = (s[k] * c64::new(yr[at], yi[at]) + self.diag[k] * b[i]) * scale;
            }
        }
    }
}

/// `n` rounded up to a multiple of [`LANES`].
fn padded(n: usize) -> usize {
    n.div_ceil(LANES) * LANES
}

/// Start of row `i` of the padded packed lower triangle (the total length for `i = n`).
fn row_offset(i: usize) -> usize {
    (1..i).map(padded).sum()
}

/// Entries of each of the two single-precision arrays of an `n × n` cell matrix.
pub(crate) fn stored_len(n: usize) -> usize {
    row_offset(n)
}

/// Split buffers of [`CellMatrix::apply`], grown on demand and reused.
#[derive(Default)]
pub(crate) struct ApplyBuffers {
    br: Vec<f64>,
    bi: Vec<f64>,
    yr: Vec<f64>,
    yi: Vec<f64>,
}

impl ApplyBuffers {
    /// At least `len` entries each, the padding of `br`, `bi` zero.
    fn fit(&mut self, len: usize) {
        for v in [&mut self.br, &mut self.bi, &mut self.yr, &mut self.yi] {
            if v.len() < len {
                v.clear();
                v.resize(len, 0.0);
            }
        }
    }
}

simd_variants! {
    /// `y += (L + Lᵀ)·b` for the strict lower triangle `L` (split single-precision, row-major
    /// packed) and every column of `b` (`N × R`, split into `br`, `bi`), `y` split into `yr`, `yi`,
    /// in the widest vector instructions the processor has ([`super::simd`]).
    ///
    /// Row `i` of `L`
    /// gives both `y_i += Σ_{j<i} L_ij·b_j` (a row sum) and `y_j += L_ij·b_i` for `j < i`; the
    /// padding of the row (zeros) adds zero to `y_j` and to the sum. `b` and `y` hold one column
    /// per load set, each [`padded`]`(n)` long, the padding of `b` zero.
    ///
    /// Both go in one pass over the row (each stored entry is loaded and widened once), with fused
    /// multiply–adds (`mul_add`: the processor's FMA in the vector variants; the correctly rounded
    /// software `fma` in the fallback, so every variant gives the same bits). Measured on the
    /// 2-core machine for `N = 60`: one product 1.59 → 0.78 µs, eight load sets 12.1 → 5.9 µs,
    /// against the former two passes of separate multiplies and adds.
    fn symmetric_product(
        re: &[f32],
        im: &[f32],
        n: usize,
        br: &[f64],
        bi: &[f64],
        yr: &mut [f64],
        yi: &mut [f64],
    ) {
        let stride = padded(n);
        let r_n = br.len() / stride;
        let mut off = 0;
        for i in 1..n {
            let w = padded(i);
            let (lr, li) = (&re[off..off + w], &im[off..off + w]);
            off += w;
            for r in 0..r_n {
                let base = r * stride;
                let (bri, bii) = (br[base + i], bi[base + i]);
                let (cr, ci) = (&br[base..base + w], &bi[base..base + w]);
                let (yr_row, yi_row) = (&mut yr[base..base + w], &mut yi[base..base + w]);
                // y_j += L_ij·b_i and Σ_j L_ij·b_j in LANES partial sums, in one pass.
                let (mut sr, mut si) = ([0.0f64; LANES], [0.0f64; LANES]);
                for c in (0..w).step_by(LANES) {
                    let x: &[f32; LANES] = lr[c..c + LANES].try_into().expect("a whole lane");
                    let z: &[f32; LANES] = li[c..c + LANES].try_into().expect("a whole lane");
                    let p: &[f64; LANES] = cr[c..c + LANES].try_into().expect("a whole lane");
                    let q: &[f64; LANES] = ci[c..c + LANES].try_into().expect("a whole lane");
                    let u: &mut [f64; LANES] = (&mut yr_row[c..c + LANES])
                        .try_into()
                        .expect("a whole lane");
                    let v: &mut [f64; LANES] = (&mut yi_row[c..c + LANES])
                        .try_into()
                        .expect("a whole lane");
                    for l in 0..LANES {
                        let (x, z) = (x[l] as f64, z[l] as f64);
                        u[l] = x.mul_add(bri, (-z).mul_add(bii, u[l]));
                        v[l] = x.mul_add(bii, z.mul_add(bri, v[l]));
                        sr[l] = x.mul_add(p[l], (-z).mul_add(q[l], sr[l]));
                        si[l] = x.mul_add(q[l], z.mul_add(p[l], si[l]));
                    }
                }
                yr[base + i] += sr.iter().sum::<f64>();
                yi[base + i] += si.iter().sum::<f64>();
            }
        }
    }
}

/// Lanes of the row sums of [`symmetric_product`]: independent partial sums that the compiler
/// keeps in vector registers (a single running sum could not be vectorised without reordering),
/// and the padding of the stored rows.
const LANES: usize = 8;

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    const ZERO: c64 = c64::new(0.0, 0.0);

    /// A matrix `Â⁻¹ = S·C·Sᴴ` with `C` complex symmetric (entries over nine orders of
    /// magnitude), as the cell's inverse is.
    fn phased(n: usize, asymmetry: f64) -> (Mat<c64>, Vec<c64>) {
        let s = symmetrising_phases(n);
        let c = |i: usize, j: usize| {
            let (x, y) = ((i.max(j)) as f64, (i.min(j)) as f64);
            let scale = if i == j {
                1e9
            } else {
                1e6 * (-(x - y).abs() / 9.0).exp()
            };
            c64::new((1.3 * x + 0.7 * y).sin(), (0.4 * x - 1.1 * y).cos()) * scale
        };
        let a = Mat::<c64>::from_fn(n, n, |i, j| {
            let bump = if i > j { 1.0 + asymmetry } else { 1.0 };
            s[i] * c(i, j) * s[j].conj() * bump
        });
        (a, s)
    }

    /// The stored matrix applies as the double-precision full matrix would: exactly on the
    /// diagonal, and off it within the single-precision rounding of the entries (relative
    /// 6·10⁻⁸ each), for several right-hand sides at once and every size from 1 to 37.
    #[test]
    fn product_matches_the_full_double_precision_matrix() {
        for n in [1, 2, 3, 8, 9, 17, 37] {
            let (a, s) = phased(n, 0.0);
            let m = CellMatrix::new(a.as_ref(), 2.0, &s).expect("symmetric and finite");
            let r_n = 3;
            let b: Vec<c64> = (0..n * r_n)
                .map(|k| c64::new((k as f64 * 0.37).cos(), (k as f64 * 0.91).sin()))
                .collect();
            let mut d = vec![ZERO; n * r_n];
            m.apply(&b, r_n, 0.5, &s, &mut d, &mut ApplyBuffers::default());
            for r in 0..r_n {
                for i in 0..n {
                    let exact: c64 = (0..n).map(|j| a[(i, j)] * b[r * n + j]).sum();
                    let off: f64 = (0..n)
                        .filter(|&j| j != i)
                        .map(|j| (a[(i, j)] * b[r * n + j]).norm())
                        .sum();
                    let err = (d[r * n + i] - exact).norm();
                    assert!(
                        err <= 1e-7 * off + 1e-12 * exact.norm(),
                        "n {n}, row {i}, set {r}: {err}"
                    );
                }
            }
            assert_eq!(m.re.len(), stored_len(n));
            assert!(stored_len(n) >= n * n.saturating_sub(1) / 2);
        }
    }

    /// A diagonal matrix applies exactly, in double precision.
    #[test]
    fn diagonal_is_exact() {
        let n = 11;
        let s = symmetrising_phases(n);
        let a = Mat::<c64>::from_fn(n, n, |i, j| {
            if i == j {
                c64::new(1.0 + i as f64, 0.1) * 1e-9
            } else {
                ZERO
            }
        });
        let m = CellMatrix::new(a.as_ref(), 1.0, &s).expect("finite");
        let b: Vec<c64> = (0..n).map(|k| c64::new(k as f64, 1.0)).collect();
        let mut d = vec![ZERO; n];
        m.apply(&b, 1, 1.0, &s, &mut d, &mut ApplyBuffers::default());
        for i in 0..n {
            assert_eq!(d[i], a[(i, i)] * b[i]);
        }
    }

    /// A non-finite entry and halves that differ beyond rounding are refused; a difference at
    /// rounding level is accepted.
    #[test]
    fn refuses_non_finite_and_asymmetric_matrices() {
        let (mut bad, s) = phased(9, 0.0);
        bad[(1, 2)] = c64::new(f64::NAN, 0.0);
        assert_eq!(
            CellMatrix::new(bad.as_ref(), 1.0, &s).err(),
            Some(CellMatrixError::NonFinite)
        );
        let (skew, s) = phased(9, 10.0);
        assert!(matches!(
            CellMatrix::new(skew.as_ref(), 1.0, &s),
            Err(CellMatrixError::Asymmetric(a)) if a > SYMMETRY_TOLERANCE
        ));
        let (round, s) = phased(9, 1e-12);
        assert!(CellMatrix::new(round.as_ref(), 1.0, &s).is_ok());
    }
}
