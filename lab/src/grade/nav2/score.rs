//! A nav2 laser model as a graded model: nav2's raw `pz` of a reading, and the
//! normalized density's log score, CDF and atom ([`Nav2Model::score`]), on the readings
//! as nav2 receives them.

use super::beam::{Nav2Beam, Nav2Score};
use super::field::{field_score, Nav2Field};
use super::reading::{Nav2Reading, Nav2Readings};
use inloop_core::LOG_DENSITY_FLOOR;
use inloop_files::amcl::{AmclParams, AmclUpdate, LaserModel};

/// nav2's beam model or likelihood field, with its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Nav2Model {
    /// `laser_model_type: beam`.
    Beam(Nav2Beam),
    /// `laser_model_type: likelihood_field`.
    Field(Nav2Field),
}

impl Nav2Model {
    /// The model an AMCL file configures.
    pub fn from_params(p: &AmclParams) -> Nav2Model {
        match p.laser_model_type {
            LaserModel::Beam => Nav2Model::Beam(Nav2Beam {
                params: p.beam_params(),
            }),
            LaserModel::LikelihoodField => Nav2Model::Field(Nav2Field {
                z_hit: p.z_hit,
                z_rand: p.z_rand,
                sigma_hit: p.sigma_hit,
            }),
        }
    }

    /// The AMCL values that say this model (its type kept; a likelihood field leaves
    /// the beam-only keys as they are).
    pub fn update(&self) -> AmclUpdate {
        match *self {
            Nav2Model::Beam(b) => AmclUpdate::beam(b.params),
            Nav2Model::Field(f) => AmclUpdate {
                laser_model_type: Some(LaserModel::LikelihoodField),
                z_hit: Some(f.z_hit),
                z_rand: Some(f.z_rand),
                sigma_hit: Some(f.sigma_hit),
                ..AmclUpdate::default()
            },
        }
    }

    /// `sigma_hit`.
    pub fn sigma_hit(&self) -> f64 {
        match self {
            Nav2Model::Beam(b) => b.params.sigma_hit,
            Nav2Model::Field(f) => f.sigma_hit,
        }
    }

    /// The model with `sigma_hit` scaled by `s`: a temperature of nav2's expression (the
    /// hit term's width; the short, max and random terms are not tempered).
    pub fn scaled(&self, s: f64) -> Nav2Model {
        match self {
            Nav2Model::Beam(b) => Nav2Model::Beam(b.scaled(s)),
            Nav2Model::Field(f) => Nav2Model::Field(f.scaled(s)),
        }
    }

    /// nav2's raw `pz` of reading `r` (NaN for a reading the model does not score).
    pub fn pz(&self, data: &Nav2Readings, r: &Nav2Reading) -> f64 {
        let range_max = data.scan_of(r).setup.range_max;
        match self {
            Nav2Model::Beam(b) => b.pz(r.z, r.z_star, range_max),
            Nav2Model::Field(f) => f.pz(r.occ_dist, range_max),
        }
    }

    /// The normalized model's score of reading `r`, its log density floored at core's
    /// [`LOG_DENSITY_FLOOR`] (as every model graded here is).
    pub fn score(&self, data: &Nav2Readings, r: &Nav2Reading) -> Nav2Score {
        let scan = data.scan_of(r);
        let range_max = scan.setup.range_max;
        let mut s = match (self, &data.occ) {
            (Nav2Model::Beam(b), _) => b.score(r.z, r.z_star, range_max),
            (Nav2Model::Field(f), Some(occ)) => field_score(
                f,
                &data.map,
                occ,
                (scan.pose.x, scan.pose.y),
                r.heading,
                range_max,
                r.z,
                r.occ_dist,
            ),
            (Nav2Model::Field(_), None) => Nav2Score {
                log_density: f64::NAN,
                cdf: f64::NAN,
                atom: 0.0,
            },
        };
        // NaN or below the floor: the floor.
        if s.log_density.is_nan() || s.log_density < LOG_DENSITY_FLOOR {
            s.log_density = LOG_DENSITY_FLOOR;
        }
        s
    }

    /// The log score of reading `r` without the CDF (the fits' objective; for the
    /// likelihood field, from the stored profile rather than a fresh trace).
    pub fn log_density(&self, data: &Nav2Readings, r: &Nav2Reading) -> f64 {
        let range_max = data.scan_of(r).setup.range_max;
        let v = match self {
            Nav2Model::Beam(b) => b.score(r.z, r.z_star, range_max).log_density,
            Nav2Model::Field(f) => {
                let n = f.z_hit
                    * data
                        .profile(r)
                        .iter()
                        .map(|&(d, len)| len * f.hit(d))
                        .sum::<f64>()
                    + f.z_rand;
                libm::log(f.pz(r.occ_dist, range_max) / n)
            }
        };
        if v >= LOG_DENSITY_FLOOR {
            v
        } else {
            LOG_DENSITY_FLOOR
        }
    }
}
