//! A min-priority queue over distinct integer ranks 0..n: a 64-ary hierarchy of bit sets,
//! `DEPTH` levels deep (4 levels hold 2²⁴ ranks, 6 any u32 rank), so insert, remove and pop-min
//! touch one word per level with no search — much kinder to the cache than a binary heap for
//! the invasion front. The depth is a constant so that the level loops unroll.

/// Ranks a queue of depth 4 holds: 64⁴.
pub(crate) const DEPTH_4_RANKS: usize = 1 << 24;

/// The set of queued ranks.
pub(crate) struct RankQueue<const DEPTH: usize> {
    /// `levels[0]` holds one bit per rank, each higher level one bit per non-empty word below;
    /// the last level is a single word.
    levels: [Vec<u64>; DEPTH],
}

impl<const DEPTH: usize> RankQueue<DEPTH> {
    /// An empty queue for ranks `0..n` (n ≤ 64^DEPTH).
    pub(crate) fn new(n: usize) -> Self {
        debug_assert!(DEPTH >= 6 || n <= 1 << (6 * DEPTH));
        let mut words = n.div_ceil(64).max(1);
        let levels = std::array::from_fn(|_| {
            let level = vec![0u64; words];
            words = words.div_ceil(64);
            level
        });
        RankQueue { levels }
    }

    /// Queues `rank` (a no-op if queued already).
    #[inline]
    pub(crate) fn insert(&mut self, rank: usize) {
        let mut i = rank;
        for level in &mut self.levels {
            let word = &mut level[i >> 6];
            let was = *word;
            *word = was | (1 << (i & 63));
            if was != 0 {
                return;
            }
            i >>= 6;
        }
    }

    /// Unqueues `rank` (a no-op if it is not queued).
    #[inline]
    pub(crate) fn remove(&mut self, rank: usize) {
        let mut i = rank;
        for level in &mut self.levels {
            let word = &mut level[i >> 6];
            *word &= !(1 << (i & 63));
            if *word != 0 {
                return;
            }
            i >>= 6;
        }
    }

    /// The smallest queued rank, left in the queue.
    #[inline]
    pub(crate) fn min(&self) -> Option<usize> {
        if self.levels[DEPTH - 1][0] == 0 {
            return None;
        }
        let mut i = 0;
        for level in self.levels.iter().rev() {
            i = (i << 6) | level[i].trailing_zeros() as usize;
        }
        Some(i)
    }

    /// Removes and returns the smallest queued rank.
    #[cfg(test)]
    pub(crate) fn pop_min(&mut self) -> Option<usize> {
        let i = self.min()?;
        self.remove(i);
        Some(i)
    }

    /// The queued ranks `64 w .. 64 w + 64` as the bits of one word.
    #[inline]
    pub(crate) fn word(&self, w: usize) -> u64 {
        self.levels[0][w]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Inserts, removals and pops agree with a sorted set.
        #[test]
        fn behaves_like_a_sorted_set(
            ops in proptest::collection::vec((0usize..300_000, 0u8..3), 0..400)
        ) {
            let mut q = RankQueue::<4>::new(300_000);
            let mut set = std::collections::BTreeSet::new();
            for &(r, op) in &ops {
                match op {
                    0 => {
                        q.insert(r);
                        set.insert(r);
                    }
                    1 => {
                        q.remove(r);
                        set.remove(&r);
                        if let Some(&near) = set.range(r..).next() {
                            q.remove(near);
                            set.remove(&near);
                        }
                    }
                    _ => prop_assert_eq!(q.pop_min(), set.pop_first()),
                }
            }
            while let Some(r) = set.pop_first() {
                prop_assert_eq!(q.pop_min(), Some(r));
            }
            prop_assert_eq!(q.pop_min(), None);
        }
    }

    #[test]
    fn small_and_single_word_queues() {
        for n in [2usize, 63, 64, 65, 4096, 4097] {
            let mut q = RankQueue::<6>::new(n);
            q.insert(n - 1);
            q.insert(0);
            q.remove(0);
            assert_eq!(q.pop_min(), Some(n - 1));
            assert_eq!(q.pop_min(), None);
        }
    }
}
