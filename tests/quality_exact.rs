//! `raygate render --quality exact` traces indirect light in a lit level
//! (diffuse bounces): on the dark room it differs from `balanced` by the light the
//! bounces carry, it is the render of the level with `% Bounces:` raised
//! and the preset's samples given explicitly, `--samples` still overrides
//! it, and a level's own higher `% Bounces:` is kept. (The raster
//! renderers trace no bounces and keep the preset's plain sample count:
//! their refusal of it is tests/raster_cli.rs.)

use std::path::{Path, PathBuf};
use std::process::Command;

use image::RgbaImage;

const BIN: &str = env!("CARGO_BIN_EXE_raygate");
const SIZE: [&str; 4] = ["--width", "32", "--height", "18"];

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A `pub const NAME: u32 = …;` of src/preset.rs, read from the source:
/// the binary crate exports nothing, and the preset's numbers have their
/// one home there.
fn render_const(name: &str) -> u32 {
    let source = std::fs::read_to_string(repo().join("src/preset.rs")).unwrap();
    let prefix = format!("pub const {name}: u32 = ");
    let line = source
        .lines()
        .find_map(|l| l.strip_prefix(&prefix))
        .unwrap_or_else(|| panic!("{name} not in src/preset.rs"));
    line.trim_end_matches(';').replace('_', "").parse().unwrap()
}

fn tmp() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("raygate-quality-exact-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `raygate render LEVEL --cpu` with `args` at [`SIZE`], the image it wrote.
fn render(level: &Path, args: &[&str], out: &str) -> RgbaImage {
    let out = tmp().join(out);
    let result = Command::new(BIN)
        .arg("render")
        .arg(level)
        .args(["--cpu", "-o"])
        .arg(&out)
        .args(SIZE)
        .args(args)
        .output()
        .unwrap();
    assert!(
        result.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&result.stderr)
    );
    image::open(&out).unwrap().to_rgba8()
}

/// The dark room with `% Bounces: bounces` prepended, in a folder of its
/// own whose `models` is the levels' (a level's models are found beside it).
fn dark_room_with_bounces(bounces: u32, tag: &str) -> PathBuf {
    let text = std::fs::read_to_string(repo().join("levels/dark-room.txt")).unwrap();
    let dir = tmp().join(tag);
    std::fs::create_dir_all(&dir).unwrap();
    let models = dir.join("models");
    if !models.exists() {
        std::os::unix::fs::symlink(repo().join("levels/models"), &models).unwrap();
    }
    let path = dir.join(format!("dark-room-bounces-{bounces}.txt"));
    std::fs::write(&path, format!("% Bounces: {bounces}\n{text}")).unwrap();
    path
}

fn luminance_sum(img: &RgbaImage) -> u64 {
    img.pixels()
        .map(|p| p[0] as u64 + p[1] as u64 + p[2] as u64)
        .sum()
}

#[test]
fn exact_bounces_light_the_dark_room_and_equal_the_explicit_render() {
    let level = repo().join("levels/dark-room.txt");
    let exact = render(&level, &["--quality", "exact"], "exact.png");
    let balanced = render(&level, &["--quality", "balanced"], "balanced.png");

    // Bounces only add light: many pixels are brighter (the walls beside
    // the lamp, the floor around the lit patch), and the image as a whole.
    let brighter = exact
        .pixels()
        .zip(balanced.pixels())
        .filter(|(e, b)| (0..3).all(|c| e[c] >= b[c]) && (0..3).any(|c| e[c] > b[c] + 8))
        .count();
    let pixels = (exact.width() * exact.height()) as usize;
    assert!(
        brighter * 4 > pixels,
        "only {brighter} of {pixels} pixels gained indirect light"
    );
    assert!(luminance_sum(&exact) > luminance_sum(&balanced));

    // Exact is the level with its bounces raised, at the preset's samples
    // and hop limit, given explicitly.
    let variant = dark_room_with_bounces(render_const("EXACT_BOUNCES"), "explicit");
    let samples = render_const("EXACT_BOUNCE_SAMPLES").to_string();
    let explicit = render(
        &variant,
        &[
            "--quality",
            "balanced",
            "--samples",
            &samples,
            "--max-hops",
            "64",
        ],
        "explicit.png",
    );
    // With --samples given, exact keeps it and still raises the bounces.
    let exact_4 = render(
        &level,
        &["--quality", "exact", "--samples", "4"],
        "exact4.png",
    );
    let explicit_4 = render(
        &variant,
        &[
            "--quality",
            "balanced",
            "--samples",
            "4",
            "--max-hops",
            "64",
        ],
        "explicit4.png",
    );
    assert!(exact == explicit, "exact differs from the explicit render");
    assert!(
        exact_4 == explicit_4,
        "exact --samples 4 differs from the explicit render"
    );
    assert!(exact_4 != exact, "--samples 4 was not taken");
}

#[test]
fn a_level_with_more_bounces_keeps_them_under_exact() {
    let bounces = render_const("EXACT_BOUNCES");
    let more = dark_room_with_bounces(bounces + 2, "more");
    let fewer = dark_room_with_bounces(bounces, "more");
    let args = ["--quality", "exact", "--samples", "4"];
    let kept = render(&more, &args, "more.png");
    let raised = render(&fewer, &args, "fewer.png");
    assert!(kept != raised, "the level's own bounces were lowered");
}
