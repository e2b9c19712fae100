//! Design files: YAML → raw types with spans → validated [`Design`].
//!
//! [`load_design`] reads a design file, merges it over the preset it `extends:` (key by key;
//! see [`preset`]), deserializes it into the raw types of [`raw`] and validates it. Every
//! problem of the file is collected and returned together in [`InvalidDesign`], each one a
//! miette diagnostic that points at the offending value in the file it came from (the user's
//! file, or the preset's for inherited values). Warnings (for example a snapped irregularity
//! wavelength) come back with the design in [`LoadedDesign`].
//!
//! This module reads files; it does not print (see `crate::cli`) and has no defaults policy
//! beyond the documented defaults of `docs/input-reference.md`.

pub mod cases;
pub mod code;
mod irregularity;
pub mod preset;
pub mod raw;
pub mod read;
mod validate;
pub mod vehicle;

use std::fmt;
use std::path::Path;

use miette::{Diagnostic, Severity};

use crate::diag::{Problem, SourceMap, Span, SrcId};
use crate::model::Design;
use crate::yaml::{self, Node, NodeKind};

pub use code::CODES;
pub use read::{InputKind, ReadError, read_input};
pub use validate::GEOMETRY_TOLERANCE;
pub use validate::{ValueProblem, check_value, check_value_as, speed_order};

use preset::{Preset, PresetKind};
use raw::{RawDesign, RawTrainPreset};
use validate::Ctx;
pub(crate) use validate::text;

/// Groups of keys of which a design sets only one; when a design sets one, the preset's
/// alternatives are dropped before merging (`(mapping path, keys)`).
const EXCLUSIVE: &[(&str, &[&str])] = &[
    ("", &["girder", "ground", "cell-length"]),
    ("train", &["preset", "wheels", "consist"]),
    (
        "irregularity",
        &["sine", "harmonics", "spectrum", "profile"],
    ),
];

/// Keys of a preset that a design extending it does not inherit.
const NOT_INHERITED: &[&str] = &["extends", "name", "description"];

/// A design that passed validation, with its warnings.
#[derive(Debug, Clone)]
pub struct LoadedDesign {
    /// The validated design.
    pub design: Design,
    /// Warnings (each a miette diagnostic pointing into its file).
    pub warnings: Vec<Problem>,
    /// The files the design was read from (the design file, then any presets).
    pub sources: SourceMap,
}

/// What kind of input file was checked by [`check_file`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// A design file.
    Design,
    /// A train preset file (`train-preset:` at the top).
    TrainPreset,
}

/// An input file that passed validation, with its warnings.
#[derive(Debug, Clone)]
pub struct Checked {
    /// What the file is.
    pub kind: FileKind,
    /// Warnings.
    pub warnings: Vec<Problem>,
}

/// A design file with at least one error: every problem found in it (errors and warnings),
/// rendered as one diagnostic whose related diagnostics are the problems.
#[derive(Debug, Clone)]
pub struct InvalidDesign {
    /// The file as the user named it.
    pub path: String,
    /// Every problem, in file order (the design file first, then presets).
    pub problems: Vec<Problem>,
}

impl InvalidDesign {
    /// Number of errors (not warnings).
    pub fn error_count(&self) -> usize {
        self.problems.iter().filter(|p| p.is_error()).count()
    }
}

impl fmt::Display for InvalidDesign {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {}",
            crate::fmt::escape::path(&self.path),
            crate::diag::summary(&self.problems)
        )
    }
}

impl std::error::Error for InvalidDesign {}

impl Diagnostic for InvalidDesign {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(code::INVALID.id))
    }
    fn severity(&self) -> Option<Severity> {
        Some(Severity::Error)
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn Diagnostic> + 'a>> {
        Some(Box::new(self.problems.iter().map(|p| p as &dyn Diagnostic)))
    }
}

fn read(path: &Path) -> Result<String, InvalidDesign> {
    let shown = crate::fmt::escape::path(path);
    read_input(path, InputKind::Design).map_err(|e| InvalidDesign {
        problems: vec![e.problem(
            code::IO,
            &shown,
            InputKind::Design,
            "check the path; design files are YAML (see `trackcheck init --help`)",
        )],
        path: shown,
    })
}

/// Reads and validates the design file at `path`. Diagnostics name the file as `path` is
/// written (pass a relative path for relative names).
pub fn load_design(path: &Path) -> Result<LoadedDesign, InvalidDesign> {
    let text = read(path)?;
    load_design_str(&path.display().to_string(), &text)
}

/// Validates a design given as text; `name` is the file name shown in diagnostics, and its
/// stem is the design's name when the file has no `name:`.
pub fn load_design_str(name: &str, src: &str) -> Result<LoadedDesign, InvalidDesign> {
    let mut sources = SourceMap::new();
    let id = sources.add(name, src);
    let fail = |problems: Vec<Problem>| InvalidDesign {
        path: name.to_string(),
        problems: sorted(problems),
    };
    let tree = yaml::parse_tree(&sources, id).map_err(|p| fail(vec![p]))?;
    if tree.get("train-preset").is_some() {
        let (k, _) = tree.entry("train-preset").expect("checked");
        return Err(fail(vec![
            Problem::error(
                code::NOT_A_DESIGN,
                "this is a train preset file, not a design",
            )
            .at(&sources, k.span, "train presets start with `train-preset:`")
            .help("use it from a design as `train: { preset: NAME }`; `trackcheck validate` checks it as a preset"),
        ]));
    }
    let (design, problems, sources) = design_from_tree(sources, id, tree, name);
    match design {
        Some(design) if !problems.iter().any(Problem::is_error) => Ok(LoadedDesign {
            design,
            warnings: sorted(problems),
            sources,
        }),
        _ => Err(fail(problems)),
    }
}

/// Validates any input file: a design, or a train preset (a file starting with
/// `train-preset:`).
pub fn check_file(path: &Path) -> Result<Checked, InvalidDesign> {
    let text = read(path)?;
    check_str(&path.display().to_string(), &text)
}

/// [`check_file`] on text.
pub fn check_str(name: &str, src: &str) -> Result<Checked, InvalidDesign> {
    let mut sources = SourceMap::new();
    let id = sources.add(name, src);
    let fail = |problems: Vec<Problem>| InvalidDesign {
        path: name.to_string(),
        problems: sorted(problems),
    };
    let tree = yaml::parse_tree(&sources, id).map_err(|p| fail(vec![p]))?;
    if tree.get("train-preset").is_some() {
        let (wheels, problems) = train_preset_from_tree(&sources, id, tree);
        return match wheels {
            Some(_) if !problems.iter().any(Problem::is_error) => Ok(Checked {
                kind: FileKind::TrainPreset,
                warnings: sorted(problems),
            }),
            _ => Err(fail(problems)),
        };
    }
    load_design_str(name, src).map(|l| Checked {
        kind: FileKind::Design,
        warnings: l.warnings,
    })
}

fn sorted(mut problems: Vec<Problem>) -> Vec<Problem> {
    problems.sort_by_key(|p| (p.src.unwrap_or(0), p.offset));
    problems
}

fn top(src: SrcId) -> Span {
    Span {
        src,
        offset: 0,
        len: 0,
    }
}

/// Merges `tree` over the preset it extends (recursively); problems with `extends:` itself
/// are errors at its value.
#[allow(clippy::result_large_err)] // the problem is the diagnostic the caller reports
fn resolve_extends(
    sources: &mut SourceMap,
    tree: Node,
    chain: &mut Vec<&'static str>,
) -> Result<Node, Problem> {
    let Some((_, value)) = tree.entry("extends") else {
        return Ok(tree);
    };
    let NodeKind::Str(name) = &value.kind else {
        // A type error, reported by the structural pass.
        return Ok(tree);
    };
    let design_names = preset::names(PresetKind::Design);
    let Some(found) = preset::find(name) else {
        let mut help = match crate::diag::suggest(name, design_names.iter().copied()) {
            Some(s) => format!("did you mean `{s}`? "),
            None => String::new(),
        };
        help.push_str(&format!(
            "design presets: {} (`trackcheck presets` describes them)",
            design_names.join(", ")
        ));
        return Err(
            Problem::error(code::UNKNOWN_PRESET, format!("unknown preset `{name}`"))
                .at(sources, value.span, "no design preset of this name")
                .help(help),
        );
    };
    if found.kind == PresetKind::Train {
        return Err(Problem::error(
            code::UNKNOWN_PRESET,
            format!("`{name}` is a train preset, not a design preset"),
        )
        .at(sources, value.span, "a train preset")
        .help(format!(
            "use it as `train: {{ preset: {name} }}`; design presets: {}",
            design_names.join(", ")
        )));
    }
    if chain.contains(&found.name) {
        return Err(Problem::error(
            code::EXTENDS_CYCLE,
            format!(
                "presets extend each other in a cycle: {} → {name}",
                chain.join(" → ")
            ),
        )
        .at(sources, value.span, "cycle"));
    }
    chain.push(found.name);
    let pid = sources.add(found.path, found.text);
    let mut base = yaml::parse_tree(sources, pid)?;
    base = resolve_extends(sources, base, chain)?;
    for k in NOT_INHERITED {
        base.remove(k);
    }
    Ok(tree.merge_from(base, EXCLUSIVE))
}

fn design_from_tree(
    mut sources: SourceMap,
    id: SrcId,
    tree: Node,
    name: &str,
) -> (Option<Design>, Vec<Problem>, SourceMap) {
    let mut problems = Vec::new();
    let merged = match resolve_extends(&mut sources, tree.clone(), &mut Vec::new()) {
        Ok(m) => Some(m),
        Err(p) => {
            problems.push(p);
            None
        }
    };
    let extends_ok = merged.is_some();
    let r = yaml::from_tree::<RawDesign>(merged.unwrap_or(tree), &sources);
    problems.extend(r.problems);
    let (Some(raw), true) = (r.value, extends_ok) else {
        return (None, problems, sources);
    };
    let design_name = raw
        .name
        .as_ref()
        .map(|n| n.value.clone())
        .unwrap_or_else(|| {
            Path::new(name)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| name.to_string())
        });
    let mut ctx = Ctx {
        sources: &sources,
        problems,
        removed: &r.removed,
        top: top(id),
    };
    if raw.name.is_none() {
        text::file_name(&mut ctx, &design_name, name, "design");
    }
    let design = validate::design(&mut ctx, &raw, design_name);
    let problems = ctx.problems;
    (design, problems, sources)
}

fn train_preset_from_tree(
    sources: &SourceMap,
    id: SrcId,
    tree: Node,
) -> (Option<validate::Layout>, Vec<Problem>) {
    let r = yaml::from_tree::<RawTrainPreset>(tree, sources);
    let Some(raw) = r.value else {
        return (None, r.problems);
    };
    let mut ctx = Ctx {
        sources,
        problems: r.problems,
        removed: &r.removed,
        top: top(id),
    };
    let vehicle = match &raw.vehicle {
        None => Ok(None),
        Some(v) => vehicle::spec(&mut ctx, v, "vehicle").map(Some).ok_or(()),
    };
    let layout = match (&raw.wheels, &raw.consist) {
        (Some(w), None) => {
            validate::wheel_list(&mut ctx, &w.value, w.span, "wheels").map(|w| validate::Layout {
                wheels: Some(w),
                pattern: None,
                preset_vehicle: None,
            })
        }
        (None, Some(c)) => validate::consist(&mut ctx, c, "consist").map(|p| validate::Layout {
            wheels: None,
            pattern: Some(p),
            preset_vehicle: None,
        }),
        (Some(w), Some(_)) => {
            ctx.problems.push(
                Problem::error(code::CONFLICT, "give the wheels one way")
                    .at(sources, w.key_or_value(), "both `wheels` and `consist`")
                    .help("keep `wheels: [...]` or `consist: {...}`"),
            );
            None
        }
        (None, None) => {
            ctx.problems.push(
                Problem::error(code::MISSING, "the train preset has no wheels")
                    .at(sources, top(id), "no `wheels` or `consist`")
                    .help("add `consist:` (cars, car-length, bogie-spacing, wheelbase, axle-load) or `wheels:`"),
            );
            None
        }
    };
    let (Some(mut layout), Ok(vehicle)) = (layout, vehicle) else {
        return (None, ctx.problems);
    };
    // The preset alone must be complete: an unsprung pattern needs its axle load, and a
    // vehicle needs a pattern.
    match (&vehicle, &layout.pattern) {
        (None, Some(p)) if p.axle_load.is_none() => {
            let (path, at) = (format!("{}.axle-load", p.path), p.at);
            ctx.missing(
                &path,
                at,
                "a force, for example `200 kN` (or add a `vehicle:`)",
            );
            return (None, ctx.problems);
        }
        (Some(v), None) => {
            ctx.problems.push(
                Problem::error(
                    code::VEHICLE,
                    "a sprung vehicle needs its wheels as a car pattern",
                )
                .at(sources, v.at, "the vehicle's cars")
                .help("give the wheels as `consist:` (four wheels per car)"),
            );
            return (None, ctx.problems);
        }
        _ => {}
    }
    layout.preset_vehicle = vehicle;
    (Some(layout), ctx.problems)
}

/// The wheels of a built-in train preset (`None` if the shipped file were invalid, which the
/// test suite rules out).
pub(crate) fn load_train_preset(p: &Preset) -> Option<validate::Layout> {
    let mut sources = SourceMap::new();
    let id = sources.add(p.path, p.text);
    let tree = yaml::parse_tree(&sources, id).ok()?;
    let (wheels, problems) = train_preset_from_tree(&sources, id, tree);
    if problems.iter().any(Problem::is_error) {
        return None;
    }
    wheels
}
