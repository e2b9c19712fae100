//! The lower structure of one cell (slabs, slab supports, girder, bearings): its receptance
//! `R(ω)` at the fasteners and the transfer receptances from the fastener forces to the
//! observed points (girder mid-span displacement, bearing reactions).
//!
//! Slabs and the girder are free beams solved by exact dynamic stiffness ([`super::beam`]); they
//! are coupled through the supports by condensation onto the support forces `S`:
//! `(I/k_sp* + H_s,aa + H_g,aa)·S = H_s,af·F`, `R = H_s,ff − H_s,fa·S/F`.

use faer::Mat;
use num_complex::Complex64 as c64;

use super::beam::BeamLine;
use super::damping::{DampingLaw, Part};
use crate::model::{Beam, Design};

/// Girder displacement profile points per span (`x = L·q/(PROFILE−1)`), used to find the girder
/// displacement under each moving wheel.
pub(crate) const PROFILE: usize = 17;
/// Number of observed lower-structure quantities in [`LowerResponse::transfer`]: girder
/// mid-span displacement, left and right bearing reactions, then the girder profile points.
pub(crate) const N_OBS: usize = 3 + PROFILE;

#[derive(Debug, Clone)]
struct SlabPart {
    line: BeamLine,
    beam: Beam,
    /// Nodes of the slab's fasteners (in cell order within the slab).
    fast: Vec<usize>,
    /// Nodes of its supports.
    sup: Vec<usize>,
    count: usize,
    support_k: f64,
    support_eta: f64,
}

#[derive(Debug, Clone)]
struct GirderPart {
    line: BeamLine,
    beam: Beam,
    /// Nodes where the girder is loaded (support points of all slabs, or fasteners), cell order.
    loads: Vec<usize>,
    mid: usize,
    bearings: [usize; 2],
    profile: Vec<usize>,
    bearing_k: f64,
    bearing_eta: f64,
    /// Whether the girder's nodes and loads are their own mirror image about mid-span (every
    /// layout trackcheck builds: see [`GirderPart::mirrored`]); then only the loads left of
    /// mid-span are computed and the others read mirrored.
    mirror: bool,
}

impl GirderPart {
    /// Whether positions `xs` (ascending) are their own mirror image on a span `l`:
    /// `x_k + x_{n−1−k} = l` within 1 µm, the tolerance within which [`BeamLine::new`] takes
    /// two positions for one node. (Slab and support dimensions given to seven decimals, as
    /// SSFS's are, put mirrored supports up to 0.06 µm off each other's image.)
    fn mirrored(xs: &[f64], l: f64) -> bool {
        xs.is_sorted()
            && xs
                .iter()
                .zip(xs.iter().rev())
                .all(|(a, b)| (a + b - l).abs() <= 1e-6)
    }

    /// The observed quantity whose mirror image observed quantity `o` is, with `n_loads`
    /// loads first (a load's image is the load at the mirrored position), then mid-span (its own
    /// image), the two bearings (each other's) and the profile points (`q ↔ PROFILE − 1 − q`).
    fn mirror_obs(o: usize, n_loads: usize) -> usize {
        match o.checked_sub(n_loads) {
            None => n_loads - 1 - o,
            Some(0) => o,
            Some(1) => o + 1,
            Some(2) => o - 1,
            Some(q) => n_loads + 3 + (PROFILE - 1 - (q - 3)),
        }
    }
}

/// The lower structure's geometry, built once per design.
#[derive(Debug, Clone)]
pub(crate) struct LowerStructure {
    n_fast: usize,
    slab: Option<SlabPart>,
    girder: Option<GirderPart>,
    law: DampingLaw,
}

/// `R(ω)` and the transfer receptances at one frequency.
pub(crate) struct LowerResponse {
    /// `N×N` receptance at the fasteners (downward displacement per unit downward force).
    pub(crate) r: Mat<c64>,
    /// `N_OBS×N`, row-major: girder mid-span displacement and bearing reactions per unit fastener
    /// force (empty on rigid ground).
    pub(crate) transfer: Vec<c64>,
}

impl LowerStructure {
    pub(crate) fn new(design: &Design, law: DampingLaw) -> Self {
        let n_fast = design.fasteners_per_cell();
        let d = design.fastener_pitch();
        let sub = design.solver.beam_subdivision;
        let mut support_points: Vec<f64> = Vec::new();
        let slab = if design.has_slab_layer() {
            let s = design.slab.expect("slab layer");
            let sp = design.support.expect("slab layer");
            let n_rp = design.fastener.per_slab;
            let bay = n_rp as f64 * d;
            // Local coordinates from the slab's left end; the slab is centred in its bay.
            let left = 0.5 * (bay - s.length);
            let fast_x: Vec<f64> = (0..n_rp).map(|j| (j as f64 + 0.5) * d - left).collect();
            let sup_x: Vec<f64> = (0..sp.per_slab)
                .map(|j| {
                    0.5 * s.length + (j as f64 - (sp.per_slab as f64 - 1.0) / 2.0) * sp.spacing
                })
                .collect();
            let mut pts = vec![0.0, s.length];
            pts.extend(&fast_x);
            pts.extend(&sup_x);
            let line = BeamLine::new(&pts, sub);
            let fast = fast_x.iter().map(|&x| line.node(x)).collect();
            let sup = sup_x.iter().map(|&x| line.node(x)).collect();
            for k in 0..s.count {
                for &x in &sup_x {
                    support_points.push(k as f64 * bay + left + x);
                }
            }
            Some(SlabPart {
                line,
                beam: s.beam,
                fast,
                sup,
                count: s.count,
                support_k: sp.stiffness,
                support_eta: sp.loss_factor,
            })
        } else {
            None
        };
        let girder = design.effective_girder().map(|g| {
            let l = design.span;
            let load_x: Vec<f64> = if slab.is_some() {
                support_points.clone()
            } else {
                design.fastener_positions()
            };
            let (b0, b1) = (g.bearing.offset, l - g.bearing.offset);
            let profile_x: Vec<f64> = (0..PROFILE)
                .map(|q| l * q as f64 / (PROFILE - 1) as f64)
                .collect();
            let mut pts = vec![0.0, l, 0.5 * l, b0, b1];
            pts.extend(&load_x);
            pts.extend(&profile_x);
            let line = BeamLine::new(&pts, sub);
            let mirror = GirderPart::mirrored(&line.x, l) && GirderPart::mirrored(&load_x, l);
            GirderPart {
                mirror,
                loads: load_x.iter().map(|&x| line.node(x)).collect(),
                mid: line.node(0.5 * l),
                bearings: [line.node(b0), line.node(b1)],
                profile: profile_x.iter().map(|&x| line.node(x)).collect(),
                line,
                beam: g.beam,
                bearing_k: g.bearing.stiffness,
                bearing_eta: g.bearing.loss_factor,
            }
        });
        LowerStructure {
            n_fast,
            slab,
            girder,
            law,
        }
    }

    /// Whether a girder (and so the observed girder and bearing quantities) exists.
    pub(crate) fn has_girder(&self) -> bool {
        self.girder.is_some()
    }

    /// Receptances at angular frequency `omega > 0`; `None` if a beam system is singular.
    pub(crate) fn response(&self, omega: f64) -> Option<LowerResponse> {
        let n = self.n_fast;
        let law = &self.law;
        // Girder receptance at its load points, plus the observed rows.
        let girder = match &self.girder {
            Some(g) => {
                let ei = law.complex(
                    g.beam.bending_stiffness,
                    g.beam.loss_factor,
                    Part::Girder,
                    omega,
                );
                let kb = law.complex(g.bearing_k, g.bearing_eta, Part::Bearing, omega);
                let ground = [(g.bearings[0], kb), (g.bearings[1], kb)];
                let mut obs = g.loads.clone();
                obs.extend([g.mid, g.bearings[0], g.bearings[1]]);
                obs.extend(&g.profile);
                let nl = g.loads.len();
                // On a mirrored girder the load at the mirrored position of load `l` gives the
                // mirrored column: `H(o, l) = H(o', l')`, so the loads left of mid-span suffice.
                let computed = if g.mirror { nl.div_ceil(2) } else { nl };
                let h = g.line.receptance(
                    ei,
                    g.beam.mass_per_length,
                    omega,
                    &ground,
                    &g.loads[..computed],
                    &obs,
                )?;
                let h = if computed == nl {
                    h
                } else {
                    let mut full = vec![c64::new(0.0, 0.0); obs.len() * nl];
                    for (o, row) in full.chunks_exact_mut(nl).enumerate() {
                        let image = GirderPart::mirror_obs(o, nl);
                        for (l, v) in row.iter_mut().enumerate() {
                            *v = if l < computed {
                                h[o * computed + l]
                            } else {
                                h[image * computed + nl - 1 - l]
                            };
                        }
                    }
                    full
                };
                Some((h, kb))
            }
            None => None,
        };
        let mut r = Mat::<c64>::zeros(n, n);
        let mut transfer = Vec::new();
        match &self.slab {
            None => {
                if let Some((h, kb)) = &girder {
                    for i in 0..n {
                        for j in 0..n {
                            r[(i, j)] = h[i * n + j];
                        }
                    }
                    transfer = vec![c64::new(0.0, 0.0); N_OBS * n];
                    for o in 0..N_OBS {
                        let scale = if o == 1 || o == 2 {
                            *kb
                        } else {
                            c64::new(1.0, 0.0)
                        };
                        for j in 0..n {
                            transfer[o * n + j] = scale * h[(n + o) * n + j];
                        }
                    }
                }
            }
            Some(s) => {
                let ei = law.complex(
                    s.beam.bending_stiffness,
                    s.beam.loss_factor,
                    Part::Slab,
                    omega,
                );
                let ks = law.complex(s.support_k, s.support_eta, Part::Support, omega);
                let mut pts = s.fast.clone();
                pts.extend(&s.sup);
                let hs = s
                    .line
                    .receptance(ei, s.beam.mass_per_length, omega, &[], &pts, &pts)?;
                let (nf, na) = (s.fast.len(), s.sup.len());
                let np = nf + na;
                let n_a = na * s.count;
                // M = I/k + blockdiag(H_s,aa) + H_g,aa
                let mut m = Mat::<c64>::zeros(n_a, n_a);
                for b in 0..s.count {
                    for i in 0..na {
                        for j in 0..na {
                            m[(b * na + i, b * na + j)] = hs[(nf + i) * np + nf + j];
                        }
                    }
                }
                for i in 0..n_a {
                    m[(i, i)] += 1.0 / ks;
                }
                if let Some((h, _)) = &girder {
                    for i in 0..n_a {
                        for j in 0..n_a {
                            m[(i, j)] += h[i * n_a + j];
                        }
                    }
                }
                // X = M⁻¹·H_s,af (n_a × N), H_s,af block diagonal.
                let mut haf = Mat::<c64>::zeros(n_a, n);
                for b in 0..s.count {
                    for i in 0..na {
                        for j in 0..nf {
                            haf[(b * na + i, b * nf + j)] = hs[(nf + i) * np + j];
                        }
                    }
                }
                let x = super::dense::Lu::new(m).solve(&haf);
                if !x[(0, 0)].is_finite() {
                    return None;
                }
                // R = blockdiag(H_s,ff) − blockdiag(H_s,fa)·X, one slab's rows at a time.
                let hs_m = faer::MatRef::from_row_major_slice(&hs, np, np);
                for b in 0..s.count {
                    let mut rows = r.as_mut().submatrix_mut(b * nf, 0, nf, n);
                    faer::linalg::matmul::matmul(
                        rows.as_mut(),
                        faer::Accum::Replace,
                        hs_m.submatrix(0, nf, nf, na),
                        x.as_ref().submatrix(b * na, 0, na, n),
                        c64::new(-1.0, 0.0),
                        faer::Par::Seq,
                    );
                    let mut block = rows.submatrix_mut(0, b * nf, nf, nf);
                    for j in 0..nf {
                        for i in 0..nf {
                            block[(i, j)] += hs_m[(i, j)];
                        }
                    }
                }
                if let Some((h, kb)) = &girder {
                    // Transfer = H_g,oa·X with the bearing rows scaled to reactions.
                    transfer = vec![c64::new(0.0, 0.0); N_OBS * n];
                    let h_oa = faer::MatRef::from_row_major_slice(
                        &h[n_a * n_a..(n_a + N_OBS) * n_a],
                        N_OBS,
                        n_a,
                    );
                    let t = faer::MatMut::from_row_major_slice_mut(&mut transfer, N_OBS, n);
                    faer::linalg::matmul::matmul(
                        t,
                        faer::Accum::Replace,
                        h_oa,
                        x.as_ref(),
                        c64::new(1.0, 0.0),
                        faer::Par::Seq,
                    );
                    for v in &mut transfer[n..3 * n] {
                        *v *= kb;
                    }
                }
            }
        }
        Some(LowerResponse { r, transfer })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::*;

    fn floating() -> Design {
        let beam = |ei, m, eta| Beam {
            bending_stiffness: ei,
            mass_per_length: m,
            loss_factor: eta,
        };
        Design {
            name: "t".into(),
            description: None,
            kind: TrackKind::FloatingSlab,
            span: 34.8,
            rail: beam(1.3247e7, 120.0, 0.001),
            fastener: Fastener {
                stiffness: 9e7,
                loss_factor: 0.2,
                spacing: 0.58,
                per_slab: 10,
                type_name: "x".into(),
                clip_force_per_seat: None,
            },
            slab: Some(Slab {
                beam: beam(2.34e8, 2323.2, 0.05),
                length: 5.8,
                count: 6,
            }),
            support: Some(SlabSupport {
                stiffness: 1.74e8,
                loss_factor: 0.25,
                spacing: 1.45,
                per_slab: 4,
            }),
            girder: Some(Girder {
                beam: beam(1.533e11, 2.0163e4, 0.05),
                bearing: Bearing {
                    stiffness: 1e13,
                    loss_factor: 0.01,
                    offset: 0.65,
                },
            }),
            train: Train {
                name: None,
                wheels: vec![Wheel {
                    offset: 0.0,
                    load: 1e5,
                }],
                wheel_mass: 1350.0,
                contact_stiffness: 2.8e9,
                speed: 33.3,
                vehicle: None,
            },
            irregularity: Irregularity::default(),
            realisations: None,
            damping: Damping::Hysteretic,
            observe: Observe::default(),
            solver: SolverSettings::default(),
        }
    }

    fn designs() -> Vec<Design> {
        let f = floating();
        let mut direct = f.clone();
        direct.kind = TrackKind::DirectFixation;
        direct.fastener.per_slab = 60;
        direct.support = None;
        let mut viscous = f.clone();
        viscous.damping = Damping::Viscous(ViscousReferences::default());
        let mut ground = f.clone();
        ground.girder = None;
        vec![f, direct, viscous, ground]
    }

    /// `R(ω)` is symmetric (reciprocity) for every layout and damping model.
    #[test]
    fn receptance_is_symmetric() {
        for d in designs() {
            let ls = LowerStructure::new(&d, DampingLaw::new(&d));
            for omega in [0.4, 23.0, 380.0, 2500.0] {
                let r = ls.response(omega).unwrap().r;
                let scale = (0..r.nrows()).map(|i| r[(i, i)].norm()).fold(0.0, f64::max);
                for i in 0..r.nrows() {
                    for j in 0..i {
                        assert!(
                            (r[(i, j)] - r[(j, i)]).norm() <= 1e-8 * scale,
                            "{:?} ω {omega}",
                            d.kind
                        );
                    }
                }
            }
        }
    }

    /// Passivity: every point receptance has `Im R_ii` of the sign of `−ω`.
    #[test]
    fn point_receptances_are_passive() {
        for d in designs() {
            let ls = LowerStructure::new(&d, DampingLaw::new(&d));
            for omega in [0.4, 7.0, 23.0, 90.0, 380.0, 1200.0, 2500.0] {
                let r = ls.response(omega).unwrap().r;
                for i in 0..r.nrows() {
                    assert!(
                        r[(i, i)].im < 0.0,
                        "{:?} ω {omega}: R_{i}{i} = {}",
                        d.kind,
                        r[(i, i)]
                    );
                }
            }
        }
    }

    /// `H(−ω) = conj H(ω)` for the receptance and the transfer receptances.
    #[test]
    fn negative_frequency_is_conjugate() {
        for d in designs() {
            let ls = LowerStructure::new(&d, DampingLaw::new(&d));
            for omega in [3.0, 150.0] {
                let (p, m) = (ls.response(omega).unwrap(), ls.response(-omega).unwrap());
                for i in 0..p.r.nrows() {
                    for j in 0..p.r.ncols() {
                        assert!(
                            (p.r[(i, j)].conj() - m.r[(i, j)]).norm() <= 1e-9 * p.r[(i, i)].norm()
                        );
                    }
                }
                for (a, b) in p.transfer.iter().zip(&m.transfer) {
                    assert!((a.conj() - b).norm() <= 1e-9 * a.norm().max(1e-30));
                }
            }
        }
    }

    /// On a mirrored girder (every preset layout: direct fixation, floating slabs on pads and
    /// on steel springs) the receptances from the loads left of mid-span, read mirrored, are
    /// those of every load computed: within 3·10⁻⁹ of the largest entry (the rounding of the full
    /// computation, whose own mirror asymmetry is of that order), and 10⁻⁷ for SSFS's transfer
    /// rows, whose supports sit up to 0.06 µm off each other's image. A wrong image (a load, a
    /// bearing or a profile point read from the wrong side) differs at order one.
    #[test]
    fn mirrored_girder_matches_every_load_computed() {
        for (name, tolerance) in [("dbb", 1e-8), ("rpfs", 1e-8), ("ssfs", 1e-7)] {
            let path = format!("presets/{name}.yaml");
            let d = crate::input::load_design(std::path::Path::new(&path))
                .expect("preset loads")
                .design;
            let mirrored = LowerStructure::new(&d, DampingLaw::new(&d));
            let mut full = mirrored.clone();
            let girder = full.girder.as_mut().expect("a girder");
            assert!(girder.mirror, "{name}: the layout is its own mirror image");
            girder.mirror = false;
            let relative = |x: &[c64], y: &[c64]| {
                let big = y.iter().map(|v| v.norm()).fold(0.0, f64::max);
                let diff = x
                    .iter()
                    .zip(y)
                    .map(|(p, q)| (p - q).norm())
                    .fold(0.0, f64::max);
                diff / big
            };
            let (mut worst_r, mut worst_t) = (0.0f64, 0.0f64);
            for k in 0..200 {
                let omega = 1.0 + k as f64 * 9.0;
                let (a, b) = (
                    mirrored.response(omega).expect("regular"),
                    full.response(omega).expect("regular"),
                );
                let flat = |m: &Mat<c64>| -> Vec<c64> {
                    (0..m.ncols())
                        .flat_map(|j| m.col_as_slice(j).to_vec())
                        .collect()
                };
                worst_r = worst_r.max(relative(&flat(&a.r), &flat(&b.r)));
                worst_t = worst_t.max(relative(&a.transfer, &b.transfer));
            }
            eprintln!("{name}: R {worst_r:.1e}, transfer {worst_t:.1e}");
            assert!(worst_r <= tolerance && worst_t <= tolerance, "{name}");
        }
    }
}
