//! `render --up`: the image's up reference, refused along the view (the
//! level parser's rule, `scene::camera::UP_RULE`), and a level camera's
//! up used when the flag is left out. CPU renders, a few pixels wide.

use std::path::PathBuf;
use std::process::{Command, Output};

use scene::camera::UP_RULE;

const BIN: &str = env!("CARGO_BIN_EXE_raygate");
const SIZE: [&str; 6] = ["--width", "40", "--height", "40", "--scale", "1"];

fn raygate(args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run raygate")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("raygate-up-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn render(out: &std::path::Path, level: &str, extra: &[&str]) -> image::RgbaImage {
    let mut args = vec!["render", level, "--cpu", "-o", out.to_str().unwrap()];
    args.extend(SIZE);
    args.extend(extra);
    let run = raygate(&args);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    image::open(out).unwrap().to_rgba8()
}

#[test]
fn an_up_along_the_view_is_refused_before_the_level_is_read() {
    let run = raygate(&[
        "render",
        "no-such-level.txt",
        "--eye=0,0,6",
        "--target=0,0,8.49",
        "--up=0,0,-2",
    ]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert!(err.contains(UP_RULE) && err.contains("--up"), "{err}");
    assert!(!err.contains("cannot read level"), "{err}");
}

#[test]
fn a_level_up_that_the_flags_make_parallel_is_refused_naming_the_level() {
    let dir = scratch("parallel");
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("levels/models");
    std::os::unix::fs::symlink(models, dir.join("models")).unwrap();
    let level = dir.join("up.txt");
    std::fs::write(&level, "% Camera: 1.5 0.8 -5 0 0 0 60 1 0 0\ncube 0 0 0 0 0 0 1 1 1\ncube 1 1.5 0 0 30 0 0.3 0.3 0.3\n").unwrap();
    let out = dir.join("out.png");
    let run = raygate(&[
        "render",
        level.to_str().unwrap(),
        "--cpu",
        "--eye=0,0,-5",
        "--target=3,0,-5",
        "-o",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert!(
        err.contains(UP_RULE) && err.contains("the camera up"),
        "{err}"
    );
    assert!(!out.exists(), "nothing is written");
    // Without the flags the level's own camera renders, its up a quarter
    // turn from +Y: the +Y image turned.
    let rolled = render(&out, level.to_str().unwrap(), &[]);
    let plain = render(
        &dir.join("plain.png"),
        level.to_str().unwrap(),
        &["--up=0,1,0"],
    );
    assert_ne!(rolled, plain);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn up_along_the_right_renders_the_image_a_quarter_turned() {
    let dir = scratch("quarter");
    let level = "levels/scene0-colour.txt";
    let view = ["--eye=-2,0.3,6", "--target=-2,0.3,0"];
    let plain = render(&dir.join("plain.png"), level, &view);
    // The view runs along level -z, so its right is level -x: the rolled
    // image's up is the plain image's right.
    let mut args = view.to_vec();
    args.push("--up=-1,0,0");
    let rolled = render(&dir.join("rolled.png"), level, &args);
    // Pixel (x, y) of the rolled view is pixel (w - 1 - y, x) of the plain
    // one, up to f32 rounding of the ray directions on silhouettes: 2%.
    let differ = (0..40)
        .flat_map(|y| (0..40).map(move |x| (x, y)))
        .filter(|&(x, y)| rolled.get_pixel(x, y) != plain.get_pixel(39 - y, x))
        .count();
    assert!(differ * 50 <= 40 * 40, "{differ} pixels differ");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Without `--up` the default +Y is only a reference: a view straight down
/// renders (the camera's basis borrows an axis), as it did before `--up`.
#[test]
fn a_vertical_view_without_up_renders() {
    let dir = scratch("vertical");
    let out = dir.join("down.png");
    let image = render(
        &out,
        "levels/scene0.txt",
        &["--eye=-3.5,1.5,7", "--target=-3.5,-1,7"],
    );
    assert_eq!(image.dimensions(), (40, 40));
    let _ = std::fs::remove_dir_all(&dir);
}
