// The tree's nodes and the triangles from textures of their bytes, one
// 16-byte texel a quad, rows of TEXTURE_WIDTH texels (`gpu::texels`' layout,
// as the shipped kernel binds its arrays; the composer declares the width).

@group(0) @binding(1) var node_texels: texture_2d<u32>;
@group(0) @binding(2) var triangle_texels: texture_2d<u32>;

fn texel(t: texture_2d<u32>, i: u32) -> vec4<u32> {
    return textureLoad(t, vec2<u32>(i & (TEXTURE_WIDTH - 1u), i / TEXTURE_WIDTH), 0);
}

fn node_quad(i: u32) -> vec4<u32> {
    return texel(node_texels, i);
}

fn triangle_at(i: u32) -> Triangle {
    return Triangle(
        bitcast<vec4<f32>>(texel(triangle_texels, 3u * i)),
        bitcast<vec4<f32>>(texel(triangle_texels, 3u * i + 1u)),
        bitcast<vec4<f32>>(texel(triangle_texels, 3u * i + 2u)),
    );
}
