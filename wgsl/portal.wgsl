// The bounded portal-hop loop (crates/trace/src/portal.rs).

struct Path {
    colour: vec3<f32>,
    rays: u32,
    hops: u32,
}

// M . point along normalize(M . dir), past a magnitude-relative offset.
fn continue_through(m: array<vec4<f32>, 3>, point: vec3<f32>, dir: vec3<f32>) -> Ray {
    let origin = transform_point(m, point);
    let d = normalize(transform_vector(m, dir));
    let t_min = frame.t_min_absolute + frame.t_min_relative * max_abs_component(origin);
    return Ray(origin, d, t_min, F32_MAX);
}

fn trace_path(primary: Ray) -> Path {
    var ray = primary;
    var weight = vec3<f32>(1.0);
    var added = vec3<f32>(0.0);
    var skip = NO_INSTANCE;
    var rays = 0u;
    var hops = 0u;
    loop {
        rays += 1u;
        let hit = closest_hit(ray, skip);
        if hit.instance == NO_INSTANCE {
            return Path(added + weight * frame.fog_colour, rays, hops);
        }
        let link_index = instances[hit.instance].link;
        if !PORTALS || link_index == NO_LINK {
            return Path(added + weight * surface_colour(hit, ray.origin, ray.dir), rays, hops);
        }
        if hops == frame.max_hops {
            return Path(added + weight * frame.terminal_colour, rays, hops);
        }
        let link = links[link_index];
        let point = ray.origin + ray.dir * hit.t;
        if TINT && link.tint > 0.0 {
            let lit = irradiance(point, shading_normal(hit, ray.dir));
            weight *= mix(vec3<f32>(1.0), lit, link.tint);
        }
        if FOG && frame.fog_per_hop > 0.0 {
            added += weight * frame.fog_colour * frame.fog_per_hop;
            weight *= 1.0 - frame.fog_per_hop;
        }
        ray = continue_through(link.exit_from_entry, point, ray.dir);
        // The exit portal is skipped for the whole first segment.
        skip = link.exit_instance;
        hops += 1u;
    }
    // Unreachable unless the driver broke the loop (llvmpipe's loop limiter).
    loops_cut = true;
    return Path(vec3<f32>(0.0), rays, hops);
}
