//! The figures the mdBook preprocessor (`mdbook-inloop`) writes into a book at build time:
//! the Clinic's claims on the book seed, as the page's worker computes them
//! (`ClinicVm::claims`, the same view the claims panel and the inline figures read), the
//! table's rows and the widgets' constants (slider ranges, seeds), as one JSON document,
//! schema `inloop-book-data-v1`.
//!
//! `cargo run --release -p inloop-wasm --example book_data -- OUT.json` (`./build.sh build`
//! writes `web/book-data.json`, which the preprocessor's build embeds).

use inloop_wasm::clinic::ClinicVm;
use inloop_wasm::constants::widget_constants;
use serde::Serialize;

/// The document: everything a book page shows before (or without) its scripts.
#[derive(Serialize)]
struct BookData {
    schema: &'static str,
    seed: u64,
    constants: inloop_wasm::constants::WidgetConstants,
    table: Vec<inloop_wasm::clinic::TableRow>,
    claims: Vec<inloop_wasm::clinic::ClaimView>,
}

fn run(out: &str) -> Result<(), String> {
    let constants = widget_constants();
    let seed = constants.clinic.book_seed;
    let mut vm = ClinicVm::new(seed as f64, constants.clinic.sigma_hit_default)
        .map_err(|e| format!("the book seed's clinic: {e}"))?;
    vm.compute_table()
        .map_err(|e| format!("the book seed's table: {e}"))?;
    let claims = vm
        .claims()
        .map_err(|e| format!("the book seed's claims: {e}"))?;
    let data = BookData {
        schema: "inloop-book-data-v1",
        seed,
        table: vm.table(),
        claims,
        constants,
    };
    let json = serde_json::to_string_pretty(&data).map_err(|e| format!("JSON: {e}"))?;
    std::fs::write(out, json + "\n").map_err(|e| format!("cannot write {out}: {e}"))?;
    eprintln!(
        "book_data: {} claims and {} table rows on seed {seed} written to {out}",
        data.claims.len(),
        data.table.len()
    );
    Ok(())
}

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(out), None) = (args.next(), args.next()) else {
        eprintln!("usage: book_data OUT.json");
        std::process::exit(2);
    };
    if let Err(e) = run(&out) {
        eprintln!("book_data: {e}");
        std::process::exit(1);
    }
}
