//! The report: plain serde data built once from an evaluation, and the one output system every
//! command prints through.
//!
//! [`Report`] holds everything any format shows, with every number already formatted by
//! [`fmt`] (each [`Value`] carries its number in the report unit and its text), so the
//! emitters only lay text out and cannot disagree on digits. Same input → byte-identical
//! output: the report holds no maps, no timestamps and no paths other than those given.
//!
//! [`emit`] holds the output system: a [`Document`] (the report, and the documents of `solve`
//! ([`solve`]), `verify` ([`verify`]), `rules` and `explain` ([`rules`]), sweeps and tunes
//! (`crate::sweep::report`)) gives layout sections ([`layout`]), a CSV table and JSON; a
//! [`Format`] picks the [`Emitter`] ([`table`], [`markdown`], [`html`], [`latex`], CSV, JSON).

pub mod csv;
pub mod emit;
pub mod estimate;
pub mod github;
pub mod html;
pub mod junit;
pub mod latex;
pub mod layout;
pub mod markdown;
pub mod rules;
pub mod solve;
pub mod table;
pub mod verify;

pub use emit::{Detail, Document, Emitter, Format, Records, Style};

use serde::{Deserialize, Serialize};

use crate::fmt;
use crate::metrics::insertion::IlQuantity;
use crate::metrics::stats::{self, OverRealisations, Statistic};
use crate::metrics::{
    self, ACCELERATION_LEVEL_REFERENCE, FORCE_LEVEL_REFERENCE_N, Location, Measured, Unit,
};
use crate::model::Design;
use crate::rules::eval::{Evaluation, Finding, InsertionLoss, Status, Verdict};
use crate::rules::{Confidence, Limit, Rule, RuleSet, Severity, StatisticChoice};
use crate::solve::Solution;

/// The `schema` tag of the report's JSON (described by `schemas/report.schema.json`).
pub const SCHEMA: &str = "trackcheck-report/1";

/// A column or row heading for a rule: its title and, when the values have one, their unit
/// (`Max fastener uplift (kN)`). Every emitter that labels values by rule uses it.
pub fn heading(title: &str, unit: &str) -> String {
    if unit.is_empty() {
        title.to_string()
    } else {
        format!("{title} ({unit})")
    }
}

/// Which command produced the report.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// `trackcheck check`: one design (with `--baseline`, judged against a reference).
    Check,
    /// `trackcheck compare`: several designs ranked, against a reference for relative rules.
    Compare,
}

/// A number in a report unit with its formatted text. As JSON it is SI, in every command:
/// `{value: 0.00501, unit: "m", text: "5.01 mm"}`, `{value: 33.3333, unit: "m/s", text:
/// "120 km/h"}` (the number in SI to six significant figures, its SI unit from [`SI_UNITS`],
/// and the text every other format shows).
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    /// The number in `unit` (six significant figures).
    pub value: f64,
    /// The report unit (`mm`, `kN`, `m/s²`, `dB`, or empty for ratios).
    pub unit: &'static str,
    /// The text every format shows.
    pub text: String,
    /// The number in SI (six significant figures): the JSON `value`.
    pub si: f64,
    /// The SI unit (one of [`SI_UNITS`]: `m`, `N`, `m/s²`, `dB`, `m/s`, `Hz`, `s`, `1` for a
    /// pure number): the JSON `unit`.
    pub si_unit: &'static str,
}

impl Serialize for Value {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut m = s.serialize_struct("Value", 3)?;
        m.serialize_field("value", &self.si)?;
        m.serialize_field("unit", self.si_unit)?;
        m.serialize_field("text", &self.text)?;
        m.end()
    }
}

impl schemars::JsonSchema for Value {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "value".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "A number in SI (`value`, six significant figures) with its SI unit (`unit`: m, N, m/s², dB, m/s, Hz, s, rad/m, or 1 for a pure number: a ratio, a fraction, a factor) and the text the other formats show (`text`, in the report unit: `5.01 mm`, `120 km/h`, `12.7 %`).",
            "type": "object",
            "properties": {
                "value": {"type": "number"},
                "unit": {"enum": SI_UNITS},
                "text": {"type": "string"}
            },
            "required": ["value", "unit", "text"],
            "additionalProperties": false
        })
    }
}

/// Every SI unit a [`Value`] of any command's JSON carries: metric and limit dimensions, speed,
/// frequency, time, and `1` for a pure number (a ratio, a fraction, a factor).
pub const SI_UNITS: [&str; 9] = ["m", "N", "m/s²", "dB", "1", "m/s", "Hz", "s", "rad/m"];

impl Value {
    /// A value with its SI number `si` in `si_unit` (one of [`SI_UNITS`]), shown as `text`
    /// (whose number is `shown` in the report unit `unit`).
    fn with(si: f64, si_unit: &'static str, shown: f64, unit: &'static str, text: String) -> Value {
        debug_assert!(SI_UNITS.contains(&si_unit), "{si_unit}");
        Value {
            value: fmt::round_sig(shown, 6),
            unit,
            text,
            si: fmt::round_sig(si, 6),
            si_unit,
        }
    }

    /// A train speed given in m/s, shown in km/h (`120 km/h`; JSON `33.3333 m/s`).
    pub fn speed(m_per_s: f64) -> Value {
        Value::with(m_per_s, "m/s", m_per_s * 3.6, "km/h", fmt::speed(m_per_s))
    }

    /// A frequency in Hz (`31.5 Hz`).
    pub fn frequency(hz: f64) -> Value {
        Value::with(hz, "Hz", hz, "Hz", fmt::frequency(hz))
    }

    /// A fraction, shown as a percentage (`0.127`, `12.7 %`).
    pub fn fraction(f: f64) -> Value {
        Value::with(f, "1", f * 100.0, "%", fmt::percent(f))
    }

    /// A time in s (`0.000313 s`).
    pub fn time(s: f64) -> Value {
        Value::with(s, "s", s, "s", format!("{} s", fmt::number(s)))
    }

    /// A pure number (a factor), shown as written (`0.5`).
    pub fn number(x: f64) -> Value {
        Value::with(x, "1", x, "", fmt::number(x))
    }

    /// A value given in SI for a metric of dimension `unit`.
    pub fn si(si: f64, unit: Unit) -> Value {
        let v = unit.to_display(si);
        Value {
            value: fmt::round_sig(v, 6),
            unit: unit.display_symbol(),
            text: fmt::quantity(v, unit),
            si: fmt::round_sig(si, 6),
            si_unit: unit.si_symbol(),
        }
    }
}

/// One design's line in the ranking (or the reference's, shown apart).
#[derive(Debug, Clone, Serialize)]
pub struct DesignRow {
    /// 1 = best; `None` for the reference, which is not ranked.
    pub rank: Option<usize>,
    /// Design name.
    pub name: String,
    /// The design file as given on the command line.
    pub file: String,
    /// Description from the design file.
    pub description: Option<String>,
    /// Track kind.
    pub track: &'static str,
    /// Train speed (`null` under a load-case file, whose speeds `load_cases.speeds` lists).
    pub speed: Option<Value>,
    /// Fastener type.
    pub fastener: String,
    /// Clip installation force per rail seat.
    pub clip_force_per_seat: Option<Value>,
    /// Whether this is the reference (baseline) of the relative rules: judged on the absolute
    /// rules for information, not ranked, and not gated unless `judged`.
    pub reference: bool,
    /// Whether the verdict sets the exit status (every candidate; the reference only under
    /// `--judge-baseline`).
    pub judged: bool,
    /// Verdict.
    pub verdict: Verdict,
    /// Verdict as shown (`PASS`, `PASS (warnings)`, `FAIL`).
    pub verdict_label: &'static str,
    /// Ids of the rules that fail the design.
    pub failed: Vec<String>,
    /// Ids of the rules that warn.
    pub warnings: Vec<String>,
    /// Largest utilisation over the judged rules.
    pub worst_utilisation: Option<f64>,
    /// Its text (`0.97`, or `—`).
    pub worst_utilisation_text: String,
    /// The rule with the largest utilisation.
    pub worst_rule: Option<String>,
}

/// One rule as the report describes it.
#[derive(Debug, Clone, Serialize)]
pub struct RuleRow {
    /// Id.
    pub id: String,
    /// Title.
    pub title: String,
    /// Code document or basis.
    pub document: String,
    /// Clause.
    pub clause: Option<String>,
    /// Metric id.
    pub metric: &'static str,
    /// Metric title.
    pub metric_title: &'static str,
    /// The SI unit of the rule's measured value and limit (the metric's: `m`, `N`, `m/s²`,
    /// `1`; `dB` for an insertion-loss rule), one of [`SI_UNITS`].
    pub unit: &'static str,
    /// The rule's title with the unit of its value in the ranking ([`heading`]: the metric's
    /// report unit, `%` for a reduction rule), for table headings.
    pub heading: String,
    /// The requirement in words and numbers (`≤ 4.00 mm`).
    pub requirement: String,
    /// The limit as data, every number a [`Value`] in SI (`{kind: absolute, comparison:
    /// at-most, value: {value: 0.004, unit: m, text: "4.00 mm"}}`).
    pub limit: rules::LimitView,
    /// Severity.
    pub severity: Severity,
    /// Warning threshold on utilisation.
    pub warn_at: Option<f64>,
    /// Source confidence.
    pub confidence: Confidence,
    /// Whether the limit is unverified (marked in every format).
    pub unverified: bool,
    /// Where the rule applies (`all designs`, `floating-slab track`).
    pub applies_to: String,
    /// Source of the value.
    pub source: Option<String>,
    /// Notes.
    pub notes: Option<String>,
    /// How to fix a violation.
    pub help: String,
    /// Rule file.
    pub file: String,
    /// Number of designs the rule was judged for (0: it never applied).
    pub judged: usize,
    /// The statistic the rule judges over realisations, when a design of the report has
    /// realisations of a random irregularity (left out of JSON otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub statistic: Option<StatisticChoice>,
}

/// A relative rule's comparison with the baseline.
#[derive(Debug, Clone, Serialize)]
pub struct ReductionRow {
    /// Achieved reduction, fraction (JSON: a [`Value`] of unit `1`, text `12.7 %`).
    #[serde(serialize_with = "fraction_value")]
    pub achieved: f64,
    /// Its text (`12.7 %`).
    #[serde(skip)]
    pub achieved_text: String,
    /// Required reduction text (`10.0 %`).
    #[serde(skip)]
    pub required_text: String,
    /// The required reduction, a fraction (unit `1`, text `10.0 %`).
    pub required: Value,
    /// The baseline's value.
    pub baseline_value: Value,
}

/// A fraction as the JSON [`Value`] of unit `1` ([`Value::fraction`]).
fn fraction_value<S: serde::Serializer>(f: &f64, s: S) -> Result<S::Ok, S::Error> {
    Value::fraction(*f).serialize(s)
}

/// An insertion-loss rule's worst band against the baseline.
#[derive(Debug, Clone, Serialize)]
pub struct InsertionLossRow {
    /// The smallest insertion loss over the rule's bands.
    pub worst: Value,
    /// Nominal centre of the band where it occurs (`31.5 Hz`).
    pub worst_band: Value,
    /// The required insertion loss.
    pub required: Value,
    /// The rule's band range (`31.5–80 Hz`).
    pub bands_text: String,
    /// Bands judged (both designs have energy in them).
    pub bands_judged: usize,
}

/// The design value a failure's help suggests changing: its key and its line in the design
/// file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fix {
    /// The key path in the design file (`support.stiffness`).
    pub key: &'static str,
    /// Its line in the design file, from 1 (`None`: the file does not set it, nor extends a
    /// preset; filled in by the caller that can read the file, [`Report::locate_fixes`]).
    pub line: Option<usize>,
}

/// The design key whose value the help of a rule on `metric` suggests changing first (the
/// shipped rules' help texts: supports for deflection and bearing force, clip force for
/// uplift, girder mass for deck acceleration and bearing uplift, the irregularity for wheel
/// unloading).
pub fn fix_key(metric: &str) -> Option<&'static str> {
    Some(match metric {
        "track.deflection.max" | "rail.displacement.max" | "slab.displacement.max" => {
            "support.stiffness"
        }
        "bearing.reaction.max" | "insertion-loss.bearing-force" => "support.stiffness",
        "fastener.uplift.max" => "fastener.clip-force",
        "fastener.force.max" => "fastener.stiffness",
        "girder.acceleration.max" | "girder.acceleration.max-en1990" => "girder.mass",
        "insertion-loss.girder-acceleration" => "support.stiffness",
        "bearing.reaction.min-with-dead-load" => "girder.mass",
        "wheel.unloading-rate.max" | "wheel.force.max" => "irregularity",
        _ => return None,
    })
}

/// Where a value occurs, as data: `{item: wheel, index: 16, x: 0.32, t: 0.519}` (SI: m, s, Hz).
#[derive(Debug, Clone, PartialEq, Serialize, schemars::JsonSchema)]
pub struct Place {
    /// What (`wheel`, `fastener`, `left bearing`, `girder mid-span`).
    pub item: String,
    /// Its number, for numbered items (wheels, fasteners, supports), from 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub index: Option<u32>,
    /// Position in the span, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<f64>,
    /// Time, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
    /// One-third-octave band centre, Hz.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_hz: Option<f64>,
}

impl Place {
    /// The place of a metric's location: a trailing number of the item is its index.
    pub fn of(l: &Location) -> Place {
        let (item, index) = match l.item.rsplit_once(' ') {
            Some((head, n)) if n.parse::<u32>().is_ok() => (head.to_string(), n.parse().ok()),
            _ => (l.item.clone(), None),
        };
        Place {
            item,
            index,
            x: l.position_m.map(|x| fmt::round_sig(x, 6)),
            t: l.time_s.map(|t| fmt::round_sig(t, 6)),
            band_hz: l.band_hz,
        }
    }
}

/// One rule judged for one design.
#[derive(Debug, Clone, Serialize)]
pub struct FindingRow {
    /// Rule id.
    pub rule: String,
    /// Design name.
    pub design: String,
    /// Design rank (`None`: the reference).
    pub rank: Option<usize>,
    /// Outcome.
    pub status: Status,
    /// Effect on the verdict: `fail`, `warning`, `ok`, `skipped` or `reference`.
    pub effect: &'static str,
    /// One-character mark: `✗` fail, `!` warning, `✓` ok, `–` skipped, `=` reference.
    pub mark: &'static str,
    /// Measured value.
    pub measured: Option<Value>,
    /// Limit the value was compared with.
    pub limit: Option<Value>,
    /// Where a limit taken from the design comes from (`WJ-7B clip force per rail seat`).
    pub limit_basis: Option<String>,
    /// Utilisation.
    pub utilisation: Option<f64>,
    /// Its text (`0.90`, `—`).
    pub utilisation_text: String,
    /// Margin to the limit (positive: the rule holds).
    pub margin: Option<Value>,
    /// Relative rules: the comparison with the baseline.
    pub reduction: Option<ReductionRow>,
    /// Insertion-loss rules: the worst band (left out of JSON for other rules).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub insertion_loss: Option<InsertionLossRow>,
    /// Where the value occurs (over realisations: in the realisation nearest the statistic).
    pub at: Option<String>,
    /// Where the value occurs, as data.
    pub location: Option<Place>,
    /// The design value the rule's help suggests changing first, and its line in the design
    /// file (failures and warnings only).
    pub fix: Option<Fix>,
    /// Why skipped, or why the design is the rule's reference.
    pub reason: Option<String>,
    /// One sentence stating both numbers.
    pub message: String,
    /// Over the realisations of a random irregularity: the statistic `measured` is and the
    /// number of realisations (left out of JSON for a deterministic irregularity).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub statistic: Option<StatisticRow>,
    /// Under a load-case file: the load case this finding is judged on, its worst (left out
    /// of JSON without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub governing: Option<GoverningCase>,
}

impl FindingRow {
    /// What the value is judged on, in words, for the formats that print a finding as text
    /// (the terminal's failures, JUnit, GitHub annotations): the governing load case under a
    /// load-case file (`112 km/h, german-low, mean+2sd of 20 realisations`), else the
    /// statistic over the design's own realisations (`mean+2sd of 20 realisations`).
    pub fn judged_on(&self) -> Option<&str> {
        self.governing
            .as_ref()
            .map(|g| g.text.as_str())
            .or(self.statistic.as_ref().map(|s| s.text.as_str()))
    }
}

/// The load case a finding is judged on (its worst), as reports name it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoverningCase {
    /// Train speed.
    pub speed: Value,
    /// Irregularity case name.
    pub irregularity: String,
    /// For a random irregularity: the statistic over its realisations the finding is judged
    /// on (`mean+2sd`, `p95`, `max`), the rule's own. `None` for the case of the metric tables,
    /// whose values are each metric's most severe realisation.
    pub statistic: Option<String>,
    /// For a random irregularity: the number of realisations.
    pub realisations: Option<usize>,
    /// `144 km/h, paper-sine`, or `144 km/h, german-low, mean+2sd of 20 realisations`.
    pub text: String,
}

/// One load case of a load-case file, as the pipeline passes it to [`build`].
#[derive(Debug, Clone, PartialEq)]
pub struct CaseLabel {
    /// Train speed, m/s.
    pub speed: f64,
    /// Irregularity case name.
    pub irregularity: String,
    /// For a random irregularity: the number of realisations.
    pub realisations: Option<usize>,
}

impl CaseLabel {
    /// The case as reports name it, judged on `statistic` (a finding's, over the
    /// realisations of a random irregularity).
    pub fn governing(&self, statistic: Option<&str>) -> GoverningCase {
        let speed = Value::speed(self.speed);
        let mut text = format!("{}, {}", speed.text, self.irregularity);
        let statistic = self.realisations.and(statistic);
        match (statistic, self.realisations) {
            (Some(s), Some(n)) => text.push_str(&format!(", {s} of {n} realisations")),
            (None, Some(n)) => text.push_str(&format!(", {n} realisations")),
            _ => {}
        }
        GoverningCase {
            speed,
            irregularity: self.irregularity.clone(),
            statistic: statistic.map(str::to_string),
            realisations: self.realisations,
            text,
        }
    }
}

/// The load cases of a run under a load-case file (`--cases`), for [`build`].
#[derive(Debug, Clone, PartialEq)]
pub struct LoadCases {
    /// The file as the user named it.
    pub file: String,
    /// Its name.
    pub name: String,
    /// Speeds, m/s.
    pub speeds: Vec<f64>,
    /// Irregularity case names.
    pub irregularities: Vec<String>,
    /// The file's train, if it replaces the designs'.
    pub train: Option<String>,
    /// Every load case, by index.
    pub labels: Vec<CaseLabel>,
    /// The load case governing each finding of the evaluation (same order).
    pub governing: Vec<usize>,
    /// The load case of the designs and solutions given to [`build`] (metric and band tables).
    pub shown: usize,
}

/// The load cases as the report states them.
#[derive(Debug, Clone, Serialize)]
pub struct CasesSummary {
    /// The load-case file.
    pub file: String,
    /// Its name.
    pub name: String,
    /// The speeds (`40, 48, …, 144 km/h`).
    pub speeds: Vec<Value>,
    /// Irregularity case names.
    pub irregularities: Vec<String>,
    /// The train of the file, if it replaces the designs'.
    pub train: Option<String>,
    /// Load cases per design.
    pub cases: usize,
    /// The load case of the metric and band tables and the figures.
    pub shown: GoverningCase,
    /// One sentence: what was solved and how the verdict combines the cases.
    pub text: String,
}

/// The statistic a value is, over the realisations of a random irregularity.
#[derive(Debug, Clone, Serialize)]
pub struct StatisticRow {
    /// The statistic (`max`, `mean`, `sd`, `mean+2sd`, `p95`).
    pub statistic: String,
    /// Number of realisations.
    pub realisations: usize,
    /// Both in words (`mean+2sd of 20 realisations`): shown beside the value.
    pub text: String,
    /// Each realisation's value, in realisation order.
    pub values: Vec<Value>,
    /// The realisation (from 1) whose value is nearest the statistic: `at` is its location.
    pub nearest: usize,
}

impl StatisticRow {
    fn new(o: &OverRealisations, unit: Unit) -> StatisticRow {
        StatisticRow {
            statistic: o.statistic.to_string(),
            realisations: o.n(),
            text: format!("{} of {} realisations", o.statistic, o.n()),
            values: o.values.iter().map(|&v| Value::si(v, unit)).collect(),
            nearest: o.nearest + 1,
        }
    }
}

/// One metric for every design.
#[derive(Debug, Clone, Serialize)]
pub struct MetricRow {
    /// Metric id.
    pub id: &'static str,
    /// Title.
    pub title: &'static str,
    /// Values in ranked design order.
    pub values: Vec<MetricCell>,
}

/// One metric's value for one design.
#[derive(Debug, Clone, Serialize)]
pub struct MetricCell {
    /// Design name.
    pub design: String,
    /// The value, if the metric exists for the design (over the realisations of a random
    /// irregularity: the most severe, see `statistic`).
    pub value: Option<Value>,
    /// Where it occurs, in words.
    pub at: Option<String>,
    /// Where it occurs, as data (in the realisation nearest the statistic).
    pub location: Option<Place>,
    /// Why there is no value.
    pub unavailable: Option<&'static str>,
    /// Over the realisations of a random irregularity: the statistic of the value and the
    /// number of realisations, every realisation's value and their summary statistics (left out
    /// of JSON for a deterministic irregularity).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub statistic: Option<MetricStatistics>,
}

/// A metric over the realisations of one design: the statistic of the cell's value, then the
/// summary statistics of every realisation's value.
#[derive(Debug, Clone, Serialize)]
pub struct MetricStatistics {
    /// The statistic the cell's value is, the most severe realisation (`max`, or `p0`, the
    /// smallest, for a metric whose smaller values are the more severe), with the number of
    /// realisations and every realisation's value.
    pub of: StatisticRow,
    /// The largest value.
    pub max: Value,
    /// The smallest value.
    pub min: Value,
    /// The mean over the realisations.
    pub mean: Value,
    /// Their sample standard deviation.
    pub sd: Value,
    /// `mean + 2·sd`.
    pub mean_plus_2sd: Value,
    /// `mean − 2·sd`.
    pub mean_minus_2sd: Value,
    /// The 5 % sample quantile (linear interpolation between order statistics).
    pub p5: Value,
    /// The 95 % sample quantile.
    pub p95: Value,
}

/// The summary statistics of [`MetricStatistics`], in its order: JSON key, column heading and
/// the statistic.
pub const SUMMARY_STATISTICS: [(&str, Statistic); 8] = [
    ("max", Statistic::Max),
    ("min", Statistic::Quantile(0.0)),
    ("mean", Statistic::Mean),
    ("sd", Statistic::Sd),
    ("mean+2sd", Statistic::MeanPlusSd(2.0)),
    ("mean-2sd", Statistic::MeanPlusSd(-2.0)),
    ("p5", Statistic::Quantile(0.05)),
    ("p95", Statistic::Quantile(0.95)),
];

impl MetricStatistics {
    /// The summary statistics in the order of [`SUMMARY_STATISTICS`].
    pub fn summary(&self) -> [&Value; 8] {
        [
            &self.max,
            &self.min,
            &self.mean,
            &self.sd,
            &self.mean_plus_2sd,
            &self.mean_minus_2sd,
            &self.p5,
            &self.p95,
        ]
    }
}

/// One-third-octave band levels of one quantity, bands as rows, designs as columns.
#[derive(Debug, Clone, Serialize)]
pub struct BandTable {
    /// What (`left bearing force`).
    pub quantity: String,
    /// dB reference (`dB re (1 N)²·s`).
    pub reference: String,
    /// Design names, ranked order.
    pub designs: Vec<String>,
    /// Bands.
    pub rows: Vec<BandRow>,
}

/// One band of a [`BandTable`].
#[derive(Debug, Clone, Serialize)]
pub struct BandRow {
    /// Nominal centre (`31.5 Hz`; the JSON's only form of it).
    pub band: Value,
    /// Nominal centre, Hz.
    #[serde(skip)]
    pub band_hz: f64,
    /// Its text.
    #[serde(skip)]
    pub band_text: String,
    /// Level per design (None: no energy in the band or no such quantity).
    pub levels: Vec<Option<Value>>,
}

/// The reference design of the relative rules.
#[derive(Debug, Clone, Serialize)]
pub struct Reference {
    /// Its name.
    pub design: String,
    /// Its file.
    pub file: String,
    /// How it was chosen: `--baseline` or `first design`.
    pub chosen: &'static str,
    /// Whether its verdict sets the exit status (`--judge-baseline`).
    pub judged: bool,
    /// What the reader must know about it, in one paragraph (the report's first lines).
    pub note: String,
}

/// How the reference design of a plan was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BaselineChoice {
    /// Named: `--baseline`.
    Named,
    /// By default: the first design, because the rules have relative rules.
    #[default]
    First,
}

/// Everything a report shows.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// `trackcheck-report/1` ([`SCHEMA`]).
    pub schema: &'static str,
    /// Which command.
    pub kind: Kind,
    /// `trackcheck <version>`.
    pub tool: String,
    /// Headline.
    pub title: String,
    /// Rule files, by display name.
    pub rule_files: Vec<String>,
    /// The reference design of the relative rules (not ranked), if any.
    pub reference: Option<Reference>,
    /// Designs: the candidates best first, then the reference.
    pub designs: Vec<DesignRow>,
    /// Rules, in file order.
    pub rules: Vec<RuleRow>,
    /// Findings by rule (file order), then design (ranked order, the reference last).
    pub findings: Vec<FindingRow>,
    /// Every registered metric for every design.
    pub metrics: Vec<MetricRow>,
    /// One-third-octave band levels.
    pub bands: Vec<BandTable>,
    /// Insertion loss against the baseline (`compare` only): one table per quantity, levels
    /// holding `baseline − design` in dB.
    pub insertion_loss: Vec<BandTable>,
    /// How the ranking was made, then one line per design.
    pub ranking: Vec<String>,
    /// Notes every reader must see (per-seat forces, dead load, unverified limits, baseline).
    pub notes: Vec<String>,
    /// Process exit code: 0 every judged design passes, 1 one fails.
    pub exit_code: u8,
    /// Failures (fail findings) of the judged designs.
    pub failures: usize,
    /// Warnings of the judged designs.
    pub warnings: usize,
    /// The outcome in one line, with the exit status.
    pub summary: String,
    /// Under a load-case file: its speeds and cases (left out of JSON without one).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_cases: Option<CasesSummary>,
}

impl Report {
    /// The findings of one rule, in ranked design order.
    pub fn findings_of<'a>(&'a self, rule: &'a str) -> impl Iterator<Item = &'a FindingRow> + 'a {
        self.findings.iter().filter(move |f| f.rule == rule)
    }
    /// The finding of a rule for a design.
    pub fn finding(&self, rule: &str, design: &str) -> Option<&FindingRow> {
        self.findings
            .iter()
            .find(|f| f.rule == rule && f.design == design)
    }
    /// Fills in the line of every failure's [`Fix`] with `line_of(design file, key)`.
    pub fn locate_fixes(&mut self, line_of: &dyn Fn(&str, &str) -> Option<usize>) {
        let files: Vec<(String, String)> = self
            .designs
            .iter()
            .map(|d| (d.name.clone(), d.file.clone()))
            .collect();
        for f in &mut self.findings {
            if let Some(fix) = &mut f.fix
                && let Some((_, file)) = files.iter().find(|(n, _)| *n == f.design)
            {
                fix.line = line_of(file, fix.key);
            }
        }
    }
    /// The ranked candidates, best first.
    pub fn candidates(&self) -> impl Iterator<Item = &DesignRow> {
        self.designs.iter().filter(|d| !d.reference)
    }
    /// The design row of a name.
    pub fn design(&self, name: &str) -> Option<&DesignRow> {
        self.designs.iter().find(|d| d.name == name)
    }
    /// The rule row of an id.
    pub fn rule(&self, id: &str) -> Option<&RuleRow> {
        self.rules.iter().find(|r| r.id == id)
    }
    /// The failures and warnings of the judged designs, in report order (rule, then rank).
    pub fn problems(&self) -> impl Iterator<Item = &FindingRow> {
        self.findings.iter().filter(|f| {
            (f.effect == "fail" || f.effect == "warning")
                && self.design(&f.design).is_some_and(|d| d.judged)
        })
    }
}

/// The note on fastener forces that every report carries.
pub const NOTE_FASTENER: &str = "Fastener forces: the model merges both rails, so a modelled \
    fastener force acts on the pair of rail seats at one sleeper position. Values per rail seat \
    are half the modelled force; they are what is compared with a clip's installation force, \
    which is given per seat.";
/// The note on dead load.
pub const NOTE_DEAD_LOAD: &str = "Bearing reactions are train-induced (dead load not \
    included), except `bearing.reaction.min-with-dead-load`, which adds the dead-load reaction \
    of girder, slabs and rails: their weight per length × span / 2 per bearing, from the \
    design's masses (g = 9.81 m/s²).";
/// How designs are ranked.
pub const RANKING_RULE: &str = "Ranked by verdict first (pass, then pass with warnings, then \
    fail), then by the number of failing rules, then by worst utilisation (the largest \
    demand/limit ratio over every judged rule; lower is better), then input order.";

fn location_text(l: &Location) -> String {
    l.text()
}

/// Where the rule applies, in words (`floating-slab track`).
pub fn applies_to(rule: &Rule) -> String {
    let mut parts = Vec::new();
    if let Some(t) = &rule.when.tracks {
        let names: Vec<_> = t.iter().map(|k| k.as_str()).collect();
        parts.push(format!("{} track", names.join(", ")));
    }
    match (rule.when.speed_min, rule.when.speed_max) {
        (Some(a), Some(b)) => parts.push(format!("{} to {}", fmt::speed(a), fmt::speed(b))),
        (Some(a), None) => parts.push(format!("from {}", fmt::speed(a))),
        (None, Some(b)) => parts.push(format!("up to {}", fmt::speed(b))),
        (None, None) => {}
    }
    if parts.is_empty() {
        "all designs".into()
    } else {
        parts.join(", ")
    }
}

fn source_tag(rule: &Rule) -> String {
    let mut s = rule.document.clone();
    if let Some(c) = &rule.clause {
        s.push_str(&format!(", {c}"));
    }
    if rule.confidence == Confidence::Unverified {
        s.push_str("; UNVERIFIED limit");
    }
    s
}

/// One sentence stating both numbers of a finding, and the rule's source.
fn message(rule: &Rule, f: &Finding, design: &Design, baseline: Option<&str>) -> String {
    let unit = rule.unit();
    let title = rule.measure_title();
    if f.status == Status::Reference {
        return format!(
            "{}: {} is the reference; the rule compares the other designs with it",
            rule.id, design.name
        );
    }
    let (Some(m), Some(limit)) = (&f.measured, f.limit) else {
        return format!(
            "{}: skipped, {}",
            rule.id,
            f.reason.as_deref().unwrap_or("not judged")
        );
    };
    let q = |si: f64| fmt::quantity(unit.to_display(si), unit);
    let verb = if f.status == Status::Fail {
        if rule.comparison.is_upper() {
            "exceeds"
        } else {
            "is below"
        }
    } else {
        rule.comparison.pretty()
    };
    let util = f
        .utilisation
        .map(|u| format!("; utilisation {}", fmt::utilisation(u)))
        .unwrap_or_default();
    let base = baseline.unwrap_or("the baseline");
    let body = match (rule.limit, f.reduction, f.insertion_loss) {
        (Limit::InsertionLoss { quantity, .. }, _, Some(il)) => {
            insertion_loss_message(rule, f, (quantity, il), base)
        }
        (Limit::Reduction { .. }, Some(r), _) => format!(
            "{title} {}: {} below {base} ({}); target {} {} (≤ {})",
            q(m.value),
            fmt::percent(r.achieved),
            q(r.baseline_value),
            rule.comparison.pretty(),
            fmt::percent(r.required),
            q(limit)
        ),
        (Limit::Design { property, .. }, _, _) => {
            let what = if property.id == "fastener.clip-force-per-seat" {
                format!("clip force per seat ({})", design.fastener.type_name)
            } else {
                property.id.to_string()
            };
            format!("{title} {} {verb} {} {what}", q(m.value), q(limit))
        }
        _ => format!("{title} {} {verb} {}", q(m.value), q(limit)),
    };
    format!("{body}{util} ({})", source_tag(rule))
}

/// The sentence of an insertion-loss finding of design `name` against `base`.
fn insertion_loss_message(
    rule: &Rule,
    f: &Finding,
    (quantity, il): (IlQuantity, InsertionLoss),
    base: &str,
) -> String {
    let q = |db: f64| fmt::quantity(db, Unit::Decibel);
    let worst = format!(
        "worst band {} at {}",
        fmt::frequency(il.worst_band_hz),
        q(il.worst_db)
    );
    let required = format!(
        "required {}",
        rule.il_requirement().expect("an insertion-loss rule")
    );
    if f.status == Status::Fail {
        format!(
            "{} insertion loss against {base}: {worst}, below the {required}",
            quantity.title()
        )
    } else {
        format!(
            "{} insertion loss against {base}: {worst}; {required}",
            quantity.title()
        )
    }
}

/// Inputs of [`build`].
pub struct BuildInput<'a> {
    /// Which command.
    pub kind: Kind,
    /// The rules.
    pub rules: &'a RuleSet,
    /// Designs, input order.
    pub designs: &'a [Design],
    /// Their files as given, input order.
    pub files: &'a [String],
    /// How the evaluation's baseline (the reference) was chosen.
    pub baseline_choice: BaselineChoice,
    /// Whether the reference's verdict sets the exit status (`--judge-baseline`).
    pub judge_baseline: bool,
    /// Their solutions, input order (of each design's own irregularity: realisation 1).
    pub solutions: &'a [Solution],
    /// Every metric of each design measured on each of its irregularity cases (its
    /// realisations; one for a deterministic irregularity), input order: the metrics table
    /// states statistics over them.
    pub measured: &'a [Measured],
    /// The evaluation of `rules` on them.
    pub evaluation: &'a Evaluation,
    /// The process exit code, decided by the caller (`crate::pipeline`): 0 every judged
    /// design passes, 1 one fails. The report states it; it does not decide it.
    pub exit_code: u8,
    /// Under a load-case file: the cases and which governs each finding (`None`: each
    /// design's own load case).
    pub load_cases: Option<&'a LoadCases>,
}

/// The rules, designs and evaluation of a report, with the designs' ranked order.
struct Ranked<'a> {
    rules: &'a RuleSet,
    load_cases: Option<&'a LoadCases>,
    designs: &'a [Design],
    ev: &'a Evaluation,
    /// Design indices: the candidates best first, then the reference.
    order: Vec<usize>,
    /// The baseline's name, for relative rules.
    baseline: Option<String>,
    /// Whether the reference is judged.
    judge_baseline: bool,
}

impl Ranked<'_> {
    /// The rank of design `d` (1 = best; `None`: the reference).
    fn rank_of(&self, d: usize) -> Option<usize> {
        if self.ev.baseline == Some(d) {
            return None;
        }
        Some(
            self.order
                .iter()
                .position(|&x| x == d)
                .expect("every design is ranked")
                + 1,
        )
    }
    /// Whether design `d`'s verdict sets the exit status.
    fn judged(&self, d: usize) -> bool {
        self.judge_baseline || self.ev.baseline != Some(d)
    }
}

/// Builds the report. It states the exit code the caller decided (with
/// [`Evaluation::gate`]); it does not decide it.
pub fn build(input: BuildInput<'_>) -> Report {
    let BuildInput {
        kind,
        rules,
        designs,
        files,
        baseline_choice,
        judge_baseline,
        solutions,
        measured,
        evaluation: ev,
        exit_code,
        load_cases,
    } = input;
    let mut order = ev.ranking(rules, designs.len());
    order.extend(ev.baseline);
    let r = Ranked {
        rules,
        load_cases,
        designs,
        ev,
        order,
        baseline: ev.baseline.map(|b| designs[b].name.clone()),
        judge_baseline,
    };
    let file = |d: usize| {
        files
            .get(d)
            .map(crate::fmt::escape::path)
            .unwrap_or_default()
    };
    let design_rows = design_rows(&r, &file);
    let rule_rows = rule_rows(&r, measured.iter().any(|m| m.count > 1));
    let findings = finding_rows(&r);
    let judged = |f: &&FindingRow| design_rows.iter().any(|d| d.name == f.design && d.judged);
    let failures = findings
        .iter()
        .filter(judged)
        .filter(|f| f.effect == "fail")
        .count();
    let warnings = findings
        .iter()
        .filter(judged)
        .filter(|f| f.effect == "warning")
        .count();
    let reference = ev.baseline.map(|b| Reference {
        design: designs[b].name.clone(),
        file: file(b),
        chosen: match baseline_choice {
            BaselineChoice::Named => "--baseline",
            BaselineChoice::First => "first design",
        },
        judged: judge_baseline,
        note: reference_note(kind, &designs[b].name, baseline_choice, judge_baseline),
    });
    let insertion_loss = match (kind, ev.baseline) {
        (Kind::Compare, Some(b)) => insertion_loss_tables(designs, measured, &r.order, b),
        _ => Vec::new(),
    };
    let summary = summary(
        &design_rows,
        (failures, warnings),
        exit_code,
        ev.deny_warnings,
    );
    Report {
        schema: SCHEMA,
        kind,
        tool: format!("trackcheck {}", env!("CARGO_PKG_VERSION")),
        title: title(kind, designs),
        rule_files: rules.files.clone(),
        findings,
        metrics: metric_rows(designs, measured, &r.order),
        bands: band_tables(designs, solutions, &r.order),
        insertion_loss,
        ranking: ranking(&design_rows),
        notes: notes(&r, &rule_rows, measured),
        reference,
        designs: design_rows,
        rules: rule_rows,
        exit_code,
        failures,
        warnings,
        summary,
        load_cases: load_cases.map(cases_summary),
    }
}

/// The load cases as the report states them.
fn cases_summary(c: &LoadCases) -> CasesSummary {
    let speeds: Vec<Value> = c.speeds.iter().map(|&v| Value::speed(v)).collect();
    let speed_text = match speeds.as_slice() {
        [one] => one.text.clone(),
        [first, .., last] => format!(
            "{} speeds from {} to {}",
            speeds.len(),
            first.text,
            last.text
        ),
        [] => String::new(),
    };
    let shown = c.labels[c.shown].governing(None);
    let train = c
        .train
        .as_ref()
        .map(|t| format!(", train {t}"))
        .unwrap_or_else(|| ", each design's own train".into());
    CasesSummary {
        file: c.file.clone(),
        name: c.name.clone(),
        text: format!(
            "Load cases {} ({}): {speed_text} × {} irregularity case{} ({}){train}, {} load \
             cases per design. Each rule is judged on its worst load case (the highest \
             utilisation): each failure and warning names it, and the rule tables (`-v`, and \
             every file format) name it beside every value; metric and band tables and figures \
             are at {}, the load case of the highest utilisation.",
            c.name,
            c.file,
            c.irregularities.len(),
            if c.irregularities.len() == 1 { "" } else { "s" },
            c.irregularities.join(", "),
            c.labels.len(),
            shown.text
        ),
        speeds,
        irregularities: c.irregularities.clone(),
        train: c.train.clone(),
        cases: c.labels.len(),
        shown,
    }
}

/// The first lines about the reference: what it is, how it was chosen, how it is judged.
fn reference_note(kind: Kind, name: &str, choice: BaselineChoice, judged: bool) -> String {
    let chosen = match (choice, kind) {
        (BaselineChoice::Named, _) => format!("Reference: {name} (--baseline)."),
        (BaselineChoice::First, _) => {
            format!("Reference: {name}, the first design (--baseline NAME picks another).")
        }
    };
    let judged = if judged {
        "Relative rules compare the other designs with it; it is judged on the absolute rules \
         and, under --judge-baseline, its verdict counts in the exit status, but it is not \
         ranked."
    } else {
        "Relative rules compare the other designs with it; it is judged on the absolute rules \
         for information only: not ranked, and its verdict does not set the exit status \
         (--judge-baseline makes it count)."
    };
    format!("{chosen} {judged}")
}

/// The outcome in one line: how many judged designs fail or warn, and the exit status.
fn summary(
    rows: &[DesignRow],
    (failures, warnings): (usize, usize),
    exit_code: u8,
    deny_warnings: bool,
) -> String {
    let judged: Vec<&DesignRow> = rows.iter().filter(|d| d.judged).collect();
    let plural =
        |n: usize, one: &str, many: &str| format!("{n} {}", if n == 1 { one } else { many });
    let failing: Vec<&str> = judged
        .iter()
        .filter(|d| d.verdict == Verdict::Fail)
        .map(|d| d.name.as_str())
        .collect();
    let what = if rows.iter().any(|d| d.reference && !d.judged) {
        ("candidate", "candidates")
    } else {
        ("design", "designs")
    };
    let mut line = if failing.is_empty() {
        if judged.len() == 1 {
            format!("{} passes", judged[0].name)
        } else {
            format!("all {} pass", plural(judged.len(), what.0, what.1))
        }
    } else if judged.len() == 1 {
        format!("{} fails", failing[0])
    } else {
        format!(
            "{} of {} fail{}: {}",
            failing.len(),
            plural(judged.len(), what.0, what.1),
            if failing.len() == 1 { "s" } else { "" },
            failing.join(", ")
        )
    };
    let mut counts = Vec::new();
    if failures > 0 {
        counts.push(plural(failures, "failure", "failures"));
    }
    if warnings > 0 {
        counts.push(plural(warnings, "warning", "warnings"));
    }
    if !counts.is_empty() {
        line.push_str(&format!(" ({})", counts.join(", ")));
    }
    if deny_warnings && failures > 0 {
        line.push_str(" (--deny-warnings)");
    }
    if let Some(r) = rows.iter().find(|d| d.reference && !d.judged) {
        line.push_str(&format!("; reference {} not judged", r.name));
    }
    let verdict = if exit_code != 0 {
        "FAIL"
    } else if warnings > 0 {
        "PASS (warnings)"
    } else {
        "PASS"
    };
    format!("{verdict}: {line}; exit status {exit_code}")
}

/// `trackcheck check: NAME` or `trackcheck compare: A, B, C`.
fn title(kind: Kind, designs: &[Design]) -> String {
    match kind {
        Kind::Check => format!(
            "trackcheck check: {}",
            designs.first().map(|d| d.name.as_str()).unwrap_or("")
        ),
        Kind::Compare => format!(
            "trackcheck compare: {}",
            designs
                .iter()
                .map(|d| d.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// One row per design: the candidates best first, then the reference.
fn design_rows(r: &Ranked<'_>, file: &dyn Fn(usize) -> String) -> Vec<DesignRow> {
    let (rules, ev) = (r.rules, r.ev);
    r.order
        .iter()
        .map(|&d| {
            let design = &r.designs[d];
            let verdict = ev.verdict(rules, d);
            let worst = ev.worst_utilisation(d);
            let ids = |pred: &dyn Fn(&Finding, &Rule) -> bool| {
                ev.of_design(d)
                    .filter(|f| pred(f, &rules.rules[f.rule]))
                    .map(|f| rules.rules[f.rule].id.clone())
                    .collect::<Vec<_>>()
            };
            DesignRow {
                rank: r.rank_of(d),
                name: design.name.clone(),
                file: file(d),
                description: design.description.clone(),
                track: design.kind.as_str(),
                speed: match r.load_cases {
                    Some(_) => None,
                    None => Some(Value::speed(design.train.speed)),
                },
                fastener: design.fastener.type_name.clone(),
                clip_force_per_seat: design
                    .fastener
                    .clip_force_per_seat
                    .map(|c| Value::si(c, Unit::Force)),
                reference: ev.baseline == Some(d),
                judged: r.judged(d),
                verdict,
                verdict_label: verdict.label(),
                failed: ids(&|f, r| f.is_failure(r, ev.deny_warnings)),
                warnings: ids(&|f, r| f.is_warning(r, ev.deny_warnings)),
                worst_utilisation: worst.map(|w| fmt::round_sig(w.0, 6)),
                worst_utilisation_text: worst
                    .map(|w| fmt::utilisation(w.0))
                    .unwrap_or_else(|| "—".into()),
                worst_rule: worst.map(|w| rules.rules[w.1].id.clone()),
            }
        })
        .collect()
}

/// One row per rule, in file order.
fn rule_rows(r: &Ranked<'_>, random: bool) -> Vec<RuleRow> {
    r.rules
        .rules
        .iter()
        .enumerate()
        .map(|(ri, rule)| RuleRow {
            id: rule.id.clone(),
            title: rule.title.clone(),
            unit: rule.unit().si_symbol(),
            heading: heading(&rule.title, cell_unit(rule)),
            limit: rules::LimitView::of(rule),
            document: rule.document.clone(),
            clause: rule.clause.clone(),
            metric: rule.metric,
            metric_title: rule.measure_title(),
            requirement: rule.requirement(),
            severity: rule.severity,
            warn_at: rule.warn_at,
            confidence: rule.confidence,
            unverified: rule.confidence == Confidence::Unverified,
            applies_to: applies_to(rule),
            source: rule.source.clone(),
            notes: rule.notes.clone(),
            help: rule.help.clone(),
            file: rule.file.clone(),
            judged: (0..r.designs.len())
                .filter(|&d| {
                    r.ev.get(d, ri)
                        .is_some_and(|f| !matches!(f.status, Status::Skipped | Status::Reference))
                })
                .count(),
            statistic: (random && rule.insertion_loss().is_none()).then(|| rule.statistic.clone()),
        })
        .collect()
}

/// The unit of a rule's value in the ranking: `%` for a reduction rule (the reduction is
/// shown), `dB` for an insertion-loss rule, else the metric's report unit.
fn cell_unit(rule: &Rule) -> &'static str {
    match rule.limit {
        Limit::Reduction { .. } => "%",
        Limit::InsertionLoss { .. } => Unit::Decibel.display_symbol(),
        _ => rule.unit().display_symbol(),
    }
}

/// The findings by rule (file order), then design (ranked order).
fn finding_rows(r: &Ranked<'_>) -> Vec<FindingRow> {
    let mut findings = Vec::new();
    for (ri, rule) in r.rules.rules.iter().enumerate() {
        for &d in &r.order {
            if let Some(f) = r.ev.get(d, ri) {
                findings.push(finding_row(r, rule, f));
            }
        }
    }
    findings
}

/// One rule judged for one design.
fn finding_row(r: &Ranked<'_>, rule: &Rule, f: &Finding) -> FindingRow {
    let unit = rule.unit();
    let design = &r.designs[f.design];
    let (effect, mark) = effect(rule, f, r.ev.deny_warnings);
    FindingRow {
        rule: rule.id.clone(),
        design: design.name.clone(),
        rank: r.rank_of(f.design),
        status: f.status,
        effect,
        mark,
        measured: f.measured.as_ref().map(|m| Value::si(m.value, unit)),
        limit: f.limit.map(|l| Value::si(l, unit)),
        limit_basis: limit_basis(rule, f, design),
        utilisation: f.utilisation.map(|u| fmt::round_sig(u, 6)),
        utilisation_text: f
            .utilisation
            .map(fmt::utilisation)
            .unwrap_or_else(|| "—".into()),
        margin: f.margin.map(|m| Value::si(m, unit)),
        reduction: f.reduction.map(|red| ReductionRow {
            achieved: fmt::round_sig(red.achieved, 6),
            achieved_text: fmt::percent(red.achieved),
            required_text: fmt::percent(red.required),
            required: Value::fraction(red.required),
            baseline_value: Value::si(red.baseline_value, unit),
        }),
        insertion_loss: insertion_loss_row(rule, f),
        at: f
            .measured
            .as_ref()
            .and_then(|m| m.at.as_ref())
            .map(|l| match &f.realisations {
                Some(o) => format!("realisation {}: {}", o.nearest + 1, location_text(l)),
                None => location_text(l),
            }),
        location: f
            .measured
            .as_ref()
            .and_then(|m| m.at.as_ref())
            .map(Place::of),
        fix: (effect != "ok" && effect != "skipped" && effect != "reference")
            .then(|| fix_key(rule.metric))
            .flatten()
            .map(|key| Fix { key, line: None }),
        reason: f.reason.clone(),
        message: message(rule, f, design, r.baseline.as_deref()),
        statistic: f.realisations.as_ref().map(|o| StatisticRow::new(o, unit)),
        governing: r
            .load_cases
            .filter(|_| !matches!(f.status, Status::Skipped | Status::Reference))
            .and_then(|c| {
                let i =
                    r.ev.findings
                        .iter()
                        .position(|x| x.design == f.design && x.rule == f.rule)?;
                let statistic = f.realisations.as_ref().map(|o| o.statistic.to_string());
                Some(c.labels[c.governing[i]].governing(statistic.as_deref()))
            }),
    }
}

/// A finding's effect on the verdict and its mark: `fail ✗`, `warning !`, `skipped –`,
/// `reference =`, `ok ✓`.
fn effect(rule: &Rule, f: &Finding, deny_warnings: bool) -> (&'static str, &'static str) {
    if f.is_failure(rule, deny_warnings) {
        ("fail", "✗")
    } else if f.is_warning(rule, deny_warnings) {
        ("warning", "!")
    } else if f.status == Status::Skipped {
        ("skipped", "–")
    } else if f.status == Status::Reference {
        ("reference", "=")
    } else {
        ("ok", "✓")
    }
}

/// Where a limit taken from the design comes from.
fn limit_basis(rule: &Rule, f: &Finding, design: &Design) -> Option<String> {
    match rule.limit {
        Limit::Design { property, .. } if f.limit.is_some() => {
            Some(if property.id == "fastener.clip-force-per-seat" {
                format!("{} clip force per rail seat", design.fastener.type_name)
            } else {
                format!("design {}", property.id)
            })
        }
        _ => None,
    }
}

/// An insertion-loss rule's worst band.
fn insertion_loss_row(rule: &Rule, f: &Finding) -> Option<InsertionLossRow> {
    let (
        Limit::InsertionLoss {
            min_db,
            from_hz,
            to_hz,
            ..
        },
        Some(il),
    ) = (rule.limit, f.insertion_loss)
    else {
        return None;
    };
    Some(InsertionLossRow {
        worst: Value::si(il.worst_db, Unit::Decibel),
        worst_band: Value::frequency(il.worst_band_hz),
        required: Value::si(min_db, Unit::Decibel),
        bands_text: fmt::band_range(from_hz, to_hz),
        bands_judged: il.bands,
    })
}

/// Every registered metric for every design, in ranked order: over the realisations of a
/// random irregularity the most severe value, with the statistics.
fn metric_rows(designs: &[Design], measured: &[Measured], order: &[usize]) -> Vec<MetricRow> {
    metrics::METRICS
        .iter()
        .map(|m| MetricRow {
            id: m.id(),
            title: m.title(),
            values: order
                .iter()
                .map(|&d| metric_cell(*m, &designs[d], &measured[d]))
                .collect(),
        })
        .collect()
}

/// One metric of one design over its realisations.
fn metric_cell(m: &dyn metrics::Metric, design: &Design, measured: &Measured) -> MetricCell {
    let measured = measured.metric(m);
    let worst = if m.smaller_is_worse() {
        Statistic::Quantile(0.0)
    } else {
        Statistic::Max
    };
    let over = measured
        .as_ref()
        .ok()
        .and_then(|ms| stats::over_realisations(worst, ms).ok());
    let unit = m.unit();
    let statistic = over.as_ref().and_then(|(_, o)| o.as_ref()).map(|o| {
        // The values are finite (the pipeline's finite-number boundary), so every statistic of
        // them is.
        let of = |s: Statistic| Value::si(s.of(&o.values).unwrap_or(f64::NAN), unit);
        let [max, min, mean, sd, mean_plus_2sd, mean_minus_2sd, p5, p95] =
            SUMMARY_STATISTICS.map(|(_, s)| of(s));
        MetricStatistics {
            of: StatisticRow::new(o, unit),
            max,
            min,
            mean,
            sd,
            mean_plus_2sd,
            mean_minus_2sd,
            p5,
            p95,
        }
    });
    MetricCell {
        design: design.name.clone(),
        value: over.as_ref().map(|(x, _)| Value::si(x.value, unit)),
        at: over
            .as_ref()
            .and_then(|(x, o)| Some((x.at.as_ref()?, o)))
            .map(|(l, o)| match o {
                Some(o) => format!("realisation {}: {}", o.nearest + 1, location_text(l)),
                None => location_text(l),
            }),
        location: over
            .as_ref()
            .and_then(|(x, _)| x.at.as_ref())
            .map(Place::of),
        unavailable: measured.err().map(|e| e.0),
        statistic,
    }
}

/// How the ranking was made, then one line per design.
fn ranking(rows: &[DesignRow]) -> Vec<String> {
    let mut ranking = vec![RANKING_RULE.to_string()];
    for row in rows {
        let mut line = match row.rank {
            Some(rank) => format!("{rank}. {}: {}", row.name, row.verdict_label),
            None => format!(
                "reference {}, not ranked: {} on the absolute rules{}",
                row.name,
                row.verdict_label,
                if row.judged {
                    " (judged: --judge-baseline)"
                } else {
                    " (for information)"
                }
            ),
        };
        if !row.failed.is_empty() {
            line.push_str(&format!(", fails {}", row.failed.join(", ")));
        }
        if !row.warnings.is_empty() {
            line.push_str(&format!(", warnings: {}", row.warnings.join(", ")));
        }
        if let Some(w) = &row.worst_rule {
            line.push_str(&format!(
                "; worst utilisation {} ({w})",
                row.worst_utilisation_text
            ));
        }
        ranking.push(line);
    }
    ranking
}

/// The notes every reader must see: per-seat forces, dead load, unverified limits, the
/// baseline of relative rules, rules judged for no design.
fn notes(r: &Ranked<'_>, rule_rows: &[RuleRow], measured: &[Measured]) -> Vec<String> {
    let rules = &r.rules.rules;
    let mut notes = vec![NOTE_FASTENER.to_string(), NOTE_DEAD_LOAD.to_string()];
    notes.extend(realisations_note(r.designs, rules, measured));
    let unverified: Vec<_> = rules
        .iter()
        .filter(|r| r.confidence == Confidence::Unverified)
        .map(|r| format!("`{}` ({})", r.id, r.document))
        .collect();
    if !unverified.is_empty() {
        notes.push(format!(
            "UNVERIFIED limits: {}. Their values are commonly quoted but were not read in the \
             standard's text; get the standard before relying on them.",
            unverified.join(", ")
        ));
    }
    notes.extend(relative_note(rules, r.baseline.as_deref()));
    for (row, rule) in rule_rows.iter().zip(rules) {
        // Relative rules without a baseline already have their note.
        let explained = rule.is_relative() && r.baseline.is_none();
        if row.judged == 0 && !explained {
            notes.push(format!(
                "Rule `{}` was judged for no design (applies to: {}); see the per-rule table \
                 for the reasons.",
                row.id, row.applies_to
            ));
        }
    }
    notes
}

/// The note on realisations of a random irregularity, when a design has them.
fn realisations_note(designs: &[Design], rules: &[Rule], measured: &[Measured]) -> Option<String> {
    let random: Vec<String> = designs
        .iter()
        .zip(measured)
        .filter(|(_, m)| m.count > 1)
        .map(|(d, m)| format!("{} ({})", d.name, m.count))
        .collect();
    if random.is_empty() {
        return None;
    }
    let statistics: Vec<String> = rules
        .iter()
        .filter(|r| r.insertion_loss().is_none())
        .map(|r| format!("`{}` {}", r.id, r.statistic.statistic))
        .collect();
    Some(format!(
        "Realisations of a random irregularity: {}. Each rule judges a statistic over them, \
         stated beside its value ({}); the metrics table gives the largest value of each \
         metric, with the mean and standard deviation in JSON; insertion losses compare the \
         levels of the mean band energy. Band-level tables, figures and time histories show \
         realisation 1.",
        random.join(", "),
        statistics.join(", ")
    ))
}

/// The note on relative rules: how the baseline is judged, or why they were skipped.
fn relative_note(rules: &[Rule], baseline: Option<&str>) -> Option<String> {
    let ids = |pred: fn(&Rule) -> bool| -> Vec<String> {
        rules
            .iter()
            .filter(|r| pred(r))
            .map(|r| format!("`{}`", r.id))
            .collect()
    };
    let relative = ids(Rule::is_relative);
    let il_rules = ids(|r| r.insertion_loss().is_some());
    if relative.is_empty() {
        return None;
    }
    let reference = |b: &str| {
        format!(
            "Reference: {b}. Relative rules ({}) compare every other design with it and are \
             not evaluated on it (its reduction against itself is 0 % and its insertion loss \
             0 dB by definition; the targets are requirements on the designs to be built): \
             its cells say `reference`.",
            relative.join(", ")
        )
    };
    Some(match baseline {
        Some(b) if il_rules.is_empty() => reference(b),
        Some(b) => format!(
            "{} Insertion-loss rules ({}) judge the worst one-third-octave band of their \
             range; their utilisation is 10^((required − IL)/20), the design's band \
             amplitude over the allowed one.",
            reference(b),
            il_rules.join(", ")
        ),
        None => format!(
            "Relative rules ({}) were skipped: they need a reference design (`trackcheck \
             check DESIGN --baseline REF.yaml`, or `trackcheck compare`).",
            relative.join(", ")
        ),
    })
}

fn band_tables(designs: &[Design], solutions: &[Solution], order: &[usize]) -> Vec<BandTable> {
    use crate::solve::Signal;
    type Pick = fn(&Solution) -> Option<&Signal>;
    let specs: [(&str, String, f64, Unit, Pick); 2] = [
        (
            "left bearing force",
            format!("dB re ({} N)²·s", fmt::number(FORCE_LEVEL_REFERENCE_N)),
            FORCE_LEVEL_REFERENCE_N,
            Unit::Decibel,
            |s| s.passage.bearing_left.as_ref(),
        ),
        (
            "girder mid-span acceleration",
            "dB re (1e-6 m/s²)²·s".to_string(),
            ACCELERATION_LEVEL_REFERENCE,
            Unit::Decibel,
            |s| s.passage.girder_acceleration.as_ref(),
        ),
    ];
    let mut out = Vec::new();
    for (quantity, reference, xref, unit, pick) in specs {
        let levels: Vec<Vec<metrics::signal::BandLevel>> = order
            .iter()
            .map(|&d| {
                pick(&solutions[d])
                    .map(|s| {
                        metrics::signal::third_octave_levels(
                            &s.spectrum,
                            xref,
                            designs[d].solver.max_frequency,
                        )
                    })
                    .unwrap_or_default()
            })
            .collect();
        let n = levels.iter().map(Vec::len).max().unwrap_or(0);
        if n == 0 {
            continue;
        }
        let proto = levels.iter().find(|l| l.len() == n).unwrap();
        let rows = (0..n)
            .map(|i| BandRow {
                band: Value::frequency(proto[i].nominal_hz),
                band_hz: proto[i].nominal_hz,
                band_text: fmt::frequency(proto[i].nominal_hz),
                levels: levels
                    .iter()
                    .map(|l| {
                        l.get(i)
                            .filter(|b| b.level_db.is_finite())
                            .map(|b| Value::si(b.level_db, unit))
                    })
                    .collect(),
            })
            .collect();
        out.push(BandTable {
            quantity: quantity.to_string(),
            reference,
            designs: order.iter().map(|&d| designs[d].name.clone()).collect(),
            rows,
        });
    }
    out
}

fn insertion_loss_tables(
    designs: &[Design],
    measured: &[Measured],
    order: &[usize],
    baseline: usize,
) -> Vec<BandTable> {
    use crate::metrics::insertion::{self, IlQuantity};
    let mut out = Vec::new();
    for q in IlQuantity::ALL {
        // Over realisations: the levels of the mean band energy, as the rules judge them.
        let levels = |d: usize| measured[d].band_levels(q);
        let il: Vec<Option<Vec<insertion::IlBand>>> = order
            .iter()
            .map(|&d| Some(insertion::insertion_loss(levels(baseline)?, levels(d)?)))
            .collect();
        let n = il.iter().flatten().map(Vec::len).max().unwrap_or(0);
        if n == 0 {
            continue;
        }
        let proto = il.iter().flatten().find(|l| l.len() == n).unwrap();
        let rows = (0..n)
            .map(|i| BandRow {
                band: Value::frequency(proto[i].band.nominal_hz),
                band_hz: proto[i].band.nominal_hz,
                band_text: fmt::frequency(proto[i].band.nominal_hz),
                levels: il
                    .iter()
                    .map(|l| {
                        l.as_ref()
                            .and_then(|l| l.get(i))
                            .and_then(|b| b.il_db)
                            .map(|v| Value::si(v, Unit::Decibel))
                    })
                    .collect(),
            })
            .collect();
        out.push(BandTable {
            quantity: q.title().to_string(),
            reference: format!(
                "dB, baseline {} minus design (positive: the design is quieter)",
                designs[baseline].name
            ),
            designs: order.iter().map(|&d| designs[d].name.clone()).collect(),
            rows,
        });
    }
    out
}
