//! Parameter studies: speed sweeps ([`sweep`]) and the passing range of one design parameter
//! ([`tune`]).
//!
//! Both solve a design many times with one value changed on the validated [`Design`] (SI), then
//! measure every metric and evaluate the rules at each point. Each solve runs its frequency
//! sweep on every core (rayon); a speed sweep also runs two solves side by side when their
//! estimated memories together fit in the limit and in 512 MiB, which fills the cores through each solve's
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
        // Counted in f64: a tiny step gives a huge count, not an overflow.
        let steps = ((b - a) / step + 1e-9).floor();
        if steps.is_nan() || steps > 1000.0 {
            return Err(format!(
                "`{text}` gives {} speeds; at most 1001 are allowed",
                crate::fmt::significant(steps + 1.0, 3)
            ));
        }
        (0..=steps as usize).map(|i| a + i as f64 * step).collect()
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

/// Judges one design's solution: every metric measured once, the rules evaluated on those
/// values. Returns the values (SI, `None` where a metric is not available) and the evaluation.
///
/// # Errors
/// [`SolveError::NonFiniteResult`] naming the first metric (in registry order) measured as a
/// NaN or an infinity: the finite-number boundary ([`metrics::first_non_finite_measured`]) on
/// the same measurements.
pub fn judge(
    design: &Design,
    solution: &Solution,
    rules: &RuleSet,
) -> Result<(Vec<Option<f64>>, eval::Evaluation), SolveError> {
    let solutions = std::slice::from_ref(solution);
    let samples = metrics::Measured::metrics_of(design, solutions);
    if let Some((m, _)) = metrics::first_non_finite_measured(design, solutions, &samples) {
        return Err(SolveError::NonFiniteResult { what: m.title() });
    }
    let values = samples
        .iter()
        .map(|s| s.as_ref().ok().map(|v| v[0].value))
        .collect();
    let case = eval::Case::single(design, solution);
    let ev = eval::evaluate_measured(rules, &[case], &[&samples], None, false);
    Ok((values, ev))
}

/// Solves every design at every speed and evaluates the rules at each point; the points are
/// in input order (designs, then speeds) whatever order the solves finish in. Two solves run
/// side by side when their estimated peak memories ([`solve::estimate`]) together fit in
/// `max_memory` and in 512 MiB, else one at a time (checking each point alone against
/// `max_memory` before the sweep is the caller's: the CLI does, `sweep_budget`): a solve's serial parts (grid, preconditioner factors, window plans, the passage's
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
        let (si, ev) = solve::solve(at)
            .and_then(|s| solve::check_finite(&s).map(|()| s))
            .and_then(|s| judge(at, &s, rules))
            .map_err(|e| (at.name.clone(), v, e))?;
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
    let results = solve::side::run(
        &costs,
        max_memory as f64,
        solve::side::OnFailure::Stop,
        &point,
        &mut |e| {
            if let solve::side::Progress::Finished { done, total, .. } = e {
                progress(done, total);
            }
        },
    );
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

#[cfg(test)]
mod tests {
    use super::*;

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
