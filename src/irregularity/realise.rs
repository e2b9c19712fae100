//! Realisations of a spectrum as cell harmonics.
//!
//! The periodic solver represents an irregularity as a Fourier series over one cell of length
//! `L`: `z(x) = Σ_m A_m·cos(2πm·x/L + φ_m)` with whole orders `m = L/λ` (see
//! [`crate::model::Harmonic`]). A realisation of a one-sided PSD `S(Ω)` (m²/(rad/m)) in a
//! wavelength band keeps every order whose wavelength `L/m` lies in the band and gives it
//!
//! - the **exact amplitude** `A_m = √(2·S(Ω_m)·ΔΩ)`, `Ω_m = 2πm/L`, `ΔΩ = 2π/L`, so that the
//!   profile's variance over the cell is exactly `Σ A_m²/2 = Σ S(Ω_m)·ΔΩ`, the midpoint-rule
//!   value of `∫ S dΩ` over the wavenumbers the orders cover (each order stands for
//!   `Ω_m ± ΔΩ/2`). Every realisation has the same amplitudes and therefore the same standard
//!   deviation; only the phases differ. (Drawing the amplitudes too — Rayleigh, for a Gaussian
//!   process — would add realisation-to-realisation scatter of the variance itself, which on a
//!   34.8 m span with a handful of orders per band would dominate the spread of the results;
//!   the exact amplitude keeps the spectrum and lets the phases carry the randomness.)
//! - a **phase** `φ_m` uniform in `[0, 2π)`, drawn with SplitMix64 keyed by `(seed, r, m)` for
//!   realisation `r` (see [`super::rng`]): the same seed gives the same bits on every machine
//!   and thread count, and the phase of an order does not depend on the band or on how many
//!   realisations were asked for.
//!
//! Optionally the spectrum is scaled so that the standard deviation of the orders in a
//! wavelength band (for example EN 13848's D1, 3–25 m) equals a target.
//!
//! A wavelength longer than the cell cannot be represented by the periodic method: a band that
//! reaches past `L` is rejected ([`RealiseError::BandPastCell`]), and so is a band that holds no
//! whole order.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use super::rng::keyed_uniform;
use super::spectrum::Spectrum;
use crate::model::{Harmonic, Irregularity};

/// Relative tolerance on band edges: a wavelength `L/m` within it of an edge is inside.
const EDGE_TOLERANCE: f64 = 1e-9;

/// Most orders one realisation may hold (a bound on memory; the solver's frequency cut-off is
/// far lower in practice).
pub const MAX_ORDERS: usize = 100_000;

/// A wavelength band, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Shortest wavelength, m.
    pub shortest: f64,
    /// Longest wavelength, m.
    pub longest: f64,
}

/// Scaling of a spectrum to a standard deviation in a band.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetStd {
    /// The standard deviation, m.
    pub std: f64,
    /// The band it is measured in.
    pub band: Band,
}

/// Everything that defines a set of realisations of a spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumCase {
    /// The PSD.
    pub spectrum: Spectrum,
    /// The wavelengths to realise.
    pub band: Band,
    /// How many realisations.
    pub realisations: usize,
    /// The seed of the phases.
    pub seed: u64,
    /// Optional scaling.
    pub target_std: Option<TargetStd>,
}

/// Why a spectrum cannot be realised on a cell.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RealiseError {
    /// The band reaches past the cell.
    #[error(
        "the band reaches {longest} m, past the cell of {cell} m: the longest admissible wavelength is {cell} m"
    )]
    BandPastCell {
        /// The band's longest wavelength, m.
        longest: f64,
        /// The cell length, the longest admissible wavelength, m.
        cell: f64,
    },
    /// No whole number of wavelengths per cell lies in the band.
    #[error("no wavelength L/m of the {cell} m cell lies in the band")]
    NoOrder {
        /// The cell length, m.
        cell: f64,
        /// The band.
        band: Band,
    },
    /// The band asks for more orders than [`MAX_ORDERS`].
    #[error("the band holds {orders} orders, more than {MAX_ORDERS}")]
    TooManyOrders {
        /// Orders the band holds.
        orders: usize,
    },
    /// The scaling band holds none of the realised orders.
    #[error("the standard-deviation band holds none of the realised orders")]
    StdBandEmpty,
    /// The spectrum is zero in the scaling band, or so small that its variance underflows
    /// (is not a normal double), so no factor scales it to the target.
    #[error(
        "the spectrum's variance in the standard-deviation band is {variance} m², zero or underflowing"
    )]
    StdBandZero {
        /// The variance of the realised orders in the band, m².
        variance: f64,
    },
    /// An order's amplitude (after any scaling) is above [`super::MAX_AMPLITUDE_M`] or not
    /// finite: the largest such one.
    #[error(
        "order {order} has an amplitude of {amplitude} m, more than {} m",
        super::MAX_AMPLITUDE_M
    )]
    AmplitudeTooLarge {
        /// The order.
        order: u32,
        /// Its amplitude, m (not finite when the PSD overflows).
        amplitude: f64,
    },
    /// The realised wavenumbers reach outside a user table.
    #[error(
        "the band needs the PSD from {need_lo} to {need_hi} rad/m; the table covers {have_lo} to {have_hi} rad/m"
    )]
    OutsideTable {
        /// Lowest wavenumber needed, rad/m.
        need_lo: f64,
        /// Highest wavenumber needed, rad/m.
        need_hi: f64,
        /// Table start, rad/m.
        have_lo: f64,
        /// Table end, rad/m.
        have_hi: f64,
    },
}

/// The orders `m` (wavelengths `L/m`) of a cell of length `cell` that lie in `band`.
pub fn orders(cell: f64, band: Band) -> Result<RangeInclusive<u32>, RealiseError> {
    if band.longest > cell * (1.0 + EDGE_TOLERANCE) {
        return Err(RealiseError::BandPastCell {
            longest: band.longest,
            cell,
        });
    }
    let lo = (cell / band.longest * (1.0 - EDGE_TOLERANCE))
        .ceil()
        .max(1.0);
    let hi = (cell / band.shortest * (1.0 + EDGE_TOLERANCE)).floor();
    if hi < lo {
        return Err(RealiseError::NoOrder { cell, band });
    }
    let count = hi - lo + 1.0;
    if count > MAX_ORDERS as f64 || hi > u32::MAX as f64 {
        return Err(RealiseError::TooManyOrders {
            orders: count.min(usize::MAX as f64) as usize,
        });
    }
    Ok(lo as u32..=hi as u32)
}

/// The highest order the solver admits on a cell: `c·m/L ≤ f_max` (the wheel/rail force
/// harmonics reach `solver.max-frequency`; a higher order is an error, not a silent cut).
pub fn max_order(cell: f64, speed: f64, max_frequency: f64) -> u64 {
    (max_frequency * cell / speed * (1.0 + EDGE_TOLERANCE)).floor() as u64
}

/// The shortest wavelength the solver admits at this speed, `c/f_max`, m.
pub fn shortest_admissible(speed: f64, max_frequency: f64) -> f64 {
    speed / max_frequency
}

/// The exact amplitude of order `m` on a cell of length `cell`: `√(2·S(2πm/L)·2π/L)`, m.
pub fn amplitude(spectrum: &Spectrum, cell: f64, m: u32) -> f64 {
    let dk = 2.0 * PI / cell;
    (2.0 * spectrum.psd(m as f64 * dk) * dk).sqrt()
}

/// The phase of order `m` in realisation `r`, rad, uniform in `[0, 2π)`.
pub fn phase(seed: u64, r: usize, m: u32) -> f64 {
    2.0 * PI * keyed_uniform(seed, r as u64, u64::from(m))
}

/// The standard deviation of a set of harmonics (its RMS over the cell), m.
pub fn harmonics_std(harmonics: &[Harmonic]) -> f64 {
    (harmonics
        .iter()
        .map(|h| 0.5 * h.amplitude.powi(2))
        .sum::<f64>())
    .sqrt()
}

/// The realisations of `case` on a cell of length `cell`, m.
pub fn realise(case: &SpectrumCase, cell: f64) -> Result<Vec<Irregularity>, RealiseError> {
    let range = orders(cell, case.band)?;
    let dk = 2.0 * PI / cell;
    if let Some((have_lo, have_hi)) = case.spectrum.table_range() {
        let (need_lo, need_hi) = (*range.start() as f64 * dk, *range.end() as f64 * dk);
        // Tables are written to a few digits: an end within a relative 1e-6 covers the order.
        let tol = 1e-6;
        if need_lo < have_lo * (1.0 - tol) || need_hi > have_hi * (1.0 + tol) {
            return Err(RealiseError::OutsideTable {
                need_lo,
                need_hi,
                have_lo,
                have_hi,
            });
        }
    }
    let mut amplitudes: Vec<(u32, f64)> = range
        .map(|m| (m, amplitude(&case.spectrum, cell, m)))
        .collect();
    if let Some(t) = case.target_std {
        let in_band = |m: u32| {
            let l = cell / m as f64;
            l >= t.band.shortest * (1.0 - EDGE_TOLERANCE)
                && l <= t.band.longest * (1.0 + EDGE_TOLERANCE)
        };
        if !amplitudes.iter().any(|(m, _)| in_band(*m)) {
            return Err(RealiseError::StdBandEmpty);
        }
        let var: f64 = amplitudes
            .iter()
            .filter(|(m, _)| in_band(*m))
            .map(|(_, a)| 0.5 * a * a)
            .sum();
        if var.is_finite() {
            if !var.is_normal() {
                return Err(RealiseError::StdBandZero { variance: var });
            }
            let scale = t.std / var.sqrt();
            for (_, a) in &mut amplitudes {
                *a *= scale;
            }
        }
    }
    // The largest amplitude, a NaN or infinity first.
    let worst = amplitudes
        .iter()
        .copied()
        .find(|(_, a)| a.is_nan())
        .or_else(|| {
            amplitudes
                .iter()
                .copied()
                .max_by(|x, y| x.1.total_cmp(&y.1))
        });
    if let Some((order, amplitude)) =
        worst.filter(|(_, a)| a.is_nan() || *a > super::MAX_AMPLITUDE_M)
    {
        return Err(RealiseError::AmplitudeTooLarge { order, amplitude });
    }
    Ok((0..case.realisations)
        .map(|r| Irregularity {
            harmonics: amplitudes
                .iter()
                .map(|&(m, a)| Harmonic {
                    order: m,
                    amplitude: a,
                    phase: phase(case.seed, r, m),
                })
                .collect(),
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn german(band: Band, n: usize, seed: u64) -> SpectrumCase {
        SpectrumCase {
            spectrum: Spectrum::by_name("german-low").unwrap(),
            band,
            realisations: n,
            seed,
            target_std: None,
        }
    }

    const D1: Band = Band {
        shortest: 3.0,
        longest: 25.0,
    };

    #[test]
    fn orders_of_a_span() {
        // 34.8 m: 25 m → 1.392 → from 2; 3 m → 11.6 → to 11.
        assert_eq!(orders(34.8, D1).unwrap(), 2..=11);
        // Exact edges are inside: L/2 = 17.4 and L/4 = 8.7.
        let b = Band {
            shortest: 8.7,
            longest: 17.4,
        };
        assert_eq!(orders(34.8, b).unwrap(), 2..=4);
        let past = Band {
            shortest: 1.0,
            longest: 40.0,
        };
        assert_eq!(
            orders(34.8, past),
            Err(RealiseError::BandPastCell {
                longest: 40.0,
                cell: 34.8
            })
        );
        let gap = Band {
            shortest: 20.0,
            longest: 30.0,
        };
        assert!(matches!(
            orders(34.8, gap),
            Err(RealiseError::NoOrder { .. })
        ));
        // The solver's limit: at 120 km/h and 200 Hz, c/f = 0.1667 m, m ≤ 208.
        assert_eq!(max_order(34.8, 120.0 / 3.6, 200.0), 208);
    }

    /// Amplitudes are exactly √(2SΔΩ): the realisation's variance is the midpoint sum of S.
    #[test]
    fn exact_amplitudes() {
        let case = german(D1, 3, 1);
        let rs = realise(&case, 34.8).unwrap();
        let dk = 2.0 * PI / 34.8;
        for r in &rs {
            let mid: f64 = (2..=11)
                .map(|m| case.spectrum.psd(m as f64 * dk) * dk)
                .sum();
            assert!((harmonics_std(&r.harmonics).powi(2) / mid - 1.0).abs() < 1e-12);
        }
        // Same amplitudes, different phases.
        assert_eq!(rs[0].harmonics[3].amplitude, rs[2].harmonics[3].amplitude);
        assert_ne!(rs[0].harmonics[3].phase, rs[2].harmonics[3].phase);
    }

    /// Same seed, same bits; another seed, other phases; a realisation does not depend on how
    /// many were asked for, and an order's phase not on the band.
    #[test]
    fn determinism() {
        let a = realise(&german(D1, 4, 11), 34.8).unwrap();
        let b = realise(&german(D1, 4, 11), 34.8).unwrap();
        for (x, y) in a.iter().zip(&b) {
            for (h, g) in x.harmonics.iter().zip(&y.harmonics) {
                assert_eq!(h.phase.to_bits(), g.phase.to_bits());
                assert_eq!(h.amplitude.to_bits(), g.amplitude.to_bits());
            }
        }
        let c = realise(&german(D1, 4, 12), 34.8).unwrap();
        assert!(
            a[0].harmonics
                .iter()
                .zip(&c[0].harmonics)
                .all(|(h, g)| h.phase != g.phase)
        );
        let fewer = realise(&german(D1, 2, 11), 34.8).unwrap();
        assert_eq!(fewer[1], a[1]);
        let wider = Band {
            shortest: 1.0,
            longest: 30.0,
        };
        let w = realise(&german(wider, 1, 11), 34.8).unwrap();
        let same = w[0].harmonics.iter().find(|h| h.order == 5).unwrap();
        assert_eq!(same.phase, a[0].harmonics[3].phase);
    }

    /// Scaling to σ = 1 mm in D1 gives every realisation exactly that σ in D1, and scales the
    /// orders outside D1 by the same factor.
    #[test]
    fn target_std() {
        let wide = Band {
            shortest: 1.0,
            longest: 30.0,
        };
        let mut case = german(wide, 2, 3);
        let plain = realise(&case, 34.8).unwrap();
        case.target_std = Some(TargetStd {
            std: 1e-3,
            band: D1,
        });
        let scaled = realise(&case, 34.8).unwrap();
        for r in &scaled {
            let d1: Vec<Harmonic> = r
                .harmonics
                .iter()
                .filter(|h| (2..=11).contains(&h.order))
                .copied()
                .collect();
            assert!((harmonics_std(&d1) - 1e-3).abs() < 1e-15);
        }
        let f = scaled[0].harmonics[0].amplitude / plain[0].harmonics[0].amplitude;
        let g = scaled[0].harmonics[30].amplitude / plain[0].harmonics[30].amplitude;
        assert!((f / g - 1.0).abs() < 1e-12);
        case.target_std = Some(TargetStd {
            std: 1e-3,
            band: Band {
                shortest: 0.2,
                longest: 0.5,
            },
        });
        assert_eq!(realise(&case, 34.8), Err(RealiseError::StdBandEmpty));
    }

    fn flat(psd: f64) -> Spectrum {
        Spectrum::Table(super::super::spectrum::Table::new(&[(0.1, psd), (10.0, psd)]).unwrap())
    }

    /// A spectrum whose variance in the std-band underflows is named as such, not as a band
    /// that holds no order.
    #[test]
    fn std_band_underflow() {
        let mut case = german(D1, 1, 3);
        case.spectrum = flat(5e-324);
        case.target_std = Some(TargetStd {
            std: 1e-3,
            band: D1,
        });
        assert!(matches!(
            realise(&case, 34.8),
            Err(RealiseError::StdBandZero { variance }) if variance == 0.0
        ));
    }

    /// An amplitude above a metre, or an infinite one, is refused at the largest order
    /// concerned.
    #[test]
    fn amplitude_bound() {
        let mut case = german(D1, 1, 3);
        case.spectrum = flat(1e308);
        assert!(matches!(
            realise(&case, 34.8),
            Err(RealiseError::AmplitudeTooLarge { amplitude, .. }) if amplitude.is_infinite()
        ));
        // 1 m²/(rad/m) at ΔΩ = 0.18 rad/m: amplitudes of 0.6 m pass; ×4 (1.2 m) do not.
        case.spectrum = flat(1.0);
        assert!(realise(&case, 34.8).is_ok());
        case.spectrum = flat(4.0);
        assert!(matches!(
            realise(&case, 34.8),
            Err(RealiseError::AmplitudeTooLarge { amplitude, .. }) if amplitude > 1.0
        ));
        // Scaled: σ = 0.5 m in 1–1.2 m, where the spectrum is far below its long wavelengths.
        let mut case = german(
            Band {
                shortest: 1.0,
                longest: 30.0,
            },
            1,
            3,
        );
        case.target_std = Some(TargetStd {
            std: 0.5,
            band: Band {
                shortest: 1.0,
                longest: 1.2,
            },
        });
        assert!(matches!(
            realise(&case, 34.8),
            Err(RealiseError::AmplitudeTooLarge { .. })
        ));
    }
}
