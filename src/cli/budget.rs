//! `--max-memory SIZE`: the memory limit of the commands that solve. The check itself is the
//! pipeline's (`pipeline::RunOptions::check_budget`, before any design of a run is solved);
//! here the size is parsed and its errors point at the argument.

use clap::Args;

use super::error::{At, code};
use super::{Failure, Result};

/// The memory limit option.
#[derive(Debug, Clone, Default, Args)]
pub struct MemoryArgs {
    /// Refuse (exit 2), before allocating anything, to solve a design whose estimated peak memory
    /// exceeds SIZE: a number with a unit, for example 512MiB, 1GiB, 1.5GiB, 2GB (KiB, MiB, GiB,
    /// TiB and K, M, G, T are 1024-based; kB, MB, GB, TB 1000-based; no unit: bytes).
    /// Default: the smaller of 4 GiB and half the machine's memory.
    #[arg(long, value_name = "SIZE", allow_hyphen_values = true)]
    pub max_memory: Option<String>,
}

impl MemoryArgs {
    /// The limit in bytes (`None`: the default, `solve::default_max_memory`).
    ///
    /// # Errors
    /// `trackcheck::cli::max_memory`, pointing at the value, when SIZE is not a size.
    pub fn limit(&self) -> Result<Option<u64>> {
        let Some(text) = &self.max_memory else {
            return Ok(None);
        };
        parse_size(text).map(Some).map_err(|e| {
            Failure::arg_at(
                code::MAX_MEMORY,
                At::Option("--max-memory"),
                format!("--max-memory: {}", e.reason),
                e.label,
                Some(UNITS_HELP.to_string()),
            )
        })
    }
}

/// The limit on the solves of a run (`check`, `compare`).
#[derive(Debug, Clone, Default, Args)]
pub struct SolvesArgs {
    /// Refuse (exit 2), before solving anything, a run that takes more than N solves, counting
    /// each design under each load case and each irregularity realisation (a `--cases` file of
    /// 14 speeds and a case of 20 realisations and one sine on three designs takes
    /// 14 × 21 × 3 = 882). Default: 5000.
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub max_solves: Option<String>,
}

impl SolvesArgs {
    /// The limit (`None`: the default, `pipeline::DEFAULT_MAX_SOLVES`).
    ///
    /// # Errors
    /// `trackcheck::cli::max_solves`, pointing at the value, when N is not a whole number ≥ 1.
    pub fn limit(&self) -> Result<Option<u64>> {
        let Some(text) = &self.max_solves else {
            return Ok(None);
        };
        parse_solves(text).map(Some).map_err(|e| {
            Failure::arg_at(
                code::MAX_SOLVES,
                At::Option("--max-solves"),
                format!("--max-solves: {}", e.reason),
                e.label,
                Some("write a whole number of solves ≥ 1, for example 20000".to_string()),
            )
        })
    }
}

/// Parses a solve count: a whole number ≥ 1 (`20000`, `2e4`, `20_000`).
///
/// # Errors
/// [`SizeError`] saying what is wrong.
pub fn parse_solves(text: &str) -> std::result::Result<u64, SizeError> {
    let t = text.trim().replace('_', "");
    let v: f64 = t.parse().map_err(|_| {
        size_error(
            format!("expected a whole number, got `{}`", text.trim()),
            "not a number",
        )
    })?;
    if !v.is_finite() || v >= u64::MAX as f64 {
        return Err(size_error(
            format!("`{}` is too large", text.trim()),
            "too large",
        ));
    }
    if v < 1.0 || v.fract() != 0.0 {
        return Err(size_error(
            format!(
                "the limit must be a whole number ≥ 1, got `{}`",
                text.trim()
            ),
            "not a whole number ≥ 1",
        ));
    }
    Ok(v as u64)
}

/// Why a `--max-memory` value is not a size.
#[derive(Debug, Clone, PartialEq)]
pub struct SizeError {
    /// What is wrong, with the value.
    pub reason: String,
    /// The label under the value.
    pub label: &'static str,
}

const UNITS_HELP: &str = "write a number with a unit: 512MiB, 1GiB, 1.5GiB, 2GB (KiB, MiB, GiB, TiB and K, M, G, T are 1024-based; kB, MB, GB, TB are 1000-based; no unit means bytes)";

fn size_error(reason: String, label: &'static str) -> SizeError {
    SizeError { reason, label }
}

/// Parses a size such as `1GiB`, `512MiB`, `1.5 GiB`, `2GB` or `1000000` (bytes).
///
/// # Errors
/// [`SizeError`]: the part that is not a number, an unknown unit, or a size that is not
/// positive.
pub fn parse_size(text: &str) -> std::result::Result<u64, SizeError> {
    let t = text.trim();
    if t.is_empty() {
        return Err(size_error("no size given".into(), "empty"));
    }
    // The number: digits and one point, then an exponent only if digits follow it.
    let b = t.as_bytes();
    let mut end = 0;
    while end < b.len() && (b[end].is_ascii_digit() || b[end] == b'.') {
        end += 1;
    }
    if end < b.len() && (b[end] == b'e' || b[end] == b'E') {
        let mut e = end + 1;
        if e < b.len() && (b[e] == b'+' || b[e] == b'-') {
            e += 1;
        }
        let digits = e;
        while e < b.len() && b[e].is_ascii_digit() {
            e += 1;
        }
        if e > digits {
            end = e;
        }
    }
    let number = &t[..end];
    let value: f64 = match number.parse() {
        Ok(v) => v,
        Err(_) => {
            let (reason, label) = if t.starts_with('-') {
                ("a size cannot be negative", "negative")
            } else {
                ("expected a number", "not a number")
            };
            return Err(size_error(format!("{reason}, got `{t}`"), label));
        }
    };
    let unit_text = t[end..].trim();
    let factor: f64 = match unit_text.to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kib" => 1024.0,
        "m" | "mib" => 1024f64.powi(2),
        "g" | "gib" => 1024f64.powi(3),
        "t" | "tib" => 1024f64.powi(4),
        "kb" => 1e3,
        "mb" => 1e6,
        "gb" => 1e9,
        "tb" => 1e12,
        _ => {
            return Err(size_error(
                format!("unknown unit `{unit_text}`"),
                "unknown unit",
            ));
        }
    };
    let bytes = value * factor;
    if bytes.is_nan() || bytes < 1.0 {
        return Err(size_error(
            format!("the limit must be at least 1 byte, got `{t}`"),
            "too small",
        ));
    }
    if !bytes.is_finite() || bytes >= u64::MAX as f64 {
        return Err(size_error(
            format!("`{t}` is more than any machine has"),
            "too large",
        ));
    }
    Ok(bytes as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Binary and decimal units, fractions, spaces and bare bytes.
    #[test]
    fn sizes_parse() {
        assert_eq!(parse_size("1GiB").unwrap(), 1 << 30);
        assert_eq!(parse_size("512MiB").unwrap(), 512 << 20);
        assert_eq!(parse_size("1.5 GiB").unwrap(), 3 << 29);
        assert_eq!(parse_size("2GB").unwrap(), 2_000_000_000);
        assert_eq!(parse_size("4g").unwrap(), 4 << 30);
        assert_eq!(parse_size("1e9").unwrap(), 1_000_000_000);
        assert_eq!(parse_size(" 100 kB ").unwrap(), 100_000);
        assert!(parse_size("1EiB").is_err());
    }

    /// Solve counts: whole numbers ≥ 1 only.
    #[test]
    fn solve_counts_parse() {
        assert_eq!(parse_solves("20000").unwrap(), 20_000);
        assert_eq!(parse_solves("2e4").unwrap(), 20_000);
        assert_eq!(parse_solves(" 20_000 ").unwrap(), 20_000);
        for (bad, label) in [
            ("", "not a number"),
            ("many", "not a number"),
            ("0", "not a whole number ≥ 1"),
            ("-5", "not a whole number ≥ 1"),
            ("1.5", "not a whole number ≥ 1"),
            ("1e30", "too large"),
            ("inf", "too large"),
        ] {
            assert_eq!(parse_solves(bad).expect_err(bad).label, label, "{bad}");
        }
    }

    /// Every bad size is an error that says what is wrong.
    #[test]
    fn bad_sizes_are_errors() {
        for (bad, label) in [
            ("", "empty"),
            ("GiB", "not a number"),
            ("-1GiB", "negative"),
            ("12XB", "unknown unit"),
            ("0", "too small"),
            ("0.1", "too small"),
            ("1e30TiB", "too large"),
            ("1..2GiB", "not a number"),
        ] {
            let e = parse_size(bad).expect_err(bad);
            assert_eq!(e.label, label, "{bad}");
        }
    }
}
