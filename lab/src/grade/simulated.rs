//! The simulated robot written out as a real one's files: the Apartment as a ROS
//! map_server map, the clinic's readings (from either simulated sensor) as a scan log and
//! as a pair file, and the engineer's hand-tuned model as an nav2 AMCL parameter file.
//!
//! Grading these files must give the clinic's own numbers for the same readings, bit for
//! bit: the scans are the clinic's poses and readings in the clinic's order, with a
//! `split` column that puts each pose where the clinic put it (its train, validation and
//! evaluation sets), and beam `k` at bearing `k · 2 pi / 8`, which the grade wraps and casts
//! exactly as the clinic's `beam_angles` does. `tests/data/` holds these files, made by
//! `cargo run --release -p inloop-lab --example grade_data`.

use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use core::f64::consts::TAU;
use core::fmt::Write;

use super::input::ros_map;
use crate::book::BOOK_HAND_TUNED;
use crate::clinic::{ClinicConfig, ClinicScene};
use crate::sensor::{sample_scan_splits, PosedScan};
use crate::world::{apartment, beam_angles};
use inloop_core::error::Result;
use inloop_core::Rng;
use inloop_files::map::{write_map_yaml, write_pgm};
use inloop_files::scans::SplitTag;

/// The map YAML's file name.
pub const MAP_YAML: &str = "apartment.yaml";
/// The map image's file name.
pub const MAP_PGM: &str = "apartment.pgm";
/// The AMCL parameter file with the hand-tuned model.
pub const AMCL_YAML: &str = "amcl_hand_tuned.yaml";

/// The Apartment as map_saver would write it: `(yaml, pgm)`, origin at the grid's corner.
pub fn apartment_map() -> (String, Vec<u8>) {
    let map = ros_map(&apartment(), 0.0, 0.0);
    (write_map_yaml(&map, MAP_PGM), write_pgm(&map))
}

/// The clinic's readings with their poses: train, validation and evaluation scans, the
/// very draws `ClinicScene::build` makes for `config` (the same seed, forks and order).
pub fn clinic_scans(config: &ClinicConfig) -> Result<[Vec<PosedScan>; 3]> {
    config.validate()?;
    let grid = apartment();
    let angles = beam_angles(config.beams_per_pose);
    let mut rng = Rng::seed_from_u64(config.seed);
    Ok(sample_scan_splits(
        &grid,
        &config.true_sensor,
        [
            config.train_poses,
            config.validation_poses,
            config.evaluation_poses,
        ],
        &angles,
        config.true_sensor.max_range(),
        config.clearance,
        &mut rng,
    ))
}

/// The split tag of each of the clinic's three sets.
const TAGS: [SplitTag; 3] = [SplitTag::Fit, SplitTag::Validation, SplitTag::HeldOut];

/// The clinic's readings as a scan log: one row per pose (`x, y, theta`, the beam layout
/// `angle_min = 0`, `angle_increment = 2 pi / n`, `angle_max`, `range_min = 0`,
/// `range_max`, the split, then `r0 ... r{n-1}`), numbers in shortest round-trip form.
pub fn clinic_scan_csv(config: &ClinicConfig) -> Result<String> {
    scan_csv(config, true)
}

/// A long log of the clinic's sensor with no `split` column (so a grade deals the scans
/// itself): `n_poses` poses of `beams_per_pose` readings, for trying the streaming pass
/// and its progress on a million readings (125 000 poses).
pub fn large_scan_csv(n_poses: usize) -> Result<String> {
    // The clinic's sets each hold at most 100 000 poses; deal the poses over all three.
    let third = n_poses / 3;
    let config = ClinicConfig {
        train_poses: n_poses - 2 * third,
        validation_poses: third,
        evaluation_poses: third,
        ..ClinicConfig::book()
    };
    scan_csv(&config, false)
}

fn scan_csv(config: &ClinicConfig, with_split: bool) -> Result<String> {
    let sets = clinic_scans(config)?;
    let n = config.beams_per_pose;
    let increment = TAU / n as f64;
    let angle_max = (n - 1) as f64 * increment;
    let max_range = config.true_sensor.max_range();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The clinic's readings (seed {}, sensor {}) as a robot's scan log: one row per pose.",
        config.seed,
        config.true_sensor.id()
    );
    s.push_str("x,y,theta,angle_min,angle_increment,angle_max,range_min,range_max");
    if with_split {
        s.push_str(",split");
    }
    for k in 0..n {
        let _ = write!(s, ",r{k}");
    }
    s.push('\n');
    for (set, tag) in sets.iter().zip(TAGS) {
        for (pose, scan) in set {
            let _ = write!(
                s,
                "{},{},{},0,{increment},{angle_max},0,{max_range}",
                pose.x, pose.y, pose.theta
            );
            if with_split {
                let _ = write!(s, ",{}", tag.as_str());
            }
            for &(_, z) in scan {
                let _ = write!(s, ",{z}");
            }
            s.push('\n');
        }
    }
    Ok(s)
}

/// The clinic's readings as a pair file: `z_star, z`, the pose's number as `scan` and its
/// set as `split`, under a stated `# max_range:`.
pub fn clinic_pairs_csv(config: &ClinicConfig) -> Result<String> {
    let sets = clinic_scans(config)?;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# The clinic's readings (seed {}, sensor {}) as (z_star, z) pairs, one scan per pose.",
        config.seed,
        config.true_sensor.id()
    );
    let _ = writeln!(s, "# max_range: {}", config.true_sensor.max_range());
    s.push_str("scan,split,z_star,z\n");
    let mut scan = 0;
    for (set, tag) in sets.iter().zip(TAGS) {
        for (_, pairs) in set {
            for &(z_star, z) in pairs {
                let _ = writeln!(s, "{scan},{},{z_star},{z}", tag.as_str());
            }
            scan += 1;
        }
    }
    Ok(s)
}

/// The chapter's hand-tuned model as an nav2 parameter file (beam model, the clinic's 8 m
/// maximum range), with some of nav2's other AMCL keys and another node's section, which a
/// calibrated file must keep.
pub fn hand_tuned_amcl_yaml() -> String {
    let m = BOOK_HAND_TUNED;
    format!(
        "# The engineer's Tuesday-afternoon beam model (Chapter 25), as an nav2 AMCL config.\n\
         amcl:\n  ros__parameters:\n    alpha1: 0.2\n    base_frame_id: \"base_footprint\"\n    \
         laser_max_range: {:?}\n    laser_min_range: -1.0\n    \
         laser_model_type: \"beam\"  # graded as it stands\n    max_beams: 60\n    \
         max_particles: 2000\n    sigma_hit: {:?}\n    lambda_short: {:?}\n    z_hit: {:?}\n    \
         z_short: {:?}\n    z_max: {:?}\n    z_rand: {:?}\n    scan_topic: scan\n\n\
         # another node, kept as it is\n\
         bt_navigator:\n  ros__parameters:\n    global_frame: map\n",
        m.max_range(),
        m.sigma_hit(),
        m.lambda_short(),
        m.z_hit(),
        m.z_short(),
        m.z_max(),
        m.z_rand()
    )
}

/// The two clinics whose readings are written: the chapter's sensor and the
/// range-dependent LiDAR, with the file-name stem of each.
pub fn clinics() -> [(&'static str, ClinicConfig); 2] {
    [
        ("clinic", ClinicConfig::book()),
        ("lidar", ClinicConfig::range_dependent()),
    ]
}

/// The PIT seed the clinic draws for `config`: what a grade of these files is given
/// (`--pit-seed`) to share the clinic's randomized-PIT draws.
pub fn clinic_pit_seed(config: &ClinicConfig) -> Result<u64> {
    Ok(ClinicScene::build(config)?.pit_seed)
}

/// Every file of `tests/data/`, name and bytes, in a fixed order: the map, the AMCL
/// file, both clinics' scan logs, the range-dependent LiDAR's pair file, and a README
/// saying how they were made and how to reproduce the clinic's rows from them.
pub fn test_data_files() -> Result<Vec<(String, Vec<u8>)>> {
    let (yaml, pgm) = apartment_map();
    let mut files = alloc::vec![
        (String::from(MAP_YAML), yaml.into_bytes()),
        (String::from(MAP_PGM), pgm),
        (String::from(AMCL_YAML), hand_tuned_amcl_yaml().into_bytes()),
    ];
    let mut readme = String::from(
        "# Test data: the simulated robot as a real robot's files\n\n\
         Written by `cargo run --release -p inloop-lab --example grade_data` (do not edit;\n\
         `tests/tests/grade_files.rs` fails when these files are not what it writes).\n\n\
         - `apartment.yaml`, `apartment.pgm`: the Apartment as a ROS map_server map (5 cm, origin 0).\n\
         - `amcl_hand_tuned.yaml`: the chapter's hand-tuned beam model as an nav2 AMCL file.\n\
         - `scans_clinic.csv`, `scans_lidar.csv`: the clinic's readings with their poses, one row\n  \
         per pose, from the chapter's sensor and from the range-dependent LiDAR, with a `split`\n  \
         column holding the clinic's own train / validation / evaluation sets.\n\
         - `pairs_lidar.csv`: the LiDAR's readings as `z_star, z` pairs.\n\n\
         Graded under Chapter 10's score (`--score chapter10`) with the clinic's PIT seed, they\n\
         reproduce the clinic's rows (hand-tuned, EM, both temperatures) bit for bit (without\n\
         `--score`, an AMCL file is graded under nav2's own score):\n\n",
    );
    for (stem, config) in clinics() {
        let name = format!("scans_{stem}.csv");
        files.push((name.clone(), clinic_scan_csv(&config)?.into_bytes()));
        let _ = writeln!(
            readme,
            "    cargo run --release -p inloop-lab --example grade -- --map tests/data/{MAP_YAML} \\\n        \
             --scans tests/data/{name} --model tests/data/{AMCL_YAML} --score chapter10 --pit-seed {}",
            clinic_pit_seed(&config)?
        );
    }
    let (_, lidar) = &clinics()[1];
    files.push((
        String::from("pairs_lidar.csv"),
        clinic_pairs_csv(lidar)?.into_bytes(),
    ));
    files.push((String::from("README.md"), readme.into_bytes()));
    Ok(files)
}
