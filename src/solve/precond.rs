//! Block preconditioner of the wheel-force system: for every harmonic `k`, the `J×J` matrix of
//! mean receptances `r_0(kΩ₀; j, l)` between all wheels plus the wheel and contact compliance
//! (for sprung cars the 4×4 car blocks).
//! It carries the full wheel–wheel dynamic coupling of each harmonic; only the parametric
//! coupling between harmonics (fastener, slab and span passing) is left to GMRES.

use std::f64::consts::PI;

use faer::Mat;
use num_complex::Complex64 as c64;
use rayon::prelude::*;

use super::cell::{Grid, Point, Tables, self_receptance_terms};

const ZERO: c64 = c64::new(0.0, 0.0);
/// Grid points per parallel work item of the block assembly.
const PRECOND_CHUNK: usize = 256;

/// The inverted blocks, one per harmonic `k = 1..=K`.
pub(crate) struct BlockPreconditioner {
    wheels: usize,
    k_max: usize,
    inv: Vec<Mat<c64>>,
}

impl BlockPreconditioner {
    /// Builds the blocks; `compliance(k, j, l)` is the wheel side's compliance between wheels
    /// `j` and `l` at harmonic `k` (`g_k + 1/k_H` on the diagonal for unsprung wheels, a car's
    /// 4×4 receptance plus `1/k_H` for sprung ones), `None` where it is zero.
    pub(crate) fn new(
        grid: &Grid,
        tables: &Tables,
        points: &[Point],
        compliance: &dyn Fn(usize, usize, usize) -> Option<c64>,
    ) -> Self {
        let s = &tables.offsets;
        let j_n = s.len();
        // Distinct separations Δ = s_l − s_j.
        let mut deltas: Vec<f64> = Vec::new();
        let mut index = vec![0usize; j_n * j_n];
        for j in 0..j_n {
            for l in 0..j_n {
                let d = s[l] - s[j];
                let pos = deltas.iter().position(|&x| (x - d).abs() < 1e-9);
                index[j * j_n + l] = pos.unwrap_or_else(|| {
                    deltas.push(d);
                    deltas.len() - 1
                });
            }
        }
        let nd = deltas.len();
        let slots = grid.slots();
        // Fixed chunks reduced in order: the blocks do not depend on the thread count.
        let per = PRECOND_CHUNK;
        // Each chunk's partial sums cover only the slots of its points' bands.
        let partial: Vec<(usize, Vec<c64>)> = points
            .par_chunks(per)
            .map(|chunk| {
                let kk = grid.k_max as i64;
                let active = || chunk.iter().filter(|p| p.m_lo <= p.m_hi);
                let (Some(lo), Some(hi)) = (
                    active().map(|p| p.m_lo).min(),
                    active().map(|p| p.m_hi).max(),
                ) else {
                    return (0, Vec::new());
                };
                let first = (lo + kk) as usize;
                let mut acc = vec![ZERO; (hi - lo + 1) as usize * nd];
                let mut rho = vec![ZERO; slots];
                let mut e = vec![ZERO; nd];
                let mut g = Vec::new();
                for pt in active() {
                    for (ed, &d) in e.iter_mut().zip(&deltas) {
                        *ed = c64::from_polar(1.0, pt.omega * d / grid.c);
                    }
                    self_receptance_terms(grid, pt, &mut g, &mut rho);
                    for k in pt.m_lo..=pt.m_hi {
                        let slot = (k + kk) as usize;
                        let r = rho[slot];
                        let at = slot - first;
                        let row = &mut acc[at * nd..(at + 1) * nd];
                        for (a, ed) in row.iter_mut().zip(&e) {
                            *a += r * ed;
                        }
                    }
                }
                (first, acc)
            })
            .collect();
        let mut acc = vec![ZERO; slots * nd];
        for (first, part) in partial {
            for (a, v) in acc[first * nd..].iter_mut().zip(part) {
                *a += v;
            }
        }
        let kk = grid.k_max;
        let inv = (1..=kk)
            .map(|k| {
                let mut c = Mat::<c64>::zeros(j_n, j_n);
                for j in 0..j_n {
                    for l in 0..j_n {
                        let di = index[j * j_n + l];
                        let d = deltas[di];
                        let ph = c64::from_polar(1.0, -2.0 * PI * k as f64 * d / grid.span);
                        let pos = acc[(kk + k) * nd + di] * ph;
                        let neg = (acc[(kk - k) * nd + di] * ph.conj()).conj();
                        c[(j, l)] = pos + neg;
                        if let Some(v) = compliance(k, j, l) {
                            c[(j, l)] += v;
                        }
                    }
                }
                super::dense::Lu::new(c).inverse()
            })
            .collect();
        BlockPreconditioner {
            wheels: j_n,
            k_max: kk,
            inv,
        }
    }

    /// Applies the inverse blocks to `x` (layout `x[j·K + k − 1]`).
    pub(crate) fn apply(&self, x: &[c64]) -> Vec<c64> {
        let (j_n, k_n) = (self.wheels, self.k_max);
        let mut out = vec![ZERO; x.len()];
        for k in 0..k_n {
            let m = &self.inv[k];
            for j in 0..j_n {
                let mut acc = ZERO;
                for l in 0..j_n {
                    acc += m[(j, l)] * x[l * k_n + k];
                }
                out[j * k_n + k] = acc;
            }
        }
        out
    }
}
