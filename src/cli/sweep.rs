//! `trackcheck sweep DESIGN... --speed 40:160:10`: every metric against train speed.

use std::path::PathBuf;

use clap::Args;

use super::error::{At, code};
use super::{ExitStatus, Failure, Result, Ui};
use crate::pipeline;
use crate::report::Format;
use crate::rules::eval::Verdict;
use crate::sweep;

/// Long description shown by `trackcheck sweep --help`.
pub const LONG_ABOUT: &str = "Solve each design at each train speed and print every metric against speed, \
one table per design, with the speeds where a deny rule fails marked ✗ and the failing rules \
named. The speed in the design file is replaced; everything else is kept.\n\n\
Designs and speeds are solved one after another (each solve already uses every core for its \
frequency sweep); results are listed in input order. Relative rules are skipped: a sweep has \
no baseline (use `trackcheck compare`).";

/// Arguments of `trackcheck sweep`.
#[derive(Debug, Args)]
#[command(
    after_help = concat!(
        "Exit codes:\n",
        "  0  every design passes its deny rules at every speed\n",
        "  1  a deny rule fails for some design at some speed\n",
        "  2  input or tool error (invalid design, rule file or --speed, unwritable file, solve failure)\n\n",
        "Examples:\n",
        "  trackcheck sweep presets/dbb.yaml presets/rpfs.yaml presets/ssfs.yaml --speed 40:160:10\n",
        "  trackcheck sweep presets/ssfs.yaml --speed 60,80,120 --format csv --figure disp.svg"
    )
)]
pub struct SweepArgs {
    /// Design files.
    #[arg(required = true, value_name = "DESIGN")]
    pub designs: Vec<PathBuf>,

    /// Speeds in km/h: START:STOP:STEP (both ends included) or a comma list (`60,80,120`).
    #[arg(long, value_name = "KM/H", default_value = "40:160:10")]
    pub speed: String,

    /// Rule files (default: the built-in rules/metro-elevated.yaml).
    #[arg(long = "rules", value_name = "FILE")]
    pub rules: Vec<PathBuf>,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,

    /// Write the output to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,

    /// Also write an SVG figure of one metric against speed (see --figure-metric), with the
    /// rules' absolute limits on it drawn and failing speeds crossed.
    #[arg(long, value_name = "FILE.svg")]
    pub figure: Option<PathBuf>,

    /// The metric of --figure (default: the metric of the first rule that applies to a design
    /// of the sweep and has an absolute limit, which is drawn).
    #[arg(long, value_name = "METRIC")]
    pub figure_metric: Option<String>,

    /// Memory limit (every design at every speed is checked before the first solve).
    #[command(flatten)]
    pub memory: super::MemoryArgs,
}

/// Runs `trackcheck sweep`.
pub fn run(args: &SweepArgs, ui: &Ui) -> Result<ExitStatus> {
    let limit = args.memory.limit()?;
    let speeds = sweep::parse_speeds(&args.speed).map_err(|e| {
        Failure::arg_at(
            code::SPEED,
            At::Option("--speed"),
            format!("--speed {e}"),
            "not speeds in km/h",
            Some(
                "give START:STOP:STEP (both ends included) or a list: 40:160:10, 60,80,120".into(),
            ),
        )
    })?;
    if let Some(m) = args.figure_metric.as_deref()
        && args.figure.is_some()
        && crate::metrics::find(m).is_none()
    {
        let hint = crate::metrics::suggest(m)
            .map(|s| format!("did you mean `{s}`? "))
            .unwrap_or_default();
        return Err(Failure::arg_at(
            code::FIGURE_METRIC,
            At::Option("--figure-metric"),
            format!("--figure-metric `{m}` is not a metric"),
            "not a registered metric",
            Some(format!("{hint}`trackcheck rules --metrics` lists them")),
        ));
    }
    super::clobber::check_files(
        args.designs.iter().chain(&args.rules),
        &[("--output", &args.output), ("--figure", &args.figure)],
    )?;
    // The same rule as a load-case file's `speeds:` list.
    if let Some(p) = speeds
        .windows(2)
        .find_map(|w| crate::input::speed_order(w[0], w[1]))
    {
        return Err(Failure::arg_at(
            code::SPEED,
            At::Option("--speed"),
            format!("--speed: {}", p.message),
            &p.label,
            Some(p.help),
        ));
    }
    let rules = pipeline::load_rules(&args.rules)?;
    super::study::check_values(
        ui,
        "--speed",
        "train.speed",
        crate::units::Dim::SPEED,
        &speeds,
    )?;
    let loaded = pipeline::load_designs(&args.designs)?;
    ui.warnings(&loaded.warnings);
    super::study::sweep_budget(ui, limit, &loaded.designs, &speeds)?;
    let designs = loaded.into_designs();
    ui.advance(0.0, designs.len() * speeds.len(), Some("sweep: solving"));
    let max_memory = limit.unwrap_or_else(crate::solve::default_max_memory);
    let result = sweep::sweep(&designs, &speeds, &rules, max_memory, &mut |done, total| {
        ui.advance(
            done as f64,
            total,
            Some(&format!("sweep: {done}/{total} solved")),
        )
    });
    ui.done();
    let sw = result.map_err(|(name, v, e)| {
        let mut f = Failure::arg(
            code::SOLVE_FAILED,
            format!("solving design `{name}` at {} failed", crate::fmt::speed(v)),
            None,
        );
        f.push(e);
        f
    })?;
    ui.document(&sw, args.format, args.output.as_deref())?;
    if let Some(path) = &args.figure {
        let metric = args
            .figure_metric
            .as_deref()
            .unwrap_or_else(|| sweep::figure::default_metric(&rules, &designs));
        match sweep::figure::metric_vs_speed(&sw, &designs, &rules, metric) {
            Some(fig) => ui.write_file(path, fig.svg())?,
            None => ui.note(&format!(
                "note: `{metric}` has no value for these designs; no figure written"
            )),
        }
    }
    Ok(ExitStatus::from_failed(
        sw.points.iter().any(|p| p.verdict == Verdict::Fail),
    ))
}
