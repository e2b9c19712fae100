//! An independent time-domain finite-element solver of the same train–track–bridge model, for
//! cross-checking the periodic frequency-domain solver (method.md §7).
//!
//! # Model
//! A ring of `n` spans (the last joined to the first): Hermite (cubic) Euler–Bernoulli elements
//! for the continuous rail, for every free–free slab and for every free–free girder (girders of
//! neighbouring spans are not connected, slabs are not connected to each other); discrete
//! springs for fasteners, slab supports and bearings (bearings on rigid ground; without a
//! girder the supports or fasteners stand on rigid ground), at the centred positions of
//! method.md §1. Consistent mass matrices. Damping is the **viscous** model
//! `k(1 + iωη/ω_ref)`: a dashpot `c = η·k/ω_ref` beside every spring and a stiffness-proportional
//! damping matrix `η/ω_ref·K_e` for every beam element, with the per-component reference
//! frequencies of [`Design::viscous_references`]. A design with hysteretic damping is solved
//! with the viscous model and default references (a causal time-domain model cannot represent
//! hysteretic damping); [`TimeDomainInfo::converted_from_hysteretic`] says so.
//!
//! # Wheels
//! Every wheel is a mass `m_w` carrying its static load, on a linear Hertz spring `k_H` that
//! never loses contact, moving at the train speed over the irregular rail head
//! `z(x) = Σ A·cos(2π·q·x/L + φ)` (`x` from each girder's left end). A wheel inside a rail
//! element loads it through the cubic shape functions; the element's exact interior
//! flexibility `h³ξ³(1−ξ)³/(3·EI_r)` is added to the contact compliance, which removes the
//! false stiffness ripple at the element-passing frequency (method.md §7).
//!
//! # Integration
//! Newmark's average-acceleration rule (γ = ½, β = ¼) from the static equilibrium under the
//! static loads. The effective stiffness `K + (γ/βΔt)·C + (1/βΔt²)·M` is factored **once**:
//! with the unknowns numbered along the track it is banded, and the one rail element closing the
//! ring is a rank-4 Sherman–Morrison–Woodbury correction ([`band`]). Each step costs one banded
//! solve for the structure with the wheel forces unknown, plus the structure's response to unit
//! loads at the current wheel points (columns of the inverse, computed only when a wheel enters
//! a new element and cached for the wheels behind it), which gives the small `J×J`
//! wheel-coupling system that is solved exactly at every step; the same columns then add the
//! wheel forces' response to the structure, so a step costs one banded solve whatever the
//! number of wheels.
//!
//! # Steady state
//! The train starts at rest in static equilibrium. The girders under it at the start then ring
//! for a long time (a girder's first mode has η ≈ 0.05), so the results are taken from girders
//! the train reaches later, which were at rest when it arrived — exactly the steady state of an
//! endless viaduct (method.md §7, trap 2): the passage over span `P`, a lead-in of at least two
//! spans ahead of the start, and the wheel forces over one span period once every wheel is on
//! such a girder. The ring is made long enough that nothing travels round it during the run.

pub mod band;
pub mod compare;
pub mod estimate;
mod mesh;
mod results;
mod vehicle;
pub use results::pad_passage_spectra;

use crate::model::{Damping, Design, ResolvedReferences, ViscousReferences};
use crate::solve::Solution;
use crate::vehicle::CarPoint;
use mesh::RingModel;
use serde::Serialize;
use std::collections::HashMap;

/// Numerical settings of the time-domain solver. The defaults are chosen so that halving the
/// element sizes or the time step changes no reported maximum of the paper's cases by more than
/// about 0.5 % (see the convergence tests).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TimeDomainSettings {
    /// Rail elements per fastener bay (even). `None` (default): the rail element is at most
    /// `0.4/β`, `β = (k_rp/(4·EI_r·d_rp))^{1/4}` the decay wavenumber of the rail on its
    /// fasteners, with at least two elements per bay: two for the paper's tracks (βd ≈ 0.76),
    /// four for the Sheng case (βd ≈ 1.3), whose sleeper-passing harmonics need them.
    pub rail_elements_per_bay: Option<usize>,
    /// Longest slab or girder element, m (default 0.6).
    pub max_element_length: f64,
    /// Time steps per period of the highest excitation frequency (the dominant irregularity
    /// `c/λ` or the fastener passing frequency `c/d_rp`, whichever is higher); default 48.
    pub steps_per_cycle: f64,
    /// Shortest lead-in from the train's start to the observed span, m (default 20; at least two
    /// spans are always used).
    pub min_lead_in: f64,
    /// Margin of track behind the train at the start and ahead of it at the end, m (default 20;
    /// at least one span).
    pub min_margin: f64,
    /// The recorded passage goes on after the last wheel has left the observed span until the
    /// slowest structural mode (the girder's first bending mode, or a slab's bounce) has decayed
    /// by this many dB (default 20: the tail left out holds 1 % of the ringing's energy, so
    /// band levels lose 0.04 dB), and at least one span.
    pub tail_decay_db: f64,
}

impl TimeDomainSettings {
    /// Rail elements per fastener bay for `design` (see [`Self::rail_elements_per_bay`]).
    pub fn rail_elements(&self, design: &Design) -> usize {
        let n = self.rail_elements_per_bay.unwrap_or_else(|| {
            let d = design.fastener_pitch();
            let beta =
                (design.fastener.stiffness / (4.0 * design.rail.bending_stiffness * d)).powf(0.25);
            (d * beta / 0.4).ceil() as usize
        });
        n.max(2).next_multiple_of(2)
    }

    /// The settings with every default resolved for `design`.
    fn resolved(&self, design: &Design) -> TimeDomainSettings {
        TimeDomainSettings {
            rail_elements_per_bay: Some(self.rail_elements(design)),
            ..*self
        }
    }
}

impl Default for TimeDomainSettings {
    fn default() -> Self {
        TimeDomainSettings {
            rail_elements_per_bay: None,
            max_element_length: 0.6,
            steps_per_cycle: 48.0,
            min_lead_in: 20.0,
            min_margin: 20.0,
            tail_decay_db: 20.0,
        }
    }
}

/// What the time-domain solver did, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeDomainInfo {
    /// Spans in the ring.
    pub ring_spans: usize,
    /// Index of the span whose passage is recorded.
    pub observed_span: usize,
    /// Rail element length, m.
    pub rail_element_length: f64,
    /// Longest slab or girder element, m (0 without slabs and girders).
    pub max_lower_element_length: f64,
    /// Time step, s.
    pub time_step: f64,
    /// Time steps taken.
    pub steps: usize,
    /// Simulated time, s.
    pub duration: f64,
    /// Unknowns of the structure.
    pub dofs: usize,
    /// Half-bandwidth of the factored matrix.
    pub bandwidth: usize,
    /// Distance the leading wheel travels before the recorded passage starts, m.
    pub lead_in: f64,
    /// Whether the design's hysteretic damping was replaced by the viscous model with default
    /// reference frequencies.
    pub converted_from_hysteretic: bool,
    /// Reference frequencies of the viscous model, Hz.
    pub references: ResolvedReferences,
}

/// The time-domain solver's diagnostic codes: the `code(…)` of [`TimeDomainError`]'s variants
/// (documented in docs/input-reference.md, "Solver errors").
pub mod code {
    crate::diag::codes! {
        NOT_POSITIVE_DEFINITE = "trackcheck::timedomain::not_positive_definite",
            "a time-domain structure matrix is not positive definite (a part of the structure is not held by springs)";
        NON_FINITE = "trackcheck::timedomain::non_finite",
            "the time-domain solution became NaN or infinite";
        NO_TRAIN = "trackcheck::timedomain::no_train",
            "the time-domain solver was given no wheel or no speed";
    }
}
pub use code::CODES;

/// Why the time-domain solver failed.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum TimeDomainError {
    /// A structure matrix is not positive definite.
    #[error("the time-domain {what} matrix is not positive definite (pivot {pivot})")]
    #[diagnostic(
        code(trackcheck::timedomain::not_positive_definite),
        help(
            "every part of the structure must be held by springs; check for zero or negative stiffnesses or masses"
        )
    )]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// Failing pivot.
        pivot: usize,
    },
    /// The wheel-coupling system was singular or a result became non-finite.
    #[error("the time-domain solution became non-finite at t = {time:.4} s")]
    #[diagnostic(
        code(trackcheck::timedomain::non_finite),
        help(
            "check the design for extreme parameter values (stiffness or mass ratios beyond 1e12)"
        )
    )]
    NonFinite {
        /// Simulated time, s.
        time: f64,
    },
    /// The design has no wheel or no speed.
    #[error("the time-domain solver needs at least one wheel and a positive speed")]
    #[diagnostic(code(trackcheck::timedomain::no_train))]
    NoTrain,
}

/// The design as the time-domain solver treats it: viscous damping (defaults if the design is
/// hysteretic). Returns the design and whether it was converted.
pub fn viscous_design(design: &Design) -> (Design, bool) {
    let mut d = design.clone();
    let converted = matches!(design.damping, Damping::Hysteretic);
    if converted {
        d.damping = Damping::Viscous(ViscousReferences::default());
    }
    (d, converted)
}

/// Geometry and timing of one run.
#[derive(Debug, Clone, Copy)]
struct Layout {
    /// Steps per span period `T`.
    n_t: usize,
    /// Time step, s.
    dt: f64,
    /// Leading wheel at step 0: `i0·dx`, `dx = L/n_t`.
    i0: usize,
    /// Observed span.
    p: usize,
    /// First and last recorded step of the passage.
    pass: (usize, usize),
    /// First step of the wheel-force period.
    wheel0: usize,
    /// Last step.
    end: usize,
    /// Ring spans.
    spans: usize,
    /// Lead-in distance, m.
    lead_in: f64,
}

fn layout(design: &Design, s: &TimeDomainSettings) -> Layout {
    let l = design.span;
    let c = design.train.speed;
    let t = l / c;
    let f_hi = design
        .excitation_frequency()
        .max(c / design.fastener_pitch());
    let n_t = (t * f_hi * s.steps_per_cycle).ceil().max(8.0) as usize;
    let dt = t / n_t as f64;
    let dx = l / n_t as f64;
    let train_len = -design.train.wheels.last().map_or(0.0, |w| w.offset);
    let margin = s.min_margin.max(l);
    let lead_min = s.min_lead_in.max(2.0 * l);
    let pre = l.max(10.0);
    let post = l
        .max(10.0)
        .max(c * s.tail_decay_db / 20.0 * std::f64::consts::LN_10 / slowest_decay_rate(design));
    let i0 = ((margin + train_len) / dx).ceil() as usize;
    let x0 = i0 as f64 * dx;
    let p = ((x0 + lead_min) / l).ceil() as usize;
    let step_at = |x: f64| (x - x0) / dx;
    let pass0 = step_at(p as f64 * l - pre).ceil().max(1.0) as usize;
    let pass1 = step_at((p + 1) as f64 * l + train_len + post).floor() as usize;
    let q = p + (train_len / l - 1e-9).ceil().max(0.0) as usize;
    let wheel0 = q * n_t - i0;
    let end = pass1.max(wheel0 + n_t);
    let x_end = x0 + end as f64 * dx;
    let spans = ((x_end + margin) / l).ceil() as usize;
    Layout {
        n_t,
        dt,
        i0,
        p,
        pass: (pass0, pass1),
        wheel0,
        end,
        spans,
        lead_in: p as f64 * l - pre - x0,
    }
}

/// Decay rate `σ = π·f·η(f)` (amplitude `e^{−σt}`) of the slowest structural mode: the
/// girder's first bending mode, and a slab's bounce on its supports, with the viscous loss
/// factor `η(f) = η·f/f_ref` of the component that damps it; 1/s.
fn slowest_decay_rate(design: &Design) -> f64 {
    let refs = design.viscous_references().expect("viscous design");
    let mut sigma = f64::INFINITY;
    if let (Some(f), Some(g)) = (design.girder_first_mode(), design.effective_girder()) {
        sigma = sigma.min(std::f64::consts::PI * f * g.beam.loss_factor * f / refs.girder);
    }
    if let (Some(f), Some(sp)) = (design.slab_bounce_frequency(), design.support) {
        sigma = sigma.min(std::f64::consts::PI * f * sp.loss_factor * f / refs.support);
    }
    if sigma.is_finite() && sigma > 0.0 {
        sigma
    } else {
        f64::INFINITY
    }
}

/// A column of the inverse effective stiffness, kept only where it is significant: its entries
/// decay exponentially away from the loaded unknown, and those below 10⁻¹⁸ of the largest
/// (far below the rounding of the solve itself) are dropped, so that adding a wheel's response
/// costs the column's reach, not the model's size.
struct Column {
    lo: usize,
    vals: Vec<f64>,
}

impl Column {
    fn new(full: Vec<f64>) -> Column {
        let big = full.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let keep = |v: &f64| v.abs() > 1e-18 * big;
        let lo = full.iter().position(keep).unwrap_or(0);
        let hi = full.iter().rposition(keep).map_or(lo, |i| i + 1);
        Column {
            lo,
            vals: full[lo..hi].to_vec(),
        }
    }

    fn get(&self, i: usize) -> f64 {
        i.checked_sub(self.lo)
            .and_then(|k| self.vals.get(k))
            .copied()
            .unwrap_or(0.0)
    }
}

/// Time histories recorded during a run.
struct Records {
    /// Per wheel: contact force and rail displacement under the wheel over one period.
    wheel_force: Vec<Vec<f64>>,
    wheel_rail: Vec<Vec<f64>>,
    wheel_girder: Option<Vec<Vec<f64>>>,
    /// Per fastener of the observed span.
    fastener: Vec<Vec<f64>>,
    slab: Option<Vec<Vec<f64>>>,
    girder_w: Option<Vec<f64>>,
    girder_a: Option<Vec<f64>>,
    bearings: Option<[Vec<f64>; 2]>,
    /// Per car of a sprung train, over the wheel-force period: car-body acceleration at
    /// [`CarPoint::ALL`], bogie accelerations, suspension element forces.
    cars: Vec<CarRecord>,
    /// Largest relative residual of the checked steps.
    residual: f64,
}

/// One car's records over one span period.
struct CarRecord {
    body: [Vec<f64>; 3],
    bogie: [Vec<f64>; 2],
    elements: [Vec<f64>; 6],
}

/// Solves `design` in the time domain with the given settings.
pub fn solve(
    design: &Design,
    settings: &TimeDomainSettings,
) -> Result<(Solution, TimeDomainInfo), TimeDomainError> {
    solve_with_progress(design, settings, &|_| {})
}

/// [`solve`], calling `progress` with the fraction of the time steps done (0 to 1, about a
/// hundred times over the integration; the library never prints).
pub fn solve_with_progress(
    design: &Design,
    settings: &TimeDomainSettings,
    progress: &dyn Fn(f64),
) -> Result<(Solution, TimeDomainInfo), TimeDomainError> {
    if design.train.wheels.is_empty() || design.train.speed.is_nan() || design.train.speed <= 0.0 {
        return Err(TimeDomainError::NoTrain);
    }
    let (design, converted) = viscous_design(design);
    let refs = design
        .viscous_references()
        .expect("viscous damping after conversion");
    let settings = settings.resolved(&design);
    let lay = layout(&design, &settings);
    let model = mesh::build(&design, &refs, &settings, lay.spans);
    let rec = integrate(&design, &model, &lay, progress)?;
    let info = TimeDomainInfo {
        ring_spans: lay.spans,
        observed_span: lay.p,
        rail_element_length: model.rail_h,
        max_lower_element_length: model.max_lower_element,
        time_step: lay.dt,
        steps: lay.end,
        duration: lay.end as f64 * lay.dt,
        dofs: model.dofs,
        bandwidth: model.k.band.bandwidth(),
        lead_in: lay.lead_in,
        converted_from_hysteretic: converted,
        references: refs,
    };
    let sol = results::assemble(&design, &lay, &model, rec, &info);
    Ok((sol, info))
}

/// Static rail and structure displacements under downward point loads `(x, W)` on the rail, at
/// ring positions `x` of a ring of `spans` spans; returns the displacement under each load
/// (including the element's interior flexibility) and the full displacement vector with the
/// model (for closed-form checks).
pub fn static_deflection(
    design: &Design,
    settings: &TimeDomainSettings,
    spans: usize,
    loads: &[(f64, f64)],
) -> Result<StaticResult, TimeDomainError> {
    let (design, _) = viscous_design(design);
    let refs = design.viscous_references().expect("viscous");
    let settings = settings.resolved(&design);
    let model = mesh::build(&design, &refs, &settings, spans);
    let solver = model
        .k
        .factor()
        .map_err(|pivot| TimeDomainError::NotPositiveDefinite {
            what: "static stiffness",
            pivot,
        })?;
    let mut u = vec![0.0; model.dofs];
    let pts: Vec<_> = loads.iter().map(|&(x, _)| model.rail_point(x)).collect();
    for (rp, &(_, w)) in pts.iter().zip(loads) {
        for k in 0..4 {
            u[rp.dofs[k]] += rp.n[k] * w;
        }
    }
    solver.solve_in_place(&mut u);
    let under = pts
        .iter()
        .zip(loads)
        .map(|(rp, &(_, w))| (0..4).map(|k| rp.n[k] * u[rp.dofs[k]]).sum::<f64>() + rp.flex * w)
        .collect();
    let zeros = vec![0.0; model.dofs];
    let girder_mid = model
        .probes
        .iter()
        .map(|p| p.girder_mid.map(|d| u[d]))
        .collect();
    let bearings = model
        .probes
        .iter()
        .map(|p| {
            p.bearings
                .map(|b| [b[0].force(&u, &zeros), b[1].force(&u, &zeros)])
        })
        .collect();
    Ok(StaticResult {
        under_load: under,
        girder_mid,
        bearings,
    })
}

/// Result of [`static_deflection`].
#[derive(Debug, Clone)]
pub struct StaticResult {
    /// Rail displacement under each load, m.
    pub under_load: Vec<f64>,
    /// Girder mid-span displacement of every span, m.
    pub girder_mid: Vec<Option<f64>>,
    /// Bearing reactions of every span, N.
    pub bearings: Vec<Option<[f64; 2]>>,
}

/// The irregularity at ring position `x` (upward positive), m.
fn irregularity(design: &Design, x: f64) -> f64 {
    let xs = x.rem_euclid(design.span);
    design
        .irregularity
        .harmonics
        .iter()
        .map(|h| {
            h.amplitude
                * (2.0 * std::f64::consts::PI * h.order as f64 * xs / design.span + h.phase).cos()
        })
        .sum()
}

fn integrate(
    design: &Design,
    model: &RingModel,
    lay: &Layout,
    progress: &dyn Fn(f64),
) -> Result<Records, TimeDomainError> {
    let n = model.dofs;
    let dt = lay.dt;
    let dx = design.span / lay.n_t as f64;
    let (a0, a1, a2) = (4.0 / (dt * dt), 2.0 / dt, 4.0 / dt);
    let wheels = &design.train.wheels;
    let nw = wheels.len();
    let mw = design.train.wheel_mass;
    let kh = design.train.contact_stiffness;
    let pos = |step: usize, j: usize| (lay.i0 + step) as f64 * dx + wheels[j].offset;

    // Static equilibrium under the static loads. A structure may have a mode without static
    // stiffness that the vertical loads do not excite (a sleeper on one central support
    // rocks freely); then the start uses `K + ε·M` with ε = (2π·0.1 Hz)², which changes the
    // static deflection of a mode at frequency f by (0.1 Hz/f)², and only seeds the transient
    // that the lead-in lets die out.
    let ks = match model.k.factor() {
        Ok(s) => s,
        Err(_) => {
            let eps = (2.0 * std::f64::consts::PI * 0.1_f64).powi(2);
            model
                .k
                .combine(1.0, &model.m, eps)
                .factor()
                .map_err(|pivot| TimeDomainError::NotPositiveDefinite {
                    what: "static stiffness",
                    pivot,
                })?
        }
    };
    let mut u = vec![0.0; n];
    let mut pts: Vec<mesh::RailPoint> = (0..nw).map(|j| model.rail_point(pos(0, j))).collect();
    for (rp, w) in pts.iter().zip(wheels) {
        for k in 0..4 {
            u[rp.dofs[k]] += rp.n[k] * w.load;
        }
    }
    ks.solve_in_place(&mut u);
    drop(ks);
    let mut v = vec![0.0; n];
    let mut acc = vec![0.0; n];
    let rail_at = |u: &[f64], rp: &mesh::RailPoint| -> f64 {
        (0..4).map(|k| rp.n[k] * u[rp.dofs[k]]).sum::<f64>()
    };
    let mut y: Vec<f64> = (0..nw)
        .map(|j| {
            let rp = &pts[j];
            let kc = 1.0 / (1.0 / kh + rp.flex);
            wheels[j].load / kc + rail_at(&u, rp) - irregularity(design, pos(0, j))
        })
        .collect();
    let mut yd = vec![0.0; nw];
    let mut ydd = vec![0.0; nw];
    let loads: Vec<f64> = wheels.iter().map(|w| w.load).collect();
    let y_static = y.clone();
    let mut cars = match &design.train.vehicle {
        Some(v) => Some(
            vehicle::Cars::new(v, nw / crate::vehicle::WHEELS, dt)
                .ok_or(TimeDomainError::NonFinite { time: 0.0 })?,
        ),
        None => None,
    };

    // Effective stiffness, factored once.
    let keff = model
        .k
        .combine(1.0, &model.c, a1)
        .combine(1.0, &model.m, a0);
    let solver = keff
        .factor()
        .map_err(|pivot| TimeDomainError::NotPositiveDefinite {
            what: "effective stiffness",
            pivot,
        })?;

    let probes = &model.probes[lay.p];
    let npass = lay.pass.1 + 1 - lay.pass.0;
    let nf = probes.fasteners.len();
    let mut rec = Records {
        wheel_force: vec![Vec::with_capacity(lay.n_t); nw],
        wheel_rail: vec![Vec::with_capacity(lay.n_t); nw],
        wheel_girder: design
            .girder
            .is_some()
            .then(|| vec![Vec::with_capacity(lay.n_t); nw]),
        fastener: vec![Vec::with_capacity(npass); nf],
        slab: probes
            .slab_under_fastener
            .as_ref()
            .map(|s| vec![Vec::with_capacity(npass); s.len()]),
        girder_w: probes.girder_mid.map(|_| Vec::with_capacity(npass)),
        girder_a: probes.girder_mid.map(|_| Vec::with_capacity(npass)),
        bearings: probes
            .bearings
            .map(|_| [Vec::with_capacity(npass), Vec::with_capacity(npass)]),
        cars: (0..cars.as_ref().map_or(0, |c| c.count()))
            .map(|_| CarRecord {
                body: std::array::from_fn(|_| Vec::with_capacity(lay.n_t)),
                bogie: std::array::from_fn(|_| Vec::with_capacity(lay.n_t)),
                elements: std::array::from_fn(|_| Vec::with_capacity(lay.n_t)),
            })
            .collect(),
        residual: 0.0,
    };

    // Columns of the inverse effective stiffness for the unknowns of rail nodes under wheels.
    let mut columns: HashMap<u64, [Column; 2]> = HashMap::new();
    let mut keys = vec![0u64; nw];
    let mut rhs = vec![0.0; n];
    let mut x1 = vec![0.0; n];
    let mut x2 = vec![0.0; n];
    let mut u_new = vec![0.0; n];
    let mut hmat = vec![0.0; nw * nw];
    let mut pvec = vec![0.0; nw];
    let mut kc = vec![0.0; nw];
    let residual_every = (lay.end / 8).max(1);

    let report_every = (lay.end / 100).max(1);
    for step in 1..=lay.end {
        if step % report_every == 0 {
            progress(step as f64 / lay.end as f64);
        }
        // Newmark right side with the wheel forces left out.
        for i in 0..n {
            x1[i] = a0 * u[i] + a2 * v[i] + acc[i];
            x2[i] = a1 * u[i] + v[i];
        }
        model.mass_damping_product(&x1, &x2, &mut rhs);
        let rhs_copy = (step % residual_every == 0).then(|| rhs.clone());
        u_new.copy_from_slice(&rhs);
        solver.solve_in_place(&mut u_new);

        // Wheel points at the new time. Columns of the inverse are cached by the unwrapped
        // index of their rail node, so that every wheel of the train reuses the columns the
        // wheels ahead of it computed; a column is dropped once the last wheel has passed.
        let mut min_key = u64::MAX;
        for j in 0..nw {
            let (key, rp) = model.rail_point_unwrapped(pos(step, j));
            keys[j] = key;
            min_key = min_key.min(key);
            pts[j] = rp;
            kc[j] = 1.0 / (1.0 / kh + rp.flex);
        }
        columns.retain(|&key, _| key >= min_key);
        for &kj in &keys {
            for key in [kj, kj + 1] {
                columns.entry(key).or_insert_with(|| {
                    let make = |d: usize| {
                        let mut col = vec![0.0; n];
                        col[d] = 1.0;
                        solver.solve_in_place(&mut col);
                        Column::new(col)
                    };
                    let [dw, dth] = model.rail_dofs[(key % model.rail_nodes as u64) as usize];
                    [make(dw), make(dth)]
                });
            }
        }
        let col = |l: usize, b: usize| -> &Column { &columns[&(keys[l] + (b / 2) as u64)][b % 2] };
        if let Some(c) = cars.as_mut() {
            c.predict();
        }
        // Wheel-coupling system (D + H)·P = r.
        for j in 0..nw {
            for l in 0..nw {
                let mut s = 0.0;
                for b in 0..4 {
                    let cl = col(l, b);
                    let nl = pts[l].n[b];
                    for a in 0..4 {
                        s += pts[j].n[a] * nl * cl.get(pts[j].dofs[a]);
                    }
                }
                hmat[j * nw + l] = s;
            }
            // The wheel's predicted displacement and its compliance: an unsprung mass, or the
            // wheel block of its car's Newmark system.
            let predicted = match cars.as_ref() {
                Some(c) => {
                    let car = j / crate::vehicle::WHEELS * crate::vehicle::WHEELS;
                    hmat[j * nw + j] += 1.0 / kc[j];
                    for l in car..car + crate::vehicle::WHEELS {
                        hmat[j * nw + l] += c.compliance(j, l);
                    }
                    y_static[j] + c.wheel_prediction(j, &loads)
                }
                None => {
                    hmat[j * nw + j] += 1.0 / (mw * a0) + 1.0 / kc[j];
                    let q = wheels[j].load + mw * (a0 * y[j] + a2 * yd[j] + ydd[j]);
                    q / (mw * a0)
                }
            };
            pvec[j] = predicted + irregularity(design, pos(step, j)) - rail_at(&u_new, &pts[j]);
        }
        if !band::solve_dense(&mut hmat, &mut pvec) {
            return Err(TimeDomainError::NonFinite {
                time: step as f64 * dt,
            });
        }
        // Structure at the new time: the response to the wheel forces from the columns.
        for l in 0..nw {
            for b in 0..4 {
                let c = col(l, b);
                let f = pvec[l] * pts[l].n[b];
                for (ui, ci) in u_new[c.lo..c.lo + c.vals.len()].iter_mut().zip(&c.vals) {
                    *ui += f * ci;
                }
            }
        }
        if step % residual_every == 0 {
            let mut r = rhs_copy.expect("kept for the residual check");
            for l in 0..nw {
                for b in 0..4 {
                    r[pts[l].dofs[b]] += pvec[l] * pts[l].n[b];
                }
            }
            let norm = r.iter().map(|x| x * x).sum::<f64>().sqrt();
            let mut ku = vec![0.0; n];
            keff.mul_add(&u_new, &mut ku);
            let res = ku
                .iter()
                .zip(&r)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            rec.residual = rec.residual.max(res / norm.max(f64::MIN_POSITIVE));
        }
        // Newmark updates.
        for i in 0..n {
            let an = a0 * (u_new[i] - u[i]) - a2 * v[i] - acc[i];
            v[i] += 0.5 * dt * (acc[i] + an);
            acc[i] = an;
            u[i] = u_new[i];
        }
        for j in 0..nw {
            let yn = pvec[j] / kc[j] + rail_at(&u, &pts[j]) - irregularity(design, pos(step, j));
            let an = a0 * (yn - y[j]) - a2 * yd[j] - ydd[j];
            yd[j] += 0.5 * dt * (ydd[j] + an);
            ydd[j] = an;
            y[j] = yn;
        }
        if !pvec.iter().all(|p| p.is_finite()) {
            return Err(TimeDomainError::NonFinite {
                time: step as f64 * dt,
            });
        }
        if let Some(c) = cars.as_mut() {
            c.update(&pvec, &loads);
        }

        // Records.
        if step >= lay.wheel0 && step < lay.wheel0 + lay.n_t {
            if let Some(c) = cars.as_ref() {
                for (i, r) in rec.cars.iter_mut().enumerate() {
                    for (h, p) in r.body.iter_mut().zip(CarPoint::ALL) {
                        h.push(c.body_acceleration(i, p));
                    }
                    for (b, h) in r.bogie.iter_mut().enumerate() {
                        h.push(c.bogie_acceleration(i, b));
                    }
                    for (e, h) in r.elements.iter_mut().enumerate() {
                        h.push(c.element_force(i, e));
                    }
                }
            }
            for j in 0..nw {
                rec.wheel_force[j].push(pvec[j]);
                rec.wheel_rail[j].push(rail_at(&u, &pts[j]) + pts[j].flex * pvec[j]);
                if let Some(g) = rec.wheel_girder.as_mut() {
                    g[j].push(
                        model
                            .girder_displacement_at(&u, pos(step, j))
                            .unwrap_or(0.0),
                    );
                }
            }
        }
        if step >= lay.pass.0 && step <= lay.pass.1 {
            for (h, s) in rec.fastener.iter_mut().zip(&probes.fasteners) {
                h.push(s.force(&u, &v));
            }
            if let (Some(hs), Some(ds)) = (rec.slab.as_mut(), probes.slab_under_fastener.as_ref()) {
                for (h, &d) in hs.iter_mut().zip(ds) {
                    h.push(u[d]);
                }
            }
            if let Some(d) = probes.girder_mid {
                rec.girder_w.as_mut().expect("girder").push(u[d]);
                rec.girder_a.as_mut().expect("girder").push(acc[d]);
            }
            if let (Some(hb), Some(b)) = (rec.bearings.as_mut(), probes.bearings.as_ref()) {
                hb[0].push(b[0].force(&u, &v));
                hb[1].push(b[1].force(&u, &v));
            }
        }
    }
    Ok(rec)
}
