//! Figures of parameter studies, drawn with the report figures' writer
//! ([`crate::figures::svg::Chart`]).
//!
//! [`metric_vs_speed`]: one metric against speed for every design of a sweep, with the absolute
//! limits of the rules on that metric drawn over the speeds where they apply and the failing
//! speeds crossed. [`tune_utilisation`]: each rule's utilisation against the tuned parameter,
//! with the utilisation = 1 line and the passing range shaded.

use super::Sweep;
use super::tune::Tune;
use crate::figures::Figure;
use crate::figures::svg::{Chart, Curve, LimitLine, PALETTE, Shade};
use crate::fmt::slug;
use crate::metrics;
use crate::model::Design;
use crate::rules::{Limit, RuleSet};

/// `metric` against speed (km/h) for every design of `sweep` (`designs`: the designs swept, in
/// the sweep's order): one curve per design with a marker at each speed, a cross where a deny
/// rule fails at that speed, and a limit line for each rule of `rules` with an absolute limit
/// on the metric, drawn over the speeds where the rule applies to a design of the sweep (a
/// rule that applies at no point of the sweep is not drawn). `None` when the metric is not
/// registered or has no value at any point.
pub fn metric_vs_speed(
    sweep: &Sweep,
    designs: &[Design],
    rules: &RuleSet,
    metric: &str,
) -> Option<Figure> {
    let mi = metrics::position(metric)?;
    let m = metrics::METRICS[mi];
    let unit = m.unit();
    let symbol = match unit.display_symbol() {
        "" => "1",
        u => u,
    };
    let mut c = Chart {
        id: format!("fig-speed-{}", slug(metric)),
        title: format!("{} against speed", m.title()),
        x_label: "train speed (km/h)".into(),
        y_label: format!("{} ({symbol})", m.title()),
        ..Chart::default()
    };
    for (d, design) in designs.iter().enumerate() {
        let color = PALETTE[d % PALETTE.len()];
        let at = |p: &super::Point| p.metrics_si[mi].map(|v| (p.speed * 3.6, unit.to_display(v)));
        let points: Vec<(f64, f64)> = sweep
            .points
            .iter()
            .filter(|p| p.design_index == d)
            .filter_map(at)
            .collect();
        if points.is_empty() {
            continue;
        }
        // Only a rule on this metric fails a point of this figure.
        let on_metric: Vec<&str> = rules
            .rules
            .iter()
            .filter(|r| r.metric == metric && r.severity == crate::rules::Severity::Deny)
            .map(|r| r.id.as_str())
            .collect();
        let failing: Vec<(f64, f64)> = sweep
            .points
            .iter()
            .filter(|p| {
                p.design_index == d && p.failed.iter().any(|id| on_metric.contains(&id.as_str()))
            })
            .filter_map(at)
            .collect();
        c.add_series(
            design.name.clone(),
            color,
            points,
            (
                format!("{}: a deny rule on this metric fails", design.name),
                failing,
            ),
        );
    }
    if c.curves.is_empty() {
        return None;
    }
    for r in rules.rules.iter().filter(|r| r.metric == metric) {
        let Limit::Absolute { value } = r.limit else {
            continue;
        };
        let speeds: Vec<f64> = sweep
            .points
            .iter()
            .filter(|p| r.when.applies_at(designs[p.design_index].kind, p.speed))
            .map(|p| p.speed * 3.6)
            .collect();
        let Some(lo) = speeds.iter().copied().reduce(f64::min) else {
            continue;
        };
        let hi = speeds.iter().copied().fold(lo, f64::max);
        c.limits.push(LimitLine {
            label: format!("limit {} (rule {})", r.requirement(), r.id),
            y: unit.to_display(value),
            color: "#B00000",
            x_range: (speeds.len() < sweep.points.len()).then_some((lo, hi)),
        });
    }
    Some(Figure {
        id: c.id.clone(),
        caption: format!(
            "{} of every design at every speed of `trackcheck sweep`; a cross marks a speed where \
             a deny rule on the metric fails; dotted lines are the absolute limits of the rules \
             on `{}`.",
            m.title(),
            m.id()
        ),
        chart: c,
    })
}

/// The metric a sweep figure shows by default: that of the first rule of `rules` (file order)
/// that applies to one of `designs` and has an absolute limit to draw, else of the first that
/// applies, else `rail.displacement.max`.
pub fn default_metric(rules: &RuleSet, designs: &[Design]) -> &'static str {
    let applying = || {
        rules
            .rules
            .iter()
            .filter(|r| designs.iter().any(|d| r.when.mismatch(d).is_none()))
    };
    applying()
        .find(|r| matches!(r.limit, Limit::Absolute { .. }))
        .or_else(|| applying().next())
        .map(|r| r.metric)
        .unwrap_or("rail.displacement.max")
}

/// Each rule's utilisation (demand/capacity, > 1 fails) against the tuned parameter, at every
/// value solved (samples, bisection and golden-section points, in order of value), with the
/// line utilisation = 1 and the passing range (every deny rule passes) shaded. The abscissa is
/// logarithmic when every value is positive (the samples are then spread geometrically).
/// Rules without a utilisation at any value (skipped, or a lower limit of 0) have no series.
pub fn tune_utilisation(t: &Tune) -> Figure {
    let unit = crate::units::parameter_display_symbol(t.unit);
    let x_label = if unit.is_empty() {
        format!("{} (1)", t.key)
    } else {
        format!("{} ({unit})", t.key)
    };
    let mut c = Chart {
        id: "fig-tune-utilisation".into(),
        title: format!("Utilisation of each rule against {}", t.key),
        x_label,
        y_label: "utilisation = demand/capacity (1)".into(),
        include_zero: true,
        log_x: t.samples.iter().all(|s| s.value > 0.0),
        limits: vec![LimitLine {
            label: "utilisation = 1: the limit (above fails)".into(),
            y: 1.0,
            color: "#B00000",
            x_range: None,
        }],
        ..Chart::default()
    };
    for (ri, id) in t.rules.iter().enumerate() {
        let points: Vec<(f64, f64)> = t
            .samples
            .iter()
            .filter_map(|s| {
                s.utilisation[ri].map(|u| (crate::units::parameter_to_display(s.value, t.unit), u))
            })
            .collect();
        if points.is_empty() {
            continue;
        }
        c.curves.push(Curve {
            label: id.clone(),
            points,
            color: PALETTE[c.curves.len() % PALETTE.len()],
            dashed: false,
            markers: true,
        });
    }
    if let Some((lo, hi)) = &t.range {
        let shown = |v: f64| crate::units::parameter_to_display(v, t.unit);
        c.shades.push(Shade {
            label: format!(
                "every deny rule passes: {} to {}",
                crate::fmt::parameter(lo.passing, t.unit),
                crate::fmt::parameter(hi.passing, t.unit)
            ),
            from: shown(lo.passing),
            to: shown(hi.passing),
            color: "#009E73",
        });
    } else {
        c.title.push_str(" (no value passes)");
    }
    Figure {
        id: c.id.clone(),
        caption: format!(
            "Utilisation of each rule at every value of {} solved by `trackcheck tune`; the shaded range is where every deny rule passes.",
            t.key
        ),
        chart: c,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::figures::svg::tests::{reader, text_of, ticks, title};
    use crate::metrics::synthetic::rpfs_design;
    use crate::model::TrackKind;
    use crate::rules::eval::Verdict;
    use crate::rules::spec;

    const NAME_B: &str = "B <&>";

    /// Two designs (A floating-slab, B sleeper track) at 60, 90 and 120 km/h with known rail
    /// displacements (mm); A fails at 120 km/h.
    fn synthetic_sweep() -> (Sweep, Vec<Design>, [[f64; 3]; 2]) {
        let a = rpfs_design("A");
        let mut b = rpfs_design(NAME_B);
        b.kind = TrackKind::Sleeper;
        let mm = [[2.0, 3.0, 5.0], [1.0, 1.5, 2.5]];
        let mi = metrics::position("rail.displacement.max").unwrap();
        let mut points = Vec::new();
        for (d, design) in [&a, &b].into_iter().enumerate() {
            for (k, kmh) in [60.0, 90.0, 120.0].into_iter().enumerate() {
                let mut si = vec![None; metrics::METRICS.len()];
                si[mi] = Some(mm[d][k] * 1e-3);
                let fails = d == 0 && k == 2;
                points.push(super::super::Point {
                    design: design.name.clone(),
                    design_index: d,
                    speed: kmh / 3.6,
                    shown_speed: crate::report::Value::speed(kmh / 3.6),
                    metrics: vec![None; metrics::METRICS.len()],
                    metrics_si: si,
                    verdict: if fails { Verdict::Fail } else { Verdict::Pass },
                    failed: if fails { vec!["r".into()] } else { Vec::new() },
                });
            }
        }
        let sweep = Sweep {
            rule_files: vec!["test.yaml".into()],
            metric_ids: metrics::METRICS.iter().map(|m| m.id()).collect(),
            points,
        };
        (sweep, vec![a, b], mm)
    }

    /// Rule `r`: ≤ 4 mm on floating-slab track from 80 km/h; rule `s`: ≤ 6 mm everywhere;
    /// rule `t`: on another metric.
    fn rules() -> RuleSet {
        let rule = |id: &str, metric: &str, limit: &str, when: &str| {
            format!(
                "  - id: {id}\n    title: t\n    document: d\n    metric: {metric}\n    \
                 comparison: \"<=\"\n    limit: {limit}\n    severity: deny\n{when}    \
                 confidence: project\n    help: h\n"
            )
        };
        let text = format!(
            "schema: trackcheck-rules/1\ntitle: test\nrules:\n{}{}{}",
            rule(
                "r",
                "rail.displacement.max",
                "4 mm",
                "    when:\n      track: [floating-slab]\n      speed: {min: 80 km/h}\n"
            ),
            rule("s", "rail.displacement.max", "6 mm", ""),
            rule("t", "wheel.force.max", "200 kN", "")
        );
        spec::load(&[("test.yaml".into(), text)]).unwrap()
    }

    fn num(n: &roxmltree::Node, a: &str) -> f64 {
        n.attribute(a).unwrap().parse().unwrap()
    }

    /// Read back through the figure's own axes (its tick labels), every plotted point of each
    /// design is its (speed, value) of the sweep; the failing speed is crossed; each absolute
    /// rule on the metric is a line at its limit, over the speeds where it applies (rule `r`:
    /// the floating-slab design from 80 km/h, so 90–120 km/h; rule `s`: every speed), and a
    /// rule on another metric draws nothing.
    #[test]
    fn sweep_points_and_limits_land_where_the_data_say() {
        let (sweep, designs, mm) = synthetic_sweep();
        let fig = metric_vs_speed(&sweep, &designs, &rules(), "rail.displacement.max").unwrap();
        let text = fig.svg();
        let doc = roxmltree::Document::parse(&text).unwrap();
        let (xt, yt) = (ticks(&doc, true), ticks(&doc, false));
        let (fx, fy) = (reader(&xt), reader(&yt));
        let close = |a: f64, b: f64| (a - b).abs() < 0.01;

        let series: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("series"))
            .collect();
        assert_eq!(
            series.iter().map(title).collect::<Vec<_>>(),
            vec!["A", NAME_B]
        );
        for (d, g) in series.iter().enumerate() {
            let pts: Vec<(f64, f64)> = g
                .descendants()
                .filter(|n| n.attribute("class") == Some("marker"))
                .map(|c| (fx(num(&c, "data-x")), fy(num(&c, "data-y"))))
                .collect();
            assert_eq!(pts.len(), 3);
            for (k, (v, y)) in pts.into_iter().enumerate() {
                let kmh = [60.0, 90.0, 120.0][k];
                assert!(
                    close(v, kmh) && close(y, mm[d][k]),
                    "design {d}: ({v}, {y})"
                );
            }
        }

        let crosses: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("crosses"))
            .collect();
        assert_eq!(crosses.len(), 1);
        assert_eq!(title(&crosses[0]), "A: a deny rule on this metric fails");
        let x: Vec<_> = crosses[0]
            .descendants()
            .filter(|n| n.attribute("class") == Some("cross"))
            .collect();
        assert_eq!(x.len(), 1);
        assert!(close(fx(num(&x[0], "data-x")), 120.0) && close(fy(num(&x[0], "data-y")), 5.0));

        let limits: Vec<_> = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("limit"))
            .collect();
        assert_eq!(
            limits.iter().map(title).collect::<Vec<_>>(),
            vec!["limit ≤ 4.00 mm (rule r)", "limit ≤ 6.00 mm (rule s)"]
        );
        let line = |g: &roxmltree::Node| {
            let l = g.children().find(|c| c.has_tag_name("line")).unwrap();
            (
                fx(num(&l, "x1")),
                fx(num(&l, "x2")),
                fy(num(&l, "y1")),
                fy(num(&l, "y2")),
            )
        };
        let (a, b, y1, y2) = line(&limits[0]);
        assert!(close(a, 90.0) && close(b, 120.0) && close(y1, 4.0) && close(y2, 4.0));
        let (a, b, y1, _) = line(&limits[1]);
        assert!(close(a, 60.0) && close(b, 120.0) && close(y1, 6.0));

        assert!(text.contains("B &lt;&amp;&gt;"), "names escaped");
        assert_eq!(text_of(&doc, "x-label"), "train speed (km/h)");
        assert_eq!(
            text_of(&doc, "y-label"),
            "max rail displacement at a wheel (mm)"
        );
    }

    /// A metric without a value at any point, or not registered, gives no figure.
    #[test]
    fn no_values_no_figure() {
        let (sweep, designs, _) = synthetic_sweep();
        assert!(metric_vs_speed(&sweep, &designs, &rules(), "wheel.force.max").is_none());
        assert!(metric_vs_speed(&sweep, &designs, &rules(), "no.such.metric").is_none());
    }
}
