//! Benchmark: 20 realisations of a spectrum on one design at one speed, solved together
//! (`solve_realisations`: one set-up, lockstep wheel solves and passages), against one
//! deterministic solve of the same design, with the phases of the solve from the progress
//! events. Prints wall times, the ratio, and the peak resident memory.
//!
//! Then the same 20 realisations at the loosest admissible tolerance, a relative residual of
//! 0.01 (the design's default is 1e-7): each case takes one search direction and the check
//! that gives its responses, so every case still pays one response pass and its passage, but
//! almost no wheel-force iteration. That run is the floor of any method that solves each
//! realisation exactly and forms its passage: no wheel solver can bring the ratio below it.
//!
//! ```text
//! cargo bench --bench cases            # BENCH_DESIGN=rpfs, BENCH_REALISATIONS=20 to change
//! ```
mod common;
use common::peak_rss_mb;

use std::path::Path;
use std::sync::Mutex;
use std::time::Instant;

use trackcheck::solve::{SolveEvent, SolveOptions};

fn main() {
    let name = std::env::var("BENCH_DESIGN").unwrap_or_else(|_| "dbb".into());
    let n: usize = std::env::var("BENCH_REALISATIONS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20);
    let text = format!(
        "extends: {name}\nirregularity:\n  spectrum:\n    name: german-low\n    band: {{from: 1 m, to: 30 m}}\n    realisations: {n}\n    seed: 1\n"
    );
    let random = trackcheck::input::load_design_str(&format!("{name}-german-low.yaml"), &text)
        .expect("spectrum design loads")
        .design;
    let loose = trackcheck::input::load_design_str(
        &format!("{name}-german-low-loose.yaml"),
        &format!("{text}solver:\n  tolerance: 0.01\n"),
    )
    .expect("spectrum design at tolerance 0.01 loads")
    .design;
    let sine = trackcheck::input::load_design(Path::new(&format!("presets/{name}.yaml")))
        .expect("preset loads")
        .design;
    println!("threads: {}", rayon::current_num_threads());
    let events = Mutex::new(Vec::new());
    let record = |e: &SolveEvent| {
        let line = match e {
            SolveEvent::Setup { elapsed, .. } => format!("set-up {elapsed:.3} s"),
            SolveEvent::Preconditioner { elapsed, .. } => {
                format!("preconditioner at {elapsed:.3} s")
            }
            SolveEvent::WheelSolve {
                first,
                iterations,
                elapsed,
                ..
            } => format!(
                "wheel solve of cases {first}+ ({iterations:?} iterations) at {elapsed:.3} s"
            ),
            SolveEvent::Passage { first, elapsed, .. } => {
                format!("passage of cases {first}+ at {elapsed:.3} s")
            }
        };
        events.lock().expect("not poisoned").push(line);
    };
    let options = SolveOptions {
        progress: Some(&record),
        ..SolveOptions::default()
    };
    let t = Instant::now();
    trackcheck::solve::solve_with(&sine, &options).expect("solves");
    let one = t.elapsed().as_secs_f64();
    println!("{name}, the paper's sine: one solve {one:.3} s");
    for e in events.lock().expect("not poisoned").drain(..) {
        println!("  {e}");
    }
    let t = Instant::now();
    let sols = trackcheck::solve::solve_realisations(&random, &options).expect("solves");
    let many = t.elapsed().as_secs_f64();
    println!(
        "{name}, german-low 1–30 m: {} realisations {many:.3} s = {:.2} × one solve",
        sols.len(),
        many / one
    );
    for e in events.lock().expect("not poisoned").drain(..) {
        println!("  {e}");
    }
    let t = Instant::now();
    let floor = trackcheck::solve::solve_realisations(&loose, &options).expect("solves");
    let least = t.elapsed().as_secs_f64();
    println!(
        "{name}, the same at tolerance 0.01 (the floor: one direction and the check a case): {} realisations {least:.3} s = {:.2} × one solve",
        floor.len(),
        least / one
    );
    for e in events.lock().expect("not poisoned").drain(..) {
        println!("  {e}");
    }
    if let Some(mb) = peak_rss_mb() {
        println!("peak resident memory: {mb:.0} MB");
    }
}
