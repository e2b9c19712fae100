//! Complex stiffness of every component under the chosen damping model.
//!
//! Hysteretic: `k* = k(1 + iη·sgn ω)`. Viscous: `k* = k(1 + iωη/ω_ref)`. Both satisfy
//! `k*(−ω) = conj k*(ω)`, which keeps time signals real.

use num_complex::Complex64 as c64;

use crate::model::{Damping, Design};

/// Which component a stiffness belongs to (selects its viscous reference frequency).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Part {
    Rail,
    Fastener,
    Slab,
    Support,
    Girder,
    Bearing,
}

/// The damping law of one design, resolved (reference angular frequencies in rad/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct DampingLaw {
    viscous_ref: Option<[f64; 6]>,
}

impl DampingLaw {
    pub(crate) fn new(design: &Design) -> Self {
        let viscous_ref = match design.damping {
            Damping::Hysteretic => None,
            Damping::Viscous(_) => {
                let r = design
                    .viscous_references()
                    .expect("viscous references exist for the viscous model");
                let w = |f: f64| 2.0 * std::f64::consts::PI * f;
                Some([
                    w(r.rail),
                    w(r.fastener),
                    w(r.slab),
                    w(r.support),
                    w(r.girder),
                    w(r.bearing),
                ])
            }
        };
        DampingLaw { viscous_ref }
    }

    /// `k*` for a real stiffness `k` with loss factor `eta` at angular frequency `omega`.
    #[inline]
    pub(crate) fn complex(&self, k: f64, eta: f64, part: Part, omega: f64) -> c64 {
        match self.viscous_ref {
            None => c64::new(k, k * eta * omega.signum()),
            Some(refs) => c64::new(k, k * eta * omega / refs[part as usize]),
        }
    }

    /// Effective loss factor of a component at frequency `omega` (for decay estimates).
    pub(crate) fn effective_loss(&self, eta: f64, part: Part, omega: f64) -> f64 {
        match self.viscous_ref {
            None => eta,
            Some(refs) => eta * omega.abs() / refs[part as usize],
        }
    }

    pub(crate) fn name(&self) -> &'static str {
        if self.viscous_ref.is_some() {
            "viscous"
        } else {
            "hysteretic"
        }
    }
}
