//! The terminal side of every command: stdout and stderr writes that never panic, the one
//! reporter that renders errors and maps them to exit codes, and progress from the pipeline's
//! events.

use std::cell::RefCell;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use miette::Diagnostic;

use super::ColorChoice;
use super::error::{Failure, Result};
use crate::diag::Problem;
use crate::fmt;
use crate::pipeline::{Event, ExitStatus, RunOptions, Solver};
use crate::report::{Detail, Format, Style};
use crate::solve::SolveEvent;

/// Width of diagnostics without `COLUMNS`, and of stdout when it is not a terminal.
const DEFAULT_WIDTH: usize = 100;

/// How much `check` and `compare` print (`-q`, default, `-v`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verbosity {
    /// `--quiet`: the summary line when something fails, else nothing.
    Quiet,
    /// The default: short on a terminal table, everything in document formats.
    Normal,
    /// `--verbose`: everything.
    Verbose,
}

impl Verbosity {
    /// From the `--quiet` and `--verbose` flags (clap makes them exclusive).
    pub fn of(quiet: bool, verbose: bool) -> Verbosity {
        match (quiet, verbose) {
            (true, _) => Verbosity::Quiet,
            (_, true) => Verbosity::Verbose,
            _ => Verbosity::Normal,
        }
    }
}

/// Output settings and state shared by the commands.
#[derive(Debug)]
pub struct Ui {
    /// Colour diagnostics.
    pub color: bool,
    /// Width for wrapping diagnostics: `COLUMNS` if set (40–1000), else 100.
    pub width: usize,
    /// Whether stderr is a terminal (progress is shown only then).
    pub terminal: bool,
    /// Colour verdicts on stdout (`--color always`, or auto: stdout is a terminal and
    /// `NO_COLOR` is unset).
    pub out_color: bool,
    /// Width of stdout: `COLUMNS` if set, else the terminal's, else (piped) 100.
    pub out_width: usize,
    /// How much `check` and `compare` print.
    pub verbosity: Verbosity,
    /// Set when a write to stderr failed: the command then exits 2 (atomic: the solver's
    /// timing lines are written from its thread).
    stderr_failed: AtomicBool,
    /// The progress bar on stderr while one is shown (only when stderr is a terminal).
    bar: RefCell<Option<ProgressBar>>,
    /// Solves of the run ended so far (two may run side by side, so they need not end in step
    /// order).
    solved: std::cell::Cell<usize>,
}

/// Progress bar positions per solve: a solve's own progress (the time-domain solver's steps)
/// moves the bar in fractions of a solve.
const TICKS: u64 = 1000;

impl Ui {
    /// The settings for this process: colour by `choice` (auto: the stream is a terminal and
    /// `NO_COLOR` is unset), width by `COLUMNS` (stdout: else the terminal's width), output
    /// detail by `verbosity`.
    pub fn new(choice: ColorChoice, verbosity: Verbosity) -> Ui {
        let terminal = std::io::stderr().is_terminal();
        let out_terminal = std::io::stdout().is_terminal();
        let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
        let color_for = |tty: bool| match choice {
            ColorChoice::Always => true,
            ColorChoice::Never => false,
            ColorChoice::Auto => tty && !no_color,
        };
        let columns = std::env::var("COLUMNS")
            .ok()
            .and_then(|c| c.trim().parse::<usize>().ok())
            .map(|c| c.clamp(40, 1000));
        let width = columns.unwrap_or(DEFAULT_WIDTH);
        let out_width = columns
            .or_else(|| {
                out_terminal
                    .then(|| comfy_table::Table::new().width())
                    .flatten()
                    .map(|w| usize::from(w).clamp(40, 1000))
            })
            .unwrap_or(DEFAULT_WIDTH);
        Ui {
            color: color_for(terminal),
            width,
            terminal,
            out_color: color_for(out_terminal),
            out_width,
            verbosity,
            stderr_failed: AtomicBool::new(false),
            bar: RefCell::new(None),
            solved: std::cell::Cell::new(0),
        }
    }

    /// Writes to stderr; a failure is remembered (exit 2), never a panic. A progress bar, if
    /// one is shown, is cleared for the text and drawn again below it.
    pub fn stderr(&self, text: &str) {
        match self.bar.borrow().as_ref() {
            Some(bar) => bar.suspend(|| write_stderr(&self.stderr_failed, text)),
            None => write_stderr(&self.stderr_failed, text),
        }
    }

    /// Shows progress: `done` of `total` units of work (solves; fractions of one while it
    /// runs) with `message` (`None`: the last one), as an indicatif bar with the elapsed time and an ETA on stderr.
    /// Nothing when stderr is not a terminal: logs get no `\r` or escape sequences.
    pub fn advance(&self, done: f64, total: usize, message: Option<&str>) {
        if !self.terminal {
            return;
        }
        let len = total as u64 * TICKS;
        let mut slot = self.bar.borrow_mut();
        let bar = slot.get_or_insert_with(|| {
            let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(
                "{spinner} {wide_msg} [{bar:16}] {percent:>3}% {elapsed}, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
            bar.set_style(style);
            bar.set_message(message.unwrap_or_default().to_string());
            bar.enable_steady_tick(Duration::from_millis(200));
            bar
        });
        bar.set_length(len);
        bar.set_position(((done.clamp(0.0, total as f64)) * TICKS as f64) as u64);
        if let Some(m) = message {
            bar.set_message(m.to_string());
        }
    }

    /// Removes the progress bar, if one is shown.
    pub fn done(&self) {
        if let Some(bar) = self.bar.borrow_mut().take() {
            bar.finish_and_clear();
        }
    }

    /// A line on stderr (`wrote FILE`, a note, the summary of a report).
    pub fn note(&self, line: &str) {
        self.stderr(&format!("{line}\n"));
    }

    /// Renders a diagnostic to stderr.
    pub fn report(&self, diagnostic: &dyn Diagnostic) {
        self.stderr(&crate::diag::render(diagnostic, self.color, self.width));
    }

    /// Renders warnings to stderr.
    pub fn warnings(&self, warnings: &[Problem]) {
        for w in warnings {
            self.report(w);
        }
    }

    /// Writes to stdout; a closed pipe (`trackcheck presets | head`) is success.
    pub fn out(&self, text: &[u8]) -> Result<()> {
        let mut stdout = std::io::stdout().lock();
        match stdout.write_all(text).and_then(|()| stdout.flush()) {
            Ok(()) => Ok(()),
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
            Err(e) => Err(Failure::write(format!("cannot write to stdout: {e}"))),
        }
    }

    /// Writes a file and says so on stderr.
    pub fn write_file(&self, path: &Path, contents: impl AsRef<[u8]>) -> Result<()> {
        std::fs::write(path, contents).map_err(|e| {
            Failure::write(format!("cannot write {}: {e}", fmt::escape::path(path)))
        })?;
        self.note(&format!("wrote {}", fmt::escape::path(path)));
        Ok(())
    }

    /// Writes to `output`, or to stdout without one.
    pub fn emit(&self, text: impl AsRef<[u8]>, output: Option<&Path>) -> Result<()> {
        match output {
            Some(path) => self.write_file(path, text),
            None => self.out(text.as_ref()),
        }
    }

    /// How `doc`s in `format` are laid out: to stdout at its width and colour, to a file at 100
    /// columns without colour; the detail by the verbosity (the terminal table is short by
    /// default, document formats complete).
    pub fn style(&self, format: Format, output: Option<&Path>) -> Style {
        let detail = match (self.verbosity, format) {
            (Verbosity::Quiet, _) => Detail::Quiet,
            (Verbosity::Verbose, _) => Detail::Full,
            (Verbosity::Normal, Format::Table) => Detail::Short,
            (Verbosity::Normal, _) => Detail::Full,
        };
        match output {
            Some(_) => Style {
                detail,
                ..Style::default()
            },
            None => Style {
                width: self.out_width,
                color: self.out_color,
                detail,
            },
        }
    }

    /// Writes `doc` in `format` to `output`, or to stdout without one.
    pub fn document(
        &self,
        doc: &dyn crate::report::Document,
        format: Format,
        output: Option<&Path>,
    ) -> Result<()> {
        let bytes = format
            .render_styled(doc, &self.style(format, output))
            .map_err(|e| Failure::write(format!("cannot format the output: {e}")))?;
        self.emit(&bytes, output)
    }

    /// Renders a pipeline event: the estimate as a line, solves as the progress bar (only
    /// when stderr is a terminal).
    fn progress(&self, event: &Event<'_>) {
        if !self.terminal {
            return;
        }
        let what = |solver: Solver| match solver {
            Solver::Periodic => "",
            Solver::TimeDomain => " (time domain)",
        };
        match *event {
            Event::Estimate {
                designs,
                speeds,
                cases,
                solves,
                setups,
            } => self.stderr(&format!(
                "load cases: {designs} design{} × {speeds} speed{} × {cases} irregularity \
                 case{} = {solves} solves on {setups} set-ups (a design's irregularity cases at \
                 one speed share one; speeds do not: the frequency grid is the multiples of \
                 c/L)\n",
                plural(designs),
                plural(speeds),
                plural(cases)
            )),
            Event::Solving {
                step,
                steps,
                design,
                solver,
            } => {
                if step == 0 {
                    // A run's first solve (solves are reported started in step order).
                    self.solved.set(0);
                }
                // The bar shows the solves ended; the text the one starting.
                self.advance(
                    self.solved.get() as f64,
                    steps,
                    Some(&format!(
                        "solving {}/{steps}: {design}{}",
                        step + 1,
                        what(solver)
                    )),
                )
            }
            Event::Advanced {
                step,
                steps,
                design,
                solver,
                fraction,
            } => self.advance(
                step as f64 + fraction,
                steps,
                Some(&format!(
                    "solving {}/{steps}: {design}{}",
                    step + 1,
                    what(solver)
                )),
            ),
            Event::Solved { steps, .. } => {
                let solved = self.solved.get() + 1;
                self.solved.set(solved);
                if solved >= steps {
                    self.done();
                } else {
                    self.advance(solved as f64, steps, None);
                }
            }
        }
    }

    /// Calls `f` with run options whose progress is rendered here, and, when the environment
    /// sets `TRACKCHECK_TIMING`, the solver's phase timings as `[timing]` lines on stderr
    /// (terminal or not: they are asked for).
    pub fn with_run_options<T>(&self, f: impl FnOnce(&RunOptions<'_>) -> T) -> T {
        self.with_limits(None, f)
    }

    /// [`Ui::with_run_options`] with a memory limit (`None`: the default).
    pub fn with_limits<T>(
        &self,
        max_memory: Option<u64>,
        f: impl FnOnce(&RunOptions<'_>) -> T,
    ) -> T {
        self.with_run_limits(max_memory, None, f)
    }

    /// [`Ui::with_limits`] with a limit on the solves of the run too (`--max-solves`).
    pub fn with_run_limits<T>(
        &self,
        max_memory: Option<u64>,
        max_solves: Option<u64>,
        f: impl FnOnce(&RunOptions<'_>) -> T,
    ) -> T {
        let progress = |e: &Event<'_>| self.progress(e);
        let failed = &self.stderr_failed;
        let timing = move |e: &SolveEvent<'_>| write_stderr(failed, &timing_line(e));
        f(&RunOptions {
            progress: Some(&progress),
            threads: None,
            max_memory,
            max_solves,
            solver_events: std::env::var_os("TRACKCHECK_TIMING")
                .is_some()
                .then_some(&timing as &(dyn Fn(&SolveEvent<'_>) + Sync)),
        })
    }

    /// The one reporter: renders a command's failure and returns the process exit code (0
    /// pass, 1 fail, 2 input or tool error, also when stderr could not be written).
    pub fn exit(&self, result: Result<ExitStatus>) -> ExitCode {
        self.done();
        let status = match result {
            Ok(status) => status,
            Err(failure) => {
                for d in &failure.diagnostics {
                    self.report(d.as_ref());
                }
                if let Some(note) = &failure.note {
                    self.note(note);
                }
                ExitStatus::Error
            }
        };
        if self.stderr_failed.load(Ordering::Relaxed) {
            return ExitCode::from(ExitStatus::Error.code());
        }
        ExitCode::from(status.code())
    }
}

/// Writes to stderr, setting `failed` instead of panicking when it cannot.
fn write_stderr(failed: &AtomicBool, text: &str) {
    let mut e = std::io::stderr().lock();
    if e.write_all(text.as_bytes())
        .and_then(|()| e.flush())
        .is_err()
    {
        failed.store(true, Ordering::Relaxed);
    }
}

/// One `[timing]` line of a solver phase (`TRACKCHECK_TIMING`), times since the solve started.
fn timing_line(e: &SolveEvent<'_>) -> String {
    let at = |s: f64| fmt::time(s);
    match *e {
        SolveEvent::Setup {
            design,
            points,
            elapsed,
        } => format!(
            "[timing] {design}: set-up of {points} points {}\n",
            at(elapsed)
        ),
        SolveEvent::Preconditioner { design, elapsed } => {
            format!("[timing] {design}: preconditioner at {}\n", at(elapsed))
        }
        SolveEvent::WheelSolve {
            design,
            first,
            iterations,
            elapsed,
        } => match iterations {
            [one] => format!(
                "[timing] {design}: wheel solve {one} iterations, at {}\n",
                at(elapsed)
            ),
            many => format!(
                "[timing] {design}: wheel solve of cases {first}–{}, {}–{} iterations, at {}\n",
                first + many.len() - 1,
                many.iter().min().unwrap_or(&0),
                many.iter().max().unwrap_or(&0),
                at(elapsed)
            ),
        },
        SolveEvent::Passage {
            design,
            first,
            cases,
            elapsed,
        } => match cases {
            1 => format!("[timing] {design}: passage done at {}\n", at(elapsed)),
            n => format!(
                "[timing] {design}: passage of cases {first}–{} done at {}\n",
                first + n - 1,
                at(elapsed)
            ),
        },
    }
}

/// `"s"` unless `n` is 1.
fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
