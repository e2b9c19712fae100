//! The `irregularity:` forms of a design file: a spectrum gives its seeded realisations, a user
//! table converts its units, a measured profile gives one realisation per span window.
use std::f64::consts::PI;
use std::path::Path;

use trackcheck::input::load_design;
use trackcheck::irregularity::realise::harmonics_std;
use trackcheck::irregularity::spectrum::Spectrum;
use trackcheck::model::*;

fn load(name: &str) -> Design {
    load_design(Path::new(&format!("tests/fixtures/irregularity/{name}")))
        .unwrap_or_else(|e| panic!("{name}: {e:?}"))
        .design
}

/// 20 realisations of orders 2 … 34 (1–30 m on 34.8 m), each with σ = 1 mm in D1 (orders
/// 2 … 11), the first one the design's own irregularity; loading twice gives the same bits.
#[test]
fn spectrum_design() {
    let d = load("spectrum.yaml");
    let r = d.realisations.as_ref().unwrap();
    assert_eq!(r.cases.len(), 20);
    assert_eq!(d.irregularity, r.cases[0]);
    assert!(r.origin.contains("german-low"), "{}", r.origin);
    for c in &r.cases {
        let orders: Vec<u32> = c.harmonics.iter().map(|h| h.order).collect();
        assert_eq!(orders, (2..=34).collect::<Vec<_>>());
        let d1: Vec<Harmonic> = c
            .harmonics
            .iter()
            .filter(|h| (2..=11).contains(&h.order))
            .copied()
            .collect();
        assert!((harmonics_std(&d1) - 1e-3).abs() < 1e-12);
    }
    let again = load("spectrum.yaml");
    assert_eq!(again.realisations, d.realisations);
    // The design file's irregularity cases are the realisations.
    assert_eq!(d.irregularity_cases().len(), 20);
}

/// A table in cycles/m and m³/cycle reproduces the shipped spectrum at its points: the order-4
/// and order-12 amplitudes equal those of `german-low` (the table's 9 digits).
#[test]
fn table_units_convert() {
    let d = load("table.yaml");
    let table = &d.realisations.as_ref().unwrap().cases[0];
    let german = Spectrum::by_name("german-low").unwrap();
    let dk = 2.0 * PI / d.span;
    for m in [4u32, 12] {
        let h = table.harmonics.iter().find(|h| h.order == m).unwrap();
        let expect = (2.0 * german.psd(m as f64 * dk) * dk).sqrt();
        assert!((h.amplitude / expect - 1.0).abs() < 1e-6, "order {m}");
    }
}

/// The profile fixture holds 3.5 spans of 1.5 mm at L/4 and 0.3 mm at L/12 on a grade: three
/// realisations, each with those harmonics and nothing else of note.
#[test]
fn profile_design() {
    let d = load("profile.yaml");
    let r = d.realisations.as_ref().unwrap();
    assert_eq!(r.cases.len(), 3);
    for c in &r.cases {
        let at = |m: u32| c.harmonics.iter().find(|h| h.order == m).unwrap();
        assert!((at(4).amplitude / 1.5e-3 - 1.0).abs() < 2e-3);
        assert!((at(12).amplitude / 0.3e-3 - 1.0).abs() < 5e-3);
        assert!(at(4).phase.abs() < 2e-3);
        assert!((at(12).phase - 1.0).abs() < 5e-3);
        let rest = c
            .harmonics
            .iter()
            .filter(|h| h.order != 4 && h.order != 12)
            .map(|h| h.amplitude)
            .fold(0.0, f64::max);
        assert!(rest < 5e-6, "{rest}");
    }
}

/// A profile CSV saved with a byte-order mark (as trackcheck writes its own CSVs) reads as
/// the same profile.
#[test]
fn profile_with_byte_order_mark() {
    let plain = load("profile.yaml");
    let bom = load("profile-bom.yaml");
    let cases = |d: &Design| d.realisations.as_ref().unwrap().cases.clone();
    assert_eq!(cases(&bom), cases(&plain));
    assert_eq!(cases(&bom).len(), 3);
}

/// The whole u64 range of seeds is accepted: the largest gives its own phases.
#[test]
fn largest_seed() {
    let d = load("spectrum-max-seed.yaml");
    let r = d.realisations.as_ref().unwrap();
    assert!(
        r.origin.contains("seed 18446744073709551615"),
        "{}",
        r.origin
    );
    assert_eq!(r.cases.len(), 2);
    assert_ne!(r.cases[0].harmonics[0].phase, r.cases[1].harmonics[0].phase);
}

/// Without a band, a profile dense enough (and a train slow enough) to keep more orders than a
/// realisation holds is refused with a pointed diagnostic, before any transform is sized: the
/// small analogue of 9 million samples on a span, which indexed past the resampled window.
#[test]
fn profile_orders_past_the_window() {
    let dir = std::env::temp_dir().join(format!("trackcheck-dense-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // 210 001 samples over 34.8 m: Nyquist order 105 000 > 100 000.
    let n = 210_000;
    let mut csv = String::with_capacity(n * 24);
    csv.push_str("x [m], z [mm]\n");
    for i in 0..=n {
        csv.push_str(&format!("{:.9}, 0.1\n", i as f64 * 34.8 / n as f64));
    }
    std::fs::write(dir.join("dense.csv"), csv).unwrap();
    let design = dir.join("dense.yaml");
    std::fs::write(
        &design,
        "extends: rpfs\ntrain: {speed: 0.005 km/h}\nirregularity: {profile: {file: dense.csv}}\n",
    )
    .unwrap();
    let err = load_design(&design).unwrap_err();
    let p = err
        .problems
        .iter()
        .find(|p| p.code == "trackcheck::input::too_large")
        .unwrap_or_else(|| panic!("{:?}", err.problems));
    assert!(
        p.message
            .contains("more than the 100000 a realisation holds"),
        "{}",
        p.message
    );
    assert!(
        p.help
            .as_deref()
            .unwrap()
            .contains("irregularity.profile.band")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
