//! Escaping of text (from input files or the tool) for every output language: HTML (and SVG,
//! which shares its rules), LaTeX and Markdown. Every text that comes from an input file passes
//! through one of these wherever it lands (XML for JUnit reports too). Text for the terminal
//! and file paths in any output go through [`visible`] and [`path`].

use std::borrow::Cow;
use std::path::Path;

/// Whether `c` reorders or hides text where it is shown, so that a line can read differently
/// from what it holds: the bidirectional controls (U+061C, U+200E, U+200F, U+202A–U+202E,
/// U+2066–U+2069), the invisible U+200B (zero-width space), U+2060–U+2064 and U+FEFF, and the
/// line and paragraph separators U+2028, U+2029. The zero-width non-joiner and joiner
/// (U+200C, U+200D) are not among them: Persian, the Indic scripts and emoji need them, and
/// they move nothing. Input text may not hold these (`trackcheck::input::text`).
pub fn is_deceptive(c: char) -> bool {
    matches!(
        c,
        '\u{061C}'
            | '\u{200B}'
            | '\u{200E}'
            | '\u{200F}'
            | '\u{202A}'..='\u{202E}'
            | '\u{2028}'
            | '\u{2029}'
            | '\u{2060}'..='\u{2064}'
            | '\u{2066}'..='\u{2069}'
            | '\u{FEFF}'
    )
}

/// Whether [`visible`] escapes `c`: a control character (C0, DEL, C1) or an [`is_deceptive`]
/// one.
pub fn is_hidden(c: char) -> bool {
    c.is_control() || is_deceptive(c)
}

/// `s` with every [`is_hidden`] character for which `escape` holds written as `\u{1b}`.
fn escape_hidden(s: &str, escape: impl Fn(char) -> bool) -> Cow<'_, str> {
    if !s.chars().any(|c| is_hidden(c) && escape(c)) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if is_hidden(c) && escape(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// Text as the terminal and every report may show it: each control character (NUL, BEL, ESC,
/// tab, line break, DEL, C1 …) and each [`is_deceptive`] character written as a Rust-style
/// escape, `\u{1b}`, `\u{202e}`; other text unchanged. Input text is checked not to hold
/// these; this is for text that is not (file paths, values quoted back in diagnostics).
pub fn visible(s: &str) -> Cow<'_, str> {
    escape_hidden(s, |_| true)
}

/// As [`visible`], with line breaks kept (a diagnostic's help may span lines).
pub fn visible_lines(s: &str) -> Cow<'_, str> {
    escape_hidden(s, |c| c != '\n')
}

/// A file path as every output shows it (terminal lines, diagnostics, reports, annex files):
/// its text (non-UTF-8 bytes as U+FFFD) with control and [`is_deceptive`] characters escaped
/// ([`visible`]): `p\u{1b}]0;T\u{7}.yaml`. The one way a path is displayed.
pub fn path(p: impl AsRef<Path>) -> String {
    visible(&p.as_ref().to_string_lossy()).into_owned()
}

/// Escapes text for HTML element content and attribute values.
pub fn html(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// Escapes text for XML element content and attribute values (JUnit): as [`html`], with the
/// control characters XML 1.0 cannot hold (all but tab, line feed and carriage return)
/// dropped.
pub fn xml(s: &str) -> String {
    let kept: String = s
        .chars()
        .filter(|&c| !c.is_control() || matches!(c, '\t' | '\n' | '\r'))
        .collect();
    html(&kept)
}

/// Escapes text for LaTeX: the ten special characters and the report's Unicode symbols.
pub fn latex(s: &str) -> String {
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
            '✓' => out.push_str("$\\checkmark$"),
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

/// Escapes text for a Markdown (CommonMark, GitHub-flavoured) table cell, heading or
/// paragraph, so that it reads as the text it is and nothing in it is markup: the inline
/// specials `\\`, `` ` ``, `*`, `_`, `[`, `]`, `~` (strikethrough) and the table's `|` get a
/// backslash (CommonMark's backslash escapes), as does a `#` that starts the text (a heading);
/// the HTML-significant `<`, `>`, `&` become entities (no inline HTML, no autolink); newlines
/// become spaces. With `[` and `]` escaped no link or image can open, so `(`, `)` and `!` stay
/// as they are. Backticks of the tool's own text are escaped too, so Markdown shows them as
/// every other format does.
pub fn markdown(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for (i, c) in s.chars().enumerate() {
        match c {
            '\\' | '`' | '*' | '_' | '[' | ']' | '~' | '|' => {
                out.push('\\');
                out.push(c);
            }
            '#' if i == 0 => out.push_str("\\#"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '&' => out.push_str("&amp;"),
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every CommonMark inline special of input text is escaped, so nothing renders as
    /// emphasis, a link, a code span, strikethrough, inline HTML or a heading; other text,
    /// parentheses and `!` included, is as written.
    #[test]
    fn markdown_specials_are_escaped() {
        assert_eq!(
            markdown("a|b **bold** <u>u</u> [link](http://x) `code` \\| end"),
            r"a\|b \*\*bold\*\* &lt;u&gt;u&lt;/u&gt; \[link\](http://x) \`code\` \\\| end"
        );
        assert_eq!(
            markdown("_em_ ~~del~~ ![img](x)"),
            r"\_em\_ \~\~del\~\~ !\[img\](x)"
        );
        assert_eq!(markdown("# heading, #2"), r"\# heading, #2");
        assert_eq!(markdown("two\nlines"), "two lines");
        assert_eq!(markdown("RPFS (K12) 3.58 mm ≤ 4"), "RPFS (K12) 3.58 mm ≤ 4");
    }

    /// Control characters and characters that reorder or hide text are written as escapes;
    /// the joiners and ordinary Unicode are not.
    #[test]
    fn hidden_characters_are_made_visible() {
        assert_eq!(
            path("p\u{1b}]0;TITLE\u{7},x:y%%.yaml"),
            r"p\u{1b}]0;TITLE\u{7},x:y%%.yaml"
        );
        assert_eq!(
            visible("a\u{202e}b\u{202c}c\u{200b}d\u{2028}e\u{85}f\tg"),
            r"a\u{202e}b\u{202c}c\u{200b}d\u{2028}e\u{85}f\u{9}g"
        );
        assert_eq!(visible_lines("a\nb\u{7}"), "a\nb\\u{7}");
        let ok = "Ü µ ≤ mi\u{200C}khaham \u{1F469}\u{200D}\u{1F527}";
        assert!(matches!(visible(ok), Cow::Borrowed(s) if s == ok));
    }
}
