//! Girder mid-span metrics: displacement, acceleration (full band and low-passed), band levels.

use super::signal::{grid_offset, low_pass, third_octave_levels};
use super::{ACCELERATION_LEVEL_REFERENCE, Location, Measurement, Metric, Unavailable, Unit};
use crate::model::Design;
use crate::solve::{Signal, Solution};

const NO_GIRDER: Unavailable = Unavailable("the design has no girder (rigid ground)");

fn peak_abs(sig: &Signal, values: &[f64]) -> Measurement {
    let (i, v) =
        values.iter().enumerate().fold(
            (0, 0.0f64),
            |b, (i, &x)| if x.abs() > b.1 { (i, x.abs()) } else { b },
        );
    Measurement {
        value: v,
        at: Some(Location {
            item: "girder mid-span".into(),
            time_s: Some(sig.history.abscissa(i)),
            ..Location::default()
        }),
    }
}

/// Largest absolute mid-span displacement of the girder.
pub struct GirderDisplacementMax;

impl Metric for GirderDisplacementMax {
    fn id(&self) -> &'static str {
        "girder.displacement.max"
    }
    fn title(&self) -> &'static str {
        "max girder mid-span displacement"
    }
    fn unit(&self) -> Unit {
        Unit::Length
    }
    fn doc(&self) -> &'static str {
        "Largest absolute train-induced vertical displacement of the girder at mid-span over \
         the whole train passage (the dead-load deflection is not included).\n\
         Unit: mm (computed in m).\n\
         Computed: max |w(t)| of the girder mid-span displacement history."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let sig = s.passage.girder_displacement.as_ref().ok_or(NO_GIRDER)?;
        Ok(peak_abs(sig, &sig.history.values))
    }
}

/// Largest absolute mid-span acceleration of the girder, full band.
pub struct GirderAccelerationMax;

impl Metric for GirderAccelerationMax {
    fn id(&self) -> &'static str {
        "girder.acceleration.max"
    }
    fn title(&self) -> &'static str {
        "max girder acceleration (full band)"
    }
    fn unit(&self) -> Unit {
        Unit::Acceleration
    }
    fn doc(&self) -> &'static str {
        "Largest absolute vertical acceleration of the girder at mid-span over the whole train \
         passage, unfiltered: every frequency the solver resolves (up to its maximum frequency). \
         With direct fixation the wheel/rail force at c/λ reaches the girder unfiltered, so this \
         can be far above the low-passed values.\n\
         Unit: m/s².\n\
         Computed: max |a(t)| of the mid-span acceleration history (−ω²·w transformed to time)."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let sig = s.passage.girder_acceleration.as_ref().ok_or(NO_GIRDER)?;
        Ok(peak_abs(sig, &sig.history.values))
    }
}

/// How the cut-off of a low-passed acceleration metric is chosen.
#[derive(Debug, Clone, Copy)]
pub enum Cutoff {
    /// A fixed frequency, Hz.
    Fixed(f64),
    /// EN 1990 A2.4.4.2.1: the greater of 30 Hz, 1.5·f₁ and f₃ (f₁ the girder's first bending
    /// frequency, f₃ = 9·f₁ its third for a simply supported beam).
    En1990,
}

/// Largest absolute mid-span girder acceleration below a cut-off frequency.
pub struct GirderAccelerationLowPass {
    id: &'static str,
    title: &'static str,
    doc: &'static str,
    cutoff: Cutoff,
}

impl GirderAccelerationLowPass {
    /// The cut-off for a design, Hz.
    pub fn cutoff_hz(&self, d: &Design) -> Option<f64> {
        match self.cutoff {
            Cutoff::Fixed(f) => Some(f),
            Cutoff::En1990 => {
                let f1 = d.girder_first_mode()?;
                Some(30f64.max(1.5 * f1).max(9.0 * f1))
            }
        }
    }
}

/// Girder acceleration up to 30 Hz.
pub static GIRDER_ACCELERATION_30HZ: GirderAccelerationLowPass = GirderAccelerationLowPass {
    id: "girder.acceleration.max-30hz",
    title: "max girder acceleration ≤ 30 Hz",
    doc: "Largest absolute mid-span girder acceleration with frequencies above 30 Hz removed.\n\
          Unit: m/s².\n\
          Computed: the passage history's DFT on the solver's ω grid, every bin above 30 Hz set \
          to zero (ideal low-pass; the window is the solver's ring period, so there is no \
          leakage), transformed back; max |a(t)|.",
    cutoff: Cutoff::Fixed(30.0),
};

/// Girder acceleration up to 100 Hz.
pub static GIRDER_ACCELERATION_100HZ: GirderAccelerationLowPass = GirderAccelerationLowPass {
    id: "girder.acceleration.max-100hz",
    title: "max girder acceleration ≤ 100 Hz",
    doc: "Largest absolute mid-span girder acceleration with frequencies above 100 Hz removed.\n\
          Unit: m/s².\n\
          Computed: as `girder.acceleration.max-30hz` with the ideal low-pass at 100 Hz.",
    cutoff: Cutoff::Fixed(100.0),
};

/// Girder acceleration in the EN 1990 A2 frequency range.
pub static GIRDER_ACCELERATION_EN1990: GirderAccelerationLowPass = GirderAccelerationLowPass {
    id: "girder.acceleration.max-en1990",
    title: "max girder acceleration, EN 1990 band",
    doc: "Largest absolute mid-span girder acceleration over the frequency range EN 1990 \
          A2.4.4.2.1 prescribes for deck acceleration checks: up to the greatest of 30 Hz, \
          1.5·f₁ and f₃ (that range was only read in secondary sources: unverified).\n\
          Unit: m/s².\n\
          Computed: f₁ = `Design::girder_first_mode()` (simply supported on the bearing span, \
          rails and slabs as smeared mass), f₃ = 9·f₁ (a simply supported beam's third mode); \
          the ideal low-pass of `girder.acceleration.max-30hz` at max(30 Hz, 1.5·f₁, f₃); \
          max |a(t)|.",
    cutoff: Cutoff::En1990,
};

impl Metric for GirderAccelerationLowPass {
    fn id(&self) -> &'static str {
        self.id
    }
    fn title(&self) -> &'static str {
        self.title
    }
    fn unit(&self) -> Unit {
        Unit::Acceleration
    }
    fn doc(&self) -> &'static str {
        self.doc
    }
    fn measure(&self, d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let sig = s.passage.girder_acceleration.as_ref().ok_or(NO_GIRDER)?;
        let fc = self.cutoff_hz(d).ok_or(NO_GIRDER)?;
        let filtered = low_pass(&sig.history, grid_offset(&sig.spectrum), fc);
        Ok(peak_abs(sig, &filtered))
    }
}

/// Highest one-third-octave band level of the girder acceleration.
pub struct GirderAccelerationBandLevelMax;

impl Metric for GirderAccelerationBandLevelMax {
    fn id(&self) -> &'static str {
        "girder.acceleration.band-level.max"
    }
    fn title(&self) -> &'static str {
        "max 1/3-octave level of girder acceleration"
    }
    fn unit(&self) -> Unit {
        Unit::Decibel
    }
    fn doc(&self) -> &'static str {
        "Highest one-third-octave band level of the girder mid-span acceleration over the bands \
         from 1 Hz up to the solver's frequency limit (unweighted; not a VLz receiver level).\n\
         Unit: dB re (10⁻⁶ m/s²)²·s.\n\
         Computed: from the acceleration spectrum |A(f)| (m/s on the ω grid): band energy \
         E_b = 2·∫_band |A(f)|² df, band exposure level 10·log10(E_b/(a₀²·1 s)), a₀ = 10⁻⁶ m/s²: \
         the band's share of ∫a² dt over the whole passage. Base-10 bands, reported by their \
         nominal centre."
    }
    fn measure(&self, d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let sig = s.passage.girder_acceleration.as_ref().ok_or(NO_GIRDER)?;
        let best = third_octave_levels(
            &sig.spectrum,
            ACCELERATION_LEVEL_REFERENCE,
            d.solver.max_frequency,
        )
        .into_iter()
        .filter(|b| b.level_db.is_finite())
        .max_by(|a, b| a.level_db.total_cmp(&b.level_db))
        .ok_or(Unavailable(
            "the girder acceleration spectrum has no energy",
        ))?;
        Ok(Measurement {
            value: best.level_db,
            at: Some(Location {
                item: "girder mid-span".into(),
                band_hz: Some(best.nominal_hz),
                ..Location::default()
            }),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::synthetic::*;

    /// Tones of 0.4 m/s² at 5 Hz and 1.2 m/s² at 60 Hz: full band 1.6, ≤ 30 Hz 0.4, ≤ 100 Hz 1.6.
    #[test]
    fn band_limited_acceleration() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                accel_tones: (0.4, 1.2),
                ..Knobs::default()
            },
        );
        let full = GirderAccelerationMax.measure(&d, &s).unwrap().value;
        assert!((full - 1.6).abs() < 1e-9, "{full}");
        let a30 = GIRDER_ACCELERATION_30HZ.measure(&d, &s).unwrap().value;
        assert!((a30 - 0.4).abs() < 1e-9, "{a30}");
        let a100 = GIRDER_ACCELERATION_100HZ.measure(&d, &s).unwrap().value;
        assert!((a100 - 1.6).abs() < 1e-9, "{a100}");
    }

    /// The paper's girder (f₁ ≈ 3.7 Hz): f₃ = 9·f₁ ≈ 33 Hz > 30 Hz sets the EN 1990 cut-off.
    #[test]
    fn en1990_cutoff_is_third_mode() {
        let d = rpfs_design("a");
        let f1 = d.girder_first_mode().unwrap();
        assert!(f1 > 3.0 && f1 < 4.5, "{f1}");
        let fc = GIRDER_ACCELERATION_EN1990.cutoff_hz(&d).unwrap();
        assert!((fc - 9.0 * f1).abs() < 1e-12);
    }

    /// The 60 Hz tone of 1.2 m/s² over the 16 s window is the loudest band:
    /// 10·log10(1.2²·16/2/1e-12) dB in the 63 Hz band.
    #[test]
    fn acceleration_band_level() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                accel_tones: (0.4, 1.2),
                ..Knobs::default()
            },
        );
        let m = GirderAccelerationBandLevelMax.measure(&d, &s).unwrap();
        let expected = 10.0 * (1.2f64.powi(2) * 16.0 / 2.0 / 1e-12).log10();
        assert!((m.value - expected).abs() < 1e-9);
        assert_eq!(m.at.unwrap().band_hz, Some(63.0));
    }

    /// Girder displacement is the absolute peak of the history.
    #[test]
    fn girder_displacement() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                girder_disp: 5e-3,
                ..Knobs::default()
            },
        );
        assert!((GirderDisplacementMax.measure(&d, &s).unwrap().value - 5e-3).abs() < 1e-12);
    }
}
