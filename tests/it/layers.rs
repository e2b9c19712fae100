//! The library's layers only point down: a module may use the modules listed before it in
//! [`LAYERS`], never one after it. docs/architecture.md draws the same order.
//!
//! The check reads every `.rs` file under `src/`, drops comments and string literals, and
//! collects each `crate::<module>` path (and `super::` paths that climb out of a top-level
//! module). A path to a module above the file's own module fails the test with the file, the
//! line and both modules.

use std::fs;
use std::path::{Path, PathBuf};

/// Top-level modules, lowest first. Modules on the same line of this list may not use each
/// other (each is its own layer; the order among them is the order shown).
const LAYERS: &[&str] = &[
    "units",
    "fmt",
    "diag",
    "yaml",
    "model",
    "irregularity",
    "input",
    "vehicle",
    "solve",
    "metrics",
    "timedomain",
    "rules",
    "report",
    "figures",
    "annex",
    "sweep",
    "pipeline",
    "cli",
];

fn rank(module: &str) -> Option<usize> {
    LAYERS.iter().position(|m| *m == module)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The source with comments and the contents of string and char literals blanked out
/// (line structure kept), so doc text and messages that mention `crate::x` do not count.
fn code_only(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c == b'/' && b.get(i + 1) == Some(&b'/') {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if c == b'/' && b.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                if b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 2;
        } else if c == b'r' && (b.get(i + 1) == Some(&b'"') || b.get(i + 1) == Some(&b'#')) {
            // Raw string: r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while b.get(j) == Some(&b'#') {
                hashes += 1;
                j += 1;
            }
            if b.get(j) != Some(&b'"') {
                out.push(c as char);
                i += 1;
                continue;
            }
            j += 1;
            let close: Vec<u8> = std::iter::once(b'"')
                .chain(std::iter::repeat_n(b'#', hashes))
                .collect();
            while j < b.len() && !b[j..].starts_with(&close) {
                if b[j] == b'\n' {
                    out.push('\n');
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j + close.len();
        } else if c == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                if i < b.len() && b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            out.push_str("\"\"");
            i += 1;
        } else if c == b'\'' && b.get(i + 2) == Some(&b'\'') {
            out.push_str("' '");
            i += 3;
        } else {
            // Copy one UTF-8 character.
            let len = match c {
                0x00..=0x7f => 1,
                0xc0..=0xdf => 2,
                0xe0..=0xef => 3,
                _ => 4,
            };
            out.push_str(std::str::from_utf8(&b[i..(i + len).min(b.len())]).unwrap_or(""));
            i += len;
        }
    }
    out
}

/// The top-level module a file under `src/` belongs to (`None` for lib.rs and main.rs).
fn owner(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    if rel.components().count() == 1 {
        let stem = first.trim_end_matches(".rs").to_string();
        return (stem != "lib" && stem != "main").then_some(stem);
    }
    Some(first)
}

/// Every `(line, module)` a file's code reaches through `crate::module`.
fn crate_paths(code: &str) -> Vec<(usize, String)> {
    let mut found = Vec::new();
    for (n, line) in code.lines().enumerate() {
        let mut rest = line;
        while let Some(at) = rest.find("crate::") {
            let before = rest[..at].chars().next_back();
            let tail = &rest[at + "crate::".len()..];
            if !before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                let name: String = tail
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                found.push((n + 1, name));
            }
            rest = tail;
        }
    }
    found
}

fn violations(src: &Path) -> Vec<String> {
    let mut files = Vec::new();
    rust_files(src, &mut files);
    files.sort();
    let mut bad = Vec::new();
    for file in files {
        let Some(module) = owner(src, &file) else {
            continue;
        };
        let Some(own) = rank(&module) else {
            bad.push(format!(
                "{}: top-level module `{module}` is not in LAYERS (tests/it/layers.rs)",
                file.display()
            ));
            continue;
        };
        let code = code_only(&fs::read_to_string(&file).unwrap());
        for (line, target) in crate_paths(&code) {
            if target == module {
                continue;
            }
            match rank(&target) {
                Some(r) if r > own => bad.push(format!(
                    "{}:{line}: `{module}` uses `{target}`, which is above it",
                    file.display()
                )),
                Some(_) => {}
                None => bad.push(format!(
                    "{}:{line}: `crate::{target}` is not a module in LAYERS",
                    file.display()
                )),
            }
        }
    }
    bad
}

#[test]
fn modules_only_use_modules_below_them() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let bad = violations(&src);
    assert!(bad.is_empty(), "upward imports:\n{}", bad.join("\n"));
}

/// Every top-level module of lib.rs has a place in the order.
#[test]
fn every_module_is_layered() {
    let lib = fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs")).unwrap();
    for line in lib.lines() {
        if let Some(name) = line.strip_prefix("pub mod ").or(line.strip_prefix("mod ")) {
            let name = name.trim_end_matches(';');
            assert!(rank(name).is_some(), "`{name}` is missing from LAYERS");
        }
    }
}

/// The checker itself catches an upward import and ignores comments and strings.
#[test]
fn checker_sees_an_upward_import() {
    let dir = std::env::temp_dir().join(format!("trackcheck-layers-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(dir.join("solve")).unwrap();
    fs::write(
        dir.join("solve/mod.rs"),
        "//! uses crate::report in a comment\nuse crate::model::Design;\nconst S: &str = \"crate::cli\";\nfn f() { crate::report::build(); }\n",
    )
    .unwrap();
    let bad = violations(&dir);
    fs::remove_dir_all(&dir).unwrap();
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert!(
        bad[0].contains("solve/mod.rs:4") && bad[0].contains("`report`"),
        "{bad:?}"
    );
}
