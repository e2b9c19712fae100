//! `trackcheck solve`: the summary of one solve (every metric's maximum and the solver settings
//! it used) as a [`Document`], and the histories and spectra of `--out DIR` as CSV tables.

use std::io;

use serde::Serialize;

use super::Value;
use super::emit::{Document, Records, write_tagged_json};

/// The `schema` tag of `trackcheck solve --format json` (`schemas/solve.schema.json`).
pub const SCHEMA: &str = "trackcheck-solve/1";
use super::layout::{Grid, Section};
use crate::fmt;
use crate::metrics::METRICS;
use crate::model::Design;
use crate::solve::{Series, Solution, SolveInfo, Spectrum, WheelResult};

/// One metric of the summary.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct SummaryRow {
    /// Metric id.
    pub id: &'static str,
    /// Title.
    pub title: &'static str,
    /// SI unit of `value`.
    pub unit: &'static str,
    /// The value in SI, six significant figures (`None`: not available for this design).
    pub value: Option<f64>,
    /// Where it occurs, in words.
    pub at: Option<String>,
    /// Where it occurs, as data (`{item: wheel, index: 16, x: 0.32, t: 0.519}`, SI).
    pub location: Option<super::Place>,
    /// Why there is no value.
    pub unavailable: Option<&'static str>,
    /// The value in the report unit with its symbol (`3.58 mm`), or `n/a`.
    #[serde(skip)]
    pub text: String,
}

/// The summary of one solve.
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct SolveSummary {
    /// Design name.
    pub design: String,
    /// Train speed (`{value: 33.3333, unit: "m/s", text: "120 km/h"}`).
    pub speed: super::Value,
    /// Cell length (m).
    pub span: super::Value,
    /// The solver's settings (JSON: [`SolverView`], its quantities in SI).
    #[serde(serialize_with = "solver_json")]
    #[schemars(with = "SolverView")]
    pub solver: SolveInfo,
    /// Every registered metric, registry order.
    pub metrics: Vec<SummaryRow>,
    /// Track kind.
    #[serde(skip)]
    pub track: &'static str,
    /// For a random irregularity (a spectrum's realisations or a profile's cell windows): what
    /// was solved, `realisation 1 of 20 of german-low, 1–30 m, seed 1`. `solve` and `verify`
    /// solve the first realisation; `check` and `compare` judge every one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub realisation: Option<String>,
}

/// `realisation 1 of 20 of german-low, 1–30 m, seed 1` for a design with a random
/// irregularity, of which a single solve solves the first; `None` for a deterministic one.
/// The one wording of the `Irregularity` field of `solve` and of `verify`
/// ([`super::verify::Verification`]).
pub fn first_realisation(design: &Design) -> Option<String> {
    design.realisations.as_ref().map(|r| {
        format!(
            "realisation 1 of {} of {} (check and compare judge every realisation)",
            r.cases.len(),
            r.origin
        )
    })
}

/// The periodic solver's settings as JSON ([`SolveInfo`] with its quantities as [`Value`]s in
/// SI; counts stay plain integers).
#[derive(Debug, Clone, Serialize, schemars::JsonSchema)]
pub struct SolverView {
    /// Ring size `n_B` (spans).
    pub ring_spans: usize,
    /// Why that ring size.
    pub ring_reason: String,
    /// Highest harmonic index `K`.
    pub harmonics: usize,
    /// Span passing frequency `f₀ = c/L` (Hz).
    pub span_frequency: Value,
    /// Wavenumber cut-off `β_max` (rad/m).
    pub wavenumber_cutoff: Value,
    /// Number of ω grid points evaluated (ω > 0 half).
    pub frequency_points: usize,
    /// Iterations of the wheel-force solve.
    pub iterations: usize,
    /// Final relative residual of the wheel-force solve (unit `1`).
    pub residual: Value,
    /// Damping model name.
    pub damping: String,
}

impl SolverView {
    /// The view of `i`.
    pub fn of(i: &SolveInfo) -> SolverView {
        SolverView {
            ring_spans: i.ring_spans,
            ring_reason: i.ring_reason.clone(),
            harmonics: i.harmonics,
            span_frequency: Value::frequency(i.span_frequency),
            wavenumber_cutoff: Value::with(
                i.wavenumber_cutoff,
                "rad/m",
                i.wavenumber_cutoff,
                "rad/m",
                format!("{} rad/m", fmt::number(i.wavenumber_cutoff)),
            ),
            frequency_points: i.frequency_points,
            iterations: i.iterations,
            residual: Value::with(
                i.residual,
                "1",
                i.residual,
                "",
                fmt::scientific(i.residual, 1),
            ),
            damping: i.damping.clone(),
        }
    }
}

/// Serializes a [`SolveInfo`] as its [`SolverView`].
pub(crate) fn solver_json<S: serde::Serializer>(i: &SolveInfo, s: S) -> Result<S::Ok, S::Error> {
    SolverView::of(i).serialize(s)
}

/// The note under the summary's table.
pub const NOTE_SOLVE: &str = "Fastener forces per rail seat are half the merged two-rail model \
    force. Forces and displacements are train-induced (dead load not included).";

/// Summarises the solution `s` of `design`.
pub fn summary(design: &Design, s: &Solution) -> SolveSummary {
    let metrics = METRICS
        .iter()
        .map(|m| {
            let (value, at, location, unavailable, text) = match m.measure(design, s) {
                Ok(v) => (
                    Some(fmt::round_sig(v.value, 6)),
                    v.at.as_ref().map(|l| l.text()),
                    v.at.as_ref().map(super::Place::of),
                    None,
                    fmt::quantity(m.unit().to_display(v.value), m.unit()),
                ),
                Err(u) => (None, None, None, Some(u.0), "n/a".to_string()),
            };
            SummaryRow {
                id: m.id(),
                title: m.title(),
                unit: m.unit().si_symbol(),
                value,
                at,
                location,
                unavailable,
                text,
            }
        })
        .collect();
    SolveSummary {
        design: design.name.clone(),
        speed: Value::speed(s.speed),
        span: Value::si(s.span, crate::metrics::Unit::Length),
        solver: s.info.clone(),
        metrics,
        track: design.kind.as_str(),
        realisation: first_realisation(design),
    }
}

impl SolveSummary {
    /// The solver's settings in words.
    pub fn solver_text(&self) -> String {
        let i = &self.solver;
        format!(
            "ring of {} spans ({}); {} harmonics to {}; wavenumber cut-off {} rad/m; {} frequency \
             points; {} iterations (residual {}); {} damping.",
            i.ring_spans,
            i.ring_reason,
            i.harmonics,
            fmt::frequency(i.harmonics as f64 * i.span_frequency),
            fmt::number(i.wavenumber_cutoff),
            i.frequency_points,
            i.iterations,
            fmt::scientific(i.residual, 1),
            i.damping
        )
    }
}

impl Document for SolveSummary {
    fn sections(&self) -> Vec<Section> {
        let rows = self
            .metrics
            .iter()
            .map(|r| {
                vec![
                    r.title.to_string(),
                    r.id.to_string(),
                    r.text.clone(),
                    r.at.clone()
                        .or(r.unavailable.map(String::from))
                        .unwrap_or_default(),
                ]
            })
            .collect();
        vec![Section {
            title: format!(
                "trackcheck solve: {} ({}, {})",
                self.design, self.track, self.speed.text
            ),
            level: 1,
            fields: self
                .realisation
                .iter()
                .map(|r| ("Irregularity".to_string(), r.clone()))
                .chain([("Solver".into(), self.solver_text())])
                .collect(),
            grid: Some(Grid {
                header: ["metric", "id", "value", "where"]
                    .map(String::from)
                    .to_vec(),
                rows,
                numeric: vec![false, false, true, false],
            }),
            closing: vec![NOTE_SOLVE.into()],
            ..Section::default()
        }]
    }
    /// One row per metric, SI values.
    fn records(&self) -> Records {
        let mut t = Records::new(["id", "title", "unit", "value", "where"]);
        for r in &self.metrics {
            t.push([
                r.id.to_string(),
                r.title.to_string(),
                r.unit.to_string(),
                r.value.map(fmt::machine).unwrap_or_default(),
                r.at.clone()
                    .or(r.unavailable.map(String::from))
                    .unwrap_or_default(),
            ]);
        }
        t
    }
    fn write_json(&self, out: &mut dyn io::Write) -> io::Result<()> {
        write_tagged_json(SCHEMA, self, out)
    }
}

/// One file of `solve --out DIR` as numbers: the header, then the columns (the abscissa first,
/// then one column per series, all of one length), SI values at full precision. The CSV file is
/// [`ResultTable::records`]; Python's `Solution.series` reads the same columns.
#[derive(Debug, Clone, PartialEq)]
pub struct ResultTable {
    /// The file name (`wheel-force.csv`).
    pub file: &'static str,
    /// Column names with their SI units, the abscissa first (`time (s)`).
    pub header: Vec<String>,
    /// The columns, in header order, each as long as the table has rows.
    pub columns: Vec<Vec<f64>>,
}

impl ResultTable {
    /// The table as CSV records, values as [`fmt::data`].
    pub fn records(&self) -> Records {
        let mut t = Records::new(self.header.iter().cloned());
        let n = self.columns.first().map_or(0, Vec::len);
        for i in 0..n {
            t.push(self.columns.iter().map(|c| fmt::data(c[i])));
        }
        t
    }
}

/// Series sharing one abscissa as columns: the abscissa, then one column per series (as many
/// rows as the shortest series).
fn series_table(file: &'static str, abscissa: &str, columns: &[(String, &Series)]) -> ResultTable {
    let n = columns
        .iter()
        .map(|(_, s)| s.values.len())
        .min()
        .unwrap_or(0);
    let x = match columns.first() {
        Some((_, s)) => (0..n).map(|i| s.abscissa(i)).collect(),
        None => Vec::new(),
    };
    ResultTable {
        file,
        header: std::iter::once(abscissa.to_string())
            .chain(columns.iter().map(|(n, _)| n.clone()))
            .collect(),
        columns: std::iter::once(x)
            .chain(columns.iter().map(|(_, s)| s.values[..n].to_vec()))
            .collect(),
    }
}

fn spectrum_table(file: &'static str, columns: &[(String, &Spectrum)]) -> ResultTable {
    let as_series: Vec<(String, Series)> = columns
        .iter()
        .map(|(n, s)| {
            (
                n.clone(),
                Series {
                    start: s.first_hz,
                    step: s.step_hz,
                    values: s.values.clone(),
                },
            )
        })
        .collect();
    let refs: Vec<(String, &Series)> = as_series.iter().map(|(n, s)| (n.clone(), s)).collect();
    series_table(file, "frequency (Hz)", &refs)
}

/// The files of `trackcheck solve --out DIR`, by file name: time histories and spectra of the
/// wheels and of the passage, and the fastener envelope, one column per series, SI units named
/// in each header.
pub fn result_files(s: &Solution) -> Vec<(&'static str, Records)> {
    result_tables(s)
        .into_iter()
        .map(|t| (t.file, t.records()))
        .collect()
}

/// The tables of [`result_files`] as numbers, in the same order.
pub fn result_tables(s: &Solution) -> Vec<ResultTable> {
    let mut files = wheel_files(s);
    files.extend(passage_files(s));
    files.push(fastener_envelope(s));
    files.extend(car_files(s));
    files
}

/// A sprung train's cars: car-body and bogie accelerations, suspension forces and the car-body
/// acceleration spectra (no files for unsprung wheels).
fn car_files(s: &Solution) -> Vec<ResultTable> {
    if s.cars.is_empty() {
        return Vec::new();
    }
    let mut body = Vec::new();
    let mut spectra = Vec::new();
    let mut bogie = Vec::new();
    let mut forces = Vec::new();
    for c in &s.cars {
        let car = format!("car {}", c.index + 1);
        for p in &c.body {
            body.push((format!("{car} {} (m/s^2)", p.point), &p.acceleration));
            spectra.push((format!("{car} {} |a| (m/s^2)", p.point), &p.spectrum));
        }
        for (b, h) in c.bogie_acceleration.iter().enumerate() {
            let which = if b == 0 { "leading" } else { "trailing" };
            bogie.push((format!("{car} {which} bogie (m/s^2)"), h));
        }
        for (b, h) in c.secondary_force.iter().enumerate() {
            let which = if b == 0 { "leading" } else { "trailing" };
            forces.push((format!("{car} secondary {which} bogie (N)"), h));
        }
        for (w, h) in c.primary_force.iter().enumerate() {
            forces.push((format!("{car} primary wheelset {} (N)", w + 1), h));
        }
    }
    vec![
        series_table("car-body-acceleration.csv", "time (s)", &body),
        spectrum_table("car-body-acceleration-spectrum.csv", &spectra),
        series_table("bogie-acceleration.csv", "time (s)", &bogie),
        series_table("suspension-force.csv", "time (s)", &forces),
    ]
}

/// The wheels' forces, displacements and force spectra.
fn wheel_files(s: &Solution) -> Vec<ResultTable> {
    let mut files = Vec::new();
    let wheel = |j: usize| format!("wheel {} at {}", j + 1, fmt::position(s.wheels[j].offset));
    let cols =
        |f: &dyn Fn(&WheelResult) -> Option<&Series>, unit: &str| -> Vec<(String, &Series)> {
            s.wheels
                .iter()
                .enumerate()
                .filter_map(|(j, w)| f(w).map(|v| (format!("{} ({unit})", wheel(j)), v)))
                .collect()
        };
    files.push(series_table(
        "wheel-force.csv",
        "time (s)",
        &cols(&|w| Some(&w.force), "N"),
    ));
    files.push(series_table(
        "wheel-rail-displacement.csv",
        "time (s)",
        &cols(&|w| Some(&w.rail_displacement), "m"),
    ));
    let g = cols(&|w| w.girder_displacement.as_ref(), "m");
    if !g.is_empty() {
        files.push(series_table(
            "wheel-girder-displacement.csv",
            "time (s)",
            &g,
        ));
    }
    let spectra: Vec<(String, &Spectrum)> = s
        .wheels
        .iter()
        .enumerate()
        .map(|(j, w)| (format!("{} |P| (N)", wheel(j)), &w.force_spectrum))
        .collect();
    files.push(spectrum_table("wheel-force-spectrum.csv", &spectra));
    files
}

/// The passage signals (observed fastener, slab, girder, bearings): histories and spectra.
fn passage_files(s: &Solution) -> [ResultTable; 2] {
    let p = &s.passage;
    let mut signals = vec![(
        format!(
            "fastener {} at {} force (N)",
            p.observed_fastener + 1,
            fmt::position(p.observed_fastener_position)
        ),
        &p.fastener_force,
    )];
    let named = [
        (
            "slab displacement under that fastener (m)",
            &p.slab_displacement,
        ),
        ("girder mid-span displacement (m)", &p.girder_displacement),
        (
            "girder mid-span acceleration (m/s^2)",
            &p.girder_acceleration,
        ),
        ("left bearing reaction (N)", &p.bearing_left),
        ("right bearing reaction (N)", &p.bearing_right),
    ];
    for (name, sig) in named {
        if let Some(sig) = sig {
            signals.push((name.to_string(), sig));
        }
    }
    let hist: Vec<(String, &Series)> = signals
        .iter()
        .map(|(n, s)| (n.clone(), &s.history))
        .collect();
    let spec: Vec<(String, &Spectrum)> = signals
        .iter()
        .map(|(n, s)| (format!("|X| of {}", n.replace(")", "·s)")), &s.spectrum))
        .collect();
    [
        series_table("passage.csv", "time (s)", &hist),
        spectrum_table("passage-spectrum.csv", &spec),
    ]
}

/// The envelope of every fastener of the cell.
fn fastener_envelope(s: &Solution) -> ResultTable {
    let e = &s.passage.fastener_envelopes;
    let column = |f: fn(&crate::solve::FastenerEnvelope) -> f64| e.iter().map(f).collect();
    ResultTable {
        file: "fastener-envelope.csv",
        header: [
            "position (m)",
            "max compression (N)",
            "time of max compression (s)",
            "max uplift (N)",
            "time of max uplift (s)",
        ]
        .map(String::from)
        .to_vec(),
        columns: vec![
            column(|e| e.position),
            column(|e| e.max_compression),
            column(|e| e.time_of_max_compression),
            column(|e| e.max_uplift),
            column(|e| e.time_of_max_uplift),
        ],
    }
}
