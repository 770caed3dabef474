// Where a ray continues through a portal (crates/trace/src/portal.rs's
// continue_through): both the hop loop (portal.wgsl) and the shadow rays
// that follow light through portals (light.wgsl) continue rays this way.

// M . point along normalize(M . dir), past a magnitude-relative offset.
fn continue_through(m: array<vec4<f32>, 3>, point: vec3<f32>, dir: vec3<f32>) -> Ray {
    let origin = transform_point(m, point);
    let d = normalize(transform_vector(m, dir));
    let t_min = frame.t_min_absolute + frame.t_min_relative * max_abs_component(origin);
    return Ray(origin, d, t_min, F32_MAX);
}
