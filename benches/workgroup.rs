//! Workgroup shape against frame time on the GPU kernel. Interleaved
//! rounds of the same frame per shape, medians. `cargo bench --bench workgroup`.

#[path = "support/progress.rs"]
mod progress;
use progress::say;

mod support;

use support::gpu::{GpuTimer, interleaved_medians};
use support::*;

// Widths below 8 are left out: on lavapipe (SIMD-8) a 4-wide group took
// 11.8 s for a 150x90 frame against ~10 ms at 8x8 (measured with
// `RAYGATE_WORKGROUP=4x16 cargo run --release --example gpu_frames`).
const SHAPES: [(u32, u32); 7] = [(8, 8), (16, 4), (32, 2), (64, 1), (16, 8), (8, 4), (16, 16)];

fn main() {
    let _bar = progress::shown();
    let runs = runs(9);
    let Some(gpu) = GpuTimer::new() else { return };
    say!("# Workgroup shape\n");
    say!(
        "Machine: {}. GPU adapter: {}. 640x360, median of {runs} interleaved rounds (GPU timestamps).\n",
        machine(),
        gpu.adapter()
    );
    print!("| scene |");
    for (x, y) in SHAPES {
        print!(" {x}×{y} |");
    }
    say!();
    say!("|---|{}", "---|".repeat(SHAPES.len()));
    for name in ["scene0-colour.txt", "bunny-closeup.txt", "bunny-portal.txt"] {
        let (_, accel, frame) = start_view(name, 640, 360);
        let mut renderers: Vec<::gpu::Renderer> = SHAPES
            .iter()
            .map(|&(x, y)| {
                let mut r = gpu.renderer(&accel.flat, &frame);
                r.set_workgroup(x, y).unwrap();
                r
            })
            .collect();
        let medians = interleaved_medians(&mut renderers, &frame, runs);
        print!("| {name} |");
        for ms in medians {
            print!(" {ms:.1} ms |");
        }
        say!();
    }
    say!();
}
