//! Disjoint sets with union by rank and path halving (near-constant O(α(N)) per operation),
//! each set carrying whether it touches the outlet.

/// A link word is a root's when this bit is set; otherwise it is the parent's index.
const ROOT: u32 = 1 << 31;

/// In a root's word: the set touches the outlet. The low byte holds the union rank (≤ 32).
const OUTLET: u32 = 1 << 30;

/// The union rank in a root's word.
const RANK: u32 = 0xff;

/// Disjoint sets over `0..n` (n < 2³⁰): one word per element, its parent's index or, for a
/// root, [`ROOT`] with the outlet flag and the union rank, so a find and a join read one
/// array.
#[derive(Clone)]
pub(crate) struct UnionFind {
    link: Vec<u32>,
}

impl UnionFind {
    /// `n` singleton sets; set `p` touches the outlet when `outlet(p)`.
    pub(crate) fn new(n: usize, outlet: impl Fn(usize) -> bool) -> Self {
        UnionFind { link: (0..n).map(|p| if outlet(p) { ROOT | OUTLET } else { ROOT }).collect() }
    }

    /// `n` singleton sets; the sets of the pores in `outlets` touch the outlet.
    pub(crate) fn with_outlets(n: usize, outlets: &[usize]) -> Self {
        let mut link = vec![ROOT; n];
        for &p in outlets {
            link[p] = ROOT | OUTLET;
        }
        UnionFind { link }
    }

    /// The representative of `p`'s set (path halving).
    #[inline]
    pub(crate) fn find(&mut self, p: usize) -> usize {
        let mut p = p;
        loop {
            let up = self.link[p];
            if up & ROOT != 0 {
                return p;
            }
            let grand = self.link[up as usize];
            if grand & ROOT != 0 {
                return up as usize;
            }
            self.link[p] = grand;
            p = grand as usize;
        }
    }

    /// Merges the sets of `a` and `b`.
    pub(crate) fn union(&mut self, a: usize, b: usize) {
        let ra = self.find(a);
        self.join(ra, b);
    }

    /// Merges the set whose representative is `root` with the set of `b` (union by rank);
    /// returns the representative of the merged set.
    #[inline]
    pub(crate) fn join(&mut self, root: usize, b: usize) -> usize {
        let (mut ra, mut rb) = (root, self.find(b));
        if ra == rb {
            return ra;
        }
        let (ma, mb) = (self.link[ra], self.link[rb]);
        if ma & RANK < mb & RANK {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.link[rb] = ra as u32;
        let rank = (ma & RANK).max(mb & RANK) + u32::from(ma & RANK == mb & RANK);
        self.link[ra] = ROOT | rank | ((ma | mb) & OUTLET);
        ra
    }

    /// Whether the set whose representative is `root` touches the outlet.
    pub(crate) fn root_touches_outlet(&self, root: usize) -> bool {
        self.link[root] & OUTLET != 0
    }

    /// Whether `p`'s set touches the outlet.
    pub(crate) fn touches_outlet(&mut self, p: usize) -> bool {
        let r = self.find(p);
        self.link[r] & OUTLET != 0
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
        assert!(uf.link[root] & RANK <= 12);
    }
}
