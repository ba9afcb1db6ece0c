//! The invasion front of a drainage-type run: the set of throats with one gas end whose
//! meniscus may move, with O(1) insertion and removal and a deterministic order.

pub(crate) struct Front {
    /// The throats, in insertion order (removal moves the last into the gap).
    pub(crate) throats: Vec<u32>,
    /// Each throat's position in `throats`, `u32::MAX` when absent.
    slot: Vec<u32>,
}

impl Front {
    /// The front holding `throats` in this order, of a network with `m` throats.
    pub(crate) fn from_throats(throats: Vec<u32>, m: usize) -> Self {
        let mut slot = vec![u32::MAX; m];
        for (k, &t) in throats.iter().enumerate() {
            slot[t as usize] = k as u32;
        }
        Front { throats, slot }
    }
    /// Adds throat `t` (nothing if present).
    pub(crate) fn insert(&mut self, t: usize) {
        if self.slot[t] == u32::MAX {
            self.slot[t] = self.throats.len() as u32;
            self.throats.push(t as u32);
        }
    }
    /// Removes throat `t` (nothing if absent).
    pub(crate) fn remove(&mut self, t: usize) {
        let k = self.slot[t];
        if k != u32::MAX {
            self.throats.swap_remove(k as usize);
            if let Some(&moved) = self.throats.get(k as usize) {
                self.slot[moved as usize] = k;
            }
            self.slot[t] = u32::MAX;
        }
    }
}
