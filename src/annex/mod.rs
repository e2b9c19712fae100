//! The tender annex: a directory with a self-contained `index.html` (every figure inline as
//! SVG, no scripts, no external fonts, styles or images, A4 print rules), the same content as a
//! Word document (`annex.docx`, [`docx`]) and its tables as an Excel workbook (`annex.xlsx`,
//! [`xlsx`]) and as one CSV file per table (`tables/`), the report as Markdown, CSV and LaTeX
//! (full document and `\input` fragment) beside it, and each figure as its own SVG file (and
//! PNG and PDF, [`FigureFormats`]) under `figures/`.
//!
//! The HTML is well-formed XML (XHTML syntax in an HTML5 document) so that tests can parse it.

pub mod docx;
pub mod tables;
pub mod xlsx;

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::figures::Figure;
use crate::fmt;
use crate::fmt::escape::html as escape;
use crate::model::{Beam, Damping, Design};
use crate::report::html::{STYLE, write_sections};
use crate::report::rules::{confidence_label, confidence_meaning};
use crate::report::{Document, Format, Report};
use crate::rules::Confidence;

/// One parameter table (a group of the paper's Tables 2–5): rows are parameters, columns designs.
#[derive(Debug, Clone)]
pub struct ParamTable {
    /// Group title (`Rail`).
    pub title: &'static str,
    /// Rows: parameter, unit, value per design (`—` where the design has none).
    pub rows: Vec<(String, &'static str, Vec<Param>)>,
}

/// One design's value of a parameter: its text, and the number when it is one (in the row's
/// unit, unrounded, for the workbook).
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// As shown (three significant figures for numbers; `—` where the design has none).
    pub text: String,
    /// The number in the row's unit, when the value is one.
    pub number: Option<f64>,
}

impl std::fmt::Display for Param {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text)
    }
}

impl From<String> for Param {
    fn from(text: String) -> Param {
        Param { text, number: None }
    }
}

fn num(v: f64) -> Param {
    Param {
        text: fmt::number(v),
        number: v.is_finite().then_some(v),
    }
}

fn count(n: usize) -> Param {
    Param {
        text: n.to_string(),
        number: Some(n as f64),
    }
}

/// The input parameters of every design, in engineering units.
pub fn parameter_tables(designs: &[Design]) -> Vec<ParamTable> {
    let dash = || Param::from("—".to_string());
    type Row = (String, &'static str, Vec<Param>);
    let row = |name: &str, unit: &'static str, f: &dyn Fn(&Design) -> Option<Param>| -> Row {
        (
            name.to_string(),
            unit,
            designs.iter().map(|d| f(d).unwrap_or_else(dash)).collect(),
        )
    };
    // Bending stiffness, mass and loss factor of a beam the design may lack.
    let beam_rows = |ei: &str, beam: &dyn Fn(&Design) -> Option<Beam>| -> Vec<Row> {
        vec![
            row(ei, "MN·m²", &|d| {
                beam(d).map(|b| num(b.bending_stiffness * 1e-6))
            }),
            row("mass per length", "kg/m", &|d| {
                beam(d).map(|b| num(b.mass_per_length))
            }),
            row("loss factor η", "", &|d| {
                beam(d).map(|b| num(b.loss_factor))
            }),
        ]
    };
    let mut t = Vec::new();
    t.push(ParamTable {
        title: "Design",
        rows: vec![
            row("track kind", "", &|d| {
                Some(d.kind.as_str().to_string().into())
            }),
            row("description", "", &|d| {
                d.description.clone().map(Param::from)
            }),
            row(
                "cell length L (girder span, or sleeper bay on rigid ground)",
                "m",
                &|d| Some(num(d.span)),
            ),
        ],
    });
    t.push(ParamTable {
        title: "Rail (both rails merged)",
        rows: beam_rows("bending stiffness EI", &|d| Some(d.rail)),
    });
    t.push(ParamTable {
        title: "Fasteners (a pair of rail seats per position)",
        rows: vec![
            row("type", "", &|d| Some(d.fastener.type_name.clone().into())),
            row("stiffness of the pair of rail seats", "kN/mm", &|d| {
                Some(num(d.fastener.stiffness * 1e-6))
            }),
            row("loss factor η", "", &|d| Some(num(d.fastener.loss_factor))),
            row("spacing d_rp", "m", &|d| Some(num(d.fastener.spacing))),
            row("fasteners per slab bay n_rp", "", &|d| {
                Some(count(d.fastener.per_slab))
            }),
            row("clip installation force per rail seat", "kN", &|d| {
                d.fastener.clip_force_per_seat.map(|c| num(c * 1e-3))
            }),
        ],
    });
    t.push(ParamTable {
        title: "Slabs or sleepers",
        rows: [
            beam_rows("bending stiffness EI", &|d| d.slab.map(|s| s.beam)),
            vec![
                row("slab length l_s", "m", &|d| {
                    d.slab.as_ref().map(|s| num(s.length))
                }),
                row("slabs per span n_s", "", &|d| {
                    d.slab.as_ref().map(|s| count(s.count))
                }),
            ],
        ]
        .concat(),
    });
    t.push(ParamTable {
        title: "Slab supports",
        rows: vec![
            row(
                "stiffness of one support (across the track)",
                "kN/mm",
                &|d| d.support.as_ref().map(|s| num(s.stiffness * 1e-6)),
            ),
            row("loss factor η", "", &|d| {
                d.support.as_ref().map(|s| num(s.loss_factor))
            }),
            row("spacing d_sp", "m", &|d| {
                d.support.as_ref().map(|s| num(s.spacing))
            }),
            row("supports per slab n_sp", "", &|d| {
                d.support.as_ref().map(|s| count(s.per_slab))
            }),
        ],
    });
    t.push(ParamTable {
        title: "Girder",
        rows: [
            beam_rows("bending stiffness EI (without slab)", &|d| {
                d.girder.map(|g| g.beam)
            }),
            vec![row(
                "first bending mode (with the track's mass)",
                "Hz",
                &|d| d.girder_first_mode().map(num),
            )],
        ]
        .concat(),
    });
    t.push(ParamTable {
        title: "Bearings (two per girder)",
        rows: vec![
            row("stiffness of one bearing", "kN/mm", &|d| {
                d.girder.as_ref().map(|g| num(g.bearing.stiffness * 1e-6))
            }),
            row("loss factor η", "", &|d| {
                d.girder.as_ref().map(|g| num(g.bearing.loss_factor))
            }),
            row("distance from the girder end d_bp", "m", &|d| {
                d.girder.as_ref().map(|g| num(g.bearing.offset))
            }),
        ],
    });
    t.push(ParamTable {
        title: "Train",
        rows: vec![
            row("train", "", &|d| d.train.name.clone().map(Param::from)),
            row("speed", "km/h", &|d| Some(num(d.train.speed * 3.6))),
            row("wheels (merged two-rail model)", "", &|d| {
                Some(count(d.train.wheels.len()))
            }),
            row(
                "static load per wheel position (axle load), largest",
                "kN",
                &|d| {
                    d.train
                        .wheels
                        .iter()
                        .map(|w| w.load)
                        .reduce(f64::max)
                        .map(|l| num(l * 1e-3))
                },
            ),
            row("train length, leading to last wheel", "m", &|d| {
                d.train.wheels.last().map(|w| num(-w.offset))
            }),
            row("unsprung wheel mass", "kg", &|d| {
                Some(num(d.train.wheel_mass))
            }),
            row("contact stiffness k_H", "kN/mm", &|d| {
                Some(num(d.train.contact_stiffness * 1e-6))
            }),
        ],
    });
    t.push(ParamTable {
        title: "Rail irregularity and model",
        rows: vec![
            row(
                "irregularity harmonics (order: amplitude, phase)",
                "mm, rad",
                &|d| {
                    Some(Param::from(if d.irregularity.harmonics.is_empty() {
                        "smooth rail".to_string()
                    } else {
                        d.irregularity
                            .harmonics
                            .iter()
                            .map(|h| {
                                format!(
                                    "{}: {} mm, {}",
                                    h.order,
                                    fmt::number(h.amplitude * 1e3),
                                    fmt::number(h.phase)
                                )
                            })
                            .collect::<Vec<_>>()
                            .join("; ")
                    }))
                },
            ),
            row("damping model", "", &|d| {
                Some(Param::from(match d.damping {
                    Damping::Hysteretic => "hysteretic".to_string(),
                    Damping::Viscous(_) => "viscous".to_string(),
                }))
            }),
            row("highest force harmonic", "Hz", &|d| {
                Some(num(d.solver.max_frequency))
            }),
        ],
    });
    t
}

/// What the annex needs besides the report.
pub struct AnnexInput<'a> {
    /// The report (tables).
    pub report: &'a Report,
    /// Designs, input order.
    pub designs: &'a [Design],
    /// Figures overlaying every design.
    pub overlay: &'a [Figure],
    /// Figures of each design alone, input order.
    pub per_design: &'a [Vec<Figure>],
}

fn write_table(out: &mut dyn Write, t: &ParamTable, names: &[&str]) -> io::Result<()> {
    writeln!(out, "<h3>{}</h3>", escape(t.title))?;
    writeln!(out, "<table>")?;
    write!(out, "<thead><tr><th>parameter</th><th>unit</th>")?;
    for n in names {
        write!(out, "<th>{}</th>", escape(n))?;
    }
    writeln!(out, "</tr></thead>\n<tbody>")?;
    for (p, u, vals) in &t.rows {
        write!(out, "<tr><td>{}</td><td>{}</td>", escape(p), escape(u))?;
        for v in vals {
            write!(out, "<td class=\"num\">{}</td>", escape(&v.text))?;
        }
        writeln!(out, "</tr>")?;
    }
    writeln!(out, "</tbody>\n</table>")
}

fn write_figure(out: &mut dyn Write, f: &Figure, number: usize) -> io::Result<()> {
    writeln!(out, "<figure id=\"{}-figure\">", escape(&f.chart.id))?;
    out.write_all(f.svg().as_bytes())?;
    writeln!(
        out,
        "<figcaption>Figure {number}. {}: {}</figcaption>\n</figure>",
        escape(&f.chart.title),
        escape(&f.caption)
    )
}

/// The confidence words of the annex's legend with their meaning, in the order of
/// [`Confidence::ALL`] (the words as [`confidence_label`] prints them).
pub fn confidence_legend() -> Vec<(String, &'static str)> {
    Confidence::ALL
        .iter()
        .map(|&c| {
            let m = confidence_meaning(c);
            (
                confidence_label(c),
                m.strip_prefix("UNVERIFIED: ").unwrap_or(m),
            )
        })
        .collect()
}

/// Writes the annex HTML page.
pub fn write_html(input: &AnnexInput<'_>, out: &mut dyn Write) -> io::Result<()> {
    let r = input.report;
    let names: Vec<&str> = input.designs.iter().map(|d| d.name.as_str()).collect();
    writeln!(out, "<!DOCTYPE html>")?;
    writeln!(
        out,
        "<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">"
    )?;
    writeln!(out, "<head>\n<meta charset=\"utf-8\"/>")?;
    writeln!(out, "<title>Annex: {}</title>", escape(&r.title))?;
    writeln!(out, "<style>{STYLE}</style>\n</head>\n<body>")?;
    writeln!(
        out,
        "<h1>Annex: track dynamics of {}</h1>",
        escape(&names.join(", "))
    )?;
    writeln!(out, "<p>{}</p>", escape(&intro(&r.tool)))?;
    writeln!(out, "<h2>Rule files and sources</h2>\n<ul>")?;
    for f in &r.rule_files {
        writeln!(out, "<li>{}</li>", escape(f))?;
    }
    writeln!(
        out,
        "</ul>\n<table>\n<thead><tr><th>rule</th><th>document</th><th>clause</th><th>confidence</th><th>source</th><th>file</th></tr></thead>\n<tbody>"
    )?;
    for rule in &r.rules {
        writeln!(
            out,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&rule.id),
            escape(&rule.document),
            escape(rule.clause.as_deref().unwrap_or("—")),
            escape(&confidence_label(rule.confidence)),
            escape(rule.source.as_deref().unwrap_or("—")),
            escape(&rule.file)
        )?;
    }
    writeln!(out, "</tbody>\n</table>")?;
    writeln!(
        out,
        "<p>Confidence, as each rule file states it:</p>\n<dl class=\"legend\">"
    )?;
    for (word, meaning) in confidence_legend() {
        writeln!(
            out,
            "<dt>{}</dt><dd>{}</dd>",
            escape(&word),
            escape(meaning)
        )?;
    }
    writeln!(out, "</dl>")?;

    write_sections(&r.sections(), out)?;

    writeln!(out, "<h2>Input parameters</h2>")?;
    writeln!(out, "<p>{PARAMETERS_NOTE}</p>")?;
    for t in parameter_tables(input.designs) {
        write_table(out, &t, &names)?;
    }

    let mut n = 0;
    writeln!(out, "<h2>Figures: all designs</h2>")?;
    for f in input.overlay {
        n += 1;
        write_figure(out, f, n)?;
    }
    if input.designs.len() > 1 {
        for (d, figs) in input.designs.iter().zip(input.per_design) {
            writeln!(out, "<h2>Figures: {}</h2>", escape(&d.name))?;
            for f in figs {
                n += 1;
                write_figure(out, f, n)?;
            }
        }
    }
    writeln!(out, "</body>\n</html>")
}

/// The file that marks a directory as an annex written by trackcheck, so a later run may
/// replace it without `--force`.
pub const MARKER: &str = ".trackcheck-annex";

/// Why an annex could not be written.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum AnnexError {
    /// The target directory holds files that are not an earlier annex.
    #[error(
        "{} is not empty and is not an annex written by trackcheck",
        crate::fmt::escape::path(dir)
    )]
    #[diagnostic(
        code(trackcheck::annex::not_an_annex),
        help(
            "choose a new or empty directory, or pass --force to replace its contents \
             with the annex"
        )
    )]
    NotAnAnnex {
        /// The directory given with `--report`.
        dir: PathBuf,
    },
    /// A file or directory could not be written; nothing is left at the target.
    #[error(
        "cannot write the annex to {}: {source}",
        crate::fmt::escape::path(dir)
    )]
    #[diagnostic(
        code(trackcheck::annex::io),
        help("check that the parent directory exists and is writable, and that there is space")
    )]
    Io {
        /// The directory given with `--report`.
        dir: PathBuf,
        /// The failed operation.
        source: io::Error,
    },
}

/// The annex's diagnostic codes: the `code(…)` of [`AnnexError`]'s variants (documented in
/// docs/input-reference.md, "Output errors").
pub mod code {
    crate::diag::codes! {
        NOT_AN_ANNEX = "trackcheck::annex::not_an_annex",
            "`--report DIR` names a non-empty directory that is not an earlier annex (use `--force` to replace it)";
        IO = "trackcheck::annex::io",
            "the annex could not be written (nothing is left at the target)";
    }
}
pub use code::CODES;

/// Whether `dir` may be replaced: it does not exist, is empty, or is an earlier annex (it holds
/// [`MARKER`]).
fn replaceable(dir: &Path) -> io::Result<bool> {
    match std::fs::read_dir(dir) {
        Ok(mut entries) => Ok(entries.next().is_none() || dir.join(MARKER).is_file()),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(true),
        Err(e) => Err(e),
    }
}

/// Which files each figure is written as under `figures/` (the Word annex embeds PNG whatever
/// is chosen).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FigureFormats {
    /// SVG (the figure writer's own output).
    pub svg: bool,
    /// PNG at [`crate::figures::raster::PNG_SCALE`] pixels per SVG unit.
    pub png: bool,
    /// PDF, one page of the figure's size.
    pub pdf: bool,
}

impl Default for FigureFormats {
    /// SVG only.
    fn default() -> FigureFormats {
        FigureFormats {
            svg: true,
            png: false,
            pdf: false,
        }
    }
}

impl FigureFormats {
    /// Parses `svg,png,pdf` (any non-empty subset, any order).
    ///
    /// # Errors
    /// The word that is not one of `svg`, `png`, `pdf`.
    pub fn parse(list: &str) -> Result<FigureFormats, String> {
        let mut f = FigureFormats {
            svg: false,
            png: false,
            pdf: false,
        };
        for w in list.split(',').map(str::trim) {
            match w {
                "svg" => f.svg = true,
                "png" => f.png = true,
                "pdf" => f.pdf = true,
                other => return Err(other.to_string()),
            }
        }
        Ok(f)
    }
}

/// How the annex is written.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AnnexOptions {
    /// The figure files.
    pub figures: FigureFormats,
}

/// Writes the annex to `dir` with the default [`AnnexOptions`]; see [`write_dir_with`].
///
/// # Errors
/// As [`write_dir_with`].
pub fn write_dir(
    dir: &Path,
    input: &AnnexInput<'_>,
    force: bool,
) -> Result<Vec<PathBuf>, AnnexError> {
    write_dir_with(dir, input, force, &AnnexOptions::default())
}

/// Writes the annex to `dir` and returns the files written (paths under `dir`).
///
/// Everything is written to a temporary directory beside `dir` first and renamed into place at
/// the end, so a failure leaves no half-written annex and an earlier annex's stale files (a
/// figure of a design no longer compared) do not survive. A non-empty `dir` that is not an
/// earlier annex is refused unless `force`.
///
/// # Errors
/// [`AnnexError::NotAnAnnex`] for a foreign non-empty `dir` without `force`;
/// [`AnnexError::Io`] when a file cannot be written or renamed (the temporary directory is
/// removed).
pub fn write_dir_with(
    dir: &Path,
    input: &AnnexInput<'_>,
    force: bool,
    options: &AnnexOptions,
) -> Result<Vec<PathBuf>, AnnexError> {
    let io_err = |source| AnnexError::Io {
        dir: dir.to_path_buf(),
        source,
    };
    if !force && !replaceable(dir).map_err(io_err)? {
        return Err(AnnexError::NotAnAnnex {
            dir: dir.to_path_buf(),
        });
    }
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "annex".into());
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let pid = std::process::id();
    let tmp = parent.join(format!(".{name}.tmp-{pid}"));
    let old = parent.join(format!(".{name}.old-{pid}"));
    let _ = std::fs::remove_dir_all(&tmp);
    let result = write_files(&tmp, input, options).and_then(|files| {
        if dir.exists() {
            std::fs::rename(dir, &old)?;
        }
        if let Err(e) = std::fs::rename(&tmp, dir) {
            // Put the earlier annex back.
            let _ = std::fs::rename(&old, dir);
            return Err(e);
        }
        let _ = std::fs::remove_dir_all(&old);
        Ok(files)
    });
    match result {
        Ok(files) => Ok(files.into_iter().map(|f| dir.join(f)).collect()),
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            Err(io_err(e))
        }
    }
}

/// One figure of the annex with its number, its file path stem under `figures/`, and its
/// SVG, PNG (with size) and, when asked, PDF.
struct Drawn<'a> {
    figure: &'a Figure,
    /// The design it shows alone (`None`: every design overlaid).
    design: Option<usize>,
    number: usize,
    stem: PathBuf,
    svg: String,
    png: (Vec<u8>, u32, u32),
    pdf: Option<Vec<u8>>,
}

/// Every figure of the annex in its order (overlays, then each design's when there are
/// several), drawn in parallel (each figure's bytes do not depend on the thread).
fn draw<'a>(input: &'a AnnexInput<'_>, pdf: bool) -> io::Result<Vec<Drawn<'a>>> {
    use rayon::prelude::*;
    let figures = Path::new("figures");
    let mut jobs: Vec<(&Figure, Option<usize>, PathBuf)> = input
        .overlay
        .iter()
        .map(|f| (f, None, figures.join(&f.id)))
        .collect();
    if input.designs.len() > 1 {
        for (i, (d, figs)) in input.designs.iter().zip(input.per_design).enumerate() {
            // The index keeps two designs whose names slug alike apart.
            let sub = figures.join(format!("{}-{}", i + 1, fmt::slug(&d.name)));
            jobs.extend(figs.iter().map(|f| (f, Some(i), sub.join(&f.id))));
        }
    }
    jobs.into_par_iter()
        .enumerate()
        .map(|(i, (figure, design, stem))| {
            let svg = figure.svg();
            let png = crate::figures::raster::png(&svg).map_err(io::Error::other)?;
            let pdf = if pdf {
                Some(crate::figures::raster::pdf(&svg).map_err(io::Error::other)?)
            } else {
                None
            };
            Ok(Drawn {
                figure,
                design,
                number: i + 1,
                stem,
                svg,
                png,
                pdf,
            })
        })
        .collect()
}

/// The Word annex's blocks: the same content as `index.html`, in its order.
fn docx_blocks<'a>(
    input: &AnnexInput<'_>,
    all: &[tables::Table],
    drawn: &'a [Drawn<'_>],
) -> Vec<docx::Block<'a>> {
    use docx::Block;
    let r = input.report;
    let names: Vec<&str> = input.designs.iter().map(|d| d.name.as_str()).collect();
    let mut b = vec![
        Block::Heading(1, format!("Annex: track dynamics of {}", names.join(", "))),
        Block::Para(intro(&r.tool)),
        Block::Contents,
        Block::Heading(2, "Rule files and sources".into()),
    ];
    b.extend(r.rule_files.iter().cloned().map(Block::Bullet));
    if let Some(t) = all.iter().find(|t| t.name == "Sources") {
        b.extend(docx::table_block(t).into_iter().skip(1));
    }
    b.push(Block::Para(
        "Confidence, as each rule file states it:".into(),
    ));
    b.extend(
        confidence_legend()
            .into_iter()
            .map(|(w, m)| Block::Field(w, m.to_string())),
    );
    b.extend(docx::section_blocks(&r.sections()));
    b.push(Block::Heading(2, "Input parameters".into()));
    b.push(Block::Para(PARAMETERS_NOTE.into()));
    for t in all.iter().filter(|t| t.inputs) {
        b.extend(docx::table_block(t));
    }
    b.push(Block::Heading(2, "Figures: all designs".into()));
    let mut shown = None;
    for d in drawn {
        if d.design != shown {
            shown = d.design;
            if let Some(design) = d.design.and_then(|i| input.designs.get(i)) {
                b.push(Block::Heading(2, format!("Figures: {}", design.name)));
            }
        }
        b.push(Block::Figure(docx::DocxFigure {
            png: &d.png.0,
            width: d.png.1,
            height: d.png.2,
            caption: format!(
                "Figure {}. {}: {}",
                d.number, d.figure.chart.title, d.figure.caption
            ),
        }));
    }
    b
}

/// The annex's opening paragraph.
fn intro(tool: &str) -> String {
    format!(
        "Produced by {tool}. Vertical train–track–bridge dynamics by the periodic frequency-domain method; \
         every value is train-induced unless stated. Same input gives the same annex byte for byte."
    )
}

const PARAMETERS_NOTE: &str =
    "As validated, in engineering units; both rails are merged in the model.";

/// A CSV file with a UTF-8 byte-order mark (so that Excel reads `m/s²` right).
fn csv_with_bom(records: &crate::report::Records) -> io::Result<Vec<u8>> {
    let mut buf = crate::report::emit::BOM.to_vec();
    crate::report::emit::write_csv(records, &mut buf)?;
    Ok(buf)
}

/// Writes every file of the annex under `root` (created); returns their paths relative to it.
fn write_files(
    root: &Path,
    input: &AnnexInput<'_>,
    options: &AnnexOptions,
) -> io::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(root.join("figures"))?;
    std::fs::create_dir_all(root.join("tables"))?;
    let mut written = Vec::new();
    let mut put = |rel: PathBuf, bytes: &[u8]| -> io::Result<()> {
        if let Some(parent) = rel.parent() {
            std::fs::create_dir_all(root.join(parent))?;
        }
        std::fs::write(root.join(&rel), bytes)?;
        written.push(rel);
        Ok(())
    };
    put(
        PathBuf::from(MARKER),
        b"written by trackcheck; safe to replace\n",
    )?;
    let mut html = Vec::new();
    write_html(input, &mut html)?;
    put(PathBuf::from("index.html"), &html)?;
    for (name, format) in [
        ("report.md", Format::Markdown),
        ("report.tex", Format::Latex),
    ] {
        let mut buf = Vec::new();
        format.emit(input.report, &crate::report::Style::default(), &mut buf)?;
        put(PathBuf::from(name), &buf)?;
    }
    put(
        PathBuf::from("report.csv"),
        &csv_with_bom(&crate::report::Document::records(input.report))?,
    )?;
    let mut body = Vec::new();
    crate::report::latex::emit_fragment(&input.report.sections(), &mut body)?;
    put(PathBuf::from("report-body.tex"), &body)?;

    let all = tables::tables(input.report, input.designs);
    for (i, t) in all.iter().enumerate() {
        let mut rec = crate::report::Records::new(t.header.clone());
        for row in &t.rows {
            rec.push(row.iter().map(|c| match c {
                tables::Cell::Number { value, .. } => fmt::machine(*value),
                tables::Cell::Text(s) => s.clone(),
            }));
        }
        put(
            Path::new("tables").join(format!("{:02}-{}.csv", i + 1, fmt::slug(&t.name))),
            &csv_with_bom(&rec)?,
        )?;
    }
    let title = format!("Annex: {}", input.report.title);
    put(
        PathBuf::from("annex.xlsx"),
        &xlsx::workbook(&title, &all).map_err(io::Error::other)?,
    )?;

    let drawn = draw(input, options.figures.pdf)?;
    put(
        PathBuf::from("annex.docx"),
        &docx::document(&title, &docx_blocks(input, &all, &drawn))?,
    )?;
    for d in &drawn {
        if options.figures.svg {
            put(d.stem.with_extension("svg"), d.svg.as_bytes())?;
        }
        if options.figures.png {
            put(d.stem.with_extension("png"), &d.png.0)?;
        }
        if let Some(pdf) = &d.pdf {
            put(d.stem.with_extension("pdf"), pdf)?;
        }
    }
    Ok(written)
}
