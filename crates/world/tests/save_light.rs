//! `save` writes the lighting keys (light radius, shadows, light hops,
//! bounces, mirrors) back: a level using every one
//! loads again to the same values, and a fixed point.

mod common;

use common::parse;
use world::World;

const LEVEL: &str = "\
% Shadows: off
% LightHops: 3
% Bounces: 5
% Light: 1 1.5 2 0.3 0.6 0.9 0.125
% Light: -1 1 2 1 1 1
cube 0 0 0 0 0 0 1 1 1 mirror=0.7
cube 3 0 0 0 0 0 1 1 1
";

#[test]
fn lighting_keys_round_trip() {
    let level = parse(LEVEL);
    let text = World::new(level.clone()).to_level_text();
    let again = parse(&text);
    assert!(!again.shadows, "{text}");
    assert_eq!((again.light_hops, again.bounces), (3, 5), "{text}");
    assert_eq!(again.lights, level.lights, "{text}");
    assert_eq!(again.lights[0].radius, 0.125);
    let mirrors: Vec<f32> = again.instances.iter().map(|i| i.mirror).collect();
    assert_eq!(mirrors, [0.7, 0.0], "{text}");
    assert_eq!(World::new(again).to_level_text(), text, "a fixed point");
    // The defaults are written out too.
    let defaults = World::new(parse("cube 0 0 0 0 0 0 1 1 1")).to_level_text();
    assert!(
        defaults.contains("% Shadows: on\n% LightHops: 2\n% Bounces: 0\n"),
        "{defaults}"
    );
}
