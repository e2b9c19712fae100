//! `trackcheck verify`: the cross-check of the periodic solver against the time-domain solver
//! as a [`Document`] (settings of both solvers, every metric side by side, the verdict).

use std::io;

use serde::Serialize;

use super::Value;
use super::emit::{Document, Records, write_tagged_json};

/// The `schema` tag of `trackcheck verify --format json` (`schemas/verify.schema.json`).
pub const SCHEMA: &str = "trackcheck-verify/1";
use super::layout::{Grid, Section};
use crate::fmt;
use crate::metrics::Unit;
use crate::model::{Design, ResolvedReferences};
use crate::solve::SolveInfo;
use crate::timedomain::TimeDomainInfo;
use crate::timedomain::compare::{Judgement, MetricComparison};

/// A verification: both solvers' settings and the metric-by-metric comparison.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct Verification {
    /// Design name.
    pub design: String,
    /// Wheels of the train (the leading one only with `--lead-wheel-only`).
    pub wheels: usize,
    /// Train speed (`{value: 33.3333, unit: "m/s", text: "120 km/h"}`).
    pub speed: super::Value,
    /// Whether the design's hysteretic damping was replaced by the viscous model.
    pub damping_converted: bool,
    /// Viscous reference frequencies both solvers used (Hz), by component.
    #[serde(serialize_with = "references_json")]
    #[schemars(with = "std::collections::BTreeMap<String, Value>")]
    pub references: ResolvedReferences,
    /// The periodic solver's settings (its quantities in SI).
    #[serde(serialize_with = "super::solve::solver_json")]
    #[schemars(with = "super::solve::SolverView")]
    pub periodic: SolveInfo,
    /// The time-domain solver's settings (its quantities in SI).
    #[serde(serialize_with = "time_domain_json")]
    #[schemars(with = "TimeDomainView")]
    pub time_domain: TimeDomainInfo,
    /// Largest accepted difference, fraction (0.02 for 2 %; JSON: unit `1`, text `2.00 %`).
    #[serde(serialize_with = "fraction_json")]
    #[schemars(with = "Value")]
    pub tolerance: f64,
    /// Every registered metric, compared (JSON: [`ComparisonView`]s, every value in SI).
    #[serde(serialize_with = "rows_json")]
    #[schemars(with = "Vec<ComparisonView>")]
    pub rows: Vec<MetricComparison>,
    /// Metrics judged against the tolerance.
    pub judged: usize,
    /// Ids of the judged metrics that differ by more than the tolerance.
    pub failed: Vec<&'static str>,
    /// For a random irregularity (a spectrum's realisations or a profile's cell windows): the
    /// one both solvers solved, `realisation 1 of 20 of german-low, 1–30 m, seed 1`, in the
    /// words of `solve` (`report::solve::first_realisation`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub realisation: Option<String>,
}

/// The viscous reference frequencies as [`Value`]s in Hz, by component.
fn references_view(r: &ResolvedReferences) -> std::collections::BTreeMap<&'static str, Value> {
    [
        ("rail", r.rail),
        ("fastener", r.fastener),
        ("slab", r.slab),
        ("support", r.support),
        ("girder", r.girder),
        ("bearing", r.bearing),
    ]
    .into_iter()
    .map(|(k, v)| (k, Value::frequency(v)))
    .collect()
}

fn references_json<S: serde::Serializer>(r: &ResolvedReferences, s: S) -> Result<S::Ok, S::Error> {
    references_view(r).serialize(s)
}

fn fraction_json<S: serde::Serializer>(f: &f64, s: S) -> Result<S::Ok, S::Error> {
    Value::fraction(*f).serialize(s)
}

/// The time-domain solver's settings as JSON ([`TimeDomainInfo`] with its quantities as
/// [`Value`]s in SI; counts stay plain integers).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct TimeDomainView {
    /// Spans in the ring.
    pub ring_spans: usize,
    /// Index of the span whose passage is recorded.
    pub observed_span: usize,
    /// Rail element length (m).
    pub rail_element_length: Value,
    /// Longest slab or girder element (m; 0 without slabs and girders).
    pub max_lower_element_length: Value,
    /// Time step (s).
    pub time_step: Value,
    /// Time steps taken.
    pub steps: usize,
    /// Simulated time (s).
    pub duration: Value,
    /// Unknowns of the structure.
    pub dofs: usize,
    /// Half-bandwidth of the factored matrix.
    pub bandwidth: usize,
    /// Distance the leading wheel travels before the recorded passage starts (m).
    pub lead_in: Value,
    /// Whether the design's hysteretic damping was replaced by the viscous model.
    pub converted_from_hysteretic: bool,
    /// Reference frequencies of the viscous model (Hz), by component.
    pub references: std::collections::BTreeMap<&'static str, Value>,
}

impl TimeDomainView {
    /// The view of `i`.
    pub fn of(i: &TimeDomainInfo) -> TimeDomainView {
        let m = |x: f64| Value::si(x, Unit::Length);
        TimeDomainView {
            ring_spans: i.ring_spans,
            observed_span: i.observed_span,
            rail_element_length: m(i.rail_element_length),
            max_lower_element_length: m(i.max_lower_element_length),
            time_step: Value::time(i.time_step),
            steps: i.steps,
            duration: Value::time(i.duration),
            dofs: i.dofs,
            bandwidth: i.bandwidth,
            lead_in: m(i.lead_in),
            converted_from_hysteretic: i.converted_from_hysteretic,
            references: references_view(&i.references),
        }
    }
}

/// One row of the comparison as JSON: both solvers' values, the scale and the difference as
/// [`Value`]s in SI.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct ComparisonView {
    /// Metric id.
    pub id: &'static str,
    /// Metric title.
    pub title: &'static str,
    /// The periodic solver's value.
    pub periodic: Option<Value>,
    /// The time-domain solver's value.
    pub time_domain: Option<Value>,
    /// The magnitude the difference is divided by: the larger of the two values, or for a
    /// small quantity the largest value of the same signal.
    pub scale: Value,
    /// What `scale` is, when it is not the value itself.
    pub scale_of: Option<&'static str>,
    /// `(time_domain − periodic)/scale`, a fraction (unit `1`), or for a level the difference
    /// in dB.
    pub difference: Option<Value>,
    /// How the row is judged.
    pub judgement: Judgement,
}

impl ComparisonView {
    /// The view of `r`.
    pub fn of(r: &MetricComparison) -> ComparisonView {
        let v = |x: f64| Value::si(x, r.unit);
        ComparisonView {
            id: r.id,
            title: r.title,
            periodic: r.periodic.map(v),
            time_domain: r.time_domain.map(v),
            scale: v(r.scale),
            scale_of: r.scale_of,
            difference: r.difference.map(|d| {
                if r.unit == Unit::Decibel {
                    v(d)
                } else {
                    Value::fraction(d)
                }
            }),
            judgement: r.judgement,
        }
    }
}

fn rows_json<S: serde::Serializer>(rows: &[MetricComparison], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(rows.iter().map(ComparisonView::of))
}

fn time_domain_json<S: serde::Serializer>(i: &TimeDomainInfo, s: S) -> Result<S::Ok, S::Error> {
    TimeDomainView::of(i).serialize(s)
}

impl Verification {
    /// The verification of `design` (viscous, as both solvers ran it; `converted` when its
    /// hysteretic damping was replaced) from both solvers' settings and the comparison `rows`,
    /// judged at `tolerance` (a fraction).
    pub fn new(
        design: &Design,
        converted: bool,
        periodic: &SolveInfo,
        time_domain: &TimeDomainInfo,
        rows: Vec<MetricComparison>,
        tolerance: f64,
    ) -> Verification {
        let failed = rows
            .iter()
            .filter(|r| r.exceeds(tolerance))
            .map(|r| r.id)
            .collect();
        let judged = rows
            .iter()
            .filter(|r| r.judgement == Judgement::Gated)
            .count();
        Verification {
            design: design.name.clone(),
            wheels: design.train.wheels.len(),
            speed: Value::speed(design.train.speed),
            damping_converted: converted,
            references: design
                .viscous_references()
                .unwrap_or(time_domain.references),
            periodic: periodic.clone(),
            time_domain: time_domain.clone(),
            tolerance,
            rows,
            judged,
            failed,
            realisation: super::solve::first_realisation(design),
        }
    }

    /// Whether every judged metric agrees within the tolerance.
    pub fn passes(&self) -> bool {
        self.failed.is_empty()
    }

    /// The verdict in one sentence.
    pub fn verdict(&self) -> String {
        let tol = fmt::number(self.tolerance * 100.0);
        if self.failed.is_empty() {
            format!("All {} judged metrics agree within {tol} %.", self.judged)
        } else {
            format!(
                "{} of {} judged metrics differ by more than {tol} %: {}",
                self.failed.len(),
                self.judged,
                self.failed.join(", ")
            )
        }
    }

    fn fields(&self) -> Vec<(String, String)> {
        let r = &self.references;
        let pi = &self.periodic;
        let ti = &self.time_domain;
        let irregularity = self
            .realisation
            .iter()
            .map(|r| ("Irregularity".to_string(), r.clone()));
        irregularity
            .chain([
            (
                "Damping".into(),
                format!(
                    "viscous{}; reference frequencies rail {} Hz, fastener {} Hz, slab {} Hz, \
                     support {} Hz, girder {} Hz, bearing {} Hz",
                    if self.damping_converted {
                        " (the design's hysteretic damping replaced by the viscous model with \
                         default references)"
                    } else {
                        ""
                    },
                    fmt::number(r.rail),
                    fmt::number(r.fastener),
                    fmt::number(r.slab),
                    fmt::number(r.support),
                    fmt::number(r.girder),
                    fmt::number(r.bearing),
                ),
            ),
            (
                "Periodic solver".into(),
                format!(
                    "ring of {} spans ({}), {} harmonics to {} Hz, {} frequency points",
                    pi.ring_spans,
                    pi.ring_reason,
                    pi.harmonics,
                    fmt::number(pi.harmonics as f64 * pi.span_frequency),
                    pi.frequency_points
                ),
            ),
            (
                "Time-domain solver".into(),
                format!(
                    "ring of {} spans, span {} observed after a lead-in of {}; rail elements {}, \
                     slab/girder elements ≤ {}; time step {} ms, {} steps over {}; {} unknowns, \
                     half-bandwidth {}",
                    ti.ring_spans,
                    ti.observed_span,
                    fmt::position(ti.lead_in),
                    fmt::position(ti.rail_element_length),
                    fmt::position(ti.max_lower_element_length),
                    fmt::number(ti.time_step * 1e3),
                    ti.steps,
                    fmt::time(ti.duration),
                    ti.dofs,
                    ti.bandwidth
                ),
            ),
        ])
            .collect()
    }
}

/// A value in its display unit, or `—`.
fn shown(v: Option<f64>, u: Unit) -> String {
    match v {
        Some(v) => fmt::quantity(u.to_display(v), u),
        None => "—".to_string(),
    }
}

/// The difference as shown (`+1.2 %`, `+0.4 dB`, `—`) and its mark (`✓`, `✗`, `window`).
fn difference(r: &MetricComparison, tolerance: f64) -> (String, &'static str) {
    let sign = |d: f64| if d >= 0.0 { "+" } else { "" };
    match (r.judgement, r.difference) {
        (Judgement::Gated, Some(d)) => {
            let mut s = format!("{}{}", sign(d), fmt::percent(d));
            if let Some(of) = r.scale_of {
                s.push_str(&format!(" of {of}"));
            }
            (s, if d.abs() > tolerance { "✗" } else { "✓" })
        }
        (Judgement::WindowDependent, Some(d)) => (
            format!("{}{} dB", sign(d), fmt::bare(d, Unit::Decibel)),
            "window",
        ),
        _ => ("—".to_string(), ""),
    }
}

impl Document for Verification {
    fn sections(&self) -> Vec<Section> {
        let rows = self
            .rows
            .iter()
            .map(|r| {
                let (diff, mark) = difference(r, self.tolerance);
                vec![
                    r.id.to_string(),
                    shown(r.periodic, r.unit),
                    shown(r.time_domain, r.unit),
                    diff,
                    mark.to_string(),
                ]
            })
            .collect();
        vec![Section {
            title: format!(
                "Verification of {} ({} wheel{}, {})",
                self.design,
                self.wheels,
                if self.wheels == 1 { "" } else { "s" },
                self.speed.text
            ),
            level: 1,
            fields: self.fields(),
            grid: Some(Grid {
                header: ["metric", "periodic", "time domain", "difference", ""]
                    .map(String::from)
                    .to_vec(),
                rows,
                numeric: vec![false, true, true, true, false],
            }),
            closing: vec![self.verdict()],
            ..Section::default()
        }]
    }
    /// One row per metric: both values in the report unit, the difference and how it is
    /// judged.
    fn records(&self) -> Records {
        let mut t = Records::new([
            "metric",
            "unit",
            "periodic",
            "time_domain",
            "difference",
            "difference_unit",
            "relative_to",
            "judgement",
            "exceeds",
        ]);
        let num = |v: Option<f64>| v.map(fmt::machine).unwrap_or_default();
        for r in &self.rows {
            let level = r.unit == Unit::Decibel;
            t.push([
                r.id.to_string(),
                r.unit.display_symbol().to_string(),
                num(r.periodic.map(|v| r.unit.to_display(v))),
                num(r.time_domain.map(|v| r.unit.to_display(v))),
                num(r.difference.map(|d| if level { d } else { d * 100.0 })),
                if r.difference.is_none() {
                    String::new()
                } else if level {
                    "dB".into()
                } else {
                    "%".into()
                },
                r.scale_of.unwrap_or("").to_string(),
                match r.judgement {
                    Judgement::Gated => "gated",
                    Judgement::WindowDependent => "window-dependent",
                    Judgement::Unavailable => "unavailable",
                }
                .to_string(),
                r.exceeds(self.tolerance).to_string(),
            ]);
        }
        t
    }
    /// The comparison's numbers to six significant figures (stable under last-digit noise).
    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        let six = |v: Option<f64>| v.map(|v| fmt::round_sig(v, 6));
        let mut v = self.clone();
        for r in &mut v.rows {
            r.periodic = six(r.periodic);
            r.time_domain = six(r.time_domain);
            r.difference = six(r.difference);
            r.scale = fmt::round_sig(r.scale, 6);
        }
        write_tagged_json(SCHEMA, &v, out)
    }
}
