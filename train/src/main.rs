//! The `inloop-train` command line.
//!
//! ```text
//! inloop-train [bake] [--out-dir DIR] [--quiet]
//!     learn both sensors' models, print their reports and the comparison, and
//!     write lab/src/baked/{clinic_sensor,range_sensor}.rs (what `./build.sh weights` runs)
//! inloop-train export --sensor clinic|range --out FILE.json
//!     write a baked model as an inloop-beamnet-v1 JSON weights file
//! inloop-train import FILE.json [--sensor clinic|range]
//!     validate a JSON weights file and grade it on that sensor's test split
//! inloop-train --data SCANS.csv --map MAP.yaml | --data PAIRS.csv [--max-range R]
//!              [--model AMCL.yaml] [--seed N] [--pit-seed N] [--steps N] [--out FILE.json] [--quiet]
//!     learn BeamNet on a robot's own readings (split by scan as the grade splits them),
//!     print it beside the grade's models on the held-out scans, write the weights file
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use inloop_core::weights::format_checksum_hex;
use inloop_core::{calibrate, CalibrationReport, LearnedBeamModel, Rng};
use inloop_lab::grade::GradeConfig;
use inloop_lab::BakedSensor;
use inloop_train::bake::{default_weights_dir, module_source, write_module};
use inloop_train::compare::{check_claims, compare, format_table};
use inloop_train::data::{sample_sensor_splits, SensorChoice};
use inloop_train::error::{TrainError, TrainResult};
use inloop_train::json::{model_from_json, to_json};
use inloop_train::learn::{learn_observation_model, LearnConfig, Learned};
use inloop_train::user::{learn_user, load_user_data, user_table, write_weights, UserLog};

/// How far above the true sensor's ECE the learned model's may sit and still count
/// as "calibrated" in the printed check (fixed before any run).
const ECE_MARGIN: f64 = 0.01;

fn usage() -> &'static str {
    "usage:\n  inloop-train [bake] [--out-dir DIR] [--quiet]\n  inloop-train export --sensor clinic|range --out FILE.json\n  inloop-train import FILE.json [--sensor clinic|range]\n  inloop-train --data SCANS.csv --map MAP.yaml | --data PAIRS.csv [--max-range R]\n               [--model AMCL.yaml] [--seed N] [--pit-seed N] [--steps N] [--out FILE.json] [--quiet]"
}

fn print_report(title: &str, r: &CalibrationReport) {
    println!(
        "  {title:<22} NLL {:>9.5}  ECE {:.5}  max gap {:.5}  PIT chi2 {:>7.2}  (n = {})",
        r.mean_nll, r.ece, r.max_calibration_error, r.pit_chi2, r.n
    );
    let hist: Vec<String> = r.pit_histogram.iter().map(|c| c.to_string()).collect();
    println!("  {:<22} PIT histogram [{}]", "", hist.join(" "));
}

fn print_learned(learned: &Learned) {
    println!("== {} ({:.1} s)", learned.which.describe(), learned.seconds);
    for t in &learned.trials {
        println!(
            "  lambda_short {:<5} train NLL {:>9.5}  validation NLL {:>9.5}",
            t.lambda_short, t.train_nll, t.validation_nll
        );
    }
    println!(
        "  kept lambda_short {}; temperature s = {:.6} ({} evaluations, validation NLL {:.5})",
        learned.model.lambda_short(),
        learned.temperature.scale,
        learned.temperature.evaluations,
        learned.temperature.objective
    );
    println!("  calibration report on the test split:");
    print_report("before temperature", &learned.test_before);
    print_report("after temperature", &learned.test_after);
    println!(
        "  parity: candle test NLL {:.15} vs core {:.15} (diff {:.1e})",
        learned.candle_test_nll,
        learned.test_before.mean_nll,
        (learned.candle_test_nll - learned.test_before.mean_nll).abs()
    );
}

fn bake(args: &[String]) -> TrainResult<()> {
    let mut out_dir = default_weights_dir();
    let mut quiet = false;
    let mut i = 0;
    while i < args.len() {
        match args[i].as_str() {
            "--out-dir" => {
                out_dir = PathBuf::from(
                    args.get(i + 1)
                        .ok_or_else(|| TrainError::usage("--out-dir needs a directory"))?,
                );
                i += 1;
            }
            "--quiet" => quiet = true,
            other => {
                return Err(TrainError::usage(format!(
                    "unknown argument '{other}'\n{}",
                    usage()
                )))
            }
        }
        i += 1;
    }
    let passed: Vec<String> = std::env::args().skip(1).collect();
    let command = if passed.is_empty() {
        "cargo run --release -p inloop-train".to_string()
    } else {
        format!(
            "cargo run --release -p inloop-train -- {}",
            passed.join(" ")
        )
    };
    let start = std::time::Instant::now();
    let report_every = if quiet { 0 } else { 25 };
    let mut learned_all = Vec::new();
    for which in SensorChoice::ALL {
        let learned = learn_observation_model(which, &LearnConfig::committed(which), report_every)?;
        print_learned(&learned);
        learned_all.push(learned);
    }
    let training_seconds = start.elapsed().as_secs_f64();
    for learned in &learned_all {
        let rows = compare(learned)?;
        println!(
            "\n== {}: every model on the same test split",
            learned.which.name()
        );
        print!("{}", format_table(&rows));
        if learned.which == SensorChoice::RangeDependent {
            for (line, ok) in check_claims(&rows, ECE_MARGIN) {
                println!("  [{}] {line}", if ok { "PASS" } else { "FAIL" });
            }
        }
        let source = module_source(learned, &command, &rows);
        let path = write_module(&out_dir, learned.which.module_file(), &source).map_err(|e| {
            TrainError::io(
                out_dir
                    .join(learned.which.module_file())
                    .display()
                    .to_string(),
                e,
            )
        })?;
        println!("  wrote {}", path.display());
    }
    println!(
        "\nlearning both models took {training_seconds:.1} s (total {:.1} s)",
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The value following `flag` in `args`, if the flag is present.
fn flag_value<'a>(args: &'a [String], flag: &str) -> TrainResult<Option<&'a str>> {
    match args.iter().position(|a| a == flag) {
        None => Ok(None),
        Some(i) => args
            .get(i + 1)
            .map(|v| Some(v.as_str()))
            .ok_or_else(|| TrainError::usage(format!("{flag} needs a value\n{}", usage()))),
    }
}

fn parse_sensor(name: &str) -> TrainResult<SensorChoice> {
    SensorChoice::parse(name)
        .ok_or_else(|| TrainError::usage(format!("unknown sensor '{name}': use clinic or range")))
}

fn baked_of(which: SensorChoice) -> BakedSensor {
    match which {
        SensorChoice::Clinic => BakedSensor::Clinic,
        SensorChoice::RangeDependent => BakedSensor::RangeDependent,
    }
}

fn export(args: &[String]) -> TrainResult<()> {
    let which = parse_sensor(
        flag_value(args, "--sensor")?
            .ok_or_else(|| TrainError::usage("export needs --sensor clinic|range"))?,
    )?;
    let out = flag_value(args, "--out")?
        .ok_or_else(|| TrainError::usage("export needs --out FILE.json"))?;
    let file = baked_of(which).weights_file();
    std::fs::write(out, to_json(&file) + "\n").map_err(|e| TrainError::io(out, e))?;
    println!(
        "wrote {out}: the baked {} model, hidden {}, {} parameters, checksum {}",
        which.name(),
        file.hidden,
        file.params.len(),
        format_checksum_hex(file.checksum)
    );
    Ok(())
}

fn import(args: &[String]) -> TrainResult<()> {
    let path = args
        .first()
        .filter(|a| !a.starts_with("--"))
        .ok_or_else(|| TrainError::usage("import needs a FILE.json"))?;
    let text = std::fs::read_to_string(path).map_err(|e| TrainError::io(path.as_str(), e))?;
    let (file, model) = model_from_json(&text, path)?;
    let which = match flag_value(args, "--sensor")? {
        Some(name) => parse_sensor(name)?,
        None => SensorChoice::ALL
            .into_iter()
            .find(|&w| baked_of(w).metadata().checksum == file.checksum)
            .ok_or_else(|| TrainError::usage("these weights are not a baked model's: say which sensor to grade them on with --sensor clinic|range"))?,
    };
    println!(
        "{path}: valid inloop-beamnet-v1 file; hidden {}, max_range {}, lambda_short {}, temperature {}, checksum {}",
        file.hidden,
        file.max_range,
        file.lambda_short,
        file.temperature,
        format_checksum_hex(file.checksum)
    );
    let config = LearnConfig::committed(which);
    let splits = sample_sensor_splits(which, &config.data);
    let grade =
        |m: &LearnedBeamModel| calibrate(m, &splits.test, &mut Rng::seed_from_u64(config.pit_seed));
    println!(
        "calibration report on the {} sensor's test split:",
        which.name()
    );
    print_report("without temperature", &grade(&model.unscaled())?);
    print_report("with the file's", &grade(&model)?);
    Ok(())
}

fn parse_flag<T: std::str::FromStr>(args: &[String], flag: &str) -> TrainResult<Option<T>> {
    match flag_value(args, flag)? {
        None => Ok(None),
        Some(v) => v
            .parse()
            .map(Some)
            .map_err(|_| TrainError::usage(format!("{flag} takes a number, not '{v}'"))),
    }
}

/// `--data`: learn_observation_model on a robot's own readings.
fn learn_on_data(args: &[String]) -> TrainResult<()> {
    const KNOWN: [&str; 10] = [
        "--data",
        "--map",
        "--max-range",
        "--model",
        "--seed",
        "--pit-seed",
        "--steps",
        "--out",
        "--quiet",
        "--help",
    ];
    let mut i = 0;
    while i < args.len() {
        let a = args[i].as_str();
        if !KNOWN.contains(&a) {
            return Err(TrainError::usage(format!(
                "unknown argument '{a}'\n{}",
                usage()
            )));
        }
        i += if a == "--quiet" { 1 } else { 2 };
    }
    let data = flag_value(args, "--data")?
        .ok_or_else(|| TrainError::usage("--data needs a file"))?
        .to_string();
    let log = match flag_value(args, "--map")? {
        Some(map) => UserLog::Scans {
            scans: data,
            map: map.to_string(),
        },
        None => UserLog::Pairs {
            pairs: data,
            max_range: parse_flag(args, "--max-range")?,
        },
    };
    let mut config = GradeConfig::default();
    if let Some(seed) = parse_flag(args, "--seed")? {
        config.seed = seed;
    }
    config.pit_seed = parse_flag(args, "--pit-seed")?;
    let steps: Option<usize> = parse_flag(args, "--steps")?;
    let out = flag_value(args, "--out")?
        .unwrap_or("weights.json")
        .to_string();
    let quiet = args.iter().any(|a| a == "--quiet");
    let start = std::time::Instant::now();
    let user = load_user_data(&log, flag_value(args, "--model")?, config)?;
    let s = &user.split;
    println!(
        "== {}: {} readings graded, maximum range {} m; split {}: fit {} scans / {} readings, validation {} / {}, held out {} / {}",
        user.readings.source.file(),
        user.readings.pairs.len(),
        user.readings.max_range,
        match s.source {
            inloop_lab::grade::SplitSource::File => "by the file's split column".to_string(),
            inloop_lab::grade::SplitSource::Seeded(seed) => format!("by scan with seed {seed}"),
        },
        s.scans[0],
        s.fit.len(),
        s.scans[1],
        s.validation.len(),
        s.scans[2],
        s.held_out.len()
    );
    for w in &user.readings.warnings {
        println!("  {w}");
    }
    let learned = learn_user(&user, steps, if quiet { 0 } else { 25 })?;
    for t in &learned.fit.trials {
        println!(
            "  lambda_short {:<5} train NLL {:>9.5}  validation NLL {:>9.5}",
            t.lambda_short, t.train_nll, t.validation_nll
        );
    }
    println!(
        "  kept lambda_short {}; temperature s = {:.6} on validation",
        learned.fit.model.lambda_short(),
        learned.fit.temperature.scale
    );
    println!(
        "\n== every model on the same {} held-out readings (PIT seed {}):",
        s.held_out.len(),
        user.config.pit_seed()
    );
    for (label, r) in user_table(&learned) {
        println!(
            "  {label:<44} NLL {:>9.5}  ECE {:.5}  PIT chi2 {:>7.2}",
            r.mean_nll, r.ece, r.pit_chi2
        );
    }
    let path = std::path::PathBuf::from(&out);
    write_weights(&path, &learned.weights)?;
    println!(
        "\nwrote {} (inloop-beamnet-v1: load it in the Clinic with \"load weights\"), checksum {}; {:.1} s",
        path.display(),
        format_checksum_hex(learned.weights.checksum),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn main() -> ExitCode {
    // One thread: the machine's two cores are shared, and a fixed thread count keeps
    // the arithmetic the same from run to run.
    std::env::set_var("RAYON_NUM_THREADS", "1");
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("-h" | "--help" | "help") => {
            println!("{}", usage());
            Ok(())
        }
        None => bake(&args),
        _ if args.iter().any(|a| a == "--data") => learn_on_data(&args),
        Some("bake") => bake(&args[1..]),
        Some("export") => export(&args[1..]),
        Some("import") => import(&args[1..]),
        Some(a) if a.starts_with("--") => bake(&args),
        Some(other) => Err(TrainError::usage(format!(
            "unknown command '{other}'\n{}",
            usage()
        ))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("inloop-train: {e}");
            ExitCode::FAILURE
        }
    }
}
