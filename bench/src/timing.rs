//! The timing harness the `work` and `kernels` benches share.
//!
//! Dependency-free on purpose: `std::time::Instant`, a warm-up, then many batches of
//! many calls; each batch gives a per-call time and the table reports the median batch,
//! which is robust to the odd scheduler hiccup on a shared machine, with the fastest and
//! slowest batch beside it. `bench/node.mjs` times the wasm32 build the same way.

use std::time::{Duration, Instant};

/// One benchmark's result.
pub struct Timing {
    /// Stable key (the results JSON).
    pub id: String,
    /// What was timed.
    pub name: String,
    /// Median, fastest and slowest batch's time per call.
    pub median: Duration,
    pub min: Duration,
    pub max: Duration,
    /// Batches and calls per batch.
    pub batches: usize,
    pub reps: usize,
}

/// Median, min and max over `batches` of the mean time per call within a batch of
/// `reps` calls, after `max(reps, 3)` warm-up calls.
pub fn measure(
    id: &str,
    name: &str,
    batches: usize,
    reps: usize,
    mut call: impl FnMut(),
) -> Timing {
    for _ in 0..reps.max(3) {
        call();
    }
    let mut per_call: Vec<Duration> = (0..batches.max(1))
        .map(|_| {
            let start = Instant::now();
            for _ in 0..reps {
                call();
            }
            start.elapsed() / reps.max(1) as u32
        })
        .collect();
    per_call.sort();
    Timing {
        id: id.to_string(),
        name: name.to_string(),
        median: per_call[per_call.len() / 2],
        min: per_call[0],
        max: per_call[per_call.len() - 1],
        batches,
        reps,
    }
}

pub fn micros(d: Duration) -> f64 {
    d.as_secs_f64() * 1e6
}

/// Prints the table of timings.
pub fn print_table(timings: &[Timing]) {
    println!(
        "{:<72} {:>12} {:>12} {:>12}",
        "benchmark", "median us", "min us", "max us"
    );
    for t in timings {
        println!(
            "{:<72} {:>12.2} {:>12.2} {:>12.2}",
            t.name,
            micros(t.median),
            micros(t.min),
            micros(t.max)
        );
    }
}

/// The timings as JSON (`{"format", "rows": [{"id", "name", "median_s", "min_s",
/// "max_s", "batches", "reps"}]}`), written to the file named by `INLOOP_BENCH_JSON` if
/// that is set.
pub fn write_json_if_asked(timings: &[Timing], extra: &[(&str, String)]) {
    let Ok(path) = std::env::var("INLOOP_BENCH_JSON") else {
        return;
    };
    let mut s = String::from("{\"format\": \"inloop-bench-timings-v1\"");
    for (key, value) in extra {
        s.push_str(&format!(", {}: {}", json_string(key), json_string(value)));
    }
    s.push_str(", \"rows\": [\n");
    for (i, t) in timings.iter().enumerate() {
        s.push_str(&format!(
            "  {{\"id\": {}, \"name\": {}, \"median_s\": {:e}, \"min_s\": {:e}, \"max_s\": {:e}, \"batches\": {}, \"reps\": {}}}{}\n",
            json_string(&t.id),
            json_string(&t.name),
            t.median.as_secs_f64(),
            t.min.as_secs_f64(),
            t.max.as_secs_f64(),
            t.batches,
            t.reps,
            if i + 1 < timings.len() { "," } else { "" }
        ));
    }
    s.push_str("]}\n");
    if let Err(e) = std::fs::write(&path, s) {
        eprintln!("INLOOP_BENCH_JSON={path}: {e}");
        std::process::exit(1);
    }
    println!("wrote {path}");
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
