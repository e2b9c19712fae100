//! `trackcheck tune DESIGN --vary KEY=MIN:MAX`: the passing range of one design parameter.

use std::path::PathBuf;

use clap::Args;

use super::error::{At, code};
use super::{ExitStatus, Failure, Result, Ui};
use crate::fmt;
use crate::pipeline;
use crate::report::Format;
use crate::sweep::tune::{self, Settings, TuneError};

/// Long description shown by `trackcheck tune --help`.
pub const LONG_ABOUT: &str = "Vary one design parameter between MIN and MAX and find the range over which \
every deny rule passes, and the value within it that minimises an objective metric.\n\n\
Method: the design is solved at --samples values spread over the range (geometrically when MIN \
> 0), every rule is evaluated at each, and each end of the passing samples is refined by \
bisection between the last failing and first passing value until the bracket is narrower than \
--tolerance (relative). This assumes each rule's utilisation is monotonic in the parameter \
(so that the passing set is one interval); the report warns when the samples show otherwise. \
The reported bound is a value that was solved and passes; the failing value next to it is \
shown too. The objective (default: the worst utilisation over the rules) is minimised over \
every passing value solved, refined by a golden-section search around the best one.\n\n\
Parameters (design-file keys, docs/input-reference.md): support.stiffness (alias \
slab-support.stiffness), support.loss-factor, fastener.stiffness, fastener.loss-factor, \
slab.mass-per-length, girder.bearing.stiffness, train.speed. Values take units: \
`support.stiffness=5 MN/m:100 MN/m`. Relative rules (reductions and insertion losses against a \
baseline) are skipped: a tune has no baseline.\n\n\
--figure draws each rule's utilisation against the parameter, with the line utilisation = 1 and \
the passing range shaded.";

/// Arguments of `trackcheck tune`.
#[derive(Debug, Args)]
#[command(
    after_help = concat!(
        "Exit codes:\n",
        "  0  a passing range was found\n",
        "  1  no value in the range passes every deny rule\n",
        "  2  input or tool error\n\n",
        "Examples:\n",
        "  trackcheck tune presets/ssfs.yaml --vary support.stiffness=2e6:3e7 --objective bearing.reaction.max\n",
        "  trackcheck tune presets/ssfs.yaml --vary support.stiffness=2e6:3e7 --figure utilisation.svg"
    )
)]
pub struct TuneArgs {
    /// The design file.
    #[arg(value_name = "DESIGN")]
    pub design: PathBuf,

    /// The parameter and its range, KEY=MIN:MAX.
    #[arg(long, value_name = "KEY=MIN:MAX")]
    pub vary: String,

    /// Rule files (default: the built-in rules/metro-elevated.yaml).
    #[arg(long = "rules", value_name = "FILE")]
    pub rules: Vec<PathBuf>,

    /// Metric to minimise within the passing range (default: the worst utilisation).
    #[arg(long, value_name = "METRIC")]
    pub objective: Option<String>,

    /// Initial samples over the range.
    #[arg(long, default_value_t = 7, value_parser = clap::value_parser!(u32).range(2..=100))]
    pub samples: u32,

    /// Relative bracket width at which bisection and the golden-section search stop.
    #[arg(long, default_value_t = 0.01)]
    pub tolerance: f64,

    /// Skip the golden-section refinement of the objective (report the best value solved).
    #[arg(long)]
    pub no_refine: bool,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,

    /// Write the output to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Also write an SVG figure of each rule's utilisation against the parameter (every value
    /// solved), with the line utilisation = 1 and the passing range shaded.
    #[arg(long, value_name = "FILE.svg")]
    pub figure: Option<PathBuf>,

    /// Memory limit (checked over the --vary range before the first solve).
    #[command(flatten)]
    pub memory: super::MemoryArgs,
}

/// Narrowest `--tolerance`.
const MIN_TOLERANCE: f64 = 1e-6;
/// Widest `--tolerance`.
const MAX_TOLERANCE: f64 = 0.5;

/// The failure of a tune, naming the argument at fault.
fn failure(e: TuneError) -> Failure {
    match e {
        TuneError::NoSuchPart(_) => Failure::arg_at(
            code::VARY,
            At::Option("--vary"),
            format!("--vary: {e}"),
            "not a part of this design",
            None,
        ),
        TuneError::UnknownObjective(ref id) => {
            let hint = crate::metrics::suggest(id)
                .map(|s| format!("did you mean `{s}`? "))
                .unwrap_or_default();
            Failure::arg_at(
                code::OBJECTIVE,
                At::Option("--objective"),
                format!("--objective: {e}"),
                "not a registered metric",
                Some(format!(
                    "{hint}`trackcheck rules --metrics` lists the metrics"
                )),
            )
        }
        TuneError::Solve { key, value, source } => {
            let mut f = Failure::arg(
                code::SOLVE_FAILED,
                format!("solving at {key} = {value} failed"),
                None,
            );
            f.push(source);
            f
        }
    }
}

/// Runs `trackcheck tune`.
pub fn run(args: &TuneArgs, ui: &Ui) -> Result<ExitStatus> {
    let limit = args.memory.limit()?;
    let (param, lo, hi) = tune::parse_vary(&args.vary).map_err(|e| {
        Failure::arg_at(
            code::VARY,
            At::Option("--vary"),
            format!("--vary {e}"),
            "not KEY=MIN:MAX of a tunable parameter",
            None,
        )
    })?;
    if !(MIN_TOLERANCE..=MAX_TOLERANCE).contains(&args.tolerance) {
        return Err(Failure::arg_at(
            code::TOLERANCE,
            At::Option("--tolerance"),
            format!(
                "--tolerance must be from 1e-6 to 0.5 (a relative width), not {}",
                fmt::echo(args.tolerance)
            ),
            "out of range",
            Some(
                "each halving of the bracket costs one solve: 0.01 (the default) takes about 7 per \
                 bound, 1e-6 about 20; a narrower bracket than 1e-6 resolves digits the model does \
                 not have, and a wider one than 0.5 brackets nothing"
                    .into(),
            ),
        ));
    }
    super::study::check_values(ui, "--vary", param.key, param.dim, &[lo, hi])?;
    super::clobber::check_files(
        std::iter::once(&args.design).chain(&args.rules),
        &[("--output", &args.output), ("--figure", &args.figure)],
    )?;
    let rules = pipeline::load_rules(&args.rules)?;
    let loaded = pipeline::load_designs(std::slice::from_ref(&args.design))?;
    ui.warnings(&loaded.warnings);
    super::study::tune_budget(ui, limit, &loaded.designs[0], param, lo, hi)?;
    let design = &loaded.designs[0].design;
    let settings = Settings {
        samples: args.samples as usize,
        tolerance: args.tolerance,
        refine: !args.no_refine,
    };
    // Solves to expect, for the progress bar: the samples, a bisection of each bound (one solve
    // per halving of the bracket to the tolerance) and the golden-section search (one per
    // 0.618 of the bracket); the bar grows if the search takes more.
    let halvings = (1.0 / args.tolerance).log2().ceil() as usize;
    let golden = (args.tolerance.ln() / 0.618f64.ln()).ceil() as usize + 2;
    let expected = settings.samples + 2 * halvings + if settings.refine { golden } else { 0 };
    let mut n = 0;
    ui.advance(0.0, expected, Some("tune: solving"));
    let t = tune::tune(
        design,
        param,
        lo,
        hi,
        &rules,
        args.objective.as_deref(),
        settings,
        &mut |s| {
            n += 1;
            ui.advance(
                n as f64,
                expected.max(n + 1),
                Some(&format!("tune solve {n}: {} ({})", param.key, s.stage)),
            );
            ui.note(&format!(
                "solve {n}: {} = {} {}",
                param.key,
                fmt::parameter(s.value, param.unit),
                if s.passes { "pass" } else { "fail" }
            ));
        },
    )
    .map_err(failure);
    ui.done();
    let t = t?;
    ui.document(&t, args.format, args.output.as_deref())?;
    if let Some(path) = &args.figure {
        ui.write_file(path, crate::sweep::figure::tune_utilisation(&t).svg())?;
    }
    Ok(ExitStatus::from_failed(t.range.is_none()))
}
