//! Development probe: runs the time-domain solver on the paper's designs and prints maxima.
#[path = "../tests/td_designs/mod.rs"]
mod common;
use std::time::Instant;
use trackcheck::timedomain::{TimeDomainSettings, solve};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(String::as_str).unwrap_or("dbb");
    let full = args.get(2).map(|s| s == "train").unwrap_or(false);
    let mut s = TimeDomainSettings::default();
    if let Some(v) = args.get(3) {
        s.rail_elements_per_bay = Some(v.parse().unwrap());
    }
    if let Some(v) = args.get(4) {
        s.steps_per_cycle = v.parse().unwrap();
    }
    if let Some(v) = args.get(5) {
        s.max_element_length = v.parse().unwrap();
    }
    let offs = if full {
        common::metro_train_offsets()
    } else {
        vec![0.0]
    };
    let d = match which {
        "dbb" => common::dbb(&offs),
        "rpfs" => common::rpfs(&offs),
        "ssfs" => common::ssfs(&offs),
        _ => common::sheng(),
    };
    let t = Instant::now();
    let (sol, info) = solve(&d, &s).unwrap();
    let el = t.elapsed().as_secs_f64();
    println!("{:?}", info);
    println!("time {el:.2} s, residual {:.2e}", sol.info.residual);
    for w in sol.wheels.iter().take(3) {
        println!(
            "wheel {:.1}: Pmax {:.3} kN Pmin {:.3} kN wmax {:.4} mm P0 {:.3} kN",
            w.offset,
            w.force.max() / 1e3,
            w.force.min() / 1e3,
            w.rail_displacement.max() * 1e3,
            w.force_harmonics[0].re / 1e3
        );
    }
    let p = &sol.passage;
    let cmax = p
        .fastener_envelopes
        .iter()
        .map(|e| e.max_compression)
        .fold(0.0, f64::max);
    let umax = p
        .fastener_envelopes
        .iter()
        .map(|e| e.max_uplift)
        .fold(0.0, f64::max);
    println!(
        "fastener comp {:.3} kN uplift {:.3} kN; observed {:.3}/{:.3}",
        cmax / 1e3,
        umax / 1e3,
        p.fastener_force.history.max() / 1e3,
        -p.fastener_force.history.min() / 1e3
    );
    if let Some(g) = &p.girder_displacement {
        println!("girder w {:.4} mm", g.history.max_abs() * 1e3);
    }
    if let Some(g) = &p.girder_acceleration {
        println!("girder a {:.4} m/s2", g.history.max_abs());
    }
    if let Some(g) = &p.bearing_left {
        println!(
            "bearing L {:.2} / {:.2} kN",
            g.history.max() / 1e3,
            g.history.min() / 1e3
        );
    }
    if let Some(g) = &p.bearing_right {
        println!(
            "bearing R {:.2} / {:.2} kN",
            g.history.max() / 1e3,
            g.history.min() / 1e3
        );
    }
    if let Some(e) = p.slab_displacement_envelope {
        println!("slab env {:.4} mm", e * 1e3);
    }
}
