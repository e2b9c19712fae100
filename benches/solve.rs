//! Benchmark: the three presets with the full 16-wheel train at default accuracy, solved one
//! after another as `trackcheck compare` does. Prints wall time per design, the total, and the
//! peak resident memory of the process.
//!
//! ```text
//! cargo bench --bench solve
//! ```
use std::path::Path;
use std::time::Instant;

fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

fn main() {
    let names = ["dbb", "rpfs", "ssfs"];
    let designs: Vec<_> = names
        .iter()
        .map(|n| {
            trackcheck::input::load_design(Path::new(&format!("presets/{n}.yaml")))
                .expect("preset loads")
                .design
        })
        .collect();
    let repeats: usize = std::env::var("BENCH_REPEATS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3);
    println!("threads: {}", rayon::current_num_threads());
    let mut best_total = f64::INFINITY;
    for run in 0..repeats {
        let start = Instant::now();
        for d in &designs {
            let t = Instant::now();
            let s = trackcheck::solve::solve(d).expect("solves");
            println!(
                "run {run}: {:<5} {:>7.3} s  ({} frequency points, {} harmonics, {} iterations)",
                d.name,
                t.elapsed().as_secs_f64(),
                s.info.frequency_points,
                s.info.harmonics,
                s.info.iterations
            );
        }
        let total = start.elapsed().as_secs_f64();
        best_total = best_total.min(total);
        println!("run {run}: all three {total:.3} s");
    }
    println!(
        "best of {repeats}: {best_total:.3} s wall for dbb + rpfs + ssfs (16 wheels, default accuracy)"
    );
    if let Some(mb) = peak_rss_mb() {
        println!("peak resident memory: {mb:.0} MB");
    }
}
