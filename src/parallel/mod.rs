//! Parallel regions, with or without rayon.
//!
//! With the cargo feature `parallel` (on by default) the regions run on weft's own rayon
//! pool ([`pool`]: fork-safe, sized by [`set_threads`]). Without it weft has no rayon and
//! starts no thread: the same code runs on the calling thread through [`serial`], whose
//! adapters carry rayon's method names and signatures (`par_iter`, `par_chunks_mut`,
//! `into_par_iter`, `fold`/`reduce` with identity closures, `join`, `install`, ...) over
//! std's iterators. Every file imports [`prelude`] instead of `rayon::prelude`, so one
//! source serves both builds.
//!
//! Results are bit-identical between the two builds, as they are between thread counts:
//! the parallel code splits its sums into fixed chunks whose partial results are added in
//! chunk order, and reduces across chunks only with order-free operations (min, max); the
//! serial adapters visit the same chunks in that order.

#[cfg(feature = "parallel")]
mod pool;
#[cfg(not(feature = "parallel"))]
mod serial;

#[cfg(feature = "parallel")]
pub use pool::{current_thread_index, install, join, threads};
#[cfg(not(feature = "parallel"))]
pub use serial::{current_thread_index, install, join, threads};

#[cfg(all(test, feature = "parallel"))]
pub use pool::in_pool;
#[cfg(all(test, not(feature = "parallel")))]
pub use serial::in_pool;

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicUsize, Ordering};

/// What the library's files import for their parallel iterators: rayon's prelude with the
/// `parallel` feature, the serial adapters of the same names without it.
pub mod prelude {
    #[cfg(feature = "parallel")]
    pub use rayon::prelude::*;

    #[cfg(not(feature = "parallel"))]
    pub use super::serial::prelude::*;
}

/// The largest count [`set_threads`] accepts: far beyond any machine weft runs on, low
/// enough that a garbage value is refused before threads are spawned for it.
pub const MAX_THREADS: usize = 4096;

/// The requested thread count; 0 = automatic.
static THREADS: AtomicUsize = AtomicUsize::new(0);

/// Sets the number of threads weft computes with, for every later call in this process:
/// 0 = automatic (`RAYON_NUM_THREADS`, else one per available core), 1 = the calling thread
/// only (no worker thread is started), n = a pool of n workers. Calls already running finish
/// with the count they started with. Results are bit-identical for every count. Built
/// without the `parallel` feature, weft runs every call on the calling thread whatever the
/// count; the count is still checked against [`MAX_THREADS`].
pub fn set_threads(threads: usize) -> Result<()> {
    if threads > MAX_THREADS {
        return Err(Error::invalid_argument(format!(
            "thread count {threads} is above the limit of {MAX_THREADS} (0 = automatic)"
        )));
    }
    THREADS.store(threads, Ordering::SeqCst);
    Ok(())
}

/// The count [`set_threads`] was last given (0 = automatic).
#[cfg(feature = "parallel")]
fn requested() -> usize {
    THREADS.load(Ordering::SeqCst)
}
