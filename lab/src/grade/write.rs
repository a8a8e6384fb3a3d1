//! What a grade writes back: the calibrated nav2 AMCL parameter file (the user's own file
//! with the fitted laser-model values replaced and everything else kept, or a fresh
//! `amcl:` section when the model did not come from one), and the model file the Clinic
//! loads (`inloop-beam-model-v1`, JSON).

use alloc::string::String;

use super::error::GradeResult;
use super::model::{GradeModel, ModelChoice, MODEL_FORMAT};
use super::run::Grade;
use inloop_files::amcl::{
    update_amcl_params, write_amcl_params, AmclParams, AmclUpdate, LaserModel,
};
use inloop_files::JsonWriter;

/// The AMCL values that say `model`: its type and its parameters (a likelihood field has
/// no short or max-range weights, so those keys are left as they are).
pub fn amcl_update(model: &GradeModel) -> AmclUpdate {
    match model {
        GradeModel::Beam(m) => AmclUpdate::beam(m.params()),
        GradeModel::LikelihoodField(m) => AmclUpdate {
            laser_model_type: Some(LaserModel::LikelihoodField),
            z_hit: Some(m.z_hit()),
            z_rand: Some(m.z_rand()),
            sigma_hit: Some(m.sigma_hit()),
            ..AmclUpdate::default()
        },
    }
}

/// The calibrated AMCL parameter file: `choice`'s own file edited in place when it is one
/// (comments, other nodes and other keys untouched), else nav2's defaults with
/// `laser_max_range` set to the readings' maximum range and the written model's values.
/// Reading it back gives the written model bit for bit.
pub fn calibrated_amcl(choice: &ModelChoice, grade: &Grade) -> GradeResult<String> {
    let update = amcl_update(grade.written_model());
    match choice {
        ModelChoice::Amcl { file, text, .. } => Ok(update_amcl_params(text, file, &update)?),
        _ => {
            let base = AmclParams {
                laser_max_range: grade.max_range,
                ..AmclParams::NAV2_DEFAULTS
            };
            Ok(write_amcl_params(&update.apply(&base))?)
        }
    }
}

/// Writes `model`'s parameters as fields of the open JSON object.
pub fn write_model_fields(w: &mut JsonWriter, model: &GradeModel) {
    match model {
        GradeModel::Beam(m) => {
            w.field_string("laser_model_type", "beam");
            crate::report_json::write_beam_fields(w, m);
        }
        GradeModel::LikelihoodField(m) => {
            w.field_string("laser_model_type", "likelihood_field")
                .field_number("z_hit", m.z_hit())
                .field_number("z_rand", m.z_rand())
                .field_number("sigma_hit", m.sigma_hit())
                .field_number("max_range", m.max_range());
        }
    }
}

/// `model` as a model file (`inloop-beam-model-v1`): the JSON the Clinic loads as a model
/// to grade, which [`ModelChoice::from_file`] reads back bit for bit.
pub fn model_json(model: &GradeModel) -> String {
    let mut w = JsonWriter::new();
    w.begin_object().field_string("format", MODEL_FORMAT);
    write_model_fields(&mut w, model);
    w.end_object();
    let mut out = w.finish();
    out.push('\n');
    out
}
