//! A line-bounded, UTF-8-checking reader for the text formats. Third-party
//! parsers (tobj, ply-rs) read through it with `read_line`; it refuses a
//! line longer than [`MAX_LINE_BYTES`] before holding more of it, and a
//! byte that is not UTF-8, and keeps what went wrong and where so the
//! caller can say so (the parsers themselves only see an I/O error).

use std::io::{self, BufRead, Read};

use crate::limits::MAX_LINE_BYTES;

/// Why reading stopped, with the 1-based line it happened on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineFailure {
    pub line: usize,
    pub message: String,
}

pub struct LineReader<R> {
    inner: R,
    /// Lines handed out so far.
    lines: usize,
    /// Bytes consumed so far, by lines or by raw reads.
    offset: u64,
    failure: Option<LineFailure>,
    scratch: Vec<u8>,
}

impl<R: BufRead> LineReader<R> {
    pub fn new(inner: R) -> Self {
        LineReader {
            inner,
            lines: 0,
            offset: 0,
            failure: None,
            scratch: Vec::new(),
        }
    }

    /// Numbered lines (1-based) from here on; stops at the first one that
    /// cannot be read.
    pub fn numbered(self) -> impl Iterator<Item = (usize, String)> {
        self.lines()
            .map_while(Result::ok)
            .enumerate()
            .map(|(i, l)| (i + 1, l))
    }

    /// Lines read so far.
    pub fn lines(&self) -> usize {
        self.lines
    }

    /// Bytes consumed so far.
    pub fn offset(&self) -> u64 {
        self.offset
    }

    /// What made the last read fail, if it was this reader's own check.
    pub fn failure(&self) -> Option<&LineFailure> {
        self.failure.as_ref()
    }

    /// Records `message` as the failure of the line being read and returns
    /// the error to hand the parser; callers wrapping this reader use it for
    /// their own checks.
    pub fn fail(&mut self, message: String) -> io::Error {
        self.fail_at(self.lines + 1, message)
    }

    /// Records `message` as the failure of the line last returned (a
    /// wrapper's check of a line it has read).
    pub fn fail_last(&mut self, message: String) -> io::Error {
        self.fail_at(self.lines, message)
    }

    fn fail_at(&mut self, line: usize, message: String) -> io::Error {
        let failure = LineFailure { line, message };
        let err = io::Error::new(io::ErrorKind::InvalidData, failure.message.clone());
        self.failure = Some(failure);
        err
    }

    /// The next line's bytes, newline included, into `scratch`; refuses one
    /// past the cap without reading further.
    fn next_line_bytes(&mut self) -> io::Result<usize> {
        self.scratch.clear();
        loop {
            let available = self.inner.fill_buf()?;
            if available.is_empty() {
                break;
            }
            let (take, done) = match available.iter().position(|&b| b == b'\n') {
                Some(i) => (i + 1, true),
                None => (available.len(), false),
            };
            if self.scratch.len() + take > MAX_LINE_BYTES + 1 {
                return Err(self.fail(format!(
                    "line is longer than {MAX_LINE_BYTES} bytes: expected a text file with short lines"
                )));
            }
            self.scratch.extend_from_slice(&available[..take]);
            self.inner.consume(take);
            self.offset += take as u64;
            if done {
                break;
            }
        }
        Ok(self.scratch.len())
    }
}

impl<R: BufRead> Read for LineReader<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.offset += n as u64;
        Ok(n)
    }
}

impl<R: BufRead> BufRead for LineReader<R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        self.inner.fill_buf()
    }

    fn consume(&mut self, amt: usize) {
        self.inner.consume(amt);
        self.offset += amt as u64;
    }

    // `lines()` and ply-rs call this once per line.
    fn read_line(&mut self, buf: &mut String) -> io::Result<usize> {
        let start = self.offset;
        let n = self.next_line_bytes()?;
        if n == 0 {
            return Ok(0);
        }
        match std::str::from_utf8(&self.scratch) {
            Ok(text) => buf.push_str(text),
            Err(e) => {
                let good = e.valid_up_to();
                // The prefix up to the bad byte is valid UTF-8 by definition.
                let column =
                    std::str::from_utf8(&self.scratch[..good]).map_or(0, |s| s.chars().count()) + 1;
                let byte = self.scratch[good];
                return Err(self.fail(format!(
                    "expected UTF-8 text, found byte 0x{byte:02x} at column {column} (byte offset {})",
                    start + good as u64
                )));
            }
        }
        self.lines += 1;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_non_utf8_with_line_column_and_offset() {
        let mut r = LineReader::new(&b"ab\ncd\xffe\n"[..]);
        let mut s = String::new();
        assert_eq!(r.read_line(&mut s).unwrap(), 3);
        assert!(r.read_line(&mut s).is_err());
        let f = r.failure().unwrap();
        assert_eq!(f.line, 2);
        assert!(
            f.message.contains("0xff at column 3 (byte offset 5)"),
            "{f:?}"
        );
    }

    #[test]
    fn refuses_a_line_past_the_cap() {
        let long = vec![b'x'; MAX_LINE_BYTES + 10];
        let mut r = LineReader::new(io::BufReader::new(&long[..]));
        assert!(r.read_line(&mut String::new()).is_err());
        assert!(r.offset() <= (MAX_LINE_BYTES + 10) as u64);
        assert!(r.failure().unwrap().message.contains("longer than"));
    }
}
