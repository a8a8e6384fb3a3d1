//! The hand-written YAML subset and CSV tokenizer held to the libraries a reader would
//! reach for (`saphyr-parser`, YAML 1.2; `csv-core`, RFC 4180), dev-dependencies only: on
//! every committed YAML and CSV file of the repository and on a seeded corpus of mutations
//! of them. What the hand version accepts, the library reads the same way; what it
//! refuses is outside the subset (see `yaml`'s module doc), so no claim is made there.

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::super::text::csv_cells;
use super::super::yaml::{parse_yaml, ScalarStyle, YamlValue};
use super::fuzz::mutate;
use inloop_core::Rng;

/// Every committed YAML file: the map and AMCL fixtures and the bags' metadata.
const YAML_FILES: [(&str, &str); 4] = [
    (
        "tests/data/amcl_hand_tuned.yaml",
        include_str!("../../../tests/data/amcl_hand_tuned.yaml"),
    ),
    (
        "tests/data/apartment.yaml",
        include_str!("../../../tests/data/apartment.yaml"),
    ),
    (
        "tests/recording/rec_mcap/metadata.yaml",
        include_str!("../../../tests/recording/rec_mcap/metadata.yaml"),
    ),
    (
        "tests/recording/rec_sqlite3/metadata.yaml",
        include_str!("../../../tests/recording/rec_sqlite3/metadata.yaml"),
    ),
];

/// Every committed CSV file: the grade's fixtures and the recording's scan log.
const CSV_FILES: [(&str, &str); 4] = [
    (
        "tests/data/pairs_lidar.csv",
        include_str!("../../../tests/data/pairs_lidar.csv"),
    ),
    (
        "tests/data/scans_clinic.csv",
        include_str!("../../../tests/data/scans_clinic.csv"),
    ),
    (
        "tests/data/scans_lidar.csv",
        include_str!("../../../tests/data/scans_lidar.csv"),
    ),
    (
        "tests/recording/scans.csv",
        include_str!("../../../tests/recording/scans.csv"),
    ),
];

fn style_char(s: ScalarStyle) -> char {
    match s {
        ScalarStyle::Plain => 'p',
        ScalarStyle::SingleQuoted => 's',
        ScalarStyle::DoubleQuoted => 'd',
    }
}

/// The hand parser's tree as a flat token stream: `{ K(key) value ... }`, `[ ... ]`,
/// `S(style,text)`; a null after `key:` is the plain empty scalar YAML gives it.
fn hand_tokens(v: &YamlValue, out: &mut Vec<String>) {
    match v {
        YamlValue::Null => out.push("S(p,~)".to_string()),
        YamlValue::Scalar(s) => out.push(format!("S({},{})", style_char(s.style), s.text)),
        YamlValue::Seq(items) => {
            out.push("[".to_string());
            for i in items {
                hand_tokens(&i.value, out);
            }
            out.push("]".to_string());
        }
        YamlValue::Map(m) => {
            out.push("{".to_string());
            for e in &m.entries {
                out.push(format!("K({})", e.key));
                hand_tokens(&e.value.value, out);
            }
            out.push("}".to_string());
        }
    }
}

/// saphyr-parser's events as the same token stream, or its error; a key is the scalar at
/// an even position inside a mapping.
fn library_tokens(text: &str) -> Result<Vec<String>, String> {
    use saphyr_parser::{Event, Parser, ScalarStyle as S};
    let mut out = Vec::new();
    // For each open collection: is it a mapping, and how many children it has had.
    let mut stack: Vec<(bool, usize)> = Vec::new();
    let mut documents = 0;
    for ev in Parser::new_from_str(text) {
        let (ev, _) = ev.map_err(|e| e.to_string())?;
        let is_key = matches!(stack.last(), Some((true, n)) if n % 2 == 0);
        let child = |stack: &mut Vec<(bool, usize)>| {
            if let Some(top) = stack.last_mut() {
                top.1 += 1;
            }
        };
        match ev {
            Event::DocumentStart(_) => documents += 1,
            Event::Scalar(t, style, _, tag) => {
                if tag.is_some() {
                    return Err("a tag".to_string());
                }
                let c = match style {
                    S::Plain => 'p',
                    S::SingleQuoted => 's',
                    S::DoubleQuoted => 'd',
                    _ => 'b',
                };
                // YAML's empty plain scalar (a key with no value) is `~`, as the hand's.
                let t = if c == 'p' && t.is_empty() {
                    "~".into()
                } else {
                    t
                };
                out.push(if is_key {
                    format!("K({t})")
                } else {
                    format!("S({c},{t})")
                });
                child(&mut stack);
            }
            Event::SequenceStart(..) => {
                child(&mut stack);
                stack.push((false, 0));
                out.push("[".to_string());
            }
            Event::MappingStart(..) => {
                child(&mut stack);
                stack.push((true, 0));
                out.push("{".to_string());
            }
            Event::SequenceEnd => {
                stack.pop();
                out.push("]".to_string());
            }
            Event::MappingEnd => {
                stack.pop();
                out.push("}".to_string());
            }
            Event::Alias(_) => return Err("an alias".to_string()),
            _ => {}
        }
    }
    if documents > 1 {
        return Err("several documents".to_string());
    }
    Ok(out)
}

/// If the hand parser accepts `text`, the library reads the same tree.
fn check_yaml(label: &str, text: &str) -> bool {
    let Ok(doc) = parse_yaml(text, label) else {
        return false;
    };
    let mut hand = Vec::new();
    if !matches!(doc.root.value, YamlValue::Null) || !text.trim().is_empty() {
        hand_tokens(&doc.root.value, &mut hand);
    }
    let lib = library_tokens(text);
    // An empty document is one null scalar to the library, nothing to the hand's tree.
    let lib = lib.map(|t| {
        if t == ["S(p,~)"] && hand.is_empty() {
            Vec::new()
        } else {
            t
        }
    });
    assert_eq!(
        lib.as_ref(),
        Ok(&hand),
        "{label}: the hand YAML parser and saphyr-parser disagree on\n{text}"
    );
    true
}

/// RFC 4180's cells of one line by csv-core, each trimmed (the hand tokenizer trims).
fn library_cells(line: &str) -> Vec<String> {
    use csv_core::{ReadFieldResult, Reader};
    let mut rdr = Reader::new();
    let mut input = line.as_bytes();
    let mut cells = Vec::new();
    let mut field = Vec::new();
    let mut buf = [0u8; 256];
    loop {
        let (res, nin, nout) = rdr.read_field(input, &mut buf);
        input = &input[nin..];
        field.extend_from_slice(&buf[..nout]);
        match res {
            ReadFieldResult::InputEmpty => {
                if input.is_empty() {
                    // Flush the last field at the end of the input.
                    let (res, _, nout) = rdr.read_field(&[], &mut buf);
                    field.extend_from_slice(&buf[..nout]);
                    if let ReadFieldResult::Field { .. } = res {
                        cells.push(String::from_utf8_lossy(&field).trim().to_string());
                    }
                    return cells;
                }
            }
            ReadFieldResult::OutputFull => {}
            ReadFieldResult::Field { record_end } => {
                cells.push(String::from_utf8_lossy(&field).trim().to_string());
                field.clear();
                if record_end {
                    return cells;
                }
            }
            ReadFieldResult::End => return cells,
        }
    }
}

/// The hand tokenizer's cells of `line`, its kept `""` read as the one quote they mean.
fn hand_cells(line: &str) -> Vec<String> {
    csv_cells(line).map(|c| c.replace("\"\"", "\"")).collect()
}

/// Where RFC 4180 and the hand tokenizer mean the same line: every quote opens a cell at
/// its very start (no blank before it) and closes right before a comma or the line's end,
/// or the line has no quote at all.
fn rfc_plain(line: &str) -> bool {
    let b = line.as_bytes();
    let mut i = 0;
    loop {
        if b.get(i) == Some(&b'"') {
            i += 1;
            loop {
                match (b.get(i), b.get(i + 1)) {
                    (None, _) => return false,
                    (Some(b'"'), Some(b'"')) => i += 2,
                    (Some(b'"'), next) => {
                        i += 1;
                        match next {
                            None => return true,
                            Some(b',') => break,
                            Some(_) => return false,
                        }
                    }
                    _ => i += 1,
                }
            }
        } else {
            while let Some(&c) = b.get(i) {
                if c == b'"' {
                    return false;
                }
                if c == b',' {
                    break;
                }
                i += 1;
            }
            if i >= b.len() {
                return true;
            }
        }
        i += 1; // past the comma
    }
}

fn check_csv_line(label: &str, line: &str) {
    // A byte-order mark is the line assembler's to strip (on line 1), and csv-core strips
    // one at the start of its input, which here is every line: both see the line without.
    let line = line.strip_prefix('\u{feff}').unwrap_or(line);
    // The readers skip blank lines before they tokenize; csv-core reads none from them.
    if line.trim().is_empty() {
        return;
    }
    // A `\r` inside a line is a cell's character to the line assembler (which splits at
    // `\n` and strips one `\r` before it) but a record's end to csv-core: not compared.
    if rfc_plain(line) && !line.contains('\r') {
        assert_eq!(
            hand_cells(line),
            library_cells(line),
            "{label}: the hand CSV tokenizer and csv-core disagree on {line:?}"
        );
    } else {
        // Outside RFC 4180's own grammar the hand tokenizer still never panics.
        let _ = csv_cells(line).count();
    }
}

#[test]
fn committed_yaml_files_read_as_yaml_1_2_reads_them() {
    for (label, text) in YAML_FILES {
        assert!(
            check_yaml(label, text),
            "{label}: the hand parser refused it"
        );
    }
}

#[test]
fn committed_csv_files_tokenize_as_rfc_4180_does() {
    for (label, text) in CSV_FILES {
        for line in text.lines() {
            check_csv_line(label, line);
        }
    }
}

/// Quoted cells with commas, escaped quotes and blanks inside, beside plain ones.
#[test]
fn quoted_commas_are_read_as_rfc_4180_reads_them() {
    for line in [
        r#"x,"a, b",c"#,
        r#""hello, world""#,
        r#"1,"two ""quoted"", three",3"#,
        r#""",", ",  x  "#,
        r#"stamp,"r0,r1""#,
    ] {
        assert!(rfc_plain(line), "{line}");
        check_csv_line("inline", line);
    }
    assert_eq!(hand_cells(r#"x,"a, b",c"#), ["x", "a, b", "c"]);
}

/// A seeded corpus of mutations of the committed files (and of quoted-comma lines): the
/// hand versions agree with the libraries wherever they accept.
#[test]
fn mutations_agree_with_the_libraries() {
    let mut rng = Rng::seed_from_u64(17);
    let mut accepted = 0;
    for round in 0..400 {
        let (label, text) = YAML_FILES[round % YAML_FILES.len()];
        let m = mutate(&mut rng, text);
        accepted += usize::from(check_yaml(label, &m));
    }
    // Some mutations must stay inside the subset, or the test checks nothing.
    assert!(
        accepted > 40,
        "only {accepted} of 400 mutated YAML files parsed"
    );
    let mut lines: Vec<String> = CSV_FILES
        .iter()
        .flat_map(|(_, t)| t.lines().take(3))
        .map(|l| l.chars().take(200).collect())
        .collect();
    lines.push(r#"1,"a, b",2,"c ""d"", e""#.to_string());
    for round in 0..4000 {
        let base = &lines[round % lines.len()];
        let mut m = mutate(&mut rng, base);
        if rng.below(2) == 0 {
            let at = m
                .char_indices()
                .map(|(i, _)| i)
                .nth(rng.below(m.len().max(1)));
            m.insert_str(
                at.unwrap_or(m.len()),
                ["\"", ",", "\"\"", " ", "\",\""][rng.below(5)],
            );
        }
        for line in m.lines() {
            check_csv_line("mutation", line);
        }
    }
}
