"""Reference values from independent peers, written as the fixtures tests/tests/peers.rs reads.

    python tests/peers/generate.py --data DIR --out DIR

DIR (--data) holds the engine's datasets, written by
`cargo run --release -p inloop-lab --example bench_data -- DIR`; every input a peer sees
comes from there, and is copied verbatim into the fixture ("input"), so the Rust test reads
the very numbers the peer read. Nothing here is random: the only draws are the engine's,
exported as uniforms. Use tests/peers/run.sh, which also pins the peers (requirements.txt)
and diffs the output against the committed fixtures.

The peers and what each is compared on (the conventions are spelled out per fixture, in its
"conventions" list, and tested by name in tests/tests/peers.rs):

1. statsmodels  -- MLEModel.loglike and MLEModel.score (complex step, its default; also
                   Harvey's analytic method and finite differences) of the scalar model,
                   against DiffKf1d::loss_and_grad (Evidence).
2. filterpy     -- KalmanFilter (class) per step, and the functional kalman.update,
                   against DiffKf1d::filter.
3. scipy        -- the beam density of beam_ref.py (written from core/src/beam.rs's docs)
                   integrated with scipy.integrate.quad, against beam_cdf; the density itself
                   against beam_log_density.
4. particles    -- resampling.essl and resampling.systematic, against ess_from_log_weights,
                   low_variance_resample and soft_resample with the same uniform.
5. scores       -- scores.probability.PitFcstAtObs with point masses, against
                   randomized_pit / calibrate.
6. uncertainty-toolbox -- metrics_calibration (MACE, RMSCE, proportions) and
                   metrics_scoring_rule.nll_gaussian, against calibrate on GaussianModel.
"""

import argparse
import importlib.metadata as md
import json
import math
import os
import sys
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import beam_ref  # noqa: E402
import peer_models  # noqa: E402
from peer_models import systematic_with  # noqa: E402

FORMAT = "inloop-peers-fixture-v1"
N_BINS = 15


def version(pkg):
    return md.version(pkg)


def load(data_dir, name):
    with open(os.path.join(data_dir, name)) as f:
        return json.load(f)


def write(out_dir, name, obj):
    path = os.path.join(out_dir, name)
    with open(path, "w") as f:
        json.dump(obj, f, separators=(",", ":"), allow_nan=False)
        f.write("\n")
    print(f"  wrote {path} ({os.path.getsize(path)} bytes)")


def fixture(peer, functions, conventions, tolerance, data, reference):
    return {
        "format": FORMAT,
        "peer": {"name": peer, "version": version(peer), "functions": functions},
        "environment": {
            "numpy": version("numpy"),
            "scipy": version("scipy"),
            "python": ".".join(map(str, sys.version_info[:3])),
        },
        "conventions": conventions,
        "tolerance": tolerance,
        "input": data,
        "reference": reference,
    }


def floats(xs):
    return [float(x) for x in np.asarray(xs, dtype=float).ravel()]


# --------------------------------------------------------------------------- 1. statsmodels


def statsmodels_case(data):
    PrependedStep, KnownFirstPrediction = peer_models.statsmodels_models()

    cases = []
    for c in data["cases"]:
        a_model, b_model = PrependedStep(c), KnownFirstPrediction(c)
        rows = []
        for theta in c["thetas"]:
            th = np.array(theta, dtype=float)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                rows.append(
                    {
                        "theta": floats(th),
                        "loglike": float(a_model.loglike(th)),
                        "loglike_known_first_prediction": float(b_model.loglike(th)),
                        "score_complex_step": floats(a_model.score(th)),
                        "score_harvey": floats(b_model.score(th, method="harvey")),
                        "score_centered_difference": floats(
                            a_model.score(th, approx_complex_step=False, approx_centered=True)
                        ),
                        "score_forward_difference": floats(a_model.score(th, approx_complex_step=False)),
                    }
                )
        cases.append({"name": c["name"], "rows": rows})
    conventions = [
        "sign: our loss is the NEGATIVE log-likelihood summed over t, so loss = -loglike and grad = -score",
        "parameters: statsmodels' params are our theta = (log r, log q) untransformed (update() exponentiates), "
        "so its score is already the gradient with respect to (log r, log q)",
        "initial state: statsmodels initializes the state at x_1 (before z_1); ours is x_0 ~ N(mu0, sigma0^2) "
        "one prediction earlier. Model 'loglike' prepends a missing observation so statsmodels predicts x_1 itself; "
        "model 'loglike_known_first_prediction' sets a_1 = a mu0 + b u_1, P_1 = a^2 sigma0^2 + r by hand",
        "score method: MLEModel.score defaults to complex-step differentiation of loglike (step ~1.5e-8 |theta|), "
        "which has no subtractive cancellation and reaches ~1e-15 relative; Harvey's method is analytic given "
        "complex-step derivatives of the system matrices; finite differences reach only ~1e-9 (centered) and "
        "~1e-7 (forward), so they are compared at looser tolerances",
    ]
    tol = {
        "loglike": 1e-9,
        "loglike_known_first_prediction": 1e-9,
        "score_complex_step": 1e-9,
        "score_harvey": 1e-9,
        "score_centered_difference": 1e-7,
        "score_forward_difference": 1e-5,
    }
    functions = ["MLEModel.loglike", "MLEModel.score (complex step, harvey, finite differences)"]
    return fixture("statsmodels", functions, conventions, tol, data, {"cases": cases})


# --------------------------------------------------------------------------- 2. filterpy


def filterpy_case(data):
    from filterpy.kalman import KalmanFilter
    from filterpy.kalman import update as functional_update

    cases = []
    for c in data["cases"]:
        log_r, log_q = c["thetas"][0]
        r, q = math.exp(log_r), math.exp(log_q)
        kf = KalmanFilter(dim_x=1, dim_z=1, dim_u=1)
        kf.x = np.array([[c["mu0"]]])
        kf.P = np.array([[c["sigma0"] ** 2]])
        kf.F = np.array([[c["a"]]])
        kf.B = np.array([[c["b"]]])
        kf.H = np.array([[1.0]])
        kf.Q = np.array([[r]])  # filterpy's Q is the PROCESS noise: our r
        kf.R = np.array([[q]])  # filterpy's R is the MEASUREMENT noise: our q
        out = {k: [] for k in ("mean", "variance", "innovation", "innovation_variance", "class_log_likelihood",
                               "functional_log_likelihood")}
        for u_t, z_t in zip(c["u"], c["z"]):
            kf.predict(u=np.array([[u_t]]))
            x_prior, p_prior = kf.x.copy(), kf.P.copy()
            kf.update(z_t)
            out["mean"].append(float(kf.x[0, 0]))
            out["variance"].append(float(kf.P[0, 0]))
            out["innovation"].append(float(kf.y[0, 0]))
            out["innovation_variance"].append(float(kf.S[0, 0]))
            out["class_log_likelihood"].append(float(kf.log_likelihood))
            x_f, _, _, _, _, ll_f = functional_update(x_prior, p_prior, z_t, kf.R, kf.H, return_all=True)
            if abs(float(np.asarray(x_f).ravel()[0]) - float(kf.x[0, 0])) > 1e-12 * (1 + abs(float(kf.x[0, 0]))):
                raise SystemExit("filterpy's functional and class updates disagree on the posterior mean")
            out["functional_log_likelihood"].append(float(ll_f))
        out["theta"] = [log_r, log_q]
        out["name"] = c["name"]
        cases.append(out)
    conventions = [
        "naming: filterpy's Q is the process-noise covariance (our r) and R the measurement-noise covariance (our q)",
        "class KalmanFilter.log_likelihood (after update) is logpdf(y, cov=S): the INNOVATION likelihood "
        "N(z_t; mu_bar_t, S_t), whose sum is our -loss (Evidence)",
        "functional filterpy.kalman.update(..., return_all=True) returns logpdf(z, H x, S) with x the POSTERIOR mean: "
        "N(z_t; mu_t, S_t), a different number (tested against our filter's mean and innovation variance)",
        "variance update: filterpy uses the Joseph form (I-KH)P(I-KH)' + KRK'; ours (1 - K) sigma_bar^2; equal up to rounding",
        "per-step outputs are at the first theta of each case (the training start for the benchmark log)",
    ]
    tol = {k: 1e-9 for k in ("mean", "variance", "innovation", "innovation_variance", "class_log_likelihood",
                             "functional_log_likelihood")}
    functions = ["kalman.KalmanFilter (predict, update, log_likelihood)", "kalman.update(return_all=True)"]
    return fixture("filterpy", functions, conventions, tol, data, {"cases": cases})


# --------------------------------------------------------------------------- 3. scipy quad


def beam_points(model):
    """The (z_star, z) pairs at which the CDF and density are compared: a fixed grid in
    and around each expected range, the ends of the range, readings past it, and a few
    from a fixed-seed generator."""
    m, s = model.m, model.sigma
    z_stars = [0.05, 0.3, 1.0, 2.5, 0.5 * m, m - 0.05, m, m + 1.0]
    pts = []
    rng = np.random.default_rng(2501)
    for zs in z_stars:
        ze = min(max(zs, 1e-9 * m), m)
        zs_list = [0.0, 1e-6, 0.01, 0.37, 0.5 * m, m - 1e-3, m - 1e-9, m, m + 0.5, -0.25]
        for k in (-6.0, -3.0, -1.0, -0.2, 0.0, 0.2, 1.0, 3.0, 6.0):
            zs_list.append(ze + k * s)
        zs_list += list(rng.uniform(0.0, m, 4))
        for z in zs_list:
            pts.append((float(zs), float(z)))
    return pts


def scipy_case(data):
    models = []
    worst_closed = 0.0  # relative, over rows where the two differ by more than 1e-14
    for d in data["models"]:
        b = beam_ref.Beam(d)
        rows = []
        for zs, z in beam_points(b):
            f, err = b.cdf_quad(z, zs)
            closed = float(b.cdf_closed(np.array([z]), np.array([zs]))[0])
            if abs(f - closed) > 1e-14:
                worst_closed = max(worst_closed, abs(f - closed) / max(abs(f), abs(closed)))
            rows.append([zs, z, b.density(z, zs), f, err, b.atom(z)])
        models.append({"name": b.name, "rows": rows})
    if worst_closed > 1e-11:
        raise SystemExit(f"beam_ref: quad and closed-form CDFs disagree by {worst_closed:.3e}")
    conventions = [
        "the density is implemented in Python (beam_ref.py) from core/src/beam.rs's module docs, not from its code",
        "rows are [z_star, z, density (floored at 1e-12), F(z) by quad, quad's error estimate, atom at z]",
        "F(z) integrates the continuous part over [0, z] with breakpoints at z* and z* +- k sigma; the atom z_max "
        "is added from max_range on (F(max_range) = 1, F(max_range^-) = 1 - z_max)",
        "a reading z >= max_range is a max-range reading: density z_max (w.r.t. the unit point mass), CDF 1; "
        "z < 0: density floor 1e-12, CDF 0; z* is clamped into [1e-9 max_range, max_range]",
        "our density is compared as exp(beam_log_density); rows where both sides are 0 are compared absolutely",
        "the CDF is a probability computed from terms of order one, so a difference within 1.1e-16 absolute (half "
        "an ulp of 1) also passes; the test reports each row that needs this floor. Near z = 0 with z* a few sigma "
        "away, our hit term (erf(d) + erf(z*/(sigma sqrt 2))) cancels: about 1e-17 absolute, over 1e-9 relative "
        "where F(z) is below 1e-8",
        f"beam_ref.cdf_closed (ndtr differences, which cancel near z = 0) agrees with quad to 1e-14 absolute or "
        f"{worst_closed:.1e} relative on these rows",
    ]
    tol = {"density": 1e-9, "cdf": 1e-9, "cdf_absolute_floor": 1.1e-16, "atom": 0.0}
    functions = ["scipy.integrate.quad (epsabs=0, epsrel=1e-13)", "scipy.special.ndtr"]
    ref = {"models": models, "quad_vs_closed_form_worst": worst_closed}
    return fixture("scipy", functions, conventions, tol, data, ref)


# --------------------------------------------------------------------------- 4. particles


def neg_inf(xs):
    return np.array([-np.inf if x is None else x for x in xs], dtype=float)


def particles_case(data):
    from particles import resampling as rs

    sets = []
    for s in data["sets"]:
        lw = neg_inf(s["log_w"])
        W = rs.exp_and_normalise(lw)
        U = s["comb_uniform"]
        u = 1.0 - U  # ours: r = (1 - U)/M in (0, 1/M]; particles: (u + k)/M, so u = 1 - U
        row = {
            "name": s["name"],
            "essl": float(rs.essl(lw)),
            "weights_ess": float(rs.Weights(lw=lw.copy()).ESS),
            "W": floats(W),
            "u": u,
            "systematic": systematic_with(rs, W, u),
            "soft": [],
        }
        M = len(W)
        for lam in data["soft_lambdas"]:
            qv = lam * W + (1.0 - lam) / M
            A = systematic_with(rs, qv, u)
            row["soft"].append(
                {"lambda": lam, "indices": A, "transmission": float(np.mean((1.0 - lam) / M / qv[A]))}
            )
        sets.append(row)

    # Ties: an offset for which every tooth k = 1..3 lands exactly on a cumulative mass.
    U = data["tie"]["comb_uniform"]
    u = 1.0 - U
    r = u / 4.0
    W = np.array([r + 0.25, 0.25, 0.25, 0.25 - r])
    running = np.cumsum(W)  # inverse_cdf's running sum s += W[j], in order
    teeth = (u + np.arange(4)) / 4.0
    exact = all(running[k] == teeth[k + 1] for k in range(3)) and running[3] == 1.0
    if not exact:
        raise SystemExit("the tie cloud is not exact in the peer's arithmetic")
    tie = {"u": u, "W": floats(W), "systematic": systematic_with(rs, W, u),
           "teeth_equal_cumulative": [1, 2, 3]}

    # u = 0 (possible for numpy's rand in [0, 1), impossible for our r in (0, 1/M]): the first
    # tooth sits at 0 and, with inclusive comparisons, takes a leading zero-weight particle.
    zero_first = {"u": 0.0, "W": [0.0, 0.5, 0.5], "systematic": systematic_with(rs, [0.0, 0.5, 0.5], 0.0)}

    # u = 1 (our U = 0, r = 1/M exactly): the last tooth is 1.0, and a running sum that
    # rounds below 1 walks past the end. The peer's pure-Python inverse_cdf raises
    # IndexError (its numba-compiled version has no bounds check); we clamp to the last
    # particle with positive mass.
    W10 = np.full(10, 0.1)
    try:
        rs.inverse_cdf.py_func((1.0 + np.arange(10)) / 10.0, W10)
        end = "no error"
    except IndexError:
        end = "IndexError"
    past_end = {"u": 1.0, "W": floats(W10), "running_sum": float(np.cumsum(W10)[-1]), "peer_py_func": end}

    conventions = [
        "ESS: essl(lw) = (sum w)^2 / sum w^2 with w = exp(lw - max): the same formula as ess_from_log_weights; "
        "Weights(lw).ESS = 1 / sum W^2 of normalized W is the same number by another route",
        "comb offset: ours r = (1 - U)/M with U = Rng::next_f64() in [0, 1), so r in (0, 1/M]; particles' teeth are "
        "(u + k)/M with one u = numpy.random.rand() in [0, 1). The fixture runs the peer's own systematic() with "
        "u = 1 - U substituted for its draw (numpy.random replaced inside particles.resampling for the call)",
        "ties: both walks give tooth k to the first index whose cumulative mass is >= the tooth (inclusive: "
        "Table 4.4's 'while U > c', inverse_cdf's 'while su[n] > s'); the 'tie' cloud puts teeth 1..3 exactly on "
        "cumulative masses and both give [0, 0, 1, 2] (an exclusive walk would give [0, 1, 2, 3])",
        "u = 0: reachable for the peer only; its first tooth at 0 picks a leading zero-weight particle "
        "('zero_first'); ours never picks it (tested over many seeds)",
        "u = 1: reachable for ours only (U = 0); the peer's walk can run past the end when the running sum rounds "
        "below 1 ('past_end': IndexError in its Python version); ours clamps to the last positive-mass particle",
        "soft resampling: q = lambda W + (1 - lambda)/M through the same comb (peer: systematic(q, M) with the same "
        "u); the survivors' indices are compared, and the transmission mean over survivors of ((1 - lambda)/M)/q "
        "computed from the peer's indices is compared with soft_resample's return value",
        "indices are compared exactly; the rounding of the two running sums can differ, which could move a "
        "tooth only when it is within ~1e-16 of a cumulative mass",
    ]
    tol = {"ess": 1e-9, "indices": "exact", "transmission": 1e-9}
    functions = ["resampling.essl", "resampling.Weights", "resampling.exp_and_normalise",
                 "resampling.systematic", "resampling.inverse_cdf"]
    ref = {"sets": sets, "tie": tie, "zero_first": zero_first, "past_end": past_end}
    return fixture("particles", functions, conventions, tol, data, ref)


# --------------------------------------------------------------------------- 5. scores


def scores_case(data):
    import xarray as xr
    from scores.probability import PitFcstAtObs

    eval_pairs = np.array(data["eval"], dtype=float)
    z_star, z = eval_pairs[:, 0], eval_pairs[:, 1]
    u = np.array(data["pit_uniforms"], dtype=float)
    models = []
    for d in data["models"]:
        b = beam_ref.Beam(d)
        upper = np.array([b.cdf_quad(zi, zsi)[0] for zsi, zi in zip(z_star, z)])
        atom = np.array([b.atom(zi) for zi in z])
        lower = upper - atom
        v = np.clip(lower + u * (upper - lower), 0.0, 1.0)

        def da(x):
            return xr.DataArray(x, dims=["beam"])

        spread = PitFcstAtObs(da(upper), fcst_at_obs_left=da(lower))
        points = PitFcstAtObs(da(v))
        ends = spread.pit_uniform_endpoints
        if not (np.array_equal(ends.sel(uniform_endpoint="lower").values, lower)
                and np.array_equal(ends.sel(uniform_endpoint="upper").values, upper)):
            raise SystemExit("scores changed the PIT interval endpoints it was given")
        models.append(
            {
                "name": b.name,
                "lower": floats(lower),
                "upper": floats(upper),
                "v": floats(v),
                "atoms": int(np.sum(atom > 0)),
                "spread_hist_left_closed": floats(spread.hist_values(N_BINS, right=False).values),
                "spread_hist_right_closed": floats(spread.hist_values(N_BINS, right=True).values),
                "spread_expected_value": float(spread.expected_value().values),
                "spread_variance": float(spread.variance().values),
                "spread_alpha_score": float(spread.alpha_score().values),
                "points_hist_left_closed": floats(points.hist_values(N_BINS, right=False).values),
                "points_hist_right_closed": floats(points.hist_values(N_BINS, right=True).values),
            }
        )
    conventions = [
        "PIT: scores defines the PIT of (G, y) as the uniform distribution on [G(y-), G(y)] (Gneiting & Ranjan 2013; "
        "Taggart 2022) and averages those CDFs; ours draws one point v = G(y-) + u (G(y) - G(y-)) per reading",
        "the bounds: G(y) = F(z) and G(y-) = F(z) - atom(z) come from beam_ref's quad-integrated CDF and are "
        "compared with our beam_score's cdf and cdf - atom; v with our randomized_pit on the exported uniforms",
        "a reading z >= max_range is a max-range reading (beam.rs's measure convention): its interval is "
        "[1 - z_max, 1] (the sampler returns exactly max_range, so no reading lies beyond)",
        "histogram bins: ours [k/15, (k+1)/15) with the last bin closed = scores hist_values(15, right=False); "
        "our reliability counts #{v <= b/15} = cumulative sums of hist_values(15, right=True); both compared "
        "exactly on point masses at our v ('points_*')",
        "uniform spread ('spread_*'): scores' histogram is the expected histogram given the data; ours is one "
        "randomized draw of it. The test recomputes the spread histogram from our bounds (to 1e-9) and checks our "
        "counts against n times it within a binomial bound",
        "expected value and variance of the spread PIT distribution are recomputed from our bounds "
        "(mean of (lo+hi)/2; mean of (lo^2+lo hi+hi^2)/3 minus its square); the alpha score is recorded only",
    ]
    tol = {"bounds": 1e-9, "v": 1e-9, "histograms": 1e-9, "moments": 1e-9}
    functions = ["probability.PitFcstAtObs (pit_uniform_endpoints, hist_values, expected_value, variance, alpha_score)"]
    return fixture("scores", functions, conventions, tol, data, {"models": models})


# --------------------------------------------------------------------------- 6. uncertainty-toolbox


def uct_case(data):
    import uncertainty_toolbox as uct
    from uncertainty_toolbox import metrics_calibration as mc

    pairs = np.array(data["eval"], dtype=float)
    y_pred, y_true = pairs[:, 0].copy(), pairs[:, 1].copy()
    y_std = np.full_like(y_pred, data["sigma"])
    grids = []
    for num_bins in (16, 100):
        for prop_type in ("quantile", "interval"):
            exp_p, obs_p = mc.get_proportion_lists(y_pred, y_std, y_true, num_bins=num_bins, prop_type=prop_type)
            grids.append(
                {
                    "num_bins": num_bins,
                    "prop_type": prop_type,
                    "exp_proportions": floats(exp_p),
                    "obs_proportions": floats(obs_p),
                    "mace": float(mc.mean_absolute_calibration_error(
                        y_pred, y_std, y_true, num_bins=num_bins, prop_type=prop_type)),
                    "rmsce": float(mc.root_mean_squared_calibration_error(
                        y_pred, y_std, y_true, num_bins=num_bins, prop_type=prop_type)),
                    "miscalibration_area": float(mc.miscalibration_area(
                        y_pred, y_std, y_true, num_bins=num_bins, prop_type=prop_type)),
                }
            )
    nll = float(uct.metrics_scoring_rule.nll_gaussian(y_pred, y_std, y_true, scaled=True))
    conventions = [
        "grid: uncertainty-toolbox's levels are numpy.linspace(0, 1, num_bins) (p = 0 and p = 1 included; default "
        "100); ours are b/15, b = 1..15. MACE averages |obs(p) - p| over its grid, our ECE over ours",
        "quantile proportions: it tests (y_pred - y_true)/sigma <= Phi^-1(p), i.e. the REFLECTED PIT: "
        "obs(p) = #{1 - F(y) <= p}/n = #{v >= 1 - p}/n, not our #{v <= p}/n, so its calibration curve is ours "
        "reflected, obs(p) = 1 - cov(1 - p) (up to ties). The test recomputes its proportions from our PIT with "
        "its definition, and checks that they differ from our coverage pointwise while MACE and RMSCE do not "
        "change (its grid is symmetric about 1/2)",
        "interval proportions: centered intervals, obs(p) = #{|v - 1/2| <= p/2}/n",
        "identity tested in Rust: our ECE x 15/16 = MACE over linspace(0, 1, 16) with OUR (unreflected) coverage, "
        "since the extra level p = 0 has coverage 0 and gap 0",
        "NLL: nll_gaussian(scaled=True) is the mean negative log density, our calibrate's mean_nll (no floor is hit)",
        "miscalibration_area (a crossing-aware trapezoid rule) is recorded only; the engine computes nothing like it",
    ]
    tol = {"proportions": 1e-9, "mace": 1e-9, "rmsce": 1e-9, "nll": 1e-9}
    functions = ["metrics_calibration.get_proportion_lists", "mean_absolute_calibration_error",
                 "root_mean_squared_calibration_error", "miscalibration_area", "metrics_scoring_rule.nll_gaussian"]
    return fixture("uncertainty-toolbox", functions, conventions, tol, data, {"grids": grids, "nll_gaussian": nll})


# --------------------------------------------------------------------------- main

CASES = [
    ("kf_statsmodels.json", "peers_kf.json", statsmodels_case),
    ("kf_filterpy.json", "peers_kf.json", filterpy_case),
    ("beam_cdf_scipy.json", "peers_beam.json", scipy_case),
    ("resampling_particles.json", "peers_ess.json", particles_case),
    ("pit_scores.json", "peers_pit.json", scores_case),
    ("calibration_uncertainty_toolbox.json", "peers_gauss.json", uct_case),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True, help="directory written by the bench_data example")
    ap.add_argument("--out", required=True, help="directory for the fixtures")
    ap.add_argument("--only", default="", help="comma-separated fixture names (default: all)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    only = {s for s in args.only.split(",") if s}
    for name, source, make in CASES:
        if only and name not in only and name.removesuffix(".json") not in only:
            continue
        print(f"{name}: {make.__name__} on {source}", flush=True)
        write(args.out, name, make(load(args.data, source)))


if __name__ == "__main__":
    main()
