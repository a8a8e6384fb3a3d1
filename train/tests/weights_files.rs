//! JSON weights files: the exported file round-trips bit for bit, serde_json (a second
//! JSON implementation) reads what the trainer writes and writes what it reads, and
//! malformed files (wrong length, NaN, bad checksum, wrong format tag, ...) are rejected
//! with a message that names the file and says what is wrong.

use inloop_lab::BakedSensor;
use inloop_train::json::{model_from_json, to_json};
use serde_json::Value;

fn exported() -> Value {
    serde_json::from_str(&to_json(&BakedSensor::RangeDependent.weights_file())).unwrap()
}

fn error_of(value: &Value) -> String {
    match model_from_json(&value.to_string(), "w.json") {
        Ok(_) => panic!("a malformed file was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn export_then_import_is_exact() {
    for which in BakedSensor::ALL {
        let file = which.weights_file();
        let bits = |v: &[f64]| v.iter().map(|p| p.to_bits()).collect::<Vec<_>>();
        let (back, model) = model_from_json(&to_json(&file), "w.json").unwrap();
        assert_eq!(back, file);
        // serde_json's text of the same file (its own number formatting, pretty
        // printed) reads to the same bits; so does ours read by serde_json.
        let theirs: serde_json::Value = serde_json::from_str(&to_json(&file)).unwrap();
        let pretty = serde_json::to_string_pretty(&theirs).unwrap();
        assert_eq!(model_from_json(&pretty, "w.json").unwrap().0, file);
        let read_back: Vec<u64> = theirs["params"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| p.as_f64().unwrap().to_bits())
            .collect();
        assert_eq!(read_back, bits(which.params()));
        assert_eq!(bits(&back.params), bits(which.params()));
        assert_eq!(model.scale(), which.metadata().temperature);
        assert_eq!(model.net(), which.model().net());
    }
}

#[test]
fn malformed_files_are_rejected_with_messages() {
    let mut v = exported();
    v["params"].as_array_mut().unwrap().pop();
    let e = error_of(&v);
    assert!(e.contains("516 values where 517 are needed"), "{e}");

    // JSON has no NaN: the literal is a syntax error, and null is not a number.
    let text = exported()
        .to_string()
        .replacen("\"params\":[", "\"params\":[NaN,", 1);
    let e = model_from_json(&text, "w.json").err().unwrap().to_string();
    assert!(
        e.starts_with("w.json line 1, column") && e.contains("'params' entry 0 must be a number"),
        "{e}"
    );
    let mut v = exported();
    v["params"][3] = Value::Null;
    let e = error_of(&v);
    assert!(e.contains("'params' entry 3 must be a number"), "{e}");
    // A number too large for an f64 reads as infinity, which no parameter may be.
    let text = exported().to_string();
    let first = text.find("\"params\":[").unwrap() + "\"params\":[".len();
    let comma = first + text[first..].find(',').unwrap();
    let text = format!("{}1e999{}", &text[..first], &text[comma..]);
    let e = model_from_json(&text, "w.json").err().unwrap().to_string();
    assert!(e.contains("finite"), "{e}");

    let mut v = exported();
    let p = v["params"][10].as_f64().unwrap();
    v["params"][10] = serde_json::json!(p * (1.0 + 1e-15));
    let e = error_of(&v);
    assert!(
        e.contains("checksum is invalid") && e.contains("altered"),
        "{e}"
    );

    let mut v = exported();
    v["checksum"] = serde_json::json!("0123456789abcdeg");
    let e = error_of(&v);
    assert!(e.contains("not 16 hexadecimal digits"), "{e}");

    let mut v = exported();
    v["format"] = serde_json::json!("inloop-beamnet-v0");
    let e = error_of(&v);
    assert!(e.contains("format tag is \"inloop-beamnet-v0\""), "{e}");

    let mut v = exported();
    v["hidden"] = serde_json::json!(32);
    let e = error_of(&v);
    assert!(e.contains("517 values where 261 are needed"), "{e}");

    let mut v = exported();
    v.as_object_mut().unwrap().remove("lambda_short");
    let e = error_of(&v);
    assert!(
        e.contains("w.json: the field 'lambda_short' is missing"),
        "{e}"
    );

    let mut v = exported();
    v["sigma_hit"] = serde_json::json!(0.1);
    let e = error_of(&v);
    assert!(e.contains("unknown field 'sigma_hit'"), "{e}");

    let mut v = exported();
    v["temperature"] = serde_json::json!(-1.0);
    let e = error_of(&v);
    assert!(
        e.starts_with("w.json: weights file field 'temperature': temperature = -1 is out of range"),
        "{e}"
    );
}
