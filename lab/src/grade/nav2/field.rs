//! nav2's likelihood field (`likelihood_field_model.cpp`), per reading, and the proper
//! density along the beam it becomes once normalized.
//!
//! nav2 takes the reading's endpoint `pose + z (cos, sin)(theta + bearing)`, its AMCL cell
//! ([`Nav2Map::gxwx`]), that cell's `occ_dist` `d` ([`OccDist`], the cap off the map),
//! and scores `z_hit exp(−d² / 2σ²) + z_rand / R`; readings `≥ R` and NaN are skipped.
//! As a function of `z` along one beam, `d` is constant on each stretch of the ray whose
//! endpoints fall in one AMCL cell, so the exact mass over `[0, R)` is a sum over those
//! segments, `N = z_hit Σ_s len_s exp(−d_s² / 2σ²) + z_rand`, and the normalized density
//! is `pz / N` ([`BeamProfile`]).

use alloc::vec::Vec;

use super::beam::Nav2Score;
use super::cells::Nav2Map;
use super::cspace::OccDist;

/// nav2's likelihood-field parameters (`z_hit`, `z_rand`, `sigma_hit`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Nav2Field {
    /// `z_hit`.
    pub z_hit: f64,
    /// `z_rand`.
    pub z_rand: f64,
    /// `sigma_hit` (m).
    pub sigma_hit: f64,
}

impl Nav2Field {
    /// nav2's `pz` for a reading whose endpoint's `occ_dist` is `d`, in nav2's order.
    pub fn pz(&self, d: f64, range_max: f64) -> f64 {
        let z_hit_denom = 2.0 * self.sigma_hit * self.sigma_hit;
        let z_rand_mult = 1.0 / range_max;
        let mut pz = 0.0;
        pz += self.z_hit * libm::exp(-(d * d) / z_hit_denom);
        pz += self.z_rand * z_rand_mult;
        pz
    }

    /// The hit term's shape `exp(−d² / 2σ²)`.
    pub fn hit(&self, d: f64) -> f64 {
        libm::exp(-(d * d) / (2.0 * self.sigma_hit * self.sigma_hit))
    }

    /// The same field with `sigma_hit` scaled by `s`.
    pub fn scaled(&self, s: f64) -> Nav2Field {
        Nav2Field {
            sigma_hit: self.sigma_hit * s,
            ..*self
        }
    }
}

/// The endpoint cell nav2 scores for a reading `z` along `heading` from `(x, y)`.
pub fn endpoint_cell(map: &Nav2Map, x: f64, y: f64, heading: f64, z: f64) -> (i64, i64) {
    let hx = x + z * libm::cos(heading);
    let hy = y + z * libm::sin(heading);
    (map.gxwx(hx), map.gywy(hy))
}

/// The ray `(x, y) + r (cos, sin)(heading)`, `0 ≤ r < range_max`, cut where its
/// endpoint changes AMCL cell; calls `f(d, start, len)` per segment in order, `d` the
/// segment's `occ_dist`. Once the endpoint has left the map moving away, the rest of the
/// ray is one segment at the cap.
pub fn trace_segments(
    map: &Nav2Map,
    occ: &OccDist,
    origin: (f64, f64),
    heading: f64,
    range_max: f64,
    mut f: impl FnMut(f64, f64, f64),
) {
    let (x, y) = origin;
    let (c, s) = (libm::cos(heading), libm::sin(heading));
    // Cell boundaries lie where (p − origin) / scale + 0.5 is an integer.
    let ux = (x - map.origin_x) / map.scale + 0.5;
    let uy = (y - map.origin_y) / map.scale + 0.5;
    let first = |u: f64, dir: f64| -> f64 {
        if dir > 0.0 {
            libm::floor(u) + 1.0
        } else {
            libm::ceil(u) - 1.0
        }
    };
    let (kx0, ky0) = (first(ux, c), first(uy, s));
    let crossing = |k0: f64, n: u64, u: f64, dir: f64| -> f64 {
        if dir == 0.0 {
            f64::INFINITY
        } else {
            let step = if dir > 0.0 { 1.0 } else { -1.0 };
            (k0 + n as f64 * step - u) * map.scale / dir
        }
    };
    let (mut nx, mut ny) = (0u64, 0u64);
    let mut a = 0.0;
    loop {
        let rx = crossing(kx0, nx, ux, c);
        let ry = crossing(ky0, ny, uy, s);
        let b = rx.min(ry).min(range_max);
        if b > a {
            let mid = 0.5 * (a + b);
            let (i, j) = endpoint_cell(map, x, y, heading, mid);
            let gone = (i < 0 && c <= 0.0)
                || (i >= map.size_x && c >= 0.0)
                || (j < 0 && s <= 0.0)
                || (j >= map.size_y && s >= 0.0);
            if gone {
                f(occ.max_occ_dist, a, range_max - a);
                return;
            }
            f(occ.at(map, i, j), a, b - a);
        }
        if b >= range_max {
            return;
        }
        if rx <= b {
            nx += 1;
        }
        if ry <= b {
            ny += 1;
        }
        a = b;
    }
}

/// One beam's likelihood-field profile: the total ray length at each `occ_dist` value
/// over `[0, R)` (merged, sorted by distance), enough for the normalizer at any
/// `z_hit`, `z_rand`, `sigma_hit`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BeamProfile {
    /// `(occ_dist, total length)` pairs, sorted by `occ_dist`.
    pub levels: Vec<(f64, f64)>,
}

impl BeamProfile {
    /// The profile of the ray from `origin` along `heading` to `range_max`.
    pub fn trace(
        map: &Nav2Map,
        occ: &OccDist,
        origin: (f64, f64),
        heading: f64,
        range_max: f64,
    ) -> BeamProfile {
        // Kept sorted as it grows: a ray meets few distinct distances, and a binary
        // search's insertion is all the sorting it needs.
        let mut levels: Vec<(f64, f64)> = Vec::new();
        trace_segments(
            map,
            occ,
            origin,
            heading,
            range_max,
            |d, _, len| match levels.binary_search_by(|p| p.0.total_cmp(&d)) {
                Ok(k) => levels[k].1 += len,
                Err(k) => levels.insert(k, (d, len)),
            },
        );
        BeamProfile { levels }
    }

    /// `Σ len exp(−d² / 2σ²)` over the profile (the hit term's integral along the beam).
    pub fn hit_integral(&self, field: &Nav2Field) -> f64 {
        self.levels.iter().map(|&(d, len)| len * field.hit(d)).sum()
    }

    /// The normalizer `N = z_hit Σ len exp(−d²/2σ²) + z_rand`.
    pub fn mass(&self, field: &Nav2Field) -> f64 {
        field.z_hit * self.hit_integral(field) + field.z_rand
    }
}

/// The normalized likelihood field's score of reading `z` (`0 ≤ z < R`) whose endpoint
/// `occ_dist` is `d`: `log(pz / N)`, and the CDF from the ray's segments up to `z`.
#[allow(clippy::too_many_arguments)]
pub fn field_score(
    field: &Nav2Field,
    map: &Nav2Map,
    occ: &OccDist,
    origin: (f64, f64),
    heading: f64,
    range_max: f64,
    z: f64,
    d: f64,
) -> Nav2Score {
    let mut below = 0.0;
    let mut total = 0.0;
    trace_segments(map, occ, origin, heading, range_max, |dd, start, len| {
        let h = field.hit(dd);
        total += len * h;
        if start < z {
            below += (z - start).min(len) * h;
        }
    });
    let n = field.z_hit * total + field.z_rand;
    let cdf = (field.z_hit * below + field.z_rand * (z / range_max)) / n;
    Nav2Score {
        log_density: libm::log(field.pz(d, range_max) / n),
        cdf: cdf.clamp(0.0, 1.0),
        atom: 0.0,
    }
}
