//! nav2's rules, checked on hand-worked cases: the half-cell shift, unknown and off-map
//! cells, one cell past the end, the `occ_dist` cap, the heap's tie order, the reading
//! rules, raw `pz` against the formulas, and the normalized densities integrating to 1.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use alloc::vec;
use alloc::vec::Vec;

use super::beam::Nav2Beam;
use super::cells::{Nav2Map, FREE, OCCUPIED, UNKNOWN};
use super::cspace::update_cspace;
use super::field::{endpoint_cell, field_score, BeamProfile, Nav2Field};
use super::heap::{Keyed, StdHeap};
use super::laser::{handling, Handling, LaserSetup};
use super::range::{calc_range, map_calc_range, Stop};
use inloop_core::BeamParams;
use inloop_files::amcl::{AmclParams, LaserModel};
use inloop_files::map::Cell;
use inloop_files::scans::{Pose2, Reading, Scan};

/// A map of `w × h` free cells at 0.05 m, corner at the origin, with `cells` set.
fn map_with(w: u32, h: u32, cells: &[(u32, u32, Cell)]) -> Nav2Map {
    let mut v = vec![Cell::Free; (w * h) as usize];
    for &(i, j, c) in cells {
        v[(i + j * w) as usize] = c;
    }
    Nav2Map::from_cells(w, h, 0.05, (0.0, 0.0), v)
}

#[test]
fn amcl_cells_are_centred_where_map_server_cells_begin() {
    let m = map_with(4, 4, &[]);
    let s = 0.05f32 as f64;
    assert_eq!(m.scale, s);
    // origin_x = 0 + (4 / 2) · scale.
    assert_eq!(m.origin_x, 2.0 * s);
    // map_server's cell 0 is [0, 0.05); AMCL's cell 0 is centred at 0, so x = 0.03 (in
    // map_server's cell 0) is AMCL's cell 1, and x = 0.02 is AMCL's cell 0.
    assert_eq!(m.gxwx(0.02), 0);
    assert_eq!(m.gxwx(0.03), 1);
    assert_eq!(m.gxwx(-0.02), 0);
    assert_eq!(m.gxwx(-0.03), -1);
    for i in 0..4 {
        // A cell's centre (MAP_WXGX) is map_server's lower edge of the same index.
        assert!((m.wxgx(i) - i as f64 * s).abs() < 1e-15);
        assert_eq!(m.gxwx(m.wxgx(i)), i);
    }
    // An odd size: integer division, origin + 2 cells for 5.
    let odd = map_with(5, 3, &[]);
    assert_eq!(odd.origin_x, 2.0 * s);
    assert_eq!(odd.origin_y, 1.0 * s);
    assert_eq!(odd.gywy(0.03), 1);
}

#[test]
fn occupancy_values_become_amcl_states() {
    let m = map_with(3, 1, &[(0, 0, Cell::Occupied), (1, 0, Cell::Unknown)]);
    assert_eq!(m.occ_state, vec![OCCUPIED, UNKNOWN, FREE]);
}

#[test]
fn map_calc_range_stops_at_unknown_and_off_map_cells() {
    let s = 0.05f32 as f64;
    let m = map_with(10, 3, &[(5, 1, Cell::Unknown)]);
    let (ox, oy) = (m.wxgx(1), m.wygy(1));
    // Unknown cell 5, laser in cell 1: 4 cells.
    let hit = calc_range(&m, ox, oy, 0.0, 10.0);
    assert_eq!(hit.stop, Stop::Unknown);
    assert!((hit.range - 4.0 * s).abs() < 1e-15);
    // Westwards the ray leaves the map at cell -1: 2 cells.
    let hit = calc_range(&m, ox, oy, core::f64::consts::PI, 10.0);
    assert_eq!(hit.stop, Stop::OffMap);
    assert!((hit.range - 2.0 * s).abs() < 1e-15);
    // A free map: the ray east leaves at column 10, 9 cells from the laser.
    let free = map_with(10, 3, &[]);
    let hit = calc_range(&free, ox, oy, 0.0, 10.0);
    assert_eq!(hit.stop, Stop::OffMap);
    assert!((hit.range - 9.0 * s).abs() < 1e-15);
}

#[test]
fn map_calc_range_checks_one_cell_past_the_end() {
    let s = 0.05f32 as f64;
    let with = |col| map_with(10, 3, &[(col, 1, Cell::Occupied)]);
    let (ox, oy) = (with(5).wxgx(1), with(5).wygy(1));
    // max_range 3 cells: the line ends in cell 4; nav2 looks at cell 5 too.
    let r = 3.0 * s;
    assert!((map_calc_range(&with(5), ox, oy, 0.0, r) - 4.0 * s).abs() < 1e-15);
    // An obstacle two past the end is not seen: the range is max_range itself.
    assert_eq!(map_calc_range(&with(6), ox, oy, 0.0, r), r);
    // In the end cell: 3 cells.
    assert!((map_calc_range(&with(4), ox, oy, 0.0, r) - 3.0 * s).abs() < 1e-15);
    // The laser's own cell occupied: 0.
    assert_eq!(map_calc_range(&with(1), ox, oy, 0.0, r), 0.0);
}

#[test]
fn map_calc_range_measures_between_cell_indices_on_a_diagonal() {
    let s = 0.05f32 as f64;
    let m = map_with(10, 10, &[(4, 3, Cell::Occupied)]);
    let (ox, oy) = (m.wxgx(1), m.wygy(1));
    // Heading to cell (7, 5): Bresenham from (1, 1), dx 6, dy 4, visits (2,2)? Its
    // cells: x 2: error 4, 8 ≥ 6, y 2; x 3: error 2, 4 < 6; x 4: error 6, 12 ≥ 6, y 3:
    // cell (4, 3), the obstacle, at index distance sqrt(9 + 4).
    let a = libm::atan2(4.0, 6.0);
    let got = map_calc_range(&m, ox, oy, a, libm::sqrt(52.0) * s);
    assert!((got - libm::sqrt(13.0) * s).abs() < 1e-15, "{got}");
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Item(f32, char);
impl Keyed for Item {
    fn key(&self) -> f32 {
        self.0
    }
}

fn drain(h: &mut StdHeap<Item>) -> Vec<char> {
    let mut out = Vec::new();
    while let Some(x) = h.pop() {
        out.push(x.1);
    }
    out
}

#[test]
fn the_heap_pops_ties_in_libstdcxx_order() {
    // Four equal keys pushed A, B, C, D sit as [A, B, C, D] (push never passes an equal
    // parent). Pop 1: D is taken out, the hole walks from the root into the right child
    // C (a tie takes the second child), D is pushed back at slot 2: [C, B, D], A out.
    // Pop 2: D out, hole: the even length 2 takes the single left child B: [B, D], C out.
    // Then B, then D.
    let mut h = StdHeap::new();
    for c in ['A', 'B', 'C', 'D'] {
        h.push(Item(0.0, c));
    }
    assert_eq!(drain(&mut h), vec!['A', 'C', 'B', 'D']);
    // Three ties: A; [B, C] after the even-length step; then B, C.
    for c in ['A', 'B', 'C'] {
        h.push(Item(0.0, c));
    }
    assert_eq!(drain(&mut h), vec!['A', 'B', 'C']);
    // A smaller key pushed later passes every larger parent and pops first.
    for (k, c) in [(2.0, 'x'), (1.0, 'y'), (3.0, 'z'), (0.5, 'w')] {
        h.push(Item(k, c));
    }
    assert_eq!(h.top(), Some(Item(0.5, 'w')));
    assert_eq!(drain(&mut h), vec!['w', 'y', 'x', 'z']);
}

#[test]
fn the_heap_keeps_its_invariant_and_sorts_distinct_keys() {
    // Brute force: for distinct keys, any heap pops in sorted order, and after every
    // operation no parent's key exceeds its child's.
    let mut rng = inloop_core::Rng::seed_from_u64(19);
    for n in 1..40 {
        let mut h = StdHeap::new();
        let mut keys: Vec<f32> = (0..n).map(|i| i as f32).collect();
        for i in (1..keys.len()).rev() {
            keys.swap(i, rng.below(i + 1));
        }
        for &k in &keys {
            h.push(Item(k, 'k'));
            let v = h.as_slice();
            assert!((1..v.len()).all(|c| v[(c - 1) / 2].0 <= v[c].0));
        }
        let mut out = Vec::new();
        while let Some(x) = h.pop() {
            out.push(x.0);
            let v = h.as_slice();
            assert!((1..v.len()).all(|c| v[(c - 1) / 2].0 <= v[c].0));
        }
        assert!(out.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(out.len(), n);
    }
}

#[test]
fn occ_dist_cap_is_int_of_max_dist_over_the_float32_resolution() {
    // 2.0 / 0.05f = 39.9999994...: 39 cells, where the double 0.05 would give 40.
    assert_eq!((2.0 / (0.05f32 as f64)) as i64, 39);
    assert_eq!((2.0f64 / 0.05) as i64, 40);
    let m = map_with(60, 1, &[(0, 0, Cell::Occupied)]);
    let occ = update_cspace(&m, 2.0);
    assert_eq!(occ.cell_radius, 39);
    for k in 0..60usize {
        let want = if k <= 39 {
            (k as f64 * m.scale) as f32
        } else {
            2.0
        };
        assert_eq!(occ.dist[k], want, "cell {k}");
    }
    // Distances run to 1.95 m, then jump to the cap.
    assert!((f64::from(occ.dist[39]) - 1.95).abs() < 1e-6);
    // Off the map, the cap as the double.
    assert_eq!(occ.at(&m, -1, 0), 2.0);
    assert_eq!(occ.at(&m, 0, 5), 2.0);
}

#[test]
fn occ_dist_is_the_distance_to_the_source_that_reached_a_cell_first() {
    // Obstacles at (0, 0) and (4, 2) on a 5 × 3 map. Every cell's occ_dist is the
    // distance to some obstacle, so never below the exact transform, and equal to it
    // at the obstacles and their four neighbours.
    let m = map_with(5, 3, &[(0, 0, Cell::Occupied), (4, 2, Cell::Occupied)]);
    let occ = update_cspace(&m, 2.0);
    let obstacles = [(0i64, 0i64), (4, 2)];
    for j in 0..3i64 {
        for i in 0..5i64 {
            let exact = obstacles
                .iter()
                .map(|&(a, b)| libm::sqrt(((i - a) * (i - a) + (j - b) * (j - b)) as f64) * m.scale)
                .fold(f64::INFINITY, f64::min);
            let d = f64::from(occ.dist[m.index(i, j)]);
            let is_some_source = obstacles.iter().any(|&(a, b)| {
                let e =
                    (libm::sqrt(((i - a) * (i - a) + (j - b) * (j - b)) as f64) * m.scale) as f32;
                f64::from(e) == d
            });
            assert!(is_some_source, "({i}, {j}): {d}");
            assert!(d >= exact as f32 as f64, "({i}, {j}): {d} < {exact}");
        }
    }
    assert_eq!(occ.dist[m.index(1, 0)], m.scale as f32);
    assert_eq!(occ.dist[m.index(3, 2)], m.scale as f32);
}

/// One degree, a SICK scanner's bearing step.
const ONE_DEGREE: f64 = core::f64::consts::PI / 180.0;

fn scan(readings: Vec<Reading>, range_min: f64, range_max: f64) -> Scan {
    Scan {
        line: 2,
        pose: Pose2 {
            x: 0.0,
            y: 0.0,
            theta: 0.0,
        },
        angle_min: -core::f64::consts::FRAC_PI_2,
        angle_increment: ONE_DEGREE,
        range_min,
        range_max,
        split: None,
        readings,
    }
}

#[test]
fn readings_are_received_as_nav2_receives_them() {
    let p = AmclParams {
        laser_max_range: 100.0,
        laser_min_range: 0.3,
        max_beams: 60,
        ..AmclParams::NAV2_DEFAULTS
    };
    let sc = scan(vec![Reading::Range(1.0); 181], 0.1, 81.83);
    let setup = LaserSetup::new(&sc, &p);
    // min(81.83f, 100f) and max(0.1f, 0.3f), widened.
    assert_eq!(setup.range_max, 81.83f32 as f64);
    assert_eq!(setup.range_min, 0.3f32 as f64);
    // A reading at or below range_min becomes range_max; others are float32.
    assert_eq!(setup.received(0.3), setup.range_max);
    assert_eq!(setup.received(0.25), setup.range_max);
    assert_eq!(setup.received(f64::NEG_INFINITY), setup.range_max);
    assert_eq!(setup.received(0.1), setup.range_max);
    assert_eq!(setup.received(1.1), 1.1f32 as f64);
    // step = (181 − 1) / (60 − 1) = 3.
    assert_eq!(setup.step, 3);
    assert!(setup.uses(LaserModel::LikelihoodField, 0) && setup.uses(LaserModel::Beam, 3));
    assert!(!setup.uses(LaserModel::Beam, 4));
    // Bearings: the float32 angle_min, the increment as the float32 sum minus it.
    let a0 = -core::f64::consts::FRAC_PI_2 as f32;
    let inc = f64::from(a0 + ONE_DEGREE as f32) - f64::from(a0);
    assert!((setup.bearing(0) - f64::from(a0)).abs() < 1e-15);
    assert!((setup.bearing(10) - (f64::from(a0) + 10.0 * inc)).abs() < 1e-12);
    // A cap below the scan's maximum is the maximum.
    let capped = LaserSetup::new(
        &sc,
        &AmclParams {
            laser_max_range: 8.0,
            ..p
        },
    );
    assert_eq!(capped.range_max, 8.0);
    // Fewer beams than max_beams: the likelihood field steps by 1, the beam model by 0.
    let short = LaserSetup::new(&scan(vec![Reading::Range(1.0); 30], 0.1, 8.0), &p);
    assert_eq!(short.step, 0);
    assert!(short.uses(LaserModel::LikelihoodField, 7) && !short.uses(LaserModel::Beam, 0));
}

#[test]
fn each_model_skips_what_nav2_skips() {
    let lf = LaserModel::LikelihoodField;
    let b = LaserModel::Beam;
    assert_eq!(handling(lf, 8.0, 8.0), Handling::AtOrBeyondMax);
    assert_eq!(handling(lf, 9.0, 8.0), Handling::AtOrBeyondMax);
    assert_eq!(handling(lf, f64::NAN, 8.0), Handling::NotANumber);
    assert_eq!(handling(lf, 7.9, 8.0), Handling::Scored);
    assert_eq!(handling(b, 8.0, 8.0), Handling::Scored);
    assert_eq!(handling(b, 9.0, 8.0), Handling::Scored);
    assert_eq!(handling(b, f64::INFINITY, 8.0), Handling::Infinite);
    assert_eq!(handling(b, f64::NAN, 8.0), Handling::NotANumber);
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn beam_pz_matches_the_formula_term_by_term() {
    let m = Nav2Beam {
        params: BeamParams {
            z_hit: 0.5,
            z_short: 0.05,
            z_max: 0.05,
            z_rand: 0.5,
            sigma_hit: 0.2,
            lambda_short: 0.1,
        },
    };
    // Short of z* = 2: hit e^{-0.1²/0.08}, short 0.05·0.1·e^{-0.19}, random 0.5/8.
    let want = 0.5 * libm::exp(-0.125) + 0.005 * libm::exp(-0.19) + 0.0625;
    assert!(close(m.pz(1.9, 2.0, 8.0), want, 1e-9));
    // Beyond z*: no short term.
    let want = 0.5 * libm::exp(-0.125) + 0.0625;
    assert!(close(m.pz(2.1, 2.0, 8.0), want, 1e-9));
    // At range_max: z_max, no random term.
    let want = 0.5 * libm::exp(-36.0 / 0.08) + 0.05;
    assert!(close(m.pz(8.0, 2.0, 8.0), want, 1e-9));
    // Beyond range_max: the hit term alone.
    assert!(close(m.pz(8.5, 8.4, 8.0), 0.5 * libm::exp(-0.125), 1e-9));
}

#[test]
fn field_pz_matches_the_formula() {
    let f = Nav2Field {
        z_hit: 0.5,
        z_rand: 0.5,
        sigma_hit: 0.2,
    };
    assert!(close(
        f.pz(0.1, 81.83),
        0.5 * libm::exp(-0.125) + 0.5 / 81.83,
        1e-9
    ));
    assert!(close(f.pz(2.0, 8.0), 0.5 * libm::exp(-50.0) + 0.0625, 1e-9));
}

#[test]
fn the_normalized_beam_density_integrates_to_one() {
    let m = Nav2Beam {
        params: BeamParams {
            z_hit: 0.7,
            z_short: 0.1,
            z_max: 0.05,
            z_rand: 0.15,
            sigma_hit: 0.2,
            lambda_short: 0.5,
        },
    };
    for &(z_star, r) in &[(2.0f64, 8.0f64), (0.1, 8.0), (7.9, 8.0), (8.05, 8.0)] {
        // Midpoint rule over [0, R + 3] (the hit Gaussian runs past R), piece by piece
        // between the density's steps (z*, R/2 for the CDF, R), plus the atom.
        let mut edges = [0.0, z_star, 0.5 * r, r, r + 3.0];
        edges.sort_by(f64::total_cmp);
        let mut total = 0.0;
        let mut below_half = 0.0;
        for w in edges.windows(2) {
            let n = 100_000;
            let h = (w[1] - w[0]) / n as f64;
            for k in 0..n {
                let z = w[0] + (k as f64 + 0.5) * h;
                let d = libm::exp(m.score(z, z_star, r).log_density) * h;
                total += d;
                if z < 0.5 * r {
                    below_half += d;
                }
            }
        }
        let atom = m.score(r, z_star, r).atom;
        assert!(close(atom, 0.05 / m.mass(z_star), 1e-12));
        assert!(
            (total + atom - 1.0).abs() < 1e-9,
            "z* {z_star}: {}",
            total + atom
        );
        // The closed-form CDF agrees with the sum.
        let cdf = m.score(0.5 * r, z_star, r).cdf;
        assert!((cdf - below_half).abs() < 1e-9, "{cdf} vs {below_half}");
        // At R the CDF includes the atom; just below it, not.
        let at = m.score(r, z_star, r);
        assert!((at.cdf - at.atom - m.score(r - 1e-12, z_star, r).cdf).abs() < 1e-9);
    }
}

#[test]
fn the_normalized_field_density_integrates_to_one_along_a_beam() {
    // A room: occupied walls, an unknown patch, a ray that leaves the map.
    let mut cells = Vec::new();
    for i in 0..40 {
        cells.push((i, 0, Cell::Occupied));
        cells.push((i, 29, Cell::Occupied));
    }
    for j in 10..14 {
        cells.push((25, j, Cell::Occupied));
        cells.push((12, j, Cell::Unknown));
    }
    let m = map_with(40, 30, &cells);
    let occ = update_cspace(&m, 0.5);
    let f = Nav2Field {
        z_hit: 0.6,
        z_rand: 0.4,
        sigma_hit: 0.1,
    };
    let origin = (0.51, 0.62);
    for &heading in &[0.3, 1.2, 2.9, -0.4, 0.0] {
        let r = 4.0;
        let profile = BeamProfile::trace(&m, &occ, origin, heading, r);
        let length: f64 = profile.levels.iter().map(|l| l.1).sum();
        assert!((length - r).abs() < 1e-12);
        // Midpoint rule with nav2's own endpoint cell at each z.
        let n = 200_000;
        let h = r / n as f64;
        let mut total = 0.0;
        let mut below = 0.0;
        let z_mid = 1.7;
        // nav2's pz at nav2's own endpoint cell of each z, over the profile's mass.
        let mass = profile.mass(&f);
        for k in 0..n {
            let z = (k as f64 + 0.5) * h;
            let (i, j) = endpoint_cell(&m, origin.0, origin.1, heading, z);
            let d = occ.at(&m, i, j);
            let p = f.pz(d, r) / mass * h;
            total += p;
            if z < z_mid {
                below += p;
            }
            // The score's density is that same value.
            if k % 20_000 == 0 {
                let s = field_score(&f, &m, &occ, origin, heading, r, z, d);
                assert!(close(libm::exp(s.log_density), f.pz(d, r) / mass, 1e-12));
            }
        }
        assert!((total - 1.0).abs() < 1e-4, "heading {heading}: {total}");
        let (i, j) = endpoint_cell(&m, origin.0, origin.1, heading, z_mid);
        let cdf = field_score(&f, &m, &occ, origin, heading, r, z_mid, occ.at(&m, i, j)).cdf;
        assert!((cdf - below).abs() < 1e-4, "{cdf} vs {below}");
    }
}
