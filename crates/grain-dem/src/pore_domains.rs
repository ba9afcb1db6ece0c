//! Fluid domains (pore bodies) and throats built from a grain assembly (seed L142–170,
//! Fig 71–72): a Delaunay triangulation of the grain centres (`spade`) trimmed to the pack (an
//! alpha shape), one domain per triangle or per open pore of a few triangles, slivers merged
//! into a neighbour, pore volume V_p = (domain area − grain parts) × w, and a
//! throat per triangle edge between two domains (or a domain and a side of the box) with its
//! gap d, pore-centre distance L_j and conductance C_j (Eq 9, capillary-core's collapsed-3D
//! geometry of Appendix A).

use crate::disk_triangle_area::{disk_polygon_area, lens_area, triangle_area};
use crate::{Assembly, Error, FluidProperties, OUT_OF_PLANE_WIDTH, Side};
use capillary_core::ThroatGeometry;
use seep_core::{Allowed, require};
use serde::{Deserialize, Serialize};
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// How triangles are merged into fluid domains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DomainMerging {
    /// A domain whose pore area is below this fraction of r̄² (r̄ the mean grain radius) is
    /// merged into the neighbour across its widest throat; three touching equal disks leave
    /// 0.161 r² [-].
    pub sliver_fraction: f64,
    /// Two triangles whose common edge has a gap above this fraction of the pair's mean radius
    /// are one pore body (infinite: never) [-].
    #[serde(with = "crate::serde_nonfinite")]
    pub open_gap_fraction: f64,
    /// Boundary triangles with a circumradius above this many mean radii are space outside the
    /// pack and removed, repeatedly (an alpha shape; infinite: keep the convex hull) [-].
    #[serde(with = "crate::serde_nonfinite")]
    pub peel_radius: f64,
    /// Largest extent of a pore body joined across open edges: the diagonal of the bounding box
    /// of its grain centres, in mean grain radii [-].
    pub max_span: f64,
}

impl DomainMerging {
    /// The default: triangles joined across edges whose gap exceeds the pair's mean radius into
    /// pore bodies at most 4 r̄ across (two grain diameters), then slivers below 0.05 r̄² merged.
    pub const DEFAULT: DomainMerging = DomainMerging {
        sliver_fraction: 0.05,
        open_gap_fraction: 1.0,
        peel_radius: 3.0,
        max_span: 4.0,
    };
    /// Plain triangles of the convex hull, nothing merged or removed.
    pub const NONE: DomainMerging = DomainMerging {
        sliver_fraction: 0.0,
        open_gap_fraction: f64::INFINITY,
        peel_radius: f64::INFINITY,
        max_span: 0.0,
    };
}

/// One fluid domain: a triangle of grain centres, or several merged ones.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoreDomain {
    /// Pore centre: the area-weighted centroid of its triangles [m].
    pub centre: [f64; 2],
    /// Geometric area of its triangles [m²].
    pub area: f64,
    /// Pore volume V_p = (area − grain parts inside) × w [m³].
    pub volume: f64,
    /// Its triangles as grain (storage) indices, anticlockwise.
    pub triangles: Vec<[usize; 3]>,
    /// The grains around it, sorted, each once.
    pub grains: Vec<usize>,
}

/// Where the far end of a throat is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ThroatEnd {
    /// Another fluid domain (its index).
    Domain(usize),
    /// A side of the box: the throat is an edge on the boundary of the pack facing it.
    Boundary(Side),
}

/// A throat: the opening between two grains (a triangle edge) joining two pore bodies.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Throat {
    /// The two grains that define it (storage indices).
    pub grains: [usize; 2],
    /// The domain it drains.
    pub domain: usize,
    /// The other end.
    pub other: ThroatEnd,
    /// Surface-to-surface gap d, negative for overlap [m].
    pub gap: f64,
    /// Distance L_j between the pore centres (to the hull edge for a boundary throat) [m].
    pub length: f64,
    /// Eq 9: conductance C_j = C̃ A² w/(μ 2r_g) [m⁴/(Pa·s)].
    pub conductance: f64,
}

impl Throat {
    /// C_j/L_j, the flow rate per unit pressure difference (Eq 8) [m³/(Pa·s)].
    pub fn transmissibility(&self) -> f64 {
        self.conductance / self.length
    }
}

/// The fluid network of a grain assembly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoreNetwork {
    domains: Vec<PoreDomain>,
    throats: Vec<Throat>,
    fluid: FluidProperties,
    merging: DomainMerging,
    merged_triangles: usize,
    /// Positions of the walls whose fluid strips belong to the boundary domains, in
    /// [`Side::ALL`] order (None: no wall, no strip) [m].
    walls: [Option<f64>; 4],
}

#[derive(Clone, Copy)]
struct Centre {
    position: Point2<f64>,
    grain: usize,
}

impl HasPosition for Centre {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
}

/// An edge of the triangulation: its grains and the one or two triangles beside it.
struct Edge {
    grains: [usize; 2],
    triangles: [Option<usize>; 2],
}

fn find(parent: &mut [usize], mut k: usize) -> usize {
    while parent[k] != k {
        parent[k] = parent[parent[k]];
        k = parent[k];
    }
    k
}

/// A triangle's area and the area of its grains' disks inside it [m², m²].
fn triangle_cover(tri: [usize; 3], positions: &[[f64; 2]], radii: &[f64]) -> [f64; 2] {
    let v = tri.map(|g| positions[g]);
    let area = triangle_area(v[0], v[1], v[2]).abs();
    let solid: f64 = tri.iter().map(|&g| disk_polygon_area(positions[g], radii[g], &v)).sum();
    [area, solid]
}

/// Triangle area less the grains inside (`cover` from [`triangle_cover`]); the lens of two
/// overlapping corner grains, counted by both, is given back (half of it lies on each side of
/// their common edge).
fn pore_area(tri: [usize; 3], positions: &[[f64; 2]], radii: &[f64], cover: [f64; 2]) -> f64 {
    let lenses: f64 = (0..3)
        .map(|k| {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            0.5 * lens_area(radii[a], radii[b], distance(positions[a], positions[b]))
        })
        .sum();
    cover[0] - cover[1] + lenses
}

/// Area of the part of a disk of radius `r` beyond a line it overlaps by `u` (0 when apart)
/// [m²].
fn circular_segment(r: f64, u: f64) -> f64 {
    if u <= 0.0 {
        return 0.0;
    }
    let h = (r - u).max(-r);
    r * r * (h / r).clamp(-1.0, 1.0).acos() - h * (r * r - h * h).max(0.0).sqrt()
}

/// The positions of the assembly's active walls in [`Side::ALL`] order [m].
pub(crate) fn wall_positions(assembly: &Assembly) -> [Option<f64>; 4] {
    let w = assembly.walls().walls();
    std::array::from_fn(|k| w[k].active.then_some(w[k].position))
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

fn distance_to_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    distance(p, [a[0] + t * d[0], a[1] + t * d[1]])
}

/// The side of the box a hull edge a → b faces, from its outward normal (the triangle is on the
/// left of a → b's reverse, so the outward normal of the edge seen from `inside`).
fn facing_side(a: [f64; 2], b: [f64; 2], inside: [f64; 2]) -> Side {
    let d = [b[0] - a[0], b[1] - a[1]];
    let mut n = [d[1], -d[0]];
    let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
    if n[0] * (inside[0] - mid[0]) + n[1] * (inside[1] - mid[1]) > 0.0 {
        n = [-n[0], -n[1]];
    }
    let mut best = (Side::Left, f64::NEG_INFINITY);
    for side in Side::ALL {
        let o = side.outward_normal();
        let s = o[0] * n[0] + o[1] * n[1];
        if s > best.1 {
            best = (side, s);
        }
    }
    best.0
}

fn throat_conductance(fluid: &FluidProperties, ra: f64, rb: f64, gap: f64) -> Result<f64, Error> {
    ThroatGeometry::between(ra, rb, gap)
        .and_then(|t| t.conductance_2d(fluid.viscosity, OUT_OF_PLANE_WIDTH))
        .map_err(|e| Error::InvalidInput(format!("throat between radii {ra:e} and {rb:e}: {e}")))
}

fn edge_gap(e: &Edge, positions: &[[f64; 2]], radii: &[f64]) -> f64 {
    let [a, b] = e.grains;
    distance(positions[a], positions[b]) - radii[a] - radii[b]
}

/// Removes the triangles outside the pack (an alpha shape): repeatedly, a triangle on the
/// boundary (a convex-hull edge or a removed neighbour) whose circumradius exceeds
/// `merging.peel_radius` × r̄ is open space beyond the grains — the long thin hull triangles
/// along a straight wall of grains, the dips of a free surface. Returns the kept triangles and
/// the edges renumbered to them.
fn peel_open_hull(
    triangles: Vec<[usize; 3]>,
    edges: Vec<Edge>,
    positions: &[[f64; 2]],
    radii: &[f64],
    merging: &DomainMerging,
) -> Result<(Vec<[usize; 3]>, Vec<Edge>), Error> {
    let mean_r = radii.iter().sum::<f64>() / radii.len() as f64;
    let limit = merging.peel_radius * mean_r;
    let wide: Vec<bool> = triangles
        .iter()
        .map(|t| {
            let [a, b, c] = t.map(|g| positions[g]);
            let (ab, bc, ca) = (distance(a, b), distance(b, c), distance(c, a));
            // R = abc / (4 · area); a degenerate triangle has R = ∞.
            ab * bc * ca > 4.0 * triangle_area(a, b, c).abs() * limit
        })
        .collect();
    let mut outside = vec![false; triangles.len()];
    loop {
        let mut changed = false;
        for e in &edges {
            let mut alive = e.triangles.iter().flatten().filter(|&&t| !outside[t]);
            if let (Some(&t), None) = (alive.next(), alive.next())
                && wide[t]
            {
                outside[t] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let mut index = vec![usize::MAX; triangles.len()];
    let mut kept = Vec::new();
    for (t, tri) in triangles.iter().enumerate() {
        if !outside[t] {
            index[t] = kept.len();
            kept.push(*tri);
        }
    }
    if kept.is_empty() {
        return Err(Error::InvalidInput(
            "no pore space inside the pack: every triangle's circumradius exceeds the peel \
             radius (grains too far apart)"
                .into(),
        ));
    }
    let edges = edges
        .into_iter()
        .filter_map(|e| {
            let mut sides =
                e.triangles.iter().flatten().filter(|&&t| !outside[t]).map(|&t| index[t]);
            let first = sides.next()?;
            Some(Edge { grains: e.grains, triangles: [Some(first), sides.next()] })
        })
        .collect();
    Ok((kept, edges))
}

impl PoreNetwork {
    /// The network of the grains of `assembly` as they are, with the default merging, and the
    /// fluid between the pack and the assembly's walls: each boundary domain also holds the
    /// strip between its boundary edge and the wall that edge faces (see
    /// [`PoreNetwork::set_walls`]).
    pub fn from_assembly(assembly: &Assembly, fluid: FluidProperties) -> Result<Self, Error> {
        let (positions, radii) = (assembly.grains().positions(), assembly.grains().radii());
        let mut network = PoreNetwork::new(positions, radii, fluid, DomainMerging::DEFAULT)?;
        network.set_walls(wall_positions(assembly));
        network.update_geometry(positions, radii)?;
        Ok(network)
    }

    /// Gives the fluid between the pack and the walls at `walls` (positions in [`Side::ALL`]
    /// order, None: no wall) to the boundary domains from the next
    /// [`PoreNetwork::update_geometry`] on. With all four walls the volume is exact — box area
    /// less the network's triangles less the grain area outside them (and beyond the walls) —
    /// and shared among the boundary edges in proportion to the quadrilateral from each edge to
    /// its projection on the wall it faces, less its two grains' parts; with a wall missing
    /// each edge gets its quadrilateral. In a sealed box this fluid is compressed by a moving
    /// wall and pushes back on the boundary grains.
    pub fn set_walls(&mut self, walls: [Option<f64>; 4]) {
        self.walls = walls;
    }

    /// Adds the wall fluid of [`PoreNetwork::set_walls`] to the boundary domains' volumes.
    /// `covered`: Σ area of the network's triangles and Σ area of the grains inside them, from
    /// [`PoreNetwork::measure_domains`] at these positions [m², m²].
    fn add_wall_strips(&mut self, positions: &[[f64; 2]], radii: &[f64], covered: [f64; 2]) {
        let mut strips = Vec::new();
        for (k, t) in self.throats.iter().enumerate() {
            let ThroatEnd::Boundary(side) = t.other else { continue };
            let Some(wall) = self.walls[side.index()] else { continue };
            let [a, b] = t.grains;
            let project = |p: [f64; 2]| match side {
                Side::Left | Side::Right => [wall, p[1]],
                Side::Bottom | Side::Top => [p[0], wall],
            };
            let (pa, pb) = (positions[a], positions[b]);
            let mut quad = [pa, pb, project(pb), project(pa)];
            let signed = 0.5
                * (0..4)
                    .map(|k| {
                        let (p, q) = (quad[k], quad[(k + 1) % 4]);
                        p[0] * q[1] - q[0] * p[1]
                    })
                    .sum::<f64>();
            if signed < 0.0 {
                quad.reverse();
            }
            let solid = disk_polygon_area(pa, radii[a], &quad)
                + disk_polygon_area(pb, radii[b], &quad)
                - 0.5 * lens_area(radii[a], radii[b], distance(pa, pb));
            strips.push((k, (signed.abs() - solid).max(0.0)));
        }
        let total: f64 = strips.iter().map(|s| s.1).sum();
        let scale = match self.exterior_area(positions, radii, covered) {
            Some(exterior) if total > 0.0 => exterior.max(0.0) / total,
            _ => 1.0,
        };
        for (k, strip) in strips {
            let d = self.throats[k].domain;
            self.domains[d].volume += scale * strip * OUT_OF_PLANE_WIDTH;
        }
    }

    /// Fluid area between the network and a closed box: box − triangles − grain area outside
    /// the triangles and inside the walls, with `covered` as for
    /// [`PoreNetwork::add_wall_strips`] (None unless all four walls are set) [m²].
    fn exterior_area(
        &self,
        positions: &[[f64; 2]],
        radii: &[f64],
        covered: [f64; 2],
    ) -> Option<f64> {
        let [Some(x0), Some(x1), Some(y0), Some(y1)] = self.walls else { return None };
        let mut grain_outside: f64 = positions
            .iter()
            .zip(radii)
            .map(|(p, &r)| {
                let beyond = [p[0] - x0, x1 - p[0], p[1] - y0, y1 - p[1]]
                    .iter()
                    .map(|&h| circular_segment(r, r - h))
                    .sum::<f64>();
                std::f64::consts::PI * r * r - beyond
            })
            .sum();
        let [triangles, grains_inside] = covered;
        grain_outside -= grains_inside;
        Some((x1 - x0) * (y1 - y0) - triangles - grain_outside)
    }

    /// The network of grains at `positions` [m] with `radii` [m] (grain indices are the slice
    /// indices). Boundary triangles with a circumradius above `merging.peel_radius` × r̄ are
    /// removed as space outside the pack; triangles across an open edge (gap >
    /// `merging.open_gap_fraction` × r̄_pair) are joined
    /// into pore bodies at most `merging.max_span` × r̄ across; then domains whose pore area is below `merging.sliver_fraction` × r̄² are
    /// merged, one at a time from the smallest, into the neighbour across their widest throat.
    pub fn new(
        positions: &[[f64; 2]],
        radii: &[f64],
        fluid: FluidProperties,
        merging: DomainMerging,
    ) -> Result<Self, Error> {
        let fluid = fluid.validated()?;
        let merge_fraction = merging.sliver_fraction;
        require("sliver_fraction", merge_fraction, "-", Allowed::closed(0.0, 1.0))?;
        require("max_span", merging.max_span, "-", Allowed::NON_NEGATIVE)?;
        if merging.peel_radius.is_nan() || merging.peel_radius <= 0.0 {
            return Err(Error::InvalidInput(format!(
                "peel_radius {} must be > 0 (infinite: keep the convex hull)",
                merging.peel_radius
            )));
        }
        if merging.open_gap_fraction.is_nan() || merging.open_gap_fraction < 0.0 {
            return Err(Error::InvalidInput(format!(
                "open_gap_fraction {} must be ≥ 0 (infinite: no merging)",
                merging.open_gap_fraction
            )));
        }
        if positions.len() != radii.len() {
            return Err(Error::InvalidInput(format!(
                "{} positions but {} radii",
                positions.len(),
                radii.len()
            )));
        }
        for (k, p) in positions.iter().enumerate() {
            require("radius", radii[k], "m", Allowed::POSITIVE)?;
            require("position.x", p[0], "m", Allowed::FINITE)?;
            require("position.y", p[1], "m", Allowed::FINITE)?;
        }
        let centres: Vec<Centre> = positions
            .iter()
            .enumerate()
            .map(|(grain, p)| Centre { position: Point2::new(p[0], p[1]), grain })
            .collect();
        let dt = DelaunayTriangulation::<Centre>::bulk_load_stable(centres)
            .map_err(|e| Error::InvalidInput(format!("triangulation of grain centres: {e:?}")))?;
        if dt.num_inner_faces() == 0 {
            return Err(Error::InvalidInput(
                "fluid domains need at least three grains not on one line".into(),
            ));
        }
        // Triangles (anticlockwise grain triples) indexed by spade's face index − 1.
        let mut face_slot = vec![usize::MAX; dt.num_all_faces()];
        let mut triangles = Vec::with_capacity(dt.num_inner_faces());
        for face in dt.inner_faces() {
            face_slot[face.fix().index()] = triangles.len();
            let mut t = face.vertices().map(|v| v.data().grain);
            let v = t.map(|g| positions[g]);
            if triangle_area(v[0], v[1], v[2]) < 0.0 {
                t.swap(1, 2);
            }
            triangles.push(t);
        }
        let edges: Vec<Edge> = dt
            .undirected_edges()
            .map(|e| {
                let d = e.as_directed();
                let side = |f: Option<usize>| f.map(|i| face_slot[i]);
                let t0 = side(d.face().as_inner().map(|f| f.index()));
                let t1 = side(d.rev().face().as_inner().map(|f| f.index()));
                let [a, b] = e.vertices().map(|v| v.data().grain);
                let (a, b) = (a.min(b), a.max(b));
                let triangles = if t0.is_some() { [t0, t1] } else { [t1, t0] };
                Edge { grains: [a, b], triangles }
            })
            .collect();
        let (triangles, edges) = peel_open_hull(triangles, edges, positions, radii, &merging)?;
        let tri_pore: Vec<f64> = triangles
            .iter()
            .map(|&t| pore_area(t, positions, radii, triangle_cover(t, positions, radii)))
            .collect();
        // Edges of each triangle, for the merging.
        let mut tri_edges = vec![Vec::with_capacity(3); triangles.len()];
        for (k, e) in edges.iter().enumerate() {
            for t in e.triangles.iter().flatten() {
                tri_edges[*t].push(k);
            }
        }
        let gap = |e: &Edge| edge_gap(e, positions, radii);
        let mean_r = radii.iter().sum::<f64>() / radii.len() as f64;
        let threshold = merge_fraction * mean_r * mean_r;
        let mut parent: Vec<usize> = (0..triangles.len()).collect();
        let mut pore_sum = tri_pore.clone();
        let mut order: Vec<usize> = (0..triangles.len()).collect();
        order.sort_by(|&a, &b| tri_pore[a].total_cmp(&tri_pore[b]).then(a.cmp(&b)));
        let mut merged = 0;
        // Open edges, widest first; a pore body spans at most `max_span` × r̄ (bounding-box
        // diagonal of its grain centres), so open edges cannot chain along a wall or the hull.
        let mut bbox: Vec<[f64; 4]> = triangles
            .iter()
            .map(|t| {
                t.iter().fold(
                    [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY],
                    |b, &g| {
                        let p = positions[g];
                        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]
                    },
                )
            })
            .collect();
        let span_limit = merging.max_span * mean_r;
        let mut open: Vec<(f64, usize)> = edges
            .iter()
            .enumerate()
            .filter(|(_, e)| e.triangles[1].is_some())
            .map(|(k, e)| (gap(e), k))
            .filter(|&(g, k)| {
                let [ga, gb] = edges[k].grains;
                g > merging.open_gap_fraction * 0.5 * (radii[ga] + radii[gb])
            })
            .collect();
        open.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
        for &(_, k) in &open {
            if let [Some(a), Some(b)] = edges[k].triangles {
                let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                let (p, q) = (bbox[ra], bbox[rb]);
                let union = [p[0].min(q[0]), p[1].min(q[1]), p[2].max(q[2]), p[3].max(q[3])];
                let span = (union[2] - union[0]).hypot(union[3] - union[1]);
                if ra != rb && span <= span_limit {
                    let (keep, gone) = (ra.min(rb), ra.max(rb));
                    parent[gone] = keep;
                    pore_sum[keep] += pore_sum[gone];
                    bbox[keep] = union;
                    merged += 1;
                }
            }
        }
        loop {
            let mut changed = false;
            for &t in &order {
                let root = find(&mut parent, t);
                if pore_sum[root] >= threshold {
                    continue;
                }
                let mut best: Option<(f64, usize)> = None;
                for &k in &tri_edges[t] {
                    let e = &edges[k];
                    if let [Some(a), Some(b)] = e.triangles {
                        let other = if a == t { b } else { a };
                        let other_root = find(&mut parent, other);
                        let g = gap(e);
                        if other_root != root && best.is_none_or(|(bg, _)| g > bg) {
                            best = Some((g, other_root));
                        }
                    }
                }
                if let Some((_, other_root)) = best {
                    let (keep, gone) = (root.min(other_root), root.max(other_root));
                    parent[gone] = keep;
                    pore_sum[keep] += pore_sum[gone];
                    merged += 1;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        // Domains numbered by their first triangle.
        let mut domain_of_root = vec![usize::MAX; triangles.len()];
        let mut domains: Vec<PoreDomain> = Vec::new();
        let mut tri_domain = vec![0; triangles.len()];
        for t in 0..triangles.len() {
            let root = find(&mut parent, t);
            if domain_of_root[root] == usize::MAX {
                domain_of_root[root] = domains.len();
                domains.push(PoreDomain {
                    centre: [0.0; 2],
                    area: 0.0,
                    volume: 0.0,
                    triangles: Vec::new(),
                    grains: Vec::new(),
                });
            }
            let d = domain_of_root[root];
            tri_domain[t] = d;
            domains[d].triangles.push(triangles[t]);
        }
        let mut network = PoreNetwork {
            domains,
            throats: Vec::new(),
            fluid,
            merging,
            merged_triangles: merged,
            walls: [None; 4],
        };
        // No walls yet: the exterior is shared only by `update_geometry` after `set_walls`.
        network.measure_domains(positions, radii)?;
        for e in &edges {
            let [a, b] = e.grains;
            let (domain, other) = match e.triangles {
                [Some(s), Some(t)] if tri_domain[s] == tri_domain[t] => continue,
                [Some(s), Some(t)] => {
                    let (s, t) =
                        (tri_domain[s].min(tri_domain[t]), tri_domain[s].max(tri_domain[t]));
                    (s, ThroatEnd::Domain(t))
                }
                [Some(s), None] => {
                    let inside = network.domains[tri_domain[s]].centre;
                    let side = facing_side(positions[a], positions[b], inside);
                    (tri_domain[s], ThroatEnd::Boundary(side))
                }
                _ => continue,
            };
            network.throats.push(Throat {
                grains: [a, b],
                domain,
                other,
                gap: 0.0,
                length: 0.0,
                conductance: 0.0,
            });
        }
        network.measure_throats(positions, radii)?;
        Ok(network)
    }

    /// Recomputes areas, volumes and centres of the domains for grains at `positions`; returns
    /// Σ area of the triangles and Σ area of the grains inside them [m², m²].
    fn measure_domains(
        &mut self,
        positions: &[[f64; 2]],
        radii: &[f64],
    ) -> Result<[f64; 2], Error> {
        let mut covered = [0.0; 2];
        for (d, dom) in self.domains.iter_mut().enumerate() {
            let (mut area, mut pore, mut cx, mut cy) = (0.0, 0.0, 0.0, 0.0);
            for &t in &dom.triangles {
                let v = t.map(|g| positions[g]);
                let cover = triangle_cover(t, positions, radii);
                let a = cover[0];
                covered[0] += a;
                covered[1] += cover[1];
                area += a;
                pore += pore_area(t, positions, radii, cover);
                cx += a * (v[0][0] + v[1][0] + v[2][0]) / 3.0;
                cy += a * (v[0][1] + v[1][1] + v[2][1]) / 3.0;
            }
            if !(area > 0.0 && pore > 0.0) {
                return Err(Error::InvalidInput(format!(
                    "fluid domain {d} has area {area:e} m² and pore area {pore:e} m² (grains \
                     overlap it entirely)"
                )));
            }
            dom.area = area;
            dom.volume = pore * OUT_OF_PLANE_WIDTH;
            dom.centre = [cx / area, cy / area];
            let mut grains: Vec<usize> = dom.triangles.iter().flatten().copied().collect();
            grains.sort_unstable();
            grains.dedup();
            dom.grains = grains;
        }
        Ok(covered)
    }

    /// Recomputes gaps, lengths and conductances of the throats.
    fn measure_throats(&mut self, positions: &[[f64; 2]], radii: &[f64]) -> Result<(), Error> {
        for k in 0..self.throats.len() {
            let t = self.throats[k];
            let [a, b] = t.grains;
            let gap = distance(positions[a], positions[b]) - radii[a] - radii[b];
            let centre = self.domains[t.domain].centre;
            let length = match t.other {
                ThroatEnd::Domain(o) => distance(centre, self.domains[o].centre),
                ThroatEnd::Boundary(_) => distance_to_segment(centre, positions[a], positions[b]),
            };
            if length.is_nan() || length <= 0.0 {
                return Err(Error::InvalidInput(format!(
                    "throat {k} between grains {a} and {b}: pore-centre distance {length:e} m"
                )));
            }
            let conductance = throat_conductance(&self.fluid, radii[a], radii[b], gap)?;
            self.throats[k] = Throat { gap, length, conductance, ..t };
        }
        Ok(())
    }

    /// Moves the network with the grains (same domains and throats) and returns the change of
    /// every pore volume, δV_p for Eq 11 [m³]; [`Error::NetworkInverted`] when a triangle has
    /// turned over (the network must be rebuilt).
    pub fn update_geometry(
        &mut self,
        positions: &[[f64; 2]],
        radii: &[f64],
    ) -> Result<Vec<f64>, Error> {
        let needed = self.domains.iter().flat_map(|d| d.grains.iter()).max().map_or(0, |g| g + 1);
        if positions.len() < needed || radii.len() != positions.len() {
            return Err(Error::InvalidInput(format!(
                "{} positions and {} radii for a network of {needed} grains",
                positions.len(),
                radii.len()
            )));
        }
        // The triangles are stored anticlockwise; one turned over means the grains have
        // rearranged and the domains no longer describe the pore space.
        for (d, dom) in self.domains.iter().enumerate() {
            for t in &dom.triangles {
                let v = t.map(|g| positions[g]);
                if triangle_area(v[0], v[1], v[2]) <= 0.0 {
                    return Err(Error::NetworkInverted { domain: d, grains: *t });
                }
            }
        }
        let before: Vec<f64> = self.domains.iter().map(|d| d.volume).collect();
        let covered = self.measure_domains(positions, radii)?;
        self.measure_throats(positions, radii)?;
        self.add_wall_strips(positions, radii, covered);
        Ok(self.domains.iter().zip(before).map(|(d, v)| d.volume - v).collect())
    }

    /// The fluid domains.
    pub fn domains(&self) -> &[PoreDomain] {
        &self.domains
    }
    /// The throats.
    pub fn throats(&self) -> &[Throat] {
        &self.throats
    }
    /// The fluid the conductances were computed for.
    pub fn fluid(&self) -> FluidProperties {
        self.fluid
    }
    /// How the triangles were merged.
    pub fn merging(&self) -> DomainMerging {
        self.merging
    }
    /// How many triangles were merged into a neighbour.
    pub fn merged_triangles(&self) -> usize {
        self.merged_triangles
    }
    /// Total pore volume Σ V_p [m³].
    pub fn pore_volume(&self) -> f64 {
        self.domains.iter().map(|d| d.volume).sum()
    }
    /// Total area of the domains (the convex hull of the grain centres) [m²].
    pub fn area(&self) -> f64 {
        self.domains.iter().map(|d| d.area).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn sliver(f: f64) -> DomainMerging {
        DomainMerging { sliver_fraction: f, ..DomainMerging::DEFAULT }
    }

    fn water() -> FluidProperties {
        FluidProperties::new(1e-3, 2.2e9).unwrap()
    }

    #[test]
    fn square_of_touching_disks_is_two_triangles_or_one_merged_pore() {
        let r = 0.01;
        let p = [[0.0, 0.0], [2.0 * r, 0.0], [2.0 * r, 2.0 * r], [0.0, 2.0 * r]];
        let n = PoreNetwork::new(&p, &[r; 4], water(), DomainMerging::NONE).unwrap();
        assert_eq!(n.domains().len(), 2);
        // Pore area of the square cell: 4r² − πr².
        assert!((n.pore_volume() - (4.0 - PI) * r * r).abs() < 1e-15);
        assert!((n.area() - 4.0 * r * r).abs() < 1e-15);
        let inner: Vec<_> =
            n.throats().iter().filter(|t| matches!(t.other, ThroatEnd::Domain(_))).collect();
        assert_eq!(inner.len(), 1);
        // The diagonal pair is 2√2 r apart: gap (2√2 − 2) r.
        assert!((inner[0].gap - (2.0 * 2f64.sqrt() - 2.0) * r).abs() < 1e-15);
        let sides: Vec<Side> = n
            .throats()
            .iter()
            .filter_map(|t| match t.other {
                ThroatEnd::Boundary(s) => Some(s),
                ThroatEnd::Domain(_) => None,
            })
            .collect();
        assert_eq!(sides.len(), 4);
        for s in Side::ALL {
            assert_eq!(sides.iter().filter(|&&x| x == s).count(), 1, "{s:?}");
        }
        // A threshold above both halves merges them into one domain.
        let m = PoreNetwork::new(&p, &[r; 4], water(), sliver(0.5)).unwrap();
        const { assert!(DomainMerging::DEFAULT.open_gap_fraction > 0.83) };
        assert_eq!(m.domains().len(), 1);
        assert_eq!(m.merged_triangles(), 1);
        assert!((m.pore_volume() - n.pore_volume()).abs() < 1e-18);
        // The diagonal's gap (2√2 − 2) r = 0.83 r: open above a 0.8 r threshold, not 0.9 r.
        let open = |f| DomainMerging { open_gap_fraction: f, max_span: 4.0, ..DomainMerging::NONE };
        let o = PoreNetwork::new(&p, &[r; 4], water(), open(0.8)).unwrap();
        assert_eq!(o.domains().len(), 1);
        let c = PoreNetwork::new(&p, &[r; 4], water(), open(0.9)).unwrap();
        assert_eq!(c.domains().len(), 2);
        assert!(PoreNetwork::new(&p, &[r; 4], water(), open(f64::NAN)).is_err());
    }

    #[test]
    fn moving_grains_apart_grows_the_pores_by_the_area_swept() {
        let r = 0.01;
        let p = [[0.0, 0.0], [2.0 * r, 0.0], [r, 3f64.sqrt() * r]];
        let mut n = PoreNetwork::new(&p, &[r; 3], water(), DomainMerging::NONE).unwrap();
        // Three touching equal disks: (√3 − π/2) r².
        assert!((n.pore_volume() - (3f64.sqrt() - PI / 2.0) * r * r).abs() < 1e-16);
        let s = 1.01;
        let q: Vec<[f64; 2]> = p.iter().map(|x| [x[0] * s, x[1] * s]).collect();
        let dv = n.update_geometry(&q, &[r; 3]).unwrap();
        let expected = 3f64.sqrt() * r * r * (s * s - 1.0);
        assert!((dv[0] - expected).abs() < 1e-16, "{} vs {expected}", dv[0]);
    }

    #[test]
    fn collinear_grains_and_bad_input_are_errors() {
        let r = 0.01;
        let line = [[0.0, 0.0], [2.0 * r, 0.0], [4.0 * r, 0.0]];
        assert!(PoreNetwork::new(&line, &[r; 3], water(), DomainMerging::DEFAULT).is_err());
        let p = [[0.0, 0.0], [2.0 * r, 0.0], [r, 2.0 * r]];
        assert!(PoreNetwork::new(&p, &[r, -r, r], water(), DomainMerging::DEFAULT).is_err());
        assert!(PoreNetwork::new(&p, &[r; 2], water(), DomainMerging::DEFAULT).is_err());
        assert!(PoreNetwork::new(&p, &[r; 3], water(), sliver(1.5)).is_err());
        let bad = FluidProperties { viscosity: f64::NAN, bulk_modulus: 1.0 };
        assert!(PoreNetwork::new(&p, &[r; 3], bad, DomainMerging::DEFAULT).is_err());
    }
}
