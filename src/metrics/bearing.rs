//! Bearing metrics: train-induced reactions, the reaction including dead load, band levels.

use super::signal::third_octave_levels;
use super::{FORCE_LEVEL_REFERENCE_N, Location, Measurement, Metric, Unavailable, Unit};
use crate::model::Design;
use crate::solve::{Signal, Solution};

const NO_GIRDER: Unavailable = Unavailable("the design has no girder (rigid ground)");

fn bearings(s: &Solution) -> Result<[(&'static str, &Signal); 2], Unavailable> {
    match (&s.passage.bearing_left, &s.passage.bearing_right) {
        (Some(l), Some(r)) => Ok([("left bearing", l), ("right bearing", r)]),
        _ => Err(NO_GIRDER),
    }
}

/// Extreme of both bearing histories; `sign` +1 for the maximum, −1 for the minimum.
fn bearing_extreme(s: &Solution, sign: f64) -> Result<Measurement, Unavailable> {
    let mut best: Option<(f64, Location)> = None;
    for (name, sig) in bearings(s)? {
        if sig.history.values.is_empty() {
            continue;
        }
        let i = if sign > 0.0 {
            sig.history.argmax()
        } else {
            sig.history.argmin()
        };
        let v = sig.history.values[i];
        if best.as_ref().is_none_or(|b| sign * v > sign * b.0) {
            let at = Location {
                item: name.to_string(),
                time_s: Some(sig.history.abscissa(i)),
                ..Location::default()
            };
            best = Some((v, at));
        }
    }
    let (value, at) = best.ok_or(Unavailable("the bearing histories are empty"))?;
    Ok(Measurement {
        value,
        at: Some(at),
    })
}

/// Dead-load reaction of one bearing: `dead_load_per_length · L / 2`, N.
pub fn dead_load_reaction(d: &Design) -> f64 {
    d.dead_load_per_length() * d.span / 2.0
}

/// Largest train-induced bearing reaction.
pub struct BearingReactionMax;

impl Metric for BearingReactionMax {
    fn id(&self) -> &'static str {
        "bearing.reaction.max"
    }
    fn title(&self) -> &'static str {
        "max bearing reaction (train-induced)"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "Largest train-induced reaction of either bearing of the girder over the whole train \
         passage (compression positive). This is the force the track passes to the substructure, \
         the paper's measure of a track's vibration isolation. Dead load is not included.\n\
         Unit: kN (computed in N).\n\
         Computed: maximum of the left and right bearing histories (`k_bp*·w_bearing`, \
         method.md §5)."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        bearing_extreme(s, 1.0)
    }
}

/// Smallest train-induced bearing reaction.
pub struct BearingReactionMin;

impl Metric for BearingReactionMin {
    /// A minimum reaction is negative when the bearing unloads (train-induced) or lifts off
    /// (with the dead load).
    fn signed(&self) -> bool {
        true
    }
    fn smaller_is_worse(&self) -> bool {
        true
    }
    fn id(&self) -> &'static str {
        "bearing.reaction.min"
    }
    fn title(&self) -> &'static str {
        "min bearing reaction (train-induced)"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "Smallest train-induced reaction of either bearing over the whole train passage; \
         negative means the train pulls the bearing upward (for example the far bearing while \
         the train loads the overhang of the neighbouring span). Dead load is not included, so a \
         negative value alone is not uplift: see `bearing.reaction.min-with-dead-load`.\n\
         Unit: kN (computed in N).\n\
         Computed: minimum of the left and right bearing histories."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        bearing_extreme(s, -1.0)
    }
}

/// Smallest bearing reaction with the dead load added.
pub struct BearingReactionMinWithDeadLoad;

impl Metric for BearingReactionMinWithDeadLoad {
    /// A minimum reaction is negative when the bearing unloads (train-induced) or lifts off
    /// (with the dead load).
    fn signed(&self) -> bool {
        true
    }
    fn smaller_is_worse(&self) -> bool {
        true
    }
    fn id(&self) -> &'static str {
        "bearing.reaction.min-with-dead-load"
    }
    fn title(&self) -> &'static str {
        "min bearing reaction incl. dead load"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "Smallest total bearing reaction: the dead-load reaction plus the smallest \
         train-induced reaction. Negative means the bearing lifts off. The solver's forces are \
         train-induced only, so the dead load must be added before judging uplift.\n\
         Unit: kN (computed in N).\n\
         Computed: `bearing.dead-load-reaction` + `bearing.reaction.min`, where the dead-load \
         reaction per bearing is `Design::dead_load_per_length() · L / 2`: the weight per length \
         of the rails, the slabs (smeared over the span by their coverage) and the girder, \
         g = 9.81 m/s², over the girder length L, shared equally by the two bearings. Superimposed \
         dead load (ballast, parapets, cables) is not in the design and not included."
    }
    fn measure(&self, d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        if d.girder.is_none() {
            return Err(NO_GIRDER);
        }
        let mut m = bearing_extreme(s, -1.0)?;
        m.value += dead_load_reaction(d);
        Ok(m)
    }
}

/// The dead-load reaction of one bearing.
pub struct BearingDeadLoadReaction;

impl Metric for BearingDeadLoadReaction {
    fn id(&self) -> &'static str {
        "bearing.dead-load-reaction"
    }
    fn title(&self) -> &'static str {
        "dead-load reaction per bearing"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "Reaction of one bearing under the dead load of the girder, its slabs and rails (no \
         train).\n\
         Unit: kN (computed in N).\n\
         Computed: `Design::dead_load_per_length() · L / 2` (rails + slabs smeared over the span + \
         girder, mass per length × 9.81 m/s², over the girder length L, half per bearing). Taken \
         from the design's masses, not from the solver."
    }
    fn measure(&self, d: &Design, _s: &Solution) -> Result<Measurement, Unavailable> {
        if d.girder.is_none() {
            return Err(NO_GIRDER);
        }
        Ok(Measurement {
            value: dead_load_reaction(d),
            at: None,
        })
    }
}

/// Highest one-third-octave band level of the bearing force.
pub struct BearingForceBandLevelMax;

impl Metric for BearingForceBandLevelMax {
    fn id(&self) -> &'static str {
        "bearing.force.band-level.max"
    }
    fn title(&self) -> &'static str {
        "max 1/3-octave level of bearing force"
    }
    fn unit(&self) -> Unit {
        Unit::Decibel
    }
    fn doc(&self) -> &'static str {
        "Highest one-third-octave band level of the train-induced bearing force, either bearing, \
         over the bands from 1 Hz up to the solver's frequency limit.\n\
         Unit: dB re (1 N)²·s.\n\
         Computed: from the bearing force spectrum |F(f)| (N·s on the ω grid): band energy \
         E_b = 2·∫_band |F(f)|² df, band exposure level 10·log10(E_b/((1 N)²·1 s)): the band's \
         share of ∫F² dt over the whole passage (independent of the solver's window length). \
         Base-10 bands, centres 10^(n/10) Hz, reported by their nominal centre."
    }
    fn measure(&self, d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let mut best: Option<(f64, Location)> = None;
        for (name, sig) in bearings(s)? {
            for b in third_octave_levels(
                &sig.spectrum,
                FORCE_LEVEL_REFERENCE_N,
                d.solver.max_frequency,
            ) {
                if b.level_db.is_finite() && best.as_ref().is_none_or(|x| b.level_db > x.0) {
                    let at = Location {
                        item: name.to_string(),
                        band_hz: Some(b.nominal_hz),
                        ..Location::default()
                    };
                    best = Some((b.level_db, at));
                }
            }
        }
        let (value, at) = best.ok_or(Unavailable("the bearing force spectrum has no energy"))?;
        Ok(Measurement {
            value,
            at: Some(at),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::synthetic::*;

    /// Max and min bearing reactions are the left bearing's peak and the common minimum.
    #[test]
    fn reactions_max_min() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                bearing_peak: 900e3,
                bearing_min: -30e3,
                ..Knobs::default()
            },
        );
        let max = BearingReactionMax.measure(&d, &s).unwrap();
        assert!((max.value - 900e3).abs() < 1e-6 * 900e3);
        assert_eq!(max.at.unwrap().item, "left bearing");
        let min = BearingReactionMin.measure(&d, &s).unwrap().value;
        assert!((min + 30e3).abs() < 1e-3, "{min}");
    }

    /// The dead-load reaction of the paper's RPFS bridge: (120 + 2323.2·34.8/34.8 + 20163)
    /// kg/m × 9.81 m/s² × 34.8 m / 2 = 3.8591 MN, and the total minimum adds the train's minimum.
    #[test]
    fn dead_load_reaction_closed_form() {
        let d = rpfs_design("a");
        let expected = (120.0 + 2323.2 + 20163.0) * 9.81 * 34.8 / 2.0;
        assert!((dead_load_reaction(&d) - expected).abs() < 1e-6);
        let s = solution(
            &d,
            &Knobs {
                bearing_min: -50e3,
                ..Knobs::default()
            },
        );
        let total = BearingReactionMinWithDeadLoad
            .measure(&d, &s)
            .unwrap()
            .value;
        assert!((total - (expected - 50e3)).abs() < 1e-3);
    }

    /// A 2 Hz tone of amplitude A over the 16 s window lands in the 2 Hz band at
    /// 10·log10(A²·16/2) dB re (1 N)²·s.
    #[test]
    fn band_level_of_tone() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                bearing_peak: 800e3,
                bearing_min: 0.0,
                ..Knobs::default()
            },
        );
        let m = BearingForceBandLevelMax.measure(&d, &s).unwrap();
        let a: f64 = 400e3; // swing of the left bearing
        assert!(
            (m.value - 10.0 * (a * a * 16.0 / 2.0).log10()).abs() < 1e-9,
            "{}",
            m.value
        );
        assert_eq!(m.at.unwrap().band_hz, Some(2.0));
    }

    /// Rigid ground: the bearing metrics are unavailable, not zero.
    #[test]
    fn rigid_ground_unavailable() {
        let mut d = rpfs_design("a");
        let mut s = solution(&d, &Knobs::default());
        d.girder = None;
        s.passage.bearing_left = None;
        s.passage.bearing_right = None;
        assert!(BearingReactionMax.measure(&d, &s).is_err());
        assert!(BearingReactionMinWithDeadLoad.measure(&d, &s).is_err());
    }
}
