//! Disjoint sets with union by rank and path halving (near-constant O(α(N)) per operation),
//! each set carrying whether it touches the outlet.

/// The outlet flag in [`UnionFind::meta`]; the low bits hold the union rank (≤ 32).
const OUTLET: u8 = 0x80;

/// Disjoint sets over `0..n`.
#[derive(Clone)]
pub(crate) struct UnionFind {
    parent: Vec<u32>,
    /// Per root: union rank in the low bits, [`OUTLET`] if the set touches the outlet.
    meta: Vec<u8>,
}

impl UnionFind {
    /// `n` singleton sets; set `p` touches the outlet when `outlet(p)`.
    pub(crate) fn new(n: usize, outlet: impl Fn(usize) -> bool) -> Self {
        UnionFind {
            parent: (0..n as u32).collect(),
            meta: (0..n).map(|p| if outlet(p) { OUTLET } else { 0 }).collect(),
        }
    }

    /// `n` singleton sets; the sets of the pores in `outlets` touch the outlet.
    pub(crate) fn with_outlets(n: usize, outlets: &[usize]) -> Self {
        let mut meta = vec![0; n];
        for &p in outlets {
            meta[p] = OUTLET;
        }
        UnionFind { parent: (0..n as u32).collect(), meta }
    }

    /// The representative of `p`'s set.
    #[inline]
    pub(crate) fn find(&mut self, p: usize) -> usize {
        let mut p = p as u32;
        loop {
            let up = self.parent[p as usize];
            if up == p {
                return p as usize;
            }
            let grand = self.parent[up as usize];
            self.parent[p as usize] = grand;
            p = grand;
        }
    }

    /// Merges the sets of `a` and `b`.
    pub(crate) fn union(&mut self, a: usize, b: usize) {
        let ra = self.find(a);
        self.join(ra, b);
    }

    /// Merges the set whose representative is `root` with the set of `b`; returns the
    /// representative of the merged set.
    #[inline]
    pub(crate) fn join(&mut self, root: usize, b: usize) -> usize {
        let (mut ra, mut rb) = (root, self.find(b));
        if ra == rb {
            return ra;
        }
        let (ma, mb) = (self.meta[ra], self.meta[rb]);
        if ma & !OUTLET < mb & !OUTLET {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb] = ra as u32;
        let rank = (ma & !OUTLET).max(mb & !OUTLET) + u8::from(ma & !OUTLET == mb & !OUTLET);
        self.meta[ra] = rank | ((ma | mb) & OUTLET);
        ra
    }

    /// Whether the set whose representative is `root` touches the outlet.
    pub(crate) fn root_touches_outlet(&self, root: usize) -> bool {
        self.meta[root] & OUTLET != 0
    }

    /// Whether `p`'s set touches the outlet.
    pub(crate) fn touches_outlet(&mut self, p: usize) -> bool {
        let r = self.find(p);
        self.meta[r] & OUTLET != 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outlet_flag_spreads_through_unions() {
        let mut uf = UnionFind::new(5, |p| p == 4);
        assert!(UnionFind::with_outlets(5, &[4]).touches_outlet(4));
        uf.union(0, 1);
        uf.union(2, 3);
        assert!(!uf.touches_outlet(0));
        uf.union(3, 4);
        assert!(uf.touches_outlet(2));
        assert!(!uf.touches_outlet(1));
        assert_eq!(uf.find(2), uf.find(4));
        let root = uf.find(1);
        let merged = uf.join(root, 2);
        assert!(uf.root_touches_outlet(merged) && uf.touches_outlet(0));
    }

    #[test]
    fn a_long_chain_stays_one_set_with_a_small_rank() {
        let n = 1 << 12;
        let mut uf = UnionFind::new(n, |p| p == 0);
        for p in 1..n {
            uf.union(p - 1, p);
        }
        assert!((0..n).all(|p| uf.touches_outlet(p)));
        let root = uf.find(n - 1);
        assert!(uf.meta[root] & !OUTLET <= 12);
    }
}
