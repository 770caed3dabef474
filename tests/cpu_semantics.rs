//! Portal semantics and the closed-room leak test on the CPU reference
//! tracer. `tests/gpu_semantics.rs` runs the same scenarios on the GPU.

mod common;

use common::*;

#[test]
fn closed_room_has_no_leaks() {
    let (leaks, total) = closed_room_leaks(
        &mut cpu,
        48,
        trace::RenderSettings::default().edge_tolerance,
    );
    println!("closed room: {leaks} of {total} primary rays escaped");
    assert_eq!(leaks, 0, "{leaks} of {total} rays slipped out of scene0");
}

#[test]
fn leak_detector_catches_an_open_room() {
    // Without the ceiling the same check must report escaping rays.
    let text = std::fs::read_to_string(repo().join("levels/scene0.txt")).unwrap();
    let open = text
        .replace("% ModelCount: 16", "% ModelCount: 15")
        .replace("plannedown -3.5 2 4 0 0 0 6.5 1 6\n", "");
    let mut level = level_from_text(&open);
    level.fog.colour = SENTINEL;
    let accel = accel::SceneAccel::build(&level, accel::BuildQuality::default());
    let img = render(
        &mut cpu,
        &level,
        &accel,
        &camera([0.0, 0.0, 2.0], [0.0, 1.0, 2.0], 90.0),
        &settings(32, 32),
    );
    assert!(count_colour(&img, rgba(SENTINEL)) > 100);
}

#[test]
fn doorway_mapping_shows_the_pyramid_and_window_does_not() {
    let (doorway, window) = doorway_vs_window(&mut cpu);
    println!("orange pixels: doorway {doorway}, window {window}");
    assert!(
        doorway > 50,
        "doorway mapping shows {doorway} orange pixels"
    );
    assert_eq!(window, 0, "window mapping shows {window} orange pixels");
}

#[test]
fn objects_behind_the_exit_portal_never_show() {
    let (differing, green) = banana_juice(&mut cpu);
    assert_eq!(
        green, 0,
        "the box behind the exit portal shows in {green} pixels"
    );
    assert_eq!(
        differing, 0,
        "{differing} pixels changed when a box was placed behind the exit portal"
    );
}

#[test]
fn facing_portals_end_in_the_terminal_colour_deterministically() {
    let (img, terminal) = corridor(&mut cpu, 8);
    let (w, h) = img.dimensions();
    assert_eq!(img.get_pixel(w / 2, h / 2).0, terminal, "innermost pixel");
    let terminal_pixels = count_colour(&img, terminal);
    assert!(
        terminal_pixels > 0 && terminal_pixels < (w * h / 4) as usize,
        "{terminal_pixels}"
    );
    let (again, _) = corridor(&mut cpu, 8);
    assert_eq!(
        img.as_raw(),
        again.as_raw(),
        "two renders of the corridor differ"
    );
    // More hops push the terminal disc further in: fewer terminal pixels.
    let (deeper, _) = corridor(&mut cpu, 16);
    assert!(count_colour(&deeper, terminal) <= terminal_pixels);
    let (none, _) = corridor(&mut cpu, 0);
    assert!(
        count_colour(&none, terminal) > terminal_pixels,
        "max_hops = 0 shows the terminal colour on every portal pixel"
    );
}

#[test]
fn view_through_a_portal_equals_the_direct_view_from_the_moved_camera() {
    let (through, direct, mask) = through_portal_equivalence(&mut cpu);
    let portal_pixels = mask.iter().filter(|&&m| m).count();
    assert!(
        portal_pixels > 2000,
        "the portal covers only {portal_pixels} pixels"
    );
    let mut bad = 0;
    for (i, m) in mask.iter().enumerate() {
        let (x, y) = (i as u32 % through.width(), i as u32 / through.width());
        let (a, b) = (through.get_pixel(x, y), direct.get_pixel(x, y));
        if *m && (0..3).any(|c| a[c].abs_diff(b[c]) > 2) {
            bad += 1;
        }
    }
    println!("through-portal vs direct: {bad} of {portal_pixels} portal pixels differ by > 2/255");
    // Tolerance: 0.5% of portal pixels (edges of objects seen through the
    // portal can round to the neighbouring triangle).
    assert!(
        bad * 200 <= portal_pixels,
        "{bad} of {portal_pixels} portal pixels differ"
    );
}
