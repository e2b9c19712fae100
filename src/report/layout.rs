//! The human-readable layout every command shares: what it prints as a list of sections, each
//! with a heading, label–value fields, paragraphs, an optional grid, bullet lines and closing
//! paragraphs. The table, Markdown, HTML and LaTeX emitters differ only in how they draw these,
//! so every format shows the same content, for every command.

use super::emit::Detail;
use super::{DesignRow, FindingRow, Kind, Report, RuleRow};

/// A table: header and rows of cell text.
#[derive(Debug, Clone)]
pub struct Grid {
    /// Column headers.
    pub header: Vec<String>,
    /// Rows.
    pub rows: Vec<Vec<String>>,
    /// Columns that hold numbers (right-aligned).
    pub numeric: Vec<bool>,
}

/// One section of a command's output, drawn in this order: heading, fields, paragraphs, grid,
/// bullets, closing paragraphs.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// Heading; empty for a section without one (a listing that is all table).
    pub title: String,
    /// Heading level: 1 report, 2 section, 3 subsection, 4 an entry (a line of its own, not
    /// underlined: a failure or warning of the short output).
    pub level: u8,
    /// Label–value lines (`Document: CJJ/T 191-2012`), labels aligned where the format can.
    pub fields: Vec<(String, String)>,
    /// Paragraphs before the grid.
    pub paragraphs: Vec<String>,
    /// The grid.
    pub grid: Option<Grid>,
    /// Bullet lines after the grid.
    pub bullets: Vec<String>,
    /// Paragraphs after the grid and the bullets.
    pub closing: Vec<String>,
}

/// ` (mean+2sd, n = 20)`: the statistic a value is over realisations, or nothing.
fn statistic_suffix(s: Option<&super::StatisticRow>) -> String {
    s.map(|s| format!(" ({}, n = {})", s.statistic, s.realisations))
        .unwrap_or_default()
}

/// A rule's value for a design in the ranking: the number without its unit (the row heading
/// has it), `reference`, `skipped` (measured, not judged), or `n/a`; marked ✗ when it fails,
/// ! when it warns.
fn cell_for(report: &Report, rule: &str, design: &str) -> String {
    let Some(f) = report.finding(rule, design) else {
        return "—".into();
    };
    let bare = |text: &str, unit: &str| {
        text.strip_suffix(unit)
            .map(|t| t.trim_end().to_string())
            .unwrap_or_else(|| text.to_string())
    };
    let base = match (&f.reduction, &f.measured) {
        _ if f.effect == "reference" => "reference".to_string(),
        // Measured but not judged (a relative rule without a reference): the value is not in
        // the row's unit (a reduction in %), so the cell says so instead.
        (None, Some(_)) if f.effect == "skipped" => "skipped".to_string(),
        (Some(r), _) => bare(&r.achieved_text, "%"),
        (None, Some(m)) => bare(&m.text, m.unit),
        (None, None) => "n/a".into(),
    };
    let base = base + &statistic_suffix(f.statistic.as_ref());
    match f.effect {
        "fail" => format!("{base} ✗"),
        "warning" => format!("{base} !"),
        _ => base,
    }
}

/// The report as sections at a level of detail: [`Detail::Full`] everything
/// ([`sections`]); [`Detail::Short`] the head, the ranking, every failure and warning with its
/// value, limit, location and help, and the summary line; [`Detail::Quiet`] the summary line
/// when a design fails, else nothing.
pub fn sections_at(report: &Report, detail: Detail) -> Vec<Section> {
    match detail {
        Detail::Full => sections(report),
        Detail::Short => {
            let mut out = vec![head(report), ranking(report, false)];
            out.extend(report.problems().map(|f| problem(report, f)));
            out.push(summary_line(report));
            out
        }
        Detail::Quiet if report.exit_code != 0 => vec![summary_line(report)],
        Detail::Quiet => Vec::new(),
    }
}

/// The summary line as a section of its own.
fn summary_line(report: &Report) -> Section {
    Section {
        paragraphs: vec![report.summary.clone()],
        ..Section::default()
    }
}

/// A failure or warning as an entry: the finding's sentence, then where the value occurs, the
/// requirement, and the rule's help.
fn problem(report: &Report, f: &FindingRow) -> Section {
    let mut fields = Vec::new();
    if let Some(at) = &f.at {
        fields.push(("  where".to_string(), at.clone()));
    }
    if let Some(case) = f.judged_on() {
        fields.push(("  case".to_string(), case.to_string()));
    }
    if let Some(r) = report.rule(&f.rule) {
        let limit = match (&f.limit, &f.limit_basis) {
            (Some(l), Some(b)) => format!("{} {} ({b})", r.requirement, l.text),
            _ => r.requirement.clone(),
        };
        fields.push(("  limit".to_string(), limit));
        fields.push(("  help".to_string(), r.help.clone()));
    }
    Section {
        title: format!("{} {}: {}: {}", f.mark, f.design, f.rule, f.message),
        level: 4,
        fields,
        ..Section::default()
    }
}

/// The report as sections, in reading order.
pub fn sections(report: &Report) -> Vec<Section> {
    let mut out = vec![head(report), ranking(report, true)];
    out.extend(report.rules.iter().map(|r| rule_section(report, r)));
    out.push(metrics(report));
    out.extend(realisation_statistics(report));
    for b in &report.bands {
        out.push(band_section(
            format!("One-third-octave band levels: {}", b.quantity),
            format!(
                "Band exposure levels in {}: each band's share of the integral of the squared signal over the whole passage.",
                b.reference
            ),
            b,
        ));
    }
    for b in &report.insertion_loss {
        out.push(band_section(
            format!("Insertion loss: {}", b.quantity),
            format!(
                "One-third-octave insertion loss in {}, bands 1–200 Hz up to the solver's frequency limit; —: no energy in the band.",
                b.reference
            ),
            b,
        ));
    }
    if report.kind == Kind::Compare {
        out.push(Section {
            title: "How the designs are ranked".into(),
            level: 2,
            paragraphs: vec![report.ranking[0].clone()],
            grid: None,
            bullets: report.ranking[1..].to_vec(),
            ..Section::default()
        });
    }
    out.push(Section {
        title: "Notes".into(),
        level: 2,
        paragraphs: Vec::new(),
        grid: None,
        bullets: report.notes.clone(),
        ..Section::default()
    });
    out.push(Section {
        title: "Exit status".into(),
        level: 2,
        paragraphs: vec![report.summary.clone()],
        grid: None,
        bullets: Vec::new(),
        ..Section::default()
    });
    out
}

/// The title, the rule files and baseline, and the tool.
fn head(report: &Report) -> Section {
    let mut head = Section {
        title: report.title.clone(),
        level: 1,
        ..Section::default()
    };
    if let Some(r) = &report.reference {
        head.paragraphs.push(r.note.clone());
    }
    if let Some(c) = &report.load_cases {
        head.paragraphs.push(c.text.clone());
    }
    head.paragraphs.push(format!(
        "Rules: {}. Produced by {}.",
        report.rule_files.join(", "),
        report.tool
    ));
    head
}

/// A design's column heading in the ranking: `1. rpfs`, `dbb (reference)`.
fn column(d: &DesignRow) -> String {
    match d.rank {
        Some(rank) => format!("{rank}. {}", d.name),
        None => format!("{} (reference)", d.name),
    }
}

/// Ranking / verdict: rules as rows, designs as columns (the candidates best first, then the
/// reference), so that many rules and a few designs fit a terminal; then, in the full output,
/// every failure and warning in one line each.
fn ranking(report: &Report, bullets: bool) -> Section {
    let designs: Vec<&DesignRow> = report.designs.iter().collect();
    let mut header = vec!["rule".to_string()];
    header.extend(designs.iter().map(|d| column(d)));
    let mut rows = vec![
        row("verdict", &designs, |d| {
            if d.reference && !d.judged {
                format!("{} (not judged)", d.verdict_label)
            } else {
                d.verdict_label.to_string()
            }
        }),
        row("worst utilisation", &designs, |d| {
            d.worst_utilisation_text.clone()
        }),
    ];
    rows.extend(report.rules.iter().map(|r| {
        let mut cells = vec![r.heading.clone()];
        cells.extend(designs.iter().map(|d| cell_for(report, &r.id, &d.name)));
        cells
    }));
    let mut numeric = vec![false];
    numeric.extend(designs.iter().map(|_| true));
    let il = report.findings.iter().any(|f| f.insertion_loss.is_some());
    Section {
        title: if report.kind == Kind::Compare {
            "Ranking".into()
        } else {
            "Verdict".into()
        },
        level: 2,
        paragraphs: vec![format!(
            "Per rule: the measured value (relative rules: the reduction against the reference{}); \
             ✗ fails, ! warns, n/a: the rule does not apply, skipped: measured but not judged \
             (the design gives no limit or no reference; `-v` says why).",
            if il {
                "; insertion-loss rules: the insertion loss of the worst band of the rule's range"
            } else {
                ""
            }
        )],
        grid: Some(Grid {
            header,
            rows,
            numeric,
        }),
        bullets: if bullets {
            report
                .problems()
                .map(|f| {
                    let at = f
                        .governing
                        .as_ref()
                        .map(|g| format!(" (governing case: {})", g.text))
                        .unwrap_or_default();
                    format!("{} {}  {}  {}{at}", f.mark, f.design, f.rule, f.message)
                })
                .collect()
        } else {
            Vec::new()
        },
        ..Section::default()
    }
}

/// A ranking row: its label, then one cell per design.
fn row(label: &str, designs: &[&DesignRow], cell: impl Fn(&DesignRow) -> String) -> Vec<String> {
    let mut r = vec![label.to_string()];
    r.extend(designs.iter().map(|d| cell(d)));
    r
}

/// One rule: what it requires, then its finding for every design.
fn rule_section(report: &Report, r: &RuleRow) -> Section {
    let paragraphs = vec![rule_text(r), format!("Help: {}", r.help)];
    // The unit goes into the headings, the numbers stand bare under them.
    let unit = report
        .findings_of(&r.id)
        .filter_map(|f| f.measured.as_ref().or(f.limit.as_ref()).map(|v| v.unit))
        .find(|u| !u.is_empty())
        .unwrap_or("");
    let rows: Vec<Vec<String>> = report
        .findings_of(&r.id)
        .map(|f| finding_cells(f, unit))
        .collect();
    let bullets = report
        .findings_of(&r.id)
        .filter(|f| f.effect != "skipped" && f.effect != "reference")
        .filter_map(|f| f.reason.as_ref().map(|why| format!("{}: {why}", f.design)))
        .collect();
    let mut header: Vec<String> = vec![
        "design".into(),
        "status".into(),
        super::heading("measured", unit),
        super::heading("limit", unit),
        "utilisation".into(),
        super::heading("margin", unit),
        "where / why".into(),
    ];
    let mut numeric = vec![false, false, true, true, true, true, false];
    let mut rows = rows;
    if report.findings_of(&r.id).any(|f| f.governing.is_some()) {
        header.push("governing case".into());
        numeric.push(false);
        for (row, f) in rows.iter_mut().zip(report.findings_of(&r.id)) {
            row.push(
                f.governing
                    .as_ref()
                    .map(|g| g.text.clone())
                    .unwrap_or_else(|| "—".into()),
            );
        }
    }
    Section {
        title: format!("Rule {}: {}", r.id, r.title),
        level: 3,
        paragraphs,
        grid: Some(Grid {
            header,
            rows,
            numeric,
        }),
        bullets,
        ..Section::default()
    }
}

/// A rule in one paragraph: title, document, requirement, metric, severity, confidence, scope,
/// and the statistic over realisations when the report has them.
fn rule_text(r: &RuleRow) -> String {
    let mut text = rule_requirement(r);
    if let Some(s) = &r.statistic {
        text.push_str(&format!(" Statistic over realisations: {}", s.statistic));
        match s.from {
            crate::rules::StatisticFrom::Rule => {}
            crate::rules::StatisticFrom::File => text.push_str(" (the rule file's default)"),
            crate::rules::StatisticFrom::Default => {
                text.push_str(" (the default: the worst realisation)")
            }
        }
        if let Some(c) = s.confidence {
            text.push_str(&format!(", confidence {}", c.as_str()));
        }
        match &s.reason {
            Some(why) => text.push_str(&format!(": {why}")),
            None => text.push('.'),
        }
    }
    text
}

/// A rule's paragraph without the statistic.
fn rule_requirement(r: &RuleRow) -> String {
    format!(
        "{} — {}{}. Requirement: {}. Metric: `{}` ({}). Severity: {}{}. Source confidence: {}{}. Applies to: {}.",
        r.title,
        r.document,
        r.clause
            .as_ref()
            .map(|c| format!(", {c}"))
            .unwrap_or_default(),
        r.requirement,
        r.metric,
        r.metric_title,
        r.severity.as_str(),
        r.warn_at
            .map(|w| format!(", warning at utilisation ≥ {}", crate::fmt::utilisation(w)))
            .unwrap_or_default(),
        r.confidence.as_str(),
        if r.unverified {
            " (UNVERIFIED: get the standard's text before relying on this limit)"
        } else {
            ""
        },
        r.applies_to,
    )
}

/// `text` without its trailing ` unit` (the column heading names it).
fn without_unit(text: &str, unit: &str) -> String {
    if unit.is_empty() {
        return text.to_string();
    }
    text.strip_suffix(unit)
        .map(|t| t.trim_end().to_string())
        .unwrap_or_else(|| text.to_string())
}

/// The cells of one finding in its rule's table; values in `unit` stand without it.
fn finding_cells(f: &FindingRow, unit: &str) -> Vec<String> {
    let measured = match (&f.measured, &f.reduction) {
        (Some(m), Some(red)) => format!(
            "{} (reduction {})",
            without_unit(&m.text, unit),
            red.achieved_text
        ),
        (Some(m), None) => without_unit(&m.text, unit),
        (None, _) => "—".into(),
    } + &statistic_suffix(f.statistic.as_ref());
    vec![
        f.design.clone(),
        format!("{} {}", f.mark, f.status.as_str()),
        measured,
        match (&f.limit, &f.limit_basis) {
            (Some(l), Some(b)) => format!("{} ({b})", without_unit(&l.text, unit)),
            (Some(l), None) => without_unit(&l.text, unit),
            (None, _) => "—".into(),
        },
        f.utilisation_text.clone(),
        f.margin
            .as_ref()
            .map(|m| without_unit(&m.text, unit))
            .unwrap_or_else(|| "—".into()),
        if f.effect == "skipped" || f.effect == "reference" {
            f.reason.clone()
        } else {
            f.at.clone()
        }
        .unwrap_or_default(),
    ]
}

/// Over the realisations of a random irregularity, every metric's summary statistics for each
/// design, on the severe side (`None` without realisations).
fn realisation_statistics(report: &Report) -> Option<Section> {
    let mut rows = Vec::new();
    for m in &report.metrics {
        for c in &m.values {
            let (Some(_), Some(s)) = (&c.value, &c.statistic) else {
                continue;
            };
            // The severe side: the smallest values for a metric whose cell is its `p0`.
            let low = s.of.statistic == "p0";
            let [max, min, mean, sd, hi2, lo2, p5, p95] = s.summary();
            let (spread, quantile) = if low { (lo2, p5) } else { (hi2, p95) };
            rows.push(vec![
                m.id.to_string(),
                c.design.clone(),
                s.of.realisations.to_string(),
                format!(
                    "{} ({})",
                    if low { &min.text } else { &max.text },
                    s.of.statistic
                ),
                mean.text.clone(),
                sd.text.clone(),
                spread.text.clone(),
                quantile.text.clone(),
            ]);
        }
    }
    if rows.is_empty() {
        return None;
    }
    Some(Section {
        title: "Metrics over the realisations".into(),
        level: 2,
        paragraphs: vec![
            "Each metric's statistics over the realisations of each design's random \
             irregularity, on the severe side: for the minimum bearing reactions the smallest \
             value (p0), mean − 2 sd and the 5 % quantile, for every other metric the largest \
             value, mean + 2 sd and the 95 % quantile (sd: the sample standard deviation; \
             quantiles interpolate linearly between order statistics). The JSON report has \
             both sides and every realisation's value."
                .into(),
        ],
        grid: Some(Grid {
            header: [
                "metric",
                "design",
                "n",
                "most severe",
                "mean",
                "sd",
                "mean ± 2 sd",
                "p95 / p5",
            ]
            .map(String::from)
            .to_vec(),
            rows,
            numeric: vec![false, false, true, true, true, true, true, true],
        }),
        ..Section::default()
    })
}

/// Every registered metric for every design.
fn metrics(report: &Report) -> Section {
    let mut header = vec!["metric".to_string(), "id".into()];
    header.extend(report.designs.iter().map(column));
    let rows = report
        .metrics
        .iter()
        .map(|m| {
            let mut row = vec![m.title.to_string(), m.id.to_string()];
            row.extend(m.values.iter().map(|c| {
                c.value
                    .as_ref()
                    .map(|v| {
                        v.text.clone() + &statistic_suffix(c.statistic.as_ref().map(|s| &s.of))
                    })
                    .unwrap_or_else(|| "n/a".into())
            }));
            row
        })
        .collect();
    let mut numeric = vec![false, false];
    numeric.extend(report.designs.iter().map(|_| true));
    Section {
        title: "Metrics".into(),
        level: 2,
        paragraphs: vec!["Every registered metric (`trackcheck explain METRIC` says how each is computed); n/a: the metric does not exist for that track.".into()],
        grid: Some(Grid { header, rows, numeric }),
        bullets: Vec::new(),
        ..Section::default()
    }
}

/// A band table (levels or insertion loss) as a subsection.
fn band_section(title: String, paragraph: String, b: &super::BandTable) -> Section {
    Section {
        title,
        level: 3,
        paragraphs: vec![paragraph],
        grid: Some(band_grid(b)),
        bullets: Vec::new(),
        ..Section::default()
    }
}

/// A band table (levels or insertion loss) as a grid: one row per band, one column per design.
fn band_grid(b: &super::BandTable) -> Grid {
    let mut header = vec!["band".to_string()];
    header.extend(b.designs.iter().cloned());
    let rows = b
        .rows
        .iter()
        .map(|r| {
            let mut row = vec![r.band_text.clone()];
            row.extend(r.levels.iter().map(|l| {
                l.as_ref()
                    .map(|v| v.text.clone())
                    .unwrap_or_else(|| "—".into())
            }));
            row
        })
        .collect();
    let mut numeric = vec![true];
    numeric.extend(b.designs.iter().map(|_| true));
    Grid {
        header,
        rows,
        numeric,
    }
}

/// `text` split at its backtick code spans (`` `track.deflection.max` ``): `(is_code, part)`
/// in order, backticks removed, so that HTML, LaTeX and Word set code as code instead of
/// printing the backticks (Markdown keeps them; an unpaired backtick stays text).
pub fn code_spans(text: &str) -> Vec<(bool, &str)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(open) = rest.find('`') {
        let Some(len) = rest[open + 1..].find('`') else {
            break;
        };
        if open > 0 {
            out.push((false, &rest[..open]));
        }
        out.push((true, &rest[open + 1..open + 1 + len]));
        rest = &rest[open + 2 + len..];
    }
    if !rest.is_empty() {
        out.push((false, rest));
    }
    out
}

#[cfg(test)]
mod code_span_tests {
    use super::code_spans;

    #[test]
    fn spans_split_at_paired_backticks() {
        assert_eq!(
            code_spans("Metric: `a.b` (x), `c`."),
            vec![
                (false, "Metric: "),
                (true, "a.b"),
                (false, " (x), "),
                (true, "c"),
                (false, ".")
            ]
        );
        assert_eq!(code_spans("no code"), vec![(false, "no code")]);
        assert_eq!(code_spans("odd ` tick"), vec![(false, "odd ` tick")]);
    }
}
