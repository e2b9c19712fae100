//! The pipeline: plans round-trip through JSON bit for bit and run to the same report on any
//! thread count; the exit status follows the verdicts; the annex page of a judged outcome is
//! self-contained (synthetic solutions, no solve).

use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};

use super::*;
use crate::figures::tests::two_designs;
use crate::rules::RuleSet;

fn root(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// A plan of the three paper presets and the Sheng case, with the built-in rules and the
/// example insertion-loss rules (every kind of limit: absolute, design property, reduction,
/// insertion loss).
fn presets_plan() -> Plan {
    let paths: Vec<PathBuf> = ["dbb", "rpfs", "ssfs", "sheng2007-ballasted"]
        .iter()
        .map(|p| root(&format!("presets/{p}.yaml")))
        .collect();
    let loaded = load_designs(&paths).unwrap();
    let rules = load_rules(&[root("examples/rules/insertion-loss.yaml")]).unwrap();
    let mut set = crate::rules::spec::default_rules();
    set.files.extend(rules.files);
    set.rules.extend(rules.rules);
    let mut plan = Plan::compare(loaded.designs, set, 1);
    plan.options = PlanOptions {
        deny_warnings: true,
        insertion_loss_figure: Some(crate::metrics::insertion::IlQuantity::GirderAcceleration),
        annex_figures: true,
        judge_baseline: true,
        baseline_choice: crate::report::BaselineChoice::Named,
    };
    plan
}

#[test]
fn plan_round_trips_through_json_exactly() {
    let plan = presets_plan();
    let kinds: Vec<&str> = plan
        .rules
        .rules
        .iter()
        .map(|r| match r.limit {
            crate::rules::Limit::Absolute { .. } => "absolute",
            crate::rules::Limit::Design { .. } => "design",
            crate::rules::Limit::Reduction { .. } => "reduction",
            crate::rules::Limit::InsertionLoss { .. } => "insertion-loss",
        })
        .collect();
    for k in ["absolute", "design", "reduction", "insertion-loss"] {
        assert!(kinds.contains(&k), "the plan has no {k} limit: {kinds:?}");
    }
    let json = plan.to_json();
    let back = Plan::from_json(&json).unwrap();
    // Every design, every f64 bit for bit (PartialEq on the model compares the numbers).
    assert_eq!(back.designs, plan.designs);
    assert_eq!(back.baseline, plan.baseline);
    assert_eq!(back.options, plan.options);
    assert_eq!(back.load_case, plan.load_case);
    assert_eq!(back.kind, plan.kind);
    // Rules hold registry references; they compare through their serialised form, and name
    // the same measure and the same registered design property.
    assert_eq!(back.to_json(), json);
    for (a, b) in plan.rules.rules.iter().zip(&back.rules.rules) {
        assert_eq!(a.metric, b.metric);
        if let (
            crate::rules::Limit::Design { property: p, .. },
            crate::rules::Limit::Design { property: q, .. },
        ) = (a.limit, b.limit)
        {
            assert!(std::ptr::eq(p, q), "{}", a.id);
        }
    }
}

#[test]
fn inconsistent_plans_are_refused() {
    let plan = presets_plan();
    let mut bad = plan.clone();
    bad.baseline = Some(4);
    assert!(matches!(bad.validate(), Err(PipelineError::Plan(m)) if m.contains("baseline 4")));
    let mut bad = plan.clone();
    bad.designs.clear();
    assert!(matches!(bad.validate(), Err(PipelineError::Plan(_))));
    let mut bad = plan.clone();
    bad.baseline = None;
    assert!(
        matches!(bad.validate(), Err(PipelineError::Plan(m)) if m.contains("insertion-loss figure"))
    );
    // A rule whose measure does not match its limit: an insertion-loss measure on a plain limit.
    let json = plan.to_json().replacen(
        "\"track.deflection.max\"",
        "\"insertion-loss.bearing-force\"",
        1,
    );
    assert!(
        matches!(Plan::from_json(&json), Err(PipelineError::Plan(m)) if m.contains("rail-displacement"))
    );
    // An unknown metric does not read back at all.
    let json = plan
        .to_json()
        .replacen("\"track.deflection.max\"", "\"track.deflection.maxx\"", 1);
    assert!(
        matches!(Plan::from_json(&json), Err(PipelineError::Plan(m)) if m.contains("unknown metric"))
    );
}

/// The Sheng track and its soft-pad variant with the relative-rule fixture: the plan read back
/// from JSON and run on two threads gives the report, byte for byte, of the original plan run
/// on one thread.
#[test]
fn a_plan_read_back_runs_to_the_same_report_on_any_thread_count() {
    let loaded = load_designs(&[
        root("presets/sheng2007-ballasted.yaml"),
        root("tests/fixtures/rules/sheng-soft.yaml"),
    ])
    .unwrap();
    let rules = load_rules(&[root("tests/fixtures/rules/relative.yaml")]).unwrap();
    let plan = Plan::compare(loaded.designs, rules, 0);
    let back = Plan::from_json(&plan.to_json()).unwrap();
    let json = |o: &Outcome| {
        let mut buf = Vec::new();
        crate::report::Format::Json
            .emit(&o.report, &crate::report::Style::default(), &mut buf)
            .unwrap();
        String::from_utf8(buf).unwrap()
    };
    let events = std::cell::RefCell::new(Vec::new());
    let record = |e: &Event<'_>| {
        events.borrow_mut().push(match e {
            Event::Solving { step, design, .. } => format!("start {step} {design}"),
            Event::Solved { step, design, .. } => format!("end {step} {design}"),
            Event::Estimate { solves, .. } => format!("estimate {solves}"),
            Event::Advanced { step, fraction, .. } => format!("advanced {step} {fraction}"),
        })
    };
    let one = run(
        &plan,
        &RunOptions {
            progress: Some(&record),
            threads: NonZeroUsize::new(1),
            ..RunOptions::default()
        },
    )
    .unwrap();
    let two = run(
        &back,
        &RunOptions {
            progress: None,
            threads: NonZeroUsize::new(2),
            ..RunOptions::default()
        },
    )
    .unwrap();
    assert_eq!(json(&one), json(&two));
    // On the global pool the two designs are solved side by side: the same report, and each
    // solve's events in order.
    let side_events = std::cell::RefCell::new(Vec::new());
    let record_side = |e: &Event<'_>| match e {
        Event::Solving { step, .. } => side_events.borrow_mut().push((*step, "start")),
        Event::Solved { step, .. } => side_events.borrow_mut().push((*step, "end")),
        _ => {}
    };
    let side = run(
        &plan,
        &RunOptions {
            progress: Some(&record_side),
            ..RunOptions::default()
        },
    )
    .unwrap();
    assert_eq!(json(&one), json(&side));
    let side_events = side_events.into_inner();
    assert_eq!(side_events.len(), 4);
    for step in 0..2 {
        let at = |what| side_events.iter().position(|e| *e == (step, what));
        assert!(
            at("start").is_some() && at("start") < at("end"),
            "{side_events:?}"
        );
    }
    assert_eq!(
        events.into_inner(),
        [
            "start 0 sheng2007-ballasted",
            "end 0 sheng2007-ballasted",
            "start 1 sheng-soft",
            "end 1 sheng-soft"
        ]
    );
    // The baseline is the reference, not a candidate; the soft variant meets the reduction
    // target against it: exit status 0, stated in the report.
    assert_eq!(one.status, ExitStatus::Pass, "{}", one.report.summary);
    assert_eq!(one.report.exit_code, 0);
}

fn rail_displacement_only() -> RuleSet {
    let mut set = crate::rules::spec::default_rules();
    set.rules.retain(|r| r.id == "rail-displacement");
    assert_eq!(set.rules.len(), 1);
    set
}

pub(super) fn synthetic_plan(
    rail_peak_b: f64,
    rules: RuleSet,
) -> (Plan, Vec<crate::solve::Solution>) {
    let (designs, solutions) = two_designs(rail_peak_b);
    let designs = designs
        .into_iter()
        .map(|design| PlannedDesign {
            file: "synthetic".into(),
            design,
        })
        .collect();
    (Plan::compare(designs, rules, 0), solutions)
}

/// The exit status comes from the verdicts: design B's rail at 4.2 mm fails the 4 mm rule;
/// at 3.7 mm it passes with a warning (utilisation 0.925 ≥ warn-at 0.9), which fails only
/// under deny-warnings. Design A's 3.5 mm (0.875) passes.
#[test]
fn exit_status_follows_the_verdicts() {
    let rule = &rail_displacement_only().rules[0];
    let (limit, warn_at) = match rule.limit {
        crate::rules::Limit::Absolute { value } => (value, rule.warn_at.unwrap()),
        _ => unreachable!("an absolute limit"),
    };
    assert!(4.2e-3 > limit && 3.7e-3 < limit && 3.7e-3 >= warn_at * limit);
    assert!(3.5e-3 < warn_at * limit);

    let (plan, sols) = synthetic_plan(4.2e-3, rail_displacement_only());
    let o = judge(&plan, sols).unwrap();
    assert_eq!(o.status, ExitStatus::Fail);
    assert_eq!(o.report.exit_code, 1);

    let (mut plan, sols) = synthetic_plan(3.7e-3, rail_displacement_only());
    let o = judge(&plan, sols.clone()).unwrap();
    assert_eq!(o.status, ExitStatus::Pass, "{:?}", o.report.ranking);
    assert_eq!(o.report.exit_code, 0);
    plan.options.deny_warnings = true;
    let o = judge(&plan, sols).unwrap();
    assert_eq!(o.status, ExitStatus::Fail);

    let (plan, mut sols) = synthetic_plan(3.7e-3, rail_displacement_only());
    sols.pop();
    assert!(matches!(judge(&plan, sols), Err(PipelineError::Plan(_))));
}

mod annex;
