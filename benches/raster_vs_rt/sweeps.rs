//! The sweeps: each row the four renderers timed alike on one frame, with
//! their error against the converged CPU reference and their allocations.
//! `RAYGATE_BENCH_FULL=1` runs every point (depth 0-16 at every step, up
//! to 1920x1080, the 3 M-triangle large level); the default run keeps a
//! subset, short enough to run often.

use crate::progress::say;

use accel::layout::Frame;
use accel::{BuildQuality, FlatScene, SceneAccel};

use crate::levels::{camera, frame_at, pairs_level, tree_camera, tree_level};
use crate::measure::{Job, Outcome, cpu_bytes};
use crate::report::{Sweep, header, row};
use crate::support::{level, start_view};
use crate::{Bench, HEIGHT, SIZE, WIDTH, converged};

/// Whether `RAYGATE_BENCH_FULL` asks for every point.
pub fn full() -> bool {
    std::env::var("RAYGATE_BENCH_FULL").is_ok_and(|v| v != "0" && !v.is_empty())
}

impl Bench {
    /// One row: the four renderers on `frame` at `samples` per pixel
    /// against the converged reference, printed.
    pub fn row(&self, label: &str, scene: &FlatScene, frame: &Frame, samples: u32) {
        let _ = self.point(label, scene, frame, samples);
    }

    /// [`Bench::row`], returning the cells for a sweep's plot.
    pub fn point(
        &self,
        label: &str,
        scene: &FlatScene,
        frame: &Frame,
        samples: u32,
    ) -> [Outcome; 4] {
        self.row_against(label, (scene, frame, samples), 1)
    }

    /// [`Bench::row`] against a reference of `reference_samples` per pixel.
    pub fn against(&self, label: &str, job: (&FlatScene, &Frame, u32), reference_samples: u32) {
        let _ = self.row_against(label, job, reference_samples);
    }

    fn row_against(
        &self,
        label: &str,
        (scene, frame, samples): (&FlatScene, &Frame, u32),
        reference_samples: u32,
    ) -> [Outcome; 4] {
        let reference = converged(scene, frame, reference_samples);
        let job = Job {
            scene,
            frame,
            samples,
        };
        let cells = self.measure(&job, &reference);
        row(label, &cells, cpu_bytes(scene, frame));
        cells
    }
}

fn depths() -> Vec<u32> {
    if full() {
        (0..=16).collect()
    } else {
        vec![0, 1, 2, 4, 8, 12, 16]
    }
}

/// Recursion depth on a chain (the corridor of facing portals: one view
/// per level) and on a branching tree (two portals in every view).
pub fn depth(bench: &Bench) -> (Sweep, Sweep) {
    say!("## Recursion depth: a chain (levels/corridor.txt, facing portals)\n");
    header("max_hops");
    let corridor = level("corridor.txt");
    let accel = SceneAccel::build(&corridor, BuildQuality::default());
    let cam = camera([0.0, 0.0, 5.0], [0.0, 0.0, 10.0], 60.0);
    let mut chain = Sweep::default();
    for hops in depths() {
        let frame = frame_at(&corridor, &accel, &cam, hops, SIZE);
        let cells = bench.point(&hops.to_string(), &accel.flat, &frame, 1);
        chain.push(hops.into(), &cells);
    }
    say!("\n## Recursion depth: a branching tree (two portals in every view)\n");
    header("max_hops");
    let tree = tree_level();
    let accel = SceneAccel::build(&tree, BuildQuality::default());
    let mut branching = Sweep::default();
    for hops in depths() {
        let frame = frame_at(&tree, &accel, &tree_camera(), hops, SIZE);
        let cells = bench.point(&hops.to_string(), &accel.flat, &frame, 1);
        branching.push(hops.into(), &cells);
    }
    (chain, branching)
}

/// Frame time against the number of portal pairs in view.
pub fn pairs(bench: &Bench) -> Sweep {
    say!("\n## Portal pairs in view (max_hops 2)\n");
    header("pairs");
    let mut sweep = Sweep::default();
    for n in [1, 2, 4, 8, 16] {
        let lvl = pairs_level(n, "");
        let accel = SceneAccel::build(&lvl, BuildQuality::default());
        let cam = camera([0.0, 0.5, -4.0], [0.0, 0.5, 6.0], 60.0);
        let frame = frame_at(&lvl, &accel, &cam, 2, SIZE);
        let cells = bench.point(&n.to_string(), &accel.flat, &frame, 1);
        sweep.push(n as f64, &cells);
    }
    sweep
}

/// Frame time against the image size: scene0's sphere portal at 3 units.
pub fn resolution(bench: &Bench) {
    say!("\n## Resolution (scene0-colour.txt, its sphere portal at 3 units, max_hops 16)\n");
    header("size");
    let sphere = level("scene0-colour.txt");
    let accel = SceneAccel::build(&sphere, BuildQuality::default());
    let cam = camera([0.0, 0.06, 5.49], [0.0, 0.0, 8.49], 60.0);
    let mut sizes = vec![(WIDTH, HEIGHT), (640, 360)];
    if full() {
        sizes.extend([(1280, 720), (1920, 1080)]);
    }
    for size in sizes {
        let frame = frame_at(&sphere, &accel, &cam, 16, size);
        bench.row(&format!("{}x{}", size.0, size.1), &accel.flat, &frame, 1);
    }
}

/// Frame time against the scene's triangles, each level from its own
/// camera (raster draws the whole scene in every view).
pub fn triangles(bench: &Bench) {
    say!("\n## Triangle count (each level's start view, max_hops 16)\n");
    header("level (triangles)");
    let mut names = vec!["scene0-colour.txt", "bunny-portal.txt"];
    if full() {
        names.push("large.txt");
    }
    for name in names {
        let (_, accel, frame) = start_view(name, WIDTH, HEIGHT);
        let frame = Frame {
            max_hops: 16,
            ..frame
        };
        let tris = accel.flat.triangles.len();
        bench.row(&format!("{name} ({tris})"), &accel.flat, &frame, 1);
    }
}

/// Frame time against the camera's distance to a flat portal and to
/// scene0's sphere portal (the seed's Figure 18).
pub fn distance(bench: &Bench) -> Vec<crate::support::plot::Series> {
    say!("\n## Distance to a portal (max_hops 16)\n");
    header("level, distance");
    let flat = pairs_level(1, "");
    let accel = SceneAccel::build(&flat, BuildQuality::default());
    let mut flat_sweep = Sweep::default();
    for d in [8.0, 4.0, 2.0, 1.0, 0.5] {
        let cam = camera([0.0, 0.0, 6.0 - d], [0.0, 0.0, 6.0], 60.0);
        let frame = frame_at(&flat, &accel, &cam, 16, SIZE);
        let cells = bench.point(&format!("flat pair, {d}"), &accel.flat, &frame, 1);
        flat_sweep.push(d, &cells);
    }
    let sphere = level("scene0-colour.txt");
    let accel = SceneAccel::build(&sphere, BuildQuality::default());
    let mut sphere_sweep = Sweep::default();
    for d in [6.0, 3.0, 2.0, 1.5] {
        let cam = camera([0.0, 0.02 * d, 8.49 - d], [0.0, 0.0, 8.49], 60.0);
        let frame = frame_at(&sphere, &accel, &cam, 16, SIZE);
        let cells = bench.point(&format!("scene0 sphere, {d}"), &accel.flat, &frame, 1);
        sphere_sweep.push(d, &cells);
    }
    let mut series = flat_sweep.series(", flat pair");
    series.extend(sphere_sweep.series(", scene0 sphere"));
    series
}

/// Samples per pixel of the antialiased reference.
const REFERENCE_SAMPLES: u32 = 64;

/// MSAA 1 and 4 against 1 and 4 samples per pixel, against a 64-sample
/// CPU reference (the hybrid takes one sample only).
pub fn msaa(bench: &Bench) {
    say!("\n## Samples per pixel: MSAA 1/4 against 1/4 traced samples (reference: 64 samples)\n");
    header("view, samples");
    let flat = pairs_level(1, "");
    let accel = SceneAccel::build(&flat, BuildQuality::default());
    let cam = camera([0.0, 0.3, 3.0], [0.0, 0.0, 6.0], 60.0);
    let frame = frame_at(&flat, &accel, &cam, 16, SIZE);
    for samples in [1, 4] {
        let job = (&accel.flat, &frame, samples);
        bench.against(&format!("flat pair, {samples}"), job, REFERENCE_SAMPLES);
    }
    let corridor = level("corridor.txt");
    let accel = SceneAccel::build(&corridor, BuildQuality::default());
    let cam = camera([0.3, 0.1, 5.0], [0.0, 0.0, 10.0], 60.0);
    let frame = frame_at(&corridor, &accel, &cam, 8, SIZE);
    for samples in [1, 4] {
        let job = (&accel.flat, &frame, samples);
        bench.against(&format!("corridor, {samples}"), job, REFERENCE_SAMPLES);
    }
}

/// Curved portals: a sphere and the bunny, whose raster views are wrong
/// wherever something stands between the virtual eye and the exit.
pub fn curved(bench: &Bench) {
    say!("\n## Curved portals (max_hops 16)\n");
    header("view");
    let (_, accel, frame) = start_view("bunny-portal.txt", WIDTH, HEIGHT);
    let frame = Frame {
        max_hops: 16,
        ..frame
    };
    bench.row("bunny-portal, start", &accel.flat, &frame, 1);
    let bunny = level("bunny-portal.txt");
    let accel = SceneAccel::build(&bunny, BuildQuality::default());
    let cam = camera([0.0, 0.8, -1.6], [0.0, 0.7, 0.0], 60.0);
    let frame = frame_at(&bunny, &accel, &cam, 16, SIZE);
    bench.row("bunny-portal, close", &accel.flat, &frame, 1);
    let sphere = level("scene0-colour.txt");
    let accel = SceneAccel::build(&sphere, BuildQuality::default());
    let cam = camera([0.0, 0.04, 6.49], [0.0, 0.0, 8.49], 60.0);
    let frame = frame_at(&sphere, &accel, &cam, 16, SIZE);
    bench.row("scene0 sphere, 2", &accel.flat, &frame, 1);
}
