//! The clinic's outputs: the JSON report (schemas `inloop-clinic-run-v2` and
//! `inloop-clinic-v1`, documented in the README) and the README's generated Markdown.

use alloc::string::String;
use alloc::vec::Vec;

use super::run::run_clinic_on;
use super::{
    baked_distribution, book_row, claims, default_sweep_sigmas, over_seeds, row_intervals, Claim,
    ClaimKind, ClaimStats, ClinicConfig, ClinicResult, ClinicRow, ClinicScene, ClinicSensor,
    Column, Distribution, Outcome, OverSeeds, RowModel, Rule, SweepPoint, CELL_COLUMNS,
};
use crate::report_json::write_calibration_report;
use inloop_core::error::Result;
use inloop_core::BeamModel;
use inloop_core::CalibrationIntervals;
use inloop_core::TemperatureFit;
use inloop_files::JsonWriter;

fn write_model(w: &mut JsonWriter, key: &str, m: &BeamModel) {
    w.key(key).begin_object();
    crate::report_json::write_beam_fields(w, m);
    w.end_object();
}

fn write_row_model(w: &mut JsonWriter, m: &RowModel) {
    match m {
        RowModel::Beam(b) | RowModel::Sensor(ClinicSensor::Beam(b)) => write_model(w, "model", b),
        RowModel::Learned(l) => {
            w.key("model").begin_object();
            w.field_string("kind", "learned_beam_net")
                .field_integer("hidden", l.net().hidden() as u64)
                .field_number("lambda_short", l.lambda_short())
                .field_number("scale", l.scale());
            w.end_object();
        }
        RowModel::Sensor(ClinicSensor::RangeDependent(_)) => {
            w.key("model").begin_object();
            w.field_string("kind", "range_dependent_lidar");
            w.end_object();
        }
    }
}

fn write_fit(w: &mut JsonWriter, key: &str, f: &TemperatureFit) {
    w.key(key).begin_object();
    w.field_number("scale", f.scale)
        .field_number("objective", f.objective)
        .field_integer("evaluations", f.evaluations as u64);
    w.end_object();
}

fn write_sweep_point(w: &mut JsonWriter, p: &SweepPoint) {
    w.begin_object()
        .field_number("sigma_hit", p.sigma_hit)
        .field_number("ece", p.ece)
        .field_number("pit_chi2", p.pit_chi2)
        .field_number("nll", p.mean_nll)
        .field_number("ess_percent", p.ess_percent)
        .field_number("ess_particles", p.ess_particles)
        .field_number("ess_particles_median", p.ess_particles_median)
        .field_number("posterior_error", p.posterior_error)
        .end_object();
}

/// A claim's verdict over the distribution seeds as JSON (`null` where there is none).
pub(crate) fn write_distribution(w: &mut JsonWriter, d: Option<Distribution>) {
    w.key("distribution");
    let Some(d) = d else {
        w.null();
        return;
    };
    w.begin_object()
        .field_integer("seeds", d.seeds as u64)
        .field_integer("holds", d.holds as u64)
        .field_string("verdict", d.verdict.id());
    match d.rule {
        Rule::Share => {
            w.field_string("rule", "share");
        }
        Rule::Interval { lo, hi } => {
            w.field_string("rule", "interval");
            w.key("interval")
                .begin_array()
                .number(lo)
                .number(hi)
                .end_array();
        }
    }
    w.end_object();
}

fn write_claims(w: &mut JsonWriter, sensor: &str, claims: &[Claim]) {
    w.key("claims").begin_array();
    for c in claims {
        w.begin_object()
            .field_string("id", c.id)
            .field_integer("line", c.line as u64)
            .field_string("kind", c.kind.id())
            .field_string("text", c.text)
            .field_string("reading", c.reading)
            .field_string("book", &c.book.text())
            .field_number("book_value", c.book.figure().value())
            .field_number("ours", c.ours)
            .field_bool("pass", c.pass);
        write_distribution(w, baked_distribution(sensor, c.id));
        w.key("book_itself");
        match (c.book_itself, c.book_itself_holds()) {
            (Some(value), Some(pass)) => {
                w.begin_object()
                    .field_number("value", value)
                    .field_bool("pass", pass)
                    .end_object();
            }
            _ => {
                w.null();
            }
        }
        w.end_object();
    }
    w.end_array();
}

fn write_intervals(w: &mut JsonWriter, i: &CalibrationIntervals) {
    w.key("bootstrap").begin_object();
    w.field_number("level", i.level)
        .field_integer("resamples", i.resamples as u64);
    for (key, interval) in [
        ("ece", i.ece),
        ("pit_chi2", i.pit_chi2),
        ("nll", i.mean_nll),
    ] {
        w.key(key)
            .begin_array()
            .number(interval.lo)
            .number(interval.hi)
            .end_array();
    }
    w.end_object();
}

impl ClinicResult {
    /// This run as JSON (schema `inloop-clinic-run-v2`, documented in the README).
    pub fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field_string("schema", "inloop-clinic-run-v2")
            .field_integer("seed", self.config.seed)
            .field_string("sensor", self.config.true_sensor.id());
        w.field_number("prior_error", self.prior_error);
        w.field_number("hand_tuned_half_coverage", self.hand_tuned_half_coverage);
        w.key("rows").begin_array();
        for r in &self.rows {
            let book = book_row(r.row);
            w.begin_object()
                .field_string("id", r.row.id())
                .field_string("label", r.row.label())
                .field_number("claimed_sigma_hit", r.eval.claimed_sigma_hit)
                .field_number("ess_percent", r.eval.ess_percent)
                .field_number("ess_particles", r.eval.ess_particles)
                .field_number("ess_particles_median", r.eval.ess_particles_median)
                .field_number("posterior_error", r.eval.posterior_error);
            write_calibration_report(w, &r.eval.report);
            write_row_model(w, &r.model);
            w.key("book");
            match book {
                Some(book) => {
                    w.begin_object();
                    w.field_integer("line", book.line as u64);
                    for column in Column::ALL {
                        w.field_number(column.id(), book.get(column).value());
                    }
                    w.end_object();
                }
                None => {
                    w.null();
                }
            }
            w.end_object();
        }
        w.end_array();
        w.key("em").begin_object();
        w.field_numbers("mean_log_likelihood", &self.em.mean_log_likelihood);
        write_model(w, "initial", &self.config.hand_tuned);
        write_model(w, "fitted", &self.em.model);
        w.end_object();
        w.key("temperature").begin_object();
        write_fit(w, "best_width", &self.best_width);
        write_fit(w, "nll", &self.temperature_nll);
        write_fit(w, "ece", &self.temperature_ece);
        write_fit(w, "best_ece_width", &self.probes.best_ece_width);
        w.end_object();
        let p = &self.probes;
        w.key("probes").begin_object();
        w.key("hand_detection").begin_array();
        for &(n, share) in &p.hand_detection {
            w.begin_array().integer(n as u64).number(share).end_array();
        }
        w.end_array();
        w.field_number("true_plain_pit_chi2", p.true_plain_pit.pit_chi2)
            .field_number("temperature_reorders", p.temperature_reorders)
            .field_number("unit_shift", p.unit_shift);
        w.end_object();
        w.key("likelihood_field").begin_object();
        let lf = &self.likelihood_field;
        w.field_number("z_hit", lf.model.z_hit)
            .field_number("z_rand", lf.model.z_rand)
            .field_number("sigma_hit", lf.model.sigma_hit);
        write_calibration_report(w, &lf.report);
        w.key("bulges").begin_array();
        for &b in &lf.bulges {
            w.integer(b as u64);
        }
        w.end_array();
        w.end_object();
        write_claims(w, self.config.true_sensor.id(), &claims(self));
        w.end_object();
    }

    /// This run alone as a JSON document.
    pub fn to_json(&self) -> String {
        let mut w = JsonWriter::new();
        self.write_json(&mut w);
        w.finish()
    }
}

fn write_over_seeds(w: &mut JsonWriter, key: &str, o: &OverSeeds) {
    w.key(key).begin_object();
    w.field_integer("count", o.seeds as u64);
    w.key("claims").begin_array();
    for s in &o.claims {
        w.begin_object()
            .field_string("id", s.id)
            .field_string("kind", s.kind.id())
            .field_number("mean", s.spread.mean)
            .field_number("sd", s.spread.sd)
            .field_number("median", s.spread.median)
            .field_integer("holds", s.holds as u64)
            .field_integer("seeds", s.seeds as u64)
            .end_object();
    }
    w.end_array();
    w.key("rows").begin_array();
    for r in &o.rows {
        w.begin_object().field_string("id", r.row.id());
        for (column, spread) in CELL_COLUMNS.iter().zip(&r.cells) {
            w.key(column)
                .begin_object()
                .field_number("mean", spread.mean)
                .field_number("sd", spread.sd)
                .field_number("median", spread.median)
                .end_object();
        }
        w.end_object();
    }
    w.end_array();
    w.end_object();
}

fn write_row_intervals(w: &mut JsonWriter, key: &str, rows: &[(ClinicRow, CalibrationIntervals)]) {
    w.key(key).begin_array();
    for (row, intervals) in rows {
        w.begin_object().field_string("id", row.id());
        write_intervals(w, intervals);
        w.end_object();
    }
    w.end_array();
}

/// The full report the example prints with `--json` and the widget can reproduce: the
/// run on `config`, its full sweep, its bootstrap intervals and its record over
/// `extra_seeds` further seeds, then the same clinic with the range-dependent LiDAR.
/// Schema `inloop-clinic-v2` (README).
pub fn clinic_report_json(config: &ClinicConfig, extra_seeds: usize) -> Result<String> {
    let range_config = ClinicConfig {
        true_sensor: ClinicConfig::range_dependent().true_sensor,
        ..config.clone()
    };
    let mut w = JsonWriter::new();
    w.begin_object().field_string("schema", "inloop-clinic-v2");
    for (prefix, cfg) in [("book", config), ("range_dependent", &range_config)] {
        let scene = ClinicScene::build(cfg)?;
        let run = run_clinic_on(&scene)?;
        w.key(&alloc::format!("{prefix}_run"));
        run.write_json(&mut w);
        write_row_intervals(
            &mut w,
            &alloc::format!("{prefix}_bootstrap"),
            &row_intervals(&scene, &run)?,
        );
        write_over_seeds(
            &mut w,
            &alloc::format!("{prefix}_seeds"),
            &over_seeds(cfg, extra_seeds)?,
        );
        if prefix == "book" {
            w.key("sweep").begin_array();
            for p in &scene.sweep(&default_sweep_sigmas())? {
                write_sweep_point(&mut w, p);
            }
            w.end_array();
        }
    }
    w.end_object();
    Ok(w.finish())
}

/// The table as Markdown: each cell ours on the report's seed, `±` its standard deviation
/// over the robustness seeds, the 95% bootstrap interval of ECE and chi2 on the seed's own
/// readings in brackets, and the chapter's figure in parentheses (for the chapter's own
/// sensor and rows), exactly as the README shows it.
pub fn markdown_table(
    r: &ClinicResult,
    seeds: &OverSeeds,
    intervals: &[(ClinicRow, CalibrationIntervals)],
) -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| model | claimed σ_hit | held-out NLL | ECE | PIT χ² | ESS after one update | posterior error |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    let show_book = r.config.is_book_sensor();
    for row in &r.rows {
        let e = &row.eval;
        let spread = seeds
            .rows
            .iter()
            .find(|x| x.row == row.row)
            .map(|x| x.cells);
        let sd = |k: usize, digits: usize| {
            spread.map_or(String::new(), |c| {
                alloc::format!(" ±{:.*}", digits, c[k].sd)
            })
        };
        let boot = intervals
            .iter()
            .find(|(x, _)| *x == row.row)
            .map(|(_, i)| *i);
        let interval = |pick: fn(&CalibrationIntervals) -> inloop_core::Interval, digits: usize| {
            boot.map_or(String::new(), |b| {
                let i = pick(&b);
                alloc::format!(" [{:.*}, {:.*}]", digits, i.lo, digits, i.hi)
            })
        };
        let mut cells = [
            alloc::format!("{:.3} m{}", e.claimed_sigma_hit, sd(0, 3)),
            alloc::format!("{:.3}{}", e.report.mean_nll, sd(1, 3)),
            alloc::format!("{:.4}{}{}", e.report.ece, sd(2, 4), interval(|b| b.ece, 4)),
            alloc::format!(
                "{:.0}{}{}",
                e.report.pit_chi2,
                sd(3, 0),
                interval(|b| b.pit_chi2, 0)
            ),
            alloc::format!("{:.2}%{}", e.ess_percent, sd(4, 2)),
            alloc::format!("{:.3} m{}", e.posterior_error, sd(5, 3)),
        ];
        if let (true, Some(b)) = (show_book, book_row(row.row)) {
            let columns = [
                Some(Column::SigmaHit),
                Some(Column::Nll),
                Some(Column::Ece),
                None,
                Some(Column::EssPercent),
                Some(Column::PosteriorError),
            ];
            for (cell, column) in cells.iter_mut().zip(columns) {
                if let Some(column) = column {
                    cell.push_str(&alloc::format!(" ({})", b.get(column).printed));
                }
            }
        }
        let _ = writeln!(s, "| {} | {} |", row.row.label(), cells.join(" | "));
    }
    s
}

/// `text` safe inside a Markdown table cell (a `|` would end the cell).
pub fn cell_text(text: &str) -> String {
    text.replace('|', "\\|")
}

/// A claim's line in the chapter, or `-` for the project's own claims.
pub fn line_text(line: u32) -> String {
    if line == 0 {
        String::from("-")
    } else {
        alloc::format!("{line}")
    }
}

/// A distribution verdict as the README shows it: the outcome and the count it rests on.
pub fn verdict_text(d: &Distribution, kind: ClaimKind) -> String {
    let word = match d.verdict {
        Outcome::Holds => "**holds**",
        Outcome::Fails => "**fails**",
        Outcome::Unsettled => "**unsettled**",
    };
    let body = match d.rule {
        Rule::Share => alloc::format!("{word} on {}/{}", d.holds, d.seeds),
        Rule::Interval { lo, hi } => alloc::format!(
            "{word}: book {} [{}, {}] (as far out: {}/{})",
            if d.verdict == Outcome::Holds {
                "inside"
            } else {
                "outside"
            },
            crate::format::number(lo),
            crate::format::number(hi),
            d.holds,
            d.seeds
        ),
    };
    if kind == ClaimKind::Definitional {
        alloc::format!("definitional (not counted): {body}")
    } else {
        body
    }
}

/// The claims register as Markdown: each claim with its line in the chapter, the reading
/// it tests, the chapter's figure, ours and its one-draw test on the report's seed, the
/// verdict over the distribution seeds with its count, the same one-draw test on the
/// chapter's own numbers, and our figure's spread over the seeds (mean ± sd, median).
/// The project's own claims (no chapter line) get a table of their own.
pub fn markdown_claims(seed: u64, book: &[Claim], stats: &[ClaimStats]) -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let n = stats.first().map_or(0, |x| x.seeds);
    for project in [false, true] {
        let rows: Vec<(&Claim, &ClaimStats)> = book
            .iter()
            .zip(stats)
            .filter(|(c, _)| (c.kind == ClaimKind::Project) == project)
            .collect();
        if rows.is_empty() {
            continue;
        }
        if project {
            let _ = writeln!(
                s,
                "\nThe project's own claims (the learned model; no sentence of the chapter):\n"
            );
        }
        let _ = writeln!(
            s,
            "| line | claim | book | ours, seed {seed} | one draw | verdict over seeds 1-{n} | book against itself | ours over seeds 1-{n}: mean ± sd (median) |"
        );
        let _ = writeln!(s, "|---|---|---|---|---|---|---|---|");
        for (c, st) in rows {
            let reading = if c.reading.is_empty() {
                String::new()
            } else {
                alloc::format!(" (reading: {})", c.reading)
            };
            let itself = match (c.book_itself, c.book_itself_holds()) {
                (Some(v), Some(true)) => alloc::format!("{v:.4} pass"),
                (Some(v), Some(false)) => alloc::format!("{v:.4} **fail**"),
                _ => String::from("-"),
            };
            let _ = writeln!(
                s,
                "| {} | `{}` {} | {} | {} | {} | {} | {} | {} ± {} ({}) |",
                line_text(c.line),
                c.id,
                cell_text(&alloc::format!("{}{}", c.text, reading)),
                cell_text(&c.book.text()),
                crate::format::number(c.ours),
                if c.pass { "pass" } else { "fail" },
                verdict_text(&st.distribution, st.kind),
                itself,
                crate::format::number(st.spread.mean),
                crate::format::number(st.spread.sd),
                crate::format::number(st.spread.median),
            );
        }
    }
    s
}
