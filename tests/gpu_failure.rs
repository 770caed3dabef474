//! A failed device never produces an image: device loss before or during
//! a frame is `GpuError::DeviceLost`, and the binary exits non-zero with a
//! clear message and writes no file. The loss is real (`Device::destroy`),
//! injected mid-frame through the renderer's test hook (`RAYGATE_FAULT`,
//! documented in crates/gpu/src/renderer/fault.rs). Fails when there is no
//! adapter (CI has lavapipe).

mod common;

use std::process::Command;

use accel::SceneAccel;
use common::*;
use gpu::renderer::Fault;

fn renderer(accel: &SceneAccel, frame: &accel::layout::Frame) -> gpu::Renderer {
    let ctx = gpu::GpuContext::new(None)
        .unwrap_or_else(|e| panic!("GPU tests need an adapter (they fail rather than skip): {e}"));
    let options = gpu::KernelOptions::for_scene(&accel.flat, frame.fog_per_hop);
    gpu::Renderer::new(&ctx, &accel.flat, options, frame.width, frame.height)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn assert_lost(result: Result<gpu::RenderOutput, gpu::GpuError>) {
    match result {
        Err(gpu::GpuError::DeviceLost(reason)) => println!("device lost: {reason}"),
        Err(other) => panic!("expected DeviceLost, got {other:?}"),
        Ok(out) => panic!(
            "a lost device returned an image ({} passes)",
            out.passes.len()
        ),
    }
}

#[test]
fn rendering_on_a_destroyed_device_is_an_error_not_an_image() {
    let (accel, frame) = start_view(32, 18, 1);
    let mut r = renderer(&accel, &frame);
    r.render(&frame).expect("a frame before the loss");
    r.context().device.destroy();
    assert_lost(r.render(&frame));
    // And it stays an error.
    assert_lost(r.render(&frame));
}

#[test]
fn losing_the_device_between_passes_is_an_error_not_an_image() {
    // 160x90 at 64 samples per pixel is many passes on any adapter: the
    // first pass covers far fewer pixel-samples than the frame.
    let (accel, frame) = start_view(160, 90, 64);
    let mut r = renderer(&accel, &frame);
    r.set_fault(Fault::LoseDeviceAfterPass(1));
    assert_lost(r.render(&frame));
}

#[test]
fn the_binary_exits_non_zero_and_writes_nothing_when_the_device_is_lost() {
    let dir = std::env::temp_dir().join(format!("raygate-lost-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out_path = dir.join("never.png");
    let out = Command::new(env!("CARGO_BIN_EXE_raygate"))
        .args(["render", "levels/scene0-colour.txt", "--gpu"])
        .args(["--width", "160", "--height", "90", "--samples", "64", "-o"])
        .arg(&out_path)
        .current_dir(repo())
        .env(gpu::renderer::FAULT_ENV, "lose-device-after-pass=1")
        .output()
        .expect("runs the binary");
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stderr}");
    assert!(!out.status.success(), "exit status {:?}", out.status);
    assert!(stderr.contains("GPU device was lost"), "{stderr}");
    assert!(stderr.contains("no image was produced"), "{stderr}");
    assert!(
        !out_path.exists(),
        "an image was written from a lost device"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A submission that does not finish in time is an error, and the renderer
/// refuses further frames (the timed-out work may still be running). A
/// zero timeout times out the first pass on any adapter.
#[test]
fn a_pass_that_times_out_is_an_error_not_an_image() {
    let (accel, frame) = start_view(160, 90, 16);
    let mut r = renderer(&accel, &frame);
    r.set_submission_timeout(std::time::Duration::ZERO);
    match r.render(&frame) {
        Err(e @ gpu::GpuError::Timeout { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("no image was produced"), "{msg}");
        }
        other => panic!("expected a timeout, got {other:?}"),
    }
    r.set_submission_timeout(gpu::renderer::SUBMISSION_TIMEOUT);
    match r.render(&frame) {
        Err(gpu::GpuError::Unusable(reason)) => assert!(reason.contains("did not finish")),
        other => panic!("expected the renderer to refuse, got {other:?}"),
    }
}
