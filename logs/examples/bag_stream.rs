//! How a large bag streams: writes a synthetic bag, or reads one and prints the time and
//! the process's peak memory (a bag is never held whole, so the peak stays flat as the bag
//! grows).
//!
//! ```sh
//! cargo run --release -p inloop-logs --example bag_stream -- write big.mcap 200000 720 [plain]
//! cargo run --release -p inloop-logs --example bag_stream -- read big.mcap
//! ```

use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;

use inloop_logs::bag::write::{write_db3, write_mcap, Chunks, OwnedMessage};
use inloop_logs::msgs::{
    encode_laser_scan, encode_tf_message, Header, LaserScan, Transform, LASER_SCAN, TF_MESSAGE,
};
use inloop_logs::tf::from_yaw;
use inloop_logs::{convert_bag, open_bag, BagOptions};

/// The process's peak resident memory (kB), from `/proc/self/status`.
fn peak_kb() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// `scans` scans of `beams` beams at 10 Hz, each with its TF (map -> base_scan).
fn messages(scans: u64, beams: usize) -> impl Iterator<Item = OwnedMessage> {
    (0..scans).flat_map(move |k| {
        let ns = k * 100_000_000;
        let stamp = ((ns / 1_000_000_000) as i32, (ns % 1_000_000_000) as u32);
        let t = k as f64 * 0.1;
        let pose = Transform {
            translation: [t.cos(), t.sin(), 0.0],
            rotation: from_yaw(t),
        };
        let scan = LaserScan {
            header: Header {
                stamp: t,
                frame_id: "base_scan".to_string(),
            },
            angle_min: -3.0,
            angle_max: 3.0,
            angle_increment: 6.0 / beams as f32,
            range_min: 0.1,
            range_max: 30.0,
            ranges: (0..beams).map(|i| 1.0 + (i % 50) as f32 * 0.1).collect(),
        };
        [
            OwnedMessage {
                topic: "/tf".to_string(),
                type_name: TF_MESSAGE.to_string(),
                log_time: ns,
                data: encode_tf_message(&[("map", "base_scan", pose)], stamp),
            },
            OwnedMessage {
                topic: "/scan".to_string(),
                type_name: LASER_SCAN.to_string(),
                log_time: ns + 1,
                data: encode_laser_scan(&scan, stamp),
            },
        ]
    })
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let start = Instant::now();
    match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["write", path, scans, beams] | ["write", path, scans, beams, "plain"] => {
            let chunks = if args.len() == 5 {
                Chunks::Plain
            } else {
                Chunks::Zstd
            };
            let scans: u64 = scans.parse().map_err(|_| "SCANS is a count")?;
            let beams: usize = beams.parse().map_err(|_| "BEAMS is a count")?;
            let p = Path::new(path);
            if path.ends_with(".db3") {
                write_db3(p, messages(scans, beams)).map_err(|e| e.to_string())?;
            } else {
                write_mcap(p, messages(scans, beams), chunks, 1 << 20)
                    .map_err(|e| e.to_string())?;
            }
        }
        ["read", path] => {
            let bag = open_bag(Path::new(path)).map_err(|e| e.to_string())?;
            let mut readings = 0usize;
            let s = convert_bag(
                &bag,
                &BagOptions::default(),
                &mut |r| {
                    readings += r.ranges.len();
                    Ok(())
                },
                &mut |_| {},
            )
            .map_err(|e| e.to_string())?;
            let bytes: u64 = bag
                .files
                .iter()
                .filter_map(|f| std::fs::metadata(f).ok())
                .map(|m| m.len())
                .sum();
            println!(
                "{}: {:.1} MB, {} messages, {} scans, {readings} readings",
                bag.label,
                bytes as f64 / 1e6,
                s.messages,
                s.written
            );
        }
        _ => {
            return Err(
                "usage: bag_stream write PATH(.mcap|.db3) SCANS BEAMS [plain] | read PATH"
                    .to_string(),
            )
        }
    }
    println!(
        "{:.2} s, peak memory {} MB",
        start.elapsed().as_secs_f64(),
        peak_kb().map_or("?".to_string(), |k| format!("{:.1}", k as f64 / 1024.0))
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bag_stream: {e}");
            ExitCode::FAILURE
        }
    }
}
