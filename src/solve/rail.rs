//! The free rail: its Green's function, its wavenumber receptance and the closed-form lattice
//! sums of the Floquet cell (method.md §2–3).

use num_complex::Complex64 as c64;

/// Free-rail quantities at one angular frequency `ω > 0`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FreeRail {
    /// Complex bending stiffness `EI_r*`.
    pub(crate) ei: c64,
    /// Mass per length times `ω²`.
    pub(crate) m_w2: f64,
    /// Wavenumber `κ` with `κ⁴ = mω²/EI*`, `Re κ > 0`, `Im κ < 0`.
    kappa: c64,
}

impl FreeRail {
    pub(crate) fn new(ei: c64, mass: f64, omega: f64) -> Self {
        let m_w2 = mass * omega * omega;
        let mut kappa = (m_w2 / ei).powf(0.25);
        // The principal root of a number with a small negative argument already has Re > 0 and
        // Im ≤ 0; enforce it for any damping law.
        if kappa.re < 0.0 {
            kappa = -kappa;
        }
        if kappa.im > 0.0 {
            kappa = c64::new(kappa.im.abs(), -kappa.re.abs());
        }
        FreeRail { ei, m_w2, kappa }
    }

    /// Wavenumber receptance `Ĝ(β, ω) = 1/(EI*·β⁴ − mω²)`.
    #[inline]
    pub(crate) fn g_hat(&self, beta: f64) -> c64 {
        let b2 = beta * beta;
        1.0 / (self.ei * (b2 * b2) - self.m_w2)
    }

    /// Point receptance `G(x, ω) = −(e^{−κ|x|} + i·e^{−iκ|x|})/(4·EI*·κ³)`.
    #[allow(dead_code)]
    pub(crate) fn g(&self, x: f64) -> c64 {
        let k = self.kappa;
        let x = x.abs();
        let c = -1.0 / (4.0 * self.ei * k * k * k);
        let i = c64::new(0.0, 1.0);
        c * ((-k * x).exp() + i * (-i * k * x).exp())
    }

    /// Lattice sum `G_per(ξ) = Σ_n μⁿ·G(ξ − nL)` for `0 ≤ ξ < L`, in closed form.
    #[cfg(test)]
    pub(crate) fn g_periodic(&self, xi: f64, span: f64, mu: c64) -> c64 {
        let k = self.kappa;
        let i = c64::new(0.0, 1.0);
        let c = -1.0 / (4.0 * self.ei * k * k * k);
        let sum = |s: c64| {
            let el = (-s * span).exp();
            (-s * xi).exp() / (1.0 - el / mu) + (-s * (span - xi)).exp() * mu / (1.0 - mu * el)
        };
        c * (sum(k) + i * sum(i * k))
    }

    /// `G_per(j·d)` for `j = 0..n` with `n·d = L`: [`FreeRail::g_periodic`] on the fastener grid,
    /// with the exponentials `e^{−s·j·d}` and `e^{−s(L − j·d)}` taken as powers of `e^{−s·d}`.
    pub(crate) fn g_periodic_row(&self, d: f64, n: usize, mu: c64) -> Vec<c64> {
        let k = self.kappa;
        let i = c64::new(0.0, 1.0);
        let c = -1.0 / (4.0 * self.ei * k * k * k);
        let powers = |s: c64| -> Vec<c64> {
            let step = (-s * d).exp();
            let mut p = Vec::with_capacity(n + 1);
            let mut v = c64::new(1.0, 0.0);
            for _ in 0..=n {
                p.push(v);
                v *= step;
            }
            p
        };
        let (p1, p2) = (powers(k), powers(i * k));
        let coef = |el: c64| (1.0 / (1.0 - el / mu), mu / (1.0 - mu * el));
        let ((a1, b1), (a2, b2)) = (coef(p1[n]), coef(p2[n]));
        (0..n)
            .map(|j| c * (p1[j] * a1 + p1[n - j] * b1 + i * (p2[j] * a2 + p2[n - j] * b2)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form lattice sum equals the brute-force sum of shifted Green's functions.
    #[test]
    fn lattice_sum_matches_direct_sum() {
        let rail = FreeRail::new(
            c64::new(1.3247e7, 1.3247e7 * 0.05),
            120.0,
            2.0 * std::f64::consts::PI * 40.0,
        );
        let span = 5.8;
        let mu = c64::from_polar(1.0, -0.7);
        for xi in [0.0, 0.29, 2.0, 5.5] {
            let mut direct = c64::new(0.0, 0.0);
            for n in -4000i32..=4000 {
                direct += mu.powi(n) * rail.g(xi - n as f64 * span);
            }
            let closed = rail.g_periodic(xi, span, mu);
            assert!(
                (closed - direct).norm() / closed.norm() < 1e-6,
                "ξ = {xi}: {closed} vs {direct}"
            );
        }
    }

    /// The row on the fastener grid equals the closed form at each point.
    #[test]
    fn lattice_row_matches_closed_form() {
        for omega in [0.3, 40.0, 2300.0] {
            let rail = FreeRail::new(c64::new(1.3247e7, 1.3247e7 * 0.01), 120.0, omega);
            let (d, n) = (0.58, 60);
            let span = d * n as f64;
            let mu = c64::from_polar(1.0, -0.7);
            let row = rail.g_periodic_row(d, n, mu);
            for (j, v) in row.iter().enumerate() {
                let closed = rail.g_periodic(j as f64 * d, span, mu);
                assert!(
                    (v - closed).norm() <= 1e-12 * closed.norm(),
                    "ω = {omega}, j = {j}: {v} vs {closed}"
                );
            }
        }
    }

    /// `G` solves the beam equation: its Fourier transform over x is `Ĝ` (checked by quadrature).
    #[test]
    fn green_function_transforms_to_wavenumber_receptance() {
        let rail = FreeRail::new(c64::new(1.0e7, 1.0e7), 100.0, 300.0);
        for beta in [0.0, 1.5, 4.0] {
            let (h, n) = (0.0005, 400_000);
            let mut s = c64::new(0.0, 0.0);
            for j in -n..=n {
                let x = j as f64 * h;
                s += rail.g(x) * c64::from_polar(1.0, -beta * x) * h;
            }
            let g = rail.g_hat(beta);
            assert!((s - g).norm() / g.norm() < 1e-4, "β = {beta}: {s} vs {g}");
        }
    }
}
