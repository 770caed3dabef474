// Diffuse shading (crates/trace/src/shade.rs).

// Interpolated vertex normal in world space, facing the incoming ray.
fn shading_normal(hit: Hit, dir: vec3<f32>) -> vec3<f32> {
    var object = vec3<f32>(0.0);
    if SMOOTH_NORMALS {
        let n = normals_at(hit.triangle);
        let w = 1.0 - hit.u - hit.v;
        object = n.n0.xyz * w + n.n1.xyz * hit.u + n.n2.xyz * hit.v;
    }
    if dot(object, object) == 0.0 {
        let tri = triangle_at(hit.triangle);
        object = cross(tri.v1.xyz - tri.v0.xyz, tri.v2.xyz - tri.v0.xyz);
    }
    let world = normalize_or_zero(transform_normal(instance_at(hit.instance).object_from_world, object));
    return select(world, -world, dot(world, dir) > 0.0);
}

// Whether `point` on `inst` lies on its rim: within `rim_width` level
// units of the unit quad's edge in the object's XY plane (trace::rim).
fn on_rim(inst: Instance, point: vec3<f32>) -> bool {
    if !RIMS || inst.rim_width <= 0.0 {
        return false;
    }
    let p = transform_point(inst.object_from_world, point);
    let m = inst.world_from_object;
    let sx = length(vec3<f32>(m[0].x, m[1].x, m[2].x));
    let sy = length(vec3<f32>(m[0].y, m[1].y, m[2].y));
    return (0.5 - abs(p.x)) * sx < inst.rim_width || (0.5 - abs(p.y)) * sy < inst.rim_width;
}

// The albedo of the instance whose record shades the hit at `point`, its
// rim's colour on a rim (trace::shade::albedo).
fn albedo_of(hit: Hit, point: vec3<f32>) -> vec3<f32> {
    let inst = instance_at(source_instance(hit.instance, hit.triangle));
    if on_rim(inst, point) {
        return unpack4x8unorm(inst.rim_colour).xyz;
    }
    return inst.albedo;
}

// ambient + sum of light colour * max(N.L, 0).
fn irradiance(point: vec3<f32>, normal: vec3<f32>) -> vec3<f32> {
    var sum = vec3<f32>(frame.ambient);
    for (var i = 0u; i < frame.light_count; i += 1u) {
        let light = frame.lights[i];
        let to_light = normalize_or_zero(light.position - point);
        sum += light.colour * max(dot(normal, to_light), 0.0);
    }
    return sum;
}

fn surface_colour(hit: Hit, origin: vec3<f32>, dir: vec3<f32>) -> vec3<f32> {
    let point = origin + dir * hit.t;
    let normal = shading_normal(hit, dir);
    return albedo_of(hit, point) * irradiance(point, normal);
}
