//! Retraining with the committed configuration reproduces the committed models:
//! the test NLL (before and after the temperature) within 1e-9, and the temperature.
//! This reruns the whole of learn_observation_model for both sensors (tens of
//! seconds in release).

use inloop_core::checksum;
use inloop_lab::BakedSensor;
use inloop_train::data::SensorChoice;
use inloop_train::learn::{learn_observation_model, LearnConfig};

#[test]
fn retraining_reproduces_the_committed_models() {
    std::env::set_var("RAYON_NUM_THREADS", "1");
    for (which, baked) in [
        (SensorChoice::Clinic, BakedSensor::Clinic),
        (SensorChoice::RangeDependent, BakedSensor::RangeDependent),
    ] {
        let meta = baked.metadata();
        let learned = learn_observation_model(which, &LearnConfig::committed(which), 0).unwrap();
        let same_bits = checksum(&learned.params) == meta.checksum;
        eprintln!(
            "{}: retrained in {:.1} s; test NLL {:.15} (committed {:.15}); identical weights: {same_bits}",
            which.name(),
            learned.seconds,
            learned.test_before.mean_nll,
            meta.test_nll
        );
        assert!((learned.test_before.mean_nll - meta.test_nll).abs() < 1e-9);
        assert!((learned.test_after.mean_nll - meta.test_nll_tempered).abs() < 1e-9);
        assert!((learned.temperature.scale - meta.temperature).abs() < 1e-6);
        assert_eq!(learned.model.lambda_short(), meta.lambda_short);
        // The parity of the two NLL implementations, on the whole test split.
        assert!((learned.candle_test_nll - learned.test_before.mean_nll).abs() < 1e-12);
    }
}
