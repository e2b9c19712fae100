//! The periodic frequency-domain solver (method.md): lower-structure receptances, the Floquet
//! cell equation, moving-point receptances and the multi-wheel harmonic system.
//!
//! Entry point: [`solve`]. The work is one parallel sweep over the ω grid that factors the cell
//! system once per ω (`setup`), a GMRES solve for the wheel/rail force harmonics of all wheels
//! with their full dynamic coupling (each operator application is one pass over the stored
//! factorisations), and a final pass for the fastener, slab, girder and bearing histories.
#![allow(non_snake_case)]
// Dense numerical kernels read clearer with explicit index loops.
#![allow(clippy::needless_range_loop)]

mod bands;
mod beam;
mod cell;
mod cellmat;
mod cost;
mod damping;
mod dense;
mod error;
mod finite;
mod gmres;
mod lower;
mod precond;
mod rail;
pub(crate) mod side;
mod simd;
mod solution;
mod syminv;
mod wheels;

use std::f64::consts::PI;
use std::sync::Mutex;

use num_complex::Complex64 as c64;
use rayon::prelude::*;

pub use cost::*;
pub use error::SolveError;
pub use error::code::CODES;
pub use finite::check_finite;
pub use solution::*;

use crate::model::{Design, Irregularity};
use cell::{Grid, Point, Scratch, Tables};
use damping::DampingLaw;
use lower::LowerStructure;
use simd::simd_variants;

/// Grid points per parallel work item (fixed, so results do not depend on the thread count).
const CHUNK: usize = 64;
use bands::{RING_DECAY_DB, RING_MARGIN_M, RING_MIN};
/// Groups of [`CHUNK`] grid points per parallel work item of a moving-load product (fixed:
/// the partial sums do not depend on the thread count).
const GROUPS_PER_ITEM: usize = 8;
/// GMRES restart length of the cost model's Krylov-basis bound: the Krylov basis of a batch's
/// wheel-force solves holds at most [`BASIS`] pairs of vectors, no more than the
/// `BATCH · (RESTART + 1)` vectors of lockstep restarted GMRES the bound counts.
const RESTART: usize = 60;
/// Directions kept in the Krylov basis of a batch's wheel-force solves (a batch of 8 cases
/// at the default tolerance uses 8–12 each).
const BASIS: usize = BATCH * (RESTART + 1) / 2;

const ZERO: c64 = c64::new(0.0, 0.0);

/// How many threads a solve uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Par {
    /// The current rayon pool (the global pool unless the caller installed another).
    #[default]
    Current,
    /// A pool of this many threads, built for the solve (`1`: sequential).
    Threads(usize),
}

/// Something a solve reports while it runs (the caller decides whether and how to show it;
/// the library never prints). Times are seconds since the solve started.
#[derive(Debug, Clone, PartialEq)]
pub enum SolveEvent<'a> {
    /// The cell systems of every grid frequency are factored.
    Setup {
        /// Design name.
        design: &'a str,
        /// Grid frequencies.
        points: usize,
        /// Seconds since the start.
        elapsed: f64,
    },
    /// The wheel-force preconditioner is built.
    Preconditioner {
        /// Design name.
        design: &'a str,
        /// Seconds since the start.
        elapsed: f64,
    },
    /// The wheel forces of a batch of irregularity cases are solved.
    WheelSolve {
        /// Design name.
        design: &'a str,
        /// Index of the first case of the batch.
        first: usize,
        /// Iterations of each case of the batch.
        iterations: &'a [usize],
        /// Seconds since the start.
        elapsed: f64,
    },
    /// The passage results of a batch are done.
    Passage {
        /// Design name.
        design: &'a str,
        /// Index of the first case of the batch.
        first: usize,
        /// Cases in the batch.
        cases: usize,
        /// Seconds since the start.
        elapsed: f64,
    },
}

/// Options of a solve, passed in explicitly (the solver reads no environment and sets no
/// global state).
#[derive(Clone, Copy, Default)]
pub struct SolveOptions<'a> {
    /// Threads.
    pub par: Par,
    /// Called with every [`SolveEvent`].
    pub progress: Option<&'a (dyn Fn(&SolveEvent) + Sync)>,
}

impl std::fmt::Debug for SolveOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SolveOptions")
            .field("par", &self.par)
            .field("progress", &self.progress.is_some())
            .finish()
    }
}

/// Irregularity cases solved together in one lockstep batch: they share every pass over the
/// stored cell systems. Bounds the memory of the per-chunk partial products.
const BATCH: usize = 8;

/// Solves one design: wheel/rail forces of all wheels, rail displacements, fastener forces over
/// the passage and the lower structure's responses, for its irregularity (the first
/// realisation of a spectrum or profile design). The default [`SolveOptions`]: the current
/// thread pool, no progress events.
///
/// # Errors
/// [`SolveError::Singular`] or [`SolveError::NonFinite`] naming the frequency when a system at
/// one grid frequency cannot be solved; [`SolveError::NotConverged`] when the wheel-force
/// iteration stalls.
pub fn solve(design: &Design) -> Result<Solution, SolveError> {
    solve_with(design, &SolveOptions::default())
}

/// [`solve`] with explicit options.
///
/// # Errors
/// As [`solve`].
pub fn solve_with(design: &Design, options: &SolveOptions) -> Result<Solution, SolveError> {
    in_pool(options.par, || {
        let setup = Setup::new(design, options)?;
        let mut out = setup.solve_cases(std::slice::from_ref(&design.irregularity), options)?;
        Ok(out.pop().expect("one case solved"))
    })
}

/// Solves every irregularity case of a design ([`Design::irregularity_cases`]: each
/// realisation of a spectrum or profile, or the one deterministic irregularity), one
/// [`Solution`] per case in order. The cases share everything but the right-hand side: the
/// grid, the lower structure, the factored cell systems and the preconditioner are set up once,
/// and the wheel-force solves of up to 8 cases run in lockstep so that each pass over the
/// stored cell systems serves all of them.
///
/// # Errors
/// As [`solve`], for the first case that fails.
pub fn solve_realisations(
    design: &Design,
    options: &SolveOptions,
) -> Result<Vec<Solution>, SolveError> {
    in_pool(options.par, || {
        Setup::new(design, options)?.solve_cases(design.irregularity_cases(), options)
    })
}

/// Whether two designs can be solved on one set-up: they differ at most in their irregularity
/// cases, and those give the same grid (the same number of harmonics and the same top
/// frequency, which a high irregularity order raises) and the same damping
/// law (a viscous law's default references depend on the irregularity).
pub fn share_setup(a: &Design, b: &Design) -> bool {
    let strip = |d: &Design| Design {
        irregularity: Irregularity::default(),
        realisations: None,
        ..d.clone()
    };
    strip(a) == strip(b)
        && harmonics(a) == harmonics(b)
        && grid_top(a) == grid_top(b)
        && DampingLaw::new(a) == DampingLaw::new(b)
}

/// Solves the irregularity cases of several designs that share one set-up ([`share_setup`]
/// with the first) on that set-up: the grid, the lower structure, the factored cell systems and
/// the preconditioner are built once, for the first design, and each design's cases are then
/// solved as [`solve_realisations`] solves them, so each design's solutions are those of its
/// own solve bit for bit. One entry per design, in order.
///
/// A design that does not share the first one's set-up is solved on a set-up of its own.
///
/// # Errors
/// As [`solve`], for the first case that fails.
pub fn solve_sharing_setup(
    designs: &[Design],
    options: &SolveOptions,
) -> Result<Vec<Vec<Solution>>, SolveError> {
    in_pool(options.par, || {
        let Some(first) = designs.first() else {
            return Ok(Vec::new());
        };
        let setup = Setup::new(first, options)?;
        designs
            .iter()
            .map(|d| {
                if share_setup(first, d) {
                    setup.solve_cases_of(d, options)
                } else {
                    Setup::new(d, options)?.solve_cases(d.irregularity_cases(), options)
                }
            })
            .collect()
    })
}

fn in_pool<T: Send>(par: Par, f: impl FnOnce() -> T + Send) -> T {
    match par {
        Par::Current => f(),
        Par::Threads(n) => match rayon::ThreadPoolBuilder::new()
            .num_threads(n.max(1))
            .build()
        {
            Ok(pool) => pool.install(f),
            // A pool that cannot be built (no threads available) leaves the current one.
            Err(_) => f(),
        },
    }
}

/// The block preconditioner of a design's wheel-force operator on `grid` (its windows follow
/// `grid.max_order`), with comb windows for a floating-slab track.
fn preconditioner(
    design: &Design,
    grid: &Grid,
    tables: &Tables,
    points: &[Point],
    compliance: &wheels::WheelCompliance,
) -> precond::BlockPreconditioner {
    let comb = precond::comb(slabs_per_span(design), grid.n);
    precond::BlockPreconditioner::new(grid, tables, points, comb, &|k, j, l| {
        compliance.get(k, j, l)
    })
}

/// The floating slabs per span of a design with a slab layer.
pub(crate) fn slabs_per_span(design: &Design) -> Option<usize> {
    design
        .slab
        .filter(|_| design.has_slab_layer())
        .map(|s| s.count)
}

/// Everything the irregularity cases of one design share.
struct Setup<'d> {
    design: &'d Design,
    law: DampingLaw,
    grid: Grid,
    ring_reason: String,
    offsets: Vec<f64>,
    loads: Vec<f64>,
    tables: Tables,
    lower: LowerStructure,
    points: Vec<Point>,
    pre: precond::BlockPreconditioner,
    /// The wheel side: unsprung wheels or the cars' receptances, per harmonic.
    compliance: wheels::WheelCompliance,
    /// Rail displacement harmonics under the static loads alone.
    y_static: Vec<c64>,
    /// Group buffers of the moving-load products, reused from product to product.
    pool: Mutex<Vec<Scratch>>,
    /// The passage window, its bands' FFT plans and buffers, built at the first passage and
    /// shared by every case (the designs sharing a set-up have the same train).
    windows: std::sync::OnceLock<Windows>,
    clock: std::time::Instant,
}

impl<'d> Setup<'d> {
    fn new(design: &'d Design, options: &SolveOptions) -> Result<Self, SolveError> {
        let clock = std::time::Instant::now();
        let emit = |e: SolveEvent| {
            if let Some(p) = options.progress {
                p(&e)
            }
        };
        let law = DampingLaw::new(design);
        let (grid, ring_reason) = make_grid(design, &law);
        let offsets: Vec<f64> = design.train.wheels.iter().map(|w| w.offset).collect();
        let loads: Vec<f64> = design.train.wheels.iter().map(|w| w.load).collect();
        let tables = Tables::new(&grid, &offsets);
        let lower = LowerStructure::new(design, law);
        let points: Vec<Point> = (0..grid.nodes.len())
            .into_par_iter()
            .map_init(
                || cell::SetupScratch::new(&grid, &tables),
                |sc, idx| cell::setup_point(design, &grid, &law, &lower, &tables, idx, sc),
            )
            .collect::<Result<_, _>>()?;
        emit(SolveEvent::Setup {
            design: &design.name,
            points: points.len(),
            elapsed: clock.elapsed().as_secs_f64(),
        });
        let compliance = wheels::WheelCompliance::new(design, grid.omega0, grid.k_max)?;
        let pre = preconditioner(design, &grid, &tables, &points, &compliance);
        emit(SolveEvent::Preconditioner {
            design: &design.name,
            elapsed: clock.elapsed().as_secs_f64(),
        });
        let mut setup = Setup {
            design,
            law,
            grid,
            ring_reason,
            offsets,
            loads,
            tables,
            lower,
            points,
            pre,
            compliance,
            y_static: Vec::new(),
            pool: Mutex::new(Vec::new()),
            windows: std::sync::OnceLock::new(),
            clock,
        };
        let zero = vec![ZERO; setup.tables.wheels() * setup.grid.k_max];
        let p_static = setup.full(&zero, true);
        setup.y_static = setup.product(&[&p_static]).pop().expect("one product");
        Ok(setup)
    }

    /// The positive harmonics `x` (layout `x[j·K + k − 1]`) as the full `J × (2K+1)` load
    /// vector (`P_{−k} = conj P_k`), with the static loads at `k = 0` if asked.
    fn full(&self, x: &[c64], with_static: bool) -> Vec<c64> {
        let (j_n, k_n, slots) = (self.tables.wheels(), self.grid.k_max, self.grid.slots());
        let kk = k_n;
        let mut p = vec![ZERO; j_n * slots];
        for j in 0..j_n {
            for k in 1..=k_n {
                let v = x[j * k_n + k - 1];
                p[j * slots + kk + k] = v;
                p[j * slots + kk - k] = v.conj();
            }
            if with_static {
                p[j * slots + kk] = c64::new(self.loads[j], 0.0);
            }
        }
        p
    }

    /// The rail displacement harmonics under every wheel of each load set.
    fn product(&self, ps: &[&[c64]]) -> Vec<Vec<c64>> {
        rail_product(
            &self.grid,
            &self.tables,
            &self.points,
            ps,
            &self.pool,
            false,
        )
        .0
    }

    /// [`Self::product`], and from the same pass the responses at every grid point of each
    /// load set (per load set, then per point), which the passage reads.
    fn product_responding(&self, ps: &[&[c64]]) -> (Vec<Vec<c64>>, Vec<Responses>) {
        let (ys, responses) =
            rail_product(&self.grid, &self.tables, &self.points, ps, &self.pool, true);
        (ys, responses.expect("asked for"))
    }

    /// The wheel-force right-hand side of an irregularity: `Z_k·e^{ikβ₀s_j}` minus the
    /// parametric excitation of the static loads.
    fn rhs(&self, irregularity: &Irregularity) -> Vec<c64> {
        let (j_n, k_n, kk, slots) = (
            self.tables.wheels(),
            self.grid.k_max,
            self.grid.k_max,
            self.grid.slots(),
        );
        let beta0 = 2.0 * PI / self.grid.span;
        let mut z_k = vec![ZERO; k_n + 1];
        for h in &irregularity.harmonics {
            if let Some(z) = z_k.get_mut(h.order as usize) {
                *z += c64::from_polar(0.5 * h.amplitude, h.phase);
            }
        }
        let mut rhs = vec![ZERO; j_n * k_n];
        for j in 0..j_n {
            for k in 1..=k_n {
                let phase = c64::from_polar(1.0, k as f64 * beta0 * self.offsets[j]);
                rhs[j * k_n + k - 1] = z_k[k] * phase - self.y_static[j * slots + kk + k];
            }
        }
        rhs
    }

    /// Solves the cases, in lockstep batches of up to [`BATCH`].
    fn solve_cases(
        &self,
        cases: &[Irregularity],
        options: &SolveOptions,
    ) -> Result<Vec<Solution>, SolveError> {
        self.solve_cases_with(&self.pre, self.design, cases, options)
    }

    /// [`Self::solve_cases`] of `design`, which shares this set-up ([`share_setup`]): with this
    /// set-up's preconditioner when its cases have the same highest order as the set-up's
    /// design (the windows cover the harmonics up to about twice it), else with one built for
    /// them, so that its solutions are those of its own solve.
    fn solve_cases_of(
        &self,
        design: &Design,
        options: &SolveOptions,
    ) -> Result<Vec<Solution>, SolveError> {
        let cases = design.irregularity_cases();
        let max_order = crate::model::max_order(cases);
        if max_order == self.grid.max_order {
            return self.solve_cases_with(&self.pre, design, cases, options);
        }
        let grid = Grid {
            max_order,
            ..self.grid.clone()
        };
        let pre = preconditioner(design, &grid, &self.tables, &self.points, &self.compliance);
        if let Some(p) = options.progress {
            p(&SolveEvent::Preconditioner {
                design: &design.name,
                elapsed: self.clock.elapsed().as_secs_f64(),
            });
        }
        self.solve_cases_with(&pre, design, cases, options)
    }

    fn solve_cases_with(
        &self,
        pre: &precond::BlockPreconditioner,
        design: &Design,
        cases: &[Irregularity],
        options: &SolveOptions,
    ) -> Result<Vec<Solution>, SolveError> {
        let mut out = Vec::with_capacity(cases.len());
        for (b, batch) in cases.chunks(BATCH).enumerate() {
            // One Krylov basis per batch, shared by its cases. Carrying it on to the next batch
            // was measured to gain nothing on the shipped designs (the realisations' right
            // sides are independent in the 2·(orders in the band) dimensions they span, so the
            // basis of one batch barely reduces the next one's residual) and to cost 10–20 %
            // in basis operations (method.md §4).
            let mut basis = gmres::Recycled::new(self.tables.wheels() * self.grid.k_max, BASIS);
            out.extend(self.solve_batch(pre, design, batch, b * BATCH, &mut basis, options)?);
        }
        Ok(out)
    }

    fn solve_batch(
        &self,
        pre: &precond::BlockPreconditioner,
        design: &Design,
        cases: &[Irregularity],
        first: usize,
        basis: &mut gmres::Recycled,
        options: &SolveOptions,
    ) -> Result<Vec<Solution>, SolveError> {
        let emit = |e: SolveEvent| {
            if let Some(p) = options.progress {
                p(&e)
            }
        };
        let (j_n, k_n, kk, slots) = (
            self.tables.wheels(),
            self.grid.k_max,
            self.grid.k_max,
            self.grid.slots(),
        );
        let rhs: Vec<Vec<c64>> = cases.iter().map(|c| self.rhs(c)).collect();
        // The check of each run's iterate, kept so that the final rail displacements and the
        // passage reuse it (GMRES ends by applying the operator to the solution it returns,
        // for the true residual): the iterate, the rail displacements of its whole loads
        // (static included) and their responses at every grid point.
        let mut last: Vec<Option<Checked>> = (0..cases.len()).map(|_| None).collect();
        let mut apply = |idx: &[usize], xs: &[Vec<c64>], iterates: &[bool]| -> Vec<Vec<c64>> {
            let mut ys: Vec<Vec<c64>> = vec![Vec::new(); xs.len()];
            // Search directions: the products of their dynamic loads.
            let dirs: Vec<usize> = (0..xs.len()).filter(|&p| !iterates[p]).collect();
            if !dirs.is_empty() {
                let fulls: Vec<Vec<c64>> = dirs.iter().map(|&p| self.full(&xs[p], false)).collect();
                let refs: Vec<&[c64]> = fulls.iter().map(|p| p.as_slice()).collect();
                for (&p, y) in dirs.iter().zip(self.product(&refs)) {
                    ys[p] = y;
                }
            }
            // Iterates: the product of the whole loads, with the passage's responses from the
            // same pass (the products are linear in the loads: u(x) = u(x + static) − u(static)).
            let its: Vec<usize> = (0..xs.len()).filter(|&p| iterates[p]).collect();
            if !its.is_empty() {
                let fulls: Vec<Vec<c64>> = its.iter().map(|&p| self.full(&xs[p], true)).collect();
                let refs: Vec<&[c64]> = fulls.iter().map(|p| p.as_slice()).collect();
                let (totals, responses) = self.product_responding(&refs);
                for ((&p, total), resp) in its.iter().zip(totals).zip(responses) {
                    ys[p] = total
                        .iter()
                        .zip(&self.y_static)
                        .map(|(a, b)| a - b)
                        .collect();
                    last[idx[p]] = Some((xs[p].clone(), total, resp));
                }
            }
            xs.iter()
                .zip(ys)
                .map(|(x, y)| {
                    let mut out = self.compliance.apply(x, j_n, k_n);
                    for j in 0..j_n {
                        for k in 1..=k_n {
                            out[j * k_n + k - 1] += y[j * slots + kk + k];
                        }
                    }
                    out
                })
                .collect()
        };
        let precond = |x: &[c64]| pre.apply(x);
        let results = gmres::gmres_many(
            &mut apply,
            &precond,
            &rhs,
            design.solver.tolerance,
            design.solver.max_iterations,
            basis,
        );
        for res in &results {
            if res.residual.is_nan() || res.residual > design.solver.tolerance {
                if !res.residual.is_finite() {
                    return Err(SolveError::NonFinite {
                        what: "wheel/rail force",
                        freq_hz: 0.0,
                    });
                }
                return Err(SolveError::NotConverged {
                    iterations: res.iterations,
                    residual: res.residual,
                });
            }
        }
        // The group buffers are not needed by the passage: free them before its peak.
        if let Ok(mut p) = self.pool.lock() {
            p.clear();
        }
        let iterations: Vec<usize> = results.iter().map(|r| r.iterations).collect();
        emit(SolveEvent::WheelSolve {
            design: &design.name,
            first,
            iterations: &iterations,
            elapsed: self.clock.elapsed().as_secs_f64(),
        });
        let ps: Vec<Vec<c64>> = results.iter().map(|r| self.full(&r.x, true)).collect();
        // A run ends on the check of its iterate, so `last` holds what the passage needs (the
        // pass is repeated for an iterate it does not hold, which the iteration never returns).
        let (us, responses): (Vec<Vec<c64>>, Vec<Responses>) = results
            .iter()
            .zip(last)
            .zip(&ps)
            .map(|((res, last), p)| match last {
                Some((x, u, r)) if x == res.x => (u, r),
                _ => {
                    let (mut u, mut r) = self.product_responding(&[p]);
                    (u.pop().expect("one product"), r.pop().expect("one set"))
                }
            })
            .unzip();
        let windows = self
            .windows
            .get_or_init(|| Windows::new(&self.grid, bands::train_length(self.design)));
        let passages = passage_results(design, &self.grid, windows, &self.lower, responses);
        windows.release();
        let passages = passages?;
        emit(SolveEvent::Passage {
            design: &design.name,
            first,
            cases: cases.len(),
            elapsed: self.clock.elapsed().as_secs_f64(),
        });
        Ok(passages
            .into_iter()
            .zip(&ps)
            .zip(&us)
            .zip(&results)
            .map(|((((passage, profile), p), u), res)| {
                let wheels = wheel_results(design, &self.grid, p, u, profile.as_deref());
                let (k_n, slots) = (self.grid.k_max, self.grid.slots());
                let m = (8 * k_n).next_power_of_two().max(256);
                let cars = self
                    .compliance
                    .car_results(design, p, slots, k_n, m, &periodic_history);
                let info = SolveInfo {
                    ring_spans: self.grid.ring,
                    ring_reason: self.ring_reason.clone(),
                    harmonics: self.grid.k_max,
                    span_frequency: self.grid.omega0 / (2.0 * PI),
                    wavenumber_cutoff: self.grid.beta_max,
                    frequency_points: self.grid.nodes.len(),
                    iterations: res.iterations,
                    residual: res.residual,
                    damping: self.law.name().to_string(),
                };
                Solution {
                    design: design.name.clone(),
                    speed: design.train.speed,
                    span: design.span,
                    wheels,
                    passage,
                    info,
                    cars,
                }
            })
            .collect())
    }
}

/// The responses of one load set at every grid point, in the order of [`Grid::nodes`].
type Responses = Vec<cell::PointResponse>;

/// The check of a run's iterate: the iterate, the rail displacements under its whole loads
/// and their responses.
type Checked = (Vec<c64>, Vec<c64>, Responses);

/// One work item of [`rail_product`]: its partial product, and its points' responses (per
/// point, then per load set) when asked.
type ItemProduct = (Vec<c64>, Option<Vec<Vec<cell::PointResponse>>>);

/// The rail displacement harmonics under every wheel produced by each set of moving loads
/// `ps` (each `J × (2K+1)`), symmetrised over `±ω`: one pass over the grid for all of them;
/// with `respond`, also each load set's responses at every grid point, from the same cell
/// solutions.
///
/// The grid is cut into fixed work items of [`GROUPS_PER_ITEM`] groups of [`CHUNK`] points;
/// each item accumulates one partial product, and the partials are added in item order, so the
/// result does not depend on the thread count. The group buffers come from `pool` and go back
/// to it (at most one set per thread is in use at a time).
fn rail_product(
    grid: &Grid,
    tables: &Tables,
    points: &[Point],
    ps: &[&[c64]],
    pool: &Mutex<Vec<Scratch>>,
    respond: bool,
) -> (Vec<Vec<c64>>, Option<Vec<Responses>>) {
    let slots = grid.slots();
    let (j_n, r_n) = (tables.wheels(), ps.len());
    let len = j_n * slots * r_n;
    let pt_in = tables.premultiply(ps);
    let per_group = group_points(r_n);
    let partial: Vec<ItemProduct> = points
        .par_chunks(CHUNK * GROUPS_PER_ITEM)
        .map(|item| {
            let mut sc = pool
                .lock()
                .ok()
                .and_then(|mut p| p.pop())
                .unwrap_or_else(|| Scratch::new(grid, per_group, r_n));
            sc.fit(grid, per_group, r_n);
            let mut out = vec![ZERO; len];
            let mut responses = respond.then(|| Vec::with_capacity(item.len()));
            for group in item.chunks(per_group) {
                let to = cell::GroupOut {
                    rail: &mut out,
                    responses: responses.as_mut(),
                };
                cell::apply_group(grid, tables, group, &pt_in, r_n, to, &mut sc);
            }
            if let Ok(mut p) = pool.lock() {
                p.push(sc);
            }
            (out, responses)
        })
        .collect();
    let mut acc = vec![ZERO; len];
    let mut by_case: Option<Vec<Responses>> =
        respond.then(|| (0..r_n).map(|_| Vec::with_capacity(points.len())).collect());
    for (part, responses) in partial {
        for (a, v) in acc.iter_mut().zip(part) {
            *a += v;
        }
        if let (Some(by_case), Some(responses)) = (by_case.as_mut(), responses) {
            for point in responses {
                for (case, r) in by_case.iter_mut().zip(point) {
                    case.push(r);
                }
            }
        }
    }
    let kk = grid.k_max;
    let ys = tables
        .postmultiply(&acc, r_n)
        .into_iter()
        .map(|acc| {
            let mut y = vec![ZERO; j_n * slots];
            for j in 0..j_n {
                for s in 0..slots {
                    let mirror = 2 * kk - s;
                    y[j * slots + s] = acc[j * slots + s] + acc[j * slots + mirror].conj();
                }
            }
            y
        })
        .collect();
    (ys, by_case)
}

/// Grid points per group of a moving-load product of `r_n` load sets: [`CHUNK`] for one,
/// halved as the load sets double, down to 8, so that a group's load sums and brackets (`group ×
/// band × r_n` values, two buffers) stay about the same size, which fits a core's cache: with
/// 64 points, 8 load sets needed 3 MB each and the batch's products ran about 10 % slower. The
/// work items stay [`CHUNK`]` · `[`GROUPS_PER_ITEM`] points, so the result still does not
/// depend on the thread count.
fn group_points(r_n: usize) -> usize {
    (CHUNK / r_n.max(1).next_power_of_two()).max(8)
}

/// The highest harmonic `K` of a design's grid: `max-frequency/f₀` rounded up, or the
/// fastener-passing floor `(m + ½)·N`, or the highest order of its irregularity cases, whichever
/// is highest.
fn harmonics(design: &Design) -> usize {
    let f0 = design.train.speed / design.span;
    (design
        .solver
        .force_harmonics(f0, design.fasteners_per_cell()) as usize)
        .max(crate::model::max_order(design.irregularity_cases()))
        .max(1)
}

/// The wavenumber factor a design is solved with ([`SolverSettings::wavenumber_factor_for`]
/// of its grid's `K`).
///
/// [`SolverSettings::wavenumber_factor_for`]: crate::model::SolverSettings::wavenumber_factor_for
pub fn wavenumber_factor(design: &Design) -> f64 {
    design
        .solver
        .wavenumber_factor_for(harmonics(design) as f64, design.fasteners_per_cell())
}

/// The wavenumber cut-off `β_max` of a design.
fn beta_max(design: &Design) -> f64 {
    wavenumber_factor(design) * 2.0 * PI / design.fastener_pitch()
}

/// The harmonic the grid's top is reckoned from: `⌈max-frequency/f₀⌉`, or the highest
/// irregularity order if higher, at most `K`. The harmonics above it, up to `K` (the
/// fastener-passing floor, [`harmonics`]), are the ripple of the fixed fasteners seen by the
/// moving wheel: harmonic `jN` lives at `ω = jNΩ₀ + cβ` with `β` near `−j·2π/d`, that is at low
/// grid frequencies, which the grid holds whatever its top (method.md §4).
fn top_harmonic(design: &Design) -> usize {
    let f0 = design.train.speed / design.span;
    (design.solver.band_harmonics(f0) as usize)
        .max(crate::model::max_order(design.irregularity_cases()))
        .max(1)
        .min(harmonics(design))
}

/// The top of a design's ω grid ([`bands::grid_top`]).
fn grid_top(design: &Design) -> f64 {
    let c = design.train.speed;
    let omega0 = 2.0 * PI * c / design.span;
    let max_order = crate::model::max_order(design.irregularity_cases()) as f64;
    bands::grid_top(
        top_harmonic(design) as f64,
        max_order,
        omega0,
        c,
        beta_max(design),
    )
}

/// Chooses `K`, `β_max` and the graded grid's bands (method.md §3), with the reason for the
/// ring sizes.
fn make_grid(design: &Design, law: &DampingLaw) -> (Grid, String) {
    let c = design.train.speed;
    let span = design.span;
    let f0 = c / span;
    let omega0 = 2.0 * PI * f0;
    let max_order = crate::model::max_order(design.irregularity_cases());
    let k_max = harmonics(design);
    let d = design.fastener_pitch();
    let beta_max = beta_max(design);
    let plan = bands::Plan::new(design, law, omega0);
    let omega_max = bands::grid_top(
        top_harmonic(design) as f64,
        max_order as f64,
        omega0,
        c,
        beta_max,
    );
    let ring = plan.ring_max() as usize;
    let d_omega = omega0 / ring as f64;
    let n_omega = (omega_max / d_omega - 0.5).floor() as usize + 1;
    let mut nodes = Vec::with_capacity(plan.points(omega0, omega_max) as usize);
    for (b, band) in plan.bands.iter().enumerate() {
        let step = omega0 / band.ring;
        let (first, count) = plan.indices(b, omega0, omega_max);
        for mu in first as usize..(first + count) as usize {
            let omega = (mu as f64 + 0.5) * step;
            // Every indexed point is kept (a few at the ramps' ends weigh next to nothing), so
            // the cost model's count is the grid's.
            let psi = plan.psi(b, omega);
            nodes.push(cell::Node {
                omega,
                band: b,
                mu,
                psi,
                weight: psi * step / (2.0 * PI),
            });
        }
    }
    // One order for all bands (ties between bands broken by the band), so that consecutive
    // points are close in ω and every product runs over the points in the same order.
    nodes.sort_by(|a, b| a.omega.total_cmp(&b.omega).then(a.band.cmp(&b.band)));
    let grid = Grid {
        ring,
        omega0,
        d_omega,
        k_max,
        max_order,
        beta_max,
        omega_max,
        n_omega,
        rings: plan.bands.iter().map(|b| b.ring as usize).collect(),
        tops: plan.bands.iter().map(|b| b.hi).collect(),
        nodes,
        c,
        span,
        n: design.fasteners_per_cell(),
        d,
    };
    (grid, plan.reason())
}

/// Samples `Σ_{k=−K}^{K} X_k e^{ikΩ₀t}` (with `X_{−k} = conj X_k`) at `m` points over one period.
fn periodic_history(harmonics: &[c64], m: usize) -> Vec<f64> {
    let mut buf = vec![ZERO; m];
    for (k, h) in harmonics.iter().enumerate().skip(1) {
        buf[k % m] += h;
    }
    let mut planner = rustfft::FftPlanner::new();
    planner.plan_fft_inverse(m).process(&mut buf);
    buf.iter().map(|v| harmonics[0].re + 2.0 * v.re).collect()
}

/// Value at time `t` of a history (linear interpolation).
fn sample(h: &Series, t: f64) -> f64 {
    let f = (t - h.start) / h.step;
    let i = (f.floor().max(0.0) as usize).min(h.values.len() - 2);
    let a = (f - i as f64).clamp(0.0, 1.0);
    h.values[i] * (1.0 - a) + h.values[i + 1] * a
}

/// Girder displacement at `x` in the cell at time `t` from the profile histories at
/// `x_q = L·q/(PROFILE−1)` (Catmull–Rom in space, linear in time).
fn profile_at(profile: &[Series], span: f64, x: f64, t: f64) -> f64 {
    let h = span / (profile.len() - 1) as f64;
    let f = (x / h).clamp(0.0, (profile.len() - 1) as f64);
    let i = (f.floor() as usize).min(profile.len() - 2);
    let u = f - i as f64;
    let v = |q: isize| -> f64 {
        let q = q.clamp(0, profile.len() as isize - 1) as usize;
        sample(&profile[q], t)
    };
    let (p0, p1, p2, p3) = (
        v(i as isize - 1),
        v(i as isize),
        v(i as isize + 1),
        v(i as isize + 2),
    );
    // At the girder ends use the linear form (no neighbour beyond the end).
    if i == 0 || i + 2 >= profile.len() {
        return p1 * (1.0 - u) + p2 * u;
    }
    0.5 * ((2.0 * p1)
        + (-p0 + p2) * u
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u
        + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u * u * u)
}

fn wheel_results(
    design: &Design,
    grid: &Grid,
    p: &[c64],
    u: &[c64],
    profile: Option<&[Series]>,
) -> Vec<WheelResult> {
    let (k_n, slots) = (grid.k_max, grid.slots());
    let period = grid.span / grid.c;
    let m = (8 * k_n).next_power_of_two().max(256);
    let f0 = grid.omega0 / (2.0 * PI);
    design
        .train
        .wheels
        .iter()
        .enumerate()
        .map(|(j, w)| {
            let ph: Vec<c64> = (0..=k_n).map(|k| p[j * slots + k_n + k]).collect();
            let uh: Vec<c64> = (0..=k_n).map(|k| u[j * slots + k_n + k]).collect();
            let series = |v: Vec<f64>| Series {
                start: 0.0,
                step: period / m as f64,
                values: v,
            };
            WheelResult {
                offset: w.offset,
                static_load: w.load,
                force_spectrum: Spectrum {
                    first_hz: 0.0,
                    step_hz: f0,
                    values: ph.iter().map(|v| v.norm()).collect(),
                },
                force: series(periodic_history(&ph, m)),
                rail_displacement: series(periodic_history(&uh, m)),
                girder_displacement: profile.map(|prof| {
                    // Steady state: w_g(x + L, t + T) = w_g(x, t), so the wheel's crossing of any
                    // span is read from span 0 at the shifted time.
                    series(
                        (0..m)
                            .map(|n| {
                                let t = n as f64 * period / m as f64;
                                let x = w.offset + grid.c * t;
                                let q = (x / grid.span).floor();
                                profile_at(prof, grid.span, x - q * grid.span, t - q * period)
                            })
                            .collect(),
                    )
                }),
                force_harmonics: ph,
            }
        })
        .collect()
}

/// Samples per period of a band's highest frequency, below which its history is computed on a
/// coarser step and interpolated: four-point Lagrange interpolation of a sinusoid sampled 64
/// times a period errs by at most `(2π/64)⁴·9/(16·24)` ≈ 2·10⁻⁶ of its amplitude.
const BAND_SAMPLES: f64 = 64.0;

/// A band's period is tapered over `1/TAPER_PARTS` of it at each end for the spectra.
const TAPER_PARTS: usize = 8;

/// The passage window and each band's share of it (method.md §3).
///
/// Band `b`'s part of a history, `x_b(t) = (Δω_b/2π)·2 Re Σ_μ ψ_b(ω_μ)·X_μ e^{iω_μ t}`, is
/// periodic with its ring's period `n_b·L/c`; it is evaluated over one period centred on the
/// passage, and the bands' periods, all centred there, are added on the largest one. All bands
/// share the sampling step, `q` samples per span period.
struct Windows {
    /// Samples of the whole window (`q` per span period).
    m: usize,
    dt: f64,
    t_start: f64,
    bands: Vec<BandWindow>,
    /// Per point: `ψ·e^{iμΔω_b t_b}`, the band's phase at the start of its window.
    factor: Vec<c64>,
    forward: std::sync::Arc<dyn rustfft::Fft<f64>>,
    /// Samples of half a span period, the blocks of [`Self::extremes_from`]: every band's
    /// window starts and ends on a multiple of it. 0 when a band's decimation does not divide
    /// it (the blocks would split its coarse intervals): the extremes then form the whole
    /// history.
    block: usize,
    /// `e^{−i·½Δω·n·Δt}` at every sample of the window: the half-step shift of the spectra's
    /// midpoint grid (graded grids only; empty on a single band).
    shift: Vec<c64>,
    /// Buffers of [`Self::overlay`], reused from history to history within a batch's passage
    /// (each is a few window lengths: allocated afresh per history, they were returned to the
    /// system and faulted in again every time); freed after it ([`Self::release`]).
    scratch: Mutex<Vec<OverlayScratch>>,
}

struct BandWindow {
    m: usize,
    /// The band's history is computed every `decimate` samples (a band below `ω_b` is sampled
    /// at least [`BAND_SAMPLES`] times per period of `ω_b`) and interpolated in between.
    decimate: usize,
    /// First sample of the band's window in the whole window.
    offset: usize,
    t_start: f64,
    step: f64,
    inverse: std::sync::Arc<dyn rustfft::Fft<f64>>,
    /// The band's points: (index in the grid, `μ`).
    members: Vec<(usize, usize)>,
    /// `(Δω_b/π)·e^{i½Δω_b t_k}` at the coarse samples.
    twiddle: Vec<c64>,
    /// Lagrange weights of the samples `k−1..=k+2` at `k + r/decimate`, `r = 1..decimate`.
    lagrange: Vec<[f64; 4]>,
    /// `max(1, max_r Σ_i |lagrange[r][i]|)`: an interpolated value is at most this times the
    /// largest magnitude of the four samples it is formed from.
    lebesgue: f64,
    /// The raised-cosine taper of the spectra over the `m/TAPER_PARTS` samples at each end,
    /// from the end inwards.
    taper: Vec<f64>,
    /// `e^{−iΔω_b·t_b}`: the factor of a conjugate harmonic's entry ([`Windows::overlay_pair`]).
    mirror: c64,
}

impl BandWindow {
    /// The band's samples (its coarse ones when decimated) in `buf`: `fill` enters the spectrum
    /// into `buf` (zeroed, one entry per sample), which is then transformed in place.
    fn samples(&self, buf: &mut Vec<c64>, scratch: &mut Vec<c64>, fill: impl FnOnce(&mut [c64])) {
        buf.clear();
        buf.resize(self.m / self.decimate, ZERO);
        fill(buf);
        scratch.resize(self.inverse.get_inplace_scratch_len(), ZERO);
        self.inverse.process_with_scratch(buf, scratch);
    }

    /// The taper of the spectra at sample `n` of the band's period (1 away from its ends).
    fn taper_at(&self, n: usize) -> f64 {
        let edge = n.min(self.m - 1 - n);
        self.taper.get(edge).copied().unwrap_or(1.0)
    }
}

/// Buffers of [`Windows::overlay`] a worker reuses from history to history.
#[derive(Default)]
struct OverlayScratch {
    buf: Vec<c64>,
    fft_scratch: Vec<c64>,
    /// The history of [`Windows::extremes`] (and the second of [`Windows::extremes_pair`]).
    values: Vec<f64>,
    values2: Vec<f64>,
    /// Each band's samples of the two histories of [`Windows::extremes_pair`] (the first alone
    /// for [`Windows::extremes`]), as [`band_samples`] forms them.
    samples: [Vec<Vec<f64>>; 2],
}

impl Windows {
    fn new(grid: &Grid, train_len: f64) -> Self {
        let q = bands::samples_per_span(grid.omega0, grid.convected_top()) as usize;
        let period = grid.span / grid.c;
        let dt = period / q as f64;
        let centre = 0.5 * (grid.span + train_len) / grid.c;
        let t_start = centre - 0.5 * grid.ring as f64 * period;
        let mut planner = rustfft::FftPlanner::new();
        let bands: Vec<BandWindow> = grid
            .rings
            .iter()
            .enumerate()
            .map(|(b, &ring)| {
                let top = grid.band_top(b);
                let mut decimate = 1;
                while q.is_multiple_of(2 * decimate)
                    && (2 * decimate) as f64 * dt * top <= 2.0 * PI / BAND_SAMPLES
                {
                    decimate *= 2;
                }
                let (m, step) = (ring * q, grid.band_step(b));
                let t_band = centre - 0.5 * ring as f64 * period;
                let step_t = decimate as f64 * dt;
                let lagrange: Vec<[f64; 4]> = (1..decimate)
                    .map(|r| {
                        let u = r as f64 / decimate as f64;
                        [
                            -u * (u - 1.0) * (u - 2.0) / 6.0,
                            (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0,
                            -(u + 1.0) * u * (u - 2.0) / 2.0,
                            (u + 1.0) * u * (u - 1.0) / 6.0,
                        ]
                    })
                    .collect();
                BandWindow {
                    m,
                    decimate,
                    offset: (grid.ring - ring) * q / 2,
                    t_start: t_band,
                    mirror: c64::from_polar(1.0, -step * t_band),
                    step,
                    inverse: planner.plan_fft_inverse(m / decimate),
                    members: grid
                        .nodes
                        .iter()
                        .enumerate()
                        .filter(|(_, n)| n.band == b)
                        .map(|(i, n)| (i, n.mu))
                        .collect(),
                    twiddle: (0..m / decimate)
                        .map(|k| {
                            let t = t_band + k as f64 * step_t;
                            step / PI * c64::from_polar(1.0, 0.5 * step * t)
                        })
                        .collect(),
                    lebesgue: lagrange
                        .iter()
                        .map(|l| l.iter().map(|v| v.abs()).sum::<f64>())
                        .fold(1.0, f64::max),
                    lagrange,
                    taper: {
                        let ramp = m / TAPER_PARTS;
                        (0..ramp)
                            .map(|edge| {
                                let x = (edge as f64 + 0.5) / ramp as f64;
                                0.5 - 0.5 * (PI * x).cos()
                            })
                            .collect()
                    },
                }
            })
            .collect();
        let factor = grid
            .nodes
            .iter()
            .map(|n| {
                let w = &bands[n.band];
                n.psi * c64::from_polar(1.0, n.mu as f64 * w.step * w.t_start)
            })
            .collect();
        let m = grid.ring * q;
        let half = 0.5 * grid.d_omega * dt;
        let shift = if grid.rings.len() > 1 {
            (0..m)
                .map(|n| c64::from_polar(1.0, -half * n as f64))
                .collect()
        } else {
            Vec::new()
        };
        Windows {
            m,
            dt,
            t_start,
            block: if bands.iter().all(|w| (q / 2).is_multiple_of(w.decimate)) {
                q / 2
            } else {
                0
            },
            bands,
            factor,
            forward: planner.plan_fft_forward(m),
            shift,
            scratch: Mutex::new(Vec::new()),
        }
    }

    /// Frees the pooled overlay buffers (after a batch's passage, so that they do not add to
    /// the next batch's wheel-force iteration).
    fn release(&self) {
        if let Ok(mut p) = self.scratch.lock() {
            p.clear();
        }
    }

    /// Runs `f` with a set of overlay buffers from the pool (a new one if all are in use), and
    /// returns the set to the pool.
    fn with_scratch<R>(&self, f: impl FnOnce(&mut OverlayScratch) -> R) -> R {
        let mut sc = self
            .scratch
            .lock()
            .ok()
            .and_then(|mut p| p.pop())
            .unwrap_or_default();
        let out = f(&mut sc);
        if let Ok(mut p) = self.scratch.lock() {
            p.push(sc);
        }
        out
    }

    /// The history of the quantity whose spectrum at the grid points (in the order of
    /// [`Grid::nodes`]) is `x`.
    fn history(&self, x: &[c64]) -> Series {
        let mut values = Vec::new();
        self.with_scratch(|sc| self.overlay(x, &mut values, None, sc));
        Series {
            start: self.t_start,
            step: self.dt,
            values,
        }
    }

    /// The largest and smallest value of the history of `x` and their times, without keeping
    /// the history.
    fn extremes(&self, x: &[c64]) -> [(f64, f64); 2] {
        self.with_scratch(|sc| self.extremes_in(x, sc))
    }

    /// [`Self::extremes`] in the buffers `sc`.
    fn extremes_in(&self, x: &[c64], sc: &mut OverlayScratch) -> [(f64, f64); 2] {
        self.single_samples(x, sc);
        let mut values = std::mem::take(&mut sc.values);
        let out = self.extremes_from(&sc.samples[0], &mut values);
        sc.values = values;
        out
    }

    /// [`Self::extremes`] of the quantities `0..count` (`spectrum(i)` the spectrum of quantity
    /// `i`), two at a time ([`Self::extremes_pair`]), in parallel: in the order of `i`.
    fn extremes_each(
        &self,
        count: usize,
        spectrum: impl Fn(usize) -> Vec<c64> + Sync,
    ) -> Vec<[(f64, f64); 2]> {
        in_pairs(
            count,
            spectrum,
            |x| self.extremes(x),
            |a, b| self.extremes_pair(a, b),
        )
    }

    /// [`Self::history`] of the quantities `0..count`, two at a time ([`Self::history_pair`]),
    /// in parallel: in the order of `i`.
    #[cfg(test)]
    fn histories_each(
        &self,
        count: usize,
        spectrum: impl Fn(usize) -> Vec<c64> + Sync,
    ) -> Vec<Series> {
        in_pairs(
            count,
            spectrum,
            |x| self.history(x),
            |a, b| self.history_pair(a, b),
        )
    }

    /// [`Self::extremes`] of two quantities, from one transform per band
    /// ([`Self::overlay_pair`]).
    fn extremes_pair(&self, x1: &[c64], x2: &[c64]) -> [[(f64, f64); 2]; 2] {
        self.with_scratch(|sc| {
            self.pair_samples(x1, x2, sc);
            let (mut v1, mut v2) = (
                std::mem::take(&mut sc.values),
                std::mem::take(&mut sc.values2),
            );
            let out = [
                self.extremes_from(&sc.samples[0], &mut v1),
                self.extremes_from(&sc.samples[1], &mut v2),
            ];
            (sc.values, sc.values2) = (v1, v2);
            out
        })
    }

    /// [`Self::extremes_of`] the history whose bands' samples are `samples`
    /// ([`band_samples`]), with `values` as the buffer of the window, forming the history only
    /// where an extreme can lie.
    ///
    /// The window of the last band (the base ring's, the narrowest) is formed whole: every band
    /// adds to it, and it holds the passage. Outside it only the decimated bands add, and the
    /// history is formed in blocks of half a span period only where the bound `Σ_b Λ_b·max|c|`
    /// (`Λ_b` the band's [`BandWindow::lebesgue`], `c` the coarse samples the block is
    /// interpolated from) reaches the largest value found so far, or its negative the smallest.
    /// Every value formed is the one [`Self::overlay`] forms (the same bands added in the same
    /// order), and every value skipped is strictly inside the extremes, so the extremes and
    /// their first times are those of the whole history. (When the blocks would split a band's
    /// coarse intervals, [`Self::block`] is 0 and the whole history is formed.)
    fn extremes_from(&self, samples: &[Vec<f64>], values: &mut Vec<f64>) -> [(f64, f64); 2] {
        // Only the formed ranges are written (each zeroed first): the rest is never read.
        values.resize(self.m, 0.0);
        let inner = self.inner();
        self.form(samples, values, inner.0, inner.1);
        let (mut hi, mut lo) = value_range(&values[inner.0..inner.1]);
        let mut formed = vec![inner];
        // Without blocks the inner range is the whole window and nothing is left outside it
        // (`max(1)`: `step_by` takes no zero step, even over an empty range).
        let block = self.block.max(1);
        let outer = (0..inner.0)
            .step_by(block)
            .chain((inner.1..self.m).step_by(block));
        for start in outer {
            let end = (start + block).min(if start < inner.0 { inner.0 } else { self.m });
            let mut bound = 0.0;
            for (w, s) in self.bands.iter().zip(samples) {
                if w.offset <= start && end <= w.offset + w.m {
                    let (u0, u1) = (start - w.offset, end - w.offset);
                    let (c, scale) = if w.decimate == 1 {
                        (&s[u0..u1], 1.0)
                    } else {
                        (&s[u0 / w.decimate..u1.div_ceil(w.decimate) + 3], w.lebesgue)
                    };
                    let (a, b) = value_range(c);
                    bound += scale * a.abs().max(b.abs());
                }
            }
            // A margin for the rounding of the interpolation and of the bands' sum.
            let bound = bound * (1.0 + 1e-9) + f64::MIN_POSITIVE;
            if bound >= hi || -bound <= lo {
                self.form(samples, values, start, end);
                let (a, b) = value_range(&values[start..end]);
                (hi, lo) = (hi.max(a), lo.min(b));
                formed.push((start, end));
            }
        }
        formed.sort_unstable();
        let first = |target: f64| {
            formed
                .iter()
                .find_map(|&(a, b)| {
                    values[a..b]
                        .iter()
                        .position(|&v| v == target)
                        .map(|i| a + i)
                })
                .unwrap_or(0)
        };
        let (imax, imin) = (first(hi), first(lo));
        let t = |i: usize| self.t_start + i as f64 * self.dt;
        [(values[imax], t(imax)), (values[imin], t(imin))]
    }

    /// The histories of two quantities, from one transform per band ([`Self::overlay_pair`]).
    #[cfg(test)]
    fn history_pair(&self, x1: &[c64], x2: &[c64]) -> [Series; 2] {
        let (mut v1, mut v2) = (Vec::new(), Vec::new());
        self.with_scratch(|sc| self.overlay_pair(x1, x2, &mut v1, &mut v2, sc));
        [v1, v2].map(|values| Series {
            start: self.t_start,
            step: self.dt,
            values,
        })
    }

    /// The base band's window `[offset, offset + m)` in the whole window: it holds the span's
    /// loaded time with 15 m of travel to spare at each end (method.md §3). The whole window
    /// when there is one band, or when the blocks of [`Self::extremes_from`] would split a
    /// band's coarse intervals ([`Self::block`] 0).
    fn inner(&self) -> (usize, usize) {
        let last = self.bands.last().expect("a grid has a band");
        if self.block == 0 {
            (0, self.m)
        } else {
            (last.offset, last.offset + last.m)
        }
    }

    /// Forms the history whose bands' samples are `samples` at the samples `lo..hi` of the
    /// window (zeroed first; both on a multiple of [`Self::block`], or the window's ends): the
    /// bands whose windows cover them added in order, as [`Self::overlay`] adds them.
    fn form(&self, samples: &[Vec<f64>], values: &mut [f64], lo: usize, hi: usize) {
        let out = &mut values[lo..hi];
        out.fill(0.0);
        for (w, s) in self.bands.iter().zip(samples) {
            if w.offset <= lo && hi <= w.offset + w.m {
                interpolate(w, s, lo - w.offset, out);
            }
        }
    }

    /// [`Self::history`] of the quantities `0..count`, two at a time, formed only in the base
    /// band's window ([`Self::inner`]; zero outside it), for reading within the span's loaded
    /// time: the girder's profile histories, which give the girder under each wheel while it
    /// crosses span 0 ([`wheel_results`]). The values formed are those of the whole history.
    fn loaded_histories_each(
        &self,
        count: usize,
        spectrum: impl Fn(usize) -> Vec<c64> + Sync,
    ) -> Vec<Series> {
        let (lo, hi) = self.inner();
        let series = |values: Vec<f64>| Series {
            start: self.t_start,
            step: self.dt,
            values,
        };
        in_pairs(
            count,
            spectrum,
            |x| {
                self.with_scratch(|sc| {
                    self.single_samples(x, sc);
                    let mut v = vec![0.0; self.m];
                    self.form(&sc.samples[0], &mut v, lo, hi);
                    series(v)
                })
            },
            |a, b| {
                self.with_scratch(|sc| {
                    self.pair_samples(a, b, sc);
                    sc.samples.each_ref().map(|samples| {
                        let mut v = vec![0.0; self.m];
                        self.form(samples, &mut v, lo, hi);
                        series(v)
                    })
                })
            },
        )
    }

    /// The largest and smallest of a whole history and their times (what
    /// [`Self::extremes_from`] must give).
    #[cfg(test)]
    fn extremes_of(&self, values: &[f64]) -> [(f64, f64); 2] {
        // The extremes first (in lanes the compiler vectorises), then their first
        // occurrences: the same samples as one branching scan for the first largest and
        // smallest value (the history is finite: the responses were checked).
        let (max, min) = value_range(values);
        let imax = values.iter().position(|&v| v == max).unwrap_or(0);
        let imin = values.iter().position(|&v| v == min).unwrap_or(0);
        let t = |i: usize| self.t_start + i as f64 * self.dt;
        [(values[imax], t(imax)), (values[imin], t(imin))]
    }

    /// Each band's samples ([`band_samples`]) of two quantities at once, into
    /// `sc.samples`: each band's two-sided spectra, the harmonic `μ` at `μ` and its conjugate
    /// at `m_b − 1 − μ` (`e^{−i(μ+½)Δω_b t} = e^{i½Δω_b t}·e^{−i(μ+1)Δω_b t}`), are transformed
    /// as `X₁ + i·X₂`, whose samples are `x₁ + i·x₂` with both histories real: one transform
    /// serves the two.
    fn pair_samples(&self, x1: &[c64], x2: &[c64], sc: &mut OverlayScratch) {
        let i_unit = c64::new(0.0, 1.0);
        let [s1, s2] = &mut sc.samples;
        s1.resize_with(self.bands.len(), Vec::new);
        s2.resize_with(self.bands.len(), Vec::new);
        for (b, w) in self.bands.iter().enumerate() {
            let buf = &mut sc.buf;
            w.samples(buf, &mut sc.fft_scratch, |buf| {
                let mc = buf.len();
                for &(i, mu) in &w.members {
                    let (a, b) = (x1[i] * self.factor[i], x2[i] * self.factor[i]);
                    buf[mu] += a + i_unit * b;
                    buf[mc - 1 - mu] += (a.conj() + i_unit * b.conj()) * w.mirror;
                }
            });
            // The two-sided sum is twice the one-sided real part: halve (exactly), then the
            // first history is the real part of the samples and the second their imaginary part.
            for v in buf.iter_mut() {
                *v *= 0.5;
            }
            band_samples_pair(w, buf, &mut s1[b], &mut s2[b]);
        }
    }

    /// Each band's samples ([`band_samples`]) of the quantity whose spectrum is `x`, into
    /// `sc.samples[0]`.
    fn single_samples(&self, x: &[c64], sc: &mut OverlayScratch) {
        let s1 = &mut sc.samples[0];
        s1.resize_with(self.bands.len(), Vec::new);
        for (b, w) in self.bands.iter().enumerate() {
            w.samples(&mut sc.buf, &mut sc.fft_scratch, |buf| {
                for &(i, mu) in &w.members {
                    buf[mu] += x[i] * self.factor[i];
                }
            });
            band_samples(w, &sc.buf, &mut s1[b]);
        }
    }

    /// The overlays ([`Self::overlay`], untapered) of two quantities, from one transform per
    /// band ([`Self::pair_samples`]).
    #[cfg(test)]
    fn overlay_pair(
        &self,
        x1: &[c64],
        x2: &[c64],
        v1: &mut Vec<f64>,
        v2: &mut Vec<f64>,
        sc: &mut OverlayScratch,
    ) {
        self.pair_samples(x1, x2, sc);
        for (v, samples) in [&mut *v1, &mut *v2].into_iter().zip(&sc.samples) {
            v.clear();
            v.resize(self.m, 0.0);
            for (w, s) in self.bands.iter().zip(samples) {
                interpolate(w, s, 0, &mut v[w.offset..w.offset + w.m]);
            }
        }
    }

    /// Overlays the bands' periods of the history of `x` into `values` (and, if `tapered` is
    /// given, the same with each band's period tapered at its ends, for the spectrum).
    fn overlay(
        &self,
        x: &[c64],
        values: &mut Vec<f64>,
        mut tapered: Option<&mut Vec<f64>>,
        sc: &mut OverlayScratch,
    ) {
        self.single_samples(x, sc);
        values.clear();
        values.resize(self.m, 0.0);
        if let Some(t) = tapered.as_deref_mut() {
            t.clear();
            t.resize(self.m, 0.0);
        }
        for (w, s) in self.bands.iter().zip(&sc.samples[0]) {
            interpolate(w, s, 0, &mut values[w.offset..w.offset + w.m]);
            if let Some(t) = tapered.as_deref_mut() {
                add_tapered(w, s, &mut t[w.offset..w.offset + w.m]);
            }
        }
    }

    /// The history and the magnitude spectrum `|X|` on the finest step `Ω₀/n_B`.
    ///
    /// On a single band the spectrum is the computed values. On a graded grid it is the
    /// transform `|Δt·Σ_n x_n e^{−iω_ν t_n}|` of the overlay of the bands' periods, each tapered
    /// over its outer eighths by a raised cosine: the coarser bands are thereby interpolated onto
    /// the finest step, and the taper keeps the cut at each band's window ends (where its share
    /// has decayed, but not to zero) from leaking into the weak high-frequency bands.
    fn signal(&self, grid: &Grid, x: &[c64]) -> Signal {
        if grid.rings.len() == 1 {
            return Signal {
                history: self.history(x),
                spectrum: Self::spectrum_of(grid, x.iter().map(|v| v.norm()).collect()),
            };
        }
        let (mut values, mut tapered) = (Vec::new(), Vec::new());
        self.with_scratch(|sc| self.overlay(x, &mut values, Some(&mut tapered), sc));
        // The transform's buffers are the window's length: a few a passage, not pooled (they
        // would stay with the pool through the girder's profile histories).
        let mut buf: Vec<c64> = tapered
            .iter()
            .zip(&self.shift)
            .map(|(&v, e)| v * e)
            .collect();
        drop(tapered);
        self.forward.process(&mut buf);
        let spectrum = buf[..grid.n_omega.min(buf.len())]
            .iter()
            .map(|v| v.norm() * self.dt)
            .collect();
        Signal {
            history: Series {
                start: self.t_start,
                step: self.dt,
                values,
            },
            spectrum: Self::spectrum_of(grid, spectrum),
        }
    }

    fn spectrum_of(grid: &Grid, values: Vec<f64>) -> Spectrum {
        Spectrum {
            first_hz: 0.5 * grid.d_omega / (2.0 * PI),
            step_hz: grid.d_omega / (2.0 * PI),
            values,
        }
    }
}

/// `one` or `two` of the quantities `0..count` (`spectrum(i)` the spectrum of quantity `i`),
/// two at a time (the last alone when `count` is odd), the pairs in parallel: the results in
/// the order of `i`.
fn in_pairs<T: Send>(
    count: usize,
    spectrum: impl Fn(usize) -> Vec<c64> + Sync,
    one: impl Fn(&[c64]) -> T + Sync,
    two: impl Fn(&[c64], &[c64]) -> [T; 2] + Sync,
) -> Vec<T> {
    let pairs: Vec<Vec<T>> = (0..count.div_ceil(2))
        .into_par_iter()
        .map(|p| {
            let x1 = spectrum(2 * p);
            if 2 * p + 1 == count {
                return vec![one(&x1)];
            }
            two(&x1, &spectrum(2 * p + 1)).into()
        })
        .collect();
    pairs.into_iter().flatten().collect()
}

/// Band `w`'s real samples from its transform `buf` into `out`: the fine samples of an
/// undecimated band; a decimated band's coarse samples extended periodically by one before and
/// two after (coarse sample `j` at `out[j + 1]`), which [`interpolate`] reads four at a time.
fn band_samples(w: &BandWindow, buf: &[c64], out: &mut Vec<f64>) {
    sized_for(w, out);
    let core = if w.decimate > 1 { 1 } else { 0 };
    real_parts(buf, &w.twiddle, &mut out[core..core + buf.len()]);
    extend_periodically(w, out);
}

/// [`band_samples`] of the real part (into `out1`) and the imaginary part (into `out2`) of the
/// product of `buf` with the twiddles: `Re(−i·z) = Im z`, so the second are the samples of
/// `−i·buf` as [`band_samples`] forms them, bit for bit.
fn band_samples_pair(w: &BandWindow, buf: &[c64], out1: &mut Vec<f64>, out2: &mut Vec<f64>) {
    sized_for(w, out1);
    sized_for(w, out2);
    let core = if w.decimate > 1 { 1 } else { 0 };
    let n = buf.len();
    parts(
        buf,
        &w.twiddle,
        &mut out1[core..core + n],
        &mut out2[core..core + n],
    );
    extend_periodically(w, out1);
    extend_periodically(w, out2);
}

/// `out` at the length of band `w`'s samples ([`band_samples`]).
fn sized_for(w: &BandWindow, out: &mut Vec<f64>) {
    let mc = w.m / w.decimate;
    out.resize(if w.decimate > 1 { mc + 3 } else { mc }, 0.0);
}

/// A decimated band's coarse samples `out[1..=mc]` extended by the last before and the first
/// two after.
fn extend_periodically(w: &BandWindow, out: &mut [f64]) {
    if w.decimate > 1 {
        let mc = w.m / w.decimate;
        out[0] = out[mc];
        out[mc + 1] = out[1];
        out[mc + 2] = out[1 + 1 % mc];
    }
}

simd_variants! {
    /// `Re(z·t)` of every `z` in `buf` and `t` in `twiddle` into `out`, in the widest vector
    /// instructions the processor has; every variant performs the same operations.
    fn real_parts(buf: &[c64], twiddle: &[c64], out: &mut [f64]) {
        for (o, (v, t)) in out.iter_mut().zip(buf.iter().zip(twiddle)) {
            *o = (v * t).re;
        }
    }
}

simd_variants! {
    /// `Re(z·t)` into `re` and `Im(z·t)` into `im` of every `z` in `buf` and `t` in `twiddle`,
    /// in the widest vector instructions the processor has; every variant performs the same
    /// operations.
    fn parts(buf: &[c64], twiddle: &[c64], re: &mut [f64], im: &mut [f64]) {
        for ((r, i), (v, t)) in re.iter_mut().zip(im.iter_mut()).zip(buf.iter().zip(twiddle)) {
            let p = v * t;
            *r = p.re;
            *i = p.im;
        }
    }
}

simd_variants! {
    /// Adds band `w`'s history at its samples `u0..u0 + out.len()` (`u0` and the length
    /// multiples of its decimation) into `out`, from its samples `s` ([`band_samples`]): a
    /// decimated band by four-point Lagrange interpolation, one coarse interval at a time. Runs
    /// the widest vector instructions the processor has (chosen at run time); every variant
    /// performs the same operations in the same order.
    fn interpolate(w: &BandWindow, s: &[f64], u0: usize, out: &mut [f64]) {
        let d = w.decimate;
        if d == 1 {
            for (o, v) in out.iter_mut().zip(&s[u0..]) {
                *o += v;
            }
            return;
        }
        let k0 = u0 / d;
        for (k, o) in out.chunks_exact_mut(d).enumerate() {
            let c = &s[k0 + k..k0 + k + 4];
            o[0] += c[1];
            for (o, l) in o[1..].iter_mut().zip(&w.lagrange) {
                *o += l[0] * c[0] + l[1] * c[1] + l[2] * c[2] + l[3] * c[3];
            }
        }
    }
}

/// Adds band `w`'s history tapered at the ends of its period (for the spectrum) into `out`,
/// from its samples `s` ([`band_samples`]).
fn add_tapered(w: &BandWindow, s: &[f64], out: &mut [f64]) {
    let d = w.decimate;
    if d == 1 {
        for (n, (o, v)) in out.iter_mut().zip(s).enumerate() {
            *o += w.taper_at(n) * v;
        }
        return;
    }
    for (k, o) in out.chunks_exact_mut(d).enumerate() {
        let c = &s[k..k + 4];
        for (r, o) in o.iter_mut().enumerate() {
            let v = if r == 0 {
                c[1]
            } else {
                let l = &w.lagrange[r - 1];
                l[0] * c[0] + l[1] * c[1] + l[2] * c[2] + l[3] * c[3]
            };
            *o += w.taper_at(k * d + r) * v;
        }
    }
}

simd_variants! {
    /// The largest and the smallest of the finite `values` (−∞ and +∞ for none), in eight
    /// independent lanes, in the widest vector instructions the processor has.
    fn value_range(values: &[f64]) -> (f64, f64) {
        const LANES: usize = 8;
        let (mut hi, mut lo) = ([f64::NEG_INFINITY; LANES], [f64::INFINITY; LANES]);
        let (chunks, rest) = values.as_chunks::<LANES>();
        for c in chunks {
            for l in 0..LANES {
                hi[l] = if c[l] > hi[l] { c[l] } else { hi[l] };
                lo[l] = if c[l] < lo[l] { c[l] } else { lo[l] };
            }
        }
        for &v in rest {
            hi[0] = if v > hi[0] { v } else { hi[0] };
            lo[0] = if v < lo[0] { v } else { lo[0] };
        }
        (
            hi.into_iter().fold(f64::NEG_INFINITY, f64::max),
            lo.into_iter().fold(f64::INFINITY, f64::min),
        )
    }
}

/// The passage results of one load set, with the girder profile histories (when there is a
/// girder) that the wheel results read the girder displacement under each wheel from.
type Passage = (PassageResult, Option<Vec<Series>>);

/// The passage results of each load set from its responses at every grid point
/// ([`rail_product`] with `respond`).
fn passage_results(
    design: &Design,
    grid: &Grid,
    windows: &Windows,
    lower: &LowerStructure,
    by_case: Vec<Responses>,
) -> Result<Vec<Passage>, SolveError> {
    by_case
        .iter()
        .map(|responses| passage_one(design, grid, windows, lower, responses))
        .collect()
}

/// The passage results of one load set from its responses at every grid point.
fn passage_one(
    design: &Design,
    grid: &Grid,
    windows: &Windows,
    lower: &LowerStructure,
    responses: &[cell::PointResponse],
) -> Result<Passage, SolveError> {
    let n = grid.n;
    for (node, r) in grid.nodes.iter().zip(responses) {
        if r.fastener
            .iter()
            .chain(&r.under_fastener)
            .chain(&r.observed)
            .any(|v| !v.is_finite())
        {
            return Err(SolveError::NonFinite {
                what: "fastener force",
                freq_hz: node.omega / (2.0 * PI),
            });
        }
    }
    let positions = design.fastener_positions();
    let observed = match design.observe.fastener_position {
        Some(x) => (0..n)
            .min_by(|&a, &b| {
                (positions[a] - x)
                    .abs()
                    .total_cmp(&(positions[b] - x).abs())
            })
            .unwrap_or(0),
        None => positions
            .iter()
            .position(|&x| x >= 0.5 * grid.span - 1e-9)
            .unwrap_or(0),
    };
    // Each fastener's history gives its envelope; only the observed one is kept.
    let fastener_envelopes: Vec<FastenerEnvelope> = windows
        .extremes_each(n, |i| responses.iter().map(|r| r.fastener[i]).collect())
        .into_iter()
        .zip(&positions)
        .map(
            |([(max, t_max), (min, t_min)], &position)| FastenerEnvelope {
                position,
                max_compression: max.max(0.0),
                time_of_max_compression: t_max,
                max_uplift: (-min).max(0.0),
                time_of_max_uplift: t_min,
            },
        )
        .collect();
    let has_slab = design.has_slab_layer();
    let slab_displacement_envelope = has_slab.then(|| {
        windows
            .extremes_each(n, |i| {
                responses.iter().map(|r| r.under_fastener[i]).collect()
            })
            .into_iter()
            .map(|[(max, _), (min, _)]| max.abs().max(min.abs()))
            .fold(0.0, f64::max)
    });
    let obs = |o: usize| -> Vec<c64> { responses.iter().map(|r| r.observed[o]).collect() };
    let has_girder = lower.has_girder();
    // The signals with a spectrum, side by side: the observed fastener's force, the slab under
    // it, the girder's mid-span displacement and acceleration and the two bearing reactions.
    let mut inputs: Vec<Vec<c64>> = Vec::new();
    if has_slab {
        inputs.push(
            responses
                .iter()
                .map(|r| r.under_fastener[observed])
                .collect(),
        );
    }
    if has_girder {
        let w = obs(0);
        let a = w
            .iter()
            .zip(&grid.nodes)
            .map(|(w, node)| -w * node.omega.powi(2))
            .collect();
        inputs.extend([w, a, obs(1), obs(2)]);
    }
    let fastener_input: Vec<c64> = responses.iter().map(|r| r.fastener[observed]).collect();
    let (fastener_force, signals) = rayon::join(
        || windows.signal(grid, &fastener_input),
        || {
            inputs
                .par_iter()
                .map(|x| windows.signal(grid, x))
                .collect::<Vec<_>>()
        },
    );
    let mut signals = signals.into_iter();
    let slab_displacement = if has_slab { signals.next() } else { None };
    let (girder_displacement, girder_acceleration, bearing_left, bearing_right) = if has_girder {
        (
            signals.next(),
            signals.next(),
            signals.next(),
            signals.next(),
        )
    } else {
        (None, None, None, None)
    };
    let profile = has_girder.then(|| windows.loaded_histories_each(lower::PROFILE, |q| obs(3 + q)));
    let result = PassageResult {
        observed_fastener: observed,
        observed_fastener_position: positions[observed],
        fastener_force,
        fastener_envelopes,
        slab_displacement,
        slab_displacement_envelope,
        girder_displacement,
        girder_acceleration,
        bearing_left,
        bearing_right,
    };
    Ok((result, profile))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The extremes the metrics are made of (the wheel forces and their swing, the rail and
    /// track displacements, the fastener envelopes, the girder's and bearings' histories), of a
    /// design solved with the grid's top at `part` of the convected band (`None`: the default).
    fn extremes_with_top(design: &Design, part: Option<f64>) -> Vec<(String, f64)> {
        bands::TEST_TOP_PART.with(|p| p.set(part));
        let solution = solve(design);
        bands::TEST_TOP_PART.with(|p| p.set(None));
        let s = solution.expect("solves");
        let mut out = Vec::new();
        for (j, w) in s.wheels.iter().enumerate() {
            out.push((format!("wheel {j} force max"), w.force.max()));
            out.push((format!("wheel {j} force min"), w.force.min()));
            out.push((
                format!("wheel {j} force swing"),
                w.force.max() - w.force.min(),
            ));
            out.push((format!("wheel {j} rail max"), w.rail_displacement.max()));
            out.push((format!("wheel {j} track max"), w.track_deflection().max()));
        }
        let p = &s.passage;
        let env = |f: fn(&FastenerEnvelope) -> f64| {
            p.fastener_envelopes.iter().map(f).fold(0.0, f64::max)
        };
        out.push(("fastener compression".into(), env(|e| e.max_compression)));
        out.push(("fastener uplift".into(), env(|e| e.max_uplift)));
        for (what, signal) in [
            ("girder displacement", &p.girder_displacement),
            ("girder acceleration", &p.girder_acceleration),
            ("left bearing", &p.bearing_left),
            ("right bearing", &p.bearing_right),
        ] {
            if let Some(sig) = signal {
                out.push((format!("{what} max"), sig.history.max()));
                out.push((format!("{what} min"), sig.history.min()));
            }
        }
        out
    }

    /// Runs `f` on the grid and the passage windows of the DBB preset, with its train length.
    fn with_dbb_windows(f: impl FnOnce(&Grid, &Windows, f64)) {
        let design = crate::input::load_design(std::path::Path::new("presets/dbb.yaml"))
            .expect("preset loads")
            .design;
        let setup = Setup::new(&design, &SolveOptions::default()).expect("sets up");
        let len = bands::train_length(&design);
        let windows = Windows::new(&setup.grid, len);
        f(&setup.grid, &windows, len);
    }

    /// The profile histories formed in the base band's window alone are the whole histories
    /// there, to the bit, and that window holds every time the wheels' girder displacement
    /// reads: the span's loaded time `[0, (L + ℓ)/c]` with both samples of the interpolation.
    #[test]
    fn loaded_histories_are_the_whole_ones_over_the_loaded_time() {
        with_dbb_windows(|grid, windows, len| {
            let (lo, hi) = windows.inner();
            assert!(
                hi - lo < windows.m,
                "the base band's window is the narrowest"
            );
            let spectrum = |q: usize| -> Vec<c64> {
                (0..grid.nodes.len())
                    .map(|i| c64::from_polar(1.0 + q as f64, 0.29 * (i * (q + 2)) as f64))
                    .collect()
            };
            let whole = windows.histories_each(5, spectrum);
            let loaded = windows.loaded_histories_each(5, spectrum);
            for (a, b) in whole.iter().zip(&loaded) {
                assert_eq!(a.values[lo..hi], b.values[lo..hi]);
                assert!(
                    b.values[..lo]
                        .iter()
                        .chain(&b.values[hi..])
                        .all(|&v| v == 0.0)
                );
            }
            for t in [0.0, (grid.span + len) / grid.c] {
                let i = ((t - windows.t_start) / windows.dt).floor() as usize;
                assert!(
                    lo <= i && i + 1 < hi,
                    "t = {t} s at sample {i}, window {lo}..{hi}"
                );
            }
        });
    }

    /// Two histories from one transform per band (`overlay_pair`: the two-sided spectra as
    /// `X₁ + i·X₂`) are the histories of the two one at a time, to rounding, on a graded grid
    /// with a decimated band; and the quantities taken in pairs keep their order and the odd
    /// last one.
    #[test]
    fn paired_histories_are_the_single_ones() {
        with_dbb_windows(|grid, windows, _| paired_histories_on(grid, windows));
    }

    fn paired_histories_on(grid: &Grid, windows: &Windows) {
        assert!(windows.bands.len() > 1 && windows.bands.iter().any(|w| w.decimate > 1));
        let spectrum = |q: usize| -> Vec<c64> {
            (0..grid.nodes.len())
                .map(|i| {
                    let a = (i * (q + 3)) as f64;
                    c64::new((0.37 * a).sin(), (0.11 * a + q as f64).cos()) * (q as f64 + 1.0)
                })
                .collect()
        };
        let single: Vec<Series> = (0..5).map(|q| windows.history(&spectrum(q))).collect();
        let paired = windows.histories_each(5, spectrum);
        assert_eq!(paired.len(), 5);
        for (a, b) in single.iter().zip(&paired) {
            let scale = a.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let worst = a
                .values
                .iter()
                .zip(&b.values)
                .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                scale > 0.0 && worst <= 1e-12 * scale,
                "{worst:e} of {scale:e}"
            );
        }
        let extremes = windows.extremes_each(5, spectrum);
        for (s, [(max, t_max), (min, _)]) in single.iter().zip(extremes) {
            assert!((s.max() - max).abs() <= 1e-12 * max.abs().max(min.abs()));
            assert!((s.min() - min).abs() <= 1e-12 * max.abs().max(min.abs()));
            assert!(t_max >= s.start && t_max <= s.start + s.step * s.values.len() as f64);
        }
    }

    /// The extremes formed only where they can lie ([`Windows::extremes_from`]) are those of
    /// the whole history, to the bit and with the same first times: for spectra over the whole
    /// grid and for spectra on the lowest band alone, whose history fills the window outside the
    /// base band's, single and in pairs.
    #[test]
    fn pruned_extremes_are_those_of_the_whole_history() {
        with_dbb_windows(|grid, windows, _| pruned_extremes_on(grid, windows));
    }

    fn pruned_extremes_on(grid: &Grid, windows: &Windows) {
        assert!(windows.bands.len() > 2, "{} bands", windows.bands.len());
        assert!(windows.block > 0 && windows.bands.iter().any(|w| w.decimate > 1));
        let last = windows.bands.last().unwrap();
        let inner = (
            windows.t_start + last.offset as f64 * windows.dt,
            windows.t_start + (last.offset + last.m) as f64 * windows.dt,
        );
        let spectrum = |q: usize| -> Vec<c64> {
            grid.nodes
                .iter()
                .enumerate()
                .map(|(i, node)| {
                    let a = (i * (q + 3)) as f64;
                    let v = c64::new((0.37 * a).sin(), (0.11 * a + q as f64).cos());
                    // Odd q: the lowest band alone, elsewhere a hundredth.
                    if q % 2 == 1 && node.band != 0 {
                        v * 0.01
                    } else {
                        v
                    }
                })
                .collect()
        };
        let mut outside = 0;
        for q in 0..12 {
            let x = spectrum(q);
            let whole = windows.extremes_of(&windows.history(&x).values);
            assert_eq!(windows.extremes(&x), whole, "spectrum {q}");
            let y = spectrum(q + 1);
            let histories = windows.history_pair(&x, &y);
            let paired = windows.extremes_pair(&x, &y);
            for (p, h) in paired.iter().zip(&histories) {
                assert_eq!(
                    *p,
                    windows.extremes_of(&h.values),
                    "spectra {q} and {}",
                    q + 1
                );
            }
            outside += whole
                .iter()
                .filter(|(_, t)| *t < inner.0 || *t >= inner.1)
                .count();
        }
        // Some extremes lie outside the base band's window, where blocks are formed on demand.
        assert!(outside > 0);
    }

    fn largest_change(a: &[(String, f64)], b: &[(String, f64)]) -> (f64, String) {
        a.iter()
            .zip(b)
            .map(|((id, x), (_, y))| ((x - y).abs() / x.abs().max(y.abs()).max(1e-300), id.clone()))
            .fold((0.0, String::new()), |w, c| if c.0 > w.0 { c } else { w })
    }

    /// The grid's top (method.md §3, "The grid's top"): stopping at `KΩ₀ + ½cβ_max` instead of
    /// the convected band's top `KΩ₀ + cβ_max` moves no extreme by more than 10⁻⁴ (measured:
    /// Sheng's wheel-force swing by 2.7·10⁻⁵, DBB at 160 km/h, where the cut is largest — a
    /// quarter of the points — by 2·10⁻⁷), while stopping at `KΩ₀` moves Sheng's swing by
    /// 2.2 %: the cut keeps what matters and the check can tell.
    #[test]
    fn grid_top_keeps_every_extreme() {
        let sheng =
            crate::input::load_design(std::path::Path::new("presets/sheng2007-ballasted.yaml"))
                .expect("preset loads")
                .design;
        let dbb160 =
            crate::input::load_design_str("d.yaml", "extends: dbb\ntrain:\n  speed: 160 km/h\n")
                .expect("loads")
                .design;
        for design in [&sheng, &dbb160] {
            let cut = extremes_with_top(design, None);
            let full = extremes_with_top(design, Some(1.0));
            let (change, what) = largest_change(&cut, &full);
            assert!(
                change < 1e-4,
                "{}: {what} changed by {change:.2e}",
                design.name
            );
        }
        // At the settings of the measurement (K from `max-frequency` alone, `w` = 3): with the
        // fastener-passing floor, K is past the weak harmonics a deep cut would take.
        let mut old = sheng.clone();
        old.solver.passing_harmonics = 0;
        old.solver.wavenumber_factor = Some(3.0);
        let deep = extremes_with_top(&old, Some(0.0));
        let full = extremes_with_top(&old, Some(1.0));
        let (change, what) = largest_change(&deep, &full);
        assert!(
            change > 1e-2,
            "a top at KΩ₀: {what} changed by only {change:.2e}"
        );
    }
}
