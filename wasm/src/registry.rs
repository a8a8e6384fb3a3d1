//! The objects JavaScript holds, as numbers.
//!
//! A widget's state lives here, in a table per kind, and JavaScript holds only its handle:
//! a number. Every exported function takes the handle as its first argument and looks it
//! up, so a freed, forged or wrong-kind handle is an error naming it, never a pointer into
//! wasm memory (wasm-bindgen's own classes hand JavaScript the address of their state and
//! throw through Rust when it is null). Handles are never reused: one counter numbers
//! every object of every kind, so a stale handle cannot reach a newer object.
//!
//! A table is borrowed for the length of one call. A call into JavaScript meanwhile (a
//! canvas method while drawing, the grade's progress callback) may call back into the
//! module: a call on the same table is then answered "busy", never a second borrow.

use std::cell::{Cell, RefCell, RefMut};
use std::thread::LocalKey;

use wasm_bindgen::JsValue;

use crate::error::{WidgetError, WidgetResult};
use crate::js;

/// The largest handle: 2^53, the last integer a JavaScript number holds exactly.
const MAX_HANDLE: u64 = 1 << 53;

thread_local! {
    static NEXT: Cell<u64> = const { Cell::new(1) };
    /// How many objects of each kind made so far are alive, kept by every table's
    /// `insert` and `remove`, so `liveHandles` reads a count by the kind's name alone.
    static LIVE: RefCell<Vec<(&'static str, usize)>> = const { RefCell::new(Vec::new()) };
}

/// Adds `change` to the count of `what`'s live objects.
fn count(what: &'static str, change: isize) {
    LIVE.with(|live| {
        let mut live = live.borrow_mut();
        match live.iter_mut().find(|(k, _)| *k == what) {
            Some((_, n)) => *n = n.saturating_add_signed(change),
            None => live.push((what, change.max(0) as usize)),
        }
    });
}

/// How many objects called `what` are alive (0 for a kind never made).
pub fn alive(what: &str) -> usize {
    LIVE.with(|live| {
        let live = live.borrow();
        live.iter().find(|(k, _)| *k == what).map_or(0, |(_, n)| *n)
    })
}

/// A table of live objects of one kind, named `what` in messages. A page holds a handful
/// of each kind, so the table is a list searched in order (smaller code than a map, which
/// every kind would instantiate again).
pub struct Registry<T> {
    what: &'static str,
    items: RefCell<Vec<(u64, T)>>,
}

impl<T> Registry<T> {
    /// An empty table for objects called `what` (`"FilterTrainer"`, ...).
    pub const fn new(what: &'static str) -> Registry<T> {
        Registry {
            what,
            items: RefCell::new(Vec::new()),
        }
    }

    /// What the table's objects are called.
    pub fn what(&self) -> &'static str {
        self.what
    }

    fn busy(&self) -> WidgetError {
        WidgetError::new(format!(
            "the {} is busy: a call on it is still running (a callback may not call back into it)",
            self.what
        ))
    }

    /// Adds `item`; its handle.
    pub fn insert(&self, item: T) -> WidgetResult<f64> {
        let id = NEXT.with(|n| {
            let id = n.get();
            n.set(id + 1);
            id
        });
        if id >= MAX_HANDLE {
            return Err(WidgetError::new("this page has made too many objects"));
        }
        self.items
            .try_borrow_mut()
            .map_err(|_| self.busy())?
            .push((id, item));
        count(self.what, 1);
        Ok(id as f64)
    }

    /// The handle `handle` as a table key, or a message naming it.
    fn key(&self, handle: f64) -> WidgetResult<u64> {
        if !(1.0..MAX_HANDLE as f64).contains(&handle) || handle.fract() != 0.0 {
            return Err(WidgetError::new(format!(
                "{handle} is not a {} handle (handles are whole numbers from 1)",
                self.what
            )));
        }
        Ok(handle as u64)
    }

    fn missing(&self, id: u64) -> WidgetError {
        let made = NEXT.with(Cell::get);
        let why = if id < made {
            "it was freed, or is another kind of object"
        } else {
            "no object has this handle yet"
        };
        WidgetError::new(format!("no {} has handle {id}: {why}", self.what))
    }

    /// Runs `f` on the object with this handle.
    pub fn with<R>(
        &self,
        handle: f64,
        f: impl FnOnce(&mut T) -> WidgetResult<R>,
    ) -> WidgetResult<R> {
        f(&mut *self.slot(handle)?)
    }

    /// The object with this handle, borrowed for one call: the part of [`Registry::with`]
    /// that does not depend on the call, kept out of line so that it is compiled once per
    /// kind instead of once per export (a module's size budget).
    #[inline(never)]
    fn slot(&self, handle: f64) -> WidgetResult<RefMut<'_, T>> {
        let id = self.key(handle)?;
        let items = self.items.try_borrow_mut().map_err(|_| self.busy())?;
        RefMut::filter_map(items, |items| {
            items
                .iter_mut()
                .find(|(k, _)| *k == id)
                .map(|(_, item)| item)
        })
        .map_err(|_| self.missing(id))
    }

    /// Removes the object with this handle (its memory is released).
    pub fn remove(&self, handle: f64) -> WidgetResult<()> {
        let id = self.key(handle)?;
        let removed = {
            let mut items = self.items.try_borrow_mut().map_err(|_| self.busy())?;
            let at = items.iter().position(|(k, _)| *k == id);
            at.map(|at| items.swap_remove(at))
        };
        // Dropped after the table is released: a drop runs no JavaScript, but keep the
        // borrow short anyway.
        removed.map(drop).ok_or_else(|| self.missing(id))?;
        count(self.what, -1);
        Ok(())
    }

    /// How many objects of this kind are alive.
    pub fn len(&self) -> usize {
        self.items.try_borrow().map_or(0, |m| m.len())
    }

    /// Whether none is.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The handle argument of a call on a `what` (a number; the registry checks the rest).
pub fn handle(what: &str, value: &JsValue) -> WidgetResult<f64> {
    js::number(&format!("the {what} handle"), value)
}

/// Runs `f` on the object `handle` names in `table` (the thread-local registry of its kind).
pub fn with<T: 'static, R>(
    table: &'static LocalKey<Registry<T>>,
    handle_value: &JsValue,
    f: impl FnOnce(&mut T) -> WidgetResult<R>,
) -> WidgetResult<R> {
    table.with(|t| {
        let h = handle(t.what(), handle_value)?;
        t.with(h, f)
    })
}

/// Adds `item` to `table`; its handle.
pub fn insert<T: 'static>(table: &'static LocalKey<Registry<T>>, item: T) -> WidgetResult<f64> {
    table.with(|t| t.insert(item))
}

/// Drops the object `handle` names in `table`.
pub fn free<T: 'static>(
    table: &'static LocalKey<Registry<T>>,
    handle_value: &JsValue,
) -> WidgetResult<()> {
    table.with(|t| {
        let h = handle(t.what(), handle_value)?;
        t.remove(h)
    })
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn handles_are_never_reused_and_bad_ones_are_named() {
        let a: Registry<u32> = Registry::new("Thing");
        let b: Registry<u32> = Registry::new("Other");
        let h = a.insert(7).unwrap();
        assert_eq!(a.with(h, |v| Ok(*v)).unwrap(), 7);
        let e = b.with(h, |v| Ok(*v)).unwrap_err();
        assert!(e.0.contains("no Other has handle"), "{e}");
        a.remove(h).unwrap();
        let e = a.with(h, |v| Ok(*v)).unwrap_err();
        assert!(e.0.contains("freed"), "{e}");
        assert!(a.remove(h).is_err());
        let h2 = a.insert(8).unwrap();
        assert!(h2 > h);
        for bad in [0.0, -1.0, 1.5, f64::NAN, f64::INFINITY, 1e300] {
            let e = a.with(bad, |v| Ok(*v)).unwrap_err();
            assert!(e.0.contains("not a Thing handle"), "{bad}: {e}");
        }
        let e = a.with(h2 + 1000.0, |v| Ok(*v)).unwrap_err();
        assert!(e.0.contains("yet"), "{e}");
        // A reentrant call while the table is borrowed is refused, not a panic.
        let inner = a.with(h2, |_| Ok(a.with(h2, |v| Ok(*v)))).unwrap();
        assert!(inner.unwrap_err().0.contains("busy"));
        assert_eq!(a.len(), 1);
        assert_eq!(
            (alive("Thing"), alive("Other"), alive("Nothing")),
            (1, 0, 0)
        );
    }
}
