//! Failures of the solver. A singular or non-finite solve names the frequency; it never turns
//! into a NaN in a report.

use crate::fmt;
use crate::model::{Beam, Design};

/// Why a solve could not produce a result.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum SolveError {
    /// A cell or lower-structure system was singular at one frequency.
    #[error("the {what} system is singular at {freq_hz:.4} Hz")]
    #[diagnostic(code(trackcheck::solve::singular))]
    Singular {
        /// Which system.
        what: &'static str,
        /// Frequency, Hz.
        freq_hz: f64,
        /// The likely cause in this design and how to remove it ([`singular_advice`]).
        #[help]
        advice: String,
    },
    /// A cell quantity that the cell's reciprocity and mirror symmetry make symmetric was not
    /// (the solver stores half of it: method.md §3).
    #[error(
        "the {what} is not mirror-symmetric at {freq_hz:.4} Hz (relative difference {asymmetry:.1e})"
    )]
    #[diagnostic(
        code(trackcheck::solve::asymmetric),
        help(
            "the solver assumes a cell that is its own mirror image about mid-span; this is a bug in trackcheck if the design validated: please report it with the design file"
        )
    )]
    Asymmetric {
        /// Which quantity.
        what: &'static str,
        /// Frequency, Hz.
        freq_hz: f64,
        /// Largest difference of the two halves relative to the largest entry.
        asymmetry: f64,
    },
    /// A result was NaN or infinite.
    #[error("non-finite {what} at {freq_hz:.4} Hz")]
    #[diagnostic(
        code(trackcheck::solve::non_finite),
        help(
            "check the design for extreme parameter values (stiffness or mass ratios beyond 1e12)"
        )
    )]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// Frequency, Hz.
        freq_hz: f64,
    },
    /// A quantity of the finished solution holds a NaN or an infinity (found by
    /// [`super::check_finite`] before the solution leaves the library).
    #[error("the solved {what} holds a NaN or infinite value")]
    #[diagnostic(
        code(trackcheck::solve::non_finite),
        help(
            "check the design for extreme parameter values (a stiffness near 0 or beyond 1e12 times the others, a mass near 0); `trackcheck validate` warns about values outside their usual range"
        )
    )]
    NonFiniteResult {
        /// Which quantity.
        what: &'static str,
    },
    /// The iterative wheel-force solve did not converge.
    #[error(
        "the wheel/rail force solve did not converge: relative residual {residual:.2e} after {iterations} iterations"
    )]
    #[diagnostic(
        code(trackcheck::solve::not_converged),
        help("raise solver.max-iterations or loosen solver.tolerance")
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Residual reached.
        residual: f64,
    },
    /// A sprung train whose wheels are not four per car.
    #[error("a sprung train needs four wheels per car, got {wheels} wheels")]
    #[diagnostic(
        code(trackcheck::solve::not_car_pattern),
        help("give the wheels as `consist:` (validated designs always are), or drop the vehicle")
    )]
    NotCarPattern {
        /// Wheels of the train.
        wheels: usize,
    },
}

impl SolveError {
    /// [`SolveError::Singular`] of the `what` system of `design` at `freq_hz`, with the advice
    /// [`singular_advice`] gives for it.
    pub(crate) fn singular(what: &'static str, freq_hz: f64, design: &Design) -> SolveError {
        SolveError::Singular {
            what,
            freq_hz,
            advice: singular_advice(what, design),
        }
    }
}

/// Stiffness or mass ratios beyond this make a system numerically singular in double
/// precision (about 16 significant digits: a term 10¹² times smaller than another keeps only
/// about 4 of them, and the factorisation loses the rest).
pub const EXTREME_RATIO: f64 = 1e12;

/// The help of a singular system of `design`. An undamped resonance on the frequency grid needs
/// a component without damping, so the loss-factor advice is given only when some track loss
/// factor is zero (they are named). Otherwise the cause is numerical: the track's stiffnesses
/// (each spring's own, each beam's `EI/ℓ³` over its bay) or masses (each part's mass over its
/// bay) spanning more than [`EXTREME_RATIO`], and the extreme pair is named. The vehicle's
/// system has no loss factors (its suspension damping is validated positive).
pub fn singular_advice(what: &str, design: &Design) -> String {
    if what == "vehicle" {
        return format!(
            "the vehicle's masses and suspension stiffnesses make its system singular: check them \
             for extreme values (ratios beyond about {}) or a wrong unit",
            fmt::echo(EXTREME_RATIO)
        );
    }
    let undamped: Vec<&str> = loss_factors(design)
        .into_iter()
        .filter(|(_, eta)| *eta == 0.0)
        .map(|(key, _)| key)
        .collect();
    if !undamped.is_empty() {
        return format!(
            "an undamped resonance falls on the frequency grid: {} {} a loss factor of 0; give \
             every component a non-zero loss factor, or change solver.ring-spans",
            undamped.join(", "),
            if undamped.len() == 1 { "has" } else { "have" }
        );
    }
    let extreme = [
        ("stiffnesses", stiffnesses(design)),
        ("masses", masses(design)),
    ]
    .into_iter()
    .filter_map(|(kind, values)| {
        let min = values.iter().min_by(|a, b| a.1.total_cmp(&b.1))?;
        let max = values.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
        Some((kind, max.1 / min.1, min.clone(), max.clone()))
    })
    .collect::<Vec<_>>();
    let named = |(kind, ratio, min, max): &(&str, f64, (String, f64), (String, f64))| {
        let ratio = if ratio.is_finite() {
            fmt::scientific(*ratio, 1)
        } else {
            "more than 1e308".to_string()
        };
        format!(
            "the {kind} span a ratio of {ratio}, from {} to {}",
            min.0, max.0
        )
    };
    let beyond: Vec<String> = extreme
        .iter()
        .filter(|e| e.1 > EXTREME_RATIO)
        .map(named)
        .collect();
    if beyond.is_empty() {
        format!(
            "every loss factor is non-zero, so this is no undamped resonance: check the design for \
             extreme values (stiffness or mass ratios beyond about {}; {}) or a wrong unit; \
             `trackcheck validate` warns about values outside their usual range",
            fmt::echo(EXTREME_RATIO),
            extreme.iter().map(named).collect::<Vec<_>>().join("; ")
        )
    } else {
        format!(
            "every loss factor is non-zero, so this is no undamped resonance: {}; ratios beyond \
             about {} make the system numerically singular in double precision. Check the \
             extreme values and their units, and bring them within the usual range \
             (`trackcheck validate` warns about values outside it)",
            beyond.join("; "),
            fmt::echo(EXTREME_RATIO)
        )
    }
}

/// The track's loss factors by design key.
fn loss_factors(d: &Design) -> Vec<(&'static str, f64)> {
    let mut v = vec![
        ("rail.loss-factor", d.rail.loss_factor),
        ("fastener.loss-factor", d.fastener.loss_factor),
    ];
    if let Some(s) = &d.slab {
        v.push(("slab.loss-factor", s.beam.loss_factor));
    }
    if let Some(s) = &d.support {
        v.push(("support.loss-factor", s.loss_factor));
    }
    if let Some(g) = &d.girder {
        v.push(("girder.loss-factor", g.beam.loss_factor));
        v.push(("girder.bearing.loss-factor", g.bearing.loss_factor));
    }
    v
}

/// The track's stiffnesses on one scale (N/m), each with its words: a spring's own, a beam's
/// `EI/ℓ³` over the length `ℓ` it spans between its supports (rail: the fastener spacing; slab:
/// its length; girder: the span).
fn stiffnesses(d: &Design) -> Vec<(String, f64)> {
    let spring = |key: &str, k: f64| (format!("{key} {} N/m", fmt::echo(k)), k);
    let beam = |key: &str, b: &Beam, l: f64, over: &str| {
        let k = b.bending_stiffness / (l * l * l);
        (
            format!(
                "{key}.bending-stiffness {} N m^2 ({} N/m over {over} cubed)",
                fmt::echo(b.bending_stiffness),
                fmt::echo(k)
            ),
            k,
        )
    };
    let mut v = vec![
        beam("rail", &d.rail, d.fastener.spacing, "the fastener spacing"),
        spring("fastener.stiffness", d.fastener.stiffness),
    ];
    if let Some(s) = &d.slab {
        v.push(beam("slab", &s.beam, s.length, "its length"));
    }
    if let Some(s) = &d.support {
        v.push(spring("support.stiffness", s.stiffness));
    }
    if let Some(g) = &d.girder {
        v.push(beam("girder", &g.beam, d.span, "the span"));
        v.push(spring("girder.bearing.stiffness", g.bearing.stiffness));
    }
    v
}

/// The track's masses (kg), each with its words: a beam's mass over the length of [`stiffnesses`].
fn masses(d: &Design) -> Vec<(String, f64)> {
    let beam = |key: &str, b: &Beam, l: f64, over: &str| {
        let m = b.mass_per_length * l;
        (
            format!(
                "{key}.mass {} kg/m ({} kg over {over})",
                fmt::echo(b.mass_per_length),
                fmt::echo(m)
            ),
            m,
        )
    };
    let mut v = vec![beam(
        "rail",
        &d.rail,
        d.fastener.spacing,
        "the fastener spacing",
    )];
    if let Some(s) = &d.slab {
        v.push(beam("slab", &s.beam, s.length, "its length"));
    }
    if let Some(g) = &d.girder {
        v.push(beam("girder", &g.beam, d.span, "the span"));
    }
    v
}

/// The solver's diagnostic codes: the `code(…)` of [`SolveError`]'s variants (documented in
/// docs/input-reference.md, "Solver errors").
pub mod code {
    crate::diag::codes! {
        SINGULAR = "trackcheck::solve::singular",
            "a cell, lower-structure or vehicle system is singular at one frequency (an undamped resonance on the frequency grid, or stiffness or mass ratios beyond about 1e12; the help names which)";
        NON_FINITE = "trackcheck::solve::non_finite",
            "a result of the periodic solver became NaN or infinite (the quantity is named, with its frequency where known)";
        ASYMMETRIC = "trackcheck::solve::asymmetric",
            "a cell matrix or transfer receptance that the cell's mirror symmetry makes symmetric is not (a bug: the design validated but broke an assumption of the solver)";
        NOT_CONVERGED = "trackcheck::solve::not_converged",
            "the iterative wheel/rail force solve did not reach `solver.tolerance` within `solver.max-iterations`";
        TOO_LARGE = "trackcheck::solve::too_large",
            "the estimated peak memory of a solve exceeds `--max-memory`; names what drives the cost and what brings it down";
        NOT_CAR_PATTERN = "trackcheck::solve::not_car_pattern",
            "a sprung train (built in code) whose wheels are not four per car";
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn design(yaml: &str) -> Design {
        crate::input::load_design_str("p.yaml", &format!("extends: rpfs\nname: p\n{yaml}\n"))
            .expect("design loads")
            .design
    }

    /// A zero loss factor is an undamped component: the help names it and keeps the
    /// loss-factor advice.
    #[test]
    fn a_zero_loss_factor_is_named() {
        let a = singular_advice(
            "lower-structure",
            &design("girder: {bearing: {loss-factor: 0}}"),
        );
        assert!(
            a.contains("girder.bearing.loss-factor has a loss factor of 0"),
            "{a}"
        );
        assert!(
            a.contains("give every component a non-zero loss factor"),
            "{a}"
        );
        assert!(!a.contains("ratio"), "{a}");
    }

    /// With every loss factor non-zero, a stiffness 1e300 N/m or 5e-324 N/m is named with the
    /// ratio it makes; a rail bending stiffness enters over the fastener spacing cubed.
    #[test]
    fn an_extreme_stiffness_is_named() {
        for (yaml, named) in [
            (
                "support: {stiffness: 5e-324 N/m}",
                "from support.stiffness 4.941e-324 N/m",
            ),
            (
                "rail: {bending-stiffness: 1e300 N m^2}",
                "to rail.bending-stiffness 1.0e300 N m^2",
            ),
        ] {
            let a = singular_advice("cell", &design(yaml));
            assert!(a.contains("every loss factor is non-zero"), "{a}");
            assert!(a.contains(named), "{yaml}: {a}");
            assert!(!a.contains("give every component"), "{a}");
        }
    }

    /// The presets' own stiffnesses and masses lie within the ratio: the help lists their
    /// range without blaming one.
    #[test]
    fn the_preset_is_within_the_ratio() {
        let a = singular_advice("cell", &design(""));
        assert!(a.contains("check the design for extreme values"), "{a}");
    }
}
