//! A grade's report, as JSON (schema `inloop-grade-v1`, documented in the README; the
//! deterministic [`JsonWriter`]) and as Markdown. Both are pure functions of the
//! inputs' bytes, their labels and the configuration: the command line and the page
//! write the same bytes.

use alloc::format;
use alloc::string::String;
use core::fmt::Write;

use super::data::{ReadingSource, Readings};
use super::model::ModelChoice;
use super::run::{all_warnings, Grade};
use super::split::SplitSource;
use super::write::write_model_fields;
use crate::report_json::write_calibration_report;
use inloop_core::{BeamModel, TemperatureFit, N_BINS};
use inloop_files::JsonWriter;

/// The report schema's tag.
pub const REPORT_SCHEMA: &str = "inloop-grade-v1";

fn write_beam(w: &mut JsonWriter, key: &str, m: &BeamModel) {
    w.key(key).begin_object();
    write_model_fields(w, &super::model::GradeModel::Beam(*m));
    w.end_object();
}

fn write_fit(w: &mut JsonWriter, key: &str, f: &TemperatureFit) {
    w.key(key).begin_object();
    w.field_number("scale", f.scale)
        .field_number("objective", f.objective)
        .field_integer("evaluations", f.evaluations as u64);
    w.end_object();
}

/// The report as JSON (schema [`REPORT_SCHEMA`]).
pub fn report_json(readings: &Readings, choice: &ModelChoice, grade: &Grade) -> String {
    let mut w = JsonWriter::new();
    w.begin_object().field_string("schema", REPORT_SCHEMA);
    w.key("inputs").begin_object();
    w.key("readings").begin_object();
    match &readings.source {
        ReadingSource::Scans {
            file,
            map_yaml,
            map_pgm,
            rows,
        } => {
            w.field_string("kind", "scans")
                .field_string("file", file)
                .field_string("map_yaml", map_yaml)
                .field_string("map_pgm", map_pgm)
                .field_integer("rows", *rows as u64);
        }
        ReadingSource::Pairs { file, rows } => {
            w.field_string("kind", "pairs")
                .field_string("file", file)
                .field_integer("rows", *rows as u64);
        }
    }
    w.end_object();
    w.key("model").begin_object();
    w.field_string("kind", choice.kind());
    match choice.file() {
        Some(f) => w.field_string("file", f),
        None => w.key("file").null(),
    };
    w.field_string("description", &choice.describe());
    w.end_object();
    w.end_object();
    // A PIT seed is a full 64-bit draw, more than a JSON reader's doubles hold exactly:
    // it is written as decimal text.
    w.field_integer("seed", grade.config.seed)
        .field_string("pit_seed", &alloc::format!("{}", grade.pit_seed))
        .field_integer("em_iterations", grade.config.em_iterations as u64)
        .field_number("max_range", grade.max_range);
    w.key("readings").begin_object();
    let t = &readings.tally;
    w.field_integer("graded", t.graded())
        .field_integer("set_aside", t.skipped());
    for (key, n, _) in t.kinds() {
        w.field_integer(key, n);
    }
    w.end_object();
    let s = &grade.split;
    w.key("split").begin_object();
    w.field_string(
        "source",
        match s.source {
            SplitSource::File => "file",
            SplitSource::Seeded(_) => "seeded",
        },
    );
    for (i, (key, part)) in [
        ("fit", &s.fit),
        ("validation", &s.validation),
        ("held_out", &s.held_out),
    ]
    .into_iter()
    .enumerate()
    {
        w.key(key)
            .begin_object()
            .field_integer("scans", s.scans[i] as u64)
            .field_integer("readings", part.len() as u64)
            .end_object();
    }
    w.end_object();
    w.key("rows").begin_array();
    for r in &grade.rows {
        w.begin_object()
            .field_string("id", r.row.id())
            .field_string("label", r.row.label());
        w.key("model").begin_object();
        write_model_fields(&mut w, &r.model);
        w.end_object();
        w.field_number("claimed_sigma_hit", r.model.sigma_hit())
            .field_number("validation_nll", r.validation_nll);
        write_calibration_report(&mut w, &r.report);
        w.end_object();
    }
    w.end_array();
    w.key("em").begin_object();
    write_beam(&mut w, "start", &grade.em_start);
    write_beam(&mut w, "fitted", &grade.em.model);
    w.field_numbers("mean_log_likelihood", &grade.em.mean_log_likelihood);
    w.key("zero_weight_trap").begin_array();
    for name in &grade.em_trapped {
        w.string(name);
    }
    w.end_array();
    w.end_object();
    w.key("temperature").begin_object();
    write_fit(&mut w, "nll", &grade.temperature_nll);
    write_fit(&mut w, "ece", &grade.temperature_ece);
    w.end_object();
    w.field_string("written", grade.written.id());
    w.key("warnings").begin_array();
    for warning in all_warnings(readings, choice, grade) {
        w.string(&format!("{warning}"));
    }
    w.end_array();
    w.end_object();
    let mut out = w.finish();
    out.push('\n');
    out
}

/// Why the written row was written.
fn written_because(grade: &Grade) -> &'static str {
    if grade.config.write.is_some() {
        "as asked"
    } else {
        "the fitted model with the lowest validation NLL"
    }
}

/// The report as Markdown: the inputs, the split, the table of the four models, EM's
/// trace and trap, the temperatures, the PIT histograms and the warnings.
pub fn report_markdown(readings: &Readings, choice: &ModelChoice, grade: &Grade) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# Sensor-model grade\n");
    let t = &readings.tally;
    match &readings.source {
        ReadingSource::Scans {
            file,
            map_yaml,
            map_pgm,
            rows,
        } => {
            let _ = writeln!(
                s,
                "- **Readings**: {file}, {rows} scans, ray cast on the map {map_yaml} ({map_pgm})."
            );
        }
        ReadingSource::Pairs { file, rows } => {
            let _ = writeln!(s, "- **Readings**: {file}, {rows} `z_star, z` pairs.");
        }
    }
    let _ = writeln!(
        s,
        "- **Graded**: {} readings ({} of them `+inf`, graded as max-range readings); {} set aside. Maximum range {} m.",
        t.graded(),
        t.no_returns,
        t.skipped(),
        grade.max_range
    );
    let _ = writeln!(s, "- **Model**: {}.", choice.describe());
    let sp = &grade.split;
    let how = match sp.source {
        SplitSource::File => String::from("by the file's split column"),
        SplitSource::Seeded(seed) => format!("by scan, shuffled with seed {seed}"),
    };
    let _ = writeln!(
        s,
        "- **Split** ({how}): fit {} scans / {} readings, validation {} / {}, held out {} / {}. PIT seed {}.\n",
        sp.scans[0],
        sp.fit.len(),
        sp.scans[1],
        sp.validation.len(),
        sp.scans[2],
        sp.held_out.len(),
        grade.pit_seed
    );
    let _ = writeln!(
        s,
        "| model | laser model | σ_hit | held-out NLL | ECE | PIT χ² (14 d.o.f.) | p-value | validation NLL |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
    for r in &grade.rows {
        let mark = if r.row == grade.written {
            " **(written)**"
        } else {
            ""
        };
        let _ = writeln!(
            s,
            "| {}{mark} | {} | {:.4} m | {:.4} | {:.4} | {:.1} | {:.3} | {:.4} |",
            r.row.label(),
            r.model.laser_model().as_str(),
            r.model.sigma_hit(),
            r.report.mean_nll,
            r.report.ece,
            r.report.pit_chi2,
            r.report.pit_p_value(),
            r.validation_nll
        );
    }
    let em = &grade.em;
    let first = em.mean_log_likelihood.first().copied().unwrap_or(f64::NAN);
    let last = em.mean_log_likelihood.last().copied().unwrap_or(f64::NAN);
    let m = &em.model;
    let _ = writeln!(
        s,
        "\n**EM** ({} iterations on the fit readings): mean log-likelihood {first:.4} → {last:.4} nats per beam; fitted z_hit {:.4}, z_short {:.4}, z_max {:.4}, z_rand {:.4}, σ_hit {:.4} m, λ_short {:.4} / m.",
        grade.config.em_iterations,
        m.z_hit(),
        m.z_short(),
        m.z_max(),
        m.z_rand(),
        m.sigma_hit(),
        m.lambda_short()
    );
    if grade.em_trapped.is_empty() {
        let _ = writeln!(
            s,
            "No component started at zero weight, so EM could move every weight."
        );
    } else {
        let _ = writeln!(
            s,
            "Zero-weight trap: {} started at exactly 0 and stayed there (a component with no weight gets no responsibility, so EM can never bring it back).",
            grade.em_trapped.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "\n**Temperatures** (fitted on the validation readings): s = {:.4} by NLL (validation NLL {:.4}), s = {:.4} by ECE (validation ECE {:.4}).",
        grade.temperature_nll.scale,
        grade.temperature_nll.objective,
        grade.temperature_ece.scale,
        grade.temperature_ece.objective
    );
    let _ = writeln!(
        s,
        "\n**Written back**: {} ({}).",
        grade.written.label(),
        written_because(grade)
    );
    let _ = writeln!(
        s,
        "\nPIT histograms of the held-out readings ({N_BINS} bins of width 1/{N_BINS}; flat is calibrated, a U too narrow, a hump too wide):\n"
    );
    for r in &grade.rows {
        let counts: alloc::vec::Vec<String> = r
            .report
            .pit_histogram
            .iter()
            .map(|c| format!("{c}"))
            .collect();
        let _ = writeln!(s, "- {}: {}", r.row.id(), counts.join(" "));
    }
    let warnings = all_warnings(readings, choice, grade);
    if !warnings.is_empty() {
        let _ = writeln!(s, "\n**Warnings**:\n");
        for w in warnings {
            let _ = writeln!(s, "- {w}");
        }
    }
    s
}
