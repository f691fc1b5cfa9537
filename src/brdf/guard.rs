//! A per-thread count of the numerical guards the models take: a clamp of a denominator, a
//! non-finite intermediate replaced by the function's limit, an argument held inside the
//! domain of a table. A guard is part of a model's definition at the edge of its domain (it
//! never changes a value away from it); `prism stability` reads the count around every
//! evaluation, so the points where a guard decided the value are counted, not hidden
//! (docs/stability.md lists the guards and why each is there).
//!
//! The count is a thread-local `Cell` (no atomics, no effect on any value): renders pay one
//! increment per guard taken and never read it.

use std::cell::Cell;

thread_local! {
    static FIRED: Cell<u64> = const { Cell::new(0) };
}

/// Record that a guard decided a value.
#[inline]
pub fn fired() {
    FIRED.with(|c| c.set(c.get().wrapping_add(1)));
}

/// The guards taken on this thread so far (compare two readings).
#[inline]
pub fn count() -> u64 {
    FIRED.with(Cell::get)
}

/// `v` when finite, else `limit` with the guard counted: for a quotient whose exact value is
/// finite but whose factors overflowed (a lobe α → 0 at its peak, a grazing 1/(cos·cos)).
#[inline]
pub fn finite_or(v: f64, limit: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        fired();
        limit
    }
}

/// `min(v, max)` with the guard counted when `max` decides: a saturation far above any
/// physical value (10³⁰ sr⁻¹) that keeps f32 products finite. A NaN gives `max`, as
/// `f64::min` does.
#[inline]
pub fn at_most(v: f64, max: f64) -> f64 {
    if !(v <= max) {
        fired();
        max
    } else {
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_only_guards_taken() {
        let c0 = count();
        assert_eq!(finite_or(2.0, 0.0), 2.0);
        assert_eq!(count(), c0);
        assert_eq!(finite_or(f64::INFINITY, 0.0), 0.0);
        assert_eq!(finite_or(f64::NAN, 1.0), 1.0);
        assert_eq!(count(), c0 + 2);
        assert_eq!(at_most(1.0, 2.0), 1.0);
        assert_eq!(count(), c0 + 2);
        assert_eq!(at_most(3.0, 2.0), 2.0);
        assert_eq!(at_most(f64::NAN, 2.0), 2.0);
        assert_eq!(count(), c0 + 4);
    }
}
