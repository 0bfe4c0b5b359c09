//! Independent jobs on a few scoped threads, results in job order.
//!
//! The compiler's functions are independent programs, and so are their formatted texts:
//! [`map`] runs them on up to [`threads`] threads, each taking the next job not yet taken
//! (callers list the expensive jobs first), and returns the results in the order of the
//! jobs, so the output does not depend on the schedule.

use std::sync::atomic::{AtomicUsize, Ordering};

/// Stack of a worker thread (lowering and formatting recurse over expressions).
const STACK_BYTES: usize = 64 << 20;

/// The number of worker threads: `PYDY_THREADS` if set (at least 1), otherwise the
/// available parallelism.
pub(crate) fn threads() -> usize {
    std::env::var("PYDY_THREADS")
        .ok()
        .and_then(|s| s.trim().parse::<usize>().ok())
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .max(1)
}

/// `job(i)` for every `i < n`, started in the order of increasing `rank(i)` (the expensive
/// jobs first, so that the last one to finish is short); the results in order of `i`.
pub(crate) fn map_ranked<T: Send, K: Ord>(
    n: usize,
    rank: impl Fn(usize) -> K,
    job: impl Fn(usize) -> T + Sync,
) -> Vec<T> {
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| rank(i));
    let done = map(n, |j| job(order[j]));
    let mut slots: Vec<Option<T>> = (0..n).map(|_| None).collect();
    for (j, r) in done.into_iter().enumerate() {
        slots[order[j]] = Some(r);
    }
    slots
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

/// `job(i)` for every `i < n`, on up to [`threads`] threads; the results in order of `i`.
pub(crate) fn map<T: Send>(n: usize, job: impl Fn(usize) -> T + Sync) -> Vec<T> {
    let workers = threads().min(n);
    if workers <= 1 {
        return (0..n).map(job).collect();
    }
    let next = AtomicUsize::new(0);
    let run = || {
        let mut done = Vec::new();
        loop {
            let i = next.fetch_add(1, Ordering::Relaxed);
            if i >= n {
                return done;
            }
            done.push((i, job(i)));
        }
    };
    let mut slots: Vec<Option<T>> = (0..n).map(|_| None).collect();
    std::thread::scope(|s| {
        // The calling thread works too; a worker that cannot be spawned leaves its share
        // to the others.
        let handles: Vec<_> = (1..workers)
            .filter_map(|_| {
                std::thread::Builder::new()
                    .stack_size(STACK_BYTES)
                    .spawn_scoped(s, run)
                    .ok()
            })
            .collect();
        let mut all = run();
        for h in handles {
            match h.join() {
                Ok(d) => all.extend(d),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
        for (i, r) in all {
            slots[i] = Some(r);
        }
    });
    slots
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn results_come_in_job_order() {
        let r = super::map(50, |i| i * i);
        assert_eq!(r, (0..50).map(|i| i * i).collect::<Vec<_>>());
        // Started in reverse order, returned in job order.
        let r = super::map_ranked(50, std::cmp::Reverse, |i| i + 1);
        assert_eq!(r, (1..51).collect::<Vec<_>>());
    }
}
