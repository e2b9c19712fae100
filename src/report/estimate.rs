//! `trackcheck solve --dry-run`: the resource estimate of one solve as a [`Document`] (the grid,
//! the peak memory term by term, the work, what drives the cost, and the limit it is checked
//! against).

use std::io;

use serde::Serialize;

use super::emit::{Document, Records, write_tagged_json};

/// The `schema` tag of `--dry-run --format json` (`schemas/estimate.schema.json`).
pub const SCHEMA: &str = "trackcheck-estimate/1";
use super::layout::{Grid, Section};
use crate::fmt;
use crate::fmt::bytes;
use crate::solve::Estimate;

/// A dry run: the estimate of one design and the memory limit.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct DryRun {
    /// The estimate; when it exceeds the limit, its drivers carry the changes that make it fit.
    #[schemars(with = "serde_json::Map<String, serde_json::Value>")]
    pub estimate: Estimate,
    /// Iteration limit of the wheel-force solve (`solver.max-iterations`).
    #[serde(skip)]
    pub max_iterations: usize,
    /// The limit, bytes.
    pub max_memory_bytes: u64,
    /// Whether the estimate is within the limit.
    pub fits: bool,
}

impl DryRun {
    /// The dry run of `estimate` against `max_memory` bytes; `max_iterations` as the design sets
    /// it. A design that does not fit gets, for each driver, the change that makes it fit.
    pub fn new(mut estimate: Estimate, max_iterations: usize, max_memory: u64) -> DryRun {
        let fits = estimate.fits(max_memory);
        if let Err(too_large) = estimate.check(max_memory) {
            estimate.drivers = too_large.drivers;
        }
        DryRun {
            estimate,
            max_iterations,
            max_memory_bytes: max_memory,
            fits,
        }
    }
}

/// A count as a whole number (`4668`), in exponent notation beyond 10¹⁵.
fn count(x: f64) -> String {
    if x.is_finite() && x.abs() < 1e15 {
        format!("{x:.0}")
    } else {
        format!("{x:.2e}")
    }
}

impl Document for DryRun {
    fn sections(&self) -> Vec<Section> {
        let e = &self.estimate;
        let fields = vec![
            (
                "Grid".to_string(),
                format!(
                    "{} frequency points, {} harmonics, ring of {} spans ({}); cell of {} \
                     fasteners, wavenumber band of {} harmonics; {} wheels; {} irregularity \
                     realisation{}; {} threads",
                    count(e.frequency_points),
                    count(e.harmonics),
                    count(e.ring_spans),
                    e.ring_reason,
                    count(e.cell_unknowns),
                    count(e.band),
                    e.wheels,
                    e.realisations,
                    if e.realisations == 1 { "" } else { "s" },
                    e.threads
                ),
            ),
            (
                "Peak memory".to_string(),
                format!(
                    "at most {} (in the {} phase)",
                    bytes(e.peak_bytes),
                    e.peak_phase
                ),
            ),
            (
                "Work".to_string(),
                format!(
                    "{} complex multiply–adds to set up, {} per iteration (at most {} \
                     iterations), {} for the passage",
                    fmt::scientific(e.work.setup, 2),
                    fmt::scientific(e.work.per_iteration, 2),
                    self.max_iterations,
                    fmt::scientific(e.work.passage, 2)
                ),
            ),
            (
                "Limit".to_string(),
                format!(
                    "{} ({})",
                    bytes(self.max_memory_bytes as f64),
                    if self.fits {
                        "fits"
                    } else {
                        "exceeded: the solve would be refused"
                    }
                ),
            ),
        ];
        let rows = e
            .parts
            .iter()
            .map(|p| vec![bytes(p.bytes), p.what.to_string()])
            .collect();
        let mut bullets: Vec<String> = e
            .drivers
            .iter()
            .map(|d| {
                let mut line = format!(
                    "{} (×{} against its reference): {}",
                    d.setting,
                    fmt::number(d.factor),
                    d.why
                );
                if let Some(fix) = &d.fix {
                    line.push_str(&format!("; fits the limit with {fix}"));
                }
                line
            })
            .collect();
        if bullets.is_empty() {
            bullets.push("No setting stands out as a cost factor.".to_string());
        }
        vec![
            Section {
                title: format!(
                    "Resource estimate of {} (dry run, nothing solved)",
                    e.design
                ),
                level: 1,
                fields,
                grid: Some(Grid {
                    header: vec!["memory".into(), "what".into()],
                    rows,
                    numeric: vec![true, false],
                }),
                ..Section::default()
            },
            Section {
                title: "Cost factors".to_string(),
                level: 2,
                bullets,
                ..Section::default()
            },
        ]
    }

    /// One row per quantity of the estimate, SI (bytes, complex multiply–adds).
    fn records(&self) -> Records {
        let e = &self.estimate;
        let mut t = Records::new(["quantity", "value"]);
        for (k, v) in [
            ("frequency_points", e.frequency_points),
            ("harmonics", e.harmonics),
            ("ring_spans", e.ring_spans),
            ("cell_unknowns", e.cell_unknowns),
            ("band", e.band),
            ("wheels", e.wheels as f64),
            ("realisations", e.realisations as f64),
            ("threads", e.threads as f64),
            ("peak_bytes", e.peak_bytes),
            ("max_memory_bytes", self.max_memory_bytes as f64),
            ("work_setup", e.work.setup),
            ("work_per_iteration", e.work.per_iteration),
            ("work_passage", e.work.passage),
            ("work_bound", e.work.bound),
        ] {
            t.push([k.to_string(), fmt::machine(v)]);
        }
        t
    }

    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        write_tagged_json(SCHEMA, self, out)
    }
}
