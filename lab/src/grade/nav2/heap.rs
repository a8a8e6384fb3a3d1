//! The priority queue nav2's `map_update_cspace` runs on: `std::priority_queue` over a
//! vector, as libstdc++ implements it, with nav2's comparator (`a < b` when `a`'s key is
//! larger, so the top is a smallest key). Which of several equal keys is on top depends
//! on the library's sift rules, and nav2's distances depend on that, so they are
//! reproduced here rather than any binary heap:
//!
//! - **push** appends the element and moves it up while its parent compares less than
//!   it (the parent's key is strictly larger): an equal key never passes its parent.
//! - **pop** takes the last element out, moves the top into the last slot, then walks
//!   the hole from the root down to a leaf, always into the second (right) child unless
//!   the right child compares less than the left (its key strictly larger), with the odd
//!   single left child at the end of an even-length heap; the taken element is then
//!   pushed up from that leaf as in push.

use alloc::vec::Vec;

/// Something with a priority key (smaller pops first).
pub trait Keyed: Copy {
    /// The key nav2's comparator reads (a float32 in nav2).
    fn key(&self) -> f32;
}

/// nav2's comparator: `a` comes after `b` when `a`'s key is larger.
fn less<T: Keyed>(a: &T, b: &T) -> bool {
    a.key() > b.key()
}

/// A `std::priority_queue` with libstdc++'s heap algorithms.
#[derive(Debug, Clone, Default)]
pub struct StdHeap<T: Keyed> {
    v: Vec<T>,
}

impl<T: Keyed> StdHeap<T> {
    /// An empty queue.
    pub fn new() -> StdHeap<T> {
        StdHeap { v: Vec::new() }
    }

    /// Elements queued.
    pub fn len(&self) -> usize {
        self.v.len()
    }

    /// Whether nothing is queued.
    pub fn is_empty(&self) -> bool {
        self.v.is_empty()
    }

    /// The top element (`Q.top()`), if any.
    pub fn top(&self) -> Option<T> {
        self.v.first().copied()
    }

    /// The underlying vector, in heap order.
    pub fn as_slice(&self) -> &[T] {
        &self.v
    }

    /// `Q.push(x)`: `push_back`, then `push_heap`.
    pub fn push(&mut self, x: T) {
        self.v.push(x);
        let hole = self.v.len() - 1;
        self.sift_up(hole, 0, x);
    }

    /// `Q.pop()`: `pop_heap`, then `pop_back`; returns the element removed.
    pub fn pop(&mut self) -> Option<T> {
        let n = self.v.len();
        if n > 1 {
            let value = self.v[n - 1];
            self.v[n - 1] = self.v[0];
            self.adjust(0, n - 1, value);
        }
        self.v.pop()
    }

    /// libstdc++'s `__push_heap`: moves `value` up from `hole` (not above `top`).
    fn sift_up(&mut self, mut hole: usize, top: usize, value: T) {
        while hole > top {
            let parent = (hole - 1) / 2;
            if !less(&self.v[parent], &value) {
                break;
            }
            self.v[hole] = self.v[parent];
            hole = parent;
        }
        self.v[hole] = value;
    }

    /// libstdc++'s `__adjust_heap` on the first `len` elements: the hole at `hole` walks
    /// down to a leaf, then `value` is pushed up from there.
    fn adjust(&mut self, mut hole: usize, len: usize, value: T) {
        let top = hole;
        let mut second = hole;
        while second < (len - 1) / 2 {
            second = 2 * (second + 1);
            if less(&self.v[second], &self.v[second - 1]) {
                second -= 1;
            }
            self.v[hole] = self.v[second];
            hole = second;
        }
        if len & 1 == 0 && second == (len - 2) / 2 {
            second = 2 * (second + 1);
            self.v[hole] = self.v[second - 1];
            hole = second - 1;
        }
        self.sift_up(hole, top, value);
    }
}
