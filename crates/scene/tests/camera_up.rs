//! `% Camera:`'s optional up vector: level coordinates like the eye,
//! refused where `scene::camera::up_ok` refuses it.

use std::path::PathBuf;

use glam::DVec3;
use scene::Level;
use scene::camera::UP_RULE;

const CUBE: &str = "cube 0 0 0 0 0 0 1 1 1";

fn parse(camera: &str) -> Result<Level, String> {
    let models = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../levels/models");
    Level::parse(&format!("{camera}\n{CUBE}"), "up.txt", &models).map_err(|e| e.to_string())
}

#[test]
fn up_defaults_to_plus_y_and_converts_like_a_point() {
    let level = parse("% Camera: 0 0 5 0 0 0").unwrap();
    assert_eq!(level.start_camera().up, DVec3::Y);
    let level = parse("% Camera: 0 0 5 0 0 0 45 1 1 2").unwrap();
    let spec = level.start_camera();
    assert_eq!(spec.up, DVec3::new(1.0, 1.0, -2.0), "level z is engine -z");
    assert_eq!(spec.fov_deg, 45.0);
    assert_eq!(level.default_camera().up, DVec3::Y);
}

#[test]
fn an_up_along_the_view_or_zero_is_refused_with_the_rule() {
    for bad in ["0 0 1", "0 0 -3", "0 0 0"] {
        let err = parse(&format!("% Camera: 0 0 5 0 0 0 60 {bad}")).unwrap_err();
        assert!(err.contains(UP_RULE), "{bad}: {err}");
        assert!(err.contains("up.txt:1:"), "{err}");
    }
}

#[test]
fn a_partial_up_is_refused() {
    for partial in ["60 1", "60 1 2"] {
        let err = parse(&format!("% Camera: 0 0 5 0 0 0 {partial}")).unwrap_err();
        assert!(err.contains("6, 7 or 10 numbers"), "{partial}: {err}");
    }
}

/// Found by `scripts/fuzz flat`: a camera looking straight down with the
/// default up indexed an up the line did not have. The default up suits
/// every view (the camera's basis borrows an axis for vertical ones).
#[test]
fn a_vertical_view_without_an_up_loads() {
    let level = parse("% Camera: 0 4 0 0 0 0 90").expect("a vertical view loads");
    assert_eq!(level.start_camera().up, glam::DVec3::Y);
}
