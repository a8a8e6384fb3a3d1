//! Finding the directives in a chapter's Markdown, in mdBook's own `{{#include}}` style:
//! `{{#inloop KIND name=value flag ...}}` (a widget, on a line of its own) and
//! `{{#inloop-value KEY}}` (an inline figure, anywhere in a sentence). A directive inside
//! a fenced code block or a code span is text, not a directive, and `\{{#inloop ...}}` is
//! written out literally without its backslash, as mdBook does for its own.

use crate::error::Error;

/// One `name=value` (or bare `name`) argument.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Arg {
    /// Its name.
    pub name: String,
    /// Its value, None for a bare flag.
    pub value: Option<String>,
}

/// A directive found in the text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Directive {
    /// `{{#inloop KIND ...}}`: the kind's name and the arguments.
    Widget { kind: String, args: Vec<Arg> },
    /// `{{#inloop-value KEY}}`.
    Value { key: String },
}

/// A piece of a chapter: text kept as is, or a directive with its 1-based line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Piece<'a> {
    /// Text, unchanged.
    Text(&'a str),
    /// A directive, whether it stood alone on its line, and its line.
    Directive {
        directive: Directive,
        alone: bool,
        line: usize,
    },
}

const OPEN: &str = "{{#";

/// Splits one token list (`kind a=1 b="x y" c`) into arguments.
fn args(body: &str) -> Result<Vec<Arg>, Error> {
    let mut out = Vec::new();
    let mut rest = body.trim_start();
    while !rest.is_empty() {
        let end = rest
            .find(|c: char| c.is_whitespace() || c == '=')
            .unwrap_or(rest.len());
        let name = &rest[..end];
        if name.is_empty() {
            return Err(Error::new(format!(
                "an argument has no name before '=' in \"{body}\""
            )));
        }
        rest = &rest[end..];
        let value = if let Some(after) = rest.strip_prefix('=') {
            if let Some(q) = after.strip_prefix('"') {
                let close = q
                    .find('"')
                    .ok_or_else(|| Error::new(format!("{name}=\"...: the quote is not closed")))?;
                rest = &q[close + 1..];
                Some(q[..close].to_string())
            } else {
                let end = after.find(char::is_whitespace).unwrap_or(after.len());
                rest = &after[end..];
                Some(after[..end].to_string())
            }
        } else {
            None
        };
        out.push(Arg {
            name: name.to_string(),
            value,
        });
        rest = rest.trim_start();
    }
    Ok(out)
}

/// Parses the inside of `{{#NAME BODY}}` for our two names; None for another preprocessor's.
fn parse(name: &str, body: &str) -> Option<Result<Directive, Error>> {
    match name {
        "inloop" => Some((|| {
            let mut a = args(body)?;
            if a.is_empty() {
                return Err(Error::new("{{#inloop}} needs a widget: {{#inloop clinic}}, {{#inloop tempering}} or {{#inloop trainer}}"));
            }
            let first = a.remove(0);
            if first.value.is_some() {
                return Err(Error::new(format!("{{{{#inloop {} ...}}}}: the widget's name comes first (clinic, tempering or trainer)", first.name)));
            }
            Ok(Directive::Widget {
                kind: first.name,
                args: a,
            })
        })()),
        "inloop-value" => Some((|| {
            let a = args(body)?;
            match a.as_slice() {
                [Arg { name, value: None }] => Ok(Directive::Value { key: name.clone() }),
                _ => Err(Error::new(format!(
                    "{{{{#inloop-value{}}}}} takes one key, a claim's id or a table cell as row.column: {{{{#inloop-value hand_tuned.ece}}}}",
                    if body.is_empty() { String::new() } else { format!(" {}", body.trim()) }
                ))),
            }
        })()),
        _ => None,
    }
}

/// The byte ranges of a line that are code spans (matched runs of backticks).
fn code_spans(line: &str) -> Vec<(usize, usize)> {
    let b = line.as_bytes();
    let mut spans = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i] != b'`' {
            i += 1;
            continue;
        }
        let start = i;
        while i < b.len() && b[i] == b'`' {
            i += 1;
        }
        let run = i - start;
        let mut j = i;
        let mut closed = None;
        while j < b.len() {
            if b[j] == b'`' {
                let s = j;
                while j < b.len() && b[j] == b'`' {
                    j += 1;
                }
                if j - s == run {
                    closed = Some(j);
                    break;
                }
            } else {
                j += 1;
            }
        }
        match closed {
            Some(end) => {
                spans.push((start, end));
                i = end;
            }
            None => i = start + run,
        }
    }
    spans
}

/// A fence's character and length if `line` opens or closes a fenced code block.
fn fence(line: &str) -> Option<(u8, usize)> {
    let t = line.trim_start_matches(' ');
    if line.len() - t.len() > 3 {
        return None;
    }
    let c = *t.as_bytes().first()?;
    if c != b'`' && c != b'~' {
        return None;
    }
    let n = t.bytes().take_while(|&x| x == c).count();
    (n >= 3).then_some((c, n))
}

/// The chapter's text cut into kept text and directives. Errors name the line.
pub fn scan(content: &str) -> Result<Vec<Piece<'_>>, Error> {
    let mut pieces = Vec::new();
    let mut open_fence: Option<(u8, usize)> = None;
    let mut offset = 0;
    for (n, line) in content.split_inclusive('\n').enumerate() {
        let line_no = n + 1;
        let base = offset;
        offset += line.len();
        if let Some((c, len)) = open_fence {
            if let Some((c2, len2)) = fence(line) {
                if c2 == c
                    && len2 >= len
                    && line
                        .trim_start_matches(' ')
                        .trim_start_matches(c as char)
                        .trim()
                        .is_empty()
                {
                    open_fence = None;
                }
            }
            pieces.push(Piece::Text(line));
            continue;
        }
        if let Some(f) = fence(line) {
            open_fence = Some(f);
            pieces.push(Piece::Text(line));
            continue;
        }
        let spans = code_spans(line);
        let mut from = 0;
        let mut search = 0;
        while let Some(rel) = line[search..].find(OPEN) {
            let at = search + rel;
            search = at + OPEN.len();
            if spans.iter().any(|&(s, e)| at >= s && at < e) {
                continue;
            }
            let after = &line[at + OPEN.len()..];
            let name_end = after
                .find(|c: char| c.is_whitespace() || c == '}')
                .unwrap_or(after.len());
            let name = &after[..name_end];
            if name != "inloop" && name != "inloop-value" {
                continue;
            }
            let escaped = at > 0 && line.as_bytes()[at - 1] == b'\\';
            let Some(close_rel) = after.find("}}") else {
                return Err(Error::new(format!(
                    "line {line_no}: {{{{#{name} ...: no closing '}}}}' on the line"
                )));
            };
            let end = at + OPEN.len() + close_rel + 2;
            if escaped {
                pieces.push(Piece::Text(&content[base + from..base + at - 1]));
                pieces.push(Piece::Text(&content[base + at..base + end]));
                from = end;
                search = end;
                continue;
            }
            let body = &after[name_end..close_rel];
            let directive = parse(name, body)
                .expect("our names")
                .map_err(|e| e.context(format!("line {line_no}")))?;
            let alone = line[..at].trim().is_empty() && line[end..].trim().is_empty();
            pieces.push(Piece::Text(&content[base + from..base + at]));
            pieces.push(Piece::Directive {
                directive,
                alone,
                line: line_no,
            });
            from = end;
            search = end;
        }
        pieces.push(Piece::Text(&content[base + from..base + line.len()]));
    }
    pieces.retain(|p| !matches!(p, Piece::Text("")));
    Ok(pieces)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn directives(text: &str) -> Vec<(Directive, bool, usize)> {
        scan(text)
            .unwrap()
            .into_iter()
            .filter_map(|p| match p {
                Piece::Directive {
                    directive,
                    alone,
                    line,
                } => Some((directive, alone, line)),
                Piece::Text(_) => None,
            })
            .collect()
    }

    fn arg(name: &str, value: Option<&str>) -> Arg {
        Arg {
            name: name.into(),
            value: value.map(String::from),
        }
    }

    #[test]
    fn widgets_values_and_their_lines() {
        let text = "# T\n\n{{#inloop clinic sigma-hit=0.05 panels=\"reliability,ess\" paused}}\n\nThe ECE is {{#inloop-value hand_tuned.ece}}, and {{#include x.md}} stays.\n";
        let d = directives(text);
        assert_eq!(d.len(), 2);
        assert_eq!(
            d[0],
            (
                Directive::Widget {
                    kind: "clinic".into(),
                    args: vec![
                        arg("sigma-hit", Some("0.05")),
                        arg("panels", Some("reliability,ess")),
                        arg("paused", None)
                    ]
                },
                true,
                3
            )
        );
        assert_eq!(
            d[1],
            (
                Directive::Value {
                    key: "hand_tuned.ece".into()
                },
                false,
                5
            )
        );
        let kept: String = scan(text)
            .unwrap()
            .into_iter()
            .map(|p| if let Piece::Text(t) = p { t } else { "@" })
            .collect();
        assert_eq!(
            kept,
            "# T\n\n@\n\nThe ECE is @, and {{#include x.md}} stays.\n"
        );
    }

    #[test]
    fn code_and_escapes_are_text() {
        let text = "```md\n{{#inloop clinic}}\n```\nUse `{{#inloop-value hand_ece}}` or \\{{#inloop trainer}} here.\n~~~~\n{{#inloop-value x}}\n~~~~\n";
        assert!(directives(text).is_empty());
        let kept: String = scan(text)
            .unwrap()
            .into_iter()
            .map(|p| if let Piece::Text(t) = p { t } else { "@" })
            .collect();
        assert_eq!(
            kept,
            text.replace("\\{{#inloop trainer}}", "{{#inloop trainer}}")
        );
    }

    #[test]
    fn bad_directives_name_their_line() {
        let err = |t: &str| scan(t).unwrap_err().to_string();
        assert_eq!(
            err("a\n{{#inloop clinic sigma-hit=0.05\n"),
            "line 2: {{#inloop ...: no closing '}}' on the line"
        );
        assert!(err("{{#inloop}}").starts_with("line 1: {{#inloop}} needs a widget"));
        assert!(err("x\n\n{{#inloop-value a b}}")
            .starts_with("line 3: {{#inloop-value a b}} takes one key"));
        assert!(err("{{#inloop clinic panels=\"a}}").contains("the quote is not closed"));
        assert!(err("{{#inloop kind=clinic}}").contains("the widget's name comes first"));
    }
}
