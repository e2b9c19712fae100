//! Hostile input never crashes, exhausts the machine or prints a wrong number (issue 15): rule
//! files with impossible limits, duplicate and unprintable names, study arguments outside what
//! a design file accepts, non-finite results, and property tests that drive the binary with
//! mutated presets, speeds, tune ranges and rule limits.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;

#[path = "it/common/mod.rs"]
mod common;

const BIN: &str = env!("CARGO_BIN_EXE_trackcheck");

fn trackcheck() -> Command {
    let mut c = Command::new(BIN);
    c.env("RAYON_NUM_THREADS", "2")
        .env("NO_COLOR", "1")
        .env("COLUMNS", "100")
        .arg("--color")
        .arg("never");
    c
}

/// A finished run: exit code (negative: killed by that signal), stdout, stderr, peak resident
/// memory in bytes and wall time.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
    rss: f64,
    seconds: f64,
}

/// Runs `cmd`, killing it after `limit` (a hang is a failure of the caller's property), and
/// measures its peak resident memory (`wait4`, `ru_maxrss` in KiB on Linux).
#[cfg(target_os = "linux")]
fn run(cmd: &mut Command, limit: Duration) -> Run {
    let started = Instant::now();
    let mut child = cmd
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn trackcheck");
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let reader_out = std::thread::spawn(move || {
        let mut s = Vec::new();
        out.read_to_end(&mut s).ok();
        s
    });
    let reader_err = std::thread::spawn(move || {
        let mut s = Vec::new();
        err.read_to_end(&mut s).ok();
        s
    });
    let pid = child.id() as libc::pid_t;
    let (mut status, mut usage): (libc::c_int, libc::rusage) = (0, unsafe {
        // SAFETY: an all-zero rusage is a valid value.
        std::mem::zeroed()
    });
    loop {
        // SAFETY: `pid` is our own child, which nothing else waits for.
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            break;
        }
        assert_eq!(r, 0, "wait4: {}", std::io::Error::last_os_error());
        if started.elapsed() > limit {
            child.kill().ok();
            // SAFETY: as above; this reaps the killed child.
            unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    std::mem::forget(child);
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -libc::WTERMSIG(status)
    };
    Run {
        code,
        stdout: String::from_utf8_lossy(&reader_out.join().unwrap()).into_owned(),
        stderr: String::from_utf8_lossy(&reader_err.join().unwrap()).into_owned(),
        rss: usage.ru_maxrss as f64 * 1024.0,
        seconds: started.elapsed().as_secs_f64(),
    }
}

fn tmp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackcheck-robust-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Every broken rule fixture fails with the code its first line names; every problem of the
/// file is reported; the rendered diagnostics are snapshotted.
#[test]
fn invalid_rule_fixtures() {
    let dir = Path::new("tests/fixtures/invalid/rules");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 3);
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{} lacks `# expect: CODE`", path.display()))
            .trim()
            .to_string();
        let name = path.display().to_string();
        let err = trackcheck::rules::spec::load(&[(name.clone(), text.clone())]).expect_err(&name);
        assert!(
            err.problems.iter().any(|p| p.code == expected),
            "{name}: no {expected} among {:?}",
            err.problems.iter().map(|p| &p.code).collect::<Vec<_>>()
        );
        let rendered = trackcheck::diag::render(&err, false, 80);
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        insta::with_settings!({
            snapshot_path => "snapshots/invalid-rules",
            prepend_module_to_snapshot => false,
            description => name.clone(),
            omit_expression => true,
        }, {
            insta::assert_snapshot!(stem, rendered);
        });
    }
}

/// Negative limits: every magnitude's is an error (all three collected), the signed minimum
/// reaction's is not; out-of-range factors and values, and a unit-less length, are errors.
#[test]
fn limits_on_magnitudes_and_ranges() {
    let load = |f: &str| {
        let path = format!("tests/fixtures/invalid/rules/{f}.yaml");
        let text = std::fs::read_to_string(&path).unwrap();
        trackcheck::rules::spec::load(&[(path, text)]).unwrap_err()
    };
    let neg = load("negative-limits");
    let codes: Vec<&str> = neg.problems.iter().map(|p| p.code.as_str()).collect();
    assert_eq!(
        codes,
        vec!["trackcheck::rules::negative_limit"; 3],
        "{:?}",
        neg.problems
    );
    assert!(
        !trackcheck::diag::render(&neg, false, 100).contains("reaction-signed"),
        "the signed metric's negative limit was rejected"
    );
    let range = load("out-of-range-limits");
    assert_eq!(range.problems.len(), 4, "{:?}", range.problems);
    let text = trackcheck::diag::render(&range, false, 100);
    assert!(text.contains("at most 100"), "{text}");
    assert!(text.contains("has no unit"), "{text}");
    assert!(!text.contains("∞") && !text.contains("inf"), "{text}");
    let when = load("empty-when");
    assert_eq!(
        when.problems
            .iter()
            .filter(|p| p.code == "trackcheck::rules::empty_when")
            .count(),
        3
    );
}

/// Two designs with the same name: exit 2 before any solve, an error naming both files and
/// pointing at the second file's `name:`, and no report written.
#[test]
fn duplicate_names_name_both_files() {
    let dir = tmp_dir("dup");
    let out = dir.join("report.md");
    let r = run(
        trackcheck().args([
            "compare",
            "tests/fixtures/invalid/duplicate-name/a.yaml",
            "tests/fixtures/invalid/duplicate-name/b.yaml",
            "--output",
            out.to_str().unwrap(),
        ]),
        Duration::from_secs(30),
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.seconds < 10.0, "took {} s", r.seconds);
    assert!(r.stderr.contains("trackcheck::pipeline::duplicate_name"));
    assert!(
        r.stderr
            .contains("tests/fixtures/invalid/duplicate-name/a.yaml")
    );
    assert!(
        r.stderr
            .contains("tests/fixtures/invalid/duplicate-name/b.yaml")
    );
    assert!(r.stderr.contains("name: viaduct-k12"), "{}", r.stderr);
    assert!(!out.exists(), "a report was written");
    insta::assert_snapshot!("duplicate_names", r.stderr);
    std::fs::remove_dir_all(&dir).ok();
}

/// NUL, BEL and ESC in names never reach the terminal: the diagnostic quotes the file's escapes,
/// and no control byte appears in any output.
#[test]
fn control_characters_never_reach_the_terminal() {
    let r = run(
        trackcheck().args([
            "validate",
            "tests/fixtures/invalid/name-control-characters.yaml",
        ]),
        Duration::from_secs(30),
    );
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert_eq!(r.stderr.matches("trackcheck::input::text").count(), 2);
    assert!(r.stderr.contains("U+0007 (BEL)"), "{}", r.stderr);
    assert!(r.stderr.contains("U+0000 (NUL)"), "{}", r.stderr);
    for out in [&r.stdout, &r.stderr] {
        assert!(
            !out.chars()
                .any(|c| c.is_control() && !matches!(c, '\n' | '\t')),
            "a control character was printed: {out:?}"
        );
    }
}

/// Values from the command line pass the design file's checks, pointed at the argument:
/// negative and zero stiffness, a zero-width tolerance; an absurd speed is refused at once by
/// the hard range of `train.speed`. Nothing is solved.
#[test]
fn study_arguments_pass_the_same_validation() {
    let cases: [(&[&str], &str, &str); 5] = [
        (
            &[
                "tune",
                "presets/rpfs.yaml",
                "--vary",
                "support.stiffness=-1e7:1e8",
            ],
            "trackcheck::cli::vary",
            "`support.stiffness` must be positive, got -1.0e7 N/m",
        ),
        (
            &[
                "tune",
                "presets/rpfs.yaml",
                "--vary",
                "support.stiffness=0:1e8",
            ],
            "trackcheck::cli::vary",
            "must be positive",
        ),
        (
            &[
                "tune",
                "presets/rpfs.yaml",
                "--vary",
                "support.loss-factor=0.1:3",
            ],
            "trackcheck::cli::vary",
            "must lie in [0, 2)",
        ),
        (
            &[
                "tune",
                "presets/rpfs.yaml",
                "--vary",
                "support.stiffness=1e7:1e8",
                "--tolerance",
                "1e-20",
            ],
            "trackcheck::cli::tolerance",
            "from 1e-6 to 0.5",
        ),
        (
            &["sweep", "presets/rpfs.yaml", "--speed", "1e9"],
            "trackcheck::cli::speed",
            "out of range",
        ),
    ];
    for (args, code, want) in cases {
        let r = run(trackcheck().args(args), Duration::from_secs(60));
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.seconds < 15.0, "{args:?} took {} s", r.seconds);
        assert!(r.stderr.contains(code), "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(want), "{args:?}: {}", r.stderr);
        assert!(
            !r.stderr.contains("solve 1:"),
            "{args:?} solved: {}",
            r.stderr
        );
    }
    let r = run(
        trackcheck().args([
            "tune",
            "presets/rpfs.yaml",
            "--vary",
            "support.stiffness=-1e7:1e8",
        ]),
        Duration::from_secs(60),
    );
    insta::assert_snapshot!("tune_negative_stiffness", r.stderr);
}

/// The finite-number boundary: a solution of Sheng's track with one NaN (or infinity) put in
/// each quantity in turn is refused by `solve::check_finite`, naming that quantity; the
/// untouched solution passes. (A design value that drove the old solver to NaN, a bearing
/// stiffness of 1e-308 N/m, no longer does: the boundary is tested on the solution itself.)
#[test]
fn non_finite_results_are_errors_naming_the_quantity() {
    use trackcheck::solve::{self, SolveError};
    let mut design = common::sheng();
    design.train = common::single_wheel(20.0, 100e3);
    let clean = solve::solve(&design).unwrap();
    assert!(solve::check_finite(&clean).is_ok());
    let named = |s: &trackcheck::solve::Solution| match solve::check_finite(s) {
        Err(SolveError::NonFiniteResult { what }) => what,
        other => panic!("expected a non-finite error, got {other:?}"),
    };
    let mut s = clean.clone();
    s.wheels[0].force.values[3] = f64::NAN;
    assert_eq!(named(&s), "wheel/rail force");
    let mut s = clean.clone();
    s.wheels[0].rail_displacement.values[0] = f64::INFINITY;
    assert_eq!(named(&s), "rail displacement under a wheel");
    let mut s = clean.clone();
    s.passage.fastener_force.history.values[1] = f64::NEG_INFINITY;
    assert_eq!(named(&s), "fastener force");
    let mut s = clean;
    s.info.residual = f64::NAN;
    assert_eq!(named(&s), "solver residual");
}

/// The values every field is tried with: zero, negative, tiny, huge, NaN, ±∞, a list, a string.
const VALUES: &[&str] = &[
    "0", "-1", "1e-308", "1e308", ".nan", ".inf", "-.inf", "1e20", "1e-20", "[1, 2]", "text",
];

/// The presets and the dotted paths of their scalar fields (`fastener.stiffness`), read from
/// the files: `key: value` lines, nested by indentation, outside lists.
fn preset_fields() -> Vec<(String, Vec<String>)> {
    let mut out = Vec::new();
    for preset in ["sheng2007-ballasted", "rpfs", "ssfs", "dbb"] {
        let text = std::fs::read_to_string(format!("presets/{preset}.yaml")).unwrap();
        let mut stack: Vec<(usize, String)> = Vec::new();
        let mut fields = Vec::new();
        for line in text.lines() {
            let content = line.split(" #").next().unwrap_or("");
            let t = content.trim_start();
            if t.is_empty() || t.starts_with('#') || t.starts_with('-') {
                continue;
            }
            let indent = content.len() - t.len();
            let Some((key, value)) = t.split_once(':') else {
                continue;
            };
            while stack.last().is_some_and(|(i, _)| *i >= indent) {
                stack.pop();
            }
            let path: Vec<&str> = stack
                .iter()
                .map(|(_, k)| k.as_str())
                .chain([key.trim()])
                .collect();
            let path = path.join(".");
            if value.trim().is_empty() {
                stack.push((indent, key.trim().to_string()));
            } else if !["extends", "name", "description", "kind"].contains(&path.as_str())
                && !value.trim().starts_with('[')
            {
                fields.push(path);
            }
        }
        assert!(fields.len() >= 10, "{preset}: {fields:?}");
        out.push((preset.to_string(), fields));
    }
    out
}

/// A design that extends `preset` with `path` set to `value`.
fn mutated(preset: &str, path: &str, value: &str) -> String {
    let mut text = format!("extends: {preset}\nname: mutated\n");
    let parts: Vec<&str> = path.split('.').collect();
    for (depth, p) in parts.iter().enumerate() {
        let indent = "  ".repeat(depth);
        if depth + 1 == parts.len() {
            text.push_str(&format!("{indent}{p}: {value}\n"));
        } else {
            text.push_str(&format!("{indent}{p}:\n"));
        }
    }
    text
}

/// The properties of every run: an exit code of 0, 1 or 2 (never 101, never a signal), no
/// panic, no NaN or infinity in the output, within its memory limit.
fn assert_well_behaved(what: &str, r: &Run, max_memory: f64) -> Result<(), TestCaseError> {
    prop_assert!(
        (0..=2).contains(&r.code),
        "{what}: exit {} after {:.1} s\n{}",
        r.code,
        r.seconds,
        r.stderr
    );
    prop_assert!(!r.stderr.contains("panicked"), "{what}: {}", r.stderr);
    for bad in ["NaN", "∞", " inf "] {
        prop_assert!(!r.stdout.contains(bad), "{what}: {bad} in\n{}", r.stdout);
    }
    prop_assert!(
        r.rss <= max_memory,
        "{what}: peak memory {:.0} MB above the limit",
        r.rss / 1e6
    );
    Ok(())
}

fn field_case() -> impl Strategy<Value = (usize, usize, usize)> {
    (0usize..4, any::<usize>(), 0..VALUES.len())
}

/// Found by the property test below (a random seed, before the seed was fixed): a bearing of
/// 1e-308 N/m carries reactions near 1e-310 N, which the report's rounding turned into "NaN
/// kN". The report now shows 0 kN.
#[test]
fn a_vanishing_bearing_stiffness_reports_finite_reactions() {
    let dir = tmp_dir("bearing-1e-308");
    let file = dir.join("mutated.yaml");
    std::fs::write(&file, mutated("rpfs", "girder.bearing.stiffness", "1e-308")).unwrap();
    let path = file.to_str().unwrap();
    let solved = run(
        trackcheck().args(["solve", path, "--max-memory", "1GiB"]),
        Duration::from_secs(240),
    );
    assert_well_behaved("rpfs bearing 1e-308", &solved, 1024.0 * 1024.0 * 1024.0).unwrap();
    assert_eq!(solved.code, 0, "{}", solved.stderr);
    std::fs::remove_dir_all(&dir).ok();
}

proptest! {
    // A fixed seed: CI runs the same cases every time (PROPTEST_RNG_SEED=<n> explores others;
    // the seed that found the bearing case above was random).
    #![proptest_config(ProptestConfig {
        cases: 16,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(
            std::env::var("PROPTEST_RNG_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(0x7c_2026),
        ),
        ..ProptestConfig::default()
    })]

    /// One field of one preset set to a hostile value: `validate` exits 0 or 2; what it
    /// accepts, `solve --max-memory 1GiB` solves, refuses or reports, within the limit.
    #[test]
    fn mutated_presets_through_the_binary((p, f, v) in field_case()) {
        let presets = preset_fields();
        let (preset, fields) = &presets[p];
        let field = &fields[f % fields.len()];
        let value = VALUES[v];
        let dir = tmp_dir(&format!("prop-{p}-{}-{v}", f % fields.len()));
        let file = dir.join("mutated.yaml");
        std::fs::write(&file, mutated(preset, field, value)).unwrap();
        let what = format!("{preset} {field} = {value}");
        let path = file.to_str().unwrap();
        let checked = run(trackcheck().args(["validate", path]), Duration::from_secs(30));
        assert_well_behaved(&what, &checked, 256e6)?;
        prop_assert!(checked.code != 1, "{what}: validate exits 1");
        if checked.code == 0 {
            let gib = 1024.0 * 1024.0 * 1024.0;
            let solved = run(
                trackcheck().args(["solve", path, "--max-memory", "1GiB"]),
                Duration::from_secs(240),
            );
            assert_well_behaved(&what, &solved, gib)?;
            prop_assert!(solved.code != 1, "{what}: solve exits 1");
        }
        std::fs::remove_dir_all(&dir).ok();
    }

    /// The same values as a sweep speed, a tune range and a rule limit: every run exits 0, 1
    /// or 2 at once (the resource model refuses what validation lets through under 64 MiB).
    #[test]
    fn hostile_study_arguments_and_limits(a in 0..VALUES.len(), b in 0..VALUES.len(), unit in any::<bool>()) {
        let (va, vb) = (VALUES[a], VALUES[b]);
        let small = 64.0 * 1024.0 * 1024.0 * 4.0;
        let sweep = run(
            trackcheck().args(["sweep", "presets/rpfs.yaml", "--speed", va, "--max-memory", "64MiB"]),
            Duration::from_secs(30),
        );
        assert_well_behaved(&format!("sweep --speed {va}"), &sweep, small)?;
        let vary = format!("fastener.stiffness={va}:{vb}");
        let tune = run(
            trackcheck().args(["tune", "presets/rpfs.yaml", "--vary", &vary, "--max-memory", "64MiB"]),
            Duration::from_secs(30),
        );
        assert_well_behaved(&format!("tune --vary {vary}"), &tune, small)?;
        let dir = tmp_dir(&format!("rule-{a}-{b}-{unit}"));
        let rules = dir.join("rules.yaml");
        let limit = if unit { format!("{va} mm") } else { va.to_string() };
        std::fs::write(
            &rules,
            format!(
                "schema: trackcheck-rules/1\nrules:\n  - id: r\n    title: t\n    document: d\n    \
                 metric: rail.displacement.max\n    comparison: \"<=\"\n    limit: {limit}\n    \
                 severity: deny\n    confidence: unverified\n    help: h\n  - id: f\n    title: t\n    \
                 document: d\n    metric: fastener.uplift.max\n    comparison: \"<=\"\n    \
                 limit: {{design: fastener.clip-force-per-seat, factor: {vb}}}\n    severity: deny\n    \
                 confidence: unverified\n    help: h\n"
            ),
        )
        .unwrap();
        let listed = run(
            trackcheck().args(["rules", rules.to_str().unwrap()]),
            Duration::from_secs(30),
        );
        assert_well_behaved(&format!("rules with limit {limit}, factor {vb}"), &listed, small)?;
        prop_assert!(listed.code != 1);
        std::fs::remove_dir_all(&dir).ok();
    }
}
