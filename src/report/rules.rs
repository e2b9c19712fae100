//! `trackcheck rules` and `trackcheck explain` as [`Document`]s: the rules of rule files, the
//! registered metrics, and the full documentation of one rule or metric.

use std::io;

use serde::Serialize;

use super::emit::{Document, Records, write_tagged_json};
use super::{Value, applies_to};

/// The `schema` tag of `trackcheck rules --format json` (`schemas/rule-list.schema.json`).
pub const RULE_LIST_SCHEMA: &str = "trackcheck-rule-list/1";
/// The `schema` tag of `trackcheck rules --metrics --format json`
/// (`schemas/metric-list.schema.json`).
pub const METRIC_LIST_SCHEMA: &str = "trackcheck-metric-list/1";
/// The `schema` tag of `trackcheck explain ID --format json`
/// (`schemas/explanation.schema.json`).
pub const EXPLANATION_SCHEMA: &str = "trackcheck-explanation/1";
use super::layout::{Grid, Section};
use crate::fmt;
use crate::metrics::Unit;
use crate::metrics::insertion::IlQuantity;
use crate::metrics::{METRICS, Metric};
use crate::rules::{
    Comparison, Conditions, Confidence, Limit, Rule, RuleSet, Severity, StatisticChoice,
};

/// What kind of limit a rule has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum LimitKind {
    /// A fixed value in the metric's unit.
    Absolute,
    /// A property of the design times a factor.
    Design,
    /// A required reduction against the reference design.
    Reduction,
    /// A required insertion loss against the reference design, band by band.
    InsertionLoss,
}

/// A rule's limit as JSON data, every number a [`Value`] in SI with its SI unit: the same in
/// `trackcheck rules`, `trackcheck explain` and the report's `rules[]`.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct LimitView {
    /// `absolute`, `design` (a property of the design times a factor), `reduction` (against
    /// the reference design) or `insertion-loss` (band levels against the reference design).
    pub kind: LimitKind,
    /// How the measured value must relate to the limit.
    pub comparison: Comparison,
    /// The limit: for `absolute` the value in the metric's SI unit (4 mm is `{value: 0.004,
    /// unit: m}`), for `reduction` the required fraction (unit `1`), for `insertion-loss` the
    /// required insertion loss (dB); absent for `design`, whose value is each design's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<Value>,
    /// For `design`: the property's id (`fastener.clip-force-per-seat`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub property: Option<&'static str>,
    /// For `design`: the multiplier of the property (unit `1`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub factor: Option<Value>,
    /// For `insertion-loss`: the quantity whose band levels are compared.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub quantity: Option<&'static str>,
    /// For `insertion-loss`: nominal centre of the lowest band judged (Hz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub from: Option<Value>,
    /// For `insertion-loss`: nominal centre of the highest band judged (Hz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub to: Option<Value>,
}

impl LimitView {
    /// The limit of `rule`.
    pub fn of(rule: &Rule) -> LimitView {
        let mut v = LimitView {
            kind: LimitKind::Absolute,
            comparison: rule.comparison,
            value: None,
            property: None,
            factor: None,
            quantity: None,
            from: None,
            to: None,
        };
        match rule.limit {
            Limit::Absolute { value } => {
                v.value = Some(Value::si(value, rule.unit()));
            }
            Limit::Design { property, factor } => {
                v.kind = LimitKind::Design;
                v.property = Some(property.id);
                v.factor = Some(Value::number(factor));
            }
            Limit::Reduction { fraction } => {
                v.kind = LimitKind::Reduction;
                v.value = Some(Value::fraction(fraction));
            }
            Limit::InsertionLoss {
                quantity,
                min_db,
                from_hz,
                to_hz,
            } => {
                v.kind = LimitKind::InsertionLoss;
                v.value = Some(Value::si(min_db, Unit::Decibel));
                v.quantity = Some(quantity.id());
                v.from = Some(Value::frequency(from_hz));
                v.to = Some(Value::frequency(to_hz));
            }
        }
        v
    }
}

/// The SI unit of a metric's values as the listings give it (one of [`super::SI_UNITS`]).
fn si_unit(u: Unit) -> &'static str {
    u.si_symbol()
}

/// The unit a metric's values are shown in by the text formats (`mm`, `kN`; `1` for a ratio).
fn display_unit(u: Unit) -> &'static str {
    match u.display_symbol() {
        "" => "1",
        s => s,
    }
}

/// One rule of a listing.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct RuleEntry {
    /// Id.
    pub id: String,
    /// Title.
    pub title: String,
    /// Severity.
    pub severity: &'static str,
    /// Source confidence (`UNVERIFIED` in capitals, as every format marks it).
    pub confidence: String,
    /// Metric id.
    pub metric: &'static str,
    /// The SI unit of the measured value and of the limit (`m`, `N`, `m/s²`, `1`, `dB`).
    pub unit: &'static str,
    /// The requirement in words and numbers (`≤ 4.00 mm`).
    pub requirement: String,
    /// The limit as data, in SI (`{kind: absolute, comparison: at-most, value: {value: 0.004,
    /// unit: m, text: "4.00 mm"}}`).
    pub limit: LimitView,
    /// Where the rule applies.
    pub applies_to: String,
    /// Rule file.
    pub file: String,
}

/// The rules of rule files (`trackcheck rules`).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct RuleList {
    /// The files, by display name.
    pub files: Vec<String>,
    /// Their rules, in file order.
    pub rules: Vec<RuleEntry>,
}

impl RuleList {
    /// The listing of `set`.
    pub fn new(set: &RuleSet) -> RuleList {
        RuleList {
            files: set.files.clone(),
            rules: set
                .rules
                .iter()
                .map(|r| RuleEntry {
                    id: r.id.clone(),
                    title: r.title.clone(),
                    severity: r.severity.as_str(),
                    confidence: confidence_label(r.confidence),
                    metric: r.metric,
                    unit: r.unit().si_symbol(),
                    requirement: r.requirement(),
                    limit: LimitView::of(r),
                    applies_to: applies_to(r),
                    file: r.file.clone(),
                })
                .collect(),
        }
    }
}

impl Document for RuleList {
    fn sections(&self) -> Vec<Section> {
        let rows = self
            .rules
            .iter()
            .map(|r| {
                vec![
                    r.id.clone(),
                    r.severity.to_string(),
                    r.confidence.clone(),
                    r.metric.to_string(),
                    r.requirement.clone(),
                    r.applies_to.clone(),
                ]
            })
            .collect();
        vec![Section {
            paragraphs: vec![format!("Rules from {}:", self.files.join(", "))],
            grid: Some(Grid {
                header: [
                    "rule",
                    "severity",
                    "confidence",
                    "metric",
                    "requirement",
                    "applies to",
                ]
                .map(String::from)
                .to_vec(),
                rows,
                numeric: vec![false; 6],
            }),
            closing: vec![
                "`trackcheck explain RULE` prints a rule's documentation and source.".into(),
            ],
            ..Section::default()
        }]
    }
    fn records(&self) -> Records {
        let mut t = Records::new([
            "rule",
            "title",
            "severity",
            "confidence",
            "metric",
            "requirement",
            "applies_to",
            "file",
        ]);
        for r in &self.rules {
            t.push([
                r.id.clone(),
                r.title.clone(),
                r.severity.to_string(),
                r.confidence.clone(),
                r.metric.to_string(),
                r.requirement.clone(),
                r.applies_to.clone(),
                r.file.clone(),
            ]);
        }
        t
    }
    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        write_tagged_json(RULE_LIST_SCHEMA, self, out)
    }
}

/// One measurable quantity a rule can name.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct MetricEntry {
    /// Id (`rail.displacement.max`, `insertion-loss.bearing-force`).
    pub id: &'static str,
    /// SI unit of its values, the unit of every JSON value (`m`, `N`, `m/s²`, `dB`, `1` for a
    /// ratio).
    pub unit: &'static str,
    /// The unit the text formats show its values in (`mm`, `kN`, `m/s²`, `dB`, `1`): the
    /// listing's `unit` column.
    pub display_unit: &'static str,
    /// What it is.
    pub title: String,
}

/// The registered metrics, then the insertion-loss quantities (`trackcheck rules --metrics`).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct MetricList {
    /// Every entry, registry order.
    pub metrics: Vec<MetricEntry>,
}

impl MetricList {
    /// Every metric and insertion-loss quantity.
    pub fn new() -> MetricList {
        let mut metrics: Vec<MetricEntry> = METRICS
            .iter()
            .map(|m| MetricEntry {
                id: m.id(),
                unit: si_unit(m.unit()),
                display_unit: display_unit(m.unit()),
                title: m.title().to_string(),
            })
            .collect();
        // Insertion-loss limits name a quantity, not a metric; list what they measure too.
        metrics.extend(IlQuantity::ALL.into_iter().map(|q| MetricEntry {
            id: q.measure_id(),
            unit: si_unit(Unit::Decibel),
            display_unit: display_unit(Unit::Decibel),
            title: format!(
                "{} (insertion-loss limits, `quantity: {}`)",
                q.measure_title(),
                q.id()
            ),
        }));
        MetricList { metrics }
    }
}

impl Default for MetricList {
    fn default() -> MetricList {
        MetricList::new()
    }
}

impl Document for MetricList {
    fn sections(&self) -> Vec<Section> {
        vec![Section {
            grid: Some(Grid {
                header: ["metric", "unit", "what"].map(String::from).to_vec(),
                rows: self
                    .metrics
                    .iter()
                    .map(|m| {
                        vec![
                            m.id.to_string(),
                            m.display_unit.to_string(),
                            m.title.clone(),
                        ]
                    })
                    .collect(),
                numeric: vec![false; 3],
            }),
            ..Section::default()
        }]
    }
    fn records(&self) -> Records {
        let mut t = Records::new(["metric", "unit", "what"]);
        for m in &self.metrics {
            t.push([m.id, m.display_unit, m.title.as_str()]);
        }
        t
    }
    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        write_tagged_json(METRIC_LIST_SCHEMA, self, out)
    }
}

/// What a measured value is (a metric, or an insertion loss).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct MeasureDoc {
    /// `metric`, or `insertion-loss` for a quantity insertion-loss rules measure.
    pub kind: &'static str,
    /// Id.
    pub id: &'static str,
    /// Title.
    pub title: &'static str,
    /// SI unit of its values (`m`, `N`, `m/s²`, `dB`, `1` for a ratio).
    pub unit: &'static str,
    /// The unit the text formats show its values in (`mm`, `kN`; `1` for a ratio).
    pub display_unit: &'static str,
    /// Full documentation, one paragraph per line.
    pub doc: &'static str,
}

impl MeasureDoc {
    /// A metric's documentation.
    pub fn metric(m: &dyn Metric) -> MeasureDoc {
        MeasureDoc {
            kind: "metric",
            id: m.id(),
            title: m.title(),
            unit: si_unit(m.unit()),
            display_unit: display_unit(m.unit()),
            doc: m.doc(),
        }
    }

    /// What an insertion-loss rule on `q` measures.
    pub fn insertion_loss(q: IlQuantity) -> MeasureDoc {
        MeasureDoc {
            kind: "insertion-loss",
            id: q.measure_id(),
            title: q.measure_title(),
            unit: si_unit(Unit::Decibel),
            display_unit: display_unit(Unit::Decibel),
            doc: q.measure_doc(),
        }
    }

    fn section(&self, level: u8) -> Section {
        Section {
            title: format!(
                "{} `{}`: {}",
                if self.kind == "metric" {
                    "Metric"
                } else {
                    "Measured"
                },
                self.id,
                self.title
            ),
            level,
            paragraphs: self
                .doc
                .split('\n')
                .filter(|p| !p.trim().is_empty())
                .map(String::from)
                .collect(),
            ..Section::default()
        }
    }
}

/// A rule's source confidence as every listing and the annex print it: the rule file's word
/// (`confirmed`, `secondary-source`, `derived`, `project`), `UNVERIFIED` in capitals.
pub fn confidence_label(c: Confidence) -> String {
    match c {
        Confidence::Unverified => "UNVERIFIED".to_string(),
        c => c.as_str().to_string(),
    }
}

/// What a rule's source confidence means.
pub fn confidence_meaning(c: Confidence) -> &'static str {
    match c {
        Confidence::Confirmed => "read in the standard's own text",
        Confidence::SecondarySource => {
            "read in a secondary source quoting the standard (a paper, book, vendor sheet or implementing code); the standard's text was not seen"
        }
        Confidence::Unverified => {
            "UNVERIFIED: commonly quoted, but no source for it was found; get the standard's text before relying on it"
        }
        Confidence::Derived => {
            "an engineering rule derived from physics or a product property, not a code clause"
        }
        Confidence::Project => "a requirement of the project, not a code clause",
    }
}

const RELATIVE_NOTE: &str = "Relative rule: evaluated against a reference design, by \
    `trackcheck compare` (the first design, or --baseline NAME) and by `trackcheck check DESIGN \
    --baseline REF.yaml`. The reference is not judged by the rule (against itself its reduction \
    is 0 % by definition); `trackcheck check` without --baseline skips the rule.";

const INSERTION_LOSS_NOTE: &str = "Insertion-loss rule: evaluated by `trackcheck compare` \
    against the baseline design (the first, or --baseline), band by band; the worst band of the \
    range is judged. Utilisation = 10^((required − IL)/20), the design's band amplitude over the \
    allowed one. The reference is not judged by the rule (against itself its insertion loss is \
    0 dB by definition); `trackcheck check` without --baseline, `sweep` and `tune` skip the \
    rule (no baseline).";

/// Where a rule applies, as JSON: its speeds as [`Value`]s in m/s.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct ConditionsView {
    /// Track kinds the rule applies to (`null`: all).
    pub tracks: Option<Vec<&'static str>>,
    /// Lowest train speed the rule applies to.
    pub speed_min: Option<Value>,
    /// Highest train speed the rule applies to.
    pub speed_max: Option<Value>,
}

impl ConditionsView {
    fn of(c: &Conditions) -> ConditionsView {
        ConditionsView {
            tracks: c
                .tracks
                .as_ref()
                .map(|t| t.iter().map(|k| k.as_str()).collect()),
            speed_min: c.speed_min.map(Value::speed),
            speed_max: c.speed_max.map(Value::speed),
        }
    }
}

/// A validated rule as `trackcheck explain --format json` gives it: the rule file's fields,
/// with the limit and the speed conditions as [`Value`]s in SI.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct RuleView {
    /// Stable kebab-case id.
    pub id: String,
    /// One-line title.
    pub title: String,
    /// Code document, or the basis of a derived rule.
    pub document: String,
    /// Clause, if known.
    pub clause: Option<String>,
    /// The metric's id (for an insertion-loss rule, its quantity's insertion-loss measure).
    pub metric: &'static str,
    /// The SI unit of the measured value and of an absolute limit.
    pub unit: &'static str,
    /// The limit, in SI.
    pub limit: LimitView,
    /// Severity.
    pub severity: Severity,
    /// Utilisation (measured over limit, a pure number) at or above which a passing rule
    /// warns.
    pub warn_at: Option<f64>,
    /// Where the rule applies.
    pub when: ConditionsView,
    /// The statistic judged over realisations.
    pub statistic: StatisticChoice,
    /// Source confidence.
    pub confidence: Confidence,
    /// Where the value was read.
    pub source: Option<String>,
    /// Longer notes.
    pub notes: Option<String>,
    /// How to fix a violation.
    pub help: String,
    /// Display name of the rule file.
    pub file: String,
}

impl RuleView {
    /// The view of `r`.
    pub fn of(r: &Rule) -> RuleView {
        RuleView {
            id: r.id.clone(),
            title: r.title.clone(),
            document: r.document.clone(),
            clause: r.clause.clone(),
            metric: r.metric,
            unit: r.unit().si_symbol(),
            limit: LimitView::of(r),
            severity: r.severity,
            warn_at: r.warn_at,
            when: ConditionsView::of(&r.when),
            statistic: r.statistic.clone(),
            confidence: r.confidence,
            source: r.source.clone(),
            notes: r.notes.clone(),
            help: r.help.clone(),
            file: r.file.clone(),
        }
    }
}

/// A rule's full documentation with its measured value's (`trackcheck explain RULE`).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct RuleExplanation {
    /// The rule as validated (emitters read it; the JSON gives [`RuleView`] instead).
    #[serde(skip)]
    pub rule: Rule,
    /// The rule, its numbers in SI.
    #[serde(rename = "rule")]
    pub view: RuleView,
    /// Its requirement in words and numbers.
    pub requirement: String,
    /// Where it applies.
    pub applies_to: String,
    /// What its source confidence means.
    pub confidence_meaning: &'static str,
    /// What it measures.
    pub measured: MeasureDoc,
}

/// What `trackcheck explain ID` prints.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
#[serde(tag = "explains", rename_all = "kebab-case")]
pub enum Explanation {
    /// A rule.
    Rule(Box<RuleExplanation>),
    /// A metric, or a quantity insertion-loss rules measure.
    Measure(MeasureDoc),
}

impl Explanation {
    /// The explanation of `id`: a rule of `set`, a registered metric, or an insertion-loss
    /// quantity's measure id; `None` when nothing has that id.
    pub fn find(set: &RuleSet, id: &str) -> Option<Explanation> {
        if let Some(r) = set.find(id) {
            let measured = match (r.metric(), r.insertion_loss()) {
                (Some(m), _) => MeasureDoc::metric(m),
                (None, Some(q)) => MeasureDoc::insertion_loss(q),
                (None, None) => unreachable!("a rule measures a metric or an insertion loss"),
            };
            return Some(Explanation::Rule(Box::new(RuleExplanation {
                requirement: if r.insertion_loss().is_some() {
                    r.requirement()
                } else {
                    format!("{} {}", r.measure_title(), r.requirement())
                },
                applies_to: applies_to(r),
                confidence_meaning: confidence_meaning(r.confidence),
                measured,
                view: RuleView::of(r),
                rule: r.clone(),
            })));
        }
        if let Some(m) = crate::metrics::find(id) {
            return Some(Explanation::Measure(MeasureDoc::metric(m)));
        }
        IlQuantity::ALL
            .into_iter()
            .find(|q| q.measure_id() == id)
            .map(|q| Explanation::Measure(MeasureDoc::insertion_loss(q)))
    }
}

impl RuleExplanation {
    fn fields(&self) -> Vec<(String, String)> {
        let r = &self.rule;
        let mut f = vec![
            ("Requirement".to_string(), self.requirement.clone()),
            ("Document".into(), r.document.clone()),
        ];
        if let Some(c) = &r.clause {
            f.push(("Clause".into(), c.clone()));
        }
        f.push(("Severity".into(), r.severity.as_str().into()));
        if let Some(w) = r.warn_at {
            f.push((
                "Warns at".into(),
                format!("utilisation ≥ {}", fmt::utilisation(w)),
            ));
        }
        f.push(("Applies to".into(), self.applies_to.clone()));
        f.push((
            "Confidence".into(),
            format!("{} ({})", r.confidence.as_str(), self.confidence_meaning),
        ));
        f.push(("Rule file".into(), r.file.clone()));
        for (label, text) in [
            ("Source", r.source.as_deref()),
            ("Notes", r.notes.as_deref()),
            ("Help", Some(r.help.as_str())),
        ] {
            if let Some(t) = text {
                f.push((label.into(), t.to_string()));
            }
        }
        f
    }

    fn paragraphs(&self) -> Vec<String> {
        let r = &self.rule;
        if !r.is_relative() {
            return Vec::new();
        }
        vec![
            if r.insertion_loss().is_some() {
                INSERTION_LOSS_NOTE
            } else {
                RELATIVE_NOTE
            }
            .to_string(),
        ]
    }
}

impl Document for Explanation {
    fn sections(&self) -> Vec<Section> {
        match self {
            Explanation::Rule(e) => vec![
                Section {
                    title: format!("{} — {}", e.rule.id, e.rule.title),
                    level: 1,
                    fields: e.fields(),
                    paragraphs: e.paragraphs(),
                    ..Section::default()
                },
                e.measured.section(2),
            ],
            Explanation::Measure(m) => vec![m.section(1)],
        }
    }
    /// One row per field (`field`, `value`).
    fn records(&self) -> Records {
        let mut t = Records::new(["field", "value"]);
        let measure = |t: &mut Records, m: &MeasureDoc| {
            t.push(["measured", m.id]);
            t.push(["measured title", m.title]);
            t.push(["unit", m.display_unit]);
            t.push(["documentation", m.doc]);
        };
        match self {
            Explanation::Rule(e) => {
                t.push(["rule".to_string(), e.rule.id.clone()]);
                t.push(["title".to_string(), e.rule.title.clone()]);
                for (label, value) in e.fields() {
                    t.push([label.to_lowercase(), value]);
                }
                measure(&mut t, &e.measured);
            }
            Explanation::Measure(m) => measure(&mut t, m),
        }
        t
    }
    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        write_tagged_json(EXPLANATION_SCHEMA, self, out)
    }
}
