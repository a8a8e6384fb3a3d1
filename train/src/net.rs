//! BeamNet in candle: the learned beam model's network, as the chapter's
//! `learned_beam.rs` listing builds it (features (u, sqrt u), Linear(2, H), GELU,
//! Linear(H, 5)), with its parameters held as candle `Var`s so AdamW can move them.
//!
//! The parameter layout is core's flat layout (`BeamNet::from_flat`): w1 (H x 2,
//! row-major, (out, in) as candle's `Linear` stores it), b1 (H), w2 (5 x H), b2 (5),
//! so `to_flat` hands core exactly the numbers candle trained.

use candle_core::{DType, Device, Result, Tensor, Var};
use inloop_core::Rng;
use rand::RngExt;

/// The number of network outputs: four mixture logits (hit, short, max, rand) and
/// the log-width of the hit Gaussian.
pub const N_OUT: usize = 5;

/// Added to `exp(out[4])` so the hit width can never reach zero (the listing's 1e-3).
pub const SIGMA_FLOOR: f64 = 1e-3;

/// The trainable network: two linear layers around a tanh-approximation GELU.
pub struct CandleBeamNet {
    /// First layer weight, shape (hidden, 2).
    pub w1: Var,
    /// First layer bias, shape (hidden,).
    pub b1: Var,
    /// Second layer weight, shape (5, hidden).
    pub w2: Var,
    /// Second layer bias, shape (5,).
    pub b2: Var,
    /// Hidden width H.
    pub hidden: usize,
    /// The sensor's maximum range; features are z* / max_range, dimensionless.
    pub max_range: f64,
}

/// Number of flat parameters for hidden width `hidden`: 2H + H + 5H + 5.
pub fn n_params(hidden: usize) -> usize {
    8 * hidden + N_OUT
}

impl CandleBeamNet {
    /// Weights drawn by rand's uniform distribution from core's `Rng`, not candle's
    /// generator, so the initialization is a fixed function of `seed` on every platform:
    /// every weight and bias of a layer with fan-in `n` is uniform on [-1/sqrt(n),
    /// 1/sqrt(n)) (PyTorch's and candle's default bias bound, used here for the weights too).
    pub fn init(hidden: usize, max_range: f64, seed: u64, device: &Device) -> Result<Self> {
        Self::init_at(hidden, max_range, seed, 1.0, None, device)
    }

    /// [`CandleBeamNet::init`], with the second layer's weights multiplied by
    /// `w2_gain` and, if given, its bias set to `output_bias` (four mixture logits
    /// and log sigma_hit): with a small gain the initial net is close to the
    /// constant mixture `output_bias` describes at every range.
    pub fn init_at(
        hidden: usize,
        max_range: f64,
        seed: u64,
        w2_gain: f64,
        output_bias: Option<[f64; N_OUT]>,
        device: &Device,
    ) -> Result<Self> {
        let mut rng = Rng::seed_from_u64(seed);
        let mut draw = |count: usize, fan_in: usize| -> Vec<f64> {
            let bound = 1.0 / (fan_in as f64).sqrt();
            (0..count)
                .map(|_| rng.random_range(-bound..bound))
                .collect()
        };
        let w1 = draw(2 * hidden, 2);
        let b1 = draw(hidden, 2);
        let w2: Vec<f64> = draw(N_OUT * hidden, hidden)
            .iter()
            .map(|w| w * w2_gain)
            .collect();
        let b2 = match output_bias {
            Some(bias) => {
                let _ = draw(N_OUT, hidden);
                bias.to_vec()
            }
            None => draw(N_OUT, hidden),
        };
        let mut flat = w1;
        flat.extend(b1);
        flat.extend(w2);
        flat.extend(b2);
        Self::from_flat(hidden, &flat, max_range, device)
    }

    /// Builds the net from core's flat layout.
    pub fn from_flat(hidden: usize, flat: &[f64], max_range: f64, device: &Device) -> Result<Self> {
        if flat.len() != n_params(hidden) {
            candle_core::bail!(
                "BeamNet with hidden {hidden} needs {} parameters, got {}",
                n_params(hidden),
                flat.len()
            );
        }
        let (w1, rest) = flat.split_at(2 * hidden);
        let (b1, rest) = rest.split_at(hidden);
        let (w2, b2) = rest.split_at(N_OUT * hidden);
        let var = |v: &[f64], shape: &[usize]| -> Result<Var> {
            Var::from_tensor(&Tensor::from_slice(v, shape, device)?)
        };
        Ok(Self {
            w1: var(w1, &[hidden, 2])?,
            b1: var(b1, &[hidden])?,
            w2: var(w2, &[N_OUT, hidden])?,
            b2: var(b2, &[N_OUT])?,
            hidden,
            max_range,
        })
    }

    /// The parameters in core's flat layout.
    pub fn to_flat(&self) -> Result<Vec<f64>> {
        let mut flat = Vec::with_capacity(n_params(self.hidden));
        for v in [&self.w1, &self.b1, &self.w2, &self.b2] {
            flat.extend(v.as_tensor().flatten_all()?.to_vec1::<f64>()?);
        }
        Ok(flat)
    }

    /// All trainable variables, for the optimizer.
    pub fn vars(&self) -> Vec<Var> {
        vec![
            self.w1.clone(),
            self.b1.clone(),
            self.w2.clone(),
            self.b2.clone(),
        ]
    }

    /// The dimensionless features (u, sqrt u), u = z* / max_range, with a third
    /// column of ones that carries the first layer's bias: shape (N, 3).
    pub fn features(&self, z_star: &Tensor) -> Result<Tensor> {
        let u = (z_star / self.max_range)?;
        Tensor::cat(&[&u, &u.sqrt()?, &u.ones_like()?], 1)
    }

    /// The raw outputs for a column of expected ranges (N, 1): shape (N, 5).
    ///
    /// Layer 1 is x W1^T + b1, computed as one matmul of the augmented features
    /// (u, sqrt u, 1) with [W1 | b1]^T, which saves broadcasting the bias over the
    /// N x H activations (the hot spot of the training step).
    pub fn forward(&self, z_star: &Tensor) -> Result<Tensor> {
        let x = self.features(z_star)?;
        let w1b = Tensor::cat(
            &[self.w1.as_tensor(), &self.b1.as_tensor().unsqueeze(1)?],
            1,
        )?;
        let h = gelu(&x.matmul(&w1b.t()?)?)?;
        h.matmul(&self.w2.as_tensor().t()?)?
            .broadcast_add(self.b2.as_tensor())
    }
}

/// sqrt(2 / pi), the GELU tanh-approximation's constant (core's `SQRT_2_OVER_PI`).
const SQRT_2_OVER_PI: f64 = 0.797_884_560_802_865_4;

/// GELU by its tanh approximation, 0.5 x (1 + tanh(sqrt(2/pi) x (1 + 0.044715 x^2))),
/// composed from candle's elementwise ops with the grouping of candle's fused
/// `Tensor::gelu` (and of core's `gelu`), so the forward values agree with both.
///
/// Composed rather than fused because candle's fused GELU backward uses a
/// six-digit approximation of the derivative; composed, autodiff differentiates
/// exactly the function the forward pass computes, and it avoids `powf`.
pub fn gelu(x: &Tensor) -> Result<Tensor> {
    let inner = ((x * SQRT_2_OVER_PI)? * ((x * 0.044715)? * x)?.affine(1.0, 1.0)?)?;
    (x * 0.5)? * inner.tanh()?.affine(1.0, 1.0)?
}

/// A column tensor (N, 1) of f64 values.
pub fn column(values: &[f64], device: &Device) -> Result<Tensor> {
    Tensor::from_slice(values, (values.len(), 1), device)?.to_dtype(DType::F64)
}
