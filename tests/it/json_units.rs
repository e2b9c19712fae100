//! Units in every command's JSON (issue 14: "the same units in every command, SI, with a
//! `unit` field"). Every number of every `--format json` output is one of:
//!
//! - the `value` of an object whose `unit` is an SI unit of the fixed list [`SI_UNITS`] (a
//!   `{value, unit, text}` value; the solve summary's metric rows carry `unit` and `value` the
//!   same way);
//! - a count (a plain non-negative integer: ranks, indices, spans, steps, bytes; a dry run's
//!   modelled operation counts need not be whole);
//! - a utilisation (measured over limit, a pure number: `utilisation`, `worst_utilisation`,
//!   `warn_at`, a tune's `objective`);
//! - a coordinate of a structured location (`x` in m, `t` in s, `band_hz` in Hz: the shape the
//!   issue gives, `{wheel: 16, x: 0.32, t: 0.519}`);
//! - a tune's parameter values, which share the document's one `unit` (the parameter's SI
//!   unit, `N/m`).
//!
//! Any other number fails, so a field added without a unit is caught. Known values check the
//! conversion: the 4 mm rail displacement limit is `0.004 m`, 120 km/h is `33.3333 m/s`.

use assert_cmd::Command;
use serde_json::Value;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const SHENG: &str = "presets/sheng2007-ballasted.yaml";
const DBB: &str = "tests/fixtures/sweep/dbb-one-wheel.yaml";
const SSFS: &str = "tests/fixtures/sweep/ssfs-one-wheel.yaml";

/// The SI units a JSON value may carry (docs/user-guide.md, "JSON"): length, force,
/// acceleration, level, pure number, speed, frequency, time, wavenumber.
const SI_UNITS: [&str; 9] = ["m", "N", "m/s²", "dB", "1", "m/s", "Hz", "s", "rad/m"];

/// Counts: plain non-negative integers.
const COUNTS: &[&str] = &[
    "rank",
    "judged",
    "index",
    "bands_judged",
    "line",
    "exit_code",
    "failures",
    "warnings",
    "cases",
    "shown",
    "ring_spans",
    "harmonics",
    "frequency_points",
    "iterations",
    "observed_span",
    "steps",
    "dofs",
    "bandwidth",
    "wheels",
    "threads",
    "realisations",
    "nearest",
    "cell_unknowns",
    "band",
    "bytes",
    "peak_bytes",
    "max_memory_bytes",
];

/// A dry run's modelled operation counts (`estimate.work`): non-negative, not whole numbers.
const OPERATIONS: &[&str] = &["setup", "per_iteration", "passage", "bound"];

/// Utilisations: a value over its limit, a pure number by definition.
const UTILISATIONS: &[&str] = &["utilisation", "worst_utilisation", "warn_at", "objective"];

/// The coordinates of a structured location, with their fixed SI units (m, s, Hz).
const LOCATION: &[&str] = &["x", "t", "band_hz"];

/// Runs the binary with `--format json` and returns the exit code and the JSON.
fn json(args: &[&str]) -> (i32, Value) {
    let o = Command::cargo_bin("trackcheck")
        .unwrap()
        .current_dir(ROOT)
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let text = String::from_utf8(o.stdout).unwrap();
    let v = serde_json::from_str(&text).unwrap_or_else(|e| {
        panic!(
            "{args:?}: not JSON ({e}):\n{text}\n{}",
            String::from_utf8_lossy(&o.stderr)
        )
    });
    (o.status.code().unwrap(), v)
}

/// Every number of `doc` that breaks the rules of this module, as `path: why`. `shared` names
/// the members whose numbers take the document's top-level `unit` (a tune's parameter values).
fn unit_errors(doc: &Value, shared: &[&str]) -> Vec<String> {
    fn walk(
        v: &Value,
        path: &str,
        key: &str,
        parent: Option<&serde_json::Map<String, Value>>,
        cx: &Cx,
        errors: &mut Vec<String>,
    ) {
        match v {
            Value::Object(m) => {
                for (k, x) in m {
                    walk(x, &format!("{path}.{k}"), k, Some(m), cx, errors);
                }
            }
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    // An array's numbers are judged by the array's own key.
                    walk(x, &format!("{path}[{i}]"), key, parent, cx, errors);
                }
            }
            Value::Number(n) => {
                let x = n.as_f64().unwrap();
                let unit = parent.and_then(|m| m.get("unit")).and_then(Value::as_str);
                let ok = if let (Some(u), "value") = (unit, key) {
                    let text_ok = parent
                        .and_then(|m| m.get("text"))
                        .is_none_or(|t| t.is_string());
                    (SI_UNITS.contains(&u) || cx.shared_unit_covers(path, key)) && text_ok
                } else if COUNTS.contains(&key) {
                    x >= 0.0 && x.fract() == 0.0
                } else if OPERATIONS.contains(&key) {
                    x >= 0.0 && path.contains(".work.")
                } else if UTILISATIONS.contains(&key) {
                    true
                } else if LOCATION.contains(&key) {
                    path.contains(".location.")
                } else {
                    cx.shared_unit_covers(path, key)
                };
                if !ok {
                    errors.push(format!("{path} = {x} (unit {unit:?})"));
                }
            }
            _ => {}
        }
    }
    struct Cx<'a> {
        shared: &'a [&'a str],
        root_unit: Option<&'a str>,
    }
    impl Cx<'_> {
        fn shared_unit_covers(&self, path: &str, key: &str) -> bool {
            self.root_unit.is_some()
                && self
                    .shared
                    .iter()
                    .any(|s| key == *s || path.starts_with(&format!("$.{s}")))
        }
    }
    let cx = Cx {
        shared,
        root_unit: doc.get("unit").and_then(Value::as_str),
    };
    let mut errors = Vec::new();
    walk(doc, "$", "", None, &cx, &mut errors);
    errors
}

/// Asserts that every number of `doc` follows the rules of this module, and that the document
/// validates against its shipped schema.
fn assert_si(what: &str, schema: &str, doc: &Value) {
    let errors = unit_errors(doc, &[]);
    assert!(
        errors.is_empty(),
        "{what}: numbers without an SI unit:\n{}",
        errors.join("\n")
    );
    validate(schema, doc);
}

/// Validates `doc` against `schemas/FILE`.
fn validate(file: &str, doc: &Value) {
    let schema: Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{ROOT}/schemas/{file}")).unwrap())
            .unwrap();
    let v = jsonschema::validator_for(&schema).expect("a valid JSON Schema");
    let errors: Vec<String> = v
        .iter_errors(doc)
        .map(|e| format!("{e} at {}", e.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{file}:\n{}", errors.join("\n"));
}

/// Every `{value, unit}` object of `doc`.
fn values(doc: &Value) -> Vec<&serde_json::Map<String, Value>> {
    let mut out = Vec::new();
    fn go<'a>(v: &'a Value, out: &mut Vec<&'a serde_json::Map<String, Value>>) {
        match v {
            Value::Object(m) => {
                if m.contains_key("value") && m.contains_key("unit") {
                    out.push(m);
                }
                m.values().for_each(|x| go(x, out));
            }
            Value::Array(a) => a.iter().for_each(|x| go(x, out)),
            _ => {}
        }
    }
    go(doc, &mut out);
    out
}

/// The walker is not vacuous: a bare quantity, a display unit and a number beside no unit are
/// each caught, and the module's list is the library's.
#[test]
fn the_unit_check_catches_bare_and_display_units() {
    assert_eq!(SI_UNITS, trackcheck::report::SI_UNITS);
    let good = serde_json::json!({"a": {"value": 0.004, "unit": "m", "text": "4.00 mm"},
        "rank": 1, "utilisation": 0.5, "location": {"x": 0.3, "t": 0.1, "index": 2}});
    assert_eq!(unit_errors(&good, &[]), Vec::<String>::new());
    for bad in [
        serde_json::json!({"speed": 33.3}),
        serde_json::json!({"a": {"value": 4.0, "unit": "mm", "text": "4.00 mm"}}),
        serde_json::json!({"a": {"value": 120.0, "unit": "km/h"}}),
        serde_json::json!({"worst_band_hz": 31.5}),
        serde_json::json!({"rank": 1.5}),
        serde_json::json!({"x": 0.3}),
    ] {
        assert_eq!(unit_errors(&bad, &[]).len(), 1, "{bad}");
    }
}

/// `check`: the report's designs, rules, findings and metrics; the 4 mm limit of the shipped
/// rail-displacement rule is 0.004 m in `rules[]`, and the design's 144 km/h is 40 m/s.
#[test]
fn check_report_is_si() {
    let (_, j) = json(&["check", SHENG]);
    assert_si("check", "report.schema.json", &j);
    let d = &j["designs"][0]["speed"];
    assert_eq!(d["unit"], "m/s", "{d}");
    assert_eq!(d["value"], 40.0, "{d}");
    assert_eq!(d["text"], "144 km/h", "{d}");
    let rule = j["rules"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "rail-displacement")
        .unwrap();
    assert_eq!(rule["unit"], "m");
    assert_eq!(rule["limit"]["kind"], "absolute");
    assert_eq!(rule["limit"]["value"]["value"], 0.004, "{rule}");
    assert_eq!(rule["limit"]["value"]["unit"], "m");
    assert_eq!(rule["limit"]["value"]["text"], "4.00 mm");
    // Every rule's unit is SI, never the display unit of the tables (`mm`, `kN`, `%`).
    for r in j["rules"].as_array().unwrap() {
        assert!(SI_UNITS.contains(&r["unit"].as_str().unwrap()), "{r}");
    }
}

/// `compare` with relative and insertion-loss rules: reductions are fractions of unit 1, band
/// centres are Hz values, and each rule's limit is SI (10 % is 0.1, 10 dB is 10 dB over
/// 31.5–80 Hz).
#[test]
fn compare_report_is_si() {
    let (_, j) = json(&[
        "compare",
        SHENG,
        "tests/fixtures/rules/sheng-soft.yaml",
        "--rules",
        "tests/fixtures/rules/relative.yaml",
    ]);
    assert_si("compare (relative)", "report.schema.json", &j);
    let red = j["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find_map(|f| f["reduction"].as_object())
        .expect("a reduction finding");
    assert_eq!(red["achieved"]["unit"], "1");
    assert_eq!(red["required"]["unit"], "1");
    let a = red["achieved"]["value"].as_f64().unwrap();
    let pct: f64 = red["achieved"]["text"]
        .as_str()
        .unwrap()
        .trim_end_matches(" %")
        .parse()
        .unwrap();
    assert!(
        (a * 100.0 - pct).abs() <= 0.05 + 1e-3 * pct.abs(),
        "{red:?}"
    );

    let (_, j) = json(&[
        "compare",
        DBB,
        SSFS,
        "--rules",
        "tests/fixtures/rules/insertion-loss.yaml",
    ]);
    assert_si("compare (insertion loss)", "report.schema.json", &j);
    let rule = j["rules"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "bearing-il-31-80")
        .unwrap();
    let l = &rule["limit"];
    assert_eq!(l["kind"], "insertion-loss");
    assert_eq!(
        (&l["value"]["value"], &l["value"]["unit"]),
        (&10.0.into(), &"dB".into())
    );
    assert_eq!(
        (&l["from"]["value"], &l["from"]["unit"]),
        (&31.5.into(), &"Hz".into())
    );
    assert_eq!(
        (&l["to"]["value"], &l["to"]["unit"]),
        (&80.0.into(), &"Hz".into())
    );
    let band = &j["bands"][0]["rows"][0]["band"];
    assert_eq!(band["unit"], "Hz", "{band}");
    let worst = j["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find_map(|f| f["insertion_loss"].as_object())
        .expect("an insertion-loss finding");
    assert_eq!(worst["worst_band"]["unit"], "Hz");
    // A nominal one-third-octave centre between the rule's bands.
    let hz = worst["worst_band"]["value"].as_f64().unwrap();
    assert!((31.5..=80.0).contains(&hz), "{hz}");
}

/// Load cases (one design, two speeds, one case): the design's own speed is replaced by the
/// cases' speeds, given in m/s (20 and 30 m/s, 72 and 108 km/h).
#[test]
fn load_case_report_is_si() {
    let dir = std::env::temp_dir().join(format!("trackcheck-json-units-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = dir.join("cases.yaml");
    std::fs::write(
        &cases,
        "schema: trackcheck-cases/1\nname: two-speeds\nspeeds: [72 km/h, 30 m/s]\ncases:\n  \
         - name: sine\n    irregularity:\n      sine: {amplitude: 50 um, wavelength: 0.6 m}\n",
    )
    .unwrap();
    let (_, j) = json(&["check", SHENG, "--cases", cases.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).ok();
    assert_si("check --cases", "report.schema.json", &j);
    assert!(j["designs"][0]["speed"].is_null(), "{}", j["designs"][0]);
    let speeds: Vec<(f64, &str, &str)> = j["load_cases"]["speeds"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            (
                s["value"].as_f64().unwrap(),
                s["unit"].as_str().unwrap(),
                s["text"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        speeds,
        [(20.0, "m/s", "72.0 km/h"), (30.0, "m/s", "108 km/h")]
    );
}

/// A random irregularity (3 realisations of a spectrum): each realisation's value and the
/// statistics are SI values too, and the report validates against its schema.
#[test]
fn random_irregularity_report_is_si() {
    let dir = std::env::temp_dir().join(format!("trackcheck-json-random-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let design = dir.join("sheng-random.yaml");
    std::fs::write(
        &design,
        "extends: sheng2007-ballasted\nname: sheng-random\nirregularity:\n  spectrum:\n    \
         name: german-low\n    band: {from: 0.2 m, to: 0.6 m}\n    realisations: 3\n    \
         seed: 1\n",
    )
    .unwrap();
    let (_, j) = json(&["check", design.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).ok();
    assert_si("check (random irregularity)", "report.schema.json", &j);
    let f = j["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["rule"] == "wheel-unloading")
        .unwrap();
    let st = &f["statistic"];
    assert_eq!(st["realisations"], 3, "{st}");
    assert_eq!(st["values"].as_array().unwrap().len(), 3);
    assert!(
        st["values"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v["unit"] == "1")
    );
    let cell = j["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["id"] == "wheel.force.max")
        .unwrap();
    assert_eq!(cell["values"][0]["statistic"]["mean"]["unit"], "N");
}

/// `solve`, `solve --dry-run`, `sweep` (120 km/h is 33.3333 m/s), `tune` and `verify`.
#[test]
fn study_commands_are_si() {
    let (_, j) = json(&["solve", SHENG]);
    assert_si("solve", "solve.schema.json", &j);
    assert_eq!(
        (&j["speed"]["value"], &j["speed"]["unit"]),
        (&40.0.into(), &"m/s".into())
    );
    assert_eq!(
        (&j["span"]["value"], &j["span"]["unit"]),
        (&0.6.into(), &"m".into())
    );
    // f₀ = c/L = 40/0.6 Hz.
    let f0 = j["solver"]["span_frequency"]["value"].as_f64().unwrap();
    assert!((f0 - 40.0 / 0.6).abs() < 1e-3, "{f0}");
    assert_eq!(j["solver"]["span_frequency"]["unit"], "Hz");
    let (_, j) = json(&["solve", SHENG, "--dry-run"]);
    assert_si("solve --dry-run", "estimate.schema.json", &j);

    let (_, j) = json(&["sweep", SHENG, "--speed", "120"]);
    assert_si("sweep", "sweep.schema.json", &j);
    let v = &j["points"][0]["speed"];
    assert_eq!(v["unit"], "m/s", "{v}");
    assert!(
        (v["value"].as_f64().unwrap() - 120.0 / 3.6).abs() < 1e-4,
        "{v}"
    );
    assert_eq!(v["text"], "120 km/h");

    let (_, j) = json(&[
        "tune",
        SSFS,
        "--vary",
        "support.stiffness=2e6:3e7",
        "--rules",
        "tests/fixtures/sweep/rail-displacement-4mm.yaml",
        "--samples",
        "3",
        "--tolerance",
        "0.05",
        "--no-refine",
    ]);
    assert_eq!(j["unit"], "N/m");
    let errors = unit_errors(&j, &["range", "best", "samples"]);
    assert!(errors.is_empty(), "tune:\n{}", errors.join("\n"));
    validate("tune.schema.json", &j);

    let (_, j) = json(&["verify", SHENG, "--lead-wheel-only"]);
    assert_si("verify", "verify.schema.json", &j);
    assert_eq!(j["tolerance"]["unit"], "1");
    assert_eq!(j["tolerance"]["value"], 0.02);
    assert_eq!(j["time_domain"]["time_step"]["unit"], "s");
    assert_eq!(j["references"]["rail"]["unit"], "Hz");
    let row = j["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "rail.displacement.max")
        .unwrap();
    assert_eq!(row["periodic"]["unit"], "m");
    // The difference is relative: a fraction, not metres.
    assert_eq!(row["difference"]["unit"], "1");
}

/// `rules`, `rules --metrics` and `explain`: SI units, the limit as an SI value (4 mm is 0.004
/// m), a rule's speed range in m/s; the display unit only as `display_unit`.
#[test]
fn listings_are_si() {
    let (_, j) = json(&["rules"]);
    assert_si("rules", "rule-list.schema.json", &j);
    let r = j["rules"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "rail-displacement")
        .unwrap();
    assert_eq!(r["unit"], "m");
    assert_eq!(r["limit"]["value"]["value"], 0.004, "{r}");
    assert_eq!(r["limit"]["value"]["unit"], "m");

    let (_, j) = json(&["rules", "--metrics"]);
    assert_si("rules --metrics", "metric-list.schema.json", &j);
    for m in j["metrics"].as_array().unwrap() {
        assert!(SI_UNITS.contains(&m["unit"].as_str().unwrap()), "{m}");
    }
    let m = |id: &str| {
        j["metrics"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["id"] == id)
            .unwrap()
            .clone()
    };
    let d = m("rail.displacement.max");
    assert_eq!(
        (&d["unit"], &d["display_unit"]),
        (&"m".into(), &"mm".into())
    );
    let f = m("wheel.force.max");
    assert_eq!(
        (&f["unit"], &f["display_unit"]),
        (&"N".into(), &"kN".into())
    );

    let (_, j) = json(&["explain", "rail-displacement"]);
    assert_si("explain RULE", "explanation.schema.json", &j);
    assert_eq!(j["rule"]["unit"], "m");
    assert_eq!(j["rule"]["limit"]["value"]["value"], 0.004);
    assert_eq!(j["measured"]["unit"], "m");
    assert_eq!(j["measured"]["display_unit"], "mm");
    let (_, j) = json(&["explain", "wheel.force.max"]);
    assert_si("explain METRIC", "explanation.schema.json", &j);
    assert_eq!(j["unit"], "N");

    // Every value object of the listings has an SI unit, and a rule with a speed range gives
    // it in m/s (a rule file is written in km/h).
    let dir = std::env::temp_dir().join(format!("trackcheck-json-rules-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("fast.yaml");
    std::fs::write(
        &file,
        "schema: trackcheck-rules/1\nrules:\n  - id: fast-uplift\n    title: Uplift above 120 \
         km/h\n    document: test\n    metric: fastener.uplift.max\n    comparison: \"<=\"\n    \
         limit: 2 kN\n    when: {speed: {min: 120 km/h}}\n    severity: deny\n    \
         confidence: project\n    help: Stiffen the pads.\n",
    )
    .unwrap();
    let (code, j) = json(&["explain", "fast-uplift", "--rules", file.to_str().unwrap()]);
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(code, 0, "{j}");
    assert_si("explain (speed range)", "explanation.schema.json", &j);
    let s = &j["rule"]["when"]["speed_min"];
    assert_eq!(s["unit"], "m/s");
    assert!(
        (s["value"].as_f64().unwrap() - 120.0 / 3.6).abs() < 1e-4,
        "{s}"
    );
    assert_eq!(j["rule"]["limit"]["value"]["value"], 2000.0);
    assert_eq!(j["rule"]["limit"]["value"]["unit"], "N");
    for v in values(&j) {
        assert!(SI_UNITS.contains(&v["unit"].as_str().unwrap()), "{v:?}");
    }
}
