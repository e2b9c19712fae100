//! GitHub Actions workflow commands: every failure and warning of a check or compare report as
//! an `::error` or `::warning` annotation on the design file, at the line of the value the
//! rule's help suggests changing where the file (or the preset it extends) sets it
//! ([`super::Fix`]), then the summary as a `::notice`. The reference's findings are annotated
//! only when it is judged (`--judge-baseline`). Any other document is written as terminal
//! text, which the job log shows as it is.

use std::io;

use super::emit::{Document, Emitter, Style};
use super::{FindingRow, Report};

/// The GitHub Actions emitter.
pub struct Github;

impl Emitter for Github {
    fn emit(&self, doc: &dyn Document, style: &Style, out: &mut dyn io::Write) -> io::Result<()> {
        match doc.report() {
            Some(report) => write_report(report, out),
            None => super::table::emit_sections_styled(&doc.sections(), style, out),
        }
    }
}

/// Escapes a workflow command's message (`%`, CR, LF).
pub fn escape_data(s: &str) -> String {
    s.replace('%', "%25")
        .replace('\r', "%0D")
        .replace('\n', "%0A")
}

/// Escapes a workflow command's property value (as [`escape_data`], and `:` and `,`).
pub fn escape_property(s: &str) -> String {
    escape_data(s).replace(':', "%3A").replace(',', "%2C")
}

/// One annotation line for a finding of `file`.
pub fn annotation(report: &Report, f: &FindingRow, file: &str) -> String {
    let level = if f.effect == "fail" {
        "error"
    } else {
        "warning"
    };
    let mut props = vec![format!("file={}", escape_property(file))];
    if let Some(line) = f.fix.as_ref().and_then(|x| x.line) {
        props.push(format!("line={line}"));
    }
    props.push(format!(
        "title={}",
        escape_property(&format!("{}: {}", f.design, f.rule))
    ));
    let mut message = f.message.clone();
    if let Some(at) = &f.at {
        message.push_str(&format!("\nwhere: {at}"));
    }
    if let Some(case) = f.judged_on() {
        message.push_str(&format!("\ncase: {case}"));
    }
    if let Some(r) = report.rule(&f.rule) {
        message.push_str(&format!("\nhelp: {}", r.help));
    }
    if let Some(fix) = &f.fix {
        message.push_str(&format!("\nvalue to change: `{}`", fix.key));
    }
    format!("::{level} {}::{}", props.join(","), escape_data(&message))
}

fn write_report(report: &Report, out: &mut dyn io::Write) -> io::Result<()> {
    for f in report.problems() {
        let file = report
            .design(&f.design)
            .map(|d| d.file.as_str())
            .unwrap_or_default();
        writeln!(out, "{}", annotation(report, f, file))?;
    }
    writeln!(
        out,
        "::notice title=trackcheck::{}",
        escape_data(&report.summary)
    )
}
