//! Prints the table of docs/reproduction.md: the paper's §6 results beside trackcheck's for the
//! three presets, with relative differences.
//!
//! ```text
//! cargo run --release --example reproduce
//! ```
use std::path::Path;

use trackcheck::solve::Solution;

fn lead_force(s: &Solution) -> f64 {
    s.wheels[0].force.max() / 1e3
}
fn lead_rail(s: &Solution) -> f64 {
    s.wheels[0].rail_displacement.max() * 1e3
}
fn p63(s: &Solution) -> f64 {
    s.wheels[0].force_spectrum.values[63] / 1e3
}
fn bearing(s: &Solution) -> f64 {
    let p = &s.passage;
    p.bearing_left
        .as_ref()
        .map_or(0.0, |b| b.history.max())
        .max(p.bearing_right.as_ref().map_or(0.0, |b| b.history.max()))
        / 1e3
}
fn uplift(s: &Solution) -> f64 {
    s.passage
        .fastener_envelopes
        .iter()
        .map(|e| e.max_uplift)
        .fold(0.0, f64::max)
        / 1e3
}
fn observed_uplift(s: &Solution) -> f64 {
    (-s.passage.fastener_force.history.min()).max(0.0) / 1e3
}
fn any_rail(s: &Solution) -> f64 {
    s.wheels
        .iter()
        .map(|w| w.rail_displacement.max())
        .fold(0.0, f64::max)
        * 1e3
}
fn track(s: &Solution) -> f64 {
    s.wheels
        .iter()
        .map(|w| w.track_deflection().max())
        .fold(0.0, f64::max)
        * 1e3
}
fn girder_disp(s: &Solution) -> f64 {
    s.passage
        .girder_displacement
        .as_ref()
        .map_or(0.0, |g| g.history.max())
        * 1e3
}
fn girder_acc(s: &Solution) -> f64 {
    s.passage
        .girder_acceleration
        .as_ref()
        .map_or(0.0, |g| g.history.max_abs())
}

fn main() -> miette::Result<()> {
    let mut sols = Vec::new();
    let mut single = Vec::new();
    for name in ["dbb", "rpfs", "ssfs"] {
        let mut d =
            trackcheck::input::load_design(Path::new(&format!("presets/{name}.yaml")))?.design;
        sols.push(trackcheck::solve::solve(&d)?);
        // The same track under the leading wheel alone: how much the train's other wheels add.
        d.train.wheels.truncate(1);
        single.push(trackcheck::solve::solve(&d)?);
    }
    let row = |q: &str, unit: &str, paper: [Option<f64>; 3], f: &dyn Fn(&Solution) -> f64| {
        let mut line = format!("| {q} ({unit}) |");
        for (s, p) in sols.iter().zip(paper) {
            let v = f(s);
            match p {
                Some(p) => {
                    line.push_str(&format!(" {p} | {v:.2} | {:+.1} % |", 100.0 * (v - p) / p))
                }
                None => line.push_str(&format!(" — | {v:.2} | |")),
            }
        }
        println!("{line}");
    };
    println!("| quantity | DBB paper | DBB | Δ | RPFS paper | RPFS | Δ | SSFS paper | SSFS | Δ |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    row(
        "max wheel/rail force, first wheel",
        "kN",
        [Some(260.2), Some(222.0), Some(227.8)],
        &lead_force,
    );
    row(
        "spectrum at c/λ = 60.34 Hz, first wheel",
        "kN",
        [Some(25.06), Some(7.56), Some(11.81)],
        &p63,
    );
    let single_p63 = |s: &Solution| {
        let i = sols
            .iter()
            .position(|x| std::ptr::eq(x, s))
            .expect("one of the solutions");
        p63(&single[i])
    };
    row(
        "spectrum at c/λ, leading wheel alone",
        "kN",
        [Some(25.06), Some(7.56), Some(11.81)],
        &single_p63,
    );
    row(
        "max rail displacement, first wheel",
        "mm",
        [Some(3.43), Some(3.58), Some(5.8)],
        &lead_rail,
    );
    row(
        "max bearing reaction",
        "kN",
        [Some(920.0), Some(803.0), Some(761.0)],
        &bearing,
    );
    row(
        "fastener uplift at the observed fastener (two-rail)",
        "kN",
        [None, None, Some(15.7)],
        &observed_uplift,
    );
    row(
        "max fastener uplift, all fasteners (two-rail)",
        "kN",
        [None, None, Some(15.7)],
        &uplift,
    );
    row(
        "max rail displacement, any wheel",
        "mm",
        [None, None, None],
        &any_rail,
    );
    row(
        "max track deflection (rail − girder), any wheel",
        "mm",
        [None, None, None],
        &track,
    );
    row(
        "max girder mid-span displacement",
        "mm",
        [None, None, None],
        &girder_disp,
    );
    row(
        "max girder mid-span acceleration",
        "m/s²",
        [None, None, None],
        &girder_acc,
    );
    let b0 = bearing(&sols[0]);
    println!();
    println!(
        "Bearing-reaction reduction against DBB: RPFS {:.1} % (paper ≈ 13 %), SSFS {:.1} % (paper ≈ 16 %).",
        100.0 * (1.0 - bearing(&sols[1]) / b0),
        100.0 * (1.0 - bearing(&sols[2]) / b0)
    );
    Ok(())
}
