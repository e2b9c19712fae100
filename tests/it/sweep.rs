//! Speed sweeps and `tune` against independent single solves.

use std::path::Path;

use trackcheck::metrics;
use trackcheck::rules::spec;
use trackcheck::sweep::{self, tune};

fn load(path: &str) -> trackcheck::model::Design {
    trackcheck::input::load_design(Path::new(path))
        .expect("design loads")
        .design
}

/// The wheel/rail force maximum of a sweep at each speed is the maximum of a single-speed
/// solve of the same design with that speed written into it (Sheng's ballasted track: one
/// wheel on rigid ground, cheap). The sweep changes nothing but the speed, and the force
/// grows with speed over this range (irregularity excitation at c/λ), as it must.
#[test]
fn sweep_wheel_force_equals_single_speed_solves() {
    let design = load("presets/sheng2007-ballasted.yaml");
    let speeds = sweep::parse_speeds("72,108,144").unwrap();
    let rules = spec::default_rules();
    // Any memory: the solves run side by side.
    let sw = sweep::sweep(
        std::slice::from_ref(&design),
        &speeds,
        &rules,
        u64::MAX,
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(sw.points.len(), 3);
    let force = metrics::find("wheel.force.max").unwrap();
    let mi = sw
        .metric_ids
        .iter()
        .position(|id| *id == "wheel.force.max")
        .unwrap();
    for (p, &v) in sw.points.iter().zip(&speeds) {
        assert_eq!(p.speed, v, "points in input order");
        let mut single = design.clone();
        single.train.speed = v;
        let s = trackcheck::solve::solve(&single).unwrap();
        let expected = force.measure(&single, &s).unwrap().value;
        let got = p.metrics_si[mi].unwrap();
        assert!(
            (got - expected).abs() <= 1e-9 * expected,
            "{} km/h: {got} vs {expected}",
            v * 3.6
        );
        // Static wheel load 100 kN: the dynamic maximum exceeds it.
        assert!(got > 100e3);
    }
}

/// `tune` of the SSFS support stiffness against the 4 mm rail-displacement rule: softer
/// supports deflect the rail more, so the rule passes above a stiffness bound. Solves just
/// inside and just outside the reported lower bound (±1 % beyond its bracket) agree with it:
/// the rail displacement is at most 4 mm inside and above it outside.
///
/// To keep CI time low the design is the SSFS preset with one 100 kN wheel instead of the
/// 16-wheel train, a 4-span ring and a 100 Hz solver limit
/// (tests/fixtures/sweep/ssfs-one-wheel.yaml): the bound moves with the load, but the test is
/// about the search, which is the same for any design. The README benchmark uses the full
/// preset.
#[test]
fn tune_support_stiffness_bound_agrees_with_solves() {
    let design = load("tests/fixtures/sweep/ssfs-one-wheel.yaml");
    let text = std::fs::read_to_string("tests/fixtures/sweep/rail-displacement-4mm.yaml").unwrap();
    let rules = spec::load(&[("rail-displacement-4mm.yaml".into(), text)]).unwrap();
    let limit = match rules.rules[0].limit {
        trackcheck::rules::Limit::Absolute { value } => value,
        _ => unreachable!("the fixture's limit is absolute"),
    };
    assert_eq!(limit, 4e-3);
    let (param, lo, hi) = tune::parse_vary("slab-support.stiffness=2e6:3e7").unwrap();
    let settings = tune::Settings {
        samples: 3,
        tolerance: 0.05,
        refine: false,
    };
    let t = tune::tune(&design, param, lo, hi, &rules, None, settings, &mut |_| {}).unwrap();
    let (lower, upper) = t.range.expect("the stiff end passes");
    assert!(!t.non_monotonic);
    assert_eq!(upper.passing, 3e7);
    assert_eq!(upper.failing, None);
    let fail = lower.failing.expect("the soft end fails");
    assert!(
        fail < lower.passing && lower.passing - fail <= 0.05 * lower.passing,
        "{lower:?}"
    );
    assert_eq!(lower.limited_by, vec!["rail-displacement".to_string()]);

    let disp = metrics::find(rules.rules[0].metric).unwrap();
    let at = |k: f64| {
        let mut d = design.clone();
        d.support.as_mut().unwrap().stiffness = k;
        let s = trackcheck::solve::solve(&d).unwrap();
        disp.measure(&d, &s).unwrap().value
    };
    let inside = at(lower.passing * 1.01);
    let outside = at(fail * 0.99);
    assert!(inside <= limit, "inside the bound: {inside} m");
    assert!(outside > limit, "outside the bound: {outside} m");
}

fn tc() -> assert_cmd::Command {
    let mut c = assert_cmd::Command::cargo_bin("trackcheck").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .env("COLUMNS", "100");
    c
}

/// `trackcheck sweep` stdout (table) for the cheap Sheng track at three speeds with a strict
/// unloading-rate rule: the rate grows with speed, 144 km/h fails (marked ✗, rule named) and
/// the exit code is 1. At 80, 100 and 160 columns no line is wider than the terminal (the
/// metrics-against-speed table is split into blocks of speeds that fit). With stderr a pipe,
/// no progress is written: no `\r` or escape sequence. See: issues 7 and 14.
#[test]
fn sweep_cli_table() {
    for width in [80, 100, 160] {
        let o = tc()
            .env("COLUMNS", width.to_string())
            .args([
                "sweep",
                "presets/sheng2007-ballasted.yaml",
                "--speed",
                "36,72,144",
                "--rules",
                "tests/fixtures/sweep/sheng-unloading-strict.yaml",
            ])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        let out = String::from_utf8(o.stdout).unwrap();
        let err = String::from_utf8(o.stderr).unwrap();
        assert!(!err.contains('\r') && !err.contains('\x1b'), "{err:?}");
        let fails: Vec<&str> = out.lines().filter(|l| l.contains("FAIL")).collect();
        assert_eq!(fails.len(), 1, "{out}");
        assert!(fails[0].contains("144 km/h") && fails[0].contains("wheel-unloading"));
        for line in out.lines() {
            assert!(line.chars().count() <= width, "{width}: {line}");
        }
        // Every speed's column appears, whatever the blocks.
        for v in ["36.0 km/h", "72.0 km/h", "144 km/h ✗"] {
            assert!(out.contains(v), "{v} missing at {width}");
        }
        let name = match width {
            100 => "sweep_cli_table".to_string(),
            w => format!("sweep_cli_table_{w}"),
        };
        insta::assert_snapshot!(name, out);
    }
}

/// Reads `(coordinate, value)` pairs of the x (`text-anchor="middle"`) or y tick labels.
fn ticks(doc: &roxmltree::Document, x: bool) -> Vec<(f64, f64)> {
    let labels = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("tick-labels"))
        .unwrap();
    labels
        .children()
        .filter(|n| n.has_tag_name("text"))
        .filter(|t| (t.attribute("text-anchor") == Some("middle")) == x)
        .map(|t| {
            let pos: f64 = t
                .attribute(if x { "x" } else { "y" })
                .unwrap()
                .parse()
                .unwrap();
            let v: f64 = t.text().unwrap().replace('−', "-").parse().unwrap();
            // y labels sit 4 px below their grid line.
            (if x { pos } else { pos - 4.0 }, v)
        })
        .collect()
}

/// `trackcheck tune` stdout (table) on the one-wheel SSFS fixture (3 samples, 5 % tolerance:
/// eight cheap solves), and its `--figure`: the rule's utilisation series has one point per
/// value solved, in order of value; the utilisation = 1 line reads back as 1 through the y axis;
/// the shaded passing range reads back, through the logarithmic x axis, as the bounds the
/// table reports. See: issue 7.
#[test]
fn tune_cli_table_and_figure() {
    let dir = std::env::temp_dir().join(format!("trackcheck-tune-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("u.svg");
    let o = tc()
        .args([
            "tune",
            "tests/fixtures/sweep/ssfs-one-wheel.yaml",
            "--vary",
            "support.stiffness=2e6:3e7",
            "--rules",
            "tests/fixtures/sweep/rail-displacement-4mm.yaml",
            "--samples",
            "3",
            "--tolerance",
            "0.05",
            "--no-refine",
        ])
        .arg("--figure")
        .arg(&svg)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    let out = String::from_utf8(o.stdout).unwrap();
    insta::assert_snapshot!("tune_cli_table", out);

    // The bounds as the table states them, in MN/m.
    let line = out
        .lines()
        .find(|l| l.starts_with("Every deny rule passes"))
        .unwrap();
    let bounds: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(bounds.len(), 2, "{line}");
    let solved = out.lines().filter(|l| l.contains(" MN/m ┆")).count();

    let text = std::fs::read_to_string(&svg).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let title = |n: &roxmltree::Node| {
        n.children()
            .find(|c| c.has_tag_name("title"))
            .and_then(|t| t.text())
            .unwrap_or_default()
            .to_string()
    };
    let num = |n: &roxmltree::Node, a: &str| -> f64 { n.attribute(a).unwrap().parse().unwrap() };
    let map = |t: &[(f64, f64)], log: bool| {
        let f = |v: f64| if log { v.log10() } else { v };
        let ((p0, v0), (p1, v1)) = (t[0], t[t.len() - 1]);
        let b = (f(v1) - f(v0)) / (p1 - p0);
        let a = f(v0) - b * p0;
        move |p: f64| {
            let v = a + b * p;
            if log { 10f64.powf(v) } else { v }
        }
    };
    let fx = map(&ticks(&doc, true), true);
    let fy = map(&ticks(&doc, false), false);

    let series: Vec<_> = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("series"))
        .collect();
    assert_eq!(series.len(), 1);
    assert_eq!(title(&series[0]), "rail-displacement");
    let xs: Vec<f64> = series[0]
        .descendants()
        .filter(|n| n.attribute("class") == Some("marker"))
        .map(|c| fx(num(&c, "data-x")))
        .collect();
    assert_eq!(xs.len(), solved, "one point per value solved");
    assert!(xs.windows(2).all(|w| w[0] < w[1]));
    assert!((xs[0] / 2.0 - 1.0).abs() < 0.01 && (xs[xs.len() - 1] / 30.0 - 1.0).abs() < 0.01);

    let limit = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("limit"))
        .unwrap();
    assert!(title(&limit).contains("utilisation = 1"));
    let l = limit.children().find(|c| c.has_tag_name("line")).unwrap();
    assert!((fy(num(&l, "y1")) - 1.0).abs() < 0.005);

    let shade = doc
        .descendants()
        .find(|n| n.attribute("class") == Some("shade"))
        .expect("the passing range is shaded");
    let r = shade.children().find(|c| c.has_tag_name("rect")).unwrap();
    let (a, b) = (fx(num(&r, "x")), fx(num(&r, "x") + num(&r, "width")));
    // The table's bounds have three significant figures.
    assert!((a / bounds[0] - 1.0).abs() < 0.005, "{a} vs {}", bounds[0]);
    assert!((b / bounds[1] - 1.0).abs() < 0.005, "{b} vs {}", bounds[1]);
    std::fs::remove_dir_all(&dir).ok();
}

/// `sweep --help` and `tune --help` (user-visible text, for review: the `--figure` options).
#[test]
fn sweep_and_tune_help() {
    for cmd in ["sweep", "tune"] {
        let o = tc().args([cmd, "--help"]).output().unwrap();
        assert_eq!(o.status.code(), Some(0));
        let out = String::from_utf8(o.stdout).unwrap();
        assert!(out.contains("--figure <FILE.svg>"), "{out}");
        insta::assert_snapshot!(format!("help_{cmd}"), out);
    }
}
