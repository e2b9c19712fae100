//! Irregularity load cases against physical truths: realisations of a spectrum have its PSD and
//! its band variance, a rigid track turns every harmonic of a realisation into a mass on its
//! contact spring, responses superpose, the multi-right-hand-side solve equals independent
//! solves, and the numbers depend on the seed alone (not on the thread count).
//!
//! Release mode: the solver tests set up the cell systems of a few designs.
use crate::common;

use std::f64::consts::PI;

use common::*;
use num_complex::Complex64 as c64;
use trackcheck::irregularity::profile::evaluate;
use trackcheck::irregularity::realise::{self, Band, SpectrumCase, harmonics_std};
use trackcheck::irregularity::spectrum::Spectrum;
use trackcheck::model::*;
use trackcheck::solve::{
    Par, Solution, SolveOptions, share_setup, solve_realisations, solve_sharing_setup, solve_with,
};

fn case(name: &str, band: Band, n: usize, seed: u64) -> SpectrumCase {
    SpectrumCase {
        spectrum: Spectrum::by_name(name).unwrap(),
        band,
        realisations: n,
        seed,
        target_std: None,
    }
}

/// Samples a realisation at `n` equally spaced points over the cell.
fn sample(h: &[Harmonic], cell: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| evaluate(h, cell, i as f64 * cell / n as f64))
        .collect()
}

/// One-sided PSD estimate in m²/(rad/m) of `z` (spacing `dx`) with window `w`, at bins
/// `1 … N/2−1`: `S(k_i) = 2·dx·|Σ w_n z_n e^{−2πi·in/N}|² / (2π·Σ w_n²)`, `k_i = 2πi/(N·dx)`.
/// Written from the definition, independently of the crate's FFT use.
fn periodogram(z: &[f64], w: &[f64], dx: f64) -> Vec<f64> {
    let n = z.len();
    let mut buf: Vec<rustfft::num_complex::Complex<f64>> = z
        .iter()
        .zip(w)
        .map(|(z, w)| rustfft::num_complex::Complex::new(z * w, 0.0))
        .collect();
    rustfft::FftPlanner::new()
        .plan_fft_forward(n)
        .process(&mut buf);
    let u: f64 = w.iter().map(|w| w * w).sum();
    (1..n / 2)
        .map(|i| 2.0 * dx * buf[i].norm_sqr() / (2.0 * PI * u))
        .collect()
}

/// What is generated: every realisation is `Σ_m A_m cos(2πmx/L + φ_m)` over the cell orders of
/// the band, with the exact amplitude `A_m = √(2·S(Ω_m)·ΔΩ)` and only the phase random
/// (src/irregularity/realise.rs, docs/method.md "Irregularity load cases"). The natural PSD
/// estimate of an `L`-periodic profile is the periodogram over one cell: every order is one of
/// its bins, so there is no leakage, and its value at order `m` is `A_m²/(2·ΔΩ) = S(Ω_m)` for any
/// phase. Its sampling error is therefore zero, not a statistical allowance: had the
/// amplitudes been drawn (Rayleigh, a Gaussian process), each bin would be `S·χ²₂/2`, relative
/// standard deviation 1, and the average of `R` realisations over a band of `n` orders would
/// carry a relative standard error `1/√(R·n)`; with exact amplitudes it is rounding.
///
/// So, over many realisations of three spectra, across the whole band from its longest to its
/// shortest wavelength (every order), each realisation's cell periodogram equals the target
/// `S(2πm/L)` within 1e-9 (the FFT's rounding), so does the estimate averaged over the
/// realisations, and every bin outside the band is empty.
#[test]
fn cell_periodogram_is_the_target_at_every_order() {
    let (cell, n, realisations) = (200.0, 2048, 12);
    let dk = 2.0 * PI / cell;
    for (name, band) in [
        ("german-low", (1.0, 30.0)),
        ("fra-4", (1.0, 30.0)),
        ("german-high", (1.0, 40.0)),
    ] {
        let band = Band {
            shortest: band.0,
            longest: band.1,
        };
        let c = case(name, band, realisations, 5);
        let orders = realise::orders(cell, band).unwrap();
        // The band's ends are its orders: 200/40 = 5 (or 200/30 → 7) to 200/1 = 200.
        assert_eq!(*orders.end(), 200);
        assert_eq!(*orders.start(), (cell / band.longest).ceil() as u32);
        let rs = realise::realise(&c, cell).unwrap();
        let mut mean = vec![0.0; n / 2 - 1];
        for (r, real) in rs.iter().enumerate() {
            let p = periodogram(
                &sample(&real.harmonics, cell, n),
                &vec![1.0; n],
                cell / n as f64,
            );
            for (i, v) in p.iter().enumerate() {
                let m = (i + 1) as u32;
                if orders.contains(&m) {
                    let target = c.spectrum.psd(m as f64 * dk);
                    assert!(
                        (v / target - 1.0).abs() < 1e-9,
                        "{name} realisation {r}, m = {m}: {v} vs {target}"
                    );
                } else {
                    assert!(*v < 1e-20, "{name} realisation {r}, m = {m}: {v}");
                }
                mean[i] += v / realisations as f64;
            }
        }
        for m in orders {
            let target = c.spectrum.psd(m as f64 * dk);
            let v = mean[m as usize - 1];
            assert!(
                (v / target - 1.0).abs() < 1e-9,
                "{name} mean, m = {m}: {v} vs {target}"
            );
        }
    }
}

/// An across-realisation check of what is random, the phases: Welch's estimate (Hann windows
/// of half a cell, half overlapping, wrapped around the periodic cell) of each realisation, at
/// every bin from the band's longest wavelength (40 m) to its shortest (1 m).
///
/// A half-cell window does not resolve the cell orders, so each bin mixes a few neighbouring
/// orders and its value depends on their phases: this is what makes it a test of the phase
/// model, where the cell periodogram above cannot see the phases at all. Writing a realisation
/// as `v = (cos φ_m, sin φ_m)_m`, every windowed DFT value is linear in `v`, `X = gᵀv` with
/// `g` computed here from the amplitudes, so a bin's estimate is a quadratic form `P = vᵀHv`,
/// `H = c·Σ_segments Re(ḡ gᵀ)`. For phases independent and uniform (`E v = 0`,
/// `E vvᵀ = I/2`, fourth cumulants `κ(c,c,c,c) = κ(s,s,s,s) = −3/8`, `κ(c,c,s,s) = −1/8`
/// within an order, zero across orders) its moments are exact:
///
/// - `E P = tr H / 2` (the line spectrum seen through the window);
/// - `Var P = tr(H²)/2 − Σ_m (3p_m² + 3r_m² + 2p_m r_m + 4q_m²)/8`, with `[[p, q], [q, r]]` the
///   order's 2×2 block of `H`. (For `n` orders of equal weight in one bin this is
///   `1 − 1/n` times the mean squared: one order alone has no scatter; a Gaussian process,
///   drawn amplitudes, would have `tr(H²)/2`, the mean squared.)
///
/// The mean of `R = 200` realisations then lies within 4 standard errors `√(Var P / R)` of
/// `E P` at every bin (98 bins: a 4σ excursion of any has a probability below 1 %; with seed 9
/// the largest is 3.6), and the realisations' sample variance, averaged over the bins as a
/// ratio to `Var P`, is 1 within 0.1 (each bin's ratio scatters by about `√(2/R)` = 0.1, and
/// the average of about 50 effectively independent bins by about 0.015; measured 1.011).
/// Tried by editing the realisations in this test: amplitudes drawn from a Rayleigh law put
/// the means up to 31 standard errors off and the variance ratio at 29 (its ratio to the
/// Gaussian variance `tr(H²)/2` is then 1.00); phases shared by pairs of orders put one bin 4.6
/// standard errors off and the variance ratio at 1.7. The estimate's difference from the
/// target PSD is the window's leakage, a property of the estimator, computed exactly by `E P`;
/// it is not an allowance of the test (the target itself is checked, exactly, by the cell
/// periodogram above).
#[test]
fn welch_estimate_has_the_moments_of_random_phases() {
    let (cell, n, realisations) = (200.0, 1024, 200);
    let dx = cell / n as f64;
    let band = Band {
        shortest: 1.0,
        longest: 40.0,
    };
    let c = case("german-high", band, realisations, 9);
    let rs = realise::realise(&c, cell).unwrap();
    let seg = n / 2;
    let w: Vec<f64> = (0..seg)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / seg as f64).cos())
        .collect();
    let u: f64 = w.iter().map(|w| w * w).sum();
    let dk = 2.0 * PI / (seg as f64 * dx);
    // The profile is cell-periodic: the last segment wraps around.
    let starts: Vec<usize> = (0..n).step_by(seg / 2).collect();
    // Bins from the band's longest wavelength to its shortest.
    let first = ((2.0 * PI / band.longest) / dk).ceil() as usize;
    let last = ((2.0 * PI / band.shortest) / dk * (1.0 + 1e-9)).floor() as usize;
    assert_eq!((first, last), (3, 100));
    // Scale of one bin: the periodogram's, averaged over the segments.
    let scale = 2.0 * dx / (2.0 * PI * u) / starts.len() as f64;

    // Each realisation's estimate, from its sampled profile.
    let mut est: Vec<Vec<f64>> = vec![Vec::with_capacity(realisations); last - first + 1];
    for r in &rs {
        let z = sample(&r.harmonics, cell, n);
        let mut acc = vec![0.0; seg / 2 - 1];
        for &start in &starts {
            let s: Vec<f64> = (0..seg).map(|i| z[(start + i) % n]).collect();
            for (a, v) in acc.iter_mut().zip(periodogram(&s, &w, dx)) {
                *a += v / starts.len() as f64;
            }
        }
        for i in first..=last {
            est[i - first].push(acc[i - 1]);
        }
    }

    // g: for segment s, order j and bin i, the DFT of the windowed cos and −sin of the order
    // (times its amplitude), so that X_{s,i} = Σ_j g[2j]·cos φ_j + g[2j+1]·sin φ_j.
    let h = &rs[0].harmonics;
    let orders = h.len();
    let mut planner = rustfft::FftPlanner::new();
    let fft = planner.plan_fft_forward(seg);
    // g[s][i][2j + (0|1)]
    let mut g = vec![vec![vec![c64::new(0.0, 0.0); 2 * orders]; last - first + 1]; starts.len()];
    for (si, &start) in starts.iter().enumerate() {
        for (j, hj) in h.iter().enumerate() {
            let k = 2.0 * PI * hj.order as f64 / cell;
            for (part, f) in [(0, f64::cos as fn(f64) -> f64), (1, |x: f64| -x.sin())] {
                let mut buf: Vec<c64> = (0..seg)
                    .map(|t| c64::new(hj.amplitude * w[t] * f(k * (start + t) as f64 * dx), 0.0))
                    .collect();
                fft.process(&mut buf);
                for i in first..=last {
                    g[si][i - first][2 * j + part] = buf[i];
                }
            }
        }
    }
    let mut worst_mean = 0.0_f64;
    let (mut ratio, mut gaussian_ratio) = (0.0, 0.0);
    for i in first..=last {
        let b = i - first;
        // H = scale·Σ_s Re(ḡ gᵀ), 2M × 2M.
        let dim = 2 * orders;
        let mut hm = vec![0.0; dim * dim];
        for gs in &g {
            let v = &gs[b];
            for a in 0..dim {
                for bb in 0..dim {
                    hm[a * dim + bb] += scale * (v[a].conj() * v[bb]).re;
                }
            }
        }
        let trace: f64 = (0..dim).map(|a| hm[a * dim + a]).sum();
        let trace_sq: f64 = hm.iter().map(|x| x * x).sum();
        let cumulant: f64 = (0..orders)
            .map(|j| {
                let (p, q, r) = (
                    hm[2 * j * dim + 2 * j],
                    hm[2 * j * dim + 2 * j + 1],
                    hm[(2 * j + 1) * dim + 2 * j + 1],
                );
                (3.0 * p * p + 3.0 * r * r + 2.0 * p * r + 4.0 * q * q) / 8.0
            })
            .sum();
        let expect = trace / 2.0;
        let var = trace_sq / 2.0 - cumulant;
        let x = &est[b];
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let sample_var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64;
        let se = (var / realisations as f64).sqrt();
        worst_mean = worst_mean.max((mean - expect).abs() / se);
        assert!(
            (mean - expect).abs() < 4.0 * se,
            "bin {i} ({:.2} m): mean {mean} vs expectation {expect}, standard error {se}",
            2.0 * PI / (i as f64 * dk)
        );
        ratio += sample_var / var;
        gaussian_ratio += sample_var / (trace_sq / 2.0);
    }
    let bins = (last - first + 1) as f64;
    let (ratio, gaussian_ratio) = (ratio / bins, gaussian_ratio / bins);
    eprintln!(
        "Welch over {realisations} realisations, bins {first}–{last}: largest |mean − E|/se {worst_mean:.2}; \
         sample variance / exact {ratio:.3} (/ Gaussian {gaussian_ratio:.3})"
    );
    assert!(
        (ratio - 1.0).abs() < 0.1,
        "sample variance / variance of random phases = {ratio}"
    );
}

/// The standard deviation of a realisation, as the RMS of the sampled profile, is the
/// closed-form integral of the PSD over the wavenumbers its orders cover, within the midpoint
/// rule's error bound, and converges to the nominal band's integral on a long cell.
#[test]
fn band_std_matches_the_integral() {
    let d1 = Band {
        shortest: 3.0,
        longest: 25.0,
    };
    for (name, cell) in [("german-low", 34.8), ("fra-6", 34.8), ("german-high", 32.0)] {
        let c = case(name, d1, 2, 3);
        for r in realise::realise(&c, cell).unwrap() {
            let z = sample(&r.harmonics, cell, 4096);
            let rms = (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt();
            assert!((rms / harmonics_std(&r.harmonics) - 1.0).abs() < 1e-12);
            let orders = realise::orders(cell, d1).unwrap();
            let dk = 2.0 * PI / cell;
            let (a, b) = (
                (*orders.start() as f64 - 0.5) * dk,
                (*orders.end() as f64 + 0.5) * dk,
            );
            let exact = c.spectrum.variance(a, b);
            // Midpoint rule: |error| ≤ Σ over cells of dk³/24·max|S''| on the cell.
            let bound: f64 = orders
                .clone()
                .map(|m| {
                    let k = m as f64 * dk;
                    let h = 1e-3 * dk;
                    let s2 = |k: f64| {
                        (c.spectrum.psd(k + h) - 2.0 * c.spectrum.psd(k) + c.spectrum.psd(k - h))
                            / (h * h)
                    };
                    let worst = [k - 0.5 * dk, k, k + 0.5 * dk]
                        .iter()
                        .map(|&k| s2(k).abs())
                        .fold(0.0, f64::max);
                    dk.powi(3) / 24.0 * worst
                })
                .sum();
            let got = rms * rms;
            assert!(
                (got - exact).abs() <= 1.5 * bound,
                "{name}: {got} vs {exact} (bound {bound})"
            );
        }
    }
    // A long cell resolves the band: the realisation's σ in D1 is the nominal band's.
    let c = case("german-low", d1, 1, 1);
    let r = &realise::realise(&c, 3000.0).unwrap()[0];
    let nominal = c.spectrum.band_std(3.0, 25.0);
    let got = harmonics_std(&r.harmonics);
    assert!((got / nominal - 1.0).abs() < 5e-3, "{got} vs {nominal}");
    // German low in D1: 0.984 mm (hand value from the published parameters).
    assert!((nominal / 0.984e-3 - 1.0).abs() < 2e-3);
}

/// A design with the given irregularity cases (the first one the design's own).
fn with_cases(mut d: Design, cases: Vec<Irregularity>) -> Design {
    d.irregularity = cases[0].clone();
    d.realisations = Some(Realisations {
        origin: "test".into(),
        cases,
    });
    d
}

fn rigid(d: &mut Design) {
    d.girder = None;
    d.slab = None;
    d.rail.bending_stiffness = 1e13;
    d.fastener.stiffness = 1e14;
}

/// A rigid track reduces the wheel to a mass on its contact spring: every harmonic of a
/// realisation, solved one harmonic at a time as separate right-hand sides, gives
/// `P_k = Z_k/(g_k + 1/k_H)` in magnitude and phase within 0.5 %.
#[test]
fn rigid_track_every_harmonic() {
    let mut d = dbb();
    rigid(&mut d);
    d.train = single_wheel(d.train.speed, 100e3);
    let band = Band {
        shortest: 1.0,
        longest: 30.0,
    };
    let r = realise::realise(&case("fra-5", band, 1, 21), d.span)
        .unwrap()
        .remove(0);
    let singles: Vec<Irregularity> = r
        .harmonics
        .iter()
        .map(|h| Irregularity {
            harmonics: vec![*h],
        })
        .collect();
    let d = with_cases(d, singles);
    let sols = solve_realisations(&d, &SolveOptions::default()).unwrap();
    assert_eq!(sols.len(), r.harmonics.len());
    let w0 = 2.0 * PI * sols[0].info.span_frequency;
    for (h, s) in r.harmonics.iter().zip(&sols) {
        let k = h.order as usize;
        let g = -1.0 / (d.train.wheel_mass * (k as f64 * w0).powi(2));
        let expect =
            c64::from_polar(0.5 * h.amplitude, h.phase) / (g + 1.0 / d.train.contact_stiffness);
        let got = s.wheels[0].force_harmonics[k];
        assert!(
            (got - expect).norm() < 0.005 * expect.norm(),
            "order {k}: {got} vs {expect}"
        );
    }
}

/// The dynamic part of a response (minus the smooth-rail response), one group per quantity:
/// the wheel force harmonics of every wheel (N), the fastener force history (N) and the girder
/// displacement history (m). The groups differ in unit and in size by seven orders, so each
/// is judged against its own largest value.
fn dynamic(s: &Solution, smooth: &Solution) -> [(&'static str, Vec<f64>); 3] {
    let mut wheel = Vec::new();
    for (w, w0) in s.wheels.iter().zip(&smooth.wheels) {
        for (a, b) in w.force_harmonics.iter().zip(&w0.force_harmonics).skip(1) {
            let d = a - b;
            wheel.extend([d.re, d.im]);
        }
    }
    let diff = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(a, b)| a - b).collect() };
    let p = &s.passage;
    let p0 = &smooth.passage;
    let fastener = diff(
        &p.fastener_force.history.values,
        &p0.fastener_force.history.values,
    );
    let g = p.girder_displacement.as_ref().unwrap();
    let g0 = p0.girder_displacement.as_ref().unwrap();
    let girder = diff(&g.history.values, &g0.history.values);
    [
        ("wheel force harmonics", wheel),
        ("fastener force history", fastener),
        ("girder displacement history", girder),
    ]
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// A short train on the paper's DBB girder (two bogies), so the solver tests stay quick.
fn short_dbb() -> Design {
    let mut d = dbb();
    d.train.wheels.truncate(4);
    d
}

/// Linearity: the response to a two-harmonic profile is the sum of the responses to each
/// harmonic (each minus the smooth-rail response) within 0.1 % of its largest value, checked
/// for each quantity on its own scale: the wheel force harmonics, the fastener force history
/// and the girder displacement history.
#[test]
fn superposition() {
    let h1 = Harmonic {
        order: 5,
        amplitude: 1.2e-3,
        phase: 0.7,
    };
    let h2 = Harmonic {
        order: 23,
        amplitude: 0.2e-3,
        phase: -2.1,
    };
    let one = |h: Vec<Harmonic>| Irregularity { harmonics: h };
    let d = with_cases(
        short_dbb(),
        vec![
            one(vec![h1, h2]),
            one(vec![h1]),
            one(vec![h2]),
            Irregularity::default(),
        ],
    );
    let s = solve_realisations(&d, &SolveOptions::default()).unwrap();
    let both = dynamic(&s[0], &s[3]);
    let first = dynamic(&s[1], &s[3]);
    let second = dynamic(&s[2], &s[3]);
    for ((name, both), ((_, a), (_, b))) in both.iter().zip(first.iter().zip(&second)) {
        assert!(both.len() == a.len() && a.len() == b.len());
        let scale = max_abs(both);
        // Each harmonic alone moves the quantity: the group is not trivially zero.
        assert!(scale > 0.0 && max_abs(a) > 1e-3 * scale && max_abs(b) > 1e-3 * scale);
        let err = both
            .iter()
            .zip(a.iter().zip(b))
            .map(|(y, (p, q))| (y - (p + q)).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "superposition, {name}: error {:.2e} of its largest value {scale:.3e}",
            err / scale
        );
        assert!(err < 1e-3 * scale, "{name}: {err} vs {scale}");
    }
}

fn all_numbers(s: &Solution) -> Vec<f64> {
    let mut v: Vec<f64> = s
        .wheels
        .iter()
        .flat_map(|w| w.force_harmonics.iter().flat_map(|c| [c.re, c.im]))
        .collect();
    v.extend(&s.passage.fastener_force.history.values);
    v.extend(s.passage.fastener_envelopes.iter().map(|e| e.max_uplift));
    v
}

/// The multi-right-hand-side solve gives every realisation what an independent solve of it
/// gives (within the iterative tolerance), the same seed gives the same bits on one and on two
/// threads, and another seed other numbers.
#[test]
fn realisations_solve_like_independent_solves_and_deterministically() {
    let band = Band {
        shortest: 1.0,
        longest: 30.0,
    };
    let rs = realise::realise(&case("german-high", band, 3, 4), 34.8).unwrap();
    let d = with_cases(short_dbb(), rs.clone());
    let one = SolveOptions {
        par: Par::Threads(1),
        progress: None,
    };
    let two = SolveOptions {
        par: Par::Threads(2),
        progress: None,
    };
    let many = solve_realisations(&d, &two).unwrap();
    let again = solve_realisations(&d, &one).unwrap();
    for (a, b) in many.iter().zip(&again) {
        let (x, y) = (all_numbers(a), all_numbers(b));
        assert!(
            x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()),
            "1 and 2 threads differ"
        );
    }
    for (r, s) in rs.iter().zip(&many) {
        let mut single = short_dbb();
        single.irregularity = r.clone();
        let alone = solve_with(&single, &SolveOptions::default()).unwrap();
        let (x, y) = (all_numbers(s), all_numbers(&alone));
        let scale = max_abs(&y);
        let err = max_abs(&x.iter().zip(&y).map(|(p, q)| p - q).collect::<Vec<_>>());
        assert!(err < 1e-6 * scale, "multi-RHS vs alone: {err} of {scale}");
    }
    // Another seed: other realisation-level numbers.
    let other = realise::realise(&case("german-high", band, 1, 5), 34.8).unwrap();
    let d2 = with_cases(short_dbb(), other);
    let s2 = solve_realisations(&d2, &SolveOptions::default()).unwrap();
    let (x, y) = (all_numbers(&many[0]), all_numbers(&s2[0]));
    let diff = max_abs(&x.iter().zip(&y).map(|(p, q)| p - q).collect::<Vec<_>>());
    assert!(diff > 1e-3 * max_abs(&x), "seed changed nothing");
}

/// Irregularity cases of one design at one speed share one set-up: a sine (order 63) and three
/// realisations of a spectrum (orders up to 35, so another preconditioner) solved on it give
/// each design's own solutions bit for bit. A viscous design whose reference frequencies follow
/// the irregularity (`c/λ`) does not share a set-up across irregularities.
#[test]
fn cases_on_one_setup_solve_as_alone() {
    let band = Band {
        shortest: 1.0,
        longest: 30.0,
    };
    let sine = short_dbb();
    let spectrum = with_cases(
        short_dbb(),
        realise::realise(&case("german-low", band, 3, 1), 34.8).unwrap(),
    );
    assert!(share_setup(&sine, &spectrum));
    let options = SolveOptions::default();
    let shared = solve_sharing_setup(&[sine.clone(), spectrum.clone()], &options).unwrap();
    let alone = [
        solve_realisations(&sine, &options).unwrap(),
        solve_realisations(&spectrum, &options).unwrap(),
    ];
    assert_eq!(shared.len(), 2);
    for (s, a) in shared.iter().zip(&alone) {
        assert_eq!(s.len(), a.len());
        for (x, y) in s.iter().zip(a) {
            let (x, y) = (all_numbers(x), all_numbers(y));
            assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
        }
    }
    let viscous = |mut d: Design| {
        d.damping = Damping::Viscous(ViscousReferences::default());
        d
    };
    assert!(!share_setup(&viscous(sine), &viscous(spectrum)));
}

/// The single-case path of a design without realisations is `solve`: one case, the design's own.
#[test]
fn single_case_is_the_design_irregularity() {
    let mut d = short_dbb();
    rigid(&mut d);
    let s = solve_realisations(&d, &SolveOptions::default()).unwrap();
    assert_eq!(s.len(), 1);
    let t = solve_with(&d, &SolveOptions::default()).unwrap();
    let (x, y) = (all_numbers(&s[0]), all_numbers(&t));
    assert!(x.iter().zip(&y).all(|(p, q)| p.to_bits() == q.to_bits()));
}
