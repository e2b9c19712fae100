//! The one place where numbers become text, so every format shows the same digits and
//! snapshots change only when we mean them to.
//!
//! Conventions: quantities with three significant figures (never fewer decimals than needed
//! to show them, no exponent notation between 10⁻³ and 10⁶); utilisation with two decimals;
//! percentages and decibels with one; positions in m with two decimals; times in s with three.
//! Machine formats (JSON, CSV) carry numbers rounded to six significant figures
//! ([`round_sig`]) so that they are stable under last-digit noise.

use crate::units::Unit;

pub mod escape;

/// `v` with `sig` significant figures, as a number (for machine-readable formats).
pub fn round_sig(v: f64, sig: i32) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 { 0.0 } else { v };
    }
    let mag = v.abs().log10().floor() as i32;
    let scale = 10f64.powi(sig - 1 - mag);
    let r = (v * scale).round() / scale;
    if !r.is_finite() || r == 0.0 {
        // The scale over- or underflows at the ends of the range (|v| near 1e-308 or
        // 1e308): round in decimal instead.
        return format!("{:.*e}", (sig - 1).max(0) as usize, v)
            .parse()
            .ok()
            .filter(|r: &f64| r.is_finite())
            .unwrap_or(v);
    }
    // Print-and-parse removes the binary noise left by the division.
    format!("{:.*e}", (sig - 1).max(0) as usize, r)
        .parse()
        .unwrap_or(r)
}

/// Three significant figures, plain notation.
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "—".into()
        } else if v > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    let r = round_sig(v, 3);
    let mag = r.abs().log10().floor() as i32;
    let decimals = (2 - mag).clamp(0, 6) as usize;
    let s = format!("{r:.decimals$}");
    // "-0.00" never appears: a value that rounds to zero is zero.
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// A value in a metric's display unit with its symbol: `3.58 mm`, `803 kN`, `0.30`, `92.4 dB`.
pub fn quantity(display_value: f64, unit: Unit) -> String {
    match unit {
        Unit::Ratio => ratio(display_value),
        Unit::Decibel => format!("{} dB", fixed(display_value, 1)),
        _ => format!("{} {}", number(display_value), unit.display_symbol()),
    }
}

/// A ratio (no unit): two decimals from 0.1 up, three significant figures below, so that a
/// limit of 0.005 reads `0.00500`, not `0.01`, and a value never rounds onto a limit it
/// differs from at two decimals.
fn ratio(v: f64) -> String {
    if v == 0.0 || v.abs() >= 0.1 || !v.is_finite() {
        fixed(v, 2)
    } else {
        number(v)
    }
}

/// A value without its unit, formatted as [`quantity`] would.
pub fn bare(display_value: f64, unit: Unit) -> String {
    match unit {
        Unit::Ratio => ratio(display_value),
        Unit::Decibel => fixed(display_value, 1),
        _ => number(display_value),
    }
}

/// A design parameter's SI value `v` (unit `si`, as [`crate::sweep`]'s parameters give it) in
/// its display unit: `12.9 MN/m`, `120 km/h`, `1200 kg/m`, `0.300` (a ratio: no unit).
pub fn parameter(v: f64, si: &'static str) -> String {
    let shown = number(crate::units::parameter_to_display(v, si));
    match crate::units::parameter_display_symbol(si) {
        "" => shown,
        u => format!("{shown} {u}"),
    }
}

/// A number for a machine-readable field (CSV): six significant figures ([`round_sig`]),
/// shortest text that reads back as that number (`803.412`, `-1.23457e-5`).
pub fn machine(v: f64) -> String {
    round_sig(v, 6).to_string()
}

/// Utilisation: `0.97`.
pub fn utilisation(u: f64) -> String {
    fixed(u, 2)
}

/// A fraction as a percentage: `12.7 %`.
pub fn percent(fraction: f64) -> String {
    format!("{} %", fixed(fraction * 100.0, 1))
}

/// A position along the span: `17.11 m`.
pub fn position(m: f64) -> String {
    format!("{} m", fixed(m, 2))
}

/// A time: `1.234 s`.
pub fn time(s: f64) -> String {
    format!("{} s", fixed(s, 3))
}

/// A frequency: `63 Hz`, `1.25 Hz`.
pub fn frequency(hz: f64) -> String {
    let s = format!("{hz:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    format!("{s} Hz")
}

/// A speed given in m/s, shown in km/h: `120 km/h`.
pub fn speed(m_per_s: f64) -> String {
    let kmh = m_per_s * 3.6;
    if kmh != 0.0 && kmh.is_finite() && !(1e-3..1e7).contains(&kmh.abs()) {
        // An absurd speed in a diagnostic: short, not 309 digits or `0`.
        return format!("{} km/h", significant(kmh, 3));
    }
    format!("{} km/h", number(kmh))
}

/// A fixed number of decimals, with no negative zero.
pub fn fixed(v: f64, decimals: usize) -> String {
    if !v.is_finite() {
        return number(v);
    }
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// A number as a diagnostic quotes it back to the user: four significant figures (see
/// [`significant`]), `35.0`, `4.971`, `9.0e7`, `-2.5`. The text reads back as the same kind
/// of number in a design or rule file.
pub fn echo(x: f64) -> String {
    significant(x, 4)
}

/// `x` with `sig` significant figures for an input diagnostic: trailing zeros trimmed but one
/// decimal kept (`35.0`, `4.971`), exponent notation outside 10⁻³ … 10⁵ (`9.0e7`, `5.0e-5`).
pub fn significant(x: f64, sig: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x:.1}");
    }
    let sig = sig.clamp(1, 17);
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{:.*e}", sig - 1, x);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        return format!("{}e{e}", trim_decimals(m));
    }
    let mag = a.log10().floor() as i32;
    let decimals = (sig as i32 - 1 - mag).max(1) as usize;
    trim_decimals(&format!("{x:.decimals$}"))
}

/// A value a help line tells the user to write: the shortest [`significant`] form, with at
/// least four figures, that is within `rel · |x|` of `x` once read back. A check with relative
/// tolerance `tol` that suggests `x` passes `rel = tol / 2`, so writing the suggestion silences
/// the check; `rel = 0` gives the digits that read back exactly.
pub fn suggested(x: f64, rel: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return significant(x, 4);
    }
    (4..=17)
        .map(|sig| significant(x, sig))
        .find(|s| {
            s.parse::<f64>()
                .is_ok_and(|back| (back - x).abs() <= rel * x.abs())
        })
        .unwrap_or_else(|| significant(x, 17))
}

/// Trailing zeros of a decimal removed, one decimal kept (`4.9710` → `4.971`, `35.` → `35.0`).
fn trim_decimals(s: &str) -> String {
    if !s.contains('.') {
        return format!("{s}.0");
    }
    let t = s.trim_end_matches('0');
    if t.ends_with('.') {
        format!("{t}0")
    } else {
        t.to_string()
    }
}

/// A value for a data file (histories and spectra in SI units): six significant figures in
/// exponent notation, so columns line up and files are stable under last-digit noise.
pub fn data(v: f64) -> String {
    format!("{v:.5e}")
}

/// Scientific notation with `decimals` decimals: `5.1e-8` (a solver residual).
pub fn scientific(v: f64, decimals: usize) -> String {
    format!("{v:.decimals$e}")
}

/// An axis tick label: as many decimals as the tick step needs, no exponent notation.
pub fn tick(v: f64, step: f64) -> String {
    let decimals = if step > 0.0 && step.is_finite() {
        (-(step.log10().floor())).clamp(0.0, 6.0) as usize
    } else {
        0
    };
    // A step like 2.5 needs one more decimal than its magnitude says.
    let scaled = step * 10f64.powi(decimals as i32);
    let decimals = if step > 0.0 && (scaled.round() - scaled).abs() > 1e-6 {
        decimals + 1
    } else {
        decimals
    };
    fixed(v, decimals)
}

/// A tick label of a logarithmic axis: the value with up to six decimals, trailing zeros
/// removed (`0.5`, `2`, `31.5`, `200`).
pub fn log_tick(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// An SVG coordinate in user units: two decimals.
pub fn coord(v: f64) -> String {
    fixed(v, 2)
}

/// A band range as text: `31.5–80 Hz`, or `the 63 Hz band` for one band.
pub fn band_range(from_hz: f64, to_hz: f64) -> String {
    if from_hz == to_hz {
        format!("the {} band", frequency(from_hz))
    } else {
        format!(
            "{}–{}",
            frequency(from_hz).trim_end_matches(" Hz"),
            frequency(to_hz)
        )
    }
}

/// Longest file-name fragment [`slug`] returns, in bytes (file systems allow 255; the annex
/// adds an index and an extension).
pub const SLUG_MAX: usize = 48;

/// A file-name and element-id fragment from free text: lower-case ASCII letters and digits,
/// runs of anything else as one `-`, at most [`SLUG_MAX`] bytes, never empty (`"design"` when
/// the text has no letter or digit).
pub fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if out.len() >= SLUG_MAX {
            break;
        }
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('-') {
            out.push('-');
        }
    }
    let out = out.trim_matches('-');
    if out.is_empty() {
        "design".into()
    } else {
        out.to_string()
    }
}

/// Bytes in engineers' binary units: `512 B`, `3.2 KiB`, `566 MiB`, `96.3 GiB`, `1.2e25 bytes`.
pub fn bytes(b: f64) -> String {
    if !b.is_finite() {
        return "an unbounded amount".into();
    }
    const UNITS: [&str; 7] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut v = b.max(0.0);
    for (i, u) in UNITS.iter().enumerate() {
        if v < 1024.0 || i == UNITS.len() - 1 {
            if v >= 1024.0 {
                return format!("{b:.2e} bytes");
            }
            if i == 0 {
                return format!("{} B", v.round());
            }
            return format!("{} {u}", sig3(v));
        }
        v /= 1024.0;
    }
    unreachable!("the loop returns at the last unit")
}

/// Three significant figures in plain notation (`0.0144`, `6.57`, `566`, `1780`), as the
/// solver's messages and [`bytes`] give them.
pub fn sig3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { format!("{x}") };
    }
    let mag = x.abs().log10().floor() as i32;
    let scale = 10f64.powi(2 - mag);
    let r = (x * scale).round() / scale;
    let decimals = (2 - mag).clamp(0, 6) as usize;
    format!("{r:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Rounding holds at the ends of the double range, where `10^(sig−1−mag)` overflows or
    /// underflows (a bearing of 1e-308 N/m carries reactions near 1e-310 N): a finite value
    /// rounds to a finite value with the same leading digits, never NaN.
    #[test]
    fn round_sig_at_the_ends_of_the_range() {
        for v in [
            1.234_567e-310,
            -4.5e-320,
            9.876_543e307,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            let r = round_sig(v, 3);
            assert!(r.is_finite(), "{v} gave {r}");
            assert!((r / v - 1.0).abs() < 6e-3, "{v} gave {r}");
        }
        assert_eq!(round_sig(1.234_567e-310, 3), 1.23e-310);
        assert_eq!(round_sig(123.456, 3), 123.0);
    }

    /// Three significant figures across magnitudes, no negative zero.
    #[test]
    fn significant_figures() {
        assert_eq!(number(3.5812), "3.58");
        assert_eq!(number(5.8), "5.80");
        assert_eq!(number(15.71), "15.7");
        assert_eq!(number(803.4), "803");
        assert_eq!(number(3859.1), "3860");
        assert_eq!(number(0.012345), "0.0123");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(9.999), "10.0");
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(percent(0.1274), "12.7 %");
        assert_eq!(quantity(4.0, Unit::Length), "4.00 mm");
        assert_eq!(quantity(0.3, Unit::Ratio), "0.30");
        // Small ratios keep three significant figures: a 0.005 limit is not shown as 0.01.
        assert_eq!(quantity(0.005, Unit::Ratio), "0.00500");
        assert_eq!(quantity(0.0123, Unit::Ratio), "0.0123");
        assert_eq!(bare(-0.042, Unit::Ratio), "-0.0420");
        assert_eq!(quantity(0.0, Unit::Ratio), "0.00");
        assert_eq!(frequency(63.0), "63 Hz");
        assert_eq!(frequency(1.25), "1.25 Hz");
        assert_eq!(speed(120.0 / 3.6), "120 km/h");
    }

    /// Diagnostic numbers: four significant figures, one decimal kept, exponents for extremes.
    #[test]
    fn diagnostic_numbers() {
        assert_eq!(echo(35.0), "35.0");
        assert_eq!(echo(34.8), "34.8");
        assert_eq!(echo(34.8 / 7.0), "4.971");
        assert_eq!(echo(0.6214285), "0.6214");
        assert_eq!(echo(9.0e7), "9.0e7");
        assert_eq!(echo(1.533e11), "1.533e11");
        assert_eq!(echo(5e-5), "5.0e-5");
        assert_eq!(significant(34.8 / 63.0, 5), "0.55238");
        assert_eq!(echo(-2.5), "-2.5");
    }

    /// A suggested value reads back within the relative tolerance asked for, with as few
    /// figures as that needs (and at least four); `rel = 0` reads back exactly.
    #[test]
    fn suggested_values_read_back_within_tolerance() {
        // L/63 of the 34.8 m girder: five figures (0.55238) are 1.7e-6 off, six are enough.
        assert_eq!(suggested(34.8 / 63.0, 0.5e-6), "0.552381");
        assert_eq!(suggested(34.8 / 7.0, 0.5e-6), "4.97143");
        assert_eq!(suggested(5.8, 0.5e-6), "5.8");
        assert_eq!(suggested(35.0, 0.0), "35.0");
        for x in [
            34.8 / 56.0,
            1.0 / 3.0,
            2.0f64.sqrt() * 1e9,
            -7.0 / 3.0,
            1e-7 / 3.0,
        ] {
            for rel in [0.0, 1e-12, 1e-9, 0.5e-6, 1e-3] {
                let s = suggested(x, rel);
                let back: f64 = s.parse().unwrap();
                assert!((back - x).abs() <= rel * x.abs(), "{x} at {rel}: {s}");
            }
        }
    }

    /// Rounding to six significant figures keeps six and drops binary noise.
    #[test]
    fn round_to_six() {
        assert_eq!(round_sig(803.412345678, 6), 803.412);
        assert_eq!(round_sig(0.1 + 0.2, 6), 0.3);
        assert_eq!(round_sig(-1.23456789e-5, 6), -1.23457e-5);
    }

    #[test]
    fn slug_is_short_printable_and_never_empty() {
        assert_eq!(slug("RPFS <K12> \u{7}bay"), "rpfs-k12-bay");
        assert_eq!(slug("\u{0}\u{1b}[31m"), "31m");
        assert_eq!(slug("✗✗✗"), "design");
        let long = slug(&"a".repeat(260));
        assert_eq!(long.len(), SLUG_MAX);
    }
}
