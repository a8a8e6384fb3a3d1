//! The table's orderings on the book seed, asserted from the rows themselves (not from
//! the claims code), and the README's honesty: its errata sort exactly the claims that
//! fail or are unsettled over the distribution seeds, its generated register and the
//! page's baked verdicts are the ones the engine computes today.

use std::sync::OnceLock;

use inloop_lab::clinic::{seed_runs, ClaimKind, Distributions, Outcome};
use inloop_lab::{
    claims, readme_blocks_from, readme_distributions, register, run_clinic, ClinicConfig,
    ClinicResult, ClinicRow, BAKED_DISTRIBUTION_PATH, README_COMMAND,
};

/// The chapter's clinic claims that fail over the distribution seeds (in the order
/// `claims` lists them). Each is in the README's errata, under the cause it names.
const FAILS: &[&str] = &[
    "hand_half_interval_about",
    "hand_below_diagonal",
    "em_ll_start",
    "em_ll_end",
    "em_ece",
    "true_ece",
    "em_z_rand",
    "unit_shift",
    "plain_pit_piles_in_histogram",
    "temperature_keeps_order",
    "cell_hand_tuned_posterior_error",
    "cell_em_nll",
    "cell_em_posterior_error",
    "cell_best_nll_width_nll",
    "cell_best_nll_width_posterior_error",
    "cell_temperature_nll_nll",
    "cell_temperature_nll_posterior_error",
    "cell_temperature_ece_nll",
    "cell_temperature_ece_ece",
    "cell_temperature_ece_ess_percent",
    "cell_temperature_ece_posterior_error",
    "cell_true_sensor_nll",
    "cell_true_sensor_posterior_error",
    "cal_ess_gain",
    "hand_ece_ratio",
    "hand_correction",
    "hand_correction_of_true",
    "family_largest",
];

/// The chapter's clinic claims whose verdict over the seeds is unsettled.
const UNSETTLED: &[&str] = &[
    "hand_chi2",
    "sweep_3cm_one_particle",
    "sweep_ess_collapses",
    "sweep_ess_collapses_3cm",
    "overconfident_widens_s",
    "cal_lowest_ece",
    "cal_beats_em_error",
    "cal_lowest_error",
    "cal_largest_ess",
    "hand_worst_ess",
    "hand_worst_error",
    "ex5_optima_differ",
    "ex6_bulge_max",
    "ex6_bulge_max_relative",
];

/// The rest of the register's failing claims (instruments, filters, exercises, sentences:
/// deterministic, on fixed seeds).
const REGISTER_FAILS: &[&str] = &[
    "overcount_covariance",
    "overcount_residuals_consistent",
    "lemma_kappa_2",
    "identifiable_few_hundred",
    "trainer_r",
    "trainer_q",
    "odometry_alphas",
    "five_equations",
    "recovery_impossible",
    "recovery_ess_lab",
    "recovery_ess_premise",
    "recovery_impossible_premise",
];

/// Claims whose book figure fails against the chapter's own numbers, by the same rule.
const BOOK_ITSELF_FAILS: &[&str] = &[
    "lemma_kappa_2",
    "five_equations",
    "cal_ess_gain",
    "hand_ece_ratio",
    "hand_correction_of_true",
    "family_largest",
];

/// The clinic's distribution, computed once for every test that reads it, the seeds split
/// between two threads (the runs are put back in seed order, so nothing depends on it).
fn distributions() -> &'static Distributions {
    static D: OnceLock<Distributions> = OnceLock::new();
    D.get_or_init(|| {
        let runner = |config: &ClinicConfig, seeds: &[u64]| {
            let (a, b) = seeds.split_at(seeds.len() / 2);
            std::thread::scope(|scope| {
                let first = scope.spawn(|| seed_runs(config, a));
                let mut runs = seed_runs(config, b)?;
                let mut out = first.join().expect("a clinic thread panicked")?;
                out.append(&mut runs);
                Ok(out)
            })
        };
        readme_distributions(&runner).expect("the distribution computes")
    })
}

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
fn verdicts_over_the_seeds_are_exactly_the_documented_errata() {
    let d = distributions();
    let book = &d.book;
    let chapter: Vec<_> = claims(&book.run)
        .into_iter()
        .zip(&book.over.claims)
        .filter(|(c, _)| c.kind == ClaimKind::Chapter)
        .collect();
    let with = |outcome: Outcome| -> Vec<&str> {
        chapter
            .iter()
            .filter(|(_, st)| st.distribution.verdict == outcome)
            .map(|(c, _)| c.id)
            .collect()
    };
    assert_eq!(
        with(Outcome::Fails),
        FAILS,
        "update the README's errata and FAILS together"
    );
    assert_eq!(
        with(Outcome::Unsettled),
        UNSETTLED,
        "update the README's errata and UNSETTLED together"
    );
    let reg = register().expect("the register runs");
    let rest: Vec<&str> = reg
        .engine
        .iter()
        .chain(&reg.exercises)
        .filter(|c| !c.pass && c.kind != ClaimKind::Definitional)
        .map(|c| c.id)
        .collect();
    assert_eq!(
        rest, REGISTER_FAILS,
        "update the README's errata and REGISTER_FAILS together"
    );
    // Definitional checks cannot be wrong: an echo, identity or constant that fails is a bug.
    for c in reg.engine.iter().chain(&reg.exercises) {
        assert!(
            c.kind != ClaimKind::Definitional || c.pass,
            "`{}` fails",
            c.id
        );
    }
    let clinic = claims(&book.run);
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
    for id in FAILS
        .iter()
        .chain(UNSETTLED)
        .chain(REGISTER_FAILS)
        .chain(BOOK_ITSELF_FAILS)
    {
        assert!(
            errata.contains(&format!("`{id}`")),
            "the errata do not explain `{id}`"
        );
    }
}

#[test]
fn the_readme_and_the_bake_show_what_the_engine_computes() {
    let d = distributions();
    let readme = include_str!("../../README.md");
    for block in readme_blocks_from(d).expect("the README's blocks compute") {
        assert!(
            readme.contains(&block.marked()),
            "README.md's generated block `{}` is stale: rewrite it with\n  {README_COMMAND}",
            block.name
        );
    }
    let baked = std::fs::read_to_string(format!(
        "{}/../{BAKED_DISTRIBUTION_PATH}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("the baked verdicts are readable");
    assert!(
        baked == d.baked_source(),
        "{BAKED_DISTRIBUTION_PATH} is stale: rewrite it with\n  {README_COMMAND}"
    );
}
