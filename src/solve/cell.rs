//! The Floquet cell equation on the ω grid and the moving-load products built on it
//! (method.md §3–4).
//!
//! For uniformly spaced fasteners `x_i = (i+½)·d` the phase vectors `e^{−iβ_m x_i}` of all
//! harmonics at one ω are DFT columns, so the cell system is solved once per ω in the DFT basis:
//! with `E = diag(e^{−iβ*x_i})`, `β* = ω/c`, `U = W/√N` the unitary DFT,
//! `Â = U^H E^H (I/k* + R + G_per) E U = diag(1/k* + Λ) + U^H E^H R E U`, where `Λ` are the
//! eigenvalues of the circulant `E^H G_per E`, and `Ã = N·Â⁻¹` maps the folded load vector to the
//! DFT of the fastener forces. A product over all wheels and harmonics then costs one `N×N`
//! matrix–vector product per ω.

use std::f64::consts::PI;
use std::sync::Arc;

use faer::Mat;
use num_complex::Complex64 as c64;
use rustfft::Fft;

use super::SolveError;
use super::cellmat::{ApplyBuffers, CellMatrix, CellMatrixError};
use super::damping::{DampingLaw, Part};
use super::lower::{LowerStructure, N_OBS, PROFILE};
use super::rail::FreeRail;
use super::simd::simd_variants;
use super::syminv::SymmetricInverse;
use crate::model::Design;

const ZERO: c64 = c64::new(0.0, 0.0);

/// The frequency grid and the problem's fixed dimensions.
///
/// The grid is graded (method.md §3): band `b` of [`super::bands::Plan`] has its own ring
/// `n_b` and step `Ω₀/n_b`, and its points carry the band's smooth weight `ψ_b(ω)`. The points
/// of all bands are listed in ascending ω in [`Grid::nodes`].
#[derive(Debug, Clone)]
pub(crate) struct Grid {
    /// Largest ring size `n_B` (the passage window).
    pub(crate) ring: usize,
    /// Span passing angular frequency `Ω₀ = 2πc/L`.
    pub(crate) omega0: f64,
    /// Finest grid step `Δω = Ω₀/n_B`: the step of the reported spectra.
    pub(crate) d_omega: f64,
    /// Highest harmonic `K`.
    pub(crate) k_max: usize,
    /// Highest harmonic order of the irregularity cases (0 for none).
    pub(crate) max_order: usize,
    /// Wavenumber cut-off.
    pub(crate) beta_max: f64,
    /// The grid's highest frequency ([`super::bands::grid_top`]), rad/s.
    pub(crate) omega_max: f64,
    /// Number of points of the finest uniform grid up to `ω_max` (the spectra's length).
    pub(crate) n_omega: usize,
    /// Ring size of each band, ascending in ω.
    pub(crate) rings: Vec<usize>,
    /// Upper end of each band's support, rad/s (infinite for the last).
    pub(crate) tops: Vec<f64>,
    /// The computed points, ascending in ω.
    pub(crate) nodes: Vec<Node>,
    /// Speed, span, fastener count and spacing.
    pub(crate) c: f64,
    pub(crate) span: f64,
    pub(crate) n: usize,
    pub(crate) d: f64,
}

/// One computed point of the graded grid.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Node {
    pub(crate) omega: f64,
    /// Band and index `μ` in it: `ω = (μ + ½)·Ω₀/n_b`.
    pub(crate) band: usize,
    pub(crate) mu: usize,
    /// The band's weight `ψ_b(ω)`.
    pub(crate) psi: f64,
    /// Quadrature weight of the ω sums, `ψ_b(ω)·(Ω₀/n_b)/2π`.
    pub(crate) weight: f64,
}

impl Grid {
    /// Number of harmonic slots `2K + 1`.
    pub(crate) fn slots(&self) -> usize {
        2 * self.k_max + 1
    }
    /// The top of the loads' convected band ([`super::bands::convected_top`]), which the
    /// passage histories are sampled for.
    pub(crate) fn convected_top(&self) -> f64 {
        super::bands::convected_top(self.k_max as f64, self.omega0, self.c, self.beta_max)
    }
    /// The highest frequency band `b` holds, rad/s.
    pub(crate) fn band_top(&self, b: usize) -> f64 {
        self.tops[b].min(self.omega_max)
    }
    /// Grid step of band `b`.
    pub(crate) fn band_step(&self, b: usize) -> f64 {
        self.omega0 / self.rings[b] as f64
    }
}

/// Everything stored for one ω of the grid.
pub(crate) struct Point {
    /// Index in [`Grid::nodes`].
    pub(crate) idx: usize,
    pub(crate) omega: f64,
    /// Quadrature weight `ψ_b(ω)·Δω_b/2π`.
    pub(crate) weight: f64,
    /// `Ã = N·Â⁻¹` in half storage (its symmetric form, off-diagonal in single precision):
    /// see [`CellMatrix`].
    a_tilde: CellMatrix,
    /// Circulant eigenvalues `Λ`.
    lambda: Vec<c64>,
    /// `1/k_rp*`.
    kf_inv: c64,
    /// The transfer receptances of the observed quantities that are their own mirror image or
    /// the first of a mirror pair ([`mirror_rows`]: the others are these rows reversed), `N`
    /// per row (empty on rigid ground), in single precision: they only weight the fastener
    /// forces in the sums of the observed quantities (method.md §3).
    transfer: Vec<num_complex::Complex32>,
    /// Harmonics `m` with `|β_m| ≤ β_max`, clipped to `[−K, K]` (empty if `lo > hi`).
    pub(crate) m_lo: i64,
    pub(crate) m_hi: i64,
    /// The free rail at this ω, for `Ĝ(β_m, ω)` of the band (evaluated where it is used, not
    /// stored: a band is 361 values against the rail's two).
    rail: FreeRail,
}

impl Point {
    /// `Ĝ(β_m, ω)`, `β_m = ω/c − 2πm/L`.
    fn g_hat(&self, grid: &Grid, m: i64) -> c64 {
        self.rail
            .g_hat(self.omega / grid.c - 2.0 * PI * m as f64 / grid.span)
    }

    /// `Ĝ(β_m, ω)` for `m = m_lo..=m_hi` into `out`.
    fn g_band(&self, grid: &Grid, out: &mut Vec<c64>) {
        out.clear();
        out.extend((self.m_lo..=self.m_hi).map(|m| self.g_hat(grid, m)));
    }
}

/// Where observed quantity `o` (of [`N_OBS`]) is stored: its row among the stored transfer rows,
/// and whether it is that row reversed in the fastener order (its mirror image about
/// mid-span). The rows are the girder mid-span displacement (its own image), the two bearing
/// reactions (images of each other) and the girder profile points `q` (image `PROFILE−1−q`).
pub(crate) fn mirror_rows() -> [(usize, bool); N_OBS] {
    let mut out = [(0, false); N_OBS];
    let mut stored = 0;
    for o in 0..N_OBS {
        let m = mirror_image(o);
        if m >= o {
            out[o] = (stored, false);
            stored += 1;
        } else {
            out[o] = (out[m].0, true);
        }
    }
    out
}

/// The observed quantity that is the mirror image of `o` about mid-span.
fn mirror_image(o: usize) -> usize {
    match o {
        0 => 0,
        1 => 2,
        2 => 1,
        _ => 3 + (PROFILE - 1 - (o - 3)),
    }
}

/// Number of stored transfer rows (see [`mirror_rows`]).
pub(crate) const STORED_OBS: usize = 2 + PROFILE.div_ceil(2);

/// Per-design constant tables shared by all products.
pub(crate) struct Tables {
    /// Wheel offsets `s_l`.
    pub(crate) offsets: Vec<f64>,
    /// `e^{−i2πm·s_l/L}`, `J × (2K+1)`, slot `m + K`.
    wheel_phase: Vec<c64>,
    /// `e^{iπm/N}`, slot `m + K`.
    half_phase: Vec<c64>,
    /// `e^{iβ*_ν·s_l}` (`β*_ν = ω_ν/c`) for every grid point and wheel, `J` per point: the
    /// ω-dependent part of the load phases, so a run of consecutive points is a `J × G` matrix.
    travel: Vec<c64>,
    /// The phases `s_k` that make the cell matrix symmetric ([`super::cellmat`]).
    pub(crate) sym_phase: Vec<c64>,
    /// `e^{iπ(a−b)/N}` at `a − b + N − 1`: the phases of [`CellMatrix::entry_phased`].
    bin_phase: Vec<c64>,
    fft_fwd: Arc<dyn Fft<f64>>,
    fft_inv: Arc<dyn Fft<f64>>,
}

impl Tables {
    pub(crate) fn new(grid: &Grid, offsets: &[f64]) -> Self {
        let k = grid.k_max as i64;
        let mut wheel_phase = Vec::with_capacity(offsets.len() * grid.slots());
        for &s in offsets {
            for m in -k..=k {
                wheel_phase.push(c64::from_polar(1.0, -2.0 * PI * m as f64 * s / grid.span));
            }
        }
        let half_phase = (-k..=k)
            .map(|m| c64::from_polar(1.0, PI * m as f64 / grid.n as f64))
            .collect();
        let mut travel = Vec::with_capacity(grid.nodes.len() * offsets.len());
        for node in &grid.nodes {
            let beta_star = node.omega / grid.c;
            travel.extend(offsets.iter().map(|&s| c64::from_polar(1.0, beta_star * s)));
        }
        let mut planner = rustfft::FftPlanner::new();
        Tables {
            offsets: offsets.to_vec(),
            wheel_phase,
            travel,
            half_phase,
            sym_phase: super::cellmat::symmetrising_phases(grid.n),
            bin_phase: super::cellmat::difference_phases(grid.n),
            fft_fwd: planner.plan_fft_forward(grid.n),
            fft_inv: planner.plan_fft_inverse(grid.n),
        }
    }

    pub(crate) fn wheels(&self) -> usize {
        self.offsets.len()
    }

    /// The travel phases of the grid points `idx..idx + count`, `J` per point.
    fn travel(&self, idx: usize, count: usize) -> &[c64] {
        let j = self.wheels();
        &self.travel[idx * j..(idx + count) * j]
    }

    /// `P_{l,m}·e^{−i2πm·s_l/L}`: the `R` load sets `ps` (each wheel-major `J × (2K+1)`) with
    /// the ω-independent part of their phase, transposed to harmonic-major for the ω loop:
    /// element `(slot·R + r)·J + l`, so that a band of slots is one contiguous `J × (width·R)`
    /// matrix for all load sets (for `R = 1` the `(2K+1) × J` layout of a single load set).
    pub(crate) fn premultiply(&self, ps: &[&[c64]]) -> Vec<c64> {
        let (j_n, slots, r_n) = (self.wheels(), self.half_phase.len(), ps.len());
        let mut out = vec![ZERO; j_n * slots * r_n];
        for (r, p) in ps.iter().enumerate() {
            for l in 0..j_n {
                for s in 0..slots {
                    out[(s * r_n + r) * j_n + l] =
                        p[l * slots + s] * self.wheel_phase[l * slots + s];
                }
            }
        }
        out
    }

    /// Turns the harmonic-major ω-loop output of `r_n` load sets back to wheel-major (one
    /// `J × (2K+1)` vector per load set) and applies the ω-independent output phase
    /// `e^{i2πk·s_j/L}`.
    pub(crate) fn postmultiply(&self, y: &[c64], r_n: usize) -> Vec<Vec<c64>> {
        let (j_n, slots) = (self.wheels(), self.half_phase.len());
        (0..r_n)
            .map(|r| {
                let mut out = vec![ZERO; j_n * slots];
                for j in 0..j_n {
                    for s in 0..slots {
                        out[j * slots + s] =
                            y[(s * r_n + r) * j_n + j] * self.wheel_phase[j * slots + s].conj();
                    }
                }
                out
            })
            .collect()
    }
}

/// Builds the stored data of grid point `idx` of [`Grid::nodes`].
pub(crate) fn setup_point(
    design: &Design,
    grid: &Grid,
    law: &DampingLaw,
    lower: &LowerStructure,
    tables: &Tables,
    idx: usize,
    sc: &mut SetupScratch,
) -> Result<Point, SolveError> {
    let node = grid.nodes[idx];
    let omega = node.omega;
    let freq_hz = omega / (2.0 * PI);
    let n = grid.n;
    let rail_ei = law.complex(
        design.rail.bending_stiffness,
        design.rail.loss_factor,
        Part::Rail,
        omega,
    );
    let rail = FreeRail::new(rail_ei, design.rail.mass_per_length, omega);
    let kf = law.complex(
        design.fastener.stiffness,
        design.fastener.loss_factor,
        Part::Fastener,
        omega,
    );
    let beta_star = omega / grid.c;
    let mu = c64::from_polar(1.0, -beta_star * grid.span);
    // Circulant E^H G_per E: first column c_n = e^{iβ* n d}·G_per(n d).
    let step = c64::from_polar(1.0, beta_star * grid.d);
    let mut phase = c64::new(1.0, 0.0);
    let mut lambda = rail.g_periodic_row(grid.d, n, mu);
    for v in &mut lambda {
        *v *= phase;
        phase *= step;
    }
    tables.fft_fwd.process(&mut lambda);
    let resp = lower
        .response(omega)
        .ok_or_else(|| SolveError::singular("lower-structure", freq_hz, design))?;
    dft_basis(&resp.r, beta_star, step, grid, tables, sc);
    sc.shift.clear();
    sc.shift.extend(lambda.iter().map(|l| 1.0 / kf + l));
    let a_tilde = cell_matrix(sc, &tables.sym_phase).map_err(|e| match e {
        CellMatrixError::NonFinite => SolveError::singular("cell", freq_hz, design),
        CellMatrixError::Asymmetric(asymmetry) => SolveError::Asymmetric {
            what: "cell matrix",
            freq_hz,
            asymmetry,
        },
    })?;
    let k = grid.k_max as i64;
    let span_w = grid.c * grid.beta_max / grid.omega0;
    let m_lo = (((omega / grid.omega0) - span_w).ceil() as i64).max(-k);
    let m_hi = (((omega / grid.omega0) + span_w).floor() as i64).min(k);
    let transfer =
        stored_transfer(&resp.transfer, n).map_err(|asymmetry| SolveError::Asymmetric {
            what: "transfer receptance",
            freq_hz,
            asymmetry,
        })?;
    Ok(Point {
        idx,
        omega,
        weight: node.weight,
        rail,
        a_tilde,
        lambda,
        kf_inv: 1.0 / kf,
        transfer,
        m_lo,
        m_hi,
    })
}

/// `Ã = N·Â⁻¹` in half storage from `R̂` in `sc.a` and the diagonal `1/k* + Λ` in `sc.shift`
/// (`s` the symmetrising phases). The symmetry of `B = Sᴴ·Â·S` is checked first (a difference
/// of its halves above [`super::cellmat::SYMMETRY_TOLERANCE`] of the largest entry of `R̂` is
/// refused); `C = B⁻¹` is then formed by the pivoted `L·D·Lᵀ` factorisation of
/// [`super::syminv`], or, where that declines (a zero pivot or too much element growth), from
/// the LU factorisation of `Â` with partial pivoting and its full inverse (counted in
/// `sc.fallbacks`; `sc.a` then holds the factors).
fn cell_matrix(sc: &mut SetupScratch, s: &[c64]) -> Result<CellMatrix, CellMatrixError> {
    let n = sc.a.nrows();
    let asymmetry = sc.sym.load(&sc.a, &sc.shift, s);
    if !asymmetry.is_finite() {
        // A NaN or infinite entry of `B`: no matrix to judge the symmetry of.
        return Err(CellMatrixError::NonFinite);
    }
    if asymmetry > super::cellmat::SYMMETRY_TOLERANCE {
        return Err(CellMatrixError::Asymmetric(asymmetry));
    }
    if sc.sym.invert().is_ok() {
        let sym = &sc.sym;
        return CellMatrix::from_lower(n, n as f64, asymmetry, |i, j| sym.entry(i, j));
    }
    sc.fallbacks += 1;
    for (r, v) in sc.shift.iter().enumerate() {
        sc.a[(r, r)] += v;
    }
    // LU in place and the inverse from its packed factors, in the worker's buffers.
    use faer::linalg::lu::partial_pivoting::{factor, inverse};
    let par = faer::Par::Seq;
    let (_, p) = factor::lu_in_place(
        sc.a.as_mut(),
        &mut sc.perm,
        &mut sc.perm_inv,
        par,
        faer::dyn_stack::MemStack::new(&mut sc.mem),
        Default::default(),
    );
    inverse::inverse(
        sc.inv.as_mut(),
        sc.a.as_ref(),
        sc.a.as_ref(),
        p,
        par,
        faer::dyn_stack::MemStack::new(&mut sc.mem),
    );
    CellMatrix::new(sc.inv.as_ref(), n as f64, s)
}

/// The stored rows of the `N_OBS×N` transfer receptances `t` (row-major; empty on rigid
/// ground), in single precision, after checking that every mirrored row is its image reversed
/// to rounding (else the relative difference).
fn stored_transfer(t: &[c64], n: usize) -> Result<Vec<num_complex::Complex32>, f64> {
    if t.is_empty() {
        return Ok(Vec::new());
    }
    let largest = t.iter().map(|v| v.norm_sqr()).fold(0.0, f64::max).sqrt();
    // Each stored row (the first of its mirror pair) is the mean of the row and its image's
    // reversal (its own reversal for the mid-span rows, which are their own images).
    let (mut asym, mut out) = (0.0f64, Vec::with_capacity(STORED_OBS * n));
    for o in (0..N_OBS).filter(|&o| mirror_image(o) >= o) {
        let image = mirror_image(o);
        for i in 0..n {
            let (a, b) = (t[o * n + i], t[image * n + n - 1 - i]);
            asym = asym.max((a - b).norm_sqr());
            let v = 0.5 * (a + b);
            out.push(num_complex::Complex32::new(v.re as f32, v.im as f32));
        }
    }
    let asym = asym.sqrt();
    if asym > super::cellmat::SYMMETRY_TOLERANCE * largest {
        return Err(asym / largest);
    }
    Ok(out)
}

/// The phases `e^{iβ*x_i}` of the fasteners, `x_i = (i + ½)·d`, into `out`, by the recurrence
/// with `step = e^{iβ*d}` (two sines and cosines a point instead of `N`; the recurrence's
/// rounding stays below 10⁻¹⁴).
fn fastener_phases(beta_star: f64, step: c64, grid: &Grid, out: &mut Vec<c64>) {
    out.clear();
    let mut v = c64::from_polar(1.0, 0.5 * beta_star * grid.d);
    for _ in 0..grid.n {
        out.push(v);
        v *= step;
    }
}

/// `R̂ = (1/N)·W^H (E^H R E) W`: the lower-structure receptance in the DFT basis, by one batch
/// of row transforms and one batch of column transforms, into `sc.a`.
///
/// `step = e^{iβ*·d}` advances the phases `e^{iβ*x_i}` from one fastener to the next.
fn dft_basis(
    r: &Mat<c64>,
    beta_star: f64,
    step: c64,
    grid: &Grid,
    tables: &Tables,
    sc: &mut SetupScratch,
) {
    let n = grid.n;
    let ph = &mut sc.ph;
    fastener_phases(beta_star, step, grid, ph);
    // Column-major R scaled by the phases: column j holds ph_i·R_ij·conj(ph_j); transposed so
    // that each row of E^H R E is contiguous for the batched inverse transform.
    let rows = &mut sc.rows;
    for j in 0..n {
        let pj = ph[j].conj();
        for (i, v) in r.col_as_slice(j).iter().enumerate() {
            rows[i * n + j] = ph[i] * v * pj;
        }
    }
    tables
        .fft_inv
        .process_with_scratch(rows, &mut sc.fft_scratch);
    let cols = &mut sc.cols;
    for i in 0..n {
        for j in 0..n {
            cols[j * n + i] = rows[i * n + j];
        }
    }
    tables
        .fft_fwd
        .process_with_scratch(cols, &mut sc.fft_scratch);
    let inv_n = 1.0 / n as f64;
    for j in 0..n {
        for (a, c) in
            sc.a.col_as_slice_mut(j)
                .iter_mut()
                .zip(&cols[j * n..(j + 1) * n])
        {
            *a = c * inv_n;
        }
    }
}

/// Buffers of one worker of the set-up sweep, reused from point to point.
pub(crate) struct SetupScratch {
    a: Mat<c64>,
    inv: Mat<c64>,
    rows: Vec<c64>,
    cols: Vec<c64>,
    ph: Vec<c64>,
    fft_scratch: Vec<c64>,
    perm: Vec<usize>,
    perm_inv: Vec<usize>,
    mem: faer::dyn_stack::MemBuffer,
    /// The diagonal `1/k* + Λ` of `Â` added to `R̂`.
    shift: Vec<c64>,
    /// The factorisation and inverse of `B = Sᴴ·Â·S`.
    sym: SymmetricInverse,
    /// Points whose cell was inverted by LU because the `L·D·Lᵀ` factorisation declined.
    #[cfg_attr(not(test), allow(dead_code))]
    fallbacks: usize,
}

impl SetupScratch {
    pub(crate) fn new(grid: &Grid, tables: &Tables) -> Self {
        let scratch = tables
            .fft_fwd
            .get_inplace_scratch_len()
            .max(tables.fft_inv.get_inplace_scratch_len());
        Self::sized(grid.n, scratch)
    }

    /// The buffers of an `n × n` cell with `fft_scratch` entries of FFT scratch.
    fn sized(n: usize, fft_scratch: usize) -> Self {
        use faer::linalg::lu::partial_pivoting::{factor, inverse};
        let par = faer::Par::Seq;
        SetupScratch {
            a: Mat::zeros(n, n),
            inv: Mat::zeros(n, n),
            rows: vec![ZERO; n * n],
            cols: vec![ZERO; n * n],
            ph: Vec::with_capacity(n),
            fft_scratch: vec![ZERO; fft_scratch],
            perm: vec![0; n],
            perm_inv: vec![0; n],
            mem: faer::dyn_stack::MemBuffer::new(
                factor::lu_in_place_scratch::<usize, c64>(n, n, par, Default::default())
                    .or(inverse::inverse_scratch::<usize, c64>(n, par)),
            ),
            shift: Vec::with_capacity(n),
            sym: SymmetricInverse::new(n),
            fallbacks: 0,
        }
    }
}

/// Scratch buffers of one worker.
pub(crate) struct Scratch {
    /// Folded loads and cell solutions.
    cell: CellBuffers,
    /// Group buffers of [`apply_group`]: folded sums `S` and brackets, both `((2K+1)·R) × G`
    /// (one contiguous column per grid point).
    group_s: Vec<c64>,
    group_bracket: Vec<c64>,
    /// Buffers of [`respond_point`].
    respond: RespondBuffers,
}

/// Buffers of [`respond_point`], reused from point to point.
#[derive(Default)]
struct RespondBuffers {
    /// The fastener phases.
    phase: Vec<c64>,
    /// The transforms' scratch.
    fft: Vec<c64>,
    /// The fastener forces of every load set, fastener-major.
    forces: Vec<c64>,
    /// The observed quantities of every load set, quantity-major.
    sums: Vec<c64>,
}

impl Scratch {
    /// Buffers for products of `r_n` load sets over groups of at most `group` grid points.
    pub(crate) fn new(grid: &Grid, group: usize, r_n: usize) -> Self {
        Scratch {
            cell: CellBuffers {
                b: vec![ZERO; grid.n * r_n],
                d: vec![ZERO; grid.n * r_n],
                apply: ApplyBuffers::default(),
                g: Vec::new(),
                t: vec![ZERO; grid.n * r_n],
            },
            group_s: vec![ZERO; group * grid.slots() * r_n],
            group_bracket: vec![ZERO; group * grid.slots() * r_n],
            respond: RespondBuffers::default(),
        }
    }

    /// Grows the buffers (never shrinks them) to serve `r_n` load sets over groups of `group`.
    pub(crate) fn fit(&mut self, grid: &Grid, group: usize, r_n: usize) {
        let grow = |v: &mut Vec<c64>, len: usize| {
            if v.len() < len {
                v.resize(len, ZERO);
            }
        };
        let (n, g) = (grid.n * r_n, group * grid.slots() * r_n);
        grow(&mut self.cell.b, n);
        grow(&mut self.cell.d, n);
        grow(&mut self.cell.t, n);
        grow(&mut self.group_s, g);
        grow(&mut self.group_bracket, g);
    }
}

/// Folded loads `B` and cell solutions `D`, `N × R` (one column per load set), and the real
/// and imaginary parts of `D` while it is accumulated.
struct CellBuffers {
    b: Vec<c64>,
    d: Vec<c64>,
    apply: ApplyBuffers,
    /// `Ĝ(β_m, ω)` of the point's band.
    g: Vec<c64>,
    /// `B` or `D` bin-major (`N × R` row-major) while the harmonics are added to or read from it.
    t: Vec<c64>,
}

/// The load sums `S_{m,r}` of one ω for the harmonics of its band and `r_n` load sets, at
/// `s[(m − m_lo)·stride + r]`.
struct LoadSums<'a> {
    s: &'a [c64],
    stride: usize,
    r_n: usize,
}

/// Folds the load sums of one ω (`half` the matching `e^{iπm/N}`) into the DFT bins
/// `B_r = Σ_m Ĝ_m·S_{m,r}·e^{iπm/N}` (bin `m mod N`, column `r` of `b`, `N × R`) and solves the
/// cell for all load sets at once: `D = (1/c)·Ã·B` in `d` (one `N × N` by `N × R` product).
fn fold_and_solve(
    grid: &Grid,
    tables: &Tables,
    pt: &Point,
    loads: LoadSums,
    half: &[c64],
    cb: &mut CellBuffers,
) {
    let (n, r_n) = (grid.n, loads.r_n);
    pt.g_band(grid, &mut cb.g);
    let (b, d) = (&mut cb.b[..n * r_n], &mut cb.d[..n * r_n]);
    let bin0 = pt.m_lo.rem_euclid(n as i64) as usize;
    // Bin-major (`N × R` row-major) while the harmonics are added, so that the load sets of a
    // harmonic are one contiguous run; then into `b`'s column-major layout.
    let t = &mut cb.t[..n * r_n];
    fold_rows(&cb.g, half, loads.s, loads.stride, r_n, n, bin0, t);
    for (bin, row) in t.chunks_exact(r_n).enumerate() {
        for (r, v) in row.iter().enumerate() {
            b[r * n + bin] = *v;
        }
    }
    pt.a_tilde
        .apply(b, r_n, 1.0 / grid.c, &tables.sym_phase, d, &mut cb.apply);
}

/// The scalars of a point's brackets: `1/c`, `1/L` and the quadrature weight.
#[derive(Clone, Copy)]
struct BracketScales {
    inv_c: f64,
    inv_l: f64,
    weight: f64,
}

simd_variants! {
    /// `t[bin·R + r] += Ĝ_m·S_{m,r}·e^{iπm/N}` for the harmonics of a band in order (`bin` from
    /// `bin0`, wrapping at `n`), `t` zeroed first: the fold of [`fold_and_solve`]. Runs the widest
    /// vector instructions the processor has (chosen at run time); every variant performs the same
    /// operations in the same order, so the sums are the same to the bit.
    #[allow(clippy::too_many_arguments)]
    fn fold_rows(
        g: &[c64],
        half: &[c64],
        s: &[c64],
        stride: usize,
        r_n: usize,
        n: usize,
        bin0: usize,
        t: &mut [c64],
    ) {
        t.fill(ZERO);
        let mut bin = bin0;
        if r_n == 1 {
            // One load set: the same sums without the inner runs of one.
            for ((gm, h), sv) in g.iter().zip(half).zip(s.iter().step_by(stride)) {
                t[bin] += gm * sv * h;
                bin += 1;
                if bin == n {
                    bin = 0;
                }
            }
            return;
        }
        for (i, (gm, h)) in g.iter().zip(half).enumerate() {
            let loads = &s[i * stride..i * stride + r_n];
            let row = &mut t[bin * r_n..(bin + 1) * r_n];
            for (o, sv) in row.iter_mut().zip(loads) {
                *o += gm * sv * h;
            }
            bin += 1;
            if bin == n {
                bin = 0;
            }
        }
    }
}

simd_variants! {
    /// `bracket[i·R + r] = Ĝ_m·(S_{m,r}/c − e^{−iπm/N}·D_{m mod N, r}/L)·w` for the harmonics `i` of a
    /// band (`d` bin-major, `bin` from `bin0`): the bracket of [`apply_group`], vectorised over the
    /// load sets as [`fold_rows`] is.
    fn bracket_rows(
        g: &[c64],
        half: &[c64],
        s: &[c64],
        d: &[c64],
        dims: (usize, usize, usize),
        sc: BracketScales,
        bracket: &mut [c64],
    ) {
        let (r_n, n, bin0) = dims;
        let mut bin = bin0;
        if r_n == 1 {
            // One load set: the same brackets without the inner runs of one.
            for (((gm, h), sv), o) in g.iter().zip(half).zip(s).zip(bracket.iter_mut()) {
                *o = gm * (sv * sc.inv_c - sc.inv_l * h.conj() * d[bin]) * sc.weight;
                bin += 1;
                if bin == n {
                    bin = 0;
                }
            }
            return;
        }
        for (i, (gm, h)) in g.iter().zip(half).enumerate() {
            let lh = sc.inv_l * h.conj();
            let out = &mut bracket[i * r_n..(i + 1) * r_n];
            let loads = &s[i * r_n..(i + 1) * r_n];
            let cell = &d[bin * r_n..(bin + 1) * r_n];
            for ((o, sv), dv) in out.iter_mut().zip(loads).zip(cell) {
                *o = gm * (sv * sc.inv_c - lh * dv) * sc.weight;
            }
            bin += 1;
            if bin == n {
                bin = 0;
            }
        }
    }
}

/// The load sums `S_{m,r}(ω) = Σ_l P̃_{r,l,m}·e^{iβ*s_l}` of the consecutive grid points `pts`
/// for every harmonic of the union `lo..lo + width` of their bands and every load set, as one
/// matrix product with the travel phases: `sc.group_s`, one contiguous column of
/// `width·R` per point (element `(m − lo)·R + r`). `None` when no point has a band.
fn group_sums(
    grid: &Grid,
    tables: &Tables,
    pts: &[Point],
    pt_in: &[c64],
    r_n: usize,
    sc: &mut Scratch,
) -> Option<(i64, usize)> {
    let active = || pts.iter().filter(|p| p.m_lo <= p.m_hi);
    let lo = active().map(|p| p.m_lo).min()?;
    let hi = active().map(|p| p.m_hi).max()?;
    let (kk, wheels, g_n) = (grid.k_max as i64, tables.wheels(), pts.len());
    let width = (hi - lo + 1) as usize;
    let rows = width * r_n;
    let slot_lo = (lo + kk) as usize;
    debug_assert!(pts.iter().enumerate().all(|(g, p)| p.idx == pts[0].idx + g));
    let a = faer::MatRef::from_column_major_slice(tables.travel(pts[0].idx, g_n), wheels, g_n);
    let loads = faer::MatRef::from_column_major_slice(
        &pt_in[slot_lo * r_n * wheels..(slot_lo * r_n + rows) * wheels],
        wheels,
        rows,
    );
    // Sᵀ ((width·R) × G, one contiguous column per point) = loadsᵀ·A.
    let s_t = faer::MatMut::from_column_major_slice_mut(&mut sc.group_s[..rows * g_n], rows, g_n);
    faer::linalg::matmul::matmul(
        s_t,
        faer::Accum::Replace,
        loads.transpose(),
        a,
        c64::new(1.0, 0.0),
        faer::Par::Seq,
    );
    Some((lo, width))
}

/// Where [`apply_group`] adds and puts its results.
pub(crate) struct GroupOut<'a> {
    /// The rail displacements, accumulated (the layout of [`Tables::premultiply`]).
    pub(crate) rail: &'a mut [c64],
    /// When given, the responses of every point of the group, pushed per point, then per load
    /// set (zero for a point without a band).
    pub(crate) responses: Option<&'a mut Vec<Vec<PointResponse>>>,
}

/// Adds the contributions of the grid points `pts` (consecutive ω) to the rail displacement
/// under every wheel, harmonic `k`, of `r_n` load sets at once (the layout of
/// [`Tables::premultiply`], slot `k + K`), before the `ω ↔ −ω` symmetrisation and without the
/// ω-independent output phase `e^{i2πk·s_j/L}` (applied once by [`Tables::postmultiply`]).
///
/// Per point the work is the fold of the loads into `B`, `D = (1/c)·Ã·B` and the bracket
/// `Ĝ_k·(S_k/c − e^{−iπk/N}·D_{k mod N}/L)·Δω/2π` of every harmonic in its band. The two
/// products with the wheel phases, `S_k(ω) = Σ_l P̃_{l,k}·e^{iβ*s_l}` and
/// `u_{j,k} += Σ_ω bracket_k(ω)·e^{−iβ*s_j}`, are done for the whole group and every load set
/// as two matrix products over the union of the points' bands (a point contributes zero outside
/// its band), and the cell solve of every load set at one ω is one `N × N` by `N × R` product:
/// several load sets share the pass over the stored `Ã`.
///
/// With [`GroupOut::responses`], the same cell solutions also give the fastener forces,
/// lower-structure displacements and observed quantities of every point and load set: the
/// passage's responses of the loads come out of the pass that checks their residual.
pub(crate) fn apply_group(
    grid: &Grid,
    tables: &Tables,
    pts: &[Point],
    pt_in: &[c64],
    r_n: usize,
    to: GroupOut<'_>,
    sc: &mut Scratch,
) {
    let GroupOut {
        rail: out,
        responses: mut respond,
    } = to;
    let zero = || {
        (0..r_n)
            .map(|_| PointResponse {
                fastener: vec![ZERO; grid.n],
                under_fastener: vec![ZERO; grid.n],
                observed: [ZERO; N_OBS],
            })
            .collect()
    };
    let Some((lo, width)) = group_sums(grid, tables, pts, pt_in, r_n, sc) else {
        if let Some(rs) = respond {
            rs.extend(pts.iter().map(|_| zero()));
        }
        return;
    };
    let (kk, n, wheels, g_n) = (grid.k_max as i64, grid.n, tables.wheels(), pts.len());
    let rows = width * r_n;
    let slot_lo = (lo + kk) as usize;
    let (inv_c, inv_l) = (1.0 / grid.c, 1.0 / grid.span);
    let a = faer::MatRef::from_column_major_slice(tables.travel(pts[0].idx, g_n), wheels, g_n);
    let half = &tables.half_phase[slot_lo..slot_lo + width];
    for (g, pt) in pts.iter().enumerate() {
        let bracket = &mut sc.group_bracket[g * rows..(g + 1) * rows];
        if pt.m_lo > pt.m_hi {
            bracket.fill(ZERO);
            if let Some(rs) = respond.as_deref_mut() {
                rs.push(zero());
            }
            continue;
        }
        let (c0, c1) = ((pt.m_lo - lo) as usize, (pt.m_hi - lo) as usize + 1);
        bracket[..c0 * r_n].fill(ZERO);
        bracket[c1 * r_n..].fill(ZERO);
        let s = &sc.group_s[g * rows + c0 * r_n..g * rows + c1 * r_n];
        let half = &half[c0..c1];
        let loads = LoadSums {
            s,
            stride: r_n,
            r_n,
        };
        fold_and_solve(grid, tables, pt, loads, half, &mut sc.cell);
        if let Some(rs) = respond.as_deref_mut() {
            rs.push(respond_point(
                grid,
                tables,
                pt,
                r_n,
                &sc.cell,
                &mut sc.respond,
            ));
        }
        // The cell solutions bin-major, as the fold's sums: one contiguous run per bin.
        let cb = &mut sc.cell;
        let t = &mut cb.t[..n * r_n];
        for (r, col) in cb.d[..n * r_n].chunks_exact(n).enumerate() {
            for (bin, v) in col.iter().enumerate() {
                t[bin * r_n + r] = *v;
            }
        }
        let bin0 = pt.m_lo.rem_euclid(n as i64) as usize;
        let scales = BracketScales {
            inv_c,
            inv_l,
            weight: pt.weight,
        };
        bracket_rows(
            &cb.g,
            half,
            s,
            t,
            (r_n, n, bin0),
            scales,
            &mut bracket[c0 * r_n..c1 * r_n],
        );
    }
    let bracket_t =
        faer::MatRef::from_column_major_slice(&sc.group_bracket[..rows * g_n], rows, g_n);
    let o = faer::MatMut::from_column_major_slice_mut(
        &mut out[slot_lo * r_n * wheels..(slot_lo * r_n + rows) * wheels],
        wheels,
        rows,
    );
    faer::linalg::matmul::matmul(
        o,
        faer::Accum::Add,
        a.conjugate(),
        bracket_t.transpose(),
        c64::new(1.0, 0.0),
        faer::Par::Seq,
    );
}

/// The self-receptance terms `ρ_k(ω) = (Δω/2π)·(Ĝ_k/c)·(1 − Ĝ_k·Ã_rr/L)` of this ω for the
/// harmonic slots `ks` of its band: a load at harmonic `k` seen at its own harmonic, before the wheel
/// phases `e^{iβ_k(s_l − s_j)}`.
pub(crate) fn self_receptance_terms(
    grid: &Grid,
    pt: &Point,
    ks: std::ops::RangeInclusive<i64>,
    out: &mut [c64],
) {
    let (kk, n) = (grid.k_max as i64, grid.n as i64);
    let w = pt.weight;
    for k in ks {
        let g = pt.g_hat(grid, k);
        let r = k.rem_euclid(n) as usize;
        out[(k + kk) as usize] = w * g / grid.c * (1.0 - g * pt.a_tilde.diagonal(r) / grid.span);
    }
}

/// The coupling terms `c_km(ω) = (Δω/2π)·(Ĝ_k/c)·(δ_km − e^{iπ(m−k)/N}·Ĝ_m·Ã_{k mod N, m mod N}/L)`
/// of this ω between the harmonic slots `k` and `m` of its band: a load at harmonic `m` seen at
/// harmonic `k`, before the wheel phases. `ks` lists the harmonics (inside `m_lo..=m_hi`); `out`
/// gets `c_km` at `a·ks.len() + b` for `k = ks[a]`, `m = ks[b]`. For `k = m` it is the
/// [`self_receptance_terms`] value. `cols` is scratch, reused from call to call.
pub(crate) fn coupling_terms(
    grid: &Grid,
    tables: &Tables,
    pt: &Point,
    ks: &[i64],
    cols: &mut Vec<CouplingColumn>,
    out: &mut [c64],
) {
    let (n, nn) = (grid.n as i64, grid.n);
    let len = ks.len();
    let scale = pt.weight / grid.c;
    // Ĝ_m (of these harmonics only), Ĝ_m·e^{iπm/N} and the DFT bin of every harmonic.
    cols.clear();
    let kk = grid.k_max as i64;
    cols.extend(ks.iter().map(|&m| {
        let g = pt.g_hat(grid, m);
        let h = tables.half_phase[(m + kk) as usize];
        CouplingColumn {
            g,
            gh: g * h,
            bin: m.rem_euclid(n) as usize,
            h,
        }
    }));
    for (a, ca) in cols.iter().enumerate() {
        let (gk, rk, hk) = (ca.g, ca.bin, ca.h);
        let row = scale * gk * hk.conj() / grid.span;
        for (b, cb) in cols.iter().enumerate() {
            let (gm, rm) = (cb.gh, cb.bin);
            out[a * len + b] = if a == b {
                scale * gk * (1.0 - gk * pt.a_tilde.diagonal(rk) / grid.span)
            } else {
                -row * gm
                    * pt.a_tilde
                        .entry_phased(rk, rm, tables.bin_phase[rk + nn - 1 - rm])
            };
        }
    }
}

/// One harmonic `m` of [`coupling_terms`]: `Ĝ_m`, `Ĝ_m·e^{iπm/N}`, its DFT bin and
/// `e^{iπm/N}`.
pub(crate) struct CouplingColumn {
    g: c64,
    gh: c64,
    bin: usize,
    h: c64,
}

/// Responses of the lower structure at this ω to the loads `p`.
pub(crate) struct PointResponse {
    /// Fastener forces `F_i(ω)`.
    pub(crate) fastener: Vec<c64>,
    /// Lower-structure displacement under each fastener.
    pub(crate) under_fastener: Vec<c64>,
    /// Observed quantities (girder mid-span displacement, bearing reactions).
    pub(crate) observed: [c64; N_OBS],
}

/// The responses at one ω from the folded loads `B` and cell solutions `D` of `r_n` load sets
/// in `cb` ([`fold_and_solve`]), with the buffers `rb` (the fastener phases `e^{−iβ*x_i}`,
/// evaluated once for all load sets, and the transforms' scratch).
fn respond_point(
    grid: &Grid,
    tables: &Tables,
    pt: &Point,
    r_n: usize,
    cb: &CellBuffers,
    rb: &mut RespondBuffers,
) -> Vec<PointResponse> {
    let n = grid.n;
    let inv_n = 1.0 / n as f64;
    let beta_star = pt.omega / grid.c;
    // The set-up's phases `e^{iβ*x_i}`, conjugated where they are applied.
    fastener_phases(
        beta_star,
        c64::from_polar(1.0, beta_star * grid.d),
        grid,
        &mut rb.phase,
    );
    rb.fft
        .resize(tables.fft_inv.get_inplace_scratch_len(), ZERO);
    let mut out: Vec<PointResponse> = (0..r_n)
        .map(|r| {
            let (b, d) = (&cb.b[r * n..(r + 1) * n], &cb.d[r * n..(r + 1) * n]);
            let mut f: Vec<c64> = d.iter().map(|d| d * inv_n).collect();
            let mut ws: Vec<c64> = (0..n)
                .map(|k| b[k] / grid.c - (pt.kf_inv + pt.lambda[k]) * d[k] * inv_n)
                .collect();
            tables.fft_inv.process_with_scratch(&mut f, &mut rb.fft);
            tables.fft_inv.process_with_scratch(&mut ws, &mut rb.fft);
            for ((f, ws), e) in f.iter_mut().zip(ws.iter_mut()).zip(rb.phase.iter()) {
                let e = e.conj();
                *f *= e;
                *ws *= e;
            }
            PointResponse {
                fastener: f,
                under_fastener: ws,
                observed: [ZERO; N_OBS],
            }
        })
        .collect();
    if !pt.transfer.is_empty() {
        // The fastener forces fastener-major (all load sets of a fastener together), so that
        // each observed sum runs over the load sets side by side; every sum still adds its
        // terms in fastener order from zero.
        rb.forces.clear();
        rb.forces.resize(n * r_n, ZERO);
        for (r, resp) in out.iter().enumerate() {
            for (i, v) in resp.fastener.iter().enumerate() {
                rb.forces[i * r_n + r] = *v;
            }
        }
        rb.sums.clear();
        rb.sums.resize(N_OBS * r_n, ZERO);
        observed_sums(&pt.transfer, &rb.forces, n, r_n, &mut rb.sums);
        for (r, resp) in out.iter_mut().enumerate() {
            for (o, v) in resp.observed.iter_mut().enumerate() {
                *v = rb.sums[o * r_n + r];
            }
        }
    }
    out
}

simd_variants! {
    /// `sums[o·R + r] = Σ_i T_{row(o), i}·F_{i', r}` for every observed quantity `o` ([`mirror_rows`]:
    /// `i' = i`, or `N − 1 − i` for the mirror image of a stored row), the terms in fastener order:
    /// the observed quantities of every load set from the fastener forces `forces` (fastener-major,
    /// `N × R` row-major).
    fn observed_sums(
        transfer: &[num_complex::Complex32],
        forces: &[c64],
        n: usize,
        r_n: usize,
        sums: &mut [c64],
    ) {
        for (&(row, reversed), acc) in mirror_rows().iter().zip(sums.chunks_exact_mut(r_n)) {
            let t = &transfer[row * n..(row + 1) * n];
            for (i, tv) in t.iter().enumerate() {
                let tv = c64::new(tv.re as f64, tv.im as f64);
                let at = if reversed { n - 1 - i } else { i };
                for (a, f) in acc.iter_mut().zip(&forces[at * r_n..(at + 1) * r_n]) {
                    *a += tv * f;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::DenseSolveCore;

    /// Reciprocity and mirror symmetry: for every layout (direct fixation on a girder, floating
    /// slabs on pads and on steel springs, sleepers on ballast) and both damping models, the two
    /// halves of `Sᴴ·Â⁻¹·S` agree to rounding (10⁻⁹ of the largest entry, against 10⁻³–10⁻¹
    /// for the wrong phases), and so do the mirrored transfer rows (checked by `setup_point`).
    #[test]
    fn cell_inverse_is_symmetric_for_every_layout() {
        let viscous = "extends: dbb\nname: v\ndamping:\n  model: viscous\n";
        let mut designs: Vec<Design> = ["dbb", "rpfs", "ssfs", "sheng2007-ballasted"]
            .iter()
            .map(|name| {
                let path = format!("presets/{name}.yaml");
                crate::input::load_design(std::path::Path::new(&path))
                    .expect("preset loads")
                    .design
            })
            .collect();
        designs.push(
            crate::input::load_design_str("v.yaml", viscous)
                .expect("loads")
                .design,
        );
        for design in &designs {
            let law = DampingLaw::new(design);
            let (grid, _) = super::super::make_grid(design, &law);
            let lower = LowerStructure::new(design, law);
            let offsets: Vec<f64> = design.train.wheels.iter().map(|w| w.offset).collect();
            let tables = Tables::new(&grid, &offsets);
            let mut sc = SetupScratch::new(&grid, &tables);
            let step = (grid.nodes.len() / 40).max(1);
            let (mut worst, mut growth, mut asym, mut points) = (0.0f64, 0.0f64, 0.0f64, 0);
            for idx in (0..grid.nodes.len()).step_by(step) {
                let pt = setup_point(design, &grid, &law, &lower, &tables, idx, &mut sc)
                    .expect("the cell is symmetric");
                assert!(
                    pt.a_tilde.asymmetry() <= 1e-7,
                    "{}: {:.1e} at {} rad/s",
                    design.name,
                    pt.a_tilde.asymmetry(),
                    pt.omega
                );
                asym = asym.max(pt.a_tilde.asymmetry());
                // The L·D·Lᵀ inverse against the LU inverse of the same Â (sc.a holds R̂).
                let n = grid.n;
                let s = &tables.sym_phase;
                let a = Mat::from_fn(n, n, |i, j| {
                    sc.a[(i, j)] + if i == j { sc.shift[i] } else { ZERO }
                });
                let inv = a.partial_piv_lu().inverse();
                let (mut diff, mut largest) = (0.0f64, 0.0f64);
                for j in 0..n {
                    for i in j..n {
                        let lower = s[i].conj() * inv[(i, j)] * s[j];
                        let upper = s[j].conj() * inv[(j, i)] * s[i];
                        let reference = 0.5 * (lower + upper);
                        largest = largest.max(reference.norm());
                        diff = diff.max((sc.sym.entry(i, j) - reference).norm());
                    }
                }
                worst = worst.max(diff / largest);
                growth = growth.max(sc.sym.growth());
                points += 1;
            }
            eprintln!(
                "{}: {points} points, asymmetry {asym:.1e}, L·D·Lᵀ against LU {worst:.1e}, \
                 growth ≤ {growth:.2}, {} fallbacks",
                design.name, sc.fallbacks
            );
            assert!(worst <= 1e-10, "{}: {worst:.1e}", design.name);
            assert_eq!(sc.fallbacks, 0, "{}", design.name);
        }
    }

    /// A cell whose symmetric factorisation declines (zero diagonal: `[[0, 1], [1, 0]]`
    /// blocks) is inverted by LU instead, and counted; an asymmetric `R̂` is refused.
    #[test]
    fn cell_matrix_falls_back_to_lu() {
        let n = 8;
        let s = super::super::cellmat::symmetrising_phases(n);
        let c = |i: usize, j: usize| {
            if i / 2 == j / 2 && i != j {
                c64::new(1.0, 0.25 * (i / 2) as f64)
            } else if i != j {
                c64::new(1e-3 / (1.0 + (i + j) as f64), 1e-4)
            } else {
                ZERO
            }
        };
        // R̂ = S·C·Sᴴ (C complex symmetric) and a zero diagonal shift.
        let r_hat = Mat::from_fn(n, n, |i, j| s[i] * c(i, j) * s[j].conj());
        let mut sc = SetupScratch::sized(n, 0);
        sc.a = r_hat.clone();
        sc.shift = vec![ZERO; n];
        let m = cell_matrix(&mut sc, &s).expect("invertible");
        assert_eq!(sc.fallbacks, 1);
        let inv = Mat::from_fn(n, n, c).partial_piv_lu().inverse();
        for i in 0..n {
            let d = inv[(i, i)] * n as f64;
            assert!(
                (m.diagonal(i) - d).norm() <= 1e-12 * d.norm().max(1.0),
                "{i}"
            );
            for j in 0..n {
                // Ã_ij = N·s_i·C_ij·s̄_j, the off-diagonal in single precision.
                let e = s[i] * inv[(i, j)] * s[j].conj() * n as f64;
                assert!(
                    (m.entry(i, j) - e).norm() <= 1e-6 * e.norm().max(1.0),
                    "{i},{j}"
                );
            }
        }
        let mut skew = r_hat;
        skew[(3, 0)] += c64::new(0.5, 0.0);
        sc.a = skew;
        assert!(matches!(
            cell_matrix(&mut sc, &s),
            Err(CellMatrixError::Asymmetric(a)) if a > 0.1
        ));
    }

    /// The mirror map pairs the bearings and the profile points `q ↔ PROFILE−1−q`, keeps the
    /// mid-span and middle profile rows as their own images, and stores [`STORED_OBS`] rows.
    #[test]
    fn mirror_rows_pair_the_images() {
        let rows = mirror_rows();
        assert_eq!(rows.iter().filter(|r| !r.1).count(), STORED_OBS);
        assert_eq!(rows[1], (1, false));
        assert_eq!(rows[2], (1, true));
        assert_eq!(rows[3 + PROFILE - 1], (rows[3].0, true));
        assert!(!rows[0].1 && !rows[3 + PROFILE / 2].1);
        let mut stored: Vec<usize> = rows.iter().filter(|r| !r.1).map(|r| r.0).collect();
        stored.dedup();
        assert_eq!(stored, (0..STORED_OBS).collect::<Vec<_>>());
    }
}
