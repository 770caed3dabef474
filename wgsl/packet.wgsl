// The closest hit as a subgroup packet walk: composed in place of
// traverse.wgsl (the per-ray walk, the default) where `RAYGATE_WALK=packet`
// asks for it and the device has subgroups (crates/gpu/src/shader.rs,
// crates/gpu/src/adapter.rs).
//
// The idea: llvmpipe runs a subgroup as the lanes of one SIMD register,
// and a load at a lane-divergent address is a lane-by-lane gather where a
// load at a uniform address could be one load. Mesa 22.3 does not make
// that saving (storage loads loop over the lanes either way), so on
// lavapipe this walk costs more than the per-ray one (BENCHMARKS.md
// section 13); it is kept for drivers that do.
//
// The whole subgroup visits one node sequence: each lane tests its own ray
// against the node's children, `subgroupAny` decides whether a child is
// entered and the ballot of the lanes' own preferences its order, and
// every node index, stack entry and loop bound stays uniform. A lane takes part in a node only where it entered every
// box on the way (`taking`, and `pushed` for stack entries), as the
// per-ray walk would, and a popped node's box is tested again against the
// lane's best hit (the per-ray walk's test at push time and its cull at
// pop time together), so a lane tests exactly the triangles the CPU does.
//
// Only the order differs, which matters for hits at exactly equal t: the
// CPU keeps the first in its front-to-back order. A lane keeps its own
// order as a key, one bit per level of the path from the top-level root
// (1: the lane would have visited this child second), so leaves compare
// in the lane's order as keys compare as numbers; a hit at the best t is
// taken where its key is smaller. Every stack entry records its level.

// The key with bit `level` (0 the most significant of x) set to `later`
// and every lower bit cleared. `level` is uniform; past 64 levels (deeper
// than the host allows) the key stays as it is.
fn key_at(key: vec2<u32>, level: u32, later: bool) -> vec2<u32> {
    let l = level & 31u;
    // Bits above level l of a word (shift by 32 - l only where l > 0).
    let keep = select(0u, 0xffffffffu << (32u - l), l > 0u);
    let bit = select(0u, 0x80000000u >> l, later);
    if level < 32u {
        return vec2<u32>((key.x & keep) | bit, 0u);
    } else if level < 64u {
        return vec2<u32>(key.x, (key.y & keep) | bit);
    }
    return key;
}

fn key_bit(key: vec2<u32>, level: u32) -> bool {
    let word = select(key.y, key.x, level < 32u);
    return level < 64u && (word & (0x80000000u >> (level & 31u))) != 0u;
}

fn key_less(a: vec2<u32>, b: vec2<u32>) -> bool {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
}

// Bit `depth` of a lane's mask of stack entries it takes part in.
fn with_bit(mask: vec2<u32>, depth: u32, on: bool) -> vec2<u32> {
    let bit = select(0u, 1u << (depth & 31u), on);
    let clear = ~(1u << (depth & 31u));
    if depth < 32u {
        return vec2<u32>((mask.x & clear) | bit, mask.y);
    }
    return vec2<u32>(mask.x, (mask.y & clear) | bit);
}

fn has_bit(mask: vec2<u32>, depth: u32) -> bool {
    let word = select(mask.y, mask.x, depth < 32u);
    return (word & (1u << (depth & 31u))) != 0u;
}

// The lanes for which `b` holds.
fn lanes(b: bool) -> u32 {
    let v = countOneBits(subgroupBallot(b));
    return v.x + v.y + v.z + v.w;
}

// One packet step at an inner node with children a, a + 1: which child
// the subgroup enters (NO_NODE for none) and, where it enters both, which
// it pushes. Per lane: whether it takes part in the entered and in the
// pushed child, and its key bit for the entered one.
struct Step {
    next: u32,
    pushed: u32,
    next_taking: bool,
    pushed_taking: bool,
    later: bool,
}

fn packet_step(a: u32, ta: f32, tb: f32, taking: bool) -> Step {
    let in_a = taking && ta >= 0.0;
    let in_b = taking && tb >= 0.0;
    let any_a = subgroupAny(in_a);
    let any_b = subgroupAny(in_b);
    if any_a && any_b {
        // The order most lanes that enter both would take; ties: a, as
        // the per-ray walk's `ta <= tb`.
        let both = in_a && in_b;
        let lane_a_first = ta <= tb;
        let a_first = lanes(both && lane_a_first) >= lanes(both && !lane_a_first);
        return Step(
            select(a + 1u, a, a_first),
            select(a, a + 1u, a_first),
            select(in_b, in_a, a_first),
            select(in_a, in_b, a_first),
            both && lane_a_first != a_first,
        );
    } else if any_a {
        return Step(a, NO_NODE, in_a, false, false);
    } else if any_b {
        return Step(a + 1u, NO_NODE, in_b, false, false);
    }
    return Step(NO_NODE, NO_NODE, false, false, false);
}

fn closest_hit(ray: Ray, skip: u32) -> Hit {
    var best = no_hit(ray.t_max);
    // The key of the best hit's leaf; no key is less than this one, so
    // there is no tie to take before the first hit.
    var best_key = vec2<u32>(0u);
    let tol = frame.edge_tolerance;
    let world_inv = safe_inverse(ray.dir);
    var taking = ray_box(nodes[0], ray.origin, world_inv, ray.t_min, best.t) >= 0.0;
    if !subgroupAny(taking) {
        return best;
    }
    // Uniform: node indices and their levels. Per lane: the entries it
    // takes part in (bit per entry) and its key of the current node.
    var stack: array<u32, STACK_SIZE>;
    var stack_level: array<u32, STACK_SIZE>;
    var pushed = vec2<u32>(0u);
    var key = vec2<u32>(0u);
    var depth = 0u;
    var level = 0u;
    var index = 0u;
    loop {
        let node = nodes[index];
        var next = NO_NODE;
        if node.count == 0u {
            let a = node.first;
            let ta = ray_box(nodes[a], ray.origin, world_inv, ray.t_min, best.t);
            let tb = ray_box(nodes[a + 1u], ray.origin, world_inv, ray.t_min, best.t);
            let s = packet_step(a, ta, tb, taking);
            if s.pushed != NO_NODE {
                stack[depth] = s.pushed;
                stack_level[depth] = level;
                pushed = with_bit(pushed, depth, s.pushed_taking);
                depth += 1u;
            }
            if s.next != NO_NODE {
                key = key_at(key, level, s.later);
                level += 1u;
                taking = s.next_taking;
                next = s.next;
            }
        } else {
            // A top-level leaf holds one instance: walk its bottom level
            // in object space until its stack entries run out.
            let entered = node.first;
            let m = instances[entered].object_from_world;
            let root = instances[entered].blas_root;
            let origin = transform_point(m, ray.origin);
            let dir = transform_vector(m, ray.dir);
            let inv_dir = safe_inverse(dir);
            var lane = taking && entered != skip
                && ray_box(nodes[root], origin, inv_dir, ray.t_min, best.t) >= 0.0;
            if subgroupAny(lane) {
                let base = depth;
                let base_level = level;
                var i = root;
                var walked = false;
                loop {
                    let n = nodes[i];
                    var down = NO_NODE;
                    if n.count == 0u {
                        let a = n.first;
                        let ta = ray_box(nodes[a], origin, inv_dir, ray.t_min, best.t);
                        let tb = ray_box(nodes[a + 1u], origin, inv_dir, ray.t_min, best.t);
                        let s = packet_step(a, ta, tb, lane);
                        if s.pushed != NO_NODE {
                            stack[depth] = s.pushed;
                            stack_level[depth] = level;
                            pushed = with_bit(pushed, depth, s.pushed_taking);
                            depth += 1u;
                        }
                        if s.next != NO_NODE {
                            key = key_at(key, level, s.later);
                            level += 1u;
                            lane = s.next_taking;
                            down = s.next;
                        }
                    } else {
                        // A hit at exactly the best t is taken where this
                        // leaf comes first in the lane's order: then the
                        // bound is the next float up.
                        var tie = key_less(key, best_key);
                        for (var k = n.first; k < n.first + n.count; k += 1u) {
                            let bound = select(best.t, bitcast<f32>(bitcast<u32>(best.t) + 1u), tie);
                            let h = moller_trumbore(triangles[k], origin, dir, ray.t_min, bound, tol);
                            if lane && h.hit {
                                best = Hit(h.t, h.u, h.v, entered, k);
                                best_key = key;
                                tie = false;
                            }
                        }
                    }
                    // Pop until an entry some lane still takes part in.
                    while down == NO_NODE && depth > base {
                        depth -= 1u;
                        let popped = stack[depth];
                        lane = has_bit(pushed, depth)
                            && ray_box(nodes[popped], origin, inv_dir, ray.t_min, best.t) >= 0.0;
                        if subgroupAny(lane) {
                            let l = stack_level[depth];
                            key = key_at(key, l, !key_bit(key, l));
                            level = l + 1u;
                            down = popped;
                        }
                    }
                    if down == NO_NODE {
                        // A pop loop the driver cut leaves entries behind.
                        walked = depth == base;
                        break;
                    }
                    i = down;
                }
                // Left other than by its break: the driver cut the loop.
                if !walked {
                    loops_cut = true;
                    depth = base;
                }
                level = base_level;
            }
        }
        while next == NO_NODE && depth > 0u {
            depth -= 1u;
            let popped = stack[depth];
            taking = has_bit(pushed, depth)
                && ray_box(nodes[popped], ray.origin, world_inv, ray.t_min, best.t) >= 0.0;
            if subgroupAny(taking) {
                let l = stack_level[depth];
                key = key_at(key, l, !key_bit(key, l));
                level = l + 1u;
                next = popped;
            }
        }
        if next == NO_NODE {
            // A pop loop the driver cut leaves entries behind.
            loops_cut = loops_cut || depth > 0u;
            return best;
        }
        index = next;
    }
    // Unreachable unless the driver broke the loop (llvmpipe's loop limiter).
    loops_cut = true;
    return best;
}
