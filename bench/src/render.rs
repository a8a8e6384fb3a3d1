//! The README's "Speed and size" block, rendered from `bench/results.json` (what
//! `./build.sh bench` measured): the side-by-side table against the peers, the browser's
//! table, the machine, and where the time goes in every missed goal. Shared by the report
//! (`bench-report`, which writes the block) and `tests/tests/bench_readme.rs` (which
//! fails when the README's block is not what the committed JSON renders to).

use serde_json::Value;
use std::fmt::Write;

/// The block's name in its markers.
pub const BLOCK: &str = "speed";

/// The line that opens the block.
pub fn begin_marker() -> String {
    format!("<!-- {BLOCK}:begin — generated from bench/results.json by `./build.sh bench`; do not edit -->")
}

/// The line that closes the block.
pub fn end_marker() -> String {
    format!("<!-- {BLOCK}:end -->")
}

/// One row of the side-by-side table: our item, the peer row doing the same work, and the
/// goal (the least acceptable peer / ours ratio), if there is one.
pub struct Row {
    pub ours: &'static str,
    pub peer: Option<&'static str>,
    pub goal: Option<f64>,
}

/// The table's rows, in order.
pub const ROWS: &[Row] = &[
    Row {
        ours: "ess_log",
        peer: Some("a"),
        goal: Some(2.0),
    },
    Row {
        ours: "ess_soft",
        peer: Some("b"),
        goal: Some(5.0),
    },
    Row {
        ours: "soft",
        peer: Some("b.systematic"),
        goal: None,
    },
    Row {
        ours: "ess_w",
        peer: Some("b.ess"),
        goal: None,
    },
    Row {
        ours: "calibrate_beam",
        peer: Some("c.beam"),
        goal: Some(10.0),
    },
    Row {
        ours: "calibrate_gauss",
        peer: Some("c.gauss"),
        goal: None,
    },
    Row {
        ours: "calibrate_gauss",
        peer: Some("c.uct"),
        goal: None,
    },
    Row {
        ours: "em",
        peer: Some("d"),
        goal: None,
    },
    Row {
        ours: "kalman",
        peer: Some("e"),
        goal: Some(100.0),
    },
    Row {
        ours: "kalman",
        peer: Some("e.harvey"),
        goal: None,
    },
    Row {
        ours: "train_epoch",
        peer: Some("f.dynamax.epoch"),
        goal: None,
    },
    Row {
        ours: "train",
        peer: Some("f.dynamax"),
        goal: None,
    },
    Row {
        ours: "train",
        peer: Some("f.statsmodels"),
        goal: None,
    },
    Row {
        ours: "clinic_evaluate",
        peer: None,
        goal: None,
    },
    Row {
        ours: "run_clinic",
        peer: None,
        goal: None,
    },
    Row {
        ours: "tempering_1000",
        peer: None,
        goal: None,
    },
    Row {
        ours: "tempering_10000",
        peer: None,
        goal: None,
    },
];

/// A time in seconds, in the unit that suits it.
pub fn time(s: f64) -> String {
    if !s.is_finite() {
        return "-".into();
    }
    let (v, unit) = if s >= 1.0 {
        (s, "s")
    } else if s >= 1e-3 {
        (s * 1e3, "ms")
    } else {
        (s * 1e6, "us")
    };
    if v >= 100.0 {
        format!("{v:.0} {unit}")
    } else if v >= 10.0 {
        format!("{v:.1} {unit}")
    } else {
        format!("{v:.2} {unit}")
    }
}

fn num(v: &Value, key: &str) -> Option<f64> {
    v.get(key).and_then(Value::as_f64)
}

fn find<'a>(rows: &'a Value, id: &str) -> Option<&'a Value> {
    rows.as_array()?
        .iter()
        .find(|r| r.get("id").and_then(Value::as_str) == Some(id))
}

/// "median [min, max]" of a timing row.
fn spread(row: &Value) -> String {
    match (num(row, "median_s"), num(row, "min_s"), num(row, "max_s")) {
        (Some(m), Some(lo), Some(hi)) => format!("{} [{}, {}]", time(m), time(lo), time(hi)),
        _ => "-".into(),
    }
}

fn ratio(x: f64) -> String {
    if x >= 100.0 {
        format!("{x:.0}x")
    } else if x >= 10.0 {
        format!("{x:.1}x")
    } else {
        format!("{x:.2}x")
    }
}

/// The goals of the side-by-side table: `(our item, peer row, goal, measured ratio)`.
pub fn goals(results: &Value) -> Vec<(&'static str, &'static str, f64, Option<f64>)> {
    let mut out = Vec::new();
    for row in ROWS {
        let (Some(peer), Some(goal)) = (row.peer, row.goal) else {
            continue;
        };
        let ours = find(&results["native"]["rows"], row.ours).and_then(|r| num(r, "median_s"));
        let theirs = find(&results["peers"]["rows"], peer).and_then(|r| num(r, "median_s"));
        out.push((row.ours, peer, goal, ours.zip(theirs).map(|(o, t)| t / o)));
    }
    out
}

/// The block's markdown (without the markers).
pub fn render(results: &Value) -> Result<String, String> {
    let native = &results["native"]["rows"];
    let wasm = &results["wasm"]["rows"];
    let peers = &results["peers"]["rows"];
    if !native.is_array() || !wasm.is_array() || !peers.is_array() {
        return Err("results: native, wasm and peers must each have rows".into());
    }
    let mut s = String::new();
    let m = &results["machine"];
    let _ = writeln!(
        s,
        "Measured by `./build.sh bench` on {} ({} logical CPUs, shared with other work: load average {} before, {} after), {}, commit {}.",
        m["cpu_model"].as_str().unwrap_or("an unknown CPU"),
        m["logical_cpus"].as_u64().unwrap_or(0),
        m["loadavg_before"].as_str().unwrap_or("?"),
        m["loadavg_after"].as_str().unwrap_or("?"),
        results["date_utc"].as_str().unwrap_or("?"),
        results["commit"].as_str().unwrap_or("?"),
    );
    let _ = writeln!(s, "{}", machine_line(m));
    let _ = writeln!(
        s,
        "Ours natively: {}{}; as wasm32: {}. Peers: {}. Every cell is the median over repeated batches [fastest, slowest]; a ratio is the peer's median over ours; a goal is checked here and never asserted by a test.\n",
        results["native"]["build"].as_str().unwrap_or("?"),
        results["native"]["kernel_path"]
            .as_str()
            .map_or(String::new(), |p| format!(" (this run's kernel path: {p})")),
        results["wasm"]["build"].as_str().unwrap_or("?"),
        results["peers"]["versions"].as_str().unwrap_or("?"),
    );
    s.push_str("| work | peer | peer's time | ours, native | ours, wasm32 (Node) | peer / ours (native, wasm32) | goal |\n");
    s.push_str("|---|---|---|---|---|---|---|\n");
    for row in ROWS {
        let ours_row = find(native, row.ours).ok_or(format!("no native row {}", row.ours))?;
        let wasm_row = find(wasm, row.ours).ok_or(format!("no wasm row {}", row.ours))?;
        let work = ours_row["name"].as_str().unwrap_or(row.ours);
        let (peer_name, peer_time, ratios, goal) = match row.peer {
            None => (
                "-".to_string(),
                "-".to_string(),
                "-".to_string(),
                "-".to_string(),
            ),
            Some(id) => match find(peers, id) {
                None => (
                    format!("(peer row {id} not run)"),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                ),
                Some(p) if p.get("skipped").is_some() => (
                    format!(
                        "{} (skipped: {})",
                        p["peer"].as_str().unwrap_or(id),
                        p["skipped"].as_str().unwrap_or("")
                    ),
                    "-".into(),
                    "-".into(),
                    "-".into(),
                ),
                Some(p) => {
                    let name = p["peer"].as_str().unwrap_or(id).to_string();
                    let t = num(p, "median_s").unwrap_or(f64::NAN);
                    let on = t / num(ours_row, "median_s").unwrap_or(f64::NAN);
                    let ow = t / num(wasm_row, "median_s").unwrap_or(f64::NAN);
                    let goal = match row.goal {
                        None => "-".to_string(),
                        Some(g) if on >= g => format!(">= {g}x: met"),
                        Some(g) => format!("**>= {g}x: missed**"),
                    };
                    (
                        name,
                        spread(p),
                        format!("{}, {}", ratio(on), ratio(ow)),
                        goal,
                    )
                }
            },
        };
        let _ = writeln!(
            s,
            "| {work} | {peer_name} | {peer_time} | {} | {} | {ratios} | {goal} |",
            spread(ours_row),
            spread(wasm_row)
        );
    }
    browser_table(&mut s, results);
    misses(&mut s, results);
    Ok(s)
}

/// The machine's SIMD features and how the peers dispatched on it: every ratio of the
/// table holds for this kind of machine only (numpy's float64 `exp`/`log` are vectorized
/// for AVX512F alone, OpenBLAS picks its kernels by core).
fn machine_line(m: &Value) -> String {
    let list = |v: &Value| -> String {
        v.as_array()
            .map(|a| {
                a.iter()
                    .filter_map(Value::as_str)
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .filter(|s| !s.is_empty())
            .unwrap_or_else(|| "none".into())
    };
    let simd = m["simd_flags"].as_str().unwrap_or("?");
    let numpy = match m.get("numpy_simd") {
        Some(n) if n.is_object() => format!(
            "numpy's dispatch: baseline {}; found {}; not found {}",
            list(&n["baseline"]),
            list(&n["found"]),
            list(&n["not_found"])
        ),
        _ => "numpy's dispatch: not recorded by this run".into(),
    };
    let blas = m["blas"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|b| {
                    format!(
                        "{} {} ({})",
                        b["internal_api"].as_str().unwrap_or("?"),
                        b["version"].as_str().unwrap_or("?"),
                        b["architecture"].as_str().unwrap_or("?")
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        })
        .filter(|s| !s.is_empty())
        .map_or_else(
            || "BLAS: not recorded by this run".into(),
            |b| format!("BLAS: {b}"),
        );
    format!("The CPU's SIMD features: {simd}. {numpy}. {blas}.")
}

fn ms(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| {
        if x >= 10.0 {
            format!("{x:.1} ms")
        } else {
            format!("{x:.2} ms")
        }
    })
}

fn browser_table(s: &mut String, results: &Value) {
    let b = &results["browser"];
    let page = &b["bench_page"];
    if !page.is_object() {
        s.push_str("\n(No browser timings in this run.)\n");
        return;
    }
    let p95 = |key: &str| num(&page[key], "p95_ms");
    let mean = |key: &str| num(&page[key], "mean_ms");
    let met = |ok: bool| if ok { "met" } else { "**missed**" };
    s.push_str("\n| in headless Chromium | measured | goal |\n|---|---|---|\n");
    let step = mean("tempering_step_1000_particles");
    let _ = writeln!(
        s,
        "| Tempering Lab step, 1000 particles | mean {}, p95 {} | <= 0.5 ms (half of 0.67-1.0): {} |",
        ms(step),
        ms(p95("tempering_step_1000_particles")),
        met(step.is_some_and(|x| x <= 0.5))
    );
    let _ = writeln!(
        s,
        "| Tempering Lab step, 10,000 particles | mean {}, p95 {} | reported |",
        ms(mean("tempering_step_10000_particles")),
        ms(p95("tempering_step_10000_particles"))
    );
    let total = p95("clinic_slider_move");
    let _ = writeln!(
        s,
        "| Clinic slider move, p95 | {} (compute {}, draw {}, each at its own p95) | <= 5 ms: {} |",
        ms(total),
        ms(p95("clinic_slider_compute_only")),
        ms(p95("clinic_slider_draw_only")),
        met(total.is_some_and(|x| x <= 5.0))
    );
    let parts = &page["clinic_draw_parts"];
    let part = |k: &str| num(&parts[k], "mean_ms");
    let _ = writeln!(
        s,
        "| the draw by canvas, mean: one chart on its canvas, the other two on 1x1 canvases | reliability {}, PIT {}, map {}; all three on 1x1 canvases {} | - |",
        ms(part("reliability")),
        ms(part("pit")),
        ms(part("map")),
        ms(part("none"))
    );
    let prof = &b["clinic_draw_profile"];
    if let Some(cats) = prof["categories_ms"].as_object() {
        let total: f64 = cats.values().filter_map(Value::as_f64).sum();
        let mut cats: Vec<(&String, f64)> = cats
            .iter()
            .filter_map(|(k, v)| Some((k, v.as_f64()?)))
            .collect();
        cats.sort_by(|a, b| b.1.total_cmp(&a.1));
        let list: Vec<String> = cats
            .iter()
            .map(|(k, v)| format!("{k} {:.0}%", 100.0 * v / total.max(1e-9)))
            .collect();
        let _ = writeln!(
            s,
            "| the draw's CPU profile ({} full redraws, {} ms) | {} | - |",
            prof["redraws"].as_u64().unwrap_or(0),
            prof["wall_ms"].as_f64().unwrap_or(0.0),
            list.join(", ")
        );
    }
    let pg = &b["page"];
    let longest = |key: &str| -> (usize, f64) {
        let tasks = pg[key].as_array().cloned().unwrap_or_default();
        let max = tasks
            .iter()
            .filter_map(|t| num(t, "duration_ms"))
            .fold(0.0, f64::max);
        (tasks.len(), max)
    };
    let (n_run, max_run) = longest("long_tasks_while_running");
    let _ = writeln!(
        s,
        "| long tasks (> 50 ms) on the main thread while the three widgets run ({} s) | {} (longest {max_run:.0} ms) | none: {} |",
        num(pg, "run_ms").unwrap_or(0.0) / 1000.0,
        n_run,
        met(n_run == 0)
    );
    if let Some(traced) = pg["long_tasks_traced_while_running"].as_array() {
        let _ = writeln!(
            s,
            "| the same run traced: tasks of the page's thread of 50 ms or more, and what ran in them | {} | - |",
            traced_causes(traced)
        );
    }
    let (n_start, max_start) = longest("long_tasks_before_run");
    let _ = writeln!(
        s,
        "| long tasks while the page loads, before the widgets run | {n_start} (longest {max_start:.0} ms) | reported |"
    );
    let _ = writeln!(
        s,
        "| time to the first interactive widget (navigation to `data-ready`) | {} ({}) | reported |",
        ms(num(pg, "first_interactive_ms")),
        pg["first_interactive_widget"].as_str().unwrap_or("?")
    );
    let _ = writeln!(
        s,
        "| the trainer's 12,000 epochs | {} | <= 1 s |",
        ms(num(page, "trainer_12000_epochs_ms"))
    );
    // One row per module the page loads (`web/pkg`, `web/pkg-clinic`, `web/pkg-grade`).
    let build = results["wasm"]["page_build"]
        .as_str()
        .unwrap_or("the page's build");
    for size in results["wasm_size"].as_array().into_iter().flatten() {
        if let (Some(module), Some(raw), Some(gz)) =
            (size["module"].as_str(), num(size, "raw"), num(size, "gzip"))
        {
            // Each module's own budget (build.sh's WASM_MODULES); a run from before budgets
            // travelled with the sizes had the page's 150 KB for all.
            let budget = num(size, "budget_kb").unwrap_or(150.0);
            let _ = writeln!(
                s,
                "| wasm module `{module}` ({build}) | {:.1} KB raw, {:.1} KB gzip | <= {budget} KB gzip: {} |",
                raw / 1024.0,
                gz / 1024.0,
                met(gz / 1024.0 <= budget)
            );
        }
    }
}

/// Where the time goes in each missed goal: the native profile `./build.sh bench` took
/// of that item alone (perf, sampling the CPU clock), its symbols by share of samples; for
/// the browser's Tempering Lab step, the native profile of the same step (the same code).
fn misses(s: &mut String, results: &Value) {
    let mut missed: Vec<_> = goals(results)
        .into_iter()
        .filter(|(_, _, goal, r)| r.is_none_or(|r| r < *goal))
        .collect();
    let step = num(
        &results["browser"]["bench_page"]["tempering_step_1000_particles"],
        "mean_ms",
    );
    if step.is_some_and(|ms| ms > 0.5) && results["profiles"]["tempering_1000"].is_array() {
        missed.push(("tempering_1000", "browser", 0.5, None));
    }
    if missed.is_empty() {
        return;
    }
    s.push_str("\nWhere the time goes in each missed goal (a `perf` profile of our native run of that item alone, self time by symbol):\n\n");
    for (ours, _, goal, r) in missed {
        let name = find(&results["native"]["rows"], ours)
            .and_then(|r| r["name"].as_str())
            .unwrap_or(ours);
        let prof = &results["profiles"][ours];
        let list: Vec<String> = prof
            .as_array()
            .map(|a| {
                a.iter()
                    .take(6)
                    .map(|e| {
                        format!(
                            "{:.0}% `{}`",
                            num(e, "percent").unwrap_or(0.0),
                            e["symbol"].as_str().unwrap_or("?")
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let against = if ours == "tempering_1000" {
            format!("in Chromium, against a goal of {goal} ms; its native profile")
        } else {
            format!(
                "{} against a goal of {goal}x",
                r.map_or("not measured".into(), ratio)
            )
        };
        let _ = writeln!(
            s,
            "- **{name}** ({against}): {}.",
            if list.is_empty() {
                "no profile recorded".to_string()
            } else {
                list.join(", ")
            }
        );
    }
}

/// The block with its markers, as it stands in the README.
pub fn marked(body: &str) -> String {
    format!("{}\n\n{}\n\n{}", begin_marker(), body.trim(), end_marker())
}

/// `text` with the block's old copy replaced by `body`'s.
pub fn splice(text: &str, body: &str) -> Result<String, String> {
    let open = format!("<!-- {BLOCK}:begin");
    let close = end_marker();
    let start = text
        .find(&open)
        .ok_or(format!("no line starting `{open}`"))?;
    let end = text[start..]
        .find(&close)
        .map(|i| start + i + close.len())
        .ok_or(format!("no `{close}` after the begin marker"))?;
    Ok(format!(
        "{}{}{}",
        &text[..start],
        marked(body),
        &text[end..]
    ))
}

/// The traced long tasks in a cell: how many, how many of them the thread spent 50 ms of
/// CPU in (the rest waited for a core), and the largest self times summed over all of them.
fn traced_causes(traced: &[Value]) -> String {
    if traced.is_empty() {
        return "none".to_string();
    }
    let cpu_bound = traced
        .iter()
        .filter(|t| num(t, "cpu_ms").is_some_and(|c| c >= 50.0))
        .count();
    let wall: f64 = traced.iter().filter_map(|t| num(t, "wall_ms")).sum();
    let cpu: f64 = traced.iter().filter_map(|t| num(t, "cpu_ms")).sum();
    let mut by_what: Vec<(String, f64, usize)> = Vec::new();
    for t in traced {
        for part in t["self_ms"].as_array().into_iter().flatten() {
            let (Some(what), Some(ms)) = (part["what"].as_str(), num(part, "ms")) else {
                continue;
            };
            match by_what.iter_mut().find(|(w, _, _)| w == what) {
                Some(entry) => {
                    entry.1 += ms;
                    entry.2 += 1;
                }
                None => by_what.push((what.to_string(), ms, 1)),
            }
        }
    }
    by_what.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    let parts: Vec<String> = by_what
        .iter()
        .take(5)
        .map(|(what, ms, n)| format!("`{what}` {ms:.0} ms (in {n})"))
        .collect();
    format!(
        "{} traced, {:.0} ms wall and {:.0} ms CPU in all; {} of them with 50 ms of CPU or more; most self time: {}",
        traced.len(),
        wall,
        cpu,
        cpu_bound,
        parts.join(", ")
    )
}
