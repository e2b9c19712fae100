//! Agreement of the two independent solvers (issue 6): the periodic frequency-domain solver and
//! the time-domain finite-element solver, both with the viscous damping model, on the shipped
//! presets (single wheel and the full 16-wheel train) and the Sheng verification case. Every
//! judged metric of the registry must agree within 2 %, and the one-third-octave band levels
//! (with the time-domain spectra padded to the periodic window) within 0.5 dB.
//!
//! Both go through `trackcheck::pipeline::verify`, the function `trackcheck verify` calls.
//!
//! Spectrum and profile designs (issue 12): the time-domain solver runs the same realisation
//! as the periodic solver (the design's own, the first), with the same 2 % tolerance.

use trackcheck::model::Design;
use trackcheck::pipeline::{self, ExitStatus, Settings};
use trackcheck::timedomain::compare;

fn check(preset: &str, lead_wheel_only: bool) {
    let loaded = pipeline::load_designs(&[preset]).expect("preset loads");
    check_design(preset, &loaded.designs[0].design, lead_wheel_only);
}

fn check_design(preset: &str, design: &Design, lead_wheel_only: bool) {
    let settings = Settings {
        lead_wheel_only,
        ..Settings::default()
    };
    assert_eq!(settings.tolerance, 0.02);
    // Progress: both solves start and end in order, and the time-domain solve reports its
    // time steps as fractions rising to 1 in between (what `trackcheck verify` shows).
    let events = std::cell::RefCell::new(Vec::new());
    let record = |e: &pipeline::Event<'_>| {
        let line = match *e {
            pipeline::Event::Solving { step, solver, .. } => format!("start {step} {solver:?}"),
            pipeline::Event::Solved { step, solver, .. } => format!("end {step} {solver:?}"),
            pipeline::Event::Advanced { step, fraction, .. } => {
                assert_eq!(step, 1, "only the time-domain solve advances");
                format!("advanced {fraction}")
            }
            _ => return,
        };
        events.borrow_mut().push(line);
    };
    let options = pipeline::RunOptions {
        progress: Some(&record),
        ..pipeline::RunOptions::default()
    };
    let v = pipeline::verify_with(design, &settings, &options).expect("both solves");
    let events = events.into_inner();
    let fractions: Vec<f64> = events
        .iter()
        .filter_map(|l| l.strip_prefix("advanced ")?.parse().ok())
        .collect();
    let plain: Vec<&str> = events
        .iter()
        .filter(|l| !l.starts_with("advanced"))
        .map(String::as_str)
        .collect();
    assert_eq!(
        plain,
        [
            "start 0 Periodic",
            "end 0 Periodic",
            "start 1 TimeDomain",
            "end 1 TimeDomain"
        ]
    );
    assert!(
        fractions.len() >= 50,
        "{preset}: {} progress events",
        fractions.len()
    );
    assert!(fractions.windows(2).all(|w| w[0] < w[1]) && fractions[0] > 0.0);
    assert!(
        (fractions.last().unwrap() - 1.0).abs() < 0.02,
        "{fractions:?}"
    );
    let start_td = events
        .iter()
        .position(|l| l == "start 1 TimeDomain")
        .unwrap();
    let end_td = events.iter().position(|l| l == "end 1 TimeDomain").unwrap();
    assert!(
        events[start_td + 1..end_td]
            .iter()
            .all(|l| l.starts_with("advanced"))
    );
    let mut bad = Vec::new();
    let mut judged = 0;
    for r in &v.rows {
        match (r.judgement, r.difference) {
            (compare::Judgement::Gated, Some(d)) => {
                judged += 1;
                if d.abs() > 0.02 {
                    bad.push(format!(
                        "{}: {:?} vs {:?} ({:+.2} %)",
                        r.id,
                        r.periodic,
                        r.time_domain,
                        d * 100.0
                    ));
                }
            }
            (compare::Judgement::WindowDependent, Some(d)) if d.abs() > 0.5 => {
                bad.push(format!("{}: {:+.2} dB", r.id, d));
            }
            _ => {}
        }
    }
    assert!(judged >= 6, "{preset}: only {judged} metrics compared");
    assert!(
        bad.is_empty(),
        "{preset} (lead wheel only: {lead_wheel_only}):\n{}",
        bad.join("\n")
    );
    // The gated rows within 2 % are what makes the cross-check pass.
    assert_eq!(v.judged(), judged);
    assert_eq!(v.status, ExitStatus::Pass);
    if lead_wheel_only {
        assert_eq!(v.design.train.wheels.len(), 1);
    }
}

#[test]
fn dbb_single_wheel() {
    check("presets/dbb.yaml", true);
}

#[test]
fn rpfs_single_wheel() {
    check("presets/rpfs.yaml", true);
}

#[test]
fn ssfs_single_wheel() {
    check("presets/ssfs.yaml", true);
}

#[test]
fn dbb_train() {
    check("presets/dbb.yaml", false);
}

#[test]
fn rpfs_train() {
    check("presets/rpfs.yaml", false);
}

#[test]
fn ssfs_train() {
    check("presets/ssfs.yaml", false);
}

#[test]
fn sheng_ballasted_track() {
    check("presets/sheng2007-ballasted.yaml", false);
}

/// A preset with three realisations of the German high-interference spectrum, 1–30 m.
fn spectrum(preset: &str) -> Design {
    let text = format!(
        "extends: {preset}\nname: {preset}-german-high\nirregularity:\n  spectrum:\n    name: german-high\n    band: {{from: 1 m, to: 30 m}}\n    realisations: 3\n    seed: 1\n"
    );
    let d = trackcheck::input::load_design_str(&format!("{preset}-german-high.yaml"), &text)
        .expect("spectrum design loads")
        .design;
    assert_eq!(d.irregularity_cases().len(), 3);
    assert_eq!(d.irregularity.harmonics.len(), 33);
    d
}

#[test]
fn dbb_spectrum_single_wheel() {
    check_design("dbb spectrum", &spectrum("dbb"), true);
}

#[test]
fn rpfs_spectrum_single_wheel() {
    check_design("rpfs spectrum", &spectrum("rpfs"), true);
}

#[test]
fn ssfs_spectrum_single_wheel() {
    check_design("ssfs spectrum", &spectrum("ssfs"), true);
}

/// The measured profile fixture (three span windows of 1.5 mm at L/4 and 0.3 mm at L/12 on a
/// grade), on RPFS with the whole train.
#[test]
fn rpfs_profile_train() {
    let d = trackcheck::input::load_design(std::path::Path::new(
        "tests/fixtures/irregularity/profile.yaml",
    ))
    .expect("profile design loads")
    .design;
    assert_eq!(d.irregularity_cases().len(), 3);
    check_design("rpfs profile", &d, false);
}

/// DBB with one realisation of FRA class 6 over 3–25 m (seed 1): a small dynamic wheel force
/// (about 4.1 kN on 200 kN), so the fastener-passing ripple's higher harmonics (k = 180, 240,
/// 300 of the span frequency: 56, 22 and 10 N) decide 2 % of the unloading rate.
fn dbb_fra6(solver: &str) -> Design {
    let text = format!(
        "extends: dbb\nname: dbb-fra-6\nirregularity:\n  spectrum: {{name: fra-6, band: {{from: 3 m, to: 25 m}}, realisations: 1, seed: 1}}\n{solver}"
    );
    trackcheck::input::load_design_str("dbb-fra-6.yaml", &text)
        .expect("spectrum design loads")
        .design
}

/// With the periodic solver resolving the third fastener-passing harmonic (wavenumber cut-off
/// 4·2π/d instead of 3·2π/d, which sits exactly on it) and the harmonics to 400 Hz, the two
/// solvers agree (unloading rate 0.021042 against 0.021124, +0.39 %; measured 2026-12-25).
#[test]
fn dbb_fra6_single_wheel_resolved() {
    let d = dbb_fra6("solver: {wavenumber-factor: 4, max-frequency: 400 Hz}\n");
    check_design("dbb fra-6 resolved", &d, true);
}

/// The audit's case at the periodic solver's defaults: unloading rate 0.020678 (periodic)
/// against 0.021124 (time domain), +2.1 %. The periodic solver is the one that is
/// under-resolved (method.md §4, "Fastener-passing harmonics and the cut-offs").
#[test]
fn dbb_fra6_single_wheel() {
    check_design("dbb fra-6", &dbb_fra6(""), true);
}

/// One realisation of FRA class 6 over 3–25 m at 40 km/h on `preset`: the slowest speed of the
/// README's load cases, where the grid's 200 Hz hold ten fastener-passing harmonics (19 Hz
/// apart) and the old cut-offs (`w` = 3) left DBB's unloading rate 4.7 % short of the time
/// domain; at the defaults 1.4 % (DBB), 1.0 % (RPFS), 0.8 % (SSFS), measured 2026-12-25
/// (method.md §4).
fn fra6_40(preset: &str) -> Design {
    let text = format!(
        "extends: {preset}\nname: {preset}-fra-6-40\ntrain: {{speed: 40 km/h}}\nirregularity:\n  spectrum: {{name: fra-6, band: {{from: 3 m, to: 25 m}}, realisations: 1, seed: 1}}\n"
    );
    trackcheck::input::load_design_str(&format!("{preset}-fra-6-40.yaml"), &text)
        .expect("spectrum design loads")
        .design
}

#[test]
fn fra6_at_40kmh_single_wheel() {
    for preset in ["dbb", "rpfs", "ssfs"] {
        check_design(preset, &fra6_40(preset), true);
    }
}

/// The same DBB case on the old grid (`passing-harmonics: 0`, `wavenumber-factor: 3`) fails the
/// 2 % check: the test above can tell the cut-offs apart.
#[test]
fn fra6_at_40kmh_old_cutoffs_fail() {
    let mut d = fra6_40("dbb");
    d.solver.passing_harmonics = 0;
    d.solver.wavenumber_factor = Some(3.0);
    let settings = Settings {
        lead_wheel_only: true,
        ..Settings::default()
    };
    let v = pipeline::verify_with(&d, &settings, &pipeline::RunOptions::default())
        .expect("both solves");
    let failed: Vec<&str> = v.failed().iter().map(|r| r.id).collect();
    assert_eq!(failed, ["wheel.unloading-rate.max"], "{failed:?}");
}
