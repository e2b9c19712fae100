//! What can be measured from a solution: a registry of metrics, one unit per metric.
//!
//! A metric is Rust code with a stable id (`rail.displacement.max`), a unit and documentation
//! (meaning, unit, how it is computed). Rules (`crate::rules`) name metrics by id; they own the
//! limits, the metrics own the physics. Every value is computed in SI from the train-induced
//! [`Solution`] (plus, where a metric says so, the dead load from [`Design`]).
//!
//! Fastener forces of the merged two-rail model are forces on the **pair** of rail seats at a
//! sleeper position; the `fastener.*` metrics report them **per rail seat**, i.e. half the
//! model force (method.md §5), because clip installation forces are given per seat.

mod bearing;
pub mod comfort;
mod fastener;
mod girder;
pub mod insertion;
pub mod signal;
mod slab;
pub mod stats;
mod wheel;

#[cfg(test)]
pub(crate) mod synthetic;

pub use crate::units::{ALL_UNITS, Unit};

use crate::model::Design;
use crate::solve::Solution;
use serde::Serialize;

/// Where in the structure, and when, a metric's value occurs.
#[derive(Debug, Clone, PartialEq, Serialize, Default)]
pub struct Location {
    /// The item, for example `wheel 3`, `fastener 12`, `left bearing`, `girder mid-span`.
    pub item: String,
    /// Position in the span, m.
    pub position_m: Option<f64>,
    /// Time in the passage window (or in the span period for wheel quantities), s.
    pub time_s: Option<f64>,
    /// Nominal one-third-octave band centre, Hz.
    pub band_hz: Option<f64>,
}

impl Location {
    /// Where, in words: `wheel 3 at 17.56 m t = 0.566 s`, `63 Hz band, left bearing`.
    pub fn text(&self) -> String {
        let mut parts = vec![match self.band_hz {
            Some(b) => format!("{} band, {}", crate::fmt::frequency(b), self.item),
            None => self.item.clone(),
        }];
        if let Some(x) = self.position_m {
            parts.push(format!("at {}", crate::fmt::position(x)));
        }
        if let Some(t) = self.time_s {
            parts.push(format!("t = {}", crate::fmt::time(t)));
        }
        parts.join(" ")
    }
}

/// A metric's value for one design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Measurement {
    /// The value in SI units of the metric's [`Unit`].
    pub value: f64,
    /// Where it occurs, if the metric is an extreme over several items or times.
    pub at: Option<Location>,
}

/// Why a metric has no value for a design (for example: no slab layer).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Unavailable(pub &'static str);

/// A quantity computed from a solution.
pub trait Metric: Sync {
    /// Stable id: dotted, each part kebab-case (`girder.acceleration.max-30hz`).
    fn id(&self) -> &'static str;
    /// Short name for report headers (`max rail displacement`).
    fn title(&self) -> &'static str;
    /// Dimension of the value.
    fn unit(&self) -> Unit;
    /// Full documentation: meaning, unit, how it is computed.
    fn doc(&self) -> &'static str;
    /// Computes the value.
    fn measure(&self, design: &Design, solution: &Solution) -> Result<Measurement, Unavailable>;
    /// Whether the value can be negative (a minimum reaction, a level in dB); otherwise it is a
    /// magnitude (a maximum of absolute values, a rate, a dead load), and a rule file may not
    /// give it a negative limit.
    fn signed(&self) -> bool {
        self.unit() == Unit::Decibel
    }
    /// Whether a smaller value is the more severe (a minimum reaction: the bearing unloads or
    /// lifts off); otherwise a larger one is. Over the realisations of a random irregularity
    /// the metric tables show the most severe realisation: the largest value, or for these
    /// the smallest (`p0`).
    fn smaller_is_worse(&self) -> bool {
        false
    }
}

/// Every metric, in report order.
pub static METRICS: &[&dyn Metric] = &[
    &wheel::RailDisplacementMax,
    &wheel::TrackDeflectionMax,
    &wheel::WheelForceMax,
    &wheel::WheelUnloadingRate,
    &fastener::FastenerCompressionMax,
    &fastener::FastenerUpliftMax,
    &fastener::FastenerUpliftModelMax,
    &bearing::BearingReactionMax,
    &bearing::BearingReactionMin,
    &bearing::BearingReactionMinWithDeadLoad,
    &bearing::BearingDeadLoadReaction,
    &bearing::BearingForceBandLevelMax,
    &girder::GirderDisplacementMax,
    &girder::GirderAccelerationMax,
    &girder::GIRDER_ACCELERATION_30HZ,
    &girder::GIRDER_ACCELERATION_100HZ,
    &girder::GIRDER_ACCELERATION_EN1990,
    &girder::GirderAccelerationBandLevelMax,
    &slab::SlabDisplacementMax,
    &comfort::CarBodyAccelerationMax,
    &comfort::CarBodySperling,
    &comfort::CarBodyWeightedRms,
    &comfort::CarBodyWbRms,
    &comfort::BogieAccelerationMax,
];

/// Every metric of one design measured on each of its realisations, and the levels of the mean
/// band energy of each insertion-loss quantity: what a report states about the realisations
/// of a design, so that their solutions need not be kept for it (a load-case run keeps the
/// solution of the first realisation only, for the figures and time histories).
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// Realisations measured (one for a deterministic irregularity).
    pub count: usize,
    /// Per entry of [`METRICS`], in order: its value on each realisation, or why the design
    /// has none (the reason at the first realisation without one).
    pub metrics: Vec<Result<Vec<Measurement>, Unavailable>>,
    /// Per entry of [`insertion::IlQuantity::ALL`], in order:
    /// [`insertion::IlQuantity::mean_band_levels`] over the realisations.
    pub band_levels: Vec<Option<Vec<signal::BandLevel>>>,
}

impl Measured {
    /// Measures every metric and band level of `design` on each of `solutions` (its
    /// realisations, in order).
    pub fn of(design: &Design, solutions: &[Solution]) -> Measured {
        Measured::with_metrics(design, solutions, Measured::metrics_of(design, solutions))
    }

    /// Every metric of `design` on each of `solutions`: the [`Self::metrics`] of
    /// [`Measured::of`], for a caller that judges them before it decides to keep the rest.
    pub fn metrics_of(
        design: &Design,
        solutions: &[Solution],
    ) -> Vec<Result<Vec<Measurement>, Unavailable>> {
        METRICS
            .iter()
            .map(|m| solutions.iter().map(|s| m.measure(design, s)).collect())
            .collect()
    }

    /// [`Measured::of`] with its metrics already measured ([`Measured::metrics_of`]).
    pub fn with_metrics(
        design: &Design,
        solutions: &[Solution],
        metrics: Vec<Result<Vec<Measurement>, Unavailable>>,
    ) -> Measured {
        Measured {
            count: solutions.len(),
            metrics,
            band_levels: insertion::IlQuantity::ALL
                .iter()
                .map(|q| q.mean_band_levels(design, solutions))
                .collect(),
        }
    }

    /// The values of `metric` (an entry of [`METRICS`]) on each realisation.
    pub fn metric(&self, metric: &dyn Metric) -> Result<&[Measurement], Unavailable> {
        let i = position(metric.id()).expect("a registered metric");
        self.metrics[i]
            .as_ref()
            .map(Vec::as_slice)
            .map_err(Clone::clone)
    }

    /// The mean band levels of `quantity`.
    pub fn band_levels(&self, quantity: insertion::IlQuantity) -> Option<&[signal::BandLevel]> {
        let i = insertion::IlQuantity::ALL
            .iter()
            .position(|&q| q == quantity)
            .expect("every quantity is listed");
        self.band_levels[i].as_deref()
    }
}

/// The first metric (in registry order) that measures `solution` as a NaN or an infinity,
/// with the value it gave: the finite-number boundary of the metrics, which every front end
/// (the pipeline, sweeps, tuning) applies before a number reaches a report.
pub fn first_non_finite(
    design: &Design,
    solution: &Solution,
) -> Option<(&'static dyn Metric, f64)> {
    let solutions = std::slice::from_ref(solution);
    first_non_finite_measured(design, solutions, &Measured::metrics_of(design, solutions))
}

/// [`first_non_finite`] of each of `solutions` in turn, on their measurements `metrics`
/// ([`Measured::metrics_of`]): the first realisation with a metric measured as a NaN or an
/// infinity, that metric (registry order) and its value. A metric that some realisation does
/// not have is measured again on each realisation, as [`first_non_finite`] would.
pub fn first_non_finite_measured(
    design: &Design,
    solutions: &[Solution],
    metrics: &[Result<Vec<Measurement>, Unavailable>],
) -> Option<(&'static dyn Metric, f64)> {
    (0..solutions.len()).find_map(|r| {
        METRICS.iter().zip(metrics).find_map(|(m, sample)| {
            let value = match sample {
                Ok(values) => values[r].value,
                Err(_) => m.measure(design, &solutions[r]).ok()?.value,
            };
            (!value.is_finite()).then_some((*m, value))
        })
    })
}

/// The metric with this id.
pub fn find(id: &str) -> Option<&'static dyn Metric> {
    METRICS.iter().copied().find(|m| m.id() == id)
}

/// The position in [`METRICS`] of the metric with this id: the index of its entry in
/// [`Measured`]'s metrics and in a sweep point's values.
pub fn position(id: &str) -> Option<usize> {
    METRICS.iter().position(|m| m.id() == id)
}

/// The registered id closest to `id` (Jaro–Winkler similarity above 0.8), for "did you mean".
pub fn suggest(id: &str) -> Option<&'static str> {
    METRICS
        .iter()
        .map(|m| (strsim::jaro_winkler(id, m.id()), m.id()))
        .filter(|(s, _)| *s > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, id)| id)
}

/// Reference of the bearing-force band levels: 1 N.
pub const FORCE_LEVEL_REFERENCE_N: f64 = 1.0;
/// Reference of the acceleration band levels: 10⁻⁶ m/s² (the a₀ of GB 10070/10071 VLz,
/// unweighted here).
pub const ACCELERATION_LEVEL_REFERENCE: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::*;

    fn is_kebab(part: &str) -> bool {
        !part.is_empty()
            && !part.starts_with('-')
            && !part.ends_with('-')
            && !part.contains("--")
            && part
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
    }

    /// Every metric id is unique and made of dotted kebab-case parts.
    #[test]
    fn ids_unique_and_kebab() {
        let mut seen = std::collections::HashSet::new();
        for m in METRICS {
            assert!(seen.insert(m.id()), "duplicate metric id {}", m.id());
            assert!(m.id().split('.').all(is_kebab), "bad id {}", m.id());
            assert!(
                m.id().split('.').count() >= 2,
                "id {} needs a group",
                m.id()
            );
        }
    }

    /// Every metric has a title and documentation that states its unit and how it is computed.
    #[test]
    fn docs_present() {
        for m in METRICS {
            assert!(!m.title().is_empty(), "{} has no title", m.id());
            let doc = m.doc();
            assert!(doc.len() > 80, "{} doc too short", m.id());
            assert!(
                doc.contains("Unit:"),
                "{} doc does not state its unit",
                m.id()
            );
            assert!(
                doc.contains("Computed:"),
                "{} doc does not say how it is computed",
                m.id()
            );
        }
    }

    /// `find` returns the metric asked for and `suggest` repairs a typo.
    /// A design's insertion loss against itself is exactly 0 dB in every band, for both
    /// quantities (synthetic RPFS solution with bearing and girder spectra).
    #[test]
    fn insertion_loss_against_itself_is_zero() {
        use crate::metrics::synthetic::{Knobs, rpfs_design, solution};
        let d = rpfs_design("a");
        let s = solution(&d, &Knobs::default());
        for q in insertion::IlQuantity::ALL {
            let il = insertion::of_designs(q, (&d, &s), (&d, &s)).expect("girder quantities exist");
            assert!(!il.is_empty());
            for b in il.iter().filter(|b| b.baseline_db.is_finite()) {
                assert_eq!(b.il_db, Some(0.0), "{q:?} {b:?}");
            }
        }
    }

    #[test]
    fn lookup_and_suggestion() {
        assert_eq!(
            find("rail.displacement.max").unwrap().id(),
            "rail.displacement.max"
        );
        assert!(find("rail.displacment.max").is_none());
        assert_eq!(
            suggest("rail.displacment.max"),
            Some("rail.displacement.max")
        );
        assert_eq!(suggest("zzz"), None);
    }
}
