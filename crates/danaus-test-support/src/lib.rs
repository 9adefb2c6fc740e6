//! # danaus-test-support
//!
//! Helpers shared by the test suites of the Danaus crates (a path dev-dependency only,
//! never published):
//!
//! - [`CountingAllocator`] and [`allocations`]: a global allocator that counts the
//!   allocations of the calling thread, to prove a hot path allocation-free;
//! - [`richardson`] and [`central_difference`]: finite differences whose truncation error
//!   is O(h^4), to check exact derivatives;
//! - [`Rng`]: a tiny seeded xorshift generator for deterministic random cases;
//! - [`rel`], [`max_abs`]: tolerance helpers;
//! - [`xlsx`]: a minimal .xlsx writer (a CSV table as a one-sheet workbook).
//!
//! ```
//! use danaus_test_support::{central_difference, richardson};
//! // d/dx sin x at x = 0.3, to O(h^4).
//! let d = richardson(|h| central_difference(f64::sin, 0.3, h), 1e-3);
//! assert!((d - 0.3f64.cos()).abs() < 1e-12);
//! ```

pub mod xlsx;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// A 3-vector of `f64` (the same type as `danaus_lie::Vec3`).
pub type Vec3 = nalgebra::Vector3<f64>;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// A global allocator that counts the allocations (and reallocations) made by each thread.
///
/// Only the calling thread is counted, so the test harness's own threads do not disturb a
/// test. Install it in the one test binary of a crate:
///
/// ```ignore
/// #[global_allocator]
/// static GLOBAL: danaus_test_support::CountingAllocator = danaus_test_support::CountingAllocator;
/// ```
pub struct CountingAllocator;

fn count() {
    // `try_with`: the thread-local may already be gone while a thread shuts down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// The number of allocations the calling thread has made so far (zero unless
/// [`CountingAllocator`] is the global allocator).
pub fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

/// The central difference `(f(x + h) - f(x - h)) / (2h)`, error `c2 h^2 + c4 h^4 + ...`.
pub fn central_difference<T>(f: impl Fn(f64) -> T, x: f64, h: f64) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>,
{
    (f(x + h) - f(x - h)) * (0.5 / h)
}

/// Richardson extrapolation of a central difference `d(h)` (error `c2 h^2 + c4 h^4 + ...`):
/// `(4 d(h/2) - d(h)) / 3` cancels the `h^2` term, so the truncation error is O(h^4) and a
/// larger step (less round-off) reaches the same accuracy.
pub fn richardson<T>(d: impl Fn(f64) -> T, h: f64) -> T
where
    T: std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>,
{
    (d(0.5 * h) * 4.0 - d(h)) * (1.0 / 3.0)
}

/// A deterministic xorshift generator (Marsaglia 2003, shifts 13/7/17) for random test
/// cases that repeat on every run.
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed (any seed, zero included, gives a non-zero state).
    pub fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }
    /// The next number, uniform in `[-1, 1)` on a 2^-52 grid.
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    /// A number uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * 0.5 * (self.next_f64() + 1.0)
    }
    /// A vector with components uniform in `[-scale, scale)`.
    pub fn vec3(&mut self, scale: f64) -> Vec3 {
        Vec3::new(self.next_f64(), self.next_f64(), self.next_f64()) * scale
    }
}

/// The relative difference `|a - b| / |b|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The largest absolute entry of a matrix or vector.
pub fn max_abs<R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_is_fourth_order() {
        // Halving h should divide the error by ~16 (O(h^4)); exp has all derivatives 1.
        let e = |h: f64| (richardson(|h| central_difference(f64::exp, 0.0, h), h) - 1.0).abs();
        let ratio = e(0.2) / e(0.1);
        assert!((12.0..20.0).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn rng_is_in_range_and_repeats() {
        let (mut a, mut b) = (Rng::new(7), Rng::new(7));
        for _ in 0..1000 {
            let x = a.next_f64();
            assert!((-1.0..1.0).contains(&x));
            assert_eq!(x, b.next_f64());
        }
    }
}
