//! Symmetric banded matrices, their Cholesky factorisation, and the ring closure handled by a
//! low-rank (Sherman–Morrison–Woodbury) correction.
//!
//! With the degrees of freedom numbered along the track, every element couples only nearby
//! unknowns, so the structure matrices are banded — except the one rail element that closes the
//! ring, which couples the last rail node with the first. [`RingMatrix`] keeps the banded part
//! and that element's 4×4 block apart; [`RingSolver`] factors the banded part once (cost
//! `O(n·b²)`) and applies the closure as a rank-4 correction, so that every solve costs
//! `O(n·b)`.

/// A symmetric matrix with half-bandwidth `b`, stored by rows of its lower band.
#[derive(Debug, Clone)]
pub struct BandMatrix {
    n: usize,
    b: usize,
    /// Row `i` holds columns `i−b ..= i` at `i·(b+1) + (j + b − i)`.
    a: Vec<f64>,
}

impl BandMatrix {
    /// A zero `n×n` matrix of half-bandwidth `b`.
    pub fn zeros(n: usize, b: usize) -> Self {
        BandMatrix {
            n,
            b,
            a: vec![0.0; n * (b + 1)],
        }
    }

    /// Dimension.
    pub fn dim(&self) -> usize {
        self.n
    }

    /// Half-bandwidth.
    pub fn bandwidth(&self) -> usize {
        self.b
    }

    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        debug_assert!(j <= i && i - j <= self.b);
        i * (self.b + 1) + self.b + j - i
    }

    /// Adds `v` to entries `(i, j)` and `(j, i)` (once on the diagonal).
    ///
    /// # Panics
    /// If `(i, j)` lies outside the band: the caller sized the band from the same connectivity.
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        assert!(
            i - j <= self.b,
            "entry ({i}, {j}) outside the band {}",
            self.b
        );
        let k = self.idx(i, j);
        self.a[k] += v;
    }

    /// Entry `(i, j)`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (i, j) = if i >= j { (i, j) } else { (j, i) };
        if i - j > self.b {
            0.0
        } else {
            self.a[self.idx(i, j)]
        }
    }

    /// `self·α + other·β`, both of the same shape.
    pub fn combine(&self, alpha: f64, other: &BandMatrix, beta: f64) -> BandMatrix {
        assert_eq!((self.n, self.b), (other.n, other.b));
        BandMatrix {
            n: self.n,
            b: self.b,
            a: self
                .a
                .iter()
                .zip(&other.a)
                .map(|(x, y)| alpha * x + beta * y)
                .collect(),
        }
    }

    /// `y += self·x`.
    pub fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        let b = self.b;
        for i in 0..self.n {
            let row = &self.a[i * (b + 1)..(i + 1) * (b + 1)];
            let j0 = i.saturating_sub(b);
            let off = b + j0 - i;
            let xi = x[i];
            let mut s = row[b] * xi;
            for (k, j) in (j0..i).enumerate() {
                let v = row[off + k];
                s += v * x[j];
                y[j] += v * xi;
            }
            y[i] += s;
        }
    }

    /// Cholesky factor `L` (`self = L·Lᵀ`), in the same band storage.
    ///
    /// Fails with the row index when the matrix is not positive definite.
    pub fn cholesky(&self) -> Result<BandCholesky, usize> {
        let (n, b) = (self.n, self.b);
        let mut l = self.a.clone();
        let w = b + 1;
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            for j in j0..=i {
                // s = a_ij − Σ_{k=max(i−b,0)}^{j−1} L_ik·L_jk
                let mut s = l[i * w + b + j - i];
                let k0 = j0.max(j.saturating_sub(b));
                for k in k0..j {
                    s -= l[i * w + b + k - i] * l[j * w + b + k - j];
                }
                if j == i {
                    if s.is_nan() || s <= 0.0 || s.is_infinite() {
                        return Err(i);
                    }
                    l[i * w + b] = s.sqrt();
                } else {
                    l[i * w + b + j - i] = s / l[j * w + b];
                }
            }
        }
        let inv_diag = (0..n).map(|i| 1.0 / l[i * w + b]).collect();
        Ok(BandCholesky { n, b, l, inv_diag })
    }
}

/// The Cholesky factor of a [`BandMatrix`].
#[derive(Debug, Clone)]
pub struct BandCholesky {
    n: usize,
    b: usize,
    l: Vec<f64>,
    inv_diag: Vec<f64>,
}

impl BandCholesky {
    /// Solves `A·x = rhs` in place.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        let (n, b) = (self.n, self.b);
        let w = b + 1;
        // L·y = rhs
        for i in 0..n {
            let j0 = i.saturating_sub(b);
            let row = &self.l[i * w + b + j0 - i..i * w + b];
            let s = x[i] - dot(row, &x[j0..i]);
            x[i] = s * self.inv_diag[i];
        }
        // Lᵀ·z = y, column-oriented so that L is read by rows.
        for i in (0..n).rev() {
            let zi = x[i] * self.inv_diag[i];
            x[i] = zi;
            let j0 = i.saturating_sub(b);
            let row = &self.l[i * w + b + j0 - i..i * w + b];
            for (xj, lj) in x[j0..i].iter_mut().zip(row) {
                *xj -= lj * zi;
            }
        }
    }
}

/// `Σ a_k·b_k` with four independent partial sums (the band rows are short, so the sum's
/// dependency chain, not the arithmetic, limits the speed).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// A symmetric matrix: a banded part plus one dense 4×4 block on four scattered unknowns (the
/// rail element that closes the ring).
#[derive(Debug, Clone)]
pub struct RingMatrix {
    /// The banded part.
    pub band: BandMatrix,
    /// Unknowns of the closure block.
    pub closure_dofs: [usize; 4],
    /// The closure block (symmetric).
    pub closure: [[f64; 4]; 4],
}

impl RingMatrix {
    /// `self·α + other·β`.
    pub fn combine(&self, alpha: f64, other: &RingMatrix, beta: f64) -> RingMatrix {
        assert_eq!(self.closure_dofs, other.closure_dofs);
        let mut c = [[0.0; 4]; 4];
        for (r, row) in c.iter_mut().enumerate() {
            for (s, v) in row.iter_mut().enumerate() {
                *v = alpha * self.closure[r][s] + beta * other.closure[r][s];
            }
        }
        RingMatrix {
            band: self.band.combine(alpha, &other.band, beta),
            closure_dofs: self.closure_dofs,
            closure: c,
        }
    }

    /// `y += self·x`.
    pub fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        self.band.mul_add(x, y);
        for r in 0..4 {
            let mut s = 0.0;
            for c in 0..4 {
                s += self.closure[r][c] * x[self.closure_dofs[c]];
            }
            y[self.closure_dofs[r]] += s;
        }
    }

    /// Factors the matrix once for repeated solves.
    pub fn factor(&self) -> Result<RingSolver, usize> {
        let chol = self.band.cholesky()?;
        let n = self.band.dim();
        // Z = A⁻¹·U, U = the unit vectors of the closure unknowns.
        let mut z = Vec::with_capacity(4);
        for &d in &self.closure_dofs {
            let mut col = vec![0.0; n];
            col[d] = 1.0;
            chol.solve_in_place(&mut col);
            z.push(col);
        }
        // S = I + C·(Uᵀ·Z)
        let mut s = [[0.0; 4]; 4];
        for (r, srow) in s.iter_mut().enumerate() {
            for (c, sv) in srow.iter_mut().enumerate() {
                let mut v = if r == c { 1.0 } else { 0.0 };
                for k in 0..4 {
                    v += self.closure[r][k] * z[c][self.closure_dofs[k]];
                }
                *sv = v;
            }
        }
        let s_inv = invert4(s).ok_or(self.closure_dofs[0])?;
        Ok(RingSolver {
            chol,
            z,
            s_inv,
            dofs: self.closure_dofs,
            closure: self.closure,
        })
    }
}

/// A factored [`RingMatrix`]: `(A + U·C·Uᵀ)⁻¹·b = x − Z·S⁻¹·C·Uᵀ·x` with `x = A⁻¹·b`,
/// `Z = A⁻¹·U`, `S = I + C·Uᵀ·Z` (no inverse of `C` is needed, so a singular closure block —
/// the static stiffness of a beam element — is fine).
#[derive(Debug, Clone)]
pub struct RingSolver {
    chol: BandCholesky,
    z: Vec<Vec<f64>>,
    s_inv: [[f64; 4]; 4],
    dofs: [usize; 4],
    closure: [[f64; 4]; 4],
}

impl RingSolver {
    /// Solves in place.
    pub fn solve_in_place(&self, x: &mut [f64]) {
        self.chol.solve_in_place(x);
        let mut t = [0.0; 4];
        for (r, tv) in t.iter_mut().enumerate() {
            for c in 0..4 {
                *tv += self.closure[r][c] * x[self.dofs[c]];
            }
        }
        let mut y = [0.0; 4];
        for (r, yv) in y.iter_mut().enumerate() {
            for (c, tc) in t.iter().enumerate() {
                *yv += self.s_inv[r][c] * tc;
            }
        }
        for (k, zk) in self.z.iter().enumerate() {
            let yk = y[k];
            if yk != 0.0 {
                for (xi, zi) in x.iter_mut().zip(zk) {
                    *xi -= yk * zi;
                }
            }
        }
    }
}

/// Inverse of a 4×4 matrix by Gauss–Jordan elimination with partial pivoting.
fn invert4(m: [[f64; 4]; 4]) -> Option<[[f64; 4]; 4]> {
    let mut a = m;
    let mut inv = [[0.0; 4]; 4];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for col in 0..4 {
        let p = (col..4).max_by(|&r, &s| a[r][col].abs().total_cmp(&a[s][col].abs()))?;
        if a[p][col].abs() < 1e-300 || !a[p][col].is_finite() {
            return None;
        }
        a.swap(col, p);
        inv.swap(col, p);
        let d = 1.0 / a[col][col];
        for k in 0..4 {
            a[col][k] *= d;
            inv[col][k] *= d;
        }
        for r in 0..4 {
            if r != col {
                let f = a[r][col];
                if f != 0.0 {
                    for k in 0..4 {
                        a[r][k] -= f * a[col][k];
                        inv[r][k] -= f * inv[col][k];
                    }
                }
            }
        }
    }
    Some(inv)
}

/// Solves the small dense system `A·x = b` (Gaussian elimination with partial pivoting), in
/// place; `a` is row-major `n×n`. Returns `false` if `A` is singular.
pub fn solve_dense(a: &mut [f64], b: &mut [f64]) -> bool {
    let n = b.len();
    for col in 0..n {
        let mut p = col;
        for r in col + 1..n {
            if a[r * n + col].abs() > a[p * n + col].abs() {
                p = r;
            }
        }
        let piv = a[p * n + col];
        if piv == 0.0 || !piv.is_finite() {
            return false;
        }
        if p != col {
            for k in 0..n {
                a.swap(col * n + k, p * n + k);
            }
            b.swap(col, p);
        }
        for r in col + 1..n {
            let f = a[r * n + col] / piv;
            if f != 0.0 {
                for k in col..n {
                    a[r * n + k] -= f * a[col * n + k];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut s = b[col];
        for k in col + 1..n {
            s -= a[col * n + k] * b[k];
        }
        b[col] = s / a[col * n + col];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A random-ish SPD ring matrix: a tridiagonal-plus band and a closure block coupling the
    /// first and last unknowns; the Woodbury solve must reproduce `x` from `A·x`.
    #[test]
    fn ring_solve_inverts_matvec() {
        let n = 40;
        let mut band = BandMatrix::zeros(n, 3);
        for i in 0..n {
            band.add(i, i, 10.0 + (i % 7) as f64);
            if i >= 1 {
                band.add(i, i - 1, -1.5 + 0.1 * (i % 3) as f64);
            }
            if i >= 3 {
                band.add(i, i - 3, 0.7);
            }
        }
        // A singular closure block (beam-like: rank 2) on unknowns n−2, n−1, 0, 1.
        let v1 = [1.0, 0.5, -1.0, 0.5];
        let v2 = [0.0, 1.0, 0.0, -1.0];
        let mut c = [[0.0; 4]; 4];
        for r in 0..4 {
            for s in 0..4 {
                c[r][s] = 3.0 * v1[r] * v1[s] + 2.0 * v2[r] * v2[s];
            }
        }
        let m = RingMatrix {
            band,
            closure_dofs: [n - 2, n - 1, 0, 1],
            closure: c,
        };
        let x: Vec<f64> = (0..n).map(|i| ((i * 37 % 11) as f64 - 5.0) * 0.3).collect();
        let mut y = vec![0.0; n];
        m.mul_add(&x, &mut y);
        let solver = m.factor().expect("SPD");
        solver.solve_in_place(&mut y);
        let err = x
            .iter()
            .zip(&y)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-12, "error {err}");
    }

    #[test]
    fn dense_solve() {
        let mut a = vec![2.0, 1.0, 0.0, 1.0, 3.0, 1.0, 0.0, 1.0, 4.0];
        let x = [1.0, -2.0, 3.0];
        let mut b = vec![0.0; 3];
        for r in 0..3 {
            for c in 0..3 {
                b[r] += a[r * 3 + c] * x[c];
            }
        }
        assert!(solve_dense(&mut a, &mut b));
        for r in 0..3 {
            assert!((b[r] - x[r]).abs() < 1e-14);
        }
    }
}
