//! The browser build's page in headless Chromium (WebGPU on SwiftShader):
//! its canvas against the CPU reference, a scripted sequence against the
//! native window's, and what the page says when it cannot go on. They
//! need the built page and Chromium, so they are ignored by plain `cargo
//! test`; `scripts/web test` builds the page and runs them.

#[path = "common/browser.rs"]
mod browser;
#[path = "common/window.rs"]
mod window;

use std::path::Path;
use std::sync::OnceLock;
use std::time::Duration;

use browser::{Browser, NO_WEBGPU, WEBGPU};
use serde_json::Value;
use world::World;

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

fn url() -> &'static str {
    static URL: OnceLock<String> = OnceLock::new();
    URL.get_or_init(|| browser::serve(browser::site()))
}

fn level_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("levels")
        .join(name)
}

/// The CPU reference of `level`'s own camera at the page's size, one
/// sample a pixel, in camera-relative coordinates as the window traces.
fn reference(level: &str) -> image::RgbaImage {
    let mut world = World::load(&level_path(level)).unwrap();
    let camera = world.camera();
    world.set_origin(camera.eye);
    let settings = trace::RenderSettings {
        width: WIDTH,
        height: HEIGHT,
        ..Default::default()
    };
    let frame = world.frame(&camera, &settings).unwrap();
    trace::render(world.flat(), &frame).0
}

fn frames_presented(at_least: u64) -> impl Fn(&Value) -> bool {
    move |s: &Value| {
        s["presented"].as_u64().is_some_and(|n| n >= at_least) || !s["failed"].is_null()
    }
}

/// The page on scene0 at the test size, one sample a pixel, once it has
/// shown two frames: its news then.
fn showing_scene0(browser: &Browser) -> Value {
    browser.open(&format!(
        "{}/?level=scene0&width={WIDTH}&height={HEIGHT}&samples=1",
        url()
    ));
    browser.wait_for("frames", Duration::from_secs(240), frames_presented(2))
}

/// Waits until the page shows level `name` (`what`, in a timeout's
/// message), neither failed nor refused, and draws two more frames of it.
fn replaced_by(browser: &Browser, what: &str, name: &str) {
    let state = browser.wait_for(what, Duration::from_secs(240), |s| {
        !s["failed"].is_null()
            || s["refused"].as_array().is_some_and(|r| !r.is_empty())
            || s["level"].as_str() == Some(name)
    });
    assert!(
        state["failed"].is_null() && state["refused"].as_array().is_some_and(Vec::is_empty),
        "{what}: {state}"
    );
    let before = state["presented"].as_u64().unwrap();
    browser.wait_for(
        "its frames",
        Duration::from_secs(120),
        frames_presented(before + 2),
    );
}

/// The page's canvas after a few frames of `level`, without the HUD.
fn page_image(browser: &Browser, level: &str) -> image::RgbaImage {
    let name = level.trim_end_matches(".txt");
    browser.open(&format!(
        "{}/?level={name}&width={WIDTH}&height={HEIGHT}&scale=1&samples=1&hud=0",
        url()
    ));
    let state = browser.wait_for("frames", Duration::from_secs(240), frames_presented(3));
    assert!(
        state["failed"].is_null(),
        "{level}: the page stopped: {}",
        state["failed"]
    );
    assert_eq!(state["level"].as_str(), Some(name), "{level}: {state}");
    browser.element_png("#view")
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn the_page_shows_what_the_cpu_reference_shows() {
    let browser = Browser::start(WEBGPU);
    for level in [
        "scene0.txt",
        "corridor.txt",
        "dark-room.txt",
        "bunny-portal.txt",
    ] {
        let shown = page_image(&browser, level);
        let expected = reference(level);
        let d = trace::diff::diff(&shown, &expected, trace::diff::PARITY_THRESHOLD);
        eprintln!(
            "{level}: {} of {} pixels over {}/255 ({:.3}%), max difference {}",
            d.differing,
            d.pixels,
            trace::diff::PARITY_THRESHOLD,
            d.differing_fraction() * 100.0,
            d.max_delta
        );
        if !d.within(trace::diff::PARITY_FRACTION) {
            let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/web/failures");
            std::fs::create_dir_all(&dir).unwrap();
            shown.save(dir.join(format!("{level}.page.png"))).unwrap();
            expected
                .save(dir.join(format!("{level}.reference.png")))
                .unwrap();
            panic!(
                "{level}: the page's canvas differs from the CPU reference: {d:?} (both images in {})",
                dir.display()
            );
        }
    }
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn the_comparison_rejects_another_view() {
    // The same comparison would fail on a wrong image: scene0's canvas
    // against the corridor's reference.
    let browser = Browser::start(WEBGPU);
    let shown = page_image(&browser, "scene0.txt");
    let d = trace::diff::diff(
        &shown,
        &reference("corridor.txt"),
        trace::diff::PARITY_THRESHOLD,
    );
    assert!(!d.within(trace::diff::PARITY_FRACTION), "{d:?}");
}

/// Into the gun room's portal pair: both portals placed, a ball thrown,
/// then a walk through the first portal.
const GUN_SCRIPT: &str = "turn 0 -12.5\nplace 1\nturn 0 12.5\nturn -90 0\nplace 1\nturn 180 0\nplace 2\n\
     turn -90 0\nthrow\nwait 30\nturn 90 0\nmove 7 0 0\npose\nquit\n";

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn a_scripted_sequence_ends_where_the_native_window_ends() {
    let session = window::Session::new("webscript", 760);
    let script = session.dir.join("gun.script");
    std::fs::write(&script, GUN_SCRIPT).unwrap();
    let level = level_path("gun-room.txt");
    let args = [
        "play",
        level.to_str().unwrap(),
        "--script",
        script.to_str().unwrap(),
        "--width",
        "320",
        "--height",
        "180",
        "--gpu",
    ];
    let out = window::run_with_limit(session.command(&args), Duration::from_secs(300), "play");
    let log = window::describe(&out);
    assert!(out.status.success(), "{log}");
    let native: Value = String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|l| serde_json::from_str(l).ok())
        .unwrap_or_else(|| panic!("no pose from the native window:\n{log}"));

    let browser = Browser::start(WEBGPU);
    let encoded: String = GUN_SCRIPT
        .bytes()
        .map(|b| match b {
            b'a'..=b'z' | b'A'..=b'Z' | b'0'..=b'9' => (b as char).to_string(),
            _ => format!("%{b:02X}"),
        })
        .collect();
    browser.open(&format!(
        "{}/?level=gun-room&width={WIDTH}&height={HEIGHT}&script={encoded}",
        url()
    ));
    let state = browser.wait_for("the script's pose", Duration::from_secs(300), |s| {
        s["poses"].as_array().is_some_and(|p| !p.is_empty()) || !s["failed"].is_null()
    });
    assert!(
        state["failed"].is_null(),
        "the page stopped: {}",
        state["failed"]
    );
    let page = &state["poses"][0];
    assert_eq!(
        page["crossed"], native["crossed"],
        "page {page}, native {native}"
    );
    for key in ["eye", "forward", "up"] {
        for axis in 0..3 {
            let (a, b) = (
                page[key][axis].as_f64().unwrap(),
                native[key][axis].as_f64().unwrap(),
            );
            assert!((a - b).abs() < 1e-6, "{key}: page {page}, native {native}");
        }
    }
    // The walk went through a portal, so the match covers travel too.
    assert!(
        native["crossed"].as_u64().is_some_and(|c| c > 0),
        "{native}"
    );
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn without_webgpu_the_page_says_what_to_enable() {
    let browser = Browser::start(NO_WEBGPU);
    browser.open(&format!("{}/?level=scene0", url()));
    let message = browser.wait_for_problem("WebGPU off", Duration::from_secs(60));
    assert!(message.contains("needs WebGPU"), "{message}");
    assert!(message.contains("--enable-unsafe-webgpu"), "{message}");
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn a_bad_level_opened_is_named_with_its_line_and_the_last_good_one_stays() {
    let session = window::Session::new("webbad", 780);
    let bad = session.dir.join("broken.txt");
    std::fs::write(&bad, "cube 0 0 0 0 0 0 1 1 1\ncube 1 2 three 0 0 0 1 1 1\n").unwrap();
    let browser = Browser::start(WEBGPU);
    showing_scene0(&browser);
    browser.send_keys("#file", bad.to_str().unwrap());
    let state = browser.wait_for("the refusal", Duration::from_secs(60), |s| {
        s["refused"].as_array().is_some_and(|r| !r.is_empty())
    });
    let message = state["refused"][0].as_str().unwrap().to_string();
    assert!(message.starts_with("broken.txt:2:"), "{message}");
    let problem = browser.problem().expect("the message on the page");
    assert!(problem.contains("broken.txt:2:") && problem.contains("keeping the last good level"));
    let before = state["presented"].as_u64().unwrap();
    let after = browser.wait_for(
        "more frames",
        Duration::from_secs(120),
        frames_presented(before + 2),
    );
    assert_eq!(after["level"].as_str(), Some("scene0"), "{after}");
    assert!(after["failed"].is_null(), "{after}");
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn r_switches_the_renderer_on_the_page_as_in_the_window() {
    let browser = Browser::start(WEBGPU);
    let state = showing_scene0(&browser);
    assert_eq!(state["renderer"].as_str(), Some("rt"), "{state}");
    browser.send_keys("#view", "r");
    let state = browser.wait_for("the switch", Duration::from_secs(240), |s| {
        s["renderer"].as_str() == Some("raster-texture") || !s["failed"].is_null()
    });
    assert!(
        state["failed"].is_null(),
        "the page stopped: {}",
        state["failed"]
    );
    let before = state["presented"].as_u64().unwrap();
    let after = browser.wait_for(
        "raster frames",
        Duration::from_secs(120),
        frames_presented(before + 3),
    );
    assert!(after["failed"].is_null(), "{after}");
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn a_canvas_past_the_limits_is_refused_on_the_page() {
    let browser = Browser::start(WEBGPU);
    browser.open(&format!(
        "{}/?level=scene0&width=100000&height=100000",
        url()
    ));
    let message = browser.wait_for_problem("an impossible size", Duration::from_secs(120));
    assert!(message.contains("100000"), "the figure named: {message}");
    assert_eq!(browser.state()["presented"].as_u64(), Some(0));
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn a_gltf_level_opened_on_the_page_replaces_the_one_shown() {
    let browser = Browser::start(WEBGPU);
    showing_scene0(&browser);
    let gltf = level_path("blender-gallery.glb");
    browser.send_keys("#file", gltf.to_str().unwrap());
    let expected = scene::Level::load(&gltf).unwrap().name;
    replaced_by(&browser, "the glTF level", &expected);
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn files_dropped_on_the_page_open_as_a_level() {
    let browser = Browser::start(WEBGPU);
    showing_scene0(&browser);
    // A level naming a shipped model and one dropped with it.
    let cube = std::fs::read_to_string(level_path("models/cube.obj")).unwrap();
    browser.run(&format!(
        "const files = [new File([{level:?}], 'dropped.txt'), new File([{cube:?}], 'box.obj')];
         const data = new DataTransfer();
         for (const f of files) data.items.add(f);
         document.body.dispatchEvent(new DragEvent('drop', {{ dataTransfer: data, bubbles: true, cancelable: true }}));",
        level = "% Camera: 0 0 -6 0 0 0 45\nbox 0 0 0 0 0 0 1 1 1\nsphere 2 0 0 0 0 0 1 1 1\n",
    ));
    replaced_by(&browser, "the dropped level", "dropped");
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn an_unknown_level_in_the_url_names_the_shipped_ones() {
    let browser = Browser::start(WEBGPU);
    browser.open(&format!("{}/?level=no-such-level", url()));
    let message = browser.wait_for_problem("an unknown level", Duration::from_secs(120));
    assert!(message.contains("no-such-level"), "{message}");
    assert!(
        message.contains("corridor") && message.contains("scene0"),
        "{message}"
    );
}

#[test]
#[ignore = "needs the built page and Chromium: scripts/web test"]
fn a_bad_url_parameter_is_named_on_the_page() {
    let browser = Browser::start(WEBGPU);
    for (query, named) in [
        ("samples=100000", "samples"),
        ("max_hops=5000", "max_hops"),
        ("renderer=photon", "renderer"),
        ("scale=2", "scale"),
    ] {
        browser.open(&format!("{}/?level=scene0&{query}", url()));
        let message = browser.wait_for_problem(query, Duration::from_secs(120));
        assert!(message.contains(named), "{query}: {message}");
        assert_eq!(browser.state()["presented"].as_u64(), Some(0), "{query}");
    }
}
