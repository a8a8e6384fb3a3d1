//! One preprocessor run: mdBook's `[context, book]` in, the book out, the widgets' files
//! written beside the chapters.
//!
//! The JSON is handled as plain `serde_json` values, not through the `mdbook` crates'
//! types: only a chapter's `content` and `path` are read and only `content` is changed, so
//! every other field passes through untouched, whichever mdBook wrote it (0.5's `items`,
//! 0.4's `sections`), and the preprocessor builds in seconds with one dependency.

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::assets::{selection, write_files, Uses, WriteReport};
use crate::config::Options;
use crate::directive::{scan, Directive, Piece};
use crate::error::Error;
use crate::figures::{escape_html, inline_html, texts, BookData};
use crate::widgets::{html, widget, Kind, KINDS};

/// The mdBook versions this preprocessor is tested with (build.sh pins the first).
pub const TESTED_MDBOOK: &[&str] = &["0.5.4"];

/// What a run did, for the line it prints on stderr.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct Report {
    /// Chapters with at least one directive.
    pub chapters: usize,
    /// Widgets made.
    pub widgets: usize,
    /// Inline figures made.
    pub values: usize,
    /// The files' write, when the renderer is mdBook's HTML one.
    pub files: Option<WriteReport>,
    /// Where they went.
    pub dir: Option<PathBuf>,
    /// A warning for an mdBook this was not tested with.
    pub warning: Option<String>,
}

/// A chapter's path as '/'-separated components (mdBook writes the platform's separator).
fn components(path: &str) -> Vec<&str> {
    path.split(['/', '\\'])
        .filter(|c| !c.is_empty() && *c != ".")
        .collect()
}

/// One chapter's content with its directives replaced, and what it uses.
/// What every chapter of one run shares.
struct Run<'a> {
    /// Whether the renderer is mdBook's HTML one (else the widgets become their text).
    html_out: bool,
    /// The table's options.
    options: &'a Options,
    /// `output.html.site-url` when the author set it: the loader's paths are then absolute
    /// under it, right on every page, mdBook's print page included.
    site_url: Option<String>,
    /// The book seed's data.
    data: &'a BookData,
}

fn chapter(
    content: &str,
    path: &str,
    run: &Run<'_>,
    uses: &mut Uses,
    report: &mut Report,
) -> Result<Option<String>, Error> {
    let (html_out, options, data) = (run.html_out, run.options, run.data);
    let pieces = scan(content).map_err(|e| e.context(path))?;
    if !pieces.iter().any(|p| matches!(p, Piece::Directive { .. })) {
        return Ok(None);
    }
    let parts = components(path);
    let prefix = match &run.site_url {
        Some(root) => root.clone(),
        None => "../".repeat(parts.len().saturating_sub(1)),
    };
    let slug: String = parts
        .join("-")
        .trim_end_matches(".md")
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    let mut out = String::with_capacity(content.len() + 4096);
    if html_out {
        let dir = &options.dir;
        out.push_str(&format!(
            "<link rel=\"stylesheet\" href=\"{prefix}{dir}/widgets.css\" data-inloop-css>\n<link rel=\"stylesheet\" href=\"{prefix}{dir}/mdbook.css\">\n<script type=\"module\" src=\"{prefix}{dir}/inloop.mjs\"></script>\n\n"
        ));
    }
    let mut n_values = 0;
    for piece in pieces {
        match piece {
            Piece::Text(t) => out.push_str(t),
            Piece::Directive {
                directive,
                alone,
                line,
            } => {
                let at = |e: Error| e.context(format!("{path}:{line}"));
                match directive {
                    Directive::Widget { kind, args } => {
                        let k = Kind::parse(&kind).ok_or_else(|| {
                            at(Error::new(format!(
                                "{{{{#inloop {kind}}}}}: no such widget; the widgets are {}",
                                KINDS.join(", ")
                            )))
                        })?;
                        if !alone {
                            return Err(at(Error::new(format!("{{{{#inloop {kind} ...}}}} must stand on a line of its own (it becomes a block); an inline figure is {{{{#inloop-value KEY}}}}"))));
                        }
                        let w = widget(k, &args, options.hash, data)
                            .map_err(|e| at(e.context(format!("{{{{#inloop {kind}}}}}"))))?;
                        uses.widget = true;
                        uses.clinic |= k == Kind::Clinic;
                        uses.grade |= w.grades();
                        report.widgets += 1;
                        if html_out {
                            out.push_str(&html(&w, data));
                            out.push('\n');
                        } else {
                            out.push_str(&format!("*{}*", crate::widgets::fallback_text(&w, data)));
                        }
                    }
                    Directive::Value { key } => {
                        let claim = data
                            .claim(&key)
                            .map_err(|e| at(e.context("{{#inloop-value}}")))?;
                        n_values += 1;
                        report.values += 1;
                        if html_out {
                            out.push_str(&inline_html(
                                claim,
                                data.seed,
                                &format!("inloop-tip-{slug}-{n_values}"),
                            ));
                        } else {
                            let t = texts(claim, data.seed);
                            out.push_str(&format!(
                                "{} ({})",
                                escape_html(&t.figure),
                                escape_html(&t.badge)
                            ));
                        }
                    }
                }
            }
        }
    }
    uses.any = true;
    report.chapters += 1;
    Ok(Some(out))
}

/// What `walk` does to each chapter (its JSON object).
type Visit<'a> = dyn FnMut(&mut serde_json::Map<String, Value>) -> Result<(), Error> + 'a;

/// Rewrites every chapter under `items` (0.5's `items`, 0.4's `sections`, a chapter's `sub_items`).
fn walk(items: &mut Value, visit: &mut Visit<'_>) -> Result<(), Error> {
    let Some(list) = items.as_array_mut() else {
        return Ok(());
    };
    for item in list {
        if let Some(ch) = item.get_mut("Chapter").and_then(Value::as_object_mut) {
            visit(ch)?;
            if let Some(sub) = ch.get_mut("sub_items") {
                walk(sub, visit)?;
            }
        }
    }
    Ok(())
}

/// The whole run on mdBook's input: the book to print, and what was done.
pub fn preprocess(input: &str) -> Result<(String, Report), Error> {
    let v: Value = serde_json::from_str(input)
        .map_err(|e| Error::new(format!("mdBook's input is not JSON: {e}")))?;
    let (ctx, mut book) = match v {
        Value::Array(mut a) if a.len() == 2 => {
            let book = a.pop().expect("two");
            (a.pop().expect("two"), book)
        }
        _ => return Err(Error::new("mdBook's input is not [context, book]")),
    };
    let config = ctx.get("config").cloned().unwrap_or(Value::Null);
    let options = Options::from_table(config.get("preprocessor").and_then(|p| p.get("inloop")))?;
    let renderer = ctx
        .get("renderer")
        .and_then(Value::as_str)
        .unwrap_or("html");
    let html_out = renderer == "html";
    let mut report = Report::default();
    let version = ctx
        .get("mdbook_version")
        .and_then(Value::as_str)
        .unwrap_or("unknown");
    if !TESTED_MDBOOK.contains(&version) {
        report.warning = Some(format!(
            "mdbook-inloop is tested with mdBook {}; this is {version}",
            TESTED_MDBOOK.join(", ")
        ));
    }
    let data = BookData::embedded()?;
    // A site-url of "/" is mdBook's default and says nothing of where the book is served.
    let site_url = config
        .get("output")
        .and_then(|o| o.get("html"))
        .and_then(|h| h.get("site-url"))
        .and_then(Value::as_str)
        .filter(|u| !u.is_empty() && *u != "/")
        .map(|u| {
            if u.ends_with('/') {
                u.to_string()
            } else {
                format!("{u}/")
            }
        });
    let run = Run {
        html_out,
        options: &options,
        site_url,
        data: &data,
    };
    let mut uses = Uses::default();
    let key = if book.get("items").is_some() {
        "items"
    } else {
        "sections"
    };
    if let Some(items) = book.get_mut(key) {
        walk(items, &mut |ch| {
            let Some(path) = ch.get("path").and_then(Value::as_str).map(String::from) else {
                return Ok(());
            };
            let Some(content) = ch.get("content").and_then(Value::as_str) else {
                return Ok(());
            };
            if let Some(new) = chapter(content, &path, &run, &mut uses, &mut report)? {
                ch.insert("content".into(), Value::String(new));
            }
            Ok(())
        })?;
    }
    // mdBook runs a preprocessor in the book's root; a relative root names the same place.
    let root = ctx
        .get("root")
        .and_then(Value::as_str)
        .map(PathBuf::from)
        .filter(|r| r.is_absolute())
        .unwrap_or_else(|| PathBuf::from("."));
    let src = config
        .get("book")
        .and_then(|b| b.get("src"))
        .and_then(Value::as_str)
        .unwrap_or("src");
    let dir = root.join(src).join(Path::new(&options.dir));
    // A book with no directive left gets its earlier files removed (the author's stay).
    if html_out && (uses.any || dir.join(crate::assets::MANIFEST).is_file()) {
        report.files = Some(
            write_files(&dir, &selection(uses))
                .map_err(|e| e.context("writing the widgets' files"))?,
        );
        report.dir = Some(dir);
    }
    let out =
        serde_json::to_string(&book).map_err(|e| Error::new(format!("writing the book: {e}")))?;
    Ok((out, report))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(config: &str, path: &str) -> String {
        format!(
            r#"[{{"root":"/nonexistent-inloop-test","config":{config},"renderer":"markdown","mdbook_version":"0.5.4"}},
               {{"items":[{{"Chapter":{{"name":"A","content":"{{{{#inloop-value hand_ece}}}}","number":null,"sub_items":[],"path":"{path}","source_path":"{path}","parent_names":[]}}}},"Separator"]}}]"#
        )
    }

    fn content(out: &str) -> String {
        let v: Value = serde_json::from_str(out).unwrap();
        v["items"][0]["Chapter"]["content"]
            .as_str()
            .unwrap()
            .to_string()
    }

    #[test]
    fn other_renderers_get_text_and_the_book_passes_through() {
        let (out, report) = preprocess(&input(r#"{"book":{}}"#, "a/b.md")).unwrap();
        assert_eq!(content(&out), "0.1036 (holds 52/100)");
        assert!(
            out.contains("\"Separator\""),
            "other items pass through: {out}"
        );
        assert_eq!((report.values, report.files), (1, None));
    }

    #[test]
    fn the_loader_is_relative_to_the_chapter_or_under_the_site_url() {
        let root = std::env::temp_dir().join(format!("mdbook-inloop-site-{}", std::process::id()));
        let html = |config: &str, path: &str| {
            let text = input(config, path)
                .replace("\"markdown\"", "\"html\"")
                .replace("/nonexistent-inloop-test", &root.display().to_string());
            content(&preprocess(&text).unwrap().0)
        };
        assert!(html("{}", "x.md").contains("src=\"inloop/inloop.mjs\""));
        assert!(html("{}", "a/b/x.md").contains("src=\"../../inloop/inloop.mjs\""));
        let site = |url: &str| format!(r#"{{"output":{{"html":{{"site-url":"{url}"}}}}}}"#);
        assert!(
            html(&site("/"), "a/x.md").contains("src=\"../inloop/inloop.mjs\""),
            "mdBook's default site-url"
        );
        assert!(html(&site("/book"), "a/x.md").contains("src=\"/book/inloop/inloop.mjs\""));
        assert!(root.join("src/inloop/elements/value.mjs").is_file());
        let _ = std::fs::remove_dir_all(&root);
    }
}
