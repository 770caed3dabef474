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
