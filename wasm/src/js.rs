//! The one place this crate reads a JavaScript value: every read that could run the
//! caller's code (a getter, a Proxy trap, a revoked Proxy) goes through an import declared
//! `catch`, so a JavaScript exception comes back as an error here and never unwinds
//! through Rust (an exception unwinding through wasm leaves the shadow stack and any
//! borrow it passed in an undefined state). Sizes are read and checked before anything is
//! copied into wasm memory.
//!
//! What comes out is plain Rust: a [`Value`] for a configuration object (its own fields,
//! one level), a `String`, a `Vec`. The checks on those values live in [`crate::input`]
//! and the view models, which run natively too.

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::error::{clip, WidgetError, WidgetResult};
use crate::input::Value;
use crate::limits::{MAX_CONFIG_FIELDS, MAX_FIELD_CHARS, MAX_ID_CHARS};

#[wasm_bindgen]
extern "C" {
    /// Any object or primitive whose properties are read through `Reflect` or a getter.
    type Any;

    #[wasm_bindgen(method, getter, catch)]
    fn length(this: &Any) -> Result<JsValue, JsValue>;

    #[wasm_bindgen(js_namespace = Reflect, js_name = getPrototypeOf, catch)]
    fn prototype_of(target: &JsValue) -> Result<JsValue, JsValue>;

    #[wasm_bindgen(js_namespace = Reflect, js_name = ownKeys, catch)]
    fn own_keys(target: &JsValue) -> Result<JsValue, JsValue>;

    #[wasm_bindgen(js_namespace = Reflect, js_name = get, catch)]
    fn reflect_get(target: &JsValue, key: &JsValue) -> Result<JsValue, JsValue>;

    #[wasm_bindgen(js_namespace = Array, js_name = isArray, catch)]
    fn is_array(value: &JsValue) -> Result<bool, JsValue>;

    #[wasm_bindgen(js_namespace = ArrayBuffer, js_name = isView, catch)]
    fn is_view(value: &JsValue) -> Result<bool, JsValue>;

    #[wasm_bindgen(js_namespace = Object, js_name = hasOwn, catch)]
    fn has_own(target: &JsValue, key: &str) -> Result<bool, JsValue>;

    #[wasm_bindgen(thread_local_v2, js_namespace = Float64Array, js_name = prototype)]
    static F64_PROTOTYPE: JsValue;

    #[wasm_bindgen(thread_local_v2, js_namespace = Uint8Array, js_name = prototype)]
    static U8_PROTOTYPE: JsValue;

    #[wasm_bindgen(thread_local_v2, js_namespace = Object, js_name = prototype)]
    static OBJECT_PROTOTYPE: JsValue;
}

/// What a message calls the type of `value` (`typeof`, with arrays and `null` told apart).
pub fn kind(value: &JsValue) -> &'static str {
    if value.is_undefined() {
        "undefined"
    } else if value.is_null() {
        "null"
    } else if value.as_bool().is_some() {
        "boolean"
    } else if value.as_f64().is_some() {
        "number"
    } else if value.is_string() {
        "string"
    } else if value.is_function() {
        "function"
    } else if value.is_symbol() {
        "symbol"
    } else if value.is_bigint() {
        "bigint"
    } else {
        match is_array(value) {
            Ok(true) => "array",
            Ok(false) => "object",
            Err(_) => "revoked Proxy",
        }
    }
}

/// A short description of a JavaScript exception for a message: an Error's message,
/// clipped, or the thrown value's type (nothing that could throw again is called).
pub fn describe_exception(e: &JsValue) -> String {
    let text = |s: &JsValue| match js_length(s) {
        Ok(n) if n <= 4096.0 => s.as_string().map(|s| clip(&s)),
        Ok(n) => Some(format!("a message of {n} characters")),
        Err(_) => None,
    };
    if e.is_string() {
        if let Some(t) = text(e) {
            return t;
        }
    }
    if e.is_object() {
        if let Ok(m) = reflect_get(e, &JsValue::from_str("message")) {
            if m.is_string() {
                if let Some(t) = text(&m) {
                    return t;
                }
            }
        }
    }
    format!("a thrown {}", kind(e))
}

/// The `length` property of a string or typed array, read catching.
fn js_length(value: &JsValue) -> Result<f64, JsValue> {
    let n = value.unchecked_ref::<Any>().length()?;
    n.as_f64().ok_or(JsValue::UNDEFINED)
}

/// A number argument (NaN and the infinities pass: the caller's range check names them).
pub fn number(what: &str, value: &JsValue) -> WidgetResult<f64> {
    value
        .as_f64()
        .ok_or_else(|| WidgetError::new(format!("{what} must be a number (got {})", kind(value))))
}

/// A boolean argument: `true` or `false`, nothing coerced.
pub fn boolean(what: &str, value: &JsValue) -> WidgetResult<bool> {
    value.as_bool().ok_or_else(|| {
        WidgetError::new(format!(
            "{what} must be true or false (got {})",
            kind(value)
        ))
    })
}

/// A string argument of at most `max_chars` UTF-16 units, its length checked before it
/// is copied (a 2^28-character id is refused without being read, and never echoed).
pub fn string(what: &str, value: &JsValue, max_chars: usize) -> WidgetResult<String> {
    if !value.is_string() {
        return Err(WidgetError::new(format!(
            "{what} must be a string (got {})",
            kind(value)
        )));
    }
    let n = js_length(value)
        .map_err(|_| WidgetError::new(format!("{what}: its length could not be read")))?;
    if n > max_chars as f64 {
        return Err(WidgetError::new(format!(
            "{what} is {n} characters long; at most {max_chars} are accepted"
        )));
    }
    value
        .as_string()
        .ok_or_else(|| WidgetError::new(format!("{what} could not be read as text")))
}

/// A short identifier argument (a row id, a loss name, ...).
pub fn id(what: &str, value: &JsValue) -> WidgetResult<String> {
    string(what, value, MAX_ID_CHARS)
}

/// A function argument.
pub fn function(what: &str, value: &JsValue) -> WidgetResult<js_sys::Function> {
    if value.is_function() {
        Ok(value.clone().unchecked_into())
    } else {
        Err(WidgetError::new(format!(
            "{what} must be a function (got {})",
            kind(value)
        )))
    }
}

/// The element count of a typed array `value` of exactly the prototype `proto` (no
/// subclass, no Proxy, no own `length` property: its length and its copy are then the
/// engine's own, which run no caller code), at most `max`.
fn typed_len(
    what: &str,
    value: &JsValue,
    type_name: &str,
    proto: &'static wasm_bindgen::JsThreadLocal<JsValue>,
    max: usize,
) -> WidgetResult<usize> {
    let exact = is_view(value).unwrap_or(false)
        && prototype_of(value).is_ok_and(|p| proto.with(|q| p == *q))
        && has_own(value, "length").is_ok_and(|own| !own);
    if !exact {
        return Err(WidgetError::new(format!(
            "{what} must be a {type_name} (got {})",
            kind(value)
        )));
    }
    let n = js_length(value)
        .map_err(|_| WidgetError::new(format!("{what}: its length could not be read")))?;
    if n > max as f64 {
        return Err(WidgetError::new(format!(
            "{what} has {n} values; at most {max} are accepted"
        )));
    }
    Ok(n as usize)
}

/// A `Float64Array` argument of at most `max` values, copied.
pub fn f64_array(what: &str, value: &JsValue, max: usize) -> WidgetResult<Vec<f64>> {
    let n = typed_len(what, value, "Float64Array", &F64_PROTOTYPE, max)?;
    if n == 0 {
        // A detached buffer reads as empty; copying from it would throw.
        return Ok(Vec::new());
    }
    Ok(value.unchecked_ref::<js_sys::Float64Array>().to_vec())
}

/// A `Uint8Array` argument of at most `max` bytes, copied.
pub fn u8_array(what: &str, value: &JsValue, max: usize) -> WidgetResult<Vec<u8>> {
    let n = typed_len(what, value, "Uint8Array", &U8_PROTOTYPE, max)?;
    if n == 0 {
        return Ok(Vec::new());
    }
    Ok(value.unchecked_ref::<js_sys::Uint8Array>().to_vec())
}

/// A leaf value inside a configuration object (nothing under it is read).
fn leaf(what: &str, key: &str, value: &JsValue) -> WidgetResult<Value> {
    Ok(if value.is_undefined() {
        Value::Undefined
    } else if value.is_null() {
        Value::Null
    } else if let Some(b) = value.as_bool() {
        Value::Bool(b)
    } else if let Some(n) = value.as_f64() {
        Value::Number(n)
    } else if value.is_string() {
        Value::Str(string(
            &format!("{what} field '{key}'"),
            value,
            MAX_ID_CHARS,
        )?)
    } else {
        Value::Other(kind(value))
    })
}

/// A configuration argument as a [`Value`]: a plain object (its prototype `Object.prototype`
/// or `null`) becomes its own string-keyed fields as leaves, at most
/// [`MAX_CONFIG_FIELDS`]; an array, a Map, a class instance or a Proxy that will not
/// answer is named as such. Every read catches.
pub fn config(what: &str, value: &JsValue) -> WidgetResult<Value> {
    if value.is_undefined() {
        return Ok(Value::Undefined);
    }
    if value.is_null() {
        return Ok(Value::Null);
    }
    if !value.is_object() {
        return Ok(Value::Other(kind(value)));
    }
    let unreadable = |e: JsValue| {
        WidgetError::new(format!(
            "{what} could not be read: {}",
            describe_exception(&e)
        ))
    };
    match is_array(value) {
        Ok(true) => return Ok(Value::Other("array")),
        Ok(false) => {}
        Err(e) => return Err(unreadable(e)),
    }
    let proto = prototype_of(value).map_err(unreadable)?;
    let plain = proto.is_null() || OBJECT_PROTOTYPE.with(|p| *p == proto);
    if !plain {
        let what_it_is = if value.dyn_ref::<js_sys::Map>().is_some() {
            "Map"
        } else if is_view(value).unwrap_or(false) {
            "typed array"
        } else {
            "object that is not a plain object"
        };
        return Ok(Value::Other(what_it_is));
    }
    let keys = own_keys(value).map_err(unreadable)?;
    let n = js_length(&keys).map_err(unreadable)?;
    if n > MAX_CONFIG_FIELDS as f64 {
        return Err(WidgetError::new(format!(
            "{what} has {n} fields; at most {MAX_CONFIG_FIELDS} are accepted"
        )));
    }
    let mut fields = Vec::with_capacity(n as usize);
    for i in 0..n as u32 {
        let key = reflect_get(&keys, &JsValue::from(i)).map_err(unreadable)?;
        if !key.is_string() {
            return Err(WidgetError::new(format!(
                "{what} has a {} key; its keys must be field names",
                kind(&key)
            )));
        }
        let name = string(&format!("a field name of {what}"), &key, MAX_FIELD_CHARS)?;
        let v = reflect_get(value, &key).map_err(|e| {
            WidgetError::new(format!(
                "{what} field '{}' could not be read: {}",
                clip(&name),
                describe_exception(&e)
            ))
        })?;
        let v = leaf(what, &name, &v)?;
        fields.push((name, v));
    }
    Ok(Value::Object(fields))
}
