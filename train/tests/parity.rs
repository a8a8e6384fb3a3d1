//! Parity: candle's BeamNet (the trainer) and core's (the browser) are one function.
//!
//! On the exported (baked) weights, the five raw outputs and the per-reading NLL
//! must agree to 1e-12 on 1000 expected ranges, and candle's mean NLL must equal
//! core's `calibrate(..).mean_nll`.

use candle_core::Device;
use inloop_core::{calibrate, ObservationModel, Rng};
use inloop_lab::BakedSensor;
use inloop_train::loss::{nll_per_reading, Batch};
use inloop_train::net::{column, CandleBeamNet};

const TOL: f64 = 1e-12;

/// 1000 expected ranges: a regular grid over (0, max_range] with both ends hit.
fn z_star_values(max_range: f64) -> Vec<f64> {
    (1..=1000).map(|k| max_range * k as f64 / 1000.0).collect()
}

#[test]
fn forward_pass_agrees_on_1000_ranges() {
    let device = Device::Cpu;
    for which in BakedSensor::ALL {
        let model = which.model();
        let meta = which.metadata();
        let candle =
            CandleBeamNet::from_flat(meta.hidden, which.params(), meta.max_range, &device).unwrap();
        let z_star = z_star_values(meta.max_range);
        let out = candle
            .forward(&column(&z_star, &device).unwrap())
            .unwrap()
            .to_vec2::<f64>()
            .unwrap();
        let mut worst = 0.0_f64;
        for (zs, row) in z_star.iter().zip(&out) {
            let core_out = model.net().forward(*zs);
            for (c, k) in row.iter().zip(core_out) {
                worst = worst.max((c - k).abs());
            }
        }
        assert!(
            worst < TOL,
            "{which:?}: largest output difference {worst:e}"
        );
    }
}

#[test]
fn per_reading_nll_agrees_and_so_does_the_mean() {
    let device = Device::Cpu;
    for which in BakedSensor::ALL {
        let model = which.model();
        let meta = which.metadata();
        let candle =
            CandleBeamNet::from_flat(meta.hidden, which.params(), meta.max_range, &device).unwrap();
        let mut rng = Rng::seed_from_u64(77);
        let mut pairs = Vec::new();
        for zs in z_star_values(meta.max_range) {
            // A reading from the model itself, plus the edge cases of the measure:
            // exactly max_range (the atom), 0, just short of z*, beyond z*.
            pairs.push((zs, model.beam_at(zs).sample(zs, &mut rng)));
        }
        for zs in [0.5, 3.0, 7.9, 8.0] {
            for z in [meta.max_range, 0.0, zs * 0.999, zs + 0.3, zs, 1e-9] {
                pairs.push((zs, z.min(meta.max_range)));
            }
        }
        let batch = Batch::new(&pairs, meta.lambda_short, meta.max_range, &device).unwrap();
        let nll = nll_per_reading(&candle, &batch)
            .unwrap()
            .to_vec1::<f64>()
            .unwrap();
        let mut worst = 0.0_f64;
        for (&(zs, z), c) in pairs.iter().zip(&nll) {
            let k = -model.beam_log_density(z, zs);
            worst = worst.max((c - k).abs());
        }
        assert!(
            worst < TOL,
            "{which:?}: largest per-reading NLL difference {worst:e}"
        );
        let candle_mean = nll.iter().sum::<f64>() / nll.len() as f64;
        let report = calibrate(&model, &pairs, &mut rng).unwrap();
        assert!(
            (candle_mean - report.mean_nll).abs() < TOL,
            "{candle_mean} vs {}",
            report.mean_nll
        );
        // The sampled readings include dropouts, so the atom's branch was exercised.
        assert!(pairs.iter().filter(|p| p.1 == meta.max_range).count() > 4);
    }
}
