//! The script parser's unit tests.

use super::*;

fn parse_str(text: &str) -> Result<Vec<Command>, ScriptError> {
    parse(text, Path::new("s.txt"))
}

#[test]
fn parses_every_command_and_skips_comments() {
    let text = "# a script\nturn 90 -5\n\n  move 4 0 0.5 # forward\nwait 3\npose\n\
                screenshot a.png\nsave b.txt\nquit\n";
    let commands = parse_str(text).unwrap();
    assert_eq!(
        commands,
        vec![
            Command::Turn {
                yaw: 90.0,
                pitch: -5.0
            },
            Command::Move {
                forward: 4.0,
                right: 0.0,
                up: 0.5
            },
            Command::Wait(3),
            Command::Pose,
            Command::Screenshot("a.png".into()),
            Command::Save("b.txt".into()),
            Command::Quit,
        ]
    );
}

fn error(text: &str) -> String {
    parse_str(text).unwrap_err().to_string()
}

#[test]
fn errors_name_line_column_and_what_was_expected() {
    assert!(error("pose\n  jump 1\n").starts_with("s.txt:2:3: unknown command \"jump\""));
    assert!(error("turn 1\n").starts_with("s.txt:1:1: turn takes 2 argument(s), found 1"));
    assert!(error("move 1 2 3 4\n").starts_with("s.txt:1:12: move takes 3"));
    assert!(error("turn 1 NaN\n").starts_with("s.txt:1:8: expected a finite number"));
    assert!(error("move inf 0 0\n").starts_with("s.txt:1:6: expected a finite number"));
    // The bound `walk --move` has: a longer step cannot travel in f32.
    assert!(error("move 1e31 0 0\n").starts_with("s.txt:1:6: expected a finite number"));
    assert!(error("wait -1\n").starts_with("s.txt:1:6: expected frames"));
    assert!(error("wait 99999999\n").starts_with("s.txt:1:6: expected frames"));
    assert!(error("set a 1 2 3 0 0 0 1 1\n").starts_with("s.txt:1:1: set takes 10"));
    assert!(error("set a 1 2 3 0 x 0 1 1 1\n").contains("for rotation y"));
    assert!(error("link a b c d\n").starts_with("s.txt:1:12: link takes 2 to 3"));
    assert!(error("link a b 1,2\n").starts_with("s.txt:1:10: expected doorway"));
}

#[test]
fn a_byte_order_mark_is_skipped_as_levels_skip_it() {
    let commands = parse_str("\u{feff}pose\nquit\n").unwrap();
    assert_eq!(commands, vec![Command::Pose, Command::Quit]);
}

#[test]
fn place_and_throw_parse_and_check_the_colour() {
    let commands = parse_str("place 1\nplace 2\nthrow\n").unwrap();
    assert_eq!(
        commands,
        vec![
            Command::Place(world::PortalColour::One),
            Command::Place(world::PortalColour::Two),
            Command::Throw,
        ]
    );
    assert!(error("place 3\n").starts_with("s.txt:1:7: expected 1 or 2, found \"3\""));
    assert!(error("place\n").starts_with("s.txt:1:1: place takes 1"));
    assert!(error("throw 1\n").starts_with("s.txt:1:7: throw takes 0"));
}

#[test]
fn renderer_parses_the_names_render_takes() {
    let commands = parse_str("renderer raster-stencil\nrenderer rt\n").unwrap();
    assert_eq!(
        commands,
        vec![
            Command::Renderer(raster::RendererKind::Raster(raster::Method::Stencil)),
            Command::Renderer(raster::RendererKind::RayTraced),
        ]
    );
    assert!(
        error("renderer raster\n").starts_with("s.txt:1:10: "),
        "{}",
        error("renderer raster\n")
    );
    assert!(error("renderer\n").starts_with("s.txt:1:1: renderer takes 1"));
}

#[test]
fn set_and_link_parse_placements_and_mappings() {
    let commands = parse_str("set door 1 2 3 0 90 0 1 2 1\nlink 14 15\nlink a b 0,90,0\n");
    let commands = commands.unwrap();
    assert_eq!(
        commands[0],
        Command::Set {
            name: "door".into(),
            placement: Placement {
                position: [1.0, 2.0, 3.0],
                rotation_deg: [0.0, 90.0, 0.0],
                scale: [1.0, 2.0, 1.0],
            },
        }
    );
    let link = |a: &str, b: &str, mapping| Command::Link {
        a: a.into(),
        b: b.into(),
        mapping,
    };
    assert_eq!(commands[1], link("14", "15", LinkMapping::Doorway));
    assert_eq!(
        commands[2],
        link("a", "b", LinkMapping::Euler([0.0, 90.0, 0.0]))
    );
}
