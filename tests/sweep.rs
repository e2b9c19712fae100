//! Speed sweeps and `tune` against independent single solves.

use std::path::Path;

use trackcheck::metrics;
use trackcheck::rules::spec;
use trackcheck::sweep::{self, tune};

fn load(path: &str) -> trackcheck::model::Design {
    trackcheck::input::load_design(Path::new(path))
        .expect("design loads")
        .design
}

/// The wheel/rail force maximum of a sweep at each speed is the maximum of a single-speed
/// solve of the same design with that speed written into it (Sheng's ballasted track: one
/// wheel on rigid ground, cheap). The sweep changes nothing but the speed, and the force
/// grows with speed over this range (irregularity excitation at c/λ), as it must.
#[test]
fn sweep_wheel_force_equals_single_speed_solves() {
    let design = load("presets/sheng2007-ballasted.yaml");
    let speeds = sweep::parse_speeds("72,108,144").unwrap();
    let rules = spec::default_rules();
    let sw = sweep::sweep(
        std::slice::from_ref(&design),
        &speeds,
        &rules,
        &mut |_, _| {},
    )
    .unwrap();
    assert_eq!(sw.points.len(), 3);
    let force = metrics::find("wheel.force.max").unwrap();
    let mi = sw
        .metric_ids
        .iter()
        .position(|id| *id == "wheel.force.max")
        .unwrap();
    for (p, &v) in sw.points.iter().zip(&speeds) {
        assert_eq!(p.speed, v, "points in input order");
        let mut single = design.clone();
        single.train.speed = v;
        let s = trackcheck::solve::solve(&single).unwrap();
        let expected = force.measure(&single, &s).unwrap().value;
        let got = p.metrics_si[mi].unwrap();
        assert!(
            (got - expected).abs() <= 1e-9 * expected,
            "{} km/h: {got} vs {expected}",
            v * 3.6
        );
        // Static wheel load 100 kN: the dynamic maximum exceeds it.
        assert!(got > 100e3);
    }
}

/// `tune` of the SSFS support stiffness against the 4 mm rail-displacement rule: softer
/// supports deflect the rail more, so the rule passes above a stiffness bound. Solves just
/// inside and just outside the reported lower bound (±1 % beyond its bracket) agree with it:
/// the rail displacement is at most 4 mm inside and above it outside.
///
/// To keep CI time low the design is the SSFS preset with one 100 kN wheel instead of the
/// 16-wheel train, a 4-span ring and a 100 Hz solver limit
/// (tests/fixtures/sweep/ssfs-one-wheel.yaml): the bound moves with the load, but the test is
/// about the search, which is the same for any design. The README benchmark uses the full
/// preset.
#[test]
fn tune_support_stiffness_bound_agrees_with_solves() {
    let design = load("tests/fixtures/sweep/ssfs-one-wheel.yaml");
    let text = std::fs::read_to_string("tests/fixtures/sweep/rail-displacement-4mm.yaml").unwrap();
    let rules = spec::load(&[("rail-displacement-4mm.yaml".into(), text)]).unwrap();
    let limit = match rules.rules[0].limit {
        trackcheck::rules::Limit::Absolute { value } => value,
        _ => unreachable!("the fixture's limit is absolute"),
    };
    assert_eq!(limit, 4e-3);
    let (param, lo, hi) = tune::parse_vary("slab-support.stiffness=2e6:3e7").unwrap();
    let settings = tune::Settings {
        samples: 3,
        tolerance: 0.05,
        refine: false,
    };
    let t = tune::tune(&design, param, lo, hi, &rules, None, settings, &mut |_| {}).unwrap();
    let (lower, upper) = t.range.expect("the stiff end passes");
    assert!(!t.non_monotonic);
    assert_eq!(upper.passing, 3e7);
    assert_eq!(upper.failing, None);
    let fail = lower.failing.expect("the soft end fails");
    assert!(
        fail < lower.passing && lower.passing - fail <= 0.05 * lower.passing,
        "{lower:?}"
    );
    assert_eq!(lower.limited_by, vec!["rail-displacement".to_string()]);

    let disp = metrics::find(rules.rules[0].metric).unwrap();
    let at = |k: f64| {
        let mut d = design.clone();
        d.support.as_mut().unwrap().stiffness = k;
        let s = trackcheck::solve::solve(&d).unwrap();
        disp.measure(&d, &s).unwrap().value
    };
    let inside = at(lower.passing * 1.01);
    let outside = at(fail * 0.99);
    assert!(inside <= limit, "inside the bound: {inside} m");
    assert!(outside > limit, "outside the bound: {outside} m");
}
