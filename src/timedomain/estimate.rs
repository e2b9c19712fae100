//! The resources of a time-domain solve, estimated from the design and the settings without
//! building the model: the size of the ring model, the time steps and the peak memory, so that
//! `trackcheck verify` can refuse a solve that would not fit before allocating anything.

use super::{TimeDomainSettings, layout, viscous_design};
use crate::model::Design;

/// The estimated size of a time-domain solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeDomainEstimate {
    /// Rail elements per fastener bay (even, as the solver uses them).
    pub rail_elements_per_bay: usize,
    /// Spans of the ring.
    pub spans: usize,
    /// Unknowns of the structure (an upper estimate).
    pub dofs: f64,
    /// Half-bandwidth of the structure matrices (an upper estimate).
    pub bandwidth: f64,
    /// Time steps per span period.
    pub steps_per_period: f64,
    /// Time steps of the whole run.
    pub steps: f64,
    /// Peak memory, bytes: the banded matrices, the mesh, the recorded histories and the
    /// cached columns of the inverse.
    pub peak_bytes: f64,
    /// The part of [`Self::peak_bytes`] that grows with the model (the matrices, the mesh,
    /// the columns: rail elements and lower element length).
    pub model_bytes: f64,
    /// The part that grows with the time steps (the recorded histories).
    pub history_bytes: f64,
    /// Work: multiply-adds of the factorisation and of the per-step banded solves.
    pub work: f64,
}

/// Estimates the time-domain solve of `design` with `settings`, in floating point (no value
/// of the settings overflows it), without allocating the model. The estimate errs high: it
/// counts every lower-structure node a beam could have.
pub fn estimate(design: &Design, settings: &TimeDomainSettings) -> TimeDomainEstimate {
    let (design, _) = viscous_design(design);
    let per_bay = settings.rail_elements(&design);
    let lay = layout(&design, &settings.resolved(&design));
    let spans = lay.spans as f64;
    let l = design.span;
    let d = design.fastener_pitch();
    let n_f = design.fasteners_per_cell() as f64;
    let rail_h = d / per_bay as f64;
    let h = settings.max_element_length.min(l);
    // Lower-structure beams: the girder (one per span) and the slabs (their total length at
    // most the span); each is meshed at most `h` long, plus its fixed points (ends, bearings,
    // supports, fasteners, mid-span).
    let layers =
        design.effective_girder().is_some() as u8 as f64 + design.has_slab_layer() as u8 as f64;
    let supports = design.support.map_or(0.0, |s| {
        s.per_slab as f64 * design.slab.map_or(1.0, |sl| sl.count as f64)
    });
    let slabs = design.slab.map_or(0.0, |s| s.count as f64);
    let lower_nodes = layers * ((l / h).ceil() + 1.0) + n_f + supports + 2.0 * slabs + 5.0;
    let nodes = spans * (n_f * per_bay as f64 + lower_nodes);
    let dofs = 2.0 * nodes;
    // Numbered along the track, an element couples the unknowns of the nodes between its
    // ends: of every layer, over the longest element.
    let reach = h.max(rail_h) / rail_h.min(h);
    let bandwidth = (2.0 * (layers + 1.0) * (reach + 2.0)).min(dofs);
    let nw = design.train.wheels.len() as f64;
    let n_t = lay.n_t as f64;
    let steps = lay.end as f64;
    let npass = (lay.pass.1 + 1).saturating_sub(lay.pass.0) as f64;
    let f64s = 8.0;
    // K, M, C, the effective stiffness and its factor; the static factor is dropped before.
    let matrices = 5.0 * dofs * (bandwidth + 1.0) * f64s;
    // Node, beam and spring specifications and the per-dof state vectors of the integration
    // (u, v, a, the right-hand side and work vectors).
    let mesh = nodes * 48.0 + 10.0 * dofs * f64s;
    // Histories: per wheel three over one period (force, rail and girder displacement); per
    // car eleven; over the passage the fasteners, slabs, girder and bearings of the observed
    // span.
    let cars = design.train.vehicle.as_ref().map_or(0.0, |_| nw / 4.0);
    let observed = n_f + slabs + 4.0;
    let records = ((3.0 * nw + 11.0 * cars) * n_t + observed * npass) * f64s;
    // Cached columns of the inverse: about one per wheel and rail element it is in.
    let columns = 2.0 * nw * dofs * f64s;
    let peak_bytes = matrices + mesh + records + columns;
    let work = dofs * bandwidth * bandwidth + steps * dofs * (4.0 * bandwidth + nw);
    TimeDomainEstimate {
        rail_elements_per_bay: per_bay,
        spans: lay.spans,
        dofs,
        bandwidth,
        steps_per_period: n_t,
        steps,
        peak_bytes,
        model_bytes: matrices + mesh + columns,
        history_bytes: records,
        work,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The estimate's model size is within a factor of two above the model the solver builds
    /// (for every shipped track kind, default and refined settings).
    #[test]
    fn estimate_bounds_the_built_model() {
        for name in ["rpfs", "dbb", "ssfs"] {
            let path = format!("{}/presets/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
            let design = crate::input::load_design(std::path::Path::new(&path))
                .expect("a shipped preset")
                .design;
            for settings in [
                TimeDomainSettings::default(),
                TimeDomainSettings {
                    rail_elements_per_bay: Some(8),
                    max_element_length: 0.2,
                    ..TimeDomainSettings::default()
                },
            ] {
                let e = estimate(&design, &settings);
                let (vd, _) = viscous_design(&design);
                let refs = vd.viscous_references().unwrap();
                let resolved = settings.resolved(&vd);
                let model = super::super::mesh::build(&vd, &refs, &resolved, e.spans);
                let (dofs, bw) = (model.dofs as f64, model.k.band.bandwidth() as f64);
                assert!(
                    e.dofs >= dofs && e.dofs <= 2.0 * dofs,
                    "{name}: dofs {} estimated, {dofs} built",
                    e.dofs
                );
                assert!(
                    e.bandwidth >= bw && e.bandwidth <= 4.0 * bw.max(8.0),
                    "{name}: bandwidth {} estimated, {bw} built",
                    e.bandwidth
                );
            }
        }
    }
}
