//! The fast CPU traversal returns exactly the hits of the plain one it
//! replaced (kept below as `reference`, the formulas of `wgsl/traverse.wgsl`
//! written out in scalar code): bit for bit, over primary rays of real
//! views, every segment of portal paths (with the instance each skips),
//! random rays (t ranges, axis-aligned directions) and non-finite rays;
//! so does the render's packet traversal (`trace::packet`), four at a time.

use std::path::PathBuf;

use accel::FlatScene;
use accel::layout::{Frame, Link, Node};
use glam::{DVec3, Vec3, Vec4};
use scene::Level;
use trace::intersect::{moller_trumbore, ray_box, safe_inverse};
use trace::portal::{PathVisitor, follow};
use trace::{Hit, NO_INSTANCE, Ray, RenderSettings, closest_hit, packet};
use world::{Camera, World};

/// The traversal as it was before it was made fast.
mod reference {
    use super::*;

    fn transform_point(m: &accel::layout::Rows3x4, p: Vec3) -> Vec3 {
        let p = p.extend(1.0);
        Vec3::new(
            Vec4::from(m[0]).dot(p),
            Vec4::from(m[1]).dot(p),
            Vec4::from(m[2]).dot(p),
        )
    }

    fn transform_vector(m: &accel::layout::Rows3x4, d: Vec3) -> Vec3 {
        let v = |r: [f32; 4]| Vec3::new(r[0], r[1], r[2]);
        Vec3::new(v(m[0]).dot(d), v(m[1]).dot(d), v(m[2]).dot(d))
    }

    fn walk(
        nodes: &[Node],
        root: u32,
        origin: Vec3,
        inv_dir: Vec3,
        t_min: f32,
        t_max: &mut f32,
        mut leaf: impl FnMut(&Node, &mut f32),
    ) {
        if ray_box(&nodes[root as usize], origin, inv_dir, t_min, *t_max).is_none() {
            return;
        }
        let mut stack = Vec::new();
        let mut index = root;
        loop {
            let node = &nodes[index as usize];
            if node.count == 0 {
                let (a, b) = (node.first, node.first + 1);
                let ta = ray_box(&nodes[a as usize], origin, inv_dir, t_min, *t_max);
                let tb = ray_box(&nodes[b as usize], origin, inv_dir, t_min, *t_max);
                match (ta, tb) {
                    (Some(ta), Some(tb)) => {
                        let (near, far, t_far) = if ta <= tb { (a, b, tb) } else { (b, a, ta) };
                        stack.push((far, t_far));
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
            } else {
                leaf(node, t_max);
            }
            loop {
                let Some((next, t_near)) = stack.pop() else {
                    return;
                };
                if t_near <= *t_max {
                    index = next;
                    break;
                }
            }
        }
    }

    pub fn closest_hit(scene: &FlatScene, ray: &Ray, skip: u32, edge: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut t_max = ray.t_max;
        let inv = safe_inverse(ray.dir);
        walk(
            &scene.tlas_nodes,
            0,
            ray.origin,
            inv,
            ray.t_min,
            &mut t_max,
            |leaf, t_max| {
                let instance = leaf.first;
                if instance == skip {
                    return;
                }
                let inst = &scene.instances[instance as usize];
                let origin = transform_point(&inst.object_from_world, ray.origin);
                let dir = transform_vector(&inst.object_from_world, ray.dir);
                let inv = safe_inverse(dir);
                walk(
                    &scene.blas_nodes,
                    inst.blas_root,
                    origin,
                    inv,
                    ray.t_min,
                    t_max,
                    |leaf, t_max| {
                        for triangle in leaf.first..leaf.first + leaf.count {
                            let tri = &scene.triangles[triangle as usize];
                            if let Some(h) =
                                moller_trumbore(tri, origin, dir, ray.t_min, *t_max, edge)
                            {
                                *t_max = h.t;
                                best = Some(Hit {
                                    t: h.t,
                                    u: h.u,
                                    v: h.v,
                                    instance,
                                    triangle,
                                });
                            }
                        }
                    },
                );
            },
        );
        best
    }
}

fn levels() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels")
}

fn bits(hit: Option<Hit>) -> Option<[u32; 5]> {
    hit.map(|h| {
        [
            h.t.to_bits(),
            h.u.to_bits(),
            h.v.to_bits(),
            h.instance,
            h.triangle,
        ]
    })
}

/// How many of `rays` (each with the instance it skips) hit something;
/// panics at the first ray where the two traversals disagree.
fn check(scene: &FlatScene, rays: &[(Ray, u32)], edge: f32) -> usize {
    let mut hits = 0;
    for (ray, skip) in rays {
        let fast = closest_hit(scene, ray, *skip, edge);
        let plain = reference::closest_hit(scene, ray, *skip, edge);
        assert_eq!(
            bits(fast),
            bits(plain),
            "ray {ray:?} skipping {skip}: {fast:?} vs {plain:?}"
        );
        hits += fast.is_some() as usize;
    }
    check_packets(scene, rays, edge);
    hits
}

/// The packet traversal gives the plain traversal's hits bit for bit: the
/// fresh rays (no instance skipped) four at a time, in their order, so
/// neighbouring pixels of a view share a packet and random rays do not.
fn check_packets(scene: &FlatScene, rays: &[(Ray, u32)], edge: f32) {
    check_masked_packets(scene, rays, edge);
    let fresh: Vec<Ray> = rays
        .iter()
        .filter(|(_, skip)| *skip == NO_INSTANCE)
        .map(|(ray, _)| *ray)
        .collect();
    for quad in fresh.chunks_exact(packet::LANES) {
        let quad: &[Ray; packet::LANES] = quad.try_into().unwrap();
        let hits = packet::closest_hits(scene, quad, edge);
        for (ray, hit) in quad.iter().zip(hits) {
            let plain = reference::closest_hit(scene, ray, NO_INSTANCE, edge);
            assert_eq!(
                bits(hit),
                bits(plain),
                "ray {ray:?} in a packet: {hit:?} vs {plain:?}"
            );
        }
    }
}

/// Packets of rays that skip the same instance (the render's continued
/// segments past a portal), four at a time with one lane of three left
/// out in turn, give the plain traversal's hits bit for bit, and answer
/// occlusion (its shadow rays) as `is_some` of those hits for the wanted
/// lanes.
fn check_masked_packets(scene: &FlatScene, rays: &[(Ray, u32)], edge: f32) {
    let mut skips: Vec<u32> = rays.iter().map(|&(_, skip)| skip).collect();
    skips.sort_unstable();
    skips.dedup();
    for skip in skips {
        let same: Vec<Ray> = rays
            .iter()
            .filter(|&&(_, s)| s == skip)
            .map(|&(ray, _)| ray)
            .collect();
        for (n, quad) in same.chunks_exact(packet::LANES).enumerate() {
            let quad: &[Ray; packet::LANES] = quad.try_into().unwrap();
            let wanted = std::array::from_fn(|k| k != n % 3);
            let (hits, _) = packet::closest_hits_masked(scene, quad, wanted, skip, edge);
            let blocked = packet::occluded(scene, quad, wanted, edge);
            for (k, ray) in quad.iter().enumerate() {
                let plain = reference::closest_hit(scene, ray, skip, edge);
                let expected = if wanted[k] { plain } else { None };
                assert_eq!(
                    bits(hits[k]),
                    bits(expected),
                    "ray {ray:?} skipping {skip} in a masked packet: {:?} vs {expected:?}",
                    hits[k]
                );
                if skip == NO_INSTANCE {
                    assert_eq!(blocked[k], expected.is_some(), "occlusion of {ray:?}");
                }
            }
        }
    }
}

fn view(level: Level, camera: Camera, width: u32, height: u32) -> (World, Frame) {
    let mut world = World::new(level);
    let settings = RenderSettings {
        width,
        height,
        ..RenderSettings::default()
    };
    let frame = world.frame(&camera, &settings).unwrap();
    (world, frame)
}

fn primary(frame: &Frame) -> Vec<(Ray, u32)> {
    (0..frame.height)
        .flat_map(|y| (0..frame.width).map(move |x| (x, y)))
        .map(|(x, y)| (trace::primary_ray(frame, x, y, 0), NO_INSTANCE))
        .collect()
}

/// The bunny alone, as the primary-ray bench sees it.
#[test]
fn bunny_primary_rays_hit_exactly_as_before() {
    let text = "stanford-bunny 0 0 0 0 0 0 1 1 1\n";
    let level = Level::parse(text, "bunny", &levels().join("models")).unwrap();
    let (lo, hi) = level.bounds();
    let centre = (lo + hi) * 0.5;
    let eye = centre + DVec3::Z * (0.8 * (hi - lo).length());
    let (world, frame) = view(level, Camera::look_at(eye, centre, 45.0), 320, 180);
    let hits = check(world.flat(), &primary(&frame), frame.edge_tolerance);
    println!("bunny: {hits} of {} rays hit", frame.width * frame.height);
    assert!(hits > 10_000, "the view must show the bunny");
}

/// Rotated, unevenly scaled instances, so that every entry of their
/// object-from-world rows is a general float and the packets' object-space
/// rays must round exactly as the single ray's (the summation order of
/// each row's dot product shows in the hits' bits): a view, and rays from
/// scattered origins towards points inside the instances' box.
#[test]
fn rotated_instances_hit_exactly_as_before() {
    let text = "stanford-bunny 0.1 0.2 -0.3 17 33 -21 1.3 0.7 1.1\n\
        cube 0.9 0.1 0.4 41 -12 67 0.3 0.45 0.2\n";
    let level = Level::parse(text, "rotated", &levels().join("models")).unwrap();
    let (lo, hi) = level.bounds();
    let centre = (lo + hi) * 0.5;
    let eye = centre + DVec3::new(0.3, 0.2, 1.0) * (0.9 * (hi - lo).length());
    let (world, frame) = view(level, Camera::look_at(eye, centre, 45.0), 120, 80);
    assert!(
        world.flat().instances.len() >= 2,
        "the instances keep their own trees"
    );
    let hits = check(world.flat(), &primary(&frame), frame.edge_tolerance);
    assert!(
        hits > 1_000,
        "the view must show the instances: {hits} hits"
    );
    let root = &world.flat().tlas_nodes[0];
    let (lo, hi) = (root.min, root.max);
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let mut point = |scale: f32| {
        let mut at = |i: usize| {
            let (mid, half) = ((lo[i] + hi[i]) * 0.5, (hi[i] - lo[i]) * 0.5 * scale);
            rng.range(mid - half, mid + half)
        };
        Vec3::new(at(0), at(1), at(2))
    };
    let rays: Vec<(Ray, u32)> = (0..20_000)
        .map(|_| {
            let origin = point(3.0);
            let ray = Ray {
                origin,
                dir: (point(0.8) - origin).normalize(),
                t_min: 0.0,
                t_max: f32::MAX,
            };
            (ray, NO_INSTANCE)
        })
        .collect();
    let hits = check(world.flat(), &rays, frame.edge_tolerance);
    assert!(hits > 5_000, "most rays aim at the instances: {hits} hits");
}

/// Collects every segment a path traces with the instance it skips.
struct Segments(Vec<(Ray, u32)>);

impl PathVisitor for Segments {
    type Out = ();
    fn segment(&mut self, ray: &Ray, skip: u32) {
        self.0.push((*ray, skip));
    }
    fn miss(&mut self, _: &Ray) {}
    fn surface(&mut self, _: &Ray, _: &Hit) {}
    fn hop_limit(&mut self, _: &Ray, _: &Hit) {}
    fn portal(&mut self, _: &Ray, _: &Hit, _: &Link, next: Ray) -> Ray {
        next
    }
}

/// Primary rays and every continued segment through the portals of
/// several levels, each from its own start camera.
#[test]
fn portal_path_segments_hit_exactly_as_before() {
    for name in [
        "scene0-colour.txt",
        "scene0.txt",
        "corridor.txt",
        "bunny-portal.txt",
        "bunny-igea.txt",
    ] {
        let level = Level::load(&levels().join(name)).unwrap();
        let camera = Camera::from_spec(&level.start_camera());
        let (world, frame) = view(level, camera, 256, 144);
        let mut segments = Segments(Vec::new());
        for (ray, _) in primary(&frame) {
            follow(
                world.flat(),
                &frame,
                ray,
                NO_INSTANCE,
                frame.max_hops,
                &mut segments,
            );
        }
        let hits = check(world.flat(), &segments.0, frame.edge_tolerance);
        println!("{name}: {hits} of {} segments hit", segments.0.len());
        assert!(hits > 0);
    }
}

/// A small deterministic generator (xorshift), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next()
    }
}

/// Random rays from inside and around scene0: random and axis-aligned
/// directions (zero components), shortened and offset t ranges, every
/// instance skipped in turn, edge tolerance on and off.
#[test]
fn random_and_axis_aligned_rays_hit_exactly_as_before() {
    let level = Level::load(&levels().join("scene0-colour.txt")).unwrap();
    let (world, _) = view(
        level.clone(),
        Camera::from_spec(&level.start_camera()),
        64,
        64,
    );
    let (lo, hi) = level.bounds();
    let (lo, hi) = (lo.as_vec3() * 1.2, hi.as_vec3() * 1.2);
    let instances = world.flat().instances.len() as u32;
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut rays = Vec::new();
    for i in 0..60_000u32 {
        let origin = Vec3::new(
            rng.range(lo.x, hi.x),
            rng.range(lo.y, hi.y),
            rng.range(lo.z, hi.z),
        );
        let mut dir = Vec3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        );
        // A third of the rays run along a plane or an axis.
        match i % 9 {
            0 => dir.x = 0.0,
            1 => dir.y = -0.0,
            2 => dir = Vec3::new(0.0, 0.0, dir.z.signum()),
            _ => {}
        }
        let dir = dir.normalize_or(Vec3::X);
        let (t_min, t_max) = match i % 4 {
            0 => (0.0, f32::MAX),
            1 => (rng.range(0.0, 2.0), f32::MAX),
            2 => (0.0, rng.range(0.5, 20.0)),
            _ => (1e-4, f32::INFINITY),
        };
        let skip = if i % 5 == 0 {
            i % instances
        } else {
            NO_INSTANCE
        };
        rays.push((
            Ray {
                origin,
                dir,
                t_min,
                t_max,
            },
            skip,
        ));
    }
    let flat = world.flat();
    let hits = check(flat, &rays, 1e-5) + check(flat, &rays, 0.0);
    println!("random: {hits} of {} hit", 2 * rays.len());
    assert!(hits > rays.len() / 2);
}

/// Rays with NaN or infinite parts take the scalar path; they never hit a
/// triangle, and must not panic.
#[test]
fn non_finite_rays_hit_exactly_as_before() {
    let level = Level::load(&levels().join("scene0-colour.txt")).unwrap();
    let (world, _) = view(
        level.clone(),
        Camera::from_spec(&level.start_camera()),
        64,
        64,
    );
    let (n, i) = (f32::NAN, f32::INFINITY);
    let good = Ray {
        origin: Vec3::new(0.5, 1.0, 2.0),
        dir: Vec3::new(0.3, -0.2, -0.9).normalize(),
        t_min: 0.0,
        t_max: f32::MAX,
    };
    let mut rays = Vec::new();
    for origin in [
        good.origin,
        Vec3::new(n, 1.0, 2.0),
        Vec3::new(0.5, i, 2.0),
        Vec3::splat(-i),
    ] {
        for dir in [
            good.dir,
            Vec3::new(n, 0.0, -1.0),
            Vec3::new(0.0, -i, 0.0),
            Vec3::new(1e-31, 0.0, -1.0),
        ] {
            for (t_min, t_max) in [(0.0, f32::MAX), (n, f32::MAX), (0.0, n), (-i, i)] {
                rays.push((
                    Ray {
                        origin,
                        dir,
                        t_min,
                        t_max,
                    },
                    NO_INSTANCE,
                ));
            }
        }
    }
    let hits = check(world.flat(), &rays, 1e-5);
    println!("non-finite: {hits} of {} hit", rays.len());
    assert!(hits > 0, "the finite ray among them hits");
}

/// The tiled render assembles exactly the image of its pixels traced one
/// by one in row order, at sizes that are not multiples of the tile and
/// with one and several samples per pixel.
#[test]
fn tiled_render_equals_pixels_in_row_order() {
    let level = Level::load(&levels().join("scene0-colour.txt")).unwrap();
    let camera = Camera::from_spec(&level.start_camera());
    for (width, height, samples) in [(37, 13, 1), (16, 8, 1), (21, 30, 2)] {
        let mut world = World::new(level.clone());
        let settings = RenderSettings {
            width,
            height,
            samples_per_pixel: samples,
            ..RenderSettings::default()
        };
        let frame = world.frame(&camera, &settings).unwrap();
        let (image, stats) = trace::render(world.flat(), &frame);
        let mut rays = 0;
        let mut portal_pixels = 0;
        for y in 0..height {
            for x in 0..width {
                let (c, r, portal) = trace::render::pixel(world.flat(), &frame, x, y);
                assert_eq!(
                    image.get_pixel(x, y).0,
                    trace::render::to_rgba8(c),
                    "pixel ({x}, {y}) of {width}×{height}"
                );
                rays += r;
                portal_pixels += portal as u64;
            }
        }
        assert_eq!((stats.rays, stats.portal_pixels), (rays, portal_pixels));
        assert!(portal_pixels > 0, "the view looks through a portal");
    }
}

/// Two leaves whose triangles overlap in the plane z = 0, so that a ray
/// through the overlap hits both at exactly the same `t` (every input is a
/// small dyadic number and every determinant a power of two, so the
/// arithmetic is exact). Leaf A's box reaches up to z = 3 over the whole
/// square, leaf B's only over its small square but up to z = 5: a steep ray
/// enters B first, a shallow one from -x enters A first, and each ray's own
/// traversal keeps the triangle it reaches first.
fn tie_scene() -> FlatScene {
    let tri = |a: [f32; 3], b: [f32; 3], c: [f32; 3]| accel::layout::Triangle {
        v0: [a[0], a[1], a[2], 0.0],
        v1: [b[0], b[1], b[2], 0.0],
        v2: [c[0], c[1], c[2], 0.0],
    };
    let triangles = vec![
        // Leaf A: the large square's lower triangle, and a sliver at z = 3
        // in its far corner that only stretches the box.
        tri([0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]),
        tri([3.5, 3.5, 3.0], [4.0, 3.5, 3.0], [3.5, 4.0, 3.0]),
        // Leaf B: a small triangle inside the first, and a sliver at z = 5.
        tri([1.0, 1.0, 0.0], [2.0, 1.0, 0.0], [1.0, 2.0, 0.0]),
        tri([1.0, 1.0, 5.0], [1.5, 1.0, 5.0], [1.0, 1.5, 5.0]),
    ];
    let leaf = |min: [f32; 3], max: [f32; 3], first: u32| Node::padded(min, max, first, 2);
    let a = leaf([0.0, 0.0, 0.0], [4.0, 4.0, 3.0], 0);
    let b = leaf([1.0, 1.0, 0.0], [2.0, 2.0, 5.0], 2);
    let root = Node::padded([0.0, 0.0, 0.0], [4.0, 4.0, 5.0], 1, 0);
    let identity = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ];
    FlatScene {
        tlas_nodes: vec![Node::padded([0.0, 0.0, 0.0], [4.0, 4.0, 5.0], 0, 1)],
        blas_nodes: vec![root, a, b],
        normals: vec![Default::default(); triangles.len()],
        triangles,
        instances: vec![accel::layout::Instance {
            world_from_object: identity,
            object_from_world: identity,
            link: accel::layout::NO_LINK,
            ..Default::default()
        }],
        tlas_depth: 1,
        blas_depth: 2,
        ..Default::default()
    }
}

/// Where two lanes of one packet would visit the tied leaves in opposite
/// orders, each still gets the triangle its own traversal gets; the test
/// first checks that the two orders really disagree.
#[test]
fn packets_break_exact_ties_as_each_ray_alone() {
    let scene = tie_scene();
    let at = |origin: [f32; 3], dir: [f32; 3]| Ray {
        origin: Vec3::from(origin),
        dir: Vec3::from(dir),
        t_min: 0.0,
        t_max: f32::MAX,
    };
    // Both reach (1.25, 1.25, 0) at t = 4: steeply from above B's square,
    // shallowly from -x at height 1 (below A's top, beside B's box).
    let steep = at([1.25, 1.25, 4.0], [0.0, 0.0, -1.0]);
    let shallow = at([0.25, 1.25, 1.0], [0.25, 0.0, -0.25]);
    let alone = |ray: &Ray| reference::closest_hit(&scene, ray, NO_INSTANCE, 0.0).unwrap();
    let (s, h) = (alone(&steep), alone(&shallow));
    assert_eq!((s.t, h.t), (4.0, 4.0), "both rays hit the overlap at t = 4");
    assert_eq!(
        (s.triangle, h.triangle),
        (2, 0),
        "each ray keeps its first leaf's triangle"
    );
    // Four quads: each a packet of its own, and the four one wide packet.
    let quads = [
        [steep, shallow, steep, shallow],
        [shallow, steep, shallow, steep],
        [shallow, shallow, shallow, steep],
        [steep, steep, shallow, steep],
    ];
    let rays: Vec<(Ray, u32)> = quads.iter().flatten().map(|&r| (r, NO_INSTANCE)).collect();
    check_packets(&scene, &rays, 0.0);
}
