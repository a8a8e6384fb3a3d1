//! `bench-report`: the last step of `./build.sh bench`. Collects what the run measured
//! (the native and wasm32 timings of bench/src/work.rs, the peers' timings from
//! bench/peers.py, the browser's from tests/browser/bench-run.mjs, the page's wasm size,
//! perf profiles of the goal items) with the machine's name into one results JSON, prints
//! the side-by-side table, and rewrites the README's "speed" block from that JSON.
//!
//! ```text
//! bench-report --native N.json --wasm W.json --peers P.json [--browser B.json]
//!              [--profile ID=perf-report.txt ...] [--size MODULE=RAW,GZIP,BUDGET_KB ...]
//!              [--native-build TEXT] [--wasm-build TEXT] [--page-build TEXT]
//!              [--loadavg-before TEXT] --out bench/results.json [--readme README.md]
//! bench-report --render bench/results.json [--readme README.md]
//!              (print the block, or rewrite the README's block, from a results JSON)
//! ```

use std::process::ExitCode;

use serde_json::{json, Map, Value};

use inloop_bench::render;

fn read_json(path: &str) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))
}

/// The machine the run measured: CPU, its SIMD features, the load, and how the peers'
/// libraries dispatched on it (numpy's targets found and not found, OpenBLAS's core), since
/// every ratio depends on all of them.
fn machine(loadavg_before: &str, peers_env: &Value) -> Value {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let cpu = cpuinfo
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, v)| v.trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    let logical = cpuinfo
        .lines()
        .filter(|l| l.starts_with("processor"))
        .count();
    let flags = cpuinfo
        .lines()
        .find(|l| l.starts_with("flags"))
        .map(|l| {
            [
                "sse2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512vl",
            ]
            .iter()
            .filter(|f| l.split_whitespace().any(|w| w == **f))
            .copied()
            .collect::<Vec<_>>()
            .join(" ")
        })
        .unwrap_or_default();
    let loadavg = |s: String| s.split_whitespace().take(3).collect::<Vec<_>>().join(" ");
    json!({
        "cpu_model": cpu,
        "logical_cpus": logical,
        "simd_flags": flags,
        "os": std::fs::read_to_string("/proc/version").unwrap_or_default().split_whitespace().take(3).collect::<Vec<_>>().join(" "),
        "loadavg_before": loadavg_before,
        "loadavg_after": loadavg(std::fs::read_to_string("/proc/loadavg").unwrap_or_default()),
        "numpy_simd": peers_env["numpy_simd"].clone(),
        "blas": peers_env["blas"].clone(),
    })
}

/// `perf report --stdio --no-children --sort symbol` lines `  33.09%  [.] symbol  ...` as
/// `{percent, symbol}` (user-space symbols only: the kernel's `[k]` are the machine's
/// noise), the symbol without its hash.
fn parse_perf(text: &str) -> Value {
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.trim_start();
        let Some((pct, rest)) = line.split_once('%') else {
            continue;
        };
        let Ok(percent) = pct.trim().parse::<f64>() else {
            continue;
        };
        let Some((_, symbol)) = rest.split_once("[.] ") else {
            continue;
        };
        // The symbol ends where perf's next column begins (two or more spaces).
        let mut symbol = symbol.split("  ").next().unwrap_or("").trim().to_string();
        if let Some(i) = symbol.rfind("::h") {
            if symbol[i + 3..].chars().all(|c| c.is_ascii_hexdigit()) && symbol.len() - i == 19 {
                symbol.truncate(i);
            }
        }
        out.push(json!({ "percent": percent, "symbol": symbol }));
        if out.len() == 10 {
            break;
        }
    }
    Value::Array(out)
}

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let mut opts: Map<String, Value> = Map::new();
    let mut profiles: Map<String, Value> = Map::new();
    let mut sizes: Vec<Value> = Vec::new();
    while let Some(a) = args.next() {
        let key = a
            .strip_prefix("--")
            .ok_or(format!("unexpected argument '{a}'"))?
            .to_string();
        let value = args.next().ok_or(format!("--{key} needs a value"))?;
        if key == "profile" {
            let (id, path) = value.split_once('=').ok_or("--profile needs ID=FILE")?;
            let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
            profiles.insert(id.to_string(), parse_perf(&text));
        } else if key == "size" {
            // --size MODULE=RAW,GZIP,BUDGET_KB, once per wasm module (build.sh's table).
            let bad = || format!("--size {value}: needs MODULE=RAW,GZIP,BUDGET_KB");
            let (module, bytes) = value.split_once('=').ok_or_else(bad)?;
            let numbers: Vec<u64> = bytes
                .split(',')
                .map(|v| {
                    v.trim()
                        .parse::<u64>()
                        .map_err(|e| format!("--size {value}: {e}"))
                })
                .collect::<Result<_, _>>()?;
            let [raw, gz, budget_kb] = numbers[..] else {
                return Err(bad());
            };
            sizes.push(json!({ "module": module, "raw": raw, "gzip": gz, "budget_kb": budget_kb }));
        } else {
            opts.insert(key, Value::String(value));
        }
    }
    let opt = |k: &str| opts.get(k).and_then(Value::as_str).map(str::to_string);
    if let Some(path) = opt("render") {
        let body = render::render(&read_json(&path)?)?;
        match opt("readme") {
            Some(readme) => splice_readme(&readme, &body)?,
            None => println!("{body}"),
        }
        return Ok(());
    }
    let need = |k: &str| opt(k).ok_or(format!("--{k} is required"));
    let native = read_json(&need("native")?)?;
    let wasm = read_json(&need("wasm")?)?;
    let peers = read_json(&need("peers")?)?;
    let browser = match opt("browser") {
        Some(p) => read_json(&p)?,
        None => Value::Null,
    };
    let size = Value::Array(sizes);
    let env = &peers["environment"];
    let versions: Vec<String> = env["packages"]
        .as_object()
        .map(|p| {
            p.iter()
                .filter_map(|(k, v)| Some(format!("{k} {}", v.as_str()?)))
                .collect()
        })
        .unwrap_or_default();
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let date = std::process::Command::new("date")
        .args(["-u", "+%Y-%m-%dT%H:%M:%SZ"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let keep = |row: &Value, keys: &[&str]| {
        let mut m = Map::new();
        for k in keys {
            if let Some(v) = row.get(*k) {
                m.insert(k.to_string(), v.clone());
            }
        }
        Value::Object(m)
    };
    let timing_keys = [
        "id", "name", "median_s", "min_s", "max_s", "batches", "reps",
    ];
    let rows = |doc: &Value| -> Vec<Value> {
        doc["rows"]
            .as_array()
            .map(|a| a.iter().map(|r| keep(r, &timing_keys)).collect())
            .unwrap_or_default()
    };
    let peer_rows: Vec<Value> = peers["rows"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|r| {
                    keep(
                        r,
                        &[
                            "id",
                            "work",
                            "peer",
                            "median_s",
                            "min_s",
                            "max_s",
                            "repeats",
                            "calls_per_repeat",
                            "extrapolated",
                            "skipped",
                            "check",
                        ],
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let results = json!({
        "format": "inloop-bench-results-v1",
        "date_utc": date,
        "commit": commit,
        "machine": machine(&opt("loadavg-before").unwrap_or_default(), env),
        "native": {
            "build": opt("native-build").unwrap_or_default(),
            "kernel_path": native["kernel_path"].clone(),
            "rows": rows(&native),
        },
        "wasm": {
            "build": opt("wasm-build").unwrap_or_default(),
            "page_build": opt("page-build").unwrap_or_default(),
            "runtime": wasm["runtime"].clone(),
            "rows": rows(&wasm),
        },
        "peers": {
            "versions": format!("Python {}, {}", env["python"].as_str().unwrap_or("?"), versions.join(", ")),
            "quick": peers["quick"].clone(),
            "rows": peer_rows,
        },
        "browser": browser,
        "wasm_size": size,
        "profiles": Value::Object(profiles),
    });
    let out = need("out")?;
    let text = serde_json::to_string_pretty(&results).map_err(|e| e.to_string())? + "\n";
    std::fs::write(&out, text).map_err(|e| format!("{out}: {e}"))?;
    let body = render::render(&results)?;
    println!("{body}");
    for (ours, peer, goal, r) in render::goals(&results) {
        println!(
            "goal {ours} vs {peer}: >= {goal}x, measured {}",
            r.map_or("-".into(), |r| format!(
                "{r:.2}x{}",
                if r >= goal { " (met)" } else { " (MISSED)" }
            ))
        );
    }
    println!("wrote {out}");
    if let Some(readme) = opt("readme") {
        splice_readme(&readme, &body)?;
    }
    Ok(())
}

/// Rewrites the README's block with `body` (only when it changed).
fn splice_readme(readme: &str, body: &str) -> Result<(), String> {
    let old = std::fs::read_to_string(readme).map_err(|e| format!("{readme}: {e}"))?;
    let new = render::splice(&old, body).map_err(|e| format!("{readme}: {e}"))?;
    if new != old {
        std::fs::write(readme, new).map_err(|e| format!("{readme}: {e}"))?;
        println!("{readme}: rewrote the {} block", render::BLOCK);
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bench-report: {e}");
            ExitCode::FAILURE
        }
    }
}
