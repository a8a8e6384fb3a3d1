//! The timing harness both crates' benchmarks share (included with `#[path]`).
//!
//! Dependency-free on purpose: `std::time::Instant`, a warm-up, then many batches of
//! many calls; each batch gives a per-call time and the table reports the median
//! batch, which is robust to the odd scheduler hiccup on a shared machine.

use std::time::{Duration, Instant};

/// One benchmark's result.
pub struct Timing {
    name: &'static str,
    median: Duration,
    min: Duration,
    target: Option<Duration>,
}

/// Median over `batches` of the mean time per call within a batch of `reps` calls.
pub fn measure(
    name: &'static str,
    target: Option<Duration>,
    batches: usize,
    reps: usize,
    mut call: impl FnMut(),
) -> Timing {
    for _ in 0..reps.max(3) {
        call();
    }
    let mut per_call: Vec<Duration> = (0..batches)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..reps {
                call();
            }
            start.elapsed() / reps as u32
        })
        .collect();
    per_call.sort();
    Timing {
        name,
        median: per_call[batches / 2],
        min: per_call[0],
        target,
    }
}

pub fn micros(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

/// Prints the table of timings against their targets.
pub fn print_table(timings: &[Timing]) {
    println!(
        "{:<40} {:>11} {:>11} {:>11}  met",
        "benchmark", "median us", "min us", "target us"
    );
    for t in timings {
        let (target, met) = match t.target {
            Some(target) => (
                format!("{:.1}", micros(target)),
                if t.median <= target { "yes" } else { "NO" },
            ),
            None => (String::from("-"), ""),
        };
        println!(
            "{:<40} {:>11.2} {:>11.2} {:>11}  {met}",
            t.name,
            micros(t.median),
            micros(t.min),
            target
        );
    }
}
