// Direct light with shadows and diffuse bounces (crates/trace/src/light.rs,
// crates/trace/src/sample.rs, crates/trace/src/bounce.rs): the same sample
// points, aims and hashes as the CPU, so the kernel draws the CPU's numbers.

// Which sample of which pixel a path belongs to (trace::light::SampleId).
struct SampleId {
    pixel: vec2<u32>,
    index: u32,
    count: u32,
}

// How far off a surface at `point` a ray leaving it starts.
fn leave_offset(point: vec3<f32>) -> f32 {
    return frame.t_min_absolute + frame.t_min_relative * max_abs_component(point);
}

// glam's `any_orthonormal_pair` (Duff et al.): its signum is -1 for -0.0,
// so the sign is read from the sign bit, not WGSL's sign().
fn orthonormal_pair(w: vec3<f32>) -> array<vec3<f32>, 2> {
    let sign = select(1.0, -1.0, (bitcast<u32>(w.z) >> 31u) == 1u);
    let a = -1.0 / (sign + w.z);
    let b = w.x * w.y * a;
    return array<vec3<f32>, 2>(
        vec3<f32>(1.0 + sign * w.x * w.x * a, sign * b, -sign * w.x),
        vec3<f32>(b, sign + w.y * w.y * a, -w.y),
    );
}

// Shirley-Chiu's map of the unit square onto the unit disk.
fn concentric_disk(s: vec2<f32>) -> vec2<f32> {
    let x = 2.0 * s.x - 1.0;
    let y = 2.0 * s.y - 1.0;
    if x == 0.0 && y == 0.0 {
        return vec2<f32>(0.0);
    }
    let quarter = 0.785398163397448309615660845819875721;
    var r = y;
    var phi = 2.0 * quarter - quarter * (x / y);
    if abs(x) > abs(y) {
        r = x;
        phi = quarter * (y / x);
    }
    return vec2<f32>(r * cos(phi), r * sin(phi));
}

// The point of a light a shadow ray from `point` aims at: its centre, or
// for an area light the square's point on the disk facing `point`.
fn aim(position: vec3<f32>, radius: f32, point: vec3<f32>, square: vec2<f32>) -> vec3<f32> {
    if radius <= 0.0 {
        return position;
    }
    let pair = orthonormal_pair(normalize_or_zero(position - point));
    let d = concentric_disk(square);
    return position + (pair[0] * d.x + pair[1] * d.y) * radius;
}

// Whether a shadow ray may hit `instance` at all: the box test the
// traversal makes before it walks that instance's bottom level, so a ray
// that fails it can never hit the instance.
fn may_hit_instance(ray: Ray, instance: u32) -> bool {
    let m = instance_at(instance).object_from_world;
    let origin = transform_point(m, ray.origin);
    let inv_dir = safe_inverse(transform_vector(m, ray.dir));
    let root = node_at(instance_at(instance).blas_root);
    return ray_box(root, origin, inv_dir, ray.t_min, ray.t_max) >= 0.0;
}

// Whether a shadow ray from `origin` towards `aim_point` on light path
// `index` gets through: straight to the light (no hops), or entering
// exactly the path's portals in order and then reaching the real light
// unblocked (the CPU's `reaches` with its `Chain` visitor: the hop loop's
// rules). One closest-hit call serves every segment: the driver inlines
// each call site, and each copy of the traversal costs compile time.
fn reaches(index: u32, origin: vec3<f32>, aim_point: vec3<f32>) -> bool {
    let offset = aim_point - origin;
    let distance = length(offset);
    if distance != distance || distance <= 0.0 {
        return false;
    }
    let hops = light_path_at(index).hops;
    var ray = Ray(origin, offset / distance, 0.0, distance);
    if hops > 0u {
        // Most points cannot see the chain's first portal.
        ray.t_max = F32_MAX;
        if !LIGHT_HOPS || !may_hit_instance(ray, light_path_entry(index, 0)) {
            return false;
        }
    }
    var skip = NO_INSTANCE;
    var crossed = 0u;
    loop {
        let hit = closest_hit(ray, skip);
        if crossed == hops {
            return hit.instance == NO_INSTANCE;
        }
        // A miss (NO_INSTANCE) is never the expected portal either.
        if hit.instance != light_path_entry(index, crossed) {
            return false;
        }
        // A portal's rim blocks the light like any surface.
        let entered = instance_at(hit.instance);
        let point = ray.origin + ray.dir * hit.t;
        if on_rim(entered, point) {
            return false;
        }
        let link = link_at(entered.link);
        ray = continue_through(link.exit_from_entry, point, ray.dir);
        skip = link.exit_instance;
        crossed += 1u;
        if crossed == hops {
            // The last segment ends at the light.
            let light = transform_point(light_path_at(index).light_from_virtual, aim_point);
            let along = dot(light - ray.origin, ray.dir);
            if along <= ray.t_min {
                return false;
            }
            ray.t_max = along;
        }
    }
    // Unreachable unless the driver broke the loop (llvmpipe's loop limiter).
    loops_cut = true;
    return false;
}

// Light arriving at `point` (normal facing the viewer): with shadows,
// ambient plus every light path that reaches it, in the host's order
// (the CPU sums them in the same order); without, `irradiance`.
fn lit(point: vec3<f32>, normal: vec3<f32>, sample: SampleId) -> vec3<f32> {
    if !SHADOWS || frame.shadows == 0u {
        return irradiance(point, normal);
    }
    var sum = vec3<f32>(frame.ambient);
    let square = sample_offset(sample.index, max(sample.count, 1u));
    // Off the surface along its normal (see the CPU's `lit`).
    let origin = point + normal * leave_offset(point);
    for (var i = 0u; i < light_path_count(); i += 1u) {
        let path = light_path_at(i);
        let aim_point = aim(path.position, path.radius, point, square);
        let cos_theta = dot(normal, normalize_or_zero(aim_point - point));
        if cos_theta > 0.0 && reaches(i, origin, aim_point) {
            sum += path.colour * cos_theta;
        }
    }
    return sum;
}

fn surface_lit(hit: Hit, ray: Ray, sample: SampleId) -> vec3<f32> {
    let point = ray.origin + ray.dir * hit.t;
    let normal = shading_normal(hit, ray.dir);
    return albedo_of(hit, point) * lit(point, normal, sample);
}

// PCG's output hash of one word.
fn pcg_hash(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// Two numbers in [0, 1) for bounce `bounce` of `sample`.
fn bounce_square(sample: SampleId, bounce: u32) -> vec2<f32> {
    let h = pcg_hash(sample.pixel.x ^ pcg_hash(sample.pixel.y ^ pcg_hash(sample.index ^ pcg_hash(bounce))));
    let h2 = pcg_hash(h);
    return vec2<f32>(f32(h >> 8u), f32(h2 >> 8u)) * (1.0 / 16777216.0);
}

// A direction about `normal` with density cos / pi (Malley's method).
fn cosine_direction(normal: vec3<f32>, square: vec2<f32>) -> vec3<f32> {
    let d = concentric_disk(square);
    let dz = sqrt(max(1.0 - d.x * d.x - d.y * d.y, 0.0));
    let pair = orthonormal_pair(normal);
    return normalize(pair[0] * d.x + pair[1] * d.y + normal * dz);
}
