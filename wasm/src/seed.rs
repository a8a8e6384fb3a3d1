//! Fresh seeds for the widgets' "new seed" buttons: entropy from the system (the browser's
//! `crypto.getRandomValues` on wasm32) seeds core's generator through rand's
//! `SeedableRng`, and rand's uniform range draws the seed from it. The seed then goes into
//! the URL, so the view it gives can be shared and reproduced; every draw after that is
//! the engine's own deterministic stream.

use inloop_core::Rng;
use rand::rngs::SysRng;
use rand::{RngExt, SeedableRng};

use crate::error::{WidgetError, WidgetResult};

/// The largest seed a "new seed" button draws: 32 bits, so a shared link stays short.
pub const MAX_DRAWN_SEED: u64 = u32::MAX as u64;

/// A seed in `[0, MAX_DRAWN_SEED]` drawn from the system's entropy.
pub fn new_seed() -> WidgetResult<u64> {
    let mut rng = Rng::try_from_rng(&mut SysRng).map_err(|e| {
        WidgetError::new(format!(
            "the browser gave no random numbers for a new seed: {e}"
        ))
    })?;
    Ok(rng.random_range(0..=MAX_DRAWN_SEED))
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    /// Drawn seeds stay in range and are not one constant (64 draws from 2^32 values
    /// collide with probability below 1e-6).
    #[test]
    fn drawn_seeds_are_in_range_and_vary() {
        let seeds: Vec<u64> = (0..64).map(|_| new_seed().unwrap()).collect();
        assert!(seeds.iter().all(|&s| s <= MAX_DRAWN_SEED));
        let mut distinct = seeds.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert!(distinct.len() > 60, "{seeds:?}");
        assert!(crate::error::check_seed(seeds[0] as f64).is_ok());
    }
}
