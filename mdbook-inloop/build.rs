//! Embeds the widgets' built files in the preprocessor, so an author needs no wasm
//! toolchain: the elements' and the library's modules, the stylesheet, the three wasm
//! modules with their glue, and the book seed's figures (`book-data.json`). They come from
//! `$INLOOP_WEB_DIR`, else the crate's own `assets/` (a packaged crate), else the
//! repository's `../web` after `./build.sh build`. A missing file stops the build with a
//! message naming it and the command that makes it.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The files every book gets, by their path under the web directory.
const FIXED: &[&str] = &["inloop.mjs", "widgets.css", "book-data.json"];
/// The wasm builds, each a glue module and its wasm.
const MODULES: &[&str] = &["pkg", "pkg-clinic", "pkg-grade"];
/// Directories of modules taken whole (`.mjs` files), less the notebook bundle's stand-in.
const MODULE_DIRS: &[&str] = &["elements", "lib"];
const NOT_SHIPPED: &[&str] = &["lib/assets-inline.mjs"];

fn web_dir() -> PathBuf {
    println!("cargo:rerun-if-env-changed=INLOOP_WEB_DIR");
    if let Some(dir) = std::env::var_os("INLOOP_WEB_DIR") {
        return PathBuf::from(dir);
    }
    let manifest = PathBuf::from(
        std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"),
    );
    let packaged = manifest.join("assets");
    if packaged.join("inloop.mjs").is_file() {
        return packaged;
    }
    manifest.join("..").join("web")
}

fn missing(dir: &Path, file: &str) -> ! {
    eprintln!(
        "\nmdbook-inloop: the widgets' built files are missing: {} not found.\n\
         The preprocessor carries the widgets' wasm and JavaScript inside it; build them first,\n\
         in the inloop repository: `./build.sh build` (it writes web/pkg, web/pkg-clinic,\n\
         web/pkg-grade and web/book-data.json), then `cargo install --path mdbook-inloop`.\n\
         (Set INLOOP_WEB_DIR to take them from another directory.)\n",
        dir.join(file).display()
    );
    std::process::exit(1);
}

/// What a file is needed for (`crate::assets::Need`'s variant), from its path.
fn need(path: &str) -> &'static str {
    match path {
        "lib/clinic-worker.mjs" | "pkg-clinic/inloop_wasm_bg.wasm" => "Clinic",
        "pkg/inloop_wasm_bg.wasm" => "Page",
        "lib/grade-worker.mjs" => "Grade",
        p if p.starts_with("pkg-grade/") => "Grade",
        "book-data.json" => "Data",
        _ => "Always",
    }
}

fn main() {
    let dir = web_dir();
    let mut files: Vec<String> = FIXED.iter().map(|s| s.to_string()).collect();
    for m in MODULES {
        files.push(format!("{m}/inloop_wasm.js"));
        files.push(format!("{m}/inloop_wasm_bg.wasm"));
    }
    for sub in MODULE_DIRS {
        let d = dir.join(sub);
        println!("cargo:rerun-if-changed={}", d.display());
        let Ok(entries) = std::fs::read_dir(&d) else {
            missing(&dir, sub)
        };
        let mut names: Vec<String> = entries
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".mjs"))
            .map(|n| format!("{sub}/{n}"))
            .filter(|p| !NOT_SHIPPED.contains(&p.as_str()))
            .collect();
        names.sort();
        files.extend(names);
    }
    let mut out = String::from("/// Every embedded file: its path in the book's widget directory, its bytes, what it is needed for.\npub static FILES: &[Asset] = &[\n");
    for f in &files {
        let path = dir.join(f);
        if !path.is_file() {
            missing(&dir, f);
        }
        println!("cargo:rerun-if-changed={}", path.display());
        let abs = path.canonicalize().unwrap_or(path);
        let _ = writeln!(
            out,
            "    Asset {{ path: {f:?}, bytes: include_bytes!({:?}), need: Need::{} }},",
            abs.display().to_string(),
            need(f)
        );
    }
    out.push_str("];\n");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(out_dir.join("assets.rs"), out).expect("write OUT_DIR/assets.rs");
}
