//! `raygate render --renderer`: the flag's values and the combinations it
//! refuses, through the real binary, and a raster render that matches the
//! CPU reference's image of the same view.

mod common;

use std::process::Command;

use trace::diff::{PARITY_THRESHOLD, diff};

const BIN: &str = env!("CARGO_BIN_EXE_raygate");

/// A level path that does not exist: a refusal must come before reading it.
const MISSING: &str = "no-such-level.txt";

fn raygate(args: &[&str]) -> (bool, String) {
    let out = Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run raygate");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn refused(args: &[&str], words: &[&str]) {
    let (ok, stderr) = raygate(args);
    assert!(!ok, "{args:?} should fail");
    for w in words {
        assert!(stderr.contains(w), "{args:?}: {stderr:?} lacks {w:?}");
    }
    assert!(
        !stderr.contains(MISSING),
        "{args:?} read the level first: {stderr}"
    );
}

#[test]
fn bad_renderer_values_and_combinations_are_refused_before_the_level_is_read() {
    refused(
        &["render", MISSING, "--renderer", "raster"],
        &[
            "--renderer",
            "rt, raster-texture, raster-stencil, hybrid",
            "\"raster\"",
        ],
    );
    refused(
        &["render", MISSING, "--renderer", "raster-texture", "--cpu"],
        &["--cpu", "raster-texture"],
    );
    refused(
        &[
            "render",
            MISSING,
            "--renderer",
            "raster-stencil",
            "--samples",
            "2",
        ],
        &["1 or 4 samples per pixel", "2 were asked"],
    );
    refused(
        &[
            "render",
            MISSING,
            "--renderer",
            "raster-stencil",
            "--quality",
            "exact",
        ],
        &["1 or 4 samples per pixel", "16 were asked"],
    );
    refused(
        &["render", MISSING, "--renderer", "hybrid", "--samples", "4"],
        &["--renderer hybrid", "one first hit per pixel", "4 samples"],
    );
    refused(
        &["render", MISSING, "--renderer", "hybrid", "--cpu"],
        &["--cpu", "hybrid"],
    );
    refused(
        &["render", MISSING, "--renderer", "hybrid", "--no-oblique"],
        &["--no-oblique", "hybrid"],
    );
    refused(
        &["render", MISSING, "--no-oblique"],
        &["--no-oblique", "--renderer"],
    );
}

#[test]
fn raster_renders_of_the_corridor_match_render_cpu() {
    let dir = std::env::temp_dir().join(format!("raygate-raster-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A hair off the level's camera, which looks straight down the
    // corridor's axis: from there the corridor's corner edges pass exactly
    // through pixel centres, and a ray through an edge shared by a wall and
    // the floor is an exact tie that a rasteriser's fill rule and the
    // tracer's traversal order break differently (a change of BVH flips
    // them). The off-axis view is generic: no pixel centre lies on an edge.
    let size = [
        "--width",
        "96",
        "--height",
        "64",
        "--max-hops",
        "3",
        "--eye=0.0137,0.0071,1.5",
        "--target=0.0137,0.0071,10",
    ];
    let out = |name: &str| {
        dir.join(format!("{name}.png"))
            .to_string_lossy()
            .into_owned()
    };
    // The raster renderers shade as the seed does (no shadows): compare
    // with the corridor's seed lighting.
    let text = std::fs::read_to_string("levels/corridor.txt").unwrap();
    let corridor = dir.join("corridor.txt");
    std::fs::write(&corridor, format!("% Shadows: off\n{text}")).unwrap();
    let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    let _ = std::os::unix::fs::symlink(models, dir.join("models"));
    let corridor = corridor.to_string_lossy().into_owned();
    let cpu = out("cpu");
    let (ok, err) = raygate(&[&["render", &corridor, "--cpu", "-o", &cpu], &size[..]].concat());
    assert!(ok, "{err}");
    let reference = common::load_png(std::path::Path::new(&cpu));
    for renderer in ["raster-texture", "raster-stencil"] {
        let path = out(renderer);
        let args = [
            &["render", &corridor, "--renderer", renderer, "-o", &path],
            &size[..],
        ]
        .concat();
        let (ok, err) = raygate(&args);
        assert!(ok, "{renderer}: {err}");
        assert!(err.contains("GPU raster"), "{renderer}: {err}");
        let img = common::load_png(std::path::Path::new(&path));
        let d = diff(&img, &reference, PARITY_THRESHOLD);
        eprintln!("{renderer}: {:.3}% off", 100.0 * d.differing_fraction());
        assert!(d.within(raster::PARITY_FRACTION), "{renderer}: {d:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A wall of `n` portal quads (paired in file order) facing the default
/// camera, with their models beside it.
fn portal_wall(n: usize) -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("portal-wall-{n}"));
    std::fs::create_dir_all(dir.join("models")).unwrap();
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for model in ["planeforward", "cube"] {
        let file = format!("models/{model}.obj");
        std::fs::copy(repo.join("levels").join(&file), dir.join(&file)).unwrap();
    }
    let side = (n as f64).sqrt().ceil() as usize;
    let mut text = format!("% ModelCount: {}\n% Camera: 0 0 -20 0 0 0 60\n", n + 1);
    for i in 0..n {
        let (x, y) = (
            (i % side) as f64 - side as f64 / 2.0,
            (i / side) as f64 - side as f64 / 2.0,
        );
        text += &format!("planeforward {x} {y} 0 0 0 0 0.4 0.4 1 portal=true\n");
    }
    text += "cube 0 0 5 0 0 0 1 1 1\n";
    let level = dir.join("wall.txt");
    std::fs::write(&level, text).unwrap();
    level
}

/// Four hundred visible portals need a render-texture slot each: 2.8 GiB of
/// targets at 1280x720. The frame used to be allocated and fail with an
/// opaque validation error; it is refused with the figure and the limit
/// before anything is made, and the same level at 320x180 renders.
#[test]
fn render_targets_past_the_memory_bound_are_refused_with_the_figure() {
    let level = portal_wall(400);
    let level = level.to_str().unwrap();
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"));
    let png = dir.join("portal-wall.png");
    let png = png.to_str().unwrap();
    let args = [
        "render",
        level,
        "--renderer",
        "raster-texture",
        "--max-hops",
        "1",
        "-o",
        png,
    ];
    let (ok, stderr) = raygate(&[&args[..], &["--width", "1280", "--height", "720"]].concat());
    if stderr.contains("no GPU adapter") {
        eprintln!("skipped: no adapter: {stderr}");
        return;
    }
    assert!(!ok, "{stderr}");
    let max = raster::MAX_TARGET_BYTES >> 20;
    for want in [
        "render targets of this 1280x720 frame (401 portal views) need ",
        &format!("expected at most {max} MiB"),
    ] {
        assert!(stderr.contains(want), "no {want:?} in {stderr}");
    }
    let (ok, stderr) = raygate(&[&args[..], &["--width", "320", "--height", "180"]].concat());
    assert!(ok, "{stderr}");
}

/// A raster renderer names each curved portal in view with the share of
/// the image it covers (its view cannot be clipped at a curved exit); flat
/// portals draw right and get no such line, nor does the hybrid, whose
/// image is the tracer's.
#[test]
fn curved_portals_in_a_raster_image_are_named_with_their_share() {
    let dir = std::env::temp_dir().join(format!("raygate-curved-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("out.png").to_string_lossy().into_owned();
    let size = ["--width", "96", "--height", "54"];
    let run = |level: &str, renderer: &str| {
        let args = [
            &["render", level, "--renderer", renderer, "-o", &out][..],
            &size[..],
        ]
        .concat();
        let (ok, err) = raygate(&args);
        assert!(ok, "{level} {renderer}: {err}");
        err
    };
    let err = run("levels/scene0-colour.txt", "raster-texture");
    let line = err
        .lines()
        .find(|l| l.contains("curved portal \"right\" covers"))
        .unwrap_or_else(|| panic!("no warning for the sphere portal in view: {err}"));
    let share: f64 = line
        .split(" covers ")
        .nth(1)
        .and_then(|rest| rest.split('%').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no share in {line:?}"));
    assert!(share > 0.0 && share < 100.0, "{line}");
    assert!(line.contains("rt and hybrid trace it"), "{line}");
    for (level, renderer) in [
        ("levels/corridor.txt", "raster-stencil"),
        ("levels/scene0-colour.txt", "hybrid"),
    ] {
        let err = run(level, renderer);
        assert!(!err.contains("curved portal"), "{level} {renderer}: {err}");
    }
}

/// `render --renderer hybrid` gives the CPU reference's image of a level
/// with sphere portals, shadows and light through portals.
#[test]
fn render_hybrid_matches_render_cpu() {
    let dir = std::env::temp_dir().join(format!("raygate-hybrid-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let size = ["--width", "96", "--height", "54"];
    let mut images = Vec::new();
    for flags in [&["--cpu"][..], &["--renderer", "hybrid"][..]] {
        let out = dir.join(format!("{}.png", flags.len()));
        let out = out.to_string_lossy().into_owned();
        let args = [
            &["render", "levels/scene0-colour.txt", "-o", &out][..],
            flags,
            &size[..],
        ]
        .concat();
        let (ok, err) = raygate(&args);
        assert!(ok, "{flags:?}: {err}");
        images.push(common::load_png(std::path::Path::new(&out)));
    }
    assert!(trace::diff::matches(&images[1], &images[0]));
}
