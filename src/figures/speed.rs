//! The annex figure of a run under a load-case file: one rule's utilisation against train speed
//! for every design, with the line utilisation = 1 (above it the rule fails).

use super::Figure;
use super::svg::{Chart, LimitLine, PALETTE};
use crate::fmt::slug;
use crate::rules::Rule;

/// One design's utilisation of a rule at each speed of the load cases (the worst irregularity
/// case at that speed); `None` where the rule was not judged.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The design's name.
    pub design: String,
    /// Utilisation per speed, in the order of the speeds.
    pub utilisation: Vec<Option<f64>>,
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
    for (d, s) in series.iter().enumerate() {
        let color = PALETTE[d % PALETTE.len()];
        let points: Vec<(f64, f64)> = speeds_kmh
            .iter()
            .zip(&s.utilisation)
            .filter_map(|(&v, u)| u.map(|u| (v, u)))
            .collect();
        if points.is_empty() {
            continue;
        }
        let over: Vec<(f64, f64)> = points.iter().copied().filter(|p| p.1 > 1.0).collect();
        c.add_series(
            s.design.clone(),
            color,
            points,
            (format!("{}: above the limit", s.design), over),
        );
    }
    if c.curves.is_empty() {
        return None;
    }
    Some(Figure {
        id: c.id.clone(),
        caption: format!(
            "Utilisation of rule {} ({}, {}) against train speed for every design: at each speed \
             the worst irregularity case of the load-case file; a cross marks a utilisation above \
             1, where the rule fails.",
            rule.id,
            rule.title,
            rule.requirement()
        ),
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
            },
            Series {
                design: "B <&>".into(),
                utilisation: vec![Some(0.2), None, Some(0.5), Some(0.7)],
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

    /// No utilisation anywhere: no figure.
    #[test]
    fn nothing_judged_no_figure() {
        let series = vec![Series {
            design: "A".into(),
            utilisation: vec![None, None],
        }];
        assert!(utilisation_figure(&rule(), &[40.0, 80.0], &series).is_none());
    }
}
