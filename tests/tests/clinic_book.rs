//! The table's orderings on the book seed, asserted from the rows themselves (not from
//! the claims code), and the README's honesty: its errata list exactly the claims that
//! fail, and its generated table is the one the engine computes today.

use inloop_lab::{
    claims, readme_blocks, register, run_clinic, ClinicConfig, ClinicResult, ClinicRow,
    README_COMMAND,
};

/// Clinic claims of the chapter that fail in our computation on the book seed, in the
/// order `claims` lists them. Each has an entry in the README's "Errata" section giving
/// the numbers and the reason.
const ERRATA: &[&str] = &[
    "hand_chi2",
    "hand_half_interval_about",
    "hand_below_diagonal",
    "sweep_3cm_one_particle",
    "sweep_ess_collapses",
    "em_ll_end",
    "em_ece",
    "true_ece",
    "unit_shift",
    "plain_pit_piles_in_histogram",
    "temperature_keeps_order",
    "cell_hand_tuned_posterior_error",
    "cell_em_nll",
    "cell_em_ece",
    "cell_best_nll_width_nll",
    "cell_temperature_nll_nll",
    "cell_temperature_ece_sigma_hit",
    "cell_temperature_ece_nll",
    "cell_temperature_ece_ece",
    "cell_temperature_ece_ess_percent",
    "cell_true_sensor_nll",
    "cell_true_sensor_ece",
    "cal_widened",
    "cal_lowest_ece",
    "cal_lowest_error",
    "nll_gap",
    "cal_largest_ess",
    "cal_ess_gain",
    "cal_error_gain",
    "hand_ece_ratio",
    "hand_correction",
    "family_largest",
    "ex6_bulge_max",
];

/// The rest of the register's failing claims (instruments, filters, exercises).
const REGISTER_ERRATA: &[&str] = &[
    "overcount_covariance",
    "lemma_kappa_2",
    "identifiable_few_hundred",
    "recovery_impossible",
];

/// Claims whose book figure fails against the chapter's own numbers.
const BOOK_ITSELF_FAILS: &[&str] = &[
    "lemma_kappa_2",
    "cal_ess_gain",
    "hand_ece_ratio",
    "family_largest",
];

fn book() -> ClinicResult {
    run_clinic(&ClinicConfig::book()).expect("the book configuration runs")
}

#[test]
fn orderings_the_chapter_states_hold_on_the_book_seed() {
    let r = book();
    let nll = |row| r.row(row).eval.report.mean_nll;
    let ece = |row| r.row(row).eval.report.ece;
    use ClinicRow::*;
    let fitted = [Em, BestNllWidth, TemperatureNll, TemperatureEce];

    // EM fits the weights as well as the width, so it wins the NLL column among fitted rows.
    for other in [BestNllWidth, TemperatureNll, TemperatureEce] {
        assert!(
            nll(Em) < nll(other),
            "EM {} vs {:?} {}",
            nll(Em),
            other,
            nll(other)
        );
    }
    // The true sensor scores best of the chapter's rows; no temperature closes the gap.
    // (The learned model, trained on this very sensor, may tie it: it is not in the
    // chapter's table.)
    for other in ClinicRow::ALL
        .into_iter()
        .filter(|&o| o != TrueSensor && inloop_lab::clinic::book_row(o).is_some())
    {
        assert!(nll(TrueSensor) < nll(other), "{other:?}");
    }
    // The hand-tuned model is the worst calibrated by far, and its PIT is a U.
    for other in fitted {
        assert!(ece(HandTuned) > 2.0 * ece(other), "{other:?}");
    }
    let h = &r.row(HandTuned).eval.report.pit_histogram;
    let middle = h[5..10].iter().sum::<usize>() as f64 / 5.0;
    assert!(
        h[0] as f64 > 2.0 * middle && h[14] as f64 > 2.0 * middle,
        "{h:?}"
    );
    // EM's zero-weight trap: z_short starts at 0 and stays exactly 0; z_rand absorbs it.
    assert_eq!(r.em.model.z_short(), 0.0);
    assert!(r.em.model.z_rand() > r.config.hand_tuned.z_rand());
    // EM widens sigma_hit toward the truth, and is still worse calibrated than the truth.
    assert!((r.em.model.sigma_hit() - inloop_lab::BOOK_TRUE_SENSOR.sigma_hit()).abs() < 0.015);
    assert!(ece(Em) > ece(TrueSensor));
    // Every temperature widens the Tuesday model.
    for fit in [&r.best_width, &r.temperature_nll, &r.temperature_ece] {
        assert!(fit.scale > 1.5, "{fit:?}");
    }
}

fn readme_errata() -> &'static str {
    include_str!("../../README.md")
        .split_once("\n## Errata\n")
        .map(|(_, rest)| rest.split_once("\n## ").map_or(rest, |(errata, _)| errata))
        .expect("the README has an Errata section")
}

#[test]
fn failing_claims_are_exactly_the_documented_errata() {
    let r = book();
    let clinic = claims(&r);
    let failing: Vec<&str> = clinic.iter().filter(|c| !c.pass).map(|c| c.id).collect();
    assert_eq!(
        failing, ERRATA,
        "update the README's errata and this list together"
    );
    let reg = register().expect("the register runs");
    let rest: Vec<&str> = reg
        .engine
        .iter()
        .chain(&reg.exercises)
        .filter(|c| !c.pass)
        .map(|c| c.id)
        .collect();
    assert_eq!(
        rest, REGISTER_ERRATA,
        "update the README's errata and this list together"
    );
    let mut itself: Vec<&str> = clinic
        .iter()
        .chain(&reg.engine)
        .chain(&reg.exercises)
        .filter(|c| c.book_itself_holds() == Some(false))
        .map(|c| c.id)
        .collect();
    itself.sort_unstable();
    let mut want = BOOK_ITSELF_FAILS.to_vec();
    want.sort_unstable();
    assert_eq!(itself, want, "claims the chapter's own numbers contradict");
    let errata = readme_errata();
    for id in ERRATA.iter().chain(REGISTER_ERRATA) {
        assert!(
            errata.contains(&format!("`{id}`")),
            "the errata do not explain `{id}`"
        );
    }
}

#[test]
fn the_readme_shows_what_the_engine_computes() {
    let readme = include_str!("../../README.md");
    for block in readme_blocks().expect("the blocks compute") {
        assert!(
            readme.contains(&block.marked()),
            "README.md's generated block `{}` is stale: rewrite it with\n  {README_COMMAND}",
            block.name
        );
    }
}
