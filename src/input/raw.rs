//! The design file as written: serde types with spans, every field optional.
//!
//! Every field is `Option` so that a design can `extends:` a preset and set only what it
//! changes, and so that [`crate::yaml::from_tree`] can drop a bad entry and keep reading.
//! Which fields are required is decided in [`super::validate`], which also checks values.
//! Field documentation (meaning, unit, default) lives in `docs/input-reference.md`.

use std::fmt;

use serde::Deserialize;
use serde::de::{self, Deserializer, Visitor};

use crate::units::{Quantity, dim};
use crate::yaml::Spanned;

/// An optional spanned value.
pub type S<T> = Option<Spanned<T>>;
/// An optional spanned quantity of dimension `D`.
pub type Q<D> = Option<Spanned<Quantity<D>>>;

/// A whole number (counts, orders, iteration limits). Integral floats such as `6.0` are
/// accepted; anything else is a type error that says "a whole number".
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Count(pub i64);

impl schemars::JsonSchema for Count {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "count".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({"description": "a whole number", "type": "integer"})
    }
}

impl schemars::JsonSchema for AutoOr {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "auto-or-count".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "`auto` or a whole number",
            "anyOf": [{"const": "auto"}, {"type": "integer"}]
        })
    }
}

impl<'de> Deserialize<'de> for Count {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Count;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a whole number")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Count, E> {
                Ok(Count(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Count, E> {
                i64::try_from(v)
                    .map(Count)
                    .map_err(|_| E::invalid_value(de::Unexpected::Unsigned(v), &self))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Count, E> {
                if v.fract() == 0.0 && v.abs() < 1e15 {
                    Ok(Count(v as i64))
                } else {
                    Err(E::invalid_value(de::Unexpected::Float(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// A seed of random phases: a whole number, 0 … 2⁶⁴ − 1 once validated (held wider so that a
/// negative or too large seed is reported at validation with the range).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seed(pub i128);

impl schemars::JsonSchema for Seed {
    fn inline_schema() -> bool {
        true
    }
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "seed".into()
    }
    fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
        schemars::json_schema!({
            "description": "a whole number from 0 to 18446744073709551615",
            "type": "integer",
            "minimum": 0,
            "maximum": u64::MAX
        })
    }
}

impl<'de> Deserialize<'de> for Seed {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = Seed;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a whole number from 0 to 18446744073709551615")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Seed, E> {
                Ok(Seed(v.into()))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Seed, E> {
                Ok(Seed(v.into()))
            }
            fn visit_i128<E: de::Error>(self, v: i128) -> Result<Seed, E> {
                Ok(Seed(v))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Seed, E> {
                if v.fract() == 0.0 && v.abs() < 1e30 {
                    Ok(Seed(v as i128))
                } else {
                    Err(E::invalid_value(de::Unexpected::Float(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// `ring-spans: auto` or a whole number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AutoOr {
    /// Chosen by the solver.
    Auto,
    /// Given.
    Value(i64),
}

impl<'de> Deserialize<'de> for AutoOr {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl Visitor<'_> for V {
            type Value = AutoOr;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("`auto` or a whole number")
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<AutoOr, E> {
                Ok(AutoOr::Value(v))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<AutoOr, E> {
                Count::deserialize(de::value::U64Deserializer::<E>::new(v))
                    .map(|c| AutoOr::Value(c.0))
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<AutoOr, E> {
                Count::deserialize(de::value::F64Deserializer::<E>::new(v))
                    .map(|c| AutoOr::Value(c.0))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<AutoOr, E> {
                if v == "auto" {
                    Ok(AutoOr::Auto)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// `kind:`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Kind {
    /// Rail fastened to the girder, slab merged into the girder.
    DirectFixation,
    /// Floating slab track.
    FloatingSlab,
    /// Sleepers as short slabs (Sheng et al. 2007).
    Sleeper,
}

/// `ground:`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum Ground {
    /// The girder on its bearings (the default when `girder:` is given).
    Girder,
    /// Rigid ground under the slab supports; the cell is `cell-length` long.
    Rigid,
}

/// `damping.model:`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "kebab-case")]
pub enum DampingModel {
    /// `k(1 + iη sgn ω)`.
    Hysteretic,
    /// `k(1 + iωη/ω_ref)`.
    Viscous,
}

/// The JSON Schema of design files (`schemas/design.schema.json`, `trackcheck schema design`).
pub fn design_schema() -> serde_json::Value {
    crate::yaml::json_schema::<RawDesign>("design.schema.json", "trackcheck design file")
}

/// The JSON Schema of train preset files (`schemas/train.schema.json`, `trackcheck schema
/// train`).
pub fn train_schema() -> serde_json::Value {
    crate::yaml::json_schema::<RawTrainPreset>("train.schema.json", "trackcheck train preset file")
}

/// A design file.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawDesign {
    /// Preset to start from.
    pub extends: S<String>,
    /// Design name.
    pub name: S<String>,
    /// Free text.
    pub description: S<String>,
    /// Track kind.
    pub kind: S<Kind>,
    /// Both rails.
    pub rail: S<RawBeam>,
    /// Rail fasteners.
    pub fastener: S<RawFastener>,
    /// Slabs or sleepers.
    pub slab: S<RawSlab>,
    /// Supports under the slabs.
    pub support: S<RawSupport>,
    /// The girder and its bearings.
    pub girder: S<RawGirder>,
    /// `girder` (default when a girder is given) or `rigid`.
    pub ground: S<Ground>,
    /// Cell length on rigid ground, m.
    pub cell_length: Q<dim::Length>,
    /// The train.
    pub train: S<RawTrain>,
    /// Rail-head irregularity.
    pub irregularity: S<RawIrregularity>,
    /// Damping model.
    pub damping: S<RawDamping>,
    /// What to observe.
    pub observe: S<RawObserve>,
    /// Solver settings.
    pub solver: S<RawSolver>,
}

/// Rail section (both rails merged).
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawBeam {
    /// EI, N·m².
    pub bending_stiffness: Q<dim::BendingStiffness>,
    /// kg/m.
    pub mass: Q<dim::MassPerLength>,
    /// η.
    pub loss_factor: S<f64>,
}

/// Rail fasteners.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawFastener {
    /// Type name.
    #[serde(rename = "type")]
    pub type_name: S<String>,
    /// N/m per pair of rail seats.
    pub stiffness: Q<dim::Stiffness>,
    /// η.
    pub loss_factor: S<f64>,
    /// d_rp, m.
    pub spacing: Q<dim::Length>,
    /// n_rp (per span for direct fixation).
    pub per_slab: S<Count>,
    /// Minimum clip installation force per rail seat, N.
    pub clip_force: Q<dim::Force>,
}

/// Slabs or sleepers.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawSlab {
    /// EI, N·m².
    pub bending_stiffness: Q<dim::BendingStiffness>,
    /// kg/m.
    pub mass: Q<dim::MassPerLength>,
    /// η.
    pub loss_factor: S<f64>,
    /// l_s, m.
    pub length: Q<dim::Length>,
    /// n_s per span.
    pub count: S<Count>,
}

impl RawSlab {
    /// The slab's beam properties.
    pub fn beam(&self) -> RawBeam {
        RawBeam {
            bending_stiffness: self.bending_stiffness,
            mass: self.mass,
            loss_factor: self.loss_factor,
        }
    }
}

/// Supports under each slab.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawSupport {
    /// N/m per support.
    pub stiffness: Q<dim::Stiffness>,
    /// η.
    pub loss_factor: S<f64>,
    /// d_sp, m.
    pub spacing: Q<dim::Length>,
    /// n_sp.
    pub per_slab: S<Count>,
}

/// Girder.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawGirder {
    /// L, m.
    pub span: Q<dim::Length>,
    /// EI, N·m².
    pub bending_stiffness: Q<dim::BendingStiffness>,
    /// kg/m.
    pub mass: Q<dim::MassPerLength>,
    /// η.
    pub loss_factor: S<f64>,
    /// Bearings.
    pub bearing: S<RawBearing>,
}

impl RawGirder {
    /// The girder's beam properties.
    pub fn beam(&self) -> RawBeam {
        RawBeam {
            bending_stiffness: self.bending_stiffness,
            mass: self.mass,
            loss_factor: self.loss_factor,
        }
    }
}

/// Bearings.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawBearing {
    /// N/m each.
    pub stiffness: Q<dim::Stiffness>,
    /// η.
    pub loss_factor: S<f64>,
    /// d_bp, m.
    pub offset: Q<dim::Length>,
}

/// Train.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawTrain {
    /// Train preset name.
    pub preset: S<String>,
    /// Explicit wheels.
    pub wheels: S<Vec<Spanned<RawWheel>>>,
    /// Wheels from a car pattern.
    pub consist: S<RawConsist>,
    /// The sprung car (replaces a train preset's).
    pub vehicle: S<super::vehicle::RawVehicle>,
    /// m_w, kg.
    pub wheel_mass: Q<dim::Mass>,
    /// k_H, N/m.
    pub contact_stiffness: Q<dim::Stiffness>,
    /// c, m/s.
    pub speed: Q<dim::Speed>,
}

/// One wheel.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawWheel {
    /// Offset behind the leading wheel (≤ 0), m.
    pub offset: Q<dim::Length>,
    /// Axle load, N.
    pub load: Q<dim::Force>,
}

/// Identical cars with two two-axle bogies each.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawConsist {
    /// Number of cars.
    pub cars: S<Count>,
    /// Car length (distance between the leading axles of consecutive cars), m.
    pub car_length: Q<dim::Length>,
    /// Bogie centre distance, m.
    pub bogie_spacing: Q<dim::Length>,
    /// Bogie wheelbase, m.
    pub wheelbase: Q<dim::Length>,
    /// Axle load, N.
    pub axle_load: Q<dim::Force>,
}

/// Irregularity.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawIrregularity {
    /// One cosine.
    pub sine: S<RawSine>,
    /// A Fourier series.
    pub harmonics: S<Vec<Spanned<RawHarmonic>>>,
    /// Seeded realisations of a PSD.
    pub spectrum: S<RawSpectrum>,
    /// A measured profile.
    pub profile: S<RawProfile>,
}

/// Realisations of a spectrum.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawSpectrum {
    /// A shipped spectrum (or `table`).
    pub name: S<String>,
    /// A user PSD table (or `name`).
    pub table: S<Vec<Spanned<RawPsdPoint>>>,
    /// The wavelengths to realise.
    pub band: S<RawBand>,
    /// Number of realisations.
    pub realisations: S<Count>,
    /// Seed of the phases.
    pub seed: S<Seed>,
    /// Target standard deviation, m.
    pub std: Q<dim::Length>,
    /// Band of the target standard deviation (default `band`).
    pub std_band: S<RawBand>,
}

/// A wavelength band.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawBand {
    /// Shortest wavelength, m.
    pub from: Q<dim::Length>,
    /// Longest wavelength, m.
    pub to: Q<dim::Length>,
}

/// One point of a PSD table.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawPsdPoint {
    /// Angular wavenumber, rad/m.
    pub wavenumber: Q<dim::Wavenumber>,
    /// One-sided PSD, m²/(rad/m).
    pub psd: Q<dim::LengthPsd>,
}

/// A measured longitudinal-level profile.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawProfile {
    /// CSV file, relative to the design file.
    pub file: S<String>,
    /// Names of the position and level columns.
    pub columns: S<Vec<Spanned<String>>>,
    /// Wavelengths to keep (default: all the samples and the solver support).
    pub band: S<RawBand>,
}

/// A single cosine irregularity.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawSine {
    /// A, m.
    pub amplitude: Q<dim::Length>,
    /// λ, m.
    pub wavelength: Q<dim::Length>,
    /// Phase, rad.
    pub phase: Q<dim::Angle>,
}

/// One harmonic.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawHarmonic {
    /// λ, m (or `order`).
    pub wavelength: Q<dim::Length>,
    /// L/λ (or `wavelength`).
    pub order: S<Count>,
    /// m.
    pub amplitude: Q<dim::Length>,
    /// rad.
    pub phase: Q<dim::Angle>,
}

/// Damping.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawDamping {
    /// Model.
    pub model: S<DampingModel>,
    /// Viscous reference frequencies.
    pub reference_frequencies: S<RawReferences>,
}

/// Viscous reference frequencies, Hz.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawReferences {
    /// Rail.
    pub rail: Q<dim::Frequency>,
    /// Fasteners.
    pub fastener: Q<dim::Frequency>,
    /// Slabs.
    pub slab: Q<dim::Frequency>,
    /// Supports.
    pub support: Q<dim::Frequency>,
    /// Girder.
    pub girder: Q<dim::Frequency>,
    /// Bearings.
    pub bearing: Q<dim::Frequency>,
}

/// Observation settings.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawObserve {
    /// Position of the reported fastener, m.
    pub fastener_position: Q<dim::Length>,
}

/// Solver settings.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawSolver {
    /// n_B or `auto`.
    pub ring_spans: S<AutoOr>,
    /// Hz.
    pub max_frequency: Q<dim::Frequency>,
    /// Fastener-passing harmonics kept whatever the speed.
    pub passing_harmonics: S<Count>,
    /// Multiple of 2π/d_rp, or absent for the automatic factor.
    pub wavenumber_factor: S<f64>,
    /// Element subdivision.
    pub beam_subdivision: S<Count>,
    /// Relative residual.
    pub tolerance: S<f64>,
    /// Iteration limit.
    pub max_iterations: S<Count>,
}

/// A train preset file (`presets/metro-a-4car.yaml`).
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct RawTrainPreset {
    /// The preset's name.
    pub train_preset: S<String>,
    /// Free text.
    pub description: S<String>,
    /// Explicit wheels.
    pub wheels: S<Vec<Spanned<RawWheel>>>,
    /// Wheels from a car pattern.
    pub consist: S<RawConsist>,
    /// The sprung car.
    pub vehicle: S<super::vehicle::RawVehicle>,
}
