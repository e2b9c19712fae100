//! The wheel side of the wheel-force equations (method.md §4): the compliance between the
//! wheels at every harmonic, and, for a sprung train, the car responses that follow from the
//! solved forces.
//!
//! Unsprung, the compliance of harmonic `k` is diagonal, `g_k + 1/k_H` with
//! `g_k = −1/(m_w k²Ω₀²)`. Sprung, each car contributes its 4×4 receptance `H(kΩ₀)` between its
//! four wheels ([`crate::vehicle`]) in place of `g_k`, so the compliance is block diagonal over
//! the cars (cars are coupled only through the track). All cars are identical, so one 4×4 block
//! per harmonic serves all of them.

use num_complex::Complex64 as c64;

use super::SolveError;
use super::solution::{CarPointResult, CarResult, Series, Spectrum};
use crate::model::{Design, GRAVITY};
use crate::vehicle::{
    CAR_BOUNCE, CAR_PITCH, CarModel, CarPoint, CarReceptance, WHEELS, bogie_bounce,
};

const ZERO: c64 = c64::new(0.0, 0.0);

/// The compliance of the wheel side at every harmonic `k = 1..=K`.
pub(crate) struct WheelCompliance {
    /// `1/k_H`.
    contact: f64,
    /// Unsprung: `m_w`.
    wheel_mass: f64,
    /// `Ω₀`.
    omega0: f64,
    /// Sprung: the car model and its receptance at each harmonic (`cars[k − 1]`).
    car: Option<(CarModel, Vec<CarReceptance>)>,
}

impl WheelCompliance {
    /// The wheel side of `design` for `K = k_max` harmonics of `Ω₀`.
    ///
    /// # Errors
    /// [`SolveError::NotCarPattern`] if a sprung train's wheels are not four per car;
    /// [`SolveError::Singular`] if a car's condensed system is singular at a harmonic.
    pub(crate) fn new(design: &Design, omega0: f64, k_max: usize) -> Result<Self, SolveError> {
        let car = match &design.train.vehicle {
            None => None,
            Some(v) => {
                let n = design.train.wheels.len();
                if n == 0 || !n.is_multiple_of(WHEELS) {
                    return Err(SolveError::NotCarPattern { wheels: n });
                }
                let model = CarModel::new(v);
                let recs = (1..=k_max)
                    .map(|k| {
                        let w = k as f64 * omega0;
                        model.receptance(w).ok_or_else(|| {
                            SolveError::singular(
                                "vehicle",
                                w / (2.0 * std::f64::consts::PI),
                                design,
                            )
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Some((model, recs))
            }
        };
        Ok(WheelCompliance {
            contact: 1.0 / design.train.contact_stiffness,
            wheel_mass: design.train.wheel_mass,
            omega0,
            car,
        })
    }

    /// `g_k + 1/k_H` of an unsprung wheel.
    fn unsprung(&self, k: usize) -> f64 {
        let g_k = -1.0 / (self.wheel_mass * (k as f64 * self.omega0).powi(2));
        g_k + self.contact
    }

    /// The compliance between wheels `j` and `l` at harmonic `k ≥ 1`; `None` where it is zero
    /// (different cars, or `j ≠ l` unsprung).
    pub(crate) fn get(&self, k: usize, j: usize, l: usize) -> Option<c64> {
        match &self.car {
            None => (j == l).then(|| c64::new(self.unsprung(k), 0.0)),
            Some((_, recs)) => {
                if j / WHEELS != l / WHEELS {
                    return None;
                }
                let h = recs[k - 1].wheels[j % WHEELS][l % WHEELS];
                Some(if j == l { h + self.contact } else { h })
            }
        }
    }

    /// `C·x` for the positive harmonics `x` (layout `x[j·K + k − 1]`, `J` wheels).
    pub(crate) fn apply(&self, x: &[c64], wheels: usize, k_max: usize) -> Vec<c64> {
        let mut out = vec![ZERO; wheels * k_max];
        match &self.car {
            None => {
                for j in 0..wheels {
                    for k in 1..=k_max {
                        let at = j * k_max + k - 1;
                        out[at] = self.unsprung(k) * x[at];
                    }
                }
            }
            Some((_, recs)) => {
                for j in 0..wheels {
                    let car = j / WHEELS * WHEELS;
                    for k in 1..=k_max {
                        let h = &recs[k - 1].wheels[j % WHEELS];
                        let at = j * k_max + k - 1;
                        let mut v = self.contact * x[at];
                        for (ll, hv) in h.iter().enumerate() {
                            v += hv * x[(car + ll) * k_max + k - 1];
                        }
                        out[at] = v;
                    }
                }
            }
        }
        out
    }

    /// The car results of a sprung train from the wheel forces `p` (layout `p[j·slots + K + k]`,
    /// `k = −K..=K`), over one span period sampled at `m` points; empty when unsprung.
    pub(crate) fn car_results(
        &self,
        design: &Design,
        p: &[c64],
        slots: usize,
        k_max: usize,
        m: usize,
        history: &dyn Fn(&[c64], usize) -> Vec<f64>,
    ) -> Vec<CarResult> {
        let (Some((model, recs)), Some(v)) = (&self.car, &design.train.vehicle) else {
            return Vec::new();
        };
        let period = 2.0 * std::f64::consts::PI / self.omega0;
        let f0 = 1.0 / period;
        let series = |values: Vec<f64>| Series {
            start: 0.0,
            step: period / m as f64,
            values,
        };
        let static_forces = [
            GRAVITY * v.car_body.mass / 2.0,
            GRAVITY * v.car_body.mass / 2.0,
        ]
        .into_iter()
        .chain(std::iter::repeat_n(
            GRAVITY * (v.car_body.mass / 4.0 + v.bogie.mass / 2.0),
            WHEELS,
        ))
        .collect::<Vec<_>>();
        let cars = design.train.wheels.len() / WHEELS;
        (0..cars)
            .map(|c| {
                // Downward forces on the car's wheels, harmonic k: −P_{j,k}.
                let f = |k: usize, l: usize| -p[(c * WHEELS + l) * slots + k_max + k];
                let dof = |k: usize, r: usize| -> c64 {
                    (0..WHEELS)
                        .map(|l| recs[k - 1].internal[r][l] * f(k, l))
                        .sum()
                };
                let accel = |k: usize, q: c64| -> c64 {
                    let w = k as f64 * self.omega0;
                    -w * w * q
                };
                let body = CarPoint::ALL
                    .iter()
                    .map(|&pt| {
                        let x = model.point_position(pt);
                        let mut h = vec![ZERO; k_max + 1];
                        for (k, hk) in h.iter_mut().enumerate().skip(1) {
                            *hk = accel(k, dof(k, CAR_BOUNCE) + x * dof(k, CAR_PITCH));
                        }
                        CarPointResult {
                            point: pt.as_str(),
                            position: x,
                            spectrum: Spectrum {
                                first_hz: 0.0,
                                step_hz: f0,
                                values: h.iter().map(|v| v.norm()).collect(),
                            },
                            acceleration: series(history(&h, m)),
                            harmonics: h,
                        }
                    })
                    .collect();
                let bogie_acceleration = (0..2)
                    .map(|b| {
                        let mut h = vec![ZERO; k_max + 1];
                        for (k, hk) in h.iter_mut().enumerate().skip(1) {
                            *hk = accel(k, dof(k, bogie_bounce(b)));
                        }
                        series(history(&h, m))
                    })
                    .collect();
                let mut elements: Vec<Vec<c64>> = static_forces
                    .iter()
                    .map(|&s| {
                        let mut h = vec![ZERO; k_max + 1];
                        h[0] = c64::new(s, 0.0);
                        h
                    })
                    .collect();
                for k in 1..=k_max {
                    let forces = model.element_forces(&recs[k - 1]);
                    for (e, per_wheel) in forces.iter().enumerate() {
                        elements[e][k] = (0..WHEELS).map(|l| per_wheel[l] * f(k, l)).sum();
                    }
                }
                let mut elements = elements.into_iter().map(|h| series(history(&h, m)));
                let secondary_force = elements.by_ref().take(2).collect();
                let primary_force = elements.collect();
                CarResult {
                    index: c,
                    centre_offset: design.train.wheels[c * WHEELS].offset
                        - 0.5 * (v.bogie_spacing + v.wheelbase),
                    body,
                    bogie_acceleration,
                    secondary_force,
                    primary_force,
                }
            })
            .collect()
    }
}
