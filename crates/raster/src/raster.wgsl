// The raster renderers' shader. It is compiled after the kernel's
// wgsl/layout.wgsl, intersect.wgsl, traverse.wgsl and shade.wgsl (see
// shader.rs), so a drawn fragment is shaded by the very functions the
// kernel shades a hit with: one home for the formula.

// The frame the shading functions read (layout.wgsl leaves its binding to
// each shader): written once per frame, read as storage.
@group(0) @binding(0) var<storage, read> frame: Frame;

// A view: the clip matrix and the eye it looks from (the tracer's ray
// origin, for the side a normal faces).
struct View {
    clip_from_world: mat4x4<f32>,
    eye: vec3<f32>,
    _pad: f32,
}
@group(1) @binding(0) var<storage, read> view: View;
// The view through the portal being drawn (render-texture method), or the
// finished high-range image (resolve).
@group(2) @binding(0) var inner: texture_2d<f32>;

struct Varyings {
    @builtin(position) position: vec4<f32>,
    @location(0) world: vec3<f32>,
    // The hit's (u, v): the weights of vertices 1 and 2.
    @location(1) uv: vec2<f32>,
    @location(2) @interpolate(flat) triangle: u32,
    @location(3) @interpolate(flat) instance: u32,
}

// Vertex 3t + c is corner c of triangle t of the flat triangle array; the
// draw's instance index is the instance.
@vertex
fn vs_mesh(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> Varyings {
    let triangle = vertex / 3u;
    let corner = vertex % 3u;
    // One texel per vertex, not the triangle's three.
    let p = triangle_corner(triangle, corner).xyz;
    var uv = vec2<f32>(0.0, 0.0);
    if corner == 1u {
        uv = vec2<f32>(1.0, 0.0);
    } else if corner == 2u {
        uv = vec2<f32>(0.0, 1.0);
    }
    let world = transform_point(instance_at(instance).world_from_object, p);
    var out: Varyings;
    out.position = view.clip_from_world * vec4<f32>(world, 1.0);
    out.world = world;
    out.uv = uv;
    out.triangle = triangle;
    out.instance = instance;
    return out;
}

// The fragment as the tracer's hit of the ray from the view's eye.
fn fragment_hit(v: Varyings) -> Hit {
    let t = length(v.world - view.eye);
    return Hit(t, v.uv.x, v.uv.y, v.instance, v.triangle);
}

fn fragment_dir(v: Varyings) -> vec3<f32> {
    return normalize_or_zero(v.world - view.eye);
}

fn surface(v: Varyings) -> vec4<f32> {
    let hit = fragment_hit(v);
    return vec4<f32>(surface_colour(hit, view.eye, fragment_dir(v)), 1.0);
}

@fragment
fn fs_surface(v: Varyings) -> @location(0) vec4<f32> {
    return surface(v);
}

// A portal's fragment on its rim, which is an opaque surface as the
// tracer's hop loop has it (shade.wgsl's on_rim).
fn on_portal_rim(v: Varyings) -> bool {
    return on_rim(instance_at(v.instance), v.world);
}

// The stencil method's rim: a portal's rim drawn as a surface, the rest
// left to the portal's passes.
@fragment
fn fs_rim(v: Varyings) -> @location(0) vec4<f32> {
    if !on_portal_rim(v) {
        discard;
    }
    return surface(v);
}

// A portal past the hop limit (wgsl/portal.wgsl's hop-limit branch); its
// rim is still a surface.
@fragment
fn fs_terminal(v: Varyings) -> @location(0) vec4<f32> {
    if on_portal_rim(v) {
        return surface(v);
    }
    return vec4<f32>(frame.terminal_colour, 1.0);
}

// What a hop does to the colour seen through it (portal.wgsl's tint and
// fog steps): seen = add + scale * inner.
struct Hop {
    scale: vec3<f32>,
    add: vec3<f32>,
}

fn hop(v: Varyings) -> Hop {
    let hit = fragment_hit(v);
    let link = link_at(instance_at(hit.instance).link);
    var weight = vec3<f32>(1.0);
    if link.tint > 0.0 {
        let dir = fragment_dir(v);
        let lit = irradiance(view.eye + dir * hit.t, shading_normal(hit, dir));
        weight *= mix(vec3<f32>(1.0), lit, link.tint);
    }
    var add = vec3<f32>(0.0);
    if frame.fog_per_hop > 0.0 {
        add = weight * frame.fog_colour * frame.fog_per_hop;
        weight *= 1.0 - frame.fog_per_hop;
    }
    return Hop(weight, add);
}

// Render-texture portal: the view through it, sampled at this pixel.
@fragment
fn fs_portal_texture(v: Varyings) -> @location(0) vec4<f32> {
    if on_portal_rim(v) {
        return surface(v);
    }
    let h = hop(v);
    let seen = textureLoad(inner, vec2<i32>(v.position.xy), 0).rgb;
    return vec4<f32>(h.add + h.scale * seen, 1.0);
}

// Stencil portal, closing: multiplies what the portal's view drew (blend
// dst * src), then adds the fog (blend dst + src).
@fragment
fn fs_portal_scale(v: Varyings) -> @location(0) vec4<f32> {
    return vec4<f32>(hop(v).scale, 1.0);
}

@fragment
fn fs_portal_add(v: Varyings) -> @location(0) vec4<f32> {
    return vec4<f32>(hop(v).add, 0.0);
}

// Marks a portal's pixels in the stencil, its rim's left out; no colour.
@fragment
fn fs_mark(v: Varyings) {
    if on_portal_rim(v) {
        discard;
    }
}

// The hybrid renderer's visibility buffer: which triangle of which
// instance is nearest at this pixel (gpu::bindings::VISIBILITY_FORMAT).
@fragment
fn fs_visibility(v: Varyings) -> @location(0) vec2<u32> {
    return vec2<u32>(v.instance, v.triangle);
}

// A dense mesh's box in the visibility buffer: the pixels where it is
// nearest are traced (a corner in world space per vertex).
@vertex
fn vs_box(@location(0) world: vec3<f32>) -> @builtin(position) vec4<f32> {
    return view.clip_from_world * vec4<f32>(world, 1.0);
}

@fragment
fn fs_trace_first_hit() -> @location(0) vec2<u32> {
    return vec2<u32>(TRACE_FIRST_HIT, TRACE_FIRST_HIT);
}

// A triangle over the whole target at the far depth (0: depth is reversed).
@vertex
fn vs_screen(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let xy = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u)) * 2.0 - 1.0;
    return vec4<f32>(xy, 0.0, 1.0);
}

// Inside a stencil portal before its view is drawn: what a ray that
// misses everything shows.
@fragment
fn fs_fog(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(frame.fog_colour, 1.0);
}

// The high-range image to 8 bits (the kernel's clamp and rgba8unorm store).
@fragment
fn fs_resolve(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    let c = textureLoad(inner, vec2<i32>(p.xy), 0).rgb;
    return vec4<f32>(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}
