//! JSON, written one way: [`JsonWriter`] for every report and file the workspace writes,
//! with numbers in [`fmt_f64`]'s one form (shared with the YAML and CSV writers), so the
//! same bits give the same bytes natively and in the browser.

pub mod number;
pub mod writer;

pub use number::{fmt_f64, write_f64};
pub use writer::JsonWriter;
