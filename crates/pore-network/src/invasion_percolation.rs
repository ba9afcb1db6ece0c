//! Quasi-static invasion percolation (Wilkinson & Willemsen 1983; the Ca → 0 limit, L576), with
//! and without trapping, in O(N log N).
//!
//! The front is a priority queue of throats keyed by entry pressure 2γ/r, ties broken by the
//! lower throat index. No full sort is made: a counting pass on the entry pressures' bits puts
//! the throats into about M/4 buckets and gives each a *slot* (a bucket's slots consecutive, in
//! throat order; O(M), on two rayon tasks), each pore's throats are listed with their slots,
//! the queue holds exactly the front throats' slots in a 64-ary bit-set hierarchy (invading a
//! pore queues its throats to water and unqueues its throats to gas), and a pop settles the
//! order among the queued slots of the lowest bucket by (entry-pressure bits, throat index).
//! Trapping uses the fact that a trapped water cluster is enclosed by gas: the non-trapping
//! sequence restricted to untrapped pores *is* the trapping sequence. So the non-trapping invasion
//! runs first, logging each step's water neighbours, and a union-find pass run backwards over that
//! log marks the pores whose water cluster had lost the outlet when they were reached (O(N α(N)),
//! no search per step); the same pass collects the trapped clusters.

use crate::rank_queue::{DEPTH_4_RANKS, RankQueue};
use crate::union_find::UnionFind;
use crate::{Error, Network};
use std::sync::atomic::{AtomicU32, Ordering};

/// When an invasion stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StopAt {
    /// When the first outlet pore is invaded.
    Breakthrough,
    /// When the gas saturation (invaded pore volume over total, inlet pores included) first
    /// reaches this value [-].
    Saturation(f64),
    /// When no invadable pore is left.
    All,
}

/// Options of [`invade`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InvasionOptions {
    /// Whether water clusters cut off from the outlet become uninvadable.
    pub trapping: bool,
    /// The stop rule.
    pub stop: StopAt,
}

/// One invaded pore.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InvasionStep {
    /// 1-based step number (the inlet pores are step 0 and not listed).
    pub step: usize,
    /// The pore invaded.
    pub pore: usize,
    /// The throat it was invaded through.
    pub throat: usize,
    /// The throat's entry pressure 2γ/r [Pa].
    pub entry_pressure: f64,
}

/// The marker in [`Invasion::pore_step`] of a pore that stays water-filled.
pub const NOT_INVADED: u32 = u32::MAX;

/// The result of [`invade`].
#[derive(Debug, Clone, PartialEq)]
pub struct Invasion {
    /// The invaded pores in order.
    pub steps: Vec<InvasionStep>,
    /// The step at which an outlet pore was first invaded (0 if an inlet pore is an outlet).
    pub breakthrough: Option<usize>,
    /// Per pore: the step it was invaded at, 0 for inlet pores, [`NOT_INVADED`] for water.
    pub pore_step: Vec<u32>,
    /// Water clusters of the final state that do not reach the outlet (sorted pore lists).
    pub trapped_clusters: Vec<Vec<usize>>,
    /// Drainage curve: (capillary pressure = running maximum of the entry pressures [Pa], gas
    /// saturation [-]) after each step, starting from (0, inlet saturation).
    pub capillary_pressure_saturation: Vec<(f64, f64)>,
}

impl Invasion {
    /// Whether `pore` holds gas at the end.
    pub fn is_invaded(&self, pore: usize) -> bool {
        self.pore_step[pore] != NOT_INVADED
    }
    /// Final gas saturation [-].
    pub fn saturation(&self) -> f64 {
        self.capillary_pressure_saturation.last().map_or(0.0, |p| p.1)
    }
}

/// Per pore, its (throat slot, neighbouring pore) pairs in one compact array, so that invading
/// a pore reads one short run of memory instead of the throat adjacency and then the scattered
/// slots of its throats. When no pore has more than [`MAX_STRIDE`] throats the rows have a
/// fixed stride (the largest degree, short rows padded), so a row's place is a
/// multiplication rather than a load of its offset on the pop's dependent chain. A padding
/// entry is (M, N): slot M is never queued and the sequence's state of pore N is gas, so it
/// takes the branch that unqueues (a no-op) without a test of its own.
struct SlotAdjacency {
    /// Entries per row when the stride is fixed, 0 for offset rows.
    stride: usize,
    /// Offsets into `entries`, one per pore plus one (empty when the stride is fixed).
    start: Vec<u32>,
    /// (slot, neighbour) pairs grouped by pore, in the network's adjacency order.
    entries: Vec<(u32, u32)>,
}

/// The largest degree for which [`SlotAdjacency`] rows have a fixed stride.
const MAX_STRIDE: usize = 8;

impl SlotAdjacency {
    /// Built from the network's adjacency and each throat's slot (`slot` empty when the
    /// network has no throats).
    fn new(network: &Network, slot: &[u32]) -> Self {
        let n = network.pore_count();
        let degree = (0..n).map(|p| network.adjacency(p).len()).max().unwrap_or(0);
        // Fixed rows when the padding at most doubles the entries; the two halves of the
        // rows are filled by two rayon tasks.
        if (1..=MAX_STRIDE).contains(&degree) && n * degree <= 4 * slot.len() {
            let mut entries = vec![(slot.len() as u32, n as u32); n * degree];
            let fill = |first: usize, rows: &mut [(u32, u32)]| {
                for (k, row) in rows.chunks_exact_mut(degree).enumerate() {
                    for (e, &(t, q)) in row.iter_mut().zip(network.adjacency(first + k)) {
                        *e = (slot[t as usize], q);
                    }
                }
            };
            let (low, high) = entries.split_at_mut(n / 2 * degree);
            rayon::join(|| fill(0, low), || fill(n / 2, high));
            return SlotAdjacency { stride: degree, start: Vec::new(), entries };
        }
        let mut start = Vec::with_capacity(n + 1);
        let mut entries = Vec::with_capacity(2 * slot.len());
        start.push(0);
        for p in 0..n {
            entries.extend(network.adjacency(p).iter().map(|&(t, q)| (slot[t as usize], q)));
            start.push(entries.len() as u32);
        }
        SlotAdjacency { stride: 0, start, entries }
    }

    /// The (slot, neighbour) pairs of `pore`, possibly followed by padding entries (M, N).
    #[inline]
    fn of(&self, pore: usize) -> &[(u32, u32)] {
        if self.stride != 0 {
            &self.entries[pore * self.stride..(pore + 1) * self.stride]
        } else {
            &self.entries[self.start[pore] as usize..self.start[pore + 1] as usize]
        }
    }
}

/// The front's order of the throats: throats are grouped into buckets of nearby entry
/// pressures, each throat has a *slot* (its bucket's slots are consecutive, in throat order),
/// and the queue pops the lowest queued slot of the lowest bucket and settles the order inside
/// that bucket by (entry-pressure bits, throat index) at pop time. So no full sort is made.
///
/// Positive floats order as their bits, so the keys are the entry pressures' bit patterns; a
/// counting pass over about M/4 buckets by the leading bits of (key − min key) gives the slots
/// (stably, so equal keys stay in throat order). Expected O(M); a bucket of more than 64
/// throats (a degenerate spread, e.g. all apertures equal) is sorted at once and split into
/// single slots, O(M log M) at worst, so a pop never scans more than two queue words.
struct Slots<'a> {
    /// Throat apertures [m] (a key is recomputed from them, not stored).
    aperture: &'a [f64],
    /// 2γ [N/m].
    two_gamma: f64,
    /// The throat in each slot.
    throat_of_slot: Vec<u32>,
    /// One bit per slot, set on the first slot of each bucket.
    first_of_bucket: Vec<u64>,
}

/// How throats fall into buckets: bucket = (key − lo) >> shift.
#[derive(Clone, Copy)]
struct Buckets {
    /// 2γ [N/m].
    two_gamma: f64,
    /// The smallest key.
    lo: u64,
    /// The shift.
    shift: u32,
}

impl Buckets {
    /// The bucket of a throat of aperture `r`; Eq 40, spelled as `Network::entry_pressure` so
    /// the bits agree.
    #[inline]
    fn of(self, r: f64) -> usize {
        (((self.two_gamma / r).to_bits() - self.lo) >> self.shift) as usize
    }
}

/// The slots of the throats and each pore's (slot, neighbour) list: the front queue holds
/// slots. The counting, slot and adjacency passes each run as two rayon tasks over halves of
/// the throats or pores; every slot lands at the same place on any thread count.
#[inline(never)]
fn slots(network: &Network) -> (Slots<'_>, SlotAdjacency) {
    let d = network.data();
    let m = network.throat_count();
    let two_gamma = 2.0 * d.surface_tension;
    // The key falls as the aperture grows (a correctly rounded division is monotone).
    let (r_min, r_max) =
        d.throat_aperture.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
    let (lo, hi) = if m == 0 {
        (0, 0)
    } else {
        ((two_gamma / r_max).to_bits(), (two_gamma / r_min).to_bits())
    };
    let bucket_bits = (m / 4).max(1).ilog2();
    let span_bits = 64 - (hi - lo).leading_zeros();
    let shift = span_bits.saturating_sub(bucket_bits);
    let buckets = ((hi - lo) >> shift) as usize + 1;
    let bucket = Buckets { two_gamma, lo, shift };
    let (low_throats, high_throats) = d.throat_aperture.split_at(m / 2);
    let count = |apertures: &[f64]| {
        let mut count = vec![0u32; buckets];
        for &r in apertures {
            count[bucket.of(r)] += 1;
        }
        count
    };
    let (mut low_next, mut high_next) = rayon::join(|| count(low_throats), || count(high_throats));
    // Each half's first slot in every bucket: the low half's throats come first.
    let mut first_of_bucket = vec![0u64; m.div_ceil(64).max(1)];
    let mut begin = 0u32;
    for (low, high) in low_next.iter_mut().zip(high_next.iter_mut()) {
        let (l, h) = (*low, *high);
        if l + h != 0 {
            first_of_bucket[begin as usize >> 6] |= 1 << (begin & 63);
        }
        (*low, *high) = (begin, begin + l);
        begin += l + h;
    }
    let throat_of_slot: Vec<AtomicU32> = (0..m).map(|_| AtomicU32::new(0)).collect();
    let mut slot = vec![0u32; m];
    let (low_slots, high_slots) = slot.split_at_mut(m / 2);
    let assign = |apertures: &[f64], first: usize, next: &mut [u32], slots: &mut [u32]| {
        for (k, (&r, slot)) in apertures.iter().zip(slots.iter_mut()).enumerate() {
            let s = &mut next[bucket.of(r)];
            *slot = *s;
            throat_of_slot[*s as usize].store((first + k) as u32, Ordering::Relaxed);
            *s += 1;
        }
    };
    rayon::join(
        || assign(low_throats, 0, &mut low_next, low_slots),
        || assign(high_throats, m / 2, &mut high_next, high_slots),
    );
    drop(low_next);
    let mut throat_of_slot: Vec<u32> =
        throat_of_slot.into_iter().map(AtomicU32::into_inner).collect();
    // A bucket of more than 64 slots (a degenerate spread: many equal or nearly equal keys) is
    // sorted now by (key, throat) and split into single slots, so that a pop never scans more
    // than two queue words.
    let mut begin = 0;
    for &end in &high_next {
        let end = end as usize;
        if end - begin > 64 {
            let run = &mut throat_of_slot[begin..end];
            run.sort_unstable_by_key(|&t| {
                ((two_gamma / d.throat_aperture[t as usize]).to_bits(), t)
            });
            for (s, &t) in (begin..end).zip(run.iter()) {
                first_of_bucket[s >> 6] |= 1 << (s & 63);
                slot[t as usize] = s as u32;
            }
        }
        begin = end;
    }
    drop(high_next);
    let adjacency = SlotAdjacency::new(network, &slot);
    (Slots { aperture: &d.throat_aperture, two_gamma, throat_of_slot, first_of_bucket }, adjacency)
}

impl Slots<'_> {
    /// Removes and returns the front's next slot: among the queued slots of the bucket of
    /// the lowest queued slot, the one of lowest (entry-pressure bits, throat index) — within
    /// a bucket, slots are in throat order, so (key, slot) orders the same.
    #[inline]
    fn pop<const DEPTH: usize>(&self, queue: &mut RankQueue<DEPTH>) -> Option<usize> {
        let lowest = queue.min()?;
        let mut best = lowest;
        let mut w = lowest >> 6;
        // The bits above `lowest` in its word.
        let mut above = (!0u64 << (lowest & 63)) << 1;
        loop {
            let next_bucket = self.first_of_bucket[w] & above;
            let in_bucket =
                if next_bucket != 0 { next_bucket & next_bucket.wrapping_neg() } else { 0 };
            let rivals = queue.word(w) & above & in_bucket.wrapping_sub(1);
            if rivals != 0 {
                best = self.settle(best, w, rivals);
            }
            w += 1;
            if next_bucket != 0 || w == self.first_of_bucket.len() {
                break;
            }
            above = !0;
        }
        queue.remove(best);
        Some(best)
    }

    /// The lowest (key, slot) of slot `best` and the slots whose bits are set in `rivals`
    /// (word `w` of the queue).
    #[cold]
    fn settle(&self, mut best: usize, w: usize, mut rivals: u64) -> usize {
        let key =
            |s: usize| (self.two_gamma / self.aperture[self.throat_of_slot[s] as usize]).to_bits();
        let mut best_key = key(best);
        while rivals != 0 {
            let s = (w << 6) | rivals.trailing_zeros() as usize;
            rivals &= rivals - 1;
            let k = key(s);
            if k < best_key {
                (best, best_key) = (s, k);
            }
        }
        best
    }
}

/// Pore state byte: the pore holds gas.
const GAS: u8 = 1;

/// For each step of a sequence, the pores that were still water when its pore was invaded
/// (those invaded later or never): the reverse-time trapping pass joins exactly these, so it
/// reads this log backwards instead of the scattered adjacency of each pore.
#[derive(Default)]
struct WaterNeighbours {
    /// Per step, the end of its run in `pores`.
    end: Vec<u32>,
    /// The runs, step after step.
    pores: Vec<u32>,
}

impl WaterNeighbours {
    /// The run of step `k` (0-based).
    fn of(&self, k: usize) -> &[u32] {
        let start = if k == 0 { 0 } else { self.end[k - 1] as usize };
        &self.pores[start..self.end[k] as usize]
    }
}

/// One step of the sequence, compact (8 bytes): the pore invaded and the slot of its throat.
#[derive(Debug, Clone, Copy)]
struct Step {
    /// The pore invaded.
    pore: u32,
    /// The slot of the throat it was invaded through.
    slot: u32,
}

/// The non-trapping invasion sequence until the stop rule holds or the front empties, the
/// final gas state (a byte per pore, [`GAS`] set for gas) and, when `log`, each step's water
/// neighbours.
///
/// The front queue holds exactly the throats with one gas and one water pore: invading a pore
/// queues its throats to water and unqueues its throats to gas, so every pop invades. A throat
/// is queued once, from its first gas pore, so the water pore it leads to is noted then, in a
/// slot-indexed table of 4 bytes a throat: a pop reads that small table (cache-resident on
/// mid-sized networks) and then the pore's row of `adjacency`, nothing else. Steps are logged
/// as 8-byte records (pore, slot); the result's 32-byte steps are made once, for the kept ones.
/// The state has one more byte, gas, for the padding entries' pore N.
#[inline(never)]
fn sequence<const DEPTH: usize>(
    network: &Network,
    slots: &Slots,
    adjacency: &SlotAdjacency,
    stop: StopAt,
    log: bool,
) -> (Vec<Step>, Vec<u8>, WaterNeighbours) {
    let n = network.pore_count();
    let mut state = vec![0u8; n + 1];
    state[n] = GAS;
    let mut water = WaterNeighbours::default();
    let mut queue = RankQueue::<DEPTH>::new(network.throat_count() + 1);
    let mut leads_to = vec![0u32; network.throat_count()];
    let total: f64 = network.data().pore_volume.iter().sum();
    let mut volume = 0.0;
    for &p in &network.data().inlet {
        state[p] = GAS;
        volume += network.volume(p);
    }
    let breakthrough = stop == StopAt::Breakthrough;
    if breakthrough && network.data().inlet.iter().any(|&p| network.is_outlet(p)) {
        state.truncate(n);
        return (Vec::new(), state, water);
    }
    let target = match stop {
        StopAt::Saturation(s) => Some(s),
        _ => None,
    };
    for &p in &network.data().inlet {
        for &(r, q) in adjacency.of(p) {
            if state[q as usize] == 0 {
                queue.insert(r as usize);
                leads_to[r as usize] = q;
            }
        }
    }
    let capacity = if breakthrough { n / 4 } else { n };
    let mut steps = Vec::with_capacity(capacity);
    if log {
        water.end.reserve(capacity);
        water.pores.reserve(2 * capacity);
    }
    while let Some(k) = slots.pop(&mut queue) {
        let pore = leads_to[k] as usize;
        if let Some(target) = target {
            if volume / total >= target {
                break;
            }
            volume += network.volume(pore);
        }
        state[pore] = GAS;
        steps.push(Step { pore: pore as u32, slot: k as u32 });
        if breakthrough && network.is_outlet(pore) {
            if log {
                water.pores.extend(
                    adjacency.of(pore).iter().map(|e| e.1).filter(|&q| state[q as usize] == 0),
                );
                water.end.push(water.pores.len() as u32);
            }
            break;
        }
        for &(r, q) in adjacency.of(pore) {
            if state[q as usize] == 0 {
                queue.insert(r as usize);
                leads_to[r as usize] = q;
                if log {
                    water.pores.push(q);
                }
            } else {
                queue.remove(r as usize);
            }
        }
        if log {
            water.end.push(water.pores.len() as u32);
        }
    }
    state.truncate(n);
    (steps, state, water)
}

/// Pore state bit: the pore is water in the trapping run's final state (set during
/// [`trapped_steps`]).
const FINAL_WATER: u8 = 2;

/// Union-find over the water pores of `state` (no [`GAS`] bit), joined by the throats between
/// two water pores.
#[inline(never)]
fn water_sets(network: &Network, state: &[u8]) -> UnionFind {
    let n = network.pore_count();
    let mut sets = UnionFind::with_outlets(n, &network.data().outlet);
    for p in 0..n {
        if state[p] & GAS != 0 {
            continue;
        }
        for &(_, q) in network.adjacency(p) {
            let q = q as usize;
            if q > p && state[q] & GAS == 0 {
                sets.union(p, q);
            }
        }
    }
    sets
}

/// The sets of `sets` over the water pores of `state` that do not touch the outlet, as sorted
/// pore lists.
#[inline(never)]
fn trapped_clusters(sets: &mut UnionFind, state: &[u8]) -> Vec<Vec<usize>> {
    let n = state.len();
    let mut slot = vec![u32::MAX; n];
    let mut sizes: Vec<usize> = Vec::new();
    for (p, &s) in state.iter().enumerate() {
        if s & GAS != 0 {
            continue;
        }
        let r = sets.find(p);
        if sets.root_touches_outlet(r) {
            continue;
        }
        if slot[r] == u32::MAX {
            slot[r] = sizes.len() as u32;
            sizes.push(0);
        }
        sizes[slot[r] as usize] += 1;
    }
    let mut clusters: Vec<Vec<usize>> = sizes.iter().map(|&s| Vec::with_capacity(s)).collect();
    if clusters.is_empty() {
        return clusters;
    }
    for (p, &s) in state.iter().enumerate() {
        if s & GAS == 0 {
            let r = sets.find(p);
            if slot[r] != u32::MAX {
                clusters[slot[r] as usize].push(p);
            }
        }
    }
    clusters
}

/// Marks the steps whose pore was already cut off from the outlet when it was reached, by
/// adding pores back to the water in reverse order of invasion (a reverse-time union-find,
/// O(N α(N))), each joined with its logged water neighbours. On return `state` is the trapping
/// run's final state (gas = inlet and untrapped steps) and the second union-find holds its
/// water clusters: the non-trapping run's final water joined with the trapped pores as they
/// are found.
#[inline(never)]
fn trapped_steps(
    network: &Network,
    steps: &[Step],
    water: &WaterNeighbours,
    state: &mut [u8],
) -> (Vec<bool>, UnionFind) {
    let mut sets = water_sets(network, state);
    let mut final_sets = sets.clone();
    for s in state.iter_mut() {
        if *s & GAS == 0 {
            *s = FINAL_WATER;
        }
    }
    let mut trapped = vec![false; steps.len()];
    for (k, s) in steps.iter().enumerate().rev() {
        let pore = s.pore as usize;
        let neighbours = water.of(k);
        let mut root = pore;
        for &q in neighbours {
            root = sets.join(root, q as usize);
        }
        if !sets.root_touches_outlet(root) {
            trapped[k] = true;
            state[pore] = FINAL_WATER;
            let mut root = pore;
            for &q in neighbours {
                if state[q as usize] == FINAL_WATER {
                    root = final_sets.join(root, q as usize);
                }
            }
        }
    }
    for (s, &t) in steps.iter().zip(&trapped) {
        if !t {
            state[s.pore as usize] = GAS;
        }
    }
    (trapped, final_sets)
}

/// Invades `network` from its inlet set.
///
/// ```
/// use pore_network::{Injection, InvasionOptions, SquareLattice, StopAt, invade};
/// let net = SquareLattice::report(30, 0.5, Injection::Face).build(1)?;
/// let with = invade(&net, InvasionOptions { trapping: true, stop: StopAt::Breakthrough })?;
/// let without = invade(&net, InvasionOptions { trapping: false, stop: StopAt::Breakthrough })?;
/// assert!(with.steps.len() <= without.steps.len());
/// assert_eq!(with.steps.last().unwrap().pore, without.steps.last().unwrap().pore);
/// # Ok::<(), pore_network::Error>(())
/// ```
pub fn invade(network: &Network, options: InvasionOptions) -> Result<Invasion, Error> {
    if let StopAt::Saturation(s) = options.stop {
        seep_core::require("target saturation", s, "-", seep_core::Allowed::closed(0.0, 1.0))?;
    }
    let first_stop = match (options.trapping, options.stop) {
        (true, StopAt::Saturation(_)) => StopAt::All,
        (_, stop) => stop,
    };
    let (slots, adjacency) = slots(network);
    // The shallowest queue that holds the slots (its level loops unroll).
    let (sequence, mut state, water) = if network.throat_count() < DEPTH_4_RANKS {
        sequence::<4>(network, &slots, &adjacency, first_stop, options.trapping)
    } else {
        sequence::<6>(network, &slots, &adjacency, first_stop, options.trapping)
    };
    drop(adjacency);
    let Slots { throat_of_slot, first_of_bucket, .. } = slots;
    drop(first_of_bucket);
    let mut final_sets = None;
    let mut trapped = Vec::new();
    if options.trapping {
        let (t, sets) = trapped_steps(network, &sequence, &water, &mut state);
        (trapped, final_sets) = (t, Some(sets));
    }
    drop(water);
    // The kept steps, numbered, with their throats (entry pressures are written below).
    let mut steps = Vec::with_capacity(sequence.len() - trapped.iter().filter(|&&t| t).count());
    for (k, s) in sequence.iter().enumerate() {
        if !trapped.get(k).copied().unwrap_or(false) {
            steps.push(InvasionStep {
                step: steps.len() + 1,
                pore: s.pore as usize,
                throat: throat_of_slot[s.slot as usize] as usize,
                entry_pressure: f64::NAN,
            });
        }
    }
    drop((sequence, throat_of_slot));
    let total: f64 = network.data().pore_volume.iter().sum();
    let inlet_volume: f64 = network.data().inlet.iter().map(|&p| network.volume(p)).sum();
    if let StopAt::Saturation(target) = options.stop {
        let mut volume = inlet_volume;
        let mut keep = 0;
        for s in &steps {
            if volume / total >= target {
                break;
            }
            volume += network.volume(s.pore);
            keep += 1;
        }
        if keep < steps.len() {
            for s in &steps[keep..] {
                state[s.pore] = FINAL_WATER;
            }
            // Pores given back to the water join clusters: recount them.
            final_sets = None;
        }
        steps.truncate(keep);
    }
    let mut pore_step = vec![NOT_INVADED; network.pore_count()];
    let mut breakthrough = None;
    for &p in &network.data().inlet {
        pore_step[p] = 0;
        if network.is_outlet(p) {
            breakthrough = Some(0);
        }
    }
    let mut curve = Vec::with_capacity(steps.len() + 1);
    let mut volume = inlet_volume;
    curve.push((0.0, volume / total));
    let mut pc: f64 = 0.0;
    for s in &mut steps {
        s.entry_pressure = network.entry_pressure(s.throat);
        pore_step[s.pore] = s.step as u32;
        volume += network.volume(s.pore);
        pc = pc.max(s.entry_pressure);
        curve.push((pc, volume / total));
        if breakthrough.is_none() && network.is_outlet(s.pore) {
            breakthrough = Some(s.step);
        }
    }
    Ok(Invasion {
        steps,
        breakthrough,
        trapped_clusters: trapped_clusters(
            &mut final_sets.unwrap_or_else(|| water_sets(network, &state)),
            &state,
        ),
        pore_step,
        capillary_pressure_saturation: curve,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::NetworkData;

    /// A 3×3 lattice, pores numbered j·3 + i, inlet column i = 0, outlet column i = 2:
    ///
    /// ```text
    ///  6 --t4-- 7 --t5-- 8
    ///  |t9      |t10     |t11
    ///  3 --t2-- 4 --t3-- 5
    ///  |t6      |t7      |t8
    ///  0 --t0-- 1 --t1-- 2
    /// ```
    fn three_by_three(aperture: [f64; 12]) -> Network {
        let mut p1 = vec![0, 1, 3, 4, 6, 7];
        let mut p2 = vec![1, 2, 4, 5, 7, 8];
        p1.extend([0, 1, 2, 3, 4, 5]);
        p2.extend([3, 4, 5, 6, 7, 8]);
        Network::new(NetworkData {
            pore_x: (0..9).map(|p| (p % 3) as f64).collect(),
            pore_y: (0..9).map(|p| (p / 3) as f64).collect(),
            pore_volume: vec![1.0; 9],
            throat_pore1: p1,
            throat_pore2: p2,
            throat_aperture: aperture.to_vec(),
            throat_length: vec![1.0; 12],
            inlet: vec![0, 3, 6],
            outlet: vec![2, 5, 8],
            surface_tension: 0.07,
        })
        .unwrap()
    }

    /// A chain of pores joined by throats of the given apertures.
    fn chain(apertures: &[f64]) -> Network {
        let n = apertures.len() + 1;
        Network::new(NetworkData {
            pore_x: (0..n).map(|p| p as f64).collect(),
            pore_y: vec![0.0; n],
            pore_volume: vec![1.0; n],
            throat_pore1: (0..n - 1).collect(),
            throat_pore2: (1..n).collect(),
            throat_aperture: apertures.to_vec(),
            throat_length: vec![1.0; n - 1],
            inlet: vec![0],
            outlet: vec![n - 1],
            surface_tension: 0.07,
        })
        .unwrap()
    }

    proptest::proptest! {
        /// Popping the front pops the queued throats in the order of a comparison sort on
        /// (entry pressure, throat index), for spreads from all-equal (one bucket) to many
        /// decades, with repeated values, whichever throats are queued; the adjacency lists
        /// the network's throats by slot.
        #[test]
        fn front_pops_in_sorted_order(
            exponents in proptest::collection::vec(0u32..40, 1..600),
            decades in 0.0f64..12.0,
            levels in 1u32..200,
            queued in proptest::collection::vec(proptest::bool::weighted(0.7), 600),
        ) {
            let apertures: Vec<f64> = exponents
                .iter()
                .map(|&e| 1e-7 * 10f64.powf(decades * f64::from(e % levels) / f64::from(levels)))
                .collect();
            let net = chain(&apertures);
            let (slots, adjacency) = slots(&net);
            let m = apertures.len();
            let mut slot_of = vec![0; m];
            for (s, &t) in slots.throat_of_slot.iter().enumerate() {
                slot_of[t as usize] = s;
            }
            let mut queue = RankQueue::<4>::new(m + 1);
            let mut expected: Vec<u32> = (0..m as u32).filter(|&t| queued[t as usize]).collect();
            for &t in &expected {
                queue.insert(slot_of[t as usize]);
            }
            expected.sort_by_key(|&t| (net.entry_pressure(t as usize).to_bits(), t));
            let mut popped = Vec::new();
            while let Some(s) = slots.pop(&mut queue) {
                popped.push(slots.throat_of_slot[s]);
            }
            proptest::prop_assert_eq!(&popped, &expected);
            for p in 0..net.pore_count() {
                let listed: Vec<(u32, u32)> = adjacency
                    .of(p)
                    .iter()
                    .filter(|e| e.1 as usize != net.pore_count())
                    .map(|&(s, q)| (slots.throat_of_slot[s as usize], q))
                    .collect();
                proptest::prop_assert_eq!(&listed[..], net.adjacency(p));
            }
        }
    }

    proptest::proptest! {
        /// A network with a hub pore of degree 12 (so the rows are offset rows, not fixed
        /// stride) invades in the order of a direct search of all front throats per step,
        /// with tied entry pressures.
        #[test]
        fn offset_rows_follow_the_direct_rule(
            levels in proptest::collection::vec(1u32..6, 40 + 12),
            hub_pores in proptest::collection::vec(0usize..25, 12),
        ) {
            let mut d = crate::SquareLattice::report(5, 0.5, crate::Injection::Face)
                .build(1)
                .unwrap()
                .data()
                .clone();
            d.pore_x.push(10.0);
            d.pore_y.push(10.0);
            d.pore_volume.push(d.pore_volume[0]);
            for &p in &hub_pores {
                d.throat_pore1.push(25);
                d.throat_pore2.push(p);
                d.throat_length.push(d.throat_length[0]);
                d.throat_aperture.push(0.0);
            }
            for (r, &l) in d.throat_aperture.iter_mut().zip(&levels) {
                *r = 1e-6 * f64::from(l);
            }
            let net = Network::new(d).unwrap();
            let inv = invade(&net, InvasionOptions { trapping: false, stop: StopAt::All }).unwrap();
            let mut gas: Vec<bool> = (0..net.pore_count()).map(|p| net.is_inlet(p)).collect();
            let mut expected = Vec::new();
            loop {
                let front = (0..net.throat_count())
                    .filter(|&t| {
                        let (a, b) = net.throat_pores(t);
                        gas[a] != gas[b]
                    })
                    .min_by_key(|&t| (net.entry_pressure(t).to_bits(), t));
                let Some(t) = front else { break };
                let (a, b) = net.throat_pores(t);
                let pore = if gas[a] { b } else { a };
                gas[pore] = true;
                expected.push((pore, t));
            }
            let order: Vec<(usize, usize)> = inv.steps.iter().map(|s| (s.pore, s.throat)).collect();
            proptest::prop_assert_eq!(order, expected);
        }
    }

    /// The same invasion on one and on two threads.
    #[test]
    fn same_invasion_on_one_and_two_threads() {
        let net = crate::SquareLattice::report(60, 0.5, crate::Injection::Face).build(7).unwrap();
        let options = InvasionOptions { trapping: true, stop: StopAt::All };
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| invade(&net, options).unwrap())
        };
        assert_eq!(on(1), on(2));
    }

    #[test]
    fn a_network_without_throats_invades_nothing() {
        let net = Network::new(NetworkData {
            pore_x: vec![0.0, 1.0],
            pore_y: vec![0.0; 2],
            pore_volume: vec![1.0; 2],
            inlet: vec![0],
            outlet: vec![1],
            surface_tension: 0.07,
            ..NetworkData::default()
        })
        .unwrap();
        for trapping in [false, true] {
            let inv = invade(&net, InvasionOptions { trapping, stop: StopAt::All }).unwrap();
            assert!(inv.steps.is_empty() && inv.breakthrough.is_none());
            // The water pore is an outlet pore, so nothing is trapped.
            assert!(inv.trapped_clusters.is_empty());
        }
    }

    #[test]
    fn three_by_three_order_by_hand() {
        // Front from the inlet: t0 (0.2 → 1), t2 (0.9 → 4), t4 (0.3 → 7); widest first.
        // 1) t2 → 4; the front gains t3 (0.1 → 5), t7 (0.05 → 1), t10 (0.8 → 7).
        // 2) t10 → 7; gains t5 (0.4 → 8).  3) t5 → 8, an outlet: breakthrough.
        // Going on: 4) t0 → 1 (0.2), gains t1 (0.15 → 2); 5) t1 → 2; 6) t3 (0.1) → 5.
        let r = [0.2, 0.15, 0.9, 0.1, 0.3, 0.4, 0.05, 0.05, 0.05, 0.05, 0.8, 0.05];
        let net = three_by_three(r);
        let inv =
            invade(&net, InvasionOptions { trapping: false, stop: StopAt::Breakthrough }).unwrap();
        let order: Vec<(usize, usize)> = inv.steps.iter().map(|s| (s.pore, s.throat)).collect();
        assert_eq!(order, vec![(4, 2), (7, 10), (8, 5)]);
        assert_eq!(inv.breakthrough, Some(3));
        assert!((inv.steps[2].entry_pressure - 0.14 / 0.4).abs() < 1e-12);
        assert!((inv.saturation() - 6.0 / 9.0).abs() < 1e-15);
        let all = invade(&net, InvasionOptions { trapping: false, stop: StopAt::All }).unwrap();
        let order: Vec<(usize, usize)> = all.steps.iter().map(|s| (s.pore, s.throat)).collect();
        assert_eq!(order, vec![(4, 2), (7, 10), (8, 5), (1, 0), (2, 1), (5, 3)]);
        assert!(all.trapped_clusters.is_empty());
        let pc: Vec<f64> = all.capillary_pressure_saturation.iter().map(|p| p.0).collect();
        assert!(pc.windows(2).all(|w| w[1] >= w[0]));
        assert!((pc[6] - 0.14 / 0.1).abs() < 1e-12);
    }

    #[test]
    fn trapping_cuts_off_an_enclosed_pore() {
        // Gas runs 0 → 1 → 2 (breakthrough) → 5, then 6 → 7 and 5 → 8 along wide throats; pore
        // 4's throats (t2, t3, t7, t10) are narrow, so it is enclosed (cut off from the outlet
        // pore 8) when 7 is invaded, before it is reached.
        let mut r = [0.01; 12];
        (r[0], r[1], r[8], r[11], r[4]) = (0.9, 0.8, 0.7, 0.6, 0.65);
        (r[2], r[3], r[7], r[10]) = (0.02, 0.02, 0.02, 0.02);
        let net = three_by_three(r);
        let free = invade(&net, InvasionOptions { trapping: false, stop: StopAt::All }).unwrap();
        let held = invade(&net, InvasionOptions { trapping: true, stop: StopAt::All }).unwrap();
        let order: Vec<usize> = free.steps.iter().map(|s| s.pore).collect();
        assert_eq!(order, vec![1, 2, 5, 7, 8, 4]);
        assert_eq!(free.steps[5].throat, 2);
        assert!(!held.is_invaded(4));
        assert_eq!(held.trapped_clusters, vec![vec![4]]);
        let order: Vec<usize> = held.steps.iter().map(|s| s.pore).collect();
        assert_eq!(order, vec![1, 2, 5, 7, 8]);
        let half = invade(&net, InvasionOptions { trapping: true, stop: StopAt::Saturation(0.5) })
            .unwrap();
        assert_eq!(half.steps.len(), 2);
        assert!((half.saturation() - 5.0 / 9.0).abs() < 1e-15);
    }
}
