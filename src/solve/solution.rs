//! The solver's results: plain data in SI units, consumed by `metrics` and `report`.
//!
//! Sign conventions: displacements positive **downward**; wheel/rail and fastener forces positive
//! in **compression** (a negative fastener force is uplift); bearing reactions positive when the
//! bearing is compressed. Every force and displacement is the train-induced part: dead load is
//! not included.

use num_complex::Complex64;
use serde::Serialize;

/// A uniformly sampled signal: `values[i]` at `start + i·step`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Abscissa of the first sample (s, or m for position-based series).
    pub start: f64,
    /// Sample step (s or m).
    pub step: f64,
    /// Samples, in SI units of the quantity.
    pub values: Vec<f64>,
}

impl Series {
    /// Largest sample (−∞ for an empty series).
    pub fn max(&self) -> f64 {
        self.values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }
    /// Smallest sample (+∞ for an empty series).
    pub fn min(&self) -> f64 {
        self.values.iter().copied().fold(f64::INFINITY, f64::min)
    }
    /// Largest absolute sample.
    pub fn max_abs(&self) -> f64 {
        self.values.iter().fold(0.0, |m, v| m.max(v.abs()))
    }
    /// Index of the largest sample.
    pub fn argmax(&self) -> usize {
        argext(&self.values, |a, b| a > b)
    }
    /// Index of the smallest sample.
    pub fn argmin(&self) -> usize {
        argext(&self.values, |a, b| a < b)
    }
    /// Abscissa of sample `i`.
    pub fn abscissa(&self, i: usize) -> f64 {
        self.start + i as f64 * self.step
    }
}

fn argext(v: &[f64], better: impl Fn(f64, f64) -> bool) -> usize {
    let mut best = 0;
    for (i, &x) in v.iter().enumerate() {
        if better(x, v[best]) {
            best = i;
        }
    }
    best
}

/// A one-sided spectrum on a uniform frequency grid: `values[i]` at `first_hz + i·step_hz`.
///
/// For the periodic wheel quantities it holds the two-sided harmonic magnitudes `|P_k|` at
/// `k·f₀` (the paper's Figure 6 scale, unit of the quantity). For the passage quantities it holds
/// the Fourier-transform magnitude `|X(f)|` (unit of the quantity × s) on the ω grid.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spectrum {
    /// Frequency of the first value, Hz.
    pub first_hz: f64,
    /// Frequency step, Hz.
    pub step_hz: f64,
    /// Magnitudes.
    pub values: Vec<f64>,
}

impl Spectrum {
    /// Frequency of value `i`, Hz.
    pub fn frequency(&self, i: usize) -> f64 {
        self.first_hz + i as f64 * self.step_hz
    }
}

/// The steady-state results of one wheel over one span period `T = L/c`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WheelResult {
    /// Offset behind the leading wheel, m.
    pub offset: f64,
    /// Static load, N.
    pub static_load: f64,
    /// Wheel/rail force harmonics `P_k`, `k = 0..=K` (`P_0` = static load; `P_{−k} = conj P_k`), N.
    #[serde(skip)]
    pub force_harmonics: Vec<Complex64>,
    /// Two-sided force spectrum `|P_k|` at `k·f₀`, N.
    pub force_spectrum: Spectrum,
    /// Wheel/rail force over one period, time from the instant the leading wheel is at the left
    /// end of a girder, N.
    pub force: Series,
    /// Rail displacement under the wheel over one period, m (downward positive).
    pub rail_displacement: Series,
    /// Girder displacement under the wheel over one period, m (`None` on rigid ground); the
    /// track's own deflection is `rail_displacement − girder_displacement`.
    pub girder_displacement: Option<Series>,
}

impl WheelResult {
    /// Rail displacement relative to the girder under the wheel (the deflection of the track
    /// itself: fastener, slab and support), m; the absolute rail displacement on rigid ground.
    pub fn track_deflection(&self) -> Series {
        match &self.girder_displacement {
            None => self.rail_displacement.clone(),
            Some(g) => Series {
                values: self
                    .rail_displacement
                    .values
                    .iter()
                    .zip(&g.values)
                    .map(|(r, g)| r - g)
                    .collect(),
                ..self.rail_displacement.clone()
            },
        }
    }
}

impl WheelResult {
    /// Position of the wheel in its span (m, `0 ≤ x < L`) at sample `i` of [`Self::force`].
    pub fn position_in_span(&self, i: usize, speed: f64, span: f64) -> f64 {
        (self.offset + speed * self.force.abscissa(i)).rem_euclid(span)
    }
}

/// Envelope of one fastener's force over the whole train passage (merged two-rail model).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FastenerEnvelope {
    /// Position in the cell, m.
    pub position: f64,
    /// Largest compression, N (≥ 0 unless the fastener only lifts).
    pub max_compression: f64,
    /// Time of the largest compression, s.
    pub time_of_max_compression: f64,
    /// Largest uplift as a positive number, N (0 if the fastener is never in tension).
    pub max_uplift: f64,
    /// Time of the largest uplift, s.
    pub time_of_max_uplift: f64,
}

/// A time history over the passage window together with its spectrum.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Signal {
    /// Time history, SI.
    pub history: Series,
    /// Fourier-transform magnitude `|X(f)|` on the ω grid, SI × s.
    pub spectrum: Spectrum,
}

/// Results over the whole train passage (time window `n_B·T` centred on the passage of the
/// train over cell 0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PassageResult {
    /// Index of the observed fastener in the cell.
    pub observed_fastener: usize,
    /// Position of the observed fastener in the cell, m.
    pub observed_fastener_position: f64,
    /// Force of the observed fastener (two-rail model), N.
    pub fastener_force: Signal,
    /// Envelope of every fastener of the cell.
    pub fastener_envelopes: Vec<FastenerEnvelope>,
    /// Slab displacement under the observed fastener, m (`None` without a slab layer).
    pub slab_displacement: Option<Signal>,
    /// Largest absolute slab displacement under any fastener of the cell, m.
    pub slab_displacement_envelope: Option<f64>,
    /// Girder mid-span displacement, m (`None` on rigid ground).
    pub girder_displacement: Option<Signal>,
    /// Girder mid-span acceleration, m/s².
    pub girder_acceleration: Option<Signal>,
    /// Left bearing reaction, N.
    pub bearing_left: Option<Signal>,
    /// Right bearing reaction, N.
    pub bearing_right: Option<Signal>,
}

/// Settings the solver used, for reports and reproducibility.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolveInfo {
    /// Ring size `n_B`: the largest ring of the graded grid (the ring of its lowest band).
    pub ring_spans: usize,
    /// Why that ring size, and the rings of the higher bands with where they start (for example
    /// "girder first mode 3.65 Hz, loss factor 0.050: 60 dB decay in 12.06 s after the passage of
    /// 2.60 s; 6 spans above 9.59 Hz (girder mode 2 …); 5 spans above 31.48 Hz (ring length at
    /// least the span and the train plus 30 m)").
    pub ring_reason: String,
    /// Highest harmonic index `K`.
    pub harmonics: usize,
    /// Span passing frequency `f₀ = c/L`, Hz.
    pub span_frequency: f64,
    /// Wavenumber cut-off `β_max`, rad/m.
    pub wavenumber_cutoff: f64,
    /// Number of ω grid points evaluated (ω > 0 half).
    pub frequency_points: usize,
    /// Iterations of the wheel-force solve.
    pub iterations: usize,
    /// Final relative residual of the wheel-force solve.
    pub residual: f64,
    /// Damping model name.
    pub damping: String,
}

/// Everything one solve produces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// Design name.
    pub design: String,
    /// Speed, m/s.
    pub speed: f64,
    /// Cell length, m.
    pub span: f64,
    /// Per wheel, leading first.
    pub wheels: Vec<WheelResult>,
    /// Passage results.
    pub passage: PassageResult,
    /// Settings used.
    pub info: SolveInfo,
    /// Every car of a sprung train (empty for unsprung wheels).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub cars: Vec<CarResult>,
}

/// One observed point of a car body over one span period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CarPointResult {
    /// Where: `centre`, `over leading bogie`, `over trailing bogie`.
    pub point: &'static str,
    /// Position from the car centre, m (positive towards the front).
    pub position: f64,
    /// Vertical acceleration harmonics `a_k`, `k = 0..=K` (`a(t) = Σ_{|k|≤K} a_k e^{ikΩ₀t}`,
    /// `a_{−k} = conj a_k`; the cosine amplitude at `k·f₀` is `2|a_k|`), m/s².
    #[serde(skip)]
    pub harmonics: Vec<Complex64>,
    /// Two-sided spectrum `|a_k|` at `k·f₀`, m/s².
    pub spectrum: Spectrum,
    /// Vertical acceleration over one period (downward positive), time as for the wheels, m/s².
    pub acceleration: Series,
}

/// The steady-state response of one car of a sprung train over one span period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CarResult {
    /// Car number, 0 for the leading car.
    pub index: usize,
    /// Offset of the car centre behind the leading wheel, m.
    pub centre_offset: f64,
    /// Car-body acceleration at the centre and above the leading and trailing bogie.
    pub body: Vec<CarPointResult>,
    /// Bounce acceleration of the leading and trailing bogie, m/s².
    pub bogie_acceleration: Vec<Series>,
    /// Secondary suspension force of the leading and trailing bogie (static included,
    /// compression positive), N.
    pub secondary_force: Vec<Series>,
    /// Primary suspension force of the four wheelsets, leading first (static included,
    /// compression positive), N.
    pub primary_force: Vec<Series>,
}
