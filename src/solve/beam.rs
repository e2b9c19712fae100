//! Exact dynamic stiffness of Euler–Bernoulli beams and a block-tridiagonal solver for a free
//! beam with grounded springs, giving receptances between its nodes.
//!
//! Nodes carry two degrees of freedom (downward displacement `w`, rotation `θ = dw/dx`). The
//! element matrix comes from the four solutions `cos λx, sin λx, cosh λx, sinh λx` with
//! `λ⁴ = mω²/EI*`; near `λℓ → 0` it falls back to the static stiffness minus `ω²` times the
//! consistent mass, which it equals to `O((λℓ)⁸)`.

use num_complex::Complex64 as c64;

/// Below this `|λℓ|` the element uses `K₀ − ω²M` (the exact formula loses digits as `(λℓ)⁻⁴`).
const SMALL_ARGUMENT: f64 = 0.05;

/// 4×4 dynamic stiffness of a beam element of length `l` (DOFs `w₁, θ₁, w₂, θ₂`).
#[cfg(test)]
pub(crate) fn element_stiffness(ei: c64, mass: f64, omega: f64, l: f64) -> [[c64; 4]; 4] {
    let lam = (mass * omega * omega / ei).powf(0.25);
    element_stiffness_with(ei, mass, omega, lam, l)
}

/// [`element_stiffness`] with the wavenumber `λ = (mω²/EI*)^{1/4}` given.
fn element_stiffness_with(ei: c64, mass: f64, omega: f64, lam: c64, l: f64) -> [[c64; 4]; 4] {
    let a = lam * l;
    if a.norm() < SMALL_ARGUMENT {
        let k = ei / (l * l * l);
        let s = [
            [12.0, 6.0 * l, -12.0, 6.0 * l],
            [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
            [-12.0, -6.0 * l, 12.0, -6.0 * l],
            [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
        ];
        let mm = mass * l / 420.0 * omega * omega;
        let m = [
            [156.0, 22.0 * l, 54.0, -13.0 * l],
            [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
            [54.0, 13.0 * l, 156.0, -22.0 * l],
            [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
        ];
        let mut out = [[c64::new(0.0, 0.0); 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                out[i][j] = k * s[i][j] - mm * m[i][j];
            }
        }
        return out;
    }
    let (c, s, ch, sh) = (a.cos(), a.sin(), a.cosh(), a.sinh());
    let delta = 1.0 - c * ch;
    let f = ei / delta;
    let l1 = lam;
    let l2 = lam * lam;
    let l3 = l2 * lam;
    let k11 = f * l3 * (c * sh + s * ch);
    let k12 = f * l2 * s * sh;
    let k13 = -f * l3 * (s + sh);
    let k14 = f * l2 * (ch - c);
    let k22 = f * l1 * (s * ch - c * sh);
    let k24 = f * l1 * (sh - s);
    [
        [k11, k12, k13, k14],
        [k12, k22, -k14, k24],
        [k13, -k14, k11, -k12],
        [k14, k24, -k12, k22],
    ]
}

type B2 = [[c64; 2]; 2];

const Z: c64 = c64::new(0.0, 0.0);

fn inv2(m: &B2) -> Option<B2> {
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if det.norm() == 0.0 || !det.is_finite() {
        return None;
    }
    let d = 1.0 / det;
    Some([[m[1][1] * d, -m[0][1] * d], [-m[1][0] * d, m[0][0] * d]])
}

fn mul2(a: &B2, b: &B2) -> B2 {
    let mut o = [[Z; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            o[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j];
        }
    }
    o
}

fn mulv(a: &B2, v: [c64; 2]) -> [c64; 2] {
    [
        a[0][0] * v[0] + a[0][1] * v[1],
        a[1][0] * v[0] + a[1][1] * v[1],
    ]
}

fn transpose(a: &B2) -> B2 {
    [[a[0][0], a[1][0]], [a[0][1], a[1][1]]]
}

/// The 2-vectors of the walks of [`BeamLine::receptance`], one per load, split into real and
/// imaginary parts of each component.
struct Walk {
    ar: Vec<f64>,
    ai: Vec<f64>,
    br: Vec<f64>,
    bi: Vec<f64>,
}

impl Walk {
    fn new(n: usize) -> Self {
        Walk {
            ar: vec![0.0; n],
            ai: vec![0.0; n],
            br: vec![0.0; n],
            bi: vec![0.0; n],
        }
    }

    fn set(&mut self, p: usize, v: [c64; 2]) {
        (self.ar[p], self.ai[p], self.br[p], self.bi[p]) = (v[0].re, v[0].im, v[1].re, v[1].im);
    }

    /// `v ← m·v` ([`mulv`]) for the walks `range`.
    fn multiply(&mut self, range: std::ops::Range<usize>, m: &B2) {
        let (ar, ai) = (&mut self.ar[range.clone()], &mut self.ai[range.clone()]);
        let (br, bi) = (&mut self.br[range.clone()], &mut self.bi[range]);
        for (((ar, ai), br), bi) in ar
            .iter_mut()
            .zip(ai.iter_mut())
            .zip(br.iter_mut())
            .zip(bi.iter_mut())
        {
            let [a, b] = mulv(m, [c64::new(*ar, *ai), c64::new(*br, *bi)]);
            (*ar, *ai, *br, *bi) = (a.re, a.im, b.re, b.im);
        }
    }
}

/// A free beam with nodes at fixed positions.
#[derive(Debug, Clone)]
pub(crate) struct BeamLine {
    /// Node positions, strictly increasing.
    pub(crate) x: Vec<f64>,
    /// Distinct element lengths (within 1 nm), each element's matrix computed once per ω.
    lengths: Vec<f64>,
    /// Index into `lengths` of each element.
    length_of: Vec<usize>,
}

impl BeamLine {
    /// A beam with nodes at the given points (merged within 1 µm), each element subdivided into
    /// `subdivision` equal parts.
    pub(crate) fn new(points: &[f64], subdivision: usize) -> Self {
        let mut p: Vec<f64> = points.to_vec();
        p.sort_by(f64::total_cmp);
        let mut x: Vec<f64> = Vec::with_capacity(p.len());
        for v in p {
            if x.last().is_none_or(|&l| v - l > 1e-6) {
                x.push(v);
            }
        }
        let sub = subdivision.max(1);
        if sub > 1 {
            let mut y = Vec::with_capacity(x.len() * sub);
            for w in x.windows(2) {
                for s in 0..sub {
                    y.push(w[0] + (w[1] - w[0]) * s as f64 / sub as f64);
                }
            }
            y.push(*x.last().expect("a beam has nodes"));
            x = y;
        }
        let mut lengths: Vec<f64> = Vec::new();
        let length_of = x
            .windows(2)
            .map(|w| {
                let l = w[1] - w[0];
                lengths
                    .iter()
                    .position(|&v| (v - l).abs() < 1e-9)
                    .unwrap_or_else(|| {
                        lengths.push(l);
                        lengths.len() - 1
                    })
            })
            .collect();
        BeamLine {
            x,
            lengths,
            length_of,
        }
    }

    /// Index of the node at position `p` (within 1 µm).
    pub(crate) fn node(&self, p: f64) -> usize {
        let i = self.x.partition_point(|&v| v < p - 1e-6);
        debug_assert!((self.x[i] - p).abs() <= 1e-6, "no node at {p}");
        i
    }

    /// Receptances `H[o·loads.len() + l]` (row-major `obs × loads`): downward displacement at
    /// node `obs[o]` per unit downward force at node `loads[l]`, with grounded springs `ground`
    /// (node, complex stiffness).
    ///
    /// Returns `None` when the dynamic stiffness is singular (an undamped resonance exactly on
    /// `omega`).
    pub(crate) fn receptance(
        &self,
        ei: c64,
        mass: f64,
        omega: f64,
        ground: &[(usize, c64)],
        loads: &[usize],
        obs: &[usize],
    ) -> Option<Vec<c64>> {
        let n = self.x.len();
        let mut d: Vec<B2> = vec![[[Z; 2]; 2]; n];
        let mut b: Vec<B2> = vec![[[Z; 2]; 2]; n.saturating_sub(1)];
        let lam = (mass * omega * omega / ei).powf(0.25);
        let elements: Vec<[[c64; 4]; 4]> = self
            .lengths
            .iter()
            .map(|&l| element_stiffness_with(ei, mass, omega, lam, l))
            .collect();
        for e in 0..n - 1 {
            let k = &elements[self.length_of[e]];
            for i in 0..2 {
                for j in 0..2 {
                    d[e][i][j] += k[i][j];
                    d[e + 1][i][j] += k[i + 2][j + 2];
                    b[e][i][j] = k[i][j + 2];
                }
            }
        }
        for &(node, k) in ground {
            d[node][0][0] += k;
        }
        // Block LDLᵀ of the block-tridiagonal dynamic stiffness (complex symmetric: the block
        // below the diagonal is Bᵀ) with the Schur complements S^L from the left. Column j of the
        // inverse: G_jj from the backward recursion below, G_ij = up_i·G_{i+1,j} above the
        // diagonal with up_i = −(S^L_i)⁻¹·B_i, and its transpose below: one 2×2 product per node
        // and load.
        let neg = |m: B2| [[-m[0][0], -m[0][1]], [-m[1][0], -m[1][1]]];
        let add = |a: B2, c: B2| {
            [
                [a[0][0] + c[0][0], a[0][1] + c[0][1]],
                [a[1][0] + c[1][0], a[1][1] + c[1][1]],
            ]
        };
        let mut sl_inv: Vec<B2> = vec![[[Z; 2]; 2]; n];
        let mut up: Vec<B2> = vec![[[Z; 2]; 2]; n];
        let mut sl = d[0];
        for i in 1..n {
            sl_inv[i - 1] = inv2(&sl)?;
            up[i - 1] = neg(mul2(&sl_inv[i - 1], &b[i - 1]));
            sl = add(d[i], mul2(&transpose(&b[i - 1]), &up[i - 1]));
        }
        sl_inv[n - 1] = inv2(&sl)?;
        // Diagonal blocks by the backward recursion G_jj = (S^L_j)⁻¹ + up_j·G_{j+1,j+1}·up_jᵀ
        // (free of the cancellation in S^L + S^R − D when the beam is nearly free at low ω).
        let mut diag: Vec<B2> = vec![[[Z; 2]; 2]; n];
        diag[n - 1] = sl_inv[n - 1];
        for j in (0..n - 1).rev() {
            diag[j] = add(
                sl_inv[j],
                mul2(&mul2(&up[j], &diag[j + 1]), &transpose(&up[j])),
            );
        }
        // Every load's column at once, the loads in node order (`order`): sweeping the nodes
        // downwards, the loads at or right of node i carry `u = up_i⋯up_{j−1}·[G_jj]_{·0}` (a
        // suffix of `order`), sweeping upwards the loads left of it carry
        // `w = up_{i−1}ᵀ⋯up_jᵀ·e₀` (a prefix). Each load gets the operations of a walk of its
        // own, in the same order; taking them together makes the node's 2×2 block a scalar
        // broadcast over a vector of loads.
        let nl = loads.len();
        let mut out = vec![Z; obs.len() * nl];
        let mut order: Vec<usize> = (0..nl).collect();
        order.sort_by_key(|&l| loads[l]);
        let node_of: Vec<usize> = order.iter().map(|&l| loads[l]).collect();
        let mut obs_by_node: Vec<(usize, usize)> = obs.iter().copied().zip(0..).collect();
        obs_by_node.sort_unstable();
        let mut v = Walk::new(nl);
        // Downward sweep: loads at or right of node i.
        let mut start = nl;
        let mut next_obs = obs_by_node.len();
        for i in (0..n).rev() {
            if i + 1 < n {
                v.multiply(start..nl, &up[i]);
            }
            while start > 0 && node_of[start - 1] == i {
                start -= 1;
                v.set(start, [diag[i][0][0], diag[i][1][0]]);
            }
            while next_obs > 0 && obs_by_node[next_obs - 1].0 == i {
                next_obs -= 1;
                let row = &mut out[obs_by_node[next_obs].1 * nl..][..nl];
                for p in start..nl {
                    row[order[p]] = c64::new(v.ar[p], v.ai[p]);
                }
            }
        }
        // Upward sweep: loads left of node i, `G_ij = G_ii·w` (first row).
        let mut end = 0;
        let mut next_obs = 0;
        for i in 0..n {
            if i > 0 {
                v.multiply(0..end, &transpose(&up[i - 1]));
            }
            while next_obs < obs_by_node.len() && obs_by_node[next_obs].0 == i {
                let row = &mut out[obs_by_node[next_obs].1 * nl..][..nl];
                let (d0, d1) = (diag[i][0][0], diag[i][0][1]);
                for p in 0..end {
                    row[order[p]] =
                        d0 * c64::new(v.ar[p], v.ai[p]) + d1 * c64::new(v.br[p], v.bi[p]);
                }
                next_obs += 1;
            }
            while end < nl && node_of[end] == i {
                v.set(end, [c64::new(1.0, 0.0), Z]);
                end += 1;
            }
        }
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact element tends to the static stiffness minus ω² times the consistent mass
    /// across the switch-over argument: both branches agree there to O((λℓ)⁸).
    #[test]
    fn exact_element_matches_consistent_mass_near_switch() {
        let (ei, m, l) = (c64::new(2.34e8, 0.0), 2323.2, 0.58);
        // λℓ slightly above the switch: compare exact with K0 − ω²M computed by hand.
        let omega = {
            let a: f64 = 0.06;
            let lam = a / l;
            (lam.powi(4) * ei.re / m).sqrt()
        };
        let k = element_stiffness(ei, m, omega, l);
        let kk = ei.re / (l * l * l);
        let k11 = kk * 12.0 - m * l / 420.0 * omega * omega * 156.0;
        assert!(
            (k[0][0].re - k11).abs() / k11.abs() < 1e-6,
            "{} vs {}",
            k[0][0].re,
            k11
        );
        let k24 = kk * 2.0 * l * l + m * l / 420.0 * omega * omega * 3.0 * l * l;
        assert!((k[1][3].re - k24).abs() / k24.abs() < 1e-6);
    }

    /// A simply supported beam on stiff springs under a static-ish central load deflects
    /// `W·L³/(48·EI)`.
    #[test]
    fn stiff_supported_beam_static_deflection() {
        let (ei, m, len): (f64, f64, f64) = (1.0e9, 1000.0, 10.0);
        let beam = BeamLine::new(&[0.0, 2.5, 5.0, 7.5, 10.0], 1);
        let ground = [(0, c64::new(1e14, 0.0)), (4, c64::new(1e14, 0.0))];
        let mid = beam.node(5.0);
        let h = beam
            .receptance(c64::new(ei, 0.0), m, 1e-3, &ground, &[mid], &[mid])
            .unwrap();
        let expect = len.powi(3) / (48.0 * ei);
        assert!((h[0].re - expect).abs() / expect < 1e-6);
    }

    /// Receptances are symmetric (reciprocity) at any frequency, with damping.
    #[test]
    fn receptance_is_symmetric() {
        let beam = BeamLine::new(&[0.0, 0.3, 1.1, 2.0, 3.3, 5.0], 1);
        let ei = c64::new(2.0e8, 2.0e8 * 0.05);
        let ground = [(1, c64::new(1e8, 2e7)), (4, c64::new(1e8, 2e7))];
        let nodes: Vec<usize> = (0..beam.x.len()).collect();
        for omega in [1.0, 100.0, 900.0] {
            let h = beam
                .receptance(ei, 2000.0, omega, &ground, &nodes, &nodes)
                .unwrap();
            let m = nodes.len();
            for i in 0..m {
                for j in 0..m {
                    let d = (h[i * m + j] - h[j * m + i]).norm() / h[i * m + i].norm().max(1e-30);
                    assert!(d < 1e-8, "H[{i}][{j}] asymmetric at ω = {omega}: {d}");
                }
            }
        }
    }
}
