//! What a run is checked against before anything of it is copied or solved: the number of
//! solves it takes (`--max-solves`) and, for every design under every load case, the estimated
//! peak memory of its solve (`--max-memory`). The estimates are made on each design's skeleton
//! with the counts of its irregularity cases ([`LoadCase::light_of`]), so a run of thousands of
//! load cases with a thousand realisations each is refused in milliseconds, with nothing copied.
//!
//! Under a load-case file every refusal points into that file: at the case and speed that drive
//! it, and at the value to change (the speed, the case's `realisations`). A problem shared by
//! many load cases is reported once, for its worst load case, with how many others share it.

use super::plan::{LoadCase, Plan};
use super::{PipelineError, RunOptions, code};
use crate::diag::{Problem, Problems, SourceMap, Span};
use crate::fmt;
use crate::input::cases::Cases;
use crate::model::Load;
use crate::solve::{self, TooLarge};
use crate::yaml::Node;

/// Default of `--max-solves`: the most solves a run may take, counting each design under each
/// load case and each irregularity realisation (the example `metro-120` load cases on three
/// designs take 882).
pub const DEFAULT_MAX_SOLVES: u64 = 5000;

/// Checks the run of `plan` against the solve limit and every solve against the memory limit.
///
/// # Errors
/// [`PipelineError::TooLarge`] for designs of their own load case,
/// [`PipelineError::CasesRefused`] (pointing into the load-case file) under a load-case file,
/// [`PipelineError::TooManySolves`] for a run of designs of their own load case over the
/// solve limit.
pub(super) fn preflight(plan: &Plan, options: &RunOptions<'_>) -> Result<(), PipelineError> {
    match &plan.load_case {
        LoadCase::OwnTrain => {
            options.check_budget(
                plan.designs
                    .iter()
                    .map(|pd| (Some(pd.file.clone()), &pd.design)),
            )?;
            let solves: u64 = plan
                .designs
                .iter()
                .map(|pd| pd.design.realisation_count() as u64)
                .sum();
            let limit = options.solve_limit();
            if solves > limit {
                return Err(PipelineError::TooManySolves { solves, limit });
            }
            Ok(())
        }
        LoadCase::Cases(c) => cases(plan, c, options),
    }
}

/// The load-case file as a tree, to point at its values (`None` when it cannot be read again,
/// as for a plan run elsewhere: the diagnostics then name the values without pointing).
struct Pointer {
    sources: SourceMap,
    root: Option<Node>,
}

impl Pointer {
    fn new(file: &str) -> Pointer {
        let mut sources = SourceMap::new();
        let root = std::fs::read_to_string(file).ok().and_then(|text| {
            let id = sources.add(file, &text);
            crate::yaml::parse_tree(&sources, id).ok()
        });
        Pointer { sources, root }
    }

    /// The span of speed `s` (a list item, or the range).
    fn speed(&self, s: usize) -> Option<Span> {
        let speeds = self.root.as_ref()?.get("speeds")?;
        match &speeds.kind {
            crate::yaml::NodeKind::Seq(items) => items.get(s).map(|n| n.span),
            _ => Some(speeds.span),
        }
    }

    /// The span of `speeds:` as a whole.
    fn speeds(&self) -> Option<Span> {
        self.root.as_ref()?.entry("speeds").map(|(k, _)| k.span)
    }

    /// Case `c`'s node.
    fn case(&self, c: usize) -> Option<&Node> {
        match &self.root.as_ref()?.get("cases")?.kind {
            crate::yaml::NodeKind::Seq(items) => items.get(c),
            _ => None,
        }
    }

    /// The span of case `c`'s realisation count (a spectrum's `realisations`, a profile's
    /// `columns`), else of its irregularity, else of the case.
    fn realisations(&self, c: usize) -> Option<Span> {
        let case = self.case(c)?;
        let irr = case.get("irregularity");
        irr.and_then(|i| i.get("spectrum"))
            .and_then(|s| s.get("realisations"))
            .or_else(|| {
                irr.and_then(|i| i.get("profile"))
                    .and_then(|p| p.get("columns"))
            })
            .or(irr)
            .map(|n| n.span)
            .or(Some(case.span))
    }

    /// A problem pointing at `span` when the file could be read.
    fn at(&self, p: Problem, span: Option<Span>, label: String) -> Problem {
        match span {
            Some(s) if self.root.is_some() => p.at(&self.sources, s, label),
            _ => p,
        }
    }
}

fn cases(plan: &Plan, c: &Cases, options: &RunOptions<'_>) -> Result<(), PipelineError> {
    let n = plan.designs.len();
    let nc = c.irregularities.len();
    let ns = c.speeds.len();
    // loads[ci][d]: the counts of case ci on design d (the same at every speed).
    let loads: Vec<Vec<Load>> = (0..nc)
        .map(|ci| (0..n).map(|d| c.load(d, ci)).collect())
        .collect();
    let per_speed: u64 = loads.iter().flatten().map(|l| l.cases as u64).sum();
    let solves = per_speed.saturating_mul(ns as u64);
    let limit = options.solve_limit();
    if solves > limit {
        return Err(PipelineError::CasesRefused(Problems {
            name: c.file.clone(),
            problems: vec![too_many_solves(c, &loads, (solves, limit), n)],
        }));
    }
    let memory = options.memory_limit();
    let threads = options.thread_count();
    // The worst speed of every (design, case) that does not fit, with how many do not. The
    // estimate depends on the case only through its counts (and the order of its dominant
    // harmonic, for the damping law), so cases with the same counts are estimated once.
    let mut cache: std::collections::HashMap<(usize, usize, usize, usize, Option<u32>), f64> =
        std::collections::HashMap::new();
    let mut refused: Vec<(usize, usize, usize, f64, usize)> = Vec::new();
    for d in 0..n {
        for (ci, case_loads) in loads.iter().enumerate() {
            let load = case_loads[d];
            let mut worst: Option<(usize, f64)> = None;
            let mut count = 0;
            for s in 0..ns {
                let key = (
                    d,
                    s,
                    load.cases,
                    load.max_order,
                    load.dominant.map(|h| h.order),
                );
                let peak = *cache.entry(key).or_insert_with(|| {
                    let (light, load) = plan.load_case.light_of(plan, d, s * nc + ci);
                    solve::peak_bytes(&light, &load, threads)
                });
                if peak > memory as f64 {
                    count += 1;
                    if worst.is_none_or(|w| peak > w.1) {
                        worst = Some((s, peak));
                    }
                }
            }
            if let Some((s, peak)) = worst {
                refused.push((d, ci, s, peak, count));
            }
        }
    }
    if refused.is_empty() {
        return Ok(());
    }
    let pointer = Pointer::new(&c.file);
    // One diagnostic per design and driving setting: of the worst load case (whose fixes are
    // searched), naming the others.
    let mut groups: Vec<(usize, &'static str, Vec<Member>)> = Vec::new();
    for (d, ci, s, peak, count) in refused {
        let (light, load) = plan.load_case.light_of(plan, d, s * nc + ci);
        let e = options.estimate_load(&light, load);
        let driver = e.drivers.first().map_or("", |x| x.setting);
        let member = Member {
            case: ci,
            speed: s,
            peak,
            count,
            estimate: e,
        };
        match groups.iter_mut().find(|g| g.0 == d && g.1 == driver) {
            Some(g) => g.2.push(member),
            None => groups.push((d, driver, vec![member])),
        }
    }
    let problems = groups
        .into_iter()
        .filter_map(|(d, _, mut members)| {
            members.sort_by(|a, b| b.peak.total_cmp(&a.peak));
            let tl = members[0].estimate.check(memory).err()?;
            Some(too_large(plan, c, &pointer, d, (&members, &tl), &loads))
        })
        .collect();
    Err(PipelineError::CasesRefused(Problems {
        name: c.file.clone(),
        problems,
    }))
}

/// A (design, case) whose worst speed does not fit.
struct Member {
    case: usize,
    speed: usize,
    peak: f64,
    /// Speeds of the case that do not fit.
    count: usize,
    estimate: solve::Estimate,
}

/// The refusal of a run over the solve limit, pointing at the case with the most
/// realisations (or at the speeds when every case has one).
fn too_many_solves(
    c: &Cases,
    loads: &[Vec<Load>],
    (solves, limit): (u64, u64),
    n: usize,
) -> Problem {
    let pointer = Pointer::new(&c.file);
    let (ns, nc) = (c.speeds.len(), c.irregularities.len());
    // The first case with the most realisations.
    let (top, top_load) = loads
        .iter()
        .enumerate()
        .map(|(ci, l)| (ci, l.iter().map(|x| x.cases).max().unwrap_or(1)))
        .fold((0, 0), |best, x| if x.1 > best.1 { x } else { best });
    let per_speed: u64 = loads.iter().flatten().map(|l| l.cases as u64).sum();
    let designs = if n == 1 {
        "1 design".to_string()
    } else {
        format!("{n} designs")
    };
    let message = format!(
        "{}: the run takes {solves} solves, more than the limit of {limit} ({ns} speed{} × {nc} \
         case{} × {designs}, {per_speed} irregularity realisations at each speed)",
        c.file,
        if ns == 1 { "" } else { "s" },
        if nc == 1 { "" } else { "s" },
    );
    let p = Problem::error(code::TOO_MANY_SOLVES, message);
    let p = if top_load > 1 {
        let name = &c.irregularities[top].name;
        let p = pointer.at(
            p,
            pointer.realisations(top),
            format!(
                "case `{name}`: {top_load} realisations at each of {}",
                plural(ns, "speed")
            ),
        );
        match pointer.speeds() {
            Some(s) => p.also(s, plural(ns, "speed")),
            None => p,
        }
    } else {
        pointer.at(p, pointer.speeds(), plural(ns, "speed"))
    };
    let speeds = if per_speed > limit {
        format!("even one speed takes {per_speed} solves")
    } else {
        format!(
            "use fewer speeds (at most {} at {per_speed} solves each: a larger `step`)",
            limit / per_speed.max(1)
        )
    };
    p.help(format!(
        "every speed solves every case on every design, each realisation once: {speeds}; use \
         fewer realisations (`cases[{top}].irregularity.spectrum.realisations`; the statistics \
         of 20 to 100 realisations are usually stable to a few per cent) or fewer cases; or \
         allow more with --max-solves N (default {DEFAULT_MAX_SOLVES})"
    ))
}

/// One diagnostic for the load cases of design `d` that exceed the memory limit for the same
/// reason; `members` (case, speed index, estimate, refused speeds, refusal) worst first.
fn too_large(
    plan: &Plan,
    c: &Cases,
    pointer: &Pointer,
    d: usize,
    (members, tl): (&[Member], &TooLarge),
    loads: &[Vec<Load>],
) -> Problem {
    let (ci, s) = (members[0].case, members[0].speed);
    let name = &c.irregularities[ci].name;
    let speed = c.speeds[s];
    let pd = &plan.designs[d];
    let load = loads[ci][d];
    let others: usize = members.iter().map(|m| m.count).sum::<usize>() - 1;
    let mut message = format!(
        "{}: design `{}` ({}) under case `{name}` at {} needs about {} of memory to solve, more \
         than the limit of {} ({} frequency points × {} fasteners, {} harmonics, {} \
         realisation{})",
        c.file,
        pd.design.name,
        pd.file,
        fmt::speed(speed),
        crate::fmt::bytes(tl.estimate),
        crate::fmt::bytes(tl.limit),
        count(tl.frequency_points),
        count(tl.cell_unknowns),
        count(tl.harmonics),
        load.cases,
        if load.cases == 1 { "" } else { "s" },
    );
    if others > 0 {
        let mut names: Vec<&str> = members
            .iter()
            .map(|m| c.irregularities[m.case].name.as_str())
            .collect();
        names.dedup();
        message.push_str(&format!(
            "; so do {others} more of its load cases (case{} {})",
            if names.len() == 1 { "" } else { "s" },
            list(&names)
        ));
    }
    let driver = tl.drivers.first();
    let setting = driver.map_or("", |x| x.setting);
    let p = Problem::error(code::CASES_TOO_LARGE, message);
    let p = match setting {
        "irregularity.spectrum.realisations" => pointer.at(
            p,
            pointer.realisations(ci),
            format!("{} realisations of case `{name}`", load.cases),
        ),
        "train.speed" => pointer.at(
            p,
            pointer.speed(s),
            format!("speeds[{s}] = {}", fmt::speed(speed)),
        ),
        _ => pointer.at(
            p,
            pointer.speed(s),
            format!("case `{name}` at {}", fmt::speed(speed)),
        ),
    };
    let mut help = String::new();
    for (i, dr) in tl.drivers.iter().enumerate() {
        if i > 0 {
            help.push('\n');
        }
        let shown = match dr.setting {
            "irregularity.spectrum.realisations" => {
                format!(
                    "the realisations of case `{name}` (cases[{ci}] of {})",
                    c.file
                )
            }
            "train.speed" => format!("the speed (speeds[{s}] of {})", c.file),
            other => format!("{other} of {}", pd.file),
        };
        help.push_str(&format!("driven by {shown}: {}", dr.why));
        match &dr.fix {
            Some(fix) => help.push_str(&format!("; it fits with {fix}")),
            None => help.push_str("; no change of it alone fits the limit"),
        }
    }
    if tl.drivers.is_empty() {
        help.push_str("no single setting stands out: the design is large as a whole");
    }
    help.push_str(
        "\nor allow more with --max-memory SIZE (the default is the smaller of 4 GiB and half \
         the machine's memory)",
    );
    p.help(help)
}

/// `1 speed`, `2 speeds`.
fn plural(n: usize, what: &str) -> String {
    format!("{n} {what}{}", if n == 1 { "" } else { "s" })
}

/// A count for a message: whole below 10⁷, else three significant figures.
fn count(x: f64) -> String {
    if x.is_finite() && x.abs() < 1e7 {
        format!("{}", x.round())
    } else {
        fmt::significant(x, 3)
    }
}

/// `a`, `a and b`, `a, b and 3 more`.
fn list(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.len() {
        0 => String::new(),
        1 => quoted[0].clone(),
        2 => format!("{} and {}", quoted[0], quoted[1]),
        3 => format!("{}, {} and {}", quoted[0], quoted[1], quoted[2]),
        k => format!("{}, {} and {} more", quoted[0], quoted[1], k - 2),
    }
}
