//! What a sensor model must state to be filtered and graded: a per-beam density, its CDF
//! and any atom (the `ObservationModel` of "The instrument"), and the one-scale family a
//! temperature rescales (F3's `fit_temperature`, line 2).
//!
//! Grading is model-agnostic: anything that states these is graded by
//! [`calibrate`](crate::calibrate) — the beam mixture, a learned model, or a Kalman filter's
//! Gaussian innovations.

use alloc::vec::Vec;

/// Densities are floored here before the log (F1's caveat).
pub const DENSITY_FLOOR: f64 = 1e-12;
/// `ln(DENSITY_FLOOR)`, the smallest log density any model here reports.
pub const LOG_DENSITY_FLOOR: f64 = -27.631_021_115_928_547;

/// Anything that can serve the Bayes filter as a per-beam density `p(z | z*)` and be graded
/// ("The instrument"): a density, its predictive CDF, and any atom it declares.
pub trait ObservationModel {
    /// log p(z | z*) for one beam, density floored at DENSITY_FLOOR (never -inf/NaN for finite input).
    fn beam_log_density(&self, z: f64, z_star: f64) -> f64;
    /// Predictive CDF F(z | z*), including the mass of any atom at or below z.
    fn beam_cdf(&self, z: f64, z_star: f64) -> f64;
    /// Mass of an atom exactly at z (0 for a continuous model).
    fn beam_atom(&self, _z: f64, _z_star: f64) -> f64 {
        0.0
    }
    /// [`ObservationModel::beam_log_density`] of each `(z_star, z)` pair of `eval`, written
    /// in order into `out` (pairs beyond the shorter of the two are skipped): the held-out
    /// NLL's loop. Models override it to share work across the pairs; the values must stay
    /// equal to `beam_log_density`'s.
    fn beam_log_densities(&self, eval: &[(f64, f64)], out: &mut [f64]) {
        for (&(z_star, z), log_density) in eval.iter().zip(out.iter_mut()) {
            *log_density = self.beam_log_density(z, z_star);
        }
    }
    /// Whole-scan log-likelihood from cached expected ranges:
    /// `sum_k beam_log_density(z[k], z_star[k])`.
    /// Summed in index order; pairs beyond the shorter slice are ignored (callers check lengths).
    fn scan_log_likelihood(&self, z: &[f64], z_star: &[f64]) -> f64 {
        z.iter()
            .zip(z_star)
            .map(|(&z_k, &z_star_k)| self.beam_log_density(z_k, z_star_k))
            .sum()
    }
    /// Whole-scan log-likelihoods of one scan against many particles: `z_star` holds
    /// `n_beams` expected ranges per particle, rows back to back, and entry `i` of the
    /// result is `scan_log_likelihood(scan, row i)` (a trailing partial row is ignored;
    /// `n_beams = 0` gives no rows). Models override it to share per-reading work across
    /// the particles of a weighting step.
    fn scan_log_likelihoods(&self, scan: &[f64], z_star: &[f64], n_beams: usize) -> Vec<f64> {
        if n_beams == 0 {
            return Vec::new();
        }
        z_star
            .chunks_exact(n_beams)
            .map(|row| self.scan_log_likelihood(scan, row))
            .collect()
    }
    /// CDF, atom and log density of one beam in one call (what calibrate's loop needs).
    /// Must equal the three separate methods; models override it to share work.
    fn beam_score(&self, z: f64, z_star: f64) -> BeamScore {
        BeamScore {
            cdf: self.beam_cdf(z, z_star),
            atom: self.beam_atom(z, z_star),
            log_density: self.beam_log_density(z, z_star),
        }
    }
    /// [`ObservationModel::beam_score`] of each `(z_star, z)` pair of `eval`, written in
    /// order into `out` (pairs beyond the shorter of the two are skipped): calibrate's
    /// loop, a chunk at a time. Models override it to compute what the model alone fixes
    /// once per chunk; the scores must stay equal to `beam_score`'s.
    fn beam_scores(&self, eval: &[(f64, f64)], out: &mut [BeamScore]) {
        for (&(z_star, z), score) in eval.iter().zip(out.iter_mut()) {
            *score = self.beam_score(z, z_star);
        }
    }
}

/// A model family with one scale parameter, the knob fit_temperature turns (F3).
pub trait ScaleFamily {
    /// The model with its scale parameter multiplied by `s` (F3, fit_temperature line 2).
    fn scaled(&self, s: f64) -> Self
    where
        Self: Sized;
}

/// What calibrate reads from a model for one observation (calibrate box, lines 2-3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamScore {
    /// F(z), atom included.
    pub cdf: f64,
    /// Mass of the atom exactly at z; F(z^-) = cdf - atom.
    pub atom: f64,
    /// log p(z | z*), floored.
    pub log_density: f64,
}
