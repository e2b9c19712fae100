//! Benchmark: issue 17's single-solve targets, each solved in a child process of its own so that
//! its peak resident memory is its own: the lightly damped viscous DBB (every reference frequency
//! at `c/λ`, so the girder's first mode rings for 199 s) and the DBB preset at 20 km/h. Prints
//! wall time, peak resident memory, the grid's points and its ring sizes.
//!
//! ```text
//! cargo bench --bench targets
//! ```
mod common;
use common::peak_rss_mb;

use std::time::Instant;

const CASES: [(&str, &str); 2] = [
    (
        "lightly damped viscous DBB",
        "extends: dbb\nname: dbb-viscous\ndamping:\n  model: viscous\n  reference-frequencies: \
         {rail: 60.34 Hz, fastener: 60.34 Hz, slab: 60.34 Hz, support: 60.34 Hz, girder: 60.34 Hz, \
         bearing: 60.34 Hz}\n",
    ),
    (
        "DBB at 20 km/h",
        "extends: dbb\nname: dbb-20kmh\ntrain:\n  speed: 20 km/h\n",
    ),
];

fn main() {
    if let Ok(i) = std::env::var("TRACKCHECK_BENCH_CHILD") {
        let (what, src) = CASES[i.parse::<usize>().expect("case index")];
        let design = trackcheck::input::load_design_str("bench.yaml", src)
            .expect("the bench design loads")
            .design;
        let t = Instant::now();
        let s = trackcheck::solve::solve(&design).expect("solves");
        println!(
            "{what}: {:.2} s wall, peak {:.0} MB; {} frequency points, {} iterations; ring {}",
            t.elapsed().as_secs_f64(),
            peak_rss_mb().unwrap_or(f64::NAN),
            s.info.frequency_points,
            s.info.iterations,
            s.info.ring_reason
        );
        return;
    }
    let exe = std::env::current_exe().expect("the bench binary");
    println!("threads: {}", rayon::current_num_threads());
    for i in 0..CASES.len() {
        let out = std::process::Command::new(&exe)
            .env("TRACKCHECK_BENCH_CHILD", i.to_string())
            .output()
            .expect("the child runs");
        print!("{}", String::from_utf8_lossy(&out.stdout));
        eprint!("{}", String::from_utf8_lossy(&out.stderr));
    }
}
