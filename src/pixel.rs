//! `raygate ray LEVEL --pixel X,Y`: what one pixel of `render`'s image
//! sees. The camera is `render`'s (the level camera, through the same
//! code), the ray is the tracer's primary ray through that pixel's centre
//! (sample 0 of one sample per pixel, as `render` traces by default), and
//! the path is the ray query's, printed as `ray` prints it.

use serde_json::json;
use trace::RenderSettings;
use trace::query::{InstanceNames, LevelCoords, query};
use world::World;

use crate::cli::{RayArgs, ViewArgs};
use crate::query::path_json;

pub fn run(args: &RayArgs, (x, y): (u32, u32)) -> anyhow::Result<()> {
    // `render`'s own defaults.
    let defaults = crate::cli::DEFAULT_SIZE;
    let (width, height) = (
        args.width.unwrap_or(defaults.0),
        args.height.unwrap_or(defaults.1),
    );
    anyhow::ensure!(
        x < width && y < height,
        "--pixel {x},{y}: expected a pixel of the {width}x{height} image (x below {width}, y below {height})"
    );
    let mut world = World::load(&args.level)?;
    let view = ViewArgs {
        width,
        height,
        eye: None,
        target: None,
        up: None,
        fov: None,
        max_hops: args.max_hops,
        samples: None,
        scale: None,
    };
    let camera = crate::render::resolve_camera(world.level(), &args.level, &view)?;
    let max_hops = args.max_hops.unwrap_or(RenderSettings::default().max_hops);
    let settings = RenderSettings {
        width,
        height,
        max_hops,
        samples_per_pixel: 1,
        ..RenderSettings::default()
    };
    let frame = world.frame(&camera, &settings)?;
    let ray = trace::camera::primary_ray(&frame, x, y, 0);
    let coords = LevelCoords {
        origin: world.origin(),
        frame: world.level().frame,
    };
    let (eye, dir) = (
        coords.point_to_level(ray.origin),
        coords.direction_to_level(ray.dir),
    );
    let path = query(world.flat(), &frame, coords, eye, dir, max_hops);
    let mut out = path_json(&path, &InstanceNames::from_level(world.level()));
    out["pixel"] = json!([x, y]);
    out["image"] = json!([width, height]);
    println!("{out}");
    Ok(())
}
