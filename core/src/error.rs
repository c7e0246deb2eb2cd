//! One error type for the whole tool: `Input` errors (bad arguments or files; exit code 2)
//! and `Run` errors (I/O failures while running; exit code 1).

use std::fmt;

#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The user's input is wrong: message says what and how to fix it. Exit code 2.
    Input(String),
    /// Something failed while running (I/O). Exit code 1.
    Run(String),
}

impl Error {
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input(_) => 2,
            Error::Run(_) => 1,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Input(m) | Error::Run(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// Shorthand for an input error.
pub fn input<T>(msg: impl Into<String>) -> Result<T> {
    Err(Error::Input(msg.into()))
}

/// Attach a path to an I/O error.
pub fn io_err(path: &std::path::Path, e: std::io::Error) -> Error {
    Error::Run(format!("{}: {e}", path.display()))
}

/// A line to standard error that never panics: a closed pipe (`gaswalk ... 2>&1 | head`)
/// silently drops the message and the command goes on to finish its work.
#[macro_export]
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}
