//! Forces of the pore fluid on the grains and walls (seed L148–150, Fig 70), and the mean pore
//! pressure around each grain that compresses it (Eq 10).
//!
//! A domain's pressure p acts on the arc of each of its grains inside each of its triangles. For
//! a grain of radius r whose arc runs anticlockwise from direction θ₁ to θ₂ (the two triangle
//! edges at its centre) the force is
//!
//! ```text
//! F = −p w r ∫ n dθ = −p w r (sin θ₂ − sin θ₁, cos θ₁ − cos θ₂)
//! ```
//!
//! along the bisector of the arc, through the grain centre (no torque). The report directs the
//! force "from the centre of the fluid domain to the grain centre" (L149); the two agree for a
//! symmetric domain, but only the arc resultant sums to zero around a grain in a uniform
//! pressure, so only it leaves a grain at rest in a fluid at rest (docs/grain-dem-fluids.md).
//!
//! Outside the domains (between the pack and the walls, and in peeled space) there is fluid too:
//! a grain on the boundary of the network feels, on the rest of its surface, the mean pressure
//! p_ext of the domains whose boundary edges it is on. As the arcs close the circle,
//! F = −Σ_t (p_t − p_ext) w r ∫_t n dθ. The walls feel the pressure of the boundary domains
//! facing them.

use crate::{OUT_OF_PLANE_WIDTH, PoreNetwork, ThroatEnd};

fn unit(from: [f64; 2], to: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
    let d = dx.hypot(dy);
    [dx / d, dy / d]
}

/// Pressure forces of the fluid on every grain, by grain index (`positions.len()` entries)
/// [N]: the arc integrals above, triangle by triangle, against the outside pressure of
/// boundary grains.
pub fn grain_pressure_forces(
    network: &PoreNetwork,
    pressure: &[f64],
    positions: &[[f64; 2]],
    radii: &[f64],
) -> Vec<[f64; 2]> {
    let n = positions.len();
    let (mut outside, mut count) = (vec![0.0; n], vec![0u32; n]);
    for t in network.throats() {
        if let ThroatEnd::Boundary(_) = t.other {
            for g in t.grains {
                outside[g] += pressure[t.domain];
                count[g] += 1;
            }
        }
    }
    for (p, &c) in outside.iter_mut().zip(&count) {
        if c > 0 {
            *p /= f64::from(c);
        }
    }
    let mut force = vec![[0.0; 2]; n];
    for (dom, &p) in network.domains().iter().zip(pressure) {
        for t in &dom.triangles {
            for c in 0..3 {
                let (g, next, prev) = (t[c], t[(c + 1) % 3], t[(c + 2) % 3]);
                // Anticlockwise triangle: the arc inside runs from the edge to `next` to the
                // edge to `prev`.
                let e1 = unit(positions[g], positions[next]);
                let e2 = unit(positions[g], positions[prev]);
                let s = (p - outside[g]) * OUT_OF_PLANE_WIDTH * radii[g];
                force[g][0] -= s * (e2[1] - e1[1]);
                force[g][1] -= s * (e1[0] - e2[0]);
            }
        }
    }
    force
}

/// The fluid pressure on each wall in [`crate::Side::ALL`] order: the mean pressure of the
/// boundary domains facing it, weighted by the length of their edges projected on it (None
/// when no domain faces it) [Pa].
pub fn wall_pressures(
    network: &PoreNetwork,
    pressure: &[f64],
    positions: &[[f64; 2]],
) -> [Option<f64>; 4] {
    let (mut sum, mut length) = ([0.0; 4], [0.0; 4]);
    for t in network.throats() {
        let ThroatEnd::Boundary(side) = t.other else { continue };
        let [a, b] = t.grains;
        let (dx, dy) = (positions[b][0] - positions[a][0], positions[b][1] - positions[a][1]);
        let n = side.outward_normal();
        let projected = (dx * n[1] - dy * n[0]).abs();
        sum[side.index()] += pressure[t.domain] * projected;
        length[side.index()] += projected;
    }
    std::array::from_fn(|k| (length[k] > 0.0).then(|| sum[k] / length[k]))
}

/// Interior angle at corner `c` of an anticlockwise triangle `t` [rad].
fn corner_angle(t: [usize; 3], c: usize, positions: &[[f64; 2]]) -> f64 {
    let (g, next, prev) = (t[c], t[(c + 1) % 3], t[(c + 2) % 3]);
    let e1 = unit(positions[g], positions[next]);
    let e2 = unit(positions[g], positions[prev]);
    (e1[0] * e2[1] - e1[1] * e2[0]).atan2(e1[0] * e2[0] + e1[1] * e2[1])
}

/// Eq 10's p for each grain: the mean pressure of the domains around it weighted by the angle
/// each spans at the grain centre (0 for a grain in no domain), by grain index [Pa].
pub fn mean_pressure_around_grains(
    network: &PoreNetwork,
    pressure: &[f64],
    positions: &[[f64; 2]],
) -> Vec<f64> {
    let n = positions.len();
    let (mut sum, mut angle) = (vec![0.0; n], vec![0.0; n]);
    for (dom, &p) in network.domains().iter().zip(pressure) {
        for &t in &dom.triangles {
            for c in 0..3 {
                let a = corner_angle(t, c, positions);
                sum[t[c]] += a * p;
                angle[t[c]] += a;
            }
        }
    }
    sum.iter().zip(&angle).map(|(s, &a)| if a > 0.0 { s / a } else { 0.0 }).collect()
}

/// Storage of each domain from the compression of its grains (Eq 10), ∂V_p/∂p at a uniform
/// pressure: Σ_g r_g α_g w · r_g/(3K_s), the grain's perimeter inside the domain times its
/// radius change per pascal [m³/Pa]. Added to V_p/K_f it makes Eq 10 implicit with the
/// pressure (the lagged radius update is unstable once (2/3)(K_f/K_s)(1 − φ)/φ > 1).
pub fn grain_compression_storage(
    network: &PoreNetwork,
    positions: &[[f64; 2]],
    radii: &[f64],
    solid_bulk_modulus: f64,
) -> Vec<f64> {
    network
        .domains()
        .iter()
        .map(|dom| {
            let mut s = 0.0;
            for &t in &dom.triangles {
                for c in 0..3 {
                    let r = radii[t[c]];
                    s += r * corner_angle(t, c, positions) * OUT_OF_PLANE_WIDTH * r
                        / (3.0 * solid_bulk_modulus);
                }
            }
            s
        })
        .collect()
}
