//! Which sample of which pixel a path belongs to, and the points of the
//! unit square it draws: what the light's area sampling and the diffuse
//! bounces share (`wgsl/light.wgsl`'s `SampleId`).

use crate::camera::sample_offset;

/// Which sample of which pixel a path belongs to: area lights are
/// stratified over the pixel's samples, bounces draw from it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SampleId {
    pub pixel: [u32; 2],
    pub index: u32,
    pub count: u32,
}

impl SampleId {
    /// The only sample of pixel (0, 0): a path traced on its own.
    pub const SINGLE: SampleId = SampleId {
        pixel: [0, 0],
        index: 0,
        count: 1,
    };

    /// The sample's point of the unit square for area lights: the same
    /// stratified set as the pixel offsets ([`sample_offset`]).
    pub fn light_square(&self) -> (f32, f32) {
        sample_offset(self.index, self.count.max(1))
    }
}

/// Shirley–Chiu's map of the unit square onto the unit disk.
pub fn concentric_disk((u, v): (f32, f32)) -> (f32, f32) {
    let (x, y) = (2.0 * u - 1.0, 2.0 * v - 1.0);
    if x == 0.0 && y == 0.0 {
        return (0.0, 0.0);
    }
    let quarter = std::f32::consts::FRAC_PI_4;
    let (r, phi) = if x.abs() > y.abs() {
        (x, quarter * (y / x))
    } else {
        (y, 2.0 * quarter - quarter * (x / y))
    };
    (r * phi.cos(), r * phi.sin())
}
