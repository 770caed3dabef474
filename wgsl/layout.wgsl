// The flattened scene (crates/accel/src/layout.rs): the same bytes the CPU
// reference tracer reads. crates/gpu/tests/layout.rs checks every struct here
// against its Rust twin with naga.

const NO_LINK: u32 = 0xffffffffu;
const NO_INSTANCE: u32 = 0xffffffffu;
// An instance id in the hybrid's visibility buffer: the pixel's first hit
// is to be traced (a dense mesh stood in for by its box).
const TRACE_FIRST_HIT: u32 = 0xfffffffeu;
const MAX_LIGHTS: u32 = 4u;
const MAX_BOUNCES: u32 = 16u;
const MAX_LIGHT_HOPS: u32 = 8u;
// In hex: its exact value. A decimal that rounds to it lies past it, which
// browsers' WGSL compilers refuse as unrepresentable.
const F32_MAX: f32 = 0x1.fffffep+127f;

// Features a scene may not need; the host turns them off so the kernel
// carries no code the scene does not use.
override PORTALS: bool = true;
override FOG: bool = true;
override TINT: bool = true;
// Off when every triangle is flat: shade with the face normal.
override SMOOTH_NORMALS: bool = true;
// Shadow rays (`% Shadows:` on with a light), mirrors (`mirror=`), diffuse
// bounces (`% Bounces:`).
override SHADOWS: bool = true;
// Shadow rays through portal chains (`% LightHops:` above 0, with portals).
override LIGHT_HOPS: bool = true;
override MIRRORS: bool = true;
// Portal rims (the gun's portals, `% PortalRim:`).
override RIMS: bool = true;
override BOUNCES: bool = true;
// Off when no triangle is in a merged tree: shade by the hit instance.
override MERGED: bool = true;

struct Node {
    min: vec3<f32>,
    first: u32,
    max: vec3<f32>,
    count: u32,
}

struct Triangle {
    v0: vec4<f32>,
    v1: vec4<f32>,
    v2: vec4<f32>,
}

struct TriangleNormals {
    n0: vec4<f32>,
    n1: vec4<f32>,
    n2: vec4<f32>,
}

// Affine transforms are three rows of a 3x4 matrix: p' = rows . (p, 1).
struct Instance {
    world_from_object: array<vec4<f32>, 3>,
    object_from_world: array<vec4<f32>, 3>,
    albedo: vec3<f32>,
    blas_root: u32,
    link: u32,
    mirror: f32,
    rim_colour: u32,
    rim_width: f32,
}

struct Link {
    exit_from_entry: array<vec4<f32>, 3>,
    exit_instance: u32,
    tint: f32,
    _pad: vec2<u32>,
}

struct Light {
    position: vec3<f32>,
    radius: f32,
    colour: vec3<f32>,
    _pad1: u32,
}

// One way a light reaches shading points (crates/accel/src/light_paths.rs).
struct LightPath {
    position: vec3<f32>,
    radius: f32,
    colour: vec3<f32>,
    hops: u32,
    entries: array<u32, MAX_LIGHT_HOPS>,
    light_from_virtual: array<vec4<f32>, 3>,
}

struct LightPaths {
    count: u32,
    _pad: array<u32, 3>,
    paths: array<LightPath>,
}

struct Frame {
    eye: vec3<f32>,
    max_hops: u32,
    forward: vec3<f32>,
    width: u32,
    right: vec3<f32>,
    height: u32,
    up: vec3<f32>,
    light_count: u32,
    fog_colour: vec3<f32>,
    fog_per_hop: f32,
    terminal_colour: vec3<f32>,
    ambient: f32,
    t_min_relative: f32,
    t_min_absolute: f32,
    samples_per_pixel: u32,
    edge_tolerance: f32,
    shadows: u32,
    light_hops: u32,
    bounces: u32,
    _pad: u32,
    lights: array<Light, MAX_LIGHTS>,
}

// Every shader that includes this file declares `frame` (the Frame the
// functions below read) its own way: the kernel (main.wgsl) as a private
// copy loaded once per invocation from texels, the raster shaders as
// storage. Never a uniform: Mesa's CPU drivers inline small uniform
// buffers into the shader and build a new variant for every new value, so
// a uniform that changes per pass recompiles each dispatch and keeps every
// variant.
// Both levels share the node array: the top level from index 0, the
// bottom levels after it (crates/gpu/src/renderer/buffers.rs rebases their
// indices). The arrays every ray reads (nodes, triangles, normals,
// instances) are textures of their own bytes (crates/gpu/src/texels.rs):
// lavapipe fetches texels with gathers, where every storage-buffer load is
// a loop over the lanes (BENCHMARKS.md 13). Read them with node_at,
// triangle_at, normals_at and instance_at.
@group(0) @binding(1) var nodes: texture_2d<u32>;
// The frame's light paths, enumerated on the host (accel::LightPaths): a
// LightPaths header texel, then the paths (light_path_at).
@group(0) @binding(2) var light_paths: texture_2d<u32>;
@group(0) @binding(3) var triangles: texture_2d<u32>;
@group(0) @binding(4) var normals: texture_2d<u32>;
@group(0) @binding(5) var instances: texture_2d<u32>;
@group(0) @binding(6) var links: texture_2d<u32>;
@group(0) @binding(7) var output: texture_storage_2d<rgba8unorm, write>;
// 0, 2: rays traced (low, high word), 1: pixels whose first primary ray
// entered a portal, 3: samples traced by the current pass.
@group(0) @binding(8) var<storage, read_write> stats: array<atomic<u32>, 4>;

// Texels per row of the node and triangle textures (gpu::bindings::TEXEL_ROW).
const TEXEL_ROW: u32 = 4096u;

// Texel i of an array bound as texels.
fn texel(array: texture_2d<u32>, i: u32) -> vec4<u32> {
    return textureLoad(array, vec2<u32>(i & (TEXEL_ROW - 1u), i / TEXEL_ROW), 0);
}

fn node_at(i: u32) -> Node {
    let lo = texel(nodes, 2u * i);
    let hi = texel(nodes, 2u * i + 1u);
    return Node(bitcast<vec3<f32>>(lo.xyz), lo.w, bitcast<vec3<f32>>(hi.xyz), hi.w);
}

// Corner c (0-2) of triangle i: its texel 3i + c.
fn triangle_corner(i: u32, c: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(texel(triangles, 3u * i + c));
}

fn triangle_at(i: u32) -> Triangle {
    return Triangle(triangle_corner(i, 0u), triangle_corner(i, 1u), triangle_corner(i, 2u));
}

// The instance whose record shades a hit on triangle i of `instance`'s
// tree (accel::layout::Triangle::owner: v0.w holds the bits of the owner
// plus one in a merged tree, zero elsewhere).
fn source_instance(instance: u32, i: u32) -> u32 {
    if !MERGED {
        return instance;
    }
    let owner = texel(triangles, 3u * i).w;
    return select(owner - 1u, instance, owner == 0u);
}

fn vec4_at(array: texture_2d<u32>, i: u32) -> vec4<f32> {
    return bitcast<vec4<f32>>(texel(array, i));
}

fn normals_at(i: u32) -> TriangleNormals {
    return TriangleNormals(vec4_at(normals, 3u * i), vec4_at(normals, 3u * i + 1u), vec4_at(normals, 3u * i + 2u));
}

// An instance is 8 texels: world_from_object, object_from_world, then
// (albedo, blas_root) and (link, mirror, pad).
fn instance_at(i: u32) -> Instance {
    let at = 8u * i;
    let world_from_object = array<vec4<f32>, 3>(vec4_at(instances, at), vec4_at(instances, at + 1u), vec4_at(instances, at + 2u));
    let object_from_world = array<vec4<f32>, 3>(vec4_at(instances, at + 3u), vec4_at(instances, at + 4u), vec4_at(instances, at + 5u));
    let a = texel(instances, at + 6u);
    let b = texel(instances, at + 7u);
    return Instance(world_from_object, object_from_world, bitcast<vec3<f32>>(a.xyz), a.w, b.x, bitcast<f32>(b.y), b.z, bitcast<f32>(b.w));
}

fn link_at(i: u32) -> Link {
    let at = 4u * i;
    let m = array<vec4<f32>, 3>(vec4_at(links, at), vec4_at(links, at + 1u), vec4_at(links, at + 2u));
    let rest = texel(links, at + 3u);
    return Link(m, rest.x, bitcast<f32>(rest.y), rest.zw);
}

fn light_path_count() -> u32 {
    return texel(light_paths, 0u).x;
}

// Path i is 7 texels after the header's one: (position, radius),
// (colour, hops), entries 0-3, entries 4-7, light_from_virtual.
fn light_path_at(i: u32) -> LightPath {
    let at = 1u + 7u * i;
    let a = texel(light_paths, at);
    let b = texel(light_paths, at + 1u);
    let e0 = texel(light_paths, at + 2u);
    let e1 = texel(light_paths, at + 3u);
    let entries = array<u32, MAX_LIGHT_HOPS>(e0.x, e0.y, e0.z, e0.w, e1.x, e1.y, e1.z, e1.w);
    let m = array<vec4<f32>, 3>(vec4_at(light_paths, at + 4u), vec4_at(light_paths, at + 5u), vec4_at(light_paths, at + 6u));
    return LightPath(bitcast<vec3<f32>>(a.xyz), bitcast<f32>(a.w), bitcast<vec3<f32>>(b.xyz), b.w, entries, m);
}

// Entry k of path i, without building the path.
fn light_path_entry(i: u32, k: u32) -> u32 {
    return texel(light_paths, 3u + 7u * i + k / 4u)[k % 4u];
}

struct Ray {
    origin: vec3<f32>,
    dir: vec3<f32>,
    t_min: f32,
    t_max: f32,
}

fn transform_point(m: array<vec4<f32>, 3>, p: vec3<f32>) -> vec3<f32> {
    let q = vec4<f32>(p, 1.0);
    return vec3<f32>(dot(m[0], q), dot(m[1], q), dot(m[2], q));
}

fn transform_vector(m: array<vec4<f32>, 3>, d: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(m[0].xyz, d), dot(m[1].xyz, d), dot(m[2].xyz, d));
}

// transpose(linear(object_from_world)) . n: object normals to world.
fn transform_normal(m: array<vec4<f32>, 3>, n: vec3<f32>) -> vec3<f32> {
    return m[0].xyz * n.x + m[1].xyz * n.y + m[2].xyz * n.z;
}

fn max_abs_component(p: vec3<f32>) -> f32 {
    let a = abs(p);
    return max(a.x, max(a.y, a.z));
}

fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let len2 = dot(v, v);
    if len2 > 0.0 {
        return v * inverseSqrt(len2);
    }
    return vec3<f32>(0.0);
}
