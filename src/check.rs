//! `raygate check LEVEL [--script FILE]`: everything a render or a script
//! run would refuse, found without rendering and without a GPU adapter.
//! The checks are those `render` and `play` run themselves (the level
//! loader, the frame's limits, the script parser and its pre-check, the
//! warnings), so `check` cannot pass what they would refuse.

use std::path::Path;

use scene::Level;
use world::World;

use crate::cli::CheckArgs;
use play::{precheck, script};

pub fn run(args: &CheckArgs) -> anyhow::Result<()> {
    let mut errors: Vec<String> = Vec::new();
    let world = match Level::load(&args.level) {
        Ok(level) => Some(checked_world(level, &args.level, &mut errors)),
        Err(e) => {
            errors.push(e.to_string());
            None
        }
    };
    let mut commands = None;
    if let Some(path) = &args.script {
        match script::load(path) {
            Ok(script) => {
                commands = Some(script.steps.len());
                if let Some(world) = &world {
                    let found = precheck::check(&script, world);
                    for warning in &found.warnings {
                        eprintln!("{warning}");
                    }
                    errors.extend(found.errors.iter().map(ToString::to_string));
                }
            }
            Err(e) => errors.push(format!("{e:#}")),
        }
    }
    for error in &errors {
        eprintln!("error: {error}");
    }
    let shown = args.level.display();
    anyhow::ensure!(
        errors.is_empty(),
        "check {shown}: {} problem(s) found",
        errors.len()
    );
    let world = world.expect("a level that loaded");
    println!("{}", summary(&world, &shown.to_string(), commands));
    Ok(())
}

/// The world as `render` and `play` build it, with what they would refuse
/// or warn of about it: the start camera's frame (the BVH depth against
/// the traversal stacks, the light paths), models that draw nothing, and
/// the gun's models, armed as the window arms them.
fn checked_world(level: Level, path: &Path, errors: &mut Vec<String>) -> World {
    let mut world = World::new(level);
    let camera = world.camera();
    if let Err(e) = world.frame(&camera, &trace::RenderSettings::default()) {
        errors.push(format!("{}: {e:#}", path.display()));
    }
    play::warnings::empty_models(world.level());
    let models = scene::files::parent(path).join("models");
    // Without them the window runs without the gun; a script's shots warn.
    let _ = world.arm_gun(&models);
    world
}

/// The one line a good check prints.
fn summary(world: &World, level: &str, commands: Option<usize>) -> String {
    let l = world.level();
    let portals = l.instances.iter().filter(|i| i.is_portal).count();
    let mut line = format!(
        "{level}: ok: {} instances ({portals} portals, {} links), {} lights",
        l.instances.len(),
        l.links.len(),
        l.lights.len()
    );
    if let Some(n) = commands {
        line += &format!("; script ok: {n} commands");
    }
    line
}
