//! Rail irregularity as load cases: spectra, their realisations as cell harmonics, and measured
//! profiles.
//!
//! The periodic solver takes an irregularity as a Fourier series over one cell
//! ([`crate::model::Irregularity`]); this module makes such series from the forms engineers
//! check designs against:
//!
//! - [`spectrum`]: shipped one-sided vertical-profile PSDs (US FRA classes 1–6, the German low-
//!   and high-interference spectra) and user tables, with their sources and units;
//! - [`realise`]: seeded realisations of a spectrum in a wavelength band, optionally scaled to a
//!   standard deviation;
//! - [`profile`]: measured longitudinal-level profiles (CSV), one realisation per cell-length
//!   window.
//!
//! It depends only on [`crate::model`] and [`crate::units`]; it reads no files (the caller
//! passes the text) and prints nothing.

pub mod profile;
pub mod realise;
pub mod rng;
pub mod spectrum;

/// The largest irregularity amplitude, standard deviation or (detrended) profile level the
/// model accepts, m; anything above it, or not finite, is an error at validation.
///
/// One metre is not a track-quality limit but a bound of the model: the rail head is about
/// 0.17 m high and a wheel about 0.9 m across, so a vertical deviation of a metre is no longer a
/// rail on its fastenings under a rolling wheel, and the linear wheel/rail contact cannot stand
/// for it. Measured longitudinal level lies two to three orders of magnitude below it (the
/// roughest shipped spectrum, FRA class 1, has σ = 8.5 mm in 3–25 m), so the bound rejects only
/// values in the wrong unit or numbers that overflow the solve, and values between the
/// plausibility range (10 mm, a warning) and it are solved as written.
pub const MAX_AMPLITUDE_M: f64 = 1.0;
