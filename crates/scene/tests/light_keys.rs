//! The lighting keys: `% Light:`'s radius, `% Shadows:`,
//! `% LightHops:`, `% Bounces:` and `mirror=`, their defaults and every
//! error they can give.

use std::path::{Path, PathBuf};

use scene::limits::{MAX_BOUNCES, MAX_LIGHT_HOPS, MAX_LIGHT_PATHS, light_paths};
use scene::{Level, LevelError};

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels/models")
}

fn parse(text: &str) -> Result<Level, LevelError> {
    Level::parse(text, "t.txt", &models())
}

fn ok(text: &str) -> Level {
    parse(text).unwrap_or_else(|e| panic!("{e}"))
}

/// Parsing fails at `line:column` with a message containing `needle`.
#[track_caller]
fn fails(text: &str, line: usize, column: usize, needle: &str) {
    let msg = parse(text)
        .err()
        .unwrap_or_else(|| panic!("parsed: {text}"))
        .to_string();
    assert!(
        msg.starts_with(&format!("t.txt:{line}:{column}: ")),
        "{msg}"
    );
    assert!(msg.contains(needle), "{msg} lacks {needle}");
    assert!(msg.contains("expected"), "{msg}");
}

const CUBE: &str = "cube 0 0 0 0 0 0 1 1 1";

#[test]
fn defaults_are_shadows_on_two_light_hops_no_bounces() {
    let level = ok(CUBE);
    assert!(level.shadows);
    assert_eq!(level.light_hops, scene::level::DEFAULT_LIGHT_HOPS);
    assert_eq!(level.light_hops, 2);
    assert_eq!(level.bounces, 0);
    assert_eq!(level.instances[0].mirror, 0.0);
    assert_eq!(level.lights[0].radius, 0.0);
}

#[test]
fn keys_set_what_they_say() {
    let level = ok(&format!(
        "% Shadows: off\n% LightHops: 4\n% Bounces: 3\n% Light: 1 2 3 0.5 0.5 0.5 0.25\n{CUBE}"
    ));
    assert!(!level.shadows);
    assert_eq!((level.light_hops, level.bounces), (4, 3));
    assert_eq!(level.lights[0].radius, 0.25);
    let level = ok(&format!(
        "% SHADOWS: ON\n% lighthops: 0\n{CUBE} mirror=0.75"
    ));
    assert!(level.shadows);
    assert_eq!(level.light_hops, 0);
    assert_eq!(level.instances[0].mirror, 0.75);
}

#[test]
fn bad_values_are_refused_where_they_stand() {
    fails(&format!("% Shadows: maybe\n{CUBE}"), 1, 12, "on or off");
    fails(&format!("% Shadows:\n{CUBE}"), 1, 11, "on or off");
    fails(&format!("% Shadows: on off\n{CUBE}"), 1, 15, "on or off");
    fails(
        &format!("% LightHops: -1\n{CUBE}"),
        1,
        14,
        "whole number from 0 to 8",
    );
    fails(
        &format!("% LightHops: {}\n{CUBE}", MAX_LIGHT_HOPS + 1),
        1,
        14,
        "whole number",
    );
    fails(&format!("% LightHops: 1.5\n{CUBE}"), 1, 14, "whole number");
    fails(
        &format!("% Bounces: {}\n{CUBE}", MAX_BOUNCES + 1),
        1,
        12,
        "whole number from 0 to 16",
    );
    fails(
        &format!("% Bounces: 1\n% Bounces: 1\n{CUBE}"),
        2,
        3,
        "duplicate key Bounces",
    );
    fails(
        &format!("% Light: 0 0 0 1 1 1 -1\n{CUBE}"),
        1,
        22,
        "Light radius",
    );
    fails(
        &format!("% Light: 0 0 0 1 1 1 nan\n{CUBE}"),
        1,
        22,
        "finite",
    );
    fails(
        &format!("% Light: 0 0 0 1 1 1 1 1\n{CUBE}"),
        1,
        24,
        "6 or 7 numbers",
    );
    fails(
        &format!("{CUBE} mirror=2"),
        1,
        24,
        "mirror=R with R in 0..1",
    );
    fails(&format!("{CUBE} mirror=x"), 1, 24, "mirror=R");
    fails(
        "portalsphere 0 0 0 0 0 0 1 1 1 mirror=0.5\nportalsphere 3 0 0 0 0 0 1 1 1",
        1,
        32,
        "not a portal",
    );
    // A portal turned into a plain surface may be a mirror.
    let level = ok("portalsphere 0 0 0 0 0 0 1 1 1 portal=false mirror=0.5");
    assert_eq!(level.instances[0].mirror, 0.5);
}

/// `n` portal pairs, each portal in its own spot.
fn pairs(n: usize) -> String {
    (0..2 * n)
        .map(|i| format!("portalsphere {} 0 0 0 0 0 1 1 1\n", 3 * i))
        .collect()
}

#[test]
fn light_paths_are_capped() {
    // 5 pairs, 4 lights: with 2 hops 4 · (1 + 10 + 90) paths.
    assert!(light_paths(4, 5, 2) > MAX_LIGHT_PATHS);
    let lights = "% Light: 0 5 0 1 1 1\n".repeat(4);
    fails(
        &format!("% LightHops: 2\n{lights}{}", pairs(5)),
        1,
        14,
        "light paths per shading point: expected at most 64",
    );
    // The default asks only for what fits: 4 · (1 + 10) with one hop.
    let level = ok(&format!("{lights}{}", pairs(5)));
    assert_eq!(level.light_hops, 1);
    let level = ok(&format!("{lights}{}", pairs(1)));
    assert_eq!(level.light_hops, 2);
}
