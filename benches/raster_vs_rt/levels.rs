//! The bench's generated levels and views: portal pairs side by side, and
//! a branching tree of portals.

use accel::SceneAccel;
use accel::layout::Frame;

fn parse(text: &str, name: &str) -> scene::Level {
    let models = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    scene::Level::parse(text, name, &models).unwrap_or_else(|e| panic!("{e}"))
}

pub fn camera(eye: [f64; 3], target: [f64; 3], fov: f64) -> world::Camera {
    world::Camera::look_at(scene::unity::point(eye), scene::unity::point(target), fov)
}

/// `level`'s frame from `cam` at `size`, `hops` portals deep.
pub fn frame_at(
    level: &scene::Level,
    accel: &SceneAccel,
    cam: &world::Camera,
    hops: u32,
    size: (u32, u32),
) -> Frame {
    let s = trace::RenderSettings {
        width: size.0,
        height: size.1,
        max_hops: hops,
        ..Default::default()
    };
    world::frame(level, cam, &s, accel.origin())
}

/// `n` flat portal pairs side by side in front of the camera; each exit
/// looks out over its own coloured cube on a floor.
pub fn pairs_level(n: usize, extra: &str) -> scene::Level {
    let mut text = String::from("% Light: 0 4 0 1 1 1\n% Ambient: 0.15\n");
    for i in 0..n {
        text += &format!("% Link: a{i} b{i} doorway\n");
    }
    text += "planeup 0 -1.5 0 0 0 0 40 1 40 albedo=0.6,0.6,0.6\n";
    let columns = (n as f64).sqrt().ceil() as usize;
    for i in 0..n {
        let (col, row) = ((i % columns) as f64, (i / columns) as f64);
        let x = (col - (columns as f64 - 1.0) / 2.0) * 2.5;
        let y = row * 2.2 - 0.5;
        text += &format!("planeforward {x} {y} 6 0 0 0 1 1 1 portal=true name=a{i}\n");
        let bx = 30.0 + 12.0 * i as f64;
        text += &format!("planeforward {bx} 0 -20 0 0 0 1 1 1 portal=true name=b{i}\n");
        let c = (i as f64 * 0.37) % 1.0;
        text += &format!(
            "cube {bx} -1 -24 0 30 0 0.5 0.5 0.5 albedo={c},0.5,{}\n",
            1.0 - c
        );
    }
    text += extra;
    parse(&text, "pairs")
}

/// A branching tree of portals: a closed room whose north wall holds two
/// portals side by side, each linked to a larger exit on the south side
/// that looks back at both. Every portal view shows the two portals again,
/// so a raster renderer's views double with each level of depth while a
/// ray still follows one path, until the portals' images fall below a
/// pixel (each level is at least half its parent's width) and the raster
/// plan stops there. The exits are scaled links (larger than the
/// entrances: a view through an exit no wider than one entrance could not
/// hold both) and turned towards the middle of the room so that each view
/// stays centred on the pair.
pub fn tree_level() -> scene::Level {
    let text = "% Link: n0 s0 doorway\n\
        % Link: n1 s1 doorway\n\
        % Light: 0 0.8 1 1 1 1\n\
        % Ambient: 0.2\n\
        planeup 0 -1 0.75 0 0 0 2.5 1 1.25 albedo=0.6,0.6,0.6\n\
        plannedown 0 1 0.75 0 0 0 2.5 1 1.25 albedo=0.9,0.9,0.9\n\
        planeright -2.5 0 0.75 0 0 0 1 1 1.25 albedo=0.8,0.3,0.3\n\
        planeleft 2.5 0 0.75 0 0 0 1 1 1.25 albedo=0.3,0.3,0.8\n\
        planeforward 0 0 2.02 0 180 0 2.5 1 1 albedo=0.85,0.8,0.6\n\
        planeforward 0 0 -0.5 0 0 0 2.5 1 1 albedo=0.5,0.7,0.5\n\
        planeforward 0.55 0 2 0 180 0 0.5 0.5 1 portal=true name=n0\n\
        planeforward -0.55 0 2 0 180 0 0.5 0.5 1 portal=true name=n1\n\
        planeforward 0.9 0 0 0 -15 0 0.9 0.9 1 portal=true name=s0\n\
        planeforward -0.9 0 0 0 15 0 0.9 0.9 1 portal=true name=s1\n\
        cube 1.8 -0.75 1.6 0 45 0 0.25 0.25 0.25 albedo=0.9,0.5,0.1\n\
        sphere -1.8 -0.6 1.6 0 0 0 0.4 0.4 0.4 albedo=0.2,0.5,0.9\n";
    parse(text, "tree")
}

/// The tree's camera: one unit in front of the two portals.
pub fn tree_camera() -> world::Camera {
    camera([0.0, 0.0, 1.0], [0.0, 0.0, 2.0], 60.0)
}
