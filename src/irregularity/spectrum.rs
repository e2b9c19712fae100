//! One-sided power spectral densities of the vertical rail profile (longitudinal level).
//!
//! **Units, once and for all.** Every function here takes the angular wavenumber
//! `Ω = 2π/λ` in **rad/m** and returns the **one-sided** PSD `S(Ω)` in **m²/(rad/m)** (that is
//! m³/rad), defined for `Ω > 0` so that the variance of the profile in a wavenumber band is
//! `σ² = ∫ S(Ω) dΩ` over that band. The same spectrum per cyclic wavenumber `n = 1/λ`
//! (cycles/m) is `S_n(n) = 2π·S(2πn)` in m²/(cycle/m) ([`Spectrum::psd_cycles`]); both give
//! the same `σ²`, which the tests check.
//!
//! Shipped spectra (formulas, parameters, sources and how sure we are of them; the same table
//! is in `docs/input-reference.md`):
//!
//! - **US FRA track classes 1–6, vertical profile** (Hamid, Rasmussen, Baluja and Yang,
//!   *Analytical descriptions of track geometry variations*, FRA report, 1983; the fit as
//!   commonly reproduced): `S(Ω) = k·A_v·Ω_c² / (Ω²·(Ω² + Ω_c²))`, `k = 0.25`,
//!   `Ω_c = 0.8245 rad/m`, `A_v` = 1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339 cm²·rad/m for
//!   classes 1 … 6 (class 6 the best track). The class table also lists `Ω_s` (0.6046, 0.9308,
//!   0.8520, 1.1312, 0.8209, 0.4380 rad/m); `Ω_s` enters the cross-level and gauge spectra of
//!   the same report, not the vertical profile, and is not used here. **Confidence: medium.**
//!   The primary report was not read; the formula, `k`, `Ω_c` and every `A_v` agree across
//!   independent reproductions (TTB-2D's "FRA version 2" option citing Berawi's thesis, and an
//!   open bridge–vehicle code with `A_v` in m²·rad/m = 10⁻⁴ × the cm² values, both read with the
//!   search tool). Beware two traps seen there: TTB-2D's "FRAv2" evaluates this rad/m formula at
//!   a wavenumber in cycles/m, and TTB-2D's default "FRA" option is a different fit (Frýba
//!   1996, `A·Ω₂²(n² + Ω₁²)/(n⁴(n² + Ω₂²))` in cycles/m, `A` = 15.53e-8 … 0.98e-8 m³) that is not
//!   the same spectrum (about 14 × lower at λ = 3 m for class 6); it is not shipped. The fit
//!   is used over 1.524–304.8 m (0.5–1000 ft, TTB-2D's minimum and maximum wavelength):
//!   [`FRA_WAVELENGTHS_M`].
//! - **German low- and high-interference spectra** (the DB spectra of ORE/ERRI B176, as given by
//!   Guo, Xia, De Roeck and Liu, *Comput. Struct.* 112–113 (2012) 205–216, and Zhai's
//!   *Vehicle–track coupled dynamics*; these attributions are second-hand, from the code
//!   comments of TTB-2D and the other codes, none of the three was read):
//!   `S(Ω) = A_v·Ω_c² / ((Ω² + Ω_r²)·(Ω² + Ω_c²))`,
//!   `Ω_c = 0.8246 rad/m`, `Ω_r = 0.0206 rad/m`, `A_v = 4.032e-7 m²·rad/m` (low interference)
//!   and `1.080e-6 m²·rad/m` (high interference). **Confidence: medium-high** for the formula and
//!   the numbers: they agree across five independent codes read with the search tool (TTB-2D's
//!   German option converts them to cycles/m consistently: `A_v/2π`, `Ω/2π`, and multiplies
//!   `A_v` by (0.4/0.9843)², whose 0.9843 mm matches the σ of 0.984 mm in 3–25 m computed here). σ in 3–25 m is
//!   0.98 mm (low) and 1.61 mm (high); no source giving the σ of real track was read.
//! - **A user table** of `(Ω, S)` points, interpolated linearly in `log S` against `log Ω`
//!   (a power law between neighbouring points); it is not extrapolated.

use std::f64::consts::PI;

/// `k` of the FRA vertical-profile fit.
pub const FRA_K: f64 = 0.25;
/// `Ω_c` of the FRA fits, rad/m.
pub const FRA_OMEGA_C: f64 = 0.8245;
/// `A_v` of FRA classes 1 … 6, cm²·rad/m (multiply by 1e-4 for m²·rad/m).
pub const FRA_AV_CM2: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
/// `Ω_s` of FRA classes 1 … 6, rad/m (cross-level and gauge spectra; recorded, not used).
pub const FRA_OMEGA_S: [f64; 6] = [0.6046, 0.9308, 0.8520, 1.1312, 0.8209, 0.4380];
/// The wavelengths (m) the FRA fits are used over: 0.5 ft to 1000 ft, 1.524 m to 304.8 m, the
/// minimum and maximum wavelength of both FRA options of TTB-2D (`A04_Options.m`, read with the
/// search tool; the open bridge–vehicle code is reported to use 1.5–300 m, not re-read). The FRA report itself was not
/// read, so this is the fit's range as reproduced, confidence medium. A band reaching outside
/// it is accepted with a warning (`trackcheck::input::implausible`).
pub const FRA_WAVELENGTHS_M: (f64, f64) = (1.524, 304.8);
/// `Ω_c` of the German spectra, rad/m.
pub const GERMAN_OMEGA_C: f64 = 0.8246;
/// `Ω_r` of the German spectra, rad/m.
pub const GERMAN_OMEGA_R: f64 = 0.0206;
/// `A_v` of the German low-interference spectrum, m²·rad/m.
pub const GERMAN_LOW_AV: f64 = 4.032e-7;
/// `A_v` of the German high-interference spectrum, m²·rad/m.
pub const GERMAN_HIGH_AV: f64 = 1.080e-6;

/// The names of the shipped spectra, as written in design files.
pub const NAMES: &[&str] = &[
    "fra-1",
    "fra-2",
    "fra-3",
    "fra-4",
    "fra-5",
    "fra-6",
    "german-low",
    "german-high",
];

/// A one-sided vertical-profile PSD (see the module documentation for units and sources).
#[derive(Debug, Clone, PartialEq)]
pub enum Spectrum {
    /// US FRA track class `class` (1 … 6), vertical profile.
    Fra {
        /// Track class, 1 (worst) … 6 (best).
        class: u8,
    },
    /// German spectrum, low (`high = false`) or high interference.
    German {
        /// High interference.
        high: bool,
    },
    /// A user table, log–log interpolated.
    Table(Table),
}

/// A PSD table: wavenumbers (rad/m, strictly increasing, > 0) and one-sided PSD values
/// (m²/(rad/m), > 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    k: Vec<f64>,
    s: Vec<f64>,
}

/// Why a table is not usable; the index is that of the offending point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TableError {
    /// Fewer than two points.
    TooFew,
    /// A wavenumber that is not finite and positive.
    WavenumberNotPositive(usize),
    /// A PSD value that is not finite and positive.
    PsdNotPositive(usize),
    /// A wavenumber not greater than the one before it.
    NotIncreasing(usize),
}

impl Table {
    /// A table from `(Ω, S)` points in rad/m and m²/(rad/m); every problem of the points, in
    /// order, when it is not usable.
    pub fn new(points: &[(f64, f64)]) -> Result<Table, Vec<TableError>> {
        if points.len() < 2 {
            return Err(vec![TableError::TooFew]);
        }
        let mut errors = Vec::new();
        for (i, &(k, s)) in points.iter().enumerate() {
            if !(k.is_finite() && k > 0.0) {
                errors.push(TableError::WavenumberNotPositive(i));
            } else if i > 0 && k <= points[i - 1].0 {
                errors.push(TableError::NotIncreasing(i));
            }
            if !(s.is_finite() && s > 0.0) {
                errors.push(TableError::PsdNotPositive(i));
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        Ok(Table {
            k: points.iter().map(|p| p.0).collect(),
            s: points.iter().map(|p| p.1).collect(),
        })
    }

    /// The wavenumber range the table covers, rad/m.
    pub fn range(&self) -> (f64, f64) {
        (self.k[0], self.k[self.k.len() - 1])
    }

    /// The segment holding `k` (clamped to the table) and its log–log slope.
    fn segment(&self, k: f64) -> (usize, f64) {
        let n = self.k.len();
        let i = match self.k.partition_point(|&x| x <= k) {
            0 => 0,
            p => (p - 1).min(n - 2),
        };
        let p = (self.s[i + 1] / self.s[i]).ln() / (self.k[i + 1] / self.k[i]).ln();
        (i, p)
    }

    fn psd(&self, k: f64) -> f64 {
        let (i, p) = self.segment(k);
        self.s[i] * (k / self.k[i]).powf(p)
    }

    /// `∫ S dΩ` of the power law of segment `i` between `a` and `b`.
    fn segment_integral(&self, i: usize, a: f64, b: f64) -> f64 {
        let p = (self.s[i + 1] / self.s[i]).ln() / (self.k[i + 1] / self.k[i]).ln();
        let (k0, s0) = (self.k[i], self.s[i]);
        if (p + 1.0).abs() < 1e-12 {
            s0 * k0 * (b / a).ln()
        } else {
            s0 * k0 / (p + 1.0) * ((b / k0).powf(p + 1.0) - (a / k0).powf(p + 1.0))
        }
    }

    fn variance(&self, a: f64, b: f64) -> f64 {
        let mut sum = 0.0;
        for i in 0..self.k.len() - 1 {
            let (lo, hi) = (a.max(self.k[i]), b.min(self.k[i + 1]));
            // The first and last segments also carry the (clamped) extrapolation.
            let lo = if i == 0 { a.min(lo) } else { lo };
            let hi = if i == self.k.len() - 2 { b.max(hi) } else { hi };
            if hi > lo {
                sum += self.segment_integral(i, lo, hi);
            }
        }
        sum
    }
}

impl Spectrum {
    /// The shipped spectrum of this name (see [`NAMES`]).
    pub fn by_name(name: &str) -> Option<Spectrum> {
        match name {
            "german-low" => Some(Spectrum::German { high: false }),
            "german-high" => Some(Spectrum::German { high: true }),
            _ => {
                let class: u8 = name.strip_prefix("fra-")?.parse().ok()?;
                (1..=6).contains(&class).then_some(Spectrum::Fra { class })
            }
        }
    }

    /// The shortest and longest wavelength (m) the spectrum's fit is given for, where the
    /// sources state one: [`FRA_WAVELENGTHS_M`] for the FRA classes; `None` for the German
    /// spectra (no range was read for them) and for a table (which is not extrapolated).
    pub fn fit_wavelengths(&self) -> Option<(f64, f64)> {
        match self {
            Spectrum::Fra { .. } => Some(FRA_WAVELENGTHS_M),
            Spectrum::German { .. } | Spectrum::Table(_) => None,
        }
    }

    /// The name used in design files and reports (`table` for a user table).
    pub fn name(&self) -> String {
        match self {
            Spectrum::Fra { class } => format!("fra-{class}"),
            Spectrum::German { high: false } => "german-low".into(),
            Spectrum::German { high: true } => "german-high".into(),
            Spectrum::Table(_) => "table".into(),
        }
    }

    /// `A_v` of an FRA class in m²·rad/m.
    fn fra_av(class: u8) -> f64 {
        FRA_AV_CM2[usize::from(class) - 1] * 1e-4
    }

    /// One-sided PSD `S(Ω)`, m²/(rad/m), at the angular wavenumber `k = Ω` in rad/m (> 0).
    pub fn psd(&self, k: f64) -> f64 {
        let k2 = k * k;
        match self {
            Spectrum::Fra { class } => {
                let c2 = FRA_OMEGA_C * FRA_OMEGA_C;
                FRA_K * Self::fra_av(*class) * c2 / (k2 * (k2 + c2))
            }
            Spectrum::German { high } => {
                let av = if *high { GERMAN_HIGH_AV } else { GERMAN_LOW_AV };
                let (c2, r2) = (GERMAN_OMEGA_C.powi(2), GERMAN_OMEGA_R.powi(2));
                av * c2 / ((k2 + r2) * (k2 + c2))
            }
            Spectrum::Table(t) => t.psd(k),
        }
    }

    /// The same spectrum per cyclic wavenumber: `S_n(n) = 2π·S(2πn)`, m²/(cycle/m), at `n` in
    /// cycles/m.
    pub fn psd_cycles(&self, n: f64) -> f64 {
        2.0 * PI * self.psd(2.0 * PI * n)
    }

    /// The variance `∫ S(Ω) dΩ` between the angular wavenumbers `a < b` (rad/m), m², in closed
    /// form.
    pub fn variance(&self, a: f64, b: f64) -> f64 {
        match self {
            Spectrum::Fra { class } => {
                // ∫ dΩ/(Ω²(Ω² + c²)) = −(1/c²)(1/Ω + atan(Ω/c)/c).
                let c = FRA_OMEGA_C;
                FRA_K
                    * Self::fra_av(*class)
                    * ((1.0 / a - 1.0 / b) - ((b / c).atan() - (a / c).atan()) / c)
            }
            Spectrum::German { high } => {
                let av = if *high { GERMAN_HIGH_AV } else { GERMAN_LOW_AV };
                let (c, r) = (GERMAN_OMEGA_C, GERMAN_OMEGA_R);
                // c²/((Ω²+r²)(Ω²+c²)) = c²/(c²−r²)·(1/(Ω²+r²) − 1/(Ω²+c²)).
                av * c * c / (c * c - r * r)
                    * (((b / r).atan() - (a / r).atan()) / r
                        - ((b / c).atan() - (a / c).atan()) / c)
            }
            Spectrum::Table(t) => t.variance(a, b),
        }
    }

    /// The standard deviation of the profile between the wavelengths `shortest < longest` (m),
    /// m: `√(∫ S dΩ)` over `2π/longest … 2π/shortest`.
    pub fn band_std(&self, shortest: f64, longest: f64) -> f64 {
        self.variance(2.0 * PI / longest, 2.0 * PI / shortest)
            .sqrt()
    }

    /// The wavenumber range a user table covers (rad/m); `None` for the shipped spectra.
    pub fn table_range(&self) -> Option<(f64, f64)> {
        match self {
            Spectrum::Table(t) => Some(t.range()),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Composite Simpson rule on a log-spaced grid (the spectra span decades).
    fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
        let n = 20_000;
        let (la, lb) = (a.ln(), b.ln());
        let h = (lb - la) / n as f64;
        let g = |u: f64| f(u.exp()) * u.exp();
        let mut s = g(la) + g(lb);
        for i in 1..n {
            s += g(la + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    }

    fn all() -> Vec<Spectrum> {
        let mut v: Vec<Spectrum> = NAMES
            .iter()
            .map(|n| Spectrum::by_name(n).unwrap())
            .collect();
        v.push(Spectrum::Table(
            Table::new(&[(0.1, 1e-4), (1.0, 2e-6), (3.0, 1e-8), (10.0, 1e-10)]).unwrap(),
        ));
        v
    }

    /// The band variance is the same whether the PSD is integrated per rad/m or per cycle/m, and
    /// both equal the closed form: the unit-independent fact that pins the 2π conversions.
    #[test]
    fn band_variance_two_ways() {
        for s in all() {
            let (l1, l2) = (3.0, 25.0); // EN 13848 D1
            let (a, b) = (2.0 * PI / l2, 2.0 * PI / l1);
            let per_rad = integrate(|k| s.psd(k), a, b);
            let per_cycle = integrate(|n| s.psd_cycles(n), 1.0 / l2, 1.0 / l1);
            let closed = s.variance(a, b);
            assert!((per_rad / per_cycle - 1.0).abs() < 1e-9, "{}", s.name());
            assert!((per_rad / closed - 1.0).abs() < 1e-9, "{}", s.name());
        }
    }

    /// Values worked out by hand from the published parameters (not from this code): the
    /// FRA class 6 PSD at λ = 3 m, the German spectra's standard deviations in 3–25 m.
    #[test]
    fn published_parameters() {
        // FRA 6 at Ω = 2π/3: 0.25·3.39e-6·0.8245²/(Ω²(Ω²+0.8245²)) = 2.593e-8 m²/(rad/m).
        let fra6 = Spectrum::by_name("fra-6").unwrap();
        let k = 2.0 * PI / 3.0;
        assert!(
            (fra6.psd(k) / 2.593e-8 - 1.0).abs() < 1e-3,
            "{}",
            fra6.psd(k)
        );
        // German low: σ(3–25 m)² = A_v·c²/(c²−r²)·[(atan(b/r)−atan(a/r))/r − (atan(b/c)−atan(a/c))/c]
        // = 4.032e-7 · 2.4028 m² → σ = 0.984 mm; high: 1.080e-6 · 2.4028 → 1.611 mm.
        let low = Spectrum::by_name("german-low").unwrap().band_std(3.0, 25.0);
        let high = Spectrum::by_name("german-high")
            .unwrap()
            .band_std(3.0, 25.0);
        assert!((low / 0.984e-3 - 1.0).abs() < 2e-3, "{low}");
        assert!((high / 1.611e-3 - 1.0).abs() < 2e-3, "{high}");
        // The classes are ordered: class 1 the roughest.
        let stds: Vec<f64> = (1..=6)
            .map(|c| Spectrum::Fra { class: c }.band_std(3.0, 25.0))
            .collect();
        assert!(stds.windows(2).all(|w| w[0] > w[1]), "{stds:?}");
        // FRA 6 in D1: 0.25·3.39e-6·2.410 m² → σ = 1.43 mm.
        assert!((stds[5] / 1.43e-3 - 1.0).abs() < 5e-3, "{}", stds[5]);
    }

    #[test]
    fn table_interpolates_log_log() {
        let t = Table::new(&[(0.1, 1e-4), (1.0, 1e-6), (10.0, 1e-10)]).unwrap();
        let s = Spectrum::Table(t);
        // Between 0.1 and 1 the slope is −2: S(√0.1) = 1e-4·(√0.1/0.1)^−2 = 1e-5.
        assert!((s.psd(0.1f64.sqrt()) / 1e-5 - 1.0).abs() < 1e-12);
        assert!((s.psd(1.0) / 1e-6 - 1.0).abs() < 1e-12);
        // Slope −1 segment integrates to a logarithm.
        let t = Table::new(&[(1.0, 1.0), (10.0, 0.1)]).unwrap();
        let v = Spectrum::Table(t).variance(1.0, 10.0);
        assert!((v - 10f64.ln()).abs() < 1e-12);
        assert_eq!(Table::new(&[(1.0, 1.0)]), Err(vec![TableError::TooFew]));
        assert_eq!(
            Table::new(&[(1.0, 1.0), (1.0, 2.0)]),
            Err(vec![TableError::NotIncreasing(1)])
        );
        assert_eq!(
            Table::new(&[(1.0, 1.0), (2.0, 0.0)]),
            Err(vec![TableError::PsdNotPositive(1)])
        );
    }

    /// Every bad point is reported, not only the first: a zero PSD, a wavenumber that does not
    /// increase, a repeated wavenumber with a negative PSD, a negative wavenumber.
    #[test]
    fn table_reports_every_point() {
        use TableError::*;
        let e = Table::new(&[
            (0.1, 1e-4),
            (0.5, 0.0),
            (0.3, 1e-6),
            (0.3, -1.0),
            (-1.0, 1.0),
        ]);
        assert_eq!(
            e,
            Err(vec![
                PsdNotPositive(1),
                NotIncreasing(2),
                NotIncreasing(3),
                PsdNotPositive(3),
                WavenumberNotPositive(4)
            ])
        );
    }

    #[test]
    fn names_round_trip() {
        for n in NAMES {
            assert_eq!(Spectrum::by_name(n).unwrap().name(), *n);
        }
        assert!(Spectrum::by_name("fra-7").is_none());
        assert!(Spectrum::by_name("german").is_none());
    }
}
