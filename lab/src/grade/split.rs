//! learn_observation_model's line 8 on a robot's log: the readings split into fit,
//! validation and held-out parts **by scan**, so the beams of one scan (which share a
//! pose, and whatever error that pose has) never sit on both sides of a comparison.
//!
//! The split is the file's own when it has a `split` column; otherwise a seeded shuffle of
//! the scans (the first fork of core's [`Rng`] seeded with the grade's seed) deals them in the clinic's proportions, 10 : 2 : 3 (its
//! 4000 / 800 / 1200 readings from 500 / 100 / 150 poses). Each part keeps file order.

use alloc::format;
use alloc::string::ToString;
use alloc::vec::Vec;

use super::data::Readings;
use super::error::GradeResult;
use inloop_core::Rng;
use inloop_files::scans::SplitTag;
use inloop_files::{ErrorKind, Field, RobotFileError};

/// The clinic's proportions of fit, validation and held-out readings (4000 : 800 : 1200).
pub const SPLIT_PROPORTIONS: [usize; 3] = [10, 2, 3];

/// How the scans were dealt.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SplitSource {
    /// By the file's `split` column.
    File,
    /// By a shuffle seeded with this seed, in [`SPLIT_PROPORTIONS`].
    Seeded(u64),
}

/// The three parts of a grade's readings, `(z*, z)` each, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Split {
    /// EM's readings.
    pub fit: Vec<(f64, f64)>,
    /// The temperature's readings.
    pub validation: Vec<(f64, f64)>,
    /// The readings every model is graded on.
    pub held_out: Vec<(f64, f64)>,
    /// Scans in each part: fit, validation, held out.
    pub scans: [usize; 3],
    /// How the scans were dealt.
    pub source: SplitSource,
}

impl Split {
    /// The part for `tag`.
    pub fn part(&self, tag: SplitTag) -> &[(f64, f64)] {
        match tag {
            SplitTag::Fit => &self.fit,
            SplitTag::Validation => &self.validation,
            SplitTag::HeldOut => &self.held_out,
        }
    }
}

/// How many of `n` scans each part gets: validation and held out `round(n p / 15)` (at
/// least one each), fit the rest (at least one).
pub fn split_counts(n: usize) -> Option<[usize; 3]> {
    let total: usize = SPLIT_PROPORTIONS.iter().sum();
    let share = |p: usize| ((n * p + total / 2) / total).max(1);
    let validation = share(SPLIT_PROPORTIONS[1]);
    let held_out = share(SPLIT_PROPORTIONS[2]);
    let fit = n.checked_sub(validation + held_out).filter(|&f| f >= 1)?;
    Some([fit, validation, held_out])
}

/// Splits `readings` by scan: by the file's `split` column if it has one, else by a
/// shuffle seeded with `seed`. Errors if a part would be empty.
pub fn split_readings(readings: &Readings, seed: u64) -> GradeResult<Split> {
    let file = readings.source.file();
    let file_tags: Vec<Option<SplitTag>> = readings.scans.iter().map(|s| s.tag).collect();
    let (tags, source) = scan_parts(file, &file_tags, seed)?;
    let mut split = Split {
        fit: Vec::new(),
        validation: Vec::new(),
        held_out: Vec::new(),
        scans: [0; 3],
        source,
    };
    for (span, tag) in readings.scans.iter().zip(&tags) {
        let pairs = &readings.pairs[span.start..span.start + span.len];
        let (part, count) = match tag {
            SplitTag::Fit => (&mut split.fit, &mut split.scans[0]),
            SplitTag::Validation => (&mut split.validation, &mut split.scans[1]),
            SplitTag::HeldOut => (&mut split.held_out, &mut split.scans[2]),
        };
        part.extend_from_slice(pairs);
        *count += 1;
    }
    Ok(split)
}

/// The part of each of `n = file_tags.len()` scans (those with graded readings, in file
/// order): the file's `split` column if any scan has one (untagged scans go to fit),
/// else a shuffle seeded with `seed`. Errors if a part would be empty.
pub fn scan_parts(
    file: &str,
    file_tags: &[Option<SplitTag>],
    seed: u64,
) -> GradeResult<(Vec<SplitTag>, SplitSource)> {
    let n = file_tags.len();
    let tagged = file_tags.iter().any(|t| t.is_some());
    let (tags, source) = if tagged {
        let tags: Vec<SplitTag> = file_tags
            .iter()
            .map(|t| t.unwrap_or(SplitTag::Fit))
            .collect();
        for tag in SplitTag::ALL {
            if !tags.contains(&tag) {
                return Err(RobotFileError::new(
                    ErrorKind::Value,
                    file,
                    None,
                    Some(Field::Column("split".to_string())),
                    format!(
                        "no scan with graded readings is in '{}': a grade needs fit, validation and held_out scans",
                        tag.as_str()
                    ),
                )
                .into());
            }
        }
        (tags, SplitSource::File)
    } else {
        let counts = split_counts(n).ok_or_else(|| {
            RobotFileError::new(
                ErrorKind::Value,
                file,
                None,
                None,
                format!(
                    "{n} scan{} with graded readings: a grade needs at least 3 (fit, validation, held out)",
                    if n == 1 { "" } else { "s" }
                ),
            )
        })?;
        let mut order: Vec<usize> = (0..n).collect();
        // The shuffle's stream is the first fork of the seed's (GradeConfig::pit_seed
        // draws after it).
        let mut rng = Rng::seed_from_u64(seed).fork();
        // Fisher-Yates, from the back.
        for i in (1..n).rev() {
            order.swap(i, rng.below(i + 1));
        }
        let mut tags = alloc::vec![SplitTag::Fit; n];
        for (rank, &scan) in order.iter().enumerate() {
            tags[scan] = if rank < counts[0] {
                SplitTag::Fit
            } else if rank < counts[0] + counts[1] {
                SplitTag::Validation
            } else {
                SplitTag::HeldOut
            };
        }
        (tags, SplitSource::Seeded(seed))
    };
    Ok((tags, source))
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    use super::*;
    use crate::grade::data::{ReadingSource, ReadingTally, ScanSpan};
    use alloc::string::String;

    fn readings(lens: &[usize], tags: Option<&[SplitTag]>) -> Readings {
        let mut pairs = Vec::new();
        let mut scans = Vec::new();
        for (i, &len) in lens.iter().enumerate() {
            scans.push(ScanSpan {
                line: i + 2,
                start: pairs.len(),
                len,
                tag: tags.map(|t| t[i]),
            });
            for k in 0..len {
                pairs.push((i as f64, k as f64));
            }
        }
        Readings {
            source: ReadingSource::Pairs {
                file: String::from("p.csv"),
                rows: pairs.len(),
            },
            max_range: 8.0,
            pairs,
            scans,
            tally: ReadingTally::default(),
            warnings: Vec::new(),
        }
    }

    #[test]
    fn the_clinic_proportions_for_its_own_pose_counts() {
        assert_eq!(split_counts(750), Some([500, 100, 150]));
        assert_eq!(split_counts(3), Some([1, 1, 1]));
        assert_eq!(split_counts(2), None);
        for n in 3..200 {
            let c = split_counts(n).unwrap();
            assert_eq!(c.iter().sum::<usize>(), n);
            assert!(c.iter().all(|&k| k >= 1));
        }
    }

    /// Every scan lands whole in exactly one part, the counts follow the proportions, the
    /// parts keep file order, and the same seed deals the same way.
    #[test]
    fn seeded_split_keeps_scans_whole() {
        let lens: Vec<usize> = (0..60).map(|i| 1 + i % 7).collect();
        let r = readings(&lens, None);
        let s = split_readings(&r, 25).unwrap();
        assert_eq!(s.scans, split_counts(60).unwrap());
        assert_eq!(s.source, SplitSource::Seeded(25));
        assert_eq!(
            s.fit.len() + s.validation.len() + s.held_out.len(),
            r.pairs.len()
        );
        for part in [&s.fit, &s.validation, &s.held_out] {
            // Scan i contributes (i, 0..len): whole, in order, scans ascending.
            let mut k = 0;
            while k < part.len() {
                let scan = part[k].0 as usize;
                for j in 0..lens[scan] {
                    assert_eq!(part[k + j], (scan as f64, j as f64));
                }
                k += lens[scan];
                if k < part.len() {
                    assert!(part[k].0 as usize > scan);
                }
            }
        }
        assert_eq!(split_readings(&r, 25).unwrap(), s);
        assert_ne!(split_readings(&r, 26).unwrap().fit, s.fit);
    }

    #[test]
    fn the_files_split_column_rules_and_must_fill_every_part() {
        use SplitTag::*;
        let tags = [HeldOut, Fit, Validation, Fit];
        let s = split_readings(&readings(&[1, 2, 3, 4], Some(&tags)), 25).unwrap();
        assert_eq!(s.source, SplitSource::File);
        assert_eq!(s.scans, [2, 1, 1]);
        assert_eq!(s.held_out, [(0.0, 0.0)]);
        assert_eq!(s.fit.len(), 6);
        let e = split_readings(&readings(&[1, 1], Some(&[Fit, HeldOut])), 25).unwrap_err();
        assert!(
            e.to_string()
                .contains("no scan with graded readings is in 'validation'"),
            "{e}"
        );
        let e = split_readings(&readings(&[4, 4], None), 25).unwrap_err();
        assert!(e.to_string().starts_with("p.csv: 2 scans"), "{e}");
    }
}
