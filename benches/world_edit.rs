//! What one edit of a live world costs: moving one instance (its record
//! and the top level rebuilt, bottom levels kept) and then writing only
//! the GPU buffers the edit dirtied, on scene0 and on a generated level
//! of 1,000 instances. `cargo bench --bench world_edit`; medians of
//! `RAYGATE_BENCH_RUNS` edits (default 200).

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

/// What an edit is called and the instance it moves.
type Edit = (&'static str, usize);

/// Alternates instance `index` between two placements, so every edit
/// changes something.
fn mover(world: &World, index: usize) -> impl FnMut(&mut World) + use<> {
    let home = world.level().instances[index].placement;
    let away = Placement {
        position: [home.position[0] + 0.5, home.position[1], home.position[2]],
        ..home
    };
    let mut flip = false;
    move |w: &mut World| {
        flip = !flip;
        w.move_instance(index, if flip { away } else { home })
            .unwrap_or_else(|e| panic!("{e}"));
    }
}

fn main() {
    let runs = runs(200);
    let timer = support::gpu::GpuTimer::new();
    println!("## World edit cost (median of {runs})\n");
    println!("{}", machine());
    if let Some(t) = &timer {
        println!("GPU: {}", t.adapter());
    }
    println!();
    println!("| level | instances | edit | CPU ms | CPU + upload ms |");
    println!("|---|---|---|---|---|");
    let cases: [(&str, Level, [Edit; 2]); 2] = [
        (
            "scene0",
            level("scene0.txt"),
            [("move the cube", 1), ("move a portal", 15)],
        ),
        (
            "generated",
            thousand(),
            [("move a cube", 500), ("move a portal", 1)],
        ),
    ];
    for (name, level, edits) in cases {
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
        for (what, index) in edits {
            let mut step = mover(&world, index);
            let cpu = median_ms(runs, || step(&mut world));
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
            println!("| {name} | {count} | {what} | {cpu:.3} | {upload} |");
        }
    }
}
