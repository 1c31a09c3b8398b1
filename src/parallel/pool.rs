//! weft's own worker pool (the `parallel` feature): every parallel region of the library runs through [`install`]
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
//! The thread count is [`set_threads`](super::set_threads)' (0, the default: `RAYON_NUM_THREADS`, else the
//! available parallelism). A changed count builds a new pool on the next region; the old
//! one is dropped once the calls still running on it return. A count of one means the
//! calling thread only: each calling thread gets a pool of its own that has no worker
//! threads — rayon's `use_current_thread`, which registers the caller as the pool's only
//! worker, so every parallel iterator and join runs inline on it. Results never depend on
//! the count: every reduction adds fixed chunks in a fixed order.

use super::requested;
use rayon::ThreadPool;
use std::cell::{Cell, RefCell};
use std::sync::{Arc, Mutex, PoisonError};

/// The shared pool, the process that built it and the count it was built for.
struct Slot {
    pid: u32,
    threads: usize,
    pool: Arc<ThreadPool>,
}

/// Held while the pool is looked up or built, never while work runs: a fork while another
/// thread holds it would leave the child's copy locked.
static POOL: Mutex<Option<Slot>> = Mutex::new(None);

thread_local! {
    /// The calling thread's own pool for a count of one (built on first use; the thread
    /// is its only worker).
    static CALLER_POOL: RefCell<Option<Arc<ThreadPool>>> = const { RefCell::new(None) };
    /// Whether this thread is registered as the worker of its [`CALLER_POOL`]: rayon then
    /// reports it as a worker thread, which must not be mistaken for a caller's own pool.
    static IN_CALLER_POOL: Cell<bool> = const { Cell::new(false) };
}

/// The number of threads the next call computes with (the count
/// [`set_threads`](super::set_threads) was given, or for 0 the automatic one).
pub fn threads() -> usize {
    match requested() {
        0 => automatic_threads(),
        n => n,
    }
}

/// rayon's default count: `RAYON_NUM_THREADS` when it is a positive number, else the
/// available parallelism.
fn automatic_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Runs `op` on weft's pool (built on first use, rebuilt in a forked child or for a new
/// thread count), so that the parallel iterators and joins inside it use that pool. On a
/// rayon worker of a caller's pool already, `op` runs right there.
pub fn install<R: Send>(op: impl FnOnce() -> R + Send) -> R {
    let in_caller_pool = IN_CALLER_POOL.with(Cell::get);
    if rayon::current_thread_index().is_some() && !in_caller_pool {
        return op();
    }
    match requested() {
        1 => caller_pool().install(op),
        n => shared_pool(n).install(op),
    }
}

/// The index of the current thread in the rayon pool it is a worker of (weft's or a
/// caller's), `None` on any other thread.
pub fn current_thread_index() -> Option<usize> {
    rayon::current_thread_index()
}

/// `op` in a pool of its own of `threads` workers, as a Rust caller running weft inside
/// its own pool would: for the tests that compare results across thread counts.
#[cfg(test)]
pub fn in_pool<R: Send>(threads: usize, op: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a thread pool")
        .install(op)
}

/// `rayon::join(a, b)` on weft's pool.
pub fn join<RA: Send, RB: Send>(
    a: impl FnOnce() -> RA + Send,
    b: impl FnOnce() -> RB + Send,
) -> (RA, RB) {
    install(|| rayon::join(a, b))
}

/// This thread's pool without worker threads. A forked child's copy stays valid: its only
/// worker is the thread that forked, which is the one thread the child has.
fn caller_pool() -> Arc<ThreadPool> {
    CALLER_POOL.with(|slot| {
        let mut slot = slot.borrow_mut();
        if let Some(pool) = slot.as_ref() {
            return Arc::clone(pool);
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .use_current_thread()
            .thread_name(|i| format!("weft-worker-{i}"))
            .build();
        match pool {
            Ok(pool) => {
                IN_CALLER_POOL.with(|c| c.set(true));
                let pool = Arc::new(pool);
                *slot = Some(Arc::clone(&pool));
                pool
            }
            // Building a pool without threads has no resource to run out of; should rayon
            // still refuse, one shared worker keeps the single-thread promise for the work.
            Err(_) => shared_pool(1),
        }
    })
}

/// The shared pool of this process for `threads` (0 = automatic), built when there is none,
/// when it was built for another count, or when it was built by another process (this one
/// is a forked child of that one).
fn shared_pool(threads: usize) -> Arc<ThreadPool> {
    let pid = std::process::id();
    let mut slot = POOL.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(s) = slot
        .as_ref()
        .filter(|s| s.pid == pid && s.threads == threads)
    {
        return Arc::clone(&s.pool);
    }
    if let Some(stale) = slot.take() {
        if stale.pid != pid {
            // Built by the parent: see the module documentation.
            std::mem::forget(stale.pool);
        }
    }
    let pool = Arc::new(build(threads));
    *slot = Some(Slot {
        pid,
        threads,
        pool: Arc::clone(&pool),
    });
    pool
}

fn build(threads: usize) -> ThreadPool {
    let builder = || {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .thread_name(|i| format!("weft-worker-{i}"))
    };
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
    use crate::parallel::{set_threads, MAX_THREADS};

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
        let first = shared_pool(0);
        assert!(Arc::ptr_eq(&first, &shared_pool(0)));
        {
            let mut slot = POOL.lock().unwrap();
            let s = slot.as_mut().expect("built above");
            s.pid = s.pid.wrapping_add(1);
        }
        let second = shared_pool(0);
        assert!(!Arc::ptr_eq(&first, &second));
        assert_eq!(second.install(|| rayon::join(|| 1, || 2)), (1, 2));
        assert!(Arc::ptr_eq(&second, &shared_pool(0)));
    }

    /// Set for the child process of `no_region_uses_rayons_global_pool`.
    const DEAD_GLOBAL_POOL: &str = "WEFT_TEST_DEAD_GLOBAL_POOL";

    /// Runs the ignored test `name` of this binary in a process of its own with `env_var`
    /// set, and asserts that it passed. A child that hangs is killed.
    fn run_in_child(name: &str, env_var: &str) {
        use std::process::{Command, Stdio};
        use std::time::{Duration, Instant};
        let mut child = Command::new(std::env::current_exe().expect("the test binary"))
            .args(["--exact", name, "--ignored", "--test-threads=1"])
            .env(env_var, "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the test binary runs");
        // A watchdog, not a measurement: a hang would otherwise stall the test run for good.
        let deadline = Instant::now() + Duration::from_secs(600);
        while child.try_wait().expect("waitable").is_none() {
            if Instant::now() > deadline {
                let _ = child.kill();
                panic!("{name} hung");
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

    /// The state a forked child finds rayon's global pool in, made on purpose: a pool whose
    /// one worker never runs a job (it parks for good once started). The whole pipeline must
    /// still complete in that process, so no parallel region may reach the global pool.
    #[test]
    fn no_region_uses_rayons_global_pool() {
        run_in_child(
            "parallel::pool::tests::pipeline_with_a_dead_global_pool",
            DEAD_GLOBAL_POOL,
        );
    }

    /// Set for the child process of `thread_counts_give_the_same_bits`.
    const THREAD_COUNTS: &str = "WEFT_TEST_THREAD_COUNTS";

    /// `set_threads` changes the process-wide count, so its test runs in a process of its own.
    #[test]
    fn thread_counts_give_the_same_bits() {
        run_in_child(
            "parallel::pool::tests::thread_counts_in_a_process_of_their_own",
            THREAD_COUNTS,
        );
    }

    /// The threads of this process (Linux: one entry per thread in /proc/self/task).
    fn thread_count() -> usize {
        std::fs::read_dir("/proc/self/task").map_or(0, Iterator::count)
    }

    /// uv bits of 6 iterations on an 18240-face piece (the setup's parallel paths run too).
    fn flatten_bits() -> Vec<u64> {
        use crate::{generate, Constraints, Solver, SolverOptions};
        let mesh = generate::hemisphere(48, 1.0);
        let cut = crate::cut_to_disk(&mesh).expect("a disk");
        let options = SolverOptions {
            max_iterations: 6,
            ..SolverOptions::default()
        };
        let mut solver = Solver::new(cut.mesh(), &Constraints::new(), &options).expect("valid");
        solver.flatten().expect("flattens");
        solver.uv().iter().flatten().map(|x| x.to_bits()).collect()
    }

    #[test]
    #[ignore = "run by thread_counts_give_the_same_bits in a process of its own"]
    fn thread_counts_in_a_process_of_their_own() {
        if std::env::var_os(THREAD_COUNTS).is_none() {
            return;
        }
        let before = thread_count();
        set_threads(1).expect("a valid count");
        assert_eq!(threads(), 1);
        let caller = std::thread::current().id();
        let (a, b) = join(
            || std::thread::current().id(),
            || std::thread::current().id(),
        );
        assert_eq!((a, b), (caller, caller), "a count of 1 runs on the caller");
        let one = flatten_bits();
        assert_eq!(thread_count(), before, "a count of 1 starts no thread");

        set_threads(3).expect("a valid count");
        assert_eq!(threads(), 3);
        assert_eq!(flatten_bits(), one, "3 threads give the bits of 1");
        assert_eq!(thread_count(), before + 3, "a pool of 3 workers");
        assert_eq!(install(rayon::current_num_threads), 3);

        set_threads(2).expect("a valid count");
        assert_eq!(flatten_bits(), one, "2 threads give the bits of 1");
        assert_eq!(install(rayon::current_num_threads), 2);

        let refused = set_threads(MAX_THREADS + 1).expect_err("above the limit");
        assert_eq!(refused.kind, crate::ErrorKind::InvalidArgument);
        assert!(refused.to_string().contains("4097"), "{refused}");
        assert_eq!(threads(), 2, "a refused count changes nothing");

        set_threads(0).expect("automatic");
        assert_eq!(
            flatten_bits(),
            one,
            "the automatic count gives the bits of 1"
        );
        assert!(threads() >= 1);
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
        let obj = crate::io::obj::to_obj_string(piece, &uv).expect("an OBJ");
        assert_eq!(crate::io::read_obj_str(&obj).expect("reads back"), *piece);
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
