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
            "rt, raster-texture, raster-stencil",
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
