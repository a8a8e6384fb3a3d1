//! JSON, written one way: [`JsonWriter`] for every report and file the workspace writes,
//! so the same bits give the same bytes natively and in the browser.

pub mod writer;

pub use writer::JsonWriter;
