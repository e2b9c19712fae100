//! Statistics over realisations (issue 12, item 3): a design with a spectrum irregularity is
//! judged on each rule's statistic over its realisations, reproducibly.
//!
//! - the judged value is the rule's statistic of the per-realisation values, which are the
//!   metric measured on each realisation's independent solution;
//! - the same seed gives a byte-identical report on one and on two threads;
//! - another seed changes the realisation-level numbers;
//! - over many realisations the `mean` of another seed stays within its standard error.

use std::num::NonZeroUsize;

use trackcheck::input::load_design_str;
use trackcheck::metrics::{self, stats::Statistic};
use trackcheck::model::Design;
use trackcheck::pipeline::{self, Outcome, Plan, PlannedDesign, RunOptions};
use trackcheck::report::Format;
use trackcheck::rules::spec;
use trackcheck::solve::{Solution, SolveOptions, solve_realisations, solve_with};

/// DBB with a German high-interference spectrum (1–30 m), `n` realisations of seed `seed`,
/// and the train cut to its first bogie so that the solves stay quick.
fn spectrum_dbb(n: usize, seed: u64) -> Design {
    let text = format!(
        "extends: dbb\nname: dbb-german-high\nirregularity:\n  spectrum:\n    name: german-high\n    band: {{from: 1 m, to: 30 m}}\n    realisations: {n}\n    seed: {seed}\n"
    );
    let mut d = load_design_str("dbb-german-high.yaml", &text)
        .expect("spectrum design loads")
        .design;
    d.train.wheels.truncate(2);
    d
}

fn check_plan(design: Design) -> Plan {
    Plan::check(
        PlannedDesign {
            file: "dbb-german-high.yaml".into(),
            design,
        },
        spec::default_rules(),
    )
}

fn run(plan: &Plan, threads: usize) -> Outcome {
    pipeline::run(
        plan,
        &RunOptions {
            threads: NonZeroUsize::new(threads),
            ..RunOptions::default()
        },
    )
    .expect("the plan runs")
}

fn json(o: &Outcome) -> String {
    String::from_utf8(Format::Json.render(&o.report).unwrap()).unwrap()
}

/// Every judged rule states its statistic and the number of realisations; its value is that
/// statistic of the metric measured on each realisation solved on its own.
#[test]
fn a_rule_judges_its_statistic_of_the_realisations() {
    let d = spectrum_dbb(4, 3);
    let o = run(&check_plan(d.clone()), 2);
    assert_eq!(o.measured[0].count, 4);
    let rules = spec::default_rules();
    // Each realisation solved alone, as a deterministic design.
    let alone: Vec<(Design, Solution)> = d
        .irregularity_cases()
        .iter()
        .map(|irr| {
            let mut one = d.first_case();
            one.irregularity = irr.clone();
            let s = solve_with(&one, &SolveOptions::default()).unwrap();
            (one, s)
        })
        .collect();
    let mut judged = Vec::new();
    for f in o.evaluation.of_design(0) {
        let rule = &rules.rules[f.rule];
        let (Some(over), Some(m)) = (&f.realisations, &f.measured) else {
            continue;
        };
        judged.push(rule.id.as_str());
        let metric = metrics::find(rule.metric).unwrap();
        let values: Vec<f64> = alone
            .iter()
            .map(|(one, s)| metric.measure(one, s).unwrap().value)
            .collect();
        // The realisations share one recycled Krylov basis, so each equals its solve alone to
        // the iterative tolerance (relative residual 1e-7), not bit for bit; a metric that is
        // a small difference of forces (the unloading rate is the dynamic part of the load, a
        // few per cent of it) carries that error amplified by the ratio, up to 1e-5 of itself.
        for (a, b) in over.values.iter().zip(&values) {
            assert!(
                (a - b).abs() <= 1e-5 * b.abs().max(1e-12),
                "{}: {a} vs {b}",
                rule.id
            );
        }
        let expect = rule.statistic.statistic.of(&values).unwrap();
        assert!(
            (m.value - expect).abs() <= 1e-5 * expect.abs().max(1e-12),
            "{}: judged {} vs {expect}",
            rule.id,
            m.value
        );
        assert_eq!(over.statistic, rule.statistic.statistic);
        let row = o.report.finding(&rule.id, &d.name).unwrap();
        let s = row.statistic.as_ref().unwrap();
        assert_eq!(s.realisations, 4);
        assert_eq!(s.statistic, rule.statistic.statistic.to_string());
    }
    // dbb is direct fixation: not the floating-slab rail displacement; the reduction rule
    // needs a baseline (compare).
    for id in [
        "girder-acceleration-ballastless",
        "wheel-unloading",
        "bearing-uplift",
    ] {
        assert!(judged.contains(&id), "{id} not judged: {judged:?}");
    }
    assert!(!judged.contains(&"rail-displacement"));
    // The shipped rules state their statistic; the bearing uplift, a limit from below, the
    // smallest value.
    let uplift = rules.find("bearing-uplift").unwrap();
    assert_eq!(uplift.statistic.statistic, Statistic::Quantile(0.0));
    assert!(rules.rules.iter().all(|r| r.statistic.reason.is_some()));
}

/// The same seed gives a byte-identical report on one and on two threads; another seed other
/// realisation values.
#[test]
fn same_seed_same_report_other_seed_other_values() {
    let plan = check_plan(spectrum_dbb(3, 1));
    let one = run(&plan, 1);
    let two = run(&Plan::from_json(&plan.to_json()).unwrap(), 2);
    assert_eq!(json(&one), json(&two));
    let other = run(&check_plan(spectrum_dbb(3, 2)), 2);
    let values = |o: &Outcome| -> Vec<Vec<f64>> {
        o.evaluation
            .findings
            .iter()
            .filter_map(|f| f.realisations.as_ref().map(|r| r.values.clone()))
            .collect()
    };
    let (a, b) = (values(&one), values(&other));
    assert_eq!(a.len(), b.len());
    assert!(!a.is_empty());
    for (x, y) in a.iter().zip(&b) {
        for (p, q) in x.iter().zip(y) {
            assert!(
                (p - q).abs() > 1e-9 * p.abs(),
                "the seed changed nothing: {p} vs {q}"
            );
        }
    }
}

/// Over 16 realisations the mean wheel unloading rate of seed 7 and of seed 8 differ by less
/// than three standard errors of their difference, `3·√((s₇² + s₈²)/n)`, while the realisations
/// themselves scatter (the test could fail: the spread is not zero).
#[test]
fn mean_is_stable_within_its_standard_error() {
    let n = 16;
    let metric = metrics::find("wheel.unloading-rate.max").unwrap();
    let sample = |seed: u64| -> Vec<f64> {
        let d = spectrum_dbb(n, seed);
        solve_realisations(&d, &SolveOptions::default())
            .unwrap()
            .iter()
            .map(|s| metric.measure(&d, s).unwrap().value)
            .collect()
    };
    let (a, b) = (sample(7), sample(8));
    let (ma, mb) = (
        Statistic::Mean.of(&a).unwrap(),
        Statistic::Mean.of(&b).unwrap(),
    );
    let (sa, sb) = (Statistic::Sd.of(&a).unwrap(), Statistic::Sd.of(&b).unwrap());
    assert!(sa > 0.05 * ma && sb > 0.05 * mb, "no scatter: {sa} {sb}");
    let se = ((sa * sa + sb * sb) / n as f64).sqrt();
    assert!(
        (ma - mb).abs() < 3.0 * se,
        "means {ma} and {mb} differ by more than 3 standard errors ({se})"
    );
    // The realisation-level numbers differ.
    assert!(a.iter().zip(&b).all(|(p, q)| p != q));
}
