//! `cargo run --release -p inloop-lab --example grade_data`: writes `tests/data/`, the
//! simulated robot as a real robot's files (the Apartment as a ROS map, both simulated
//! sensors' clinic readings as scan logs and a pair file, the hand-tuned model as an nav2
//! AMCL file, and a README). `--out DIR` writes elsewhere; `--check` writes nothing and
//! fails when a file differs from what would be written; `--large N` writes only
//! `scans_large.csv`, N poses of the clinic's sensor with no split column (125000 poses
//! are a million readings, for trying the streaming pass).

use std::path::PathBuf;
use std::process::ExitCode;

use inloop_lab::grade::simulated::{large_scan_csv, test_data_files};

const USAGE: &str = "usage: grade_data [--out DIR] [--check] [--large N]";

fn run() -> Result<(), String> {
    let mut out = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data"));
    let mut check = false;
    let mut large: Option<usize> = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a directory")?),
            "--check" => check = true,
            "--large" => {
                let v = args.next().ok_or("--large needs a number of poses")?;
                large = Some(
                    v.parse()
                        .map_err(|_| format!("--large takes a whole number, not '{v}'"))?,
                );
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown argument '{other}'\n{USAGE}")),
        }
    }
    let files = match large {
        Some(n) => vec![(
            String::from("scans_large.csv"),
            large_scan_csv(n).map_err(|e| e.to_string())?.into_bytes(),
        )],
        None => test_data_files().map_err(|e| e.to_string())?,
    };
    if check {
        let stale: Vec<&str> = files
            .iter()
            .filter(|(name, bytes)| std::fs::read(out.join(name)).ok().as_deref() != Some(bytes))
            .map(|(name, _)| name.as_str())
            .collect();
        if stale.is_empty() {
            println!("{}: every file is current", out.display());
            return Ok(());
        }
        return Err(format!("{}: stale: {}", out.display(), stale.join(", ")));
    }
    std::fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    for (name, bytes) in &files {
        let path = out.join(name);
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {} ({} bytes)", path.display(), bytes.len());
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("grade_data: {e}");
            ExitCode::FAILURE
        }
    }
}
