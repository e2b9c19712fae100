//! The graded ω grid (method.md §3, "Ring size"): one ring size per frequency band.
//!
//! The midpoint grid `ω = (μ + ½)·Ω₀/n` is the response of a ring of `n` spans, so its error is
//! the influence of the train's image `n` spans away. What sets the ring is the slowest decay of
//! the response, and that decay depends on the frequency: a lightly damped girder mode rings for
//! `60 dB / (η·ω_m/2)`, while everything well above it decays within the passage of the train.
//! The grid therefore uses the ring a mode needs only below that mode (with a margin), and the
//! ring of the train alone above it. The bands overlap by a smooth ramp: band `b` integrates
//! `ψ_b(ω)·f(ω)` with `Σ_b ψ_b = 1` and every `ψ_b` infinitely differentiable, so each band's
//! midpoint sum keeps the accuracy of a periodic integrand at its own ring (no end correction),
//! and the bands' histories are each exact on their own window, which the passage overlays.
//!
//! Everything here is in `f64` without allocation proportional to the grid, so the cost model
//! can plan absurd inputs before anything is allocated.

use std::f64::consts::{LN_10, PI};

use super::damping::{DampingLaw, Part};
use crate::model::Design;

/// Decay the ring must cover, dB.
pub(crate) const RING_DECAY_DB: f64 = 60.0;
/// Free length added to the span and the train length in the automatic ring: the window of the
/// base band holds the span's loaded time with 15 m to spare at each end, within which the
/// track's response above the slow modes has decayed (method.md §3, "Ring size").
pub(crate) const RING_MARGIN_M: f64 = 30.0;
/// Smallest automatic ring.
pub(crate) const RING_MIN: usize = 4;
/// Bending modes of the girder considered for the ring.
const GIRDER_MODES: u32 = 4;
/// A mode's fine band reaches this multiple of its estimated frequency (the estimates are for
/// the girder simply supported on its bearing span and the slab rigid on its supports; the
/// coupled track moves them, and the slab's pitch lies within `√3` of its bounce).
const TOP_FACTOR: f64 = 2.0;
/// Width of the ramps between bands, and the margin above `TOP_FACTOR·ω_m`, in steps of the
/// coarsest band: a ramp sampled by 12 points of the coarse grid leaves a midpoint-rule error
/// of about `e^{−√(2·12·2π)}` ≈ 5·10⁻⁶ of the band's share.
const RAMP_STEPS: f64 = 12.0;

/// A lower-structure mode whose decay can set the ring.
#[derive(Debug, Clone)]
pub(crate) struct SlowMode {
    /// Time for [`RING_DECAY_DB`] of decay, s.
    pub(crate) t60: f64,
    pub(crate) name: String,
    /// Frequency, Hz.
    pub(crate) f: f64,
    /// Effective loss factor at that frequency.
    pub(crate) eta: f64,
}

/// The girder's first bending modes (simply supported on the bearing span, `f_m = m²·f₁`) and
/// the slab's bounce, with their decay times.
pub(crate) fn slow_modes(design: &Design, law: &DampingLaw) -> Vec<SlowMode> {
    let mut modes = Vec::new();
    let mut consider = |f: f64, eta: f64, part: Part, name: String| {
        let w = 2.0 * PI * f;
        let eta_eff = law.effective_loss(eta, part, w).max(1e-6);
        let t60 = (RING_DECAY_DB / 20.0 * LN_10) / (0.5 * eta_eff * w);
        if t60.is_finite() && f.is_finite() && f > 0.0 {
            modes.push(SlowMode {
                t60,
                name,
                f,
                eta: eta_eff,
            });
        }
    };
    if let (Some(g), Some(f1)) = (design.effective_girder(), design.girder_first_mode()) {
        for m in 1..=GIRDER_MODES {
            let name = if m == 1 {
                "girder first mode".to_string()
            } else {
                format!("girder mode {m}")
            };
            consider(
                f1 * f64::from(m * m),
                g.beam.loss_factor,
                Part::Girder,
                name,
            );
        }
    }
    if let (Some(sp), Some(f)) = (design.support, design.slab_bounce_frequency()) {
        consider(f, sp.loss_factor, Part::Support, "slab bounce".to_string());
    }
    modes
}

/// The slowest decaying mode, if any.
pub(crate) fn slowest_mode(design: &Design, law: &DampingLaw) -> Option<SlowMode> {
    slow_modes(design, law)
        .into_iter()
        .max_by(|a, b| a.t60.total_cmp(&b.t60))
}

/// Length of the train from its first to its last wheel, m.
pub(crate) fn train_length(design: &Design) -> f64 {
    -design
        .train
        .wheels
        .iter()
        .map(|w| w.offset)
        .fold(0.0, f64::min)
}

/// Clamps a count to a finite, non-negative number (`NaN` counts as 0, as `as usize` does).
fn count(x: f64) -> f64 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, f64::MAX)
    }
}

/// The top of the loads' convected band, `K·Ω₀ + c·β_max`: the highest frequency at which a
/// harmonic `|k| ≤ K` with a wavenumber `|β| ≤ β_max` moves. The passage histories are sampled
/// for it ([`samples_per_span`]).
pub(crate) fn convected_top(k_max: f64, omega0: f64, c: f64, beta_max: f64) -> f64 {
    k_max * omega0 + c * beta_max
}

/// The top of the ω grid (method.md §3, "The grid's top"): `max(K·Ω₀ + ½·c·β_max, M·Ω₀ + c·β_max)`
/// with `M` the highest irregularity order (0 for none). The static loads and every harmonic up
/// to `M` keep their whole convected band; only harmonics above `M` (excited through the
/// coupling alone, and weakest where they lose wavenumbers) keep fewer positive wavenumbers the
/// nearer they are to `K`, down to `β_max/2` at `K`.
pub(crate) fn grid_top(k_max: f64, max_order: f64, omega0: f64, c: f64, beta_max: f64) -> f64 {
    let part = TOP_PART;
    #[cfg(test)]
    let part = TEST_TOP_PART.with(|p| p.get()).unwrap_or(part);
    (k_max * omega0 + part * c * beta_max).max(max_order * omega0 + c * beta_max)
}

/// The part of the convected band `c·β_max` above `K·Ω₀` that the grid keeps ([`grid_top`]).
const TOP_PART: f64 = 0.5;

#[cfg(test)]
thread_local! {
    /// Tests only: another [`TOP_PART`] for solves on this thread (`solve::tests`).
    pub(crate) static TEST_TOP_PART: std::cell::Cell<Option<f64>> = const { std::cell::Cell::new(None) };
}

/// Passage history samples per span period `L/c`: at least eight per period of the convected
/// band's top `ω_c` ([`convected_top`]), rounded up
/// to a number `2^a·3^b` with `a ≥ 4` (so that the FFTs of `ring·q` samples stay fast, every band's
/// window is a whole number of samples from the whole window's start, and a low band can be
/// computed every 2, 4, 8 or 16 samples). Eight rather
/// than the Nyquist two keeps the sampled peaks of the histories within 0.1 % of the true ones:
/// at about seven a period of `ω_c` the sampled minimum bearing reaction of DBB moved by 0.28 %
/// with the sampling phase. (The grid stops below `ω_c`, but the peaks of the acceleration
/// histories still need the rate: at eight a period of the grid's top the girder acceleration
/// peaks of DBB at 80 and 160 km/h moved by 0.1 %.)
pub(crate) fn samples_per_span(omega0: f64, omega_c: f64) -> f64 {
    let want = (8.0 * omega_c / omega0).ceil().max(2.0);
    if !(want.is_finite() && want < 2f64.powi(60)) {
        return f64::MAX;
    }
    let want = want as u64;
    let mut best = u64::MAX;
    let mut p3 = 1u64;
    while p3 <= want {
        // The smallest 2^a·3^b ≥ want, a ≥ 4, with this power of three.
        let mut v = 16 * p3;
        while v < want {
            v *= 2;
        }
        best = best.min(v);
        p3 *= 3;
    }
    best as f64
}

/// One band of the grid: ring `ring` on the support `(lo, hi)` of its weight `ψ`.
#[derive(Debug, Clone)]
pub(crate) struct Band {
    /// Ring size (an integer, in `f64`).
    pub(crate) ring: f64,
    /// Support of the band's weight, rad/s (`hi` is infinite for the last band).
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    /// Why this band has its ring.
    pub(crate) reason: String,
}

/// The bands of the grid, ascending in ω with descending rings; the last is the base ring.
#[derive(Debug, Clone)]
pub(crate) struct Plan {
    pub(crate) bands: Vec<Band>,
    /// `ψ_b` falls from 1 to 0 over `[top_b, top_b + ramp]`.
    tops: Vec<f64>,
    ramp: f64,
    /// The ring by train length alone (with the minimum).
    pub(crate) ring_by_len: f64,
}

/// `1` for `u ≥ 1`, `0` for `u ≤ 0`, infinitely differentiable in between.
fn smooth_step(u: f64) -> f64 {
    if u <= 0.0 {
        0.0
    } else if u >= 1.0 {
        1.0
    } else {
        let a = (-1.0 / u).exp();
        let b = (-1.0 / (1.0 - u)).exp();
        a / (a + b)
    }
}

impl Plan {
    /// Plans the bands for a span-passing frequency `omega0` (rad/s).
    pub(crate) fn new(design: &Design, law: &DampingLaw, omega0: f64) -> Plan {
        let span = design.span;
        let period = span / design.train.speed;
        let len = train_length(design);
        let by_len = count(((span + len + RING_MARGIN_M) / span).ceil());
        let ring_min = RING_MIN as f64;
        let ring_by_len = by_len.max(ring_min);
        if let Some(n) = design.solver.ring_spans {
            return Plan {
                bands: vec![Band {
                    ring: n as f64,
                    lo: 0.0,
                    hi: f64::INFINITY,
                    reason: "set in the design file".to_string(),
                }],
                tops: Vec::new(),
                ramp: 0.0,
                ring_by_len,
            };
        }
        let base_reason = if by_len >= ring_min {
            format!("ring length at least the span and the train plus {RING_MARGIN_M:.0} m")
        } else {
            "minimum ring size".to_string()
        };
        let base = ring_by_len;
        let step = omega0 / base;
        let ramp = RAMP_STEPS * step;
        // (top, ring, reason) of every mode that needs more than the base ring.
        let mut needs: Vec<(f64, f64, String)> = slow_modes(design, law)
            .into_iter()
            .filter_map(|m| {
                // The mode is excited while the train passes and must have decayed before the
                // train's image arrives: the ring period covers the passage and the decay.
                // `+ 0.0`: one wheel has a train length of -0.0, which would print as "-0.00 s".
                let passage = len / design.train.speed + 0.0;
                let ring = count(((m.t60 + passage) / period).ceil());
                (ring > base).then(|| {
                    let top = TOP_FACTOR * 2.0 * PI * m.f + ramp;
                    let reason = format!(
                        "{} {:.2} Hz, loss factor {:.3}: {RING_DECAY_DB:.0} dB decay in {:.2} s \
                         after the passage of {:.2} s",
                        m.name, m.f, m.eta, m.t60, passage
                    );
                    (top, ring, reason)
                })
            })
            .collect();
        // The ring each frequency needs is the largest ring of the modes whose top lies above
        // it: a staircase falling with ω. Walk the tops downwards, keeping each new maximum.
        needs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut steps: Vec<(f64, f64, String)> = Vec::new();
        for (top, ring, reason) in needs {
            if steps.last().is_none_or(|s| ring > s.1) {
                steps.push((top, ring, reason));
            }
        }
        steps.reverse();
        let tops: Vec<f64> = steps.iter().map(|s| s.0).collect();
        let mut bands = Vec::with_capacity(steps.len() + 1);
        let mut lo = 0.0;
        for (top, ring, reason) in steps {
            bands.push(Band {
                ring,
                lo,
                hi: top + ramp,
                reason,
            });
            lo = top;
        }
        bands.push(Band {
            ring: base,
            lo,
            hi: f64::INFINITY,
            reason: base_reason,
        });
        Plan {
            bands,
            tops,
            ramp,
            ring_by_len,
        }
    }

    /// The largest ring (the first band's): the passage window and the spectra's step.
    pub(crate) fn ring_max(&self) -> f64 {
        self.bands.iter().map(|b| b.ring).fold(0.0, f64::max)
    }

    /// `H(ω; a)`: 1 up to `a`, 0 from `a + ramp`.
    fn below(&self, omega: f64, a: f64) -> f64 {
        smooth_step(1.0 - (omega - a) / self.ramp)
    }

    /// The weight `ψ_b(ω)` of band `b` (the weights of all bands sum to 1).
    pub(crate) fn psi(&self, b: usize, omega: f64) -> f64 {
        let upper = self.tops.get(b).map_or(1.0, |&t| self.below(omega, t));
        let lower = match b {
            0 => 0.0,
            _ => self.below(omega, self.tops[b - 1]),
        };
        (upper - lower).max(0.0)
    }

    /// The grid indices `μ` of band `b` (`ω_μ = (μ + ½)·Ω₀/ring` in `(lo, min(hi, ω_max)]`),
    /// as the first index and the count, in `f64`.
    pub(crate) fn indices(&self, b: usize, omega0: f64, omega_max: f64) -> (f64, f64) {
        let band = &self.bands[b];
        let d = omega0 / band.ring;
        let first = if band.lo > 0.0 {
            count((band.lo / d - 0.5).floor() + 1.0)
        } else {
            0.0
        };
        let last = (band.hi.min(omega_max) / d - 0.5).floor();
        (first, count(last - first + 1.0))
    }

    /// The number of grid points over all bands, in `f64`.
    pub(crate) fn points(&self, omega0: f64, omega_max: f64) -> f64 {
        (0..self.bands.len())
            .map(|b| self.indices(b, omega0, omega_max).1)
            .sum()
    }

    /// The ring's reason for the report: the first band's, and the others' with their ranges.
    pub(crate) fn reason(&self) -> String {
        let mut out = self.bands[0].reason.clone();
        for w in self.bands.windows(2) {
            out.push_str(&format!(
                "; {} spans above {:.2} Hz ({})",
                w[1].ring,
                w[1].lo / (2.0 * PI),
                w[1].reason
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_per_span_are_even_smooth_and_enough() {
        for ratio in [1.0, 3.0, 47.3, 389.2, 806.0, 1433.0, 1e5] {
            let q = samples_per_span(1.0, ratio);
            let mut r = q as u64;
            assert_eq!(r % 16, 0, "{q}");
            while r.is_multiple_of(2) {
                r /= 2;
            }
            while r.is_multiple_of(3) {
                r /= 3;
            }
            assert_eq!(r, 1, "{q} is 2^a·3^b");
            assert!(
                q >= 8.0 * ratio && q < 8.0 * ratio * 1.5 + 16.0,
                "{ratio}: {q}"
            );
        }
        assert_eq!(samples_per_span(1.0, f64::INFINITY), f64::MAX);
    }

    #[test]
    fn the_weights_are_a_smooth_partition_of_unity() {
        let plan = Plan {
            bands: vec![
                Band {
                    ring: 40.0,
                    lo: 0.0,
                    hi: 12.0,
                    reason: String::new(),
                },
                Band {
                    ring: 12.0,
                    lo: 10.0,
                    hi: 32.0,
                    reason: String::new(),
                },
                Band {
                    ring: 6.0,
                    lo: 30.0,
                    hi: f64::INFINITY,
                    reason: String::new(),
                },
            ],
            tops: vec![10.0, 30.0],
            ramp: 2.0,
            ring_by_len: 6.0,
        };
        for i in 0..4000 {
            let w = i as f64 * 0.01;
            let sum: f64 = (0..3).map(|b| plan.psi(b, w)).sum();
            assert!((sum - 1.0).abs() < 1e-15, "ω = {w}: Σψ = {sum}");
            for (b, band) in plan.bands.iter().enumerate() {
                let p = plan.psi(b, w);
                assert!((0.0..=1.0).contains(&p));
                if w <= band.lo || w >= band.hi {
                    assert!(p == 0.0 || (b == 0 && w <= band.lo), "band {b} at {w}: {p}");
                }
            }
        }
        // Inside a band's core the weight is exactly 1.
        assert_eq!(plan.psi(0, 5.0), 1.0);
        assert_eq!(plan.psi(1, 20.0), 1.0);
        assert_eq!(plan.psi(2, 100.0), 1.0);
        // The step is smooth: its derivative vanishes at both ends of the ramp.
        let h = 1e-4;
        let d0 = (smooth_step(h) - smooth_step(0.0)) / h;
        let d1 = (smooth_step(1.0) - smooth_step(1.0 - h)) / h;
        assert!(d0 < 1e-12 && d1 < 1e-12, "{d0} {d1}");
    }
}
