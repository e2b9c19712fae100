//! Benchmark: wall-clock times of the periodic solver and the time-domain solver on the shipped
//! presets, each with its default settings (both defaults are converged to 0.5 % on every
//! reported maximum by their own convergence tests, so the times are for the same accuracy),
//! and the largest difference between their judged metrics.
//!
//! Run with `cargo run --release --example bench_solvers [PRESET...]`. The time-domain solver
//! runs on one thread; the periodic solver uses rayon's pool (set `RAYON_NUM_THREADS=1` for a
//! one-thread comparison).

use std::path::Path;
use std::time::Instant;
use trackcheck::timedomain::{self, TimeDomainSettings, compare};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let presets: Vec<String> = if args.is_empty() {
        ["dbb", "rpfs", "ssfs", "sheng2007-ballasted"]
            .iter()
            .map(|p| format!("presets/{p}.yaml"))
            .collect()
    } else {
        args
    };
    println!(
        "threads available: {}",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    println!(
        "{:<28} {:>7} {:>12} {:>14} {:>8} {:>14}",
        "case", "wheels", "periodic s", "time domain s", "ratio", "max diff %"
    );
    for preset in &presets {
        let base = trackcheck::input::load_design(Path::new(preset))
            .expect("design loads")
            .design;
        let n = base.train.wheels.len();
        let cases: Vec<usize> = if n > 1 { vec![1, n] } else { vec![1] };
        for wheels in cases {
            let mut d = base.clone();
            d.train.wheels.truncate(wheels);
            let (d, _) = timedomain::viscous_design(&d);
            let t0 = Instant::now();
            let p = trackcheck::solve::solve(&d).expect("periodic solve");
            let tp = t0.elapsed().as_secs_f64();
            let t1 = Instant::now();
            let (mut t, _) =
                timedomain::solve(&d, &TimeDomainSettings::default()).expect("time-domain solve");
            let tt = t1.elapsed().as_secs_f64();
            let h = &p.passage.fastener_force.history;
            timedomain::pad_passage_spectra(&mut t, h.values.len() as f64 * h.step);
            let worst = compare::compare(&d, &p, &t)
                .iter()
                .filter(|r| r.judgement == compare::Judgement::Gated)
                .filter_map(|r| r.difference)
                .fold(0.0_f64, |m, x| m.max(x.abs()));
            println!(
                "{:<28} {:>7} {:>12.2} {:>14.2} {:>8.2} {:>14.2}",
                d.name,
                wheels,
                tp,
                tt,
                tt / tp,
                worst * 100.0
            );
        }
    }
}
