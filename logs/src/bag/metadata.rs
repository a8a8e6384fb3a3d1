//! rosbag2's `metadata.yaml`, the two keys a reader needs: `storage_identifier` and
//! `relative_file_paths` (read line by line; the rest of the file is rosbag2's own record).

use super::Storage;
use crate::error::{LogError, LogResult, Place};

/// The storage and the files (relative to the bag directory) a `metadata.yaml` names.
pub fn parse_metadata(text: &str) -> LogResult<(Storage, Vec<String>)> {
    const FILE: &str = "metadata.yaml";
    let mut storage = None;
    let mut files = Vec::new();
    let mut in_files = None::<usize>;
    for (i, line) in text.lines().enumerate() {
        let indent = line.len() - line.trim_start().len();
        let t = line.trim();
        if let Some(base) = in_files {
            if let Some(item) = t.strip_prefix("- ") {
                if indent >= base {
                    files.push(unquote(item).to_string());
                    continue;
                }
            }
            if !t.is_empty() {
                in_files = None;
            }
        }
        if let Some(v) = t.strip_prefix("compression_mode:") {
            let mode = unquote(v.trim());
            if !mode.is_empty() && !mode.eq_ignore_ascii_case("none") {
                return Err(LogError::new(
                    FILE,
                    Place::Line(i + 1),
                    Some("compression_mode"),
                    format!(
                        "the bag is {mode}-compressed by rosbag2 (not read here): convert it with `ros2 bag convert` to an uncompressed bag (MCAP's own lz4 or zstd chunks are read)"
                    ),
                ));
            }
        }
        if let Some(v) = t.strip_prefix("storage_identifier:") {
            storage = Some(match unquote(v.trim()) {
                "mcap" => Storage::Mcap,
                "sqlite3" => Storage::Sqlite3,
                other => {
                    return Err(LogError::new(
                        FILE,
                        Place::Line(i + 1),
                        Some("storage_identifier"),
                        format!("'{other}' is neither mcap nor sqlite3"),
                    ))
                }
            });
        } else if t == "relative_file_paths:" {
            in_files = Some(indent);
        }
    }
    let storage = storage.ok_or_else(|| {
        LogError::new(
            FILE,
            Place::File,
            Some("storage_identifier"),
            "the key is missing",
        )
    })?;
    if files.is_empty() {
        return Err(LogError::new(
            FILE,
            Place::File,
            Some("relative_file_paths"),
            "no file is listed",
        ));
    }
    Ok((storage, files))
}

fn unquote(s: &str) -> &str {
    let s = s.trim();
    s.strip_prefix('"')
        .and_then(|x| x.strip_suffix('"'))
        .or_else(|| s.strip_prefix('\'').and_then(|x| x.strip_suffix('\'')))
        .unwrap_or(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_storage_and_the_files_are_read() {
        let text = "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: mcap\n  duration:\n    nanoseconds: 1\n  relative_file_paths:\n    - rec_0.mcap\n    - \"rec_1.mcap\"\n  topics_with_message_count:\n    - topic_metadata:\n        name: /scan\n";
        let (s, f) = parse_metadata(text).unwrap();
        assert_eq!(s, Storage::Mcap);
        assert_eq!(f, vec!["rec_0.mcap", "rec_1.mcap"]);
        let e =
            parse_metadata("  compression_format: zstd\n  compression_mode: FILE\n").unwrap_err();
        assert!(
            e.to_string().starts_with(
                "metadata.yaml line 2, field 'compression_mode': the bag is FILE-compressed"
            ),
            "{e}"
        );
        assert!(parse_metadata("  compression_mode: \"\"\n  storage_identifier: sqlite3\n  relative_file_paths:\n  - a.db3\n").is_ok());
        let e = parse_metadata("storage_identifier: rosbag_v2\n").unwrap_err();
        assert_eq!(e.to_string(), "metadata.yaml line 1, field 'storage_identifier': 'rosbag_v2' is neither mcap nor sqlite3");
    }
}
