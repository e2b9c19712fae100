//! Signal processing shared by the metrics: ideal low-pass filtering of a passage history and
//! one-third-octave band levels from a spectrum.

use num_complex::Complex64;
use rustfft::FftPlanner;

use crate::solve::{Series, Spectrum};

/// The passage history low-passed by an ideal (brick-wall) filter at `cutoff_hz`.
///
/// The solver's passage window is the ring period `n_B·T`, and its ω grid is either
/// `k·Δf` (periodic window) or `(k + ½)·Δf` (anti-periodic window, the half-shifted grid of
/// method.md §3), `Δf = 1/(n_B·T)`. `grid_offset` is that fractional bin offset (0 or ½, read
/// from the spectrum's first frequency). The history is demodulated by `e^{−2πi·a·n/N}` so
/// that its DFT bins fall on the solver's grid, bins above the cut-off are zeroed, and the
/// inverse transform is re-modulated. For a history that is exactly the inverse transform of
/// the solver's spectrum this is exact: no window, no leakage.
pub fn low_pass(history: &Series, grid_offset: f64, cutoff_hz: f64) -> Vec<f64> {
    let n = history.values.len();
    if n == 0 {
        return Vec::new();
    }
    let window = n as f64 * history.step;
    let df = 1.0 / window;
    let tau = std::f64::consts::TAU;
    // The grid's shift `e^{−2πi·a·i/n}` (none on the plain grid), and its conjugate after the
    // inverse transform. Exact sines and cosines every `ANCHOR` samples, times a table of the
    // steps in between: two roundings, against `2n` sines and cosines.
    const ANCHOR: usize = 64;
    let shift: Option<Vec<Complex64>> = (grid_offset != 0.0).then(|| {
        let angle = |i: usize| -tau * grid_offset * i as f64 / n as f64;
        let steps: Vec<Complex64> = (0..ANCHOR.min(n))
            .map(|k| Complex64::from_polar(1.0, angle(k)))
            .collect();
        (0..n)
            .step_by(ANCHOR)
            .flat_map(|a| {
                let anchor = Complex64::from_polar(1.0, angle(a));
                steps.iter().take(n - a).map(move |s| anchor * s)
            })
            .collect()
    });
    let mut buf: Vec<Complex64> = match &shift {
        Some(e) => history.values.iter().zip(e).map(|(&x, e)| x * e).collect(),
        None => history
            .values
            .iter()
            .map(|&x| Complex64::new(x, 0.0))
            .collect(),
    };
    let mut planner = FftPlanner::<f64>::new();
    planner.plan_fft_forward(n).process(&mut buf);
    for (k, b) in buf.iter_mut().enumerate() {
        // Bin k holds frequency (k + a)·Δf for the positive half and (k + a − N)·Δf above it.
        let idx = k as f64 + grid_offset;
        let f = if idx <= n as f64 / 2.0 {
            idx
        } else {
            idx - n as f64
        } * df;
        if f.abs() > cutoff_hz {
            *b = Complex64::new(0.0, 0.0);
        }
    }
    planner.plan_fft_inverse(n).process(&mut buf);
    let scale = 1.0 / n as f64;
    match &shift {
        Some(e) => buf
            .iter()
            .zip(e)
            .map(|(b, e)| (b * e.conj()).re * scale)
            .collect(),
        None => buf.iter().map(|b| b.re * scale).collect(),
    }
}

/// Fractional bin offset of a spectrum's grid: `first_hz/step_hz` modulo 1 (0 for `k·Δf`,
/// ½ for the half-shifted grid).
pub fn grid_offset(spectrum: &Spectrum) -> f64 {
    if spectrum.step_hz <= 0.0 {
        return 0.0;
    }
    let r = (spectrum.first_hz / spectrum.step_hz).rem_euclid(1.0);
    if (r - 0.5).abs() < 0.25 { 0.5 } else { 0.0 }
}

/// Reference time of the band exposure levels, s.
pub const EXPOSURE_TIME_S: f64 = 1.0;

/// One one-third-octave band and its level.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct BandLevel {
    /// Nominal centre frequency (IEC 61260 preferred number), Hz.
    pub nominal_hz: f64,
    /// Exact base-10 centre `10^(n/10)`, Hz.
    pub centre_hz: f64,
    /// Lower band edge `centre·10^(−1/20)`, Hz.
    pub lower_hz: f64,
    /// Upper band edge `centre·10^(1/20)`, Hz.
    pub upper_hz: f64,
    /// Band exposure level `10·log10(E_b / (x_ref²·1 s))`, dB.
    pub level_db: f64,
}

/// Nominal centre frequencies from 1 Hz upward, one per tenth of a decade.
const NOMINAL: [f64; 10] = [1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0];

/// One-third-octave band levels of a passage quantity from its spectrum.
///
/// `spectrum` holds `|X(f)|` (SI × s) on a uniform grid of step `Δf`. The band energy is
/// `E_b = 2·∫_band |X(f)|² df` (the factor 2 adds the negative frequencies; by Parseval
/// `∫x² dt = ∫|X|² df` over all f), integrated with each value standing for the interval
/// `f ± Δf/2`, split across band edges in proportion. The band level is the exposure level
/// `10·log10(E_b/(x_ref²·1 s))`: the band's share of `∫x² dt` over the whole passage, against
/// `x_ref` (SI) and 1 s. Unlike a mean square over the window it does not depend on the
/// solver's window length `1/Δf`, so designs solved with different ring sizes compare fairly. Bands are base-10 (centres `10^(n/10)` Hz) from the 1 Hz band
/// up to the last band whose upper edge lies inside the spectrum and at or below `max_hz` (the
/// solver's frequency limit: above it the spectrum holds no resolved wheel/rail force). A band with no energy has level
/// −∞ and is reported as such by the caller.
pub fn third_octave_levels(spectrum: &Spectrum, reference: f64, max_hz: f64) -> Vec<BandLevel> {
    let df = spectrum.step_hz;
    if spectrum.values.is_empty() || df <= 0.0 {
        return Vec::new();
    }
    let f_max = (spectrum.frequency(spectrum.values.len() - 1) + df / 2.0).min(max_hz);
    let mut bands = Vec::new();
    for n in 0.. {
        let centre = 10f64.powf(n as f64 / 10.0);
        let (lower, upper) = (centre * 10f64.powf(-0.05), centre * 10f64.powf(0.05));
        if upper > f_max {
            break;
        }
        let nominal = NOMINAL[n % 10] * 10f64.powi((n / 10) as i32);
        let mut energy = 0.0;
        for (i, &x) in spectrum.values.iter().enumerate() {
            let f = spectrum.frequency(i);
            let overlap = (f + df / 2.0).min(upper) - (f - df / 2.0).max(lower);
            if overlap > 0.0 {
                energy += 2.0 * x * x * overlap;
            }
        }
        bands.push(BandLevel {
            nominal_hz: nominal,
            centre_hz: centre,
            lower_hz: lower,
            upper_hz: upper,
            level_db: 10.0 * (energy / (reference * reference * EXPOSURE_TIME_S)).log10(),
        });
    }
    bands
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone_series(n: usize, dt: f64, parts: &[(f64, f64)]) -> Series {
        Series {
            start: 0.0,
            step: dt,
            values: (0..n)
                .map(|i| {
                    let t = i as f64 * dt;
                    parts
                        .iter()
                        .map(|&(a, f)| a * (std::f64::consts::TAU * f * t).cos())
                        .sum()
                })
                .collect(),
        }
    }

    /// An ideal low-pass at 30 Hz keeps a 10 Hz tone of amplitude 1 and removes a 60 Hz tone of
    /// amplitude 2: the peak drops from 3 to 1 (periodic grid).
    #[test]
    fn low_pass_removes_tone_above_cutoff() {
        // Window 2 s, 4000 samples: both tones are on the 0.5 Hz grid.
        let s = tone_series(4000, 0.0005, &[(1.0, 10.0), (2.0, 60.0)]);
        let full = s.max_abs();
        assert!((full - 3.0).abs() < 1e-9);
        let lp = low_pass(&s, 0.0, 30.0);
        let peak = lp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak - 1.0).abs() < 1e-9, "peak {peak}");
        let lp_all = low_pass(&s, 0.0, 1000.0);
        for (a, b) in lp_all.iter().zip(&s.values) {
            assert!((a - b).abs() < 1e-9);
        }
    }

    /// On the half-shifted grid (anti-periodic window) tones at (k+½)·Δf are separated exactly
    /// too.
    #[test]
    fn low_pass_half_shifted_grid() {
        // Window 2 s: Δf = 0.5 Hz; tones at 10.25 Hz and 60.25 Hz lie on (k+½)·Δf.
        let s = tone_series(4000, 0.0005, &[(1.5, 10.25), (0.5, 60.25)]);
        let lp = low_pass(&s, 0.5, 30.0);
        let peak = lp.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak - 1.5).abs() < 1e-9, "peak {peak}");
    }

    /// A pure tone `A·cos(2πf₁t)` over a window `T_w` has `|X(f₁)| = A·T_w/2` and energy
    /// `∫x² dt = A²·T_w/2`; its band exposure level is `10·log10(A²·T_w/2 / (x_ref²·1 s))` in the
    /// band holding f₁, and no other band has energy.
    #[test]
    fn third_octave_level_of_pure_tone() {
        let window = 20.0;
        let df = 1.0 / window;
        let (a, f1, xref): (f64, f64, f64) = (3.0, 63.0, 1e-6);
        let n = 4000; // up to 200 Hz
        let k1 = (f1 / df).round() as usize;
        let values = (0..n)
            .map(|k| if k == k1 { a * window / 2.0 } else { 0.0 })
            .collect();
        let spec = Spectrum {
            first_hz: 0.0,
            step_hz: df,
            values,
        };
        let bands = third_octave_levels(&spec, xref, f64::INFINITY);
        let expected = 10.0 * (a * a * window / 2.0 / (xref * xref)).log10();
        let band63 = bands.iter().find(|b| b.nominal_hz == 63.0).unwrap();
        assert!(
            (band63.level_db - expected).abs() < 1e-9,
            "{band63:?} vs {expected}"
        );
        for b in bands.iter().filter(|b| b.nominal_hz != 63.0) {
            assert_eq!(b.level_db, f64::NEG_INFINITY, "{b:?}");
        }
        // Bands tile: adjacent edges meet.
        for w in bands.windows(2) {
            assert!((w[0].upper_hz - w[1].lower_hz).abs() < 1e-9);
        }
        assert_eq!(bands[0].nominal_hz, 1.0);
        assert_eq!(bands.last().unwrap().nominal_hz, 160.0);
    }

    /// White spectrum: a band's energy is proportional to its width, so levels rise by
    /// 10·log10(10^(1/10)) = 1 dB per band.
    #[test]
    fn white_spectrum_rises_one_db_per_band() {
        let df = 0.01;
        let spec = Spectrum {
            first_hz: df / 2.0,
            step_hz: df,
            values: vec![1.0; 20000],
        };
        let bands = third_octave_levels(&spec, 1.0, f64::INFINITY);
        for w in bands.windows(2) {
            assert!((w[1].level_db - w[0].level_db - 1.0).abs() < 1e-3, "{w:?}");
        }
        assert_eq!(grid_offset(&spec), 0.5);
    }
}
