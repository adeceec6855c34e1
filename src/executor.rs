//! Running a study's independent solves on the worker threads.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// Runs `run` on every job, the costliest by `cost` first, on rayon's workers; the results come
/// back in the jobs' order. Written by hand because rayon's `par_iter` splits the list in halves,
/// so the jobs at its end (a sweep's fastest speeds, whose meshes are the finest) started last
/// and one of them ran alone while the other workers idled; taking the longest first (Graham's
/// LPT rule) leaves the short ones for the end.
pub fn costliest_first<T, R>(
    jobs: &[T],
    cost: impl Fn(&T) -> f64,
    run: impl Fn(&T) -> R + Sync,
) -> Vec<R>
where
    T: Sync,
    R: Send,
{
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    let costs: Vec<f64> = jobs.iter().map(cost).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    let next = AtomicUsize::new(0);
    let done: Mutex<Vec<Option<R>>> = Mutex::new(jobs.iter().map(|_| None).collect());
    let workers = rayon::current_num_threads().min(jobs.len());
    rayon::scope(|s| {
        for _ in 0..workers {
            s.spawn(|_| {
                while let Some(&j) = order.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let r = run(&jobs[j]);
                    done.lock().unwrap_or_else(|p| p.into_inner())[j] = Some(r);
                }
            });
        }
    });
    done.into_inner()
        .unwrap_or_else(|p| p.into_inner())
        .into_iter()
        .map(|r| r.expect("every job is taken by a worker"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn every_job_runs_once_and_its_result_keeps_its_place() {
        let jobs: Vec<u64> = (0..37).collect();
        let out = costliest_first(&jobs, |&j| (j % 5) as f64, |&j| j * j);
        assert_eq!(out, jobs.iter().map(|j| j * j).collect::<Vec<_>>());
    }

    #[test]
    fn one_worker_takes_the_jobs_costliest_first() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("pool");
        let started = Mutex::new(Vec::new());
        let costs = [0.3, 2.0, 0.1, 5.0, 2.0];
        pool.install(|| {
            costliest_first(&costs, |&c| c, |&c| started.lock().unwrap().push(c));
        });
        assert_eq!(started.into_inner().unwrap(), vec![5.0, 2.0, 2.0, 0.3, 0.1]);
    }
}
