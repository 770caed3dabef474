//! Renders N frames of one view with one kernel and prints the median
//! dispatch time: the kernel's callgrind probe.
//!
//! `cargo run --release --example kernel_probe -- KERNEL VIEW WIDTH HEIGHT N`
//! with KERNEL `shipped` or `naive` and VIEW `bunny` or `scene0`; KERNEL
//! `counts` instead counts on the CPU the boxes and triangles the naive
//! traversal tests in obvhs' tree and in raygate's (the view's one mesh),
//! no adapter needed; KERNEL `naive-own-tree` runs the naive kernel over
//! raygate's own bottom level of the view's first instance, moved into
//! world space (for the bunny view: isolates tree quality from code).
//!
//! lavapipe compiles the kernel at the first dispatch and runs the JIT'd
//! code on its own threads; callgrind sees that code as functions of no
//! object file (`[???]` in `callgrind_annotate`). Their exclusive
//! instruction count divided by N is the kernel's per-frame cost, free of
//! start-up, scene build, shader compilation and host code:
//!
//! ```text
//! valgrind --tool=callgrind --callgrind-out-file=cg.out \
//!     target/release/examples/kernel_probe naive bunny 160 90 1
//! callgrind_annotate cg.out | grep '\[???\]' | tr -d , | awk '{s += $1} END {print s}'
//! ```
//!
//! Whole-process counts are comparable between runs only with
//! `MESA_SHADER_CACHE_DISABLE=true`: Mesa caches compiled shaders on disk.
//!
//! Files of the kernel can be swapped for experiments with
//! `RAYGATE_WGSL=traverse.wgsl:PATH,...`; `RAYGATE_PROBE_SHADOWS=off`
//! renders the view with shadows off.

mod support;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 6 {
        eprintln!("usage: kernel_probe shipped|naive bunny|scene0 WIDTH HEIGHT N");
        std::process::exit(2);
    }
    let parse = |i: usize| -> u32 {
        args[i].parse().unwrap_or_else(|_| {
            eprintln!("argument {i} (`{}`) is not a count", args[i]);
            std::process::exit(2)
        })
    };
    let (w, h, n) = (parse(3), parse(4), parse(5).max(1) as usize);
    let mut view = support::view::by_name(&args[2], w, h).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    // `RAYGATE_PROBE_SHADOWS=off`: the view without shadows (the seed's
    // lighting), to measure what the lighting switches cost when unused.
    if std::env::var("RAYGATE_PROBE_SHADOWS").as_deref() == Ok("off") {
        view.frame.shadows = 0;
    }
    if args[1] == "counts" {
        counts(&view);
        return;
    }
    let ctx = gpu::GpuContext::new(None).unwrap_or_else(|e| panic!("{e}"));
    let mut times = Vec::with_capacity(n);
    let hits;
    match args[1].as_str() {
        "naive" | "naive-own-tree" => {
            let k = if args[1] == "naive" {
                support::naive::NaiveKernel::new(&ctx, &view.world_triangles, &view.frame)
            } else {
                let (nodes, tris) = own_tree(&view);
                support::naive::NaiveKernel::with_tree(
                    &ctx,
                    &nodes,
                    &tris,
                    &view.frame,
                    support::naive::Variant::from_env(),
                )
            };
            let mut last = None;
            for _ in 0..n {
                let (ms, image) = k.render();
                times.push(ms);
                last = Some(image);
            }
            hits = support::naive::hits(&last.unwrap());
        }
        "shipped" => {
            let options = gpu::KernelOptions::for_scene(view.flat(), view.frame.fog_per_hop);
            let mut r =
                gpu::Renderer::with_kernel(&ctx, view.flat(), options, w, h, &kernel_source())
                    .unwrap_or_else(|e| panic!("{e}"));
            // Under valgrind one pass takes minutes.
            r.set_submission_timeout(std::time::Duration::from_secs(3600));
            let mut last = None;
            for _ in 0..n {
                let out = r.render(&view.frame).unwrap_or_else(|e| panic!("{e}"));
                times.push(support::shipped_ms(&ctx, &out));
                last = Some(out);
            }
            // Pixels that are not the background (the view's fog colour).
            let fog = view
                .frame
                .fog_colour
                .map(|c| (c.clamp(0.0, 1.0) * 255.0).round() as u8);
            hits = last
                .unwrap()
                .image
                .pixels()
                .filter(|p| (0..3).any(|c| p[c].abs_diff(fog[c]) > 1))
                .count();
        }
        other => {
            eprintln!("unknown kernel `{other}` (shipped or naive)");
            std::process::exit(2);
        }
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{} kernel, {} {w}x{h}: {n} frames, median {:.2} ms, {:.1}% of rays hit ({})",
        args[1],
        view.name,
        times[n / 2],
        100.0 * hits as f64 / f64::from(w * h),
        ctx.adapter_description()
    );
}

/// The composed kernel, with files replaced for experiments:
/// `RAYGATE_WGSL=traverse.wgsl:PATH[,main.wgsl:PATH...]`.
fn kernel_source() -> String {
    let mut replaced = Vec::new();
    if let Ok(list) = std::env::var("RAYGATE_WGSL") {
        for item in list.split(',') {
            let (name, path) = item.split_once(':').expect("NAME:PATH");
            let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
            replaced.push((name.to_string(), text));
        }
    }
    let replaced: Vec<(&str, &str)> = replaced
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_str()))
        .collect();
    gpu::shader::kernel_source_with(&replaced).unwrap_or_else(|e| panic!("{e}"))
}

/// Boxes and triangles per ray of the naive traversal in obvhs' tree and in
/// raygate's bottom level of the view's first mesh (both in world space:
/// the views' meshes are placed unrotated at scale 1 only for the bunny).
fn counts(view: &support::view::View) {
    use glam::Vec3;
    use support::counts::{Counts, Node, trace};
    let f = &view.frame;
    let rays: Vec<(Vec3, Vec3)> = (0..f.height)
        .flat_map(|y| (0..f.width).map(move |x| (x, y)))
        .map(|(x, y)| {
            let r = trace::primary_ray(f, x, y, 0);
            (r.origin, r.dir)
        })
        .collect();
    let report = |name: &str, nodes: &[Node], root: u32, tris: &[[Vec3; 3]]| {
        let mut c = Counts::default();
        for &(o, d) in &rays {
            trace(nodes, root, tris, o, d, &mut c);
        }
        let per = |v: u64| v as f64 / c.rays as f64;
        println!(
            "{name}: {} nodes, {:.1}% hit, per ray {:.1} steps, {:.1} boxes, {:.1} triangles",
            nodes.len(),
            100.0 * per(c.hits),
            per(c.steps),
            per(c.boxes),
            per(c.triangles)
        );
    };
    let (obvhs_nodes, obvhs_tris) = support::naive::build(&view.world_triangles);
    let v = |a: [f32; 4]| Vec3::new(a[0], a[1], a[2]);
    report(
        "obvhs BVH2 (medium)",
        &obvhs_nodes
            .iter()
            .map(|n| Node {
                min: n.min.into(),
                max: n.max.into(),
                first: n.first_index,
                count: n.prim_count,
            })
            .collect::<Vec<_>>(),
        0,
        &obvhs_tris
            .iter()
            .map(|t| [v(t[0]), v(t[1]), v(t[2])])
            .collect::<Vec<_>>(),
    );
    // raygate's bottom level, moved into world space by the instance.
    let flat = view.flat();
    let inst = &flat.instances[0];
    let m = inst.world_from_object;
    let to_world = |p: Vec3| {
        Vec3::new(
            m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3],
            m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3],
            m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3],
        )
    };
    let nodes: Vec<Node> = flat
        .blas_nodes
        .iter()
        .map(|n| {
            let (a, b) = (to_world(n.min.into()), to_world(n.max.into()));
            Node {
                min: a.min(b),
                max: a.max(b),
                first: n.first,
                count: n.count,
            }
        })
        .collect();
    let tris: Vec<[Vec3; 3]> = flat
        .triangles
        .iter()
        .map(|t| [to_world(v(t.v0)), to_world(v(t.v1)), to_world(v(t.v2))])
        .collect();
    report("raygate BVH2 (bottom level)", &nodes, inst.blas_root, &tris);
}

/// raygate's bottom level of the view's first instance in world space, in
/// the naive kernel's node layout, root first.
fn own_tree(view: &support::view::View) -> (Vec<support::naive::Node>, Vec<[[f32; 4]; 3]>) {
    let flat = view.flat();
    let inst = &flat.instances[0];
    let m = inst.world_from_object;
    let to_world = |p: [f32; 3]| {
        let r = |i: usize| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
        [r(0), r(1), r(2)]
    };
    let root = inst.blas_root;
    // Move the root to index 0 (its children follow it in the array).
    let nodes = flat.blas_nodes[root as usize..]
        .iter()
        .map(|n| {
            let (a, b) = (to_world(n.min), to_world(n.max));
            support::naive::Node {
                min: [a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])],
                prim_count: n.count,
                max: [a[0].max(b[0]), a[1].max(b[1]), a[2].max(b[2])],
                first_index: if n.count == 0 {
                    n.first - root
                } else {
                    n.first
                },
            }
        })
        .collect();
    let w = |v: [f32; 4]| {
        let p = to_world([v[0], v[1], v[2]]);
        [p[0], p[1], p[2], 0.0]
    };
    let tris = flat
        .triangles
        .iter()
        .map(|t| [w(t.v0), w(t.v1), w(t.v2)])
        .collect();
    (nodes, tris)
}
