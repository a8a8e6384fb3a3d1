//! `cargo run --release -p inloop-lab --example readme`: rewrites every generated block of
//! README.md (the clinic's tables and claims register, the trainer's comparison) from what
//! the engine computes now. `--check` writes nothing and fails when a block is stale;
//! `--file PATH` names another file.

use std::process::ExitCode;

use inloop_lab::{readme_blocks, splice};

const USAGE: &str = "usage: readme [--check] [--file PATH]";

fn run() -> Result<(), String> {
    let mut check = false;
    let mut file = String::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"));
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--check" => check = true,
            "--file" => file = args.next().ok_or("--file needs a path")?,
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown argument '{other}'\n{USAGE}")),
        }
    }
    let old = std::fs::read_to_string(&file).map_err(|e| format!("{file}: {e}"))?;
    let mut new = old.clone();
    let mut stale = Vec::new();
    for block in readme_blocks().map_err(|e| e.to_string())? {
        let next = splice(&new, &block).map_err(|e| format!("{file}: {e}"))?;
        if next != new {
            stale.push(block.name);
        }
        new = next;
    }
    if check {
        if stale.is_empty() {
            println!("{file}: every generated block is current");
            return Ok(());
        }
        return Err(format!(
            "{file}: stale blocks: {}; run `cargo run --release -p inloop-lab --example readme`",
            stale.join(", ")
        ));
    }
    if stale.is_empty() {
        println!("{file}: already current");
    } else {
        std::fs::write(&file, new).map_err(|e| format!("{file}: {e}"))?;
        println!("{file}: rewrote {}", stale.join(", "));
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("readme: {e}");
            ExitCode::FAILURE
        }
    }
}
