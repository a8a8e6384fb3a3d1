"""The peers' speed on the engine's benchmark work, same data (bench_data.json).

    python bench/peers.py --data DIR [--out FILE] [--quick] [--only a,b,...]

DIR is written by `cargo run --release -p inloop-bench --bin bench-data -- DIR`; use
bench/run.sh, which also installs the pinned peers (bench/requirements.txt). Every peer
computation is first checked against the engine's answer on the same data (stated
tolerance, recorded in the output as "check"), then timed: a warm-up call, then `repeats`
batches of `calls` calls each; per-call time = batch time / calls; the JSON reports the
median, min and max over the batches (the same statistic as the kernels bench's table).

Work items (the ids match the rows of the report and of the Rust timing plan):
  a  ESS from 1e5 log-weights                 particles.resampling.essl
  b  ESS + soft resampling, N = 1e5, lambda .5 numpy + particles.resampling.systematic
  c  calibrate 1200 readings                  numpy/scipy (beam mixture, Gaussian); uncertainty-toolbox
  d  EM, 4000 readings, 40 iterations         numpy (our generalized EM, vectorized)
  e  Kalman evidence + gradient, T = 1500      statsmodels loglike + score
  f  evidence training, 12000 epochs x 1500    dynamax fit_sgd; statsmodels fit (L-BFGS)
"""

import argparse
import datetime
import importlib.metadata as md
import json
import math
import os
import platform
import statistics
import sys
import time
import warnings

import numpy as np
from scipy import special

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tests", "peers"))
import beam_ref  # noqa: E402
import peer_models  # noqa: E402

N_BINS = 15
EDGES = np.arange(N_BINS + 1) / N_BINS  # b / 15, as the engine computes its edges


def rel(a, b):
    a, b = float(a), float(b)
    if a == b:
        return 0.0
    if a == 0.0 or b == 0.0:
        return abs(a - b)
    return abs(a - b) / max(abs(a), abs(b))


def worst_rel(xs, ys):
    return max((rel(x, y) for x, y in zip(np.ravel(xs), np.ravel(ys))), default=0.0)


def timed(fn, repeats, min_batch=0.05, calls=None):
    """Median / min / max per-call seconds over `repeats` batches after one warm-up."""
    t = time.perf_counter()
    fn()
    first = time.perf_counter() - t
    if calls is None:
        calls = max(1, int(min_batch / max(first, 1e-7)))
    per_call = []
    for _ in range(repeats):
        t = time.perf_counter()
        for _ in range(calls):
            fn()
        per_call.append((time.perf_counter() - t) / calls)
    return {
        "median_s": statistics.median(per_call),
        "min_s": min(per_call),
        "max_s": max(per_call),
        "repeats": repeats,
        "calls_per_repeat": calls,
        "first_call_s": first,
    }


# --------------------------------------------------------------------------- numpy versions


def calibrate_beam_numpy(b, z_star, z, u):
    """Our calibrate box, vectorized: randomized PIT from the closed-form CDF and atom,
    reliability counts #{v <= b/B}, ECE, max gap, NLL, histogram [k/B, (k+1)/B) (last
    closed, numpy.histogram's own convention) and its chi-square."""
    cdf = b.cdf_closed(z, z_star)
    atom = b.atom_closed(z)
    lower = cdf - atom
    v = np.clip(lower + u * (cdf - lower), 0.0, 1.0)
    return grade(v, b.log_density_closed(z, z_star))


def calibrate_gauss_numpy(sigma, z_star, z, u):
    x = (z - z_star) / sigma
    v = special.ndtr(x)  # no atom: the uniforms do not move v
    log_density = -0.5 * x * x - math.log(sigma) - 0.5 * math.log(2.0 * math.pi)
    return grade(v, np.maximum(log_density, math.log(1e-12)))


def grade(v, log_density):
    n = v.size
    counts = np.searchsorted(np.sort(v), EDGES[1:], side="right")
    gaps = np.abs(counts / n - EDGES[1:])
    hist = np.histogram(v, bins=EDGES)[0]
    expected = n / N_BINS
    return {
        "ece": float(gaps.mean()),
        "max_calibration_error": float(gaps.max()),
        "nll": float(-log_density.mean()),
        "pit_chi2": float(np.sum((hist - expected) ** 2 / expected)),
        "pit_histogram": [int(c) for c in hist],
        "coverage_counts": [int(c) for c in counts],
    }


INV_PHI = 0.6180339887498949
PARAM_MIN, PARAM_MAX = 1e-9, 1e9
TINY = np.finfo(float).tiny


def golden_section_minimize(f, lo, hi, tol):
    """core/src/temperature.rs's golden section, step for step."""
    a, b = lo, hi
    c = b - INV_PHI * (b - a)
    d = a + INV_PHI * (b - a)
    fc, fd = f(c), f(d)
    steps = 0
    while b - a > tol and steps < 200:
        if fc < fd or math.isnan(fd):
            b, d, fd = d, c, fc
            c = b - INV_PHI * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + INV_PHI * (b - a)
            fd = f(d)
        steps += 1
    return c if (fc < fd or math.isnan(fd)) else d


def maximize_1d(q, previous, closed, down, up):
    lo = math.log(min(max(min(previous, closed) / down, PARAM_MIN), PARAM_MAX))
    hi = math.log(min(max(max(previous, closed) * up, PARAM_MIN), PARAM_MAX))
    t = golden_section_minimize(lambda t: -q(math.exp(t)), lo, hi, 1e-7)
    best, best_q = previous, q(previous)
    for cand in (closed, math.exp(t)):
        value = q(cand)
        if value > best_q:
            best, best_q = cand, value
    return best


def em_numpy(z_star, z, init, iterations):
    """A vectorized numpy version of learn_intrinsic_parameters (core/src/em.rs): E-step
    responsibilities from the documented densities; exact weights; sigma_hit and
    lambda_short by the same golden-section search on the truncation-aware expected
    complete-data log-likelihood, best of {previous, closed form, search}."""
    w = np.array([init["z_hit"], init["z_short"], init["z_max"], init["z_rand"]], dtype=float)
    w = w / w.sum()
    sigma, lam, m = float(init["sigma_hit"]), float(init["lambda_short"]), float(init["max_range"])
    zs = np.clip(z_star, 1e-9 * m, m)
    is_max = z >= m
    cont = ~is_max
    zc, zsc = z[cont], zs[cont]
    trace = []
    sqrt2pi = math.sqrt(2.0 * math.pi)
    for k in range(iterations + 1):
        z_hit, z_short, z_max, z_rand = w
        norm = special.ndtr((m - zsc) / sigma) - special.ndtr(-zsc / sigma)
        x = (zc - zsc) / sigma
        hit = z_hit * np.exp(-0.5 * x * x) / (sigma * sqrt2pi) / norm
        if z_short > 0.0:
            short = np.where(zc <= zsc, z_short * lam * np.exp(-lam * zc) / -np.expm1(-lam * zsc), 0.0)
        else:
            short = np.zeros_like(zc)
        rand = np.full_like(zc, z_rand / m)
        total = hit + short + rand
        ll = np.sum(np.log(np.maximum(total, 1e-12))) + is_max.sum() * math.log(max(z_max, 1e-12))
        trace.append(ll / z.size)
        if k == iterations:
            break
        ok = total > 0.0
        r_hit = np.where(ok, hit / np.where(ok, total, 1.0), 0.0)
        r_short = np.where(ok, short / np.where(ok, total, 1.0), 0.0)
        r_rand = np.where(ok, rand / np.where(ok, total, 1.0), 0.0)
        n_max = float(is_max.sum()) if z_max > 0.0 else 0.0
        used = n_max + ok.sum()
        R_hit, R_short, R_rand = r_hit.sum(), r_short.sum(), r_rand.sum()
        if R_hit > 0.0:
            sum_sq = np.sum(r_hit * (zc - zsc) ** 2)
            closed = min(max(math.sqrt(sum_sq / R_hit), PARAM_MIN), PARAM_MAX)

            def q_sigma(s):
                inv = 1.0 / (s * math.sqrt(2.0))
                nrm = 0.5 * (special.erf(zsc * inv) + special.erf((m - zsc) * inv))
                log_norm = np.sum(np.where(r_hit > 0.0, r_hit * np.log(np.maximum(nrm, TINY)), 0.0))
                return -sum_sq / (2.0 * s * s) - R_hit * math.log(s) - log_norm

            sigma_new = maximize_1d(q_sigma, sigma, closed, 2.0, 2.0)
        else:
            sigma_new = sigma
        if R_short > 0.0:
            sum_z = np.sum(r_short * zc)
            closed = R_short / sum_z if sum_z > 0.0 else PARAM_MAX
            closed = min(max(closed, PARAM_MIN), PARAM_MAX)

            def q_lambda(l):
                xs = l * zsc
                keep = (r_short > 0.0) & (xs < 40.0)
                log_norm = np.sum(np.where(keep, r_short * np.log(np.maximum(-np.expm1(-xs), TINY)), 0.0))
                return R_short * math.log(l) - l * sum_z - log_norm

            lam_new = maximize_1d(q_lambda, lam, closed, 4.0, 2.0)
        else:
            lam_new = lam
        w = np.array([R_hit, R_short, n_max, R_rand]) / used
        w = w / w.sum()
        sigma, lam = sigma_new, lam_new
    return {"z_hit": w[0], "z_short": w[1], "z_max": w[2], "z_rand": w[3], "sigma_hit": sigma,
            "lambda_short": lam, "max_range": m}, trace


# --------------------------------------------------------------------------- the work items


def item_a(data, reps):
    from particles import resampling as rs

    lw = np.array(data["ess"]["log_w"], dtype=float)
    check = {"peer_vs_ours_ess_rel": rel(rs.essl(lw), data["ess"]["ess"]), "tolerance": 1e-9}
    return [dict(id="a", work="ESS from 1e5 log-weights", peer="particles.resampling.essl",
                 ours_bench="  ESS from log-weights (1e5 exp)", check=check,
                 **timed(lambda: rs.essl(lw), reps))]


def item_b(data, reps):
    from particles import resampling as rs

    e = data["ess"]
    lw = np.array(e["log_w"], dtype=float)
    weights = rs.exp_and_normalise(lw)  # the bench's normalized weights
    M = weights.size
    lam = e["lambda"]
    states = np.arange(M, dtype=float)

    def soft(resample):
        ess = weights.sum() ** 2 / np.sum(weights * weights)
        total = weights.sum()
        w = weights / total
        q = lam * w + (1.0 - lam) / M
        A = resample(q)
        new_w = w[A] / q[A]
        return ess, states[A], new_w, 1.0 - lam * new_w.mean(), A

    u = 1.0 - e["comb_uniform"]
    _, _, _, transmission, A = soft(lambda q: np.asarray(peer_models.systematic_with(rs, q, u)))
    survivors = np.array(e["survivors"])
    check = {
        "indices_equal_ours_with_our_uniform": bool(np.array_equal(A, survivors)),
        "indices_differing": int(np.sum(A != survivors)),
        "transmission_rel": rel(transmission, e["transmission"]),
        "tolerance": "indices exact; transmission 1e-9",
    }
    rows = [dict(id="b", work="ESS + soft resampling (lambda 0.5), N = 1e5",
                 peer="numpy + particles.resampling.systematic", ours_bench="ESS + soft_resample, N = 1e5",
                 check=check, **timed(lambda: soft(lambda q: rs.systematic(q, M)), reps))]
    rows.append(dict(id="b.systematic", work="the comb alone, N = 1e5", peer="particles.resampling.systematic",
                     ours_bench="  soft_resample alone (includes the gather)",
                     **timed(lambda: rs.systematic(weights, M), reps)))
    rows.append(dict(id="b.ess", work="ESS from 1e5 weights", peer="numpy (sum w)^2 / sum w^2",
                     ours_bench="  ESS from weights",
                     **timed(lambda: weights.sum() ** 2 / np.sum(weights * weights), reps)))
    return rows


def item_c(data, reps):
    import uncertainty_toolbox as uct
    from uncertainty_toolbox import metrics_calibration as mc

    rows = []
    cb = data["calibrate_beam"]
    b = beam_ref.Beam(cb["model"])
    pairs = np.array(cb["eval"], dtype=float)
    zs, z = pairs[:, 0].copy(), pairs[:, 1].copy()
    u = np.array(cb["pit_uniforms"], dtype=float)
    got, want = calibrate_beam_numpy(b, zs, z, u), cb["report"]
    check = {
        "histogram_equal": got["pit_histogram"] == want["pit_histogram"],
        "coverage_equal": got["coverage_counts"] == want["coverage_counts"],
        "ece_rel": rel(got["ece"], want["ece"]),
        "pit_chi2_rel": rel(got["pit_chi2"], want["pit_chi2"]),
        "mean_nll_rel": rel(got["nll"], want["nll"]),
        "tolerance": "counts exact; ECE, chi2 1e-12; NLL 1e-9",
    }
    rows.append(dict(id="c.beam", work="calibrate 1200 beam readings (true sensor)",
                     peer="numpy + scipy.special (vectorized calibrate box)",
                     ours_bench="calibrate, 1200 beams, BeamModel", check=check,
                     **timed(lambda: calibrate_beam_numpy(b, zs, z, u), reps)))

    cg = data["calibrate_gauss"]
    sigma = cg["sigma"]
    pairs = np.array(cg["eval"], dtype=float)
    gzs, gz = pairs[:, 0].copy(), pairs[:, 1].copy()
    gu = np.array(cg["pit_uniforms"], dtype=float)
    got, want = calibrate_gauss_numpy(sigma, gzs, gz, gu), cg["report"]
    check = {
        "histogram_equal": got["pit_histogram"] == want["pit_histogram"],
        "coverage_equal": got["coverage_counts"] == want["coverage_counts"],
        "ece_rel": rel(got["ece"], want["ece"]),
        "mean_nll_rel": rel(got["nll"], want["nll"]),
        "tolerance": "counts exact; ECE 1e-12; NLL 1e-9",
    }
    rows.append(dict(id="c.gauss", work="calibrate 1200 Gaussian forecasts", peer="numpy + scipy.special",
                     ours_bench="(none yet) calibrate, 1200 forecasts, GaussianModel", check=check,
                     **timed(lambda: calibrate_gauss_numpy(sigma, gzs, gz, gu), reps)))

    std = np.full_like(gzs, sigma)

    def uct_metrics(vectorized):
        mace = mc.mean_absolute_calibration_error(gzs, std, gz, num_bins=N_BINS + 1, vectorized=vectorized,
                                                  prop_type="quantile")
        rmsce = mc.root_mean_squared_calibration_error(gzs, std, gz, num_bins=N_BINS + 1,
                                                       vectorized=vectorized, prop_type="quantile")
        nll = uct.metrics_scoring_rule.nll_gaussian(gzs, std, gz)
        return mace, rmsce, nll

    mace, _, nll = uct_metrics(True)
    check = {"mace_vs_ece_15_16_rel": rel(mace, want["ece"] * 15.0 / 16.0), "nll_rel": rel(nll, want["nll"]),
             "note": "MACE over linspace(0, 1, 16) = 15/16 of our ECE (its extra level p = 0 has gap 0; its "
                     "reflected PIT leaves the average unchanged on a symmetric grid)", "tolerance": 1e-9}
    for vec in (True, False):
        rows.append(dict(id="c.uct" + ("" if vec else ".loops"),
                         work="MACE + RMSCE (16 levels) + NLL, 1200 Gaussian forecasts",
                         peer=f"uncertainty-toolbox (vectorized={vec})",
                         ours_bench="(none yet) calibrate, 1200 forecasts, GaussianModel",
                         check=check, **timed(lambda: uct_metrics(vec), reps)))
    return rows


def item_d(data, reps):
    em = data["em"]
    pairs = np.array(em["train"], dtype=float)
    zs, z = pairs[:, 0].copy(), pairs[:, 1].copy()
    iters = em["iterations"]
    rows = []
    for run in em["runs"]:
        fit, trace = em_numpy(zs, z, run["init"], iters)
        ours = run["fit"]
        params = ("z_hit", "z_short", "z_max", "z_rand", "sigma_hit", "lambda_short")
        check = {
            "trace_worst_rel": worst_rel(trace, run["mean_log_likelihood"]),
            "params_worst_rel": max(rel(fit[p], ours[p]) for p in params),
            "sigma_hit": [fit["sigma_hit"], ours["sigma_hit"]],
            "tolerance": "trace 1e-7, parameters 1e-6: the 1-D searches stop at a 1e-7 bracket in log space, "
                     "and rounding differences of the vectorized sums can flip their last comparisons",
        }
        init = run["init"]
        rows.append(dict(id="d" + ("" if run["init"]["name"] == "book_hand_tuned" else ".short"),
                         work=f"EM, {z.size} readings, {iters} iterations, from {init['name']}",
                         peer="numpy + scipy.special (vectorized generalized EM)",
                         ours_bench="(none yet) learn_intrinsic_parameters, 4000 readings, 40 iterations",
                         check=check, **timed(lambda: em_numpy(zs, z, init, iters), reps, calls=1)))
    return rows


def kf_case(data):
    k = data["kf"]
    case = {key: float(k[key]) for key in ("a", "b", "mu0", "sigma0")}
    return {**case, "u": k["u"], "z": k["z"]}


def item_e(data, reps):
    Prepended, KnownFirst = peer_models.statsmodels_models()
    k = data["kf"]
    m = Prepended(kf_case(data))
    mh = KnownFirst(kf_case(data))
    th = np.array(k["theta0"])
    ll, score = m.loglike(th), m.score(th)
    check = {"loss_rel": rel(-ll, k["loss"]), "grad_worst_rel": worst_rel(-score, k["grad"]), "tolerance": 1e-9}
    rows = [dict(id="e", work="Kalman evidence + gradient, T = 1500", peer="statsmodels loglike + score (complex step)",
                 ours_bench="loss_and_grad, evidence, T = 1500", check=check,
                 **timed(lambda: (m.loglike(th), m.score(th)), reps))]
    rows.append(dict(id="e.loglike", work="Kalman evidence alone, T = 1500", peer="statsmodels loglike",
                     ours_bench="(loss_and_grad computes both)", **timed(lambda: m.loglike(th), reps)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        sh = mh.score(th, method="harvey")
        rows.append(dict(id="e.harvey", work="Kalman evidence + gradient, T = 1500",
                         peer="statsmodels loglike + score (method='harvey')",
                         ours_bench="loss_and_grad, evidence, T = 1500",
                         check={"grad_worst_rel": worst_rel(-sh, k["grad"]), "tolerance": 1e-9},
                         **timed(lambda: (mh.loglike(th), mh.score(th, method="harvey")), reps)))
    return rows


def item_f(data, reps, quick):
    k = data["kf"]
    rows = []
    try:
        import jax

        jax.config.update("jax_enable_x64", True)
        import jax.numpy as jnp
        import optax
        from dynamax.linear_gaussian_ssm import LinearGaussianSSM
    except Exception as err:  # an optional peer: recorded, not fatal
        rows.append(dict(id="f.dynamax", work="evidence training", peer="dynamax fit_sgd",
                         skipped=f"dynamax/jax not importable: {err!r}"))
    else:
        z = jnp.array(k["z"])[:, None]
        u = jnp.array(k["u"])[:, None]
        a, b, mu0, s0 = (float(k[key]) for key in ("a", "b", "mu0", "sigma0"))  # JSON may hold ints
        r0, q0 = math.exp(k["theta0"][0]), math.exp(k["theta0"][1])
        model = LinearGaussianSSM(state_dim=1, emission_dim=1, input_dim=1)
        params, props = model.initialize(
            initial_mean=jnp.array([a * mu0 + b * k["u"][0]]),
            initial_covariance=jnp.array([[a * a * s0 * s0 + r0]]),
            dynamics_weights=jnp.array([[a]]),
            dynamics_input_weights=jnp.array([[b]]),
            dynamics_covariance=jnp.array([[r0]]),
            emission_weights=jnp.array([[1.0]]),
            emission_input_weights=jnp.array([[0.0]]),
            emission_covariance=jnp.array([[q0]]),
        )
        for group in (props.initial, props.dynamics, props.emissions):
            for name in group._fields:
                getattr(group, name).trainable = False
        props.dynamics.cov.trainable = True
        props.emissions.cov.trainable = True
        # Its covariances are exp(2 x) (RealToPSDBijector on 1x1), so x = theta / 2, and its
        # loss is the mean over T: sgd(lr_ours * T / 4) takes our steps in theta.
        lr = k["lr"] * len(k["z"]) / 4.0

        def fit(n):
            return model.fit_sgd(params, props, z, inputs=u, optimizer=optax.sgd(lr), num_epochs=n)

        # fit_sgd jits a fresh closure on every call, so a call costs a compilation plus its
        # epochs: the per-epoch time is the difference of two epoch counts over the extra
        # epochs. Our answers at the same epoch counts are in "checkpoints".
        short, long_ = 1, 200 if not quick else 40
        fitted, losses = fit(long_)
        theta = [math.log(float(fitted.dynamics.cov[0, 0])), math.log(float(fitted.emissions.cov[0, 0]))]
        ours = {c["epochs"]: c["theta"] for c in k["checkpoints"]}
        check = {
            "epochs": long_,
            "theta_after": theta,
            "ours_theta_after": ours.get(long_),
            "theta_worst_rel_vs_ours": worst_rel(theta, ours[long_]) if long_ in ours else None,
            "first_loss_rel": rel(float(losses[0]) * len(k["z"]), k["loss"]),
            "note": "sgd(lr T / 4) on its mean loss and its x = log(cov)/2 is our step in theta, except that "
                    "dynamax's initial covariance is a separate (here fixed) parameter, not tied to r",
        }
        t_short = timed(lambda: fit(short), reps, calls=1)
        t_long = timed(lambda: fit(long_), reps, calls=1)
        per_epoch = [(t_long[key] - t_short[key]) / (long_ - short) for key in ("median_s", "min_s", "max_s")]
        target = k["epochs"]
        rows.append(dict(id="f.dynamax.epoch", work="one evidence SGD epoch, T = 1500",
                         peer=f"dynamax fit_sgd (jax {md.version('jax')}, x64, CPU), per epoch",
                         ours_bench="(none yet) DiffKf1d::train, evidence, 12000 epochs x T = 1500 (per epoch)",
                         check=check, median_s=per_epoch[0], min_s=min(per_epoch), max_s=max(per_epoch),
                         repeats=reps, calls_per_repeat=1,
                         method=f"(fit_sgd({long_}) - fit_sgd({short})) / {long_ - short}, medians over {reps}",
                         fit_short=t_short, fit_long=t_long))
        rows.append(dict(id="f.dynamax", work=f"evidence training, {target} epochs x T = 1500, SGD",
                         peer="dynamax fit_sgd, EXTRAPOLATED: compile + 12000 x per-epoch",
                         ours_bench="(none yet) DiffKf1d::train, evidence, 12000 epochs x T = 1500",
                         extrapolated=True, median_s=t_short["median_s"] + (target - 1) * per_epoch[0],
                         min_s=t_short["min_s"] + (target - 1) * min(per_epoch),
                         max_s=t_short["max_s"] + (target - 1) * max(per_epoch), repeats=reps, calls_per_repeat=1))
    Prepended, _ = peer_models.statsmodels_models()
    m = Prepended(kf_case(data))
    th0 = np.array(k["theta0"])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        res = m.fit(start_params=th0, disp=False)
        check = {"theta_mle": [float(x) for x in res.params], "ours_theta_after_12000": k["theta_trained"],
                 "iterations": int(res.mle_retvals.get("iterations", -1)),
                 "function_calls": int(res.mle_retvals.get("fcalls", -1)),
                 "note": "L-BFGS to the maximum-likelihood point: a different algorithm, not 12000 SGD steps"}
        rows.append(dict(id="f.statsmodels", work="evidence training to convergence, T = 1500",
                         peer="statsmodels MLEModel.fit (L-BFGS, complex-step score)",
                         ours_bench="(none yet) DiffKf1d::train, evidence, 12000 epochs x T = 1500",
                         check=check, **timed(lambda: m.fit(start_params=th0, disp=False), reps, calls=1)))
    return rows


# --------------------------------------------------------------------------- environment


def numpy_simd():
    """numpy's SIMD dispatch on this machine, as `numpy.show_runtime()` prints it: the
    baseline it was compiled for, and which of its dispatch targets the CPU has ("found")
    or lacks ("not found"). numpy 1.26's float64 `exp` and `log` loops exist only for
    AVX512F, so whether that target is found decides the peers' speed on every row that
    takes a logarithm or an exponential."""
    try:
        from numpy.core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__
    except ImportError:  # informational only
        return None
    return {
        "baseline": list(__cpu_baseline__),
        "found": [f for f in __cpu_dispatch__ if __cpu_features__.get(f)],
        "not_found": [f for f in __cpu_dispatch__ if not __cpu_features__.get(f)],
    }


def environment():
    cpu = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    pkgs = {}
    for p in ("numpy", "scipy", "statsmodels", "particles", "numba", "scores", "uncertainty-toolbox", "filterpy",
              "jax", "jaxlib", "dynamax", "optax"):
        try:
            pkgs[p] = md.version(p)
        except md.PackageNotFoundError:
            pkgs[p] = None
    env = {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "cpu_model": cpu,
        "logical_cpus": os.cpu_count(),
        "packages": pkgs,
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
        "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE"),
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }
    env["numpy_simd"] = numpy_simd()
    try:
        import threadpoolctl

        env["blas"] = [
            {k: i.get(k) for k in ("internal_api", "version", "architecture", "num_threads")}
            for i in threadpoolctl.threadpool_info()
        ]
    except Exception:  # informational only
        pass
    return env


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", required=True, help="directory written by the bench-data binary (inloop-bench)")
    ap.add_argument("--out", default=None, help="JSON output (default: DATA/../peers-bench.json)")
    ap.add_argument("--quick", action="store_true", help="few repeats, fewer dynamax epochs")
    ap.add_argument("--only", default="", help="comma-separated items (a,b,c,d,e,f)")
    args = ap.parse_args()
    with open(os.path.join(args.data, "bench_data.json")) as f:
        data = json.load(f)
    only = {s for s in args.only.split(",") if s}
    fast, em_reps, train_reps = (5, 2, 1) if args.quick else (21, 7, 3)
    plan = [
        ("a", lambda: item_a(data, fast)),
        ("b", lambda: item_b(data, fast)),
        ("c", lambda: item_c(data, fast)),
        ("d", lambda: item_d(data, em_reps)),
        ("e", lambda: item_e(data, fast)),
        ("f", lambda: item_f(data, train_reps, args.quick)),
    ]
    rows = []
    for key, run in plan:
        if only and key not in only:
            continue
        t = time.perf_counter()
        print(f"item {key} ...", flush=True)
        load_before = os.getloadavg()
        for row in run():
            row["loadavg_1_5_15_before"] = [round(x, 2) for x in load_before]
            row["loadavg_1_5_15_after"] = [round(x, 2) for x in os.getloadavg()]
            rows.append(row)
            if "median_s" in row:
                print(f"  {row['id']:<14} {row['peer'][:58]:<58} median {row['median_s'] * 1e3:10.3f} ms "
                      f"(min {row['min_s'] * 1e3:.3f}, max {row['max_s'] * 1e3:.3f}, {row['repeats']} x "
                      f"{row['calls_per_repeat']})", flush=True)
            else:
                print(f"  {row['id']:<14} skipped: {row.get('skipped')}", flush=True)
            if "check" in row:
                print(f"  {'':<14} check {json.dumps(row['check'])[:200]}", flush=True)
        print(f"  ({time.perf_counter() - t:.0f} s)", flush=True)
    out = args.out or os.path.join(os.path.dirname(os.path.abspath(args.data)), "peers-bench.json")
    doc = {"format": "inloop-peers-bench-v1", "quick": args.quick, "environment": environment(), "rows": rows}
    with open(out, "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
