//! Where a model's bytes come from: a file, or bytes already in memory (the
//! pure entry points, which fuzzing and tests use). Either way the loaders
//! stream through it and know its size, so every count in the file can be
//! checked against the bytes that could back it.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Cursor};
use std::path::Path;

pub(crate) enum Source<'a> {
    File(&'a Path),
    Bytes { name: &'a str, bytes: &'a [u8] },
}

impl<'a> Source<'a> {
    /// The name errors use.
    pub fn name(&self) -> String {
        match self {
            Source::File(path) => path.display().to_string(),
            Source::Bytes { name, .. } => name.to_string(),
        }
    }

    /// A fresh reader from the first byte, and the total size. Opening
    /// again is how the error paths look a line up without holding the file.
    pub fn open(&self) -> io::Result<(Box<dyn BufRead + 'a>, u64)> {
        match self {
            Source::File(path) => {
                // Before opening: a FIFO would block the open.
                crate::files::regular_or_absent(path)?;
                let file = File::open(path)?;
                let len = file.metadata()?.len();
                Ok((Box::new(BufReader::new(file)), len))
            }
            Source::Bytes { bytes, .. } => Ok((Box::new(Cursor::new(*bytes)), bytes.len() as u64)),
        }
    }
}
