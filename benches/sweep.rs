//! Benchmark: `trackcheck sweep` of the three presets (full 16-wheel train, default accuracy)
//! from 40 to 160 km/h in steps of 10 km/h, 39 solves one after another. Prints the wall time
//! per design and the total.
//!
//! ```text
//! cargo bench --bench sweep            # SWEEP_SPEEDS=40:160:40 for a shorter run
//! ```
use std::time::Instant;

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
}
