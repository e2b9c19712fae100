//! Wheel metrics: rail displacement at the wheel, wheel/rail force, wheel unloading rate.

use super::{Location, Measurement, Metric, Unavailable, Unit};
use crate::model::Design;
use crate::solve::{Series, Solution, WheelResult};

/// Extreme over all wheels of one per-wheel series: `(wheel index, sample index, value)`.
fn wheel_extreme(
    solution: &Solution,
    series: impl Fn(&WheelResult) -> &Series,
    value: impl Fn(&WheelResult, f64) -> f64,
) -> Option<(usize, usize, f64)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for (j, w) in solution.wheels.iter().enumerate() {
        for (i, &x) in series(w).values.iter().enumerate() {
            let v = value(w, x);
            if v.is_finite() && best.is_none_or(|b| v > b.2) {
                best = Some((j, i, v));
            }
        }
    }
    best
}

fn wheel_location(s: &Solution, j: usize, i: usize) -> Location {
    let w = &s.wheels[j];
    Location {
        item: format!("wheel {}", j + 1),
        position_m: Some(w.position_in_span(i, s.speed, s.span)),
        time_s: Some(w.force.abscissa(i)),
        band_hz: None,
    }
}

/// Largest downward rail displacement under any wheel.
pub struct RailDisplacementMax;

impl Metric for RailDisplacementMax {
    fn id(&self) -> &'static str {
        "rail.displacement.max"
    }
    fn title(&self) -> &'static str {
        "max rail displacement at a wheel"
    }
    fn unit(&self) -> Unit {
        Unit::Length
    }
    fn doc(&self) -> &'static str {
        "Largest downward (positive) displacement of the rail under any wheel of the train, over \
         one span period of the steady state.\n\
         Unit: mm (computed in m).\n\
         Computed: maximum over every wheel j and every sample of `WheelResult.rail_displacement` \
         (method.md eq. (11)); the location names the wheel (1 = leading) and its position in the \
         span at that instant. Train-induced: the rail's self-weight deflection is not included."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let (j, i, v) = wheel_extreme(s, |w| &w.rail_displacement, |_, x| x)
            .ok_or(Unavailable("the solution has no wheels"))?;
        Ok(Measurement {
            value: v,
            at: Some(wheel_location(s, j, i)),
        })
    }
}

/// Largest deflection of the track itself (rail relative to girder) under any wheel.
pub struct TrackDeflectionMax;

impl Metric for TrackDeflectionMax {
    fn id(&self) -> &'static str {
        "track.deflection.max"
    }
    fn title(&self) -> &'static str {
        "max rail displacement relative to the girder"
    }
    fn unit(&self) -> Unit {
        Unit::Length
    }
    fn doc(&self) -> &'static str {
        "Largest deflection of the track itself under any wheel: the rail's downward \
         displacement minus the girder's displacement under the same wheel at the same instant, \
         i.e. the compression of fasteners, slab and supports (with the slab's bending). This is \
         what a floating slab track's rail-displacement limit bounds (those limits come from \
         tracks on a rigid base, where rail and track deflection coincide); the girder's own \
         deflection is limited separately by bridge codes. On rigid ground it equals \
         `rail.displacement.max`.\n\
         Unit: mm (computed in m).\n\
         Computed: maximum over every wheel and sample of `WheelResult::track_deflection()` \
         (`rail_displacement − girder_displacement` under the wheel) over one span period; the \
         location names the wheel and its position in the span."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let deflections: Vec<Series> = s.wheels.iter().map(WheelResult::track_deflection).collect();
        let mut best: Option<(usize, usize, f64)> = None;
        for (j, d) in deflections.iter().enumerate() {
            for (i, &v) in d.values.iter().enumerate() {
                if v.is_finite() && best.is_none_or(|b| v > b.2) {
                    best = Some((j, i, v));
                }
            }
        }
        let (j, i, v) = best.ok_or(Unavailable("the solution has no wheels"))?;
        Ok(Measurement {
            value: v,
            at: Some(wheel_location(s, j, i)),
        })
    }
}

/// Largest wheel/rail contact force of any wheel.
pub struct WheelForceMax;

impl Metric for WheelForceMax {
    fn id(&self) -> &'static str {
        "wheel.force.max"
    }
    fn title(&self) -> &'static str {
        "max wheel/rail force"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "Largest wheel/rail contact force of any wheel over one span period, static load \
         included (compression positive). Merged two-rail model: the force is that of a wheel \
         position (both wheels of an axle).\n\
         Unit: kN (computed in N).\n\
         Computed: maximum over every wheel and sample of `WheelResult.force` (the inverse \
         transform of the solved harmonics P_k). Unfiltered: no 20 Hz low-pass or percentile as in \
         EN 14363."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let (j, i, v) = wheel_extreme(s, |w| &w.force, |_, x| x)
            .ok_or(Unavailable("the solution has no wheels"))?;
        Ok(Measurement {
            value: v,
            at: Some(wheel_location(s, j, i)),
        })
    }
}

/// Wheel unloading rate `(P̄ − P_min)/P̄`, worst wheel.
pub struct WheelUnloadingRate;

impl Metric for WheelUnloadingRate {
    fn id(&self) -> &'static str {
        "wheel.unloading-rate.max"
    }
    fn title(&self) -> &'static str {
        "wheel unloading rate"
    }
    fn unit(&self) -> Unit {
        Unit::Ratio
    }
    fn doc(&self) -> &'static str {
        "Wheel load reduction (unloading) rate ΔP/P̄ = (P̄ − P_min)/P̄ of the worst wheel, where P̄ \
         is the wheel's static load and P_min its smallest wheel/rail force over one span period.\n\
         Unit: dimensionless.\n\
         Computed: for every wheel, (static_load − min force)/static_load from \
         `WheelResult.force`; the largest over all wheels. A value of 1 means the wheel leaves the \
         rail (the linear model does not stop it)."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let (j, i, v) = wheel_extreme(s, |w| &w.force, |w, x| (w.static_load - x) / w.static_load)
            .ok_or(Unavailable("the solution has no wheels"))?;
        Ok(Measurement {
            value: v,
            at: Some(wheel_location(s, j, i)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::synthetic::*;

    /// Rail displacement picks wheel 3 (index 2), whose peak is the largest.
    #[test]
    fn rail_displacement_picks_worst_wheel() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                rail_peak: 4.2e-3,
                ..Knobs::default()
            },
        );
        let m = RailDisplacementMax.measure(&d, &s).unwrap();
        assert!((m.value - 4.2e-3).abs() < 1e-12);
        assert_eq!(m.at.unwrap().item, "wheel 3");
    }

    /// Track deflection is rail minus girder displacement under the wheel: 4.2 − 1.5 mm.
    #[test]
    fn track_deflection_subtracts_girder() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                rail_peak: 4.2e-3,
                girder_under_wheel: 1.5e-3,
                ..Knobs::default()
            },
        );
        let m = TrackDeflectionMax.measure(&d, &s).unwrap();
        assert!((m.value - 2.7e-3).abs() < 1e-12, "{}", m.value);
        assert_eq!(m.at.unwrap().item, "wheel 3");
        let mut s2 = s.clone();
        s2.wheels
            .iter_mut()
            .for_each(|w| w.girder_displacement = None);
        assert!((TrackDeflectionMax.measure(&d, &s2).unwrap().value - 4.2e-3).abs() < 1e-12);
    }

    /// A force `P̄ + A·cos` has unloading rate `A/P̄` and maximum `P̄ + A`.
    #[test]
    fn unloading_rate_of_known_series() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                force_swing: 50e3,
                ..Knobs::default()
            },
        );
        let u = WheelUnloadingRate.measure(&d, &s).unwrap().value;
        assert!((u - 0.25).abs() < 1e-9, "{u}");
        let f = WheelForceMax.measure(&d, &s).unwrap().value;
        assert!((f - 250e3).abs() < 1e-6, "{f}");
    }
}
