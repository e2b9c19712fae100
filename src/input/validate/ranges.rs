//! What a value may be and what it usually is: the hard ranges of the solver settings (an error
//! outside) and the plausibility ranges of physical parameters (a warning outside, citing the
//! range). Each range is one row of a table, with where it comes from; docs/input-reference.md
//! lists the same rows.

use super::Range;

/// A hard range of a solver setting: outside it the design is an error.
pub(crate) struct Hard {
    /// What the setting is, for the help line (`a relative residual`).
    pub what: &'static str,
    /// The range, in the setting's SI unit.
    pub range: Range,
    /// The range as a user writes it (`1 … 2000 Hz`).
    pub shown: &'static str,
    /// Why the range is what it is.
    pub why: &'static str,
}

/// `solver.max-frequency`.
pub(crate) const MAX_FREQUENCY: Hard = Hard {
    what: "the highest wheel/rail force harmonic",
    range: Range {
        lo: Some((0.0, false)),
        hi: Some((2000.0, true)),
    },
    shown: "greater than 0 and at most 2000 Hz",
    why: "the model's Euler–Bernoulli beams and merged rails do not describe the track above \
          about 2 kHz (shear and rotary inertia of the rail matter from about 500 Hz), and the \
          solver's work grows with the cut-off",
};

/// `solver.wavenumber-factor`.
pub(crate) const WAVENUMBER_FACTOR: Hard = Hard {
    what: "a multiple of 2π/d_rp",
    range: Range::closed(1.0, 100.0),
    shown: "from 1 to 100",
    why: "the wavenumber cut-off must pass the fastener-passing wavenumber 2π/d_rp (factor 1) \
          to resolve the fastener spacing (the method takes several times 2π/d_rp); beyond 100 the \
          integrand, falling as |β|⁻⁴, adds nothing",
};

/// `solver.passing-harmonics`.
pub(crate) const PASSING_HARMONICS: Hard = Hard {
    what: "a count of fastener-passing harmonics",
    range: Range::closed(0.0, 20.0),
    shown: "from 0 to 20",
    why: "the ripple of the fastener passing falls by a factor of about 2.5 per harmonic \
          (method.md §4: 527, 137, 56, 22 and 10 N on DBB), so its 20th harmonic is below any \
          resolution asked of the wheel force; 0 leaves the harmonics to `max-frequency` alone",
};

/// `solver.tolerance`.
pub(crate) const TOLERANCE: Hard = Hard {
    what: "a relative residual",
    range: Range::closed(1e-14, 1e-2),
    shown: "from 1e-14 to 0.01",
    why: "a relative residual below about 1e-14 is under the rounding error of double \
          precision and is never reached; above 0.01 the wheel forces are not converged",
};

/// `solver.ring-spans`.
pub(crate) const RING_SPANS: Hard = Hard {
    what: "the number of spans of the ring",
    range: Range::closed(1.0, 10_000.0),
    shown: "from 1 to 10000",
    why: "the automatic ring of the shipped presets has 12 to 50 spans; a ring of more than \
          10 000 spans multiplies the frequency points without a physical reason",
};

/// `solver.beam-subdivision`.
pub(crate) const BEAM_SUBDIVISION: Hard = Hard {
    what: "the subdivision of each beam element",
    range: Range::closed(1.0, 64.0),
    shown: "from 1 to 64",
    why: "the beam elements are exact between nodes, so a finer subdivision changes no result \
          (method.md §2, checked by the convergence test); it only adds work",
};

/// `solver.max-iterations`.
pub(crate) const MAX_ITERATIONS: Hard = Hard {
    what: "the iteration limit of the wheel-force solve",
    range: Range::closed(1.0, 100_000.0),
    shown: "from 1 to 100000",
    why: "the wheel-force solve of the shipped presets converges in 5 to 13 iterations; a \
          limit above 100 000 only delays the report of a solve that does not converge",
};

/// `train.speed`, and every speed put into a design (`sweep --speed`, a load-case file's
/// `speeds:`, `tune --vary train.speed`). In m/s.
pub(crate) const SPEED: Hard = Hard {
    what: "the train speed",
    range: Range::closed(0.1 / 3.6, 1000.0 / 3.6),
    shown: "from 0.1 to 1000 km/h",
    why: "below 0.1 km/h a 30 m span takes 18 minutes to pass and the solver's cut-off takes \
          hundreds of thousands of harmonics of its passing frequency; no railway runs above \
          1000 km/h (the record is 603 km/h, a maglev)",
};

/// The hard range of the value at `path` (list indices ignored), if it has one.
pub(crate) fn hard(path: &str) -> Option<&'static Hard> {
    match generic(path).as_str() {
        "train.speed" => Some(&SPEED),
        _ => None,
    }
}

/// A plausibility range from the literature: a value outside it is accepted with a warning
/// that cites the range.
pub(crate) struct Plausible {
    /// The dotted path of the value; `[]` stands for any list index
    /// (`irregularity.harmonics[].amplitude`).
    pub path: &'static str,
    /// The range, in `unit`.
    pub range: Range,
    /// The range as a user writes it (`5–500 kN/mm`).
    pub shown: &'static str,
    /// The unit of `range` and `shown`: its symbol and its size in SI (`("kN/mm", 1e6)`).
    pub unit: (&'static str, f64),
    /// Where the range comes from.
    pub source: &'static str,
}

/// The plausibility ranges, one row per value.
pub(crate) const PLAUSIBLE: &[Plausible] = &[
    Plausible {
        path: "fastener.stiffness",
        range: Range::closed(5.0, 500.0),
        shown: "5–500 kN/mm per pair of rail seats",
        unit: ("kN/mm", 1e6),
        source: "from highly resilient baseplates (about 5 kN/mm) to hard pads (about 500 kN/mm; \
                 codes.md F4: WJ-8 pads 20–40 kN/mm, F9: hard pads ≥ 200 kN/mm); issue 15",
    },
    Plausible {
        path: "support.stiffness",
        range: Range::closed(1.0, 500.0),
        shown: "1–500 kN/mm per support",
        unit: ("kN/mm", 1e6),
        source: "from steel-spring isolators (a few kN/mm each) to rubber bearings and ballast \
                 under a sleeper (hundreds of kN/mm); issue 15",
    },
    Plausible {
        path: "girder.bearing.stiffness",
        range: Range::closed(10.0, 1e7),
        shown: "10–1e7 kN/mm per bearing",
        unit: ("kN/mm", 1e6),
        source: "a deliberately wide range, confidence low: no published vertical stiffness of \
                 railway-bridge bearings was read; a laminated-rubber bearing's measured \
                 compression stiffness is about 2000 kN/mm (11 800 kip/in, an open calculation \
                 example), and the shipped presets' 1e13 N/m (1e7 kN/mm) stands for their \
                 paper's practically rigid bearings; the range reaches more than two decades below \
                 the one and ends at the other (docs/input-reference.md, Plausibility)",
    },
    Plausible {
        path: "train.speed",
        range: Range::closed(5.0, 400.0),
        shown: "5–400 km/h",
        unit: ("km/h", 1.0 / 3.6),
        source: "from a train entering a depot to the fastest high-speed lines in service; \
                 issue 15",
    },
    Plausible {
        path: "irregularity.sine.amplitude",
        range: Range::closed(0.0, 10.0),
        shown: "at most 10 mm",
        unit: ("mm", 1e-3),
        source: "rail-head irregularity is micrometres (roughness) to millimetres (track \
                 geometry defects); issue 15",
    },
    Plausible {
        path: "irregularity.harmonics[].amplitude",
        range: Range::closed(0.0, 10.0),
        shown: "at most 10 mm",
        unit: ("mm", 1e-3),
        source: "rail-head irregularity is micrometres (roughness) to millimetres (track \
                 geometry defects); issue 15",
    },
];

/// `path` with every list index replaced by `[]` (`train.wheels[3].load` →
/// `train.wheels[].load`).
pub(crate) fn generic(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    let mut in_index = false;
    for c in path.chars() {
        match c {
            '[' => {
                in_index = true;
                out.push_str("[]");
            }
            ']' => in_index = false,
            _ if !in_index => out.push(c),
            _ => {}
        }
    }
    out
}

impl Plausible {
    /// Whether `si` lies in the range; its ends are widened by 1e-9 so that a value written at
    /// an end, in any unit, is inside.
    pub fn contains(&self, si: f64) -> bool {
        let x = si / self.unit.1;
        let widen = |(v, inc): (f64, bool), by: f64| (v + by * 1e-9 * v.abs().max(1.0), inc);
        Range {
            lo: self.range.lo.map(|l| widen(l, -1.0)),
            hi: self.range.hi.map(|h| widen(h, 1.0)),
        }
        .contains(x)
    }
}

/// The plausibility range of the value at `path`, if it has one.
pub(crate) fn plausible(path: &str) -> Option<&'static Plausible> {
    let g = generic(path);
    PLAUSIBLE.iter().find(|p| p.path == g)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/input-reference.md states every hard range and every plausibility range.
    #[test]
    fn documented() {
        let doc = include_str!("../../../docs/input-reference.md");
        for h in [
            &MAX_FREQUENCY,
            &WAVENUMBER_FACTOR,
            &PASSING_HARMONICS,
            &TOLERANCE,
            &RING_SPANS,
            &BEAM_SUBDIVISION,
            &MAX_ITERATIONS,
            &SPEED,
        ] {
            assert!(doc.contains(h.shown), "{} undocumented", h.shown);
        }
        for p in PLAUSIBLE {
            let row = format!("| `{}` | {} |", p.path, p.shown);
            assert!(doc.contains(&row), "no row {row}");
        }
    }

    /// List indices are dropped from paths, so one row covers every entry of a list.
    #[test]
    fn generic_paths() {
        assert_eq!(generic("train.wheels[3].load"), "train.wheels[].load");
        assert_eq!(generic("fastener.stiffness"), "fastener.stiffness");
        assert!(plausible("irregularity.harmonics[12].amplitude").is_some());
        assert!(plausible("fastener.spacing").is_none());
    }

    /// Every range is non-empty and its ends are finite where given.
    #[test]
    fn ranges_are_sane() {
        for p in PLAUSIBLE {
            let (lo, hi) = (p.range.lo.unwrap().0, p.range.hi.unwrap().0);
            assert!(lo.is_finite() && hi.is_finite() && lo < hi, "{}", p.path);
        }
    }
}
