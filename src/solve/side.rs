//! Solves side by side within a memory budget: a speed sweep, or the designs of one load case,
//! run two solves at once when their estimated peak memories ([`super::estimate`]) together
//! fit in the limit. Each solve runs its frequency sweep on every core; a second solve fills
//! the cores through the first one's serial parts (grid, preconditioner factors, window plans,
//! the passage's per-quantity loops). Results are returned by index, and a solve's output does
//! not depend on the threads, so the output of the caller is the same as one solve after the
//! other.

use std::sync::{Condvar, Mutex, PoisonError, mpsc};

/// Solves run at once, at most (memory permitting): two keep both cores of a 2-core machine
/// busy through each other's serial parts (docs/performance.md: the speed sweep benchmark).
pub(crate) const SIDE_BY_SIDE: usize = 2;

/// Largest estimated memory, bytes, of two solves run side by side, whatever the limit: large
/// solves (realisations at low speed) run alone, so a study's peak stays that of its largest
/// solve or about this much. Every preset solve at 40–160 km/h pairs (each at most 244 MiB);
/// the 20 realisations of a spectrum case at 40 km/h (435 MiB) do not (measured: the load-case
/// example of the README peaked at 1.05 GB with every pair allowed, against 0.88 GB one at a
/// time).
pub(crate) const PAIR_BUDGET: f64 = 512.0 * 1024.0 * 1024.0;

/// What to do after a task fails.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum OnFailure {
    /// Start no further task (a sweep stops at its first failing point).
    Stop,
    /// Run every task (a run reports every failed solve).
    Continue,
}

/// Progress of [`run`], reported on the caller's thread.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Progress {
    /// Task `index` started.
    Started { index: usize },
    /// Task `index` finished; `done` of `total` have.
    Finished {
        index: usize,
        done: usize,
        total: usize,
    },
}

/// The scheduler's shared state.
struct State {
    next: usize,
    running: usize,
    /// Estimated bytes of the running tasks (zero whenever none runs).
    in_use: f64,
    stop: bool,
}

/// A running task's claim on the budget, given back when dropped (also when the task panics,
/// which then stops the run).
struct Slot<'a> {
    state: &'a Mutex<State>,
    freed: &'a Condvar,
    cost: f64,
    failed: bool,
    stop_on_failure: bool,
}

impl Drop for Slot<'_> {
    fn drop(&mut self) {
        let mut st = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        st.running -= 1;
        // Back to exactly zero when nothing runs: no rounding left over from the sums.
        st.in_use = if st.running == 0 {
            0.0
        } else {
            st.in_use - self.cost
        };
        st.stop |= std::thread::panicking() || (self.failed && self.stop_on_failure);
        drop(st);
        self.freed.notify_all();
    }
}

/// Runs `task(i)` for every `i < costs.len()` on at most [`SIDE_BY_SIDE`] threads, in index
/// order, starting a task only when the costs of the running tasks and its own fit in
/// `budget` and in [`PAIR_BUDGET`] (a task always starts when nothing else runs). With [`OnFailure::Stop`] no task
/// starts once one has failed; every task before it has then run. Returns each task's result by
/// index (`None`: not started). `progress` is called on the caller's thread.
pub(crate) fn run<T: Send, E: Send>(
    costs: &[f64],
    budget: f64,
    on_failure: OnFailure,
    task: &(dyn Fn(usize) -> Result<T, E> + Sync),
    progress: &mut dyn FnMut(Progress),
) -> Vec<Option<Result<T, E>>> {
    enum Message<T, E> {
        Started(usize),
        Finished(usize, Result<T, E>),
    }
    let budget = budget.min(PAIR_BUDGET);
    let total = costs.len();
    let mut results: Vec<Option<Result<T, E>>> = (0..total).map(|_| None).collect();
    let state = Mutex::new(State {
        next: 0,
        running: 0,
        in_use: 0.0,
        stop: false,
    });
    let freed = Condvar::new();
    let (state, freed) = (&state, &freed);
    let (tx, rx) = mpsc::channel::<Message<T, E>>();
    std::thread::scope(|scope| {
        let mut workers = 0;
        for _ in 0..SIDE_BY_SIDE.min(total) {
            let tx = tx.clone();
            let worker = move || {
                loop {
                    let i = {
                        let mut st = state.lock().unwrap_or_else(PoisonError::into_inner);
                        loop {
                            if st.stop || st.next == total {
                                return;
                            }
                            let i = st.next;
                            if st.running == 0 || st.in_use + costs[i] <= budget {
                                st.next += 1;
                                st.running += 1;
                                st.in_use += costs[i];
                                // Under the lock, so that tasks are reported started in index
                                // order (an unbounded send never blocks).
                                if tx.send(Message::Started(i)).is_err() {
                                    st.stop = true;
                                    return;
                                }
                                break i;
                            }
                            st = freed.wait(st).unwrap_or_else(PoisonError::into_inner);
                        }
                    };
                    // The slot is given back however the task ends: a panicking task stops the
                    // run (no waiting worker is left behind) and its panic is raised by the
                    // scope.
                    let mut slot = Slot {
                        state,
                        freed,
                        cost: costs[i],
                        failed: false,
                        stop_on_failure: on_failure == OnFailure::Stop,
                    };
                    let r = task(i);
                    slot.failed = r.is_err();
                    // Reported before the budget is given back, so that a task that the freed
                    // budget lets start is reported after this one finished.
                    let sent = tx.send(Message::Finished(i, r)).is_ok();
                    drop(slot);
                    if !sent {
                        return;
                    }
                }
            };
            if std::thread::Builder::new()
                .name("trackcheck-side".into())
                .spawn_scoped(scope, worker)
                .is_ok()
            {
                workers += 1;
            }
        }
        drop(tx);
        if workers == 0 {
            // No thread could be started: one task after the other on this thread.
            for (i, slot) in results.iter_mut().enumerate() {
                progress(Progress::Started { index: i });
                let r = task(i);
                let failed = r.is_err();
                *slot = Some(r);
                progress(Progress::Finished {
                    index: i,
                    done: i + 1,
                    total,
                });
                if failed && on_failure == OnFailure::Stop {
                    break;
                }
            }
            return;
        }
        let mut done = 0;
        for message in rx {
            match message {
                Message::Started(index) => progress(Progress::Started { index }),
                Message::Finished(index, r) => {
                    results[index] = Some(r);
                    done += 1;
                    progress(Progress::Finished { index, done, total });
                }
            }
        }
    });
    results
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every task runs once and its result lands at its index, whatever order they finish in;
    /// two run at once when both fit in the budget, never when they do not; a task larger
    /// than the budget still runs, alone; after a failure no further task starts (every task
    /// before it has run), or, asked to continue, every task runs; each task is reported
    /// started before it is reported finished.
    #[test]
    fn keeps_order_budget_and_failures() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let go = |costs: &[f64], budget: f64, fail: Option<usize>, on: OnFailure| {
            let (now, most, started) = (
                AtomicUsize::new(0),
                AtomicUsize::new(0),
                AtomicUsize::new(0),
            );
            let task = |i: usize| -> Result<usize, usize> {
                started.fetch_add(1, Ordering::SeqCst);
                let k = now.fetch_add(1, Ordering::SeqCst) + 1;
                most.fetch_max(k, Ordering::SeqCst);
                // Later tasks finish sooner, so completions come out of order; a failing task
                // fails at once.
                let ms = if Some(i) == fail {
                    0
                } else {
                    2 * (8 - i as u64 % 8)
                };
                std::thread::sleep(std::time::Duration::from_millis(ms));
                now.fetch_sub(1, Ordering::SeqCst);
                if Some(i) == fail { Err(i) } else { Ok(i * i) }
            };
            let mut events = Vec::new();
            let out = run(costs, budget, on, &task, &mut |e| events.push(e));
            (out, most.into_inner(), started.into_inner(), events)
        };
        let costs = [1.0; 8];
        let (out, most, started, events) = go(&costs, 2.0, None, OnFailure::Stop);
        assert_eq!(started, 8);
        assert_eq!(most, 2, "two fit: two at once");
        let finished: Vec<(usize, usize)> = events
            .iter()
            .filter_map(|e| match *e {
                Progress::Finished { done, total, .. } => Some((done, total)),
                Progress::Started { .. } => None,
            })
            .collect();
        assert_eq!(finished, (1..=8).map(|d| (d, 8)).collect::<Vec<_>>());
        for i in 0..8 {
            let at = |want: &dyn Fn(&Progress) -> bool| events.iter().position(want);
            let s = at(&|e| *e == Progress::Started { index: i });
            let f = at(&|e| matches!(e, Progress::Finished { index, .. } if *index == i));
            assert!(s.is_some() && s < f, "task {i}: started before finished");
        }
        for (i, r) in out.iter().enumerate() {
            assert_eq!(
                r.as_ref().map(|r| r.as_ref().ok().copied()),
                Some(Some(i * i))
            );
        }
        let (_, most, started, _) = go(&costs, 1.5, None, OnFailure::Stop);
        assert_eq!((most, started), (1, 8), "two do not fit: one at a time");
        let (out, most, _, events) = go(&[5.0, 1.0, 1.0], 2.0, None, OnFailure::Stop);
        assert!(out.iter().all(|r| matches!(r, Some(Ok(_)))));
        assert_eq!(most, 2, "the two small tasks together");
        let first = Progress::Finished {
            index: 0,
            done: 1,
            total: 3,
        };
        assert_eq!(
            events[..2],
            [Progress::Started { index: 0 }, first],
            "the large task alone"
        );
        let (out, _, started, _) = go(&costs, 2.0, Some(3), OnFailure::Stop);
        assert!(
            out[..3].iter().all(|r| matches!(r, Some(Ok(_)))),
            "every task before the failure ran"
        );
        assert!(matches!(out[3], Some(Err(3))));
        assert!(
            started <= 6,
            "no task starts once the failure is known: {started} started"
        );
        assert!(out[6..].iter().all(Option::is_none));
        let (out, _, started, _) = go(&costs, 2.0, Some(3), OnFailure::Continue);
        assert_eq!(started, 8);
        assert!(matches!(out[3], Some(Err(3))));
        assert!(
            out.iter()
                .enumerate()
                .all(|(i, r)| i == 3 || matches!(r, Some(Ok(_))))
        );
    }

    /// A panicking task ends the run with its panic, also while the other worker waits for
    /// budget (it does not hang), and no later task starts.
    #[test]
    fn a_panicking_task_ends_the_run() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let started = AtomicUsize::new(0);
        let task = |i: usize| -> Result<(), ()> {
            started.fetch_add(1, Ordering::SeqCst);
            assert!(i != 1, "task 1 panics");
            Ok(())
        };
        let out = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            run(&[1.0; 6], 1.5, OnFailure::Continue, &task, &mut |_| {})
        }));
        assert!(out.is_err(), "the panic reaches the caller");
        assert_eq!(started.into_inner(), 2, "nothing starts after the panic");
    }
}
