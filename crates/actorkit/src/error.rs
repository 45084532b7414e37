//! One error type for the core. Messages name the format, the part and the byte offset where known,
//! so the CLI only has to put the file name in front.

use std::fmt;

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// The bytes are not a valid file of the format being read.
    Format { format: &'static str, part: Option<String>, offset: Option<u64>, message: String },
    /// The input is well formed but cannot be used (empty model, unknown root name, bad option).
    Input(String),
}

impl Error {
    pub fn format(format: &'static str, message: impl Into<String>) -> Self {
        Error::Format { format, part: None, offset: None, message: message.into() }
    }
    pub fn at(mut self, offset: u64) -> Self {
        if let Error::Format { offset: o, .. } = &mut self {
            o.get_or_insert(offset);
        }
        self
    }
    pub fn in_part(mut self, name: &str) -> Self {
        if let Error::Format { part, .. } = &mut self {
            part.get_or_insert_with(|| name.trim().to_string());
        }
        self
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Format { format, part, offset, message } => {
                write!(f, "{format}")?;
                if let Some(p) = part {
                    write!(f, ", object \"{p}\"")?;
                }
                write!(f, ": {message}")?;
                if let Some(o) = offset {
                    write!(f, " (byte offset {o})")?;
                }
                Ok(())
            }
            Error::Input(m) => write!(f, "{m}"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;
