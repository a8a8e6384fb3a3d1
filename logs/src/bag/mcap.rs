//! An MCAP bag file, streamed with the `mcap` crate's sans-io `MessageReader` (chunks
//! uncompressed, lz4 or zstd, decompressed one at a time): the file is read in pieces of
//! the size the reader asks for, never mapped or held whole.

use std::io::Read;
use std::path::Path;

use mcap::sans_io::{LinearReaderOptions, MessageReadEvent, MessageReader};

use super::{label_of, BagMessage, BagProgress, Flow};
use crate::error::{LogError, LogResult, Place};

/// The longest record (or decompressed chunk) accepted: 1 GiB.
pub const MAX_MCAP_RECORD: usize = 1 << 30;

pub(super) fn read(
    path: &Path,
    index: &mut u64,
    state: &mut BagProgress,
    each: &mut dyn FnMut(BagMessage<'_>) -> LogResult<Flow>,
    progress: &mut dyn FnMut(BagProgress),
) -> LogResult<Flow> {
    let label = label_of(path);
    let mut file = std::fs::File::open(path).map_err(|e| LogError::file(&label, e.to_string()))?;
    let options = LinearReaderOptions::default()
        .with_record_length_limit(MAX_MCAP_RECORD)
        .with_validate_chunk_crcs(true);
    let mut reader = MessageReader::new_with_options(options);
    let mut offset = 0u64;
    let mut in_file = 0u64;
    while let Some(event) = reader.next_event() {
        let event = event.map_err(|e| {
            LogError::new(
                &label,
                Place::Offset(offset),
                None,
                format!("after {in_file} messages, the MCAP reader stopped: {e}"),
            )
        })?;
        match event {
            MessageReadEvent::ReadRequest(need) => {
                let n = file.read(reader.insert(need.min(1 << 24))).map_err(|e| {
                    LogError::new(&label, Place::Offset(offset), None, e.to_string())
                })?;
                reader.notify_read(n);
                offset += n as u64;
                state.done += n as u64;
            }
            MessageReadEvent::Message(m) => {
                let type_name = m.channel.schema.as_ref().map_or("", |s| s.name.as_str());
                let flow = each(BagMessage {
                    index: *index,
                    topic: &m.channel.topic,
                    type_name,
                    encoding: &m.channel.message_encoding,
                    log_time: m.log_time,
                    data: &m.data,
                })?;
                *index += 1;
                in_file += 1;
                state.messages += 1;
                progress(*state);
                if flow == Flow::Stop {
                    return Ok(Flow::Stop);
                }
            }
        }
    }
    Ok(Flow::Continue)
}
