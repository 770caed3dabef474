//! Which tracer `raygate render` uses when not told: the CPU tracer on a
//! CPU adapter (lavapipe here) or with no adapter, the kernel on a GPU;
//! `--gpu` and `--cpu` override, and not both. The choice itself
//! (`gpu::adapter`) is checked over synthetic adapters of every kind.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gpu::GpuError;
use gpu::adapter::{Tracer, default_tracer, is_cpu_adapter};
use gpu::wgpu::{AdapterInfo, Backend, DeviceType};

const BIN: &str = env!("CARGO_BIN_EXE_raygate");
const LAVAPIPE_ICD: &str = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json";

fn adapter(device_type: DeviceType, name: &str) -> AdapterInfo {
    AdapterInfo {
        name: name.to_string(),
        ..AdapterInfo::new(device_type, Backend::Vulkan)
    }
}

fn tracer_for(info: AdapterInfo) -> Tracer {
    default_tracer(Ok(info))
        .expect("an adapter always gives a choice")
        .tracer
}

#[test]
fn cpu_adapters_pick_the_cpu_tracer_and_gpus_the_kernel() {
    let cases = [
        (
            DeviceType::Cpu,
            "llvmpipe (LLVM 15.0.6, 256 bits)",
            Tracer::Cpu,
        ),
        (DeviceType::Cpu, "some future software driver", Tracer::Cpu),
        (
            DeviceType::DiscreteGpu,
            "NVIDIA H100 80GB HBM3",
            Tracer::Kernel,
        ),
        (
            DeviceType::IntegratedGpu,
            "Intel(R) UHD Graphics 630",
            Tracer::Kernel,
        ),
        (DeviceType::VirtualGpu, "virgl", Tracer::Kernel),
        // Drivers that leave the type unknown: the name decides.
        (
            DeviceType::Other,
            "llvmpipe (LLVM 19.1.7, 256 bits)",
            Tracer::Cpu,
        ),
        (
            DeviceType::Other,
            "SwiftShader Device (Subzero)",
            Tracer::Cpu,
        ),
        (
            DeviceType::Other,
            "Microsoft Basic Render Driver",
            Tracer::Cpu,
        ),
        (DeviceType::Other, "AMD Radeon RX 7900 XTX", Tracer::Kernel),
        // A GPU's reported type wins over its name.
        (
            DeviceType::DiscreteGpu,
            "llvmpipe-lookalike",
            Tracer::Kernel,
        ),
    ];
    for (device_type, name, expected) in cases {
        let info = adapter(device_type, name);
        assert_eq!(
            is_cpu_adapter(&info),
            expected == Tracer::Cpu,
            "{device_type:?} {name}"
        );
        assert_eq!(tracer_for(info), expected, "{device_type:?} {name}");
    }
    // The driver string counts too (lavapipe reports its name there).
    let by_driver = AdapterInfo {
        driver: "llvmpipe".into(),
        ..adapter(DeviceType::Other, "Mesa device")
    };
    assert_eq!(tracer_for(by_driver), Tracer::Cpu);
}

#[test]
fn the_reason_names_the_adapter_and_the_override() {
    let cpu = default_tracer(Ok(adapter(DeviceType::Cpu, "llvmpipe"))).unwrap();
    assert_eq!(
        cpu.why,
        "adapter llvmpipe is a CPU adapter; --gpu to use it"
    );
    let gpu = default_tracer(Ok(adapter(DeviceType::DiscreteGpu, "H100"))).unwrap();
    assert!(
        gpu.why.contains("H100") && gpu.why.contains("--cpu"),
        "{}",
        gpu.why
    );
}

#[test]
fn no_usable_adapter_picks_the_cpu_tracer_and_a_bad_backend_is_an_error() {
    for e in [
        GpuError::NoAdapter {
            backends: "vulkan".into(),
        },
        GpuError::NoSuitableAdapter {
            reasons: "x: no compute shaders".into(),
        },
    ] {
        let choice = default_tracer(Err(e)).unwrap();
        assert_eq!(choice.tracer, Tracer::Cpu);
        assert!(
            choice.why.contains("--gpu makes this an error"),
            "{}",
            choice.why
        );
    }
    let bad = default_tracer(Err(GpuError::UnknownBackend("cuda".into())));
    assert!(matches!(bad, Err(GpuError::UnknownBackend(_))), "{bad:?}");
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "raygate-render-default-{name}-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `raygate render levels/scene0.txt` at 32×18 into `out`, on the Vulkan
/// drivers of `icd` only (lavapipe by default, whatever else the machine
/// has).
fn render(icd: &str, flags: &[&str], out: &Path) -> Output {
    let mut args = vec![
        "render",
        "levels/scene0.txt",
        "--width",
        "32",
        "--height",
        "18",
    ];
    args.extend_from_slice(flags);
    args.extend_from_slice(&["-o", out.to_str().unwrap()]);
    let xdg = out.parent().unwrap().join("xdg");
    std::fs::create_dir_all(&xdg).unwrap();
    Command::new(BIN)
        .args(&args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("WGPU_BACKEND", "vulkan")
        .env("VK_ICD_FILENAMES", icd)
        .env("VK_DRIVER_FILES", icd)
        .env("XDG_RUNTIME_DIR", &xdg)
        .output()
        .expect("run raygate")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn lavapipe() -> &'static str {
    assert!(
        Path::new(LAVAPIPE_ICD).exists(),
        "no lavapipe ({LAVAPIPE_ICD}): `sudo apt-get install mesa-vulkan-drivers`"
    );
    LAVAPIPE_ICD
}

#[test]
fn on_lavapipe_render_uses_the_cpu_tracer_and_says_why() {
    let dir = scratch("lavapipe");
    let (default, forced) = (dir.join("default.png"), dir.join("cpu.png"));
    let run = render(lavapipe(), &[], &default);
    let log = stderr(&run);
    assert!(run.status.success(), "{log}");
    assert!(
        log.contains("cpu tracer (adapter llvmpipe")
            && log.contains("is a CPU adapter; --gpu to use it"),
        "{log}"
    );
    assert!(log.contains("on the CPU reference"), "{log}");
    // The same image --cpu makes, byte for byte.
    let run = render(lavapipe(), &["--cpu"], &forced);
    assert!(run.status.success(), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("cpu tracer (--cpu)"),
        "{}",
        stderr(&run)
    );
    assert_eq!(
        std::fs::read(&default).unwrap(),
        std::fs::read(&forced).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn gpu_flag_runs_the_kernel_on_lavapipe() {
    let dir = scratch("gpu");
    let out = dir.join("gpu.png");
    let run = render(lavapipe(), &["--gpu"], &out);
    let log = stderr(&run);
    assert!(run.status.success(), "{log}");
    assert!(
        log.contains("gpu kernel (--gpu)") && log.contains("on the GPU (llvmpipe"),
        "{log}"
    );
    assert!(out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn without_any_adapter_render_uses_the_cpu_tracer_and_gpu_fails() {
    let dir = scratch("none");
    let out = dir.join("none.png");
    let run = render("/nonexistent/icd.json", &[], &out);
    let log = stderr(&run);
    assert!(run.status.success(), "{log}");
    assert!(log.contains("cpu tracer (no GPU adapter found"), "{log}");
    assert!(log.contains("--gpu makes this an error"), "{log}");
    assert!(out.exists());
    std::fs::remove_file(&out).unwrap();
    let run = render("/nonexistent/icd.json", &["--gpu"], &out);
    assert_eq!(run.status.code(), Some(1), "{}", stderr(&run));
    assert!(
        stderr(&run).contains("error: no GPU adapter found"),
        "{}",
        stderr(&run)
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cpu_and_gpu_together_are_refused() {
    let dir = scratch("both");
    let out = dir.join("both.png");
    let run = render(lavapipe(), &["--cpu", "--gpu"], &out);
    let log = stderr(&run);
    assert_eq!(run.status.code(), Some(2), "{log}");
    assert!(log.contains("'--cpu' cannot be used with '--gpu'"), "{log}");
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
