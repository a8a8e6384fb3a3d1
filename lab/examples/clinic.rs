//! `cargo run --release --example clinic`: the chapter's clinic table, computed.
//!
//! Prints our table beside the chapter's numbers, then every quantitative claim of the
//! chapter about this setup as PASS or FAIL, on the book seed and across further seeds.
//!
//! Flags: `--seed N` (default: the book seed), `--seeds N` (robustness seeds, default 20),
//! `--sweep` (the opening slider's curve), `--json` (the whole report as JSON, schema in the
//! README), `--markdown` (the clinic tables and register as markdown; the README takes them from the `readme` example), `--register` / `--register-json` (the
//! rest of the claims register: the instruments', the filters' and the exercises' claims),
//! `--svg DIR` (reliability diagram and PIT histogram of each row).

use std::process::ExitCode;

use inloop_core::{CalibrationReport, N_BINS};
use inloop_lab::clinic::book_row;
use inloop_lab::{
    claims, claims_over_seeds, clinic_report_json, default_sweep_sigmas, register, register_json,
    run_clinic, run_clinic_on, ClinicConfig, ClinicResult, ClinicScene, BOOK_SEED,
};

struct Args {
    seed: u64,
    seeds: usize,
    sweep: bool,
    json: bool,
    markdown: bool,
    register: bool,
    register_json: bool,
    svg: Option<String>,
}

const USAGE: &str = "usage: clinic [--seed N] [--seeds N] [--sweep] [--json] [--markdown] [--register] [--register-json] [--svg DIR]";

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        seed: BOOK_SEED,
        seeds: 20,
        sweep: false,
        json: false,
        markdown: false,
        register: false,
        register_json: false,
        svg: None,
    };
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .ok_or_else(|| format!("{name} needs a value\n{USAGE}"))
        };
        match a.as_str() {
            "--seed" => {
                let v = value("--seed")?;
                args.seed = v
                    .parse()
                    .map_err(|_| format!("--seed takes a whole number, not '{v}'"))?;
            }
            "--seeds" => {
                let v = value("--seeds")?;
                args.seeds = v
                    .parse()
                    .ok()
                    .filter(|&n: &usize| n <= 1000)
                    .ok_or_else(|| {
                        format!("--seeds takes a whole number from 0 to 1000, not '{v}'")
                    })?;
            }
            "--sweep" => args.sweep = true,
            "--json" => args.json = true,
            "--markdown" => args.markdown = true,
            "--register" => args.register = true,
            "--register-json" => args.register_json = true,
            "--svg" => args.svg = Some(value("--svg")?),
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown argument '{other}'\n{USAGE}")),
        }
    }
    Ok(args)
}

fn print_table(r: &ClinicResult) {
    let show_book = r.config.is_book_sensor();
    println!(
        "The clinic table, {} (seed {}){}:\n",
        r.config.true_sensor.id(),
        r.config.seed,
        if show_book {
            ", ours beside the chapter's [book]"
        } else {
            ""
        }
    );
    println!(
        "{:<42} {:>16} {:>16} {:>18} {:>18} {:>18}",
        "model", "claimed sigma", "held-out NLL", "ECE", "ESS after update", "posterior error"
    );
    for row in &r.rows {
        let e = &row.eval;
        let book = book_row(row.row).filter(|_| show_book);
        let cell = |ours: String, book: Option<String>| match book {
            Some(b) => format!("{ours} [{b}]"),
            None => ours,
        };
        println!(
            "{:<42} {:>16} {:>16} {:>18} {:>18} {:>18}",
            row.row.label(),
            cell(
                format!("{:.3}", e.claimed_sigma_hit),
                book.map(|b| b.sigma_hit.printed.to_string())
            ),
            cell(
                format!("{:.3}", e.report.mean_nll),
                book.map(|b| b.nll.printed.to_string())
            ),
            cell(
                format!("{:.4}", e.report.ece),
                book.map(|b| b.ece.printed.to_string())
            ),
            cell(
                format!("{:.2}%", e.ess_percent),
                book.map(|b| format!("{}%", b.ess_percent.printed))
            ),
            cell(
                format!("{:.3}", e.posterior_error),
                book.map(|b| b.posterior_error.printed.to_string())
            ),
        );
    }
    println!(
        "\nprior error of the clouds: {:.3} m [book 0.424 m]",
        r.prior_error
    );
    let t = &r.em.mean_log_likelihood;
    println!(
        "EM: mean log-likelihood {:.3} -> {:.3} nats/beam in {} iterations; sigma_hit {:.3} -> {:.3}, z_rand {:.3} -> {:.3}, z_short {} -> {}",
        t.first().copied().unwrap_or(f64::NAN),
        t.last().copied().unwrap_or(f64::NAN),
        t.len().saturating_sub(1),
        r.config.hand_tuned.sigma_hit(),
        r.em.model.sigma_hit(),
        r.config.hand_tuned.z_rand(),
        r.em.model.z_rand(),
        r.config.hand_tuned.z_short(),
        r.em.model.z_short()
    );
    for (name, f) in [
        ("width only (held-out NLL)", &r.best_width),
        ("temperature (validation NLL)", &r.temperature_nll),
        ("temperature (validation ECE)", &r.temperature_ece),
    ] {
        println!(
            "fit {name:<30} scale {:.4}  objective {:.5}  evaluations {}",
            f.scale, f.objective, f.evaluations
        );
    }
}

fn print_claims(r: &ClinicResult, seeds: usize) -> Result<(), String> {
    let book = claims(r);
    println!(
        "\nClaims report (PASS/FAIL: seed {}'s one draw; the verdict is over seeds 1-{} (baked), by clinic::judge):\n",
        r.config.seed,
        inloop_lab::clinic::DISTRIBUTION_SEEDS
    );
    let stats = claims_over_seeds(&r.config, seeds).map_err(|e| e.to_string())?;
    let (mut pass, mut fail) = (0, 0);
    for (i, c) in book.iter().enumerate() {
        if c.pass {
            pass += 1;
        } else {
            fail += 1;
        }
        let across = stats
            .get(i)
            .map(|s| {
                format!(
                    "{} seeds: {:.4} +- {:.4} (median {:.4}), holds {}/{}",
                    s.seeds, s.spread.mean, s.spread.sd, s.spread.median, s.holds, s.seeds
                )
            })
            .unwrap_or_default();
        let itself = match (c.book_itself, c.book_itself_holds()) {
            (Some(v), Some(ok)) => {
                format!("book itself {:.4} {}", v, if ok { "PASS" } else { "FAIL" })
            }
            _ => String::new(),
        };
        let reading = if c.reading.is_empty() {
            String::new()
        } else {
            format!(" [reading: {}]", c.reading)
        };
        let verdict = inloop_lab::clinic::baked_distribution(r.config.true_sensor.id(), c.id)
            .map(|d| inloop_lab::clinic::verdict_text(&d, c.kind))
            .unwrap_or_default();
        println!(
            "{} line {:>3} {:<30} {}{}\n          book {:<28} ours {:>10.4}   {}   {}\n          verdict ({}): {}",
            if c.pass { "PASS" } else { "FAIL" },
            c.line,
            c.id,
            c.text,
            reading,
            c.book,
            c.ours,
            itself,
            across,
            c.kind.id(),
            verdict
        );
    }
    println!(
        "\nclaims on seed {}: {pass} passed, {fail} failed",
        r.config.seed
    );
    Ok(())
}

fn print_register(r: &inloop_lab::Register) {
    for (title, claims) in [
        ("instruments and filters", &r.engine),
        ("exercises", &r.exercises),
    ] {
        println!("\nThe register: {title}\n");
        for c in claims.iter() {
            let reading = if c.reading.is_empty() {
                String::new()
            } else {
                format!(" [reading: {}]", c.reading)
            };
            println!(
                "{} line {:>3} {:<34} {}{}\n          book {:<28} ours {:>14.6e}",
                if c.pass { "PASS" } else { "FAIL" },
                c.line,
                c.id,
                c.text,
                reading,
                c.book,
                c.ours
            );
        }
    }
    println!("\nNot tested here:");
    for u in inloop_lab::register::UNTESTED {
        println!("  line {:>3}: {} ({})", u.line, u.text, u.why);
    }
}

fn print_lf(r: &ClinicResult) {
    let lf = &r.likelihood_field;
    println!(
        "\nExercise 6: the likelihood field (z_hit {}, z_rand {}, sigma_hit {}) graded on {} held-out beams:",
        lf.model.z_hit(), lf.model.z_rand(), lf.model.sigma_hit(), lf.report.n
    );
    println!(
        "  NLL {:.3}, ECE {:.4}, PIT chi2 {:.1}; histogram {:?}",
        lf.report.mean_nll, lf.report.ece, lf.report.pit_chi2, lf.report.pit_histogram
    );
    let describe: Vec<String> = lf
        .bulges
        .iter()
        .map(|&b| {
            format!(
                "bin {} (PIT {:.2}-{:.2})",
                b + 1,
                b as f64 / N_BINS as f64,
                (b + 1) as f64 / N_BINS as f64
            )
        })
        .collect();
    println!(
        "  bulges (more than 3 sd above uniform): {}",
        if describe.is_empty() {
            "none".into()
        } else {
            describe.join(", ")
        }
    );
}

fn print_sweep(scene: &ClinicScene) -> Result<(), String> {
    let sweep = scene
        .sweep(&default_sweep_sigmas())
        .map_err(|e| e.to_string())?;
    println!("\nThe opening slider: the hand-tuned family at each sigma_hit\n");
    println!(
        "{:>9} {:>8} {:>10} {:>8} {:>10} {:>12} {:>10}",
        "sigma_hit", "ECE", "PIT chi2", "NLL", "ESS %", "ESS (ptcl)", "post. err"
    );
    for p in &sweep {
        println!(
            "{:>8.2}m {:>8.4} {:>10.1} {:>8.3} {:>9.2}% {:>12.2} {:>9.3}m",
            p.sigma_hit,
            p.ece,
            p.pit_chi2,
            p.mean_nll,
            p.ess_percent,
            p.ess_particles,
            p.posterior_error
        );
    }
    Ok(())
}

#[cfg(not(target_arch = "wasm32"))]
fn write_svgs(dir: &str, r: &ClinicResult) -> Result<(), String> {
    use plotters::prelude::*;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {dir}: {e}"))?;
    let draw = |path: &str,
                title: &str,
                report: &CalibrationReport|
     -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (760, 340)).into_drawing_area();
        root.fill(&WHITE)?;
        let (left, right) = root.split_horizontally(380);
        let mut rel = ChartBuilder::on(&left)
            .caption(
                format!("{title}: reliability (ECE {:.4})", report.ece),
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(0f64..1f64, 0f64..1f64)?;
        rel.configure_mesh()
            .x_desc("nominal b/B")
            .y_desc("empirical")
            .draw()?;
        rel.draw_series(LineSeries::new([(0.0, 0.0), (1.0, 1.0)], BLACK.mix(0.4)))?;
        let points: Vec<(f64, f64)> = std::iter::once((0.0, 0.0))
            .chain(report.bins.iter().map(|b| (b.nominal, b.empirical)))
            .collect();
        rel.draw_series(LineSeries::new(points, &BLUE))?;
        let max = *report.pit_histogram.iter().max().unwrap_or(&1) as f64;
        let mut hist = ChartBuilder::on(&right)
            .caption(
                format!("PIT histogram (chi2 {:.1})", report.pit_chi2),
                ("sans-serif", 14),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(0f64..1f64, 0f64..(max * 1.1))?;
        hist.configure_mesh().x_desc("PIT").y_desc("count").draw()?;
        let width = 1.0 / N_BINS as f64;
        hist.draw_series(report.pit_histogram.iter().enumerate().map(|(b, &c)| {
            let x0 = b as f64 * width;
            Rectangle::new([(x0, 0.0), (x0 + width, c as f64)], BLUE.mix(0.5).filled())
        }))?;
        let expected = report.n as f64 / N_BINS as f64;
        hist.draw_series(LineSeries::new(
            [(0.0, expected), (1.0, expected)],
            RED.mix(0.6),
        ))?;
        root.present()?;
        Ok(())
    };
    for row in &r.rows {
        let path = format!("{dir}/{}.svg", row.row.id());
        draw(&path, row.row.label(), &row.eval.report)
            .map_err(|e| format!("writing {path}: {e}"))?;
    }
    let path = format!("{dir}/likelihood_field.svg");
    draw(&path, "likelihood field", &r.likelihood_field.report)
        .map_err(|e| format!("writing {path}: {e}"))?;
    println!("\nwrote {} SVG files to {dir}", r.rows.len() + 1);
    Ok(())
}

/// plotters is a native-only dev-dependency; the example still compiles for wasm32 tests.
#[cfg(target_arch = "wasm32")]
fn write_svgs(_dir: &str, _r: &ClinicResult) -> Result<(), String> {
    Err("--svg is available in native builds only".to_string())
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let config = ClinicConfig::book().with_seed(args.seed);
    if args.markdown {
        let d = inloop_lab::clinic::Distributions::sequential(&config, args.seeds)
            .map_err(|e| e.to_string())?;
        let body = inloop_lab::register::clinic_block_body(&d);
        println!("{body}");
        return Ok(());
    }
    if args.json {
        let json = clinic_report_json(&config, args.seeds).map_err(|e| e.to_string())?;
        println!("{json}");
        return Ok(());
    }
    if args.register || args.register_json {
        let r = register().map_err(|e| e.to_string())?;
        if args.register_json {
            println!("{}", register_json(&r));
        } else {
            print_register(&r);
        }
        return Ok(());
    }
    let scene = ClinicScene::build(&config).map_err(|e| e.to_string())?;
    let result = run_clinic_on(&scene).map_err(|e| e.to_string())?;
    print_table(&result);
    print_claims(&result, args.seeds)?;
    print_lf(&result);
    let range = run_clinic(&ClinicConfig {
        true_sensor: ClinicConfig::range_dependent().true_sensor,
        ..config.clone()
    })
    .map_err(|e| e.to_string())?;
    println!();
    print_table(&range);
    print_claims(&range, args.seeds)?;
    if args.sweep {
        print_sweep(&scene)?;
    }
    if let Some(dir) = &args.svg {
        write_svgs(dir, &result)?;
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("clinic: {message}");
            ExitCode::FAILURE
        }
    }
}
