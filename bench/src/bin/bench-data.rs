//! Writes the datasets the independent-peer checks and the peer benchmarks read (see
//! `datasets.rs`): the same seeded inputs as the engine's tests and the `kernels` bench.
//!
//!     cargo run --release -p inloop-bench --bin bench-data -- OUT_DIR
//!
//! `peers_*.json` are the small inputs of `tests/peers/generate.py` (which copies them
//! into the committed fixtures); `bench_data.json` holds the full-size benchmark inputs
//! and the engine's answers on them, for `bench/peers.py` (about 5 MB, not committed).

use std::path::PathBuf;

use inloop_bench::datasets;

fn main() {
    let mut args = std::env::args().skip(1);
    let dir = match (args.next(), args.next()) {
        (Some(dir), None) if !dir.starts_with('-') => PathBuf::from(dir),
        _ => {
            eprintln!("usage: bench-data OUT_DIR");
            std::process::exit(2);
        }
    };
    if let Err(e) = std::fs::create_dir_all(&dir) {
        eprintln!("bench-data: cannot create {}: {e}", dir.display());
        std::process::exit(1);
    }
    for (name, contents) in datasets::all_files() {
        let path = dir.join(name);
        if let Err(e) = std::fs::write(&path, contents.as_bytes()) {
            eprintln!("bench-data: cannot write {}: {e}", path.display());
            std::process::exit(1);
        }
        println!("{} ({} bytes)", path.display(), contents.len());
    }
}
