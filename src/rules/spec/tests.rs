//! Rule-file validation tests.

use super::*;
use miette::GraphicalReportHandler;

fn render(p: &Problems) -> String {
    let mut s = String::new();
    GraphicalReportHandler::new_themed(miette::GraphicalTheme::unicode_nocolor())
        .with_width(100)
        .render_report(&mut s, p)
        .unwrap();
    s
}

const GOOD: &str = r#"
rules:
  - id: rail-displacement
    title: t
    document: d
    metric: rail.displacement.max
    comparison: "<="
    limit: 4 mm
    severity: deny
    confidence: unverified
    help: h
"#;

/// The shipped rule file loads with zero diagnostics, every rule names a registered metric,
/// and it has the rules the project requires.
#[test]
fn shipped_rules_load() {
    let set = default_rules();
    for id in [
        "rail-displacement",
        "fastener-uplift",
        "bearing-reaction-reduction",
        "girder-acceleration-ballasted",
        "girder-acceleration-ballastless",
        "wheel-unloading",
        "bearing-uplift",
    ] {
        assert!(set.find(id).is_some(), "missing {id}");
    }
    let r = set.find("rail-displacement").unwrap();
    assert!(matches!(r.limit, Limit::Absolute { value } if (value - 4e-3).abs() < 1e-15));
    assert_eq!(r.confidence, Confidence::Unverified);
    let r = set.find("girder-acceleration-ballastless").unwrap();
    assert!(matches!(r.limit, Limit::Absolute { value } if (value - 5.0).abs() < 1e-12));
    let r = set.find("bearing-reaction-reduction").unwrap();
    assert!(matches!(r.limit, Limit::Reduction { fraction } if (fraction - 0.1).abs() < 1e-12));
}

/// A minimal valid file parses to the values written.
#[test]
fn minimal_rule() {
    let rules = parse_file("r.yaml", GOOD, &[]).unwrap();
    assert_eq!(rules.len(), 1);
    assert_eq!(rules[0].metric, "rail.displacement.max");
    assert_eq!(rules[0].comparison, Comparison::AtMost);
}

/// An unknown metric is an error pointing at the metric's value, with the closest id.
#[test]
fn unknown_metric_points_at_it() {
    let text = GOOD.replace("rail.displacement.max", "rail.displacment.max");
    let e = parse_file("r.yaml", &text, &[]).unwrap_err();
    assert_eq!(e.problems.len(), 1);
    let p = &e.problems[0];
    assert_eq!(p.code, "trackcheck::rules::unknown_metric");
    let label = &p.labels[0];
    assert_eq!(
        &text[label.offset()..label.offset() + label.len()],
        "rail.displacment.max"
    );
    assert!(
        p.help
            .as_ref()
            .unwrap()
            .contains("did you mean `rail.displacement.max`")
    );
    insta::assert_snapshot!("unknown_metric", render(&e));
}

/// A limit in kN for a displacement is an impossible comparison pointing at the limit; a bad
/// severity and a reduction with `<=` are reported in the same pass.
#[test]
fn collects_every_problem() {
    let text = format!(
        "{GOOD}{}",
        r#"
  - id: reduction
    title: t
    document: d
    metric: bearing.reaction.max
    comparison: "<="
    limit: {reduction: 10 %}
    severity: fatal
    confidence: project
    help: h
"#
    )
    .replace("limit: 4 mm", "limit: 4 kN");
    let e = parse_file("r.yaml", &text, &[]).unwrap_err();
    let codes: Vec<_> = e.problems.iter().map(|p| p.code.as_str()).collect();
    assert_eq!(
        codes,
        [
            "trackcheck::rules::limit_unit",
            "trackcheck::rules::impossible_comparison",
            "trackcheck::rules::bad_severity"
        ]
    );
    let l = &e.problems[0].labels[0];
    assert_eq!(&text[l.offset()..l.offset() + l.len()], "4 kN");
    insta::assert_snapshot!("collects_every_problem", render(&e));
}

/// Unknown keys, missing fields, unknown track kinds and duplicate ids are errors.
#[test]
fn structural_problems() {
    let text = format!(
        "{GOOD}{}",
        r#"
  - id: rail-displacement
    titel: t
    document: d
    metric: rail.displacement.max
    comparison: "<="
    limit: 4 mm
    severity: deny
    when: {track: [floating-slabs]}
    confidence: confirmed
    help: h
"#
    );
    let e = parse_file("r.yaml", &text, &[]).unwrap_err();
    let codes: Vec<_> = e.problems.iter().map(|p| p.code.as_str()).collect();
    assert!(
        codes.contains(&"trackcheck::rules::duplicate_id"),
        "{codes:?}"
    );
    assert!(codes.contains(&"trackcheck::rules::bad_track"), "{codes:?}");
    assert!(codes.iter().any(|c| c.contains("unknown_key")), "{codes:?}");
    assert!(codes.contains(&"trackcheck::rules::missing"), "{codes:?}");
}

/// A relative reduction of a level in dB and a warning threshold on a dB metric are rejected.
#[test]
fn db_metric_rejects_ratio_rules() {
    let text = GOOD
        .replace("rail.displacement.max", "bearing.force.band-level.max")
        .replace("comparison: \"<=\"", "comparison: \">=\"")
        .replace("limit: 4 mm", "limit: {reduction: 10 %}\n    warn-at: 0.9");
    let e = parse_file("r.yaml", &text, &[]).unwrap_err();
    let n = e
        .problems
        .iter()
        .filter(|p| p.code == "trackcheck::rules::impossible_comparison")
        .count();
    assert_eq!(n, 2, "{:?}", e.problems);
}

/// docs/rule-reference.md documents every metric, every design property and every shipped rule.
#[test]
fn reference_documents_registry() {
    let doc = include_str!("../../../docs/rule-reference.md");
    for m in crate::metrics::METRICS {
        assert!(
            doc.contains(&format!("`{}`", m.id())),
            "metric {} undocumented",
            m.id()
        );
    }
    for p in crate::rules::DESIGN_PROPERTIES {
        assert!(
            doc.contains(&format!("`{}`", p.id)),
            "property {} undocumented",
            p.id
        );
    }
    for r in default_rules().rules {
        assert!(
            doc.contains(&format!("`{}`", r.id)),
            "rule {} undocumented",
            r.id
        );
    }
}
