//! Fastener metrics, enveloped over every fastener of the cell and reported per rail seat.

use super::{Location, Measurement, Metric, Unavailable, Unit};
use crate::model::Design;
use crate::solve::{FastenerEnvelope, Solution};

/// Rail seats per modelled fastener: the merged model's fastener is the pair of rail seats at
/// one sleeper position (method.md §5).
pub const SEATS_PER_FASTENER: f64 = 2.0;

fn envelope_max(
    s: &Solution,
    value: impl Fn(&FastenerEnvelope) -> f64,
    time: impl Fn(&FastenerEnvelope) -> f64,
) -> Result<Measurement, Unavailable> {
    let (i, e) = s
        .passage
        .fastener_envelopes
        .iter()
        .enumerate()
        .filter(|(_, e)| value(e).is_finite())
        .max_by(|a, b| value(a.1).total_cmp(&value(b.1)).then(b.0.cmp(&a.0)))
        .ok_or(Unavailable("the solution has no fastener envelopes"))?;
    Ok(Measurement {
        value: value(e),
        at: Some(Location {
            item: format!("fastener {}", i + 1),
            position_m: Some(e.position),
            time_s: Some(time(e)),
            band_hz: None,
        }),
    })
}

/// Largest compression of any fastener, per rail seat.
pub struct FastenerCompressionMax;

impl Metric for FastenerCompressionMax {
    fn id(&self) -> &'static str {
        "fastener.compression.max"
    }
    fn title(&self) -> &'static str {
        "max fastener compression per rail seat"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "Largest train-induced compression of any fastener of the span during the whole train \
         passage, per rail seat.\n\
         Unit: kN (computed in N).\n\
         Computed: the envelope over all N fasteners of the cell (`FastenerEnvelope.\
         max_compression`; by periodicity they stand for every fastener of the line), divided by \
         2: the merged two-rail model's fastener is the pair of rail seats at one sleeper \
         position, so one seat carries half the modelled force. The location is the fastener \
         (1 = leftmost in the span) and the time of the maximum."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let mut m = envelope_max(s, |e| e.max_compression, |e| e.time_of_max_compression)?;
        m.value /= SEATS_PER_FASTENER;
        Ok(m)
    }
}

/// Largest uplift of any fastener, per rail seat.
pub struct FastenerUpliftMax;

impl Metric for FastenerUpliftMax {
    fn id(&self) -> &'static str {
        "fastener.uplift.max"
    }
    fn title(&self) -> &'static str {
        "max fastener uplift per rail seat"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "Largest train-induced uplift (tensile reaction, as a positive number) of any fastener \
         of the span during the whole train passage, per rail seat. Uplift is largest near slab \
         ends, where a floating slab rocks, so the envelope over every fastener matters.\n\
         Unit: kN (computed in N).\n\
         Computed: the maximum over all N fasteners of the cell of `FastenerEnvelope.max_uplift`, \
         divided by 2 (the modelled fastener is the pair of rail seats at one sleeper position; \
         a clip's installation force is per seat). The rail's self-weight preload of the pad is \
         not included. 0 when no fastener is ever in tension."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let mut m = envelope_max(s, |e| e.max_uplift, |e| e.time_of_max_uplift)?;
        m.value /= SEATS_PER_FASTENER;
        Ok(m)
    }
}

/// Largest uplift of any fastener as the model computes it (both rail seats together).
pub struct FastenerUpliftModelMax;

impl Metric for FastenerUpliftModelMax {
    fn id(&self) -> &'static str {
        "fastener.uplift.max-two-rail"
    }
    fn title(&self) -> &'static str {
        "max fastener uplift, two-rail model force"
    }
    fn unit(&self) -> Unit {
        Unit::Force
    }
    fn doc(&self) -> &'static str {
        "The same envelope as `fastener.uplift.max` but not halved: the merged two-rail model's \
         force on the pair of rail seats at one sleeper position (the quantity the paper plots). \
         Shown beside the per-seat value so both numbers are visible; do not compare it with a \
         per-seat clip force.\n\
         Unit: kN (computed in N).\n\
         Computed: maximum over all N fasteners of the cell of `FastenerEnvelope.max_uplift`."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        envelope_max(s, |e| e.max_uplift, |e| e.time_of_max_uplift)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::synthetic::*;

    /// The envelope picks fastener 8 (index 7), the one with the largest uplift, and halves it.
    #[test]
    fn envelope_picks_worst_fastener_and_halves() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                uplift_model: 31e3,
                ..Knobs::default()
            },
        );
        let m = FastenerUpliftMax.measure(&d, &s).unwrap();
        assert!((m.value - 15.5e3).abs() < 1e-9);
        let at = m.at.unwrap();
        assert_eq!(at.item, "fastener 8");
        assert!((at.position_m.unwrap() - 7.5 * 0.58).abs() < 1e-12);
        let model = FastenerUpliftModelMax.measure(&d, &s).unwrap().value;
        assert!((model - 2.0 * m.value).abs() < 1e-9);
        let c = FastenerCompressionMax.measure(&d, &s).unwrap();
        assert!((c.value - 75e3).abs() < 1e-9);
        assert_eq!(c.at.unwrap().item, "fastener 4");
    }
}
