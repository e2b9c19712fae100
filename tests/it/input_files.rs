//! Bad input files through the binary: devices, FIFOs, directories, oversized and non-UTF-8
//! files are refused with a coded diagnostic and exit 2, quickly and without filling memory;
//! an output that is an input of the run is refused before anything is written; the YAML
//! reader's limits say what they are; `verify`'s time-domain settings have hard ranges and an
//! estimate. Every run here stops before solving.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use assert_cmd::cargo::CommandCargoExt as _;

const SHENG: &str = "presets/sheng2007-ballasted.yaml";

fn tc() -> Command {
    let mut c = Command::cargo_bin("trackcheck").unwrap();
    c.current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .env("COLUMNS", "1000")
        .stdin(Stdio::null());
    c
}

/// Runs `args`, killing the process (and failing) after 60 s: a hang is a failure, not a
/// stuck test suite (every run here takes well under a second in release, a few in debug).
fn run(args: &[&str]) -> Output {
    let mut child = tc()
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return child.wait_with_output().unwrap();
        }
        if start.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("`trackcheck {}` did not finish in 60 s", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Exit 2 with `code` on stderr; returns stderr.
fn refused(args: &[&str], code: &str) -> String {
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(code), "{args:?}: no {code} in {err}");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    err
}

/// A fresh temporary directory for one test.
fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trackcheck-it-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn root(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// A design whose profile file is `target` (a symlink to it, in a fresh directory).
fn profile_design(dir: &Path, target: &Path) -> PathBuf {
    std::os::unix::fs::symlink(target, dir.join("level.csv")).unwrap();
    let design = dir.join("d.yaml");
    std::fs::write(
        &design,
        "extends: rpfs\nirregularity:\n  profile:\n    file: level.csv\n",
    )
    .unwrap();
    design
}

fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.to_str().unwrap()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo");
}

/// A profile that is a symlink to /dev/zero or /dev/urandom, or a FIFO; `--cases` and
/// `validate` of /dev/zero, a FIFO and a directory: refused at once, before any byte is read.
#[test]
fn devices_fifos_and_directories_are_not_read() {
    let dir = temp("devices");
    for dev in ["/dev/zero", "/dev/urandom"] {
        let sub = dir.join(&dev[5..]);
        std::fs::create_dir_all(&sub).unwrap();
        let design = profile_design(&sub, Path::new(dev));
        let err = refused(&["validate", s(&design)], "trackcheck::input::not_a_file");
        assert!(
            err.contains("a character device, not a regular file"),
            "{err}"
        );
    }
    let fifo = dir.join("fifo");
    mkfifo(&fifo);
    let sub = dir.join("fifo-profile");
    std::fs::create_dir_all(&sub).unwrap();
    let design = profile_design(&sub, &fifo);
    let err = refused(&["check", s(&design)], "trackcheck::input::not_a_file");
    assert!(err.contains("a FIFO (named pipe)"), "{err}");
    refused(
        &["check", SHENG, "--cases", s(&fifo)],
        "trackcheck::input::not_a_file",
    );
    refused(
        &["check", SHENG, "--cases", "/dev/zero"],
        "trackcheck::input::not_a_file",
    );
    refused(&["validate", "/dev/zero"], "trackcheck::input::not_a_file");
    refused(&["validate", s(&fifo)], "trackcheck::input::not_a_file");
    refused(
        &["check", SHENG, "--rules", s(&fifo)],
        "trackcheck::input::not_a_file",
    );
    let err = refused(&["validate", s(&dir)], "trackcheck::input::not_a_file");
    assert!(err.contains("a directory"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A design file over 8 MiB and a file that is not UTF-8 are refused, with the limit and the
/// first invalid byte's place.
#[test]
fn oversized_and_non_utf8_files_are_refused() {
    let dir = temp("size");
    let big = dir.join("big.yaml");
    let mut text = String::from("extends: rpfs\n");
    let line = format!("# {}\n", "x".repeat(1021));
    while text.len() <= 8 << 20 {
        text.push_str(&line);
    }
    std::fs::write(&big, &text).unwrap();
    let err = refused(&["validate", s(&big)], "trackcheck::input::file_too_large");
    assert!(
        err.contains("more than trackcheck's limit of 8 MiB for a design file"),
        "{err}"
    );
    let latin1 = dir.join("latin1.yaml");
    std::fs::write(&latin1, b"extends: rpfs\nname: caf\xe9\n").unwrap();
    let err = refused(&["validate", s(&latin1)], "trackcheck::input::not_text");
    assert!(err.contains("byte offset 23 (line 2, column 10)"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `-o` naming the design, the load-case file or the profile file, `--figure` naming a rule
/// file, `--report` holding the design and `solve --out` over the profile: exit 2, naming
/// both, and the input is left as it was.
#[test]
fn outputs_never_overwrite_inputs() {
    let dir = temp("clobber");
    let design = dir.join("self.yaml");
    std::fs::copy(root(SHENG), &design).unwrap();
    let before = std::fs::read(&design).unwrap();
    let d = s(&design);
    let err = refused(&["check", d, "-o", d], "trackcheck::cli::overwrites_input");
    assert!(err.contains("is the input file"), "{err}");
    // Another spelling of the same file.
    let other = format!("{}/./self.yaml", s(&dir));
    refused(
        &["check", d, "--output", &other],
        "trackcheck::cli::overwrites_input",
    );
    let cases = dir.join("c.yaml");
    std::fs::copy(root("examples/cases/metro-120.yaml"), &cases).unwrap();
    let c = s(&cases);
    refused(
        &["check", d, "--cases", c, "-o", c],
        "trackcheck::cli::overwrites_input",
    );
    refused(
        &["compare", d, SHENG, "--figure", d],
        "trackcheck::cli::overwrites_input",
    );
    refused(
        &["check", d, "--report", s(&dir)],
        "trackcheck::cli::overwrites_input",
    );
    refused(&["sweep", d, "-o", d], "trackcheck::cli::overwrites_input");
    refused(
        &[
            "tune",
            d,
            "--vary",
            "fastener.stiffness=1e8:4e8",
            "--figure",
            d,
        ],
        "trackcheck::cli::overwrites_input",
    );
    // The profile CSV a design names.
    let pdir = dir.join("profile");
    std::fs::create_dir_all(&pdir).unwrap();
    let csv = pdir.join("level.csv");
    std::fs::copy(root("tests/fixtures/irregularity/level.csv"), &csv).unwrap();
    let pd = pdir.join("p.yaml");
    std::fs::copy(root("tests/fixtures/irregularity/profile.yaml"), &pd).unwrap();
    let csv_before = std::fs::read(&csv).unwrap();
    let err = refused(
        &["check", s(&pd), "-o", s(&csv)],
        "trackcheck::cli::overwrites_input",
    );
    assert!(err.contains("level.csv"), "{err}");
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&csv, &link).unwrap();
    refused(
        &["check", s(&pd), "-o", s(&link)],
        "trackcheck::cli::overwrites_input",
    );
    std::fs::copy(&csv, pdir.join("passage.csv")).unwrap();
    let pd2 = pdir.join("p2.yaml");
    std::fs::write(
        &pd2,
        std::fs::read_to_string(&pd)
            .unwrap()
            .replace("level.csv", "passage.csv"),
    )
    .unwrap();
    refused(
        &["solve", s(&pd2), "--out", s(&pdir)],
        "trackcheck::cli::overwrites_input",
    );
    assert_eq!(std::fs::read(&design).unwrap(), before);
    assert_eq!(std::fs::read(&csv).unwrap(), csv_before);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Two outputs of one run naming one place (`-o a.json --report ./a.json`, which does not
/// exist yet; `-o` and `--figure` by two spellings; `-o` inside the directory `--report`
/// replaces): exit 2 with `trackcheck::cli::same_output` naming both arguments, and nothing is
/// written.
#[test]
fn two_outputs_never_name_one_file() {
    let dir = temp("same-output");
    let a = dir.join("a.json");
    let a2 = format!("{}/./a.json", s(&dir));
    let err = refused(
        &["check", SHENG, "-o", s(&a), "--report", &a2],
        "trackcheck::cli::same_output",
    );
    for named in ["--output", s(&a), "--report", &a2, "name the same file"] {
        assert!(err.contains(named), "no {named:?} in {err}");
    }
    let f = dir.join("f.svg");
    let f2 = format!("{}/sub/../f.svg", s(&dir));
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let err = refused(
        &["compare", SHENG, SHENG, "-o", s(&f), "--figure", &f2],
        "trackcheck::cli::same_output",
    );
    assert!(
        err.contains("--figure") && err.contains("--output"),
        "{err}"
    );
    refused(
        &[
            "sweep",
            SHENG,
            "--speed",
            "100,120",
            "-o",
            &f2,
            "--figure",
            s(&f),
        ],
        "trackcheck::cli::same_output",
    );
    let annex = dir.join("annex");
    refused(
        &[
            "check",
            SHENG,
            "--report",
            s(&annex),
            "-o",
            s(&annex.join("x.md")),
        ],
        "trackcheck::cli::same_output",
    );
    // Nothing was written: the directory holds only the `sub` made above.
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(left, ["sub"]);
    assert_eq!(std::fs::read_dir(dir.join("sub")).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A 250 001-value list on one 500 KB line, an alias bomb and deep nesting on one 200 KB
/// line: the YAML reader's limits, said as limits with what to do, and snippets of a window of
/// the line.
#[test]
fn yaml_limits_are_explained() {
    let dir = temp("yaml");
    let table = dir.join("table.yaml");
    std::fs::write(&table, format!("a: [{}]\n", vec!["0"; 250_001].join(","))).unwrap();
    let err = refused(&["validate", s(&table)], "trackcheck::yaml::limit");
    assert!(err.contains("more than 250 000 YAML nodes"), "{err}");
    assert!(
        !err.contains("budget breached") && !err.contains("indentation"),
        "{err}"
    );
    assert!(
        err.len() < 3000,
        "{} bytes of diagnostic:\n{err}",
        err.len()
    );

    let bomb = dir.join("bomb.yaml");
    let mut text = String::from("a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n");
    for i in 1..10 {
        let p = i - 1;
        text.push_str(&format!(
            "a{i}: &a{i} [*a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}, *a{p}]\n"
        ));
    }
    std::fs::write(&bomb, &text).unwrap();
    let err = refused(&["validate", s(&bomb)], "trackcheck::yaml::limit");
    assert!(!err.contains("budget breached"), "{err}");

    let deep = dir.join("deep.yaml");
    let n = 100_000;
    std::fs::write(&deep, format!("a: {}{}\n", "[".repeat(n), "]".repeat(n))).unwrap();
    let err = refused(&["validate", s(&deep)], "trackcheck::yaml::limit");
    assert!(
        err.contains("nests lists and mappings deeper than 64 levels"),
        "{err}"
    );
    assert!(!err.contains("Depth {"), "{err}");
    assert!(
        err.len() < 3000,
        "{} bytes of diagnostic:\n{err}",
        err.len()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `verify`'s settings outside their ranges, or too large for `--max-memory`, are refused
/// before anything is allocated, naming the argument.
#[test]
fn verify_settings_have_ranges_and_an_estimate() {
    for (flag, value) in [
        ("--steps-per-cycle", "1000000000"),
        ("--steps-per-cycle", "NaN"),
        ("--rail-elements", "100000000"),
        ("--rail-elements", "0"),
        ("--max-element", "1e-9"),
        ("--max-element", "inf"),
    ] {
        let err = refused(
            &["verify", SHENG, flag, value],
            "trackcheck::cli::verify_settings",
        );
        assert!(err.contains(&format!("{flag} must be from")), "{err}");
    }
    let err = refused(
        &[
            "verify",
            "presets/rpfs.yaml",
            "--steps-per-cycle",
            "1000",
            "--max-memory",
            "64MiB",
        ],
        "trackcheck::cli::verify_too_large",
    );
    assert!(err.contains("--steps-per-cycle"), "{err}");
    let err = refused(
        &[
            "verify",
            SHENG,
            "--rail-elements",
            "64",
            "--max-element",
            "0.05",
            "--max-memory",
            "16MiB",
        ],
        "trackcheck::cli::verify_too_large",
    );
    assert!(err.contains("--rail-elements"), "{err}");
    // An odd count is rounded to even, and said.
    let err = refused(
        &[
            "verify",
            SHENG,
            "--rail-elements",
            "3",
            "--max-memory",
            "1KiB",
        ],
        "trackcheck::cli::verify_too_large",
    );
    assert!(err.contains("--rail-elements 3 is used as 4"), "{err}");
}
