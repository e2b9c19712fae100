//! Finite-element model of the structure on a ring of spans: Hermite beam elements for the rail,
//! every slab and every girder; discrete springs with viscous dashpots for fasteners, slab
//! supports and bearings; stiffness, consistent mass and damping matrices in banded form.

use super::TimeDomainSettings;
use super::band::{BandMatrix, RingMatrix};
use crate::model::{Design, ResolvedReferences};
use std::f64::consts::PI;

/// Which layer a node belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Layer {
    Rail = 0,
    Slab = 1,
    Girder = 2,
}

/// One end of a spring: a node's vertical degree of freedom, or rigid ground.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// Vertical displacement unknown.
    Dof(usize),
    /// Rigid ground.
    Ground,
}

/// A discrete spring with its dashpot; `top` is pushed down by a compressive force.
#[derive(Debug, Clone, Copy)]
pub struct Spring {
    /// Upper end (rail, slab or girder).
    pub top: usize,
    /// Lower end.
    pub bottom: Anchor,
    /// Stiffness, N/m.
    pub k: f64,
    /// Dashpot, N·s/m.
    pub c: f64,
}

impl Spring {
    /// Compressive force for displacements `u` and velocities `v`.
    pub fn force(&self, u: &[f64], v: &[f64]) -> f64 {
        let (du, dv) = match self.bottom {
            Anchor::Dof(b) => (u[self.top] - u[b], v[self.top] - v[b]),
            Anchor::Ground => (u[self.top], v[self.top]),
        };
        self.k * du + self.c * dv
    }
}

/// Observation points of one span (cell).
#[derive(Debug, Clone)]
pub struct SpanProbes {
    /// Fastener springs of the span, in order of position.
    pub fasteners: Vec<Spring>,
    /// Slab vertical unknown under each fastener (slab layer only).
    pub slab_under_fastener: Option<Vec<usize>>,
    /// Girder mid-span vertical unknown.
    pub girder_mid: Option<usize>,
    /// Left and right bearing springs.
    pub bearings: Option<[Spring; 2]>,
}

/// The assembled ring model.
#[derive(Debug, Clone)]
pub struct RingModel {
    /// Number of unknowns.
    pub dofs: usize,
    /// Stiffness.
    pub k: RingMatrix,
    /// Consistent mass.
    pub m: RingMatrix,
    /// Viscous damping.
    pub c: RingMatrix,
    /// Mass and damping for the Newmark right side.
    mc: MassDampingCsr,
    /// Rail element length `h`, m.
    pub rail_h: f64,
    /// Rail bending stiffness, N·m².
    pub rail_ei: f64,
    /// Number of rail nodes (= rail elements, the ring is closed).
    pub rail_nodes: usize,
    /// `[w, θ]` unknowns of every rail node; rail node `k` sits at `x = k·h`.
    pub rail_dofs: Vec<[usize; 2]>,
    /// Ring length, m.
    pub ring_length: f64,
    /// Longest slab or girder element, m (0 if there are none).
    pub max_lower_element: f64,
    /// Probes of every span.
    pub probes: Vec<SpanProbes>,
    /// Girder of every span: node positions (ring coordinate) and their `w` unknowns
    /// (`θ` is the next one); empty on rigid ground.
    girders: Vec<(Vec<f64>, Vec<usize>)>,
    /// Span length, m.
    span: f64,
}

/// Hermite element stiffness `EI/h³·[…]`, unknowns `(w₁, θ₁, w₂, θ₂)`.
fn beam_stiffness(ei: f64, h: f64) -> [[f64; 4]; 4] {
    let f = ei / (h * h * h);
    let h2 = h * h;
    [
        [12.0 * f, 6.0 * h * f, -12.0 * f, 6.0 * h * f],
        [6.0 * h * f, 4.0 * h2 * f, -6.0 * h * f, 2.0 * h2 * f],
        [-12.0 * f, -6.0 * h * f, 12.0 * f, -6.0 * h * f],
        [6.0 * h * f, 2.0 * h2 * f, -6.0 * h * f, 4.0 * h2 * f],
    ]
}

/// Hermite element consistent mass `m·h/420·[…]`.
fn beam_mass(m: f64, h: f64) -> [[f64; 4]; 4] {
    let f = m * h / 420.0;
    let h2 = h * h;
    [
        [156.0 * f, 22.0 * h * f, 54.0 * f, -13.0 * h * f],
        [22.0 * h * f, 4.0 * h2 * f, 13.0 * h * f, -3.0 * h2 * f],
        [54.0 * f, 13.0 * h * f, 156.0 * f, -22.0 * h * f],
        [-13.0 * h * f, -3.0 * h2 * f, -22.0 * h * f, 4.0 * h2 * f],
    ]
}

/// Hermite shape functions at fraction `ξ` of an element of length `h`.
pub fn shape(xi: f64, h: f64) -> [f64; 4] {
    let x2 = xi * xi;
    let x3 = x2 * xi;
    [
        1.0 - 3.0 * x2 + 2.0 * x3,
        h * (xi - 2.0 * x2 + x3),
        3.0 * x2 - 2.0 * x3,
        h * (x3 - x2),
    ]
}

/// Sorted, de-duplicated positions, then subdivided so that no gap exceeds `max_len`.
fn mesh_points(mut pts: Vec<f64>, max_len: f64, tol: f64) -> Vec<f64> {
    pts.sort_by(f64::total_cmp);
    pts.dedup_by(|a, b| (*a - *b).abs() < tol);
    let mut out = Vec::with_capacity(pts.len() * 2);
    for w in pts.windows(2) {
        let n = ((w[1] - w[0]) / max_len - 1e-9).ceil().max(1.0) as usize;
        for j in 0..n {
            out.push(w[0] + (w[1] - w[0]) * j as f64 / n as f64);
        }
    }
    if let Some(&last) = pts.last() {
        out.push(last);
    }
    out
}

struct NodeSpec {
    x: f64,
    layer: Layer,
}

/// A beam (one slab or one girder) as indices into the node list.
struct BeamSpec {
    nodes: Vec<usize>,
    xs: Vec<f64>,
    ei: f64,
    m: f64,
    damp: f64,
}

impl BeamSpec {
    fn node_at(&self, x: f64, tol: f64) -> usize {
        let i = self.xs.partition_point(|&p| p < x - tol);
        assert!(
            i < self.xs.len() && (self.xs[i] - x).abs() < tol,
            "no beam node at {x}"
        );
        self.nodes[i]
    }
}

struct SpringSpec {
    top: usize,
    bottom: Option<usize>,
    k: f64,
    damp: f64,
}

/// Builds the ring model of `spans` spans.
pub fn build(
    design: &Design,
    refs: &ResolvedReferences,
    settings: &TimeDomainSettings,
    spans: usize,
) -> RingModel {
    let l = design.span;
    let d = design.fastener_pitch();
    let n_f = design.fasteners_per_cell();
    let tol = 1e-7 * l.max(d);
    let per_bay = settings.rail_elements(design);
    let rail_h = d / per_bay as f64;
    let rail_nodes = spans * n_f * per_bay;
    let ring_length = spans as f64 * l;
    let w = |f_hz: f64| 2.0 * PI * f_hz;

    let mut nodes: Vec<NodeSpec> = Vec::new();
    for k in 0..rail_nodes {
        nodes.push(NodeSpec {
            x: k as f64 * rail_h,
            layer: Layer::Rail,
        });
    }
    let rail_node = |x: f64| -> usize { ((x / rail_h).round() as usize) % rail_nodes };

    let slab_layer = design.has_slab_layer();
    let girder = design.effective_girder();
    let fpos = design.fastener_positions();
    let mut beams: Vec<BeamSpec> = Vec::new();
    let mut springs: Vec<SpringSpec> = Vec::new();
    // per span: (fastener spring indices, slab beam per fastener, girder beam index)
    struct SpanIdx {
        fasteners: Vec<usize>,
        slab_of_fastener: Vec<Option<usize>>,
        girder: Option<usize>,
        bearings: Option<[usize; 2]>,
    }
    let mut span_idx: Vec<SpanIdx> = Vec::new();
    let mut max_lower: f64 = 0.0;

    let push_beam = |nodes: &mut Vec<NodeSpec>,
                     beams: &mut Vec<BeamSpec>,
                     max_lower: &mut f64,
                     pts: Vec<f64>,
                     layer: Layer,
                     ei: f64,
                     m: f64,
                     damp: f64|
     -> usize {
        let xs = mesh_points(pts, settings.max_element_length, tol);
        for wd in xs.windows(2) {
            *max_lower = max_lower.max(wd[1] - wd[0]);
        }
        let ids = xs
            .iter()
            .map(|&x| {
                nodes.push(NodeSpec { x, layer });
                nodes.len() - 1
            })
            .collect();
        beams.push(BeamSpec {
            nodes: ids,
            xs,
            ei,
            m,
            damp,
        });
        beams.len() - 1
    };

    for p in 0..spans {
        let x0 = p as f64 * l;
        // Girder.
        let girder_beam = girder.map(|g| {
            let mut pts = vec![x0, x0 + l, x0 + g.bearing.offset, x0 + l - g.bearing.offset];
            pts.push(x0 + 0.5 * l);
            if slab_layer {
                let (s, sp) = (design.slab.unwrap(), design.support.unwrap());
                for si in 0..s.count {
                    let c = x0 + (si as f64 + 0.5) * design.fastener.per_slab as f64 * d;
                    for j in 0..sp.per_slab {
                        pts.push(c + (j as f64 - (sp.per_slab as f64 - 1.0) / 2.0) * sp.spacing);
                    }
                }
            } else {
                pts.extend(fpos.iter().map(|&x| x0 + x));
            }
            push_beam(
                &mut nodes,
                &mut beams,
                &mut max_lower,
                pts,
                Layer::Girder,
                g.beam.bending_stiffness,
                g.beam.mass_per_length,
                g.beam.loss_factor / w(refs.girder),
            )
        });
        let bearings = match (girder, girder_beam) {
            (Some(g), Some(gb)) => {
                let mut b = [0; 2];
                for (slot, x) in b.iter_mut().zip([g.bearing.offset, l - g.bearing.offset]) {
                    springs.push(SpringSpec {
                        top: beams[gb].node_at(x0 + x, tol),
                        bottom: None,
                        k: g.bearing.stiffness,
                        damp: g.bearing.loss_factor / w(refs.bearing),
                    });
                    *slot = springs.len() - 1;
                }
                Some(b)
            }
            _ => None,
        };
        // Slabs and their supports.
        let mut slab_of_fastener = vec![None; n_f];
        if slab_layer {
            let (s, sp) = (design.slab.unwrap(), design.support.unwrap());
            let n_rp = design.fastener.per_slab;
            for si in 0..s.count {
                let bay0 = x0 + (si * n_rp) as f64 * d;
                let c = bay0 + 0.5 * n_rp as f64 * d;
                let sup: Vec<f64> = (0..sp.per_slab)
                    .map(|j| c + (j as f64 - (sp.per_slab as f64 - 1.0) / 2.0) * sp.spacing)
                    .collect();
                let mut pts = vec![c - 0.5 * s.length, c + 0.5 * s.length];
                pts.extend((0..n_rp).map(|j| bay0 + (j as f64 + 0.5) * d));
                pts.extend(sup.iter().copied());
                let sb = push_beam(
                    &mut nodes,
                    &mut beams,
                    &mut max_lower,
                    pts,
                    Layer::Slab,
                    s.beam.bending_stiffness,
                    s.beam.mass_per_length,
                    s.beam.loss_factor / w(refs.slab),
                );
                for &x in &sup {
                    let top = beams[sb].node_at(x, tol);
                    let bottom = girder_beam.map(|gb| beams[gb].node_at(x, tol));
                    springs.push(SpringSpec {
                        top,
                        bottom,
                        k: sp.stiffness,
                        damp: sp.loss_factor / w(refs.support),
                    });
                }
                for j in 0..n_rp {
                    slab_of_fastener[si * n_rp + j] = Some(sb);
                }
            }
        }
        // Fasteners.
        let mut fast = Vec::with_capacity(n_f);
        for (i, &xf) in fpos.iter().enumerate() {
            let x = x0 + xf;
            let bottom = match slab_of_fastener[i] {
                Some(sb) => Some(beams[sb].node_at(x, tol)),
                None => girder_beam.map(|gb| beams[gb].node_at(x, tol)),
            };
            springs.push(SpringSpec {
                top: rail_node(x),
                bottom,
                k: design.fastener.stiffness,
                damp: design.fastener.loss_factor / w(refs.fastener),
            });
            fast.push(springs.len() - 1);
        }
        span_idx.push(SpanIdx {
            fasteners: fast,
            slab_of_fastener,
            girder: girder_beam,
            bearings,
        });
    }

    // Number the unknowns along the track: nodes sorted by (x, layer).
    let mut order: Vec<usize> = (0..nodes.len()).collect();
    order.sort_by(|&a, &b| {
        nodes[a]
            .x
            .total_cmp(&nodes[b].x)
            .then(nodes[a].layer.cmp(&nodes[b].layer))
    });
    let mut dof_of = vec![0usize; nodes.len()];
    for (rank, &nid) in order.iter().enumerate() {
        dof_of[nid] = 2 * rank;
    }
    let ndof = 2 * nodes.len();
    let wd = |nid: usize| dof_of[nid];

    // Bandwidth from the connectivity (the ring closure element excluded).
    let mut bw = 1usize;
    let rail_pair = |k: usize| (k, (k + 1) % rail_nodes);
    for k in 0..rail_nodes - 1 {
        let (a, b) = rail_pair(k);
        bw = bw.max(wd(a).abs_diff(wd(b)) + 1);
    }
    for bm in &beams {
        for pr in bm.nodes.windows(2) {
            bw = bw.max(wd(pr[0]).abs_diff(wd(pr[1])) + 1);
        }
    }
    for s in &springs {
        if let Some(b) = s.bottom {
            bw = bw.max(wd(s.top).abs_diff(wd(b)));
        }
    }

    let mut km = BandMatrix::zeros(ndof, bw);
    let mut mm = BandMatrix::zeros(ndof, bw);
    let mut cm = BandMatrix::zeros(ndof, bw);
    let add_elem = |km: &mut BandMatrix,
                    mm: &mut BandMatrix,
                    cm: &mut BandMatrix,
                    a: usize,
                    b: usize,
                    h: f64,
                    ei: f64,
                    m: f64,
                    damp: f64| {
        let ke = beam_stiffness(ei, h);
        let me = beam_mass(m, h);
        let dofs = [wd(a), wd(a) + 1, wd(b), wd(b) + 1];
        for r in 0..4 {
            for c in 0..=r {
                km.add(dofs[r], dofs[c], ke[r][c]);
                mm.add(dofs[r], dofs[c], me[r][c]);
                cm.add(dofs[r], dofs[c], damp * ke[r][c]);
            }
        }
    };
    let rail = design.rail;
    let rail_damp = rail.loss_factor / w(refs.rail);
    for k in 0..rail_nodes - 1 {
        let (a, b) = rail_pair(k);
        add_elem(
            &mut km,
            &mut mm,
            &mut cm,
            a,
            b,
            rail_h,
            rail.bending_stiffness,
            rail.mass_per_length,
            rail_damp,
        );
    }
    for bm in &beams {
        for (pr, xs) in bm.nodes.windows(2).zip(bm.xs.windows(2)) {
            add_elem(
                &mut km,
                &mut mm,
                &mut cm,
                pr[0],
                pr[1],
                xs[1] - xs[0],
                bm.ei,
                bm.m,
                bm.damp,
            );
        }
    }
    for s in &springs {
        let t = wd(s.top);
        km.add(t, t, s.k);
        cm.add(t, t, s.damp * s.k);
        if let Some(b) = s.bottom {
            let b = wd(b);
            km.add(b, b, s.k);
            km.add(t, b, -s.k);
            cm.add(b, b, s.damp * s.k);
            cm.add(t, b, -s.damp * s.k);
        }
    }
    // The closure element: last rail node to the first.
    let (a, b) = (rail_nodes - 1, 0);
    let closure_dofs = [wd(a), wd(a) + 1, wd(b), wd(b) + 1];
    let ke = beam_stiffness(rail.bending_stiffness, rail_h);
    let me = beam_mass(rail.mass_per_length, rail_h);
    let mut ce = ke;
    for row in ce.iter_mut() {
        for v in row.iter_mut() {
            *v *= rail_damp;
        }
    }
    let ring = |band: BandMatrix, closure: [[f64; 4]; 4]| RingMatrix {
        band,
        closure_dofs,
        closure,
    };

    let to_spring = |s: &SpringSpec| Spring {
        top: wd(s.top),
        bottom: match s.bottom {
            Some(b) => Anchor::Dof(wd(b)),
            None => Anchor::Ground,
        },
        k: s.k,
        c: s.damp * s.k,
    };
    let probes = span_idx
        .iter()
        .enumerate()
        .map(|(p, si)| {
            let x0 = p as f64 * l;
            SpanProbes {
                fasteners: si
                    .fasteners
                    .iter()
                    .map(|&i| to_spring(&springs[i]))
                    .collect(),
                slab_under_fastener: slab_layer.then(|| {
                    fpos.iter()
                        .zip(&si.slab_of_fastener)
                        .map(|(&x, sb)| wd(beams[sb.expect("slab layer")].node_at(x0 + x, tol)))
                        .collect()
                }),
                girder_mid: si.girder.map(|gb| wd(beams[gb].node_at(x0 + 0.5 * l, tol))),
                bearings: si
                    .bearings
                    .map(|b| [to_spring(&springs[b[0]]), to_spring(&springs[b[1]])]),
            }
        })
        .collect();

    let girders = span_idx
        .iter()
        .filter_map(|si| si.girder)
        .map(|gb| {
            (
                beams[gb].xs.clone(),
                beams[gb].nodes.iter().map(|&n| wd(n)).collect(),
            )
        })
        .collect();
    let (k, m, c) = (ring(km, ke), ring(mm, me), ring(cm, ce));
    let mc = mass_damping_csr(&m, &c);
    RingModel {
        dofs: ndof,
        k,
        m,
        c,
        mc,
        rail_h,
        rail_ei: rail.bending_stiffness,
        rail_nodes,
        rail_dofs: (0..rail_nodes).map(|k| [wd(k), wd(k) + 1]).collect(),
        ring_length,
        max_lower_element: max_lower,
        probes,
        girders,
        span: l,
    }
}

/// A point load on the rail at ring position `x`: the unknowns it loads, their shape-function
/// weights, and the exact interior flexibility of the element at that point (the fixed–fixed
/// deflection `h³ξ³(1−ξ)³/(3·EI)` per unit load, which the cubic element misses).
#[derive(Debug, Clone, Copy)]
pub struct RailPoint {
    /// `(w₁, θ₁, w₂, θ₂)` unknowns.
    pub dofs: [usize; 4],
    /// Shape functions.
    pub n: [f64; 4],
    /// Interior flexibility, m/N.
    pub flex: f64,
}

impl RingModel {
    /// The rail point at ring position `x` (any real; taken modulo the ring length).
    pub fn rail_point(&self, x: f64) -> RailPoint {
        let x = x.rem_euclid(self.ring_length);
        self.rail_point_unwrapped(x).1
    }

    /// The rail point at the unwrapped position `x ≥ 0` (the ring may be passed several
    /// times), with the unwrapped index of its element's left node.
    pub fn rail_point_unwrapped(&self, x: f64) -> (u64, RailPoint) {
        let s = x / self.rail_h;
        let key = s.floor() as u64;
        let xi = s - key as f64;
        let e = (key % self.rail_nodes as u64) as usize;
        let a = self.rail_dofs[e];
        let b = self.rail_dofs[(e + 1) % self.rail_nodes];
        let h = self.rail_h;
        let q = xi * (1.0 - xi);
        (
            key,
            RailPoint {
                dofs: [a[0], a[1], b[0], b[1]],
                n: shape(xi, h),
                flex: h * h * h * q * q * q / (3.0 * self.rail_ei),
            },
        )
    }

    /// Girder displacement at ring position `x` (any real) for the displacements `u`, from the
    /// Hermite interpolation of the girder element there; `None` on rigid ground.
    pub fn girder_displacement_at(&self, u: &[f64], x: f64) -> Option<f64> {
        if self.girders.is_empty() {
            return None;
        }
        let x = x.rem_euclid(self.ring_length);
        let p = ((x / self.span).floor() as usize).min(self.girders.len() - 1);
        let (xs, dofs) = &self.girders[p];
        let e = xs.partition_point(|&v| v <= x).clamp(1, xs.len() - 1) - 1;
        let h = xs[e + 1] - xs[e];
        let n = shape(((x - xs[e]) / h).clamp(0.0, 1.0), h);
        let (a, b) = (dofs[e], dofs[e + 1]);
        Some(n[0] * u[a] + n[1] * u[a + 1] + n[2] * u[b] + n[3] * u[b + 1])
    }

    /// `y = M·x₁ + C·x₂` in one pass over the non-zeros.
    pub fn mass_damping_product(&self, x1: &[f64], x2: &[f64], y: &mut [f64]) {
        let csr = &self.mc;
        for (i, yi) in y.iter_mut().enumerate() {
            let mut s = 0.0;
            for k in csr.row_ptr[i]..csr.row_ptr[i + 1] {
                let j = csr.col[k] as usize;
                s += csr.m[k] * x1[j] + csr.c[k] * x2[j];
            }
            *yi = s;
        }
    }
}

/// Mass and damping matrices in one compressed-row structure (full, both triangles).
#[derive(Debug, Clone)]
pub struct MassDampingCsr {
    row_ptr: Vec<usize>,
    col: Vec<u32>,
    m: Vec<f64>,
    c: Vec<f64>,
}

fn mass_damping_csr(m: &RingMatrix, c: &RingMatrix) -> MassDampingCsr {
    let n = m.band.dim();
    let b = m.band.bandwidth();
    let mut row_ptr = Vec::with_capacity(n + 1);
    let (mut col, mut mv, mut cv) = (Vec::new(), Vec::new(), Vec::new());
    row_ptr.push(0);
    let mut row: Vec<(usize, f64, f64)> = Vec::new();
    for i in 0..n {
        row.clear();
        for j in i.saturating_sub(b)..(i + b + 1).min(n) {
            let (a, d) = (m.band.get(i, j), c.band.get(i, j));
            if a != 0.0 || d != 0.0 {
                row.push((j, a, d));
            }
        }
        if let Some(r) = m.closure_dofs.iter().position(|&d| d == i) {
            for (s, &j) in m.closure_dofs.iter().enumerate() {
                row.push((j, m.closure[r][s], c.closure[r][s]));
            }
        }
        row.sort_by_key(|e| e.0);
        let mut k = 0;
        while k < row.len() {
            let (j, mut a, mut d) = row[k];
            k += 1;
            while k < row.len() && row[k].0 == j {
                a += row[k].1;
                d += row[k].2;
                k += 1;
            }
            col.push(j as u32);
            mv.push(a);
            cv.push(d);
        }
        row_ptr.push(col.len());
    }
    MassDampingCsr {
        row_ptr,
        col,
        m: mv,
        c: cv,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shape_functions_reproduce_cubics() {
        // w(x) = 1 + 2x − x² + 0.5x³ on [0.3, 0.3 + h]
        let h = 0.4;
        let f = |x: f64| 1.0 + 2.0 * x - x * x + 0.5 * x * x * x;
        let df = |x: f64| 2.0 - 2.0 * x + 1.5 * x * x;
        let (x1, x2) = (0.3, 0.3 + h);
        for xi in [0.0, 0.2, 0.5, 0.77, 1.0] {
            let n = shape(xi, h);
            let w = n[0] * f(x1) + n[1] * df(x1) + n[2] * f(x2) + n[3] * df(x2);
            assert!((w - f(x1 + xi * h)).abs() < 1e-13);
        }
    }

    #[test]
    fn mesh_points_subdivide() {
        let p = mesh_points(vec![0.0, 1.0, 0.5, 1.0, 3.0], 0.6, 1e-9);
        assert_eq!(p.len(), 7);
        for w in p.windows(2) {
            assert!(w[1] - w[0] <= 0.6 + 1e-12);
        }
    }
}
