//! Evaluating rules on solved designs.
//!
//! [`evaluate`] measures every metric a rule needs once per design and realisation, takes the
//! rule's statistic over the realisations ([`crate::metrics::stats`]: `max`, `mean`, `sd`,
//! `mean+k·sd`, a quantile; a deterministic irregularity has one value, judged as it is),
//! compares it with the rule's limit and returns one [`Finding`] per (design, rule). Compliance results are data,
//! never `Err`: a rule that cannot be judged for a design (its conditions do not match, the
//! metric does not exist for that track, the design gives no clip force, there is no baseline)
//! is a `skipped` finding with the reason.
//!
//! Utilisation is demand over capacity: `measured/limit` for an upper limit and
//! `limit/measured` for a lower limit, defined only when both are positive and the metric's
//! unit is on a ratio scale (not dB). A passing rule whose utilisation reaches its `warn-at`
//! threshold is a warning. The margin is the distance to the limit in the metric's unit,
//! positive when the rule holds.
//!
//! A relative rule (`limit: {reduction: 10 %}`) compares the design with the baseline: it holds
//! when `measured ≤ (1 − r)·baseline`, so it is evaluated as an upper limit of `(1 − r)·baseline`
//! and its utilisation is `measured/((1 − r)·baseline)`.
//!
//! The baseline is a reference, not a candidate: a relative rule is not evaluated on it (its
//! finding is [`Status::Reference`]), since its reduction against itself is 0 % by definition
//! and the target is a requirement on the designs to be built. It is judged on the absolute
//! rules like any design, for information: [`Evaluation::gate`] and [`Evaluation::ranking`]
//! leave it out unless asked to judge it.
//!
//! An insertion-loss rule (`limit: {insertion-loss: 10 dB, quantity: …, bands: …}`) needs the
//! baseline's *band levels*, not a scalar: it takes the one-third-octave band levels of the
//! quantity for the design and for the baseline case (both solutions are in `cases`),
//! `IL_b = L_b(baseline) − L_b(design)` ([`crate::metrics::insertion`]), and judges the worst
//! band of its range, the smallest IL. The measured value is that IL with its band; the margin
//! is `IL − required` (dB). Its utilisation is taken on the amplitude scale, like a reduction
//! rule's: the requirement allows the design at most `10^(−required/20)` of the baseline's band
//! amplitude, and the design has `10^(−IL/20)` of it, so `u = 10^((required − IL)/20)` for the
//! worst band (1 at the limit, above 1 when it fails; 2 means twice the allowed amplitude). A
//! range reaching above the solver's frequency limit, of either design, is skipped with the
//! reason, as is a design (or baseline) without that quantity (rigid ground). Over the
//! realisations of a random irregularity a design's band level is the level of the mean band
//! energy (the expected exposure), not a statistic of levels: the rule's `statistic` does not
//! apply to it.

use serde::Serialize;

use super::{Comparison, Limit, Rule, RuleSet, Severity};
use crate::fmt;
use crate::metrics::insertion;
use crate::metrics::stats::{self, OverRealisations};
use crate::metrics::{self, Location, Measurement};
use crate::model::Design;
use crate::solve::Solution;

/// Outcome of one rule for one design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// The rule holds with utilisation below its warning threshold.
    Pass,
    /// The rule could not be judged (see the finding's reason).
    Skipped,
    /// The design is the reference of this relative rule: the rule compares the other designs
    /// with it and is not evaluated on it.
    Reference,
    /// The rule holds but its utilisation is at or above `warn-at`.
    Near,
    /// The rule is violated.
    Fail,
}

impl Status {
    /// Lower-case name for reports.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Pass => "pass",
            Status::Skipped => "skipped",
            Status::Reference => "reference",
            Status::Near => "near limit",
            Status::Fail => "fail",
        }
    }
}

/// How a relative rule's design compares with the baseline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reduction {
    /// The baseline design's value of the metric, SI.
    pub baseline_value: f64,
    /// Achieved reduction `1 − measured/baseline` (fraction; negative if worse).
    pub achieved: f64,
    /// Required reduction (fraction).
    pub required: f64,
}

/// How an insertion-loss rule's design compares with the baseline.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InsertionLoss {
    /// The smallest insertion loss over the rule's bands, dB.
    pub worst_db: f64,
    /// Nominal centre of the band where it occurs, Hz.
    pub worst_band_hz: f64,
    /// Number of bands of the range that were judged (both designs have energy in them).
    pub bands: usize,
}

/// One rule evaluated for one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    /// Index of the rule in the rule set.
    pub rule: usize,
    /// Index of the design (input order).
    pub design: usize,
    /// Outcome.
    pub status: Status,
    /// The metric's value (SI), if measured.
    pub measured: Option<Measurement>,
    /// The limit the value is compared with, SI (for a relative rule: `(1 − r)·baseline`).
    pub limit: Option<f64>,
    /// Utilisation, when defined (see the module docs).
    pub utilisation: Option<f64>,
    /// `limit − measured` for upper limits, `measured − limit` for lower limits, SI.
    pub margin: Option<f64>,
    /// For relative rules, the comparison with the baseline.
    pub reduction: Option<Reduction>,
    /// For insertion-loss rules, the worst band.
    pub insertion_loss: Option<InsertionLoss>,
    /// Why the rule was skipped, or why the design is its reference.
    pub reason: Option<String>,
    /// Over the realisations of a random irregularity: the statistic judged (`measured` is its
    /// value) and every realisation's value. `None` for a deterministic irregularity (one
    /// value) and for insertion-loss rules.
    pub realisations: Option<OverRealisations>,
}

impl Finding {
    /// Whether this finding fails its design under the given warning policy.
    pub fn is_failure(&self, rule: &Rule, deny_warnings: bool) -> bool {
        match self.status {
            Status::Fail => rule.severity == Severity::Deny || deny_warnings,
            Status::Near => deny_warnings,
            _ => false,
        }
    }
    /// Whether this finding is a warning (not a failure) under the given policy.
    pub fn is_warning(&self, rule: &Rule, deny_warnings: bool) -> bool {
        !deny_warnings
            && (self.status == Status::Near
                || (self.status == Status::Fail && rule.severity == Severity::Warn))
    }
}

/// A design's overall verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Verdict {
    /// Every applicable rule holds with utilisation below its warning thresholds.
    Pass,
    /// No deny rule fails, but a warn rule fails or a rule is near its limit.
    PassWithWarnings,
    /// A deny rule fails (or, under `--deny-warnings`, any warning).
    Fail,
}

impl Verdict {
    /// Upper-case label for tables.
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::PassWithWarnings => "PASS (warnings)",
            Verdict::Fail => "FAIL",
        }
    }
}

/// What an evaluation decides for the process: the worst verdict over the designs, under the
/// warning policy of the evaluation. The pipeline exits with [`Gate::exit_code`] and passes it
/// to the report, which states it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Gate {
    /// The worst verdict of any design (`Pass` when there are none).
    pub verdict: Verdict,
    /// Whether warnings counted as failures (`--deny-warnings`).
    pub deny_warnings: bool,
}

impl Gate {
    /// Whether a design fails.
    pub fn failed(self) -> bool {
        self.verdict == Verdict::Fail
    }

    /// Process exit code: 0 when no design fails, 1 when one does.
    pub fn exit_code(self) -> u8 {
        u8::from(self.failed())
    }
}

/// A solved design to evaluate.
#[derive(Debug, Clone, Copy)]
pub struct Case<'a> {
    /// The design.
    pub design: &'a Design,
    /// The solutions of its irregularity cases, never empty: every realisation of a spectrum
    /// or profile in order (the design's own irregularity first), or the one solution of a
    /// deterministic irregularity.
    pub solutions: &'a [Solution],
}

impl<'a> Case<'a> {
    /// A design with one solution (a deterministic irregularity).
    pub fn single(design: &'a Design, solution: &'a Solution) -> Case<'a> {
        Case {
            design,
            solutions: std::slice::from_ref(solution),
        }
    }

    /// The solution of the design's own irregularity (the first realisation).
    pub fn solution(&self) -> &'a Solution {
        &self.solutions[0]
    }
}

/// Every finding of a rule set on a list of designs.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// Index of the baseline design, if relative rules could be evaluated.
    pub baseline: Option<usize>,
    /// Findings, by design (input order) then rule (file order).
    pub findings: Vec<Finding>,
    /// Whether warnings count as failures.
    pub deny_warnings: bool,
}

impl Evaluation {
    /// The findings of one design, in rule order.
    pub fn of_design(&self, design: usize) -> impl Iterator<Item = &Finding> {
        self.findings.iter().filter(move |f| f.design == design)
    }

    /// The finding of one rule for one design.
    pub fn get(&self, design: usize, rule: usize) -> Option<&Finding> {
        self.findings
            .iter()
            .find(|f| f.design == design && f.rule == rule)
    }

    /// A design's verdict.
    pub fn verdict(&self, rules: &RuleSet, design: usize) -> Verdict {
        let mut v = Verdict::Pass;
        for f in self.of_design(design) {
            let r = &rules.rules[f.rule];
            if f.is_failure(r, self.deny_warnings) {
                return Verdict::Fail;
            }
            if f.is_warning(r, self.deny_warnings) {
                v = Verdict::PassWithWarnings;
            }
        }
        v
    }

    /// The candidates among the first `designs` designs: every design but the baseline, which
    /// is a reference.
    pub fn candidates(&self, designs: usize) -> impl Iterator<Item = usize> + '_ {
        (0..designs).filter(move |&d| Some(d) != self.baseline)
    }

    /// The gate over the first `designs` designs: the worst verdict of the candidates, and of
    /// the baseline too when `judge_baseline` (`--judge-baseline`).
    pub fn gate(&self, rules: &RuleSet, designs: usize, judge_baseline: bool) -> Gate {
        Gate {
            verdict: (0..designs)
                .filter(|&d| judge_baseline || Some(d) != self.baseline)
                .map(|d| self.verdict(rules, d))
                .max()
                .unwrap_or(Verdict::Pass),
            deny_warnings: self.deny_warnings,
        }
    }

    /// The largest utilisation of a design over the rules that were judged: `(value, rule)`.
    pub fn worst_utilisation(&self, design: usize) -> Option<(f64, usize)> {
        self.of_design(design)
            .filter_map(|f| f.utilisation.map(|u| (u, f.rule)))
            .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)))
    }

    /// Number of findings of a design that fail it.
    pub fn failures(&self, rules: &RuleSet, design: usize) -> usize {
        self.of_design(design)
            .filter(|f| f.is_failure(&rules.rules[f.rule], self.deny_warnings))
            .count()
    }

    /// The candidates' indices (every design but the baseline), best first: by verdict (pass,
    /// pass with warnings, fail), then by the number of failing rules, then by worst
    /// utilisation (lower first; none last), then input order.
    pub fn ranking(&self, rules: &RuleSet, designs: usize) -> Vec<usize> {
        let mut order: Vec<usize> = self.candidates(designs).collect();
        order.sort_by(|&a, &b| {
            let key = |d| (self.verdict(rules, d), self.failures(rules, d));
            key(a).cmp(&key(b)).then_with(|| {
                let ua = self
                    .worst_utilisation(a)
                    .map(|u| u.0)
                    .unwrap_or(f64::INFINITY);
                let ub = self
                    .worst_utilisation(b)
                    .map(|u| u.0)
                    .unwrap_or(f64::INFINITY);
                ua.total_cmp(&ub)
            })
        });
        order
    }
}

/// Evaluates every rule on every case. `baseline` is the index of the baseline case (relative
/// rules are skipped when it is `None`).
pub fn evaluate(
    rules: &RuleSet,
    cases: &[Case<'_>],
    baseline: Option<usize>,
    deny_warnings: bool,
) -> Evaluation {
    // Measure each metric the rules name once per design and realisation.
    let measured: Vec<Vec<Option<Sample>>> = cases
        .iter()
        .map(|c| {
            metrics::METRICS
                .iter()
                .map(|m| {
                    rules.rules.iter().any(|r| r.metric == m.id()).then(|| {
                        c.solutions
                            .iter()
                            .map(|s| m.measure(c.design, s))
                            .collect::<Result<Vec<_>, _>>()
                    })
                })
                .collect()
        })
        .collect();
    let measured: Vec<Vec<Option<&Sample>>> = measured
        .iter()
        .map(|m| m.iter().map(Option::as_ref).collect())
        .collect();
    evaluate_samples(rules, cases, &measured, baseline, deny_warnings)
}

/// The values of one metric on each realisation of a design, or why it has none.
pub type Sample = Result<Vec<Measurement>, metrics::Unavailable>;

/// [`evaluate`] on metrics already measured: `measured[d][m]` is entry `m` of
/// [`metrics::METRICS`] on the realisations of case `d` (what [`metrics::Measured`] holds), so
/// that a caller which measures every metric anyway (a sweep point, a tuning step) does not
/// measure them twice.
pub fn evaluate_measured(
    rules: &RuleSet,
    cases: &[Case<'_>],
    measured: &[&[Sample]],
    baseline: Option<usize>,
    deny_warnings: bool,
) -> Evaluation {
    let measured: Vec<Vec<Option<&Sample>>> = measured
        .iter()
        .map(|m| m.iter().map(Some).collect())
        .collect();
    evaluate_samples(rules, cases, &measured, baseline, deny_warnings)
}

/// The rules judged on the samples `measured[d][m]` (`None` for a metric no rule names).
fn evaluate_samples(
    rules: &RuleSet,
    cases: &[Case<'_>],
    measured: &[Vec<Option<&Sample>>],
    baseline: Option<usize>,
    deny_warnings: bool,
) -> Evaluation {
    let metric_index = |id: &str| metrics::position(id).unwrap();
    // The rule's statistic of a sample: the value judged, with the realisations' values.
    let judged = |rule: &Rule, sample: &Sample| -> Result<Judged, String> {
        let sample = sample
            .as_ref()
            .map_err(|metrics::Unavailable(why)| why.to_string())?;
        stats::over_realisations(rule.statistic.statistic, sample).map_err(|e| e.to_string())
    };

    let mut findings = Vec::new();
    for (d, case) in cases.iter().enumerate() {
        for (ri, rule) in rules.rules.iter().enumerate() {
            if rule.is_relative() && baseline == Some(d) {
                findings.push(reference(ri, d));
                continue;
            }
            if let Limit::InsertionLoss { .. } = rule.limit {
                findings.push(judge_insertion_loss(rule, ri, d, cases, baseline));
                continue;
            }
            let mi = metric_index(rule.metric);
            let base = baseline
                .and_then(|b| measured[b][mi])
                .and_then(|s| judged(rule, s).ok())
                .map(|(m, _)| m);
            let m = judged(rule, measured[d][mi].expect("measured above"));
            findings.push(judge(rule, ri, d, case.design, m, baseline, base));
        }
    }
    Evaluation {
        baseline,
        findings,
        deny_warnings,
    }
}

/// A value judged: the statistic's measurement, and the realisations' values when there are
/// several.
type Judged = (Measurement, Option<OverRealisations>);

fn skipped(rule: usize, design: usize, reason: impl Into<String>) -> Finding {
    Finding {
        rule,
        design,
        status: Status::Skipped,
        measured: None,
        limit: None,
        utilisation: None,
        margin: None,
        reduction: None,
        insertion_loss: None,
        reason: Some(reason.into()),
        realisations: None,
    }
}

/// The finding of a relative rule for its reference design.
fn reference(rule: usize, design: usize) -> Finding {
    Finding {
        status: Status::Reference,
        reason: Some(
            "reference design: the rule compares the other designs with it (against itself \
             its reduction is 0 % and its insertion loss 0 dB by definition)"
                .into(),
        ),
        ..skipped(rule, design, "")
    }
}

/// Status from whether the rule holds and its utilisation.
fn status(holds: bool, utilisation: Option<f64>, warn_at: Option<f64>) -> Status {
    if !holds {
        Status::Fail
    } else if let (Some(u), Some(w)) = (utilisation, warn_at)
        && u >= w
    {
        Status::Near
    } else {
        Status::Pass
    }
}

/// Judges an insertion-loss rule for design `d` against the baseline case (module docs).
fn judge_insertion_loss(
    rule: &Rule,
    ri: usize,
    d: usize,
    cases: &[Case<'_>],
    baseline: Option<usize>,
) -> Finding {
    let Limit::InsertionLoss {
        quantity,
        min_db,
        from_hz,
        to_hz,
    } = rule.limit
    else {
        unreachable!("called for insertion-loss rules only")
    };
    let il = match insertion_losses(rule, quantity, d, cases, baseline) {
        Ok(x) => x,
        Err(why) => return skipped(ri, d, why),
    };
    if let Some(why) = bands_above_limit(&il, from_hz, to_hz) {
        return skipped(ri, d, why);
    }
    let Some((worst, band)) = insertion::min_in_range(&il, from_hz, to_hz) else {
        return skipped(
            ri,
            d,
            "no band of the range has energy in both this design and the baseline",
        );
    };
    let judged = insertion::bands_in_range(from_hz, to_hz)
        .iter()
        .filter(|&&c| {
            il.iter()
                .any(|x| (x.band.nominal_hz - c).abs() <= 1e-9 * c && x.il_db.is_some())
        })
        .count();
    let holds = rule.comparison.holds(worst, min_db);
    let utilisation = Some(10f64.powf((min_db - worst) / 20.0));
    Finding {
        rule: ri,
        design: d,
        status: status(holds, utilisation, rule.warn_at),
        measured: Some(Measurement {
            value: worst,
            at: Some(Location {
                item: quantity.title().to_string(),
                band_hz: Some(band),
                ..Location::default()
            }),
        }),
        limit: Some(min_db),
        utilisation,
        margin: Some(worst - min_db),
        reduction: None,
        insertion_loss: Some(InsertionLoss {
            worst_db: worst,
            worst_band_hz: band,
            bands: judged,
        }),
        reason: None,
        realisations: None,
    }
}

/// The insertion loss of design `d` against the baseline, band by band; or why the rule
/// cannot be judged.
fn insertion_losses(
    rule: &Rule,
    quantity: insertion::IlQuantity,
    d: usize,
    cases: &[Case<'_>],
    baseline: Option<usize>,
) -> Result<Vec<insertion::IlBand>, String> {
    let case = cases[d];
    if let Some(why) = rule.when.mismatch(case.design) {
        return Err(why);
    }
    let b = baseline.ok_or(
        "no baseline design: insertion-loss rules need `--baseline REF.yaml` or `compare`",
    )?;
    let own = quantity
        .mean_band_levels(case.design, case.solutions)
        .ok_or_else(|| format!("the design has no {} (rigid ground)", quantity.title()))?;
    let base = cases[b];
    let base_levels = quantity
        .mean_band_levels(base.design, base.solutions)
        .ok_or_else(|| {
            format!(
                "the baseline design has no {} (rigid ground)",
                quantity.title()
            )
        })?;
    Ok(insertion::insertion_loss(&base_levels, &own))
}

/// Why a band range reaching above the solver's frequency limit cannot be judged.
fn bands_above_limit(il: &[insertion::IlBand], from_hz: f64, to_hz: f64) -> Option<String> {
    let missing = insertion::missing_bands(il, from_hz, to_hz);
    let &top = missing.last()?;
    let list: Vec<String> = missing.iter().map(|&f| fmt::frequency(f)).collect();
    let edge = insertion::exact_centre_hz(top).expect("a nominal band") * 10f64.powf(0.05);
    Some(format!(
        "the band(s) {} reach above the solver's frequency limit of this design or the \
         baseline; raise `solver.max-frequency` to at least {} (the band's upper edge)",
        list.join(", "),
        fmt::frequency(edge.ceil())
    ))
}

/// What a measured value is compared with.
struct Target {
    /// The limit, SI (for a relative rule: `(1 − r)·baseline`).
    limit: f64,
    /// The comparison with it.
    comparison: Comparison,
    /// For a relative rule, the comparison with the baseline.
    reduction: Option<Reduction>,
}

fn judge(
    rule: &Rule,
    ri: usize,
    d: usize,
    design: &Design,
    measured: Result<Judged, String>,
    baseline: Option<usize>,
    base: Option<Measurement>,
) -> Finding {
    if let Some(why) = rule.when.mismatch(design) {
        return skipped(ri, d, why);
    }
    let (m, realisations) = match measured {
        Ok(m) => m,
        Err(why) => return skipped(ri, d, why),
    };
    let target = match rule.limit {
        Limit::Absolute { value } => Ok(Target {
            limit: value,
            comparison: rule.comparison,
            reduction: None,
        }),
        Limit::Design { property, factor } => (property.read)(design)
            .map(|v| Target {
                limit: v * factor,
                comparison: rule.comparison,
                reduction: None,
            })
            .ok_or_else(|| format!("the design gives no {}", property.id)),
        Limit::Reduction { fraction } => {
            reduction_target(rule.comparison, fraction, (d, m.value), baseline, base)
        }
        Limit::InsertionLoss { .. } => unreachable!("judged by judge_insertion_loss"),
    };
    match target {
        Ok(t) => Finding {
            realisations,
            ..compare(rule, (ri, d), m, t)
        },
        Err(why) => Finding {
            measured: Some(m),
            realisations,
            ..skipped(ri, d, why)
        },
    }
}

/// A relative rule's target: `reduction ≥ r` ⇔ `measured ≤ (1 − r)·baseline`, for design
/// `d` with `measured`; or why it cannot be judged.
fn reduction_target(
    comparison: Comparison,
    fraction: f64,
    (d, measured): (usize, f64),
    baseline: Option<usize>,
    base: Option<Measurement>,
) -> Result<Target, String> {
    let b = baseline
        .ok_or("no baseline design: relative rules need `--baseline REF.yaml` or `compare`")?;
    let base = base
        .filter(|b| b.value > 0.0)
        .ok_or("the baseline design has no positive value of this metric")?;
    debug_assert_ne!(b, d, "a relative rule is not evaluated on its reference");
    let achieved = 1.0 - measured / base.value;
    Ok(Target {
        limit: (1.0 - fraction) * base.value,
        comparison: match comparison {
            Comparison::Above => Comparison::Below,
            _ => Comparison::AtMost,
        },
        reduction: Some(Reduction {
            baseline_value: base.value,
            achieved,
            required: fraction,
        }),
    })
}

/// Compares the measured value of rule `ri` for design `d` with its target.
fn compare(rule: &Rule, (ri, d): (usize, usize), m: Measurement, t: Target) -> Finding {
    let Target {
        limit,
        comparison,
        reduction,
    } = t;
    let value = m.value;
    let holds = comparison.holds(value, limit);
    let utilisation = if !rule.unit().is_ratio_scale() {
        None
    } else if comparison.is_upper() {
        (limit > 0.0 && value >= 0.0).then(|| value / limit)
    } else {
        (limit > 0.0 && value > 0.0).then(|| limit / value)
    };
    let margin = Some(if comparison.is_upper() {
        limit - value
    } else {
        value - limit
    });
    Finding {
        rule: ri,
        design: d,
        status: status(holds, utilisation, rule.warn_at),
        measured: Some(m),
        limit: Some(limit),
        utilisation,
        margin,
        reduction,
        insertion_loss: None,
        reason: None,
        realisations: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::synthetic::*;
    use crate::rules::*;

    /// One design with several solutions, as cases of an evaluation.
    fn same_design<'a, const N: usize>(
        d: &'a Design,
        solutions: [&'a Solution; N],
    ) -> [Case<'a>; N] {
        solutions.map(|solution| Case::single(d, solution))
    }

    fn rule(
        id: &str,
        metric: &'static str,
        c: Comparison,
        limit: Limit,
        warn_at: Option<f64>,
    ) -> Rule {
        Rule {
            id: id.into(),
            title: id.into(),
            document: "test".into(),
            clause: None,
            metric,
            comparison: c,
            limit,
            severity: Severity::Deny,
            warn_at,
            when: Conditions::default(),
            statistic: StatisticChoice::default(),
            confidence: Confidence::Derived,
            source: None,
            notes: None,
            help: "fix it".into(),
            file: "test.yaml".into(),
        }
    }

    fn set(rules: Vec<Rule>) -> RuleSet {
        RuleSet {
            files: vec!["test.yaml".into()],
            rules,
        }
    }

    /// 4.2 mm against ≤ 4 mm fails with utilisation 1.05; 3.7 mm passes but warns at 0.9.
    #[test]
    fn absolute_limit_and_warning() {
        let rs = set(vec![rule(
            "rail-displacement",
            "rail.displacement.max",
            Comparison::AtMost,
            Limit::Absolute { value: 4e-3 },
            Some(0.9),
        )]);
        let d = rpfs_design("a");
        let s1 = solution(
            &d,
            &Knobs {
                rail_peak: 4.2e-3,
                ..Knobs::default()
            },
        );
        let s2 = solution(
            &d,
            &Knobs {
                rail_peak: 3.7e-3,
                ..Knobs::default()
            },
        );
        let s3 = solution(
            &d,
            &Knobs {
                rail_peak: 2.0e-3,
                ..Knobs::default()
            },
        );
        let cases = same_design(&d, [&s1, &s2, &s3]);
        let e = evaluate(&rs, &cases, None, false);
        let f = e.get(0, 0).unwrap();
        assert_eq!(f.status, Status::Fail);
        assert!((f.utilisation.unwrap() - 1.05).abs() < 1e-9);
        assert!((f.margin.unwrap() + 0.2e-3).abs() < 1e-12);
        assert_eq!(e.get(1, 0).unwrap().status, Status::Near);
        assert_eq!(e.get(2, 0).unwrap().status, Status::Pass);
        assert_eq!(e.verdict(&rs, 0), Verdict::Fail);
        assert_eq!(e.verdict(&rs, 1), Verdict::PassWithWarnings);
        assert_eq!(e.verdict(&rs, 2), Verdict::Pass);
        assert_eq!(e.ranking(&rs, 3), vec![2, 1, 0]);
        // Under --deny-warnings the near-limit design fails too.
        let e = evaluate(&rs, &cases, None, true);
        assert_eq!(e.verdict(&rs, 1), Verdict::Fail);
    }

    /// Uplift per seat 15.5 kN against a 16.5 kN clip: passes, utilisation 15.5/16.5, and warns
    /// at 0.9; a design without a clip force is skipped with the reason.
    #[test]
    fn design_property_limit() {
        let rs = set(vec![rule(
            "fastener-uplift",
            "fastener.uplift.max",
            Comparison::Below,
            Limit::Design {
                property: design_property("fastener.clip-force-per-seat").unwrap(),
                factor: 1.0,
            },
            Some(0.9),
        )]);
        let mut d = rpfs_design("a");
        d.fastener.clip_force_per_seat = Some(16.5e3);
        let s = solution(
            &d,
            &Knobs {
                uplift_model: 31e3,
                ..Knobs::default()
            },
        );
        let mut d2 = d.clone();
        d2.fastener.clip_force_per_seat = None;
        let e = evaluate(
            &rs,
            &[Case::single(&d, &s), Case::single(&d2, &s)],
            None,
            false,
        );
        let f = e.get(0, 0).unwrap();
        assert_eq!(f.status, Status::Near);
        assert!((f.utilisation.unwrap() - 15.5 / 16.5).abs() < 1e-12);
        let f = e.get(1, 0).unwrap();
        assert_eq!(f.status, Status::Skipped);
        assert!(f.reason.as_ref().unwrap().contains("clip-force-per-seat"));
    }

    /// A 10 % reduction target: 800 → 700 kN (12.5 %) passes, 760 kN (5 %) fails, and the
    /// baseline is the rule's reference, not judged by it: it neither fails nor ranks, and the
    /// gate is the candidates' unless the baseline is judged too.
    #[test]
    fn relative_rule_and_baseline() {
        let rs = set(vec![rule(
            "bearing-reaction-reduction",
            "bearing.reaction.max",
            Comparison::AtLeast,
            Limit::Reduction { fraction: 0.10 },
            None,
        )]);
        let d = rpfs_design("a");
        let sb = solution(
            &d,
            &Knobs {
                bearing_peak: 800e3,
                ..Knobs::default()
            },
        );
        let s1 = solution(
            &d,
            &Knobs {
                bearing_peak: 700e3,
                ..Knobs::default()
            },
        );
        let s2 = solution(
            &d,
            &Knobs {
                bearing_peak: 760e3,
                ..Knobs::default()
            },
        );
        let cases = same_design(&d, [&sb, &s1, &s2]);
        let e = evaluate(&rs, &cases, Some(0), false);
        let b = e.get(0, 0).unwrap();
        assert_eq!(b.status, Status::Reference);
        assert!(b.measured.is_none() && b.utilisation.is_none());
        assert!(b.reason.as_ref().unwrap().contains("reference design"));
        assert_eq!(e.verdict(&rs, 0), Verdict::Pass);
        assert_eq!(e.ranking(&rs, 3), vec![1, 2], "the reference is not ranked");
        let f1 = e.get(1, 0).unwrap();
        assert_eq!(f1.status, Status::Pass);
        assert!((f1.reduction.unwrap().achieved - 0.125).abs() < 1e-6);
        assert!((f1.limit.unwrap() - 720e3).abs() < 1.0);
        assert_eq!(e.get(2, 0).unwrap().status, Status::Fail);
        assert!(e.gate(&rs, 3, false).failed());
        // With the failing candidate gone, the gate passes; the reference never fails it.
        let e = evaluate(&rs, &cases[..2], Some(0), false);
        assert!(!e.gate(&rs, 2, false).failed());
        assert!(!e.gate(&rs, 2, true).failed());
        // Without a baseline (check) the rule is skipped, not failed.
        let e = evaluate(&rs, &cases[1..2], None, false);
        assert_eq!(e.get(0, 0).unwrap().status, Status::Skipped);
    }

    /// Insertion loss against the baseline, closed form: scaling the girder acceleration by
    /// `g` lowers every band level by `−20·log10 g`, so a design at 0.1× the baseline has
    /// IL = 20 dB in every band with energy and passes `IL ≥ 10 dB` with utilisation
    /// `10^((10 − 20)/20)`; at 0.5× it has 6.02 dB and fails with `10^(10/20)/2`. The baseline
    /// is the rule's reference, not judged by it; without a baseline (`check`) and for a band
    /// range above the solver's frequency limit the rule is skipped.
    #[test]
    fn insertion_loss_rule() {
        let il_rule = |from_hz, to_hz| {
            rule(
                "girder-acceleration-insertion-loss",
                "insertion-loss.girder-acceleration",
                Comparison::AtLeast,
                Limit::InsertionLoss {
                    quantity: crate::metrics::insertion::IlQuantity::GirderAcceleration,
                    min_db: 10.0,
                    from_hz,
                    to_hz,
                },
                None,
            )
        };
        let rs = set(vec![il_rule(1.0, 160.0), il_rule(200.0, 200.0)]);
        let d = rpfs_design("a");
        assert!(d.solver.max_frequency < 200.0 * 10f64.powf(0.05));
        let tones = |g: f64| {
            solution(
                &d,
                &Knobs {
                    accel_tones: (g * 0.3, g * 0.2),
                    ..Knobs::default()
                },
            )
        };
        let (sb, s1, s2) = (tones(1.0), tones(0.1), tones(0.5));
        let cases = same_design(&d, [&sb, &s1, &s2]);
        let e = evaluate(&rs, &cases, Some(0), false);
        let b = e.get(0, 0).unwrap();
        assert_eq!(b.status, Status::Reference);
        assert!(b.insertion_loss.is_none() && b.utilisation.is_none());
        let f1 = e.get(1, 0).unwrap();
        assert_eq!(f1.status, Status::Pass);
        assert!((f1.measured.as_ref().unwrap().value - 20.0).abs() < 1e-9);
        assert!((f1.utilisation.unwrap() - 10f64.powf(-0.5)).abs() < 1e-9);
        assert!((f1.margin.unwrap() - 10.0).abs() < 1e-9);
        assert!(f1.insertion_loss.unwrap().bands >= 2, "both tones' bands");
        let f2 = e.get(2, 0).unwrap();
        assert_eq!(f2.status, Status::Fail);
        assert!((f2.measured.as_ref().unwrap().value - 20.0 * 2f64.log10()).abs() < 1e-9);
        assert!((f2.utilisation.unwrap() - 10f64.sqrt() / 2.0).abs() < 1e-9);
        // The 200 Hz band reaches 224 Hz, above this design's frequency limit.
        let above = e.get(1, 1).unwrap();
        assert_eq!(above.status, Status::Skipped);
        assert!(
            above
                .reason
                .as_ref()
                .unwrap()
                .contains("solver.max-frequency")
        );
        // Without a baseline (check) the rule is skipped, not failed.
        let e = evaluate(&rs, &cases[1..2], None, false);
        let f = e.get(0, 0).unwrap();
        assert_eq!(f.status, Status::Skipped);
        assert!(f.reason.as_ref().unwrap().contains("no baseline"));
    }

    /// A lower limit of 0 (no bearing uplift) has no utilisation but a margin.
    #[test]
    fn lower_limit_zero() {
        let rs = set(vec![rule(
            "bearing-uplift",
            "bearing.reaction.min-with-dead-load",
            Comparison::Above,
            Limit::Absolute { value: 0.0 },
            None,
        )]);
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                bearing_min: -50e3,
                ..Knobs::default()
            },
        );
        let e = evaluate(&rs, &[Case::single(&d, &s)], None, false);
        let f = e.get(0, 0).unwrap();
        assert_eq!(f.status, Status::Pass);
        assert_eq!(f.utilisation, None);
        let dead = crate::metrics::find("bearing.dead-load-reaction")
            .unwrap()
            .measure(&d, &s)
            .unwrap()
            .value;
        assert!((f.margin.unwrap() - (dead - 50e3)).abs() < 1e-3);
    }

    /// A track-kind condition that does not match skips the rule with the reason.
    #[test]
    fn conditions_skip() {
        let mut r = rule(
            "acc",
            "girder.acceleration.max",
            Comparison::AtMost,
            Limit::Absolute { value: 3.5 },
            None,
        );
        r.when.tracks = Some(vec![crate::model::TrackKind::Sleeper]);
        let rs = set(vec![r]);
        let d = rpfs_design("a");
        let s = solution(&d, &Knobs::default());
        let e = evaluate(&rs, &[Case::single(&d, &s)], None, false);
        let f = e.get(0, 0).unwrap();
        assert_eq!(f.status, Status::Skipped);
        assert!(f.reason.as_ref().unwrap().contains("floating-slab"));
    }
}
