//! A 10^6-reading scan log and a 10^6-row pair log, streamed in odd-sized chunks, must
//! give exactly what `parse_all` gives.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::fmt::Write;

use super::super::pairs::{self, PairStream};
use super::super::scans::{self, Reading, ScanFile, ScanStream};
use inloop_core::Rng;

const BEAMS: usize = 400;
const SCANS: usize = 2_500; // 2,500 × 400 = 1,000,000 readings

fn scan_log(rng: &mut Rng) -> String {
    let mut s = String::with_capacity(SCANS * BEAMS * 6);
    s.push_str("\u{feff}# a synthetic log\r\nstamp,x,y,theta,angle_min,angle_increment,range_min,range_max,angle_max");
    for k in 0..BEAMS {
        let _ = write!(s, ",r{k}");
    }
    s.push_str("\r\n");
    let inc = 0.0157;
    for i in 0..SCANS {
        if i % 500 == 7 {
            s.push_str("# a comment between rows\n\n");
        }
        let _ = write!(
            s,
            "{i},{},{},{},-3.1,{inc},0.12,8.0,{}",
            (rng.below(2000) as f64) * 0.01,
            (rng.below(2000) as f64) * -0.01,
            (rng.below(628) as f64) * 0.01,
            -3.1 + inc * (BEAMS - 1) as f64
        );
        for _ in 0..BEAMS {
            match rng.below(100) {
                0 => s.push_str(",inf"),
                1 => s.push_str(",-inf"),
                2 => s.push_str(",nan"),
                3 => s.push_str(",0.05"),
                4 => s.push_str(",9.5"),
                _ => {
                    let _ = write!(s, ",{}", (rng.below(7800) as f64 + 120.0) * 0.001);
                }
            }
        }
        // Mixed line endings, as files stitched together have.
        s.push_str(if i % 3 == 0 { "\r\n" } else { "\n" });
    }
    s
}

fn stream_scans(text: &[u8], rng: &mut Rng, max_chunk: usize) -> ScanFile {
    let mut st = ScanStream::new("scans.csv");
    let mut scans = Vec::new();
    let mut at = 0;
    let mut last_bytes = 0;
    while at < text.len() {
        let n = (1 + rng.below(max_chunk)).min(text.len() - at);
        st.push(&text[at..at + n]).unwrap();
        at += n;
        let p = st.progress();
        assert!(p.bytes > last_bytes && p.bytes == at as u64);
        last_bytes = p.bytes;
        scans.extend(st.drain_scans());
    }
    let summary = st.finish().unwrap();
    scans.extend(st.drain_scans());
    ScanFile { scans, summary }
}

#[test]
fn a_million_readings_stream_like_parse_all() {
    let mut rng = Rng::seed_from_u64(0x5EED);
    let text = scan_log(&mut rng);
    let whole = scans::parse_all(&text, "scans.csv").unwrap();
    assert_eq!(whole.scans.len(), SCANS);
    assert_eq!(whole.summary.readings, SCANS * BEAMS);
    assert_eq!(whole.summary.counts.total(), (SCANS * BEAMS) as u64);
    let c = whole.summary.counts;
    assert!(
        c.no_return > 0
            && c.too_close > 0
            && c.not_a_number > 0
            && c.below_min > 0
            && c.above_max > 0
    );
    // stamp is ignored with one warning; four unusable kinds are counted.
    assert_eq!(whole.summary.warnings.len(), 5);
    for max_chunk in [4093, 65_537, 997_331] {
        let streamed = stream_scans(text.as_bytes(), &mut rng, max_chunk);
        assert!(
            streamed == whole,
            "chunks up to {max_chunk} bytes differ from parse_all"
        );
    }
    // Readings keep their classification and order.
    let first = &whole.scans[0];
    assert_eq!(first.readings.len(), BEAMS);
    assert!(first.readings.iter().all(|r| match r {
        Reading::Range(z) => (0.12..=8.0).contains(z),
        _ => true,
    }));
}

#[test]
fn byte_at_a_time_matches_parse_all() {
    let mut rng = Rng::seed_from_u64(7);
    let text = scan_log(&mut rng);
    // The first 40 scans, fed one byte at a time (BOM and \r\n split across pushes).
    let cut = text
        .match_indices('\n')
        .nth(43)
        .map_or(text.len(), |(i, _)| i + 1);
    let part = &text[..cut];
    let whole = scans::parse_all(part, "scans.csv").unwrap();
    let streamed = stream_scans(part.as_bytes(), &mut rng, 1);
    assert!(streamed == whole);
    assert!(whole.scans.len() >= 40);
}

#[test]
fn a_million_pairs_stream_like_parse_all() {
    let mut rng = Rng::seed_from_u64(99);
    let mut text = String::from("# max_range: 8.0\nz_star,z\n");
    for _ in 0..1_000_000 {
        let zs = rng.below(8001) as f64 * 0.001;
        match rng.below(50) {
            0 => {
                let _ = writeln!(text, "{zs},inf");
            }
            1 => {
                let _ = writeln!(text, "{zs},nan");
            }
            _ => {
                let _ = writeln!(text, "{zs},{}", rng.below(8001) as f64 * 0.001);
            }
        }
    }
    let whole = pairs::parse_all(&text, "pairs.csv", Some(8.0)).unwrap();
    assert_eq!(whole.summary.rows, 1_000_000);
    let mut st = PairStream::new("pairs.csv", Some(8.0));
    let mut got = Vec::with_capacity(1_000_000);
    let bytes = text.as_bytes();
    let mut at = 0;
    while at < bytes.len() {
        let n = (1 + rng.below(30_011)).min(bytes.len() - at);
        st.push(&bytes[at..at + n]).unwrap();
        at += n;
        got.extend(st.drain_pairs());
    }
    let summary = st.finish().unwrap();
    assert_eq!(summary, whole.summary);
    assert!(got == whole.pairs);
    assert_eq!(
        format!("{:?}", summary.max_range_source),
        "Both { line: 1 }"
    );
}
