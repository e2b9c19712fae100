//! Design-file loading: the shipped presets, `extends:` merging, units, and every broken
//! fixture's rendered diagnostic.

use std::path::Path;

use crate::common;

use trackcheck::input::preset::{PRESETS, PresetKind};
use trackcheck::input::{self, FileKind};
use trackcheck::model::{Damping, TrackKind};

fn load(name: &str, src: &str) -> input::LoadedDesign {
    match input::load_design_str(name, src) {
        Ok(l) => l,
        Err(e) => panic!("{}", trackcheck::diag::render(&e, false, 100)),
    }
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs()
}

/// Every shipped preset validates with zero problems, and the files in `presets/` are the
/// ones embedded in the binary.
#[test]
fn presets_validate_clean() {
    for p in PRESETS {
        let checked = input::check_str(p.path, p.text)
            .unwrap_or_else(|e| panic!("{}", trackcheck::diag::render(&e, false, 100)));
        assert!(checked.warnings.is_empty(), "{} has warnings", p.name);
        let expected = match p.kind {
            PresetKind::Design => FileKind::Design,
            PresetKind::Train => FileKind::TrainPreset,
        };
        assert_eq!(checked.kind, expected, "{}", p.name);
        let on_disk = std::fs::read_to_string(p.path).unwrap();
        assert_eq!(on_disk, p.text, "{} differs from the embedded copy", p.path);
    }
    // Every file in presets/ is registered.
    let mut files: Vec<String> = std::fs::read_dir("presets")
        .unwrap()
        .map(|e| e.unwrap().path().display().to_string())
        .filter(|p| p.ends_with(".yaml"))
        .collect();
    files.sort();
    let mut registered: Vec<String> = PRESETS.iter().map(|p| p.path.to_string()).collect();
    registered.sort();
    assert_eq!(files, registered);
}

/// The type-A metro train: wheels at −(22.8·i + {0, 2.5, 15.7, 18.2}) m, 200 kN axle loads
/// (reference-cases.md §2.1).
#[test]
fn metro_train_geometry() {
    let d = load("rpfs.yaml", input::preset::find("rpfs").unwrap().text).design;
    let w = &d.train.wheels;
    assert_eq!(w.len(), 16);
    assert_eq!(d.train.name.as_deref(), Some("metro-a-4car"));
    for i in 0..4 {
        for (j, x) in [0.0, 2.5, 15.7, 18.2].iter().enumerate() {
            let k = 4 * i + j;
            assert!(
                close(w[k].offset, -(22.8 * i as f64 + x), 1e-12) || (k == 0 && w[k].offset == 0.0)
            );
            assert_eq!(w[k].load, 200e3);
        }
    }
    assert!(w.windows(2).all(|p| p[1].offset < p[0].offset));
}

/// The RPFS preset carries Table 2/4/5's values in SI, with λ snapped to L/63.
#[test]
fn rpfs_values() {
    let d = load(
        "presets/rpfs.yaml",
        input::preset::find("rpfs").unwrap().text,
    )
    .design;
    assert_eq!(d.name, "rpfs");
    assert_eq!(d.kind, TrackKind::FloatingSlab);
    assert_eq!(d.span, 34.8);
    assert_eq!(d.rail.bending_stiffness, 1.3247e7);
    assert_eq!(d.fastener.stiffness, 9.0e7);
    assert_eq!(d.fastener.type_name, "WJ-7B");
    assert_eq!(d.fastener.clip_force_per_seat, Some(18e3));
    assert_eq!(d.fasteners_per_cell(), 60);
    let s = d.slab.unwrap();
    assert_eq!(
        (s.count, s.length, s.beam.mass_per_length),
        (6, 5.8, 2323.2)
    );
    let g = d.girder.unwrap();
    assert_eq!((g.bearing.stiffness, g.bearing.offset), (1.0e13, 0.65));
    assert!(close(d.train.speed, 120.0 / 3.6, 1e-15));
    assert_eq!(d.train.wheel_mass, 1350.0);
    assert_eq!(d.irregularity.harmonics.len(), 1);
    let h = d.irregularity.harmonics[0];
    assert_eq!(h.order, 63);
    assert!(close(h.amplitude, 50e-6, 1e-12));
    assert_eq!(h.phase, 0.0);
    // The paper's own c/λ = 60.34 Hz.
    assert!((d.excitation_frequency() - 60.34).abs() < 0.005);
    assert_eq!(d.damping, Damping::Hysteretic);
}

/// SSFS keeps L = 34.8 m with l_s = L/7, d_rp = l_s/8, d_sp = l_s/4 (reference-cases.md §2.3).
#[test]
fn ssfs_geometry() {
    let d = load("ssfs.yaml", input::preset::find("ssfs").unwrap().text).design;
    let s = d.slab.unwrap();
    assert!(close(s.length, 34.8 / 7.0, 1e-7));
    assert!(close(d.fastener.spacing, 34.8 / 56.0, 1e-7));
    assert!(close(d.support.unwrap().spacing, 34.8 / 28.0, 1e-7));
    assert_eq!(d.fasteners_per_cell(), 56);
    assert_eq!(d.fastener.type_name, "DTV-I2");
    assert_eq!(d.fastener.clip_force_per_seat, Some(16.5e3));
}

/// DBB merges the slab into the girder: EI 1.533e11 + 2.34e8, m 2.0163e4 + 2323.2.
#[test]
fn dbb_merged_girder() {
    let d = load("dbb.yaml", input::preset::find("dbb").unwrap().text).design;
    assert_eq!(d.kind, TrackKind::DirectFixation);
    assert_eq!(d.fasteners_per_cell(), 60);
    assert!(d.support.is_none());
    let g = d.effective_girder().unwrap();
    assert!(close(g.beam.bending_stiffness, 1.533e11 + 2.34e8, 1e-12));
    assert!(close(g.beam.mass_per_length, 2.0163e4 + 2323.2, 1e-12));
}

/// Sheng et al.: one sleeper bay on rigid ground, one 100 kN wheel, smooth rail.
#[test]
fn sheng_rigid_ground() {
    let d = load(
        "s.yaml",
        input::preset::find("sheng2007-ballasted").unwrap().text,
    )
    .design;
    assert_eq!(d.kind, TrackKind::Sleeper);
    assert!(d.girder.is_none());
    assert_eq!(d.span, 0.6);
    assert_eq!(d.fasteners_per_cell(), 1);
    assert_eq!(d.train.wheels.len(), 1);
    assert_eq!(d.train.wheels[0].load, 100e3);
    assert!(d.irregularity.harmonics.is_empty());
    // c/d = 66.7 Hz for the smooth rail.
    assert!((d.excitation_frequency() - 66.67).abs() < 0.01);
}

/// `extends:` inherits every key not set, overrides key by key, and does not inherit the
/// preset's name or description.
#[test]
fn extends_overrides_key_by_key() {
    let l = load(
        "designs/slow-rpfs.yaml",
        "extends: rpfs\ntrain:\n  speed: 80 km/h\nfastener:\n  stiffness: 60 kN/mm\n",
    );
    let base = load("rpfs.yaml", input::preset::find("rpfs").unwrap().text).design;
    let d = l.design;
    assert_eq!(d.name, "slow-rpfs");
    assert_eq!(d.description, None);
    assert!(close(d.train.speed, 80.0 / 3.6, 1e-15));
    assert_eq!(d.fastener.stiffness, 6.0e7);
    assert_eq!(d.fastener.spacing, base.fastener.spacing);
    assert_eq!(d.train.wheels, base.train.wheels);
    assert_eq!(d.girder, base.girder);
    assert_eq!(d.slab, base.slab);
}

/// Setting one of a group of alternatives drops the preset's other alternatives.
#[test]
fn extends_exclusive_alternatives() {
    let d = load(
        "one-wheel.yaml",
        "extends: rpfs\ntrain:\n  wheels:\n    - {offset: 0, load: 100 kN}\nirregularity:\n  harmonics:\n    - {order: 6, amplitude: 1 mm, phase: 90 deg}\n    - {wavelength: 0.58 m, amplitude: 20 um}\n",
    )
    .design;
    assert_eq!(d.train.name, None);
    assert_eq!(d.train.wheels.len(), 1);
    let h = &d.irregularity.harmonics;
    assert_eq!(h.len(), 2);
    assert_eq!(h[0].order, 6);
    assert!(close(h[0].phase, std::f64::consts::FRAC_PI_2, 1e-12));
    assert_eq!(h[1].order, 60);
}

/// A wavelength that is not L/integer is snapped with one warning naming the wavelength used.
#[test]
fn wavelength_snapped_with_warning() {
    let l = load(
        "w.yaml",
        "extends: rpfs\nirregularity:\n  sine: {amplitude: 50 um, wavelength: 0.552 m}\n",
    );
    assert_eq!(l.warnings.len(), 1);
    let w = &l.warnings[0];
    assert_eq!(w.code, "trackcheck::input::wavelength_snapped");
    assert!(w.message.contains("0.552381 m"), "{}", w.message);
    assert_eq!(l.design.irregularity.harmonics[0].order, 63);
}

/// A value outside its plausibility range validates with one warning that names the range and
/// its source; the ends of the range do not warn (issue 15: a fastener stiffness of 0.5 N/m, a
/// 0.7 m amplitude, a train at 0.5 m/s). Above the hard bound of 1 m an amplitude is an error.
#[test]
fn implausible_values_warn() {
    for (yaml, path, range) in [
        (
            "fastener:\n  stiffness: 0.5 N/m",
            "fastener.stiffness",
            "5–500 kN/mm",
        ),
        (
            "support:\n  stiffness: 600 kN/mm",
            "support.stiffness",
            "1–500 kN/mm",
        ),
        ("train:\n  speed: 0.5 m/s", "train.speed", "5–400 km/h"),
        (
            "irregularity:\n  sine: {amplitude: 0.7 m, wavelength: 0.552381 m}",
            "irregularity.sine.amplitude",
            "at most 10 mm",
        ),
        (
            "irregularity:\n  harmonics:\n    - {order: 63, amplitude: 20 mm}",
            "irregularity.harmonics[0].amplitude",
            "at most 10 mm",
        ),
    ] {
        let l = load("p.yaml", &format!("extends: rpfs\n{yaml}\n"));
        assert_eq!(l.warnings.len(), 1, "{yaml}");
        let w = &l.warnings[0];
        assert_eq!(w.code, "trackcheck::input::implausible");
        assert!(w.message.contains(&format!("`{path}`")), "{}", w.message);
        assert!(w.message.contains(range), "{}", w.message);
        assert!(w.help.as_deref().unwrap().contains("issue 15"));
    }
    let text = "extends: rpfs\nirregularity:\n  sine: {amplitude: 7 m, wavelength: 0.552381 m}\n";
    let e = trackcheck::input::load_design_str("p.yaml", text).unwrap_err();
    assert_eq!(e.error_count(), 1);
    let p = e
        .problems
        .iter()
        .find(|p| p.code == "trackcheck::input::amplitude")
        .unwrap();
    assert!(p.message.contains("more than the 1.0 m"), "{}", p.message);
    assert_eq!(&text[p.labels[0].offset()..][..3], "7 m");
    for yaml in [
        "fastener:\n  stiffness: 5 kN/mm",
        "fastener:\n  stiffness: 500 kN/mm",
        "train:\n  speed: 400 km/h\nsolver:\n  max-frequency: 400 Hz",
        "train:\n  speed: 5 km/h",
        "irregularity:\n  sine: {amplitude: 10 mm, wavelength: 0.552381 m}",
    ] {
        let l = load("p.yaml", &format!("extends: rpfs\n{yaml}\n"));
        assert!(l.warnings.is_empty(), "{yaml}: {:?}", l.warnings);
    }
}

/// The bearing stiffness's deliberately wide range (10–1e7 kN/mm, confidence low): outside,
/// one warning that names the range and says how sure it is; at the ends, none (the presets'
/// 1e13 N/m bearings are at the top end).
#[test]
fn bearing_stiffness_range() {
    for (yaml, message) in [
        (
            "girder: {bearing: {stiffness: 2000 N/mm}}",
            "`girder.bearing.stiffness` is 2.0 kN/mm",
        ),
        (
            "girder: {bearing: {stiffness: 1.1e13 N/m}}",
            "outside the usual range (10–1e7 kN/mm per bearing)",
        ),
    ] {
        let l = load("p.yaml", &format!("extends: rpfs\n{yaml}\n"));
        assert_eq!(l.warnings.len(), 1, "{yaml}: {:?}", l.warnings);
        let w = &l.warnings[0];
        assert_eq!(w.code, "trackcheck::input::implausible");
        assert!(w.message.contains(message), "{}", w.message);
        assert!(w.help.as_deref().unwrap().contains("confidence low"));
    }
    for yaml in [
        "girder: {bearing: {stiffness: 10 kN/mm}}",
        "girder: {bearing: {stiffness: 1e13 N/m}}",
    ] {
        let l = load("p.yaml", &format!("extends: rpfs\n{yaml}\n"));
        assert!(l.warnings.is_empty(), "{yaml}: {:?}", l.warnings);
    }
}

/// A `fra-N` band reaching below the 1.524 m (0.5 ft) the FRA fit is used down to warns at
/// `from`, with the range and its confidence; a band starting at the end, in any unit, does
/// not, and the German spectra (no range read for them) are not checked.
#[test]
fn fra_band_fit_range() {
    let fra = |band: &str| format!("irregularity:\n  spectrum: {{name: fra-4, band: {band}}}");
    let l = load(
        "p.yaml",
        &format!("extends: rpfs\n{}\n", fra("{from: 1.5 m, to: 25 m}")),
    );
    assert_eq!(l.warnings.len(), 1, "{:?}", l.warnings);
    let w = &l.warnings[0];
    assert_eq!(w.code, "trackcheck::input::implausible");
    assert!(
        w.message
            .contains("`irregularity.spectrum.band.from` is 1.5 m, outside the wavelengths the fra-4 fit is given for (1.524–304.8 m"),
        "{}",
        w.message
    );
    assert!(w.help.as_deref().unwrap().contains("confidence medium"));
    for yaml in [
        fra("{from: 1.524 m, to: 25 m}"),
        fra("{from: 1524 mm, to: 25 m}"),
        "irregularity:\n  spectrum: {name: german-low, band: {from: 1 m, to: 30 m}}".to_string(),
    ] {
        let l = load("p.yaml", &format!("extends: rpfs\n{yaml}\n"));
        assert!(l.warnings.is_empty(), "{yaml}: {:?}", l.warnings);
    }
}

/// `validate --deny-warnings` fails (exit 1, like `check --deny-warnings`; 2 stays for errors)
/// on a plausibility warning; without the flag the file is valid (exit 0).
#[test]
fn deny_warnings_fails_an_implausible_design() {
    let dir = std::env::temp_dir().join(format!("trackcheck-implausible-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("soft.yaml");
    std::fs::write(&file, "extends: rpfs\nfastener:\n  stiffness: 0.5 N/m\n").unwrap();
    let run = |deny: bool| {
        let mut cmd = assert_cmd::Command::cargo_bin("trackcheck").unwrap();
        cmd.arg("validate").arg(&file);
        if deny {
            cmd.arg("--deny-warnings");
        }
        cmd.output().unwrap()
    };
    let ok = run(false);
    assert_eq!(ok.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&ok.stderr).contains("trackcheck::input::implausible"));
    let denied = run(true);
    assert_eq!(denied.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&denied.stderr).contains("trackcheck::cli::denied_warnings"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Solver settings outside their hard ranges are errors at the value, each naming its range
/// (issue 15: `max-frequency: 1e20 Hz`, `ring-spans: 1000000000` and
/// `wavenumber-factor: 1e-308` were accepted); the ends of the ranges are accepted.
#[test]
fn solver_settings_hard_ranges() {
    for (key, bad, good) in [
        ("max-frequency", "2001 Hz", "2000 Hz"),
        ("ring-spans", "10001", "10000"),
        ("wavenumber-factor", "0.99", "1"),
        ("wavenumber-factor", "1e-308", "100"),
        ("beam-subdivision", "65", "64"),
        ("tolerance", "1e-20", "1e-14"),
        ("tolerance", "0.5", "0.01"),
        ("max-iterations", "100001", "100000"),
    ] {
        let text = |v: &str| format!("extends: rpfs\nsolver:\n  {key}: {v}\n");
        let err = input::load_design_str("s.yaml", &text(bad)).unwrap_err();
        assert_eq!(err.problems.len(), 1, "{key}: {bad}");
        let p = &err.problems[0];
        assert_eq!(p.code, "trackcheck::input::solver", "{key}: {bad}");
        let t = text(bad);
        assert_eq!(&t[p.labels[0].offset()..][..bad.len()], bad);
        load("s.yaml", &text(good));
    }
}

/// The number that follows `key` in a help line (`set slab.length to 4.97143 m` → `4.97143`).
fn number_after<'a>(help: &'a str, key: &str) -> &'a str {
    let i = help
        .find(key)
        .unwrap_or_else(|| panic!("no `{key}` in: {help}"))
        + key.len();
    help[i..].split([' ', ',', ';']).next().unwrap()
}

/// `text` with each `(from, to)` replaced once (each `from` must occur).
fn with(text: &str, edits: &[(&str, String)]) -> String {
    let mut t = text.to_string();
    for (from, to) in edits {
        assert!(t.contains(from), "no `{from}`");
        t = t.replacen(from, to, 1);
    }
    t
}

/// A warning's suggested value, written back, silences it: the snapped wavelength (issue 14:
/// `wavelength: 0.55238 m` used to warn again, its digits being coarser than the tolerance).
#[test]
fn suggested_wavelength_silences_the_warning() {
    let design = |wavelength: &str| {
        format!(
            "extends: rpfs\nirregularity:\n  sine: {{amplitude: 50 um, wavelength: {wavelength}}}\n"
        )
    };
    let l = load("w.yaml", &design("0.552 m"));
    let help = l.warnings[0].help.as_deref().unwrap();
    let fix = number_after(help, "Write `wavelength: ");
    let again = load("w.yaml", &design(&format!("{fix} m")));
    assert!(again.warnings.is_empty(), "{fix} m still warns");
    assert_eq!(again.design.irregularity.harmonics[0].order, 63);
    // Five digits, the old suggestion, are outside the tolerance: the check still warns.
    assert_eq!(load("w.yaml", &design("0.55238 m")).warnings.len(), 1);
}

/// Every alternative a geometry error suggests, written as given, passes validation: the
/// fasteners of Table 3's SSFS (7 slabs of 5.0 m on a 34.8 m girder) and a direct-fixation
/// track whose fasteners do not tile the span.
#[test]
fn suggested_geometry_fixes_pass() {
    let path = "tests/fixtures/invalid/ssfs-as-in-table-3.yaml";
    let text = std::fs::read_to_string(path).unwrap();
    let err = input::load_design_str(path, &text).unwrap_err();
    let p = err
        .problems
        .iter()
        .find(|p| p.code == "trackcheck::input::geometry")
        .unwrap();
    let help = p.help.as_deref().unwrap();
    let (slab, fastener, support) = ("length: 5.0 m", "spacing: 0.625 m", "spacing: 1.25 m");
    let m = |x: &str| format!("{x} m");
    // The third alternative, another slab count, with its own spacings.
    let recount = &help[help.find("; or slab.count to").unwrap()..];
    let alternatives = [
        with(
            &text,
            &[
                (
                    slab,
                    format!("length: {}", m(number_after(help, "slab.length to "))),
                ),
                (
                    fastener,
                    format!(
                        "spacing: {}",
                        m(number_after(help, "with fastener.spacing "))
                    ),
                ),
                (
                    support,
                    format!("spacing: {}", m(number_after(help, "and support.spacing "))),
                ),
            ],
        ),
        with(
            &text,
            &[(
                "span: 34.8 m",
                format!("span: {}", m(number_after(help, "girder.span to "))),
            )],
        ),
        with(
            &text,
            &[
                (
                    "count: 7",
                    format!("count: {}", number_after(recount, "slab.count to ")),
                ),
                (
                    slab,
                    format!("length: {}", m(number_after(recount, "with slabs of "))),
                ),
                (
                    fastener,
                    format!("spacing: {}", m(number_after(recount, "fastener.spacing "))),
                ),
                (
                    support,
                    format!("spacing: {}", m(number_after(recount, "support.spacing "))),
                ),
            ],
        ),
    ];
    for alt in alternatives {
        if let Err(e) = input::load_design_str(path, &alt) {
            panic!("{help}\n{}", trackcheck::diag::render(&e, false, 100));
        }
    }

    let dbb = "extends: dbb\nfastener:\n  spacing: 0.6 m\n";
    let err = input::load_design_str("df.yaml", dbb).unwrap_err();
    let help = err.problems[0].help.as_deref().unwrap();
    for alt in [
        with(
            dbb,
            &[(
                "spacing: 0.6 m",
                format!("spacing: {} m", number_after(help, "fastener.spacing to ")),
            )],
        ),
        format!(
            "{dbb}  per-slab: {}\n",
            number_after(help, "fastener.per-slab to ")
        ),
        format!(
            "{dbb}girder:\n  span: {} m\n",
            number_after(help, "girder.span to ")
        ),
    ] {
        if let Err(e) = input::load_design_str("df.yaml", &alt) {
            panic!("{help}\n{}", trackcheck::diag::render(&e, false, 100));
        }
    }
}

/// Unit-suffixed strings and plain SI numbers give the same design.
#[test]
fn units_equal_si() {
    let with_units = load(
        "a.yaml",
        "extends: rpfs\nrail: {bending-stiffness: 13.247 MN m^2, mass: 0.12 t/m}\ngirder: {span: 34800 mm}\ntrain: {speed: 120 km/h, wheel-mass: 1.35 t}\n",
    )
    .design;
    let si = load(
        "a.yaml",
        "extends: rpfs\nrail: {bending-stiffness: 1.3247e7, mass: 120}\ngirder: {span: 34.8}\ntrain: {speed: 33.333333333333336, wheel-mass: 1350}\n",
    )
    .design;
    assert!(close(
        with_units.rail.bending_stiffness,
        si.rail.bending_stiffness,
        1e-12
    ));
    assert!(close(
        with_units.rail.mass_per_length,
        si.rail.mass_per_length,
        1e-12
    ));
    assert!(close(with_units.span, si.span, 1e-12));
    assert!(close(with_units.train.speed, si.train.speed, 1e-12));
    assert!(close(
        with_units.train.wheel_mass,
        si.train.wheel_mass,
        1e-12
    ));
}

/// Viscous damping with a reference frequency for the girder only; the others default.
#[test]
fn viscous_damping() {
    let d = load(
        "v.yaml",
        "extends: rpfs\ndamping:\n  model: viscous\n  reference-frequencies: {girder: 3.6 Hz}\n",
    )
    .design;
    match d.damping {
        Damping::Viscous(r) => {
            assert_eq!(r.girder, Some(3.6));
            assert_eq!(r.rail, None);
        }
        other => panic!("{other:?}"),
    }
}

/// Every broken fixture fails with the diagnostic code its first line names; its rendered
/// diagnostic (no colour, 80 columns) is snapshotted.
#[test]
fn invalid_fixtures() {
    let dir = Path::new("tests/fixtures/invalid");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "yaml"))
        .collect();
    files.sort();
    assert!(files.len() >= 25, "only {} fixtures", files.len());
    for path in files {
        let text = std::fs::read_to_string(&path).unwrap();
        let expected = text
            .lines()
            .next()
            .and_then(|l| l.strip_prefix("# expect: "))
            .unwrap_or_else(|| panic!("{} lacks `# expect: CODE`", path.display()))
            .trim()
            .to_string();
        let rendered = match input::check_file(&path) {
            // A warning fixture (a valid file whose `expect` is a warning): its warnings.
            Ok(checked) => {
                assert!(
                    checked.warnings.iter().any(|w| w.code == expected),
                    "{} validated without {expected}: {:?}",
                    path.display(),
                    checked.warnings.iter().map(|w| &w.code).collect::<Vec<_>>()
                );
                checked
                    .warnings
                    .iter()
                    .map(|w| trackcheck::diag::render(w, false, 80))
                    .collect::<Vec<_>>()
                    .join("\n")
            }
            Err(err) => {
                assert!(err.error_count() >= 1);
                assert!(
                    err.problems.iter().any(|p| p.code == expected),
                    "{}: no {expected} among {:?}",
                    path.display(),
                    err.problems.iter().map(|p| &p.code).collect::<Vec<_>>()
                );
                trackcheck::diag::render(&err, false, 80)
            }
        };
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        insta::with_settings!({
            snapshot_path => "snapshots/invalid",
            prepend_module_to_snapshot => false,
            description => format!("{}", path.display()),
            omit_expression => true,
        }, {
            insta::assert_snapshot!(name, rendered);
        });
    }
}

/// The Table 3 SSFS error points at the slab length and lists the consistent alternatives.
#[test]
fn ssfs_table3_alternatives() {
    let err =
        input::check_file(Path::new("tests/fixtures/invalid/ssfs-as-in-table-3.yaml")).unwrap_err();
    let p = err
        .problems
        .iter()
        .find(|p| p.code == "trackcheck::input::geometry")
        .unwrap();
    let text = std::fs::read_to_string("tests/fixtures/invalid/ssfs-as-in-table-3.yaml").unwrap();
    let offset = p.labels[0].offset();
    assert!(text[offset..].starts_with("5.0 m"));
    let help = p.help.as_deref().unwrap();
    for alt in [
        "4.97143 m (= 34.8/7)",
        "girder.span to 35.0 m",
        "slab.count to 6 with slabs of 5.8 m",
    ] {
        assert!(help.contains(alt), "{help}");
    }
}

/// docs/input-reference.md states the solver defaults the model actually uses.
#[test]
fn documented_solver_defaults() {
    let doc = std::fs::read_to_string("docs/input-reference.md").unwrap();
    let d = trackcheck::model::SolverSettings::default();
    let row = |key: &str| {
        doc.lines()
            .find(|l| l.starts_with(&format!("| `{key}` |")))
            .unwrap_or_else(|| panic!("no row for {key}"))
            .rsplit('|')
            .nth(1)
            .unwrap()
            .trim()
            .to_string()
    };
    assert_eq!(row("max-frequency"), format!("{}", d.max_frequency));
    assert_eq!(row("passing-harmonics"), format!("{}", d.passing_harmonics));
    assert!(d.wavenumber_factor.is_none() && row("wavenumber-factor").starts_with("`auto`"));
    assert_eq!(row("beam-subdivision"), format!("{}", d.beam_subdivision));
    assert_eq!(row("tolerance"), format!("{:e}", d.tolerance));
    assert_eq!(row("max-iterations"), format!("{}", d.max_iterations));
    assert!(d.ring_spans.is_none() && row("ring-spans").starts_with("`auto`"));
}

/// Numbers of two JSON values agree within `rel` (strings and structure exactly).
fn assert_json_close(a: &serde_json::Value, b: &serde_json::Value, rel: f64, path: &str) {
    use serde_json::Value::*;
    match (a, b) {
        (Number(x), Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= rel * y.abs().max(1e-300),
                "{path}: {x} != {y}"
            );
        }
        (Array(x), Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: lengths differ");
            for (i, (x, y)) in x.iter().zip(y).enumerate() {
                assert_json_close(x, y, rel, &format!("{path}[{i}]"));
            }
        }
        (Object(x), Object(y)) => {
            assert_eq!(
                x.keys().collect::<Vec<_>>(),
                y.keys().collect::<Vec<_>>(),
                "{path}"
            );
            for (k, v) in x {
                assert_json_close(v, &y[k], rel, &format!("{path}.{k}"));
            }
        }
        (x, y) => assert_eq!(x, y, "{path}"),
    }
}

/// The preset files and the solver tests' designs built in code (tests/it/common) are two
/// independent transcriptions of reference-cases.md; they agree to 1e-7 (SSFS's rationals are
/// written to 8 digits in the preset).
#[test]
fn presets_match_reference_designs() {
    for (name, reference) in [
        ("rpfs", common::rpfs()),
        ("ssfs", common::ssfs()),
        ("dbb", common::dbb()),
        ("sheng2007-ballasted", common::sheng()),
    ] {
        let mut d = load("p.yaml", input::preset::find(name).unwrap().text).design;
        d.name = reference.name.clone();
        d.description = reference.description.clone();
        d.fastener.type_name = reference.fastener.type_name.clone();
        let a = serde_json::to_value(&d).unwrap();
        let b = serde_json::to_value(&reference).unwrap();
        assert_json_close(&a, &b, 1e-7, name);
    }
}

/// `solver.passing-harmonics` takes 0 to 20 (0 gives the grid of `max-frequency` alone: 209
/// harmonics for DBB at 120 km/h, against 270 = ⌈4.5·60⌉ by default); outside, an error at the
/// value.
#[test]
fn passing_harmonics_range() {
    let load = |v: &str| {
        trackcheck::input::load_design_str(
            "p.yaml",
            &format!("extends: dbb\nsolver: {{passing-harmonics: {v}}}\n"),
        )
    };
    let k = |v: &str| trackcheck::solve::estimate(&load(v).unwrap().design).harmonics;
    assert_eq!(k("0"), 209.0);
    assert_eq!(k("4"), 270.0);
    assert_eq!(k("20"), 1230.0);
    for bad in ["21", "-1", "2.5"] {
        let e = load(bad).unwrap_err();
        assert!(
            e.problems.iter().any(|p| p.is_error()),
            "{bad}: {:?}",
            e.problems
        );
    }
}
