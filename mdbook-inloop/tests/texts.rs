//! The inline figure's words are written twice, in Rust at build time (`figures::texts`)
//! and in JavaScript when the Clinic draws a seed (`claimTexts` in
//! `web/elements/value.mjs`): here both write every claim of the book data, and must agree
//! word for word (node runs the element's module with a stand-in `HTMLElement`).

use std::process::Command;

use mdbook_inloop::figures::{texts, BookData};

#[test]
fn the_page_and_the_preprocessor_write_the_same_words_for_every_claim() {
    let data = BookData::embedded().unwrap();
    let module = format!("{}/../web/elements/value.mjs", env!("CARGO_MANIFEST_DIR"));
    let book_data = format!("{}/../web/book-data.json", env!("CARGO_MANIFEST_DIR"));
    let script = format!(
        "globalThis.HTMLElement = class {{}};\n\
         const {{ claimTexts }} = await import({module:?});\n\
         const data = JSON.parse(await (await import('node:fs/promises')).readFile({book_data:?}, 'utf8'));\n\
         console.log(JSON.stringify(data.claims.map((c) => claimTexts(c, data.seed))));"
    );
    let out = Command::new("node")
        .args(["--input-type=module", "-e", &script])
        .output()
        .expect("node runs (build.sh installs it)");
    assert!(
        out.status.success(),
        "node: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let js: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let js = js.as_array().unwrap();
    assert_eq!(js.len(), data.claims.len());
    for (claim, j) in data.claims.iter().zip(js) {
        let t = texts(claim, data.seed);
        for (field, ours) in [
            ("figure", t.figure.as_str()),
            ("badge", t.badge.as_str()),
            ("mark", t.mark),
            ("spoken", t.spoken.as_str()),
            ("tip", t.tip.as_str()),
            ("verdict", t.verdict.as_str()),
            ("draw", t.draw),
        ] {
            assert_eq!(j[field].as_str(), Some(ours), "claim {}: {field}", claim.id);
        }
    }
    eprintln!(
        "{} claims: the same words from Rust and from JavaScript",
        data.claims.len()
    );
}
