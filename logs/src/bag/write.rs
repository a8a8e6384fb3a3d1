//! Bag writers, for tests and fixtures: the same crates that read the bags write them
//! (the `mcap` crate's writer; rosbag2's SQLite3 tables through `rusqlite`). The
//! independent check is the committed fixture written by the Python `rosbags` package.

use std::borrow::Borrow;
use std::collections::BTreeMap;
use std::io::BufWriter;
use std::path::Path;

use crate::error::{LogError, LogResult};

/// A message to write: topic, type, receive time (ns), CDR bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OwnedMessage {
    /// The topic.
    pub topic: String,
    /// The type (`sensor_msgs/msg/LaserScan`).
    pub type_name: String,
    /// Receive time, ns.
    pub log_time: u64,
    /// CDR bytes.
    pub data: Vec<u8>,
}

/// MCAP chunk compression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Chunks {
    /// Uncompressed chunks.
    Plain,
    /// lz4.
    Lz4,
    /// zstd.
    Zstd,
}

fn io(path: &Path, e: impl std::fmt::Display) -> LogError {
    LogError::file(&path.display().to_string(), e.to_string())
}

/// Writes `messages` (a slice, or an iterator generating them) as a ROS 2 MCAP file with
/// chunks of `chunk_size` bytes.
pub fn write_mcap<M: Borrow<OwnedMessage>>(
    path: &Path,
    messages: impl IntoIterator<Item = M>,
    chunks: Chunks,
    chunk_size: u64,
) -> LogResult<()> {
    let file = std::fs::File::create(path).map_err(|e| io(path, e))?;
    let compression = match chunks {
        Chunks::Plain => None,
        Chunks::Lz4 => Some(mcap::Compression::Lz4),
        Chunks::Zstd => Some(mcap::Compression::Zstd),
    };
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .compression(compression)
        .chunk_size(Some(chunk_size))
        .create(BufWriter::new(file))
        .map_err(|e| io(path, e))?;
    let mut channels: BTreeMap<String, u16> = BTreeMap::new();
    for (seq, m) in messages.into_iter().enumerate() {
        let m = m.borrow();
        let id = match channels.get(&m.topic) {
            Some(&id) => id,
            None => {
                let schema = w
                    .add_schema(&m.type_name, "ros2msg", b"")
                    .map_err(|e| io(path, e))?;
                let id = w
                    .add_channel(schema, &m.topic, "cdr", &BTreeMap::new())
                    .map_err(|e| io(path, e))?;
                channels.insert(m.topic.clone(), id);
                id
            }
        };
        w.write_to_known_channel(
            &mcap::records::MessageHeader {
                channel_id: id,
                sequence: seq as u32,
                log_time: m.log_time,
                publish_time: m.log_time,
            },
            &m.data,
        )
        .map_err(|e| io(path, e))?;
    }
    w.finish().map_err(|e| io(path, e))?;
    Ok(())
}

/// Writes `messages` as a rosbag2 SQLite3 file (the `topics` and `messages` tables).
pub fn write_db3<M: Borrow<OwnedMessage>>(
    path: &Path,
    messages: impl IntoIterator<Item = M>,
) -> LogResult<()> {
    let _ = std::fs::remove_file(path);
    let c = rusqlite::Connection::open(path).map_err(|e| io(path, e))?;
    c.execute_batch(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
         INSERT INTO schema VALUES (3, 'humble');
         CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
             serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
         CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
             timestamp INTEGER NOT NULL, data BLOB NOT NULL);
         CREATE INDEX timestamp_idx ON messages (timestamp ASC);",
    )
    .map_err(|e| io(path, e))?;
    c.execute_batch("BEGIN").map_err(|e| io(path, e))?;
    let mut topics: BTreeMap<String, i64> = BTreeMap::new();
    for m in messages {
        let m = m.borrow();
        let id = match topics.get(&m.topic) {
            Some(&id) => id,
            None => {
                let id = topics.len() as i64 + 1;
                c.execute(
                    "INSERT INTO topics VALUES (?1, ?2, ?3, 'cdr', '')",
                    rusqlite::params![id, m.topic, m.type_name],
                )
                .map_err(|e| io(path, e))?;
                topics.insert(m.topic.clone(), id);
                id
            }
        };
        c.execute(
            "INSERT INTO messages (topic_id, timestamp, data) VALUES (?1, ?2, ?3)",
            rusqlite::params![id, m.log_time as i64, m.data],
        )
        .map_err(|e| io(path, e))?;
    }
    c.execute_batch("COMMIT").map_err(|e| io(path, e))?;
    Ok(())
}
