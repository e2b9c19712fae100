//! `tune`: the range of one design parameter over which every rule passes, and the value that
//! minimises an objective metric within it.
//!
//! Method (documented in docs/user-guide.md):
//! 1. The design is solved at `samples` values spread over `[min, max]` (geometrically when
//!    `min > 0`, otherwise evenly), both ends included, and every rule is evaluated at each.
//! 2. **Assumption: each rule's utilisation is monotonic in the parameter** (or at least the
//!    set where all rules pass is one interval). Then the passing set is the interval between
//!    the first and the last passing sample, widened to the true bounds: each bound lies
//!    between a failing sample and its passing neighbour, and is found by bisection on the
//!    pass/fail state of the rules (equivalently the sign of `u − 1` of the rule that fails
//!    there, `u` its utilisation), in the same geometric/even spacing, until the bracket is
//!    narrower than `tolerance` (relative). The reported bound is the bracket's passing end:
//!    a value that was solved and passes; the failing end is reported too. If the passing
//!    samples are not contiguous the assumption is broken: the report says so and uses the
//!    run that holds the best objective.
//! 3. The objective (a metric id, default: the worst utilisation over the rules) is minimised
//!    over every passing value solved (samples and bisection points), then refined by a
//!    golden-section search between the best value's neighbours (assumes the objective is
//!    unimodal there).

use serde::Serialize;

use super::judge;
use crate::metrics;
use crate::model::Design;
use crate::rules::RuleSet;
use crate::rules::eval::Verdict;
use crate::solve::{self, SolveError};
use crate::units::{self, Dim};

/// A design parameter `tune` can vary.
pub struct Param {
    /// The dotted design-file key (docs/input-reference.md).
    pub key: &'static str,
    /// Other accepted spellings.
    pub aliases: &'static [&'static str],
    /// Dimension of its value.
    pub dim: Dim,
    /// SI unit symbol for reports.
    pub unit: &'static str,
    /// Reads the value (None: the design has no such part).
    pub get: fn(&Design) -> Option<f64>,
    /// Writes the value; false when the design has no such part.
    pub set: fn(&mut Design, f64) -> bool,
}

/// The parameters `tune` can vary.
pub static PARAMS: &[Param] = &[
    Param {
        key: "support.stiffness",
        aliases: &["slab-support.stiffness", "slab_support.stiffness"],
        dim: Dim::STIFFNESS,
        unit: "N/m",
        get: |d| d.support.as_ref().map(|s| s.stiffness),
        set: |d, v| d.support.as_mut().map(|s| s.stiffness = v).is_some(),
    },
    Param {
        key: "support.loss-factor",
        aliases: &["slab-support.loss-factor"],
        dim: Dim::NONE,
        unit: "",
        get: |d| d.support.as_ref().map(|s| s.loss_factor),
        set: |d, v| d.support.as_mut().map(|s| s.loss_factor = v).is_some(),
    },
    Param {
        key: "fastener.stiffness",
        aliases: &[],
        dim: Dim::STIFFNESS,
        unit: "N/m",
        get: |d| Some(d.fastener.stiffness),
        set: |d, v| {
            d.fastener.stiffness = v;
            true
        },
    },
    Param {
        key: "fastener.loss-factor",
        aliases: &[],
        dim: Dim::NONE,
        unit: "",
        get: |d| Some(d.fastener.loss_factor),
        set: |d, v| {
            d.fastener.loss_factor = v;
            true
        },
    },
    Param {
        key: "slab.mass-per-length",
        aliases: &[],
        dim: Dim::MASS_PER_LENGTH,
        unit: "kg/m",
        get: |d| d.slab.as_ref().map(|s| s.beam.mass_per_length),
        set: |d, v| {
            d.slab
                .as_mut()
                .map(|s| s.beam.mass_per_length = v)
                .is_some()
        },
    },
    Param {
        key: "girder.bearing.stiffness",
        aliases: &[],
        dim: Dim::STIFFNESS,
        unit: "N/m",
        get: |d| d.girder.as_ref().map(|g| g.bearing.stiffness),
        set: |d, v| d.girder.as_mut().map(|g| g.bearing.stiffness = v).is_some(),
    },
    Param {
        key: "train.speed",
        aliases: &[],
        dim: Dim::SPEED,
        unit: "m/s",
        get: |d| Some(d.train.speed),
        set: |d, v| {
            d.train.speed = v;
            true
        },
    },
];

/// The parameter with this key (or alias).
pub fn find_param(key: &str) -> Option<&'static Param> {
    PARAMS
        .iter()
        .find(|p| p.key == key || p.aliases.contains(&key))
}

/// Parses one value of the parameter `p`: a number (SI) or a quantity with a unit
/// (`5 MN/m`), of the parameter's dimension and finite. `tune --vary`, `Design.replace` in
/// Python and the study grids read their values with it.
///
/// # Errors
/// What is wrong with the text, quoting it.
pub fn parse_value(p: &Param, text: &str) -> Result<f64, String> {
    let s = text.trim();
    let (v, d) = units::parse_quantity_any(s).map_err(|e| format!("`{s}`: {e}"))?;
    if d != p.dim && !(d == Dim::NONE && s.parse::<f64>().is_ok()) {
        return Err(format!("`{s}` is {d}, but `{}` is in {}", p.key, p.dim));
    }
    if !v.is_finite() {
        return Err(format!("`{s}` is not finite"));
    }
    Ok(v)
}

/// Parses `KEY=MIN:MAX` (values with or without units: `support.stiffness=5 MN/m:100 MN/m`).
pub fn parse_vary(text: &str) -> Result<(&'static Param, f64, f64), String> {
    let Some((key, range)) = text.split_once('=') else {
        return Err(format!(
            "`{text}`: expected KEY=MIN:MAX, for example support.stiffness=5e6:1e8"
        ));
    };
    let key = key.trim();
    let Some(p) = find_param(key) else {
        let keys: Vec<&str> = PARAMS.iter().map(|p| p.key).collect();
        return Err(format!(
            "`{key}` cannot be varied; parameters: {}",
            keys.join(", ")
        ));
    };
    let Some((a, b)) = range.split_once(':') else {
        return Err(format!("`{range}`: expected MIN:MAX"));
    };
    let value = |s: &str| parse_value(p, s);
    let (lo, hi) = (value(a)?, value(b)?);
    if hi <= lo {
        return Err(format!("`{range}`: MAX must be above MIN"));
    }
    Ok((p, lo, hi))
}

/// Settings of a tune.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Initial samples over the range (≥ 2).
    pub samples: usize,
    /// Relative width at which bisection stops.
    pub tolerance: f64,
    /// Whether to refine the objective's minimum by a golden-section search.
    pub refine: bool,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            samples: 7,
            tolerance: 0.01,
            refine: true,
        }
    }
}

/// One solved value of the parameter.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Sample {
    /// The parameter's value, SI.
    pub value: f64,
    /// Whether every deny rule passes.
    pub passes: bool,
    /// Utilisation of each rule (rule order; None: not judged or not defined).
    pub utilisation: Vec<Option<f64>>,
    /// Ids of failing rules.
    pub failed: Vec<String>,
    /// Objective value (SI of the metric, or the worst utilisation).
    pub objective: Option<f64>,
    /// How this value was chosen: `sample`, `bisection` or `golden-section`.
    pub stage: &'static str,
}

/// One bound of the passing range.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Bound {
    /// The passing end of the final bracket, SI.
    pub passing: f64,
    /// The failing end, SI (None: the range's end passes, the bound is the range's end).
    pub failing: Option<f64>,
    /// Rules that fail at the failing end.
    pub limited_by: Vec<String>,
}

/// The result of a tune.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Tune {
    /// Parameter key.
    pub key: &'static str,
    /// Its SI unit.
    pub unit: &'static str,
    /// Rule ids, in the order of [`Sample::utilisation`].
    pub rules: Vec<String>,
    /// The objective: a metric id or `worst-utilisation`.
    pub objective: String,
    /// Lower and upper bound of the passing range (None: no sampled value passes).
    pub range: Option<(Bound, Bound)>,
    /// The value of least objective within the range, and that objective.
    pub best: Option<(f64, f64)>,
    /// Whether the passing samples were not contiguous (the monotonicity assumption fails).
    pub non_monotonic: bool,
    /// Every solved value, sorted by value.
    pub samples: Vec<Sample>,
}

/// Why a tune could not run.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// The design has no such part (for example `support.stiffness` of a direct-fixation track).
    #[error("the design has no `{0}` (no such part for this track kind)")]
    NoSuchPart(&'static str),
    /// The objective is not a registered metric.
    #[error("unknown objective metric `{0}`")]
    UnknownObjective(String),
    /// A solve failed.
    #[error("solving at {key} = {value} failed: {source}")]
    Solve {
        /// Parameter key.
        key: &'static str,
        /// Value.
        value: f64,
        /// The solver's error.
        source: SolveError,
    },
}

struct Runner<'a> {
    design: &'a Design,
    param: &'static Param,
    rules: &'a RuleSet,
    objective: Option<&'static dyn metrics::Metric>,
    samples: Vec<Sample>,
    progress: &'a mut dyn FnMut(&Sample),
}

impl Runner<'_> {
    fn eval(&mut self, value: f64, stage: &'static str) -> Result<Sample, TuneError> {
        if let Some(s) = self.samples.iter().find(|s| s.value == value) {
            return Ok(s.clone());
        }
        let mut d = self.design.clone();
        (self.param.set)(&mut d, value);
        let (values, ev) = solve::solve(&d)
            .and_then(|s| solve::check_finite(&s).map(|()| s))
            .and_then(|s| judge(&d, &s, self.rules))
            .map_err(|source| TuneError::Solve {
                key: self.param.key,
                value,
                source,
            })?;
        let utilisation: Vec<Option<f64>> = (0..self.rules.rules.len())
            .map(|r| ev.get(0, r).and_then(|f| f.utilisation))
            .collect();
        let objective = match self.objective {
            Some(m) => metrics::position(m.id()).and_then(|i| values[i]),
            None => ev.worst_utilisation(0).map(|w| w.0),
        };
        let s = Sample {
            value,
            passes: ev.verdict(self.rules, 0) != Verdict::Fail,
            failed: ev
                .of_design(0)
                .filter(|f| f.is_failure(&self.rules.rules[f.rule], false))
                .map(|f| self.rules.rules[f.rule].id.clone())
                .collect(),
            utilisation,
            objective,
            stage,
        };
        (self.progress)(&s);
        self.samples.push(s.clone());
        Ok(s)
    }
}

/// Point between `a` and `b` at fraction `t` in the spacing of the search (geometric when both
/// are positive).
fn between(a: f64, b: f64, t: f64, geometric: bool) -> f64 {
    if geometric {
        a * (b / a).powf(t)
    } else {
        a + (b - a) * t
    }
}

/// Runs a tune of `param` over `[lo, hi]` (SI).
#[allow(clippy::too_many_arguments)]
pub fn tune(
    design: &Design,
    param: &'static Param,
    lo: f64,
    hi: f64,
    rules: &RuleSet,
    objective: Option<&str>,
    settings: Settings,
    progress: &mut dyn FnMut(&Sample),
) -> Result<Tune, TuneError> {
    if (param.get)(design).is_none() {
        return Err(TuneError::NoSuchPart(param.key));
    }
    let objective_metric = match objective {
        Some(id) => {
            Some(metrics::find(id).ok_or_else(|| TuneError::UnknownObjective(id.to_string()))?)
        }
        None => None,
    };
    let geometric = lo > 0.0;
    let mut r = Runner {
        design,
        param,
        rules,
        objective: objective_metric,
        samples: Vec::new(),
        progress,
    };
    let n = settings.samples.max(2);
    let grid: Vec<f64> = (0..n)
        .map(|i| {
            if i == n - 1 {
                hi
            } else {
                between(lo, hi, i as f64 / (n - 1) as f64, geometric)
            }
        })
        .collect();
    let mut states = Vec::new();
    for &x in &grid {
        states.push(r.eval(x, "sample")?);
    }
    // Runs of passing samples.
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (i, s) in states.iter().enumerate() {
        if s.passes {
            match runs.last_mut() {
                Some(run) if run.1 + 1 == i => run.1 = i,
                _ => runs.push((i, i)),
            }
        }
    }
    let non_monotonic = runs.len() > 1;
    let score = |s: &Sample| s.objective.unwrap_or(f64::INFINITY);
    let Some(&(i0, i1)) = runs.iter().min_by(|a, b| {
        let best = |run: &(usize, usize)| {
            states[run.0..=run.1]
                .iter()
                .map(score)
                .fold(f64::INFINITY, f64::min)
        };
        best(a).total_cmp(&best(b))
    }) else {
        return Ok(finish(
            r,
            param,
            rules,
            objective,
            None,
            None,
            non_monotonic,
        ));
    };
    let width_ok = |a: f64, b: f64| (b - a).abs() <= settings.tolerance * a.abs().max(b.abs());
    let bisect = |r: &mut Runner<'_>, mut pass: f64, mut fail: f64| -> Result<Bound, TuneError> {
        let mut limited_by = Vec::new();
        while !width_ok(pass, fail) {
            let (a, b) = if pass < fail {
                (pass, fail)
            } else {
                (fail, pass)
            };
            let mid = between(a, b, 0.5, geometric);
            if mid <= a || mid >= b {
                // The bracket is as narrow as floating point allows.
                break;
            }
            let s = r.eval(mid, "bisection")?;
            if s.passes {
                pass = mid;
            } else {
                fail = mid;
                limited_by = s.failed.clone();
            }
        }
        if limited_by.is_empty() {
            limited_by = r
                .samples
                .iter()
                .find(|s| s.value == fail)
                .map(|s| s.failed.clone())
                .unwrap_or_default();
        }
        Ok(Bound {
            passing: pass,
            failing: Some(fail),
            limited_by,
        })
    };
    let lower = if i0 == 0 {
        Bound {
            passing: grid[0],
            failing: None,
            limited_by: Vec::new(),
        }
    } else {
        bisect(&mut r, grid[i0], grid[i0 - 1])?
    };
    let upper = if i1 == n - 1 {
        Bound {
            passing: grid[n - 1],
            failing: None,
            limited_by: Vec::new(),
        }
    } else {
        bisect(&mut r, grid[i1], grid[i1 + 1])?
    };
    // Objective: best passing value solved within the range, then golden section between its
    // neighbours (solved values within the range).
    let (a_lim, b_lim) = (lower.passing, upper.passing);
    let inside = |s: &Sample| s.passes && s.value >= a_lim && s.value <= b_lim;
    let mut pts: Vec<(f64, f64)> = r
        .samples
        .iter()
        .filter(|s| inside(s))
        .map(|s| (s.value, score(s)))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let k = (0..pts.len())
        .min_by(|&i, &j| pts[i].1.total_cmp(&pts[j].1))
        .expect("a passing sample");
    let (a, b) = (
        pts[k.saturating_sub(1)].0,
        pts[(k + 1).min(pts.len() - 1)].0,
    );
    if settings.refine && pts[k].1.is_finite() && a < b {
        // Golden-section search in the search's spacing: t ∈ [0, 1] maps to [a, b].
        let g = (5f64.sqrt() - 1.0) / 2.0;
        let (a0, b0) = (a, b);
        let (mut ta, mut tb) = (0.0, 1.0);
        let mut t1 = tb - g * (tb - ta);
        let mut t2 = ta + g * (tb - ta);
        let f = |r: &mut Runner<'_>, t: f64| -> Result<f64, TuneError> {
            let s = r.eval(between(a0, b0, t, geometric), "golden-section")?;
            Ok(if s.passes { score(&s) } else { f64::INFINITY })
        };
        let mut f1 = f(&mut r, t1)?;
        let mut f2 = f(&mut r, t2)?;
        // At most 160 steps: 0.618^160 ≈ 1e-33, past what a double resolves in [0, 1].
        let mut steps = 0;
        while steps < 160
            && !width_ok(
                between(a0, b0, ta, geometric),
                between(a0, b0, tb, geometric),
            )
        {
            steps += 1;
            if f1 <= f2 {
                tb = t2;
                t2 = t1;
                f2 = f1;
                t1 = tb - g * (tb - ta);
                f1 = f(&mut r, t1)?;
            } else {
                ta = t1;
                t1 = t2;
                f1 = f2;
                t2 = ta + g * (tb - ta);
                f2 = f(&mut r, t2)?;
            }
        }
    }
    let best = r
        .samples
        .iter()
        .filter(|s| inside(s))
        .filter_map(|s| s.objective.map(|o| (s.value, o)))
        .min_by(|x, y| x.1.total_cmp(&y.1).then(x.0.total_cmp(&y.0)));
    Ok(finish(
        r,
        param,
        rules,
        objective,
        Some((lower, upper)),
        best,
        non_monotonic,
    ))
}

fn finish(
    r: Runner<'_>,
    param: &'static Param,
    rules: &RuleSet,
    objective: Option<&str>,
    range: Option<(Bound, Bound)>,
    best: Option<(f64, f64)>,
    non_monotonic: bool,
) -> Tune {
    let mut samples = r.samples;
    samples.sort_by(|a, b| a.value.total_cmp(&b.value));
    Tune {
        key: param.key,
        unit: param.unit,
        rules: rules.rules.iter().map(|r| r.id.clone()).collect(),
        objective: objective.unwrap_or("worst-utilisation").to_string(),
        range,
        best,
        non_monotonic,
        samples,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `KEY=MIN:MAX` accepts units and aliases and rejects wrong dimensions and empty ranges.
    #[test]
    fn parse_vary_values() {
        let (p, lo, hi) = parse_vary("slab-support.stiffness=5 MN/m:1e8").unwrap();
        assert_eq!(p.key, "support.stiffness");
        assert_eq!((lo, hi), (5e6, 1e8));
        assert!(parse_vary("support.stiffness=5 km/h:1e8").is_err());
        assert!(parse_vary("support.stiffness=1e8:1e7").is_err());
        assert!(parse_vary("rail.colour=1:2").is_err());
        assert!(parse_vary("support.stiffness").is_err());
        let (p, lo, _) = parse_vary("train.speed=40 km/h:160 km/h").unwrap();
        assert_eq!(p.key, "train.speed");
        assert!((lo - 40.0 / 3.6).abs() < 1e-12);
    }

    /// Geometric spacing: the midpoint of 1e6 and 1e8 is 1e7.
    #[test]
    fn geometric_midpoint() {
        assert!((between(1e6, 1e8, 0.5, true) - 1e7).abs() < 1e-3);
        assert_eq!(between(0.0, 2.0, 0.5, false), 1.0);
    }
}
