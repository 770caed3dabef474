//! The wide-node probe: the naive kernel's BVH2 collapsed into
//! a BVH4 (four child boxes per node, stored by axis), walked by a WGSL
//! loop that tests all four boxes of a node at once (112 bytes a node).
//! `RAYGATE_NAIVE_WIDE=4` switches the naive kernel to it, so it is timed
//! against the BVH2 walk on the same rays, adapter and triangles.

use super::naive::Node;
use bytemuck::{Pod, Zeroable};

/// A BVH4 node: child `i`'s box is `(lo_x[i], lo_y[i], lo_z[i])` to
/// `(hi_x[i], ...)`. `child[i]` is a link: `count << LEAF_SHIFT | first`
/// for a leaf of `count` triangles from `first`, the node's index for an
/// inner node (count 0). A leaf link is what the walk pushes, so leaves
/// and nodes share one loop as in the BVH2 walk.
/// Unused slots have `child[i] == EMPTY_SLOT` (the slab test would take
/// an inverted box for a whole one).
#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct Node4 {
    lo_x: [f32; 4],
    hi_x: [f32; 4],
    lo_y: [f32; 4],
    hi_y: [f32; 4],
    lo_z: [f32; 4],
    hi_z: [f32; 4],
    child: [u32; 4],
}

const EMPTY_SLOT: u32 = u32::MAX;
/// Leaf counts (obvhs builds at most 8 a leaf) sit above 2^27 triangles.
const LEAF_SHIFT: u32 = 27;

impl Node4 {
    const EMPTY: Node4 = Node4 {
        lo_x: [f32::MAX; 4],
        hi_x: [f32::MIN; 4],
        lo_y: [f32::MAX; 4],
        hi_y: [f32::MIN; 4],
        lo_z: [f32::MAX; 4],
        hi_z: [f32::MIN; 4],
        child: [EMPTY_SLOT; 4],
    };
}

fn area(n: &Node) -> f32 {
    let d = [0, 1, 2].map(|k| (n.max[k] - n.min[k]).max(0.0));
    d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
}

/// The BVH2 (obvhs' small layout, root at 0, children of an inner node at
/// `first_index` and `first_index + 1`) collapsed into a BVH4, root at 0:
/// each node takes its two children and opens the largest inner one until
/// it holds four.
pub fn collapse(nodes: &[Node]) -> Vec<Node4> {
    let mut out = vec![Node4::EMPTY];
    if nodes[0].prim_count > 0 {
        set_child(&mut out[0], 0, &nodes[0], nodes[0].first_index);
        return out;
    }
    let mut pending = vec![(0usize, 0usize)]; // (BVH2 inner node, BVH4 slot)
    while let Some((source, target)) = pending.pop() {
        let first = nodes[source].first_index as usize;
        let mut children = vec![first, first + 1];
        while children.len() < 4 {
            let open = children
                .iter()
                .enumerate()
                .filter(|(_, c)| nodes[**c].prim_count == 0)
                .max_by(|a, b| area(&nodes[*a.1]).total_cmp(&area(&nodes[*b.1])));
            let Some((k, &c)) = open else { break };
            let f = nodes[c].first_index as usize;
            children.splice(k..=k, [f, f + 1]);
        }
        for (slot, &c) in children.iter().enumerate() {
            let n = &nodes[c];
            let link = if n.prim_count > 0 {
                n.first_index
            } else {
                out.push(Node4::EMPTY);
                pending.push((c, out.len() - 1));
                (out.len() - 1) as u32
            };
            set_child(&mut out[target], slot, n, link);
        }
    }
    out
}

fn set_child(parent: &mut Node4, slot: usize, n: &Node, link: u32) {
    parent.lo_x[slot] = n.min[0];
    parent.lo_y[slot] = n.min[1];
    parent.lo_z[slot] = n.min[2];
    parent.hi_x[slot] = n.max[0];
    parent.hi_y[slot] = n.max[1];
    parent.hi_z[slot] = n.max[2];
    assert!(n.prim_count < 1 << (32 - LEAF_SHIFT) && link < 1 << LEAF_SHIFT);
    parent.child[slot] = n.prim_count << LEAF_SHIFT | link;
}

/// The naive kernel's source with its BVH2 node and walk replaced by the
/// BVH4 ones; nodes from a storage buffer, or from texels when `textures`.
pub fn source(naive: &str, textures: bool) -> String {
    let shared = naive
        .split("@compute")
        .next()
        .expect("the naive kernel has an entry point");
    let nodes = if textures {
        format!(
            "@group(0) @binding(1) var node_texels: texture_2d<u32>;
@group(0) @binding(2) var triangle_texels: texture_2d<u32>;
{}
fn texel_f(t: texture_2d<u32>, i: u32) -> vec4<f32> {{
    return bitcast<vec4<f32>>(texel(t, i));
}}
fn node_at(i: u32) -> Node4 {{
    let b = 7u * i;
    return Node4(
        texel_f(node_texels, b), texel_f(node_texels, b + 1u),
        texel_f(node_texels, b + 2u), texel_f(node_texels, b + 3u),
        texel_f(node_texels, b + 4u), texel_f(node_texels, b + 5u),
        texel(node_texels, b + 6u),
    );
}}
",
            super::naive::texel_fetch()
        )
    } else {
        "@group(0) @binding(1) var<storage, read> nodes4: array<Node4>;
fn node_at(i: u32) -> Node4 { return nodes4[i]; }
@group(0) @binding(2) var<storage, read> triangles_in_order: array<Triangle>;
fn triangle_at(i: u32) -> Triangle { return triangles_in_order[i]; }
"
        .to_string()
    };
    let shared = shared
        .replace(
            "@group(0) @binding(1) var<storage, read> nodes: array<Node>;",
            "",
        )
        .replace(
            "@group(0) @binding(2) var<storage, read> triangles: array<Triangle>;",
            &nodes,
        )
        .replace("triangles[best]", "triangle_at(best)");
    // Up to three pushes a level where the BVH2 made one.
    let shared = shared.replace(
        "const STACK_SIZE: u32 = 64u;",
        "const STACK_SIZE: u32 = 96u;",
    );
    let walk = WALK.replace("LEAF_SHIFT", &format!("{LEAF_SHIFT}u"));
    format!("{shared}{walk}")
}

const WALK: &str = r#"
struct Node4 {
    lo_x: vec4<f32>,
    hi_x: vec4<f32>,
    lo_y: vec4<f32>,
    hi_y: vec4<f32>,
    lo_z: vec4<f32>,
    hi_z: vec4<f32>,
    child: vec4<u32>,
}

// The four children's entry distances; F32_MAX for a miss.
fn ray_boxes(n: Node4, o: vec3<f32>, inv: vec3<f32>, t_max: f32) -> vec4<f32> {
    let ax = (n.lo_x - o.x) * inv.x;
    let bx = (n.hi_x - o.x) * inv.x;
    let ay = (n.lo_y - o.y) * inv.y;
    let by = (n.hi_y - o.y) * inv.y;
    let az = (n.lo_z - o.z) * inv.z;
    let bz = (n.hi_z - o.z) * inv.z;
    let near = max(max(min(ax, bx), max(min(ay, by), min(az, bz))), vec4<f32>(0.0));
    let far = min(min(max(ax, bx), min(max(ay, by), max(az, bz))) * 1.0000004, vec4<f32>(t_max));
    let used = n.child != vec4<u32>(0xffffffffu);
    return select(vec4<f32>(F32_MAX), near, near <= far & used);
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= view.width || id.y >= view.height {
        return;
    }
    let origin = view.eye;
    let dir = primary_dir(id.xy);
    let inv_dir = safe_inverse(dir);

    var best_t = F32_MAX;
    var best = 0xffffffffu;
    var stack: array<u32, STACK_SIZE>;
    var depth = 0u;
    var link = 0u; // The root node.
    loop {
        let count = link >> LEAF_SHIFT;
        if count > 0u {
            let first = link & ((1u << LEAF_SHIFT) - 1u);
            for (var k = first; k < first + count; k += 1u) {
                let d = intersect(triangle_at(k), origin, dir, best_t);
                if d < best_t {
                    best_t = d;
                    best = k;
                }
            }
        } else {
            let node = node_at(link);
            let t = ray_boxes(node, origin, inv_dir, best_t);
            // The nearest child next, the others pushed in slot order
            // (vector compares, no sort in a private array).
            let nearest_t = min(min(t.x, t.y), min(t.z, t.w));
            if nearest_t < F32_MAX {
                let nearest = select(select(select(3u, 2u, t.z == nearest_t), 1u, t.y == nearest_t), 0u, t.x == nearest_t);
                for (var c = 0u; c < 4u; c += 1u) {
                    if t[c] < F32_MAX && c != nearest {
                        stack[depth] = node.child[c];
                        depth += 1u;
                    }
                }
                link = node.child[nearest];
                continue;
            }
        }
        if depth == 0u {
            break;
        }
        depth -= 1u;
        link = stack[depth];
    }

    textureStore(output, vec2<i32>(id.xy), shade(best, dir));
}
"#;
