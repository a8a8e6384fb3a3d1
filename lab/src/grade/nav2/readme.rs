//! The README's generated `nav2` block: the nav2 score of `tests/data/`'s LiDAR log under
//! the hand-tuned AMCL file and its likelihood-field twin, beside Chapter 10's score of the
//! same files, with the conventions that differ measured on the same readings.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

use super::files::{chapter10_given, nav2_grade_files, params_of};
use super::reading::{Nav2Readings, Nav2ScanReader};
use crate::grade::data::ScanReader;
use crate::grade::error::GradeResult;
use crate::grade::model::ModelChoice;
use crate::grade::run::{GradeConfig, GradeRow};
use crate::grade::simulated::{
    apartment_map, clinic_scan_csv, clinics, hand_tuned_amcl_yaml, AMCL_YAML, MAP_PGM, MAP_YAML,
};
use crate::grade::GradeMap;
use crate::world::{cast_ray, wrap_angle};

/// The hand-tuned AMCL file with `laser_model_type` switched to the likelihood field.
pub fn likelihood_field_twin() -> String {
    hand_tuned_amcl_yaml().replace(
        "laser_model_type: \"beam\"",
        "laser_model_type: \"likelihood_field\"",
    )
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// nav2's `z*` minus the exact traversal's, per reading of `data` (the Chapter 10 cast
/// of `grade::data`, from the same pose and bearing).
fn z_star_shifts(data: &Nav2Readings, map: &GradeMap) -> Vec<f64> {
    let (ox, oy) = map.origin;
    let mut out = Vec::with_capacity(data.readings.len());
    for r in &data.readings {
        let s = data.scan_of(r);
        let bearing = wrap_angle(s.setup.angle_min + f64::from(r.beam) * s.setup.angle_increment);
        let exact = cast_ray(
            &map.grid,
            s.pose.x - ox,
            s.pose.y - oy,
            s.pose.theta + bearing,
            s.setup.range_max,
        );
        out.push(r.z_star - exact);
    }
    out
}

/// The block's Markdown.
pub fn nav2_block_body() -> GradeResult<String> {
    let (yaml, pgm) = apartment_map();
    let map = GradeMap::load(&yaml, MAP_YAML, &pgm, MAP_PGM)?;
    let nav2_map = super::cells::Nav2Map::load(&yaml, MAP_YAML, &pgm, MAP_PGM)?;
    let (stem, clinic) = &clinics()[1];
    let csv = clinic_scan_csv(clinic)?;
    let file = format!("scans_{stem}.csv");
    let config = GradeConfig::default();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "`tests/data/{file}` on `tests/data/apartment.yaml`, split and PIT draws from seed {}; held-out NLL (nats per beam), ECE and PIT p-value.\n",
        config.seed
    );
    s.push_str(
        "| AMCL file | score | row | held-out NLL | ECE | PIT p |\n|---|---|---|---|---|---|\n",
    );
    let mut downstream = String::new();
    let mut shifts = Vec::new();
    let mut cell = 0.0;
    for (label, text) in [
        ("hand-tuned, beam", hand_tuned_amcl_yaml()),
        ("hand-tuned, likelihood_field", likelihood_field_twin()),
    ] {
        let choice = ModelChoice::from_file(&text, AMCL_YAML)?;
        let mut reader = ScanReader::new(&file, &map, choice.range_window());
        reader.push(csv.as_bytes())?;
        let readings = reader.finish()?;
        let c10 = chapter10_given(&readings, &choice, &config)?;
        let _ = writeln!(
            s,
            "| {label} | Chapter 10 (`--score chapter10`) | given | {:.3} | {:.3} | {:.3} |",
            c10.mean_nll,
            c10.ece,
            c10.pit_p_value()
        );
        let params = params_of(&choice);
        let mut nav2 = Nav2ScanReader::new(&file, nav2_map.clone(), &params);
        nav2.push(csv.as_bytes())?;
        let data = nav2.finish()?;
        let (g, _) = nav2_grade_files(&data, &choice, &config, None)?;
        for row in [GradeRow::Given, g.written] {
            let r = &g.row(row).report;
            let _ = writeln!(
                s,
                "| {label} | nav2 (`--score nav2`) | {} | {:.3} | {:.3} | {:.3} |",
                row.id_nav2(),
                r.mean_nll,
                r.ece,
                r.pit_p_value()
            );
        }
        let d = &g.downstream;
        for (name, t) in ["given", "written"].iter().zip(&d.tiles) {
            let _ = writeln!(
                downstream,
                "| {label} | {name} | {:.1} | {:.3} | {:.1} | {:.3} |",
                t[0].ess, t[0].error, t[1].ess, t[1].error
            );
        }
        if shifts.is_empty() {
            shifts = z_star_shifts(&data, &map);
            cell = data.map.scale;
        }
        if label.ends_with("field") {
            let _ = writeln!(
                s,
                "\nThe likelihood field sets aside {} of {} readings (logged at `range_max`); the beam model grades them at its `z_max` atom.",
                data.tally.set_aside[1], data.tally.readings
            );
        }
    }
    let n = shifts.len();
    let beyond = shifts.iter().filter(|d| d.abs() > cell).count();
    let positive = shifts.iter().filter(|&&d| d > 0.0).count();
    let med = median(&mut shifts);
    let _ = writeln!(
        s,
        "\nnav2's `z*` (Bresenham on AMCL's half-cell-shifted cells, range between cell indices) minus the exact traversal's: median {:.4} m, longer on {:.1}% of the {n} beams, more than one cell ({:.2} m) apart on {:.1}%.\n",
        med,
        100.0 * positive as f64 / n as f64,
        cell,
        100.0 * beyond as f64 / n as f64
    );
    s.push_str("Downstream, 100 displaced clouds of 150 particles about the held-out poses:\n\n| AMCL file | model | ESS, nav2's 1 + Σ pz³ | error (m) | ESS, product of densities | error (m) |\n|---|---|---|---|---|---|\n");
    s.push_str(&downstream);
    Ok(s)
}
