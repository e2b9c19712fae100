//! The resource model against the real thing (issue 15): the estimate of `solve --dry-run` is
//! an upper bound on the measured peak resident memory of `solve`, within a factor 2, for the
//! presets and variants that stress each cost driver; its grid is the grid the solve reports;
//! the heavy designs of the issue are refused at once.

use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::Instant;

const BIN: &str = env!("CARGO_BIN_EXE_trackcheck");
/// Thread count of every run, so the estimate and the measurement see the same scratch.
const THREADS: &str = "2";

fn trackcheck() -> Command {
    let mut c = Command::new(BIN);
    c.env("RAYON_NUM_THREADS", THREADS).env("NO_COLOR", "1");
    c
}

fn cases() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = ["sheng2007-ballasted", "rpfs", "ssfs", "dbb"]
        .iter()
        .map(|p| PathBuf::from(format!("presets/{p}.yaml")))
        .collect();
    let mut more: Vec<PathBuf> = std::fs::read_dir("tests/fixtures/cost")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    more.sort();
    v.extend(more);
    v
}

fn json(bytes: &[u8]) -> serde_json::Value {
    serde_json::from_slice(bytes).unwrap_or_else(|e| {
        panic!("not JSON ({e}): {}", String::from_utf8_lossy(bytes));
    })
}

/// Runs `cmd` to completion and returns (exit code, peak resident memory in bytes) from the
/// kernel's accounting of the child (`wait4`, `ru_maxrss` in KiB on Linux).
#[cfg(target_os = "linux")]
fn run_measured(cmd: &mut Command) -> (i32, f64) {
    let child = cmd.spawn().expect("spawn trackcheck");
    let pid = child.id() as libc::pid_t;
    let mut status: libc::c_int = 0;
    // SAFETY: an all-zero rusage is a valid value; wait4 fills it for our own child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `pid` is a child of this process that nothing else waits for.
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid, "wait4: {}", std::io::Error::last_os_error());
    std::mem::forget(child);
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -libc::WTERMSIG(status)
    };
    (code, usage.ru_maxrss as f64 * 1024.0)
}

/// Estimate ≥ measured peak RSS ≥ estimate/2, and the dry run's grid is the solve's.
#[cfg(target_os = "linux")]
#[test]
fn estimate_bounds_the_measured_peak_memory() {
    let clock = Instant::now();
    let tmp = std::env::temp_dir().join(format!("trackcheck-cost-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let mut rows = Vec::new();
    let mut bad = Vec::new();
    let mut masked = Vec::new();
    for case in cases() {
        let dry = trackcheck()
            .args([
                "solve",
                "--dry-run",
                "--format",
                "json",
                "--max-memory",
                "1TiB",
            ])
            .arg(&case)
            .output()
            .unwrap();
        assert_eq!(
            dry.status.code(),
            Some(0),
            "{}: {}",
            case.display(),
            String::from_utf8_lossy(&dry.stderr)
        );
        let e = json(&dry.stdout)["estimate"].clone();
        let estimate = e["peak_bytes"].as_f64().unwrap();
        let out_path = tmp.join("summary.json");
        // The child is spawned by vfork: its `ru_maxrss` is at least this process's resident
        // size when it execs, which other tests of this binary running at the same time can
        // raise above a small solve's peak. Such a row says nothing about the estimate.
        let parent = own_rss();
        let started = Instant::now();
        let (code, rss) = run_measured(
            trackcheck()
                .args(["solve", "--format", "json", "--max-memory", "1TiB"])
                .arg(&case)
                .stdout(Stdio::from(std::fs::File::create(&out_path).unwrap()))
                .stderr(Stdio::null()),
        );
        let seconds = started.elapsed().as_secs_f64();
        assert_eq!(code, 0, "{}: solve failed", case.display());
        let s = json(&std::fs::read(&out_path).unwrap());
        let solver = &s["solver"];
        for (est_key, solve_key) in [
            ("frequency_points", "frequency_points"),
            ("harmonics", "harmonics"),
            ("ring_spans", "ring_spans"),
        ] {
            assert_eq!(
                e[est_key].as_f64().unwrap(),
                solver[solve_key].as_f64().unwrap(),
                "{}: {est_key}",
                case.display()
            );
        }
        assert_eq!(
            e["ring_reason"],
            solver["ring_reason"],
            "{}",
            case.display()
        );
        let ratio = estimate / rss;
        let name = case.file_stem().unwrap().to_string_lossy().to_string();
        rows.push(format!(
            "{name:<22} {:>9.1} {:>9.1} {ratio:>6.2} {seconds:>7.1}  {}",
            estimate / 1e6,
            rss / 1e6,
            e["peak_phase"].as_str().unwrap()
        ));
        if rss <= 1.1 * parent {
            if let Some(r) = rows.last_mut() {
                r.push_str(" (masked: this process holds the measured size)");
            }
            masked.push(name);
        } else if !(1.0..=2.0).contains(&ratio) {
            bad.push(name);
        }
    }
    std::fs::remove_dir_all(&tmp).ok();
    eprintln!(
        "case                   estimate  measured  ratio  time/s  peak phase\n{:>31}",
        "(MB)      (MB)"
    );
    for r in &rows {
        eprintln!("{r}");
    }
    eprintln!(
        "{} cases in {:.1} s",
        rows.len(),
        clock.elapsed().as_secs_f64()
    );
    assert!(
        bad.is_empty(),
        "estimate/measured outside [1, 2] for {bad:?}:\n{}",
        rows.join("\n")
    );
    assert!(
        masked.len() <= 4,
        "{} of {} measurements masked by this process's own size ({masked:?})",
        masked.len(),
        rows.len()
    );
}

/// This process's resident size, bytes (`VmRSS` of /proc/self/status; 0 where unreadable).
#[cfg(target_os = "linux")]
fn own_rss() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            let line = s.lines().find(|l| l.starts_with("VmRSS:"))?.to_string();
            line.split_whitespace().nth(1)?.parse::<f64>().ok()
        })
        .map_or(0.0, |kib| kib * 1024.0)
}

/// The heavy designs of issue 15 are refused at once with the default limit (exit 2, the
/// code, the setting that drives the cost), by every command that solves. A ring of 1e9 spans
/// and a cut-off of 1e20 Hz may instead be refused by the hard ranges of the solver settings
/// (`trackcheck::input::solver`), equally at once.
#[test]
fn heavy_designs_are_refused_at_once() {
    let heavy = [
        ("speed-0.5mps", "driven by train.speed", false),
        ("support-0.5-n-per-m", "driven by support.stiffness", false),
        ("ring-1e9", "driven by solver.ring-spans", true),
        ("ring-10000", "driven by solver.ring-spans", false),
        ("max-frequency-1e20", "driven by solver.max-frequency", true),
        ("dbb-2000-fasteners", "driven by fastener.per-slab", false),
    ];
    for (file, driver, may_be_out_of_range) in heavy {
        let path = format!("tests/fixtures/cost/heavy/{file}.yaml");
        for args in [
            vec!["solve", path.as_str()],
            vec!["solve", "--dry-run", path.as_str()],
            vec!["check", path.as_str()],
            vec!["compare", "presets/rpfs.yaml", path.as_str()],
        ] {
            let started = Instant::now();
            let out = trackcheck().args(&args).output().unwrap();
            let seconds = started.elapsed().as_secs_f64();
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
            assert!(seconds < 5.0, "{args:?} took {seconds:.1} s");
            assert!(!err.contains("panicked"), "{args:?}: {err}");
            if may_be_out_of_range && err.contains("trackcheck::input::solver") {
                continue;
            }
            assert!(
                err.contains("trackcheck::solve::too_large"),
                "{args:?}: {err}"
            );
            assert!(err.contains(driver), "{args:?}: {err}");
        }
    }
}

/// `sweep` checks every speed and `tune` the whole `--vary` range before the first solve.
#[test]
fn studies_are_checked_before_solving() {
    let started = Instant::now();
    let out = trackcheck()
        .args([
            "sweep",
            "presets/rpfs.yaml",
            "--speed",
            "2,120",
            "--max-memory",
            "2GiB",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("design `rpfs` (presets/rpfs.yaml at 2.00 km/h) needs about"),
        "{err}"
    );
    assert!(!err.contains("at 120 km/h) needs"), "{err}");
    assert!(!err.contains("solved 1/"), "a solve ran: {err}");
    let out = trackcheck()
        .args([
            "tune",
            "presets/rpfs.yaml",
            "--vary",
            "support.stiffness=0.5:2e8",
            "--max-memory",
            "2GiB",
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("the largest estimate over the"), "{err}");
    assert!(!err.contains("solve 1:"), "a solve ran: {err}");
    assert!(started.elapsed().as_secs_f64() < 10.0);
}

/// The dry run prints the estimate and exits 0 within the limit, 2 beyond it.
#[test]
fn dry_run_prints_the_estimate() {
    let out = trackcheck()
        .args([
            "solve",
            "--dry-run",
            "presets/rpfs.yaml",
            "--max-memory",
            "4GiB",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for want in [
        // K = ⌈4.5·60⌉ = 270: the fastener-passing floor, above ⌈200 Hz/f₀⌉ = 209 at 120 km/h.
        " frequency points, 270 harmonics, ring of 15 spans",
        "270 harmonics",
        "ring of 15 spans",
        "at most",
        "4.00 GiB (fits)",
    ] {
        assert!(text.contains(want), "{want}: {text}");
    }
    let out = trackcheck()
        .args([
            "solve",
            "--dry-run",
            "presets/rpfs.yaml",
            "--max-memory",
            "64MiB",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stdout).contains("exceeded: the solve would be refused"));
    assert!(String::from_utf8_lossy(&out.stderr).contains("64.0 MiB"));
}

/// A bad `--max-memory` is a diagnostic pointing at the argument, exit 2.
#[test]
fn bad_max_memory_is_a_diagnostic() {
    for (size, want) in [
        ("12XB", "unknown unit `XB`"),
        ("-1GiB", "cannot be negative"),
        ("0", "at least 1 byte"),
        ("lots", "expected a number"),
    ] {
        let out = trackcheck()
            .args(["solve", "presets/rpfs.yaml", "--max-memory", size])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{size}: {err}");
        assert!(err.contains("trackcheck::cli::max_memory"), "{size}: {err}");
        assert!(err.contains(want), "{size}: {err}");
    }
}

/// The diagnostics' layout.
#[test]
fn diagnostics_snapshot() {
    let out = trackcheck()
        .args([
            "--color",
            "never",
            "solve",
            "tests/fixtures/cost/heavy/speed-0.5mps.yaml",
            "--max-memory",
            "4GiB",
        ])
        .output()
        .unwrap();
    insta::assert_snapshot!("too_large_speed", String::from_utf8_lossy(&out.stderr));
    let out = trackcheck()
        .args([
            "--color",
            "never",
            "solve",
            "presets/rpfs.yaml",
            "--max-memory",
            "12XB",
        ])
        .output()
        .unwrap();
    insta::assert_snapshot!("bad_size", String::from_utf8_lossy(&out.stderr));
}
