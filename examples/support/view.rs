//! The views the kernel probes and benches trace: the bunny view
//! (the Stanford bunny alone at the origin, the eye 1.6 × its box's
//! half-diagonal in front of the box centre on +Z, 45° vertical field of
//! view), scene0 and the large level from their start cameras.

use std::path::PathBuf;

use accel::FlatScene;
use accel::layout::Frame;
use glam::{DVec3, Vec3};
use world::{Camera, World};

pub struct View {
    pub name: String,
    pub world: World,
    pub frame: Frame,
    /// Every instance's triangles in the flat scene's (camera-relative)
    /// world space: what a one-level kernel traces.
    pub world_triangles: Vec<[Vec3; 3]>,
}

impl View {
    pub fn flat(&self) -> &FlatScene {
        self.world.flat()
    }
}

fn levels() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels")
}

/// The command line `[VIEW [WIDTH HEIGHT [N]]]` (default: bunny 1280 720
/// 5): the view, and N, at least 1. Exits with status 2 on a bad argument.
pub fn from_args() -> (View, usize) {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map_or("bunny", String::as_str);
    let num = |i: usize, default: u32| -> u32 {
        args.get(i).map_or(default, |a| {
            a.parse().unwrap_or_else(|_| {
                eprintln!("`{a}` is not a count");
                std::process::exit(2)
            })
        })
    };
    let (w, h, n) = (num(1, 1280), num(2, 720), num(3, 5).max(1) as usize);
    let view = by_name(name, w, h).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    (view, n)
}

/// `bunny` or `scene0` at `width`×`height`, at most the default hops.
pub fn by_name(name: &str, width: u32, height: u32) -> Result<View, String> {
    let hops = trace::RenderSettings::default().max_hops;
    with_hops(name, width, height, hops)
}

/// [`by_name`] with at most `max_hops` portal hops per path.
pub fn with_hops(name: &str, width: u32, height: u32, max_hops: u32) -> Result<View, String> {
    let settings = trace::RenderSettings {
        width,
        height,
        max_hops,
        ..trace::RenderSettings::default()
    };
    match name {
        "bunny" => Ok(bunny(&settings)),
        "scene0" => Ok(scene0(&settings)),
        "large" => Ok(large(&settings)),
        other => Err(format!("unknown view `{other}` (bunny, scene0 or large)")),
    }
}

pub fn bunny(settings: &trace::RenderSettings) -> View {
    let text = "# Scene Name: bunny-alone\nstanford-bunny 0 0 0 0 0 0 1 1 1\n";
    let level = scene::Level::parse(text, "bunny-alone", &levels().join("models"))
        .unwrap_or_else(|e| panic!("{e}"));
    let (lo, hi) = level.bounds();
    let centre = (lo + hi) * 0.5;
    let half_diagonal = (hi - lo).length() * 0.5;
    let eye = centre + DVec3::Z * (1.6 * half_diagonal);
    view(level, Camera::look_at(eye, centre, 45.0), settings)
}

pub fn scene0(settings: &trace::RenderSettings) -> View {
    start_view("scene0.txt", settings)
}

/// The large level (20 rooms, 48 portals, 3 M triangles).
pub fn large(settings: &trace::RenderSettings) -> View {
    start_view("large.txt", settings)
}

fn start_view(file: &str, settings: &trace::RenderSettings) -> View {
    let level = scene::Level::load(&levels().join(file)).unwrap_or_else(|e| panic!("{e}"));
    let camera = Camera::from_spec(&level.start_camera());
    view(level, camera, settings)
}

/// `RAYGATE_MERGE=none` builds the views with every instance its own tree
/// (`accel::Merge::None`), `static` or unset merges as `render` does.
fn merge_from_env() -> accel::Merge {
    match std::env::var("RAYGATE_MERGE").as_deref() {
        Err(_) | Ok("static") => accel::Merge::Static,
        Ok("none") => accel::Merge::None,
        Ok(other) => panic!("RAYGATE_MERGE is static or none, not {other:?}"),
    }
}

fn view(level: scene::Level, camera: Camera, settings: &trace::RenderSettings) -> View {
    let name = level.name.clone();
    let mut world = World::with_merge(level, accel::BuildQuality::default(), merge_from_env());
    let frame = world
        .frame(&camera, settings)
        .unwrap_or_else(|e| panic!("{e}"));
    let origin = world.accel().origin();
    let level = world.level();
    let mut world_triangles = Vec::new();
    for inst in &level.instances {
        let mut to_world = inst.world_from_object;
        to_world.translation -= origin;
        let mesh = &level.meshes[inst.mesh];
        let p = |i: u32| {
            to_world
                .transform_point3(mesh.positions[i as usize].as_dvec3())
                .as_vec3()
        };
        world_triangles.extend(mesh.triangles.iter().map(|t| [p(t[0]), p(t[1]), p(t[2])]));
    }
    View {
        name,
        world,
        frame,
        world_triangles,
    }
}
