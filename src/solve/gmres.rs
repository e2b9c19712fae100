//! Restarted GMRES with right preconditioning over the **real** vector space of complex vectors.
//!
//! The wheel-force operator is only real-linear (it acts on the positive harmonics of a real
//! signal, whose negative harmonics are their conjugates), so inner products are
//! `⟨u, v⟩ = Re Σ conj(u_i)·v_i` and all Krylov coefficients are real.

use num_complex::Complex64 as c64;

fn dot(u: &[c64], v: &[c64]) -> f64 {
    u.iter()
        .zip(v)
        .map(|(a, b)| a.re * b.re + a.im * b.im)
        .sum()
}

fn norm(u: &[c64]) -> f64 {
    dot(u, u).sqrt()
}

/// Outcome of a GMRES run.
pub(crate) struct GmresResult {
    pub(crate) x: Vec<c64>,
    pub(crate) iterations: usize,
    pub(crate) residual: f64,
}

/// Solves `A x = b` to relative residual `tol` (or until `max_iter` operator applications).
pub(crate) fn gmres(
    apply: &mut dyn FnMut(&[c64]) -> Vec<c64>,
    precond: &dyn Fn(&[c64]) -> Vec<c64>,
    b: &[c64],
    tol: f64,
    max_iter: usize,
    restart: usize,
) -> GmresResult {
    let n = b.len();
    let bnorm = norm(b).max(f64::MIN_POSITIVE);
    let mut x = precond(b);
    let mut iterations = 0;
    loop {
        let ax = apply(&x);
        iterations += 1;
        let r: Vec<c64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
        let beta = norm(&r);
        if beta / bnorm <= tol || iterations >= max_iter {
            return GmresResult {
                x,
                iterations,
                residual: beta / bnorm,
            };
        }
        let mut v: Vec<Vec<c64>> = vec![r.iter().map(|z| z / beta).collect()];
        let mut h = vec![vec![0.0f64; restart]; restart + 1];
        let (mut cs, mut sn) = (vec![0.0f64; restart], vec![0.0f64; restart]);
        let mut g = vec![0.0f64; restart + 1];
        g[0] = beta;
        let mut used = 0;
        for j in 0..restart {
            let z = precond(&v[j]);
            let mut w = apply(&z);
            iterations += 1;
            for (i, vi) in v.iter().enumerate() {
                let hij = dot(vi, &w);
                h[i][j] = hij;
                for (wk, vk) in w.iter_mut().zip(vi) {
                    *wk -= vk * hij;
                }
            }
            let hn = norm(&w);
            h[j + 1][j] = hn;
            for i in 0..j {
                let t = cs[i] * h[i][j] + sn[i] * h[i + 1][j];
                h[i + 1][j] = -sn[i] * h[i][j] + cs[i] * h[i + 1][j];
                h[i][j] = t;
            }
            let den = (h[j][j] * h[j][j] + h[j + 1][j] * h[j + 1][j]).sqrt();
            cs[j] = h[j][j] / den;
            sn[j] = h[j + 1][j] / den;
            h[j][j] = den;
            h[j + 1][j] = 0.0;
            g[j + 1] = -sn[j] * g[j];
            g[j] *= cs[j];
            used = j + 1;
            if hn > 0.0 {
                v.push(w.iter().map(|z| z / hn).collect());
            }
            if g[j + 1].abs() / bnorm <= tol || iterations >= max_iter || hn == 0.0 {
                break;
            }
        }
        // Back substitution H y = g.
        let mut y = vec![0.0f64; used];
        for i in (0..used).rev() {
            let mut s = g[i];
            for k in i + 1..used {
                s -= h[i][k] * y[k];
            }
            y[i] = s / h[i][i];
        }
        let mut u = vec![c64::new(0.0, 0.0); n];
        for (yi, vi) in y.iter().zip(&v) {
            for (uk, vk) in u.iter_mut().zip(vi) {
                *uk += vk * *yi;
            }
        }
        let du = precond(&u);
        for (xk, dk) in x.iter_mut().zip(du) {
            *xk += dk;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// GMRES solves a non-symmetric real-linear system involving conjugation.
    #[test]
    fn solves_real_linear_system() {
        let n = 30;
        let b: Vec<c64> = (0..n)
            .map(|i| c64::new(i as f64, 1.0 - i as f64 * 0.1))
            .collect();
        // A x = (2 + i)x + 0.3·conj(x shifted)
        let op = |x: &[c64]| -> Vec<c64> {
            (0..n)
                .map(|i| c64::new(2.0, 1.0) * x[i] + 0.3 * x[(i + 1) % n].conj())
                .collect()
        };
        let mut apply = |x: &[c64]| op(x);
        let pre = |x: &[c64]| x.iter().map(|z| z / c64::new(2.0, 1.0)).collect();
        let res = gmres(&mut apply, &pre, &b, 1e-12, 500, 20);
        let r = op(&res.x);
        for i in 0..n {
            assert!((r[i] - b[i]).norm() < 1e-9);
        }
    }
}
