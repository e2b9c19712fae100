//! Minimum-residual Krylov solves over the **real** vector space of complex vectors, with a
//! Krylov space **shared and recycled** by every right-hand side of an operator.
//!
//! The wheel-force operator is only real-linear (it acts on the positive harmonics of a real
//! signal, whose negative harmonics are their conjugates), so inner products are
//! `⟨u, v⟩ = Re Σ conj(u_i)·v_i` and all Krylov coefficients are real: a complex vector of
//! length `n` is the real vector of its `2n` interleaved parts.
//!
//! The method is GCR (generalised conjugate residuals) with right preconditioning: every
//! search direction `z = M⁻¹r` is applied to the operator, `w = A·z`, and the pair is
//! orthonormalised against a stored basis `C` (with `A·U = C`, `CᵀC = I`); the iterate is the
//! minimum-residual solution over `span U`. For one right-hand side and a basis that is never
//! truncated this is GMRES in exact arithmetic (the same Krylov space, the same iterates), and
//! it needs no product for an initial residual. The basis ([`Recycled`]) outlives a solve: a
//! right-hand side solved with a basis from earlier solves is first projected onto it, which
//! costs inner products of length `2n` and no operator application, and its own new
//! directions are orthogonalised against the whole basis. Several right-hand sides iterate in
//! lockstep, every round adding one direction each to the shared basis, and each run's
//! residual is projected onto all of them (a block method). The wheel-force solver shares one
//! basis within a batch of irregularity cases (method.md §4 says why not across batches).
//!
//! The operator applications dominate the cost (one pass over the stored cell systems); the
//! basis operations are dense products of `2n × p` matrices with `p ≤` [`Recycled`]'s capacity.
//! A run ends only on its **true** residual `‖b − A·x‖ ≤ tol·‖b‖`, from one more operator
//! application to the returned `x`.

use faer::{Accum, MatMut, MatRef, Par};
use num_complex::Complex64 as c64;

fn dot(u: &[f64], v: &[f64]) -> f64 {
    u.iter().zip(v).map(|(a, b)| a * b).sum()
}

fn norm(u: &[f64]) -> f64 {
    dot(u, u).sqrt()
}

fn to_real(z: &[c64]) -> Vec<f64> {
    z.iter().flat_map(|v| [v.re, v.im]).collect()
}

fn to_complex(x: &[f64]) -> Vec<c64> {
    x.chunks_exact(2).map(|p| c64::new(p[0], p[1])).collect()
}

/// Outcome of a solve.
#[derive(Debug, Clone)]
pub(crate) struct GmresResult {
    pub(crate) x: Vec<c64>,
    /// Search directions applied to the operator for this right-hand side (the true-residual
    /// products are not counted).
    pub(crate) iterations: usize,
    /// True relative residual `‖b − A·x‖/‖b‖`.
    pub(crate) residual: f64,
}

/// The stored basis: `C` orthonormal, `U` with `A·U = C`, both `dim × len` column-major real
/// matrices, at most `cap` columns. When it is full the oldest column is overwritten (the
/// method then is truncated GCR, which still lowers every residual monotonically).
pub(crate) struct Recycled {
    dim: usize,
    cap: usize,
    len: usize,
    next: usize,
    c: Vec<f64>,
    u: Vec<f64>,
}

impl Recycled {
    /// An empty basis for complex vectors of length `n`, of at most `cap` directions.
    pub(crate) fn new(n: usize, cap: usize) -> Self {
        Recycled {
            dim: 2 * n,
            cap: cap.max(1),
            len: 0,
            next: 0,
            c: Vec::new(),
            u: Vec::new(),
        }
    }

    fn c(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.c[..self.dim * self.len], self.dim, self.len)
    }

    fn u(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.u[..self.dim * self.len], self.dim, self.len)
    }

    /// Columns `cols` of `C` and `U`, as the projection `r −= C·α`, `x += U·α`, `α = Cᵀr`
    /// (twice: classical Gram–Schmidt with one reorthogonalisation).
    fn project(&self, cols: std::ops::Range<usize>, r: &mut [f64], x: &mut [f64]) {
        if cols.is_empty() {
            return;
        }
        let (c, u) = (
            self.c().subcols(cols.start, cols.len()),
            self.u().subcols(cols.start, cols.len()),
        );
        for _ in 0..2 {
            let mut alpha = vec![0.0; cols.len()];
            let r_col = MatRef::from_column_major_slice(r, self.dim, 1);
            faer::linalg::matmul::matmul(
                MatMut::from_column_major_slice_mut(&mut alpha, cols.len(), 1),
                Accum::Replace,
                c.transpose(),
                r_col,
                1.0,
                Par::Seq,
            );
            let a = MatRef::from_column_major_slice(&alpha, cols.len(), 1);
            faer::linalg::matmul::matmul(
                MatMut::from_column_major_slice_mut(r, self.dim, 1),
                Accum::Add,
                c,
                a,
                -1.0,
                Par::Seq,
            );
            faer::linalg::matmul::matmul(
                MatMut::from_column_major_slice_mut(x, self.dim, 1),
                Accum::Add,
                u,
                a,
                1.0,
                Par::Seq,
            );
        }
    }

    /// Orthonormalises the pair `(z, w = A·z)` against the basis and stores it; returns its
    /// column, or `None` when `w` lies in the span of the basis (to rounding).
    fn push(&mut self, mut z: Vec<f64>, mut w: Vec<f64>) -> Option<usize> {
        let before = norm(&w);
        // The projection's `x` is `−U·α`: project into a negated z and flip back.
        z.iter_mut().for_each(|v| *v = -*v);
        self.project(0..self.len, &mut w, &mut z);
        let after = norm(&w);
        // (A NaN norm counts as degenerate too.)
        if after.is_nan() || after <= 1e-12 * before {
            return None;
        }
        let s = 1.0 / after;
        let slot = self.next;
        if self.len < self.cap {
            self.c.resize(self.dim * (self.len + 1), 0.0);
            self.u.resize(self.dim * (self.len + 1), 0.0);
            self.len += 1;
        }
        let range = slot * self.dim..(slot + 1) * self.dim;
        for (d, v) in self.c[range.clone()].iter_mut().zip(&w) {
            *d = v * s;
        }
        for (d, v) in self.u[range].iter_mut().zip(&z) {
            *d = -v * s;
        }
        self.next = (self.next + 1) % self.cap;
        Some(slot)
    }
}

/// What a run needs next.
enum State {
    /// `A·z` for its next search direction `z = M⁻¹r`.
    Search(Vec<f64>),
    /// `A·x`, the true residual of the current iterate.
    Check,
    Done(GmresResult),
}

struct Run<'b> {
    b: &'b [c64],
    bnorm: f64,
    x: Vec<f64>,
    r: Vec<f64>,
    iterations: usize,
    state: State,
}

/// The operator applied to the vectors of several runs at once: `(run indices, vectors,
/// iterates)`, where `iterates[i]` marks a vector that is the run's current iterate `x` (its
/// true-residual check, after which the run may end) rather than a search direction.
pub(crate) type BatchApply<'a> = dyn FnMut(&[usize], &[Vec<c64>], &[bool]) -> Vec<Vec<c64>> + 'a;

/// Solves `A x_r = b_r` for every right-hand side to true relative residual `tol` (or until a
/// run has applied `max_iter` search directions), the runs in lockstep and sharing the basis
/// `basis` with each other and with every earlier solve of the same operator and
/// preconditioner. Each round asks `apply` for the products of every run still going at once
/// (`apply(indices, vectors, iterates)`, the indices of the runs into `bs`), so one pass over
/// the operator serves them all. The last product a finished run asked for is `A·x` of its
/// `x`, marked as an iterate.
pub(crate) fn gmres_many(
    apply: &mut BatchApply,
    precond: &dyn Fn(&[c64]) -> Vec<c64>,
    bs: &[Vec<c64>],
    tol: f64,
    max_iter: usize,
    basis: &mut Recycled,
) -> Vec<GmresResult> {
    let mut runs: Vec<Run> = bs
        .iter()
        .map(|b| {
            let r = to_real(b);
            let mut run = Run {
                b,
                bnorm: norm(&r).max(f64::MIN_POSITIVE),
                x: vec![0.0; r.len()],
                r,
                iterations: 0,
                state: State::Check,
            };
            basis.project(0..basis.len, &mut run.r, &mut run.x);
            run.state = next_state(&run, precond, tol, max_iter);
            run
        })
        .collect();
    loop {
        let mut iterates = Vec::new();
        let (idx, vs): (Vec<usize>, Vec<Vec<c64>>) = runs
            .iter()
            .enumerate()
            .filter_map(|(i, run)| match &run.state {
                State::Search(z) => Some((i, to_complex(z))),
                State::Check => Some((i, to_complex(&run.x))),
                State::Done(_) => None,
            })
            .inspect(|&(i, _)| iterates.push(matches!(runs[i].state, State::Check)))
            .unzip();
        if idx.is_empty() {
            break;
        }
        let ws = apply(&idx, &vs, &iterates);
        // New basis columns of this round, in run order.
        let mut added = Vec::new();
        for (&i, w) in idx.iter().zip(ws) {
            let run = &mut runs[i];
            let w = to_real(&w);
            match std::mem::replace(&mut run.state, State::Check) {
                State::Search(z) => {
                    run.iterations += 1;
                    added.extend(basis.push(z, w));
                }
                State::Check => {
                    let r: Vec<f64> = to_real(run.b).iter().zip(&w).map(|(b, a)| b - a).collect();
                    let residual = norm(&r) / run.bnorm;
                    if residual <= tol || run.iterations >= max_iter || !residual.is_finite() {
                        run.state = State::Done(GmresResult {
                            x: to_complex(&run.x),
                            iterations: run.iterations,
                            residual,
                        });
                        continue;
                    }
                    // The recursive residual drifted from the true one: go on from the true.
                    run.r = r;
                }
                State::Done(_) => unreachable!("finished runs ask for nothing"),
            }
        }
        for run in &mut runs {
            if matches!(run.state, State::Done(_)) {
                continue;
            }
            // Every new column is orthogonal to the older ones, which each residual is already
            // orthogonal to: projecting onto the new ones is the minimum-residual update.
            for &col in &added {
                basis.project(col..col + 1, &mut run.r, &mut run.x);
            }
            run.state = next_state(run, precond, tol, max_iter);
        }
    }
    runs.into_iter()
        .map(|run| match run.state {
            State::Done(res) => res,
            _ => unreachable!("the loop ends when every run is done"),
        })
        .collect()
}

/// A run whose (recursive) residual meets the tolerance, or that has used its directions,
/// checks its true residual; otherwise it searches along its preconditioned residual.
fn next_state(run: &Run, precond: &dyn Fn(&[c64]) -> Vec<c64>, tol: f64, max_iter: usize) -> State {
    if norm(&run.r) / run.bnorm <= tol || run.iterations >= max_iter {
        State::Check
    } else {
        State::Search(to_real(&precond(&to_complex(&run.r))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solve_one(
        op: &dyn Fn(&[c64]) -> Vec<c64>,
        pre: &dyn Fn(&[c64]) -> Vec<c64>,
        b: &[c64],
        tol: f64,
        max_iter: usize,
        basis: &mut Recycled,
    ) -> (GmresResult, usize) {
        let mut products = 0;
        let mut last = None;
        let mut apply = |_: &[usize], xs: &[Vec<c64>], iterates: &[bool]| {
            products += xs.len();
            last = Some((xs[0].clone(), iterates[0]));
            xs.iter().map(|x| op(x)).collect()
        };
        let res = gmres_many(&mut apply, pre, &[b.to_vec()], tol, max_iter, basis)
            .pop()
            .expect("one run");
        // The run's last product is its returned iterate, marked as one (the wheel-force solve
        // takes the passage's responses from that product).
        assert_eq!(last, Some((res.x.clone(), true)));
        (res, products)
    }

    /// A non-symmetric real-linear system involving conjugation is solved to the true
    /// residual, alone, in lockstep with another right-hand side, and again with the basis the
    /// first solves left, which then needs fewer products.
    #[test]
    fn solves_real_linear_system_and_recycles() {
        let n = 30;
        let b: Vec<c64> = (0..n)
            .map(|i| c64::new(i as f64, 1.0 - i as f64 * 0.1))
            .collect();
        // A x = (2 + i + 0.05 i·j)x + 0.3·conj(x shifted)
        let op = |x: &[c64]| -> Vec<c64> {
            (0..n)
                .map(|i| c64::new(2.0, 1.0 + 0.05 * i as f64) * x[i] + 0.3 * x[(i + 1) % n].conj())
                .collect()
        };
        let pre = |x: &[c64]| x.iter().map(|z| z / c64::new(2.0, 1.0)).collect();
        let check = |x: &[c64], b: &[c64]| {
            let r = op(x);
            for i in 0..n {
                assert!((r[i] - b[i]).norm() < 1e-9 * 30.0, "row {i}");
            }
        };
        let mut basis = Recycled::new(n, 200);
        let (first, products) = solve_one(&op, &pre, &b, 1e-12, 500, &mut basis);
        check(&first.x, &b);
        assert!(first.residual <= 1e-12);
        // One product per direction plus the true-residual check.
        assert_eq!(products, first.iterations + 1);
        // Two right-hand sides in lockstep on a fresh basis.
        let b2: Vec<c64> = b.iter().map(|z| z.conj() * 0.5 + 1.0).collect();
        let mut fresh = Recycled::new(n, 200);
        let mut apply =
            |_: &[usize], xs: &[Vec<c64>], _: &[bool]| xs.iter().map(|x| op(x)).collect();
        let many = gmres_many(
            &mut apply,
            &pre,
            &[b.clone(), b2.clone()],
            1e-12,
            500,
            &mut fresh,
        );
        check(&many[0].x, &b);
        check(&many[1].x, &b2);
        // The same right-hand side again: the basis answers it without a new direction.
        let (again, products) = solve_one(&op, &pre, &b, 1e-11, 500, &mut basis);
        check(&again.x, &b);
        assert_eq!((again.iterations, products), (0, 1));
        // Another one: fewer directions than on its own.
        let (alone, _) = solve_one(&op, &pre, &b2, 1e-12, 500, &mut Recycled::new(n, 200));
        let (recycled, _) = solve_one(&op, &pre, &b2, 1e-12, 500, &mut basis);
        check(&recycled.x, &b2);
        assert!(
            recycled.iterations < alone.iterations,
            "{} vs {}",
            recycled.iterations,
            alone.iterations
        );
    }

    /// A run that cannot converge stops after exactly `max_iter` directions, whether the basis
    /// is truncated or not, and reports its true residual.
    #[test]
    fn stops_at_the_iteration_limit() {
        let n = 40;
        // A badly conditioned diagonal system without a preconditioner.
        let op =
            |x: &[c64]| -> Vec<c64> { (0..n).map(|i| x[i] * (1.0 + 1e6 * i as f64)).collect() };
        let b: Vec<c64> = (0..n).map(|i| c64::new(1.0, i as f64)).collect();
        let pre = |x: &[c64]| x.to_vec();
        for (max_iter, cap) in [(7, 20), (25, 10), (30, 30)] {
            let mut basis = Recycled::new(n, cap);
            let (res, _) = solve_one(&op, &pre, &b, 1e-15, max_iter, &mut basis);
            assert!(res.residual > 1e-15);
            let r = op(&res.x);
            let true_res = r
                .iter()
                .zip(&b)
                .map(|(a, b)| (a - b).norm_sqr())
                .sum::<f64>()
                .sqrt()
                / b.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            assert!((res.residual - true_res).abs() <= 1e-12 * true_res.max(1.0));
            assert_eq!(res.iterations, max_iter, "limit {max_iter}, cap {cap}");
        }
    }
}
