//! nav2's beam model (`beam_model.cpp`), per reading, and the proper density it becomes
//! once normalized along the beam.
//!
//! nav2's value for a reading `z` with expected range `z*` (from
//! [`map_calc_range`](super::range::map_calc_range)) and maximum range `R` is
//! `z_hit exp(−(z − z*)² / 2σ²)`, plus `z_short λ exp(−λ z)` when `z < z*`, plus `z_max`
//! when `z == R`, plus `z_rand / R` when `z < R`. Neither the Gaussian nor the exponential
//! is normalized, so the four weights are not the mixture's shares and the total mass
//! depends on `z*`. A PIT needs a proper density, so [`Nav2Beam::score`] divides by the
//! exact mass over `z ≥ 0`:
//!
//! `N(z*) = z_hit σ √(2π) Φ(z*/σ) + z_short (1 − e^{−λ z*}) + z_rand + z_max`,
//!
//! the hit Gaussian over `[0, ∞)` (nav2 puts no bound on it), the short term below `z*`,
//! the uniform over `[0, R)`, and `z_max` as a point mass at `R`. A reading at `R` is
//! scored by that mass, `z_max / N` (the other terms' values at one point carry no
//! probability); any other reading by `pz / N`.

use inloop_core::BeamParams;

/// Φ(x), the standard normal CDF, through erfc (both tails keep their precision).
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x * core::f64::consts::FRAC_1_SQRT_2)
}

/// nav2's beam model: core's six [`BeamParams`], unnormalized as nav2 reads them and
/// scored by nav2's expression, not by Chapter 10's densities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nav2Beam {
    /// `z_hit`, `z_short`, `z_max`, `z_rand`, `sigma_hit` (m), `lambda_short` (1/m).
    pub params: BeamParams,
}

/// One reading's score under a normalized nav2 model: the log density (or log mass, for
/// an atom), the CDF at the reading, and the atom's mass there (0 off the atom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nav2Score {
    /// log of the normalized density at the reading (of the mass, at an atom).
    pub log_density: f64,
    /// `F(z)`, including an atom at `z`.
    pub cdf: f64,
    /// The atom's mass at `z`.
    pub atom: f64,
}

const SQRT_2PI: f64 = 2.506_628_274_631_000_5;

impl Nav2Beam {
    /// nav2's `pz` for reading `z`, expected range `map_range`, maximum range `range_max`,
    /// term by term in nav2's order.
    pub fn pz(&self, z: f64, map_range: f64, range_max: f64) -> f64 {
        let mut pz = 0.0;
        let d = z - map_range;
        pz += self.params.z_hit
            * libm::exp(-(d * d) / (2.0 * self.params.sigma_hit * self.params.sigma_hit));
        if d < 0.0 {
            pz += self.params.z_short
                * self.params.lambda_short
                * libm::exp(-self.params.lambda_short * z);
        }
        if z == range_max {
            pz += self.params.z_max * 1.0;
        }
        if z < range_max {
            pz += self.params.z_rand * 1.0 / range_max;
        }
        pz
    }

    /// The hit Gaussian's mass on `[0, z]`, unnormalized (`z_hit` times it).
    fn hit_mass(&self, z: f64, z_star: f64) -> f64 {
        let s = self.params.sigma_hit;
        let upper = if z.is_infinite() {
            1.0
        } else {
            normal_cdf((z - z_star) / s)
        };
        self.params.z_hit * s * SQRT_2PI * (upper - normal_cdf(-z_star / s))
    }

    /// The short term's mass on `[0, z]`.
    fn short_mass(&self, z: f64, z_star: f64) -> f64 {
        let top = z.min(z_star).max(0.0);
        self.params.z_short * -libm::expm1(-self.params.lambda_short * top)
    }

    /// `N(z*)`: the model's total mass over `z ≥ 0`.
    pub fn mass(&self, z_star: f64) -> f64 {
        self.hit_mass(f64::INFINITY, z_star)
            + self.short_mass(f64::INFINITY, z_star)
            + self.params.z_rand
            + self.params.z_max
    }

    /// The normalized model's score of reading `z` (`z ≥ 0`).
    pub fn score(&self, z: f64, z_star: f64, range_max: f64) -> Nav2Score {
        let n = self.mass(z_star);
        let rand = self.params.z_rand * (z.min(range_max) / range_max);
        let below = self.hit_mass(z, z_star) + self.short_mass(z, z_star) + rand;
        if z == range_max {
            let atom = self.params.z_max / n;
            Nav2Score {
                log_density: libm::log(atom),
                cdf: (below + self.params.z_max) / n,
                atom,
            }
        } else {
            let with_max = if z > range_max {
                self.params.z_max
            } else {
                0.0
            };
            Nav2Score {
                log_density: libm::log(self.pz(z, z_star, range_max) / n),
                cdf: (below + with_max) / n,
                atom: 0.0,
            }
        }
    }

    /// The same model with `sigma_hit` scaled by `s` (a temperature of nav2's expression
    /// tempers only the hit term's width; the other terms keep their shapes).
    pub fn scaled(&self, s: f64) -> Nav2Beam {
        Nav2Beam {
            params: BeamParams {
                sigma_hit: self.params.sigma_hit * s,
                ..self.params
            },
        }
    }
}
