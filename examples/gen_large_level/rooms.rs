//! Room shells and the portals in their walls.

use super::{COLUMNS, HEIGHT, ROWS, SIZE, Writer, corner, num};

/// How far a wall portal stands in front of its wall, so that the two are
/// never coplanar.
const PORTAL_INSET: f64 = 0.02;

/// One of a room's four walls, by the direction it faces away from the room.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Wall {
    West,
    East,
    South,
    North,
}

impl Wall {
    /// Yaw (Unity degrees) that turns `planeforward` (facing level +z) to
    /// face into the room from this wall.
    fn inward_yaw(self) -> f64 {
        match self {
            Wall::South => 0.0,
            Wall::West => 90.0,
            Wall::North => 180.0,
            Wall::East => -90.0,
        }
    }

    fn letter(self) -> char {
        match self {
            Wall::West => 'w',
            Wall::East => 'e',
            Wall::South => 's',
            Wall::North => 'n',
        }
    }
}

/// A portal's outline on a wall: half width, half height and the height of
/// its centre above the floor.
#[derive(Clone, Copy)]
struct Opening {
    half_width: f64,
    half_height: f64,
    centre_y: f64,
}

const DOOR: Opening = Opening {
    half_width: 1.2,
    half_height: 1.5,
    centre_y: 1.5,
};
const WINDOW: Opening = Opening {
    half_width: 1.2,
    half_height: 0.6,
    centre_y: 2.2,
};
const SQUARE: Opening = Opening {
    half_width: 1.2,
    half_height: 1.2,
    centre_y: 1.5,
};

/// A colour per room, from a fixed palette (walls pale, floors darker).
fn room_colours(c: usize, r: usize) -> (String, String) {
    const PALETTE: [[f64; 3]; 5] = [
        [0.85, 0.78, 0.66],
        [0.66, 0.78, 0.85],
        [0.74, 0.85, 0.66],
        [0.85, 0.68, 0.72],
        [0.78, 0.74, 0.86],
    ];
    let wall = PALETTE[(c + 2 * r) % PALETTE.len()];
    let floor = PALETTE[(c + 3 * r + 1) % PALETTE.len()].map(|v| v * 0.6);
    let rgb = |v: [f64; 3]| format!("albedo={}", v.map(num).join(","));
    (rgb(wall), rgb(floor))
}

/// The six planes closing room `(c, r)`, every one facing in.
pub fn room_shell(w: &mut Writer, c: usize, r: usize) {
    let (x0, z0) = corner(c, r);
    let (h, half) = (SIZE / 2.0, HEIGHT / 2.0);
    let (cx, cz) = (x0 + h, z0 + h);
    let (wall, floor) = room_colours(c, r);
    let zero = [0.0; 3];
    w.place("planeup", [cx, 0.0, cz], zero, [h, 1.0, h], &floor);
    w.place("plannedown", [cx, HEIGHT, cz], zero, [h, 1.0, h], &wall);
    w.place("planeright", [x0, half, cz], zero, [1.0, half, h], &wall);
    w.place(
        "planeleft",
        [x0 + SIZE, half, cz],
        zero,
        [1.0, half, h],
        &wall,
    );
    w.place("planeforward", [cx, half, z0], zero, [h, half, 1.0], &wall);
    w.place(
        "planeback",
        [cx, half, z0 + SIZE],
        zero,
        [h, half, 1.0],
        &wall,
    );
}

/// A portal in the middle of `wall` of room `(c, r)`, named `name`,
/// `scale` times the size of `opening`. `outward` turns it to face the
/// wall instead of the room (the far end of a window link).
#[allow(clippy::too_many_arguments)]
fn wall_portal(
    w: &mut Writer,
    (c, r): (usize, usize),
    wall: Wall,
    opening: Opening,
    scale: f64,
    outward: bool,
    name: &str,
) {
    let (x0, z0) = corner(c, r);
    let mid = SIZE / 2.0;
    let (x, z) = match wall {
        Wall::West => (x0 + PORTAL_INSET, z0 + mid),
        Wall::East => (x0 + SIZE - PORTAL_INSET, z0 + mid),
        Wall::South => (x0 + mid, z0 + PORTAL_INSET),
        Wall::North => (x0 + mid, z0 + SIZE - PORTAL_INSET),
    };
    let yaw = wall.inward_yaw() + if outward { 180.0 } else { 0.0 };
    let s = [
        opening.half_width * scale,
        opening.half_height * scale,
        scale,
    ];
    let attrs = format!("portal=true name={name} albedo=0.9,0.9,0.9");
    let at = [x, opening.centre_y, z];
    w.place("planeforward", at, [0.0, yaw, 0.0], s, &attrs);
}

fn portal_name(c: usize, r: usize, wall: Wall) -> String {
    format!("room{c}{r}{}", wall.letter())
}

/// A portal pair through two walls: `a` faces into its room; `b` faces
/// into its room too, or away from it for a window (the identity mapping
/// carries what enters `a`'s front out of `b`'s back).
#[allow(clippy::too_many_arguments)]
fn wall_link(
    w: &mut Writer,
    a: ((usize, usize), Wall),
    b: ((usize, usize), Wall),
    opening: Opening,
    scales: (f64, f64),
    mapping: &str,
) {
    let (na, nb) = (
        portal_name(a.0.0, a.0.1, a.1),
        portal_name(b.0.0, b.0.1, b.1),
    );
    wall_portal(w, a.0, a.1, opening, scales.0, false, &na);
    wall_portal(w, b.0, b.1, opening, scales.1, mapping == "window", &nb);
    w.link(&na, &nb, mapping);
}

/// Every link between walls: doorways along each row, two windows and a
/// doorway between rows (so every room is reachable), a doorway rolled by
/// a quarter turn and one into a room at twice the scale.
pub fn wall_links(w: &mut Writer) {
    for r in 0..ROWS {
        for c in 0..COLUMNS - 1 {
            let (a, b) = (((c, r), Wall::East), ((c + 1, r), Wall::West));
            wall_link(w, a, b, DOOR, (1.0, 1.0), "doorway");
        }
    }
    let rows = [((0, 0), "window"), ((4, 1), "window"), ((2, 2), "doorway")];
    for ((c, r), mapping) in rows {
        let (a, b) = (((c, r), Wall::North), ((c, r + 1), Wall::South));
        let opening = if mapping == "window" { WINDOW } else { DOOR };
        wall_link(w, a, b, opening, (1.0, 1.0), mapping);
    }
    // The far room appears turned on its side.
    let (a, b) = (((1, 0), Wall::North), ((3, 2), Wall::South));
    wall_link(w, a, b, SQUARE, (1.0, 1.0), "0,180,90");
    // A half-size door on an outer wall opens on a full-size one: a
    // traveller comes out twice as large.
    let (a, b) = (((2, 0), Wall::South), ((2, 3), Wall::North));
    wall_link(w, a, b, DOOR, (0.5, 1.0), "doorway");
}
