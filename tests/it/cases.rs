//! Load-case files (`--cases`): bad files are refused with coded, pointed diagnostics; a rule
//! is judged on its worst load case, fails exactly where that case exceeds the limit, and the
//! reports name it; the result of a load case is that of the design solved at its speed on
//! its own; reports are byte-identical on 1 and 2 threads.

use std::num::NonZeroUsize;
use std::path::Path;

use trackcheck::input::cases::{self, Cases};
use trackcheck::model::Design;
use trackcheck::pipeline::{self, LoadCase, Plan, PlannedDesign, RunOptions};
use trackcheck::rules::eval::Status;
use trackcheck::rules::{RuleSet, spec};

fn preset(name: &str) -> Design {
    trackcheck::input::load_design(Path::new(&format!("presets/{name}.yaml")))
        .unwrap()
        .design
}

fn presets() -> Vec<Design> {
    ["dbb", "rpfs", "ssfs"].map(preset).to_vec()
}

/// Every broken load-case fixture fails with the code its first line names, against the three
/// presets; its rendered diagnostic (no colour, 80 columns) is snapshotted.
#[test]
fn invalid_cases_fixtures() {
    let dir = Path::new("tests/fixtures/invalid/cases");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "only {} fixtures", files.len());
    let designs = presets();
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{} lacks `# expect: CODE`", path.display()))
            .trim()
            .to_string();
        let err = match cases::load_cases(&path, &designs) {
            Ok(_) => panic!("{} validated", path.display()),
            Err(e) => e,
        };
        assert!(err.error_count() >= 1);
        assert!(
            err.problems.iter().any(|p| p.code == expected),
            "{}: no {expected} among {:?}",
            path.display(),
            err.problems.iter().map(|p| &p.code).collect::<Vec<_>>()
        );
        // Every error points into the file (a label with a line), not just names it.
        for p in err.problems.iter().filter(|p| p.is_error()) {
            assert!(
                !p.labels.is_empty(),
                "{}: {} has no label",
                path.display(),
                p.message
            );
        }
        let rendered = trackcheck::diag::render(&err, false, 80);
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        insta::with_settings!({
            snapshot_path => "snapshots/invalid-cases",
            prepend_module_to_snapshot => false,
            description => format!("{}", path.display()),
            omit_expression => true,
        }, {
            insta::assert_snapshot!(name, rendered);
        });
    }
}

/// Every problem of the file comes back at once: the bad range, the negative amplitude, the
/// duplicate name, the harmonic given both ways, the missing name and the wavelength longer
/// than the span.
#[test]
fn every_problem_is_collected() {
    let err = cases::load_cases(
        Path::new("tests/fixtures/invalid/cases/many-problems.yaml"),
        &presets(),
    )
    .unwrap_err();
    let codes: Vec<&str> = err.problems.iter().map(|p| p.code.as_str()).collect();
    for c in [
        "trackcheck::input::cases_speeds",
        "trackcheck::input::non_positive",
        "trackcheck::input::cases_name",
        "trackcheck::input::harmonic",
        "trackcheck::input::missing",
        "trackcheck::input::wavelength",
    ] {
        assert!(codes.contains(&c), "{c} missing from {codes:?}");
    }
}

/// A problem only some designs have names them; one all have is reported once. On the 34.8 m
/// spans a 5 m wavelength is fine (snapped), on the 0.6 m cell of Sheng's track it is longer
/// than the cell.
#[test]
fn design_specific_problems_name_the_design() {
    let text = "schema: trackcheck-cases/1\nspeeds: [20 m/s]\ncases:\n  - name: long\n    \
                irregularity:\n      sine: {amplitude: 1 mm, wavelength: 5 m}\n";
    let designs = vec![preset("dbb"), preset("sheng2007-ballasted")];
    let err = cases::load_cases_str("c.yaml", text, &designs).unwrap_err();
    let errors: Vec<_> = err.problems.iter().filter(|p| p.is_error()).collect();
    assert_eq!(errors.len(), 1, "{:?}", err.problems);
    assert_eq!(errors[0].code, "trackcheck::input::wavelength");
    assert!(
        errors[0]
            .message
            .starts_with("design `sheng2007-ballasted`: "),
        "{}",
        errors[0].message
    );
    // The 5 m wave snaps on 34.8 m (34.8/7 = 4.971 m) for dbb only: a warning naming dbb.
    let warnings: Vec<_> = err.problems.iter().filter(|p| !p.is_error()).collect();
    assert_eq!(warnings.len(), 1);
    assert!(warnings[0].message.starts_with("design `dbb`: "));
    // The same negative amplitude on both designs: one error, not two, naming no design.
    let text = text.replace("1 mm", "-1 um").replace("5 m}", "0.6 m}");
    let err = cases::load_cases_str("c.yaml", &text, &designs).unwrap_err();
    let neg: Vec<_> = err
        .problems
        .iter()
        .filter(|p| p.code == "trackcheck::input::non_positive")
        .collect();
    assert_eq!(neg.len(), 1);
    assert!(!neg[0].message.starts_with("design"));
}

/// A speed range gives each speed from its index, ends exactly at `to`, and the example file's
/// 40–144 km/h in 8 km/h steps is 14 speeds.
#[test]
fn speed_range() {
    let loaded = cases::load_cases(Path::new("examples/cases/metro-120.yaml"), &presets()).unwrap();
    let kmh: Vec<f64> = loaded.cases.speeds.iter().map(|v| v * 3.6).collect();
    assert_eq!(kmh.len(), 14);
    for (i, v) in kmh.iter().enumerate() {
        assert!((v - (40.0 + 8.0 * i as f64)).abs() < 1e-9, "{v}");
    }
    assert_eq!(*loaded.cases.speeds.last().unwrap(), 144.0 / 3.6);
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    // 1.2 × the 120 km/h line speed (EN 1991-2 §6.4.6.2).
    assert!((kmh[13] - 1.2 * 120.0).abs() < 1e-9);
}

/// Sheng's ballasted track (one wheel, a 0.6 m cell: cheap solves) under a 50 µm sine of one
/// wavelength per cell at 10, 20 and 30 m/s (excitation 16.7, 33 and 50 Hz, rising towards the
/// wheel-on-track resonance).
fn sheng_plan(rules: RuleSet) -> Plan {
    let design = preset("sheng2007-ballasted");
    let text = "schema: trackcheck-cases/1\nname: sheng-speeds\nspeeds: [10 m/s, 20 m/s, 30 m/s]\n\
                cases:\n  - name: sine-50um\n    irregularity:\n      \
                sine: {amplitude: 50 um, wavelength: 0.6 m}\n  - name: sine-20um\n    \
                irregularity:\n      sine: {amplitude: 20 um, wavelength: 0.6 m}\n";
    let loaded = cases::load_cases_str("sheng.yaml", text, std::slice::from_ref(&design)).unwrap();
    let mut plan = Plan::check(
        PlannedDesign {
            file: "presets/sheng2007-ballasted.yaml".into(),
            design,
        },
        rules,
    );
    plan.load_case = LoadCase::Cases(loaded.cases);
    plan
}

fn wheel_rule(limit_kn: f64) -> RuleSet {
    let text = format!(
        "schema: trackcheck-rules/1\ntitle: test\nrules:\n  - id: wheel\n    title: t\n    \
         document: d\n    metric: wheel.force.max\n    comparison: \"<=\"\n    \
         limit: {limit_kn} kN\n    severity: deny\n    confidence: project\n    help: h\n"
    );
    spec::load(&[("wheel.yaml".into(), text)]).unwrap()
}

fn cases_of(plan: &Plan) -> &Cases {
    match &plan.load_case {
        LoadCase::Cases(c) => c,
        LoadCase::OwnTrain => unreachable!(),
    }
}

fn one_thread() -> RunOptions<'static> {
    RunOptions {
        threads: NonZeroUsize::new(1),
        ..RunOptions::default()
    }
}

fn json(o: &pipeline::Outcome) -> String {
    let mut buf = Vec::new();
    trackcheck::report::Format::Json
        .emit(&o.report, &Default::default(), &mut buf)
        .unwrap();
    String::from_utf8(buf).unwrap()
}

/// The wheel force rule on Sheng's track over 3 speeds × 2 sines:
/// - the load case at 30 m/s gives the same wheel force as the design file at 30 m/s solved on
///   its own (the cases file only sets the speed and the irregularity);
/// - the larger sine is worse than the smaller at every speed (the dynamic force is linear in
///   the amplitude on top of the static 100 kN);
/// - with the limit between the highest speed's force and every other case's, the rule fails at
///   exactly that one load case, the verdict fails, and the governing case is that speed and
///   sine, named in the report; with the limit above every case it passes, governed by the
///   case of the highest utilisation;
/// - `run` on 2 threads gives the report, byte for byte, that judging the 1-thread solves does.
#[test]
fn verdict_over_load_cases() {
    let plan = sheng_plan(wheel_rule(1000.0));
    let c = cases_of(&plan).clone();
    assert_eq!(c.count(), 6);
    let designs = plan.load_case.designs(&plan);
    let solutions: Vec<_> = designs
        .iter()
        .map(|d| pipeline::solve(d, None, &one_thread()).unwrap())
        .collect();
    let outcome = pipeline::judge(&plan, solutions.clone()).unwrap();
    let per_case = &outcome.cases.as_ref().unwrap().per_case;
    let force: Vec<f64> = per_case
        .iter()
        .map(|ev| ev.findings[0].measured.as_ref().unwrap().value)
        .collect();

    // Independent path: the design file at 30 m/s with the 50 µm sine.
    let own = trackcheck::input::load_design_str(
        "sheng-30.yaml",
        "extends: sheng2007-ballasted\ntrain: {speed: 30 m/s}\nirregularity:\n  sine: {amplitude: 50 um, wavelength: 0.6 m}\n",
    )
    .unwrap()
    .design;
    assert_eq!(own.train.speed, 30.0);
    let own_plan = Plan::check(
        PlannedDesign {
            file: "sheng-30.yaml".into(),
            design: own,
        },
        wheel_rule(1000.0),
    );
    let own_force = pipeline::run(&own_plan, &one_thread())
        .unwrap()
        .evaluation
        .findings[0]
        .measured
        .as_ref()
        .unwrap()
        .value;
    // Load case k = speed · 2 + sine: 30 m/s, 50 µm is k = 4.
    assert_eq!(c.label(4), (30.0, "sine-50um"));
    assert!(
        (force[4] - own_force).abs() <= 1e-9 * own_force,
        "{} vs {own_force}",
        force[4]
    );
    // Static 100 kN plus a dynamic part linear in the amplitude: 50 µm worse than 20 µm.
    for s in 0..3 {
        let (big, small) = (force[2 * s], force[2 * s + 1]);
        assert!(big > small && small > 100e3, "{big} {small}");
    }

    // Only the top speed with the larger sine above the limit.
    let top = force[4];
    let others = force
        .iter()
        .enumerate()
        .filter(|&(k, _)| k != 4)
        .map(|(_, &f)| f)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(
        top > others,
        "the fastest, larger sine is the worst: {force:?}"
    );
    let limit_kn = (top + others) / 2.0 / 1e3;
    let mut failing_plan = sheng_plan(wheel_rule(limit_kn));
    failing_plan.options.annex_figures = true;
    let failing = pipeline::judge(&failing_plan, solutions.clone()).unwrap();
    // The annex figure: at each speed the worse sine's utilisation, force / limit.
    let fig = failing
        .annex
        .as_ref()
        .unwrap()
        .overlay
        .iter()
        .find(|f| f.id == "fig-utilisation-speed-wheel")
        .expect("the utilisation-against-speed figure of rule `wheel`");
    let points = &fig.chart.curves[0].points;
    assert_eq!(fig.chart.curves[0].label, "sheng2007-ballasted");
    assert_eq!(points.len(), 3);
    for (s, kmh) in [36.0, 72.0, 108.0].into_iter().enumerate() {
        let u = force[2 * s].max(force[2 * s + 1]) / (limit_kn * 1e3);
        assert!((points[s].0 - kmh).abs() < 1e-9 && (points[s].1 - u).abs() < 1e-9 * u);
    }
    assert_eq!(fig.chart.limits[0].y, 1.0);
    assert!(roxmltree::Document::parse(&fig.svg()).is_ok());
    let per_case = &failing.cases.as_ref().unwrap().per_case;
    for (k, ev) in per_case.iter().enumerate() {
        let f = &ev.findings[0];
        let exceeds = force[k] > limit_kn * 1e3;
        assert_eq!(f.status == Status::Fail, exceeds, "case {k}: {f:?}");
        assert_eq!(exceeds, k == 4);
    }
    assert_eq!(failing.status, pipeline::ExitStatus::Fail);
    assert_eq!(failing.evaluation.findings[0].status, Status::Fail);
    assert_eq!(failing.cases.as_ref().unwrap().governing, vec![4]);
    let row = failing
        .report
        .finding("wheel", "sheng2007-ballasted")
        .unwrap();
    let g = row.governing.as_ref().unwrap();
    assert_eq!(
        (g.speed.value, g.irregularity.as_str()),
        (108.0, "sine-50um")
    );
    assert_eq!(g.text, "108 km/h, sine-50um");
    for format in [
        trackcheck::report::Format::Table,
        trackcheck::report::Format::Markdown,
        trackcheck::report::Format::Html,
        trackcheck::report::Format::Latex,
        trackcheck::report::Format::Csv,
        trackcheck::report::Format::Json,
    ] {
        let mut buf = Vec::new();
        format
            .emit(&failing.report, &Default::default(), &mut buf)
            .unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert!(
            text.contains("sine-50um") && text.contains("108"),
            "{format:?} does not name the governing case"
        );
    }

    // Everything passes with a generous limit; the governing case is still the worst.
    let passing = pipeline::judge(&sheng_plan(wheel_rule(limit_kn * 2.0)), solutions).unwrap();
    assert_eq!(passing.status, pipeline::ExitStatus::Pass);
    assert_eq!(passing.cases.as_ref().unwrap().governing, vec![4]);
    assert_eq!(passing.cases.as_ref().unwrap().shown, 4);

    // `run` streams the load cases on 2 threads: the same report as judging the solves above.
    let two = pipeline::run(
        &plan,
        &RunOptions {
            threads: NonZeroUsize::new(2),
            ..RunOptions::default()
        },
    )
    .unwrap();
    assert_eq!(json(&two), json(&outcome));
}

/// A plan with a load-case file round-trips through JSON.
#[test]
fn plan_round_trips() {
    let plan = sheng_plan(wheel_rule(200.0));
    let back = Plan::from_json(&plan.to_json()).unwrap();
    assert_eq!(back.load_case, plan.load_case);
}

/// A bad `--cases` file through the binary: exit 2, every problem on stderr with its code and
/// `file:line:col`, and no report or annex written.
#[test]
fn bad_cases_exit_2_and_write_nothing() {
    use assert_cmd::cargo::CommandCargoExt as _;
    let dir = std::env::temp_dir().join(format!("trackcheck-cases-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (report, annex) = (dir.join("report.md"), dir.join("annex"));
    let fixture = "tests/fixtures/invalid/cases/many-problems.yaml";
    for command in ["check", "compare"] {
        let mut c = std::process::Command::cargo_bin("trackcheck").unwrap();
        c.current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .arg(command)
            .arg("presets/sheng2007-ballasted.yaml");
        if command == "compare" {
            c.arg("presets/dbb.yaml");
        }
        let out = c
            .args(["--cases", fixture, "--format", "markdown", "--output"])
            .arg(&report)
            .arg("--report")
            .arg(&annex)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{command}");
        let err = String::from_utf8_lossy(&out.stderr);
        for code in [
            "trackcheck::input::cases_invalid",
            "trackcheck::input::cases_speeds",
            "trackcheck::input::cases_name",
        ] {
            assert!(err.contains(code), "{command}: {code} missing:\n{err}");
        }
        assert!(err.contains(&format!("{fixture}:3:")), "{err}");
        assert!(out.stdout.is_empty());
        assert!(
            !report.exists() && !annex.exists(),
            "{command} wrote output"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Thread-count determinism through the binary: `compare` of two designs (Sheng's track and its
/// soft-pad variant, the cheapest pair: a 0.6 m cell, one wheel) under a cases file of 2 speeds
/// and a spectrum case of 3 realisations (seed 1) prints byte-identical reports with
/// `RAYON_NUM_THREADS=1` and `=2`, as JSON and as the default table. The reports are the
/// random case's (each finding lists 3 realisation values), so the bytes compared carry the
/// realisation-level numbers.
#[test]
fn compare_under_cases_is_byte_identical_on_1_and_2_threads() {
    use assert_cmd::cargo::CommandCargoExt as _;
    let run = |threads: &str, json: bool| -> Vec<u8> {
        let mut c = std::process::Command::cargo_bin("trackcheck").unwrap();
        c.current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .env("COLUMNS", "100")
            .env("RAYON_NUM_THREADS", threads)
            .args([
                "compare",
                "presets/sheng2007-ballasted.yaml",
                "tests/fixtures/rules/sheng-soft.yaml",
                "--cases",
                "tests/fixtures/irregularity/sheng-cases.yaml",
            ]);
        if json {
            c.args(["--format", "json"]);
        }
        let out = c.output().unwrap();
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(!out.stdout.is_empty());
        out.stdout
    };
    for json in [true, false] {
        let (one, two) = (run("1", json), run("2", json));
        assert!(
            one == two,
            "json = {json}: 1 and 2 threads differ:\n{}\n---\n{}",
            String::from_utf8_lossy(&one),
            String::from_utf8_lossy(&two)
        );
        if json {
            let j: serde_json::Value = serde_json::from_slice(&one).unwrap();
            let random: Vec<&serde_json::Value> = j["findings"]
                .as_array()
                .unwrap()
                .iter()
                .filter(|f| f["statistic"]["realisations"] == 3)
                .collect();
            assert!(!random.is_empty(), "no finding over realisations");
            assert!(
                random
                    .iter()
                    .all(|f| f["statistic"]["values"].as_array().unwrap().len() == 3)
            );
        } else {
            assert!(String::from_utf8_lossy(&one).contains("n = 3"));
        }
    }
}

/// The load-case fixture `name`, validated against the three presets: its problems.
fn fixture_problems(name: &str) -> Vec<trackcheck::diag::Problem> {
    let path = format!("tests/fixtures/invalid/cases/{name}.yaml");
    cases::load_cases(Path::new(&path), &presets())
        .unwrap_err()
        .problems
}

/// One problem gives one diagnostic: a speed or case removed by the structural pass is not
/// also an empty list, a top-level list says what a load-case file is (no serde text), a
/// wrong unit inside a case's irregularity gives no "missing", 51 cases are "more than 50".
#[test]
fn one_problem_one_diagnostic() {
    for (name, code) in [
        ("speeds-only-wrong-unit", "trackcheck::yaml::unit"),
        ("case-not-a-mapping", "trackcheck::yaml::wrong_type"),
        ("top-level-list", "trackcheck::yaml::wrong_type"),
        ("case-band-wrong-unit", "trackcheck::yaml::unit"),
        ("cases-too-many", "trackcheck::input::cases_name"),
    ] {
        let problems = fixture_problems(name);
        let errors: Vec<_> = problems.iter().filter(|p| p.is_error()).collect();
        assert_eq!(errors.len(), 1, "{name}: {problems:#?}");
        assert_eq!(errors[0].code, code, "{name}");
        // What the diagnostic says (not the file it quotes, whose comments name the leaks).
        let e = errors[0];
        let labels: Vec<_> = e.labels.iter().filter_map(|l| l.label()).collect();
        let text = format!("{} {:?} {labels:?}", e.message, e.help);
        for leak in ["invalid length", "RawCases", "no case", "no speeds"] {
            assert!(!text.contains(leak), "{name}: {text}");
        }
    }
    let many = &fixture_problems("cases-too-many")[0];
    assert!(
        many.message
            .contains("51 irregularity cases, more than the 50")
    );
    assert!(!many.help.as_ref().unwrap().contains("add `-"));
}

/// A train that gives `speed:` still has the rest of it validated: the unknown preset beside it
/// is reported too.
#[test]
fn train_with_speed_reports_its_other_problems() {
    let codes: Vec<String> = fixture_problems("train-speed-and-more")
        .into_iter()
        .map(|p| p.code)
        .collect();
    for c in [
        "trackcheck::input::cases_train_speed",
        "trackcheck::input::unknown_preset",
    ] {
        assert!(codes.iter().any(|x| x == c), "{c} missing from {codes:?}");
    }
}

/// A load-case file's speeds pass a design's `train.speed` checks, named by their place in the
/// file: the plausibility warning, the hard range (no `inf Hz`), the same order rule as
/// `sweep --speed`.
#[test]
fn speeds_are_checked_as_train_speeds() {
    let text = "schema: trackcheck-cases/1\nspeeds: [0.25 km/h]\ncases:\n  - name: s\n    \
                irregularity:\n      sine: {amplitude: 50 um, wavelength: 0.55238095 m}\n";
    let loaded = cases::load_cases_str("c.yaml", text, &[preset("sheng2007-ballasted")]).unwrap();
    let implausible: Vec<_> = loaded
        .warnings
        .iter()
        .filter(|p| p.code == "trackcheck::input::implausible")
        .collect();
    assert_eq!(implausible.len(), 1, "{:?}", loaded.warnings);
    assert!(
        implausible[0]
            .message
            .starts_with("`speeds[0]` is 0.25 km/h")
    );
    let range = fixture_problems("speed-out-of-range");
    let errors: Vec<_> = range.iter().filter(|p| p.is_error()).collect();
    assert_eq!(errors.len(), 1, "{range:#?}");
    assert!(errors[0].message.starts_with("`speeds[1]` out of range"));
    assert!(!errors[0].message.contains("inf"), "{}", errors[0].message);
    let text = text.replace("[0.25 km/h]", "[120 km/h, 80 km/h]");
    let err = cases::load_cases_str("c.yaml", &text, &[preset("sheng2007-ballasted")]).unwrap_err();
    assert_eq!(err.problems[0].message, "the speeds are not increasing");
}

/// Realisations are bounded before any is generated, per spectrum and over the file: refused
/// at once, pointing at the realisations.
#[test]
fn realisations_are_bounded_before_generation() {
    for name in ["spectrum-too-many-harmonics", "cases-too-many-harmonics"] {
        let clock = std::time::Instant::now();
        let problems = fixture_problems(name);
        let large: Vec<_> = problems
            .iter()
            .filter(|p| p.code == "trackcheck::input::too_large")
            .collect();
        assert_eq!(large.len(), 1, "{name}: {problems:#?}");
        assert!(
            large[0].labels[0].label().unwrap().contains("realisations")
                || large[0].labels[0].label().unwrap().contains("harmonics")
        );
        assert!(clock.elapsed().as_secs_f64() < 10.0, "{name}");
    }
}

/// `trackcheck check --cases` refusals through the binary, before anything is copied or
/// solved: over `--max-solves` (naming the file, pointing at the realisations), and over the
/// memory limit for 10 000 load cases with one diagnostic naming the case and speed and
/// blaming the realisations; `--max-solves` allows more.
#[test]
fn runs_are_bounded_before_solving() {
    use assert_cmd::cargo::CommandCargoExt as _;
    let dir = std::env::temp_dir().join(format!("trackcheck-budget-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let speeds: Vec<String> = (0..200)
        .map(|i| format!("{} km/h", 40.0 + 0.5 * i as f64))
        .collect();
    let file = |r: usize| {
        let cases: String = (0..50)
            .map(|i| {
                format!(
                    "  - {{name: c{i}, irregularity: {{spectrum: {{name: german-low, band: \
                     {{from: 1 m, to: 30 m}}, realisations: {r}, seed: {i}}}}}}}\n"
                )
            })
            .collect();
        let path = dir.join(format!("many-{r}.yaml"));
        std::fs::write(
            &path,
            format!(
                "schema: trackcheck-cases/1\nspeeds: [{}]\ncases:\n{cases}",
                speeds.join(", ")
            ),
        )
        .unwrap();
        path
    };
    let run = |path: &Path, extra: &[&str]| {
        let clock = std::time::Instant::now();
        let out = std::process::Command::cargo_bin("trackcheck")
            .unwrap()
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .args(["check", "presets/rpfs.yaml", "--cases"])
            .arg(path)
            .args(extra)
            .output()
            .unwrap();
        let seconds = clock.elapsed().as_secs_f64();
        (out, seconds)
    };
    let many = file(1000);
    let (out, seconds) = run(&many, &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(seconds < 10.0, "{seconds} s");
    assert!(
        err.contains("trackcheck::pipeline::too_many_solves"),
        "{err}"
    );
    assert!(err.contains("10000000 solves"), "{err}");
    assert!(err.contains("many-1000.yaml"), "{err}");
    assert!(err.contains("--max-solves"), "{err}");
    let (out, seconds) = run(&many, &["--max-solves", "1e8"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(seconds < 20.0, "{seconds} s");
    assert_eq!(
        err.matches("trackcheck::pipeline::cases_too_large").count(),
        1,
        "{err}"
    );
    assert!(err.contains("under case `c0`"), "{err}");
    // The speed of the largest estimate (which one depends on how the grid's cut-offs step
    // with the speed, method.md §4), named as the file's speeds are.
    let speed: f64 = err
        .split(" km/h needs about")
        .next()
        .and_then(|head| head.rsplit("at ").next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no speed named: {err}"));
    assert!((40.0..=139.5).contains(&speed), "{err}");
    assert!(err.contains("realisations of case `c0`"), "{err}");
    assert!(
        err.contains("driven by the realisations of case `c0`"),
        "{err}"
    );
    assert!(!err.contains("solve 1"), "{err}");
    let (out, _) = run(&many, &["--max-solves", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("trackcheck::cli::max_solves"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `sweep --speed` applies a design's speed checks and the load-case files' order rule:
/// the hard range (no NaN, no 309 digits), a tiny step counted without overflow.
#[test]
fn sweep_speeds_are_checked_alike() {
    use assert_cmd::cargo::CommandCargoExt as _;
    for (speed, want) in [
        ("80,80", "the speeds are not increasing"),
        ("120,80", "the speeds are not increasing"),
        ("1e-308", "out of range"),
        ("1e308", "out of range, got 1.0e308 km/h"),
        ("40:160:1e-300", "gives 1.2e302 speeds"),
    ] {
        let out = std::process::Command::cargo_bin("trackcheck")
            .unwrap()
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env("NO_COLOR", "1")
            .args(["sweep", "presets/rpfs.yaml", "--speed", speed])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{speed}: {err}");
        assert!(err.contains("trackcheck::cli::speed"), "{speed}: {err}");
        assert!(err.contains(want), "{speed}: {err}");
        assert!(
            !err.contains("NaN") && !err.contains("inf"),
            "{speed}: {err}"
        );
    }
}
