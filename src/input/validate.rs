//! From [`RawDesign`] to [`Design`]: required fields, value ranges and geometry, with every
//! problem collected (never stopping at the first) and pointed at the value in its file.
//!
//! One validator per design section, each taking its raw section and the context ([`Ctx`])
//! and returning its validated piece (`None` when it has an error, which is then in the
//! context): [`track`] (rail, fastener, slab, support), [`girder`] (girder and bearings, or
//! rigid ground: the cell), [`geometry`] (the cross-section checks of the cell), [`train`],
//! the irregularity (`super::irregularity`: sine, harmonics, spectrum or profile, and the
//! solver cut-off it must stay below), and [`settings`] (damping, observe, solver).
//! [`design`] runs them in file order and assembles the [`Design`].

mod ctx;
mod geometry;
mod girder;
mod ranges;
mod settings;
pub(crate) mod text;
mod track;
mod train;

use crate::diag::{Problem, Span};
use crate::model::{Design, TrackKind, Train};
use crate::yaml::Spanned;

use super::irregularity;
use super::raw::*;

pub(crate) use ctx::{Ctx, Range};
pub use ctx::{ValueProblem, check_value, check_value_as, speed_order};
pub(crate) use train::{Layout, consist, wheel_list};

/// Relative tolerance of the geometric checks (tiling, slab in its bay, supports on their
/// slab). Presets write exact rationals such as 34.8/7 to 8 significant digits.
pub const GEOMETRY_TOLERANCE: f64 = 1e-6;

/// Most fasteners per cell a design may have (a bound on the solver's problem size).
pub const MAX_FASTENERS_PER_CELL: usize = 10_000;

/// Most wheels a train may have.
pub const MAX_WHEELS: usize = 400;

/// The periodic cell: its length and where that came from, for messages.
pub(crate) struct Cell {
    pub(super) length: f64,
    span: Span,
    path: &'static str,
    pub(super) what: &'static str,
}

/// Where a quantity is written, or `fallback` when it is not.
fn quantity_span<D>(q: &Q<D>, fallback: Span) -> Span {
    q.as_ref().map(|s| s.span).unwrap_or(fallback)
}

/// Validates a design; every problem goes to `ctx`. Returns the design when there were no
/// errors. The sections are checked in file order (problems at the same place keep it).
pub(crate) fn design(ctx: &mut Ctx, raw: &RawDesign, name: String) -> Option<Design> {
    text::texts(ctx, raw);
    let kind = kind(ctx, &raw.kind);
    let rail = track::rail(ctx, &raw.rail);
    let fastener = track::fastener(ctx, &raw.fastener);
    let slab = track::slab(ctx, raw, kind);
    let support = track::support(ctx, &raw.support, kind);
    let (girder, cell) = girder::structure(ctx, raw);
    if let (Some(kind), Some(f), Some(fr), Some(cell)) = (kind, &fastener, &raw.fastener, &cell) {
        let layout = geometry::Layout {
            kind,
            fastener: (f, &fr.value),
            slab: slab.as_ref().zip(raw.slab.as_ref().map(|s| &s.value)),
            support: support.as_ref().zip(raw.support.as_ref().map(|s| &s.value)),
            cell,
        };
        geometry::check(ctx, &layout);
    }
    let train = train::train(ctx, &raw.train);
    let irregularity = irregularity::section(ctx, raw, cell.as_ref(), train.as_ref());
    let damping = settings::damping(ctx, &raw.damping);
    let observe = settings::observe(ctx, &raw.observe, cell.as_ref());
    let solver = settings::solver(ctx, &raw.solver);
    if let (Some(irr), Some(t), Some(s), Some(cell)) = (&irregularity, &train, &solver, &cell) {
        irregularity::above_cutoff(ctx, raw, (&irr.irregularity, t, s), cell);
    }

    if ctx.problems.iter().any(Problem::is_error) {
        return None;
    }
    let irregularity = irregularity?;
    Some(Design {
        name,
        description: raw.description.as_ref().map(|d| d.value.clone()),
        kind: kind?,
        span: cell?.length,
        rail: rail?,
        fastener: fastener?,
        slab,
        support,
        girder,
        train: train?,
        irregularity: irregularity.irregularity,
        realisations: irregularity.realisations,
        damping: damping?,
        observe: observe?,
        solver: solver?,
    })
}

/// `kind:` (required).
fn kind(ctx: &mut Ctx, raw: &S<Kind>) -> Option<TrackKind> {
    let top = ctx.top;
    let k = ctx.req(
        raw,
        "kind",
        top,
        "one of `direct-fixation`, `floating-slab`, `sleeper`",
    )?;
    Some(match k.value {
        Kind::DirectFixation => TrackKind::DirectFixation,
        Kind::FloatingSlab => TrackKind::FloatingSlab,
        Kind::Sleeper => TrackKind::Sleeper,
    })
}

/// A load-case file's irregularity case on one design's cell: the `irregularity:` section
/// validated exactly as a design's ([`irregularity`]), on the design's cell and with the
/// design's `solver.max-frequency` (`crate::input::cases`). Problems about the cell point at
/// the case.
pub(crate) fn irregularity_on_cell(
    ctx: &mut Ctx,
    irr: &Spanned<RawIrregularity>,
    design: &Design,
    speed: Option<f64>,
) -> Option<irregularity::Section> {
    let at = irr.key_or_value();
    let cell = Cell {
        length: design.span,
        span: at,
        path: "the design's span",
        what: "span",
    };
    let solver = Spanned {
        value: RawSolver {
            ring_spans: None,
            max_frequency: Some(Spanned {
                value: crate::units::Quantity::new(design.solver.max_frequency),
                span: at,
                key: None,
            }),
            passing_harmonics: None,
            wavenumber_factor: None,
            beam_subdivision: None,
            tolerance: None,
            max_iterations: None,
        },
        span: at,
        key: None,
    };
    irregularity::forms(ctx, irr, &cell, speed, Some(&solver))
}

/// A design's `train:` section (`crate::input::cases` reads a load-case file's train with it).
pub(crate) fn train_section(ctx: &mut Ctx, raw: &Option<Spanned<RawTrain>>) -> Option<Train> {
    train::train(ctx, raw)
}
