//! Images (and converted levels) on disk: a target checked before any
//! work, and a write that either completes or leaves nothing behind
//! ([`scene::files::write_atomic`]).

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use anyhow::Context;
use image::{ImageEncoder, RgbaImage};
use scene::files::{parent, write_atomic};

/// The formats raygate writes, for messages.
pub const FORMATS: &str = "PNG (a file name ending in .png)";

/// Refuses a target raygate cannot write, before any rendering: an
/// unsupported extension, a missing parent folder, a folder or device in
/// the way. `flag` names where the path came from (`-o`, `--screenshot`).
pub fn check_target(path: &Path, flag: &str) -> anyhow::Result<()> {
    let png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    anyhow::ensure!(png, "{flag} {}: expected {FORMATS}", path.display());
    check_writable(path, flag)
}

/// Refuses a path no file can be written to: a missing parent folder, a
/// folder, FIFO or device in the way, a read-only file. `flag` names
/// where the path came from.
pub fn check_writable(path: &Path, flag: &str) -> anyhow::Result<()> {
    let shown = path.display();
    let dir = parent(path);
    anyhow::ensure!(
        dir.is_dir(),
        "{flag} {shown}: expected an existing folder, found no folder {}",
        dir.display()
    );
    if let Ok(meta) = fs::metadata(path) {
        anyhow::ensure!(
            meta.is_file(),
            "{flag} {shown}: expected a new or a regular file, found {}",
            scene::files::describe(&meta)
        );
        // The rename would replace a read-only file that a write could not.
        anyhow::ensure!(
            !meta.permissions().readonly(),
            "{flag} {shown}: expected a writable file, found a read-only one"
        );
    }
    Ok(())
}

/// `image` at `size`: an image traced at a lower scale (`--scale`, play's
/// dynamic resolution) upscaled bilinearly, the one rule `render` and
/// `play`'s screenshots share.
pub fn at_size(image: RgbaImage, size: (u32, u32)) -> RgbaImage {
    if image.dimensions() == size {
        return image;
    }
    image::imageops::resize(
        &image,
        size.0,
        size.1,
        image::imageops::FilterType::Triangle,
    )
}

/// Writes `image` to `path` as a PNG, atomically (see the module docs).
pub fn save_png(image: &RgbaImage, path: &Path) -> anyhow::Result<()> {
    write_atomic(path, |file| encode_png(image, file))
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes `bytes` to `path` atomically, as [`save_png`] writes an image.
pub fn save_bytes(bytes: &[u8], path: &Path) -> anyhow::Result<()> {
    write_atomic(path, |mut file| {
        file.write_all(bytes)?;
        Ok(file)
    })
    .with_context(|| format!("cannot write {}", path.display()))
}

/// Encodes `image` as a PNG into `sink`, buffered, and returns the sink
/// once every byte has been accepted: the final flush's error is returned,
/// not lost when the buffer is dropped.
pub fn encode_png<W: Write>(image: &RgbaImage, sink: W) -> io::Result<W> {
    let mut out = BufWriter::new(sink);
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(
            image.as_raw(),
            image.width(),
            image.height(),
            image::ExtendedColorType::Rgba8,
        )
        .map_err(|e| match e {
            image::ImageError::IoError(e) => e,
            other => io::Error::other(other),
        })?;
    out.into_inner().map_err(io::IntoInnerError::into_error)
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;

    /// Accepts `room` bytes, then fails every write as a full disk does.
    #[derive(Debug)]
    struct FullAfter {
        room: usize,
    }

    impl Write for FullAfter {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.room == 0 {
                return Err(io::Error::from(io::ErrorKind::StorageFull));
            }
            let n = buf.len().min(self.room);
            self.room -= n;
            Ok(n)
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    fn small_image() -> RgbaImage {
        RgbaImage::from_fn(4, 4, |x, y| {
            image::Rgba([x as u8 * 60, y as u8 * 60, 0, 255])
        })
    }

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("raygate-output-{name}-{}", std::process::id()));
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

    /// The reported bug: a PNG smaller than the write buffer reaches the
    /// disk only when the buffer is flushed, and `image::save` drops that
    /// error. `encode_png` returns it.
    #[test]
    fn a_full_disk_is_reported_even_when_the_png_fits_the_buffer() {
        let image = small_image();
        let mut encoded = Vec::new();
        encode_png(&image, &mut encoded).unwrap();
        assert!(
            encoded.len() < 8 * 1024,
            "the case needs a PNG below the buffer size"
        );
        for room in [0, 1, encoded.len() / 2, encoded.len() - 1] {
            let err = encode_png(&image, FullAfter { room }).unwrap_err();
            assert_eq!(err.kind(), io::ErrorKind::StorageFull, "room {room}");
        }
        assert!(
            encode_png(
                &image,
                FullAfter {
                    room: encoded.len()
                }
            )
            .is_ok()
        );
    }

    #[test]
    fn a_successful_write_replaces_the_target_and_leaves_no_temporary() {
        let dir = scratch("ok");
        let target = dir.join("out.png");
        fs::write(&target, b"old").unwrap();
        save_png(&small_image(), &target).unwrap();
        assert_eq!(image::open(&target).unwrap().to_rgba8(), small_image());
        assert_eq!(entries(&dir), ["out.png"]);
        fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn only_png_targets_in_existing_folders_are_accepted() {
        let dir = scratch("check");
        assert!(check_target(&dir.join("a.png"), "-o").is_ok());
        assert!(check_target(&dir.join("a.PNG"), "-o").is_ok());
        for bad in ["a.jpg", "a.exr", "a", "missing/a.png"] {
            let err = check_target(&dir.join(bad), "-o").unwrap_err().to_string();
            assert!(err.starts_with("-o ") && err.contains("expected"), "{err}");
        }
        fs::create_dir(dir.join("d.png")).unwrap();
        assert!(check_target(&dir.join("d.png"), "-o").is_err());
        let locked = dir.join("locked.png");
        fs::write(&locked, b"old").unwrap();
        let mut read_only = fs::metadata(&locked).unwrap().permissions();
        read_only.set_readonly(true);
        fs::set_permissions(&locked, read_only).unwrap();
        assert!(check_target(&locked, "-o").is_err());
        assert_eq!(entries(&dir), ["d.png", "locked.png"]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
