//! Preconditioner of the wheel-force system: overlapping windows of consecutive harmonics, each
//! a dense block over all wheels and the window's harmonics (restricted additive Schwarz).
//!
//! Block `(k, m)` of a window holds the mean receptances between harmonics `k` and `m` of all
//! wheel pairs, `Σ_ω c_km(ω)·e^{iω(s_l − s_j)/c}·e^{i2π(k·s_j − m·s_l)/L}` (and the mirrored
//! `−k, −m` term), plus the wheel and contact compliance on `k = m` (for sprung cars the 4×4
//! car blocks). It carries the full wheel–wheel dynamic coupling of each harmonic and the
//! parametric coupling between neighbouring harmonics (span and slab passing, which couple `k`
//! with `k ± 1, ±2, …`); the coupling beyond a window and the mirror coupling between `k` and
//! `−m` are left to the Krylov iteration. The self terms `k = m` are summed over the whole band,
//! as the operator has them; the coupling between different harmonics only over the harmonics
//! within `|β_k| ≤` [`BETA_FRACTION`]`·2π/d` of each ω: the free-rail receptance `Ĝ_k` falls as
//! `β⁻⁴`, so the rest adds little to the blocks (method.md §4).

use std::f64::consts::PI;

use faer::Mat;
use num_complex::Complex64 as c64;
use rayon::prelude::*;

use super::cell::{Grid, Point, Tables, coupling_terms, self_receptance_terms};
use super::dense::Lu;

const ZERO: c64 = c64::new(0.0, 0.0);
/// Grid points per parallel work item of the self-term sums.
const PRECOND_CHUNK: usize = 256;
/// Harmonics each window keeps (its core).
pub(crate) const CORE: usize = 8;
/// Harmonics a window adds on each side of its core.
pub(crate) const OVERLAP: usize = 2;
/// The coupling between different harmonics is summed over the harmonics with
/// `|β_k| ≤ BETA_FRACTION·2π/d` at each ω (the self terms over the whole band).
pub(crate) const BETA_FRACTION: f64 = 0.15;

/// The highest harmonic that lies in a window: twice the highest irregularity order plus a
/// core, at most `K`. The wheel forces and their coupling are strongest around the excited
/// harmonics; above them each harmonic gets a block of its own (all wheels, one harmonic), as the
/// plain block preconditioner has. Measured: windows over all 209 harmonics of the DBB preset
/// take 4 iterations, windows up to 100 Hz (104 harmonics) 5, up to 50 Hz 12 (as without
/// windows); RPFS and SSFS take 11 and 10 with or without; at 20 km/h (1 253 harmonics) the DBB
/// and RPFS take 2 and 3 either way, and windows over all harmonics cost 92 MB.
pub(crate) fn windowed(k_max: usize, max_order: usize) -> usize {
    (2 * max_order + CORE).min(k_max)
}

/// Windows, harmonics per window and single-harmonic blocks for `K` harmonics and the highest
/// irregularity order.
pub(crate) fn windows(k_max: usize, max_order: usize) -> (usize, usize, usize) {
    let k_win = windowed(k_max, max_order);
    (
        k_win.div_ceil(CORE),
        k_max.min(CORE + 2 * OVERLAP),
        k_max - k_win,
    )
}

/// One window: harmonics `lo..lo + len` (1-based), of which `core` (a range of them) is kept.
struct Window {
    lo: usize,
    len: usize,
    core: std::ops::Range<usize>,
    lu: Lu,
}

/// The factored windows.
pub(crate) struct BlockPreconditioner {
    wheels: usize,
    k_max: usize,
    windows: Vec<Window>,
}

impl BlockPreconditioner {
    /// Builds the windows; `compliance(k, j, l)` is the wheel side's compliance between wheels
    /// `j` and `l` at harmonic `k` (`g_k + 1/k_H` on the diagonal for unsprung wheels, a car's
    /// 4×4 receptance plus `1/k_H` for sprung ones), `None` where it is zero.
    pub(crate) fn new(
        grid: &Grid,
        tables: &Tables,
        points: &[Point],
        compliance: &(dyn Fn(usize, usize, usize) -> Option<c64> + Sync),
    ) -> Self {
        let (core_n, overlap) = (CORE, OVERLAP);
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
        let kk = grid.k_max;
        let slots = grid.slots();
        // The self terms of every harmonic slot over the whole band, as the operator has them:
        // fixed chunks of points reduced in order, so the sums do not depend on the thread
        // count.
        // Each chunk's partial sums cover only the slots of its points' bands.
        let partial: Vec<(usize, Vec<c64>)> = points
            .par_chunks(PRECOND_CHUNK)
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
        let mut diag = vec![ZERO; slots * nd];
        for (first, part) in partial {
            for (a, v) in diag[first * nd..].iter_mut().zip(part) {
                *a += v;
            }
        }
        // Windows: cores of `core_n` harmonics, extended by `overlap` on each side.
        let k_win = windowed(kk, grid.max_order);
        let mut spans = Vec::new();
        let mut start = 1;
        while start <= k_win {
            let end = (start + core_n - 1).min(k_win);
            let lo = start.saturating_sub(overlap).max(1);
            let hi = (end + overlap).min(kk);
            spans.push((lo, hi - lo + 1, (start - lo)..(end - lo + 1)));
            start = end + 1;
        }
        spans.extend((k_win + 1..=kk).map(|k| (k, 1, 0..1)));
        // Only points whose harmonics near β = 0 reach a window's couple harmonics (the points
        // are in ascending ω).
        let reach = (k_win + overlap) as f64 + BETA_FRACTION * grid.n as f64 + 1.0;
        let points = &points[..points.partition_point(|p| p.omega / grid.omega0 <= reach)];
        // Each point's harmonics near β = 0 (signed, inside its band).
        let half = BETA_FRACTION * grid.n as f64;
        let near: Vec<(i64, i64)> = points
            .iter()
            .map(|pt| {
                let centre = pt.omega / grid.omega0;
                let lo = ((centre - half).ceil() as i64).max(pt.m_lo);
                let hi = ((centre + half).floor() as i64).min(pt.m_hi);
                (lo, hi)
            })
            .collect();
        let phases: Vec<Vec<c64>> = points
            .par_iter()
            .map(|pt| {
                deltas
                    .iter()
                    .map(|&d| c64::from_polar(1.0, pt.omega * d / grid.c))
                    .collect()
            })
            .collect();
        // One work item per window, each summing over all points in order: the blocks do not
        // depend on the thread count.
        let windows = spans
            .into_par_iter()
            .map(|(lo, len, core)| {
                let (lo_i, hi_i) = (lo as i64, (lo + len - 1) as i64);
                // acc[sign][(a·len + b)·nd + Δ] for the slot pairs (±k, ±m).
                let mut acc = [vec![ZERO; len * len * nd], vec![ZERO; len * len * nd]];
                let mut ks = Vec::with_capacity(len);
                let mut terms = vec![ZERO; len * len];
                // A single harmonic has no coupling to sum.
                let coupled = if len > 1 { points.len() } else { 0 };
                for ((pt, &(nlo, nhi)), e) in points.iter().zip(&near).zip(&phases).take(coupled) {
                    if nlo > nhi {
                        continue;
                    }
                    for (sign, acc) in [1i64, -1].into_iter().zip(acc.iter_mut()) {
                        // The window's harmonics whose slot `sign·k` lies near β = 0 here.
                        let clip = |lo: i64, hi: i64| {
                            if sign > 0 {
                                (lo.max(lo_i), hi.min(hi_i))
                            } else {
                                ((-hi).max(lo_i), (-lo).min(hi_i))
                            }
                        };
                        let (n0, n1) = clip(nlo, nhi);
                        if n0 > n1 {
                            continue;
                        }
                        ks.clear();
                        ks.extend((n0..=n1).map(|k| sign * k));
                        let m = ks.len();
                        coupling_terms(grid, pt, &ks, &mut terms[..m * m]);
                        let off = (n0 - lo_i) as usize;
                        for a in 0..m {
                            for b in 0..m {
                                if a != b {
                                    let at = ((off + a) * len + off + b) * nd;
                                    let t = terms[a * m + b];
                                    for (v, ed) in acc[at..at + nd].iter_mut().zip(e) {
                                        *v += t * ed;
                                    }
                                }
                            }
                        }
                    }
                }
                let dim = len * j_n;
                // e^{i2πk·s_j/L} for the window's harmonics, `a·J + j`.
                let wheel: Vec<c64> = (0..len)
                    .flat_map(|a| {
                        s.iter().map(move |&sj| {
                            c64::from_polar(1.0, 2.0 * PI * (lo + a) as f64 * sj / grid.span)
                        })
                    })
                    .collect();
                let mut c = Mat::<c64>::zeros(dim, dim);
                for a in 0..len {
                    for b in 0..len {
                        let at = (a * len + b) * nd;
                        for j in 0..j_n {
                            for l in 0..j_n {
                                let di = index[j * j_n + l];
                                let ph = wheel[a * j_n + j] * wheel[b * j_n + l].conj();
                                let mut v =
                                    acc[0][at + di] * ph + (acc[1][at + di] * ph.conj()).conj();
                                if a == b {
                                    let k = lo + a;
                                    v += diag[(kk + k) * nd + di] * ph
                                        + (diag[(kk - k) * nd + di] * ph.conj()).conj();
                                    if let Some(w) = compliance(lo + a, j, l) {
                                        v += w;
                                    }
                                }
                                c[(a * j_n + j, b * j_n + l)] = v;
                            }
                        }
                    }
                }
                Window {
                    lo,
                    len,
                    core,
                    lu: Lu::new(c),
                }
            })
            .collect();
        BlockPreconditioner {
            wheels: j_n,
            k_max: kk,
            windows,
        }
    }

    /// Applies the windows to `x` (layout `x[j·K + k − 1]`): each window solves its block for
    /// the residual on its harmonics and keeps the result on its core.
    pub(crate) fn apply(&self, x: &[c64]) -> Vec<c64> {
        let (j_n, k_n) = (self.wheels, self.k_max);
        let mut out = vec![ZERO; x.len()];
        for w in &self.windows {
            let rhs = Mat::<c64>::from_fn(w.len * j_n, 1, |i, _| {
                let (a, j) = (i / j_n, i % j_n);
                x[j * k_n + w.lo + a - 1]
            });
            let y = w.lu.solve(&rhs);
            for a in w.core.clone() {
                for j in 0..j_n {
                    out[j * k_n + w.lo + a - 1] = y[(a * j_n + j, 0)];
                }
            }
        }
        out
    }
}
