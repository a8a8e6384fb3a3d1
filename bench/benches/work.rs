//! The benchmark's work timed natively (`cargo bench -p inloop-bench --bench work`): every item
//! of `inloop_bench::work` (the peers' work on the peers' data, the clinic's slider move and whole
//! run, the Tempering Lab's step at 1000 and 10,000 particles), the same closures the
//! wasm32 runner times under Node. `./build.sh bench` puts them beside the peers;
//! `INLOOP_BENCH_JSON=FILE` writes them as JSON.

extern crate alloc;

use std::hint::black_box;

use inloop_bench::{timing, work};

fn main() {
    let only: Vec<String> = std::env::var("INLOOP_BENCH_ONLY")
        .map(|s| s.split(',').map(str::to_string).collect())
        .unwrap_or_default();
    let mut timings = Vec::new();
    for item in work::ITEMS {
        if !only.is_empty() && !only.iter().any(|o| o == item.id) {
            continue;
        }
        let Some(mut run) = work::prepare(item.id) else {
            eprintln!("work bench: item {} could not be prepared", item.id);
            std::process::exit(1);
        };
        let t = timing::measure(item.id, item.work, item.batches, item.reps, || {
            black_box(run());
        });
        println!("{:<72} {:>12.2} us", item.work, timing::micros(t.median));
        timings.push(t);
    }
    println!();
    timing::print_table(&timings);
    timing::write_json_if_asked(
        &timings,
        &[("kernel_path", inloop_core::kernel_path().name().to_string())],
    );
}
