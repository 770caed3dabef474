//! The largest work one frame may ask for, checked before anything is
//! allocated. One home for the image-size, host-memory and hop bounds that
//! every tracer and every front end (the CLI, the window) respects, beside
//! the sample bound of `accel::layout`. The GPU path additionally checks
//! its device's own limits, its accumulation buffer included
//! (`gpu::GpuError`).

use accel::layout::MAX_SAMPLES_PER_PIXEL;

use crate::camera::RenderSettings;

/// The longest side of an output or traced image, pixels. Common GPUs'
/// `max_texture_dimension_2d`, so an image the CPU accepts the GPU usually
/// accepts too.
pub const MAX_SIDE: u32 = 16384;

/// The bytes of host memory all of a frame's image buffers may take
/// together (see [`image_bytes`]).
pub const MAX_IMAGE_BYTES: u64 = 1 << 30;

/// The most portal hops a ray may make. A ray between two facing portals
/// never leaves on its own, so this bounds its cost; the CPU tracer clamps
/// to it whatever the frame says, and the front ends refuse more.
pub const MAX_HOPS: u32 = 1024;

/// One RGBA8 pixel.
const RGBA8_BYTES: u64 = 4;

/// Host copies of the traced image alive at once: the CPU tracer holds its
/// rows and the assembled image, the GPU path the mapped readback buffer
/// and the image copied out of it.
const TRACED_COPIES: u64 = 2;

/// What an image side must be, as an error message's "expected ...".
pub fn side_rule() -> String {
    format!("a whole number of pixels from 1 to {MAX_SIDE}")
}

/// What a hop limit must be, as an error message's "expected ...".
pub fn hops_rule() -> String {
    format!("a whole number of portal hops from 0 to {MAX_HOPS}")
}

/// What a sample count must be, as an error message's "expected ...".
pub fn samples_rule() -> String {
    format!("a whole number of samples per pixel from 1 to {MAX_SAMPLES_PER_PIXEL}")
}

pub fn side_ok(n: u32) -> bool {
    (1..=MAX_SIDE).contains(&n)
}

pub fn hops_ok(n: u32) -> bool {
    n <= MAX_HOPS
}

pub fn samples_ok(n: u32) -> bool {
    (1..=MAX_SAMPLES_PER_PIXEL).contains(&n)
}

/// The hop limit a tracer actually applies: the frame's, at most
/// [`MAX_HOPS`], so no frame can make a path loop without end.
pub fn bounded_hops(max_hops: u32) -> u32 {
    max_hops.min(MAX_HOPS)
}

/// The bytes of host image memory a frame traced at `traced` and delivered
/// at `output` needs: the tracer's copies of the traced image, plus the
/// resized output when the two differ.
pub fn image_bytes(output: (u32, u32), traced: (u32, u32)) -> u64 {
    let pixels = |(w, h): (u32, u32)| w as u64 * h as u64;
    let resized = if output == traced { 0 } else { pixels(output) };
    (TRACED_COPIES * pixels(traced) + resized) * RGBA8_BYTES
}

/// Why a frame was refused.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LimitError {
    /// A side of the `what` ("output" or "traced") image is 0 or too long.
    Side {
        what: &'static str,
        width: u32,
        height: u32,
    },
    /// The image buffers would take more than [`MAX_IMAGE_BYTES`].
    Memory {
        output: (u32, u32),
        traced: (u32, u32),
        bytes: u64,
    },
    Hops(u32),
    Samples(u32),
}

impl std::fmt::Display for LimitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        const MIB: u64 = 1 << 20;
        match self {
            LimitError::Side {
                what,
                width,
                height,
            } => write!(
                f,
                "{what} image {width}x{height}: expected each side to be {}",
                side_rule()
            ),
            LimitError::Memory {
                output,
                traced,
                bytes,
            } => {
                let size = |(w, h): (u32, u32)| format!("{w}x{h}");
                let traced = if traced == output {
                    String::new()
                } else {
                    format!(" traced at {}", size(*traced))
                };
                write!(
                    f,
                    "a {} image{traced} needs {} MiB of image buffers: expected at most {} MiB; \
                     ask for fewer pixels",
                    size(*output),
                    bytes.div_ceil(MIB),
                    MAX_IMAGE_BYTES / MIB
                )
            }
            LimitError::Hops(n) => write!(f, "max hops {n}: expected {}", hops_rule()),
            LimitError::Samples(n) => write!(f, "samples {n}: expected {}", samples_rule()),
        }
    }
}

impl std::error::Error for LimitError {}

/// Whether `settings` (the traced image) delivered at `output` is within
/// every bound. Call it before allocating the frame's buffers.
pub fn check(settings: &RenderSettings, output: (u32, u32)) -> Result<(), LimitError> {
    let traced = (settings.width, settings.height);
    for (what, (width, height)) in [("output", output), ("traced", traced)] {
        if !side_ok(width) || !side_ok(height) {
            return Err(LimitError::Side {
                what,
                width,
                height,
            });
        }
    }
    let bytes = image_bytes(output, traced);
    if bytes > MAX_IMAGE_BYTES {
        return Err(LimitError::Memory {
            output,
            traced,
            bytes,
        });
    }
    if !hops_ok(settings.max_hops) {
        return Err(LimitError::Hops(settings.max_hops));
    }
    if !samples_ok(settings.samples_per_pixel) {
        return Err(LimitError::Samples(settings.samples_per_pixel));
    }
    Ok(())
}

/// The size traced for an `output` image at `scale`; a side may round to
/// 0, which [`check`] refuses.
pub fn traced_size(output: (u32, u32), scale: f32) -> (u32, u32) {
    let side = |n: u32| (n as f64 * scale as f64).round() as u32;
    (side(output.0), side(output.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(width: u32, height: u32) -> RenderSettings {
        RenderSettings {
            width,
            height,
            ..RenderSettings::default()
        }
    }

    #[test]
    fn sides_outside_one_to_max_are_refused() {
        for (w, h) in [
            (0, 1),
            (1, 0),
            (MAX_SIDE + 1, 1),
            (u32::MAX, 1),
            (100_000, 100_000),
        ] {
            let err = check(&settings(w, h), (w, h)).unwrap_err();
            assert!(matches!(err, LimitError::Side { .. }), "{w}x{h}: {err}");
        }
        assert_eq!(check(&settings(MAX_SIDE, 1), (MAX_SIDE, 1)), Ok(()));
    }

    #[test]
    fn a_traced_size_of_zero_is_refused_even_when_the_output_is_fine() {
        let err = check(&settings(0, 0), (1280, 720)).unwrap_err();
        assert!(
            matches!(err, LimitError::Side { what: "traced", .. }),
            "{err}"
        );
    }

    #[test]
    fn the_memory_budget_counts_the_traced_copies_and_the_resized_output() {
        assert_eq!(image_bytes((10, 10), (10, 10)), 2 * 100 * 4);
        assert_eq!(image_bytes((10, 10), (5, 5)), (2 * 25 + 100) * 4);
        let err = check(&settings(MAX_SIDE, MAX_SIDE), (MAX_SIDE, MAX_SIDE)).unwrap_err();
        assert!(matches!(err, LimitError::Memory { .. }), "{err}");
        assert!(err.to_string().contains("MiB"), "{err}");
    }

    #[test]
    fn hops_and_samples_have_bounds() {
        let s = RenderSettings {
            max_hops: MAX_HOPS + 1,
            ..settings(8, 8)
        };
        assert_eq!(check(&s, (8, 8)), Err(LimitError::Hops(MAX_HOPS + 1)));
        let s = RenderSettings {
            samples_per_pixel: 0,
            ..settings(8, 8)
        };
        assert_eq!(check(&s, (8, 8)), Err(LimitError::Samples(0)));
        assert_eq!(bounded_hops(u32::MAX), MAX_HOPS);
        assert_eq!(bounded_hops(3), 3);
    }
}
