//! Arguments as the boundary read them, before any widget sees them: plain Rust values
//! with nothing of JavaScript left, so every check on them runs (and is fuzzed) natively.
//!
//! [`crate::js`] turns a JavaScript value into a [`Value`] with catching reads only; a
//! configuration object becomes [`Value::Object`] of leaves (nothing nested is read).
//! [`Fields`] then reads a configuration by name: unknown fields are refused, every field
//! has one type (a number is a number, a boolean a boolean: nothing is coerced), and each
//! message names the configuration and the field.

use crate::error::{clip, WidgetError, WidgetResult};

/// A JavaScript value as the boundary saw it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// `undefined` (or a missing argument).
    Undefined,
    /// `null`.
    Null,
    /// A boolean.
    Bool(bool),
    /// A number (any, NaN and the infinities included: the reader decides).
    Number(f64),
    /// A string, already held to the boundary's length limit.
    Str(String),
    /// A plain object's own fields, in order, each a leaf value.
    Object(Vec<(String, Value)>),
    /// Anything else, by what it is ("array", "function", "Map", "nested object", ...).
    Other(&'static str),
}

impl Value {
    /// What a message calls this value's type.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Undefined => "undefined",
            Value::Null => "null",
            Value::Bool(_) => "boolean",
            Value::Number(_) => "number",
            Value::Str(_) => "string",
            Value::Object(_) => "object",
            Value::Other(what) => what,
        }
    }
}

/// A number argument, refused if it is anything else.
pub fn number(what: &str, value: &Value) -> WidgetResult<f64> {
    match value {
        Value::Number(v) => Ok(*v),
        other => Err(WidgetError::new(format!(
            "{what} must be a number (got {})",
            other.kind()
        ))),
    }
}

/// A boolean argument, refused if it is anything else (`0.5` is not `true`).
pub fn boolean(what: &str, value: &Value) -> WidgetResult<bool> {
    match value {
        Value::Bool(v) => Ok(*v),
        other => Err(WidgetError::new(format!(
            "{what} must be true or false (got {})",
            other.kind()
        ))),
    }
}

/// A string argument, refused if it is anything else.
pub fn string<'a>(what: &str, value: &'a Value) -> WidgetResult<&'a str> {
    match value {
        Value::Str(s) => Ok(s),
        other => Err(WidgetError::new(format!(
            "{what} must be a string (got {})",
            other.kind()
        ))),
    }
}

/// A configuration object read by field name.
#[derive(Debug, Clone, PartialEq)]
pub struct Fields {
    what: &'static str,
    entries: Vec<(String, Value)>,
}

impl Fields {
    /// The fields of `value`, a configuration called `what` whose fields are `known`:
    /// `undefined` and `null` are an empty configuration, anything but a plain object is
    /// refused, and so is any field not in `known` or given twice.
    pub fn read(what: &'static str, value: Value, known: &[&str]) -> WidgetResult<Fields> {
        let entries = match value {
            Value::Undefined | Value::Null => Vec::new(),
            Value::Object(entries) => entries,
            other => {
                return Err(WidgetError::new(format!(
                    "{what} must be a plain object such as {{{}: ...}} (got {})",
                    known.first().copied().unwrap_or("field"),
                    other.kind()
                )))
            }
        };
        for (i, (key, _)) in entries.iter().enumerate() {
            if !known.contains(&key.as_str()) {
                return Err(WidgetError::new(format!(
                    "{what} has an unknown field '{}'; its fields are {}",
                    clip(key),
                    known.join(", ")
                )));
            }
            if entries[..i].iter().any(|(k, _)| k == key) {
                return Err(WidgetError::new(format!(
                    "{what} gives the field '{key}' twice"
                )));
            }
        }
        Ok(Fields { what, entries })
    }

    fn get(&self, key: &str) -> Option<&Value> {
        self.entries
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v)
            // An explicit `undefined` is the field left out (JavaScript's `{a: undefined}`).
            .filter(|v| **v != Value::Undefined)
    }

    /// The number in field `key`, if given.
    pub fn number(&self, key: &str) -> WidgetResult<Option<f64>> {
        self.get(key)
            .map(|v| number(&format!("{} field '{key}'", self.what), v))
            .transpose()
    }

    /// The boolean in field `key`, if given.
    pub fn boolean(&self, key: &str) -> WidgetResult<Option<bool>> {
        self.get(key)
            .map(|v| boolean(&format!("{} field '{key}'", self.what), v))
            .transpose()
    }

    /// The string in field `key`, if given.
    pub fn string(&self, key: &str) -> WidgetResult<Option<String>> {
        self.get(key)
            .map(|v| string(&format!("{} field '{key}'", self.what), v).map(str::to_string))
            .transpose()
    }

    /// The number in field `key`, refused if missing.
    pub fn required_number(&self, key: &str) -> WidgetResult<f64> {
        self.number(key)?
            .ok_or_else(|| WidgetError::new(format!("{} is missing the field '{key}'", self.what)))
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    fn obj(entries: &[(&str, Value)]) -> Value {
        Value::Object(
            entries
                .iter()
                .map(|(k, v)| (k.to_string(), v.clone()))
                .collect(),
        )
    }

    #[test]
    fn fields_are_typed_and_unknown_ones_refused() {
        let known = ["seed", "nParticles", "kappa"];
        let f = Fields::read(
            "tempering config",
            obj(&[("seed", Value::Number(3.0)), ("kappa", Value::Undefined)]),
            &known,
        )
        .unwrap();
        assert_eq!(f.number("seed").unwrap(), Some(3.0));
        assert_eq!(f.number("kappa").unwrap(), None);
        assert_eq!(f.number("nParticles").unwrap(), None);

        let e = Fields::read(
            "tempering config",
            obj(&[("nParticle", Value::Number(5.0))]),
            &known,
        )
        .unwrap_err();
        assert!(e.0.contains("unknown field 'nParticle'"), "{e}");
        let e = Fields::read("tempering config", Value::Other("array"), &known).unwrap_err();
        assert!(e.0.contains("plain object") && e.0.contains("array"), "{e}");
        let f = Fields::read(
            "tempering config",
            obj(&[("seed", Value::Bool(true))]),
            &known,
        )
        .unwrap();
        let e = f.number("seed").unwrap_err();
        assert_eq!(
            e.0,
            "tempering config field 'seed' must be a number (got boolean)"
        );
        let e = Fields::read(
            "tempering config",
            obj(&[("seed", Value::Number(1.0)), ("seed", Value::Number(2.0))]),
            &known,
        )
        .unwrap_err();
        assert!(e.0.contains("twice"), "{e}");
        assert!(Fields::read("tempering config", Value::Null, &known).is_ok());
        assert!(boolean("dark", &Value::Number(0.5)).is_err());
        assert_eq!(
            string("row id", &Value::Number(5.0)).unwrap_err().0,
            "row id must be a string (got number)"
        );
        let long = "k".repeat(1000);
        let e = Fields::read("tempering config", obj(&[(&long, Value::Null)]), &known).unwrap_err();
        assert!(e.0.len() < 300, "{e}");
    }
}
