//! The preprocessor as an author uses it: a fresh `mdbook init` book, one
//! `[preprocessor.inloop]` table, directives in a chapter and in a subfolder's chapter,
//! built by the real mdBook (`$MDBOOK`, else `mdbook` on PATH; build.sh's mdbook stage
//! installs the pinned one), rebuilt, and broken on purpose.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

fn mdbook() -> String {
    std::env::var("MDBOOK").unwrap_or_else(|_| "mdbook".to_string())
}

/// PATH with this crate's binary first, so mdBook finds `mdbook-inloop` as an installed one.
fn path_with_preprocessor() -> String {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_mdbook-inloop"));
    let dir = bin.parent().unwrap().display().to_string();
    format!("{dir}:{}", std::env::var("PATH").unwrap_or_default())
}

fn run(dir: &Path, args: &[&str]) -> (bool, String) {
    let out = Command::new(mdbook())
        .args(args)
        .current_dir(dir)
        .env("PATH", path_with_preprocessor())
        .stdin(std::process::Stdio::null())
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run {} (install mdBook 0.5.4, or set MDBOOK): {e}",
                mdbook()
            )
        });
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

fn fresh_book(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdbook-inloop-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (ok, log) = run(
        &dir,
        &["init", "--ignore", "git", "--title", "An author's book"],
    );
    assert!(ok, "mdbook init: {log}");
    let toml = dir.join("book.toml");
    let mut t = std::fs::read_to_string(&toml).unwrap();
    t.push_str("\n[preprocessor.inloop]\n");
    std::fs::write(&toml, t).unwrap();
    dir
}

fn mtimes(dir: &Path) -> Vec<(PathBuf, SystemTime)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((
                    p.clone(),
                    std::fs::metadata(&p).unwrap().modified().unwrap(),
                ));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn a_fresh_book_gets_its_widgets_at_any_depth_and_keeps_them_on_rebuild() {
    let dir = fresh_book("fresh");
    let src = dir.join("src");
    std::fs::write(
        src.join("chapter_1.md"),
        "# Chapter 1\n\n{{#inloop clinic sigma-hit=0.05 panels=reliability,ess}}\n\nThe hand-tuned model's ECE is {{#inloop-value hand_tuned.ece}}.\n",
    )
    .unwrap();
    std::fs::create_dir_all(src.join("advanced")).unwrap();
    std::fs::write(
        src.join("advanced/more.md"),
        "# More\n\n{{#inloop tempering kappa=3 paused}}\n",
    )
    .unwrap();
    let mut summary = std::fs::read_to_string(src.join("SUMMARY.md")).unwrap();
    summary.push_str("- [More](advanced/more.md)\n");
    std::fs::write(src.join("SUMMARY.md"), summary).unwrap();

    let (ok, log) = run(&dir, &["build"]);
    assert!(ok, "mdbook build: {log}");
    assert!(
        log.contains("mdbook-inloop: 2 widgets and 1 inline figures in 2 chapters"),
        "{log}"
    );
    let book = dir.join("book");
    for f in [
        "inloop/inloop.mjs",
        "inloop/widgets.css",
        "inloop/mdbook.css",
        "inloop/elements/value.mjs",
        "inloop/pkg/inloop_wasm_bg.wasm",
        "inloop/pkg-clinic/inloop_wasm_bg.wasm",
    ] {
        assert!(book.join(f).is_file(), "{f} in the built book");
    }
    // The Clinic shows reliability and ess only: no grade panel, so no grade module.
    assert!(
        !book.join("inloop/pkg-grade").exists(),
        "the grade's module is written only for a Clinic with its grade panel"
    );
    let one = std::fs::read_to_string(book.join("chapter_1.html")).unwrap();
    assert!(
        one.contains("<script type=\"module\" src=\"inloop/inloop.mjs\"></script>"),
        "root chapter's loader"
    );
    assert!(
        one.contains("<inloop-clinic sigma-hit=\"0.05\" panels=\"reliability,ess\" hash=\"link\">"),
        "{one}"
    );
    assert!(
        one.contains("<span class=\"inloop-value-figure\">0.1036</span>"),
        "the book seed's figure is in the page"
    );
    assert!(one.contains("holds 50/100"), "its badge");
    assert_eq!(
        one.matches("inloop/inloop.mjs").count(),
        1,
        "the loader once per page"
    );
    let more = std::fs::read_to_string(book.join("advanced/more.html")).unwrap();
    assert!(
        more.contains("<script type=\"module\" src=\"../inloop/inloop.mjs\"></script>"),
        "subfolder chapter's loader"
    );
    assert!(more.contains("href=\"../inloop/widgets.css\""));
    assert!(
        !std::fs::read_to_string(book.join("introduction.html"))
            .unwrap_or_default()
            .contains("inloop.mjs"),
        "no loader on a page without directives"
    );

    // A rebuild writes nothing into src/inloop (so `mdbook serve`, which watches src/,
    // does not loop) and the built book still has every file.
    let before = mtimes(&src.join("inloop"));
    let (ok, log) = run(&dir, &["build"]);
    assert!(ok, "second build: {log}");
    assert!(log.contains("0 files written"), "{log}");
    assert_eq!(
        mtimes(&src.join("inloop")),
        before,
        "a rebuild rewrote a file"
    );
    assert!(
        book.join("inloop/pkg-clinic/inloop_wasm_bg.wasm").is_file(),
        "the files survive a rebuild"
    );

    // The grade panel asked for: its module arrives; the Tempering Lab removed: still needed
    // by nobody else, nothing else goes.
    std::fs::write(
        src.join("chapter_1.md"),
        "# Chapter 1\n\n{{#inloop clinic}}\n",
    )
    .unwrap();
    let (ok, log) = run(&dir, &["build"]);
    assert!(ok, "third build: {log}");
    assert!(book.join("inloop/pkg-grade/inloop_wasm_bg.wasm").is_file());
    // No directive left anywhere: the files go, the author's own stay.
    std::fs::write(src.join("inloop/mine.txt"), "the author's").unwrap();
    std::fs::write(src.join("chapter_1.md"), "# Chapter 1\n").unwrap();
    std::fs::write(src.join("advanced/more.md"), "# More\n").unwrap();
    let (ok, log) = run(&dir, &["build"]);
    assert!(ok, "fourth build: {log}");
    assert!(
        !src.join("inloop/inloop.mjs").exists()
            && !book.join("inloop/pkg/inloop_wasm_bg.wasm").exists(),
        "unused files removed: {log}"
    );
    assert_eq!(
        std::fs::read_to_string(src.join("inloop/mine.txt")).unwrap(),
        "the author's"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_directive_or_option_stops_the_build_naming_where() {
    let dir = fresh_book("bad");
    let src = dir.join("src");
    std::fs::write(
        src.join("chapter_1.md"),
        "# Chapter 1\n\nText.\n\n{{#inloop clinic sigma-hit=0.5}}\n",
    )
    .unwrap();
    let (ok, log) = run(&dir, &["build"]);
    assert!(!ok, "the build must fail");
    assert!(log.contains("chapter_1.md:5: {{#inloop clinic}}: sigma-hit=0.5: must be a number from 0.01 to 0.3 (metres)"), "{log}");
    std::fs::write(
        src.join("chapter_1.md"),
        "# Chapter 1\n\nECE {{#inloop-value hand_tuned.eec}}.\n",
    )
    .unwrap();
    let (ok, log) = run(&dir, &["build"]);
    assert!(
        !ok && log.contains("chapter_1.md:3: {{#inloop-value}}: 'hand_tuned.eec' names no claim"),
        "{log}"
    );
    std::fs::write(src.join("chapter_1.md"), "# Chapter 1\n").unwrap();
    let toml = dir.join("book.toml");
    let t = std::fs::read_to_string(&toml).unwrap().replace(
        "[preprocessor.inloop]\n",
        "[preprocessor.inloop]\nhash = \"sometimes\"\n",
    );
    std::fs::write(&toml, t).unwrap();
    let (ok, log) = run(&dir, &["build"]);
    assert!(
        !ok && log.contains(
            "book.toml: [preprocessor.inloop] field 'hash': \"sometimes\" is not a hash mode"
        ),
        "{log}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
