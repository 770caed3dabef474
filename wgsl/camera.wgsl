// Pinhole camera and the sample set: the convention documented on
// accel::layout::Frame (crates/trace/src/camera.rs is the twin).

// Where sample k of n lies inside its pixel: a Hammersley set shifted by
// half a cell, each coordinate in [0, 1).
fn sample_offset(k: u32, n: u32) -> vec2<f32> {
    let count = f32(n);
    let sx = (f32(k) + 0.5) / count;
    let radical_inverse = f32(reverseBits(k) >> 8u) * (1.0 / 16777216.0);
    var sy = radical_inverse + 0.5 / count;
    if sy >= 1.0 {
        sy -= 1.0;
    }
    return vec2<f32>(sx, sy);
}

fn primary_ray(x: u32, y: u32, k: u32) -> Ray {
    let s = sample_offset(k, frame.samples_per_pixel);
    let u = 2.0 * (f32(x) + s.x) / f32(frame.width) - 1.0;
    let v = 1.0 - 2.0 * (f32(y) + s.y) / f32(frame.height);
    let dir = frame.forward + frame.right * u + frame.up * v;
    return Ray(frame.eye, normalize(dir), 0.0, F32_MAX);
}
