//! `check`, `compare`, `rules` and `explain` from the command line, on the cheap Sheng
//! verification track (milliseconds per solve). See: issue 4.

use assert_cmd::Command;

use crate::schema;

const SHENG: &str = "presets/sheng2007-ballasted.yaml";
const SOFT: &str = "tests/fixtures/rules/sheng-soft.yaml";

fn tc() -> Command {
    let mut c = Command::cargo_bin("trackcheck").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .env("COLUMNS", "100");
    c
}

/// Runs the binary: exit code, stdout, stderr. A JSON report on stdout is validated against
/// its schema.
fn run(args: &[&str]) -> (i32, String, String) {
    let o = tc().args(args).output().unwrap();
    let out = String::from_utf8(o.stdout).unwrap();
    let json_report = args.windows(2).any(|w| w == ["--format", "json"])
        && matches!(args.first(), Some(&"check" | &"compare"));
    if json_report && !out.is_empty() {
        schema::report(&serde_json::from_str(&out).unwrap());
    }
    (
        o.status.code().unwrap(),
        out,
        String::from_utf8(o.stderr).unwrap(),
    )
}

/// Changing one limit in a rule file flips the verdict and the exit code: the Sheng track's
/// unloading rate (≈ 0.01) passes ≤ 0.6 (exit 0) and fails ≤ 0.005 (exit 1).
#[test]
fn one_limit_flips_verdict_and_exit_code() {
    let dir = std::env::temp_dir().join(format!("trackcheck-flip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("tests/fixtures/rules/unloading.yaml").unwrap();
    let strict = dir.join("strict.yaml");
    std::fs::write(&strict, text.replace("limit: 0.6", "limit: 0.005")).unwrap();

    let (code, out, _) = run(&[
        "check",
        SHENG,
        "--rules",
        "tests/fixtures/rules/unloading.yaml",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["designs"][0]["verdict"], "pass");

    let (code, out, err) = run(&[
        "check",
        SHENG,
        "--rules",
        strict.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(code, 1, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["designs"][0]["verdict"], "fail");
    assert_eq!(j["findings"][0]["effect"], "fail");
    assert!(err.contains("exit status 1"), "{err}");
}

/// An unknown metric in a rule file is a diagnostic pointing at it, with the closest id, and
/// exit code 2.
#[test]
fn unknown_metric_is_a_diagnostic() {
    let (code, out, err) = run(&[
        "check",
        SHENG,
        "--rules",
        "tests/fixtures/rules/unknown-metric.yaml",
    ]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    insta::assert_snapshot!("unknown_metric_stderr", err);
}

/// The baseline is the reference of a relative rule, not a candidate: the rule is not evaluated
/// on it (`reference`, with the reason), it is not ranked, and its verdict does not set the exit
/// status; the other design is judged against it; the clip-force rule uses each design's own
/// clip force. --baseline switches the reference.
#[test]
fn relative_rule_baseline_is_the_reference() {
    let (code, out, err) = run(&[
        "compare",
        SHENG,
        SOFT,
        "--rules",
        "tests/fixtures/rules/relative.yaml",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["schema"], "trackcheck-report/1");
    assert_eq!(j["reference"]["design"], "sheng2007-ballasted");
    assert_eq!(j["reference"]["chosen"], "first design");
    let f: Vec<&serde_json::Value> = j["findings"].as_array().unwrap().iter().collect();
    let base = f
        .iter()
        .find(|x| x["rule"] == "compression-reduction" && x["design"] == "sheng2007-ballasted")
        .unwrap();
    assert_eq!(base["status"], "reference");
    assert_eq!(base["effect"], "reference");
    assert!(base["measured"].is_null() && base["utilisation"].is_null());
    assert!(
        base["reason"]
            .as_str()
            .unwrap()
            .contains("reference design")
    );
    let soft = f
        .iter()
        .find(|x| x["rule"] == "compression-reduction" && x["design"] == "sheng-soft")
        .unwrap();
    // Softer pads spread the load: less compression per fastener than the baseline.
    assert!(
        soft["reduction"]["achieved"]["value"].as_f64().unwrap() > 0.02,
        "{soft}"
    );
    assert_eq!(soft["effect"], "ok");
    // The candidate ranks first; the reference is listed after it, not ranked.
    assert_eq!(j["designs"][0]["name"], "sheng-soft");
    assert_eq!(j["designs"][0]["rank"], 1);
    assert_eq!(j["designs"][1]["name"], "sheng2007-ballasted");
    assert!(j["designs"][1]["rank"].is_null());
    assert_eq!(j["designs"][1]["reference"], true);
    assert_eq!(j["designs"][1]["judged"], false);
    // The preset gives no clip force: skipped with the reason; the variant's 18 kN is used
    // (JSON values are SI: 18 000 N).
    let up = f
        .iter()
        .find(|x| x["rule"] == "fastener-uplift" && x["design"] == "sheng-soft")
        .unwrap();
    assert_eq!(up["limit"]["value"], 18000.0);
    assert_eq!(up["limit"]["unit"], "N");
    assert_eq!(up["limit"]["text"], "18.0 kN");
    assert!(
        j["notes"]
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n.as_str().unwrap().contains("per rail seat"))
    );
    // --baseline switches the reference: the stiffer preset now fails the target against it.
    let (code, out, _) = run(&[
        "compare",
        SHENG,
        SOFT,
        "--rules",
        "tests/fixtures/rules/relative.yaml",
        "--baseline",
        "sheng-soft",
        "--format",
        "json",
    ]);
    assert_eq!(code, 1);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["reference"]["design"], "sheng-soft");
    assert_eq!(j["reference"]["chosen"], "--baseline");
    let (code, _, err) = run(&["compare", SHENG, SOFT, "--baseline", "sheng-sof"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `sheng-soft`"), "{err}");
}

/// `check DESIGN --baseline REF.yaml` judges the relative rules against the reference file;
/// without it they are skipped with the reason. The reference's own absolute failures count
/// only under --judge-baseline.
#[test]
fn check_against_a_reference() {
    let rel = "tests/fixtures/rules/relative.yaml";
    let (code, out, err) = run(&[
        "check",
        SOFT,
        "--baseline",
        SHENG,
        "--rules",
        rel,
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["kind"], "check");
    assert_eq!(j["reference"]["design"], "sheng2007-ballasted");
    assert_eq!(j["reference"]["file"], SHENG);
    let soft = j["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["rule"] == "compression-reduction" && x["design"] == "sheng-soft")
        .unwrap();
    assert_eq!(soft["effect"], "ok", "{soft}");
    // Swapped, the stiffer design fails the reduction target against the softer one.
    let (code, _, _) = run(&["check", SHENG, "--baseline", SOFT, "--rules", rel]);
    assert_eq!(code, 1);
    // Without a reference the relative rule is skipped, with the reason.
    let (code, out, _) = run(&["check", SOFT, "--rules", rel, "--format", "json"]);
    assert_eq!(code, 0);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert!(j["reference"].is_null());
    assert_eq!(j["findings"][0]["status"], "skipped");
    assert!(
        j["findings"][0]["reason"]
            .as_str()
            .unwrap()
            .contains("--baseline REF.yaml"),
        "{}",
        j["findings"][0]
    );
    // The reference fails an absolute rule (unloading ≤ 0.005): not judged by default, judged
    // with --judge-baseline.
    let dir = std::env::temp_dir().join(format!("trackcheck-ref-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("tests/fixtures/rules/unloading.yaml").unwrap();
    let strict = dir.join("strict.yaml");
    std::fs::write(&strict, text.replace("limit: 0.6", "limit: 0.005")).unwrap();
    let strict = strict.to_str().unwrap();
    let (code, out, _) = run(&[
        "check",
        SOFT,
        "--baseline",
        SHENG,
        "--rules",
        strict,
        "--format",
        "json",
    ]);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let fails = |name: &str| {
        j["designs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|d| d["name"] == name)
            .unwrap()["verdict"]
            == "fail"
    };
    assert!(fails("sheng2007-ballasted"));
    assert_eq!(code, i32::from(fails("sheng-soft")));
    let (code, _, _) = run(&[
        "check",
        SOFT,
        "--baseline",
        SHENG,
        "--rules",
        strict,
        "--judge-baseline",
    ]);
    assert_eq!(code, 1);
}

/// `compare` as a CI gate: exit 0 when every candidate passes (the reference is not one), 1
/// when a candidate fails, 2 on bad input; `-q` prints nothing on success and only the
/// summary line on failure.
#[test]
fn compare_is_a_ci_gate() {
    let rel = "tests/fixtures/rules/relative.yaml";
    let (code, out, err) = run(&["compare", SHENG, SOFT, "--rules", rel, "-q"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out, "");
    let (code, out, _) = run(&["compare", SOFT, SHENG, "--rules", rel, "-q"]);
    assert_eq!(code, 1);
    assert_eq!(out.lines().count(), 1, "{out}");
    assert!(out.starts_with("FAIL: sheng2007-ballasted fails"), "{out}");
    assert!(out.trim_end().ends_with("exit status 1"), "{out}");
    let (code, out, _) = run(&["compare", SHENG, "tests/fixtures/no-such-design.yaml", "-q"]);
    assert_eq!(code, 2);
    assert_eq!(out, "");
}

/// Every format of the same comparison, snapshotted; the same input gives byte-identical output.
#[test]
fn every_format_snapshot_and_deterministic() {
    for format in [
        "table", "markdown", "csv", "json", "html", "latex", "junit", "github",
    ] {
        let args = [
            "compare",
            SHENG,
            SOFT,
            "--rules",
            "tests/fixtures/rules/relative.yaml",
            "--format",
            format,
        ];
        let (code, out, _) = run(&args);
        assert_eq!(code, 0, "the reference is not a candidate");
        let (_, again, _) = run(&args);
        assert_eq!(out, again, "{format} output differs between runs");
        insta::assert_snapshot!(format!("sheng_pair_{format}"), out);
    }
}

/// `--deny-warnings` turns a near-limit rule into a failure (exit 1); without it the same
/// design passes with warnings (exit 0).
#[test]
fn deny_warnings() {
    let dir = std::env::temp_dir().join(format!("trackcheck-warn-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string("tests/fixtures/rules/unloading.yaml").unwrap();
    // Unloading ≈ 0.01: a limit of 0.0105 puts utilisation above 0.9 but the rule holds.
    let near = dir.join("near.yaml");
    let (_, out, _) = run(&[
        "check",
        SHENG,
        "--rules",
        "tests/fixtures/rules/unloading.yaml",
        "--format",
        "json",
    ]);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let u = j["findings"][0]["measured"]["value"].as_f64().unwrap();
    std::fs::write(
        &near,
        text.replace(
            "limit: 0.6",
            &format!("limit: {}\n    warn-at: 0.9", u * 1.05),
        ),
    )
    .unwrap();
    let (code, out, _) = run(&[
        "check",
        SHENG,
        "--rules",
        near.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(j["designs"][0]["verdict"], "pass-with-warnings");
    let (code, _, _) = run(&[
        "check",
        SHENG,
        "--rules",
        near.to_str().unwrap(),
        "--deny-warnings",
    ]);
    assert_eq!(code, 1);
}

/// `rules`, `rules --metrics`, `explain` of a rule and of a metric, and an unknown id.
#[test]
fn rules_and_explain() {
    let (code, out, _) = run(&["rules"]);
    assert_eq!(code, 0);
    insta::assert_snapshot!("rules_default", out);
    let (code, out, _) = run(&["rules", "--metrics"]);
    assert_eq!(code, 0);
    for m in trackcheck::metrics::METRICS {
        assert!(out.contains(m.id()), "{} not listed", m.id());
    }
    for q in trackcheck::metrics::insertion::IlQuantity::ALL {
        assert!(
            out.contains(q.measure_id()),
            "{} not listed",
            q.measure_id()
        );
    }
    let (code, out, _) = run(&["explain", "rail-displacement"]);
    assert_eq!(code, 0);
    insta::assert_snapshot!("explain_rail_displacement", out);
    let (code, out, _) = run(&["explain", "fastener.uplift.max"]);
    assert_eq!(code, 0);
    let words = out.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(words.contains("divided by 2"), "{out}");
    let (code, _, err) = run(&["explain", "rail-displacment"]);
    assert_eq!(code, 2);
    assert!(err.contains("did you mean `rail-displacement`"), "{err}");
    assert!(err.contains("trackcheck::cli::unknown_id"), "{err}");
    let (code, _, _) = run(&["rules", "tests/fixtures/rules/unknown-metric.yaml"]);
    assert_eq!(code, 2);
}

/// `--help` of the new commands documents the exit codes.
#[test]
fn help_snapshots() {
    for cmd in ["check", "compare", "rules", "explain"] {
        let (code, out, _) = run(&[cmd, "--help"]);
        assert_eq!(code, 0);
        if cmd == "check" || cmd == "compare" {
            assert!(
                out.contains("Exit codes:") && out.contains("  2  input or tool error"),
                "{out}"
            );
        }
        insta::assert_snapshot!(format!("help_{cmd}"), out);
    }
}

/// `check` in every format, and its terminal table short (the default), `--verbose` and
/// `--quiet` at 80, 100 and 160 columns (`COLUMNS`), on a design that fails one rule: the
/// exit code is 1 in every format, and no line of the table is wider than the terminal.
/// `compare`'s short and verbose tables are held to the same widths. See: issue 14.
#[test]
fn check_every_format_and_width() {
    let strict = "tests/fixtures/sweep/sheng-unloading-strict.yaml";
    for format in [
        "table", "markdown", "csv", "json", "html", "latex", "junit", "github",
    ] {
        let (code, out, _) = run(&["check", SHENG, "--rules", strict, "--format", format]);
        assert_eq!(code, 1, "{format}");
        insta::assert_snapshot!(format!("check_fail_{format}"), out);
    }
    let at = |width: usize, args: &[&str]| {
        let o = tc()
            .env("COLUMNS", width.to_string())
            .args(args)
            .output()
            .unwrap();
        let out = String::from_utf8(o.stdout).unwrap();
        for line in out.lines() {
            assert!(
                line.chars().count() <= width,
                "{args:?} at {width}: {} columns: {line}",
                line.chars().count()
            );
        }
        (o.status.code().unwrap(), out)
    };
    let pair = [
        "compare",
        SHENG,
        SOFT,
        "--rules",
        "tests/fixtures/rules/relative.yaml",
    ];
    for width in [80, 100, 160] {
        for (detail, flag) in [("short", None), ("verbose", Some("-v"))] {
            let mut args = vec!["check", SHENG, "--rules", strict];
            args.extend(flag);
            let (code, out) = at(width, &args);
            assert_eq!(code, 1);
            insta::assert_snapshot!(format!("check_table_{detail}_{width}"), out);
            let mut args = pair.to_vec();
            args.extend(flag);
            let (code, out) = at(width, &args);
            assert_eq!(code, 0);
            insta::assert_snapshot!(format!("sheng_pair_table_{detail}_{width}"), out);
        }
    }
    let (code, out) = at(80, &["check", SHENG, "--rules", strict, "-q"]);
    assert_eq!(code, 1);
    assert_eq!(out.lines().count(), 1, "{out}");
    assert!(out.starts_with("FAIL: "), "{out}");
    insta::assert_snapshot!("check_quiet", out);
}

/// A cheap random design: Sheng's track under 4 realisations of a spectrum.
const SHENG_RANDOM: &str = "tests/fixtures/irregularity/sheng-spectrum.yaml";

/// The finding of `rule` in a JSON report.
fn finding<'a>(j: &'a serde_json::Value, rule: &str) -> &'a serde_json::Value {
    j["findings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["rule"] == rule)
        .unwrap_or_else(|| panic!("no finding of `{rule}`"))
}

/// The rule-reference statistics of `x` (docs/rule-reference.md, "Statistics over
/// realisations"): the mean, the sample standard deviation (n − 1), and the type-7 quantile.
fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    (mean, sd)
}

fn quantile(x: &[f64], q: f64) -> f64 {
    let mut s = x.to_vec();
    s.sort_by(f64::total_cmp);
    let h = (s.len() - 1) as f64 * q;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    s[lo] + frac * (s[(lo + 1).min(s.len() - 1)] - s[lo])
}

/// A rule file's default `statistic:` is applied to every rule that states none, and a rule's
/// own (as text or as a mapping) overrides it; a file without a default judges the worst
/// realisation (`max` for a limit from above). Each judged value in the JSON report is the
/// documented statistic, computed here from the per-realisation values the same finding lists:
/// `mean + 2·sd` (file default), `p50` (type 7: the mean of the middle two of 4), `mean + 1·sd`
/// (a mapping), `max` (built in). JSON values have six significant figures, so a statistic
/// recomputed from them carries at most `(1 + K·√(n/(n−1)))` half-units of the sixth figure
/// of the largest value, and the reported value one more: the tolerance is 5 half-units. Each
/// value must also differ from the statistics the rule does not name by more than that, so a
/// wrong statistic fails.
#[test]
fn file_default_statistic_and_a_rules_own() {
    let (code, out, err) = run(&[
        "check",
        SHENG_RANDOM,
        "--rules",
        "tests/fixtures/rules/statistics.yaml",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let mut worst_margin = 0.0_f64;
    let mut judge = |j: &serde_json::Value, rule: &str, stated: &str| {
        let f = finding(j, rule);
        let st = &f["statistic"];
        assert_eq!(st["statistic"], stated, "{rule}: {st}");
        assert_eq!(st["realisations"], 4, "{rule}");
        let x: Vec<f64> = st["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v["value"].as_f64().unwrap())
            .collect();
        assert_eq!(x.len(), 4);
        let (mean, sd) = mean_sd(&x);
        let candidates = [
            ("mean+2sd", mean + 2.0 * sd),
            ("p50", quantile(&x, 0.5)),
            ("mean+1sd", mean + sd),
            ("max", x.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
            ("mean", mean),
        ];
        let expect = candidates.iter().find(|c| c.0 == stated).unwrap().1;
        let got = f["measured"]["value"].as_f64().unwrap();
        let half_unit = |v: f64| 0.5 * 10f64.powf(v.abs().log10().floor() - 5.0);
        let top = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let tol = 5.0 * half_unit(top).max(half_unit(got));
        assert!(
            (got - expect).abs() <= tol,
            "{rule}: judged {got}, {stated} of {x:?} is {expect}"
        );
        for (name, other) in candidates.iter().filter(|c| c.0 != stated) {
            assert!(
                (other - expect).abs() > 10.0 * tol,
                "{rule}: {stated} {expect} and {name} {other} are too close to tell apart"
            );
        }
        worst_margin = worst_margin.max((got - expect).abs() / tol);
    };
    judge(&j, "force-file-default", "mean+2sd");
    judge(&j, "force-own-median", "p50");
    judge(&j, "unloading-own-mapping", "mean+1sd");
    // The same metric under the file default and under its own statistic: two values.
    assert_ne!(
        finding(&j, "force-file-default")["measured"]["value"],
        finding(&j, "force-own-median")["measured"]["value"]
    );
    // A file without a default: the worst realisation.
    let (code, out, err) = run(&[
        "check",
        SHENG_RANDOM,
        "--rules",
        "tests/fixtures/rules/unloading.yaml",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    judge(&j, "wheel-unloading", "max");
    eprintln!("statistics: largest |judged − recomputed| {worst_margin:.2e} of the tolerance");
}

/// An invalid statistic — a file default that is no statistic (`median+3`), a negative number
/// of standard deviations (`mean+-1sd`), a quantile above 100 % (`p150`, in the mapping form)
/// — is a `trackcheck::rules::bad_statistic` error pointing at each value (`file:line:col`),
/// for `check` and `compare`: exit 2, nothing on stdout, no report or annex written.
#[test]
fn invalid_statistic_exits_2_and_writes_nothing() {
    let fixture = "tests/fixtures/invalid/rules/bad-statistic.yaml";
    let text = std::fs::read_to_string(fixture).unwrap();
    // Where each bad value is: 1-based line and column of its text.
    let at = |value: &str| -> String {
        let (i, line) = text
            .lines()
            .enumerate()
            .find(|(_, l)| l.contains(value))
            .unwrap();
        format!("{fixture}:{}:{}", i + 1, line.find(value).unwrap() + 1)
    };
    let dir = std::env::temp_dir().join(format!("trackcheck-badstat-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (report, annex) = (dir.join("report.json"), dir.join("annex"));
    for args in [vec!["check", SHENG_RANDOM], vec!["compare", SHENG, SOFT]] {
        let mut args = args;
        args.extend(["--rules", fixture, "--format", "json", "--output"]);
        args.push(report.to_str().unwrap());
        args.extend(["--report", annex.to_str().unwrap()]);
        let (code, out, err) = run(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(out.is_empty(), "{args:?} printed a report");
        assert!(!report.exists() && !annex.exists(), "{args:?} wrote output");
        assert_eq!(
            err.matches("trackcheck::rules::bad_statistic").count(),
            3,
            "{args:?}:\n{err}"
        );
        for value in ["median+3", "mean+-1sd", "p150"] {
            assert!(
                err.contains(&at(value)),
                "{args:?}: not pointed at {value}:\n{err}"
            );
            assert!(
                err.contains(&format!("unknown statistic `{value}`")),
                "{args:?}: {value}:\n{err}"
            );
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
