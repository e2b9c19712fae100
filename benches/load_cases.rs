//! Benchmark: the README example under a load-case file, run as the real command,
//!
//! ```text
//! trackcheck compare presets/dbb.yaml presets/rpfs.yaml presets/ssfs.yaml \
//!     --cases examples/cases/metro-120.yaml
//! ```
//!
//! (3 designs × 14 speeds × the file's irregularity cases). Prints the wall time, the number
//! of solves, the peak resident memory of the command (its `VmHWM`, polled every 100 ms) and
//! the exit code; with `BENCH_PRINT=1` also the report the command printed.
//!
//! ```text
//! cargo bench --bench load_cases        # BENCH_CASES=FILE for another load-case file
//! ```
//! (The realisation cost of one design at one speed is `cargo bench --bench cases`.)
mod common;

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn main() {
    let cases =
        std::env::var("BENCH_CASES").unwrap_or_else(|_| "examples/cases/metro-120.yaml".into());
    let designs = ["presets/dbb.yaml", "presets/rpfs.yaml", "presets/ssfs.yaml"];
    let loaded: Vec<_> = designs
        .iter()
        .map(|p| {
            trackcheck::input::load_design(std::path::Path::new(p))
                .expect("preset loads")
                .design
        })
        .collect();
    let file = trackcheck::input::cases::load_cases(std::path::Path::new(&cases), &loaded)
        .expect("the load-case file loads")
        .cases;
    println!("trackcheck compare {} --cases {cases}", designs.join(" "));
    println!(
        "{} designs × {} speeds × {} irregularity cases = {} solves",
        designs.len(),
        file.speeds.len(),
        file.irregularities.len(),
        designs.len() * file.count()
    );
    let clock = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_trackcheck"))
        .arg("compare")
        .args(designs)
        .args(["--cases", &cases])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("trackcheck runs");
    let pid = child.id();
    let mut out = child.stdout.take().expect("piped");
    let reader = std::thread::spawn(move || {
        let mut s = String::new();
        out.read_to_string(&mut s).expect("utf-8 report");
        s
    });
    let mut peak: f64 = 0.0;
    let status = loop {
        if let Some(mb) = common::vm_hwm_mb(&pid.to_string()) {
            peak = peak.max(mb);
        }
        if let Some(status) = child.try_wait().expect("waits") {
            break status;
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let wall = clock.elapsed().as_secs_f64();
    let report = reader.join().expect("reader");
    println!(
        "threads: {}",
        std::thread::available_parallelism().map_or(1, |n| n.get())
    );
    println!("wall time: {wall:.1} s");
    println!("peak resident memory: {peak:.0} MB");
    println!("exit code: {:?}", status.code());
    if std::env::var("BENCH_PRINT").is_ok_and(|v| v == "1") {
        println!("\n{report}");
    }
}
