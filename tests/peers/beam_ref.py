"""The beam mixture of core/src/beam.rs, written again from its module docs only.

Nothing here is translated from the Rust code; it follows the documented model:

* hit   -- N(z; z*, sigma_hit^2) truncated to [0, max_range];
* short -- lambda e^{-lambda z} truncated to [0, z*];
* max   -- an atom of probability z_max exactly at max_range;
* rand  -- uniform on [0, max_range).

Measure convention (the docs' "atom" section): densities are with respect to Lebesgue
measure on [0, max_range) plus a unit point mass at max_range. A reading z >= max_range is
a max-range reading whose density is z_max; a reading below 0 has density 0. Densities are
floored at 1e-12 before any log. z* is clamped into [1e-9 max_range, max_range] (NaN reads
as max_range).

Two CDFs: `cdf_quad` integrates the density with scipy.integrate.quad (the reference the
fixtures use) and `cdf_closed` is the textbook closed form with scipy.special.ndtr
(vectorized, for the benchmarks); generate.py checks that they agree.
"""

import math

import numpy as np
from scipy import integrate, special

DENSITY_FLOOR = 1e-12
Z_STAR_MIN_FRACTION = 1e-9


class Beam:
    def __init__(self, d):
        self.name = d.get("name", "")
        self.z_hit = float(d["z_hit"])
        self.z_short = float(d["z_short"])
        self.z_max = float(d["z_max"])
        self.z_rand = float(d["z_rand"])
        self.sigma = float(d["sigma_hit"])
        self.lam = float(d["lambda_short"])
        self.m = float(d["max_range"])

    # -- the documented pieces -------------------------------------------------------

    def eff_z_star(self, z_star):
        if math.isnan(z_star):
            return self.m
        return min(max(z_star, Z_STAR_MIN_FRACTION * self.m), self.m)

    def hit_mass(self, zs):
        """Gaussian mass of N(zs, sigma^2) on [0, max_range]."""
        return special.ndtr((self.m - zs) / self.sigma) - special.ndtr(-zs / self.sigma)

    def short_mass(self, zs):
        """Mass of lambda e^{-lambda z} on [0, zs]."""
        return -math.expm1(-self.lam * zs)

    def p_hit(self, z, zs):
        if not (0.0 <= z <= self.m):
            return 0.0
        x = (z - zs) / self.sigma
        return math.exp(-0.5 * x * x) / (self.sigma * math.sqrt(2.0 * math.pi)) / self.hit_mass(zs)

    def p_short(self, z, zs):
        if not (0.0 <= z <= zs):
            return 0.0
        return self.lam * math.exp(-self.lam * z) / self.short_mass(zs)

    def p_rand(self, z):
        return 1.0 / self.m if 0.0 <= z < self.m else 0.0

    def continuous(self, z, zs):
        """z_hit p_hit + z_short p_short + z_rand p_rand on [0, max_range)."""
        if not (0.0 <= z < self.m):
            return 0.0
        return self.z_hit * self.p_hit(z, zs) + self.z_short * self.p_short(z, zs) + self.z_rand * self.p_rand(z)

    # -- what the engine's ObservationModel states ---------------------------------

    def density(self, z, z_star):
        """The floored density whose log is beam_log_density."""
        if z >= self.m:
            return max(self.z_max, DENSITY_FLOOR)
        if math.isnan(z) or z < 0.0:
            return DENSITY_FLOOR
        return max(self.continuous(z, self.eff_z_star(z_star)), DENSITY_FLOOR)

    def atom(self, z):
        return self.z_max if z >= self.m else 0.0

    def cdf_quad(self, z, z_star):
        """F(z): the continuous density integrated over [0, z] by adaptive quadrature, plus
        the atom from max_range on. Returns (F, quad's error estimate)."""
        if z >= self.m:
            return 1.0, 0.0
        if math.isnan(z) or z <= 0.0:
            return 0.0, 0.0
        zs = self.eff_z_star(z_star)
        # Breakpoints where the integrand has a kink (the short component stops at z*) or
        # its mass concentrates (the hit peak), so quad never steps over them.
        marks = {zs}
        for k in (1.0, 3.0, 6.0, 10.0, 20.0):
            marks.update((zs - k * self.sigma, zs + k * self.sigma))
        points = sorted(p for p in marks if 0.0 < p < z)
        total, err = 0.0, 0.0
        edges = [0.0] + points + [z]
        for lo, hi in zip(edges[:-1], edges[1:]):
            value, e = integrate.quad(
                lambda t: self.continuous(t, zs), lo, hi, epsabs=0.0, epsrel=1e-13, limit=200
            )
            total += value
            err += e
        return total, err

    def cdf_closed(self, z, z_star):
        """Vectorized closed form of F(z) for arrays z, z_star (textbook formulas)."""
        z = np.asarray(z, dtype=float)
        zs = np.clip(np.where(np.isnan(z_star), self.m, z_star), Z_STAR_MIN_FRACTION * self.m, self.m)
        zc = np.clip(z, 0.0, self.m)
        s = self.sigma
        hit = (special.ndtr((zc - zs) / s) - special.ndtr(-zs / s)) / (
            special.ndtr((self.m - zs) / s) - special.ndtr(-zs / s)
        )
        short = np.where(zc >= zs, 1.0, -np.expm1(-self.lam * np.minimum(zc, zs)) / -np.expm1(-self.lam * zs))
        rand = zc / self.m
        f = self.z_hit * hit + self.z_short * short + self.z_rand * rand
        f = np.where(z >= self.m, 1.0, np.where(z <= 0.0, 0.0, np.clip(f, 0.0, 1.0)))
        return f

    def atom_closed(self, z):
        return np.where(np.asarray(z) >= self.m, self.z_max, 0.0)

    def log_density_closed(self, z, z_star):
        """Vectorized floored log density (textbook formulas), for the benchmarks."""
        z = np.asarray(z, dtype=float)
        zs = np.clip(z_star, Z_STAR_MIN_FRACTION * self.m, self.m)
        s = self.sigma
        inside = (z >= 0.0) & (z < self.m)
        x = (z - zs) / s
        hit = np.exp(-0.5 * x * x) / (s * math.sqrt(2.0 * math.pi)) / (
            special.ndtr((self.m - zs) / s) - special.ndtr(-zs / s)
        )
        if self.z_short > 0.0:
            short = np.where(
                z <= zs, self.lam * np.exp(-self.lam * z) / -np.expm1(-self.lam * zs), 0.0
            )
        else:
            short = 0.0
        cont = self.z_hit * hit + self.z_short * short + self.z_rand / self.m
        d = np.where(z >= self.m, self.z_max, np.where(inside, cont, 0.0))
        return np.log(np.maximum(d, DENSITY_FLOOR))
