//! Every key and button of the window, in the words the help panel shows
//! (events.rs and the controllers act on them).

/// (keys, what they do).
pub const KEYS: &[(&str, &str)] = &[
    (
        "W A S D",
        "move (fly: on the level's horizontal plane; walk: on the floor)",
    ),
    ("Space / C", "fly: rise / sink; walk: Space jumps"),
    ("Shift", "move faster"),
    ("left mouse drag", "look around"),
    ("Tab", "capture the cursor for looking (again to release)"),
    ("F", "switch between fly and walk"),
    ("G", "walk: gravity on / off"),
    ("H", "help panel on / off"),
    (
        "R",
        "switch renderer: rt -> raster-texture -> raster-stencil -> hybrid (the HUD names it)",
    ),
    ("F1", "HUD on / off"),
    ("Esc", "quit"),
];
