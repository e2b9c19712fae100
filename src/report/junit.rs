//! JUnit XML for CI test reporters (GitLab, Jenkins, GitHub test-report actions): a check or
//! compare report as one `<testsuite>` per design and one `<testcase>` per rule, a failing
//! rule as a `<failure>` with its sentence, a rule that does not apply (or the reference's
//! relative rules, or any rule of a reference that is not judged) as `<skipped>` with the
//! reason, a warning as a passing case with the warning in `<system-out>`. Any other document
//! is one passing test case holding its text.

use std::io;

use super::emit::{Document, Emitter, Style};
use super::{DesignRow, FindingRow, Report};
use crate::fmt::escape::xml;

/// The JUnit emitter.
pub struct Junit;

impl Emitter for Junit {
    fn emit(&self, doc: &dyn Document, _: &Style, out: &mut dyn io::Write) -> io::Result<()> {
        writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#)?;
        match doc.report() {
            Some(report) => write_report(report, out),
            None => {
                let mut text = Vec::new();
                super::table::emit_sections(&doc.sections(), &mut text)?;
                let text = String::from_utf8_lossy(&text);
                writeln!(
                    out,
                    r#"<testsuites name="trackcheck" tests="1" failures="0">"#
                )?;
                writeln!(
                    out,
                    r#"  <testsuite name="trackcheck" tests="1" failures="0" errors="0" skipped="0">"#
                )?;
                writeln!(
                    out,
                    r#"    <testcase classname="trackcheck" name="output">"#
                )?;
                writeln!(out, "      <system-out>{}</system-out>", xml(&text))?;
                writeln!(out, "    </testcase>")?;
                writeln!(out, "  </testsuite>")?;
                writeln!(out, "</testsuites>")
            }
        }
    }
}

/// How a finding shows as a test case.
enum Case<'a> {
    Pass,
    Warning(&'a str),
    Failure(&'a str),
    Skipped(String),
}

fn case<'a>(d: &DesignRow, f: &'a FindingRow) -> Case<'a> {
    let reason = || f.reason.clone().unwrap_or_else(|| f.message.clone());
    match f.effect {
        "skipped" | "reference" => Case::Skipped(reason()),
        "fail" | "warning" if !d.judged => Case::Skipped(format!(
            "reference design, not judged (--judge-baseline judges it): {}",
            f.message
        )),
        "fail" => Case::Failure(&f.message),
        "warning" => Case::Warning(&f.message),
        _ => Case::Pass,
    }
}

fn write_report(report: &Report, out: &mut dyn io::Write) -> io::Result<()> {
    let cases: Vec<(&DesignRow, Vec<(&FindingRow, Case<'_>)>)> = report
        .designs
        .iter()
        .map(|d| {
            let cs = report
                .findings
                .iter()
                .filter(|f| f.design == d.name)
                .map(|f| (f, case(d, f)))
                .collect();
            (d, cs)
        })
        .collect();
    let count = |pred: fn(&Case<'_>) -> bool| -> usize {
        cases
            .iter()
            .map(|(_, cs)| cs.iter().filter(|(_, c)| pred(c)).count())
            .sum()
    };
    let tests: usize = cases.iter().map(|(_, cs)| cs.len()).sum();
    let failures = count(|c| matches!(c, Case::Failure(_)));
    let skipped = count(|c| matches!(c, Case::Skipped(_)));
    writeln!(
        out,
        r#"<testsuites name="{}" tests="{tests}" failures="{failures}" errors="0" skipped="{skipped}">"#,
        xml(&report.title)
    )?;
    for (d, cs) in &cases {
        let failures = cs
            .iter()
            .filter(|(_, c)| matches!(c, Case::Failure(_)))
            .count();
        let skipped = cs
            .iter()
            .filter(|(_, c)| matches!(c, Case::Skipped(_)))
            .count();
        let name = match d.rank {
            Some(_) => d.name.clone(),
            None => format!("{} (reference)", d.name),
        };
        writeln!(
            out,
            r#"  <testsuite name="{}" tests="{}" failures="{failures}" errors="0" skipped="{skipped}" file="{}">"#,
            xml(&name),
            cs.len(),
            xml(&d.file)
        )?;
        for (f, c) in cs {
            write!(
                out,
                r#"    <testcase classname="trackcheck.{}" name="{}" file="{}""#,
                xml(&d.name),
                xml(&f.rule),
                xml(&d.file)
            )?;
            if let Some(line) = f.fix.as_ref().and_then(|x| x.line) {
                write!(out, r#" line="{line}""#)?;
            }
            match c {
                Case::Pass => writeln!(out, "/>")?,
                Case::Failure(m) => {
                    writeln!(out, ">")?;
                    writeln!(
                        out,
                        r#"      <failure message="{}" type="{}">{}</failure>"#,
                        xml(m),
                        xml(&f.rule),
                        xml(&details(report, f))
                    )?;
                    writeln!(out, "    </testcase>")?;
                }
                Case::Warning(m) => {
                    writeln!(out, ">")?;
                    writeln!(out, "      <system-out>warning: {}</system-out>", xml(m))?;
                    writeln!(out, "    </testcase>")?;
                }
                Case::Skipped(why) => {
                    writeln!(out, ">")?;
                    writeln!(out, r#"      <skipped message="{}"/>"#, xml(why))?;
                    writeln!(out, "    </testcase>")?;
                }
            }
        }
        writeln!(out, "  </testsuite>")?;
    }
    writeln!(out, "</testsuites>")
}

/// A failure's body: the sentence, where, the load case or statistic it is judged on, the
/// requirement and the help, one per line.
fn details(report: &Report, f: &FindingRow) -> String {
    let mut lines = vec![f.message.clone()];
    if let Some(at) = &f.at {
        lines.push(format!("where: {at}"));
    }
    if let Some(case) = f.judged_on() {
        lines.push(format!("case: {case}"));
    }
    if let Some(r) = report.rule(&f.rule) {
        lines.push(format!("requirement: {}", r.requirement));
        lines.push(format!("help: {}", r.help));
    }
    lines.join("\n")
}
