//! Load-case files (`schema: trackcheck-cases/1`): the speeds, the irregularity cases and
//! optionally the train that every design of a `check` or `compare --cases FILE` is solved
//! under.
//!
//! ```yaml
//! schema: trackcheck-cases/1
//! name: metro-120
//! speeds: {from: 40 km/h, to: 144 km/h, step: 8 km/h}   # or a list: [80 km/h, 120 km/h]
//! train: {preset: metro-a-4car, wheel-mass: 1350 kg, contact-stiffness: 2.8e9 N/m}
//! cases:
//!   - name: paper-sine
//!     irregularity:
//!       sine: {amplitude: 50 um, wavelength: 0.55238095 m}
//! ```
//!
//! Each case's `irregularity:` is read by the very function that reads a design's
//! `irregularity:` section, once per design on that design's cell (wavelengths are whole
//! fractions of each design's span), so every form a design accepts is accepted here, with the
//! same diagnostics. A problem that only some designs have names the design. The train, when
//! given, is a design's `train:` section without `speed` (the speeds come from `speeds:`).
//! Every problem of the file is collected; the file is valid only when it has none.

use std::fmt;
use std::path::Path;

use miette::{Diagnostic, Severity};
use serde::de::{self, MapAccess, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};

use super::raw::{Q, RawIrregularity, RawTrain, S};
use super::validate::text::{self, Text};
use super::validate::{self, Ctx};
use crate::diag::{Problem, SourceMap, Span};
use crate::fmt as tfmt;
use crate::model::{Design, Irregularity, Realisations, Train};
use crate::units::Quantity;
use crate::units::dim;
use crate::yaml::{self, Spanned};

/// The diagnostic codes of load-case files (documented in docs/input-reference.md,
/// "Load-case files"). Structural problems have the codes of [`crate::yaml::code`]; problems of
/// an irregularity case or of the train have the codes of a design's sections
/// ([`super::code`]).
pub mod code {
    crate::diag::codes! {
        CASES_INVALID = "trackcheck::input::cases_invalid",
            "the summary of a load-case file with at least one error (the problems follow it)";
        CASES_IO = "trackcheck::input::cases_io", "the load-case file cannot be read";
        CASES_SCHEMA = "trackcheck::input::cases_schema",
            "`schema:` is missing or is not `trackcheck-cases/1`";
        CASES_SPEEDS = "trackcheck::input::cases_speeds",
            "`speeds:` is empty, not increasing, a range whose step does not reach `to`, or more than 200 speeds";
        CASES_NAME = "trackcheck::input::cases_name",
            "a load case without a name, or two cases with the same name";
        CASES_TRAIN_SPEED = "trackcheck::input::cases_train_speed",
            "the train of a load-case file gives a `speed` (the speeds come from `speeds:`)";
    }
}
pub use code::CODES;

/// The schema line a load-case file starts with.
pub const SCHEMA: &str = "trackcheck-cases/1";

/// Most speeds a load-case file may name (a bound on the number of solves).
pub const MAX_SPEEDS: usize = 200;

/// Most irregularity cases a load-case file may name.
pub const MAX_CASES: usize = 50;

/// Most harmonics (orders × realisations, over every case and design) a load-case file may
/// realise: about 96 MB, checked before any is generated.
pub const MAX_FILE_HARMONICS: u64 = 4 * super::irregularity::MAX_REALISED_HARMONICS;

/// Relative tolerance with which a speed range's step must reach `to`.
const STEP_TOLERANCE: f64 = 1e-6;

// ---------------------------------------------------------------------------------------------
// Raw types.

/// `speeds:` as written: a list, or a range.
#[derive(Debug, Clone, schemars::JsonSchema)]
#[schemars(untagged)]
pub enum RawSpeeds {
    /// `[40 km/h, 80 km/h]`.
    List(Vec<Spanned<Quantity<dim::Speed>>>),
    /// `{from, to, step}`.
    Range(RawRange),
}

/// `speeds: {from, to, step}`.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawRange {
    /// First speed.
    pub from: Q<dim::Speed>,
    /// Last speed.
    pub to: Q<dim::Speed>,
    /// Step.
    pub step: Q<dim::Speed>,
}

impl<'de> Deserialize<'de> for RawSpeeds {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawSpeeds;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a list of speeds or `{from, to, step}`")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, seq: A) -> Result<RawSpeeds, A::Error> {
                Vec::deserialize(de::value::SeqAccessDeserializer::new(seq)).map(RawSpeeds::List)
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawSpeeds, A::Error> {
                RawRange::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(RawSpeeds::Range)
            }
        }
        d.deserialize_any(V)
    }
}

/// One irregularity case.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawCase {
    /// Its name in reports.
    pub name: S<String>,
    /// A design's `irregularity:` section.
    pub irregularity: S<RawIrregularity>,
}

/// The JSON Schema of load-case files (`schemas/cases.schema.json`, `trackcheck schema cases`).
pub fn json_schema() -> serde_json::Value {
    crate::yaml::json_schema::<RawCases>("cases.schema.json", "trackcheck load-case file")
}

/// A load-case file as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawCases {
    /// `trackcheck-cases/1`.
    pub schema: S<String>,
    /// Name in reports (default: the file stem).
    pub name: S<String>,
    /// Free text.
    pub description: S<String>,
    /// The speeds.
    pub speeds: S<RawSpeeds>,
    /// The train (default: each design's own).
    pub train: S<RawTrain>,
    /// The irregularity cases.
    pub cases: S<Vec<Spanned<RawCase>>>,
}

// ---------------------------------------------------------------------------------------------
// Validated types.

/// One irregularity case, validated on the cell of every design of the run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IrregularityCase {
    /// Its name.
    pub name: String,
    /// The irregularity on each design's cell, in the order of the designs given to
    /// [`load_cases`].
    pub per_design: Vec<CaseIrregularity>,
}

/// An irregularity case on one design's cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseIrregularity {
    /// The cell harmonics (for a spectrum or a profile: the first realisation).
    pub irregularity: Irregularity,
    /// Every realisation of a spectrum or a profile; `None` for a sine or harmonics.
    pub realisations: Option<Realisations>,
}

/// A validated load-case file: what every design is solved under, as plain data (part of a
/// `crate::pipeline::Plan`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Cases {
    /// The file as the user named it.
    pub file: String,
    /// Name in reports.
    pub name: String,
    /// Free text.
    pub description: Option<String>,
    /// The speeds, m/s, strictly increasing.
    pub speeds: Vec<f64>,
    /// The train replacing each design's (its `speed` is each speed in turn), or `None`: each
    /// design's own.
    pub train: Option<Train>,
    /// The irregularity cases, in file order.
    pub irregularities: Vec<IrregularityCase>,
}

impl Cases {
    /// Load cases per design: speeds × irregularity cases.
    pub fn count(&self) -> usize {
        self.speeds.len() * self.irregularities.len()
    }

    /// `design` under load case `k` (`k = speed index · cases + irregularity index`) when it is
    /// design `d` of the designs the file was validated for.
    pub fn apply(&self, design: &Design, d: usize, k: usize) -> Design {
        let n = self.irregularities.len();
        let (s, c) = (k / n, k % n);
        // Not `design.clone()`: its own realisations are replaced, so they are not copied.
        let none = crate::model::Load::of_cases(&Irregularity::default(), &[]);
        let mut out = crate::model::skeleton(design, &none);
        if let Some(t) = &self.train {
            out.train = t.clone();
        }
        out.train.speed = self.speeds[s];
        let case = &self.irregularities[c].per_design[d];
        out.irregularity = case.irregularity.clone();
        out.realisations = case.realisations.clone();
        out
    }

    /// The counts of the irregularity cases of load case `k` on design `d`, for the cost
    /// model (without copying them).
    pub fn load(&self, d: usize, k: usize) -> crate::model::Load {
        let case = &self.irregularities[k % self.irregularities.len()].per_design[d];
        match &case.realisations {
            Some(r) => crate::model::Load::of_cases(&case.irregularity, &r.cases),
            None => crate::model::Load::of_cases(
                &case.irregularity,
                std::slice::from_ref(&case.irregularity),
            ),
        }
    }

    /// The speed (m/s) and irregularity case name of load case `k`.
    pub fn label(&self, k: usize) -> (f64, &str) {
        let n = self.irregularities.len();
        (self.speeds[k / n], &self.irregularities[k % n].name)
    }
}

/// A load-case file that passed validation, with its warnings.
#[derive(Debug, Clone)]
pub struct LoadedCases {
    /// The load cases.
    pub cases: Cases,
    /// Warnings (each a diagnostic pointing into the file).
    pub warnings: Vec<Problem>,
}

/// A load-case file with at least one error: every problem found in it.
#[derive(Debug, Clone)]
pub struct InvalidCases {
    /// The file as the user named it.
    pub path: String,
    /// Every problem, in file order.
    pub problems: Vec<Problem>,
}

impl InvalidCases {
    /// Number of errors (not warnings).
    pub fn error_count(&self) -> usize {
        self.problems.iter().filter(|p| p.is_error()).count()
    }
}

impl fmt::Display for InvalidCases {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let path = tfmt::escape::path(&self.path);
        write!(f, "{path}: {}", crate::diag::summary(&self.problems))
    }
}

impl std::error::Error for InvalidCases {}

impl Diagnostic for InvalidCases {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(code::CASES_INVALID.id))
    }
    fn severity(&self) -> Option<Severity> {
        Some(Severity::Error)
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn Diagnostic> + 'a>> {
        Some(Box::new(self.problems.iter().map(|p| p as &dyn Diagnostic)))
    }
}

/// Reads and validates the load-case file at `path` for these designs (each irregularity case
/// is validated on each design's cell).
///
/// # Errors
/// [`InvalidCases`] with every problem of the file, or the reason it cannot be read.
pub fn load_cases(path: &Path, designs: &[Design]) -> Result<LoadedCases, InvalidCases> {
    let name = path.display().to_string();
    let kind = crate::input::InputKind::Cases;
    let text = crate::input::read_input(path, kind).map_err(|e| InvalidCases {
        path: name.clone(),
        problems: vec![e.problem(
            code::CASES_IO,
            &tfmt::escape::path(&name),
            kind,
            "check the path; load-case files are YAML starting with \
             `schema: trackcheck-cases/1` (docs/input-reference.md, \"Load-case files\")",
        )],
    })?;
    load_cases_str(&name, &text, designs)
}

/// [`load_cases`] on text; `name` is the file name shown in diagnostics.
///
/// # Errors
/// [`InvalidCases`] with every problem of the file.
pub fn load_cases_str(
    name: &str,
    src: &str,
    designs: &[Design],
) -> Result<LoadedCases, InvalidCases> {
    let mut sources = SourceMap::new();
    let id = sources.add(name, src);
    let fail = |mut problems: Vec<Problem>| {
        problems.sort_by_key(|p| (p.src.unwrap_or(0), p.offset));
        InvalidCases {
            path: name.to_string(),
            problems,
        }
    };
    let tree = yaml::parse_tree(&sources, id).map_err(|p| fail(vec![p]))?;
    if !matches!(tree.kind, yaml::NodeKind::Map(_) | yaml::NodeKind::Null) {
        let what = match tree.kind {
            yaml::NodeKind::Seq(_) => "a list",
            _ => "a single value",
        };
        return Err(fail(vec![
            Problem::error(
                yaml::code::WRONG_TYPE,
                format!("a load-case file is a mapping of keys, not {what}"),
            )
            .at(&sources, tree.span, format!("{what} at the top level"))
            .help(format!(
                "start the file with `schema: {SCHEMA}` and give `speeds:` and `cases:` as keys \
                 (docs/input-reference.md, \"Load-case files\")"
            )),
        ]));
    }
    let r = yaml::from_tree::<RawCases>(tree, &sources);
    let Some(raw) = r.value else {
        return Err(fail(r.problems));
    };
    let mut ctx = Ctx {
        sources: &sources,
        problems: r.problems,
        removed: &r.removed,
        top: Span {
            src: id,
            offset: 0,
            len: 0,
        },
    };
    let cases = validate_cases(&mut ctx, &raw, name, designs);
    let mut problems = ctx.problems;
    problems.sort_by_key(|p| (p.src.unwrap_or(0), p.offset));
    match cases {
        Some(cases) if !problems.iter().any(Problem::is_error) => Ok(LoadedCases {
            cases,
            warnings: problems,
        }),
        _ => Err(fail(problems)),
    }
}

fn validate_cases(ctx: &mut Ctx, raw: &RawCases, file: &str, designs: &[Design]) -> Option<Cases> {
    let schema_ok = schema(ctx, &raw.schema);
    let speeds = speeds(ctx, &raw.speeds);
    let train = match &raw.train {
        None => Some(None),
        Some(t) => train(ctx, t, speeds.as_ref().map(|s| s.0[0])).map(Some),
    };
    let irregularities = cases(ctx, &raw.cases, designs, speeds.as_ref());
    if let (Some((speeds, _)), Some(irr)) = (&speeds, &irregularities) {
        above_cutoff(ctx, raw, designs, speeds, irr);
    }
    let name = raw
        .name
        .as_ref()
        .map(|n| n.value.clone())
        .unwrap_or_else(|| {
            Path::new(file)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| file.to_string())
        });
    let texts_ok = [
        match &raw.name {
            Some(n) => text::check(ctx, n, "name", Text::Line),
            None => text::file_name(ctx, &name, file, "load-case file"),
        },
        raw.description
            .as_ref()
            .is_none_or(|d| text::check(ctx, d, "description", Text::Free)),
    ];
    schema_ok?;
    texts_ok.iter().all(|&ok| ok).then_some(())?;
    Some(Cases {
        file: file.to_string(),
        name,
        description: raw.description.as_ref().map(|d| d.value.clone()),
        speeds: speeds?.0,
        train: train?,
        irregularities: irregularities?,
    })
}

fn schema(ctx: &mut Ctx, s: &S<String>) -> Option<()> {
    let help = format!("start the file with `schema: {SCHEMA}`");
    match s {
        Some(s) if s.value == SCHEMA => Some(()),
        Some(s) => {
            ctx.error(
                code::CASES_SCHEMA,
                format!("unknown schema `{}`", s.value),
                s.span,
                format!("expected `{SCHEMA}`"),
                Some(format!(
                    "{help}; this version of trackcheck reads load-case files of schema {SCHEMA}"
                )),
            );
            None
        }
        None => {
            if !ctx.was_removed("schema") {
                let top = ctx.top;
                ctx.error(
                    code::CASES_SCHEMA,
                    "missing `schema`".into(),
                    top,
                    "a load-case file names its schema".into(),
                    Some(help),
                );
            }
            None
        }
    }
}

/// The speeds, strictly increasing, with the span of `speeds:` (for problems about all of
/// them).
fn speeds(ctx: &mut Ctx, raw: &S<RawSpeeds>) -> Option<(Vec<f64>, Span)> {
    let Some(s) = raw else {
        if !ctx.was_removed("speeds") {
            let top = ctx.top;
            ctx.error(
                super::code::MISSING,
                "missing `speeds`".into(),
                top,
                "a load-case file names its speeds".into(),
                Some(
                    "add `speeds: {from: 40 km/h, to: 144 km/h, step: 8 km/h}` or a list, \
                     `speeds: [80 km/h, 120 km/h]`"
                        .into(),
                ),
            );
        }
        return None;
    };
    let at = s.key_or_value();
    let list = match &s.value {
        RawSpeeds::List(list) => speed_list(ctx, list, s.span)?,
        RawSpeeds::Range(r) => speed_range(ctx, r, at)?,
    };
    if list.len() > MAX_SPEEDS {
        ctx.error(
            code::CASES_SPEEDS,
            format!(
                "{} speeds, more than the {MAX_SPEEDS} a load-case file may name",
                list.len()
            ),
            s.span,
            format!("{} speeds", list.len()),
            Some("use a larger step: every speed is a solve of every design and case".into()),
        );
        return None;
    }
    Some((list, at))
}

fn speed_list(ctx: &mut Ctx, list: &[Spanned<Quantity<dim::Speed>>], at: Span) -> Option<Vec<f64>> {
    // Speeds the structural pass removed (a wrong unit) were reported there.
    let removed = ctx.removed.iter().any(|r| r.starts_with("speeds["));
    if list.is_empty() && removed {
        return None;
    }
    if list.is_empty() {
        ctx.error(
            code::CASES_SPEEDS,
            "no speeds".into(),
            at,
            "an empty list".into(),
            Some("name at least one speed, for example `[80 km/h, 120 km/h]`".into()),
        );
        return None;
    }
    let mut out = Vec::with_capacity(list.len());
    let mut ok = true;
    for (i, q) in list.iter().enumerate() {
        match speed_value(ctx, q, &format!("speeds[{i}]")) {
            Some(c) => {
                if let Some(&prev) = out.last()
                    && let Some(e) = crate::input::speed_order(prev, c)
                {
                    ctx.error(code::CASES_SPEEDS, e.message, q.span, e.label, Some(e.help));
                    ok = false;
                }
                out.push(c);
            }
            None => ok = false,
        }
    }
    (ok && !removed).then_some(out)
}

/// A speed of the file, checked as a design's `train.speed` is (positive, in the hard range,
/// a warning outside the usual range), every problem naming `path`.
fn speed_value(ctx: &mut Ctx, q: &Spanned<Quantity<dim::Speed>>, path: &str) -> Option<f64> {
    let mut ok = true;
    for p in crate::input::check_value_as(path, "train.speed", crate::units::Dim::SPEED, q.value.si)
    {
        ok &= p.warning;
        ctx.report(p, q.span);
    }
    ok.then_some(q.value.si)
}

fn speed_range(ctx: &mut Ctx, r: &RawRange, at: Span) -> Option<Vec<f64>> {
    let what = "a speed, for example `40 km/h`";
    let from = ctx
        .req(&r.from, "speeds.from", at, what)
        .and_then(|q| speed_value(ctx, q, "speeds.from"));
    let to = ctx
        .req(&r.to, "speeds.to", at, what)
        .and_then(|q| speed_value(ctx, q, "speeds.to"));
    let step = ctx
        .req(&r.step, "speeds.step", at, what)
        .and_then(|q| ctx.check_pos(q, "speeds.step"));
    let (from, to, step) = (from?, to?, step?);
    let to_at = r.to.as_ref().map(|q| q.span).unwrap_or(at);
    if to < from {
        ctx.error(
            code::CASES_SPEEDS,
            "the range ends below its start".into(),
            to_at,
            format!("{} < {}", tfmt::speed(to), tfmt::speed(from)),
            Some("give `from` ≤ `to`".into()),
        );
        return None;
    }
    let steps = (to - from) / step;
    if steps > (MAX_SPEEDS * 10) as f64 {
        let step_at = r.step.as_ref().map(|q| q.span).unwrap_or(at);
        ctx.error(
            code::CASES_SPEEDS,
            format!("more than the {MAX_SPEEDS} speeds a load-case file may name"),
            step_at,
            format!("{} steps", tfmt::significant(steps, 3)),
            Some("use a larger step: every speed is a solve of every design and case".into()),
        );
        return None;
    }
    let n = steps.round();
    if (steps - n).abs() > STEP_TOLERANCE * steps.max(1.0) {
        let below = from + n.min(steps.floor()) * step;
        let above = below + step;
        ctx.error(
            code::CASES_SPEEDS,
            "the step does not reach `to`".into(),
            to_at,
            format!(
                "{} to {} is {} steps of {}",
                tfmt::speed(from),
                tfmt::speed(to),
                tfmt::significant(steps, 4),
                tfmt::speed(step)
            ),
            Some(format!(
                "end the range at {} or {}, or choose a step that divides {}",
                tfmt::speed(below),
                tfmt::speed(above),
                tfmt::speed(to - from)
            )),
        );
        return None;
    }
    // Each speed from its index, not by accumulation, so that `to` is exact.
    let n = n as usize;
    Some(
        (0..=n)
            .map(|i| if i == n { to } else { from + i as f64 * step })
            .collect(),
    )
}

/// The train, a design's `train:` section without `speed` (validated with `first` as its speed;
/// each load case sets its own).
fn train(ctx: &mut Ctx, t: &Spanned<RawTrain>, first: Option<f64>) -> Option<Train> {
    let has_speed = t.value.speed.is_some();
    if let Some(sp) = &t.value.speed {
        ctx.error(
            code::CASES_TRAIN_SPEED,
            "the train of a load-case file has no `speed`".into(),
            sp.key.unwrap_or(sp.span),
            "the speeds come from `speeds:`".into(),
            Some("remove `speed:` here and list the speeds under `speeds:`".into()),
        );
    }
    // The rest of the train is validated either way (at the first speed, or at a reference
    // speed when the speeds are invalid), so that every problem of it is reported.
    let mut with_speed = t.clone();
    with_speed.value.speed = Some(Spanned {
        value: Quantity::new(first.unwrap_or(REFERENCE_SPEED)),
        span: t.span,
        key: None,
    });
    let train = validate::train_section(ctx, &Some(with_speed));
    if has_speed || first.is_none() {
        return None;
    }
    train
}

/// The speed a load-case file's train is validated at when `speeds:` is invalid, m/s.
const REFERENCE_SPEED: f64 = 120.0 / 3.6;

/// Every irregularity case, validated on every design's cell (at the highest speed, for the
/// speed-dependent checks).
fn cases(
    ctx: &mut Ctx,
    raw: &S<Vec<Spanned<RawCase>>>,
    designs: &[Design],
    speeds: Option<&(Vec<f64>, Span)>,
) -> Option<Vec<IrregularityCase>> {
    let Some(list) = raw else {
        if !ctx.was_removed("cases") {
            let top = ctx.top;
            ctx.error(
                super::code::MISSING,
                "missing `cases`".into(),
                top,
                "a load-case file names at least one irregularity case".into(),
                Some(
                    "add `cases:` with, for each case, a `name` and an `irregularity:` section \
                     as in a design file"
                        .into(),
                ),
            );
        }
        return None;
    };
    // Cases the structural pass removed (not a mapping, an unknown key) were reported there.
    let removed = ctx.removed.iter().any(|r| r.starts_with("cases["));
    if list.value.is_empty() {
        if !removed {
            ctx.error(
                code::CASES_NAME,
                "no irregularity cases".into(),
                list.key_or_value(),
                "an empty list".into(),
                Some("add `- {name: sine, irregularity: {sine: {amplitude: 50 um, wavelength: 0.552 m}}}`".into()),
            );
        }
        return None;
    }
    if list.value.len() > MAX_CASES {
        ctx.error(
            code::CASES_NAME,
            format!(
                "{} irregularity cases, more than the {MAX_CASES} a load-case file may name",
                list.value.len()
            ),
            list.key_or_value(),
            format!("{} cases", list.value.len()),
            Some(format!(
                "keep at most {MAX_CASES}: every case is solved at every speed on every design; \
                 split the study into several load-case files"
            )),
        );
        return None;
    }
    let top_speed = speeds.map(|s| *s.0.last().expect("at least one speed"));
    let mut out = Vec::new();
    let mut ok = true;
    let mut names: Vec<(String, Span)> = Vec::new();
    // Harmonics realised so far, over every case and design.
    let mut realised = 0u64;
    for (i, case) in list.value.iter().enumerate() {
        let at = case.span;
        let name = ctx.req(
            &case.value.name,
            &format!("cases[{i}].name"),
            at,
            "a name for reports, for example `paper-sine`",
        );
        let name = match name {
            Some(n) if n.value.trim().is_empty() => {
                ctx.error(
                    code::CASES_NAME,
                    "an empty case name".into(),
                    n.span,
                    "empty".into(),
                    Some("name the case as reports should, for example `paper-sine`".into()),
                );
                None
            }
            Some(n) if !text::check(ctx, n, &format!("cases[{i}].name"), Text::Line) => None,
            Some(n) => {
                if let Some((_, first)) = names.iter().find(|(m, _)| *m == n.value) {
                    ctx.error(
                        code::CASES_NAME,
                        format!("two cases named `{}`", n.value),
                        n.span,
                        "a second case of this name".into(),
                        Some(
                            "give every case its own name: reports name the governing case by it"
                                .into(),
                        ),
                    );
                    ctx.also_last(*first, "the first".into());
                    None
                } else {
                    names.push((n.value.clone(), n.span));
                    Some(n.value.clone())
                }
            }
            None => None,
        };
        let irr = ctx.req(
            &case.value.irregularity,
            &format!("cases[{i}].irregularity"),
            at,
            "an `irregularity:` section as in a design file (`sine`, `harmonics`, …)",
        );
        let per_design = irr.and_then(|irr| {
            // The realisations of every case on every design are bounded before any is
            // generated (each section alone by its own validation).
            let planned: Vec<u64> = designs
                .iter()
                .map(|d| super::irregularity::realised_harmonics(&irr.value, d.span))
                .collect();
            let each_fits = planned
                .iter()
                .all(|&h| h <= super::irregularity::MAX_REALISED_HARMONICS);
            let total: u64 = planned.iter().sum();
            if each_fits && realised.saturating_add(total) > MAX_FILE_HARMONICS {
                over_budget(ctx, case, i, (realised, total));
                // Its other problems, on one realisation.
                let mut one = irr.clone();
                if let Some(sp) = one.value.spectrum.as_mut() {
                    sp.value.realisations = None;
                }
                per_design(ctx, &one, i, designs, top_speed);
                return None;
            }
            realised = realised.saturating_add(total);
            per_design(ctx, irr, i, designs, top_speed)
        });
        match (name, per_design) {
            (Some(name), Some(per_design)) => out.push(IrregularityCase { name, per_design }),
            _ => ok = false,
        }
    }
    (ok && !removed).then_some(out)
}

/// Reports case `i` as realising more harmonics than a load-case file may (`(before, its)`:
/// the harmonics of the cases before it and its own, over every design).
fn over_budget(ctx: &mut Ctx, case: &Spanned<RawCase>, i: usize, (before, its): (u64, u64)) {
    let spectrum = case
        .value
        .irregularity
        .as_ref()
        .and_then(|irr| irr.value.spectrum.as_ref());
    let at = spectrum
        .and_then(|sp| sp.value.realisations.as_ref().map(|q| q.span))
        .or(spectrum.map(|sp| sp.key_or_value()))
        .unwrap_or(case.span);
    let name = case
        .value
        .name
        .as_ref()
        .map_or(format!("cases[{i}]"), |n| format!("case `{}`", n.value));
    ctx.error(
        crate::input::code::TOO_LARGE,
        format!(
            "{name} realises {its} harmonics (orders × realisations over the designs), \
             {before} before it: more than the {MAX_FILE_HARMONICS} a load-case file may \
             realise"
        ),
        at,
        format!("{its} harmonics"),
        Some(
            "ask for fewer realisations (the statistics of 20 to 100 are usually stable to a few \
             per cent), narrow the bands, or split the cases over several load-case files"
                .into(),
        ),
    );
}

/// One case's irregularity (case `i`) on each design's cell, by the design files' validation.
/// A problem every design has is reported once; one that only some have names them.
fn per_design(
    ctx: &mut Ctx,
    irr: &Spanned<RawIrregularity>,
    i: usize,
    designs: &[Design],
    speed: Option<f64>,
) -> Option<Vec<CaseIrregularity>> {
    // The section's validation knows its paths from `irregularity`; the structural pass
    // removed them under `cases[i].`.
    let prefix = format!("cases[{i}].");
    let removed: Vec<String> = ctx
        .removed
        .iter()
        .filter_map(|r| r.strip_prefix(&prefix).map(str::to_string))
        .collect();
    let mut results = Vec::with_capacity(designs.len());
    let mut problems: Vec<Vec<Problem>> = Vec::with_capacity(designs.len());
    for d in designs {
        let mut sub = Ctx {
            sources: ctx.sources,
            problems: Vec::new(),
            removed: &removed,
            top: ctx.top,
        };
        let r = validate::irregularity_on_cell(&mut sub, irr, d, speed);
        let failed = sub.problems.iter().any(Problem::is_error);
        results.push(if failed { None } else { r });
        problems.push(sub.problems);
    }
    let key = |p: &Problem| (p.code.clone(), p.offset, p.message.clone());
    let mut reported: Vec<(String, usize, String)> = Vec::new();
    for (d, list) in problems.iter().enumerate() {
        for p in list {
            let k = key(p);
            let everywhere = problems.iter().all(|l| l.iter().any(|q| key(q) == k));
            if everywhere {
                if !reported.contains(&k) {
                    reported.push(k);
                    ctx.problems.push(p.clone());
                }
            } else {
                let mut p = p.clone();
                p.message = format!("design `{}`: {}", designs[d].name, p.message);
                ctx.problems.push(p);
            }
        }
    }
    results
        .into_iter()
        .map(|r| {
            r.map(|s| CaseIrregularity {
                irregularity: s.irregularity,
                realisations: s.realisations,
            })
        })
        .collect()
}

/// The excitation `c·n/L` of every harmonic of every case stays below each design's
/// `solver.max-frequency` at the highest speed.
fn above_cutoff(
    ctx: &mut Ctx,
    raw: &RawCases,
    designs: &[Design],
    speeds: &[f64],
    irr: &[IrregularityCase],
) {
    let top = *speeds.last().expect("at least one speed");
    let spans: Vec<Span> = raw
        .cases
        .as_ref()
        .map(|l| {
            l.value
                .iter()
                .map(|c| {
                    c.value
                        .irregularity
                        .as_ref()
                        .map(|i| i.key_or_value())
                        .unwrap_or(c.span)
                })
                .collect()
        })
        .unwrap_or_default();
    for (c, case) in irr.iter().enumerate() {
        for (d, design) in designs.iter().enumerate() {
            let Some((order, f)) = case.per_design[d]
                .irregularity
                .harmonics
                .iter()
                .map(|h| (h.order, top * h.order as f64 / design.span))
                .find(|&(_, f)| f > design.solver.max_frequency)
            else {
                continue;
            };
            ctx.error(
                super::code::ABOVE_CUTOFF,
                format!(
                    "design `{}`: case `{}` excites {} Hz at {}, above the design's {} Hz cut-off",
                    design.name,
                    case.name,
                    tfmt::echo(f),
                    tfmt::speed(top),
                    tfmt::echo(design.solver.max_frequency)
                ),
                spans.get(c).copied().unwrap_or(ctx.top),
                format!("harmonic of order {order} at c/λ = {} Hz", tfmt::echo(f)),
                Some(format!(
                    "raise `solver.max-frequency` of design `{}` to at least {} Hz, lower the top \
                     speed, or use a longer wavelength",
                    design.name,
                    tfmt::echo((f * 1.5).ceil())
                )),
            );
        }
    }
}
