//! A Gaussian forecast: the model a Kalman filter's innovations are graded as (F4, Step 3),
//! and the closed-form test bed for `fit_temperature` (F3).

use crate::error::{check_finite, check_range, Result};
use crate::model::{ObservationModel, ScaleFamily, LOG_DENSITY_FLOOR};

/// `ln(2 pi) / 2`, the Gaussian log normalizer.
const HALF_LN_2PI: f64 = 0.918_938_533_204_672_8;

/// A Gaussian forecast N(z; z_star, sigma^2): grades a Kalman filter's innovations and is the
/// test bed for fit_temperature (F3; F4 Step 3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussianModel {
    /// Forecast standard deviation: positive and finite, as [`GaussianModel::new`] checks
    /// and [`ScaleFamily::scaled`] keeps.
    sigma: f64,
}

impl GaussianModel {
    /// A Gaussian forecast with standard deviation `sigma`, which must be positive and finite.
    pub fn new(sigma: f64) -> Result<GaussianModel> {
        check_finite("sigma", sigma)?;
        check_range("sigma", sigma, f64::MIN_POSITIVE, f64::MAX)?;
        Ok(GaussianModel { sigma })
    }

    /// The forecast standard deviation.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
}

impl ObservationModel for GaussianModel {
    /// `-(z - z*)^2 / (2 sigma^2) - ln sigma - ln(2 pi)/2`, floored at `LOG_DENSITY_FLOOR`.
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64 {
        let sigma = self.sigma;
        let x = (z - z_star) / sigma;
        let log_density = -0.5 * x * x - crate::vmath::log(sigma) - HALF_LN_2PI;
        if log_density > LOG_DENSITY_FLOOR {
            log_density
        } else {
            LOG_DENSITY_FLOOR
        }
    }

    /// Phi((z - z*) / sigma), via erfc so both tails keep their relative precision.
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64 {
        let x = (z - z_star) / self.sigma;
        0.5 * libm::erfc(-x * core::f64::consts::FRAC_1_SQRT_2)
    }
}

impl ScaleFamily for GaussianModel {
    /// `sigma * s` (F3: tempering a Gaussian by kappa is scaling its width by 1/sqrt(kappa)),
    /// kept positive and finite: the product is clamped into `[f64::MIN_POSITIVE, f64::MAX]`
    /// and a NaN `s` leaves the width as it is.
    fn scaled(&self, s: f64) -> GaussianModel {
        let sigma = self.sigma * s;
        GaussianModel {
            sigma: if sigma.is_nan() {
                self.sigma
            } else {
                sigma.clamp(f64::MIN_POSITIVE, f64::MAX)
            },
        }
    }
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::calib::calibrate;
    use crate::model::DENSITY_FLOOR;
    use crate::rng::Rng;

    #[test]
    fn half_ln_2pi_is_its_definition() {
        assert!((HALF_LN_2PI - 0.5 * crate::vmath::log(2.0 * core::f64::consts::PI)).abs() < 2e-16);
        assert_eq!(LOG_DENSITY_FLOOR, crate::vmath::log(DENSITY_FLOOR));
    }

    #[test]
    fn gaussian_model_by_hand() {
        let g = GaussianModel::new(2.0).unwrap();
        // z - z* = 1, sigma = 2: -log p = ln(2 pi)/2 + ln 2 + 1/8.
        let by_hand =
            0.5 * crate::vmath::log(2.0 * core::f64::consts::PI) + crate::vmath::log(2.0) + 0.125;
        assert!((g.beam_log_density(4.0, 3.0) + by_hand).abs() < 1e-14);
        assert_eq!(g.beam_cdf(3.0, 3.0), 0.5);
        // Phi(1) = 0.841344746068543.
        assert!((g.beam_cdf(5.0, 3.0) - 0.841_344_746_068_543).abs() < 1e-14);
        assert_eq!(g.beam_atom(5.0, 3.0), 0.0);
        assert_eq!(g.beam_log_density(1e6, 0.0), LOG_DENSITY_FLOOR);
        let r = calibrate(&g, &[(3.0, 4.0), (3.0, 2.0)], &mut Rng::seed_from_u64(6)).unwrap();
        assert!((r.mean_nll - by_hand).abs() < 1e-14);
        assert_eq!(g.scaled(0.5).sigma(), 1.0);
        // Scaling keeps the width a positive, finite number.
        assert_eq!(g.scaled(0.0).sigma(), f64::MIN_POSITIVE);
        assert_eq!(g.scaled(f64::INFINITY).sigma(), f64::MAX);
        assert_eq!(g.scaled(f64::NAN).sigma(), 2.0);
        // The default scan likelihood is the sum over beams.
        let s = g.scan_log_likelihood(&[4.0, 2.0], &[3.0, 3.0]);
        assert!((s + 2.0 * by_hand).abs() < 1e-13);
    }
}
