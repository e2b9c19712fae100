//! Prints the table of docs/reproduction.md: the paper's §6 results beside trackcheck's for the
//! three presets, with relative differences.
//!
//! ```text
//! cargo run --release --example reproduce
//! ```
use std::path::Path;

use trackcheck::model::Design;
use trackcheck::solve::Solution;

/// A registered metric (the value `trackcheck check` reports) in the table's unit: its SI value
/// times `scale`.
fn metric(id: &'static str, scale: f64) -> impl Fn(&Design, &Solution) -> f64 {
    let m = trackcheck::metrics::find(id).expect("registered metric");
    move |d, s| m.measure(d, s).map_or(f64::NAN, |v| v.value) * scale
}

fn lead_force(s: &Solution) -> f64 {
    s.wheels[0].force.max() / 1e3
}
fn lead_rail(s: &Solution) -> f64 {
    s.wheels[0].rail_displacement.max() * 1e3
}
fn p63(s: &Solution) -> f64 {
    s.wheels[0].force_spectrum.values[63] / 1e3
}
fn observed_uplift(s: &Solution) -> f64 {
    (-s.passage.fastener_force.history.min()).max(0.0) / 1e3
}

fn main() -> miette::Result<()> {
    let mut designs = Vec::new();
    let mut sols = Vec::new();
    let mut single = Vec::new();
    for name in ["dbb", "rpfs", "ssfs"] {
        let mut d =
            trackcheck::input::load_design(Path::new(&format!("presets/{name}.yaml")))?.design;
        sols.push(trackcheck::solve::solve(&d)?);
        designs.push(d.clone());
        // The same track under the leading wheel alone: how much the train's other wheels add.
        d.train.wheels.truncate(1);
        single.push(trackcheck::solve::solve(&d)?);
    }
    let row =
        |q: &str, unit: &str, paper: [Option<f64>; 3], f: &dyn Fn(&Design, &Solution) -> f64| {
            let mut line = format!("| {q} ({unit}) |");
            for ((d, s), p) in designs.iter().zip(&sols).zip(paper) {
                let v = f(d, s);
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
        &|_, s| lead_force(s),
    );
    row(
        "spectrum at c/λ = 60.34 Hz, first wheel",
        "kN",
        [Some(25.06), Some(7.56), Some(11.81)],
        &|_, s| p63(s),
    );
    let single_p63 = |_: &Design, s: &Solution| {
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
        &|_, s| lead_rail(s),
    );
    row(
        "max bearing reaction",
        "kN",
        [Some(920.0), Some(803.0), Some(761.0)],
        &metric("bearing.reaction.max", 1e-3),
    );
    row(
        "fastener uplift at the observed fastener (two-rail)",
        "kN",
        [None, None, Some(15.7)],
        &|_, s| observed_uplift(s),
    );
    row(
        "max fastener uplift, all fasteners (two-rail)",
        "kN",
        [None, None, Some(15.7)],
        &metric("fastener.uplift.max-two-rail", 1e-3),
    );
    row(
        "max rail displacement, any wheel",
        "mm",
        [None, None, None],
        &metric("rail.displacement.max", 1e3),
    );
    row(
        "max track deflection (rail − girder), any wheel",
        "mm",
        [None, None, None],
        &metric("track.deflection.max", 1e3),
    );
    row(
        "max girder mid-span displacement",
        "mm",
        [None, None, None],
        &metric("girder.displacement.max", 1e3),
    );
    row(
        "max girder mid-span acceleration",
        "m/s²",
        [None, None, None],
        &metric("girder.acceleration.max", 1.0),
    );
    let bearing = metric("bearing.reaction.max", 1.0);
    let b = |i: usize| bearing(&designs[i], &sols[i]);
    println!();
    println!(
        "Bearing-reaction reduction against DBB: RPFS {:.1} % (paper ≈ 13 %), SSFS {:.1} % (paper ≈ 16 %).",
        100.0 * (1.0 - b(1) / b(0)),
        100.0 * (1.0 - b(2) / b(0))
    );
    Ok(())
}
