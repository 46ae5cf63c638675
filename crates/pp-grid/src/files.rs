//! File helpers shared by the format modules: read and write whole files, mapping I/O
//! failures to [`GridError::Io`] naming the file.

use crate::GridError;
use std::path::Path;

/// Reads a whole file as UTF-8 text.
pub(crate) fn read_text(path: &Path) -> Result<String, GridError> {
    let bytes = read_bytes(path)?;
    String::from_utf8(bytes).map_err(|e| {
        let valid = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = 1 + valid.iter().filter(|&&b| b == b'\n').count();
        GridError::parse(path, line, "expected UTF-8 text, found an invalid byte sequence")
    })
}

/// Reads a whole file as bytes.
pub(crate) fn read_bytes(path: &Path) -> Result<Vec<u8>, GridError> {
    std::fs::read(path).map_err(|e| GridError::io(path, &e))
}

/// Writes a whole file.
pub(crate) fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), GridError> {
    std::fs::write(path, bytes).map_err(|e| GridError::io(path, &e))
}

/// Lines of a text with their 1-based numbers, `\r` stripped (CRLF files).
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
}

/// A short quotation of a line for error messages (at most 40 characters).
pub(crate) fn quote(line: &str) -> String {
    let mut s: String = line.chars().take(40).collect();
    if line.chars().count() > 40 {
        s.push('…');
    }
    format!("{s:?}")
}
