//! Portal rims: the gun's two portals (`portal1`, `portal2` of the quad
//! model) show a band along their edges in the `% PortalRim:` colours,
//! traced as part of the portal's surface: opaque (a ray there stops as on
//! a wall), lit like any surface, the same on both tracers, and absent
//! with `% PortalRim: off` or on any other portal.
//!
//! Tolerances: the kernel against the CPU reference with the one parity
//! comparator (`trace::diff::matches`: at most 0.1% of pixels over 2/255).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

const LEVEL: &str = "levels/gun-portals.txt";

fn raygate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_raygate"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("raygate runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("rim-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    let _ = std::os::unix::fs::symlink(models, dir.join("models"));
    dir
}

/// The shipped level with its `% PortalRim:` line replaced, in `dir`.
fn with_rim(dir: &Path, rim: &str) -> PathBuf {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(LEVEL)).unwrap();
    assert!(text.contains("% PortalRim: on\n"));
    let path = dir.join(format!("rim-{}.txt", rim.replace([' ', ','], "_")));
    std::fs::write(
        &path,
        text.replace("% PortalRim: on\n", &format!("% PortalRim: {rim}\n")),
    )
    .unwrap();
    path
}

fn render(level: &Path, tracer: &str, out: &Path) -> image::RgbaImage {
    let args = [
        "render",
        level.to_str().unwrap(),
        tracer,
        "--width",
        "160",
        "--height",
        "90",
        "-o",
        out.to_str().unwrap(),
    ];
    let run = raygate(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    image::open(out).unwrap().to_rgba8()
}

/// Pixels whose colour is `rgb`'s hue: the two channels on, the other off.
fn count_hue(image: &image::RgbaImage, on: [usize; 2]) -> usize {
    image
        .pixels()
        .filter(|p| {
            let off = 3 - on[0] - on[1];
            p.0[on[0]] > 60 && p.0[on[1]] > 60 && p.0[off] < 25
        })
        .count()
}

#[test]
fn rims_match_between_the_kernel_and_the_cpu_reference() {
    let dir = scratch("parity");
    let level = Path::new(env!("CARGO_MANIFEST_DIR")).join(LEVEL);
    let cpu = render(&level, "--cpu", &dir.join("cpu.png"));
    let gpu = render(&level, "--gpu", &dir.join("gpu.png"));
    let d = trace::diff::diff(&gpu, &cpu, trace::diff::PARITY_THRESHOLD);
    assert!(
        d.within(trace::diff::PARITY_FRACTION),
        "kernel vs CPU: {} of {} pixels differ",
        d.differing,
        d.pixels
    );
}

#[test]
fn rims_take_the_levels_colours_and_go_with_off() {
    let dir = scratch("colours");
    // Magenta and cyan: hues nothing else in the room has.
    let coloured = with_rim(&dir, "1,0,1 0,1,1");
    let off = with_rim(&dir, "off");
    for tracer in ["--cpu", "--gpu"] {
        let on = render(&coloured, tracer, &dir.join("on.png"));
        let (magenta, cyan) = (count_hue(&on, [0, 2]), count_hue(&on, [1, 2]));
        assert!(
            magenta > 40 && cyan > 40,
            "{tracer}: rims in magenta {magenta} and cyan {cyan} pixels"
        );
        let none = render(&off, tracer, &dir.join("off.png"));
        assert_eq!(
            (count_hue(&none, [0, 2]), count_hue(&none, [1, 2])),
            (0, 0),
            "{tracer}: no rim with PortalRim off"
        );
    }
}

fn ray_end(level: &Path, dir: &str) -> (String, usize) {
    let level = level.to_str().unwrap();
    let out = raygate(&["ray", level, "--eye=0,1.8,-2.5", &format!("--dir={dir}")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let first = v["segments"][0]["name"].as_str().unwrap_or("").to_string();
    (first, v["segments"].as_array().unwrap().len())
}

#[test]
fn a_ray_on_the_rim_stops_there_and_one_inside_passes() {
    let dir = scratch("ray");
    let level = Path::new(env!("CARGO_MANIFEST_DIR")).join(LEVEL);
    // portal1 spans level x -3.2..-1.2 at z 3.998, y 0.3..3.3; its rim is
    // 6% of its 2-unit side, 0.12 wide. From the eye (0, 1.8, -2.5):
    let towards = |x: f64| format!("{},0,{}", x, 3.998 + 2.5);
    let (name, segments) = ray_end(&level, &towards(-1.25));
    assert_eq!(
        (name.as_str(), segments),
        ("portal1", 1),
        "the rim is opaque"
    );
    let (name, segments) = ray_end(&level, &towards(-1.6));
    assert_eq!(name, "portal1");
    assert!(segments >= 2, "inside the rim the portal passes the ray");
    let (name, segments) = ray_end(&with_rim(&dir, "off"), &towards(-1.25));
    assert_eq!(name, "portal1");
    assert!(segments >= 2, "without a rim the edge passes the ray");
}

#[test]
fn bad_rim_values_name_the_column() {
    let dir = scratch("bad");
    for (rim, col) in [
        ("1,0 0,0,0", 14),
        ("1,0,2 0,0,0", 14),
        ("maybe", 14),
        ("on on on", 20),
    ] {
        let level = with_rim(&dir, rim);
        let png = dir.join("never.png");
        let args = [
            "render",
            level.to_str().unwrap(),
            "--cpu",
            "-o",
            png.to_str().unwrap(),
        ];
        let out = raygate(&args);
        assert!(!png.exists(), "{rim}: nothing is written for a bad level");
        assert_eq!(out.status.code(), Some(1), "{rim}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(&format!(":{col}:")) && err.contains("PortalRim"),
            "{rim}: {err}"
        );
    }
}

/// A rim is part of the portal's surface, so a mirror shows it: the back
/// wall made a mirror, the camera facing it sees the front wall's portals
/// in it, rims in their colours (magenta and cyan), on both tracers alike;
/// with the rims off the reflection holds neither colour.
#[test]
fn a_mirror_shows_the_rims() {
    let dir = scratch("mirror");
    let mirrored = |rim: &str| -> PathBuf {
        let level = with_rim(&dir, rim);
        let text = std::fs::read_to_string(&level).unwrap();
        let back = "albedo=0.8,0.8,0.3 name=back";
        assert!(text.contains(back), "the level's back wall");
        std::fs::write(&level, text.replace(back, &format!("{back} mirror=1"))).unwrap();
        level
    };
    let render_back = |level: &Path, tracer: &str| {
        let out = dir.join("mirror.png");
        let args = [
            "render",
            level.to_str().unwrap(),
            tracer,
            "--eye=0,1.8,-1",
            "--target=0,1.8,-4",
            "--width",
            "160",
            "--height",
            "90",
            "-o",
            out.to_str().unwrap(),
        ];
        let run = raygate(&args);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
        image::open(&out).unwrap().to_rgba8()
    };
    let coloured = mirrored("1,0,1 0,1,1");
    let cpu = render_back(&coloured, "--cpu");
    let (magenta, cyan) = (count_hue(&cpu, [0, 2]), count_hue(&cpu, [1, 2]));
    assert!(
        magenta > 10 && cyan > 10,
        "rims in the mirror: {magenta} magenta, {cyan} cyan"
    );
    let gpu = render_back(&coloured, "--gpu");
    assert!(
        trace::diff::matches(&gpu, &cpu),
        "the kernel's reflection of the rims"
    );
    let off = render_back(&mirrored("off"), "--cpu");
    assert_eq!((count_hue(&off, [0, 2]), count_hue(&off, [1, 2])), (0, 0));
}
