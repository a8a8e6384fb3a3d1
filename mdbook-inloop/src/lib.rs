//! mdbook-inloop: an mdBook preprocessor that brings the Chapter 25 widgets of inloop into
//! a book. One `[preprocessor.inloop]` table in `book.toml`; in the chapters,
//! `{{#inloop clinic sigma-hit=0.05}}` (a widget, on its own line) and
//! `{{#inloop-value hand_tuned.ece}}` (a figure of the claims register in a sentence, with
//! its verdict's badge). The widgets' files are embedded in the binary and written into
//! the book's `src/inloop/` on every build (only when changed, only the modules the book
//! uses); each page with a directive gets the loader with paths right at its depth.

pub mod assets;
pub mod book;
pub mod config;
pub mod directive;
pub mod error;
pub mod figures;
pub mod widgets;

pub use book::{preprocess, Report, TESTED_MDBOOK};
pub use config::{HashMode, Options};
pub use error::Error;
