//! The clinic's outputs: the JSON report (schemas `inloop-clinic-run-v1` and
//! `inloop-clinic-v1`, documented in the README) and the README's generated Markdown.

use alloc::string::String;

use super::{
    claims, claims_over_seeds, default_sweep_sigmas, run_clinic, run_clinic_on, Claim, ClaimStats,
    ClinicConfig, ClinicResult, ClinicScene, ClinicSensor, RowModel, SweepPoint,
};
use crate::json::JsonWriter;
use inloop_core::error::Result;
use inloop_core::BeamModel;
use inloop_core::CalibrationReport;
use inloop_core::TemperatureFit;

fn write_model(w: &mut JsonWriter, key: &str, m: &BeamModel) {
    w.key(key).begin_object();
    w.field_number("z_hit", m.z_hit())
        .field_number("z_short", m.z_short())
        .field_number("z_max", m.z_max())
        .field_number("z_rand", m.z_rand())
        .field_number("sigma_hit", m.sigma_hit())
        .field_number("lambda_short", m.lambda_short())
        .field_number("max_range", m.max_range());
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

fn write_report(w: &mut JsonWriter, r: &CalibrationReport) {
    w.field_number("nll", r.mean_nll)
        .field_number("ece", r.ece)
        .field_number("max_calibration_error", r.max_calibration_error)
        .field_number("pit_chi2", r.pit_chi2)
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
        .field_number("posterior_error", p.posterior_error)
        .end_object();
}

fn write_claims(w: &mut JsonWriter, claims: &[Claim]) {
    w.key("claims").begin_array();
    for c in claims {
        w.begin_object()
            .field_string("id", c.id)
            .field_string("text", c.text)
            .field_string("book", &c.book.text())
            .field_number("ours", c.ours)
            .field_bool("pass", c.pass)
            .end_object();
    }
    w.end_array();
}

impl ClinicResult {
    /// This run as JSON (schema `inloop-clinic-run-v1`, documented in the README).
    pub fn write_json(&self, w: &mut JsonWriter) {
        w.begin_object();
        w.field_string("schema", "inloop-clinic-run-v1")
            .field_integer("seed", self.config.seed)
            .field_string("sensor", self.config.true_sensor.id());
        w.field_number("prior_error", self.prior_error);
        w.field_number("hand_tuned_half_coverage", self.hand_tuned_half_coverage);
        w.key("rows").begin_array();
        for r in &self.rows {
            let book = r.row.book();
            w.begin_object()
                .field_string("id", r.row.id())
                .field_string("label", r.row.label())
                .field_number("claimed_sigma_hit", r.eval.claimed_sigma_hit)
                .field_number("ess_percent", r.eval.ess_percent)
                .field_number("ess_particles", r.eval.ess_particles)
                .field_number("posterior_error", r.eval.posterior_error);
            write_report(w, &r.eval.report);
            write_row_model(w, &r.model);
            w.key("book");
            match book {
                Some(book) => {
                    w.begin_object();
                    w.field_number("sigma_hit", book.sigma_hit)
                        .field_number("nll", book.nll)
                        .field_number("ece", book.ece)
                        .field_number("ess_percent", book.ess_percent)
                        .field_number("posterior_error", book.posterior_error);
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
        w.end_object();
        w.key("likelihood_field").begin_object();
        let lf = &self.likelihood_field;
        w.field_number("z_hit", lf.model.z_hit)
            .field_number("z_rand", lf.model.z_rand)
            .field_number("sigma_hit", lf.model.sigma_hit);
        write_report(w, &lf.report);
        w.key("bulges").begin_array();
        for &b in &lf.bulges {
            w.integer(b as u64);
        }
        w.end_array();
        w.end_object();
        write_claims(w, &claims(self));
        w.end_object();
    }

    /// This run alone as a JSON document.
    pub fn to_json(&self) -> String {
        let mut w = JsonWriter::new();
        self.write_json(&mut w);
        w.finish()
    }
}

fn write_claim_stats(w: &mut JsonWriter, key: &str, count: usize, stats: &[ClaimStats]) {
    w.key(key).begin_object();
    w.field_integer("count", count as u64);
    w.key("claims").begin_array();
    for s in stats {
        w.begin_object()
            .field_string("id", s.id)
            .field_number("mean", s.mean)
            .field_number("sd", s.sd)
            .field_integer("holds", s.holds as u64)
            .field_integer("seeds", s.seeds as u64)
            .end_object();
    }
    w.end_array();
    w.end_object();
}

/// The full report the example prints with `--json` and the widget can reproduce: the
/// run on `config`, its full sweep and the claims over `extra_seeds` further seeds, then the
/// same clinic with the range-dependent LiDAR. Schema `inloop-clinic-v1` (README).
pub fn clinic_report_json(config: &ClinicConfig, extra_seeds: usize) -> Result<String> {
    let scene = ClinicScene::build(config)?;
    let book = run_clinic_on(&scene)?;
    let sweep = scene.sweep(&default_sweep_sigmas())?;
    let book_stats = claims_over_seeds(config, extra_seeds)?;
    let range_config = ClinicConfig {
        true_sensor: ClinicConfig::range_dependent().true_sensor,
        ..config.clone()
    };
    let range = run_clinic(&range_config)?;
    let range_stats = claims_over_seeds(&range_config, extra_seeds)?;

    let mut w = JsonWriter::new();
    w.begin_object().field_string("schema", "inloop-clinic-v1");
    w.key("book_run");
    book.write_json(&mut w);
    w.key("sweep").begin_array();
    for p in &sweep {
        write_sweep_point(&mut w, p);
    }
    w.end_array();
    write_claim_stats(&mut w, "seeds", extra_seeds, &book_stats);
    w.key("range_dependent_run");
    range.write_json(&mut w);
    write_claim_stats(&mut w, "range_dependent_seeds", extra_seeds, &range_stats);
    w.end_object();
    Ok(w.finish())
}

/// The table as Markdown, ours beside the book's (in parentheses, for the chapter's own
/// sensor and rows), exactly as the README shows it.
pub fn markdown_table(r: &ClinicResult) -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| model | claimed σ_hit | held-out NLL | ECE | ESS after one update | posterior error |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|");
    let show_book = r.config.is_book_sensor();
    for row in &r.rows {
        let e = &row.eval;
        let mut cells = [
            alloc::format!("{:.3} m", e.claimed_sigma_hit),
            alloc::format!("{:.3}", e.report.mean_nll),
            alloc::format!("{:.4}", e.report.ece),
            alloc::format!("{:.2}%", e.ess_percent),
            alloc::format!("{:.3} m", e.posterior_error),
        ];
        if let (true, Some(b)) = (show_book, row.row.book()) {
            let book = [
                alloc::format!(" (book {:.3})", b.sigma_hit),
                alloc::format!(" ({:.3})", b.nll),
                alloc::format!(" ({:.4})", b.ece),
                alloc::format!(" ({:.2}%)", b.ess_percent),
                alloc::format!(" ({:.3})", b.posterior_error),
            ];
            for (cell, b) in cells.iter_mut().zip(book) {
                cell.push_str(&b);
            }
        }
        let _ = writeln!(s, "| {} | {} |", row.row.label(), cells.join(" | "));
    }
    s
}

/// The claims report as Markdown: the book seed's verdict and the record over the seeds.
pub fn markdown_claims(seed: u64, book: &[Claim], stats: &[ClaimStats]) -> String {
    use core::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "| claim | book | ours (seed {seed}) | verdict | over {} seeds |",
        stats.first().map_or(0, |x| x.seeds)
    );
    let _ = writeln!(s, "|---|---|---|---|---|");
    for (c, st) in book.iter().zip(stats) {
        let _ = writeln!(
            s,
            "| `{}` {} | {} | {:.4} | {} | {:.4} ± {:.4}, holds {}/{} |",
            c.id,
            c.text,
            c.book,
            c.ours,
            if c.pass { "PASS" } else { "**FAIL**" },
            st.mean,
            st.sd,
            st.holds,
            st.seeds
        );
    }
    s
}

/// The README's generated block: for the chapter's sensor and for the range-dependent
/// LiDAR, the table and the claims report on `config`'s seed and `extra_seeds` robustness
/// seeds, between markers a test compares against the README.
pub fn readme_block(config: &ClinicConfig, extra_seeds: usize) -> Result<String> {
    let mut s = String::from(README_BEGIN);
    let range_config = ClinicConfig {
        true_sensor: ClinicConfig::range_dependent().true_sensor,
        ..config.clone()
    };
    for (title, cfg) in [
        ("The chapter's sensor (book numbers in parentheses)", config),
        ("The range-dependent LiDAR (`RangeDependentSensor::lidar()`; the chapter prints no numbers for it)", &range_config),
    ] {
        let run = run_clinic(cfg)?;
        let stats = claims_over_seeds(cfg, extra_seeds)?;
        s.push_str("\n\n**");
        s.push_str(title);
        s.push_str("**\n\n");
        s.push_str(&markdown_table(&run));
        s.push('\n');
        s.push_str(&markdown_claims(cfg.seed, &claims(&run), &stats));
    }
    s.push('\n');
    s.push_str(README_END);
    Ok(s)
}

/// Marks the start of the README's generated block.
pub const README_BEGIN: &str =
    "<!-- clinic:begin — generated by `cargo run --release --example clinic -- --markdown`; do not edit -->";
/// Marks the end of the README's generated block.
pub const README_END: &str = "<!-- clinic:end -->";
