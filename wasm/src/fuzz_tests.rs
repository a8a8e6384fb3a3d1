//! The native half of the fuzz harness (`tests/fuzz/fuzz.mjs` is the Node half): the
//! plain-Rust checks every export's arguments pass through (the weights reader, the
//! configuration readers of `input`), driven with seeded random inputs. Runs under
//! `cargo test` and on wasm32 under Node.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use inloop_core::weights::load_weights;
use inloop_core::Rng;
use inloop_lab::BakedSensor;

use crate::grade::{GradeOptions, JsBeamParams};
use crate::input::Value;
use crate::tempering::TemperingPreset;
use crate::trainer::TrainerConfig;
use crate::weights::{parse_weights, write_weights};

/// Inputs per property (each check is microseconds; the whole test stays under a second).
const CASES: usize = 4000;

/// Pieces a damaged weights file is made of: JSON's tokens, the file's own field names,
/// numbers at and past every edge, nesting, text that is not JSON.
const PIECES: [&str; 24] = [
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "\\",
    "\\u12",
    "null",
    "true",
    "-",
    "1e999",
    "-0",
    "0.5",
    "01",
    "\"params\"",
    "\"hidden\"",
    "\"format\"",
    "4096",
    "\u{feff}",
    "é",
    "\n",
    "[[[[",
];

/// The baked file's text with a few random edits (cut, inserted, replaced, repeated).
fn damaged(rng: &mut Rng, text: &str) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(bytes.len() + 1);
        match rng.below(5) {
            0 => bytes.truncate(at),
            1 => {
                let piece = PIECES[rng.below(PIECES.len())].as_bytes();
                bytes.splice(at..at, piece.iter().copied());
            }
            2 if at < bytes.len() => bytes[at] = rng.below(256) as u8,
            3 => {
                let piece = PIECES[rng.below(PIECES.len())].repeat(1 + rng.below(5000));
                bytes.splice(at..at, piece.bytes());
            }
            _ => {
                let end = (at + rng.below(64)).min(bytes.len());
                bytes.drain(at..end);
            }
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// The weights reader never panics; it reads back what the trainer writes, and every
/// refusal starts with the file's name and stays short, however the file is damaged.
#[test]
fn the_weights_reader_refuses_damaged_files_by_name() {
    let mut rng = Rng::seed_from_u64(0x7275_7374);
    let file = BakedSensor::Clinic.weights_file();
    let text = write_weights(&file);
    assert_eq!(parse_weights(&text, "w.json").unwrap(), file);
    let (mut read, mut refused) = (0, 0);
    for case in 0..CASES {
        let bad = damaged(&mut rng, &text);
        match parse_weights(&bad, "fuzz.json") {
            Ok(parsed) => {
                read += 1;
                // What the reader lets through, core checks; neither may panic.
                let _ = load_weights(&parsed);
            }
            Err(e) => {
                refused += 1;
                assert!(e.0.starts_with("fuzz.json"), "case {case}: {e}");
                assert!(
                    e.0.len() < 400,
                    "case {case}: a message of {} bytes",
                    e.0.len()
                );
            }
        }
    }
    assert!(
        refused > CASES / 2 && read > 0,
        "{read} read, {refused} refused"
    );
}

/// A random leaf value: every type, numbers at the edges.
fn leaf(rng: &mut Rng) -> Value {
    const NUMBERS: [f64; 10] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e308,
        5e-324,
        f64::NAN,
        f64::INFINITY,
        1500.0,
    ];
    match rng.below(7) {
        0 => Value::Undefined,
        1 => Value::Null,
        2 => Value::Bool(rng.below(2) == 0),
        3 | 4 => Value::Number(NUMBERS[rng.below(NUMBERS.len())]),
        5 => Value::Str(["evidence", "state_nll", "", "em", "x"][rng.below(5)].to_string()),
        _ => Value::Other(["array", "function", "Map", "symbol"][rng.below(4)]),
    }
}

/// A random configuration: mostly its own fields (some misspelt or doubled), or not an
/// object at all.
fn config(rng: &mut Rng, known: &[&str]) -> Value {
    if rng.below(10) == 0 {
        return leaf(rng);
    }
    let fields = (0..rng.below(5))
        .map(|_| {
            let key = match rng.below(8) {
                0 => format!("{}x", known[rng.below(known.len())]),
                1 => "nParticle".to_string(),
                _ => known[rng.below(known.len())].to_string(),
            };
            (key, leaf(rng))
        })
        .collect();
    Value::Object(fields)
}

/// Whether a configuration has only known fields, each once, each of its type or left out.
fn well_typed(value: &Value, known: &[&str], is_string: &dyn Fn(&str) -> bool) -> bool {
    let Value::Object(fields) = value else {
        return matches!(value, Value::Undefined | Value::Null);
    };
    fields.iter().enumerate().all(|(i, (k, v))| {
        known.contains(&k.as_str())
            && !fields[..i].iter().any(|(k2, _)| k2 == k)
            && match v {
                Value::Undefined => true,
                Value::Str(_) => is_string(k),
                Value::Number(_) => !is_string(k),
                _ => false,
            }
    })
}

/// Every configuration reader refuses exactly the configurations with an unknown, doubled
/// or wrongly typed field, naming the configuration; it never coerces a type.
#[test]
fn configuration_readers_are_closed_and_typed() {
    let mut rng = Rng::seed_from_u64(0x636f_6e66);
    let never = |_: &str| false;
    for case in 0..CASES {
        let v = config(&mut rng, &TrainerConfig::FIELDS);
        let typed = well_typed(&v, &TrainerConfig::FIELDS, &|k| k == "loss");
        match TrainerConfig::from_value(v.clone()) {
            Ok(_) => assert!(typed, "case {case}: accepted {v:?}"),
            // A well-typed config may still name an unknown loss.
            Err(e) => assert!(
                e.0.contains("trainer config") || (typed && e.0.contains("loss")),
                "case {case}: {e}"
            ),
        }

        let v = config(&mut rng, &TemperingPreset::FIELDS);
        let typed = well_typed(&v, &TemperingPreset::FIELDS, &never);
        match TemperingPreset::from_value(v.clone()) {
            Ok(_) => assert!(typed, "case {case}: accepted {v:?}"),
            Err(e) => assert!(
                !typed && e.0.contains("tempering config"),
                "case {case}: {e}"
            ),
        }

        let v = config(&mut rng, &GradeOptions::FIELDS);
        let typed = well_typed(&v, &GradeOptions::FIELDS, &|k| {
            k == "pit_seed" || k == "write" || k == "score"
        });
        match GradeOptions::from_value(v.clone()) {
            Ok(_) => assert!(typed, "case {case}: accepted {v:?}"),
            Err(e) => assert!(!typed && e.0.contains("grade options"), "case {case}: {e}"),
        }

        let v = config(&mut rng, &JsBeamParams::FIELDS);
        let complete = match &v {
            Value::Object(f) => JsBeamParams::FIELDS
                .iter()
                .all(|k| f.iter().any(|(k2, v)| k2 == k && *v != Value::Undefined)),
            _ => false,
        };
        let typed = well_typed(&v, &JsBeamParams::FIELDS, &never);
        match JsBeamParams::from_value(v.clone()) {
            Ok(_) => assert!(typed && complete, "case {case}: accepted {v:?}"),
            Err(e) => assert!(e.0.contains("typed beam model"), "case {case}: {e}"),
        }
    }
}
