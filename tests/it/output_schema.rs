//! Every command's `--format json` (issue 14): it carries its `schema` tag, and validates
//! against the JSON Schema shipped in `schemas/` (generated from the serialized types and
//! tested to equal `trackcheck schema KIND` in tests/input_schema.rs). Values are SI with their
//! unit, locations are structured. The check and compare report is validated against
//! `schemas/report.schema.json` in tests/rules_cli.rs and tests/compare_paper.rs.

use assert_cmd::Command;

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const SHENG: &str = "presets/sheng2007-ballasted.yaml";

/// Runs the binary with `--format json` and returns the exit code and the JSON.
fn json(args: &[&str]) -> (i32, serde_json::Value) {
    let o = Command::cargo_bin("trackcheck")
        .unwrap()
        .current_dir(ROOT)
        .args(args)
        .args(["--format", "json"])
        .output()
        .unwrap();
    let text = String::from_utf8(o.stdout).unwrap();
    let v =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}):\n{text}"));
    (o.status.code().unwrap(), v)
}

/// Validates `doc` against `schemas/FILE` and checks its tag.
fn validate(file: &str, tag: &str, doc: &serde_json::Value) {
    assert_eq!(doc["schema"], tag, "{file}");
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{ROOT}/schemas/{file}")).unwrap())
            .unwrap();
    let v = jsonschema::validator_for(&schema).expect("a valid JSON Schema");
    let errors: Vec<String> = v
        .iter_errors(doc)
        .map(|e| format!("{e} at {}", e.instance_path()))
        .collect();
    assert!(errors.is_empty(), "{file}:\n{}", errors.join("\n"));
    // The schema is not vacuous: a document of another command, or without its tag, fails.
    let mut untagged = doc.clone();
    untagged.as_object_mut().unwrap().remove("schema");
    assert!(
        !v.is_valid(&untagged),
        "{file} accepts a document without its tag"
    );
}

/// `solve`: every metric in SI with its SI unit, and where it occurs as data.
#[test]
fn solve_json() {
    let (code, j) = json(&["solve", SHENG]);
    assert_eq!(code, 0);
    validate("solve.schema.json", "trackcheck-solve/1", &j);
    let rail = j["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["id"] == "wheel.force.max")
        .unwrap();
    assert_eq!(rail["unit"], "N");
    // The Sheng wheel carries its 100 kN static load (the swing is well under 1 kN).
    let f = rail["value"].as_f64().unwrap();
    assert!((f - 100e3).abs() < 2e3, "{f} N");
    let at = &rail["location"];
    assert_eq!(at["item"], "wheel", "{at}");
    assert_eq!(at["index"], 1, "{at}");
    assert!(at["t"].as_f64().is_some(), "{at}");
    let (code, j) = json(&["solve", SHENG, "--dry-run"]);
    assert_eq!(code, 0);
    validate("estimate.schema.json", "trackcheck-estimate/1", &j);
}

/// `sweep` and `tune`: values in SI with units.
#[test]
fn sweep_and_tune_json() {
    let (code, j) = json(&["sweep", SHENG, "--speed", "36,72"]);
    assert_eq!(code, 0);
    validate("sweep.schema.json", "trackcheck-sweep/1", &j);
    let p = &j["points"][0];
    assert!(
        (p["speed"]["value"].as_f64().unwrap() - 10.0).abs() < 1e-9,
        "36 km/h is 10 m/s"
    );
    assert_eq!(p["speed"]["unit"], "m/s");
    assert_eq!(p["speed"]["text"], "36.0 km/h");
    let k = j["metric_ids"]
        .as_array()
        .unwrap()
        .iter()
        .position(|m| m == "rail.displacement.max")
        .unwrap();
    let d = &p["metrics"][k];
    assert_eq!(d["unit"], "m", "{d}");
    // The value is in metres, the text in millimetres.
    let text_mm: f64 = d["text"]
        .as_str()
        .unwrap()
        .trim_end_matches(" mm")
        .parse()
        .unwrap();
    let si = d["value"].as_f64().unwrap();
    assert!(
        (si * 1e3 - text_mm).abs() <= 0.01 * text_mm.abs().max(1e-3),
        "{d}"
    );
    let (code, j) = json(&[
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
    ]);
    assert_eq!(code, 0);
    validate("tune.schema.json", "trackcheck-tune/1", &j);
    assert_eq!(j["unit"], "N/m");
}

/// `verify`: both solvers' values in SI with the unit of each row.
#[test]
fn verify_json() {
    let (code, j) = json(&["verify", SHENG, "--lead-wheel-only"]);
    assert_eq!(code, 0);
    validate("verify.schema.json", "trackcheck-verify/1", &j);
    let row = j["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["id"] == "wheel.force.max")
        .unwrap();
    assert_eq!(row["periodic"]["unit"], "N");
    assert_eq!(row["time_domain"]["unit"], "N");
}

/// `rules`, `rules --metrics`, `explain` of a rule and of a metric.
#[test]
fn rules_and_explain_json() {
    let (code, j) = json(&["rules"]);
    assert_eq!(code, 0);
    validate("rule-list.schema.json", "trackcheck-rule-list/1", &j);
    let (code, j) = json(&["rules", "--metrics"]);
    assert_eq!(code, 0);
    validate("metric-list.schema.json", "trackcheck-metric-list/1", &j);
    let (code, j) = json(&["explain", "rail-displacement"]);
    assert_eq!(code, 0);
    validate("explanation.schema.json", "trackcheck-explanation/1", &j);
    assert_eq!(j["explains"], "rule");
    // The limit of a rule is SI: 4 mm is 0.004 m.
    assert_eq!(
        j["rule"]["limit"]["value"]["value"], 0.004,
        "{}",
        j["rule"]["limit"]
    );
    assert_eq!(j["rule"]["limit"]["value"]["unit"], "m");
    let (code, j) = json(&["explain", "rail.displacement.max"]);
    assert_eq!(code, 0);
    validate("explanation.schema.json", "trackcheck-explanation/1", &j);
    assert_eq!(j["explains"], "measure");
}
