//! Image comparison with a stated tolerance, shared by golden, parity and
//! stability tests.

use image::RgbaImage;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageDiff {
    pub pixels: u64,
    /// Pixels where some channel differs by more than the threshold.
    pub differing: u64,
    /// Largest channel difference anywhere, 0..=255.
    pub max_delta: u8,
}

impl ImageDiff {
    pub fn differing_fraction(&self) -> f64 {
        self.differing as f64 / self.pixels.max(1) as f64
    }

    /// The parity rule: at most `fraction` of pixels differ by more than
    /// the threshold the diff was taken with.
    pub fn within(&self, fraction: f64) -> bool {
        self.differing_fraction() <= fraction
    }
}

/// Compares two images of the same size channel by channel (RGB).
/// Images of different sizes differ everywhere.
pub fn diff(a: &RgbaImage, b: &RgbaImage, threshold: u8) -> ImageDiff {
    let pixels = a.width() as u64 * a.height() as u64;
    if a.dimensions() != b.dimensions() {
        return ImageDiff {
            pixels,
            differing: pixels,
            max_delta: 255,
        };
    }
    let mut differing = 0;
    let mut max_delta = 0;
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        let d = (0..3).map(|c| pa[c].abs_diff(pb[c])).max().unwrap_or(0);
        max_delta = max_delta.max(d);
        differing += (d > threshold) as u64;
    }
    ImageDiff {
        pixels,
        differing,
        max_delta,
    }
}

/// The project's image tolerance: at most 0.1% of pixels may differ by
/// more than 2/255.
pub const PARITY_THRESHOLD: u8 = 2;
pub const PARITY_FRACTION: f64 = 0.001;

pub fn matches(a: &RgbaImage, b: &RgbaImage) -> bool {
    diff(a, b, PARITY_THRESHOLD).within(PARITY_FRACTION)
}
