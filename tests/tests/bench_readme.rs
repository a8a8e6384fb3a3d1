//! The README's "Speed and size" block is what the committed bench/results.json renders
//! to (inloop_bench::render): rewrite both with `./build.sh bench`, never the block by hand.

use inloop_bench::render;

#[test]
fn the_readme_speed_block_is_the_committed_results() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../bench/results.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let results: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    let body = render::render(&results).unwrap_or_else(|e| panic!("{path}: {e}"));
    let readme = include_str!("../../README.md");
    assert!(
        readme.contains(&render::marked(&body)),
        "README.md's `speed` block is not what bench/results.json renders to: run ./build.sh bench \
         (or `cargo run -p inloop-bench --bin bench-report -- --render bench/results.json`)"
    );
}

#[test]
fn every_row_of_the_table_names_a_work_item_and_the_goals_are_the_issues() {
    let results: serde_json::Value =
        serde_json::from_str(include_str!("../../bench/results.json")).unwrap();
    let native = results["native"]["rows"].as_array().expect("native rows");
    for row in render::ROWS {
        assert!(
            native.iter().any(|r| r["id"] == row.ours),
            "no native timing of {}",
            row.ours
        );
    }
    let goals: Vec<(&str, f64)> = render::goals(&results).iter().map(|g| (g.0, g.2)).collect();
    assert_eq!(
        goals,
        [
            ("ess_log", 2.0),
            ("ess_soft", 5.0),
            ("calibrate_beam", 10.0),
            ("kalman", 100.0)
        ]
    );
}
