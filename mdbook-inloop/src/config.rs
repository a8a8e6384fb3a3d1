//! The `[preprocessor.inloop]` table of `book.toml`: its options, checked by name and
//! value, each error naming the field.

use serde_json::Value;

use crate::error::Error;

/// How the widgets meet the page's URL hash (the elements' `hash` attribute).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HashMode {
    /// The reader's settings in memory; a shared link's read once; Copy link gives one.
    Link,
    /// The settings in the hash, never over a heading anchor.
    On,
    /// No hash at all.
    Off,
}

impl HashMode {
    /// The attribute's value.
    pub fn id(self) -> &'static str {
        match self {
            HashMode::Link => "link",
            HashMode::On => "on",
            HashMode::Off => "off",
        }
    }

    /// The mode named `s`, if any.
    pub fn parse(s: &str) -> Option<HashMode> {
        match s {
            "link" => Some(HashMode::Link),
            "on" => Some(HashMode::On),
            "off" => Some(HashMode::Off),
            _ => None,
        }
    }
}

/// The preprocessor's options.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Options {
    /// The widgets' hash mode unless a directive sets its own (default `link`: a book's
    /// address bar keeps its heading anchors).
    pub hash: HashMode,
    /// The directory under the book's `src` the widgets' files are written to (default `inloop`).
    pub dir: String,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            hash: HashMode::Link,
            dir: "inloop".to_string(),
        }
    }
}

/// The options this preprocessor reads.
const OURS: &[&str] = &["hash", "dir"];
/// The keys mdBook itself reads in any preprocessor's table.
const MDBOOKS: &[&str] = &[
    "command",
    "renderers",
    "renderer",
    "before",
    "after",
    "optional",
];

impl Options {
    /// The options of `table` (`[preprocessor.inloop]` as JSON; absent or empty: the defaults).
    pub fn from_table(table: Option<&Value>) -> Result<Options, Error> {
        let mut o = Options::default();
        let Some(table) = table else { return Ok(o) };
        let Some(map) = table.as_object() else {
            return Err(Error::new(
                "book.toml: [preprocessor.inloop] must be a table",
            ));
        };
        let field = |k: &str| format!("book.toml: [preprocessor.inloop] field '{k}'");
        for (k, v) in map {
            match k.as_str() {
                "hash" => {
                    let s = v.as_str().ok_or_else(|| {
                        Error::new(format!(
                            "{}: must be a string, \"link\", \"on\" or \"off\"",
                            field(k)
                        ))
                    })?;
                    o.hash = HashMode::parse(s).ok_or_else(|| {
                        Error::new(format!("{}: \"{s}\" is not a hash mode; use \"link\" (the default: the state in a link, the address bar untouched), \"on\" (the state in the address bar, never over a heading anchor) or \"off\"", field(k)))
                    })?;
                }
                "dir" => {
                    let s = v.as_str().ok_or_else(|| {
                        Error::new(format!(
                            "{}: must be a string (a directory under src)",
                            field(k)
                        ))
                    })?;
                    let ok = !s.is_empty()
                        && !s.starts_with('/')
                        && s.split('/').all(|c| {
                            !c.is_empty()
                                && c != "."
                                && c != ".."
                                && c.chars()
                                    .all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch))
                        });
                    if !ok {
                        return Err(Error::new(format!(
                            "{}: \"{s}\" must be a relative directory under src of letters, digits, '-', '_' and '.' (no '..'), such as \"inloop\"",
                            field(k)
                        )));
                    }
                    o.dir = s.trim_end_matches('/').to_string();
                }
                _ if MDBOOKS.contains(&k.as_str()) => {}
                _ => {
                    return Err(Error::new(format!(
                        "{}: no such option; the preprocessor's are {} (and mdBook's own: {})",
                        field(k),
                        OURS.join(", "),
                        MDBOOKS.join(", ")
                    )))
                }
            }
        }
        Ok(o)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn defaults_and_options() {
        assert_eq!(Options::from_table(None).unwrap(), Options::default());
        assert_eq!(
            Options::from_table(Some(&json!({}))).unwrap(),
            Options::default()
        );
        let o = Options::from_table(Some(
            &json!({"hash": "on", "dir": "widgets/inloop", "command": "x", "before": ["links"]}),
        ))
        .unwrap();
        assert_eq!(
            o,
            Options {
                hash: HashMode::On,
                dir: "widgets/inloop".into()
            }
        );
    }

    #[test]
    fn bad_options_name_the_field() {
        let err = |v: Value| Options::from_table(Some(&v)).unwrap_err().to_string();
        assert!(
            err(json!({"hash": "always"})).contains("field 'hash': \"always\" is not a hash mode")
        );
        assert!(err(json!({"hash": 1})).contains("field 'hash': must be a string"));
        assert!(err(json!({"dir": "../out"})).contains("field 'dir'"));
        assert!(err(json!({"dir": "/abs"})).contains("field 'dir'"));
        let unknown = err(json!({"hsah": "on"}));
        assert!(
            unknown.contains("field 'hsah': no such option") && unknown.contains("hash, dir"),
            "{unknown}"
        );
        assert!(err(json!(3)).contains("must be a table"));
    }
}
