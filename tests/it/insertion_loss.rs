//! Insertion-loss rules and the `compare --figure` insertion-loss figure, end to end on the
//! one-wheel DBB and SSFS fixtures (100 Hz solver limit, about a second per solve). The rule
//! outcomes are checked against the insertion-loss tables `compare` reports and against
//! `metrics::insertion` computed here from independent solves, never against copied numbers.
//! See: issue 7.

use std::path::Path;

use assert_cmd::Command;
use serde_json::Value;
use trackcheck::fmt;
use trackcheck::metrics::insertion::{self, IlQuantity};
use trackcheck::pipeline::{self, Plan};
use trackcheck::report::{self, Format};
use trackcheck::rules::{Limit, RuleSet};

const DBB: &str = "tests/fixtures/sweep/dbb-one-wheel.yaml";
const SSFS: &str = "tests/fixtures/sweep/ssfs-one-wheel.yaml";
const RULES: &str = "tests/fixtures/rules/insertion-loss.yaml";

fn tc() -> Command {
    let mut c = Command::cargo_bin("trackcheck").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .env("COLUMNS", "100");
    c
}

/// The rule fixture, named as the command line names it (integration tests run in the
/// package root), so the reports of both say the same file.
fn rules() -> RuleSet {
    pipeline::load_rules(&[RULES.into()]).unwrap()
}

fn il_table(j: &Value, q: IlQuantity) -> &Value {
    j["insertion_loss"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["quantity"] == q.title())
        .unwrap_or_else(|| panic!("no insertion-loss table for {q:?}"))
}

/// The smallest insertion loss a reported table gives `design` over the bands `[lo, hi]`, and
/// its band.
fn table_min(table: &Value, design: &str, lo: f64, hi: f64) -> (f64, f64) {
    let col = table["designs"]
        .as_array()
        .unwrap()
        .iter()
        .position(|d| d == design)
        .unwrap();
    table["rows"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| {
            let b = r["band"]["value"].as_f64().unwrap();
            b >= lo * (1.0 - 1e-9) && b <= hi * (1.0 + 1e-9)
        })
        .filter_map(|r| {
            r["levels"][col]["value"]
                .as_f64()
                .map(|v| (v, r["band"]["value"].as_f64().unwrap()))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("bands in range")
}

fn finding<'a>(j: &'a Value, rule: &str, design: &str) -> &'a Value {
    j["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["rule"] == rule && f["design"] == design)
        .unwrap()
}

/// `compare` of DBB (baseline) and SSFS with insertion-loss rules: each SSFS finding's measured
/// value is the smallest insertion loss of the rule's bands in the reported insertion-loss
/// table, at that band, and equals `metrics::insertion::min_in_range` of independent solves;
/// the rule passes exactly when it reaches 10 dB (the fixture's ranges give one pass and one
/// fail). DBB is the reference: the rules are not evaluated on it (its insertion loss against
/// itself, 0 dB in every band of the table, says why); a range above the solver's frequency limit is skipped with the reason; `check` (no
/// baseline) skips every insertion-loss rule. Every report format states the requirement
/// (the Markdown report is also a snapshot).
#[test]
fn insertion_loss_rules_follow_the_reported_tables() {
    let dir = std::env::temp_dir().join(format!("trackcheck-il-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg_path = dir.join("il.svg");
    let o = tc()
        .args(["compare", DBB, SSFS, "--rules", RULES, "--format", "json"])
        .arg("--figure")
        .arg(&svg_path)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "SSFS fails one range: {err}");
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();

    // Independent solves for the library cross-check.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let loaded = pipeline::load_designs(&[root.join(DBB), root.join(SSFS)]).unwrap();
    let planned = loaded.designs.clone();
    let designs = loaded.into_designs();
    let solutions: Vec<_> = designs
        .iter()
        .map(|d| trackcheck::solve::solve(d).unwrap())
        .collect();
    let (dbb, ssfs) = (&designs[0].name, &designs[1].name);

    let set = rules();
    let mut outcomes = Vec::new();
    for r in &set.rules {
        let Limit::InsertionLoss {
            quantity,
            min_db,
            from_hz,
            to_hz,
        } = r.limit
        else {
            unreachable!("every fixture rule is an insertion-loss rule")
        };
        let f = finding(&j, &r.id, ssfs);
        if to_hz > 80.0 {
            assert_eq!(f["effect"], "skipped", "{}", r.id);
            assert!(
                f["reason"]
                    .as_str()
                    .unwrap()
                    .contains("solver.max-frequency"),
                "{f}"
            );
            continue;
        }
        let table = il_table(&j, quantity);
        let (min, band) = table_min(table, ssfs, from_hz, to_hz);
        let measured = f["measured"]["value"].as_f64().unwrap();
        assert!(
            (measured - min).abs() < 1e-4,
            "{}: {measured} vs {min}",
            r.id
        );
        assert_eq!(
            f["insertion_loss"]["worst_band"]["value"].as_f64(),
            Some(band)
        );
        assert_eq!(f["insertion_loss"]["worst_band"]["unit"], "Hz");
        let passes = min >= min_db;
        assert_eq!(f["status"] == "fail", !passes, "{}: {f}", r.id);
        let u = f["utilisation"].as_f64().unwrap();
        assert!((u - 10f64.powf((min_db - measured) / 20.0)).abs() < 1e-4 * u);
        // The library's insertion loss of independent solves gives the same worst band.
        let il = insertion::of_designs(
            quantity,
            (&designs[0], &solutions[0]),
            (&designs[1], &solutions[1]),
        )
        .unwrap();
        let (lib_min, lib_band) = insertion::min_in_range(&il, from_hz, to_hz).unwrap();
        assert!((lib_min - measured).abs() < 1e-4, "{lib_min} vs {measured}");
        assert_eq!(lib_band, band);
        outcomes.push(passes);

        // The reference: not evaluated, with the reason; 0 dB against itself in the table.
        let b = finding(&j, &r.id, dbb);
        assert_eq!(b["effect"], "reference");
        assert!(b["measured"].is_null());
        assert!(
            b["reason"].as_str().unwrap().contains("reference design"),
            "{b}"
        );
        let col = table["designs"]
            .as_array()
            .unwrap()
            .iter()
            .position(|d| d == dbb.as_str())
            .unwrap();
        for row in table["rows"].as_array().unwrap() {
            assert_eq!(row["levels"][col]["value"].as_f64(), Some(0.0), "{row}");
        }
    }
    assert!(
        outcomes.contains(&true) && outcomes.contains(&false),
        "the fixture's ranges should give one pass and one fail: {outcomes:?}"
    );

    // Every format states the requirement and the worst band (the pipeline's report of the
    // same solves, judged as `compare` judges them).
    let plan = Plan::compare(planned, set.clone(), 0);
    let rep = pipeline::judge(&plan, solutions.clone()).unwrap().report;
    let required = "IL ≥ 10.0 dB in every band 31.5–80 Hz";
    let worst = rep.finding("bearing-il-31-80", ssfs).unwrap();
    let band = worst
        .insertion_loss
        .as_ref()
        .unwrap()
        .worst_band
        .text
        .clone();
    for format in [
        Format::Table,
        Format::Markdown,
        Format::Csv,
        Format::Json,
        Format::Html,
        Format::Latex,
    ] {
        let mut out = Vec::new();
        format.emit(&rep, &Default::default(), &mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let flat = text.split_whitespace().collect::<Vec<_>>().join(" ");
        let (want_req, want_band) = match format {
            Format::Latex => (fmt::escape::latex(required), fmt::escape::latex(&band)),
            Format::Html => (fmt::escape::html(required), band.clone()),
            _ => (required.to_string(), band.clone()),
        };
        assert!(flat.contains(&want_req), "{format:?}: no `{want_req}`");
        assert!(
            flat.contains(&format!("worst band {want_band}")),
            "{format:?}: no worst band {want_band}"
        );
        if format == Format::Markdown {
            // The user-visible text of insertion-loss findings, for review.
            insta::assert_snapshot!("insertion_loss_compare_markdown", text);
        }
    }

    // `check` has no baseline: insertion-loss rules are skipped with the reason.
    let o = tc()
        .args(["check", SSFS, "--rules", RULES, "--format", "json"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    for f in j["findings"].as_array().unwrap() {
        assert_eq!(f["effect"], "skipped", "{f}");
        assert!(f["reason"].as_str().unwrap().contains("no baseline"), "{f}");
    }

    check_figure(
        &std::fs::read_to_string(&svg_path).unwrap(),
        &rep,
        ssfs,
        dbb,
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Axis map of a figure from its tick labels: value = a + b·coordinate (on log10 of the value
/// for a logarithmic axis), fitted through the first and last tick.
fn axis_map(ticks: &[(f64, f64)], log: bool) -> impl Fn(f64) -> f64 {
    let t = |v: f64| if log { v.log10() } else { v };
    let (p0, v0) = ticks[0];
    let (p1, v1) = ticks[ticks.len() - 1];
    let b = (t(v1) - t(v0)) / (p1 - p0);
    let a = t(v0) - b * p0;
    move |p: f64| {
        let v = a + b * p;
        if log { 10f64.powf(v) } else { v }
    }
}

fn num(n: &roxmltree::Node, attr: &str) -> f64 {
    n.attribute(attr).unwrap().parse().unwrap()
}

fn title(n: &roxmltree::Node) -> String {
    n.children()
        .find(|c| c.has_tag_name("title"))
        .and_then(|t| t.text())
        .unwrap_or_default()
        .to_string()
}

/// The figure of `compare --figure`: one series per design against the baseline (none for the
/// baseline), whose points read back through the axes give the reported insertion loss at
/// each band's centre on a logarithmic axis; the 0 dB line; and each bearing-force rule's
/// required IL as a line at 10 dB from the lower edge of its first band to the upper edge of
/// its last.
fn check_figure(svg: &str, rep: &report::Report, design: &str, baseline: &str) {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let root = doc.root_element();
    assert_eq!(root.attribute("id"), Some("fig-insertion-loss"));
    let labels = root
        .descendants()
        .find(|n| n.attribute("class") == Some("tick-labels"))
        .unwrap();
    let mut xt = Vec::new();
    let mut yt = Vec::new();
    for t in labels.children().filter(|n| n.has_tag_name("text")) {
        let v: f64 = t.text().unwrap().replace('−', "-").parse().unwrap();
        if t.attribute("text-anchor") == Some("middle") {
            xt.push((num(&t, "x"), v));
        } else {
            // Labels sit 4 px below their grid line.
            yt.push((num(&t, "y") - 4.0, v));
        }
    }
    assert!(xt.len() >= 3 && yt.len() >= 3, "{xt:?} {yt:?}");
    // Log axis: 1-2-5 ticks.
    assert!(xt.iter().all(|(_, v)| {
        let m = v / 10f64.powf(v.log10().floor());
        [1.0, 2.0, 5.0].iter().any(|x| (m - x).abs() < 1e-9)
    }));
    let fx = axis_map(&xt, true);
    let fy = axis_map(&yt, false);

    let series: Vec<_> = root
        .descendants()
        .filter(|n| n.attribute("class") == Some("series"))
        .collect();
    assert_eq!(
        series.len(),
        1,
        "one series per design other than the baseline"
    );
    assert_eq!(title(&series[0]), format!("{design} vs {baseline}"));
    let points: Vec<(f64, f64)> = series[0]
        .descendants()
        .filter(|n| n.attribute("class") == Some("marker"))
        .map(|c| (fx(num(&c, "data-x")), fy(num(&c, "data-y"))))
        .collect();
    let table = rep
        .insertion_loss
        .iter()
        .find(|t| t.quantity == IlQuantity::BearingForce.title())
        .unwrap();
    let col = table.designs.iter().position(|d| d == design).unwrap();
    let reported: Vec<(f64, f64)> = table
        .rows
        .iter()
        .filter_map(|r| r.levels[col].as_ref().map(|v| (r.band_hz, v.value)))
        .collect();
    assert_eq!(points.len(), reported.len());
    for ((f, il), (band, value)) in points.iter().zip(&reported) {
        let centre = insertion::exact_centre_hz(*band).unwrap();
        assert!((f / centre - 1.0).abs() < 0.005, "{f} Hz vs band {band}");
        assert!((il - value).abs() < 0.02, "{band} Hz: {il} vs {value}");
    }

    let limits: Vec<_> = root
        .descendants()
        .filter(|n| n.attribute("class") == Some("limit"))
        .collect();
    let line = |t: &str| {
        let g = limits
            .iter()
            .find(|g| title(g).contains(t))
            .unwrap_or_else(|| panic!("no limit line `{t}`"));
        g.children().find(|c| c.has_tag_name("line")).unwrap()
    };
    let zero = line("0 dB: same as");
    assert!(fy(num(&zero, "y1")).abs() < 0.02);
    let edge = 10f64.powf(0.05);
    for (rule, lo, hi) in [
        ("bearing-il-31-80", 31.5, 80.0),
        ("bearing-il-50-80", 50.0, 80.0),
    ] {
        let l = line(&format!("(rule {rule})"));
        assert!(
            title(limits.iter().find(|g| title(g).contains(rule)).unwrap())
                .contains("required IL ≥ 10.0 dB")
        );
        assert!((fy(num(&l, "y1")) - 10.0).abs() < 0.02, "{rule}");
        assert_eq!(num(&l, "y1"), num(&l, "y2"));
        let (a, b) = (fx(num(&l, "x1")), fx(num(&l, "x2")));
        let want_a = insertion::exact_centre_hz(lo).unwrap() / edge;
        let want_b = insertion::exact_centre_hz(hi).unwrap() * edge;
        assert!((a / want_a - 1.0).abs() < 0.005, "{rule}: {a} vs {want_a}");
        assert!((b / want_b - 1.0).abs() < 0.005, "{rule}: {b} vs {want_b}");
    }
    // No girder-acceleration rule on the bearing-force figure.
    assert!(!limits.iter().any(|g| title(g).contains("girder-il")));
}
