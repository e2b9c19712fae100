//! The periodic solver against the paper (reference-cases.md §3) and its own numerical checks
//! (method.md §6): orderings behind the paper's conclusions, maxima within the stated
//! tolerances, slab-passing peaks, the Sheng verification track, a rigid track, convergence.
//!
//! Release mode: each full-train solve of a preset takes seconds.
use crate::common;

use std::path::Path;
use std::sync::OnceLock;

use common::*;
use trackcheck::model::*;
use trackcheck::solve::{Solution, solve};

/// A change of one solver setting, for the convergence study.
type Variant = Box<dyn Fn(&mut Design)>;

fn preset(name: &str) -> Design {
    trackcheck::input::load_design(Path::new(&format!("presets/{name}.yaml")))
        .unwrap_or_else(|e| panic!("preset {name} loads: {e:?}"))
        .design
}

fn solved(name: &'static str) -> &'static Solution {
    static CACHE: OnceLock<[Solution; 3]> = OnceLock::new();
    let all = CACHE.get_or_init(|| ["dbb", "rpfs", "ssfs"].map(|n| solve(&preset(n)).unwrap()));
    &all[["dbb", "rpfs", "ssfs"]
        .iter()
        .position(|&n| n == name)
        .unwrap()]
}

fn max_force(s: &Solution) -> f64 {
    s.wheels[0].force.max()
}
fn lead_rail(s: &Solution) -> f64 {
    s.wheels[0].rail_displacement.max()
}
fn track_deflection(s: &Solution) -> f64 {
    s.wheels
        .iter()
        .map(|w| w.track_deflection().max())
        .fold(0.0, f64::max)
}
fn uplift(s: &Solution) -> f64 {
    s.passage
        .fastener_envelopes
        .iter()
        .map(|e| e.max_uplift)
        .fold(0.0, f64::max)
}
fn bearing(s: &Solution) -> f64 {
    let p = &s.passage;
    p.bearing_left
        .as_ref()
        .unwrap()
        .history
        .max()
        .max(p.bearing_right.as_ref().unwrap().history.max())
}

/// The shipped YAML presets carry exactly the parameters of reference-cases.md (the designs
/// built in code in `tests/it/common`).
#[test]
fn presets_match_reference_parameters() {
    for (name, code) in [
        ("dbb", dbb()),
        ("rpfs", rpfs()),
        ("ssfs", ssfs()),
        ("sheng2007-ballasted", sheng()),
    ] {
        let y = preset(name);
        assert_eq!(y.kind, code.kind, "{name}");
        assert!(rel(y.span, code.span) < 1e-6, "{name} span");
        assert_eq!(y.rail, code.rail, "{name} rail");
        assert!(rel(y.fastener.stiffness, code.fastener.stiffness) < 1e-9);
        assert!(
            rel(y.fastener.spacing, code.fastener.spacing) < 1e-6,
            "{name} spacing"
        );
        assert_eq!(
            y.fasteners_per_cell(),
            code.fasteners_per_cell(),
            "{name} N"
        );
        assert_eq!(
            y.effective_girder().map(|g| g.bearing),
            code.effective_girder().map(|g| g.bearing)
        );
        if let (Some(a), Some(b)) = (y.effective_girder(), code.effective_girder()) {
            assert!(
                rel(a.beam.bending_stiffness, b.beam.bending_stiffness) < 1e-9,
                "{name} EI"
            );
            assert!(
                rel(a.beam.mass_per_length, b.beam.mass_per_length) < 1e-6,
                "{name} mass"
            );
        }
        assert_eq!(
            y.train.wheels.len(),
            code.train.wheels.len(),
            "{name} wheels"
        );
        for (a, b) in y.train.wheels.iter().zip(&code.train.wheels) {
            assert!(
                (a.offset - b.offset).abs() < 1e-9 && rel(a.load, b.load) < 1e-9,
                "{name} wheel"
            );
        }
        assert!(rel(y.train.speed, code.train.speed) < 1e-9);
        assert_eq!(
            y.irregularity.harmonics.len(),
            code.irregularity.harmonics.len()
        );
    }
}

/// DBB has the largest wheel/rail force and bearing reaction; SSFS the largest rail
/// displacement (over 4 mm) and the largest fastener uplift (paper §6, §7).
#[test]
fn orderings_behind_the_paper_conclusions() {
    let (d, r, s) = (solved("dbb"), solved("rpfs"), solved("ssfs"));
    assert!(max_force(d) > max_force(r) && max_force(d) > max_force(s));
    assert!(bearing(d) > bearing(r) && bearing(d) > bearing(s));
    assert!(lead_rail(s) > lead_rail(d) && lead_rail(s) > lead_rail(r) && lead_rail(s) > 4e-3);
    assert!(track_deflection(s) > 4e-3 && track_deflection(r) < 4e-3 && track_deflection(d) < 4e-3);
    assert!(uplift(s) > uplift(d) && uplift(s) > uplift(r));
}

/// Maxima against the paper: first-wheel force and rail displacement within 10 %, bearing
/// reactions within 15 % (reference-cases.md §3; docs/reproduction.md explains each).
#[test]
fn maxima_within_paper_tolerances() {
    for (name, force_kn, rail_mm, bearing_kn) in [
        ("dbb", 260.2, 3.43, 920.0),
        ("rpfs", 222.0, 3.58, 803.0),
        ("ssfs", 227.8, 5.8, 761.0),
    ] {
        let s = solved(name);
        assert!(
            rel(max_force(s) / 1e3, force_kn) < 0.10,
            "{name} force {}",
            max_force(s)
        );
        assert!(
            rel(lead_rail(s) * 1e3, rail_mm) < 0.10,
            "{name} rail {}",
            lead_rail(s)
        );
        assert!(
            rel(bearing(s) / 1e3, bearing_kn) < 0.15,
            "{name} bearing {}",
            bearing(s)
        );
    }
}

/// The floating slabs' spectra peak at the slab-passing harmonics `c/l_s` (k = n_s, 2n_s): the
/// magnitude there exceeds both neighbours clearly, and it does not on the DBB track.
#[test]
fn slab_passing_peaks() {
    let peak = |s: &Solution, k: usize| {
        let v = &s.wheels[0].force_spectrum.values;
        v[k] / v[k - 1].max(v[k + 1])
    };
    for (name, n_s) in [("rpfs", 6), ("ssfs", 7)] {
        for q in [1, 2] {
            let p = peak(solved(name), q * n_s);
            assert!(
                p > 1.5,
                "{name}: harmonic {} is not a peak (ratio {p})",
                q * n_s
            );
        }
    }
    assert!(peak(solved("dbb"), 6) < 1.5 && peak(solved("dbb"), 7) < 1.5);
}

/// Sheng et al.'s ballasted track: the force is periodic at the sleeper-passing frequency
/// c/d = 66.7 Hz about the 100 kN mean, with a swing well under 1 kN.
#[test]
fn sheng_verification_case() {
    let d = preset("sheng2007-ballasted");
    let s = solve(&d).unwrap();
    assert!(
        (s.info.span_frequency - 66.667).abs() < 0.01,
        "cell frequency c/d"
    );
    let f = &s.wheels[0].force;
    let mean = f.values.iter().sum::<f64>() / f.values.len() as f64;
    assert!(rel(mean, 100e3) < 1e-6, "mean {mean}");
    let swing = 0.5 * (f.max() - f.min());
    assert!(swing > 0.2e3 && swing < 1.0e3, "swing ±{swing} N");
}

/// A rigid track reduces the wheel to a mass on its contact spring: `P_k = Z_k/(g_k + 1/k_H)`.
#[test]
fn rigid_track_gives_mass_on_contact_spring() {
    let mut d = dbb();
    d.girder = None;
    d.slab = None;
    d.rail.bending_stiffness = 1e13;
    d.fastener.stiffness = 1e14;
    d.train = single_wheel(d.train.speed, 100e3);
    let s = solve(&d).unwrap();
    let w0 = 2.0 * std::f64::consts::PI * s.info.span_frequency * 63.0;
    let g = -1.0 / (d.train.wheel_mass * w0 * w0);
    let expect = 0.5 * 50e-6 / (g + 1.0 / d.train.contact_stiffness);
    let got = s.wheels[0].force_spectrum.values[63];
    assert!(rel(got, expect.abs()) < 0.005, "{got} vs {expect}");
}

/// Doubling the ring size, the harmonic count, the wavenumber cut-off and the beam subdivision
/// each changes no reported maximum by more than 0.5 % at the defaults.
#[test]
fn convergence_at_defaults() {
    let maxima = |s: &Solution| -> Vec<(&'static str, f64)> {
        let p = &s.passage;
        vec![
            (
                "wheel force",
                s.wheels.iter().map(|w| w.force.max()).fold(0.0, f64::max),
            ),
            (
                "rail displacement",
                s.wheels
                    .iter()
                    .map(|w| w.rail_displacement.max())
                    .fold(0.0, f64::max),
            ),
            ("track deflection", track_deflection(s)),
            ("uplift", uplift(s)),
            (
                "compression",
                p.fastener_envelopes
                    .iter()
                    .map(|e| e.max_compression)
                    .fold(0.0, f64::max),
            ),
            ("bearing", bearing(s)),
            (
                "girder displacement",
                p.girder_displacement.as_ref().unwrap().history.max(),
            ),
            (
                "girder acceleration",
                p.girder_acceleration.as_ref().unwrap().history.max_abs(),
            ),
        ]
    };
    for name in ["dbb", "ssfs"] {
        let base = preset(name);
        let b = maxima(solved(name));
        let ring = solved(name).info.ring_spans;
        let variants: [(&str, Variant); 4] = [
            (
                "2×n_B",
                Box::new(move |d: &mut Design| d.solver.ring_spans = Some(2 * ring)),
            ),
            (
                "2×K",
                Box::new(|d: &mut Design| {
                    d.solver.max_frequency *= 2.0;
                    d.solver.passing_harmonics = 2 * d.solver.passing_harmonics + 1;
                }),
            ),
            (
                "2×β_max",
                Box::new(|d: &mut Design| {
                    d.solver.wavenumber_factor = Some(2.0 * trackcheck::solve::wavenumber_factor(d))
                }),
            ),
            (
                "2×elements",
                Box::new(|d: &mut Design| d.solver.beam_subdivision = 2),
            ),
        ];
        for (what, change) in variants {
            let mut d = base.clone();
            change(&mut d);
            let m = maxima(&solve(&d).unwrap());
            for ((q, v), (_, v0)) in m.iter().zip(&b) {
                assert!(
                    rel(*v, *v0) < 0.005,
                    "{name} {what}: {q} changed {:.3} %",
                    100.0 * rel(*v, *v0)
                );
            }
        }
    }
}

/// The graded ω grid (method.md §3) against the uniform grid of its largest ring, on a lightly
/// damped girder (viscous damping referenced at 25 Hz: η_eff = 0.007 at the first mode, which
/// rings for 83 s after the train's passage and needs 82 spans, against 4 for the train): the
/// graded grid uses under a fifth of the points, and every maximum and the girder's 1/3-octave
/// spectrum agree.
#[test]
fn graded_grid_matches_the_uniform_grid_of_its_largest_ring() {
    let src = "extends: dbb\nname: dbb-light\n\
               irregularity: {sine: {amplitude: 0.5 mm, wavelength: 1.74 m}}\n\
               damping: {model: viscous, reference-frequencies: {girder: 25 Hz}}\n\
               solver: {max-frequency: 60 Hz, wavenumber-factor: 1.5}\n";
    let graded_design = trackcheck::input::load_design_str("light.yaml", src)
        .unwrap()
        .design;
    let graded = solve(&graded_design).unwrap();
    assert!(
        graded.info.ring_reason.contains("5 spans above"),
        "{}",
        graded.info.ring_reason
    );
    let mut uniform_design = graded_design.clone();
    uniform_design.solver.ring_spans = Some(graded.info.ring_spans);
    let uniform = solve(&uniform_design).unwrap();
    assert_eq!(uniform.info.ring_spans, graded.info.ring_spans);
    assert!(
        5 * graded.info.frequency_points < uniform.info.frequency_points,
        "{} points against {}",
        graded.info.frequency_points,
        uniform.info.frequency_points
    );
    let maxima = |s: &Solution| -> Vec<(&'static str, f64)> {
        let p = &s.passage;
        let env = |f: fn(&trackcheck::solve::FastenerEnvelope) -> f64| {
            p.fastener_envelopes.iter().map(f).fold(0.0, f64::max)
        };
        vec![
            (
                "wheel force",
                s.wheels.iter().map(|w| w.force.max()).fold(0.0, f64::max),
            ),
            ("track deflection", track_deflection(s)),
            ("uplift", env(|e| e.max_uplift)),
            ("compression", env(|e| e.max_compression)),
            ("bearing", bearing(s)),
            (
                "bearing rebound",
                -p.bearing_left.as_ref().unwrap().history.min(),
            ),
            (
                "girder displacement",
                p.girder_displacement.as_ref().unwrap().history.max(),
            ),
            (
                "girder acceleration",
                p.girder_acceleration.as_ref().unwrap().history.max_abs(),
            ),
        ]
    };
    for ((what, g), (_, u)) in maxima(&graded).into_iter().zip(maxima(&uniform)) {
        assert!(rel(g, u) < 5e-4, "{what}: graded {g} against uniform {u}");
    }
    // 1/3-octave energies of the girder acceleration from 2 Hz to 50 Hz: the graded spectrum
    // interpolates the 6-span band onto the 80-span step.
    let energy = |s: &Solution, lo: f64, hi: f64| -> f64 {
        let sp = &s.passage.girder_acceleration.as_ref().unwrap().spectrum;
        (0..sp.values.len())
            .filter(|&i| (lo..hi).contains(&sp.frequency(i)))
            .map(|i| sp.values[i].powi(2))
            .sum()
    };
    let mut f = 2.0_f64;
    while f < 50.0 {
        let (lo, hi) = (f / 2f64.powf(1.0 / 6.0), f * 2f64.powf(1.0 / 6.0));
        let (g, u) = (energy(&graded, lo, hi), energy(&uniform, lo, hi));
        assert!(
            rel(g, u) < 0.02,
            "{f:.1} Hz band: graded {g:e} against uniform {u:e}"
        );
        f *= 2f64.powf(1.0 / 3.0);
    }
}

/// The windowed preconditioner carries the coupling between neighbouring harmonics and, with
/// its comb windows, the slab passing (method.md §4): the paper's DBB reaches the true relative
/// residual 10⁻⁷ in at most 6 directions (5 measured; 12 with per-harmonic blocks alone), and
/// the floating-slab presets at 120 and 80 km/h in at most 7 (5–6 measured; 10–13 with
/// contiguous windows alone).
#[test]
fn wheel_solve_directions() {
    for (name, most) in [("dbb", 6), ("rpfs", 7), ("ssfs", 7)] {
        let info = &solved(name).info;
        assert!(info.residual <= 1e-7, "{name}: residual {}", info.residual);
        assert!(
            info.iterations <= most,
            "{name}: {} directions, expected at most {most}",
            info.iterations
        );
    }
    for name in ["rpfs", "ssfs"] {
        let mut d = preset(name);
        d.train.speed = 80.0 / 3.6;
        let info = solve(&d).unwrap().info;
        assert!(info.residual <= 1e-7, "{name}: residual {}", info.residual);
        assert!(
            info.iterations <= 7,
            "{name} at 80 km/h: {} directions, expected at most 7",
            info.iterations
        );
    }
}
