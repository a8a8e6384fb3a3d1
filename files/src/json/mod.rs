//! JSON, one codec: [`JsonWriter`] for every report and file the workspace writes, with
//! numbers in [`fmt_f64`]'s one form (shared with the YAML and CSV writers), and
//! [`JsonReader`] for every JSON file it reads (weights files, model files), with numbers
//! read by the one decimal conversion, so the same bits give the same bytes and back,
//! natively and in the browser.

pub mod number;
pub mod reader;
pub mod writer;

pub use number::{fmt_f64, write_f64};
pub use reader::{JsonReader, JsonResult, Members};
pub use writer::JsonWriter;
