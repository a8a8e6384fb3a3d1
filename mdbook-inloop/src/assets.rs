//! The widgets' files, embedded at build time (build.rs), and their writing into the book.
//!
//! mdBook's HTML renderer empties the build directory and then copies every non-Markdown
//! file under `src/` into it, after the preprocessors ran: files written into
//! `src/<dir>/` during preprocessing are in that same build and in every rebuild. Each file
//! is written only when its bytes differ, so a rebuild (`mdbook serve`, which watches
//! `src/`) writes nothing and triggers no further rebuild. A manifest lists what was
//! written, so a file the book no longer needs is removed and the author's own files in
//! that directory are never touched.

use std::collections::BTreeSet;
use std::path::Path;

use crate::error::Error;

/// What a file is needed for: which widgets a book must use for it to be written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Need {
    /// Every book with a directive: the entry point, the elements, the stylesheet, the glue.
    Always,
    /// The page's wasm module: any widget (the Clinic draws with it too).
    Page,
    /// The Clinic's module and worker.
    Clinic,
    /// The grade's module and worker: a Clinic showing its "grade your own sensor" panel.
    Grade,
    /// Read by the preprocessor itself, never written (the book seed's figures).
    Data,
}

/// One embedded file.
#[derive(Debug)]
pub struct Asset {
    /// Its path under the book's widget directory (`pkg/inloop_wasm_bg.wasm`).
    pub path: &'static str,
    /// Its bytes.
    pub bytes: &'static [u8],
    /// What it is needed for.
    pub need: Need,
}

include!(concat!(env!("OUT_DIR"), "/assets.rs"));

/// The stylesheet that maps mdBook's themes to the widgets', written beside the widgets'
/// files as `mdbook.css`.
pub const MDBOOK_CSS: &str = include_str!("mdbook.css");

/// The manifest of the files written, one path a line, in the widget directory.
pub const MANIFEST: &str = ".inloop-files";

/// The embedded file at `path`, if any.
pub fn asset(path: &str) -> Option<&'static Asset> {
    FILES.iter().find(|a| a.path == path)
}

/// Which widgets the book uses, as far as its files are concerned.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Uses {
    /// Any widget at all (a Tempering Lab, a trainer or a Clinic).
    pub widget: bool,
    /// A Clinic.
    pub clinic: bool,
    /// A Clinic with its grade panel.
    pub grade: bool,
    /// Any directive (an inline figure alone needs the elements, not a wasm module).
    pub any: bool,
}

/// The files a book with these uses needs, as (path, bytes), the stylesheet for mdBook included.
pub fn selection(uses: Uses) -> Vec<(&'static str, &'static [u8])> {
    if !uses.any {
        return Vec::new();
    }
    let mut out: Vec<(&'static str, &'static [u8])> = FILES
        .iter()
        .filter(|a| match a.need {
            Need::Always => true,
            Need::Page => uses.widget,
            Need::Clinic => uses.clinic,
            Need::Grade => uses.grade,
            Need::Data => false,
        })
        .map(|a| (a.path, a.bytes))
        .collect();
    out.push(("mdbook.css", MDBOOK_CSS.as_bytes()));
    out.push((
        ".gitignore",
        b"# Written by mdbook-inloop on every build: not the author's.\n*\n",
    ));
    out
}

/// What a write did: files written (new or changed), unchanged, removed.
#[derive(Debug, Default, Clone, PartialEq, Eq)]
pub struct WriteReport {
    /// Files written because they were missing or differed.
    pub written: usize,
    /// Files already there with the same bytes.
    pub unchanged: usize,
    /// Files of an earlier build no longer needed, removed.
    pub removed: usize,
}

/// Writes `files` into `dir` (created if missing), each only when its bytes differ, and
/// removes what the previous manifest listed that is no longer among them.
pub fn write_files(dir: &Path, files: &[(&str, &[u8])]) -> Result<WriteReport, Error> {
    let io = |what: &str, path: &Path, e: std::io::Error| {
        Error::new(format!("cannot {what} {}: {e}", path.display()))
    };
    let mut report = WriteReport::default();
    let manifest_path = dir.join(MANIFEST);
    let before: BTreeSet<String> = std::fs::read_to_string(&manifest_path)
        .map(|s| {
            s.lines()
                .filter(|l| !l.is_empty())
                .map(String::from)
                .collect()
        })
        .unwrap_or_default();
    let now: BTreeSet<String> = files.iter().map(|(p, _)| p.to_string()).collect();
    for stale in before.difference(&now) {
        // Only paths this preprocessor could have written: no "..", no absolute path.
        if stale.split('/').any(|c| c == ".." || c.is_empty()) {
            continue;
        }
        let path = dir.join(stale);
        if path.is_file() {
            std::fs::remove_file(&path).map_err(|e| io("remove", &path, e))?;
            report.removed += 1;
        }
    }
    for (rel, bytes) in files {
        let path = dir.join(rel);
        if std::fs::read(&path)
            .map(|old| old == *bytes)
            .unwrap_or(false)
        {
            report.unchanged += 1;
            continue;
        }
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| io("create", parent, e))?;
        }
        std::fs::write(&path, bytes).map_err(|e| io("write", &path, e))?;
        report.written += 1;
    }
    let mut manifest = String::new();
    for p in &now {
        manifest.push_str(p);
        manifest.push('\n');
    }
    if std::fs::read_to_string(&manifest_path).ok().as_deref() != Some(manifest.as_str()) {
        std::fs::write(&manifest_path, manifest).map_err(|e| io("write", &manifest_path, e))?;
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "mdbook-inloop-assets-{name}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn only_the_modules_a_book_uses_are_selected() {
        let paths = |u: Uses| selection(u).into_iter().map(|(p, _)| p).collect::<Vec<_>>();
        assert!(paths(Uses::default()).is_empty());
        let values = paths(Uses {
            any: true,
            ..Uses::default()
        });
        assert!(values.contains(&"inloop.mjs") && values.contains(&"elements/value.mjs"));
        assert!(
            !values.iter().any(|p| p.ends_with(".wasm")),
            "inline figures alone need no wasm: {values:?}"
        );
        let lab = paths(Uses {
            any: true,
            widget: true,
            ..Uses::default()
        });
        assert!(
            lab.contains(&"pkg/inloop_wasm_bg.wasm")
                && !lab.contains(&"pkg-clinic/inloop_wasm_bg.wasm")
        );
        let clinic = paths(Uses {
            any: true,
            widget: true,
            clinic: true,
            grade: false,
        });
        assert!(
            clinic.contains(&"pkg-clinic/inloop_wasm_bg.wasm")
                && !clinic.iter().any(|p| p.starts_with("pkg-grade/"))
        );
        let grade = paths(Uses {
            any: true,
            widget: true,
            clinic: true,
            grade: true,
        });
        assert!(
            grade.contains(&"pkg-grade/inloop_wasm_bg.wasm")
                && grade.contains(&"lib/grade-worker.mjs")
        );
        assert!(!grade.contains(&"book-data.json") && !grade.contains(&"lib/assets-inline.mjs"));
    }

    #[test]
    fn a_rebuild_writes_nothing_and_stale_files_go() {
        let dir = scratch("rebuild");
        let a: &[(&str, &[u8])] = &[("a.txt", b"one"), ("sub/b.txt", b"two")];
        assert_eq!(
            write_files(&dir, a).unwrap(),
            WriteReport {
                written: 2,
                unchanged: 0,
                removed: 0
            }
        );
        let mtime = std::fs::metadata(dir.join("a.txt"))
            .unwrap()
            .modified()
            .unwrap();
        assert_eq!(
            write_files(&dir, a).unwrap(),
            WriteReport {
                written: 0,
                unchanged: 2,
                removed: 0
            }
        );
        assert_eq!(
            std::fs::metadata(dir.join("a.txt"))
                .unwrap()
                .modified()
                .unwrap(),
            mtime
        );
        std::fs::write(dir.join("mine.txt"), b"the author's").unwrap();
        let b: &[(&str, &[u8])] = &[("a.txt", b"changed")];
        assert_eq!(
            write_files(&dir, b).unwrap(),
            WriteReport {
                written: 1,
                unchanged: 0,
                removed: 1
            }
        );
        assert!(!dir.join("sub/b.txt").exists());
        assert_eq!(
            std::fs::read(dir.join("mine.txt")).unwrap(),
            b"the author's"
        );
        assert_eq!(std::fs::read(dir.join("a.txt")).unwrap(), b"changed");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
