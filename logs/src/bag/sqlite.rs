//! A SQLite3 bag file (`.db3`), read with `rusqlite` (SQLite compiled in, `bundled`): the
//! `topics` table once, then the `messages` table row by row in timestamp order, one row
//! in memory at a time.

use std::collections::BTreeMap;
use std::path::Path;

use rusqlite::{Connection, OpenFlags};

use super::{label_of, BagMessage, BagProgress, Flow};
use crate::error::{LogError, LogResult, Place};

fn open(path: &Path) -> LogResult<Connection> {
    Connection::open_with_flags(
        path,
        OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(|e| LogError::file(&label_of(path), format!("not a readable SQLite3 file: {e}")))
}

fn sql_err(path: &Path, what: &str, e: rusqlite::Error) -> LogError {
    LogError::file(
        &label_of(path),
        format!("{what}: {e} (is it a rosbag2 .db3 file?)"),
    )
}

/// The number of messages in the file.
pub(super) fn count(path: &Path) -> LogResult<u64> {
    let c = open(path)?;
    c.query_row("SELECT COUNT(*) FROM messages", [], |r| r.get::<_, i64>(0))
        .map(|n| n.max(0) as u64)
        .map_err(|e| sql_err(path, "the messages table", e))
}

pub(super) fn read(
    path: &Path,
    index: &mut u64,
    state: &mut BagProgress,
    each: &mut dyn FnMut(BagMessage<'_>) -> LogResult<Flow>,
    progress: &mut dyn FnMut(BagProgress),
) -> LogResult<Flow> {
    let label = label_of(path);
    let c = open(path)?;
    let mut topics: BTreeMap<i64, (String, String, String)> = BTreeMap::new();
    {
        let mut q = c
            .prepare("SELECT id, name, type, serialization_format FROM topics")
            .map_err(|e| sql_err(path, "the topics table", e))?;
        let rows = q
            .query_map([], |r| Ok((r.get(0)?, (r.get(1)?, r.get(2)?, r.get(3)?))))
            .map_err(|e| sql_err(path, "the topics table", e))?;
        for row in rows {
            let (id, t) = row.map_err(|e| sql_err(path, "the topics table", e))?;
            topics.insert(id, t);
        }
    }
    let mut q = c
        .prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")
        .map_err(|e| sql_err(path, "the messages table", e))?;
    let mut rows = q
        .query([])
        .map_err(|e| sql_err(path, "the messages table", e))?;
    loop {
        let row = rows.next().map_err(|e| {
            LogError::new(
                &label,
                Place::File,
                None,
                format!("after message {index}: {e}"),
            )
        })?;
        let Some(row) = row else { break };
        let bad = |field: &str, e: rusqlite::Error| {
            LogError::new(
                &label,
                Place::File,
                Some(field),
                format!("message {index}: {e}"),
            )
        };
        let topic_id: i64 = row.get(0).map_err(|e| bad("topic_id", e))?;
        let stamp: i64 = row.get(1).map_err(|e| bad("timestamp", e))?;
        let data = row
            .get_ref(2)
            .map_err(|e| bad("data", e))?
            .as_blob()
            .map_err(|e| {
                LogError::new(
                    &label,
                    Place::File,
                    Some("data"),
                    format!("message {index}: {e}"),
                )
            })?;
        let Some((topic, type_name, encoding)) = topics.get(&topic_id) else {
            return Err(LogError::new(
                &label,
                Place::File,
                Some("topic_id"),
                format!("message {index} names topic id {topic_id}, which the topics table does not hold"),
            ));
        };
        let flow = each(BagMessage {
            index: *index,
            topic,
            type_name,
            encoding,
            log_time: stamp.max(0) as u64,
            data,
        })?;
        *index += 1;
        state.done += 1;
        state.messages += 1;
        progress(*state);
        if flow == Flow::Stop {
            return Ok(Flow::Stop);
        }
    }
    Ok(Flow::Continue)
}
