//! Exercise 4, "Predict, then temper", run natively: the Tempering Lab at kappa = 3, 0.5
//! and 1 (for reference), six kidnap cycles each, same seed, same robot, same scans.
//!
//!     cargo run --release -p inloop-core --example tempering [-- --seed N --cycles N]
//!
//! Prints, per kappa: kidnap recovery % (recovered = estimate error below the recovery
//! radius for `recovery_hold` consecutive steps within `recovery_window` steps of the
//! kidnap), tracking error between kidnaps (mean and median error over steps in the
//! Tracking phase, and the % of those steps spent more than the radius off),
//! observed against predicted ESS/M (F3: exp(-kappa^2 s^2)), the spread s, and the time
//! per step. The widget shows the same numbers for the same seed.

use std::time::Instant;

use inloop_lab::{LabPhase, TemperingLab, TemperingLabConfig};

const USAGE: &str = "usage: tempering [--seed N] [--cycles N (1 to 1000)]";

/// Parses `--seed N` and `--cycles N`; anything else, or a value that is not a whole
/// number in range, is an error with the usage line (never a silent default).
fn parse_args() -> Result<(u64, usize), String> {
    let (mut seed, mut cycles) = (25u64, 6usize);
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it
            .next()
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        match flag.as_str() {
            "--seed" => {
                seed = value
                    .parse()
                    .map_err(|_| format!("--seed takes a whole number, not '{value}'"))?
            }
            "--cycles" => {
                cycles = value
                    .parse()
                    .ok()
                    .filter(|n| (1..=1000).contains(n))
                    .ok_or_else(|| {
                        format!("--cycles takes a whole number from 1 to 1000, not '{value}'")
                    })?
            }
            other => return Err(format!("unknown argument '{other}'\n{USAGE}")),
        }
    }
    Ok((seed, cycles))
}

fn run() -> Result<(), String> {
    let (seed, cycles) = parse_args()?;
    let base = TemperingLabConfig::default();
    let steps = base.kidnap_every * cycles + base.recovery_window;

    println!("Tempering Lab, Exercise 4: seed {seed}, {cycles} kidnap cycles, {steps} steps");
    println!(
        "M = {} particles, {} beams, kidnap every {} steps, recovery: error < {} m for {} steps within {} steps",
        base.n_particles,
        base.n_beams,
        base.kidnap_every,
        base.recovery_radius,
        base.recovery_hold,
        base.recovery_window
    );
    println!();
    println!(
        "{:>6} {:>10} {:>9} {:>10} {:>9} {:>9} {:>6} | {:>9} {:>9} {:>7} | {:>9} {:>9} {:>7} | {:>9} {:>8}",
        "kappa",
        "recovered",
        "recover%",
        "rec.steps",
        "track.err",
        "median",
        "lost%",
        "ESS/M",
        "predicted",
        "s",
        "trk ESS/M",
        "trk pred",
        "trk s",
        "injected",
        "us/step"
    );
    for kappa in [3.0, 0.5, 1.0] {
        let config = TemperingLabConfig {
            kappa,
            ..base.clone()
        };
        let mut lab = TemperingLab::new(config, seed).map_err(|e| e.to_string())?;
        let start = Instant::now();
        let reports = lab.run(steps);
        let elapsed = start.elapsed();
        let s = lab.summary();
        println!(
            "{:>6.2} {:>6}/{:<3} {:>9.1} {:>10.1} {:>9.3} {:>9.3} {:>6.1} | {:>9.4} {:>9.4} {:>7.2} | {:>9.4} {:>9.4} {:>7.2} | {:>9} {:>8.1}",
            kappa,
            s.recoveries,
            s.cycles_decided,
            s.recovery_percent,
            s.mean_recovery_steps,
            s.tracking_error,
            s.tracking_median_error,
            100.0 * s.tracking_lost_fraction,
            s.mean_ess_fraction,
            s.mean_predicted_ess_fraction,
            s.mean_spread,
            s.tracking_ess_fraction,
            s.tracking_predicted_ess_fraction,
            s.tracking_spread,
            s.injected_total,
            elapsed.as_secs_f64() * 1e6 / steps as f64
        );
        // Per cycle: when (if ever) the filter recovered.
        let mut line = String::from("       cycles:");
        for r in reports.iter().filter(|r| r.kidnapped) {
            let after = &reports[r.step..];
            let outcome = after
                .iter()
                .take(lab.config().recovery_window)
                .find(|x| x.phase == LabPhase::Tracking)
                .map(|x| format!(" step {}: +{}", r.step, x.step - r.step))
                .unwrap_or_else(|| format!(" step {}: lost", r.step));
            line.push_str(&outcome);
        }
        println!("{line}");
    }
    println!();
    // Exercise 3: the largest spread kappa = 1 tolerates with 5% of M still effective.
    let s_max = (-(0.05f64).ln()).sqrt();
    println!("Exercise 3: ESS/M >= 5% at kappa = 1 needs s <= sqrt(ln 20) = {s_max:.3} nats");
    Ok(())
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("tempering: {message}");
            std::process::ExitCode::FAILURE
        }
    }
}
