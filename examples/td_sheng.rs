//! Development probe: the Sheng case's wheel force in both solvers.
use trackcheck::timedomain::{self, TimeDomainSettings};
fn main() {
    let d =
        trackcheck::input::load_design(std::path::Path::new("presets/sheng2007-ballasted.yaml"))
            .unwrap()
            .design;
    let (d, _) = timedomain::viscous_design(&d);
    let p = trackcheck::solve::solve(&d).unwrap();
    for (spc, re) in [(48.0, 4usize), (48.0, 8)] {
        let s = TimeDomainSettings {
            steps_per_cycle: spc,
            rail_elements_per_bay: Some(re),
            ..Default::default()
        };
        let (t, _) = timedomain::solve(&d, &s).unwrap();
        let (a, b) = (&p.wheels[0], &t.wheels[0]);
        println!(
            "spc {spc}: P max {:.2} / {:.2}  min {:.2} / {:.2} N",
            a.force.max(),
            b.force.max(),
            a.force.min(),
            b.force.min()
        );
        for k in 0..a
            .force_spectrum
            .values
            .len()
            .min(b.force_spectrum.values.len())
        {
            println!(
                "  k {k}: {:.3} {:.3}",
                a.force_spectrum.values[k], b.force_spectrum.values[k]
            );
        }
    }
}
