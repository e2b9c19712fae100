//! Measured longitudinal-level profiles: a CSV of position `x` and level `z`, turned into cell
//! harmonics.
//!
//! **File.** The first line that is neither empty nor a `#` comment is the header: comma-separated
//! column names, each optionally followed by its unit in brackets or parentheses
//! (`x [m], z [mm]`); without a unit a column is in metres. Every later non-empty, non-comment
//! line is one sample. `x` must increase strictly; every value must be a finite number. A
//! leading byte-order mark is skipped.
//!
//! **Processing.** The profile is cut into consecutive windows of one cell length `L`, starting
//! at its first sample; each window is one realisation (the part after the last whole window is
//! not used). In each window the profile is interpolated onto `M` equally spaced points (at
//! least two per mean sample spacing, up to 2²² points, and four per shortest kept wavelength,
//! which bounds the kept orders to 100 000) by cubic Hermite
//! interpolation with Catmull–Rom slopes. Its end-to-end ramp (the straight line through the
//! level at the window's start and one cell later) and its mean are removed: a periodic model
//! carries no grade or offset, and this takes a grade out exactly and leaves the window periodic,
//! without a step at the seam and without touching its periodic content (a least-squares line
//! would: a cosine over a whole period correlates with a ramp). Its discrete Fourier transform
//! gives the harmonics: order `m` has amplitude `2|Z_m|` and phase `arg Z_m`, with `x` measured
//! from the window's start, which becomes the left end of the girder. The orders kept are those
//! of the requested band, or else every order from 1 up to the measurement's Nyquist limit
//! `L/(2Δx)` and the solver's limit; `Δx` is the widest gap between samples the windows use,
//! and a band whose shortest wavelength is under `2Δx` is an error that names each gap too
//! wide. The interpolation attenuates wavelengths close to `2Δx` (by 6 % at `4Δx`, 0.2 % at
//! `10Δx`): give a band, or sample finer, when those matter. A window whose level, once its
//! ramp and mean are removed, deviates by more than [`super::MAX_AMPLITUDE_M`] (or overflows)
//! is an error.

use std::f64::consts::PI;
use std::ops::RangeInclusive;

use num_complex::Complex64 as c64;

use crate::model::{Harmonic, Irregularity};
use crate::units::{Dim, parse_unit};

/// Most samples a profile file may hold.
pub const MAX_SAMPLES: usize = 10_000_000;
/// Most windows (realisations) a profile may give.
pub const MAX_WINDOWS: usize = 1000;
/// Most points of one resampled window.
const MAX_RESAMPLED: usize = 1 << 22;
/// Largest plausible level deviation in metres when the header gives no unit: beyond it the
/// values are taken to be millimetres written as metres.
pub const PLAUSIBLE_LEVEL_M: f64 = 0.1;
/// Problems reported per file before the rest are summarised.
const MAX_PROBLEMS: usize = 12;

/// What is wrong with a profile file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CsvProblemKind {
    /// The file has no header, or a named column is missing (from the header or a row).
    MissingColumn,
    /// A value is not a number, or not finite.
    NotANumber,
    /// `x` does not increase.
    NotIncreasing,
    /// A unit that is not a length, or levels that look like millimetres written as metres.
    Unit,
    /// Too few samples, or a profile shorter than one cell.
    TooFew,
}

/// One problem of a profile file, located by line and byte range.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvProblem {
    /// The kind.
    pub kind: CsvProblemKind,
    /// Line number, 1-based (0: the file as a whole).
    pub line: usize,
    /// Byte offset of the offending text.
    pub offset: usize,
    /// Its length in bytes.
    pub len: usize,
    /// What is wrong.
    pub message: String,
    /// The label at the text.
    pub label: String,
    /// How to fix it.
    pub help: String,
}

/// A parsed profile: positions and levels in metres, with each sample's line.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Positions, m, strictly increasing.
    pub x: Vec<f64>,
    /// Levels, m.
    pub z: Vec<f64>,
    /// Line number (1-based) of each sample.
    pub lines: Vec<usize>,
    /// Byte range `(offset, len)` of each sample's line.
    pub spans: Vec<(usize, usize)>,
}

/// A header cell: name and unit factor to metres.
struct Column {
    index: usize,
    factor: f64,
    unit_given: bool,
    offset: usize,
    len: usize,
}

/// Lines of `text` with their 1-based number and byte offset, comments and blanks skipped.
/// A leading UTF-8 byte-order mark (trackcheck's own CSVs start with one) is skipped; offsets
/// stay those of the whole text.
fn content_lines(text: &str) -> impl Iterator<Item = (usize, usize, &str)> {
    let (mut offset, text) = match text.strip_prefix('\u{feff}') {
        Some(rest) => ('\u{feff}'.len_utf8(), rest),
        None => (0, text),
    };
    text.split_inclusive('\n')
        .enumerate()
        .map(move |(i, raw)| {
            let start = offset;
            offset += raw.len();
            (i + 1, start, raw.trim_end_matches(['\n', '\r']))
        })
        .filter(|(_, _, l)| {
            let t = l.trim();
            !t.is_empty() && !t.starts_with('#')
        })
}

/// Fields of a line with their byte offsets (relative to the line), trimmed.
fn fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start = 0;
    for part in line.split(',') {
        let lead = part.len() - part.trim_start().len();
        out.push((start + lead, part.trim()));
        start += part.len() + 1;
    }
    out
}

/// Splits `z [mm]` / `z (mm)` into the name and the unit.
fn name_and_unit(cell: &str) -> (&str, Option<&str>) {
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(i) = cell.find(open)
            && cell.trim_end().ends_with(close)
        {
            let unit = cell[i + 1..cell.trim_end().len() - 1].trim();
            return (cell[..i].trim(), Some(unit));
        }
    }
    (cell.trim(), None)
}

impl Profile {
    /// Parses a profile file with the named position and level columns. Every problem found is
    /// returned (up to a dozen).
    pub fn parse(text: &str, x_name: &str, z_name: &str) -> Result<Profile, Vec<CsvProblem>> {
        let mut problems = Vec::new();
        let mut lines = content_lines(text);
        let Some((hline, hoff, header)) = lines.next() else {
            return Err(vec![CsvProblem {
                kind: CsvProblemKind::MissingColumn,
                line: 0,
                offset: 0,
                len: 0,
                message: "the profile file has no header and no data".into(),
                label: "empty file".into(),
                help: format!(
                    "start the file with a header line such as `{x_name} [m], {z_name} [m]`, then one `x, z` pair per line"
                ),
            }]);
        };
        let cells = fields(header);
        let names: Vec<&str> = cells.iter().map(|(_, c)| name_and_unit(c).0).collect();
        let mut find = |want: &str, role: &str| -> Option<Column> {
            let Some(index) = names.iter().position(|n| *n == want) else {
                problems.push(CsvProblem {
                    kind: CsvProblemKind::MissingColumn,
                    line: hline,
                    offset: hoff,
                    len: header.len(),
                    message: format!("the profile file has no column `{want}`"),
                    label: format!("header line {hline}: no `{want}` ({role})"),
                    help: format!(
                        "the columns are {}; name the {role} column in `profile.columns`, or rename it in the header",
                        names
                            .iter()
                            .map(|n| format!("`{n}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                });
                return None;
            };
            let (coff, cell) = cells[index];
            let (_, unit) = name_and_unit(cell);
            let at = (hoff + coff, cell.len());
            let factor = match unit {
                None => 1.0,
                Some(u) => match parse_unit(u) {
                    Ok((f, Dim::LENGTH)) => f,
                    Ok((_, d)) => {
                        problems.push(CsvProblem {
                            kind: CsvProblemKind::Unit,
                            line: hline,
                            offset: at.0,
                            len: at.1,
                            message: format!("column `{want}` is in `{u}`, not a length"),
                            label: format!("{d}, not a length"),
                            help: "positions and levels are lengths: write `[m]`, `[mm]` or `[um]`"
                                .into(),
                        });
                        return None;
                    }
                    Err(e) => {
                        problems.push(CsvProblem {
                            kind: CsvProblemKind::Unit,
                            line: hline,
                            offset: at.0,
                            len: at.1,
                            message: format!("column `{want}` has an unknown unit `{u}`"),
                            label: e.to_string(),
                            help: "write a length unit: `[m]`, `[mm]` or `[um]`".into(),
                        });
                        return None;
                    }
                },
            };
            Some(Column {
                index,
                factor,
                unit_given: unit.is_some(),
                offset: at.0,
                len: at.1,
            })
        };
        let xc = find(x_name, "position");
        let zc = find(z_name, "level");
        let (Some(xc), Some(zc)) = (xc, zc) else {
            return Err(problems);
        };
        let need = xc.index.max(zc.index) + 1;
        let mut p = Profile {
            x: Vec::new(),
            z: Vec::new(),
            lines: Vec::new(),
            spans: Vec::new(),
        };
        let mut more = 0usize;
        let mut push = |problems: &mut Vec<CsvProblem>, q: CsvProblem| {
            if problems.len() < MAX_PROBLEMS {
                problems.push(q);
            } else {
                more += 1;
            }
        };
        for (line, off, text_line) in lines {
            if p.x.len() >= MAX_SAMPLES {
                push(
                    &mut problems,
                    CsvProblem {
                        kind: CsvProblemKind::TooFew,
                        line,
                        offset: off,
                        len: text_line.len(),
                        message: format!("the profile file has more than {MAX_SAMPLES} samples"),
                        label: "sample limit reached here".into(),
                        help: "cut the file to the stretch of track to check".into(),
                    },
                );
                break;
            }
            let f = fields(text_line);
            if f.len() < need {
                push(
                    &mut problems,
                    CsvProblem {
                        kind: CsvProblemKind::MissingColumn,
                        line,
                        offset: off,
                        len: text_line.len(),
                        message: format!(
                            "line {line} has {} field{}, the header {}",
                            f.len(),
                            if f.len() == 1 { "" } else { "s" },
                            cells.len()
                        ),
                        label: format!("needs at least {need} comma-separated values"),
                        help: "every sample line holds one value per header column".into(),
                    },
                );
                continue;
            }
            let mut value = |col: &Column, problems: &mut Vec<CsvProblem>| -> Option<f64> {
                let (foff, s) = f[col.index];
                match s.parse::<f64>() {
                    Ok(v) if v.is_finite() => Some(v * col.factor),
                    r => {
                        let what = if r.is_ok() {
                            "not finite"
                        } else {
                            "not a number"
                        };
                        push(
                            problems,
                            CsvProblem {
                                kind: CsvProblemKind::NotANumber,
                                line,
                                offset: off + foff,
                                len: s.len(),
                                message: format!(
                                    "line {line}: `{}` value `{s}` is {what}",
                                    names[col.index]
                                ),
                                label: what.into(),
                                help: "every value must be a finite number; remove or fill the gap (interpolate missing samples before exporting)".into(),
                            },
                        );
                        None
                    }
                }
            };
            let (x, z) = (value(&xc, &mut problems), value(&zc, &mut problems));
            let (Some(x), Some(z)) = (x, z) else { continue };
            if let Some(&prev) = p.x.last()
                && x <= prev
            {
                let (foff, s) = f[xc.index];
                let prev_line = *p.lines.last().unwrap_or(&0);
                push(
                    &mut problems,
                    CsvProblem {
                        kind: CsvProblemKind::NotIncreasing,
                        line,
                        offset: off + foff,
                        len: s.len(),
                        message: format!(
                            "line {line}: position {s} does not increase (line {prev_line} had {})",
                            f64_short(prev / xc.factor)
                        ),
                        label: format!("not greater than line {prev_line}"),
                        help: "sort the file by position and remove repeated positions".into(),
                    },
                );
                continue;
            }
            p.x.push(x);
            p.z.push(z);
            p.lines.push(line);
            p.spans.push((off, text_line.len()));
        }
        if more > 0
            && let Some(last) = problems.last_mut()
        {
            last.help
                .push_str(&format!(" ({more} more problems of this file not shown)"));
        }
        if problems.is_empty() && p.x.len() < 4 {
            problems.push(CsvProblem {
                kind: CsvProblemKind::TooFew,
                line: hline,
                offset: hoff,
                len: header.len(),
                message: format!("the profile file has {} samples", p.x.len()),
                label: "too few samples below this header".into(),
                help: "a profile needs samples over at least one cell length, at most half the shortest wavelength apart".into(),
            });
        }
        if problems.is_empty() && !zc.unit_given {
            let mean = p.z.iter().sum::<f64>() / p.z.len() as f64;
            if let Some(i) = (0..p.z.len())
                .max_by(|&a, &b| (p.z[a] - mean).abs().total_cmp(&(p.z[b] - mean).abs()))
                && (p.z[i] - mean).abs() > PLAUSIBLE_LEVEL_M
            {
                problems.push(CsvProblem {
                    kind: CsvProblemKind::Unit,
                    line: hline,
                    offset: zc.offset,
                    len: zc.len,
                    message: format!(
                        "level `{z_name}` deviates by {:.3} m (line {}): millimetres written as metres?",
                        p.z[i] - mean,
                        p.lines[i]
                    ),
                    label: "no unit: metres".into(),
                    help: format!(
                        "a longitudinal level deviates by millimetres; if the values are in mm write the header as `{z_name} [mm]`"
                    ),
                });
            }
        }
        if problems.is_empty() {
            Ok(p)
        } else {
            Err(problems)
        }
    }

    /// Mean sample spacing, m.
    pub fn spacing(&self) -> f64 {
        (self.x[self.x.len() - 1] - self.x[0]) / (self.x.len() - 1) as f64
    }

    /// Length covered, m.
    pub fn length(&self) -> f64 {
        self.x[self.x.len() - 1] - self.x[0]
    }

    /// How many samples the whole windows of `cell` use: up to the first at or past the end of
    /// the last window (the interpolation there needs it), all of them when the profile is
    /// shorter than a cell.
    fn used(&self, cell: f64) -> usize {
        let count = window_count(self, cell).max(1);
        let end = self.x[0] + count as f64 * cell;
        (self.x.partition_point(|&x| x < end) + 1).min(self.x.len())
    }

    /// The widest gap between neighbouring samples the windows use: its width, m, and the
    /// index of the sample after it.
    pub fn largest_gap(&self, cell: f64) -> (f64, usize) {
        (1..self.used(cell))
            .map(|i| (self.x[i] - self.x[i - 1], i))
            .fold((0.0, 1), |a, b| if b.0 > a.0 { b } else { a })
    }
}

fn f64_short(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0');
    s.strip_suffix('.').unwrap_or(s).to_string()
}

/// Relative tolerance of the sampling check: a spacing within it of `λ/2` resolves `λ`.
const GAP_TOLERANCE: f64 = 1e-9;

/// A gap between two neighbouring samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gap {
    /// Index of the sample after the gap (the one before is `index - 1`).
    pub index: usize,
    /// Its width, m.
    pub width: f64,
}

/// A window whose level deviates too far after its grade and offset are removed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevelExcess {
    /// Index of the window, from 0.
    pub window: usize,
    /// Index of the sample nearest the largest deviation.
    pub sample: usize,
    /// The deviation, m (not finite when the levels overflow).
    pub level: f64,
}

/// Why a parsed profile cannot be turned into cell harmonics.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// Shorter than one cell.
    #[error("the profile covers {length} m, less than one cell of {cell} m")]
    TooShort {
        /// Covered length, m.
        length: f64,
        /// Cell length, m.
        cell: f64,
    },
    /// Samples too far apart, somewhere in the windows, for the shortest wavelength asked for.
    #[error(
        "{} gap(s) between samples are wider than the {needed} m order {order} (λ = {wavelength} m) needs",
        gaps.len() + more
    )]
    TooSparse {
        /// Highest order asked for.
        order: u32,
        /// Its wavelength, m.
        wavelength: f64,
        /// Largest admissible spacing, m.
        needed: f64,
        /// The gaps wider than `needed`, widest first (at most a dozen).
        gaps: Vec<Gap>,
        /// Further such gaps not listed.
        more: usize,
    },
    /// More windows than [`MAX_WINDOWS`].
    #[error("the profile gives {windows} cell windows, more than {MAX_WINDOWS}")]
    TooManyWindows {
        /// Windows.
        windows: usize,
    },
    /// A higher order than one realisation may hold or the resampled window resolves.
    #[error("order {order} asked for; a profile window gives at most order {limit}")]
    TooManyOrders {
        /// Highest order asked for.
        order: u32,
        /// The highest order a window gives.
        limit: u32,
    },
    /// Windows whose level, detrended, deviates by more than [`super::MAX_AMPLITUDE_M`] or is
    /// not finite.
    #[error("{} window(s) deviate by more than {} m", windows.len() + more, super::MAX_AMPLITUDE_M)]
    LevelTooLarge {
        /// The windows, in order (at most a dozen).
        windows: Vec<LevelExcess>,
        /// Further such windows not listed.
        more: usize,
    },
}

/// Whole cell windows in the profile.
fn window_count(profile: &Profile, cell: f64) -> usize {
    (profile.length() / cell * (1.0 + 1e-9)).floor() as usize
}

/// The orders a profile supports on its own: 1 up to its Nyquist limit `L/(2Δx)`, with `Δx` the
/// widest gap between samples the windows use.
pub fn nyquist_order(profile: &Profile, cell: f64) -> u32 {
    let (gap, _) = profile.largest_gap(cell);
    (cell / (2.0 * gap) * (1.0 + GAP_TOLERANCE))
        .floor()
        .min(u32::MAX as f64) as u32
}

/// The highest order a window of at most `max_resampled` points gives: four points per shortest
/// wavelength, and at most [`super::realise::MAX_ORDERS`].
fn max_order(max_resampled: usize) -> u32 {
    (max_resampled.saturating_sub(4) / 4).min(super::realise::MAX_ORDERS) as u32
}

/// The highest order [`windows`] gives (a bound on memory: one realisation holds at most
/// [`super::realise::MAX_ORDERS`] orders, and a window is resampled on at most 2²² points).
pub fn highest_order() -> u32 {
    max_order(MAX_RESAMPLED)
}

/// One realisation per whole cell-length window of the profile, with the orders `orders`.
pub fn windows(
    profile: &Profile,
    cell: f64,
    orders: RangeInclusive<u32>,
) -> Result<Vec<Irregularity>, ProfileError> {
    windows_with(profile, cell, orders, MAX_RESAMPLED)
}

/// [`windows`] with at most `max_resampled` points per resampled window.
fn windows_with(
    profile: &Profile,
    cell: f64,
    orders: RangeInclusive<u32>,
    max_resampled: usize,
) -> Result<Vec<Irregularity>, ProfileError> {
    let length = profile.length();
    let count = window_count(profile, cell);
    if count == 0 {
        return Err(ProfileError::TooShort { length, cell });
    }
    if count > MAX_WINDOWS {
        return Err(ProfileError::TooManyWindows { windows: count });
    }
    let top = *orders.end();
    let limit = max_order(max_resampled);
    if top > limit {
        return Err(ProfileError::TooManyOrders { order: top, limit });
    }
    let needed = cell / (2.0 * top as f64);
    let mut gaps: Vec<Gap> = (1..profile.used(cell))
        .map(|i| Gap {
            index: i,
            width: profile.x[i] - profile.x[i - 1],
        })
        .filter(|g| g.width > needed * (1.0 + GAP_TOLERANCE))
        .collect();
    if !gaps.is_empty() {
        gaps.sort_by(|a, b| b.width.total_cmp(&a.width));
        let more = gaps.len().saturating_sub(MAX_PROBLEMS);
        gaps.truncate(MAX_PROBLEMS);
        gaps.sort_by_key(|g| g.index);
        return Err(ProfileError::TooSparse {
            order: top,
            wavelength: cell / top as f64,
            needed,
            gaps,
            more,
        });
    }
    let dx = profile.spacing();
    let want = ((2.0 * cell / dx).ceil() as usize).max(4 * top as usize + 4);
    let m = want.next_power_of_two().min(max_resampled);
    let fft = rustfft::FftPlanner::new().plan_fft_forward(m);
    let h = cell / m as f64;
    let x0 = profile.x[0];
    let mut out = Vec::with_capacity(count);
    let mut excess = Vec::new();
    let mut seg = 0usize; // profile.x[seg] ≤ x < profile.x[seg + 1]
    for w in 0..count {
        let start = x0 + w as f64 * cell;
        // m + 1 points: the last one, a cell after the first, fixes the end-to-end ramp.
        let mut z: Vec<f64> = (0..=m)
            .map(|j| {
                let x = start + j as f64 * h;
                while seg + 2 < profile.x.len() && profile.x[seg + 1] <= x {
                    seg += 1;
                }
                hermite(profile, seg, x)
            })
            .collect();
        // Where the raw level peaks: the place to point at when the detrended level overflows.
        let peak = z
            .iter()
            .enumerate()
            .fold((0, 0.0f64), |(ja, a), (jb, &b)| {
                if a.is_nan() || b.abs() <= a.abs() {
                    (ja, a)
                } else {
                    (jb, b)
                }
            })
            .0;
        detrend(&mut z);
        // The largest deviation; a NaN (levels that overflow) counts as the largest.
        let (j, level) = z
            .iter()
            .copied()
            .enumerate()
            .fold((0, 0.0f64), |(ja, a), (jb, b)| {
                if a.is_nan() || b.abs() <= a.abs() {
                    (ja, a)
                } else {
                    (jb, b)
                }
            });
        if level.is_nan() || level.abs() > super::MAX_AMPLITUDE_M {
            let at = if level.is_finite() { j } else { peak };
            excess.push(LevelExcess {
                window: w,
                sample: nearest_sample(profile, start + at as f64 * h),
                level,
            });
            continue;
        }
        if !excess.is_empty() {
            continue;
        }
        z.truncate(m);
        let mut buf: Vec<c64> = z.iter().map(|&v| c64::new(v, 0.0)).collect();
        fft.process(&mut buf);
        let scale = 1.0 / m as f64;
        out.push(Irregularity {
            harmonics: orders
                .clone()
                .map(|k| {
                    let zk = buf[k as usize] * scale;
                    Harmonic {
                        order: k,
                        amplitude: 2.0 * zk.norm(),
                        phase: zk.arg(),
                    }
                })
                .collect(),
        });
    }
    if !excess.is_empty() {
        let more = excess.len().saturating_sub(MAX_PROBLEMS);
        excess.truncate(MAX_PROBLEMS);
        return Err(ProfileError::LevelTooLarge {
            windows: excess,
            more,
        });
    }
    Ok(out)
}

/// The index of the sample nearest `x`.
fn nearest_sample(p: &Profile, x: f64) -> usize {
    let i = p.x.partition_point(|&v| v < x).min(p.x.len() - 1);
    if i > 0 && (x - p.x[i - 1]) < (p.x[i] - x) {
        i - 1
    } else {
        i
    }
}

/// The cubic Hermite interpolant of the samples on segment `i` at `x`, with the slopes the
/// mean of the neighbouring chord slopes (Catmull–Rom for equal spacing; one-sided at the ends).
fn hermite(p: &Profile, i: usize, x: f64) -> f64 {
    let (x0, x1, z0, z1) = (p.x[i], p.x[i + 1], p.z[i], p.z[i + 1]);
    let h = x1 - x0;
    let chord = (z1 - z0) / h;
    let slope = |j: usize| -> f64 {
        let left = (j > 0).then(|| (p.z[j] - p.z[j - 1]) / (p.x[j] - p.x[j - 1]));
        let right = (j + 1 < p.x.len()).then(|| (p.z[j + 1] - p.z[j]) / (p.x[j + 1] - p.x[j]));
        match (left, right) {
            (Some(a), Some(b)) => 0.5 * (a + b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => chord,
        }
    };
    let (m0, m1) = (slope(i) * h, slope(i + 1) * h);
    let t = ((x - x0) / h).clamp(0.0, 1.0);
    let (t2, t3) = (t * t, t * t * t);
    (2.0 * t3 - 3.0 * t2 + 1.0) * z0
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * z1
        + (t3 - t2) * m1
}

/// Removes the end-to-end ramp of `z` (the straight line through its first and last sample, a
/// cell apart) and the mean of all but the last sample. A grade goes exactly, and the window
/// becomes periodic (no step at the seam) without touching its periodic content, which a
/// least-squares line would not leave alone (a cosine over a whole period correlates with a
/// ramp).
fn detrend(z: &mut [f64]) {
    let m = z.len() - 1;
    let (z0, slope) = (z[0], (z[m] - z[0]) / m as f64);
    for (j, v) in z.iter_mut().enumerate() {
        *v -= z0 + slope * j as f64;
    }
    let mean = z[..m].iter().sum::<f64>() / m as f64;
    for v in z.iter_mut() {
        *v -= mean;
    }
}

/// A profile sampled from harmonics (for tests and examples): `z(x)` at `x`, m.
pub fn evaluate(harmonics: &[Harmonic], cell: f64, x: f64) -> f64 {
    harmonics
        .iter()
        .map(|h| h.amplitude * (2.0 * PI * h.order as f64 * x / cell + h.phase).cos())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: f64 = 34.8;

    fn known() -> Vec<Harmonic> {
        vec![
            Harmonic {
                order: 3,
                amplitude: 2e-3,
                phase: 0.4,
            },
            Harmonic {
                order: 10,
                amplitude: 0.5e-3,
                phase: -1.0,
            },
        ]
    }

    fn csv(dx: f64, cells: f64, unit: &str, scale: f64) -> String {
        let mut s = format!("# a test profile\nx [m], z{unit}\n");
        let n = (cells * L / dx).round() as usize;
        for i in 0..=n {
            let x = 100.0 + i as f64 * dx;
            // Periodic part, plus an offset and a slope the detrending removes.
            let z = evaluate(&known(), L, x - 100.0) + 0.01 + 2e-5 * x;
            s.push_str(&format!("{x:.4}, {:.9}\n", z * scale));
        }
        s
    }

    /// A profile sampled from known harmonics gives them back in every window, the offset and
    /// slope removed.
    #[test]
    fn recovers_harmonics() {
        let p = Profile::parse(&csv(0.25, 3.2, " [mm]", 1e3), "x", "z").unwrap();
        let ws = windows(&p, L, 1..=20).unwrap();
        assert_eq!(ws.len(), 3);
        for w in &ws {
            for k in known() {
                let h = w.harmonics.iter().find(|h| h.order == k.order).unwrap();
                assert!((h.amplitude / k.amplitude - 1.0).abs() < 5e-3, "{h:?}");
                assert!((h.phase - k.phase).abs() < 5e-3, "{h:?}");
            }
            // The other orders hold only the interpolation error.
            let rest: f64 = w
                .harmonics
                .iter()
                .filter(|h| h.order != 3 && h.order != 10)
                .map(|h| h.amplitude)
                .fold(0.0, f64::max);
            assert!(rest < 2e-5, "{rest}");
        }
    }

    fn kinds(text: &str) -> Vec<(CsvProblemKind, usize)> {
        Profile::parse(text, "x", "z")
            .unwrap_err()
            .iter()
            .map(|p| (p.kind, p.line))
            .collect()
    }

    #[test]
    fn bad_files() {
        use CsvProblemKind::*;
        assert_eq!(kinds("x, level\n0, 0\n"), vec![(MissingColumn, 1)]);
        assert_eq!(kinds(""), vec![(MissingColumn, 0)]);
        assert_eq!(
            kinds("x, z\n0, 0\n1, nan\n2, 0.001\n3, abc\n4\n"),
            vec![(NotANumber, 3), (NotANumber, 5), (MissingColumn, 6)]
        );
        assert_eq!(
            kinds("x, z\n0, 0\n1, 0\n1, 0\n0.5, 0\n"),
            vec![(NotIncreasing, 4), (NotIncreasing, 5)]
        );
        assert_eq!(kinds("x [s], z\n0, 0\n"), vec![(Unit, 1)]);
        assert_eq!(kinds("x, z [furlong]\n0, 0\n"), vec![(Unit, 1)]);
        assert_eq!(kinds("x, z\n0, 0\n1, 0\n"), vec![(TooFew, 1)]);
        // Millimetres written as metres.
        assert_eq!(
            kinds("x, z\n0, 1.5\n1, -2.0\n2, 0.5\n3, 3.1\n"),
            vec![(Unit, 1)]
        );
        // Comments and blank lines keep the line numbers right; the offset points at the value.
        let text = "# c\n\nx, z\n0, 0\n1, 1e999\n";
        let e = Profile::parse(text, "x", "z").unwrap_err();
        assert_eq!(e[0].line, 5);
        assert_eq!(&text[e[0].offset..e[0].offset + e[0].len], "1e999");
    }

    #[test]
    fn window_errors() {
        let p = Profile::parse(&csv(0.25, 0.8, "", 1.0), "x", "z").unwrap();
        assert!(matches!(
            windows(&p, L, 1..=10),
            Err(ProfileError::TooShort { .. })
        ));
        let p = Profile::parse(&csv(1.0, 1.5, "", 1.0), "x", "z").unwrap();
        // Δx = 1 m: Nyquist order 17 (λ = 2.05 m).
        assert_eq!(nyquist_order(&p, L), 17);
        assert!(matches!(
            windows(&p, L, 1..=20),
            Err(ProfileError::TooSparse { order: 20, .. })
        ));
        assert_eq!(windows(&p, L, 1..=17).unwrap().len(), 1);
    }

    /// Orders past what the resampled window resolves are an error, not an index past the
    /// transform (with a 64-point cap, orders up to 15; the profile's own Nyquist order is 69).
    #[test]
    fn orders_capped_by_the_window() {
        let p = Profile::parse(&csv(0.25, 1.2, "", 1.0), "x", "z").unwrap();
        assert_eq!(nyquist_order(&p, L), 69);
        assert_eq!(
            windows_with(&p, L, 1..=69, 64),
            Err(ProfileError::TooManyOrders {
                order: 69,
                limit: 15
            })
        );
        let ws = windows_with(&p, L, 1..=15, 64).unwrap();
        let h = ws[0].harmonics.iter().find(|h| h.order == 3).unwrap();
        assert!((h.amplitude / 2e-3 - 1.0).abs() < 2e-2, "{h:?}");
        assert_eq!(highest_order(), 100_000);
    }

    /// A BOM before the header is skipped, and offsets still index the whole text.
    #[test]
    fn byte_order_mark() {
        let text = "\u{feff}x [m], z [mm]\n0, 0\n1, 1\n2, nan\n3, 0\n4, 0\n";
        let e = Profile::parse(text, "x", "z").unwrap_err();
        assert_eq!((e[0].kind, e[0].line), (CsvProblemKind::NotANumber, 4));
        assert_eq!(&text[e[0].offset..e[0].offset + e[0].len], "nan");
        let p = Profile::parse(&format!("\u{feff}{}", csv(0.25, 1.2, "", 1.0)), "x", "z");
        assert_eq!(p.unwrap().x.len(), 168);
    }

    /// The widest gap, not the mean spacing, bounds the orders: a dense profile with one wide
    /// gap is refused at that gap for a band that needs finer sampling.
    #[test]
    fn widest_gap() {
        let mut text = String::from("x, z\n");
        for i in 0..=400 {
            let x = if i < 200 {
                i as f64 * 0.1
            } else {
                10.0 + i as f64 * 0.1
            };
            text.push_str(&format!("{x:.4}, {:.6}\n", 1e-3 * (x * 0.7).sin()));
        }
        let p = Profile::parse(&text, "x", "z").unwrap();
        // Mean spacing 0.125 m, widest gap 10.1 m (lines 201 to 202).
        assert!(p.spacing() < 0.2);
        assert_eq!(nyquist_order(&p, L), 1);
        match windows(&p, L, 1..=20) {
            Err(ProfileError::TooSparse { gaps, more: 0, .. }) => {
                assert_eq!(gaps.len(), 1);
                assert_eq!(p.lines[gaps[0].index], 202);
                assert!((gaps[0].width - 10.1).abs() < 1e-9);
            }
            other => panic!("{other:?}"),
        }
        // A gap after the last whole window's end does not count.
        let mut text = String::from("x, z\n");
        for i in 0..=200 {
            text.push_str(&format!("{:.4}, 0\n", i as f64 * 0.2));
        }
        text.push_str("50, 0\n");
        let p = Profile::parse(&text, "x", "z").unwrap();
        assert_eq!(nyquist_order(&p, L), 87);
        assert_eq!(windows(&p, L, 1..=87).unwrap().len(), 1);
    }

    /// A level that deviates by more than a metre once detrended, or overflows, is refused at
    /// the sample nearest the deviation, for every window; a grade alone is not.
    #[test]
    fn level_bound() {
        let mut text = String::from("x, z [m]\n");
        for i in 0..=300 {
            let x = i as f64 * 0.25;
            let z = match i {
                40 => 1.5,
                200 => 1e308,
                201 => -1e308,
                _ => 0.01 * x,
            };
            text.push_str(&format!("{x}, {z:e}\n"));
        }
        let p = Profile::parse(&text, "x", "z").unwrap();
        match windows(&p, L, 1..=20) {
            Err(ProfileError::LevelTooLarge { windows, more: 0 }) => {
                assert_eq!(windows.len(), 2, "{windows:?}");
                assert_eq!((windows[0].window, windows[0].sample), (0, 40));
                assert!(windows[0].level > 1.2, "{windows:?}");
                assert_eq!(windows[1].window, 1);
                assert!(windows[1].sample.abs_diff(200) <= 1, "{windows:?}");
            }
            other => panic!("{other:?}"),
        }
        // A 1 % grade over 87 m is 0.87 m of level, taken out exactly.
        let text: String = std::iter::once("x, z [m]\n".to_string())
            .chain((0..=300).map(|i| format!("{}, {}\n", i as f64 * 0.25, 0.01 * i as f64 * 0.25)))
            .collect();
        let p = Profile::parse(&text, "x", "z").unwrap();
        assert!(windows(&p, L, 1..=20).is_ok());
    }
}
