//! The optional sections with defaults: `damping`, `observe` and `solver`.

use crate::fmt;
use crate::model::{Damping, Observe, SolverSettings, ViscousReferences};
use crate::yaml::Spanned;

use super::super::code;
use super::super::raw::{AutoOr, Count, DampingModel, Q, RawDamping, RawObserve, RawSolver, S};
use super::ranges::{self, Hard};
use super::{Cell, Ctx};
use crate::diag::Span;
use crate::units::dim;

/// `damping:` (default: hysteretic).
pub(super) fn damping(ctx: &mut Ctx, raw: &S<RawDamping>) -> Option<Damping> {
    let Some(d) = raw else {
        return Some(Damping::Hysteretic);
    };
    let model = d
        .value
        .model
        .map(|m| m.value)
        .unwrap_or(DampingModel::Hysteretic);
    match (model, &d.value.reference_frequencies) {
        (DampingModel::Hysteretic, None) => Some(Damping::Hysteretic),
        (DampingModel::Hysteretic, Some(r)) => {
            ctx.error(
                code::CONFLICT,
                "reference frequencies apply only to viscous damping".into(),
                r.key_or_value(),
                "ignored by hysteretic damping".into(),
                Some("set `damping.model: viscous`, or remove `reference-frequencies`".into()),
            );
            None
        }
        (DampingModel::Viscous, None) => Some(Damping::Viscous(ViscousReferences::default())),
        (DampingModel::Viscous, Some(r)) => {
            let v = &r.value;
            let p = "damping.reference-frequencies";
            let mut refs = ViscousReferences::default();
            let mut ok = true;
            for (slot, q, name) in [
                (&mut refs.rail, &v.rail, "rail"),
                (&mut refs.fastener, &v.fastener, "fastener"),
                (&mut refs.slab, &v.slab, "slab"),
                (&mut refs.support, &v.support, "support"),
                (&mut refs.girder, &v.girder, "girder"),
                (&mut refs.bearing, &v.bearing, "bearing"),
            ] {
                match ctx.opt_pos(q, &format!("{p}.{name}")) {
                    Ok(x) => *slot = x,
                    Err(()) => ok = false,
                }
            }
            ok.then_some(Damping::Viscous(refs))
        }
    }
}

/// `observe:` (default: the fastener nearest mid-cell); the observed fastener lies in the cell.
pub(super) fn observe(ctx: &mut Ctx, raw: &S<RawObserve>, cell: Option<&Cell>) -> Option<Observe> {
    let Some(p) = raw
        .as_ref()
        .and_then(|o| o.value.fastener_position.as_ref())
    else {
        return Some(Observe::default());
    };
    let x = p.value.si;
    match cell {
        Some(c) if !(0.0..=c.length).contains(&x) => {
            ctx.error(
                code::GEOMETRY,
                "observed fastener outside the cell".into(),
                p.span,
                format!(
                    "{} m is outside 0 … {} m",
                    fmt::echo(x),
                    fmt::echo(c.length)
                ),
                Some(format!(
                    "positions are measured from the left end of the {}",
                    c.what
                )),
            );
            None
        }
        _ => Some(Observe {
            fastener_position: Some(x),
        }),
    }
}

/// `solver:` (every setting has a default), each setting in its hard range
/// ([`super::ranges`]).
pub(super) fn solver(ctx: &mut Ctx, raw: &S<RawSolver>) -> Option<SolverSettings> {
    let d = SolverSettings::default();
    let Some(s) = raw else {
        return Some(d);
    };
    let v = &s.value;
    let ring_spans = ring_spans(ctx, &v.ring_spans);
    let max_frequency = max_frequency(ctx, &v.max_frequency, d.max_frequency);
    // Absent: automatic (`SolverSettings::wavenumber_factor_for`); the default passed to
    // `number` is never used.
    let wavenumber_factor = match &v.wavenumber_factor {
        None => Ok(None),
        Some(_) => number(
            ctx,
            &v.wavenumber_factor,
            ("solver.wavenumber-factor", &ranges::WAVENUMBER_FACTOR),
            3.0,
        )
        .map(Some),
    };
    let passing_harmonics = count(
        ctx,
        &v.passing_harmonics,
        ("solver.passing-harmonics", &ranges::PASSING_HARMONICS),
        d.passing_harmonics,
    );
    let tolerance = number(
        ctx,
        &v.tolerance,
        ("solver.tolerance", &ranges::TOLERANCE),
        d.tolerance,
    );
    let beam_subdivision = count(
        ctx,
        &v.beam_subdivision,
        ("solver.beam-subdivision", &ranges::BEAM_SUBDIVISION),
        d.beam_subdivision,
    );
    let max_iterations = count(
        ctx,
        &v.max_iterations,
        ("solver.max-iterations", &ranges::MAX_ITERATIONS),
        d.max_iterations,
    );
    Some(SolverSettings {
        ring_spans: ring_spans.ok()?,
        max_frequency: max_frequency.ok()?,
        passing_harmonics: passing_harmonics.ok()?,
        wavenumber_factor: wavenumber_factor.ok()?,
        beam_subdivision: beam_subdivision.ok()?,
        tolerance: tolerance.ok()?,
        max_iterations: max_iterations.ok()?,
    })
}

/// Reports a solver setting at `at` outside its hard range.
fn out_of_range(ctx: &mut Ctx, path: &str, (got, at): (String, Span), hard: &Hard, default: &str) {
    ctx.error(
        code::SOLVER,
        format!("`{path}` out of range, got {got}"),
        at,
        "out of range".into(),
        Some(format!(
            "{}, {} (default {default}): {}",
            hard.what, hard.shown, hard.why
        )),
    );
}

/// `solver.ring-spans`: `auto` (none) or a count in its range.
fn ring_spans(ctx: &mut Ctx, v: &S<AutoOr>) -> Result<Option<usize>, ()> {
    let r = match v {
        None
        | Some(Spanned {
            value: AutoOr::Auto,
            ..
        }) => return Ok(None),
        Some(r) => r,
    };
    let AutoOr::Value(n) = r.value else {
        unreachable!("auto handled above")
    };
    let c = Spanned {
        value: Count(n),
        span: r.span,
        key: r.key,
    };
    count_in(ctx, &c, ("solver.ring-spans", &ranges::RING_SPANS), "auto").map(Some)
}

/// `solver.max-frequency`, positive and in its range.
fn max_frequency(ctx: &mut Ctx, v: &Q<dim::Frequency>, default: f64) -> Result<f64, ()> {
    let path = "solver.max-frequency";
    let Some(x) = ctx.opt_pos(v, path)? else {
        return Ok(default);
    };
    let hard = &ranges::MAX_FREQUENCY;
    if hard.range.contains(x) {
        return Ok(x);
    }
    let at = v.as_ref().map(|q| q.span).unwrap_or(ctx.top);
    let got = format!("{} Hz", fmt::echo(x));
    out_of_range(ctx, path, (got, at), hard, &format!("{default} Hz"));
    Err(())
}

/// A plain-number setting `(path, range)`, `default` when not given.
fn number(ctx: &mut Ctx, v: &S<f64>, (path, hard): (&str, &Hard), default: f64) -> Result<f64, ()> {
    let Some(x) = v else {
        return Ok(default);
    };
    if hard.range.contains(x.value) {
        return Ok(x.value);
    }
    let shown = if default < 1e-3 {
        format!("{default:e}")
    } else {
        format!("{default}")
    };
    out_of_range(ctx, path, (fmt::echo(x.value), x.span), hard, &shown);
    Err(())
}

/// A count setting `(path, range)`, `default` when not given.
fn count(
    ctx: &mut Ctx,
    v: &S<Count>,
    (path, hard): (&str, &Hard),
    default: usize,
) -> Result<usize, ()> {
    match v {
        None => Ok(default),
        Some(c) => count_in(ctx, c, (path, hard), &default.to_string()),
    }
}

/// A count in its hard range (`≥ 1` unless the range holds 0).
fn count_in(
    ctx: &mut Ctx,
    c: &Spanned<Count>,
    (path, hard): (&str, &Hard),
    default: &str,
) -> Result<usize, ()> {
    // A setting whose range starts at 0 (`passing-harmonics`) takes 0; every other count is ≥ 1.
    if c.value.0 == 0 && hard.range.contains(0.0) {
        return Ok(0);
    }
    let n = ctx.check_count(c, path).ok_or(())?;
    if hard.range.contains(n as f64) {
        return Ok(n);
    }
    out_of_range(ctx, path, (n.to_string(), c.span), hard, default);
    Err(())
}
