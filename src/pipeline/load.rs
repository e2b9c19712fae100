//! Reading the input files of a run: designs and rule files, every problem collected.

use std::path::{Path, PathBuf};

use super::plan::PlannedDesign;
use super::{PipelineError, code};
use crate::diag::{Problem, Span, SrcId};
use crate::input::{InputKind, InvalidDesign, LoadedDesign, ReadError, read_input};
use crate::rules::{RuleSet, spec};

/// Designs that passed validation, in the order given, with their warnings.
#[derive(Debug, Clone)]
pub struct Loaded {
    /// The designs, each with the file it came from.
    pub designs: Vec<PlannedDesign>,
    /// Warnings of every file, in file order (each a diagnostic pointing into its file).
    pub warnings: Vec<Problem>,
}

impl Loaded {
    /// The designs without their files.
    pub fn into_designs(self) -> Vec<crate::model::Design> {
        self.designs.into_iter().map(|d| d.design).collect()
    }
}

/// Reads and validates every design file. Every file is read, so one call reports the
/// problems of all of them.
///
/// # Errors
/// [`PipelineError::InvalidDesigns`] with each file that has an error (or cannot be read).
pub fn load_designs<P: AsRef<Path>>(paths: &[P]) -> Result<Loaded, PipelineError> {
    let mut loaded = Vec::new();
    let mut warnings = Vec::new();
    let mut invalid = Vec::new();
    for p in paths {
        let p = p.as_ref();
        match crate::input::load_design(p) {
            Ok(l) => {
                warnings.extend(l.warnings.iter().cloned());
                loaded.push((p.display().to_string(), l));
            }
            Err(e) => invalid.push(e),
        }
    }
    invalid.extend(duplicate_names(&loaded));
    if invalid.is_empty() {
        let designs = loaded
            .into_iter()
            .map(|(file, l)| PlannedDesign {
                file,
                design: l.design,
            })
            .collect();
        Ok(Loaded { designs, warnings })
    } else {
        Err(PipelineError::InvalidDesigns {
            files: invalid,
            warnings,
        })
    }
}

/// Designs of a run must have different names (reports, rankings, figures and annex files are
/// keyed by them): each design that repeats an earlier one's name is an error naming both
/// files and pointing at its `name:` (when the name is written; otherwise it is the file's
/// stem).
fn duplicate_names(loaded: &[(String, LoadedDesign)]) -> Vec<InvalidDesign> {
    let mut out = Vec::new();
    for (i, (file, l)) in loaded.iter().enumerate() {
        let name = &l.design.name;
        let Some((first, _)) = loaded[..i].iter().find(|(_, o)| &o.design.name == name) else {
            continue;
        };
        let mut p = Problem::error(
            code::DUPLICATE_NAME,
            format!("design `{name}` of {file} has the same name as the design of {first}"),
        )
        .help(
            "give each design of a run its own `name:` (reports, rankings, figures and annex \
             files are keyed by it)",
        );
        p = match name_span(l) {
            Some(span) => p.at(&l.sources, span, format!("also the name in {first}")),
            None => p.help(format!(
                "neither file sets `name:`, so both take the file name `{name}`; add `name:` to \
                 one of them"
            )),
        };
        out.push(InvalidDesign {
            path: file.clone(),
            problems: vec![p],
        });
    }
    out
}

/// Where the design file writes its `name:` (the first source of a loaded design is its file).
fn name_span(l: &LoadedDesign) -> Option<Span> {
    let file: SrcId = 0;
    let tree = crate::yaml::parse_tree(&l.sources, file).ok()?;
    tree.entry("name").map(|(_, v)| v.span)
}

/// Reads and validates rule files, in order; no files: the built-in rules.
///
/// # Errors
/// [`PipelineError::ReadRules`] for the first file that cannot be read,
/// [`PipelineError::InvalidRules`] with every problem of the files.
pub fn load_rules(paths: &[PathBuf]) -> Result<RuleSet, PipelineError> {
    if paths.is_empty() {
        return Ok(spec::default_rules());
    }
    let mut files = Vec::new();
    for p in paths {
        let shown = crate::fmt::escape::path(p);
        let kind = InputKind::Rules;
        let text = read_input(p, kind).map_err(|e| match e {
            ReadError::Io(e) => PipelineError::ReadRules {
                path: shown.clone(),
                reason: e.to_string(),
            },
            e => PipelineError::InvalidRules(crate::diag::Problems {
                name: shown.clone(),
                problems: vec![e.problem(
                    crate::input::code::IO,
                    &shown,
                    kind,
                    "check the path; rule files are YAML (docs/rule-reference.md)",
                )],
            }),
        })?;
        // A rule file's name is only shown (in diagnostics, reports and rule listings).
        files.push((crate::fmt::escape::path(p), text));
    }
    spec::load(&files).map_err(PipelineError::InvalidRules)
}

/// Reads and validates a load-case file for these designs (each irregularity case on each
/// design's cell).
///
/// # Errors
/// [`PipelineError::InvalidCases`] with every problem of the file.
pub fn load_cases(
    path: &Path,
    designs: &[crate::model::Design],
) -> Result<crate::input::cases::LoadedCases, PipelineError> {
    crate::input::cases::load_cases(path, designs)
        .map_err(|e| PipelineError::InvalidCases(Box::new(e)))
}

/// The line (from 1) of the dotted `key` (`support.stiffness`) in the YAML file `path`: of the
/// key itself where the file sets it, else of its `extends:` (the value comes from the
/// preset), else `None` (also when the file cannot be read or parsed).
pub fn line_of(path: &str, key: &str) -> Option<usize> {
    let text = read_input(Path::new(path), InputKind::Design).ok()?;
    let mut sources = crate::diag::SourceMap::new();
    let src = sources.add(path, &text);
    let root = crate::yaml::parse_tree(&sources, src).ok()?;
    let line = |offset: usize| text[..offset.min(text.len())].matches('\n').count() + 1;
    let mut node = &root;
    let mut found = None;
    for part in key.split('.') {
        match node.entry(part) {
            Some((k, v)) => {
                found = Some(k.span.offset);
                node = v;
            }
            None => {
                found = None;
                break;
            }
        }
    }
    found
        .or_else(|| root.entry("extends").map(|(k, _)| k.span.offset))
        .map(line)
}
