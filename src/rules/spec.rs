//! Rule files: YAML → raw spanned types ([`crate::yaml`]) → validated [`Rule`]s.
//!
//! Validation collects every problem of a file and points at the user's bytes: an unknown
//! metric (with the closest registered id), a limit whose unit does not fit the metric, an
//! impossible comparison (a reduction target with `<=`, a relative limit on a level in dB, a
//! warning threshold on a limit without utilisation), unknown severities, confidences or track
//! kinds, duplicate ids. See `docs/rule-reference.md` for the schema.

use serde::Deserialize;
use serde::de::{self, MapAccess, Visitor};

mod limit;

use super::{
    Comparison, Conditions, Confidence, Limit, Rule, RuleSet, Severity, StatisticChoice,
    StatisticFrom, code,
};
use crate::diag::{Code, Problem, Problems, SourceMap, Span};
use crate::input::text::{self as input_text, Text};
use crate::metrics;
use crate::model::TrackKind;
use crate::units::{Quantity, dim};
use crate::yaml::{self, Spanned};

/// The schema tag rule files may declare.
pub const SCHEMA: &str = "trackcheck-rules/1";

/// The JSON Schema of rule files (`schemas/rules.schema.json`, `trackcheck schema rules`).
pub fn json_schema() -> serde_json::Value {
    crate::yaml::json_schema::<RawFile>("rules.schema.json", "trackcheck rule file")
}

/// A rule file as written.
#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawFile {
    schema: Option<Spanned<String>>,
    /// Shown by no report yet; read so that it is type-checked.
    title: Option<Spanned<String>>,
    /// As `title`.
    description: Option<Spanned<String>>,
    /// The default statistic of the file's rules.
    statistic: Option<Spanned<RawStatistic>>,
    rules: Option<Spanned<Vec<Spanned<RawRule>>>>,
}

/// `statistic: mean+2sd`, or `statistic: {use: mean+2sd, reason: …, confidence: project}`.
#[derive(Debug, schemars::JsonSchema)]
#[schemars(untagged)]
#[allow(clippy::large_enum_variant)] // parsed once per rule; boxing buys nothing
enum RawStatistic {
    Text(String),
    Map(RawStatisticMap),
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawStatisticMap {
    #[serde(rename = "use")]
    statistic: Option<Spanned<String>>,
    reason: Option<Spanned<String>>,
    confidence: Option<Spanned<String>>,
}

impl<'de> Deserialize<'de> for RawStatistic {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawStatistic;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(
                    "a statistic (`max`, `mean`, `sd`, `mean+2sd`, `p95`), or a mapping with `use:`, `reason:` and `confidence:`",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawStatistic, E> {
                Ok(RawStatistic::Text(v.to_string()))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawStatistic, A::Error> {
                RawStatisticMap::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(RawStatistic::Map)
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawRule {
    id: Option<Spanned<String>>,
    title: Option<Spanned<String>>,
    document: Option<Spanned<String>>,
    clause: Option<Spanned<String>>,
    metric: Option<Spanned<String>>,
    comparison: Option<Spanned<String>>,
    limit: Option<Spanned<RawLimit>>,
    severity: Option<Spanned<String>>,
    warn_at: Option<Spanned<f64>>,
    when: Option<Spanned<RawWhen>>,
    statistic: Option<Spanned<RawStatistic>>,
    confidence: Option<Spanned<String>>,
    source: Option<Spanned<String>>,
    notes: Option<Spanned<String>>,
    help: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawWhen {
    track: Option<Vec<Spanned<String>>>,
    speed: Option<Spanned<RawSpeed>>,
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawSpeed {
    min: Option<Spanned<Quantity<dim::Speed>>>,
    max: Option<Spanned<Quantity<dim::Speed>>>,
}

/// A scalar written as a number or a string (`4 mm`, `10 %`, `0.6`).
#[derive(Debug, Clone)]
struct Scalar(String);

impl schemars::JsonSchema for Scalar {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "scalar".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "a number, or a number with a unit (`4 mm`, `10 %`)",
            "type": ["number", "string"]
        })
    }
}

impl<'de> Deserialize<'de> for Scalar {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Scalar;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a number or a number with a unit (`4 mm`, `10 %`)")
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Scalar, E> {
                Ok(Scalar(v.to_string()))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Scalar, E> {
                Ok(Scalar(v.to_string()))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Scalar, E> {
                Ok(Scalar(v.to_string()))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Scalar, E> {
                Ok(Scalar(v.to_string()))
            }
        }
        d.deserialize_any(V)
    }
}

#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawLimitMap {
    value: Option<Spanned<Scalar>>,
    design: Option<Spanned<String>>,
    factor: Option<Spanned<f64>>,
    reduction: Option<Spanned<Scalar>>,
    insertion_loss: Option<Spanned<Scalar>>,
    quantity: Option<Spanned<String>>,
    bands: Option<Spanned<RawBands>>,
}

/// `bands: {from: 31.5 Hz, to: 80 Hz}` of an insertion-loss limit.
#[derive(Debug, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawBands {
    from: Option<Spanned<Quantity<dim::Frequency>>>,
    to: Option<Spanned<Quantity<dim::Frequency>>>,
}

/// `limit: 4 mm` or `limit: {design: …, factor: …}` or `limit: {reduction: 10 %}` or
/// `limit: {insertion-loss: 10 dB, quantity: bearing-force, bands: {from: …, to: …}}`.
#[derive(Debug, schemars::JsonSchema)]
#[schemars(untagged)]
#[allow(clippy::large_enum_variant)] // parsed once per rule; boxing buys nothing
enum RawLimit {
    Scalar(Scalar),
    Map(RawLimitMap),
}

impl<'de> Deserialize<'de> for RawLimit {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = RawLimit;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(
                    "a value with a unit (`4 mm`), or a mapping with `design:`, `reduction:` or `insertion-loss:`",
                )
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RawLimit, E> {
                Ok(RawLimit::Scalar(Scalar(v.to_string())))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RawLimit, E> {
                Ok(RawLimit::Scalar(Scalar(v.to_string())))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RawLimit, E> {
                Ok(RawLimit::Scalar(Scalar(v.to_string())))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RawLimit, E> {
                Ok(RawLimit::Scalar(Scalar(v.to_string())))
            }
            fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<RawLimit, A::Error> {
                RawLimitMap::deserialize(de::value::MapAccessDeserializer::new(map))
                    .map(RawLimit::Map)
            }
        }
        d.deserialize_any(V)
    }
}

/// Whether `s` is a kebab-case id (`rail-displacement`).
fn is_kebab(s: &str) -> bool {
    !s.is_empty()
        && s.starts_with(|c: char| c.is_ascii_lowercase())
        && !s.ends_with('-')
        && !s.contains("--")
        && s.chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')
}

const TRACKS: [TrackKind; 3] = [
    TrackKind::DirectFixation,
    TrackKind::FloatingSlab,
    TrackKind::Sleeper,
];

/// The validation context of one rule file.
struct Ctx<'a> {
    sources: &'a SourceMap,
    problems: Vec<Problem>,
    /// Entries the structural pass reported and removed (`rules[2].limit.bands`).
    removed: &'a [String],
    /// The file's display name.
    file: &'a str,
    /// Rules loaded from earlier files.
    taken: &'a [Rule],
    /// The rules of this file validated so far.
    rules: Vec<Rule>,
    /// The file's default statistic (`statistic:` at the top), else the built-in `max`.
    statistic: StatisticChoice,
}

impl Ctx<'_> {
    fn err(
        &mut self,
        code: Code,
        msg: impl Into<String>,
        span: Span,
        label: impl Into<String>,
        help: Option<String>,
    ) {
        let mut p = Problem::error(code, msg).at(self.sources, span, label);
        if let Some(h) = help {
            p = p.help(h);
        }
        self.problems.push(p);
    }

    /// The check of input text (`trackcheck::input::text`, as for design files) on the text at
    /// the dotted `path`: no control character (line breaks and tabs allowed in free text), no
    /// character that reorders or hides text. Whether it passed.
    fn text(&mut self, v: &Spanned<String>, path: &str, kind: Text) -> bool {
        match input_text::problem(path, &v.value, kind) {
            Some(p) => {
                self.err(p.code, p.message, v.span, p.label, Some(p.help));
                false
            }
            None => true,
        }
    }

    /// Whether the structural pass already reported the entry at `path`.
    fn was_removed(&self, path: &str) -> bool {
        self.removed.iter().any(|p| p == path)
    }
}

/// Parses and validates one rule file. `name` is the display name used in diagnostics and
/// reports; `taken` holds the ids of rules already loaded from earlier files.
pub fn parse_file(name: &str, text: &str, taken: &[Rule]) -> Result<Vec<Rule>, Problems> {
    let mut sources = SourceMap::new();
    let id = sources.add(name, text);
    let fail = |problems: Vec<Problem>| Problems {
        name: name.to_string(),
        problems,
    };
    let root = yaml::parse_tree(&sources, id).map_err(|p| fail(vec![p]))?;
    let r = yaml::from_tree::<RawFile>(root, &sources);
    let mut cx = Ctx {
        sources: &sources,
        problems: r.problems,
        removed: &r.removed,
        file: name,
        taken,
        rules: Vec::new(),
        statistic: StatisticChoice::default(),
    };
    if let Some(file) = r.value {
        schema(&mut cx, &file.schema);
        for (key, v, kind) in [
            ("title", &file.title, Text::Line),
            ("description", &file.description, Text::Free),
        ] {
            if let Some(v) = v {
                cx.text(v, key, kind);
            }
        }
        if let Some(s) = statistic(&mut cx, &file.statistic, StatisticFrom::File) {
            cx.statistic = s;
        }
        rule_list(&mut cx, file.rules);
    }
    cx.problems.sort_by_key(|p| p.offset);
    if cx.problems.iter().any(|p| p.is_error()) {
        return Err(fail(cx.problems));
    }
    Ok(cx.rules)
}

/// `schema:` (optional) is [`SCHEMA`].
fn schema(cx: &mut Ctx<'_>, s: &Option<Spanned<String>>) {
    if let Some(s) = s
        && s.value != SCHEMA
    {
        cx.err(
            code::SCHEMA,
            format!("unknown rule-file schema `{}`", s.value),
            s.span,
            "not supported",
            Some(format!("write `schema: {SCHEMA}` or leave it out")),
        );
    }
}

/// `rules:` (required): every valid rule goes to `cx.rules`.
fn rule_list(cx: &mut Ctx<'_>, rules: Option<Spanned<Vec<Spanned<RawRule>>>>) {
    let Some(rules) = rules else {
        if !cx.was_removed("rules") {
            cx.problems.push(
                Problem::error(code::MISSING, "the file has no `rules:` list")
                    .help("add `rules:` with one entry per rule (see docs/rule-reference.md)"),
            );
        }
        return;
    };
    for (i, raw) in rules.value.into_iter().enumerate() {
        if let Some(rule) = rule(cx, raw, &format!("rules[{i}]")) {
            cx.rules.push(rule);
        }
    }
}

/// One entry of `rules:` (`prefix` is its path, `rules[3]`), validated part by part.
fn rule(cx: &mut Ctx<'_>, raw: Spanned<RawRule>, prefix: &str) -> Option<Rule> {
    let (at, r) = (raw.span, raw.value);
    let before = cx.problems.len();
    let il = limit::insertion_loss_map(cx, &r, prefix).is_some();
    required_keys(cx, &r, il, at, prefix);
    if texts(cx, &r, prefix) {
        rule_id(cx, &r.id);
    }
    let metric = metric(cx, &r.metric, il);
    let comparison = comparison(cx, &r.comparison);
    let severity = severity(cx, &r.severity);
    let confidence = confidence(cx, &r.confidence);
    let limit = limit::limit(cx, &r, (metric, comparison), prefix);
    warn_at(cx, &r.warn_at, metric);
    let when = when(cx, &r.when);
    let own = statistic(cx, &r.statistic, StatisticFrom::Rule);
    if il && let Some(s) = &r.statistic {
        cx.err(
            code::BAD_STATISTIC,
            "an insertion-loss rule takes no statistic",
            s.span,
            "remove `statistic:`",
            Some("over realisations an insertion loss compares the levels of the mean band energy (the expected exposure) of the design and the baseline".into()),
        );
    }
    if cx.problems.len() > before {
        return None;
    }
    let statistic = match (own, il) {
        (_, true) => StatisticChoice::default(),
        (Some(s), false) => s,
        (None, false) if cx.statistic.from == StatisticFrom::File => cx.statistic.clone(),
        // The built-in default: the worst realisation.
        (None, false) => StatisticChoice::worst(bounds_above(&limit?, comparison?)),
    };
    let text = |s: &Option<Spanned<String>>| s.as_ref().map(|x| x.value.clone());
    let metric = match limit? {
        Limit::InsertionLoss { quantity, .. } => quantity.measure_id(),
        _ => metric?.id(),
    };
    Some(Rule {
        id: text(&r.id)?,
        title: text(&r.title)?,
        document: text(&r.document)?,
        clause: text(&r.clause),
        metric,
        comparison: comparison?,
        limit: limit?,
        severity: severity?,
        warn_at: r.warn_at.map(|w| w.value),
        when,
        statistic,
        confidence: confidence?,
        source: text(&r.source),
        notes: text(&r.notes),
        help: text(&r.help)?,
        file: cx.file.to_string(),
    })
}

/// The text fields of a rule by the check of input text ([`Ctx::text`]): one line for the
/// id, title, document and clause (table cells and headings), free text for the source, notes
/// and help. Whether the id passed (its kebab-case check follows).
fn texts(cx: &mut Ctx<'_>, r: &RawRule, prefix: &str) -> bool {
    let mut id_ok = true;
    for (key, v, kind) in [
        ("id", &r.id, Text::Line),
        ("title", &r.title, Text::Line),
        ("document", &r.document, Text::Line),
        ("clause", &r.clause, Text::Line),
        ("source", &r.source, Text::Free),
        ("notes", &r.notes, Text::Free),
        ("help", &r.help, Text::Free),
    ] {
        if let Some(v) = v {
            let ok = cx.text(v, &format!("{prefix}.{key}"), kind);
            id_ok &= ok || key != "id";
        }
    }
    id_ok
}

/// The keys every rule has (`metric` except for an insertion-loss limit, `il`).
fn required_keys(cx: &mut Ctx<'_>, r: &RawRule, il: bool, at: Span, prefix: &str) {
    for (key, present) in [
        ("id", r.id.is_some()),
        ("title", r.title.is_some()),
        ("document", r.document.is_some()),
        ("metric", r.metric.is_some() || il),
        ("comparison", r.comparison.is_some()),
        ("limit", r.limit.is_some()),
        ("severity", r.severity.is_some()),
        ("confidence", r.confidence.is_some()),
        ("help", r.help.is_some()),
    ] {
        if !present && !cx.was_removed(&format!("{prefix}.{key}")) {
            cx.err(
                code::MISSING,
                format!("rule is missing `{key}`"),
                at,
                format!("this rule has no `{key}`"),
                Some(format!("add `{key}:` (see docs/rule-reference.md)")),
            );
        }
    }
}

/// `id:` is kebab-case and unique across every rule file.
fn rule_id(cx: &mut Ctx<'_>, id: &Option<Spanned<String>>) {
    let Some(id) = id else { return };
    if !is_kebab(&id.value) {
        cx.err(
            code::BAD_ID,
            format!("rule id `{}` is not kebab-case", id.value),
            id.span,
            "use lower-case words joined by `-`",
            Some("for example `rail-displacement`".into()),
        );
    } else if let Some(prev) = cx.rules.iter().chain(cx.taken).find(|p| p.id == id.value) {
        let first = prev.file.clone();
        cx.err(
            code::DUPLICATE_ID,
            format!("rule id `{}` is already defined", id.value),
            id.span,
            "duplicate",
            Some(format!(
                "the first definition is in {first}; rule ids must be unique across every rule file"
            )),
        );
    }
}

/// `metric:`, a registered metric; none beside an insertion-loss limit (`il`).
fn metric(
    cx: &mut Ctx<'_>,
    m: &Option<Spanned<String>>,
    il: bool,
) -> Option<&'static dyn metrics::Metric> {
    let m = m.as_ref()?;
    if il {
        cx.err(
            code::INSERTION_LOSS_METRIC,
            "an insertion-loss rule names its quantity in the limit, not a metric",
            m.span,
            "remove `metric:`",
            Some("write `limit: {insertion-loss: 10 dB, quantity: bearing-force, bands: {from: 31.5 Hz, to: 80 Hz}}` without `metric:`".into()),
        );
        return None;
    }
    let found = metrics::find(&m.value);
    if found.is_none() {
        let help = match metrics::suggest(&m.value) {
            Some(s) => format!(
                "did you mean `{s}`? `trackcheck explain METRIC` documents each; `trackcheck rules --metrics` lists them"
            ),
            None => format!(
                "registered metrics: {}",
                metrics::METRICS
                    .iter()
                    .map(|m| m.id())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        };
        cx.err(
            code::UNKNOWN_METRIC,
            format!("unknown metric `{}`", m.value),
            m.span,
            "not a registered metric",
            Some(help),
        );
    }
    found
}

/// `comparison:`, one of `<=`, `<`, `>=`, `>`.
fn comparison(cx: &mut Ctx<'_>, c: &Option<Spanned<String>>) -> Option<Comparison> {
    let c = c.as_ref()?;
    let parsed = Comparison::parse(&c.value);
    if parsed.is_none() {
        cx.err(
            code::BAD_COMPARISON,
            format!("unknown comparison `{}`", c.value),
            c.span,
            "expected `<=`, `<`, `>=` or `>`",
            None,
        );
    }
    parsed
}

/// `severity:`, `deny` or `warn`.
fn severity(cx: &mut Ctx<'_>, s: &Option<Spanned<String>>) -> Option<Severity> {
    let s = s.as_ref()?;
    match s.value.as_str() {
        "deny" => Some(Severity::Deny),
        "warn" => Some(Severity::Warn),
        _ => {
            cx.err(
                code::BAD_SEVERITY,
                format!("unknown severity `{}`", s.value),
                s.span,
                "expected `deny` or `warn`",
                None,
            );
            None
        }
    }
}

/// `confidence:`, one of [`Confidence::ALL`].
fn confidence(cx: &mut Ctx<'_>, c: &Option<Spanned<String>>) -> Option<Confidence> {
    let c = c.as_ref()?;
    let found = Confidence::from_name(&c.value);
    if found.is_none() {
        let names: Vec<_> = Confidence::ALL
            .iter()
            .map(|x| format!("`{}`", x.as_str()))
            .collect();
        let sugg = crate::diag::suggest(&c.value, Confidence::ALL.iter().map(|x| x.as_str()))
            .map(|s| format!("did you mean `{s}`? "))
            .unwrap_or_default();
        cx.err(
            code::BAD_CONFIDENCE,
            format!("unknown source confidence `{}`", c.value),
            c.span,
            format!("expected one of {}", names.join(", ")),
            Some(format!(
                "{sugg}confirmed (read in the standard), secondary-source (read in a source quoting it), unverified (commonly quoted, not read); derived for engineering rules; project for project targets (docs/rule-reference.md)"
            )),
        );
    }
    found
}

/// Whether a limit bounds its metric from above (a reduction target is an upper limit of
/// `(1 − r)·baseline`).
fn bounds_above(limit: &Limit, comparison: Comparison) -> bool {
    match limit {
        Limit::Reduction { .. } => true,
        _ => comparison.is_upper(),
    }
}

/// `statistic:` of a rule or (as the default of its rules) of a file: a statistic, or a
/// mapping `{use, reason, confidence}`. `None` when absent or invalid (then reported).
fn statistic(
    cx: &mut Ctx<'_>,
    s: &Option<Spanned<RawStatistic>>,
    from: StatisticFrom,
) -> Option<StatisticChoice> {
    let s = s.as_ref()?;
    let (text, span, reason, confidence) = match &s.value {
        RawStatistic::Text(t) => (t.clone(), s.span, None, None),
        RawStatistic::Map(m) => {
            let Some(u) = &m.statistic else {
                cx.err(
                    code::MISSING,
                    "the statistic has no `use:`",
                    s.span,
                    "no `use:`",
                    Some("write `statistic: {use: mean+2sd, reason: …, confidence: project}`, or `statistic: mean+2sd`".into()),
                );
                return None;
            };
            if let Some(r) = &m.reason
                && !cx.text(r, "statistic.reason", Text::Free)
            {
                return None;
            }
            let confidence = match &m.confidence {
                None => None,
                c => Some(confidence(cx, c)?),
            };
            (
                u.value.clone(),
                u.span,
                m.reason.as_ref().map(|r| r.value.clone()),
                confidence,
            )
        }
    };
    match text.parse() {
        Ok(statistic) => Some(StatisticChoice {
            statistic,
            reason,
            confidence,
            from,
        }),
        Err(_) => {
            cx.err(
                code::BAD_STATISTIC,
                format!("unknown statistic `{text}`"),
                span,
                "not a statistic",
                Some(
                    "write max, mean, sd, mean+Ksd (for example mean+2sd) or pNN (for example p95); docs/rule-reference.md defines each"
                        .into(),
                ),
            );
            None
        }
    }
}

/// `warn-at:`, a utilisation in (0, 1], which a level in dB does not have.
fn warn_at(
    cx: &mut Ctx<'_>,
    w: &Option<Spanned<f64>>,
    metric: Option<&'static dyn metrics::Metric>,
) {
    let Some(w) = w else { return };
    if !(w.value > 0.0 && w.value <= 1.0) {
        cx.err(
            code::BAD_WARN_AT,
            "`warn-at` is a utilisation between 0 and 1",
            w.span,
            "expected for example 0.9",
            None,
        );
    } else if metric.is_some_and(|m| !m.unit().is_ratio_scale()) {
        cx.err(
            code::IMPOSSIBLE_COMPARISON,
            "a warning threshold needs a utilisation, and a level in dB has none",
            w.span,
            "remove `warn-at`",
            None,
        );
    }
}

/// `when:`, the conditions under which the rule applies.
fn when(cx: &mut Ctx<'_>, w: &Option<Spanned<RawWhen>>) -> Conditions {
    let mut when = Conditions::default();
    let Some(w) = w else { return when };
    if w.value.track.is_none() && w.value.speed.is_none() {
        cx.err(
            code::EMPTY_WHEN,
            "`when:` has no condition",
            w.span,
            "empty `when:`",
            Some(
                "give `track: [floating-slab, …]` and/or `speed: {min: …, max: …}`, or remove \
                 `when:` for a rule that always applies"
                    .into(),
            ),
        );
    }
    if let Some(tracks) = &w.value.track {
        if tracks.is_empty() {
            cx.err(
                code::EMPTY_WHEN,
                "`when: {track: []}` matches no track, so the rule never applies",
                w.span,
                "empty track list",
                Some(
                    "list the track kinds it applies to (`direct-fixation`, `floating-slab`, \
                     `sleeper`), or remove `track:` for every kind"
                        .into(),
                ),
            );
        }
        when.tracks = Some(tracks.iter().filter_map(|t| track(cx, t)).collect());
    }
    if let Some(s) = &w.value.speed
        && s.value.min.is_none()
        && s.value.max.is_none()
    {
        cx.err(
            code::EMPTY_WHEN,
            "`when: {speed: {}}` has neither `min` nor `max`",
            s.span,
            "empty speed range",
            Some("give `min:` and/or `max:`, for example `speed: {min: 80 km/h}`".into()),
        );
    }
    if let Some(s) = &w.value.speed {
        when.speed_min = s.value.min.map(|q| q.value.si);
        when.speed_max = s.value.max.map(|q| q.value.si);
        if let (Some(a), Some(b)) = (when.speed_min, when.speed_max)
            && a > b
        {
            cx.err(
                code::BAD_SPEED_RANGE,
                "the speed range is empty: `min` is above `max`",
                s.span,
                "min > max",
                None,
            );
        }
    }
    when
}

/// One track kind of `when: {track: […]}`.
fn track(cx: &mut Ctx<'_>, t: &Spanned<String>) -> Option<TrackKind> {
    let found = TRACKS.iter().copied().find(|k| k.as_str() == t.value);
    if found.is_none() {
        let sugg = crate::diag::suggest(&t.value, TRACKS.iter().map(|k| k.as_str()))
            .map(|s| format!("did you mean `{s}`?"));
        cx.err(
            code::BAD_TRACK,
            format!("unknown track kind `{}`", t.value),
            t.span,
            "expected `direct-fixation`, `floating-slab` or `sleeper`",
            sugg,
        );
    }
    found
}

/// Loads rule files given as `(display name, text)` in order; the first problem-bearing file
/// stops the load with its diagnostics.
pub fn load(files: &[(String, String)]) -> Result<RuleSet, Problems> {
    let mut set = RuleSet::default();
    for (name, text) in files {
        let rules = parse_file(name, text, &set.rules)?;
        set.files.push(name.clone());
        set.rules.extend(rules);
    }
    Ok(set)
}

/// The embedded default rule set (`rules/metro-elevated.yaml`).
pub fn default_rules() -> RuleSet {
    load(&[(
        super::DEFAULT_RULES_NAME.to_string(),
        super::DEFAULT_RULES.to_string(),
    )])
    .expect("the shipped rule file is valid (tested)")
}

#[cfg(test)]
mod tests;
