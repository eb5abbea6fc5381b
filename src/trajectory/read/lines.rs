//! Lines of a trajectory file, read one at a time into a reused buffer, counted for error
//! messages, bounded in length and checked to be UTF-8: what every trajectory reader needs.

use super::TrajectoryError;
use std::io::{BufRead, Read};

/// Longest line read, in bytes (a frame's lines are a few hundred bytes).
const MAX_LINE: u64 = 1 << 20;

/// A line-by-line reader naming its file and the current line in errors.
pub struct Lines<R> {
    input: R,
    file: String,
    line: u64,
    /// The current line, without its line end.
    pub text: String,
}

impl<R: BufRead> Lines<R> {
    /// Reads from `input`, naming it `file` in errors.
    pub fn new(input: R, file: &str) -> Self {
        Lines { input, file: file.to_string(), line: 0, text: String::new() }
    }

    /// Number of the current line, from 1 (0 before the first).
    pub fn number(&self) -> u64 {
        self.line
    }

    /// A format error at the current line.
    pub fn error(&self, message: impl Into<String>) -> TrajectoryError {
        TrajectoryError::Format { file: self.file.clone(), line: self.line, message: message.into() }
    }

    fn io_error(&self, error: std::io::Error) -> TrajectoryError {
        TrajectoryError::Io { file: self.file.clone(), message: error.to_string() }
    }

    /// Reads the next line into `self.text` (without its line end); false at the end of input.
    pub fn read(&mut self) -> Result<bool, TrajectoryError> {
        let mut bytes = std::mem::take(&mut self.text).into_bytes();
        bytes.clear();
        let read = (&mut self.input).take(MAX_LINE).read_until(b'\n', &mut bytes).map_err(|e| self.io_error(e))?;
        if read == 0 {
            return Ok(false);
        }
        self.line += 1;
        if bytes.last() != Some(&b'\n') && read as u64 == MAX_LINE {
            return Err(self.error(format!("a line longer than {MAX_LINE} bytes")));
        }
        while matches!(bytes.last(), Some(b'\n' | b'\r')) {
            bytes.pop();
        }
        self.text = String::from_utf8(bytes).map_err(|_| self.error("not UTF-8 text"))?;
        Ok(true)
    }

    /// Skips the next line unread; false at the end of input.
    pub fn skip(&mut self) -> Result<bool, TrajectoryError> {
        let read = self.input.skip_until(b'\n').map_err(|e| self.io_error(e))?;
        self.line += u64::from(read > 0);
        Ok(read > 0)
    }
}
