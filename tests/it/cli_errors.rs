//! Errors as values through the binary: every command exits 2 when stdout cannot be written,
//! none panics when stderr is closed or full, argument errors carry their `trackcheck::cli::…`
//! code, and diagnostics wrap at `COLUMNS`. See: issue 11 item 4, issue 15 item 6.

use std::fs::File;
use std::process::{Command, Output, Stdio};

use assert_cmd::cargo::CommandCargoExt as _;

const SHENG: &str = "presets/sheng2007-ballasted.yaml";
const SOFT: &str = "tests/fixtures/rules/sheng-soft.yaml";

fn tc() -> Command {
    let mut c = Command::cargo_bin("trackcheck").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .env_remove("COLUMNS");
    c
}

fn full() -> Stdio {
    Stdio::from(File::options().write(true).open("/dev/full").unwrap())
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Every command that prints to stdout, on inputs it accepts (the cheap Sheng track for the
/// solving ones).
const PRINTING: &[&[&str]] = &[
    &["presets"],
    &["presets", "ssfs"],
    &["init", "--preset", "rpfs"],
    &["validate", SHENG],
    &["rules"],
    &["rules", "--metrics"],
    &["explain", "rail-displacement"],
    &["explain", "fastener.uplift.max"],
    &["solve", SHENG],
    &["check", SHENG],
    &["compare", SHENG, SOFT],
    &["sweep", SHENG, "--speed", "40,60"],
    &[
        "tune",
        SHENG,
        "--vary",
        "fastener.stiffness=1e8:4e8",
        "--samples",
        "2",
        "--no-refine",
    ],
    &["verify", SHENG],
];

/// With stdout on a full device every command exits 2 and says why, with the code; the same
/// command with stdout discarded exits 0 or 1 (so the 2 is the write, not the input).
#[test]
fn a_failed_write_to_stdout_exits_2() {
    for args in PRINTING {
        let ok = tc().args(*args).stdout(Stdio::null()).output().unwrap();
        let code = ok.status.code();
        assert!(
            code == Some(0) || code == Some(1),
            "{args:?}: {code:?}\n{}",
            text(&ok.stderr)
        );
        let o = tc().args(*args).stdout(full()).output().unwrap();
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}:\n{err}");
        assert!(err.contains("trackcheck::cli::write"), "{args:?}:\n{err}");
        assert!(err.contains("cannot write to stdout"), "{args:?}:\n{err}");
    }
}

/// A closed stderr is not an error; a full one is (exit 2) whenever something had to be said
/// there; neither panics (exit 101).
#[test]
fn a_closed_or_full_stderr_never_panics() {
    let o = tc()
        .args(["explain", "nosuch"])
        .stderr(full())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    // Nothing to say on stderr: a full stderr does not matter.
    let o = tc().args(["presets"]).stderr(full()).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert!(!o.stdout.is_empty());
    // `check --format json` states its summary on stderr: it could not, so exit 2, with the
    // report on stdout all the same.
    let o = tc()
        .args(["check", SHENG, "--format", "json"])
        .stderr(full())
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap();
    // A closed stderr (descriptor 2 not open at all).
    let bin = assert_cmd::cargo::cargo_bin("trackcheck");
    for args in [
        "explain nosuch",
        "presets nosuch",
        "validate no/such/file.yaml",
    ] {
        let o = Command::new("sh")
            .arg("-c")
            .arg(format!("exec 2>&-; '{}' {args}", bin.display()))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args}");
    }
}

fn run(args: &[&str]) -> Output {
    tc().args(args).output().unwrap()
}

/// Argument errors are diagnostics with a stable code and a help line, exit 2.
#[test]
fn argument_errors_are_coded() {
    let cases: &[(&[&str], &str, &str)] = &[
        (
            &["compare", SHENG, SOFT, "--baseline", "sheng-sof"],
            "trackcheck::cli::baseline",
            "did you mean `sheng-soft`?",
        ),
        (
            &[
                "compare",
                SHENG,
                SOFT,
                "--figure",
                "/dev/null",
                "--figure-quantity",
                "bearing",
            ],
            "trackcheck::cli::figure_quantity",
            "bearing-force or girder-acceleration",
        ),
        (
            &["sweep", SHENG, "--speed", "fast"],
            "trackcheck::cli::speed",
            "--speed",
        ),
        (
            &[
                "sweep",
                SHENG,
                "--figure",
                "x.svg",
                "--figure-metric",
                "rail",
            ],
            "trackcheck::cli::figure_metric",
            "trackcheck rules --metrics",
        ),
        (
            &["tune", SHENG, "--vary", "rail.stiffness=1:2"],
            "trackcheck::cli::vary",
            "--vary",
        ),
        (
            &[
                "tune",
                SHENG,
                "--vary",
                "fastener.stiffness=1e8:4e8",
                "--tolerance",
                "2",
            ],
            "trackcheck::cli::tolerance",
            "from 1e-6 to 0.5",
        ),
        (
            &["verify", SHENG, "--tolerance=-1"],
            "trackcheck::cli::tolerance",
            "positive percentage",
        ),
        (
            &["verify", SHENG, "--steps-per-cycle", "4"],
            "trackcheck::cli::verify_settings",
            "must be from 8 to 1000",
        ),
        (
            &["explain", "rail-displacment"],
            "trackcheck::cli::unknown_id",
            "did you mean `rail-displacement`?",
        ),
        (
            &["presets", "rpf"],
            "trackcheck::cli::unknown_preset",
            "did you mean `rpfs`?",
        ),
        (
            &["init", "--preset", "rpfs", "--output", "presets/rpfs.yaml"],
            "trackcheck::cli::exists",
            "--force",
        ),
        (
            &["check", SHENG, "--rules", "no/such/rules.yaml"],
            "trackcheck::pipeline::read_rules",
            "no/such/rules.yaml",
        ),
    ];
    for (args, code, says) in cases {
        let o = run(args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}:\n{err}");
        assert!(o.stdout.is_empty(), "{args:?}");
        assert!(err.contains(code), "{args:?}: no {code} in\n{err}");
        assert!(err.contains(says), "{args:?}: no {says:?} in\n{err}");
        assert!(
            !err.contains("error: "),
            "{args:?}: an ad-hoc error line:\n{err}"
        );
        // An argument error points at the value on the command line.
        let points = ![
            "trackcheck::cli::exists",
            "trackcheck::pipeline::read_rules",
        ]
        .contains(code);
        assert_eq!(
            err.contains("─[command line:1:"),
            points,
            "{args:?}:\n{err}"
        );
    }
    // `--flag=value` is pointed at as well: the label's mark sits under the value.
    let err = text(&run(&["verify", SHENG, "--steps-per-cycle=4"]).stderr);
    let line = err
        .lines()
        .find(|l| l.contains("--steps-per-cycle=4"))
        .unwrap();
    let marks = err.lines().find(|l| l.contains('┬')).unwrap();
    let value_col = line.chars().count() - 1; // the `4` ends the command line
    assert_eq!(
        marks.chars().position(|c| c == '┬'),
        Some(value_col),
        "\n{err}"
    );
    // The look of an argument diagnostic, for review.
    let err = text(&run(&["compare", SHENG, SOFT, "--baseline", "sheng-sof"]).stderr);
    insta::assert_snapshot!("baseline_unknown", err);
}

/// Invalid designs are all reported, each file with its own diagnostic, with the warnings of
/// the valid ones, and nothing is solved.
#[test]
fn every_invalid_design_is_reported() {
    let o = run(&[
        "compare",
        SHENG,
        "tests/fixtures/invalid/unknown-key-typo.yaml",
        "no/such/design.yaml",
    ]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        err.contains("tests/fixtures/invalid/unknown-key-typo.yaml"),
        "{err}"
    );
    assert!(err.contains("trackcheck::yaml::unknown_key"), "{err}");
    assert!(err.contains("no/such/design.yaml"), "{err}");
    assert!(err.contains("trackcheck::input::io"), "{err}");
}

/// `COLUMNS` sets the width diagnostics wrap at: at 60 no line of the unknown-metric
/// diagnostic is wider than 60 columns; at 100 its help line is one line wider than that.
#[test]
fn diagnostics_wrap_at_columns() {
    let args = [
        "check",
        SHENG,
        "--rules",
        "tests/fixtures/rules/unknown-metric.yaml",
    ];
    let width = |cols: &str| {
        let o = tc().env("COLUMNS", cols).args(args).output().unwrap();
        assert_eq!(o.status.code(), Some(2));
        text(&o.stderr)
            .lines()
            .map(|l| l.chars().count())
            .max()
            .unwrap()
    };
    assert!(width("60") <= 60, "{}", width("60"));
    assert!(width("100") > 60 && width("100") <= 100);
    // Without COLUMNS (or with a value that is not a width) the width is 100.
    let o = tc().env("COLUMNS", "wide").args(args).output().unwrap();
    assert_eq!(
        text(&o.stderr),
        text(
            &tc()
                .env("COLUMNS", "100")
                .args(args)
                .output()
                .unwrap()
                .stderr
        )
    );
}

/// A solve that cannot reach its tolerance within `solver.max-iterations` says so with the
/// number of iterations the setting allows, not one more (issue 15, messages).
#[test]
fn non_convergence_counts_the_iterations_allowed() {
    let dir = std::env::temp_dir().join(format!("tc-notconv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let design = dir.join("tight.yaml");
    std::fs::write(
        &design,
        "extends: sheng2007-ballasted\nname: tight\nsolver:\n  tolerance: 1e-14\n  max-iterations: 3\n",
    )
    .unwrap();
    let o = run(&["solve", design.to_str().unwrap()]);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("trackcheck::solve::not_converged"), "{err}");
    // The message wraps at the terminal width: compare its words.
    let words: Vec<&str> = err
        .split(|c: char| c.is_whitespace() || c == '│')
        .filter(|w| !w.is_empty())
        .collect();
    assert!(words.join(" ").contains("after 3 iterations"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A bearing stiffness of 1e300 N/m (audit-det item 8) validates with an `implausible`
/// warning and then makes the lower-structure system numerically singular. Every loss factor of
/// the design is non-zero, so the help names the stiffness ratio and the extreme value, not
/// the loss factors.
#[test]
fn singular_help_names_the_stiffness_ratio() {
    let o = tc()
        .env("COLUMNS", "1000")
        .args([
            "solve",
            "tests/fixtures/invalid/bearing-stiffness-implausible.yaml",
        ])
        .output()
        .unwrap();
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    let err = err.split_whitespace().collect::<Vec<_>>().join(" ");
    for s in [
        "trackcheck::input::implausible",
        "trackcheck::solve::singular",
        "every loss factor is non-zero",
        "the stiffnesses span a ratio of",
        "to girder.bearing.stiffness 1.0e300 N/m",
        "ratios beyond about 1.0e12",
    ] {
        assert!(err.contains(s), "missing {s:?} in\n{err}");
    }
    assert!(
        !err.contains("give every component a non-zero loss factor"),
        "{err}"
    );
    assert!(!err.contains("undamped resonance falls"), "{err}");
}
