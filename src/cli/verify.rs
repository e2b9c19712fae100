//! `trackcheck verify DESIGN`: cross-check the periodic solver against the independent
//! time-domain finite-element solver.

use std::path::PathBuf;

use clap::Args;

use super::error::{At, code};
use super::{ExitStatus, Failure, Result, Ui};
use crate::pipeline::{self, Settings, SettingsError};
use crate::report::Format;
use crate::timedomain::TimeDomainSettings;

/// Long help of `trackcheck verify`.
pub const LONG_ABOUT: &str = "Solve a design twice — with the periodic frequency-domain solver and with an \
independent time-domain finite-element model of the same structure on a ring of spans (Hermite \
beam elements, springs with dashpots, Newmark integration, wheels coupled exactly at every \
step) — and print every metric side by side with its difference.\n\n\
Both solvers use the viscous damping model k(1 + iωη/ω_ref) with the design's reference \
frequencies: a time-domain model cannot represent hysteretic damping, so a design with \
hysteretic damping is verified with the viscous model and default references (said in the \
output). Differences are relative to the larger of the two values; for a small quantity \
(fastener uplift, the smallest bearing reaction) relative to the largest value of the same \
signal (named in the table). One-third-octave band levels are energies over each solver's \
record, and the records differ (the time-domain record starts one span before the observed span \
and ends when the girder's ringing has decayed by 20 dB, the periodic one is its whole ring \
period): they are shown with their difference in dB, computed with the time-domain spectra \
padded to the periodic window, but not judged.";

/// Text after the options in `trackcheck verify --help`.
pub const AFTER_HELP: &str = "Exit codes:\n  0  every judged metric agrees within the tolerance\n  1  at least one judged metric differs by more than the tolerance\n  2  the design is invalid, or a solver failed\n\nExample:\n  trackcheck verify presets/rpfs.yaml --tolerance 2";

/// Arguments of `trackcheck verify`.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    /// Design file.
    #[arg(value_name = "DESIGN")]
    pub design: PathBuf,

    /// Largest accepted difference, percent.
    #[arg(long, value_name = "PCT", default_value_t = 2.0)]
    pub tolerance: f64,

    /// Keep only the leading wheel of the train (a quicker check).
    #[arg(long)]
    pub lead_wheel_only: bool,

    /// Time-domain solver: rail elements per fastener bay (even; default: the rail element at
    /// most 0.4/β, β the decay wavenumber of the rail on its fasteners, at least two per bay);
    /// 1 to 64, an odd N or 1 is rounded up to even (said on stderr).
    #[arg(long, value_name = "N")]
    pub rail_elements: Option<usize>,

    /// Time-domain solver: longest slab or girder element, m (0.05 to 100).
    #[arg(long, value_name = "M", default_value_t = TimeDomainSettings::default().max_element_length)]
    pub max_element: f64,

    /// Time-domain solver: time steps per period of the highest excitation frequency (8 to
    /// 1000).
    #[arg(long, value_name = "N", default_value_t = TimeDomainSettings::default().steps_per_cycle)]
    pub steps_per_cycle: f64,

    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,

    /// Memory limit (the time-domain solve is estimated before anything is allocated).
    #[command(flatten)]
    pub memory: super::MemoryArgs,
}

/// `--rail-elements`: 1 to 64 per fastener bay. The default gives two to four (a rail element
/// of at most 0.4/β, β the rail's decay wavenumber on its fasteners); 64 is sixteen times the
/// finest default, a rail element of about 1 cm, far below any rail bending wavelength up to
/// the solver's frequency limit: results stopped changing long before, only the cost grows.
pub const RAIL_ELEMENTS: (usize, usize) = (1, 64);

/// `--max-element`: 0.05 m to 100 m. The default 0.6 m already changes no reported maximum by
/// more than about 0.5 % when halved; 0.05 m is twelve times finer. Above 100 m (longer than
/// any span) the element length is set by the span's fixed points alone.
pub const MAX_ELEMENT: (f64, f64) = (0.05, 100.0);

/// `--steps-per-cycle`: 8 to 1000. Newmark's average-acceleration rule errs in a period by
/// about (2π/N)²/12: 0.14 % at the default 48, 3e-5 % at 1000; below 8 steps a cycle is not
/// resolved, above 1000 only the cost grows.
pub const STEPS_PER_CYCLE: (f64, f64) = (8.0, 1000.0);

impl VerifyArgs {
    /// The cross-check's settings, range-checked; an error names the argument.
    fn settings(&self) -> Result<Settings> {
        self.check_ranges()?;
        let settings = Settings {
            tolerance: self.tolerance / 100.0,
            lead_wheel_only: self.lead_wheel_only,
            time_domain: TimeDomainSettings {
                rail_elements_per_bay: self.rail_elements,
                max_element_length: self.max_element,
                steps_per_cycle: self.steps_per_cycle,
                ..TimeDomainSettings::default()
            },
        };
        let (id, flag, message) = match settings.check() {
            Ok(()) => return Ok(settings),
            Err(SettingsError::Tolerance(_)) => (
                code::TOLERANCE,
                "--tolerance",
                format!(
                    "--tolerance must be a positive percentage, got {}",
                    self.tolerance
                ),
            ),
            Err(SettingsError::RailElements) => (
                code::VERIFY_SETTINGS,
                "--rail-elements",
                "--rail-elements must be at least 1".to_string(),
            ),
            Err(SettingsError::MaxElement(v)) => (
                code::VERIFY_SETTINGS,
                "--max-element",
                format!("--max-element must be a positive length in metres, got {v}"),
            ),
            Err(SettingsError::StepsPerCycle(v)) => (
                code::VERIFY_SETTINGS,
                "--steps-per-cycle",
                format!("--steps-per-cycle must be at least 8, got {v}"),
            ),
            Err(e @ SettingsError::Extent(..)) => {
                return Err(Failure::arg(code::VERIFY_SETTINGS, e.to_string(), None));
            }
        };
        Err(Failure::arg_at(
            id,
            At::Option(flag),
            message,
            "out of range",
            None,
        ))
    }
}

impl VerifyArgs {
    /// The hard ranges of the time-domain settings ([`RAIL_ELEMENTS`], [`MAX_ELEMENT`],
    /// [`STEPS_PER_CYCLE`]); an error points at the argument.
    fn check_ranges(&self) -> Result<()> {
        let out = |flag: &str, message: String, help: &str| {
            Err(Failure::arg_at(
                code::VERIFY_SETTINGS,
                At::Option(flag),
                message,
                "out of range",
                Some(help.to_string()),
            ))
        };
        if let Some(n) = self.rail_elements
            && !(RAIL_ELEMENTS.0..=RAIL_ELEMENTS.1).contains(&n)
        {
            return out(
                "--rail-elements",
                format!(
                    "--rail-elements must be from {} to {} per fastener bay, got {n}",
                    RAIL_ELEMENTS.0, RAIL_ELEMENTS.1
                ),
                "the default (two to four per bay, from the rail's decay wavenumber) is \
                 converged; 64 per bay is a rail element of about 1 cm, finer than any result \
                 needs, and more only costs memory and time",
            );
        }
        let m = self.max_element;
        if !(MAX_ELEMENT.0..=MAX_ELEMENT.1).contains(&m) {
            return out(
                "--max-element",
                format!(
                    "--max-element must be from {} m to {} m, got {m}",
                    MAX_ELEMENT.0, MAX_ELEMENT.1
                ),
                "the default 0.6 m changes no maximum by more than about 0.5 % when halved; \
                 0.05 m is twelve times finer, and shorter elements only cost memory and time",
            );
        }
        let n = self.steps_per_cycle;
        if !(STEPS_PER_CYCLE.0..=STEPS_PER_CYCLE.1).contains(&n) {
            return out(
                "--steps-per-cycle",
                format!(
                    "--steps-per-cycle must be from {} to {}, got {n}",
                    STEPS_PER_CYCLE.0, STEPS_PER_CYCLE.1
                ),
                "Newmark's period error is about (2π/N)²/12: 0.14 % at the default 48 and \
                 3e-5 % at 1000; fewer than 8 steps do not resolve a cycle, more than 1000 only \
                 cost memory and time",
            );
        }
        Ok(())
    }
}

/// Refuses a time-domain solve whose estimated peak memory exceeds the limit, naming the
/// arguments that drive it.
fn check_time_domain_budget(
    args: &VerifyArgs,
    design: &crate::model::Design,
    settings: &Settings,
    limit: Option<u64>,
) -> Result<crate::timedomain::estimate::TimeDomainEstimate> {
    let e = crate::timedomain::estimate::estimate(design, &settings.time_domain);
    let limit = limit.unwrap_or_else(crate::solve::default_max_memory);
    if e.peak_bytes <= limit as f64 {
        return Ok(e);
    }
    let bytes = crate::fmt::bytes;
    let (flag, drives) = if e.history_bytes > e.model_bytes {
        (
            "--steps-per-cycle",
            format!(
                "the recorded histories ({}: {:.3e} time steps per span period)",
                bytes(e.history_bytes),
                e.steps_per_period
            ),
        )
    } else if args.rail_elements.is_some() {
        (
            "--rail-elements",
            format!(
                "the ring model ({}: {:.3e} unknowns, half-bandwidth {:.0})",
                bytes(e.model_bytes),
                e.dofs,
                e.bandwidth
            ),
        )
    } else {
        (
            "--max-element",
            format!(
                "the ring model ({}: {:.3e} unknowns, half-bandwidth {:.0})",
                bytes(e.model_bytes),
                e.dofs,
                e.bandwidth
            ),
        )
    };
    Err(Failure::arg_at(
        code::VERIFY_TOO_LARGE,
        At::Option(flag),
        format!(
            "the time-domain solve of {} needs an estimated {}, more than the limit of {}; \
             most of it is {drives}",
            args.design.display(),
            bytes(e.peak_bytes),
            bytes(limit as f64)
        ),
        "drives the memory",
        Some(format!(
            "use coarser settings (the defaults: --rail-elements from the design, \
             --max-element {}, --steps-per-cycle {}), or raise --max-memory if the machine has \
             the memory",
            TimeDomainSettings::default().max_element_length,
            TimeDomainSettings::default().steps_per_cycle
        )),
    ))
}

/// Runs `trackcheck verify`.
pub fn run(args: &VerifyArgs, ui: &Ui) -> Result<ExitStatus> {
    let limit = args.memory.limit()?;
    let settings = args.settings()?;
    let loaded = pipeline::load_designs(std::slice::from_ref(&args.design))?;
    ui.warnings(&loaded.warnings);
    let design = &loaded.designs[0].design;
    let per_bay = settings.time_domain.rail_elements(design);
    if let Some(n) = args.rail_elements
        && n != per_bay
    {
        ui.note(&format!(
            "note: --rail-elements {n} is used as {per_bay} (the time-domain solver needs an \
             even number of rail elements per fastener bay, at least two)"
        ));
    }
    check_time_domain_budget(args, design, &settings, limit)?;
    let v = ui.with_run_options(|o| pipeline::verify_with(design, &settings, o))?;
    ui.document(&v.document(), args.format, None)?;
    Ok(v.status)
}
