"""Reference values from independent peers, written as the fixtures tests/tests/peers.rs reads.

    python tests/peers/generate.py --data DIR --out DIR

DIR (--data) holds the engine's datasets, written by
`cargo run --release -p inloop-bench --bin bench-data -- DIR`; every input a peer sees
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
from bounds import EPS, TERM_OPS, U, bound, exact, pairwise_depth, summation_error  # noqa: E402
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


def statsmodels_scales(model, c, th):
    """The magnitudes the bounds of one (case, theta) row are built from, computed by
    statsmodels itself: the loglike's rounding bound, and per parameter the score terms'
    magnitude and the curvatures that set the finite differences' truncation errors."""
    from statsmodels.tools.numdiff import approx_hess_cs

    res = model.filter(th)
    ll = np.nan_to_num(res.llf_obs)  # the prepended missing step contributes 0
    nu, f, S = res.forecasts_error[0, 1:], res.forecasts[0, 1:], res.forecasts_error_cov[0, 0, 1:]
    z = np.asarray(c["z"], dtype=float)
    T = len(z)
    sum_ll = float(np.sum(np.abs(ll)))
    # A term reads the filter state: nu_t and S_t carry a few ulps of |y_hat_t| + |z_t|
    # and of S_t, and d l_t ~ |nu_t| d nu_t / S_t. The filter contracts, so a state's
    # rounding does not grow along t (its factor is computed for the filterpy fixture).
    state = float(np.sum(np.abs(nu) * (np.abs(f) + np.abs(z)) / S))
    # statsmodels sums llf_obs with np.sum (pairwise); the engine adds left to right.
    d_peer = summation_error(T, sum_ll + state, pairwise_depth)
    d_ours = summation_error(T, sum_ll + state)
    hess = np.diag(approx_hess_cs(th, model.loglike))
    k = 1e-3  # the third derivative by a centered difference of the complex-step Hessian
    third = np.array([
        (approx_hess_cs(th + k * e, model.loglike)[p, p] - approx_hess_cs(th - k * e, model.loglike)[p, p]) / (2 * k)
        for p, e in enumerate(np.eye(2))
    ])
    d_score = []
    for p in range(2):
        h = EPS * max(abs(th[p]), 0.1)
        x = th.astype(complex)
        x[p] += 1j * h
        terms = float(np.nansum(np.abs(model.loglikeobs(x, complex_step=True).imag / h)))
        both = summation_error(T, terms, pairwise_depth) + summation_error(T, terms)
        d_score.append(both * (1.0 + state / sum_ll))
    return {"d_peer": d_peer, "d_ours": d_ours, "hess": np.abs(hess), "third": np.abs(third), "d_score": d_score}


def statsmodels_bounds(scales, thetas, names):
    """The fixture's bounds, one set per (case, theta) row since their scales differ by
    row (see bounds.py)."""
    loglike_why = (
        "a sum of T terms, each read from the filter state: (depth + 16) U (sum |l_t| + sum |nu_t| (|y_hat_t| + "
        "|z_t|) / S_t) bounds one implementation's rounding, with depth the additions a term goes through (Higham "
        "4.2: statsmodels' np.sum is pairwise, about log2 T + 16; the engine adds left to right, T - 1) and the "
        "second sum the state's few ulps seen through d l_t = nu_t d nu_t / S_t, all from statsmodels' own "
        "llf_obs, forecasts and forecast errors; the peer's bound plus ours"
    )
    why = {
        "loglike": loglike_why,
        "loglike_known_first_prediction": "the same filter started at x_1: " + loglike_why,
        "score_complex_step": (
            "complex step: no subtraction, so its rounding is that of a sum of T derivative terms, "
            "(depth + 16) U sum_t |d l_t / d theta_p| (the terms from statsmodels' complex-step loglikeobs; depth as "
            "for the loglike) times the loglike's state factor, the peer's plus ours, plus twice the step's "
            "truncation h^2 |d3L| / 6 (h = sqrt(eps) max(|theta|, 0.1), statsmodels' default); the larger over the "
            "two parameters"),
        "score_harvey": (
            "Harvey's analytic score from complex-step derivatives of the system matrices: the complex-step "
            "score's bound"),
        "score_centered_difference": (
            "centered difference with statsmodels' step h = eps^(1/3) max(|theta|, 0.1) / 2: rounding "
            "2 dL / (2h) = dL / h with dL the peer's loglike bound, twice that between two machines or against an exact "
            "gradient, plus the truncation h^2 |d3L| / 6 with a margin of 2 (d3L by a centered difference of "
            "statsmodels' complex-step Hessian, step 1e-3): about eps^(2/3) of the loglike's scale; the larger over "
            "the two parameters"),
        "score_forward_difference": (
            "forward difference with statsmodels' step h = sqrt(eps) max(|theta|, 0.1): rounding 2 dL / h with dL "
            "the peer's loglike bound, twice that between two machines or against an exact gradient, plus the "
            "truncation h |d2L| / 2 with a margin of 2 (d2L from statsmodels' complex-step Hessian): about "
            "sqrt(eps) of the loglike's scale; the larger over the two parameters"),
    }
    tol = {}
    for i, (s, th, (name, c, r)) in enumerate(zip(scales, thetas, names)):
        worst = {k: 0.0 for k in ("complex", "forward", "centered")}
        for p in range(2):
            scale = max(abs(th[p]), 0.1)
            h_cs = h_fwd = EPS**0.5 * scale
            h_ctr = EPS ** (1 / 3) * scale / 2
            worst["complex"] = max(worst["complex"], s["d_score"][p] + 2 * h_cs**2 / 6 * s["third"][p])
            worst["forward"] = max(worst["forward"], 2 * (2 * s["d_peer"] / h_fwd) + h_fwd * s["hess"][p])
            worst["centered"] = max(worst["centered"], 2 * (s["d_peer"] / h_ctr) + h_ctr**2 / 3 * s["third"][p])
        value = {
            "loglike": s["d_peer"] + s["d_ours"],
            "loglike_known_first_prediction": s["d_peer"] + s["d_ours"],
            "score_complex_step": worst["complex"],
            "score_harvey": worst["complex"],
            "score_centered_difference": worst["centered"],
            "score_forward_difference": worst["forward"],
        }
        row = f"cases[{c}].rows[{r}]."
        for key, b in value.items():
            at = row + key + ("" if key.startswith("loglike") else "[*]")
            tol[f"{key} ({name}, theta {r})"] = bound([at], why[key], abs_=b)
    tol["theta"] = exact(["cases[*].rows[*].theta[*]"], "the input theta, copied")
    tol["name"] = exact(["cases[*].name"], "the case's name, copied")
    return tol


def statsmodels_case(data):
    PrependedStep, KnownFirstPrediction = peer_models.statsmodels_models()

    cases = []
    scales, thetas, names = [], [], []
    for ci, c in enumerate(data["cases"]):
        a_model, b_model = PrependedStep(c), KnownFirstPrediction(c)
        rows = []
        for ri, theta in enumerate(c["thetas"]):
            th = np.array(theta, dtype=float)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                scales.append(statsmodels_scales(a_model, c, th))
                thetas.append(th)
                names.append((c["name"], ci, ri))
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
        "score method: MLEModel.score defaults to complex-step differentiation of loglike (step sqrt(eps) "
        "max(|theta|, 0.1)), which has no subtractive cancellation; Harvey's method is analytic given complex-step "
        "derivatives of the system matrices; finite differences lose digits to their step (forward: about "
        "sqrt(eps) of the loglike's scale, centered: about eps^(2/3)), so their bounds are looser",
    ]
    tol = statsmodels_bounds(scales, thetas, names)
    functions = ["MLEModel.loglike", "MLEModel.score (complex step, harvey, finite differences)"]
    return fixture("statsmodels", functions, conventions, tol, data, {"cases": cases})


# --------------------------------------------------------------------------- 2. filterpy


def filterpy_bounds(i, c, out):
    """Bounds of one case's per-step series, from filterpy's own outputs: the filter is a
    contracting recursion (an error in mu_{t-1} reaches mu_t times a (1 - K_t)), so a
    step's rounding, a few ulps of the numbers it combines, stays within that divided by
    1 - rho, rho = max_t |a| (1 - K_t); the likelihoods read those states."""
    z = np.asarray(c["z"], dtype=float)
    q = math.exp(c["thetas"][0][1])
    S = np.asarray(out["innovation_variance"])
    nu = np.asarray(out["innovation"])
    mu_bar = z - nu
    e = z - np.asarray(out["mean"])
    var_bar = S - q
    rho = float(np.max(abs(c["a"]) * (1.0 - var_bar / S)))
    if not rho < 1.0:
        raise SystemExit(f"filterpy case {c['name']}: the filter does not contract (rho = {rho})")
    step = 2 * TERM_OPS * U / (1.0 - rho)  # two implementations, each a few ulps a step
    d_mean = step * float(np.max(np.abs(mu_bar) + np.abs(z)))
    d_var = step * float(np.max(var_bar))
    d_nu = (1.0 + abs(c["a"])) * d_mean
    d_s = (1.0 + c["a"] ** 2) * d_var
    lik = 2 * TERM_OPS * U * (np.abs(0.5 * np.log(2 * np.pi * S)) + 0.5 * nu**2 / S)
    d_class = float(np.max(0.5 * d_s / S + np.abs(nu) * d_nu / S + 0.5 * nu**2 * d_s / S**2 + lik))
    d_e = d_mean + 2 * U * np.abs(z)
    lik_f = 2 * TERM_OPS * U * (np.abs(0.5 * np.log(2 * np.pi * S)) + 0.5 * e**2 / S)
    d_functional = float(np.max(0.5 * d_s / S + np.abs(e) * d_e / S + 0.5 * e**2 * d_s / S**2 + lik_f))
    T = len(z)
    class_terms = float(np.sum(np.abs(out["class_log_likelihood"])))
    name, at = c["name"], f"cases[{i}]."
    contraction = (
        f"a contracting recursion (rho = max_t |a| (1 - K_t) < 1 from filterpy's S_t and q): a step adds "
        f"{TERM_OPS} U of the numbers it combines, the past's errors shrink by rho a step, so the error stays "
        f"within {TERM_OPS} U scale / (1 - rho); twice that for two implementations"
    )
    return {
        f"mean ({name})": bound([at + "mean[*]"], contraction + "; scale max_t |mu_bar_t| + |z_t|", abs_=d_mean),
        f"variance ({name})": bound([at + "variance[*]"], contraction + "; scale max_t sigma_bar_t^2", abs_=d_var),
        f"innovation ({name})": bound(
            [at + "innovation[*]"], "nu_t = z_t - a mu_{t-1} - b u_t: the mean's bound times 1 + |a|", abs_=d_nu),
        f"innovation_variance ({name})": bound(
            [at + "innovation_variance[*]"], "S_t = a^2 sigma_{t-1}^2 + r + q: the variance's bound times 1 + a^2",
            abs_=d_s),
        f"class_log_likelihood ({name})": bound(
            [at + "class_log_likelihood[*]"],
            "-(log 2 pi S + nu^2 / S) / 2 read from S_t and nu_t: dS / 2S + |nu| d nu / S + nu^2 dS / 2S^2, plus "
            f"{TERM_OPS} U of its two terms for each implementation; the largest over the steps",
            abs_=d_class),
        f"functional_log_likelihood ({name})": bound(
            [at + "functional_log_likelihood[*]"],
            "the same with e_t = z_t - mu_t in place of nu_t (|e| carries the mean's bound): absolute, since the "
            "two terms cancel to near 0 on some steps; the largest over the steps",
            abs_=d_functional),
        f"sum of class_log_likelihood ({name})": bound(
            [f"derived.cases[{i}].class_log_likelihood_sum"],
            "the Rust test's left-to-right sum of the peer's T terms against our loss: T times a term's bound "
            "plus both sums' rounding, 2 (T - 1 + 16) U sum |l_t|",
            abs_=T * d_class + 2 * summation_error(T, class_terms)),
    }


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
    tol = {}
    for i, (c, out) in enumerate(zip(data["cases"], cases)):
        tol.update(filterpy_bounds(i, c, out))
    tol["theta"] = exact(["cases[*].theta[*]"], "the input theta, copied")
    tol["name"] = exact(["cases[*].name"], "the case's name, copied")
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


# quad's requested relative accuracy (epsrel) and the absolute rounding of a probability
# built from terms of order one (erf values near 1, z / max_range): two ulps of 1.
QUAD_REL = 1e-13
CDF_ABS = 2 * EPS
CDF_BOUND_WHY = (
    "F(z) by scipy's quad at epsrel = 1e-13 (QUADPACK's error estimate stays below it: the test asserts "
    "1e-11), ours in closed form with a few ulps: 1e-13 + 32 U relative; F is built from terms of order one "
    "(erf values near 1, z / max_range), so where it is tiny its rounding is still a couple of ulps of 1 "
    "absolute: 2 eps"
)


def beam_bounds(data):
    """Bounds of the beam fixture (rows [z*, z, density, F, quad error, atom])."""
    # The density's condition: exp(-x^2 / 2) carries x^2 U of x's rounding (weighted by the
    # hit term's share), and ours is compared as exp(beam_log_density), which carries
    # |log p| U of the log's.
    worst = 0.0
    for d in data["models"]:
        b = beam_ref.Beam(d)
        for zs, z in beam_points(b):
            ze = b.eff_z_star(zs)
            dens = b.continuous(z, ze)
            hit = 0.0
            if dens > 0.0:
                x = (z - ze) / b.sigma
                hit = b.z_hit * b.p_hit(z, ze) / dens * x * x
            worst = max(worst, hit + abs(math.log(b.density(z, zs))))
    rows = "models[*].rows[*]"
    return {
        "points": exact([rows + "[0]", rows + "[1]"], "the evaluation points: a fixed grid and numpy's PCG64 "
                        "stream (integer arithmetic and one multiply per draw, the same on every CPU)"),
        "density": bound(
            [rows + "[2]"],
            f"a mixture of a few correctly rounded operations and libm calls each ({TERM_OPS} U), normalizers at "
            f"least 1/2 (the hit term) or by expm1 (the short term), positive weights; the hit term's exp(-x^2/2) "
            f"adds x^2 U of x's rounding, weighted by its share of the density, and ours, compared as "
            f"exp(log p), adds |log p| U (the two together, largest here: {up_text(worst)}); twice for two "
            f"implementations",
            rel=2 * (TERM_OPS + worst) * U),
        "cdf": bound([rows + "[3]"], CDF_BOUND_WHY, rel=QUAD_REL + 2 * TERM_OPS * U, abs_=CDF_ABS),
        "quad_error": bound(
            [rows + "[4]"],
            "quad's own error estimate, not a value of the model: held only below the limit the test asserts "
            "(1e-11 of F, F <= 1), twice for two machines", abs_=2e-11),
        "atom": exact([rows + "[5]"], "z_max or 0, copied from the model"),
        "quad_vs_closed_form_worst": bound(
            ["quad_vs_closed_form_worst"],
            "the largest difference of two reference CDFs: generate.py refuses one above 1e-11, so it is held "
            "only below that, twice for two machines", abs_=2e-11),
        "name": exact(["models[*].name"], "the model's name, copied"),
    }


def up_text(x):
    return f"{x:.3g}"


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
    tol = beam_bounds(data)
    functions = ["scipy.integrate.quad (epsabs=0, epsrel=1e-13)", "scipy.special.ndtr"]
    ref = {"models": models, "quad_vs_closed_form_worst": worst_closed}
    return fixture("scipy", functions, conventions, tol, data, ref)


# --------------------------------------------------------------------------- 4. particles


def neg_inf(xs):
    return np.array([-np.inf if x is None else x for x in xs], dtype=float)


def comb_margin(W, u):
    """The smallest distance from a tooth (u + k)/M of the comb to a cumulative mass of W,
    the gap that rounding must not close for the survivors to be the same on every CPU."""
    M = len(W)
    teeth = (u + np.arange(M)) / M
    c = np.cumsum(W)
    return float(np.min(np.abs(teeth[:, None] - c[None, :])))


def particles_bounds(data, sets):
    """Bounds of the resampling fixture; checks that no tooth is within rounding of a
    cumulative mass, which makes the indices exact on every machine."""
    n = max(len(s["W"]) for s in sets)
    d_w = (pairwise_depth(n) + 2 * TERM_OPS) * U  # W_i = exp(lw_i - max) / sum: exp, a pairwise sum, a divide
    d_cum = (n + TERM_OPS) * U + d_w  # a running sum of W (either side's) against the exact one
    for s in sets:
        W = np.asarray(s["W"])
        M = len(W)
        margins = [comb_margin(W, s["u"])]
        for soft in s["soft"]:
            lam = soft["lambda"]
            margins.append(comb_margin(lam * W + (1.0 - lam) / M, s["u"]))
        if min(margins) <= 2 * (d_cum + U):
            raise SystemExit(f"resampling set {s['name']}: a tooth lies within rounding of a cumulative mass "
                             f"({min(margins):.1e}), so its survivor depends on the CPU")
    ess_rel = 3 * (pairwise_depth(n) + TERM_OPS) * U + 3 * (n - 1 + TERM_OPS) * U
    why_idx = ("exact: generate.py checks that every tooth of the comb lies farther from every cumulative mass "
               "than the rounding of either side's running sum ((n + 16) U plus W's own), so no machine's "
               "rounding can move a survivor")
    return {
        "name": exact(["sets[*].name"], "the set's name, copied"),
        "ess": bound(
            ["sets[*].essl", "sets[*].weights_ess"],
            "(sum w)^2 / sum w^2 with w = exp(lw - max): n exps of a few ulps, sums of n positive terms "
            "(pairwise in numpy, left to right in ours: Higham 4.2, no cancellation), squares and a divide: "
            "3 (depth + 16) U relative for each implementation, the two added",
            rel=ess_rel),
        "W": bound(["sets[*].W[*]"], "exp(lw - max) / sum: an exp, numpy's pairwise sum and a divide, relative; "
                   "twice for two machines", rel=2 * d_w),
        "u": exact(["sets[*].u"], "1 - U: one subtraction, correctly rounded on every machine"),
        "systematic": exact(["sets[*].systematic[*]"], why_idx),
        "lambda": exact(["sets[*].soft[*].lambda"], "the input lambda, copied"),
        "soft indices": exact(["sets[*].soft[*].indices[*]"], why_idx + " (of q = lambda W + (1 - lambda) / M)"),
        "transmission": bound(
            ["sets[*].soft[*].transmission"],
            "the mean over M survivors of ((1 - lambda)/M) / q, q from W: W's bound plus a few ulps, then a mean "
            "(pairwise in numpy, left to right in ours), relative",
            rel=d_w + (pairwise_depth(n) + TERM_OPS) * U + (n - 1 + TERM_OPS) * U),
        "tie, zero_first, past_end": exact(
            ["tie.u", "tie.W[*]", "tie.systematic[*]", "tie.teeth_equal_cumulative[*]", "zero_first.u",
             "zero_first.W[*]", "zero_first.systematic[*]", "past_end.u", "past_end.W[*]", "past_end.running_sum",
             "past_end.peer_py_func"],
            "constructed clouds of dyadic or copied weights, their comb and numpy's sequential cumsum (add "
            "accumulate, in order): exact on every machine"),
    }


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
    tol = particles_bounds(data, sets)
    functions = ["resampling.essl", "resampling.Weights", "resampling.exp_and_normalise",
                 "resampling.systematic", "resampling.inverse_cdf"]
    ref = {"sets": sets, "tie": tie, "zero_first": zero_first, "past_end": past_end}
    return fixture("particles", functions, conventions, tol, data, ref)


# --------------------------------------------------------------------------- 5. scores


def scores_bounds(data, models):
    """Bounds of the PIT fixture; checks that no point mass lies within rounding of a bin
    edge, so that every point keeps its bin on every machine."""
    n = len(data["eval"])
    d_f = QUAD_REL + 2 * TERM_OPS * U + CDF_ABS  # a bound's error (F <= 1), either side
    edges = np.arange(N_BINS + 1) / N_BINS
    widths = []
    for m in models:
        lo, hi, v = (np.asarray(m[k]) for k in ("lower", "upper", "v"))
        if float(np.min(np.abs(v[:, None] - edges[None, :]))) <= 2 * d_f:
            raise SystemExit(f"scores model {m['name']}: a PIT value lies within rounding of a bin edge")
        point = hi == lo
        if np.any(point) and float(np.min(np.abs(lo[point][:, None] - edges[None, :]))) <= 2 * d_f:
            raise SystemExit(f"scores model {m['name']}: a point PIT lies within rounding of a bin edge")
        widths.extend((hi - lo)[~point])
    width = min(widths)
    mean_err = (pairwise_depth(n) + TERM_OPS) * U + (n - 1 + TERM_OPS) * U
    hist = 2 * mean_err + 2 * d_f / width
    moments = 4 * d_f + 2 * mean_err
    models_at = "models[*]."
    return {
        "name": exact([models_at + "name"], "the model's name, copied"),
        "bounds": bound([models_at + "lower[*]", models_at + "upper[*]"], CDF_BOUND_WHY + "; F(z^-) = F(z) - atom "
                        "adds one subtraction", rel=QUAD_REL + 2 * TERM_OPS * U, abs_=CDF_ABS),
        "v": bound([models_at + "v[*]"], "F(z^-) + u (F(z) - F(z^-)) with a copied uniform: the bounds' bound",
                   rel=QUAD_REL + 2 * TERM_OPS * U, abs_=CDF_ABS),
        "atoms": exact([models_at + "atoms"], "a count of readings with an atom (z >= max_range, input data)"),
        "histograms": bound(
            [models_at + k + "[*]" for k in ("spread_hist_left_closed", "spread_hist_right_closed",
                                              "points_hist_left_closed", "points_hist_right_closed")],
            "a bin's value is a difference of two means over n readings of masses in [0, 1] (its PIT CDF at the "
            "bin's edges): (depth + 16) U each, numpy pairwise and ours left to right; an interval reading's mass "
            f"moves by at most 2 dF / (hi - lo), hi - lo >= {width:.3g} here; a point keeps its bin (generate.py "
            "checks that no point lies within rounding of an edge)",
            abs_=hist),
        "moments": bound(
            [models_at + k for k in ("spread_expected_value", "spread_variance", "spread_alpha_score")],
            "means over n readings of (lo + hi) / 2 and (lo^2 + lo hi + hi^2) / 3 (derivatives at most 1 in each "
            "bound, which err by dF) and a variance from them (x 2 for the square): absolute, values in [0, 1]",
            abs_=moments),
    }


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
    tol = scores_bounds(data, models)
    functions = ["probability.PitFcstAtObs (pit_uniform_endpoints, hist_values, expected_value, variance, alpha_score)"]
    return fixture("scores", functions, conventions, tol, data, {"models": models})


# --------------------------------------------------------------------------- 6. uncertainty-toolbox


def uct_bounds(data, grids):
    """Bounds of the Gaussian calibration fixture; checks that no standardized residual
    lies within rounding of a level's quantile, so every count is the same everywhere."""
    from scipy import stats

    pairs = np.array(data["eval"], dtype=float)
    r = (pairs[:, 0] - pairs[:, 1]) / data["sigma"]
    n = len(r)
    k = max(len(g["exp_proportions"]) for g in grids)
    margin = np.inf
    for g in grids:
        p = np.asarray(g["exp_proportions"])
        cuts = stats.norm.ppf(p) if g["prop_type"] == "quantile" else np.concatenate(
            [stats.norm.ppf(0.5 - p / 2), stats.norm.ppf(0.5 + p / 2)])
        cuts = cuts[np.isfinite(cuts)]
        margin = min(margin, float(np.min(np.abs(r[:, None] - cuts[None, :]))))
    if margin <= 1e-9:
        raise SystemExit(f"uncertainty-toolbox: a residual lies within {margin:.1e} of a level's quantile")
    terms = 0.5 * np.log(2 * np.pi * data["sigma"] ** 2) + 0.5 * r**2
    mean_abs = float(np.mean(np.abs(terms)))
    grid_err = (pairwise_depth(k) + TERM_OPS) * U + (k - 1 + TERM_OPS) * U
    return {
        "grid": exact(["grids[*].num_bins", "grids[*].prop_type", "grids[*].exp_proportions[*]"],
                      "the grid: linspace(0, 1, num_bins), one multiply and add per level, correctly rounded"),
        "proportions": exact(
            ["grids[*].obs_proportions[*]"],
            "a count over n: generate.py checks that every standardized residual lies more than 1e-9 from every "
            "level's normal quantile (far beyond the few ulps either side computes them to), so no count moves"),
        "mace, rmsce": bound(
            ["grids[*].mace", "grids[*].rmsce"],
            "means over the grid's k levels of |obs - p| (or its square, then a root) with exact obs and p: "
            "(depth + 16) U relative, numpy pairwise plus ours left to right",
            rel=grid_err),
        "miscalibration_area": bound(
            ["grids[*].miscalibration_area"],
            "recorded only: a sum over k trapezoids of areas in [0, 1], absolute (depth + 16) U per side, four "
            "operations a trapezoid", abs_=4 * 2 * grid_err),
        "nll": bound(
            ["nll_gaussian"],
            "the mean over n readings of log(2 pi sigma^2) / 2 + r^2 / 2: (depth + 16) U of the terms' mean "
            "magnitude for each implementation (numpy pairwise, ours left to right)",
            abs_=((pairwise_depth(n) + TERM_OPS) * U + (n - 1 + TERM_OPS) * U) * mean_abs),
    }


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
    tol = uct_bounds(data, grids)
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
    ap.add_argument("--data", required=True, help="directory written by the bench-data binary (inloop-bench)")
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
