//! What stands on the floors: furniture and the portals that are not in
//! walls.

use std::path::{Path, PathBuf};

use glam::DVec3;
use scene::Mesh;

use super::{COLUMNS, SIZE, Writer, corner};

/// Models placed standing on the floor, their bounds read from the files.
pub struct Models {
    dir: PathBuf,
    bounds: Vec<(String, DVec3, DVec3)>,
}

impl Models {
    pub fn new(dir: &Path) -> Models {
        Models {
            dir: dir.to_path_buf(),
            bounds: Vec::new(),
        }
    }

    /// Object-space bounds of `model` (engine frame), loaded once.
    pub fn bounds(&mut self, model: &str) -> (DVec3, DVec3) {
        if let Some((_, lo, hi)) = self.bounds.iter().find(|(m, ..)| m == model) {
            return (*lo, *hi);
        }
        let path = ["obj", "ply"]
            .map(|ext| self.dir.join(format!("{model}.{ext}")))
            .into_iter()
            .find(|p| p.exists())
            .unwrap_or_else(|| panic!("no model {model} in {}", self.dir.display()));
        let mesh = Mesh::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let (mut lo, mut hi) = (DVec3::splat(f64::MAX), DVec3::splat(f64::MIN));
        for p in &mesh.positions {
            lo = lo.min(p.as_dvec3());
            hi = hi.max(p.as_dvec3());
        }
        self.bounds.push((model.to_string(), lo, hi));
        (lo, hi)
    }

    /// Places `model` `height` tall, turned by `yaw`, the middle of its
    /// base at level `(x, base, z)`.
    #[allow(clippy::too_many_arguments)]
    pub fn stand(
        &mut self,
        w: &mut Writer,
        model: &str,
        (x, base, z): (f64, f64, f64),
        height: f64,
        yaw: f64,
        attrs: &str,
    ) {
        let (lo, hi) = self.bounds(model);
        let s = height / (hi.y - lo.y);
        let foot = DVec3::new(0.5 * (lo.x + hi.x), lo.y, 0.5 * (lo.z + hi.z));
        // Where the foot lands with the model at the origin, in level
        // coordinates; the position moves it to (x, base, z).
        let at_origin = scene::unity::world_from_object([0.0; 3], [0.0, yaw, 0.0], [s; 3])
            .transform_point3(foot);
        let off = scene::unity::to_level(at_origin);
        w.place(
            model,
            [x - off.x, base - off.y, z - off.z],
            [0.0, yaw, 0.0],
            [s; 3],
            attrs,
        );
    }
}

/// What stands in room `(c, r)`: a bunny in one corner, and by turns a
/// teapot, a spot, a suzanne or an igea bust on a pedestal in the others,
/// kept clear of the doors (wall middles) and the room's centre.
pub fn furnish(w: &mut Writer, m: &mut Models, c: usize, r: usize) {
    let i = r * COLUMNS + c;
    let (x0, z0) = corner(c, r);
    let spot = |u: f64, v: f64| (x0 + u * SIZE, z0 + v * SIZE);
    let yaw = (i * 37 % 360) as f64;
    let (x, z) = spot(0.25, 0.25);
    let bunny_height = 0.9 + 0.1 * (i % 5) as f64;
    m.stand(
        w,
        "stanford-bunny",
        (x, 0.0, z),
        bunny_height,
        yaw,
        "albedo=0.82,0.8,0.76",
    );
    let pedestal = |w: &mut Writer, (x, z): (f64, f64)| {
        w.place(
            "cube",
            [x, 0.4, z],
            [0.0; 3],
            [0.4; 3],
            "albedo=0.5,0.5,0.55",
        );
    };
    let (x, z) = spot(0.75, 0.25);
    pedestal(w, (x, z));
    match i % 4 {
        0 => m.stand(
            w,
            "igea",
            (x, 0.8, z),
            1.2,
            90.0 + yaw,
            "albedo=0.9,0.88,0.82",
        ),
        1 => m.stand(w, "teapot", (x, 0.8, z), 0.6, yaw, "albedo=0.2,0.45,0.8"),
        2 => m.stand(w, "spot", (x, 0.8, z), 0.9, yaw, "albedo=0.9,0.6,0.3"),
        _ => m.stand(w, "suzanne", (x, 0.8, z), 0.7, yaw, "albedo=0.85,0.35,0.3"),
    }
    let (x, z) = spot(0.25, 0.75);
    match i % 3 {
        0 => m.stand(
            w,
            "teapot",
            (x, 0.0, z),
            1.0,
            90.0 + yaw,
            "albedo=0.75,0.2,0.25",
        ),
        1 => m.stand(
            w,
            "spot",
            (x, 0.0, z),
            1.3,
            90.0 + yaw,
            "albedo=0.95,0.9,0.85",
        ),
        _ => m.stand(
            w,
            "pyramid5faces",
            (x, 0.0, z),
            1.2,
            yaw,
            "albedo=0.3,0.8,0.4",
        ),
    }
    let (x, z) = spot(0.75, 0.75);
    if i.is_multiple_of(2) {
        pedestal(w, (x, z));
        m.stand(
            w,
            "suzanne",
            (x, 0.8, z),
            0.8,
            180.0 + yaw,
            "albedo=0.4,0.7,0.9",
        );
    } else {
        m.stand(w, "sphere", (x, 0.0, z), 1.0, yaw, "albedo=0.95,0.75,0.2");
    }
}

/// Portals that are not in walls: two spheres linked as a doorway inside
/// room (4, 0), a sphere in room (0, 2) that is a window onto one in room
/// (4, 3), and a bunny in room (1, 1) linked to a bunny in room (3, 2).
pub fn free_portals(w: &mut Writer, m: &mut Models) {
    let centre = |c: usize, r: usize| {
        let (x0, z0) = corner(c, r);
        (x0 + SIZE / 2.0, z0 + SIZE / 2.0)
    };
    let sphere = |w: &mut Writer, (x, z): (f64, f64), radius: f64, name: &str| {
        let attrs = format!("portal=true name={name}");
        w.place("portalsphere", [x, 1.3, z], [0.0; 3], [radius; 3], &attrs);
    };
    let (x, z) = centre(4, 0);
    sphere(w, (x - 2.5, z), 0.7, "sphere40a");
    sphere(w, (x + 2.5, z), 0.7, "sphere40b");
    w.link("sphere40a", "sphere40b", "doorway");
    sphere(w, centre(0, 2), 0.8, "sphere02");
    sphere(w, centre(4, 3), 0.8, "sphere43");
    w.link("sphere02", "sphere43", "window");
    let bunny = "portal=true albedo=0.9,0.9,0.9 name=";
    m.stand(
        w,
        "stanford-bunny",
        {
            let (x, z) = centre(1, 1);
            (x, 0.0, z)
        },
        1.6,
        0.0,
        &format!("{bunny}bunny11"),
    );
    m.stand(
        w,
        "stanford-bunny",
        {
            let (x, z) = centre(3, 2);
            (x, 0.0, z)
        },
        1.6,
        180.0,
        &format!("{bunny}bunny32"),
    );
    w.link("bunny11", "bunny32", "doorway");
}
