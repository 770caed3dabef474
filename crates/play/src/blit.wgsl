// The window's blit (src/play/blit.rs): a fullscreen triangle whose fragments
// read the kernel's storage texture. At the same size each fragment loads the
// texel under it, exactly; when the kernel traced fewer pixels (play's
// --scale or dynamic resolution) it filters bilinearly between the four
// texels around the fragment's centre mapped into the texture (the rule
// `render --scale` upscales with). SRGB_TARGET decodes to linear first when
// the surface format re-encodes to sRGB on store, so the displayed bytes
// equal the PNG's.
override SRGB_TARGET: bool = false;

@group(0) @binding(0) var src: texture_2d<f32>;
// Texture size over target size, per axis, in one texel: not a uniform,
// which Mesa's CPU drivers inline, compiling a shader variant per value.
@group(0) @binding(1) var ratio_texel: texture_2d<f32>;

@vertex
fn vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

fn texel(p: vec2<i32>, last: vec2<i32>) -> vec3<f32> {
    return textureLoad(src, clamp(p, vec2<i32>(0), last), 0).rgb;
}

fn upscaled(pos: vec2<f32>, ratio: vec2<f32>) -> vec3<f32> {
    let last = vec2<i32>(textureDimensions(src)) - vec2<i32>(1);
    // Fragment centres at x + 0.5 map to texel-centre coordinates.
    let p = pos * ratio - 0.5;
    let base = floor(p);
    let f = p - base;
    let i = vec2<i32>(base);
    let top = mix(texel(i, last), texel(i + vec2<i32>(1, 0), last), f.x);
    let bottom = mix(texel(i + vec2<i32>(0, 1), last), texel(i + vec2<i32>(1, 1), last), f.x);
    return mix(top, bottom, f.y);
}

@fragment
fn fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    let ratio = textureLoad(ratio_texel, vec2<i32>(0), 0).xy;
    var c: vec3<f32>;
    if all(ratio == vec2<f32>(1.0)) {
        c = textureLoad(src, vec2<i32>(pos.xy), 0).rgb;
    } else {
        c = upscaled(pos.xy, ratio);
    }
    if SRGB_TARGET {
        return vec4<f32>(srgb_to_linear(c), 1.0);
    }
    return vec4<f32>(c, 1.0);
}
