//! How nav2 combines a scan's beams into a particle's weight: not a product of
//! densities but `p = 1 + Σ pz³` over the beams its subsampling uses (nav2's comment
//! calls it an ad-hoc weighting scheme), multiplied into the particle's weight.

/// nav2's `p = 1 + Σ pz³`, summed in order.
pub fn nav2_weight(pz: impl IntoIterator<Item = f64>) -> f64 {
    let mut p = 1.0;
    for v in pz {
        p += v * v * v;
    }
    p
}
