//! A standalone LaTeX document (article class, no packages beyond the kernel's `inputenc`
//! defaults): `tabular` tables with `\hline` rules. Every input text is escaped; the few
//! non-ASCII symbols the report uses are written as LaTeX commands so that pdfLaTeX compiles
//! the file as is.

use std::io;

use super::Report;
use super::layout::sections;

/// Escapes text for LaTeX: the ten special characters and the report's Unicode symbols.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' => out.push_str("\\&"),
            '%' => out.push_str("\\%"),
            '$' => out.push_str("\\$"),
            '#' => out.push_str("\\#"),
            '_' => out.push_str("\\_"),
            '{' => out.push_str("\\{"),
            '}' => out.push_str("\\}"),
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            '<' => out.push_str("\\textless{}"),
            '>' => out.push_str("\\textgreater{}"),
            '≤' => out.push_str("$\\le$"),
            '≥' => out.push_str("$\\ge$"),
            '²' => out.push_str("\\textsuperscript{2}"),
            '³' => out.push_str("\\textsuperscript{3}"),
            '⁻' => out.push_str("\\textsuperscript{-}"),
            '⁶' => out.push_str("\\textsuperscript{6}"),
            '·' => out.push_str("$\\cdot$"),
            '×' => out.push_str("$\\times$"),
            '−' => out.push_str("$-$"),
            '—' => out.push_str("---"),
            '–' => out.push_str("--"),
            '✗' => out.push_str("$\\times$"),
            '✓' => out.push_str("ok"),
            'µ' | 'μ' => out.push_str("$\\mu$"),
            'η' => out.push_str("$\\eta$"),
            'λ' => out.push_str("$\\lambda$"),
            'ω' => out.push_str("$\\omega$"),
            'Δ' => out.push_str("$\\Delta$"),
            '∞' => out.push_str("$\\infty$"),
            '`' => out.push_str("\\texttt{`}"),
            '\n' => out.push(' '),
            c if c.is_ascii() => out.push(c),
            // Anything else from user input: keep it visible without breaking the build.
            c => out.push_str(&format!("\\texttt{{[U+{:04X}]}}", c as u32)),
        }
    }
    out
}

/// Writes the report as a LaTeX document.
pub fn emit(report: &Report, out: &mut dyn io::Write) -> io::Result<()> {
    writeln!(out, "\\documentclass[a4paper,10pt]{{article}}")?;
    writeln!(out, "\\usepackage[T1]{{fontenc}}")?;
    writeln!(out, "\\usepackage[margin=15mm,landscape]{{geometry}}")?;
    writeln!(out, "\\begin{{document}}")?;
    for s in sections(report) {
        let cmd = match s.level {
            1 => "section*",
            2 => "subsection*",
            _ => "subsubsection*",
        };
        writeln!(out, "\\{cmd}{{{}}}", escape(&s.title))?;
        for p in &s.paragraphs {
            writeln!(out, "{}\n", escape(p))?;
        }
        if let Some(g) = &s.grid {
            let spec: String = g
                .numeric
                .iter()
                .map(|&n| if n { 'r' } else { 'l' })
                .collect();
            writeln!(out, "{{\\small")?;
            writeln!(
                out,
                "\\begin{{tabular}}{{|{}|}}",
                spec.chars().map(String::from).collect::<Vec<_>>().join("|")
            )?;
            writeln!(out, "\\hline")?;
            let h: Vec<String> = g.header.iter().map(|c| escape(c)).collect();
            writeln!(out, "{} \\\\", h.join(" & "))?;
            writeln!(out, "\\hline")?;
            for r in &g.rows {
                let cells: Vec<String> = r.iter().map(|c| escape(c)).collect();
                writeln!(out, "{} \\\\", cells.join(" & "))?;
            }
            writeln!(out, "\\hline")?;
            writeln!(out, "\\end{{tabular}}}}")?;
            writeln!(out)?;
        }
        if !s.bullets.is_empty() {
            writeln!(out, "\\begin{{itemize}}")?;
            for b in &s.bullets {
                writeln!(out, "\\item {}", escape(b))?;
            }
            writeln!(out, "\\end{{itemize}}")?;
        }
    }
    writeln!(out, "\\end{{document}}")?;
    Ok(())
}
