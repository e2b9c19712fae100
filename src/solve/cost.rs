//! The resource model (method.md §7): from a validated design and its solver settings, before
//! anything is allocated, the size of the problem (frequency points, harmonics, ring size, cell
//! size, wheels), an upper bound on the solve's peak memory and a measure of its work, and which
//! setting drives the cost and what would bring it down.
//!
//! The memory bound follows the solver's own allocations phase by phase: the set-up sweep that
//! stores one cell inverse per grid frequency, the preconditioner blocks, the GMRES iteration
//! with its Krylov basis and moving-load products, and the passage histories. The peak is the
//! largest phase plus a fixed base (code, stacks, the parsed design). Every count is computed
//! in `f64` and saturates, so absurd settings give a finite, huge estimate at once instead of an
//! overflow.

use std::f64::consts::PI;
use std::fmt;

use serde::Serialize;

use super::bands::train_length;
use super::cell::{Point, PointResponse, STORED_OBS};
use super::damping::DampingLaw;
use super::lower::{N_OBS, PROFILE};
use super::precond;
use super::{BATCH, CHUNK, RESTART, RING_DECAY_DB, RING_MARGIN_M, RING_MIN};
use crate::fmt::{bytes, sig3};
use crate::model::{Design, Load, skeleton};

const MIB: f64 = 1024.0 * 1024.0;

/// Resident memory of the process before the solve: code and data pages of the binary and its
/// libraries, the parsed design, bytes. Measured with the 19 MB binary that writes the Word,
/// Excel, PNG and PDF annex (2026-12-24): 7.8 MB for `trackcheck validate` of Sheng's preset,
/// 9.8 MB for solving it (the smallest preset, whose solve itself allocates under 1 MB) on 2
/// threads; before those formats, with an 11 MB binary, 6.4 and 8.2 MB.
const BASE_BYTES: f64 = 8.5 * MIB;
/// Resident memory per worker thread beyond its allocations (stack pages, allocator arena
/// headers), bytes.
const PER_THREAD_BYTES: f64 = 1.0 * MIB;
/// Bookkeeping of one heap allocation (chunk header and alignment padding: faer aligns its
/// matrices to 64 bytes), bytes.
const ALLOC_OVERHEAD: f64 = 80.0;
/// Allocator fragmentation of the set-up sweep, as a fraction of one `N×N` complex matrix per
/// grid point. The worker's DFT, LU and inverse buffers are reused from point to point; each
/// point's stored cell matrix (two single-precision arrays), transfer rows and small vectors are
/// allocated between the transient receptance matrix of the lower structure and its beam
/// solves, whose holes are not all reused. Measured with glibc 2.36 on 2 threads for the
/// presets and the variants of `tests/cost.rs`: resident minus live storage under 0.1 of an
/// `N×N` complex matrix per point (before the buffers were reused, with four transient matrices
/// per point: 0.04–0.91). The bound takes 0.25.
const FRAGMENTATION: f64 = 0.25;
/// Reference fastener pitch for "many fasteners", m (typical 0.55–0.65 m).
const REFERENCE_PITCH_M: f64 = 0.6;
/// Reference speed for "low speed", m/s (120 km/h, the presets' design speed).
const REFERENCE_SPEED: f64 = 120.0 / 3.6;
/// Reference train length for "long train", m (about a 4-car metro train).
const REFERENCE_TRAIN_M: f64 = 100.0;
/// Highest speed a fix may suggest, m/s (400 km/h).
const MAX_FIX_SPEED: f64 = 400.0 / 3.6;
/// A knob counts as a driver when setting it to its reference cuts the estimate by this factor.
const DRIVER_FACTOR: f64 = 1.5;
/// Exact distinct wheel separations are counted up to this many wheels (a `J²` sort); above,
/// the bound `J(J−1)+1` is used.
const EXACT_SEPARATIONS_MAX_WHEELS: usize = 512;

/// Clamps a count or size to a finite, non-negative number (`NaN` counts as unbounded).
fn sat(x: f64) -> f64 {
    if x.is_nan() {
        f64::MAX
    } else {
        x.clamp(0.0, f64::MAX)
    }
}

/// A count the solver converts with `as usize` (`NaN` becomes 0 there too), kept in `f64`.
fn count(x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, f64::MAX)
    }
}

/// Bytes of a faer `r × c` complex matrix: faer pads each column to 64 bytes (4 values).
fn mat(r: f64, c: f64) -> f64 {
    sat(16.0 * sat((r / 4.0).ceil() * 4.0) * c + ALLOC_OVERHEAD)
}

/// Bytes of a vector of `n` complex values.
fn cvec(n: f64) -> f64 {
    sat(16.0 * n + ALLOC_OVERHEAD)
}

/// Bytes of a vector of `n` real values.
fn rvec(n: f64) -> f64 {
    sat(8.0 * n + ALLOC_OVERHEAD)
}

/// `2^⌈log₂ x⌉` in `f64` (the FFT lengths).
fn pow2(x: f64) -> f64 {
    if x <= 1.0 {
        1.0
    } else {
        sat(x.log2().ceil().exp2())
    }
}

/// Sum of sizes, saturating.
fn sum(parts: &[f64]) -> f64 {
    sat(parts.iter().fold(0.0, |a, b| a + b))
}

/// One term of the memory estimate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MemoryPart {
    /// What is stored.
    pub what: &'static str,
    /// Bytes.
    pub bytes: f64,
}

/// Work of one solve in complex multiply–adds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Work {
    /// Set-up: one lower-structure solve, one DFT of the cell matrix and one `N×N` inverse per
    /// grid frequency, and the preconditioner.
    pub setup: f64,
    /// One iteration of the wheel-force solve: one moving-load product over every grid point.
    pub per_iteration: f64,
    /// The passage histories: one more product and one FFT per fastener and observed quantity.
    pub passage: f64,
    /// Upper bound with `solver.max-iterations` iterations, for every irregularity realisation.
    pub bound: f64,
}

/// What makes a solve large, and what would bring it down.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Driver {
    /// The design-file key (or quantity) that drives the cost, for example `train.speed`.
    pub setting: &'static str,
    /// By how much the estimate falls when that setting is brought to its reference (120 km/h,
    /// 200 Hz, wavenumber factor 3, the automatic ring, a 0.6 m fastener pitch, a 100 m train,
    /// no beam subdivision).
    pub factor: f64,
    /// Why it drives the cost, with the design's values.
    pub why: String,
    /// A change of that setting that brings the estimate within the limit the estimate was
    /// checked against (set by [`Estimate::check`]; `None` if no change within its range does).
    pub fix: Option<String>,
    #[serde(skip)]
    knob: Knob,
}

/// The resource estimate of one solve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Estimate {
    /// Design name.
    pub design: String,
    /// Frequency points of the ω grid (`ω > 0` half), `n_ω`.
    pub frequency_points: f64,
    /// Highest harmonic `K`.
    pub harmonics: f64,
    /// Ring size `n_B`.
    pub ring_spans: f64,
    /// Why that ring size (as [`super::SolveInfo::ring_reason`]).
    pub ring_reason: String,
    /// Fasteners per cell `N`: the unknowns of the cell system at each frequency.
    pub cell_unknowns: f64,
    /// Wavenumber band (harmonics coupled at one frequency), at most.
    pub band: f64,
    /// Wheels `J`.
    pub wheels: usize,
    /// Irregularity realisations solved on the one set-up (1 for a deterministic irregularity).
    pub realisations: usize,
    /// Worker threads the estimate assumes.
    pub threads: usize,
    /// Upper bound on the peak resident memory of the solve, bytes.
    pub peak_bytes: f64,
    /// The terms of the peak phase (they sum to [`Self::peak_bytes`]).
    pub parts: Vec<MemoryPart>,
    /// Which solver phase holds the peak.
    pub peak_phase: &'static str,
    /// Work.
    pub work: Work,
    /// The settings that drive the cost, largest first (empty when nothing stands out).
    pub drivers: Vec<Driver>,
    #[serde(skip)]
    load: Load,
    /// The design without its realisations ([`skeleton`]).
    #[serde(skip)]
    design_copy: Box<Design>,
}

/// The grid and problem dimensions, in `f64`.
#[derive(Debug, Clone)]
struct Dims {
    n: f64,
    j: f64,
    /// Distinct wheel separations (preconditioner).
    nd: f64,
    k: f64,
    slots: f64,
    ring: f64,
    ring_reason: String,
    /// Ring size by train length alone (with the minimum).
    ring_by_len: f64,
    /// Points of the finest uniform grid up to `ω_max` (the spectra's length).
    n_omega: f64,
    /// Computed points of the graded grid.
    points: f64,
    /// Samples of a passage history.
    hist: f64,
    width: f64,
    f0: f64,
    /// Highest irregularity harmonic order.
    max_order: f64,
    /// Spacing of the preconditioner's comb windows (floating slabs per span).
    comb: Option<usize>,
    has_girder: bool,
    /// Support points of all slabs (girder loads under a slab layer).
    n_a: f64,
    /// Fasteners and supports per slab.
    nf: f64,
    na: f64,
    nodes_s: f64,
    nodes_g: f64,
    loads_g: f64,
    threads: f64,
    max_iterations: f64,
    /// Irregularity cases (realisations) solved on the one set-up.
    cases: f64,
}

/// The slowest decaying lower-structure mode `(decay time, name, frequency, effective loss)`.
fn slowest_mode(design: &Design, law: &DampingLaw) -> Option<(f64, String, f64, f64)> {
    super::bands::slowest_mode(design, law).map(|m| (m.t60, m.name, m.f, m.eta))
}

/// Distinct wheel separations `s_l − s_j` (merged within 1 nm, as the preconditioner does), or
/// the bound `J(J−1)+1` for very long trains.
fn separations(design: &Design) -> f64 {
    let s: Vec<f64> = design.train.wheels.iter().map(|w| w.offset).collect();
    let j = s.len();
    if j > EXACT_SEPARATIONS_MAX_WHEELS {
        return sat(j as f64 * (j as f64 - 1.0) + 1.0);
    }
    let mut d: Vec<f64> = Vec::with_capacity(j * j);
    for a in &s {
        for b in &s {
            d.push(b - a);
        }
    }
    d.sort_by(f64::total_cmp);
    // Clusters of width < 1e-9: each holds at most one of the preconditioner's representatives
    // (which are pairwise ≥ 1e-9 apart), so their count bounds the preconditioner's.
    let mut count = 0usize;
    let mut start = f64::NEG_INFINITY;
    for x in d {
        if count == 0 || x - start >= 1e-9 {
            count += 1;
            start = x;
        }
    }
    count.max(1) as f64
}

fn dims(design: &Design, load: &Load, nd: f64, threads: usize) -> Dims {
    let law = DampingLaw::new(design);
    let c = design.train.speed;
    let span = design.span;
    let f0 = c / span;
    let omega0 = 2.0 * PI * f0;
    let max_order = load.max_order as f64;
    let nf = design.fasteners_per_cell();
    let k = count(design.solver.force_harmonics(f0, nf))
        .max(max_order)
        .max(1.0);
    let n = nf as f64;
    let beta_max = design.solver.wavenumber_factor_for(k, nf) * 2.0 * PI / design.fastener_pitch();
    let plan = super::bands::Plan::new(design, &law, omega0);
    let (ring, ring_reason, ring_by_len) = (plan.ring_max(), plan.reason(), plan.ring_by_len);
    let d_omega = omega0 / ring;
    // The top's harmonic (`solve::top_harmonic`): the fastener-passing floor does not raise it.
    let k_top = count(design.solver.band_harmonics(f0))
        .max(max_order)
        .max(1.0)
        .min(k);
    let omega_max = super::bands::grid_top(k_top, max_order, omega0, c, beta_max);
    let n_omega = count((omega_max / d_omega - 0.5).floor()) + 1.0;
    let points = sat(plan.points(omega0, omega_max));
    let omega_c = super::bands::convected_top(k, omega0, c, beta_max);
    let hist = sat(ring * super::bands::samples_per_span(omega0, omega_c));
    let span_w = sat(c * beta_max / omega0);
    let slots = sat(2.0 * k + 1.0);
    // The integers in a window `[x − s, x + s]`: at most `⌊2s⌋ + 1` for any real `s`.
    let width = sat((2.0 * span_w).floor() + 1.0).min(slots);
    let sub = design.solver.beam_subdivision.max(1) as f64;
    let nodes = |points: f64| sat(sat((points - 1.0).max(0.0) * sub) + 1.0);
    let has_slab = design.has_slab_layer();
    let (n_a, nf, na, nodes_s) = match (has_slab, design.slab, design.support) {
        (true, Some(s), Some(sp)) => {
            let nf = design.fastener.per_slab as f64;
            let na = sp.per_slab as f64;
            (s.count as f64 * na, nf, na, nodes(2.0 + nf + na))
        }
        _ => (0.0, 0.0, 0.0, 0.0),
    };
    let has_girder = design.effective_girder().is_some();
    let loads_g = if has_slab { n_a } else { n };
    let nodes_g = if has_girder {
        nodes(5.0 + loads_g + PROFILE as f64)
    } else {
        0.0
    };
    Dims {
        n,
        j: design.train.wheels.len() as f64,
        nd,
        k,
        slots,
        ring,
        ring_reason,
        ring_by_len,
        n_omega,
        points,
        hist,
        width,
        f0,
        max_order,
        comb: precond::comb(super::slabs_per_span(design), design.fasteners_per_cell()),
        has_girder,
        n_a,
        nf,
        na,
        nodes_s,
        nodes_g,
        loads_g,
        threads: threads.max(1) as f64,
        max_iterations: design.solver.max_iterations as f64,
        cases: load.cases.max(1) as f64,
    }
}

/// Bytes of one beam-line receptance evaluation: five block arrays (`D`, `B`, `S⁻¹`, up,
/// diagonal; 2×2 complex blocks) and one column over the nodes, and the output.
fn beam_receptance(nodes: f64, obs: f64, loads: f64) -> f64 {
    sum(&[
        5.0 * (64.0 * nodes + ALLOC_OVERHEAD),
        cvec(nodes),
        cvec(obs * loads),
    ])
}

/// The memory phases `(name, parts)`.
fn phases(m: &Dims) -> Vec<(&'static str, Vec<MemoryPart>)> {
    let part = |what: &'static str, bytes: f64| MemoryPart {
        what,
        bytes: sat(bytes),
    };
    let (n, j, t) = (m.n, m.j, m.threads);
    let nn = mat(n, n);
    // The stored cell matrix in half storage: the strict lower triangle's real and imaginary
    // parts in single precision, the diagonal in double; the transfer rows of the observed
    // quantities up to their mirror images, in single precision.
    let cell = sum(&[
        2.0 * (4.0 * super::cellmat::stored_len(n as usize) as f64 + ALLOC_OVERHEAD),
        cvec(n),
    ]);
    let point = sum(&[
        cell,
        cvec(n),
        if m.has_girder {
            8.0 * STORED_OBS as f64 * n + ALLOC_OVERHEAD
        } else {
            0.0
        },
        // The set-up collects through a list of vectors and appends: twice the struct.
        2.0 * std::mem::size_of::<Point>() as f64,
    ]);
    let points = part(
        "per-frequency cell inverses (half storage), lattice eigenvalues and transfer rows",
        m.points * (point + FRAGMENTATION * nn),
    );
    let tables = part(
        "wheel travel phases and harmonic tables",
        sum(&[cvec(m.points * j), cvec(j * m.slots), cvec(m.slots)]),
    );
    let lower_geometry = part("lower-structure beam lines", 24.0 * (m.nodes_s + m.nodes_g));
    let fixed = t * PER_THREAD_BYTES;
    // Set-up, per thread: the reused buffers (the cell matrix, its inverse, two DFT passes, the
    // LU workspace), and per point the lower-structure solve (the receptance `R`, the beam
    // solves, the transfer rows) and the stored point being built. The gemm kernels pack at
    // most both operands.
    let girder_h = if m.has_girder {
        beam_receptance(m.nodes_g, m.loads_g + 3.0 + PROFILE as f64, m.loads_g)
    } else {
        0.0
    };
    let slab = if m.n_a > 0.0 {
        let np = m.nf + m.na;
        sum(&[
            beam_receptance(m.nodes_s, np, np),
            2.0 * mat(m.n_a, m.n_a),
            2.0 * mat(m.n_a, n),
            16.0 * m.n_a,
        ])
    } else {
        0.0
    };
    let transfer = cvec(N_OBS as f64 * n);
    let response = sum(&[girder_h, slab, nn, transfer]);
    // The split buffers of the symmetric factorisation (super::syminv) and its diagonal shift.
    let symmetric = super::syminv::SymmetricInverse::bytes(m.n as usize)
        + super::syminv::SymmetricInverse::BUFFERS as f64 * ALLOC_OVERHEAD
        + cvec(n);
    let buffers = sum(&[
        2.0 * nn,
        2.0 * cvec(n * n),
        4.0 * cvec(n),
        16.0 * n + 16.0 * n * 128.0,
        symmetric,
    ]);
    let gemm = (2.0 * nn).min(256.0 * MIB);
    let setup_thread = sat(buffers + response + point + gemm + 4.0 * cvec(n + 1.0));
    let setup = vec![
        points.clone(),
        tables.clone(),
        lower_geometry.clone(),
        part(
            "set-up scratch per thread (receptance, DFT passes, LU)",
            t * setup_thread + fixed,
        ),
    ];
    // Preconditioner: per-chunk partial sums of the self terms over the distinct wheel
    // separations, the separations' phases at every point, and per thread one window's
    // coupling sums and its matrix; then one factored `J·E × J·E` block per window of harmonics
    // (kept through the solve).
    let (n_win, e_win, n_single) = precond::windows(m.k as usize, m.max_order as usize);
    let (n_win, dim_win) = (n_win as f64, j * e_win as f64);
    let (n_comb, e_comb, n_sub) = precond::comb_windows(m.k as usize, m.max_order as usize, m.comb);
    let dim_comb = j * e_comb as f64;
    let inv = part(
        "preconditioner windows (one factored J·E × J·E block per window of harmonics, J × J above the windows; the comb windows of a floating-slab track)",
        n_win * (mat(dim_win, dim_win) + 2.0 * rvec(dim_win))
            + n_comb as f64 * (mat(dim_comb, dim_comb) + 2.0 * rvec(dim_comb))
            + (n_single + n_sub) as f64 * (mat(j, j) + 2.0 * rvec(j)),
    );
    let blocks = 4.0 * t;
    let e2 = (e_win * e_win) as f64;
    let precond = vec![
        points.clone(),
        tables.clone(),
        lower_geometry.clone(),
        inv.clone(),
        part(
            "preconditioner partial sums",
            sum(&[
                (blocks + 1.0) * cvec(m.slots * m.nd),
                rvec(j * j),
                rvec(m.nd),
                blocks * (cvec(m.slots) + cvec(m.nd)),
                m.points * (cvec(m.nd) + 16.0),
                t * sum(&[
                    2.0 * cvec(e2 * m.nd),
                    2.0 * cvec(e2),
                    2.0 * mat(dim_win, dim_win),
                    cvec(dim_win),
                ]),
            ]) + fixed,
        ),
    ];
    // GMRES: a Krylov basis of RESTART + 1 vectors of J·K harmonics, the Hessenberg matrix, the
    // work vectors; each operator application collects one J×(2K+1) partial product per group
    // of CHUNK grid points.
    let unknowns = j * m.k;
    let js = cvec(j * m.slots);
    // Up to BATCH realisations iterate together, each with its own basis.
    let lockstep = m.cases.min(BATCH as f64);
    let krylov = part(
        "GCR Krylov basis and work vectors (shared by the realisations solved in lockstep)",
        lockstep
            * sum(&[
                (RESTART as f64 + 1.0) * cvec(unknowns),
                (RESTART as f64 + 1.0) * rvec(RESTART as f64),
                12.0 * cvec(unknowns),
                6.0 * js,
            ]),
    );
    let groups = (m.points / CHUNK as f64).ceil();
    let products = part(
        "moving-load product partial sums (one per group of 64 frequencies)",
        sum(&[
            (groups + 4.0) * js,
            t * (2.0 * cvec(n) + 2.0 * cvec(CHUNK as f64 * m.slots) + 2.0 * nn.min(256.0 * MIB)),
        ]) + fixed,
    );
    // The solutions of the realisations solved so far are kept (each: the wheel series and
    // spectra, the passage signals and the fastener envelopes).
    let hist = m.hist;
    let wheel_hist = pow2(8.0 * m.k).max(256.0);
    let signals = if m.has_girder { 6.0 } else { 2.0 };
    let one_solution = sum(&[
        j * sum(&[3.0 * rvec(wheel_hist), 2.0 * cvec(m.k + 1.0)]),
        signals * sum(&[rvec(hist), rvec(m.n_omega)]),
        40.0 * n,
    ]);
    let stored = part(
        "solutions of the other irregularity realisations",
        (m.cases - 1.0) * one_solution,
    );
    let gmres = vec![
        points.clone(),
        tables.clone(),
        lower_geometry.clone(),
        inv.clone(),
        krylov,
        products,
        stored.clone(),
    ];
    // Passage: fastener forces and slab displacements at every grid point, then one history of
    // `ring·q` samples per fastener (each thread's dropped after its envelope), observed signal
    // and girder profile point, and the spectra of the observed signals.
    let responses = part(
        "fastener responses at every frequency",
        m.points
            * sum(&[
                2.0 * std::mem::size_of::<PointResponse>() as f64,
                2.0 * cvec(n),
            ]),
    );
    let profile = if m.has_girder { PROFILE as f64 } else { 0.0 };
    let histories = part(
        "passage histories and spectra",
        sum(&[
            (1.0 + signals + profile) * rvec(hist),
            signals * rvec(m.n_omega),
            2.0 * cvec(hist),
            40.0 * n,
            4.0 * js,
        ]),
    );
    let passage_thread = part(
        "passage scratch per thread (FFT buffers)",
        t * sum(&[
            cvec(m.points),
            3.0 * cvec(hist),
            3.0 * rvec(hist),
            2.0 * cvec(n),
        ]) + j * sum(&[
            3.0 * rvec(wheel_hist),
            3.0 * cvec(m.k + 1.0),
            2.0 * cvec(wheel_hist),
        ]) + fixed,
    );
    let passage = vec![
        points,
        tables,
        lower_geometry,
        inv,
        responses,
        histories,
        passage_thread,
        stored,
    ];
    vec![
        ("set-up", setup),
        ("preconditioner", precond),
        ("wheel-force iteration", gmres),
        ("passage histories", passage),
    ]
}

fn work(m: &Dims) -> Work {
    let n = m.n;
    let log_n = n.max(2.0).log2();
    let lower = m.nodes_s * (m.nf + m.na)
        + m.nodes_g * m.loads_g
        + m.n_a.powi(3) / 3.0
        + m.n_a * m.n_a * n
        + m.nf * m.na * n;
    let per_point_setup = n.powi(3) + 2.0 * n * n * log_n + lower + m.width;
    // The preconditioner: the self terms of the band and the coupling of the harmonics near
    // β = 0 within each window, over the separations, then the windows' LU factorisations.
    let (n_win, e_win, n_single) = precond::windows(m.k as usize, m.max_order as usize);
    let (n_win, e_win, n_single) = (n_win as f64, e_win as f64, n_single as f64);
    let near = (2.0 * precond::BETA_FRACTION * n + 1.0).min(m.width);
    let dim_win = m.j * e_win;
    // The comb windows: per point the teeth of each residue near β = 0, a window of `E_c`
    // teeth each, and the subtracted single-harmonic blocks.
    let (n_comb, e_comb, n_sub) = precond::comb_windows(m.k as usize, m.max_order as usize, m.comb);
    let (n_comb, e_comb, n_sub) = (n_comb as f64, e_comb as f64, n_sub as f64);
    let near_comb = if m.comb.is_some() {
        (2.0 * precond::COMB_BETA * n + 1.0).min(m.width)
    } else {
        0.0
    };
    let dim_comb = m.j * e_comb;
    let near_self = (2.0 * precond::SELF_BETA * n + 1.0).min(m.width);
    let precond = m.points * (near_self + near * e_win + near_comb * e_comb) * m.nd
        + n_win * dim_win.powi(3) / 3.0
        + n_comb * dim_comb.powi(3) / 3.0
        + (n_single + n_sub) * m.j.powi(3) / 3.0;
    let setup = sat(m.points * per_point_setup + precond);
    let per_iteration = sat(m.points * (n * n + 2.0 * m.j * m.width + m.width)
        + n_win * dim_win * dim_win
        + n_comb * dim_comb * dim_comb
        + (n_single + n_sub) * m.j * m.j);
    let hist = m.hist;
    let passage = sat(m.points * (n * n + 2.0 * n * log_n + N_OBS as f64 * n)
        + (n + 6.0 + PROFILE as f64) * hist * hist.log2());
    Work {
        setup,
        per_iteration,
        passage,
        bound: sat(setup + m.cases * (m.max_iterations * per_iteration + passage)),
    }
}

/// Peak bytes of the largest phase, with the base.
fn peak(m: &Dims) -> (f64, &'static str, Vec<MemoryPart>) {
    let mut best: Option<(f64, &'static str, Vec<MemoryPart>)> = None;
    for (name, parts) in phases(m) {
        let total = sum(&parts.iter().map(|p| p.bytes).collect::<Vec<_>>());
        if best.as_ref().is_none_or(|b| total > b.0) {
            best = Some((total, name, parts));
        }
    }
    let (total, name, mut parts) = best.expect("four phases");
    parts.push(MemoryPart {
        what: "base (code, libraries, parsed design, thread stacks)",
        bytes: BASE_BYTES,
    });
    (sat(total + BASE_BYTES), name, parts)
}

fn peak_of(design: &Design, load: &Load, nd: f64, threads: usize) -> f64 {
    peak(&dims(design, load, nd, threads)).0
}

/// Estimates the resources of solving `design` with the current rayon thread count.
pub fn estimate(design: &Design) -> Estimate {
    estimate_with_threads(design, rayon::current_num_threads())
}

/// Estimates the resources of solving `design` on `threads` worker threads.
pub fn estimate_with_threads(design: &Design, threads: usize) -> Estimate {
    let load = Load::of(design);
    estimate_load(&skeleton(design, &load), load, threads)
}

/// The estimated peak memory of solving `design` under the irregularity cases `load` counts,
/// bytes: [`estimate_load`]'s `peak_bytes` without its drivers (for checking many load cases).
pub fn peak_bytes(design: &Design, load: &Load, threads: usize) -> f64 {
    let threads = threads.max(1);
    peak_of(design, load, separations(design), threads)
}

/// Estimates the resources of solving `design` under the irregularity cases `load` counts
/// (its own irregularity and realisations are ignored), on `threads` worker threads: the
/// estimate of a load case, before its realisations are copied into the design.
pub fn estimate_load(design: &Design, load: Load, threads: usize) -> Estimate {
    let threads = threads.max(1);
    let design = if design.realisations.is_some() {
        skeleton(design, &load)
    } else {
        Design {
            irregularity: load.proxy(),
            ..design.clone()
        }
    };
    let nd = separations(&design);
    let m = dims(&design, &load, nd, threads);
    let (peak_bytes, peak_phase, parts) = peak(&m);
    let drivers = drivers((&design, &load), &m, nd, threads, peak_bytes);
    Estimate {
        design: design.name.clone(),
        frequency_points: m.points,
        harmonics: m.k,
        ring_spans: m.ring,
        ring_reason: m.ring_reason.clone(),
        cell_unknowns: m.n,
        band: m.width,
        wheels: design.train.wheels.len(),
        realisations: load.cases.max(1),
        threads,
        peak_bytes,
        parts,
        peak_phase,
        work: work(&m),
        drivers,
        load,
        design_copy: Box::new(design),
    }
}

/// The knobs that can drive the cost.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Knob {
    Speed,
    MaxFrequency,
    WavenumberFactor,
    RingSpans,
    RingDecay,
    TrainLength,
    Fasteners,
    BeamSubdivision,
    Realisations,
}

const KNOBS: [Knob; 9] = [
    Knob::Speed,
    Knob::MaxFrequency,
    Knob::WavenumberFactor,
    Knob::RingSpans,
    Knob::RingDecay,
    Knob::TrainLength,
    Knob::Fasteners,
    Knob::BeamSubdivision,
    Knob::Realisations,
];

/// `design` with `n` fasteners per cell at pitch `L/n` (the slab count kept).
fn with_fasteners(design: &Design, n: usize) -> Design {
    let mut d = design.clone();
    let per_cell_units = design.fasteners_per_cell() / design.fastener.per_slab.max(1);
    let per_slab = n.div_ceil(per_cell_units.max(1)).max(1);
    d.fastener.per_slab = per_slab;
    d.fastener.spacing = d.span / d.fasteners_per_cell() as f64;
    d
}

/// `design` with only its leading wheels within `length` m.
fn with_train_length(design: &Design, length: f64) -> Design {
    let mut d = design.clone();
    d.train.wheels.retain(|w| -w.offset <= length + 1e-9);
    if d.train.wheels.is_empty() {
        d.train.wheels = design.train.wheels.iter().take(1).cloned().collect();
    }
    d
}

/// The design with `knob` at its reference value, or `None` when it is already there.
fn reference(knob: Knob, design: &Design, m: &Dims) -> Option<Design> {
    let mut d = design.clone();
    match knob {
        Knob::Speed => (design.train.speed < REFERENCE_SPEED).then(|| {
            d.train.speed = REFERENCE_SPEED;
            d
        }),
        Knob::MaxFrequency => (design.solver.max_frequency > 200.0).then(|| {
            d.solver.max_frequency = 200.0;
            d
        }),
        // The reference is the automatic factor: a factor set above it drives the cost.
        Knob::WavenumberFactor => design.solver.wavenumber_factor.and_then(|w| {
            d.solver.wavenumber_factor = None;
            (w > super::wavenumber_factor(&d)).then_some(d)
        }),
        Knob::RingSpans => design.solver.ring_spans.map(|_| {
            d.solver.ring_spans = None;
            d
        }),
        Knob::RingDecay => {
            (design.solver.ring_spans.is_none() && m.ring > m.ring_by_len).then(|| {
                d.solver.ring_spans = Some(sat(m.ring_by_len).min(usize::MAX as f64) as usize);
                d
            })
        }
        Knob::TrainLength => (train_length(design) > REFERENCE_TRAIN_M)
            .then(|| with_train_length(design, REFERENCE_TRAIN_M)),
        Knob::Fasteners => {
            let n_ref = (design.span / REFERENCE_PITCH_M).ceil().max(1.0);
            (m.n > n_ref).then(|| with_fasteners(design, n_ref as usize))
        }
        Knob::BeamSubdivision => (design.solver.beam_subdivision > 1).then(|| {
            d.solver.beam_subdivision = 1;
            d
        }),
        // The design is unchanged; its load is one case (see `drivers`).
        Knob::Realisations => (m.cases > 1.0).then_some(d),
    }
}

fn setting(knob: Knob, m: &Dims, design: &Design) -> &'static str {
    match knob {
        Knob::Speed => "train.speed",
        Knob::MaxFrequency => "solver.max-frequency",
        Knob::WavenumberFactor => "solver.wavenumber-factor",
        Knob::RingSpans => "solver.ring-spans",
        Knob::RingDecay => {
            if m.ring_reason.starts_with("slab bounce") && design.support.is_some() {
                "support.stiffness"
            } else {
                "girder.loss-factor"
            }
        }
        Knob::TrainLength => "train",
        Knob::Fasteners => "fastener.per-slab",
        Knob::BeamSubdivision => "solver.beam-subdivision",
        Knob::Realisations => "irregularity.spectrum.realisations",
    }
}

/// A count or value for a message: whole numbers as they are, three significant figures
/// otherwise, exponent notation beyond 10⁷.
fn num(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        return if x.is_nan() {
            "—".into()
        } else {
            "∞".into()
        };
    }
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        return format!("{x:.2e}");
    }
    if x.fract() == 0.0 {
        return format!("{x:.0}");
    }
    sig3(x)
}

fn why(knob: Knob, design: &Design, m: &Dims) -> String {
    let s = &design.solver;
    match knob {
        Knob::Speed => format!(
            "at train.speed {} km/h a span passes at f₀ = c/L = {} Hz, so solver.max-frequency {} \
             Hz takes K = {} harmonics on {} frequency points",
            sig3(design.train.speed * 3.6),
            num(m.f0),
            num(s.max_frequency),
            num(m.k),
            num(m.n_omega)
        ),
        Knob::MaxFrequency => format!(
            "solver.max-frequency {} Hz takes K = {} harmonics of f₀ = {} Hz, on {} frequency points",
            num(s.max_frequency),
            num(m.k),
            num(m.f0),
            num(m.n_omega)
        ),
        Knob::WavenumberFactor => format!(
            "solver.wavenumber-factor {} couples a band of {} harmonics at every frequency and \
             extends the grid to {} frequency points",
            num(super::wavenumber_factor(design)),
            num(m.width),
            num(m.n_omega)
        ),
        Knob::RingSpans => format!(
            "solver.ring-spans {} makes the frequency step f₀/{}: {} frequency points",
            num(m.ring),
            num(m.ring),
            num(m.n_omega)
        ),
        Knob::RingDecay => {
            let law = DampingLaw::new(design);
            let (t, name, f, eta) =
                slowest_mode(design, &law).unwrap_or((0.0, "mode".to_string(), 0.0, 0.0));
            format!(
                "the automatic ring covers {RING_DECAY_DB:.0} dB of decay of the {name} ({} Hz, \
                 loss factor {}: {} s), a ring of {} spans where the train alone needs {}, so {} \
                 frequency points",
                num(round3(f, false)),
                num(round3(eta, false)),
                num(round3(t, true)),
                num(m.ring),
                num(m.ring_by_len),
                num(m.n_omega)
            )
        }
        Knob::TrainLength => format!(
            "the train is {} m long with {} wheels: the ring spans the span, its length and {} m \
             ({} spans) and every slow mode's decay after its passage, and the tables and products \
             grow with the wheel count",
            num(train_length(design)),
            design.train.wheels.len(),
            RING_MARGIN_M,
            num(m.ring_by_len)
        ),
        Knob::Fasteners => format!(
            "{} fasteners per span: every one of the {} frequency points stores a {}×{} complex \
             cell inverse ({}), and the wavenumber band grows with the count",
            num(m.n),
            num(m.n_omega),
            num(m.n),
            num(m.n),
            bytes(mat(m.n, m.n))
        ),
        Knob::BeamSubdivision => format!(
            "solver.beam-subdivision {} gives {} beam nodes per frequency and thread",
            s.beam_subdivision,
            num(m.nodes_g + m.nodes_s)
        ),
        Knob::Realisations => format!(
            "{} irregularity realisations (a spectrum's `realisations`, a profile's columns) are \
             solved on the one set-up, each keeping its solution and its share of the Krylov \
             bases",
            num(m.cases)
        ),
    }
}

/// Rounds to three significant figures, up or down.
fn round3(x: f64, up: bool) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let scale = 10f64.powi(2 - x.log10().floor() as i32);
    let r = if up {
        (x * scale).ceil()
    } else {
        (x * scale).floor()
    };
    r / scale
}

/// Searches from `from` towards `to` (a geometric scan, then bisection) for the first value at
/// which `fits` holds; returns it.
fn search(from: f64, to: f64, fits: &dyn Fn(f64) -> bool) -> Option<f64> {
    if !(from.is_finite() && to.is_finite() && from > 0.0 && to > 0.0) {
        return None;
    }
    const SCAN: usize = 48;
    let ratio = (to / from).powf(1.0 / SCAN as f64);
    let mut prev = from;
    for i in 1..=SCAN {
        let x = if i == SCAN {
            to
        } else {
            from * ratio.powi(i as i32)
        };
        if fits(x) {
            let (mut bad, mut good) = (prev, x);
            for _ in 0..40 {
                let mid = (bad * good).sqrt();
                if fits(mid) {
                    good = mid;
                } else {
                    bad = mid;
                }
            }
            return Some(good);
        }
        prev = x;
    }
    None
}

/// A change of `knob` that brings the estimate within `limit`: the changed design and the
/// change as text.
fn fix(
    knob: Knob,
    (design, load): (&Design, &Load),
    m: &Dims,
    nd: f64,
    threads: usize,
    limit: f64,
) -> Option<(Design, String)> {
    let fits = |d: &Design| peak_of(d, load, nd, threads) <= limit;
    let checked = |d: Design, text: String| fits(&d).then_some((d, text));
    match knob {
        Knob::Speed => {
            let at = |v: f64| {
                let mut d = design.clone();
                d.train.speed = v;
                d
            };
            let top = MAX_FIX_SPEED.max(design.train.speed);
            let v = search(design.train.speed, top, &|v| fits(&at(v)))?;
            let kmh = round3(v * 3.6, true);
            checked(at(kmh / 3.6), format!("train.speed ≥ {} km/h", num(kmh)))
        }
        Knob::MaxFrequency => {
            let at = |f: f64| {
                let mut d = design.clone();
                d.solver.max_frequency = f;
                d
            };
            // The irregularity's own frequencies stay below the cut-off (validation).
            let floor = (load.max_order as f64 * m.f0).max(m.f0);
            let f = round3(
                search(design.solver.max_frequency, floor, &|f| fits(&at(f)))?,
                false,
            );
            checked(at(f), format!("solver.max-frequency ≤ {} Hz", num(f)))
        }
        Knob::WavenumberFactor => {
            let at = |w: f64| {
                let mut d = design.clone();
                d.solver.wavenumber_factor = Some(w);
                d
            };
            let w = round3(
                search(super::wavenumber_factor(design), 1.0, &|w| fits(&at(w)))?,
                false,
            );
            checked(at(w), format!("solver.wavenumber-factor ≤ {}", num(w)))
        }
        Knob::RingSpans => {
            let at = |r: f64| {
                let mut d = design.clone();
                d.solver.ring_spans = Some(r.floor().clamp(1.0, usize::MAX as f64) as usize);
                d
            };
            let r = search(m.ring, RING_MIN as f64, &|r| fits(&at(r)))?.floor();
            let mut auto = design.clone();
            auto.solver.ring_spans = None;
            let auto_ring = dims(&auto, load, nd, threads).ring;
            checked(
                at(r),
                format!(
                    "solver.ring-spans ≤ {} (`auto` chooses {})",
                    num(r),
                    num(auto_ring)
                ),
            )
        }
        Knob::RingDecay => {
            // A stiffer support (slab bounce) raises the mode frequency; otherwise set the ring.
            if let Some(sp) = design
                .support
                .filter(|_| m.ring_reason.starts_with("slab bounce"))
            {
                let at_k = |k: f64| {
                    let mut d = design.clone();
                    if let Some(s) = d.support.as_mut() {
                        s.stiffness = k;
                    }
                    d
                };
                if let Some(k) = search(sp.stiffness, sp.stiffness * 1e6, &|k| fits(&at_k(k))) {
                    let k = round3(k, true);
                    if let Some(found) = checked(
                        at_k(k),
                        format!(
                            "support.stiffness ≥ {} N/m (a stiffer support decays faster)",
                            num(k)
                        ),
                    ) {
                        return Some(found);
                    }
                }
            }
            let at = |r: f64| {
                let mut d = design.clone();
                d.solver.ring_spans = Some(r.floor().clamp(1.0, usize::MAX as f64) as usize);
                d
            };
            let r = search(m.ring, m.ring_by_len, &|r| fits(&at(r)))?.floor();
            checked(
                at(r),
                format!(
                    "solver.ring-spans: {} set explicitly (the passage window then holds less than \
                     {RING_DECAY_DB:.0} dB of its decay)",
                    num(r)
                ),
            )
        }
        Knob::TrainLength => {
            let at = |len: f64| with_train_length(design, len);
            // The bound on the wheel separations, so the check needs no sort per trial.
            let fits_bound = |d: &Design| {
                let j = d.train.wheels.len() as f64;
                peak_of(d, load, sat(j * (j - 1.0) + 1.0), threads) <= limit
            };
            let len = search(train_length(design).max(1.0), 1.0, &|l| fits_bound(&at(l)))?;
            let d = at(len);
            let text = format!(
                "a train of its leading {} wheels ({} m)",
                d.train.wheels.len(),
                num(train_length(&d))
            );
            fits_bound(&d).then_some((d, text))
        }
        Knob::Fasteners => {
            let at = |n: f64| with_fasteners(design, n.floor().max(1.0) as usize);
            let d = at(search(m.n, 1.0, &|n| fits(&at(n)))?);
            let text = format!(
                "at most {} fasteners per span (fastener.per-slab {}, spacing {} m)",
                d.fasteners_per_cell(),
                d.fastener.per_slab,
                num(d.fastener_pitch())
            );
            checked(d, text)
        }
        Knob::BeamSubdivision => {
            let at = |s: f64| {
                let mut d = design.clone();
                d.solver.beam_subdivision = s.floor().clamp(1.0, usize::MAX as f64) as usize;
                d
            };
            let s = search(design.solver.beam_subdivision as f64, 1.0, &|s| {
                fits(&at(s))
            })?;
            let d = at(s);
            let text = format!("solver.beam-subdivision ≤ {}", d.solver.beam_subdivision);
            checked(d, text)
        }
        Knob::Realisations => {
            let with = |n: f64| Load {
                cases: n.floor().clamp(1.0, usize::MAX as f64) as usize,
                ..*load
            };
            let fits_n = |n: f64| peak_of(design, &with(n), nd, threads) <= limit;
            let n = search(load.cases as f64, 1.0, &fits_n)?.floor();
            fits_n(n).then(|| {
                (
                    design.clone(),
                    format!("at most {} realisations per solve", num(n)),
                )
            })
        }
    }
}

/// The drivers: every knob whose reference value cuts the estimate by [`DRIVER_FACTOR`] or
/// more, largest cut first.
fn drivers(
    (design, load): (&Design, &Load),
    m: &Dims,
    nd: f64,
    threads: usize,
    peak_bytes: f64,
) -> Vec<Driver> {
    let mut out: Vec<Driver> = KNOBS
        .iter()
        .filter_map(|&knob| {
            let r = reference(knob, design, m)?;
            let nd_r = if knob == Knob::TrainLength {
                separations(&r)
            } else {
                nd
            };
            let load_r = if knob == Knob::Realisations {
                Load { cases: 1, ..*load }
            } else {
                *load
            };
            let factor = peak_bytes / peak_of(&r, &load_r, nd_r, threads);
            (factor >= DRIVER_FACTOR).then(|| Driver {
                setting: setting(knob, m, design),
                factor,
                why: why(knob, design, m),
                fix: None,
                knob,
            })
        })
        .collect();
    out.sort_by(|a, b| b.factor.total_cmp(&a.factor));
    out
}

impl Estimate {
    /// Whether the estimate is within `max_memory` bytes.
    pub fn fits(&self, max_memory: u64) -> bool {
        self.peak_bytes <= max_memory as f64
    }

    /// `Ok` when the estimated peak memory is within `max_memory` bytes; otherwise a diagnostic
    /// naming what drives the cost and, for each driver, a change that brings the estimate within
    /// the limit.
    ///
    /// # Errors
    /// [`TooLarge`] when the estimate exceeds the limit.
    pub fn check(&self, max_memory: u64) -> Result<(), TooLarge> {
        if self.fits(max_memory) {
            return Ok(());
        }
        let design = &*self.design_copy;
        let nd = separations(design);
        let load = &self.load;
        let m = dims(design, load, nd, self.threads);
        let limit = max_memory as f64;
        // The main driver always; the others only where changing them alone fits.
        let drivers: Vec<Driver> = self
            .drivers
            .iter()
            .enumerate()
            .filter_map(|(i, d)| {
                let fix = fix(d.knob, (design, load), &m, nd, self.threads, limit).map(|f| f.1);
                (i == 0 || fix.is_some()).then(|| Driver { fix, ..d.clone() })
            })
            .collect();
        Err(TooLarge {
            design: self.design.clone(),
            origin: None,
            estimate: self.peak_bytes,
            limit,
            frequency_points: self.frequency_points,
            harmonics: self.harmonics,
            ring_spans: self.ring_spans,
            cell_unknowns: self.cell_unknowns,
            drivers,
        })
    }
}

/// Checks a design against a memory limit before any allocation: the estimate when it fits.
///
/// # Errors
/// [`TooLarge`] when the estimated peak memory exceeds `max_memory` bytes.
pub fn check_budget(design: &Design, max_memory: u64) -> Result<Estimate, TooLarge> {
    let e = estimate(design);
    e.check(max_memory)?;
    Ok(e)
}

/// A design whose solve would need more memory than allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct TooLarge {
    /// Design name.
    pub design: String,
    /// Where the design comes from (its file; for a study point, also the value studied), when
    /// the caller knows it.
    pub origin: Option<String>,
    /// Estimated peak memory, bytes.
    pub estimate: f64,
    /// The limit, bytes.
    pub limit: f64,
    /// Frequency points of the estimate.
    pub frequency_points: f64,
    /// Harmonics.
    pub harmonics: f64,
    /// Ring size.
    pub ring_spans: f64,
    /// Fasteners per cell.
    pub cell_unknowns: f64,
    /// What drives the cost, largest first, each with its fix.
    pub drivers: Vec<Driver>,
}

impl fmt::Display for TooLarge {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "design `{}`{} needs about {} of memory to solve, more than the limit of {} \
             ({} frequency points × {} fasteners, {} harmonics, ring of {} spans)",
            self.design,
            self.origin
                .as_ref()
                .map(|o| format!(" ({o})"))
                .unwrap_or_default(),
            bytes(self.estimate),
            bytes(self.limit),
            num(self.frequency_points),
            num(self.cell_unknowns),
            num(self.harmonics),
            num(self.ring_spans)
        )
    }
}

impl std::error::Error for TooLarge {}

impl miette::Diagnostic for TooLarge {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(super::error::code::TOO_LARGE))
    }

    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        let mut h = String::new();
        if self.drivers.is_empty() {
            h.push_str(
                "no single setting stands out: the design is large as a whole (fewer fasteners, \
                 a lower solver.max-frequency or a higher speed all reduce it)",
            );
        }
        for (i, d) in self.drivers.iter().enumerate() {
            if i > 0 {
                h.push('\n');
            }
            h.push_str(&format!("driven by {}: {}", d.setting, d.why));
            match &d.fix {
                Some(fix) => h.push_str(&format!("; it fits with {fix}")),
                None => h.push_str("; no change of it alone fits the limit"),
            }
        }
        h.push_str(
            "\nor allow more with --max-memory SIZE (the default is the smaller of 4 GiB and half \
             the machine's memory); `trackcheck solve --dry-run` prints the estimate",
        );
        Some(Box::new(h))
    }
}

/// Physical memory of the machine (or of the control group the process runs in, if smaller),
/// bytes; `None` where it cannot be read.
pub fn machine_memory() -> Option<u64> {
    let total = std::fs::read_to_string("/proc/meminfo").ok().and_then(|t| {
        t.lines()
            .find(|l| l.starts_with("MemTotal:"))
            .and_then(|l| l.split_whitespace().nth(1)?.parse::<u64>().ok())
            .map(|kib| kib.saturating_mul(1024))
    });
    let cgroup = [
        "/sys/fs/cgroup/memory.max",
        "/sys/fs/cgroup/memory/memory.limit_in_bytes",
    ]
    .iter()
    .filter_map(|p| std::fs::read_to_string(p).ok())
    .filter_map(|t| t.trim().parse::<u64>().ok())
    .min();
    match (total, cgroup) {
        (Some(t), Some(c)) => Some(t.min(c)),
        (t, c) => t.or(c),
    }
}

/// The default memory limit: the smaller of 4 GiB and half the machine's memory (4 GiB when the
/// machine's memory cannot be read), bytes.
pub fn default_max_memory() -> u64 {
    let four = 4u64 << 30;
    machine_memory().map_or(four, |m| four.min(m / 2))
}

impl fmt::Display for Estimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "trackcheck solve --dry-run: {}", self.design)?;
        writeln!(
            f,
            "Grid: {} frequency points, {} harmonics, ring of {} spans ({}); cell of {} fasteners, \
             wavenumber band of {} harmonics; {} wheels; {} threads.",
            num(self.frequency_points),
            num(self.harmonics),
            num(self.ring_spans),
            self.ring_reason,
            num(self.cell_unknowns),
            num(self.band),
            self.wheels,
            self.threads
        )?;
        writeln!(
            f,
            "Peak memory at most {} (in the {} phase):",
            bytes(self.peak_bytes),
            self.peak_phase
        )?;
        for p in &self.parts {
            writeln!(f, "  {:>10}  {}", bytes(p.bytes), p.what)?;
        }
        writeln!(
            f,
            "Work: {} complex multiply–adds to set up, {} per iteration (at most {} \
             iterations), {} for the passage.",
            num(self.work.setup),
            num(self.work.per_iteration),
            self.design_copy.solver.max_iterations,
            num(self.work.passage)
        )?;
        if self.drivers.is_empty() {
            writeln!(f, "No setting stands out as a cost factor.")?;
        }
        for d in &self.drivers {
            writeln!(
                f,
                "Cost factor: {} (×{} against its reference): {}.",
                d.setting,
                sig3(d.factor),
                d.why
            )?;
            if let Some(fix) = &d.fix {
                writeln!(f, "  Fits the limit with {fix}.")?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const GIB: f64 = 1024.0 * 1024.0 * 1024.0;

    fn load(path: &str) -> Design {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        match crate::input::load_design(&p) {
            Ok(l) => l.design,
            Err(e) => panic!("{}: {e:?}", p.display()),
        }
    }

    /// The presets and the variants of the measurement test (tests/cost.rs).
    fn cases() -> Vec<Design> {
        let mut paths: Vec<String> = [
            "presets/sheng2007-ballasted.yaml",
            "presets/rpfs.yaml",
            "presets/ssfs.yaml",
            "presets/dbb.yaml",
        ]
        .map(String::from)
        .to_vec();
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/cost");
        let mut more: Vec<String> = std::fs::read_dir(&dir)
            .expect("fixtures")
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .map(|p| {
                format!(
                    "tests/fixtures/cost/{}",
                    p.file_name().unwrap().to_string_lossy()
                )
            })
            .collect();
        more.sort();
        paths.extend(more);
        paths.iter().map(|p| load(p)).collect()
    }

    /// The heavy designs of issue 15, with the setting that drives each.
    fn heavy() -> Vec<(&'static str, Design, &'static str)> {
        let rpfs = load("presets/rpfs.yaml");
        let dbb = load("presets/dbb.yaml");
        let mut slow = rpfs.clone();
        slow.train.speed = 0.5;
        let mut soft = rpfs.clone();
        soft.support.as_mut().unwrap().stiffness = 0.5;
        let mut ring = rpfs.clone();
        ring.solver.ring_spans = Some(1_000_000_000);
        let mut fmax = rpfs.clone();
        fmax.solver.max_frequency = 1e20;
        let many = with_fasteners(&dbb, 2000);
        vec![
            ("speed 0.5 m/s", slow, "train.speed"),
            ("support stiffness 0.5 N/m", soft, "support.stiffness"),
            ("ring-spans 1e9", ring, "solver.ring-spans"),
            ("max-frequency 1e20 Hz", fmax, "solver.max-frequency"),
            ("DBB with 2000 fasteners", many, "fastener.per-slab"),
        ]
    }

    /// Settings beyond any sense, as the library API could pass them.
    fn absurd() -> Vec<(&'static str, Design)> {
        let rpfs = load("presets/rpfs.yaml");
        let with = |f: &dyn Fn(&mut Design)| {
            let mut d = rpfs.clone();
            f(&mut d);
            d
        };
        vec![
            ("speed 1e-300 m/s", with(&|d| d.train.speed = 1e-300)),
            (
                "max-frequency f64::MAX",
                with(&|d| d.solver.max_frequency = f64::MAX),
            ),
            (
                "wavenumber-factor 1e308",
                with(&|d| d.solver.wavenumber_factor = Some(1e308)),
            ),
            (
                "wavenumber-factor 1e-308",
                with(&|d| d.solver.wavenumber_factor = Some(1e-308)),
            ),
            (
                "ring-spans usize::MAX",
                with(&|d| d.solver.ring_spans = Some(usize::MAX)),
            ),
            (
                "beam-subdivision usize::MAX",
                with(&|d| d.solver.beam_subdivision = usize::MAX),
            ),
            (
                "max-iterations usize::MAX",
                with(&|d| d.solver.max_iterations = usize::MAX),
            ),
            (
                "support loss factor 0",
                with(&|d| d.support.as_mut().unwrap().loss_factor = 0.0),
            ),
            (
                "support stiffness 1e-308",
                with(&|d| d.support.as_mut().unwrap().stiffness = 1e-308),
            ),
            ("speed NaN", with(&|d| d.train.speed = f64::NAN)),
        ]
    }

    /// The estimate's grid is the solver's: same frequency points, harmonics, ring and reason.
    #[test]
    fn grid_is_the_solvers_grid() {
        for d in cases() {
            let (g, reason) = super::super::make_grid(&d, &DampingLaw::new(&d));
            let e = estimate_with_threads(&d, 2);
            assert_eq!(e.frequency_points, g.nodes.len() as f64, "{}", d.name);
            assert_eq!(e.harmonics, g.k_max as f64, "{}", d.name);
            assert_eq!(e.ring_spans, g.ring as f64, "{}", d.name);
            assert_eq!(e.ring_reason, reason, "{}", d.name);
            assert_eq!(e.cell_unknowns, g.n as f64, "{}", d.name);
            // Every grid point's wavenumber band (as `setup_point` clips it) fits the bound.
            let k = g.k_max as i64;
            let span_w = g.c * g.beta_max / g.omega0;
            let widest = g
                .nodes
                .iter()
                .map(|node| {
                    let x = node.omega / g.omega0;
                    let lo = ((x - span_w).ceil() as i64).max(-k);
                    let hi = ((x + span_w).floor() as i64).min(k);
                    (hi - lo + 1).max(0)
                })
                .max()
                .unwrap();
            assert!(
                widest as f64 <= e.band,
                "{}: band {widest} > {}",
                d.name,
                e.band
            );
        }
    }

    /// The peak is at least what the solver must hold at once: every grid point's `N×N`
    /// cell matrix (single-precision real and imaginary parts).
    #[test]
    fn peak_covers_the_stored_inverses() {
        for d in cases() {
            let e = estimate_with_threads(&d, 2);
            let n = e.cell_unknowns;
            // Single-precision real and imaginary parts of every stored cell matrix.
            assert!(
                e.peak_bytes >= e.frequency_points * 8.0 * n * n,
                "{}",
                d.name
            );
            let parts: f64 = e.parts.iter().map(|p| p.bytes).sum();
            assert!(
                (parts - e.peak_bytes).abs() <= 1e-9 * e.peak_bytes,
                "{}",
                d.name
            );
        }
    }

    /// More harmonics, a bigger ring or more fasteners never cost less.
    /// Realisations solved on one set-up: each adds its stored solution, the lockstep batch
    /// adds one Krylov basis per case (up to 8), and the work bound counts every case; the grid
    /// and the set-up do not change.
    #[test]
    fn realisations_are_counted() {
        let one = load("presets/rpfs.yaml");
        let with = |r: usize| {
            let mut d = one.clone();
            d.realisations = Some(crate::model::Realisations {
                origin: "test".into(),
                cases: vec![d.irregularity.clone(); r],
            });
            estimate_with_threads(&d, 2)
        };
        let (e1, e2, e20) = (estimate_with_threads(&one, 2), with(2), with(20));
        assert_eq!(
            (e1.realisations, e2.realisations, e20.realisations),
            (1, 2, 20)
        );
        assert_eq!(e1.frequency_points, e20.frequency_points);
        assert_eq!(e1.work.setup, e20.work.setup);
        let per_case = |e: &Estimate| e.work.bound - e.work.setup;
        assert!((per_case(&e20) / per_case(&e1) - 20.0).abs() < 1e-9);
        assert!(e1.peak_bytes < e2.peak_bytes && e2.peak_bytes < e20.peak_bytes);
        let stored = |e: &Estimate| {
            e.parts
                .iter()
                .find(|p| p.what.starts_with("solutions of the other"))
                .map_or(0.0, |p| p.bytes)
        };
        assert_eq!(stored(&e1), 0.0);
        let unit = stored(&e2);
        assert!(unit > 0.0);
        assert!((stored(&e20) / unit - 19.0).abs() < 1e-9);
    }

    /// The estimate counts realisations without copying them: a design with a thousand
    /// realisations is estimated as its skeleton with their counts, the same numbers, and when
    /// they make it too large they are the driver, with a count that fits.
    #[test]
    fn realisations_are_estimated_from_counts() {
        let one = load("presets/rpfs.yaml");
        let mut d = one.clone();
        d.realisations = Some(crate::model::Realisations {
            origin: "test".into(),
            cases: vec![d.irregularity.clone(); 1000],
        });
        let full = estimate_with_threads(&d, 2);
        let load = Load::of(&d);
        assert_eq!(load.cases, 1000);
        let light = estimate_load(&skeleton(&d, &load), load, 2);
        assert_eq!(full.peak_bytes, light.peak_bytes);
        assert_eq!(full.work, light.work);
        assert_eq!(peak_bytes(&skeleton(&d, &load), &load, 2), full.peak_bytes);
        assert!(light.design_copy.realisations.is_none());
        let limit = (full.peak_bytes / 2.0) as u64;
        let err = full.check(limit).unwrap_err();
        let dr = err
            .drivers
            .iter()
            .find(|x| x.setting == "irregularity.spectrum.realisations")
            .expect("the realisations drive the cost");
        let fix = dr.fix.as_ref().expect("fewer realisations fit");
        let n: f64 = fix
            .trim_start_matches("at most ")
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!((1.0..1000.0).contains(&n), "{fix}");
        let fewer = estimate_load(
            &skeleton(&d, &load),
            Load {
                cases: n as usize,
                ..load
            },
            2,
        );
        assert!(fewer.peak_bytes <= limit as f64, "{fix}");
    }

    #[test]
    fn estimate_grows_with_the_problem() {
        let dbb = load("presets/dbb.yaml");
        let peak = |d: &Design| estimate_with_threads(d, 2).peak_bytes;
        let mut last = 0.0;
        for f in [100.0, 200.0, 400.0, 800.0] {
            let mut d = dbb.clone();
            d.solver.max_frequency = f;
            // Without the fastener-passing floor, which holds K at 4.5·N below 260 Hz here.
            d.solver.passing_harmonics = 0;
            let p = peak(&d);
            assert!(p > last, "max-frequency {f}");
            last = p;
        }
        last = 0.0;
        for r in [4, 8, 16, 32] {
            let mut d = dbb.clone();
            d.solver.ring_spans = Some(r);
            let p = peak(&d);
            assert!(p > last, "ring {r}");
            last = p;
        }
        last = 0.0;
        for n in [30, 60, 120, 240] {
            let p = peak(&with_fasteners(&dbb, n));
            assert!(p > last, "{n} fasteners");
            last = p;
        }
        // More threads hold more scratch at once.
        assert!(
            estimate_with_threads(&dbb, 8).peak_bytes > estimate_with_threads(&dbb, 1).peak_bytes
        );
    }

    /// The heavy designs of issue 15 give a finite, huge estimate at once (beyond the largest
    /// default limit, 4 GiB), and name their driver.
    #[test]
    fn heavy_designs_are_huge_and_name_their_driver() {
        let clock = std::time::Instant::now();
        for (what, d, setting) in heavy() {
            let e = estimate_with_threads(&d, 2);
            eprintln!("{what}: {}", bytes(e.peak_bytes));
            assert!(
                e.peak_bytes.is_finite() && e.peak_bytes > 4.0 * GIB,
                "{what}: {}",
                e.peak_bytes
            );
            assert!(e.work.bound.is_finite(), "{what}");
            assert_eq!(
                e.drivers.first().map(|x| x.setting),
                Some(setting),
                "{what}: {:?}",
                e.drivers
            );
            let err = e.check(4 << 30).expect_err(what);
            assert_eq!(err.drivers[0].setting, setting);
        }
        assert!(clock.elapsed().as_secs_f64() < 5.0, "{:?}", clock.elapsed());
    }

    /// Absurd settings neither panic nor overflow: a finite estimate (huge, or the solver's own
    /// degenerate grid), quickly.
    #[test]
    fn absurd_settings_give_finite_estimates() {
        let clock = std::time::Instant::now();
        for (what, d) in absurd() {
            let e = estimate_with_threads(&d, 2);
            assert!(e.peak_bytes.is_finite() && e.peak_bytes > 0.0, "{what}");
            assert!(
                e.frequency_points.is_finite() && e.harmonics.is_finite(),
                "{what}"
            );
            assert!(e.work.bound.is_finite(), "{what}");
            let _ = e.check(4 << 30);
            let _ = e.to_string();
        }
        assert!(clock.elapsed().as_secs_f64() < 5.0, "{:?}", clock.elapsed());
    }

    /// Every fix the diagnostic offers brings the estimate within the limit, by changing only
    /// the setting it names.
    #[test]
    fn fixes_fit_the_limit() {
        let limit = 4.0 * GIB;
        for (what, d, _) in heavy() {
            let nd = separations(&d);
            let load = Load::of(&d);
            let m = dims(&d, &load, nd, 2);
            let peak = peak(&m).0;
            let found = drivers((&d, &load), &m, nd, 2, peak);
            let mut fixed = 0;
            for dr in &found {
                if let Some((changed, text)) = fix(dr.knob, (&d, &load), &m, nd, 2, limit) {
                    let e = estimate_with_threads(&changed, 2);
                    assert!(
                        e.peak_bytes <= limit,
                        "{what}: {text}: {}",
                        bytes(e.peak_bytes)
                    );
                    assert_ne!(changed, d, "{what}: {text}");
                    fixed += 1;
                }
            }
            assert!(fixed > 0, "{what}: no fix among {found:?}");
            let first = fix(found[0].knob, (&d, &load), &m, nd, 2, limit);
            assert!(first.is_some(), "{what}: the main driver has no fix");
        }
    }

    /// Within the limit the check passes; over it, the diagnostic has its code.
    #[test]
    fn check_against_a_limit() {
        let rpfs = load("presets/rpfs.yaml");
        let e = estimate_with_threads(&rpfs, 2);
        assert!(e.check(1 << 40).is_ok());
        let err = e.check(1 << 20).unwrap_err();
        use miette::Diagnostic;
        assert_eq!(
            err.code().unwrap().to_string(),
            "trackcheck::solve::too_large"
        );
        assert!(
            err.to_string().contains("more than the limit of 1.00 MiB"),
            "{err}"
        );
    }

    /// The default limit: the smaller of 4 GiB and half the machine's memory.
    #[test]
    fn default_limit() {
        let d = default_max_memory();
        assert!(d <= 4 << 30);
        if let Some(m) = machine_memory() {
            assert_eq!(d, (4u64 << 30).min(m / 2));
        }
    }

    /// Engineers' binary units.
    #[test]
    fn byte_units() {
        assert_eq!(bytes(512.0), "512 B");
        assert_eq!(bytes(1536.0), "1.50 KiB");
        assert_eq!(bytes(566.0 * MIB), "566 MiB");
        assert_eq!(bytes(4.0 * GIB), "4.00 GiB");
        assert_eq!(bytes(96.3 * GIB), "96.3 GiB");
        assert_eq!(bytes(1e30), "1.00e30 bytes");
    }
}
