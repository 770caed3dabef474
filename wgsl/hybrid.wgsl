// The hybrid renderer's first hits: the camera view rasterised into a
// visibility buffer (crates/raster/src/hybrid.rs) holds, per pixel, the
// instance and triangle of the nearest surface at the pixel's centre, or
// NO_INSTANCE where nothing was drawn. The kernel intersects the primary
// ray with that one triangle as closest_hit does, in the instance's object
// space with the same arithmetic, so the hit's t, u and v are the traced
// ones and the hop loop continues from it unchanged.

// On for the hybrid renderer: sample 0 (the pixel centre at one sample per
// pixel, the only count the hybrid takes) starts from the visibility buffer.
override HYBRID: bool = false;

// (instance, triangle) per pixel; a 1x1 placeholder unless HYBRID.
@group(0) @binding(11) var visibility: texture_2d<u32>;

// How near (in barycentric terms) a triangle's edge a rasterised hit may
// lie and still be taken. Nearer, another triangle may meet the ray at the
// same distance (a corner where two walls meet, a mesh's shared edge), and
// which one the tracer takes depends on its traversal order, not on depth:
// such pixels are traced. Float error there is a part in 10^6 of the
// distance, far inside the band; the band is a small share of any
// triangle's pixels.
const SHARED_EDGE_BAND: f32 = 1e-3;

fn ids_at(x: u32, y: u32) -> vec2<u32> {
    return textureLoad(visibility, vec2<u32>(x, y), 0).xy;
}

// `best`, or the hit of `ray` on triangle ids.y of instance ids.x where that
// is strictly nearer: closest_hit's test, in the instance's object space
// with the same arithmetic, so t, u and v are the traced ones.
fn nearer(best: Hit, ids: vec2<u32>, ray: Ray) -> Hit {
    if ids.x == NO_INSTANCE {
        return best;
    }
    let m = instance_at(ids.x).object_from_world;
    let origin = transform_point(m, ray.origin);
    let dir = transform_vector(m, ray.dir);
    let h = moller_trumbore(triangle_at(ids.y), origin, dir, ray.t_min, best.t, frame.edge_tolerance);
    if h.hit {
        return Hit(h.t, h.u, h.v, ids.x, ids.y);
    }
    return best;
}

// The primary ray's closest hit at pixel (x, y), from the visibility buffer.
// Rasterisation's coverage rule and the tracer's edge-tolerant test can
// split a silhouette's pixels differently, so the triangles the four
// neighbours rasterised are tried too (an interior pixel's neighbours are
// its own triangle: no extra test). The pixel is traced where it is in
// doubt: a neighbour's triangle takes the ray nearer (the tracer may take
// it, or may never test it: its boxes decide), none takes it although one
// was drawn, or the nearest takes it by an edge. So the image never
// depends on which triangle rasterisation picked. A pixel in doubt is
// left to the hop loop's own trace (unknown): one copy of the traversal.
// So is one where a dense mesh's box was nearest (TRACE_FIRST_HIT), and
// one beside it.
fn visible_hit(x: u32, y: u32, ray: Ray) -> FirstHit {
    let own = ids_at(x, y);
    if own.x == TRACE_FIRST_HIT {
        return FirstHit(no_hit(ray.t_max), false);
    }
    let hit = nearer(no_hit(ray.t_max), own, ray);
    var doubt = false;
    var drawn = own.x != NO_INSTANCE;
    let around = array<vec2<i32>, 4>(vec2<i32>(-1, 0), vec2<i32>(1, 0), vec2<i32>(0, -1), vec2<i32>(0, 1));
    for (var i = 0u; i < 4u; i += 1u) {
        let p = vec2<i32>(i32(x), i32(y)) + around[i];
        if p.x < 0 || p.y < 0 || u32(p.x) >= frame.width || u32(p.y) >= frame.height {
            continue;
        }
        let ids = ids_at(u32(p.x), u32(p.y));
        if ids.x == TRACE_FIRST_HIT {
            doubt = true;
        } else if any(ids != own) {
            doubt = doubt || nearer(hit, ids, ray).t < hit.t;
            drawn = drawn || ids.x != NO_INSTANCE;
        }
    }
    let missed = hit.instance == NO_INSTANCE;
    let by_edge = min(min(hit.u, hit.v), 1.0 - hit.u - hit.v) <= SHARED_EDGE_BAND;
    let traced = doubt || (missed && drawn) || (!missed && by_edge);
    return FirstHit(hit, !traced);
}
