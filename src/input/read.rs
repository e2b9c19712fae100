//! Reading an input file: the one reader every user file goes through (design and preset
//! files, rule files, load-case files, profile CSV files).
//!
//! [`read_input`] reads only regular files (after following symlinks: a FIFO, a device, a
//! socket or a directory is refused without being read, so `/dev/zero` or a pipe cannot fill
//! memory or hang the run), at most [`InputKind::limit`] bytes of them (read through
//! `take(limit + 1)`, so a file that grows while it is read, or whose size the file system
//! misreports, is refused at the limit too), and only UTF-8 text (an invalid byte is named by
//! its byte offset, line and column). The limits are documented in docs/input-reference.md,
//! "File limits".

use std::fmt;
use std::io::Read;
use std::path::Path;

use crate::diag::{Code, Problem};

/// The size limit of a YAML input file (design, preset, rule and load-case files): 8 MiB.
///
/// A real design or rule file is a few kilobytes and the largest sensible one (a PSD table of
/// thousands of points) well under 1 MiB; the YAML parser's own limits (250 000 nodes, see
/// [`crate::yaml`]) stop a file long before 8 MiB of numbers. The limit only stops a wrong
/// file (a log, a device, a data dump) from being read into memory whole.
pub const YAML_LIMIT: u64 = 8 << 20;

/// The size limit of a measured profile CSV file: 256 MiB.
///
/// A profile may hold at most 1000 cell windows; 100 km of track sampled every centimetre is
/// 10 million lines of `x,z` (about 25 bytes each, 250 MB), the most any track recording
/// delivers for one design. Reading one costs about twice its size in memory (the text and the
/// parsed samples), so 256 MiB keeps the read well below a gigabyte.
pub const PROFILE_LIMIT: u64 = 256 << 20;

/// What an input file is: its size limit and its name in diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A design or train preset file.
    Design,
    /// A rule file.
    Rules,
    /// A load-case file.
    Cases,
    /// A measured profile CSV file named by `irregularity.profile.file`.
    Profile,
}

impl InputKind {
    /// The largest file of this kind that is read, bytes.
    pub const fn limit(self) -> u64 {
        match self {
            InputKind::Design | InputKind::Rules | InputKind::Cases => YAML_LIMIT,
            InputKind::Profile => PROFILE_LIMIT,
        }
    }

    /// The kind's name in diagnostics: `design file`, `rule file`, ….
    pub const fn what(self) -> &'static str {
        match self {
            InputKind::Design => "design file",
            InputKind::Rules => "rule file",
            InputKind::Cases => "load-case file",
            InputKind::Profile => "profile file",
        }
    }
}

/// Why an input file was not read.
#[derive(Debug)]
pub enum ReadError {
    /// The operating system's error (missing file, no permission, …).
    Io(std::io::Error),
    /// Not a regular file: what it is (`a directory`, `a FIFO (named pipe)`, …).
    NotAFile(&'static str),
    /// Larger than the kind's limit (`size` when the file system tells it).
    TooLarge {
        /// The size the file system reports, if it exceeds the limit.
        size: Option<u64>,
        /// The limit, bytes.
        limit: u64,
    },
    /// Not UTF-8: the first invalid byte.
    NotUtf8 {
        /// The byte's offset from the start of the file.
        offset: usize,
        /// Its line, from 1.
        line: usize,
        /// Its column (characters), from 1.
        column: usize,
        /// The byte.
        byte: u8,
    },
}

impl ReadError {
    /// The diagnostic code: `io_code` (the site's own code) for an operating-system error,
    /// else one of [`super::code::NOT_A_FILE`], [`super::code::FILE_TOO_LARGE`],
    /// [`super::code::NOT_TEXT`].
    pub fn code(&self, io_code: Code) -> Code {
        match self {
            ReadError::Io(_) => io_code,
            ReadError::NotAFile(_) => super::code::NOT_A_FILE,
            ReadError::TooLarge { .. } => super::code::FILE_TOO_LARGE,
            ReadError::NotUtf8 { .. } => super::code::NOT_TEXT,
        }
    }

    /// The message, naming the file as `shown`.
    pub fn message(&self, shown: &str, kind: InputKind) -> String {
        let what = kind.what();
        match self {
            ReadError::Io(e) => format!("cannot read the {what} {shown}: {e}"),
            ReadError::NotAFile(is) => {
                format!("cannot read the {what} {shown}: it is {is}, not a regular file")
            }
            ReadError::TooLarge { size, limit } => {
                let limit = size_text(*limit);
                match size {
                    Some(s) => format!(
                        "the {what} {shown} is {} ({s} bytes), more than trackcheck's limit of \
                         {limit} for a {what}",
                        size_text(*s)
                    ),
                    None => format!(
                        "the {what} {shown} is larger than trackcheck's limit of {limit} for a {what}"
                    ),
                }
            }
            ReadError::NotUtf8 {
                offset,
                line,
                column,
                byte,
            } => format!(
                "the {what} {shown} is not UTF-8 text: byte 0x{byte:02X} at byte offset {offset} \
                 (line {line}, column {column}) is not valid UTF-8"
            ),
        }
    }

    /// The help line; `io_help` is the site's help for an operating-system error.
    pub fn help(&self, kind: InputKind, io_help: &str) -> String {
        match self {
            ReadError::Io(_) => io_help.to_string(),
            ReadError::NotAFile(_) => format!(
                "name a regular file: trackcheck does not read a {} from a pipe, a device or a \
                 directory (they may never end); save the content to a file first",
                kind.what()
            ),
            ReadError::TooLarge { .. } => match kind {
                InputKind::Profile => format!(
                    "check that the path names the profile; a longer record than {} (about 10 \
                     million samples) is more than a profile of at most 1000 cell windows needs: \
                     resample it or cut it to the track the design covers \
                     (docs/input-reference.md, \"File limits\")",
                    size_text(kind.limit())
                ),
                _ => format!(
                    "check that the path names the right file: a {} is YAML text of a few \
                     kilobytes (docs/input-reference.md, \"File limits\")",
                    kind.what()
                ),
            },
            ReadError::NotUtf8 { .. } => {
                "check that the path names a text file, and save it with the UTF-8 encoding \
                 (in most editors: \"Save with encoding\" → UTF-8)"
                    .to_string()
            }
        }
    }

    /// The problem of this error (no source pointer): code, message and help.
    pub fn problem(&self, io_code: Code, shown: &str, kind: InputKind, io_help: &str) -> Problem {
        Problem::error(self.code(io_code), self.message(shown, kind)).help(self.help(kind, io_help))
    }
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadError::Io(e) => write!(f, "{e}"),
            ReadError::NotAFile(is) => write!(f, "it is {is}, not a regular file"),
            ReadError::TooLarge { limit, .. } => {
                write!(f, "it is larger than the limit of {}", size_text(*limit))
            }
            ReadError::NotUtf8 {
                offset,
                line,
                column,
                ..
            } => write!(
                f,
                "it is not UTF-8 text (byte offset {offset}, line {line}, column {column})"
            ),
        }
    }
}

impl std::error::Error for ReadError {}

/// `8 MiB`, `256 MiB` (whole MiB exactly), else `2.40 GiB`.
fn size_text(b: u64) -> String {
    const MIB: u64 = 1 << 20;
    if b >= MIB && b.is_multiple_of(MIB) {
        return format!("{} MiB", b / MIB);
    }
    crate::fmt::bytes(b as f64)
}

/// What a file that is not a regular file is.
fn file_type_name(t: std::fs::FileType) -> &'static str {
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// Reads the input file at `path` as text: a regular file (after following symlinks) of at
/// most `kind.limit()` bytes, in UTF-8.
///
/// # Errors
/// [`ReadError`]: the operating system's error, not a regular file, too large, not UTF-8.
pub fn read_input(path: &Path, kind: InputKind) -> Result<String, ReadError> {
    read_limited(path, kind.limit())
}

/// [`read_input`] with an explicit limit (tests use a small one).
pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<String, ReadError> {
    // The type is checked before opening: opening a FIFO for reading blocks until a writer
    // comes.
    let meta = std::fs::metadata(path).map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotAFile(file_type_name(meta.file_type())));
    }
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    // Non-blocking, so that a file replaced by a FIFO after the check above does not block the
    // open either (the check after opening then refuses it); no effect on a regular file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(ReadError::Io)?;
    let meta = file.metadata().map_err(ReadError::Io)?;
    if !meta.is_file() {
        return Err(ReadError::NotAFile(file_type_name(meta.file_type())));
    }
    if meta.len() > limit {
        return Err(ReadError::TooLarge {
            size: Some(meta.len()),
            limit,
        });
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    file.take(limit.saturating_add(1))
        .read_to_end(&mut bytes)
        .map_err(ReadError::Io)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { size: None, limit });
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let bytes = e.as_bytes();
        let line_start = bytes[..offset]
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |i| i + 1);
        let line = bytes[..offset].iter().filter(|&&b| b == b'\n').count() + 1;
        let column =
            std::str::from_utf8(&bytes[line_start..offset]).map_or(0, |s| s.chars().count()) + 1;
        ReadError::NotUtf8 {
            offset,
            line,
            column,
            byte: bytes[offset],
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str, contents: &[u8]) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("trackcheck-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        std::fs::write(&p, contents).unwrap();
        p
    }

    #[test]
    fn reads_a_regular_file() {
        let p = temp("ok.yaml", b"a: 1\n");
        assert_eq!(read_input(&p, InputKind::Design).unwrap(), "a: 1\n");
    }

    #[test]
    fn refuses_a_file_over_the_limit() {
        let p = temp("big.yaml", &[b'#'; 101]);
        match read_limited(&p, 100) {
            Err(ReadError::TooLarge { size, limit }) => {
                assert_eq!((size, limit), (Some(101), 100));
            }
            other => panic!("{other:?}"),
        }
        assert!(read_limited(&p, 101).is_ok());
    }

    #[test]
    fn refuses_a_directory_and_devices() {
        let dir = std::env::temp_dir();
        assert!(matches!(
            read_input(&dir, InputKind::Design),
            Err(ReadError::NotAFile("a directory"))
        ));
        #[cfg(unix)]
        for dev in ["/dev/zero", "/dev/urandom", "/dev/null"] {
            let e = read_input(Path::new(dev), InputKind::Profile).unwrap_err();
            assert!(
                matches!(e, ReadError::NotAFile("a character device")),
                "{dev}: {e:?}"
            );
            assert_eq!(
                e.code(super::super::code::IO).id,
                "trackcheck::input::not_a_file"
            );
        }
    }

    #[test]
    fn names_the_first_byte_that_is_not_utf8() {
        let p = temp("latin1.csv", b"x,z\n1,2\n3\xe9,4\n");
        match read_input(&p, InputKind::Profile) {
            Err(ReadError::NotUtf8 {
                offset,
                line,
                column,
                byte,
            }) => assert_eq!((offset, line, column, byte), (9, 3, 2, 0xe9)),
            other => panic!("{other:?}"),
        }
    }
}
