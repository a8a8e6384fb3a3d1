//! The JSON of one held-out [`CalibrationReport`] and of one beam model's parameters,
//! each written by one function for every report and file that carries one (the clinic's
//! rows and likelihood field, the grade's rows and model file, nav2's rows, the peers'
//! data), so the field names and their order are defined once.

use inloop_core::{BeamModel, CalibrationReport};
use inloop_files::JsonWriter;

/// Writes `m`'s seven numbers into the open object, in the chapter's order: `z_hit`,
/// `z_short`, `z_max`, `z_rand`, `sigma_hit`, `lambda_short`, `max_range`.
pub fn write_beam_fields(w: &mut JsonWriter, m: &BeamModel) {
    w.field_number("z_hit", m.z_hit())
        .field_number("z_short", m.z_short())
        .field_number("z_max", m.z_max())
        .field_number("z_rand", m.z_rand())
        .field_number("sigma_hit", m.sigma_hit())
        .field_number("lambda_short", m.lambda_short())
        .field_number("max_range", m.max_range());
}

/// Writes `r`'s fields into the open object: `nll`, `ece`, `max_calibration_error`,
/// `pit_chi2`, `pit_p_value`, `n`, `pit_histogram` (counts) and `reliability`
/// (`[nominal, empirical]` per bin).
pub fn write_calibration_report(w: &mut JsonWriter, r: &CalibrationReport) {
    w.field_number("nll", r.mean_nll)
        .field_number("ece", r.ece)
        .field_number("max_calibration_error", r.max_calibration_error)
        .field_number("pit_chi2", r.pit_chi2)
        .field_number("pit_p_value", r.pit_p_value())
        .field_integer("n", r.n as u64);
    w.key("pit_histogram").begin_array();
    for &c in &r.pit_histogram {
        w.integer(c as u64);
    }
    w.end_array();
    w.key("reliability").begin_array();
    for b in &r.bins {
        w.begin_array()
            .number(b.nominal)
            .number(b.empirical)
            .end_array();
    }
    w.end_array();
}
