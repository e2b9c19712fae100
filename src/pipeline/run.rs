//! Running a plan: solve every design, evaluate, build the report, draw the requested figures,
//! decide the exit status.

use std::num::NonZeroUsize;
use std::time::Instant;

use super::plan::{LoadCase, Plan};
use super::{ExitStatus, PipelineError, SolveFailure};
use crate::annex::AnnexInput;
use crate::figures::{self, Figure};
use crate::fmt;
use crate::input::cases::Cases;
use crate::metrics::Measured;
use crate::model::Design;
use crate::report::{self, BuildInput, Report};
use crate::rules::eval::{self, Evaluation, Finding, Status};
use crate::solve::{self, Solution, SolveError};

/// Which solver an [`Event`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The periodic frequency-domain solver.
    Periodic,
    /// The time-domain finite-element solver (`verify`).
    TimeDomain,
}

/// Progress of a run, for the caller to show (the library never prints). Non-exhaustive: a
/// renderer ignores the events it does not know.
#[derive(Debug, Clone, Copy)]
#[non_exhaustive]
pub enum Event<'a> {
    /// Before the solves of a run under a load-case file: what it will cost.
    Estimate {
        /// Designs of the plan.
        designs: usize,
        /// Speeds of the load-case file.
        speeds: usize,
        /// Irregularity cases of the load-case file.
        cases: usize,
        /// Load cases solved: designs × speeds × cases.
        solves: usize,
        /// The set-ups they take, each a solve of its own (the steps of the solving and
        /// solved events): the irregularity cases of one design at one speed share one where
        /// their grids agree; none is shared between speeds, whose frequency grids are the
        /// multiples of different `c/L`.
        setups: usize,
    },
    /// Solve `step` (from 0) of `steps` starts.
    Solving {
        /// This solve, from 0.
        step: usize,
        /// Solves in the run.
        steps: usize,
        /// The design's name.
        design: &'a str,
        /// The solver.
        solver: Solver,
    },
    /// Solve `step` of `steps` is under way: `fraction` of it is done (the time-domain
    /// solver of `verify` reports its time steps; the periodic solver does not).
    Advanced {
        /// This solve, from 0.
        step: usize,
        /// Solves in the run.
        steps: usize,
        /// The design's name.
        design: &'a str,
        /// The solver.
        solver: Solver,
        /// The fraction of this solve done, 0 to 1.
        fraction: f64,
    },
    /// Solve `step` of `steps` ended (successfully or not).
    Solved {
        /// This solve, from 0.
        step: usize,
        /// Solves in the run.
        steps: usize,
        /// The design's name.
        design: &'a str,
        /// The solver.
        solver: Solver,
        /// Wall-clock time of the solve, s.
        seconds: f64,
    },
}

/// How to run (not what: that is the [`Plan`]). Not part of the plan: it belongs to the
/// process that runs it.
#[derive(Clone, Copy, Default)]
pub struct RunOptions<'a> {
    /// Called on the calling thread with each [`Event`].
    pub progress: Option<&'a dyn Fn(&Event<'_>)>,
    /// Threads for each solve's frequency sweep (`None`: rayon's global pool, every core).
    /// Results do not depend on it.
    pub threads: Option<NonZeroUsize>,
    /// Memory limit of one solve, bytes: a design whose estimated peak memory
    /// ([`solve::estimate_with_threads`], an upper bound) exceeds it is refused before anything
    /// is allocated (`None`: [`solve::default_max_memory`], the smaller of 4 GiB and half the
    /// machine's memory).
    pub max_memory: Option<u64>,
    /// Called with the periodic solver's own phase events (set-up, preconditioner, wheel
    /// solves, passage; [`solve::SolveEvent`]), from the thread the solve runs on (a worker
    /// of the pool when `threads` is set), hence `Sync`. `None`: no solver events.
    pub solver_events: Option<&'a (dyn Fn(&solve::SolveEvent<'_>) + Sync)>,
    /// Most solves a run may take, counting every design under every load case and every
    /// irregularity realisation (`--max-solves`; `None`: [`super::DEFAULT_MAX_SOLVES`]). A run
    /// over the limit is refused before anything is solved.
    pub max_solves: Option<u64>,
}

impl std::fmt::Debug for RunOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunOptions")
            .field("progress", &self.progress.map(|_| "callback"))
            .field("threads", &self.threads)
            .field("max_memory", &self.max_memory)
            .field("solver_events", &self.solver_events.map(|_| "callback"))
            .field("max_solves", &self.max_solves)
            .finish()
    }
}

impl RunOptions<'_> {
    pub(super) fn emit(&self, event: Event<'_>) {
        if let Some(p) = self.progress {
            p(&event);
        }
    }

    /// The memory limit of one solve, bytes ([`RunOptions::max_memory`] or the default).
    pub fn memory_limit(&self) -> u64 {
        self.max_memory.unwrap_or_else(solve::default_max_memory)
    }

    /// The limit on the solves of a run ([`RunOptions::max_solves`] or the default).
    pub fn solve_limit(&self) -> u64 {
        self.max_solves.unwrap_or(super::DEFAULT_MAX_SOLVES)
    }

    /// The thread count the estimates assume.
    pub(super) fn thread_count(&self) -> usize {
        self.threads
            .map_or_else(rayon::current_num_threads, NonZeroUsize::get)
    }

    /// The resource estimate of solving `design` with these options (on their thread count).
    pub fn estimate(&self, design: &Design) -> solve::Estimate {
        solve::estimate_with_threads(design, self.thread_count())
    }

    /// The resource estimate of solving `design` under the irregularity cases `load` counts
    /// ([`solve::estimate_load`]), with these options.
    pub fn estimate_load(&self, design: &Design, load: crate::model::Load) -> solve::Estimate {
        solve::estimate_load(design, load, self.thread_count())
    }

    /// The estimate of a group of designs solved on one set-up, without copying their
    /// realisations.
    fn group_estimate(&self, group: &[Design]) -> solve::Estimate {
        let loads: Vec<crate::model::Load> = group.iter().map(crate::model::Load::of).collect();
        self.estimate_load(&group[0], crate::model::Load::merge(&loads))
    }

    /// Checks every design against the memory limit before any of them is solved, so that a
    /// run is refused at once, with nothing solved or written. Each design comes with where it
    /// is from (its file, and the study value for a sweep or tune point), which the diagnostic
    /// names.
    ///
    /// # Errors
    /// [`PipelineError::TooLarge`] with every design whose estimate exceeds the limit.
    pub fn check_budget<D: std::borrow::Borrow<Design>>(
        &self,
        designs: impl IntoIterator<Item = (Option<String>, D)>,
    ) -> Result<(), PipelineError> {
        let limit = self.memory_limit();
        let refused: Vec<_> = designs
            .into_iter()
            .filter_map(|(origin, d)| {
                self.estimate(d.borrow()).check(limit).err().map(|mut e| {
                    // The origin names a file: shown as paths are.
                    e.origin = origin.map(|o| fmt::escape::visible(&o).into_owned());
                    e
                })
            })
            .collect();
        if refused.is_empty() {
            Ok(())
        } else {
            Err(PipelineError::TooLarge(refused))
        }
    }

    /// Runs `f` on a pool of `threads` threads, or on the global pool.
    pub(super) fn install<T: Send>(
        &self,
        f: impl FnOnce() -> T + Send,
    ) -> Result<T, PipelineError> {
        match self.threads {
            None => Ok(f()),
            Some(n) => {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(n.get())
                    .build()
                    .map_err(|e| PipelineError::Threads {
                        threads: n.get(),
                        reason: e.to_string(),
                    })?;
                Ok(pool.install(f))
            }
        }
    }

    /// Solve `step` of `steps` with events around it: the one call of the periodic solver in
    /// the pipeline. Every irregularity case of the design is solved
    /// ([`solve::solve_realisations`]: the realisations of a spectrum or profile share one
    /// set-up; a deterministic design gives one solution), in order, the design's own
    /// irregularity first. The solver's own options are derived from these options here: it
    /// runs on the pool of `threads` ([`solve::Par::Current`] inside [`RunOptions::install`])
    /// and reports its phases to `solver_events`. The outer error is the pipeline's, the inner
    /// the solver's.
    pub(super) fn solve_step(
        &self,
        step: usize,
        steps: usize,
        design: &Design,
    ) -> Result<Result<Vec<Solution>, SolveError>, PipelineError> {
        let all = self.solve_group_step(step, steps, std::slice::from_ref(design))?;
        Ok(all.map(|mut a| a.pop().expect("one design")))
    }

    /// [`RunOptions::solve_step`] of designs that share one set-up ([`solve::share_setup`]:
    /// the irregularity cases of one design at one speed), solved on it
    /// ([`solve::solve_sharing_setup`]): each design's solutions, in order.
    fn solve_group_step(
        &self,
        step: usize,
        steps: usize,
        group: &[Design],
    ) -> Result<GroupResult, PipelineError> {
        let (name, solver) = (group[0].name.as_str(), Solver::Periodic);
        self.emit(Event::Solving {
            step,
            steps,
            design: name,
            solver,
        });
        let clock = Instant::now();
        let result = self.solve_quietly(group);
        self.emit(Event::Solved {
            step,
            steps,
            design: name,
            solver,
            seconds: clock.elapsed().as_secs_f64(),
        });
        result
    }

    /// [`RunOptions::solve_step`] without its events, callable from any thread: the solver's
    /// options derived from these options, the pool, and the finite-number boundary.
    fn solve_quietly(&self, group: &[Design]) -> Result<GroupResult, PipelineError> {
        let solve_options = solve::SolveOptions {
            par: solve::Par::Current,
            progress: self.solver_events,
        };
        // The finite-number boundary: no NaN or infinity leaves a solve.
        self.install(|| {
            let all = match group {
                [design] => solve::solve_realisations(design, &solve_options).map(|s| vec![s]),
                _ => solve::solve_sharing_setup(group, &solve_options),
            };
            all.and_then(|all| {
                all.iter().flatten().try_for_each(solve::check_finite)?;
                Ok(all)
            })
        })
    }

    /// [`RunOptions::solve_step`] of every solve of one speed (`first` the step of the first),
    /// in order, each a group of designs on one set-up ([`solve_groups`]). On the global pool
    /// (no `threads` set) two solves run side by side when their estimated peak memories
    /// together fit in the memory limit and in 512 MiB ([`solve::side`]); the events are
    /// emitted on this thread as each solve starts and ends, and the results are in order
    /// either way.
    pub(super) fn solve_steps(
        &self,
        first: usize,
        steps: usize,
        designs: &[Vec<Design>],
    ) -> Result<Vec<GroupResult>, PipelineError> {
        if self.threads.is_some() || designs.len() < 2 {
            return designs
                .iter()
                .enumerate()
                .map(|(d, group)| self.solve_group_step(first + d, steps, group))
                .collect();
        }
        let solver = Solver::Periodic;
        let costs: Vec<f64> = designs
            .iter()
            .map(|g| self.group_estimate(g).peak_bytes)
            .collect();
        let seconds = std::sync::Mutex::new(vec![0.0; designs.len()]);
        // The task sees the options without the calling thread's progress callback.
        let (threads, solver_events) = (self.threads, self.solver_events);
        let task = |d: usize| {
            let clock = Instant::now();
            let quiet = RunOptions {
                threads,
                solver_events,
                ..RunOptions::default()
            };
            let result = quiet.solve_quietly(&designs[d]);
            if let Ok(mut s) = seconds.lock() {
                s[d] = clock.elapsed().as_secs_f64();
            }
            result
        };
        let results = solve::side::run(
            &costs,
            self.memory_limit() as f64,
            solve::side::OnFailure::Continue,
            &task,
            &mut |e| match e {
                solve::side::Progress::Started { index } => self.emit(Event::Solving {
                    step: first + index,
                    steps,
                    design: &designs[index][0].name,
                    solver,
                }),
                solve::side::Progress::Finished { index, .. } => self.emit(Event::Solved {
                    step: first + index,
                    steps,
                    design: &designs[index][0].name,
                    solver,
                    seconds: seconds.lock().map_or(0.0, |s| s[index]),
                }),
            },
        );
        // Every task runs with `OnFailure::Continue`; a missing result would be a scheduler
        // fault, reported rather than hidden.
        results
            .into_iter()
            .map(|r| {
                r.unwrap_or_else(|| {
                    Err(PipelineError::Plan(
                        "a solve of the load case was not run".into(),
                    ))
                })
            })
            .collect()
    }

    /// [`RunOptions::solve_step`] of the design's own irregularity only (the first
    /// realisation of a spectrum or profile).
    pub(super) fn solve_first(
        &self,
        step: usize,
        steps: usize,
        design: &Design,
    ) -> Result<Result<Solution, SolveError>, PipelineError> {
        Ok(self
            .solve_step(step, steps, &design.first_case())?
            .map(|mut s| s.swap_remove(0)))
    }
}

/// The figures of the tender annex.
#[derive(Debug, Clone)]
pub struct AnnexFigures {
    /// Figures overlaying every design.
    pub overlay: Vec<Figure>,
    /// Figures of each design alone, plan order (empty for a single design).
    pub per_design: Vec<Vec<Figure>>,
}

/// Everything a run produced.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The designs as solved under the plan's load case, plan order (under a load-case file:
    /// under the case shown, [`CaseOutcome::shown`]).
    pub designs: Vec<Design>,
    /// Their solutions, plan order: of each design's own irregularity (the first realisation
    /// of a spectrum or profile), which the figures and time histories show.
    pub solutions: Vec<Solution>,
    /// Every metric of each design, plan order, measured on each of its irregularity cases:
    /// all realisations of a spectrum or profile, in realisation order (the first is
    /// `solutions[d]`), one case for a deterministic irregularity. The rules judged the
    /// statistics over the same realisations; their solutions other than the first are not
    /// kept.
    pub measured: Vec<Measured>,
    /// The rules evaluated on them.
    pub evaluation: Evaluation,
    /// The report data every format emits.
    pub report: Report,
    /// Pass when no design fails a deny rule (or, with deny-warnings, warns); else Fail.
    pub status: ExitStatus,
    /// The insertion-loss figure, when the plan asks for it and a design other than the
    /// baseline has the quantity.
    pub insertion_loss_figure: Option<Figure>,
    /// The annex figures, when the plan asks for them.
    pub annex: Option<AnnexFigures>,
    /// Under a load-case file: every case's evaluation and the governing cases.
    pub cases: Option<CaseOutcome>,
}

impl Outcome {
    /// What [`crate::annex::write_dir`] needs, when the plan asked for the annex.
    pub fn annex_input(&self) -> Option<AnnexInput<'_>> {
        self.annex.as_ref().map(|a| AnnexInput {
            report: &self.report,
            designs: &self.designs,
            overlay: &a.overlay,
            per_design: &a.per_design,
        })
    }
}

/// Runs a plan: solves every design under every load case (each solve on every thread of the
/// pool, two solves side by side when their memories fit together
/// (`RunOptions::solve_steps`); all realisations of a spectrum or profile design together),
/// then judges the solutions as [`judge_realisations`] does. Under a load-case file the designs
/// are solved speed by speed, a design's irregularity cases at one speed on one set-up where
/// they share it (`solve_groups`); each load case is judged as soon as its designs are
/// solved, and of the case the report shows only the metrics of every realisation and the first
/// realisation's solution are kept (memory stays that of one load case's solves).
///
/// # Errors
/// An inconsistent plan, or the failed solves (every solve is attempted, and every failure
/// reported).
pub fn run(plan: &Plan, options: &RunOptions<'_>) -> Result<Outcome, PipelineError> {
    plan.validate()?;
    let count = plan.load_case.count();
    let n = plan.designs.len();
    // Every design under every load case, and the run as a whole, before anything is copied
    // or solved.
    super::budget::preflight(plan, options)?;
    let groups = solve_groups(plan, options);
    let steps: usize = groups.iter().map(Vec::len).sum();
    if let LoadCase::Cases(c) = &plan.load_case {
        options.emit(Event::Estimate {
            designs: n,
            speeds: c.speeds.len(),
            cases: c.irregularities.len(),
            solves: count * n,
            setups: steps,
        });
    }
    let mut failures = Vec::new();
    let mut judged = Judged::new(plan);
    let mut first = 0;
    // Speed after speed, and within a speed wave after wave (the solves whose first load case
    // is the same): a wave's solves side by side, two at a time, when their memories fit
    // together (`solve_steps`), then every load case whose designs are all solved is judged,
    // in order, and its solutions dropped (but the shown case's first realisations).
    for speed in groups {
        let mut cases: Vec<(usize, Vec<Option<Vec<Solution>>>)> = Vec::new();
        let mut speed = speed.into_iter().peekable();
        while let Some(head) = speed.peek().map(|s| s.cases[0]) {
            let mut wave = Vec::new();
            while let Some(solve) = speed.next_if(|s| s.cases[0] == head) {
                wave.push(solve);
            }
            let designs: Vec<Vec<Design>> = wave
                .iter()
                .map(|s| {
                    s.cases
                        .iter()
                        .map(|&k| plan.load_case.design_of(plan, s.design, k))
                        .collect()
                })
                .collect();
            let results = options.solve_steps(first, steps, &designs)?;
            first += wave.len();
            collect_wave(plan, wave, results, &mut cases, &mut failures);
            if !failures.is_empty() {
                continue;
            }
            cases.sort_by_key(|(k, _)| *k);
            let (done, open): (Vec<_>, Vec<_>) = std::mem::take(&mut cases)
                .into_iter()
                .partition(|(_, s)| s.iter().all(Option::is_some));
            cases = open;
            for (k, solutions) in done {
                let designs = plan.load_case.designs_of_case(plan, k);
                let solutions: Vec<Vec<Solution>> = solutions.into_iter().flatten().collect();
                judged.add(plan, designs, solutions)?;
            }
        }
    }
    if !failures.is_empty() {
        return Err(PipelineError::Solve(failures));
    }
    judged.finish(plan)
}

/// Files the results of a wave of solves by load case (`cases`: per load case, each design's
/// solutions once solved), and their failures.
fn collect_wave(
    plan: &Plan,
    wave: Vec<GroupSolve>,
    results: Vec<GroupResult>,
    cases: &mut Vec<(usize, Vec<Option<Vec<Solution>>>)>,
    failures: &mut Vec<SolveFailure>,
) {
    let n = plan.designs.len();
    for (solve, result) in wave.into_iter().zip(results) {
        match result {
            Ok(all) => {
                for (k, solutions) in solve.cases.iter().zip(all) {
                    let at = match cases.iter().position(|(c, _)| c == k) {
                        Some(at) => at,
                        None => {
                            cases.push((*k, vec![None; n]));
                            cases.len() - 1
                        }
                    };
                    cases[at].1[solve.design] = Some(solutions);
                }
            }
            Err(source) => failures.push(SolveFailure {
                design: group_name(plan, &solve.cases, &plan.designs[solve.design].design.name),
                source,
            }),
        }
    }
}

/// What one solve of a group gives: each design's solutions, or the solver's error.
type GroupResult = Result<Vec<Vec<Solution>>, SolveError>;

/// One solve of a run: design `design` under the load cases `cases` (one, or every
/// irregularity case of one speed), on one set-up. The designs are built from the plan when
/// their wave is solved (`LoadCase::design_of`), so a run holds one speed's realisations at a
/// time.
struct GroupSolve {
    design: usize,
    cases: Vec<usize>,
}

/// The solves of a run, speed by speed (one group for the plan's own load case). At each
/// speed, a design's irregularity cases are solved on one set-up when they share it
/// ([`solve::share_setup`]: the same grid and damping law, as the presets' cases do), at most
/// one of them has several realisations, and the solve of all of them fits the memory limit;
/// else each case has a solve of its own. Within
/// a speed the solves are ordered by their first load case, then by design. Decided on the
/// designs' skeletons ([`LoadCase::light_of`]), without copying a realisation.
fn solve_groups(plan: &Plan, options: &RunOptions<'_>) -> Vec<Vec<GroupSolve>> {
    let n = plan.designs.len();
    let per_speed = match &plan.load_case {
        LoadCase::OwnTrain => 1,
        LoadCase::Cases(c) => c.irregularities.len(),
    };
    let limit = options.memory_limit();
    (0..plan.load_case.count())
        .step_by(per_speed)
        .map(|k0| {
            let ks: Vec<usize> = (k0..k0 + per_speed).collect();
            let mut solves = Vec::new();
            for d in 0..n {
                let lights: Vec<(Design, crate::model::Load)> = ks
                    .iter()
                    .map(|&k| plan.load_case.light_of(plan, d, k))
                    .collect();
                // At most one case with several realisations: the shared solve then holds
                // about what one load case's solves held (its realisations, plus one solution
                // per deterministic case).
                let random = lights.iter().filter(|(_, l)| l.cases > 1).count();
                let shared = lights.len() > 1
                    && random <= 1
                    && lights[1..]
                        .iter()
                        .all(|other| solve::share_setup(&lights[0].0, &other.0))
                    && {
                        let loads: Vec<crate::model::Load> = lights.iter().map(|l| l.1).collect();
                        options
                            .estimate_load(&lights[0].0, crate::model::Load::merge(&loads))
                            .fits(limit)
                    };
                if shared {
                    solves.push(GroupSolve {
                        design: d,
                        cases: ks.clone(),
                    });
                } else {
                    solves.extend(ks.iter().map(|&k| GroupSolve {
                        design: d,
                        cases: vec![k],
                    }));
                }
            }
            solves.sort_by_key(|s| (s.cases[0], s.design));
            solves
        })
        .collect()
}

/// The name of a group's solve: the design's, with its load cases (as [`case_name`]; the
/// cases of one speed joined by `+`).
fn group_name(plan: &Plan, cases: &[usize], design: &str) -> String {
    match (&plan.load_case, cases) {
        (LoadCase::Cases(c), [first, ..]) if cases.len() > 1 => {
            let (speed, _) = c.label(*first);
            let names: Vec<&str> = cases.iter().map(|&k| c.label(k).1).collect();
            format!("{design} at {}, {}", fmt::speed(speed), names.join(" + "))
        }
        (_, [k, ..]) => case_name(plan, *k, design),
        _ => design.to_string(),
    }
}

/// The design's name, with the load case when the plan has a load-case file.
fn case_name(plan: &Plan, k: usize, design: &str) -> String {
    match &plan.load_case {
        LoadCase::OwnTrain => design.to_string(),
        LoadCase::Cases(c) => {
            let (speed, case) = c.label(k);
            format!("{design} at {}, {case}", fmt::speed(speed))
        }
    }
}

/// Solves one design as a run does (progress events, thread pool, memory limit), without
/// rules. `file` is where the design comes from, for the diagnostics.
///
/// # Errors
/// [`PipelineError::TooLarge`] if its estimated memory exceeds the limit,
/// [`PipelineError::Solve`] if the solve fails, [`PipelineError::NonFiniteMetric`] if a
/// metric of the solution is not a finite number.
pub fn solve(
    design: &Design,
    file: Option<&str>,
    options: &RunOptions<'_>,
) -> Result<Solution, PipelineError> {
    options.check_budget([(file.map(str::to_string), design)])?;
    let solution = options.solve_first(0, 1, design)?.map_err(|source| {
        PipelineError::Solve(vec![SolveFailure {
            design: design.name.clone(),
            source,
        }])
    })?;
    finite_metrics([(design, &solution)])?;
    Ok(solution)
}

/// The pipeline after the solves: evaluates the rules on the plan's designs (as the load case
/// gives them) with these solutions, one per design and load case (in the order of
/// [`LoadCase::designs`]; each design's own irregularity), combines the load cases (each rule
/// of each design judged on its worst case: the highest utilisation), builds the report,
/// decides the exit status and draws the requested figures. Tests of synthetic solutions
/// start here; [`judge_realisations`] takes every realisation.
///
/// # Errors
/// An inconsistent plan, or a number of solutions that is not the number of designs solved.
pub fn judge(plan: &Plan, solutions: Vec<Solution>) -> Result<Outcome, PipelineError> {
    judge_realisations(plan, solutions.into_iter().map(|s| vec![s]).collect())
}

/// [`judge`] with the solutions of every irregularity case of each design (plan order; per
/// design the realisations in order, at least one): each rule judges its statistic over them
/// ([`crate::metrics::stats`]). [`run`] ends here.
///
/// # Errors
/// An inconsistent plan, a number of solution lists that is not the number of designs, or a
/// design without a solution.
pub fn judge_realisations(
    plan: &Plan,
    realisations: Vec<Vec<Solution>>,
) -> Result<Outcome, PipelineError> {
    plan.validate()?;
    let designs = plan.load_case.designs(plan);
    if realisations.len() != designs.len() || realisations.iter().any(Vec::is_empty) {
        return Err(PipelineError::Plan(format!(
            "{} solution lists ({} of them empty) for {} designs",
            realisations.len(),
            realisations.iter().filter(|r| r.is_empty()).count(),
            designs.len()
        )));
    }
    let n = plan.designs.len();
    let mut judged = Judged::new(plan);
    let mut designs = designs.into_iter();
    let mut realisations = realisations.into_iter();
    for _ in 0..plan.load_case.count() {
        let d: Vec<Design> = designs.by_ref().take(n).collect();
        let s: Vec<Vec<Solution>> = realisations.by_ref().take(n).collect();
        judged.add(plan, d, s)?;
    }
    judged.finish(plan)
}

/// The load case a report shows.
struct Shown {
    case: usize,
    designs: Vec<Design>,
    solutions: Vec<Solution>,
    measured: Vec<Measured>,
}

/// The evaluations of the load cases so far, and the solutions of the case shown.
struct Judged {
    /// One evaluation per load case.
    per_case: Vec<Evaluation>,
    /// The case shown in the report's metric tables and figures: its index, its designs, the
    /// solution of each design's first realisation and the metrics of all its realisations
    /// (their solutions are dropped once measured: they would hold the memory of a whole
    /// load case, about 330 MB for 3 designs × 20 realisations at 40 km/h).
    shown: Option<Shown>,
    /// Its highest utilisation.
    shown_utilisation: f64,
}

impl Judged {
    fn new(plan: &Plan) -> Judged {
        Judged {
            per_case: Vec::with_capacity(plan.load_case.count()),
            shown: None,
            shown_utilisation: f64::NEG_INFINITY,
        }
    }

    /// Evaluates the next load case; keeps its solutions if it is the case to show: the one
    /// with the highest utilisation of any rule and design (the first such).
    ///
    /// Every metric of every realisation is measured once: the finite-number boundary, the
    /// rules and the report's tables read the same measurements.
    ///
    /// # Errors
    /// [`PipelineError::NonFiniteMetric`] for the first design and realisation with a metric
    /// measured as a NaN or an infinity.
    fn add(
        &mut self,
        plan: &Plan,
        designs: Vec<Design>,
        realisations: Vec<Vec<Solution>>,
    ) -> Result<(), PipelineError> {
        let metrics: Vec<_> = designs
            .iter()
            .zip(&realisations)
            .map(|(d, s)| Measured::metrics_of(d, s))
            .collect();
        for ((d, s), m) in designs.iter().zip(&realisations).zip(&metrics) {
            if let Some((metric, value)) = crate::metrics::first_non_finite_measured(d, s, m) {
                return Err(PipelineError::NonFiniteMetric {
                    design: d.name.clone(),
                    metric: metric.id(),
                    value,
                });
            }
        }
        let cases: Vec<_> = designs
            .iter()
            .zip(&realisations)
            .map(|(design, solutions)| eval::Case { design, solutions })
            .collect();
        let samples: Vec<&[eval::Sample]> = metrics.iter().map(Vec::as_slice).collect();
        let ev = eval::evaluate_measured(
            &plan.rules,
            &cases,
            &samples,
            plan.baseline,
            plan.options.deny_warnings,
        );
        let u = ev
            .findings
            .iter()
            .filter_map(|f| f.utilisation)
            .fold(f64::NEG_INFINITY, f64::max);
        let k = self.per_case.len();
        if self.shown.is_none() || u > self.shown_utilisation {
            let measured = designs
                .iter()
                .zip(&realisations)
                .zip(metrics)
                .map(|((d, s), m)| Measured::with_metrics(d, s, m))
                .collect();
            let solutions = realisations
                .into_iter()
                .map(|r| r.into_iter().next().expect("at least one realisation"))
                .collect();
            self.shown = Some(Shown {
                case: k,
                designs,
                solutions,
                measured,
            });
            self.shown_utilisation = u;
        }
        self.per_case.push(ev);
        Ok(())
    }

    fn finish(self, plan: &Plan) -> Result<Outcome, PipelineError> {
        let Shown {
            case: shown,
            designs,
            solutions,
            measured,
        } = self
            .shown
            .ok_or_else(|| PipelineError::Plan("no load case was solved".into()))?;
        let rules = &plan.rules;
        let (evaluation, cases) = match &plan.load_case {
            LoadCase::OwnTrain => (
                self.per_case.into_iter().next().expect("one load case"),
                None,
            ),
            LoadCase::Cases(_) => {
                let (evaluation, governing) = worst_cases(&self.per_case);
                let outcome = CaseOutcome {
                    per_case: self.per_case,
                    governing,
                    shown,
                };
                (evaluation, Some(outcome))
            }
        };
        let gate = evaluation.gate(rules, designs.len(), plan.options.judge_baseline);
        let status = ExitStatus::from_failed(gate.failed());
        let files: Vec<String> = plan.designs.iter().map(|d| d.file.clone()).collect();
        let load_cases = match (&plan.load_case, &cases) {
            (LoadCase::Cases(c), Some(o)) => Some(report_cases(c, o)),
            _ => None,
        };
        let mut report = report::build(BuildInput {
            kind: plan.kind,
            rules,
            designs: &designs,
            files: &files,
            baseline_choice: plan.options.baseline_choice,
            judge_baseline: plan.options.judge_baseline,
            solutions: &solutions,
            measured: &measured,
            evaluation: &evaluation,
            exit_code: gate.exit_code(),
            load_cases: load_cases.as_ref(),
        });
        // The report shows each file as paths are shown; the lines are read from the file.
        report.locate_fixes(&|shown, key| {
            let file = files.iter().find(|f| fmt::escape::path(f) == shown)?;
            super::load::line_of(file, key)
        });
        let insertion_loss_figure = match (plan.options.insertion_loss_figure, plan.baseline) {
            (Some(q), Some(b)) => {
                figures::insertion_loss_figure(&designs, &solutions, b, q, Some(rules))
            }
            _ => None,
        };
        let annex = plan.options.annex_figures.then(|| {
            let mut a = annex_figures(plan, &designs, &solutions);
            if let (LoadCase::Cases(c), Some(o)) = (&plan.load_case, &cases) {
                a.overlay.extend(utilisation_figures(plan, c, o));
            }
            a
        });
        Ok(Outcome {
            designs,
            solutions,
            measured,
            evaluation,
            report,
            status,
            insertion_loss_figure,
            annex,
            cases,
        })
    }
}

/// How a run under a load-case file went, case by case.
#[derive(Debug, Clone)]
pub struct CaseOutcome {
    /// The evaluation of every load case `k` (see [`crate::input::cases::Cases::label`]),
    /// designs in plan order.
    pub per_case: Vec<Evaluation>,
    /// The load case governing each finding of [`Outcome::evaluation`] (same order).
    pub governing: Vec<usize>,
    /// The load case of [`Outcome::designs`] and [`Outcome::solutions`]: the one with the
    /// highest utilisation of any rule and design.
    pub shown: usize,
}

/// How bad a finding is, for the worst case: its status (fail, near, pass, skipped), then its
/// utilisation, then the smaller margin.
/// Whether finding `a` is strictly worse than `b` in the verdict's order ([`severity_key`]):
/// the first of equally bad findings stays the worst.
fn worse(a: &Finding, b: &Finding) -> bool {
    let (a, b) = (severity_key(a), severity_key(b));
    a.0 > b.0 || (a.0 == b.0 && (a.1 > b.1 || (a.1 == b.1 && a.2 > b.2)))
}

fn severity_key(f: &Finding) -> (u8, f64, f64) {
    let status = match f.status {
        Status::Fail => 3,
        Status::Near => 2,
        Status::Pass => 1,
        Status::Skipped | Status::Reference => 0,
    };
    (
        status,
        f.utilisation.unwrap_or(f64::NEG_INFINITY),
        f.margin.map(|m| -m).unwrap_or(f64::NEG_INFINITY),
    )
}

/// Combines the evaluations of the load cases: for every design and rule, the finding of the
/// worst case (the first of equally bad ones), and that case's index.
pub(crate) fn worst_cases(per_case: &[Evaluation]) -> (Evaluation, Vec<usize>) {
    let first = &per_case[0];
    let mut findings = Vec::with_capacity(first.findings.len());
    let mut governing = Vec::with_capacity(first.findings.len());
    for (i, f0) in first.findings.iter().enumerate() {
        let mut worst = (0, f0);
        for (k, ev) in per_case.iter().enumerate().skip(1) {
            let f = &ev.findings[i];
            debug_assert!(f.design == f0.design && f.rule == f0.rule);
            if worse(f, worst.1) {
                worst = (k, f);
            }
        }
        findings.push(worst.1.clone());
        governing.push(worst.0);
    }
    (
        Evaluation {
            baseline: first.baseline,
            findings,
            deny_warnings: first.deny_warnings,
        },
        governing,
    )
}

/// The report's view of the load cases.
fn report_cases(c: &Cases, o: &CaseOutcome) -> report::LoadCases {
    report::LoadCases {
        file: fmt::escape::path(&c.file),
        name: c.name.clone(),
        speeds: c.speeds.clone(),
        irregularities: c.irregularities.iter().map(|i| i.name.clone()).collect(),
        train: c.train.as_ref().map(|t| {
            t.name
                .clone()
                .unwrap_or_else(|| format!("{} wheels", t.wheels.len()))
        }),
        labels: (0..c.count())
            .map(|k| {
                let (speed, case) = c.label(k);
                // A spectrum or profile case is solved as the pipeline solves such a design:
                // every realisation; each rule's statistic over them is in its finding.
                let realisations = c.irregularities[k % c.irregularities.len()]
                    .per_design
                    .first()
                    .and_then(|i| i.realisations.as_ref())
                    .map(|r| r.cases.len());
                report::CaseLabel {
                    speed,
                    irregularity: case.to_string(),
                    realisations,
                }
            })
            .collect(),
        governing: o.governing.clone(),
        shown: o.shown,
    }
}

/// The utilisation of every rule against speed, for every design: at each speed the worst
/// irregularity case.
fn utilisation_figures(plan: &Plan, c: &Cases, o: &CaseOutcome) -> Vec<Figure> {
    let n_cases = c.irregularities.len();
    let speeds_kmh: Vec<f64> = c.speeds.iter().map(|v| v * 3.6).collect();
    plan.rules
        .rules
        .iter()
        .enumerate()
        .filter_map(|(ri, rule)| {
            let series: Vec<figures::speed::Series> = plan
                .designs
                .iter()
                .enumerate()
                .map(|(d, pd)| figures::speed::Series {
                    design: pd.design.name.clone(),
                    utilisation: (0..c.speeds.len())
                        .map(|s| {
                            (0..n_cases)
                                .filter_map(|i| {
                                    o.per_case[s * n_cases + i]
                                        .get(d, ri)
                                        .and_then(|f| f.utilisation)
                                })
                                .reduce(f64::max)
                        })
                        .collect(),
                    // The value of the worst case at each speed, as the verdict orders them.
                    value: (0..c.speeds.len())
                        .map(|s| {
                            (0..n_cases)
                                .filter_map(|i| o.per_case[s * n_cases + i].get(d, ri))
                                .filter(|f| f.measured.is_some())
                                .reduce(|a, b| if worse(b, a) { b } else { a })
                                .and_then(|f| f.measured.as_ref().map(|m| m.value))
                        })
                        .collect(),
                })
                .collect();
            figures::speed::utilisation_figure(rule, &speeds_kmh, &series)
        })
        .collect()
}

/// The finite-number boundary of the metrics: a metric measured as NaN or infinite (a level of
/// a signal that is exactly zero, a ratio with a zero denominator) is an error naming the
/// metric and the design, never a number in a report.
fn finite_metrics<'a>(
    solved: impl IntoIterator<Item = (&'a Design, &'a Solution)>,
) -> Result<(), PipelineError> {
    for (d, s) in solved {
        if let Some((m, value)) = crate::metrics::first_non_finite(d, s) {
            return Err(PipelineError::NonFiniteMetric {
                design: d.name.clone(),
                metric: m.id(),
                value,
            });
        }
    }
    Ok(())
}

fn annex_figures(plan: &Plan, designs: &[Design], solutions: &[Solution]) -> AnnexFigures {
    let rules = Some(&plan.rules);
    let overlay = figures::figures(designs, solutions, plan.baseline, rules);
    let per_design = if designs.len() > 1 {
        designs
            .iter()
            .zip(solutions)
            .enumerate()
            .map(|(i, (d, s))| {
                let mut figs = figures::figures(
                    std::slice::from_ref(d),
                    std::slice::from_ref(s),
                    None,
                    rules,
                );
                // Element ids stay unique in the page that inlines every figure.
                for f in &mut figs {
                    f.chart.id = format!("d{}-{}", i + 1, f.chart.id);
                }
                figs
            })
            .collect()
    } else {
        Vec::new()
    };
    AnnexFigures {
        overlay,
        per_design,
    }
}
