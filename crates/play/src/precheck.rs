//! A script checked against the world it will have, before any window
//! opens: each command in order against the instances the level has plus
//! those the earlier commands add (`place` adds `portal1`/`portal2` when
//! the gun is armed, `throw` a ball), without tracing or rendering. What
//! only the frames can tell (whether a shot finds a wall) is assumed to
//! succeed. Every problem is reported, with `file:line:column`.

use std::path::Path;

use world::World;

use super::script::{Command, Script, ScriptError, Step};

/// What the check found: errors refuse the run, warnings do not.
#[derive(Debug, Default)]
pub struct Findings {
    pub errors: Vec<ScriptError>,
    pub warnings: Vec<ScriptError>,
}

/// The instances as the script will see them: names and portal flags.
struct Simulated {
    names: Vec<Option<String>>,
    portals: Vec<bool>,
    /// The gun's models are loaded, so `place` and `throw` add instances.
    armed: bool,
}

impl Simulated {
    fn new(world: &World) -> Simulated {
        let level = world.level();
        let has = |model: &str| level.mesh_names.iter().any(|n| n == model);
        Simulated {
            names: level.instances.iter().map(|i| i.name.clone()).collect(),
            portals: level.instances.iter().map(|i| i.is_portal).collect(),
            armed: has(world::PORTAL_MODEL) && has(world::BALL_MODEL),
        }
    }

    /// The instance called `name` (its `name=`, else its index), as the
    /// runner resolves it.
    fn resolve(&self, name: &str) -> Result<usize, String> {
        if let Some(i) = self.names.iter().position(|n| n.as_deref() == Some(name)) {
            return Ok(i);
        }
        match name.parse::<usize>() {
            Ok(i) if i < self.names.len() => Ok(i),
            _ => Err(format!(
                "no instance {name:?} at this point of the script: expected an instance's name= or an index below {}",
                self.names.len()
            )),
        }
    }

    fn add(&mut self, name: Option<String>, portal: bool) {
        self.names.push(name);
        self.portals.push(portal);
    }
}

/// Checks every command of `script` against `world` (the level as loaded,
/// the gun armed as the window arms it).
pub fn check(script: &Script, world: &World) -> Findings {
    let mut sim = Simulated::new(world);
    let mut found = Findings::default();
    for step in &script.steps {
        check_step(script, world, step, &mut sim, &mut found);
    }
    found
}

/// [`check`], its warnings printed; all its errors as one, which refuses
/// the run before a window opens.
pub fn enforce(script: &Script, world: &World) -> anyhow::Result<()> {
    let found = check(script, world);
    for warning in &found.warnings {
        eprintln!("{warning}");
    }
    let errors: Vec<String> = found.errors.iter().map(ToString::to_string).collect();
    anyhow::ensure!(errors.is_empty(), "{}", errors.join("\n"));
    Ok(())
}

fn check_step(
    script: &Script,
    world: &World,
    step: &Step,
    sim: &mut Simulated,
    found: &mut Findings,
) {
    let mut error = |token: usize, message: String| {
        found.errors.push(script.error(step, token, message));
    };
    match &step.command {
        Command::Set { name, .. } => {
            if let Err(e) = sim.resolve(name) {
                error(1, format!("set: {e}"));
            }
        }
        Command::Link { a, b, .. } => {
            let mut ends = Vec::new();
            for (token, name) in [(1, a), (2, b)] {
                match sim.resolve(name) {
                    Ok(i) if sim.portals[i] => ends.push(i),
                    Ok(i) => error(
                        token,
                        format!(
                            "link: instance {name:?} ({i}) is not a portal: expected a portal (an instance with portal=true)"
                        ),
                    ),
                    Err(e) => error(token, format!("link: {e}")),
                }
            }
            if let [x, y] = ends[..]
                && x == y
            {
                error(
                    2,
                    format!(
                        "link: {a:?} and {b:?} are the same portal: expected two different portals"
                    ),
                );
            }
        }
        // A second shot of the same colour moves the portal it placed.
        Command::Place(colour) if sim.armed && sim.resolve(colour.name()).is_err() => {
            sim.add(Some(colour.name().to_string()), true);
        }
        Command::Throw if sim.armed => sim.add(None, false),
        Command::Place(_) | Command::Throw if !sim.armed => {
            let message = format!(
                "warning: the portal gun is off (its models {:?} and {:?} are not beside the level): this shot will be refused",
                world::PORTAL_MODEL,
                world::BALL_MODEL
            );
            found.warnings.push(script.error(step, 0, message));
        }
        Command::Screenshot(_) | Command::Save(_) if cfg!(target_arch = "wasm32") => {
            let message =
                "a page has no files to write: screenshot and save are the native window's";
            error(0, message.to_string());
        }
        Command::Screenshot(path) => {
            if let Err(e) = crate::output::check_target(path, "screenshot") {
                error(1, format!("{e:#}"));
            }
        }
        Command::Save(path) => match crate::output::check_writable(path, "save") {
            Err(e) => error(1, format!("{e:#}")),
            Ok(()) => {
                if let Some(warning) = missing_models(world, path) {
                    found.warnings.push(script.error(step, 1, warning));
                }
            }
        },
        _ => {}
    }
}

/// The warning for a level saved at `path` whose folder lacks models the
/// world uses: the saved level would not load until they are copied.
pub fn missing_models(world: &World, path: &Path) -> Option<String> {
    let dir = scene::files::parent(path).join("models");
    let missing: Vec<String> = world
        .level()
        .mesh_names
        .iter()
        .filter(|name| {
            !["obj", "ply"]
                .iter()
                .any(|ext| dir.join(format!("{name}.{ext}")).is_file())
        })
        .map(|name| format!("{name:?}"))
        .collect();
    (!missing.is_empty()).then(|| {
        format!(
            "warning: save {}: {} has no model {}: the saved level will not load until they are copied there",
            path.display(),
            dir.display(),
            missing.join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn models() -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels/models")
    }

    /// Two cubes (`a`, `b`) and a portal pair, the gun armed.
    fn world() -> World {
        let text = "% ModelCount: 4\ncube 0 0 0 0 0 0 1 1 1 name=a\ncube 3 0 0 0 0 0 1 1 1 name=b\n\
                    planeforward 0 0 5 0 0 0 1 1 1 portal=true name=p\n\
                    planeforward 9 0 5 0 0 0 1 1 1 portal=true name=q\n";
        let mut world = World::new(scene::Level::parse(text, "l.txt", &models()).unwrap());
        world.arm_gun(&models()).unwrap();
        world
    }

    fn findings(text: &str) -> Findings {
        let file = Path::new("s.txt");
        let steps = super::super::script::parse_steps(text, file).unwrap();
        let script = Script {
            file: file.to_path_buf(),
            steps,
        };
        check(&script, &world())
    }

    fn errors(text: &str) -> Vec<String> {
        findings(text)
            .errors
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    #[test]
    fn names_a_place_creates_are_known_after_it_not_before() {
        // Refused before the fix, though portal1 exists by then.
        assert!(errors("place 1\nset portal1 0 0 0 0 0 0 1 1 1\n").is_empty());
        assert!(errors("place 1\nplace 2\nlink portal1 portal2\n").is_empty());
        let e = errors("set portal1 0 0 0 0 0 0 1 1 1\nplace 1\n");
        assert_eq!(e.len(), 1, "{e:?}");
        assert!(
            e[0].starts_with("s.txt:1:5: set: no instance \"portal1\""),
            "{e:?}"
        );
        // A thrown ball is the next index.
        assert!(errors("throw\nset 4 0 0 0 0 0 0 1 1 1\n").is_empty());
        assert_eq!(errors("set 4 0 0 0 0 0 0 1 1 1\n").len(), 1);
    }

    #[test]
    fn links_of_non_portals_and_missing_instances_are_refused_with_their_place() {
        let e = errors("pose\nlink a p\nlink p nothing\nlink p p\n");
        assert_eq!(e.len(), 3, "{e:?}");
        assert!(
            e[0].starts_with("s.txt:2:6: link: instance \"a\" (0) is not a portal"),
            "{e:?}"
        );
        assert!(
            e[1].starts_with("s.txt:3:8: link: no instance \"nothing\""),
            "{e:?}"
        );
        assert!(
            e[2].starts_with("s.txt:4:8: link: \"p\" and \"p\" are the same portal"),
            "{e:?}"
        );
        assert!(errors("link p q window\n").is_empty());
    }

    #[test]
    fn saves_and_screenshots_nowhere_are_refused_and_missing_models_warned() {
        let dir = std::env::temp_dir().join(format!("raygate-precheck-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("folder.txt")).unwrap();
        let d = dir.display();
        let text = format!(
            "save {d}/missing/x.txt\nsave {d}/folder.txt\nscreenshot {d}/x.jpg\nsave {d}/ok.txt\n"
        );
        let found = findings(&text);
        let e: Vec<String> = found.errors.iter().map(ToString::to_string).collect();
        assert_eq!(e.len(), 3, "{e:?}");
        assert!(
            e[0].starts_with("s.txt:1:6: save ") && e[0].contains("expected an existing folder"),
            "{e:?}"
        );
        assert!(
            e[1].starts_with("s.txt:2:6: save ") && e[1].contains("found a folder"),
            "{e:?}"
        );
        assert!(
            e[2].starts_with("s.txt:3:12: screenshot ") && e[2].contains("PNG"),
            "{e:?}"
        );
        let w: Vec<String> = found.warnings.iter().map(ToString::to_string).collect();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].starts_with("s.txt:4:6: warning: save ") && w[0].contains("\"cube\""),
            "{w:?}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
