//! What `check` and `compare` share: their report options, and emitting an outcome (the
//! report to stdout or `--output`, the annex to `--report DIR`).

use std::path::PathBuf;

use clap::Args;

use super::{ExitStatus, Failure, Result, Ui};
use crate::pipeline::{Outcome, PlanOptions};
use crate::report::Format;

/// Options shared by `check` and `compare`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Rule files to evaluate, in order (default: the built-in rules/metro-elevated.yaml).
    #[arg(long = "rules", value_name = "FILE")]
    pub rules: Vec<PathBuf>,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,

    /// Write the report to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Also write a tender annex to DIR: a self-contained DIR/index.html (every figure inline as
    /// SVG, input parameter tables, rule sources; prints on A4), the same as a Word document
    /// DIR/annex.docx (figures as PNG), its tables as an Excel workbook DIR/annex.xlsx and as
    /// one CSV file each under DIR/tables/ (with a UTF-8 BOM), the report as DIR/report.md,
    /// DIR/report.csv, DIR/report.tex and its body DIR/report-body.tex, and each figure under
    /// DIR/figures/ in the formats of --figure-format.
    #[arg(long = "report", value_name = "DIR")]
    pub report_dir: Option<PathBuf>,

    /// The files each annex figure is written as under DIR/figures/: a comma-separated list of
    /// svg, png (2 pixels per SVG unit, 1520 pixels wide) and pdf (one page of the figure's
    /// size), drawn with the font shipped with trackcheck so every machine writes the same bytes.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "svg",
        requires = "report_dir",
        value_parser = parse_figure_formats
    )]
    pub figure_format: crate::annex::FigureFormats,

    /// With --format latex: write only the document body, to \input into a document of your
    /// own that loads the packages array, longtable, booktabs and amssymb.
    #[arg(long)]
    pub latex_fragment: bool,

    /// With --format csv: start the output with a UTF-8 byte-order mark, so that Excel on
    /// Windows reads units such as m/s² right (the annex's CSV files always have one).
    #[arg(long)]
    pub csv_bom: bool,

    /// Replace the contents of a non-empty `--report` DIR that is not an earlier annex (an
    /// earlier annex is always replaced, stale files included).
    #[arg(long, requires = "report_dir")]
    pub force: bool,

    /// Count warnings (a warn rule failing, or a rule at or above its warning threshold) as
    /// failures: exit 1 if any.
    #[arg(long)]
    pub deny_warnings: bool,

    /// Memory limit (every design is checked before the first solve).
    #[command(flatten)]
    pub memory: super::MemoryArgs,

    /// Solve limit (the whole run is checked before the first solve).
    #[command(flatten)]
    pub solves: super::SolvesArgs,

    /// Solve every design under the load cases of FILE (`schema: trackcheck-cases/1`: speeds,
    /// irregularity cases, optionally a train) instead of its own speed and irregularity; each
    /// rule is judged on its worst case, which the report names (docs/input-reference.md,
    /// "Load-case files").
    #[arg(long, value_name = "FILE")]
    pub cases: Option<PathBuf>,

    /// Let the reference design's verdict on the absolute rules set the exit status too (by
    /// default the reference is judged for information only).
    #[arg(long)]
    pub judge_baseline: bool,
}

fn parse_figure_formats(list: &str) -> std::result::Result<crate::annex::FigureFormats, String> {
    crate::annex::FigureFormats::parse(list)
        .map_err(|w| format!("`{w}` is not a figure format (use svg, png, pdf, comma-separated)"))
}

impl ReportArgs {
    /// Reads `--cases FILE` for the plan's designs into the plan's load case (its warnings
    /// shown); without `--cases` the plan keeps each design's own load case.
    pub fn load_cases(
        &self,
        plan: &mut crate::pipeline::Plan,
        ui: &super::Ui,
    ) -> super::Result<()> {
        if let Some(path) = &self.cases {
            let designs: Vec<_> = plan.designs.iter().map(|d| d.design.clone()).collect();
            let loaded = crate::pipeline::load_cases(path, &designs)?;
            ui.warnings(&loaded.warnings);
            plan.load_case = crate::pipeline::LoadCase::Cases(loaded.cases);
        }
        Ok(())
    }

    /// Refuses outputs (`--output`, `--report`, and `extra`, such as `--figure`) that are
    /// inputs of the run: `designs`, the rule files, the load-case file and the profile files
    /// they name.
    pub fn check_outputs(
        &self,
        designs: &[std::path::PathBuf],
        extra: &[super::clobber::Output<'_>],
    ) -> super::Result<()> {
        use super::clobber::{self, Output};
        let inputs = clobber::inputs(designs.iter().chain(&self.rules).chain(&self.cases));
        let mut outputs: Vec<Output<'_>> = extra.to_vec();
        outputs.extend(self.output.as_deref().map(|p| Output::File("--output", p)));
        outputs.extend(
            self.report_dir
                .as_deref()
                .map(|p| Output::Dir("--report", p)),
        );
        clobber::check(&inputs, &outputs)
    }

    /// The plan options these arguments ask for.
    pub fn plan_options(&self) -> PlanOptions {
        PlanOptions {
            deny_warnings: self.deny_warnings,
            insertion_loss_figure: None,
            // `--format html` is the annex page, figures included.
            annex_figures: self.report_dir.is_some() || self.format == Format::Html,
            judge_baseline: self.judge_baseline,
            ..PlanOptions::default()
        }
    }
}

/// Writes the report (and the annex) of an outcome; returns its exit status.
pub fn outcome(ui: &Ui, outcome: &Outcome, args: &ReportArgs) -> Result<ExitStatus> {
    let output = args.output.as_deref();
    let write_err = |e: std::io::Error| Failure::write(format!("cannot format the output: {e}"));
    match args.format {
        Format::Html => {
            let input = outcome
                .annex_input()
                .expect("the plan asks for the annex figures for --format html");
            let mut page = Vec::new();
            crate::annex::write_html(&input, &mut page).map_err(write_err)?;
            ui.emit(&page, output)?;
        }
        Format::Latex if args.latex_fragment => {
            let mut body = Vec::new();
            let sections = crate::report::Document::sections_at(
                &outcome.report,
                ui.style(args.format, output).detail,
            );
            crate::report::latex::emit_fragment(&sections, &mut body).map_err(write_err)?;
            ui.emit(&body, output)?;
        }
        Format::Csv if args.csv_bom => {
            let mut bytes = crate::report::emit::BOM.to_vec();
            bytes.extend(
                args.format
                    .render_styled(&outcome.report, &ui.style(args.format, output))
                    .map_err(write_err)?,
            );
            ui.emit(&bytes, output)?;
        }
        _ => ui.document(&outcome.report, args.format, output)?,
    }
    if let Some(dir) = &args.report_dir {
        let input = outcome
            .annex_input()
            .expect("the plan asks for the annex figures when --report is given");
        let options = crate::annex::AnnexOptions {
            figures: args.figure_format,
        };
        let files = crate::annex::write_dir_with(dir, &input, args.force, &options)
            .map_err(Failure::new)?;
        ui.note(&format!(
            "wrote {} ({} files)",
            crate::fmt::escape::path(dir.join("index.html")),
            files.len()
        ));
    }
    if (args.output.is_some() || !args.format.is_human_readable())
        && (ui.verbosity != super::ui::Verbosity::Quiet || outcome.report.exit_code != 0)
    {
        ui.note(&outcome.report.summary);
    }
    Ok(outcome.status)
}
