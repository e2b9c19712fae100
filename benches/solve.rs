//! Benchmark: the three presets with the full 16-wheel train at default accuracy, run through
//! the pipeline `trackcheck compare` runs (two solved side by side when their memories fit,
//! method.md §7, then the built-in rules and the report). Prints each solve's own wall time
//! (overlapping for two side by side), the total, and the peak resident memory of the process.
//!
//! ```text
//! cargo bench --bench solve
//! BENCH_TRAIN=sprung cargo bench --bench solve   # the same with the sprung train preset
//! ```
mod common;
use common::peak_rss_mb;

use std::cell::RefCell;
use std::time::Instant;

use trackcheck::pipeline::{self, Event, Plan, RunOptions};

fn main() {
    let sprung = std::env::var("BENCH_TRAIN").is_ok_and(|v| v == "sprung");
    let paths: Vec<String> = ["dbb", "rpfs", "ssfs"]
        .iter()
        .map(|n| {
            if !sprung {
                return format!("presets/{n}.yaml");
            }
            // The preset with `metro-a-4car-sprung` in place of its unsprung train.
            let path = std::env::temp_dir().join(format!("trackcheck-bench-{n}-sprung.yaml"));
            std::fs::write(
                &path,
                format!("name: {n}\nextends: {n}\ntrain:\n  preset: metro-a-4car-sprung\n"),
            )
            .expect("temporary design file");
            path.display().to_string()
        })
        .collect();
    println!(
        "train: {}",
        if sprung {
            "metro-a-4car-sprung"
        } else {
            "presets' (unsprung)"
        }
    );
    let loaded = pipeline::load_designs(&paths).expect("presets load");
    let plan = Plan::compare(loaded.designs, pipeline::load_rules(&[]).unwrap(), 0);
    let repeats: usize = std::env::var("BENCH_REPEATS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    println!("threads: {}", rayon::current_num_threads());
    let mut best_total = f64::INFINITY;
    for run in 0..repeats {
        let times = RefCell::new(vec![0.0; plan.designs.len()]);
        let record = |e: &Event<'_>| {
            if let Event::Solved { step, seconds, .. } = e {
                times.borrow_mut()[*step] = *seconds;
            }
        };
        let options = RunOptions {
            progress: Some(&record),
            threads: None,
            ..RunOptions::default()
        };
        let start = Instant::now();
        let outcome = pipeline::run(&plan, &options).expect("solves");
        let total = start.elapsed().as_secs_f64();
        for ((d, s), t) in outcome
            .designs
            .iter()
            .zip(&outcome.solutions)
            .zip(times.take())
        {
            println!(
                "run {run}: {:<5} {t:>7.3} s  ({} frequency points, {} harmonics, {} iterations)",
                d.name, s.info.frequency_points, s.info.harmonics, s.info.iterations
            );
        }
        best_total = best_total.min(total);
        println!("run {run}: all three {total:.3} s (solves, rules and report)");
    }
    println!(
        "best of {repeats}: {best_total:.3} s wall for dbb + rpfs + ssfs (16 wheels, default accuracy)"
    );
    if let Some(mb) = peak_rss_mb() {
        println!("peak resident memory: {mb:.0} MB");
    }
}
