//! Level format: the seed's scene0 verbatim, the extensions, every error
//! case and the default light and camera rules.

use std::path::{Path, PathBuf};

use glam::{DMat3, DVec3, Vec3};
use scene::level::{LevelErrorKind, MAX_LIGHTS};
use scene::{Level, LevelError, PortalLink, unity};

fn levels() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels")
}

fn load(name: &str) -> Level {
    Level::load(&levels().join(name)).unwrap_or_else(|e| panic!("{e}"))
}

fn parse(text: &str) -> Result<Level, LevelError> {
    Level::parse(text, "t.txt", &levels().join("models"))
}

fn ok(text: &str) -> Level {
    parse(text).unwrap_or_else(|e| panic!("{e}"))
}

/// Parsing fails at `line:column` with a message containing `needle`.
#[track_caller]
fn fails(text: &str, line: usize, column: usize, needle: &str) -> LevelError {
    let e = parse(text)
        .err()
        .unwrap_or_else(|| panic!("parsed: {text}"));
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("t.txt:{line}:{column}: ")),
        "{msg}"
    );
    assert!(msg.contains(needle), "{msg} lacks {needle}");
    assert!(msg.contains("expected"), "{msg}");
    e
}

const CUBE: &str = "cube 0 0 0 0 0 0 1 1 1";
const PORTAL: &str = "portalsphere 0 0 0 0 0 0 1 1 1";

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-9
}

/// Level (Unity) coordinates of an engine point.
fn level_coords(p: DVec3) -> DVec3 {
    DVec3::new(p.x, p.y, -p.z)
}

/// Instance `i`'s world AABB in level coordinates.
fn level_aabb(level: &Level, i: usize) -> (DVec3, DVec3) {
    let inst = &level.instances[i];
    let points = level.meshes[inst.mesh]
        .positions
        .iter()
        .map(|p| level_coords(inst.world_from_object.transform_point3(p.as_dvec3())));
    points.fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p), hi.max(p))
    })
}

fn triangles(level: &Level, i: usize) -> Vec<[DVec3; 3]> {
    let inst = &level.instances[i];
    let mesh = &level.meshes[inst.mesh];
    let x = inst.world_from_object;
    mesh.triangles
        .iter()
        .map(|t| t.map(|k| x.transform_point3(mesh.positions[k as usize].as_dvec3())))
        .collect()
}

/// Point-triangle distance, written independently of the library's.
fn distance(p: DVec3, [a, b, c]: [DVec3; 3]) -> f64 {
    let n = (b - a).cross(c - a).normalize();
    let d = (p - a).dot(n);
    let q = p - n * d;
    let inside = [(a, b), (b, c), (c, a)]
        .iter()
        .all(|&(u, v)| (v - u).cross(q - u).dot(n) >= 0.0);
    if inside {
        return d.abs();
    }
    let segment = |u: DVec3, v: DVec3| {
        let t = ((p - u).dot(v - u) / (v - u).length_squared()).clamp(0.0, 1.0);
        (u + (v - u) * t - p).length()
    };
    segment(a, b).min(segment(b, c)).min(segment(c, a))
}

fn hits(origin: DVec3, dir: DVec3, [a, b, c]: [DVec3; 3]) -> bool {
    let (e1, e2) = (b - a, c - a);
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return false;
    }
    let s = origin - a;
    let u = s.dot(p) / det;
    let q = s.cross(e1);
    let v = dir.dot(q) / det;
    let t = e2.dot(q) / det;
    let eps = 1e-9;
    u >= -eps && v >= -eps && u + v <= 1.0 + eps && t > eps
}

/// xorshift64*, so the fuzz inputs are the same on every run.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn scene0_verbatim() {
    let level = load("scene0.txt");
    assert_eq!(level.name, "scene0");
    assert_eq!(level.instances.len(), 16);
    assert_eq!(level.meshes.len(), 10, "{:?}", level.mesh_names);
    let portals: Vec<usize> = (0..16).filter(|&i| level.instances[i].is_portal).collect();
    assert_eq!(portals, [14, 15]);
    assert_eq!(level.links.len(), 1);
    let link = &level.links[0];
    assert_eq!((link.a, link.b), (14, 15));
    assert_eq!(link.rotation, PortalLink::doorway_rotation());
    assert_eq!(level.instances[4].line, 9);
    assert_eq!(level.mesh_names[level.instances[13].mesh], "plannedown");
    assert!(
        level
            .instances
            .iter()
            .all(|i| i.albedo == Vec3::splat(0.8) && i.tint == 0.0)
    );
    assert_eq!(level.lights, [level.default_light()]);
    assert_eq!(level.ambient, 0.1);
    assert_eq!(level.fog.colour, Vec3::ZERO);
    assert_eq!(level.fog.per_hop, 0.0);
    assert_eq!(level.terminal, Vec3::ZERO);
    assert!(level.camera.is_none());
}

#[test]
fn scene0_room_closes() {
    let level = load("scene0.txt");
    let v = |x: f64, y: f64, z: f64| DVec3::new(x, y, z);
    // (instance, level-coordinate AABB, level-coordinate facing)
    let walls = [
        (3, v(-3., -2., -2.), v(-3., 2., 4.), v(1., 0., 0.)), // divider, right face
        (4, v(-10., -2., -2.), v(-10., 2., 10.), v(1., 0., 0.)), // left wall
        (5, v(-4., -2., -2.), v(-4., 2., 4.), v(-1., 0., 0.)), // divider, left face
        (6, v(3., -2., -2.), v(3., 2., 10.), v(-1., 0., 0.)), // right wall
        (7, v(-3., -2., -2.), v(3., 2., -2.), v(0., 0., 1.)), // back wall, right
        (8, v(-10., -2., -2.), v(-4., 2., -2.), v(0., 0., 1.)), // back wall, left
        (9, v(-4., -2., 4.), v(-3., 2., 4.), v(0., 0., 1.)),  // divider end cap
        (10, v(-4., -2., -2.), v(-3., 2., -2.), v(0., 0., -1.)), // divider foot
        (11, v(-10., -2., 10.), v(3., 2., 10.), v(0., 0., -1.)), // front wall
        (12, v(-10., -2., -2.), v(3., -2., 10.), v(0., 1., 0.)), // floor
        (13, v(-10., 2., -2.), v(3., 2., 10.), v(0., -1., 0.)), // ceiling
    ];
    for (i, lo, hi, facing) in walls {
        let (a, b) = level_aabb(&level, i);
        assert!(close(a, lo) && close(b, hi), "instance {i}: {a}..{b}");
        let inst = &level.instances[i];
        let normal_matrix = inst.world_from_object.matrix3.inverse().transpose();
        for n in &level.meshes[inst.mesh].normals {
            let n = level_coords((normal_matrix * n.as_dvec3()).normalize());
            assert!(close(n, facing), "instance {i} faces {n}");
        }
    }
    let (lo, hi) = level.bounds();
    assert!(
        close(lo, v(-10., -2., -10.)) && close(hi, v(3., 2., 2.)),
        "{lo}..{hi}"
    );

    // No ray from inside the room escapes between the walls.
    let planes: Vec<[DVec3; 3]> = (3..=13).flat_map(|i| triangles(&level, i)).collect();
    let mut rng = Rng(7);
    for origin in [
        v(-7., 0., 3.),
        v(0., 0.5, 2.),
        v(-3.5, 1., 8.),
        v(-9.9, -1.9, 9.9),
    ] {
        let origin = unity::point(origin.to_array());
        for _ in 0..300 {
            let dir = loop {
                let d = DVec3::new(rng.unit(), rng.unit(), rng.unit()) * 2.0 - 1.0;
                if (0.01..=1.0).contains(&d.length_squared()) {
                    break d.normalize();
                }
            };
            assert!(
                planes.iter().any(|&t| hits(origin, dir, t)),
                "{origin} + t {dir} escapes"
            );
        }
    }
}

#[test]
fn models_have_the_promised_shapes() {
    let level = load("scene0.txt");
    let mesh = |name: &str| {
        let i = level.mesh_names.iter().position(|n| n == name).unwrap();
        &level.meshes[i]
    };
    let cube = mesh("cube");
    assert_eq!((cube.positions.len(), cube.triangles.len()), (24, 12));
    let pyramid = mesh("pyramid5faces");
    assert_eq!(pyramid.triangles.len(), 6);
    assert!(pyramid.positions.contains(&Vec3::Y));
    for name in ["sphere", "portalsphere"] {
        let m = mesh(name);
        assert!(
            m.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-5),
            "{name}"
        );
        // Outward winding and normals.
        for t in &m.triangles {
            let [a, b, c] = t.map(|i| m.positions[i as usize]);
            assert!((b - a).cross(c - a).dot(a + b + c) > 0.0, "{name}");
            assert!(
                t.iter()
                    .all(|&i| m.normals[i as usize].dot(a + b + c) > 0.0),
                "{name}"
            );
        }
    }
    // Flat-shaded: some vertex normals differ from the position direction.
    let sphere = mesh("sphere");
    assert!(
        sphere
            .positions
            .iter()
            .zip(&sphere.normals)
            .any(|(p, n)| p.dot(*n) < 0.999)
    );
    let smooth = mesh("portalsphere");
    assert!(
        smooth
            .positions
            .iter()
            .zip(&smooth.normals)
            .all(|(p, n)| p.dot(*n) > 0.999)
    );
}

#[test]
fn default_light_is_in_open_space() {
    let level = load("scene0.txt");
    let light = level.default_light().position;
    let (lo, hi) = level.bounds();
    assert!(light.cmpgt(lo).all() && light.cmplt(hi).all(), "{light}");
    let margin = 0.01 * (hi - lo).length();
    for i in 0..level.instances.len() {
        for t in triangles(&level, i) {
            assert!(
                distance(light, t) >= margin,
                "light {light} near instance {i}"
            );
        }
    }
    // The documented spot: centred in x, 80% up, 3/4 of the way along level +z.
    assert!(
        close(level_coords(light), DVec3::new(-3.5, 1.2, 7.0)),
        "{light}"
    );
    // The bounds centre is on the divider's end cap, which is why it is not used.
    let centre = (lo + hi) / 2.0;
    assert!(level.clearance(centre) < 1e-9);
    assert_eq!(level.default_light().colour, Vec3::ONE);
}

#[test]
fn default_camera_is_in_open_space() {
    let level = load("scene0.txt");
    let cam = level.start_camera();
    assert_eq!(cam, level.default_camera());
    let (lo, hi) = level.bounds();
    let margin = 0.01 * (hi - lo).length();
    for i in 0..level.instances.len() {
        for t in triangles(&level, i) {
            assert!(distance(cam.eye, t) >= margin, "eye near instance {i}");
        }
    }
    assert!(
        close(level_coords(cam.eye), DVec3::new(-3.5, 0.0, 7.0)),
        "{}",
        cam.eye
    );
    // Looks level, toward the bounds centre (level -z here).
    assert!(close(level_coords(cam.target), DVec3::new(-3.5, 0.0, 4.0)));
    assert_eq!(cam.fov_deg, 60.0);
}

/// `text` with every instance moved by `offset` (level coordinates).
fn moved(text: &str, offset: [f64; 3]) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        if line.starts_with(['#', '%']) || t.is_empty() {
            out += line;
        } else {
            let mut parts: Vec<String> = t.iter().map(|s| s.to_string()).collect();
            for k in 0..3 {
                parts[1 + k] = (t[1 + k].parse::<f64>().unwrap() + offset[k]).to_string();
            }
            out += &parts.join(" ");
        }
        out.push('\n');
    }
    out
}

#[test]
fn default_light_and_camera_move_with_the_level() {
    let text = std::fs::read_to_string(levels().join("scene0.txt")).unwrap();
    let offset = [12.5, -3.25, 7.75];
    let a = ok(&text);
    let b = ok(&moved(&text, offset));
    let shift = unity::point(offset);
    let near = |p: DVec3, q: DVec3| (p - q).length() < 1e-9;
    assert!(near(
        b.default_light().position,
        a.default_light().position + shift
    ));
    assert!(near(b.lights[0].position, a.lights[0].position + shift));
    assert!(near(b.start_camera().eye, a.start_camera().eye + shift));
    assert!(near(
        b.start_camera().target,
        a.start_camera().target + shift
    ));
    // Far from the origin too.
    let c = ok(&moved(&text, [1e5, 0.0, -1e5]));
    let d = c.default_light().position - a.default_light().position;
    assert!((d - unity::point([1e5, 0.0, -1e5])).length() < 1e-6);
}

#[test]
fn scene0_colour() {
    let colour = load("scene0-colour.txt");
    let plain = load("scene0.txt");
    assert_eq!(colour.name, "scene0-colour");
    assert_eq!(colour.instances.len(), 16);
    for (a, b) in colour.instances.iter().zip(&plain.instances) {
        assert_eq!(a.world_from_object, b.world_from_object);
        assert_eq!(a.is_portal, b.is_portal);
    }
    assert_eq!(colour.instances[0].albedo, Vec3::new(1.0, 0.5, 0.1));
    assert_eq!(colour.instances[14].name.as_deref(), Some("left"));
    assert_eq!(colour.lights.len(), 2);
    assert_eq!(colour.lights[0].position, DVec3::new(-3.5, 1.6, -7.0));
    let cam = colour.start_camera();
    assert_eq!(cam.eye, DVec3::new(0.0, 0.25, -2.5));
    assert_eq!(cam.target, DVec3::new(0.0, 0.0, -8.49));
    assert!(level_coords(cam.eye).x > -3.0);

    // A ray from the camera enters the right sphere's near side and leaves
    // the left sphere heading to level -z, toward the orange pyramid.
    let link = &colour.links[0];
    assert_eq!((link.a, link.b), (14, 15));
    let xa = colour.instances[link.a].world_from_object;
    let xb = colour.instances[link.b].world_from_object;
    let m = xb * glam::DAffine3::from_mat3(link.rotation) * xa.inverse();
    let back = m.inverse(); // entering b continues from a
    let enter = unity::point([0.0, 0.0, 7.49]);
    let dir = unity::point([0.0, 0.0, 1.0]);
    let exit = back.transform_point3(enter);
    let exit_dir = back.transform_vector3(dir);
    assert!(
        close(level_coords(exit), DVec3::new(-7.27, 0.0, 9.49)),
        "{exit}"
    );
    assert!(close(level_coords(exit_dir), DVec3::new(0.0, 0.0, -1.0)));
    let (lo, hi) = level_aabb(&colour, 0);
    let at = level_coords(exit) + level_coords(exit_dir) * (level_coords(exit).z - 0.5);
    assert!(
        at.x > lo.x && at.x < hi.x && at.y > lo.y && at.y < hi.y,
        "{at}"
    );
}

#[test]
fn corridor_portals_face_each_other() {
    let level = load("corridor.txt");
    assert_eq!(level.links.len(), 1);
    let link = &level.links[0];
    let (south, north) = (link.a, link.b);
    assert_eq!(level.instances[south].name.as_deref(), Some("south"));
    assert_eq!(level.instances[north].name.as_deref(), Some("north"));
    let m = level.instances[north].world_from_object
        * glam::DAffine3::from_mat3(link.rotation)
        * level.instances[south].world_from_object.inverse();
    // Walking north into the far end comes back in at the south end, going north.
    let back = m.inverse();
    let p = back.transform_point3(unity::point([0.3, -0.2, 10.0]));
    let d = back.transform_vector3(unity::point([0.0, 0.0, 1.0]));
    assert!(close(level_coords(p), DVec3::new(0.3, -0.2, 0.0)), "{p}");
    assert!(close(level_coords(d), DVec3::new(0.0, 0.0, 1.0)), "{d}");
}

#[test]
fn keys_and_attributes_parse() {
    let text = "\
# Scene Name: keys
% Light: 1 2 3 0.5 0.25 2
% Light: -1 -2 -3 1 1 1
% Ambient: 0.25
% Fog: 0.1 0.2 0.3 0.5
% Terminal: 1 0 1
% Camera: 1 2 3 4 5 6
cube 1 2 3 0 0 0 1 1 1 albedo=0.1,0.2,0.3 name=box
portalsphere 0 0 0 0 0 0 1 1 1 tint=0.5 name=p
cube 0 0 0 0 0 0 1 1 1 portal=true
";
    let level = ok(text);
    assert_eq!(level.name, "keys");
    assert_eq!(level.lights.len(), 2);
    assert_eq!(level.lights[0].position, DVec3::new(1.0, 2.0, -3.0));
    assert_eq!(level.lights[0].colour, Vec3::new(0.5, 0.25, 2.0));
    assert_eq!(level.ambient, 0.25);
    assert_eq!(level.fog.colour, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(level.fog.per_hop, 0.5);
    assert_eq!(level.terminal, Vec3::new(1.0, 0.0, 1.0));
    let cam = level.start_camera();
    assert_eq!(cam.eye, DVec3::new(1.0, 2.0, -3.0));
    assert_eq!(cam.target, DVec3::new(4.0, 5.0, -6.0));
    assert_eq!(cam.fov_deg, 60.0);
    let i = &level.instances;
    assert_eq!(i[0].albedo, Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(i[0].name.as_deref(), Some("box"));
    assert!(!i[0].is_portal && i[1].is_portal && i[2].is_portal);
    assert_eq!(i[1].tint, 0.5);
    // The portal on the cube mesh pairs with the sphere.
    assert_eq!((level.links[0].a, level.links[0].b), (1, 2));
    assert_eq!(level.mesh_names, ["cube", "portalsphere"]);

    // Terminal defaults to the fog colour; fov and portal=false.
    let level = ok(&format!(
        "% Fog: 0.5 0.5 0.5\n% Camera: 0 0 0 0 0 1 90\n{PORTAL} portal=false"
    ));
    assert_eq!(level.terminal, Vec3::splat(0.5));
    assert_eq!(level.fog.per_hop, 0.0);
    assert_eq!(level.start_camera().fov_deg, 90.0);
    assert!(level.links.is_empty() && !level.instances[0].is_portal);
    // Keys are case-insensitive, Windows line ends and a BOM are fine.
    let level = ok(&format!("\u{feff}% modelcount: 1\r\n{CUBE} name=a\r\n"));
    assert_eq!(level.instances[0].name.as_deref(), Some("a"));
    // Without a Scene Name the file stem names the level.
    assert_eq!(ok(CUBE).name, "t");
}

#[test]
fn link_rotations_parse() {
    let four = format!("{PORTAL} name=a\n{PORTAL} name=b\n{PORTAL}\n{PORTAL}\n");
    let rot = |mapping: &str| {
        let level = ok(&format!("% Link: a 3 {mapping}\n% Link: 2 b\n{four}"));
        assert_eq!((level.links[0].a, level.links[0].b), (0, 3));
        assert_eq!((level.links[1].a, level.links[1].b), (2, 1));
        assert_eq!(level.links[1].rotation, PortalLink::doorway_rotation());
        level.links[0].rotation
    };
    let near = |a: DMat3, b: DMat3| (a - b).abs_diff_eq(DMat3::ZERO, 1e-12);
    assert_eq!(rot("doorway"), PortalLink::doorway_rotation());
    assert_eq!(rot("window"), DMat3::IDENTITY);
    assert!(near(rot("0,180,0"), PortalLink::doorway_rotation()));
    // Unity yaw +90 turns Unity forward (engine -Z) into right (+X).
    let r = rot("0,90,0");
    assert!(near(r, unity::rotation([0.0, 90.0, 0.0])));
    assert!((r * DVec3::NEG_Z - DVec3::X).length() < 1e-12);
    assert!(near(rot("10,20,30"), unity::rotation([10.0, 20.0, 30.0])));
}

#[test]
fn the_example_error_message() {
    let text = "# a\n# b\n% ModelCount: 1\n\ncube 1 2 3 0 abc 0 1 1 1\n";
    let e = Level::parse(text, "levels/x.txt", &levels().join("models")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "levels/x.txt:5:14: expected a number for rotation y, found \"abc\""
    );
    assert_eq!((e.line(), e.column()), (Some(5), Some(14)));
}

#[test]
fn instance_line_errors() {
    let e = fails(
        &format!("{CUBE}\nnosuch 0 0 0 0 0 0 1 1 1"),
        2,
        1,
        "unknown model \"nosuch\"",
    );
    let msg = e.to_string();
    assert!(
        msg.contains("nosuch.obj") && msg.contains("nosuch.ply"),
        "{msg}"
    );
    assert!(
        matches!(e.kind(), Some(LevelErrorKind::UnknownModel { tried, .. }) if tried.len() == 2)
    );
    fails("cube 0 0 0 0 0 0 1 1", 1, 21, "found 8");
    fails("cube 0 0 0 0 0 0 1 1 name=x", 1, 22, "found 8");
    fails("cube 0 0 0 0 0 0 1 1 1 2", 1, 24, "found 10");
    fails("cube", 1, 5, "found 0");
    fails(
        "cube 0 nan 0 0 0 0 1 1 1",
        1,
        8,
        "finite number for position y, found \"nan\"",
    );
    fails(
        "cube 0 0 0 0 0 inf 1 1 1",
        1,
        16,
        "finite number for rotation z",
    );
    fails(
        "cube 0 0 0 0 0 0 1 1 -1e999",
        1,
        22,
        "finite number for scale z",
    );
    fails("cube 0 0 0 0 0 0 1 0 1", 1, 20, "zero scale y");
    fails("cube 0 0 0 0 0 0 1 -0 1", 1, 20, "zero scale y");
    fails(
        "cube 0 0 0 0 0 0 1e-200 1e-200 1e-200",
        1,
        18,
        "invertible transform",
    );
    fails("../cube 0 0 0 0 0 0 1 1 1", 1, 1, "without path separators");
}

#[test]
fn attribute_errors() {
    let at = |attrs: &str, needle: &str| fails(&format!("{CUBE} {attrs}"), 1, 24, needle);
    at("albedo=2,0,0", "bad attribute albedo=2,0,0");
    at("albedo=1,1", "three numbers in 0..1");
    at("albedo=1,1,1,1", "three numbers in 0..1");
    at("albedo=nan,0,0", "three numbers in 0..1");
    at("tint=2", "tint=t with t in 0..1");
    at("portal=yes", "portal=true or portal=false");
    at("colour=1,0,0", "one of albedo=, name=, portal=, tint=");
    at("name=12", "not a number");
    at("name=", "not a number");
    fails(&format!("{CUBE} tint=0 tint=1"), 1, 31, "at most once");
    fails(&format!("{CUBE} name=a albedo=1,1,1 x"), 1, 44, "key=value");
    fails(
        &format!("{CUBE} name=a\n{CUBE} name=a"),
        2,
        24,
        "duplicate instance name \"a\"",
    );
}

#[test]
fn key_errors() {
    fails(&format!("% Foo: 1\n{CUBE}"), 1, 3, "unknown key \"Foo\"");
    fails(
        &format!("%  ModelCount 16\n{CUBE}"),
        1,
        4,
        "\"% Key: value\"",
    );
    fails(&format!("% ModelCount: x\n{CUBE}"), 1, 15, "whole number");
    fails(&format!("% ModelCount: 1 2\n{CUBE}"), 1, 17, "whole number");
    let e = fails(
        &format!("# c\n% ModelCount: 3\n{CUBE}\n{CUBE}"),
        2,
        15,
        "ModelCount is 3",
    );
    assert!(e.to_string().contains("has 2 instances"));
    fails(
        &format!("% Ambient: 0.1\n% Ambient: 0.2\n{CUBE}"),
        2,
        3,
        "first given on line 1",
    );
    fails(&format!("% Ambient: 2\n{CUBE}"), 1, 12, "Ambient a in 0..1");
    fails(
        &format!("% Light: 1 2 3\n{CUBE}"),
        1,
        15,
        "6 or 7 numbers after Light",
    );
    fails(
        &format!("% Light: 1 2 3 1 1 -1\n{CUBE}"),
        1,
        20,
        "Light b of at least 0",
    );
    fails(
        &format!("% Fog: 0 0 0 0 0\n{CUBE}"),
        1,
        16,
        "3 or 4 numbers after Fog",
    );
    fails(
        &format!("% Fog: 0 0 0 2\n{CUBE}"),
        1,
        14,
        "Fog per_hop in 0..1",
    );
    fails(
        &format!("% Terminal: 0 x 0\n{CUBE}"),
        1,
        15,
        "a number for Terminal g",
    );
    fails(
        &format!("% Camera: 1 1 1 1 1 1\n{CUBE}"),
        1,
        3,
        "target different from its eye",
    );
    fails(
        &format!("% Camera: 0 0 0 0 0 1 180\n{CUBE}"),
        1,
        23,
        "between 0 and 180",
    );
    let mut text = String::new();
    for _ in 0..MAX_LIGHTS + 1 {
        text += "% Light: 0 0 0 1 1 1\n";
    }
    let e = fails(&(text + CUBE), MAX_LIGHTS + 1, 3, "too many lights");
    assert!(matches!(
        e.kind(),
        Some(LevelErrorKind::TooManyLights { max: 4 })
    ));
    fails("# nothing\n", 1, 1, "at least one model line");
}

#[test]
fn link_errors() {
    let three = format!("{PORTAL}\n{PORTAL} name=mid\n{PORTAL}");
    let e = fails(
        &three,
        3,
        1,
        "portalsphere (instance 2, line 3) has no partner",
    );
    assert!(e.to_string().contains("found 3"));
    fails(
        &format!("% Link: 0 0\n{PORTAL}\n{PORTAL}"),
        1,
        11,
        "linked to itself",
    );
    fails(
        &format!("% Link: 0 nosuch\n{PORTAL}\n{PORTAL}"),
        1,
        11,
        "unknown instance \"nosuch\"",
    );
    fails(
        &format!("% Link: 0 2\n{PORTAL}\n{PORTAL}"),
        1,
        11,
        "index below 2",
    );
    fails(
        &format!("% Link: 0 b\n{PORTAL}\n{CUBE} name=b"),
        1,
        11,
        "\"b\" (instance 1, line 3) is not a portal",
    );
    let four = format!("{PORTAL}\n{PORTAL}\n{PORTAL}\n{PORTAL}");
    fails(
        &format!("% Link: 0 1\n% Link: 2 1\n{four}"),
        2,
        11,
        "already linked on line 1",
    );
    fails(&format!("% Link: 0\n{four}"), 1, 10, "two portals");
    fails(
        &format!("% Link: 0 1 door\n{four}"),
        1,
        13,
        "doorway, window or rx,ry,rz",
    );
    fails(
        &format!("% Link: 0 1 0,abc,0\n{four}"),
        1,
        15,
        "a number for Link rotation ry",
    );
    fails(
        &format!("% Link: 0 1 0,0,nan\n{four}"),
        1,
        17,
        "finite number for Link rotation rz",
    );
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("raygate-level-{}-{name}", std::process::id()));
    std::fs::create_dir_all(dir.join("models")).unwrap();
    dir
}

#[test]
fn file_errors() {
    let dir = temp_dir("files");
    std::fs::write(
        dir.join("models/bad.obj"),
        "v 1e31 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n",
    )
    .unwrap();
    let level = dir.join("bad.txt");
    std::fs::write(&level, "# x\n  bad 0 0 0 0 0 0 1 1 1\n").unwrap();
    let e = Level::load(&level).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!(
            "{}:2:3: cannot load model \"bad\"",
            level.display()
        )),
        "{msg}"
    );
    assert!(msg.contains("bad.obj"), "{msg}");
    assert!(matches!(e.kind(), Some(LevelErrorKind::Mesh { .. })));

    std::fs::write(&level, b"# ok\ncube 0 \xff 0 0 0 0 1 1 1\n").unwrap();
    let e = Level::load(&level).unwrap_err();
    assert_eq!((e.line(), e.column()), (Some(2), Some(8)), "{e}");

    let e = Level::load(&dir.join("missing.txt")).unwrap_err();
    assert!(matches!(e, LevelError::Read { .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Parses `text`; a panic fails with the input that caused it.
fn no_panic(text: &str) {
    let result = std::panic::catch_unwind(|| parse(text).map(|_| ()));
    match result {
        Ok(Ok(())) => {}
        Ok(Err(e)) => assert!(e.to_string().starts_with("t.txt:"), "{e}"),
        Err(_) => panic!("parser panicked on {text:?}"),
    }
}

#[test]
fn no_input_panics() {
    let scene0 = std::fs::read_to_string(levels().join("scene0.txt")).unwrap();
    let colour = std::fs::read_to_string(levels().join("scene0-colour.txt")).unwrap();
    for text in [&scene0, &colour] {
        for end in (0..=text.len()).filter(|&i| text.is_char_boundary(i)) {
            no_panic(&text[..end]);
        }
    }
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for _ in 0..300 {
        let len = rng.below(200);
        let bytes: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        no_panic(&String::from_utf8_lossy(&bytes));
    }
    // Mutated copies of a level that uses every key.
    let alphabet = b" \n%#:=,.-+e0123456789abcnaifLinkportal";
    for _ in 0..300 {
        let mut bytes = colour.clone().into_bytes();
        for _ in 0..1 + rng.below(4) {
            let i = rng.below(bytes.len());
            bytes[i] = alphabet[rng.below(alphabet.len())];
        }
        no_panic(&String::from_utf8_lossy(&bytes));
    }
    // Random lines from a vocabulary that reaches the deeper checks.
    let vocab = [
        "% ModelCount: 2",
        "% Link: 0 1",
        "% Link: a b window",
        "% Link: 1 0 0,90,0",
        "% Light: 0 0 0 1 1 1",
        "% Camera: 0 0 0 0 0 1 1e-300",
        "% Fog: 1 1 1 1",
        CUBE,
        PORTAL,
        "portalsphere 1e300 0 0 1e300 0 0 1e300 1 1 name=a",
        "cube 0 0 0 0 0 0 1e-300 1 1 portal=true name=b",
        "cube 0 0 0 0 0 0 -1 1 1 albedo=0,0,0",
        "# Scene Name:",
        "%",
        "% :",
        "",
    ];
    for _ in 0..500 {
        let lines: Vec<&str> = (0..1 + rng.below(6))
            .map(|_| vocab[rng.below(vocab.len())])
            .collect();
        no_panic(&lines.join("\n"));
    }
}
