//! Benchmark: `trackcheck sweep` of the three presets (full 16-wheel train, default accuracy)
//! from 40 to 160 km/h in steps of 10 km/h, 39 solves (two side by side). Prints the wall time
//! per design, the total and the peak resident memory of the sweep; then, for the phase
//! breakdown, each design solved alone at the lowest and the highest speed with the phases of
//! the solve from its progress events (set-up, preconditioner, wheel solve, passage).
//!
//! ```text
//! cargo bench --bench sweep            # SWEEP_SPEEDS=40:160:40 for a shorter run
//! ```
mod common;
use common::peak_rss_mb;

use std::sync::Mutex;
use std::time::Instant;

use trackcheck::solve::{SolveEvent, SolveOptions};

/// The seconds of each phase of one solve, from the elapsed times of its events.
fn phases(design: &trackcheck::model::Design) -> String {
    let marks = Mutex::new(Vec::new());
    let record = |e: &SolveEvent| {
        let mark = match e {
            SolveEvent::Setup { elapsed, .. } => ("set-up", *elapsed, 0),
            SolveEvent::Preconditioner { elapsed, .. } => ("preconditioner", *elapsed, 0),
            SolveEvent::WheelSolve {
                elapsed,
                iterations,
                ..
            } => ("wheel solve", *elapsed, iterations.iter().sum()),
            SolveEvent::Passage { elapsed, .. } => ("passage", *elapsed, 0),
        };
        marks.lock().expect("not poisoned").push(mark);
    };
    let options = SolveOptions {
        progress: Some(&record),
        ..SolveOptions::default()
    };
    let t = Instant::now();
    let s = trackcheck::solve::solve_with(design, &options).expect("solves");
    let total = t.elapsed().as_secs_f64();
    let mut last = 0.0;
    let mut parts = Vec::new();
    for (what, at, iterations) in marks.into_inner().expect("not poisoned") {
        let extra = if iterations > 0 {
            format!(" ({iterations} iterations)")
        } else {
            String::new()
        };
        parts.push(format!("{what} {:.3} s{extra}", at - last));
        last = at;
    }
    format!(
        "{total:.3} s, {} frequency points: {}",
        s.info.frequency_points,
        parts.join(", ")
    )
}

fn main() {
    let paths: Vec<String> = ["dbb", "rpfs", "ssfs"]
        .iter()
        .map(|n| format!("presets/{n}.yaml"))
        .collect();
    let designs = trackcheck::pipeline::load_designs(&paths)
        .expect("presets load")
        .into_designs();
    let spec = std::env::var("SWEEP_SPEEDS").unwrap_or_else(|_| "40:160:10".into());
    let speeds = trackcheck::sweep::parse_speeds(&spec).expect("speed list");
    let rules = trackcheck::pipeline::load_rules(&[]).expect("built-in rules");
    println!(
        "threads: {}, speeds: {spec} km/h ({} per design)",
        rayon::current_num_threads(),
        speeds.len()
    );
    let start = Instant::now();
    let mut failing = 0;
    for d in &designs {
        let t = Instant::now();
        let sw = trackcheck::sweep::sweep(
            std::slice::from_ref(d),
            &speeds,
            &rules,
            trackcheck::solve::default_max_memory(),
            &mut |_, _| {},
        )
        .expect("solves");
        failing += sw.points.iter().filter(|p| !p.failed.is_empty()).count();
        println!(
            "{:<5} {:>8.2} s  ({} speeds)",
            d.name,
            t.elapsed().as_secs_f64(),
            speeds.len()
        );
    }
    println!(
        "total {:.2} s for {} solves; {failing} design-speed points fail a deny rule",
        start.elapsed().as_secs_f64(),
        designs.len() * speeds.len()
    );
    if let Some(mb) = peak_rss_mb() {
        println!("peak resident memory of the sweep: {mb:.0} MB");
    }
    let ends = [speeds[0], speeds[speeds.len() - 1]];
    for d in &designs {
        for v in ends {
            let mut at = d.clone();
            at.train.speed = v;
            println!(
                "{:<5} at {:>3.0} km/h alone: {}",
                d.name,
                v * 3.6,
                phases(&at)
            );
        }
    }
}
