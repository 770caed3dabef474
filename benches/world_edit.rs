//! What one edit of a live world costs: moving one instance (its record
//! changed, the top level refit along its leaf, bottom levels kept), and
//! adding and removing one (a leaf inserted into and taken out of the top
//! level, the boxes above refit; rebuilt only when that would spoil the
//! tree), then writing
//! only the GPU buffers the edit dirtied, on scene0 and on a generated level
//! of 1,000 instances. `cargo bench --bench world_edit`; medians of
//! `RAYGATE_BENCH_RUNS` edits (default 200).

#[path = "support/progress.rs"]
mod progress;
use progress::say;

mod support;

use std::path::PathBuf;

use scene::{Level, Placement};
use support::*;
use world::World;

/// A 10 × 10 × 10 grid of cubes and spheres plus a linked portal pair:
/// 1,000 instances in all.
fn thousand() -> Level {
    let mut text = String::from("% Link: 0 1 doorway\n");
    text.push_str("portalsphere -4 0 0 0 0 0 1 1 1\nportalsphere 34 0 0 0 0 0 1 1 1\n");
    for i in 0..998 {
        let (x, y, z) = (i % 10, (i / 10) % 10, i / 100);
        let model = if i % 3 == 0 { "sphere" } else { "cube" };
        text.push_str(&format!(
            "{model} {} {} {} 0 {} 0 0.8 0.8 0.8\n",
            3 * x,
            3 * y,
            3 * z,
            i % 90
        ));
    }
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    Level::parse(&text, "thousand", &models).unwrap_or_else(|e| panic!("{e}"))
}

/// One edit, repeated: each call changes the world.
type Step = Box<dyn FnMut(&mut World)>;

/// Alternates instance `index` between its placement and one nudged by
/// half a unit, so every call moves it (and the top level is refit).
fn mover(world: &World, index: usize) -> Step {
    let home = world.level().instances[index].placement;
    let away = Placement {
        position: home.position.map(|v| v + 0.5),
        ..home
    };
    let mut flip = false;
    Box::new(move |w: &mut World| {
        flip = !flip;
        w.move_instance(index, if flip { away } else { home })
            .unwrap_or_else(|e| panic!("{e}"));
    })
}

/// Adds a copy of instance `index` and removes it again: two top-level
/// edits in place, and every array they dirty uploaded.
fn add_remove(world: &World, index: usize) -> Step {
    let mut copy = world.level().instances[index].clone();
    copy.name = None;
    copy.placement.position = copy.placement.position.map(|v| v + 0.5);
    Box::new(move |w: &mut World| {
        let i = w
            .add_instance(copy.clone())
            .unwrap_or_else(|e| panic!("{e}"));
        w.remove_instance(i).unwrap_or_else(|e| panic!("{e}"));
    })
}

/// Adds a new copy of instance `index` each call, each at its own place
/// (an exact copy would get no leaf and cost less): one edit a call.
fn adder(world: &World, index: usize) -> Step {
    let mut copy = world.level().instances[index].clone();
    copy.name = None;
    let mut count = 0;
    Box::new(move |w: &mut World| {
        count += 1;
        let mut c = copy.clone();
        c.placement.position = c.placement.position.map(|v| v + 0.5 + count as f64 * 1e-3);
        w.add_instance(c).unwrap_or_else(|e| panic!("{e}"));
    })
}

/// Removes the last instance each call (what [`adder`] added): one edit
/// a call.
fn remover() -> Step {
    Box::new(|w: &mut World| {
        let last = w.level().instances.len() - 1;
        w.remove_instance(last).unwrap_or_else(|e| panic!("{e}"));
    })
}

/// The edits timed on `world`: what each is called and the step. The
/// adds run first and the removes take the same number away again, so
/// the level grows by at most twice the run count in between.
fn edits(world: &World, cube: usize, portal: usize) -> Vec<(&'static str, Step)> {
    vec![
        ("move a cube", mover(world, cube)),
        ("move a portal", mover(world, portal)),
        ("add + remove a cube", add_remove(world, cube)),
        ("add a cube", adder(world, cube)),
        ("remove the last instance", remover()),
    ]
}

fn main() {
    let _bar = progress::shown();
    let runs = runs(200);
    let timer = support::gpu::GpuTimer::new();
    say!("## World edit cost (median of {runs})\n");
    say!("{}", machine());
    if let Some(t) = &timer {
        say!("GPU: {}", t.adapter());
    }
    say!();
    say!("| level | instances | edit | CPU ms | of which last top level ms | CPU + upload ms |");
    say!("|---|---|---|---|---|---|");
    // (name, level, a cube's index, a portal's index)
    let cases = [
        ("scene0", level("scene0.txt"), 1, 15),
        ("generated", thousand(), 500, 1),
    ];
    for (name, level, cube, portal) in cases {
        let count = level.instances.len();
        let mut world = World::new(level);
        let camera = world.camera();
        let settings = trace::RenderSettings {
            width: 64,
            height: 36,
            ..trace::RenderSettings::default()
        };
        let frame = world.frame(&camera, &settings).unwrap();
        world.take_dirty();
        let mut renderer = timer.as_ref().map(|t| t.renderer(world.flat(), &frame));
        for (what, mut step) in edits(&world, cube, portal) {
            let mut tlas = Vec::new();
            let cpu = median_ms(runs, || {
                step(&mut world);
                tlas.push(world.accel().times.tlas.as_secs_f64() * 1e3);
            });
            let tlas = median(&mut tlas);
            world.take_dirty();
            let upload = renderer.as_mut().map(|r| {
                median_ms(runs, || {
                    step(&mut world);
                    let dirty = world.take_dirty();
                    r.update(world.flat(), dirty).unwrap();
                    let ctx = r.context();
                    let submission = ctx.queue.submit([]);
                    ctx.device
                        .poll(wgpu::PollType::Wait {
                            submission_index: Some(submission),
                            timeout: None,
                        })
                        .unwrap();
                })
            });
            let upload = upload.map_or("no GPU".into(), |ms| format!("{ms:.3}"));
            say!("| {name} | {count} | {what} | {cpu:.3} | {tlas:.3} | {upload} |");
        }
    }
}
