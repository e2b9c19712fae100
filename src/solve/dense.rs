//! Dense LU with partial pivoting, always sequential (the solver parallelises over the ω grid;
//! faer's own parallelism is never used, so no global setting is needed).

use faer::Mat;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, inverse, solve};
use num_complex::Complex64 as c64;

const PAR: faer::Par = faer::Par::Seq;

/// A packed LU factorisation `P·A = L·U`.
pub(crate) struct Lu {
    lu: Mat<c64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
}

impl Lu {
    /// Factors `a` in place.
    pub(crate) fn new(mut a: Mat<c64>) -> Lu {
        let n = a.nrows();
        let (mut perm, mut perm_inv) = (vec![0usize; n], vec![0usize; n]);
        let mut mem = MemBuffer::new(factor::lu_in_place_scratch::<usize, c64>(
            n,
            a.ncols(),
            PAR,
            Default::default(),
        ));
        factor::lu_in_place(
            a.as_mut(),
            &mut perm,
            &mut perm_inv,
            PAR,
            MemStack::new(&mut mem),
            Default::default(),
        );
        Lu {
            lu: a,
            perm,
            perm_inv,
        }
    }

    fn perm(&self) -> faer::perm::PermRef<'_, usize> {
        faer::perm::PermRef::new_checked(&self.perm, &self.perm_inv, self.perm.len())
    }

    /// `A⁻¹`.
    #[cfg_attr(not(test), allow(dead_code))]
    pub(crate) fn inverse(&self) -> Mat<c64> {
        let n = self.lu.nrows();
        let mut out = Mat::<c64>::zeros(n, n);
        let mut mem = MemBuffer::new(inverse::inverse_scratch::<usize, c64>(n, PAR));
        inverse::inverse(
            out.as_mut(),
            self.lu.as_ref(),
            self.lu.as_ref(),
            self.perm(),
            PAR,
            MemStack::new(&mut mem),
        );
        out
    }

    /// `A⁻¹·b`.
    pub(crate) fn solve(&self, b: &Mat<c64>) -> Mat<c64> {
        let mut x = b.clone();
        let mut mem = MemBuffer::new(solve::solve_in_place_scratch::<usize, c64>(
            self.lu.nrows(),
            b.ncols(),
            PAR,
        ));
        solve::solve_in_place(
            self.lu.as_ref(),
            self.lu.as_ref(),
            self.perm(),
            x.as_mut(),
            PAR,
            MemStack::new(&mut mem),
        );
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `A·A⁻¹ = I` and `A·(A⁻¹b) = b` for a non-symmetric complex matrix that needs pivoting: a
    /// cyclic shift (zero diagonal) plus a perturbation of norm below 0.45, so cond(A) < 2.7.
    #[test]
    fn inverse_and_solve() {
        let n = 7;
        let a = Mat::<c64>::from_fn(n, n, |i, j| {
            let shift = if j == (i + 1) % n { 1.0 } else { 0.0 };
            let e = c64::new(
                ((i * 3 + j * 5) % 7) as f64 - 3.0,
                (i as f64 - j as f64) * 0.3,
            );
            c64::new(shift, 0.0) + e * (0.05 / 3.0)
        });
        let lu = Lu::new(a.clone());
        let inv = lu.inverse();
        let prod = &a * &inv;
        for i in 0..n {
            for j in 0..n {
                let e = if i == j { 1.0 } else { 0.0 };
                assert!((prod[(i, j)] - c64::new(e, 0.0)).norm() < 1e-12);
            }
        }
        let b = Mat::<c64>::from_fn(n, 2, |i, j| c64::new(i as f64, j as f64 + 1.0));
        let x = lu.solve(&b);
        let r = &a * &x - &b;
        for i in 0..n {
            for j in 0..2 {
                assert!(r[(i, j)].norm() < 1e-12);
            }
        }
    }
}
