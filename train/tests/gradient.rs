//! candle's gradient of the training loss is the derivative of the loss candle
//! computes: central differences on the mean NLL agree with autodiff (this is why
//! the trainer composes GELU from elementwise ops instead of using candle's fused
//! GELU, whose backward pass is a six-digit approximation).

use candle_core::Device;
use inloop_core::Rng;
use inloop_lab::BakedSensor;
use inloop_train::loss::{mean_nll, Batch};
use inloop_train::net::CandleBeamNet;

#[test]
fn autodiff_matches_central_differences() {
    let device = Device::Cpu;
    let which = BakedSensor::RangeDependent;
    let meta = which.metadata();
    let model = which.model();
    let mut rng = Rng::seed_from_u64(5);
    let pairs: Vec<(f64, f64)> = (0..400)
        .map(|_| {
            let zs = rng.uniform(0.2, 8.0);
            (zs, model.beam_at(zs).sample(zs, &mut rng))
        })
        .collect();
    let batch = Batch::new(&pairs, meta.lambda_short, meta.max_range, &device).unwrap();
    // Perturb the trained weights so the gradient is not near zero.
    let mut params = which.params().to_vec();
    for p in params.iter_mut() {
        *p += rng.uniform(-0.05, 0.05);
    }
    let net = CandleBeamNet::from_flat(meta.hidden, &params, meta.max_range, &device).unwrap();
    let loss = mean_nll(&net, &batch).unwrap();
    let grads = loss.backward().unwrap();
    let mut analytic = Vec::new();
    for var in net.vars() {
        let g = grads.get(var.as_tensor()).unwrap();
        analytic.extend(g.flatten_all().unwrap().to_vec1::<f64>().unwrap());
    }
    assert_eq!(analytic.len(), params.len());
    let h = 1e-6;
    let loss_at = |p: &[f64]| {
        let n = CandleBeamNet::from_flat(meta.hidden, p, meta.max_range, &device).unwrap();
        mean_nll(&n, &batch).unwrap().to_scalar::<f64>().unwrap()
    };
    // Every block: w1, b1, w2 (logit rows and the sigma row), b2.
    for i in [0, 1, 77, 128, 150, 192, 300, 447, 511, 512, 514, 516] {
        let mut up = params.clone();
        up[i] += h;
        let mut down = params.clone();
        down[i] -= h;
        let numeric = (loss_at(&up) - loss_at(&down)) / (2.0 * h);
        let err = (numeric - analytic[i]).abs();
        assert!(
            err < 1e-7 + 1e-6 * numeric.abs(),
            "param {i}: autodiff {} vs numeric {numeric}",
            analytic[i]
        );
    }
}
