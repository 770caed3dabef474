//! Travel: a body moved by a displacement in one step follows that segment
//! through portals under the ray rules (a crossing maps the rest of the
//! segment by the link's `M`; the exit portal is ignored until the body has
//! left it), sharing
//! the tracer's hop loop ([`crate::portal::follow`]). Walls stop it a radius
//! short of their plane and it slides along them.
//!
//! Works in the flat scene's coordinates; [`crate::query::LevelCoords`]
//! converts poses in and out.

use accel::FlatScene;
use accel::layout::{Frame, Link, NO_LINK};
use glam::Vec3;

use crate::portal::{PathVisitor, follow};
use crate::shade::shading_normal;
use crate::traverse::{Hit, NO_INSTANCE, Ray, closest_hit, instance_hit};
use crate::vec::{transform_normal, transform_vector, v3};

/// A traveller's radius in level units when the caller names none.
pub const DEFAULT_RADIUS: f32 = 0.2;

/// Wall contacts one step may slide along before it stops.
pub const MAX_SLIDES: u32 = 4;

/// Where a body is and how it is turned.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    pub position: Vec3,
    /// Unit view direction.
    pub forward: Vec3,
    /// Unit up, orthogonal to `forward`.
    pub up: Vec3,
    /// Size relative to the start: links that scale change it.
    pub scale: f32,
    /// The exit portal the body has not yet left (`NO_INSTANCE` if none): it
    /// is ignored, as a continued ray ignores it on its first segment.
    pub ignoring: u32,
}

impl Pose {
    /// A pose at `position` looking along `forward` with up near `up`
    /// (made orthogonal to `forward`).
    pub fn new(position: Vec3, forward: Vec3, up: Vec3) -> Pose {
        let forward = forward.normalize();
        Pose {
            position,
            forward,
            up: orthogonal_up(forward, up),
            scale: 1.0,
            ignoring: NO_INSTANCE,
        }
    }
}

/// `up` made orthogonal to `forward`; any perpendicular when they are
/// parallel, so the pose always has a basis.
fn orthogonal_up(forward: Vec3, up: Vec3) -> Vec3 {
    (up - forward * forward.dot(up)).normalize_or(forward.any_orthonormal_vector())
}

/// How a body travels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TravelRules {
    /// Radius at scale 1; a wall stops the centre this far from its plane.
    pub radius: f32,
    pub max_hops: u32,
}

impl Default for TravelRules {
    fn default() -> Self {
        TravelRules {
            radius: DEFAULT_RADIUS,
            max_hops: 16,
        }
    }
}

/// The result of one step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moved {
    pub pose: Pose,
    /// Portals crossed.
    pub crossed: u32,
    /// Walls (or a portal past the hop limit) the step ran into.
    pub contacts: u32,
}

/// One leg of a step: from the body's position to the end of the
/// displacement or the first wall.
struct Leg<'a> {
    scene: &'a FlatScene,
    pose: Pose,
    radius: f32,
    last_ray: Option<Ray>,
    last_skip: u32,
}

enum LegEnd {
    Arrived(Vec3),
    /// The segment `ray` ran into a wall at distance `t`; the wall's unit
    /// normal faces the ray.
    Blocked {
        ray: Ray,
        t: f32,
        normal: Vec3,
    },
}

impl PathVisitor for Leg<'_> {
    type Out = LegEnd;

    fn segment(&mut self, ray: &Ray, skip: u32) {
        self.last_ray = Some(*ray);
        self.last_skip = skip;
    }

    /// A portal on a wall carves it: a portal within the body's radius of
    /// the wall the centre hits (coplanar or just behind it) is entered
    /// instead.
    fn choose(&mut self, scene: &FlatScene, ray: &Ray, skip: u32, hit: Hit) -> Hit {
        if scene.instances[hit.instance as usize].link != NO_LINK {
            return hit;
        }
        let reach = self.radius * self.pose.scale;
        let behind = Ray {
            t_min: (hit.t - reach).max(ray.t_min),
            t_max: hit.t + reach,
            ..*ray
        };
        match closest_hit(scene, &behind, hit.instance, 0.0) {
            Some(p)
                if p.instance != skip && scene.instances[p.instance as usize].link != NO_LINK =>
            {
                p
            }
            _ => hit,
        }
    }

    fn miss(&mut self, ray: &Ray) -> LegEnd {
        LegEnd::Arrived(ray.origin + ray.dir * ray.t_max)
    }

    fn surface(&mut self, ray: &Ray, hit: &Hit) -> LegEnd {
        LegEnd::Blocked {
            ray: *ray,
            t: hit.t,
            normal: shading_normal(self.scene, hit, ray.dir),
        }
    }

    /// A portal past the hop limit stops the body like a wall.
    fn hop_limit(&mut self, ray: &Ray, hit: &Hit) -> LegEnd {
        self.surface(ray, hit)
    }

    fn portal(&mut self, ray: &Ray, hit: &Hit, link: &Link, mut next: Ray) -> Ray {
        let m = &link.exit_from_entry;
        // The rest of the segment maps by M: its length scales with M.
        let stretch = transform_vector(m, ray.dir).length();
        next.t_max = (ray.t_max - hit.t) * stretch;
        let forward = transform_vector(m, self.pose.forward).normalize();
        let up = transform_vector(m, self.pose.up);
        self.pose = Pose {
            position: next.origin,
            forward,
            up: orthogonal_up(forward, up),
            scale: self.pose.scale * transform_vector(m, self.pose.forward).length(),
            ignoring: link.exit_instance,
        };
        next
    }
}

/// Moves `start` by `displacement` (flat-scene coordinates).
pub fn travel(
    scene: &FlatScene,
    frame: &Frame,
    start: Pose,
    displacement: Vec3,
    rules: &TravelRules,
) -> Moved {
    let mut pose = start;
    let mut rest = displacement;
    let mut skip = start.ignoring;
    let mut crossed = 0;
    let mut contacts = 0;
    let mut last_dir = None;
    for _ in 0..=MAX_SLIDES {
        // In f64: the squares of a long step's components overflow f32.
        let length = rest.as_dvec3().length() as f32;
        if length == 0.0 || !length.is_finite() {
            break;
        }
        let ray = Ray {
            origin: pose.position,
            dir: rest / length,
            t_min: 0.0,
            // A step that ends exactly on a portal has crossed it (hits are
            // taken strictly before t_max): the body is never left standing
            // on a surface that a ray from it would miss. (The next float
            // up; `length` is positive and finite.)
            t_max: f32::from_bits(length.to_bits() + 1),
        };
        let mut leg = Leg {
            scene,
            pose,
            radius: rules.radius,
            last_ray: None,
            last_skip: skip,
        };
        let hops_left = rules.max_hops.saturating_sub(crossed);
        let (end, stats) = follow(scene, frame, ray, skip, hops_left, &mut leg);
        crossed += stats.hops;
        pose = leg.pose;
        skip = leg.last_skip;
        last_dir = leg.last_ray.map(|r| r.dir);
        match end {
            LegEnd::Arrived(p) => {
                pose.position = p;
                rest = Vec3::ZERO;
            }
            LegEnd::Blocked {
                ray: seg,
                t,
                normal,
            } => {
                contacts += 1;
                rest = slide(&mut pose, &seg, t, normal, rules.radius);
            }
        }
        if rest == Vec3::ZERO {
            break;
        }
    }
    pose.ignoring = match last_dir {
        Some(dir) if skip != NO_INSTANCE && inside(scene, frame, skip, pose.position, dir) => skip,
        _ => NO_INSTANCE,
    };
    if !travels(&pose) {
        // The step would leave a pose f32 cannot carry on with: it stops
        // where it began, as at a wall.
        return Moved {
            pose: start,
            crossed: 0,
            contacts: contacts + 1,
        };
    }
    Moved {
        pose,
        crossed,
        contacts,
    }
}

/// A leg along `seg` blocked at `t` by a surface facing `normal`: the body
/// stops `radius` (scaled) short of it, and what is left of the leg slides
/// along the surface (returned).
fn slide(pose: &mut Pose, seg: &Ray, t: f32, normal: Vec3, radius: f32) -> Vec3 {
    let facing = -normal.dot(seg.dir);
    let back = if facing > 0.0 {
        radius * pose.scale / facing
    } else {
        t
    };
    let stop = (t - back).max(0.0);
    pose.position = seg.origin + seg.dir * stop;
    let left = seg.dir * (seg.t_max - stop);
    left - normal * left.dot(normal)
}

/// Whether `pose` can travel on in `f32`: a finite position within the
/// world bound, finite axes, and a scale within
/// [`scene::limits::travel_scale_ok`].
pub fn travels(pose: &Pose) -> bool {
    let bound = scene::limits::MAX_WORLD as f32;
    pose.position.is_finite()
        && pose.position.abs().max_element() <= bound
        && pose.forward.is_finite()
        && pose.up.is_finite()
        && scene::limits::travel_scale_ok(f64::from(pose.scale))
}

/// Whether `position` is still inside the closed portal `instance` it came
/// out of: the ray on along `dir` meets the portal's surface from inside
/// (its outward vertex normal along the ray). An open portal such as a quad
/// is left as soon as the body moves off it.
fn inside(scene: &FlatScene, frame: &Frame, instance: u32, position: Vec3, dir: Vec3) -> bool {
    let ray = Ray {
        origin: position,
        dir,
        t_min: 0.0,
        t_max: f32::MAX,
    };
    let Some(hit) = instance_hit(scene, &ray, instance, frame.edge_tolerance) else {
        return false;
    };
    let n = &scene.normals[hit.triangle as usize];
    let w = 1.0 - hit.u - hit.v;
    let object = v3(n.n0) * w + v3(n.n1) * hit.u + v3(n.n2) * hit.v;
    let inst = &scene.instances[instance as usize];
    transform_normal(&inst.object_from_world, object).dot(dir) > 0.0
}
