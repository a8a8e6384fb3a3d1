//! A minimal JSON writer, so the reports' numbers leave the engine as the same bytes
//! natively and in the browser.
//!
//! Numbers are written by [`write_f64`], the one float formatter (shortest round-trip, a
//! pure integer algorithm, the form the YAML and CSV writers use too), so identical bits
//! give identical text on every platform. Non-finite numbers become `null`.

use alloc::string::String;
use core::fmt::Write;

use super::number::write_f64;

/// Builds one JSON document into a string; keys and values are written in call order.
#[derive(Debug, Default)]
pub struct JsonWriter {
    out: String,
    /// For each open container: has it received its first element yet?
    first: alloc::vec::Vec<bool>,
}

impl JsonWriter {
    /// An empty document.
    pub fn new() -> Self {
        Self::default()
    }

    fn separate(&mut self) {
        if let Some(first) = self.first.last_mut() {
            if *first {
                *first = false;
            } else {
                self.out.push(',');
            }
        }
    }

    fn string_literal(&mut self, s: &str) {
        self.out.push('"');
        for c in s.chars() {
            match c {
                '"' => self.out.push_str("\\\""),
                '\\' => self.out.push_str("\\\\"),
                '\n' => self.out.push_str("\\n"),
                '\r' => self.out.push_str("\\r"),
                '\t' => self.out.push_str("\\t"),
                c if (c as u32) < 0x20 => {
                    let _ = write!(self.out, "\\u{:04x}", c as u32);
                }
                c => self.out.push(c),
            }
        }
        self.out.push('"');
    }

    /// Writes `"key":` inside an object.
    pub fn key(&mut self, key: &str) -> &mut Self {
        self.separate();
        self.string_literal(key);
        self.out.push(':');
        // The value that follows must not be separated again.
        if let Some(first) = self.first.last_mut() {
            *first = true;
        }
        self
    }

    /// Opens an object `{`.
    pub fn begin_object(&mut self) -> &mut Self {
        self.separate();
        self.out.push('{');
        self.first.push(true);
        self
    }

    /// Closes the innermost object.
    pub fn end_object(&mut self) -> &mut Self {
        self.first.pop();
        self.out.push('}');
        self.after_value();
        self
    }

    /// Opens an array `[`.
    pub fn begin_array(&mut self) -> &mut Self {
        self.separate();
        self.out.push('[');
        self.first.push(true);
        self
    }

    /// Closes the innermost array.
    pub fn end_array(&mut self) -> &mut Self {
        self.first.pop();
        self.out.push(']');
        self.after_value();
        self
    }

    fn after_value(&mut self) {
        if let Some(first) = self.first.last_mut() {
            *first = false;
        }
    }

    /// A number ([`write_f64`]'s shortest round-trip text; `null` if not finite).
    pub fn number(&mut self, value: f64) -> &mut Self {
        self.separate();
        if value.is_finite() {
            write_f64(&mut self.out, value);
        } else {
            self.out.push_str("null");
        }
        self.after_value();
        self
    }

    /// An integer.
    pub fn integer(&mut self, value: u64) -> &mut Self {
        self.separate();
        let _ = write!(self.out, "{value}");
        self.after_value();
        self
    }

    /// `null`.
    pub fn null(&mut self) -> &mut Self {
        self.separate();
        self.out.push_str("null");
        self.after_value();
        self
    }

    /// A boolean.
    pub fn boolean(&mut self, value: bool) -> &mut Self {
        self.separate();
        self.out.push_str(if value { "true" } else { "false" });
        self.after_value();
        self
    }

    /// A string.
    pub fn string(&mut self, value: &str) -> &mut Self {
        self.separate();
        self.string_literal(value);
        self.after_value();
        self
    }

    /// `"key": number` in one call.
    pub fn field_number(&mut self, key: &str, value: f64) -> &mut Self {
        self.key(key).number(value)
    }

    /// `"key": integer` in one call.
    pub fn field_integer(&mut self, key: &str, value: u64) -> &mut Self {
        self.key(key).integer(value)
    }

    /// `"key": "string"` in one call.
    pub fn field_string(&mut self, key: &str, value: &str) -> &mut Self {
        self.key(key).string(value)
    }

    /// `"key": bool` in one call.
    pub fn field_bool(&mut self, key: &str, value: bool) -> &mut Self {
        self.key(key).boolean(value)
    }

    /// `"key": [numbers]` in one call.
    pub fn field_numbers(&mut self, key: &str, values: &[f64]) -> &mut Self {
        self.key(key).begin_array();
        for &v in values {
            self.number(v);
        }
        self.end_array()
    }

    /// The finished document.
    pub fn finish(self) -> String {
        self.out
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn writes_nested_documents() {
        let mut w = JsonWriter::new();
        w.begin_object()
            .field_string("name", "a \"quoted\"\nline")
            .field_number("x", 0.1)
            .field_number("bad", f64::NAN)
            .field_numbers("v", &[1.0, -2.5e-8])
            .key("rows")
            .begin_array();
        w.begin_object()
            .field_integer("n", 3)
            .field_bool("ok", true)
            .end_object();
        w.begin_object().end_object();
        w.end_array().end_object();
        assert_eq!(
            w.finish(),
            r#"{"name":"a \"quoted\"\nline","x":0.1,"bad":null,"v":[1.0,-2.5e-8],"rows":[{"n":3,"ok":true},{}]}"#
        );
    }
}
