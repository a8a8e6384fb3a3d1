//! [`LogError`]: a fault in a recording, naming the file, the place (a line, or a bag
//! message's index, topic and stamp) and the field, so the user can go straight to it.

use std::fmt;

/// Where in a recording a fault lies.
#[derive(Debug, Clone, PartialEq)]
pub enum Place {
    /// The file as a whole (a missing topic, an unreadable header).
    File,
    /// A 1-based line of a text log (CARMEN).
    Line(usize),
    /// A bag message: its 0-based index in the bag's storage order, its topic and its
    /// header stamp (s) when it was read far enough to have one.
    Message {
        /// 0-based, counting every message of the bag in storage order.
        index: u64,
        /// The message's topic.
        topic: String,
        /// Its header stamp, seconds.
        stamp: Option<f64>,
    },
    /// A byte offset into a binary file (a truncated MCAP record).
    Offset(u64),
}

impl fmt::Display for Place {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Place::File => Ok(()),
            Place::Line(n) => write!(f, " line {n}"),
            Place::Message {
                index,
                topic,
                stamp,
            } => {
                write!(f, " message {index} on {topic}")?;
                if let Some(s) = stamp {
                    write!(f, " (stamp {s:.3} s)")?;
                }
                Ok(())
            }
            Place::Offset(o) => write!(f, " at byte {o}"),
        }
    }
}

/// A fault in a recording: file, place, field, and what is wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct LogError {
    /// The file's label (its last path component).
    pub file: String,
    /// Where in the file.
    pub place: Place,
    /// The field at fault (`theta`, `ranges[3]`, `header.stamp`), when there is one.
    pub field: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl LogError {
    /// An error in `file` at `place`.
    pub fn new(file: &str, place: Place, field: Option<&str>, message: impl Into<String>) -> Self {
        LogError {
            file: file.to_string(),
            place,
            field: field.map(str::to_string),
            message: message.into(),
        }
    }

    /// An error about the file as a whole.
    pub fn file(file: &str, message: impl Into<String>) -> Self {
        LogError::new(file, Place::File, None, message)
    }
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}", self.file, self.place)?;
        if let Some(field) = &self.field {
            write!(f, ", field '{field}'")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for LogError {}

/// The result of reading a recording.
pub type LogResult<T> = Result<T, LogError>;
