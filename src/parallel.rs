//! weft's own worker pool: every parallel region of the library runs through [`install`]
//! (or [`join`]), never on rayon's global pool.
//!
//! The reason is `fork()`. A forked child has only the thread that called `fork`; the
//! workers of a pool built before are gone, while the pool's state says they exist, so the
//! first job handed to it waits forever. rayon's global pool cannot be rebuilt, so weft keeps
//! its own, lazily built and tagged with the id of the process that built it: a call from a
//! process with another id (a forked child) builds a fresh pool. The old one is leaked, not
//! dropped: its threads do not exist in the child, and its locks and condition variables
//! may have been copied mid-use, so terminating it is not safe.
//!
//! Regions are entered where the parallel work starts, not around whole API calls, so the
//! sequential parts of a call — progress callbacks included — stay on the calling thread and
//! see its thread-locals. From inside a rayon worker (a nested region, or a Rust caller that
//! runs weft inside its own pool with `ThreadPool::install`) a region runs on that pool.
//!
//! The pool has `RAYON_NUM_THREADS` threads (default: the available parallelism). Results
//! never depend on the count: every reduction adds fixed chunks in a fixed order. A
//! configurable count would be a second key of [`Slot`] beside the process id (a different
//! count: a new pool, the old one dropped, as its threads are alive); a count of one,
//! meaning "the calling thread only", needs no pool at all but needs every region's
//! sequential path (as [`crate::linalg::join_if`] has), since a parallel iterator outside
//! any pool would use rayon's global one.

use rayon::ThreadPool;
use std::sync::{Arc, Mutex, PoisonError};

/// The pool and the process that built it.
struct Slot {
    pid: u32,
    pool: Arc<ThreadPool>,
}

/// Held while the pool is looked up or built, never while work runs: a fork while another
/// thread holds it would leave the child's copy locked.
static POOL: Mutex<Option<Slot>> = Mutex::new(None);

/// Runs `op` on weft's pool (built on first use, rebuilt in a forked child), so that the
/// parallel iterators and joins inside it use that pool. On a rayon worker already, `op`
/// runs right there.
pub fn install<R: Send>(op: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        return op();
    }
    pool().install(op)
}

/// `rayon::join(a, b)` on weft's pool.
pub fn join<RA: Send, RB: Send>(
    a: impl FnOnce() -> RA + Send,
    b: impl FnOnce() -> RB + Send,
) -> (RA, RB) {
    install(|| rayon::join(a, b))
}

/// The pool of this process, built when there is none or when it was built by another
/// process (this one is a forked child of that one).
fn pool() -> Arc<ThreadPool> {
    let pid = std::process::id();
    let mut slot = POOL.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(s) = slot.as_ref().filter(|s| s.pid == pid) {
        return Arc::clone(&s.pool);
    }
    if let Some(stale) = slot.take() {
        // Built by the parent: see the module documentation.
        std::mem::forget(stale.pool);
    }
    let pool = Arc::new(build());
    *slot = Some(Slot {
        pid,
        pool: Arc::clone(&pool),
    });
    pool
}

fn build() -> ThreadPool {
    let builder = || rayon::ThreadPoolBuilder::new().thread_name(|i| format!("weft-worker-{i}"));
    // A process short of threads still gets a pool of one worker; without any, weft cannot
    // run (rayon's own global pool panics the same way).
    builder()
        .build()
        .or_else(|_| builder().num_threads(1).build())
        .unwrap_or_else(|e| panic!("weft could not start its worker thread: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The regions run on weft's pool: its workers are named, rayon's global ones are not.
    #[test]
    fn regions_run_on_the_weft_pool() {
        let name = || std::thread::current().name().map(str::to_owned);
        let (a, b) = join(name, name);
        for n in [a, b, install(name)] {
            assert!(
                n.as_deref().is_some_and(|n| n.starts_with("weft-worker-")),
                "{n:?}"
            );
        }
    }

    /// Inside a caller's pool a region stays on that pool (its thread count is the caller's).
    #[test]
    fn a_region_inside_another_pool_runs_there() {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .thread_name(|i| format!("caller-{i}"))
            .build()
            .expect("a thread pool");
        let (name, threads) = pool.install(|| {
            install(|| {
                (
                    std::thread::current().name().map(str::to_owned),
                    rayon::current_num_threads(),
                )
            })
        });
        assert_eq!(threads, 3);
        assert!(name.is_some_and(|n| n.starts_with("caller-")));
    }

    /// A slot from another process id (what a forked child finds) is replaced, and the
    /// new pool works; the same process keeps its pool.
    #[test]
    fn a_pool_built_by_another_process_is_replaced() {
        let first = pool();
        assert!(Arc::ptr_eq(&first, &pool()));
        {
            let mut slot = POOL.lock().unwrap();
            let s = slot.as_mut().expect("built above");
            s.pid = s.pid.wrapping_add(1);
        }
        let second = pool();
        assert!(!Arc::ptr_eq(&first, &second));
        assert_eq!(second.install(|| rayon::join(|| 1, || 2)), (1, 2));
        assert!(Arc::ptr_eq(&second, &pool()));
    }

    /// Set for the child process of `no_region_uses_rayons_global_pool`.
    const DEAD_GLOBAL_POOL: &str = "WEFT_TEST_DEAD_GLOBAL_POOL";

    /// The state a forked child finds rayon's global pool in, made on purpose: a pool whose
    /// one worker never runs a job (it parks for good once started). The whole pipeline must still complete in that process, so no
    /// parallel region may reach the global pool. A child that hangs is killed.
    #[test]
    fn no_region_uses_rayons_global_pool() {
        use std::process::{Command, Stdio};
        use std::time::{Duration, Instant};
        let child_test = "parallel::tests::pipeline_with_a_dead_global_pool";
        let mut child = Command::new(std::env::current_exe().expect("the test binary"))
            .args(["--exact", child_test, "--ignored", "--test-threads=1"])
            .env(DEAD_GLOBAL_POOL, "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the test binary runs");
        // A watchdog, not a measurement: a hang would otherwise stall the test run for good.
        let deadline = Instant::now() + Duration::from_secs(600);
        while child.try_wait().expect("waitable").is_none() {
            if Instant::now() > deadline {
                let _ = child.kill();
                panic!("the pipeline hung: a parallel region ran on rayon's global pool");
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let out = child.wait_with_output().expect("the child's output");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success() && stdout.contains("1 passed"),
            "{}\n{stdout}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }

    #[test]
    #[ignore = "run by no_region_uses_rayons_global_pool in a process of its own"]
    fn pipeline_with_a_dead_global_pool() {
        use crate::{generate, isolines, Axis, Collider, Constraints, Deformer, DeformerOptions};
        use crate::{Solver, SolverOptions};
        if std::env::var_os(DEAD_GLOBAL_POOL).is_none() {
            return;
        }
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .start_handler(|_| loop {
                std::thread::park();
            })
            .build_global()
            .expect("the global pool is not built yet");
        // 18240 faces: above the size from which the setup runs in parallel.
        let mesh = generate::hemisphere(48, 1.0);
        assert!(mesh.triangle_count() >= crate::linalg::PARALLEL_SETUP_FROM_FACES);
        assert!(mesh.validate().is_valid());
        let cut = crate::cut_to_disk(&mesh).expect("a disk");
        let piece = cut.mesh();
        let options = SolverOptions {
            max_iterations: 4,
            ..SolverOptions::default()
        };
        let mut solver = Solver::new(piece, &Constraints::new(), &options).expect("valid");
        solver.flatten().expect("flattens");
        let uv = solver.uv().to_vec();
        assert!(solver.error().error_avg.is_finite());
        assert_eq!(solver.face_metrics().len(), mesh.triangle_count());
        assert!(!isolines::isolines(piece, &uv, Axis::U, 0.1, 0.0)
            .expect("isolines")
            .is_empty());
        let obj = crate::export::obj::to_obj_string(piece, &uv).expect("an OBJ");
        assert_eq!(crate::mesh::read_obj_str(&obj).expect("reads back"), *piece);
        let long: Vec<f64> = (0..100_000).map(f64::from).collect();
        assert!(crate::linalg::deterministic_dot(&long, &long) > 0.0);
        let deform = DeformerOptions {
            gravity: [0.0, 0.0, -9.81],
            max_iterations: 2,
            ..DeformerOptions::default()
        };
        let mut deformer = Deformer::new(piece, &uv, &deform).expect("a deformer");
        deformer
            .set_handles(&[(0, piece.positions()[0])])
            .expect("a handle");
        deformer.add_collider(Collider::plane([0.0, 0.0, -0.5], [0.0, 0.0, 1.0]).expect("plane"));
        deformer.step(2).expect("deforms");
        assert_eq!(deformer.face_stretch().len(), mesh.triangle_count());
    }
}
