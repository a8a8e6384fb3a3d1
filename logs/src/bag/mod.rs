//! ROS 2 bags as ros2 bag writes them, streamed message by message in storage order:
//! a bag directory (with `metadata.yaml` when present, naming the storage and the files
//! of a split bag), or one `.mcap` or `.db3` file.

mod mcap;
mod metadata;
mod sqlite;
pub mod write;

use std::path::{Path, PathBuf};

use crate::error::{LogError, LogResult};

pub use metadata::parse_metadata;

/// A bag file's storage format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Storage {
    /// MCAP (ros2 bag's default since Iron): chunks uncompressed, lz4 or zstd.
    Mcap,
    /// SQLite3 (`.db3`, Humble's default).
    Sqlite3,
}

impl Storage {
    /// The `storage_identifier` rosbag2 writes.
    pub fn as_str(self) -> &'static str {
        match self {
            Storage::Mcap => "mcap",
            Storage::Sqlite3 => "sqlite3",
        }
    }

    fn of_path(path: &Path) -> Option<Storage> {
        match path.extension()?.to_str()? {
            "mcap" => Some(Storage::Mcap),
            "db3" => Some(Storage::Sqlite3),
            _ => None,
        }
    }
}

/// One message as stored: where it is, what it is, and its serialized bytes.
#[derive(Debug, Clone, Copy)]
pub struct BagMessage<'a> {
    /// 0-based over the whole bag, in storage order.
    pub index: u64,
    /// The topic (`/scan`).
    pub topic: &'a str,
    /// The type (`sensor_msgs/msg/LaserScan`).
    pub type_name: &'a str,
    /// The serialization (`cdr`).
    pub encoding: &'a str,
    /// The recorder's receive time (ns).
    pub log_time: u64,
    /// The serialized message.
    pub data: &'a [u8],
}

/// How far a pass over a bag has got, for a progress line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BagProgress {
    /// Bytes read (MCAP) or messages read (SQLite3), over all files so far.
    pub done: u64,
    /// The total of the same unit, over all files.
    pub total: u64,
    /// Messages read.
    pub messages: u64,
}

/// Whether a pass goes on after a message.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Read the next message.
    Continue,
    /// End the pass here.
    Stop,
}

/// An opened bag: its files in order and their storage.
#[derive(Debug, Clone, PartialEq)]
pub struct Bag {
    /// The label (the directory's or the file's last path component).
    pub label: String,
    /// The storage format.
    pub storage: Storage,
    /// The files, in the order the bag's messages run.
    pub files: Vec<PathBuf>,
}

fn label_of(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| path.display().to_string())
}

/// Opens a bag directory or file: the files from `metadata.yaml` when there is one, else
/// the directory's `.mcap` or `.db3` files in name order.
pub fn open_bag(path: &Path) -> LogResult<Bag> {
    let label = label_of(path);
    let meta = std::fs::metadata(path).map_err(|e| LogError::file(&label, e.to_string()))?;
    if meta.is_file() {
        let storage = Storage::of_path(path).ok_or_else(|| {
            LogError::file(
                &label,
                "a bag file ends in .mcap or .db3 (or give the bag's directory)",
            )
        })?;
        return Ok(Bag {
            label,
            storage,
            files: vec![path.to_path_buf()],
        });
    }
    let yaml = path.join("metadata.yaml");
    if yaml.is_file() {
        let text = std::fs::read_to_string(&yaml)
            .map_err(|e| LogError::file("metadata.yaml", e.to_string()))?;
        let (storage, names) = parse_metadata(&text)?;
        let files: Vec<PathBuf> = names.iter().map(|n| path.join(n)).collect();
        for f in &files {
            if !f.is_file() {
                return Err(LogError::file(
                    "metadata.yaml",
                    format!(
                        "relative_file_paths names {}, which is not in {label}",
                        label_of(f)
                    ),
                ));
            }
        }
        return Ok(Bag {
            label,
            storage,
            files,
        });
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| LogError::file(&label, e.to_string()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| Storage::of_path(p).is_some())
        .collect();
    files.sort();
    let Some(first) = files.first() else {
        return Err(LogError::file(
            &label,
            "the directory has no metadata.yaml and no .mcap or .db3 file",
        ));
    };
    let storage = Storage::of_path(first).unwrap_or(Storage::Mcap);
    if files.iter().any(|f| Storage::of_path(f) != Some(storage)) {
        return Err(LogError::file(
            &label,
            "the directory mixes .mcap and .db3 files; give one file",
        ));
    }
    Ok(Bag {
        label,
        storage,
        files,
    })
}

impl Bag {
    /// Streams every message, file after file, to `each`, reporting progress after each
    /// message; `each` may end the pass early.
    pub fn messages(
        &self,
        each: &mut dyn FnMut(BagMessage<'_>) -> LogResult<Flow>,
        progress: &mut dyn FnMut(BagProgress),
    ) -> LogResult<()> {
        let mut index = 0u64;
        let mut state = BagProgress::default();
        for f in &self.files {
            state.total += match self.storage {
                Storage::Mcap => std::fs::metadata(f).map(|m| m.len()).unwrap_or(0),
                Storage::Sqlite3 => sqlite::count(f)?,
            };
        }
        for f in &self.files {
            let flow = match self.storage {
                Storage::Mcap => mcap::read(f, &mut index, &mut state, each, progress)?,
                Storage::Sqlite3 => sqlite::read(f, &mut index, &mut state, each, progress)?,
            };
            if flow == Flow::Stop {
                break;
            }
        }
        Ok(())
    }
}
