//! Parameter studies: speed sweeps ([`sweep`]) and the passing range of one design parameter
//! ([`tune`]).
//!
//! Both solve a design many times with one value changed on the validated [`Design`] (SI), then
//! measure every metric and evaluate the rules at each point. Each solve runs its frequency
//! sweep on every core (rayon); a speed sweep also runs two solves side by side when their
//! estimated memories together fit in the limit, which fills the cores through each solve's
//! serial parts. Results are collected in input order (designs, then speeds), and each solve's
//! output does not depend on the threads, so the same input gives byte-identical output.

pub mod figure;
pub mod report;
pub mod tune;

use serde::Serialize;

use crate::metrics;
use crate::model::Design;
use crate::report::Value;
use crate::rules::RuleSet;
use crate::rules::eval::{self, Verdict};
use crate::solve::{self, Solution, SolveError};

/// Parses a speed list in km/h: `40:160:10` (start, stop inclusive, step) or `40,80,120`, or
/// one speed. Returns speeds in m/s, in the order given.
pub fn parse_speeds(text: &str) -> Result<Vec<f64>, String> {
    let num = |s: &str| -> Result<f64, String> {
        let t = s.trim().trim_end_matches("km/h").trim();
        let v: f64 = t
            .parse()
            .map_err(|_| format!("`{}` is not a speed in km/h", s.trim()))?;
        if !(v.is_finite() && v > 0.0) {
            return Err(format!(
                "speed `{}` must be a positive number of km/h",
                s.trim()
            ));
        }
        Ok(v)
    };
    let kmh: Vec<f64> = if text.contains(':') {
        let parts: Vec<&str> = text.split(':').collect();
        let [a, b, step] = parts[..] else {
            return Err(format!(
                "`{text}`: a range is START:STOP:STEP in km/h, for example 40:160:10"
            ));
        };
        let (a, b, step) = (num(a)?, num(b)?, num(step)?);
        if b < a {
            return Err(format!(
                "`{text}`: the range's stop ({b}) is below its start ({a})"
            ));
        }
        let n = ((b - a) / step + 1e-9).floor() as usize;
        if n > 1000 {
            return Err(format!(
                "`{text}` gives {} speeds; at most 1001 are allowed",
                n + 1
            ));
        }
        (0..=n).map(|i| a + i as f64 * step).collect()
    } else {
        text.split(',').map(num).collect::<Result<_, _>>()?
    };
    Ok(kmh.into_iter().map(|v| v / 3.6).collect())
}

/// One solved point: a design at one speed.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Point {
    /// Design name.
    pub design: String,
    /// The design's index in the designs swept (names need not be unique).
    #[serde(skip)]
    pub design_index: usize,
    /// Train speed, m/s (for limits and figures; the JSON gives [`Point::shown_speed`]).
    #[serde(skip)]
    pub speed: f64,
    /// Train speed: in JSON `{value: 33.3333, unit: "m/s", text: "120 km/h"}`, like every
    /// speed of every command; `text` is how the tables show it.
    #[serde(rename = "speed")]
    pub shown_speed: Value,
    /// Every registered metric, in registry order (`None`: not available for this track).
    pub metrics: Vec<Option<Value>>,
    /// The same values in SI, for limits and figures.
    #[serde(skip)]
    pub metrics_si: Vec<Option<f64>>,
    /// Verdict under the rules (relative rules are skipped: a sweep has no baseline).
    pub verdict: Verdict,
    /// Ids of the rules that fail the design at this speed.
    pub failed: Vec<String>,
}

/// A speed sweep of several designs.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Sweep {
    /// Rule files, by display name.
    pub rule_files: Vec<String>,
    /// Metric ids, in the order of [`Point::metrics`].
    pub metric_ids: Vec<&'static str>,
    /// Points, by design (input order) then speed (input order).
    pub points: Vec<Point>,
}

/// Solves and judges one design; the measured metrics and the rule evaluation.
pub fn judge(
    design: &Design,
    solution: &Solution,
    rules: &RuleSet,
) -> (Vec<Option<f64>>, eval::Evaluation) {
    let values = metrics::METRICS
        .iter()
        .map(|m| {
            m.measure(design, solution)
                .ok()
                .map(|x| x.value)
                // No NaN or infinity leaves the library: such a measure is shown as not available.
                .filter(|v| v.is_finite())
        })
        .collect();
    let ev = eval::evaluate(rules, &[eval::Case::single(design, solution)], None, false);
    (values, ev)
}

/// Solves every design at every speed and evaluates the rules at each point; the points are
/// in input order (designs, then speeds) whatever order the solves finish in. Two solves run
/// side by side when their estimated peak memories ([`solve::estimate`]) together fit in
/// `max_memory` (each alone was checked against it before the sweep), else one at a time: a
/// solve's serial parts (grid, preconditioner factors, window plans, the passage's
/// per-quantity loops) leave a core idle that the other solve's frequency sweep fills.
/// `progress` is called after each solve with (done, total).
///
/// # Errors
/// The first point, in input order, whose solve failed or gave a non-finite result (no point
/// after it is started once a failure is known).
pub fn sweep(
    designs: &[Design],
    speeds: &[f64],
    rules: &RuleSet,
    max_memory: u64,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<Sweep, (String, f64, SolveError)> {
    let tasks: Vec<Design> = designs
        .iter()
        .flat_map(|d| {
            speeds.iter().map(move |&v| {
                let mut at = d.clone();
                at.train.speed = v;
                at
            })
        })
        .collect();
    let index_of = |i: usize| i / speeds.len().max(1);
    let costs: Vec<f64> = tasks
        .iter()
        .map(|d| solve::estimate(d).peak_bytes)
        .collect();
    let point = |i: usize| -> Result<Point, (String, f64, SolveError)> {
        let at = &tasks[i];
        let v = at.train.speed;
        let s = solve::solve(at)
            .and_then(|s| solve::check_finite(&s).map(|()| s))
            .and_then(|s| metrics::check_finite(at, &s).map(|()| s))
            .map_err(|e| (at.name.clone(), v, e))?;
        let (si, ev) = judge(at, &s, rules);
        let failed = ev
            .of_design(0)
            .filter(|f| f.is_failure(&rules.rules[f.rule], false))
            .map(|f| rules.rules[f.rule].id.clone())
            .collect();
        Ok(Point {
            design: at.name.clone(),
            design_index: index_of(i),
            speed: v,
            shown_speed: Value::speed(v),
            metrics: metrics::METRICS
                .iter()
                .zip(&si)
                .map(|(m, x)| x.map(|x| Value::si(x, m.unit())))
                .collect(),
            metrics_si: si,
            verdict: ev.verdict(rules, 0),
            failed,
        })
    };
    let results = side_by_side(&costs, max_memory as f64, &point, progress);
    let mut points = Vec::with_capacity(results.len());
    for r in results {
        match r {
            Some(r) => points.push(r?),
            // Not started: a point before it failed, and that failure comes first.
            None => break,
        }
    }
    Ok(Sweep {
        rule_files: rules.files.clone(),
        metric_ids: metrics::METRICS.iter().map(|m| m.id()).collect(),
        points,
    })
}

/// Runs `task(i)` for every `i < costs.len()` on at most [`SIDE_BY_SIDE`] threads, starting a
/// task only when the costs of the running tasks and its own fit in `budget` (a task always
/// starts when nothing else runs), in index order; after a task fails no further task is
/// started. Returns each task's result by index (`None`: not started). `progress(done, total)`
/// is called on the caller's thread after each task.
fn side_by_side<T: Send, E: Send>(
    costs: &[f64],
    budget: f64,
    task: &(dyn Fn(usize) -> Result<T, E> + Sync),
    progress: &mut dyn FnMut(usize, usize),
) -> Vec<Option<Result<T, E>>> {
    use std::sync::{Condvar, Mutex, PoisonError, mpsc};
    struct State {
        next: usize,
        running: usize,
        in_use: f64,
        stop: bool,
    }
    let total = costs.len();
    let mut results: Vec<Option<Result<T, E>>> = (0..total).map(|_| None).collect();
    let state = Mutex::new(State {
        next: 0,
        running: 0,
        in_use: 0.0,
        stop: false,
    });
    let freed = Condvar::new();
    let (state, freed) = (&state, &freed);
    let (tx, rx) = mpsc::channel::<(usize, Result<T, E>)>();
    std::thread::scope(|scope| {
        let mut workers = 0;
        for _ in 0..SIDE_BY_SIDE.min(total) {
            let tx = tx.clone();
            let worker = move || {
                loop {
                    let i = {
                        let mut st = state.lock().unwrap_or_else(PoisonError::into_inner);
                        loop {
                            if st.stop || st.next == total {
                                return;
                            }
                            let i = st.next;
                            if st.running == 0 || st.in_use + costs[i] <= budget {
                                st.next += 1;
                                st.running += 1;
                                st.in_use += costs[i];
                                break i;
                            }
                            st = freed.wait(st).unwrap_or_else(PoisonError::into_inner);
                        }
                    };
                    let r = task(i);
                    {
                        let mut st = state.lock().unwrap_or_else(PoisonError::into_inner);
                        st.running -= 1;
                        st.in_use -= costs[i];
                        st.stop |= r.is_err();
                    }
                    freed.notify_all();
                    if tx.send((i, r)).is_err() {
                        return;
                    }
                }
            };
            if std::thread::Builder::new()
                .name("trackcheck-sweep".into())
                .spawn_scoped(scope, worker)
                .is_ok()
            {
                workers += 1;
            }
        }
        drop(tx);
        if workers == 0 {
            // No thread could be started: one task after the other on this thread.
            for (i, slot) in results.iter_mut().enumerate() {
                let r = task(i);
                let failed = r.is_err();
                *slot = Some(r);
                progress(i + 1, total);
                if failed {
                    break;
                }
            }
            return;
        }
        for (done, (i, r)) in rx.into_iter().enumerate() {
            results[i] = Some(r);
            progress(done + 1, total);
        }
    });
    results
}

/// Solves a sweep runs at once, at most (memory permitting): two keep both cores of a 2-core
/// machine busy through each other's serial parts (the sweep benchmark: 13.4 s → 11.8 s for
/// 39 solves, 2026-12-24).
const SIDE_BY_SIDE: usize = 2;

#[cfg(test)]
mod tests {
    use super::*;

    /// Side by side: every task runs once and its result lands at its index, whatever order
    /// they finish in; two run at once when both fit in the budget, never when they do not;
    /// after a failure no further task starts, and every task before it has run.
    #[test]
    fn side_by_side_keeps_order_budget_and_failures() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let run = |costs: &[f64], budget: f64, fail: Option<usize>| {
            let (now, most, started) = (
                AtomicUsize::new(0),
                AtomicUsize::new(0),
                AtomicUsize::new(0),
            );
            let task = |i: usize| -> Result<usize, usize> {
                started.fetch_add(1, Ordering::SeqCst);
                let k = now.fetch_add(1, Ordering::SeqCst) + 1;
                most.fetch_max(k, Ordering::SeqCst);
                // Later tasks finish sooner, so completions come out of order; a failing task
                // fails at once.
                let ms = if Some(i) == fail {
                    0
                } else {
                    2 * (8 - i as u64 % 8)
                };
                std::thread::sleep(std::time::Duration::from_millis(ms));
                now.fetch_sub(1, Ordering::SeqCst);
                if Some(i) == fail { Err(i) } else { Ok(i * i) }
            };
            let mut calls = Vec::new();
            let out = side_by_side(costs, budget, &task, &mut |done, total| {
                calls.push((done, total))
            });
            (out, most.into_inner(), started.into_inner(), calls)
        };
        let costs = [1.0; 8];
        let (out, most, started, calls) = run(&costs, 2.0, None);
        assert_eq!(started, 8);
        assert_eq!(most, 2, "two fit: two at once");
        assert_eq!(calls, (1..=8).map(|d| (d, 8)).collect::<Vec<_>>());
        for (i, r) in out.iter().enumerate() {
            assert_eq!(
                r.as_ref().map(|r| r.as_ref().ok().copied()),
                Some(Some(i * i))
            );
        }
        let (_, most, started, _) = run(&costs, 1.5, None);
        assert_eq!((most, started), (1, 8), "two do not fit: one at a time");
        // A task larger than the budget still runs, alone.
        let (out, most, _, _) = run(&[5.0, 1.0, 1.0], 2.0, None);
        assert!(out.iter().all(|r| matches!(r, Some(Ok(_)))));
        assert!(most <= 2);
        let (out, _, started, _) = run(&costs, 2.0, Some(3));
        assert!(
            out[..3].iter().all(|r| matches!(r, Some(Ok(_)))),
            "every task before the failure ran"
        );
        assert!(matches!(out[3], Some(Err(3))));
        assert!(
            started <= 5,
            "at most the one running beside it started after: {started}"
        );
        assert!(out[5..].iter().all(Option::is_none));
    }

    /// Ranges include both ends and lists keep their order; speeds are converted from km/h.
    #[test]
    fn speed_lists() {
        let v = parse_speeds("40:160:10").unwrap();
        assert_eq!(v.len(), 13);
        assert!((v[0] * 3.6 - 40.0).abs() < 1e-12 && (v[12] * 3.6 - 160.0).abs() < 1e-9);
        let l = parse_speeds("120, 80,100 km/h").unwrap();
        assert_eq!(
            l.iter().map(|x| (x * 3.6).round()).collect::<Vec<_>>(),
            vec![120.0, 80.0, 100.0]
        );
        assert!(parse_speeds("160:40:10").is_err());
        assert!(parse_speeds("40:160").is_err());
        assert!(parse_speeds("fast").is_err());
        assert!(parse_speeds("0").is_err());
    }
}
