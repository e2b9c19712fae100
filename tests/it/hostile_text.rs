//! Text from input files never reaches the terminal or a report as control characters or as
//! characters that reorder or hide text (docs/input-reference.md, "Text in input files"): a
//! name taken from a file name, the names of a load-case file, the text fields of a rule file
//! and a bidirectional control in a name are refused by the one text check
//! (`trackcheck::input::text`, exit 2, pointed at the value); a file path is shown with its
//! control characters escaped. Nothing here solves.

use std::path::{Path, PathBuf};
use std::process::Command;

fn trackcheck() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_trackcheck"));
    c.env("NO_COLOR", "1").env("COLUMNS", "100");
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("trackcheck-text-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs the command: exit code, stdout and stderr, after checking that neither holds a control
/// character (but line breaks) or a character that reorders or hides text.
fn run(cmd: &mut Command) -> (i32, String, String) {
    let out = cmd.output().unwrap();
    let (o, e) = (
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    );
    for text in [&o, &e] {
        let bad: Vec<char> = text
            .chars()
            .filter(|&c| trackcheck::fmt::escape::is_hidden(c) && c != '\n')
            .collect();
        assert!(bad.is_empty(), "printed {bad:?}: {text}");
    }
    (out.status.code().unwrap_or(-1), o, e)
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A design without `name:` takes its file's name; an ESC there is refused as in `name:`,
/// pointing at the file, whose name is shown escaped.
#[test]
fn a_name_from_the_file_name_is_checked() {
    let dir = scratch("stem");
    let f = write(&dir, "\u{1b}[31mred\u{1b}[0m.yaml", "extends: dbb\n");
    let (code, _, err) = run(trackcheck().arg("validate").arg(&f));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("trackcheck::input::text"), "{err}");
    assert!(
        err.contains(r"taken from the file name") && err.contains(r"\u{1b}[31mred\u{1b}[0m.yaml"),
        "{err}"
    );
    assert!(err.contains("U+001B (ESC) at character 1"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A path with control characters is shown escaped, and the file (with a printable `name:`)
/// is valid.
#[test]
fn paths_are_shown_escaped() {
    let dir = scratch("path");
    let f = write(
        &dir,
        "p\u{1b}]0;TITLE\u{7},x:y%%.yaml",
        "extends: dbb\nname: fine\n",
    );
    let (code, out, err) = run(trackcheck().arg("validate").arg(&f));
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains(r"p\u{1b}]0;TITLE\u{7},x:y%%.yaml: valid design"),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Bidirectional controls and invisible characters in a name are refused, saying why; so are
/// a tab in `fastener.type` (one line: a table cell) and a CR in `description`. Line breaks
/// and tabs in `description` are text.
#[test]
fn names_hold_no_bidirectional_or_invisible_characters() {
    let dir = scratch("bidi");
    for (yaml, what) in [
        (
            r#"name: "ok\u202Edeliaf""#,
            "U+202E (right-to-left override) at character 3",
        ),
        (r#"name: "a\u202Cb""#, "U+202C (pop directional formatting)"),
        (r#"name: "a\u200Bb""#, "U+200B (zero-width space)"),
        (r#"name: "a\u2028b""#, "U+2028 (line separator)"),
        (
            "fastener: {type: \"a\\tb\"}",
            "`fastener.type` holds the control character U+0009 (tab)",
        ),
        ("description: \"a\\rb\"", "U+000D (carriage return)"),
    ] {
        let f = write(&dir, "d.yaml", &format!("extends: dbb\n{yaml}\n"));
        let (code, _, err) = run(trackcheck().arg("validate").arg(&f));
        assert_eq!(code, 2, "{yaml}: {err}");
        assert!(
            err.contains("trackcheck::input::text") && err.contains(what),
            "{yaml}: {err}"
        );
    }
    let f = write(
        &dir,
        "d.yaml",
        "extends: dbb\nname: \"Ü µ mi\\u200Ckhaham\"\ndescription: \"two\\nlines\\tand a tab\"\n",
    );
    let (code, _, err) = run(trackcheck().arg("validate").arg(&f));
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The names of a load-case file (its own, taken from its file name, and each case's) pass
/// the text check before anything is solved.
#[test]
fn load_case_names_are_checked() {
    let dir = scratch("cases");
    let case = "  - name: NAME\n    irregularity:\n      sine: {amplitude: 50 um, wavelength: 0.55238095 m}\n";
    let body = |top: &str, name: &str| {
        format!(
            "schema: trackcheck-cases/1\n{top}speeds: [80 km/h]\ncases:\n{}",
            case.replace("NAME", name)
        )
    };
    for (file, text, what) in [
        (
            "c.yaml",
            body("", r#""c\e[31mred""#),
            "`cases[0].name` holds the control character U+001B (ESC)",
        ),
        (
            "c.yaml",
            body("", r#""a\nb""#),
            "`cases[0].name` holds the control character U+000A (line break)",
        ),
        ("c.yaml", body("", r#""bell\a""#), "U+0007 (BEL)"),
        (
            "c.yaml",
            body("name: \"n\\0\"\n", "c"),
            "`name` holds the control character U+0000 (NUL)",
        ),
        (
            "\u{1b}]0;x\u{7}.yaml",
            body("", "c"),
            "the load-case file's name, taken from the file name",
        ),
    ] {
        let f = write(&dir, file, &text);
        let (code, _, err) = run(trackcheck()
            .args(["check", "presets/dbb.yaml", "--cases"])
            .arg(&f));
        assert_eq!(code, 2, "{text}: {err}");
        assert!(
            err.contains("trackcheck::input::text") && err.contains(what),
            "{text}: {err}"
        );
        std::fs::remove_file(&f).ok();
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Every text field of a rule file passes the text check: `explain` and `check --rules`
/// refuse the file, pointing at each field.
#[test]
fn rule_file_texts_are_checked() {
    let dir = scratch("rules");
    let rules = write(
        &dir,
        "r.yaml",
        r#"schema: trackcheck-rules/1
title: "file \e[1m"
rules:
  - id: esc-rule
    title: "t\e[31mred"
    document: "d\u202E"
    clause: "c\a"
    metric: girder.acceleration.max
    comparison: "<="
    limit: 5 m/s^2
    severity: deny
    confidence: project
    source: "two\nlines are fine"
    notes: "n\0"
    help: "h\e]0;X\a"
    statistic: {use: max, reason: "r\x7f"}
"#,
    );
    for args in [
        vec!["explain", "esc-rule", "--rules"],
        vec!["check", "presets/dbb.yaml", "--rules"],
    ] {
        let (code, _, err) = run(trackcheck().args(&args).arg(&rules));
        assert_eq!(code, 2, "{args:?}: {err}");
        for field in [
            "`title`",
            "`rules[0].title`",
            "`rules[0].document` holds the bidirectional control U+202E",
            "`rules[0].clause`",
            "`rules[0].notes`",
            "`rules[0].help`",
            "`statistic.reason` holds the control character U+007F (DEL)",
        ] {
            assert!(err.contains(field), "{args:?}: no {field}: {err}");
        }
        assert!(!err.contains("rules[0].source"), "{err}");
        assert_eq!(err.matches("trackcheck::input::text").count(), 7, "{err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
