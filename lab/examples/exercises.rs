//! `cargo run --release --example exercises [-- N ...] [--svg DIR]`: the chapter's seven
//! exercises, each answered by measurement (never by the chapter's prose): the numbers the
//! exercise asks for and, with `--svg DIR`, a figure per exercise.
//!
//! With no exercise number every exercise runs. The computations are the lab's
//! (`inloop_lab::register::exercises`, the clinic's scene for 5 and 6), the same the claims
//! register judges.

use std::process::ExitCode;

use inloop_core::{BeamModel, ObservationModel};
use inloop_lab::register::exercises::{
    exercise_1, exercise_2, exercise_3, exercise_4, exercise_7, mode_score, Exercise2, Exercise7,
};
use inloop_lab::{run_clinic_on, ClinicConfig, ClinicScene};

const USAGE: &str = "usage: exercises [1-7 ...] [--svg DIR]";

fn parse() -> Result<(Vec<u32>, Option<String>), String> {
    let (mut which, mut svg) = (Vec::new(), None);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--svg" => {
                svg = Some(
                    args.next()
                        .ok_or(format!("--svg needs a directory\n{USAGE}"))?,
                )
            }
            "-h" | "--help" => return Err(USAGE.to_string()),
            n => match n.parse::<u32>() {
                Ok(k) if (1..=7).contains(&k) => which.push(k),
                _ => return Err(format!("unknown argument '{n}'\n{USAGE}")),
            },
        }
    }
    if which.is_empty() {
        which = (1..=7).collect();
    }
    Ok((which, svg))
}

fn run() -> Result<(), String> {
    let (which, svg) = parse()?;
    let e = |e: inloop_core::Error| e.to_string();
    let scene = ClinicScene::build(&ClinicConfig::book()).map_err(e)?;
    if let Some(dir) = &svg {
        std::fs::create_dir_all(dir).map_err(|err| format!("cannot create {dir}: {err}"))?;
    }
    for k in which {
        println!("\n== Exercise {k}");
        match k {
            1 => {
                let r = exercise_1(&scene).map_err(e)?;
                println!(
                    "  width that minimizes the log score on the clinic's 4000 training readings: {:.4} m",
                    r.log_score_width
                );
                println!(
                    "  width that minimizes the mode score S(q, z) = -q(mode of q):              {:.4} m (the search's floor is 0.001 m)",
                    r.mode_score_width
                );
                println!(
                    "  E_p[S(q)] - E_p[S(p)] with p the true sensor, q the same at half the width: {:.4} (< 0: the lie scores better)",
                    r.gain_from_lying
                );
                if let Some(dir) = &svg {
                    figure_1(dir, &scene)?;
                }
            }
            2 => {
                let r = exercise_2().map_err(e)?;
                println!("  two-step log, a = 1, b = 0, z = (0.7, 1.9), theta = (-1.5, 0.4)");
                println!("  d L / d log q by hand:            {:.15}", r.by_hand);
                println!("  DiffKf1d::loss_and_grad:          {:.15}", r.engine);
                println!("  central differences (h = 1e-5):   {:.15}", r.central);
                println!(
                    "  (dL/dr - dL/dq) / |dL/dq|: one step {:.3e}, two steps {:.6}",
                    r.one_step_raw_difference, r.two_step_raw_difference
                );
                println!(
                    "  one step, (dL/d log r) / (dL/d log q) = {:.6} = r / q: equal in log only where r = q",
                    r.one_step_log_ratio
                );
                println!("  a 12-step seeded log from a known state:  T   dL/dr        dL/dq");
                for &(t, d_r, d_q) in &r.by_steps {
                    println!("                                          {t:>2}   {d_r:>+.6}   {d_q:>+.6}");
                }
                if let Some(dir) = &svg {
                    figure_2(dir, &r)?;
                }
            }
            3 => {
                let r = exercise_3().map_err(e)?;
                println!(
                    "  largest spread at kappa = 1 leaving 5% of M = 1000 effective: sqrt(ln 20) = {:.4} nats",
                    r.tolerable_spread
                );
                println!(
                    "  the Tempering Lab's 16-beam scans, first 300 steps: mean spread {:.3} nats, mean observed ESS/M {:.3}",
                    r.lab_spread, r.lab_ess_fraction
                );
            }
            4 => {
                let r = exercise_4().map_err(e)?;
                println!("  six kidnap cycles, seed 25:  beams  kappa  recovered  tracking median (m)  mean ESS  injected/step");
                for run in r.runs {
                    println!(
                        "                               {:>5}  {:>5.2}  {:>9.3}  {:>19.4}  {:>8.2}  {:>13.1}",
                        run.beams,
                        run.kappa,
                        run.recovered,
                        run.tracking_median_error,
                        run.ess_particles,
                        run.injected_per_step
                    );
                }
            }
            5 => {
                let r = run_clinic_on(&scene).map_err(e)?;
                let hand = scene.config.hand_tuned;
                for (name, scale) in [
                    ("NLL-optimal", r.best_width.scale),
                    ("ECE-optimal", r.probes.best_ece_width.scale),
                ] {
                    let sigma = hand.sigma_hit() * scale;
                    let model = hand.with_sigma_hit(sigma).map_err(e)?;
                    let eval = scene.evaluate(&model, sigma).map_err(e)?;
                    println!(
                        "  {name} width {:.4} m: held-out NLL {:.4}, ECE {:.4}, PIT histogram ends {} / {}, ESS {:.2}%, posterior error {:.4} m",
                        sigma,
                        eval.report.mean_nll,
                        eval.report.ece,
                        eval.report.pit_histogram[0],
                        eval.report.pit_histogram[14],
                        eval.ess_percent,
                        eval.posterior_error
                    );
                }
                if let Some(dir) = &svg {
                    figure_5(dir, &scene)?;
                }
            }
            6 => {
                let r = run_clinic_on(&scene).map_err(e)?;
                let lf = &r.likelihood_field;
                println!(
                    "  the likelihood field on the 1200 held-out beams: ECE {:.4}, PIT chi2 {:.1} (p = {:.2e}); histogram {:?}",
                    lf.report.ece,
                    lf.report.pit_chi2,
                    lf.report.pit_p_value(),
                    lf.report.pit_histogram
                );
                println!("  bins above the flat count by 3 sd: {:?}", lf.bulges);
            }
            7 => {
                let r = exercise_7().map_err(e)?;
                println!(
                    "  3-step hallway MCL, 100 particles, state NLL of the estimate, true sensor sd 0.3 m"
                );
                println!("  lambda  |grad| (median)  through resampling  learned sigma (mean, variance over runs)");
                for row in &r.sweep {
                    println!(
                        "  {:>6.2}  {:>15.4}  {:>18.4}  {:>8.4}  {:.2e}",
                        row.lambda,
                        row.gradient,
                        row.gradient_through_resampling,
                        row.learned_mean,
                        row.learned_variance
                    );
                }
                println!(
                    "  fit_temperature on the same sensor's readings: {:.4} m",
                    r.temperature_width
                );
                if let Some(dir) = &svg {
                    figure_7(dir, &r)?;
                }
            }
            _ => {}
        }
    }
    Ok(())
}

#[cfg(not(target_arch = "wasm32"))]
fn plot_curves(
    path: &str,
    title: &str,
    x_desc: &str,
    curves: &[(&str, Vec<(f64, f64)>)],
    marks: &[(&str, f64)],
) -> Result<(), String> {
    use plotters::prelude::*;
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = SVGBackend::new(path, (640, 360)).into_drawing_area();
        root.fill(&WHITE)?;
        let xs = curves.iter().flat_map(|c| c.1.iter().map(|p| p.0));
        let ys = curves.iter().flat_map(|c| c.1.iter().map(|p| p.1));
        let (x0, x1) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
        let (y0, y1) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
        let pad = 0.05 * (y1 - y0).max(1e-9);
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(32)
            .y_label_area_size(48)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
        chart.configure_mesh().x_desc(x_desc).draw()?;
        for (k, (name, points)) in curves.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(
                    points.iter().copied(),
                    color.stroke_width(2),
                ))?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color));
        }
        for (name, x) in marks {
            chart
                .draw_series(LineSeries::new([(*x, y0), (*x, y1)], BLACK.mix(0.5)))?
                .label(*name)
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], BLACK.mix(0.5)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()?;
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("writing {path}: {e}"))?;
    println!("  wrote {path}");
    Ok(())
}

#[cfg(target_arch = "wasm32")]
fn plot_curves(
    _: &str,
    _: &str,
    _: &str,
    _: &[(&str, Vec<(f64, f64)>)],
    _: &[(&str, f64)],
) -> Result<(), String> {
    Err("--svg is only available natively".into())
}

/// Exercise 1's figure: both scores of the hand-tuned family against its width.
fn figure_1(dir: &str, scene: &ClinicScene) -> Result<(), String> {
    let hand = scene.config.hand_tuned;
    let widths: Vec<f64> = (0..=60)
        .map(|i| 0.005 * libm::pow(60.0, i as f64 / 60.0))
        .collect();
    let model = |s: f64| hand.with_sigma_hit(s).map_err(|e| e.to_string());
    let mut log_score = Vec::new();
    let mut mode = Vec::new();
    for &s in &widths {
        let m: BeamModel = model(s)?;
        let nll = -scene
            .train
            .iter()
            .map(|&(zs, z)| m.beam_log_density(z, zs))
            .sum::<f64>()
            / scene.train.len() as f64;
        log_score.push((s, nll));
        mode.push((s, mode_score(&m, &scene.train).max(-50.0)));
    }
    plot_curves(
        &format!("{dir}/exercise1.svg"),
        "Exercise 1: the log score against the mode score",
        "sigma_hit (m)",
        &[
            ("mean NLL (log score)", log_score),
            ("mode score (floored at -50)", mode),
        ],
        &[],
    )
}

/// Exercise 2's figure: dL/dr and dL/dq against the number of steps, equal only at T = 1.
fn figure_2(dir: &str, r: &Exercise2) -> Result<(), String> {
    let curve = |pick: fn(&(usize, f64, f64)) -> f64| -> Vec<(f64, f64)> {
        r.by_steps.iter().map(|p| (p.0 as f64, pick(p))).collect()
    };
    plot_curves(
        &format!("{dir}/exercise2.svg"),
        "Exercise 2: the evidence gradient in r and in q",
        "steps T",
        &[("dL/dr", curve(|p| p.1)), ("dL/dq", curve(|p| p.2))],
        &[],
    )
}

/// Exercise 5's figure: held-out NLL and 10 x ECE against the width, both optima marked.
fn figure_5(dir: &str, scene: &ClinicScene) -> Result<(), String> {
    let r = run_clinic_on(scene).map_err(|e| e.to_string())?;
    let sweep = scene
        .sweep(
            &(4..=30)
                .map(|cm| cm as f64 / 200.0 + 0.04)
                .collect::<Vec<_>>(),
        )
        .map_err(|e| e.to_string())?;
    let hand = scene.config.hand_tuned.sigma_hit();
    plot_curves(
        &format!("{dir}/exercise5.svg"),
        "Exercise 5: the NLL and the ECE optima",
        "sigma_hit (m)",
        &[
            (
                "held-out NLL",
                sweep.iter().map(|p| (p.sigma_hit, p.mean_nll)).collect(),
            ),
            (
                "10 x ECE",
                sweep.iter().map(|p| (p.sigma_hit, 10.0 * p.ece)).collect(),
            ),
        ],
        &[
            ("NLL optimum", hand * r.best_width.scale),
            ("ECE optimum", hand * r.probes.best_ece_width.scale),
        ],
    )
}

/// Exercise 7's figure: the gradient through the resampler and the learned width by lambda.
fn figure_7(dir: &str, r: &Exercise7) -> Result<(), String> {
    plot_curves(
        &format!("{dir}/exercise7.svg"),
        "Exercise 7: what soft resampling lets through",
        "lambda",
        &[
            (
                "median |gradient| through resampling",
                r.sweep
                    .iter()
                    .map(|s| (s.lambda, s.gradient_through_resampling))
                    .collect(),
            ),
            (
                "learned sigma (m)",
                r.sweep.iter().map(|s| (s.lambda, s.learned_mean)).collect(),
            ),
            (
                "sd of learned sigma (m)",
                r.sweep
                    .iter()
                    .map(|s| (s.lambda, libm::sqrt(s.learned_variance)))
                    .collect(),
            ),
        ],
        &[],
    )
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("exercises: {e}");
            ExitCode::from(2)
        }
    }
}
