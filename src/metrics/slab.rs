//! Slab metrics.

use super::{Measurement, Metric, Unavailable, Unit};
use crate::model::Design;
use crate::solve::Solution;

/// Largest absolute slab displacement under any fastener.
pub struct SlabDisplacementMax;

impl Metric for SlabDisplacementMax {
    fn id(&self) -> &'static str {
        "slab.displacement.max"
    }
    fn title(&self) -> &'static str {
        "max slab displacement"
    }
    fn unit(&self) -> Unit {
        Unit::Length
    }
    fn doc(&self) -> &'static str {
        "Largest absolute train-induced displacement of the slab (floating slab or sleeper) \
         under any fastener of the span during the whole passage. Unavailable for direct \
         fixation, where there is no slab layer.\n\
         Unit: mm (computed in m).\n\
         Computed: `PassageResult.slab_displacement_envelope`, the solver's maximum of |w_slab| \
         over the fastener positions of the cell and the passage window."
    }
    fn measure(&self, _d: &Design, s: &Solution) -> Result<Measurement, Unavailable> {
        let v = s
            .passage
            .slab_displacement_envelope
            .ok_or(Unavailable("the design has no slab layer"))?;
        Ok(Measurement { value: v, at: None })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::synthetic::*;

    /// The slab envelope passes through; without a slab layer the metric is unavailable.
    #[test]
    fn slab_envelope() {
        let d = rpfs_design("a");
        let s = solution(
            &d,
            &Knobs {
                slab: Some(2e-3),
                ..Knobs::default()
            },
        );
        assert_eq!(SlabDisplacementMax.measure(&d, &s).unwrap().value, 2e-3);
        let s = solution(
            &d,
            &Knobs {
                slab: None,
                ..Knobs::default()
            },
        );
        assert!(SlabDisplacementMax.measure(&d, &s).is_err());
    }
}
