//! The chapter's own constants, on the bottom floor of the lab so the sensors, the clinic,
//! the grade and the register all read them from here and none reaches up into another.

use inloop_core::{BeamModel, BeamParams};

/// The seed of the book's table. Chapter 25, so 25.
pub const BOOK_SEED: u64 = 25;

/// The chapter's true sensor ("Putting it together": "a beam mixture with sigma_hit =
/// 0.11 m and a real unexpected-obstacle component (z_short = 0.08)"): sigma_hit and
/// z_short are the chapter's; z_hit 0.82, z_max 0.04, z_rand 0.06 and lambda_short 1 / m
/// are ours (README).
pub const BOOK_TRUE_SENSOR: BeamModel = match BeamModel::from_normalized(
    BeamParams {
        z_hit: 0.82,
        z_short: 0.08,
        z_max: 0.04,
        z_rand: 0.06,
        sigma_hit: 0.11,
        lambda_short: 1.0,
    },
    8.0,
) {
    Some(model) => model,
    None => panic!("BOOK_TRUE_SENSOR's constants are not a beam model"),
};

/// The engineer's Tuesday-afternoon model (the chapter's opening: "the datasheet says
/// ranging accuracy +-5 cm ... a small spike at z_max for dropouts, and a thin uniform
/// floor ... No unexpected-obstacle component"): sigma_hit 0.05 m, z_short 0.
pub const BOOK_HAND_TUNED: BeamModel = match BeamModel::from_normalized(
    BeamParams {
        z_hit: 0.92,
        z_short: 0.0,
        z_max: 0.03,
        z_rand: 0.05,
        sigma_hit: 0.05,
        lambda_short: 1.0,
    },
    8.0,
) {
    Some(model) => model,
    None => panic!("BOOK_HAND_TUNED's constants are not a beam model"),
};
