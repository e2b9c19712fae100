//! The annex figure of a run under a load-case file: one rule's utilisation against train speed
//! for every design, with the line utilisation = 1 (above it the rule fails); for a rule whose
//! limit is zero, which has no utilisation, its governing value against speed with the limit.

use super::Figure;
use super::svg::{Chart, LimitLine, PALETTE};
use crate::fmt::slug;
use crate::rules::{Limit, Rule};

/// One design's utilisation of a rule at each speed of the load cases (the worst irregularity
/// case at that speed); `None` where the rule was not judged.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The design's name.
    pub design: String,
    /// Utilisation per speed, in the order of the speeds.
    pub utilisation: Vec<Option<f64>>,
    /// The measured value (SI) of the worst irregularity case at each speed: what the figure
    /// shows for a rule without a utilisation (a limit of zero).
    pub value: Vec<Option<f64>>,
}

/// The element id of the figure of rule `id`.
pub fn figure_id(id: &str) -> String {
    format!("fig-utilisation-speed-{}", slug(id))
}

/// `rule`'s utilisation against speed (`speeds_kmh`, km/h) for every design of `series`: one
/// curve per design (colours by design order) with a marker at each speed where the rule was
/// judged, a cross where the utilisation exceeds 1, and the line utilisation = 1. `None` when no
/// design has a utilisation at any speed (the rule was never judged, or its scale has no
/// utilisation).
pub fn utilisation_figure(rule: &Rule, speeds_kmh: &[f64], series: &[Series]) -> Option<Figure> {
    if series
        .iter()
        .all(|s| s.utilisation.iter().all(Option::is_none))
    {
        return value_figure(rule, speeds_kmh, series);
    }
    let mut c = Chart {
        id: figure_id(&rule.id),
        title: format!("Utilisation of rule {} against speed", rule.id),
        x_label: "train speed (km/h)".into(),
        y_label: "utilisation = demand/capacity (1)".into(),
        include_zero: true,
        limits: vec![LimitLine {
            label: "utilisation = 1: the limit (above fails)".into(),
            y: 1.0,
            color: "#B00000",
            x_range: None,
        }],
        ..Chart::default()
    };
    add_curves(
        &mut c,
        speeds_kmh,
        series,
        |s| &s.utilisation,
        |u| u,
        |u| u > 1.0,
        "above",
    );
    finish(
        c,
        format!(
            "Utilisation of rule {} ({}, {}) against train speed for every design: at each speed \
             the worst irregularity case of the load-case file; a cross marks a utilisation above \
             1, where the rule fails.",
            rule.id,
            rule.title,
            rule.requirement()
        ),
    )
}

/// The figure of a rule with an absolute limit of zero (no bearing uplift: the reaction with the
/// dead load at least 0 kN), which has no utilisation: each design's measured value of the
/// worst irregularity case against speed, in the rule's unit, with the limit line. `None` for
/// any other rule without a utilisation, or without values.
fn value_figure(rule: &Rule, speeds_kmh: &[f64], series: &[Series]) -> Option<Figure> {
    let Limit::Absolute { value: limit } = rule.limit else {
        return None;
    };
    let unit = rule.unit();
    let shown = |si: f64| unit.to_display(si);
    let upper = rule.comparison.is_upper();
    let mut c = Chart {
        id: figure_id(&rule.id),
        title: format!("Rule {} against speed", rule.id),
        x_label: "train speed (km/h)".into(),
        y_label: crate::report::heading(rule.measure_title(), unit.display_symbol()),
        include_zero: true,
        limits: vec![LimitLine {
            label: format!(
                "the limit, {} ({} fails)",
                rule.requirement(),
                if upper { "above" } else { "below" }
            ),
            y: shown(limit),
            color: "#B00000",
            x_range: None,
        }],
        ..Chart::default()
    };
    let lim = shown(limit);
    let beyond = |x: f64| if upper { x > lim } else { x < lim };
    add_curves(
        &mut c,
        speeds_kmh,
        series,
        |s| &s.value,
        shown,
        beyond,
        "beyond",
    );
    finish(
        c,
        format!(
            "Rule {} ({}, {}) against train speed for every design. Its limit is zero, so it \
             has no utilisation (demand/capacity): the figure shows the measured value of the \
             worst irregularity case at each speed with the limit line; a cross marks a value \
             beyond the limit, where the rule fails.",
            rule.id,
            rule.title,
            rule.requirement()
        ),
    )
}

/// One curve per design of `series` on `c` (colours by design order): the values `pick` gives
/// at each speed, shown as `show` gives them, with a cross where `fails` holds on the shown value
/// (its legend entry reads "<design>: `where` the limit").
fn add_curves(
    c: &mut Chart,
    speeds_kmh: &[f64],
    series: &[Series],
    pick: impl Fn(&Series) -> &[Option<f64>],
    show: impl Fn(f64) -> f64,
    fails: impl Fn(f64) -> bool,
    place: &str,
) {
    for (d, s) in series.iter().enumerate() {
        let points: Vec<(f64, f64)> = speeds_kmh
            .iter()
            .zip(pick(s))
            .filter_map(|(&v, x)| x.map(|x| (v, show(x))))
            .collect();
        if points.is_empty() {
            continue;
        }
        let marked: Vec<(f64, f64)> = points.iter().copied().filter(|p| fails(p.1)).collect();
        c.add_series(
            s.design.clone(),
            PALETTE[d % PALETTE.len()],
            points,
            (format!("{}: {place} the limit", s.design), marked),
        );
    }
}

/// The figure of chart `c` with `caption`, or `None` when no design has a curve on it.
fn finish(c: Chart, caption: String) -> Option<Figure> {
    if c.curves.is_empty() {
        return None;
    }
    Some(Figure {
        id: c.id.clone(),
        caption,
        chart: c,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::svg::tests::{reader, text_of, ticks, title};
    use crate::rules::spec;

    fn rule() -> Rule {
        let text = "schema: trackcheck-rules/1\ntitle: test\nrules:\n  - id: r\n    title: t\n    \
                    document: d\n    metric: rail.displacement.max\n    comparison: \"<=\"\n    \
                    limit: 4 mm\n    severity: deny\n    confidence: project\n    help: h\n";
        spec::load(&[("test.yaml".into(), text.into())])
            .unwrap()
            .rules
            .remove(0)
    }

    fn num(n: &roxmltree::Node, a: &str) -> f64 {
        n.attribute(a).unwrap().parse().unwrap()
    }

    /// Read back through the figure's axes, every plotted point is the (speed, utilisation)
    /// given, a design without a value at a speed has no point there, the utilisations above 1
    /// are crossed, and the limit line lies at utilisation 1 over every speed.
    #[test]
    fn points_and_limit_land_where_the_data_say() {
        let speeds = [40.0, 80.0, 120.0, 144.0];
        let series = vec![
            Series {
                design: "A".into(),
                utilisation: vec![Some(0.3), Some(0.6), Some(0.9), Some(1.2)],
                value: vec![None; 4],
            },
            Series {
                design: "B <&>".into(),
                utilisation: vec![Some(0.2), None, Some(0.5), Some(0.7)],
                value: vec![None; 4],
            },
        ];
        let fig = utilisation_figure(&rule(), &speeds, &series).unwrap();
        assert_eq!(fig.id, "fig-utilisation-speed-r");
        let text = fig.svg();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let (xt, yt) = (ticks(&doc, true), ticks(&doc, false));
        let (fx, fy) = (reader(&xt), reader(&yt));
        let close = |a: f64, b: f64| (a - b).abs() < 0.005;
        let groups: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("series"))
            .collect();
        assert_eq!(
            groups.iter().map(title).collect::<Vec<_>>(),
            vec!["A", "B <&>"]
        );
        for (g, s) in groups.iter().zip(&series) {
            let pts: Vec<(f64, f64)> = g
                .descendants()
                .filter(|n| n.attribute("class") == Some("marker"))
                .map(|c| (fx(num(&c, "data-x")), fy(num(&c, "data-y"))))
                .collect();
            let want: Vec<(f64, f64)> = speeds
                .iter()
                .zip(&s.utilisation)
                .filter_map(|(&v, u)| u.map(|u| (v, u)))
                .collect();
            assert_eq!(pts.len(), want.len(), "{}", s.design);
            for (p, w) in pts.iter().zip(&want) {
                assert!(close(p.0, w.0) && close(p.1, w.1), "{p:?} vs {w:?}");
            }
        }
        let crosses: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("cross"))
            .collect();
        assert_eq!(crosses.len(), 1);
        assert!(close(fx(num(&crosses[0], "data-x")), 144.0));
        assert!(close(fy(num(&crosses[0], "data-y")), 1.2));
        let limit = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("limit"))
            .unwrap();
        let l = limit.children().find(|c| c.has_tag_name("line")).unwrap();
        assert!(close(fy(num(&l, "y1")), 1.0) && close(fy(num(&l, "y2")), 1.0));
        let (x1, x2) = (fx(num(&l, "x1")), fx(num(&l, "x2")));
        assert!(
            x1.min(x2) <= 40.0 + 0.005 && x1.max(x2) >= 144.0 - 0.005,
            "{x1}–{x2}"
        );
        assert_eq!(text_of(&doc, "x-label"), "train speed (km/h)");
    }

    /// No utilisation and no value anywhere: no figure.
    #[test]
    fn nothing_judged_no_figure() {
        let series = vec![Series {
            design: "A".into(),
            utilisation: vec![None, None],
            value: vec![None, None],
        }];
        assert!(utilisation_figure(&rule(), &[40.0, 80.0], &series).is_none());
    }

    /// A rule with a limit of zero has no utilisation: its figure plots the measured values in
    /// the rule's unit (kN) against speed, crosses the values on the failing side, and draws
    /// the limit line at 0 kN; its caption says why it is not a utilisation.
    #[test]
    fn zero_limit_rule_plots_its_values() {
        let text = "schema: trackcheck-rules/1\ntitle: test\nrules:\n  - id: uplift\n    \
                    title: no uplift\n    document: d\n    \
                    metric: bearing.reaction.min-with-dead-load\n    comparison: \">=\"\n    \
                    limit: 0 kN\n    severity: deny\n    confidence: project\n    help: h\n";
        let rule = spec::load(&[("test.yaml".into(), text.into())])
            .unwrap()
            .rules
            .remove(0);
        let speeds = [40.0, 80.0, 120.0];
        let series = vec![Series {
            design: "A".into(),
            utilisation: vec![None; 3],
            value: vec![Some(3.5e6), Some(1.2e6), Some(-0.4e6)],
        }];
        let fig = utilisation_figure(&rule, &speeds, &series).unwrap();
        assert!(fig.caption.contains("no utilisation"), "{}", fig.caption);
        let text = fig.svg();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let (xt, yt) = (ticks(&doc, true), ticks(&doc, false));
        let (fx, fy) = (reader(&xt), reader(&yt));
        let close = |a: f64, b: f64| (a - b).abs() < 0.5;
        // The markers of the series (the legend draws one of its own).
        let pts: Vec<(f64, f64)> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("series"))
            .flat_map(|g| g.descendants())
            .filter(|n| n.attribute("class") == Some("marker"))
            .map(|c| (fx(num(&c, "data-x")), fy(num(&c, "data-y"))))
            .collect();
        let want = [(40.0, 3500.0), (80.0, 1200.0), (120.0, -400.0)];
        assert_eq!(pts.len(), 3);
        for (p, w) in pts.iter().zip(&want) {
            assert!(close(p.0, w.0) && close(p.1, w.1), "{p:?} vs {w:?}");
        }
        let crosses: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("cross"))
            .collect();
        assert_eq!(crosses.len(), 1);
        assert!(close(fy(num(&crosses[0], "data-y")), -400.0));
        let limit = doc
            .descendants()
            .find(|n| n.attribute("class") == Some("limit"))
            .unwrap();
        let l = limit.children().find(|c| c.has_tag_name("line")).unwrap();
        assert!(close(fy(num(&l, "y1")), 0.0));
    }
}
