//! Whether a transform survives `f32`, the precision everything after
//! loading (the flat arrays, the kernel, travel) works in: instances and
//! links are both held to it, so it sits below both.

use glam::DAffine3;

use crate::limits::{MAX_COORD, travel_scale_ok};

/// Whether a link's mapping `m` can carry rays and bodies in `f32`: `m`
/// and its inverse survive rounding ([`f32_safe`]) and neither scales any
/// axis by more than [`MAX_TRAVEL_SCALE`](crate::limits::MAX_TRAVEL_SCALE) (a body crossing it stays within
/// [`travel_scale_ok`]).
pub fn link_travels(m: DAffine3) -> bool {
    let inverse = m.inverse();
    let scales_ok = |x: &DAffine3| {
        let l = x.matrix3;
        [l.x_axis, l.y_axis, l.z_axis]
            .iter()
            .all(|axis| travel_scale_ok(axis.length()))
    };
    f32_safe(m) && f32_safe(inverse) && scales_ok(&m) && scales_ok(&inverse)
}

/// Whether every entry of `x` is finite and within ±[`MAX_COORD`].
pub fn f32_safe(x: DAffine3) -> bool {
    x.to_cols_array()
        .iter()
        .all(|v| v.is_finite() && v.abs() <= MAX_COORD)
}
