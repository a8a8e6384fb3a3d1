//! A baked learned model, fed its own samples, must look calibrated: the randomized
//! PIT of 20 000 readings drawn from `beam_at(z*)` is flat (chi2 below 36.12, the
//! 0.999 quantile with 14 degrees of freedom), on expected ranges from the Apartment.

use inloop_core::{calibrate, LearnedBeamModel, Rng};
use inloop_lab::world::{apartment, beam_angles};
use inloop_lab::BakedSensor;
use inloop_lab::{sample_readings, RangeSensor};

struct OwnSamples<'a>(&'a LearnedBeamModel);

impl RangeSensor for OwnSamples<'_> {
    fn sample(&self, z_star: f64, rng: &mut Rng) -> f64 {
        self.0.beam_at(z_star).sample(z_star, rng)
    }
}

#[test]
fn own_samples_give_a_flat_pit() {
    let grid = apartment();
    for (which, seed) in [(BakedSensor::Clinic, 31), (BakedSensor::RangeDependent, 32)] {
        let model = which.model();
        let mut rng = Rng::seed_from_u64(seed);
        let pairs = sample_readings(
            &grid,
            &OwnSamples(&model),
            1250,
            &beam_angles(16),
            8.0,
            0.3,
            &mut rng,
        );
        assert_eq!(pairs.len(), 20_000);
        let report = calibrate(&model, &pairs, &mut rng).unwrap();
        assert!(
            report.pit_chi2 < 36.12,
            "{which:?}: chi2 = {}",
            report.pit_chi2
        );
    }
}
