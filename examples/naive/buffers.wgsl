// The tree's nodes and the triangles from storage buffers: nodes as the
// 16-byte quads their layout is made of, triangles in leaf order.

@group(0) @binding(1) var<storage, read> node_quads: array<vec4<u32>>;
@group(0) @binding(2) var<storage, read> triangles: array<Triangle>;

fn node_quad(i: u32) -> vec4<u32> {
    return node_quads[i];
}

fn triangle_at(i: u32) -> Triangle {
    return triangles[i];
}
