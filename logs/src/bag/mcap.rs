//! An MCAP bag file, streamed with the `mcap` crate's sans-io `MessageReader` (chunks
//! uncompressed, lz4 or zstd, decompressed one at a time): the file is read in pieces of
//! the size the reader asks for, never mapped or held whole.

use std::io::Read;
use std::path::Path;

use mcap::sans_io::{LinearReaderOptions, MessageReadEvent, MessageReader};

use super::{label_of, BagMessage, BagProgress, Flow};
use crate::error::{LogError, LogResult, Place};

/// The longest record accepted (256 MiB; a 16-million-cell map is 16 MB), so a corrupt
/// length cannot make the reader buffer more.
pub const MAX_MCAP_RECORD: usize = 256 << 20;

/// A reader event, owned, so it can leave the unwind guard.
enum Event {
    Read(usize),
    Message(mcap::Message<'static>),
}

pub(super) fn read(
    path: &Path,
    index: &mut u64,
    state: &mut BagProgress,
    each: &mut dyn FnMut(BagMessage<'_>) -> LogResult<Flow>,
    progress: &mut dyn FnMut(BagProgress),
) -> LogResult<Flow> {
    let label = label_of(path);
    let mut file = std::fs::File::open(path).map_err(|e| LogError::file(&label, e.to_string()))?;
    // Each chunk's CRC is checked before any of its records is parsed, so a corrupt chunk
    // is refused as such rather than parsed.
    let options = LinearReaderOptions::default()
        .with_record_length_limit(MAX_MCAP_RECORD)
        .with_prevalidate_chunk_crcs(true);
    let mut reader = MessageReader::new_with_options(options);
    let mut offset = 0u64;
    let mut in_file = 0u64;
    loop {
        // mcap 0.26's reader can overflow an integer on a record longer than its chunk
        // (an arithmetic panic in a debug build): caught here and refused as malformed.
        let next = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            reader.next_event().map(|e| {
                e.map(|event| match event {
                    MessageReadEvent::ReadRequest(n) => Event::Read(n),
                    MessageReadEvent::Message(m) => Event::Message(m),
                })
            })
        }));
        let event = match next {
            Ok(Some(event)) => event,
            Ok(None) => break,
            Err(_) => {
                return Err(LogError::new(
                    &label,
                    Place::Offset(offset),
                    None,
                    format!(
                        "after {in_file} messages, the MCAP reader failed on malformed records"
                    ),
                ))
            }
        };
        let event = event.map_err(|e| {
            LogError::new(
                &label,
                Place::Offset(offset),
                None,
                format!("after {in_file} messages, the MCAP reader stopped: {e}"),
            )
        })?;
        match event {
            Event::Read(need) => {
                let n = file.read(reader.insert(need.min(1 << 24))).map_err(|e| {
                    LogError::new(&label, Place::Offset(offset), None, e.to_string())
                })?;
                reader.notify_read(n);
                offset += n as u64;
                state.done += n as u64;
            }
            Event::Message(m) => {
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
