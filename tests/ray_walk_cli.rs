//! `raygate ray` and `raygate walk`: the JSON they print (shape and the
//! issue's example) and the flags they refuse.

use std::process::{Command, Output};

use serde_json::Value;

fn raygate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_raygate"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("raygate runs")
}

fn json(args: &[&str]) -> Value {
    let out = raygate(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("utf-8");
    assert_eq!(
        text.lines().count(),
        1,
        "one JSON object on one line: {text}"
    );
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
}

fn vec3(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("an array");
    assert_eq!(a.len(), 3, "{v}");
    [0, 1, 2].map(|i| a[i].as_f64().expect("a number"))
}

fn near(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|i| (a[i] - b[i]).abs() <= tol)
}

fn refused(args: &[&str], needle: &str) {
    let out = raygate(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} was accepted");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
}

#[test]
fn ray_through_the_right_sphere_prints_both_segments() {
    let v = json(&[
        "ray",
        "levels/scene0-colour.txt",
        "--eye=0,0,6",
        "--dir=0,0,1",
    ]);
    assert_eq!(v["end"], "surface");
    let segments = v["segments"].as_array().expect("segments");
    assert_eq!(segments.len(), 2, "{v}");
    let keys = [
        "origin",
        "direction",
        "t",
        "instance",
        "name",
        "model",
        "point",
        "normal",
        "portal",
        "mirror",
    ];
    for s in segments {
        let object = s.as_object().expect("a segment object");
        assert_eq!(object.len(), keys.len(), "{s}");
        for k in keys {
            assert!(object.contains_key(k), "{k} missing in {s}");
        }
    }
    let (first, last) = (&segments[0], &segments[1]);
    assert_eq!(first["portal"], true);
    assert_eq!(first["name"], "right");
    assert_eq!(first["model"], "portalsphere");
    assert_eq!(first["instance"], 15);
    assert!(
        near(vec3(&first["point"]), [0.0, 0.0, 7.49], 1e-5),
        "{first}"
    );
    assert!(
        near(vec3(&first["normal"]), [0.0, 0.0, -1.0], 1e-5),
        "{first}"
    );
    assert!((first["t"].as_f64().unwrap() - 1.49).abs() < 1e-5);
    // Out of the left sphere's far side, heading -z, to the front wall.
    assert!(
        near(vec3(&last["origin"]), [-7.27, 0.0, 9.49], 1e-5),
        "{last}"
    );
    assert!(
        near(vec3(&last["direction"]), [0.0, 0.0, -1.0], 1e-6),
        "{last}"
    );
    assert_eq!(last["portal"], false);
    assert!(
        near(vec3(&last["point"]), [-7.27, 0.0, -2.0], 1e-5),
        "{last}"
    );
}

#[test]
fn ray_ends_in_a_miss_or_at_the_hop_limit() {
    let v = json(&["ray", "levels/scene0.txt", "--eye=0,0,100", "--dir=0,0,1"]);
    assert_eq!(v["end"], "miss");
    let last = v["segments"].as_array().unwrap().last().unwrap().clone();
    for k in ["instance", "name", "model", "point", "normal", "t"] {
        assert!(last[k].is_null(), "{k} in {last}");
    }
    assert_eq!(last["portal"], false);
    let v = json(&[
        "ray",
        "levels/scene0.txt",
        "--eye=0,0,6",
        "--dir=0,0,1",
        "--max-hops",
        "0",
    ]);
    assert_eq!(v["end"], "hop-limit");
    assert_eq!(v["segments"].as_array().unwrap().len(), 1);
    assert_eq!(v["segments"][0]["portal"], true);
}

#[test]
fn walk_reproduces_the_issue_example() {
    let v = json(&[
        "walk",
        "levels/scene0.txt",
        "--eye=0,0,6",
        "--target=0,0,8.49",
        "--move=0,0,4",
    ]);
    let object = v.as_object().expect("an object");
    assert_eq!(object.len(), 5, "{v}");
    assert!(near(vec3(&v["eye"]), [-7.27, 0.0, 6.98], 1e-4), "{v}");
    assert!(near(vec3(&v["forward"]), [0.0, 0.0, -1.0], 1e-6), "{v}");
    assert!(near(vec3(&v["up"]), [0.0, 1.0, 0.0], 1e-6), "{v}");
    assert!((v["scale"].as_f64().unwrap() - 1.0).abs() < 1e-5, "{v}");
    assert_eq!(v["crossed"], 1);
}

#[test]
fn bad_flags_are_refused_with_what_to_do() {
    let scene0 = "levels/scene0.txt";
    refused(
        &["ray", scene0, "--eye=0,0,6", "--dir=0,0,0"],
        "--dir <DIR>': expected a non-zero direction",
    );
    refused(
        &["ray", scene0, "--eye=0,0,6", "--dir=0,nan,1"],
        "--dir <DIR>",
    );
    refused(
        &["ray", scene0, "--eye=0,0,6", "--dir=0,0,1", "--max-hops=-1"],
        "--max-hops",
    );
    refused(&["ray", scene0, "--eye=0,0,6"], "--dir");
    refused(
        &[
            "walk",
            scene0,
            "--eye=0,0,6",
            "--target=0,0,6",
            "--move=0,0,1",
        ],
        "different from its eye",
    );
    refused(
        &[
            "walk",
            scene0,
            "--eye=0,0,6",
            "--target=0,0,7",
            "--move=0,0,1",
            "--radius=-1",
        ],
        "--radius <RADIUS>': expected a radius in level units",
    );
    refused(
        &["ray", "levels/none.txt", "--eye=0,0,6", "--dir=0,0,1"],
        "none.txt",
    );
}

/// The corridor written to a scratch folder (with the models it names)
/// with `edit` applied to its text.
fn corridor_copy(name: &str, edit: impl Fn(&str) -> String) -> std::path::PathBuf {
    let repo = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    for model in [
        "planeup",
        "plannedown",
        "planeright",
        "planeleft",
        "planeforward",
        "cube",
    ] {
        let file = format!("models/{model}.obj");
        std::fs::copy(repo.join("levels").join(&file), dir.join(&file)).unwrap();
    }
    let text = std::fs::read_to_string(repo.join("levels/corridor.txt")).unwrap();
    let level = dir.join("corridor.txt");
    std::fs::write(&level, edit(&text)).unwrap();
    level
}

#[test]
fn a_link_too_small_to_travel_is_refused_and_a_long_walk_crosses() {
    // North scaled by 1e-20: the walk through it printed a null pose.
    let tiny = corridor_copy("tiny-link", |t| {
        t.replace("0 180 0 1 1 1", "0 180 0 1e-20 1e-20 1e-20")
    });
    let tiny = tiny.to_str().unwrap();
    let walk = [
        "walk",
        tiny,
        "--eye=0,0,2",
        "--target=0,0,10",
        "--move=0,0,-5",
    ];
    refused(&walk, "factor of at most 1e6");
    refused(
        &["ray", tiny, "--eye=0,0,2", "--dir=0,0,-1"],
        "factor of at most 1e6",
    );
    // A step whose square overflows f32 used to return the start, crossed 0.
    let plain = corridor_copy("long-walk", str::to_string);
    let v = json(&[
        "walk",
        plain.to_str().unwrap(),
        "--eye=0,0,2",
        "--target=0,0,10",
        "--move=0,0,1e30",
    ]);
    assert!(v["crossed"].as_u64().unwrap() > 0, "{v}");
    let eye = vec3(&v["eye"]);
    assert!(eye.iter().all(|c| c.is_finite()), "{v}");
}

#[test]
fn json_never_prints_a_negative_zero() {
    // The corridor walk's up is (0, 1, -0) in f32 arithmetic.
    let out = raygate(&[
        "walk",
        "levels/corridor.txt",
        "--eye=0,0,2",
        "--target=0,0,10",
        "--move=0,0,1",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success() && text.contains("\"up\""), "{text}");
    assert!(!text.contains("-0.0"), "{text}");
}
