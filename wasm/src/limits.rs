//! The limits every input from JavaScript is held to, checked before anything is copied,
//! allocated or computed (the README's "Limits" table lists them with the grade's).
//!
//! Each bounds the memory or the time one call may take: a call on the page's thread
//! should return well within a frame, so work that could take longer (the trainer's
//! epochs, the Tempering Lab's steps) is refused above a budget per call and the widgets
//! slice it over frames.

/// Longest identifier a call accepts (a row id, a loss name, a baked model's name, a file
/// kind); the longest real one is 19 characters.
pub const MAX_ID_CHARS: usize = 64;

/// Longest file name (a label in messages and reports).
pub const MAX_NAME_CHARS: usize = 1024;

/// Most fields a configuration object may have (the largest has 10).
pub const MAX_CONFIG_FIELDS: usize = 32;

/// Longest field name read from a configuration object (the longest real one is 12).
pub const MAX_FIELD_CHARS: usize = 64;

/// Largest weights file (`inloop-beamnet-v1` JSON text) the Clinic reads: the baked 64-wide
/// nets are about 12 kB, a [`MAX_PAGE_HIDDEN`]-wide one about 60 kB.
pub const MAX_WEIGHTS_BYTES: usize = 1 << 20;

/// Widest learned net the page loads: the baked nets are 64 wide; the page's evaluation
/// time grows with the width (4096 took seconds per load and per redraw), and the core's
/// own bound (4096) is for the native trainer.
pub const MAX_PAGE_HIDDEN: usize = 256;

/// Deepest nesting a weights file may have: the object and its `params` array.
pub const MAX_WEIGHTS_DEPTH: usize = inloop_files::beamnet::WEIGHTS_DEPTH;

/// The trainer's work per call, in epochs times time steps of the log: well under 20 ms of
/// wasm on this project's 2-core test machine (8 ms measured under Node), so a call stays
/// inside the 50 ms a page may block even on a device a few times slower. 349 epochs on the
/// chapter's 1500-step log.
pub const TRAINER_WORK_PER_CALL: usize = 1 << 19;

/// The Tempering Lab's work per call, in steps times particles: 16 steps of the default
/// 1000 particles (8 steps took 5 ms of wasm under Node on the 2-core test machine); a call
/// always runs at least one step, so the largest lab (20,000 particles, 14 ms a step there)
/// runs one.
pub const TEMPERING_WORK_PER_CALL: usize = 1 << 14;

/// Widest or tallest canvas backing store drawn on, in device pixels.
pub const MAX_CANVAS_SIDE: u32 = 8192;

/// Most device pixels of one canvas (a 4K screen's full width at twice its height).
pub const MAX_CANVAS_PIXELS: u64 = 1 << 25;

/// The most values a Clinic geometry or picture array may hold (twelve clouds of 1000
/// particles need about 36,000 and 12,000).
pub const MAX_PICTURE_VALUES: usize = 1 << 22;

/// The largest slice of a log pushed to a grade in one call (the Worker pushes 1 MiB).
pub const MAX_PUSH_BYTES: usize = 16 << 20;

/// The limits as JavaScript reads them (`limits()`), named as in this module.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub struct Limits {
    /// [`MAX_ID_CHARS`].
    pub max_id_chars: usize,
    /// [`MAX_NAME_CHARS`].
    pub max_name_chars: usize,
    /// [`MAX_CONFIG_FIELDS`].
    pub max_config_fields: usize,
    /// [`MAX_WEIGHTS_BYTES`].
    pub max_weights_bytes: usize,
    /// [`MAX_WEIGHTS_DEPTH`].
    pub max_weights_depth: usize,
    /// [`MAX_PAGE_HIDDEN`].
    pub max_page_hidden: usize,
    /// [`TRAINER_WORK_PER_CALL`].
    pub trainer_work_per_call: usize,
    /// [`TEMPERING_WORK_PER_CALL`].
    pub lab_work_per_call: usize,
    /// [`MAX_CANVAS_SIDE`].
    pub max_canvas_side: u32,
    /// [`MAX_CANVAS_PIXELS`].
    pub max_canvas_pixels: u64,
    /// [`MAX_PICTURE_VALUES`].
    pub max_picture_values: usize,
    /// [`MAX_PUSH_BYTES`].
    pub max_push_bytes: usize,
}

impl Limits {
    /// This build's limits.
    pub fn current() -> Limits {
        Limits {
            max_id_chars: MAX_ID_CHARS,
            max_name_chars: MAX_NAME_CHARS,
            max_config_fields: MAX_CONFIG_FIELDS,
            max_weights_bytes: MAX_WEIGHTS_BYTES,
            max_weights_depth: MAX_WEIGHTS_DEPTH,
            max_page_hidden: MAX_PAGE_HIDDEN,
            trainer_work_per_call: TRAINER_WORK_PER_CALL,
            lab_work_per_call: TEMPERING_WORK_PER_CALL,
            max_canvas_side: MAX_CANVAS_SIDE,
            max_canvas_pixels: MAX_CANVAS_PIXELS,
            max_picture_values: MAX_PICTURE_VALUES,
            max_push_bytes: MAX_PUSH_BYTES,
        }
    }
}

/// Epochs one call of the trainer may run on a log of `steps` time steps (at least one).
pub fn max_epochs_per_call(steps: usize) -> usize {
    (TRAINER_WORK_PER_CALL / steps.max(1)).max(1)
}

/// Steps one call of the Tempering Lab may run with `particles` particles (at least one).
pub fn max_tempering_steps_per_call(particles: usize) -> usize {
    (TEMPERING_WORK_PER_CALL / particles.max(1)).max(1)
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;

    #[test]
    fn work_budgets_give_at_least_one_unit_and_fit_the_defaults() {
        assert_eq!(max_epochs_per_call(1500), 349);
        assert_eq!(max_epochs_per_call(usize::MAX), 1);
        assert_eq!(max_tempering_steps_per_call(1000), 16);
        assert_eq!(max_tempering_steps_per_call(20_000), 1);
        assert_eq!(max_tempering_steps_per_call(0), TEMPERING_WORK_PER_CALL);
    }
}
