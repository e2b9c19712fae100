//! The validation context and the checks every section uses: required keys and sections,
//! positive quantities, loss factors and counts.

use crate::diag::{Code, Problem, SourceMap, Span};
use crate::fmt;
use crate::units::{Dim, Dimension, Quantity, examples};
use crate::yaml::Spanned;

use super::super::code;
use super::super::raw::{Count, Q, S};
use super::ranges;

/// A number with its SI unit (`-33.33 m/s`).
fn with_unit(x: f64, d: Dim) -> String {
    if d == Dim::NONE {
        fmt::echo(x)
    } else {
        format!("{} {}", fmt::echo(x), d.si_unit())
    }
}

/// An interval a number must lie in: each end open, closed or absent. The ranges of fields are
/// rows of the tables in [`super::ranges`], so a field's range check is one line there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Range {
    /// Lower end and whether it is included.
    pub lo: Option<(f64, bool)>,
    /// Upper end and whether it is included.
    pub hi: Option<(f64, bool)>,
}

impl Range {
    /// `[lo, hi]`.
    pub const fn closed(lo: f64, hi: f64) -> Range {
        Range {
            lo: Some((lo, true)),
            hi: Some((hi, true)),
        }
    }
    /// Whether `x` is finite and lies in the range.
    pub fn contains(self, x: f64) -> bool {
        let lo = self.lo.is_none_or(|(l, inc)| x > l || (inc && x == l));
        let hi = self.hi.is_none_or(|(h, inc)| x < h || (inc && x == h));
        x.is_finite() && lo && hi
    }
}

/// The validation context: the sources, the problems so far, and the entries already
/// reported (and removed) by the structural pass.
pub(crate) struct Ctx<'a> {
    pub sources: &'a SourceMap,
    pub problems: Vec<Problem>,
    pub removed: &'a [String],
    /// Where to point for problems of the file as a whole.
    pub top: Span,
}

/// Whether the dotted `path` is `removed` or lies under it.
fn is_under(path: &str, removed: &str) -> bool {
    path == removed
        || (path.starts_with(removed)
            && matches!(path.as_bytes().get(removed.len()), Some(b'.') | Some(b'[')))
}

impl Ctx<'_> {
    /// Whether the structural pass already reported (and removed) `path` or a parent of it.
    pub fn was_removed(&self, path: &str) -> bool {
        self.removed.iter().any(|r| is_under(path, r))
    }

    /// Reports an error at `at`.
    pub fn error(
        &mut self,
        code: Code,
        msg: String,
        at: Span,
        label: String,
        help: Option<String>,
    ) {
        let mut p = Problem::error(code, msg).at(self.sources, at, label);
        if let Some(h) = help {
            p = p.help(h);
        }
        self.problems.push(p);
    }

    /// Reports a warning at `at`.
    pub fn warn(&mut self, code: Code, msg: String, at: Span, label: String, help: String) {
        self.problems.push(
            Problem::warning(code, msg)
                .at(self.sources, at, label)
                .help(help),
        );
    }

    /// Adds a secondary label to the last problem (if it is in the same file).
    pub fn also_last(&mut self, span: Span, label: String) {
        if let Some(p) = self.problems.pop() {
            self.problems.push(p.also(span, label));
        }
    }

    /// Reports a missing key `path` (dotted), whose parent mapping's key is at `at`.
    pub fn missing(&mut self, path: &str, at: Span, what: &str) {
        if self.was_removed(path) {
            return;
        }
        let (parent, key) = match path.rsplit_once('.') {
            Some((p, k)) => (Some(p), k),
            None => (None, path),
        };
        let label = match parent {
            Some(p) => format!("`{key}` is required in `{p}`"),
            None => format!("`{key}` is required"),
        };
        self.error(
            code::MISSING,
            format!("missing `{path}`"),
            at,
            label,
            Some(format!("add `{key}:` with {what}")),
        );
    }

    /// A required value: reported as missing (at `at`, its parent) when absent.
    pub fn req<'v, T>(
        &mut self,
        v: &'v S<T>,
        path: &str,
        at: Span,
        what: &str,
    ) -> Option<&'v Spanned<T>> {
        if v.is_none() {
            self.missing(path, at, what);
        }
        v.as_ref()
    }

    /// A required quantity that must be `> 0`.
    pub fn pos<D: Dimension>(&mut self, v: &Q<D>, path: &str, at: Span) -> Option<f64> {
        let what = format!("{}, for example {}", D::DIM, examples(D::DIM));
        let q = self.req(v, path, at, &what)?;
        self.check_pos(q, path)
    }

    /// A quantity that must be `> 0`, and in its hard range if the path has one
    /// ([`super::ranges::hard`]).
    pub fn check_pos<D: Dimension>(&mut self, q: &Spanned<Quantity<D>>, path: &str) -> Option<f64> {
        let x = q.value.si;
        if let Some(p) = positive(path, x, D::DIM).or_else(|| out_of_hard(path, path, x, D::DIM)) {
            self.report(p, q.span);
            return None;
        }
        self.plausible(path, x, q.span);
        Some(x)
    }

    /// Reports a [`ValueProblem`] at `at`.
    pub fn report(&mut self, p: ValueProblem, at: Span) {
        if p.warning {
            self.warn(p.code, p.message, at, p.label, p.help);
        } else {
            self.error(p.code, p.message, at, p.label, Some(p.help));
        }
    }

    /// Warns when the value at `path` lies outside its plausibility range
    /// ([`super::ranges::PLAUSIBLE`]).
    pub fn plausible(&mut self, path: &str, x: f64, at: Span) {
        if let Some(p) = implausible(path, x) {
            self.report(p, at);
        }
    }

    /// An optional quantity that must be `> 0` when given.
    pub fn opt_pos<D: Dimension>(&mut self, v: &Q<D>, path: &str) -> Result<Option<f64>, ()> {
        match v {
            None => Ok(None),
            Some(q) => self.check_pos(q, path).map(Some).ok_or(()),
        }
    }

    /// A required loss factor in `[0, 2)`.
    pub fn loss(&mut self, v: &S<f64>, path: &str, at: Span) -> Option<f64> {
        let q = self.req(v, path, at, "a loss factor in [0, 2), for example `0.05`")?;
        match loss_factor(path, q.value) {
            None => Some(q.value),
            Some(p) => {
                self.report(p, q.span);
                None
            }
        }
    }

    /// A required count `≥ 1`.
    pub fn count(&mut self, v: &S<Count>, path: &str, at: Span) -> Option<usize> {
        let q = self.req(v, path, at, "a whole number ≥ 1")?;
        self.check_count(q, path)
    }

    /// A count that must be `≥ 1`.
    pub fn check_count(&mut self, q: &Spanned<Count>, path: &str) -> Option<usize> {
        match usize::try_from(q.value.0) {
            Ok(n) if n >= 1 => Some(n),
            _ => {
                self.error(
                    code::NON_POSITIVE,
                    format!("`{path}` must be at least 1, got {}", q.value.0),
                    q.span,
                    "must be ≥ 1".into(),
                    Some("write a whole number ≥ 1".into()),
                );
                None
            }
        }
    }

    /// A required section (mapping).
    pub fn section<'v, T>(
        &mut self,
        v: &'v S<T>,
        path: &str,
        what: &str,
    ) -> Option<&'v Spanned<T>> {
        if v.is_none() && !self.was_removed(path) {
            self.error(
                code::MISSING,
                format!("missing `{path}`"),
                self.top,
                format!("this design has no `{path}:` section"),
                Some(format!("add a `{path}:` section with {what}, or start from a preset with `extends: rpfs`")),
            );
        }
        v.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Removed paths silence reports about themselves and everything under them.
    #[test]
    fn removed_paths() {
        assert!(is_under("fastener.stiffness", "fastener"));
        assert!(is_under("train.wheels[2].load", "train.wheels"));
        assert!(!is_under("fastener-x", "fastener"));
        assert!(is_under("girder", "girder"));
    }
}

/// A problem of one value before it is pointed at: what the design-file validator says about a
/// value, and what the study commands (`sweep --speed`, `tune --vary`) say about theirs, so
/// that every value reaching the solver passes the same checks ([`check_value`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ValueProblem {
    /// The diagnostic code.
    pub code: Code,
    /// What is wrong, with the value.
    pub message: String,
    /// The label under the value.
    pub label: String,
    /// How to fix it.
    pub help: String,
    /// A warning (the value is used as written) rather than an error.
    pub warning: bool,
}

/// A quantity at `path` that must be `> 0` (finite).
pub(crate) fn positive(path: &str, x: f64, dim: Dim) -> Option<ValueProblem> {
    if x > 0.0 && x.is_finite() {
        return None;
    }
    let what = dim.named().map(|(n, _)| n).unwrap_or("the value");
    Some(ValueProblem {
        code: code::NON_POSITIVE,
        message: if x.is_finite() {
            format!("`{path}` must be positive, got {}", with_unit(x, dim))
        } else {
            format!("`{path}` must be a finite positive number, got {x}")
        },
        label: "must be > 0".into(),
        help: format!(
            "{what} in {} (plain numbers are SI), for example {}",
            dim.si_unit(),
            examples(dim)
        ),
        warning: false,
    })
}

/// A loss factor at `path`, which must lie in `[0, 2)`.
pub(crate) fn loss_factor(path: &str, x: f64) -> Option<ValueProblem> {
    if (0.0..2.0).contains(&x) {
        return None;
    }
    Some(ValueProblem {
        code: code::LOSS_FACTOR,
        message: format!("`{path}` must lie in [0, 2), got {}", fmt::echo(x)),
        label: "outside [0, 2)".into(),
        help: "the loss factor η is the ratio of imaginary to real stiffness: 0 for none, \
               0.01–0.3 for typical rubber and concrete, 1.0 for ballast; η ≥ 2 is not \
               physical here"
            .into(),
        warning: false,
    })
}

/// The error of a value `x` outside the hard range of `rule` ([`super::ranges::hard`]), named
/// `path`.
pub(crate) fn out_of_hard(path: &str, rule: &str, x: f64, dim: Dim) -> Option<ValueProblem> {
    let h = ranges::hard(rule)?;
    if h.range.contains(x) {
        return None;
    }
    let got = if dim == Dim::SPEED {
        fmt::speed(x)
    } else {
        fmt::echo(x)
    };
    Some(ValueProblem {
        code: code::SPEED_RANGE,
        message: format!("`{path}` out of range, got {got}"),
        label: format!("not {}", h.shown),
        help: format!("{}, {}: {}", h.what, h.shown, h.why),
        warning: false,
    })
}

/// Two consecutive speeds of a list that do not increase (`sweep --speed 80,80`, a load-case
/// file's `speeds: [120 km/h, 80 km/h]`): the one rule for every list of speeds.
pub fn speed_order(prev: f64, next: f64) -> Option<ValueProblem> {
    (next <= prev).then(|| ValueProblem {
        code: code::SPEED_RANGE,
        message: "the speeds are not increasing".into(),
        label: format!("{} after {}", fmt::speed(next), fmt::speed(prev)),
        help: "list the speeds from the slowest to the fastest, each once".into(),
        warning: false,
    })
}

/// The plausibility warning of the value at `path` ([`super::ranges::PLAUSIBLE`]), if it lies
/// outside its usual range.
pub(crate) fn implausible(path: &str, x: f64) -> Option<ValueProblem> {
    implausible_as(path, path, x)
}

/// [`implausible`] with the range of `rule`, the value named `path`.
fn implausible_as(path: &str, rule: &str, x: f64) -> Option<ValueProblem> {
    let p = ranges::plausible(rule)?;
    if p.contains(x) {
        return None;
    }
    let (unit, size) = p.unit;
    Some(ValueProblem {
        code: code::IMPLAUSIBLE,
        message: format!(
            "`{path}` is {} {unit}, outside the usual range ({})",
            fmt::echo(x / size),
            p.shown
        ),
        label: format!("outside {}", p.shown),
        help: format!(
            "{}. Check the value and its unit; the design is used as written \
             (`--deny-warnings` makes this an error)",
            p.source
        ),
        warning: true,
    })
}

/// The checks the design-file validator applies to the value `si` (SI, of dimension `dim`) at
/// the dotted `path`: a loss factor in `[0, 2)`, any other physical quantity positive and
/// finite, then the plausibility range, if the path has one. Errors first; an empty list when
/// the value is fine.
pub fn check_value(path: &str, dim: Dim, si: f64) -> Vec<ValueProblem> {
    check_value_as(path, path, dim, si)
}

/// [`check_value`] with the ranges of the value at `rule`, the value named `path` (a load-case
/// file's `speeds[2]` is checked as a `train.speed`).
pub fn check_value_as(path: &str, rule: &str, dim: Dim, si: f64) -> Vec<ValueProblem> {
    let error = if rule.ends_with("loss-factor") {
        loss_factor(path, si)
    } else if dim != Dim::NONE {
        positive(path, si, dim).or_else(|| out_of_hard(path, rule, si, dim))
    } else {
        None
    };
    match error {
        Some(e) => vec![e],
        None => implausible_as(path, rule, si).into_iter().collect(),
    }
}
