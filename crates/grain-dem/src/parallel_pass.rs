//! Parallel passes over fixed chunks without sleeping threads: the chunks of a pass are claimed
//! in turn by the calling thread and the pool's other workers, and the caller waits for the last
//! one by polling; during a run the other workers are kept polling for work. A sleeping thread
//! costs a wake-up (tens of µs on a virtual machine) against a pass of 0.2 ms at 10,000 grains,
//! and rayon's own joins let the waiting thread sleep at the start and at the end of every pass.

use std::cell::Cell;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, PoisonError};
use std::time::{Duration, Instant};

/// A poller that finds no work for this long returns (and is spawned again at the next step),
/// so that a long serial stretch (a neighbour-list merge) or a job it nests in cannot keep it.
const IDLE_LIMIT: Duration = Duration::from_micros(200);

thread_local! {
    /// Whether this thread is running a poller (a nested one returns at once).
    static POLLING: Cell<bool> = const { Cell::new(false) };
}

/// Runs `op` with the other workers of the current rayon pool polling for work; `op` gets a
/// function to call once per step that respawns pollers that have returned.
///
/// Which thread runs which chunk does not change any result (chunk sums are combined in chunk
/// order), so the bits are those without pollers.
pub(crate) fn with_workers_awake<R>(op: impl FnOnce(&dyn Fn()) -> R) -> R {
    let (home, threads) = (rayon::current_thread_index(), rayon::current_num_threads());
    if threads < 2 {
        // `run_chunks` runs everything on the calling thread: nothing to keep awake.
        return op(&|| {});
    }
    let wanted = threads - usize::from(home.is_some());
    let done = AtomicBool::new(false);
    let alive = AtomicUsize::new(0);
    rayon::in_place_scope(|scope| {
        // Set on the way out, also when `op` unwinds, so that the pollers return.
        let _stop = StopOnDrop(&done);
        let (done, alive) = (&done, &alive);
        let top_up = || {
            while alive.load(Ordering::Relaxed) < wanted {
                alive.fetch_add(1, Ordering::Relaxed);
                scope.spawn(move |_| poll(done, alive, home));
            }
        };
        top_up();
        op(&top_up)
    })
}

/// Sets its flag when dropped.
struct StopOnDrop<'a>(&'a AtomicBool);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Release);
    }
}

/// Executes pending rayon jobs until `done`, or until idle for [`IDLE_LIMIT`]; returns at once
/// on the thread that runs the steps (`home`) or inside another poller.
fn poll(done: &AtomicBool, alive: &AtomicUsize, home: Option<usize>) {
    let on_home = home.is_some() && rayon::current_thread_index() == home;
    if !on_home && !POLLING.with(|p| p.replace(true)) {
        let mut idle_since = None;
        while !done.load(Ordering::Acquire) {
            if rayon::yield_now() == Some(rayon::Yield::Executed) {
                idle_since = None;
                continue;
            }
            let since = *idle_since.get_or_insert_with(Instant::now);
            if since.elapsed() > IDLE_LIMIT {
                break;
            }
            // Give the core to another process if one is waiting for it.
            std::thread::yield_now();
        }
        POLLING.with(|p| p.set(false));
    }
    alive.fetch_sub(1, Ordering::Relaxed);
}

/// Applies `work` to every chunk in `items` and returns the results in chunk order.
///
/// With `parallel` (and more than one thread in the current pool) the calling thread claims
/// chunks from the front and up to (threads − 1) helper jobs claim them from the back, so that on
/// two threads each keeps to its own end of the grains from one pass to the next (the pair pass
/// reads what the grain pass wrote there); the caller then polls until the last chunk is done.
/// Which thread ran which chunk does not change any result.
pub(crate) fn run_chunks<T: Send, R: Send>(
    items: Vec<T>,
    parallel: bool,
    work: impl Fn(T) -> R + Sync,
) -> Vec<R> {
    let n = items.len();
    let threads = rayon::current_num_threads().min(n);
    if !parallel || threads < 2 {
        return items.into_iter().map(work).collect();
    }
    let slots: Vec<Mutex<Slot<T, R>>> =
        items.into_iter().map(|t| Mutex::new(Slot::Todo(t))).collect();
    let unclaimed = Mutex::new(0..n);
    let finished = AtomicUsize::new(0);
    let claim = |from_front: bool| {
        loop {
            let next = {
                let mut range = unclaimed.lock().unwrap_or_else(PoisonError::into_inner);
                if from_front { range.next() } else { range.next_back() }
            };
            let Some(k) = next else { break };
            // Counted as finished also if `work` unwinds, so that the caller stops waiting and
            // the scope passes the panic on.
            let _done = CountOnDrop(&finished);
            let slot = &slots[k];
            let lock = || slot.lock().unwrap_or_else(PoisonError::into_inner);
            let taken = std::mem::replace(&mut *lock(), Slot::Running);
            if let Slot::Todo(item) = taken {
                let result = work(item);
                *lock() = Slot::Done(result);
            }
        }
    };
    rayon::in_place_scope(|scope| {
        for _ in 1..threads {
            scope.spawn(|_| claim(false));
        }
        claim(true);
        while finished.load(Ordering::Acquire) < n {
            std::thread::yield_now();
        }
    });
    slots
        .into_iter()
        .filter_map(|slot| match slot.into_inner().unwrap_or_else(PoisonError::into_inner) {
            Slot::Done(result) => Some(result),
            Slot::Todo(_) | Slot::Running => None,
        })
        .collect()
}

/// One chunk of a parallel pass.
enum Slot<T, R> {
    /// Not claimed yet.
    Todo(T),
    /// Being worked on.
    Running,
    /// Its result.
    Done(R),
}

/// Adds one to its counter when dropped.
struct CountOnDrop<'a>(&'a AtomicUsize);

impl Drop for CountOnDrop<'_> {
    fn drop(&mut self) {
        self.0.fetch_add(1, Ordering::Release);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_chunk_is_worked_once_and_the_results_keep_chunk_order() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        for n in [0, 1, 2, 3, 25, 100] {
            let mut data: Vec<u64> = (0..n as u64 * 7).collect();
            let items: Vec<(usize, &mut [u64])> = data.chunks_mut(7).enumerate().collect();
            let sums = pool.install(|| {
                with_workers_awake(|top_up| {
                    top_up();
                    run_chunks(items, true, |(c, chunk): (usize, &mut [u64])| {
                        chunk.iter_mut().for_each(|x| *x += 1);
                        (c, chunk.iter().sum::<u64>())
                    })
                })
            });
            let expected: Vec<(usize, u64)> =
                (0..n).map(|c| (c, (0..7).map(|k| (c * 7 + k) as u64 + 1).sum())).collect();
            assert_eq!(sums, expected);
            assert!(data.iter().enumerate().all(|(k, &x)| x == k as u64 + 1));
        }
    }

    #[test]
    fn a_pool_of_one_and_a_call_from_outside_any_pool_work_too() {
        let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let items = || (0..10).collect::<Vec<u32>>();
        let serial: Vec<u32> = items().into_iter().map(|k| k * k).collect();
        assert_eq!(one.install(|| run_chunks(items(), true, |k| k * k)), serial);
        let outside = with_workers_awake(|top_up| {
            top_up();
            run_chunks(items(), true, |k| k * k)
        });
        assert_eq!(outside, serial);
    }
}
