//! The one error type of the robot file formats, and the warnings that travel beside a
//! successful parse.
//!
//! Every error names the file (a label the caller supplies, usually the file name), the
//! 1-based line when the format has lines, and the key, column or header field at fault,
//! so a roboticist can go straight to the spot: `map.yaml line 4: 'resolution' must be a
//! positive number, got "abc"`.

use alloc::string::String;
use core::fmt;

/// What sort of fault an error reports, for callers that react to kinds (tests, the UI).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The text does not follow the format's syntax (bad YAML, bad CSV, bad PGM header).
    Syntax,
    /// Legal in the full format but outside the documented subset (anchors, rotated maps).
    Unsupported,
    /// A required key, column or header field is absent.
    Missing,
    /// A value has the wrong type (a string where a number belongs).
    Type,
    /// A value has the right type but an unacceptable value (negative resolution).
    Value,
    /// A key or column appears twice.
    Duplicate,
    /// A documented size limit was exceeded; nothing larger was allocated.
    Limit,
    /// A count disagrees with what the header or the angles imply (pixel bytes, ray count).
    Length,
    /// The caller misused an API (pushed after `finish`); not the file's fault.
    Usage,
}

/// Which part of a line an error or warning points at, beyond the line itself.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Field {
    /// A YAML key, such as `resolution` or `z_hit`.
    Key(String),
    /// A CSV column, such as `theta` or `r17`; shown as `, column 'theta'` after the line.
    Column(String),
    /// A PGM header field (`magic`, `width`, `height`, `maxval`) or the pixel data.
    Header(String),
}

impl Field {
    /// The bare name of the key, column or header field.
    pub fn name(&self) -> &str {
        match self {
            Field::Key(s) | Field::Column(s) | Field::Header(s) => s,
        }
    }
}

/// A fault in a robot file: which file, which line, which field, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RobotFileError {
    /// What sort of fault this is.
    pub kind: ErrorKind,
    /// The caller's label for the file (`map.yaml`, `scans.csv`).
    pub file: String,
    /// The 1-based line at fault, when the format has lines and the fault has one.
    pub line: Option<usize>,
    /// The 1-based character column at fault, for formats read by position (JSON).
    pub column: Option<usize>,
    /// The key, column or header field at fault, when there is one.
    pub field: Option<Field>,
    /// The human explanation; for keys and header fields it already quotes the name.
    pub message: String,
}

impl RobotFileError {
    /// An error of `kind` in `file` at `line` (if any) about `field` (if any).
    pub fn new(
        kind: ErrorKind,
        file: &str,
        line: Option<usize>,
        field: Option<Field>,
        message: String,
    ) -> Self {
        Self {
            kind,
            file: String::from(file),
            line,
            column: None,
            field,
            message,
        }
    }

    /// The same error, pointing at the 1-based character `column` of its line.
    pub fn at_column(self, column: usize) -> Self {
        Self {
            column: Some(column),
            ..self
        }
    }

    /// The field's bare name, or `""` when the error names no field.
    pub fn field_name(&self) -> &str {
        self.field.as_ref().map_or("", Field::name)
    }
}

fn write_location(
    f: &mut fmt::Formatter<'_>,
    file: &str,
    line: Option<usize>,
    column: Option<usize>,
    field: Option<&Field>,
) -> fmt::Result {
    f.write_str(file)?;
    if let Some(line) = line {
        write!(f, " line {line}")?;
    }
    if let Some(Field::Column(c)) = field {
        write!(f, ", column '{c}'")?;
    } else if let Some(column) = column {
        write!(f, ", column {column}")?;
    }
    Ok(())
}

impl fmt::Display for RobotFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_location(f, &self.file, self.line, self.column, self.field.as_ref())?;
        write!(f, ": {}", self.message)
    }
}

impl core::error::Error for RobotFileError {}

/// Something worth telling the user that did not stop the parse (an ignored key, a model
/// read as its nearest supported one, readings set aside).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// The caller's label for the file.
    pub file: String,
    /// The 1-based line concerned, if one.
    pub line: Option<usize>,
    /// The key or column concerned, if one.
    pub field: Option<Field>,
    /// The human explanation.
    pub message: String,
}

impl Warning {
    /// A warning about `file` at `line` (if any) and `field` (if any).
    pub fn new(file: &str, line: Option<usize>, field: Option<Field>, message: String) -> Self {
        Self {
            file: String::from(file),
            line,
            field,
            message,
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_location(f, &self.file, self.line, None, self.field.as_ref())?;
        write!(f, ": warning: {}", self.message)
    }
}
