//! Preconditioner of the wheel-force system: overlapping windows of harmonics, each a dense
//! block over all wheels and the window's harmonics (restricted additive Schwarz).
//!
//! Block `(k, m)` of a window holds the mean receptances between harmonics `k` and `m` of all
//! wheel pairs, `Σ_ω c_km(ω)·e^{iω(s_l − s_j)/c}·e^{i2π(k·s_j − m·s_l)/L}` (and the mirrored
//! `−k, −m` term), plus the wheel and contact compliance on `k = m` (for sprung cars the 4×4
//! car blocks). It carries the full wheel–wheel dynamic coupling of each harmonic and the
//! parametric coupling between the window's harmonics; the coupling beyond a window and the
//! mirror coupling between `k` and `−m` are left to the Krylov iteration. The self terms
//! `k = m` are summed over the harmonics within `|β_k| ≤` [`SELF_BETA`]`·2π/d` of each ω, the
//! coupling between different harmonics over those within `|β_k| ≤ β_f·2π/d`: the free-rail
//! receptance `Ĝ_k` falls as `β⁻⁴`, so the rest adds little to the blocks (method.md §4).
//!
//! Two families of windows:
//!
//! - **Contiguous** windows of consecutive harmonics carry the span passing, which couples `k`
//!   with `k ± 1, ±2, …` (the girder and bearings vary along the span).
//! - **Comb** windows, for a track of `n_s` floating slabs per span, carry the slab passing,
//!   which couples `k` with `k ± n_s, ±2n_s, …`: each window holds harmonics of one residue
//!   modulo `n_s`.
//!
//! With both, the preconditioner is `M⁻¹ = M_c⁻¹ + M_s⁻¹ − D⁻¹` on the harmonics the comb
//! windows keep, `D` the single-harmonic `J×J` blocks: inclusion–exclusion, which is exact when
//! the operator's coupling lies within either family's windows alone, and right to first order
//! in the coupling when it lies in both.

use std::f64::consts::PI;

use faer::Mat;
use num_complex::Complex64 as c64;
use rayon::prelude::*;

use super::cell::{CouplingColumn, Grid, Point, Tables, coupling_terms, self_receptance_terms};
use super::dense::Lu;

const ZERO: c64 = c64::new(0.0, 0.0);
/// Grid points per parallel work item of the self-term sums.
const PRECOND_CHUNK: usize = 256;
/// Harmonics each window keeps (its core).
pub(crate) const CORE: usize = 8;
/// Harmonics a window adds on each side of its core.
pub(crate) const OVERLAP: usize = 2;
/// The coupling between different harmonics is summed over the harmonics with
/// `|β_k| ≤ BETA_FRACTION·2π/d` at each ω.
pub(crate) const BETA_FRACTION: f64 = 0.15;
/// The self terms are summed over the harmonics with `|β_k| ≤ SELF_BETA·2π/d` at each ω (a
/// third of the default band `3·2π/d`).
pub(crate) const SELF_BETA: f64 = 1.0;

/// The highest harmonic that lies in a window: twice the highest irregularity order plus a
/// core, at most `K`. The wheel forces and their coupling are strongest around the excited
/// harmonics; above them each harmonic gets a block of its own (all wheels, one harmonic), as the
/// plain block preconditioner has. Measured: windows over all 209 harmonics of the DBB preset
/// take 4 iterations, windows up to 100 Hz (104 harmonics) 5, up to 50 Hz 12 (as without
/// windows); RPFS and SSFS took 11 and 10 with or without (before the comb windows); at 20 km/h (1 253 harmonics) the DBB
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

/// Harmonics of one residue (teeth) each comb window keeps.
pub(crate) const COMB_CORE: usize = 4;
/// Teeth a comb window adds on each side of its core.
pub(crate) const COMB_OVERLAP: usize = 2;
/// The comb windows' coupling is summed over the harmonics with `|β_k| ≤ COMB_BETA·2π/d`:
/// wider than the contiguous windows' band, since their harmonics lie `n_s` apart.
pub(crate) const COMB_BETA: f64 = 0.25;

/// The spacing `n_s` of the comb windows for a track of `slabs` floating slabs per span and `n`
/// fasteners per span: `None` without a slab layer, for one slab per span (the span passing
/// is then the slab passing), and for slabs so short that two harmonics `n_s` apart never lie in
/// the coupling band together (sleepers: the slab passing is the fastener passing, whose
/// coupling is weak, method.md §4).
pub(crate) fn comb(slabs: Option<usize>, n: usize) -> Option<usize> {
    slabs.filter(|&n_s| n_s >= 2 && n_s as f64 <= COMB_BETA * n as f64)
}

/// Comb windows, teeth per window (at most) and single-harmonic blocks subtracted, for `K`
/// harmonics, the highest irregularity order and the comb spacing (the cost model's count of
/// what [`BlockPreconditioner::new`] builds).
pub(crate) fn comb_windows(
    k_max: usize,
    max_order: usize,
    n_s: Option<usize>,
) -> (usize, usize, usize) {
    let Some(n_s) = n_s else {
        return (0, 0, 0);
    };
    let k_win = windowed(k_max, max_order);
    let windows: usize = (1..=n_s.min(k_win))
        .map(|r| ((k_win - r) / n_s + 1).div_ceil(COMB_CORE))
        .sum();
    let teeth = (k_max / n_s + 1).min(COMB_CORE + 2 * COMB_OVERLAP);
    (windows, teeth, k_win)
}

/// A window's harmonics (1-based, ascending) and the positions among them it keeps.
struct Span {
    hs: Vec<usize>,
    core: Vec<usize>,
}

/// Windows over `teeth` (ascending harmonics): cores of `core` consecutive teeth up to the
/// harmonic `k_win`, each extended by `overlap` teeth on each side (up to the last tooth).
fn spans_over(teeth: &[usize], k_win: usize, core: usize, overlap: usize) -> Vec<Span> {
    let kept = teeth.partition_point(|&t| t <= k_win);
    let mut spans = Vec::new();
    let mut start = 0;
    while start < kept {
        let end = (start + core).min(kept);
        let lo = start.saturating_sub(overlap);
        let hi = (end + overlap).min(teeth.len());
        spans.push(Span {
            hs: teeth[lo..hi].to_vec(),
            core: (start - lo..end - lo).collect(),
        });
        start = end;
    }
    spans
}

/// Contiguous windows: cores of [`CORE`] harmonics up to `k_win`, each extended by
/// [`OVERLAP`] on each side, then one single-harmonic block per harmonic above.
fn contiguous_spans(k_max: usize, k_win: usize) -> Vec<Span> {
    let harmonics: Vec<usize> = (1..=k_max).collect();
    let mut spans = spans_over(&harmonics, k_win, CORE, OVERLAP);
    spans.extend(single_spans(k_win + 1..=k_max));
    spans
}

/// Comb windows: for every residue `r` modulo `n_s`, the teeth `r, r + n_s, …` up to `k_win`
/// in cores of [`COMB_CORE`], each extended by [`COMB_OVERLAP`] teeth (up to `K`) on each side.
fn comb_spans(k_max: usize, k_win: usize, n_s: usize) -> Vec<Span> {
    (1..=n_s.min(k_win))
        .flat_map(|r| {
            let teeth: Vec<usize> = (r..=k_max).step_by(n_s).collect();
            spans_over(&teeth, k_win, COMB_CORE, COMB_OVERLAP)
        })
        .collect()
}

fn single_spans(ks: std::ops::RangeInclusive<usize>) -> impl Iterator<Item = Span> {
    ks.map(|k| Span {
        hs: vec![k],
        core: vec![0],
    })
}

/// One factored window.
struct Window {
    /// The window's harmonics (1-based, ascending).
    hs: Vec<usize>,
    /// Positions in `hs` of the harmonics the window keeps.
    core: Vec<usize>,
    lu: Lu,
}

impl Window {
    /// Solves the window's block for the residual `x` (layout `x[j·K + k − 1]`) on its
    /// harmonics: the solution on its core, `a·J + j` for the `a`-th kept harmonic.
    fn solve(&self, x: &[c64], j_n: usize, k_n: usize) -> Vec<c64> {
        let rhs = Mat::<c64>::from_fn(self.hs.len() * j_n, 1, |i, _| {
            let (a, j) = (i / j_n, i % j_n);
            x[j * k_n + self.hs[a] - 1]
        });
        let y = self.lu.solve(&rhs);
        self.core
            .iter()
            .flat_map(|&a| (0..j_n).map(move |j| (a, j)))
            .map(|(a, j)| y[(a * j_n + j, 0)])
            .collect()
    }
}

/// The factored windows.
pub(crate) struct BlockPreconditioner {
    wheels: usize,
    k_max: usize,
    /// The contiguous windows, whose cores cover every harmonic once.
    windows: Vec<Window>,
    /// The comb windows, whose cores cover the harmonics up to `k_win` once (empty without a
    /// comb).
    comb: Vec<Window>,
    /// The single-harmonic blocks of the harmonics the comb windows keep, subtracted.
    singles: Vec<Window>,
}

impl BlockPreconditioner {
    /// Builds the windows; `compliance(k, j, l)` is the wheel side's compliance between wheels
    /// `j` and `l` at harmonic `k` (`g_k + 1/k_H` on the diagonal for unsprung wheels, a car's
    /// 4×4 receptance plus `1/k_H` for sprung ones), `None` where it is zero; `comb` is the
    /// spacing `n_s` of the comb windows ([`comb`]).
    pub(crate) fn new(
        grid: &Grid,
        tables: &Tables,
        points: &[Point],
        comb: Option<usize>,
        compliance: &(dyn Fn(usize, usize, usize) -> Option<c64> + Sync),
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
        let kk = grid.k_max;
        let slots = grid.slots();
        // The self terms of every harmonic slot over the harmonics near β = 0 of each point:
        // fixed chunks of points reduced in order, so the sums do not depend on the thread
        // count.
        // Each chunk's partial sums cover only the slots of its points' bands.
        // The separations' phases e^{iωΔ/c} at every point, for the self terms and the
        // coupling sums.
        let phases: Vec<Vec<c64>> = points
            .par_iter()
            .map(|pt| {
                deltas
                    .iter()
                    .map(|&d| c64::from_polar(1.0, pt.omega * d / grid.c))
                    .collect()
            })
            .collect();
        let partial: Vec<(usize, Vec<c64>)> = points
            .par_chunks(PRECOND_CHUNK)
            .zip(phases.par_chunks(PRECOND_CHUNK))
            .map(|(chunk, chunk_phases)| {
                let kk = grid.k_max as i64;
                let active = || {
                    chunk
                        .iter()
                        .zip(chunk_phases)
                        .filter(|(p, _)| p.m_lo <= p.m_hi)
                };
                let (Some(lo), Some(hi)) = (
                    active().map(|(p, _)| p.m_lo).min(),
                    active().map(|(p, _)| p.m_hi).max(),
                ) else {
                    return (0, Vec::new());
                };
                let first = (lo + kk) as usize;
                let mut acc = vec![ZERO; (hi - lo + 1) as usize * nd];
                let mut rho = vec![ZERO; slots];
                for (pt, e) in active() {
                    // The slots near β = 0 (the rest of the band adds `Ĝ_k/c ∝ β⁻⁴`).
                    let (lo, hi) = near_beta_zero(grid, pt, SELF_BETA);
                    self_receptance_terms(grid, pt, lo..=hi, &mut rho);
                    for k in lo..=hi {
                        let slot = (k + kk) as usize;
                        let r = rho[slot];
                        let at = slot - first;
                        let row = &mut acc[at * nd..(at + 1) * nd];
                        for (a, ed) in row.iter_mut().zip(e) {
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
        let k_win = windowed(kk, grid.max_order);
        let families = [
            (contiguous_spans(kk, k_win), BETA_FRACTION),
            match comb {
                Some(n_s) => (comb_spans(kk, k_win, n_s), COMB_BETA),
                None => (Vec::new(), COMB_BETA),
            },
            match comb {
                Some(_) => (single_spans(1..=k_win).collect(), 0.0),
                None => (Vec::new(), 0.0),
            },
        ];
        // The highest harmonic any window couples: only points whose harmonics near β = 0
        // reach it take part in the coupling sums (the points are in ascending ω).
        let reach = |spans: &[Span], beta: f64| {
            let top = spans
                .iter()
                .filter(|w| w.hs.len() > 1)
                .filter_map(|w| w.hs.last())
                .max()
                .copied()
                .unwrap_or(0);
            top as f64 + beta * grid.n as f64 + 1.0
        };
        let reached = |spans: &[Span], beta: f64| {
            let r = reach(spans, beta);
            points.partition_point(|p| p.omega / grid.omega0 <= r)
        };
        let [windows, comb, singles] = families.map(|(spans, beta)| {
            let points = &points[..reached(&spans, beta)];
            // Each point's harmonics near β = 0 (signed, inside its band).
            let near: Vec<(i64, i64)> = points
                .iter()
                .map(|pt| near_beta_zero(grid, pt, beta))
                .collect();
            // One work item per window, each summing over all points in order: the blocks do
            // not depend on the thread count.
            spans
                .into_par_iter()
                .map(|span| {
                    let acc = coupling_sums(grid, tables, points, &near, &phases, &span.hs, nd);
                    let len = span.hs.len();
                    let dim = len * j_n;
                    // e^{i2πk·s_j/L} for the window's harmonics, `a·J + j`.
                    let wheel: Vec<c64> = span
                        .hs
                        .iter()
                        .flat_map(|&h| {
                            s.iter().map(move |&sj| {
                                c64::from_polar(1.0, 2.0 * PI * h as f64 * sj / grid.span)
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
                                        let k = span.hs[a];
                                        v += diag[(kk + k) * nd + di] * ph
                                            + (diag[(kk - k) * nd + di] * ph.conj()).conj();
                                        if let Some(w) = compliance(k, j, l) {
                                            v += w;
                                        }
                                    }
                                    c[(a * j_n + j, b * j_n + l)] = v;
                                }
                            }
                        }
                    }
                    Window {
                        hs: span.hs,
                        core: span.core,
                        lu: Lu::new(c),
                    }
                })
                .collect::<Vec<_>>()
        });
        BlockPreconditioner {
            wheels: j_n,
            k_max: kk,
            windows,
            comb,
            singles,
        }
    }

    /// Applies the windows to `x` (layout `x[j·K + k − 1]`): each window solves its block for
    /// the residual on its harmonics and keeps the result on its core; with a comb, the comb
    /// windows' results are added and the single-harmonic blocks' subtracted.
    pub(crate) fn apply(&self, x: &[c64]) -> Vec<c64> {
        let (j_n, k_n) = (self.wheels, self.k_max);
        let families = [
            (&self.windows, 1.0),
            (&self.comb, 1.0),
            (&self.singles, -1.0),
        ];
        // The windows are solved side by side and their results added in a fixed order, so the
        // sum does not depend on the thread count.
        let solved: Vec<(&Window, f64, Vec<c64>)> = families
            .into_iter()
            .flat_map(|(ws, sign)| ws.iter().map(move |w| (w, sign)))
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|(w, sign)| (w, sign, w.solve(x, j_n, k_n)))
            .collect();
        let mut out = vec![ZERO; x.len()];
        for (w, sign, y) in solved {
            for (i, &a) in w.core.iter().enumerate() {
                for j in 0..j_n {
                    out[j * k_n + w.hs[a] - 1] += sign * y[i * j_n + j];
                }
            }
        }
        out
    }
}

/// The harmonics `lo..=hi` of `pt`'s band with `|β_k| ≤ fraction·2π/d` (signed; empty when
/// `lo > hi`).
fn near_beta_zero(grid: &Grid, pt: &Point, fraction: f64) -> (i64, i64) {
    let centre = pt.omega / grid.omega0;
    let half = fraction * grid.n as f64;
    let lo = ((centre - half).ceil() as i64).max(pt.m_lo);
    let hi = ((centre + half).floor() as i64).min(pt.m_hi);
    (lo, hi)
}

/// The coupling sums of one window: `acc[sign][(a·len + b)·nd + Δ]` for the slot pairs
/// `(±k, ±m)`, `k = hs[a] ≠ m = hs[b]`, over the points where both lie near β = 0.
fn coupling_sums(
    grid: &Grid,
    tables: &Tables,
    points: &[Point],
    near: &[(i64, i64)],
    phases: &[Vec<c64>],
    hs: &[usize],
    nd: usize,
) -> [Vec<c64>; 2] {
    let len = hs.len();
    let mut acc = [vec![ZERO; len * len * nd], vec![ZERO; len * len * nd]];
    // A single harmonic has no coupling to sum.
    if len < 2 {
        return acc;
    }
    let mut ks = Vec::with_capacity(len);
    let mut at_k = Vec::with_capacity(len);
    let mut terms = vec![ZERO; len * len];
    let mut cols: Vec<CouplingColumn> = Vec::with_capacity(len);
    for ((pt, &(nlo, nhi)), e) in points.iter().zip(near).zip(phases) {
        if nlo > nhi {
            continue;
        }
        for (sign, acc) in [1i64, -1].into_iter().zip(acc.iter_mut()) {
            // The window's harmonics whose slot `sign·k` lies near β = 0 here.
            ks.clear();
            at_k.clear();
            for (a, &h) in hs.iter().enumerate() {
                let k = sign * h as i64;
                if (nlo..=nhi).contains(&k) {
                    ks.push(k);
                    at_k.push(a);
                }
            }
            let m = ks.len();
            if m < 2 {
                continue;
            }
            coupling_terms(grid, tables, pt, &ks, &mut cols, &mut terms[..m * m]);
            for a in 0..m {
                for b in 0..m {
                    if a != b {
                        let at = (at_k[a] * len + at_k[b]) * nd;
                        let t = terms[a * m + b];
                        for (v, ed) in acc[at..at + nd].iter_mut().zip(e) {
                            *v += t * ed;
                        }
                    }
                }
            }
        }
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The harmonics each family keeps, with multiplicity.
    fn kept(spans: &[Span]) -> Vec<usize> {
        let mut k: Vec<usize> = spans
            .iter()
            .flat_map(|s| s.core.iter().map(|&a| s.hs[a]))
            .collect();
        k.sort_unstable();
        k
    }

    /// The contiguous cores cover every harmonic once and the comb cores every harmonic up to
    /// `k_win` once; a comb window is one residue in steps of `n_s` and holds its core's
    /// neighbouring teeth; the cost model counts what is built.
    #[test]
    fn window_families_cover_each_harmonic_once() {
        for (k_max, max_order, n_s) in [
            (209, 63, 6),
            (209, 63, 7),
            (1253, 63, 6),
            (30, 40, 7),
            (5, 1, 6),
        ] {
            let k_win = windowed(k_max, max_order);
            let contiguous = contiguous_spans(k_max, k_win);
            assert_eq!(kept(&contiguous), (1..=k_max).collect::<Vec<_>>());
            for s in &contiguous {
                assert!(s.hs.windows(2).all(|w| w[1] == w[0] + 1));
                assert!(s.hs.len() <= CORE + 2 * OVERLAP);
            }
            let comb = comb_spans(k_max, k_win, n_s);
            assert_eq!(kept(&comb), (1..=k_win).collect::<Vec<_>>());
            for s in &comb {
                assert!(s.hs.windows(2).all(|w| w[1] == w[0] + n_s));
                assert!(*s.hs.last().unwrap() <= k_max);
                let (first, last) = (s.core[0], *s.core.last().unwrap());
                assert_eq!(first, COMB_OVERLAP.min(s.hs[first].div_ceil(n_s) - 1));
                assert!(s.hs.len() - 1 - last <= COMB_OVERLAP);
            }
            let (n_comb, teeth, subtracted) = comb_windows(k_max, max_order, Some(n_s));
            assert_eq!(n_comb, comb.len());
            assert_eq!(teeth, comb.iter().map(|s| s.hs.len()).max().unwrap());
            assert_eq!(subtracted, k_win);
            assert_eq!(comb_windows(k_max, max_order, None), (0, 0, 0));
        }
    }

    /// Comb windows only where the slab passing couples harmonics inside the coupling band.
    #[test]
    fn comb_only_for_several_slabs_a_span() {
        assert_eq!(comb(Some(6), 60), Some(6));
        assert_eq!(comb(Some(7), 56), Some(7));
        assert_eq!(comb(Some(1), 60), None, "one slab a span: the span passing");
        assert_eq!(comb(Some(60), 60), None, "sleepers: the fastener passing");
        assert_eq!(comb(None, 60), None, "no slab layer");
    }
}
