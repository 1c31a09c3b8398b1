//! The parallel regions without rayon (the `parallel` feature off): everything runs on the
//! calling thread, in order.
//!
//! [`Serial`] wraps a std iterator and offers the rayon methods weft's code calls, with
//! rayon's signatures, so the same source compiles against either prelude. It implements
//! only those methods, and deliberately not `Iterator`: a std-only method used in a parallel
//! chain would then fail to build here as it fails against rayon. Order is std's: a
//! `collect` gives rayon's order (which rayon keeps for indexed iterators), and `reduce`
//! combines the items left to right where rayon combines the pieces of its split in a tree;
//! the library reduces that way only with order-free operations (min, max), so the result
//! is rayon's for any split.

/// The number of threads a call computes with: always the calling thread alone.
pub fn threads() -> usize {
    1
}

/// The calling thread is never a worker of a pool.
pub fn current_thread_index() -> Option<usize> {
    None
}

/// `op()` on the calling thread (rayon's `ThreadPool::install` without a pool).
pub fn install<R: Send>(op: impl FnOnce() -> R + Send) -> R {
    op()
}

/// `(a(), b())` on the calling thread, in that order (rayon's `join` without a pool).
pub fn join<RA: Send, RB: Send>(
    a: impl FnOnce() -> RA + Send,
    b: impl FnOnce() -> RB + Send,
) -> (RA, RB) {
    let ra = a();
    (ra, b())
}

/// `op()`: without rayon there is no pool to run it in, whatever `threads` is.
#[cfg(test)]
pub fn in_pool<R: Send>(_threads: usize, op: impl FnOnce() -> R + Send) -> R {
    op()
}

/// A "parallel" iterator that runs on the calling thread: std's iterator `I` behind
/// rayon's method names.
#[derive(Debug, Clone)]
#[must_use = "like rayon's parallel iterators, a Serial does nothing until consumed"]
pub struct Serial<I>(I);

impl<I: Iterator> IntoIterator for Serial<I> {
    type Item = I::Item;
    type IntoIter = I;
    fn into_iter(self) -> I {
        self.0
    }
}

impl<I: Iterator> Serial<I> {
    pub fn map<R, F: Fn(I::Item) -> R + Sync + Send>(self, f: F) -> Serial<std::iter::Map<I, F>> {
        Serial(self.0.map(f))
    }

    pub fn enumerate(self) -> Serial<std::iter::Enumerate<I>> {
        Serial(self.0.enumerate())
    }

    /// rayon's `zip`: with anything that is (serially) a parallel iterator.
    pub fn zip<Z: IntoParallelIterator>(self, other: Z) -> Serial<std::iter::Zip<I, Z::Iter>> {
        Serial(self.0.zip(other.into_par_iter().0))
    }

    /// rayon's `flat_map_iter`: each item's serial iterator, in order.
    pub fn flat_map_iter<U: IntoIterator, F: Fn(I::Item) -> U + Sync + Send>(
        self,
        f: F,
    ) -> Serial<std::iter::FlatMap<I, U, F>> {
        Serial(self.0.flat_map(f))
    }

    pub fn for_each<F: Fn(I::Item) + Sync + Send>(self, f: F) {
        self.0.for_each(f)
    }

    pub fn collect<C: FromIterator<I::Item>>(self) -> C {
        self.0.collect()
    }

    pub fn sum<S: std::iter::Sum<I::Item>>(self) -> S {
        self.0.sum()
    }

    /// rayon's `reduce`: `identity()` combined with every item in order.
    pub fn reduce<
        ID: Fn() -> I::Item + Sync + Send,
        F: Fn(I::Item, I::Item) -> I::Item + Sync + Send,
    >(
        self,
        identity: ID,
        op: F,
    ) -> I::Item {
        self.0.fold(identity(), op)
    }
}

/// rayon's `IntoParallelIterator`, for everything std can iterate by value.
pub trait IntoParallelIterator {
    type Iter: Iterator<Item = Self::Item>;
    type Item;
    fn into_par_iter(self) -> Serial<Self::Iter>;
}

impl<T: IntoIterator> IntoParallelIterator for T {
    type Iter = T::IntoIter;
    type Item = T::Item;
    fn into_par_iter(self) -> Serial<T::IntoIter> {
        Serial(self.into_iter())
    }
}

/// rayon's `IntoParallelRefIterator` (`par_iter`), for everything std iterates by reference.
pub trait IntoParallelRefIterator<'data> {
    type Iter: Iterator<Item = Self::Item>;
    type Item: 'data;
    fn par_iter(&'data self) -> Serial<Self::Iter>;
}

impl<'data, T: 'data + ?Sized> IntoParallelRefIterator<'data> for T
where
    &'data T: IntoIterator,
{
    type Iter = <&'data T as IntoIterator>::IntoIter;
    type Item = <&'data T as IntoIterator>::Item;
    fn par_iter(&'data self) -> Serial<Self::Iter> {
        Serial(self.into_iter())
    }
}

/// rayon's `IntoParallelRefMutIterator` (`par_iter_mut`), for everything std iterates by
/// mutable reference.
pub trait IntoParallelRefMutIterator<'data> {
    type Iter: Iterator<Item = Self::Item>;
    type Item: 'data;
    fn par_iter_mut(&'data mut self) -> Serial<Self::Iter>;
}

impl<'data, T: 'data + ?Sized> IntoParallelRefMutIterator<'data> for T
where
    &'data mut T: IntoIterator,
{
    type Iter = <&'data mut T as IntoIterator>::IntoIter;
    type Item = <&'data mut T as IntoIterator>::Item;
    fn par_iter_mut(&'data mut self) -> Serial<Self::Iter> {
        Serial(self.into_iter())
    }
}

/// rayon's `ParallelSlice` (`par_chunks`).
pub trait ParallelSlice<T> {
    fn par_chunks(&self, chunk_size: usize) -> Serial<std::slice::Chunks<'_, T>>;
}

impl<T> ParallelSlice<T> for [T] {
    fn par_chunks(&self, chunk_size: usize) -> Serial<std::slice::Chunks<'_, T>> {
        Serial(self.chunks(chunk_size))
    }
}

/// rayon's `ParallelSliceMut` (`par_chunks_mut`).
pub trait ParallelSliceMut<T> {
    fn par_chunks_mut(&mut self, chunk_size: usize) -> Serial<std::slice::ChunksMut<'_, T>>;
}

impl<T> ParallelSliceMut<T> for [T] {
    fn par_chunks_mut(&mut self, chunk_size: usize) -> Serial<std::slice::ChunksMut<'_, T>> {
        Serial(self.chunks_mut(chunk_size))
    }
}

/// The names rayon's prelude brings in that weft's code uses.
pub mod prelude {
    pub use super::{
        IntoParallelIterator, IntoParallelRefIterator, IntoParallelRefMutIterator, ParallelSlice,
        ParallelSliceMut,
    };
}

#[cfg(test)]
mod tests {
    use super::prelude::*;
    use super::*;

    #[test]
    fn regions_run_on_the_calling_thread_in_order() {
        let caller = std::thread::current().id();
        let order = std::sync::Mutex::new(Vec::new());
        let (a, b) = join(
            || {
                order.lock().unwrap().push('a');
                std::thread::current().id()
            },
            || {
                order.lock().unwrap().push('b');
                std::thread::current().id()
            },
        );
        assert_eq!((a, b), (caller, caller));
        assert_eq!(*order.lock().unwrap(), ['a', 'b']);
        assert_eq!(install(|| std::thread::current().id()), caller);
        assert_eq!(current_thread_index(), None);
        crate::parallel::set_threads(3).expect("a valid count");
        assert_eq!(threads(), 1, "any count runs on the calling thread");
        assert!(crate::parallel::set_threads(crate::parallel::MAX_THREADS + 1).is_err());
    }

    /// The adapters keep rayon's order: zip, enumerate, chunks and collect line up item by
    /// item, and reduce starts from the identity.
    #[test]
    fn adapters_keep_the_order_of_the_items() {
        let a: Vec<u32> = (0..10).collect();
        let mut b = vec![0u32; 10];
        b.par_chunks_mut(3)
            .zip(a.par_chunks(3))
            .enumerate()
            .for_each(|(c, (out, inp))| {
                for (o, i) in out.iter_mut().zip(inp) {
                    *o = 100 * c as u32 + i;
                }
            });
        assert_eq!(b, [0, 1, 2, 103, 104, 105, 206, 207, 208, 309]);
        let pairs: Vec<(u32, u32)> = a
            .par_iter()
            .map(|&x| x)
            .zip(b.par_iter_mut().map(|y| *y))
            .collect();
        assert_eq!(pairs[4], (4, 104));
        let flat: Vec<u32> = (0..3u32).into_par_iter().flat_map_iter(|i| 0..i).collect();
        assert_eq!(flat, [0, 0, 1]);
        assert_eq!((1..5u32).into_par_iter().reduce(|| 10, |x, y| x * y), 240);
        assert_eq!(a.par_iter().sum::<u32>(), 45);
    }
}
