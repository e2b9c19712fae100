//! The tender annex of a judged outcome (synthetic solutions, no solve): the page is
//! self-contained, and the directory is written whole or not at all.

use std::path::{Path, PathBuf};

use super::synthetic_plan;
use crate::annex::{AnnexError, MARKER, parameter_tables, write_dir, write_html};
use crate::pipeline::{Outcome, judge};

/// The outcome of the synthetic pair (design B's name needs escaping) with the annex figures,
/// judged on the built-in rules.
fn synthetic() -> Outcome {
    let (mut plan, sols) = synthetic_plan(3.7e-3, crate::rules::spec::default_rules());
    plan.options.annex_figures = true;
    judge(&plan, sols).unwrap()
}

/// The annex page of a judged outcome parses as XML, inlines every figure (overlaid and per
/// design), references nothing outside itself and carries every design's parameter tables
/// with units.
#[test]
fn annex_page_is_self_contained() {
    let outcome = synthetic();
    let input = outcome.annex_input().unwrap();
    let mut buf = Vec::new();
    write_html(&input, &mut buf).unwrap();
    let html = String::from_utf8(buf).unwrap();
    let doc = roxmltree::Document::parse_with_options(
        &html,
        roxmltree::ParsingOptions {
            allow_dtd: true,
            ..Default::default()
        },
    )
    .unwrap();
    let svgs = doc.descendants().filter(|n| n.has_tag_name("svg")).count();
    let annex = outcome.annex.as_ref().unwrap();
    assert!(!annex.overlay.is_empty());
    assert_eq!(annex.per_design.len(), 2);
    assert_eq!(
        svgs,
        annex.overlay.len() + annex.per_design.iter().map(Vec::len).sum::<usize>()
    );
    for n in doc.descendants().filter(|n| n.is_element()) {
        for a in n.attributes() {
            let v = a.value();
            assert!(
                !(a.name() == "src" || a.name() == "href")
                    || v.starts_with("url(#")
                    || v.starts_with('#'),
                "{a:?}"
            );
        }
        assert!(
            !n.has_tag_name("link") && !n.has_tag_name("script") && !n.has_tag_name("img"),
            "{n:?}"
        );
    }
    // Element ids are unique across the inlined figures.
    let mut ids: Vec<&str> = doc
        .descendants()
        .filter_map(|n| n.attribute("id"))
        .collect();
    let n = ids.len();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), n, "duplicate element ids");
    // The only URLs are XML namespace names, which are identifiers, not requests.
    let stripped = html
        .replace("http://www.w3.org/2000/svg", "")
        .replace("http://www.w3.org/1999/xhtml", "");
    assert!(!stripped.contains("http"), "external reference");
    assert!(!stripped.contains("@import") && !stripped.contains("url(http"));
    for t in parameter_tables(&outcome.designs) {
        assert!(
            html.contains(&format!("<h3>{}</h3>", crate::fmt::escape::html(t.title))),
            "{}",
            t.title
        );
        for (_, _, vals) in &t.rows {
            assert_eq!(vals.len(), 2);
        }
    }
    // Rail bending stiffness 1.3247e7 N·m² shows as 13.2 MN·m²; fastener 9e7 N/m as 90.0 kN/mm.
    assert!(html.contains("<td>MN·m²</td><td class=\"num\">13.2</td>"));
    assert!(html.contains("<td>kN/mm</td><td class=\"num\">90.0</td>"));
    assert!(html.contains("@media print{@page{size:A4"));
    assert!(html.contains(&outcome.report.tool));
}

/// An annex of the synthetic pair written to `dir`.
fn write_synthetic(dir: &Path, force: bool) -> Result<Vec<PathBuf>, AnnexError> {
    let outcome = synthetic();
    write_dir(dir, &outcome.annex_input().unwrap(), force)
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("trackcheck-annex-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Entries of a directory other than the annex itself, to see what a write left behind.
fn leftovers(parent: &Path, keep: &str) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(parent)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != keep)
        .collect();
    v.sort();
    v
}

/// Rewriting an earlier annex replaces it whole: a stale figure does not survive, and no
/// temporary directory is left beside it.
#[test]
fn rewriting_an_annex_drops_stale_files() {
    let parent = scratch("stale");
    let dir = parent.join("annex");
    let files = write_synthetic(&dir, false).unwrap();
    assert!(files.iter().all(|f| f.starts_with(&dir) && f.is_file()));
    std::fs::write(dir.join("figures/old.svg"), "<svg/>").unwrap();
    write_synthetic(&dir, false).unwrap();
    assert!(!dir.join("figures/old.svg").exists());
    assert!(dir.join("index.html").is_file() && dir.join(MARKER).is_file());
    assert!(
        leftovers(&parent, "annex").is_empty(),
        "{:?}",
        leftovers(&parent, "annex")
    );
    std::fs::remove_dir_all(&parent).unwrap();
}

/// A non-empty directory that is not an annex is refused and left untouched; `force` replaces
/// it.
#[test]
fn a_foreign_directory_needs_force() {
    let parent = scratch("foreign");
    let dir = parent.join("docs");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("notes.txt"), "mine").unwrap();
    let err = write_synthetic(&dir, false).unwrap_err();
    assert!(matches!(err, AnnexError::NotAnAnnex { .. }), "{err}");
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine"
    );
    assert!(!dir.join("index.html").exists());
    write_synthetic(&dir, true).unwrap();
    assert!(!dir.join("notes.txt").exists() && dir.join("index.html").is_file());
    assert!(leftovers(&parent, "docs").is_empty());
    std::fs::remove_dir_all(&parent).unwrap();
}

/// A write that fails leaves nothing behind: no annex, no temporary directory.
#[test]
fn a_failed_write_leaves_nothing() {
    let parent = scratch("fail");
    // The parent of the annex is a file, so nothing can be created under it.
    let blocker = parent.join("file");
    std::fs::write(&blocker, "x").unwrap();
    let err = write_synthetic(&blocker.join("annex"), false).unwrap_err();
    assert!(matches!(err, AnnexError::Io { .. }), "{err}");
    assert_eq!(leftovers(&parent, ""), vec!["file".to_string()]);
    std::fs::remove_dir_all(&parent).unwrap();
}

/// Text from input files is never markup and a path never carries a control character, in any
/// format or annex file: design B is named with every Markdown special, and the files have
/// ESC, BEL and a right-to-left override in their names (paths are not validated, they are
/// shown escaped). No output holds a control character but line breaks (and tabs, CR where
/// the format allows them) or a character that reorders or hides text (but the byte-order
/// mark opening a CSV file); Markdown shows the name as text, with each special escaped.
#[test]
fn hostile_names_and_paths_stay_text_in_every_output() {
    const NAME: &str = "a|b **bold** <u>u</u> [link](http://x) `code` _em_ ~~del~~ \\| end";
    let (mut plan, sols) = synthetic_plan(4.2e-3, crate::rules::spec::default_rules());
    plan.designs[0].file = "p\u{1b}]0;TITLE\u{7},x:y%%.yaml".into();
    plan.designs[1].file = "q\u{202e}lmay.yaml".into();
    plan.designs[1].design.name = NAME.into();
    plan.options.annex_figures = true;
    let outcome = judge(&plan, sols).unwrap();
    let clean = |what: &str, text: &str| {
        // A CSV file starts with a byte-order mark for spreadsheets: the tool's, not text.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let bad: Vec<char> = text
            .chars()
            .filter(|&c| crate::fmt::escape::is_hidden(c) && !matches!(c, '\n' | '\t' | '\r'))
            .collect();
        assert!(bad.is_empty(), "{what} holds {bad:?}");
    };
    use crate::report::Format;
    for f in [
        Format::Table,
        Format::Markdown,
        Format::Csv,
        Format::Json,
        Format::Html,
        Format::Latex,
        Format::Junit,
        Format::Github,
    ] {
        let text = String::from_utf8(f.render(&outcome.report).unwrap()).unwrap();
        clean(&format!("{f:?}"), &text);
        match f {
            // JSON escapes the backslash of the shown path once more.
            Format::Json => assert!(
                text.contains(r#""p\\u{1b}]0;TITLE\\u{7},x:y%%.yaml""#),
                "{text}"
            ),
            // Design B fails: its annotation names its file, as shown.
            Format::Github => assert!(text.contains(r"file=q\u{202e}lmay.yaml"), "{text}"),
            Format::Markdown => {
                let escaped = r"a\|b \*\*bold\*\* &lt;u&gt;u&lt;/u&gt; \[link\](http://x) \`code\` \_em\_ \~\~del\~\~ \\\| end";
                assert!(text.contains(escaped), "{text}");
                assert!(
                    !text.contains("**bold**") && !text.contains("[link]"),
                    "{text}"
                );
            }
            _ => {}
        }
    }
    let dir = scratch("hostile");
    let files = write_dir(&dir, &outcome.annex_input().unwrap(), true).unwrap();
    for f in &files {
        let ext = f.extension().and_then(|e| e.to_str()).unwrap_or("");
        if matches!(ext, "md" | "html" | "tex" | "csv" | "svg") {
            let text = std::fs::read_to_string(dir.join(f)).unwrap();
            clean(&f.display().to_string(), &text);
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}
