//! `trackcheck solve FILE`: solve one design, print the maxima, write histories and spectra.

use std::path::{Path, PathBuf};

use clap::Args;

use super::{ExitStatus, Failure, Result, Ui};
use crate::pipeline;
use crate::report::Format;

/// Arguments of `trackcheck solve`.
#[derive(Debug, Args)]
#[command(
    long_about = "Solve one design with the periodic train–track–bridge method and print the \
maxima of every metric (wheel/rail forces, rail displacement, fastener forces per rail seat, \
slab, girder and bearing responses) together with the solver settings it used (ring size and \
why, harmonics, wavenumber cut-off, frequency points, iterations).\n\n\
With --out DIR it also writes the time histories and spectra as CSV files, one column per \
series, SI units named in each header:\n\
  wheel-force.csv               wheel/rail force of every wheel over one span period (N)\n\
  wheel-rail-displacement.csv   rail displacement under every wheel (m)\n\
  wheel-girder-displacement.csv girder displacement under every wheel (m)\n\
  wheel-force-spectrum.csv      two-sided harmonic magnitudes |P_k| at k·c/L (N)\n\
  passage.csv                   observed fastener force, slab and girder mid-span\n\
                                displacement, girder acceleration, bearing reactions over the\n\
                                passage window (N, m, m/s²)\n\
  passage-spectrum.csv          Fourier magnitudes |X(f)| of the passage series (SI·s)\n\
  fastener-envelope.csv         max compression and max uplift of every fastener of the span\n\
                                (two-rail model force, N) with their times",
    after_help = "Exit codes:\n  0  solved (with --dry-run: the estimate is within --max-memory)\n  2  input or tool error: the design is invalid, its estimated memory exceeds \
--max-memory, the solve failed (a singular or non-finite system names its frequency), or a file \
cannot be written\n\n\
Examples:\n  trackcheck solve presets/rpfs.yaml --out results/rpfs\n  trackcheck solve --dry-run my-design.yaml --max-memory 2GiB"
)]
pub struct SolveArgs {
    /// The design file.
    #[arg(value_name = "FILE")]
    pub design: PathBuf,
    /// Format of the summary on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Directory for the history and spectrum CSV files (created if missing).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print the resource estimate (frequency points, harmonics, ring size, cell size, peak
    /// memory, work, what drives the cost) without solving; exit 2 if it exceeds --max-memory.
    #[arg(long, conflicts_with = "out")]
    pub dry_run: bool,
    /// Memory limit.
    #[command(flatten)]
    pub memory: super::MemoryArgs,
}

/// Every file `--out DIR` may write (checked against the inputs before solving).
const RESULT_FILES: &[&str] = &[
    "wheel-force.csv",
    "wheel-rail-displacement.csv",
    "wheel-girder-displacement.csv",
    "wheel-force-spectrum.csv",
    "passage.csv",
    "passage-spectrum.csv",
    "fastener-envelope.csv",
    "car-body-acceleration.csv",
    "car-body-acceleration-spectrum.csv",
    "bogie-acceleration.csv",
    "suspension-force.csv",
];

fn write_files(dir: &Path, s: &crate::solve::Solution) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    for (name, table) in crate::report::solve::result_files(s) {
        debug_assert!(
            RESULT_FILES.contains(&name),
            "{name} is not in RESULT_FILES"
        );
        let mut f = std::io::BufWriter::new(std::fs::File::create(dir.join(name))?);
        crate::report::emit::write_csv(&table, &mut f)?;
    }
    Ok(())
}

/// Runs `trackcheck solve`.
pub fn run(args: &SolveArgs, ui: &Ui) -> Result<ExitStatus> {
    let limit = args.memory.limit()?;
    if let Some(dir) = &args.out {
        let inputs = super::clobber::inputs([&args.design]);
        super::clobber::check(
            &inputs,
            &[super::clobber::Output::FilesIn("--out", dir, RESULT_FILES)],
        )?;
    }
    let loaded = pipeline::load_designs(std::slice::from_ref(&args.design))?;
    ui.warnings(&loaded.warnings);
    let planned = &loaded.designs[0];
    let d = &planned.design;
    if args.dry_run {
        return dry_run(planned, limit, args.format, ui);
    }
    let s = ui.with_limits(limit, |o| pipeline::solve(d, Some(&planned.file), o))?;
    ui.document(&crate::report::solve::summary(d, &s), args.format, None)?;
    if let Some(dir) = &args.out {
        write_files(dir, &s).map_err(|e| {
            Failure::write(format!(
                "cannot write the result files to {}: {e}",
                crate::fmt::escape::path(dir)
            ))
        })?;
        ui.note(&format!(
            "wrote histories and spectra to {}",
            crate::fmt::escape::path(dir)
        ));
    }
    Ok(ExitStatus::Pass)
}

/// `solve --dry-run`: the estimate on stdout; exit 2 (with the diagnostic) beyond the limit.
fn dry_run(
    planned: &pipeline::PlannedDesign,
    limit: Option<u64>,
    format: Format,
    ui: &Ui,
) -> Result<ExitStatus> {
    let d = &planned.design;
    let (estimate, checked, max_memory) = ui.with_limits(limit, |o| {
        let checked = o.check_budget([(Some(planned.file.clone()), d)]);
        (o.estimate(d), checked, o.memory_limit())
    });
    let doc = crate::report::estimate::DryRun::new(estimate, d.solver.max_iterations, max_memory);
    ui.document(&doc, format, None)?;
    checked?;
    Ok(ExitStatus::Pass)
}
