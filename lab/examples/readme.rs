//! `cargo run --release -p inloop-lab --example readme`: rewrites every generated block of
//! README.md (the clinic's tables and claims register, the trainer's comparison) and the
//! baked verdicts the page shows (`lab/src/baked/distribution.rs`) from what the engine
//! computes now, the clinic's distribution seeds run on every core. `--check` writes
//! nothing and fails when either is stale; `--file PATH` names another README.

use std::process::ExitCode;

use inloop_lab::clinic::seed_runs;
use inloop_lab::{
    readme_blocks_from, readme_distributions, splice, ClinicConfig, ClinicResult,
    BAKED_DISTRIBUTION_PATH,
};

/// The clinic on `seeds`, split into one contiguous chunk per core; the runs are put back
/// in seed order, so the result does not depend on the number of threads.
fn parallel_runs(config: &ClinicConfig, seeds: &[u64]) -> inloop_core::Result<Vec<ClinicResult>> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = seeds.len().div_ceil(threads.max(1)).max(1);
    std::thread::scope(|scope| {
        let handles: Vec<_> = seeds
            .chunks(chunk)
            .map(|c| scope.spawn(move || seed_runs(config, c)))
            .collect();
        let mut runs = Vec::with_capacity(seeds.len());
        for h in handles {
            runs.extend(h.join().expect("a clinic thread panicked")?);
        }
        Ok(runs)
    })
}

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
    let started = std::time::Instant::now();
    let d = readme_distributions(&parallel_runs).map_err(|e| e.to_string())?;
    eprintln!(
        "readme: {} seeds x 2 sensors in {:.1} s",
        d.book.over.seeds,
        started.elapsed().as_secs_f64()
    );
    let mut new = old.clone();
    let mut stale = Vec::new();
    for block in readme_blocks_from(&d).map_err(|e| e.to_string())? {
        let next = splice(&new, &block).map_err(|e| format!("{file}: {e}"))?;
        if next != new {
            stale.push(block.name);
        }
        new = next;
    }
    let baked_file = format!(
        "{}/../{BAKED_DISTRIBUTION_PATH}",
        env!("CARGO_MANIFEST_DIR")
    );
    let baked = d.baked_source();
    let baked_stale = std::fs::read_to_string(&baked_file).ok().as_deref() != Some(baked.as_str());
    if baked_stale {
        stale.push("baked distribution");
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
    if baked_stale {
        std::fs::write(&baked_file, baked).map_err(|e| format!("{baked_file}: {e}"))?;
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
