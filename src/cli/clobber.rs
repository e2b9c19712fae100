//! Refusing to overwrite a run's own inputs: every output path of a command (`-o/--output`,
//! `--figure`, `--report DIR`, `solve --out DIR`) is compared, before anything is solved or
//! written, with every file the run reads (design and reference files, rule files, the
//! load-case file, and the profile CSV files they name).
//!
//! Files are compared by identity (device and inode on Unix, the canonical path elsewhere),
//! so a symlink, a hard link or a different spelling of the same file is caught. A directory
//! output (`--report DIR`, which is replaced whole) may not hold an input; `solve --out DIR`
//! may not have an input among the files it writes.
//!
//! Two outputs of one run may not name the same file either (`-o a.json --report ./a.json`),
//! nor may a file output lie in the directory `--report` replaces. Outputs need not exist yet,
//! so they are compared by location: the canonical parent directory and the file name (the
//! canonical path of an output that exists, so a symlink is followed).

use std::path::{Path, PathBuf};

use super::error::{At, code};
use super::{Failure, Result};

/// A file's identity: device and inode (Unix), else its canonical path.
#[derive(Debug, PartialEq, Eq)]
enum Identity {
    #[cfg(unix)]
    Inode(u64, u64),
    #[cfg(not(unix))]
    Path(PathBuf),
}

fn identity(path: &Path) -> Option<Identity> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let m = std::fs::metadata(path).ok()?;
        Some(Identity::Inode(m.dev(), m.ino()))
    }
    #[cfg(not(unix))]
    {
        std::fs::canonicalize(path).ok().map(Identity::Path)
    }
}

/// One output of a command.
#[derive(Debug, Clone, Copy)]
pub enum Output<'a> {
    /// A file written by the flag (`--output`, `--figure`).
    File(&'static str, &'a Path),
    /// A directory the flag replaces whole (`--report`): no input may be inside it.
    Dir(&'static str, &'a Path),
    /// Files of fixed names written into a directory (`solve --out`).
    FilesIn(&'static str, &'a Path, &'a [&'static str]),
}

/// The inputs of a run: the files named on the command line, and the profile CSV files the
/// YAML files among them name (`irregularity.profile.file`, also in load-case files).
pub fn inputs<'a>(files: impl IntoIterator<Item = &'a PathBuf>) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for f in files {
        out.push(f.clone());
        out.extend(profile_files(f));
    }
    out
}

/// The profile files a YAML file names (every `profile: {file: …}`), resolved relative to it;
/// none when the file cannot be read or parsed (loading it reports that).
fn profile_files(path: &Path) -> Vec<PathBuf> {
    let Ok(text) = crate::input::read_input(path, crate::input::InputKind::Design) else {
        return Vec::new();
    };
    let mut sources = crate::diag::SourceMap::new();
    let src = sources.add(&path.display().to_string(), &text);
    let Ok(tree) = crate::yaml::parse_tree(&sources, src) else {
        return Vec::new();
    };
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut out = Vec::new();
    walk(&tree, &mut |file| out.push(dir.join(file)));
    out
}

fn walk(node: &crate::yaml::Node, found: &mut dyn FnMut(&str)) {
    use crate::yaml::NodeKind;
    match &node.kind {
        NodeKind::Map(entries) => {
            for (k, v) in entries {
                if let (NodeKind::Str(key), Some(file)) = (&k.kind, v.get("file"))
                    && key == "profile"
                    && let NodeKind::Str(f) = &file.kind
                {
                    found(f);
                }
                walk(v, found);
            }
        }
        NodeKind::Seq(items) => items.iter().for_each(|i| walk(i, found)),
        _ => {}
    }
}

/// [`check`] of the file outputs `(flag, path)` against `files` and the profiles they name.
pub fn check_files<'a>(
    files: impl IntoIterator<Item = &'a PathBuf>,
    outputs: &[(&'static str, &Option<PathBuf>)],
) -> Result<()> {
    let outputs: Vec<Output<'_>> = outputs
        .iter()
        .filter_map(|(flag, p)| p.as_deref().map(|p| Output::File(flag, p)))
        .collect();
    check(&inputs(files), &outputs)
}

/// Where an output would be written, for comparing outputs that need not exist yet: the
/// canonical path if it exists (a symlink resolved), else the canonical parent joined with the
/// file name; a parent that does not exist either is made absolute and normalised lexically
/// (`.` dropped, `..` taken back).
fn location(path: &Path) -> PathBuf {
    if let Ok(c) = std::fs::canonicalize(path) {
        return c;
    }
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let (parent, name) = match (absolute.parent(), absolute.file_name()) {
        (Some(p), Some(n)) => (p, n),
        _ => return lexical(&absolute),
    };
    match std::fs::canonicalize(parent) {
        Ok(p) => p.join(name),
        Err(_) => lexical(&absolute),
    }
}

/// `path` with `.` components dropped and `..` taking back the component before it.
fn lexical(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

/// The places an output writes: `(flag, path, location, replaced whole)`, one per file of
/// `solve --out`.
fn targets(o: &Output<'_>) -> Vec<(&'static str, PathBuf, PathBuf, bool)> {
    match *o {
        Output::File(flag, p) => vec![(flag, p.to_path_buf(), location(p), false)],
        Output::Dir(flag, p) => vec![(flag, p.to_path_buf(), location(p), true)],
        Output::FilesIn(flag, dir, names) => names
            .iter()
            .map(|n| {
                let p = dir.join(n);
                let at = location(&p);
                (flag, p, at, false)
            })
            .collect(),
    }
}

/// Refuses (`trackcheck::cli::same_output`, pointing at the later flag and naming both) two
/// outputs that write the same file, or a file output inside the directory `--report`
/// replaces.
fn check_distinct(outputs: &[Output<'_>]) -> Result<()> {
    let all: Vec<_> = outputs.iter().flat_map(targets).collect();
    for (i, (flag_a, path_a, at_a, dir_a)) in all.iter().enumerate() {
        for (flag_b, path_b, at_b, dir_b) in &all[i + 1..] {
            if flag_a == flag_b {
                continue;
            }
            let clash = if at_a == at_b {
                "name the same file"
            } else if (*dir_a && at_b.starts_with(at_a)) || (*dir_b && at_a.starts_with(at_b)) {
                "overlap: the file lies in the directory `--report` replaces"
            } else {
                continue;
            };
            return Err(Failure::arg_at(
                code::SAME_OUTPUT,
                At::Option(flag_b),
                format!(
                    "{flag_a} {} and {flag_b} {} {clash}",
                    path_a.display(),
                    path_b.display()
                ),
                &format!("the same place as {flag_a}"),
                Some(format!(
                    "give {flag_a} and {flag_b} different paths (one run writes both, and one \
                     would overwrite the other); nothing was written"
                )),
            ));
        }
    }
    Ok(())
}

/// Refuses (`trackcheck::cli::overwrites_input`, pointing at the output flag) when an output
/// is, or would replace, an input; then (`trackcheck::cli::same_output`) when two outputs name
/// the same file.
pub fn check(inputs: &[PathBuf], outputs: &[Output<'_>]) -> Result<()> {
    let ids: Vec<(&PathBuf, Identity)> = inputs
        .iter()
        .filter_map(|p| identity(p).map(|id| (p, id)))
        .collect();
    let same = |out: &Path| {
        identity(out).and_then(|o| ids.iter().find(|(_, id)| *id == o).map(|(p, _)| *p))
    };
    for o in outputs {
        let (flag, target, input) = match *o {
            Output::File(flag, path) => (flag, path.to_path_buf(), same(path)),
            Output::FilesIn(flag, dir, names) => {
                match names
                    .iter()
                    .find_map(|n| same(&dir.join(n)).map(|i| (n, i)))
                {
                    Some((n, i)) => (flag, dir.join(n), Some(i)),
                    None => (flag, dir.to_path_buf(), None),
                }
            }
            Output::Dir(flag, dir) => {
                let inside = std::fs::canonicalize(dir).ok().and_then(|d| {
                    inputs
                        .iter()
                        .find(|p| std::fs::canonicalize(p).is_ok_and(|c| c.starts_with(&d)))
                });
                (flag, dir.to_path_buf(), inside)
            }
        };
        if let Some(input) = input {
            let what = match o {
                Output::Dir(..) => format!(
                    "{flag} {} would replace the directory that holds the input {}",
                    target.display(),
                    input.display()
                ),
                _ => format!(
                    "{flag} {} is the input file {}: writing it would overwrite the run's own input",
                    target.display(),
                    input.display()
                ),
            };
            return Err(Failure::arg_at(
                code::OVERWRITES_INPUT,
                At::Option(flag),
                what,
                "an input of this run",
                Some(format!(
                    "write the output to another file or directory ({} is read by this run); \
                     nothing was written",
                    input.display()
                )),
            ));
        }
    }
    check_distinct(outputs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_file_by_another_name_is_refused() {
        let dir = std::env::temp_dir().join(format!("trackcheck-clobber-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let input = dir.join("d.yaml");
        std::fs::write(&input, "irregularity:\n  profile: {file: sub/p.csv}\n").unwrap();
        std::fs::write(dir.join("sub/p.csv"), "x,z\n").unwrap();
        let inputs = inputs([&input]);
        assert_eq!(inputs.len(), 2);
        let other = dir.join("sub/../d.yaml");
        assert!(check(&inputs, &[Output::File("--output", &other)]).is_err());
        assert!(check(&inputs, &[Output::File("--figure", &dir.join("sub/p.csv"))]).is_err());
        assert!(check(&inputs, &[Output::Dir("--report", &dir.join("sub"))]).is_err());
        assert!(
            check(
                &inputs,
                &[Output::FilesIn("--out", &dir.join("sub"), &["p.csv"])]
            )
            .is_err()
        );
        assert!(check(&inputs, &[Output::File("--output", &dir.join("new.md"))]).is_ok());
        assert!(
            check(
                &inputs,
                &[Output::FilesIn("--out", &dir.join("sub"), &["a.csv"])]
            )
            .is_ok()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Two outputs naming one place, whether or not it exists yet, are refused; distinct ones
    /// pass.
    #[test]
    fn two_outputs_of_one_place_are_refused() {
        let dir = std::env::temp_dir().join(format!("trackcheck-same-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let a = dir.join("a.json");
        let same = dir.join("sub/../a.json");
        let refused = |outputs: &[Output<'_>]| check(&[], outputs).is_err();
        assert!(refused(&[
            Output::File("--output", &a),
            Output::Dir("--report", &same)
        ]));
        assert!(refused(&[
            Output::File("--output", &a),
            Output::File("--figure", &dir.join("./a.json"))
        ]));
        assert!(refused(&[
            Output::File("--output", &dir.join("sub/x.md")),
            Output::Dir("--report", &dir.join("sub"))
        ]));
        // A parent that does not exist is compared lexically.
        assert!(refused(&[
            Output::File("--output", &dir.join("no/x.md")),
            Output::File("--figure", &dir.join("no/./x.md"))
        ]));
        assert!(!refused(&[
            Output::File("--output", &a),
            Output::File("--figure", &dir.join("a.svg")),
            Output::Dir("--report", &dir.join("annex"))
        ]));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
