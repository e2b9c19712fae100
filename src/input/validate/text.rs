//! Text that reaches reports, figures, file names and the terminal: the design's `name` (also
//! when it is the file's name), its `description` and the fastener `type`, the names of a
//! load-case file and of its cases (`crate::input::cases`), and every text field of a rule file
//! (`crate::rules::spec`). This is the one check of input text, `trackcheck::input::text`.
//!
//! A control character (NUL, BEL, ESC, DEL, a C1 control, …) there would make an SVG
//! ill-formed XML or send escape sequences to the terminal; a character that reorders or hides
//! text (a bidirectional control such as U+202E, a zero-width space, a line separator:
//! [`crate::fmt::escape::is_deceptive`]) can make a report line read differently from what it
//! says. Either is an error pointed at the value. Free text (`description`, a rule's `help`)
//! may hold line breaks and tabs; one-line text (names, titles, `fastener.type`) may not. A
//! name must also hold something to show.

use super::super::code;
use super::super::raw::{RawDesign, S};
use super::{Ctx, ValueProblem};
use crate::fmt::escape;
use crate::yaml::Spanned;

/// What a text field may hold besides printable text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Text {
    /// One line: no line break, no tab (names, titles: table cells, headings, file names).
    Line,
    /// Free text: line breaks and tabs allowed (descriptions, help).
    Free,
}

/// The first character of `s` that text of this kind may not hold, with its position in
/// characters: a control character (line feed and tab allowed in [`Text::Free`]) or one that
/// reorders or hides text ([`escape::is_deceptive`]).
pub(crate) fn forbidden_character(s: &str, kind: Text) -> Option<(usize, char)> {
    s.chars().enumerate().find(|&(_, c)| {
        (c.is_control() && !(kind == Text::Free && matches!(c, '\n' | '\t')))
            || escape::is_deceptive(c)
    })
}

/// How a forbidden character is named to the user: `the control character U+0007 (BEL)`,
/// `the bidirectional control U+202E (right-to-left override)`.
pub(crate) fn describe(c: char) -> String {
    let name = match c {
        '\0' => " (NUL)",
        '\u{7}' => " (BEL)",
        '\u{8}' => " (backspace)",
        '\t' => " (tab)",
        '\n' => " (line break)",
        '\r' => " (carriage return)",
        '\u{1b}' => " (ESC)",
        '\u{7f}' => " (DEL)",
        '\u{200B}' => " (zero-width space)",
        '\u{200E}' => " (left-to-right mark)",
        '\u{200F}' => " (right-to-left mark)",
        '\u{202A}' => " (left-to-right embedding)",
        '\u{202B}' => " (right-to-left embedding)",
        '\u{202C}' => " (pop directional formatting)",
        '\u{202D}' => " (left-to-right override)",
        '\u{202E}' => " (right-to-left override)",
        '\u{2028}' => " (line separator)",
        '\u{2029}' => " (paragraph separator)",
        '\u{2060}' => " (word joiner)",
        '\u{2066}' => " (left-to-right isolate)",
        '\u{2067}' => " (right-to-left isolate)",
        '\u{2068}' => " (first strong isolate)",
        '\u{2069}' => " (pop directional isolate)",
        '\u{FEFF}' => " (zero-width no-break space)",
        _ => "",
    };
    let what = if c.is_control() {
        "the control character"
    } else if matches!(c, '\u{061C}' | '\u{200E}' | '\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
    {
        "the bidirectional control"
    } else {
        "the invisible character"
    };
    format!("{what} U+{:04X}{name}", c as u32)
}

/// `the control character U+001B (ESC) at character 1`: what of `s` text of this `kind` may
/// not hold, and where.
fn found(s: &str, kind: Text) -> Option<(String, char)> {
    let (i, c) = forbidden_character(s, kind)?;
    Some((format!("{} at character {}", describe(c), i + 1), c))
}

/// Why `path` must be printable text, and how to write it (the help line).
fn help(path: &str, c: char, kind: Text) -> String {
    let why = if c.is_control() {
        "a control character can send commands to the terminal and breaks SVG and XML"
    } else {
        "a character that reorders or hides text can make a report line read differently \
         from what it says"
    };
    format!(
        "{path} is shown in reports, figures and on the terminal, and {why}; write it as \
         printable text{}",
        match kind {
            Text::Free => " (line breaks and tabs are allowed)",
            Text::Line => " on one line, without tabs",
        }
    )
}

/// The problem of the text `s` of the field at the dotted `path`, if it holds a character
/// text of this `kind` may not ([`forbidden_character`]). Every check of input text is this
/// one (design, load-case and rule files).
pub(crate) fn problem(path: &str, s: &str, kind: Text) -> Option<ValueProblem> {
    let (what, c) = found(s, kind)?;
    Some(ValueProblem {
        code: code::TEXT,
        message: format!("`{path}` holds {what}"),
        label: "not printable text".into(),
        help: help(&format!("`{path}`"), c, kind),
        warning: false,
    })
}

/// Checks the text field at `path`; whether it passed.
pub(crate) fn check(ctx: &mut Ctx, v: &Spanned<String>, path: &str, kind: Text) -> bool {
    match problem(path, &v.value, kind) {
        Some(p) => {
            ctx.report(p, v.span);
            false
        }
        None => true,
    }
}

/// Checks a name taken from the file's name (`file`, as the user wrote it) because the file
/// has no `name:` (`what`: `design`, `load-case file`); the problem points at the top of the
/// file. Whether it passed.
pub(crate) fn file_name(ctx: &mut Ctx, name: &str, file: &str, what: &str) -> bool {
    let Some((found, c)) = found(name, Text::Line) else {
        return true;
    };
    let at = ctx.top;
    ctx.error(
        code::TEXT,
        format!(
            "the {what}'s name, taken from the file name {}, holds {found}",
            escape::path(file)
        ),
        at,
        "no `name:` here: the name is the file's".into(),
        Some(format!(
            "give the {what} a `name:`, or rename the file; {}",
            help("the name", c, Text::Line)
        )),
    );
    false
}

fn check_opt(ctx: &mut Ctx, v: &S<String>, path: &str, kind: Text) {
    if let Some(v) = v {
        check(ctx, v, path, kind);
    }
}

/// Checks the design's text fields (a name taken from the file name is checked by
/// [`file_name`] where it is taken).
pub(super) fn texts(ctx: &mut Ctx, raw: &RawDesign) {
    if let Some(v) = &raw.name {
        if v.value.trim().is_empty() {
            ctx.error(
                code::TEXT,
                "`name` is empty".into(),
                v.span,
                "no name to show".into(),
                Some(
                    "give the design a name of printable text, or leave `name:` out to use \
                     the file name"
                        .into(),
                ),
            );
        } else {
            check(ctx, v, "name", Text::Line);
        }
    }
    check_opt(ctx, &raw.description, "description", Text::Free);
    if let Some(f) = &raw.fastener {
        check_opt(ctx, &f.value.type_name, "fastener.type", Text::Line);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// NUL, BEL and ESC are found where they are; line breaks and tabs only where text may
    /// have them; bidirectional controls and invisible characters nowhere.
    #[test]
    fn forbidden_characters() {
        assert_eq!(forbidden_character("ok name", Text::Line), None);
        assert_eq!(
            forbidden_character("a\u{7}b", Text::Line),
            Some((1, '\u{7}'))
        );
        assert_eq!(
            forbidden_character("\u{1b}[31mred", Text::Line),
            Some((0, '\u{1b}'))
        );
        assert_eq!(forbidden_character("x\0", Text::Free), Some((1, '\0')));
        assert_eq!(forbidden_character("line 1\nline 2\tend", Text::Free), None);
        assert_eq!(
            forbidden_character("line 1\nline 2", Text::Line),
            Some((6, '\n'))
        );
        assert_eq!(forbidden_character("a\rb", Text::Free), Some((1, '\r')));
        assert_eq!(
            forbidden_character("x\u{85}", Text::Free),
            Some((1, '\u{85}'))
        );
        for c in [
            '\u{202E}', '\u{202C}', '\u{200B}', '\u{2028}', '\u{2066}', '\u{FEFF}',
        ] {
            let s = format!("ab{c}c");
            assert_eq!(forbidden_character(&s, Text::Free), Some((2, c)), "{c:?}");
        }
        // Scripts that need the joiners, and ordinary Unicode, are text.
        assert_eq!(
            forbidden_character(
                "mi\u{200C}khaham \u{1F469}\u{200D}\u{1F527} Ü µ ≤",
                Text::Line
            ),
            None
        );
        assert_eq!(describe('\u{1b}'), "the control character U+001B (ESC)");
        assert_eq!(describe('\u{85}'), "the control character U+0085");
        assert_eq!(
            describe('\u{202E}'),
            "the bidirectional control U+202E (right-to-left override)"
        );
        assert_eq!(
            describe('\u{200B}'),
            "the invisible character U+200B (zero-width space)"
        );
    }
}
