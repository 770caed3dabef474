//! `% PortalSize: w h`: the portal gun's quad size, parsed as strictly as
//! the other keys, with `file:line:column` errors.

use std::path::{Path, PathBuf};

use scene::Level;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../levels/models")
}

fn parse(key: &str) -> Result<Level, String> {
    let text = format!("{key}\ncube 0 0 0 0 0 0 1 1 1\n");
    Level::parse(&text, "t.txt", &models()).map_err(|e| e.to_string())
}

#[test]
fn portal_size_is_read_and_defaults_to_none() {
    assert_eq!(
        parse("% PortalSize: 0.5 1.25").unwrap().portal_size,
        Some([0.5, 1.25])
    );
    assert_eq!(
        parse("% portalsize: 2 3").unwrap().portal_size,
        Some([2.0, 3.0])
    );
    assert_eq!(parse("# none").unwrap().portal_size, None);
}

#[test]
fn bad_portal_sizes_name_line_column_and_what_was_expected() {
    let cases = [
        (
            "% PortalSize: 1",
            "t.txt:1:16: expected 2 numbers after PortalSize: (w h), found 1",
        ),
        (
            "% PortalSize: 1 2 3",
            "t.txt:1:19: expected 2 numbers after PortalSize",
        ),
        (
            "% PortalSize: 0 2",
            "t.txt:1:15: expected PortalSize w of at least 0.001 and at most 1e6",
        ),
        (
            "% PortalSize: 1 -2",
            "t.txt:1:17: expected PortalSize h of at least 0.001",
        ),
        (
            "% PortalSize: 1 2e7",
            "t.txt:1:17: expected PortalSize h of at least 0.001",
        ),
        ("% PortalSize: 1 NaN", "t.txt:1:17: "),
        ("% PortalSize: 1 2\n% PortalSize: 1 2", "t.txt:2:3: "),
    ];
    for (key, want) in cases {
        let e = parse(key).expect_err(key);
        assert!(e.starts_with(want), "{key}: {e}");
    }
}
