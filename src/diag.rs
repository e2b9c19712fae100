//! The diagnostics framework: source files ([`SourceMap`]), spans into them ([`Span`]), one
//! problem ([`Problem`], a miette diagnostic with a stable code, labels and a help line), the
//! problems of one file ([`Problems`]), the renderer ([`render`]) and typo suggestions
//! ([`suggest`]).
//!
//! Every layer reports through these types: [`crate::yaml`] for structural problems of a file,
//! [`crate::input`] and [`crate::rules`] for semantic ones, [`crate::cli`] for arguments.

use std::fmt;
use std::sync::Arc;

use miette::{
    Diagnostic, LabeledSpan, MietteError, MietteSpanContents, NamedSource, Severity, SourceCode,
    SourceSpan, SpanContents,
};

/// Index of a source file in a [`SourceMap`].
pub type SrcId = u16;

/// A byte range in one source file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Span {
    /// The file.
    pub src: SrcId,
    /// Byte offset of the first byte.
    pub offset: usize,
    /// Length in bytes.
    pub len: usize,
}

impl Span {
    /// The miette span (without the file).
    pub fn source_span(self) -> SourceSpan {
        SourceSpan::new(self.offset.into(), self.len)
    }
}

/// The source files diagnostics can point into, by [`SrcId`].
#[derive(Debug, Clone, Default)]
pub struct SourceMap {
    files: Vec<(String, Arc<str>)>,
}

impl SourceMap {
    /// An empty map.
    pub fn new() -> Self {
        SourceMap::default()
    }

    /// Adds a file (its display name, usually the path as the user wrote it) and returns its id.
    pub fn add(&mut self, name: &str, text: &str) -> SrcId {
        self.files.push((name.to_string(), Arc::from(text)));
        SrcId::try_from(self.files.len() - 1).expect("fewer than 65536 source files")
    }

    /// The display name of a file.
    pub fn name(&self, id: SrcId) -> &str {
        &self.files[id as usize].0
    }

    /// The text of a file.
    pub fn text(&self, id: SrcId) -> &Arc<str> {
        &self.files[id as usize].1
    }

    /// The miette source of a file, for a diagnostic's `source_code` (long lines shown as a
    /// window around the label, see [`Snippet`]): its name as a path is shown
    /// ([`crate::fmt::escape::path`]) and its text with each control character (but line breaks
    /// and tabs) and each character that reorders or hides text replaced by as many `?` as it
    /// has bytes, so that the excerpt sends nothing to the terminal and every span still points
    /// at the same bytes.
    pub fn named_source(&self, id: SrcId) -> Snippet {
        let (name, text) = &self.files[id as usize];
        let hidden = |c: char| crate::fmt::escape::is_hidden(c) && !matches!(c, '\n' | '\r' | '\t');
        let text = if text.chars().any(hidden) {
            let shown: String = text
                .chars()
                .flat_map(|c| {
                    let n = if hidden(c) { c.len_utf8() } else { 0 };
                    std::iter::repeat_n('?', n).chain((n == 0).then_some(c))
                })
                .collect();
            Arc::from(shown)
        } else {
            text.clone()
        };
        Snippet {
            source: NamedSource::new(crate::fmt::escape::path(name), text.clone())
                .with_language("yaml"),
            text,
        }
    }

    /// The text a span covers (empty if the span is out of range).
    pub fn slice(&self, span: Span) -> &str {
        let text = self.text(span.src);
        text.get(span.offset..span.offset + span.len).unwrap_or("")
    }
}

/// A line longer than this (bytes) is shown in a diagnostic's snippet as a window of about
/// 160 bytes around the label, not whole (a 200 KB line of a flow sequence, a CSV line).
pub const LONG_LINE: usize = 240;

/// On a line longer than [`LONG_LINE`] a label covers at most this many bytes.
pub const LONG_LABEL: usize = 40;

/// Bytes of a long line shown before and after the label.
const WINDOW_BEFORE: usize = 60;
const WINDOW_AFTER: usize = 100;

/// The start and end (the `\n` or the end of the text) of the line holding `offset`.
fn line_bounds(text: &str, offset: usize) -> (usize, usize) {
    let start = text.as_bytes()[..offset]
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let end = text.as_bytes()[offset..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(text.len(), |i| offset + i);
    (start, end)
}

fn floor_boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn ceil_boundary(text: &str, mut i: usize) -> usize {
    while !text.is_char_boundary(i) {
        i += 1;
    }
    i
}

/// `span`, cut to [`LONG_LABEL`] bytes on its first line when it starts on, or runs over, a
/// line longer than [`LONG_LINE`].
fn clamp_on_long_line(text: &str, span: Span) -> Span {
    let off = span.offset.min(text.len());
    if span.len <= LONG_LABEL {
        return span;
    }
    let (start, end) = line_bounds(text, off);
    let covered = text
        .get(off..(off + span.len).min(text.len()))
        .unwrap_or("");
    if end - start <= LONG_LINE && !covered.split('\n').any(|l| l.len() > LONG_LINE) {
        return span;
    }
    let e = floor_boundary(text, (off + LONG_LABEL).min(end).max(off));
    Span {
        len: e - off,
        ..span
    }
}

/// A diagnostic's source file: miette's named source, except that a snippet touching a line
/// longer than [`LONG_LINE`] shows only a window of that line around the label (its line and
/// column numbers stay those of the file).
#[derive(Debug, Clone)]
pub struct Snippet {
    source: NamedSource<Arc<str>>,
    text: Arc<str>,
}

impl SourceCode for Snippet {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let contents = self
            .source
            .read_span(span, context_lines_before, context_lines_after)?;
        if !contents
            .data()
            .split(|&b| b == b'\n')
            .any(|l| l.len() > LONG_LINE)
        {
            return Ok(contents);
        }
        let text: &str = &self.text;
        let off = span.offset().min(text.len());
        let (start, end) = line_bounds(text, off);
        let a = floor_boundary(text, off.saturating_sub(WINDOW_BEFORE).max(start));
        let b = ceil_boundary(
            text,
            (off + span.len().min(LONG_LABEL) + WINDOW_AFTER)
                .min(end)
                .max(a),
        );
        let line = text.as_bytes()[..a].iter().filter(|&&c| c == b'\n').count();
        Ok(Box::new(
            MietteSpanContents::new_named(
                self.source.name().to_string(),
                &text.as_bytes()[a..b],
                SourceSpan::new(a.into(), b - a),
                line,
                a - start,
                line + 1,
            )
            .with_language("yaml"),
        ))
    }
}

/// One problem in an input file: a miette diagnostic with a code, a message, labels into one
/// source file, and an optional help line.
#[derive(Debug, Clone)]
pub struct Problem {
    /// Error (the file cannot be used) or warning (it can, but read this).
    pub severity: Severity,
    /// Stable code, `trackcheck::<area>::<name>`.
    pub code: String,
    /// What is wrong, in one sentence.
    pub message: String,
    /// Labels; the first is the primary one.
    pub labels: Vec<LabeledSpan>,
    /// How to fix it.
    pub help: Option<String>,
    /// The file the labels point into.
    pub source: Option<Snippet>,
    /// The file of the primary label, to decide whether further labels fit.
    pub src: Option<SrcId>,
    /// Primary byte offset, for sorting.
    pub offset: usize,
}

impl Problem {
    /// A new error with a registered code (see [`Code`]) and a message, pointing nowhere yet.
    ///
    /// The message, labels and help are shown on the terminal as written but for control
    /// characters (but line breaks) and characters that reorder or hide text, which are
    /// escaped ([`crate::fmt::escape::visible_lines`]): a value quoted back from an input file cannot send
    /// escape sequences.
    pub fn error(code: Code, message: impl Into<String>) -> Problem {
        Problem {
            severity: Severity::Error,
            code: code.id.to_string(),
            message: visible(message.into()),
            labels: Vec::new(),
            help: None,
            source: None,
            src: None,
            offset: 0,
        }
    }

    /// A new warning with a registered code and a message.
    pub fn warning(code: Code, message: impl Into<String>) -> Problem {
        Problem {
            severity: Severity::Warning,
            ..Problem::error(code, message)
        }
    }

    /// Whether this is an error.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// Points the problem at `span` with a label (the primary label; sets the source file).
    /// On a line longer than [`LONG_LINE`] bytes the label covers at most [`LONG_LABEL`] bytes
    /// of it (the snippet shows a window of the line, not all of it).
    pub fn at(mut self, sources: &SourceMap, span: Span, label: impl Into<String>) -> Problem {
        let span = clamp_on_long_line(sources.text(span.src), span);
        self.source = Some(sources.named_source(span.src));
        self.src = Some(span.src);
        self.offset = span.offset;
        self.labels.insert(
            0,
            LabeledSpan::new_primary_with_span(Some(visible(label.into())), span.source_span()),
        );
        self
    }

    /// Adds a secondary label, if `span` is in the same file as the primary label.
    pub fn also(mut self, span: Span, label: impl Into<String>) -> Problem {
        if self.src == Some(span.src)
            && let Some(source) = &self.source
        {
            let span = clamp_on_long_line(&source.text, span);
            self.labels.push(LabeledSpan::new_with_span(
                Some(visible(label.into())),
                span.source_span(),
            ));
        }
        self
    }

    /// Sets the help line.
    pub fn help(mut self, help: impl Into<String>) -> Problem {
        self.help = Some(visible(help.into()));
        self
    }
}

/// `s` as a diagnostic shows it ([`crate::fmt::escape::visible_lines`]).
fn visible(s: String) -> String {
    match crate::fmt::escape::visible_lines(&s) {
        std::borrow::Cow::Borrowed(_) => s,
        std::borrow::Cow::Owned(v) => v,
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for Problem {}

impl Diagnostic for Problem {
    fn code<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        Some(Box::new(&self.code))
    }
    fn severity(&self) -> Option<Severity> {
        Some(self.severity)
    }
    fn help<'a>(&'a self) -> Option<Box<dyn fmt::Display + 'a>> {
        self.help
            .as_ref()
            .map(|h| Box::new(h) as Box<dyn fmt::Display>)
    }
    fn source_code(&self) -> Option<&dyn SourceCode> {
        self.source.as_ref().map(|s| s as &dyn SourceCode)
    }
    fn labels(&self) -> Option<Box<dyn Iterator<Item = LabeledSpan> + '_>> {
        if self.labels.is_empty() {
            None
        } else {
            Some(Box::new(self.labels.iter().cloned()))
        }
    }
}

/// All problems of one file, rendered together as one diagnostic with the problems as
/// related diagnostics.
#[derive(Debug, Clone)]
pub struct Problems {
    /// The file's display name.
    pub name: String,
    /// The problems, errors and warnings, in file order.
    pub problems: Vec<Problem>,
}

impl Problems {
    /// Number of errors (not warnings).
    pub fn error_count(&self) -> usize {
        self.problems.iter().filter(|p| p.is_error()).count()
    }
}

/// "1 error", "2 errors and 1 warning": the summary line of a file's problems.
pub fn summary(problems: &[Problem]) -> String {
    let e = problems.iter().filter(|p| p.is_error()).count();
    let w = problems.len() - e;
    let plural = |n: usize, s: &str| format!("{n} {s}{}", if n == 1 { "" } else { "s" });
    match (e, w) {
        (e, 0) => plural(e, "error"),
        (0, w) => plural(w, "warning"),
        (e, w) => format!("{} and {}", plural(e, "error"), plural(w, "warning")),
    }
}

impl fmt::Display for Problems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {}",
            crate::fmt::escape::path(&self.name),
            summary(&self.problems)
        )
    }
}

impl std::error::Error for Problems {}

impl Diagnostic for Problems {
    fn severity(&self) -> Option<Severity> {
        Some(if self.error_count() > 0 {
            Severity::Error
        } else {
            Severity::Warning
        })
    }
    fn related<'a>(&'a self) -> Option<Box<dyn Iterator<Item = &'a dyn Diagnostic> + 'a>> {
        Some(Box::new(self.problems.iter().map(|p| p as &dyn Diagnostic)))
    }
}

/// Renders a diagnostic as text: miette's graphical report, Unicode, `width` columns, with
/// or without colour. Tests use `color = false` and width 80 for stable snapshots.
pub fn render(diagnostic: &dyn Diagnostic, color: bool, width: usize) -> String {
    use miette::{GraphicalReportHandler, GraphicalTheme};
    let theme = if color {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let mut out = String::new();
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(width)
        .with_links(false);
    if handler.render_report(&mut out, diagnostic).is_err() {
        out = format!("{diagnostic}\n");
    }
    out
}

/// The closest of `candidates` to `word`, if it is close enough to be a likely typo.
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (strsim::jaro_winkler(word, c), c))
        .filter(|(s, _)| *s >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

/// A stable diagnostic code with its one-sentence description. Each layer that reports problems
/// registers its codes in a `CODES` table (`yaml::CODES`, `input::CODES`, …) with [`codes!`],
/// and [`Problem::error`] takes a `Code`, so a typo cannot mint a new code; tests/it/codes.rs checks
/// that every code is unique, that every code written in the source is registered, and that each
/// is documented in docs/input-reference.md or docs/rule-reference.md with its description.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Code {
    /// The code, `trackcheck::<area>::<name>`.
    pub id: &'static str,
    /// What the code reports, in one sentence (the "meaning" column of the documentation).
    pub description: &'static str,
}

impl fmt::Display for Code {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id)
    }
}

/// Defines a layer's diagnostic codes: one `pub const NAME: Code` per code, documented by its
/// description, and `pub const CODES: &[Code]` listing them in order, so that defining a code
/// registers it.
///
/// ```text
/// crate::diag::codes! {
///     SYNTAX = "trackcheck::yaml::syntax", "the file is not valid YAML";
/// }
/// ```
macro_rules! codes {
    ($($name:ident = $id:literal, $description:literal;)+) => {
        $(
            #[doc = concat!("`", $id, "`: ", $description, ".")]
            pub const $name: $crate::diag::Code = $crate::diag::Code {
                id: $id,
                description: $description,
            };
        )+
        /// Every diagnostic code of this layer, with its description.
        pub const CODES: &[$crate::diag::Code] = &[$($name),+];
    };
}
pub(crate) use codes;

#[cfg(test)]
mod tests {
    use super::*;

    /// A diagnostic sends no control character to the terminal: the file name, the quoted
    /// value and the excerpt of the file are escaped (the excerpt byte for byte, so the label
    /// still points at the value).
    #[test]
    fn rendered_diagnostics_hold_no_control_characters() {
        let mut sources = SourceMap::new();
        let text = "name: \"a\u{1b}[31mb\u{202e}c\"\n";
        let id = sources.add("p\u{1b}]0;T\u{7}.yaml", text);
        let span = Span {
            src: id,
            offset: 6,
            len: text.len() - 7,
        };
        const HIDDEN: Code = Code {
            id: "test-only",
            description: "A code of this test.",
        };
        let p = Problem::error(HIDDEN, "value `a\u{1b}[31mb`")
            .at(&sources, span, "here \u{7}")
            .help("see\n\u{202e}x");
        let out = render(&p, false, 80);
        assert!(
            !out.chars()
                .any(|c| crate::fmt::escape::is_hidden(c) && c != '\n'),
            "{out:?}"
        );
        assert!(out.contains(r"p\u{1b}]0;T\u{7}.yaml"), "{out}");
        assert!(out.contains(r"value `a\u{1b}[31mb`"), "{out}");
        assert!(out.contains("name: \"a?[31mb???c\""), "{out}");
        assert_eq!(p.help.as_deref(), Some("see\n\\u{202e}x"));
    }
}
