//! `save` round trip: every level in `levels/` saved and loaded again is
//! the same world (bit-equal numbers) and renders the same image.

mod common;

use common::{image_of, level, parse};
use scene::{Level, LinkMapping, Placement};
use world::World;

const LEVELS: [&str; 6] = [
    "scene0.txt",
    "scene0-colour.txt",
    "corridor.txt",
    "bunny-igea.txt",
    "bunny-closeup.txt",
    "bunny-portal.txt",
];

/// Compares what a level says, meshes by model name (a reload numbers
/// them in first-use order).
fn assert_same_level(a: &Level, b: &Level) {
    assert_eq!(a.name, b.name);
    assert_eq!(a.instances.len(), b.instances.len());
    for (i, (x, y)) in a.instances.iter().zip(&b.instances).enumerate() {
        assert_eq!(a.mesh_names[x.mesh], b.mesh_names[y.mesh], "instance {i}");
        assert_eq!(x.placement, y.placement, "instance {i}");
        assert_eq!(x.world_from_object, y.world_from_object, "instance {i}");
        assert_eq!(x.albedo, y.albedo, "instance {i}");
        assert_eq!(x.is_portal, y.is_portal, "instance {i}");
        assert_eq!(x.tint, y.tint, "instance {i}");
        assert_eq!(x.name, y.name, "instance {i}");
    }
    assert_eq!(a.links.len(), b.links.len());
    for (x, y) in a.links.iter().zip(&b.links) {
        assert_eq!((x.a, x.b, x.mapping), (y.a, y.b, y.mapping));
        assert_eq!(x.rotation, y.rotation);
    }
    assert_eq!(a.lights, b.lights);
    assert_eq!(a.ambient, b.ambient);
    assert_eq!(a.fog, b.fog);
    assert_eq!(a.terminal, b.terminal);
    assert_eq!(a.start_camera(), b.start_camera());
}

#[test]
fn every_level_saved_loads_to_the_same_world() {
    for name in LEVELS {
        let world = World::new(level(name));
        let text = world.to_level_text();
        let again = parse(&text);
        assert_same_level(world.level(), &again);
        assert_eq!(
            image_of(world.level()),
            image_of(&again),
            "{name}: the same image, pixel for pixel"
        );
        assert_eq!(
            World::new(again).to_level_text(),
            text,
            "{name}: a fixed point"
        );
    }
}

#[test]
fn an_edited_world_saved_loads_to_the_edited_world() {
    let mut world = World::new(level("scene0-colour.txt"));
    world
        .move_instance(
            2,
            Placement {
                position: [-5.0, 0.1, 6.3],
                rotation_deg: [12.5, 0.1, 7.0],
                scale: [0.7, 1.3, 0.9],
            },
        )
        .unwrap();
    world
        .link(15, 14, LinkMapping::Euler([0.0, 170.0, 0.3]))
        .unwrap();
    let mut extra = world.level().instances[1].clone();
    extra.placement.position = [-8.5, -1.5, 2.0];
    extra.albedo = glam::Vec3::new(0.3, 0.7, 0.123);
    world.add_instance(extra).unwrap();
    world.remove_instance(0).unwrap();
    let mut spec = world.level().start_camera();
    spec.eye.x += 0.25;
    spec.up = glam::DVec3::new(0.3, 1.0, -0.2);
    world.set_camera(spec);
    let again = parse(&world.to_level_text());
    assert_same_level(world.level(), &again);
    assert_eq!(image_of(world.level()), image_of(&again));
}

#[test]
fn an_unlinked_portal_is_saved_as_a_surface() {
    let mut world = World::new(level("scene0.txt"));
    world.unlink(14).unwrap();
    let again = parse(&world.to_level_text());
    assert!(again.links.is_empty());
    assert!(!again.instances[14].is_portal && !again.instances[15].is_portal);
    assert_eq!(image_of(world.level()), image_of(&again));
}

#[test]
fn save_writes_a_file_and_reports_where_it_cannot() {
    let world = World::new(level("corridor.txt"));
    let dir = std::env::temp_dir().join(format!("world-save-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("corridor.txt");
    world.save(&path).unwrap();
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        world.to_level_text()
    );
    let err = world.save(&dir.join("missing/x.txt")).unwrap_err();
    assert!(err.to_string().contains("missing"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A scratch folder holding `corridor.txt` with `old` in it.
fn folder_with_old_level(name: &str, old: &[u8]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("world-save-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("corridor.txt"), old).unwrap();
    dir
}

fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// Run by [`a_save_past_a_file_size_limit_keeps_the_old_level`] in a child
/// process under that limit; does nothing on its own.
#[test]
#[ignore = "run by a_save_past_a_file_size_limit_keeps_the_old_level"]
fn save_into_the_folder_named_by_the_environment() {
    let Ok(dir) = std::env::var("RAYGATE_SAVE_INTO") else {
        return;
    };
    let world = World::new(level("scene0.txt"));
    let err = world.save(&std::path::Path::new(&dir).join("corridor.txt"));
    println!("result: {err:?}");
}

/// The save used to truncate the old level before writing: under a file
/// size limit (with `SIGXFSZ` ignored, as raygate does) the old file was
/// lost. Now the old file stays, the error is reported and no temporary
/// file is left.
#[cfg(unix)]
#[test]
fn a_save_past_a_file_size_limit_keeps_the_old_level() {
    let old = b"old level\n";
    let dir = folder_with_old_level("limit", old);
    assert!(World::new(level("scene0.txt")).to_level_text().len() > 1024);
    let exe = std::env::current_exe().unwrap();
    // An ignored signal stays ignored across exec; `ulimit -f` counts KiB.
    let script = "trap '' XFSZ; ulimit -f 1; exec \"$0\" --ignored --exact \
                  save_into_the_folder_named_by_the_environment --nocapture";
    let out = std::process::Command::new("bash")
        .args(["-c", script])
        .arg(&exe)
        .env("RAYGATE_SAVE_INTO", &dir)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("result: Err(Write"), "{stdout}");
    assert!(stdout.contains("File too large"), "{stdout}");
    assert_eq!(std::fs::read(dir.join("corridor.txt")).unwrap(), old);
    assert_eq!(entries(&dir), ["corridor.txt"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `std::fs::write` on a FIFO blocked until a reader came: the save now
/// refuses what is not a regular file, at once, and leaves it in place.
#[cfg(unix)]
#[test]
fn a_save_onto_a_fifo_is_refused_without_blocking() {
    let dir = folder_with_old_level("fifo", b"");
    let fifo = dir.join("level.txt");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.unwrap().success());
    let err = World::new(level("corridor.txt")).save(&fifo).unwrap_err();
    assert!(err.to_string().contains("found a FIFO"), "{err}");
    assert_eq!(entries(&dir), ["corridor.txt", "level.txt"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A camera that became non-finite is never written (`% Camera: NaN`
/// would not load).
#[test]
fn a_non_finite_camera_is_not_saved() {
    let dir = folder_with_old_level("nan", b"old\n");
    let mut world = World::new(level("corridor.txt"));
    let mut spec = world.level().start_camera();
    spec.eye.x = f64::NAN;
    world.set_camera(spec);
    let err = world.save(&dir.join("corridor.txt")).unwrap_err();
    assert!(err.to_string().contains("camera"), "{err}");
    assert_eq!(std::fs::read(dir.join("corridor.txt")).unwrap(), b"old\n");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A camera set from a pose, saved, loaded and set again from the loaded
/// level's camera used to change in its last digits (the target written is
/// `eye + forward`, whose forward reads back a rounding away, and the image
/// up was written where the up reference was meant): saving twice gives
/// the same text now.
#[test]
fn a_saved_camera_saved_again_is_the_same_text() {
    use glam::DVec3;
    let mut world = World::new(level("scene0.txt"));
    let camera = world::Camera {
        eye: DVec3::new(0.1, 0.7, -2.3),
        forward: DVec3::new(0.3, -0.2, 0.9).normalize(),
        up: DVec3::Y,
        fov_deg: 60.0,
    };
    // The naive round trip drifts: why the level's own spec is kept.
    let naive = world::Camera::from_spec(&camera.spec());
    assert_ne!(world::Camera::from_spec(&naive.spec()), naive);
    world.set_camera_pose(&camera);
    let text = world.to_level_text();
    let mut again = World::new(parse(&text));
    let loaded = again.camera();
    again.set_camera_pose(&loaded);
    assert_eq!(again.to_level_text(), text);
}
