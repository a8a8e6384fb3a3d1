//! The measurements the claims register needs beyond the table: each answers one sentence
//! of the chapter on the same scene and the same PIT draws as the table's rows.

use alloc::vec::Vec;

use super::scene::ClinicScene;
use inloop_core::error::Result;
use inloop_core::{
    calibrate, chi2_against_flat, chi2_survival_even, fit_temperature, pit_histogram,
    randomized_pit, BeamModel, BeamParams, CalibrationReport, ObservationModel, Rng, ScaleFamily,
    TemperatureFit, TemperatureObjective, N_BINS,
};

/// Level of every chi-square test the register runs on a PIT histogram (chosen before any
/// result): a flat histogram is rejected when its p-value is below it.
pub const DETECTION_LEVEL: f64 = 0.05;

/// Share of disjoint blocks that must reject for a block size to "detect" a model
/// (line 27's "detect from a hundred readings"; chosen before any result).
pub const DETECTION_SHARE: f64 = 0.95;

/// Block sizes tried for line 27's detection, smallest first.
pub const DETECTION_BLOCKS: [usize; 12] = [10, 20, 30, 50, 75, 100, 150, 200, 300, 400, 600, 1200];

/// What the register measures on one clinic scene, beyond the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Probes {
    /// Exercise 5: the width minimizing the held-out ECE (a scale of the hand-tuned width,
    /// fitted like the table's width-only row, which minimizes the held-out NLL).
    pub best_ece_width: TemperatureFit,
    /// Line 27: for each block size of [`DETECTION_BLOCKS`], the share of disjoint blocks of
    /// the hand-tuned model's held-out PITs whose chi-square rejects a flat histogram.
    pub hand_detection: Vec<(usize, f64)>,
    /// Line 110: the true sensor graded by the plain PIT `v = F(z)`, dropouts not spread.
    pub true_plain_pit: CalibrationReport,
    /// Line 110: the share of held-out readings whose plain PIT is exactly 1.
    pub true_plain_pit_at_one: f64,
    /// Line 200: the share of particle pairs, within each cloud, whose order by likelihood
    /// under the hand-tuned model is reversed by its ECE temperature.
    pub temperature_reorders: f64,
    /// Line 97: the hand-tuned model's held-out NLL in centimetres minus in metres.
    pub unit_shift: f64,
    /// Line 27, central-interval reading: the largest excess of the hand-tuned model's
    /// central-interval coverage over its nominal level, at the levels b/15, b = 1..14.
    pub hand_central_excess: f64,
    /// Line 186: the spread s of the per-particle scan log-likelihoods (the mean over the
    /// clouds of their standard deviation) under the hand-tuned model and the true sensor.
    pub log_likelihood_spread: (f64, f64),
}

/// A model graded without its atom: `beam_atom` is 0, so the PIT is the plain `F(z)`.
struct PlainPit<'a, M: ?Sized>(&'a M);

impl<M: ObservationModel + ?Sized> ObservationModel for PlainPit<'_, M> {
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        self.0.beam_log_density(z, z_star)
    }
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        self.0.beam_cdf(z, z_star)
    }
}

impl Probes {
    /// The probes on `scene`, for the hand-tuned model and its ECE temperature `ece_scale`.
    pub fn measure(scene: &ClinicScene, ece_scale: f64) -> Result<Probes> {
        let config = &scene.config;
        let hand = config.hand_tuned;
        let best_ece_width = fit_temperature(
            &hand,
            &scene.evaluation,
            TemperatureObjective::Ece,
            scene.pit_seed,
        )?;
        Ok(Probes {
            best_ece_width,
            hand_detection: detection(scene, &hand),
            true_plain_pit: calibrate(
                &PlainPit(&config.true_sensor),
                &scene.evaluation,
                &mut Rng::seed_from_u64(scene.pit_seed),
            )?,
            true_plain_pit_at_one: scene
                .evaluation
                .iter()
                .filter(|&&(z_star, z)| config.true_sensor.beam_cdf(z, z_star) == 1.0)
                .count() as f64
                / scene.evaluation.len() as f64,
            temperature_reorders: reorders(scene, &hand, &hand.scaled(ece_scale)),
            unit_shift: unit_shift(scene, &hand)?,
            hand_central_excess: central_excess(scene, &hand)?,
            log_likelihood_spread: (
                log_likelihood_spread(scene, &hand),
                log_likelihood_spread(scene, &config.true_sensor),
            ),
        })
    }

    /// The smallest block size of [`DETECTION_BLOCKS`] at which at least
    /// [`DETECTION_SHARE`] of the blocks reject a flat PIT histogram (NaN if none does).
    pub fn detectable_from(&self) -> f64 {
        self.hand_detection
            .iter()
            .find(|&&(_, share)| share >= DETECTION_SHARE)
            .map_or(f64::NAN, |&(n, _)| n as f64)
    }
}

/// Line 27's test, block by block, on the PITs the table's rows draw.
fn detection(scene: &ClinicScene, model: &BeamModel) -> Vec<(usize, f64)> {
    let mut rng = Rng::seed_from_u64(scene.pit_seed);
    let pits: Vec<f64> = scene
        .evaluation
        .iter()
        .map(|&(z_star, z)| randomized_pit(model, z, z_star, &mut rng))
        .collect();
    DETECTION_BLOCKS
        .iter()
        .filter(|&&n| n <= pits.len())
        .map(|&n| {
            let blocks: Vec<&[f64]> = pits.chunks_exact(n).collect();
            let rejected = blocks
                .iter()
                .filter(|block| {
                    let chi2 = chi2_against_flat(&pit_histogram(block));
                    chi2_survival_even(chi2, N_BINS - 1) < DETECTION_LEVEL
                })
                .count();
            (n, rejected as f64 / blocks.len() as f64)
        })
        .collect()
}

/// Line 200's test: pairs of particles of one cloud whose likelihood order differs between
/// `a` and `b` (ties in either count as no order), as a share of all pairs.
fn reorders(scene: &ClinicScene, a: &BeamModel, b: &BeamModel) -> f64 {
    let (mut flipped, mut pairs) = (0usize, 0usize);
    for cloud in &scene.clouds {
        let la = cloud.scene.log_likelihoods(a, &cloud.scan);
        let lb = cloud.scene.log_likelihoods(b, &cloud.scan);
        for i in 0..la.len() {
            for j in i + 1..la.len() {
                pairs += 1;
                let (da, db) = (la[i] - la[j], lb[i] - lb[j]);
                if da * db < 0.0 {
                    flipped += 1;
                }
            }
        }
    }
    flipped as f64 / pairs.max(1) as f64
}

/// The largest excess of central-interval coverage over nominal at the levels b/B.
fn central_excess(scene: &ClinicScene, model: &BeamModel) -> Result<f64> {
    let mut worst = f64::NEG_INFINITY;
    for b in 1..N_BINS {
        let level = b as f64 / N_BINS as f64;
        worst = worst.max(scene.central_coverage(model, level)? - level);
    }
    Ok(worst)
}

/// The mean over the clouds of the standard deviation of the particles' scan
/// log-likelihoods under `model` (F3's s).
fn log_likelihood_spread<M: ObservationModel>(scene: &ClinicScene, model: &M) -> f64 {
    let mut total = 0.0;
    for cloud in &scene.clouds {
        let l = cloud.scene.log_likelihoods(model, &cloud.scan);
        let n = l.len() as f64;
        let mean = l.iter().sum::<f64>() / n;
        let var = l.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0).max(1.0);
        total += libm::sqrt(var);
    }
    total / scene.clouds.len().max(1) as f64
}

/// Line 97's test: the same model and readings in centimetres (every length times 100,
/// the short rate divided by 100), NLL minus the NLL in metres.
fn unit_shift(scene: &ClinicScene, m: &BeamModel) -> Result<f64> {
    let cm = BeamModel::new(
        BeamParams {
            sigma_hit: 100.0 * m.sigma_hit(),
            lambda_short: m.lambda_short() / 100.0,
            ..m.params()
        },
        100.0 * m.max_range(),
    )?;
    let in_cm: Vec<(f64, f64)> = scene
        .evaluation
        .iter()
        .map(|&(z_star, z)| (100.0 * z_star, 100.0 * z))
        .collect();
    let nll = |model: &BeamModel, eval: &[(f64, f64)]| -> Result<f64> {
        Ok(calibrate(model, eval, &mut Rng::seed_from_u64(scene.pit_seed))?.mean_nll)
    };
    Ok(nll(&cm, &in_cm)? - nll(m, &scene.evaluation)?)
}
