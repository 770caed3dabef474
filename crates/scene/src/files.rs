//! Files on disk, the one way raygate touches them: only regular files are
//! opened (a FIFO or a device would block or never end), and a write either
//! completes or leaves nothing behind. The bytes go to a temporary file
//! beside the target; every write, the flush and the `sync_all` are
//! checked, and only then is it renamed over the target, so a full disk, a
//! file-size limit or any other failure reports an error, removes the
//! temporary file and leaves an existing target as it was.

use std::fs::{self, File, Metadata, OpenOptions};
use std::io;
use std::path::{Path, PathBuf};

/// What a path that exists is, in words, for messages: "a regular file",
/// "a folder", "a FIFO", "a device", "a socket".
pub fn describe(meta: &Metadata) -> &'static str {
    let kind = meta.file_type();
    if kind.is_file() {
        return "a regular file";
    }
    if kind.is_dir() {
        return "a folder";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return "a FIFO";
        }
        if kind.is_socket() {
            return "a socket";
        }
        if kind.is_block_device() || kind.is_char_device() {
            return "a device";
        }
    }
    "not a regular file"
}

/// Refuses a path that exists (through symlinks) and is not a regular
/// file, without opening it: `Ok(false)` when nothing is there.
pub fn regular_or_absent(path: &Path) -> io::Result<bool> {
    match fs::metadata(path) {
        Ok(meta) if meta.is_file() => Ok(true),
        Ok(meta) => Err(not_regular(&meta)),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(false),
        Err(e) => Err(e),
    }
}

/// The error for a path that is `meta` and not a regular file.
fn not_regular(meta: &Metadata) -> io::Error {
    let message = format!("expected a regular file, found {}", describe(meta));
    io::Error::new(io::ErrorKind::InvalidInput, message)
}

/// The folder a path lives in ("." for a bare file name).
pub fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    }
}

/// Runs `write` on a new temporary file beside `path`, syncs it and renames
/// it over `path`; on any failure removes it. A target that exists and is
/// not a regular file is refused before anything is created.
pub fn write_atomic(path: &Path, write: impl FnOnce(File) -> io::Result<File>) -> io::Result<()> {
    // Through a symlink the file it names is replaced, not the link.
    let target = match fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => fs::canonicalize(path)?,
        _ => path.to_path_buf(),
    };
    let old = match fs::metadata(&target) {
        Ok(meta) if !meta.is_file() => return Err(not_regular(&meta)),
        Ok(meta) => Some(meta),
        Err(_) => None,
    };
    let (temp, file) = create_temp(&target)?;
    let result = (|| {
        if let Some(old) = old {
            file.set_permissions(old.permissions())?;
        }
        write(file)?.sync_all()?;
        fs::rename(&temp, &target)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&temp);
    }
    result
}

/// [`write_atomic`] of `bytes`.
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic(path, |mut file| {
        io::Write::write_all(&mut file, bytes)?;
        Ok(file)
    })
}

/// A new file `.NAME.tmp-PID-N` in the target's folder (the same file
/// system, so the rename is atomic), never an existing one.
fn create_temp(target: &Path) -> io::Result<(PathBuf, File)> {
    let name = target
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "expected a file name"))?;
    let dir = parent(target);
    let mut n = 0u32;
    loop {
        let mut temp_name = std::ffi::OsString::from(".");
        temp_name.push(name);
        temp_name.push(format!(".tmp-{}-{n}", std::process::id()));
        let temp = dir.join(temp_name);
        match OpenOptions::new().write(true).create_new(true).open(&temp) {
            Ok(file) => return Ok((temp, file)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists && n < 100 => n += 1,
            Err(e) => return Err(e),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("raygate-files-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_failed_write_leaves_nothing_and_keeps_the_old_target() {
        let dir = scratch("failed");
        let target = dir.join("out.txt");
        fs::write(&target, b"old").unwrap();
        let err = write_atomic(&target, |_| {
            Err(io::Error::from(io::ErrorKind::StorageFull))
        });
        assert_eq!(err.unwrap_err().kind(), io::ErrorKind::StorageFull);
        assert_eq!(fs::read(&target).unwrap(), b"old");
        assert_eq!(entries(&dir), ["out.txt"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_target_in_the_way_is_refused_and_kept() {
        // A non-empty folder cannot be written or renamed over.
        let dir = scratch("folder");
        let target = dir.join("out.txt");
        fs::create_dir(&target).unwrap();
        fs::write(target.join("keep"), b"kept").unwrap();
        let err = write_bytes_atomic(&target, b"new").unwrap_err();
        assert!(err.to_string().contains("found a folder"), "{err}");
        assert_eq!(entries(&dir), ["out.txt"]);
        assert_eq!(fs::read(target.join("keep")).unwrap(), b"kept");
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_successful_write_replaces_the_target_and_leaves_no_temporary() {
        let dir = scratch("ok");
        let target = dir.join("out.txt");
        fs::write(&target, b"old").unwrap();
        write_bytes_atomic(&target, b"new").unwrap();
        assert_eq!(fs::read(&target).unwrap(), b"new");
        assert_eq!(entries(&dir), ["out.txt"]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
