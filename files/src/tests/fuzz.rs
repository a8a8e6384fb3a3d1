//! Never a panic: thousands of random inputs and random mutations of valid files through
//! every parser, with a few properties checked on the way (chunking never changes a
//! result; an AMCL update always reads back as asked; errors always name their file).

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use alloc::string::{String, ToString};
use alloc::vec::Vec;

use super::super::amcl::{
    parse_amcl_params, update_amcl_params, AmclKey, AmclParams, AmclUpdate, LaserModel,
};
use super::super::error::RobotFileError;
use super::super::map::{
    load_map, parse_map_yaml, write_map_yaml, write_pgm, Cell, OccupancyRule, RosMap,
};
use super::super::pairs::{self, PairStream};
use super::super::pgm::{parse_pgm, parse_pgm_with_limit};
use super::super::scans::{self, ScanLimits, ScanStream};
use super::super::yaml::parse_yaml;
use inloop_core::Rng;

const TOKENS: &[&str] = &[
    "a",
    "z_hit",
    "z_max",
    ":",
    ": ",
    " ",
    "  ",
    "    ",
    "\n",
    "\r\n",
    "\t",
    "#",
    "# c\n",
    "- ",
    "-",
    "[",
    "]",
    "{",
    "}",
    ",",
    "'",
    "\"",
    "\\",
    "&a",
    "*a",
    "!t",
    "|",
    ">",
    "?",
    "%",
    "@",
    "0.5",
    "1",
    "-1",
    "1e-3",
    ".inf",
    ".nan",
    "true",
    "null",
    "---",
    "...",
    "é",
    "\u{feff}",
    "\u{0}",
    "ros__parameters",
    "amcl",
    "laser_model_type",
    "beam",
    "likelihood_field_prob",
    "max_beams",
    "inf",
    "-inf",
    "nan",
    "x",
    "theta",
    "r0",
    "r1",
    "ranges",
    "angle_max",
    "z_star",
    "max_range",
    "P5",
    "P2",
    "255",
    "65535",
    "0",
    "9999999999",
];

const MAP_YAML: &str =
    "image: map.pgm\nmode: trinary\nresolution: 0.05\norigin: [-1.5, 2.0, 0.0]\n\
                        negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";

const PARAMS: &str = "---\namcl:\n  ros__parameters:\n    alpha1: 0.2\n    laser_model_type: \"beam\"  # model\n    \
    z_hit: 0.5\n    z_short: 0.05\n    max_beams: 60\n    initial_pose: {x: 0.0, y: 0.0}\n    plugins: [\"a\",\n      \
    'b',]\n    list:\n      - 1\n      - [2, 3]\n    sigma_hit: 0.2\n\nbt_navigator:\n  ros__parameters:\n    \
    navigators: [\"navigate_to_pose\"]\n    nested:\n      deeper:\n        k: v # c\n";

const SCANS: &str = "# log\nx,y,theta,angle_min,angle_increment,range_min,range_max,angle_max,r0,r1,r2\n\
                     0,0,0,-0.1,0.1,0.1,8,0.1,1,inf,nan\n1.5,-2,3.1,-0.1,0.1,0.1,8,0.1,-inf,0.05,9\n\n\
                     2,2,2,0,0.5,0,4,1,1,2,3\n";

const TRAILING: &str =
    "x,y,theta,angle_min,angle_increment,range_min,range_max,ranges\n0,0,0,0,0.1,0,5,1\n\
                        0,0,0,0,0.1,0,5,1,2,3,inf\n";

const PAIRS: &str = "# max_range: 8.0\nz_star,z\n1,1.1\n8,inf\n2,nan\n3,-1\n";

fn random_text(rng: &mut Rng, max_tokens: usize) -> String {
    let n = rng.below(max_tokens + 1);
    (0..n).map(|_| TOKENS[rng.below(TOKENS.len())]).collect()
}

fn random_bytes(rng: &mut Rng, max_len: usize) -> Vec<u8> {
    let n = rng.below(max_len + 1);
    (0..n).map(|_| rng.next_u64() as u8).collect()
}

fn boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// A few random edits of `s`: deletions, insertions of tokens, line swaps and duplications.
pub(super) fn mutate(rng: &mut Rng, s: &str) -> String {
    let mut out = s.to_string();
    for _ in 0..1 + rng.below(4) {
        let len = out.len().max(1);
        match rng.below(6) {
            0 => {
                let a = boundary(&out, rng.below(len));
                let b = boundary(&out, a + rng.below(8));
                out.replace_range(a..b, "");
            }
            1 | 2 => {
                let a = boundary(&out, rng.below(len));
                out.insert_str(a, TOKENS[rng.below(TOKENS.len())]);
            }
            3 => {
                let a = boundary(&out, rng.below(len));
                let b = boundary(&out, a + 1 + rng.below(3));
                out.replace_range(a..b, TOKENS[rng.below(TOKENS.len())]);
            }
            _ => {
                let mut lines: Vec<&str> = out.split('\n').collect();
                let (i, j) = (rng.below(lines.len()), rng.below(lines.len()));
                if rng.below(2) == 0 {
                    lines.swap(i, j);
                } else {
                    let l = lines[i];
                    lines.insert(j, l);
                }
                out = lines.join("\n");
            }
        }
    }
    out
}

fn check_error(e: &RobotFileError, label: &str, text_lines: usize) {
    assert_eq!(e.file, label);
    assert!(!e.message.is_empty());
    assert!(e.to_string().starts_with(label), "{e}");
    if let Some(l) = e.line {
        assert!(
            l >= 1 && l <= text_lines + 1,
            "line {l} of {text_lines}: {e}"
        );
    }
}

fn lines_of(s: &str) -> usize {
    s.split('\n').count()
}

#[test]
fn yaml_never_panics() {
    let mut rng = Rng::seed_from_u64(1);
    for i in 0..4000 {
        let text = match i % 3 {
            0 => random_text(&mut rng, 40),
            1 => mutate(&mut rng, PARAMS),
            _ => mutate(&mut rng, MAP_YAML),
        };
        if let Err(e) = parse_yaml(&text, "f.yaml") {
            check_error(&e, "f.yaml", lines_of(&text));
        }
    }
    for bytes in (0..500).map(|_| random_bytes(&mut rng, 200)) {
        let text = String::from_utf8_lossy(&bytes);
        let _ = parse_yaml(&text, "f.yaml");
    }
    // Pathological nesting is refused, not recursed into.
    for text in [
        "[".repeat(100_000),
        "{a: ".repeat(50_000),
        "- ".repeat(50_000),
        (0..3000)
            .map(|i| alloc::format!("{}k:\n", " ".repeat(i)))
            .collect::<String>(),
    ] {
        assert!(parse_yaml(&text, "f.yaml").is_err());
    }
}

#[test]
fn map_and_pgm_never_panic() {
    let mut rng = Rng::seed_from_u64(2);
    let map = RosMap {
        width: 5,
        height: 3,
        resolution: 0.05,
        origin: (-1.5, 2.0, 0.0),
        cells: (0..15)
            .map(|i| [Cell::Free, Cell::Occupied, Cell::Unknown][i % 3])
            .collect(),
    };
    let pgm = write_pgm(&map);
    let ascii = b"P2\n# c\n3 2\n15\n0 15 7\n3 3 3\n".to_vec();
    let wide = {
        let mut b = b"P5 2 2 65535\n".to_vec();
        b.extend_from_slice(&[0, 0, 0xff, 0xff, 0x12, 0x34, 0, 1]);
        b
    };
    for i in 0..4000 {
        let yaml = if i % 2 == 0 {
            mutate(&mut rng, MAP_YAML)
        } else {
            random_text(&mut rng, 30)
        };
        match parse_map_yaml(&yaml, "map.yaml") {
            Ok(m) => assert!(m.resolution > 0.0 && m.free_thresh < m.occupied_thresh),
            Err(e) => check_error(&e, "map.yaml", lines_of(&yaml)),
        }
        let base = [&pgm, &ascii, &wide][rng.below(3)];
        let mut bytes = base.clone();
        for _ in 0..1 + rng.below(3) {
            let at = rng.below(bytes.len() + 1);
            match rng.below(4) {
                0 if at < bytes.len() => bytes[at] = rng.next_u64() as u8,
                1 if at < bytes.len() => {
                    bytes.remove(at);
                }
                2 => bytes.insert(at, b" #\n0123456789PZ"[rng.below(15)]),
                _ => bytes.truncate(at),
            }
        }
        if i % 5 == 0 {
            bytes = random_bytes(&mut rng, 64);
        }
        match parse_pgm(&bytes, "map.pgm") {
            Ok(p) => {
                assert_eq!(p.pixels().len(), p.width() as usize * p.height() as usize);
                assert!(p.pixels().iter().all(|&v| v <= p.maxval()));
            }
            Err(e) => check_error(&e, "map.pgm", bytes.len()),
        }
        let _ = parse_pgm_with_limit(&bytes, "map.pgm", 4);
        for rule in [OccupancyRule::Nav2Jazzy, OccupancyRule::Nav2Humble] {
            if let Ok((m, _)) = load_map(&yaml, "map.yaml", &bytes, "map.pgm", rule) {
                assert_eq!(m.cells.len(), m.width as usize * m.height as usize);
                let _ = write_map_yaml(&m, "x.pgm");
                let _ = write_pgm(&m);
            }
        }
    }
    // Writers never panic on inconsistent hand-made maps either.
    let odd = RosMap {
        width: 3,
        height: 3,
        resolution: f64::NAN,
        origin: (0.0, 0.0, 0.0),
        cells: Vec::new(),
    };
    assert_eq!(write_pgm(&odd).len(), "P5\n3 3\n255\n".len() + 9);
    assert_eq!(odd.cell(1, 1), None);
    assert_eq!(odd.world_to_cell(0.0, 0.0), None);
    let huge = RosMap {
        width: u32::MAX,
        height: u32::MAX,
        ..odd
    };
    assert_eq!(write_pgm(&huge), b"P5\n0 0\n255\n");
    assert!(parse_pgm(&write_pgm(&huge), "m").is_err());
}

fn stream_scan_result(
    text: &str,
    rng: &mut Rng,
    limits: ScanLimits,
) -> Result<scans::ScanFile, RobotFileError> {
    let mut st = ScanStream::with_limits("s.csv", limits);
    let bytes = text.as_bytes();
    let mut at = 0;
    let mut got = Vec::new();
    while at < bytes.len() {
        let n = (1 + rng.below(7)).min(bytes.len() - at);
        st.push(&bytes[at..at + n])?;
        got.extend(st.drain_scans());
        at += n;
    }
    let summary = st.finish()?;
    got.extend(st.drain_scans());
    Ok(scans::ScanFile {
        scans: got,
        summary,
    })
}

#[test]
fn scans_and_pairs_never_panic_and_never_depend_on_chunking() {
    let mut rng = Rng::seed_from_u64(3);
    let small = ScanLimits {
        max_rows: 3,
        max_readings: 12,
        max_beams_per_scan: 5,
        max_line_bytes: 120,
    };
    for i in 0..3000 {
        let text = match i % 4 {
            0 => random_text(&mut rng, 30),
            1 => mutate(&mut rng, TRAILING),
            _ => mutate(&mut rng, SCANS),
        };
        let limits = if i % 7 == 0 {
            small
        } else {
            ScanLimits::DEFAULT
        };
        let whole = scans::parse_all_with_limits(&text, "s.csv", limits);
        let streamed = stream_scan_result(&text, &mut rng, limits);
        assert!(whole == streamed, "{text:?}\n{whole:?}\n{streamed:?}");
        if let Err(e) = &whole {
            check_error(e, "s.csv", lines_of(&text));
        }
        if let Ok(f) = &whole {
            assert_eq!(f.summary.counts.total() as usize, f.summary.readings);
            assert!(f
                .scans
                .iter()
                .all(|s| s.angle_increment != 0.0 && s.range_max > s.range_min));
        }
    }
    for i in 0..2000 {
        let text = if i % 3 == 0 {
            random_text(&mut rng, 20)
        } else {
            mutate(&mut rng, PAIRS)
        };
        let max = [None, Some(8.0), Some(5.0)][rng.below(3)];
        let whole = pairs::parse_all(&text, "p.csv", max);
        let mut st = PairStream::new("p.csv", max);
        let mut got = Vec::new();
        let mut res = Ok(());
        for chunk in text.as_bytes().chunks(1 + rng.below(5)) {
            res = st.push(chunk);
            got.extend(st.drain_pairs());
            if res.is_err() {
                break;
            }
        }
        let streamed = res.and_then(|()| st.finish()).map(|summary| {
            got.extend(st.drain_pairs());
            pairs::PairFile {
                pairs: got,
                summary,
            }
        });
        assert!(whole == streamed, "{text:?}");
        if let Err(e) = &whole {
            check_error(e, "p.csv", lines_of(&text));
        }
    }
    for bytes in (0..1000).map(|_| random_bytes(&mut rng, 100)) {
        let mut st = ScanStream::new("s.csv");
        let _ = st.push(&bytes);
        let _ = st.finish();
        let mut st = PairStream::new("p.csv", Some(1.0));
        let _ = st.push(&bytes);
        let _ = st.finish();
    }
}

fn random_update(rng: &mut Rng) -> AmclUpdate {
    let mut pick = |vals: &[f64]| (rng.below(2) == 0).then(|| vals[rng.below(vals.len())]);
    let mut u = AmclUpdate {
        laser_model_type: None,
        z_hit: pick(&[0.0, 0.5, 0.9, 1.0 / 3.0]),
        z_short: pick(&[0.05, 1e-9]),
        z_max: pick(&[0.05, 0.25]),
        z_rand: pick(&[0.5, 0.0]),
        sigma_hit: pick(&[0.2, 0.011]),
        lambda_short: pick(&[0.1, 3.0]),
        laser_max_range: pick(&[-1.0, 100.0, 12.5]),
        laser_min_range: pick(&[-1.0, 0.1]),
        laser_likelihood_max_dist: None,
        max_beams: None,
    };
    if rng.below(2) == 0 {
        u.laser_model_type = Some([LaserModel::Beam, LaserModel::LikelihoodField][rng.below(2)]);
    }
    if rng.below(2) == 0 {
        u.max_beams = Some([2, 60, 1000][rng.below(3)]);
    }
    u
}

fn same_bits(a: &AmclParams, b: &AmclParams) -> bool {
    a.laser_model_type == b.laser_model_type
        && a.max_beams == b.max_beams
        && AmclKey::ALL
            .iter()
            .all(|&k| a.float(k).map(f64::to_bits) == b.float(k).map(f64::to_bits))
}

#[test]
fn amcl_never_panics_and_updates_always_read_back() {
    let mut rng = Rng::seed_from_u64(4);
    let mut updated = 0;
    // 3300 rounds: the YAML reader refuses unprintable characters and a BOM past the start
    // (as YAML 1.2 does), so a few more mutations than before fail to parse.
    for i in 0..3300 {
        let text = if i % 4 == 0 {
            random_text(&mut rng, 30)
        } else {
            mutate(&mut rng, PARAMS)
        };
        let before = parse_amcl_params(&text, "p.yaml");
        if let Err(e) = &before {
            check_error(e, "p.yaml", lines_of(&text));
        }
        let up = random_update(&mut rng);
        match update_amcl_params(&text, "p.yaml", &up) {
            Ok(out) => {
                let back = parse_amcl_params(&out, "p.yaml").unwrap();
                // The original's values, or nav2's defaults for a file without an amcl
                // section; another original error (fixed by the update) leaves no baseline.
                let base = match &before {
                    Ok(b) => Some(b.params),
                    Err(e) if e.field_name() == "amcl" => Some(AmclParams::NAV2_DEFAULTS),
                    Err(_) => None,
                };
                if let Some(base) = base {
                    assert!(
                        same_bits(&back.params, &up.apply(&base)),
                        "{text:?}\n->\n{out:?}"
                    );
                }
                // Idempotent.
                assert_eq!(update_amcl_params(&out, "p.yaml", &up).unwrap(), out);
                updated += 1;
            }
            Err(e) => check_error(&e, "p.yaml", lines_of(&text) + 20),
        }
    }
    assert!(updated > 500, "only {updated} updates succeeded");
}
