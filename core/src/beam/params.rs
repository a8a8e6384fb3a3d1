//! The six numbers of Chapter 10's beam mixture, named as the chapter names them: the
//! one type they travel in (a typed model, an AMCL file, EM's steps, a net's output).

/// The beam mixture's parameters without the sensor's maximum range, which comes from
/// the sensor or the readings, not from the model a user states.
///
/// A plain value: any six numbers. [`crate::BeamModel::new`] is the one place they are
/// checked (and the weights normalized); [`crate::BeamModel::params`] reads them back.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamParams {
    /// `z_hit`: weight of the hit (measurement-noise) Gaussian.
    pub z_hit: f64,
    /// `z_short`: weight of the short (unexpected-obstacle) exponential.
    pub z_short: f64,
    /// `z_max`: weight of the max-range atom (dropouts).
    pub z_max: f64,
    /// `z_rand`: weight of the uniform floor.
    pub z_rand: f64,
    /// `sigma_hit`: standard deviation of the hit Gaussian, metres.
    pub sigma_hit: f64,
    /// `lambda_short`: rate of the short exponential, 1 / metres.
    pub lambda_short: f64,
}

impl BeamParams {
    /// The four weights in the chapter's order: hit, short, max, rand.
    pub const fn weights(&self) -> [f64; 4] {
        [self.z_hit, self.z_short, self.z_max, self.z_rand]
    }

    /// `z_hit + z_short + z_max + z_rand`, summed in that order.
    pub const fn weight_sum(&self) -> f64 {
        self.z_hit + self.z_short + self.z_max + self.z_rand
    }
}
