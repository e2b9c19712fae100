//! The validated design model: plain, unit-explicit structural data in SI units.
//!
//! Everything here has passed validation (`crate::input`): stiffnesses, masses and lengths are
//! positive, loss factors lie in `[0, 2)`, the fastener bays tile the span, slabs fit their bays,
//! supports and fasteners lie on their slab, bearings lie on the girder, wheel offsets are sorted
//! (leading wheel first, offsets `≤ 0`), and irregularity harmonics are `L`-periodic. The solver
//! relies on these invariants and does not re-check them.
//!
//! This module owns no I/O, no serde spans and no defaults policy beyond documented constants.

use serde::{Deserialize, Serialize};

/// Kind of track, which decides the layers of the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrackKind {
    /// Rail fastened directly to the girder (the paper's double-block ballastless track): the
    /// slab's bending stiffness and mass, if given, are merged into the girder.
    DirectFixation,
    /// Rail on fasteners on discontinuous slabs on discrete supports on the girder.
    FloatingSlab,
    /// Verification kind of Sheng et al. 2007: sleepers as short rigid slabs on ballast springs,
    /// usually on rigid ground, with a cell of one sleeper bay.
    Sleeper,
}

impl TrackKind {
    /// The kebab-case name used in design files.
    pub fn as_str(self) -> &'static str {
        match self {
            TrackKind::DirectFixation => "direct-fixation",
            TrackKind::FloatingSlab => "floating-slab",
            TrackKind::Sleeper => "sleeper",
        }
    }
}

/// An Euler–Bernoulli beam's section properties.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Beam {
    /// Bending stiffness `EI`, N·m².
    pub bending_stiffness: f64,
    /// Mass per unit length, kg/m.
    pub mass_per_length: f64,
    /// Loss factor η (hysteretic) or the loss factor matched at the reference frequency
    /// (viscous), dimensionless.
    pub loss_factor: f64,
}

/// Rail fasteners (rail pads). Values are for the merged two-rail model: one "fastener" is the
/// pair of rail seats at one sleeper position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fastener {
    /// Vertical stiffness of the pair of rail seats, N/m.
    pub stiffness: f64,
    /// Loss factor, dimensionless.
    pub loss_factor: f64,
    /// Spacing `d_rp`, m.
    pub spacing: f64,
    /// Fasteners per slab bay `n_rp` (for direct fixation: per span, `L/d_rp`).
    pub per_slab: usize,
    /// Fastener type name, for reports (for example `WJ-7B`).
    pub type_name: String,
    /// Minimum clip installation (toe) force per rail seat, N, if known.
    pub clip_force_per_seat: Option<f64>,
}

/// Slabs (floating slab track) or sleepers (sleeper kind); for direct fixation the slab whose
/// properties are merged into the girder.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Slab {
    /// Section properties of one slab.
    pub beam: Beam,
    /// Slab length `l_s`, m (may be shorter than its bay `n_rp·d_rp`).
    pub length: f64,
    /// Slabs per span `n_s`.
    pub count: usize,
}

/// Discrete supports under each slab (rubber pads, steel springs, ballast).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SlabSupport {
    /// Stiffness of one support (summed across the track), N/m.
    pub stiffness: f64,
    /// Loss factor, dimensionless.
    pub loss_factor: f64,
    /// Spacing `d_sp`, m.
    pub spacing: f64,
    /// Supports per slab `n_sp`, placed symmetrically about the slab centre.
    pub per_slab: usize,
}

/// Elastic bearings, two per girder, on rigid ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bearing {
    /// Stiffness of one bearing, N/m.
    pub stiffness: f64,
    /// Loss factor, dimensionless.
    pub loss_factor: f64,
    /// Distance of each bearing from its girder end `d_bp`, m.
    pub offset: f64,
}

/// A simply supported girder of one span on two bearings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Girder {
    /// Girder section (without the slab; see [`Design::effective_girder`]).
    pub beam: Beam,
    /// Its bearings.
    pub bearing: Bearing,
}

/// One moving wheel of the merged two-rail model.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Wheel {
    /// Offset behind the leading wheel, m (`0` for the leading wheel, negative behind it).
    pub offset: f64,
    /// Static load carried by this wheel position in the merged model (the axle load), N.
    pub load: f64,
}

/// The train: wheels, contact, speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Train {
    /// Train preset name, if the wheels came from one.
    pub name: Option<String>,
    /// Wheels, leading first, offsets strictly decreasing.
    pub wheels: Vec<Wheel>,
    /// Unsprung mass of one wheel position `m_w`, kg.
    pub wheel_mass: f64,
    /// Linearised Hertz contact stiffness `k_H`, N/m.
    pub contact_stiffness: f64,
    /// Speed `c`, m/s.
    pub speed: f64,
    /// The sprung car of every four wheels; `None`: every wheel is an unsprung mass under a
    /// constant load (the paper's model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicle: Option<Vehicle>,
}

/// One `L`-periodic harmonic of the rail-head irregularity,
/// `z(x) = amplitude · cos(2π·order·x/L + phase)` (upward bump positive, `x` from the left end
/// of the girder).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Number of wavelengths per span, `L/λ` (≥ 1).
    pub order: u32,
    /// Cosine amplitude, m.
    pub amplitude: f64,
    /// Phase, rad.
    pub phase: f64,
}

/// Rail-head irregularity as a Fourier series over one span (empty: smooth rail).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct Irregularity {
    /// The harmonics.
    pub harmonics: Vec<Harmonic>,
}

/// Every realisation of a random (spectrum) or measured (profile) irregularity: the load
/// cases that share everything but the irregularity. The solver sets the structure up once and
/// solves each realisation as a right-hand side (`crate::solve::solve_realisations`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Realisations {
    /// What they are, for reports (for example `german-low, 1–30 m, seed 1`).
    pub origin: String,
    /// The realisations, each a set of cell harmonics; at least one.
    pub cases: Vec<Irregularity>,
}

/// Reference frequencies (Hz) of the viscous damping model, per component; `None` takes the
/// documented default (girder: first bending mode; slab: bounce on its supports; rail,
/// fasteners, supports and bearings: `c/λ` of the dominant irregularity, or the fastener passing
/// frequency `c/d_rp` for a smooth rail).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct ViscousReferences {
    /// Rail, Hz.
    pub rail: Option<f64>,
    /// Fasteners, Hz.
    pub fastener: Option<f64>,
    /// Slabs, Hz.
    pub slab: Option<f64>,
    /// Slab supports, Hz.
    pub support: Option<f64>,
    /// Girder, Hz.
    pub girder: Option<f64>,
    /// Bearings, Hz.
    pub bearing: Option<f64>,
}

/// Damping model applied to every stiffness and bending stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case", tag = "model")]
pub enum Damping {
    /// `k(1 + iη·sgn ω)`: the paper's, frequency independent, not causal.
    #[default]
    Hysteretic,
    /// `k(1 + iωη/ω_ref)`: causal, matched to η at the reference frequency.
    Viscous(ViscousReferences),
}

/// What to observe besides the standard results.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Observe {
    /// Position in the span of the fastener whose history is reported, m; `None`: the first
    /// fastener at or past mid-span.
    pub fastener_position: Option<f64>,
}

/// Numerical settings of the periodic solver. Defaults are documented on each field and chosen
/// so that doubling any of them changes no reported maximum by more than 0.5 %.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SolverSettings {
    /// Ring size `n_B` (spans in the equivalent ring; the ω grid step is `Ω₀/n_B`).
    /// `None`: chosen from the slowest modal decay of the lower structure (default).
    pub ring_spans: Option<usize>,
    /// The analysis band, Hz (default 200): the wheel/rail force harmonics are kept at least up
    /// to it, and band levels and spectra end at it.
    pub max_frequency: f64,
    /// Fastener-passing harmonics the wheel/rail force keeps whatever the speed (default 4): the
    /// grid's highest harmonic is at least `(m + ½)·N` (`N` fasteners per cell), the `m`-th
    /// harmonic of the fastener-passing ripple and half a harmonic beyond (method.md §4).
    pub passing_harmonics: usize,
    /// Wavenumber cut-off as a multiple of the fastener passing wavenumber `2π/d_rp`; `None`
    /// (default): half-way above the fastener-passing harmonics of the grid, up to the
    /// `(m + 2)`-th ([`SolverSettings::wavenumber_factor_for`]).
    pub wavenumber_factor: Option<f64>,
    /// Extra subdivision of every beam element of the lower structure (default 1: nodes only at
    /// fasteners, supports, bearings and ends; the exact dynamic stiffness needs no more).
    pub beam_subdivision: usize,
    /// Relative residual at which the iterative wheel-force solve stops (default 1e-7).
    pub tolerance: f64,
    /// Iteration limit of the wheel-force solve (default 300).
    pub max_iterations: usize,
}

impl Default for SolverSettings {
    fn default() -> Self {
        SolverSettings {
            ring_spans: None,
            max_frequency: 200.0,
            passing_harmonics: 4,
            wavenumber_factor: None,
            beam_subdivision: 1,
            tolerance: 1e-7,
            max_iterations: 300,
        }
    }
}

impl SolverSettings {
    /// The highest force harmonic these settings ask of a grid with span frequency `f0` (Hz)
    /// and `n` fasteners per cell, before the irregularity's own orders:
    /// `max(⌈f_max/f₀⌉, ⌈(m + ½)·N⌉)`, in floating point (the cost model saturates it).
    pub fn force_harmonics(&self, f0: f64, n: usize) -> f64 {
        let passing = ((self.passing_harmonics as f64 + 0.5) * n as f64).ceil();
        self.band_harmonics(f0).max(passing)
    }

    /// The harmonics of the analysis band at span frequency `f0` (Hz): `⌈f_max/f₀⌉`, in
    /// floating point. The grid's top is reckoned from it (method.md §3, "The grid's top").
    pub fn band_harmonics(&self, f0: f64) -> f64 {
        (self.max_frequency / f0).ceil()
    }

    /// The wavenumber factor of a grid whose highest harmonic is `k` on `n` fasteners per cell:
    /// the one set, else `min(⌊K/N⌋, m + 2) + ½` and at least 3 (`m` the passing harmonics).
    /// The fastener-passing harmonic `k = jN` is carried by the wavenumbers up to `j·2π/d`, so a
    /// cut-off on it truncates it; the factor lies half-way between two passing harmonics, above
    /// every one the grid holds up to the `(m + 2)`-th (method.md §4, "Fastener-passing harmonics
    /// and the cut-offs").
    pub fn wavenumber_factor_for(&self, k: f64, n: usize) -> f64 {
        self.wavenumber_factor.unwrap_or_else(|| {
            let held = (k / n.max(1) as f64).floor();
            let resolved = held.min(self.passing_harmonics as f64 + 2.0);
            (resolved + 0.5).max(3.0)
        })
    }
}

/// A validated design: one candidate track on one bridge, with its train.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Design {
    /// Design name (the file's `name:`, else the file stem).
    pub name: String,
    /// Free-text description for reports.
    pub description: Option<String>,
    /// Track kind.
    pub kind: TrackKind,
    /// Length of one periodic cell `L` (the girder span, or one sleeper bay on rigid ground), m.
    pub span: f64,
    /// Both rails merged.
    pub rail: Beam,
    /// Fasteners.
    pub fastener: Fastener,
    /// Slabs or sleepers (`None` for direct fixation without slab data).
    pub slab: Option<Slab>,
    /// Supports under the slabs (`None` for direct fixation).
    pub support: Option<SlabSupport>,
    /// The girder on bearings; `None`: rigid ground in their place.
    pub girder: Option<Girder>,
    /// The train.
    pub train: Train,
    /// Rail-head irregularity. For a spectrum or profile design, its first realisation (so the
    /// single-case path solves realisation 0).
    pub irregularity: Irregularity,
    /// All realisations of a spectrum or profile irregularity; `None` for a deterministic one
    /// (`sine`, `harmonics`), whose one case is `irregularity`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub realisations: Option<Realisations>,
    /// Damping model.
    pub damping: Damping,
    /// Observation settings.
    pub observe: Observe,
    /// Solver settings.
    pub solver: SolverSettings,
}

impl Design {
    /// Number of fasteners per cell, `N = L/d_rp`.
    pub fn fasteners_per_cell(&self) -> usize {
        match (self.kind, self.slab) {
            (TrackKind::DirectFixation, _) | (_, None) => self.fastener.per_slab,
            (_, Some(s)) => s.count * self.fastener.per_slab,
        }
    }

    /// The fastener pitch the solvers use, `L/N`, m. Validation accepts a `fastener.spacing`
    /// within a relative 1e-6 of it; the cell holds exactly `N` fasteners, and the lattice sums
    /// on the fastener grid need `N·d = L` exactly (near Floquet resonance the lightly damped rail
    /// amplifies any mismatch).
    pub fn fastener_pitch(&self) -> f64 {
        self.span / self.fasteners_per_cell() as f64
    }

    /// Fastener positions in the cell, m: `(i + ½)·L/N`.
    pub fn fastener_positions(&self) -> Vec<f64> {
        let d = self.fastener_pitch();
        (0..self.fasteners_per_cell())
            .map(|i| (i as f64 + 0.5) * d)
            .collect()
    }

    /// The irregularity cases of this design: every realisation, or the one deterministic
    /// irregularity.
    pub fn irregularity_cases(&self) -> &[Irregularity] {
        match &self.realisations {
            Some(r) => &r.cases,
            None => std::slice::from_ref(&self.irregularity),
        }
    }

    /// Number of irregularity cases ([`Design::irregularity_cases`]): the realisations of a
    /// spectrum or profile, 1 for a deterministic irregularity.
    pub fn realisation_count(&self) -> usize {
        self.irregularity_cases().len()
    }

    /// This design with its own irregularity only (the first realisation of a spectrum or
    /// profile): what a single-case solve or the time-domain cross-check takes.
    pub fn first_case(&self) -> Design {
        Design {
            realisations: None,
            ..self.clone()
        }
    }

    /// Whether the slab layer is modelled (floating slab and sleeper kinds).
    pub fn has_slab_layer(&self) -> bool {
        self.kind != TrackKind::DirectFixation && self.slab.is_some() && self.support.is_some()
    }

    /// The girder as the solver sees it: for direct fixation the slab's bending stiffness and
    /// mass per length are added to the girder's (paper §2.2).
    pub fn effective_girder(&self) -> Option<Girder> {
        let mut g = self.girder?;
        if self.kind == TrackKind::DirectFixation
            && let Some(s) = self.slab
        {
            g.beam.bending_stiffness += s.beam.bending_stiffness;
            // The slab's mass is smeared over the span by its coverage.
            let coverage = s.length * s.count as f64 / self.span;
            g.beam.mass_per_length += s.beam.mass_per_length * coverage;
        }
        Some(g)
    }

    /// Dead load per unit length of everything the girder carries plus its own weight, N/m
    /// (rail, slabs smeared over the span, girder), with `g = 9.81 m/s²`.
    pub fn dead_load_per_length(&self) -> f64 {
        let mut m = self.rail.mass_per_length;
        if let Some(s) = self.slab {
            m += s.beam.mass_per_length * s.length * s.count as f64 / self.span;
        }
        if let Some(g) = self.girder {
            m += g.beam.mass_per_length;
        }
        m * GRAVITY
    }
}

/// Standard gravity, m/s².
pub const GRAVITY: f64 = 9.81;

/// Viscous reference frequencies with every default resolved, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ResolvedReferences {
    /// Rail, Hz.
    pub rail: f64,
    /// Fasteners, Hz.
    pub fastener: f64,
    /// Slabs, Hz.
    pub slab: f64,
    /// Slab supports, Hz.
    pub support: f64,
    /// Girder, Hz.
    pub girder: f64,
    /// Bearings, Hz.
    pub bearing: f64,
}

impl Design {
    /// The excitation frequency the track components are damped at by default in the viscous
    /// model: `c/λ` of the largest irregularity harmonic, or the fastener passing frequency
    /// `c/d_rp` for a smooth rail, Hz.
    pub fn excitation_frequency(&self) -> f64 {
        let c = self.train.speed;
        match self
            .irregularity
            .harmonics
            .iter()
            .filter(|h| h.amplitude > 0.0)
            .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        {
            Some(h) => c * h.order as f64 / self.span,
            None => c / self.fastener_pitch(),
        }
    }

    /// First bending frequency of the girder, simply supported on the bearing span
    /// `L_b = L − 2·d_bp`, carrying the rails and slabs as smeared mass, Hz.
    pub fn girder_first_mode(&self) -> Option<f64> {
        let g = self.effective_girder()?;
        let lb = self.span - 2.0 * g.bearing.offset;
        let mut m = g.beam.mass_per_length + self.rail.mass_per_length;
        if self.has_slab_layer()
            && let Some(s) = self.slab
        {
            m += s.beam.mass_per_length * s.length * s.count as f64 / self.span;
        }
        let w = (std::f64::consts::PI / lb).powi(2) * (g.beam.bending_stiffness / m).sqrt();
        Some(w / (2.0 * std::f64::consts::PI))
    }

    /// Bounce frequency of one slab (rigid) on its supports, Hz.
    pub fn slab_bounce_frequency(&self) -> Option<f64> {
        if !self.has_slab_layer() {
            return None;
        }
        let (s, sp) = (self.slab?, self.support?);
        let k = sp.stiffness * sp.per_slab as f64;
        let m = s.beam.mass_per_length * s.length;
        Some((k / m).sqrt() / (2.0 * std::f64::consts::PI))
    }

    /// Viscous reference frequencies with defaults filled in (see [`ViscousReferences`]);
    /// `None` for hysteretic damping.
    pub fn viscous_references(&self) -> Option<ResolvedReferences> {
        let Damping::Viscous(r) = self.damping else {
            return None;
        };
        let fe = self.excitation_frequency();
        Some(ResolvedReferences {
            rail: r.rail.unwrap_or(fe),
            fastener: r.fastener.unwrap_or(fe),
            slab: r.slab.or(self.slab_bounce_frequency()).unwrap_or(fe),
            support: r.support.unwrap_or(fe),
            girder: r.girder.or(self.girder_first_mode()).unwrap_or(fe),
            bearing: r.bearing.unwrap_or(fe),
        })
    }
}

/// The highest harmonic order of irregularity cases (0 for none).
pub fn max_order(cases: &[Irregularity]) -> usize {
    cases
        .iter()
        .flat_map(|c| &c.harmonics)
        .map(|h| h.order as usize)
        .max()
        .unwrap_or(0)
}

/// The irregularity cases of a solve as the cost model counts them: how many are solved on
/// the one set-up, the highest harmonic order among them, and the dominant harmonic of the
/// first (the viscous damping law's default reference frequency). The model never copies the
/// realisations themselves (a spectrum of 10⁵ orders × 1000 realisations holds 10⁸ harmonics):
/// every trial design of the cost model's fixes is a [`skeleton`] of the design with these counts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Load {
    /// Irregularity cases (realisations) solved on one set-up, at least 1.
    pub cases: usize,
    /// Highest harmonic order of any case (0 for a smooth rail).
    pub max_order: usize,
    /// The largest-amplitude harmonic of the first case.
    pub dominant: Option<Harmonic>,
}

impl Load {
    /// The counts of `design`'s own irregularity cases ([`Design::irregularity_cases`]).
    pub fn of(design: &Design) -> Load {
        Load::of_cases(&design.irregularity, design.irregularity_cases())
    }

    /// The counts of `cases`, whose first is `first` (the single-case irregularity).
    pub fn of_cases(first: &Irregularity, cases: &[Irregularity]) -> Load {
        Load {
            cases: cases.len().max(1),
            max_order: max_order(cases),
            dominant: first
                .harmonics
                .iter()
                .filter(|h| h.amplitude > 0.0)
                .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
                .copied(),
        }
    }

    /// The cases of several loads solved on one set-up (the first's dominant harmonic).
    pub fn merge(loads: &[Load]) -> Load {
        Load {
            cases: loads.iter().map(|l| l.cases).sum::<usize>().max(1),
            max_order: loads.iter().map(|l| l.max_order).max().unwrap_or(0),
            dominant: loads.first().and_then(|l| l.dominant),
        }
    }

    /// Two harmonics standing for the cases: the dominant one and a zero-amplitude one of the
    /// highest order, so that the grid (`K`, its top) and the damping law of a design carrying
    /// it are those of the design carrying the cases.
    pub fn proxy(&self) -> Irregularity {
        let mut harmonics: Vec<Harmonic> = self.dominant.into_iter().collect();
        if self.max_order > 0 && harmonics.iter().all(|h| h.order as usize != self.max_order) {
            harmonics.push(Harmonic {
                order: self.max_order.min(u32::MAX as usize) as u32,
                amplitude: 0.0,
                phase: 0.0,
            });
        }
        Irregularity { harmonics }
    }
}

/// `design` without its realisations, its irregularity replaced by `load`'s
/// [`Load::proxy`]: what the cost model (and the planning of a run) copies instead of the
/// design.
pub fn skeleton(design: &Design, load: &Load) -> Design {
    Design {
        name: design.name.clone(),
        description: design.description.clone(),
        kind: design.kind,
        span: design.span,
        rail: design.rail,
        fastener: design.fastener.clone(),
        slab: design.slab,
        support: design.support,
        girder: design.girder,
        train: design.train.clone(),
        irregularity: load.proxy(),
        realisations: None,
        damping: design.damping,
        observe: design.observe,
        solver: design.solver,
    }
}

/// A rigid body of a sprung vehicle, vertical plane: mass and pitch inertia.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RigidBody {
    /// Mass, kg.
    pub mass: f64,
    /// Pitch moment of inertia about the body's centre of mass, kg·m².
    pub pitch_inertia: f64,
}

/// A linear suspension stage: a spring and a viscous damper in parallel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Suspension {
    /// Vertical stiffness, N/m.
    pub stiffness: f64,
    /// Vertical viscous damping, N·s/m.
    pub damping: f64,
}

/// The sprung vehicle of every car of the train (Zhai and Sun's 2D ten-degree-of-freedom car):
/// a car body (bounce, pitch) on two bogies (bounce, pitch) through the secondary suspension,
/// each bogie on two wheelsets through the primary suspension. Values are those of the merged
/// two-rail model: a bogie's `secondary` is both of its springs, a wheelset's `primary` both of
/// its axle boxes. The car's wheels are four consecutive wheels of [`Train::wheels`]; car `i`
/// has wheels `4i .. 4i + 4`, at `−(i·car + {0, wheelbase, bogie spacing, bogie spacing +
/// wheelbase})` from the leading wheel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    /// The car body.
    pub car_body: RigidBody,
    /// One bogie (frame with everything it carries except the wheelsets).
    pub bogie: RigidBody,
    /// The primary suspension of one wheelset (both axle boxes).
    pub primary: Suspension,
    /// The secondary suspension of one bogie (both sides).
    pub secondary: Suspension,
    /// Unsprung mass of one wheelset, kg (the same as [`Train::wheel_mass`]).
    pub wheelset_mass: f64,
    /// Distance between the bogie centres, m.
    pub bogie_spacing: f64,
    /// Distance between the two wheelsets of a bogie, m.
    pub wheelbase: f64,
}

impl Vehicle {
    /// The static load of each wheelset of a car, N: `g·(m_w + m_b/2 + m_c/4)` (the 2D car is
    /// statically determinate, so the masses alone fix it).
    pub fn axle_load(&self) -> f64 {
        GRAVITY * (self.wheelset_mass + self.bogie.mass / 2.0 + self.car_body.mass / 4.0)
    }
}

#[cfg(test)]
mod tests {
    use super::SolverSettings;

    /// The automatic wavenumber factor lies half-way between two fastener-passing harmonics
    /// (never on one, method.md §4), above every one the grid holds up to the `(m + 2)`-th, and
    /// a factor that is set is used as given.
    #[test]
    fn automatic_wavenumber_factor() {
        let s = SolverSettings::default();
        assert_eq!(s.passing_harmonics, 4);
        // DBB (N = 60) at 40, 80 and 120 km/h: K = 627, 314, 270.
        assert_eq!(s.wavenumber_factor_for(627.0, 60), 6.5);
        assert_eq!(s.wavenumber_factor_for(314.0, 60), 5.5);
        assert_eq!(s.wavenumber_factor_for(270.0, 60), 4.5);
        // Few harmonics: at least the old 3.
        assert_eq!(s.wavenumber_factor_for(100.0, 60), 3.0);
        for n in [1, 7, 56, 60, 112] {
            for k in 1..2000 {
                let w = s.wavenumber_factor_for(k as f64, n);
                let held = (k / n) as f64;
                assert!(w >= 3.0 && w.fract() == 0.5 || w == 3.0, "{k} {n}: {w}");
                assert!(w > held.min(6.0), "{k} {n}: {w}");
            }
        }
        let set = SolverSettings {
            wavenumber_factor: Some(2.25),
            ..s
        };
        assert_eq!(set.wavenumber_factor_for(627.0, 60), 2.25);
    }

    /// The force harmonics: `max(⌈f_max/f₀⌉, ⌈(m + ½)·N⌉)`; `m = 0` leaves `max-frequency`.
    #[test]
    fn force_harmonics_floor() {
        let s = SolverSettings::default();
        let f0 = 33.333_333 / 34.8; // DBB at 120 km/h
        assert_eq!(s.force_harmonics(f0, 60), 270.0);
        assert_eq!(s.force_harmonics(f0 / 3.0, 60), 627.0);
        let old = SolverSettings {
            passing_harmonics: 0,
            ..s
        };
        assert_eq!(old.force_harmonics(f0, 60), 209.0);
    }
}
