//! `trackcheck verify` end to end on the (quick) Sheng case: the table, the exit codes.

use assert_cmd::Command;

#[test]
fn verify_passes_and_prints_settings() {
    let out = Command::cargo_bin("trackcheck")
        .unwrap()
        .args(["verify", "presets/sheng2007-ballasted.yaml"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(0), "{text}");
    // Labels are aligned and long values wrapped: compare words, not spaces.
    let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
    for s in [
        "Time-domain solver: ring of",
        "time step",
        "Periodic solver: ring of",
        "wheel.force.max",
        "agree within 2.00 %",
    ] {
        assert!(text.contains(s), "missing {s:?} in\n{text}");
    }
    assert!(
        text.contains("hysteretic damping replaced by the viscous model"),
        "{text}"
    );
    // A deterministic irregularity has no realisation to name.
    assert!(!text.contains("Irregularity:"), "{text}");
}

/// `verify` on a spectrum design names the realisation both solvers solved, in `solve`'s
/// words: the fixture asks for 4 seeded realisations of german-low (seed 1), and a single
/// solve takes the first.
#[test]
fn verify_names_the_realisation_it_solves() {
    let design = "tests/fixtures/irregularity/sheng-spectrum.yaml";
    let words = |args: &[&str]| {
        let out = Command::cargo_bin("trackcheck")
            .unwrap()
            .args(args)
            .output()
            .unwrap();
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(
            matches!(out.status.code(), Some(0 | 1)),
            "{args:?}: {text}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // Long values wrap: compare words, the field up to its closing remark.
        let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
        let start = text
            .find("Irregularity: ")
            .unwrap_or_else(|| panic!("{args:?}: no Irregularity field in\n{text}"));
        let field = &text[start..];
        let close = "(check and compare judge every realisation)";
        let end = field
            .find(close)
            .unwrap_or_else(|| panic!("{args:?}: no {close:?} in {field}"));
        field[..end + close.len()].to_string()
    };
    let verify = words(&["verify", design, "--lead-wheel-only"]);
    for s in ["realisation 1 of 4 of german-low", "seed 1"] {
        assert!(verify.contains(s), "missing {s:?} in {verify:?}");
    }
    assert_eq!(verify, words(&["solve", design]));
}

#[test]
fn verify_fails_beyond_a_tiny_tolerance() {
    // The two solvers are independent discretisations: they cannot agree to 10⁻⁶ %.
    let out = Command::cargo_bin("trackcheck")
        .unwrap()
        .args([
            "verify",
            "presets/sheng2007-ballasted.yaml",
            "--tolerance",
            "0.000001",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8(out.stdout)
            .unwrap()
            .contains("differ by more than")
    );
}

#[test]
fn verify_bad_input_exits_2() {
    let out = Command::cargo_bin("trackcheck")
        .unwrap()
        .args(["verify", "no/such/design.yaml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = Command::cargo_bin("trackcheck")
        .unwrap()
        .args(["verify", "presets/dbb.yaml", "--tolerance=-1"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    // The tolerance's own diagnostic, not clap's "unexpected argument".
    assert!(String::from_utf8_lossy(&out.stderr).contains("trackcheck::cli::tolerance"));
}
