//! Area of the part of a disk inside a triangle (or any simple polygon), exact: the sum over
//! the edges of the signed area of disk ∩ (centre, edge) triangles, each split where the edge
//! crosses the circle into straight pieces (inside) and circular sectors (outside); and the
//! lens where two disks overlap.

/// Signed area of disk(0, r) ∩ triangle(0, p, q): positive when p → q turns anticlockwise.
fn centred_wedge_area(p: [f64; 2], q: [f64; 2], r: f64) -> f64 {
    if p == [0.0; 2] || q == [0.0; 2] {
        // An edge from the centre (a grain's own corner): the wedge has no area.
        return 0.0;
    }
    let d = [q[0] - p[0], q[1] - p[1]];
    let a = d[0] * d[0] + d[1] * d[1];
    if a == 0.0 {
        return 0.0;
    }
    let b = p[0] * d[0] + p[1] * d[1];
    let c = p[0] * p[0] + p[1] * p[1] - r * r;
    let mut cuts = [0.0, 1.0, 1.0, 1.0];
    let mut count = 1;
    let disc = b * b - a * c;
    if disc > 0.0 {
        let s = disc.sqrt();
        for t in [(-b - s) / a, (-b + s) / a] {
            if t > 0.0 && t < 1.0 {
                cuts[count] = t;
                count += 1;
            }
        }
    }
    cuts[count] = 1.0;
    let at = |t: f64| [p[0] + t * d[0], p[1] + t * d[1]];
    let mut area = 0.0;
    for k in 0..count {
        let (s, e) = (at(cuts[k]), at(cuts[k + 1]));
        let m = at(0.5 * (cuts[k] + cuts[k + 1]));
        let cross = s[0] * e[1] - s[1] * e[0];
        if m[0] * m[0] + m[1] * m[1] < r * r {
            area += 0.5 * cross;
        } else {
            let dot = s[0] * e[0] + s[1] * e[1];
            area += 0.5 * r * r * cross.atan2(dot);
        }
    }
    area
}

/// Area of the disk of `centre` [m] and `radius` [m] inside the polygon `vertices` [m] (either
/// orientation) [m²].
pub(crate) fn disk_polygon_area(centre: [f64; 2], radius: f64, vertices: &[[f64; 2]]) -> f64 {
    let n = vertices.len();
    let rel = |k: usize| [vertices[k % n][0] - centre[0], vertices[k % n][1] - centre[1]];
    let sum: f64 = (0..n).map(|k| centred_wedge_area(rel(k), rel(k + 1), radius)).sum();
    sum.abs()
}

/// Area of the lens where two disks of radii `r1`, `r2` [m] at centre distance `d` [m] overlap
/// (0 when apart) [m²].
pub(crate) fn lens_area(r1: f64, r2: f64, d: f64) -> f64 {
    if d >= r1 + r2 {
        return 0.0;
    }
    let (small, large) = (r1.min(r2), r1.max(r2));
    if d <= large - small {
        return std::f64::consts::PI * small * small;
    }
    // Two circular segments cut by the common chord.
    let segment = |r: f64, other: f64| {
        let half_angle = ((d * d + r * r - other * other) / (2.0 * d * r)).clamp(-1.0, 1.0).acos();
        r * r * (half_angle - half_angle.sin() * half_angle.cos())
    };
    segment(r1, r2) + segment(r2, r1)
}

/// Signed area of a triangle, positive when anticlockwise [m²].
pub(crate) fn triangle_area(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn lens_of_two_overlapping_disks() {
        // Equal disks at d = r: twice the segment of half-angle 60°, 2 r² (π/3 − √3/4).
        let r = 0.01;
        let exact = 2.0 * r * r * (PI / 3.0 - 3f64.sqrt() / 4.0);
        assert!((lens_area(r, r, r) / exact - 1.0).abs() < 1e-12);
        assert!(lens_area(r, r, 2.0 * r) == 0.0);
        assert!((lens_area(r, 3.0 * r, 1.5 * r) - PI * r * r).abs() < 1e-15);
        // A quadrature of the overlap of r and 1.5 r at d = 2 r.
        let (r2, d) = (1.5 * r, 2.0 * r);
        let n = 4000;
        let h = 2.0 * r / n as f64;
        let mut q = 0.0;
        for i in 0..n {
            let x = -r + (i as f64 + 0.5) * h;
            let y1 = (r * r - x * x).sqrt();
            let y2 = (r2 * r2 - (x - d) * (x - d)).max(0.0).sqrt();
            q += 2.0 * y1.min(y2) * h;
        }
        assert!((lens_area(r, r2, d) / q - 1.0).abs() < 1e-4, "{} vs {q}", lens_area(r, r2, d));
    }

    #[test]
    fn small_disk_at_a_vertex_is_a_sector() {
        // Right angle at the origin: a quarter disk.
        let t = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        let a = disk_polygon_area([0.0, 0.0], 0.5, &t);
        assert!((a - PI * 0.25 / 4.0).abs() < 1e-15);
        // Reversed orientation gives the same area.
        let b = disk_polygon_area([0.0, 0.0], 0.5, &[t[0], t[2], t[1]]);
        assert!((a - b).abs() < 1e-15);
    }

    #[test]
    fn large_disk_covers_the_triangle_and_partial_cases_match_quadrature() {
        let t = [[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]];
        let full = triangle_area(t[0], t[1], t[2]);
        assert!((disk_polygon_area([0.0, 0.0], 5.0, &t) - full).abs() < 1e-14);
        // Disk at a vertex reaching past the opposite edge, and a disk centred outside.
        for &(c, r) in &[([0.0, 0.0], 0.85), ([0.5, -0.2], 0.5), ([0.4, 0.3], 0.35)] {
            let n = 2000;
            let mut inside = 0usize;
            for i in 0..n {
                for j in 0..n {
                    let x = -0.5 + 2.0 * (i as f64 + 0.5) / n as f64;
                    let y = -0.5 + 2.0 * (j as f64 + 0.5) / n as f64;
                    let in_disk = (x - c[0]).powi(2) + (y - c[1]).powi(2) < r * r;
                    let in_tri = triangle_area(t[0], t[1], [x, y]) >= 0.0
                        && triangle_area(t[1], t[2], [x, y]) >= 0.0
                        && triangle_area(t[2], t[0], [x, y]) >= 0.0;
                    inside += usize::from(in_disk && in_tri);
                }
            }
            let quad = inside as f64 * 4.0 / (n * n) as f64;
            let exact = disk_polygon_area(c, r, &t);
            assert!((quad - exact).abs() < 2e-3, "{c:?} {r}: {quad} vs {exact}");
        }
    }
}
