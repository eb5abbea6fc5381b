//! Reading input files, checked: a missing file or a bad line is a [`PlotError::Input`] naming
//! the file (and line), and a CSV is read line by line, each line bounded and complete.

use super::MAX_LINE_BYTES;
use crate::output::plot::PlotError;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

/// A bad input file.
pub(super) fn input(path: &Path, message: impl std::fmt::Display) -> PlotError {
    PlotError::Input(format!("{}: {message}", path.display()))
}

/// A bad line of an input file.
pub(super) fn at(path: &Path, line: usize, message: impl std::fmt::Display) -> PlotError {
    PlotError::Input(format!("{}:{line}: {message}", path.display()))
}

/// Opens an input file, which must exist.
pub(super) fn open(path: &Path) -> Result<std::fs::File, PlotError> {
    if !path.is_file() {
        return Err(input(path, "missing (is this a directory written by `vibrobed run`?)"));
    }
    std::fs::File::open(path).map_err(|e| input(path, e))
}

/// A CSV file read line by line, checked: the exact header, every line complete.
pub(super) struct Lines<'a> {
    path: &'a Path,
    reader: BufReader<std::fs::File>,
    buffer: String,
    line: usize,
    names: Vec<&'a str>,
}

/// One row: its line number and fields.
pub(super) struct Row<'a> {
    path: &'a Path,
    pub(super) line: usize,
    pub(super) values: Vec<&'a str>,
    names: &'a [&'a str],
}

impl Row<'_> {
    pub(super) fn error(&self, message: impl std::fmt::Display) -> PlotError {
        at(self.path, self.line, message)
    }

    pub(super) fn bad(&self, k: usize, what: &str) -> PlotError {
        self.error(format!("column {}: {what}: {:?}", self.names[k], self.values[k]))
    }

    /// A finite number.
    pub(super) fn number(&self, k: usize) -> Result<f64, PlotError> {
        match self.values[k].parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.bad(k, "not a finite number")),
            Err(_) => Err(self.bad(k, "not a number")),
        }
    }

    /// A finite number ≥ 0.
    pub(super) fn non_negative(&self, k: usize) -> Result<f64, PlotError> {
        let v = self.number(k)?;
        if v < 0.0 { Err(self.bad(k, "negative")) } else { Ok(v) }
    }

    /// Empty, or a finite number (≥ 0 if `non_negative`).
    pub(super) fn optional(&self, k: usize, non_negative: bool) -> Result<Option<f64>, PlotError> {
        match (self.values[k].is_empty(), non_negative) {
            (true, _) => Ok(None),
            (false, true) => self.non_negative(k).map(Some),
            (false, false) => self.number(k).map(Some),
        }
    }

    /// An index or count (a non-negative integer).
    pub(super) fn index(&self, k: usize) -> Result<usize, PlotError> {
        self.values[k].parse::<usize>().map_err(|_| self.bad(k, "not a non-negative integer"))
    }
}

impl<'a> Lines<'a> {
    pub(super) fn open(path: &'a Path, header: &'a str) -> Result<Lines<'a>, PlotError> {
        Self::open_any(path, &[header])
    }

    /// Opens a CSV whose header is one of `headers` (the current one first, then those of
    /// earlier versions still read); [`Lines::columns`] tells which.
    pub(super) fn open_any(path: &'a Path, headers: &[&'a str]) -> Result<Lines<'a>, PlotError> {
        let mut lines =
            Lines { path, reader: BufReader::new(open(path)?), buffer: String::new(), line: 0, names: Vec::new() };
        if !lines.advance()? {
            return Err(input(path, "empty (no header)"));
        }
        let text = lines.text();
        match headers.iter().find(|&&h| h == text) {
            Some(header) => {
                lines.names = header.split(',').collect();
                Ok(lines)
            }
            None => Err(at(path, 1, format!("the header is {text:?}, not {:?}", headers[0]))),
        }
    }

    /// The number of columns of the header read.
    pub(super) fn columns(&self) -> usize {
        self.names.len()
    }

    /// Reads the next line; false at the end of the file.
    pub(super) fn advance(&mut self) -> Result<bool, PlotError> {
        self.buffer.clear();
        let n = (&mut self.reader)
            .take(MAX_LINE_BYTES + 1)
            .read_line(&mut self.buffer)
            .map_err(|e| at(self.path, self.line + 1, e))?;
        if n == 0 {
            return Ok(false);
        }
        self.line += 1;
        if !self.buffer.ends_with('\n') {
            if self.buffer.len() as u64 > MAX_LINE_BYTES {
                return Err(at(
                    self.path,
                    self.line,
                    format!("longer than {MAX_LINE_BYTES} bytes: not a line `run` writes"),
                ));
            }
            return Err(at(self.path, self.line, "the last line is cut short (no end of line)"));
        }
        Ok(true)
    }

    /// The line read, without its end of line.
    pub(super) fn text(&self) -> &str {
        let text = self.buffer.strip_suffix('\n').unwrap_or(&self.buffer);
        text.strip_suffix('\r').unwrap_or(text)
    }

    /// The next row, with as many fields as the header; None at the end of the file.
    pub(super) fn next(&mut self) -> Result<Option<Row<'_>>, PlotError> {
        if !self.advance()? {
            return Ok(None);
        }
        let (path, line, expected) = (self.path, self.line, self.names.len());
        let text = self.text();
        let values: Vec<&str> = text.split(',').collect();
        if values.len() != expected {
            let what =
                if text.trim().is_empty() { "an empty line".to_string() } else { format!("{} fields", values.len()) };
            return Err(at(path, line, format!("{what}, not the header's {expected} (a cut or damaged line?)")));
        }
        Ok(Some(Row { path, line, values, names: &self.names }))
    }
}
