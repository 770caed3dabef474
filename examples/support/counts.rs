//! Work counts of the naive traversal (both children tested per step,
//! nearer first, no culling on pop) over a BVH2: how many boxes and
//! triangles the view's primary rays test. Separates tree quality from
//! kernel code when two kernels trace different trees.

use glam::Vec3;

/// A BVH2 node as both trees store it: children at `first`, `first + 1`
/// when `count` is 0, else `count` triangles from `first`.
#[derive(Clone, Copy)]
pub struct Node {
    pub min: Vec3,
    pub max: Vec3,
    pub first: u32,
    pub count: u32,
}

#[derive(Default, Debug, Clone, Copy)]
pub struct Counts {
    pub rays: u64,
    pub hits: u64,
    pub steps: u64,
    pub boxes: u64,
    pub triangles: u64,
}

fn ray_box(n: &Node, o: Vec3, inv: Vec3, t_max: f32) -> Option<f32> {
    let t0 = (n.min - o) * inv;
    let t1 = (n.max - o) * inv;
    let near = t0.min(t1).max_element().max(0.0);
    let far = (t0.max(t1).min_element() * 1.000_000_4).min(t_max);
    (near <= far).then_some(near)
}

fn triangle(t: &[Vec3; 3], o: Vec3, d: Vec3, t_max: f32) -> Option<f32> {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - t[0];
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if !(v >= 0.0 && u + v <= 1.0) {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0 && t < t_max).then_some(t)
}

/// Traces one ray from `root`, adding its work to `c`.
pub fn trace(nodes: &[Node], root: u32, tris: &[[Vec3; 3]], o: Vec3, d: Vec3, c: &mut Counts) {
    let inv = d.recip();
    let mut best = f32::MAX;
    let mut hit = false;
    let mut stack = Vec::with_capacity(64);
    c.rays += 1;
    c.boxes += 1;
    if ray_box(&nodes[root as usize], o, inv, best).is_none() {
        return;
    }
    let mut index = root;
    loop {
        c.steps += 1;
        let n = nodes[index as usize];
        if n.count > 0 {
            for k in n.first..n.first + n.count {
                c.triangles += 1;
                if let Some(t) = triangle(&tris[k as usize], o, d, best) {
                    best = t;
                    hit = true;
                }
            }
        } else {
            let (a, b) = (n.first, n.first + 1);
            c.boxes += 2;
            let ta = ray_box(&nodes[a as usize], o, inv, best);
            let tb = ray_box(&nodes[b as usize], o, inv, best);
            match (ta, tb) {
                (Some(x), Some(y)) => {
                    let (near, far) = if x <= y { (a, b) } else { (b, a) };
                    stack.push(far);
                    index = near;
                    continue;
                }
                (Some(_), None) => {
                    index = a;
                    continue;
                }
                (None, Some(_)) => {
                    index = b;
                    continue;
                }
                (None, None) => {}
            }
        }
        match stack.pop() {
            Some(i) => index = i,
            None => break,
        }
    }
    c.hits += u64::from(hit);
}
