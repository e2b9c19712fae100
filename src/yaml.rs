//! YAML with spans: the one module that touches the YAML crate (serde-saphyr).
//!
//! A file is read in two steps. First [`parse_tree`] turns the text into a [`Node`] tree in
//! which every key and value knows its byte span and its source file (a [`SrcId`] in a
//! [`SourceMap`]). Trees can be merged key by key ([`Node::merge_from`]), which is how a design
//! `extends:` a preset while every value keeps pointing into the file it came from. Then
//! [`from_tree`] deserializes the tree into any serde type. Fields declared as [`Spanned<T>`]
//! receive their value's span (and the span of its key), so later validation can point at the
//! user's bytes.
//!
//! [`from_tree`] collects every structural problem instead of stopping at the first: when serde
//! reports an unknown key, a wrong type or a bad unit, the offending entry is recorded as a
//! [`Problem`], removed from the tree, and deserialization is repeated. Types whose fields are
//! all `Option` therefore get every such problem of a file in one pass.
//!
//! Every problem is a [`Problem`] ([`crate::diag`]): a miette diagnostic with a stable code
//! (`trackcheck::yaml::unknown_key`, …), a label at the value, and a help line. [`Problems`]
//! bundles the problems of one file into one diagnostic.
//!
//! ```
//! use serde::Deserialize;
//! use trackcheck::units::{Quantity, dim};
//! use trackcheck::diag::{self, Problem};
//! use trackcheck::yaml::{self, Spanned};
//!
//! #[derive(Debug, Deserialize)]
//! #[serde(deny_unknown_fields, rename_all = "kebab-case")]
//! struct Limit {
//!     max: Option<Spanned<Quantity<dim::Length>>>,
//! }
//!
//! let (limit, sources) = yaml::parse::<Limit>("rule.yaml", "max: 4 mm\n").unwrap();
//! let max = limit.max.unwrap();
//! assert!((max.value.si - 0.004).abs() < 1e-15);
//! assert_eq!(sources.slice(max.span), "4 mm");
//! // A later semantic check points at the value in the file:
//! const TOO_SMALL: diag::Code = diag::Code {
//!     id: "trackcheck::example::too_small",
//!     description: "a limit below the code's minimum",
//! };
//! let p = Problem::error(TOO_SMALL, "limit below the code's minimum")
//!     .at(&sources, max.span, "too small")
//!     .help("the code requires at least 5 mm");
//! assert!(diag::render(&p, false, 80).contains("rule.yaml:1:6"));
//!
//! // Structural problems are all reported, with suggestions:
//! let err = yaml::parse::<Limit>("rule.yaml", "mx: 4 kg\n").unwrap_err();
//! assert_eq!(err.problems[0].code, "trackcheck::yaml::unknown_key");
//! ```

use std::cell::Cell;
use std::fmt;

use crate::diag::{Problem, Problems, SourceMap, Span, SrcId, suggest};
use serde::de::{self, DeserializeOwned, Error as _, IntoDeserializer, Visitor};
use serde::{Deserialize, Deserializer};

use crate::units::HELP_SEPARATOR;

/// The YAML layer's diagnostic codes: structural problems of any input file (documented in
/// docs/input-reference.md, "Diagnostics").
pub mod code {
    crate::diag::codes! {
        SYNTAX = "trackcheck::yaml::syntax", "the file is not valid YAML";
        DUPLICATE_KEY = "trackcheck::yaml::duplicate_key", "a key given twice in one mapping";
        UNKNOWN_KEY = "trackcheck::yaml::unknown_key",
            "a key the schema does not have (with a suggestion)";
        UNKNOWN_VALUE = "trackcheck::yaml::unknown_value",
            "a name that is not one of the accepted values (with a suggestion)";
        WRONG_TYPE = "trackcheck::yaml::wrong_type",
            "a value of the wrong type, for example a list where a number is expected";
        MISSING_KEY = "trackcheck::yaml::missing_key",
            "a key that a mapping of this kind must have is missing";
        UNIT = "trackcheck::yaml::unit", "an unknown unit, or a unit of the wrong dimension";
        LIMIT = "trackcheck::yaml::limit",
            "the file exceeds a limit of the YAML reader: more than 250 000 nodes, nesting deeper than 64 levels, too many aliases or documents";
    }
}
pub use code::CODES;

// ---------------------------------------------------------------------------------------------
// The tree.

/// A YAML node with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// What the node holds.
    pub kind: NodeKind,
    /// Where it is.
    pub span: Span,
}

/// The content of a [`Node`].
#[derive(Debug, Clone, PartialEq)]
pub enum NodeKind {
    /// `~`, `null` or nothing.
    Null,
    /// `true`, `false`.
    Bool(bool),
    /// An integer.
    Int(i128),
    /// A float.
    Float(f64),
    /// A string.
    Str(String),
    /// A sequence.
    Seq(Vec<Node>),
    /// A mapping, in file order: (key, value).
    Map(Vec<(Node, Node)>),
    /// Removed after a problem was reported for it; skipped by deserialization.
    Removed,
}

impl Node {
    /// The value of `key` if this is a mapping that has it.
    pub fn get(&self, key: &str) -> Option<&Node> {
        self.entry(key).map(|(_, v)| v)
    }

    /// The (key, value) entry of `key` if this is a mapping that has it.
    pub fn entry(&self, key: &str) -> Option<(&Node, &Node)> {
        match &self.kind {
            NodeKind::Map(entries) => entries
                .iter()
                .find(|(k, v)| k.as_str() == Some(key) && v.kind != NodeKind::Removed)
                .map(|(k, v)| (k, v)),
            _ => None,
        }
    }

    /// Removes `key` from this mapping and returns its (key, value), if present.
    pub fn remove(&mut self, key: &str) -> Option<(Node, Node)> {
        match &mut self.kind {
            NodeKind::Map(entries) => {
                let i = entries.iter().position(|(k, _)| k.as_str() == Some(key))?;
                Some(entries.remove(i))
            }
            _ => None,
        }
    }

    /// The string, if this is a string scalar.
    pub fn as_str(&self) -> Option<&str> {
        match &self.kind {
            NodeKind::Str(s) => Some(s),
            _ => None,
        }
    }

    /// Merges `self` (the overriding file) over `base`: mappings merge key by key,
    /// recursively; anything else in `self` replaces `base`. `exclusive` lists groups of keys
    /// of which a mapping may hold only one (for example `["sine", "harmonics"]` under
    /// `irregularity`): when `self` sets some keys of a group, `base`'s other keys of that
    /// group are dropped.
    /// Each group is given with the dotted path of its mapping (`""` for the top level).
    pub fn merge_from(self, base: Node, exclusive: &[(&str, &[&str])]) -> Node {
        merge(self, base, "", exclusive)
    }

    fn describe(&self) -> &'static str {
        match self.kind {
            NodeKind::Null => "nothing",
            NodeKind::Bool(_) => "a boolean",
            NodeKind::Int(_) => "an integer",
            NodeKind::Float(_) => "a number",
            NodeKind::Str(_) => "a string",
            NodeKind::Seq(_) => "a list",
            NodeKind::Map(_) => "a mapping",
            NodeKind::Removed => "nothing",
        }
    }
}

fn merge(over: Node, base: Node, path: &str, exclusive: &[(&str, &[&str])]) -> Node {
    match (over.kind, base.kind) {
        (NodeKind::Map(over_entries), NodeKind::Map(mut base_entries)) => {
            // Drop the base's alternatives of every exclusive key the override sets.
            for (p, group) in exclusive {
                if *p != path {
                    continue;
                }
                let set: Vec<&str> = over_entries
                    .iter()
                    .filter_map(|(k, _)| k.as_str())
                    .filter(|k| group.contains(k))
                    .collect();
                if !set.is_empty() {
                    // Keys the override sets itself are merged below; the others go.
                    base_entries.retain(|(k, _)| {
                        !k.as_str()
                            .is_some_and(|k| group.contains(&k) && !set.contains(&k))
                    });
                }
            }
            for (k, v) in over_entries {
                let name = k.as_str().map(str::to_string);
                let pos = name.as_deref().and_then(|n| {
                    base_entries
                        .iter()
                        .position(|(bk, _)| bk.as_str() == Some(n))
                });
                match pos {
                    Some(i) => {
                        let (_, bv) = base_entries.remove(i);
                        let child = match name.as_deref() {
                            Some(n) if path.is_empty() => n.to_string(),
                            Some(n) => format!("{path}.{n}"),
                            None => path.to_string(),
                        };
                        let merged = merge(v, bv, &child, exclusive);
                        base_entries.insert(i, (k, merged));
                    }
                    None => base_entries.push((k, v)),
                }
            }
            Node {
                kind: NodeKind::Map(base_entries),
                span: over.span,
            }
        }
        (kind, _) => Node {
            kind,
            span: over.span,
        },
    }
}

/// A raw node as serde-saphyr produces it (its span type is not ours).
struct RawNode(serde_saphyr::Spanned<RawKind>);

enum RawKind {
    Null,
    Bool(bool),
    Int(i128),
    Float(f64),
    Str(String),
    Seq(Vec<RawNode>),
    Map(Vec<(RawNode, RawNode)>),
}

impl<'de> Deserialize<'de> for RawNode {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        serde_saphyr::Spanned::<RawKind>::deserialize(d).map(RawNode)
    }
}

impl<'de> Deserialize<'de> for RawKind {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawKind;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("any YAML value")
            }
            fn visit_unit<E>(self) -> Result<RawKind, E> {
                Ok(RawKind::Null)
            }
            fn visit_none<E>(self) -> Result<RawKind, E> {
                Ok(RawKind::Null)
            }
            fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<RawKind, D::Error> {
                RawKind::deserialize(d)
            }
            fn visit_bool<E>(self, v: bool) -> Result<RawKind, E> {
                Ok(RawKind::Bool(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<RawKind, E> {
                Ok(RawKind::Int(v.into()))
            }
            fn visit_u64<E>(self, v: u64) -> Result<RawKind, E> {
                Ok(RawKind::Int(v.into()))
            }
            fn visit_i128<E>(self, v: i128) -> Result<RawKind, E> {
                Ok(RawKind::Int(v))
            }
            fn visit_u128<E: de::Error>(self, v: u128) -> Result<RawKind, E> {
                i128::try_from(v)
                    .map(RawKind::Int)
                    .map_err(|_| E::custom("integer too large"))
            }
            fn visit_f64<E>(self, v: f64) -> Result<RawKind, E> {
                Ok(RawKind::Float(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<RawKind, E> {
                Ok(RawKind::Str(v.to_string()))
            }
            fn visit_string<E>(self, v: String) -> Result<RawKind, E> {
                Ok(RawKind::Str(v))
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut a: A) -> Result<RawKind, A::Error> {
                let mut out = Vec::new();
                while let Some(n) = a.next_element::<RawNode>()? {
                    out.push(n);
                }
                Ok(RawKind::Seq(out))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, mut a: A) -> Result<RawKind, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry::<RawNode, RawNode>()? {
                    out.push((k, v));
                }
                Ok(RawKind::Map(out))
            }
        }
        d.deserialize_any(V)
    }
}

/// Converts serde-saphyr's character-based location into a byte span of `text`.
fn location_span(loc: &serde_saphyr::Location, src: SrcId, text: &str) -> Span {
    let sp = loc.span();
    if let (Some(off), Some(len)) = (sp.byte_offset(), sp.byte_len()) {
        let off = (off as usize).min(text.len());
        let len = (len as usize).min(text.len() - off);
        return Span {
            src,
            offset: off,
            len,
        };
    }
    // Fall back to line and column (1-based, in characters).
    let (line, col) = (loc.line() as usize, loc.column() as usize);
    let mut offset = text.len();
    if line >= 1
        && let Some(start) = text
            .split_inclusive('\n')
            .scan(0usize, |acc, l| {
                let s = *acc;
                *acc += l.len();
                Some(s)
            })
            .nth(line - 1)
    {
        let rest = &text[start..];
        offset = start
            + rest
                .char_indices()
                .nth(col.saturating_sub(1))
                .map(|(i, _)| i)
                .unwrap_or(rest.len());
    }
    Span {
        src,
        offset: offset.min(text.len()),
        len: 0,
    }
}

fn convert(raw: RawNode, src: SrcId, text: &str) -> Node {
    let span = location_span(&raw.0.referenced, src, text);
    let kind = match raw.0.value {
        RawKind::Null => NodeKind::Null,
        RawKind::Bool(b) => NodeKind::Bool(b),
        RawKind::Int(i) => NodeKind::Int(i),
        RawKind::Float(f) => NodeKind::Float(f),
        RawKind::Str(s) => NodeKind::Str(s),
        RawKind::Seq(v) => NodeKind::Seq(v.into_iter().map(|n| convert(n, src, text)).collect()),
        RawKind::Map(v) => NodeKind::Map(
            v.into_iter()
                .map(|(k, v)| (convert(k, src, text), convert(v, src, text)))
                .collect(),
        ),
    };
    Node { kind, span }
}

/// Parses the text of source `src` of `sources` into a tree. An empty document is an empty
/// mapping. A syntax error is returned as a [`Problem`] at its location.
// A problem is returned by value: it is the diagnostic the caller renders, and syntax errors
// are rare enough that the size of the `Err` does not matter.
#[allow(clippy::result_large_err)]
pub fn parse_tree(sources: &SourceMap, src: SrcId) -> Result<Node, Problem> {
    let text = sources.text(src).clone();
    let opts = serde_saphyr::options! {
        with_snippet: false,
        strict_booleans: true,
        budget: serde_saphyr::budget! {
            max_nodes: MAX_NODES,
            max_depth: MAX_DEPTH,
            flow_nesting_limit: MAX_DEPTH,
            max_events: MAX_EVENTS,
            max_aliases: MAX_ALIASES,
            max_anchors: MAX_ALIASES,
        },
    };
    match serde_saphyr::from_str_with_options::<Option<RawNode>>(&text, opts) {
        Ok(Some(raw)) => {
            let mut n = convert(raw, src, &text);
            if n.kind == NodeKind::Null {
                n.kind = NodeKind::Map(Vec::new());
            }
            Ok(n)
        }
        Ok(None) => Ok(Node {
            kind: NodeKind::Map(Vec::new()),
            span: Span {
                src,
                offset: 0,
                len: 0,
            },
        }),
        Err(e) => {
            let span = e
                .location()
                .map(|l| location_span(&l, src, &text))
                .unwrap_or(Span {
                    src,
                    offset: 0,
                    len: 0,
                });
            if let serde_saphyr::Error::DuplicateMappingKey { key, .. } = e.without_snippet() {
                let key = key.as_deref().unwrap_or("?");
                return Err(
                    Problem::error(code::DUPLICATE_KEY, format!("duplicate key `{key}`"))
                        .at(sources, span, "given again here")
                        .help("each key may appear once in a mapping; remove one of the two"),
                );
            }
            // The breach, also behind alias wrappers (an alias bomb breaches while an alias
            // is replayed).
            let mut inner = &e;
            while let serde_saphyr::Error::AliasError { error, .. }
            | serde_saphyr::Error::WithSnippet { error, .. } = inner
            {
                inner = error;
            }
            if let serde_saphyr::Error::Budget { breach, .. } = inner {
                return Err(budget_problem(breach, sources, span));
            }
            // Flow collections (`[[[…`) are nested by the scanner, which stops at
            // `flow_nesting_limit` with this error of the parser (granit-parser's
            // `RecursionLimitExceeded`, not reachable through serde-saphyr's error type).
            if inner.to_string().starts_with("recursion limit exceeded") {
                return Err(budget_problem(
                    &serde_saphyr::budget::BudgetBreach::Depth {
                        depth: MAX_DEPTH + 1,
                    },
                    sources,
                    span,
                ));
            }
            let msg = e.without_snippet().to_string();
            // serde-saphyr appends " at line L column C"; the label shows that already.
            let msg = match msg.find(" at line ") {
                Some(i) => msg[..i].to_string(),
                None => msg,
            };
            Err(Problem::error(code::SYNTAX, format!("invalid YAML: {msg}"))
                .at(sources, span, "here")
                .help("check the indentation and quoting around this point; values with `:` or `#` need quotes"))
        }
    }
}

/// The most YAML nodes (scalars, sequences and mappings) a file may have: 250 000. A design,
/// rule or load-case file has hundreds to a few thousand; the limit stops a runaway file (a
/// table of hundreds of thousands of points, an alias bomb) before it costs memory and time.
pub const MAX_NODES: usize = 250_000;

/// The deepest nesting of sequences and mappings a file may have: 64 levels (trackcheck's
/// files nest at most about 6; the limit protects the parser's stack).
pub const MAX_DEPTH: usize = 64;

/// The most parser events a file may produce: 1 000 000 (about four per node).
pub const MAX_EVENTS: usize = 1_000_000;

/// The most aliases (`*name`), and the most anchors (`&name`), a file may have: 50 000 (and
/// once there are 100 aliases, at most ten per anchor).
pub const MAX_ALIASES: usize = 50_000;

/// The problem of a file that breaches a limit of the YAML reader, at `span` (where the
/// reader stopped).
fn budget_problem(
    breach: &serde_saphyr::budget::BudgetBreach,
    sources: &SourceMap,
    span: Span,
) -> Problem {
    use serde_saphyr::budget::BudgetBreach as B;
    let alias_help = "write the values out, or share settings with `extends:` (a preset); a file \
                      of aliases that expand into many copies (an alias bomb) is refused";
    let (message, label, help) = match breach {
        B::Nodes { .. } => (
            format!(
                "the file has more than {} YAML nodes (values, lists and mappings), \
                 trackcheck's limit for one file",
                fmt_count(MAX_NODES)
            ),
            "the limit is reached here".to_string(),
            "a design, rule or load-case file has at most a few thousand values: thin a long \
             table (a PSD table needs tens, not tens of thousands, of points), put a measured \
             record into a profile CSV file (`irregularity.profile.file`), and check that \
             aliases (`*name`) do not expand into many copies"
                .to_string(),
        ),
        B::Events { .. } => (
            format!(
                "the file has more than {} YAML parser events, trackcheck's limit for one file",
                fmt_count(MAX_EVENTS)
            ),
            "the limit is reached here".to_string(),
            "a design, rule or load-case file has at most a few thousand values: shorten the \
             file (long tables belong in a profile CSV file, `irregularity.profile.file`)"
                .to_string(),
        ),
        B::Depth { .. } => (
            format!(
                "the file nests lists and mappings deeper than {MAX_DEPTH} levels, \
                 trackcheck's limit"
            ),
            format!("level {} starts here", MAX_DEPTH + 1),
            "trackcheck's files nest at most about 6 levels: check for unclosed `[` or `{` \
             and for a generated file that nests every value"
                .to_string(),
        ),
        B::Aliases { .. } => (
            format!(
                "the file has more than {} YAML aliases (`*name`), trackcheck's limit",
                fmt_count(MAX_ALIASES)
            ),
            "the limit is reached here".to_string(),
            alias_help.to_string(),
        ),
        B::Anchors { .. } => (
            format!(
                "the file has more than {} YAML anchors (`&name`), trackcheck's limit",
                fmt_count(MAX_ALIASES)
            ),
            "the limit is reached here".to_string(),
            alias_help.to_string(),
        ),
        B::AliasAnchorRatio { aliases, anchors } => (
            format!(
                "the file uses its YAML anchors {aliases} times through aliases (`*name`), \
                 more than ten times its {anchors} anchors (`&name`), trackcheck's limit"
            ),
            "here".to_string(),
            alias_help.to_string(),
        ),
        B::RecordedAnchorEvents { .. } | B::RecordedAnchorBytes { .. } | B::MergeKeys { .. } => (
            "the file's YAML anchors and aliases (`&name`, `*name`, `<<`) expand beyond \
             trackcheck's limits"
                .to_string(),
            "the limit is reached here".to_string(),
            alias_help.to_string(),
        ),
        B::Documents { .. } => (
            "the file holds too many YAML documents (`---` separators); trackcheck reads one"
                .to_string(),
            "a further document starts here".to_string(),
            "remove the `---` separator and what follows it, or split the file into one file \
             per document"
                .to_string(),
        ),
        B::ScalarBytes { .. } | B::InputBytes { .. } => (
            "the file's values are larger than trackcheck's YAML reader accepts".to_string(),
            "the limit is reached here".to_string(),
            "a design, rule or load-case file is a few kilobytes: check that the path names \
             the right file (docs/input-reference.md, \"File limits\")"
                .to_string(),
        ),
        _ => (
            "the file exceeds a structural limit of trackcheck's YAML reader".to_string(),
            "the limit is reached here".to_string(),
            "simplify the file: no anchors or aliases, no includes, one document, at most a few \
             thousand values (docs/input-reference.md, \"File limits\")"
                .to_string(),
        ),
    };
    Problem::error(code::LIMIT, message)
        .at(sources, span, label)
        .help(help)
}

/// `250 000`: a count with thin groups of three digits.
fn fmt_count(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

// ---------------------------------------------------------------------------------------------
// Spanned values.

const SPANNED_MARKER: &str = "__trackcheck_spanned";

thread_local! {
    /// The span of the node a `Spanned<T>` is being deserialized from, handed from the
    /// deserializer to `Spanned`'s visitor (serde has no side channel for this).
    static NEXT_SPAN: Cell<Option<(Span, Option<Span>)>> = const { Cell::new(None) };
}

/// A value with the span of its YAML node (and of its key, inside a mapping).
///
/// Deserialized by [`from_tree`], the spans point into the file the value came from; any
/// other deserializer leaves them at their default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spanned<T> {
    /// The value.
    pub value: T,
    /// Where the value is.
    pub span: Span,
    /// Where its key is, when the value is a mapping entry.
    pub key: Option<Span>,
}

impl<T> Spanned<T> {
    /// The key's span if known, else the value's: where to point for "this entry".
    pub fn key_or_value(&self) -> Span {
        self.key.unwrap_or(self.span)
    }
}

/// A spanned value's schema is its value's: the span is where it was read, not part of the file.
impl<T: schemars::JsonSchema> schemars::JsonSchema for Spanned<T> {
    fn inline_schema() -> bool {
        T::inline_schema()
    }
    fn schema_name() -> std::borrow::Cow<'static, str> {
        T::schema_name()
    }
    fn schema_id() -> std::borrow::Cow<'static, str> {
        T::schema_id()
    }
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        T::json_schema(generator)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Spanned<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Spanned<T>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a value")
            }
            fn visit_newtype_struct<D: Deserializer<'de>>(
                self,
                d: D,
            ) -> Result<Self::Value, D::Error> {
                // Take the span before deserializing the value, which may set it again for
                // nested spanned values.
                let (span, key) = NEXT_SPAN.take().unwrap_or_default();
                let value = T::deserialize(d)?;
                Ok(Spanned { value, span, key })
            }
        }
        d.deserialize_newtype_struct(SPANNED_MARKER, V(std::marker::PhantomData))
    }
}

// ---------------------------------------------------------------------------------------------
// Deserializing from the tree.

/// One step of a path into the tree.
#[derive(Debug, Clone, PartialEq)]
enum Seg {
    /// The i-th entry of a mapping, with its key.
    Entry(usize, String),
    /// The i-th element of a sequence.
    Index(usize),
}

#[derive(Debug, Clone)]
enum ErrKind {
    UnknownField {
        field: String,
        expected: &'static [&'static str],
    },
    UnknownVariant {
        variant: String,
        expected: &'static [&'static str],
    },
    Missing(&'static str),
    Other,
}

#[derive(Debug, Clone)]
struct Loc {
    path: Vec<Seg>,
    span: Span,
    key: Option<Span>,
    at_key: bool,
}

/// Error raised while deserializing from a [`Node`]; becomes a [`Problem`].
#[derive(Debug, Clone)]
pub struct DeError {
    msg: String,
    kind: ErrKind,
    loc: Option<Box<Loc>>,
}

impl fmt::Display for DeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.msg)
    }
}

impl std::error::Error for DeError {}

impl de::Error for DeError {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        DeError {
            msg: msg.to_string(),
            kind: ErrKind::Other,
            loc: None,
        }
    }
    fn unknown_field(field: &str, expected: &'static [&'static str]) -> Self {
        DeError {
            msg: format!("unknown key `{field}`"),
            kind: ErrKind::UnknownField {
                field: field.to_string(),
                expected,
            },
            loc: None,
        }
    }
    fn unknown_variant(variant: &str, expected: &'static [&'static str]) -> Self {
        DeError {
            msg: format!("unknown value `{variant}`"),
            kind: ErrKind::UnknownVariant {
                variant: variant.to_string(),
                expected,
            },
            loc: None,
        }
    }
    fn missing_field(field: &'static str) -> Self {
        DeError {
            msg: format!("missing key `{field}`"),
            kind: ErrKind::Missing(field),
            loc: None,
        }
    }
    fn invalid_type(unexp: de::Unexpected<'_>, exp: &dyn de::Expected) -> Self {
        DeError::custom(format!(
            "expected {}, found {}",
            describe_expected(exp),
            describe_unexpected(&unexp)
        ))
    }
    fn invalid_value(unexp: de::Unexpected<'_>, exp: &dyn de::Expected) -> Self {
        DeError::custom(format!(
            "expected {}, found {}",
            describe_expected(exp),
            describe_unexpected(&unexp)
        ))
    }
}

/// serde's "struct RawBeam" and "a sequence" in the user's words.
fn describe_expected(exp: &dyn de::Expected) -> String {
    let e = exp.to_string();
    if e.starts_with("struct ") || e.starts_with("a map") {
        "a mapping of `key: value` entries".to_string()
    } else if e.starts_with("a sequence") {
        "a list".to_string()
    } else if e.starts_with("enum ") {
        "a name".to_string()
    } else {
        e
    }
}

fn describe_unexpected(u: &de::Unexpected<'_>) -> String {
    match u {
        de::Unexpected::Str(s) => format!("the string `{s}`"),
        de::Unexpected::Float(f) => format!("the number {f}"),
        de::Unexpected::Signed(i) => format!("the integer {i}"),
        de::Unexpected::Unsigned(i) => format!("the integer {i}"),
        de::Unexpected::Seq => "a list".to_string(),
        de::Unexpected::Map => "a mapping".to_string(),
        de::Unexpected::Unit => "nothing".to_string(),
        other => other.to_string(),
    }
}

impl DeError {
    fn at(mut self, path: &[Seg], span: Span, key: Option<Span>, at_key: bool) -> Self {
        if self.loc.is_none() {
            self.loc = Some(Box::new(Loc {
                path: path.to_vec(),
                span,
                key,
                at_key,
            }));
        }
        self
    }
}

struct NodeDe<'a> {
    node: &'a Node,
    path: Vec<Seg>,
    key: Option<Span>,
}

impl<'a> NodeDe<'a> {
    fn child(&self, node: &'a Node, seg: Seg, key: Option<Span>) -> NodeDe<'a> {
        let mut path = self.path.clone();
        path.push(seg);
        NodeDe { node, path, key }
    }
}

fn int_visit<'de, V: Visitor<'de>>(i: i128, v: V) -> Result<V::Value, DeError> {
    if let Ok(u) = u64::try_from(i) {
        v.visit_u64(u)
    } else if let Ok(s) = i64::try_from(i) {
        v.visit_i64(s)
    } else {
        v.visit_i128(i)
    }
}

impl<'de, 'a> Deserializer<'de> for NodeDe<'a> {
    type Error = DeError;

    fn deserialize_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        match &self.node.kind {
            NodeKind::Null | NodeKind::Removed => v.visit_unit(),
            NodeKind::Bool(b) => v.visit_bool(*b),
            NodeKind::Int(i) => int_visit(*i, v),
            NodeKind::Float(f) => v.visit_f64(*f),
            NodeKind::Str(s) => v.visit_str(s),
            NodeKind::Seq(items) => v.visit_seq(SeqAcc {
                de: &self,
                items,
                i: 0,
            }),
            NodeKind::Map(entries) => v.visit_map(MapAcc {
                de: &self,
                entries,
                i: 0,
                value: None,
            }),
        }
    }

    fn deserialize_option<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        match self.node.kind {
            NodeKind::Null | NodeKind::Removed => v.visit_none(),
            _ => v.visit_some(self),
        }
    }

    fn deserialize_newtype_struct<V: Visitor<'de>>(
        self,
        name: &'static str,
        v: V,
    ) -> Result<V::Value, DeError> {
        if name == SPANNED_MARKER {
            NEXT_SPAN.set(Some((self.node.span, self.key)));
        }
        v.visit_newtype_struct(self)
    }

    fn deserialize_enum<V: Visitor<'de>>(
        self,
        _name: &'static str,
        _variants: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, DeError> {
        match &self.node.kind {
            NodeKind::Str(s) => v.visit_enum(s.as_str().into_deserializer()),
            NodeKind::Map(entries) if entries.len() == 1 => {
                let (k, val) = &entries[0];
                match &k.kind {
                    NodeKind::Str(name) => v.visit_enum(EnumAcc {
                        name,
                        value: self.child(val, Seg::Entry(0, name.clone()), Some(k.span)),
                    }),
                    _ => Err(DeError::custom("expected a name as the key")),
                }
            }
            _ => Err(DeError::custom(format!(
                "expected a name or a mapping with one key, found {}",
                self.node.describe()
            ))),
        }
    }

    fn deserialize_ignored_any<V: Visitor<'de>>(self, v: V) -> Result<V::Value, DeError> {
        v.visit_unit()
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
        bytes byte_buf unit unit_struct seq tuple tuple_struct map struct identifier
    }
}

struct SeqAcc<'s, 'a> {
    de: &'s NodeDe<'a>,
    items: &'a [Node],
    i: usize,
}

impl<'de> de::SeqAccess<'de> for SeqAcc<'_, '_> {
    type Error = DeError;
    fn next_element_seed<T: de::DeserializeSeed<'de>>(
        &mut self,
        seed: T,
    ) -> Result<Option<T::Value>, DeError> {
        while self.i < self.items.len() && self.items[self.i].kind == NodeKind::Removed {
            self.i += 1;
        }
        let Some(item) = self.items.get(self.i) else {
            return Ok(None);
        };
        let child = self.de.child(item, Seg::Index(self.i), None);
        self.i += 1;
        let path = child.path.clone();
        seed.deserialize(child)
            .map(Some)
            .map_err(|e| e.at(&path, item.span, None, false))
    }
}

struct MapAcc<'s, 'a> {
    de: &'s NodeDe<'a>,
    entries: &'a [(Node, Node)],
    i: usize,
    value: Option<usize>,
}

fn key_text(k: &Node) -> String {
    match &k.kind {
        NodeKind::Str(s) => s.clone(),
        NodeKind::Int(i) => i.to_string(),
        NodeKind::Float(f) => f.to_string(),
        NodeKind::Bool(b) => b.to_string(),
        _ => String::from("?"),
    }
}

impl<'de> de::MapAccess<'de> for MapAcc<'_, '_> {
    type Error = DeError;
    fn next_key_seed<K: de::DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> Result<Option<K::Value>, DeError> {
        while self.i < self.entries.len() && self.entries[self.i].1.kind == NodeKind::Removed {
            self.i += 1;
        }
        let Some((k, _)) = self.entries.get(self.i) else {
            return Ok(None);
        };
        let i = self.i;
        self.value = Some(i);
        self.i += 1;
        let name = key_text(k);
        let mut path = self.de.path.clone();
        path.push(Seg::Entry(i, name.clone()));
        let de: de::value::StringDeserializer<DeError> = name.into_deserializer();
        seed.deserialize(de)
            .map(Some)
            .map_err(|e| e.at(&path, k.span, Some(k.span), true))
    }

    fn next_value_seed<V: de::DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> Result<V::Value, DeError> {
        let i = self.value.take().expect("value after key");
        let (k, val) = &self.entries[i];
        let child = self.de.child(val, Seg::Entry(i, key_text(k)), Some(k.span));
        let path = child.path.clone();
        seed.deserialize(child)
            .map_err(|e| e.at(&path, val.span, Some(k.span), false))
    }
}

struct EnumAcc<'a> {
    name: &'a str,
    value: NodeDe<'a>,
}

impl<'de, 'a> de::EnumAccess<'de> for EnumAcc<'a> {
    type Error = DeError;
    type Variant = NodeDe<'a>;
    fn variant_seed<V: de::DeserializeSeed<'de>>(
        self,
        seed: V,
    ) -> Result<(V::Value, NodeDe<'a>), DeError> {
        let d: de::value::StrDeserializer<DeError> = self.name.into_deserializer();
        let key = self.value.key;
        let path = self.value.path.clone();
        let span = key.unwrap_or(self.value.node.span);
        let v = seed
            .deserialize(d)
            .map_err(|e| e.at(&path, span, key, true))?;
        Ok((v, self.value))
    }
}

impl<'de> de::VariantAccess<'de> for NodeDe<'_> {
    type Error = DeError;
    fn unit_variant(self) -> Result<(), DeError> {
        match self.node.kind {
            NodeKind::Null => Ok(()),
            _ => Err(DeError::custom(format!(
                "expected nothing after this name, found {}",
                self.node.describe()
            ))),
        }
    }
    fn newtype_variant_seed<T: de::DeserializeSeed<'de>>(
        self,
        seed: T,
    ) -> Result<T::Value, DeError> {
        seed.deserialize(self)
    }
    fn tuple_variant<V: Visitor<'de>>(self, _len: usize, v: V) -> Result<V::Value, DeError> {
        self.deserialize_any(v)
    }
    fn struct_variant<V: Visitor<'de>>(
        self,
        _fields: &'static [&'static str],
        v: V,
    ) -> Result<V::Value, DeError> {
        self.deserialize_any(v)
    }
}

/// The dotted path of a tree location: `train.wheels[3].offset`.
fn dotted(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Entry(_, k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

fn backticked(list: &[&str]) -> String {
    list.iter()
        .map(|s| format!("`{s}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn to_problem(e: &DeError, sources: &SourceMap, root: &Node) -> Problem {
    let Some(loc) = &e.loc else {
        return Problem::error(code::WRONG_TYPE, e.msg.clone()).at(
            sources,
            root.span,
            "in this document",
        );
    };
    let here = dotted(&loc.path);
    let parent = if loc.path.is_empty() {
        String::new()
    } else {
        dotted(&loc.path[..loc.path.len() - 1])
    };
    let (msg, help) = match e.msg.split_once(HELP_SEPARATOR) {
        Some((m, h)) => (m.to_string(), Some(h.to_string())),
        None => (e.msg.clone(), None),
    };
    match &e.kind {
        ErrKind::UnknownField { field, expected } => {
            let place = if parent.is_empty() {
                "at the top level".to_string()
            } else {
                format!("in `{parent}`")
            };
            let mut help = match suggest(field, expected.iter().copied()) {
                Some(s) => format!("did you mean `{s}`? "),
                None => String::new(),
            };
            if expected.is_empty() {
                help.push_str("no keys are allowed here");
            } else {
                help.push_str(&format!("keys allowed here: {}", backticked(expected)));
            }
            Problem::error(code::UNKNOWN_KEY, format!("unknown key `{field}` {place}"))
                .at(sources, loc.span, "unknown key")
                .help(help)
        }
        ErrKind::UnknownVariant { variant, expected } => {
            let mut help = match suggest(variant, expected.iter().copied()) {
                Some(s) => format!("did you mean `{s}`? "),
                None => String::new(),
            };
            help.push_str(&format!("expected one of {}", backticked(expected)));
            let what = if here.is_empty() {
                String::new()
            } else {
                format!(" for `{here}`")
            };
            Problem::error(
                code::UNKNOWN_VALUE,
                format!("unknown value `{variant}`{what}"),
            )
            .at(sources, loc.span, "not an accepted value")
            .help(help)
        }
        ErrKind::Missing(field) => {
            let place = if here.is_empty() {
                "at the top level".to_string()
            } else {
                format!("in `{here}`")
            };
            Problem::error(code::MISSING_KEY, format!("missing key `{field}` {place}"))
                .at(
                    sources,
                    loc.key.unwrap_or(loc.span),
                    format!("`{field}` is required here"),
                )
                .help(format!("add `{field}:` to this mapping"))
        }
        ErrKind::Other => {
            let is_unit = help.is_some();
            let kind = if is_unit {
                code::UNIT
            } else {
                code::WRONG_TYPE
            };
            let message = if here.is_empty() {
                msg.clone()
            } else {
                format!("`{here}`: {msg}")
            };
            let label = if is_unit {
                "wrong unit or number"
            } else {
                "wrong type"
            };
            let span = if loc.at_key {
                loc.key.unwrap_or(loc.span)
            } else {
                loc.span
            };
            let mut p = Problem::error(kind, message).at(sources, span, label);
            if let Some(h) = help {
                p = p.help(h);
            }
            p
        }
    }
}

fn mark_removed(node: &mut Node, path: &[Seg]) -> bool {
    let Some((first, rest)) = path.split_first() else {
        if node.kind == NodeKind::Removed {
            return false;
        }
        node.kind = NodeKind::Removed;
        return true;
    };
    let child = match (first, &mut node.kind) {
        (Seg::Entry(i, _), NodeKind::Map(e)) if *i < e.len() => &mut e[*i].1,
        (Seg::Index(i), NodeKind::Seq(v)) if *i < v.len() => &mut v[*i],
        _ => return false,
    };
    mark_removed(child, rest)
}

/// What [`from_tree`] produced: the value (unless a problem made the whole document
/// unusable), every problem found, and the dotted paths of the entries removed because of a
/// problem (so that later "missing key" checks can stay quiet about them).
#[derive(Debug)]
pub struct FromTree<T> {
    /// The value, deserialized from what was left after removing every bad entry.
    pub value: Option<T>,
    /// Every problem, in the order found.
    pub problems: Vec<Problem>,
    /// Dotted paths of removed entries (`fastener.stiffness`, `train.wheels[2]`).
    pub removed: Vec<String>,
}

/// Deserializes `root` into `T`, collecting every problem (see the module docs).
pub fn from_tree<T: DeserializeOwned>(mut root: Node, sources: &SourceMap) -> FromTree<T> {
    let mut problems = Vec::new();
    let mut removed = Vec::new();
    // Each round removes one entry, so this terminates; the cap bounds pathological files.
    for _ in 0..200 {
        let de = NodeDe {
            node: &root,
            path: Vec::new(),
            key: None,
        };
        match T::deserialize(de) {
            Ok(v) => {
                return FromTree {
                    value: Some(v),
                    problems,
                    removed,
                };
            }
            Err(e) => {
                problems.push(to_problem(&e, sources, &root));
                let path = e.loc.map(|l| l.path).unwrap_or_default();
                removed.push(dotted(&path));
                if path.is_empty() || !mark_removed(&mut root, &path) {
                    break;
                }
            }
        }
    }
    FromTree {
        value: None,
        problems,
        removed,
    }
}

/// Parses one YAML file into `T`: syntax errors, unknown keys, wrong types and wrong units
/// become [`Problems`] naming the file (`name`) and pointing at the values. Spans in the
/// result refer to source 0 of `sources` on return.
pub fn parse<T: DeserializeOwned>(name: &str, src: &str) -> Result<(T, SourceMap), Problems> {
    let mut sources = SourceMap::new();
    let id = sources.add(name, src);
    let fail = |problems| Problems {
        name: name.to_string(),
        problems,
    };
    let root = parse_tree(&sources, id).map_err(|p| fail(vec![p]))?;
    let r = from_tree::<T>(root, &sources);
    match r.value {
        Some(v) if r.problems.is_empty() => Ok((v, sources)),
        _ => Err(fail(r.problems)),
    }
}

/// The JSON Schema (draft 2020-12) of an input file read into `T`, generated from the serde
/// type itself (schemars), so that it cannot drift from what the reader accepts: the keys,
/// their nesting and the shape of every value. What the reader checks beyond the shape (which
/// units fit a field, ranges, required fields after `extends:`) is not in the schema.
/// `file` names the shipped copy (`design.schema.json`), which is the schema's `$id`.
pub fn json_schema<T: schemars::JsonSchema>(file: &str, title: &str) -> serde_json::Value {
    let mut schema = schemars::generate::SchemaSettings::draft2020_12()
        .into_generator()
        .into_root_schema_for::<T>();
    schema.insert(
        "$id".into(),
        format!("https://trackcheck.invalid/schemas/{file}").into(),
    );
    schema.insert("title".into(), title.into());
    schema.to_value()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{Quantity, dim};

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields, rename_all = "kebab-case")]
    struct Doc {
        speed: Option<Spanned<Quantity<dim::Speed>>>,
        inner: Option<Spanned<Inner>>,
        list: Option<Vec<Spanned<f64>>>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(deny_unknown_fields, rename_all = "kebab-case")]
    struct Inner {
        span_length: Option<Spanned<Quantity<dim::Length>>>,
        kind: Option<Spanned<Kind>>,
    }

    #[derive(Debug, Deserialize)]
    #[serde(rename_all = "kebab-case")]
    enum Kind {
        FloatingSlab,
        DirectFixation,
    }

    /// Spans cover exactly the value's bytes, with the key's span alongside.
    #[test]
    fn spans_point_at_values() {
        let src = "speed: 120 km/h\ninner:\n  span-length: \"34.8 m\"\n  kind: floating-slab\nlist: [1.0, 2.5]\n";
        let (doc, sources) = parse::<Doc>("t.yaml", src).unwrap();
        let s = doc.speed.unwrap();
        assert!((s.value.si - 120.0 / 3.6).abs() < 1e-12);
        assert_eq!(sources.slice(s.span), "120 km/h");
        assert_eq!(sources.slice(s.key.unwrap()), "speed");
        let inner = doc.inner.unwrap();
        let l = inner.value.span_length.unwrap();
        assert_eq!(sources.slice(l.span), "\"34.8 m\"");
        let k = inner.value.kind.unwrap();
        assert!(matches!(k.value, Kind::FloatingSlab));
        assert_eq!(sources.slice(k.span), "floating-slab");
        let list = doc.list.unwrap();
        assert_eq!(sources.slice(list[1].span), "2.5");
    }

    /// Every structural problem of a file is reported, not just the first.
    #[test]
    fn collects_all_problems() {
        let src = "sped: 1\ninner:\n  span-length: 5 kg\n  kind: floating-slabb\n  extra: 1\nlist: [1, x]\n";
        let err = parse::<Doc>("t.yaml", src).unwrap_err();
        let codes: Vec<&str> = err.problems.iter().map(|p| p.code.as_str()).collect();
        assert_eq!(
            codes,
            [
                "trackcheck::yaml::unknown_key",
                "trackcheck::yaml::unit",
                "trackcheck::yaml::unknown_value",
                "trackcheck::yaml::unknown_key",
                "trackcheck::yaml::wrong_type",
            ]
        );
        assert!(
            err.problems[0]
                .help
                .as_deref()
                .unwrap()
                .contains("did you mean `speed`")
        );
        assert!(
            err.problems[2]
                .help
                .as_deref()
                .unwrap()
                .contains("`floating-slab`")
        );
    }

    /// Syntax errors carry a location inside the file.
    #[test]
    fn syntax_error_located() {
        let err = parse::<Doc>("t.yaml", "speed: 1\n inner: [\n").unwrap_err();
        assert_eq!(err.problems.len(), 1);
        assert_eq!(err.problems[0].code, "trackcheck::yaml::syntax");
        assert!(err.problems[0].offset > 0);
    }

    /// Merging keeps the override's values and the base's other keys; exclusive groups drop
    /// the base's alternatives.
    #[test]
    fn merge_key_by_key() {
        let mut sources = SourceMap::new();
        let b = sources.add("base", "a: 1\nm: {x: 1, y: 2}\ng: {sine: 1}\n");
        let o = sources.add("over", "m: {y: 3}\ng: {harmonics: []}\n");
        let base = parse_tree(&sources, b).unwrap();
        let over = parse_tree(&sources, o).unwrap();
        let merged = over.merge_from(base, &[("g", &["sine", "harmonics"])]);
        assert_eq!(merged.get("a").unwrap().kind, NodeKind::Int(1));
        let m = merged.get("m").unwrap();
        assert_eq!(m.get("x").unwrap().kind, NodeKind::Int(1));
        assert_eq!(m.get("y").unwrap().kind, NodeKind::Int(3));
        assert_eq!(m.get("y").unwrap().span.src, o);
        let g = merged.get("g").unwrap();
        assert!(g.get("sine").is_none());
        assert!(g.get("harmonics").is_some());
    }
}
