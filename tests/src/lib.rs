//! Cross-crate tests of inloop: the clinic's determinism, the table's orderings on the
//! book seed, and the honesty of the README's errata. The tests live in `tests/tests/`;
//! the browser tests live in `tests/browser/`.
