//! A geometric nested-dissection ordering (George 1973) of a pore graph from the pore
//! coordinates, for the sparse Cholesky factorisation of the flow equations.
//!
//! A set of pores is split across the middle of the longer side of its bounding box (at the
//! median if that leaves a side empty); the pores on the lower side with a neighbour on the
//! upper side form the separator. Both halves are ordered
//! recursively and the separator goes last, so eliminating a half never fills in across to the
//! other. On an L×L lattice the separators are lattice lines, which gives the optimal
//! O(N log N) fill and O(N^{3/2}) flops, and the ordering costs O(N log N) — a fraction of the
//! approximate-minimum-degree ordering the factorisation would otherwise compute.

/// Sets at or below this size are not split further (their order is kept).
const LEAF: usize = 32;

/// The graph to order: node coordinates and a CSR adjacency over nodes `0..n`.
pub(crate) struct Graph<'a> {
    /// Node x coordinates [m].
    pub(crate) x: &'a [f64],
    /// Node y coordinates [m].
    pub(crate) y: &'a [f64],
    /// Node i's neighbours are `neighbours[start[i]..start[i + 1]]`.
    pub(crate) start: &'a [usize],
    /// Neighbour lists.
    pub(crate) neighbours: &'a [u32],
}

/// The top-level split of a [`nested_dissection`] order: the order lists the `low` nodes of
/// the lower half, then the `high` nodes of the upper half, then the `separator`'s, and no
/// node of one half neighbours a node of the other.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TopSplit {
    /// Nodes of the lower half (first in the order).
    pub(crate) low: usize,
    /// Nodes of the upper half (next).
    pub(crate) high: usize,
    /// Nodes of the top separator (last).
    pub(crate) separator: usize,
}

/// A nested-dissection elimination order.
pub(crate) struct Dissection {
    /// `order[k]` is the node eliminated k-th.
    pub(crate) order: Vec<u32>,
    /// The top-level split (`None` when the graph is a single leaf set).
    pub(crate) top: Option<TopSplit>,
}

/// The elimination order of `graph`.
pub(crate) fn nested_dissection(graph: &Graph) -> Dissection {
    let n = graph.x.len();
    let mut nodes: Vec<u32> = (0..n as u32).collect();
    let mut order = Vec::with_capacity(n);
    // Per node: the split that last labelled it and on which side (upper = odd).
    let mut label = vec![0u64; n];
    let mut splits = 0u64;
    let bounds = |c: &[f64]| {
        c.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)))
    };
    let (bx, by) = (bounds(graph.x), bounds(graph.y));
    let mut work =
        Work { graph, label: &mut label, splits: &mut splits, order: &mut order, top: None };
    work.dissect(&mut nodes, [bx.0, bx.1, by.0, by.1]);
    let top = work.top;
    Dissection { order, top }
}

/// The state of one ordering.
struct Work<'g, 'a> {
    graph: &'g Graph<'a>,
    label: &'g mut [u64],
    splits: &'g mut u64,
    order: &'g mut Vec<u32>,
    /// The first (top-level) split, once made.
    top: Option<TopSplit>,
}

impl Work<'_, '_> {
    /// Orders `nodes`, which lie in the box [x₀, x₁] × [y₀, y₁].
    fn dissect(&mut self, nodes: &mut [u32], [x0, x1, y0, y1]: [f64; 4]) {
        if nodes.len() <= LEAF {
            self.order.extend_from_slice(nodes);
            return;
        }
        // Bisect the longer side of the box at its middle (a linear partition); if that leaves a
        // side empty (clustered coordinates), split at the median instead.
        let along_x = x1 - x0 >= y1 - y0;
        let coordinate = if along_x { self.graph.x } else { self.graph.y };
        let middle = if along_x { 0.5 * (x0 + x1) } else { 0.5 * (y0 + y1) };
        let mut half = 0;
        for k in 0..nodes.len() {
            if coordinate[nodes[k] as usize] < middle {
                nodes.swap(half, k);
                half += 1;
            }
        }
        let (mut low_box, mut high_box) = ([x0, x1, y0, y1], [x0, x1, y0, y1]);
        let side = if along_x { 0 } else { 2 };
        if half == 0 || half == nodes.len() {
            half = nodes.len() / 2;
            nodes.select_nth_unstable_by(half, |&a, &b| {
                coordinate[a as usize].total_cmp(&coordinate[b as usize]).then(a.cmp(&b))
            });
            let at = coordinate[nodes[half] as usize];
            (low_box[side + 1], high_box[side]) = (at, at);
        } else {
            (low_box[side + 1], high_box[side]) = (middle, middle);
        }
        *self.splits += 1;
        let (lower, upper) = (2 * *self.splits, 2 * *self.splits + 1);
        let (low, high) = nodes.split_at_mut(half);
        for &i in low.iter() {
            self.label[i as usize] = lower;
        }
        for &i in high.iter() {
            self.label[i as usize] = upper;
        }
        // Separator: lower-side nodes with an upper-side neighbour, moved to the end of `low`.
        let mut kept = 0;
        for k in 0..low.len() {
            let i = low[k] as usize;
            let g = self.graph;
            let on_the_cut = g.neighbours[g.start[i]..g.start[i + 1]]
                .iter()
                .any(|&j| self.label[j as usize] == upper);
            if !on_the_cut {
                low.swap(kept, k);
                kept += 1;
            }
        }
        let (inner, separator) = low.split_at_mut(kept);
        if *self.splits == 1 {
            self.top =
                Some(TopSplit { low: inner.len(), high: high.len(), separator: separator.len() });
        }
        self.dissect(inner, low_box);
        self.dissect(high, high_box);
        self.order.extend_from_slice(separator);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An L×L lattice graph with unit spacing.
    fn lattice(size: usize) -> (Vec<f64>, Vec<f64>, Vec<usize>, Vec<u32>) {
        let (mut x, mut y, mut start, mut neighbours) =
            (Vec::new(), Vec::new(), vec![0], Vec::new());
        for j in 0..size {
            for i in 0..size {
                x.push(i as f64);
                y.push(j as f64);
                for (di, dj) in [(-1i64, 0i64), (1, 0), (0, -1), (0, 1)] {
                    let (a, b) = (i as i64 + di, j as i64 + dj);
                    if (0..size as i64).contains(&a) && (0..size as i64).contains(&b) {
                        neighbours.push((b as usize * size + a as usize) as u32);
                    }
                }
                start.push(neighbours.len());
            }
        }
        (x, y, start, neighbours)
    }

    #[test]
    fn the_order_is_a_permutation_and_the_last_separator_is_a_lattice_line() {
        let size = 40;
        let (x, y, start, neighbours) = lattice(size);
        let Dissection { order, top } =
            nested_dissection(&Graph { x: &x, y: &y, start: &start, neighbours: &neighbours });
        let top = top.unwrap();
        assert_eq!((top.low, top.high, top.separator), (19 * size, 20 * size, size));
        let mut seen = vec![false; size * size];
        for &i in &order {
            assert!(!seen[i as usize]);
            seen[i as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
        // The top-level separator (the last `size` nodes) is the column x = 19.
        assert!(order[order.len() - size..].iter().all(|&i| x[i as usize] == 19.0));
    }
}
