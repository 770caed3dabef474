// Entry point: one invocation per pixel of the pass's rows, tracing the
// pass's range of that pixel's samples.
//
// The host splits a frame into short passes (crates/gpu/src/renderer/
// passes.rs): a band of rows and a range of sample indices each. A pixel's
// running sum is kept in `accum` between its passes, so the samples are
// summed in order k = 0, 1, ... exactly as the CPU tracer sums them; the
// pass that takes its last sample divides and stores the colour (a pass
// with `store_mean` set stores the mean so far as well: the window's
// progressive frames take one sample each and show every step). Each pass
// also counts the samples it traced, so a driver that cuts the loops short
// is caught by the host instead of leaving dark pixels.

// What one dispatch covers: rows [row_begin, row_end), samples
// [sample_begin, sample_end) of every pixel in them; store_mean != 0 stores
// the mean of samples [0, sample_end) even before the last. A pixel whose
// sample `portal_sample` passed a portal counts as a portal pixel: the
// frame's first sample, so that a frame that is one sample of a refining
// view (the window's) counts its own pixels, and one split into passes
// counts each pixel once.
struct PassRange {
    row_begin: u32,
    row_end: u32,
    sample_begin: u32,
    sample_end: u32,
    store_mean: u32,
    portal_sample: u32,
}

// The frame as texels (crates/gpu/src/texels.rs), copied once per
// invocation into `frame`, which every function reads: one gather per
// texel instead of a lane-by-lane storage load at each use.
@group(0) @binding(0) var frame_texels: texture_2d<u32>;
var<private> frame: Frame;

// Texels 0-7 are the fields up to the lights, then two per light.
fn load_frame() -> Frame {
    let t = array<vec4<u32>, 8>(
        texel(frame_texels, 0u), texel(frame_texels, 1u), texel(frame_texels, 2u), texel(frame_texels, 3u),
        texel(frame_texels, 4u), texel(frame_texels, 5u), texel(frame_texels, 6u), texel(frame_texels, 7u),
    );
    var lights: array<Light, MAX_LIGHTS>;
    for (var i = 0u; i < MAX_LIGHTS; i += 1u) {
        let a = texel(frame_texels, 8u + 2u * i);
        let b = texel(frame_texels, 9u + 2u * i);
        lights[i] = Light(bitcast<vec3<f32>>(a.xyz), bitcast<f32>(a.w), bitcast<vec3<f32>>(b.xyz), b.w);
    }
    let f = bitcast<vec4<f32>>(t[6]);
    return Frame(
        bitcast<vec3<f32>>(t[0].xyz), t[0].w,
        bitcast<vec3<f32>>(t[1].xyz), t[1].w,
        bitcast<vec3<f32>>(t[2].xyz), t[2].w,
        bitcast<vec3<f32>>(t[3].xyz), t[3].w,
        bitcast<vec3<f32>>(t[4].xyz), bitcast<f32>(t[4].w),
        bitcast<vec3<f32>>(t[5].xyz), bitcast<f32>(t[5].w),
        f.x, f.y, t[6].z, f.w,
        t[7].x, t[7].y, t[7].z, t[7].w,
        lights,
    );
}

@group(0) @binding(9) var<storage, read> pass_range: PassRange;
// A pixel's running sum while its samples span several passes (xyz; w unused).
@group(0) @binding(10) var<storage, read_write> accum: array<vec4<f32>>;

// The workgroup shape is the host's to choose (8x8 unless set otherwise;
// benches/workgroup.rs measures the alternatives).
override WORKGROUP_X: u32 = 8u;
override WORKGROUP_Y: u32 = 8u;

// (low, high) + add, carrying out of the low word.
fn add_wide(count: vec2<u32>, add: u32) -> vec2<u32> {
    let low = count.x + add;
    return vec2<u32>(low, count.y + select(0u, 1u, low < add));
}

// Adds `add` to the 64-bit ray counter (stats 0 low, 2 high) from many
// invocations: atomicAdd returns the old low word, so each add knows
// whether it wrapped. Each invocation adds to the global counters itself:
// no workgroup sums and no barriers, which on lavapipe split the kernel
// into coroutines and cost more than all the atomics together.
fn atomic_add_wide_stats(add: vec2<u32>) {
    let old = atomicAdd(&stats[0], add.x);
    let carry = select(0u, 1u, old + add.x < old);
    if add.y + carry != 0u {
        atomicAdd(&stats[2], add.y + carry);
    }
}

@compute @workgroup_size(WORKGROUP_X, WORKGROUP_Y)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    frame = load_frame();
    let x = id.x;
    let y = pass_range.row_begin + id.y;
    if x < frame.width && y < pass_range.row_end && y < frame.height {
        let index = y * frame.width + x;
        let n = frame.samples_per_pixel;
        var sum = vec3<f32>(0.0);
        if pass_range.sample_begin > 0u {
            sum = accum[index].xyz;
        }
        var rays = vec2<u32>(0u);
        var portal = false;
        var traced = 0u;
        for (var k = pass_range.sample_begin; k < pass_range.sample_end; k += 1u) {
            let primary = primary_ray(x, y, k);
            let sample = SampleId(vec2<u32>(x, y), k, n);
            var first = FirstHit(no_hit(primary.t_max), false);
            if HYBRID && n == 1u {
                first = visible_hit(x, y, primary);
            }
            let path = trace_path_from(primary, first, sample);
            sum += path.colour;
            rays = add_wide(rays, path.rays);
            portal = portal || (k == pass_range.portal_sample && path.hops > 0u);
            // A sample whose loops the driver cut short is not counted.
            traced += select(1u, 0u, loops_cut);
        }
        let last = pass_range.sample_end >= n;
        if !last {
            accum[index] = vec4<f32>(sum, 0.0);
        }
        if last || pass_range.store_mean != 0u {
            // The last pass's sample_end is n: the same division as ever.
            let mean = sum / f32(pass_range.sample_end);
            let colour = clamp(mean, vec3<f32>(0.0), vec3<f32>(1.0));
            textureStore(output, vec2<i32>(i32(x), i32(y)), vec4<f32>(colour, 1.0));
        }
        atomic_add_wide_stats(rays);
        if portal {
            atomicAdd(&stats[1], 1u);
        }
        atomicAdd(&stats[3], traced);
    }
}
