//! The median of a growing sequence, read after every step without sorting it again.
//!
//! The Tempering Lab reports the median tracking error over the whole run on every
//! snapshot; sorting the run's errors for each one made a snapshot's cost grow with the
//! run (0.04 ms after a minute, 0.70 ms after ten in the soak). [`RunningMedian`] keeps the
//! lower half in a max-heap and the upper half in a min-heap, so a push is O(log n) and a
//! read O(1); [`median_in_place`] is the plain sort it must agree with bit for bit.

use alloc::collections::BinaryHeap;
use core::cmp::{Ordering, Reverse};

/// Median by sorting `values` in place (`total_cmp` order; the mean of the two middle
/// values for an even count); `None` if empty. The clinic's medians and the plain version
/// [`RunningMedian`] is held to.
pub fn median_in_place(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(values[n / 2]),
        _ => Some(0.5 * (values[n / 2 - 1] + values[n / 2])),
    }
}

/// An `f64` ordered by `total_cmp`, the order [`median_in_place`] sorts by.
#[derive(Debug, Clone, Copy)]
struct Total(f64);

impl PartialEq for Total {
    fn eq(&self, other: &Self) -> bool {
        self.0.total_cmp(&other.0) == Ordering::Equal
    }
}

impl Eq for Total {}

impl PartialOrd for Total {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Total {
    fn cmp(&self, other: &Self) -> Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// The median of every value pushed so far: the same number [`median_in_place`] gives for them.
#[derive(Debug, Clone, Default)]
pub struct RunningMedian {
    /// The lower half (and the middle value of an odd count), largest on top.
    low: BinaryHeap<Total>,
    /// The upper half, smallest on top.
    high: BinaryHeap<Reverse<Total>>,
}

impl RunningMedian {
    /// An empty sequence.
    pub fn new() -> RunningMedian {
        RunningMedian::default()
    }

    /// How many values were pushed.
    pub fn len(&self) -> usize {
        self.low.len() + self.high.len()
    }

    /// Whether nothing was pushed.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Forgets every value.
    pub fn clear(&mut self) {
        self.low.clear();
        self.high.clear();
    }

    /// Adds `x`, keeping `low` one longer than `high` or as long.
    pub fn push(&mut self, x: f64) {
        match self.low.peek() {
            Some(top) if Total(x) > *top => self.high.push(Reverse(Total(x))),
            _ => self.low.push(Total(x)),
        }
        if self.low.len() > self.high.len() + 1 {
            if let Some(top) = self.low.pop() {
                self.high.push(Reverse(top));
            }
        } else if self.high.len() > self.low.len() {
            if let Some(Reverse(bottom)) = self.high.pop() {
                self.low.push(bottom);
            }
        }
    }

    /// The median of the values pushed (0 if none, the lab's reading of an empty run).
    pub fn median(&self) -> f64 {
        match (self.low.peek(), self.high.peek()) {
            (None, _) => 0.0,
            (Some(lo), Some(Reverse(hi))) if self.low.len() == self.high.len() => {
                0.5 * (lo.0 + hi.0)
            }
            (Some(lo), _) => lo.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;
    use inloop_core::Rng;

    #[test]
    fn agrees_with_the_sort_after_every_push() {
        let mut rng = Rng::seed_from_u64(7);
        for case in 0..50 {
            let mut seen = Vec::new();
            let mut running = RunningMedian::new();
            assert_eq!(running.median(), 0.0);
            for _ in 0..(1 + case * 7) {
                // Ties and a spread of scales, as tracking errors have.
                let x = if rng.next_f64() < 0.2 {
                    0.25
                } else {
                    rng.next_f64() * 10f64.powi(case % 5 - 2)
                };
                seen.push(x);
                running.push(x);
                let plain = median_in_place(&mut seen.clone()).unwrap_or(0.0);
                assert_eq!(
                    running.median().to_bits(),
                    plain.to_bits(),
                    "case {case}, {} values",
                    seen.len()
                );
            }
            assert_eq!(running.len(), seen.len());
        }
    }

    #[test]
    fn empty_and_cleared_read_zero() {
        let mut running = RunningMedian::new();
        assert_eq!(running.median(), 0.0);
        running.push(3.0);
        running.push(1.0);
        assert_eq!(running.median(), 2.0);
        running.clear();
        assert!(running.is_empty());
        assert_eq!(running.median(), 0.0);
    }
}
