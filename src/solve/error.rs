//! Failures of the solver. A singular or non-finite solve names the frequency; it never turns
//! into a NaN in a report.

/// Why a solve could not produce a result.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum SolveError {
    /// A cell or lower-structure system was singular at one frequency.
    #[error("the {what} system is singular at {freq_hz:.4} Hz")]
    #[diagnostic(
        code(trackcheck::solve::singular),
        help(
            "an undamped resonance falls on the frequency grid: give every component a non-zero loss factor, or change solver.ring-spans"
        )
    )]
    Singular {
        /// Which system.
        what: &'static str,
        /// Frequency, Hz.
        freq_hz: f64,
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

/// The solver's diagnostic codes: the `code(…)` of [`SolveError`]'s variants (documented in
/// docs/input-reference.md, "Solver errors").
pub mod code {
    crate::diag::codes! {
        SINGULAR = "trackcheck::solve::singular",
            "a cell or lower-structure system is singular at one frequency (an undamped resonance on the frequency grid)";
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
