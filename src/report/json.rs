//! The full [`Report`] as pretty-printed JSON (numbers in report units, six significant
//! figures, each with its formatted text).

use std::io;

use super::Report;

/// Writes the report as JSON.
pub fn emit(report: &Report, out: &mut dyn io::Write) -> io::Result<()> {
    serde_json::to_writer_pretty(&mut *out, report).map_err(io::Error::other)?;
    writeln!(out)
}
