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

// The albedo of the instance whose record shades `hit` (trace::shade::albedo).
fn albedo_of(hit: Hit) -> vec3<f32> {
    return instance_at(source_instance(hit.instance, hit.triangle)).albedo;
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
    return albedo_of(hit) * irradiance(point, normal);
}
