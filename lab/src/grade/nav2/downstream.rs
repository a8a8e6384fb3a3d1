//! What nav2 does with a model downstream, on the user's own log: the clinic's
//! displaced-cloud test around each held-out pose. A cloud of particles is drawn about a
//! centre displaced from the logged pose in a random direction (the clinic's offset and
//! spreads, from the grade's seed; a particle in a cell that is not free is redrawn),
//! each particle is weighted by the pose's scan once, and the cloud's ESS after that one
//! update and the distance from its weighted mean to the logged pose are averaged over
//! the clouds, under two combinations of the beams nav2's subsampling uses:
//!
//! - **nav2's**: `1 + Σ pz³` of the raw `pz` ([`nav2_weight`]), what AMCL multiplies in;
//! - **a product** of the normalized densities (the Bayes filter's likelihood).
//!
//! A particle's pose is taken as the laser's pose (the log gives the laser's pose; the
//! clouds perturb it directly).

use alloc::vec::Vec;

use super::beam::Nav2Score;
use super::cells::FREE;
use super::combine::nav2_weight;
use super::field::{endpoint_cell, BeamProfile};
use super::laser::{handling, Handling};
use super::range::map_calc_range;
use super::reading::Nav2Readings;
use super::score::Nav2Model;
use crate::clinic::ClinicConfig;
use inloop_core::Rng;

/// The downstream numbers of one model under one combination.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tiles {
    /// Mean ESS after one update (particles).
    pub ess: f64,
    /// Mean distance from the weighted mean position to the logged pose (m).
    pub error: f64,
}

/// The downstream test of some models.
#[derive(Debug, Clone, PartialEq)]
pub struct Downstream {
    /// Clouds used (held-out scans with a graded, used beam).
    pub clouds: usize,
    /// Particles per cloud.
    pub particles: usize,
    /// Mean distance from each cloud's unweighted mean to the logged pose (m).
    pub prior_error: f64,
    /// Per model, `[nav2's 1 + Σ pz³, product of normalized densities]`.
    pub tiles: Vec<[Tiles; 2]>,
}

/// The most held-out scans the test draws clouds for (their first ones, in file order).
pub const MAX_CLOUDS: usize = 100;

fn ess(w: &[f64]) -> f64 {
    let (s, s2) = w.iter().fold((0.0, 0.0), |(a, b), &x| (a + x, b + x * x));
    if s2 > 0.0 {
        s * s / s2
    } else {
        0.0
    }
}

fn weighted_error(p: &[(f64, f64, f64)], w: &[f64], truth: (f64, f64)) -> f64 {
    let s: f64 = w.iter().sum();
    let (mut mx, mut my) = (0.0, 0.0);
    for (q, &wi) in p.iter().zip(w) {
        mx += wi / s * q.0;
        my += wi / s * q.1;
    }
    libm::hypot(mx - truth.0, my - truth.1)
}

/// Runs the test for `models` on the held-out scans `held_out` (scan indices), with the
/// clinic's cloud shape and `seed`.
pub fn downstream(
    data: &Nav2Readings,
    held_out: &[usize],
    models: &[Nav2Model],
    seed: u64,
) -> Downstream {
    let cfg = ClinicConfig::book();
    let m = cfg.particles_per_cloud;
    let mut rng = Rng::seed_from_u64(seed).fork();
    let map = &data.map;
    let mut sums = alloc::vec![[Tiles::default(); 2]; models.len()];
    let mut prior = 0.0;
    let mut clouds = 0usize;
    for &s in held_out.iter().take(MAX_CLOUDS) {
        let scan = &data.scans[s];
        let truth = scan.pose;
        let direction = rng.uniform(0.0, core::f64::consts::TAU);
        let cx = truth.x + cfg.cloud_offset * libm::cos(direction);
        let cy = truth.y + cfg.cloud_offset * libm::sin(direction);
        let mut particles = Vec::with_capacity(m);
        let mut tries = 0;
        while particles.len() < m && tries < 1000 * m {
            tries += 1;
            let x = rng.gaussian(cx, cfg.cloud_sigma_xy);
            let y = rng.gaussian(cy, cfg.cloud_sigma_xy);
            let theta = rng.gaussian(truth.theta, cfg.cloud_sigma_theta);
            if map.state(map.gxwx(x), map.gywy(y)) == Some(FREE) {
                particles.push((x, y, theta));
            }
        }
        let beams: Vec<usize> = (0..scan.len)
            .filter(|&k| {
                let r = &data.readings[scan.start + k];
                let uses = scan.setup.step.max(1) as usize;
                k % uses == 0 && r.handling == Handling::Scored
            })
            .collect();
        if particles.len() < m || beams.is_empty() {
            continue;
        }
        clouds += 1;
        let n = particles.len() as f64;
        let (ux, uy) = particles
            .iter()
            .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
        prior += libm::hypot(ux - truth.x, uy - truth.y);
        let range_max = scan.setup.range_max;
        // Per particle, per beam: z*, occ_dist and (likelihood field) the profile.
        let mut per = Vec::with_capacity(particles.len() * beams.len());
        for p in &particles {
            for &k in &beams {
                let r = &data.readings[scan.start + k];
                let heading = p.2 + scan.setup.bearing(k);
                let z_star = map_calc_range(map, p.0, p.1, heading, range_max);
                let (occ_dist, profile) = match &data.occ {
                    Some(occ) => {
                        let (i, j) = endpoint_cell(map, p.0, p.1, heading, r.z);
                        (
                            occ.at(map, i, j),
                            BeamProfile::trace(map, occ, (p.0, p.1), heading, range_max),
                        )
                    }
                    None => (f64::NAN, BeamProfile::default()),
                };
                per.push((r.z, z_star, occ_dist, profile));
            }
        }
        for (mi, model) in models.iter().enumerate() {
            let mut w_nav2 = Vec::with_capacity(particles.len());
            let mut log_w = Vec::with_capacity(particles.len());
            for chunk in per.chunks(beams.len()) {
                let mut pzs = Vec::with_capacity(beams.len());
                let mut log_sum = 0.0;
                for (z, z_star, d, profile) in chunk {
                    let (pz, s) = beam_terms(model, *z, *z_star, *d, profile, range_max);
                    if handling(data.model_type, *z, range_max) == Handling::Scored {
                        pzs.push(pz);
                        log_sum += s.log_density.max(inloop_core::LOG_DENSITY_FLOOR);
                    }
                }
                w_nav2.push(nav2_weight(pzs));
                log_w.push(log_sum);
            }
            let top = log_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let w_prod: Vec<f64> = log_w.iter().map(|&l| libm::exp(l - top)).collect();
            for (c, w) in [&w_nav2, &w_prod].into_iter().enumerate() {
                sums[mi][c].ess += ess(w);
                sums[mi][c].error += weighted_error(&particles, w, (truth.x, truth.y));
            }
        }
    }
    let k = clouds.max(1) as f64;
    Downstream {
        clouds,
        particles: m,
        prior_error: prior / k,
        tiles: sums
            .into_iter()
            .map(|t| {
                t.map(|x| Tiles {
                    ess: x.ess / k,
                    error: x.error / k,
                })
            })
            .collect(),
    }
}

/// nav2's raw `pz` and the normalized score of one beam from one particle.
fn beam_terms(
    model: &Nav2Model,
    z: f64,
    z_star: f64,
    d: f64,
    profile: &BeamProfile,
    range_max: f64,
) -> (f64, Nav2Score) {
    match model {
        Nav2Model::Beam(b) => (b.pz(z, z_star, range_max), b.score(z, z_star, range_max)),
        Nav2Model::Field(f) => {
            let pz = f.pz(d, range_max);
            let s = Nav2Score {
                log_density: libm::log(pz / profile.mass(f)),
                cdf: f64::NAN,
                atom: 0.0,
            };
            (pz, s)
        }
    }
}
