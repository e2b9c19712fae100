//! End to end on the paper's three tracks (built in code, as the solver tests do): solve,
//! evaluate the shipped rules, build the report. See: issue 4 (acceptance).

mod common;

use rayon::prelude::*;
use trackcheck::report::{self, BuildInput, Format, Kind};
use trackcheck::rules::{eval, spec};

#[test]
fn paper_comparison() {
    let designs = vec![common::dbb(), common::rpfs(), common::ssfs()];
    let t = std::time::Instant::now();
    let solutions: Vec<_> = designs.par_iter().map(|d| trackcheck::solve::solve(d).unwrap()).collect();
    eprintln!("solved in {:?}", t.elapsed());
    let rules = spec::default_rules();
    let cases: Vec<_> = designs.iter().zip(&solutions).map(|(design, solution)| eval::Case { design, solution }).collect();
    let ev = eval::evaluate(&rules, &cases, Some(0), false);
    let r = report::build(BuildInput { kind: Kind::Compare, rules: &rules, designs: &designs, solutions: &solutions, evaluation: &ev });
    let mut out = Vec::new();
    Format::Table.emit(&r, &mut out).unwrap();
    println!("{}", String::from_utf8(out).unwrap());
}
