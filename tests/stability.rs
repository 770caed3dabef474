//! Stability at the extremes: watertightness, far from the origin, tiny and
//! huge scales, grazing rays, many portal hops, scaled and rotated links,
//! degenerate input and a camera on a portal's surface. Every test prints
//! the figure it measures (`cargo test --release --test stability --
//! --nocapture`) and asserts a bound on it.

mod common;

use std::collections::HashSet;
use std::path::PathBuf;

use accel::SceneAccel;
use accel::layout::{Frame, Triangle};
use common::*;
use glam::{DAffine3, DVec3, Vec3};
use image::RgbaImage;
use scene::Level;
use trace::diff::{PARITY_FRACTION, PARITY_THRESHOLD, diff};
use trace::intersect::watertight;
use trace::{Ray, RenderSettings, closest_hit, primary_ray, trace_path};
use world::Camera;

// ---------------------------------------------------------------------------
// Shared helpers

fn build(level: &Level) -> SceneAccel {
    SceneAccel::build(level, accel::BuildQuality::default())
}

/// The engine's edge tolerance (what `RenderSettings::default()` ships).
fn default_tolerance() -> f32 {
    RenderSettings::default().edge_tolerance
}

/// A primary-style ray: from `origin`, `t` in (0, ∞).
fn ray(origin: Vec3, dir: Vec3) -> Ray {
    Ray {
        origin,
        dir,
        t_min: 0.0,
        t_max: f32::MAX,
    }
}

/// The f32 ray from `eye` aimed at `target` (both f64, rounded once).
fn aimed(eye: DVec3, target: DVec3) -> Ray {
    ray(eye.as_vec3(), (target - eye).normalize().as_vec3())
}

/// Counts the items for which `f` holds, on every core.
fn par_count<T: Sync>(items: &[T], f: impl Fn(&T) -> bool + Sync) -> usize {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let chunk = items.len().div_ceil(threads).max(1);
    let f = &f;
    std::thread::scope(|s| {
        let workers: Vec<_> = items
            .chunks(chunk)
            .map(|c| s.spawn(move || c.iter().filter(|x| f(x)).count()))
            .collect();
        workers.into_iter().map(|w| w.join().unwrap()).sum()
    })
}

/// Directions through the centres of an n×n grid on each face of a cube.
fn cube_grid(n: usize) -> Vec<DVec3> {
    let mut dirs = Vec::with_capacity(6 * n * n);
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            for i in 0..n {
                for j in 0..n {
                    let a = 2.0 * (i as f64 + 0.5) / n as f64 - 1.0;
                    let b = 2.0 * (j as f64 + 0.5) / n as f64 - 1.0;
                    let mut d = DVec3::ZERO;
                    d[axis] = sign;
                    d[(axis + 1) % 3] = a;
                    d[(axis + 2) % 3] = b;
                    dirs.push(d.normalize());
                }
            }
        }
    }
    dirs
}

/// A mesh's triangles in the layout the tracer reads (object space).
fn layout_triangles(mesh: &scene::Mesh) -> Vec<Triangle> {
    let corner = |i: u32| {
        let p = mesh.positions[i as usize];
        [p.x, p.y, p.z, 0.0]
    };
    mesh.triangles
        .iter()
        .map(|t| Triangle {
            v0: corner(t[0]),
            v1: corner(t[1]),
            v2: corner(t[2]),
        })
        .collect()
}

/// World-space corners of every triangle of instance `i`, in f64.
fn world_triangles(level: &Level, i: usize) -> Vec<[DVec3; 3]> {
    let inst = &level.instances[i];
    let mesh = &level.meshes[inst.mesh];
    mesh.triangles
        .iter()
        .map(|t| {
            t.map(|v| {
                inst.world_from_object
                    .transform_point3(mesh.positions[v as usize].as_dvec3())
            })
        })
        .collect()
}

fn bits(p: DVec3) -> [u64; 3] {
    (p + DVec3::ZERO).to_array().map(f64::to_bits)
}

/// Every distinct vertex and `fractions` of the way along every distinct
/// edge of `triangles` (shared edges are listed once).
fn edge_targets(triangles: &[[DVec3; 3]], fractions: &[f64], vertices: bool) -> Vec<DVec3> {
    let mut seen_edges = HashSet::new();
    let mut seen_points = HashSet::new();
    let mut out = Vec::new();
    let mut push = |p: DVec3, out: &mut Vec<DVec3>| {
        if seen_points.insert(bits(p)) {
            out.push(p);
        }
    };
    for t in triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if vertices {
                push(a, &mut out);
            }
            let key = if bits(a) < bits(b) {
                (bits(a), bits(b))
            } else {
                (bits(b), bits(a))
            };
            if seen_edges.insert(key) {
                for &f in fractions {
                    push(a.lerp(b, f), &mut out);
                }
            }
        }
    }
    out
}

/// Rays that hit nothing in the flattened scene.
fn leaks_bvh(accel: &SceneAccel, rays: &[Ray], edge_tolerance: f32) -> usize {
    par_count(rays, |r| {
        closest_hit(&accel.flat, r, trace::NO_INSTANCE, edge_tolerance).is_none()
    })
}

/// Rays that hit none of `tris` with [`watertight`] (brute force).
fn leaks_watertight(tris: &[Triangle], rays: &[Ray]) -> usize {
    par_count(rays, |r| {
        !tris
            .iter()
            .any(|t| watertight(t, r.origin, r.dir, r.t_min, r.t_max).is_some())
    })
}

/// The level, its lights, its camera and its instances mapped by `m`, in f64.
fn transformed(level: &Level, cam: &Camera, m: DAffine3) -> (Level, Camera) {
    let mut out = level.clone();
    for inst in &mut out.instances {
        inst.world_from_object = m * inst.world_from_object;
    }
    for light in &mut out.lights {
        light.position = m.transform_point3(light.position);
    }
    out.camera = None;
    (out, cam.transformed(&m))
}

/// Renders `level` from `cam`, camera-relative (origin at the eye) or naive
/// (origin at the world origin).
fn render_from(
    level: &Level,
    cam: &Camera,
    s: &RenderSettings,
    camera_relative: bool,
) -> RgbaImage {
    let mut accel = build(level);
    if camera_relative {
        accel.set_origin(cam.eye);
    }
    render(&mut cpu, level, &accel, cam, s)
}

/// Every primary ray's colour over a `size`² grid, asserting each is finite.
/// Returns the colours (to compare two passes) and the count of pixels
/// whose ray entered a portal.
fn traced_colours(accel: &SceneAccel, frame: &Frame, what: &str) -> (Vec<Vec3>, usize) {
    let mut colours = Vec::new();
    let mut entered = 0;
    for y in 0..frame.height {
        for x in 0..frame.width {
            let (c, stats) = trace_path(&accel.flat, frame, primary_ray(frame, x, y, 0), |_| {});
            assert!(c.is_finite(), "{what}: pixel ({x}, {y}) has colour {c}");
            colours.push(c);
            entered += (stats.hops > 0) as usize;
        }
    }
    (colours, entered)
}

// ---------------------------------------------------------------------------
// 1. Watertightness

/// One closed mesh's probe: rays and how to count leaks.
struct Probe {
    name: &'static str,
    aimed: Vec<Ray>,
    grid: Vec<Ray>,
    accel: SceneAccel,
    /// World-space triangles for the watertight brute force (single meshes
    /// placed with the identity, so object space is world space).
    triangles: Option<Vec<Triangle>>,
}

fn single_mesh_probe(name: &'static str, model: &str, eye: impl Fn(&Level) -> DVec3) -> Probe {
    let level = level_from_text(&format!("{model} 0 0 0 0 0 0 1 1 1\n"));
    assert_eq!(level.instances[0].world_from_object, DAffine3::IDENTITY);
    let eye = eye(&level);
    let tris = world_triangles(&level, 0);
    let targets = edge_targets(&tris, &[0.1, 0.3, 0.5, 0.7, 0.9], true);
    Probe {
        name,
        aimed: targets.iter().map(|&t| aimed(eye, t)).collect(),
        grid: cube_grid(32)
            .into_iter()
            .map(|d| ray(eye.as_vec3(), d.as_vec3()))
            .collect(),
        accel: build(&level),
        triangles: Some(layout_triangles(&level.meshes[0])),
    }
}

/// Bounding-box centre of spot, checked to be inside: a +x ray from it
/// crosses the surface an odd number of times.
fn spot_interior(level: &Level) -> DVec3 {
    let (lo, hi) = level.bounds();
    let centre = (lo + hi) * 0.5;
    let tris = layout_triangles(&level.meshes[0]);
    for dir in [Vec3::X, Vec3::NEG_X, Vec3::new(0.3, 0.8, -0.5).normalize()] {
        let crossings = tris
            .iter()
            .filter(|t| watertight(t, centre.as_vec3(), dir, 0.0, f32::MAX).is_some())
            .count();
        println!(
            "spot: ray {dir} from the bounding-box centre {centre} crosses the surface {crossings} times"
        );
        assert!(
            crossings % 2 == 1,
            "spot's bounding-box centre is not inside ({crossings} crossings along {dir})"
        );
    }
    centre
}

fn room_probe() -> Probe {
    let level = level("scene0.txt");
    let eyes: Vec<DVec3> = scene0_interior_eyes()
        .into_iter()
        .map(scene::unity::point)
        .collect();
    // Every edge of every wall triangle: where two room planes meet, the
    // room's corners (edge ends) and each quad's own diagonal.
    let mut wall_tris = Vec::new();
    for (i, inst) in level.instances.iter().enumerate() {
        if level.mesh_names[inst.mesh].starts_with("plan") {
            wall_tris.extend(world_triangles(&level, i));
        }
    }
    let fractions: Vec<f64> = (0..=8).map(|k| k as f64 / 8.0).collect();
    let targets = edge_targets(&wall_tris, &fractions, false);
    let mut aimed_rays = Vec::new();
    let mut grid = Vec::new();
    let dirs = cube_grid(16);
    for &eye in &eyes {
        aimed_rays.extend(targets.iter().map(|&t| aimed(eye, t)));
        grid.extend(dirs.iter().map(|d| ray(eye.as_vec3(), d.as_vec3())));
    }
    println!(
        "room: {} interior eyes × {} targets on wall edges, corners and diagonals",
        eyes.len(),
        targets.len()
    );
    Probe {
        name: "scene0 room",
        aimed: aimed_rays,
        grid,
        accel: build(&level),
        triangles: None,
    }
}

#[test]
fn closed_meshes_do_not_leak_at_shared_edges_and_vertices() {
    let probes = [
        room_probe(),
        single_mesh_probe("sphere", "sphere", |_| DVec3::ZERO),
        single_mesh_probe("spot", "spot", spot_interior),
    ];
    println!("rays that slip through a closed mesh (no hit):");
    println!(
        "{:<12} {:<7} {:>8} {:>10} {:>14} {:>11}",
        "mesh", "rays", "count", "exact MT", "default 1e-5", "watertight"
    );
    let mut default_leaks = 0;
    for p in &probes {
        for (kind, rays) in [("aimed", &p.aimed), ("grid", &p.grid)] {
            let exact = leaks_bvh(&p.accel, rays, 0.0);
            let default = leaks_bvh(&p.accel, rays, default_tolerance());
            let wt = p
                .triangles
                .as_ref()
                .map_or("-".to_string(), |t| leaks_watertight(t, rays).to_string());
            println!(
                "{:<12} {:<7} {:>8} {:>10} {:>14} {:>11}",
                p.name,
                kind,
                rays.len(),
                exact,
                default,
                wt
            );
            default_leaks += default;
        }
    }
    assert_eq!(
        default_leaks, 0,
        "the engine's default (Möller–Trumbore, edge tolerance 1e-5, padded boxes) leaks"
    );
}

#[test]
fn watertight_agrees_with_moller_trumbore_inside_triangles() {
    // A sanity check of the measuring stick: away from edges both tests
    // report the same hit.
    let tri = Triangle {
        v0: [-1.0, -1.0, 2.0, 0.0],
        v1: [1.5, -0.5, 2.5, 0.0],
        v2: [0.0, 1.0, 1.5, 0.0],
    };
    let origin = Vec3::new(0.1, -0.2, -1.0);
    let mut worst = 0.0f32;
    for (u, v) in [(0.2, 0.3), (0.6, 0.1), (0.1, 0.7), (0.33, 0.33)] {
        let p = Vec3::from_slice(&tri.v0[..3]) * (1.0 - u - v)
            + Vec3::from_slice(&tri.v1[..3]) * u
            + Vec3::from_slice(&tri.v2[..3]) * v;
        for dir in [p - origin, origin - p] {
            let dir = dir.normalize();
            let mt = trace::intersect::moller_trumbore(&tri, origin, dir, 0.0, f32::MAX, 0.0);
            let wt = watertight(&tri, origin, dir, 0.0, f32::MAX);
            assert_eq!(mt.is_some(), wt.is_some(), "({u}, {v}) along {dir}");
            if let (Some(a), Some(b)) = (mt, wt) {
                worst = worst
                    .max((a.t - b.t).abs() / a.t)
                    .max((a.u - b.u).abs())
                    .max((a.v - b.v).abs());
            }
        }
    }
    println!("watertight vs Möller–Trumbore inside triangles: largest difference {worst:e}");
    assert!(worst < 1e-5);
}

// ---------------------------------------------------------------------------
// 2. Far from the origin

fn scene0_colour() -> (Level, Camera) {
    let level = level("scene0-colour.txt");
    let cam = Camera::from_spec(&level.start_camera());
    (level, cam)
}

#[test]
fn far_from_the_origin_camera_relative_keeps_the_picture() {
    let (level, cam) = scene0_colour();
    let s = settings(160, 90);
    let reference = render_from(&level, &cam, &s, false);
    let dir = DVec3::new(1.0, 0.5, 0.7).normalize();
    println!(
        "scene0-colour moved by offset × (1, 0.5, 0.7)/|·|, 160×90, against the untranslated render:"
    );
    println!(
        "{:>8} | {:>22} | {:>22}",
        "offset", "camera-relative", "naive (origin 0)"
    );
    println!(
        "{:>8} | {:>13} {:>8} | {:>13} {:>8}",
        "", "differing", "max Δ", "differing", "max Δ"
    );
    let mut naive_breaks = None;
    let mut relative_breaks = None;
    for exp in [3, 4, 5, 6, 7, 9, 12, 15] {
        let offset = 10f64.powi(exp);
        let (moved, moved_cam) =
            transformed(&level, &cam, DAffine3::from_translation(dir * offset));
        let rel = diff(
            &reference,
            &render_from(&moved, &moved_cam, &s, true),
            PARITY_THRESHOLD,
        );
        let naive = diff(
            &reference,
            &render_from(&moved, &moved_cam, &s, false),
            PARITY_THRESHOLD,
        );
        println!(
            "{:>8} | {:>12.4}% {:>8} | {:>12.4}% {:>8}",
            format!("1e{exp}"),
            rel.differing_fraction() * 100.0,
            rel.max_delta,
            naive.differing_fraction() * 100.0,
            naive.max_delta
        );
        if !naive.within(PARITY_FRACTION) && naive_breaks.is_none() {
            naive_breaks = Some(exp);
        }
        if !rel.within(PARITY_FRACTION) && relative_breaks.is_none() {
            relative_breaks = Some(exp);
        }
        if exp <= 7 {
            assert!(
                rel.within(PARITY_FRACTION),
                "camera-relative rendering breaks at offset 1e{exp}: {rel:?}"
            );
        }
    }
    let show = |e: Option<i32>| e.map_or("never (up to 1e15)".to_string(), |e| format!("1e{e}"));
    println!(
        "naive breaks at {}, camera-relative at {}",
        show(naive_breaks),
        show(relative_breaks)
    );
    // The comparison must be able to see the failure it guards against.
    assert!(
        naive_breaks.is_some_and(|e| e <= 7),
        "naive rendering never broke: the check cannot tell the policies apart"
    );
}

// ---------------------------------------------------------------------------
// 3. Scale

#[test]
fn scaled_scene_renders_the_same_picture() {
    let (level, cam) = scene0_colour();
    let s = settings(160, 90);
    let reference = render_from(&level, &cam, &s, false);
    println!("scene0-colour scaled about the origin, 160×90, against scale 1:");
    let mut failures = Vec::new();
    for scale in [1e-4, 1e4] {
        let (scaled, scaled_cam) =
            transformed(&level, &cam, DAffine3::from_scale(DVec3::splat(scale)));
        let d = diff(
            &reference,
            &render_from(&scaled, &scaled_cam, &s, false),
            PARITY_THRESHOLD,
        );
        println!(
            "  scale {scale:e}: {:.4}% of pixels differ by > 2/255, max Δ {}",
            d.differing_fraction() * 100.0,
            d.max_delta
        );
        if !d.within(PARITY_FRACTION) {
            failures.push((scale, d));
        }
    }
    assert!(
        failures.is_empty(),
        "scale changes the picture: {failures:?}"
    );
}

// ---------------------------------------------------------------------------
// 4. Grazing rays

/// Half-size of the big floor (planeup is 2×2, scaled by this).
const FLOOR_HALF: f64 = 1e5;
const FOG: Vec3 = Vec3::new(0.2, 0.3, 0.4);

fn grazing_level(portal: bool) -> Level {
    let header = "% Fog: 0.2 0.3 0.4\n% Light: 0 10 0 1 1 1\n% Ambient: 0.1\n";
    if portal {
        // A half turn about X sends what goes down into a up out of b,
        // into the fog.
        level_from_text(&format!(
            "{header}% Link: a b 180,0,0\n\
             planeup 0 0 0 0 0 0 {FLOOR_HALF} 1 {FLOOR_HALF} portal=true name=a\n\
             planeup 0 1000 0 0 0 0 {FLOOR_HALF} 1 {FLOOR_HALF} portal=true name=b\n"
        ))
    } else {
        level_from_text(&format!(
            "{header}planeup 0 0 0 0 0 0 {FLOOR_HALF} 1 {FLOOR_HALF} albedo=0.7,0.7,0.7\n"
        ))
    }
}

#[test]
fn grazing_rays_hit_where_the_plane_is_and_miss_cleanly_beyond() {
    let h = 0.5;
    let eye = DVec3::new(0.0, h, 0.0);
    let across = DVec3::new(1.0, 0.0, 0.37).normalize();
    // Distance along `across` to the floor's edge.
    let edge = FLOOR_HALF / across.x.abs().max(across.z.abs());
    println!("grazing rays from height {h} toward {across}, floor edge at {edge:.0}:");
    println!(
        "{:>6} {:>10} {:>9} | {:>12} {:>10} | {:>11} {:>5}",
        "θ", "h/tanθ", "expect", "floor t", "rel. err", "portal hit", "hops"
    );
    for (name, portal) in [("floor", false), ("portal", true)] {
        let level = grazing_level(portal);
        let accel = build(&level);
        let s = settings(1, 1);
        let frame = world::frame(
            &level,
            &Camera::look_at(eye, eye + across, 60.0),
            &s,
            DVec3::ZERO,
        );
        for exp in 1..=7 {
            let theta = 10f64.powi(-exp);
            let d = across * theta.cos() - DVec3::Y * theta.sin();
            let r = ray(eye.as_vec3(), d.as_vec3().normalize());
            let reach = h / theta.tan();
            let expect_hit = reach < 0.5 * edge;
            let expect_miss = reach > 2.0 * edge;
            let hit = closest_hit(&accel.flat, &r, trace::NO_INSTANCE, frame.edge_tolerance);
            let (colour, stats) = trace_path(&accel.flat, &frame, r, |_| {});
            let want_t = h / theta.sin();
            let err = hit.map(|h| (h.t as f64 - want_t).abs() / want_t);
            println!(
                "{:>6} {:>10.3e} {:>9} | {:>12} {:>10} | {:>11} {:>5}   ({name})",
                format!("1e-{exp}"),
                reach,
                if expect_hit {
                    "hit"
                } else if expect_miss {
                    "miss"
                } else {
                    "either"
                },
                hit.map_or("-".into(), |h| format!("{:.6e}", h.t)),
                err.map_or("-".into(), |e| format!("{e:.1e}")),
                if portal {
                    (stats.hops > 0).to_string()
                } else {
                    "-".into()
                },
                stats.hops
            );
            assert!(colour.is_finite(), "{name} θ = {theta}: colour {colour}");
            if expect_hit {
                let e = err.unwrap_or_else(|| panic!("{name} θ = {theta}: no hit at {reach}"));
                assert!(e < 1e-3, "{name} θ = {theta}: t off by {e:e}");
                if portal {
                    assert_eq!(stats.hops, 1, "θ = {theta}: the ray enters a once");
                    assert_eq!(colour, FOG, "θ = {theta}: b sends it up into the fog");
                }
            }
            if expect_miss {
                assert!(
                    hit.is_none(),
                    "{name} θ = {theta}: hit {hit:?} beyond the edge"
                );
                assert_eq!(colour, FOG, "{name} θ = {theta}: a miss shows the fog");
            }
        }
    }
}

/// Pixels whose colour differs from each of its 4 neighbours by more than
/// `threshold` in some channel.
fn speckle(img: &RgbaImage, threshold: u8) -> usize {
    let (w, h) = img.dimensions();
    let differs =
        |a: &image::Rgba<u8>, b: &image::Rgba<u8>| (0..3).any(|c| a[c].abs_diff(b[c]) > threshold);
    let mut count = 0;
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            let p = img.get_pixel(x, y);
            if [(x - 1, y), (x + 1, y), (x, y - 1), (x, y + 1)]
                .iter()
                .all(|&(nx, ny)| differs(p, img.get_pixel(nx, ny)))
            {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn grazing_view_has_no_speckle() {
    // The big floor plus a few boxes, seen from height 1 through a 5° field
    // of view: the rows next to the horizon meet the floor at angles of
    // about 5e-4 rad, thousands of units away.
    let level = level_from_text(&format!(
        "% Fog: 0.2 0.3 0.4\n% Light: 30 10 -10 1 1 1\n% Ambient: 0.1\n\
         planeup 0 0 0 0 0 0 {FLOOR_HALF} 1 {FLOOR_HALF} albedo=0.7,0.7,0.7\n\
         cube 200 3 -70 0 20 0 3 3 3 albedo=0.9,0.3,0.1\n\
         cube 500 5 -200 0 45 0 5 5 5 albedo=0.1,0.6,0.9\n\
         cube 1200 10 -420 0 10 0 10 10 10 albedo=0.3,0.9,0.3\n"
    ));
    let eye = DVec3::new(0.0, 1.0, 0.0);
    let cam = Camera::look_at(eye, eye + DVec3::new(1.0, 0.0, -0.37), 5.0);
    let img = render_from(&level, &cam, &settings(160, 90), true);
    let count = speckle(&img, 24);
    let fraction = count as f64 / (160.0 * 90.0);
    println!(
        "grazing view (height 1, fov 5°, 160×90): {count} speckle pixels ({:.3}%)",
        fraction * 100.0
    );
    // A plane under one point light shades smoothly and the boxes cover
    // many pixels each, so a clean render has no pixel unlike all four
    // neighbours; rounding noise at grazing angles would scatter them over
    // the far floor. 0.5% allows a few at box corners.
    assert!(fraction < 0.005, "{count} speckle pixels");
}

// ---------------------------------------------------------------------------
// 5. Many hops

#[test]
fn portal_hops_drift_boundedly() {
    let mut level = level("corridor.txt");
    level.terminal = SENTINEL;
    let accel = build(&level);
    const HOPS: usize = 128;
    let s = RenderSettings {
        max_hops: HOPS as u32,
        ..settings(1, 1)
    };
    let cam = Camera::from_spec(&level.start_camera());
    let frame = world::frame(&level, &cam, &s, DVec3::ZERO);
    // Nearly straight down the corridor: after 128 × 10 units the ray is
    // 0.38 right and 0.13 up, clear of the walls (±1) and the box (y < -0.5).
    let dir = scene::unity::point([3e-4, 1e-4, 1.0]).normalize();
    let start = ray(cam.eye.as_vec3(), dir.as_vec3());
    let mut segments = Vec::new();
    let (colour, stats) = trace_path(&accel.flat, &frame, start, |r| segments.push(*r));
    assert_eq!(stats.hops as usize, HOPS, "the ray touched a wall");
    assert_eq!(colour, SENTINEL);

    // The same path in f64: ray-plane intersection with each portal's
    // plane (object z = 0, |x|, |y| ≤ 1), then M = X_exit · R · X_entry⁻¹.
    let link = &level.links[0];
    let x = |i: usize| level.instances[i].world_from_object;
    let m_of = |entry: usize| {
        if entry == link.a {
            (
                x(link.b) * DAffine3::from_mat3(link.rotation) * x(link.a).inverse(),
                link.b,
            )
        } else {
            (
                x(link.a) * DAffine3::from_mat3(link.rotation.inverse()) * x(link.b).inverse(),
                link.a,
            )
        }
    };
    let mut o = start.origin.as_dvec3();
    let mut d = start.dir.as_dvec3();
    let mut skip = usize::MAX;
    let mut exact = vec![(o, d)];
    for _ in 0..HOPS {
        let mut best: Option<(f64, usize)> = None;
        for p in [link.a, link.b] {
            if p == skip {
                continue;
            }
            let inv = x(p).inverse();
            let (oo, od) = (inv.transform_point3(o), inv.transform_vector3(d));
            let t = -oo.z / od.z;
            let q = oo + od * t;
            if t > 0.0 && q.x.abs() <= 1.0 && q.y.abs() <= 1.0 && best.is_none_or(|(bt, _)| t < bt)
            {
                best = Some((t, p));
            }
        }
        let (t, entry) = best.expect("the f64 path meets a portal");
        let (m, exit) = m_of(entry);
        o = m.transform_point3(o + d * t);
        d = m.transform_vector3(d).normalize();
        skip = exit;
        exact.push((o, d));
    }
    assert_eq!(segments.len(), HOPS + 1);

    let drift = |k: usize| {
        let (o, d) = exact[k];
        let r = &segments[k];
        let dir = r.dir.as_dvec3().normalize();
        (
            (r.origin.as_dvec3() - o).length(),
            dir.cross(d).length().atan2(dir.dot(d)),
        )
    };
    println!("drift of the f32 path from the f64 path down the corridor:");
    println!("{:>5} {:>12} {:>12}", "hops", "|Δorigin|", "angle (rad)");
    for k in [1, 2, 4, 8, 16, 32, 64, 128] {
        let (dp, da) = drift(k);
        println!("{k:>5} {dp:>12.3e} {da:>12.3e}");
    }
    // A linear envelope that reaches 1e-3 units at 128 hops, checked at
    // every hop (errors may accumulate per hop, not compound).
    let per_hop = 1e-3 / HOPS as f64;
    for k in 1..=HOPS {
        let (dp, da) = drift(k);
        assert!(
            dp <= per_hop * k as f64,
            "origin drift {dp:e} after {k} hops"
        );
        assert!(
            da <= 1e-6 * k as f64,
            "direction drift {da:e} rad after {k} hops"
        );
    }
}

// ---------------------------------------------------------------------------
// 6. Scaled and rotated links

/// A level-file position for an engine point.
fn unity_text(p: DVec3) -> String {
    let u = scene::unity::point(p.to_array()); // negating z is its own inverse
    format!("{} {} {}", u.x, u.y, u.z)
}

#[test]
fn view_through_a_scaled_rotated_link_equals_the_moved_camera_view() {
    let (rot_a, rot_b) = ([12.0, 37.0, -8.0], [-25.0, 141.0, 17.0]);
    let (pos_a, pos_b) = ([0.0, 0.0, 0.0], [60.0, 15.0, -40.0]);
    let x_a = scene::unity::world_from_object(pos_a, rot_a, [1.0; 3]);
    let x_b = scene::unity::world_from_object(pos_b, rot_b, [10.0; 3]);
    // Everything the portal shows stands in front of b (object -z, where a
    // doorway sends rays), in b's frame, so the 10× scale applies to it too;
    // a back wall closes the view. Nothing is behind b, where the moved
    // camera stands.
    let at_b = |x: f64, y: f64, z: f64| unity_text(x_b.transform_point3(DVec3::new(x, y, z)));
    let [bx, by, bz] = rot_b;
    let objects = format!(
        "cube {} 0 0 0 3 3 3 albedo=0.9,0.3,0.1\n\
         sphere {} 0 0 0 4 4 4 albedo=0.1,0.6,0.9\n\
         pyramid5faces {} 0 30 0 3 3 3 albedo=0.3,0.9,0.3\n\
         planeback {} {bx} {by} {bz} 50 50 1 albedo=0.7,0.7,0.7\n",
        at_b(0.4, 0.1, -2.5),
        at_b(-0.5, -0.3, -4.0),
        at_b(0.1, 0.5, -5.5),
        at_b(0.0, 0.0, -8.0),
    );
    let lights = format!(
        "% Light: {} 0.8 0.8 0.8\n% Light: {} 0.5 0.5 0.5\n% Ambient: 0.15\n",
        at_b(0.5, 1.5, -1.5),
        at_b(-1.0, 0.5, -4.0)
    );
    let [ax, ay, az] = rot_a;
    let portals = format!(
        "% Link: a b doorway\n\
         planeforward {} {ax} {ay} {az} 1 1 1 portal=true name=a\n\
         planeforward {} {bx} {by} {bz} 10 10 10 portal=true name=b\n",
        unity_text(DVec3::from_array(pos_a) * DVec3::new(1.0, 1.0, -1.0)),
        unity_text(DVec3::from_array(pos_b) * DVec3::new(1.0, 1.0, -1.0)),
    );
    let portal_level = level_from_text(&format!("{lights}{objects}{portals}"));
    let direct_level = level_from_text(&format!("{lights}{objects}"));
    let link = &portal_level.links[0];
    assert_eq!(portal_level.instances[link.a].world_from_object, x_a);
    let m = x_b * DAffine3::from_mat3(link.rotation) * x_a.inverse();
    let scale = m.matrix3.determinant().cbrt();
    assert!((scale - 10.0).abs() < 1e-9, "M scales by {scale}");

    // In front of a (object -z), looking at it.
    let cam = Camera::look_at(
        x_a.transform_point3(DVec3::new(0.25, 0.15, -3.0)),
        x_a.transform_point3(DVec3::ZERO),
        50.0,
    );
    let s = settings(160, 120);
    let accel = build(&portal_level);
    let through = render(&mut cpu, &portal_level, &accel, &cam, &s);
    let moved = cam.transformed(&m);
    let direct = render(&mut cpu, &direct_level, &build(&direct_level), &moved, &s);

    let frame = world::frame(&portal_level, &cam, &s, DVec3::ZERO);
    let (mut portal_pixels, mut bad, mut second_hops, mut background) = (0, 0, 0, 0);
    for y in 0..s.height {
        for x in 0..s.width {
            let mut exit_hits = Vec::new();
            let (_, stats) = trace_path(&accel.flat, &frame, primary_ray(&frame, x, y, 0), |r| {
                exit_hits.push(*r)
            });
            second_hops += (stats.hops > 1) as usize;
            if stats.hops == 0 {
                continue;
            }
            portal_pixels += 1;
            // Every continued ray must land on something (not the fog).
            let r = exit_hits[1];
            if closest_hit(&accel.flat, &r, link.b as u32, frame.edge_tolerance).is_none() {
                background += 1;
            }
            let (p, q) = (through.get_pixel(x, y), direct.get_pixel(x, y));
            bad += (0..3).any(|c| p[c].abs_diff(q[c]) > 2) as usize;
        }
    }
    println!(
        "10× scaled, rotated link: {bad} of {portal_pixels} portal pixels differ by > 2/255 \
         ({:.3}%), {second_hops} pixels pass a second portal, {background} see the fog",
        bad as f64 * 100.0 / portal_pixels.max(1) as f64
    );
    assert!(
        portal_pixels > 2000,
        "the portal covers only {portal_pixels} pixels"
    );
    assert_eq!(
        second_hops, 0,
        "through-portal rays reach the entry portal again"
    );
    assert_eq!(background, 0, "the back wall should close the exit view");
    // Same tolerance as through_portal_equivalence: 0.5% of portal pixels.
    assert!(
        bad * 200 <= portal_pixels,
        "{bad} of {portal_pixels} portal pixels differ"
    );
}

// ---------------------------------------------------------------------------
// 7. Degenerate input

/// A scratch folder for model files, removed afterwards.
struct Scratch(PathBuf);

impl Scratch {
    fn new(tag: &str) -> Scratch {
        let dir =
            std::env::temp_dir().join(format!("raygate-stability-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Renders `level` over a 64×64 grid from its start camera and from a fixed
/// one, asserting finite colours, and returns how many grid rays hit.
fn finite_render(level: &Level, what: &str) -> usize {
    let accel = build(level);
    let s = settings(64, 64);
    let mut hits = 0;
    for cam in [
        Camera::from_spec(&level.start_camera()),
        Camera::look_at(DVec3::new(0.2, 0.3, 3.0), DVec3::ZERO, 60.0),
    ] {
        let frame = world::frame(level, &cam, &s, accel.origin());
        let (colours, _) = traced_colours(&accel, &frame, what);
        hits += colours.iter().filter(|&&c| c != level.fog.colour).count();
    }
    hits
}

#[test]
fn degenerate_models_load_or_fail_clearly_and_render_finite_colours() {
    let tmp = Scratch::new("degenerate");
    let models: [(&str, &str, Option<usize>); 6] = [
        // name, OBJ text, expected dropped count (None: must fail to load)
        (
            "zeroarea",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nv 0 0 0\n\
             f 1 2 3\nf 1 2 4\nf 1 1 2\nf 1 5 2\n",
            Some(3),
        ),
        (
            "needles",
            "v 0 0 0\nv 1 0 0\nv 0.5 1e-6 0\nv 0 0 1e-7\nv 0 1 0\n\
             f 1 2 3\nf 1 4 5\nf 1 2 5\n",
            Some(0),
        ),
        (
            "duplicates",
            "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv 1 1 0\nv -1 -1 0\n\
             f 1 2 3\nf 6 5 4\nf 1 2 3\n",
            Some(0),
        ),
        ("single", "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n", Some(0)),
        (
            "huge",
            "v 1e30 0 0\nv -1e30 1 0\nv 0 0 1e30\nv 0 -1e30 0\nv 0 1 0\nv 1 0 0\n\
             f 1 2 3\nf 1 5 6\nf 4 5 6\n",
            Some(1),
        ),
        ("nan", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", None),
    ];
    println!("degenerate models:");
    let mut loaded = Vec::new();
    for (name, text, dropped) in models {
        let path = tmp.write(&format!("{name}.obj"), text);
        let result = Level::parse(
            &format!("{name} 0 0 0 0 0 0 1 1 1\n"),
            "degenerate-test",
            &tmp.0,
        );
        match (result, scene::Mesh::load_with_stats(&path)) {
            (Ok(level), Ok((mesh, stats))) => {
                let hits = finite_render(&level, name);
                println!(
                    "  {name:<10} loads: {} of {} triangles kept ({} dropped); {hits} of 8192 grid rays hit",
                    mesh.triangles.len(),
                    stats.source_triangles,
                    stats.dropped_degenerate
                );
                if let Some(want) = dropped {
                    assert_eq!(stats.dropped_degenerate, want, "{name}");
                }
                loaded.push(name);
            }
            (Err(e), Err(mesh_err)) => {
                let message = e.to_string();
                println!("  {name:<10} fails: {message}");
                assert!(
                    message.contains(&format!("{name}.obj")),
                    "the error names the file: {message} ({mesh_err})"
                );
            }
            (level, mesh) => {
                panic!("{name}: the level and the loader disagree: {level:?} vs {mesh:?}")
            }
        }
    }
    assert!(loaded.contains(&"single") && loaded.contains(&"huge"));

    // Everything that loads in one level, two degenerate meshes as linked
    // portals, with an explicit light and camera.
    let mut text = String::from("% Light: 0 3 3 1 1 1\n% Camera: 0.2 0.3 -3 0 0 0\n% Link: a b\n");
    for (i, name) in loaded.iter().enumerate() {
        let portal = match *name {
            "needles" => " portal=true name=a",
            "single" => " portal=true name=b",
            _ => "",
        };
        text += &format!(
            "{name} {} 0 0 0 {} 0 1 1 1{portal}\n",
            i as f64 * 0.5 - 1.0,
            i * 20
        );
    }
    let level = Level::parse(&text, "degenerate-all", &tmp.0).unwrap_or_else(|e| panic!("{e}"));
    let hits = finite_render(&level, "all");
    println!("  all loadable models together, two as portals: {hits} of 8192 grid rays hit");
}

#[test]
fn levels_with_nothing_to_hit_render_the_fog() {
    // A model with vertices but no faces loads as an empty mesh; a level
    // of only such instances (or of none) has an empty top level.
    let tmp = Scratch::new("empty");
    let path = tmp.write("empty.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    let (mesh, stats) = scene::Mesh::load_with_stats(&path).unwrap_or_else(|e| panic!("{e}"));
    assert!(mesh.triangles.is_empty());
    println!(
        "empty model: {} source triangles, {} kept",
        stats.source_triangles,
        mesh.triangles.len()
    );
    let level = Level::parse(
        "% Fog: 0.2 0.3 0.4\nempty 0 0 0 0 0 0 1 1 1\n",
        "empty-test",
        &tmp.0,
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let hits = finite_render(&level, "an empty mesh");
    println!("  level with an empty mesh: {hits} of 8192 grid rays hit");
    assert_eq!(hits, 0, "an empty mesh: something was hit");
    // A level without any model line is refused with a clear error.
    let err = Level::parse("% Fog: 0.2 0.3 0.4\n", "empty-test", &tmp.0)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("empty-test:1") && err.contains("no instances"),
        "{err}"
    );
}

// ---------------------------------------------------------------------------
// 8. Camera at the surface

/// A flat portal a (2×2 scaled to 4×4, in the plane engine z = 0, front
/// toward -z) linked to b, with things to see beyond both.
fn surface_level(rotation_a: [f64; 3]) -> Level {
    let [rx, ry, rz] = rotation_a;
    level_from_text(&format!(
        "% Light: 0 5 0 1 1 1\n% Ambient: 0.2\n% Fog: 0.1 0.1 0.1\n% Link: a b doorway\n\
         planeforward 0 0 0 {rx} {ry} {rz} 2 2 1 portal=true name=a\n\
         planeforward 20 0 0 0 0 0 2 2 1 portal=true name=b\n\
         cube 20 0 4 0 0 0 1 1 1 albedo=1,0.2,0.2\n\
         sphere 20 0 -4 0 0 0 1 1 1 albedo=0.2,1,0.2\n\
         cube 0 0 5 0 0 0 1 1 1 albedo=0.2,0.2,1\n\
         pyramid5faces 0 0 -5 0 0 0 1 1 1 albedo=1,1,0.2\n\
         planeup 10 -3 0 0 0 0 30 1 30\n"
    ))
}

/// Renders 64×64 from `eye` (object space of portal a) looking along
/// `look` (a's object space) twice, checks the two agree bit for bit and
/// every colour is finite, and returns the fraction of pixels entering a.
fn surface_case(level: &Level, eye: DVec3, look: DVec3, what: &str) -> f64 {
    let x_a = level.instances[level.links[0].a].world_from_object;
    let eye = x_a.transform_point3(eye);
    let forward = x_a.transform_vector3(look).normalize();
    let cam = Camera::look_at(eye, eye + forward, 90.0);
    let accel = build(level);
    let s = settings(64, 64);
    let frame = world::frame(level, &cam, &s, accel.origin());
    let (first, stats) = trace::render(&accel.flat, &frame);
    let (second, _) = trace::render(&accel.flat, &frame);
    assert_eq!(
        first.as_raw(),
        second.as_raw(),
        "{what}: two renders differ"
    );
    let (colours, entered) = traced_colours(&accel, &frame, what);
    let (again, _) = traced_colours(&accel, &frame, what);
    assert_eq!(colours, again, "{what}: two traces differ");
    assert_eq!(entered as u64, stats.portal_pixels);
    entered as f64 / (64.0 * 64.0)
}

#[test]
fn camera_on_a_portal_surface_is_defined() {
    let level = surface_level([0.0; 3]);
    // a's object frame: the plane z = 0, |x|, |y| ≤ 1 (scaled by 2 in the
    // world); front at -z. Looking +z from the front (or -z from behind)
    // looks through the plane.
    let (into_from_front, into_from_back) = (DVec3::Z, DVec3::NEG_Z);
    // a's z scale is 1, so object and world offsets agree.
    let e = 1e-4;
    let inside = DVec3::new(0.15, 0.1, 0.0);
    let edge = DVec3::new(1.0, 0.1, 0.0);
    // (case, eye, look, expected fraction range)
    let cases = [
        ("on the plane, looking +z", inside, DVec3::Z, (0.0, 0.0)),
        ("on the plane, looking -z", inside, DVec3::NEG_Z, (0.0, 0.0)),
        (
            "1e-4 in front, looking in",
            inside - DVec3::Z * e,
            into_from_front,
            (0.99, 1.0),
        ),
        (
            "1e-4 in front, looking away",
            inside - DVec3::Z * e,
            into_from_back,
            (0.0, 0.0),
        ),
        (
            "1e-4 behind, looking in",
            inside + DVec3::Z * e,
            into_from_back,
            (0.99, 1.0),
        ),
        (
            "1e-4 behind, looking away",
            inside + DVec3::Z * e,
            into_from_front,
            (0.0, 0.0),
        ),
        // Half the view, plus the strip the edge tolerance adds: u + v ≤
        // 1 + 1e-5 on a triangle with legs 2 (object) widens a by 2e-5
        // object = 4e-5 world units, which seen from 1e-4 away at fov 90°
        // is 0.4 of the half-width: 45 of 64 columns, 70.3%.
        (
            "on the edge, in front",
            edge - DVec3::Z * e,
            into_from_front,
            (0.68, 0.72),
        ),
        (
            "on the edge, behind",
            edge + DVec3::Z * e,
            into_from_back,
            (0.68, 0.72),
        ),
        (
            "on the edge, on the plane",
            edge,
            into_from_front,
            (0.0, 0.0),
        ),
    ];
    println!("camera at portal a's surface, 64×64, fov 90°: fraction of pixels entering a");
    for (what, eye, look, (lo, hi)) in cases {
        let f = surface_case(&level, eye, look, what);
        println!("  {what:<30} {:>7.3}%", f * 100.0);
        assert!(
            (lo..=hi).contains(&f),
            "{what}: {f} of pixels enter, expected {lo}..={hi}"
        );
    }
    // Not asserted: a rotated portal, eye on its plane in f64. Rounding the
    // eye and the transform to f32 leaves it on the plane or a hair off
    // it, and the outcome is whichever side that hair is on.
    for rotation in [[0.0, 30.0, 0.0], [20.0, 30.0, 10.0]] {
        let level = surface_level(rotation);
        let mut outcomes = [0usize; 3]; // none enter, all enter, some
        for i in 0..4 {
            for j in 0..4 {
                let eye = DVec3::new(-0.8 + 0.53 * i as f64, -0.7 + 0.47 * j as f64, 0.0);
                for look in [DVec3::Z, DVec3::NEG_Z] {
                    let f = surface_case(&level, eye, look, "rotated, on the plane");
                    outcomes[if f == 0.0 {
                        0
                    } else if f == 1.0 {
                        1
                    } else {
                        2
                    }] += 1;
                }
            }
        }
        println!(
            "  rotated {rotation:?}, 16 eyes on the plane × 2 directions (not asserted): \
             {} see past it, {} enter fully, {} partly",
            outcomes[0], outcomes[1], outcomes[2]
        );
    }
}
