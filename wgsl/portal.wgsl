// The bounded portal-hop loop and the shading along it
// (crates/trace/src/portal.rs, crates/trace/src/path.rs).

struct Path {
    colour: vec3<f32>,
    rays: u32,
    hops: u32,
}

// The ray that continues after mirror `hit`: reflected about the shading
// normal, past the same offset as a continued portal ray.
fn reflect_at(ray: Ray, hit: Hit) -> Ray {
    let point = ray.origin + ray.dir * hit.t;
    let n = shading_normal(hit, ray.dir);
    let dir = normalize(ray.dir - n * (2.0 * dot(ray.dir, n)));
    return Ray(point, dir, leave_offset(point), F32_MAX);
}

fn terminal(added: vec3<f32>, weight: vec3<f32>, rays: u32, hops: u32) -> Path {
    return Path(added + weight * frame.terminal_colour, rays, hops);
}

// The primary ray's closest hit where the caller knows it (the hybrid
// renderer's rasterised hit); otherwise the hop loop traces it. The CPU
// twin is trace_sample_from's `first` (its 2x2 packets trace first hits
// ahead of the loop).
struct FirstHit {
    hit: Hit,
    known: bool,
}

// One sample's path, its primary ray's closest hit perhaps known: portal
// and mirror hops share `max_hops`; diffuse bounces have their own budget
// and start a fresh segment (no skip). The loop keeps its one call of
// closest_hit (every inlined copy of the traversal costs on CPU adapters,
// which run both sides of a branch), skipped on the first step where the
// hit is known; `rays` counts the traced rays only.
fn trace_path_from(primary: Ray, first: FirstHit, sample: SampleId) -> Path {
    var ray = primary;
    var hit = first.hit;
    var known = first.known;
    var weight = vec3<f32>(1.0);
    var added = vec3<f32>(0.0);
    var skip = NO_INSTANCE;
    var rays = 0u;
    var hops = 0u;
    var bounces_left = select(0u, min(frame.bounces, MAX_BOUNCES), BOUNCES);
    var bounce = 0u;
    loop {
        if !known {
            rays += 1u;
            hit = closest_hit(ray, skip);
        }
        known = false;
        if hit.instance == NO_INSTANCE {
            return Path(added + weight * frame.fog_colour, rays, hops);
        }
        let link_index = instance_at(hit.instance).link;
        if MIRRORS && link_index == NO_LINK {
            let r = instance_at(hit.instance).mirror;
            if r > 0.0 {
                if hops == frame.max_hops {
                    return terminal(added, weight, rays, hops);
                }
                let next = reflect_at(ray, hit);
                // 1 - r of its own shading, r of what the reflection sees.
                if r < 1.0 {
                    added += weight * surface_lit(hit, ray, sample) * (1.0 - r);
                }
                weight *= r;
                ray = next;
                skip = hit.instance;
                hops += 1u;
                continue;
            }
        }
        // A portal's rim is an opaque surface like any other.
        let on_portal_rim = PORTALS && link_index != NO_LINK
            && on_rim(instance_at(hit.instance), ray.origin + ray.dir * hit.t);
        if !PORTALS || link_index == NO_LINK || on_portal_rim {
            if !BOUNCES || bounces_left == 0u {
                return Path(added + weight * surface_lit(hit, ray, sample), rays, hops);
            }
            let point = ray.origin + ray.dir * hit.t;
            let normal = shading_normal(hit, ray.dir);
            let albedo = albedo_of(hit, point);
            added += weight * albedo * lit(point, normal, sample);
            weight *= albedo;
            if max(weight.x, max(weight.y, weight.z)) <= 0.0 {
                return Path(added, rays, hops);
            }
            let dir = cosine_direction(normal, bounce_square(sample, bounce));
            ray = Ray(point + normal * leave_offset(point), dir, 0.0, F32_MAX);
            skip = NO_INSTANCE;
            bounce += 1u;
            bounces_left -= 1u;
            continue;
        }
        if hops == frame.max_hops {
            return terminal(added, weight, rays, hops);
        }
        let link = link_at(link_index);
        let point = ray.origin + ray.dir * hit.t;
        if TINT && link.tint > 0.0 {
            let light = lit(point, shading_normal(hit, ray.dir), sample);
            weight *= mix(vec3<f32>(1.0), light, link.tint);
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
