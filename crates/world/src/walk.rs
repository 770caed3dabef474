//! Walking: a body that moves on its floor, falls under gravity and
//! stands on what is under it, every motion one [`trace::travel`] step
//! through portals (walls stop it a radius short, portals carve their
//! walls, sphere portals and scaled links work as for the fly camera).
//!
//! The floor is the plane across the body's own up (the camera's up
//! reference): WASD moves along the forward direction projected onto that
//! plane, gravity pulls along its down. A link that rotates carries the up
//! with the body, so after it the body walks on the mapped floor and falls
//! towards it. The body is its eye: the travelled point is the camera,
//! with the travel radius; its legs are a ray cast down from the eye
//! ([`ground`]) that holds the eye [`EYE_HEIGHT`] above the first surface
//! below it, through portals. Ground that rises by at most [`MAX_STEP`]
//! is stepped onto; higher ground blocks the horizontal move like a wall.

use accel::layout::{Frame, Link};
use glam::DVec3;
use trace::portal::{PathVisitor, follow};
use trace::travel::{DEFAULT_RADIUS, Pose, TravelRules, travel};
use trace::traverse::{Hit, NO_INSTANCE, Ray};

use crate::Camera;
pub use crate::physics::GRAVITY;
use crate::physics::Surroundings;

/// How far the eye stands above the floor, level units at scale 1.
pub const EYE_HEIGHT: f64 = 1.0;
/// The highest rise of the ground a walking body steps onto, level units
/// at scale 1.
pub const MAX_STEP: f64 = 0.4;
/// The upward speed a jump starts with, level units per second at scale 1
/// (a jump about 0.8 high).
pub const JUMP_SPEED: f64 = 4.0;
/// Ground within this of the eye height counts as under the feet, level
/// units at scale 1: absorbs the rounding of a landing.
const STAND_TOLERANCE: f64 = 1e-3;

/// A walking body: its camera (whose `up` is the floor's up, a unit
/// vector) and what it carries between steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walker {
    pub camera: Camera,
    /// Size relative to the start (links that scale change it).
    pub scale: f64,
    /// The exit portal not yet left (`trace::travel::Pose::ignoring`).
    pub ignoring: u32,
    /// Portals crossed by the last step.
    pub crossed: u32,
    /// Speed along the up, body units per second (negative: falling).
    pub vertical_speed: f64,
    /// Standing on the ground after the last step.
    pub grounded: bool,
}

impl Walker {
    /// A body at `camera`, its floor across `camera.up`.
    pub fn new(camera: Camera) -> Walker {
        Walker {
            camera: Camera {
                up: camera.up.try_normalize().unwrap_or(DVec3::Y),
                ..camera
            },
            scale: 1.0,
            ignoring: NO_INSTANCE,
            crossed: 0,
            vertical_speed: 0.0,
            grounded: false,
        }
    }
}

/// How a body walks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkRules {
    /// Travel radius at scale 1 (walls stop the eye this far away).
    pub radius: f32,
    pub max_hops: u32,
    /// Falls and stands on the ground; without it the body keeps its
    /// height above the floor plane (it walks on air).
    pub gravity: bool,
}

impl Default for WalkRules {
    fn default() -> WalkRules {
        WalkRules {
            radius: DEFAULT_RADIUS,
            max_hops: 16,
            gravity: true,
        }
    }
}

/// One step's intent.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WalkInput {
    /// Distance along the floor's forward this step, level units at scale 1.
    pub forward: f64,
    /// Distance along the floor's right this step, level units at scale 1.
    pub right: f64,
    /// Jump if standing.
    pub jump: bool,
}

/// The forward direction on the floor and the floor's right for `camera`
/// (whose `up` is the floor's up); a body looking straight up or down
/// walks along the image's up instead.
pub fn floor_axes(camera: &Camera) -> (DVec3, DVec3) {
    let up = camera.up;
    let flat = camera.forward - up * camera.forward.dot(up);
    let heading = flat
        .try_normalize()
        .unwrap_or_else(|| camera.basis().1 - up * camera.basis().1.dot(up))
        .try_normalize()
        .unwrap_or_else(|| up.any_orthonormal_vector());
    (heading, heading.cross(up))
}

/// Turns `camera` by `yaw` (positive: right) about its floor's up and by
/// `pitch` (positive: up), radians; pitch stays short of the up itself.
pub fn turn_on_floor(camera: &mut Camera, yaw: f64, pitch: f64, max_pitch: f64) {
    let up = camera.up;
    let (heading, right) = floor_axes(camera);
    let current = camera.forward.dot(up).clamp(-1.0, 1.0).asin();
    let pitch = (current + pitch).clamp(-max_pitch, max_pitch);
    let heading = (heading * yaw.cos() + right * yaw.sin()).normalize();
    camera.forward = (heading * pitch.cos() + up * pitch.sin()).normalize();
}

/// The body after one step of `dt` seconds: the horizontal move, then the
/// ground under it, then gravity's fall or a jump's rise.
pub fn step(
    place: Surroundings,
    walker: &Walker,
    input: WalkInput,
    dt: f64,
    rules: &WalkRules,
) -> Walker {
    let frame = tolerances(place, walker, rules);
    let mut body = *walker;
    body.crossed = 0;
    let (heading, right) = floor_axes(&body.camera);
    let horizontal = (heading * input.forward + right * input.right) * body.scale;
    if horizontal != DVec3::ZERO {
        move_by(place, &frame, &mut body, horizontal, rules);
    }
    if !rules.gravity {
        body.vertical_speed = 0.0;
        body.grounded = false;
        return body;
    }
    let fall_reach = (body.vertical_speed.min(0.0).abs() + GRAVITY * dt) * dt;
    let mut below = ground(place, &frame, &body, rules, EYE_HEIGHT + fall_reach);
    let height = EYE_HEIGHT * body.scale;
    if let Some(d) = below
        && d < height - STAND_TOLERANCE * body.scale
    {
        let rise = height - d;
        if horizontal != DVec3::ZERO && rise > MAX_STEP * body.scale {
            // Too high to step onto: the move is undone, as a wall's.
            body = Walker {
                crossed: 0,
                ..*walker
            };
            below = ground(place, &frame, &body, rules, EYE_HEIGHT + fall_reach);
        } else {
            let lift = body.camera.up * rise;
            move_by(place, &frame, &mut body, lift, rules);
            below = Some(height);
        }
    }
    let standing = below.is_some_and(|d| d <= height + STAND_TOLERANCE * body.scale);
    body.grounded = standing;
    if standing {
        body.vertical_speed = if input.jump { JUMP_SPEED } else { 0.0 };
        if !input.jump {
            return body;
        }
    }
    fall(place, &frame, &mut body, below, dt, rules);
    body
}

/// Gravity's part of a step: the speed changes by `GRAVITY · dt`, the body
/// moves along its up by the step's distance, landing `EYE_HEIGHT` above
/// the ground `below` (path length from the eye) if it reaches it.
fn fall(
    place: Surroundings,
    frame: &Frame,
    body: &mut Walker,
    below: Option<f64>,
    dt: f64,
    rules: &WalkRules,
) {
    let start_speed = body.vertical_speed;
    body.vertical_speed -= GRAVITY * dt;
    let mut distance = (start_speed + body.vertical_speed) * 0.5 * dt;
    let height = EYE_HEIGHT * body.scale;
    if let Some(d) = below
        && distance < 0.0
        && -distance * body.scale >= d - height
    {
        distance = -(d - height).max(0.0) / body.scale;
        body.vertical_speed = 0.0;
        body.grounded = true;
    } else {
        body.grounded = false;
    }
    if distance == 0.0 {
        return;
    }
    let displacement = body.camera.up * distance * body.scale;
    let contacts = move_by(place, frame, body, displacement, rules);
    if contacts > 0 {
        // A ceiling stops a rise; something the ground ray missed stops a fall.
        body.grounded = distance < 0.0;
        body.vertical_speed = 0.0;
    }
}

/// The frame whose tolerances travel and the ground ray use.
fn tolerances(place: Surroundings, walker: &Walker, rules: &WalkRules) -> Frame {
    place.frame(&walker.camera, rules.max_hops)
}

/// Moves the body by `displacement` (world units) through portals; its
/// floor heading and up travel as the pose, its pitch is kept. Returns the
/// wall contacts.
fn move_by(
    place: Surroundings,
    frame: &Frame,
    body: &mut Walker,
    displacement: DVec3,
    rules: &WalkRules,
) -> u32 {
    let origin = place.origin();
    let camera = body.camera;
    let (heading, _) = floor_axes(&camera);
    let pitch = camera.forward.dot(camera.up).clamp(-1.0, 1.0).asin();
    let start = Pose {
        position: (camera.eye - origin).as_vec3(),
        forward: heading.as_vec3(),
        up: camera.up.as_vec3(),
        scale: body.scale as f32,
        ignoring: body.ignoring,
    };
    let travel_rules = TravelRules {
        radius: rules.radius,
        max_hops: rules.max_hops,
    };
    let step = displacement.as_vec3();
    let mut moved = travel(place.flat(), frame, start, step, &travel_rules);
    // Travel stops the body a radius short of a wall its step reaches; a
    // step that ends within the radius of one (short steps, frame by frame)
    // would creep up to it. The step lengthened by the radius finds such a
    // wall and stops a radius short of it; it is taken when it crosses the
    // same portals.
    // In f64: the squares of a long step's components overflow f32.
    let length = displacement.length();
    if length > 0.0 {
        let reach = f64::from(rules.radius * start.scale);
        let longer = travel(
            place.flat(),
            frame,
            start,
            (displacement * ((length + reach) / length)).as_vec3(),
            &travel_rules,
        );
        if moved.contacts == 0 && longer.contacts > 0 && longer.crossed == moved.crossed {
            moved = longer;
        }
    }
    let pose = moved.pose;
    let heading = pose.forward.as_dvec3().normalize();
    let up = pose.up.as_dvec3().normalize();
    body.camera = Camera {
        eye: pose.position.as_dvec3() + origin,
        forward: (heading * pitch.cos() + up * pitch.sin()).normalize(),
        up,
        fov_deg: camera.fov_deg,
    };
    body.scale = pose.scale as f64;
    body.ignoring = pose.ignoring;
    body.crossed += moved.crossed;
    moved.contacts
}

/// The path length (world units) from the body's eye straight down its up
/// to the first surface, through portals, looking `reach` body units far
/// at most; `None` when nothing is that close. A portal past the hop limit
/// counts as ground, as it stops a traveller.
pub fn ground(
    place: Surroundings,
    frame: &Frame,
    body: &Walker,
    rules: &WalkRules,
    reach: f64,
) -> Option<f64> {
    let reach = (reach * body.scale) as f32;
    let ray = Ray {
        origin: (body.camera.eye - place.origin()).as_vec3(),
        dir: (-body.camera.up).as_vec3().normalize(),
        t_min: 0.0,
        t_max: reach,
    };
    let mut probe = Probe { travelled: 0.0 };
    let (end, _) = follow(
        place.flat(),
        frame,
        ray,
        body.ignoring,
        rules.max_hops,
        &mut probe,
    );
    end.map(f64::from)
}

/// The ground ray's visitor: the path length to the surface it ends on.
struct Probe {
    travelled: f32,
}

impl PathVisitor for Probe {
    type Out = Option<f32>;

    fn miss(&mut self, _ray: &Ray) -> Option<f32> {
        None
    }

    fn surface(&mut self, _ray: &Ray, hit: &Hit) -> Option<f32> {
        Some(self.travelled + hit.t)
    }

    fn hop_limit(&mut self, ray: &Ray, hit: &Hit) -> Option<f32> {
        self.surface(ray, hit)
    }

    /// The rest of the reach goes on past the portal (distances beyond a
    /// scaling link are counted in the exit's units).
    fn portal(&mut self, ray: &Ray, hit: &Hit, _link: &Link, mut next: Ray) -> Ray {
        self.travelled += hit.t;
        next.t_max = (ray.t_max - hit.t).max(0.0);
        next
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(forward: DVec3, up: DVec3) -> Camera {
        Camera {
            eye: DVec3::ZERO,
            forward,
            up,
            fov_deg: 60.0,
        }
    }

    #[test]
    fn the_floor_heading_ignores_pitch_and_follows_a_rolled_up() {
        let c = camera(DVec3::new(0.0, 0.6, -0.8), DVec3::Y);
        let (heading, right) = floor_axes(&c);
        assert!((heading - DVec3::NEG_Z).length() < 1e-12, "{heading}");
        assert!((right - DVec3::X).length() < 1e-12, "{right}");
        // A body whose up is +X (carried through a rotated link) walks in the
        // plane x = const.
        let c = camera(DVec3::new(0.5, 0.0, -0.5).normalize(), DVec3::X);
        let (heading, _) = floor_axes(&c);
        assert!(heading.x.abs() < 1e-12 && (heading - DVec3::NEG_Z).length() < 1e-12);
    }

    #[test]
    fn turning_on_the_floor_keeps_the_pitch_and_turns_about_the_up() {
        let mut c = camera(DVec3::NEG_Z, DVec3::X);
        turn_on_floor(&mut c, std::f64::consts::FRAC_PI_2, 0.0, 1.5);
        assert!(
            c.forward.x.abs() < 1e-12,
            "stays on the floor {:?}",
            c.forward
        );
        turn_on_floor(&mut c, 0.0, 0.3, 1.5);
        assert!((c.forward.dot(DVec3::X) - 0.3f64.sin()).abs() < 1e-12);
    }
}
