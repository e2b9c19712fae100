//! The `irregularity:` section: a sine, a list of harmonics, realisations of a spectrum, or a
//! measured profile, validated into the cell harmonics the solver takes
//! ([`crate::model::Irregularity`]) and, for a spectrum or a profile, every realisation
//! ([`crate::model::Realisations`]). Spectra and profiles are turned into harmonics by
//! [`crate::irregularity`]; this file checks the input and points every problem at its value
//! (in the design file, or at the line of the profile file).

use std::path::Path;

use crate::diag::{Problem, SourceMap, Span};
use crate::fmt;
use crate::irregularity::MAX_AMPLITUDE_M;
use crate::irregularity::profile::{self, CsvProblemKind, Profile, ProfileError};
use crate::irregularity::realise::{self, Band, RealiseError, SpectrumCase, TargetStd};
use crate::irregularity::spectrum::{self, Spectrum, Table, TableError};
use crate::model::{Harmonic, Irregularity, Realisations, SolverSettings, Train};
use crate::units::Quantity;
use crate::units::dim::Length;
use crate::yaml::Spanned;

use super::code;
use super::raw::*;
use super::validate::{Cell, Ctx, GEOMETRY_TOLERANCE};

/// Most realisations a spectrum may ask for (a bound on solve time and memory).
pub const MAX_REALISATIONS: usize = 1000;

/// Most harmonics (orders × realisations) one spectrum may realise on a cell, checked before
/// any is generated: 10⁶ harmonics are 24 MB (a band of 30 orders with 1000 realisations is
/// 30 000; the bound is reached only by bands reaching down to millimetre wavelengths).
pub const MAX_REALISED_HARMONICS: u64 = 1_000_000;

/// The validated section: the irregularity the single-case path solves and, for a spectrum or
/// a profile, all realisations (the first of which is `irregularity`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Section {
    pub(crate) irregularity: Irregularity,
    pub(crate) realisations: Option<Realisations>,
}

impl Section {
    fn deterministic(irregularity: Irregularity) -> Section {
        Section {
            irregularity,
            realisations: None,
        }
    }

    fn random(origin: String, cases: Vec<Irregularity>) -> Section {
        Section {
            irregularity: cases[0].clone(),
            realisations: Some(Realisations { origin, cases }),
        }
    }
}

/// The solver's frequency cut-off as the design gives it (`None` when it is invalid, which the
/// solver section reports), with its span if written.
fn max_frequency(solver: Option<&Spanned<RawSolver>>) -> Option<(f64, Option<Span>)> {
    match solver.and_then(|s| s.value.max_frequency.as_ref()) {
        None => Some((crate::model::SolverSettings::default().max_frequency, None)),
        Some(q) if q.value.si > 0.0 => Some((q.value.si, Some(q.span))),
        Some(_) => None,
    }
}

/// `irregularity:` of a design (default: a smooth rail). Needs the cell for the wavelengths;
/// `None` (with the problems in `ctx`) when it is invalid or the cell is.
pub(super) fn section(
    ctx: &mut Ctx,
    raw: &RawDesign,
    cell: Option<&Cell>,
    train: Option<&Train>,
) -> Option<Section> {
    match (&raw.irregularity, cell) {
        (None, _) => Some(Section::default()),
        (Some(irr), Some(cell)) => {
            forms(ctx, irr, cell, train.map(|t| t.speed), raw.solver.as_ref())
        }
        (Some(_), None) => None,
    }
}

/// The excitation `c·n/L` of every harmonic of `irr` stays below `solver.max-frequency`.
pub(super) fn above_cutoff(
    ctx: &mut Ctx,
    raw: &RawDesign,
    (irr, t, s): (&Irregularity, &Train, &SolverSettings),
    cell: &Cell,
) {
    let Some((h, f)) = irr
        .harmonics
        .iter()
        .map(|h| (h, t.speed * h.order as f64 / cell.length))
        .find(|&(_, f)| f > s.max_frequency)
    else {
        return;
    };
    let at = raw
        .solver
        .as_ref()
        .and_then(|s| s.value.max_frequency.as_ref().map(|m| m.span))
        .or(raw.irregularity.as_ref().map(|i| i.key_or_value()))
        .unwrap_or(ctx.top);
    ctx.error(
        code::ABOVE_CUTOFF,
        format!(
            "the irregularity excites {} Hz, above the solver's {} Hz cut-off",
            fmt::echo(f),
            fmt::echo(s.max_frequency)
        ),
        at,
        format!("harmonic of order {} at c/λ = {} Hz", h.order, fmt::echo(f)),
        Some(format!(
            "raise `solver.max-frequency` to at least {} Hz, or use a longer wavelength",
            fmt::echo((f * 1.5).ceil())
        )),
    );
}

/// Validates the one form the `irregularity:` section gives, on a cell (`speed` and the
/// solver's cut-off bound the shortest wavelength a spectrum or profile may ask for).
pub(super) fn forms(
    ctx: &mut Ctx,
    irr: &Spanned<RawIrregularity>,
    cell: &Cell,
    speed: Option<f64>,
    solver: Option<&Spanned<RawSolver>>,
) -> Option<Section> {
    let v = &irr.value;
    let given: Vec<&str> = [
        ("sine", v.sine.is_some()),
        ("harmonics", v.harmonics.is_some()),
        ("spectrum", v.spectrum.is_some()),
        ("profile", v.profile.is_some()),
    ]
    .iter()
    .filter(|g| g.1)
    .map(|g| g.0)
    .collect();
    if given.len() > 1 {
        let list: Vec<String> = given.iter().map(|g| format!("`{g}`")).collect();
        let (last, rest) = list.split_last().expect("two or more");
        ctx.error(
            code::CONFLICT,
            "give the irregularity one way".into(),
            irr.key_or_value(),
            if list.len() == 2 {
                format!("both {} and {last}", rest[0])
            } else {
                format!("{} and {last}", rest.join(", "))
            },
            Some(
                "keep one of `sine: {amplitude, wavelength}`, `harmonics: [...]`, \
                 `spectrum: {name, band, ...}` or `profile: {file, columns}`"
                    .into(),
            ),
        );
        return None;
    }
    let limit = max_frequency(solver);
    if let Some(s) = &v.sine {
        return sine(ctx, s, cell, speed).map(Section::deterministic);
    }
    if let Some(list) = &v.harmonics {
        return harmonic_list(ctx, list, cell, speed).map(Section::deterministic);
    }
    let cutoff = match (speed, limit) {
        (Some(c), Some((f, at))) => Some(Cutoff {
            speed: c,
            max_frequency: f,
            at,
        }),
        _ => None,
    };
    if let Some(s) = &v.spectrum {
        return spectrum(ctx, s, cell, cutoff);
    }
    if let Some(p) = &v.profile {
        return profile(ctx, p, cell, cutoff);
    }
    Some(Section::default())
}

/// The harmonics a spectrum `irr` would realise on a cell of `length` m (orders ×
/// realisations), from the values as written; 0 for any other form, or when the band or the
/// count is invalid (its validation reports that).
pub(crate) fn realised_harmonics(irr: &RawIrregularity, length: f64) -> u64 {
    let Some(sp) = &irr.spectrum else {
        return 0;
    };
    let band = sp.value.band.as_ref().and_then(|b| {
        let from = b.value.from.as_ref()?.value.si;
        let to = b.value.to.as_ref()?.value.si;
        (from > 0.0 && to > from).then_some(Band {
            shortest: from,
            longest: to,
        })
    });
    let Some(Ok(orders)) = band.map(|b| realise::orders(length, b)) else {
        return 0;
    };
    let n = sp
        .value
        .realisations
        .as_ref()
        .map_or(1, |q| u64::try_from(q.value.0).unwrap_or(0))
        .min(MAX_REALISATIONS as u64);
    (u64::from(orders.end() - orders.start()) + 1).saturating_mul(n)
}

/// The solver's frequency cut-off and the train speed.
#[derive(Clone, Copy)]
struct Cutoff {
    speed: f64,
    max_frequency: f64,
    /// `solver.max-frequency` when written.
    at: Option<Span>,
}

fn sine(
    ctx: &mut Ctx,
    s: &Spanned<RawSine>,
    cell: &Cell,
    speed: Option<f64>,
) -> Option<Irregularity> {
    let sat = s.key_or_value();
    let amplitude = ctx
        .req(
            &s.value.amplitude,
            "irregularity.sine.amplitude",
            sat,
            "a length ≥ 0, for example `50 um`",
        )
        .map(|a| (a.value.si, a.span));
    let amplitude =
        amplitude.and_then(|(a, sp)| nonneg_amplitude(ctx, a, sp, "irregularity.sine.amplitude"));
    let order = ctx
        .req(
            &s.value.wavelength,
            "irregularity.sine.wavelength",
            sat,
            "a length, for example `0.552 m`",
        )
        .and_then(|w| order_of(ctx, w, "irregularity.sine.wavelength", cell, speed));
    let phase = s.value.phase.map(|p| p.value.si).unwrap_or(0.0);
    let (amplitude, order) = (amplitude?, order?);
    let mut harmonics = Vec::new();
    if amplitude > 0.0 {
        harmonics.push(Harmonic {
            order,
            amplitude,
            phase,
        });
    }
    Some(Irregularity { harmonics })
}

fn harmonic_list(
    ctx: &mut Ctx,
    list: &Spanned<Vec<Spanned<RawHarmonic>>>,
    cell: &Cell,
    speed: Option<f64>,
) -> Option<Irregularity> {
    let mut harmonics = Vec::new();
    let mut ok = true;
    for (i, h) in list.value.iter().enumerate() {
        let p = format!("irregularity.harmonics[{i}]");
        let order = match (&h.value.wavelength, &h.value.order) {
            (Some(_), Some(_)) | (None, None) => {
                if !ctx.was_removed(&format!("{p}.wavelength"))
                    && !ctx.was_removed(&format!("{p}.order"))
                {
                    ctx.error(
                        code::HARMONIC,
                        "give a harmonic's `wavelength` or its `order`, not both".into(),
                        h.span,
                        "exactly one of `wavelength`, `order`".into(),
                        Some("`order` is the number of wavelengths per cell, L/λ".into()),
                    );
                }
                None
            }
            (Some(w), None) => order_of(ctx, w, &format!("{p}.wavelength"), cell, speed),
            (None, Some(o)) => ctx
                .check_count(o, &format!("{p}.order"))
                .and_then(|n| harmonic_order(ctx, n, o.span, &format!("{p}.order"), cell)),
        };
        let amplitude = ctx
            .req(
                &h.value.amplitude,
                &format!("{p}.amplitude"),
                h.span,
                "a length ≥ 0, for example `20 um`",
            )
            .map(|a| (a.value.si, a.span))
            .and_then(|(a, sp)| nonneg_amplitude(ctx, a, sp, &format!("{p}.amplitude")));
        let phase = h.value.phase.map(|p| p.value.si).unwrap_or(0.0);
        match (order, amplitude) {
            (Some(order), Some(amplitude)) => {
                if amplitude > 0.0 {
                    harmonics.push(Harmonic {
                        order,
                        amplitude,
                        phase,
                    })
                }
            }
            _ => ok = false,
        }
    }
    ok.then_some(Irregularity { harmonics })
}

/// The order `L/λ` of a wavelength, with a warning when it had to be rounded; `None` (with an
/// error) when the wavelength is longer than twice the cell.
fn order_of(
    ctx: &mut Ctx,
    q: &Spanned<Quantity<Length>>,
    path: &str,
    cell: &Cell,
    speed: Option<f64>,
) -> Option<u32> {
    let lambda = ctx.check_pos(q, path)?;
    let ratio = cell.length / lambda;
    let order = ratio.round();
    if order < 1.0 {
        ctx.error(
            code::WAVELENGTH,
            format!("wavelength longer than the {}", cell.what),
            q.span,
            format!("{} m / {} m = {} wavelengths per {}", fmt::echo(cell.length), fmt::echo(lambda), fmt::significant(ratio, 3), cell.what),
            Some(format!(
                "the periodic method needs a whole number of wavelengths per {} ({} m): use at most {} m",
                cell.what,
                fmt::echo(cell.length),
                fmt::echo(cell.length)
            )),
        );
        return None;
    }
    if order > u32::MAX as f64 {
        ctx.error(
            code::WAVELENGTH,
            "wavelength too short".into(),
            q.span,
            "more than 4·10⁹ wavelengths per cell".into(),
            None,
        );
        return None;
    }
    let snapped = cell.length / order;
    if (snapped - lambda).abs() > GEOMETRY_TOLERANCE * lambda {
        let freq = speed
            .map(|c| format!(" (c/λ = {} Hz)", fmt::echo(c / snapped)))
            .unwrap_or_default();
        ctx.warn(
            code::WAVELENGTH_SNAPPED,
            format!(
                "wavelength {} m is not the {} divided by a whole number; using {} m",
                fmt::significant(lambda, 5),
                cell.what,
                fmt::suggested(snapped, GEOMETRY_TOLERANCE / 2.0)
            ),
            q.span,
            format!(
                "{} m / {} m = {} wavelengths per {}",
                fmt::echo(cell.length),
                fmt::significant(lambda, 5),
                fmt::significant(ratio, 4),
                cell.what
            ),
            format!(
                "the periodic method needs a whole number of wavelengths per {}; λ = {}/{} = {} m is used{freq}. Write `wavelength: {} m` to silence this warning",
                cell.what,
                fmt::echo(cell.length),
                order,
                fmt::suggested(snapped, GEOMETRY_TOLERANCE / 2.0),
                fmt::suggested(snapped, GEOMETRY_TOLERANCE / 2.0)
            ),
        );
    }
    Some(order as u32)
}

/// A harmonic's `order` (already ≥ 1) as the model's `u32`.
fn harmonic_order(ctx: &mut Ctx, n: usize, span: Span, path: &str, cell: &Cell) -> Option<u32> {
    if let Ok(o) = u32::try_from(n) {
        return Some(o);
    }
    ctx.error(
        code::TOO_LARGE,
        format!("`{path}` is {n}, more than the largest order, {}", u32::MAX),
        span,
        format!("at most {}", u32::MAX),
        Some(format!(
            "the order is the number of wavelengths per {}, L/λ: order {n} is λ = {} m on the {} m {}; the solver's cut-off admits far fewer (`c·order/L` ≤ `solver.max-frequency`)",
            cell.what,
            fmt::significant(cell.length / n as f64, 3),
            fmt::echo(cell.length),
            cell.what
        )),
    );
    None
}

/// An irregularity amplitude or standard deviation at `path` must not exceed
/// [`MAX_AMPLITUDE_M`] (and must be finite): an error pointing at the value.
fn within_bound(ctx: &mut Ctx, a: f64, span: Span, path: &str) -> bool {
    if a <= MAX_AMPLITUDE_M {
        return true;
    }
    ctx.error(
        code::AMPLITUDE,
        if a.is_finite() {
            format!(
                "`{path}` is {} m, more than the {} m the model accepts",
                fmt::echo(a),
                fmt::echo(MAX_AMPLITUDE_M)
            )
        } else {
            format!("`{path}` must be finite, got {a}")
        },
        span,
        format!("more than {} m", fmt::echo(MAX_AMPLITUDE_M)),
        Some(
            "rail irregularity is micrometres to millimetres (the rail head is 0.17 m high, so a metre is no longer a rail under a rolling wheel): check the unit, for example `50 um` or `2 mm` (docs/input-reference.md, Irregularity)"
                .into(),
        ),
    );
    false
}

fn nonneg_amplitude(ctx: &mut Ctx, a: f64, span: Span, path: &str) -> Option<f64> {
    if a >= 0.0 || a.is_nan() {
        if !within_bound(ctx, a, span, path) {
            return None;
        }
        ctx.plausible(path, a, span);
        return Some(a);
    }
    ctx.error(
        code::NON_POSITIVE,
        format!("`{path}` must not be negative, got {}", fmt::echo(a)),
        span,
        "must be ≥ 0".into(),
        Some("to flip the profile use `phase: 180 deg`; an amplitude of 0 is a smooth rail".into()),
    );
    None
}

/// A validated band with the spans of its ends.
struct BandAt {
    band: Band,
    from: Span,
    to: Span,
}

/// Warns (`trackcheck::input::implausible`, at the end concerned) when `b` reaches outside
/// the wavelengths `spectrum`'s fit is given for ([`Spectrum::fit_wavelengths`]: the FRA
/// classes' 1.524–304.8 m): there the spectrum is extrapolated.
fn fit_range(ctx: &mut Ctx, spectrum: &Spectrum, b: &BandAt) {
    let Some((lo, hi)) = spectrum.fit_wavelengths() else {
        return;
    };
    let name = spectrum.name();
    // Widened by 1e-9 so that an end written as the range's end, in any unit, is inside.
    for (outside, end, value, span, limit) in [
        (
            b.band.shortest < lo * (1.0 - 1e-9),
            "from",
            b.band.shortest,
            b.from,
            lo,
        ),
        (
            b.band.longest > hi * (1.0 + 1e-9),
            "to",
            b.band.longest,
            b.to,
            hi,
        ),
    ] {
        if !outside {
            continue;
        }
        let (side, write) = if end == "from" {
            ("below", "Start the band at")
        } else {
            ("above", "End the band at")
        };
        ctx.warn(
            code::IMPLAUSIBLE,
            format!(
                "`irregularity.spectrum.band.{end}` is {} m, outside the wavelengths the {name} \
                 fit is given for ({}–{} m, 0.5–1000 ft)",
                fmt::echo(value),
                fmt::echo(lo),
                fmt::echo(hi)
            ),
            span,
            format!("{side} {} m", fmt::echo(limit)),
            format!(
                "the FRA fits are used over 1.524–304.8 m (0.5–1000 ft: the minimum and maximum \
                 wavelength of TTB-2D's FRA options; the FRA report itself was not read, \
                 confidence medium), and {side} it the spectrum is extrapolated. {write} {} m, \
                 or give a `table:` of a spectrum measured there; the design is used as written \
                 (`--deny-warnings` makes this an error)",
                fmt::echo(limit)
            ),
        );
    }
}

/// A wavelength band `{from, to}`: both positive, `from < to`.
fn band(ctx: &mut Ctx, b: &Spanned<RawBand>, path: &str) -> Option<BandAt> {
    let at = b.key_or_value();
    let what = "a wavelength, for example `3 m`";
    let from = ctx
        .req(&b.value.from, &format!("{path}.from"), at, what)
        .and_then(|q| {
            ctx.check_pos(q, &format!("{path}.from"))
                .map(|v| (v, q.span))
        });
    let to = ctx
        .req(&b.value.to, &format!("{path}.to"), at, what)
        .and_then(|q| ctx.check_pos(q, &format!("{path}.to")).map(|v| (v, q.span)));
    let ((from, fs), (to, ts)) = (from?, to?);
    if from >= to {
        ctx.error(
            code::BAND,
            format!(
                "`{path}` runs from {} m to {} m: `from` must be the shorter wavelength",
                fmt::echo(from),
                fmt::echo(to)
            ),
            fs,
            "not shorter than `to`".into(),
            Some(format!(
                "write `{{from: {} m, to: {} m}}` (the EN 13848 D1 band is 3 m to 25 m)",
                fmt::echo(from.min(to)),
                fmt::echo(from.max(to))
            )),
        );
        ctx.also_last(ts, "the longer end".into());
        return None;
    }
    Some(BandAt {
        band: Band {
            shortest: from,
            longest: to,
        },
        from: fs,
        to: ts,
    })
}

/// The orders of a band on the cell, every failure reported at the band.
fn band_orders(
    ctx: &mut Ctx,
    b: &BandAt,
    path: &str,
    cell: &Cell,
    cutoff: Option<Cutoff>,
) -> Option<std::ops::RangeInclusive<u32>> {
    let range = match realise::orders(cell.length, b.band) {
        Ok(r) => r,
        Err(RealiseError::BandPastCell { longest, cell: l }) => {
            ctx.error(
                code::WAVELENGTH,
                format!(
                    "`{path}` reaches {} m, past the {} of {} m",
                    fmt::echo(longest),
                    cell.what,
                    fmt::echo(l)
                ),
                b.to,
                format!("longer than the {}", cell.what),
                Some(format!(
                    "the periodic method represents whole numbers of wavelengths per {}: the longest admissible wavelength is {} m; set `to: {} m` or shorter",
                    cell.what,
                    fmt::echo(l),
                    fmt::echo(l)
                )),
            );
            return None;
        }
        Err(RealiseError::NoOrder { cell: l, band }) => {
            let below = (l / band.longest).floor().max(1.0);
            let above = below + 1.0;
            ctx.error(
                code::BAND,
                format!(
                    "`{path}` holds no wavelength of the form {}/m (a whole number of wavelengths per {})",
                    fmt::echo(l),
                    cell.what
                ),
                b.from,
                format!("{} m … {} m", fmt::echo(band.shortest), fmt::echo(band.longest)),
                Some(format!(
                    "the nearest admissible wavelengths are {} m (m = {}) and {} m (m = {}): widen the band to include one",
                    fmt::echo(l / below),
                    below,
                    fmt::echo(l / above),
                    above
                )),
            );
            return None;
        }
        Err(e) => {
            ctx.error(
                code::TOO_LARGE,
                format!("`{path}`: {e}"),
                b.from,
                "too short a wavelength".into(),
                Some("start the band at a longer wavelength".into()),
            );
            return None;
        }
    };
    if let Some(c) = cutoff {
        let top = *range.end();
        let f = c.speed * top as f64 / cell.length;
        if top as u64 > realise::max_order(cell.length, c.speed, c.max_frequency) {
            let shortest = realise::shortest_admissible(c.speed, c.max_frequency);
            ctx.error(
                code::ABOVE_CUTOFF,
                format!(
                    "`{path}` excites {} Hz, above the solver's {} Hz cut-off",
                    fmt::echo(f),
                    fmt::echo(c.max_frequency)
                ),
                b.from,
                format!(
                    "λ = {} m (order {top}) at c/λ = {} Hz",
                    fmt::significant(cell.length / top as f64, 4),
                    fmt::echo(f)
                ),
                Some(format!(
                    "start the band at {} m or longer (c/f_max, the shortest admissible wavelength at this speed), or raise `solver.max-frequency` to at least {} Hz",
                    fmt::significant(shortest, 4),
                    fmt::echo(f.ceil())
                )),
            );
            if let Some(at) = c.at {
                ctx.also_last(at, "the cut-off".into());
            }
            return None;
        }
    }
    Some(range)
}

fn table(ctx: &mut Ctx, t: &Spanned<Vec<Spanned<RawPsdPoint>>>) -> Option<Table> {
    let mut points = Vec::new();
    let mut ok = true;
    for (i, p) in t.value.iter().enumerate() {
        let path = format!("irregularity.spectrum.table[{i}]");
        let k = ctx.req(
            &p.value.wavenumber,
            &format!("{path}.wavenumber"),
            p.span,
            "a wavenumber, for example `0.5 rad/m` or `0.08 cycle/m`",
        );
        let s = ctx.req(
            &p.value.psd,
            &format!("{path}.psd"),
            p.span,
            "a one-sided PSD, for example `1.0e-6 m^3/rad` (m²/(rad/m))",
        );
        match (k, s) {
            (Some(k), Some(s)) => points.push((k.value.si, s.value.si)),
            _ => ok = false,
        }
    }
    if !ok {
        return None;
    }
    match Table::new(&points) {
        Ok(t) => Some(t),
        Err(errors) => {
            let help = "list `{wavenumber, psd}` points by increasing wavenumber; the PSD is one-sided, m²/(rad/m) (write `m^3/rad`, or `m^3/cycle` for m²/(cycle/m)), and is interpolated log–log";
            for e in errors {
                let point = |i: usize| &t.value[i].value;
                let value_at = |i: usize, psd: bool| {
                    let p = point(i);
                    let s = if psd {
                        p.psd.as_ref().map(|q| q.span)
                    } else {
                        p.wavenumber.as_ref().map(|q| q.span)
                    };
                    s.unwrap_or(t.value[i].span)
                };
                let (at, label, msg) = match e {
                    TableError::TooFew => (
                        t.span,
                        "fewer than two points".to_string(),
                        "a PSD table needs at least two points".to_string(),
                    ),
                    TableError::WavenumberNotPositive(i) => (
                        value_at(i, false),
                        "not positive".into(),
                        format!(
                            "table point {i}: the wavenumber must be positive, got {} rad/m",
                            fmt::echo(points[i].0)
                        ),
                    ),
                    TableError::PsdNotPositive(i) => (
                        value_at(i, true),
                        "not positive".into(),
                        format!(
                            "table point {i}: the PSD must be positive, got {} m²/(rad/m)",
                            fmt::echo(points[i].1)
                        ),
                    ),
                    TableError::NotIncreasing(i) => (
                        value_at(i, false),
                        format!("not above point {}", i - 1),
                        format!(
                            "table point {i}: wavenumbers must increase ({} rad/m after {} rad/m)",
                            fmt::echo(points[i].0),
                            fmt::echo(points[i - 1].0)
                        ),
                    ),
                };
                ctx.error(code::TABLE, msg, at, label, Some(help.into()));
            }
            None
        }
    }
}

fn spectrum(
    ctx: &mut Ctx,
    s: &Spanned<RawSpectrum>,
    cell: &Cell,
    cutoff: Option<Cutoff>,
) -> Option<Section> {
    let v = &s.value;
    let at = s.key_or_value();
    let psd_at = v
        .table
        .as_ref()
        .map(|t| t.key_or_value())
        .or(v.name.as_ref().map(|n| n.span))
        .unwrap_or(at);
    let psd = match (&v.name, &v.table) {
        (Some(n), None) => match Spectrum::by_name(&n.value) {
            Some(sp) => Some(sp),
            None => {
                let mut help = match crate::diag::suggest(&n.value, spectrum::NAMES.iter().copied())
                {
                    Some(s) => format!("did you mean `{s}`? "),
                    None => String::new(),
                };
                help.push_str(&format!(
                    "the shipped spectra are {} (docs/input-reference.md gives their formulas and sources), or give a `table:`",
                    spectrum::NAMES
                        .iter()
                        .map(|n| format!("`{n}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ));
                ctx.error(
                    code::SPECTRUM,
                    format!("unknown spectrum `{}`", n.value),
                    n.span,
                    "not a shipped spectrum".into(),
                    Some(help),
                );
                None
            }
        },
        (None, Some(t)) => table(ctx, t).map(Spectrum::Table),
        (Some(n), Some(_)) => {
            ctx.error(
                code::CONFLICT,
                "give the spectrum by `name` or by `table`, not both".into(),
                n.key_or_value(),
                "both `name` and `table`".into(),
                Some("keep `name: german-low` (a shipped spectrum) or `table: [...]`".into()),
            );
            None
        }
        (None, None) => {
            if !ctx.was_removed("irregularity.spectrum.name")
                && !ctx.was_removed("irregularity.spectrum.table")
            {
                ctx.error(
                    code::MISSING,
                    "missing `irregularity.spectrum.name`".into(),
                    at,
                    "no `name` or `table`".into(),
                    Some(format!(
                        "add `name:` with one of {}, or a `table:` of wavenumber and PSD",
                        spectrum::NAMES.join(", ")
                    )),
                );
            }
            None
        }
    };
    let b = ctx
        .req(
            &v.band,
            "irregularity.spectrum.band",
            at,
            "the wavelengths to realise, for example `{from: 3 m, to: 25 m}`",
        )
        .and_then(|b| band(ctx, b, "irregularity.spectrum.band"));
    let orders = b
        .as_ref()
        .and_then(|b| band_orders(ctx, b, "irregularity.spectrum.band", cell, cutoff));
    if let (Some(sp), Some(b)) = (&psd, &b) {
        fit_range(ctx, sp, b);
    }
    let realisations = match &v.realisations {
        None => Some(1),
        Some(q) => ctx
            .check_count(q, "irregularity.spectrum.realisations")
            .and_then(|n| {
                if n <= MAX_REALISATIONS {
                    Some(n)
                } else {
                    ctx.error(
                        code::TOO_LARGE,
                        format!("{n} realisations, more than {MAX_REALISATIONS}"),
                        q.span,
                        format!("at most {MAX_REALISATIONS}"),
                        Some("the statistics of 20 to 100 realisations are usually stable to a few per cent".into()),
                    );
                    None
                }
            }),
    };
    let seed = match &v.seed {
        None => Some(1u64),
        Some(q) => match u64::try_from(q.value.0) {
            Ok(s) => Some(s),
            Err(_) => {
                let negative = q.value.0 < 0;
                ctx.error(
                    if negative { code::NON_POSITIVE } else { code::TOO_LARGE },
                    if negative {
                        format!("`irregularity.spectrum.seed` must not be negative, got {}", q.value.0)
                    } else {
                        format!("`irregularity.spectrum.seed` is {}, more than {}", q.value.0, u64::MAX)
                    },
                    q.span,
                    if negative { "must be ≥ 0".into() } else { format!("at most {}", u64::MAX) },
                    Some(format!("a seed is a whole number from 0 to {} (2⁶⁴ − 1); the same seed gives the same realisations on every machine", u64::MAX)),
                );
                None
            }
        },
    };
    let std = match &v.std {
        None => Some(None),
        Some(q) => ctx
            .check_pos(q, "irregularity.spectrum.std")
            .filter(|&x| within_bound(ctx, x, q.span, "irregularity.spectrum.std"))
            .map(Some),
    };
    let std_band = match (&v.std_band, &v.std) {
        (None, _) => Some(None),
        (Some(sb), None) => {
            ctx.error(
                code::CONFLICT,
                "`std-band` without `std`".into(),
                sb.key_or_value(),
                "the band of a standard deviation that is not given".into(),
                Some("add `std:` (for example `std: 1 mm`), or remove `std-band`".into()),
            );
            None
        }
        (Some(sb), Some(_)) => band(ctx, sb, "irregularity.spectrum.std-band").map(Some),
    };
    // Bounded before anything is generated: the realisations are orders × realisations
    // harmonics, copied into every design solved under them.
    if let (Some(b), Some(orders), Some(n)) = (&b, &orders, realisations) {
        let count = u64::from(orders.end() - orders.start()) + 1;
        let total = count.saturating_mul(n as u64);
        if total > MAX_REALISED_HARMONICS {
            let most = (MAX_REALISED_HARMONICS / count).max(1);
            // The shortest wavelength at which `n` realisations fit.
            let fit_orders = (MAX_REALISED_HARMONICS / n as u64).max(1);
            let shortest = 1.005 * cell.length / (*orders.start() as f64 + fit_orders as f64 - 1.0);
            let at = v.realisations.as_ref().map_or(b.from, |q| q.span);
            ctx.error(
                code::TOO_LARGE,
                format!(
                    "`irregularity.spectrum` realises {count} orders × {n} realisations = {total} \
                     harmonics on the {} of {} m, more than {MAX_REALISED_HARMONICS}",
                    cell.what,
                    fmt::echo(cell.length)
                ),
                at,
                format!("{n} realisations of {count} orders"),
                Some(format!(
                    "ask for at most {most} realisations of this band, or start the band at {} m \
                     or longer for {n} (every realisation is solved; the statistics of 20 to 100 \
                     realisations are usually stable to a few per cent)",
                    fmt::significant(shortest, 3)
                )),
            );
            if v.realisations.is_some() {
                ctx.also_last(b.from, format!("{count} orders from here to `to`"));
            }
            return None;
        }
    }
    let (psd, b, orders, realisations, seed, std, std_band) =
        (psd?, b?, orders?, realisations?, seed?, std?, std_band?);
    let target_std = std.map(|std| TargetStd {
        std,
        band: std_band.as_ref().map_or(b.band, |sb| sb.band),
    });
    let case = SpectrumCase {
        spectrum: psd,
        band: b.band,
        realisations,
        seed,
        target_std,
    };
    match realise::realise(&case, cell.length) {
        Ok(cases) => {
            let mut origin = format!(
                "{}, {} m to {} m ({} orders), {} realisation{}, seed {seed}",
                case.spectrum.name(),
                fmt::echo(b.band.shortest),
                fmt::echo(b.band.longest),
                orders.end() - orders.start() + 1,
                realisations,
                if realisations == 1 { "" } else { "s" },
            );
            if let Some(t) = target_std {
                origin.push_str(&format!(
                    ", scaled to σ = {} mm in {} m to {} m",
                    fmt::echo(t.std * 1e3),
                    fmt::echo(t.band.shortest),
                    fmt::echo(t.band.longest)
                ));
            }
            Some(Section::random(origin, cases))
        }
        Err(RealiseError::StdBandEmpty) => {
            let sb = std_band.as_ref().unwrap_or(&b);
            ctx.error(
                code::BAND,
                "`irregularity.spectrum.std-band` holds none of the realised wavelengths".into(),
                sb.from,
                format!(
                    "{} m … {} m",
                    fmt::echo(sb.band.shortest),
                    fmt::echo(sb.band.longest)
                ),
                Some(format!(
                    "the realised wavelengths are {}/m for m = {} … {}: make the bands overlap",
                    fmt::echo(cell.length),
                    orders.start(),
                    orders.end()
                )),
            );
            None
        }
        Err(RealiseError::StdBandZero { variance }) => {
            let sb = std_band.as_ref().unwrap_or(&b);
            ctx.error(
                code::SPECTRUM,
                format!(
                    "the spectrum is zero, or underflows, in `irregularity.spectrum.std-band`: its variance there is {} m²",
                    if variance == 0.0 { "0".to_string() } else { format!("{variance:e}") }
                ),
                psd_at,
                "no variance to scale".into(),
                Some(format!(
                    "scaling to `std` needs a spectrum whose variance in {} m … {} m is a normal number (above about 1e-308 m²): give the PSD in its real size (a table in m²/(rad/m), for example `1.0e-6 m^3/rad`), or remove `std`",
                    fmt::echo(sb.band.shortest),
                    fmt::echo(sb.band.longest)
                )),
            );
            if let Some(q) = &v.std {
                ctx.also_last(q.span, "the standard deviation to scale to".into());
            }
            None
        }
        Err(RealiseError::AmplitudeTooLarge { order, amplitude }) => {
            let (at, label) = match &v.std {
                Some(q) => (q.span, "scaled to this".to_string()),
                None => (psd_at, "this spectrum".to_string()),
            };
            ctx.error(
                code::AMPLITUDE,
                if amplitude.is_finite() {
                    format!(
                        "the spectrum gives order {order} (λ = {} m) an amplitude of {} m, more than the {} m the model accepts",
                        fmt::significant(cell.length / order as f64, 4),
                        fmt::significant(amplitude, 3),
                        fmt::echo(MAX_AMPLITUDE_M)
                    )
                } else {
                    format!(
                        "the spectrum gives order {order} (λ = {} m) an amplitude that is not finite ({amplitude})",
                        fmt::significant(cell.length / order as f64, 4)
                    )
                },
                at,
                label,
                Some(
                    "an order's amplitude is √(2·S·ΔΩ), ΔΩ = 2π/L: a PSD of longitudinal level is of order 1e-6 m²/(rad/m) at λ = 10 m; check the table's unit (`m^3/rad`, `m^3/cycle`), or the `std` and `std-band`"
                        .into(),
                ),
            );
            None
        }
        Err(RealiseError::OutsideTable {
            need_lo,
            need_hi,
            have_lo,
            have_hi,
        }) => {
            ctx.error(
                code::SPECTRUM,
                "the band reaches outside the PSD table".into(),
                b.from,
                format!(
                    "needs {} … {} rad/m",
                    fmt::significant(need_lo, 4),
                    fmt::significant(need_hi, 4)
                ),
                Some(format!(
                    "the table covers {} … {} rad/m (wavelengths {} m … {} m) and is not extrapolated: extend it or narrow the band",
                    fmt::significant(have_lo, 4),
                    fmt::significant(have_hi, 4),
                    fmt::significant(2.0 * std::f64::consts::PI / have_hi, 4),
                    fmt::significant(2.0 * std::f64::consts::PI / have_lo, 4)
                )),
            );
            None
        }
        Err(e) => {
            ctx.error(
                code::BAND,
                format!("`irregularity.spectrum.band`: {e}"),
                b.from,
                "cannot be realised".into(),
                None,
            );
            None
        }
    }
}

fn profile(
    ctx: &mut Ctx,
    p: &Spanned<RawProfile>,
    cell: &Cell,
    cutoff: Option<Cutoff>,
) -> Option<Section> {
    let v = &p.value;
    let at = p.key_or_value();
    let file = ctx.req(
        &v.file,
        "irregularity.profile.file",
        at,
        "the CSV file of the measured level, relative to this design file, for example `level.csv`",
    );
    let columns = match &v.columns {
        None => Some(("x".to_string(), "z".to_string())),
        Some(c) if c.value.len() == 2 => Some((c.value[0].value.clone(), c.value[1].value.clone())),
        Some(c) => {
            ctx.error(
                code::PROFILE_COLUMN,
                format!(
                    "`irregularity.profile.columns` names {} columns, not 2",
                    c.value.len()
                ),
                c.span,
                "position and level".into(),
                Some("write `columns: [x, z]`: the position column, then the level column".into()),
            );
            None
        }
    };
    let b = match &v.band {
        None => Some(None),
        Some(b) => band(ctx, b, "irregularity.profile.band").map(Some),
    };
    let orders = match &b {
        Some(Some(b)) => band_orders(ctx, b, "irregularity.profile.band", cell, cutoff).map(Some),
        Some(None) => Some(None),
        None => None,
    };
    let (file, (xn, zn), orders) = (file?, columns?, orders?);
    // The file is relative to the file the `file:` value was written in.
    let written_in = ctx.sources.name(file.span.src).to_string();
    let path = Path::new(&written_in)
        .parent()
        .unwrap_or(Path::new(""))
        .join(&file.value);
    let shown = path.display().to_string();
    let kind = crate::input::InputKind::Profile;
    let text = match crate::input::read_input(&path, kind) {
        Ok(t) => t,
        Err(e) => {
            ctx.error(
                e.code(code::IO),
                e.message(&shown, kind),
                file.span,
                "this file".into(),
                Some(e.help(kind, "the path is relative to the design file; a profile is a CSV of position and level, see `docs/input-reference.md`")),
            );
            return None;
        }
    };
    let mut sources: SourceMap = ctx.sources.clone();
    let id = sources.add(&shown, &text);
    let parsed = match Profile::parse(&text, &xn, &zn) {
        Ok(p) => p,
        Err(problems) => {
            for q in problems {
                let kind = match q.kind {
                    CsvProblemKind::MissingColumn => code::PROFILE_COLUMN,
                    CsvProblemKind::NotANumber => code::PROFILE_VALUE,
                    CsvProblemKind::NotIncreasing => code::PROFILE_ORDER,
                    CsvProblemKind::Unit => code::PROFILE_UNIT,
                    CsvProblemKind::TooFew => code::PROFILE_POINTS,
                };
                let span = Span {
                    src: id,
                    offset: q.offset,
                    len: q.len,
                };
                ctx.problems.push(
                    Problem::error(kind, q.message)
                        .at(&sources, span, q.label)
                        .help(q.help),
                );
            }
            return None;
        }
    };
    let given_band = orders.is_some();
    let orders = match orders {
        Some(r) => r,
        None => {
            // Every order the widest gap resolves and the solver admits; at least order 1, so
            // that a profile too sparse even for it is reported at its gaps by `windows`, and
            // a cut-off below it by the check of the excitation frequencies.
            let nyq = u64::from(profile::nyquist_order(&parsed, cell.length));
            let solver = cutoff.map(|c| realise::max_order(cell.length, c.speed, c.max_frequency));
            let top = solver.map_or(nyq, |s| nyq.min(s)).max(1);
            let limit = profile::highest_order();
            if top > u64::from(limit) {
                ctx.error(
                    code::TOO_LARGE,
                    format!(
                        "without a `band`, the profile {shown} gives orders 1 … {top} (down to λ = {} m), more than the {limit} a realisation holds",
                        fmt::significant(cell.length / top as f64, 3)
                    ),
                    at,
                    "no `band`: every order the samples resolve".into(),
                    Some(format!(
                        "give `irregularity.profile.band` with `from` at least {} m (the {} m {} over {limit}), for example `band: {{from: 1 m, to: {} m}}`; the samples resolve order {nyq}{}",
                        fmt::significant(cell.length / f64::from(limit), 3),
                        fmt::echo(cell.length),
                        cell.what,
                        fmt::echo(cell.length),
                        match solver {
                            Some(s) => format!(" and the solver admits order {s} at this speed"),
                            None => String::new(),
                        }
                    )),
                );
                return None;
            }
            1..=top as u32
        }
    };
    match profile::windows(&parsed, cell.length, orders) {
        Ok(cases) => {
            let n = cases.len();
            let origin = format!(
                "profile {}, {n} window{} of {} m",
                file.value,
                if n == 1 { "" } else { "s" },
                fmt::echo(cell.length)
            );
            Some(Section::random(origin, cases))
        }
        Err(e) => {
            let span_of = |i: usize| {
                let (offset, len) = parsed.spans[i];
                Span {
                    src: id,
                    offset,
                    len,
                }
            };
            let last = parsed.x.len() - 1;
            match &e {
                ProfileError::TooSparse {
                    order,
                    wavelength,
                    needed,
                    gaps,
                    more,
                } => {
                    let widest = gaps.iter().map(|g| g.width).fold(0.0, f64::max);
                    let mut help = if 2.0 * widest <= cell.length {
                        format!(
                            "fill the gap (resample the measurement), cut the profile there, or {} `irregularity.profile.band` at {} m or longer",
                            if given_band { "start" } else { "give" },
                            fmt::significant(2.0 * widest, 3)
                        )
                    } else {
                        format!(
                            "a gap wider than half the {} ({} m) leaves no wavelength resolved: fill the gap (resample the measurement), or cut the profile there",
                            cell.what,
                            fmt::echo(cell.length / 2.0)
                        )
                    };
                    if *more > 0 {
                        help.push_str(&format!(" ({more} more gaps too wide not shown)"));
                    }
                    for g in gaps {
                        let (a, b) = (parsed.x[g.index - 1], parsed.x[g.index]);
                        ctx.problems.push(
                            Problem::error(
                                code::PROFILE_POINTS,
                                format!(
                                    "{shown}: line {}: the samples at x = {} m and {} m are {} m apart; λ = {} m (order {order}) needs them at most {} m apart",
                                    parsed.lines[g.index],
                                    fmt::significant(a, 6),
                                    fmt::significant(b, 6),
                                    fmt::significant(g.width, 3),
                                    fmt::significant(*wavelength, 4),
                                    fmt::significant(*needed, 3)
                                ),
                            )
                            .at(&sources, span_of(g.index), format!(
                                "{} m after line {}",
                                fmt::significant(g.width, 3),
                                parsed.lines[g.index - 1]
                            ))
                            .help(help.clone()),
                        );
                    }
                }
                ProfileError::LevelTooLarge { windows, more } => {
                    for (n, w) in windows.iter().enumerate() {
                        let from = parsed.x[0] + w.window as f64 * cell.length;
                        let mut help = format!(
                            "a longitudinal level deviates by millimetres, and the model accepts at most {} m (docs/input-reference.md, Irregularity): check the level column's unit (`{zn} [mm]` for millimetres) and the values near this line",
                            fmt::echo(MAX_AMPLITUDE_M)
                        );
                        if *more > 0 && n + 1 == windows.len() {
                            help.push_str(&format!(" ({more} more windows not shown)"));
                        }
                        ctx.problems.push(
                            Problem::error(
                                code::AMPLITUDE,
                                if w.level.is_finite() {
                                    format!(
                                        "{shown}: line {}: the level deviates by {} m in window {} (x = {} m … {} m), more than {} m",
                                        parsed.lines[w.sample],
                                        fmt::significant(w.level, 3),
                                        w.window + 1,
                                        fmt::significant(from, 6),
                                        fmt::significant(from + cell.length, 6),
                                        fmt::echo(MAX_AMPLITUDE_M)
                                    )
                                } else {
                                    format!(
                                        "{shown}: line {}: the levels of window {} (x = {} m … {} m) overflow: their interpolation is not finite",
                                        parsed.lines[w.sample],
                                        w.window + 1,
                                        fmt::significant(from, 6),
                                        fmt::significant(from + cell.length, 6)
                                    )
                                },
                            )
                            .at(&sources, span_of(w.sample), "once the window's grade and mean are removed")
                            .help(help),
                        );
                    }
                }
                _ => {
                    let (label, help) = match &e {
                        ProfileError::TooShort { .. } => (
                            format!("the profile ends here, at line {}", parsed.lines[last]),
                            format!(
                                "a profile must cover at least one {} ({} m); each further {} m gives one more realisation",
                                cell.what,
                                fmt::echo(cell.length),
                                fmt::echo(cell.length)
                            ),
                        ),
                        ProfileError::TooManyOrders { limit, .. } => (
                            "the profile ends here".into(),
                            format!(
                                "start `irregularity.profile.band` at {} m or longer",
                                fmt::significant(cell.length / f64::from(*limit), 3)
                            ),
                        ),
                        _ => (
                            "the profile ends here".into(),
                            "cut the file to the stretch of track to check".into(),
                        ),
                    };
                    let kind = match e {
                        ProfileError::TooManyOrders { .. } => code::TOO_LARGE,
                        _ => code::PROFILE_POINTS,
                    };
                    ctx.problems.push(
                        Problem::error(kind, format!("{shown}: {}", message(&e)))
                            .at(&sources, span_of(last), label)
                            .help(help),
                    );
                }
            }
            None
        }
    }
}

fn message(e: &ProfileError) -> String {
    match e {
        ProfileError::TooShort { length, cell } => format!(
            "the profile covers {} m, less than one cell of {} m",
            fmt::echo(*length),
            fmt::echo(*cell)
        ),
        ProfileError::TooManyWindows { windows } => format!(
            "the profile gives {windows} cell windows, more than {}",
            profile::MAX_WINDOWS
        ),
        ProfileError::TooManyOrders { order, limit } => {
            format!("order {order} asked for; a profile window gives at most order {limit}")
        }
        e => e.to_string(),
    }
}
