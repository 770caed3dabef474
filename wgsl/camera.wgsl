// Pinhole camera: the convention documented on accel::layout::Frame.

fn primary_ray(x: u32, y: u32, i: u32, j: u32) -> Ray {
    let n = f32(frame.samples_per_axis);
    let u = 2.0 * (f32(x) + (f32(i) + 0.5) / n) / f32(frame.width) - 1.0;
    let v = 1.0 - 2.0 * (f32(y) + (f32(j) + 0.5) / n) / f32(frame.height);
    let dir = frame.forward + frame.right * u + frame.up * v;
    return Ray(frame.eye, normalize(dir), 0.0, F32_MAX);
}
