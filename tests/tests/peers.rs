//! Agreement with independent peers: statsmodels, filterpy, scipy, particles, scores and
//! uncertainty-toolbox computed reference values on the engine's own data
//! (`tests/peers/generate.py`, pinned by `tests/peers/requirements.txt`, regenerated and
//! diffed by `tests/peers/run.sh`); this test recomputes every value with the engine and
//! holds each to the bound the fixture states beside it, with its reason, from the
//! numerics of how the value is computed (`tests/peers/bounds.py`: rounding of sums and
//! recursions, finite differences' steps); the same bounds judge a regenerated fixture
//! against the committed one. Each fixture's worst difference is printed as a share of its
//! bound (`cargo test --test peers -- --nocapture`).
//!
//! Every convention that differs between a peer and the engine is listed in the fixture's
//! "conventions" and tested here by name. The fixtures' inputs are the engine's datasets
//! (`inloop_bench::datasets`): a fixture whose inputs are no
//! longer what the engine generates fails as stale.

use inloop_bench::datasets;

// Every engine name this test uses comes through the datasets' one list.
use datasets::engine::{
    calibrate, ess_from_log_weights, low_variance_resample, randomized_pit, soft_resample,
    BeamModel, BeamParams, DiffKf1d, DkfLoss, GaussianModel, ObservationModel, Particle, Rng,
    TrajLog1d, N_BINS,
};
use serde_json::Value;

const LN_2PI: f64 = 1.837_877_066_409_345_5;

// ------------------------------------------------------------------ reading fixtures

fn fixture(name: &str) -> Value {
    let path = format!("{}/peers/fixtures/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{path}: {e} (regenerate with tests/peers/run.sh --update)"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn num(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("expected a number, got {v}"))
}

/// A number, with JSON `null` read as `-inf` (the one non-finite input: a log-weight).
fn num_or_neg_inf(v: &Value) -> f64 {
    if v.is_null() {
        f64::NEG_INFINITY
    } else {
        num(v)
    }
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("expected an array, got {v}"))
        .iter()
        .map(num)
        .collect()
}

fn ints(v: &Value) -> Vec<usize> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_u64().expect("an integer") as usize)
        .collect()
}

fn text(v: &Value) -> &str {
    v.as_str()
        .unwrap_or_else(|| panic!("expected a string, got {v}"))
}

fn pairs(v: &Value) -> Vec<(f64, f64)> {
    v.as_array()
        .expect("an array of pairs")
        .iter()
        .map(|p| (num(&p[0]), num(&p[1])))
        .collect()
}

fn beam(v: &Value) -> BeamModel {
    // from_normalized, not BeamModel::new: the exact exported bits, not renormalized.
    BeamModel::from_normalized(
        BeamParams {
            z_hit: num(&v["z_hit"]),
            z_short: num(&v["z_short"]),
            z_max: num(&v["z_max"]),
            z_rand: num(&v["z_rand"]),
            sigma_hit: num(&v["sigma_hit"]),
            lambda_short: num(&v["lambda_short"]),
        },
        num(&v["max_range"]),
    )
    .unwrap_or_else(|| panic!("not a beam model: {v}"))
}

fn traj(case: &Value) -> TrajLog1d {
    TrajLog1d {
        a: num(&case["a"]),
        b: num(&case["b"]),
        u: nums(&case["u"]),
        z: nums(&case["z"]),
        x: Vec::new(),
        mu0: num(&case["mu0"]),
        sigma0: num(&case["sigma0"]),
    }
}

/// JSON equality with numbers compared as f64 (Python writes 8.0 where Rust writes 8).
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => x.as_f64() == y.as_f64(),
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
        }
        _ => a == b,
    }
}

/// The fixture's inputs must be what the engine generates today.
fn assert_fresh(name: &str, fx: &Value, generated: String) {
    let now: Value = serde_json::from_str(&generated).expect("the datasets write JSON");
    assert!(
        same(&fx["input"], &now),
        "{name}: the fixture's input is not what bench/src/datasets.rs generates \
         now; regenerate the fixtures with tests/peers/run.sh --update"
    );
    assert_eq!(text(&fx["format"]), "inloop-peers-fixture-v1", "{name}");
}

// ------------------------------------------------------------------ comparing

/// The bound a fixture states for a value (tests/peers/bounds.py): two numbers agree when
/// |a - b| <= max(rel * max(|a|, |b|), abs). The fixture says why beside it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Bound {
    rel: f64,
    abs: f64,
}

impl Bound {
    /// An identity of our own numbers (not a peer's): a mean over at most 100 levels in two
    /// orders, within 2 (100 + 16) U < 1e-13 relative.
    const OWN_IDENTITY: Bound = Bound {
        rel: 1e-13,
        abs: 0.0,
    };

    fn allowed(self, a: f64, b: f64) -> f64 {
        (self.rel * a.abs().max(b.abs())).max(self.abs)
    }

    /// The bound scaled by `k`: `k` values each within it, added.
    fn times(self, k: f64) -> Bound {
        Bound {
            rel: self.rel * k,
            abs: self.abs * k,
        }
    }
}

/// Whether a reference path matches a bound's place pattern, `[*]` standing for any index.
fn path_matches(pattern: &str, path: &str) -> bool {
    let (p, q): (Vec<&str>, Vec<&str>) = (pattern.split('[').collect(), path.split('[').collect());
    p.len() == q.len()
        && p.iter().zip(&q).all(|(a, b)| match a.strip_prefix("*]") {
            Some(rest) => b.split_once(']').is_some_and(|(index, tail)| {
                !index.is_empty() && index.bytes().all(|c| c.is_ascii_digit()) && tail == rest
            }),
            None => a == b,
        })
}

/// The one bound of `fx` whose places cover `path` (a reference value's path, or a derived
/// comparison's `derived.` name).
fn bound_at(fx: &Value, path: &str) -> Bound {
    let table = fx["tolerance"].as_object().expect("a tolerance table");
    let hits: Vec<(&String, &Value)> = table
        .iter()
        .filter(|(_, b)| {
            b["at"]
                .as_array()
                .expect("a bound's places")
                .iter()
                .any(|a| path_matches(text(a), path))
        })
        .collect();
    assert_eq!(
        hits.len(),
        1,
        "{path}: {} bounds cover it in the fixture (regenerate with tests/peers/run.sh --update)",
        hits.len()
    );
    let b = hits[0].1;
    assert!(
        !text(&b["why"]).is_empty(),
        "bound {} states no reason",
        hits[0].0
    );
    Bound {
        rel: num(&b["rel"]),
        abs: num(&b["abs"]),
    }
}

/// One quantity of one fixture: the worst difference seen as a share of its bound, and where.
struct Tally {
    what: String,
    worst: f64,
    at: String,
    count: usize,
    failures: Vec<String>,
}

/// Every quantity of one fixture, printed and asserted at the end.
struct Report {
    fixture: &'static str,
    tallies: Vec<Tally>,
}

impl Report {
    fn new(fixture: &'static str) -> Report {
        Report {
            fixture,
            tallies: Vec::new(),
        }
    }

    fn tally(&mut self, what: &str) -> &mut Tally {
        if let Some(i) = self.tallies.iter().position(|t| t.what == what) {
            return &mut self.tallies[i];
        }
        self.tallies.push(Tally {
            what: what.to_string(),
            worst: 0.0,
            at: String::from("-"),
            count: 0,
            failures: Vec::new(),
        });
        self.tallies.last_mut().expect("just pushed")
    }

    /// Records one comparison of `ours` against `peer` under `bound`.
    fn close(&mut self, what: &str, bound: Bound, at: impl Fn() -> String, ours: f64, peer: f64) {
        let t = self.tally(what);
        let d = (ours - peer).abs();
        let allowed = bound.allowed(ours, peer);
        let share = if d == 0.0 { 0.0 } else { d / allowed };
        t.count += 1;
        if share > t.worst || share.is_nan() {
            t.worst = share;
            t.at = at();
        }
        // NaN is never within a bound.
        if d > allowed || d.is_nan() {
            t.failures.push(format!(
                "{what} at {}: ours {ours:e}, peer {peer:e}, difference {d:.2e} over its bound {allowed:.2e} \
                 (rel {:.1e}, abs {:.1e})",
                at(),
                bound.rel,
                bound.abs
            ));
        }
    }

    /// Records an exact comparison (indices, counts) as share 0 or infinity.
    fn exact<T: PartialEq + std::fmt::Debug>(
        &mut self,
        what: &str,
        at: impl Fn() -> String,
        ours: T,
        peer: T,
    ) {
        let t = self.tally(what);
        t.count += 1;
        if ours != peer {
            t.worst = f64::INFINITY;
            t.at = at();
            t.failures
                .push(format!("{what} at {}: ours {ours:?}, peer {peer:?}", at()));
        }
    }

    /// A property of ours or the peer's that a convention states.
    fn holds(&mut self, what: &str, at: impl Fn() -> String, ok: bool) {
        self.exact(what, at, ok, true);
    }

    fn finish(self) {
        let mut failures = Vec::new();
        let worst = self.tallies.iter().map(|t| t.worst).fold(0.0, f64::max);
        println!(
            "peers {}: the worst difference is {worst:.2e} of its bound (each value held to the bound its fixture \
             states with the reason)",
            self.fixture
        );
        for t in &self.tallies {
            println!(
                "  {:<48} worst {:<9.2e} of its bound  n {:<6} at {}",
                t.what, t.worst, t.count, t.at
            );
            failures.extend(t.failures.iter().take(5).cloned());
        }
        assert!(
            failures.is_empty(),
            "{}: {} disagreements with the peer:\n{}",
            self.fixture,
            failures.len(),
            failures.join("\n")
        );
    }
}

// ------------------------------------------------------------------ 1. statsmodels

/// statsmodels' MLEModel.loglike and score of the scalar model against the evidence loss
/// and its exact gradient. Ours is -loglike and -score (sign convention); statsmodels'
/// params are our (log r, log q) (parameter convention); the two initial-state setups
/// ("loglike": statsmodels predicts x_1 from x_0 itself, after a missing observation;
/// "known first prediction": a_1, P_1 set by hand) must both agree (initial-state
/// convention). The complex-step and Harvey scores are held to 1e-9; finite differences
/// to what they can reach.
#[test]
fn statsmodels_loglike_and_score() {
    let name = "kf_statsmodels.json";
    let fx = fixture(name);
    assert_fresh(name, &fx, datasets::peers_kf_json());
    assert_eq!(text(&fx["peer"]["name"]), "statsmodels");
    let mut report = Report::new(name);
    for (ci, (case, reference)) in fx["input"]["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .zip(fx["reference"]["cases"].as_array().expect("cases"))
        .enumerate()
    {
        let log = traj(case);
        let case_name = text(&case["name"]);
        for (ri, row) in reference["rows"]
            .as_array()
            .expect("rows")
            .iter()
            .enumerate()
        {
            let place = |key: &str| format!("cases[{ci}].rows[{ri}].{key}");
            let theta = nums(&row["theta"]);
            let kf = DiffKf1d::new(theta[0], theta[1]).expect("finite theta");
            let (loss, d_log_r, d_log_q) = kf.loss_and_grad_unchecked(&log, DkfLoss::Evidence);
            let at = || format!("{case_name} theta ({:.4}, {:.4})", theta[0], theta[1]);
            for key in ["loglike", "loglike_known_first_prediction"] {
                report.close(key, bound_at(&fx, &place(key)), at, -loss, num(&row[key]));
            }
            for key in [
                "score_complex_step",
                "score_harvey",
                "score_centered_difference",
                "score_forward_difference",
            ] {
                let score = nums(&row[key]);
                let bound = |p: usize| bound_at(&fx, &format!("{}[{p}]", place(key)));
                report.close(key, bound(0), at, -d_log_r, score[0]);
                report.close(key, bound(1), at, -d_log_q, score[1]);
            }
        }
    }
    report.finish();
}

// ------------------------------------------------------------------ 2. filterpy

/// filterpy's KalmanFilter class against DiffKf1d::filter, step by step. Conventions: its
/// Q is our r and its R our q (naming); the class's log_likelihood is the innovation
/// likelihood N(z; mu_bar, S), whose sum is our -loss; the functional `update` scores z at
/// the POSTERIOR mean, N(z; mu, S), a different number, recomputed here from our filter.
#[test]
fn filterpy_filter_and_likelihood_conventions() {
    let name = "kf_filterpy.json";
    let fx = fixture(name);
    assert_fresh(name, &fx, datasets::peers_kf_json());
    assert_eq!(text(&fx["peer"]["name"]), "filterpy");
    let mut report = Report::new(name);
    for (ci, (case, reference)) in fx["input"]["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .zip(fx["reference"]["cases"].as_array().expect("cases"))
        .enumerate()
    {
        let log = traj(case);
        let case_name = text(&case["name"]);
        let theta = nums(&reference["theta"]);
        assert_eq!(theta, nums(&case["thetas"][0]), "{case_name}: first theta");
        let kf = DiffKf1d::new(theta[0], theta[1]).expect("finite theta");
        let steps = kf.filter(&log);
        let series = |key: &str| nums(&reference[key]);
        let (mean, variance) = (series("mean"), series("variance"));
        let (innovation, innovation_variance) =
            (series("innovation"), series("innovation_variance"));
        let (class_ll, functional_ll) = (
            series("class_log_likelihood"),
            series("functional_log_likelihood"),
        );
        assert_eq!(mean.len(), steps.len(), "{case_name}: steps");
        let (mut class_sum, mut functional_sum) = (0.0, 0.0);
        for (t, step) in steps.iter().enumerate() {
            let at = || format!("{case_name} step {}", t + 1);
            let tol = |key| bound_at(&fx, &format!("cases[{ci}].{key}[{t}]"));
            report.close("mean", tol("mean"), at, step.mean, mean[t]);
            report.close("variance", tol("variance"), at, step.variance, variance[t]);
            report.close(
                "innovation",
                tol("innovation"),
                at,
                step.innovation,
                innovation[t],
            );
            report.close(
                "innovation_variance",
                tol("innovation_variance"),
                at,
                step.innovation_variance,
                innovation_variance[t],
            );
            let s = step.innovation_variance;
            let innovation_ll = -0.5 * (LN_2PI + s.ln() + step.innovation * step.innovation / s);
            report.close(
                "class_log_likelihood = N(z; mu_bar, S)",
                tol("class_log_likelihood"),
                at,
                innovation_ll,
                class_ll[t],
            );
            let e = log.z[t] - step.mean;
            let posterior_ll = -0.5 * (LN_2PI + s.ln() + e * e / s);
            report.close(
                "functional_log_likelihood = N(z; mu, S)",
                tol("functional_log_likelihood"),
                at,
                posterior_ll,
                functional_ll[t],
            );
            class_sum += class_ll[t];
            functional_sum += functional_ll[t];
        }
        let (loss, _, _) = kf.loss_and_grad_unchecked(&log, DkfLoss::Evidence);
        let at = || case_name.to_string();
        report.close(
            "sum of class log_likelihood = -loss",
            bound_at(
                &fx,
                &format!("derived.cases[{ci}].class_log_likelihood_sum"),
            ),
            at,
            -loss,
            class_sum,
        );
        // The functional's number is not the evidence: scoring z at the posterior mean,
        // which has already moved toward z, makes it larger.
        report.holds(
            "functional sum exceeds the evidence by > 1 nat",
            at,
            functional_sum > -loss + 1.0,
        );
    }
    report.finish();
}

// ------------------------------------------------------------------ 3. scipy quad

/// The beam density written again in Python from beam.rs's docs and integrated with
/// scipy.integrate.quad, against our closed-form beam_cdf; the Python density against
/// exp(beam_log_density) pointwise; the atom exactly.
#[test]
fn scipy_integrated_beam_cdf() {
    let name = "beam_cdf_scipy.json";
    let fx = fixture(name);
    assert_fresh(name, &fx, datasets::peers_beam_json());
    assert_eq!(text(&fx["peer"]["name"]), "scipy");
    let mut report = Report::new(name);
    let mut worst_quad_error: f64 = 0.0;
    for (mi, (m, reference)) in fx["input"]["models"]
        .as_array()
        .expect("models")
        .iter()
        .zip(fx["reference"]["models"].as_array().expect("models"))
        .enumerate()
    {
        let model = beam(m);
        let model_name = text(&m["name"]);
        assert_eq!(model_name, text(&reference["name"]));
        for (ri, row) in reference["rows"]
            .as_array()
            .expect("rows")
            .iter()
            .enumerate()
        {
            let column = |c: usize| bound_at(&fx, &format!("models[{mi}].rows[{ri}][{c}]"));
            let r = nums(row);
            let (z_star, z, density, cdf, quad_error, atom) = (r[0], r[1], r[2], r[3], r[4], r[5]);
            let at = || format!("{model_name} z* = {z_star}, z = {z}");
            report.close(
                "density: exp(beam_log_density) vs Python",
                column(2),
                at,
                model.beam_log_density(z, z_star).exp(),
                density,
            );
            report.close(
                "CDF: beam_cdf vs quad",
                column(3),
                at,
                model.beam_cdf(z, z_star),
                cdf,
            );
            report.exact("atom", at, model.beam_atom(z, z_star), atom);
            worst_quad_error = worst_quad_error.max(quad_error / cdf.max(1e-300));
        }
    }
    println!("  (quad's own relative error estimate, worst: {worst_quad_error:.1e})");
    assert!(worst_quad_error < 1e-11, "quad did not converge");
    report.finish();
}

// ------------------------------------------------------------------ 4. particles

fn cloud(weights: &[f64]) -> Vec<Particle<usize>> {
    weights
        .iter()
        .enumerate()
        .map(|(state, &weight)| Particle { state, weight })
        .collect()
}

fn states(cloud: &[Particle<usize>]) -> Vec<usize> {
    cloud.iter().map(|p| p.state).collect()
}

/// `particles.resampling.essl` against ess_from_log_weights; its `systematic` with the
/// same offset (u = 1 - U, where our r = (1 - U)/M) against low_variance_resample and,
/// through q = lambda W + (1 - lambda)/M, against soft_resample, index for index; and the
/// comb's conventions at ties and at both ends of the offset's range.
#[test]
fn particles_ess_and_systematic_resampling() {
    let name = "resampling_particles.json";
    let fx = fixture(name);
    assert_fresh(name, &fx, datasets::peers_ess_json());
    assert_eq!(text(&fx["peer"]["name"]), "particles");
    let mut report = Report::new(name);
    let input = &fx["input"];
    let reference = &fx["reference"];
    for (si, (set, peer)) in input["sets"]
        .as_array()
        .expect("sets")
        .iter()
        .zip(reference["sets"].as_array().expect("sets"))
        .enumerate()
    {
        let place = |key: &str| bound_at(&fx, &format!("sets[{si}].{key}"));
        let set_name = text(&set["name"]);
        let at = || set_name.to_string();
        let log_w: Vec<f64> = set["log_w"]
            .as_array()
            .expect("log_w")
            .iter()
            .map(num_or_neg_inf)
            .collect();
        let ess = ess_from_log_weights(&log_w).expect("valid log-weights");
        report.close("ESS vs essl", place("essl"), at, ess, num(&peer["essl"]));
        report.close(
            "ESS vs Weights.ESS = 1 / sum W^2",
            place("weights_ess"),
            at,
            ess,
            num(&peer["weights_ess"]),
        );
        // The offset mapping: the peer's u is 1 - U, U our resampler's one draw.
        let (seed, uniform) = (
            set["comb_seed"].as_u64().expect("seed"),
            num(&set["comb_uniform"]),
        );
        report.exact(
            "u = 1 - U",
            at,
            (1.0 - uniform).to_bits(),
            num(&peer["u"]).to_bits(),
        );
        let weights = nums(&peer["W"]);
        let mut lv = cloud(&weights);
        low_variance_resample(&mut lv, &mut Rng::seed_from_u64(seed)).expect("valid cloud");
        report.exact(
            "low_variance_resample = systematic(W, M)",
            at,
            states(&lv),
            ints(&peer["systematic"]),
        );
        for (j, soft) in peer["soft"].as_array().expect("soft").iter().enumerate() {
            let lambda = num(&soft["lambda"]);
            let at = || format!("{set_name} lambda {lambda}");
            let mut out = cloud(&weights);
            let transmission = soft_resample(&mut out, lambda, &mut Rng::seed_from_u64(seed))
                .expect("valid cloud");
            report.exact(
                "soft_resample = systematic(q, M)",
                at,
                states(&out),
                ints(&soft["indices"]),
            );
            report.close(
                "soft_resample transmission",
                place(&format!("soft[{j}].transmission")),
                at,
                transmission,
                num(&soft["transmission"]),
            );
        }
    }

    // Ties: teeth 1..3 sit exactly on the cumulative masses of particles 0..2; both walks
    // are inclusive (>=), so both give [0, 0, 1, 2] (an exclusive walk: [0, 1, 2, 3]).
    let tie = &reference["tie"];
    let seed = input["tie"]["comb_seed"].as_u64().expect("seed");
    let mut out = cloud(&nums(&tie["W"]));
    low_variance_resample(&mut out, &mut Rng::seed_from_u64(seed)).expect("valid cloud");
    let at = || String::from("tie cloud");
    report.exact(
        "ties: ours = peer",
        at,
        states(&out),
        ints(&tie["systematic"]),
    );
    report.exact(
        "ties: inclusive [0, 0, 1, 2]",
        at,
        states(&out),
        vec![0, 0, 1, 2],
    );

    // u = 0, reachable only for the peer: its first tooth at 0 takes the zero-weight
    // particle 0; our r > 0 never does, whatever the seed.
    let zero_first = &reference["zero_first"];
    let at = || String::from("zero-weight first particle");
    report.holds(
        "u = 0: the peer picks the zero-weight particle",
        at,
        ints(&zero_first["systematic"])[0] == 0,
    );
    let weights = nums(&zero_first["W"]);
    let never = (0..2000u64).all(|seed| {
        let mut lv = cloud(&weights);
        low_variance_resample(&mut lv, &mut Rng::seed_from_u64(seed)).expect("valid");
        let mut soft = cloud(&weights);
        soft_resample(&mut soft, 1.0, &mut Rng::seed_from_u64(seed)).expect("valid");
        lv.iter().chain(&soft).all(|p| p.state != 0)
    });
    report.holds("r in (0, 1/M]: ours never picks it (2000 seeds)", at, never);

    // u = 1, reachable only for ours: with W = 0.1 x 10 the running sum rounds below 1, so
    // the peer's last tooth at 1.0 walks past the end (IndexError in its Python version);
    // ours keeps every particle exactly once at any offset.
    let past_end = &reference["past_end"];
    let at = || String::from("running sum below 1");
    report.holds(
        "u = 1: the peer runs past the end",
        at,
        text(&past_end["peer_py_func"]) == "IndexError" && num(&past_end["running_sum"]) < 1.0,
    );
    let weights = nums(&past_end["W"]);
    let kept = (0..2000u64).all(|seed| {
        let mut lv = cloud(&weights);
        low_variance_resample(&mut lv, &mut Rng::seed_from_u64(seed)).expect("valid");
        states(&lv) == (0..weights.len()).collect::<Vec<_>>()
    });
    report.holds("ours keeps each particle once (2000 seeds)", at, kept);
    report.finish();
}

// ------------------------------------------------------------------ 5. scores

/// The 15 edges b/15, computed as calibrate and numpy's arange(B)/B compute them.
fn edges() -> Vec<f64> {
    (0..=N_BINS).map(|b| b as f64 / N_BINS as f64).collect()
}

/// Mass of the PIT distribution U[lo, hi] (a point mass if lo = hi) in each bin: bins
/// [e_k, e_k+1) with the last closed (`left_closed`), or (e_k, e_k+1] with the first
/// closed. The uniform spread of scores' PIT, recomputed from our bounds.
fn spread_masses(lo: f64, hi: f64, left_closed: bool) -> Vec<f64> {
    let e = edges();
    let mut mass = vec![0.0; N_BINS];
    if hi > lo {
        for k in 0..N_BINS {
            let overlap = hi.min(e[k + 1]) - lo.max(e[k]);
            if overlap > 0.0 {
                mass[k] = overlap / (hi - lo);
            }
        }
    } else {
        let k = if left_closed {
            (0..N_BINS).rev().find(|&k| lo >= e[k]).unwrap_or(0)
        } else {
            (0..N_BINS).find(|&k| lo <= e[k + 1]).unwrap_or(N_BINS - 1)
        };
        mass[k] = 1.0;
    }
    mass
}

/// scores' PitFcstAtObs (the PIT as U[G(y-), G(y)]) against our randomized PIT on a model
/// with an atom: the bounds F(z^-) = cdf - atom and F(z) = cdf; our draw v on the exported
/// uniforms; our histogram and reliability counts against scores' histograms of point
/// masses at v (bin conventions: ours [k/B, (k+1)/B), last closed = right=False; our
/// coverage #{v <= b/B} = cumulative right=True); scores' uniform-spread histogram and
/// moments recomputed from our bounds; and our one randomized histogram against n times
/// the spread one, within five standard deviations of its exact binomial spread.
#[test]
fn scores_pit_with_point_masses() {
    let name = "pit_scores.json";
    let fx = fixture(name);
    assert_fresh(name, &fx, datasets::peers_pit_json());
    assert_eq!(text(&fx["peer"]["name"]), "scores");
    let mut report = Report::new(name);
    let input = &fx["input"];
    let eval = pairs(&input["eval"]);
    let seed = input["pit_seed"].as_u64().expect("seed");
    let n = eval.len() as f64;
    for (mi, (m, peer)) in input["models"]
        .as_array()
        .expect("models")
        .iter()
        .zip(fx["reference"]["models"].as_array().expect("models"))
        .enumerate()
    {
        let place = |key: &str| bound_at(&fx, &format!("models[{mi}].{key}"));
        let model = beam(m);
        let model_name = text(&m["name"]);
        let (lower, upper, v_peer) = (nums(&peer["lower"]), nums(&peer["upper"]), nums(&peer["v"]));
        let mut rng = Rng::seed_from_u64(seed);
        let (mut spread_left, mut spread_right) = ([0.0; N_BINS], [0.0; N_BINS]);
        let mut variance_of_counts = [0.0; N_BINS];
        let (mut mean_mid, mut mean_sq, mut atoms) = (0.0, 0.0, 0usize);
        for (i, &(z_star, z)) in eval.iter().enumerate() {
            let at = || format!("{model_name} reading {i} (z* = {z_star}, z = {z})");
            let score = model.beam_score(z, z_star);
            let (lo, hi) = (score.cdf - score.atom, score.cdf);
            report.close(
                "F(z^-) = cdf - atom",
                place(&format!("lower[{i}]")),
                at,
                lo,
                lower[i],
            );
            let upper_bound = place(&format!("upper[{i}]"));
            report.close("F(z) = cdf", upper_bound, at, hi, upper[i]);
            let v = randomized_pit(&model, z, z_star, &mut rng);
            let v_bound = place(&format!("v[{i}]"));
            report.close("randomized PIT v", v_bound, at, v, v_peer[i]);
            atoms += usize::from(score.atom > 0.0);
            for (k, (p, q)) in spread_masses(lo, hi, true)
                .into_iter()
                .zip(spread_masses(lo, hi, false))
                .enumerate()
            {
                spread_left[k] += p / n;
                spread_right[k] += q / n;
                variance_of_counts[k] += p * (1.0 - p);
            }
            mean_mid += 0.5 * (lo + hi) / n;
            mean_sq += (lo * lo + lo * hi + hi * hi) / 3.0 / n;
        }
        let at = || model_name.to_string();
        report.exact(
            "readings with an atom",
            at,
            atoms,
            peer["atoms"].as_u64().expect("count") as usize,
        );
        let tol = |key: &str, k: usize| place(&format!("{key}[{k}]"));
        let r = calibrate(&model, &eval, &mut Rng::seed_from_u64(seed)).expect("valid set");
        let points_left = nums(&peer["points_hist_left_closed"]);
        let points_right = nums(&peer["points_hist_right_closed"]);
        let spread_peer_left = nums(&peer["spread_hist_left_closed"]);
        let spread_peer_right = nums(&peer["spread_hist_right_closed"]);
        let mut coverage = 0.0;
        for k in 0..N_BINS {
            let at = || format!("{model_name} bin {k}");
            report.close(
                "pit_histogram / n = hist(right=False) of v",
                tol("points_hist_left_closed", k),
                at,
                r.pit_histogram[k] as f64 / n,
                points_left[k],
            );
            coverage += points_right[k];
            report.close(
                "coverage #{v <= b/B} / n = cumsum hist(right=True)",
                // a sum of the peer's first k + 1 values, each within its bound
                tol("points_hist_right_closed", k).times((k + 1) as f64),
                at,
                r.bins[k].count as f64 / n,
                coverage,
            );
            report.close(
                "spread histogram, left-closed",
                tol("spread_hist_left_closed", k),
                at,
                spread_left[k],
                spread_peer_left[k],
            );
            report.close(
                "spread histogram, right-closed",
                tol("spread_hist_right_closed", k),
                at,
                spread_right[k],
                spread_peer_right[k],
            );
            let expected = n * spread_left[k];
            let bound = 5.0 * variance_of_counts[k].sqrt() + 1e-9;
            report.holds(
                "our draw within 5 sd of n x spread histogram",
                at,
                (r.pit_histogram[k] as f64 - expected).abs() <= bound,
            );
        }
        report.close(
            "spread expected value",
            place("spread_expected_value"),
            at,
            mean_mid,
            num(&peer["spread_expected_value"]),
        );
        report.close(
            "spread variance",
            place("spread_variance"),
            at,
            mean_sq - mean_mid * mean_mid,
            num(&peer["spread_variance"]),
        );
    }
    report.finish();
}

// ------------------------------------------------------------------ 6. uncertainty-toolbox

/// uncertainty-toolbox's calibration metrics for Gaussian forecasts against ours on a
/// GaussianModel. Its levels are linspace(0, 1, num_bins) and its "quantile" coverage is
/// of the reflected PIT, #{v >= 1 - p}; its "interval" coverage is #{|v - 1/2| <= p/2}.
/// Both are recomputed from our PIT with its definitions and grids; its NLL is our
/// mean_nll; and our ECE relates to MACE over linspace(0, 1, 16) with our own coverage by
/// the exact factor 15/16.
#[test]
fn uncertainty_toolbox_gaussian_calibration() {
    let name = "calibration_uncertainty_toolbox.json";
    let fx = fixture(name);
    assert_fresh(name, &fx, datasets::peers_gauss_json());
    assert_eq!(text(&fx["peer"]["name"]), "uncertainty-toolbox");
    let mut report = Report::new(name);
    let input = &fx["input"];
    let model = GaussianModel::new(num(&input["sigma"])).expect("valid sigma");
    let eval = pairs(&input["eval"]);
    let seed = input["pit_seed"].as_u64().expect("seed");
    let mut rng = Rng::seed_from_u64(seed);
    let pit: Vec<f64> = eval
        .iter()
        .map(|&(z_star, z)| randomized_pit(&model, z, z_star, &mut rng))
        .collect();
    let n = pit.len() as f64;
    let share = |keep: &dyn Fn(f64) -> bool| pit.iter().filter(|&&v| keep(v)).count() as f64 / n;
    let r = calibrate(&model, &eval, &mut Rng::seed_from_u64(seed)).expect("valid set");
    let mut ours_on_their_grid = None;
    let mut their_quantile_16 = None;
    for (gi, grid) in fx["reference"]["grids"]
        .as_array()
        .expect("grids")
        .iter()
        .enumerate()
    {
        let place = |key: &str| bound_at(&fx, &format!("grids[{gi}].{key}"));
        let bins = grid["num_bins"].as_u64().expect("bins");
        let prop_type = text(&grid["prop_type"]);
        let levels = nums(&grid["exp_proportions"]);
        let observed = nums(&grid["obs_proportions"]);
        let mut mace = 0.0;
        let mut msce = 0.0;
        for (k, (&p, &peer)) in levels.iter().zip(&observed).enumerate() {
            let ours = match prop_type {
                "quantile" => share(&|v| v >= 1.0 - p),
                _ => share(&|v| (v - 0.5).abs() <= 0.5 * p),
            };
            let at = || format!("{prop_type}, {bins} levels, p[{k}] = {p}");
            report.close(
                &format!("{prop_type} proportions"),
                place(&format!("obs_proportions[{k}]")),
                at,
                ours,
                peer,
            );
            mace += (ours - p).abs() / levels.len() as f64;
            msce += (ours - p) * (ours - p) / levels.len() as f64;
        }
        let at = || format!("{prop_type}, {bins} levels");
        report.close("MACE", place("mace"), at, mace, num(&grid["mace"]));
        report.close(
            "RMSCE",
            place("rmsce"),
            at,
            msce.sqrt(),
            num(&grid["rmsce"]),
        );
        if prop_type == "quantile" {
            // The reflection changes the curve point by point, not the averages over a
            // grid symmetric about 1/2.
            let unreflected: Vec<f64> = levels.iter().map(|&p| share(&|v| v <= p)).collect();
            report.holds(
                &format!("reflected proportions differ from our coverage ({bins} levels)"),
                at,
                unreflected.iter().zip(&observed).any(|(a, b)| a != b),
            );
            let mace_unreflected = unreflected
                .iter()
                .zip(&levels)
                .map(|(c, p)| (c - p).abs())
                .sum::<f64>()
                / levels.len() as f64;
            report.close(
                "MACE unchanged by the reflection",
                Bound::OWN_IDENTITY,
                at,
                mace_unreflected,
                mace,
            );
        }
        if bins == 16 && prop_type == "quantile" {
            let unreflected: f64 = levels
                .iter()
                .map(|&p| (share(&|v| v <= p) - p).abs())
                .sum::<f64>()
                / levels.len() as f64;
            ours_on_their_grid = Some(unreflected);
            their_quantile_16 = Some(num(&grid["mace"]));
        }
    }
    let at = || String::from("1200 Gaussian forecasts");
    report.close(
        "mean_nll vs nll_gaussian",
        bound_at(&fx, "nll_gaussian"),
        at,
        r.mean_nll,
        num(&fx["reference"]["nll_gaussian"]),
    );
    let unreflected = ours_on_their_grid.expect("a 16-level quantile grid");
    report.close(
        "ECE x 15/16 = MACE(linspace 16, our coverage)",
        Bound::OWN_IDENTITY,
        at,
        r.ece * 15.0 / 16.0,
        unreflected,
    );
    println!(
        "  our ECE {:.6}; its MACE over linspace(0,1,16): {:.6} (reflected PIT), {:.6} with our coverage",
        r.ece,
        their_quantile_16.expect("present"),
        unreflected
    );
    report.finish();
}
