//! Progressive refinement in `raygate play`: while the view is
//! still, each ray-traced frame adds the next sample of the stratified set
//! of `--max-samples N`, so after N still frames the window shows what
//! `render --samples N` gives at that pose, within the parity tolerance
//! (`trace::diff::PARITY_THRESHOLD` / `PARITY_FRACTION`), on the kernel
//! (`--gpu`) and on the CPU tracer (`--cpu`, where it equals `render
//! --samples N --cpu` exactly); one frame alone does not, and a move
//! starts over. The level is the dark room's lamp
//! room with an area light, so soft shadows need the samples. The kernel's
//! side (frames of one sample summing to the offscreen render bit for bit)
//! needs no window; the window runs under Xvfb.

#![cfg(target_os = "linux")]

#[path = "common/window.rs"]
mod window;

use std::path::{Path, PathBuf};
use std::time::Duration;

use accel::layout::Frame;
use trace::diff::{PARITY_FRACTION, PARITY_THRESHOLD, diff};
use window::{Session, describe, played, run_with_limit};

/// Samples the still window refines to.
const N: u32 = 16;
const SIZE: (u32, u32) = (96, 64);

/// levels/dark-room.txt seen inside its lamp room, the lamp an area light
/// (soft shadows of the cube on the floor), without light through portals
/// (`gpu::KERNEL_LACKS`).
fn soft_room() -> String {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/dark-room.txt"))
            .expect("the dark room");
    let swaps = [
        (
            "% Light: -8 2 0 0.8 0.8 0.8",
            "% Light: -7.5 3.2 0.5 0.9 0.9 0.9 0.6",
        ),
        (
            "% Camera: 9.5 3.2 2.5 5.5 0.4 0 70",
            "% Camera: -5 2.8 2.5 -8.3 0.4 -1.6 70",
        ),
        ("% LightHops: 2", "% LightHops: 0"),
    ];
    swaps.iter().fold(text, |text, (from, to)| {
        assert!(text.contains(from), "dark-room.txt lost {from:?}");
        text.replace(from, to)
    })
}

fn image(path: &Path) -> image::RgbaImage {
    image::open(path).expect("PNG").to_rgba8()
}

/// The soft room written into the session's folder beside the models.
fn soft_level(s: &Session) -> PathBuf {
    let path = s.dir.join("soft-room.txt");
    std::fs::write(&path, soft_room()).unwrap();
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    let _ = std::os::unix::fs::symlink(models, s.dir.join("models"));
    path
}

/// `render LEVEL --samples N` with `extra` flags (`--cpu`, `--gpu`).
fn render(s: &Session, level: &Path, samples: u32, extra: &str) -> image::RgbaImage {
    let out = s.dir.join(format!("render-{samples}{extra}.png"));
    let (w, h, n) = (SIZE.0.to_string(), SIZE.1.to_string(), samples.to_string());
    let args = [
        "render",
        level.to_str().unwrap(),
        extra,
        "--samples",
        &n,
        "--width",
        &w,
        "--height",
        &h,
        "--output",
        out.to_str().unwrap(),
    ];
    let run = run_with_limit(s.command(&args), Duration::from_secs(300), "render");
    assert!(run.status.success(), "{}", describe(&run));
    image(&out)
}

/// `play LEVEL --max-samples N --script` of `script`, `extra` flags after
/// (`--cpu`, `--gpu` or none); the log.
fn play(s: &Session, level: &Path, (name, extra): (&str, &str), script: &str) -> String {
    let file = s.dir.join(format!("{name}.script"));
    std::fs::write(&file, script).unwrap();
    let (w, h, n) = (SIZE.0.to_string(), SIZE.1.to_string(), N.to_string());
    let args = [
        "play",
        level.to_str().unwrap(),
        "--max-samples",
        &n,
        "--width",
        &w,
        "--height",
        &h,
        "--script",
        file.to_str().unwrap(),
        extra,
    ];
    let args: Vec<&str> = args.into_iter().filter(|a| !a.is_empty()).collect();
    played(run_with_limit(
        s.command(&args),
        Duration::from_secs(300),
        "raygate play",
    ))
}

fn assert_matches(shot: &image::RgbaImage, reference: &image::RgbaImage, what: &str, log: &str) {
    assert_eq!(shot.dimensions(), reference.dimensions(), "{what}\n{log}");
    let d = diff(shot, reference, PARITY_THRESHOLD);
    println!("{what}: {d:?}");
    assert!(d.within(PARITY_FRACTION), "{what}: {d:?}\n{log}");
}

fn assert_differs(shot: &image::RgbaImage, reference: &image::RgbaImage, what: &str) {
    let d = diff(shot, reference, PARITY_THRESHOLD);
    println!("{what}: {d:?}");
    assert!(!d.within(PARITY_FRACTION), "{what} should differ: {d:?}");
}

fn a_still_window_refines_to_render_samples_n_and_stops(tracer: &str, display: u32) {
    let s = Session::new(&format!("progressive{tracer}"), display);
    let level = soft_level(&s);
    let (one, full) = (s.dir.join("one.png"), s.dir.join("full.png"));
    // Frame 1 traces sample 0; frames N + 1 .. N + 6 trace nothing more.
    let script = format!(
        "screenshot {}\nwait {}\nscreenshot {}\nquit\n",
        one.display(),
        N + 4,
        full.display()
    );
    let log = play(&s, &level, ("still", tracer), &script);
    assert_eq!(
        log.matches(&format!("refined to {N} samples per pixel"))
            .count(),
        1,
        "{log}"
    );
    let (one, full) = (image(&one), image(&full));
    let cpu = render(&s, &level, N, "--cpu");
    assert_matches(&full, &cpu, "N still frames against render --cpu", &log);
    assert_matches(
        &full,
        &render(&s, &level, N, "--gpu"),
        "N still frames against render --gpu",
        &log,
    );
    assert_differs(&one, &cpu, "one frame against N samples");
    if tracer == "--cpu" {
        assert!(
            full == cpu,
            "N still frames of the CPU tracer are its render\n{log}"
        );
    }
}

#[test]
fn a_still_window_on_the_kernel_refines_to_render_samples_n_and_stops() {
    a_still_window_refines_to_render_samples_n_and_stops("--gpu", 600);
}

#[test]
fn a_still_window_on_the_cpu_tracer_refines_to_render_samples_n_and_stops() {
    a_still_window_refines_to_render_samples_n_and_stops("--cpu", 660);
}

/// After refinement, `change` (one frame) then a screenshot (the next):
/// the window shows what a window opened on the changed world shows after
/// two frames, not the refined image.
fn a_change_after_refinement_starts_over(name: &str, display: u32, change: &str) {
    let s = Session::new(name, display);
    let level = soft_level(&s);
    let (changed, fresh, saved) = (
        s.dir.join("changed.png"),
        s.dir.join("fresh.png"),
        s.dir.join("changed.txt"),
    );
    let script = format!(
        "wait {}\n{change}\nscreenshot {}\nsave {}\nquit\n",
        N + 2,
        changed.display(),
        saved.display()
    );
    let log = play(&s, &level, (name, ""), &script);
    // Refined once, before the change; the two frames after it do not get there.
    assert_eq!(log.matches("refined to").count(), 1, "{log}");
    let script = format!("wait 1\nscreenshot {}\nquit\n", fresh.display());
    let fresh_log = play(&s, &saved, ("fresh", ""), &script);
    let changed = image(&changed);
    assert_matches(&changed, &image(&fresh), name, &fresh_log);
    assert_differs(
        &changed,
        &render(&s, &saved, N, "--cpu"),
        &format!("{name} against N samples"),
    );
}

#[test]
fn a_move_after_refinement_starts_over() {
    a_change_after_refinement_starts_over("progressive-move", 620, "move 0.4 0.2 0");
}

/// The cube moved by `set` (a world edit, the camera still).
#[test]
fn an_edit_after_refinement_starts_over() {
    a_change_after_refinement_starts_over(
        "progressive-edit",
        640,
        "set 12 -8 0.4 -1.2 0 60 0 0.4 0.4 0.4",
    );
}

#[test]
fn max_samples_is_checked() {
    for bad in ["0", "65537", "-1", "2.5", "many"] {
        let run = std::process::Command::new(window::BIN)
            .args(["play", "levels/scene0.txt", "--max-samples", bad])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .env_remove("DISPLAY")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "--max-samples {bad}: {err}");
        assert!(err.contains("--max-samples"), "{bad}: {err}");
        assert!(
            err.contains("samples per pixel from 1 to 65536"),
            "{bad}: {err}"
        );
    }
}

/// The CPU reference of the mean of samples `0..k` of `frame`'s set, as
/// the window shows it after `k` still frames.
fn cpu_first_samples(scene: &accel::FlatScene, frame: &Frame, k: u32) -> image::RgbaImage {
    let lights = trace::LightPaths::new(scene, frame);
    image::RgbaImage::from_fn(frame.width, frame.height, |x, y| {
        let mut sum = glam::Vec3::ZERO;
        for index in 0..k {
            let sample = trace::SampleId {
                pixel: [x, y],
                index,
                count: frame.samples_per_pixel,
            };
            let ray = trace::primary_ray(frame, x, y, index);
            sum += trace::trace_sample(scene, frame, &lights, ray, sample, |_| {}).0;
        }
        image::Rgba(trace::render::to_rgba8(sum / k as f32))
    })
}

/// The kernel's side without a window: frames of one sample each, as the
/// window records them, show the mean of the samples so far (against the
/// CPU reference after 1 and 5 frames) and after N leave exactly the
/// offscreen render of all N in the output; the first alone is not it.
#[test]
fn one_sample_frames_show_the_mean_so_far_and_sum_to_the_offscreen_render() {
    let level = scene::Level::parse(
        &soft_room(),
        "soft-room",
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models"),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let mut world = world::World::new(level);
    let settings = trace::RenderSettings {
        width: SIZE.0,
        height: SIZE.1,
        samples_per_pixel: N,
        ..Default::default()
    };
    let frame = world.frame(&world.camera(), &settings).unwrap();
    let ctx = gpu::GpuContext::new(None)
        .unwrap_or_else(|e| panic!("GPU tests need an adapter (they fail rather than skip): {e}"));
    let options = gpu::KernelOptions::ALL;
    let mut r = gpu::Renderer::new(&ctx, world.flat(), options, SIZE.0, SIZE.1).unwrap();
    let offscreen = r.render(&frame).unwrap().image;
    let mut first = None;
    for k in 0..N {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        r.encode_frame(&mut encoder, &frame, k).unwrap();
        ctx.queue.submit([encoder.finish()]);
        r.after_submit();
        if k == 0 || k == 4 {
            let shown = r.read_output().unwrap();
            let cpu = cpu_first_samples(world.flat(), &frame, k + 1);
            assert_matches(&shown, &cpu, &format!("{} frames", k + 1), "");
            first.get_or_insert(shown);
        }
    }
    let last = r.read_output().unwrap();
    assert!(last == offscreen, "{:?}", diff(&last, &offscreen, 0));
    assert_differs(&first.unwrap(), &offscreen, "sample 0 against N");
}
