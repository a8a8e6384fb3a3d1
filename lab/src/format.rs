//! How the register, the clinic's reports, the page and the book print a figure: one
//! function, on the bottom floor, so the clinic need not reach into the register for it.

use alloc::string::String;

/// A figure for a table: four decimals, or four significant digits in e-notation where
/// four decimals would hide it (the register's format, also the page's and the book's
/// inline figures').
pub fn number(v: f64) -> String {
    if v != 0.0 && v.abs() < 1e-3 && v.is_finite() {
        alloc::format!("{v:.3e}")
    } else {
        alloc::format!("{v:.4}")
    }
}
