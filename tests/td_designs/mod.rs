//! The paper's designs (reference-cases.md §1–2) built in code, for tests that must not depend
//! on the input layer.
#![allow(dead_code)]

use trackcheck::model::*;

/// Wheels of the presets' 4-car type-A metro train: `22.8·i + {0, 2.5, 15.7, 18.2}` m behind
/// the leading wheel.
pub fn metro_train_offsets() -> Vec<f64> {
    let mut v = Vec::new();
    for i in 0..4 {
        for o in [0.0, 2.5, 15.7, 18.2] {
            v.push(-(22.8 * i as f64 + o));
        }
    }
    v
}

fn train(offsets: &[f64], load: f64) -> Train {
    Train {
        name: None,
        wheels: offsets
            .iter()
            .map(|&offset| Wheel { offset, load })
            .collect(),
        wheel_mass: 1350.0,
        contact_stiffness: 2.8e9,
        speed: 120.0 / 3.6,
    }
}

fn paper_girder() -> Girder {
    Girder {
        beam: Beam {
            bending_stiffness: 1.533e11,
            mass_per_length: 2.0163e4,
            loss_factor: 0.05,
        },
        bearing: Bearing {
            stiffness: 1.0e13,
            loss_factor: 0.01,
            offset: 0.65,
        },
    }
}

fn paper_irregularity() -> Irregularity {
    Irregularity {
        harmonics: vec![Harmonic {
            order: 63,
            amplitude: 50e-6,
            phase: 0.0,
        }],
    }
}

fn base(
    name: &str,
    kind: TrackKind,
    rail: Beam,
    fastener: Fastener,
    slab: Option<Slab>,
    support: Option<SlabSupport>,
    offsets: &[f64],
) -> Design {
    Design {
        name: name.into(),
        description: None,
        kind,
        span: 34.8,
        rail,
        fastener,
        slab,
        support,
        girder: Some(paper_girder()),
        train: train(offsets, 200e3),
        irregularity: paper_irregularity(),
        damping: Damping::Viscous(ViscousReferences::default()),
        observe: Observe::default(),
        solver: SolverSettings::default(),
    }
}

/// Double-block ballastless track (slab merged into the girder).
pub fn dbb(offsets: &[f64]) -> Design {
    base(
        "dbb",
        TrackKind::DirectFixation,
        Beam {
            bending_stiffness: 1.3247e7,
            mass_per_length: 120.0,
            loss_factor: 0.001,
        },
        Fastener {
            stiffness: 9.0e7,
            loss_factor: 0.2,
            spacing: 0.58,
            per_slab: 60,
            type_name: "WJ-7B".into(),
            clip_force_per_seat: Some(18e3),
        },
        Some(Slab {
            beam: Beam {
                bending_stiffness: 2.34e8,
                mass_per_length: 2323.2,
                loss_factor: 0.05,
            },
            length: 5.8,
            count: 6,
        }),
        None,
        offsets,
    )
}

/// Rubber-pad floating slab track.
pub fn rpfs(offsets: &[f64]) -> Design {
    base(
        "rpfs",
        TrackKind::FloatingSlab,
        Beam {
            bending_stiffness: 1.3247e7,
            mass_per_length: 120.0,
            loss_factor: 0.001,
        },
        Fastener {
            stiffness: 9.0e7,
            loss_factor: 0.2,
            spacing: 0.58,
            per_slab: 10,
            type_name: "WJ-7B".into(),
            clip_force_per_seat: Some(18e3),
        },
        Some(Slab {
            beam: Beam {
                bending_stiffness: 2.34e8,
                mass_per_length: 2323.2,
                loss_factor: 0.05,
            },
            length: 5.8,
            count: 6,
        }),
        Some(SlabSupport {
            stiffness: 1.74e8,
            loss_factor: 0.25,
            spacing: 1.45,
            per_slab: 4,
        }),
        offsets,
    )
}

/// Steel-spring floating slab track (slab length 34.8/7, reference-cases.md §2.3).
pub fn ssfs(offsets: &[f64]) -> Design {
    let ls = 34.8 / 7.0;
    base(
        "ssfs",
        TrackKind::FloatingSlab,
        Beam {
            bending_stiffness: 1.3453e7,
            mass_per_length: 121.28,
            loss_factor: 0.001,
        },
        Fastener {
            stiffness: 8.7e7,
            loss_factor: 0.2,
            spacing: ls / 8.0,
            per_slab: 8,
            type_name: "DTV-I2".into(),
            clip_force_per_seat: Some(16.5e3),
        },
        Some(Slab {
            beam: Beam {
                bending_stiffness: 2.39e8,
                mass_per_length: 3085.3,
                loss_factor: 0.05,
            },
            length: ls,
            count: 7,
        }),
        Some(SlabSupport {
            stiffness: 3.0e7,
            loss_factor: 0.25,
            spacing: ls / 4.0,
            per_slab: 4,
        }),
        offsets,
    )
}

/// Sheng et al.'s ballasted verification track (reference-cases.md §1, Table 1).
pub fn sheng() -> Design {
    Design {
        name: "sheng".into(),
        description: None,
        kind: TrackKind::Sleeper,
        span: 0.6,
        rail: Beam {
            bending_stiffness: 6.42e6,
            mass_per_length: 120.73,
            loss_factor: 0.01,
        },
        fastener: Fastener {
            stiffness: 3.5e8,
            loss_factor: 0.25,
            spacing: 0.6,
            per_slab: 1,
            type_name: "pad".into(),
            clip_force_per_seat: None,
        },
        slab: Some(Slab {
            beam: Beam {
                bending_stiffness: 1e9,
                mass_per_length: 648.0,
                loss_factor: 0.0,
            },
            length: 0.25,
            count: 1,
        }),
        support: Some(SlabSupport {
            stiffness: 5.0e7,
            loss_factor: 1.0,
            spacing: 0.6,
            per_slab: 1,
        }),
        girder: None,
        train: Train {
            name: None,
            wheels: vec![Wheel {
                offset: 0.0,
                load: 100e3,
            }],
            wheel_mass: 1350.0,
            contact_stiffness: 1.4e9,
            speed: 40.0,
        },
        irregularity: Irregularity::default(),
        damping: Damping::Viscous(ViscousReferences::default()),
        observe: Observe::default(),
        solver: SolverSettings::default(),
    }
}
