//! Sweeps and tunes as documents ([`crate::report::Document`]): the sections every
//! human-readable format draws, the CSV table and the JSON.

use std::io;

use super::Sweep;
use super::tune::{self, Tune};
use crate::fmt;
use crate::metrics;
use crate::report::emit::{Document, Records, write_tagged_json};

/// The `schema` tag of `trackcheck sweep --format json` (`schemas/sweep.schema.json`).
pub const SWEEP_SCHEMA: &str = "trackcheck-sweep/1";
/// The `schema` tag of `trackcheck tune --format json` (`schemas/tune.schema.json`).
pub const TUNE_SCHEMA: &str = "trackcheck-tune/1";
use crate::report::layout::{Grid, Section};
use crate::rules::eval::Verdict;

impl Document for Sweep {
    fn sections(&self) -> Vec<Section> {
        sweep_sections(self)
    }
    /// One row per design, speed and metric (values in report units).
    fn records(&self) -> Records {
        let mut t = Records::new([
            "design",
            "speed_km_h",
            "verdict",
            "failing_rules",
            "metric",
            "value",
            "unit",
        ]);
        for p in &self.points {
            for (m, v) in metrics::METRICS.iter().zip(&p.metrics) {
                t.push([
                    p.design.clone(),
                    fmt::machine(p.speed * 3.6),
                    p.verdict.label().to_string(),
                    p.failed.join(" "),
                    m.id().to_string(),
                    v.as_ref()
                        .map(|v| fmt::machine(v.value))
                        .unwrap_or_default(),
                    m.unit().display_symbol().to_string(),
                ]);
            }
        }
        t
    }
    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        write_tagged_json(SWEEP_SCHEMA, self, out)
    }
}

impl Document for Tune {
    fn sections(&self) -> Vec<Section> {
        tune_sections(self)
    }
    /// One row per value solved: its stage, verdict, failing rules, each rule's utilisation
    /// and the objective.
    fn records(&self) -> Records {
        let mut header = vec![
            self.key.to_string(),
            "stage".into(),
            "passes".into(),
            "failing_rules".into(),
        ];
        header.extend(self.rules.iter().map(|r| format!("utilisation {r}")));
        header.push(format!("objective {}", self.objective));
        let mut t = Records::new(header);
        let num = |v: Option<f64>| v.map(fmt::machine).unwrap_or_default();
        for x in &self.samples {
            let mut row = vec![
                fmt::machine(x.value),
                x.stage.to_string(),
                x.passes.to_string(),
                x.failed.join(" "),
            ];
            row.extend(x.utilisation.iter().map(|&u| num(u)));
            row.push(num(x.objective));
            t.push(row);
        }
        t
    }
    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        write_tagged_json(TUNE_SCHEMA, self, out)
    }
}

/// The sweep as sections: per design, its verdict at every speed (failing speeds marked ✗ with
/// the failing rule ids), then every metric against speed with metrics as rows and speeds as
/// columns (the terminal splits the speeds into blocks that fit its width). Metrics without a
/// value for the design at any speed are left out, and said so.
fn sweep_sections(sweep: &Sweep) -> Vec<Section> {
    let mut out = vec![Section {
        title: "trackcheck sweep".into(),
        level: 1,
        paragraphs: vec![
            format!("Rules: {}.", sweep.rule_files.join(", ")),
            "Every metric against train speed. ✗ marks the speeds where a deny rule fails \
             (relative rules are skipped: a sweep has no baseline). `trackcheck explain METRIC` \
             documents each metric; `--format csv` or `--format json` gives the metric ids."
                .into(),
        ],
        ..Section::default()
    }];
    let mut designs: Vec<usize> = Vec::new();
    for p in &sweep.points {
        if !designs.contains(&p.design_index) {
            designs.push(p.design_index);
        }
    }
    for index in designs {
        let points: Vec<&super::Point> = sweep
            .points
            .iter()
            .filter(|p| p.design_index == index)
            .collect();
        let name = points[0].design.as_str();
        let mark = |p: &super::Point| {
            if p.verdict == Verdict::Fail {
                " ✗"
            } else {
                ""
            }
        };
        let verdicts = Grid {
            header: vec!["speed".into(), "verdict".into(), "failing rules".into()],
            rows: points
                .iter()
                .map(|p| {
                    vec![
                        format!("{}{}", p.shown_speed.text, mark(p)),
                        p.verdict.label().to_string(),
                        if p.failed.is_empty() {
                            "—".to_string()
                        } else {
                            p.failed.join(", ")
                        },
                    ]
                })
                .collect(),
            numeric: vec![true, false, false],
        };
        let mut header = vec!["metric".to_string()];
        header.extend(
            points
                .iter()
                .map(|p| format!("{}{}", p.shown_speed.text, mark(p))),
        );
        let mut rows = Vec::new();
        let mut absent = Vec::new();
        for (k, m) in metrics::METRICS.iter().enumerate() {
            if points.iter().all(|p| p.metrics[k].is_none()) {
                absent.push(m.id());
                continue;
            }
            let mut row = vec![crate::report::heading(m.title(), m.unit().display_symbol())];
            row.extend(points.iter().map(|p| match &p.metrics[k] {
                Some(v) => fmt::bare(v.value, m.unit()),
                None => "n/a".into(),
            }));
            rows.push(row);
        }
        let mut numeric = vec![false];
        numeric.extend(points.iter().map(|_| true));
        let failing: Vec<&str> = points
            .iter()
            .filter(|p| p.verdict == Verdict::Fail)
            .map(|p| p.shown_speed.text.as_str())
            .collect();
        out.push(Section {
            title: format!("Design {name}"),
            level: 2,
            paragraphs: vec![if failing.is_empty() {
                "No deny rule fails at any speed of the sweep.".to_string()
            } else {
                format!("A deny rule fails at: {}.", failing.join(", "))
            }],
            grid: Some(verdicts),
            ..Section::default()
        });
        out.push(Section {
            title: format!("Metrics of {name} against speed"),
            level: 3,
            paragraphs: Vec::new(),
            grid: Some(Grid {
                header,
                rows,
                numeric,
            }),
            bullets: Vec::new(),
            closing: if absent.is_empty() {
                Vec::new()
            } else {
                vec![format!(
                    "No value for this design at any speed, left out: {}.",
                    absent.join(", ")
                )]
            },
            ..Section::default()
        });
    }
    out
}

fn objective_text(t: &Tune, v: f64) -> String {
    match crate::metrics::find(&t.objective) {
        Some(m) => fmt::quantity(m.unit().to_display(v), m.unit()),
        None => fmt::utilisation(v),
    }
}

/// The tune as sections.
fn tune_sections(t: &Tune) -> Vec<Section> {
    let mut head = Section {
        title: format!("trackcheck tune: {}", t.key),
        level: 1,
        ..Section::default()
    };
    match &t.range {
        None => head
            .paragraphs
            .push("No value in the range passes every deny rule.".into()),
        Some((lo, hi)) => {
            let side = |b: &tune::Bound, word: &str| match b.failing {
                None => format!(
                    "{word} bound {} (the end of the range; it passes)",
                    fmt::parameter(b.passing, t.unit)
                ),
                Some(f) => format!(
                    "{word} bound {} (passes; {} fails{})",
                    fmt::parameter(b.passing, t.unit),
                    fmt::parameter(f, t.unit),
                    if b.limited_by.is_empty() {
                        String::new()
                    } else {
                        format!(": {}", b.limited_by.join(", "))
                    }
                ),
            };
            head.paragraphs.push(format!(
                "Every deny rule passes for {} between {} and {}.",
                t.key,
                fmt::parameter(lo.passing, t.unit),
                fmt::parameter(hi.passing, t.unit)
            ));
            head.paragraphs
                .push(format!("{}; {}.", side(lo, "Lower"), side(hi, "upper")));
        }
    }
    if let Some((v, o)) = t.best {
        head.paragraphs.push(format!(
            "Least {} within the range: {} at {}.",
            t.objective,
            objective_text(t, o),
            fmt::parameter(v, t.unit)
        ));
    }
    if t.non_monotonic {
        head.paragraphs.push(
            "WARNING: the passing samples are not contiguous, so a rule's utilisation is not \
             monotonic in the parameter; the range shown is the passing run with the best objective."
                .into(),
        );
    }
    head.paragraphs.push("Method: samples, bisection of each bound, golden-section search of the objective (`trackcheck tune --help`). Assumes monotonic utilisation.".into());
    let mut header = vec![
        t.key.to_string(),
        "how".into(),
        "verdict".into(),
        "failing rules".into(),
    ];
    header.extend(t.rules.iter().map(|r| format!("u {r}")));
    header.push(t.objective.clone());
    let rows = t
        .samples
        .iter()
        .map(|s| {
            let mut row = vec![
                fmt::parameter(s.value, t.unit),
                s.stage.to_string(),
                if s.passes {
                    "pass".into()
                } else {
                    "FAIL ✗".into()
                },
                s.failed.join(", "),
            ];
            row.extend(
                s.utilisation
                    .iter()
                    .map(|u| u.map(fmt::utilisation).unwrap_or_else(|| "—".into())),
            );
            row.push(
                s.objective
                    .map(|o| objective_text(t, o))
                    .unwrap_or_else(|| "—".into()),
            );
            row
        })
        .collect();
    let mut numeric = vec![true, false, false, false];
    numeric.extend(t.rules.iter().map(|_| true));
    numeric.push(true);
    vec![
        head,
        Section {
            title: "Solved values".into(),
            level: 2,
            paragraphs: vec![
                "Each rule's utilisation (u, demand/capacity; > 1 fails) at every value solved."
                    .into(),
            ],
            grid: Some(Grid {
                header,
                rows,
                numeric,
            }),
            bullets: Vec::new(),
            ..Section::default()
        },
    ]
}
