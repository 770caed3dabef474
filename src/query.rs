//! `raygate ray` and `raygate walk`: the ray query and one travel step, as
//! JSON on stdout, in level coordinates.

use accel::layout::Frame;
use glam::DVec3;
use play::pose::{LevelPose, pose_json, vector_json as vector};
use serde_json::{Value, json};
use trace::RenderSettings;
use trace::query::{InstanceNames, LevelCoords, RayPath, query};
use trace::travel::{Pose, TravelRules, travel};

use world::World;

use crate::cli::{RayArgs, WalkArgs};

/// The level as a world framed from `eye` along `dir` (level coordinates):
/// the frame carries the tracer's tolerances and `max_hops`, and the flat
/// arrays are re-origined at the eye so that f32 coordinates are smallest
/// where the query starts.
fn framed(
    path: &std::path::Path,
    eye: DVec3,
    dir: DVec3,
    max_hops: u32,
) -> anyhow::Result<(World, Frame)> {
    let mut world = World::load(path)?;
    let settings = RenderSettings {
        max_hops,
        ..RenderSettings::default()
    };
    let frame = world.level().frame;
    let (eye, target) = (
        frame.point(eye.to_array()),
        frame.point((eye + dir).to_array()),
    );
    let camera = world::Camera::look_at(eye, target, scene::camera::DEFAULT_FOV_DEG);
    let frame = world.frame(&camera, &settings)?;
    Ok((world, frame))
}

pub fn run_ray(args: &RayArgs) -> anyhow::Result<()> {
    let (Some(eye), Some(dir)) = (args.eye, args.dir) else {
        anyhow::bail!("ray: --eye and --dir, or --pixel, are required");
    };
    // clap leaves `requires` unchecked where `--pixel` would conflict.
    anyhow::ensure!(
        args.width.is_none() && args.height.is_none(),
        "ray: --width and --height give the image of --pixel; with --eye and --dir there is none"
    );
    let (eye, dir) = (eye.0, dir.0);
    let max_hops = args.max_hops.unwrap_or(RenderSettings::default().max_hops);
    let (world, frame) = framed(&args.level, eye, dir, max_hops)?;
    let coords = LevelCoords {
        origin: world.origin(),
        frame: world.level().frame,
    };
    let path = query(world.flat(), &frame, coords, eye, dir, max_hops);
    println!(
        "{}",
        path_json(&path, &InstanceNames::from_level(world.level()))
    );
    Ok(())
}

/// The `ray` command's JSON for a path.
pub fn path_json(path: &RayPath, names: &InstanceNames) -> Value {
    let segments: Vec<Value> = path
        .segments
        .iter()
        .map(|s| {
            let hit = s.hit.as_ref();
            let index = hit.map(|h| h.instance as usize);
            json!({
                "origin": vector(s.origin),
                "direction": vector(s.direction),
                "t": s.t,
                "instance": index,
                "name": index.and_then(|i| names.names[i].clone()),
                "model": index.map(|i| names.models[i].clone()),
                "point": hit.map(|h| vector(h.point)),
                "normal": hit.map(|h| vector(h.normal)),
                "portal": hit.is_some_and(|h| h.portal),
                "mirror": hit.and_then(|h| h.mirror),
            })
        })
        .collect();
    json!({ "segments": segments, "end": path.end.as_str() })
}

pub fn run_walk(args: &WalkArgs) -> anyhow::Result<()> {
    let (eye, target, displacement) = (args.eye.0, args.target.0, args.displacement.0);
    anyhow::ensure!(
        scene::camera::look_ok(eye, target),
        "--eye and --target: expected {}, found eye {eye} and target {target}",
        scene::camera::TARGET_RULE
    );
    let rules = TravelRules {
        radius: args.radius.unwrap_or(trace::travel::DEFAULT_RADIUS),
        max_hops: args.max_hops.unwrap_or(RenderSettings::default().max_hops),
    };
    let (world, frame) = framed(&args.level, eye, target - eye, rules.max_hops)?;
    let coords = LevelCoords {
        origin: world.origin(),
        frame: world.level().frame,
    };
    let forward = coords.direction_to_flat(target - eye);
    let start = Pose::new(coords.point_to_flat(eye), forward, glam::Vec3::Y);
    let moved = travel(
        world.flat(),
        &frame,
        start,
        coords.direction_to_flat(displacement),
        &rules,
    );
    let pose = moved.pose;
    let out = pose_json(&LevelPose {
        eye: coords.point_to_level(pose.position),
        forward: coords.direction_to_level(pose.forward),
        up: coords.direction_to_level(pose.up),
        scale: pose.scale as f64,
        crossed: moved.crossed,
    });
    println!("{out}");
    Ok(())
}
