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

/// Number of observed lower-structure quantities in [`LowerResponse::transfer`]: girder
/// mid-span displacement, left and right bearing reactions.
pub(crate) const N_OBS: usize = 3;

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
    bearing_k: f64,
    bearing_eta: f64,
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
        let d = design.fastener.spacing;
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
                .map(|j| 0.5 * s.length + (j as f64 - (sp.per_slab as f64 - 1.0) / 2.0) * sp.spacing)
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
            let mut pts = vec![0.0, l, 0.5 * l, b0, b1];
            pts.extend(&load_x);
            let line = BeamLine::new(&pts, sub);
            GirderPart {
                loads: load_x.iter().map(|&x| line.node(x)).collect(),
                mid: line.node(0.5 * l),
                bearings: [line.node(b0), line.node(b1)],
                line,
                beam: g.beam,
                bearing_k: g.bearing.stiffness,
                bearing_eta: g.bearing.loss_factor,
            }
        });
        LowerStructure { n_fast, slab, girder, law }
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
                let ei = law.complex(g.beam.bending_stiffness, g.beam.loss_factor, Part::Girder, omega);
                let kb = law.complex(g.bearing_k, g.bearing_eta, Part::Bearing, omega);
                let ground = [(g.bearings[0], kb), (g.bearings[1], kb)];
                let mut obs = g.loads.clone();
                obs.extend([g.mid, g.bearings[0], g.bearings[1]]);
                let h = g.line.receptance(ei, g.beam.mass_per_length, omega, &ground, &g.loads, &obs)?;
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
                            r[(i, j)] = h[i][j];
                        }
                    }
                    transfer = vec![c64::new(0.0, 0.0); N_OBS * n];
                    for j in 0..n {
                        transfer[j] = h[n][j];
                        transfer[n + j] = kb * h[n + 1][j];
                        transfer[2 * n + j] = kb * h[n + 2][j];
                    }
                }
            }
            Some(s) => {
                let ei = law.complex(s.beam.bending_stiffness, s.beam.loss_factor, Part::Slab, omega);
                let ks = law.complex(s.support_k, s.support_eta, Part::Support, omega);
                let mut pts = s.fast.clone();
                pts.extend(&s.sup);
                let hs = s.line.receptance(ei, s.beam.mass_per_length, omega, &[], &pts, &pts)?;
                let (nf, na) = (s.fast.len(), s.sup.len());
                let n_a = na * s.count;
                // M = I/k + blockdiag(H_s,aa) + H_g,aa
                let mut m = Mat::<c64>::zeros(n_a, n_a);
                for b in 0..s.count {
                    for i in 0..na {
                        for j in 0..na {
                            m[(b * na + i, b * na + j)] = hs[nf + i][nf + j];
                        }
                    }
                }
                for i in 0..n_a {
                    m[(i, i)] += 1.0 / ks;
                }
                if let Some((h, _)) = &girder {
                    for i in 0..n_a {
                        for j in 0..n_a {
                            m[(i, j)] += h[i][j];
                        }
                    }
                }
                // X = M⁻¹·H_s,af (n_a × N), H_s,af block diagonal.
                let mut haf = Mat::<c64>::zeros(n_a, n);
                for b in 0..s.count {
                    for i in 0..na {
                        for j in 0..nf {
                            haf[(b * na + i, b * nf + j)] = hs[nf + i][j];
                        }
                    }
                }
                let lu = m.partial_piv_lu();
                let x = faer::linalg::solvers::Solve::solve(&lu, &haf);
                if !x[(0, 0)].is_finite() {
                    return None;
                }
                for b in 0..s.count {
                    for i in 0..nf {
                        let row = b * nf + i;
                        for j in 0..nf {
                            r[(row, b * nf + j)] = hs[i][j];
                        }
                        for a in 0..na {
                            let h = hs[i][nf + a];
                            let xa = b * na + a;
                            for col in 0..n {
                                r[(row, col)] -= h * x[(xa, col)];
                            }
                        }
                    }
                }
                if let Some((h, kb)) = &girder {
                    transfer = vec![c64::new(0.0, 0.0); N_OBS * n];
                    for o in 0..N_OBS {
                        let scale = if o == 0 { c64::new(1.0, 0.0) } else { *kb };
                        for col in 0..n {
                            let mut acc = c64::new(0.0, 0.0);
                            for a in 0..n_a {
                                acc += h[n_a + o][a] * x[(a, col)];
                            }
                            transfer[o * n + col] = scale * acc;
                        }
                    }
                }
            }
        }
        Some(LowerResponse { r, transfer })
    }
}
