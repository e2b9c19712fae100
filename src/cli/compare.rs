//! `trackcheck compare DESIGN...`: solve several designs, evaluate the rules, print a ranked
//! report.

use std::path::PathBuf;

use clap::Args;

use super::error::{At, code};
use super::{ExitStatus, Failure, ReportArgs, Result, Ui};
use crate::metrics::insertion::IlQuantity;
use crate::pipeline::{self, Plan, PlannedDesign};
use crate::report::BaselineChoice;
use crate::rules::RuleSet;

/// Long description shown by `trackcheck compare --help`.
pub const LONG_ABOUT: &str = "Solve several designs (one after the other, each solve using every core), evaluate the design rules on each, and \
print a ranked comparison: one row per design with its verdict and the value of every rule, \
one table per rule across the designs, every metric, one-third-octave band levels, and how \
the ranking was made.\n\n\
Designs are ranked by verdict (pass, pass with warnings, fail), then by the number of \
failing rules, then by worst utilisation (the largest measured/limit ratio over every judged \
rule; lower is better), then input order.\n\n\
Relative rules (for example: max bearing reaction at least 10 % below the baseline, or \
insertion loss at least 10 dB in every one-third-octave band 31.5–80 Hz) compare each design \
with the reference, the first design unless --baseline names another (the report says which \
in its first lines). The reference is not a candidate: relative rules are not evaluated on it \
(its cells say `reference`), it is judged on the absolute rules for information, shown apart \
and not ranked, and its verdict does not set the exit status unless --judge-baseline. \
Without relative rules (and without --baseline or --figure) every design is a candidate.\n\n\
The default output is short: the ranking, every failure and warning with its value, limit, \
location and help, and one summary line; --verbose adds the per-rule tables, every metric and \
the band levels, --quiet prints only the summary line when a design fails.\n\n\
The report lists the one-third-octave insertion loss (baseline level − design level, dB, \
1–200 Hz) of the left bearing force and the girder mid-span acceleration of every design; \
--figure draws one of them.\n\n\
Without --rules the built-in rules/metro-elevated.yaml is used (`trackcheck rules` lists it). \
Fastener forces are reported per rail seat: half the merged two-rail model force.";

/// Text after the options in `trackcheck compare --help`: exit codes and an example.
pub const AFTER_HELP: &str = concat!(
    "Exit codes:\n",
    "  0  every candidate passes its deny rules (warnings allowed, unless --deny-warnings)\n",
    "  1  a candidate (or, under --judge-baseline, the reference) fails a deny rule (or has a\n",
    "     warning, under --deny-warnings)\n",
    "  2  input or tool error: a design or rule file is invalid (every problem is printed,\n",
    "     pointing at the value), a file cannot be read or written, or a solve failed\n\n",
    "Examples:\n  trackcheck compare presets/dbb.yaml presets/rpfs.yaml presets/ssfs.yaml --format markdown --output comparison.md\n",
    "  trackcheck compare presets/dbb.yaml presets/ssfs.yaml --rules examples/rules/insertion-loss.yaml --figure il.svg"
);

/// Arguments of `trackcheck compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// Design files, in the order the report lists them before ranking.
    #[arg(required = true, value_name = "DESIGN")]
    pub designs: Vec<PathBuf>,

    /// Name of the reference design for relative rules (default: the first design, when the
    /// rules have relative rules or --figure is given).
    #[arg(long, value_name = "NAME")]
    pub baseline: Option<String>,

    /// Also write an SVG figure of the one-third-octave insertion loss of every design against
    /// the baseline (see --figure-quantity): one series per design, bands on a logarithmic
    /// frequency axis, and the required insertion loss of every insertion-loss rule on that
    /// quantity drawn over its bands.
    #[arg(long, value_name = "FILE.svg")]
    pub figure: Option<PathBuf>,

    /// The quantity of --figure: `bearing-force` (left bearing force) or `girder-acceleration`
    /// (girder mid-span acceleration). Default: the quantity of the first insertion-loss rule,
    /// else `bearing-force`.
    #[arg(long, value_name = "QUANTITY", requires = "figure")]
    pub figure_quantity: Option<String>,

    /// Common report options.
    #[command(flatten)]
    pub report: ReportArgs,
}

/// The quantity of `--figure`: `--figure-quantity`, else that of the first insertion-loss
/// rule, else the bearing force.
fn figure_quantity(args: &CompareArgs, rules: &RuleSet) -> Result<IlQuantity> {
    match &args.figure_quantity {
        Some(q) => IlQuantity::find(q).ok_or_else(|| {
            let ids: Vec<_> = IlQuantity::ALL.iter().map(|q| q.id()).collect();
            Failure::arg_at(
                code::FIGURE_QUANTITY,
                At::Option("--figure-quantity"),
                format!("--figure-quantity `{q}` is not an insertion-loss quantity"),
                "not an insertion-loss quantity",
                Some(format!("expected {}", ids.join(" or "))),
            )
        }),
        None => Ok(rules
            .rules
            .iter()
            .find_map(|r| r.insertion_loss())
            .unwrap_or(IlQuantity::BearingForce)),
    }
}

/// The index of the `--baseline` design.
fn baseline(name: &str, designs: &[PlannedDesign]) -> Result<usize> {
    let names: Vec<_> = designs.iter().map(|d| d.design.name.as_str()).collect();
    names.iter().position(|n| *n == name).ok_or_else(|| {
        let hint = crate::diag::suggest(name, names.iter().copied())
            .map(|s| format!("did you mean `{s}`? "))
            .unwrap_or_default();
        Failure::arg_at(
            code::BASELINE,
            At::Option("--baseline"),
            format!("--baseline `{name}` is not one of the designs"),
            "no design of this name",
            Some(format!("{hint}designs: {}", names.join(", "))),
        )
    })
}

/// Runs `trackcheck compare`.
pub fn run(args: &CompareArgs, ui: &Ui) -> Result<ExitStatus> {
    let limit = args.report.memory.limit()?;
    let figure: Vec<_> = args
        .figure
        .as_deref()
        .map(|p| super::clobber::Output::File("--figure", p))
        .into_iter()
        .collect();
    args.report.check_outputs(&args.designs, &figure)?;
    let max_solves = args.report.solves.limit()?;
    let rules = pipeline::load_rules(&args.report.rules)?;
    let quantity = figure_quantity(args, &rules)?;
    let loaded = pipeline::load_designs(&args.designs)?;
    ui.warnings(&loaded.warnings);
    // The reference: named, else the first design when something needs one.
    let needs_reference = rules.rules.iter().any(|r| r.is_relative()) || args.figure.is_some();
    let (reference, choice) = match args.baseline.as_deref() {
        Some(name) => (
            Some(baseline(name, &loaded.designs)?),
            BaselineChoice::Named,
        ),
        None => (needs_reference.then_some(0), BaselineChoice::First),
    };
    let mut plan = Plan::compare(loaded.designs, rules, reference.unwrap_or(0));
    plan.baseline = reference;
    plan.options = args.report.plan_options();
    plan.options.baseline_choice = choice;
    plan.options.insertion_loss_figure = args.figure.as_ref().map(|_| quantity);
    args.report.load_cases(&mut plan, ui)?;
    let outcome = ui.with_run_limits(limit, max_solves, |o| pipeline::run(&plan, o))?;
    if let Some(path) = &args.figure {
        match &outcome.insertion_loss_figure {
            Some(fig) => ui.write_file(path, fig.svg())?,
            None => ui.note(&format!(
                "note: no design other than the baseline has a {}; no figure written",
                quantity.title()
            )),
        }
    }
    super::emit::outcome(ui, &outcome, &args.report)
}
