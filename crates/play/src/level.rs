//! The levels the window shows, readied for it: the gun armed and the
//! coordinates camera-relative, at the start and whenever the host offers
//! another.

use std::path::Path;

use world::{Camera, World};

use crate::gun;
use crate::host::{Host, Offered};
use crate::options::PlayOptions;
use crate::switch::RASTER_REMEDY;

/// The window's first level, readied around `camera`, warned about as
/// `render` warns (empty models, what `--renderer` leaves out) and a
/// script checked against it, before any window or display is needed.
pub fn first(
    world: World,
    camera: &Camera,
    host: &mut dyn Host,
    opts: &PlayOptions,
) -> anyhow::Result<World> {
    let mut world = ready(world, camera, host);
    let first = world.frame(camera, &trace::RenderSettings::default())?;
    crate::warnings::empty_models(world.level());
    let scene = (world.level(), world.flat());
    crate::warnings::raster_image(opts.renderer, scene, &first, RASTER_REMEDY);
    if let Some(script) = &opts.script {
        crate::precheck::enforce(script, &world)?;
    }
    Ok(world)
}

/// `world` armed from `host`'s gun models and readied around `camera`.
pub fn ready(mut world: World, camera: &Camera, host: &mut dyn Host) -> World {
    gun::arm(&mut world, host.gun_models());
    prepared(world, camera)
}

/// `world` ready for the window: camera-relative coordinates, as `raygate
/// render` uses (f32 keeps its precision near the eye wherever the level
/// sits), re-expressed around the eye once it has moved a twentieth of the
/// level; nothing dirty (a renderer uploads everything at its start).
fn prepared(mut world: World, camera: &Camera) -> World {
    let (lo, hi) = world.level().bounds();
    world.set_origin(camera.eye);
    world.set_reorigin_distance(((hi - lo).length() * 0.05).max(1.0));
    world.take_dirty();
    world
}

/// What the window takes from a level `offered`: its world, the camera
/// another level brings (a reload keeps the window's) and the line that
/// says what came (`path`: the level file the window started on).
pub fn taken(offered: Offered, path: &Path) -> (World, Option<Camera>, String) {
    match offered {
        Offered::Reloaded(world) => (world, None, format!("reloaded {}", path.display())),
        Offered::Opened(world) => {
            let message = format!("opened {}", world.level().name);
            let camera = world.camera();
            (world, Some(camera), message)
        }
    }
}
