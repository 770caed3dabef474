//! Primary rays, raygate's CPU tracer against its anchors in one run: the
//! Stanford bunny alone (the bench's bunny view), scene0 and the large level,
//! 1280×720, one ray per pixel, 2 threads for every tracer. Anchors: obvhs' own BVH2 and CWBVH
//! traversal of the same rays and, with `--features embree`, Embree 3's
//! `rtcIntersect1` per ray and its ray streams. Every tracer gets the same
//! rays in 8×8 tiles, one tile per rayon task; rounds are interleaved so
//! machine drift hits all alike; medians of `RAYGATE_BENCH_RUNS` (7).
//! The anchors trace all instances' triangles pre-transformed into one
//! world-space mesh (for scene0 that spares them the two levels raygate
//! walks); Embree builds with its defaults and a coherent context.
//! `cargo bench --bench primary [--features embree]`;
//! For profilers: `RAYGATE_PRIMARY_VIEW=bunny|scene0|large` traces one view,
//! `RAYGATE_PRIMARY_ONLY=render|traversal|packets` raygate's render, its
//! single-ray or its packet traversal only, without the anchors,
//! `RAYGATE_PRIMARY_FRAMES` times (1); packets also print how many lanes
//! were traced again alone. `RAYGATE_MERGE=none` builds every instance its
//! own tree (`accel::Merge::None`).

#[path = "../support/progress.rs"]
mod progress;
use progress::say;

#[path = "../support/mod.rs"]
mod support;

#[cfg(feature = "embree")]
mod embree_anchor;
mod obvhs_anchor;
mod view;

use rayon::prelude::*;
use support::{machine, median, runs};
use trace::{NO_INSTANCE, Ray};
use view::{TILE, View};

/// One tracer of a view's primary rays: a name and a function that traces
/// a tile of rays and returns how many hit.
type Tracer<'a> = (String, Box<dyn Fn(&[Ray]) -> usize + Sync + 'a>);

fn main() {
    let _bar = progress::shown();
    let runs = runs(7);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .expect("a rayon pool");
    say!("# Primary rays: raygate's CPU tracer and its anchors\n");
    say!(
        "Machine: {}. {}×{} primary rays, {TILE}×{TILE} tiles, 2 threads, median of {runs} interleaved rounds.\n",
        machine(),
        view::WIDTH,
        view::HEIGHT
    );
    let only = std::env::var("RAYGATE_PRIMARY_VIEW").unwrap_or_default();
    type MakeView = fn() -> View;
    let views: [(&str, MakeView); 3] = [
        ("bunny", view::bunny),
        ("scene0", view::scene0),
        ("large", view::large),
    ];
    for (name, make) in views {
        if only.is_empty() || only == name {
            pool.install(|| bench_view(&make(), runs));
        }
    }
}

fn bench_view(view: &View, runs: usize) {
    let only = std::env::var("RAYGATE_PRIMARY_ONLY").unwrap_or_default();
    if !only.is_empty() {
        return profile(view, &only);
    }
    let anchors = Anchors::new(view);
    let tracers = tracers(view, &anchors);
    let (ms, hits) = time_rounds(view, &tracers, runs);
    print_table(view, &tracers, &ms, &hits);
}

/// The other tracers' structures over the view's world-space triangles.
struct Anchors {
    obvhs_bvh2: obvhs_anchor::Bvh2Anchor,
    obvhs_cwbvh: obvhs_anchor::CwBvhAnchor,
    #[cfg(feature = "embree")]
    embree: embree_anchor::EmbreeAnchor,
}

impl Anchors {
    fn new(view: &View) -> Anchors {
        Anchors {
            obvhs_bvh2: obvhs_anchor::Bvh2Anchor::new(&view.world_triangles),
            obvhs_cwbvh: obvhs_anchor::CwBvhAnchor::new(&view.world_triangles),
            #[cfg(feature = "embree")]
            embree: embree_anchor::EmbreeAnchor::new(&view.world_triangles),
        }
    }
}

/// raygate's traversals and the anchors', in the table's order (after the
/// render, which `time_rounds` times itself).
fn tracers<'a>(view: &'a View, anchors: &'a Anchors) -> Vec<Tracer<'a>> {
    let edge = view.frame.edge_tolerance;
    let flat = &view.flat;
    #[allow(unused_mut)] // pushed to only with the embree feature
    let mut tracers: Vec<Tracer> = vec![
        (
            "raygate CPU, traversal only (`closest_hit`)".into(),
            Box::new(move |rays: &[Ray]| {
                rays.iter()
                    .filter(|r| trace::closest_hit(flat, r, NO_INSTANCE, edge).is_some())
                    .count()
            }),
        ),
        (
            "raygate CPU, 2×2 packets (`packet::closest_hits`, as `render` traces)".into(),
            Box::new(move |rays: &[Ray]| packet_hits(flat, rays, edge)),
        ),
        (
            "obvhs 0.4 BVH2 (`Bvh2::ray_traverse`)".into(),
            Box::new(|rays: &[Ray]| anchors.obvhs_bvh2.trace(rays)),
        ),
        (
            "obvhs 0.4 CWBVH (`CwBvh::ray_traverse`)".into(),
            Box::new(|rays: &[Ray]| anchors.obvhs_cwbvh.trace(rays)),
        ),
    ];
    #[cfg(feature = "embree")]
    {
        let embree = &anchors.embree;
        let version = embree.version();
        tracers.push((
            format!("Embree {version}, `rtcIntersect1` per ray"),
            Box::new(move |rays: &[Ray]| embree.trace_single(rays)),
        ));
        tracers.push((
            format!("Embree {version}, ray streams (`rtcIntersect1M`, one tile per call)"),
            Box::new(move |rays: &[Ray]| embree.trace_stream(rays)),
        ));
    }
    tracers
}

/// Median ms per frame of the render (index 0) and of each tracer (index
/// i + 1), rounds interleaved; and how many rays each tracer hit.
fn time_rounds(view: &View, tracers: &[Tracer], runs: usize) -> (Vec<f64>, Vec<usize>) {
    let tile = (TILE * TILE) as usize;
    let mut times = vec![Vec::new(); tracers.len() + 1];
    let mut hits = vec![0usize; tracers.len()];
    for _ in 0..runs {
        let start = std::time::Instant::now();
        std::hint::black_box(trace::render(&view.flat, &view.frame));
        times[0].push(start.elapsed().as_secs_f64() * 1e3);
        for (i, (_, tracer)) in tracers.iter().enumerate() {
            let start = std::time::Instant::now();
            hits[i] = view.rays.par_chunks(tile).map(tracer).sum();
            times[i + 1].push(start.elapsed().as_secs_f64() * 1e3);
        }
        progress::tick();
    }
    (times.iter_mut().map(|t| median(t)).collect(), hits)
}

/// The view's table: each tracer's time, rate and the render's and the
/// packets' ratios to it (`ms[2]` is the packet traversal).
fn print_table(view: &View, tracers: &[Tracer], ms: &[f64], hits: &[usize]) {
    let rays = view.rays.len() as f64;
    let mrays = |ms: f64| rays / ms / 1e3;
    say!(
        "## {} ({} triangles instanced, {} stored, {} instances): {:.1}% of rays hit\n",
        view.name,
        view.world_triangles.len(),
        view.flat.triangles.len(),
        view.flat.instances.len(),
        100.0 * hits[0] as f64 / rays
    );
    say!("| tracer | ms per frame | Mrays/s | raygate render ÷ it | raygate packets ÷ it |");
    say!("|---|---|---|---|---|");
    let line = |name: &str, t: f64| {
        say!(
            "| {name} | {t:.1} | {:.2} | {:.2}× | {:.2}× |",
            mrays(t),
            t / ms[0],
            t / ms[2]
        )
    };
    line("raygate CPU reference, `render` (shading included)", ms[0]);
    for (i, (name, _)) in tracers.iter().enumerate() {
        line(name, ms[i + 1]);
        if hits[i] != hits[0] {
            say!(
                "|  ↳ {} hits where raygate has {} | | | | |",
                hits[i],
                hits[0]
            );
        }
    }
    say!(
        "\nShading and image assembly: {:.1} ms of the render's {:.1} ms per frame (render minus its packet traversal).\n",
        ms[0] - ms[2],
        ms[0]
    );
}

/// How many of a tile's rays hit, traced as `render` traces them: in 2×2
/// quads of pixels, one packet each (any rays left over, in fours).
fn packet_hits(flat: &accel::FlatScene, rays: &[Ray], edge: f32) -> usize {
    packet_hits_counted(flat, rays, edge).0
}

/// [`packet_hits`] and how many lanes the packets traced again alone.
fn packet_hits_counted(flat: &accel::FlatScene, rays: &[Ray], edge: f32) -> (usize, usize) {
    let count = |rays: &[Ray]| {
        // A short packet's spare lanes trace copies of its last ray.
        let quad = std::array::from_fn(|k| rays[k.min(rays.len() - 1)]);
        let (hits, again) = trace::packet::closest_hits_counted(flat, &quad, edge);
        let hit = hits[..rays.len()].iter().filter(|h| h.is_some()).count();
        (hit, again as usize)
    };
    let add = |a: (usize, usize), b: (usize, usize)| (a.0 + b.0, a.1 + b.1);
    if rays.len() != (TILE * TILE) as usize {
        return rays
            .chunks(trace::packet::LANES)
            .map(count)
            .fold((0, 0), add);
    }
    let side = TILE as usize;
    let mut total = (0, 0);
    for y in (0..side).step_by(2) {
        for x in (0..side).step_by(2) {
            let at = |dx: usize, dy: usize| rays[(y + dy) * side + x + dx];
            total = add(total, count(&[at(0, 0), at(1, 0), at(0, 1), at(1, 1)]));
        }
    }
    total
}

/// Frames of raygate's render or traversal alone, for profilers
/// (`RAYGATE_PRIMARY_FRAMES`, default 1, so that the trace outweighs the load).
fn profile(view: &View, what: &str) {
    let frames: usize = match std::env::var("RAYGATE_PRIMARY_FRAMES") {
        Ok(n) => n
            .parse()
            .unwrap_or_else(|_| panic!("RAYGATE_PRIMARY_FRAMES is a count, not {n:?}")),
        Err(_) => 1,
    };
    for _ in 0..frames {
        profile_frame(view, what);
    }
}

fn profile_frame(view: &View, what: &str) {
    let start = std::time::Instant::now();
    let hits = match what {
        "render" => {
            std::hint::black_box(trace::render(&view.flat, &view.frame));
            0
        }
        "traversal" => {
            let edge = view.frame.edge_tolerance;
            let tile = (TILE * TILE) as usize;
            view.rays
                .par_chunks(tile)
                .map(|c| {
                    c.iter()
                        .filter(|r| trace::closest_hit(&view.flat, r, NO_INSTANCE, edge).is_some())
                        .count()
                })
                .sum()
        }
        "packets" => {
            let (edge, tile) = (view.frame.edge_tolerance, (TILE * TILE) as usize);
            let (hits, again) = view
                .rays
                .par_chunks(tile)
                .map(|c| packet_hits_counted(&view.flat, c, edge))
                .reduce(|| (0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
            say!(
                "{} packets: {again} of {} lanes traced again alone ({:.2}%)",
                view.name,
                view.rays.len(),
                100.0 * again as f64 / view.rays.len() as f64
            );
            hits
        }
        _ => panic!("RAYGATE_PRIMARY_ONLY is render, traversal or packets, not {what:?}"),
    };
    say!(
        "{} {what}: {hits} hits, {:.1} ms",
        view.name,
        start.elapsed().as_secs_f64() * 1e3
    );
}
