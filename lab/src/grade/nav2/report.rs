//! What a nav2 grade writes: the report (Markdown and JSON, schema
//! [`NAV2_REPORT_SCHEMA`]) and `readings.csv`, one row per reading with what nav2
//! computes for it and how the normalized models grade it.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

use super::laser::Handling;
use super::reading::Nav2Readings;
use super::run::{describe, num, Nav2Grade};
use super::score::Nav2Model;
use inloop_core::{CalibrationReport, Rng};
use inloop_files::scans::SplitTag;
use inloop_files::JsonWriter;
use inloop_files::Warning;

/// The nav2 report's schema tag.
pub const NAV2_REPORT_SCHEMA: &str = "inloop-grade-nav2-v1";

/// The columns of `readings.csv`.
pub const READINGS_COLUMNS: &str = "scan,line,beam,part,handling,used_by_nav2,logged,z,z_star,stop,occ_dist,pz_given,density_given,pit_given,pz_written,density_written,pit_written";

fn part_name(parts: &[Option<SplitTag>], scan: usize) -> &'static str {
    parts
        .get(scan)
        .copied()
        .flatten()
        .map_or("none", |t| t.as_str())
}

fn stop_name(s: super::range::Stop) -> &'static str {
    match s {
        super::range::Stop::Occupied => "occupied",
        super::range::Stop::Unknown => "unknown",
        super::range::Stop::OffMap => "off_map",
        super::range::Stop::Nothing => "nothing",
    }
}

fn cell(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        num(x)
    }
}

/// `readings.csv`: every reading in file order. `pz_*` is nav2's raw value, `density_*`
/// the normalized density (the atom's mass for a beam-model reading at `range_max`) and
/// `pit_*` its randomized PIT, for the given and the written model; the PIT's `u`s are
/// drawn from the grade's PIT seed over the graded readings in file order (a stream of
/// their own, so a row's PIT does not depend on the split). Set-aside readings leave the
/// scored columns empty.
pub fn readings_csv(data: &Nav2Readings, g: &Nav2Grade) -> String {
    let given = g.row(crate::grade::run::GradeRow::Given).model;
    readings_csv_of(data, &given, Some(g.written_model()), &g.parts, g.pit_seed)
}

/// [`readings_csv`] of `given` and, when there is one, `written` (its columns are left
/// empty without), each scan's part from `parts`, PIT draws from `pit_seed`.
pub fn readings_csv_of(
    data: &Nav2Readings,
    given: &Nav2Model,
    written: Option<&Nav2Model>,
    parts: &[Option<SplitTag>],
    pit_seed: u64,
) -> String {
    let mut out = String::new();
    out.push_str("# readings as nav2's AMCL receives and scores them (inloop grade, nav2 score)\n");
    out.push_str(READINGS_COLUMNS);
    out.push('\n');
    let mut rng_g = Rng::seed_from_u64(pit_seed);
    let mut rng_w = Rng::seed_from_u64(pit_seed);
    for r in &data.readings {
        let scan = data.scan_of(r);
        let mut cols = [
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
        ];
        if r.handling == Handling::Scored {
            for (k, (m, rng)) in [(Some(given), &mut rng_g), (written, &mut rng_w)]
                .into_iter()
                .enumerate()
            {
                let Some(m) = m else { continue };
                let s = m.score(data, r);
                let u = rng.next_f64();
                let pit = (s.cdf - s.atom + u * s.atom).clamp(0.0, 1.0);
                cols[3 * k] = num(m.pz(data, r));
                cols[3 * k + 1] = num(libm::exp(s.log_density));
                cols[3 * k + 2] = num(pit);
            }
        }
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.scan,
            scan.line,
            r.beam,
            part_name(parts, r.scan as usize),
            r.handling.id(),
            u8::from(r.used),
            num(r.logged),
            num(r.z),
            num(r.z_star),
            stop_name(r.stop),
            cell(r.occ_dist),
            cols[0],
            cols[1],
            cols[2],
            cols[3],
            cols[4],
            cols[5]
        );
    }
    out
}

fn md_row(out: &mut String, label: &str, r: &CalibrationReport, v_nll: Option<f64>) {
    let v = v_nll.map_or(String::from("-"), |v| alloc::format!("{v:.3}"));
    let _ = writeln!(
        out,
        "| {label} | {:.3} | {v} | {:.3} | {:.3} | {:.3} |",
        r.mean_nll,
        r.ece,
        r.max_calibration_error,
        r.pit_p_value()
    );
}

/// The report's Markdown.
pub fn nav2_markdown(
    data: &Nav2Readings,
    g: &Nav2Grade,
    extra: &[Warning],
    chapter10: Option<&CalibrationReport>,
) -> String {
    let mut out = String::new();
    let t = &data.tally;
    let _ = writeln!(out, "# Grade: nav2's {} score\n", data.model_type.as_str());
    let _ = writeln!(
        out,
        "Readings from {} as nav2's AMCL receives them: {} scans, {} readings, {} graded; {} scans fit, {} validation, {} held out.\n",
        data.file, data.scans.len(), t.readings, t.scored, g.scans[0], g.scans[1], g.scans[2]
    );
    out.push_str("| set aside | readings | why |\n|---|---|---|\n");
    for (i, h) in Handling::SET_ASIDE.iter().enumerate() {
        let _ = writeln!(
            out,
            "| {} | {} | {} |",
            h.id(),
            t.set_aside[i],
            h.describe()
        );
    }
    let _ = writeln!(
        out,
        "\nnav2's subsampling (max_beams) uses {} of the {} readings; all graded readings are graded.\n",
        t.used, t.readings
    );
    out.push_str("| row | held-out NLL | validation NLL | ECE | max CE | PIT p |\n|---|---|---|---|---|---|\n");
    for r in &g.rows {
        md_row(
            &mut out,
            r.row.label_nav2(),
            &r.report,
            Some(r.validation_nll),
        );
    }
    if let Some(c) = chapter10 {
        md_row(
            &mut out,
            "Chapter 10's density of the same file, exact traversal (--score chapter10)",
            c,
            None,
        );
    }
    out.push('\n');
    for r in &g.rows {
        let _ = writeln!(out, "- {}: {}", r.row.id_nav2(), describe(&r.model));
    }
    let _ = writeln!(
        out,
        "\nTemperatures (sigma_hit scales; the short, max and random terms are not tempered): NLL {}, ECE {}.",
        num(g.temperatures[0]),
        num(g.temperatures[1])
    );
    if !g.raised.is_empty() {
        let _ = writeln!(
            out,
            "The fit started {} at 1% of the weights' sum (the file sets them to 0; a zero weight cannot move).",
            g.raised.join(", ")
        );
    }
    let _ = writeln!(
        out,
        "\nWritten: {} ({}).\n",
        g.written.id_nav2(),
        describe(g.written_model())
    );
    let d = &g.downstream;
    let _ = writeln!(
        out,
        "## Downstream: {} clouds of {} particles about the held-out poses (the clinic's displaced clouds, offset 0.42 m; prior error {:.3} m)\n",
        d.clouds, d.particles, d.prior_error
    );
    out.push_str("| model | ESS, nav2's 1 + sum pz^3 | error (m), nav2's | ESS, product of densities | error (m), product |\n|---|---|---|---|---|\n");
    for (name, t) in ["given", "written"].iter().zip(&d.tiles) {
        let _ = writeln!(
            out,
            "| {name} | {:.1} | {:.3} | {:.1} | {:.3} |",
            t[0].ess, t[0].error, t[1].ess, t[1].error
        );
    }
    out.push('\n');
    let notes: Vec<&Warning> = data
        .warnings
        .iter()
        .chain(&g.warnings)
        .chain(extra)
        .collect();
    if !notes.is_empty() {
        out.push_str("## Notes\n\n");
        for w in notes {
            let _ = writeln!(out, "- {}", w.message);
        }
    }
    out
}

fn json_model(w: &mut JsonWriter, m: &Nav2Model) {
    match m {
        Nav2Model::Beam(b) => {
            w.field_string("laser_model_type", "beam")
                .field_number("z_hit", b.params.z_hit)
                .field_number("z_short", b.params.z_short)
                .field_number("z_max", b.params.z_max)
                .field_number("z_rand", b.params.z_rand)
                .field_number("sigma_hit", b.params.sigma_hit)
                .field_number("lambda_short", b.params.lambda_short);
        }
        Nav2Model::Field(f) => {
            w.field_string("laser_model_type", "likelihood_field")
                .field_number("z_hit", f.z_hit)
                .field_number("z_rand", f.z_rand)
                .field_number("sigma_hit", f.sigma_hit);
        }
    }
}

/// The report as JSON (schema [`NAV2_REPORT_SCHEMA`]).
pub fn nav2_json(data: &Nav2Readings, g: &Nav2Grade, extra: &[Warning]) -> String {
    let t = &data.tally;
    let mut w = JsonWriter::new();
    w.begin_object()
        .field_string("schema", NAV2_REPORT_SCHEMA)
        .field_string("score", "nav2")
        .field_string("laser_model_type", data.model_type.as_str())
        .field_string("scans_file", &data.file)
        .field_integer("pit_seed", g.pit_seed);
    w.key("tally").begin_object();
    w.field_integer("readings", t.readings)
        .field_integer("scored", t.scored)
        .field_integer("used_by_subsampling", t.used)
        .field_integer("logged_at_range_max", t.logged_at_range_max)
        .field_integer("logged_infinite", t.logged_infinite)
        .field_integer("made_range_max", t.made_range_max)
        .field_integer("at_range_max", t.at_range_max);
    for (i, h) in Handling::SET_ASIDE.iter().enumerate() {
        w.field_integer(h.id(), t.set_aside[i]);
    }
    w.end_object();
    w.key("split").begin_object();
    w.field_integer("fit_scans", g.scans[0] as u64)
        .field_integer("validation_scans", g.scans[1] as u64)
        .field_integer("held_out_scans", g.scans[2] as u64)
        .field_integer("fit_readings", g.idx[0].len() as u64)
        .field_integer("validation_readings", g.idx[1].len() as u64)
        .field_integer("held_out_readings", g.idx[2].len() as u64);
    w.end_object();
    w.key("rows").begin_array();
    for r in &g.rows {
        w.begin_object()
            .field_string("row", r.row.id_nav2())
            .field_string("label", r.row.label_nav2());
        w.key("model").begin_object();
        json_model(&mut w, &r.model);
        w.end_object();
        w.field_number("validation_nll", r.validation_nll);
        w.key("held_out").begin_object();
        crate::report_json::write_calibration_report(&mut w, &r.report);
        w.end_object();
        w.end_object();
    }
    w.end_array();
    let d = &g.downstream;
    w.key("downstream").begin_object();
    w.field_integer("clouds", d.clouds as u64)
        .field_integer("particles", d.particles as u64)
        .field_number("prior_error", d.prior_error);
    for (name, t) in ["given", "written"].iter().zip(&d.tiles) {
        w.key(name).begin_object();
        w.field_number("ess_nav2", t[0].ess)
            .field_number("error_nav2", t[0].error)
            .field_number("ess_product", t[1].ess)
            .field_number("error_product", t[1].error);
        w.end_object();
    }
    w.end_object();
    w.field_numbers("temperatures", &g.temperatures)
        .field_string("written", g.written.id_nav2());
    w.key("raised_from_zero").begin_array();
    for n in &g.raised {
        w.string(n);
    }
    w.end_array();
    w.key("warnings").begin_array();
    for n in data.warnings.iter().chain(&g.warnings).chain(extra) {
        w.string(&n.message);
    }
    w.end_array();
    w.end_object();
    let mut s = w.finish();
    s.push('\n');
    s
}
