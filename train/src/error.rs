//! The trainer's one error type: a fault from core's checks, from candle, from a file, or
//! from the command line, each carried with what it is about so `?` can pass it up.

use std::fmt;

/// What stopped a training, export or import run.
#[derive(Debug)]
pub enum TrainError {
    /// A check of core's (a model, a weights file, a calibration input) refused a value.
    Core(inloop_core::Error),
    /// candle failed inside the network or the loss.
    Candle(candle_core::Error),
    /// A file could not be read or written.
    Io {
        /// The file.
        path: String,
        /// What the system said.
        source: std::io::Error,
    },
    /// A file is not what its format describes (the error names the file, line and field).
    File(Box<inloop_files::RobotFileError>),
    /// The command line asked for something that does not exist.
    Usage(String),
    /// An error about the contents of a file, with the file named.
    InFile {
        /// The file.
        path: String,
        /// What is wrong with it.
        source: Box<TrainError>,
    },
}

/// Result of the trainer.
pub type TrainResult<T> = Result<T, TrainError>;

impl TrainError {
    /// A command-line mistake, explained by `message`.
    pub fn usage(message: impl Into<String>) -> TrainError {
        TrainError::Usage(message.into())
    }

    /// This error as one about the contents of the file `path`.
    pub fn in_file(self, path: impl Into<String>) -> TrainError {
        TrainError::InFile {
            path: path.into(),
            source: Box::new(self),
        }
    }

    /// A file error about `path`.
    pub fn io(path: impl Into<String>, source: std::io::Error) -> TrainError {
        TrainError::Io {
            path: path.into(),
            source,
        }
    }
}

impl fmt::Display for TrainError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TrainError::Core(e) => write!(f, "{e}"),
            TrainError::Candle(e) => write!(f, "candle: {e}"),
            TrainError::Io { path, source } => write!(f, "{path}: {source}"),
            TrainError::File(e) => write!(f, "{e}"),
            TrainError::Usage(message) => f.write_str(message),
            TrainError::InFile { path, source } => write!(f, "{path}: {source}"),
        }
    }
}

impl std::error::Error for TrainError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            TrainError::Core(e) => Some(e),
            TrainError::Candle(e) => Some(e),
            TrainError::Io { source, .. } => Some(source),
            TrainError::File(e) => Some(e.as_ref()),
            TrainError::Usage(_) => None,
            TrainError::InFile { source, .. } => Some(source.as_ref()),
        }
    }
}

impl From<inloop_core::Error> for TrainError {
    fn from(e: inloop_core::Error) -> TrainError {
        TrainError::Core(e)
    }
}

impl From<candle_core::Error> for TrainError {
    fn from(e: candle_core::Error) -> TrainError {
        TrainError::Candle(e)
    }
}

impl From<inloop_files::RobotFileError> for TrainError {
    fn from(e: inloop_files::RobotFileError) -> TrainError {
        TrainError::File(Box::new(e))
    }
}
