//! The one error a grade returns: a fault in one of the user's files (file, line, field),
//! or a computation core refused (which names its input).

use core::fmt;

use inloop_files::RobotFileError;

/// Why a grade could not be made.
#[derive(Debug, Clone, PartialEq)]
pub enum GradeError {
    /// A file is malformed, too large, or disagrees with another (the map, a pose).
    File(RobotFileError),
    /// An instrument refused its input (no readings in a split, a model out of range).
    Compute(inloop_core::Error),
}

impl fmt::Display for GradeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GradeError::File(e) => write!(f, "{e}"),
            GradeError::Compute(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for GradeError {}

impl From<RobotFileError> for GradeError {
    fn from(e: RobotFileError) -> GradeError {
        GradeError::File(e)
    }
}

impl From<inloop_core::Error> for GradeError {
    fn from(e: inloop_core::Error) -> GradeError {
        GradeError::Compute(e)
    }
}

/// Result of the grade's functions.
pub type GradeResult<T> = core::result::Result<T, GradeError>;
